//! `DIR/report.html`: one self-contained page per run.
//!
//! The page holds the study and the run manifest, the output distributions
//! (histograms), the probabilities of contact, tipping and ejection with
//! their Wilson 95 % intervals, and, for a ranked run, a tornado chart of
//! the ranking with its intervals, scatter plots of the top factors against
//! each output, and the convergence of the ranked index with N (the
//! estimate on prefixes 2^m of the base rows, trajectories or rows).
//!
//! Self-contained: every chart is an inline `<svg>` drawn by plotters (SVG
//! backend, text as `<text>` in a generic sans-serif), the style sheet is
//! inline, and the page has no script, no link, no external reference (the
//! SVG namespace attribute, which HTML does not need, is dropped, so the
//! page holds no URL at all).
//!
//! Data: summary.json (the study, the manifest, the summary statistics)
//! and scenarios.csv (the values behind the histograms and scatter plots;
//! statistics over scenarios whose status is `ok`, as in the summary).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;
use serde_json::Value;

use crate::error::{Error, Result};
use crate::ranking::{
    self, ConvergencePoint, Finished, IndexSet, Method, OutputRanking, Ranking, RunInfo,
};
use crate::registry::OutputKind;
use crate::run::outdir::OutDir;
use crate::run::output::{AtomicFile, write_atomically};
use crate::sampling::dist::Distribution;
use crate::sampling::space::Space;
use crate::study::{ModelKind, Study};

mod conditional;
mod maps;

/// What a report is made of.
pub struct ReportInput<'a> {
    /// The run's summary.json.
    pub summary: &'a Value,
    /// The run's scenarios.csv or scenarios.parquet (possibly still a
    /// temporary file); `None` for a run that wrote neither
    /// (`--format none`): the report then has its tables but no histograms
    /// or scatter plots.
    pub scenarios: Option<&'a Path>,
    /// The varied parameters (labels of choice factors).
    pub space: &'a Space,
    /// The rankings of the run: its design's (a ranking run's) and those
    /// `chairsim rank` added, in [`Method::ALL`] order. A Monte Carlo run's
    /// report ranks its factors by [`Method::GivenData`] whether or not it
    /// is among them ([`default_ranking`]).
    pub rankings: &'a [Ranking],
}

/// Writes `dir/report.html` from `dir/summary.json` and
/// `dir/scenarios.csv`, with `rankings`. Returns the path.
pub fn write_report(dir: &Path, rankings: &[Ranking]) -> Result<PathBuf> {
    write_report_into(dir, dir, rankings)
}

/// [`write_report`] of the run in `dir`, written to `into/report.html`
/// (a results directory's staging directory, [`crate::run::outdir`]).
pub fn write_report_into(dir: &Path, into: &Path, rankings: &[Ranking]) -> Result<PathBuf> {
    let summary_path = dir.join("summary.json");
    let text =
        std::fs::read_to_string(&summary_path).map_err(|e| Error::unreadable(&summary_path, e))?;
    let summary: Value = serde_json::from_str(&text).map_err(|e| {
        Error::input(
            summary_path.display().to_string(),
            "summary.json",
            format!("not valid JSON: {e}"),
        )
    })?;
    let info = RunInfo::from_json(&summary_path.display().to_string(), &summary)?;
    let rows = ["scenarios.csv", crate::run::parquet::FILE]
        .into_iter()
        .map(|name| dir.join(name))
        .find(|p| p.exists());
    let html = render(&ReportInput {
        summary: &summary,
        scenarios: rows.as_deref(),
        space: &info.space,
        rankings,
    })?;
    let path = into.join("report.html");
    write_atomically(&path, |w| w.write_all(html.as_bytes()))?;
    Ok(path)
}

/// A study run ([`crate::run::run_study`]) with its report: `report.html`
/// is rendered from the finished run in the results directory's staging
/// directory and put in place with the run's files, as one set (a report
/// that cannot be rendered fails the run and leaves the earlier results as
/// they were). A shard gets no report (`merge` writes the whole one).
/// Returns the run and the report's path, if written.
pub fn run_with_report(
    study: &crate::study::Study,
    opts: &crate::run::RunOptions,
    progress: &dyn Fn(u64),
) -> Result<(crate::run::RunResult, Option<PathBuf>)> {
    let out = OutDir::acquire(&opts.out_dir)?;
    let engine = crate::run::Engine::for_study(study, opts.backend, opts.precision)?;
    let run = crate::run::run_study_staged(study, opts, &engine, progress, &out)?;
    let report = if run.shard.is_none() {
        write_report(out.staging(), &[])?;
        Some(opts.out_dir.join("report.html"))
    } else {
        None
    };
    out.commit()?;
    Ok((run, report))
}

/// [`crate::run::shard::merge_shards`] with the merged run's ranking (a
/// ranking study's: ranking.csv and summary.json's ranking keys,
/// [`ranking::rank_merged`]) and report, all put in place as one set.
pub fn merge_with_report(
    dirs: &[PathBuf],
    out: &Path,
) -> Result<(crate::run::shard::MergeResult, Option<Ranking>, PathBuf)> {
    let mut ranked = None;
    let merged = crate::run::shard::merge_shards_with(dirs, out, &mut |staging: &Path| {
        ranked = ranking::rank_merged(staging)?.map(|(_, r)| r);
        write_report(staging, ranked.as_slice())?;
        Ok(())
    })?;
    Ok((merged, ranked, out.join("report.html")))
}

/// A ranking run ([`ranking::run_ranking`]) with its report: `report.html`
/// is rendered from the finished run before any of its files is in place,
/// and put in place after them (an error leaves none). Returns the run and
/// the report's path.
pub fn run_ranking_with_report(
    study: &Study,
    opts: &ranking::RunOptions,
    progress: &dyn Fn(u64, u64),
) -> Result<(ranking::RunResult, PathBuf)> {
    let path = opts.out_dir.join("report.html");
    let run = ranking::run_ranking(study, opts, progress, &|f: &Finished<'_>| {
        let html = render(&ReportInput {
            summary: f.summary,
            scenarios: Some(f.scenarios),
            space: f.space,
            rankings: std::slice::from_ref(f.ranking),
        })?;
        let report_path = f.dir.join("report.html");
        let mut file = AtomicFile::create(&report_path)?;
        file.write_all(html.as_bytes())
            .map_err(|e| Error::io("cannot write", &report_path, e))?;
        Ok(vec![file])
    })?;
    Ok((run, path))
}

// ---------------------------------------------------------------------------
// Data

/// What the report draws from the numeric columns of scenarios.csv, over
/// the rows whose status is ok: per column a histogram and an even
/// subsample for the scatter plots. Gathered in two streaming passes (the
/// histogram range, then the bins and the subsample), so memory does not
/// grow with the rows; values are taken as f32, which is plenty for a
/// chart.
struct Columns {
    names: Vec<String>,
    hists: Vec<Histogram>,
    /// Per column, its values on the ok rows `sample_rows` (NaN where a
    /// cell is missing or not a number).
    samples: Vec<Vec<f64>>,
    /// The ok-row indices of the subsample: every `stride`-th, at most
    /// [`SCATTER_POINTS`].
    sample_rows: Vec<usize>,
    rows: usize,
    /// Per column, its values on the ok rows among the file's first
    /// [`RANK_ROWS`] (the default ranking's data: the factors' and the
    /// headline outputs' columns; the others' are empty).
    ranked: Vec<Vec<f64>>,
}

impl Columns {
    fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    fn hist(&self, name: &str) -> Option<&Histogram> {
        self.index(name).map(|i| &self.hists[i])
    }

    fn sample(&self, name: &str) -> Option<&[f64]> {
        self.index(name).map(|i| self.samples[i].as_slice())
    }
}

/// The default ranking of a Monte Carlo report uses the file's first
/// `RANK_ROWS` rows (the rows are independent draws, or a quasi-random
/// sequence whose first 2^16 points are as even as any), which bounds its
/// memory (a few tens of MB) and time (seconds) whatever the run's size.
pub const RANK_ROWS: usize = 1 << 16;

/// Bins of `HIST_BINS` over the range of a column's finite values.
const HIST_BINS: usize = 30;

/// A histogram over the finite values of a column: equal bins spanning
/// their range (a range of width 0 or no values at all widened as
/// [`Histogram::span`] says).
struct Histogram {
    lo: f64,
    hi: f64,
    counts: Vec<u64>,
    /// Finite values.
    n: usize,
    /// The finite values' min and max (`min > max`: none).
    min: f64,
    max: f64,
}

impl Histogram {
    /// The drawn range from the values' min and max (`lo > hi`: none).
    fn span(lo: f64, hi: f64) -> (f64, f64) {
        if lo > hi {
            (0.0, 1.0)
        } else if hi > lo {
            (lo, hi)
        } else {
            let half = if lo != 0.0 { 0.05 * lo.abs() } else { 0.5 };
            (lo - half, lo + half)
        }
    }

