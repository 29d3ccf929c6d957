//! `chairsim sa`: global sensitivity analysis of any model's outputs.
//!
//! * `sa sample` writes a design (Saltelli, Morris, random, Latin
//!   hypercube) for the factors of a space file as CSV, for any model to
//!   evaluate row by row and append its output columns to.
//! * `sa analyze` reads such a file back and writes the indices of the
//!   named output columns.
//!
//! As everywhere in chairsim: input errors exit 2 naming the file, the
//! field and the allowed values; outputs are written to a temporary file
//! and renamed, so a failed run leaves no partial file; the report goes to
//! stderr.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Subcommand, ValueEnum};

use chairsim::error::Error;
use chairsim::limits;
use chairsim::run::output::write_atomically;
use chairsim::sampling::space::Space;
use chairsim::sampling::{PointSet, Sampler};
use chairsim::sensitivity::AnalysisError;
use chairsim::sensitivity::design::{MorrisDesign, SaltelliDesign, replicate_seed};
use chairsim::sensitivity::morris::morris_indices;
use chairsim::sensitivity::regression::{self, RegressionIndices};
use chairsim::sensitivity::salib;
use chairsim::sensitivity::samples::{self, Exclusions, SampleFile};
use chairsim::sensitivity::sobol::{self, CiChoice, CiMethod, SobolIndices, SobolOptions, pairs};

/// Where command-line errors point.
const CMDLINE: &str = "command line";
/// The first N of the `--target-ci` doubling.
const TARGET_N_START: u64 = 256;

#[derive(Debug, Args)]
pub struct SaArgs {
    #[command(subcommand)]
    pub command: SaCommand,
}

