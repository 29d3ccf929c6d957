//! `chairsim bench` on the GPU engine: pass time from timestamp queries
//! beside wall time, first-run shader compile time, the adapter.
//!
//! Like the `gpu` module's, the device tests need an adapter (Mesa lavapipe
//! in CI): without one they skip with a message, except where `CI` is set,
//! where they fail (`harness::gpu`).
//!
//! Run: `XDG_RUNTIME_DIR=$(mktemp -d) cargo test --release --test suite
//! bench::`.

use std::process::Output;

use chairsim::models::crash::Tables;
use chairsim::models::crash::gpu::CrashKernel;
use chairsim::models::crash::params::CrashParams;
use serde_json::Value;

use crate::harness::cli::Sandbox;
use crate::harness::gpu::{in_ci, own_gpu, skip};

/// `chairsim bench ARGS` in a fresh directory with its own
/// `XDG_RUNTIME_DIR`.
fn bench(args: &[&str]) -> Output {
    Sandbox::new()
        .command()
        .arg("bench")
        .args(args)
        .output()
        .unwrap()
}

/// The output of a GPU bench, or `None` (skip) when no adapter was found
/// outside CI; any other failure fails the test.
fn gpu_bench(args: &[&str]) -> Option<Output> {
    let out = bench(args);
    if out.status.success() {
        return Some(out);
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    if stderr.contains("no GPU adapter") && !in_ci() {
        skip(&format!("no GPU adapter: {stderr}"));
        return None;
    }
    panic!("bench {args:?} failed: {stderr}");
}

fn f64_of(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what} is not a number: {v}"))
}

#[test]
fn gpu_bench_json_has_pass_and_compile_times() {
    let args = [
        "--json",
        "--scenarios",
        "64",
        "--repeat",
        "2",
        "--backend",
        "gpu",
        "--precision",
        "f32",
    ];
    let Some(out) = gpu_bench(&args) else { return };
    let v: Value = serde_json::from_slice(&out.stdout).expect("bench JSON");
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4, "{v:#}");
    assert_eq!(runs[3]["config"], "one at a time");
    assert_eq!(runs[3]["backend"], "cpu");
    for cpu in &runs[..2] {
        assert_eq!(cpu["backend"], "cpu");
        for field in ["shader_compile_s", "gpu_pass_s", "gpu_pass_share"] {
            assert!(cpu[field].is_null(), "cpu {field}: {}", cpu[field]);
        }
    }
    let g = &runs[2];
    assert_eq!(g["backend"], "gpu");
    assert!(!g["adapter"].as_str().unwrap().is_empty());
    let compile_s = f64_of(&g["shader_compile_s"], "shader_compile_s");
    assert!(compile_s > 0.0 && compile_s.is_finite(), "{compile_s}");
    let wall_s: Vec<f64> = g["wall_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| f64_of(w, "wall_s"))
        .collect();
    assert_eq!(wall_s.len(), 2);
    let timestamps = g["timestamp_query"].as_bool().unwrap();
    eprintln!(
        "bench on {}: timestamp queries {}, shader_compile_s {compile_s:.3}",
        g["adapter"],
        if timestamps {
            "supported"
        } else {
            "not supported"
        }
    );
    if g["gpu_pass_s"].is_null() {
        // Unavailable: said why, and no share made up.
        let note = g["gpu_pass_note"]
            .as_str()
            .expect("a reason for no pass time");
        assert!(!note.is_empty());
        assert!(g["gpu_pass_share"].is_null());
        if !timestamps {
            assert!(note.contains("timestamp queries"), "{note}");
        }
    } else {
        assert!(timestamps);
        assert!(g["gpu_pass_note"].is_null());
        let pass_s = g["gpu_pass_s"].as_array().unwrap();
        assert_eq!(pass_s.len(), wall_s.len());
        for (p, &w) in pass_s.iter().zip(&wall_s) {
            // The passes run within the run's wall time.
            let p = f64_of(p, "gpu_pass_s");
            assert!(p > 0.0 && p <= w, "gpu_pass_s {p} vs wall_s {w}");
        }
        let share = f64_of(&g["gpu_pass_share"], "gpu_pass_share");
        assert!(share > 0.0 && share <= 1.0, "{share}");
    }
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    if g["software_adapter"] == true {
        assert!(
            warnings.iter().any(|w| w.contains("is a CPU")),
            "{warnings:?}"
        );
    }
    assert!(v["gpu_skipped"].is_null());
}

#[test]
fn gpu_bench_table_shows_pass_and_compile_columns() {
    let args = [
        "--scenarios",
        "16",
        "--repeat",
        "1",
        "--backend",
        "gpu",
        "--precision",
        "f32",
    ];
    let Some(out) = gpu_bench(&args) else { return };
    let text = String::from_utf8(out.stdout).unwrap();
    let header = text.lines().nth(2).unwrap();
    for column in ["wall_s", "gpu_pass_s (share)", "shader_compile_s"] {
        assert!(header.contains(column), "{header}");
    }
    let gpu_row = text.lines().find(|l| l.starts_with("gpu ")).unwrap();
    assert!(
        gpu_row.contains('%') || gpu_row.contains("n/a"),
        "{gpu_row}"
    );
    assert!(text.contains("timestamp queries: "), "{text}");
    if gpu_row.contains("n/a") {
        assert!(text.contains("gpu_pass_s n/a: "), "{text}");
    }
}

