//! Ranking runs end to end: a tiny Saltelli (and Morris) study through the
//! crash model, the ranking files, `chairsim rank` reproducing them, the
//! report. Scenarios are short (80 ms after 20 ms of settling) so that the
//! whole file runs in seconds.

use std::path::Path;

use chairsim::ranking::{self, Method, RunOptions};
use chairsim::report::run_ranking_with_report;
use chairsim::run::{self, Precision};
use chairsim::study::Study;

use crate::harness::cli::{chairsim, root};

/// A study whose head excursion is governed by the pulse: the peak is
/// varied from 3 to 15 g, the back friction only within ±0.01 and the seat
/// friction within ±0.02, in open space (no obstacle to stop the head).
fn dominant_pulse(sampler: &str, samples: u64, extra: &str) -> String {
    format!(
        r#"
[study]
name = "dominant"
sampler = "{sampler}"
samples = {samples}
seed = 11
{extra}

[fixed]
obstacle = "none"
pulse_duration_ms = 60
sim_duration_ms = 80
settle_ms = 20
tiedowns = "none"

[vary]
pulse_peak_g = {{ dist = "uniform", min = 3, max = 15 }}
mu_backrest = {{ dist = "uniform", min = 0.39, max = 0.41 }}
mu_seat = {{ dist = "uniform", min = 0.43, max = 0.47 }}
"#
    )
}

fn study(text: &str) -> Study {
    Study::from_toml_str(text, "dominant.toml", Path::new("."), "dominant").unwrap()
}

fn opts(dir: &Path, threads: usize) -> RunOptions {
    RunOptions {
        out_dir: dir.to_path_buf(),
        threads: Some(threads),
        precision: Precision::F64,
        ..Default::default()
    }
}

/// ranking.csv parsed: (factor, output, method, index, ci_low, ci_high, rank).
type Row = (String, String, String, f64, f64, f64, usize);

fn parse_ranking(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("factor,output,method,index,ci_low,ci_high,rank")
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 7, "{l}");
            (
                f[0].to_string(),
                f[1].to_string(),
                f[2].to_string(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
                f[5].parse().unwrap(),
                f[6].parse().unwrap(),
            )
        })
        .collect()
}

/// Every (output, method) group ranks its factors 1..k, with indices (in
/// magnitude for signed ones) non-increasing down the ranks, and intervals
/// that are intervals.
fn check_consistent(rows: &[Row], factors: usize, signed: &[&str]) {
    let mut groups: Vec<(String, String)> =
        rows.iter().map(|r| (r.1.clone(), r.2.clone())).collect();
    groups.dedup();
    assert!(!groups.is_empty());
    for (output, method) in groups {
        let mut g: Vec<&Row> = rows
            .iter()
            .filter(|r| r.1 == output && r.2 == method)
            .collect();
        assert_eq!(g.len(), factors, "{output} {method}");
        g.sort_by_key(|r| r.6);
        let ranks: Vec<usize> = g.iter().map(|r| r.6).collect();
        assert_eq!(
            ranks,
            (1..=factors).collect::<Vec<_>>(),
            "{output} {method}"
        );
        let key = |r: &Row| {
            if signed.contains(&r.2.as_str()) {
                r.3.abs()
            } else {
                r.3
            }
        };
        for w in g.windows(2) {
            assert!(key(w[0]) >= key(w[1]), "{output} {method}: {w:?}");
        }
        for r in &g {
            assert!(r.4 <= r.5, "{r:?}");
        }
    }
}

fn rank_one(rows: &[Row], output: &str, method: &str) -> String {
    rows.iter()
        .find(|r| r.1 == output && r.2 == method && r.6 == 1)
        .unwrap_or_else(|| panic!("no rank 1 for {output} {method}"))
        .0
        .clone()
}

fn check_report(dir: &Path, ranked: bool) {
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<svg"), "no inline SVG");
    assert!(!html.contains("http"), "the report must hold no URL");
    for bad in ["<script", "<link", "<img", "src=", "@import", "url("] {
        assert!(!html.contains(bad), "the report contains {bad}");
    }
    assert_eq!(html.contains("<h2>Ranking"), ranked);
    assert!(html.contains("Output distributions"));
}

