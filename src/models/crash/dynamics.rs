//! Equations of motion and the fixed-step integrator.
//!
//! Wheelchair: one rigid body, coordinates (x, z, pitch) of its CG, diagonal
//! mass matrix. Occupant: a planar tree rooted at the hip joint, generalized
//! coordinates q = (x_hip, z_hip, φ_pelvis, φ_torso, φ_head, φ_shank) with
//! absolute segment angles measured from the initial posture. Its mass matrix
//! M(q) = Σ m Jᵀ J + Σ I eeᵀ is assembled from the CG Jacobians each step and
//! solved by Cholesky; velocity-product terms enter as −Σ m Jᵀ c with c the
//! centripetal acceleration of each CG. In `rigid` mode the four angles are
//! one coordinate (Matsika et al.'s single rigid occupant): the system is folded to
//! 3×3 by summing the angle rows and columns, i.e. Tᵀ M T with T mapping the
//! one angle onto the four.
//!
//! Contacts are penalty springs with dampers (stiffness in N/m, a physical
//! parameter) and Coulomb friction by an elastic stick–slip element (Cundall
//! & Strack 1979): a tangential spring of the contact's stiffness whose force
//! is capped at μN, the anchor sliding only when the cap is reached. It holds
//! a body still under any load below μN — no creep — and slides at exactly
//! μN above it. The integrator is semi-implicit (symplectic) Euler.

// Index loops and long argument lists are kept on purpose: this file is
// written shader-style so it can be diffed against its WGSL twin, which has
// no iterators or structs of borrowed state.
#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

use super::Tables;
use super::geometry::{
    CHEST_THIGH_DAMPING, CHEST_THIGH_STIFFNESS, CUSHION_BOTTOM_M, ContactLaw, ENTRY_SLACK_M, HEAD,
    JOINT_HARD_STOP_DAMPING, JOINT_HARD_STOP_STIFFNESS, KNEE_EXTENSION_STOP_SHORT_RAD,
    KNEE_FLEXION_ROM_RAD, KNEE_FLEXION_STOP_RAD, KNEE_HYPEREXTENSION_ROM_RAD, KNEE_STOP_DAMPING,
    KNEE_STOP_STIFFNESS, LUMBAR_EXTENSION_ROM_RAD, LUMBAR_EXTENSION_STOP_RAD,
    LUMBAR_FLEXION_ROM_RAD, LUMBAR_STOP_DAMPING, LUMBAR_STOP_STIFFNESS, MAX_PENETRATION_M,
    NECK_EXTENSION_ROM_RAD, NECK_EXTENSION_STOP_RAD, NECK_FLEXION_ROM_RAD, NECK_STOP_DAMPING,
    NECK_STOP_STIFFNESS, ObstacleBox, PADDED_MAX_PENETRATION_M, PELVIS, SETTLE_TAU_S, SHANK,
    SHELL_DAMPING, SHELL_STIFFNESS, Setup, Surface, TORSO, Tether,
};
use crate::num::real::{Lane, LaneCopy, LaneMask};
use crate::num::vec2::{V2, v2};

/// Number of frictional contacts, each with one stick–slip state.
pub const N_CONTACTS: usize = 25;

// Contact slots (index into `CrashState::slip`).
pub const C_REAR_WHEEL: usize = 0;
pub const C_CASTOR: usize = 1;
pub const C_PLATE_EDGE_FLOOR: usize = 2;
pub const C_BACK_TOP_FLOOR: usize = 3;
pub const C_SEAT_ISCHIAL: usize = 4;
pub const C_SEAT_THIGH: usize = 5;
pub const C_BACK_PELVIS: usize = 6;
pub const C_BACK_LUMBAR: usize = 7;
pub const C_BACK_UPPER: usize = 8;
pub const C_PLATE_HEEL: usize = 9;
pub const C_PLATE_BALL: usize = 10;
pub const C_PLATE_EDGE_SOLE: usize = 11;
/// Obstacle contacts, spheres against the box: head, chest, abdomen, knee,
/// foot, wheelchair (slots 12–17); then the box's two near-face edges
/// against the front of the torso (slots 23–24).
pub const C_OBSTACLE: usize = 12;
pub const N_OBSTACLE_SPHERES: usize = 6;
pub const C_OBSTACLE_EDGES: usize = 23;
pub const N_OBSTACLE_EDGES: usize = 2;
pub const N_OBSTACLE_PARTS: usize = N_OBSTACLE_SPHERES + N_OBSTACLE_EDGES;
/// Largest engagement of an obstacle edge in a body surface, m.
pub const MAX_EDGE_DEFLECTION_M: f64 = 0.3;
/// `CONTACT_PARTS` codes of the sphere contacts.
pub const OBSTACLE_SPHERE_CODES: [u32; N_OBSTACLE_SPHERES] = [1, 2, 3, 4, 5, 7];
/// Floor contacts of body parts: head, chest, knee, foot, pelvis.
pub const C_FLOOR: usize = 18;
pub const N_FLOOR_PARTS: usize = 5;
pub const FLOOR_PART_CODES: [u32; N_FLOOR_PARTS] = [1, 2, 4, 5, 6];

/// The integrated state of one scenario. `#[repr(C)]`, all fields `T`: the
/// WGSL kernel holds the same struct per invocation.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CrashState<T> {
    /// Wheelchair CG x, z (m) and pitch (rad).
    pub chair_q: [T; 3],
    pub chair_v: [T; 3],
    /// Hip x, z (m); pelvis, torso, head, shank angles (rad from initial).
    pub occ_q: [T; 6],
    pub occ_v: [T; 6],
    /// Elastic tangential displacement of each contact's stick–slip element, m.
    pub slip: [T; N_CONTACTS],
    /// 1 while a padded chair surface or edge contact is engaged, having
    /// been entered from its front ([`entered_depth`]); 0 otherwise.
    pub entered: [T; N_CONTACTS],
    /// Time from the pulse onset, s (negative while settling).
    pub time_s: T,
}

// SAFETY: `#[repr(C)]` with only `T` fields and arrays of `T`: no padding.
unsafe impl bytemuck::Zeroable for CrashState<f32> {}
unsafe impl bytemuck::Pod for CrashState<f32> {}
unsafe impl bytemuck::Zeroable for CrashState<f64> {}
unsafe impl bytemuck::Pod for CrashState<f64> {}

impl<T: Lane> CrashState<T> {
    /// Initial state: chair at its unloaded CG, occupant in posture, at rest.
    pub fn initial(s: &Setup<T>) -> Self {
        let z = T::zero();
        CrashState {
            chair_q: [s.chair_cg0.x, s.chair_cg0.z, z],
            chair_v: [z; 3],
            occ_q: [s.hip0.x, s.hip0.z, z, z, z, z],
            occ_v: [z; 6],
            slip: [z; N_CONTACTS],
            entered: [z; N_CONTACTS],
            time_s: -(s.dt * T::of(s.settle_steps as f64)),
        }
    }
}

impl<T: LaneCopy> LaneCopy for CrashState<T> {
    fn with_lane(self, l: usize, from: Self) -> Self {
        CrashState {
            chair_q: self.chair_q.with_lane(l, from.chair_q),
            chair_v: self.chair_v.with_lane(l, from.chair_v),
            occ_q: self.occ_q.with_lane(l, from.occ_q),
            occ_v: self.occ_v.with_lane(l, from.occ_v),
            slip: self.slip.with_lane(l, from.slip),
            entered: self.entered.with_lane(l, from.entered),
            time_s: self.time_s.with_lane(l, from.time_s),
        }
    }
}

impl<T: Lane> CrashState<T> {
    /// Lane `i`'s state.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> CrashState<T::Scalar> {
        CrashState {
            chair_q: std::array::from_fn(|j| self.chair_q[j].lane(i)),
            chair_v: std::array::from_fn(|j| self.chair_v[j].lane(i)),
            occ_q: std::array::from_fn(|j| self.occ_q[j].lane(i)),
            occ_v: std::array::from_fn(|j| self.occ_v[j].lane(i)),
            slip: std::array::from_fn(|j| self.slip[j].lane(i)),
            entered: std::array::from_fn(|j| self.entered[j].lane(i)),
            time_s: self.time_s.lane(i),
        }
    }
}

/// What one step computed, for outcomes and traces.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepReport<T> {
    pub pulse_mps2: T,
    pub occ_acc: [T; 6],
    pub chair_acc: [T; 3],
    pub seat_normal_n: T,
    pub seat_friction_n: T,
    pub back_normal_n: T,
    pub foot_normal_n: T,
    pub foot_friction_n: T,
    pub rear_wheel_n: T,
    pub castor_n: T,
    pub wheel_friction_n: T,
    pub frame_floor_n: T,
    pub lap_belt_n: T,
    pub shoulder_belt_n: T,
    pub tiedown_n: T,
    /// The chest on the thighs (a torso folded over the lap belt), N.
    pub chest_thigh_n: T,
    /// Normal force and approach speed (positive closing) of each obstacle
    /// contact; the speed is that of a part in contact or near it (0 for a
    /// sphere clear of the box).
    pub obstacle_n: [T; N_OBSTACLE_PARTS],
    pub obstacle_speed: [T; N_OBSTACLE_PARTS],
    /// `CONTACT_PARTS` code of each obstacle contact this step (a whole
    /// number, in `T` so that it can differ by lane).
    pub obstacle_part: [T; N_OBSTACLE_PARTS],
    pub floor_n: [T; N_FLOOR_PARTS],
    pub floor_speed: [T; N_FLOOR_PARTS],
    /// How far the deepest contact is past the depth it holds, m (< 0 when
    /// none is): a body part more than [`MAX_PENETRATION_M`] into the floor;
    /// a seat, backrest, footrest or table-edge contact pushed past its
    /// hold after it engaged; or a body part that entered the obstacle and
    /// left it by the far face. Any of these is a body through a surface:
    /// the run's status is `penetrated`.
    pub overrun_m: T,
    /// Force vectors on the occupant from the seat (cushion and front edge),
    /// the backrest and the footrest (plate and edge), N, model frame.
    pub seat_force: V2<T>,
    pub back_force: V2<T>,
    pub foot_force: V2<T>,
    /// Floor force vectors on the rear wheels and castors, N, and where.
    pub rear_wheel_force: V2<T>,
    pub castor_force: V2<T>,
    pub rear_wheel_at: V2<T>,
    pub castor_at: V2<T>,
    /// Position of the ischial contact along the seat from its rear, m.
    pub ischial_along_seat: T,
    /// Elastic energy stored in contacts, joints, stops and tethers, J.
    pub elastic_j: T,
    /// Kinetic energy of occupant and chair in the vehicle frame, J, and
    /// their momentum, kg m/s: the energy audit's inputs
    /// ([`kinetic_and_momentum`]).
    pub kinetic_j: T,
    pub momentum: V2<T>,
}

