//! The WGSL engine held to the CPU engine.
//!
//! * Layout (no adapter needed): naga parses `shaders/` and every
//!   host-shared struct's member names, offsets and size must equal the
//!   `#[repr(C)]` Rust type's; the WGSL constants must equal Rust's.
//! * Streams: Philox4x32-10 on the device against Random123's known answers
//!   and against `chairsim::sampling::rng`.
//! * Steps: the device's state after N steps against the CPU `step`.
//! * Scenarios: GPU outcomes against the CPU engine at f32, per scenario,
//!   on `studies/rail-reference.toml` and on variants that reach the other
//!   code paths (rigid, rearward, straps, docking, belts, pulse shapes,
//!   tables).
//!
//! Device tests need an adapter (Mesa lavapipe in CI). Without one they skip
//! with a message, except where `CI` is set, where they fail
//! (`harness::gpu`).
//!
//! Run: `XDG_RUNTIME_DIR=$(mktemp -d) cargo test --release --test suite
//! gpu:: -- --skip ride_gpu::`; add `--nocapture` for the agreement tables,
//! and `CHAIRSIM_GPU_SCENARIOS=10000` for the full-size rail reference
//! check.

use std::mem::{offset_of, size_of};
use std::path::Path;

use chairsim::gpu::shaders::{self, RustValue};
use chairsim::gpu::{Dispatch, PhiloxJob, PhiloxResult, Run};
use chairsim::models::Crash;
use chairsim::models::KERNELS;
use chairsim::models::crash::dynamics::{self, CrashState};
use chairsim::models::crash::geometry::Setup;
use chairsim::models::crash::gpu::{
    self as crash_gpu, CrashGlobals, CrashKernel, CrashProgress, TRACKER_WORDS,
};
use chairsim::models::crash::injury::HeadInjury;
use chairsim::models::crash::outcome::{CRASH_OUTPUTS, CrashOutcome};
use chairsim::models::crash::params::{self, CRASH_PARAMS, CrashParams};
use chairsim::models::crash::{Tables, simulate};
use chairsim::registry::OutputKind;
use chairsim::sampling::rng;
use chairsim::study::Study;

use crate::harness::agreement::{self, Agreement, print_table};
use crate::harness::cli::{Sandbox, root};
use crate::harness::gpu::{crash_device as device, own_gpu};
use crate::harness::wgsl::{
    self, check_struct, constant_mismatches, debug_field_names, fields, parse, wgsl_struct,
};

// ---------------------------------------------------------------------------
// Layout: naga reflection of the WGSL against the Rust types.

fn crash_module() -> naga::Module {
    parse(&crash_gpu::source())
}

#[test]
fn crash_params_mirror_the_registry_and_the_rust_layout() {
    let module = crash_module();
    // The offset of each registered parameter in CrashParams<f32>, found by
    // setting it alone and looking for the word that changed.
    let rust: Vec<(&str, usize)> = CRASH_PARAMS
        .iter()
        .map(|spec| {
            let mut p: CrashParams<f64> = bytemuck::Zeroable::zeroed();
            assert!(p.set(spec.name, 1.0), "{}", spec.name);
            let p32 = p.cast::<f32>();
            let words: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&p32));
            let hits: Vec<usize> = (0..words.len()).filter(|&k| words[k] != 0.0).collect();
            assert_eq!(hits.len(), 1, "{}", spec.name);
            (spec.name, 4 * hits[0])
        })
        .collect();
    check_struct(&module, "CrashParams", &rust, size_of::<CrashParams<f32>>());
    // The registry, the Rust struct and the WGSL struct name the same fields.
    let p = CrashParams::defaults().cast::<f32>();
    let names = debug_field_names(&format!("{p:?}"));
    assert_eq!(names, rust.iter().map(|r| r.0).collect::<Vec<_>>());
}

#[test]
fn crash_outcome_mirrors_the_registry_and_the_rust_layout() {
    let rust = fields!(CrashOutcome<f32>;
        head_excursion_m,
        knee_excursion_m,
        pelvis_excursion_m,
        pelvis_slide_m,
        torso_flexion_max_deg,
        wheelchair_travel_m,
        wheelchair_pitch_max_deg,
        wheelchair_pitch_forward_max_deg,
        wheelchair_pitch_rearward_max_deg,
        tipped_over,
        wheelie,
        ejected,
        contact,
        contact_part,
        contact_time_s,
        impact_speed_mps,
        contact_force_peak_n,
        head_peak_g,
        hic15,
        hic36,
        tip_threshold_g,
        slide_threshold_g,
        tip_angle_forward_deg,
        tip_angle_rearward_deg,
        end_time_s,
        truncated,
        status,
    );
    // The list above is the registry's, field for field.
    assert_eq!(
        rust.iter().map(|r| r.0).collect::<Vec<_>>(),
        CRASH_OUTPUTS.iter().map(|o| o.name).collect::<Vec<_>>()
    );
    let debug = debug_field_names(&format!("{:?}", CrashOutcome::<f32>::default()));
    assert_eq!(debug, rust.iter().map(|r| r.0).collect::<Vec<_>>());
    check_struct(
        &crash_module(),
        "CrashOutcome",
        &rust,
        size_of::<CrashOutcome<f32>>(),
    );
}

