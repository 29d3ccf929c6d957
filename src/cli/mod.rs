//! Command-line interface (docs/brief.md §5): argument definitions and the four
//! subcommands. Everything the commands compute lives in the library; this
//! module only turns arguments into library calls and results into text.
//!
//! Output discipline: results (`simulate` JSON, `params`, `bench`) go to
//! stdout; progress and the human summary of `run` go to stderr.

mod bench;
mod comfort;
mod rank;
mod sa;

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use serde_json::{Value, json};

use chairsim::limits;
use chairsim::models::crash::params;
use chairsim::models::crash::{self, CRASH_OUTPUTS, TRACE_COLUMNS};
use chairsim::models::{Crash, Ride};
use chairsim::registry::{Kind, OutputKind, OutputSpec, ParamSpec};
use chairsim::run::output::write_atomically;
use chairsim::run::{self, Precision, RunOptions};
use chairsim::study::{ModelKind as StudyModel, Study};

/// Monte Carlo crash simulation of wheelchair occupants in rail vehicles.
///
/// A study file (TOML: [study], [fixed], [vary]) sets and varies the model
/// parameters; `chairsim params` lists them. Exit status: 0 on success, 2 on
/// bad input (the message names the file, the field and the allowed values),
/// 1 on any other failure.
#[derive(Debug, Parser)]
#[command(name = "chairsim", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a study: writes DIR/scenarios.csv and DIR/summary.json.
    ///
    /// scenarios.csv has one row per scenario: its index, every varied input
    /// and every selected output. summary.json holds, per output, the mean,
    /// sd and percentiles 5/50/95/99 (probabilities for true/false outputs,
    /// counts for labels), the status counts, the varied and fixed inputs
    /// (with how many scenarios had a value clamped into its valid range)
    /// and the run manifest. Both files appear only when the whole run has
    /// succeeded. Warnings, progress and a short summary go to stderr.
    Run(RunArgs),
    /// Simulate one scenario at the study's nominal values; prints the outputs as JSON.
    ///
    /// The scenario takes the study's fixed values, each varied parameter at
    /// its distribution's median, and the --set overrides; without a study,
    /// every parameter at its default. The outputs go to stdout as one JSON
    /// object; warnings to stderr.
    Simulate(SimulateArgs),
    /// List every model parameter: name, unit, default, ranges, meaning.
    ///
    /// `valid` is the hard range (a study outside it is rejected); `typical`
    /// is the range a study would normally sample.
    Params(ParamsArgs),
    /// List every model output: name, unit, kind, meaning.
    ///
    /// The columns of scenarios.csv, the names `outputs` and
    /// `rank_outputs` accept, and which of them the summaries show first
    /// (`headline`) and a ranking study ranks by default (`ranked`).
    Outputs(ParamsArgs),
    /// Measure engine throughput on the built-in rail reference study.
    ///
    /// Times the CPU engine on one thread and on all threads, and with
    /// --backend gpu|auto the WGSL engine (one warm-up run, then --repeat
    /// timed runs each); reports scenarios/s and scenario-steps/s, median and
    /// range, wall time, and for the GPU the adapter, the first-run shader
    /// compile time and the compute passes' device time (timestamp queries,
    /// where the adapter has them), with warnings when a measurement looks
    /// unreliable or the adapter is a CPU. Writes no files.
    Bench(BenchArgs),
    /// Ride comfort (ISO 2631-1, Luo et al.): weigh a signal CSV, annoyance rates.
    Comfort(comfort::ComfortArgs),
    /// Global sensitivity analysis: sample designs, analyse any model's outputs.
    Sa(sa::SaArgs),
    /// Merge the directories of a run's shards (`run --shard I/N`) into one run.
    ///
    /// Writes OUT/scenarios.csv, byte for byte the file the unsharded run
    /// writes, and OUT/summary.json, whose summary, clamp counts and step
    /// count are the unsharded run's bit for bit (the manifest sums the
    /// shards' wall times and lists them under `merged_from`), then
    /// OUT/report.html. The shards may be given in any order but must be of
    /// one run (same study, samples, seed, precision, engine, shard count)
    /// and hold each index exactly once; otherwise the message names the
    /// directory and what is wrong, exit status 2, and nothing is written.
    Merge(MergeArgs),
    /// Rank the factors of a finished run: writes DIR/ranking.csv and DIR/report.html.
    ///
    /// Recomputes the ranking from DIR/scenarios.csv and DIR/summary.json:
    /// sobol for runs of sampler = "saltelli", morris for "morris", prcc or
    /// src for any run. The run's own method writes ranking.csv (the same
    /// bytes `run` wrote), another method ranking-<method>.csv.
    Rank(rank::RankArgs),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Backend {
    /// The GPU with --precision f32 and a hardware adapter, else the CPU.
    Auto,
    /// The multi-threaded CPU engine.
    Cpu,
    /// The WGSL engine on the GPU (needs --precision f32).
    Gpu,
}