/// An occupant point with its Jacobian: translation plus up to two angle
/// columns (index into q, lever vector); unused columns carry a zero lever.
#[derive(Clone, Copy)]
struct OccPoint<T> {
    p: V2<T>,
    v: V2<T>,
    a1: usize,
    w1: V2<T>,
    a2: usize,
    w2: V2<T>,
}

/// (cos, sin) of the angles a state turns its bodies by: the four segment
/// angles (pelvis, torso, head, shank) and the chair pitch. Computed once
/// per state: the step and the outcome tracker share them.
#[derive(Clone, Copy, Debug)]
pub struct Trig<T> {
    pub occ: [(T, T); 4],
    pub chair: (T, T),
}

impl<T: Lane> Trig<T> {
    #[inline(always)]
    pub fn of(st: &CrashState<T>) -> Self {
        let q = &st.occ_q;
        let pitch = st.chair_q[2];
        Trig {
            occ: [
                q[2].cos_sin(),
                q[3].cos_sin(),
                q[4].cos_sin(),
                q[5].cos_sin(),
            ],
            chair: pitch.cos_sin(),
        }
    }
}

/// The fields of a [`StepReport`] the outcome tracker reads: the pulse,
/// the occupant's accelerations and the
/// obstacle and floor contacts (with the deepest overrun). Copied out of the step's report by name,
/// so that in the batch step the rest of the report (a few kB of lanes) is
/// dropped instead of stored every step.
#[derive(Clone, Copy, Debug, Default)]
pub struct TrackedReport<T> {
    pub pulse_mps2: T,
    pub occ_acc: [T; 6],
    pub obstacle_n: [T; N_OBSTACLE_PARTS],
    pub obstacle_speed: [T; N_OBSTACLE_PARTS],
    pub obstacle_part: [T; N_OBSTACLE_PARTS],
    pub floor_n: [T; N_FLOOR_PARTS],
    pub floor_speed: [T; N_FLOOR_PARTS],
    pub overrun_m: T,
    pub kinetic_j: T,
    pub momentum: V2<T>,
}

impl<T: Lane> TrackedReport<T> {
    #[inline(always)]
    pub fn of(r: &StepReport<T>) -> Self {
        TrackedReport {
            pulse_mps2: r.pulse_mps2,
            occ_acc: r.occ_acc,
            obstacle_n: r.obstacle_n,
            obstacle_speed: r.obstacle_speed,
            obstacle_part: r.obstacle_part,
            floor_n: r.floor_n,
            floor_speed: r.floor_speed,
            overrun_m: r.overrun_m,
            kinetic_j: r.kinetic_j,
            momentum: r.momentum,
        }
    }
}

/// Per-step kinematics of the occupant: rotated joint offsets and the hip.
struct OccFrame<T> {
    hip: V2<T>,
    hip_v: V2<T>,
    /// (cos, sin) of each segment angle.
    cs: [(T, T); 4],
    omega: [T; 4],
    neck: V2<T>,
    knee: V2<T>,
}

impl<T: Lane> OccFrame<T> {
    /// From the state's coordinates and (cos, sin) of its segment angles.
    #[inline(always)]
    fn new(s: &Setup<T>, q: &[T; 6], v: &[T; 6], cs: [(T, T); 4]) -> Self {
        OccFrame {
            hip: v2(q[0], q[1]),
            hip_v: v2(v[0], v[1]),
            neck: s.neck.rot(cs[TORSO].0, cs[TORSO].1),
            knee: s.knee.rot(cs[PELVIS].0, cs[PELVIS].1),
            cs,
            omega: [v[2], v[3], v[4], v[5]],
        }
    }

    /// A point fixed to segment `seg`, `r` relative to the segment origin
    /// (hip for pelvis and torso, neck for head, knee for shank).
    #[inline(always)]
    fn point(&self, seg: usize, r: V2<T>) -> OccPoint<T> {
        let (c, s) = self.cs[seg];
        let rr = r.rot(c, s);
        let (base, a1, w1) = match seg {
            HEAD => (self.hip + self.neck, 3, self.neck.perp()),
            SHANK => (self.hip + self.knee, 2, self.knee.perp()),
            _ => (self.hip, 2 + seg, V2::zero()),
        };
        let a2 = 2 + seg;
        let w2 = rr.perp();
        OccPoint {
            p: base + rr,
            v: self.hip_v + w1 * self.omega[a1 - 2] + w2 * self.omega[seg],
            a1,
            w1,
            a2,
            w2,
        }
    }
}

/// Chair kinematics for the step.
struct ChairFrame<T> {
    cg: V2<T>,
    v: V2<T>,
    omega: T,
    c: T,
    s: T,
}

impl<T: Lane> ChairFrame<T> {
    #[inline(always)]
    fn point(&self, r: V2<T>) -> (V2<T>, V2<T>, V2<T>) {
        let rr = r.rot(self.c, self.s);
        let w = rr.perp();
        (self.cg + rr, self.v + w * self.omega, w)
    }
    /// Velocity of the chair material point at world position `p`, and its lever.
    #[inline(always)]
    fn at(&self, p: V2<T>) -> (V2<T>, V2<T>) {
        let w = (p - self.cg).perp();
        (self.v + w * self.omega, w)
    }
    #[inline(always)]
    fn surface(&self, surf: &Surface<T>) -> (V2<T>, V2<T>, V2<T>) {
        let o = self.cg + surf.origin.rot(self.c, self.s);
        (
            o,
            surf.tangent.rot(self.c, self.s),
            surf.normal.rot(self.c, self.s),
        )
    }
}

/// Generalized force accumulators.
#[derive(Clone, Copy)]
struct Forces<T> {
    occ: [T; 6],
    chair: [T; 3],
    elastic: T,
    /// How far the deepest contact is past the depth it holds, m
    /// ([`StepReport::overrun_m`]).
    overrun_m: T,
}

impl<T: Lane> Forces<T> {
    #[inline(always)]
    fn on_occ(&mut self, pt: &OccPoint<T>, f: V2<T>) {
        self.occ[0] = self.occ[0] + f.x;
        self.occ[1] = self.occ[1] + f.z;
        self.occ[pt.a1] = self.occ[pt.a1] + pt.w1.dot(f);
        self.occ[pt.a2] = self.occ[pt.a2] + pt.w2.dot(f);
    }
    /// [`Forces::on_occ`] in the lanes where `m` (a scalar: when `m`).
    #[inline(always)]
    fn on_occ_where(&mut self, m: T::Mask, pt: &OccPoint<T>, f: V2<T>) {
        let mut with = *self;
        with.on_occ(pt, f);
        for i in 0..6 {
            self.occ[i] = T::select(m, with.occ[i], self.occ[i]);
        }
    }
    /// [`Forces::on_chair`] in the lanes where `m`.
    #[inline(always)]
    fn on_chair_where(&mut self, m: T::Mask, w: V2<T>, f: V2<T>) {
        let mut with = *self;
        with.on_chair(w, f);
        for i in 0..3 {
            self.chair[i] = T::select(m, with.chair[i], self.chair[i]);
        }
    }
    #[inline(always)]
    fn on_chair(&mut self, w: V2<T>, f: V2<T>) {
        self.chair[0] = self.chair[0] + f.x;
        self.chair[1] = self.chair[1] + f.z;
        self.chair[2] = self.chair[2] + w.dot(f);
    }
}

/// Penalty normal force and stick–slip friction for a contact of depth
/// `depth` (m, > 0 penetrating), closing rate `depth_rate` (m/s) and
/// tangential sliding velocity `vt` (m/s). Returns (N ≥ 0, F_t along the
/// tangent) and updates the element's elastic displacement `slip`.
/// `PADDED` (the seat and backrest) adds the padding's densification past
/// [`CUSHION_BOTTOM_M`] ([`SHELL_STIFFNESS`], [`SHELL_DAMPING`]); every other
/// contact is the plain law, with no work for the padding in its step.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn contact_force<T: Lane, const PADDED: bool>(
    depth: T,
    depth_rate: T,
    vt: T,
    law: &ContactLaw<T>,
    max_depth: T,
    slip: &mut T,
    dt: T,
    elastic: &mut T,
) -> (T, T) {
    let z = T::zero();
    let off = depth.le(z) | depth.gt(max_depth);
    if off.all() {
        *slip = z;
        return (z, z);
    }
    let k = law.stiffness;
    let mut normal = k * depth + law.damping * depth_rate;
    let mut densified = z;
    if PADDED {
        let bottomed = (depth - T::of(CUSHION_BOTTOM_M)).max(z);
        // The densification's damping acts only while the padding is
        // compressed through, and only where the padding damps too (a
        // contact with no damping, as in the energy check, stays
        // conservative).
        let shell_k = T::of(SHELL_STIFFNESS);
        let shell_c = T::select(
            bottomed.gt(z) & law.damping.gt(z),
            shell_k * T::of(SHELL_DAMPING / SHELL_STIFFNESS),
            z,
        );
        normal = normal + (shell_k * bottomed * bottomed + shell_c * depth_rate);
        densified = shell_k * bottomed * bottomed * bottomed * T::of(1.0 / 3.0);
    }
    let normal = normal.max(z);
    let cap = law.mu * normal;
    let u = *slip + vt * dt;
    let trial = -k * u - law.damping * vt;
    let ft = trial.max(-cap).min(cap);
    // Sliding: re-anchor so the spring alone carries the capped force.
    let anchored = T::choose(trial.abs().gt(cap), || -ft / k, || u);
    let half = T::of(0.5);
    let mut stored = *elastic + half * k * (depth * depth + anchored * anchored);
    if PADDED {
        stored = stored + densified;
    }
    // Lanes out of contact (none, for a scalar past the return above).
    *slip = T::select(off, z, anchored);
    *elastic = T::select(off, *elastic, stored);
    (T::select(off, z, normal), T::select(off, z, ft))
}