#[test]
fn crash_state_and_globals_mirror_the_rust_layout() {
    let module = crash_module();
    let state = vec![
        ("chair_q", offset_of!(CrashState<f32>, chair_q)),
        ("chair_v", offset_of!(CrashState<f32>, chair_v)),
        ("occ_q", offset_of!(CrashState<f32>, occ_q)),
        ("occ_v", offset_of!(CrashState<f32>, occ_v)),
        ("slip", offset_of!(CrashState<f32>, slip)),
        ("entered", offset_of!(CrashState<f32>, entered)),
        ("time_s", offset_of!(CrashState<f32>, time_s)),
    ];
    let p = CrashParams::defaults().cast::<f32>();
    let st = CrashState::initial(&Setup::new(&p));
    assert_eq!(
        debug_field_names(&format!("{st:?}")),
        state.iter().map(|r| r.0).collect::<Vec<_>>()
    );
    check_struct(&module, "CrashState", &state, size_of::<CrashState<f32>>());
    let globals = vec![
        ("dispatch", offset_of!(CrashGlobals, dispatch)),
        ("n_pulse", offset_of!(CrashGlobals, n_pulse)),
        ("n_law", offset_of!(CrashGlobals, n_law)),
        ("pad0", offset_of!(CrashGlobals, pad0)),
        ("pad1", offset_of!(CrashGlobals, pad1)),
    ];
    check_struct(&module, "CrashGlobals", &globals, size_of::<CrashGlobals>());
    let progress = vec![
        ("state", offset_of!(CrashProgress, state)),
        ("injury", offset_of!(CrashProgress, injury)),
        ("tracker", offset_of!(CrashProgress, tracker)),
        ("run", offset_of!(CrashProgress, run)),
    ];
    check_struct(
        &module,
        "CrashProgress",
        &progress,
        size_of::<CrashProgress>(),
    );
    // The kernel protocol's structs (shaders/common/kernel.wgsl), shared by
    // every model's kernel.
    let dispatch = vec![
        ("n_scenarios", offset_of!(Dispatch, n_scenarios)),
        ("step_begin", offset_of!(Dispatch, step_begin)),
        ("step_end", offset_of!(Dispatch, step_end)),
        ("canary", offset_of!(Dispatch, canary)),
    ];
    check_struct(&module, "Dispatch", &dispatch, size_of::<Dispatch>());
    let run = vec![
        ("step", offset_of!(Run, step)),
        ("status", offset_of!(Run, status)),
    ];
    check_struct(&module, "Run", &run, size_of::<Run>());
    // The tracker is opaque to the host: only its size must agree.
    let (_, tracker) = wgsl_struct(&module, "Tracker");
    assert_eq!(tracker as usize, 4 * TRACKER_WORDS);

    let philox = parse(&shaders::philox_source());
    let job = vec![
        ("counter", offset_of!(PhiloxJob, counter)),
        ("key", offset_of!(PhiloxJob, key)),
        ("pad", offset_of!(PhiloxJob, pad)),
    ];
    check_struct(&philox, "PhiloxJob", &job, size_of::<PhiloxJob>());
    let result = vec![
        ("block", offset_of!(PhiloxResult, block)),
        ("uniform", offset_of!(PhiloxResult, uniform)),
        ("pad0", offset_of!(PhiloxResult, pad0)),
        ("pad1", offset_of!(PhiloxResult, pad1)),
        ("pad2", offset_of!(PhiloxResult, pad2)),
    ];
    check_struct(&philox, "PhiloxResult", &result, size_of::<PhiloxResult>());
}

#[test]
fn head_injury_mirrors_the_rust_layout() {
    // HeadInjury's fields are private: take the names from its Debug output
    // and the offsets from a memory image with a distinct value in each.
    let mut h = HeadInjury::<f32>::new();
    for _ in 0..80 {
        h.push_bin(1.0);
    }
    h.push_bin(3.0);
    // 81 bins: the newest is ring[81 % 72].
    let newest = 81 % 72;
    let names = debug_field_names(&format!("{h:?}"));
    let (members, span) = wgsl_struct(&crash_module(), "HeadInjury");
    assert_eq!(
        members.iter().map(|m| m.0.as_str()).collect::<Vec<_>>(),
        names,
        "HeadInjury: WGSL member names and order differ from Rust"
    );
    assert_eq!(span as usize, size_of::<HeadInjury<f32>>());
    let words: &[u32] = bytemuck::cast_slice(std::slice::from_ref(&h));
    let at = |name: &str| {
        let off = members.iter().find(|m| m.0 == name).unwrap().1 as usize;
        words[off / 4]
    };
    let ring = members.iter().find(|m| m.0 == "ring").unwrap().1 as usize / 4;
    for k in 0..geometry_ring_len() {
        let expect = if k == newest { 3.0f32 } else { 1.0 };
        assert_eq!(f32::from_bits(words[ring + k]), expect, "ring[{k}]");
    }
    assert_eq!(at("hic15"), h.hic15().to_bits());
    assert_eq!(at("hic36"), h.hic36().to_bits());
    assert_eq!(at("clip3ms_g"), h.clip3ms_g().to_bits());
    assert_eq!(at("peak_g"), h.peak_g().to_bits());
    assert_eq!(at("head"), newest as u32);
    assert_eq!(at("bins"), h.bins());
    assert!(h.hic15() != h.hic36() && h.clip3ms_g() != h.peak_g());
}

fn geometry_ring_len() -> usize {
    chairsim::models::crash::injury::INJURY_RING_LEN
}

/// Every `const` of every WGSL file of every kernel has its Rust value in
/// the file's table, and is equal to it; the table names nothing else. A
/// new WGSL constant without a Rust counterpart fails here.
#[test]
fn wgsl_constants_equal_the_rust_constants() {
    for (kernel, files) in KERNELS {
        let wrong = constant_mismatches(files);
        assert!(wrong.is_empty(), "{kernel} kernel:\n{}", wrong.join("\n"));
    }
    // The part codes (WGSL functions over constant arrays) are checked
    // through the scenario tests' contact_part agreement.
    assert_eq!(dynamics::OBSTACLE_SPHERE_CODES, [1, 2, 3, 4, 5, 7]);
    assert_eq!(dynamics::FLOOR_PART_CODES, [1, 2, 4, 5, 6]);
}

