//! Scenario set-up: from user parameters to the derived constants the step
//! uses — segment masses and inertias, body-fixed points, contact surfaces,
//! anchors and the initial state. Runs once per scenario (in the GPU kernel
//! too), so it is plain arithmetic on fixed-size data.
//!
//! Frames. Model frame: x along the floor toward the occupant's front, z the
//! floor normal, origin at the initial front-castor contact. Chair-local
//! points are built with the chair at zero pitch, where chair-local and model
//! coordinates coincide, then stored relative to the chair CG. Occupant
//! points are stored relative to their segment's joint origin. All segment
//! angles are measured from the initial posture, so every joint is neutral at
//! t = 0. See docs/model.md for the derivation and the sources of each value.

use super::pulse::{G, Pulse};
use crate::models::crash::params::{
    CrashParams, FACING_REARWARD, OBSTACLE_BULKHEAD, OBSTACLE_NONE, OBSTACLE_SEATBACK,
    OBSTACLE_TABLE, OCCUPANT_RIGID, TIEDOWNS_DOCKING, TIEDOWNS_STRAPS,
};
use crate::num::real::{Lanes, Real};
use crate::num::vec2::{V2, v2};

/// Occupant segments: pelvis+thighs, torso+arms, head+neck, shanks+feet.
pub const PELVIS: usize = 0;
pub const TORSO: usize = 1;
pub const HEAD: usize = 2;
pub const SHANK: usize = 3;

/// de Leva (1996) male mass fractions, merged into chairsim's four segments:
/// pelvis+thighs = lower trunk 11.17 % + 2 × thigh 14.16 %; torso+arms =
/// upper 15.96 % + middle trunk 16.33 % + 2 × (upper arm 2.71 + forearm 1.62 +
/// hand 0.61 %); head+neck 6.94 %; shanks+feet = 2 × (4.33 + 1.37 %).
pub const MASS_FRACTION: [f64; 4] = [0.3949, 0.4217, 0.0694, 0.1140];

/// Segment lengths as fractions of stature (Drillis & Contini 1966, as
/// tabulated by Winter, Biomechanics and Motor Control of Human Movement).
pub const THIGH_LENGTH: f64 = 0.245;
pub const SHANK_LENGTH: f64 = 0.246;
pub const FOOT_LENGTH: f64 = 0.152;
pub const ANKLE_HEIGHT: f64 = 0.039;
pub const HIP_TO_SHOULDER: f64 = 0.288;
/// Head+neck CG above C7/T1 (de Leva: 50 % of the 0.1395 H vertex–C7 length).
pub const NECK_TO_HEAD_CG: f64 = 0.070;
/// Hip joint centre above the ischial tuberosities (seat contact).
pub const HIP_HEIGHT: f64 = 0.055;
/// Hip joint centre forward of the backrest surface, along the seat.
pub const HIP_FORWARD_OF_BACK: f64 = 0.060;

/// Half-depth of the torso (front surface ahead of its axis) as a fraction
/// of stature (anthropometric chest depth ≈ 0.13 H).
pub const TORSO_HALF_DEPTH: f64 = 0.065;

/// Top of the seated thigh above the hip joint's line, as a fraction of
/// stature: seated thigh clearance (seat to thigh top, about 0.094 H for an
/// adult; ANSUR II's 50th-percentile male is 16.5 cm at 1.75 m) less the
/// hip's height above the seat ([`HIP_HEIGHT`]).
pub const THIGH_TOP_ABOVE_HIP: f64 = 0.039;
/// Where the chest can meet the thigh top: from this far along the thigh
/// (fraction of stature; the chest cannot reach the hip crease) to the knee.
pub const THIGH_TOP_START: f64 = 0.05;
/// Chest on the thighs, through the abdomen and forearms between them:
/// soft tissue, linear then densifying like the padded surfaces past
/// [`CUSHION_BOTTOM_M`], frictionless. Engineering values (no measured
/// chest-on-thigh law is at hand): soft for the first centimetres,
/// kilonewtons at 40 mm.
pub const CHEST_THIGH_STIFFNESS: f64 = 5.0e4;
pub const CHEST_THIGH_DAMPING: f64 = 500.0;

/// Contact sphere radii as fractions of stature.
pub const HEAD_RADIUS: f64 = 0.055;
pub const CHEST_RADIUS: f64 = 0.060;
pub const KNEE_RADIUS: f64 = 0.030;
pub const TOE_RADIUS: f64 = 0.020;
pub const BUTTOCK_RADIUS: f64 = 0.035;

/// Joint range stops (relative to the seated posture), stiffness and damping.
/// The stops stand for tissue and bone contact: stiff, lightly damped.
pub const LUMBAR_EXTENSION_STOP_RAD: f64 = -0.5;
pub const LUMBAR_STOP_STIFFNESS: f64 = 2000.0;
pub const LUMBAR_STOP_DAMPING: f64 = 20.0;
pub const NECK_EXTENSION_STOP_RAD: f64 = -1.3;
pub const NECK_STOP_STIFFNESS: f64 = 300.0;
pub const NECK_STOP_DAMPING: f64 = 2.0;
pub const KNEE_FLEXION_STOP_RAD: f64 = 0.8;
/// The knee's extension stop lies this far short of a straight knee, rad
/// (5°).
pub const KNEE_EXTENSION_STOP_SHORT_RAD: f64 = 0.087;

