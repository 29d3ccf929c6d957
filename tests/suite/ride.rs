//! Physics tests of the ride model (src/models/ride, docs/ride.md §8): statics,
//! a natural frequency, the wheel-radius filter against closed forms and a
//! brute-force dilation, energy, the nominal Luo et al. runs, monotonic
//! trends, dt convergence, f32 against f64, roll from one-sided obstacles,
//! and the outputs' consistency with src/comfort.

use chairsim::comfort::iso2631::comfort_class;
use chairsim::comfort::{Annoyance, Weighting, WeightingFilter};
use chairsim::models::ride::dynamics::{RideState, mechanical_energy, step};
use chairsim::models::ride::filter::StreamingWeighting;
use chairsim::models::ride::outcome::{
    STATUS_NO_PROFILE, STATUS_OK, STATUS_UNSTABLE, comfort_code,
};
use chairsim::models::ride::params::{
    DRIVE_FRONT, DRIVE_REAR, PROFILE_COMBINED, PROFILE_DITCH, PROFILE_FILE, PROFILE_FLAT,
    PROFILE_STEP, SIDE_LEFT, SIDE_RIGHT, SUSPENSION_NONE,
};
use chairsim::models::ride::profile::{builtin_track, envelope};
use chairsim::models::ride::setup::*;
use chairsim::models::ride::*;

fn none() -> RideTables<f64> {
    RideTables::default()
}

fn with_profile(profile: u32) -> RideParams<f64> {
    let mut p = RideParams::defaults();
    p.profile = profile as f64;
    p
}

fn flat(duration_s: f64) -> RideParams<f64> {
    let mut p = with_profile(PROFILE_FLAT);
    p.duration_s = duration_s;
    p
}

/// `p` with its wheels on a rigid frame (`suspension = "none"`).
fn rigid(mut p: RideParams<f64>) -> RideParams<f64> {
    p.suspension = SUSPENSION_NONE as f64;
    p
}

fn no_damping(p: &mut RideParams<f64>) {
    for spec in RIDE_PARAMS {
        if spec.name.contains("damping") {
            p.set(spec.name, 0.0);
        }
    }
}

fn run(p: &RideParams<f64>) -> RideOutcome<f64> {
    simulate(p, &none())
}

/// Runs `steps` steps from `st`, calling `f` with the step index and state.
fn integrate(
    s: &RideSetup<f64>,
    st: &mut RideState<f64>,
    steps: u32,
    mut f: impl FnMut(u32, &RideState<f64>),
) {
    let t = none();
    for i in 0..steps {
        step(s, st, &t, i);
        f(i, st);
    }
}

// ---------------------------------------------------------------- statics

#[test]
fn static_equilibrium_on_flat_ground_nothing_moves_and_deflections_are_weight_over_stiffness() {
    let p = rigid(flat(2.0));
    let s = RideSetup::new(&p, &none());
    assert_eq!(s.invalid, None);
    let q0 = s.q0;

    // Nothing moves: the run starts in the equilibrium the set-up solved.
    let mut st = RideState::initial(&s);
    let (mut dq, mut dv) = (0.0f64, 0.0f64);
    integrate(&s, &mut st, s.steps, |_, st| {
        for (i, q) in q0.iter().enumerate() {
            dq = dq.max((st.q[i] - q).abs());
            dv = dv.max(st.v[i].abs());
        }
    });
    assert!(dq < 1e-12 && dv < 1e-12, "drift {dq:e} m, {dv:e} m/s");
    let out = run(&p);
    assert_eq!(out.status, STATUS_OK as f64);
    for a in [
        out.chest_awx,
        out.chest_awy,
        out.chest_awz,
        out.head_awx,
        out.head_awy,
        out.head_awz,
    ] {
        assert!(a < 1e-10, "{a:e}");
    }
    assert_eq!(out.lift_off, 0.0);

    // Deflections = load / stiffness, and the loads carry the weights.
    let g = 9.806_65;
    let weight = (p.wheelchair_mass_kg + p.occupant_mass_kg) * g;
    let load = |w: &Wheel<f64>| -> f64 {
        let z: f64 = (0..N_DOF).map(|i| w.jz[i] * q0[i]).sum();
        w.stiffness * -z // deflection = r − (r + J_z q)
    };
    let loads: Vec<f64> = s.wheels.iter().map(load).collect();
    let total: f64 = loads.iter().sum();
    assert!((total / weight - 1.0).abs() < 1e-12, "{total} vs {weight}");
    // Left and right share equally; the front/rear split is the rigid
    // statics of the combined CG, up to the shift of the masses with the
    // static pitch θ₀ (the CG, h above the ground, moves h θ₀ fore-aft;
    // the tyre-preload geometric term is of the same order): bounded by
    // 2 h |θ₀| / L of the weight.
    assert!((loads[0] - loads[1]).abs() < 1e-9 && (loads[2] - loads[3]).abs() < 1e-9);
    // (The drive wheels, 0 and 1, are the front ones by default.)
    assert_eq!(p.drive_position, DRIVE_FRONT as f64);
    let front = weight * s.cg[0] / p.wheelbase_m;
    let shift = 2.0 * s.cg[2] * q0[Q_PITCH].abs() / p.wheelbase_m;
    assert!(
        ((loads[0] + loads[1] - front) / weight).abs() < shift,
        "{loads:?} vs {front}, bound {shift}"
    );
    // The trace reports the same loads.
    let (_, rows) = simulate_traced(&p, &none(), 100);
    let col = |n: &str| RIDE_TRACE_COLUMNS.iter().position(|c| *c == n).unwrap();
    for (w, name) in ["load_dl_n", "load_dr_n", "load_cl_n", "load_cr_n"]
        .iter()
        .enumerate()
    {
        assert!((rows[5][col(name)] - loads[w]).abs() < 1e-8, "{name}");
    }
    // Cushion, spine and neck carry exactly what sits on them.
    let m = |b: usize| s.bodies[b].mass;
    let cushion = (m(BODY_PELVIS) + m(BODY_CHEST) + m(BODY_HEAD)) * g;
    assert!((-q0[Q_PELVIS] * p.cushion_stiffness_n_per_m / cushion - 1.0).abs() < 1e-12);
    assert!(
        (-q0[Q_SPINE] * p.spine_stiffness_n_per_m / ((m(BODY_CHEST) + m(BODY_HEAD)) * g) - 1.0)
            .abs()
            < 1e-12
    );
    assert!(
        (-q0[Q_NECK] * p.neck_axial_stiffness_n_per_m / (m(BODY_HEAD) * g) - 1.0).abs() < 1e-12
    );
    // The postural preload makes the joints neutral in the seated posture;
    // what the trunk leans is the frame's static pitch θ₀ amplified by the
    // inverted pendulum on the lumbar joint: k θ_c = G (θ₀ + θ_c), G = g Σ m
    // (z − z_lumbar) over chest and head, θ_c = G θ₀ / (k − G) (the head's
    // own lean on the neck adds a little).
    let lumbar_z = p.seat_height_m + LUMBAR_JOINT[1];
    let pendulum: f64 = [BODY_CHEST, BODY_HEAD]
        .iter()
        .map(|&b| g * m(b) * (s.bodies[b].cg[2] - lumbar_z))
        .sum();
    let k = p.lumbar_pitch_stiffness_nm_per_rad;
    let lean = pendulum * q0[Q_PITCH] / (k - pendulum);
    assert!(
        (q0[Q_CHEST_PITCH] / lean - 1.0).abs() < 0.15,
        "{} vs {lean}",
        q0[Q_CHEST_PITCH]
    );
    assert!(q0[Q_HEAD_PITCH].abs() < q0[Q_CHEST_PITCH].abs());
    assert!(q0[Q_ROLL].abs() < 1e-15);
}