    /// Empty bins over the range of values with this min and max.
    fn new(min: f64, max: f64, bins: usize) -> Self {
        let (lo, hi) = Self::span(min, max);
        Histogram {
            lo,
            hi,
            counts: vec![0; bins],
            n: 0,
            min,
            max,
        }
    }

    fn width(&self) -> f64 {
        (self.hi - self.lo) / self.counts.len() as f64
    }

    /// Counts a value (non-finite ones are left out).
    fn add(&mut self, v: f64) {
        if v.is_finite() {
            let w = self.width();
            let last = self.counts.len() - 1;
            self.counts[(((v - self.lo) / w) as usize).min(last)] += 1;
            self.n += 1;
        }
    }

    /// The histogram of `values`, in memory.
    #[cfg(test)]
    fn of(values: &[f64], bins: usize) -> Self {
        let (min, max) = min_max(values.iter().copied());
        let mut h = Self::new(min, max, bins);
        values.iter().for_each(|&v| h.add(v));
        h
    }
}

/// Min and max of the finite values (`(∞, −∞)` when there are none).
fn min_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// A run's per-scenario file, scenarios.csv or scenarios.parquet, read
/// row by row as the report wants it.
enum RowFile<'a> {
    Csv(&'a Path),
    Parquet(&'a Path),
}

/// A column the report reads: its position in the file, its name and, for
/// a choice factor, its labels (the value is the label's index).
type Wanted = (usize, String, Option<Vec<String>>);

impl RowFile<'_> {
    fn path(&self) -> &Path {
        match self {
            RowFile::Csv(p) | RowFile::Parquet(p) => p,
        }
    }

    fn parquet_error(&self, e: impl std::fmt::Display) -> Error {
        Error::input(
            self.path().display().to_string(),
            "scenarios.parquet",
            format!("not a readable Parquet file: {e}"),
        )
    }

    fn csv_reader(path: &Path) -> Result<csv::Reader<std::io::BufReader<std::fs::File>>> {
        let file = std::fs::File::open(path).map_err(|e| Error::unreadable(path, e))?;
        Ok(csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(std::io::BufReader::with_capacity(1 << 20, file)))
    }

    /// The Parquet file opened, its footer read.
    fn parquet_builder(
        &self,
    ) -> Result<parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder<std::fs::File>> {
        let path = self.path();
        let file = std::fs::File::open(path).map_err(|e| Error::unreadable(path, e))?;
        parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
            .map_err(|e| self.parquet_error(e))
    }

    fn parquet_reader(
        &self,
        columns: &[usize],
    ) -> Result<parquet::arrow::arrow_reader::ParquetRecordBatchReader> {
        let b = self.parquet_builder()?;
        let mask =
            parquet::arrow::ProjectionMask::roots(b.parquet_schema(), columns.iter().copied());
        b.with_projection(mask)
            .with_batch_size(8192)
            .build()
            .map_err(|e| self.parquet_error(e))
    }

    /// The column names.
    fn header(&self) -> Result<Vec<String>> {
        match self {
            RowFile::Csv(path) => {
                let mut r = Self::csv_reader(path)?;
                Ok(r.headers()
                    .map_err(|e| csv_error(path, e))?
                    .iter()
                    .map(|h| h.trim().to_string())
                    .collect())
            }
            RowFile::Parquet(_) => {
                let b = self.parquet_builder()?;
                Ok(b.schema()
                    .fields()
                    .iter()
                    .map(|f| f.name().clone())
                    .collect())
            }
        }
    }

    /// One pass over the rows: `each(ok_row, file_row, values)` for the rows whose
    /// `status` (column `status`, if any) is ok, with the `wanted` columns'
    /// values as f32 (NaN where missing or not a number); returns the row
    /// count.
    fn scan(
        &self,
        status: Option<usize>,
        wanted: &[Wanted],
        each: &mut dyn FnMut(usize, usize, &[f64]),
    ) -> Result<usize> {
        let mut rows = 0;
        let mut ok = 0;
        let mut vals = vec![0.0; wanted.len()];
        let label_value = |labels: &[String], cell: &str| {
            labels
                .iter()
                .position(|x| x == cell)
                .map_or(f64::NAN, |p| p as f64)
        };
        match self {
            RowFile::Csv(path) => {
                let mut r = Self::csv_reader(path)?;
                r.headers().map_err(|e| csv_error(path, e))?;
                let mut rec = csv::StringRecord::new();
                while r.read_record(&mut rec).map_err(|e| csv_error(path, e))? {
                    rows += 1;
                    if status.is_some_and(|s| rec.get(s).map(str::trim) != Some("ok")) {
                        continue;
                    }
                    for ((i, _, labels), v) in wanted.iter().zip(vals.iter_mut()) {
                        let cell = rec.get(*i).unwrap_or("").trim();
                        let x = match labels {
                            Some(l) => label_value(l, cell),
                            None => match cell {
                                "true" => 1.0,
                                "false" => 0.0,
                                _ => cell.parse::<f64>().unwrap_or(f64::NAN),
                            },
                        };
                        *v = f64::from(x as f32);
                    }
                    each(ok, rows - 1, &vals);
                    ok += 1;
                }
            }
            RowFile::Parquet(_) => {
                use arrow_array::cast::AsArray as _;
                use arrow_array::{Array, ArrayRef};
                use arrow_schema::DataType;
                // The projection keeps the file's column order: find each
                // wanted column (and status) in the batch by name.
                let mut columns: Vec<usize> = wanted.iter().map(|w| w.0).collect();
                columns.extend(status);
                let reader = self.parquet_reader(&columns)?;
                use arrow_array::types::{Float32Type, Float64Type, UInt64Type};
                /// A numeric column as f64 per row (NaN for null).
                fn numbers<P: arrow_array::ArrowPrimitiveType>(
                    a: &ArrayRef,
                    to_f64: impl Fn(P::Native) -> f64,
                ) -> Vec<f64> {
                    let a = a.as_primitive::<P>();
                    (0..a.len())
                        .map(|i| {
                            if a.is_null(i) {
                                f64::NAN
                            } else {
                                to_f64(a.value(i))
                            }
                        })
                        .collect()
                }
                // A column as f64 values per row (NaN for null or a label
                // not in `labels`).
                let values = |a: &ArrayRef, labels: Option<&Vec<String>>| -> Result<Vec<f64>> {
                    let n = a.len();
                    let v: Vec<f64> = match a.data_type() {
                        DataType::Utf8 => {
                            let a = a.as_string::<i32>();
                            (0..n)
                                .map(|i| match (a.is_null(i), labels) {
                                    (true, _) => f64::NAN,
                                    (false, Some(l)) => label_value(l, a.value(i)),
                                    (false, None) => a.value(i).parse().unwrap_or(f64::NAN),
                                })
                                .collect()
                        }
                        DataType::Float64 => numbers::<Float64Type>(a, |x| x),
                        DataType::Float32 => numbers::<Float32Type>(a, f64::from),
                        DataType::UInt64 => numbers::<UInt64Type>(a, |x| x as f64),
                        DataType::Boolean => {
                            let a = a.as_boolean();
                            (0..n)
                                .map(|i| match (a.is_null(i), a.value(i)) {
                                    (true, _) => f64::NAN,
                                    (false, b) => f64::from(u8::from(b)),
                                })
                                .collect()
                        }
                        other => {
                            return Err(self.parquet_error(format!(
                                "a column of type {other}, which chairsim does not write"
                            )));
                        }
                    };
                    Ok(v)
                };
                for batch in reader {
                    let batch = batch.map_err(|e| self.parquet_error(e))?;
                    let column = |name: &str| {
                        batch
                            .column_by_name(name)
                            .ok_or_else(|| self.parquet_error(format!("no column `{name}`")))
                    };
                    let is_ok: Option<Vec<bool>> = match status {
                        Some(_) => {
                            let a = column("status")?;
                            let a = a.as_string_opt::<i32>().ok_or_else(|| {
                                self.parquet_error("column `status` is not a string column")
                            })?;
                            Some(
                                (0..a.len())
                                    .map(|i| a.is_valid(i) && a.value(i) == "ok")
                                    .collect(),
                            )
                        }
                        None => None,
                    };
                    let cols: Vec<Vec<f64>> = wanted
                        .iter()
                        .map(|(_, name, labels)| values(column(name)?, labels.as_ref()))
                        .collect::<Result<_>>()?;
                    for r in 0..batch.num_rows() {
                        rows += 1;
                        if is_ok.as_ref().is_some_and(|o| !o[r]) {
                            continue;
                        }
                        for (c, v) in cols.iter().zip(vals.iter_mut()) {
                            *v = f64::from(c[r] as f32);
                        }
                        each(ok, rows - 1, &vals);
                        ok += 1;
                    }
                }
            }
        }
        Ok(rows)
    }
}