#[test]
fn saltelli_run_ranks_the_pulse_first_and_rank_reproduces_it() {
    let s = study(&dominant_pulse("saltelli", 64, "replicates = 4"));
    let dir = tempfile::tempdir().unwrap();
    let (r, _) = run_ranking_with_report(&s, &opts(dir.path(), 2), &|_, _| {}).unwrap();
    let (k, n, m) = (3, 64, 4);
    assert_eq!(r.scenarios, (k + 2) * n * m);
    assert_eq!(r.design.n, n);
    assert_eq!(r.summary.n_scenarios, r.scenarios);

    // The scenario file: SALib's block order, replicates one after another.
    let csv = std::fs::read_to_string(dir.path().join("scenarios.csv")).unwrap();
    let mut lines = csv.lines();
    let head = lines.next().unwrap();
    assert!(
        head.starts_with("replicate,base_index,block,pulse_peak_g,mu_backrest,mu_seat,"),
        "{head}"
    );
    assert!(head.ends_with(",status") || head.contains(",status,"));
    let blocks: Vec<&str> = lines
        .clone()
        .take(5)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(blocks, ["A", "AB1", "AB2", "AB3", "B"]);
    let body: Vec<&str> = lines.collect();
    assert_eq!(body.len() as u64, r.scenarios);
    assert!(body[0].starts_with("0,0,A,"));
    assert!(body.last().unwrap().starts_with("3,63,B,"));

    // ranking.csv: well formed, ranks consistent, the pulse first.
    let text = std::fs::read_to_string(dir.path().join("ranking.csv")).unwrap();
    let rows = parse_ranking(&text);
    check_consistent(&rows, k as usize, &[]);
    for out in ["head_excursion_m", "knee_excursion_m"] {
        assert_eq!(rank_one(&rows, out, "ST"), "pulse_peak_g", "{out}\n{text}");
        assert_eq!(rank_one(&rows, out, "S1"), "pulse_peak_g", "{out}\n{text}");
    }
    let st = |f: &str| {
        rows.iter()
            .find(|r| r.0 == f && r.1 == "head_excursion_m" && r.2 == "ST")
            .unwrap()
            .3
    };
    assert!(st("pulse_peak_g") > 0.8, "{text}");
    assert!(st("mu_backrest") < 0.1, "{text}");

    // `rank` recomputes the same file byte for byte (library and binary).
    let (_, again) = ranking::rank_dir(dir.path(), None, None).unwrap();
    assert_eq!(ranking::ranking_csv(&again), text);
    let before = std::fs::read(dir.path().join("ranking.csv")).unwrap();
    chairsim().args(["rank"]).arg(dir.path()).assert().success();
    assert_eq!(
        std::fs::read(dir.path().join("ranking.csv")).unwrap(),
        before
    );

    // summary.json: the ordinary summary, the manifest and the design.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(v["sampler"], "saltelli");
    assert_eq!(v["summary"]["n_scenarios"], r.scenarios);
    assert_eq!(v["ranking"]["replicates"], 4);
    assert_eq!(v["ranking"]["method"], "sobol");
    assert!(v["manifest"]["wall_time_s"].as_f64().unwrap() > 0.0);
    check_report(dir.path(), true);

    // Only the four files: every temporary file is gone.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "ranking.csv",
            "report.html",
            "scenarios.csv",
            "summary.json"
        ]
    );
}