// ---------------------------------------------------------- a natural mode

/// The frame's heave frequency, Hz, from the upward zero crossings of
/// z − z₀ over the run from `st` (linearly interpolated), and the number
/// of whole periods it spans.
fn heave_frequency(s: &RideSetup<f64>, mut st: RideState<f64>) -> (usize, f64) {
    let z0 = s.q0[Q_Z];
    let (mut prev, mut crossings) = (st.q[Q_Z] - z0, Vec::new());
    integrate(s, &mut st, s.steps, |i, st| {
        let now = st.q[Q_Z] - z0;
        if prev < 0.0 && now >= 0.0 {
            crossings.push((i as f64 + 1.0 - now / (now - prev)) * s.dt);
        }
        prev = now;
    });
    let n = crossings.len() - 1;
    (n, n as f64 / (crossings[n] - crossings[0]))
}

#[test]
fn single_wheel_bounce_frequency_is_sqrt_k_over_m() {
    let mut p = rigid(flat(1.0));
    no_damping(&mut p);
    let t = none();
    let mut s = RideSetup::new(&p, &t);
    // Only the frame's vertical coordinate moves, on the left drive tyre
    // alone: everything rides along, m = chair + occupant.
    s.free = [0.0; N_DOF];
    s.free[Q_Z] = 1.0;
    for w in 1..N_WHEELS {
        s.wheels[w].stiffness = 0.0;
    }
    s.finalize(&t);
    let m = p.wheelchair_mass_kg + p.occupant_mass_kg;
    assert!((s.mass[Q_Z][Q_Z] / m - 1.0).abs() < 1e-12);
    let k = p.drive_tyre_stiffness_n_per_m;
    assert!((s.q0[Q_Z] + m * 9.806_65 / k).abs() < 1e-12, "sag W/k");

    let mut st = RideState::initial(&s);
    st.q[Q_Z] += 0.002; // less than the 11 mm static sag: stays in contact
    let (n, f) = heave_frequency(&s, st);
    let expect = (k / m).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        n >= 3 && (f / expect - 1.0).abs() < 1e-4,
        "{f} Hz vs {expect} Hz"
    );
}

// ------------------------------------------------------- wheel-radius filter

#[test]
fn wheel_radius_filter_reaches_the_closed_form_depth_of_a_rectangular_ditch() {
    for r in [0.05f64, 0.075, 0.10, 0.178, 0.30] {
        for w in [0.02f64, 0.05, 0.10, 0.25] {
            for d in [0.002f64, 0.01, 0.05, 0.5] {
                let xs = [0.0, 1.0, 1.0, 1.0 + w, 1.0 + w, 3.0];
                let zs = [0.0, 0.0, -d, -d, 0.0, 0.0];
                let (e, slope) = envelope(&xs, &zs, 1.0 + w / 2.0, r);
                let reach = if w / 2.0 < r {
                    d.min(r - (r * r - w * w / 4.0).sqrt())
                } else {
                    d
                };
                assert!((e - (r - reach)).abs() < 1e-12, "r {r} w {w} d {d}: {e}");
                // Hanging on both edges the centre sits in a V (a one-sided
                // slope at the kink); resting on the bottom it is level.
                let edge = if reach < d {
                    (w / 2.0) / (r * r - w * w / 4.0).sqrt()
                } else {
                    0.0
                };
                assert!((slope.abs() - edge).abs() < 1e-9, "{slope} vs {edge}");
            }
        }
    }
    // Luo et al.'s ditch (100 mm wide, 50 mm deep): the 8-inch castor drops
    // 13.4 mm, the 0.178 m drive wheel 7.2 mm.
    let xs = [0.0f64, 1.0, 1.0, 1.1, 1.1, 2.0];
    let zs = [0.0f64, 0.0, -0.05, -0.05, 0.0, 0.0];
    assert!((0.10 - envelope(&xs, &zs, 1.05, 0.10).0 - 0.013_397).abs() < 1e-6);
    assert!((0.178 - envelope(&xs, &zs, 1.05, 0.178).0 - 0.007_167).abs() < 1e-6);

    // The simulated castor follows it: the effective profile's lowest point
    // under a single-cam castor is the closed-form depth.
    let mut p = with_profile(PROFILE_DITCH);
    p.castor_tyre_contact_length_m = 0.0;
    p.drive_tyre_contact_length_m = 0.0;
    let (_, rows) = simulate_traced(&p, &none(), 1);
    let col = |n: &str| RIDE_TRACE_COLUMNS.iter().position(|c| *c == n).unwrap();
    let low = |name: &str| rows.iter().map(|r| r[col(name)]).fold(0.0, f64::min);
    let (r_c, r_r) = (p.castor_radius_m, p.drive_wheel_radius_m);
    let reach = |r: f64| r - (r * r - 0.0025f64).sqrt();
    assert!((low("effective_cl_m") + reach(r_c)).abs() < 1e-4);
    assert!((low("effective_dl_m") + reach(r_r)).abs() < 1e-4);
    assert!(
        low("ground_cl_m") == -0.05,
        "the raw profile under it is the ditch"
    );
}

/// max over points p of a densely sampled polyline of z_p + √(r² − (x_p − x)²).
fn brute_force(xs: &[f64], zs: &[f64], x: f64, r: f64) -> f64 {
    let mut best = f64::NEG_INFINITY;
    let mut try_point = |px: f64, pz: f64| {
        let u = px - x;
        if u.abs() <= r {
            best = best.max(pz + (r * r - u * u).sqrt());
        }
    };
    for i in 0..xs.len() {
        try_point(xs[i], zs[i]);
        if i + 1 < xs.len() && xs[i + 1] > xs[i] {
            // Sample the part of the segment within reach densely.
            let (a, b) = (xs[i].max(x - r), xs[i + 1].min(x + r));
            let n = 4000;
            for k in 0..=n {
                let px = a + (b - a) * k as f64 / n as f64;
                let t = (px - xs[i]) / (xs[i + 1] - xs[i]);
                if (0.0..=1.0).contains(&t) {
                    try_point(px, zs[i] + t * (zs[i + 1] - zs[i]));
                }
            }
        }
    }
    // The level continuation beyond the ends.
    if x <= xs[0] {
        best = best.max(zs[0] + r);
    }
    if x >= xs[xs.len() - 1] {
        best = best.max(zs[xs.len() - 1] + r);
    }
    best
}