/// The check itself: an unlisted constant, a stale entry and each kind of
/// wrong value are found.
#[test]
fn the_constants_check_finds_what_differs() {
    let file = shaders::ShaderFile {
        name: "check.wgsl",
        twin: "tests/gpu.rs",
        source: "const LISTED: u32 = 3u;\n\
                 const NEW: u32 = 1u;\n\
                 const TYPED: f32 = 0.1;\n\
                 const ABSTRACT = 0.1;\n\
                 const FOLDED = 2.0 * ABSTRACT;\n\
                 const ARRAY = array<f32, 2>(1.0, 2.0);\n",
        constants: || {
            vec![
                ("LISTED", RustValue::Int(3)),
                ("TYPED", RustValue::Float(0.1)),
                ("ABSTRACT", RustValue::Float(0.1)),
                ("FOLDED", RustValue::Float(0.2)),
                ("ARRAY", RustValue::F32s(vec![1.0, 2.0])),
                ("GONE", RustValue::Int(0)),
            ]
        },
    };
    assert_eq!(
        constant_mismatches(&[file]),
        [
            "shaders/check.wgsl: `NEW` has no Rust counterpart",
            "shaders/check.wgsl: declares no `GONE`",
        ]
    );
    let wrong = shaders::ShaderFile {
        constants: || {
            vec![
                ("LISTED", RustValue::Int(4)),
                ("NEW", RustValue::Float(1.0)),
                // Abstract: exact in f64, not only in f32.
                ("TYPED", RustValue::Float(0.1 + 1e-12)),
                ("ABSTRACT", RustValue::Float(0.1 + 1e-12)),
                ("FOLDED", RustValue::F32(0.3)),
                ("ARRAY", RustValue::F32s(vec![1.0, 2.0, 3.0])),
            ]
        },
        ..file
    };
    let found = constant_mismatches(&[wrong]);
    let names: Vec<&str> = found.iter().map(|m| m.split(' ').nth(1).unwrap()).collect();
    // TYPED is f32: 0.1 + 1e-12 rounds to the same f32.
    assert_eq!(
        names,
        ["LISTED", "NEW", "ABSTRACT", "FOLDED", "ARRAY"],
        "{found:?}"
    );
}

/// Every WGSL file is in a kernel, and names its Rust twin, which exists
/// and has the file's name (`crash/dynamics.wgsl` ↔ `…/dynamics.rs`).
#[test]
fn every_wgsl_file_is_in_a_kernel_and_has_a_rust_twin() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let listed: Vec<&str> = KERNELS
        .iter()
        .flat_map(|(_, files)| files.iter())
        .map(|f| f.name)
        .collect();
    for dir in ["common", "crash", "ride"] {
        for entry in std::fs::read_dir(root.join("shaders").join(dir)).unwrap() {
            let name = format!("{dir}/{}", entry.unwrap().file_name().to_string_lossy());
            assert!(
                listed.contains(&name.as_str()),
                "shaders/{name} is in no kernel"
            );
        }
    }
    for (_, files) in KERNELS {
        for f in *files {
            assert!(
                root.join(f.twin).is_file(),
                "shaders/{}: no twin {}",
                f.name,
                f.twin
            );
            let stem = |p: &str| Path::new(p).file_stem().unwrap().to_owned();
            assert_eq!(
                stem(f.name),
                stem(f.twin),
                "shaders/{} is not named like its twin {}",
                f.name,
                f.twin
            );
        }
    }
}

#[test]
fn every_kernel_validates() {
    for (what, files) in KERNELS {
        let source = shaders::module_source(files);
        wgsl::validate(what, &source, &parse(&source));
    }
}

// ---------------------------------------------------------------------------
// Device tests.

#[test]
fn philox_on_the_device_matches_random123_and_the_cpu() {
    let Some((_, _, philox)) = device() else {
        return;
    };
    // Random123 kat_vectors, philox4x32 10 rounds.
    let kat: [([u32; 4], [u32; 2], [u32; 4]); 3] = [
        (
            [0; 4],
            [0; 2],
            [0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8],
        ),
        (
            [u32::MAX; 4],
            [u32::MAX; 2],
            [0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd],
        ),
        (
            [0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344],
            [0xa4093822, 0x299f31d0],
            [0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1],
        ),
    ];
    let mut jobs: Vec<PhiloxJob> = kat
        .iter()
        .map(|&(counter, key, _)| PhiloxJob {
            counter,
            key,
            pad: [0; 2],
        })
        .collect();
    // And the study layout: seed 42, scenario indices across the 2^32 line,
    // every dim and stream in use.
    let g = rng::Philox::new(0x0123_4567_89ab_cdef);
    let mut expect = Vec::new();
    for k in 0..5000u64 {
        let index = k.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (k % 40);
        let (dim, stream) = ((k % 67) as u32, (k % 5) as u32);
        jobs.push(PhiloxJob {
            counter: [index as u32, (index >> 32) as u32, dim, stream],
            key: g.key(),
            pad: [0; 2],
        });
        expect.push((g.at(stream, index, dim), g.uniform_f32(stream, index, dim)));
    }
    let out = philox.blocks(&jobs).unwrap_or_else(|e| panic!("{e}"));
    for (k, (_, _, answer)) in kat.iter().enumerate() {
        assert_eq!(out[k].block, *answer, "known answer {k}");
    }
    for (k, (block, u)) in expect.iter().enumerate() {
        let r = out[kat.len() + k];
        assert_eq!(r.block, *block, "job {k}");
        assert_eq!(
            r.uniform.to_bits(),
            u.to_bits(),
            "job {k}: {} vs {u}",
            r.uniform
        );
        assert_eq!(r.uniform, rng::u32_to_unit_f32(block[0]));
    }
}

