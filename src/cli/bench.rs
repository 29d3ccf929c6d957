//! `chairsim bench`: the headless benchmark (scenarios per second and
//! scenario-steps per second on each engine, against a baseline measured in
//! the same run, and the counted flops against the machine's peak).

use super::*;

/// Bench scenarios whose operations are counted (`chairsim::bench::flops`).
const FLOP_SCENARIOS: u64 = 64;

/// The built-in reference study.
const REFERENCE_STUDY: &str = include_str!("../../studies/rail-reference.toml");

fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn cpu_model() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    text.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

struct Config {
    label: &'static str,
    /// Scenarios per timed run.
    scenarios: u64,
    /// Scenario-steps per timed run.
    steps_per_run: u64,
    backend: &'static str,
    adapter: String,
    threads: usize,
    wall_s: Vec<f64>,
    scenarios_per_s: Vec<f64>,
    steps_per_s: Vec<f64>,
    /// The GPU side, on the GPU engine only.
    gpu: Option<GpuTimes>,
}

/// What `bench` measures of the GPU engine beyond throughput.
struct GpuTimes {
    info: chairsim::gpu::GpuInfo,
    /// Wall time of compiling the kernel on the fresh device, s.
    shader_compile_s: f64,
    timestamp_period_ns: Option<f64>,
    /// Device time of the compute passes, per timed run (`wall_s` order);
    /// empty when unavailable.
    pass_s: Vec<f64>,
    /// Why `pass_s` is empty.
    pass_note: Option<String>,
}

impl GpuTimes {
    /// Median share of each run's wall time spent in the compute passes.
    fn pass_share(&self, wall_s: &[f64]) -> Option<f64> {
        let shares: Vec<f64> = self
            .pass_s
            .iter()
            .zip(wall_s)
            .map(|(g, w)| g / w.max(1e-12))
            .collect();
        (!shares.is_empty()).then(|| median(&shares))
    }
}

fn spread(xs: &[f64]) -> Value {
    json!({
        "median": median(xs),
        "min": xs.iter().copied().fold(f64::INFINITY, f64::min),
        "max": xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    })
}

/// The GPU engine for `bench`, with its compute passes timed: required
/// under `--backend gpu`; under `auto`, where it starts (any adapter:
/// this measures it), else the reason it was left out.
fn bench_gpu_engine(
    backend: Backend,
    precision: Precision,
) -> Result<(Option<run::Engine>, Option<String>)> {
    let started = match backend {
        Backend::Cpu => return Ok((None, None)),
        Backend::Gpu => run::Engine::select(run::Backend::Gpu, precision)?,
        Backend::Auto => match run::Engine::select(run::Backend::Gpu, precision) {
            Ok(e) => e,
            Err(e) => {
                return Ok((
                    None,
                    Some(format!("gpu not timed: {:#}", anyhow::Error::from(e))),
                ));
            }
        },
    };
    Ok((Some(started.with_pass_timing()), None))
}