const DEG: f64 = std::f64::consts::PI / 180.0;
/// Margin past the anatomical range of motion before a posture is taken
/// as impossible (status `joint_limit`), rad (15°).
pub const ANATOMICAL_MARGIN_RAD: f64 = 15.0 * DEG;
/// The anatomical range of motion of the model's joints, rad: the upper
/// ends of the normal active and passive ranges in the clinical tables
/// (AAOS 1965; Soucie et al. 2011, Haemophilia 17: 500–507). Lumbar: torso
/// on pelvis, flexion 90°, extension 30°. Neck: head on torso, flexion
/// 70°, extension 80°. Knee: flexion from straight, 160° (heel to
/// buttock), hyperextension 10°. The joints' soft stops engage inside
/// them; at them a hard stop ([`JOINT_HARD_STOP_STIFFNESS`]) stands for
/// the end of the range (bone, ligament and soft tissue in compression),
/// which a soft stop alone let a hard crash overrun (issue 11: the head
/// folded 97° onto the chest after a table strike at 5 g, the knees
/// hyperextended 43° in the ISO 7176-19 test).
pub const LUMBAR_FLEXION_ROM_RAD: f64 = 90.0 * DEG;
pub const LUMBAR_EXTENSION_ROM_RAD: f64 = -30.0 * DEG;
pub const NECK_FLEXION_ROM_RAD: f64 = 70.0 * DEG;
pub const NECK_EXTENSION_ROM_RAD: f64 = -80.0 * DEG;
pub const KNEE_FLEXION_ROM_RAD: f64 = 160.0 * DEG;
pub const KNEE_HYPEREXTENSION_ROM_RAD: f64 = -10.0 * DEG;
/// Rotational stiffness of the hard stops at the range of motion, N m/rad:
/// 1 kN m (well past any joint's tolerance) within 3°.
pub const JOINT_HARD_STOP_STIFFNESS: f64 = 2.0e3;
/// Damping of the hard stops while engaged, N m s/rad (about a third of
/// critical for the head on the neck).
pub const JOINT_HARD_STOP_DAMPING: f64 = 10.0;
/// The anatomical limits, margin included, rad: past them the posture is
/// not a person's (the shank folded through the thigh, the head through
/// the chest), nor are the kinematics after it, and the status is
/// `joint_limit`.
pub const LUMBAR_FLEXION_LIMIT_RAD: f64 = LUMBAR_FLEXION_ROM_RAD + ANATOMICAL_MARGIN_RAD;
pub const LUMBAR_EXTENSION_LIMIT_RAD: f64 = LUMBAR_EXTENSION_ROM_RAD - ANATOMICAL_MARGIN_RAD;
pub const NECK_FLEXION_LIMIT_RAD: f64 = NECK_FLEXION_ROM_RAD + ANATOMICAL_MARGIN_RAD;
pub const NECK_EXTENSION_LIMIT_RAD: f64 = NECK_EXTENSION_ROM_RAD - ANATOMICAL_MARGIN_RAD;
pub const KNEE_FLEXION_LIMIT_RAD: f64 = KNEE_FLEXION_ROM_RAD + ANATOMICAL_MARGIN_RAD;
pub const KNEE_HYPEREXTENSION_LIMIT_RAD: f64 = KNEE_HYPEREXTENSION_ROM_RAD - ANATOMICAL_MARGIN_RAD;
pub const KNEE_STOP_STIFFNESS: f64 = 300.0;
pub const KNEE_STOP_DAMPING: f64 = 3.0;