/// `n` scenarios of a study file, sampled as the CPU engine samples them.
fn study_scenarios(path: &str, n: u64) -> (Study, Vec<CrashParams<f64>>) {
    let study = Study::from_file(Path::new(path)).unwrap();
    let points = study.point_set_for(n, study.seed).unwrap();
    let mut scratch = vec![0.0; study.dims()];
    let params = (0..n)
        .map(|i| study.scenario_in::<Crash>(&points, i, &mut scratch))
        .collect();
    (study, params)
}

fn cpu_f32(params: &[CrashParams<f64>], tables: &Tables<f64>) -> Vec<CrashOutcome<f32>> {
    use rayon::prelude::*;
    let t = tables.cast::<f32>();
    params
        .par_iter()
        .map(|p| simulate(&p.cast::<f32>(), &t))
        .collect()
}

fn gpu_f32(
    kernel: &CrashKernel,
    params: &[CrashParams<f64>],
    tables: &Tables<f64>,
) -> Vec<CrashOutcome<f32>> {
    let p: Vec<CrashParams<f32>> = params.iter().map(|p| p.cast()).collect();
    kernel
        .simulate(&p, &tables.cast())
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_device_step_tracks_the_cpu_step() {
    let Some((_, kernel, _)) = device() else {
        return;
    };
    let (study, params) = study_scenarios("studies/rail-reference.toml", 64);
    let tables = study.tables::<Crash>().cast::<f32>();
    let p32: Vec<CrashParams<f32>> = params.iter().map(|p| p.cast()).collect();
    // After 0 steps the state is set-up arithmetic only; after 1 one force
    // evaluation; then settling (3000 steps) and into the pulse.
    for (steps, tol) in [(0u32, 1e-6), (1, 1e-5), (100, 1e-4), (3500, 2e-3)] {
        let gpu = kernel
            .probe(&p32, &tables, steps)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut worst = (0.0f64, 0usize, 0usize);
        for (k, p) in p32.iter().enumerate() {
            let s = Setup::new(p);
            let mut st = CrashState::initial(&s);
            for _ in 0..steps {
                dynamics::step(&s, &mut st, &tables);
            }
            let a: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&st));
            let b: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&gpu[k]));
            // The 18 coordinates and velocities and the clock, relative to
            // each quantity's scale (1 m, 1 rad, 1 m/s, 1 rad/s).
            for i in (0..18).chain([a.len() - 1]) {
                let d = (a[i] as f64 - b[i] as f64).abs() / (a[i].abs() as f64).max(1.0);
                if d > worst.0 {
                    worst = (d, k, i);
                }
            }
        }
        eprintln!(
            "after {steps:>4} steps: worst state difference {:.2e} (scenario {}, word {})",
            worst.0, worst.1, worst.2
        );
        assert!(
            worst.0 <= tol,
            "after {steps} steps: {:.3e} > {tol:e}",
            worst.0
        );
    }
}

/// The absolute floor of an output's tolerance, by unit: 0.5 mm for
/// lengths, and for the others about the resolution the model reports
/// them at.
fn abs_floor(unit: &str) -> f64 {
    match unit {
        "m" => 5e-4,
        "deg" => 0.05,
        "s" => 2e-4,
        "m/s" => 1e-3,
        "N" => 1.0,
        "g" => 0.01,
        "-" => 0.1,
        _ => 0.0,
    }
}

/// Compares per scenario, prints a table and returns the agreement per
/// output.
fn compare(what: &str, cpu: &[CrashOutcome<f32>], gpu: &[CrashOutcome<f32>]) -> Vec<Agreement> {
    let rows = agreement(cpu, gpu);
    print_table(what, &rows);
    rows
}

/// The agreement per output, in CRASH_OUTPUTS order: reals within 1e-3
/// relative or the unit's floor, labels and booleans equal, NaN for NaN.
fn agreement(cpu: &[CrashOutcome<f32>], gpu: &[CrashOutcome<f32>]) -> Vec<Agreement> {
    agreement::agreement(
        CRASH_OUTPUTS,
        cpu,
        gpu,
        |o| o.values(),
        |j, x, y| {
            let spec = &CRASH_OUTPUTS[j];
            let ok = match spec.kind {
                OutputKind::Real => agreement::within(x, y, abs_floor(spec.unit)),
                _ => x == y,
            };
            ok || (x.is_nan() && y.is_nan())
        },
    )
}

/// Outputs held to ≥ 99.5 % within 1e-3 relative or 0.5 mm.
const EXCURSIONS: &[&str] = &[
    "head_excursion_m",
    "knee_excursion_m",
    "pelvis_excursion_m",
    "pelvis_slide_m",
    "wheelchair_travel_m",
];

/// Scenarios of the rail reference study in the agreement test. On lavapipe
/// with two cores a scenario takes ~6 ms of device time (the CPU f32
/// reference ~1.6 ms), so 2000 keep the test near 20 s; 10^4 took 80 s
/// alone on a quiet machine, too close to the two-minute budget beside the
/// rest of the suite. `CHAIRSIM_GPU_SCENARIOS=10000` runs the full size.
const RAIL_SCENARIOS: u64 = 2000;

