//! Physics validation of the crash model (docs/brief.md §6): analytic cases,
//! conservation, convergence in dt, monotonic trends, Matsika et al.'s balances.
//! Each test states the physics it checks; tolerances are derived from the
//! model's known approximations, not widened to pass.

use chairsim::models::crash::dynamics::{CrashState, StepReport, mechanical_energy, step};
use chairsim::models::crash::geometry::Setup;
use chairsim::models::crash::params::CrashParams;
use chairsim::models::crash::pulse::G;
use chairsim::models::crash::{CrashOutcome, Tables, run_setup, simulate};

use chairsim::num::vec2::v2;

use crate::harness::crash::{HELD_CHAIR, RAIL_REFERENCE_FIXED, params};

/// Every step's state and report after the onset, to `sim_duration_ms`
/// (past the point at rest where a run ends).
fn full_history(s: &Setup<f64>) -> Vec<(CrashState<f64>, StepReport<f64>)> {
    let tables = Tables::default();
    let mut st = CrashState::initial(s);
    for _ in 0..s.settle_steps {
        step(s, &mut st, &tables);
    }
    (0..s.sim_steps)
        .map(|_| {
            let rep = step(s, &mut st, &tables);
            (st, rep)
        })
        .collect()
}

/// Runs a set-up and returns every step's state and report after the onset.
fn history(s: &Setup<f64>, every: usize) -> Vec<(CrashState<f64>, StepReport<f64>)> {
    let mut rows = Vec::new();
    run_setup(s, &Tables::default(), every, &mut |_, st, rep| {
        rows.push((*st, *rep))
    });
    rows
}

fn hip(st: &CrashState<f64>) -> (f64, f64) {
    (st.occ_q[0], st.occ_q[1])
}

#[test]
fn static_rest_without_a_pulse_nothing_moves_and_nothing_creeps() {
    // Tilted seat, reclined back, braked chair on a 3° gradient: friction
    // must hold everything after settling, with no slow drift.
    for (tilt, floor) in [(0.0, 0.0), (20.0, 0.0), (0.0, 3.0), (30.0, -3.0)] {
        let p = params(&[
            ("pulse_peak_g", 0.0),
            ("obstacle", 0.0),
            ("sim_duration_ms", 3000.0),
            ("tilt_deg", tilt),
            ("recline_deg", 20.0),
            ("floor_pitch_deg", floor),
        ]);
        let s = Setup::new(&p);
        // All 3 s: a run itself ends once at rest.
        let rows = full_history(&s);
        let first = rows[0].0;
        let last = rows[rows.len() - 1].0;
        let max_move = rows
            .iter()
            .map(|(st, _)| {
                let (x, z) = hip(st);
                let (x0, z0) = hip(&first);
                ((x - x0).powi(2) + (z - z0).powi(2)).sqrt()
                    + (st.chair_q[0] - first.chair_q[0]).abs()
            })
            .fold(0.0, f64::max);
        assert!(
            max_move < 1e-3,
            "tilt {tilt} floor {floor}: moved {max_move} m"
        );
        // Creep: a regularised friction law would slide at a steady rate
        // under the static shear load; the stick–slip element must not. The
        // residual settling oscillation (≈0.1 mm) averages out over windows,
        // and the slow viscoelastic relaxation of the knee (c/k = 0.3 s) has
        // died out by the last second.
        let mean_x = |a: usize, b: usize| {
            rows[a..b]
                .iter()
                .map(|(st, _)| st.occ_q[0] + st.chair_q[0])
                .sum::<f64>()
                / (b - a) as f64
        };
        let n = rows.len();
        let drift = (mean_x(2 * n / 3, n) - mean_x(n / 3, 2 * n / 3)).abs();
        assert!(
            drift < 1e-5,
            "tilt {tilt} floor {floor}: creep {drift} m in 1 s"
        );
        // Translational speeds of hip and chair at the end.
        let v = [
            last.occ_v[0],
            last.occ_v[1],
            last.chair_v[0],
            last.chair_v[1],
        ]
        .iter()
        .map(|v| v.abs())
        .fold(0.0, f64::max);
        assert!(
            v < 1e-3,
            "tilt {tilt} floor {floor}: still moving at {v} m/s"
        );
    }
}

/// A rigid block on the tilted seat of a docked chair under a constant
/// pulse: backrest and footrest contacts removed, so only the two seat
/// contacts act (the inclined-plane problem). The cushion is made stiff and
/// near-critically damped so the rocking of the body on it dies within the
/// first 0.1 s: the closed form is for a rigid plane.
fn block_on_incline(tilt_deg: f64, mu: f64, pulse_g: f64) -> Vec<f64> {
    let p = params(&[
        ("seat_stiffness_n_per_m", 3e5),
        ("seat_damping_ns_per_m", 6000.0),
        ("occupant_model", 1.0),
        ("tiedowns", 2.0),
        ("feet_on_footrest", 0.0),
        ("obstacle", 0.0),
        ("tilt_deg", tilt_deg),
        ("mu_seat", mu),
        ("pulse_shape", 2.0),
        ("pulse_peak_g", pulse_g),
        ("pulse_duration_ms", 1000.0),
        ("sim_duration_ms", 301.0),
    ]);
    let mut s = Setup::new(&p);
    s.back.length = 0.0;
    // Slide at t = 0, 1, 2, 3 × 0.1 s.
    let every = (0.1 / s.dt).round() as usize;
    // The ischial contact point along the seat: it slides with the body but,
    // lying on the cushion, hardly moves when the body rocks on it.
    history(&s, every)
        .iter()
        .map(|(_, rep)| rep.ischial_along_seat)
        .collect()
}

#[test]
fn block_on_tilted_seat_slides_with_the_inclined_plane_acceleration() {
    // Along the seat (rising forward at θ): a_rel = a cosθ − g sinθ − μ (a sinθ + g cosθ).
    // Pulses stay below ≈0.8 g, where the rigid seated body would start to
    // topple forward about the seat front (CG ≈ 0.25 m above, 0.2 m behind it).
    // μ ≥ tan θ so the block holds on the seat before the pulse.
    for (tilt, mu, a_g) in [(10.0_f64, 0.2, 0.6), (0.0, 0.2, 0.5), (5.0, 0.1, 0.45)] {
        let th = tilt.to_radians();
        let expected = G * ((a_g * th.cos() - th.sin()) - mu * (a_g * th.sin() + th.cos()));
        assert!(expected > 1.0, "test case must slide");
        let s = block_on_incline(tilt, mu, a_g);
        // Second difference over 0.1 s steps, after the stick-to-slip transient.
        let measured = (s[3] - 2.0 * s[2] + s[1]) / 0.01;
        let err = (measured - expected).abs() / expected;
        eprintln!(
            "incline θ {tilt}° μ {mu} a {a_g} g: slide accel {measured:.4} vs closed form {expected:.4} m/s² ({:.2} %)",
            err * 100.0
        );
        assert!(
            err < 0.02,
            "tilt {tilt} μ {mu} a {a_g} g: {measured} vs {expected} m/s² ({err:.4})"
        );
    }
}