fn csv_error(path: &Path, e: csv::Error) -> Error {
    Error::Csv {
        path: path.to_path_buf(),
        source: e,
    }
}

/// Reads the factor and output columns of the per-scenario file `path`
/// (scenarios.csv or, by its extension, scenarios.parquet) over its ok
/// rows; no columns without one (a `--format none` run).
fn read_columns(
    path: Option<&Path>,
    space: &Space,
    outputs: &[String],
    also_ranked: &[String],
) -> Result<Columns> {
    let Some(path) = path else {
        return Ok(Columns {
            names: Vec::new(),
            hists: Vec::new(),
            samples: Vec::new(),
            sample_rows: Vec::new(),
            rows: 0,
            ranked: Vec::new(),
        });
    };
    let file = if path.extension().is_some_and(|e| e == "parquet") {
        RowFile::Parquet(path)
    } else {
        RowFile::Csv(path)
    };
    let head = file.header()?;
    crate::limits::repeated_column(&path.display().to_string(), &head)?;
    let status = head.iter().position(|h| h == "status");
    let mut wanted: Vec<Wanted> = Vec::new();
    for f in &space.factors {
        if let Some(i) = head.iter().position(|h| *h == f.name) {
            let labels = match &f.dist {
                Distribution::Choice { values, .. } => Some(values.clone()),
                _ => None,
            };
            wanted.push((i, f.name.clone(), labels));
        }
    }
    for o in outputs {
        if let Some(i) = head.iter().position(|h| h == o) {
            wanted.push((i, o.clone(), None));
        }
    }
    // Pass 1: each column's range and the ok rows.
    let mut range = vec![(f64::INFINITY, f64::NEG_INFINITY); wanted.len()];
    let mut ok_rows: usize = 0;
    let rows = file.scan(status, &wanted, &mut |_, _, vals| {
        ok_rows += 1;
        for (m, &v) in range.iter_mut().zip(vals) {
            *m = min_max([m.0, m.1, v].into_iter());
        }
    })?;
    // Pass 2: the bins and the scatter subsample.
    let stride = ok_rows.div_ceil(SCATTER_POINTS).max(1);
    let mut hists: Vec<Histogram> = range
        .iter()
        .map(|&(a, b)| Histogram::new(a, b, HIST_BINS))
        .collect();
    let mut samples = vec![Vec::new(); wanted.len()];
    let mut sample_rows = Vec::new();
    // The default ranking's columns only: the factors and the headline
    // outputs.
    let headlines = ranking::headline_outputs(outputs);
    let rank_column: Vec<bool> = wanted
        .iter()
        .map(|(_, name, _)| {
            space.factors.iter().any(|f| &f.name == name)
                || headlines.contains(name)
                || also_ranked.contains(name)
        })
        .collect();
    let mut ranked = vec![Vec::new(); wanted.len()];
    file.scan(status, &wanted, &mut |i, file_row, vals| {
        for (h, &v) in hists.iter_mut().zip(vals) {
            h.add(v);
        }
        if file_row < RANK_ROWS {
            for ((r, &v), _) in ranked
                .iter_mut()
                .zip(vals)
                .zip(&rank_column)
                .filter(|(_, keep)| **keep)
            {
                r.push(v);
            }
        }
        if i % stride == 0 {
            sample_rows.push(i);
            for (s, &v) in samples.iter_mut().zip(vals) {
                s.push(v);
            }
        }
    })?;
    Ok(Columns {
        names: wanted.into_iter().map(|(_, n, _)| n).collect(),
        hists,
        samples,
        sample_rows,
        rows,
        ranked,
    })
}

// ---------------------------------------------------------------------------
// HTML

use crate::html::{escape as esc, number as fmt, tick};

/// A varied parameter's distribution (summary.json's `distribution`, as
/// the study wrote it) as people read it, with the parameter's `unit`:
/// "uniform, 0.3 to 0.6", "normal, mean 78 kg, sd 15 kg, within 50 to
/// 115 kg", "true with probability 0.8", "one of none, straps, docking".
fn distribution_text(d: &Value, unit: &str) -> String {
    let Some(m) = d.as_object() else {
        return d.to_string();
    };
    let u = match unit {
        "" | "-" | "bool" | "choice" | "path" => String::new(),
        u => format!(" {u}"),
    };
    let text = |k: &str| m.get(k).map(json_plain);
    let kind = m.get("dist").and_then(Value::as_str).unwrap_or("");
    let made = match kind {
        "uniform" => (|| Some(format!("uniform, {} to {}{u}", text("min")?, text("max")?)))(),
        "triangular" => (|| {
            Some(format!(
                "triangular, {} to {}{u}, mode {}{u}",
                text("min")?,
                text("max")?,
                text("mode")?
            ))
        })(),
        "normal" => (|| {
            Some(format!(
                "normal, mean {}{u}, sd {}{u}",
                text("mean")?,
                text("sd")?
            ))
        })(),
        "truncnormal" => (|| {
            Some(format!(
                "normal, mean {}{u}, sd {}{u}, within {} to {}{u}",
                text("mean")?,
                text("sd")?,
                text("min")?,
                text("max")?
            ))
        })(),
        "bernoulli" => text("p").map(|p| format!("true with probability {p}")),
        "choice" => m.get("values").and_then(Value::as_array).map(|values| {
            let names: Vec<String> = values.iter().map(json_plain).collect();
            match m.get("weights").and_then(Value::as_array) {
                Some(w) if !w.is_empty() => {
                    let w: Vec<String> = w.iter().map(json_plain).collect();
                    format!("one of {} (weights {})", names.join(", "), w.join(", "))
                }
                _ => format!("one of {}, equally likely", names.join(", ")),
            }
        }),
        _ => None,
    };
    // Any other kind (lognormal: its parameters are ln x's, no unit) or
    // key: the kind and its parameters as written.
    made.unwrap_or_else(|| {
        let params: Vec<String> = m
            .iter()
            .filter(|(k, _)| *k != "dist")
            .map(|(k, v)| format!("{k} {}", json_plain(v)))
            .collect();
        format!("{kind}, {}", params.join(", "))
    })
}

/// A JSON value as plain text: strings unquoted, numbers as written.
fn json_plain(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn json_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Null => "–".to_string(),
        Value::Number(n) if n.is_u64() || n.is_i64() => n.to_string(),
        Value::Number(n) => n.as_f64().map_or(n.to_string(), fmt),
        other => other.to_string(),
    }
}