/// The depth a padded chair surface or edge contact (seat, backrest, seat
/// edge) acts with, and whether it is engaged (`entered`, kept in the
/// state): it engages only from its front,
/// at a depth one step of approach gives (twice the closing rate times dt,
/// plus [`ENTRY_SLACK_M`]), then holds while the point stays in it, down to
/// `max_depth`. A point that arrives already deep (across the surface's
/// end, or from behind it: a body part behind a chair gone over) is on the
/// far side and meets nothing, where a penalty law met it with its whole
/// depth's force at once (issue 11: 640 kN from the backrest padding in one
/// step, 9 kJ made in a rail-reference run). −1 when not engaged. The thin
/// contacts (footrest plate and edge) keep the plain rule: their linear law
/// carries at most `stiffness × MAX_PENETRATION_M` and the end of a sole
/// or plate is a face the other meets, which this rule would drop (the
/// feet then left the plate in the ISO 7176-19 rebound).
///
/// An engaged contact pushed past `max_depth` lets go: the point has gone
/// through the surface, which `overrun_m` records (issue 11: the status is
/// then `penetrated`, where before the run went on as ok).
#[inline(always)]
fn entered_depth<T: Lane>(
    depth: T,
    closing: T,
    max_depth: T,
    dt: T,
    entered: &mut T,
    overrun_m: &mut T,
) -> T {
    let z = T::zero();
    let was = entered.gt(T::of(0.5));
    let from_front = depth.le(T::of(2.0) * closing.max(z) * dt + T::of(ENTRY_SLACK_M));
    let engaged = depth.gt(z) & depth.le(max_depth) & (was | from_front);
    *overrun_m = overrun_m.max(through_m(was, depth, max_depth));
    *entered = T::select(engaged, T::one(), z);
    T::select(engaged, depth, -T::one())
}

/// A thin contact (footrest plate and its edge) keeps the plain rule; its
/// `entered` slot only remembers that it engaged, so that a point pushed
/// through the plate (engaged, then past `max_depth`) is told from one that
/// meets it across its end.
#[inline(always)]
fn thin_held<T: Lane>(depth: T, max_depth: T, entered: &mut T, overrun_m: &mut T) {
    let was = entered.gt(T::of(0.5));
    *overrun_m = overrun_m.max(through_m(was, depth, max_depth));
    let engaged = depth.gt(T::zero()) & depth.le(max_depth);
    *entered = T::select(engaged, T::one(), T::zero());
}

/// How far past `max_depth` a contact that was engaged (`was`) now is, m;
/// −1 when it was not engaged or still holds.
#[inline(always)]
fn through_m<T: Lane>(was: T::Mask, depth: T, max_depth: T) -> T {
    T::select(was & depth.gt(max_depth), depth - max_depth, -T::one())
}

/// How deep a contact holds: a padded surface (seat, backrest) is thick,
/// a thin one's far side lies past `MAX_PENETRATION_M`.
const fn hold_depth_m(padded: bool) -> f64 {
    if padded {
        PADDED_MAX_PENETRATION_M
    } else {
        MAX_PENETRATION_M
    }
}

/// One contact's result: normal force, friction force (along the surface
/// tangent), the force vector on the occupant, and where along the surface.
#[derive(Clone, Copy)]
struct Hit<T> {
    normal: T,
    friction: T,
    force: V2<T>,
    along: T,
}

/// Contact of an occupant point with a chair surface.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn chair_surface_contact<T: Lane, const PADDED: bool>(
    chair: &ChairFrame<T>,
    surf: &Surface<T>,
    pt: &OccPoint<T>,
    law: &ContactLaw<T>,
    enable: T,
    slip: &mut T,
    entered: &mut T,
    dt: T,
    f: &mut Forces<T>,
) -> Hit<T> {
    let (o, t, n) = chair.surface(surf);
    let rel = pt.p - o;
    let along = rel.dot(t);
    let inside = along.ge(T::zero()) & along.le(surf.length);
    let depth = T::choose(inside & enable.gt(T::zero()), || -rel.dot(n), || -T::one());
    let (vc, wc) = chair.at(pt.p);
    let vrel = pt.v - vc;
    let hold = T::of(hold_depth_m(PADDED));
    let depth = if PADDED {
        entered_depth(depth, -vrel.dot(n), hold, dt, entered, &mut f.overrun_m)
    } else {
        thin_held(depth, hold, entered, &mut f.overrun_m);
        depth
    };
    let (nf, ft) = contact_force::<T, PADDED>(
        depth,
        -vrel.dot(n),
        vrel.dot(t),
        law,
        T::of(hold_depth_m(PADDED)),
        slip,
        dt,
        &mut f.elastic,
    );
    let force = n * nf + t * ft;
    f.on_occ(pt, force);
    f.on_chair(wc, -force);
    Hit {
        normal: nf,
        friction: ft,
        force,
        along,
    }
}

/// A chair edge (point `edge`, chair-fixed) against a flat face of an occupant
/// segment (from `origin` along `tangent` for `length`, outward `normal`, all
/// in the segment's initial frame).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn edge_contact<T: Lane, const PADDED: bool>(
    chair: &ChairFrame<T>,
    edge: V2<T>,
    fr: &OccFrame<T>,
    seg: usize,
    origin: V2<T>,
    tangent: V2<T>,
    normal: V2<T>,
    length: T,
    law: &ContactLaw<T>,
    enable: T,
    slip: &mut T,
    entered: &mut T,
    dt: T,
    f: &mut Forces<T>,
) -> Hit<T> {
    let (edge_p, edge_v, edge_w) = chair.point(edge);
    let face = Surface {
        origin,
        tangent,
        normal,
        length,
    };
    let probe = face_probe(fr, seg, &face, edge_p, enable);
    let vrel = edge_v - probe.point.v;
    let hold = T::of(hold_depth_m(PADDED));
    let depth = if PADDED {
        entered_depth(
            probe.depth,
            -vrel.dot(probe.normal),
            hold,
            dt,
            entered,
            &mut f.overrun_m,
        )
    } else {
        thin_held(probe.depth, hold, entered, &mut f.overrun_m);
        probe.depth
    };
    let (nf, ft) = contact_force::<T, PADDED>(
        depth,
        -vrel.dot(probe.normal),
        vrel.dot(probe.tangent),
        law,
        T::of(hold_depth_m(PADDED)),
        slip,
        dt,
        &mut f.elastic,
    );
    let force = probe.normal * nf + probe.tangent * ft;
    f.on_chair(edge_w, force);
    f.on_occ(&probe.point, -force);
    // Reported as acting on the occupant, like the surface contacts.
    Hit {
        normal: nf,
        friction: -ft,
        force: -force,
        along: probe.along,
    }
}

/// Where a point `p` lies against a flat face of an occupant segment (given
/// in the segment's initial frame): penetration depth (−1 when off the face
/// or disabled), the face's current normal and tangent, how far along it,
/// and the segment's material point under `p` (with its Jacobian).
struct FaceProbe<T> {
    depth: T,
    normal: V2<T>,
    tangent: V2<T>,
    along: T,
    point: OccPoint<T>,
}

#[inline(always)]
fn face_probe<T: Lane>(
    fr: &OccFrame<T>,
    seg: usize,
    face: &Surface<T>,
    p: V2<T>,
    enable: T,
) -> FaceProbe<T> {
    let z = T::zero();
    let (c, s) = fr.cs[seg];
    let tangent = face.tangent.rot(c, s);
    let normal = face.normal.rot(c, s);
    let o = fr.point(seg, face.origin);
    let rel = p - o.p;
    let along = rel.dot(tangent);
    let on_face = along.ge(z) & along.le(face.length) & enable.gt(z);
    let depth = T::choose(on_face, || -rel.dot(normal), || -T::one());
    let under = fr.point(
        seg,
        face.origin + face.tangent * along.max(z).min(face.length),
    );
    FaceProbe {
        depth,
        normal,
        tangent,
        along,
        point: OccPoint { p, ..under },
    }
}

