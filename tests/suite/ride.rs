//! Physics tests of the ride model (src/models/ride, docs/ride.md §8): statics,
//! a natural frequency, the wheel-radius filter against closed forms and a
//! brute-force dilation, energy, the nominal Luo et al. runs, monotonic
//! trends, dt convergence, f32 against f64, roll from one-sided obstacles,
//! and the outputs' consistency with src/comfort.

use chairsim::comfort::iso2631::comfort_class;
use chairsim::comfort::{Annoyance, Weighting, WeightingFilter};
use chairsim::models::ride::dynamics::{RideState, mechanical_energy, step};
use chairsim::models::ride::filter::StreamingWeighting;
use chairsim::models::ride::outcome::{STATUS_NO_PROFILE, STATUS_OK, comfort_code};
use chairsim::models::ride::params::{
    PROFILE_COMBINED, PROFILE_DITCH, PROFILE_FILE, PROFILE_FLAT, PROFILE_STEP, SIDE_LEFT,
    SIDE_RIGHT,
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
    let p = flat(2.0);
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
    // statics of the combined CG, up to the second-order shift of the masses
    // with the static pitch and the tyre-preload geometric term (0.3 %).
    assert!((loads[0] - loads[1]).abs() < 1e-9 && (loads[2] - loads[3]).abs() < 1e-9);
    let rear = weight * (p.wheelbase_m - s.cg[0]) / p.wheelbase_m;
    assert!(
        ((loads[0] + loads[1]) / rear - 1.0).abs() < 5e-3,
        "{loads:?} vs {rear}"
    );
    // The trace reports the same loads.
    let (_, rows) = simulate_traced(&p, &none(), 100);
    let col = |n: &str| RIDE_TRACE_COLUMNS.iter().position(|c| *c == n).unwrap();
    for (w, name) in ["load_rl_n", "load_rr_n", "load_cl_n", "load_cr_n"]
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
    // The postural preload keeps the joints near the seated posture.
    assert!(q0[Q_CHEST_PITCH].abs() < 0.01 && q0[Q_HEAD_PITCH].abs() < 0.01);
    assert_eq!(q0[Q_ROLL], 0.0);
}

// ---------------------------------------------------------- a natural mode