#[test]
fn envelope_is_the_exact_dilation_of_the_profile_and_its_slope_the_derivative() {
    let p = RideParams::defaults();
    let step = builtin_track(&with_profile(PROFILE_STEP)).unwrap();
    let ditch = builtin_track(&p).unwrap();
    let bumpy = (
        vec![0.0, 0.3, 0.35, 0.5, 0.52, 0.52, 0.8, 1.0, 1.0, 1.3],
        vec![0.0, 0.0, 0.03, -0.01, 0.02, 0.05, 0.05, -0.02, 0.0, 0.01],
    );
    let cases: Vec<(Vec<f64>, Vec<f64>)> = vec![
        (step.xs().to_vec(), step.zs().to_vec()),
        (ditch.xs().to_vec(), ditch.zs().to_vec()),
        bumpy,
    ];
    for (xs, zs) in &cases {
        let (lo, hi) = (xs[0] - 0.3, xs[xs.len() - 1] + 0.3);
        for r in [0.04, 0.10, 0.178] {
            for k in 0..700 {
                let x = lo + (hi - lo) * (k as f64 + 0.37) / 700.0;
                let (e, slope) = envelope(xs, zs, x, r);
                let b = brute_force(xs, zs, x, r);
                // Dense sampling finds tangent maxima to O(h²): 1e-6 m.
                assert!(
                    (e - b).abs() < 1e-6 && e >= b - 1e-12,
                    "x {x} r {r}: {e} vs {b}"
                );
                let h = 1e-7;
                let (ep, em) = (envelope(xs, zs, x + h, r).0, envelope(xs, zs, x - h, r).0);
                let (right, left) = ((ep - e) / h, (e - em) / h);
                if (right - left).abs() < 1e-3 && slope.abs() < 50.0 {
                    assert!(
                        (slope - 0.5 * (right + left)).abs() < 1e-3,
                        "x {x}: {slope}"
                    );
                }
            }
        }
    }
}

// ------------------------------------------------------------ suspension

#[test]
fn a_sprung_chair_stands_at_its_ride_height_with_each_spring_carrying_its_corner() {
    let p = flat(2.0);
    let t = none();
    let s = RideSetup::new(&p, &t);
    assert_eq!(s.invalid, None);
    // Nothing moves.
    let mut st = RideState::initial(&s);
    let q0 = s.q0;
    let mut drift = 0.0f64;
    integrate(&s, &mut st, s.steps, |_, st| {
        for (i, q) in q0.iter().enumerate() {
            drift = drift.max((st.q[i] - q).abs() + st.v[i].abs());
        }
    });
    assert!(drift < 1e-12, "{drift:e}");
    // Each tyre carries its spring's force (preload P_w plus k_w s_w) plus
    // its unsprung weight, the tyres together the whole weight; the
    // preloaded springs barely move from the design ride height (the rigid
    // statics' second-order shift). Q_const holds −P_w − m_u g on s_w.
    let g = 9.806_65;
    let weight = s.total_mass * g;
    let mut total = 0.0;
    for (w, wheel) in s.wheels.iter().enumerate() {
        let zc: f64 = (0..N_DOF).map(|i| wheel.jz[i] * q0[i]).sum();
        let tyre = wheel.stiffness * -zc;
        let sw = q0[Q_SUSPENSION + w];
        let unsprung = s.unsprung_mass[w] * g;
        let preload = -s.q_const[Q_SUSPENSION + w] - unsprung;
        let spring = preload + s.k_diag[Q_SUSPENSION + w] * sw;
        assert!(
            (tyre - spring - unsprung).abs() < 1e-9 * weight,
            "wheel {w}: {tyre} vs {spring} + {unsprung}"
        );
        let corner = wheel.static_load - unsprung;
        assert!(
            (preload - corner).abs() < 1e-9 * weight,
            "preload {preload} vs {corner}"
        );
        assert!(
            sw.abs() < 2e-3,
            "wheel {w} sits {sw} m from its ride height"
        );
        assert!(sw < wheel.bump_m && -sw < wheel.rebound_m);
        total += tyre;
    }
    assert!((total / weight - 1.0).abs() < 1e-12, "{total} vs {weight}");
    let expected = p.wheelchair_mass_kg + p.occupant_mass_kg;
    assert!((s.total_mass / expected - 1.0).abs() < 1e-12);
    // Without suspension the same chair has no spring coordinates at all.
    let r = RideSetup::new(&rigid(p), &t);
    for w in 0..N_WHEELS {
        assert_eq!(r.free[Q_SUSPENSION + w], 0.0);
        assert_eq!(r.wheels[w].jz[Q_SUSPENSION + w], 0.0);
    }
}

#[test]
fn a_trunk_too_soft_to_hold_its_posture_is_unstable_from_the_start() {
    // The chest-pitch diagonal of the static stiffness is k − G, G = g Σ m
    // (z − z_lumbar) over chest and head (the inverted pendulum on the
    // lumbar joint): below G the equilibrium is a maximum of the
    // potential, so the scenario is refused before it runs, on both
    // engines alike (the set-up is the host's).
    let p = flat(1.0);
    let s = RideSetup::new(&p, &none());
    let g = 9.806_65;
    let lumbar_z = p.seat_height_m + LUMBAR_JOINT[1];
    let pendulum: f64 = [BODY_CHEST, BODY_HEAD]
        .iter()
        .map(|&b| g * s.bodies[b].mass * (s.bodies[b].cg[2] - lumbar_z))
        .sum();
    for (factor, ok) in [(0.9, false), (2.0, true)] {
        let mut q = p;
        q.lumbar_pitch_stiffness_nm_per_rad = factor * pendulum;
        let o = run(&q);
        let expect = if ok { STATUS_OK } else { STATUS_UNSTABLE };
        assert_eq!(o.status, expect as f64, "k = {factor} G");
    }
    // Heavier occupants raise G: the calibrated 150 N m/rad holds Luo et
    // al.'s 65 kg and up to about 85 kg (docs/ride.md §8.9).
    let at = |kg: f64| {
        let mut q = p;
        q.occupant_mass_kg = kg;
        run(&q).status
    };
    assert_eq!(at(80.0), STATUS_OK as f64);
    assert_eq!(at(95.0), STATUS_UNSTABLE as f64);
}