#[derive(Debug, Subcommand)]
pub enum SaCommand {
    /// Write a design for the factors of a space file as CSV.
    Sample(SampleArgs),
    /// Compute sensitivity indices of output columns of a sample file.
    Analyze(AnalyzeArgs),
    /// Write output columns of a results CSV as SALib's `analyze -Y` reads them.
    ///
    /// One row per scenario, in the file's order, space-separated, after a
    /// `#` line naming the columns (np.loadtxt skips it): booleans as 1/0,
    /// a missing value as nan, and every column of a scenario whose status
    /// is not ok as nan (SALib cannot drop a unit; its indices then come
    /// out nan, where `sa analyze` drops the unit and counts it).
    Export(ExportArgs),
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The results: a CSV with a header, such as a run's scenarios.csv.
    #[arg(long, value_name = "FILE.csv")]
    pub scenarios: PathBuf,
    /// An output column to write (repeat, or separate by commas), in order.
    #[arg(
        long = "column",
        value_name = "Y",
        required = true,
        value_delimiter = ','
    )]
    pub columns: Vec<String>,
    /// The result file to write.
    #[arg(long, value_name = "FILE.txt")]
    pub out: PathBuf,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SampleMethod {
    /// Saltelli's blocks A, AB1..ABk, [BA1..BAk,] B on scrambled Sobol' (for sobol).
    Saltelli,
    /// Morris trajectories (for morris).
    Morris,
    /// Independent uniform points (for src, prcc).
    Random,
    /// Latin hypercube (for src, prcc).
    Lhs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AnalyzeMethod {
    /// First-order and total Sobol' indices (Saltelli samples).
    Sobol,
    /// Elementary effects mu, mu*, sigma (Morris samples).
    Morris,
    /// Standardised regression coefficients (random or LHS samples).
    Src,
    /// Partial rank correlation coefficients (random or LHS samples).
    Prcc,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CiArg {
    /// Replicates when the file has two or more, else the bootstrap.
    Auto,
    /// Percentile bootstrap over base rows.
    Bootstrap,
    /// Student-t interval over independent replicates.
    Replicates,
}

#[derive(Debug, Args)]
pub struct SampleArgs {
    #[arg(long, value_enum)]
    pub method: SampleMethod,
    /// The factors: a TOML file with a [vary] table as in study files, and optional [groups].
    #[arg(long, value_name = "SPACE.toml")]
    pub space: PathBuf,
    /// Base rows (saltelli; use a power of two), trajectories (morris) or points.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub n: u64,
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// The sample file to write (CSV).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Independent scrambles (saltelli): replicate m has seed S + m.
    #[arg(long, value_name = "M", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=limits::MAX_REPLICATES))]
    pub replicates: u64,
    /// Add the BA blocks for second-order indices (saltelli).
    #[arg(long)]
    pub second_order: bool,
    /// Grid levels (morris; even).
    #[arg(long, value_name = "P", default_value_t = 4, value_parser = clap::value_parser!(u32).range(2..=limits::MAX_MORRIS_LEVELS as i64))]
    pub levels: u32,
    /// Draw this many trajectories and keep the N most spread (morris).
    #[arg(long, value_name = "C", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=limits::MAX_MORRIS_CANDIDATES))]
    pub candidates: Option<usize>,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    #[arg(long, value_enum)]
    pub method: AnalyzeMethod,
    /// The sample file with the model's outputs appended.
    #[arg(long, value_name = "FILE.csv")]
    pub samples: PathBuf,
    /// An output column to analyse (repeat, or separate by commas).
    #[arg(
        long = "column",
        value_name = "Y",
        required = true,
        value_delimiter = ','
    )]
    pub columns: Vec<String>,
    /// The indices file to write (CSV).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// The space file: names the factors and groups (needed for grouped designs, src, prcc).
    #[arg(long, value_name = "SPACE.toml")]
    pub space: Option<PathBuf>,
    /// Bootstrap resamples.
    #[arg(long, value_name = "R", default_value_t = 1000, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=limits::MAX_RESAMPLES))]
    pub resamples: usize,
    /// Which intervals (sobol).
    #[arg(long, value_enum, default_value_t = CiArg::Auto)]
    pub ci: CiArg,
    /// Bootstrap seed.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Confidence level of the intervals.
    #[arg(long, value_name = "L", default_value_t = 0.95)]
    pub confidence: f64,
    /// Morris grid levels (as sampled).
    #[arg(long, value_name = "P", default_value_t = 4, value_parser = clap::value_parser!(u32).range(2..=limits::MAX_MORRIS_LEVELS as i64))]
    pub levels: u32,
    /// Use the fewest base rows (256, 512, … per replicate) at which every ST interval's half-width is at most W.
    #[arg(long, value_name = "W")]
    pub target_ci: Option<f64>,
    /// Where second-order indices go [default: <out>_s2.csv] (designs with BA blocks).
    #[arg(long, value_name = "FILE.csv")]
    pub s2_out: Option<PathBuf>,
    /// SALib's problem (its parameter file, or the problem dict as .json):
    /// --samples is then a sample file as `salib sample` writes it (no
    /// header; SALib's row order, with or without second order), the
    /// factors and groups are the problem's, and --results holds the
    /// outputs.
    #[arg(
        long,
        value_name = "PROBLEM",
        conflicts_with = "space",
        requires = "results"
    )]
    pub salib_problem: Option<PathBuf>,
    /// With --salib-problem: the outputs, one row per sample row in order:
    /// a CSV with a header (the scenarios.csv of `run --design SAMPLES
    /// --salib-problem PROBLEM`, whose status column is used) or a
    /// headerless SALib result file, whose columns --column names by
    /// position, from 0.
    #[arg(long, value_name = "FILE", requires = "salib_problem")]
    pub results: Option<PathBuf>,
}

/// --samples in chairsim's `layout`, from a SALib sample file and its
/// results.
fn salib_file<'a>(
    a: &'a AnalyzeArgs,
    s: &salib::Samples,
    layout: salib::Layout,
) -> Result<SampleFile<'a>> {
    Ok(SampleFile {
        path: &a.samples,
        text: Some(s.table(layout)?),
    })
}

/// Refuses a column named twice.
fn distinct(columns: &[String]) -> Result<()> {
    for (i, c) in columns.iter().enumerate() {
        if columns[..i].contains(c) {
            return Err(cmdline("--column", format!("`{c}` is given twice")));
        }
    }
    Ok(())
}

pub fn run(args: SaArgs) -> Result<ExitCode> {
    match args.command {
        SaCommand::Sample(a) => sample_cmd(a),
        SaCommand::Analyze(a) => analyze_cmd(a),
        SaCommand::Export(a) => export_cmd(a),
    }
}

fn cmdline(field: &str, message: impl Into<String>) -> anyhow::Error {
    Error::input(CMDLINE, field, message).into()
}