#[test]
fn block_below_the_slip_threshold_sticks() {
    // Threshold a* = g (sinθ + μ cosθ)/(cosθ − μ sinθ); at 0.9 a* the seat
    // only shears elastically: bounded offset, no sliding.
    for (tilt, mu) in [(10.0_f64, 0.3), (0.0, 0.45), (15.0, 0.3)] {
        let th = tilt.to_radians();
        let threshold_g = (th.sin() + mu * th.cos()) / (th.cos() - mu * th.sin());
        let s = block_on_incline(tilt, mu, 0.9 * threshold_g);
        let creep = (s[3] - s[2]).abs();
        assert!(
            creep < 2e-4,
            "tilt {tilt} μ {mu}: slid {creep} m in the last 0.1 s"
        );
        assert!(
            (s[3] - s[0]).abs() < 0.02,
            "tilt {tilt} μ {mu}: offset {}",
            s[3] - s[0]
        );
        // And just above the threshold it does slide.
        let s = block_on_incline(tilt, mu, 1.15 * threshold_g);
        assert!(
            s[3] - s[2] > 5e-3,
            "tilt {tilt} μ {mu}: no slide above threshold"
        );
    }
}

/// Quasi-static tipping run: rigid occupant held to the chair by high
/// friction, castors and braked wheels that do not slide, a slow ramp to a
/// constant deceleration of `fraction` × the static threshold.
fn tips_at(fraction: f64, facing: f64) -> (bool, f64) {
    let base = params(&[("occupant_model", 1.0), ("facing", facing)]);
    let threshold = simulate(&base, &Tables::default()).tip_threshold_g;
    let mut o = HELD_CHAIR.to_vec();
    o.extend([
        ("facing", facing),
        ("pulse_duration_ms", 2000.0),
        ("pulse_peak_g", fraction * threshold),
    ]);
    let p = params(&o);
    let o = simulate(&p, &Tables::default());
    // Below the threshold no wheel lifts at all; above it the chair goes
    // over (a steady deceleration past the threshold holds it past its
    // static tip angle).
    let lifted = o.wheelie > 0.5 || o.tipped_over > 0.5;
    (
        if fraction < 1.0 {
            lifted
        } else {
            o.tipped_over > 0.5
        },
        threshold,
    )
}

#[test]
fn tipping_happens_above_the_static_threshold_and_not_below() {
    // a_T h = g L: below it the trailing wheels stay down, above it they lift.
    for facing in [0.0, 1.0] {
        let (below, threshold) = tips_at(0.85, facing);
        let (above, _) = tips_at(1.15, facing);
        assert!(
            threshold > 0.1 && threshold < 2.0,
            "threshold {threshold} g"
        );
        assert!(!below, "facing {facing}: tipped at 0.85 × {threshold:.3} g");
        assert!(
            above,
            "facing {facing}: did not tip at 1.15 × {threshold:.3} g"
        );
    }
}

#[test]
fn tip_threshold_is_l_over_h_of_the_combined_cg() {
    // Raising the wheelchair CG lowers the threshold; moving it rearward
    // (away from the castors) raises it; a longer wheelbase does not change
    // the forward threshold but does the rearward one.
    let t = |o: &[(&str, f64)]| simulate(&params(o), &Tables::default()).tip_threshold_g;
    let base = t(&[]);
    assert!(t(&[("wheelchair_cg_height_m", 0.45)]) < base);
    assert!(t(&[("wheelchair_cg_x_m", 0.35)]) > base);
    assert!((t(&[("wheelbase_m", 0.55)]) - base).abs() < 1e-12);
    assert!(t(&[("facing", 1.0), ("wheelbase_m", 0.55)]) > t(&[("facing", 1.0)]));
    // A heavy powered chair with a low CG is far more stable forward.
    assert!(
        t(&[
            ("wheelchair_mass_kg", 150.0),
            ("wheelchair_cg_height_m", 0.25)
        ]) > 1.5 * base
    );
}

/// Frictionless, undamped parameters under a constant pulse (a uniform,
/// conservative body force), starting unsettled so bodies drop and bounce.
fn conservative(dt_ms: f64) -> CrashParams<f64> {
    let mut o: Vec<(&str, f64)> = vec![
        ("settle_ms", 0.0),
        ("dt_ms", dt_ms),
        ("sim_duration_ms", 400.0),
        ("pulse_shape", 2.0),
        ("pulse_peak_g", 2.0),
        ("pulse_duration_ms", 5000.0),
        ("obstacle", 0.0),
        ("rolling_resistance", 0.0),
    ];
    for name in [
        "mu_seat",
        "mu_backrest",
        "mu_footrest",
        "mu_wheel_floor",
        "mu_body_floor",
        "mu_obstacle",
        "tyre_damping_ns_per_m",
        "seat_damping_ns_per_m",
        "backrest_damping_ns_per_m",
        "footrest_damping_ns_per_m",
        "floor_damping_ns_per_m",
        "obstacle_damping_ns_per_m",
        "lumbar_damping_nms_per_rad",
        "neck_damping_nms_per_rad",
        "knee_damping_nms_per_rad",
    ] {
        o.push((name, 0.0));
    }
    params(&o)
}

/// Largest energy excursion from the initial energy, J, and the kinetic
/// energy scale of the run.
fn energy_error(dt_ms: f64) -> (f64, f64) {
    let p = conservative(dt_ms);
    let s = Setup::new(&p);
    let tables = Tables::default();
    let mut st = CrashState::initial(&s);
    let e0 = mechanical_energy(&s, &st, &tables);
    let (mut worst, mut ke_max) = (0.0_f64, 0.0_f64);
    for _ in 0..s.sim_steps {
        step(&s, &mut st, &tables);
        let e = mechanical_energy(&s, &st, &tables);
        worst = worst.max((e - e0).abs());
        let v = st.chair_v[0].hypot(st.chair_v[1]);
        ke_max = ke_max.max(
            0.5 * s.chair_mass * v * v + 0.5 * s.occ_mass * st.occ_v[0].hypot(st.occ_v[1]).powi(2),
        );
    }
    (worst, ke_max)
}

#[test]
fn energy_is_conserved_without_friction_and_damping() {
    let (err, ke) = energy_error(0.1);
    assert!(ke > 50.0, "the run must be energetic: KE {ke} J");
    assert!(err / ke < 5e-3, "energy error {err} J of {ke} J");
    // Symplectic Euler: the bounded energy error is first order in dt.
    let (err_half, _) = energy_error(0.05);
    let ratio = err / err_half;
    eprintln!(
        "energy: max |E - E0| = {err:.4} J (dt 0.1 ms), {err_half:.4} J (0.05 ms), KE scale {ke:.1} J"
    );
    assert!(
        ratio > 1.6 && ratio < 2.6,
        "error ratio on halving dt: {ratio}"
    );
}

// ------------------------------------------------------------ energy audit

