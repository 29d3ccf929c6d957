//! Integration tests of the `chairsim` binary (the CLI contract, docs/brief.md §5).
//!
//! Every test works in its own temporary directory, with `XDG_RUNTIME_DIR`
//! pointed into it (`harness::cli::Sandbox`). Studies are tiny (20 ms
//! simulated after 10 ms of settling) so the debug binary stays fast.

use std::path::Path;

use predicates::prelude::*;

use chairsim::models::crash::params;
use chairsim::models::crash::{CRASH_OUTPUTS, TRACE_COLUMNS};
use chairsim::registry::OutputKind;

use crate::harness::cli::{Sandbox, files_in};

/// A tiny study with every kind of distribution and every kind of parameter.
fn tiny_study(samples: u64, seed: u64) -> String {
    format!(
        r#"
[study]
name = "tiny"
model = "crash"
samples = {samples}
sampler = "sobol"
seed = {seed}

[fixed]
sim_duration_ms = 20
settle_ms = 10
pulse_peak_g = 6
tiedowns = "none"
lap_belt = false

[vary]
mu_seat = {{ dist = "uniform", min = 0.3, max = 0.6 }}
occupant_mass_kg = {{ dist = "truncnormal", mean = 78, sd = 15, min = 50, max = 115 }}
footrest_angle_deg = {{ dist = "triangular", min = 0, mode = 15, max = 60 }}
rear_brakes = {{ dist = "bernoulli", p = 0.8 }}
obstacle = {{ dist = "choice", values = ["table", "bulkhead"], weights = [0.7, 0.3] }}
"#
    )
}

const TINY_VARIED: &[&str] = &[
    "mu_seat",
    "occupant_mass_kg",
    "footrest_angle_deg",
    "rear_brakes",
    "obstacle",
];

fn run_tiny(sb: &Sandbox, study: &str, out: &str, extra: &[&str]) -> Vec<u8> {
    let file = sb.write(&format!("{out}.toml"), study);
    sb.cmd()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(sb.path(out))
        .args(extra)
        .assert()
        .success()
        .stdout(predicate::str::is_empty());
    std::fs::read(sb.path(out).join("scenarios.csv")).unwrap()
}

#[test]
fn params_lists_every_registry_name() {
    let sb = Sandbox::new();
    let out = sb
        .cmd()
        .arg("params")
        .assert()
        .success()
        .get_output()
        .clone();
    let text = String::from_utf8(out.stdout).unwrap();
    for spec in params::crash_param_specs() {
        assert!(
            text.lines()
                .any(|l| l.split_whitespace().next() == Some(spec.name)),
            "`{}` missing from `chairsim params`",
            spec.name
        );
    }

    let out = sb
        .cmd()
        .args(["params", "--json"])
        .assert()
        .success()
        .get_output()
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    let expected: Vec<&str> = params::crash_param_specs().map(|s| s.name).collect();
    assert_eq!(names, expected);

    // The ride model's registry lists every ride parameter.
    let out = sb
        .cmd()
        .args(["params", "--model", "ride", "--json"])
        .assert()
        .success();
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    let expected: Vec<&str> = chairsim::models::ride::ride_param_specs()
        .map(|s| s.name)
        .collect();
    assert_eq!(names, expected);
    assert!(names.contains(&"speed_mps") && names.contains(&"profile_file"));
}

