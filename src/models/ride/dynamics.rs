//! The ride model's equations of motion and its fixed-step integrator.
//!
//! `M q̈ = Q(q, q̇, t)` with the constant mass matrix of [`super::setup`] and
//!
//! * `Q_const`: gravity and the postural preload;
//! * `−K_G q`: the geometric stiffness of gravity;
//! * the diagonal springs and dampers of the relative coordinates (spine,
//!   neck, lumbar and neck joints);
//! * the cushion: `N = max(0, k c + c ċ)` for compression c = −s_p > 0, on
//!   s_p only (a relative coordinate: its generalised force is the contact
//!   force itself);
//! * each tyre (docs/ride.md §8.2): the vertical gap δ = w(X_w) − Z_w
//!   between the effective road w of its track — the wheel-radius envelope
//!   ([`super::profile`]), or the mean of two tandem cams a contact length
//!   apart — and the wheel centre (frame-fixed, or on its suspension); a
//!   radial spring–damper along the contact normal (−w′, 1)/√(1 + w′²):
//!   radial deflection δ cos α, rate (w′ Ẋ_w − Ż_w) cos α, `N = max(0, k δ cos α + c δ̇ cos α)` for
//!   δ > 0, else 0 (lift-off), `Q += N cos α (J_z − w′ J_x)`. Its fore-aft
//!   part at an edge is what the drive must overcome: at the (speed-held)
//!   drive axle it does no work, at the castors it pitches the frame;
//! * each suspension (docs/ride.md §8.4): its spring, damper and preload
//!   are the diagonal terms and a constant force on the relative
//!   coordinate s_w; the end stops add `−k_stop (s_w − bump)` beyond the
//!   bump travel and `k_stop (−rebound − s_w)` beyond the rebound travel;
//! * the drive's speed loop on the lag x (pinned for an ideal drive).
//!
//! Semi-implicit (symplectic) Euler: v ← v + M⁻¹Q dt, q ← q + v dt. The
//! state is fixed-size, the step allocates nothing, and the chest and head
//! signals are weighted in-step by streaming ISO 2631-1 filters (block mean
//! of `decimation` steps per filter sample), so a scenario keeps only the
//! running sums of squares.

// Index loops are kept on purpose: this file is written shader-style, like
// src/models/crash/dynamics.rs, so it can be diffed against a WGSL twin.
#![allow(clippy::needless_range_loop)]

use super::RideTables;
use super::filter::FILTER_STATE;
use super::setup::{N_CHANNELS, N_DOF, N_WHEELS, Q_PELVIS, Q_SUSPENSION, Q_X, RideSetup};
use crate::num::real::Real;

/// The integrated state of one scenario. `#[repr(C)]`, all fields `T`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RideState<T> {
    pub q: [T; N_DOF],
    pub v: [T; N_DOF],
    /// Weighting-filter state of each channel (chest x, y, z, head x, y, z).
    /// (Not `filter`: a reserved word in WGSL, whose twin has this name.)
    pub filter_state: [[T; FILTER_STATE]; N_CHANNELS],
    /// Sum of the current decimation block's samples, per channel.
    pub block: [T; N_CHANNELS],
    /// Running Σ a_w² of the weighted samples, per channel.
    pub sum_sq: [T; N_CHANNELS],
    /// The latest weighted sample of each channel.
    pub weighted: [T; N_CHANNELS],
}

// SAFETY: `#[repr(C)]` with only `T` fields and arrays of `T`: no padding.
unsafe impl bytemuck::Zeroable for RideState<f32> {}
unsafe impl bytemuck::Pod for RideState<f32> {}
unsafe impl bytemuck::Zeroable for RideState<f64> {}
unsafe impl bytemuck::Pod for RideState<f64> {}

impl<T: Real> RideState<T> {
    /// At rest in the set-up's static equilibrium, filters at zero.
    pub fn initial(s: &RideSetup<T>) -> Self {
        let z = T::zero();
        RideState {
            q: s.q0,
            v: [z; N_DOF],
            filter_state: [[z; FILTER_STATE]; N_CHANNELS],
            block: [z; N_CHANNELS],
            sum_sq: [z; N_CHANNELS],
            weighted: [z; N_CHANNELS],
        }
    }
}