const STYLE: &str = "
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,Helvetica,Arial,sans-serif;color:#1d2430;background:#fff;max-width:1120px;margin:0 auto;padding:16px 24px 48px;line-height:1.4}
h1{font-size:1.6em;margin:.2em 0 .1em}h2{font-size:1.25em;margin:1.6em 0 .5em;padding-bottom:.2em;border-bottom:2px solid #1f77b4}
h3{font-size:1.05em;margin:1.2em 0 .4em}
p.sub{color:#556;margin:.1em 0 1em}
table{border-collapse:collapse;margin:.4em 0 1em;font-size:.92em}
th,td{padding:3px 10px;border-bottom:1px solid #e3e6ea;text-align:left;vertical-align:top}
th{background:#f4f6f8;font-weight:600}
td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
code{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.95em}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(500px,1fr));gap:10px 18px}
.grid3{display:grid;grid-template-columns:repeat(auto-fill,minmax(340px,1fr));gap:10px 14px}
figure{margin:0}svg{display:block;max-width:100%;height:auto}
.note{color:#556;font-size:.9em}
.warn{color:#8a4b00}
details{margin:.4em 0 1em}summary{cursor:pointer;color:#1f4f8a}
.cols{display:flex;flex-wrap:wrap;gap:0 32px}
";

/// Renders the report page.
pub fn render(input: &ReportInput) -> Result<String> {
    let s = input.summary;
    let name = s.get("study").and_then(Value::as_str).unwrap_or("study");
    let outputs: Vec<String> = s
        .get("outputs")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    // The default ranking's rows also hold the outputs `[report] limits`
    // names, for the maps.
    let limited: Vec<String> = maps::requested(s).1.into_iter().map(|l| l.0).collect();
    let cols = read_columns(input.scenarios, input.space, &outputs, &limited)?;
    let mut h = String::with_capacity(1 << 20);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>chairsim report: {}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n",
        esc(name)
    );
    let sampler = s.get("sampler").and_then(Value::as_str).unwrap_or("?");
    let n_scen = s
        .pointer("/summary/n_scenarios")
        .and_then(Value::as_u64)
        .unwrap_or(cols.rows as u64);
    let n_ok = s.pointer("/summary/n_ok").and_then(Value::as_u64);
    let _ = write!(
        h,
        "<h1>chairsim report: {}</h1>\n<p class=\"sub\">{} scenarios ({} ok), sampler <code>{}</code>, seed {}, chairsim {}{}</p>\n",
        esc(name),
        n_scen,
        n_ok.map_or("?".into(), |n| n.to_string()),
        esc(sampler),
        s.get("seed").map_or("?".into(), json_text),
        esc(&s
            .pointer("/manifest/chairsim_version")
            .map_or("?".into(), json_text)),
        match input.rankings {
            [] => String::new(),
            r => format!(
                ", ranked by {}",
                r.iter()
                    .map(|r| format!("<code>{}</code>", r.method.name()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    );
    study_section(&mut h, s);
    probability_section(&mut h, s)?;
    // The answer to "which factors matter" first: the Monte Carlo run's own
    // ranking, then the design's and those `chairsim rank` added.
    let own = if input.rankings.iter().any(|r| r.method == Method::GivenData) {
        None
    } else {
        default_ranking(s, &cols, input.space)
    };
    match own
        .as_ref()
        .map(Ok)
        .or_else(|| no_ranking_reason(s, &cols, input.space).map(Err))
    {
        Some(Ok(r)) => {
            let units = r.outputs.first().map_or(0, |o| o.units);
            let scope = (units < cols.rows).then(|| {
                format!(
                    "Ranked on the first {units} of the run's {} scenarios (the rows are independent draws, or quasi-random points whose first ones cover the space evenly); chairsim rank DIR --method given-data ranks all of them.",
                    cols.rows
                )
            });
            ranking_section(&mut h, s, r, &cols, input.space, scope.as_deref())?
        }
        Some(Err(why)) => {
            let _ = writeln!(
                h,
                "<h2>Which factors matter</h2>\n<p class=\"note\">{}</p>",
                esc(&why)
            );
        }
        None => {}
    }
    for r in input.rankings {
        ranking_section(&mut h, s, r, &cols, input.space, None)?;
    }
    if ranks_its_own_rows(s, input.space) {
        let (quantities, events) = headline_split(&cols);
        let ranked = own.as_ref().or_else(|| {
            input
                .rankings
                .iter()
                .find(|r| r.method == Method::GivenData)
        });
        conditional::section(&mut h, &cols, input.space, &quantities, &events, ranked)?;
        maps::section(&mut h, s, &cols, input.space, &events)?;
    }
    distribution_section(&mut h, s, &cols, &outputs)?;
    h.push_str(
        "<p class=\"note\">Written by chairsim (<code>chairsim run</code> / <code>chairsim rank</code>); every chart is inline SVG, the page loads nothing.</p>\n</body>\n</html>\n",
    );
    Ok(h)
}

/// Whether a run's report ranks its factors from its own rows: a Monte
/// Carlo run (not a Saltelli or Morris design, which has its own ranking)
/// that varies something.
fn ranks_its_own_rows(s: &Value, space: &Space) -> bool {
    let sampler = s.get("sampler").and_then(Value::as_str).unwrap_or("");
    !matches!(sampler, "saltelli" | "morris") && space.k() > 0
}

/// Whether an event's column (0 or 1 per row) holds both: an event that
/// happens in some rows and not in all.
fn varies(event: &[f64]) -> bool {
    let k = event.iter().filter(|&&v| v == 1.0).count();
    k > 0 && k < event.len()
}

/// The headline outputs among the columns: those shown as quantiles, and
/// the events.
fn headline_split(cols: &Columns) -> (Vec<String>, Vec<String>) {
    let present = |v: Vec<&'static str>| -> Vec<String> {
        v.into_iter()
            .filter(|o| cols.index(o).is_some())
            .map(str::to_string)
            .collect()
    };
    let mut quantities = Vec::new();
    let mut events = Vec::new();
    for m in ModelKind::ALL {
        let h = m.headlines();
        quantities.extend(present(h.quantiles));
        events.extend(present(h.events));
    }
    (quantities, events)
}

/// Why a Monte Carlo run's report has no ranking of its own, if it has
/// none: no per-scenario rows (`--format none`) or no headline outputs.
fn no_ranking_reason(s: &Value, cols: &Columns, space: &Space) -> Option<String> {
    if !ranks_its_own_rows(s, space) {
        return None;
    }
    if cols.names.is_empty() {
        return Some(
            "This run wrote no per-scenario rows (--format none), and the ranking is computed from them: run it with --format csv or parquet to see which factors matter.".into(),
        );
    }
    if ranking::headline_outputs(&cols.names).is_empty() {
        return Some(
            "The run wrote none of its model's headline outputs, which the ranking ranks; add them to the study's outputs, or rank others with chairsim rank DIR --method given-data --output NAME.".into(),
        );
    }
    None
}

/// A Monte Carlo run's ranking from its own rows ([`Method::GivenData`]
/// on the first [`RANK_ROWS`] rows), for its headline outputs and events.
fn default_ranking(s: &Value, cols: &Columns, space: &Space) -> Option<Ranking> {
    if !ranks_its_own_rows(s, space) || cols.names.is_empty() {
        return None;
    }
    let outputs = ranking::headline_outputs(&cols.names);
    if outputs.is_empty() {
        return None;
    }
    let x: Vec<&Vec<f64>> = space
        .factors
        .iter()
        .map(|f| cols.index(&f.name).map(|i| &cols.ranked[i]))
        .collect::<Option<_>>()?;
    let units = cols.rows.min(RANK_ROWS);
    let ok = x.first().map_or(0, |c| c.len());
    let mut excluded = Vec::new();
    let data = outputs
        .iter()
        .map(|o| {
            let y = &cols.ranked[cols.index(o).expect("a headline output among the columns")];
            let keep: Vec<usize> = (0..ok).filter(|&r| y[r].is_finite()).collect();
            excluded.push(crate::sensitivity::samples::Exclusions {
                not_ok: units - ok,
                missing: ok - keep.len(),
            });
            (
                x.iter()
                    .map(|c| keep.iter().map(|&r| c[r]).collect())
                    .collect(),
                keep.iter().map(|&r| y[r]).collect(),
            )
        })
        .collect();
    let sampler = s.get("sampler").and_then(Value::as_str).unwrap_or("");
    let seed = s.get("seed").and_then(Value::as_u64).unwrap_or(0);
    Some(ranking::given_data_ranking(
        space, &outputs, data, &excluded, units, sampler, seed,
    ))
}

fn study_section(h: &mut String, s: &Value) {
    h.push_str("<h2>Study and run</h2>\n<div class=\"cols\"><table>\n");
    let row = |h: &mut String, k: &str, v: String| {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(k), v);
    };
    for (k, key) in [
        ("study", "/study"),
        ("source", "/source"),
        ("model", "/model"),
        ("sampler", "/sampler"),
        ("seed", "/seed"),
        ("scenarios", "/summary/n_scenarios"),
    ] {
        if let Some(v) = s.pointer(key) {
            row(h, k, esc(&json_text(v)));
        }
    }
    if let Some(r) = s.get("ranking").filter(|r| !r.is_null()) {
        let g = |k: &str| r.get(k).map_or("–".to_string(), json_text);
        let design = if g("sampler") == "saltelli" {
            format!(
                "Saltelli: N = {} base rows (of at most {}) × {} blocks × {} replicate(s){}",
                g("n"),
                g("n_max"),
                g("rows_per_unit"),
                g("replicates"),
                if r.get("second_order").and_then(Value::as_bool) == Some(true) {
                    ", with second order"
                } else {
                    ""
                }
            )
        } else {
            format!(
                "Morris: {} trajectories × {} steps, {} levels",
                g("n"),
                g("rows_per_unit"),
                g("levels")
            )
        };
        row(h, "design", esc(&design));
        if let Some(t) = r.get("target_ci").filter(|t| !t.is_null()) {
            let reached = r.get("target_reached").and_then(Value::as_bool);
            row(
                h,
                "target_ci",
                esc(&format!(
                    "every ST half-width ≤ {}: {}",
                    json_text(t),
                    match reached {
                        Some(true) => "reached",
                        Some(false) => "not reached (N ran out)",
                        None => "–",
                    }
                )),
            );
        }
    }
    h.push_str("</table>\n<table>\n");
    if let Some(m) = s.get("manifest").and_then(Value::as_object) {
        for (k, v) in m {
            if v.is_null() {
                continue;
            }
            row(h, k, esc(&json_text(v)));
        }
    }
    h.push_str("</table></div>\n");
    if let Some(varied) = s.get("varied").and_then(Value::as_array) {
        h.push_str("<h3>Varied parameters</h3>\n<table><tr><th>parameter</th><th>distribution</th><th>clamped scenarios</th></tr>\n");
        let model = ModelKind::named_or_crash(s.get("model").and_then(Value::as_str));
        for v in varied {
            let name = v.get("name").map_or("?".into(), json_text);
            let unit = model
                .params()
                .iter()
                .find(|p| p.name == name)
                .map_or("", |p| p.unit);
            let dist = v
                .get("distribution")
                .map_or("?".into(), |d| distribution_text(d, unit));
            let clamped = v.get("clamped_scenarios").map_or("0".into(), json_text);
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td class=\"n\">{}</td></tr>",
                esc(&name),
                esc(&dist),
                esc(&clamped)
            );
        }
        h.push_str("</table>\n");
    }
    if let Some(fixed) = s.get("fixed").and_then(Value::as_object) {
        h.push_str("<details><summary>Fixed parameters</summary>\n<table>\n");
        for (k, v) in fixed {
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td></tr>",
                esc(k),
                esc(&json_text(v))
            );
        }
        h.push_str("</table></details>\n");
    }
}

fn probability_section(h: &mut String, s: &Value) -> Result<()> {
    // The headline events of the run's model's output registry.
    let model = ModelKind::named_or_crash(s.get("model").and_then(Value::as_str));
    let title = model.registry().events_title;
    let events = model.headlines().events;
    let mut items = Vec::new();
    for &name in &events {
        let Some(o) = s.pointer(&format!("/summary/{name}")) else {
            continue;
        };
        let g = |k: &str| o.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
        let n = o.get("n").and_then(Value::as_u64).unwrap_or(0);
        items.push((name, g("probability"), g("ci_low"), g("ci_high"), n));
    }
    let _ = writeln!(h, "<h2>{title}</h2>");
    if items.is_empty() {
        let names: Vec<String> = events.iter().map(|e| format!("<code>{e}</code>")).collect();
        let _ = writeln!(
            h,
            "<p class=\"note\">The run recorded none of {}.</p>",
            names.join(", ")
        );
    } else {
        h.push_str("<div class=\"cols\"><table><tr><th>event</th><th>probability</th><th>95 % interval (Wilson)</th><th>scenarios</th></tr>\n");
        for (name, p, lo, hi, n) in &items {
            let _ = writeln!(
                h,
                "<tr><td><code>{name}</code></td><td class=\"n\">{}</td><td class=\"n\">[{}, {}]</td><td class=\"n\">{n}</td></tr>",
                fmt(*p),
                fmt(*lo),
                fmt(*hi)
            );
        }
        h.push_str("</table>\n");
        let bars: Vec<(String, f64, f64, f64)> = items
            .iter()
            .map(|(n, p, lo, hi, _)| (n.to_string(), *p, *lo, *hi))
            .collect();
        h.push_str(&figure(probability_svg(&bars)?));
        h.push_str("</div>\n");
    }
    if let Some(c) = s
        .pointer("/summary/status_counts")
        .and_then(Value::as_object)
    {
        let parts: Vec<String> = c
            .iter()
            .filter(|(_, v)| v.as_u64().unwrap_or(0) > 0)
            .map(|(k, v)| format!("{} {}", esc(k), json_text(v)))
            .collect();
        let _ = writeln!(
            h,
            "<p class=\"note\">Status of the scenarios: {}. Statistics are over the scenarios whose status is ok.</p>",
            parts.join(", ")
        );
    }
    for (key, what) in [
        ("contact_part_counts", "First contact by part"),
        ("comfort_class_counts", "Comfort class (Luo et al. Table 1)"),
    ] {
        let Some(c) = s
            .pointer(&format!("/summary/{key}"))
            .and_then(Value::as_object)
        else {
            continue;
        };
        let parts: Vec<String> = c
            .iter()
            .filter(|(_, v)| v.as_u64().unwrap_or(0) > 0)
            .map(|(k, v)| format!("{} {}", esc(k), json_text(v)))
            .collect();
        if !parts.is_empty() {
            let _ = writeln!(h, "<p class=\"note\">{what}: {}.</p>", parts.join(", "));
        }
    }
    Ok(())
}

fn unit_of(name: &str) -> &'static str {
    crate::study::output_spec_named(name).map_or("", |o| o.unit)
}

/// The event an output exists only given ([`crate::registry::OutputSpec::defined_when`]).
fn given(name: &str) -> Option<&'static str> {
    crate::study::output_spec_named(name).and_then(|o| o.defined_when)
}

/// " (given <event>)" after a conditional output's name, else nothing.
fn given_text(name: &str) -> String {
    given(name).map_or(String::new(), |e| {
        format!(" <span class=\"note\">given <code>{}</code></span>", esc(e))
    })
}

fn axis_label(name: &str) -> String {
    match unit_of(name) {
        "" | "-" | "bool" => name.to_string(),
        u => format!("{name} ({u})"),
    }
}

fn distribution_section(
    h: &mut String,
    s: &Value,
    cols: &Columns,
    outputs: &[String],
) -> Result<()> {
    h.push_str("<h2>Output distributions</h2>\n");
    let real: Vec<&String> = outputs
        .iter()
        .filter(|o| crate::study::output_spec_named(o).is_some_and(|c| c.kind == OutputKind::Real))
        .collect();
    if real.is_empty() {
        h.push_str("<p class=\"note\">No real-valued output in this run.</p>\n");
        return Ok(());
    }
    if cols.names.is_empty() {
        h.push_str("<p class=\"note\">This run wrote no per-scenario file (<code>--format none</code>): the table is from summary.json; histograms need the rows of a <code>csv</code> or <code>parquet</code> run.</p>\n");
    }
    h.push_str("<table><tr><th>output</th><th>unit</th><th>n</th><th>mean</th><th>sd</th><th>p5</th><th>p50</th><th>p95</th><th>p99</th></tr>\n");
    for o in &real {
        let Some(v) = s.pointer(&format!("/summary/{o}")) else {
            continue;
        };
        let g = |k: &str| v.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
            esc(o),
            given_text(o),
            esc(unit_of(o)),
            fmt(g("n")),
            fmt(g("mean")),
            fmt(g("sd")),
            fmt(g("p5")),
            fmt(g("p50")),
            fmt(g("p95")),
            fmt(g("p99"))
        );
    }
    h.push_str("</table>\n<div class=\"grid\">\n");
    let mut constant = Vec::new();
    for o in &real {
        let Some(hist) = cols.hist(o) else { continue };
        // A constant output (a symmetric road's lateral signals) has no
        // distribution to draw.
        if hist.n > 0 && hist.min == hist.max {
            constant.push(format!("<code>{}</code> = {}", esc(o), fmt(hist.min)));
            continue;
        }
        let title = match given(o) {
            Some(event) => format!("{o} (given {event})"),
            None => o.to_string(),
        };
        h.push_str(&figure(histogram_of(&title, &axis_label(o), hist)?));
    }
    h.push_str("</div>\n");
    let conditional: Vec<String> = real
        .iter()
        .filter_map(|o| {
            given(o).map(|e| format!("<code>{}</code> given <code>{}</code>", esc(o), esc(e)))
        })
        .collect();
    if !conditional.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"note\">Statistics of an output that exists only given an event are over the scenarios where the event happened (n above), not over every ok scenario: {}.</p>",
            conditional.join(", ")
        );
    }
    if !constant.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"note\">Constant over the run (no histogram): {}.</p>",
            constant.join(", ")
        );
    }
    Ok(())
}