// ---------------------------------------------------------------------------
// sample

fn sample_cmd(a: SampleArgs) -> Result<ExitCode> {
    let space = Space::from_file(&a.space)?;
    let only = |flag: &str, set: bool, method: &str| -> Result<()> {
        if set {
            return Err(cmdline(flag, format!("applies only to --method {method}")));
        }
        Ok(())
    };
    if a.method != SampleMethod::Saltelli {
        only("--replicates", a.replicates > 1, "saltelli")?;
        only("--second-order", a.second_order, "saltelli")?;
    }
    if a.method != SampleMethod::Morris {
        only("--candidates", a.candidates.is_some(), "morris")?;
    }
    let mut err = std::io::stderr().lock();
    match a.method {
        SampleMethod::Saltelli => {
            // Rows per base row: A, B and one A_B per group (and B_A with
            // --second-order); the file is bounded before anything is made.
            let per_base = 2 + space.groups.len() as u128 * (1 + u128::from(a.second_order));
            let rows = u128::from(a.replicates) * u128::from(a.n) * per_base;
            if rows > u128::from(limits::MAX_SAMPLE_ROWS) {
                return Err(cmdline(
                    "--n",
                    format!(
                        "{} replicate(s) × {} base rows × {per_base} is {rows} rows, more than the {} (2^32) a sample file may hold",
                        a.replicates,
                        a.n,
                        limits::MAX_SAMPLE_ROWS
                    ),
                ));
            }
            let designs = (0..a.replicates)
                .map(|m| {
                    SaltelliDesign::new(
                        space.k(),
                        space.group_members(),
                        a.n,
                        replicate_seed(a.seed, m),
                        a.second_order,
                    )
                    .map_err(|e| cmdline("--n", e.to_string()))
                })
                .collect::<Result<Vec<_>>>()?;
            if !a.n.is_power_of_two() {
                let _ = writeln!(
                    err,
                    "warning: --n {} is not a power of two: the Sobol' base is a scrambled net only at powers of two (2^{} = {} is the next)",
                    a.n,
                    64 - (a.n - 1).leading_zeros(),
                    a.n.next_power_of_two()
                );
            }
            write_atomically(&a.out, |w| samples::write_saltelli(w, &space, &designs))?;
            let _ = writeln!(
                err,
                "wrote {}: {} replicate(s) × {} base rows × {} blocks = {} rows ({} factors in {} groups)",
                a.out.display(),
                a.replicates,
                a.n,
                designs[0].rows_per_base(),
                a.replicates * a.n * designs[0].rows_per_base() as u64,
                space.k(),
                space.groups.len()
            );
            if space.is_grouped() {
                let _ = writeln!(
                    err,
                    "  the design is grouped: analyse it with --space {}",
                    a.space.display()
                );
            }
        }
        SampleMethod::Morris => {
            for f in &space.factors {
                let (lo, hi) = f.dist.support();
                if !(lo.is_finite() && hi.is_finite()) {
                    return Err(Error::input(
                        space.source.clone(),
                        format!("vary.{}", f.name),
                        format!(
                            "Morris levels include both ends of the range (u = 0 and 1), but {} is unbounded; use truncnormal with finite min and max, uniform or triangular",
                            f.dist.name()
                        ),
                    )
                    .into());
                }
            }
            let r = usize::try_from(a.n).map_err(|_| cmdline("--n", "too many trajectories"))?;
            let d = MorrisDesign::new(
                space.k(),
                space.group_members(),
                a.levels,
                r,
                a.seed,
                a.candidates,
            )
            .map_err(|m| {
                let field = if m.contains("levels") {
                    "--levels"
                } else if m.contains("candidate") {
                    "--candidates"
                } else {
                    "--n"
                };
                cmdline(field, m)
            })?;
            write_atomically(&a.out, |w| samples::write_morris(w, &space, &d))?;
            let _ = writeln!(
                err,
                "wrote {}: {} trajectories × {} steps, {} levels (Δ = {}){}",
                a.out.display(),
                d.trajectories(),
                d.groups() + 1,
                a.levels,
                d.delta(),
                a.candidates.map_or(String::new(), |c| format!(
                    ", the most spread of {c} candidates"
                ))
            );
        }
        SampleMethod::Random | SampleMethod::Lhs => {
            let sampler = if a.method == SampleMethod::Random {
                Sampler::Random
            } else {
                Sampler::Lhs
            };
            if a.n > limits::MAX_SAMPLE_ROWS {
                return Err(cmdline(
                    "--n",
                    format!(
                        "{} rows is more than the {} (2^32) a sample file may hold",
                        a.n,
                        limits::MAX_SAMPLE_ROWS
                    ),
                ));
            }
            let points = PointSet::new(sampler, space.k() as u32, a.n, a.seed)
                .map_err(|e| cmdline("--n", e.to_string()))?;
            write_atomically(&a.out, |w| samples::write_points(w, &space, &points))?;
            let _ = writeln!(err, "wrote {}: {} {sampler} points", a.out.display(), a.n);
        }
    }
    Ok(ExitCode::SUCCESS)
}