#[test]
fn a_step_too_long_for_the_wheel_hop_is_refused_before_it_runs() {
    // ω dt of the stiffest mode, an unsprung mass on its tyre, spring and
    // end stop, must stay ≤ 1 (symplectic Euler runs away at 2).
    let mut p = with_profile(PROFILE_DITCH);
    p.castor_unsprung_mass_kg = 0.2;
    p.castor_tyre_stiffness_n_per_m = 4e5;
    p.bump_stop_stiffness_n_per_m = 1e6;
    p.dt_ms = 1.0;
    let s = RideSetup::new(&p, &none());
    let k = s.wheels[2].stiffness + s.k_diag[Q_SUSPENSION + 2] + s.bump_stop_k;
    let omega_dt = (k / 0.2f64).sqrt() * s.dt;
    assert!(omega_dt > 1.0, "{omega_dt}");
    let o = run(&p);
    assert_eq!(
        o.status,
        chairsim::models::ride::outcome::STATUS_STEP_TOO_LONG as f64
    );
    // A step short enough runs, and the same chair without suspension has
    // no wheel hop to resolve.
    p.dt_ms = 0.9 * p.dt_ms / omega_dt;
    assert_eq!(run(&p).status, STATUS_OK as f64);
    p.dt_ms = 1.0;
    assert_eq!(run(&rigid(p)).status, STATUS_OK as f64);
}

#[test]
fn the_sprung_mass_bounces_at_the_set_suspension_frequency() {
    // Frame heave only (pitch, roll and the occupant pinned: everything
    // above the springs rides along), near-rigid tyres and light wheels:
    // Σ k_w = ω² Σ m_corner = ω² × the sprung mass, so the heave frequency
    // is the one the parameters set, whatever the load split.
    for hz in [2.5, 4.0, 7.0] {
        let mut p = flat(2.0);
        no_damping(&mut p);
        p.drive_suspension_hz = hz;
        p.castor_suspension_hz = hz;
        p.drive_unsprung_mass_kg = 0.1;
        p.castor_unsprung_mass_kg = 0.1;
        p.drive_tyre_stiffness_n_per_m = 1e7;
        p.castor_tyre_stiffness_n_per_m = 1e7;
        p.dt_ms = 0.02;
        let t = none();
        let mut s = RideSetup::new(&p, &t);
        s.free = [0.0; N_DOF];
        s.free[Q_Z] = 1.0;
        for w in 0..N_WHEELS {
            s.free[Q_SUSPENSION + w] = 1.0;
        }
        s.finalize(&t);
        let mut st = RideState::initial(&s);
        st.v[Q_Z] = 0.02; // 1 mm: inside the travel
        let (n, f) = heave_frequency(&s, st);
        // The tyres in series lower each corner's rate by the factor
        // k_t/(k_w + k_t), the frequency by about half of k_w/k_t; the
        // wheels' 0.4 kg lower it further by far less. Bound: k_w/k_t.
        let soft = (0..N_WHEELS)
            .map(|w| s.k_diag[Q_SUSPENSION + w])
            .fold(0.0, f64::max)
            / p.drive_tyre_stiffness_n_per_m;
        assert!(
            n >= 3 && f < hz && 1.0 - f / hz < soft,
            "{f} Hz vs {hz} Hz (bound {soft})"
        );
    }
}

#[test]
fn end_stops_act_beyond_the_set_travel_and_nowhere_else() {
    let p = flat(1.0);
    let t = none();
    let s = RideSetup::new(&p, &t);
    let k = s.bump_stop_k;
    assert_eq!(k, p.bump_stop_stiffness_n_per_m);
    let stop = |w: usize, sw: f64| {
        let mut st = RideState::initial(&s);
        st.q[Q_SUSPENSION + w] = sw;
        let mut rep = Default::default();
        chairsim::models::ride::dynamics::forces(&s, &st, &t, 0, &mut rep);
        rep.stop_n[w]
    };
    for w in 0..N_WHEELS {
        let (bump, rebound) = (s.wheels[w].bump_m, s.wheels[w].rebound_m);
        let expect_bump = if w < 2 {
            p.drive_suspension_travel_m
        } else {
            p.castor_suspension_travel_m
        };
        assert_eq!((bump, rebound), (expect_bump, p.suspension_rebound_m));
        for sw in [-0.999 * rebound, 0.0, 0.5 * bump, 0.999 * bump] {
            assert_eq!(stop(w, sw), 0.0, "wheel {w} at {sw}");
        }
        for d in [1e-4, 3e-3] {
            assert!((stop(w, bump + d) + k * d).abs() < 1e-9 * k, "bump");
            assert!((stop(w, -rebound - d) - k * d).abs() < 1e-9 * k, "rebound");
        }
    }
    // Without suspension there are no stops.
    let r = RideSetup::new(&rigid(p), &t);
    assert_eq!(r.bump_stop_k, 0.0);
}

#[test]
fn the_drive_position_moves_the_drive_and_nothing_else() {
    let t = none();
    for (drive, drive_x) in [(DRIVE_FRONT, 1.0), (DRIVE_REAR, 0.0)] {
        let mut p = flat(1.0);
        p.drive_position = drive as f64;
        let s = RideSetup::new(&p, &t);
        let l = p.wheelbase_m;
        // Drive wheels (0, 1) on the front or rear axle, castors on the
        // other; the front axle starts at the road's origin.
        for w in 0..2 {
            assert_eq!(s.wheels[w].radius, p.drive_wheel_radius_m);
            assert_eq!(s.wheels[w].x0, drive_x * l - l);
            assert_eq!(s.wheels[w + 2].radius, p.castor_radius_m);
            assert_eq!(s.wheels[w + 2].x0, (1.0 - drive_x) * l - l);
        }
        assert_eq!(s.drive_front, drive == DRIVE_FRONT);
        // The static loads are the rigid statics of the combined CG.
        let weight = s.total_mass * 9.806_65;
        let front = weight * s.cg[0] / l;
        let front_pair = s.wheels[0].static_load + s.wheels[1].static_load;
        let expect = if drive == DRIVE_FRONT {
            front
        } else {
            weight - front
        };
        assert!((front_pair - expect).abs() < 1e-9 * weight);
        // The drive holds its own axle's fore-aft position: the frame
        // pitches about it, so its wheel centres do not move fore-aft with
        // pitch and the castors' move by their height difference.
        assert_eq!(s.wheels[0].jx[Q_PITCH], 0.0);
        let dz = p.castor_radius_m - p.drive_wheel_radius_m;
        assert!((s.wheels[2].jx[Q_PITCH] - dz).abs() < 1e-15);
    }
    // The traction of a finite drive is capped by the drive wheels' load:
    // on a flat road, kicked backwards, it pushes with μ × their load.
    for drive in [DRIVE_FRONT, DRIVE_REAR] {
        let mut p = flat(0.01);
        p.drive_position = drive as f64;
        p.drive_time_constant_s = 0.01;
        let s = RideSetup::new(&p, &t);
        let mut st = RideState::initial(&s);
        st.v[Q_X] = -1.0;
        let mut rep = Default::default();
        chairsim::models::ride::dynamics::forces(&s, &st, &t, 0, &mut rep);
        let cap = p.mu_tyre_ground * (rep.load[0] + rep.load[1]);
        assert!((rep.traction_n - cap).abs() < 1e-9 * cap, "{drive}");
        let other = p.mu_tyre_ground * (rep.load[2] + rep.load[3]);
        assert!(
            (cap - other).abs() > 0.05 * cap,
            "the axles carry different loads"
        );
    }
}