impl From<Backend> for run::Backend {
    fn from(b: Backend) -> Self {
        match b {
            Backend::Auto => run::Backend::Auto,
            Backend::Cpu => run::Backend::Cpu,
            Backend::Gpu => run::Backend::Gpu,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PrecisionArg {
    /// Double precision (the reference).
    F64,
    /// Single precision (what the GPU kernel runs).
    F32,
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Self {
        match p {
            PrecisionArg::F64 => Precision::F64,
            PrecisionArg::F32 => Precision::F32,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// scenarios.csv (resumable, shardable; what every tool opens).
    Csv,
    /// scenarios.parquet: typed columns, each with its unit, and the
    /// run's summary.json in the file's metadata (pandas, polars, pyarrow).
    Parquet,
    /// No per-scenario file: summary.json and the report's tables only.
    None,
}

impl From<FormatArg> for run::ScenarioFormat {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Csv => run::ScenarioFormat::Csv,
            FormatArg::Parquet => run::ScenarioFormat::Parquet,
            FormatArg::None => run::ScenarioFormat::None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The crash model.
    Crash,
    /// The ride model (after Luo et al., `model = "ride"` in studies).
    Ride,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The study file (TOML).
    pub study: PathBuf,
    /// Directory for scenarios.csv and summary.json, created if missing;
    /// existing files there are replaced [default: results/<study name>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Which engine runs the scenarios.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Number of scenarios (overrides the study's `samples`).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=limits::MAX_SAMPLES))]
    pub samples: Option<u64>,
    /// Sampler seed (overrides the study's `seed`).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Floating-point precision of the simulation.
    #[arg(long, value_enum, default_value_t = PrecisionArg::F64)]
    pub precision: PrecisionArg,
    /// Worker threads [default: one per core].
    #[arg(long, value_name = "N", value_parser = threads_parser())]
    pub threads: Option<usize>,
    /// Run only slice I of N (0-based, 0 <= I < N) of the study's scenarios:
    /// whole blocks of 65 536, so N is at most the number of blocks. The
    /// directory [default: results/<study name>/shard-I-of-N] also gets
    /// shard.jsonl, and `chairsim merge` joins the N directories into
    /// exactly the unsharded run's files. Not for saltelli/morris studies.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<chairsim::run::shard::Shard>,
    /// Continue the interrupted run in the output directory from its last
    /// checkpoint (written about once a second), with the same study and
    /// options: the files come out as an uninterrupted run's. Without
    /// --resume, a checkpoint left there is ignored and overwritten and the
    /// run starts from scratch. Not for saltelli/morris studies.
    #[arg(long)]
    pub resume: bool,
    /// The per-scenario file. Only csv can be resumed or sharded, and a
    /// saltelli/morris study's rows are always csv (its ranking reads them).
    #[arg(long, value_enum, default_value_t = FormatArg::Csv)]
    pub format: FormatArg,
    /// Evaluate your own design instead of sampling: a CSV file (or Parquet,
    /// named .parquet) whose columns are named for parameters and whose rows
    /// are the scenarios, in order (reals in their valid range, booleans
    /// true/false or 1/0, choices a label or its index; a column `index` is
    /// skipped). The study supplies every other parameter and must not vary
    /// one the design leaves out.
    #[arg(long, value_name = "FILE.csv|FILE.parquet", conflicts_with_all = ["samples", "seed", "shard", "resume"])]
    pub design: Option<PathBuf>,
    /// SALib's problem (its parameter file, or the problem dict as .json):
    /// the --design is then a sample file as `salib sample` writes it, with
    /// no header, its columns the problem's names in order.
    #[arg(long, value_name = "PROBLEM", requires = "design")]
    pub salib_problem: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shard directories (each written by `run --shard I/N`).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Directory for the merged scenarios.csv and summary.json (created if
    /// missing; not one of the shard directories).
    #[arg(long, value_name = "OUT")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// A study file whose fixed values to use (varied parameters at their
    /// distribution's median); without one, every parameter at its default.
    pub study: Option<PathBuf>,
    /// Set a parameter, in the units of `chairsim params` (repeatable), e.g.
    /// --set mu_seat=0.3 --set obstacle=bulkhead; fixes it if the study varies it.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Write the time history as CSV: time from the pulse onset (s), every
    /// degree of freedom, contact forces, head acceleration.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Plot the time history as SVG, one panel per unit.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write where the occupant goes as a self-contained HTML page: the
    /// wheelchair, occupant, belts and obstacle in the x-z plane over time,
    /// with contact, wheel lift, tip and head-acceleration peak marked
    /// (crash studies).
    #[arg(long, value_name = "FILE.html")]
    pub animate: Option<PathBuf>,
    /// Record a --trace / --plot row every N integration steps (of dt_ms each).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = count_parser())]
    pub trace_every: usize,
    /// Without a study: which model's defaults to simulate.
    #[arg(long, value_enum, conflicts_with = "study")]
    pub model: Option<ModelArg>,
}

#[derive(Debug, Args)]
pub struct ParamsArgs {
    /// Which model's parameters to list.
    #[arg(long, value_enum, default_value_t = ModelArg::Crash)]
    pub model: ModelArg,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Scenarios per timed run (of the GPU engine, and of the CPU rows
    /// unless --cpu-scenarios sets theirs).
    #[arg(long, value_name = "N", default_value_t = 256, value_parser = clap::value_parser!(u64).range(1..=1 << 20))]
    pub scenarios: u64,
    /// Scenarios per timed run of the CPU rows (default: --scenarios), so
    /// a GPU-sized run need not take minutes of CPU rows.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1 << 20))]
    pub cpu_scenarios: Option<u64>,
    /// Time the GPU engine alone: no CPU rows (needs --backend gpu).
    #[arg(long, requires = "backend")]
    pub skip_cpu: bool,
    /// Time the host path instead of the engines: the reference study cut
    /// to 2 steps per scenario, in memory and then as `run` writes it with
    /// each --format (none, csv, parquet), so sampling, summarising and
    /// writing bound the rate (e.g. --host-path --scenarios 1048576).
    #[arg(long, conflicts_with_all = ["skip_cpu", "cpu_scenarios", "peak_gflops"])]
    pub host_path: bool,
    /// Timed runs per configuration (after one warm-up run).
    #[arg(long, value_name = "R", default_value_t = 3, value_parser = count_parser())]
    pub repeat: usize,
    /// Floating-point precision of the simulation.
    #[arg(long, value_enum, default_value_t = PrecisionArg::F64)]
    pub precision: PrecisionArg,
    /// gpu: also time the WGSL engine (needs --precision f32); auto: also
    /// time it where it starts (any adapter), else say why not.
    #[arg(long, value_enum, default_value_t = Backend::Cpu)]
    pub backend: Backend,
    /// The machine's f32 peak, GFLOP/s, for the fraction of peak (default:
    /// cores × SIMD lanes × 2 FMA units × 2 × the clock in /proc/cpuinfo).
    #[arg(long, value_name = "GFLOPS", value_parser = positive_f64)]
    pub peak_gflops: Option<f64>,
}

fn positive_f64(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("expected a positive number, got \"{s}\"")),
    }
}

/// A worker thread count: 1 to [`limits::MAX_THREADS`].
fn threads_parser() -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(1..=limits::MAX_THREADS)
}

/// A small count (repeats, a trace stride): 1 to [`limits::MAX_REPEAT`].
fn count_parser() -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::<usize>::new().range(1..=limits::MAX_REPEAT)
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run(a) => run_cmd(a),
        Command::Merge(a) => merge_cmd(a),
        Command::Simulate(a) => simulate_cmd(a),
        Command::Params(a) => params_cmd(a),
        Command::Outputs(a) => outputs_cmd(a),
        Command::Bench(a) => bench::bench_cmd(a),
        Command::Comfort(a) => comfort::run(a),
        Command::Sa(a) => sa::run(a),
        Command::Rank(a) => rank::rank_cmd(a),
    }
}

/// The study's warnings, one line each on stderr.
fn print_warnings(study: &Study) {
    for w in &study.warnings {
        eprintln!("warning: {w}");
    }
}

// ---------------------------------------------------------------------------
// run

fn run_cmd(args: RunArgs) -> Result<ExitCode> {
    let mut study = Study::from_file(&args.study)?;
    if let Some(path) = &args.design {
        let design = match &args.salib_problem {
            Some(problem) => {
                use chairsim::sensitivity::salib;
                let names = salib::Problem::from_file(problem)?.names;
                let bytes = salib::read_bounded(path)?;
                let file = path.display().to_string();
                let rows = salib::rows_of_text(&file, &bytes, Some(names.len()))?;
                chairsim::study::design::GivenDesign::from_rows(
                    &file,
                    &names,
                    &rows,
                    &bytes,
                    study.model,
                )?
            }
            None => chairsim::study::design::GivenDesign::read(path, study.model)?,
        };
        study = study.with_design(design)?;
    }
    print_warnings(&study);
    let out_dir = args.out.unwrap_or_else(|| {
        let dir = Path::new("results").join(&study.name);
        match args.shard {
            Some(s) => dir.join(format!("shard-{}-of-{}", s.index, s.count)),
            None => dir,
        }
    });
    let activity = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(0));
    let opts = RunOptions {
        out_dir,
        samples: args.samples,
        seed: args.seed,
        precision: args.precision.into(),
        threads: args.threads,
        backend: args.backend.into(),
        shard: args.shard,
        resume: args.resume,
        format: args.format.into(),
        activity: Some(activity.clone()),
        ..Default::default()
    };
    if study.is_ranking() && opts.shard.is_none() {
        // Ranked when it is finished (a shard: after `merge`).
        return rank::run_cmd(&study, &opts);
    }
    let (_, _, range) = run::planned(&study, &opts)?;
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(range.end - range.start);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} {prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} scenarios ({per_sec}, eta {eta})",
            )
            .expect("valid template"),
        );
        bar.set_prefix(study.name.clone());
        // Progress moves per chunk of scenarios; the tick keeps the clock going.
        bar.enable_steady_tick(std::time::Duration::from_millis(200));
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    // The report goes in place with the run's files, as one set (a shard's
    // would show a slice: `merge` writes the whole one).
    let result = with_activity(&bar, &activity, || {
        chairsim::report::run_with_report(&study, &opts, &|done| {
            if done > bar.position() {
                bar.set_position(done);
            }
        })
    });
    bar.finish_and_clear();
    let (r, report) = result?;
    let mut err = std::io::stderr().lock();
    let _ = write_run_summary(&mut err, &study, &opts, &r);
    if let Some(p) = report {
        let _ = writeln!(err, "  wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// Runs `work` while a thread moves `bar` on to the scenarios the workers
/// have simulated (`activity`, [`RunOptions::activity`]) between the
/// chunk-by-chunk updates of the written count, so a run shorter than one
/// chunk still moves and has an ETA. The bar never moves back.
fn with_activity<R>(
    bar: &indicatif::ProgressBar,
    activity: &std::sync::atomic::AtomicU64,
    work: impl FnOnce() -> R,
) -> R {
    use std::sync::atomic::{AtomicBool, Ordering};
    if bar.is_hidden() {
        return work();
    }
    let done = AtomicBool::new(false);
    std::thread::scope(|scope| {
        scope.spawn(|| {
            while !done.load(Ordering::Relaxed) {
                let simulated = activity.load(Ordering::Relaxed);
                if simulated > bar.position() {
                    bar.set_position(simulated.min(bar.length().unwrap_or(u64::MAX)));
                }
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
        });
        let r = work();
        done.store(true, Ordering::Relaxed);
        r
    })
}

// ---------------------------------------------------------------------------
// merge

fn merge_cmd(args: MergeArgs) -> Result<ExitCode> {
    let t0 = std::time::Instant::now();
    // The merged files, a ranking study's ranking and the report go in
    // place as one set.
    let (r, ranked, report) = chairsim::report::merge_with_report(&args.dirs, &args.out)?;
    let mut err = std::io::stderr().lock();
    for w in &r.warnings {
        let _ = writeln!(err, "warning: {w}");
    }
    let _ = writeln!(
        err,
        "merged {} shards: {} scenarios in {:.2} s\n  wrote {} and {}",
        r.shards,
        r.samples,
        t0.elapsed().as_secs_f64(),
        r.scenarios_csv.display(),
        r.summary_path.display()
    );
    if ranked.is_some() {
        let _ = writeln!(err, "  wrote {}", args.out.join("ranking.csv").display());
    }
    let _ = writeln!(err, "  wrote {}", report.display());
    Ok(ExitCode::SUCCESS)
}

fn write_run_summary(
    w: &mut impl Write,
    study: &Study,
    opts: &RunOptions,
    r: &run::RunResult,
) -> std::io::Result<()> {
    let ran = r.scenarios.end - r.scenarios.start;
    let what = match &r.shard {
        Some(s) => format!(
            "shard {} ({ran} scenarios, {} to {} of {})",
            s.shard,
            r.scenarios.start,
            r.scenarios.end - 1,
            r.samples
        ),
        None => format!("{} scenarios", r.samples),
    };
    writeln!(
        w,
        "{}: {what} in {:.2} s ({:.0} scenarios/s, {:.3e} steps/s), {}",
        study.name,
        r.wall_s,
        ran as f64 / r.wall_s.max(1e-12),
        r.scenario_steps as f64 / r.wall_s.max(1e-12),
        engine_phrase(r, opts.precision),
    )?;
    if let Some(note) = &r.backend_note {
        writeln!(w, "  backend: {note}")?;
    }
    if let Some(at) = r.resumed_at {
        writeln!(w, "  resumed at scenario {at} from the checkpoint")?;
    }
    write_status_line(w, &r.summary)?;
    let selected = |name: &str| {
        study
            .outputs
            .iter()
            .any(|&o| study.output_specs()[o].name == name)
    };
    let mut header = false;
    // The headline outputs of the model's registry, in their order.
    let headlines = study.model.headlines();
    let (quantiles, proportions) = (&headlines.quantiles, &headlines.events);
    for &name in quantiles {
        let Some(s) = r.summary.numeric(name).filter(|s| s.moments.count > 0) else {
            continue;
        };
        if !selected(name) {
            continue;
        }
        if !header {
            writeln!(
                w,
                "  {:<22} {:>10} {:>10} {:>10} {:>10}",
                "", "p5", "p50", "p95", "p99"
            )?;
            header = true;
        }
        let q = |p| s.sketch.quantile(p);
        // An output that exists only given an event says so, and of how
        // many scenarios its quantiles are.
        let given = study
            .output_specs()
            .iter()
            .find(|o| o.name == name)
            .and_then(|o| o.defined_when)
            .map_or(String::new(), |e| {
                format!("   (given {e}: n = {})", s.moments.count)
            });
        writeln!(
            w,
            "  {name:<22} {:>10.4} {:>10.4} {:>10.4} {:>10.4}{given}",
            q(0.05),
            q(0.5),
            q(0.95),
            q(0.99)
        )?;
    }
    let mut probs = Vec::new();
    for &name in proportions {
        let stat = r.summary.numeric(name).filter(|s| s.proportion.n > 0);
        if let Some(s) = stat.filter(|_| selected(name)) {
            let (lo, hi) = s.proportion.wilson_interval(chairsim::stats::Z95);
            probs.push(format!(
                "P({name}) = {:.3} [{lo:.3}, {hi:.3}]",
                s.proportion.p()
            ));
        }
    }
    if !probs.is_empty() {
        writeln!(w, "  {}", probs.join("   "))?;
    }
    write_clamped_line(w, study, &r.clamped)?;
    if r.format == run::ScenarioFormat::None {
        return writeln!(
            w,
            "  wrote {} (--format none: no per-scenario file)",
            r.summary_path.display()
        );
    }
    writeln!(
        w,
        "  wrote {} and {}{}",
        r.scenarios_csv.display(),
        r.summary_path.display(),
        match &r.shard {
            Some(s) => format!(" and {} (for chairsim merge)", s.sidecar.display()),
            None => String::new(),
        }
    )
}

/// The engine that ran a study, for the summaries on stderr: "gpu f32 on
/// <adapter>" or "cpu f64 on 2 threads".
fn engine_phrase(r: &run::RunResult, precision: Precision) -> String {
    match &r.adapter {
        Some(a) => format!("{} {} on {a}", r.backend, precision.name()),
        None => format!(
            "{} {} on {} threads",
            r.backend,
            precision.name(),
            r.threads
        ),
    }
}

/// The run's status counts (those above zero), one line.
pub(crate) fn write_status_line(
    w: &mut impl Write,
    summary: &chairsim::stats::StudySummary,
) -> std::io::Result<()> {
    if let Some(status) = summary.status_counts() {
        let parts: Vec<String> = status
            .labels
            .iter()
            .zip(&status.counts)
            .filter(|(_, c)| **c > 0)
            .map(|(l, c)| format!("{l} {c}"))
            .collect();
        writeln!(w, "  status: {}", parts.join(", "))?;
    }
    Ok(())
}

/// How many scenarios each varied parameter clamped into its valid range
/// (those above zero), one line.
pub(crate) fn write_clamped_line(
    w: &mut impl Write,
    study: &Study,
    clamped: &[u64],
) -> std::io::Result<()> {
    let clamped: Vec<String> = study
        .varied
        .iter()
        .zip(clamped)
        .filter(|(_, n)| **n > 0)
        .map(|(v, n)| format!("{} {n}", v.name))
        .collect();
    if !clamped.is_empty() {
        writeln!(
            w,
            "  scenarios clamped into the valid range: {}",
            clamped.join(", ")
        )?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// simulate

fn simulate_cmd(args: SimulateArgs) -> Result<ExitCode> {
    let mut study = match &args.study {
        Some(path) => Study::from_file(path)?,
        None => match args.model {
            Some(ModelArg::Ride) => Study::from_defaults_for(StudyModel::Ride),
            _ => Study::from_defaults(),
        },
    };
    study.apply_overrides(args.set.iter().map(String::as_str))?;
    print_warnings(&study);
    if study.model == StudyModel::Ride {
        if args.animate.is_some() {
            return Err(chairsim::error::Error::Input {
                file: "command line".to_string(),
                field: "--animate".to_string(),
                message: "draws the crash model's occupant and wheelchair; for a ride study use \
                          --trace or --plot"
                    .to_string(),
            }
            .into());
        }
        return simulate_ride(&args, &study);
    }
    let params = study.nominal::<Crash>();
    if args.trace.is_none() && args.plot.is_none() && args.animate.is_none() {
        let values = crash::simulate(&params, study.tables::<Crash>()).values();
        return print_outcome(CRASH_OUTPUTS, &values);
    }
    let every = crash::scene::RecordEvery {
        trace_steps: if args.trace.is_some() || args.plot.is_some() {
            args.trace_every
        } else {
            0
        },
        frame_steps: if args.animate.is_some() {
            animation_frame_steps(params.dt_ms)
        } else {
            0
        },
    };
    let recording = crash::scene::simulate_recorded(&params, study.tables::<Crash>(), every);
    let values = recording.outcome.values();
    let markers: Vec<chairsim::plot::Marker> = recording
        .scene
        .events
        .iter()
        .map(|e| chairsim::plot::Marker {
            time_s: e.time_s,
            label: e.label.clone(),
        })
        .collect();
    if let Some(path) = &args.trace {
        write_trace(path, TRACE_COLUMNS, &recording.trace)?;
    }
    if let Some(path) = &args.plot {
        plot_trace(
            path,
            &study,
            TRACE_COLUMNS,
            PLOT_PANELS,
            &recording.trace,
            &markers,
        )?;
    }
    if let Some(path) = &args.animate {
        let summary: Vec<(String, String)> = ANIMATION_SUMMARY
            .iter()
            .filter_map(|name| {
                let at = CRASH_OUTPUTS.iter().position(|s| s.name == *name)?;
                Some((
                    name.to_string(),
                    output_text(&CRASH_OUTPUTS[at], values[at]),
                ))
            })
            .collect();
        let html = crash::animation::animation_html(&study.name, &recording.scene, &summary);
        write_atomically(path, |w| w.write_all(html.as_bytes()))
            .with_context(|| format!("cannot write `{}`", path.display()))?;
    }
    print_outcome(CRASH_OUTPUTS, &values)
}

/// The outputs the animation page states under the figure.
const ANIMATION_SUMMARY: &[&str] = &[
    "head_excursion_m",
    "knee_excursion_m",
    "pelvis_slide_m",
    "wheelchair_travel_m",
    "wheelchair_pitch_max_deg",
    "contact",
    "contact_part",
    "contact_time_s",
    "impact_speed_mps",
    "head_peak_g",
    "hic15",
    "tipped_over",
    "ejected",
    "status",
];

/// Steps between animation frames: one frame per simulated millisecond
/// (at least one step), smooth at the page's slow-motion speeds and a few
/// hundred kB for a second and a half of crash.
fn animation_frame_steps(dt_ms: f64) -> usize {
    let steps = (1.0 / dt_ms).round();
    if steps.is_finite() && steps >= 1.0 {
        steps as usize
    } else {
        1
    }
}

/// One output's value as people read it: a number with its unit, yes/no,
/// a label, or "missing" for an event that did not happen.
fn output_text(spec: &OutputSpec, v: f64) -> String {
    match spec.kind {
        OutputKind::Bool => (if v != 0.0 { "yes" } else { "no" }).to_string(),
        OutputKind::Label(_) => match run::output_json(spec, v) {
            Value::String(s) => s,
            other => other.to_string(),
        },
        OutputKind::Real if !v.is_finite() => "missing (the event did not happen)".to_string(),
        OutputKind::Real => {
            let unit = if spec.unit == "-" { "" } else { spec.unit };
            format!("{} {unit}", chairsim::html::number(v))
                .trim_end()
                .to_string()
        }
    }
}

/// `simulate` for a ride study: the nominal scenario in f64.
fn simulate_ride(args: &SimulateArgs, study: &Study) -> Result<ExitCode> {
    use chairsim::models::ride;
    let params = study.nominal::<Ride>();
    let values = if args.trace.is_some() || args.plot.is_some() {
        let (outcome, rows) =
            ride::simulate_traced(&params, study.tables::<Ride>(), args.trace_every);
        if let Some(path) = &args.trace {
            write_trace(path, ride::RIDE_TRACE_COLUMNS, &rows)?;
        }
        if let Some(path) = &args.plot {
            plot_trace(
                path,
                study,
                ride::RIDE_TRACE_COLUMNS,
                RIDE_PLOT_PANELS,
                &rows,
                &[],
            )?;
        }
        outcome.values()
    } else {
        ride::simulate(&params, study.tables::<Ride>()).values()
    };
    print_outcome(ride::RIDE_OUTPUTS, &values)
}

/// Prints one scenario's outcome as JSON, in registry order (a serde_json
/// map would sort the keys).
fn print_outcome(specs: &[OutputSpec], values: &[f64]) -> Result<ExitCode> {
    let mut text = String::from("{\n");
    for (i, (spec, &v)) in specs.iter().zip(values.iter()).enumerate() {
        let sep = if i + 1 < specs.len() { "," } else { "" };
        text.push_str(&format!(
            "  {}: {}{sep}\n",
            Value::from(spec.name),
            run::output_json(spec, v)
        ));
    }
    text.push_str("}\n");
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

fn write_trace(path: &Path, columns: &[&str], rows: &[Vec<f64>]) -> Result<()> {
    let time = columns.iter().position(|c| *c == "time_s");
    write_atomically(path, |w| {
        writeln!(w, "{}", columns.join(","))?;
        for row in rows {
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    w.write_all(b",")?;
                }
                if Some(i) == time {
                    w.write_all(trace_time(*v).as_bytes())?;
                } else {
                    write!(w, "{v}")?;
                }
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    })?;
    Ok(())
}

/// A trace's time as people read it: the engines keep time as a running
/// sum of steps, which drifts in the last digits (0.00009999999998328743
/// for 0.1 ms); every step is a whole number of nanoseconds (the shortest
/// allowed, 5 µs, included), so the time is printed to the nanosecond with
/// trailing zeros cut: 0.0001, -0.3, 1.2345.
fn trace_time(t_s: f64) -> String {
    if !t_s.is_finite() {
        return t_s.to_string();
    }
    let text = format!("{t_s:.9}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" | "" => "0".to_string(),
        t => t.to_string(),
    }
}

/// The trace plot's panels: what a crash engineer reads first, in order.
/// Columns that stay zero for the whole run (an unworn belt) are left out;
/// the CSV keeps every column.
const PLOT_PANELS: &[(&str, &[&str])] = &[
    (
        "deceleration, head acceleration (g)",
        &["pulse_g", "head_accel_g"],
    ),
    (
        "displacement toward travel (m)",
        &[
            "wheelchair_x_m",
            "hip_x_m",
            "knee_x_m",
            "head_x_m",
            "pelvis_slide_m",
        ],
    ),
    (
        "rotation from the seated posture (deg)",
        &[
            "wheelchair_pitch_deg",
            "pelvis_pitch_deg",
            "torso_pitch_deg",
            "head_pitch_deg",
            "shank_pitch_deg",
        ],
    ),
    (
        "contact force (N)",
        &[
            "obstacle_force_n",
            "floor_body_force_n",
            "seat_normal_n",
            "backrest_normal_n",
            "footrest_normal_n",
            "rear_wheel_normal_n",
            "castor_normal_n",
            "lap_belt_n",
            "shoulder_belt_n",
            "tiedown_n",
        ],
    ),
];

/// The ride trace plot's panels: the road under the wheels, the frame's
/// motion, the occupant's weighted accelerations (what a_v is made of) and
/// the wheel loads (lift-off shows as a load of 0).
const RIDE_PLOT_PANELS: &[(&str, &[&str])] = &[
    (
        "road under the wheels, wheel-radius filtered (m)",
        &[
            "effective_dl_m",
            "effective_dr_m",
            "effective_cl_m",
            "effective_cr_m",
            "frame_z_m",
        ],
    ),
    (
        "frame and occupant rotation (deg)",
        &[
            "frame_pitch_deg",
            "frame_roll_deg",
            "chest_pitch_deg",
            "head_pitch_deg",
        ],
    ),
    (
        "acceleration (m/s²)",
        &[
            "seat_az_mps2",
            "chest_az_mps2",
            "head_az_mps2",
            "head_ax_mps2",
        ],
    ),
    (
        "ISO 2631-1 weighted acceleration (m/s²)",
        &[
            "chest_awx_mps2",
            "chest_awz_mps2",
            "head_awx_mps2",
            "head_awz_mps2",
        ],
    ),
    (
        "wheel load (N)",
        &[
            "load_dl_n",
            "load_dr_n",
            "load_cl_n",
            "load_cr_n",
            "cushion_n",
        ],
    ),
];

/// Plots the trace (time, the first column, on the x axis).
fn plot_trace(
    path: &Path,
    study: &Study,
    columns: &[&str],
    panels: &[(&str, &[&str])],
    rows: &[Vec<f64>],
    markers: &[chairsim::plot::Marker],
) -> Result<()> {
    let time: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let column = |name: &str| columns.iter().position(|c| *c == name);
    let panels: Vec<chairsim::plot::Panel> = panels
        .iter()
        .map(|(label, names)| chairsim::plot::Panel {
            y_label: label.to_string(),
            series: names
                .iter()
                .filter_map(|n| column(n).map(|c| (n.to_string(), c)))
                .map(|(n, c)| (n, rows.iter().map(|r| r[c]).collect::<Vec<f64>>()))
                .filter(|(_, v)| v.iter().any(|x| *x != 0.0))
                .collect(),
        })
        .filter(|p| !p.series.is_empty())
        .collect();
    let title = format!("chairsim simulate: {}", study.name);
    chairsim::plot::plot_trace_svg(path, &title, &time, &panels, markers)
        .with_context(|| format!("cannot plot `{}`", path.display()))?;
    Ok(())
}

// ---------------------------------------------------------------------------
// params

fn params_cmd(args: ParamsArgs) -> Result<ExitCode> {
    let specs: Vec<&ParamSpec> = match args.model {
        ModelArg::Crash => params::crash_param_specs().collect(),
        ModelArg::Ride => chairsim::models::ride::ride_param_specs().collect(),
    };
    let mut out = std::io::stdout().lock();
    if args.json {
        let list: Vec<Value> = specs.iter().map(|s| s.to_json()).collect();
        serde_json::to_writer_pretty(&mut out, &list)?;
        writeln!(out)?;
    } else {
        let rows: Vec<[String; 6]> = specs
            .iter()
            .map(|s| {
                let (default, typical, valid) = match s.kind {
                    Kind::Path => ("-".to_string(), "-".to_string(), s.allowed_text()),
                    Kind::Real => {
                        // Written like the valid range ("a to b": a dash
                        // reads badly beside negative numbers).
                        let typical = ParamSpec {
                            min: s.typical_min,
                            max: s.typical_max,
                            ..**s
                        };
                        (s.default_text(), typical.allowed_text(), s.allowed_text())
                    }
                    _ => (s.default_text(), "-".to_string(), s.allowed_text()),
                };
                [
                    s.name.to_string(),
                    s.unit.to_string(),
                    default,
                    typical,
                    valid,
                    s.doc.to_string(),
                ]
            })
            .collect();
        let head = ["name", "unit", "default", "typical", "valid", "meaning"];
        out.write_all(aligned_table(head, &rows).as_bytes())?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// A plain-text table: every column but the last padded to its widest
/// cell (two spaces after it), the last (the meaning) left free, the
/// header line first.
fn aligned_table<const N: usize>(head: [&str; N], rows: &[[String; N]]) -> String {
    let mut width = head.map(|h| h.chars().count());
    for r in rows {
        for (w, c) in width.iter_mut().zip(r.iter()).take(N - 1) {
            *w = (*w).max(c.chars().count());
        }
    }
    let mut text = String::new();
    let mut line = |cells: [&str; N]| {
        for (i, c) in cells.iter().enumerate() {
            text.push_str(c);
            if i + 1 < N {
                text.push_str(&" ".repeat(width[i] - c.chars().count() + 2));
            }
        }
        text.push('\n');
    };
    line(head);
    for r in rows {
        line(r.each_ref().map(|c| c.as_str()));
    }
    text
}

/// `chairsim outputs`: the output registry as `params` shows the inputs.
fn outputs_cmd(args: ParamsArgs) -> Result<ExitCode> {
    let kind = match args.model {
        ModelArg::Crash => chairsim::study::ModelKind::Crash,
        ModelArg::Ride => chairsim::study::ModelKind::Ride,
    };
    let specs = kind.outputs();
    let mut out = std::io::stdout().lock();
    if args.json {
        let list: Vec<Value> = specs
            .iter()
            .map(chairsim::registry::OutputSpec::to_json)
            .collect();
        serde_json::to_writer_pretty(&mut out, &list)?;
        writeln!(out)?;
    } else {
        let rows: Vec<[String; 5]> = specs
            .iter()
            .map(|o| {
                let mut role = o.headline_name().unwrap_or("-").to_string();
                if o.headline.rank.is_some() {
                    role.push_str(", ranked");
                }
                let mut doc = o.doc.to_string();
                if let chairsim::registry::OutputKind::Label(values) = o.kind {
                    doc.push_str(&format!(" One of: {}.", values.join(", ")));
                }
                [
                    o.name.to_string(),
                    o.unit.to_string(),
                    o.kind_name().to_string(),
                    role,
                    doc,
                ]
            })
            .collect();
        let head = ["name", "unit", "kind", "headline", "meaning"];
        out.write_all(aligned_table(head, &rows).as_bytes())?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}