#[test]
fn a_cpu_only_bench_prints_no_gpu_ratio() {
    // Issue 14 item 6: the text table took its third row for the GPU's, so
    // a CPU-only bench printed "gpu (AMD EPYC) / all threads: 0.31×" from
    // the one-at-a-time CPU row.
    let out = bench(&["--scenarios", "2", "--repeat", "1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("one at a time"), "{text}");
    assert!(!text.contains("gpu ("), "{text}");
    assert!(text.contains("all threads / single thread: "), "{text}");
}

#[test]
fn skip_cpu_times_the_gpu_alone_and_cpu_rows_keep_their_own_size() {
    // Issue 14 item 2: a GPU-sized run without minutes of CPU rows.
    let gpu = [
        "--backend",
        "gpu",
        "--precision",
        "f32",
        "--repeat",
        "1",
        "--json",
    ];
    let Some(out) = gpu_bench(&[&gpu[..], &["--skip-cpu", "--scenarios", "8"]].concat()) else {
        return;
    };
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1, "{v}");
    assert_eq!(runs[0]["config"], "gpu");
    assert_eq!(runs[0]["scenarios"], 8);
    assert!(v["speedup_all_vs_single"].is_null() && v["speedup_gpu_vs_all_threads"].is_null());
    assert!(v["cpu_scenarios"].is_null());

    // CPU rows at their own size beside the GPU's, and the ratio between them.
    let Some(out) = gpu_bench(&[&gpu[..], &["--scenarios", "16", "--cpu-scenarios", "4"]].concat())
    else {
        return;
    };
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let sizes: Vec<(String, u64)> = v["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["config"].as_str().unwrap().to_string(),
                r["scenarios"].as_u64().unwrap(),
            )
        })
        .collect();
    for (config, n) in &sizes {
        assert_eq!(*n, if config == "gpu" { 16 } else { 4 }, "{sizes:?}");
    }
    assert_eq!(sizes.len(), 4);
    assert!(
        v["scenario_steps_per_run"].is_null(),
        "two sizes: per run only"
    );
    assert!(f64_of(&v["speedup_gpu_vs_all_threads"], "gpu ratio") > 0.0);

    // Without the GPU engine there is nothing left to time.
    let out = bench(&["--skip-cpu", "--backend", "cpu"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--skip-cpu"));
}

#[test]
fn auto_bench_says_why_the_gpu_was_not_timed() {
    // f64: the GPU engine is left out before any device is started.
    let out = bench(&[
        "--json",
        "--scenarios",
        "2",
        "--repeat",
        "1",
        "--backend",
        "auto",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["runs"].as_array().unwrap().len(), 3);
    let skipped = v["gpu_skipped"].as_str().unwrap();
    assert!(skipped.contains("--precision f32"), "{skipped}");
}

#[test]
fn pass_timing_is_opt_in_and_reset_by_each_read() {
    let Some(gpu) = own_gpu() else {
        return;
    };
    let plain = CrashKernel::new(&gpu).unwrap_or_else(|e| panic!("{e}"));
    assert!(plain.compile_s() > 0.0);
    let off = plain
        .take_gpu_pass_s()
        .expect_err("timing is off by default");
    assert!(off.contains("off"), "{off}");
    let timed = plain.with_pass_timing();
    let mut p = CrashParams::<f64>::defaults();
    p.sim_duration_ms = 5.0;
    p.settle_ms = 1.0;
    let params = vec![p.cast::<f32>(); 4];
    let tables = Tables::<f32>::default();
    timed.simulate(&params, &tables).unwrap();
    match gpu.timestamp_period_ns() {
        Some(_) => {
            let s = timed.take_gpu_pass_s().unwrap();
            assert!(s > 0.0 && s.is_finite(), "{s}");
            assert_eq!(timed.take_gpu_pass_s(), Ok(0.0), "a read resets it");
        }
        None => {
            let why = timed.take_gpu_pass_s().expect_err("no timestamp queries");
            assert!(why.contains("timestamp queries"), "{why}");
        }
    }
}

#[test]
fn host_path_bench_times_each_format_against_the_in_memory_run() {
    let out = bench(&[
        "--host-path",
        "--scenarios",
        "4096",
        "--repeat",
        "1",
        "--precision",
        "f32",
        "--json",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("bench JSON");
    assert_eq!(v["bench"], "host_path");
    // Two integration steps per scenario: the run is bound by the host.
    assert_eq!(v["scenario_steps_per_run"], 2 * 4096, "{v:#}");
    let runs = v["runs"].as_array().unwrap();
    let formats: Vec<&str> = runs.iter().map(|r| r["format"].as_str().unwrap()).collect();
    assert_eq!(formats, ["in memory", "none", "csv", "parquet"]);
    for r in runs {
        let rate = f64_of(&r["scenarios_per_s"]["median"], "scenarios/s");
        assert!(rate > 0.0, "{r:#}");
        let bytes = r["file_bytes"].as_u64().unwrap();
        match r["format"].as_str().unwrap() {
            "csv" | "parquet" => assert!(bytes > 0, "{r:#}"),
            _ => assert_eq!(bytes, 0, "{r:#}"),
        }
    }
    assert_eq!(f64_of(&runs[2]["speedup_vs_csv"], "csv vs csv"), 1.0);
    // The Parquet file is the smaller: typed binary columns, no text.
    assert!(runs[3]["file_bytes"].as_u64() < runs[2]["file_bytes"].as_u64());
}