// ------------------------------------------------------------------ energy

#[test]
fn energy_is_conserved_without_damping_and_decays_with_it() {
    // The rigid chair, and the sprung one kicked hard enough that its
    // wheels hit the bump and rebound stops.
    energy_check(rigid(flat(3.0)), 0.0);
    let p = flat(3.0);
    let s = RideSetup::new(&p, &none());
    let mut st = RideState::initial(&s);
    st.v[Q_SUSPENSION] = 10.0;
    st.v[Q_SUSPENSION + 3] = -10.0;
    let mut engaged = [false; 2];
    integrate(&s, &mut st, 2000, |_, st| {
        let (a, b) = (st.q[Q_SUSPENSION], st.q[Q_SUSPENSION + 3]);
        engaged[0] |= a > s.wheels[0].bump_m || b > s.wheels[3].bump_m;
        engaged[1] |= a < -s.wheels[0].rebound_m || b < -s.wheels[3].rebound_m;
    });
    assert_eq!(engaged, [true, true], "the kick reaches both stops");
    // Stops of 200 kN/m on an 8 kg wheel: ω dt = 0.1 at 0.5 ms, so the
    // bounded oscillation would be ~5 % of the kick; at 0.1 ms it is the
    // same O(ω dt) bound as for the rigid chair's stiffest mode.
    let mut fine = p;
    fine.dt_ms = 0.1;
    energy_check(fine, 10.0);
}

fn energy_check(damped: RideParams<f64>, suspension_kick_mps: f64) {
    let t = none();
    let kick = |st: &mut RideState<f64>| {
        st.v[Q_Z] = 0.02;
        st.v[Q_PITCH] = 0.05;
        st.v[Q_ROLL] = 0.03;
        st.v[Q_PELVIS] = 0.02;
        st.v[Q_CHEST_PITCH] = 0.1;
        st.v[Q_HEAD_ROLL] = 0.1;
        st.v[Q_SUSPENSION] += suspension_kick_mps;
        st.v[Q_SUSPENSION + 3] -= suspension_kick_mps;
    };
    let mut p = damped;
    no_damping(&mut p);
    let s = RideSetup::new(&p, &t);
    let e_eq = mechanical_energy(&s, &RideState::initial(&s), &t, 0);
    let mut st = RideState::initial(&s);
    kick(&mut st);
    let e0 = mechanical_energy(&s, &st, &t, 0);
    let excess = e0 - e_eq;
    assert!(excess > 0.01, "{excess}");
    let (mut worst, mut tail, mut n) = (0.0f64, 0.0, 0);
    integrate(&s, &mut st, s.steps, |i, st| {
        let e = mechanical_energy(&s, st, &t, i + 1);
        worst = worst.max((e - e0).abs());
        if i > s.steps - 2000 {
            tail += e;
            n += 1;
        }
    });
    // Symplectic Euler: bounded oscillation (O(ω dt) of each mode's
    // energy), no drift.
    assert!(worst < 0.02 * excess, "{worst} of {excess}");
    assert!((tail / n as f64 - e0).abs() < 2e-3 * excess);

    let p = damped;
    let s = RideSetup::new(&p, &t);
    let mut st = RideState::initial(&s);
    kick(&mut st);
    let e0 = mechanical_energy(&s, &st, &t, 0);
    let mut last = e0;
    integrate(&s, &mut st, s.steps, |i, st| {
        if (i + 1) % 40 == 0 {
            let e = mechanical_energy(&s, st, &t, i + 1);
            assert!(e <= last + 1e-3 * (e0 - e_eq), "energy rose at step {i}");
            last = e;
        }
    });
    assert!(
        last - e_eq < 1e-3 * (e0 - e_eq),
        "{} of {}",
        last - e_eq,
        e0 - e_eq
    );
}

// ---------------------------------------------------------------- Luo et al.

/// Luo et al. Tables 4 and 5: (road, chest a_v, head a_v), m/s².
const LUO_TABLES_4_5: [(u32, f64, f64); 2] = [
    (PROFILE_DITCH, 0.1891, 0.2932),
    (PROFILE_STEP, 0.2531, 0.2975),
];

#[test]
fn nominal_runs_reproduce_luo_tables_4_and_5() {
    // docs/ride.md §8.7: Luo et al.'s front-drive, independently sprung
    // chair at their stated conditions (0.28 m/s, their roads, a 65 kg
    // occupant), the unknowns calibrated inside their published ranges.
    // Chest on both roads and head over the ditch lie within 15 % of the
    // tables. The step head lies at +15.0 %: the model's head step/ditch
    // ratio is 1.37 where Luo et al.'s is 1.01, so no balance of the two
    // heads puts both inside 15 % with a margin (§8.7). It is pinned here
    // at that edge so that a change that moves it is seen.
    let mut head = [0.0; 2];
    for (k, (road, chest, head_luo)) in LUO_TABLES_4_5.into_iter().enumerate() {
        let o = run(&with_profile(road));
        assert_eq!(o.status, STATUS_OK as f64);
        assert_eq!(o.lift_off, 0.0, "road {road}");
        let rel = |a: f64, b: f64| a / b - 1.0;
        assert!(
            rel(o.chest_av, chest).abs() < 0.15,
            "road {road} chest {}",
            o.chest_av
        );
        if road == PROFILE_DITCH {
            assert!(
                rel(o.head_av, head_luo).abs() < 0.15,
                "ditch head {}",
                o.head_av
            );
        } else {
            let e = rel(o.head_av, head_luo);
            assert!(
                (0.14..0.16).contains(&e),
                "step head {} ({e:+.3})",
                o.head_av
            );
        }
        // The head swings more than the chest (Luo et al. §5.2, §5.3), and
        // the annoyance rates follow from a_v by Luo et al.'s §3.2.
        assert!(o.head_av > o.chest_av);
        let rate = |a: f64| 100.0 * Annoyance::LUO_2023.rate(a);
        assert!((o.annoyance_head_pct - rate(o.head_av)).abs() < 1e-12);
        head[k] = o.head_av;
    }
    let ratio = head[1] / head[0];
    assert!((1.30..1.45).contains(&ratio), "head step/ditch {ratio}");
    // The step pitches the frame nose-up by about arctan(0.04/0.65) = 3.5°.
    let step = run(&with_profile(PROFILE_STEP));
    assert!(
        step.pitch_max_deg < -3.3 && step.pitch_max_deg > -4.2,
        "{}",
        step.pitch_max_deg
    );
}