/// Belt and strap damping while they stretch, N·s/m: small, for a
/// well-behaved penalty spring.
pub const BELT_DAMPING: f64 = 300.0;
/// Belt and strap damping while they shorten, N·s/m: webbing's hysteresis.
/// Seat-belt webbing unloads along a curve far below its loading curve and
/// returns a fraction of the energy it took; an elastic belt returned it all
/// and threw belted occupants back over the seat in the ISO 7176-19 rebound
/// (issue 11: at 300 N·s/m both ways, 137 of the 2000 scenarios of
/// studies/iso7176-road.toml ejected and 363 were `joint_limit`; at 10⁴ none
/// and none). A stateless stand-in for
/// the hysteresis loop, an engineering value: about twice critical for a
/// 30 kg pelvis on the lap belt.
pub const BELT_UNLOADING_DAMPING: f64 = 1.0e4;
/// A penalty contact engages only this deep; deeper means the point is on the
/// far side of a thin surface (e.g. a foot that has left the plate).
pub const MAX_PENETRATION_M: f64 = 0.08;
/// How deep a chair surface or edge contact may be, beyond what one step of
/// approach gives, at the step it engages, m (`dynamics::entered_depth`):
/// slack for the surface's own motion within the step.
pub const ENTRY_SLACK_M: f64 = 1.0e-3;
/// Depth at which the seat cushion or the backrest padding is compressed
/// through, m: past it the occupant bears on the seat pan or the backrest
/// shell ([`SHELL_STIFFNESS`]). Without it a linear cushion spring carries at
/// most `stiffness × MAX_PENETRATION_M` (1.6 kN at the default backrest
/// stiffness) before the contact lets go, and above about 6 g rearward the
/// occupant passed through the backrest (issue 11). Half of
/// [`MAX_PENETRATION_M`], so the shell engages well before the contact would.
pub const CUSHION_BOTTOM_M: f64 = 0.04;
/// The padding's densification past [`CUSHION_BOTTOM_M`], N/m²: a force
/// `SHELL_STIFFNESS × x²` for `x` m beyond it, progressive like a foam that
/// densifies onto its seat pan or backrest shell. Soft for the few
/// millimetres an everyday rebound overshoots (250 N at 1.6 mm), 40 kN at
/// 20 mm: it holds the pelvis's share of a 200 kg occupant at 60 g within
/// [`PADDED_MAX_PENETRATION_M`].
pub const SHELL_STIFFNESS: f64 = 1.0e8;
/// How deep a padded seat or backrest contact holds before it lets go, m
/// (the thin-surface guard [`MAX_PENETRATION_M`], deeper: a padded surface
/// is thick).
pub const PADDED_MAX_PENETRATION_M: f64 = 0.12;
/// Damping of the padding while it is compressed through, N·s/m, so that
/// bottoming out dissipates as a real seat or backrest does instead of
/// rebounding elastically.
pub const SHELL_DAMPING: f64 = 2.0e3;
/// The energy audit: in the vehicle frame only gravity and the pulse do
/// work on occupant and chair (every contact, belt, joint and tyre is a
/// spring that stores or a damper or friction that dissipates), so the
/// kinetic energy can exceed its value at the onset by no more than the
/// work the body load has done since (plus the static springs' energy,
/// a few joules). A run whose kinetic energy does exceed it by more than
/// `ENERGY_GAIN_FRACTION` of the load's positive work plus
/// `ENERGY_GAIN_FLOOR_J` made energy out of nothing, and its status is
/// `energy_gain`. Issue 11: in healthy runs the excess stays under 0.04 J
/// (rail-reference, 99.9 % of 10 000) and under 0.2 % of the work
/// (studies/iso7176-road.toml, all 2000); a padded contact that a body part
/// slid into across the surface's end, already 10 cm deep, made up to
/// 12 kJ in one rail-reference run. The fraction allows for the
/// integrator's energy error at the stiffest contacts the valid ranges
/// allow ((ω dt)² of a few per cent).
pub const ENERGY_GAIN_FRACTION: f64 = 0.05;
pub const ENERGY_GAIN_FLOOR_J: f64 = 10.0;
/// Trailing-wheel lift that counts as tipped, m.
pub const TIP_LIFT_M: f64 = 0.05;
/// The run ends when occupant and chair have been at rest relative to the
/// vehicle for [`REST_HOLD_S`] after the pulse: every translational speed
/// (hip, chair CG) below `REST_SPEED_MPS`, m/s, and every angular rate
/// (segments, chair pitch) below `REST_RATE_RAD_PER_S`, rad/s; or at
/// `sim_duration_ms`, with `truncated` when it had not come to rest.
pub const REST_SPEED_MPS: f64 = 0.05;
pub const REST_RATE_RAD_PER_S: f64 = 0.5;
pub const REST_HOLD_S: f64 = 0.1;
/// Velocity-damping time constant during settling, s.
pub const SETTLE_TAU_S: f64 = 0.04;

/// A flat contact surface fixed to a body: origin, unit tangent, unit normal
/// (toward the side the other body touches from) and length along the tangent.
#[derive(Clone, Copy, Debug, Default)]
pub struct Surface<T> {
    pub origin: V2<T>,
    pub tangent: V2<T>,
    pub normal: V2<T>,
    pub length: T,
}

/// Axis-aligned obstacle box in the model frame.
#[derive(Clone, Copy, Debug, Default)]
pub struct ObstacleBox<T> {
    pub x0: T,
    pub x1: T,
    pub z0: T,
    pub z1: T,
}

/// A tension-only spring between a vehicle-fixed anchor and a body point.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tether<T> {
    pub anchor: V2<T>,
    /// Point on the body (relative to its origin).
    pub point: V2<T>,
    /// Unstretched length including slack.
    pub free_length: T,
    pub stiffness: T,
    /// 1 when worn / fitted, else 0.
    pub on: T,
}

/// Penalty and friction constants of one class of contact.
#[derive(Clone, Copy, Debug, Default)]
pub struct ContactLaw<T> {
    pub stiffness: T,
    pub damping: T,
    pub mu: T,
}

/// Everything the step needs, derived once per scenario.
#[derive(Clone, Copy, Debug)]
pub struct Setup<T> {
    /// +1 facing forward, −1 rearward: model x is `facing` × vehicle x.
    pub facing: T,
    pub pulse: Pulse<T>,
    /// Gravity in the model frame, m/s².
    pub gravity: V2<T>,
    pub dt: T,
    pub settle_steps: u32,
    pub sim_steps: u32,
    pub rigid: bool,
    /// 0 when the chair is docked (held rigidly), else 1.
    pub chair_free: T,

    // Wheelchair.
    pub chair_mass: T,
    pub chair_inertia: T,
    pub chair_cg0: V2<T>,
    /// Chair points relative to the chair CG.
    pub rear_wheel: V2<T>,
    pub castor: V2<T>,
    pub plate_edge: V2<T>,
    pub back_top: V2<T>,
    pub seat: Surface<T>,
    pub back: Surface<T>,
    pub plate: Surface<T>,
    pub tyre: ContactLaw<T>,
    pub mu_rear: T,
    /// Castor rolling resistance, acting as a friction coefficient.
    pub castor_mu: T,
    pub tiedown_rear: Tether<T>,
    pub tiedown_front: Tether<T>,