/// Sphere (centre `c`, radius `r`) against the axis-aligned box: depth,
/// outward normal, and how far it has gone through (m, −1 when it has not).
/// Outside, the exact signed distance. Inside, the depth below the face the
/// centre came in by, which `entered` remembers (0: clear of the box last
/// step; 1 + k: outside, beyond face k most; 5 + k: inside, entered by face
/// k; faces −x, +x, −z, +z). The nearest face instead, as before, pushed a
/// centre past the middle of a thin table out through its far side (issue
/// 11: a chair and occupant went 10 m through a soft table, status ok). A
/// centre that was inside and leaves across the face opposite its entry
/// face has gone through the obstacle: `overrun` is how far past that face.
#[inline(always)]
fn box_depth<T: Lane>(c: V2<T>, r: T, b: &ObstacleBox<T>, entered: &mut T) -> (T, V2<T>, T) {
    let z = T::zero();
    let q = v2(c.x.max(b.x0).min(b.x1), c.z.max(b.z0).min(b.z1));
    let d = c - q;
    let dist = d.norm();
    let outside = dist.gt(T::of(1e-9));
    let faces = [c.x - b.x0, b.x1 - c.x, c.z - b.z0, b.z1 - c.z];
    let normals = [
        v2(-T::one(), z),
        v2(T::one(), z),
        v2(z, -T::one()),
        v2(z, T::one()),
    ];
    // The first face of least inward distance (strict `<`, as an index
    // search): inside, the nearest face; outside, the one the centre is
    // beyond most.
    let mut best = faces[0];
    let mut best_k = z;
    for (i, face) in faces.iter().enumerate().skip(1) {
        let nearer = face.lt(best);
        best = T::select(nearer, *face, best);
        best_k = T::select(nearer, T::of(i as f64), best_k);
    }
    let prev = *entered;
    let was_inside = prev.gt(T::of(4.5));
    let apart = || (r - dist, d * (T::one() / dist));
    // The common case near the box: outside it, and outside it last step
    // too (no entry face to look up, nothing gone through).
    if outside.all() && !was_inside.any() {
        *entered = best_k + T::one();
        let (depth, normal) = apart();
        return (depth, normal, -T::one());
    }
    // The face the centre came in by: the one it was beyond most last step,
    // or held while inside; with no memory (inside from the start), the
    // nearest.
    let entry_k = T::select(
        was_inside,
        prev - T::of(5.0),
        T::select(prev.gt(T::of(0.5)), prev - T::one(), best_k),
    );
    let mut entry_face = z;
    let mut entry_normal = v2(z, z);
    let mut opposite_face = z;
    for i in 0..4 {
        let is = (entry_k - T::of(i as f64)).abs().lt(T::of(0.5));
        entry_face = T::select(is, faces[i], entry_face);
        entry_normal = V2::select(is, normals[i], entry_normal);
        let is_opposite = (entry_k - T::of((i ^ 1) as f64)).abs().lt(T::of(0.5));
        opposite_face = T::select(is_opposite, faces[i], opposite_face);
    }
    let overrun = T::select(
        outside & was_inside & opposite_face.lt(z),
        -opposite_face,
        -T::one(),
    );
    *entered = T::select(outside, best_k + T::one(), entry_k + T::of(5.0));
    let inside_depth = r + entry_face;
    if !outside.any() {
        return (inside_depth, entry_normal, overrun);
    }
    let (depth, normal) = apart();
    (
        T::select(outside, depth, inside_depth),
        V2::select(outside, normal, entry_normal),
        overrun,
    )
}

/// Whether a sphere (centre `c`, radius `r`) is certainly clear of the box:
/// the squared distance of its centre from the box exceeds (1.01 r)², so
/// [`box_depth`] would give a depth r − |d| ≤ 0 (√ is correctly rounded
/// and monotone, and the margin covers the rounding of r²), and it is
/// finite, so that depth's contact adds exactly nothing: a zero force along
/// a finite normal on a finite lever.
#[inline(always)]
fn box_clear<T: Lane>(c: V2<T>, r: T, b: &ObstacleBox<T>) -> T::Mask {
    let q = v2(c.x.max(b.x0).min(b.x1), c.z.max(b.z0).min(b.z1));
    let d = c - q;
    let d2 = d.dot(d);
    d2.gt(r * r * T::of(1.0201)) & d2.lt(T::infinity())
}

/// Force–deflection law: linear, or the tabulated CSV law (linear
/// interpolation, extrapolated with the last slope).
#[inline(always)]
fn obstacle_elastic<T: Lane>(depth: T, s: &Setup<T>, tables: &Tables<T::Scalar>) -> T {
    if !s.obstacle_tabulated {
        return s.obstacle_law.stiffness * depth;
    }
    let d = &tables.law_deflection_m;
    let fo = &tables.law_force_n;
    let n = d.len();
    // A table search per lane: lanes stop at different rows.
    T::from_fn(|lane| {
        let depth = depth.lane(lane);
        let mut i = 1;
        while i < n - 1 && d[i] < depth {
            i += 1;
        }
        let slope = (fo[i] - fo[i - 1]) / (d[i] - d[i - 1]);
        fo[i - 1] + slope * (depth - d[i - 1])
    })
}

/// Tension-only spring from a vehicle anchor to a body point, damped more
/// while it shortens than while it stretches; returns the force on the body
/// and the tension.
#[inline(always)]
fn tether_force<T: Lane>(t: &Tether<T>, p: V2<T>, v: V2<T>, elastic: &mut T) -> (V2<T>, T) {
    let d = t.anchor - p;
    let len = d.norm().max(T::of(1e-9));
    let u = d * (T::one() / len);
    let stretch = len - t.free_length;
    let slack = stretch.le(T::zero()) | t.on.le(T::zero());
    if slack.all() {
        return (V2::zero(), T::zero());
    }
    let rate = -v.dot(u);
    // Webbing returns far less energy than it takes: damped harder while
    // it shortens (see BELT_UNLOADING_DAMPING).
    let c = T::select(
        rate.lt(T::zero()),
        T::of(super::geometry::BELT_UNLOADING_DAMPING),
        T::of(super::geometry::BELT_DAMPING),
    );
    let tension = (t.stiffness * stretch + c * rate).max(T::zero());
    let stored = *elastic + T::of(0.5) * t.stiffness * stretch * stretch;
    *elastic = T::select(slack, *elastic, stored);
    let tension = T::select(slack, T::zero(), tension);
    (V2::select(slack, V2::zero(), u * tension), tension)
}

/// Joint torque: linear spring and damper about the seated posture plus
/// one-sided stops. Returns (torque on the distal segment, elastic energy).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn joint_torque<T: Lane>(
    theta: T,
    omega: T,
    k: T,
    c: T,
    stops: [T; 2],
    ks: T,
    cs: T,
    range: [T; 2],
) -> (T, T) {
    let [flex, ext] = stops;
    let mut tau = -k * theta - c * omega;
    let mut e = T::of(0.5) * k * theta * theta;
    one_sided_stops(&mut tau, &mut e, theta, omega, [flex, ext], ks, cs);
    // The end of the range of motion: a hard stop (geometry.rs
    // JOINT_HARD_STOP_STIFFNESS) that the soft one cannot let the joint
    // pass.
    let (kh, ch) = (
        T::of(JOINT_HARD_STOP_STIFFNESS),
        T::of(JOINT_HARD_STOP_DAMPING),
    );
    one_sided_stops(&mut tau, &mut e, theta, omega, range, kh, ch);
    (tau, e)
}

/// Adds a pair of one-sided stops at `[flex, ext]` (stiffness `ks`,
/// damping `cs` resisting only) to a joint's torque and stored energy.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn one_sided_stops<T: Lane>(
    tau: &mut T,
    e: &mut T,
    theta: T,
    omega: T,
    [flex, ext]: [T; 2],
    ks: T,
    cs: T,
) {
    let (z, half) = (T::zero(), T::of(0.5));
    let over = theta - flex;
    let past_flex = over.gt(z);
    if past_flex.any() {
        *tau = T::select(past_flex, *tau + (-ks * over - cs * omega).min(z), *tau);
        *e = T::select(past_flex, *e + half * ks * over * over, *e);
    }
    let under = theta - ext;
    let past_ext = under.lt(z);
    if past_ext.any() {
        *tau = T::select(past_ext, *tau + (-ks * under - cs * omega).max(z), *tau);
        *e = T::select(past_ext, *e + half * ks * under * under, *e);
    }
}

/// Factors the symmetric positive definite `m` in place by Cholesky: its
/// lower triangle becomes L with m = L Lᵀ (N ≤ 6, as in the WGSL twin),
/// except that the diagonal holds the reciprocals 1/L[j][j], which the
/// factor computes anyway (for the column below) and the solve multiplies
/// by. The upper triangle is left as it was.
///
/// Column by column with compile-time indices: every loop has a constant
/// trip count, so the factor unrolls and the matrix stays in registers
/// (a loop over a runtime `j` kept it in memory). The arithmetic and its
/// order are the plain `for j in 0..N` loop's.
#[inline(always)]
fn cholesky_factor<T: Lane, const N: usize>(m: &mut [[T; N]; N]) {
    const { assert!(N <= 6) };
    cholesky_column::<T, N, 0>(m);
    cholesky_column::<T, N, 1>(m);
    cholesky_column::<T, N, 2>(m);
    cholesky_column::<T, N, 3>(m);
    cholesky_column::<T, N, 4>(m);
    cholesky_column::<T, N, 5>(m);
}

/// Column `J` of [`cholesky_factor`] (nothing when `J ≥ N`).
#[inline(always)]
fn cholesky_column<T: Lane, const N: usize, const J: usize>(m: &mut [[T; N]; N]) {
    if J >= N {
        return;
    }
    let mut d = m[J][J];
    for k in 0..J {
        d = d - m[J][k] * m[J][k];
    }
    let d = d.max(T::of(1e-12)).sqrt();
    let inv = T::one() / d;
    m[J][J] = inv;
    for i in (J + 1)..N {
        let mut s = m[i][J];
        for k in 0..J {
            s = s - m[i][k] * m[J][k];
        }
        m[i][J] = s * inv;
    }
}

/// Solves `L Lᵀ x = b` in place for the factor L of [`cholesky_factor`]:
/// forward substitution for rows 0, 1, …, then back substitution for rows
/// N − 1, …, 0 (unrolled like the factor).
///
/// The model's M has M[1][0] = +0 (the x and z translations are decoupled:
/// their block is m I; folded and pinned systems keep the zero), so
/// L[1][0] = +0 · (1/L[0][0]) = +0 and its two terms, L[1][0]·y₀ in row 1
/// and L[1][0]·x₁ in row 0, are ±0 whenever the other factor is finite.
/// They are skipped then: subtracting ±0 leaves a value that is not −0
/// unchanged, and the right-hand sides b₀, b₁ (force sums that start from
/// +0) and y₀ = b₀/L[0][0] are never −0. That takes row 1's dependence on
/// row 0 (both ways) out of the solve's divide chain.
///
/// Each row ends with a multiply by the stored 1/L[i][i] rather than a
/// divide by L[i][i]: the divides were on the step's critical path (twelve
/// in a chain). s·(1/d) may differ from s/d in the last bit (relative
/// difference below 2 ulp), which is the one change of rounding in the
/// step; the entries of L below the diagonal were always s·(1/d).
#[inline(always)]
fn cholesky_solve<T: Lane, const N: usize>(m: &[[T; N]; N], b: &mut [T; N]) {
    const { assert!(N <= 6) };
    forward_row::<T, N, 0>(m, b);
    forward_row::<T, N, 1>(m, b);
    forward_row::<T, N, 2>(m, b);
    forward_row::<T, N, 3>(m, b);
    forward_row::<T, N, 4>(m, b);
    forward_row::<T, N, 5>(m, b);
    back_row::<T, N, 5>(m, b);
    back_row::<T, N, 4>(m, b);
    back_row::<T, N, 3>(m, b);
    back_row::<T, N, 2>(m, b);
    back_row::<T, N, 1>(m, b);
    back_row::<T, N, 0>(m, b);
}