#[test]
fn the_device_agrees_with_the_cpu_engine_on_the_rail_reference_study() {
    let Some((_, kernel, _)) = device() else {
        return;
    };
    let n = std::env::var("CHAIRSIM_GPU_SCENARIOS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(RAIL_SCENARIOS);
    let (study, params) = study_scenarios("studies/rail-reference.toml", n);
    let t0 = std::time::Instant::now();
    let gpu = gpu_f32(kernel, &params, study.tables::<Crash>());
    let t_gpu = t0.elapsed().as_secs_f64();
    let t0 = std::time::Instant::now();
    let cpu = cpu_f32(&params, study.tables::<Crash>());
    let t_cpu = t0.elapsed().as_secs_f64();
    eprintln!("GPU {t_gpu:.1} s, CPU f32 {t_cpu:.1} s");
    let rows = compare("rail-reference", &cpu, &gpu);
    for a in &rows {
        let frac = a.within as f64 / a.n as f64;
        if EXCURSIONS.contains(&a.name) {
            assert!(
                frac >= 0.995,
                "{}: only {:.2} % within",
                a.name,
                100.0 * frac
            );
        }
    }
    // Booleans and labels: identical but for near-threshold flips, which
    // must stay as rare as the excursion tolerance allows.
    for name in [
        "tipped_over",
        "wheelie",
        "ejected",
        "contact",
        "contact_part",
        "status",
    ] {
        let a = rows.iter().find(|a| a.name == name).unwrap();
        let flips = a.n - a.within;
        assert!(
            flips as f64 <= 0.005 * a.n as f64,
            "{name}: {flips} of {} scenarios differ",
            a.n
        );
    }
}

/// Overrides that reach the code paths the rail reference study does not.
const VARIANTS: &[(&str, &[(&str, f64)])] = &[
    ("rigid occupant", &[("occupant_model", 1.0)]),
    ("rearward", &[("facing", 1.0)]),
    ("docked", &[("tiedowns", 2.0)]),
    ("straps, lap belt", &[("tiedowns", 1.0), ("lap_belt", 1.0)]),
    (
        "three-point belt",
        &[("tiedowns", 1.0), ("lap_belt", 1.0), ("shoulder_belt", 1.0)],
    ),
    ("open space", &[("obstacle", 0.0)]),
    ("bulkhead", &[("obstacle", 2.0)]),
    ("seatback", &[("obstacle", 3.0), ("obstacle_height_m", 1.0)]),
    (
        "triangle, delta-v",
        &[
            ("pulse_shape", 1.0),
            ("pulse_peak_g", 15.0),
            ("pulse_delta_v_mps", 3.3),
        ],
    ),
    ("rect", &[("pulse_shape", 2.0), ("pulse_duration_ms", 80.0)]),
    (
        "trapezoid, delta-v",
        &[
            ("pulse_shape", 3.0),
            ("pulse_peak_g", 10.0),
            ("pulse_delta_v_mps", 5.0),
        ],
    ),
    (
        "gradient, feet off",
        &[("floor_pitch_deg", 4.0), ("feet_on_footrest", 0.0)],
    ),
];

/// Scenarios per variant: rail reference samples with the overrides.
const PER_VARIANT: u64 = 48;

#[test]
fn the_device_agrees_with_the_cpu_engine_across_model_variants() {
    let Some((_, kernel, _)) = device() else {
        return;
    };
    let (study, base) = study_scenarios("studies/rail-reference.toml", PER_VARIANT);
    let mut all_cpu = Vec::new();
    let mut all_gpu = Vec::new();
    let mut params = Vec::new();
    for (_, overrides) in VARIANTS {
        for b in &base {
            let mut p = *b;
            for (k, v) in *overrides {
                assert!(p.set(k, *v), "{k}");
            }
            // Shorter runs: the first 250 ms hold every event of interest.
            p.sim_duration_ms = 250.0;
            params.push(p);
        }
    }
    let gpu = gpu_f32(kernel, &params, study.tables::<Crash>());
    let cpu = cpu_f32(&params, study.tables::<Crash>());
    for (v, (name, _)) in VARIANTS.iter().enumerate() {
        let r = v * PER_VARIANT as usize..(v + 1) * PER_VARIANT as usize;
        let rows = agreement(&cpu[r.clone()], &gpu[r.clone()]);
        let worst = rows
            .iter()
            .filter(|a| EXCURSIONS.contains(&a.name))
            .map(|a| a.max_abs)
            .fold(0.0, f64::max);
        let flips: usize = rows
            .iter()
            .filter(|a| {
                matches!(
                    a.name,
                    "tipped_over" | "wheelie" | "ejected" | "contact" | "contact_part"
                )
            })
            .map(|a| a.n - a.within)
            .sum();
        eprintln!("{name:<20} worst excursion |Δ| {worst:.2e} m, {flips} flipped flags");
        // A systematic mirroring error shows in most of a variant's scenarios.
        for a in rows.iter().filter(|a| EXCURSIONS.contains(&a.name)) {
            assert!(a.within as f64 >= 0.9 * a.n as f64, "{name}: {}", a.name);
        }
        all_cpu.extend_from_slice(&cpu[r.clone()]);
        all_gpu.extend_from_slice(&gpu[r]);
    }
    let rows = compare("all variants", &all_cpu, &all_gpu);
    for a in &rows {
        if EXCURSIONS.contains(&a.name) || a.name == "status" {
            assert!(
                a.within as f64 >= 0.99 * a.n as f64,
                "{}: {} of {} within",
                a.name,
                a.within,
                a.n
            );
        }
    }
}

#[test]
fn the_device_reads_the_tabulated_pulse_and_obstacle_law() {
    let Some((_, kernel, _)) = device() else {
        return;
    };
    let tables = Tables {
        pulse_time_s: vec![0.0, 0.02, 0.06, 0.1],
        pulse_decel_g: vec![0.0, 12.0, 8.0, 0.0],
        law_deflection_m: vec![0.0, 0.01, 0.03, 0.1],
        law_force_n: vec![0.0, 1500.0, 2500.0, 8000.0],
    };
    let (_, base) = study_scenarios("studies/rail-reference.toml", 64);
    let params: Vec<CrashParams<f64>> = base
        .iter()
        .map(|b| {
            let mut p = *b;
            p.pulse_shape = params::PULSE_FILE as f64;
            p.sim_duration_ms = 250.0;
            p
        })
        .collect();
    let gpu = gpu_f32(kernel, &params, &tables);
    let cpu = cpu_f32(&params, &tables);
    let rows = compare("tabulated pulse and law", &cpu, &gpu);
    for a in rows.iter().filter(|a| EXCURSIONS.contains(&a.name)) {
        assert!(a.within as f64 >= 0.95 * a.n as f64, "{}", a.name);
    }
    // The tables matter: the same scenarios without them differ.
    assert!(cpu.iter().zip(&base).any(|(o, b)| {
        let p = b.cast::<f32>();
        simulate(&p, &Tables::default()).head_excursion_m != o.head_excursion_m
    }));
}

#[test]
fn device_results_do_not_depend_on_batching_or_slicing() {
    let Some((_, kernel, _)) = device() else {
        return;
    };
    let (study, params) = study_scenarios("studies/rail-reference.toml", 96);
    let reference = gpu_f32(kernel, &params, study.tables::<Crash>());
    let sliced = kernel
        .clone()
        .with_steps_per_dispatch(37)
        .with_batch_size(40);
    let other = gpu_f32(&sliced, &params, study.tables::<Crash>());
    for (k, (a, b)) in reference.iter().zip(&other).enumerate() {
        let (a, b): (&[u32], &[u32]) = (
            bytemuck::cast_slice(std::slice::from_ref(a)),
            bytemuck::cast_slice(std::slice::from_ref(b)),
        );
        assert_eq!(a, b, "scenario {k}");
    }
}

#[test]
fn a_lost_device_ends_the_batch_with_a_clear_error() {
    // A device of its own, destroyed: every later batch must fail cleanly
    // (no hang, no panic) and say that the device was lost.
    let Some(gpu) = own_gpu() else {
        return;
    };
    let kernel = CrashKernel::new(&gpu).unwrap();
    let (study, params) = study_scenarios("studies/rail-reference.toml", 8);
    let p: Vec<CrashParams<f32>> = params.iter().map(|p| p.cast()).collect();
    gpu.device.destroy();
    let err = kernel
        .simulate(&p, &study.tables::<Crash>().cast())
        .expect_err("a destroyed device cannot simulate");
    let text = err.to_string();
    eprintln!("{text}");
    assert!(text.contains("lost"), "{text}");
}

#[test]
fn the_cli_runs_a_study_on_the_gpu_and_records_the_adapter() {
    let Some((gpu, _, _)) = device() else {
        return;
    };
    let sb = Sandbox::new();
    // Cell by cell at 1 %, over the primary event (400 ms). Over the full
    // run to rest (up to 2 s) the device's and Rust's f32 transcendentals,
    // which differ in the last bits, let a few late maxima drift past 1 %
    // (at 64 scenarios 4 of 2240 cells, e.g. torso flexion 27.03 against
    // 25.89 deg reached at 1.97 s); the scenario-level agreement tests above
    // cover the full runs.
    let reference = std::fs::read_to_string(root().join("studies/rail-reference.toml")).unwrap();
    let study = sb.write(
        "rail-reference-400ms.toml",
        &reference.replacen("[fixed]\n", "[fixed]\nsim_duration_ms = 400\n", 1),
    );
    let out = sb.path("out");
    let status = sb
        .command()
        .arg("run")
        .arg(&study)
        .args(["--samples", "64"])
        .args(["--backend", "gpu", "--precision", "f32", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let manifest = &summary["manifest"];
    assert_eq!(manifest["backend"], "gpu");
    assert_eq!(manifest["precision"], "f32");
    assert_eq!(manifest["adapter"], gpu.info.name.as_str());
    let csv = std::fs::read_to_string(out.join("scenarios.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 64);
    // The same rows as the CPU engine at f32, but for last-digit rounding.
    let cpu_out = sb.path("cpu");
    let status = sb
        .command()
        .arg("run")
        .arg(&study)
        .args(["--samples", "64"])
        .args(["--backend", "cpu", "--precision", "f32", "--out"])
        .arg(&cpu_out)
        .status()
        .unwrap();
    assert!(status.success());
    let cpu_csv = std::fs::read_to_string(cpu_out.join("scenarios.csv")).unwrap();
    agreement::for_each_cell(&csv, &cpu_csv, |_, a, b| {
        match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(x), Ok(y)) => assert!((x - y).abs() <= 1e-2 * x.abs().max(1.0), "{a} vs {b}"),
            _ => assert_eq!(a, b),
        }
    });
}

/// The summary line on stderr names the engine that ran the study, for a
/// ranking study as for a plain one (a ranking run on the GPU once said
/// "cpu f32 on 2 threads").
#[test]
fn the_run_summary_names_the_gpu_that_ran_it() {
    let Some((gpu, _, _)) = device() else {
        return;
    };
    let sb = Sandbox::new();
    let ranking = sb.write(
        "rk.toml",
        r#"
[study]
sampler = "saltelli"
samples = 2
replicates = 2
seed = 5
rank_outputs = ["head_excursion_m"]
[fixed]
pulse_duration_ms = 60
sim_duration_ms = 80
settle_ms = 10
[vary]
pulse_peak_g = { dist = "uniform", min = 3, max = 9 }
mu_seat = { dist = "uniform", min = 0.3, max = 0.6 }
"#,
    );
    let plain = sb.write(
        "plain.toml",
        "[study]\nsamples = 4\n[fixed]\npulse_duration_ms = 60\nsim_duration_ms = 80\nsettle_ms = 10\n",
    );
    let expected = format!("gpu f32 on {}", gpu.info.name);
    for (study, out) in [(&ranking, "rk"), (&plain, "plain")] {
        let output = sb
            .command()
            .arg("run")
            .arg(study)
            .args(["--backend", "gpu", "--precision", "f32", "--out"])
            .arg(sb.path(out))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "{stderr}");
        let summary = stderr
            .lines()
            .find(|l| l.contains(" in ") && l.contains("scenarios/s"));
        let summary = summary.unwrap_or_else(|| panic!("no summary line:\n{stderr}"));
        assert!(summary.contains(&expected), "{summary}");
        assert!(!summary.contains("cpu"), "{summary}");
    }
}

#[test]
fn under_auto_a_lost_device_hands_the_run_to_the_cpu() {
    use chairsim::run::{Backend, Engine, Precision, RunOptions, run_study_on};
    let Some(gpu) = own_gpu() else {
        return;
    };
    let study = Study::from_file(Path::new("studies/rail-reference.toml")).unwrap();
    let engine = Engine {
        kernel: Some(chairsim::models::ModelKernel::Crash(
            CrashKernel::new(&gpu).unwrap(),
        )),
        ..Engine::cpu()
    };
    gpu.device.destroy();
    let dir = tempfile::tempdir().unwrap();
    let mut opts = RunOptions {
        out_dir: dir.path().to_path_buf(),
        samples: Some(16),
        precision: Precision::F32,
        backend: Backend::Gpu,
        ..Default::default()
    };
    // --backend gpu: the run ends, with the device named and nothing written.
    let err = run_study_on(&study, &opts, &engine, &|_| {}).expect_err("the device is gone");
    let text = format!("{err}: {}", std::error::Error::source(&err).unwrap());
    assert!(
        text.contains(&gpu.info.name) && text.contains("lost"),
        "{text}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // --backend auto: the CPU takes over, and the manifest says why.
    opts.backend = Backend::Auto;
    let r = run_study_on(&study, &opts, &engine, &|_| {}).unwrap();
    assert_eq!(r.backend, "cpu");
    let note = r.backend_note.as_deref().unwrap();
    assert!(
        note.starts_with("fell back to the CPU") && note.contains("lost"),
        "{note}"
    );
    assert_eq!(r.summary_json["manifest"]["backend"], "cpu");
    assert_eq!(r.summary_json["manifest"]["backend_note"], note);
    assert_eq!(r.summary.n_scenarios, 16);
}

/// Ranking designs run on the device too: a small Saltelli study on the GPU
/// gives the CPU-f32 ranking, index for index, to within the f32 rounding
/// of the outputs, and the manifest says which engine ran it.
#[test]
fn ranking_studies_run_on_the_gpu() {
    use chairsim::ranking::RunOptions;
    use chairsim::run::{Backend, Precision};
    let Some((gpu, _, _)) = device() else {
        return;
    };
    let text = r#"
[study]
sampler = "saltelli"
samples = 16
replicates = 2
seed = 5
rank_outputs = ["head_excursion_m", "contact"]
[fixed]
pulse_duration_ms = 60
sim_duration_ms = 120
settle_ms = 20
[vary]
pulse_peak_g = { dist = "uniform", min = 3, max = 9 }
mu_seat = { dist = "uniform", min = 0.3, max = 0.6 }
obstacle_distance_m = { dist = "uniform", min = 0.2, max = 0.4 }
"#;
    let study = Study::from_toml_str(text, "rk.toml", Path::new("."), "rk").unwrap();
    let run = |backend: Backend| {
        let dir = tempfile::tempdir().unwrap();
        let opts = RunOptions {
            out_dir: dir.path().to_path_buf(),
            precision: Precision::F32,
            backend,
            ..Default::default()
        };
        let (r, _) = chairsim::report::run_ranking_with_report(&study, &opts, &|_, _| {}).unwrap();
        let csv = std::fs::read_to_string(&r.ranking_csv).unwrap();
        (r, csv, dir)
    };
    let (g, g_csv, _gd) = run(Backend::Gpu);
    let (c, c_csv, _cd) = run(Backend::Cpu);
    assert_eq!(g.summary_json["manifest"]["backend"], "gpu");
    assert_eq!(
        g.summary_json["manifest"]["adapter"],
        gpu.info.name.as_str()
    );
    assert_eq!(c.summary_json["manifest"]["backend"], "cpu");
    assert_eq!(g.scenarios, 16 * 5 * 2);
    assert_eq!(g_csv.lines().count(), c_csv.lines().count());
    let mut worst = 0.0f64;
    for (a, b) in g_csv.lines().zip(c_csv.lines()).skip(1) {
        let (a, b): (Vec<&str>, Vec<&str>) = (a.split(',').collect(), b.split(',').collect());
        assert_eq!(a[..3], b[..3]);
        let (x, y): (f64, f64) = (a[3].parse().unwrap(), b[3].parse().unwrap());
        worst = worst.max((x - y).abs());
    }
    println!("ranking on the GPU vs CPU f32: largest index difference {worst:.2e}");
    assert!(worst < 0.02, "{g_csv}\n{c_csv}");
}

/// With two batches in flight (one on the device while the rows of the one
/// before are written), a run of several batches writes exactly the rows
/// of a run in one batch: same scenarios, same order, same values.
#[test]
fn pipelined_device_batches_write_the_rows_of_one_batch() {
    use chairsim::run::fold::Layout;
    use chairsim::run::{Backend, Engine, Precision, RunOptions, run_study_on};
    let Some(_) = device() else {
        return;
    };
    let study = Study::from_file(Path::new("studies/rail-reference.toml")).unwrap();
    let engine = Engine::select(Backend::Gpu, Precision::F32).unwrap();
    let run = |chunk: u64| {
        let dir = tempfile::tempdir().unwrap();
        let opts = RunOptions {
            out_dir: dir.path().to_path_buf(),
            samples: Some(150),
            precision: Precision::F32,
            backend: Backend::Gpu,
            // Chunks of 8: device batches of 16 chunks = 128 scenarios, so
            // 150 scenarios take two batches; 4096: one.
            layout: Layout {
                chunk,
                block_chunks: 1,
            },
            ..Default::default()
        };
        let r = run_study_on(&study, &opts, &engine, &|_| {}).unwrap();
        assert_eq!(r.backend, "gpu");
        (std::fs::read(&r.scenarios_csv).unwrap(), dir)
    };
    let (pipelined, _a) = run(8);
    let (single, _b) = run(4096);
    assert_eq!(pipelined.len(), single.len());
    assert!(pipelined == single, "the rows differ");
}

/// A ranking study on the device goes through the engine's one runner like
/// any other: its shards (several device batches each, two in flight) merge
/// into the unsharded GPU run's files, ranking.csv included, and a resumed
/// GPU run gives them too.
#[test]
fn ranking_shards_and_resume_on_the_gpu_give_the_unsharded_run() {
    use chairsim::run::fold::Layout;
    use chairsim::run::shard::{Shard, merge_shards};
    use chairsim::run::{Backend, Precision, RunOptions};
    use std::panic::{AssertUnwindSafe, catch_unwind};
    let Some(_) = device() else {
        return;
    };
    let text = r#"
[study]
sampler = "saltelli"
samples = 16
replicates = 2
seed = 5
rank_outputs = ["head_excursion_m", "contact"]
[fixed]
pulse_duration_ms = 40
sim_duration_ms = 60
settle_ms = 10
[vary]
pulse_peak_g = { dist = "uniform", min = 3, max = 9 }
mu_seat = { dist = "uniform", min = 0.3, max = 0.6 }
obstacle_distance_m = { dist = "uniform", min = 0.2, max = 0.4 }
"#;
    let study = Study::from_toml_str(text, "rk.toml", Path::new("."), "rk").unwrap();
    let root = tempfile::tempdir().unwrap();
    let opts = |dir: &str, shard: Option<Shard>| RunOptions {
        out_dir: root.path().join(dir),
        precision: Precision::F32,
        backend: Backend::Gpu,
        // Chunks of 3 base rows (15 scenarios), blocks of 2 chunks.
        layout: Layout {
            chunk: 16,
            block_chunks: 2,
        },
        shard,
        ..Default::default()
    };
    fn quiet(
        _: &chairsim::ranking::Finished<'_>,
    ) -> chairsim::error::Result<Vec<chairsim::run::output::AtomicFile>> {
        Ok(Vec::new())
    }
    let w =
        chairsim::ranking::run_ranking(&study, &opts("whole", None), &|_, _| {}, &quiet).unwrap();
    assert_eq!(w.run.backend, "gpu");
    let mut dirs = Vec::new();
    for i in 0..3 {
        let o = opts(&format!("s{i}"), Some(Shard { index: i, count: 3 }));
        let r = chairsim::run::run_study(&study, &o, &|_| {}).unwrap();
        assert_eq!(r.backend, "gpu");
        dirs.push(o.out_dir);
    }
    let merged = root.path().join("merged");
    merge_shards(&dirs, &merged).unwrap();
    chairsim::ranking::rank_merged(&merged).unwrap().unwrap();
    let o = RunOptions {
        checkpoint_every: std::time::Duration::ZERO,
        ..opts("resumed", None)
    };
    let killed = catch_unwind(AssertUnwindSafe(|| {
        chairsim::ranking::run_ranking(
            &study,
            &o,
            &|done, _| assert!(done < 60, "interrupted"),
            &quiet,
        )
    }));
    assert!(killed.is_err());
    let back = chairsim::ranking::run_ranking(
        &study,
        &RunOptions {
            resume: true,
            ..o.clone()
        },
        &|_, _| {},
        &quiet,
    )
    .unwrap();
    assert_eq!(back.run.resumed_at, Some(60));
    let file = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    let summary = |d: &Path| {
        let mut v: serde_json::Value = serde_json::from_slice(&file(d, "summary.json")).unwrap();
        v["manifest"].take();
        v
    };
    let whole = root.path().join("whole");
    for other in [&merged, &o.out_dir] {
        for f in ["scenarios.csv", "ranking.csv"] {
            assert!(file(&whole, f) == file(other, f), "{f} differs: {other:?}");
        }
        assert_eq!(summary(&whole), summary(other), "{other:?}");
    }
}