// ---------------------------------------------------------------------------
// analyze

fn num(x: f64) -> String {
    format!("{x}")
}

/// An analysis error is the data's fault: an input error on the file and
/// the column.
fn data_error(path: &Path, column: &str, e: AnalysisError) -> anyhow::Error {
    Error::input(path.display().to_string(), column, e.to_string()).into()
}

fn exclusion_text(unit: &str, e: &Exclusions, total: usize) -> String {
    if e.total() == 0 {
        return format!("all {total} {unit} used");
    }
    format!(
        "{} of {total} {unit} excluded ({} with a scenario whose status is not ok, {} with a missing value) — {:.2} %",
        e.total(),
        e.not_ok,
        e.missing,
        100.0 * e.total() as f64 / total.max(1) as f64
    )
}

fn analyze_cmd(a: AnalyzeArgs) -> Result<ExitCode> {
    if !(a.confidence > 0.0 && a.confidence < 1.0) {
        return Err(cmdline(
            "--confidence",
            format!("must lie strictly between 0 and 1, got {}", a.confidence),
        ));
    }
    if a.resamples < 2 {
        return Err(cmdline(
            "--resamples",
            format!("must be at least 2, got {}", a.resamples),
        ));
    }
    if let Some(w) = a.target_ci {
        if a.method != AnalyzeMethod::Sobol {
            return Err(cmdline("--target-ci", "applies only to --method sobol"));
        }
        if !(w > 0.0 && w.is_finite()) {
            return Err(cmdline(
                "--target-ci",
                format!("must be a positive half-width, got {w}"),
            ));
        }
    }
    if a.method != AnalyzeMethod::Sobol && a.ci != CiArg::Auto {
        return Err(cmdline("--ci", "applies only to --method sobol"));
    }
    if a.method != AnalyzeMethod::Morris && a.levels != 4 {
        return Err(cmdline("--levels", "applies only to --method morris"));
    }
    if a.levels < 2 || !a.levels.is_multiple_of(2) {
        return Err(cmdline(
            "--levels",
            format!("must be an even number ≥ 2, got {}", a.levels),
        ));
    }
    distinct(&a.columns)?;
    let (space, salib) = match (&a.salib_problem, &a.results) {
        (Some(problem), Some(results)) => {
            let problem = salib::Problem::from_file(problem)?;
            let space = problem.space()?;
            let samples = salib::Samples::read(problem, &a.samples, results)?;
            (Some(space), Some(samples))
        }
        _ => (a.space.as_deref().map(Space::from_file).transpose()?, None),
    };
    let salib = salib.as_ref();
    match a.method {
        AnalyzeMethod::Sobol => analyze_sobol(&a, space.as_ref(), salib),
        AnalyzeMethod::Morris => analyze_morris(&a, space.as_ref(), salib),
        AnalyzeMethod::Src | AnalyzeMethod::Prcc => {
            let Some(space) = space else {
                return Err(cmdline(
                    "--space",
                    "src and prcc need --space SPACE.toml to tell the factor columns from the outputs",
                ));
            };
            analyze_regression(&a, &space, salib)
        }
    }
}