    // Occupant.
    pub seg_mass: [T; 4],
    pub seg_inertia: [T; 4],
    pub occ_mass: T,
    pub hip0: V2<T>,
    /// CG of pelvis and torso relative to the hip, head CG relative to the
    /// neck, shank CG relative to the knee.
    pub cg: [V2<T>; 4],
    /// Neck relative to the hip (torso-fixed); knee relative to the hip
    /// (pelvis-fixed).
    pub neck: V2<T>,
    pub knee: V2<T>,
    // Pelvis points (relative to hip).
    pub ischial: V2<T>,
    /// Underside of the thighs: from the ischial point along the thigh.
    pub thigh_tangent: V2<T>,
    pub thigh_normal: V2<T>,
    pub thigh_length: T,
    /// The seat's front edge relative to the chair CG.
    pub seat_edge: V2<T>,
    /// Front of the torso (abdomen to upper chest) as a face of the torso
    /// segment (origin relative to the hip), for the obstacle's edges.
    pub torso_front: Surface<T>,
    /// Top of the thighs as a face of the pelvis segment (outward normal
    /// up, away from the seat), where the chest lands when the torso folds.
    pub thigh_top: Surface<T>,
    pub pelvis_back: V2<T>,
    // Torso points (relative to hip).
    pub lumbar: V2<T>,
    pub upper_back: V2<T>,
    pub chest: V2<T>,
    pub abdomen: V2<T>,
    // Shank points (relative to knee), sole direction in shank frame.
    pub heel: V2<T>,
    pub ball: V2<T>,
    pub toe: V2<T>,
    pub sole_tangent: V2<T>,
    /// Outward normal of the sole (from the foot toward the plate).
    pub sole_normal: V2<T>,
    pub foot_length: T,
    pub feet_on: T,

    pub radius_head: T,
    pub radius_chest: T,
    pub radius_knee: T,
    pub radius_toe: T,
    pub radius_buttock: T,

    pub seat_law: ContactLaw<T>,
    pub back_law: ContactLaw<T>,
    pub foot_law: ContactLaw<T>,
    pub floor_law: ContactLaw<T>,
    pub obstacle_law: ContactLaw<T>,
    /// 1 when the obstacle uses the tabulated force–deflection law.
    pub obstacle_tabulated: bool,

    pub lap_belt: Tether<T>,
    pub shoulder_belt: Tether<T>,

    pub lumbar_k: T,
    pub lumbar_c: T,
    pub lumbar_flex_stop: T,
    pub neck_k: T,
    pub neck_c: T,
    pub neck_flex_stop: T,
    pub knee_k: T,
    pub knee_c: T,
    pub knee_ext_stop: T,

    pub obstacle_on: T,
    pub obstacle: ObstacleBox<T>,

    /// Static tip threshold of the initial configuration, g.
    pub tip_threshold_g: T,
    /// Quasi-static sliding limit of the chair's wheels, g: the steady
    /// deceleration the static wheel loads can carry by friction.
    pub slide_threshold_g: T,
    /// Static tip angles of the initial configuration, rad: the pitch from
    /// the onset (nose-down about the castors, nose-up about the rear
    /// wheels) at which the combined centre of gravity passes over the
    /// wheels' contact, on the scenario's floor gradient.
    pub tip_angle_forward: T,
    pub tip_angle_rearward: T,
    /// Pins for tests (1 free, 0 pinned) on the six occupant coordinates.
    pub occ_free: [T; 6],
}

/// Gathers `L` scenarios' values of one set-up component into lanes
/// ([`Setup::gather`]): the batch step's input.
pub trait Gather<S: Real, const L: usize> {
    type Wide;
    fn gather(items: [&Self; L]) -> Self::Wide;
}

impl<S: Real, const L: usize> Gather<S, L> for S {
    type Wide = Lanes<S, L>;
    fn gather(items: [&S; L]) -> Lanes<S, L> {
        Lanes(items.map(|x| *x))
    }
}

impl<S: Real, const L: usize, const N: usize> Gather<S, L> for [S; N] {
    type Wide = [Lanes<S, L>; N];
    fn gather(items: [&Self; L]) -> Self::Wide {
        std::array::from_fn(|j| Lanes(items.map(|x| x[j])))
    }
}

impl<S: Real, const L: usize, const N: usize> Gather<S, L> for [V2<S>; N] {
    type Wide = [V2<Lanes<S, L>>; N];
    fn gather(items: [&Self; L]) -> Self::Wide {
        std::array::from_fn(|j| Gather::gather(items.map(|x| &x[j])))
    }
}

/// Field-by-field gathering of a struct: `lanes` fields become lanes,
/// `shared` fields (which the batch's scenarios have in common) are taken
/// from the first.
macro_rules! gather_fields {
    ($ty:ident { $($f:ident),* $(,)? } $(shared { $($u:ident),* $(,)? })?) => {
        impl<S: Real, const L: usize> Gather<S, L> for $ty<S> {
            type Wide = $ty<Lanes<S, L>>;
            fn gather(items: [&Self; L]) -> Self::Wide {
                $ty {
                    $( $f: Gather::gather(items.map(|x| &x.$f)), )*
                    $($( $u: items[0].$u, )*)?
                }
            }
        }
    };
}

