//! The ride model (Luo et al.) in studies: `model = "ride"` through the
//! engine, the CLI and the ranking designs.
//!
//! Roads are shortened (0.3 m run-in and run-out, 0.5 m/s) so a scenario is
//! about 3000 steps; what the tests hold is the plumbing (the engine runs
//! exactly the model, files and rankings name the ride outputs), the physics
//! itself is the `ride` module's.

use std::path::Path;

use chairsim::models::Ride;
use chairsim::models::ride::{self, RIDE_OUTPUTS, RIDE_TRACE_COLUMNS};
use chairsim::run::{self, Precision, RunOptions};
use chairsim::study::{ModelKind, Study};

use crate::harness::agreement::for_each_cell;
use crate::harness::cli::{Sandbox, root};
use crate::harness::gpu::shared_gpu;

/// A short ditch road with the factors of studies/pavement-ditch.toml.
fn short_ditch(samples: u64, sampler: &str) -> String {
    format!(
        r#"
[study]
name = "short-ditch"
model = "ride"
samples = {samples}
sampler = "{sampler}"
seed = 11

[fixed]
profile = "ditch"
ditch_run_in_m = 0.3
ditch_run_out_m = 1.0

[vary]
speed_mps = {{ dist = "uniform", min = 0.3, max = 0.7 }}
ditch_width_m = {{ dist = "uniform", min = 0.06, max = 0.14 }}
cushion_stiffness_n_per_m = {{ dist = "uniform", min = 1e4, max = 3e4 }}
obstacle_side = {{ dist = "choice", values = ["both", "left"] }}
"#
    )
}

fn run(study: &Study, dir: &Path, threads: usize, precision: Precision) -> run::RunResult {
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        threads: Some(threads),
        precision,
        ..Default::default()
    };
    run::run_study(study, &opts, &|_| {}).unwrap()
}

/// Every output of every scenario is what `ride::simulate` gives for the
/// scenario's parameters, bit for bit (CSV numbers are the shortest text
/// that reads back exactly), whatever the thread count.
#[test]
fn the_engine_runs_the_ride_model_scenario_by_scenario() {
    let study =
        Study::from_toml_str(&short_ditch(40, "sobol"), "s.toml", Path::new("."), "s").unwrap();
    assert_eq!(study.model, ModelKind::Ride);
    let (a, b) = (Sandbox::new(), Sandbox::new());
    let ra = run(&study, a.root(), 1, Precision::F64);
    let rb = run(&study, b.root(), 2, Precision::F64);
    let csv = std::fs::read_to_string(&ra.scenarios_csv).unwrap();
    assert_eq!(csv, std::fs::read_to_string(&rb.scenarios_csv).unwrap());
    assert_eq!(ra.summary_json["summary"], rb.summary_json["summary"]);
    assert_eq!(ra.summary_json["model"], "ride");

    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let expected: Vec<&str> = ["index"]
        .into_iter()
        .chain(study.varied.iter().map(|v| v.name))
        .chain(RIDE_OUTPUTS.iter().map(|o| o.name))
        .collect();
    assert_eq!(header, expected);

    let points = study.point_set().unwrap();
    let mut u = vec![0.0; study.dims()];
    let mut steps = 0u64;
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        points.point(i as u64, &mut u);
        let (p, _) = study.scenario_at::<Ride>(&u);
        assert_eq!(cells[1], p.speed_mps.to_string());
        assert_eq!(
            cells[4],
            if p.obstacle_side == 0.0 {
                "both"
            } else {
                "left"
            }
        );
        let values = ride::simulate::<f64>(&p, study.tables::<Ride>()).values();
        for (k, (spec, v)) in RIDE_OUTPUTS.iter().zip(values).enumerate() {
            let text = cells[1 + study.dims() + k];
            let want = chairsim::run::output_json(spec, v);
            let got = match want {
                serde_json::Value::Number(_) => {
                    serde_json::Value::from(text.parse::<f64>().unwrap())
                }
                serde_json::Value::Bool(_) => serde_json::Value::Bool(text == "true"),
                _ => serde_json::Value::String(text.to_string()),
            };
            assert_eq!(got, want, "scenario {i}, {}", spec.name);
        }
        steps += ride::RideSetup::new(&p, study.tables::<Ride>()).steps as u64;
    }
    assert_eq!(ra.scenario_steps, steps);
    // A one-sided ditch rolls the chair, a full-width one does not.
    let summary = &ra.summary_json["summary"];
    assert_eq!(summary["status_counts"]["ok"], 40);
    assert!(summary["roll_max_deg"]["max"].as_f64().unwrap() > 0.05);
}

