//! `chairsim run STUDY --design FILE.csv`: a design the user brings, one
//! scenario per row in the design's order, on either engine; bad designs
//! exit 2 naming the file, row and column, and write nothing.

use crate::harness::cli::{Sandbox, files_in};
use crate::harness::gpu::shared_gpu;

/// A short crash study with nothing varied.
const STUDY: &str =
    "[study]\nsamples = 4\n[fixed]\npulse_duration_ms = 60\nsim_duration_ms = 80\nsettle_ms = 10\n";

/// Four rows: friction, peak and pulse shape (a label and an index).
const DESIGN: &str =
    "mu_seat,pulse_peak_g,pulse_shape\n0.3,4,half_sine\n0.6,9,1\n0.45,6.5,triangle\n0.2,3,0\n";

/// The design's pulse shapes by label.
const SHAPES: [&str; 4] = ["half_sine", "triangle", "triangle", "half_sine"];

/// The rows of `scenarios.csv` as maps from column to cell.
fn rows(csv: &str) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, c)| (h.to_string(), c.to_string()))
                .collect()
        })
        .collect()
}

fn run_design(sb: &Sandbox, design: &str, out: &str, extra: &[&str]) -> std::process::Output {
    let study = sb.write("s.toml", STUDY);
    let d = sb.write(&format!("{out}.csv"), design);
    sb.command()
        .arg("run")
        .arg(&study)
        .arg("--design")
        .arg(&d)
        .arg("--out")
        .arg(sb.path(out))
        .args(extra)
        .output()
        .unwrap()
}

