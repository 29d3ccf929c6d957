//! The per-scenario file's formats (issue 14, item 4): `--format parquet`
//! writes scenarios.csv's cells typed, with units and the study in the
//! metadata; `--format none` writes summary.json and the report only; both
//! give the summary a CSV run gives, replace an earlier run's set whole,
//! and are refused where only CSV works (resume, shards, ranking designs).

use std::collections::HashMap;
use std::fs::File;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type, UInt64Type};
use arrow_array::{Array, RecordBatch};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde_json::Value;

use chairsim::run::{Precision, RunOptions, ScenarioFormat, run_study};
use chairsim::study::Study;

use crate::harness::cli::{Sandbox, files_in};

/// Short scenarios that reach the table (so the contact-only outputs are
/// defined in some rows and missing in others), with a real, a boolean
/// and a choice factor varied.
const STUDY: &str = r#"
[study]
name = "formats"
model = "crash"
samples = 300
sampler = "sobol"
seed = 5

[fixed]
sim_duration_ms = 250
settle_ms = 20
pulse_peak_g = 8
obstacle = "table"

[vary]
obstacle_distance_m = { dist = "uniform", min = 0.2, max = 1.5 }
rear_brakes = { dist = "bernoulli", p = 0.5 }
pulse_shape = { dist = "choice", values = ["half_sine", "trapezoid"] }
"#;

fn study() -> Study {
    Study::from_toml_str(STUDY, "formats.toml", std::path::Path::new("."), "formats").unwrap()
}

fn run(
    study: &Study,
    dir: &std::path::Path,
    format: ScenarioFormat,
    precision: Precision,
) -> Value {
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        precision,
        threads: Some(2),
        format,
        ..Default::default()
    };
    run_study(study, &opts, &|_| {}).unwrap().summary_json
}

/// summary.json without what depends on the clock.
fn timeless(mut v: Value) -> Value {
    let m = v["manifest"].as_object_mut().unwrap();
    for k in ["wall_time_s", "scenarios_per_s", "scenario_steps_per_s"] {
        m.remove(k);
    }
    v
}

/// The file's Arrow schema (with its metadata), its batches and its
/// key-value metadata.
fn read_parquet(
    path: &std::path::Path,
) -> (
    arrow_schema::SchemaRef,
    Vec<RecordBatch>,
    HashMap<String, String>,
) {
    let b = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let kv: HashMap<String, String> = b
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .filter_map(|kv| Some((kv.key.clone(), kv.value.clone()?)))
        .collect();
    let schema = b.schema().clone();
    let batches = b.build().unwrap().collect::<Result<Vec<_>, _>>().unwrap();
    (schema, batches, kv)
}

/// A float as scenarios.csv writes an output: shortest round trip, a
/// whole number with `.0`.
fn float_cell<F: std::fmt::Display + Into<f64> + Copy>(x: F) -> String {
    let v: f64 = x.into();
    if v.is_finite() && v.fract() == 0.0 {
        format!("{x}.0")
    } else {
        x.to_string()
    }
}

/// The cell text scenarios.csv has for row `r` of `column`: what the
/// typed value must equal.
fn cell(column: &dyn Array, r: usize, output: bool) -> String {
    if column.is_null(r) {
        return String::new();
    }
    match column.data_type() {
        DataType::UInt64 => column.as_primitive::<UInt64Type>().value(r).to_string(),
        DataType::Float64 if !output => column.as_primitive::<Float64Type>().value(r).to_string(),
        DataType::Float64 => float_cell(column.as_primitive::<Float64Type>().value(r)),
        DataType::Float32 => float_cell(column.as_primitive::<Float32Type>().value(r)),
        DataType::Boolean => column.as_boolean().value(r).to_string(),
        DataType::Utf8 => column.as_string::<i32>().value(r).to_string(),
        other => panic!("a column of type {other}"),
    }
}