pub(super) fn bench_cmd(args: BenchArgs) -> Result<ExitCode> {
    let study = Study::from_toml_str(
        REFERENCE_STUDY,
        "studies/rail-reference.toml (built in)",
        Path::new("."),
        "rail-reference",
    )?;
    if args.host_path {
        return host_path_cmd(&args);
    }
    let precision: Precision = args.precision.into();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cpu = cpu_model().unwrap_or_else(|| "unknown CPU".to_string());
    if args.skip_cpu && args.backend != Backend::Gpu {
        return Err(chairsim::error::Error::input(
            "chairsim bench",
            "--skip-cpu",
            "times the GPU engine alone, so it needs --backend gpu (allowed: --backend gpu)",
        )
        .into());
    }
    let n = args.scenarios;
    let cpu_n = args.cpu_scenarios.unwrap_or(n);
    let mut configs = Vec::new();
    let mut warnings = Vec::new();
    let mut steps_per_run = Vec::new();
    let cpu_engine = run::Engine::cpu();
    let (gpu_engine, gpu_skipped) = bench_gpu_engine(args.backend, precision)?;
    let one_at_a_time = run::Engine::cpu_one_at_a_time();
    let mut runs = Vec::new();
    if !args.skip_cpu {
        runs.push(("single thread", Some(1), &cpu_engine, cpu_n));
        runs.push(("all threads", None, &cpu_engine, cpu_n));
    }
    if let Some(g) = &gpu_engine {
        runs.push(("gpu", None, g, n));
    }
    if !args.skip_cpu {
        // The baseline the batch step is measured against, in the same
        // run: the CPU engine without lanes, one scenario at a time.
        runs.push(("one at a time", Some(1), &one_at_a_time, cpu_n));
    }
    for (label, threads, eng, n) in runs {
        // Warm-up: page in code and data, spin up the pool.
        run::run_in_memory_on(&study, n.min(64), precision, threads, eng)?;
        let mut c = Config {
            label,
            scenarios: n,
            backend: eng.backend(),
            adapter: eng.adapter().unwrap_or_else(|| cpu.clone()),
            threads: 0,
            wall_s: Vec::new(),
            scenarios_per_s: Vec::new(),
            steps_per_s: Vec::new(),
            steps_per_run: 0,
            gpu: eng.kernel().map(|k| GpuTimes {
                info: k.gpu().info.clone(),
                shader_compile_s: k.compile_s(),
                timestamp_period_ns: k.gpu().timestamp_period_ns(),
                pass_s: Vec::new(),
                pass_note: None,
            }),
        };
        for _ in 0..args.repeat {
            let r = run::run_in_memory_on(&study, n, precision, threads, eng)?;
            let wall = r.wall_s.max(1e-12);
            c.threads = r.threads;
            c.steps_per_run = r.scenario_steps;
            c.wall_s.push(r.wall_s);
            c.scenarios_per_s.push(r.samples as f64 / wall);
            c.steps_per_s.push(r.scenario_steps as f64 / wall);
            if let Some(g) = &mut c.gpu {
                match (r.gpu_pass_s, r.gpu_pass_note) {
                    (Some(s), _) => g.pass_s.push(s),
                    (None, note) => g.pass_note = note,
                }
            }
        }
        if let Some(g) = &mut c.gpu {
            // All runs or none: a figure that covers only some would mislead.
            if g.pass_note.is_some() {
                g.pass_s.clear();
            }
            if g.info.software {
                warnings.push(format!(
                    "{label}: adapter `{}` is a CPU (software) device: its times are the shader running on the CPU cores, not on a GPU",
                    g.info.name
                ));
            }
        }
        let med = median(&c.wall_s);
        if c.wall_s.len() >= 3 && c.wall_s[0] > 1.25 * med {
            warnings.push(format!(
                "{label}: the first timed run was {:.0} % slower than the median (caches or CPU frequency still settling); consider more --repeat",
                100.0 * (c.wall_s[0] / med - 1.0)
            ));
        }
        let (lo, hi) = c
            .wall_s
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &w| {
                (lo.min(w), hi.max(w))
            });
        if c.wall_s.len() >= 2 && hi > 1.5 * lo {
            warnings.push(format!(
                "{label}: run times vary by {:.0} % (the machine may be busy); results are unreliable",
                100.0 * (hi / lo - 1.0)
            ));
        }
        if med < 0.05 {
            warnings.push(format!(
                "{label}: a run takes only {:.1} ms; use more --scenarios for a stable figure",
                med * 1e3
            ));
        }
        steps_per_run.push(c.steps_per_run);
        configs.push(c);
    }
    steps_per_run.sort_unstable();
    steps_per_run.dedup();
    // The ratios between rows measured in this run; none without CPU rows.
    let row = |label: &str| configs.iter().find(|c| c.label == label);
    let ratio = |a: &str, b: &str| -> Option<f64> {
        Some(median(&row(a)?.scenarios_per_s) / median(&row(b)?.scenarios_per_s))
    };
    let speedup = ratio("all threads", "single thread");
    let lanes_speedup = ratio("single thread", "one at a time");
    let gpu_speedup = ratio("gpu", "all threads");
    // Counted operations per step over the first bench scenarios (the same
    // point set), and the f32 peak they are compared with.
    let flops = chairsim::bench::flops::study_step_flops(&study, n, FLOP_SCENARIOS)?;
    let flops_per_step = flops.step.flops(1.0);
    let peak = match args.peak_gflops {
        Some(g) => Some(chairsim::bench::flops::Peak::given(g, cores)),
        None => chairsim::bench::flops::Peak::of_machine(cores),
    };
    // GFLOP/s per timed run, and the fraction of the CPU's peak (not for the
    // GPU engine: the peak is the CPU's).
    let gflops = |c: &Config| -> Vec<f64> {
        c.steps_per_s
            .iter()
            .map(|s| s * flops_per_step / 1e9)
            .collect()
    };
    let of_peak = |c: &Config| -> Option<f64> {
        let p = peak.as_ref().filter(|_| c.backend == "cpu")?;
        Some(median(&gflops(c)) / p.gflops)
    };
    let mut out = std::io::stdout().lock();
    if args.json {
        let runs: Vec<Value> = configs
            .iter()
            .map(|c| {
                let g = c.gpu.as_ref();
                json!({
                    "scenarios": c.scenarios,
                    "scenario_steps_per_run": c.steps_per_run,
                    "backend": c.backend,
                    "adapter": c.adapter,
                    "precision": precision.name(),
                    "config": c.label,
                    "threads": c.threads,
                    "wall_s": c.wall_s,
                    "scenarios_per_s": spread(&c.scenarios_per_s),
                    "scenario_steps_per_s": spread(&c.steps_per_s),
                    // Counted model flops per step × steps/s (see "flops").
                    "gflops": spread(&gflops(c)),
                    "fraction_of_f32_peak": of_peak(c),
                    // GPU only (null on the CPU engine).
                    "adapter_type": g.map(|g| &g.info.device_type),
                    "software_adapter": g.map(|g| g.info.software),
                    "driver": g.map(|g| &g.info.driver),
                    "shader_compile_s": g.map(|g| g.shader_compile_s),
                    "timestamp_query": g.map(|g| g.timestamp_period_ns.is_some()),
                    "timestamp_period_ns": g.and_then(|g| g.timestamp_period_ns),
                    "gpu_pass_s": g.and_then(|g| (!g.pass_s.is_empty()).then_some(&g.pass_s)),
                    "gpu_pass_share": g.and_then(|g| g.pass_share(&c.wall_s)),
                    "gpu_pass_note": g.and_then(|g| g.pass_note.as_ref()),
                })
            })
            .collect();
        let v = json!({
            "chairsim_version": env!("CARGO_PKG_VERSION"),
            "study": study.name,
            "scenarios": n,
            "repeat": args.repeat,
            "cpu_scenarios": (!args.skip_cpu).then_some(cpu_n),
            "scenario_steps_per_run": (steps_per_run.len() == 1).then(|| steps_per_run[0]),
            "machine": { "cores": cores, "cpu": cpu },
            "runs": runs,
            "speedup_all_vs_single": speedup,
            "speedup_lanes_vs_one_at_a_time": lanes_speedup,
            "speedup_gpu_vs_all_threads": gpu_speedup,
            "flops": {
                "note": "counted scalar operations of the model's source (chairsim::bench::flops::Counted), not hardware counters",
                "scenarios_counted": flops.scenarios,
                "per_step": flops.step,
                "integrator_per_step": flops.integrator,
                "setup_per_scenario": flops.setup,
                "basic_per_step": flops.step.basic(),
                "special_per_step": flops.step.special(),
                "special_cost": 1.0,
                "flops_per_step": flops_per_step,
            },
            "peak": peak,
            "gpu_skipped": gpu_skipped,
            "warnings": warnings,
        });
        serde_json::to_writer_pretty(&mut out, &v)?;
        writeln!(out)?;
    } else {
        let sizes = if steps_per_run.len() == 1 {
            format!("{n} scenarios, {} steps per run", steps_per_run[0])
        } else {
            format!("gpu {n} scenarios, cpu {cpu_n} scenarios per run")
        };
        writeln!(
            out,
            "chairsim {} bench: {} ({sizes}), {}, {} timed runs each",
            env!("CARGO_PKG_VERSION"),
            study.name,
            precision.name(),
            args.repeat
        )?;
        writeln!(out, "machine: {cpu}, {cores} cores")?;
        writeln!(
            out,
            "{:<14} {:>7}  {:>28}  {:>32}  {:>8}  {:>18}  {:>16}",
            "config",
            "threads",
            "scenarios/s median [min–max]",
            "scenario-steps/s median [min–max]",
            "wall_s",
            "gpu_pass_s (share)",
            "shader_compile_s"
        )?;
        for c in &configs {
            let s = &c.scenarios_per_s;
            let t = &c.steps_per_s;
            let mm = |v: &[f64]| {
                (
                    v.iter().copied().fold(f64::INFINITY, f64::min),
                    v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                )
            };
            let (slo, shi) = mm(s);
            let (tlo, thi) = mm(t);
            // Medians; "-": not applicable (CPU), "n/a": not measurable.
            let (pass, compile) = match &c.gpu {
                None => ("-".to_string(), "-".to_string()),
                Some(g) => (
                    match g.pass_share(&c.wall_s) {
                        Some(share) => {
                            format!("{:.4} ({:.0} %)", median(&g.pass_s), 100.0 * share)
                        }
                        None => "n/a".to_string(),
                    },
                    format!("{:.3}", g.shader_compile_s),
                ),
            };
            writeln!(
                out,
                "{:<14} {:>7}  {:>28}  {:>32}  {:>8.4}  {:>18}  {:>16}",
                c.label,
                c.threads,
                format!("{:.0} [{:.0}–{:.0}]", median(s), slo, shi),
                format!("{:.3e} [{:.3e}–{:.3e}]", median(t), tlo, thi),
                median(&c.wall_s),
                pass,
                compile,
            )?;
        }
        if let Some(x) = speedup {
            writeln!(out, "all threads / single thread: {x:.2}×")?;
        }
        if let Some(x) = lanes_speedup {
            writeln!(
                out,
                "single thread / one at a time (batch step, {} lanes, against one scenario at a time, 1 thread each): {x:.2}×",
                chairsim::models::crash::BATCH_LANES
            )?;
        }
        let f = &flops.step;
        writeln!(
            out,
            "flops: counted scalar operations of the model's source, not hardware counters; mean over the first {} scenarios",
            flops.scenarios
        )?;
        writeln!(
            out,
            "  per step: {:.0} basic (add/sub {:.0}, mul {:.0}, fma {:.0} ×2, div {:.0}) + {:.0} sqrt + {:.0} transcendental at 1 op each (a lower bound) = {:.0}; {:.0} compare/min/max/abs, not flops",
            f.basic(),
            f.add,
            f.mul,
            f.fma,
            f.div,
            f.sqrt,
            f.transcendental,
            flops_per_step,
            f.compare
        )?;
        writeln!(
            out,
            "  set-up per scenario (not in the rates): {:.0} flops",
            flops.setup.flops(1.0)
        )?;
        match &peak {
            Some(p) => writeln!(out, "f32 peak: {}", p.describe())?,
            None => writeln!(
                out,
                "f32 peak: unknown (no clock in /proc/cpuinfo); give --peak-gflops"
            )?,
        }
        for c in &configs {
            writeln!(
                out,
                "{:<14} {:>8.2} GFLOP/s  {}",
                c.label,
                median(&gflops(c)),
                match (of_peak(c), &c.gpu) {
                    (Some(x), _) => format!("{:.2} % of f32 peak", 100.0 * x),
                    (None, Some(_)) => "(the peak is the CPU's)".to_string(),
                    (None, None) => "of an unknown peak".to_string(),
                }
            )?;
        }
        // From the GPU row, when there is one and a CPU row to compare
        // (not the third row whatever it is: without a GPU that is the
        // one-at-a-time CPU row).
        if let (Some(g), Some(x)) = (row("gpu"), gpu_speedup) {
            writeln!(out, "gpu ({}) / all threads: {x:.2}×", g.adapter)?;
        }
        for c in &configs {
            let Some(g) = &c.gpu else { continue };
            let i = &g.info;
            writeln!(
                out,
                "{}: adapter {} ({}, {}, {}); timestamp queries: {}",
                c.label,
                i.name,
                i.backend,
                i.device_type,
                if i.driver.is_empty() {
                    "no driver info"
                } else {
                    &i.driver
                },
                match g.timestamp_period_ns {
                    Some(p) => format!("supported, {p} ns per tick"),
                    None => "not supported".to_string(),
                }
            )?;
            if let Some(note) = &g.pass_note {
                writeln!(out, "{}: gpu_pass_s n/a: {note}", c.label)?;
            }
        }
        if let Some(skipped) = &gpu_skipped {
            writeln!(out, "{skipped}")?;
        }
        for w in &warnings {
            writeln!(out, "warning: {w}")?;
        }
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// The study `--host-path` times: the reference study cut to two
/// integration steps per scenario (no settling, 0.5 ms steps, 1 ms), so
/// the run is bound by sampling, summarising and writing, not by physics.
fn host_path_study() -> Result<Study> {
    let text = REFERENCE_STUDY.replacen(
        "[fixed]\n",
        "[fixed]\nsettle_ms = 0\ndt_ms = 0.5\nsim_duration_ms = 1\n",
        1,
    );
    Ok(Study::from_toml_str(
        &text,
        "studies/rail-reference.toml (built in, cut to 2 steps per scenario)",
        Path::new("."),
        "rail-reference",
    )?)
}

/// The process's peak resident memory so far, MiB (Linux; `None` elsewhere).
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kib: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kib / 1024.0)
}