/// What one step computed, for outcomes and traces.
#[derive(Clone, Copy, Debug, Default)]
pub struct RideReport<T> {
    /// Generalised accelerations at the step's start.
    pub acc: [T; N_DOF],
    /// Road position of each wheel centre, m.
    pub wheel_x: [T; N_WHEELS],
    /// Wheel-centre envelope height and tyre deflection, m.
    pub envelope: [T; N_WHEELS],
    pub deflection: [T; N_WHEELS],
    /// Normal load of each tyre, N.
    pub load: [T; N_WHEELS],
    /// Cushion force on the pelvis, N.
    pub cushion_n: T,
    /// Force of each suspension's end stops on its wheel, N (positive up).
    pub stop_n: [T; N_WHEELS],
    /// Drive traction at the drive contacts, N (positive forward).
    pub traction_n: T,
    /// Chest x, y, z and head x, y, z signals (m/s², before weighting).
    pub signals: [T; N_CHANNELS],
    /// Vertical acceleration of the seat point, m/s².
    pub seat_az: T,
}

#[inline(always)]
fn dot<T: Real>(a: &[T; N_DOF], b: &[T; N_DOF]) -> T {
    let mut s = T::zero();
    for i in 0..N_DOF {
        s = s + a[i] * b[i];
    }
    s
}

/// Time of step `i`, s: `i · dt` (not a running sum, which drifts in f32).
#[inline(always)]
pub fn time_of<T: Real>(s: &RideSetup<T>, i: u32) -> T {
    T::of(i as f64) * s.dt
}

/// The generalised force and the contact report at state (q, v), step `i`.
pub fn forces<T: Real>(
    s: &RideSetup<T>,
    st: &RideState<T>,
    tables: &RideTables<T>,
    i: u32,
    rep: &mut RideReport<T>,
) -> [T; N_DOF] {
    let z = T::zero();
    let q = &st.q;
    let v = &st.v;
    let mut f = s.q_const;
    for r in 0..N_DOF {
        let mut kq = z;
        for c in 0..N_DOF {
            kq = kq + s.kg[r][c] * q[c];
        }
        f[r] = f[r] - kq - s.k_diag[r] * q[r] - s.c_diag[r] * v[r];
    }
    let compression = -q[Q_PELVIS];
    let cushion = if compression > z {
        (s.cushion_k * compression - s.cushion_c * v[Q_PELVIS]).max(z)
    } else {
        z
    };
    f[Q_PELVIS] = f[Q_PELVIS] + cushion;
    rep.cushion_n = cushion;

    let travel = s.speed * time_of(s, i);
    for w in 0..N_WHEELS {
        let wh = &s.wheels[w];
        let xw = wh.x0 + travel + dot(&wh.jx, q);
        let xdot = s.speed + dot(&wh.jx, v);
        let zw = wh.radius + dot(&wh.jz, q);
        let zdot = dot(&wh.jz, v);
        let (e, de) = s.ground(wh, xw, tables);
        let defl = e - zw;
        // Radial tyre: deflection and rate along the contact normal
        // (−E′, 1)/√(1 + E′²), i.e. the vertical ones times cos α.
        let cos = T::one() / (T::one() + de * de).sqrt();
        let load = if defl > z {
            ((wh.stiffness * defl + wh.damping * (de * xdot - zdot)) * cos).max(z)
        } else {
            z
        };
        let lc = load * cos;
        for k in 0..N_DOF {
            f[k] = f[k] + lc * (wh.jz[k] - de * wh.jx[k]);
        }
        rep.wheel_x[w] = xw;
        rep.envelope[w] = e;
        rep.deflection[w] = defl;
        rep.load[w] = load;
    }
    // The suspensions' end stops (zero without suspension: the stops sit
    // at the pinned s_w = 0 and have no stiffness).
    for w in 0..N_WHEELS {
        let wh = &s.wheels[w];
        let sw = q[Q_SUSPENSION + w];
        let stop = s.bump_stop_k * ((-wh.rebound_m - sw).max(z) - (sw - wh.bump_m).max(z));
        f[Q_SUSPENSION + w] = f[Q_SUSPENSION + w] + stop;
        rep.stop_n[w] = stop;
    }
    // The drive's speed loop, traction-limited, at the drive contacts.
    let cap = s.traction_mu * (rep.load[0] + rep.load[1]);
    let traction = (-s.drive_gain * v[Q_X]).max(-cap).min(cap);
    for k in 0..N_DOF {
        f[k] = f[k] + traction * s.drive_row[k];
    }
    rep.traction_n = traction;
    f
}