#[test]
fn a_parquet_run_holds_the_csv_runs_cells_typed_with_units_and_the_study() {
    let study = study();
    for precision in [Precision::F64, Precision::F32] {
        let csv_dir = tempfile::tempdir().unwrap();
        let pq_dir = tempfile::tempdir().unwrap();
        let csv_summary = run(&study, csv_dir.path(), ScenarioFormat::Csv, precision);
        let pq_summary = run(&study, pq_dir.path(), ScenarioFormat::Parquet, precision);
        assert_eq!(timeless(csv_summary), timeless(pq_summary.clone()));
        assert_eq!(
            files_in(pq_dir.path()),
            ["scenarios.parquet", "summary.json"]
        );

        let text = std::fs::read_to_string(csv_dir.path().join("scenarios.csv")).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        let (schema, batches, kv) = read_parquet(&pq_dir.path().join("scenarios.parquet"));
        let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
        assert_eq!(names, header);
        let n: usize = batches.iter().map(RecordBatch::num_rows).sum();
        assert_eq!(n, rows.len());

        // Every cell, typed: the CSV's text is the typed value's.
        let mut r0 = 0;
        let mut missing = 0;
        for b in &batches {
            for (c, name) in header.iter().enumerate() {
                let col = b.column(c);
                for r in 0..b.num_rows() {
                    let want = rows[r0 + r][c];
                    missing += usize::from(want.is_empty());
                    let output = c > study.varied.len();
                    assert_eq!(
                        cell(col.as_ref(), r, output),
                        want,
                        "{name}, row {}",
                        r0 + r
                    );
                }
            }
            r0 += b.num_rows();
        }
        assert!(
            missing > 0,
            "some scenario has no contact, so some cells are missing"
        );

        // Types: the run's precision for real outputs, bool, strings.
        let ty = |name: &str| schema.field_with_name(name).unwrap().data_type().clone();
        let real = if precision == Precision::F32 {
            DataType::Float32
        } else {
            DataType::Float64
        };
        assert_eq!(ty("index"), DataType::UInt64);
        assert_eq!(ty("obstacle_distance_m"), DataType::Float64);
        assert_eq!(ty("rear_brakes"), DataType::Boolean);
        assert_eq!(ty("pulse_shape"), DataType::Utf8);
        assert_eq!(ty("head_excursion_m"), real);
        assert_eq!(ty("impact_speed_mps"), real);
        assert_eq!(ty("contact"), DataType::Boolean);
        assert_eq!(ty("status"), DataType::Utf8);
        assert!(
            schema
                .field_with_name("impact_speed_mps")
                .unwrap()
                .is_nullable()
        );
        assert!(
            !schema
                .field_with_name("head_excursion_m")
                .unwrap()
                .is_nullable()
        );

        // Units and meanings from the registry; the study and the summary.
        for o in chairsim::models::crash::CRASH_OUTPUTS {
            if let Ok(f) = schema.field_with_name(o.name) {
                assert_eq!(f.metadata()["unit"], o.unit, "{}", o.name);
                assert_eq!(f.metadata()["description"], o.doc, "{}", o.name);
            }
        }
        let about: Value = serde_json::from_str(&schema.metadata()["chairsim.study"]).unwrap();
        assert_eq!(about["study"], "formats");
        assert_eq!(about["precision"], precision.name());
        assert_eq!(about["varied"].as_array().unwrap().len(), 3);
        assert_eq!(about["fixed"]["pulse_peak_g"], 8.0);
        let stored: Value = serde_json::from_str(&kv["chairsim.summary"]).unwrap();
        assert_eq!(stored, pq_summary);
    }
}

#[test]
fn a_summary_only_run_gives_the_csv_runs_summary_and_a_report() {
    let sb = Sandbox::new();
    sb.write("s.toml", STUDY);
    for format in ["csv", "none", "parquet"] {
        sb.cmd()
            .args(["run", "s.toml", "--out", format, "--format", format])
            .assert()
            .success();
    }
    assert_eq!(files_in(&sb.path("none")), ["report.html", "summary.json"]);
    let summary =
        |d: &str| timeless(serde_json::from_str(&sb.read(&format!("{d}/summary.json"))).unwrap());
    assert_eq!(summary("none"), summary("csv"));
    // The report has the tables, says why it has no histograms, and the
    // parquet run's report draws what the CSV run's does.
    let none = sb.read("none/report.html");
    assert!(none.contains("--format none"), "the report says why");
    // The varied parameters read as text with units, not JSON.
    for text in [
        "uniform, 0.2 to 1.5 m",
        "true with probability 0.5",
        "one of half_sine, trapezoid, equally likely",
    ] {
        assert!(none.contains(text), "no `{text}` in the report");
    }
    assert!(!none.contains("&quot;dist&quot;"), "a distribution as JSON");
    let distributions = &none[none.find("<h2>Output distributions</h2>").unwrap()..];
    assert!(!distributions.contains("<svg"), "no rows, no histograms");
    // From the ranking on: the Parquet run's rows rank the factors exactly
    // as the CSV run's do.
    let strip = |d: &str| {
        let html = sb.read(&format!("{d}/report.html"));
        let cut = html.find("<h2>Which factors matter").unwrap();
        html[cut..].to_string()
    };
    assert_eq!(strip("parquet"), strip("csv"));
}