/// One `--host-path` configuration's timed runs.
struct HostRow {
    label: &'static str,
    /// Wall time of the run (simulating, summarising and writing the
    /// per-scenario file and summary.json), s.
    run_s: Vec<f64>,
    /// With the report rendered and the set put in place, as `run` does, s.
    total_s: Vec<f64>,
    /// Bytes of the per-scenario file.
    file_bytes: u64,
    /// The process's peak resident memory after this row, MiB.
    peak_rss_mib: Option<f64>,
}

/// `chairsim bench --host-path`: the host side of a run at the rate a GPU
/// would feed it. The same scenarios in memory (the baseline: no file),
/// then as `chairsim run` writes them with each `--format`, in this order
/// within each pass, so a growing peak memory would show; the passes
/// repeat the whole sequence.
pub(super) fn host_path_cmd(args: &BenchArgs) -> Result<ExitCode> {
    let study = host_path_study()?;
    let precision: Precision = args.precision.into();
    let backend = match args.backend {
        Backend::Gpu => run::Backend::Gpu,
        _ => run::Backend::Cpu,
    };
    let engine = run::Engine::select(backend, precision)?;
    let n = args.scenarios;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cpu = cpu_model().unwrap_or_else(|| "unknown CPU".to_string());
    let tmp = tempfile::tempdir().context("a temporary directory for the bench's runs")?;
    let mut steps_per_run = 0;
    let formats = [
        ("in memory", None),
        ("none", Some(run::ScenarioFormat::None)),
        ("csv", Some(run::ScenarioFormat::Csv)),
        ("parquet", Some(run::ScenarioFormat::Parquet)),
    ];
    let mut rows: Vec<HostRow> = formats
        .iter()
        .map(|&(label, _)| HostRow {
            label,
            run_s: Vec::new(),
            total_s: Vec::new(),
            file_bytes: 0,
            peak_rss_mib: None,
        })
        .collect();
    // One warm-up pass, then the timed passes, each running every
    // configuration once: the rows interleave, so the drift of a shared
    // machine falls on all of them alike instead of on whichever row it
    // happened to meet. A row's peak memory is read after its first timed
    // run, in the first pass, so a peak that grows from row to row shows.
    for k in 0..=args.repeat {
        for (row, &(label, format)) in rows.iter_mut().zip(&formats) {
            let count = if k == 0 { n.min(1 << 16) } else { n };
            let t0 = std::time::Instant::now();
            let (run_s, steps) = match format {
                None => {
                    let r = run::run_in_memory_on(&study, count, precision, None, &engine)?;
                    (r.wall_s, r.scenario_steps)
                }
                Some(format) => {
                    let opts = RunOptions {
                        out_dir: tmp.path().join(label),
                        samples: Some(count),
                        precision,
                        backend,
                        format,
                        ..Default::default()
                    };
                    let (r, _) = chairsim::report::run_with_report(&study, &opts, &|_| {})?;
                    row.file_bytes = std::fs::metadata(&r.scenarios_csv).map_or(0, |m| m.len());
                    (r.wall_s, r.scenario_steps)
                }
            };
            if k > 0 {
                row.total_s.push(t0.elapsed().as_secs_f64());
                row.run_s.push(run_s);
                steps_per_run = steps;
            }
            if k == 1 {
                row.peak_rss_mib = peak_rss_mib();
            }
        }
    }
    let rate = |xs: &[f64]| median(xs).max(1e-12);
    let csv_rate = rows
        .iter()
        .find(|r| r.label == "csv")
        .map(|r| n as f64 / rate(&r.run_s));
    let mut out = std::io::stdout().lock();
    if args.json {
        let runs: Vec<Value> = rows
            .iter()
            .map(|r| {
                let per_s: Vec<f64> = r.run_s.iter().map(|w| n as f64 / w.max(1e-12)).collect();
                let steps: Vec<f64> = r
                    .run_s
                    .iter()
                    .map(|w| steps_per_run as f64 / w.max(1e-12))
                    .collect();
                let with_report: Vec<f64> =
                    r.total_s.iter().map(|w| n as f64 / w.max(1e-12)).collect();
                json!({
                    "format": r.label,
                    "run_wall_s": r.run_s,
                    "scenarios_per_s": spread(&per_s),
                    "scenario_steps_per_s": spread(&steps),
                    "with_report_wall_s": (r.label != "in memory").then_some(&r.total_s),
                    "with_report_scenarios_per_s": (r.label != "in memory").then(|| spread(&with_report)),
                    "file_bytes": r.file_bytes,
                    "peak_rss_mib": r.peak_rss_mib,
                    "speedup_vs_csv": csv_rate.map(|c| n as f64 / rate(&r.run_s) / c),
                })
            })
            .collect();
        let v = json!({
            "chairsim_version": env!("CARGO_PKG_VERSION"),
            "bench": "host_path",
            "study": format!("{} at 2 steps per scenario", study.name),
            "scenarios": n,
            "scenario_steps_per_run": steps_per_run,
            "repeat": args.repeat,
            "backend": engine.backend(),
            "adapter": engine.adapter().unwrap_or_else(|| cpu.clone()),
            "precision": precision.name(),
            "machine": { "cores": cores, "cpu": cpu },
            "runs": runs,
        });
        serde_json::to_writer_pretty(&mut out, &v)?;
        writeln!(out)?;
    } else {
        writeln!(
            out,
            "chairsim {} bench --host-path: {} at 2 steps per scenario ({n} scenarios, {steps_per_run} steps per run), {} {}, {} timed runs each, the formats interleaved",
            env!("CARGO_PKG_VERSION"),
            study.name,
            engine.backend(),
            precision.name(),
            args.repeat
        )?;
        writeln!(
            out,
            "machine: {}, {cores} cores",
            engine.adapter().unwrap_or_else(|| cpu.clone())
        )?;
        writeln!(
            out,
            "{:<10} {:>14} {:>16} {:>20} {:>10} {:>9} {:>13}",
            "format",
            "scenarios/s",
            "steps/s",
            "with report, scen/s",
            "file MB",
            "vs csv",
            "peak RSS MiB"
        )?;
        for r in &rows {
            let per_s = n as f64 / rate(&r.run_s);
            writeln!(
                out,
                "{:<10} {:>14.4e} {:>16.4e} {:>20} {:>10.1} {:>9} {:>13}",
                r.label,
                per_s,
                steps_per_run as f64 / rate(&r.run_s),
                if r.label == "in memory" {
                    "-".to_string()
                } else {
                    format!("{:.4e}", n as f64 / rate(&r.total_s))
                },
                r.file_bytes as f64 / 1e6,
                csv_rate.map_or("-".into(), |c| format!("{:.2}x", per_s / c)),
                r.peak_rss_mib.map_or("-".into(), |m| format!("{m:.0}")),
            )?;
        }
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}
