//! The CPU engine's batch step (`model::simulate_batch`, scenarios side by
//! side in lanes) against the one-scenario loop (`model::simulate`): every
//! output of every scenario equal bit for bit, in f64 and f32, whatever the
//! batch mixes — the studies' own samples, shapes and occupant models that
//! split a call into several batches, short last batches, lanes that stop
//! early (shorter runs, unstable or non-finite states) and tabulated inputs.

use chairsim::models::Crash;
use chairsim::models::crash::outcome::{CRASH_OUTPUTS, STATUS_NONFINITE, STATUS_UNSTABLE};
use chairsim::models::crash::params::CrashParams;
use chairsim::models::crash::{
    BATCH_LANES, BatchReal, CrashOutcome, Tables, simulate, simulate_batch,
};
use chairsim::study::Study;
use std::path::Path;

use crate::harness::crash::params;

/// Asserts the batch outcomes are the one-at-a-time outcomes, bit for bit.
fn assert_batch_is_scalar<T: BatchReal>(
    what: &str,
    params: &[CrashParams<f64>],
    tables: &Tables<f64>,
) {
    let cast: Vec<CrashParams<T>> = params.iter().map(|p| p.cast()).collect();
    let tables: Tables<T> = tables.cast();
    let batch = simulate_batch(&cast, &tables);
    assert_eq!(batch.len(), params.len());
    for (i, (p, b)) in cast.iter().zip(&batch).enumerate() {
        let one: CrashOutcome<T> = simulate(p, &tables);
        for (k, spec) in CRASH_OUTPUTS.iter().enumerate() {
            let (x, y) = (one.values()[k], b.values()[k]);
            assert!(
                x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                "{what}, scenario {i}, {}: one at a time {x:e}, batched {y:e}",
                spec.name
            );
        }
    }
}

fn study_samples(file: &str, count: u64) -> (Vec<CrashParams<f64>>, Tables<f64>) {
    let study = Study::from_file(Path::new(file)).expect("study");
    let mut scratch = vec![0.0; study.dims()];
    let params = (0..count)
        .map(|i| study.scenario::<Crash>(i, &mut scratch))
        .collect();
    (params, study.tables::<Crash>().clone())
}

#[test]
fn the_studies_samples_batched_are_their_one_at_a_time_outcomes() {
    // Counts that are not multiples of the lane count leave a short batch.
    assert_eq!(BATCH_LANES, 8);
    for (file, count) in [
        ("studies/rail-reference.toml", 43),
        ("studies/rail-ranking.toml", 45),
        ("studies/restraint-matrix.toml", 37),
        ("studies/iso7176-road.toml", 21),
    ] {
        let (p, tables) = study_samples(file, count);
        assert_batch_is_scalar::<f64>(&format!("{file} f64"), &p, &tables);
        assert_batch_is_scalar::<f32>(&format!("{file} f32"), &p, &tables);
    }
}

#[test]
fn mixed_batches_split_by_shape_and_model_and_stop_lane_by_lane() {
    let sled = [("pulse_peak_g", 15.0), ("pulse_delta_v_mps", 3.3)];
    let mut list = Vec::new();
    for (j, shape) in [0.0, 1.0, 2.0, 3.0].into_iter().enumerate() {
        for rigid in [0.0, 1.0] {
            for (k, duration_ms) in [400.0, 250.0, 120.0].into_iter().enumerate() {
                let mut o = sled.to_vec();
                o.extend([
                    ("pulse_shape", shape),
                    ("occupant_model", rigid),
                    ("sim_duration_ms", duration_ms),
                    ("mu_seat", 0.3 + 0.05 * (j + k) as f64),
                    ("tiedowns", (j % 3) as f64),
                ]);
                list.push(params(&o));
            }
        }
    }
    // A settling time of its own (another batch), no tracked steps at all,
    // and lanes whose states blow up or go non-finite mid-run (parameters
    // set outside the validated ranges on purpose).
    list.push(params(&[("settle_ms", 150.0)]));
    list.push(params(&[("sim_duration_ms", 0.0)]));
    list.push(params(&[("pulse_peak_g", 1e4), ("pulse_delta_v_mps", 0.0)]));
    list.push(params(&[("pulse_peak_g", f64::NAN)]));
    list.push(params(&[("dt_ms", 0.05), ("sim_duration_ms", 60.0)]));
    // No settling: the trackers start before the first step, in a batch of
    // their own (lanes of different lengths, one with no tracked step, one
    // that blows up).
    for (duration_ms, peak_g) in [
        (1.0, 15.0),
        (0.0, 15.0),
        (120.0, 15.0),
        (60.0, 1e4),
        (250.0, 9.0),
    ] {
        list.push(params(&[
            ("settle_ms", 0.0),
            ("sim_duration_ms", duration_ms),
            ("pulse_peak_g", peak_g),
        ]));
    }

    let tables = Tables::default();
    let ones: Vec<_> = list.iter().map(|p| simulate(p, &tables)).collect();
    let failed = |code: u32| ones.iter().filter(|o| o.status == code as f64).count();
    assert!(
        failed(STATUS_UNSTABLE) + failed(STATUS_NONFINITE) >= 2,
        "the test needs lanes that stop early: {:?}",
        ones.iter().map(|o| o.status).collect::<Vec<_>>()
    );
    assert_batch_is_scalar::<f64>("mixed f64", &list, &tables);
    assert_batch_is_scalar::<f32>("mixed f32", &list, &tables);
}

