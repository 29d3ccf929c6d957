//! The WGSL ride kernel held to the CPU ride engine (`ride::simulate::<f32>`).
//!
//! * Layout (no adapter needed): naga parses and validates the ride WGSL,
//!   and every host-shared struct's member names, offsets and size equal
//!   the `#[repr(C)]` Rust type's (the WGSL constants, every kernel's, are
//!   checked against Rust's by tests/gpu.rs).
//! * Agreement: scenarios sampled over the ride parameters' typical ranges
//!   (ditch, step and combined roads, every obstacle side, both
//!   accelerometers) on the GPU and on the CPU at f32, output by output.
//! * Slicing: the outcomes do not depend on the steps per dispatch or the
//!   batch size, bit for bit.
//! * `profile = "file"`: road tables on the device (one-sided, and a dense
//!   bumpy road), and `no_profile` without one.
//!
//! Device tests need an adapter (Mesa lavapipe in CI). Without one they skip
//! with a message, except where `CI` is set (not to "", "false" or "0"),
//! where they fail (`harness::gpu`).
//!
//! Run: `XDG_RUNTIME_DIR=$(mktemp -d) cargo test --release --test suite
//! ride_gpu::`; add `-- --nocapture` for the agreement tables and timings,
//! and `CHAIRSIM_RIDE_GPU_SCENARIOS=20000` for a larger agreement run.

use std::mem::{offset_of, size_of};

use chairsim::comfort::ComfortClass;
use chairsim::gpu::{Dispatch, Run};
use chairsim::models::ride::dynamics::RideState;
use chairsim::models::ride::filter::StreamingWeighting;
use chairsim::models::ride::gpu::{
    self as ride_gpu, GpuLimits, GpuPolyline, GpuRideSetup, GpuWheel, RIDE_TRACKER_WORDS,
    RideGlobals, RideKernel, RideProgress,
};
use chairsim::models::ride::outcome::{self, RIDE_OUTPUTS, RideOutcome};
use chairsim::models::ride::params::{
    ACCEL_STRAPDOWN, PROFILE_COMBINED, PROFILE_DITCH, PROFILE_FILE, PROFILE_STEP, SIDE_LEFT,
};
use chairsim::models::ride::profile::builtin_track;
use chairsim::models::ride::setup::{PointJ, RideSetup};
use chairsim::models::ride::{Limits, RIDE_PARAMS, RideParams, RideTables, limits, simulate};
use chairsim::registry::{Kind, OutputKind};
use chairsim::sampling::rng::Philox;

use crate::harness::agreement::{self, Agreement, print_table};
use crate::harness::gpu::ride_device as device;
use crate::harness::wgsl::{
    self, check_struct, debug_field_names, fields, names, parse, wgsl_struct,
};

// ---------------------------------------------------------------------------
// Layout: naga reflection of the WGSL against the Rust types.

fn ride_module() -> naga::Module {
    parse(&ride_gpu::source())
}

/// The default scenario's f32 set-up and limits.
fn default_setup() -> (RideSetup<f32>, Limits) {
    chairsim::models::ride::scenario_setup(
        &RideParams::defaults().cast::<f32>(),
        &RideTables::<f32>::default(),
    )
}

#[test]
fn the_ride_kernel_parses_and_validates() {
    let source = ride_gpu::source();
    wgsl::validate("ride", &source, &parse(&source));
    // Every file of the kernel is in the module, in order.
    let mut at = 0;
    for f in ride_gpu::FILES {
        let header = format!("// ---- shaders/{} ----", f.name);
        at += source[at..].find(&header).expect(f.name);
    }
}