/// The chair and occupant of the ride model before issue 13: rear drive,
/// no suspension, its wheelbase, CG, inertias, seat, occupant and joints.
fn pre_issue_13(profile: u32) -> RideParams<f64> {
    let mut p = rigid(with_profile(profile));
    p.drive_position = DRIVE_REAR as f64;
    p.wheelbase_m = 0.55;
    p.wheelchair_cg_x_m = 0.22;
    p.wheelchair_pitch_inertia_kgm2 = 3.0;
    p.wheelchair_roll_inertia_kgm2 = 2.5;
    p.seat_x_m = 0.15;
    p.occupant_mass_kg = chairsim::models::ride::params::TABLE3_MASS_KG;
    p.cushion_stiffness_n_per_m = 2e4;
    p.lumbar_pitch_stiffness_nm_per_rad = 300.0;
    p.neck_pitch_stiffness_nm_per_rad = 85.0;
    p.neck_pitch_damping_nms_per_rad = 4.0;
    p.drive_tyre_contact_length_m = 0.06;
    p.castor_tyre_contact_length_m = 0.04;
    p
}

#[test]
fn the_rigid_rear_drive_chair_is_the_model_before_issue_13_bit_for_bit() {
    // The drive position and the suspension were added without touching
    // the rigid rear-drive path: its chest and head a_v are the ones the
    // model printed at commit 5626788 (`chairsim simulate --model ride
    // --set profile=ditch|step` then), to the last bit.
    let ditch = run(&pre_issue_13(PROFILE_DITCH));
    let step = run(&pre_issue_13(PROFILE_STEP));
    assert_eq!(
        [ditch.chest_av, ditch.head_av, step.chest_av, step.head_av],
        [
            0.20901350344889144,
            0.2833760264433325,
            0.38229212938559143,
            0.6301500779851097
        ]
    );
}

#[test]
fn the_unsprung_rear_drive_chair_is_the_harsher_one_on_the_step() {
    // The chair the ride model had before issue 13 (rear drive, castors
    // leading, no suspension): its step is harsher than Luo et al.'s
    // front-drive sprung chair's, and its head a_v far outside Table 5 —
    // the gap issue 13 closed.
    let old = run(&pre_issue_13(PROFILE_STEP));
    let new = run(&with_profile(PROFILE_STEP));
    assert!(
        old.head_av > 1.2 * new.head_av,
        "{} vs {}",
        old.head_av,
        new.head_av
    );
    assert!(old.head_av / 0.2975 - 1.0 > 1.0, "{}", old.head_av);
}

// ------------------------------------------------------------- monotonicity

#[test]
fn deeper_ditch_gives_more_vibration_until_both_wheels_bridge_it() {
    let at = |d: f64| {
        let mut p = with_profile(PROFILE_DITCH);
        p.ditch_depth_m = d;
        run(&p)
    };
    let depths = [0.002, 0.004, 0.006, 0.009, 0.012];
    let outs: Vec<_> = depths.iter().map(|&d| at(d)).collect();
    for k in 1..outs.len() {
        assert!(
            outs[k].chest_av > outs[k - 1].chest_av,
            "chest at {}",
            depths[k]
        );
        assert!(
            outs[k].head_av > outs[k - 1].head_av,
            "head at {}",
            depths[k]
        );
    }
    // Below the castor's 13.4 mm reach nothing changes: the wheels never
    // touch the bottom (the geometric filter), so 20, 50 and 100 mm match.
    let deep = [at(0.02), at(0.05), at(0.10)];
    for o in &deep[1..] {
        assert_eq!(o.values(), deep[0].values());
    }
    assert!(deep[0].head_av > outs[4].head_av);
}

#[test]
fn faster_gives_more_vibration() {
    for profile in [PROFILE_DITCH, PROFILE_STEP] {
        let mut last = (0.0, 0.0);
        for v in [0.1, 0.15, 0.2, 0.28, 0.4, 0.6] {
            let mut p = with_profile(profile);
            p.speed_mps = v;
            let o = run(&p);
            assert!(
                o.chest_av > last.0 && o.head_av > last.1,
                "profile {profile} at {v} m/s"
            );
            last = (o.chest_av, o.head_av);
        }
    }
}

// ---------------------------------------------------------------- numerics

#[test]
fn halving_dt_converges() {
    for profile in [PROFILE_DITCH, PROFILE_STEP] {
        let at = |dt: f64| {
            let mut p = with_profile(profile);
            p.dt_ms = dt;
            let o = run(&p);
            [o.chest_av, o.head_av]
        };
        let (a, b, c) = (at(1.0), at(0.5), at(0.25));
        for k in 0..2 {
            let (d1, d2) = ((a[k] - b[k]).abs(), (b[k] - c[k]).abs());
            assert!(
                d2 < 3e-3 * c[k] && d2 < d1,
                "{profile}/{k}: {a:?} {b:?} {c:?}"
            );
        }
    }
}

#[test]
fn f32_agrees_with_f64() {
    for profile in [PROFILE_DITCH, PROFILE_STEP, PROFILE_COMBINED] {
        let p = with_profile(profile);
        let a = run(&p);
        let b = simulate(&p.cast::<f32>(), &RideTables::<f32>::default());
        for (x, y) in [
            (a.chest_av, b.chest_av),
            (a.head_av, b.head_av),
            (a.pitch_max_deg, b.pitch_max_deg),
        ] {
            assert!(
                (x - y as f64).abs() < 2e-3 * x.abs(),
                "{profile}: {x} vs {y}"
            );
        }
        assert_eq!(b.status, 0.0);
    }
}

#[test]
fn streaming_weighting_matches_the_record_filter() {
    let fs = 1000.0;
    let signal: Vec<f64> = (0..20_000)
        .map(|i| {
            let t = i as f64 / fs;
            (2.0 * t).sin() + 0.5 * (37.0 * t * t).sin() + if i == 5000 { 3.0 } else { 0.0 }
        })
        .collect();
    for w in [Weighting::Wk, Weighting::Wd] {
        let reference = WeightingFilter::new(w, fs).unwrap().apply(&signal);
        let f = StreamingWeighting::new(w, fs).unwrap();
        let mut state = [0.0; chairsim::models::ride::filter::FILTER_STATE];
        for (x, y) in signal.iter().zip(&reference) {
            assert!((f.push(&mut state, *x) - y).abs() < 1e-12);
        }
    }
    assert!(StreamingWeighting::new(Weighting::Wk, 150.0).is_err());
}

// ------------------------------------------------------------ roll, tables