/// The Saltelli table of --samples: chairsim's layout, or SALib's with
/// BA blocks (its `sobol.sample` default) or without, whichever the row
/// count allows and the layout check accepts.
fn saltelli_table(
    a: &AnalyzeArgs,
    space: Option<&Space>,
    salib: Option<&salib::Samples>,
) -> Result<samples::SaltelliTable> {
    let Some(s) = salib else {
        return Ok(samples::read_saltelli(&a.samples, &a.columns, space)?);
    };
    let rows = s.rows();
    let mut last = None;
    for second_order in [true, false] {
        let layout = salib::Layout::Saltelli { second_order };
        if !rows.is_multiple_of(s.unit_rows(layout)) {
            continue;
        }
        let file = salib_file(a, s, layout)?;
        match samples::read_saltelli_in(file, &a.columns, space) {
            Ok(t) => return Ok(t),
            Err(e) => last = Some(e),
        }
    }
    Err(match last {
        Some(e) => e.into(),
        None => Error::input(
            a.samples.display().to_string(),
            "rows",
            format!(
                "{rows} rows is neither N × (2D + 2) nor N × (D + 2) for the problem's D = {}: not a SALib Saltelli sample of this problem",
                s.groups()
            ),
        )
        .into(),
    })
}

fn analyze_sobol(
    a: &AnalyzeArgs,
    space: Option<&Space>,
    salib: Option<&salib::Samples>,
) -> Result<ExitCode> {
    let t = saltelli_table(a, space, salib)?;
    let opts = SobolOptions {
        ci: match a.ci {
            CiArg::Auto => CiChoice::Auto,
            CiArg::Bootstrap => CiChoice::Bootstrap,
            CiArg::Replicates => CiChoice::Replicates,
        },
        resamples: a.resamples,
        seed: a.seed,
        level: a.confidence,
    };
    if opts.ci == CiChoice::Replicates && t.replicates.len() < 2 {
        return Err(cmdline(
            "--ci",
            format!(
                "replicates needs a file of two or more replicates (sa sample --replicates M), `{}` has one; use bootstrap",
                a.samples.display()
            ),
        ));
    }
    let mut err = std::io::stderr().lock();
    let col_err = |o: usize, e| data_error(&a.samples, &a.columns[o], e);
    let (indices, n_used) = match a.target_ci {
        None => {
            let mut v = Vec::new();
            for (o, reps) in t.data.iter().enumerate() {
                v.push(sobol::sobol_indices(reps, &opts).map_err(|e| col_err(o, e))?);
            }
            (v, t.n)
        }
        Some(w) => {
            let r = sobol::until_target_on_prefixes(&t.data, t.n, w, TARGET_N_START, &opts)
                .map_err(|e| col_err(0, e))?;
            let steps: Vec<String> = r
                .history
                .iter()
                .map(|(n, h)| format!("N {n}: ±{h:.4}"))
                .collect();
            let _ = writeln!(
                err,
                "target-ci {w}: widest ST half-width {}",
                steps.join(", ")
            );
            if r.reached {
                let _ = writeln!(
                    err,
                    "N used: {} of {} base rows per replicate (every ST half-width ≤ {w})",
                    r.n_used, t.n
                );
            } else {
                let (n, h) = *r.history.last().expect("one step at least");
                let need = (n as f64 * (h / w).powi(2)).ceil() as u64;
                let _ = writeln!(
                    err,
                    "warning: target not reached: N used: {n} (all the file has), widest ST half-width {h:.4} > {w}; about N = {} per replicate would be needed if the width falls as 1/√N",
                    need.next_power_of_two()
                );
            }
            (r.indices, r.n_used)
        }
    };
    let method = indices[0].method;
    if space.is_none() {
        let _ = writeln!(
            err,
            "factors (from the {} columns after `block`, ungrouped; a grouped design needs --space): {}",
            t.groups.len(),
            t.groups.join(", ")
        );
    }
    let _ = writeln!(
        err,
        "sa analyze sobol: {} groups, {} replicate(s) of N = {} base rows ({} rows each), N used {}",
        t.groups.len(),
        t.replicates.len(),
        t.n,
        2 + t.groups.len() * if t.second_order { 2 } else { 1 },
        n_used
    );
    let _ = writeln!(
        err,
        "  intervals: {} ({:.0} %): {}",
        method.name(),
        100.0 * a.confidence,
        match method {
            CiMethod::Bootstrap { resamples } => format!(
                "percentile, {resamples} resamples of the base rows; treats the QMC rows as independent, so conservative"
            ),
            CiMethod::Replicates { replicates } =>
                format!("Student-t over {replicates} independent scrambles, honest under QMC"),
        }
    );
    let _ = writeln!(
        err,
        "  rule: a base row (its A, B and every AB/BA row) is dropped whole if any of its rows has a status other than ok or a missing value"
    );
    for (o, c) in a.columns.iter().enumerate() {
        let _ = writeln!(
            err,
            "  {c}: {}",
            exclusion_text("base rows", &t.excluded[o], t.base_rows)
        );
    }
    write_atomically(&a.out, |w| {
        writeln!(
            w,
            "factor,S1,S1_ci_low,S1_ci_high,ST,ST_ci_low,ST_ci_high,output,ci,base_rows,excluded"
        )?;
        for (o, ix) in indices.iter().enumerate() {
            for (g, name) in t.groups.iter().enumerate() {
                writeln!(
                    w,
                    "{name},{},{},{},{},{},{},{},{},{},{}",
                    num(ix.s1[g]),
                    num(ix.s1_ci[g].low),
                    num(ix.s1_ci[g].high),
                    num(ix.st[g]),
                    num(ix.st_ci[g].low),
                    num(ix.st_ci[g].high),
                    a.columns[o],
                    ix.method.name(),
                    ix.base_rows,
                    t.excluded[o].total()
                )?;
            }
        }
        Ok(())
    })?;
    let _ = writeln!(err, "  wrote {}", a.out.display());
    if t.second_order {
        let s2_path = a.s2_out.clone().unwrap_or_else(|| {
            let stem = a
                .out
                .file_stem()
                .map_or("indices".into(), |s| s.to_string_lossy());
            a.out.with_file_name(format!("{stem}_s2.csv"))
        });
        write_s2(&s2_path, &t.groups, &a.columns, &indices)?;
        let _ = writeln!(err, "  wrote {}", s2_path.display());
    } else if a.s2_out.is_some() {
        return Err(cmdline(
            "--s2-out",
            "the design has no BA blocks (sample with --second-order)",
        ));
    }
    Ok(ExitCode::SUCCESS)
}