/// Each row of the results is its design row's scenario, as `simulate
/// --set` runs it alone, in the design's order (reversing the design
/// reverses the rows); the inputs are echoed and summary.json names the
/// design.
#[test]
fn a_design_runs_row_by_row_in_its_order() {
    let sb = Sandbox::new();
    let out = run_design(
        &sb,
        DESIGN,
        "d",
        &["--precision", "f64", "--backend", "cpu"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let got = rows(&sb.read("d/scenarios.csv"));
    assert_eq!(got.len(), 4);
    let design: Vec<Vec<&str>> = DESIGN
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    for (i, (row, d)) in got.iter().zip(&design).enumerate() {
        assert_eq!(row["index"], i.to_string());
        assert_eq!(
            row["mu_seat"].parse::<f64>().unwrap(),
            d[0].parse::<f64>().unwrap()
        );
        assert_eq!(
            row["pulse_peak_g"].parse::<f64>().unwrap(),
            d[1].parse::<f64>().unwrap()
        );
        let alone = sb
            .command()
            .arg("simulate")
            .arg(sb.path("s.toml"))
            .args(["--set", &format!("mu_seat={}", d[0])])
            .args(["--set", &format!("pulse_peak_g={}", d[1])])
            .args(["--set", &format!("pulse_shape={}", SHAPES[i])])
            .output()
            .unwrap();
        assert!(alone.status.success());
        let alone: serde_json::Value = serde_json::from_slice(&alone.stdout).unwrap();
        let want = alone["head_excursion_m"].as_f64().unwrap();
        let have: f64 = row["head_excursion_m"].parse().unwrap();
        assert!(
            (have - want).abs() <= 1e-12 * want.abs().max(1.0),
            "row {i}: {have} vs {want}"
        );
    }
    // Reversed, the same scenarios in the reversed order.
    let mut lines: Vec<&str> = DESIGN.lines().collect();
    lines[1..].reverse();
    let reversed = lines.join("\n") + "\n";
    let out = run_design(
        &sb,
        &reversed,
        "r",
        &["--precision", "f64", "--backend", "cpu"],
    );
    assert!(out.status.success());
    let back = rows(&sb.read("r/scenarios.csv"));
    for (a, b) in got.iter().zip(back.iter().rev()) {
        assert_eq!(a["head_excursion_m"], b["head_excursion_m"]);
        assert_eq!(a["mu_seat"], b["mu_seat"]);
    }
    let summary: serde_json::Value = serde_json::from_str(&sb.read("d/summary.json")).unwrap();
    assert_eq!(summary["sampler"], "design");
    assert_eq!(summary["samples"], 4);
    assert_eq!(summary["design"]["rows"], 4);
    assert_eq!(
        summary["design"]["columns"],
        serde_json::json!(["mu_seat", "pulse_peak_g", "pulse_shape"])
    );
    assert_eq!(summary["design"]["sha256"].as_str().unwrap().len(), 64);
    for v in summary["varied"].as_array().unwrap() {
        assert_eq!(v["from_design"], true, "{v}");
    }
    // A finished design run ranks by the given-data estimators like any
    // other run (16 rows: the peak decides the excursion, the friction
    // barely).
    let mut big = String::from("mu_seat,pulse_peak_g\n");
    for i in 0..16 {
        big += &format!("{},{}\n", 0.3 + 0.02 * f64::from((i * 7) % 16), 3 + i / 2);
    }
    let out = run_design(&sb, &big, "big", &["--backend", "cpu"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = sb
        .command()
        .args(["rank"])
        .arg(sb.path("big"))
        .args(["--method", "src", "--output", "head_excursion_m"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ranking = sb.read("big/ranking-src.csv");
    let first = ranking.lines().nth(1).unwrap_or_default();
    assert!(first.contains("pulse_peak_g"), "{ranking}");
}

/// A bad design exits 2 with the file, the row or column and what is
/// allowed, and leaves no results directory.
#[test]
fn a_bad_design_exits_2_and_writes_nothing() {
    let sb = Sandbox::new();
    for (i, (design, what)) in [
        ("mu_seta,pulse_peak_g\n0.3,4\n", "did you mean `mu_seat`"),
        (
            "mu_seat,pulse_peak_g\n0.3,4\n0.4,900\n",
            "`pulse_peak_g at row 2 (line 3)`",
        ),
        ("mu_seat\n", "no rows"),
        (
            "mu_seat,pulse_shape\n0.3,zigzag\n",
            "unknown value \"zigzag\"",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let out_dir = format!("bad{i}");
        let out = run_design(&sb, design, &out_dir, &[]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{design:?}: {stderr}");
        assert!(stderr.contains(&format!("bad{i}.csv")), "{stderr}");
        assert!(stderr.contains(what), "{design:?}: {stderr}");
        assert!(files_in(&sb.path(&out_dir)).is_empty(), "{design:?}");
    }
    // A study that varies a parameter the design leaves out.
    let varying = sb.write(
        "v.toml",
        &format!("{STUDY}[vary]\nmu_backrest = {{ dist = \"uniform\", min = 0.2, max = 0.6 }}\n"),
    );
    let d = sb.write("ok.csv", DESIGN);
    let out = sb
        .command()
        .arg("run")
        .arg(&varying)
        .arg("--design")
        .arg(&d)
        .arg("--out")
        .arg(sb.path("v"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no column `mu_backrest`"), "{stderr}");
    // --samples decides nothing in a design run.
    let out = sb
        .command()
        .args(["run"])
        .arg(sb.path("s.toml"))
        .arg("--design")
        .arg(&d)
        .args(["--samples", "9"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--samples"));
}

/// On the GPU, the design's scenarios in its order, as the CPU engine at
/// f32 gives them but for last-digit rounding.
#[test]
fn a_design_runs_on_the_gpu_in_its_order() {
    if shared_gpu().is_none() {
        return;
    }
    let sb = Sandbox::new();
    let out = run_design(
        &sb,
        DESIGN,
        "g",
        &["--precision", "f32", "--backend", "gpu"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = run_design(
        &sb,
        DESIGN,
        "c",
        &["--precision", "f32", "--backend", "cpu"],
    );
    assert!(out.status.success());
    let (g, c) = (
        rows(&sb.read("g/scenarios.csv")),
        rows(&sb.read("c/scenarios.csv")),
    );
    assert_eq!(g.len(), 4);
    for (a, b) in g.iter().zip(&c) {
        assert_eq!(a["index"], b["index"]);
        assert_eq!(a["mu_seat"], b["mu_seat"]);
        let (x, y): (f64, f64) = (
            a["head_excursion_m"].parse().unwrap(),
            b["head_excursion_m"].parse().unwrap(),
        );
        assert!((x - y).abs() <= 1e-2 * y.abs().max(1.0), "{x} vs {y}");
    }
    let summary: serde_json::Value = serde_json::from_str(&sb.read("g/summary.json")).unwrap();
    assert_eq!(summary["manifest"]["backend"], "gpu");
}