#[test]
fn a_run_in_another_format_replaces_the_earlier_set_whole() {
    let sb = Sandbox::new();
    sb.write("s.toml", STUDY);
    let run = |format: &str| {
        sb.cmd()
            .args(["run", "s.toml", "--out", "res", "--format", format])
            .assert()
            .success();
        files_in(&sb.path("res"))
    };
    assert_eq!(run("csv"), ["report.html", "scenarios.csv", "summary.json"]);
    assert_eq!(
        run("parquet"),
        ["report.html", "scenarios.parquet", "summary.json"]
    );
    assert_eq!(run("none"), ["report.html", "summary.json"]);
    assert_eq!(run("csv"), ["report.html", "scenarios.csv", "summary.json"]);
}

#[test]
fn parquet_and_none_are_refused_where_only_csv_works() {
    let sb = Sandbox::new();
    sb.write("s.toml", STUDY);
    let ranking = STUDY.replace("sampler = \"sobol\"", "sampler = \"saltelli\"");
    sb.write(
        "rank.toml",
        &ranking.replace("samples = 300", "samples = 16"),
    );
    for format in ["parquet", "none"] {
        for args in [
            &["run", "s.toml", "--resume"][..],
            &["run", "s.toml", "--shard", "0/1"],
            &["run", "rank.toml"],
        ] {
            let o = sb
                .command()
                .args(args)
                .args(["--out", "res", "--format", format])
                .output()
                .unwrap();
            let e = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?} {format}: {e}");
            assert!(
                e.contains("--format") && e.contains(format) && e.contains("--format csv"),
                "{args:?} {format}: {e}"
            );
            assert!(
                files_in(&sb.path("res")).is_empty(),
                "{args:?}: nothing written"
            );
        }
        // `rank` reads scenarios.csv: a finished run in another format is
        // refused naming its format and what to do, and left as it was.
        let out = format!("done-{format}");
        let o = sb
            .command()
            .args(["run", "s.toml", "--out", &out, "--format", format])
            .output()
            .unwrap();
        assert!(o.status.success());
        let before = files_in(&sb.path(&out));
        let o = sb
            .command()
            .args(["rank", &out, "--method", "prcc"])
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "rank {format}: {e}");
        assert!(
            e.contains(&format!("--format {format}")) && e.contains("--format csv"),
            "rank {format}: {e}"
        );
        assert_eq!(files_in(&sb.path(&out)), before);
    }
}

#[test]
fn an_output_that_is_zero_in_every_scenario_is_written_as_floats() {
    // Two steps of 0.5 ms from rest: some outputs (the torso's flexion,
    // the head's peak acceleration) are still exactly 0 in every scenario.
    let text = STUDY.replace(
        "sim_duration_ms = 250\nsettle_ms = 20",
        "sim_duration_ms = 1\nsettle_ms = 0\ndt_ms = 0.5",
    );
    let study =
        Study::from_toml_str(&text, "zero.toml", std::path::Path::new("."), "zero").unwrap();
    let dir = tempfile::tempdir().unwrap();
    run(&study, dir.path(), ScenarioFormat::Csv, Precision::F64);
    let csv = std::fs::read_to_string(dir.path().join("scenarios.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let column = |name: &str| {
        let c = header.iter().position(|h| *h == name).unwrap();
        rows.iter().map(move |r| r[c])
    };
    let zero_columns: Vec<&str> = chairsim::models::crash::CRASH_OUTPUTS
        .iter()
        .filter(|o| o.kind == chairsim::registry::OutputKind::Real && header.contains(&o.name))
        .filter(|o| column(o.name).all(|c| c.parse::<f64>() == Ok(0.0)))
        .map(|o| o.name)
        .collect();
    assert!(
        !zero_columns.is_empty(),
        "some output is 0 in every scenario"
    );
    for name in &zero_columns {
        assert!(column(name).all(|c| c == "0.0"), "{name}");
    }
    // Every real output's cells are floats to a reader that infers types:
    // a fraction, an exponent, a non-finite value or empty (missing).
    for o in chairsim::models::crash::CRASH_OUTPUTS {
        if o.kind != chairsim::registry::OutputKind::Real || !header.contains(&o.name) {
            continue;
        }
        for c in column(o.name) {
            assert!(
                c.is_empty()
                    || c.contains(['.', 'e', 'E'])
                    || c.contains("NaN")
                    || c.contains("inf"),
                "{}: cell `{c}` reads as an integer",
                o.name
            );
        }
    }
}