gather_fields!(V2 { x, z });
gather_fields!(Surface {
    origin,
    tangent,
    normal,
    length
});
gather_fields!(ObstacleBox { x0, x1, z0, z1 });
gather_fields!(Tether {
    anchor,
    point,
    free_length,
    stiffness,
    on
});
gather_fields!(ContactLaw {
    stiffness,
    damping,
    mu
});
gather_fields!(Pulse { peak_mps2, duration_s, rise_fraction } shared { shape });
gather_fields!(Setup {
    facing, pulse, gravity, dt, chair_free, chair_mass, chair_inertia, chair_cg0,
    rear_wheel, castor, plate_edge, back_top, seat, back, plate, tyre, mu_rear,
    castor_mu, tiedown_rear, tiedown_front, seg_mass, seg_inertia, occ_mass, hip0,
    cg, neck, knee, ischial, thigh_tangent, thigh_normal, thigh_length, seat_edge,
    torso_front, thigh_top, pelvis_back, lumbar, upper_back, chest, abdomen, heel, ball, toe,
    sole_tangent, sole_normal, foot_length, feet_on, radius_head, radius_chest,
    radius_knee, radius_toe, radius_buttock, seat_law, back_law, foot_law,
    floor_law, obstacle_law, lap_belt, shoulder_belt, lumbar_k, lumbar_c,
    lumbar_flex_stop, neck_k, neck_c, neck_flex_stop, knee_k, knee_c,
    knee_ext_stop, obstacle_on, obstacle, tip_threshold_g, slide_threshold_g,
    tip_angle_forward, tip_angle_rearward, occ_free,
} shared { settle_steps, sim_steps, rigid, obstacle_tabulated });

impl<S: Real> Setup<S> {
    /// What a batch's scenarios must share: the step branches on these for
    /// the whole batch (the pulse shape, the rigid fold, the obstacle law's
    /// form), and the settling length and step, which set the batch's clock
    /// and its head-injury bins.
    pub fn batch_key(&self) -> (u32, bool, bool, u32, u64) {
        (
            self.pulse.shape,
            self.rigid,
            self.obstacle_tabulated,
            self.settle_steps,
            self.dt.f64().to_bits(),
        )
    }
}

#[inline(always)]
fn flag<T: Real>(v: T) -> bool {
    v > T::of(0.5)
}

/// Rotates `p` by pitch `angle` about `pivot`.
#[inline(always)]
fn rotate_about<T: Real>(p: V2<T>, pivot: V2<T>, angle: T) -> V2<T> {
    pivot + (p - pivot).rotated(angle)
}