#[test]
fn the_energy_audit_passes_a_conservative_run_and_its_kinetic_energy_is_the_work_done() {
    use chairsim::models::crash::outcome::STATUS_OK;
    // The conservative run drops and bounces every body under gravity and
    // a constant 2 g pulse: kinetic energy comes and goes, and all of it is
    // the body load's work less what the springs hold. The audit must not
    // call that a gain, and its inputs must balance: the gain of kinetic
    // energy over the work equals the loss of the rest of the mechanical
    // energy (springs and body-load potential), step by step.
    let s = Setup::new(&conservative(0.1));
    let tables = Tables::default();
    let out = run_setup(&s, &tables, 0, &mut |_, _, _| {});
    assert_eq!(out.status, STATUS_OK as f64, "{out:?}");
    let mut st = CrashState::initial(&s);
    let (mut work, mut start, mut worst, mut ke_max) = (0.0, None, 0.0_f64, 0.0_f64);
    for _ in 0..s.sim_steps {
        // The report is the step's start state's, as in the tracker.
        let rep = step(&s, &mut st, &tables);
        let (ke0, el0) = *start.get_or_insert((rep.kinetic_j, rep.elastic_j));
        ke_max = ke_max.max(rep.kinetic_j);
        let residual = (rep.kinetic_j - ke0) + (rep.elastic_j - el0) - work;
        worst = worst.max(residual.abs());
        let load = s.gravity + v2(s.facing * rep.pulse_mps2, 0.0);
        work += load.dot(rep.momentum) * s.dt;
    }
    assert!(ke_max > 50.0, "the run must be energetic: KE {ke_max} J");
    // The mechanical energy's own error bound (5e-3 of the kinetic scale,
    // energy_is_conserved_without_friction_and_damping) and, for summing
    // the work on the start-of-step momentum where the step moves on the
    // new one, dt b·(p_end − p_0): a telescoping sum, well under a joule.
    eprintln!("energy audit residual {worst:.4} J of {ke_max:.1} J");
    assert!(
        worst < 5e-3 * ke_max + 1.0,
        "residual {worst} J of {ke_max} J"
    );
}

#[test]
fn a_run_that_makes_energy_is_not_ok() {
    use chairsim::models::crash::outcome::STATUS_ENERGY_GAIN;
    // Issue 11: nothing checked that a run kept to the energy the loads put
    // in. Negative seat damping pumps energy into the occupant at every
    // bounce on the cushion, as an integrator instability does: the audit
    // must flag it, where the same run with the damping's sign flipped is ok.
    let tables = Tables::default();
    let mut s = Setup::new(&params(&[("obstacle", 0.0), ("pulse_peak_g", 0.0)]));
    s.seat_law.damping = -800.0;
    let out = run_setup(&s, &tables, 0, &mut |_, _, _| {});
    assert_eq!(out.status, STATUS_ENERGY_GAIN as f64, "{out:?}");
    s.seat_law.damping = 800.0;
    let out = run_setup(&s, &tables, 0, &mut |_, _, _| {});
    assert_eq!(out.status, 0.0, "{out:?}");
}

#[test]
fn a_body_part_that_reaches_the_padding_from_behind_meets_nothing() {
    use chairsim::models::crash::outcome::STATUS_OK;
    // Issue 11: rail-reference scenario 1595 (seed 42). The chair goes over
    // backwards, and at 1.62 s the occupant, upside down behind it, slid
    // into the backrest's strip across its end already 10 cm deep: the
    // padding's densification pushed with 640 kN from the first step and
    // made 9 kJ of kinetic energy out of nothing (HIC15 35 000; status ok,
    // then energy_gain once the audit came). A padded contact now engages
    // only from its front: the run is ok, and no contact force comes near
    // that.
    let o = [
        ("mu_seat", 0.3450126164383561),
        ("mu_footrest", 0.71278900741342),
        ("mu_wheel_floor", 0.4453210334005284),
        ("footrest_angle_deg", 21.56496588540452),
        ("recline_deg", 16.542225349309),
        ("tilt_deg", 1.4554875938352907),
        ("occupant_mass_kg", 103.81339475635444),
        ("obstacle_distance_m", 0.39160189692584163),
        ("rear_brakes", 1.0),
    ];
    let s = Setup::new(&params(&[&o[..], &RAIL_REFERENCE_FIXED[..]].concat()));
    let (mut back, mut seat) = (0.0_f64, 0.0_f64);
    let out = run_setup(&s, &Tables::default(), 1, &mut |_, _, rep| {
        back = back.max(rep.back_normal_n);
        seat = seat.max(rep.seat_normal_n);
    });
    assert_eq!(out.status, STATUS_OK as f64, "{out:?}");
    // The occupant's whole weight at the pulse's 5 g is 5 kN.
    assert!(
        back < 20e3 && seat < 20e3,
        "backrest {back:.0} N, seat {seat:.0} N"
    );
    assert!(out.hic15 < 1000.0, "HIC15 {}", out.hic15);
}

#[test]
fn a_table_edge_that_reaches_the_torso_across_its_end_meets_nothing() {
    use chairsim::models::crash::outcome::STATUS_OK;
    // Issue 11: rail-reference scenario 2453 (seed 42), an unbraked chair
    // that goes over backwards. At 0.543 s the table's edge reached the
    // torso's front face across its end, already deep, and the obstacle law
    // stored 3.9 kJ in one step, which became motion: status energy_gain
    // once the audit came (ok before it). The edge contacts now engage from
    // the face's front only; the spheres meet a corner beyond the face.
    let o = [
        ("mu_seat", 0.416269332671993),
        ("mu_footrest", 0.38068613748221225),
        ("mu_wheel_floor", 0.7070754519257754),
        ("footrest_angle_deg", 19.22760679611882),
        ("recline_deg", 0.017395179813014527),
        ("tilt_deg", 19.72120706133163),
        ("occupant_mass_kg", 52.728611575351366),
        ("obstacle_distance_m", 0.2607976180086377),
        ("rear_brakes", 0.0),
    ];
    let out = outcome(&[&o[..], &RAIL_REFERENCE_FIXED[..]].concat());
    assert_eq!(out.status, STATUS_OK as f64, "{out:?}");
}

fn outcome(o: &[(&str, f64)]) -> CrashOutcome<f64> {
    simulate(&params(o), &Tables::default())
}