/// Advances the state by one step from step index `i`; returns the report
/// (accelerations and signals at the step's start).
pub fn step<T: Real>(
    s: &RideSetup<T>,
    st: &mut RideState<T>,
    tables: &RideTables<T>,
    i: u32,
) -> RideReport<T> {
    let mut rep = RideReport::default();
    let f = forces(s, st, tables, i, &mut rep);
    let mut acc = [T::zero(); N_DOF];
    for r in 0..N_DOF {
        let mut a = T::zero();
        for c in 0..N_DOF {
            a = a + s.mass_inv[r][c] * f[c];
        }
        acc[r] = a;
    }
    rep.acc = acc;

    // Chest and head signals at this instant (docs/ride.md §8.5).
    let g = s.gravity;
    let mut dq = [T::zero(); N_DOF];
    for k in 0..N_DOF {
        dq[k] = st.q[k] - s.q0[k];
    }
    let tilt = [
        dot(&s.chest_pitch, &dq),
        dot(&s.chest_roll, &dq),
        dot(&s.head_pitch, &dq),
        dot(&s.head_roll, &dq),
    ];
    let sd = s.strapdown * g;
    rep.signals = [
        dot(&s.chest.x, &acc) - sd * tilt[0],
        dot(&s.chest.y, &acc) - sd * tilt[1],
        dot(&s.chest.z, &acc),
        dot(&s.head.x, &acc) - sd * tilt[2],
        dot(&s.head.y, &acc) - sd * tilt[3],
        dot(&s.head.z, &acc),
    ];
    rep.seat_az = dot(&s.seat.z, &acc);

    let dt = s.dt;
    for k in 0..N_DOF {
        st.v[k] = st.v[k] + acc[k] * dt;
        st.q[k] = st.q[k] + st.v[k] * dt;
    }
    rep
}

/// Feeds step `i`'s signals into the weighting filters: every `decimation`
/// steps the block mean is one filter sample, weighted and squared into the
/// running sums.
#[inline(always)]
pub fn weigh<T: Real>(s: &RideSetup<T>, st: &mut RideState<T>, rep: &RideReport<T>, i: u32) {
    for c in 0..N_CHANNELS {
        st.block[c] = st.block[c] + rep.signals[c];
    }
    if (i + 1).is_multiple_of(s.decimation) {
        let inv = T::one() / T::of(s.decimation as f64);
        for c in 0..N_CHANNELS {
            let y = s.filters[c].push(&mut st.filter_state[c], st.block[c] * inv);
            st.sum_sq[c] = st.sum_sq[c] + y * y;
            st.weighted[c] = y;
            st.block[c] = T::zero();
        }
    }
}

/// Total mechanical energy, J: kinetic ½ vᵀMv, the potential of the
/// constant forces −Q_const·q, the geometric ½ qᵀK_G q, the joint and
/// suspension springs, the suspensions' end stops where engaged, and the
/// cushion and tyre springs where in contact. Conserved without
/// damping on a level road (the tests check it), non-increasing with it.
pub fn mechanical_energy<T: Real>(
    s: &RideSetup<T>,
    st: &RideState<T>,
    tables: &RideTables<T>,
    i: u32,
) -> T {
    let half = T::of(0.5);
    let z = T::zero();
    let (q, v) = (&st.q, &st.v);
    let mut e = z;
    for r in 0..N_DOF {
        let mut mv = z;
        let mut kq = z;
        for c in 0..N_DOF {
            mv = mv + s.mass[r][c] * v[c];
            kq = kq + s.kg[r][c] * q[c];
        }
        e = e + half * v[r] * mv + half * q[r] * kq - s.q_const[r] * q[r]
            + half * s.k_diag[r] * q[r] * q[r];
    }
    let compression = (-q[Q_PELVIS]).max(z);
    e = e + half * s.cushion_k * compression * compression;
    for w in 0..N_WHEELS {
        let wh = &s.wheels[w];
        let sw = q[Q_SUSPENSION + w];
        let bump = (sw - wh.bump_m).max(z);
        let rebound = (-wh.rebound_m - sw).max(z);
        e = e + half * s.bump_stop_k * (bump * bump + rebound * rebound);
    }
    let travel = s.speed * time_of(s, i);
    for w in 0..N_WHEELS {
        let wh = &s.wheels[w];
        let xw = wh.x0 + travel + dot(&wh.jx, q);
        let zw = wh.radius + dot(&wh.jz, q);
        let (env, de) = s.ground(wh, xw, tables);
        // The radial deflection (docs/ride.md §8.2).
        let d = (env - zw).max(z) / (T::one() + de * de).sqrt();
        e = e + half * wh.stiffness * d * d;
    }
    e
}