#[test]
fn a_one_sided_obstacle_rolls_the_chair_and_a_full_width_one_does_not() {
    // Full width: no roll, to round-off (the elimination that solves the
    // equilibrium visits the left wheels before the right ones).
    let both = run(&with_profile(PROFILE_STEP));
    assert!(both.roll_max_deg.abs() < 1e-12, "{}", both.roll_max_deg);
    assert!(both.chest_awy < 1e-12 && both.head_awy < 1e-12);
    let side = |s: u32| {
        let mut p = with_profile(PROFILE_STEP);
        p.obstacle_side = s as f64;
        run(&p)
    };
    let (left, right) = (side(SIDE_LEFT), side(SIDE_RIGHT));
    // The left wheels climb: the left side goes up, roll negative.
    assert!(left.roll_max_deg < -1.0, "{}", left.roll_max_deg);
    assert!(left.chest_awy > 0.02 && left.head_awy > left.chest_awy);
    // Mirror images.
    assert!((left.roll_max_deg + right.roll_max_deg).abs() < 1e-9);
    assert!((left.head_av - right.head_av).abs() < 1e-9);
    assert!(left.roll_margin_deg < both.roll_margin_deg);
}

#[test]
fn a_file_profile_equal_to_the_built_in_one_gives_the_same_run() {
    let builtin = with_profile(PROFILE_COMBINED);
    let line = builtin_track(&builtin).unwrap();
    let pts: Vec<(f64, f64)> = line
        .xs()
        .iter()
        .copied()
        .zip(line.zs().iter().copied())
        .collect();
    let tables = RideTables::from_tracks(&pts, &pts).unwrap();
    let mut p = builtin;
    p.profile = PROFILE_FILE as f64;
    assert_eq!(simulate(&p, &tables).values(), run(&builtin).values());
    // Without a table the scenario reports it.
    assert_eq!(run(&p).status, STATUS_NO_PROFILE as f64);
    // Table checks.
    assert!(RideTables::from_tracks(&pts[..1], &pts).is_err());
    let mut bad = pts.clone();
    bad[3].0 = -1.0;
    let e = RideTables::from_tracks(&pts, &bad).unwrap_err();
    assert!(
        e.to_string().contains("right") && e.to_string().contains("point 3"),
        "{e}"
    );
}

#[test]
fn a_raised_level_road_is_rest_and_the_drive_option_slows_at_the_step() {
    // Translation invariance: a level road 1 m up is rest, from level.
    let pts = [(0.0, 1.0), (3.0, 1.0)];
    let tables = RideTables::from_tracks(&pts, &pts).unwrap();
    let mut p = with_profile(PROFILE_FILE);
    p.duration_s = 2.0;
    let o = simulate(&p, &tables);
    assert_eq!(o.status, STATUS_OK as f64);
    // The pitch is the static one the chair has on any level road.
    let level = run(&flat(2.0));
    assert!(o.head_av < 1e-10, "{}", o.head_av);
    assert!((o.pitch_max_deg - level.pitch_max_deg).abs() < 1e-9);

    // A finite-bandwidth drive lets the chair slow where the castors climb
    // (the rear-drive chair, pushing its castors up the step).
    let mut p = rigid(with_profile(PROFILE_STEP));
    p.drive_position = DRIVE_REAR as f64;
    p.drive_time_constant_s = 0.3;
    let (o, rows) = simulate_traced(&p, &none(), 10);
    assert_eq!(o.status, STATUS_OK as f64);
    let col = RIDE_TRACE_COLUMNS
        .iter()
        .position(|c| *c == "speed_mps")
        .unwrap();
    let slowest = rows.iter().map(|r| r[col]).fold(f64::INFINITY, f64::min);
    assert!(slowest < 0.9 * p.speed_mps, "{slowest}");
    let ideal = simulate_traced(&with_profile(PROFILE_STEP), &none(), 10).1;
    assert!(ideal.iter().all(|r| r[col] == 0.28));

    // A chair whose combined CG is behind its rear axle cannot stand.
    let mut p = with_profile(PROFILE_DITCH);
    p.wheelchair_cg_x_m = -0.3;
    p.seat_x_m = -0.3;
    assert_eq!(run(&p).status, 2.0);
}

// ------------------------------------------------- outputs vs src/comfort

#[test]
fn outputs_are_consistent_with_the_comfort_module() {
    for profile in [PROFILE_DITCH, PROFILE_STEP] {
        let p = with_profile(profile);
        let o = run(&p);
        let k2 = 1.4f64 * 1.4;
        let av = |x: f64, y: f64, z: f64| (k2 * x * x + k2 * y * y + z * z).sqrt();
        assert!((o.chest_av - av(o.chest_awx, o.chest_awy, o.chest_awz)).abs() < 1e-12);
        assert!((o.head_av - av(o.head_awx, o.head_awy, o.head_awz)).abs() < 1e-12);
        let class = comfort_class(o.chest_av.max(o.head_av)).unwrap();
        assert_eq!(o.comfort_class, comfort_code(class) as f64);
        let rate = |a: f64| 100.0 * Annoyance::LUO_2023.rate(a);
        assert!((o.annoyance_chest_pct - rate(o.chest_av)).abs() < 1e-12);
        assert!((o.annoyance_head_pct - rate(o.head_av)).abs() < 1e-12);

        // Limits from src/comfort/stability.rs for the combined CG; margins
        // are limit minus what the run reached.
        let s = RideSetup::new(&p, &none());
        let lim = limits(&p, &s);
        let deg = 180.0 / std::f64::consts::PI;
        assert!((o.pitch_limit_up_deg - lim.pitch_up * deg).abs() < 1e-12);
        assert!((o.roll_limit_deg - lim.roll * deg).abs() < 1e-12);
        let g = chairsim::comfort::stability::PitchGeometry {
            cg_to_rear_axle_m: s.cg[0],
            cg_height_m: s.cg[2],
            wheelbase_m: p.wheelbase_m,
        };
        let up = chairsim::comfort::stability::uphill_pitch_limit(&g);
        assert!((up * deg - o.pitch_limit_up_deg).abs() < 1e-12);
        assert!((o.roll_margin_deg - (o.roll_limit_deg - o.roll_max_deg.abs())).abs() < 1e-12);
        if o.pitch_max_deg < 0.0 {
            // Nose-up extreme (the step): the uphill margins are what it used.
            assert!(
                (o.pitch_margin_up_deg - (o.pitch_limit_up_deg + o.pitch_max_deg)).abs() < 1e-9
            );
            assert!((o.slip_margin_up_deg - (o.slip_angle_up_deg + o.pitch_max_deg)).abs() < 1e-9);
        }
        assert!(o.pitch_margin_up_deg > 0.0 && o.pitch_margin_down_deg > 0.0);
        assert!(o.slip_angle_down_deg > 0.0 && o.roll_limit_deg > 10.0);
    }
}

