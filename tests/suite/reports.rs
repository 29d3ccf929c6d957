//! What a report answers (issue 15): every Monte Carlo report ranks its
//! factors for the headline outputs and events with no extra command,
//! `chairsim rank` adds its method beside the earlier sections, and a
//! ranking that cannot bear weight says so with the sample count needed.

use crate::harness::cli::{Sandbox, root};

/// Short scenarios in open space whose head excursion is governed by the
/// pulse (3 to 15 g); the back friction varies within ±0.01 only, the seat
/// friction from 0.2 to 0.8 (so that no factor's ranks are the output's:
/// PRCC needs the partial correlations to exist).
fn pulse_study(samples: u64) -> String {
    format!(
        r#"
[study]
name = "pulse"
sampler = "sobol"
samples = {samples}
seed = 11

[fixed]
obstacle = "none"
pulse_duration_ms = 60
sim_duration_ms = 80
settle_ms = 20
tiedowns = "none"

[vary]
pulse_peak_g = {{ dist = "uniform", min = 3, max = 15 }}
mu_backrest = {{ dist = "uniform", min = 0.39, max = 0.41 }}
mu_seat = {{ dist = "uniform", min = 0.2, max = 0.8 }}
"#
    )
}

/// The `<h2>` titles of a report, in order.
fn sections(html: &str) -> Vec<String> {
    html.split("<h2>")
        .skip(1)
        .map(|s| s.split("</h2>").next().unwrap().to_string())
        .collect()
}

/// The part of a report under the `<h3>` of `output` (to the next `<h3>`
/// or `<h2>`).
fn output_part<'a>(html: &'a str, section: &str, output: &str) -> &'a str {
    let s = &html[html.find(&format!("<h2>{section}</h2>")).unwrap()..];
    let start = s.find(&format!("<h3>{output}")).unwrap();
    let rest = &s[start + 4..];
    let end = [rest.find("<h3>"), rest.find("<h2>")]
        .into_iter()
        .flatten()
        .min()
        .unwrap_or(rest.len());
    &rest[..end]
}

#[test]
fn a_monte_carlo_report_says_which_factors_matter_with_no_extra_command() {
    let sb = Sandbox::new();
    sb.write("s.toml", &pulse_study(512));
    sb.cmd()
        .args(["run", "s.toml", "--out", "out"])
        .assert()
        .success();
    let html = sb.read("out/report.html");
    let titles = sections(&html);
    let at = |t: &str| titles.iter().position(|x| x == t);
    let ranked = at("Which factors matter (given-data)").expect("a ranking section");
    assert!(ranked < at("Output distributions").unwrap(), "{titles:?}");
    // The pulse decides the head excursion, and the page says so first.
    assert!(
        html.contains(
            "<tr><td><code>head_excursion_m</code></td><td><code>pulse_peak_g</code> S1 "
        ),
        "the pulse is not ranked first for head_excursion_m"
    );
    let head = output_part(
        &html,
        "Which factors matter (given-data)",
        "head_excursion_m",
    );
    assert!(
        !head.contains("Not settled"),
        "a clear ranking flagged: {head}"
    );
    assert!(head.contains("<th>PRCC</th>"), "no direction column");

    // The same estimator through `chairsim rank`, as a file: S1 of the
    // pulse most of the variance, the frictions' near 0, the pulse's PRCC
    // positive (a harder pulse, a longer excursion).
    sb.cmd()
        .args(["rank", "out", "--method", "given-data"])
        .assert()
        .success();
    let csv = sb.read("out/ranking-given-data.csv");
    let cell = |factor: &str, method: &str| -> (f64, f64, f64) {
        let line = csv
            .lines()
            .find(|l| l.starts_with(&format!("{factor},head_excursion_m,{method},")))
            .unwrap_or_else(|| panic!("no {factor} {method} row"));
        let f: Vec<f64> = line
            .split(',')
            .skip(3)
            .take(3)
            .map(|x| x.parse().unwrap())
            .collect();
        (f[0], f[1], f[2])
    };
    let (s1, low, _) = cell("pulse_peak_g", "S1");
    assert!(s1 > 0.8 && low > 0.7, "S1 of the pulse {s1}, from {low}");
    for inert in ["mu_backrest", "mu_seat"] {
        assert!(
            cell(inert, "S1").0.abs() < 0.05,
            "{inert}: {:?}",
            cell(inert, "S1")
        );
    }
    assert!(cell("pulse_peak_g", "PRCC").0 > 0.9);
    // One given-data section, not two, once rank has written its own.
    let html = sb.read("out/report.html");
    assert_eq!(html.matches("<h2>Which factors matter").count(), 1);
}

