//! Scenario set-up of the ride model: from parameters to the constant
//! matrices and rows the step uses — lumped occupant bodies from Luo et al.
//! Table 3, the point Jacobians, the mass matrix and its inverse, the
//! gravitational (geometric) stiffness, the wheels, the road tracks, the
//! weighting filters and the static equilibrium the run starts from.
//!
//! The set-up is computed in f64 (host side for a GPU engine) and cast to
//! the engine's float type; the step itself is plain fixed-size arithmetic.
//!
//! # Frames and coordinates
//!
//! Chair frame: origin on the ground midway between the rear wheel contacts,
//! x forward (direction of travel), y to the left, z up. The rear axle is at
//! x = 0, the front one at x = L; `drive_position` puts the drive wheels
//! (radius r_d) on one and the castors on the other. Pitch θ is positive
//! nose-down (+z turning toward +x, docs/brief.md §1); roll φ is positive
//! left side down (+z turning toward +y).
//!
//! Fifteen generalised coordinates, displacements from the nominal geometry
//! (tyres, springs and cushion at their nominal lengths, occupant in the
//! seated posture):
//!
//! | index | coordinate | meaning |
//! |---|---|---|
//! | 0 | z | frame CG vertical |
//! | 1 | θ | frame pitch |
//! | 2 | φ | frame roll |
//! | 3 | s_p | pelvis vertical relative to the seat (cushion compression −s_p) |
//! | 4 | s_c | chest axial relative to the pelvis (spine) |
//! | 5 | θ_c | chest pitch relative to the pelvis, about the lumbar joint |
//! | 6 | φ_c | chest roll relative to the pelvis |
//! | 7 | s_h | head axial relative to the chest (neck) |
//! | 8 | θ_h | head pitch relative to the chest, about C7/T1 |
//! | 9 | φ_h | head roll relative to the chest |
//! | 10 | x | drive-axle lag behind the set-speed position v t |
//! | 11–14 | s_w | wheel w's centre up relative to the frame (suspension compression), wheels in [`WHEEL_NAMES`] order |
//!
//! The drive axle moves forward at the set speed plus the lag x, which the
//! drive's speed loop holds near zero (x is pinned for an ideal drive,
//! `drive_time_constant_s = 0`), and the frame is held laterally at the
//! ground (tyre side forces), so a frame point p moves by
//! dX = x + (z_p − r_d) θ, dY = z_p φ,
//! dZ = z − (x_p − x_cg) θ − y_p φ; a chest point by the lumbar joint's
//! motion plus the rotation θ + θ_c about it and the axial s_c, a head point
//! likewise about C7/T1; a wheel centre by its frame point's motion plus
//! s_w vertically (`suspension = "none"` pins s_w at 0 and keeps the
//! unsprung masses in the frame). Kinematics are linear in q (small angles), so the
//! mass matrix M = Σ m JᵀJ + I EᵀE is constant; the second-order part of the
//! gravity potential, which a linear kinematics drops and which makes the
//! chest and head inverted pendulums, is kept as the constant geometric
//! stiffness K_G (docs/ride.md §8.4).

// Index loops over the fixed-size rows and matrices, as in the step.
#![allow(clippy::needless_range_loop)]

use super::filter::StreamingWeighting;
use super::params::{
    ACCEL_STRAPDOWN, DRIVE_FRONT, PROFILE_FILE, RideParams, SUSPENSION_INDEPENDENT,
};
use super::profile::{Polyline, builtin_tracks, envelope};
use super::{RideTables, Track};
use crate::comfort::{Weighting, WeightingError};
use crate::num::real::Real;

pub const N_DOF: usize = 15;
pub const Q_Z: usize = 0;
pub const Q_PITCH: usize = 1;
pub const Q_ROLL: usize = 2;
pub const Q_PELVIS: usize = 3;
pub const Q_SPINE: usize = 4;
pub const Q_CHEST_PITCH: usize = 5;
pub const Q_CHEST_ROLL: usize = 6;
pub const Q_NECK: usize = 7;
pub const Q_HEAD_PITCH: usize = 8;
pub const Q_HEAD_ROLL: usize = 9;
pub const Q_X: usize = 10;
/// Wheel w's suspension coordinate is `Q_SUSPENSION + w`.
pub const Q_SUSPENSION: usize = 11;

/// Wheels: drive left, drive right, castor left, castor right (the drive
/// wheels are the rear or the front ones as `drive_position` says).
pub const N_WHEELS: usize = 4;
pub const WHEEL_NAMES: [&str; N_WHEELS] = ["dl", "dr", "cl", "cr"];

/// Weighted channels: chest x, y, z, head x, y, z.
pub const N_CHANNELS: usize = 6;

/// Standard gravity, m/s².
pub const G: f64 = 9.806_65;

/// Bodies of the lumped model.
pub const BODY_FRAME: usize = 0;
/// Shanks and feet, carried by the footrest: they move with the frame.
pub const BODY_LEGS: usize = 1;
/// Lower torso and thighs, on the cushion; rotates with the frame.
pub const BODY_PELVIS: usize = 2;
/// Upper torso, scapulae, arms, hands and neck.
pub const BODY_CHEST: usize = 3;
pub const BODY_HEAD: usize = 4;
pub const N_BODIES: usize = 5;

/// One segment of Luo et al. Table 3, placed in the seated posture.
#[derive(Clone, Copy, Debug)]
pub struct Segment {
    pub name: &'static str,
    /// Mass, kg (Table 3).
    pub mass_kg: f64,
    /// Moments of inertia about the segment CG, kg·m² (Table 3's Ixx, Iyy;
    /// x fore-aft, y lateral: Iyy is pitch, Ixx roll).
    pub ixx: f64,
    pub iyy: f64,
    /// CG relative to the ischial seat point, m (x forward, y left, z up):
    /// from Table 2's seated dimensions, docs/ride.md §8.3.
    pub pos: [f64; 3],
    pub body: usize,
}