#[test]
fn tiny_study_writes_scenarios_and_summary() {
    let sb = Sandbox::new();
    let csv = run_tiny(&sb, &tiny_study(64, 1), "out", &[]);
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let mut header = vec!["index"];
    header.extend_from_slice(TINY_VARIED);
    header.extend(CRASH_OUTPUTS.iter().map(|o| o.name));
    assert_eq!(lines.next().unwrap(), header.join(","));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 64);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (i, row) in rows.iter().enumerate() {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f.len(), header.len(), "row {i}: {row}");
        assert_eq!(f[0], i.to_string());
        let mu: f64 = f[col("mu_seat")].parse().unwrap();
        assert!((0.3..=0.6).contains(&mu), "{mu}");
        assert!(matches!(f[col("rear_brakes")], "true" | "false"));
        assert!(matches!(f[col("obstacle")], "table" | "bulkhead"));
        assert!(matches!(f[col("contact")], "true" | "false"));
        assert!(matches!(f[col("status")], "ok" | "nonfinite" | "unstable"));
        f[col("head_excursion_m")].parse::<f64>().unwrap();
    }

    let summary: serde_json::Value =
        serde_json::from_str(&sb.read("out/summary.json")).expect("summary.json parses");
    assert_eq!(summary["study"], "tiny");
    assert_eq!(summary["samples"], 64);
    assert_eq!(summary["seed"], 1);
    assert_eq!(summary["sampler"], "sobol");
    assert_eq!(summary["manifest"]["backend"], "cpu");
    assert_eq!(summary["manifest"]["precision"], "f64");
    assert_eq!(summary["manifest"]["scenario_steps"], 64 * 300);
    assert_eq!(summary["summary"]["n_scenarios"], 64);
    assert!(
        summary["summary"]["head_excursion_m"]["p95"].is_number()
            || summary["summary"]["n_ok"] == 0
    );
    // scenarios.csv, summary.json and report.html (src/report.rs).
    assert_eq!(files_in(&sb.path("out")).len(), 3);
}

#[test]
fn same_seed_same_bytes_different_seed_different() {
    let sb = Sandbox::new();
    let a = run_tiny(&sb, &tiny_study(64, 5), "a", &[]);
    let b = run_tiny(&sb, &tiny_study(64, 5), "b", &[]);
    assert!(a == b, "same seed gave different scenarios.csv");
    let c = run_tiny(&sb, &tiny_study(64, 6), "c", &[]);
    assert!(a != c, "different seeds gave the same scenarios.csv");
    // --seed overrides the study's seed.
    let d = run_tiny(&sb, &tiny_study(64, 5), "d", &["--seed", "6"]);
    assert!(c == d, "--seed 6 differs from seed = 6");
}

#[test]
fn thread_count_does_not_change_results() {
    let sb = Sandbox::new();
    let one = run_tiny(&sb, &tiny_study(64, 3), "one", &["--threads", "1"]);
    let two = run_tiny(&sb, &tiny_study(64, 3), "two", &["--threads", "2"]);
    assert!(one == two, "--threads 1 and --threads 2 differ");
    let s1: serde_json::Value = serde_json::from_str(&sb.read("one/summary.json")).unwrap();
    let s2: serde_json::Value = serde_json::from_str(&sb.read("two/summary.json")).unwrap();
    assert_eq!(s1["summary"], s2["summary"]);
}

#[test]
fn outputs_select_csv_columns_and_summary_entries() {
    let sb = Sandbox::new();
    let study = tiny_study(8, 0).replace(
        "seed = 0\n",
        "seed = 0\noutputs = [\"contact\", \"head_excursion_m\", \"contact_part\"]\n",
    );
    let csv = String::from_utf8(run_tiny(&sb, &study, "sel", &[])).unwrap();
    let mut header = vec!["index"];
    header.extend_from_slice(TINY_VARIED);
    header.extend(["contact", "head_excursion_m", "contact_part"]);
    assert_eq!(csv.lines().next().unwrap(), header.join(","));
    let s: serde_json::Value = serde_json::from_str(&sb.read("sel/summary.json")).unwrap();
    let summary = s["summary"].as_object().unwrap();
    assert!(summary.contains_key("head_excursion_m"));
    assert!(summary.contains_key("contact_part_counts"));
    assert!(summary.contains_key("status_counts"));
    assert!(!summary.contains_key("hic15"));
    assert_eq!(s["outputs"].as_array().unwrap().len(), 3);
}

#[test]
fn samples_override_and_f32() {
    let sb = Sandbox::new();
    let csv = run_tiny(
        &sb,
        &tiny_study(64, 3),
        "o",
        &["--samples", "10", "--precision", "f32", "--backend", "cpu"],
    );
    assert_eq!(String::from_utf8(csv).unwrap().lines().count(), 11);
    let s: serde_json::Value = serde_json::from_str(&sb.read("o/summary.json")).unwrap();
    assert_eq!(s["manifest"]["precision"], "f32");
    assert_eq!(s["samples"], 10);
}