fn exclusion_text(o: &OutputRanking, unit: &str) -> String {
    let e = &o.excluded;
    if e.total() == 0 {
        return format!("all {} {unit} used", o.units);
    }
    let missing = match given(&o.output) {
        Some(event) => format!("{} without a {event}: ranked given {event}", e.missing),
        None => format!("{} with a missing value", e.missing),
    };
    format!(
        "{} of {} {unit} excluded ({} with a scenario whose status is not ok, {missing})",
        e.total(),
        o.units,
        e.not_ok,
    )
}

fn ranking_section(
    h: &mut String,
    s: &Value,
    r: &Ranking,
    cols: &Columns,
    space: &Space,
    scope: Option<&str>,
) -> Result<()> {
    let what = match r.method {
        Method::Sobol => {
            "Sobol' indices: ST, the total effect (everything the factor does, alone and with others), ranks the factors; S1 is the first-order (main) effect. Both are fractions of the output variance"
        }
        Method::Morris => {
            "Morris elementary effects: μ* (mean absolute effect of a grid step, in output units) ranks the factors; σ measures non-linearity and interactions"
        }
        Method::Prcc => {
            "partial rank correlation coefficients (−1 to 1): monotone influence with the other factors' ranks held fixed; ranked by magnitude"
        }
        Method::Src => {
            "standardised regression coefficients: linear influence in output standard deviations per input standard deviation; ranked by magnitude"
        }
        Method::GivenData => {
            "first-order Sobol' indices S1 estimated from this run's own scenarios: the share of the output's variance that each factor explains alone (the variance of the output's mean over classes of the factor's values, bias-corrected; 0 for a factor without influence, 1 for a factor that decides the output). It assumes nothing of the model (not linearity, not monotonicity) and treats choice and true/false factors as classes; a value a little below 0 (a few thousandths; on the quasi-random sobol sampler's rows down to about −(M − 1)/(n − M) for M classes of n rows) is a factor without detectable influence. PRCC beside it gives the direction (positive: more of the factor, more of the output) for the factors that have one. S1 leaves out what factors do together; a sampler = \"saltelli\" study measures that (ST)"
        }
    };
    let title = match r.method {
        Method::GivenData => "Which factors matter (given-data)".to_string(),
        m => format!("Ranking ({})", m.name()),
    };
    let _ = writeln!(
        h,
        "<h2>{}</h2>\n<p>{}. Intervals: {}. Rule for failed scenarios: a {} with any scenario whose status is not ok, or with a missing value, is dropped whole and counted.</p>",
        esc(&title),
        esc(what),
        esc(&r.intervals),
        match r.unit {
            "base rows" => "base row (all its blocks)",
            "trajectories" => "trajectory",
            _ => "row",
        }
    );
    if let Some(scope) = scope {
        let _ = writeln!(h, "<p class=\"note\">{}</p>", esc(scope));
    }
    // At a glance: the top three factors of every output.
    h.push_str("<table><tr><th>output</th><th>1st</th><th>2nd</th><th>3rd</th></tr>\n");
    for o in &r.outputs {
        let _ = write!(h, "<tr><td><code>{}</code></td>", esc(&o.output));
        match o.main() {
            Some(m) => {
                let order = m.order();
                for k in 0..3 {
                    match order.get(k) {
                        Some(&i) => {
                            let _ = write!(
                                h,
                                "<td><code>{}</code> {} {} [{}, {}]</td>",
                                esc(&m.labels[i]),
                                esc(m.name),
                                fmt(m.values[i]),
                                fmt(m.ci[i].low),
                                fmt(m.ci[i].high)
                            );
                        }
                        None => h.push_str("<td></td>"),
                    }
                }
            }
            None => h.push_str("<td colspan=\"3\" class=\"warn\">no ranking</td>"),
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
    let weak: Vec<&str> = r
        .outputs
        .iter()
        .filter(|o| o.weakness(r.unit).is_some())
        .map(|o| o.output.as_str())
        .collect();
    if !weak.is_empty() {
        let _ = writeln!(
            h,
            "<p class=\"warn\">{} of {} rankings are not settled yet ({}): see each below for why and about how many {} would settle it.</p>",
            weak.len(),
            r.outputs.len(),
            weak.iter()
                .map(|o| format!("<code>{}</code>", esc(o)))
                .collect::<Vec<_>>()
                .join(", "),
            esc(r.unit),
        );
    }
    for o in &r.outputs {
        let _ = writeln!(
            h,
            "<h3>{}</h3>\n<p class=\"note\">{}{}</p>",
            esc(&axis_label(&o.output)),
            esc(&exclusion_text(o, r.unit)),
            o.r2.map_or(String::new(), |r2| format!("; R² of the fit {}", fmt(r2)))
        );
        let sets = match &o.indices {
            Ok(sets) => sets,
            Err(e) => {
                let _ = writeln!(
                    h,
                    "<p class=\"warn\">No ranking for this output: {}.</p>",
                    esc(e)
                );
                continue;
            }
        };
        if let Some(weak) = o.weakness(r.unit) {
            let _ = writeln!(
                h,
                "<p class=\"warn\">Not settled yet: {}.</p>",
                esc(&weak.to_string())
            );
        }
        let main = &sets[0];
        let second = (r.method == Method::Sobol).then(|| &sets[1]);
        h.push_str(&figure(tornado_svg(
            &format!("{}: {}", o.output, main.name),
            main,
            second,
        )?));
        // The table: rank, factor, every per-factor set.
        let per_factor: Vec<&IndexSet> = sets
            .iter()
            .filter(|x| x.labels.len() == r.factors.len() && x.name != "S2")
            .collect();
        h.push_str("<table><tr><th>rank</th><th>factor</th>");
        for set in &per_factor {
            let _ = write!(
                h,
                "<th>{}</th><th>{:.0} % interval</th>",
                esc(set.name),
                100.0 * r.confidence
            );
        }
        h.push_str("</tr>\n");
        let ranks = main.ranks();
        for i in main.order() {
            let _ = write!(
                h,
                "<tr><td class=\"n\">{}</td><td><code>{}</code></td>",
                ranks[i],
                esc(&main.labels[i])
            );
            for set in &per_factor {
                let _ = write!(
                    h,
                    "<td class=\"n\">{}</td><td class=\"n\">[{}, {}]</td>",
                    fmt(set.values[i]),
                    fmt(set.ci[i].low),
                    fmt(set.ci[i].high)
                );
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table>\n");
        if let Some(s2) = sets.iter().find(|x| x.name == "S2") {
            let order = s2.order();
            h.push_str("<details><summary>Second-order indices S2 (largest first)</summary><table><tr><th>pair</th><th>S2</th><th>interval</th></tr>\n");
            for &i in order.iter().take(15) {
                let _ = writeln!(
                    h,
                    "<tr><td><code>{}</code></td><td class=\"n\">{}</td><td class=\"n\">[{}, {}]</td></tr>",
                    esc(&s2.labels[i]),
                    fmt(s2.values[i]),
                    fmt(s2.ci[i].low),
                    fmt(s2.ci[i].high)
                );
            }
            h.push_str("</table></details>\n");
        }
        // Scatter plots of the top three factors (a Monte Carlo run's own
        // ranking has the conditional views instead, which show the same
        // dependence as medians, percentiles and probabilities per class).
        let scatter = r.method != Method::GivenData;
        if let Some(y) = cols.sample(&o.output).filter(|_| scatter) {
            h.push_str("<div class=\"grid3\">\n");
            for &i in main.order().iter().take(3) {
                let f = &main.labels[i];
                let Some(x) = cols.sample(f) else { continue };
                let labels =
                    space
                        .factors
                        .iter()
                        .find(|x| &x.name == f)
                        .and_then(|x| match &x.dist {
                            Distribution::Choice { values, .. } => Some(values.clone()),
                            Distribution::Bernoulli { .. } => {
                                Some(vec!["false".into(), "true".into()])
                            }
                            _ => None,
                        });
                h.push_str(&figure(scatter_svg(
                    &format!("rank {}: {f}", ranks[i]),
                    f,
                    &axis_label(&o.output),
                    &cols.sample_rows,
                    x,
                    y,
                    labels.as_deref(),
                )?));
            }
            h.push_str("</div>\n");
        }
        if o.convergence.len() >= 2 {
            h.push_str(&figure(convergence_svg(
                &format!("{}: convergence of {} with N", o.output, main.name),
                main.name,
                r.unit,
                &o.convergence,
                &main.labels,
                &main.order(),
            )?));
        }
    }
    let _ = s;
    Ok(())
}

// ---------------------------------------------------------------------------
// Charts

/// Tableau 10.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn draw_err<E: std::fmt::Display>(e: E) -> Error {
    Error::io(
        "cannot draw a chart of",
        "report.html",
        std::io::Error::other(e.to_string()),
    )
}

/// The SVG as HTML wants it inline: without the XML namespace attribute.
fn inline(svg: String) -> String {
    let svg = svg.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1);
    svg.replacen(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "", 1)
}

fn figure(svg: String) -> String {
    format!("<figure>{}</figure>\n", inline(svg))
}

/// The range of the finite values, padded by 5 %, never empty.
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        0.5
    };
    (lo - pad, hi + pad)
}

