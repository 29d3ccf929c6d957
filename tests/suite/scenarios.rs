//! Whole-scenario behaviour checked against Matsika et al.'s account of the sled
//! tests and against closed forms where a scenario has one: restraint and
//! securement ordering, facing, secondary-collision kinematics, tabulated
//! inputs, and the f32 engine against the f64 reference.

use chairsim::models::crash::dynamics::{C_PLATE_EDGE_SOLE, C_PLATE_HEEL};
use chairsim::models::crash::geometry::Setup;
use chairsim::models::crash::outcome::CONTACT_PARTS;
use chairsim::models::crash::pulse::G;
use chairsim::models::crash::{
    CrashOutcome, TRACE_COLUMNS, Tables, run_setup, simulate, simulate_traced,
};
use chairsim::num::vec2::v2;

use crate::harness::crash::{ISO_7176_19, RAIL_REFERENCE_FIXED, params};

fn run(o: &[(&str, f64)]) -> CrashOutcome<f64> {
    simulate(&params(o), &Tables::default())
}

fn part(o: &CrashOutcome<f64>) -> &'static str {
    CONTACT_PARTS[o.contact_part as usize]
}

/// Matsika's sled pulse: Δv 3.3 m/s at 15 g, open space.
const SLED: [(&str, f64); 3] = [
    ("pulse_peak_g", 15.0),
    ("pulse_delta_v_mps", 3.3),
    ("obstacle", 0.0),
];

fn sled(extra: &[(&str, f64)]) -> CrashOutcome<f64> {
    let mut o = SLED.to_vec();
    o.extend_from_slice(extra);
    run(&o)
}

#[test]
fn unsecured_and_unrestrained_is_the_worst_case() {
    // Matsika et al. §3: with neither securement nor restraint the occupant's
    // excursion is largest. Every other cell of the 3 × 3 matrix is lower.
    let worst = sled(&[]);
    for tiedowns in [0.0, 1.0, 2.0] {
        for (lap, shoulder) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)] {
            if tiedowns == 0.0 && lap == 0.0 {
                continue;
            }
            let o = sled(&[
                ("tiedowns", tiedowns),
                ("lap_belt", lap),
                ("shoulder_belt", shoulder),
            ]);
            assert!(
                o.head_excursion_m < worst.head_excursion_m,
                "tiedowns {tiedowns} lap {lap} shoulder {shoulder}: {} ≥ {}",
                o.head_excursion_m,
                worst.head_excursion_m
            );
        }
    }
}

#[test]
fn restraints_and_securement_do_what_they_are_for() {
    let free = sled(&[("tiedowns", 2.0)]);
    let lap = sled(&[("tiedowns", 2.0), ("lap_belt", 1.0)]);
    let three_point = sled(&[("tiedowns", 2.0), ("lap_belt", 1.0), ("shoulder_belt", 1.0)]);
    // The lap belt holds the pelvis on the seat; the torso then jackknifes.
    assert!(free.ejected > 0.5 && lap.ejected < 0.5);
    assert!(lap.pelvis_excursion_m < 0.25 && free.pelvis_excursion_m > 0.5);
    assert!(lap.torso_flexion_max_deg > 30.0);
    // The shoulder belt then holds the torso and the head.
    assert!(three_point.head_excursion_m < 0.5 * lap.head_excursion_m);
    assert!(three_point.torso_flexion_max_deg < lap.torso_flexion_max_deg);
    // Docking holds the chair still; straps limit its travel.
    assert_eq!(free.wheelchair_travel_m, 0.0);
    let unsecured = sled(&[]);
    let strapped = sled(&[("tiedowns", 1.0)]);
    assert!(strapped.wheelchair_travel_m < 0.1 && unsecured.wheelchair_travel_m > 0.5);
}

#[test]
fn rearward_facing_occupant_is_held_by_the_backrest() {
    // Matsika et al. §3: forward facing is the worst case. Facing rearward, the
    // deceleration presses the occupant into the backrest.
    let forward = sled(&[("tiedowns", 2.0)]);
    let rearward = sled(&[("tiedowns", 2.0), ("facing", 1.0)]);
    // Without a headrest the head still extends over the backrest top, so
    // it moves some way (≈0.1 m) toward the direction of travel.
    assert!(rearward.head_excursion_m < 0.25 * forward.head_excursion_m);
    assert!(rearward.pelvis_excursion_m < 0.1 && forward.pelvis_excursion_m > 0.5);
    assert!(rearward.ejected < 0.5 && forward.ejected > 0.5);
}