#[test]
fn default_out_dir_is_results_study_name() {
    let sb = Sandbox::new();
    let file = sb.write("s.toml", &tiny_study(8, 0));
    sb.cmd().arg("run").arg(&file).assert().success();
    assert_eq!(sb.read("results/tiny/scenarios.csv").lines().count(), 9);
}

/// A bad input: the study text, extra files, and what the message must say.
struct Bad {
    what: &'static str,
    study: String,
    files: &'static [(&'static str, &'static str)],
    expect: &'static [&'static str],
}

fn with_fixed(extra: &str) -> String {
    tiny_study(8, 0).replace("[fixed]\n", &format!("[fixed]\n{extra}\n"))
}

fn with_vary(extra: &str) -> String {
    tiny_study(8, 0).replace("[vary]\n", &format!("[vary]\n{extra}\n"))
}

/// The tiny study with one of its own lines replaced (a parameter it already
/// sets cannot be added again: TOML rejects duplicate keys).
fn with_line(starts: &str, replacement: &str) -> String {
    let study = tiny_study(8, 0);
    let line = study
        .lines()
        .find(|l| l.starts_with(starts))
        .unwrap_or_else(|| panic!("no line starting `{starts}`"));
    study.replace(line, replacement)
}

/// A file's permission bits, and those a plain `File::create` gets here
/// (0666 less the umask).
#[cfg(unix)]
fn mode_and_plain_mode(path: &Path) -> (u32, u32) {
    use std::os::unix::fs::PermissionsExt;
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain");
    std::fs::File::create(&plain).unwrap();
    (mode(path), mode(&plain))
}