#[test]
fn the_setup_mirrors_ride_setup_field_for_field() {
    let module = ride_module();
    let rust = fields!(GpuRideSetup;
        dt, steps, decimation, speed, gravity, mass_inv, kg, q_const, k_diag, c_diag,
        cushion_k, cushion_c, wheels, bump_stop_k, drive_gain, traction_mu, drive_row, chest,
        head, seat,
        chest_pitch, chest_roll, head_pitch, head_roll, strapdown, filters, left, right,
        from_file, q0, invalid,
    );
    check_struct(&module, "RideSetup", &rust, size_of::<GpuRideSetup>());
    // The list above is GpuRideSetup's, field for field, and those are
    // RideSetup's fields in RideSetup's order, less the host-only ones.
    let (s, _) = default_setup();
    let g = GpuRideSetup::new(&s);
    assert_eq!(debug_field_names(&format!("{g:?}")), names(&rust));
    let host_only = [
        "filter_rate_hz",
        "free",
        "mass",
        "gz",
        "road_length",
        "total_mass",
        "cg",
        "bodies",
        "unsprung_mass",
        "drive_front",
    ];
    let full: Vec<String> = debug_field_names(&format!("{s:?}"))
        .into_iter()
        .filter(|n| !host_only.contains(&n.as_str()))
        .collect();
    assert_eq!(full, names(&rust));

    let wheel = fields!(GpuWheel;
        radius, stiffness, damping, half_contact, x0, track, jx, jz, bump_m, rebound_m,
    );
    check_struct(&module, "Wheel", &wheel, size_of::<GpuWheel>());
    assert_eq!(
        debug_field_names(&format!("{:?}", g.wheels[0])),
        names(&wheel)
    );
    let rust_wheel: Vec<String> = debug_field_names(&format!("{:?}", s.wheels[0]))
        .into_iter()
        .filter(|n| n != "static_load")
        .collect();
    assert_eq!(rust_wheel, names(&wheel));

    let poly = fields!(GpuPolyline; x, z, len);
    check_struct(&module, "Polyline", &poly, size_of::<GpuPolyline>());
    assert_eq!(debug_field_names(&format!("{:?}", s.left)), names(&poly));

    let point = fields!(PointJ<f32>; x, y, z);
    check_struct(&module, "PointJ", &point, size_of::<PointJ<f32>>());
    let weighting = fields!(StreamingWeighting<f32>; b, a);
    check_struct(
        &module,
        "StreamingWeighting",
        &weighting,
        size_of::<StreamingWeighting<f32>>(),
    );
    assert_eq!(
        debug_field_names(&format!("{:?}", s.filters[0])),
        names(&weighting)
    );

    // The copy is the set-up's values, unrounded.
    assert_eq!(g.mass_inv, s.mass_inv);
    assert_eq!(g.wheels[3].jz, s.wheels[3].jz);
    assert_eq!(g.left.len as usize, s.left.len);
    assert_eq!(g.left.x, s.left.x);
    assert_eq!(g.invalid, outcome::STATUS_OK);
}

#[test]
fn the_state_outcome_limits_and_kernel_structs_mirror_the_rust_layout() {
    let module = ride_module();
    let state = fields!(RideState<f32>; q, v, filter_state, block, sum_sq, weighted);
    check_struct(&module, "RideState", &state, size_of::<RideState<f32>>());
    let (s, lim) = default_setup();
    let st = RideState::initial(&s);
    assert_eq!(debug_field_names(&format!("{st:?}")), names(&state));

    let out = {
        let mut v = Vec::new();
        for (k, spec) in RIDE_OUTPUTS.iter().enumerate() {
            v.push((spec.name, 4 * k));
        }
        v
    };
    // The registry's order is the struct's: its Debug field names, and one
    // f32 per output (no padding), so output k sits at 4k.
    let o = RideOutcome::<f32>::default();
    assert_eq!(
        debug_field_names(&format!("{o:?}")),
        names(&out),
        "RideOutcome fields vs RIDE_OUTPUTS"
    );
    assert_eq!(size_of::<RideOutcome<f32>>(), 4 * RIDE_OUTPUTS.len());
    for (name, offset) in [
        ("head_av", offset_of!(RideOutcome<f32>, head_av)),
        ("status", offset_of!(RideOutcome<f32>, status)),
    ] {
        assert_eq!(out.iter().find(|r| r.0 == name).unwrap().1, offset);
    }
    check_struct(&module, "RideOutcome", &out, size_of::<RideOutcome<f32>>());
    // The comfort-class codes are ComfortClass::ALL's (the WGSL's
    // N_COMFORT_CLASSES, COMFORT_LO/HI: tests/gpu.rs).
    assert_eq!(outcome::COMFORT_CLASSES.len(), ComfortClass::ALL.len());

    let limits_rows = fields!(GpuLimits; roll, pitch_up, pitch_down, slip_up, slip_down);
    check_struct(&module, "Limits", &limits_rows, size_of::<GpuLimits>());
    assert_eq!(debug_field_names(&format!("{lim:?}")), names(&limits_rows));

    let globals = fields!(RideGlobals; dispatch, n_left, n_right, pad0, pad1);
    check_struct(&module, "RideGlobals", &globals, size_of::<RideGlobals>());
    // The kernel protocol's (shaders/common/kernel.wgsl), as in the crash
    // kernel.
    let dispatch = fields!(Dispatch; n_scenarios, step_begin, step_end, canary);
    check_struct(&module, "Dispatch", &dispatch, size_of::<Dispatch>());
    let run = fields!(Run; step, status);
    check_struct(&module, "Run", &run, size_of::<Run>());
    let progress = fields!(RideProgress; state, tracker, run);
    check_struct(
        &module,
        "RideProgress",
        &progress,
        size_of::<RideProgress>(),
    );
    // The tracker is opaque to the host: only its size must agree.
    let (tracker, span) = wgsl_struct(&module, "Tracker");
    assert_eq!(span as usize, 4 * RIDE_TRACKER_WORDS);
    // Its fields are the Rust Tracker's (private: named here).
    assert_eq!(
        tracker.iter().map(|m| m.0.as_str()).collect::<Vec<_>>(),
        [
            "pitch_extreme",
            "roll_extreme",
            "pitch_min",
            "pitch_max",
            "load_min",
            "lift_off"
        ]
    );
}