impl<T: Real> Setup<T> {
    pub fn new(p: &CrashParams<T>) -> Self {
        let f = T::of;
        let deg = |v: T| v * f(std::f64::consts::PI / 180.0);
        let h = p.occupant_stature_m;
        let m = p.occupant_mass_kg;
        let rigid = CrashParams::<T>::code(p.occupant_model) == OCCUPANT_RIGID;
        let tiedowns = CrashParams::<T>::code(p.tiedowns);
        let facing = if CrashParams::<T>::code(p.facing) == FACING_REARWARD {
            -T::one()
        } else {
            T::one()
        };
        let floor_pitch = deg(p.floor_pitch_deg);
        let gravity = v2(f(G) * floor_pitch.sin(), -f(G) * floor_pitch.cos());

        // --- Wheelchair, chair-local (origin: front castor contact). ---
        let wheelbase = p.wheelbase_m;
        let chair_cg = v2(-p.wheelchair_cg_x_m, p.wheelchair_cg_height_m);
        let castor = V2::zero();
        let rear_wheel = v2(-wheelbase, T::zero());
        let seat_front = v2(p.seat_front_x_m, p.seat_height_m);
        let seat_rear = seat_front - v2(p.seat_depth_m, T::zero());
        // Tilt-in-space rotates the whole seating system (and occupant)
        // rearward, nose-up, about the seat centre.
        let tilt = -deg(p.tilt_deg);
        let pivot = (seat_front + seat_rear).scale(f(0.5));
        let tilt_pt = |q: V2<T>| rotate_about(q, pivot, tilt);
        let tilt_dir = |d: V2<T>| d.rotated(tilt);
        let recline = deg(p.recline_deg);
        let back_dir0 = v2(-recline.sin(), recline.cos());
        let back_normal0 = v2(recline.cos(), recline.sin());

        // --- Occupant posture before tilt. ---
        let hip = seat_rear
            + v2(
                f(HIP_FORWARD_OF_BACK) * h / recline.cos().max(f(0.3)),
                f(HIP_HEIGHT) * h,
            );
        let thigh = THIGH_LENGTH;
        let knee = hip + v2(f(thigh) * h, T::zero());
        let ischial = hip - v2(T::zero(), f(HIP_HEIGHT) * h);
        let torso_len = f(HIP_TO_SHOULDER) * h;
        // Torso axis parallel to the backrest.
        let neck = hip + back_dir0.scale(torso_len);
        let head_cg = neck + back_dir0.scale(f(NECK_TO_HEAD_CG) * h);
        // Back contact points lie on the backrest surface.
        let on_back = |along: T| seat_rear + back_dir0.scale(along);
        let pelvis_back = on_back(f(0.08));
        let lumbar = on_back(f(0.22));
        let upper_back = on_back(f(0.42).min(p.backrest_height_m - f(0.02)).max(f(0.23)));
        let chest = hip + back_dir0.scale(f(0.72) * torso_len) + back_normal0.scale(f(0.02));
        let abdomen = hip + back_dir0.scale(f(0.35) * torso_len) + back_normal0.scale(f(0.02));
        let feet_on = flag(p.feet_on_footrest);
        // Shank angle forward of the seat normal; with feet off the footrest
        // the leg hangs plumb in space (no gravity torque at the knee).
        let legrest = if feet_on {
            deg(p.legrest_angle_deg)
        } else {
            tilt
        };
        let shank_dir = v2(legrest.sin(), -legrest.cos());
        let ankle = knee + shank_dir.scale(f(SHANK_LENGTH) * h);
        // Plate angle before tilt so that after tilt it is β3 in space.
        let plate_angle = deg(p.footrest_angle_deg) + tilt;
        let sole_t = v2(plate_angle.cos(), plate_angle.sin());
        let sole_up = v2(-plate_angle.sin(), plate_angle.cos());
        let foot_len = f(FOOT_LENGTH) * h;
        let heel = ankle - sole_up.scale(f(ANKLE_HEIGHT) * h) - sole_t.scale(f(0.25) * foot_len);
        let ball = heel + sole_t.scale(f(0.8) * foot_len);
        let toe = heel + sole_t.scale(foot_len);
        // The plate runs from just behind the heel to 70 % of the foot: the
        // toes overhang its front edge, where Matsika et al. eq. 11's rotation acts.
        let plate_rear = heel - sole_t.scale(f(0.03));
        let plate_front = heel + sole_t.scale(f(0.70) * foot_len);
        let back_top = seat_rear + back_dir0.scale(p.backrest_height_m);

        // Apply tilt to the seating system and the occupant.
        let seat_rear = tilt_pt(seat_rear);
        let seat_front_t = tilt_pt(seat_front);
        let plate_rear = tilt_pt(plate_rear);
        let plate_front = tilt_pt(plate_front);
        let back_top = tilt_pt(back_top);
        let hip = tilt_pt(hip);
        let knee = tilt_pt(knee);
        let ischial = tilt_pt(ischial);
        let neck = tilt_pt(neck);
        let head_cg = tilt_pt(head_cg);
        let pelvis_back = tilt_pt(pelvis_back);
        let lumbar = tilt_pt(lumbar);
        let upper_back = tilt_pt(upper_back);
        let chest = tilt_pt(chest);
        let abdomen = tilt_pt(abdomen);
        let heel = tilt_pt(heel);
        let ball = tilt_pt(ball);
        let toe = tilt_pt(toe);
        let sole_t = tilt_dir(sole_t);
        let sole_up = tilt_dir(sole_up);
        let seat_t = tilt_dir(v2(T::one(), T::zero()));
        let seat_n = tilt_dir(v2(T::zero(), T::one()));
        let back_t = tilt_dir(back_dir0);
        let back_n = tilt_dir(back_normal0);
        let thigh_dir = seat_t;

        // --- Segment masses, CGs and inertias (de Leva radii of gyration). ---
        let seg_mass = [
            m * f(MASS_FRACTION[0]),
            m * f(MASS_FRACTION[1]),
            m * f(MASS_FRACTION[2]),
            m * f(MASS_FRACTION[3]),
        ];
        let thigh_m = m * f(2.0 * 0.1416);
        let pelvis_m = m * f(0.1117);
        let thigh_cg = thigh_dir.scale(f(0.4095 * thigh) * h);
        let pelvis_cg = back_t.scale(f(0.04) * h) - thigh_dir.scale(f(0.01) * h);
        let cg_pelvis = (thigh_cg.scale(thigh_m) + pelvis_cg.scale(pelvis_m))
            .scale(T::one() / (thigh_m + pelvis_m));
        let r2 = |q: V2<T>| q.dot(q);
        let i_pelvis = thigh_m
            * (f(0.329 * 0.329 * thigh * thigh) * h * h + r2(thigh_cg - cg_pelvis))
            + pelvis_m * (f(0.045 * 0.045) * h * h + r2(pelvis_cg - cg_pelvis));
        let cg_torso = back_t.scale(f(0.5) * torso_len);
        let i_torso = seg_mass[TORSO] * (f(0.30 * 0.30) * torso_len * torso_len);
        let cg_head = head_cg - neck;
        let i_head = seg_mass[HEAD] * f(0.041 * 0.041) * h * h;
        let shank_m = m * f(2.0 * 0.0433);
        let foot_m = m * f(2.0 * 0.0137);
        // Both ends tilted (`knee` is already the tilted knee here).
        let ankle_t = tilt_pt(ankle);
        let shank_cg = (ankle_t - knee).scale(f(0.4459));
        let foot_cg = ankle_t - knee + sole_t.scale(f(0.19) * foot_len)
            - sole_up.scale(f(0.5 * ANKLE_HEIGHT) * h);
        let cg_shank =
            (shank_cg.scale(shank_m) + foot_cg.scale(foot_m)).scale(T::one() / (shank_m + foot_m));
        let sl = f(SHANK_LENGTH) * h;
        let i_shank = shank_m * (f(0.251 * 0.251) * sl * sl + r2(shank_cg - cg_shank))
            + foot_m * (f(0.257 * 0.257) * foot_len * foot_len + r2(foot_cg - cg_shank));

        // --- Anchors. Belts are vehicle-anchored (ISO 7176-19 WTORS). ---
        let slack = p.belt_slack_m;
        let lap_point = hip + thigh_dir.scale(f(0.05)) + seat_n.scale(f(0.02));
        let lap_angle = deg(p.lap_belt_angle_deg);
        let lap_len = f(0.30);
        let lap_anchor = lap_point - v2(lap_angle.cos(), lap_angle.sin()).scale(lap_len);
        let sb_point = neck - back_t.scale(f(0.10)) + back_n.scale(f(0.10));
        let sb_angle = deg(p.shoulder_belt_angle_deg);
        let sb_len = f(0.50);
        let sb_anchor = sb_point + v2(-sb_angle.cos(), sb_angle.sin()).scale(sb_len);
        let tie_angle = deg(p.tiedown_angle_deg);
        let tie_h = f(0.25);
        let tie_len = tie_h / tie_angle.sin();
        let tie_rear_pt = v2(-wheelbase + f(0.05), tie_h);
        let tie_front_pt = v2(-f(0.02), tie_h);
        let straps = if tiedowns == TIEDOWNS_STRAPS {
            T::one()
        } else {
            T::zero()
        };
        let tiedown_rear = Tether {
            anchor: tie_rear_pt - v2(tie_angle.cos(), tie_angle.sin()).scale(tie_len),
            point: tie_rear_pt - chair_cg,
            free_length: tie_len,
            stiffness: p.tiedown_stiffness_n_per_m,
            on: straps,
        };
        let tiedown_front = Tether {
            anchor: tie_front_pt + v2(tie_angle.cos(), -tie_angle.sin()).scale(tie_len),
            point: tie_front_pt - chair_cg,
            free_length: tie_len,
            stiffness: p.tiedown_stiffness_n_per_m,
            on: straps,
        };

        // --- Obstacle, ahead of the initial knee front. ---
        let obstacle_code = CrashParams::<T>::code(p.obstacle);
        let knee_front = knee.x + f(KNEE_RADIUS) * h;
        let x0 = knee_front + p.obstacle_distance_m;
        let hgt = p.obstacle_height_m;
        let obstacle = match obstacle_code {
            OBSTACLE_TABLE => ObstacleBox {
                x0,
                x1: x0 + f(0.8),
                z0: hgt - f(0.03),
                z1: hgt,
            },
            OBSTACLE_BULKHEAD => ObstacleBox {
                x0,
                x1: x0 + f(0.2),
                z0: T::zero(),
                z1: f(2.5),
            },
            OBSTACLE_SEATBACK => ObstacleBox {
                x0,
                x1: x0 + f(0.1),
                z0: T::zero(),
                z1: hgt,
            },
            _ => ObstacleBox {
                x0: f(1e3),
                x1: f(1e3 + 1.0),
                z0: T::zero(),
                z1: T::zero(),
            },
        };
        let obstacle_on = if obstacle_code == OBSTACLE_NONE {
            T::zero()
        } else {
            T::one()
        };

        // --- Static tip threshold of the combined CG about the leading contact. ---
        let occ_cg = (hip + cg_pelvis).scale(seg_mass[PELVIS])
            + (hip + cg_torso).scale(seg_mass[TORSO])
            + head_cg.scale(seg_mass[HEAD])
            + (knee + cg_shank).scale(seg_mass[SHANK]);
        let total = m + p.wheelchair_mass_kg;
        let cg_all = (occ_cg + chair_cg.scale(p.wheelchair_mass_kg)).scale(T::one() / total);
        // Load direction along model x: +1 pitches toward the castors.
        let load = facing;
        let lever = if load > T::zero() {
            castor.x - cg_all.x
        } else {
            cg_all.x - rear_wheel.x
        };
        // Tips when (a_T ± g sin θ) h = g cos θ L (floor gradient included).
        let tip_threshold_g =
            (lever * floor_pitch.cos() - load * cg_all.z * floor_pitch.sin()) / cg_all.z;
        // The pitch at which the combined CG passes over a wheel contact:
        // r × g = 0 for r the CG from the contact, rotated by the pitch,
        // and g = (g sin φ, −g cos φ), i.e. atan(L/h) ∓ φ.
        let lever_forward: T = castor.x - cg_all.x;
        let lever_rearward: T = cg_all.x - rear_wheel.x;
        let tip_angle_forward = lever_forward.atan2(cg_all.z) - floor_pitch;
        let tip_angle_rearward = lever_rearward.atan2(cg_all.z) + floor_pitch;
        // Sliding: the static wheel loads (level statics) times the wheels'
        // friction, against the load along the floor (gradient included),
        // before any load shift.
        let brakes = flag(p.rear_brakes);
        let castor_share = ((cg_all.x - rear_wheel.x) / (castor.x - rear_wheel.x))
            .max(T::zero())
            .min(T::one());
        let mu_rear = if brakes {
            p.mu_wheel_floor
        } else {
            p.rolling_resistance
        };
        let mu_wheels = mu_rear * (T::one() - castor_share) + p.rolling_resistance * castor_share;
        let slide_threshold_g = mu_wheels * floor_pitch.cos() - load * floor_pitch.sin();

        let law = |k: T, c: T, mu: T| ContactLaw {
            stiffness: k,
            damping: c,
            mu,
        };
        let dt = p.dt_ms * f(1e-3);
        let steps = |ms: T| (ms * f(1e-3) / dt).round().f64() as u32;

        Setup {
            facing,
            pulse: Pulse::new(
                CrashParams::<T>::code(p.pulse_shape),
                p.pulse_peak_g,
                p.pulse_duration_ms,
                p.pulse_delta_v_mps,
                p.pulse_rise_fraction,
            ),
            gravity,
            dt,
            settle_steps: steps(p.settle_ms),
            sim_steps: steps(p.sim_duration_ms),
            rigid,
            chair_free: if tiedowns == TIEDOWNS_DOCKING {
                T::zero()
            } else {
                T::one()
            },
            chair_mass: p.wheelchair_mass_kg,
            chair_inertia: p.wheelchair_pitch_inertia_kgm2,
            chair_cg0: chair_cg,
            rear_wheel: rear_wheel - chair_cg,
            castor: castor - chair_cg,
            plate_edge: plate_front - chair_cg,
            back_top: back_top - chair_cg,
            seat: Surface {
                origin: seat_rear - chair_cg,
                tangent: seat_t,
                normal: seat_n,
                length: (seat_front_t - seat_rear).norm(),
            },
            back: Surface {
                origin: seat_rear - chair_cg,
                tangent: back_t,
                normal: back_n,
                length: p.backrest_height_m,
            },
            plate: Surface {
                origin: plate_rear - chair_cg,
                tangent: sole_t,
                normal: sole_up,
                length: (plate_front - plate_rear).norm(),
            },
            tyre: law(
                p.tyre_stiffness_n_per_m,
                p.tyre_damping_ns_per_m,
                p.mu_wheel_floor,
            ),
            mu_rear,
            castor_mu: p.rolling_resistance,
            tiedown_rear,
            tiedown_front,
            seg_mass,
            seg_inertia: [i_pelvis, i_torso, i_head, i_shank],
            occ_mass: m,
            hip0: hip,
            cg: [cg_pelvis, cg_torso, cg_head, cg_shank],
            neck: neck - hip,
            knee: knee - hip,
            ischial: ischial - hip,
            thigh_tangent: seat_t,
            thigh_normal: -seat_n,
            thigh_length: f(THIGH_LENGTH + 0.02) * h,
            seat_edge: seat_front_t - chair_cg,
            torso_front: Surface {
                origin: back_t.scale(f(0.15) * torso_len) + back_n.scale(f(TORSO_HALF_DEPTH) * h),
                tangent: back_t,
                normal: back_n,
                length: f(0.75) * torso_len,
            },
            thigh_top: Surface {
                origin: seat_t.scale(f(THIGH_TOP_START) * h)
                    + seat_n.scale(f(THIGH_TOP_ABOVE_HIP) * h),
                tangent: seat_t,
                normal: seat_n,
                length: f(THIGH_LENGTH - THIGH_TOP_START) * h,
            },
            pelvis_back: pelvis_back - hip,
            lumbar: lumbar - hip,
            upper_back: upper_back - hip,
            chest: chest - hip,
            abdomen: abdomen - hip,
            heel: heel - knee,
            ball: ball - knee,
            toe: toe - knee,
            sole_tangent: sole_t,
            sole_normal: -sole_up,
            foot_length: foot_len,
            feet_on: if feet_on { T::one() } else { T::zero() },
            radius_head: f(HEAD_RADIUS) * h,
            radius_chest: f(CHEST_RADIUS) * h,
            radius_knee: f(KNEE_RADIUS) * h,
            radius_toe: f(TOE_RADIUS) * h,
            radius_buttock: f(BUTTOCK_RADIUS) * h,
            seat_law: law(p.seat_stiffness_n_per_m, p.seat_damping_ns_per_m, p.mu_seat),
            back_law: law(
                p.backrest_stiffness_n_per_m,
                p.backrest_damping_ns_per_m,
                p.mu_backrest,
            ),
            foot_law: law(
                p.footrest_stiffness_n_per_m,
                p.footrest_damping_ns_per_m,
                p.mu_footrest,
            ),
            floor_law: law(
                p.floor_stiffness_n_per_m,
                p.floor_damping_ns_per_m,
                p.mu_body_floor,
            ),
            obstacle_law: law(
                p.obstacle_stiffness_n_per_m,
                p.obstacle_damping_ns_per_m,
                p.mu_obstacle,
            ),
            obstacle_tabulated: false,
            lap_belt: Tether {
                anchor: lap_anchor,
                point: lap_point - hip,
                free_length: lap_len + slack,
                stiffness: p.lap_belt_stiffness_n_per_m,
                on: if flag(p.lap_belt) {
                    T::one()
                } else {
                    T::zero()
                },
            },
            shoulder_belt: Tether {
                anchor: sb_anchor,
                point: sb_point - hip,
                free_length: sb_len + slack,
                stiffness: p.shoulder_belt_stiffness_n_per_m,
                on: if flag(p.shoulder_belt) {
                    T::one()
                } else {
                    T::zero()
                },
            },
            lumbar_k: p.lumbar_stiffness_nm_per_rad,
            lumbar_c: p.lumbar_damping_nms_per_rad,
            lumbar_flex_stop: deg(p.lumbar_flexion_stop_deg),
            neck_k: p.neck_stiffness_nm_per_rad,
            neck_c: p.neck_damping_nms_per_rad,
            neck_flex_stop: deg(p.neck_flexion_stop_deg),
            knee_k: p.knee_stiffness_nm_per_rad,
            knee_c: p.knee_damping_nms_per_rad,
            // Full extension: shank in line with the thigh, 5° short of it.
            knee_ext_stop: -(f(std::f64::consts::FRAC_PI_2) - legrest)
                + f(KNEE_EXTENSION_STOP_SHORT_RAD),
            obstacle_on,
            obstacle,
            tip_threshold_g: tip_threshold_g.max(T::zero()),
            slide_threshold_g: slide_threshold_g.max(T::zero()),
            tip_angle_forward,
            tip_angle_rearward,
            occ_free: [T::one(); 6],
        }
    }
}