#[test]
fn single_wheel_bounce_frequency_is_sqrt_k_over_m() {
    let mut p = flat(1.0);
    no_damping(&mut p);
    let t = none();
    let mut s = RideSetup::new(&p, &t);
    // Only the frame's vertical coordinate moves, on the rear-left tyre
    // alone: everything rides along, m = chair + occupant.
    s.free = [0.0; N_DOF];
    s.free[Q_Z] = 1.0;
    for w in 1..N_WHEELS {
        s.wheels[w].stiffness = 0.0;
    }
    s.finalize(&t);
    let m = p.wheelchair_mass_kg + p.occupant_mass_kg;
    assert!((s.mass[Q_Z][Q_Z] / m - 1.0).abs() < 1e-12);
    let k = p.rear_tyre_stiffness_n_per_m;
    assert!((s.q0[Q_Z] + m * 9.806_65 / k).abs() < 1e-12, "sag W/k");

    let mut st = RideState::initial(&s);
    st.q[Q_Z] += 0.002; // less than the 11 mm static sag: stays in contact
    let z0 = s.q0[Q_Z];
    let (mut prev, mut crossings) = (st.q[Q_Z] - z0, Vec::new());
    integrate(&s, &mut st, s.steps, |i, st| {
        let now = st.q[Q_Z] - z0;
        if prev < 0.0 && now >= 0.0 {
            crossings.push((i as f64 + 1.0 - now / (now - prev)) * s.dt);
        }
        prev = now;
    });
    let n = crossings.len() - 1;
    let f = n as f64 / (crossings[n] - crossings[0]);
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
    p.rear_tyre_contact_length_m = 0.0;
    let (_, rows) = simulate_traced(&p, &none(), 1);
    let col = |n: &str| RIDE_TRACE_COLUMNS.iter().position(|c| *c == n).unwrap();
    let low = |name: &str| rows.iter().map(|r| r[col(name)]).fold(0.0, f64::min);
    let (r_c, r_r) = (p.castor_radius_m, p.rear_wheel_radius_m);
    let reach = |r: f64| r - (r * r - 0.0025f64).sqrt();
    assert!((low("effective_cl_m") + reach(r_c)).abs() < 1e-4);
    assert!((low("effective_rl_m") + reach(r_r)).abs() < 1e-4);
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

// ------------------------------------------------------------------ energy

#[test]
fn energy_is_conserved_without_damping_and_decays_with_it() {
    let t = none();
    let kick = |st: &mut RideState<f64>| {
        st.v[Q_Z] = 0.02;
        st.v[Q_PITCH] = 0.05;
        st.v[Q_ROLL] = 0.03;
        st.v[Q_PELVIS] = 0.02;
        st.v[Q_CHEST_PITCH] = 0.1;
        st.v[Q_HEAD_ROLL] = 0.1;
    };

    let mut p = flat(3.0);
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

    let p = flat(3.0);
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

#[test]
fn nominal_ditch_lies_in_luo_table_4_range() {
    // Luo et al. Table 4 (ditch): chest 0.1891, head 0.2932 m/s².
    let out = run(&with_profile(PROFILE_DITCH));
    assert_eq!(out.status, STATUS_OK as f64);
    for (site, a) in [("chest", out.chest_av), ("head", out.head_av)] {
        assert!((0.19..=0.30).contains(&a), "{site} a_v {a}");
    }
    assert!(
        out.head_av > out.chest_av,
        "the head swings more (Luo et al. §5.2)"
    );
    assert_eq!(out.lift_off, 0.0);
}

#[test]
fn nominal_step_lies_above_luo_table_5_by_the_documented_factor() {
    // Luo et al. Table 5 (step): chest 0.2531, head 0.2975 m/s². The model
    // gives about 1.5× (chest) and 2.1× (head): its step is harsher than
    // its ditch, the seed's is not; docs/ride.md §8.7 gives the analysis.
    // This pins the gap so that a change that moves it is noticed.
    let out = run(&with_profile(PROFILE_STEP));
    let ditch = run(&with_profile(PROFILE_DITCH));
    assert_eq!(out.status, STATUS_OK as f64);
    assert!((0.30..=0.45).contains(&out.chest_av), "{}", out.chest_av);
    assert!((0.50..=0.75).contains(&out.head_av), "{}", out.head_av);
    assert!(out.chest_av > ditch.chest_av && out.head_av > ditch.head_av);
    // It climbs 40 mm over a 0.55 m wheelbase: about 4.2° nose-up.
    assert!(
        out.pitch_max_deg < -3.8 && out.pitch_max_deg > -5.5,
        "{}",
        out.pitch_max_deg
    );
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
    let both = run(&with_profile(PROFILE_STEP));
    assert_eq!(both.roll_max_deg, 0.0);
    assert_eq!(both.chest_awy, 0.0);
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
    assert!(o.head_av < 1e-10 && o.pitch_max_deg.abs() < 0.2);

    // A finite-bandwidth drive lets the chair slow where the castors climb.
    let mut p = with_profile(PROFILE_STEP);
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
    let n = N_DOF - 1; // the lag x (last) has no stiffness
    let mut k = s.kg;
    for i in 0..N_DOF {
        k[i][i] += s.k_diag[i];
    }
    k[Q_PELVIS][Q_PELVIS] += s.cushion_k;
    for w in &s.wheels {
        for i in 0..N_DOF {
            for j in 0..N_DOF {
                k[i][j] += w.stiffness * w.jz[i] * w.jz[j];
            }
        }
    }
    let m = s.mass;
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