const fn seg(
    name: &'static str,
    mass_kg: f64,
    ixx_kgmm2: f64,
    iyy_kgmm2: f64,
    pos: [f64; 3],
    body: usize,
) -> Segment {
    Segment {
        name,
        mass_kg,
        ixx: ixx_kgmm2 * 1e-6,
        iyy: iyy_kgmm2 * 1e-6,
        pos,
        body,
    }
}

/// Luo et al. Table 3 (masses kg, inertias kg·mm²), placed seated: seated
/// height 0.939 m (vertex above the seat), shoulder 0.607 m, armpit 0.463 m,
/// waist 0.228 m above the seat (Table 2's standing heights less the 0.861 m
/// that stature minus seated height leaves below the seat). Forearms and
/// hands on the lap/armrests, feet on the footrest. Lower-arm and thigh long
/// axes lie along x when seated, so their small long-axis inertia (Table 3's
/// Izz) is the roll one.
pub const TABLE3: [Segment; 18] = [
    seg("Head", 4.929, 2.98e4, 2.61e4, [0.02, 0.0, 0.83], BODY_HEAD),
    seg(
        "Neck",
        1.208,
        2.39e3,
        2.39e3,
        [-0.03, 0.0, 0.67],
        BODY_CHEST,
    ),
    seg(
        "Upper_Torso",
        12.746,
        1.32e5,
        1.05e5,
        [0.0, 0.0, 0.45],
        BODY_CHEST,
    ),
    seg(
        "Left_Scapula",
        1.773,
        5.55e3,
        5.55e3,
        [-0.03, 0.12, 0.53],
        BODY_CHEST,
    ),
    seg(
        "Right_Scapula",
        1.773,
        5.55e3,
        5.55e3,
        [-0.03, -0.12, 0.53],
        BODY_CHEST,
    ),
    seg(
        "Left_Upper_Arm",
        1.662,
        1.19e4,
        1.19e4,
        [0.0, 0.20, 0.44],
        BODY_CHEST,
    ),
    seg(
        "Right_Upper_Arm",
        1.662,
        1.19e4,
        1.19e4,
        [0.0, -0.20, 0.44],
        BODY_CHEST,
    ),
    seg(
        "Left_Lower_Arm",
        1.398,
        9.74e2,
        9.17e3,
        [0.14, 0.22, 0.27],
        BODY_CHEST,
    ),
    seg(
        "Right_Lower_Arm",
        1.398,
        9.74e2,
        9.17e3,
        [0.14, -0.22, 0.27],
        BODY_CHEST,
    ),
    seg(
        "Left_hand",
        0.407,
        4.62e2,
        4.62e2,
        [0.27, 0.22, 0.26],
        BODY_CHEST,
    ),
    seg(
        "Right_Hand",
        0.407,
        4.62e2,
        4.62e2,
        [0.27, -0.22, 0.26],
        BODY_CHEST,
    ),
    seg(
        "Lower_Torso",
        7.496,
        5.75e4,
        5.47e4,
        [-0.01, 0.0, 0.12],
        BODY_PELVIS,
    ),
    seg(
        "Left_Upper_Leg",
        5.807,
        1.14e4,
        8.45e4,
        [0.24, 0.10, 0.08],
        BODY_PELVIS,
    ),
    seg(
        "Right_Upper_Leg",
        5.807,
        1.14e4,
        8.45e4,
        [0.24, -0.10, 0.08],
        BODY_PELVIS,
    ),
    seg(
        "Left_Lower_Leg",
        3.465,
        4.87e4,
        4.87e4,
        [0.52, 0.10, -0.13],
        BODY_LEGS,
    ),
    seg(
        "Right_Lower_Leg",
        3.465,
        4.87e4,
        4.87e4,
        [0.52, -0.10, -0.13],
        BODY_LEGS,
    ),
    seg(
        "Left_Foot",
        2.076,
        9.68e3,
        8.58e3,
        [0.60, 0.10, -0.38],
        BODY_LEGS,
    ),
    seg(
        "Right_Foot",
        2.076,
        9.68e3,
        8.58e3,
        [0.60, -0.10, -0.38],
        BODY_LEGS,
    ),
];

/// Lumbar joint (the chest's pitch and roll centre, about L4–L5) relative to
/// the ischial seat point, m.
pub const LUMBAR_JOINT: [f64; 2] = [-0.02, 0.15];
/// C7/T1 (the head's pitch and roll centre) relative to the seat point, m.
pub const NECK_JOINT: [f64; 2] = [-0.03, 0.64];

/// The weighting filters run at dt × this many steps ≈ 1 ms (1 kHz; the
/// block mean of the steps is the sample: docs/ride.md §8.5).
pub const FILTER_PERIOD_S: f64 = 1e-3;

/// The tandem-cam effective road: the mean height and mean slope of the
/// wheel-radius envelopes at x ± `half` (one envelope for `half` = 0).
#[inline(always)]
pub fn tandem<T: Real>(xs: &[T], zs: &[T], x: T, r: T, half: T) -> (T, T) {
    if half > T::zero() {
        let (e1, s1) = envelope(xs, zs, x - half, r);
        let (e2, s2) = envelope(xs, zs, x + half, r);
        let h = T::of(0.5);
        (h * (e1 + e2), h * (s1 + s2))
    } else {
        envelope(xs, zs, x, r)
    }
}

/// A point's displacement rows: d(X, Y, Z) = (x·q, y·q, z·q).
/// `#[repr(C)]`: the GPU set-up (`chairsim::gpu::GpuRideSetup`) holds it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointJ<T> {
    pub x: [T; N_DOF],
    pub y: [T; N_DOF],
    pub z: [T; N_DOF],
}

// SAFETY: `#[repr(C)]` with only arrays of `T`: no padding, any bits valid.
unsafe impl bytemuck::Zeroable for PointJ<f32> {}
unsafe impl bytemuck::Pod for PointJ<f32> {}

/// A lumped body: mass, CG (chair frame), inertia about the CG, and the rows
/// of its CG displacement and absolute pitch/roll.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    pub mass: f64,
    pub cg: [f64; 3],
    pub i_pitch: f64,
    pub i_roll: f64,
    pub j: PointJ<f64>,
    pub pitch: [f64; N_DOF],
    pub roll: [f64; N_DOF],
}