#[test]
fn bad_inputs_exit_2_name_file_and_field_and_leave_nothing() {
    let cases = [
        Bad {
            what: "misspelt fixed parameter",
            study: with_fixed("mu_set = 0.3"),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.mu_set`",
                "did you mean `mu_seat`?",
            ],
        },
        Bad {
            what: "out-of-range value",
            study: with_fixed("wheelbase_m = 3"),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.wheelbase_m`",
                "out of range",
                "0.25 to 0.9",
            ],
        },
        Bad {
            what: "wrong type",
            study: with_fixed("pulse_duration_ms = \"long\""),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.pulse_duration_ms`",
                "expected a number",
                "1 to 2000",
            ],
        },
        Bad {
            what: "wrong type for a bool",
            study: with_fixed("shoulder_belt = \"yes\""),
            files: &[],
            expect: &["bad.toml", "field `fixed.shoulder_belt`", "true or false"],
        },
        Bad {
            what: "bad choice label",
            study: with_fixed("facing = \"backward\""),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.facing`",
                "\"forward\", \"rearward\"",
            ],
        },
        Bad {
            what: "unknown distribution",
            study: with_vary("tilt_deg = { dist = \"gaussian\", mean = 10, sd = 2 }"),
            files: &[],
            expect: &[
                "bad.toml",
                "field `vary.tilt_deg.dist`",
                "\"uniform\"",
                "\"truncnormal\"",
            ],
        },
        Bad {
            what: "normal with much mass outside a bounded parameter",
            study: with_vary("tilt_deg = { dist = \"normal\", mean = 10, sd = 8 }"),
            files: &[],
            expect: &[
                "bad.toml",
                "field `vary.tilt_deg`",
                "normal puts 0.106 of its mass outside",
                "0 to 50 deg",
                "truncnormal",
            ],
        },
        Bad {
            what: "wide normal occupant mass",
            study: with_line(
                "occupant_mass_kg",
                "occupant_mass_kg = { dist = \"normal\", mean = 78, sd = 60 }",
            ),
            files: &[],
            expect: &[
                "bad.toml",
                "field `vary.occupant_mass_kg`",
                "30 to 200 kg",
                "more than the 0.001 accepted",
                "{ dist = \"truncnormal\", mean = 78, sd = 60, min = 30, max = 200 }",
            ],
        },
        Bad {
            what: "wide lognormal wheelchair mass",
            study: with_vary(
                "wheelchair_mass_kg = { dist = \"lognormal\", mu_ln = 2.8, sigma_ln = 1.5 }",
            ),
            files: &[],
            expect: &[
                "bad.toml",
                "field `vary.wheelchair_mass_kg`",
                "lognormal puts",
                "4 to 250 kg",
            ],
        },
        Bad {
            what: "dt_ms that does not divide the 0.5 ms bin",
            study: with_fixed("dt_ms = 0.3"),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.dt_ms`",
                "0.5 ms head-injury bin",
                "0.5, 0.25, 0.125, 0.1, 0.05",
            ],
        },
        Bad {
            what: "varied dt_ms",
            study: with_vary("dt_ms = { dist = \"uniform\", min = 0.05, max = 0.1 }"),
            files: &[],
            expect: &["bad.toml", "field `vary.dt_ms`", "numerical setting"],
        },
        Bad {
            what: "a velocity change without a peak",
            study: with_line("pulse_peak_g", "pulse_peak_g = 0\npulse_delta_v_mps = 3"),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.pulse_peak_g`",
                "pulse_delta_v_mps = 3 m/s",
            ],
        },
        Bad {
            what: "an output removed in issue 11",
            study: tiny_study(8, 0).replace("seed = 0\n", "seed = 0\noutputs = [\"tipped\"]\n"),
            files: &[],
            expect: &[
                "bad.toml",
                "field `study.outputs[0]`",
                "`tipped_over`",
                "`wheelie`",
            ],
        },
        Bad {
            what: "a parameter removed in issue 11",
            study: tiny_study(8, 0).replace(
                "lap_belt = false\n",
                "lap_belt = false\nbelt_stiffness_n_per_m = 8e4\n",
            ),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.belt_stiffness_n_per_m`",
                "`lap_belt_stiffness_n_per_m`",
                "`shoulder_belt_stiffness_n_per_m`",
            ],
        },
        Bad {
            what: "a ride parameter renamed in issue 13",
            study: "[study]\nname = \"r\"\nmodel = \"ride\"\nsamples = 2\n\n[fixed]\nrear_wheel_radius_m = 0.2\n"
                .to_string(),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.rear_wheel_radius_m`",
                "renamed `drive_wheel_radius_m`",
                "`drive_position`",
            ],
        },
        Bad {
            what: "bad sampler name",
            study: tiny_study(8, 0).replace("\"sobol\"", "\"sobel\""),
            files: &[],
            expect: &[
                "bad.toml",
                "field `study.sampler`",
                "\"random\", \"lhs\", \"sobol\"",
                "did you mean `sobol`?",
            ],
        },
        Bad {
            what: "missing pulse file",
            study: with_fixed("pulse_shape = \"file\"\npulse_file = \"missing.csv\""),
            files: &[],
            expect: &[
                "bad.toml",
                "field `fixed.pulse_file`",
                "missing.csv",
                "not found",
            ],
        },
        Bad {
            what: "malformed pulse CSV",
            study: with_fixed("pulse_shape = \"file\"\npulse_file = \"pulse.csv\""),
            files: &[("pulse.csv", "time_s,decel_g\n0,0\n0.05,five\n0.1,0\n")],
            expect: &["pulse.csv", "field `decel_g`", "line 3, column 2", "five"],
        },
        Bad {
            what: "pulse CSV not increasing",
            study: with_fixed("pulse_shape = \"file\"\npulse_file = \"pulse.csv\""),
            files: &[("pulse.csv", "time_s,decel_g\n0,0\n0.05,5\n0.05,0\n")],
            expect: &["pulse.csv", "field `time_s`", "line 4", "increase"],
        },
        Bad {
            what: "unknown output name",
            study: tiny_study(8, 0).replace(
                "seed = 0\n",
                "seed = 0\noutputs = [\"head_excursion_m\", \"hic_15\"]\n",
            ),
            files: &[],
            expect: &[
                "bad.toml",
                "field `study.outputs[1]`",
                "did you mean `hic15`?",
            ],
        },
        Bad {
            what: "parameter both fixed and varied",
            study: with_fixed("mu_seat = 0.4"),
            files: &[],
            expect: &["bad.toml", "field `vary.mu_seat`", "both"],
        },
        Bad {
            what: "unknown section",
            study: format!("{}\n[vari]\nx = 1\n", tiny_study(8, 0)),
            files: &[],
            expect: &["bad.toml", "field `vari`", "did you mean `vary`?"],
        },
        Bad {
            what: "TOML syntax error",
            study: "[study\nname = 1".to_string(),
            files: &[],
            expect: &["bad.toml"],
        },
    ];
    for case in cases {
        let sb = Sandbox::new();
        let file = sb.write("bad.toml", &case.study);
        for (name, text) in case.files {
            sb.write(name, text);
        }
        let out = sb.path("out");
        let assert = sb
            .cmd()
            .arg("run")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2)
            .stdout(predicate::str::is_empty());
        let stderr = String::from_utf8_lossy(&assert.get_output().stderr).into_owned();
        for e in case.expect {
            assert!(
                stderr.contains(e),
                "{}: expected `{e}` in the message, got:\n{stderr}",
                case.what
            );
        }
        assert!(
            files_in(&out).is_empty(),
            "{}: files left in --out: {:?}",
            case.what,
            files_in(&out)
        );
    }
}