#[test]
fn rank_adds_its_method_beside_the_reports_earlier_sections() {
    let sb = Sandbox::new();
    sb.write("s.toml", &pulse_study(256));
    sb.cmd()
        .args(["run", "s.toml", "--out", "out"])
        .assert()
        .success();
    for method in ["prcc", "src"] {
        sb.cmd()
            .args(["rank", "out", "--method", method])
            .assert()
            .success();
    }
    let titles = sections(&sb.read("out/report.html"));
    for t in [
        "Which factors matter (given-data)",
        "Ranking (prcc)",
        "Ranking (src)",
    ] {
        assert!(titles.iter().any(|x| x == t), "no `{t}` in {titles:?}");
    }
    assert!(sb.path("out/ranking.csv").is_file() && sb.path("out/ranking-src.csv").is_file());
}

#[test]
fn a_ranking_that_cannot_bear_weight_says_so_and_how_many_rows_would_settle_it() {
    // The README's main study cut to 40 scenarios: nine factors, twelve
    // outputs, and far too few rows to settle most rankings.
    let sb = Sandbox::new();
    let reference = std::fs::read_to_string(root().join("studies/rail-reference.toml")).unwrap();
    assert!(reference.contains("\nsamples = 10000\n"));
    sb.write(
        "s.toml",
        &reference.replace("\nsamples = 10000\n", "\nsamples = 40\n"),
    );
    sb.cmd()
        .args(["run", "s.toml", "--out", "out"])
        .assert()
        .success();
    let html = sb.read("out/report.html");
    assert!(
        html.contains("rankings are not settled yet"),
        "no summary warning"
    );
    let warned = html.matches("<p class=\"warn\">Not settled yet: ").count();
    assert!(warned >= 3, "{warned} outputs warned");
    assert!(html.contains("the intervals are wider than the indices they rank"));
    assert!(html.contains("rows would resolve it (intervals shrink as 1/√N)"));
    let out = sb
        .cmd()
        .args(["rank", "out", "--method", "given-data"])
        .assert()
        .success();
    let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        stderr.contains("    warning: the intervals are wider"),
        "{stderr}"
    );

    // Without per-scenario rows there is nothing to rank, and the report
    // says so rather than leaving the question out.
    sb.cmd()
        .args(["run", "s.toml", "--out", "none", "--format", "none"])
        .assert()
        .success();
    let none = sb.read("none/report.html");
    assert!(
        none.contains("<h2>Which factors matter</h2>") && none.contains("--format csv or parquet")
    );
}

/// The cells of the `<tr>` whose first cell reads `first`, in the table
/// that follows `after` in `html`.
fn row_after(html: &str, after: &str, first: &str) -> Vec<String> {
    let part = &html[html.find(after).unwrap_or_else(|| panic!("no `{after}`"))..];
    let table = &part[..part.find("</table>").unwrap()];
    let row = table
        .split("<tr>")
        .find(|r| {
            r.starts_with(&format!("<td><code>{first}</code></td>"))
                || r.starts_with(&format!("<th><code>{first}</code></th>"))
        })
        .unwrap_or_else(|| panic!("no row `{first}` after `{after}`"));
    // The label cell (a <td> in the tables by category, a <th> in the
    // grids) is left out.
    let label = format!("<code>{first}</code>");
    row.split("<td")
        .skip(1)
        .map(|c| {
            let c = &c[c.find('>').unwrap() + 1..];
            c[..c.find("</td>").unwrap()].to_string()
        })
        .filter(|c| *c != label)
        .collect()
}

#[test]
fn conditional_views_show_each_design_choice_apart_not_pooled() {
    // The shipped restraint matrix, cut to 300 scenarios: tie-downs ×
    // lap belt × shoulder belt × seat friction, a 15 g pulse.
    let sb = Sandbox::new();
    let matrix = std::fs::read_to_string(root().join("studies/restraint-matrix.toml")).unwrap();
    assert!(matrix.contains("\nsamples = 1200\n"));
    sb.write(
        "m.toml",
        &matrix.replace("\nsamples = 1200\n", "\nsamples = 300\n"),
    );
    sb.cmd()
        .args(["run", "m.toml", "--out", "out"])
        .assert()
        .success();
    let html = sb.read("out/report.html");
    let titles = sections(&html);
    assert!(
        titles
            .iter()
            .any(|t| t == "How the outputs depend on each factor"),
        "{titles:?}"
    );
    let part = &html[html
        .find("<h2>How the outputs depend on each factor</h2>")
        .unwrap()..];
    // Every headline output and event against every factor: four factors,
    // so one chart each in the grid or behind "the other factors".
    let end = part[4..].find("<h2>").map_or(part.len(), |e| e + 4);
    let charts = part[..end].matches(" against ").count();
    assert!(charts >= 4 * 6, "{charts} conditional charts");
    assert!(part.contains("P(tipped_over)") || part.contains("P(contact)"));

    // By category: the lap belt holds the pelvis and so bounds the head's
    // excursion; its 95th percentile with the belt is below the one
    // without (at 1200 scenarios 0.72 m against 3.3 m).
    let p95 = |cells: &[String]| -> f64 { cells[1].split(" / ").nth(1).unwrap().parse().unwrap() };
    let belted = row_after(part, "<th><code>lap_belt</code></th><th>rows</th>", "true");
    let free = row_after(part, "<th><code>lap_belt</code></th><th>rows</th>", "false");
    let rows: usize = belted[0].parse::<usize>().unwrap() + free[0].parse::<usize>().unwrap();
    assert_eq!(rows, 300);
    assert!(
        p95(&belted) < p95(&free),
        "belted {belted:?}, free {free:?}"
    );
    // A grid of tie-downs × lap belt: three rows of two cells, each with
    // its row count, head excursion p50 / p95 and an event's probability.
    assert!(part.contains("<h3>tiedowns × lap_belt</h3>"));
    let mut cells = 0;
    for tiedown in ["none", "straps", "docking"] {
        let row = row_after(part, "<h3>tiedowns × lap_belt</h3>", tiedown);
        assert_eq!(row.len(), 2, "{tiedown}: {row:?}");
        for c in &row {
            let parts: Vec<&str> = c.split("; ").collect();
            assert_eq!(parts.len(), 3, "{c}");
            cells += parts[0].parse::<usize>().unwrap();
        }
    }
    assert_eq!(cells, 300);
}