/// One wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheel<T> {
    pub radius: T,
    pub stiffness: T,
    pub damping: T,
    /// Half the tandem-cam spacing (half the contact length), m.
    pub half_contact: T,
    /// Road position of the centre at t = 0 and q = 0 (the castors start at
    /// the road's origin, the rear wheels a wheelbase behind).
    pub x0: T,
    /// Which track it runs on.
    pub track: Track,
    /// Rows of the centre's horizontal and vertical displacement.
    pub jx: [T; N_DOF],
    pub jz: [T; N_DOF],
    /// Static load of the rigid-frame statics, N (for K_G).
    pub static_load: T,
    /// Suspension travel from the static ride height to the bump stop
    /// (compression) and to the rebound stop (extension), m.
    pub bump_m: T,
    pub rebound_m: T,
}

/// Everything the step needs, derived once per scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct RideSetup<T> {
    pub dt: T,
    pub steps: u32,
    /// Steps per weighting-filter sample, and the filter rate.
    pub decimation: u32,
    pub filter_rate_hz: f64,
    pub speed: T,
    pub gravity: T,
    /// 1 free, 0 pinned (tests pin coordinates to isolate a mechanism).
    pub free: [T; N_DOF],
    /// Mass matrix, and the inverse of its free block (zero elsewhere).
    pub mass: [[T; N_DOF]; N_DOF],
    pub mass_inv: [[T; N_DOF]; N_DOF],
    /// Geometric (gravitational) stiffness.
    pub kg: [[T; N_DOF]; N_DOF],
    /// Constant generalised forces: gravity and the postural preload.
    pub q_const: [T; N_DOF],
    /// Rows Σ m_b g J_z,b: the potential of gravity is `gz · q`.
    pub gz: [T; N_DOF],
    /// Diagonal springs and dampers on the relative coordinates (spine, neck,
    /// joints); the cushion (index 3) is unilateral and kept apart.
    pub k_diag: [T; N_DOF],
    pub c_diag: [T; N_DOF],
    pub cushion_k: T,
    pub cushion_c: T,
    pub wheels: [Wheel<T>; N_WHEELS],
    /// Stiffness of the suspension's end stops, N/m (0 without suspension).
    pub bump_stop_k: T,
    /// Speed loop of the drive: traction `F = −gain · ẋ` on the lag x,
    /// capped at `traction_mu` times the drive wheels' load (wheels 0 and
    /// 1), acting at the drive contacts (rows `drive_row`: the contact
    /// point's dX, so the motor's torque reaction pitches the frame).
    pub drive_gain: T,
    pub traction_mu: T,
    pub drive_row: [T; N_DOF],
    /// Measured points: chest CG, head CG, seat point.
    pub chest: PointJ<T>,
    pub head: PointJ<T>,
    pub seat: PointJ<T>,
    /// Absolute pitch and roll rows of chest and head (strapdown signals).
    pub chest_pitch: [T; N_DOF],
    pub chest_roll: [T; N_DOF],
    pub head_pitch: [T; N_DOF],
    pub head_roll: [T; N_DOF],
    /// 1 for `accelerometer = "strapdown"`.
    pub strapdown: T,
    /// Weighting of each channel (chest x, y, z, head x, y, z).
    pub filters: [StreamingWeighting<T>; N_CHANNELS],
    /// Built-in tracks (left, right); empty for `profile = "file"`.
    pub left: Polyline<T>,
    pub right: Polyline<T>,
    pub from_file: bool,
    /// Road length, m (the leading axle's travel for the whole road).
    pub road_length: T,
    /// Initial state: the static equilibrium.
    pub q0: [T; N_DOF],
    /// Statics of the whole chair (reporting and stability): total mass,
    /// combined CG (x ahead of the rear axle, z above the ground) at the
    /// nominal geometry, and the bodies (the frame body is the sprung part
    /// of the chair when it has a suspension).
    pub total_mass: f64,
    pub cg: [f64; 3],
    pub bodies: [Body; N_BODIES],
    /// Unsprung mass at each wheel, kg (0 without suspension: the wheels
    /// are part of the frame body).
    pub unsprung_mass: [f64; N_WHEELS],
    /// Which axle drives.
    pub drive_front: bool,
    /// Why the scenario cannot run (an outcome status), if it cannot.
    pub invalid: Option<u32>,
}

fn unit(i: usize) -> [f64; N_DOF] {
    let mut e = [0.0; N_DOF];
    e[i] = 1.0;
    e
}

fn add(a: [f64; N_DOF], b: [f64; N_DOF]) -> [f64; N_DOF] {
    let mut out = a;
    for i in 0..N_DOF {
        out[i] += b[i];
    }
    out
}

fn scale(a: [f64; N_DOF], s: f64) -> [f64; N_DOF] {
    a.map(|v| v * s)
}

/// The linear kinematics of the chain (module docs).
struct Chain {
    drive_axle_z: f64,
    frame_cg: [f64; 3],
    lumbar: [f64; 3],
    neck: [f64; 3],
}

impl Chain {
    fn frame_point(&self, p: [f64; 3]) -> PointJ<f64> {
        PointJ {
            x: add(unit(Q_X), scale(unit(Q_PITCH), p[2] - self.drive_axle_z)),
            y: scale(unit(Q_ROLL), p[2]),
            z: add(
                unit(Q_Z),
                add(
                    scale(unit(Q_PITCH), -(p[0] - self.frame_cg[0])),
                    scale(unit(Q_ROLL), -p[1]),
                ),
            ),
        }
    }

    fn pelvis_point(&self, p: [f64; 3]) -> PointJ<f64> {
        let mut j = self.frame_point(p);
        j.z = add(j.z, unit(Q_PELVIS));
        j
    }

    fn chest_angles(&self) -> ([f64; N_DOF], [f64; N_DOF]) {
        (
            add(unit(Q_PITCH), unit(Q_CHEST_PITCH)),
            add(unit(Q_ROLL), unit(Q_CHEST_ROLL)),
        )
    }