/// Row `I` of the forward substitution L y = b (nothing when `I ≥ N`).
#[inline(always)]
fn forward_row<T: Lane, const N: usize, const I: usize>(m: &[[T; N]; N], b: &mut [T; N]) {
    if I >= N {
        return;
    }
    let mut s = b[I];
    for k in 0..I {
        // L[1][0] = +0 (see `cholesky_solve`): nothing to subtract.
        if I == 1 && k == 0 {
            let skip = b[0].is_finite();
            s = T::choose(skip, || s, || s - m[I][k] * b[k]);
            continue;
        }
        s = s - m[I][k] * b[k];
    }
    b[I] = s * m[I][I];
}

/// Row `I` of the back substitution Lᵀ x = y (nothing when `I ≥ N`).
#[inline(always)]
fn back_row<T: Lane, const N: usize, const I: usize>(m: &[[T; N]; N], b: &mut [T; N]) {
    if I >= N {
        return;
    }
    let mut s = b[I];
    for k in (I + 1)..N {
        // L[1][0] = +0 (see `cholesky_solve`): nothing to subtract.
        if I == 0 && k == 1 {
            let skip = b[1].is_finite();
            s = T::choose(skip, || s, || s - m[k][I] * b[k]);
            continue;
        }
        s = s - m[k][I] * b[k];
    }
    b[I] = s * m[I][I];
}

/// CG of each segment as an occupant point (position, velocity, Jacobian).
#[inline(always)]
fn segment_cgs<T: Lane>(s: &Setup<T>, fr: &OccFrame<T>) -> [OccPoint<T>; 4] {
    [
        fr.point(PELVIS, s.cg[PELVIS]),
        fr.point(TORSO, s.cg[TORSO]),
        fr.point(HEAD, s.cg[HEAD]),
        fr.point(SHANK, s.cg[SHANK]),
    ]
}

/// Kinetic energy (J) and momentum (kg m/s) of occupant and chair in the
/// vehicle frame, from the segment CG velocities `cgs` and the chair's:
/// Σ ½ m |v|² + ½ I ω² (the same as ½ vᵀ M v, without the matrix).
#[inline(always)]
fn kinetic_and_momentum<T: Lane>(
    s: &Setup<T>,
    cgs: &[OccPoint<T>; 4],
    fr: &OccFrame<T>,
    chair: &ChairFrame<T>,
) -> (T, V2<T>) {
    let half = T::of(0.5);
    let mut kinetic =
        half * (s.chair_mass * chair.v.dot(chair.v) + s.chair_inertia * chair.omega * chair.omega);
    let mut momentum = chair.v.scale(s.chair_mass);
    for seg in 0..4 {
        let v = cgs[seg].v;
        let w = fr.omega[seg];
        kinetic = kinetic + half * (s.seg_mass[seg] * v.dot(v) + s.seg_inertia[seg] * w * w);
        momentum += v.scale(s.seg_mass[seg]);
    }
    (kinetic, momentum)
}

/// The occupant mass matrix at q, M = Σ m Jᵀ J + Σ I eeᵀ, from the segment
/// CG Jacobians `cgs` ([`segment_cgs`]).
#[inline(always)]
fn occupant_inertia<T: Lane>(s: &Setup<T>, cgs: &[OccPoint<T>; 4]) -> [[T; 6]; 6] {
    let z = T::zero();
    let mut m = [[z; 6]; 6];
    // Segment by segment in order, each a call with a constant `seg`: the
    // column indices are then constants and M stays in registers.
    segment_inertia(s, PELVIS, &cgs[PELVIS], &mut m);
    segment_inertia(s, TORSO, &cgs[TORSO], &mut m);
    segment_inertia(s, HEAD, &cgs[HEAD], &mut m);
    segment_inertia(s, SHANK, &cgs[SHANK], &mut m);
    for i in 0..6 {
        for j in 0..i {
            m[i][j] = m[j][i];
        }
    }
    // The angle block was filled symmetrically above; this mirrors rows 0–1.
    m
}

/// Segment `seg`'s term of [`occupant_inertia`]: m Jᵀ J + I eeᵀ.
#[inline(always)]
fn segment_inertia<T: Lane>(s: &Setup<T>, seg: usize, pt: &OccPoint<T>, m: &mut [[T; 6]; 6]) {
    let ms = s.seg_mass[seg];
    let cols = [(pt.a1, pt.w1), (pt.a2, pt.w2)];
    m[0][0] = m[0][0] + ms;
    m[1][1] = m[1][1] + ms;
    for &(a, w) in &cols {
        m[0][a] = m[0][a] + ms * w.x;
        m[1][a] = m[1][a] + ms * w.z;
        for &(a2, w2) in &cols {
            m[a][a2] = m[a][a2] + ms * w.dot(w2);
        }
    }
    m[seg + 2][seg + 2] = m[seg + 2][seg + 2] + s.seg_inertia[seg];
}

/// Adds the velocity-product forces at (q, v) and the body-load forces for
/// load per unit mass `b` (gravity + crash pulse) into `q_force`.
#[inline(always)]
fn occupant_loads<T: Lane>(
    s: &Setup<T>,
    fr: &OccFrame<T>,
    cgs: &[OccPoint<T>; 4],
    b: V2<T>,
    q_force: &mut [T; 6],
) {
    // In segment order, unrolled like `occupant_inertia`.
    segment_load(s, fr, PELVIS, &cgs[PELVIS], b, q_force);
    segment_load(s, fr, TORSO, &cgs[TORSO], b, q_force);
    segment_load(s, fr, HEAD, &cgs[HEAD], b, q_force);
    segment_load(s, fr, SHANK, &cgs[SHANK], b, q_force);
}

/// Segment `seg`'s term of [`occupant_loads`].
#[inline(always)]
fn segment_load<T: Lane>(
    s: &Setup<T>,
    fr: &OccFrame<T>,
    seg: usize,
    pt: &OccPoint<T>,
    b: V2<T>,
    q_force: &mut [T; 6],
) {
    let ms = s.seg_mass[seg];
    // Centripetal acceleration of the CG: −Σ ω² r over the chain's arms
    // (the lever w is perp(r), so r = −perp(w)).
    let w1r = v2(-pt.w1.z, pt.w1.x);
    let w2r = v2(-pt.w2.z, pt.w2.x);
    let o1 = fr.omega[pt.a1 - 2];
    let o2 = fr.omega[pt.a2 - 2];
    let centripetal = (w1r * (o1 * o1) + w2r * (o2 * o2)) * (-T::one());
    let load = (b - centripetal) * ms;
    q_force[0] = q_force[0] + load.x;
    q_force[1] = q_force[1] + load.z;
    q_force[pt.a1] = q_force[pt.a1] + pt.w1.dot(load);
    q_force[pt.a2] = q_force[pt.a2] + pt.w2.dot(load);
}

/// One scenario's body load per unit mass at time `t` (model frame, m/s²),
/// and the pulse value.
#[inline(always)]
pub fn body_load<T: Lane>(s: &Setup<T>, t: T, tables: &Tables<T::Scalar>) -> (V2<T>, T) {
    // Lane by lane: the pulse shapes are branches on the time.
    let a = T::from_fn(|i| {
        let t = t.lane(i);
        if t >= <T::Scalar as num_traits::Zero>::zero() {
            s.pulse.lane(i).at(t, tables)
        } else {
            <T::Scalar as num_traits::Zero>::zero()
        }
    });
    (s.gravity + v2(s.facing * a, T::zero()), a)
}

/// Computes forces and accelerations at the current state.
pub fn accelerations<T: Lane>(
    s: &Setup<T>,
    st: &mut CrashState<T>,
    tables: &Tables<T::Scalar>,
) -> StepReport<T> {
    let trig = Trig::of(st);
    accelerations_at(s, st, tables, &trig)
}

/// A chair point `r` (chair frame) on the floor: its normal and friction
/// forces, applied to the chair. A function, not a closure, so that it can
/// be always inlined: out of line (as the closure was, called four times)
/// it was compiled for the baseline's SSE2, not the batch step's AVX2 or
/// AVX-512, and ran at half width.
#[inline(always)]
fn chair_floor_contact<T: Lane>(
    chair: &ChairFrame<T>,
    dt: T,
    r: V2<T>,
    law: &ContactLaw<T>,
    slip: &mut T,
    f: &mut Forces<T>,
    el: &mut T,
) -> (T, T) {
    let (p, v, w) = chair.point(r);
    let (n, ft) = contact_force::<T, false>(-p.z, -v.z, v.x, law, T::of(1e3), slip, dt, el);
    f.on_chair(w, v2(ft, n));
    (n, ft)
}