#[cfg(test)]
fn histogram_svg(title: &str, x_label: &str, values: &[f64], bins: usize) -> Result<String> {
    histogram_of(title, x_label, &Histogram::of(values, bins))
}

fn histogram_of(title: &str, x_label: &str, hist: &Histogram) -> Result<String> {
    let (lo, hi, width, counts) = (hist.lo, hist.hi, hist.width(), &hist.counts);
    let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.08;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (540, 320)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{title} (n = {})", hist.n), ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(58)
            .build_cartesian_2d(lo..hi, 0.0..top)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .bold_line_style(grid())
            .x_desc(x_label)
            .y_desc("scenarios")
            .x_labels(6)
            .y_labels(5)
            .x_label_formatter(&|x| tick(*x))
            .y_label_formatter(&|y| format!("{y:.0}"))
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .draw()
            .map_err(draw_err)?;
        let fill = COLOURS[0].mix(0.75).filled();
        chart
            .draw_series(
                counts
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| **c > 0)
                    .map(|(i, &c)| {
                        let x0 = lo + i as f64 * width;
                        Rectangle::new([(x0, 0.0), (x0 + width, c as f64)], fill)
                    }),
            )
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// Horizontal bars 0–1 with interval whiskers.
fn probability_svg(items: &[(String, f64, f64, f64)]) -> Result<String> {
    let n = items.len() as i32;
    // Rows y = 0 … n − 1 on a segmented axis over 0..top: one event alone
    // needs a second (empty) segment, as 0..0 has no extent and maps every
    // bar to a negative height (issue 15: the ride reports' lift-off chart
    // drew `<rect … height="-12">`).
    let top = (n - 1).max(1);
    let height = 70 + 34 * items.len() as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (520, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..1.0, (0..top).into_segmented())
            .map_err(draw_err)?;
        let names: Vec<String> = items.iter().map(|i| i.0.clone()).collect();
        let label = |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(i) if (0..n).contains(i) => names[(n - 1 - i) as usize].clone(),
            _ => String::new(),
        };
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .bold_line_style(grid())
            .disable_y_mesh()
            .x_desc("probability (95 % Wilson interval)")
            .x_labels(6)
            .y_labels(items.len() + 1)
            .y_label_formatter(&label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 13))
            .draw()
            .map_err(draw_err)?;
        for (k, (_, p, lo, hi)) in items.iter().enumerate() {
            let y = n - 1 - k as i32;
            let colour = COLOURS[(k + 1) % COLOURS.len()];
            if p.is_finite() {
                chart
                    .draw_series(std::iter::once(band_rect(
                        [
                            (0.0, SegmentValue::Exact(y)),
                            (*p, SegmentValue::Exact(y + 1)),
                        ],
                        colour.mix(0.7).filled(),
                        6,
                    )))
                    .map_err(draw_err)?;
            }
            if lo.is_finite() && hi.is_finite() {
                whisker(&mut chart, *lo, *hi, y)?;
            }
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// The faint grid of every chart: the bold lines at the labelled ticks only.
fn grid() -> ShapeStyle {
    RGBColor(226, 229, 233).stroke_width(1)
}

type SegChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<
        plotters::coord::types::RangedCoordf64,
        plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordi32>,
    >,
>;

/// A rectangle over a band, `margin` pixels in from the band's edges.
fn band_rect<S: Into<ShapeStyle>>(
    corners: [(f64, SegmentValue<i32>); 2],
    style: S,
    margin: u32,
) -> Rectangle<(f64, SegmentValue<i32>)> {
    let mut r = Rectangle::new(corners, style);
    r.set_margin(margin, margin, 0, 0);
    r
}

/// An interval whisker across band `y`.
fn whisker(chart: &mut SegChart, lo: f64, hi: f64, y: i32) -> Result<()> {
    let c = SegmentValue::CenterOf(y);
    let style = BLACK.stroke_width(2);
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(lo, c.clone()), (hi, c)],
            style,
        )))
        .map_err(draw_err)?;
    for x in [lo, hi] {
        chart
            .draw_series(std::iter::once(band_rect(
                [(x, SegmentValue::Exact(y)), (x, SegmentValue::Exact(y + 1))],
                BLACK.stroke_width(2),
                9,
            )))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// The tornado chart: the ranked index per factor, rank 1 on top, as bars
/// from 0 with interval whiskers; for Sobol', S1 as a narrower inner bar.
fn tornado_svg(title: &str, main: &IndexSet, second: Option<&IndexSet>) -> Result<String> {
    let order = main.order();
    let n = order.len() as i32;
    let longest = main
        .labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(4);
    let label_area = (longest as u32 * 8 + 24).clamp(80, 260);
    let height = 90 + 30 * order.len() as u32;
    let all = main
        .values
        .iter()
        .chain(main.ci.iter().flat_map(|c| [&c.low, &c.high]))
        .chain(second.into_iter().flat_map(|s| s.values.iter()))
        .copied()
        .chain([0.0]);
    let (lo, hi) = padded(all);
    let lo = if main.signed { lo } else { lo.min(0.0) };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(38)
            .y_label_area_size(label_area)
            .build_cartesian_2d(lo..hi, (0..n - 1).into_segmented())
            .map_err(draw_err)?;
        let labels: Vec<String> = order.iter().map(|&i| main.labels[i].clone()).collect();
        let label = |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(i) if (0..n).contains(i) => labels[(n - 1 - i) as usize].clone(),
            _ => String::new(),
        };
        let desc = match second {
            Some(s) => format!(
                "{} (wide bars) and {} (narrow bars), whiskers: {} interval",
                main.name, s.name, main.name
            ),
            None => format!("{} with its interval", main.name),
        };
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .bold_line_style(grid())
            .disable_y_mesh()
            .x_desc(desc)
            .x_labels(8)
            .x_label_formatter(&|x| tick(*x))
            .y_labels(order.len() + 1)
            .y_label_formatter(&label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 13))
            .draw()
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, SegmentValue::Exact(0)), (0.0, SegmentValue::Exact(n))],
                BLACK.stroke_width(1),
            )))
            .map_err(draw_err)?;
        for (pos, &i) in order.iter().enumerate() {
            let y = n - 1 - pos as i32;
            let v = main.values[i];
            let colour = if v >= 0.0 { COLOURS[0] } else { COLOURS[3] };
            chart
                .draw_series(std::iter::once(band_rect(
                    [
                        (0.0, SegmentValue::Exact(y)),
                        (v, SegmentValue::Exact(y + 1)),
                    ],
                    colour.mix(0.55).filled(),
                    4,
                )))
                .map_err(draw_err)?;
            if let Some(s) = second {
                chart
                    .draw_series(std::iter::once(band_rect(
                        [
                            (0.0, SegmentValue::Exact(y)),
                            (s.values[i], SegmentValue::Exact(y + 1)),
                        ],
                        COLOURS[1].mix(0.9).filled(),
                        11,
                    )))
                    .map_err(draw_err)?;
            }
            whisker(&mut chart, main.ci[i].low, main.ci[i].high, y)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// A small deterministic jitter in [−0.5, 0.5) for row `i`.
fn jitter(i: usize) -> f64 {
    let mut z = (i as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

/// A small chart's x range: the categories' slots, or the padded values.
fn x_range(categories: Option<&[String]>, xs: impl Iterator<Item = f64>) -> (f64, f64) {
    match categories {
        Some(c) => (-0.5, c.len() as f64 - 0.5),
        None => padded(xs),
    }
}

/// A small chart (scatter plot, conditional view) on f64 axes.
type XyChart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A small chart's title, axes and their ranges.
struct SmallAxes<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    categories: Option<&'a [String]>,
    x: (f64, f64),
    y: (f64, f64),
}

/// A small chart (360 px wide, `height` tall) with its axes drawn by
/// [`small_mesh`], its content by `draw` and, with `legend`, the labelled
/// series' legend at the upper left: the scatter plots' and the
/// conditional views' one frame.
fn small_chart(
    height: u32,
    axes: &SmallAxes<'_>,
    legend: bool,
    draw: impl FnOnce(&mut XyChart<'_, '_>) -> Result<()>,
) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (360, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(axes.title, ("sans-serif", 14))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(54)
            .build_cartesian_2d(axes.x.0..axes.x.1, axes.y.0..axes.y.1)
            .map_err(draw_err)?;
        small_mesh(&mut chart, axes.x_label, axes.y_label, axes.categories)?;
        draw(&mut chart)?;
        if legend {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(grid())
                .label_font(("sans-serif", 11))
                .draw()
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// Draws a small chart's axes: ticks in [`tick`]'s form, a categorical x
/// axis labelled by its categories at the whole numbers.
fn small_mesh(
    chart: &mut XyChart<'_, '_>,
    x_label: &str,
    y_label: &str,
    categories: Option<&[String]>,
) -> Result<()> {
    let cat_label = |v: &f64| -> String {
        match categories {
            Some(c) => {
                let r = v.round();
                if (v - r).abs() < 1e-9 && r >= 0.0 && (r as usize) < c.len() {
                    c[r as usize].clone()
                } else {
                    String::new()
                }
            }
            None => tick(*v),
        }
    };
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(grid())
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(match categories {
            Some(c) => 2 * c.len() + 1,
            None => 5,
        })
        .y_labels(5)
        .x_label_formatter(&cat_label)
        .y_label_formatter(&|y| tick(*y))
        .label_style(("sans-serif", 11))
        .axis_desc_style(("sans-serif", 12))
        .draw()
        .map_err(draw_err)
}

/// At most this many points per scatter plot (an even subsample).
const SCATTER_POINTS: usize = 2500;

/// A scatter plot of the subsample `x`, `y` taken on the ok rows `rows`
/// ([`Columns::sample_rows`]; a choice factor's points jittered by row).
fn scatter_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    rows: &[usize],
    x: &[f64],
    y: &[f64],
    categories: Option<&[String]>,
) -> Result<String> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .zip(x.iter().zip(y))
        .filter(|(_, (x, y))| x.is_finite() && y.is_finite())
        .map(|(&i, (&x, &y))| match categories {
            Some(_) => (x + 0.5 * jitter(i), y),
            None => (x, y),
        })
        .collect();
    let axes = SmallAxes {
        title,
        x_label,
        y_label,
        categories,
        x: x_range(categories, pts.iter().map(|p| p.0)),
        y: padded(pts.iter().map(|p| p.1)),
    };
    small_chart(300, &axes, false, |chart| {
        let style = COLOURS[0].mix(0.35).filled();
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 2, style)))
            .map_err(draw_err)?;
        Ok(())
    })
}