fn write_s2(path: &Path, groups: &[String], columns: &[String], ix: &[SobolIndices]) -> Result<()> {
    write_atomically(path, |w| {
        writeln!(w, "factor_1,factor_2,S2,S2_ci_low,S2_ci_high,output,ci")?;
        for (o, x) in ix.iter().enumerate() {
            for (p, (g, h)) in pairs(groups.len()).into_iter().enumerate() {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{}",
                    groups[g],
                    groups[h],
                    num(x.s2[p]),
                    num(x.s2_ci[p].low),
                    num(x.s2_ci[p].high),
                    columns[o],
                    x.method.name()
                )?;
            }
        }
        Ok(())
    })?;
    Ok(())
}

fn analyze_morris(
    a: &AnalyzeArgs,
    space: Option<&Space>,
    salib: Option<&salib::Samples>,
) -> Result<ExitCode> {
    let t = match salib {
        Some(s) => samples::read_morris_in(
            salib_file(a, s, salib::Layout::Morris)?,
            &a.columns,
            space,
            a.levels,
        )?,
        None => samples::read_morris(&a.samples, &a.columns, space, a.levels)?,
    };
    let mut out = Vec::new();
    for (o, d) in t.data.iter().enumerate() {
        out.push(
            morris_indices(d, a.resamples, a.seed, a.confidence)
                .map_err(|e| data_error(&a.samples, &a.columns[o], e))?,
        );
    }
    let mut err = std::io::stderr().lock();
    let _ = writeln!(
        err,
        "sa analyze morris: {} groups, {} trajectories, {} levels (Δ = {}); intervals: bootstrap over trajectories, {} resamples, half-widths z·sd ({:.0} %)",
        t.groups.len(),
        t.trajectories,
        a.levels,
        chairsim::sensitivity::design::morris_delta(a.levels),
        a.resamples,
        100.0 * a.confidence
    );
    let _ = writeln!(
        err,
        "  rule: a trajectory is dropped whole if any of its scenarios has a status other than ok or a missing value"
    );
    for (o, c) in a.columns.iter().enumerate() {
        let _ = writeln!(
            err,
            "  {c}: {}",
            exclusion_text("trajectories", &t.excluded[o], t.trajectories)
        );
    }
    write_atomically(&a.out, |w| {
        writeln!(
            w,
            "factor,mu,mu_star,sigma,mu_star_ci,mu_ci,sigma_ci,output,trajectories,excluded"
        )?;
        for (o, m) in out.iter().enumerate() {
            for (g, name) in t.groups.iter().enumerate() {
                writeln!(
                    w,
                    "{name},{},{},{},{},{},{},{},{},{}",
                    num(m.mu[g]),
                    num(m.mu_star[g]),
                    num(m.sigma[g]),
                    num(m.mu_star_ci[g]),
                    num(m.mu_ci[g]),
                    num(m.sigma_ci[g]),
                    a.columns[o],
                    m.trajectories,
                    t.excluded[o].total()
                )?;
            }
        }
        Ok(())
    })?;
    let _ = writeln!(err, "  wrote {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}

fn analyze_regression(
    a: &AnalyzeArgs,
    space: &Space,
    salib: Option<&salib::Samples>,
) -> Result<ExitCode> {
    if space.is_grouped() {
        return Err(cmdline(
            "--space",
            "src and prcc rank single factors; the space has [groups]",
        ));
    }
    let t = match salib {
        Some(s) => samples::read_points_in(
            salib_file(a, s, salib::Layout::Points)?,
            &a.columns,
            space,
            None,
        )?,
        None => samples::read_points(&a.samples, &a.columns, space)?,
    };
    type Method =
        fn(&[Vec<f64>], &[f64], f64) -> std::result::Result<RegressionIndices, AnalysisError>;
    let (name, f): (&str, Method) = match a.method {
        AnalyzeMethod::Src => ("SRC", regression::src),
        _ => ("PRCC", regression::prcc),
    };
    let mut out: Vec<RegressionIndices> = Vec::new();
    for (o, (x, y)) in t.data.iter().enumerate() {
        out.push(f(x, y, a.confidence).map_err(|e| data_error(&a.samples, &a.columns[o], e))?);
    }
    let mut err = std::io::stderr().lock();
    let _ = writeln!(
        err,
        "sa analyze {}: {} factors, {} rows; intervals ({:.0} %): {}",
        name.to_lowercase(),
        t.factors.len(),
        t.rows,
        100.0 * a.confidence,
        if name == "SRC" {
            "normal-theory OLS, t with n − k − 1 degrees of freedom"
        } else {
            "Fisher z, n − k − 2 degrees of freedom"
        }
    );
    for (o, c) in a.columns.iter().enumerate() {
        let _ = writeln!(
            err,
            "  {c}: R² {:.4} ({}); {}",
            out[o].r2,
            if name == "SRC" {
                "linear fit"
            } else {
                "fit on ranks"
            },
            exclusion_text("rows", &t.excluded[o], t.rows)
        );
    }
    write_atomically(&a.out, |w| {
        writeln!(
            w,
            "factor,{name},{name}_ci_low,{name}_ci_high,output,r2,rows,excluded"
        )?;
        for (o, r) in out.iter().enumerate() {
            for (i, fname) in t.factors.iter().enumerate() {
                writeln!(
                    w,
                    "{fname},{},{},{},{},{},{},{}",
                    num(r.coef[i]),
                    num(r.ci[i].low),
                    num(r.ci[i].high),
                    a.columns[o],
                    num(r.r2),
                    r.n,
                    t.excluded[o].total()
                )?;
            }
        }
        Ok(())
    })?;
    let _ = writeln!(err, "  wrote {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}

// ---------------------------------------------------------------------------
// export

fn export_cmd(a: ExportArgs) -> Result<ExitCode> {
    distinct(&a.columns)?;
    let done = salib::export(&a.scenarios, &a.columns)?;
    write_atomically(&a.out, |w| w.write_all(done.text.as_bytes()))?;
    let mut err = std::io::stderr().lock();
    let _ = writeln!(
        err,
        "sa export: {} rows of {} to {}; {} rows whose status is not ok and {} missing values written as nan",
        done.rows,
        a.columns.join(", "),
        a.out.display(),
        done.not_ok,
        done.missing
    );
    Ok(ExitCode::SUCCESS)
}