/// [`accelerations`] given the state's [`Trig`].
#[inline(always)]
fn accelerations_at<T: Lane>(
    s: &Setup<T>,
    st: &mut CrashState<T>,
    tables: &Tables<T::Scalar>,
    trig: &Trig<T>,
) -> StepReport<T> {
    let z = T::zero();
    let dt = s.dt;
    let (b, pulse) = body_load(s, st.time_s, tables);
    let fr = OccFrame::new(s, &st.occ_q, &st.occ_v, trig.occ);
    let chair = ChairFrame {
        cg: v2(st.chair_q[0], st.chair_q[1]),
        v: v2(st.chair_v[0], st.chair_v[1]),
        omega: st.chair_v[2],
        c: trig.chair.0,
        s: trig.chair.1,
    };

    // --- Mass matrix, factored first. It depends on the posture alone, so
    // its sqrt/divide chain overlaps the contact evaluation below instead of
    // waiting for it (the same arithmetic as factoring after the contacts).
    let cgs = segment_cgs(s, &fr);
    let (kinetic_j, momentum) = kinetic_and_momentum(s, &cgs, &fr, &chair);
    let mut m = occupant_inertia(s, &cgs);
    for i in 0..6 {
        let pinned = s.occ_free[i].le(z);
        if pinned.any() {
            for j in 0..6 {
                m[i][j] = T::select(pinned, z, m[i][j]);
                m[j][i] = T::select(pinned, z, m[j][i]);
            }
            m[i][i] = T::select(pinned, T::one(), m[i][i]);
        }
    }
    let fold = |i: usize| i.min(2);
    let mut mr = [[z; 3]; 3];
    if s.rigid {
        for i in 0..6 {
            for j in 0..6 {
                mr[fold(i)][fold(j)] = mr[fold(i)][fold(j)] + m[i][j];
            }
        }
        cholesky_factor(&mut mr);
    } else {
        cholesky_factor(&mut m);
    }

    let mut f = Forces {
        occ: [z; 6],
        chair: [z; 3],
        elastic: z,
        overrun_m: -T::one(),
    };
    // The report is built from locals at the end, not filled in from a
    // default: a default-initialised report of lanes stayed in memory as a
    // whole (a memset every step) where the locals' unread parts are dropped.
    let mut obstacle_n = [z; N_OBSTACLE_PARTS];
    let mut obstacle_speed = [z; N_OBSTACLE_PARTS];
    let mut obstacle_part = [z; N_OBSTACLE_PARTS];
    let mut floor_n = [z; N_FLOOR_PARTS];
    let mut floor_speed = [z; N_FLOOR_PARTS];
    let slip = &mut st.slip;
    let entered = &mut st.entered;
    let up = v2(z, T::one());

    // --- Wheelchair on the floor: tyres, and frame strikes. ---
    let chair_floor =
        |r: V2<T>, law: &ContactLaw<T>, slip: &mut T, f: &mut Forces<T>, el: &mut T| {
            chair_floor_contact(&chair, dt, r, law, slip, f, el)
        };
    let rear_p = chair.point(s.rear_wheel).0;
    let castor_p = chair.point(s.castor).0;
    let mut el = z;
    let rear_law = ContactLaw {
        mu: s.mu_rear,
        ..s.tyre
    };
    let castor_law = ContactLaw {
        mu: s.castor_mu,
        ..s.tyre
    };
    let (nr, fr_r) = chair_floor(
        s.rear_wheel,
        &rear_law,
        &mut slip[C_REAR_WHEEL],
        &mut f,
        &mut el,
    );
    let (nc, fr_c) = chair_floor(s.castor, &castor_law, &mut slip[C_CASTOR], &mut f, &mut el);
    let (ne, _) = chair_floor(
        s.plate_edge,
        &s.floor_law,
        &mut slip[C_PLATE_EDGE_FLOOR],
        &mut f,
        &mut el,
    );
    let (nb, _) = chair_floor(
        s.back_top,
        &s.floor_law,
        &mut slip[C_BACK_TOP_FLOOR],
        &mut f,
        &mut el,
    );
    let rear_wheel_n = nr;
    let castor_n = nc;
    let wheel_friction_n = fr_r + fr_c;
    let rear_wheel_force = v2(fr_r, nr);
    let castor_force = v2(fr_c, nc);
    let rear_wheel_at = rear_p;
    let castor_at = castor_p;
    let frame_floor_n = ne + nb;

    // Tie-down straps and chair body load.
    let mut tiedown_n = z;
    for tether in [&s.tiedown_rear, &s.tiedown_front] {
        let (p, v, w) = chair.point(tether.point);
        let (force, tension) = tether_force(tether, p, v, &mut el);
        f.on_chair(w, force);
        tiedown_n = tiedown_n + tension;
    }
    f.chair[0] = f.chair[0] + s.chair_mass * b.x;
    f.chair[1] = f.chair[1] + s.chair_mass * b.z;

    // --- Occupant on the wheelchair. ---
    let ischial = fr.point(PELVIS, s.ischial);
    let h1 = chair_surface_contact::<T, true>(
        &chair,
        &s.seat,
        &ischial,
        &s.seat_law,
        T::one(),
        &mut slip[C_SEAT_ISCHIAL],
        &mut entered[C_SEAT_ISCHIAL],
        dt,
        &mut f,
    );
    // The seat's front edge against the underside of the thighs, wherever
    // along them it bears as the occupant slides. It is the cushion's edge
    // and padded like it: as a plain spring it let go at 2 kN, and the
    // thighs pivoted down over it when the torso folded onto them. It acts
    // only while the thighs' underside faces the seat (within 60°): an
    // occupant tumbling past the seat found the edge deep inside the
    // thigh's line from above, and the padding threw it off with 0.6 MN.
    let thigh_down = s.thigh_normal.rot(fr.cs[PELVIS].0, fr.cs[PELVIS].1);
    let seat_up = s.seat.normal.rot(chair.c, chair.s);
    let facing_seat = T::select(thigh_down.dot(seat_up).lt(T::of(-0.5)), T::one(), z);
    let h2 = edge_contact::<T, true>(
        &chair,
        s.seat_edge,
        &fr,
        PELVIS,
        s.ischial,
        s.thigh_tangent,
        s.thigh_normal,
        s.thigh_length,
        &s.seat_law,
        facing_seat,
        &mut slip[C_SEAT_THIGH],
        &mut entered[C_SEAT_THIGH],
        dt,
        &mut f,
    );
    let seat_normal_n = h1.normal + h2.normal;
    let seat_friction_n = h1.friction + h2.friction;
    let seat_force = h1.force + h2.force;
    let ischial_along_seat = h1.along;
    // The three back contacts in order, written out: constant segment and
    // slot indices keep the force accumulators in registers (a loop over
    // them made the indices runtime values, which kept them in memory).
    macro_rules! back {
        ($seg:expr, $r:expr, $slot:expr) => {
            chair_surface_contact::<T, true>(
                &chair,
                &s.back,
                &fr.point($seg, $r),
                &s.back_law,
                T::one(),
                &mut slip[$slot],
                &mut entered[$slot],
                dt,
                &mut f,
            )
        };
    }
    let hits = [
        back!(PELVIS, s.pelvis_back, C_BACK_PELVIS),
        back!(TORSO, s.lumbar, C_BACK_LUMBAR),
        back!(TORSO, s.upper_back, C_BACK_UPPER),
    ];
    let mut back_normal_n = z;
    let mut back_force = V2::zero();
    for h in &hits {
        back_normal_n = back_normal_n + h.normal;
        back_force += h.force;
    }
    let heel = fr.point(SHANK, s.heel);
    let ball = fr.point(SHANK, s.ball);
    let hh = chair_surface_contact::<T, false>(
        &chair,
        &s.plate,
        &heel,
        &s.foot_law,
        s.feet_on,
        &mut slip[C_PLATE_HEEL],
        &mut entered[C_PLATE_HEEL],
        dt,
        &mut f,
    );
    let hb = chair_surface_contact::<T, false>(
        &chair,
        &s.plate,
        &ball,
        &s.foot_law,
        s.feet_on,
        &mut slip[C_PLATE_BALL],
        &mut entered[C_PLATE_BALL],
        dt,
        &mut f,
    );
    // The plate's front edge against the sole: the pivot of Matsika et al. eq. 11.
    let he = edge_contact::<T, false>(
        &chair,
        s.plate_edge,
        &fr,
        SHANK,
        s.heel,
        s.sole_tangent,
        s.sole_normal,
        s.foot_length,
        &s.foot_law,
        s.feet_on,
        &mut slip[C_PLATE_EDGE_SOLE],
        &mut entered[C_PLATE_EDGE_SOLE],
        dt,
        &mut f,
    );
    let foot_normal_n = hh.normal + hb.normal + he.normal;
    let foot_friction_n = hh.friction + hb.friction + he.friction;
    let foot_force = hh.force + hb.force + he.force;

    // --- Restraints. ---
    let lap_pt = fr.point(PELVIS, s.lap_belt.point);
    let (lap_f, lap_t) = tether_force(&s.lap_belt, lap_pt.p, lap_pt.v, &mut el);
    f.on_occ(&lap_pt, lap_f);
    let sb_pt = fr.point(TORSO, s.shoulder_belt.point);
    let (sb_f, sb_t) = tether_force(&s.shoulder_belt, sb_pt.p, sb_pt.v, &mut el);
    f.on_occ(&sb_pt, sb_f);
    let lap_belt_n = lap_t;
    let shoulder_belt_n = sb_t;

    // --- Secondary collision with the obstacle (vehicle-fixed box). ---
    let head = fr.point(HEAD, s.cg[HEAD]);
    let chest = fr.point(TORSO, s.chest);
    let abdomen = fr.point(TORSO, s.abdomen);
    let knee = fr.point(SHANK, V2::zero());
    let toe = fr.point(SHANK, s.toe);
    // Part by part, written out (a loop over the parts made the force
    // accumulators' indices runtime values, which kept them in memory).
    macro_rules! sphere {
        ($i:expr, $pt:expr, $r:expr) => {
            obstacle_sphere(
                s,
                tables,
                &$pt,
                $r,
                &mut slip[C_OBSTACLE + $i],
                &mut entered[C_OBSTACLE + $i],
                &mut f,
            )
        };
    }
    let spheres = [
        sphere!(0, head, s.radius_head),
        sphere!(1, chest, s.radius_chest),
        sphere!(2, abdomen, s.radius_chest),
        sphere!(3, knee, s.radius_knee),
        sphere!(4, toe, s.radius_toe),
    ];
    for (i, (nf, rate)) in spheres.into_iter().enumerate() {
        obstacle_n[i] = nf;
        obstacle_speed[i] = rate;
        obstacle_part[i] = T::of(OBSTACLE_SPHERE_CODES[i] as f64);
    }
    {
        let (edge_p, edge_v, edge_w) = chair.point(s.plate_edge);
        let i = N_OBSTACLE_SPHERES - 1;
        let clear = box_clear(edge_p, T::of(0.02), &s.obstacle);
        let (nf, rate) = if clear.all() {
            slip[C_OBSTACLE + i] = z;
            entered[C_OBSTACLE + i] = z;
            (z, z)
        } else {
            let (depth, n) = obstacle_hit(
                s,
                edge_p,
                T::of(0.02),
                clear,
                &mut entered[C_OBSTACLE + i],
                &mut f,
            );
            let t = n.perp();
            let rate = -edge_v.dot(n);
            let mut edge_slip = slip[C_OBSTACLE + i];
            let mut elastic = f.elastic;
            let (nf, ft) = obstacle_contact(
                depth,
                rate,
                edge_v.dot(t),
                &s.obstacle_law,
                s,
                tables,
                &mut edge_slip,
                dt,
                &mut elastic,
            );
            // Lanes clear of the box skip the contact, as a scalar does.
            slip[C_OBSTACLE + i] = T::select(clear, z, edge_slip);
            f.elastic = T::select(clear, f.elastic, elastic);
            f.on_chair_where(!clear, edge_w, n * nf + t * ft);
            (T::select(clear, z, nf), T::select(clear, z, rate))
        };
        obstacle_n[i] = nf;
        obstacle_speed[i] = rate;
        obstacle_part[i] = T::of(OBSTACLE_SPHERE_CODES[i] as f64);
    }
    // The box's near-face edges (a table's front edge, a seat back's top)
    // against the front of the torso: the chest and abdomen spheres alone
    // would let a table edge ride up between them and over the abdomen.
    let corners = [
        v2(s.obstacle.x0, s.obstacle.z0),
        v2(s.obstacle.x0, s.obstacle.z1),
    ];
    for (j, corner) in corners.iter().enumerate() {
        {
            let (seg, face) = (TORSO, &s.torso_front);
            let i = N_OBSTACLE_SPHERES + j;
            let probe = face_probe(&fr, seg, face, *corner, s.obstacle_on);
            // The corner is fixed: the closing rate is the body's.
            let rate = probe.point.v.dot(probe.normal);
            // From the face's front only, like the padded contacts: a
            // corner that reaches the torso's face across its end (past
            // the shoulders or below the abdomen) is beyond the body there,
            // where the spheres meet it. It met the whole depth's force at
            // once: 3.9 kJ in one step in rail-reference scenario 2453.
            // Deeper than any deflection the obstacle law can reach, the
            // corner is on the far side of the body surface, not in it: an
            // engaged corner pushed there has gone through the torso.
            let max_depth = T::of(MAX_EDGE_DEFLECTION_M);
            let depth = entered_depth(
                probe.depth,
                rate,
                max_depth,
                dt,
                &mut entered[C_OBSTACLE_EDGES + j],
                &mut f.overrun_m,
            );
            let (nf, ft) = obstacle_contact(
                depth,
                rate,
                -probe.point.v.dot(probe.tangent),
                &s.obstacle_law,
                s,
                tables,
                &mut slip[C_OBSTACLE_EDGES + j],
                dt,
                &mut f.elastic,
            );
            // Force on the body: against its outward normal.
            f.on_occ(&probe.point, -(probe.normal * nf + probe.tangent * ft));
            obstacle_n[i] = nf;
            obstacle_speed[i] = rate;
            // Lower half of the torso front: abdomen; upper half: chest.
            obstacle_part[i] = T::select(
                probe.along.lt(T::of(0.5) * face.length),
                T::of(3.0),
                T::of(2.0),
            );
        }
    }

    // --- The chest on the thighs (the torso folded over the lap belt): a
    // contact between two occupant segments, so the force is a pair, and
    // frictionless (its friction has no element state of its own).
    let chest_thigh_n = {
        let probe = face_probe(&fr, PELVIS, &s.thigh_top, chest.p, T::one());
        let depth = probe.depth + s.radius_chest;
        let rate = (probe.point.v - chest.v).dot(probe.normal);
        let law = ContactLaw {
            stiffness: T::of(CHEST_THIGH_STIFFNESS),
            damping: T::of(CHEST_THIGH_DAMPING),
            mu: z,
        };
        let mut no_slip = z;
        let (nf, _) = contact_force::<T, true>(
            depth,
            rate,
            z,
            &law,
            T::of(PADDED_MAX_PENETRATION_M),
            &mut no_slip,
            dt,
            &mut f.elastic,
        );
        let push = probe.normal * nf;
        f.on_occ(&chest, push);
        f.on_occ(&probe.point, -push);
        nf
    };

    // --- Body parts on the floor (after ejection or tip-over). ---
    let buttock = fr.point(PELVIS, s.ischial + up * s.radius_buttock);
    // Part by part, written out (as for the obstacle).
    macro_rules! floor {
        ($i:expr, $pt:expr, $r:expr) => {
            floor_part(s, &$pt, $r, &mut slip[C_FLOOR + $i], &mut f)
        };
    }
    let floors = [
        floor!(0, head, s.radius_head),
        floor!(1, chest, s.radius_chest),
        floor!(2, knee, s.radius_knee),
        floor!(3, toe, s.radius_toe),
        floor!(4, buttock, s.radius_buttock),
    ];
    for (i, (nf, rate, depth)) in floors.into_iter().enumerate() {
        floor_n[i] = nf;
        floor_speed[i] = rate;
        f.overrun_m = f.overrun_m.max(depth - T::of(MAX_PENETRATION_M));
    }

    // --- Joints. ---
    let q = &st.occ_q;
    let v = &st.occ_v;
    let (tl, el_l) = joint_torque(
        q[3] - q[2],
        v[3] - v[2],
        s.lumbar_k,
        s.lumbar_c,
        [s.lumbar_flex_stop, T::of(LUMBAR_EXTENSION_STOP_RAD)],
        T::of(LUMBAR_STOP_STIFFNESS),
        T::of(LUMBAR_STOP_DAMPING),
        [
            T::of(LUMBAR_FLEXION_ROM_RAD),
            T::of(LUMBAR_EXTENSION_ROM_RAD),
        ],
    );
    let (tn, el_n) = joint_torque(
        q[4] - q[3],
        v[4] - v[3],
        s.neck_k,
        s.neck_c,
        [s.neck_flex_stop, T::of(NECK_EXTENSION_STOP_RAD)],
        T::of(NECK_STOP_STIFFNESS),
        T::of(NECK_STOP_DAMPING),
        [T::of(NECK_FLEXION_ROM_RAD), T::of(NECK_EXTENSION_ROM_RAD)],
    );
    // The knee's angle is the shank's on the pelvis; straight is 5° past
    // its extension stop.
    let straight = s.knee_ext_stop - T::of(KNEE_EXTENSION_STOP_SHORT_RAD);
    let (tk, el_k) = joint_torque(
        q[5] - q[2],
        v[5] - v[2],
        s.knee_k,
        s.knee_c,
        [T::of(KNEE_FLEXION_STOP_RAD), s.knee_ext_stop],
        T::of(KNEE_STOP_STIFFNESS),
        T::of(KNEE_STOP_DAMPING),
        [
            straight + T::of(KNEE_FLEXION_ROM_RAD),
            straight + T::of(KNEE_HYPEREXTENSION_ROM_RAD),
        ],
    );
    f.occ[3] = f.occ[3] + tl;
    f.occ[2] = f.occ[2] - tl;
    f.occ[4] = f.occ[4] + tn;
    f.occ[3] = f.occ[3] - tn;
    f.occ[5] = f.occ[5] + tk;
    f.occ[2] = f.occ[2] - tk;
    let elastic_j = f.elastic + el + el_l + el_n + el_k;

    // --- Solve. ---
    let mut qf = f.occ;
    occupant_loads(s, &fr, &cgs, b, &mut qf);
    for i in 0..6 {
        qf[i] = T::select(s.occ_free[i].le(z), z, qf[i]);
    }
    let occ_acc = if s.rigid {
        let mut br = [z; 3];
        for i in 0..6 {
            br[fold(i)] = br[fold(i)] + qf[i];
        }
        cholesky_solve(&mr, &mut br);
        [br[0], br[1], br[2], br[2], br[2], br[2]]
    } else {
        cholesky_solve(&m, &mut qf);
        qf
    };
    let free = s.chair_free;
    let chair_acc = [
        f.chair[0] / s.chair_mass * free,
        f.chair[1] / s.chair_mass * free,
        f.chair[2] / s.chair_inertia * free,
    ];
    StepReport {
        pulse_mps2: pulse,
        occ_acc,
        chair_acc,
        seat_normal_n,
        seat_friction_n,
        back_normal_n,
        foot_normal_n,
        foot_friction_n,
        rear_wheel_n,
        castor_n,
        wheel_friction_n,
        frame_floor_n,
        lap_belt_n,
        shoulder_belt_n,
        tiedown_n,
        chest_thigh_n,
        obstacle_n,
        obstacle_speed,
        obstacle_part,
        floor_n,
        floor_speed,
        overrun_m: f.overrun_m,
        seat_force,
        back_force,
        foot_force,
        rear_wheel_force,
        castor_force,
        rear_wheel_at,
        castor_at,
        ischial_along_seat,
        elastic_j,
        kinetic_j,
        momentum,
    }
}

