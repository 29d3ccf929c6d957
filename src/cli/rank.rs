//! The command-line side of ranking: `chairsim rank DIR` and `chairsim run`
//! on a saltelli or morris study, and the report after an ordinary run.
//! Progress and the human summary go to stderr, as for `run`.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use chairsim::error::Error;
use chairsim::ranking::{
    Method, OutputRanking, Ranking, RunOptions, RunResult, rank_dir, rankings_beside,
    write_ranking_csv,
};
use chairsim::report::{run_ranking_with_report, write_report_into};
use chairsim::run::outdir::OutDir;
use chairsim::study::Study;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Sobol' total (ST) and first-order (S1) indices (runs of sampler = "saltelli").
    Sobol,
    /// Morris mu*, sigma, mu (runs of sampler = "morris").
    Morris,
    /// Partial rank correlation coefficients (any run).
    Prcc,
    /// Standardised regression coefficients (any run).
    Src,
    /// First-order Sobol' indices from the run's own rows, with PRCC for
    /// the direction (any run; what every Monte Carlo report shows).
    GivenData,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Sobol => Method::Sobol,
            MethodArg::Morris => Method::Morris,
            MethodArg::Prcc => Method::Prcc,
            MethodArg::Src => Method::Src,
            MethodArg::GivenData => Method::GivenData,
        }
    }
}

/// `chairsim rank DIR`.
#[derive(Debug, Args)]
pub struct RankArgs {
    /// A finished run's directory (with scenarios.csv and summary.json).
    pub dir: PathBuf,
    /// An output to rank the factors by (repeat, or separate by commas)
    /// [default: the study's rank_outputs; for random/lhs/sobol runs
    /// head_excursion_m, knee_excursion_m, contact where present, and with
    /// --method given-data the headline outputs and events the report
    /// ranks].
    #[arg(long = "output", value_name = "NAME", value_delimiter = ',')]
    pub outputs: Vec<String>,
    /// The ranking method [default: sobol for saltelli runs, morris for
    /// morris runs, prcc otherwise].
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
}

fn progress_bar(name: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} {prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} scenarios ({per_sec}, eta {eta})",
        )
        .expect("valid template"),
    );
    bar.set_prefix(name.to_string());
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

/// `chairsim run` on a ranking study: runs it, prints the summary and the
/// ranking to stderr.
pub fn run_cmd(study: &Study, opts: &RunOptions) -> anyhow::Result<ExitCode> {
    if let Some(w) = chairsim::ranking::saltelli_samples_warning(study, opts.samples, "--samples") {
        eprintln!("warning: {w}");
    }
    let bar = progress_bar(&study.name);
    let result = run_ranking_with_report(study, opts, &|done, most| {
        bar.set_length(most);
        bar.set_position(done);
    });
    bar.finish_and_clear();
    let (r, report) = result?;
    let mut err = std::io::stderr().lock();
    let _ = write_run_summary(&mut err, study, opts, &r, &report);
    Ok(ExitCode::SUCCESS)
}

fn write_run_summary(
    w: &mut impl Write,
    study: &Study,
    opts: &RunOptions,
    r: &RunResult,
    report: &Path,
) -> std::io::Result<()> {
    let d = &r.design;
    let layout = if d.sampler == "saltelli" {
        format!(
            "{} replicate(s) × N = {} base rows × {} blocks",
            d.replicates, d.n, d.rows_per_unit
        )
    } else {
        format!(
            "{} trajectories × {} steps, {} levels",
            d.n, d.rows_per_unit, d.levels
        )
    };
    writeln!(
        w,
        "{}: {} {} scenarios ({layout}) in {:.2} s ({:.0} scenarios/s), {}; {:.2} s in all",
        study.name,
        r.scenarios,
        d.sampler,
        r.wall_s,
        r.scenarios as f64 / r.wall_s.max(1e-12),
        super::engine_phrase(&r.run, opts.precision),
        r.total_s
    )?;
    if let Some(at) = r.run.resumed_at {
        writeln!(w, "  resumed at scenario {at} from the checkpoint")?;
    }
    if let Some(t) = &r.target {
        let steps: Vec<String> = t
            .history
            .iter()
            .map(|(n, h)| format!("N {n}: ±{h:.4}"))
            .collect();
        writeln!(
            w,
            "  target_ci {}: widest ST half-width {} — {}",
            t.target,
            steps.join(", "),
            if t.reached {
                format!("reached at N = {}", d.n)
            } else {
                format!("not reached by N = {} (samples)", d.n_max)
            }
        )?;
    }
    super::write_status_line(w, &r.summary)?;
    super::write_clamped_line(w, study, &r.clamped)?;
    write_ranking(w, &r.ranking)?;
    writeln!(
        w,
        "  wrote {}, {}, {} and {}",
        r.scenarios_csv.display(),
        r.summary_path.display(),
        r.ranking_csv.display(),
        report.display()
    )
}