#[test]
fn bad_command_line_values_exit_2() {
    let sb = Sandbox::new();
    let file = sb.write("s.toml", &tiny_study(8, 0));
    sb.cmd()
        .arg("run")
        .arg(&file)
        .args(["--backend", "gpu", "--out"])
        .arg(sb.path("out"))
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "the GPU engine computes in f32: add --precision f32",
        ));
    assert!(files_in(&sb.path("out")).is_empty());
    sb.cmd()
        .args(["simulate", "--set", "mu_set=0.3"])
        .assert()
        .code(2)
        .stdout(predicate::str::is_empty())
        .stderr(
            predicate::str::contains("--set: field `mu_set`")
                .and(predicate::str::contains("did you mean `mu_seat`?")),
        );
    sb.cmd()
        .args(["simulate", "--set", "obstacle=wall"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("\"bulkhead\""));
    sb.cmd()
        .args(["simulate", "--set", "mu_seat=7"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("0 to 2"));
    sb.cmd()
        .args(["simulate", "--set", "dt_ms=0.3"])
        .assert()
        .code(2)
        .stdout(predicate::str::is_empty())
        .stderr(
            predicate::str::contains("--set: field `dt_ms`")
                .and(predicate::str::contains("0.5, 0.25, 0.125, 0.1, 0.05")),
        );
    sb.cmd()
        .args([
            "simulate",
            "--set",
            "dt_ms=0.05",
            "--set",
            "sim_duration_ms=5",
        ])
        .assert()
        .success();
    sb.cmd()
        .args([
            "simulate",
            "--set",
            "pulse_peak_g=0",
            "--set",
            "pulse_delta_v_mps=3",
        ])
        .assert()
        .code(2)
        .stderr(
            predicate::str::contains("--set: field `pulse_peak_g`")
                .and(predicate::str::contains("pulse_delta_v_mps")),
        );
    sb.cmd()
        .arg("run")
        .arg(sb.path("no-such.toml"))
        .assert()
        // Missing input is bad input, as the README says (was 1).
        .code(2)
        .stderr(predicate::str::contains("no-such.toml"));
    sb.cmd()
        .args(["run", "--samples", "0", "x.toml"])
        .assert()
        .code(2);
}

#[test]
fn simulate_prints_every_output_as_json() {
    let sb = Sandbox::new();
    let out = sb
        .cmd()
        .args([
            "simulate",
            "--set",
            "mu_seat=0.3",
            "--set",
            "obstacle=bulkhead",
            "--set",
            "rear_brakes=false",
            "--set",
            "sim_duration_ms=20",
            "--set",
            "settle_ms=10",
        ])
        .assert()
        .success()
        .get_output()
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    let obj = v.as_object().unwrap();
    assert_eq!(obj.len(), CRASH_OUTPUTS.len());
    for spec in CRASH_OUTPUTS {
        let x = &obj[spec.name];
        match spec.kind {
            OutputKind::Bool => assert!(x.is_boolean(), "{}: {x}", spec.name),
            OutputKind::Label(_) => assert!(x.is_string(), "{}: {x}", spec.name),
            OutputKind::Real => {
                assert!(x.is_number() || x.is_null(), "{}: {x}", spec.name)
            }
        }
    }
}

#[test]
fn simulate_with_a_study_uses_its_fixed_values() {
    let sb = Sandbox::new();
    let file = sb.write("s.toml", &tiny_study(8, 0));
    let out = sb
        .cmd()
        .arg("simulate")
        .arg(&file)
        .args(["--set", "occupant_mass_kg=80"])
        .assert()
        .success()
        .get_output()
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["status"].is_string());
}