/// An occupant contact sphere (centre `pt`, radius `r`) against the
/// obstacle box: applies the force, returns (N, closing rate); (0, 0)
/// without the rest of the work when the sphere is clear of the box.
#[inline(always)]
fn obstacle_sphere<T: Lane>(
    s: &Setup<T>,
    tables: &Tables<T::Scalar>,
    pt: &OccPoint<T>,
    r: T,
    slip: &mut T,
    entered: &mut T,
    f: &mut Forces<T>,
) -> (T, T) {
    let clear = box_clear(pt.p, r, &s.obstacle);
    if clear.all() {
        *slip = T::zero();
        *entered = T::zero();
        return (T::zero(), T::zero());
    }
    let (depth, n) = obstacle_hit(s, pt.p, r, clear, entered, f);
    let t = n.perp();
    let rate = -pt.v.dot(n);
    let law = ContactLaw {
        stiffness: s.obstacle_law.stiffness,
        ..s.obstacle_law
    };
    let mut sphere_slip = *slip;
    let mut elastic = f.elastic;
    let (nf, ft) = obstacle_contact(
        depth,
        rate,
        pt.v.dot(t),
        &law,
        s,
        tables,
        &mut sphere_slip,
        s.dt,
        &mut elastic,
    );
    // Lanes clear of the box skip the contact, as a scalar does (for a
    // scalar, `clear` is false here).
    *slip = T::select(clear, T::zero(), sphere_slip);
    f.elastic = T::select(clear, f.elastic, elastic);
    f.on_occ_where(!clear, pt, n * nf + t * ft);
    (
        T::select(clear, T::zero(), nf),
        T::select(clear, T::zero(), rate),
    )
}