/// The deepest the pelvis's back point goes behind the backrest surface over
/// the run (the trace's `pelvis_behind_backrest_m`), m, and the outcome.
fn deepest_behind_backrest(o: &[(&str, f64)]) -> (f64, CrashOutcome<f64>) {
    let col = TRACE_COLUMNS
        .iter()
        .position(|c| *c == "pelvis_behind_backrest_m")
        .unwrap();
    let (out, rows) = simulate_traced(&params(o), &Tables::default(), 10);
    let deepest = rows.iter().map(|r| r[col]).fold(f64::MIN, f64::max);
    (deepest, out)
}

#[test]
fn no_pulse_drives_the_pelvis_through_the_backrest() {
    // Issue 11: above about 6 g rearward the occupant used to pass through
    // the backrest (the pelvis 1.2 m behind it at 8 g, status ok), because
    // a linear padding spring lets go at MAX_PENETRATION_M. The padding now
    // densifies past CUSHION_BOTTOM_M (0.04 m) and holds to 0.12 m.
    let rearward_docked = [("obstacle", 0.0), ("facing", 1.0), ("tiedowns", 2.0)];
    let mut cases: Vec<(String, Vec<(&str, f64)>)> = Vec::new();
    for (g, ms) in [(8.0, 150.0), (15.0, 100.0), (30.0, 60.0), (60.0, 40.0)] {
        let mut o = rearward_docked.to_vec();
        o.extend([("pulse_peak_g", g), ("pulse_duration_ms", ms)]);
        cases.push((format!("rearward, docked, {g} g / {ms} ms"), o));
    }
    // The heaviest occupant the parameters allow, at the largest pulse.
    let mut heavy = rearward_docked.to_vec();
    heavy.extend([
        ("pulse_peak_g", 60.0),
        ("pulse_duration_ms", 40.0),
        ("occupant_mass_kg", 200.0),
    ]);
    cases.push(("rearward, docked, 60 g / 40 ms, 200 kg".into(), heavy));
    // studies/iso7176-road.toml's test: 20 g, 13.3 m/s, strapped, belted;
    // the rebound drives the occupant back into the backrest.
    cases.push(("ISO 7176-19 road test".into(), ISO_7176_19.to_vec()));
    for (what, o) in &cases {
        let (deepest, out) = deepest_behind_backrest(o);
        println!("{what}: pelvis at most {deepest:.3} m behind the backrest surface");
        // The bound is 0.15 m and a padded contact holds to
        // PADDED_MAX_PENETRATION_M (0.12 m); the pelvis stays within the
        // thin-surface depth MAX_PENETRATION_M (0.08 m) at every case.
        assert!(
            deepest < 0.08,
            "{what}: the pelvis went {deepest:.3} m behind the backrest"
        );
        // Status ok, but for the heaviest occupant at 60 g: the shanks fold
        // back under the seat past the knee's anatomical limit (the model
        // has no shank contact with the seat frame), which is status
        // joint_limit (3), not a pass-through.
        let allowed: &[f64] = if what.contains("200 kg") {
            &[0.0, 3.0]
        } else {
            &[0.0]
        };
        assert!(
            allowed.contains(&out.status),
            "{what}: status {}",
            out.status
        );
    }
}

#[test]
fn the_occupant_continues_forward_and_the_feet_rotate_at_the_footrest_edge() {
    // Matsika et al. §2.1.3 and eq. 11: the feet slide to the plate's front edge
    // and rotate about it; the occupant carries on forward off the seat.
    let p = params(&[("tiedowns", 2.0), ("obstacle", 0.0)]);
    let s = Setup::new(&p);
    let mut edge_only = false;
    let mut shank_at_edge = Vec::new();
    let out = run_setup(&s, &Tables::default(), 10, &mut |_, st, rep| {
        // Heel off the plate, edge still bearing: the foot pivots on the edge.
        if st.slip[C_PLATE_HEEL] == 0.0
            && st.slip[C_PLATE_EDGE_SOLE] != 0.0
            && rep.foot_normal_n > 10.0
        {
            edge_only = true;
            shank_at_edge.push(st.occ_q[5]);
        }
    });
    assert!(edge_only, "the foot never pivoted on the plate edge alone");
    let turn = shank_at_edge.iter().cloned().fold(f64::MIN, f64::max)
        - shank_at_edge.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        turn.to_degrees() > 2.0,
        "foot rotated only {:.2}° on the edge",
        turn.to_degrees()
    );
    assert!(out.head_excursion_m > 0.5 && out.ejected > 0.5);
}