    fn head_angles(&self) -> ([f64; N_DOF], [f64; N_DOF]) {
        let (p, r) = self.chest_angles();
        (add(p, unit(Q_HEAD_PITCH)), add(r, unit(Q_HEAD_ROLL)))
    }

    /// A point fixed to a body that rotates by (`pitch`, `roll`) about
    /// `pivot` (whose rows are `base`) and translates axially by `axial`.
    fn rotated(
        base: PointJ<f64>,
        pivot: [f64; 3],
        p: [f64; 3],
        pitch: [f64; N_DOF],
        roll: [f64; N_DOF],
        axial: usize,
    ) -> PointJ<f64> {
        let (dx, dz) = (p[0] - pivot[0], p[2] - pivot[2]);
        PointJ {
            x: add(base.x, scale(pitch, dz)),
            y: add(base.y, scale(roll, dz)),
            z: add(add(base.z, unit(axial)), scale(pitch, -dx)),
        }
    }

    fn chest_point(&self, p: [f64; 3]) -> PointJ<f64> {
        let (pitch, roll) = self.chest_angles();
        Self::rotated(
            self.pelvis_point(self.lumbar),
            self.lumbar,
            p,
            pitch,
            roll,
            Q_SPINE,
        )
    }

    fn head_point(&self, p: [f64; 3]) -> PointJ<f64> {
        let (pitch, roll) = self.head_angles();
        Self::rotated(
            self.chest_point(self.neck),
            self.neck,
            p,
            pitch,
            roll,
            Q_NECK,
        )
    }

    /// The offsets (Δz, pitch row, roll row) from the frame CG to `p` along
    /// the chain of body `body`: the second-order part of Z(q) is
    /// −½ Σ Δz ((pitch·q)² + (roll·q)²).
    fn offsets(&self, body: usize, p: [f64; 3]) -> Vec<(f64, [f64; N_DOF], [f64; N_DOF])> {
        let frame = (unit(Q_PITCH), unit(Q_ROLL));
        let zf = self.frame_cg[2];
        match body {
            BODY_CHEST => {
                let (cp, cr) = self.chest_angles();
                vec![
                    (self.lumbar[2] - zf, frame.0, frame.1),
                    (p[2] - self.lumbar[2], cp, cr),
                ]
            }
            BODY_HEAD => {
                let (cp, cr) = self.chest_angles();
                let (hp, hr) = self.head_angles();
                vec![
                    (self.lumbar[2] - zf, frame.0, frame.1),
                    (self.neck[2] - self.lumbar[2], cp, cr),
                    (p[2] - self.neck[2], hp, hr),
                ]
            }
            _ => vec![(p[2] - zf, frame.0, frame.1)],
        }
    }
}