/// The f32 engine stays within single-precision noise of f64 on the
/// weighted accelerations.
#[test]
fn f32_runs_match_f64_runs() {
    let study =
        Study::from_toml_str(&short_ditch(16, "lhs"), "s.toml", Path::new("."), "s").unwrap();
    let (a, b) = (Sandbox::new(), Sandbox::new());
    let r64 = run(&study, a.root(), 2, Precision::F64);
    let r32 = run(&study, b.root(), 2, Precision::F32);
    let read = |p: &Path| -> Vec<Vec<String>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let (x, y) = (read(&r64.scenarios_csv), read(&r32.scenarios_csv));
    let col = 1
        + study.dims()
        + RIDE_OUTPUTS
            .iter()
            .position(|o| o.name == "head_av")
            .unwrap();
    let mut worst = 0.0f64;
    for (a, b) in x.iter().zip(&y) {
        let (a, b): (f64, f64) = (a[col].parse().unwrap(), b[col].parse().unwrap());
        worst = worst.max((a - b).abs() / a.abs().max(1e-3));
    }
    println!("head_av f32 vs f64: worst relative difference {worst:.2e}");
    assert!(worst < 1e-3, "{worst}");
}

#[test]
fn cli_runs_simulates_and_ranks_ride_studies() {
    let sb = Sandbox::new();
    let d = sb.root();
    std::fs::write(d.join("s.toml"), short_ditch(24, "sobol")).unwrap();
    let out = sb
        .cmd()
        .args(["run", "s.toml", "--out", "mc"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("head_av") && stderr.contains("P(lift_off)"),
        "{stderr}"
    );
    assert!(d.join("mc/scenarios.csv").is_file());
    // The report shows the ride model's event and classes, not the crash's.
    let report = std::fs::read_to_string(d.join("mc/report.html")).unwrap();
    assert!(report.contains("Wheel lift-off") && report.contains("Comfort class"));
    assert!(!report.contains("Contact, tipping"));

    // `rank` on a Monte Carlo ride run ranks head and chest a_v by default.
    let out = sb
        .cmd()
        .args(["rank", "mc", "--method", "prcc"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let ranking = std::fs::read_to_string(d.join("mc/ranking.csv")).unwrap();
    assert!(ranking.contains(",head_av,PRCC,") && ranking.contains(",chest_av,PRCC,"));

    // The nominal scenario with its time history.
    let out = sb
        .cmd()
        .args(["simulate", "s.toml", "--trace", "t.csv", "--plot", "t.svg"])
        .args(["--trace-every", "20"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let study = Study::from_toml_str(&short_ditch(24, "sobol"), "s", Path::new("."), "s").unwrap();
    let nominal = ride::simulate::<f64>(&study.nominal::<Ride>(), study.tables::<Ride>());
    assert_eq!(json["head_av"].as_f64().unwrap(), nominal.head_av);
    assert_eq!(json["status"], "ok");
    let trace = std::fs::read_to_string(d.join("t.csv")).unwrap();
    assert_eq!(trace.lines().next().unwrap(), RIDE_TRACE_COLUMNS.join(","));
    assert!(trace.lines().count() > 50);
    assert!(
        std::fs::read_to_string(d.join("t.svg"))
            .unwrap()
            .contains("<svg")
    );

    // Without a study: the ride defaults (Luo et al.'s ditch).
    let out = sb
        .cmd()
        .args(["simulate", "--model", "ride"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let defaults = ride::simulate::<f64>(&ride::RideParams::defaults(), &Default::default());
    assert_eq!(json["chest_av"].as_f64().unwrap(), defaults.chest_av);

    // A crash parameter in a ride study: exit 2, nothing written.
    let out = sb
        .cmd()
        .args(["simulate", "s.toml", "--set", "mu_seat=0.3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("params --model ride"));
}

/// A Saltelli design of the ride model: the ranking has every factor for
/// each default rank output, and on this road the ditch width (how far the
/// wheels drop) decides head a_v, far ahead of speed and the cushion.
#[test]
fn saltelli_ride_studies_rank_by_head_av() {
    let sb = Sandbox::new();
    let d = sb.root();
    let text = short_ditch(32, "saltelli").replace("seed = 11", "seed = 11\nreplicates = 4");
    std::fs::write(d.join("s.toml"), text).unwrap();
    let out = sb
        .cmd()
        .args(["run", "s.toml", "--out", "rk"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ranking = std::fs::read_to_string(d.join("rk/ranking.csv")).unwrap();
    let st = |factor: &str| -> f64 {
        ranking
            .lines()
            .find(|l| l.starts_with(&format!("{factor},head_av,ST,")))
            .unwrap_or_else(|| panic!("{factor} in\n{ranking}"))
            .split(',')
            .nth(3)
            .unwrap()
            .parse()
            .unwrap()
    };
    for output in ["head_av", "chest_av"] {
        assert_eq!(
            ranking
                .lines()
                .filter(|l| l.contains(&format!(",{output},ST,")))
                .count(),
            4,
            "{ranking}"
        );
    }
    // How far the wheels drop (the width) decides, then which side the
    // ditch is on; speed and the cushion follow far behind (the sprung
    // front-drive chair softens the impacts' growth with speed).
    let (speed, width, cushion, side) = (
        st("speed_mps"),
        st("ditch_width_m"),
        st("cushion_stiffness_n_per_m"),
        st("obstacle_side"),
    );
    assert!(width > 0.3 && side > 0.1 && width > 2.0 * side, "{ranking}");
    assert!(speed > 0.0 && speed.max(cushion) < width / 5.0, "{ranking}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("rk/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["model"], "ride");
    assert_eq!(summary["manifest"]["backend"], "cpu");
    assert!(
        std::fs::read_to_string(d.join("rk/report.html"))
            .unwrap()
            .contains("head_av")
    );
}

/// The reference pavement studies parse, vary what the issue lists and use
/// Luo et al.'s nominal obstacle at their medians.
#[test]
fn pavement_studies_are_valid() {
    let root = root().join("studies");
    for (file, obstacle, nominal_m) in [
        ("pavement-ditch.toml", "ditch_depth_m", 0.05),
        ("pavement-step.toml", "step_height_m", 0.04),
        ("pavement-ranking.toml", "ditch_depth_m", 0.05),
    ] {
        let study = Study::from_file(&root.join(file)).unwrap();
        assert_eq!(study.model, ModelKind::Ride, "{file}");
        let names: Vec<&str> = study.varied.iter().map(|v| v.name).collect();
        for n in [
            "speed_mps",
            obstacle,
            "drive_tyre_stiffness_n_per_m",
            "castor_tyre_stiffness_n_per_m",
            "cushion_stiffness_n_per_m",
            "drive_suspension_hz",
            "drive_suspension_damping_ratio",
            "occupant_mass_kg",
            "seat_x_m",
        ] {
            assert!(names.contains(&n), "{file} varies {n}");
        }
        // At its medians every study is the ride model's reference chair,
        // Luo et al.'s (docs/ride.md §8.6): the defaults, to round-off.
        let p = study.nominal::<Ride>();
        let d = ride::RideParams::<f64>::defaults();
        for spec in ride::RIDE_PARAMS {
            if [
                "profile",
                "obstacle_side",
                "step_length_m",
                "step_back_height_m",
            ]
            .contains(&spec.name)
            {
                continue;
            }
            let (a, b) = (p.get(spec.name).unwrap(), d.get(spec.name).unwrap());
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "{file}: {}",
                spec.name
            );
        }
        let p = study.nominal::<Ride>();
        assert!((p.speed_mps - 0.28).abs() < 1e-9, "{file}");
        assert!(
            (p.get(obstacle).unwrap() - nominal_m).abs() < 1e-9,
            "{file}"
        );
        // Luo et al. §4.1's 65 kg occupant.
        assert!((p.occupant_mass_kg - 65.0).abs() < 1e-9, "{file}");
    }
}

/// `--backend gpu` runs a ride study on the ride kernel (Mesa's lavapipe
/// in CI): the manifest names the adapter and every scenario agrees with
/// the CPU engine at f32 (the kernel's own agreement test is the
/// `ride_gpu` module's). Without an adapter the test skips, except where
/// `CI` is set.
#[test]
fn ride_studies_run_on_the_gpu() {
    if shared_gpu().is_none() {
        return;
    }
    let sb = Sandbox::new();
    let d = sb.root();
    std::fs::write(d.join("s.toml"), short_ditch(24, "sobol")).unwrap();
    for (backend, out) in [("gpu", "g"), ("cpu", "c")] {
        let o = sb
            .cmd()
            .args([
                "run",
                "s.toml",
                "--out",
                out,
                "--precision",
                "f32",
                "--backend",
                backend,
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("g/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["manifest"]["backend"], "gpu");
    assert!(summary["manifest"]["adapter"].is_string());
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("c/summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["manifest"]["scenario_steps"],
        c["manifest"]["scenario_steps"]
    );
    let (g, c) = (
        std::fs::read_to_string(d.join("g/scenarios.csv")).unwrap(),
        std::fs::read_to_string(d.join("c/scenarios.csv")).unwrap(),
    );
    assert_eq!(g.lines().next(), c.lines().next());
    assert_eq!(g.lines().count(), 25);
    let mut worst = 0.0f64;
    for_each_cell(&g, &c, |name, x, y| {
        // The weighted accelerations differ by up to ~1e-3 relative and
        // the annoyance rate a few 1e-3 (docs/ride.md §8.11); floors per
        // unit as the `ride_gpu` module's.
        let floor = match name {
            n if n.ends_with("_n") => 0.5,
            n if n.ends_with("_pct") => 0.05,
            n if n.ends_with("_deg") => 0.01,
            _ => 1e-3,
        };
        match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(u), Ok(v)) => {
                let excess = (u - v).abs() / (1e-3 * u.abs().max(v.abs()) + floor);
                worst = worst.max(excess);
                assert!(excess <= 1.0, "{name}: {x} vs {y}");
            }
            _ => assert_eq!(x, y, "{name}"),
        }
    });
    println!("ride GPU vs CPU f32: worst difference {worst:.3} of the tolerance");
}

/// `comfort total` on a simulated trace (the weightings applied to the
/// whole record at the trace's rate) gives the a_v the model weighted in
/// its step, and `comfort limits` the limits the run reports.
#[test]
fn comfort_total_and_limits_agree_with_the_ride_outputs() {
    let sb = Sandbox::new();
    let out = sb
        .cmd()
        .args(["simulate", "--model", "ride", "--trace", "t.csv"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let sim: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for site in ["head", "chest"] {
        let out = sb
            .cmd()
            .args(["comfort", "total", "t.csv"])
            .args(["--x", &format!("{site}_ax_mps2")])
            .args(["--y", &format!("{site}_ay_mps2")])
            .args(["--z", &format!("{site}_az_mps2")])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let (total, model) = (
            v["total_value"].as_f64().unwrap(),
            sim[format!("{site}_av")].as_f64().unwrap(),
        );
        println!("{site}: comfort total {total:.5}, model {model:.5}");
        assert!(
            (total - model).abs() <= 2e-3 * model,
            "{site}: {total} vs {model}"
        );
        assert_eq!(v["comfort_classes"][0], sim["comfort_class"]);
    }
    let out = sb.cmd().args(["comfort", "limits"]).output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for (limit, output) in [
        ("roll", "roll_limit_deg"),
        ("pitch_up", "pitch_limit_up_deg"),
        ("pitch_down", "pitch_limit_down_deg"),
        ("slip_up", "slip_angle_up_deg"),
        ("slip_down", "slip_angle_down_deg"),
    ] {
        let (a, b) = (
            v["limits_deg"][limit].as_f64().unwrap(),
            sim[output].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-9, "{limit}: {a} vs {b}");
    }
    // Moving the occupant forward lowers the forward-tip limit.
    let out = sb
        .cmd()
        .args(["comfort", "limits", "--set", "seat_x_m=0.55"])
        .output()
        .unwrap();
    let w: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(w["limits_deg"]["pitch_down"].as_f64() < v["limits_deg"]["pitch_down"].as_f64());
    // A missing column names the flag.
    let out = sb
        .cmd()
        .args([
            "comfort", "total", "t.csv", "--x", "nope", "--y", "a", "--z", "b",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--x"));
}