#[test]
fn tabulated_pulse_and_obstacle_law_batch_exactly() {
    let tables = Tables {
        pulse_time_s: vec![0.0, 0.02, 0.06, 0.1],
        pulse_decel_g: vec![0.0, 12.0, 8.0, 0.0],
        law_deflection_m: vec![0.0, 0.01, 0.03, 0.08],
        law_force_n: vec![0.0, 800.0, 1500.0, 6000.0],
    };
    let list: Vec<_> = (0..19)
        .map(|i| {
            params(&[
                ("pulse_shape", 4.0),
                ("obstacle", (i % 4) as f64),
                ("obstacle_distance_m", 0.15 + 0.02 * i as f64),
                ("mu_seat", 0.25 + 0.02 * i as f64),
            ])
        })
        .collect();
    let contacts = list
        .iter()
        .filter(|p| simulate(p, &tables).contact == 1.0)
        .count();
    assert!(
        contacts >= 5,
        "the obstacle law must be exercised ({contacts})"
    );
    assert_batch_is_scalar::<f64>("tables f64", &list, &tables);
    assert_batch_is_scalar::<f32>("tables f32", &list, &tables);
}

#[test]
fn lanes_refilled_mid_run_keep_every_outcome_exact() {
    // Many more scenarios of one batch key than lanes, ending at many
    // different steps, so that lanes free and take the next scenario at
    // different points of the batch's clock: at rest, at their last step,
    // at a failed health check, and at the onset itself (no tracked step,
    // or a state already non-finite), which refills the lane before the
    // next step. Each key also runs without settling (the onset at the
    // refill itself) and at a step whose head-injury bin is ten steps.
    let mut list = Vec::new();
    for extra in [
        vec![],
        vec![("settle_ms", 0.0)],
        vec![("dt_ms", 0.05), ("sim_duration_ms", 80.0)],
    ] {
        for j in 0..29 {
            let mut o = extra.clone();
            let duration_ms = match j % 6 {
                0 => 0.0,
                1 => 7.3 + j as f64,
                _ => 30.0 + 13.0 * j as f64,
            };
            if !extra.iter().any(|(k, _)| *k == "sim_duration_ms") {
                o.push(("sim_duration_ms", duration_ms));
            }
            o.push(("pulse_peak_g", 3.0 + (j % 5) as f64 * 3.0));
            o.push(("mu_seat", 0.2 + 0.03 * (j % 7) as f64));
            match j % 9 {
                4 => o.push(("pulse_peak_g", 1e4)),
                7 => o.push(("mu_seat", f64::NAN)),
                _ => {}
            }
            list.push(params(&o));
        }
    }
    let tables = Tables::default();
    let ones: Vec<_> = list.iter().map(|p| simulate(p, &tables)).collect();
    let status = |o: &CrashOutcome<f64>| o.status as u32;
    assert!(
        ones.iter()
            .filter(|o| status(o) == STATUS_UNSTABLE || status(o) == STATUS_NONFINITE)
            .count()
            >= 6,
        "the test needs lanes that stop early: {:?}",
        ones.iter().map(status).collect::<Vec<_>>()
    );
    assert_batch_is_scalar::<f64>("refilled f64", &list, &tables);
    assert_batch_is_scalar::<f32>("refilled f32", &list, &tables);
}