#[test]
fn simulate_trace_and_plot() {
    let sb = Sandbox::new();
    sb.cmd()
        .args([
            "simulate",
            "--set",
            "sim_duration_ms=20",
            "--set",
            "settle_ms=10",
            "--trace",
            "trace.csv",
            "--plot",
            "trace.svg",
        ])
        .assert()
        .success();
    let trace = sb.read("trace.csv");
    let mut lines = trace.lines();
    assert_eq!(lines.next().unwrap(), TRACE_COLUMNS.join(","));
    let rows: Vec<&str> = lines.collect();
    assert!(!rows.is_empty(), "trace has no rows");
    for row in &rows {
        assert_eq!(row.split(',').count(), TRACE_COLUMNS.len());
    }
    // Time on the step grid, printed cleanly (the running sum of steps
    // printed as 0.00009999999998328743 before): 0.0001, 0.0002, ...
    let times: Vec<&str> = rows.iter().map(|r| r.split(',').next().unwrap()).collect();
    assert_eq!(&times[..3], ["0.0001", "0.0002", "0.0003"]);
    for t in &times {
        let decimals = t.split_once('.').map_or(0, |(_, d)| d.len());
        assert!(decimals <= 4, "time {t} off the 0.1 ms grid as printed");
    }
    assert!(sb.read("trace.svg").contains("<svg"));
    #[cfg(unix)]
    for name in ["trace.csv", "trace.svg"] {
        let (mode, plain) = mode_and_plain_mode(&sb.path(name));
        assert_eq!(
            mode, plain,
            "{name}: mode {mode:o}, a plain file gets {plain:o}"
        );
    }
    // Only the two requested files and the XDG dir: no temporaries.
    let mut names = files_in(sb.root());
    names.sort();
    assert_eq!(names, ["trace.csv", "trace.svg", "xdg"]);
}

#[test]
fn bench_reports_json() {
    let sb = Sandbox::new();
    let out = sb
        .cmd()
        .args(["bench", "--json", "--scenarios", "2", "--repeat", "1"])
        .assert()
        .success()
        .get_output()
        .clone();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("bench JSON");
    assert_eq!(v["study"], "rail-reference");
    let runs = v["runs"].as_array().unwrap();
    // Single thread, all threads, and the one-at-a-time baseline.
    assert_eq!(runs.len(), 3);
    assert_eq!(runs[0]["threads"], 1);
    assert_eq!(runs[2]["config"], "one at a time");
    assert!(v["speedup_lanes_vs_one_at_a_time"].is_number());
    assert!(runs[1]["scenarios_per_s"]["median"].as_f64().unwrap() > 0.0);
    assert!(v["machine"]["cores"].as_u64().unwrap() >= 1);
    assert!(v["speedup_all_vs_single"].is_number());
    // Counted model flops per step, and GFLOP/s against the f32 peak.
    let per_step = v["flops"]["flops_per_step"].as_f64().unwrap();
    assert!((1e3..1e5).contains(&per_step), "{per_step}");
    assert_eq!(v["flops"]["scenarios_counted"], 2);
    let gflops = runs[0]["gflops"]["median"].as_f64().unwrap();
    assert!(gflops > 0.0);
    if let Some(peak) = v["peak"]["gflops"].as_f64() {
        let frac = runs[0]["fraction_of_f32_peak"].as_f64().unwrap();
        assert!(
            (frac - gflops / peak).abs() < 1e-9 * frac.max(1.0),
            "{frac}"
        );
    }
}