#[test]
fn outputs_converge_as_dt_halves() {
    // dt values divide the 0.5 ms injury bin exactly. Reference: 1/32 ms.
    for case in [
        vec![],
        vec![("tiedowns", 2.0)],
        vec![("obstacle", 2.0), ("obstacle_distance_m", 0.3)],
    ] {
        let run = |dt: f64| {
            let mut o = case.clone();
            o.push(("dt_ms", dt));
            outcome(&o)
        };
        let reference = run(0.03125);
        let err = |o: &CrashOutcome<f64>| {
            [
                (o.head_excursion_m - reference.head_excursion_m).abs(),
                (o.knee_excursion_m - reference.knee_excursion_m).abs(),
                (o.pelvis_slide_m - reference.pelvis_slide_m).abs(),
                (o.torso_flexion_max_deg - reference.torso_flexion_max_deg).abs()
                    / reference.torso_flexion_max_deg.max(10.0),
                // Missing (no contact) at both step sizes agrees.
                if o.impact_speed_mps.is_nan() && reference.impact_speed_mps.is_nan() {
                    0.0
                } else {
                    (o.impact_speed_mps - reference.impact_speed_mps).abs()
                        / reference.impact_speed_mps.max(0.1)
                },
                (o.hic15 - reference.hic15).abs() / reference.hic15.max(1.0),
            ]
        };
        let coarse = err(&run(0.25));
        let mid = err(&run(0.125));
        let fine = err(&run(0.0625));
        let default = err(&run(0.1));
        let show = |e: &[f64; 6]| {
            e.iter()
                .map(|v| format!("{v:.1e}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        eprintln!(
            "dt convergence {case:?} [head knee slide flexion impact hic15]: 0.25 ms {} | 0.125 ms {} | 0.0625 ms {} | default 0.1 ms {}",
            show(&coarse),
            show(&mid),
            show(&fine),
            show(&default)
        );
        // At the default dt: excursions within 1 mm; torso flexion within
        // 1 % (of at least 10°); impact speed and HIC15 within 2 %.
        let limits = [1e-3, 1e-3, 1e-3, 0.01, 0.02, 0.02];
        for i in 0..6 {
            assert!(
                default[i] <= limits[i],
                "{case:?}: output {i} error {} at dt 0.1 ms",
                default[i]
            );
            // Halving twice must shrink the error, unless it is already at
            // the round-off / event-timing floor, a tenth of the limit.
            assert!(
                fine[i] <= coarse[i].max(limits[i] / 10.0),
                "{case:?}: output {i} does not converge: {} vs {}",
                fine[i],
                coarse[i]
            );
        }
        assert_eq!(run(0.1).contact_part, reference.contact_part);
    }
}

/// Rotation by pitch θ (+z toward +x) of (x, z).
fn rot(v: (f64, f64), th: f64) -> (f64, f64) {
    let (c, s) = (th.cos(), th.sin());
    (c * v.0 + s * v.1, -s * v.0 + c * v.1)
}

/// The torso–head double pendulum about a fixed hip, derived here from its
/// Lagrangian independently of the model's Jacobian assembly, integrated
/// with classical RK4 at 1 µs. Returns (φ_torso, φ_head) every `every_s`.
fn pendulum_reference(
    s: &Setup<f64>,
    load: (f64, f64),
    t_end: f64,
    every_s: f64,
) -> Vec<(f64, f64)> {
    let (mt, mh) = (s.seg_mass[1], s.seg_mass[2]);
    let (it, ih) = (s.seg_inertia[1], s.seg_inertia[2]);
    let gt = (s.cg[1].x, s.cg[1].z);
    let n0 = (s.neck.x, s.neck.z);
    let gh = (s.cg[2].x, s.cg[2].z);
    let dot = |a: (f64, f64), b: (f64, f64)| a.0 * b.0 + a.1 * b.1;
    let perp = |a: (f64, f64)| (a.1, -a.0);
    let deriv = |y: [f64; 4]| -> [f64; 4] {
        let [pt, pn, wt, wn] = y;
        let a = rot(n0, pt);
        let b = rot(gh, pn);
        let m11 = it + mt * dot(gt, gt) + mh * dot(n0, n0);
        let m22 = ih + mh * dot(gh, gh);
        let m12 = mh * dot(perp(a), perp(b));
        let tau_l = -s.lumbar_k * pt - s.lumbar_c * wt;
        let tau_n = -s.neck_k * (pn - pt) - s.neck_c * (wn - wt);
        // Velocity-product terms: the head CG's centripetal acceleration
        // −ω_t² A − ω_n² B, projected on each lever (perp(A)·A = 0).
        let q1 = mt * dot(perp(rot(gt, pt)), load)
            + mh * dot(perp(a), load)
            + mh * wn * wn * dot(perp(a), b)
            + tau_l
            - tau_n;
        let q2 = mh * dot(perp(b), load) + mh * wt * wt * dot(perp(b), a) + tau_n;
        let det = m11 * m22 - m12 * m12;
        let at = (m22 * q1 - m12 * q2) / det;
        let an = (m11 * q2 - m12 * q1) / det;
        [wt, wn, at, an]
    };
    let h = 1e-6;
    let every = (every_s / h).round() as usize;
    let steps = (t_end / h).round() as usize;
    let mut y = [0.0; 4];
    let mut out = vec![(0.0, 0.0)];
    for i in 1..=steps {
        let k1 = deriv(y);
        let k2 = deriv(std::array::from_fn(|j| y[j] + 0.5 * h * k1[j]));
        let k3 = deriv(std::array::from_fn(|j| y[j] + 0.5 * h * k2[j]));
        let k4 = deriv(std::array::from_fn(|j| y[j] + h * k3[j]));
        for j in 0..4 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        if i % every == 0 {
            out.push((y[0], y[1]));
        }
    }
    out
}

fn pendulum_error(dt_ms: f64) -> f64 {
    let p = params(&[
        ("settle_ms", 0.0),
        ("dt_ms", dt_ms),
        ("sim_duration_ms", 300.0),
        ("tiedowns", 2.0),
        ("obstacle", 0.0),
        ("lumbar_stiffness_nm_per_rad", 400.0),
        ("pulse_shape", 2.0),
        ("pulse_peak_g", 1.0),
        ("pulse_duration_ms", 1000.0),
    ]);
    let mut s = Setup::new(&p);
    s.back.length = 0.0;
    // Pin the hip and the pelvis and shank angles: torso and head swing free.
    s.occ_free = [0.0, 0.0, 0.0, 1.0, 1.0, 0.0];
    let every = (10.0 / dt_ms).round() as usize;
    let model: Vec<(f64, f64)> = history(&s, every)
        .iter()
        .map(|(st, _)| (st.occ_q[3], st.occ_q[4]))
        .collect();
    let load = (s.gravity.x + G, s.gravity.z);
    let reference = pendulum_reference(&s, load, 0.3, 0.01);
    let swing = reference.iter().map(|r| r.0.abs()).fold(0.0, f64::max);
    assert!(swing > 0.2, "the torso must swing: {swing} rad");
    // Model rows are taken after each step, i.e. at t = (k·every + 1)·dt.
    model
        .iter()
        .zip(reference.iter())
        .map(|(m, r)| (m.0 - r.0).abs().max((m.1 - r.1).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn torso_and_head_pendulum_matches_a_high_accuracy_reference() {
    let err = pendulum_error(0.1);
    let err_half = pendulum_error(0.05);
    eprintln!(
        "torso-head pendulum: max angle error {err:.2e} rad at dt 0.1 ms, {err_half:.2e} at 0.05 ms"
    );
    assert!(err < 2e-3, "angle error {err} rad");
    assert!(
        err_half < 0.7 * err,
        "first-order convergence expected: {err} → {err_half}"
    );
}

#[test]
fn more_pulse_never_gives_less_excursion() {
    // Over the primary event (400 ms): once the occupant has left a docked
    // chair, its tumble over the floor is chaotic and the later maxima are
    // not monotone in the pulse (the knee's fell 1.120 -> 1.056 m between
    // 3 and 3.5 g over 2 s).
    for case in [
        vec![("obstacle", 0.0)],
        vec![("obstacle", 0.0), ("tiedowns", 2.0)],
        vec![],
        vec![("tiedowns", 2.0)],
    ] {
        let mut case = case;
        case.push(("sim_duration_ms", 400.0));
        let mut previous: Option<CrashOutcome<f64>> = None;
        for i in 0..=10 {
            let peak = 3.0 + 0.5 * i as f64;
            let mut o = case.clone();
            o.push(("pulse_peak_g", peak));
            let out = outcome(&o);
            if let Some(prev) = previous {
                // 0.5 mm: the contact penalty's resolution, not a trend.
                for (name, now, before) in [
                    ("head", out.head_excursion_m, prev.head_excursion_m),
                    ("knee", out.knee_excursion_m, prev.knee_excursion_m),
                    ("pelvis", out.pelvis_excursion_m, prev.pelvis_excursion_m),
                ] {
                    assert!(
                        now >= before - 5e-4,
                        "{case:?}: {name} excursion fell from {before} to {now} at {peak} g"
                    );
                }
            }
            previous = Some(out);
        }
    }
}

#[test]
fn more_seat_friction_never_gives_more_pelvis_slide() {
    // Over the primary event (400 ms), as above: an occupant who has slid
    // off the seat goes on across the floor (3.6 m against 4.1 m at μ 0.55
    // and 0.6 over 2 s, the longer slide from a faster exit).
    for case in [
        vec![("tiedowns", 2.0)],
        vec![("tiedowns", 2.0), ("obstacle", 0.0)],
        vec![("obstacle", 0.0)],
    ] {
        let mut case = case;
        case.push(("sim_duration_ms", 400.0));
        let mut previous = f64::INFINITY;
        for i in 0..=12 {
            let mu = 0.25 + 0.05 * i as f64;
            let mut o = case.clone();
            o.push(("mu_seat", mu));
            let slide = outcome(&o).pelvis_slide_m;
            assert!(
                slide <= previous + 5e-4,
                "{case:?}: slide rose from {previous} to {slide} at μ {mu}"
            );
            previous = slide;
        }
    }
}

/// Composite CG of the occupant from the state (all segments).
fn occupant_cg(s: &Setup<f64>, st: &CrashState<f64>) -> (f64, f64) {
    let q = &st.occ_q;
    let hip = (q[0], q[1]);
    let add = |a: (f64, f64), b: (f64, f64)| (a.0 + b.0, a.1 + b.1);
    let v = |p: chairsim::num::vec2::V2<f64>| (p.x, p.z);
    let pelvis = add(hip, rot(v(s.cg[0]), q[2]));
    let torso = add(hip, rot(v(s.cg[1]), q[3]));
    let head = add(add(hip, rot(v(s.neck), q[3])), rot(v(s.cg[2]), q[4]));
    let shank = add(add(hip, rot(v(s.knee), q[2])), rot(v(s.cg[3]), q[5]));
    let m = &s.seg_mass;
    let total: f64 = m.iter().sum();
    let x = (m[0] * pelvis.0 + m[1] * torso.0 + m[2] * head.0 + m[3] * shank.0) / total;
    let z = (m[0] * pelvis.1 + m[1] * torso.1 + m[2] * head.1 + m[3] * shank.1) / total;
    (x, z)
}

/// Rigid occupant on a docked chair under a constant pulse; the step report
/// and state 60 ms after the onset, and the CG acceleration there from the
/// second difference of the integrated path (exact for symplectic Euler in
/// the coordinates, O(dt) for the CG).
fn rigid_balance(
    a_t: f64,
    footrest_deg: f64,
    mu_seat: f64,
    mu_foot: f64,
) -> (CrashParams<f64>, StepReport<f64>, (f64, f64), f64) {
    let p = params(&[
        ("occupant_model", 1.0),
        ("tiedowns", 2.0),
        ("obstacle", 0.0),
        ("pulse_shape", 2.0),
        ("pulse_peak_g", a_t),
        ("pulse_duration_ms", 1000.0),
        ("sim_duration_ms", 80.0),
        ("footrest_angle_deg", footrest_deg),
        ("mu_seat", mu_seat),
        ("mu_footrest", mu_foot),
    ]);
    let s = Setup::new(&p);
    let rows = history(&s, 1);
    let dt = s.dt;
    let k = (0.06 / dt) as usize;
    let cg = |i: usize| occupant_cg(&s, &rows[i].0);
    let (c0, c1, c2) = (cg(k - 2), cg(k - 1), cg(k));
    let acc = (
        (c2.0 - 2.0 * c1.0 + c0.0) / (dt * dt),
        (c2.1 - 2.0 * c1.1 + c0.1) / (dt * dt),
    );
    (p, rows[k].1, acc, s.occ_mass)
}

#[test]
fn rigid_occupant_satisfies_matsika_balances() {
    // Matsika et al. eqs. 5–9 for the occupant. Eq. 6: F_OS = μ R_OS and
    // F_FR = μ R_FR on a sliding surface (never more on a sticking one).
    // Eqs. 5 and 8 with the inertial load: m_o a = m_o (a_T x̂ + g) + seat +
    // backrest + footrest forces, the footrest force being R_FR on the plate
    // normal (−sin β3, cos β3) plus F_FR along −(cos β3, sin β3). The printed
    // eq. 5 drops the −R_FR sin β3 component of the plate reaction and eq. 8
    // the +R_FR cos β3 one; both are needed for the balance to close.
    // Case A: 3 g, seat sliding. Case B: 0.8 g on a flat-ish plate, feet sliding.
    for (a_t, b3_deg, mu_s, mu_f, seat_slides) in
        [(3.0, 25.0, 0.45, 0.5, true), (0.8, 5.0, 0.15, 0.15, false)]
    {
        let (p, rep, (ax, az), m) = rigid_balance(a_t, b3_deg, mu_s, mu_f);
        assert!(rep.seat_normal_n > 100.0 && rep.foot_normal_n > 20.0);
        let seat_ratio = rep.seat_friction_n.abs() / rep.seat_normal_n;
        let foot_ratio = rep.foot_friction_n.abs() / rep.foot_normal_n;
        assert!(seat_ratio <= p.mu_seat + 1e-9 && foot_ratio <= p.mu_footrest + 1e-9);
        if seat_slides {
            assert!(
                (seat_ratio - p.mu_seat).abs() < 1e-6,
                "seat F/N {seat_ratio}"
            );
        } else {
            assert!(
                (foot_ratio - p.mu_footrest).abs() < 1e-6,
                "foot F/N {foot_ratio}"
            );
        }
        let b3 = b3_deg.to_radians();
        let (n_pl, t_pl) = ((-b3.sin(), b3.cos()), (b3.cos(), b3.sin()));
        let ff = (rep.foot_force.x, rep.foot_force.z);
        let r_fr = ff.0 * n_pl.0 + ff.1 * n_pl.1;
        let f_fr = -(ff.0 * t_pl.0 + ff.1 * t_pl.1);
        // The plate-edge contact acts normal to the sole, which pivots a few
        // degrees off the plate: the decomposition holds to the sine of that.
        assert!(
            (r_fr - rep.foot_normal_n).abs() < 0.02 * r_fr,
            "R_FR {r_fr} vs {}",
            rep.foot_normal_n
        );
        assert!(
            (f_fr.abs() - rep.foot_friction_n.abs()).abs() < 0.02 * r_fr,
            "F_FR {f_fr}"
        );
        let fx = m * a_t * G + rep.seat_force.x + rep.back_force.x + rep.foot_force.x;
        let fz = -m * G + rep.seat_force.z + rep.back_force.z + rep.foot_force.z;
        let scale = m * a_t * G;
        eprintln!(
            "seed eqs 5-8 ({a_t} g, β3 {b3_deg}°): m a_x {:.2} vs ΣF_x {fx:.2} N; m a_z {:.2} vs ΣF_z {fz:.2} N; R_OS {:.1}, F_OS {:.1}, R_FR {r_fr:.1}, F_FR {f_fr:.1} N",
            m * ax,
            m * az,
            rep.seat_normal_n,
            rep.seat_friction_n
        );
        assert!(
            (m * ax - fx).abs() < 0.01 * scale,
            "eq 5: {} vs {fx}",
            m * ax
        );
        assert!(
            (m * az - fz).abs() < 0.01 * scale,
            "eq 8: {} vs {fz}",
            m * az
        );
        assert!(
            ax < a_t * G,
            "friction and footrest decelerate the occupant"
        );
    }
}

#[test]
fn wheelchair_satisfies_matsika_balances() {
    // Eq. 12: the braked chair sliding on the floor with F_WR = μ R_WR at the
    // rear wheels and F_WF = μ_r R_WF at the castors (rolling resistance).
    let a_t = 4.0;
    let p = params(&[
        ("occupant_model", 1.0),
        ("obstacle", 0.0),
        ("pulse_shape", 2.0),
        ("pulse_peak_g", a_t),
        ("pulse_duration_ms", 1000.0),
        ("sim_duration_ms", 80.0),
    ]);
    let s = Setup::new(&p);
    let rows = history(&s, 1);
    let dt = s.dt;
    let k = (0.06 / dt) as usize;
    let rep = &rows[k].1;
    assert!(
        (rep.rear_wheel_force.x.abs() - p.mu_wheel_floor * rep.rear_wheel_force.z).abs()
            < 1e-6 * rep.rear_wheel_force.z
    );
    assert!(
        (rep.castor_force.x.abs() - p.rolling_resistance * rep.castor_force.z).abs()
            < 1e-6 * rep.castor_force.z.max(1.0)
    );
    let x = |i: usize| rows[i].0.chair_q[0];
    let z = |i: usize| rows[i].0.chair_q[1];
    let ax = (x(k) - 2.0 * x(k - 1) + x(k - 2)) / (dt * dt);
    let az = (z(k) - 2.0 * z(k - 1) + z(k - 2)) / (dt * dt);
    let mw = s.chair_mass;
    // Reactions of the occupant on the chair are minus its contact forces.
    let occ = (
        rep.seat_force.x + rep.back_force.x + rep.foot_force.x,
        rep.seat_force.z + rep.back_force.z + rep.foot_force.z,
    );
    let fx = mw * a_t * G - occ.0 + rep.rear_wheel_force.x + rep.castor_force.x;
    let fz = -mw * G - occ.1 + rep.rear_wheel_force.z + rep.castor_force.z;
    eprintln!(
        "seed eqs 12-13: m_w a_x {:.2} N vs ΣF_x {fx:.2} N; m_w a_z {:.2} N vs ΣF_z {fz:.2} N",
        mw * ax,
        mw * az
    );
    assert!((mw * ax - fx).abs() < 1e-6 * (mw * a_t * G), "eq 12");
    assert!((mw * az - fz).abs() < 1e-6 * (mw * a_t * G), "eq 13");
}

#[test]
fn wheel_reactions_follow_the_moment_balance_about_the_castor() {
    // Eq. 14 for the whole system moving with the floor (no sliding, no
    // tipping): R_WR · L_WB = W · L_CG − m a_T h_CG, and R_WR + R_WF = W.
    for a_t in [0.0, 0.15] {
        let p = params(&[
            ("occupant_model", 1.0),
            ("obstacle", 0.0),
            ("mu_seat", 2.0),
            ("mu_footrest", 2.0),
            ("mu_wheel_floor", 2.0),
            ("rolling_resistance", 0.5),
            ("pulse_shape", 3.0),
            ("pulse_rise_fraction", 0.25),
            ("pulse_duration_ms", 2000.0),
            ("pulse_peak_g", a_t),
            ("sim_duration_ms", 1200.0),
        ]);
        let s = Setup::new(&p);
        let rows = history(&s, 100);
        let (st, rep) = rows.last().unwrap();
        let cg_o = occupant_cg(&s, st);
        let m_all = s.occ_mass + s.chair_mass;
        let cg = (
            (s.occ_mass * cg_o.0 + s.chair_mass * st.chair_q[0]) / m_all,
            (s.occ_mass * cg_o.1 + s.chair_mass * st.chair_q[1]) / m_all,
        );
        let w = m_all * G;
        let castor = rep.castor_at;
        let rear = rep.rear_wheel_at;
        let l_wb = castor.x - rear.x;
        let l_cg = castor.x - cg.0;
        let expected_rear = (w * l_cg - m_all * a_t * G * (cg.1 - castor.z)) / l_wb;
        let total = rep.rear_wheel_force.z + rep.castor_force.z;
        eprintln!(
            "seed eq 14 at {a_t} g: R_WR {:.2} N vs {expected_rear:.2} N; R_WR + R_WF {total:.2} N vs W {w:.2} N",
            rep.rear_wheel_force.z
        );
        assert!((total - w).abs() < 0.002 * w);
        assert!(
            (rep.rear_wheel_force.z - expected_rear).abs() < 0.005 * w,
            "R_WR {} vs {expected_rear}",
            rep.rear_wheel_force.z
        );
    }
}

/// The rigid occupant held to a chair that cannot slide, in open space,
/// under a trapezoidal pulse of `peak_g` lasting `duration_ms`.
fn held_chair(peak_g: f64, duration_ms: f64) -> CrashOutcome<f64> {
    let mut o = HELD_CHAIR.to_vec();
    o.extend([("pulse_peak_g", peak_g), ("pulse_duration_ms", duration_ms)]);
    simulate(&params(&o), &Tables::default())
}

#[test]
fn a_wheelie_that_comes_back_is_not_a_tip_over() {
    // Issue 11: `tipped` counted any 50 mm wheel lift. At 1.7 × the static
    // threshold a 250 ms pulse lifts the rear wheels and lets them come
    // back (a wheelie, short of the static tip angle); a 2 s one takes the
    // chair past its tip angle and over.
    let short = held_chair(0.6, 250.0);
    assert!(
        short.tip_threshold_g < 0.6 / 1.5,
        "{}",
        short.tip_threshold_g
    );
    assert_eq!((short.wheelie, short.tipped_over), (1.0, 0.0), "{short:?}");
    assert!(short.wheelchair_pitch_forward_max_deg < short.tip_angle_forward_deg);
    let long = held_chair(0.6, 2000.0);
    assert_eq!((long.wheelie, long.tipped_over), (0.0, 1.0), "{long:?}");
    assert!(long.wheelchair_pitch_forward_max_deg > long.tip_angle_forward_deg);
    // The signed extreme is the larger of the two one-sided ones.
    for o in [&short, &long] {
        let signed = o.wheelchair_pitch_max_deg;
        let larger = o
            .wheelchair_pitch_forward_max_deg
            .max(o.wheelchair_pitch_rearward_max_deg);
        assert!(
            (signed.abs() - larger).abs() < 1e-12,
            "{signed} vs {larger}"
        );
        assert!(
            o.wheelchair_pitch_forward_max_deg >= 0.0 && o.wheelchair_pitch_rearward_max_deg >= 0.0
        );
    }
}

#[test]
fn static_tip_angles_and_the_sliding_limit_follow_the_statics() {
    let at = |o: &[(&str, f64)]| simulate(&params(o), &Tables::default());
    // Level floor: tan(tip angle) = L/h = the quasi-static threshold about
    // the same wheels (castors facing forward, rear wheels facing rearward).
    let forward = at(&[("obstacle", 0.0), ("pulse_peak_g", 0.0)]);
    let rearward = at(&[("obstacle", 0.0), ("pulse_peak_g", 0.0), ("facing", 1.0)]);
    let tan = |deg: f64| deg.to_radians().tan();
    assert!((tan(forward.tip_angle_forward_deg) - forward.tip_threshold_g).abs() < 1e-12);
    assert!((tan(rearward.tip_angle_rearward_deg) - rearward.tip_threshold_g).abs() < 1e-12);
    // A gradient descending forward by 5° takes 5° off the forward angle
    // and adds it to the rearward one.
    let sloped = at(&[
        ("obstacle", 0.0),
        ("pulse_peak_g", 0.0),
        ("floor_pitch_deg", 5.0),
    ]);
    assert!((forward.tip_angle_forward_deg - sloped.tip_angle_forward_deg - 5.0).abs() < 1e-9);
    assert!((sloped.tip_angle_rearward_deg - forward.tip_angle_rearward_deg - 5.0).abs() < 1e-9);
    // Unbraked, both axles roll: the sliding limit is the rolling
    // resistance; braked, it lies between that and the wheel friction,
    // weighted by the static wheel loads.
    let rolling = at(&[("rear_brakes", 0.0), ("rolling_resistance", 0.02)]);
    assert!(
        (rolling.slide_threshold_g - 0.02).abs() < 1e-12,
        "{}",
        rolling.slide_threshold_g
    );
    let braked = at(&[
        ("rear_brakes", 1.0),
        ("rolling_resistance", 0.02),
        ("mu_wheel_floor", 0.5),
    ]);
    assert!(braked.slide_threshold_g > 0.02 && braked.slide_threshold_g < 0.5);
    // The audit: a free chair slides before it tips.
    assert!(braked.slide_threshold_g < braked.tip_threshold_g);
}

/// The largest lumbar, neck and knee angles over a traced run, degrees
/// (the knee's from straight), and its outcome.
fn joint_extremes(o: &[(&str, f64)]) -> ([f64; 6], CrashOutcome<f64>) {
    use chairsim::models::crash::{TRACE_COLUMNS, simulate_traced};
    let (out, rows) = simulate_traced(&params(o), &Tables::default(), 1);
    let col = |n: &str| TRACE_COLUMNS.iter().position(|c| *c == n).unwrap();
    let mut e = [f64::MIN, f64::MAX, f64::MIN, f64::MAX, f64::MIN, f64::MAX];
    for r in &rows {
        for (j, name) in ["lumbar_angle_deg", "neck_angle_deg", "knee_flexion_deg"]
            .iter()
            .enumerate()
        {
            e[2 * j] = e[2 * j].max(r[col(name)]);
            e[2 * j + 1] = e[2 * j + 1].min(r[col(name)]);
        }
    }
    (e, out)
}

#[test]
fn joints_stay_within_their_range_of_motion() {
    use chairsim::models::crash::geometry::{
        KNEE_FLEXION_LIMIT_RAD, KNEE_HYPEREXTENSION_LIMIT_RAD, LUMBAR_EXTENSION_LIMIT_RAD,
        LUMBAR_FLEXION_LIMIT_RAD, NECK_EXTENSION_LIMIT_RAD, NECK_FLEXION_LIMIT_RAD,
    };
    // Issue 11: the soft stops let a hard crash fold the joints past any
    // human range, with status ok. Before the hard stops at the end of the
    // range, the first rail-reference scenario's head folded 91.7° onto
    // the chest after the table strike (limit 85°), and the ISO 7176-19
    // test's knees hyperextended 43° (limit 25°).
    let rail = [
        ("mu_seat", 0.5173396093306879),
        ("mu_footrest", 0.48666554369348863),
        ("mu_wheel_floor", 0.3807788325184413),
        ("footrest_angle_deg", 39.733649091366544),
        ("recline_deg", 8.094277055423888),
        ("tilt_deg", 18.735483320588543),
        ("occupant_mass_kg", 79.11142297730582),
        ("obstacle_distance_m", 0.9726027888635782),
    ];
    let mut iso = crate::harness::crash::ISO_7176_19.to_vec();
    iso.extend([
        ("occupant_mass_kg", 88.41043967095258),
        ("wheelchair_mass_kg", 19.660967902948684),
        ("mu_seat", 0.3245742111382308),
        ("recline_deg", 12.184723023936643),
        ("belt_slack_m", 0.04358565635307562),
    ]);
    let rearward = [
        ("obstacle", 0.0),
        ("facing", 1.0),
        ("tiedowns", 2.0),
        ("pulse_peak_g", 30.0),
        ("pulse_duration_ms", 60.0),
    ];
    let limits = [
        LUMBAR_FLEXION_LIMIT_RAD,
        LUMBAR_EXTENSION_LIMIT_RAD,
        NECK_FLEXION_LIMIT_RAD,
        NECK_EXTENSION_LIMIT_RAD,
        KNEE_FLEXION_LIMIT_RAD,
        KNEE_HYPEREXTENSION_LIMIT_RAD,
    ]
    .map(f64::to_degrees);
    for (what, o) in [
        ("rail reference", &rail[..]),
        ("ISO 7176-19", &iso[..]),
        ("rearward 30 g", &rearward[..]),
    ] {
        let (e, out) = joint_extremes(o);
        println!(
            "{what}: lumbar {:.1}..{:.1}, neck {:.1}..{:.1}, knee {:.1}..{:.1} deg",
            e[1], e[0], e[3], e[2], e[5], e[4]
        );
        for j in 0..3 {
            assert!(
                e[2 * j] < limits[2 * j] && e[2 * j + 1] > limits[2 * j + 1],
                "{what}: {e:?} against {limits:?}"
            );
        }
        assert_eq!(out.status, 0.0, "{what}");
    }
}

#[test]
fn a_joint_past_its_anatomical_limit_is_not_ok() {
    use chairsim::models::crash::outcome::STATUS_JOINT_LIMIT;
    // The heaviest occupant at 60 g facing rearward: the shanks fold back
    // under the seat past the knee's limit (no shank contact with the seat
    // frame in the model). The status says so; the trace's largest
    // excess agrees with it.
    let o = [
        ("obstacle", 0.0),
        ("facing", 1.0),
        ("tiedowns", 2.0),
        ("pulse_peak_g", 60.0),
        ("pulse_duration_ms", 40.0),
        ("occupant_mass_kg", 200.0),
    ];
    let (e, out) = joint_extremes(&o);
    let limit = chairsim::models::crash::geometry::KNEE_FLEXION_LIMIT_RAD.to_degrees();
    assert!(e[4] > limit, "knee {:.1} deg", e[4]);
    assert_eq!(out.status, STATUS_JOINT_LIMIT as f64);
}

/// `n` scenarios with every real crash parameter but the numerical ones
/// (dt, duration, settling) drawn uniformly over its full valid range, run
/// for 1 s; a fixed LCG from `seed`, so each test sees the same scenarios.
fn full_range_scenarios(seed: u64, n: usize) -> impl Iterator<Item = CrashParams<f64>> {
    use chairsim::models::crash::params::CRASH_PARAMS;
    use chairsim::registry::Kind;
    let mut state = seed;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n).map(move |_| {
        let mut p = CrashParams::defaults();
        for spec in CRASH_PARAMS.iter().filter(|s| s.kind == Kind::Real) {
            if !["dt_ms", "sim_duration_ms", "settle_ms"].contains(&spec.name) {
                p.set(spec.name, spec.min + (spec.max - spec.min) * uniform());
            }
        }
        p.set("sim_duration_ms", 1000.0);
        p
    })
}

#[test]
fn no_ok_scenario_over_the_full_ranges_has_a_joint_past_its_limit() {
    use chairsim::models::crash::geometry::{
        KNEE_EXTENSION_STOP_SHORT_RAD, KNEE_FLEXION_LIMIT_RAD, KNEE_HYPEREXTENSION_LIMIT_RAD,
        LUMBAR_EXTENSION_LIMIT_RAD, LUMBAR_FLEXION_LIMIT_RAD, NECK_EXTENSION_LIMIT_RAD,
        NECK_FLEXION_LIMIT_RAD,
    };
    use chairsim::models::crash::outcome::{STATUS_JOINT_LIMIT, STATUS_OK};
    // Issue 11: over every real parameter's full valid range, ok rows had
    // torso rotations of thousands of degrees. Every step of each run is
    // checked here against the anatomical limits, independently of the
    // tracker: a scenario is ok only if no joint went past its limit, and
    // joint_limit only if one did.
    let (mut ok, mut limited) = (0, 0);
    for p in full_range_scenarios(0x9E37_79B9_7F4A_7C15, 200) {
        let s = Setup::new(&p);
        let mut worst = f64::MIN;
        let out = run_setup(&s, &Tables::default(), 1, &mut |s, st, _| {
            let q = &st.occ_q;
            let straight = s.knee_ext_stop - KNEE_EXTENSION_STOP_SHORT_RAD;
            let (lumbar, neck, knee) = (q[3] - q[2], q[4] - q[3], q[5] - q[2] - straight);
            for excess in [
                lumbar - LUMBAR_FLEXION_LIMIT_RAD,
                LUMBAR_EXTENSION_LIMIT_RAD - lumbar,
                neck - NECK_FLEXION_LIMIT_RAD,
                NECK_EXTENSION_LIMIT_RAD - neck,
                knee - KNEE_FLEXION_LIMIT_RAD,
                KNEE_HYPEREXTENSION_LIMIT_RAD - knee,
            ] {
                worst = worst.max(excess);
            }
        });
        if out.status == STATUS_OK as f64 {
            assert!(
                worst <= 0.0,
                "ok with a joint {:.1} deg past its limit: {p:?}",
                worst.to_degrees()
            );
            ok += 1;
        } else if out.status == STATUS_JOINT_LIMIT as f64 {
            assert!(worst > 0.0, "joint_limit with every joint within: {p:?}");
            limited += 1;
        }
    }
    println!("{ok} ok, {limited} joint_limit of 200 full-range scenarios");
    assert!(ok > 0);
}

#[test]
fn a_body_that_goes_through_the_obstacle_is_penetrated() {
    use chairsim::models::crash::outcome::{STATUS_OK, STATUS_PENETRATED};
    // Issue 11 item 1: at the soft end of obstacle_stiffness_n_per_m's
    // valid range (10³ N/m) an 8 g pulse drove the occupant, and the chair
    // with its footrest, 10 m on through the table (head excursion 10.2 m),
    // status ok. A body part that enters the obstacle and leaves it by the
    // far face has gone through it: the status says so. At the default
    // stiffness the same table holds the occupant, and the run is ok.
    let soft = [
        ("obstacle", 1.0),
        ("obstacle_distance_m", 0.3),
        ("pulse_peak_g", 8.0),
        ("obstacle_stiffness_n_per_m", 1e3),
    ];
    let run = |o: &[(&str, f64)]| {
        let s = Setup::new(&params(o));
        let mut through = false;
        let out = run_setup(&s, &Tables::default(), 1, &mut |_, _, rep| {
            through |= rep.overrun_m > 0.0;
        });
        (out, through)
    };
    let out = run(&soft);
    assert!(out.1, "no step went through: {:?}", out.0);
    assert_eq!(out.0.status, STATUS_PENETRATED as f64, "{:?}", out.0);
    assert!(out.0.head_excursion_m > 5.0, "{:?}", out.0);
    // At the default 2×10⁵ N/m the table stops the torso (the head 0.88 m
    // on, over the table top; the knees pass beneath it).
    let out = run(&soft[..3]);
    assert!(!out.1);
    assert_eq!(out.0.status, STATUS_OK as f64, "{:?}", out.0);
    assert!(out.0.head_excursion_m < 1.5, "{:?}", out.0);
}

#[test]
fn no_ok_scenario_over_the_full_ranges_has_a_body_through_a_surface() {
    use chairsim::models::crash::geometry::{HEAD, MAX_PENETRATION_M, PELVIS, SHANK, TORSO};
    use chairsim::models::crash::outcome::{STATUS_OK, STATUS_PENETRATED};
    // Issue 11 item 6: an ok row has no body inside a surface. Checked here
    // from the bodies' positions at every step, independently of the
    // contacts' own bookkeeping: no sphere more than MAX_PENETRATION_M into
    // the floor, and no sphere centre through the obstacle (inside it, then
    // out beyond the face opposite the one it came in by).
    let (mut ok, mut penetrated) = (0, 0);
    for p in full_range_scenarios(0x2545_F491_4F6C_DD1D, 200) {
        let s = Setup::new(&p);
        let b = s.obstacle;
        // Per obstacle sphere: the face it was beyond most while outside,
        // and whether its centre is inside the box.
        let mut beyond = [None::<usize>; 5];
        let mut inside = [false; 5];
        let (mut floor_worst, mut through) = (f64::MIN, false);
        let out = run_setup(&s, &Tables::default(), 1, &mut |s, st, _| {
            let q = &st.occ_q;
            let rot = |r: chairsim::num::vec2::V2<f64>, a: f64| r.rot(a.cos(), a.sin());
            let hip = v2(q[0], q[1]);
            let knee = hip + rot(s.knee, q[2 + PELVIS]);
            let head = hip + rot(s.neck, q[2 + TORSO]) + rot(s.cg[HEAD], q[2 + HEAD]);
            let chest = hip + rot(s.chest, q[2 + TORSO]);
            let toe = knee + rot(s.toe, q[2 + SHANK]);
            let buttock = hip + rot(s.ischial + v2(0.0, s.radius_buttock), q[2 + PELVIS]);
            for (c, r) in [
                (head, s.radius_head),
                (chest, s.radius_chest),
                (knee, s.radius_knee),
                (toe, s.radius_toe),
                (buttock, s.radius_buttock),
            ] {
                floor_worst = floor_worst.max(r - c.z);
            }
            let abdomen = hip + rot(s.abdomen, q[2 + TORSO]);
            if s.obstacle_on > 0.0 {
                for (i, c) in [head, chest, abdomen, knee, toe].into_iter().enumerate() {
                    let faces = [c.x - b.x0, b.x1 - c.x, c.z - b.z0, b.z1 - c.z];
                    let now_inside = faces.iter().all(|f| *f > 0.0);
                    let most = (0..4).fold(0, |k, j| if faces[j] < faces[k] { j } else { k });
                    if !now_inside {
                        if inside[i] && beyond[i].is_some_and(|k| most == k ^ 1) {
                            through = true;
                        }
                        beyond[i] = Some(most);
                    }
                    inside[i] = now_inside;
                }
            }
        });
        if out.status == STATUS_OK as f64 {
            assert!(
                floor_worst <= MAX_PENETRATION_M,
                "ok with a body {floor_worst:.3} m into the floor: {p:?}"
            );
            assert!(!through, "ok with a body through the obstacle: {p:?}");
            ok += 1;
        } else if out.status == STATUS_PENETRATED as f64 {
            penetrated += 1;
        }
    }
    println!("{ok} ok, {penetrated} penetrated of 200 full-range scenarios");
    assert!(ok > 0);
}