/// The ranked index against N (log₂ axis) for the top six factors, each
/// with its interval as a shaded band.
fn convergence_svg(
    title: &str,
    index: &str,
    unit: &str,
    points: &[ConvergencePoint],
    labels: &[String],
    order: &[usize],
) -> Result<String> {
    let top: Vec<usize> = order.iter().copied().take(6).collect();
    let xs: Vec<f64> = points.iter().map(|p| (p.n as f64).log2()).collect();
    let (x0, x1) = (xs[0], *xs.last().expect("two points at least"));
    let ys = top.iter().flat_map(|&f| {
        points
            .iter()
            .flat_map(move |p| [p.values[f], p.ci[f].low, p.ci[f].high])
    });
    // The readable range: what the last point shows (estimates and
    // intervals), widened at most by its own span on either side. Early
    // prefixes' intervals (16 rows of PRCC: ±1; 16 base rows of ST: ±5)
    // would otherwise flatten the curves that matter to a line; they are
    // clipped to the range, as the caption says.
    let last = points.last().expect("two points at least");
    let (c0, c1) = padded(
        top.iter()
            .flat_map(|&f| [last.values[f], last.ci[f].low, last.ci[f].high]),
    );
    let (a0, a1) = padded(ys);
    let (y0, y1) = (a0.max(c0 - (c1 - c0)), a1.min(c1 + (c1 - c0)));
    let clipped = (y0, y1) != (a0, a1);
    let title = if clipped {
        format!("{title} (early intervals clipped)")
    } else {
        title.to_string()
    };
    let title = title.as_str();
    let clip = |y: f64| y.clamp(y0, y1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 380)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 17))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .bold_line_style(grid())
            .x_desc(if unit == "base rows" {
                "N (base rows per replicate, log scale)".to_string()
            } else {
                format!("N ({unit}, log scale)")
            })
            .y_desc(index)
            .x_labels(((x1 - x0).round() as usize + 1).clamp(2, 16))
            .x_label_formatter(&|x| {
                let r = x.round();
                if (x - r).abs() < 1e-6 {
                    format!("{}", 2f64.powf(r).round())
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|y| tick(*y))
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .draw()
            .map_err(draw_err)?;
        for (c, &f) in top.iter().enumerate() {
            let colour = COLOURS[c % COLOURS.len()];
            let mut band: Vec<(f64, f64)> = xs
                .iter()
                .zip(points)
                .map(|(&x, p)| (x, clip(p.ci[f].high)))
                .collect();
            band.extend(
                xs.iter()
                    .zip(points)
                    .rev()
                    .map(|(&x, p)| (x, clip(p.ci[f].low))),
            );
            let band: Vec<(f64, f64)> = band.into_iter().filter(|p| p.1.is_finite()).collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band,
                    colour.mix(0.12).filled(),
                )))
                .map_err(draw_err)?;
            let line: Vec<(f64, f64)> = xs
                .iter()
                .zip(points)
                .map(|(&x, p)| (x, clip(p.values[f])))
                .collect();
            chart
                .draw_series(LineSeries::new(line.clone(), colour.stroke_width(2)))
                .map_err(draw_err)?
                .label(labels[f].as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2))
                });
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(draw_err)?;
        }
        // The legend goes in the corner the curves and bands leave emptiest.
        let corner = {
            let (w, hgt) = (x1 - x0, y1 - y0);
            let count = |right: bool, upper: bool| {
                let (xa, xb) = if right {
                    (x1 - 0.3 * w, x1)
                } else {
                    (x0, x0 + 0.3 * w)
                };
                let (ya, yb) = if upper {
                    (y1 - 0.45 * hgt, y1)
                } else {
                    (y0, y0 + 0.45 * hgt)
                };
                top.iter()
                    .flat_map(|&f| {
                        xs.iter().zip(points).flat_map(move |(&x, p)| {
                            [p.values[f], p.ci[f].low, p.ci[f].high].map(|y| (x, y))
                        })
                    })
                    .filter(|&(x, y)| (xa..=xb).contains(&x) && (ya..=yb).contains(&y))
                    .count()
            };
            [
                (SeriesLabelPosition::UpperRight, count(true, true)),
                (SeriesLabelPosition::LowerRight, count(true, false)),
                (SeriesLabelPosition::UpperLeft, count(false, true)),
                (SeriesLabelPosition::LowerLeft, count(false, false)),
            ]
            .into_iter()
            .min_by_key(|(_, c)| *c)
            .map(|(p, _)| p)
            .expect("four corners")
        };
        chart
            .configure_series_labels()
            .position(corner)
            .label_font(("sans-serif", 12))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .draw()
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_escapes() {
        assert_eq!(fmt(0.123456), "0.1235");
        assert_eq!(fmt(12.5), "12.50");
        assert_eq!(fmt(1.0e-5), "1.000e-5");
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(2.0), "2");
        assert_eq!(esc("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        assert!((-0.5..0.5).contains(&jitter(3)));
    }

    #[test]
    fn a_single_event_gets_its_bar() {
        for n in 1..4 {
            let items: Vec<_> = (0..n)
                .map(|k| (format!("event {k}"), 0.3, 0.2, 0.4))
                .collect();
            let svg = probability_svg(&items).unwrap();
            assert!(!svg.contains("height=\"-"), "{n} events: {svg}");
            let bars = svg.matches("opacity=\"0.7\"").count();
            assert_eq!(bars, n, "{n} events");
            for k in 0..n {
                assert!(svg.contains(&format!("event {k}")), "{n}: label {k}");
            }
        }
    }

    #[test]
    fn convergence_keeps_the_settled_estimates_readable() {
        // Early prefixes with intervals of ±5 (16 base rows of ST) around
        // estimates that settle at 0.6 and 0.2 ± 0.02: the axis spans what
        // the last point shows (about 0.15 to 0.65, widened by that span at
        // most), not ±5, and the caption says the early bands are clipped.
        let point = |n: u64, h: f64, shift: f64| ConvergencePoint {
            n,
            values: vec![0.6 + shift, 0.2 - shift],
            ci: vec![
                crate::sensitivity::Interval {
                    low: 0.6 + shift - h,
                    high: 0.6 + shift + h,
                },
                crate::sensitivity::Interval {
                    low: 0.2 - shift - h,
                    high: 0.2 - shift + h,
                },
            ],
        };
        let points = [
            point(16, 5.0, 0.3),
            point(32, 1.0, 0.1),
            point(64, 0.2, 0.02),
            point(128, 0.02, 0.0),
        ];
        let labels = ["a".to_string(), "b".to_string()];
        let svg = convergence_svg("y: ST", "ST", "base rows", &points, &labels, &[0, 1]).unwrap();
        assert!(svg.contains("early intervals clipped"));
        let ticks: Vec<f64> = svg
            .split("<text")
            .filter_map(|t| t.split('>').nth(1)?.split('<').next()?.trim().parse().ok())
            .filter(|v: &f64| v.fract() != 0.0 || *v < 16.0)
            .collect();
        assert!(!ticks.is_empty());
        for t in &ticks {
            assert!(
                (-0.5..=1.3).contains(t),
                "tick {t} outside the readable range: {ticks:?}"
            );
        }
        // A curve that never leaves its range is drawn as it is.
        let calm = [point(64, 0.05, 0.0), point(128, 0.02, 0.0)];
        let svg = convergence_svg("y: ST", "ST", "base rows", &calm, &labels, &[0, 1]).unwrap();
        assert!(!svg.contains("clipped"));
    }

    #[test]
    fn inline_svg_has_no_url() {
        let svg = histogram_svg("t", "x (m)", &[1.0, 2.0, 2.5, f64::NAN], 4).unwrap();
        assert!(svg.contains("http://www.w3.org/2000/svg"));
        let svg = inline(svg);
        assert!(
            svg.starts_with("<svg") && !svg.contains("http"),
            "{}",
            &svg[..120]
        );
    }
}