/// docs/brief.md §4's examples of the unbounded distributions, on the tiny study.
fn model_md_unbounded_study() -> String {
    with_line(
        "occupant_mass_kg",
        "occupant_mass_kg = { dist = \"normal\", mean = 78, sd = 12 }\n\
         wheelchair_mass_kg = { dist = \"lognormal\", mu_ln = 2.8, sigma_ln = 0.3 }",
    )
}

#[test]
fn model_md_unbounded_examples_load_and_run() {
    let sb = Sandbox::new();
    sb.write("m.toml", &model_md_unbounded_study());
    let warnings = [
        "warning: m.toml: occupant_mass_kg: normal puts 3.2e-5 of its mass outside 30 to 200 kg; samples there are clamped\n",
        "warning: m.toml: wheelchair_mass_kg: lognormal puts 1.2e-6 of its mass outside 4 to 250 kg; samples there are clamped\n",
    ];
    let out = sb
        .cmd()
        .args(["run", "m.toml", "--out", "out"])
        .assert()
        .success()
        .get_output()
        .clone();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.starts_with(&warnings.concat()), "{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&sb.read("out/summary.json")).unwrap();
    let varied = summary["varied"].as_array().unwrap();
    let entry = |name: &str| {
        varied
            .iter()
            .find(|v| v["name"] == name)
            .unwrap_or_else(|| panic!("{name} not in varied"))
    };
    let p = entry("occupant_mass_kg")["clamp_probability"]
        .as_f64()
        .unwrap();
    assert!((p - 3.1671e-5).abs() < 1e-9, "{p}");
    let p = entry("wheelchair_mass_kg")["clamp_probability"]
        .as_f64()
        .unwrap();
    assert!(p > 1.2e-6 && p < 1.25e-6, "{p}");
    assert_eq!(entry("mu_seat")["clamp_probability"], 0.0);
    for v in varied {
        assert_eq!(v["clamped_scenarios"], 0, "{v}");
    }
    assert_eq!(entry("occupant_mass_kg")["distribution"]["dist"], "normal");
    let csv = sb.read("out/scenarios.csv");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for row in csv.lines().skip(1) {
        let f: Vec<&str> = row.split(',').collect();
        let mass: f64 = f[col("occupant_mass_kg")].parse().unwrap();
        let chair: f64 = f[col("wheelchair_mass_kg")].parse().unwrap();
        assert!((30.0..=200.0).contains(&mass) && (4.0..=250.0).contains(&chair));
    }
    #[cfg(unix)]
    for name in ["out/scenarios.csv", "out/summary.json"] {
        let (mode, plain) = mode_and_plain_mode(&sb.path(name));
        assert_eq!(
            mode, plain,
            "{name}: mode {mode:o}, a plain file gets {plain:o}"
        );
    }

    // simulate loads the same study, with the same warnings.
    let out = sb
        .cmd()
        .args(["simulate", "m.toml"])
        .assert()
        .success()
        .get_output()
        .clone();
    assert_eq!(String::from_utf8(out.stderr).unwrap(), warnings.concat());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["status"].is_string());
}