#[test]
fn frictionless_occupant_meets_a_bulkhead_at_the_free_flight_speed() {
    // Rigid occupant on a frictionless level seat, feet clear, docked chair,
    // constant deceleration a: the leading part closes its gap d at
    // v = √(2 a d) after t = √(2 d / a). With the leg hanging, the toes lead
    // the knee.
    for (a_g, d) in [(2.0, 0.4), (5.0, 0.6)] {
        let p = params(&[
            ("occupant_model", 1.0),
            ("tiedowns", 2.0),
            ("mu_seat", 0.0),
            ("mu_backrest", 0.0),
            ("feet_on_footrest", 0.0),
            ("obstacle", 2.0),
            ("obstacle_distance_m", d),
            ("pulse_shape", 2.0),
            ("pulse_peak_g", a_g),
            ("pulse_duration_ms", 1000.0),
        ]);
        let mut s = Setup::new(&p);
        // No backrest (on a frictionless seat its push would start the slide
        // early) and the body's pitch pinned: it translates, so every point
        // follows the closed form (without the pin, residual rocking from
        // settling on frictionless contacts adds ±0.1 m/s at the toes).
        s.back.length = 0.0;
        s.occ_free = [1.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let knee = s.hip0 + s.knee;
        let knee_gap = s.obstacle.x0 - (knee.x + s.radius_knee);
        assert!((knee_gap - d).abs() < 1e-12);
        // The toe's gap at the onset, after settling (the body sits into the
        // cushion and leans onto the seat edge under the leg's weight).
        let mut toe_gap = f64::NAN;
        let o = run_setup(&s, &Tables::default(), 1 << 30, &mut |s, st, _| {
            let q = &st.occ_q;
            let toe_x = q[0] + s.knee.rotated(q[2]).x + s.toe.rotated(q[5]).x;
            toe_gap = s.obstacle.x0 - (toe_x + s.radius_toe);
        });
        assert!(toe_gap < knee_gap);
        let a = a_g * G;
        let (v, t) = ((2.0 * a * toe_gap).sqrt(), (2.0 * toe_gap / a).sqrt());
        eprintln!(
            "bulkhead {a_g} g, toe gap {toe_gap:.3} m: impact {:.4} vs {v:.4} m/s, at {:.4} vs {t:.4} s, part {}",
            o.impact_speed_mps,
            o.contact_time_s,
            part(&o)
        );
        assert_eq!(part(&o), "foot");
        assert!(
            (o.impact_speed_mps - v).abs() < 0.005 * v,
            "impact speed {} vs {v}",
            o.impact_speed_mps
        );
        assert!(
            (o.contact_time_s - t).abs() < 0.005 * t,
            "contact time {} vs {t}",
            o.contact_time_s
        );
    }
}

#[test]
fn knees_pass_beneath_a_table_but_strike_a_low_one() {
    let high = run(&[("tiedowns", 2.0), ("obstacle_height_m", 0.78)]);
    let low = run(&[("tiedowns", 2.0), ("obstacle_height_m", 0.60)]);
    assert!(high.contact > 0.5 && low.contact > 0.5);
    assert!(
        ["abdomen", "chest", "head"].contains(&part(&high)),
        "high table hit by {}",
        part(&high)
    );
    assert_eq!(part(&low), "knee");
    // A bulkhead is reached by the footrest (the chair's front) first when
    // the chair rolls into it.
    let bulkhead = run(&[("obstacle", 2.0), ("obstacle_distance_m", 0.2)]);
    assert_eq!(part(&bulkhead), "wheelchair");
}

#[test]
fn open_space_reports_the_floor_impact() {
    // Unrestrained on a docked chair with a long run: the occupant leaves the
    // seat and lands on the floor; that impact is the contact reported.
    let o = run(&[
        ("tiedowns", 2.0),
        ("obstacle", 0.0),
        ("sim_duration_ms", 900.0),
    ]);
    assert!(o.contact > 0.5, "no floor impact");
    assert!(o.contact_time_s > 0.1 && o.impact_speed_mps > 0.5);
}

#[test]
fn a_tabulated_pulse_reproduces_the_analytic_one() {
    let analytic = run(&[]);
    let n = 2001;
    let tables = Tables {
        pulse_time_s: (0..n).map(|i| 0.2 * i as f64 / (n - 1) as f64).collect(),
        pulse_decel_g: (0..n)
            .map(|i| 5.0 * (std::f64::consts::PI * i as f64 / (n - 1) as f64).sin())
            .collect(),
        ..Default::default()
    };
    let tabulated = simulate(&params(&[("pulse_shape", 4.0)]), &tables);
    for (a, b) in analytic.values().iter().zip(tabulated.values().iter()) {
        assert!((a - b).abs() <= 1e-3 * a.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn a_tabulated_linear_law_equals_the_linear_stiffness() {
    let o = [("tiedowns", 2.0), ("obstacle_stiffness_n_per_m", 2e5)];
    let linear = run(&o);
    let tables = Tables {
        law_deflection_m: vec![0.0, 0.5],
        law_force_n: vec![0.0, 1e5],
        ..Default::default()
    };
    let tabulated = simulate(&params(&o), &tables);
    assert!(linear.contact > 0.5);
    for (a, b) in linear.values().iter().zip(tabulated.values().iter()) {
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{a} vs {b}");
    }
    // A stiffer law ahead gives a harder impact.
    let stiff = Tables {
        law_deflection_m: vec![0.0, 0.5],
        law_force_n: vec![0.0, 5e5],
        ..Default::default()
    };
    let hard = simulate(&params(&o), &stiff);
    assert!(hard.contact_force_peak_n > linear.contact_force_peak_n);
}

#[test]
fn the_f32_engine_tracks_the_f64_reference() {
    for o in [
        vec![],
        vec![("tiedowns", 2.0)],
        vec![("lap_belt", 1.0), ("shoulder_belt", 1.0)],
    ] {
        let p = params(&o);
        let r64 = simulate(&p, &Tables::default());
        let r32 = simulate(&p.cast::<f32>(), &Tables::default().cast::<f32>());
        assert_eq!(r32.status, 0.0);
        for (a, b) in [
            (r64.head_excursion_m, r32.head_excursion_m as f64),
            (r64.knee_excursion_m, r32.knee_excursion_m as f64),
            (r64.pelvis_slide_m, r32.pelvis_slide_m as f64),
        ] {
            assert!((a - b).abs() < 2e-3, "{o:?}: f64 {a} vs f32 {b}");
        }
        assert_eq!(r64.contact_part, r32.contact_part as f64, "{o:?}");
    }
}

#[test]
fn a_run_goes_on_to_rest_and_floor_strikes_are_contacts() {
    // Issue 11: a fixed 400 ms window cut events off, and a body part
    // striking the floor was no contact while an obstacle was in the
    // vehicle. Facing rearward, the table behind, the chair goes over
    // backwards and the head strikes the floor after 0.4 s: before, at 400
    // ms, no contact and HIC15 0.07.
    let rearward = simulate(&params(&[("facing", 1.0)]), &Tables::default());
    assert_eq!(rearward.contact, 1.0, "{rearward:?}");
    assert_eq!(CONTACT_PARTS[rearward.contact_part as usize], "head");
    assert!(rearward.contact_time_s > 0.4, "{}", rearward.contact_time_s);
    assert!(
        rearward.impact_speed_mps > 1.0 && rearward.hic15 > 50.0,
        "{rearward:?}"
    );
    // The old window: the strike is past its end, and the run says it was cut.
    let cut = simulate(
        &params(&[("facing", 1.0), ("sim_duration_ms", 400.0)]),
        &Tables::default(),
    );
    assert_eq!((cut.contact, cut.truncated), (0.0, 1.0), "{cut:?}");
    assert!((cut.end_time_s - 0.4).abs() < 1e-9);

    // Without a pulse the run ends REST_HOLD_S after the (zero) pulse's
    // end, not flagged; the default scenario comes to rest before 2 s.
    use chairsim::models::crash::geometry::REST_HOLD_S;
    let quiet = simulate(&params(&[("pulse_peak_g", 0.0)]), &Tables::default());
    assert_eq!(quiet.truncated, 0.0);
    assert!(
        (quiet.end_time_s - (0.2 + REST_HOLD_S)).abs() < 2e-4,
        "{}",
        quiet.end_time_s
    );
    let default = simulate(&params(&[]), &Tables::default());
    assert_eq!(default.truncated, 0.0, "{default:?}");
    assert!(
        default.end_time_s > 0.4 && default.end_time_s < 2.0,
        "{}",
        default.end_time_s
    );
}

#[test]
fn a_body_sunk_into_a_soft_floor_is_not_ok() {
    use chairsim::models::crash::outcome::{STATUS_OK, STATUS_PENETRATED};
    // Issue 11: a body part could sink through the floor with status ok
    // (floor_stiffness_n_per_m reaches down to 10³ N/m). Facing rearward the
    // chair goes over and the head strikes the floor: on the default floor
    // law it holds; on a 10³ N/m floor the body sinks past 80 mm.
    let firm = simulate(&params(&[("facing", 1.0)]), &Tables::default());
    assert_eq!(firm.status, STATUS_OK as f64);
    let soft = simulate(
        &params(&[("facing", 1.0), ("floor_stiffness_n_per_m", 1e3)]),
        &Tables::default(),
    );
    assert_eq!(soft.status, STATUS_PENETRATED as f64, "{soft:?}");
}

#[test]
fn the_seat_edge_holds_the_thighs_of_an_occupant_wedged_at_the_table() {
    // Issue 11: the seat's front edge was a plain spring that let go at
    // 80 mm (2 kN). In this rail-reference scenario the knees strike the
    // table 0.29 m ahead and the chair pitches back against the occupant;
    // the edge let go, the seat's load fell to zero and the chair rotated
    // back through the thighs to 32.5°, counted `tipped_over`. Padded like
    // the cushion, the edge holds and the chair pitches back 9°.
    let o = [
        ("mu_seat", 0.38453103592880633),
        ("mu_footrest", 0.6750784943525983),
        ("mu_wheel_floor", 0.899412198797934),
        ("footrest_angle_deg", 4.834509925248612),
        ("recline_deg", 29.26788727196933),
        ("tilt_deg", 11.397096600742278),
        ("occupant_mass_kg", 77.55079037225231),
        ("obstacle_distance_m", 0.29230543852759555),
        ("rear_brakes", 1.0),
    ];
    let out = run(&[&o[..], &RAIL_REFERENCE_FIXED[..]].concat());
    println!(
        "rearward pitch {:.1} deg (tip angle {:.1}), contact {}",
        out.wheelchair_pitch_rearward_max_deg,
        out.tip_angle_rearward_deg,
        part(&out)
    );
    assert_eq!(part(&out), "knee");
    assert!(out.tipped_over < 0.5);
    assert!(
        out.wheelchair_pitch_rearward_max_deg < 0.75 * out.tip_angle_rearward_deg,
        "{} against {}",
        out.wheelchair_pitch_rearward_max_deg,
        out.tip_angle_rearward_deg
    );
    assert_eq!(out.status, 0.0);
}

#[test]
fn ejected_means_the_hip_left_the_seat() {
    // Issue 11: `ejected` tested the ischial point, which lies below the
    // hip and swings along the seat as the pelvis rotates. In this
    // rail-reference scenario (row 147) the occupant slides 0.29 m and
    // rotates against the table with the hip still over the seat, yet the
    // ischial point passed the front edge: counted ejected. The hip is the
    // test now.
    let o = [
        ("mu_seat", 0.36853811022828087),
        ("mu_footrest", 0.3995086418394721),
        ("mu_wheel_floor", 0.2155354772195564),
        ("footrest_angle_deg", 42.93437489233416),
        ("recline_deg", 25.201303165532465),
        ("tilt_deg", 5.746861818852772),
        ("occupant_mass_kg", 63.158566464135724),
        ("obstacle_distance_m", 0.8036716692951025),
        ("rear_brakes", 1.0),
    ];
    let s = Setup::new(&params(&[&o[..], &RAIL_REFERENCE_FIXED[..]].concat()));
    let (mut ischial_past, mut hip_past) = (false, false);
    let out = run_setup(&s, &Tables::default(), 1, &mut |s, st, rep| {
        ischial_past |= rep.ischial_along_seat > s.seat.length;
        // The hip along the seat, in the chair's frame.
        let (c, sn) = (st.chair_q[2].cos(), st.chair_q[2].sin());
        let seat_o = v2(st.chair_q[0], st.chair_q[1]) + s.seat.origin.rot(c, sn);
        let along = (v2(st.occ_q[0], st.occ_q[1]) - seat_o).dot(s.seat.tangent.rot(c, sn));
        hip_past |= along > s.seat.length;
    });
    assert!(ischial_past, "the old test would not have fired");
    assert!(!hip_past);
    assert_eq!(out.ejected, 0.0);
    // And an occupant thrown clear is still ejected.
    let thrown = run(&[("obstacle", 0.0), ("tiedowns", 2.0)]);
    assert_eq!(thrown.ejected, 1.0);
}