#[test]
fn a_design_space_map_marks_where_each_event_crosses_its_limit() {
    // The README's main study (which asks for the table distance × tilt
    // map) cut to 1000 scenarios.
    let sb = Sandbox::new();
    let reference = std::fs::read_to_string(root().join("studies/rail-reference.toml")).unwrap();
    assert!(reference.contains("maps = [[\"obstacle_distance_m\", \"tilt_deg\"]]"));
    sb.write(
        "s.toml",
        &reference.replace("\nsamples = 10000\n", "\nsamples = 1000\n"),
    );
    sb.cmd()
        .args(["run", "s.toml", "--out", "out"])
        .assert()
        .success();
    let summary: serde_json::Value = serde_json::from_str(&sb.read("out/summary.json")).unwrap();
    assert_eq!(
        summary["report"]["maps"],
        serde_json::json!([["obstacle_distance_m", "tilt_deg"]])
    );
    assert_eq!(summary["report"]["limits"]["head_excursion_m"], 0.65);
    let html = sb.read("out/report.html");
    let part = &html[html
        .find("<h2>Design-space maps</h2>")
        .expect("no map section")..];
    let part = &part[..part[4..].find("<h2>").map_or(part.len(), |e| e + 4)];
    assert!(part.contains("<h3>obstacle_distance_m × tilt_deg</h3>"));
    // Tipping depends on the tilt (its S1 is the largest for tipped_over),
    // so its map crosses P = 5 % and draws the line; the head excursion's
    // p95 is mapped against its 0.65 m limit.
    assert!(part.contains("P(tipped_over); line: P(tipped_over) = 0.05"));
    assert!(part.contains("head_excursion_m p95; line: head_excursion_m p95 = 0.65"));
    let tipping = part
        .split("<svg")
        .find(|svg| svg.contains("P(tipped_over); line"))
        .unwrap();
    assert!(
        tipping.matches("stroke-width=\"3\"").count() >= 5,
        "no contour drawn"
    );
    let note = part
        .split("<li>")
        .find(|l| l.starts_with("P(tipped_over)"))
        .unwrap();
    let below: usize = note
        .split(": ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(below > 0 && below < 100, "{note}");
}

#[test]
fn a_bad_report_table_exits_2_naming_the_field_and_writes_nothing() {
    let sb = Sandbox::new();
    let reference = std::fs::read_to_string(root().join("studies/rail-reference.toml")).unwrap();
    let base = &reference[..reference.find("[report]").unwrap()];
    for (report, field, says) in [
        (
            "maps = [[\"tilt_deg\"]]",
            "report.maps[0]",
            "two parameter names",
        ),
        (
            "maps = [[\"rear_brakes\", \"tilt_deg\"]]",
            "report.maps[0]",
            "not a varied real parameter",
        ),
        (
            "maps = [[\"tilt\", \"tilt_deg\"]]",
            "report.maps[0]",
            "did you mean `tilt_deg`",
        ),
        (
            "maps = [[\"tilt_deg\", \"tilt_deg\"]]",
            "report.maps[0]",
            "twice",
        ),
        (
            "limits = { contact = 5 }",
            "report.limits.contact",
            "in [0, 1]",
        ),
        (
            "limits = { head_excursion = 0.6 }",
            "report.limits.head_excursion",
            "did you mean `head_excursion_m`",
        ),
        ("colour = 1", "report.colour", "allowed `maps`, `limits`"),
    ] {
        sb.write("bad.toml", &format!("{base}[report]\n{report}\n"));
        let out = sb
            .cmd()
            .args(["run", "bad.toml", "--out", "bad"])
            .assert()
            .code(2);
        let stderr = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
        assert!(
            stderr.contains(&format!("field `{field}`")) && stderr.contains(says),
            "{report}: {stderr}"
        );
        assert!(
            !sb.path("bad/summary.json").exists(),
            "{report}: partial output"
        );
    }
}