/// Adds `w · (a bᵀ)` to `m`.
fn add_outer(m: &mut [[f64; N_DOF]; N_DOF], a: &[f64; N_DOF], b: &[f64; N_DOF], w: f64) {
    for i in 0..N_DOF {
        for j in 0..N_DOF {
            m[i][j] += w * a[i] * b[j];
        }
    }
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting; `None`
/// if singular.
pub fn solve(mut a: [[f64; N_DOF]; N_DOF], mut b: [f64; N_DOF]) -> Option<[f64; N_DOF]> {
    for col in 0..N_DOF {
        let piv = (col..N_DOF).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() < 1e-300 {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..N_DOF {
            let f = a[row][col] / a[col][col];
            for k in col..N_DOF {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; N_DOF];
    for row in (0..N_DOF).rev() {
        let mut s = b[row];
        for k in row + 1..N_DOF {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    Some(x)
}

/// `x > 0`, false for NaN (so a NaN pivot or load is never accepted).
fn positive(x: f64) -> bool {
    x > 0.0
}

/// Whether the symmetric `a` is positive definite: its Cholesky
/// factorisation exists with positive pivots.
fn positive_definite(a: &[[f64; N_DOF]; N_DOF]) -> bool {
    let mut l = [[0.0; N_DOF]; N_DOF];
    for i in 0..N_DOF {
        for j in 0..=i {
            let mut sum = a[i][j];
            for k in 0..j {
                sum -= l[i][k] * l[j][k];
            }
            if i == j {
                if !positive(sum) {
                    return false;
                }
                l[i][i] = sum.sqrt();
            } else {
                l[i][j] = sum / l[j][j];
            }
        }
    }
    true
}

/// The inverse of `a` column by column; `None` if singular.
fn inverse(a: &[[f64; N_DOF]; N_DOF]) -> Option<[[f64; N_DOF]; N_DOF]> {
    let mut inv = [[0.0; N_DOF]; N_DOF];
    for col in 0..N_DOF {
        let x = solve(*a, unit(col))?;
        for row in 0..N_DOF {
            inv[row][col] = x[row];
        }
    }
    Some(inv)
}

/// `a` with the pinned rows and columns replaced by identity.
fn restrict(a: &[[f64; N_DOF]; N_DOF], free: &[f64; N_DOF]) -> [[f64; N_DOF]; N_DOF] {
    let mut out = *a;
    for i in 0..N_DOF {
        for j in 0..N_DOF {
            if free[i] == 0.0 || free[j] == 0.0 {
                out[i][j] = if i == j { 1.0 } else { 0.0 };
            }
        }
    }
    out
}

fn cast_row<T: Real>(r: &[f64; N_DOF]) -> [T; N_DOF] {
    r.map(T::of)
}

fn cast_mat<T: Real>(m: &[[f64; N_DOF]; N_DOF]) -> [[T; N_DOF]; N_DOF] {
    m.map(|r| cast_row(&r))
}

fn cast_point<T: Real>(p: &PointJ<f64>) -> PointJ<T> {
    PointJ {
        x: cast_row(&p.x),
        y: cast_row(&p.y),
        z: cast_row(&p.z),
    }
}

impl RideSetup<f64> {
    /// The set-up of one scenario (module docs; docs/ride.md §8.3–§8.4).
    pub fn new<U: Real>(p: &RideParams<f64>, tables: &RideTables<U>) -> Self {
        let s = p.occupant_mass_kg / super::params::TABLE3_MASS_KG;
        let seat = [p.seat_x_m, 0.0, p.seat_height_m];
        let at_seat = |r: [f64; 3]| [seat[0] + r[0], seat[1] + r[1], seat[2] + r[2]];
        let chain = Chain {
            drive_axle_z: p.drive_wheel_radius_m,
            frame_cg: [p.wheelchair_cg_x_m, 0.0, p.wheelchair_cg_height_m],
            lumbar: at_seat([LUMBAR_JOINT[0], 0.0, LUMBAR_JOINT[1]]),
            neck: at_seat([NECK_JOINT[0], 0.0, NECK_JOINT[1]]),
        };

        // Lumped bodies: mass, CG and inertia about the CG from the segments.
        let mut mass = [0.0; N_BODIES];
        let mut first = [[0.0; 3]; N_BODIES];
        for sg in &TABLE3 {
            mass[sg.body] += s * sg.mass_kg;
            for k in 0..3 {
                first[sg.body][k] += s * sg.mass_kg * at_seat(sg.pos)[k];
            }
        }
        // The wheel centres, in WHEEL_NAMES order, and what each one weighs
        // below its spring.
        let l = p.wheelbase_m;
        let drive_front = RideParams::code(p.drive_position) == DRIVE_FRONT;
        let sprung = RideParams::code(p.suspension) == SUSPENSION_INDEPENDENT;
        let (x_drive, x_castor) = if drive_front { (l, 0.0) } else { (0.0, l) };
        let centre = |w: usize| -> [f64; 3] {
            let side = if w.is_multiple_of(2) { 0.5 } else { -0.5 };
            if w < 2 {
                [x_drive, side * p.drive_track_m, p.drive_wheel_radius_m]
            } else {
                [x_castor, side * p.castor_track_m, p.castor_radius_m]
            }
        };
        let unsprung_mass: [f64; N_WHEELS] = std::array::from_fn(|w| match (sprung, w < 2) {
            (false, _) => 0.0,
            (true, true) => p.drive_unsprung_mass_kg,
            (true, false) => p.castor_unsprung_mass_kg,
        });
        let mut invalid = None;
        mass[BODY_FRAME] = p.wheelchair_mass_kg;
        first[BODY_FRAME] = chain.frame_cg.map(|v| v * p.wheelchair_mass_kg);
        let mut i_pitch = [0.0; N_BODIES];
        let mut i_roll = [0.0; N_BODIES];
        i_pitch[BODY_FRAME] = p.wheelchair_pitch_inertia_kgm2;
        i_roll[BODY_FRAME] = p.wheelchair_roll_inertia_kgm2;
        if sprung {
            // The sprung frame is the chair less its unsprung masses (the
            // mass and CG parameters describe the whole empty chair; the
            // inertias are the frame's own, docs/ride.md §8.3).
            for w in 0..N_WHEELS {
                let (mu, pw) = (unsprung_mass[w], centre(w));
                mass[BODY_FRAME] -= mu;
                for k in 0..3 {
                    first[BODY_FRAME][k] -= mu * pw[k];
                }
            }
            if !positive(mass[BODY_FRAME]) {
                // The unsprung masses outweigh the chair: no such chair.
                invalid = Some(super::outcome::STATUS_UNSTABLE);
                mass[BODY_FRAME] = 1e-3;
                first[BODY_FRAME] = chain.frame_cg.map(|v| v * 1e-3);
            }
        }
        let mut cg = [[0.0; 3]; N_BODIES];
        for b in 0..N_BODIES {
            cg[b] = first[b].map(|v| v / mass[b]);
        }
        for sg in &TABLE3 {
            let c = cg[sg.body];
            let q = at_seat(sg.pos);
            let (dx, dy, dz) = (q[0] - c[0], q[1] - c[1], q[2] - c[2]);
            let m = s * sg.mass_kg;
            i_pitch[sg.body] += s * sg.iyy + m * (dx * dx + dz * dz);
            i_roll[sg.body] += s * sg.ixx + m * (dy * dy + dz * dz);
        }
        let frame_angles = (unit(Q_PITCH), unit(Q_ROLL));
        let bodies: [Body; N_BODIES] = std::array::from_fn(|b| {
            let (j, (pitch, roll)) = match b {
                BODY_PELVIS => (chain.pelvis_point(cg[b]), frame_angles),
                BODY_CHEST => (chain.chest_point(cg[b]), chain.chest_angles()),
                BODY_HEAD => (chain.head_point(cg[b]), chain.head_angles()),
                _ => (chain.frame_point(cg[b]), frame_angles),
            };
            Body {
                mass: mass[b],
                cg: cg[b],
                i_pitch: i_pitch[b],
                i_roll: i_roll[b],
                j,
                pitch,
                roll,
            }
        });
        let total_mass: f64 = mass.iter().sum::<f64>() + unsprung_mass.iter().sum::<f64>();
        let mut cg_all = [0.0; 3];
        for b in &bodies {
            for k in 0..3 {
                cg_all[k] += b.mass * b.cg[k] / total_mass;
            }
        }
        for w in 0..N_WHEELS {
            for k in 0..3 {
                cg_all[k] += unsprung_mass[w] * centre(w)[k] / total_mass;
            }
        }
        // Rows of the wheel centres: their frame point, plus the suspension.
        let wheel_j = |w: usize| {
            let mut j = chain.frame_point(centre(w));
            if sprung {
                j.z[Q_SUSPENSION + w] = 1.0;
            }
            j
        };

        // Mass matrix and gravity.
        let mut m = [[0.0; N_DOF]; N_DOF];
        let mut gz = [0.0; N_DOF];
        for b in &bodies {
            add_outer(&mut m, &b.j.x, &b.j.x, b.mass);
            add_outer(&mut m, &b.j.y, &b.j.y, b.mass);
            add_outer(&mut m, &b.j.z, &b.j.z, b.mass);
            add_outer(&mut m, &b.pitch, &b.pitch, b.i_pitch);
            add_outer(&mut m, &b.roll, &b.roll, b.i_roll);
            for i in 0..N_DOF {
                gz[i] += b.mass * G * b.j.z[i];
            }
        }
        for w in 0..N_WHEELS {
            let (mu, j) = (unsprung_mass[w], wheel_j(w));
            if mu > 0.0 {
                add_outer(&mut m, &j.x, &j.x, mu);
                add_outer(&mut m, &j.y, &j.y, mu);
                add_outer(&mut m, &j.z, &j.z, mu);
                for i in 0..N_DOF {
                    gz[i] += mu * G * j.z[i];
                }
            }
        }
        let mut q_const = gz.map(|v| -v);
        // Postural preload: muscle tone and backrest hold the seated posture,
        // so the joints' springs are neutral in it (docs/ride.md §8.4).
        let (ch, hd) = (&bodies[BODY_CHEST], &bodies[BODY_HEAD]);
        q_const[Q_CHEST_PITCH] -=
            G * (ch.mass * (ch.cg[0] - chain.lumbar[0]) + hd.mass * (hd.cg[0] - chain.lumbar[0]));
        q_const[Q_HEAD_PITCH] -= G * hd.mass * (hd.cg[0] - chain.neck[0]);

        // Wheels: the rigid statics of the combined CG share the weight
        // between the rear (x = 0) and front (x = L) axles.
        let a = cg_all[0];
        let weight = total_mass * G;
        let rear_load = weight * (l - a) / (2.0 * l);
        let front_load = weight * a / (2.0 * l);
        let (drive_load, castor_load) = if drive_front {
            (front_load, rear_load)
        } else {
            (rear_load, front_load)
        };
        let wheel = |w: usize| {
            let (r, k, c, contact, load, bump) = if w < 2 {
                (
                    p.drive_wheel_radius_m,
                    p.drive_tyre_stiffness_n_per_m,
                    p.drive_tyre_damping_ns_per_m,
                    p.drive_tyre_contact_length_m,
                    drive_load,
                    p.drive_suspension_travel_m,
                )
            } else {
                (
                    p.castor_radius_m,
                    p.castor_tyre_stiffness_n_per_m,
                    p.castor_tyre_damping_ns_per_m,
                    p.castor_tyre_contact_length_m,
                    castor_load,
                    p.castor_suspension_travel_m,
                )
            };
            let j = wheel_j(w);
            Wheel {
                radius: r,
                stiffness: k,
                damping: c,
                half_contact: 0.5 * contact,
                x0: centre(w)[0] - l,
                track: if w.is_multiple_of(2) {
                    Track::Left
                } else {
                    Track::Right
                },
                jx: j.x,
                jz: j.z,
                static_load: load,
                bump_m: if sprung { bump } else { 0.0 },
                rebound_m: if sprung { p.suspension_rebound_m } else { 0.0 },
            }
        };
        let wheels: [Wheel<f64>; N_WHEELS] = std::array::from_fn(wheel);

        // Geometric stiffness: second-order gravity potential of every body
        // and of the tyre preloads (docs/ride.md §8.4).
        let mut kg = [[0.0; N_DOF]; N_DOF];
        for (bi, b) in bodies.iter().enumerate() {
            for (dz, e, f) in chain.offsets(bi, b.cg) {
                add_outer(&mut kg, &e, &e, -G * b.mass * dz);
                add_outer(&mut kg, &f, &f, -G * b.mass * dz);
            }
        }
        for w in 0..N_WHEELS {
            // An unsprung mass is a frame-fixed point to second order: the
            // spring moves it only vertically.
            let dz = centre(w)[2] - chain.frame_cg[2];
            if unsprung_mass[w] > 0.0 {
                add_outer(
                    &mut kg,
                    &unit(Q_PITCH),
                    &unit(Q_PITCH),
                    -G * unsprung_mass[w] * dz,
                );
                add_outer(
                    &mut kg,
                    &unit(Q_ROLL),
                    &unit(Q_ROLL),
                    -G * unsprung_mass[w] * dz,
                );
            }
        }
        for w in &wheels {
            let dz = w.radius - chain.frame_cg[2];
            add_outer(&mut kg, &unit(Q_PITCH), &unit(Q_PITCH), w.static_load * dz);
            add_outer(&mut kg, &unit(Q_ROLL), &unit(Q_ROLL), w.static_load * dz);
        }

        let mut k_diag = [0.0; N_DOF];
        let mut c_diag = [0.0; N_DOF];
        k_diag[Q_SPINE] = p.spine_stiffness_n_per_m;
        c_diag[Q_SPINE] = p.spine_damping_ns_per_m;
        k_diag[Q_NECK] = p.neck_axial_stiffness_n_per_m;
        c_diag[Q_NECK] = p.neck_axial_damping_ns_per_m;
        k_diag[Q_CHEST_PITCH] = p.lumbar_pitch_stiffness_nm_per_rad;
        c_diag[Q_CHEST_PITCH] = p.lumbar_pitch_damping_nms_per_rad;
        k_diag[Q_CHEST_ROLL] = p.lumbar_roll_stiffness_nm_per_rad;
        c_diag[Q_CHEST_ROLL] = p.lumbar_roll_damping_nms_per_rad;
        k_diag[Q_HEAD_PITCH] = p.neck_pitch_stiffness_nm_per_rad;
        c_diag[Q_HEAD_PITCH] = p.neck_pitch_damping_nms_per_rad;
        k_diag[Q_HEAD_ROLL] = p.neck_roll_stiffness_nm_per_rad;
        c_diag[Q_HEAD_ROLL] = p.neck_roll_damping_nms_per_rad;
        let mut free = [1.0; N_DOF];
        let dt = p.dt_ms * 1e-3;
        if sprung {
            // Each spring is preloaded with its corner's sprung load (the
            // rigid statics), so the chair stands at its design ride height
            // whatever the rate; the rate and damper follow from the corner's
            // sprung mass, as a spring set for the user's weight does
            // (docs/ride.md §8.3).
            for w in 0..N_WHEELS {
                let (hz, zeta) = if w < 2 {
                    (p.drive_suspension_hz, p.drive_suspension_damping_ratio)
                } else {
                    (p.castor_suspension_hz, p.castor_suspension_damping_ratio)
                };
                let preload = wheels[w].static_load - unsprung_mass[w] * G;
                if !positive(preload) {
                    invalid = Some(super::outcome::STATUS_UNSTABLE);
                }
                let corner_mass = preload.max(0.0) / G;
                let omega = 2.0 * std::f64::consts::PI * hz;
                k_diag[Q_SUSPENSION + w] = omega * omega * corner_mass;
                c_diag[Q_SUSPENSION + w] = 2.0 * zeta * omega * corner_mass;
                q_const[Q_SUSPENSION + w] -= preload;
                // The wheel hop: the unsprung mass between its tyre and its
                // spring, an end stop engaged (the stiffest it gets).
                let hop = ((wheels[w].stiffness
                    + k_diag[Q_SUSPENSION + w]
                    + p.bump_stop_stiffness_n_per_m)
                    / unsprung_mass[w])
                    .sqrt();
                if hop * dt > super::outcome::MAX_OMEGA_DT {
                    invalid = Some(super::outcome::STATUS_STEP_TOO_LONG);
                }
            }
        } else {
            for w in 0..N_WHEELS {
                free[Q_SUSPENSION + w] = 0.0;
            }
        }

        // Road.
        let from_file = RideParams::code(p.profile) == PROFILE_FILE;
        let (left, right, road_length) = match builtin_tracks(p) {
            Some((l, r)) => {
                let len = l.end_x().max(r.end_x());
                (l, r, len)
            }
            None => {
                if !tables.is_loaded() {
                    invalid = Some(super::outcome::STATUS_NO_PROFILE);
                }
                let end = |x: &Vec<U>| x.last().map_or(0.0, |v| v.f64());
                (
                    Polyline::new(),
                    Polyline::new(),
                    end(&tables.left_x_m).max(end(&tables.right_x_m)),
                )
            }
        };
        if !(a > 0.0 && a < l) {
            // The combined CG is not over the wheelbase: the chair tips.
            invalid = Some(super::outcome::STATUS_UNSTABLE);
        }

        let duration = if p.duration_s > 0.0 {
            p.duration_s
        } else {
            road_length / p.speed_mps
        };
        let decimation = ((FILTER_PERIOD_S / dt).round() as u32).max(1);
        let filter_rate_hz = 1.0 / (dt * decimation as f64);
        let design = |w: Weighting| -> Result<StreamingWeighting<f64>, WeightingError> {
            StreamingWeighting::new(w, filter_rate_hz)
        };
        let (wd, wk) = match (design(Weighting::Wd), design(Weighting::Wk)) {
            (Ok(wd), Ok(wk)) => (wd, wk),
            _ => {
                // dt_ms's valid range keeps the rate above 200 Hz; a
                // hand-built set-up outside it cannot be weighted.
                invalid = Some(super::outcome::STATUS_UNSTABLE);
                let id = StreamingWeighting {
                    b: [[1.0, 0.0, 0.0]; super::filter::MAX_SECTIONS],
                    a: [[0.0, 0.0]; super::filter::MAX_SECTIONS],
                };
                (id, id)
            }
        };

        let (cp, cr) = chain.chest_angles();
        let (hp, hr) = chain.head_angles();
        let drive_gain = if p.drive_time_constant_s > 0.0 {
            total_mass / p.drive_time_constant_s
        } else {
            // An ideal drive holds the set speed exactly.
            free[Q_X] = 0.0;
            0.0
        };
        let mut setup = RideSetup {
            dt,
            steps: (duration / dt).round() as u32,
            decimation,
            filter_rate_hz,
            speed: p.speed_mps,
            gravity: G,
            free,
            mass: m,
            mass_inv: [[0.0; N_DOF]; N_DOF],
            kg,
            q_const,
            gz,
            k_diag,
            c_diag,
            cushion_k: p.cushion_stiffness_n_per_m,
            cushion_c: p.cushion_damping_ns_per_m,
            wheels,
            bump_stop_k: if sprung {
                p.bump_stop_stiffness_n_per_m
            } else {
                0.0
            },
            drive_gain,
            traction_mu: p.mu_tyre_ground,
            drive_row: chain.frame_point([x_drive, 0.0, 0.0]).x,
            chest: bodies[BODY_CHEST].j,
            head: bodies[BODY_HEAD].j,
            seat: chain.frame_point(seat),
            chest_pitch: cp,
            chest_roll: cr,
            head_pitch: hp,
            head_roll: hr,
            strapdown: if RideParams::code(p.accelerometer) == ACCEL_STRAPDOWN {
                1.0
            } else {
                0.0
            },
            filters: [wd, wd, wk, wd, wd, wk],
            left,
            right,
            from_file,
            road_length,
            q0: [0.0; N_DOF],
            total_mass,
            cg: cg_all,
            bodies,
            unsprung_mass,
            drive_front,
            invalid,
        };
        setup.finalize(tables);
        setup
    }

    /// Recomputes what depends on the free mask, the springs and the wheels
    /// — the inverse mass matrix and the equilibrium — after a test has
    /// modified the set-up.
    pub fn finalize<U: Real>(&mut self, tables: &RideTables<U>) {
        match inverse(&restrict(&self.mass, &self.free)) {
            Some(inv) => {
                let mut inv = inv;
                for i in 0..N_DOF {
                    for j in 0..N_DOF {
                        if self.free[i] == 0.0 || self.free[j] == 0.0 {
                            inv[i][j] = 0.0;
                        }
                    }
                }
                self.mass_inv = inv;
            }
            None => self.invalid = Some(super::outcome::STATUS_NONFINITE),
        }
        match self.equilibrium(tables) {
            Some(q) => self.q0 = q,
            None => self.invalid = Some(super::outcome::STATUS_UNSTABLE),
        }
    }

    /// The static equilibrium on the road under the wheels' start positions
    /// (every tyre and the cushion in contact, linear springs):
    /// `(K_G + K_int + Σ k J_zᵀJ_z) q = Q_const + Σ k J_zᵀ (E − r)`,
    /// restricted to the free coordinates. `None` if singular, or if that
    /// stiffness is not positive definite: then the equilibrium is
    /// unstable — gravity's toppling stiffness outgrows the springs' (a
    /// trunk too soft for the mass above the lumbar joint, a chair too soft
    /// in pitch on its suspension) — and a run from it would only record
    /// the fall.
    pub fn equilibrium<U: Real>(&self, tables: &RideTables<U>) -> Option<[f64; N_DOF]> {
        if self.from_file && !tables.is_loaded() {
            return Some([0.0; N_DOF]);
        }
        let mut k = self.kg;
        let mut rhs = self.q_const;
        for i in 0..N_DOF {
            k[i][i] += self.k_diag[i];
        }
        k[Q_PELVIS][Q_PELVIS] += self.cushion_k;
        for w in &self.wheels {
            add_outer(&mut k, &w.jz, &w.jz, w.stiffness);
            let e = self.start_ground(w, tables);
            for i in 0..N_DOF {
                rhs[i] += w.stiffness * w.jz[i] * (e - w.radius);
            }
        }
        // The lag x has no static stiffness (nothing resists a shift along
        // the road): it starts at 0.
        let mut free = self.free;
        free[Q_X] = 0.0;
        for i in 0..N_DOF {
            if free[i] == 0.0 {
                rhs[i] = 0.0;
            }
        }
        let k = restrict(&k, &free);
        if !positive_definite(&k) {
            return None;
        }
        solve(k, rhs)
    }

    /// The effective road under wheel `w` at its start position: from the
    /// study's tables (in their float type) or the built-in track.
    fn start_ground<U: Real>(&self, w: &Wheel<f64>, tables: &RideTables<U>) -> f64 {
        if self.from_file {
            let (xs, zs) = match w.track {
                Track::Left => (&tables.left_x_m, &tables.left_z_m),
                Track::Right => (&tables.right_x_m, &tables.right_z_m),
            };
            let at = |v: f64| U::of(v);
            return tandem(xs, zs, at(w.x0), at(w.radius), at(w.half_contact))
                .0
                .f64();
        }
        let line = match w.track {
            Track::Left => &self.left,
            Track::Right => &self.right,
        };
        tandem(line.xs(), line.zs(), w.x0, w.radius, w.half_contact).0
    }

    pub fn cast<T: Real>(&self) -> RideSetup<T> {
        let wheel = |w: &Wheel<f64>| Wheel {
            radius: T::of(w.radius),
            stiffness: T::of(w.stiffness),
            damping: T::of(w.damping),
            half_contact: T::of(w.half_contact),
            x0: T::of(w.x0),
            track: w.track,
            jx: cast_row(&w.jx),
            jz: cast_row(&w.jz),
            static_load: T::of(w.static_load),
            bump_m: T::of(w.bump_m),
            rebound_m: T::of(w.rebound_m),
        };
        RideSetup {
            dt: T::of(self.dt),
            steps: self.steps,
            decimation: self.decimation,
            filter_rate_hz: self.filter_rate_hz,
            speed: T::of(self.speed),
            gravity: T::of(self.gravity),
            free: cast_row(&self.free),
            mass: cast_mat(&self.mass),
            mass_inv: cast_mat(&self.mass_inv),
            kg: cast_mat(&self.kg),
            q_const: cast_row(&self.q_const),
            gz: cast_row(&self.gz),
            k_diag: cast_row(&self.k_diag),
            c_diag: cast_row(&self.c_diag),
            cushion_k: T::of(self.cushion_k),
            cushion_c: T::of(self.cushion_c),
            wheels: std::array::from_fn(|i| wheel(&self.wheels[i])),
            bump_stop_k: T::of(self.bump_stop_k),
            drive_gain: T::of(self.drive_gain),
            traction_mu: T::of(self.traction_mu),
            drive_row: cast_row(&self.drive_row),
            chest: cast_point(&self.chest),
            head: cast_point(&self.head),
            seat: cast_point(&self.seat),
            chest_pitch: cast_row(&self.chest_pitch),
            chest_roll: cast_row(&self.chest_roll),
            head_pitch: cast_row(&self.head_pitch),
            head_roll: cast_row(&self.head_roll),
            strapdown: T::of(self.strapdown),
            filters: std::array::from_fn(|i| self.filters[i].cast()),
            left: self.left.cast(),
            right: self.right.cast(),
            from_file: self.from_file,
            road_length: T::of(self.road_length),
            q0: cast_row(&self.q0),
            total_mass: self.total_mass,
            cg: self.cg,
            bodies: self.bodies,
            unsprung_mass: self.unsprung_mass,
            drive_front: self.drive_front,
            invalid: self.invalid,
        }
    }
}

impl<T: Real> RideSetup<T> {
    /// The effective road of wheel `w` with its centre over road position
    /// `x`: the wheel-centre height a rigid tyre would have, and its slope
    /// (one envelope, or the mean of the tandem cams').
    #[inline(always)]
    pub fn ground(&self, w: &Wheel<T>, x: T, tables: &RideTables<T>) -> (T, T) {
        let (xs, zs) = self.track(w.track, tables);
        tandem(xs, zs, x, w.radius, w.half_contact)
    }

    /// The polyline of `track`.
    #[inline(always)]
    pub fn track<'a>(&'a self, track: Track, tables: &'a RideTables<T>) -> (&'a [T], &'a [T]) {
        match (self.from_file, track) {
            (false, Track::Left) => (self.left.xs(), self.left.zs()),
            (false, Track::Right) => (self.right.xs(), self.right.zs()),
            (true, Track::Left) => (&tables.left_x_m, &tables.left_z_m),
            (true, Track::Right) => (&tables.right_x_m, &tables.right_z_m),
        }
    }

    /// The occupant weight the cushion carries (pelvis, chest, head), N.
    pub fn seated_weight_n(&self) -> f64 {
        (self.bodies[BODY_PELVIS].mass + self.bodies[BODY_CHEST].mass + self.bodies[BODY_HEAD].mass)
            * G
    }
}
