//! Golden hashes: every shipped study, at a small sample count, on the CPU
//! engine in f64 and f32 and on the GPU engine, must write the same
//! `scenarios.csv`, the same `summary.json` outside its `manifest` (which
//! holds wall times and thread counts) and, for ranking studies, the same
//! `ranking.csv`, bit for bit, as the build that recorded
//! `tests/golden/hashes.txt`.
//!
//! This pins behaviour through refactors: a change that is meant to be pure
//! structure must leave every hash as it is. A change that is meant to
//! change results updates the file, with the reason in its commit message:
//!
//! ```sh
//! CHAIRSIM_BLESS=1 XDG_RUNTIME_DIR=$(mktemp -d) cargo test --release --test golden
//! ```
//!
//! The GPU rows need an adapter (Mesa lavapipe in CI): without one they are
//! skipped with a message, except under `CI=true`, where that fails. The
//! GPU hashes hold for one adapter and driver (lavapipe on x86-64 here);
//! across GPUs the engine promises agreement within tolerance, not bits,
//! which the GPU agreement tests check.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use sha2::{Digest, Sha256};

/// Where the recorded hashes live, relative to the crate root.
const HASHES: &str = "tests/golden/hashes.txt";

/// The engines each study runs on: (label, command-line flags).
const ENGINES: [(&str, &[&str]); 3] = [
    ("cpu-f64", &["--backend", "cpu", "--precision", "f64"]),
    ("cpu-f32", &["--backend", "cpu", "--precision", "f32"]),
    ("gpu-f32", &["--backend", "gpu", "--precision", "f32"]),
];

/// Small sample counts that still reach each study's paths: a few Sobol' or
/// LHS points; a Saltelli base of a few rows (times the study's 8
/// replicates and k + 2 matrices: 1040 crash and 160 ride scenarios, the
/// ride ones slow on lavapipe); and memory-check, whose scenarios are 1 ms
/// long, over three chunks, so the chunk and block fold is pinned too.
fn samples_for(study: &str) -> u64 {
    match study {
        "memory-check" => 9000,
        "rail-ranking" => 8,
        "pavement-ranking" => 2,
        _ => 24,
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn shipped_studies() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("studies"))
        .expect("studies/")
        .map(|e| e.expect("studies/ entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn sha256(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in digest {
        write!(s, "{b:02x}").unwrap();
    }
    s
}

/// summary.json without its manifest, re-serialised (keys sorted).
fn summary_without_manifest(path: &Path) -> Vec<u8> {
    let text = std::fs::read_to_string(path).expect("summary.json");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("summary.json parses");
    v.as_object_mut()
        .expect("summary.json is an object")
        .remove("manifest")
        .expect("summary.json has a manifest");
    serde_json::to_vec(&v).unwrap()
}

/// Whether the GPU engine can start here; `Err` says why not.
fn gpu_available() -> Result<(), String> {
    chairsim::gpu::Gpu::new()
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Runs `study` on `engine`; the hashes of what it wrote, keyed
/// `study/engine/file`.
fn run_one(study: &str, engine: &str, flags: &[&str], into: &mut BTreeMap<String, String>) {
    let out = tempfile::tempdir().expect("temp dir");
    let samples = samples_for(study).to_string();
    let status = Command::new(env!("CARGO_BIN_EXE_chairsim"))
        .current_dir(root())
        .args([
            "run",
            &format!("studies/{study}.toml"),
            "--samples",
            &samples,
        ])
        .args(["--threads", "2", "--out"])
        .arg(out.path())
        .args(flags)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("chairsim runs");
    assert!(
        status.status.success(),
        "{study} on {engine}: {}\n{}",
        status.status,
        String::from_utf8_lossy(&status.stderr)
    );
    let key = |file: &str| format!("{study}/{engine}/{file}");
    let csv = std::fs::read(out.path().join("scenarios.csv")).expect("scenarios.csv");
    into.insert(key("scenarios.csv"), sha256(&csv));
    let summary = summary_without_manifest(&out.path().join("summary.json"));
    into.insert(key("summary.json"), sha256(&summary));
    let ranking = out.path().join("ranking.csv");
    if ranking.exists() {
        into.insert(key("ranking.csv"), sha256(&std::fs::read(ranking).unwrap()));
    }
}

fn read_recorded() -> BTreeMap<String, String> {
    let text = std::fs::read_to_string(root().join(HASHES)).unwrap_or_default();
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let (k, v) = l.split_once(' ').expect("`key hash` lines");
            (k.to_string(), v.trim().to_string())
        })
        .collect()
}

fn write_recorded(hashes: &BTreeMap<String, String>) {
    let mut text = String::from(
        "# SHA-256 of each shipped study's outputs (summary.json without its manifest)\n\
         # at the sample counts of tests/golden.rs. Regenerate only for an intended\n\
         # change of results: CHAIRSIM_BLESS=1 cargo test --release --test golden\n",
    );
    for (k, v) in hashes {
        writeln!(text, "{k} {v}").unwrap();
    }
    let path = root().join(HASHES);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

#[test]
fn every_shipped_study_writes_its_recorded_bytes() {
    let bless = std::env::var("CHAIRSIM_BLESS").is_ok_and(|v| v == "1");
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    let gpu = gpu_available();
    if let Err(why) = &gpu {
        assert!(!ci, "CI=true and no GPU adapter: {why}");
        eprintln!("golden: skipping the GPU engine: {why}");
    }
    let mut got = BTreeMap::new();
    for study in shipped_studies() {
        for (engine, flags) in ENGINES {
            if engine.starts_with("gpu") && gpu.is_err() {
                continue;
            }
            run_one(&study, engine, flags, &mut got);
        }
    }
    if bless {
        let mut all = read_recorded();
        all.retain(|k, _| gpu.is_err() && k.contains("/gpu-"));
        all.extend(got);
        write_recorded(&all);
        return;
    }
    let recorded = read_recorded();
    let mut problems = Vec::new();
    for (k, v) in &got {
        match recorded.get(k) {
            None => problems.push(format!("{k}: no recorded hash (bless to record it)")),
            Some(r) if r != v => problems.push(format!("{k}: recorded {r}, got {v}")),
            Some(_) => {}
        }
    }
    for k in recorded.keys() {
        let engine_ran = gpu.is_ok() || !k.contains("/gpu-");
        if engine_ran && !got.contains_key(k) {
            problems.push(format!("{k}: recorded but no longer written"));
        }
    }
    assert!(
        problems.is_empty(),
        "outputs differ from {HASHES}:\n{}",
        problems.join("\n")
    );
}