#[test]
fn clamped_scenarios_are_counted_whatever_the_threads() {
    // Φ(−3.125) = 8.9e-4 of this normal lies below 30 kg: 3.6 of 4096
    // scenarios, 3 or 4 once Sobol' stratifies them.
    let study = with_line(
        "occupant_mass_kg",
        "occupant_mass_kg = { dist = \"normal\", mean = 40, sd = 3.2 }",
    )
    .replace("samples = 8\n", "samples = 4096\n")
    .replace(
        "sim_duration_ms = 20\nsettle_ms = 10\n",
        "sim_duration_ms = 1\nsettle_ms = 0\n",
    );
    let sb = Sandbox::new();
    let mut counts = Vec::new();
    for threads in ["1", "3"] {
        let file = sb.write("c.toml", &study);
        let out = sb
            .cmd()
            .arg("run")
            .arg(&file)
            .args(["--out", threads, "--threads", threads])
            .assert()
            .success()
            .get_output()
            .clone();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert!(
            stderr.contains("normal puts 8.9e-4 of its mass outside 30 to 200 kg"),
            "{stderr}"
        );
        let s: serde_json::Value =
            serde_json::from_str(&sb.read(&format!("{threads}/summary.json"))).unwrap();
        let entry = s["varied"]
            .as_array()
            .unwrap()
            .iter()
            .find(|v| v["name"] == "occupant_mass_kg")
            .unwrap()
            .clone();
        let n = entry["clamped_scenarios"].as_u64().unwrap();
        // The count is that of the rows at the bound.
        let csv = sb.read(&format!("{threads}/scenarios.csv"));
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let col = header
            .iter()
            .position(|h| *h == "occupant_mass_kg")
            .unwrap();
        let at_bound = csv
            .lines()
            .skip(1)
            .filter(|r| r.split(',').nth(col) == Some("30"))
            .count() as u64;
        assert_eq!(n, at_bound);
        assert!((3..=4).contains(&n), "{n}");
        assert!(
            stderr.contains(&format!(
                "scenarios clamped into the valid range: occupant_mass_kg {n}\n"
            )),
            "{stderr}"
        );
        counts.push(s["varied"].clone());
    }
    assert_eq!(counts[0], counts[1]);
}

#[test]
fn an_obstacle_law_without_an_obstacle_is_a_warning() {
    let sb = Sandbox::new();
    sb.write(
        "law.csv",
        "deflection_m,force_n\n0,0\n0.01,2000\n0.05,20000\n",
    );
    let study = with_line("obstacle", "").replace(
        "[fixed]\n",
        "[fixed]\nobstacle = \"none\"\nobstacle_law_file = \"law.csv\"\n",
    );
    let file = sb.write("w.toml", &study);
    sb.cmd()
        .arg("run")
        .arg(&file)
        .args(["--out", "out"])
        .assert()
        .success()
        .stderr(predicate::str::contains(format!(
            "warning: {}: obstacle_law_file: not used, since obstacle = \"none\"",
            file.display()
        )));
    sb.cmd()
        .args([
            "simulate",
            "--set",
            "obstacle=none",
            "--set",
            "obstacle_law_file=law.csv",
            "--set",
            "sim_duration_ms=5",
        ])
        .assert()
        .success()
        .stderr(predicate::str::contains(
            "warning: --set: obstacle_law_file: not used",
        ));
    // With an obstacle to strike, no warning.
    sb.cmd()
        .args([
            "simulate",
            "--set",
            "obstacle=table",
            "--set",
            "obstacle_law_file=law.csv",
            "--set",
            "sim_duration_ms=5",
        ])
        .assert()
        .success()
        .stderr(predicate::str::is_empty());
}

#[test]
fn outputs_lists_every_output_with_unit_kind_and_meaning() {
    // Issue 15 item 6: the outputs as `params` lists the inputs.
    for (model, registry) in [
        ("crash", chairsim::models::crash::CRASH_OUTPUTS),
        ("ride", chairsim::models::ride::RIDE_OUTPUTS),
    ] {
        let sb = Sandbox::new();
        // `stdout` of the command, which must succeed.
        let stdout = |args: &[&str]| {
            let out = sb.cmd().args(args).assert().success();
            out.get_output().stdout.clone()
        };
        let list: serde_json::Value =
            serde_json::from_slice(&stdout(&["outputs", "--model", model, "--json"])).unwrap();
        let list = list.as_array().unwrap();
        assert_eq!(list.len(), registry.len(), "{model}");
        for (o, spec) in list.iter().zip(registry) {
            assert_eq!(o["name"], spec.name);
            assert_eq!(o["unit"], spec.unit);
            assert!(!o["doc"].as_str().unwrap().is_empty());
            assert!(["real", "bool", "label"].contains(&o["kind"].as_str().unwrap()));
        }
        let text = String::from_utf8(stdout(&["outputs", "--model", model])).unwrap();
        assert!(text.starts_with("name"), "{text}");
        assert_eq!(text.lines().count(), registry.len() + 1, "{model}");
    }
}