fn exclusions(o: &OutputRanking, unit: &str) -> String {
    let e = &o.excluded;
    if e.total() == 0 {
        format!("all {} {unit} used", o.units)
    } else {
        let given = chairsim::study::output_spec_named(&o.output).and_then(|s| s.defined_when);
        let missing = match given {
            Some(event) => format!("{} without a {event}: ranked given {event}", e.missing),
            None => format!("{} missing", e.missing),
        };
        format!(
            "{} of {} {unit} excluded ({} not ok, {missing})",
            e.total(),
            o.units,
            e.not_ok,
        )
    }
}

/// The ranking as a short table per output.
pub fn write_ranking(w: &mut impl Write, r: &Ranking) -> std::io::Result<()> {
    writeln!(
        w,
        "  ranking ({}): intervals {}; a {} with a scenario not ok or a value missing is dropped whole",
        r.method.name(),
        r.intervals,
        match r.unit {
            "base rows" => "base row (all its blocks)",
            "trajectories" => "trajectory",
            _ => "row",
        }
    )?;
    for o in &r.outputs {
        match &o.indices {
            Err(e) => writeln!(
                w,
                "  {}: no ranking: {e} ({})",
                o.output,
                exclusions(o, r.unit)
            )?,
            Ok(sets) => {
                writeln!(w, "  {} ({}):", o.output, exclusions(o, r.unit))?;
                let main = &sets[0];
                let second = sets.get(1).filter(|s| s.labels.len() == main.labels.len());
                let width = main.labels.iter().map(|l| l.len()).max().unwrap_or(6);
                for i in main.order() {
                    let mut line = format!(
                        "    {:>2}. {:<width$}  {} {:>8.4} [{:>8.4}, {:>8.4}]",
                        main.ranks()[i],
                        main.labels[i],
                        main.name,
                        main.values[i],
                        main.ci[i].low,
                        main.ci[i].high
                    );
                    if let Some(s) = second {
                        line.push_str(&format!(
                            "   {} {:>8.4} [{:>8.4}, {:>8.4}]",
                            s.name, s.values[i], s.ci[i].low, s.ci[i].high
                        ));
                    }
                    writeln!(w, "{line}")?;
                }
                if let Some(weak) = o.weakness(r.unit) {
                    writeln!(w, "    warning: {weak}")?;
                }
            }
        }
    }
    Ok(())
}

/// `chairsim rank DIR [--output NAME]... [--method M]`: recomputes the
/// ranking of a finished run from its scenarios.csv and summary.json;
/// writes `DIR/ranking.csv` (the run's own method) or
/// `DIR/ranking-<method>.csv`, and `DIR/report.html`.
pub fn rank_cmd(args: RankArgs) -> anyhow::Result<ExitCode> {
    let dir = &args.dir;
    if !dir.is_dir() {
        return Err(Error::input(
            "command line",
            "DIR",
            format!("`{}` is not a directory of a finished run", dir.display()),
        )
        .into());
    }
    // Held while it reads the run and adds the ranking and the report, so
    // that no run replaces the files under it.
    let held = OutDir::acquire(dir)?;
    if !dir.join("summary.json").is_file() || !dir.join("scenarios.csv").is_file() {
        // A finished run in another format: say which, and what to do.
        let why = if !dir.join("summary.json").is_file() {
            "it needs scenarios.csv and summary.json, as `chairsim run` writes them".to_string()
        } else if dir.join("scenarios.parquet").is_file() {
            "it was written with `--format parquet`, and `rank` reads scenarios.csv: its \
             report.html already ranks its factors (given-data); rerun the study with \
             `--format csv` to rank it with other methods"
                .to_string()
        } else {
            "it was written with `--format none`, which keeps no rows to rank: rerun the \
             study with `--format csv`"
                .to_string()
        };
        return Err(Error::input(
            "command line",
            "DIR",
            format!("`{}` is not a run `rank` can read: {why}", dir.display()),
        )
        .into());
    }
    let outputs = (!args.outputs.is_empty()).then_some(args.outputs.as_slice());
    let (info, ranking) = rank_dir(dir, args.method.map(Method::from), outputs)?;
    let name = ranking.method.file_name(&info.sampler);
    write_ranking_csv(&held.staging().join(&name), &ranking)?;
    let all = rankings_beside(dir, &info, ranking.clone())?;
    write_report_into(dir, held.staging(), &all)?;
    held.commit_adding()?;
    let path = dir.join(name);
    let report = dir.join("report.html");
    let mut err = std::io::stderr().lock();
    let _ = writeln!(
        err,
        "{}: {} run, ranked by {}",
        info.study,
        info.sampler,
        ranking.method.name()
    );
    let _ = write_ranking(&mut err, &ranking);
    let _ = writeln!(err, "  wrote {} and {}", path.display(), report.display());
    Ok(ExitCode::SUCCESS)
}