#[test]
fn files_do_not_depend_on_threads() {
    let s = study(&dominant_pulse("saltelli", 16, "replicates = 2"));
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    run_ranking_with_report(&s, &opts(a.path(), 1), &|_, _| {}).unwrap();
    run_ranking_with_report(&s, &opts(b.path(), 2), &|_, _| {}).unwrap();
    for f in ["scenarios.csv", "ranking.csv"] {
        assert_eq!(
            std::fs::read(a.path().join(f)).unwrap(),
            std::fs::read(b.path().join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn the_stopping_rule_stops_at_the_first_n_that_meets_the_target() {
    // A target every interval meets at once: the run stops at N = 256 of
    // the 1024 allowed, and the files hold those 256 base rows.
    let s = study(&dominant_pulse(
        "saltelli",
        1024,
        "replicates = 2\ntarget_ci = 10\nrank_outputs = [\"head_excursion_m\"]",
    ));
    let dir = tempfile::tempdir().unwrap();
    let (r, _) = run_ranking_with_report(&s, &opts(dir.path(), 2), &|_, _| {}).unwrap();
    let t = r.target.as_ref().unwrap();
    assert!(t.reached);
    assert_eq!(t.history.len(), 1);
    assert_eq!(r.design.n, 256);
    assert_eq!(r.design.n_max, 1024);
    assert_eq!(r.scenarios, 5 * 256 * 2);
    let (_, again) = ranking::rank_dir(dir.path(), None, None).unwrap();
    assert_eq!(
        ranking::ranking_csv(&again),
        std::fs::read_to_string(dir.path().join("ranking.csv")).unwrap()
    );
    assert_eq!(again.outputs.len(), 1);
}

#[test]
fn morris_run_ranks_the_pulse_first() {
    let s = study(&dominant_pulse("morris", 24, "levels = 4"));
    let dir = tempfile::tempdir().unwrap();
    let (r, _) = run_ranking_with_report(&s, &opts(dir.path(), 2), &|_, _| {}).unwrap();
    assert_eq!(r.scenarios, 24 * 4);
    let csv = std::fs::read_to_string(dir.path().join("scenarios.csv")).unwrap();
    assert!(csv.starts_with("trajectory,step,pulse_peak_g,"));
    let text = std::fs::read_to_string(dir.path().join("ranking.csv")).unwrap();
    let rows = parse_ranking(&text);
    check_consistent(&rows, 3, &["mu"]);
    assert_eq!(
        rank_one(&rows, "head_excursion_m", "mu_star"),
        "pulse_peak_g"
    );
    let (_, again) = ranking::rank_dir(dir.path(), None, None).unwrap();
    assert_eq!(ranking::ranking_csv(&again), text);
    // The regression methods work on a Morris run too.
    let (_, prcc) = ranking::rank_dir(dir.path(), Some(Method::Prcc), None).unwrap();
    assert_eq!(
        prcc.outputs[0].main().unwrap().order()[0],
        0,
        "pulse_peak_g first"
    );
    check_report(dir.path(), true);
}

#[test]
fn ordinary_runs_rank_by_prcc_and_src_and_get_a_report_without_ranking() {
    // Wider frictions here: with the pulse alone deciding, the ranks of the
    // head excursion equal those of the pulse and PRCC is singular.
    let text = dominant_pulse("sobol", 128, "")
        .replace("min = 0.43, max = 0.47", "min = 0.2, max = 0.8")
        + "mu_wheel_floor = { dist = \"uniform\", min = 0.2, max = 0.9 }\n";
    let s = study(&text);
    let dir = tempfile::tempdir().unwrap();
    let o = run::RunOptions {
        out_dir: dir.path().to_path_buf(),
        threads: Some(2),
        ..Default::default()
    };
    run::run_study(&s, &o, &|_| {}).unwrap();
    chairsim::report::write_report(dir.path(), &[]).unwrap();
    check_report(dir.path(), false);
    for method in [Method::Prcc, Method::Src] {
        let (info, r) = ranking::rank_dir(dir.path(), Some(method), None).unwrap();
        assert_eq!(info.sampler, "sobol");
        let head = r
            .outputs
            .iter()
            .find(|o| o.output == "head_excursion_m")
            .unwrap();
        let main = head.main().unwrap();
        assert_eq!(main.labels[main.order()[0]], "pulse_peak_g");
        let rows = parse_ranking(&ranking::ranking_csv(&r));
        check_consistent(&rows, 4, &["PRCC", "SRC"]);
    }
    // Sobol' and Morris need their designs.
    for method in [Method::Sobol, Method::Morris] {
        let e = ranking::rank_dir(dir.path(), Some(method), None).unwrap_err();
        assert!(e.is_input(), "{e}");
        assert!(e.to_string().contains("prcc and src rank any run"), "{e}");
    }
    // The CLI: prcc is an ordinary run's own method (ranking.csv), src
    // writes ranking-src.csv beside it.
    for (method, file, index) in [
        ("prcc", "ranking.csv", "PRCC"),
        ("src", "ranking-src.csv", "SRC"),
    ] {
        chairsim()
            .args(["rank", "--method", method, "--output", "head_excursion_m"])
            .arg(dir.path())
            .assert()
            .success();
        let rows = parse_ranking(&std::fs::read_to_string(dir.path().join(file)).unwrap());
        assert_eq!(rank_one(&rows, "head_excursion_m", index), "pulse_peak_g");
    }
    check_report(dir.path(), true);
    chairsim()
        .args(["rank", "--method", "sobol"])
        .arg(dir.path())
        .assert()
        .code(2);
}

#[test]
fn cli_run_routes_ranking_studies_and_writes_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("s.toml");
    std::fs::write(&study, dominant_pulse("saltelli", 8, "replicates = 2")).unwrap();
    let out = dir.path().join("out");
    chairsim()
        .arg("run")
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .args(["--threads", "2"])
        .assert()
        .success()
        .stderr(predicates::str::contains("ranking (sobol)"));
    for f in [
        "scenarios.csv",
        "summary.json",
        "ranking.csv",
        "report.html",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // An ordinary run gets its report too.
    std::fs::write(&study, dominant_pulse("random", 16, "")).unwrap();
    let plain = dir.path().join("plain");
    chairsim()
        .arg("run")
        .arg(&study)
        .arg("--out")
        .arg(&plain)
        .assert()
        .success();
    check_report(&plain, false);
}

#[test]
fn study_options_are_checked() {
    let err = |extra: &str, sampler: &str| {
        Study::from_toml_str(
            &dominant_pulse(sampler, 16, extra),
            "d.toml",
            Path::new("."),
            "d",
        )
        .unwrap_err()
        .to_string()
    };
    let m = err("levels = 4", "saltelli");
    assert!(
        m.contains("study.levels") && m.contains("\"morris\""),
        "{m}"
    );
    let m = err("replicates = 2", "sobol");
    assert!(m.contains("study.replicates"), "{m}");
    let m = err("rank_outputs = [\"status\"]", "saltelli");
    assert!(
        m.contains("rank_outputs[0]") && m.contains("cannot be ranked"),
        "{m}"
    );
    let m = err("rank_outputs = [\"head_excursion\"]", "saltelli");
    assert!(m.contains("did you mean `head_excursion_m`"), "{m}");
    let m = err("target_ci = 0", "saltelli");
    assert!(m.contains("study.target_ci"), "{m}");
    let m = err("levels = 5", "morris");
    assert!(m.contains("study.levels") && m.contains("even"), "{m}");
    let m = err("rank_outputs = [\"hic15\"]", "lhs");
    assert!(m.contains("study.rank_outputs"), "{m}");
    // A Morris step must move every discrete factor.
    let text =
        dominant_pulse("morris", 8, "") + "rear_brakes = { dist = \"bernoulli\", p = 0.8 }\n";
    let m = Study::from_toml_str(&text, "d.toml", Path::new("."), "d")
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("vary.rear_brakes") && m.contains("p = 0.5"),
        "{m}"
    );
    // Defaults.
    let s = study(&dominant_pulse("saltelli", 16, ""));
    assert_eq!(s.sampler_name(), "saltelli");
    let chairsim::study::Design::Saltelli(set) = s.design else {
        panic!("saltelli design")
    };
    assert_eq!(set.replicates, chairsim::study::DEFAULT_REPLICATES);
    assert!(!set.second_order && set.target_ci.is_none());
    assert_eq!(s.rank_outputs.len(), 3);
}

#[test]
fn the_reference_ranking_study_is_valid() {
    let s = Study::from_file(&root().join("studies/rail-ranking.toml")).unwrap();
    assert_eq!(s.sampler_name(), "saltelli");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.dims(), 11);
}

/// `[groups]`: the designs move the two frictions together and rank them as
/// one factor; the group's total index covers both members (it is at least
/// each member's own, here both near 0), and `rank` reads the groups back
/// from summary.json.
#[test]
fn grouped_factors_are_moved_and_ranked_together() {
    let groups = "\n[groups]\nfrictions = [\"mu_backrest\", \"mu_seat\"]\n";
    let s = study(&(dominant_pulse("saltelli", 32, "replicates = 4") + groups));
    assert_eq!(s.group_members(), [vec![0], vec![1, 2]]);
    let dir = tempfile::tempdir().unwrap();
    let (r, _) = run_ranking_with_report(&s, &opts(dir.path(), 2), &|_, _| {}).unwrap();
    // Two groups: A, AB1, AB2, B per base row.
    assert_eq!(r.scenarios, 4 * 32 * 4);
    let csv = std::fs::read_to_string(dir.path().join("scenarios.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .take(4)
        .map(|l| l.split(',').collect())
        .collect();
    let blocks: Vec<&str> = rows.iter().map(|r| r[2]).collect();
    assert_eq!(blocks, ["A", "AB1", "AB2", "B"]);
    // AB2 takes both frictions from B and keeps the pulse of A.
    let (a, ab2, b) = (&rows[0], &rows[2], &rows[3]);
    assert_eq!(ab2[3], a[3]);
    assert_eq!(&ab2[4..6], &b[4..6]);

    let text = std::fs::read_to_string(dir.path().join("ranking.csv")).unwrap();
    let parsed = parse_ranking(&text);
    check_consistent(&parsed, 2, &[]);
    let factors: std::collections::BTreeSet<&str> = parsed.iter().map(|r| r.0.as_str()).collect();
    assert_eq!(
        factors.into_iter().collect::<Vec<_>>(),
        ["frictions", "pulse_peak_g"]
    );
    assert_eq!(rank_one(&parsed, "head_excursion_m", "ST"), "pulse_peak_g");
    let st = |f: &str| {
        parsed
            .iter()
            .find(|r| r.0 == f && r.1 == "head_excursion_m" && r.2 == "ST")
            .unwrap()
            .3
    };
    assert!(st("pulse_peak_g") > 0.8 && st("frictions") < 0.1, "{text}");

    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(v["groups"][1]["name"], "frictions");
    assert_eq!(
        v["groups"][1]["members"],
        serde_json::json!(["mu_backrest", "mu_seat"])
    );
    let (_, again) = ranking::rank_dir(dir.path(), None, None).unwrap();
    assert_eq!(ranking::ranking_csv(&again), text);
    check_report(dir.path(), true);

    // Morris: one step per group.
    let s = study(&(dominant_pulse("morris", 8, "") + groups));
    let dir = tempfile::tempdir().unwrap();
    let (r, _) = run_ranking_with_report(&s, &opts(dir.path(), 2), &|_, _| {}).unwrap();
    assert_eq!(r.scenarios, 8 * 3);
    let text = std::fs::read_to_string(dir.path().join("ranking.csv")).unwrap();
    assert_eq!(
        rank_one(&parse_ranking(&text), "head_excursion_m", "mu_star"),
        "pulse_peak_g"
    );
    assert!(
        text.contains("frictions,head_excursion_m,mu_star,"),
        "{text}"
    );

    // Groups are checked against [vary] like `sa` space files.
    let bad = dominant_pulse("saltelli", 8, "")
        + "\n[groups]\nfrictions = [\"mu_backrest\", \"mu_set\"]\n";
    let e = Study::from_toml_str(&bad, "g.toml", Path::new("."), "g")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("groups.frictions[1]") && e.contains("did you mean `mu_seat`"),
        "{e}"
    );
    // An ordinary study accepts them with a warning that they are not used.
    let s = study(&(dominant_pulse("sobol", 8, "") + groups));
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("[groups] is not used")),
        "{:?}",
        s.warnings
    );
}

/// `candidates`: the Morris design keeps the most spread of that many
/// trajectories (Campolongo et al. 2007), a different and more spread
/// design than the first `samples` drawn; fewer candidates than
/// trajectories is an error naming the key.
#[test]
fn morris_studies_may_select_spread_trajectories() {
    let run = |extra: &str| {
        let s = study(&dominant_pulse("morris", 6, extra));
        let dir = tempfile::tempdir().unwrap();
        run_ranking_with_report(&s, &opts(dir.path(), 2), &|_, _| {}).unwrap();
        let csv = std::fs::read_to_string(dir.path().join("scenarios.csv")).unwrap();
        // The start of each trajectory (step 0), as the unit point's levels.
        csv.lines()
            .skip(1)
            .filter(|l| l.split(',').nth(1) == Some("0"))
            .map(|l| l.split(',').skip(2).take(3).collect::<Vec<_>>().join(","))
            .collect::<Vec<_>>()
    };
    let plain = run("");
    let spread = run("candidates = 60");
    assert_eq!(plain.len(), 6);
    assert_eq!(spread.len(), 6);
    assert_ne!(plain, spread);
    let e = Study::from_toml_str(
        &dominant_pulse("morris", 6, "candidates = 3"),
        "m.toml",
        Path::new("."),
        "m",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("study.candidates"), "{e}");
    let e = Study::from_toml_str(
        &dominant_pulse("saltelli", 6, "candidates = 30"),
        "m.toml",
        Path::new("."),
        "m",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("study.candidates") && e.contains("morris"),
        "{e}"
    );
}