// ---------------------------------------------------------------------------
// Device tests.

fn cpu_f32(params: &[RideParams<f64>], tables: &RideTables<f64>) -> Vec<RideOutcome<f32>> {
    use rayon::prelude::*;
    let t = tables.cast::<f32>();
    params
        .par_iter()
        .map(|p| simulate(&p.cast::<f32>(), &t))
        .collect()
}

fn gpu_f32(
    kernel: &RideKernel,
    params: &[RideParams<f64>],
    tables: &RideTables<f64>,
) -> Vec<RideOutcome<f32>> {
    let p: Vec<RideParams<f32>> = params.iter().map(|p| p.cast()).collect();
    kernel
        .simulate(&p, &tables.cast())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// `n` scenarios over the ride parameters' typical ranges (RIDE_PARAMS
/// typical_min..typical_max, uniform; Philox, seed 2631): every road with
/// an obstacle (ditch, step, combined), every obstacle side, both
/// accelerometers. Two kinds of parameter are set apart:
///
/// * the run's length, a cost and not a code path: `duration_s = 0` (the
///   whole road) and the road's level lengths drawn as times at the
///   scenario's speed (run-ins 0.2–0.8 s, the step's top 0.2–0.8 s,
///   run-outs a wheelbase and a rear wheel radius plus 0.1–0.3 s, so every
///   wheel crosses every obstacle) rather than 1–5 m, which at the slower
///   speeds would mean a minute of ride per scenario;
/// * the branches a typical range never reaches: every fourth scenario has
///   the ideal drive (`drive_time_constant_s = 0`, the lag pinned), every
///   fourth (another) rigid circles (contact lengths 0, one envelope).
fn typical_scenarios(n: u64) -> Vec<RideParams<f64>> {
    let g = Philox::new(2631);
    let profiles = [PROFILE_DITCH, PROFILE_STEP, PROFILE_COMBINED];
    (0..n)
        .map(|i| {
            let mut p = RideParams::defaults();
            let mut u = {
                let mut d = 0u32;
                move || {
                    d += 1;
                    g.uniform(0, i, d - 1)
                }
            };
            for spec in RIDE_PARAMS {
                let x = u();
                let v = match spec.kind {
                    Kind::Choice(values) => match spec.name {
                        "profile" => profiles[(x * 3.0) as usize % 3] as f64,
                        _ => ((x * values.len() as f64) as usize % values.len()) as f64,
                    },
                    _ => spec.typical_min + x * (spec.typical_max - spec.typical_min),
                };
                assert!(p.set(spec.name, v), "{}", spec.name);
            }
            // Chairs that can stand: the seat and the frame's CG between the
            // axles, and unsprung masses a chair of that mass can carry
            // (independent uniform draws over the typical ranges would put
            // a quarter of them outside, `unstable` before they start).
            let l = p.wheelbase_m;
            p.seat_x_m = l * (0.05 + 0.4 * u());
            p.wheelchair_cg_x_m = l * (0.2 + 0.5 * u());
            let unsprung = 2.0 * (p.drive_unsprung_mass_kg + p.castor_unsprung_mass_kg);
            let scale = (0.5 * p.wheelchair_mass_kg / unsprung).min(1.0);
            p.drive_unsprung_mass_kg *= scale;
            p.castor_unsprung_mass_kg *= scale;
            let v = p.speed_mps;
            let mut time = |lo: f64, hi: f64| v * (lo + (hi - lo) * u());
            p.duration_s = 0.0;
            p.ditch_run_in_m = time(0.2, 0.8).max(0.2);
            p.step_run_in_m = time(0.2, 0.8).max(0.2);
            p.step_length_m = time(0.2, 0.8).max(0.05);
            let clear = p.wheelbase_m + p.drive_wheel_radius_m;
            p.ditch_run_out_m = clear + time(0.1, 0.3);
            p.step_run_out_m = clear + time(0.1, 0.3);
            match i % 4 {
                1 => p.drive_time_constant_s = 0.0,
                2 => {
                    p.drive_tyre_contact_length_m = 0.0;
                    p.castor_tyre_contact_length_m = 0.0;
                }
                _ => {}
            }
            p
        })
        .collect()
}

/// The absolute floor of an output's tolerance, by unit.
fn abs_floor(unit: &str) -> f64 {
    match unit {
        "m/s^2" => 1e-3,
        "deg" => 0.01,
        "%" => 0.01,
        "N" => 0.5,
        _ => 0.0,
    }
}

/// Whether output `j` of two outcomes agrees: reals within 1e-3 relative
/// or the unit's floor, labels and booleans equal.
fn agrees(j: usize, x: f64, y: f64) -> bool {
    let spec = &RIDE_OUTPUTS[j];
    match spec.kind {
        OutputKind::Real => {
            agreement::within(x, y, abs_floor(spec.unit)) || (x.is_nan() && y.is_nan())
        }
        _ => x == y,
    }
}

/// The agreement per output, in RIDE_OUTPUTS order, by [`agrees`].
fn agreement(cpu: &[RideOutcome<f32>], gpu: &[RideOutcome<f32>]) -> Vec<Agreement> {
    agreement::agreement(RIDE_OUTPUTS, cpu, gpu, |o| o.values(), agrees)
}

fn output(name: &str) -> usize {
    RIDE_OUTPUTS.iter().position(|s| s.name == name).unwrap()
}

/// Whether the CPU's a_v lies within tolerance of a comfort class
/// boundary, where the class may flip between f32 engines.
fn near_class_boundary(o: &RideOutcome<f32>) -> bool {
    let a = (o.chest_av.max(o.head_av)) as f64;
    ComfortClass::ALL.iter().any(|c| {
        let (lo, hi) = c.range();
        [lo, hi]
            .iter()
            .any(|&b| b.is_finite() && (a - b).abs() <= (2e-3 * b).max(2e-3))
    })
}

/// Scenarios of the agreement test: 2000 (about 10^7 steps) took 25–40 s
/// on lavapipe with two cores shared with other builds (see the timings it
/// prints), the CPU f32 reference about 3 s.
const AGREEMENT_SCENARIOS: u64 = 2000;

#[test]
fn the_device_agrees_with_the_cpu_engine_over_the_typical_ranges() {
    let Some((_, kernel)) = device() else {
        return;
    };
    let n = std::env::var("CHAIRSIM_RIDE_GPU_SCENARIOS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(AGREEMENT_SCENARIOS);
    let params = typical_scenarios(n);
    let steps: u64 = params
        .iter()
        .map(|p| RideSetup::new(p, &RideTables::<f64>::default()).steps as u64)
        .sum();
    let tables = RideTables::default();
    let t0 = std::time::Instant::now();
    let gpu = gpu_f32(kernel, &params, &tables);
    let t_gpu = t0.elapsed().as_secs_f64();
    let t0 = std::time::Instant::now();
    let cpu = cpu_f32(&params, &tables);
    let t_cpu = t0.elapsed().as_secs_f64();
    eprintln!(
        "{n} scenarios, {steps} steps: GPU {t_gpu:.1} s ({:.0} scenarios/s), \
         CPU f32 on {} threads {t_cpu:.1} s ({:.0} scenarios/s)",
        n as f64 / t_gpu,
        rayon::current_num_threads(),
        n as f64 / t_cpu
    );
    let rows = agreement(&cpu, &gpu);
    print_table("typical ranges", &rows);

    // The sample is mostly healthy runs (else it would test little).
    let mut statuses = [0usize; outcome::RIDE_STATUSES.len()];
    for o in &cpu {
        statuses[o.status as usize] += 1;
    }
    eprintln!(
        "CPU statuses: {}",
        outcome::RIDE_STATUSES
            .iter()
            .zip(statuses)
            .map(|(s, c)| format!("{s} {c}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    assert!(
        statuses[outcome::STATUS_OK as usize] as f64 >= 0.9 * n as f64,
        "the sample should be mostly healthy scenarios"
    );

    // The fraction of scenarios with every real output within tolerance.
    let reals: Vec<usize> = (0..RIDE_OUTPUTS.len())
        .filter(|&j| matches!(RIDE_OUTPUTS[j].kind, OutputKind::Real))
        .collect();
    let all_within = (0..cpu.len())
        .filter(|&k| {
            let (x, y) = (cpu[k].values(), gpu[k].values());
            reals.iter().all(|&j| agrees(j, x[j], y[j]))
        })
        .count();
    let frac = all_within as f64 / n as f64;
    let outside: Vec<&str> = (0..cpu.len())
        .filter(|&k| {
            let (x, y) = (cpu[k].values(), gpu[k].values());
            !reals.iter().all(|&j| agrees(j, x[j], y[j]))
        })
        .map(|k| {
            let (x, y) = (cpu[k].values(), gpu[k].values());
            let j = reals
                .iter()
                .copied()
                .find(|&j| !agrees(j, x[j], y[j]))
                .unwrap();
            eprintln!(
                "  scenario {k} ({}): {} {} vs {}",
                outcome::RIDE_STATUSES[cpu[k].status as usize],
                RIDE_OUTPUTS[j].name,
                x[j],
                y[j]
            );
            outcome::RIDE_STATUSES[cpu[k].status as usize]
        })
        .collect();
    eprintln!(
        "every real output within tolerance: {all_within} of {n} ({:.2} %); statuses of the rest: {outside:?}",
        100.0 * frac
    );
    assert!(frac >= 0.995, "only {:.2} % within", 100.0 * frac);

    // Labels and booleans: identical, but for the comfort class where a_v
    // sits on a class boundary, and lift-off where the smallest wheel load
    // is within a newton of zero on both engines (a wheel that barely
    // leaves the ground).
    let (class, lift, status) = (
        output("comfort_class"),
        output("lift_off"),
        output("status"),
    );
    let load = output("wheel_load_min_n");
    let mut flips = [0usize; 3];
    for k in 0..cpu.len() {
        let (x, y) = (cpu[k].values(), gpu[k].values());
        if x[class] != y[class] {
            flips[0] += 1;
            assert!(
                near_class_boundary(&cpu[k]),
                "scenario {k}: comfort class {} vs {} away from a boundary \
                 (chest_av {}, head_av {})",
                x[class],
                y[class],
                cpu[k].chest_av,
                cpu[k].head_av
            );
        }
        if x[lift] != y[lift] {
            flips[1] += 1;
            assert!(
                x[load] < 1.0 && y[load] < 1.0,
                "scenario {k}: lift_off {} vs {} with minimum loads {} and {} N",
                x[lift],
                y[lift],
                x[load],
                y[load]
            );
        }
        if x[status] != y[status] {
            flips[2] += 1;
        }
    }
    eprintln!(
        "near-threshold flips: comfort_class {}, lift_off {}; status differs in {}",
        flips[0], flips[1], flips[2]
    );
    assert_eq!(flips[2], 0, "status must agree");
    assert!(flips[0] + flips[1] <= n as usize / 200, "too many flips");
}

#[test]
fn device_results_do_not_depend_on_the_slicing_or_the_batch() {
    let Some((_, kernel)) = device() else {
        return;
    };
    // Two seconds of each: the slices cross steps where wheels hit edges.
    let params: Vec<RideParams<f64>> = typical_scenarios(96)
        .into_iter()
        .map(|p| RideParams {
            duration_s: 2.0,
            ..p
        })
        .collect();
    let tables = RideTables::default();
    let p: Vec<RideParams<f32>> = params.iter().map(|p| p.cast()).collect();
    let t = tables.cast::<f32>();
    let reference = kernel.simulate(&p, &t).unwrap_or_else(|e| panic!("{e}"));
    let other = kernel
        .clone()
        .with_steps_per_dispatch(37)
        .with_batch_size(40)
        .simulate(&p, &t)
        .unwrap_or_else(|e| panic!("{e}"));
    for (k, (a, b)) in reference.iter().zip(&other).enumerate() {
        let (a, b): (&[u32], &[u32]) = (
            bytemuck::cast_slice(std::slice::from_ref(a)),
            bytemuck::cast_slice(std::slice::from_ref(b)),
        );
        assert_eq!(a, b, "scenario {k}");
    }
    // One dispatch for the whole run: lavapipe ends the loops of an
    // invocation after 65 535 iterations, and the kernel must say so, not
    // return a short run; a driver without such a limit gives the same
    // outcomes again.
    let whole = kernel
        .clone()
        .with_steps_per_dispatch(u32::MAX)
        .simulate(&p, &t);
    if kernel.gpu().info.name.contains("llvmpipe") {
        let e = whole
            .expect_err("lavapipe cuts a whole run short")
            .to_string();
        assert!(e.contains("did not complete their steps"), "{e}");
        eprintln!("{e}");
    } else if let Ok(whole) = whole {
        for (a, b) in reference.iter().zip(&whole) {
            assert_eq!(a.values(), b.values());
        }
    }
}

/// A bumpy road: a sine of 8 mm over a 0.4 m wavelength with a 25 mm
/// kerb face, sampled every 5 mm, on the left track; level on the right.
fn bumpy_tables() -> RideTables<f64> {
    let left: Vec<(f64, f64)> = (0..=800)
        .flat_map(|i| {
            let x = i as f64 * 0.005;
            let z = 0.008 * (2.0 * std::f64::consts::PI * x / 0.4).sin()
                + if x >= 2.0 { 0.025 } else { 0.0 };
            if i == 400 {
                vec![
                    (x, 0.008 * (2.0 * std::f64::consts::PI * x / 0.4).sin()),
                    (x, z),
                ]
            } else {
                vec![(x, z)]
            }
        })
        .collect();
    let right = vec![(0.0, 0.0), (4.0, 0.0)];
    RideTables::from_tracks(&left, &right).unwrap()
}

#[test]
fn the_device_reads_file_profiles() {
    let Some((_, kernel)) = device() else {
        return;
    };
    // The combined road under the left track only, as a table: the same
    // run on the device as the built-in road, bit for bit, and the CPU's.
    let mut builtin = RideParams::defaults();
    builtin.profile = PROFILE_COMBINED as f64;
    builtin.obstacle_side = SIDE_LEFT as f64;
    let line = builtin_track(&builtin).unwrap();
    let pts: Vec<(f64, f64)> = line
        .xs()
        .iter()
        .copied()
        .zip(line.zs().iter().copied())
        .collect();
    let level = [(0.0, 0.0), (line.end_x(), 0.0)];
    let one_sided = RideTables::from_tracks(&pts, &level).unwrap();
    // Typical scenarios on that road (the table is the default road's, so
    // every scenario gets the default's road lengths), 6 s of it at 0.6 m/s
    // or more: past the ditch.
    let road = [
        "ditch_run_in_m",
        "ditch_width_m",
        "ditch_depth_m",
        "ditch_run_out_m",
        "step_run_in_m",
        "step_height_m",
        "step_length_m",
        "step_back_height_m",
        "step_run_out_m",
    ];
    let base: Vec<RideParams<f64>> = typical_scenarios(32)
        .into_iter()
        .enumerate()
        .map(|(i, mut p)| {
            for name in road {
                p.set(name, builtin.get(name).unwrap());
            }
            p.profile = PROFILE_COMBINED as f64;
            p.obstacle_side = SIDE_LEFT as f64;
            p.accelerometer = (i % 2) as f64;
            p.duration_s = 6.0;
            p.speed_mps = p.speed_mps.max(0.6);
            p
        })
        .collect();
    let as_file: Vec<RideParams<f64>> = base
        .iter()
        .map(|b| RideParams {
            profile: PROFILE_FILE as f64,
            ..*b
        })
        .collect();
    let gpu_builtin = gpu_f32(kernel, &base, &RideTables::default());
    let gpu_file = gpu_f32(kernel, &as_file, &one_sided);
    let cpu_file = cpu_f32(&as_file, &one_sided);
    for k in 0..base.len() {
        assert_eq!(
            gpu_file[k].values(),
            gpu_builtin[k].values(),
            "scenario {k}: file vs built-in on the device"
        );
    }
    let rows = agreement(&cpu_file, &gpu_file);
    print_table("one-sided file road", &rows);
    for a in &rows {
        assert_eq!(a.within, a.n, "{}", a.name);
    }
    assert!(gpu_file.iter().all(|o| o.roll_max_deg.abs() > 0.01));

    // A dense table (1602 points): the bisection, the envelope's scan over
    // ~130 vertices per wheel, and the steps per dispatch that follow.
    let bumpy = bumpy_tables();
    let dense: Vec<RideParams<f64>> = as_file
        .iter()
        .map(|p| RideParams {
            duration_s: 3.0,
            ..*p
        })
        .collect();
    let gpu = gpu_f32(kernel, &dense, &bumpy);
    let cpu = cpu_f32(&dense, &bumpy);
    let rows = agreement(&cpu, &gpu);
    print_table("dense bumpy file road", &rows);
    for a in &rows {
        assert_eq!(a.within, a.n, "{}", a.name);
    }
    assert!(gpu.iter().all(|o| o.status == 0.0 && o.chest_awz > 0.05));

    // Without a table the scenario reports it, as on the CPU.
    let missing = gpu_f32(kernel, &as_file[..4], &RideTables::default());
    let cpu_missing = cpu_f32(&as_file[..4], &RideTables::default());
    for (g, c) in missing.iter().zip(&cpu_missing) {
        assert_eq!(g.status, outcome::STATUS_NO_PROFILE as f32);
        assert_eq!(g.status, c.status);
    }
    for a in agreement(&cpu_missing, &missing) {
        assert_eq!(a.within, a.n, "{}", a.name);
    }
}

#[test]
fn invalid_and_degenerate_scenarios_end_as_on_the_cpu() {
    let Some((_, kernel)) = device() else {
        return;
    };
    let mut params = Vec::new();
    // A chair whose combined CG is behind its rear axle cannot stand.
    let mut p = RideParams::defaults();
    p.wheelchair_cg_x_m = -0.3;
    p.seat_x_m = -0.3;
    params.push(p);
    // Zero steps.
    let mut p = RideParams::defaults();
    p.duration_s = 1e-5;
    params.push(p);
    // A strapdown accelerometer on the default ditch, shortened.
    let mut p = RideParams::defaults();
    p.accelerometer = ACCEL_STRAPDOWN as f64;
    p.duration_s = 2.0;
    p.ditch_run_in_m = 0.3;
    params.push(p);
    let tables = RideTables::default();
    let gpu = gpu_f32(kernel, &params, &tables);
    let cpu = cpu_f32(&params, &tables);
    assert_eq!(gpu[0].status, outcome::STATUS_UNSTABLE as f32);
    assert_eq!(gpu[1].status, outcome::STATUS_OK as f32);
    // Nothing integrated: the limits and margins are all there is (the
    // device's f32 `lim · 180/π` against the host's f64 product rounded,
    // an ulp or two apart).
    for k in 0..2 {
        assert_eq!(gpu[k].chest_av, 0.0);
        assert_eq!(gpu[k].status, cpu[k].status);
    }
    let rows = agreement(&cpu, &gpu);
    for a in &rows {
        assert_eq!(a.within, a.n, "{}", a.name);
    }
    // The limits are the host's, rounded once.
    let p64 = params[2];
    let s = RideSetup::new(&p64, &RideTables::<f64>::default());
    let lim = limits(&p64, &s);
    let deg = 180.0 / std::f64::consts::PI;
    assert!((gpu[2].roll_limit_deg as f64 - lim.roll * deg).abs() < 1e-5);
}