#[test]
fn slip_limits_follow_the_drive_wheels_where_they_are() {
    // docs/ride.md §5.3–§5.4, from the balances themselves: facing uphill
    // (θ = β) or downhill, the normal loads from the moments about each
    // contact, the driven pair's adhesion μ against the castors' rolling
    // resistance f; descending, the drive wheels held and the castors
    // rolling. Each scenario's limits must zero its own balance.
    let deg = std::f64::consts::PI / 180.0;
    let mut up = Vec::new();
    for drive in [DRIVE_FRONT, DRIVE_REAR] {
        let mut p = with_profile(PROFILE_DITCH);
        p.drive_position = drive as f64;
        let o = run(&p);
        let s = RideSetup::new(&p, &none());
        let (a, h, l) = (s.cg[0], s.cg[2], p.wheelbase_m);
        let (mu, f) = (p.mu_tyre_ground, p.rolling_resistance);
        let b = o.slip_angle_up_deg * deg;
        let rear = ((l - a) * b.cos() + h * b.sin()) / l;
        let front = (a * b.cos() - h * b.sin()) / l;
        let (driven, free) = if drive == DRIVE_FRONT {
            (front, rear)
        } else {
            (rear, front)
        };
        if o.slip_angle_up_deg < 89.9 {
            assert!(
                (mu * driven - f * free - b.sin()).abs() < 1e-9,
                "{drive} up"
            );
        }
        let b = o.slip_angle_down_deg * deg;
        let front = (a * b.cos() + h * b.sin()) / l;
        let rear = ((l - a) * b.cos() - h * b.sin()) / l;
        let (held, rolling) = if drive == DRIVE_FRONT {
            (front, rear)
        } else {
            (rear, front)
        };
        assert!(
            (mu * held + f * rolling - b.sin()).abs() < 1e-9,
            "{drive} down"
        );
        up.push(o.slip_angle_up_deg);
    }
    // A front drive unloads its driven wheels climbing; a rear drive loads
    // them: the same chair's limits differ.
    assert!(up[0] < up[1] - 1.0, "{up:?}");
}

/// The nominal figures and a one-at-a-time sensitivity, for docs/ride.md
/// §8.7: `cargo test --release --test suite -- --ignored --nocapture
/// ride::report`.
#[test]
#[ignore]
fn report() {
    let nominal = |p: &RideParams<f64>| {
        let mut q = *p;
        let mut out = [0.0; 4];
        for (k, prof) in [PROFILE_DITCH, PROFILE_STEP].into_iter().enumerate() {
            q.profile = prof as f64;
            let o = run(&q);
            out[2 * k] = o.chest_av;
            out[2 * k + 1] = o.head_av;
        }
        out
    };
    let base = RideParams::defaults();
    println!("undamped modes on level ground, Hz: {:.2?}", modes(&base));
    let s = RideSetup::new(&base, &none());
    for (name, b) in ["frame", "legs", "pelvis", "chest", "head"]
        .iter()
        .zip(&s.bodies)
    {
        let rel = [b.cg[0] - base.seat_x_m, b.cg[2] - base.seat_height_m];
        println!(
            "{name:7} {:.3} kg, CG {:.3?} (from seat point {:.3?}), I_pitch {:.3}, I_roll {:.3}",
            b.mass, b.cg, rel, b.i_pitch, b.i_roll
        );
    }
    println!(
        "total {:.3} kg, CG {:.4?}; q0 {:.5?}",
        s.total_mass, s.cg, s.q0
    );
    let loads: Vec<f64> = s.wheels.iter().map(|w| w.static_load).collect();
    println!("rigid static loads {loads:.1?}");
    println!(
        "nominal (ditch chest, head, step chest, head): {:.4?}",
        nominal(&base)
    );
    for profile in [PROFILE_DITCH, PROFILE_STEP, PROFILE_COMBINED] {
        println!("{profile}: {:?}", run(&with_profile(profile)));
    }
    for spec in RIDE_PARAMS {
        if spec.kind != chairsim::registry::Kind::Real || base.get(spec.name) == Some(0.0) {
            continue;
        }
        for f in [0.5, 2.0] {
            let mut p = base;
            let v = (base.get(spec.name).unwrap() * f).clamp(spec.min, spec.max);
            p.set(spec.name, v);
            println!("{:40} ×{f}: {:.3?}", spec.name, nominal(&p));
        }
    }
}

/// Undamped natural frequencies on level ground (every tyre and the cushion
/// in contact; the lag x pinned): eigenvalues of M⁻¹K by Cholesky and Jacobi.
#[allow(clippy::needless_range_loop)]
fn modes(p: &RideParams<f64>) -> Vec<f64> {
    let s = RideSetup::new(p, &none());
    // The free coordinates but the lag x, which has no stiffness.
    let keep: Vec<usize> = (0..N_DOF)
        .filter(|&i| i != Q_X && s.free[i] != 0.0)
        .collect();
    let n = keep.len();
    let mut kf = s.kg;
    for i in 0..N_DOF {
        kf[i][i] += s.k_diag[i];
    }
    kf[Q_PELVIS][Q_PELVIS] += s.cushion_k;
    for w in &s.wheels {
        for i in 0..N_DOF {
            for j in 0..N_DOF {
                kf[i][j] += w.stiffness * w.jz[i] * w.jz[j];
            }
        }
    }
    let k: Vec<Vec<f64>> = keep
        .iter()
        .map(|&i| keep.iter().map(|&j| kf[i][j]).collect())
        .collect();
    let m: Vec<Vec<f64>> = keep
        .iter()
        .map(|&i| keep.iter().map(|&j| s.mass[i][j]).collect())
        .collect();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let sum = m[i][j] - (0..j).map(|q| l[i][q] * l[j][q]).sum::<f64>();
            l[i][j] = if i == j { sum.sqrt() } else { sum / l[j][j] };
        }
    }
    // A = L⁻¹ K L⁻ᵀ.
    let mut x = vec![vec![0.0; n]; n];
    for c in 0..n {
        for i in 0..n {
            let sum = k[i][c] - (0..i).map(|q| l[i][q] * x[q][c]).sum::<f64>();
            x[i][c] = sum / l[i][i];
        }
    }
    let mut a = vec![vec![0.0; n]; n];
    for r in 0..n {
        for i in 0..n {
            let sum = x[r][i] - (0..i).map(|q| l[i][q] * a[r][q]).sum::<f64>();
            a[r][i] = sum / l[i][i];
        }
    }
    for _ in 0..100 {
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() < 1e-14 {
                    continue;
                }
                let th = 0.5 * (2.0 * a[p][q]).atan2(a[q][q] - a[p][p]);
                let (c, sn) = (th.cos(), th.sin());
                for r in 0..n {
                    let (rp, rq) = (a[r][p], a[r][q]);
                    a[r][p] = c * rp - sn * rq;
                    a[r][q] = sn * rp + c * rq;
                }
                for r in 0..n {
                    let (pr, qr) = (a[p][r], a[q][r]);
                    a[p][r] = c * pr - sn * qr;
                    a[q][r] = sn * pr + c * qr;
                }
            }
        }
    }
    let mut f: Vec<f64> = (0..n)
        .map(|i| a[i][i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    f.sort_by(f64::total_cmp);
    f
}