/// [`box_depth`] for an obstacle contact not certainly clear of the box
/// in every lane: lanes `clear` of it forget their entry face, and a
/// switched-off obstacle is no contact. Returns the depth and normal;
/// a pass-through goes into `f.overrun_m`.
#[inline(always)]
fn obstacle_hit<T: Lane>(
    s: &Setup<T>,
    c: V2<T>,
    r: T,
    clear: T::Mask,
    entered: &mut T,
    f: &mut Forces<T>,
) -> (T, V2<T>) {
    let on = s.obstacle_on.gt(T::zero());
    let mut memory = *entered;
    let (depth, n, through) = box_depth(c, r, &s.obstacle, &mut memory);
    *entered = T::select(clear, T::zero(), memory);
    let through = T::select(on, through, -T::one());
    f.overrun_m = T::select(clear, f.overrun_m, f.overrun_m.max(through));
    (T::select(on, depth, -T::one()), n)
}

/// An occupant contact sphere (centre `pt`, radius `r`) on the floor:
/// applies the force, returns (N, closing rate, depth into the floor).
#[inline(always)]
fn floor_part<T: Lane>(
    s: &Setup<T>,
    pt: &OccPoint<T>,
    r: T,
    slip: &mut T,
    f: &mut Forces<T>,
) -> (T, T, T) {
    let rate = -pt.v.z;
    let depth = r - pt.p.z;
    let (nf, ft) = contact_force::<T, false>(
        depth,
        rate,
        pt.v.x,
        &s.floor_law,
        T::of(1e3),
        slip,
        s.dt,
        &mut f.elastic,
    );
    let (up, fwd) = (v2(T::zero(), T::one()), v2(T::one(), T::zero()));
    f.on_occ(pt, up * nf + fwd * ft);
    (nf, rate, depth)
}

/// Obstacle contact: the force–deflection law plus damping, and friction.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn obstacle_contact<T: Lane>(
    depth: T,
    rate: T,
    vt: T,
    law: &ContactLaw<T>,
    s: &Setup<T>,
    tables: &Tables<T::Scalar>,
    slip: &mut T,
    dt: T,
    elastic: &mut T,
) -> (T, T) {
    let z = T::zero();
    let off = depth.le(z);
    if off.all() {
        *slip = z;
        return (z, z);
    }
    let normal = (obstacle_elastic(depth, s, tables) + law.damping * rate).max(z);
    let k = law.stiffness;
    let cap = law.mu * normal;
    let u = *slip + vt * dt;
    let trial = -k * u - law.damping * vt;
    let ft = trial.max(-cap).min(cap);
    let anchored = T::choose(trial.abs().gt(cap), || -ft / k, || u);
    let stored = *elastic + T::of(0.5) * (normal.min(k * depth) * depth + k * anchored * anchored);
    *slip = T::select(off, z, anchored);
    *elastic = T::select(off, *elastic, stored);
    (T::select(off, z, normal), T::select(off, z, ft))
}

/// Advances the state by one step: forces at (q, v), then v ← v + a·dt,
/// q ← q + v·dt (semi-implicit Euler). While settling, velocities decay with
/// time constant `SETTLE_TAU_S` so the pulse starts from static equilibrium.
pub fn step<T: Lane>(
    s: &Setup<T>,
    st: &mut CrashState<T>,
    tables: &Tables<T::Scalar>,
) -> StepReport<T> {
    let trig = Trig::of(st);
    step_at(s, st, tables, &trig)
}

/// [`step`] given the state's [`Trig`]. The scenario loop keeps the new
/// state's `Trig::of` for the tracker and the next step, so each state's
/// angles are turned into (cos, sin) once.
///
/// Always inlined: in the scenario loop most of the report (the contact
/// force breakdown, the elastic energy) is never read, and inlined, the
/// work that only feeds it is dropped (while settling, all of it).
#[inline(always)]
pub fn step_at<T: Lane>(
    s: &Setup<T>,
    st: &mut CrashState<T>,
    tables: &Tables<T::Scalar>,
    trig: &Trig<T>,
) -> StepReport<T> {
    let rep = accelerations_at(s, st, tables, trig);
    let dt = s.dt;
    let decay = T::choose(
        st.time_s.lt(T::zero()),
        || T::one() - dt / T::of(SETTLE_TAU_S),
        T::one,
    );
    for i in 0..6 {
        st.occ_v[i] = (st.occ_v[i] + rep.occ_acc[i] * dt) * decay;
        st.occ_q[i] = st.occ_q[i] + st.occ_v[i] * dt;
    }
    for i in 0..3 {
        st.chair_v[i] = (st.chair_v[i] + rep.chair_acc[i] * dt) * decay;
        st.chair_q[i] = st.chair_q[i] + st.chair_v[i] * dt;
    }
    st.time_s = st.time_s + dt;
    rep
}

/// Total mechanical energy, J: kinetic, the potential of the body load
/// (gravity plus pulse, conservative while the pulse is constant) and the
/// elastic energy of every spring. For the conservation test and traces.
pub fn mechanical_energy<T: Lane>(
    s: &Setup<T>,
    st: &CrashState<T>,
    tables: &Tables<T::Scalar>,
) -> T {
    let mut probe = *st;
    let rep = accelerations(s, &mut probe, tables);
    let (b, _) = body_load(s, st.time_s, tables);
    let fr = OccFrame::new(s, &st.occ_q, &st.occ_v, Trig::of(st).occ);
    let mut potential = -(s.chair_mass * b.dot(v2(st.chair_q[0], st.chair_q[1])));
    for seg in 0..4 {
        potential = potential - s.seg_mass[seg] * b.dot(fr.point(seg, s.cg[seg]).p);
    }
    rep.kinetic_j + potential + rep.elastic_j
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default table's top: 0.8 m deep, 30 mm thick.
    fn table_top() -> ObstacleBox<f64> {
        ObstacleBox {
            x0: 0.0,
            x1: 0.8,
            z0: 0.69,
            z1: 0.72,
        }
    }

    #[test]
    fn a_sphere_pressed_into_a_thin_box_is_pushed_back_the_way_it_came() {
        // Issue 11 item 1: inside the box the depth was measured to the
        // nearest face, so a centre past the middle of the 30 mm table top
        // was pushed on out through the underside (normal −z, the depth
        // falling from r + 15 mm). It now keeps the face it came in by,
        // until it leaves by the far face, which is through the box.
        let b = table_top();
        let r = 0.1;
        let mut entered = 0.0;
        let mut last_depth = f64::MIN;
        // From 50 mm above the top to 2 mm above the underside, 1 mm a step.
        for mm in 0..=78 {
            let z = b.z1 + 0.05 - mm as f64 * 1e-3;
            let (depth, n, overrun) = box_depth(v2(0.4, z), r, &b, &mut entered);
            // Up (to rounding: outside, the normal is d / |d|).
            assert!(n.x == 0.0 && (n.z - 1.0).abs() < 1e-15, "at z = {z}: {n:?}");
            assert!(depth > last_depth, "at z = {z}: {depth} after {last_depth}");
            assert!(overrun < 0.0, "at z = {z}");
            last_depth = depth;
        }
        assert!((last_depth - (r + 0.028)).abs() < 1e-9, "{last_depth}");
        // Out by the underside, 4 mm past it.
        let (_, n, overrun) = box_depth(v2(0.4, b.z0 - 0.004), r, &b, &mut entered);
        assert!(n.x == 0.0 && (n.z + 1.0).abs() < 1e-15, "{n:?}");
        assert!((overrun - 0.004).abs() < 1e-12, "{overrun}");
    }

    #[test]
    fn a_sphere_that_leaves_the_box_by_a_side_has_not_gone_through_it() {
        // In by the top near the front edge, out by the front face: the
        // contact lets go as at a surface's end; it is not a pass-through.
        let b = table_top();
        let r = 0.1;
        let mut entered = 0.0;
        for (x, z) in [(0.01, 0.73), (0.01, 0.71), (0.005, 0.70), (-0.01, 0.70)] {
            let (_, _, overrun) = box_depth(v2(x, z), r, &b, &mut entered);
            assert!(overrun < 0.0, "at ({x}, {z})");
        }
        // Outside, beyond the front face most: remembered as face 0.
        assert_eq!(entered, 1.0);
        // A sphere found inside with no memory takes the nearest face.
        let mut fresh = 0.0;
        let (depth, n, _) = box_depth(v2(0.4, 0.695), r, &b, &mut fresh);
        assert_eq!((n.x, n.z), (0.0, -1.0));
        assert!((depth - (r + 0.005)).abs() < 1e-12);
        assert_eq!(fresh, 7.0);
    }
}
