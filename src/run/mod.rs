//! The CPU engine: runs a validated [`Study`]'s scenarios in parallel and
//! writes `scenarios.csv` and `summary.json`.
//!
//! The one runner of every study: the scenarios come from a
//! [`PointSource`] ([`crate::run::source`]): a Monte Carlo point set, or a
//! ranking study's Saltelli or Morris design, which gives each index its
//! unit point and the lead columns of its row.
//!
//! Scenarios are processed in chunks of [`CHUNK`](crate::run::fold::CHUNK)
//! indices (a design's: of the whole base rows or trajectories that fit,
//! each replicate chunked on its own; [`Plan`]). Within a chunk, rayon simulates
//! the scenarios in parallel and collects them in index order; the chunk's
//! rows are then written and summarised in index order on the calling
//! thread. The summary is folded in two levels ([`crate::run::fold`]): chunk
//! summaries in chunk order into their block's
//! ([`BLOCK_CHUNKS`](crate::run::fold::BLOCK_CHUNKS) chunks), block summaries in
//! block order into the run's. The grouping depends only on the sample
//! count and [`Layout`], so both files are the same whatever the number of
//! threads, and a sharded run ([`RunOptions::shard`],
//! whole blocks) merged by [`crate::run::shard::merge_shards`] is the same as the
//! unsharded one, though floating-point moment merges do not associate.
//!
//! The rows go to a known-name partial file in the output directory and a
//! checkpoint follows about once a second ([`crate::run::checkpoint`]), so a
//! killed run can be resumed ([`RunOptions::resume`]). When the whole run
//! has succeeded the partial file is renamed to `scenarios.csv` beside an
//! atomically written `summary.json` ([`crate::run::output`]); an error removes
//! the partial files and the checkpoint, so it leaves nothing behind (and a
//! directory the run created is removed again if it is still empty).
//!
//! Scenarios whose value of a varied parameter was clamped into its valid
//! range ([`crate::study::Varied::clamp`]) are counted per parameter, in the
//! same index-ordered pass as the summary.

pub mod checkpoint;
pub mod fold;
pub mod outdir;
pub mod output;
pub mod parquet;
pub mod shard;
pub mod source;
pub mod text;

use std::fmt::Write as _;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde_json::{Value, json};

use crate::error::{Error, GpuError, Result};
use crate::gpu::Gpu;
use crate::models::{
    BatchReal, Crash, DeviceKernel, Model, ModelKernel, ModelKind, ModelTables, Ride, Simulated,
};
use crate::num::real::Real;
use crate::registry::{Kind, OutputKind, OutputSpec};
use crate::run::checkpoint::Partial;
use crate::run::fold::{BlockTotals, Fold, Layout, Row};
use crate::run::outdir::OutDir;
use crate::run::output::AtomicFile;
use crate::run::shard::{RunIdentity, Shard, ShardInfo, plan_range};
use crate::run::source::{DesignInfo, Plan, PointSource};
use crate::stats::{StudySummary, selected_summary};
use crate::study::{ClampMask, Study};

pub use crate::models::scenario_steps;

/// The engine's float type.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// The reference.
    #[default]
    F64,
    /// What the GPU kernel runs; here for comparison with it.
    F32,
}

impl Precision {
    pub fn name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }
}

impl std::str::FromStr for Precision {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "f64" => Ok(Precision::F64),
            "f32" => Ok(Precision::F32),
            _ => Err(format!(
                "unknown precision \"{s}\"; allowed \"f64\", \"f32\""
            )),
        }
    }
}

/// The per-scenario file a run writes beside summary.json.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ScenarioFormat {
    /// scenarios.csv: every reader opens it; resumable and shardable.
    #[default]
    Csv,
    /// scenarios.parquet ([`parquet`]): typed columns, units and the study
    /// in the metadata, about a quarter of the CSV's size.
    Parquet,
    /// No per-scenario file: summary.json (and the report's tables) only,
    /// for runs too large to keep row by row.
    None,
}

impl ScenarioFormat {
    pub fn name(self) -> &'static str {
        match self {
            ScenarioFormat::Csv => "csv",
            ScenarioFormat::Parquet => "parquet",
            ScenarioFormat::None => "none",
        }
    }

    /// The file's name in a results directory, if the format writes one.
    pub fn file_name(self) -> Option<&'static str> {
        match self {
            ScenarioFormat::Csv => Some("scenarios.csv"),
            ScenarioFormat::Parquet => Some(parquet::FILE),
            ScenarioFormat::None => None,
        }
    }
}

/// Which engine simulates the scenarios.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Backend {
    /// The GPU when the precision is f32 and a hardware adapter is found
    /// (a software one such as lavapipe is no faster than the CPU engine),
    /// else the CPU; a GPU that fails mid-run hands the run to the CPU.
    Auto,
    /// The multi-threaded CPU engine.
    #[default]
    Cpu,
    /// The WGSL engine on any adapter (f32 only); a GPU failure ends the run.
    Gpu,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Auto => "auto",
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
        }
    }
}

/// GPU scenarios per dispatch, in chunks of [`CHUNK`](crate::run::fold::CHUNK):
/// enough invocations to fill a large GPU. Summaries and rows are still
/// handled per chunk.
pub const GPU_CHUNKS: u64 = 16;

/// Whether `--backend auto` should rerun on the CPU after this error.
pub(crate) fn is_gpu_failure(e: &Error) -> bool {
    matches!(e, Error::Gpu(_))
}

/// The engine a run uses, chosen from [`Backend`] and the precision, and
/// why when `auto` did not pick the GPU.
pub struct Engine {
    /// The study's model's GPU kernel ([`Model::Kernel`]), for studies on
    /// the GPU.
    pub kernel: Option<ModelKernel>,
    pub note: Option<String>,
    /// CPU crash scenarios one at a time (`model::simulate`) instead of in
    /// lanes (`model::simulate_batch`): the baseline `chairsim bench`
    /// measures the batch step against. Same outcomes, bit for bit.
    pub one_at_a_time: bool,
}

/// The device kernels a batch may use; all `None`: the CPU engine.
#[derive(Clone, Copy, Default)]
pub(crate) struct Kernels<'a> {
    pub kernel: Option<&'a ModelKernel>,
    /// [`Engine::one_at_a_time`].
    pub one_at_a_time: bool,
}

impl Kernels<'_> {
    /// Scenarios per device batch for `model`, if it runs on the device.
    fn batch_size(&self, model: ModelKind) -> Option<usize> {
        self.kernel
            .filter(|k| k.kind() == model)
            .map(ModelKernel::batch_size)
    }
}

impl Engine {
    /// The CPU engine.
    pub fn cpu() -> Self {
        Engine {
            kernel: None,
            note: None,
            one_at_a_time: false,
        }
    }

    /// The CPU engine running crash scenarios one at a time, without the
    /// batch step ([`Engine::one_at_a_time`]).
    pub fn cpu_one_at_a_time() -> Self {
        Engine {
            one_at_a_time: true,
            ..Engine::cpu()
        }
    }

    /// The kernels, for the f32 path.
    pub(crate) fn kernels(&self) -> Kernels<'_> {
        Kernels {
            kernel: self.kernel.as_ref(),
            one_at_a_time: self.one_at_a_time,
        }
    }

    /// What an f64 run uses: no device kernels, the CPU engine's mode.
    pub(crate) fn cpu_kernels(&self) -> Kernels<'_> {
        Kernels {
            one_at_a_time: self.one_at_a_time,
            ..Kernels::default()
        }
    }

    /// Whether a device runs the scenarios.
    pub fn is_gpu(&self) -> bool {
        self.kernel.is_some()
    }

    /// Picks and, for the GPU, starts the engine (adapter, device, compiled
    /// kernel) for the crash model.
    pub fn select(backend: Backend, precision: Precision) -> Result<Self> {
        Self::for_model::<Crash>(backend, precision)
    }

    /// [`Engine::select`] for a study's model: that model's kernel
    /// ([`Model::Kernel`]), chosen by the same rules.
    pub fn for_study(study: &Study, backend: Backend, precision: Precision) -> Result<Self> {
        match study.model {
            ModelKind::Crash => Self::for_model::<Crash>(backend, precision),
            ModelKind::Ride => Self::for_model::<Ride>(backend, precision),
        }
    }

    /// [`Engine::select`] for the model `M`.
    fn for_model<M: Model>(backend: Backend, precision: Precision) -> Result<Self> {
        Self::start(backend, precision, |gpu| {
            Ok(Engine {
                kernel: Some(M::tag_kernel(M::Kernel::start(gpu)?)),
                ..Engine::cpu()
            })
        })
    }

    /// The rules of [`Engine::select`], with `build` compiling the model's
    /// kernel on the adapter.
    fn start(
        backend: Backend,
        precision: Precision,
        build: impl Fn(&Gpu) -> std::result::Result<Engine, GpuError>,
    ) -> Result<Self> {
        match backend {
            Backend::Cpu => Ok(Engine::cpu()),
            Backend::Gpu if precision != Precision::F32 => Err(Error::input(
                "command line",
                "--backend",
                "the GPU engine computes in f32: add --precision f32 (or use --backend cpu)",
            )),
            Backend::Gpu => Ok(build(&Gpu::new()?)?),
            Backend::Auto if precision != Precision::F32 => Ok(Engine::cpu()),
            Backend::Auto => {
                let note = |m: String| Engine {
                    note: Some(m),
                    ..Engine::cpu()
                };
                match Gpu::new() {
                    Ok(g) if g.info.software => Ok(note(format!(
                        "software adapter `{}` not used: the CPU engine is faster",
                        g.info.name
                    ))),
                    Ok(g) => Ok(build(&g).unwrap_or_else(|e| note(format!("GPU not used: {e}")))),
                    Err(e) => Ok(note(format!("GPU not used: {e}"))),
                }
            }
        }
    }

    /// The CPU engine, after the GPU failed with `e` under `--backend auto`.
    pub fn cpu_after(e: &Error) -> Self {
        Engine {
            note: Some(format!("fell back to the CPU: {e}: {}", source_text(e))),
            ..Engine::cpu()
        }
    }

    /// "gpu" or "cpu".
    pub fn backend(&self) -> &'static str {
        if self.is_gpu() { "gpu" } else { "cpu" }
    }

    /// The GPU adapter's name.
    pub fn adapter(&self) -> Option<String> {
        self.kernel.as_ref().map(|k| k.gpu().info.name.clone())
    }

    /// The engine's GPU kernel, when it has one.
    pub fn kernel(&self) -> Option<&ModelKernel> {
        self.kernel.as_ref()
    }

    /// Times the kernel's compute passes with timestamp queries
    /// ([`ModelKernel::with_pass_timing`]), for [`MemoryRun::gpu_pass_s`].
    pub fn with_pass_timing(mut self) -> Self {
        self.kernel = self.kernel.map(ModelKernel::with_pass_timing);
        self
    }
}

/// How to run a study.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Where `scenarios.csv` and `summary.json` go; created if needed.
    pub out_dir: PathBuf,
    /// Overrides the study's sample count.
    pub samples: Option<u64>,
    /// Overrides the study's seed.
    pub seed: Option<u64>,
    pub precision: Precision,
    /// Worker threads; `None`: one per available core.
    pub threads: Option<usize>,
    pub backend: Backend,
    /// Run only this slice of the study (whole blocks, [`plan_range`]);
    /// the directory then also gets the shard sidecar that
    /// [`crate::run::shard::merge_shards`] folds.
    pub shard: Option<Shard>,
    /// Continue from the checkpoint an interrupted run of the same study
    /// and options left in `out_dir` ([`crate::run::checkpoint`]). Without it a
    /// leftover checkpoint is overwritten: the run starts from scratch.
    pub resume: bool,
    /// Chunk and block sizes. The summary depends on them, so leave the
    /// default ([`CHUNK`](crate::run::fold::CHUNK),
    /// [`BLOCK_CHUNKS`](crate::run::fold::BLOCK_CHUNKS)) except in tests that
    /// need many blocks from few scenarios; shards and checkpoints record
    /// them.
    pub layout: Layout,
    /// Least time between two checkpoints (one is written after a chunk
    /// once this much time has passed since the last); default 1 s.
    pub checkpoint_every: Duration,
    /// The per-scenario file. Only CSV can be resumed or sharded, and a
    /// ranking design's rows are always CSV (its ranking reads them back).
    pub format: ScenarioFormat,
    /// A counter the workers add each scenario to as they finish
    /// simulating it (on the GPU engine, each batch), before its chunk is
    /// written: for a progress display that moves within a chunk (a run of
    /// fewer than 4096 scenarios has one). `progress` stays the count of
    /// scenarios written.
    pub activity: Option<std::sync::Arc<AtomicU64>>,
    /// Set from another thread to stop the run (Ctrl-C in the Python
    /// package): the workers skip the scenarios they have not started and
    /// the run returns [`Error::Interrupted`]; as after any error, nothing
    /// is put in place and the partial files are removed.
    pub cancel: Option<std::sync::Arc<AtomicBool>>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            out_dir: PathBuf::new(),
            samples: None,
            seed: None,
            precision: Precision::default(),
            threads: None,
            backend: Backend::default(),
            shard: None,
            resume: false,
            layout: Layout::default(),
            checkpoint_every: Duration::from_secs(1),
            format: ScenarioFormat::Csv,
            activity: None,
            cancel: None,
        }
    }
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub samples: u64,
    pub seed: u64,
    /// Worker threads used.
    pub threads: usize,
    /// Wall time of the simulation and file writing, s.
    pub wall_s: f64,
    /// Integration steps over all scenarios (settling included).
    pub scenario_steps: u64,
    pub summary: StudySummary,
    /// Per varied parameter (in `study.varied` order): the scenarios whose
    /// value was clamped into the valid range.
    pub clamped: Vec<u64>,
    /// The engine that ran it: "cpu" or "gpu".
    pub backend: &'static str,
    /// The GPU adapter's name.
    pub adapter: Option<String>,
    /// Why `--backend auto` did not use, or stopped using, the GPU.
    pub backend_note: Option<String>,
    /// The contents of summary.json.
    pub summary_json: Value,
    /// The per-scenario file (scenarios.csv, or scenarios.parquet with
    /// [`ScenarioFormat::Parquet`]; the name a CSV would have had with
    /// [`ScenarioFormat::None`], which writes none).
    pub scenarios_csv: PathBuf,
    /// Its format.
    pub format: ScenarioFormat,
    pub summary_path: PathBuf,
    /// The scenario indices this run simulated: all of them, or a shard's.
    pub scenarios: Range<u64>,
    /// A shard run's slice and its sidecar (`shard.jsonl`).
    pub shard: Option<ShardInfo>,
    /// Where a `--resume` run took over from an interrupted one.
    pub resumed_at: Option<u64>,
    /// A ranking study's design (summary.json's `ranking`).
    pub design: Option<DesignInfo>,
}

/// What an in-memory run (no files; for `bench`) did.
#[derive(Clone, Debug)]
pub struct MemoryRun {
    pub samples: u64,
    /// "cpu" or "gpu".
    pub backend: &'static str,
    pub threads: usize,
    pub wall_s: f64,
    /// Device time of the GPU compute passes within `wall_s`, from
    /// timestamp queries (an engine [`Engine::with_pass_timing`] on a device
    /// that has them); `None` on the CPU engine or without them.
    pub gpu_pass_s: Option<f64>,
    /// On the GPU engine, why `gpu_pass_s` is `None`.
    pub gpu_pass_note: Option<String>,
    pub scenario_steps: u64,
    pub summary: StudySummary,
    /// As [`RunResult::clamped`].
    pub clamped: Vec<u64>,
}

/// Per-task scratch of a unit-point callback: `u`, one coordinate per
/// varied parameter, and `ab`, room for a Saltelli base row (2k).
pub(crate) struct PointScratch {
    pub u: Vec<f64>,
    pub ab: Vec<f64>,
}

/// A study's tables in the engine's float type, cast once per run.
pub(crate) struct RunTables<T>(ModelTables<T>);

impl<T: Real> RunTables<T> {
    pub(crate) fn of(study: &Study) -> Self {
        RunTables(study.tables.cast())
    }
}

/// A parameter struct's fields' values of the varied parameters.
fn varied_inputs(study: &Study, fields: &[f64]) -> Vec<f64> {
    study.varied.iter().map(|v| fields[v.field]).collect()
}

/// Simulates the `count` scenarios whose unit points `point(j, scratch)`
/// puts in `scratch.u`, in parallel, returned in `j` order: on the CPU, or
/// with the study's model's kernel in `gpu` (`T = f32`) sampled on the CPU
/// and integrated on the device. What both the Monte Carlo runs and the
/// ranking designs run. The study's model is dispatched here, once
/// ([`simulate_model`]).
pub(crate) fn simulate_points<T: BatchReal>(
    study: &Study,
    tables: &RunTables<T>,
    pool: &rayon::ThreadPool,
    gpu: Kernels<'_>,
    count: usize,
    point: &(dyn Fn(usize, &mut PointScratch) + Sync),
    watch: Watch<'_>,
) -> Result<Vec<Row>> {
    match study.model {
        ModelKind::Crash => {
            simulate_model::<Crash, T>(study, tables, pool, gpu, count, point, watch)
        }
        ModelKind::Ride => simulate_model::<Ride, T>(study, tables, pool, gpu, count, point, watch),
    }
}

/// What the workers of [`simulate_points`] report to and ask of the run:
/// `simulated` counts the scenarios each task finished; `halted` says the
/// run was cancelled ([`RunOptions::cancel`]), after which the remaining
/// tasks skip their scenarios and the call returns [`Error::Interrupted`].
#[derive(Clone, Copy)]
pub(crate) struct Watch<'a> {
    pub simulated: &'a (dyn Fn(usize) + Sync),
    pub halted: &'a (dyn Fn() -> bool + Sync),
}

/// [`simulate_points`] for the study's model `M`. On the CPU, tasks of
/// [`cpu_task_len`] scenarios, each sampled and then simulated together
/// ([`Model::simulate_batch`]; for the bench's baseline, or
/// [`Engine::one_at_a_time`], one by one with [`Model::simulate`]); on the
/// device, every scenario sampled in parallel and the whole set handed to
/// the kernel.
fn simulate_model<M: Model, T: BatchReal>(
    study: &Study,
    tables: &RunTables<T>,
    pool: &rayon::ThreadPool,
    gpu: Kernels<'_>,
    count: usize,
    point: &(dyn Fn(usize, &mut PointScratch) + Sync),
    watch: Watch<'_>,
) -> Result<Vec<Row>> {
    let k = study.dims();
    let scratch = || PointScratch {
        u: vec![0.0; k],
        ab: vec![0.0; 2 * k],
    };
    let sample = |s: &mut PointScratch, j: usize| {
        point(j, s);
        study.scenario_at::<M>(&s.u)
    };
    let row = |((params, clamped), sim): ((M::Params<f64>, ClampMask), Simulated)| Row {
        inputs: varied_inputs(study, M::fields(&params)),
        clamped,
        steps: sim.steps,
        outputs: sim.outputs,
    };
    let rows = match gpu.kernel.and_then(M::kernel) {
        Some(kernel) => {
            let sampled: Vec<(M::Params<f64>, ClampMask)> = pool.install(|| {
                (0..count)
                    .into_par_iter()
                    .map_init(scratch, sample)
                    .collect()
            });
            let params: Vec<M::Params<f64>> = sampled.iter().map(|(p, _)| *p).collect();
            if (watch.halted)() {
                return Err(Error::Interrupted);
            }
            let sims = kernel.simulate(&params, study.tables::<M>())?;
            (watch.simulated)(count);
            sampled.into_iter().zip(sims).map(row).collect()
        }
        None => {
            let tables = M::tables(&tables.0);
            let per_task = cpu_task_len(M::CPU_TASK, count, pool.current_num_threads());
            pool.install(|| {
                (0..count.div_ceil(per_task))
                    .into_par_iter()
                    .map_init(scratch, |s, task| {
                        if (watch.halted)() {
                            return Vec::new();
                        }
                        let range = task * per_task..((task + 1) * per_task).min(count);
                        let sampled: Vec<(M::Params<f64>, ClampMask)> =
                            range.map(|j| sample(s, j)).collect();
                        let params: Vec<M::Params<f64>> = sampled.iter().map(|(p, _)| *p).collect();
                        let sims = if gpu.one_at_a_time {
                            params.iter().map(|p| M::simulate::<T>(p, tables)).collect()
                        } else {
                            M::simulate_batch::<T>(&params, tables)
                        };
                        (watch.simulated)(sims.len());
                        sampled.into_iter().zip(sims).map(row).collect::<Vec<Row>>()
                    })
                    .flatten_iter()
                    .collect()
            })
        }
    };
    if (watch.halted)() {
        // Some tasks skipped their scenarios: the rows are not the batch.
        return Err(Error::Interrupted);
    }
    Ok(rows)
}

/// The most by which [`cpu_task_len`] multiplies a model's
/// [`Model::CPU_TASK`].
pub const CPU_TASK_GROWTH: usize = 8;

/// Scenarios per CPU task: `min_task` (the model's [`Model::CPU_TASK`])
/// times up to [`CPU_TASK_GROWTH`], as far as the run still gives each
/// thread four tasks to balance. In a task of the crash model the batch
/// step's lanes are idle only in its last round, while the longest runs
/// finish: about a tenth of the lane-steps at 32 scenarios a task on the
/// reference study, under 2 % at 256 (docs/performance.md). Outputs do not
/// depend on it: a scenario's sample and outcome are its own.
pub fn cpu_task_len(min_task: usize, count: usize, threads: usize) -> usize {
    let min_task = min_task.max(1);
    let growth = count / (min_task * 4 * threads.max(1));
    min_task * growth.clamp(1, CPU_TASK_GROWTH)
}

fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        b = b.num_threads(n.max(1));
    }
    Ok(b.build()?)
}

/// What [`execute`] hands its sink after each chunk: the chunk's first
/// index and rows (in index order), their encoding ([`ChunkEncoder`]), the
/// block the chunk completed, if any, and the fold so far.
type ChunkSink<'a> =
    dyn FnMut(u64, &[Row], Encoded, Option<&BlockTotals>, &Fold) -> Result<()> + 'a;

/// A chunk's rows as its run writes them, made on a worker thread
/// ([`ChunkEncoder`]).
pub(crate) enum Encoded {
    /// scenarios.csv's lines.
    Csv(Vec<u8>),
    /// scenarios.parquet's record batch.
    Columns(arrow_array::RecordBatch),
    /// Nothing to write.
    Nothing,
}

/// How [`execute`] encodes a chunk's rows (from index `first`) for its
/// sink, on the worker threads.
pub(crate) type ChunkEncoder<'a> = dyn Fn(u64, &[Row]) -> Encoded + Sync + 'a;

/// Chunks per batch on the CPU engine: enough that the per-chunk summary
/// and encoding spread over the workers, few enough that a batch's rows
/// stay small (8 × 4096 rows, a few MB).
const CPU_BATCH_CHUNKS: u64 = 8;

/// Simulates the scenarios `range` of `source` chunk by chunk (the chunks
/// of `plan`; the range starts on a chunk boundary), folding each chunk
/// into `fold` and handing it to `sink`, in index order; `progress` gets
/// the scenarios folded and `activity`, if any, each task's scenarios as a
/// worker finishes them. The caller closes the last, ragged block. With
/// `gpu` (and `T = f32`) the parameters are sampled on the CPU and
/// simulated on the device, up to [`GPU_CHUNKS`] chunks per batch; the
/// chunks and what is done with them are the same. Either way the next
/// batch is simulated while the last one is folded and written.
#[allow(clippy::too_many_arguments)]
fn execute<T: BatchReal>(
    study: &Study,
    source: &PointSource,
    plan: &Plan,
    range: Range<u64>,
    chunk_size: u64,
    pool: &rayon::ThreadPool,
    gpu: Kernels<'_>,
    fold: &mut Fold,
    progress: &dyn Fn(u64),
    activity: Option<&AtomicU64>,
    cancel: Option<&AtomicBool>,
    encode: &ChunkEncoder<'_>,
    sink: &mut ChunkSink<'_>,
) -> Result<()> {
    let tables = RunTables::<T>::of(study);
    // The workers count what they finish (a batch of long scenarios can
    // take minutes before its first chunk is written).
    let simulated = |k: usize| {
        if let Some(a) = activity {
            a.fetch_add(k as u64, Ordering::Relaxed);
        }
    };
    let halted = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let span = match gpu.batch_size(study.model) {
        Some(b) => (b as u64 / chunk_size).clamp(1, GPU_CHUNKS),
        None => CPU_BATCH_CHUNKS,
    };
    let batch_end = |start: u64| {
        plan.chunk_start(plan.chunk_of(start).saturating_add(span))
            .min(range.end)
    };
    let batch = |start: u64, end: u64| -> Result<Vec<Row>> {
        let point = |j: usize, s: &mut PointScratch| {
            source.point(start + j as u64, &mut s.u, &mut s.ab);
        };
        simulate_points(
            study,
            &tables,
            pool,
            gpu,
            (end - start) as usize,
            &point,
            Watch {
                simulated: &simulated,
                halted: &halted,
            },
        )
    };
    // Each chunk's totals and encoding are its own (the fold merges them in
    // index order), so the workers make them; only the merge and the sink
    // are serial.
    let mut absorb = |start: u64, rows: &[Row]| -> Result<()> {
        let end = start + rows.len() as u64;
        let mut chunks = Vec::new();
        let mut first = start;
        while first < end {
            let last = plan.chunk_end(first).min(end);
            chunks.push(first..last);
            first = last;
        }
        let rows_of = |c: &Range<u64>| &rows[(c.start - start) as usize..(c.end - start) as usize];
        let prepared: Vec<(BlockTotals, Encoded)> = pool.install(|| {
            chunks
                .par_iter()
                .map(|c| {
                    (
                        BlockTotals::of_rows(study, rows_of(c)),
                        encode(c.start, rows_of(c)),
                    )
                })
                .collect()
        });
        for (c, (totals, encoded)) in chunks.iter().zip(prepared) {
            if halted() {
                return Err(Error::Interrupted);
            }
            let closed = fold.absorb(&totals);
            sink(c.start, rows_of(c), encoded, closed.as_ref(), fold)?;
            progress(fold.done());
        }
        Ok(())
    };
    // Two batches are in flight: while one is sampled and integrated (on
    // a scoped thread: on the device, or on the CPU workers), the rows of
    // the one before are summarised and written here, so the serial
    // writing overlaps the next batch's work instead of idling the
    // workers. The rows and their order are those of a sequential loop.
    std::thread::scope(|scope| {
        let launch = |start: u64| {
            let end = batch_end(start);
            (start, scope.spawn(move || batch(start, end)))
        };
        let mut in_flight = (range.start < range.end).then(|| launch(range.start));
        while let Some((start, handle)) = in_flight.take() {
            let rows = handle
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))?;
            let end = start + rows.len() as u64;
            if end < range.end {
                in_flight = Some(launch(end));
            }
            absorb(start, &rows)?;
        }
        Ok(())
    })
}

/// Runs the study in memory (nothing written) on the CPU: for benchmarks.
pub fn run_in_memory(
    study: &Study,
    samples: u64,
    precision: Precision,
    threads: Option<usize>,
) -> Result<MemoryRun> {
    run_in_memory_on(study, samples, precision, threads, &Engine::cpu())
}

/// [`run_in_memory`] on a chosen engine (started beforehand, so that the
/// timing leaves out adapter start-up and shader compilation). The GPU
/// engine requires `Precision::F32`.
pub fn run_in_memory_on(
    study: &Study,
    samples: u64,
    precision: Precision,
    threads: Option<usize>,
    engine: &Engine,
) -> Result<MemoryRun> {
    let pool = thread_pool(threads)?;
    let points = PointSource::Plain(
        study
            .point_set_for(samples, study.seed)
            .map_err(|e| Error::input("command line", "--scenarios", e.to_string()))?,
    );
    let t0 = Instant::now();
    let mut sink = |_: u64, rows: &[Row], _: Encoded, _: Option<&BlockTotals>, _: &Fold| {
        std::hint::black_box(rows);
        Ok(())
    };
    if let Some(k) = engine.kernel() {
        // Drops what earlier runs left on the pass clock.
        let _ = k.take_gpu_pass_s();
    }
    let gpu = engine.kernels();
    let layout = Layout::default();
    let mut fold = Fold::new(study, layout);
    let range = 0..samples;
    let plan = points.plan(layout);
    match precision {
        Precision::F64 if engine.is_gpu() => {
            return Err(Error::input(
                "command line",
                "--precision",
                "the GPU engine computes in f32",
            ));
        }
        Precision::F64 => execute::<f64>(
            study,
            &points,
            &plan,
            range,
            layout.chunk,
            &pool,
            engine.cpu_kernels(),
            &mut fold,
            &|_| {},
            None,
            None,
            &|_, _| Encoded::Nothing,
            &mut sink,
        )?,
        Precision::F32 => execute::<f32>(
            study,
            &points,
            &plan,
            range,
            layout.chunk,
            &pool,
            gpu,
            &mut fold,
            &|_| {},
            None,
            None,
            &|_, _| Encoded::Nothing,
            &mut sink,
        )?,
    };
    fold.close();
    let totals = fold.total;
    let wall_s = t0.elapsed().as_secs_f64();
    let (gpu_pass_s, gpu_pass_note) = match engine.kernel().map(ModelKernel::take_gpu_pass_s) {
        None => (None, None),
        Some(Ok(s)) => (Some(s), None),
        Some(Err(why)) => (None, Some(why)),
    };
    Ok(MemoryRun {
        samples,
        backend: engine.backend(),
        threads: pool.current_num_threads(),
        wall_s,
        gpu_pass_s,
        gpu_pass_note,
        scenario_steps: totals.steps,
        summary: totals.summary,
        clamped: totals.clamped,
    })
}

/// Runs a study: writes `scenarios.csv` and `summary.json` into
/// `opts.out_dir`, which this process holds for the run and which gets
/// them as one set ([`crate::run::outdir`]). `progress` is called on the
/// calling thread with the number of scenarios done (written and
/// checkpointed) after each chunk; [`RunOptions::activity`] counts them
/// sooner, as they are simulated.
pub fn run_study(study: &Study, opts: &RunOptions, progress: &dyn Fn(u64)) -> Result<RunResult> {
    let engine = Engine::for_study(study, opts.backend, opts.precision)?;
    run_study_on(study, opts, &engine, progress)
}

/// [`run_study`] on an engine already started (`opts.backend` only decides
/// the fallback: under [`Backend::Auto`] a GPU failure reruns the study on
/// the CPU, from scratch, noted in [`RunResult::backend_note`]).
pub fn run_study_on(
    study: &Study,
    opts: &RunOptions,
    engine: &Engine,
    progress: &dyn Fn(u64),
) -> Result<RunResult> {
    let out = OutDir::acquire(&opts.out_dir)?;
    let result = run_study_staged(study, opts, engine, progress, &out)?;
    out.commit()?;
    Ok(result)
}

/// [`run_study_on`] into a results directory already held, `out` (for
/// `opts.out_dir`): the files go to its staging directory, to be put in
/// place by [`OutDir::commit`] with whatever the caller adds (a report).
pub fn run_study_staged(
    study: &Study,
    opts: &RunOptions,
    engine: &Engine,
    progress: &dyn Fn(u64),
    out: &OutDir,
) -> Result<RunResult> {
    run_with_hooks(study, opts, engine, progress, &mut NoHooks, out.staging())
}

/// What a caller adds to a run of the one runner: a ranking study's
/// stopping rule and its ranking written beside the files
/// ([`crate::ranking`]). Every method has a default that does nothing.
pub(crate) trait RunHooks {
    /// The run starts (again, after a GPU failure under `auto`).
    fn start(&mut self) {}
    /// Each chunk's rows, in index order, after they are written.
    fn rows(&mut self, _source: &PointSource, _first: u64, _rows: &[Row]) {}
    /// The end of each stage of a staged source ([`PointSource::is_staged`]),
    /// at index `end`: whether the run stops there.
    fn stop(&mut self, _end: u64) -> Result<bool> {
        Ok(false)
    }
    /// Before the files are put in place (an unsharded run): `csv` is the
    /// complete partial scenario file, `summary` the summary.json to be
    /// written, which this may amend (or the file, in place); returns files
    /// to put in place after them.
    fn finish(
        &mut self,
        _source: &PointSource,
        _csv: &Path,
        _summary: &mut Value,
        _result: &RunResult,
    ) -> Result<Vec<AtomicFile>> {
        Ok(Vec::new())
    }
}

/// No additions: an ordinary run.
pub(crate) struct NoHooks;
impl RunHooks for NoHooks {}

/// [`run_study_on`] with `hooks`.
pub(crate) fn run_with_hooks(
    study: &Study,
    opts: &RunOptions,
    engine: &Engine,
    progress: &dyn Fn(u64),
    hooks: &mut dyn RunHooks,
    stage: &Path,
) -> Result<RunResult> {
    match run_into(study, opts, engine, progress, hooks, stage) {
        Err(e) if opts.backend == Backend::Auto && is_gpu_failure(&e) => {
            let fresh = RunOptions {
                resume: false,
                ..opts.clone()
            };
            run_into(
                study,
                &fresh,
                &Engine::cpu_after(&e),
                progress,
                hooks,
                stage,
            )
        }
        r => r,
    }
}

/// The message of an error's source, if any.
fn source_text(e: &Error) -> String {
    std::error::Error::source(e).map_or_else(String::new, |s| s.to_string())
}

/// The outputs `scenarios.csv` holds, in the model's registry order: the
/// study's `outputs`, and for a ranking study the ranked outputs and
/// `status` if it left them out (the analysis needs them).
pub fn written_outputs(study: &Study) -> Vec<usize> {
    let mut out = study.outputs.clone();
    if study.is_ranking() {
        let status = study
            .output_specs()
            .iter()
            .position(|o| o.name == "status")
            .expect("every output registry has a status");
        for &o in study.rank_outputs.iter().chain([&status]) {
            if !out.contains(&o) {
                out.push(o);
            }
        }
    }
    out
}

/// The source and the scenario range a run of `study` with `opts` covers
/// (the whole study, or a shard's blocks).
pub fn planned(study: &Study, opts: &RunOptions) -> Result<(PointSource, Plan, Range<u64>)> {
    let samples = opts.samples.unwrap_or(study.samples);
    let seed = opts.seed.unwrap_or(study.seed);
    if samples == 0 || samples > crate::limits::MAX_SAMPLES {
        return Err(Error::input(
            "command line",
            "--samples",
            format!(
                "must be from 1 to {} (2^40), got {samples}",
                crate::limits::MAX_SAMPLES
            ),
        ));
    }
    opts.layout.check()?;
    let source = PointSource::new(study, samples, seed)?;
    if source.is_staged() && (opts.shard.is_some() || opts.resume) {
        return Err(Error::input(
            "command line",
            if opts.resume { "--resume" } else { "--shard" },
            "the study has target_ci: it doubles N until its intervals are narrow enough, so its scenarios are not known in advance and the run cannot be sharded or resumed; drop target_ci (a fixed `samples`) to shard or resume it",
        ));
    }
    let plan = source.plan(opts.layout);
    let range = plan_range(&plan, opts.layout, opts.shard)?;
    Ok((source, plan, range))
}

/// A run into `opts.out_dir`: the rows go to the known-name partial CSV,
/// a checkpoint follows every `opts.checkpoint_every` ([`Partial`]), and
/// at the end the partial files are renamed into `stage` (the results
/// directory's staging directory) beside summary.json. An error removes
/// the partial files and the checkpoint again (a kill leaves them, for
/// `--resume`).
fn run_into(
    study: &Study,
    opts: &RunOptions,
    engine: &Engine,
    progress: &dyn Fn(u64),
    hooks: &mut dyn RunHooks,
    stage: &Path,
) -> Result<RunResult> {
    hooks.start();
    let out = &opts.out_dir;
    let seed = opts.seed.unwrap_or(study.seed);
    let (source, plan, range) = planned(study, opts)?;
    let format = opts.format;
    if format != ScenarioFormat::Csv {
        let refuse = |why: &str| {
            Err(Error::input(
                "command line",
                "--format",
                format!("`{}` {why}; use --format csv", format.name()),
            ))
        };
        if !matches!(source, PointSource::Plain(_) | PointSource::Given(_)) {
            return refuse(
                "is for Monte Carlo studies: a ranking design's rows are written as CSV, which its ranking reads back",
            );
        }
        if opts.shard.is_some() {
            return refuse("cannot be sharded (merge joins CSV shards)");
        }
        if opts.resume {
            return refuse("cannot be resumed (only a CSV run is checkpointed)");
        }
    }
    let samples = plan.total();
    let layout = opts.layout;
    let pool = thread_pool(opts.threads)?;
    let threads = pool.current_num_threads();
    let outputs = written_outputs(study);
    let identity = RunIdentity::new(
        study,
        &outputs,
        samples,
        seed,
        opts.precision.name(),
        engine.backend(),
        layout,
        &plan,
        opts.shard,
    );
    let csv_path = out.join(format.file_name().unwrap_or("scenarios.csv"));
    let summary_path = out.join("summary.json");
    let shard = opts.shard.map(|sh| ShardInfo {
        shard: sh,
        blocks: plan.block_of(range.start)..plan.block_of(range.end - 1) + 1,
        sidecar: out.join(crate::run::shard::SIDECAR),
    });

    let f32_out = opts.precision == Precision::F32;
    let started = Instant::now();
    let (mut partial, mut fold, next) = if format != ScenarioFormat::Csv {
        (None, Fold::new(study, layout), range.start)
    } else if opts.resume {
        let (p, f, n) =
            Partial::resume(out, &identity, &range, &plan, study, opts.checkpoint_every)?;
        (Some(p), f, n)
    } else {
        let meta = shard
            .as_ref()
            .map(|s| crate::run::shard::meta_line(&identity, s, &range));
        let fold = Fold::new(study, layout);
        let p = Partial::start(
            out,
            &identity,
            &range,
            &csv_header(study, &source),
            meta.as_deref(),
            &fold,
            opts.checkpoint_every,
        )?;
        (Some(p), fold, range.start)
    };
    // The Parquet columns, built once for the file and every batch.
    let schema = (format == ScenarioFormat::Parquet).then(|| {
        let about = study_json(study, samples, seed, opts.precision);
        parquet::schema(study, &outputs, f32_out, &about)
    });
    let mut columns = match &schema {
        Some(schema) => Some(parquet::ParquetRows::create(
            &stage.join(parquet::FILE),
            schema,
        )?),
        None => None,
    };
    let discard = |partial: Option<Partial>| {
        if let Some(p) = partial {
            p.discard();
        }
    };
    let resumed_at = opts.resume.then_some(next);
    // Each written output with the event that defines it, found once.
    let written: Vec<(usize, Option<usize>)> = outputs
        .iter()
        .map(|&o| (o, OutputSpec::event_index(study.output_specs(), o)))
        .collect();
    let body = (|| -> Result<(RunResult, Vec<AtomicFile>)> {
        let hooks = std::cell::RefCell::new(&mut *hooks);
        let encode = |first: u64, rows: &[Row]| match format {
            ScenarioFormat::Csv => {
                let mut text = String::with_capacity(rows.len() * 512);
                for (k, row) in rows.iter().enumerate() {
                    csv_row(
                        &mut text,
                        &source,
                        first + k as u64,
                        study,
                        &written,
                        row,
                        f32_out,
                    );
                }
                Encoded::Csv(text.into_bytes())
            }
            ScenarioFormat::Parquet => Encoded::Columns(parquet::batch(
                schema.as_ref().expect("a Parquet run's schema"),
                study,
                &outputs,
                first,
                rows,
                f32_out,
            )),
            ScenarioFormat::None => Encoded::Nothing,
        };
        let mut sink = |first: u64,
                        rows: &[Row],
                        encoded: Encoded,
                        closed: Option<&BlockTotals>,
                        fold: &Fold| {
            let end = first + rows.len() as u64;
            match (encoded, &mut partial, &mut columns) {
                (Encoded::Csv(text), Some(partial), _) => {
                    partial.write_rows(&text)?;
                    if let (Some(b), Some(_)) = (closed, &shard) {
                        // The block that ended with this chunk.
                        partial.write_block(plan.block_of(end - 1), b)?;
                    }
                    if partial.due() {
                        partial.checkpoint(fold, end)?;
                    }
                }
                (Encoded::Columns(batch), _, Some(columns)) => columns.write(&batch)?,
                _ => {}
            }
            hooks.borrow_mut().rows(&source, first, rows);
            Ok(())
        };
        let gpu = engine.kernels();
        // The stages of a staged source (target_ci), else one: the runner
        // goes over each stage's new indices, then asks whether to stop.
        let mut end = range.end;
        let mut from = next;
        let stages: Vec<u64> = if source.is_staged() {
            plan.stage_ends().to_vec()
        } else {
            vec![range.end]
        };
        for stage_end in stages {
            if stage_end <= from {
                continue;
            }
            let rest = from..stage_end.min(range.end);
            match opts.precision {
                Precision::F64 => execute::<f64>(
                    study,
                    &source,
                    &plan,
                    rest.clone(),
                    layout.chunk,
                    &pool,
                    engine.cpu_kernels(),
                    &mut fold,
                    progress,
                    opts.activity.as_deref(),
                    opts.cancel.as_deref(),
                    &encode,
                    &mut sink,
                )?,
                Precision::F32 => execute::<f32>(
                    study,
                    &source,
                    &plan,
                    rest.clone(),
                    layout.chunk,
                    &pool,
                    gpu,
                    &mut fold,
                    progress,
                    opts.activity.as_deref(),
                    opts.cancel.as_deref(),
                    &encode,
                    &mut sink,
                )?,
            };
            from = rest.end;
            if source.is_staged() && (hooks.borrow_mut().stop(from)? || from >= range.end) {
                end = from;
                break;
            }
        }
        let ran = range.start..end;
        if let (Some(b), Some(partial)) = (fold.close(), &mut partial)
            && shard.is_some()
        {
            partial.write_block(plan.block_of(end - 1), &b)?;
        }
        let wall_s = match &mut partial {
            Some(partial) => {
                partial.sync()?;
                partial.wall_s()
            }
            None => started.elapsed().as_secs_f64(),
        };
        let totals = std::mem::replace(&mut fold.total, BlockTotals::empty(study));
        let samples = if source.is_staged() { end } else { samples };
        let mut result = RunResult {
            samples,
            seed,
            threads,
            wall_s,
            scenario_steps: totals.steps,
            summary: totals.summary,
            clamped: totals.clamped,
            backend: engine.backend(),
            adapter: engine.adapter(),
            backend_note: engine.note.clone(),
            summary_json: Value::Null,
            scenarios_csv: csv_path.clone(),
            format,
            summary_path: summary_path.clone(),
            scenarios: ran,
            shard: shard.clone(),
            resumed_at,
            design: source.design_info(study, samples, seed),
        };
        result.summary_json = summary_json(study, &outputs, opts.precision, layout, &result);
        let mut beside = Vec::new();
        if shard.is_none() {
            let mut summary = std::mem::take(&mut result.summary_json);
            let rows_path = match &partial {
                Some(p) => p.csv_path().to_path_buf(),
                None => stage.join(format.file_name().unwrap_or("scenarios.csv")),
            };
            beside = hooks
                .into_inner()
                .finish(&source, &rows_path, &mut summary, &result)?;
            result.summary_json = summary;
        }
        if let Some(columns) = columns.take() {
            beside.insert(0, columns.finish(&result.summary_json)?);
        }
        Ok((result, beside))
    })();
    let (result, beside) = match body {
        Ok(r) => r,
        Err(e) => {
            discard(partial);
            return Err(e);
        }
    };
    let text = serde_json::to_string_pretty(&result.summary_json).expect("JSON values serialise");
    let staged_summary = stage.join("summary.json");
    let written = AtomicFile::create(&staged_summary).and_then(|mut f| {
        use std::io::Write as _;
        f.write_all(text.as_bytes())
            .and_then(|_| f.write_all(b"\n"))
            .map_err(|e| Error::io("cannot write", &staged_summary, e))?;
        Ok(f)
    });
    let json_file = match written {
        Ok(f) => f,
        Err(e) => {
            discard(partial);
            return Err(e);
        }
    };
    // Both complete: put them in the staging directory (and what the hooks
    // wrote beside them), then drop the checkpoint: the run is done, and
    // the set goes in place or not at all.
    let staged_sidecar = stage.join(crate::run::shard::SIDECAR);
    let committed = partial
        .map_or(Ok(()), |p| {
            p.commit(
                &stage.join("scenarios.csv"),
                shard.as_ref().map(|_| staged_sidecar.as_path()),
            )
        })
        .and_then(|_| json_file.commit())
        .and_then(|_| beside.into_iter().try_for_each(AtomicFile::commit));
    // Done, or failed past the point a resume could go on from: either
    // way no partial file or checkpoint stays.
    crate::run::checkpoint::remove_all(out);
    committed?;
    Ok(result)
}

/// The lead columns of `source`, each varied input, each written output
/// ([`written_outputs`]).
pub fn csv_header(study: &Study, source: &PointSource) -> String {
    let mut h = source.lead_header().join(",");
    for v in &study.varied {
        h.push(',');
        h.push_str(v.name);
    }
    for o in written_outputs(study) {
        h.push(',');
        h.push_str(study.output_specs()[o].name);
    }
    h.push('\n');
    h
}

/// Appends scenario `index`'s line of scenarios.csv: its lead columns, its
/// varied inputs and `outputs` (each written output's index with its
/// [`OutputSpec::event_index`]).
fn csv_row(
    line: &mut String,
    source: &PointSource,
    index: u64,
    study: &Study,
    outputs: &[(usize, Option<usize>)],
    row: &Row,
    f32_out: bool,
) {
    source.write_lead(index, line);
    for (v, &x) in study.varied.iter().zip(&row.inputs) {
        line.push(',');
        match v.spec().kind {
            Kind::Real | Kind::Path => text::push_display(line, x),
            Kind::Bool => line.push_str(if x != 0.0 { "true" } else { "false" }),
            Kind::Choice(labels) => match labels.get(x as usize) {
                Some(l) => line.push_str(l),
                None => {
                    let _ = write!(line, "{x}");
                }
            },
        }
    }
    let specs = study.output_specs();
    for &(o, event) in outputs {
        line.push(',');
        // A value that does not exist is an empty cell, not a number.
        if OutputSpec::is_defined(event, &row.outputs) {
            write_output(line, &specs[o], row.outputs[o], f32_out);
        }
    }
    line.push('\n');
}

/// Appends an output value as text: labels by name, booleans as
/// `true`/`false`, numbers in the shortest form that reads back exactly
/// (as f32 when the run was f32), a whole number with `.0` so that a column
/// of them (an output that is 0 in every scenario) reads as floats, not
/// integers, in pandas and the like.
pub(crate) fn write_output(line: &mut String, spec: &OutputSpec, v: f64, f32_out: bool) {
    match spec.kind {
        OutputKind::Real => {
            let written = if f32_out {
                text::push_display(line, v as f32);
                f64::from(v as f32)
            } else {
                text::push_display(line, v);
                v
            };
            if written.is_finite() && written.fract() == 0.0 {
                line.push_str(".0");
            }
        }
        OutputKind::Bool => line.push_str(if v != 0.0 { "true" } else { "false" }),
        OutputKind::Label(labels) => match label_of(labels, v) {
            Some(l) => line.push_str(l),
            None => {
                let _ = write!(line, "{v}");
            }
        },
    }
}

fn label_of(labels: &'static [&'static str], v: f64) -> Option<&'static str> {
    (v.is_finite() && v >= 0.0 && v.fract() == 0.0)
        .then(|| labels.get(v as usize).copied())
        .flatten()
}

/// An output value as JSON: labels as strings, booleans as booleans,
/// numbers as numbers (non-finite as null).
pub fn output_json(spec: &OutputSpec, v: f64) -> Value {
    match spec.kind {
        OutputKind::Real => Value::from(v),
        OutputKind::Bool => Value::Bool(v != 0.0),
        OutputKind::Label(labels) => match label_of(labels, v) {
            Some(l) => Value::String(l.to_string()),
            None => Value::from(v),
        },
    }
}

/// The study's fixed inputs: every parameter's value but the varied ones.
fn fixed_json(study: &Study) -> Value {
    let mut fixed = study.base_json();
    if let Value::Object(m) = &mut fixed {
        for v in &study.varied {
            m.remove(v.name);
        }
    }
    fixed
}

/// The keys summary.json and scenarios.parquet's study share: what the
/// study is and how it was sampled.
fn study_keys(study: &Study, samples: u64, seed: u64) -> serde_json::Map<String, Value> {
    let Value::Object(m) = json!({
        "study": study.name,
        "model": study.model.name(),
        "source": study.source,
        "samples": samples,
        "seed": seed,
        "sampler": study.sampler_name(),
        "fixed": fixed_json(study),
    }) else {
        unreachable!("a JSON object literal")
    };
    let mut m = m;
    if let Some(report) = study.report.to_json() {
        m.insert("report".into(), report);
    }
    if let Some(d) = &study.given {
        m.insert(
            "design".into(),
            json!({
                "file": d.file,
                "rows": d.rows(),
                "columns": d.columns.iter().map(|c| c.name).collect::<Vec<_>>(),
                "sha256": d.sha256,
            }),
        );
    }
    m
}

/// A varied parameter's JSON `item`, marked `from_design` where a design
/// the user brought decides its values (its distribution then says only
/// what they range over).
fn varied_item(v: &crate::study::Varied, mut item: Value) -> Value {
    if v.is_given() {
        item["from_design"] = true.into();
    }
    item
}

/// What a run of `study` is, before it runs: summary.json's study keys
/// without the results (scenarios.parquet's schema metadata).
fn study_json(study: &Study, samples: u64, seed: u64, precision: Precision) -> Value {
    let varied: Vec<Value> = study
        .varied
        .iter()
        .map(|v| varied_item(v, json!({ "name": v.name, "distribution": v.written() })))
        .collect();
    let mut m = study_keys(study, samples, seed);
    m.insert("precision".into(), precision.name().into());
    m.insert("varied".into(), Value::Array(varied));
    m.insert("chairsim_version".into(), env!("CARGO_PKG_VERSION").into());
    Value::Object(m)
}

/// The contents of summary.json for a finished run (a shard's: its own
/// scenarios' summary, `samples` the whole study's, the slice in the
/// manifest's `shard`).
fn summary_json(
    study: &Study,
    outputs: &[usize],
    precision: Precision,
    layout: Layout,
    r: &RunResult,
) -> Value {
    let RunResult {
        samples,
        seed,
        threads,
        wall_s,
        scenario_steps,
        ref summary,
        ..
    } = *r;
    let varied: Vec<Value> = study
        .varied
        .iter()
        .zip(&r.clamped)
        .map(|(v, &clamped)| {
            varied_item(
                v,
                json!({
                    "name": v.name,
                    "distribution": v.written(),
                    // Probability of a value outside the valid range (clamped
                    // to it), and the scenarios where that happened.
                    "clamp_probability": v.clamp.unwrap_or(0.0),
                    "clamped_scenarios": clamped,
                }),
            )
        })
        .collect();
    let ran = r.scenarios.end - r.scenarios.start;
    let run_keys = json!({
        "outputs": outputs.iter().map(|&o| study.output_specs()[o].name).collect::<Vec<_>>(),
        "varied": varied,
        "summary": selected_summary(outputs, summary),
        "manifest": {
            "chairsim_version": env!("CARGO_PKG_VERSION"),
            "backend": r.backend,
            "adapter": r.adapter,
            "backend_note": r.backend_note,
            "precision": precision.name(),
            "threads": threads,
            "chunk_size": layout.chunk,
            "block_chunks": layout.block_chunks,
            "shard": r.shard.as_ref().map(|s| s.to_json(&r.scenarios)),
            "resumed_at_scenario": r.resumed_at,
            "wall_time_s": wall_s,
            "scenario_steps": scenario_steps,
            "scenarios_per_s": ran as f64 / wall_s.max(1e-12),
            "scenario_steps_per_s": scenario_steps as f64 / wall_s.max(1e-12),
        },
    });
    let mut keys = study_keys(study, samples, seed);
    if let Value::Object(run_keys) = run_keys {
        keys.extend(run_keys);
    }
    let mut v = Value::Object(keys);
    // A ranking study's design and the groups it moved together.
    if let (Some(d), Value::Object(m)) = (&r.design, &mut v) {
        let groups: Vec<Value> = study
            .factor_groups()
            .into_iter()
            .map(|(name, m)| {
                json!({
                    "name": name,
                    "members": m.iter().map(|&i| study.varied[i].name).collect::<Vec<_>>(),
                })
            })
            .collect();
        m.insert("groups".into(), Value::Array(groups));
        m.insert("ranking".into(), d.to_json());
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::crash::params::CrashParams;
    use crate::run::fold::SavedTotals;
    use std::path::Path;

    #[test]
    fn cpu_tasks_grow_with_the_run_and_keep_four_a_thread() {
        // The reference bench on this project's 2-core machine.
        assert_eq!(cpu_task_len(32, 1024, 2), 128);
        assert_eq!(cpu_task_len(32, 1024, 1), 256);
        // Never below the model's own size, never above the growth.
        assert_eq!(cpu_task_len(32, 100, 16), 32);
        assert_eq!(cpu_task_len(32, 1 << 20, 16), 32 * CPU_TASK_GROWTH);
        assert_eq!(cpu_task_len(1, 1 << 20, 2), CPU_TASK_GROWTH);
        // Degenerate inputs give a usable size, not a division by zero.
        assert_eq!(cpu_task_len(0, 0, 0), 1);
        for (min, count, threads) in [(32, 1000, 3), (8, 77, 2), (32, 1 << 16, 16)] {
            let len = cpu_task_len(min, count, threads);
            assert_eq!(len % min, 0);
            assert!(len == min || count.div_ceil(len) >= 4 * threads);
        }
    }

    fn tiny(samples: u64) -> Study {
        let text = format!(
            r#"
            [study]
            name = "tiny"
            samples = {samples}
            sampler = "random"
            seed = 7
            [fixed]
            sim_duration_ms = 20
            settle_ms = 10
            [vary]
            mu_seat = {{ dist = "uniform", min = 0.3, max = 0.6 }}
            rear_brakes = {{ dist = "bernoulli", p = 0.5 }}
            obstacle = {{ dist = "choice", values = ["table", "bulkhead"] }}
            "#
        );
        Study::from_toml_str(&text, "tiny.toml", Path::new("."), "tiny").unwrap()
    }

    /// Chunks of 16 here, so a small study spans several chunks.
    const TEST_CHUNK: u64 = 16;
    const N: u64 = 3 * TEST_CHUNK + 5;

    fn run(study: &Study, threads: usize, dir: &Path) -> RunResult {
        let opts = RunOptions {
            out_dir: dir.to_path_buf(),
            threads: Some(threads),
            layout: Layout {
                chunk: TEST_CHUNK,
                block_chunks: 2,
            },
            ..Default::default()
        };
        run_into(study, &opts, &Engine::cpu(), &|_| {}, &mut NoHooks, dir).unwrap()
    }

    /// A cancelled run stops at the next task, returns `Interrupted` and
    /// leaves nothing in the results directory: cancelled before it starts,
    /// and from its first chunk's progress call, mid-run.
    #[test]
    fn a_cancelled_run_stops_and_writes_nothing() {
        let study = tiny(N);
        for when_done in [None, Some(1)] {
            let out = tempfile::tempdir().unwrap();
            let dir = out.path().join("run");
            let cancel = std::sync::Arc::new(AtomicBool::new(when_done.is_none()));
            let opts = RunOptions {
                out_dir: dir.clone(),
                threads: Some(2),
                layout: Layout {
                    chunk: TEST_CHUNK,
                    block_chunks: 2,
                },
                cancel: Some(cancel.clone()),
                ..Default::default()
            };
            let chunks = AtomicU64::new(0);
            let e = run_study(&study, &opts, &|done| {
                chunks.fetch_add(1, Ordering::Relaxed);
                if when_done.is_some_and(|k| done >= k) {
                    cancel.store(true, Ordering::Relaxed);
                }
            })
            .unwrap_err();
            assert!(matches!(e, Error::Interrupted), "{e}");
            // Mid-run: one chunk written, then no more.
            let expected = u64::from(when_done.is_some());
            assert_eq!(chunks.load(Ordering::Relaxed), expected);
            let left: Vec<_> = std::fs::read_dir(out.path())
                .unwrap()
                .flat_map(|e| std::fs::read_dir(e.unwrap().path()).into_iter().flatten())
                .map(|e| e.unwrap().file_name())
                .collect();
            assert!(left.is_empty(), "{left:?}");
        }
    }

    #[test]
    fn files_do_not_depend_on_threads() {
        // Several chunks, with a ragged tail.
        let study = tiny(N);
        let a = tempfile::tempdir().unwrap();
        let b = tempfile::tempdir().unwrap();
        let ra = run(&study, 1, a.path());
        let rb = run(&study, 3, b.path());
        let ca = std::fs::read(&ra.scenarios_csv).unwrap();
        let cb = std::fs::read(&rb.scenarios_csv).unwrap();
        assert_eq!(ca, cb);
        assert_eq!(ra.summary_json["summary"], rb.summary_json["summary"]);
        assert_eq!(ra.summary_json["varied"], rb.summary_json["varied"]);
        let text = String::from_utf8(ca).unwrap();
        assert_eq!(text.lines().count() as u64, 1 + N);
        assert!(text.starts_with("index,mu_seat,rear_brakes,obstacle,head_excursion_m,"));
        let row = text.lines().nth(1).unwrap();
        let fields: Vec<&str> = row.split(',').collect();
        assert_eq!(fields[0], "0");
        assert!(matches!(fields[2], "true" | "false"));
        assert!(matches!(fields[3], "table" | "bulkhead"));
        // Only the two files, no temporaries.
        let names: Vec<_> = std::fs::read_dir(a.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
        assert_eq!(ra.summary.n_scenarios, N);
    }

    #[test]
    fn clamped_scenarios_are_counted_whatever_the_threads() {
        // Φ(−3.125) = 8.9e-4 of the normal lies below 30 kg: 3.6 of 4096.
        let text = r#"
            [study]
            samples = 4096
            sampler = "sobol"
            [fixed]
            sim_duration_ms = 1
            settle_ms = 0
            [vary]
            mu_seat = { dist = "uniform", min = 0.3, max = 0.6 }
            occupant_mass_kg = { dist = "normal", mean = 40, sd = 3.2 }
        "#;
        let study = Study::from_toml_str(text, "c.toml", Path::new("."), "c").unwrap();
        let a = tempfile::tempdir().unwrap();
        let b = tempfile::tempdir().unwrap();
        let ra = run(&study, 1, a.path());
        let rb = run(&study, 3, b.path());
        assert_eq!(ra.clamped, rb.clamped);
        let csv = std::fs::read_to_string(&ra.scenarios_csv).unwrap();
        let at_bound = csv
            .lines()
            .skip(1)
            .filter(|l| l.split(',').nth(2) == Some("30"))
            .count() as u64;
        assert_eq!(ra.clamped, [0, at_bound]);
        assert!((3..=4).contains(&at_bound), "{at_bound}");
        let varied = &ra.summary_json["varied"];
        assert_eq!(varied[1]["clamped_scenarios"], at_bound);
        assert_eq!(varied[0]["clamp_probability"], 0.0);
        let p = varied[1]["clamp_probability"].as_f64().unwrap();
        assert!((p - 8.89e-4).abs() < 1e-6, "{p}");
        let mem = run_in_memory(&study, 4096, Precision::F64, Some(2)).unwrap();
        assert_eq!(mem.clamped, ra.clamped);
    }

    #[test]
    fn steps_count_settling() {
        let p = CrashParams::defaults();
        assert_eq!(
            scenario_steps(&p),
            ((p.settle_ms + p.sim_duration_ms) / p.dt_ms).round() as u64
        );
    }

    #[test]
    fn in_memory_f32_runs() {
        let study = tiny(10);
        let r = run_in_memory(&study, 10, Precision::F32, Some(2)).unwrap();
        assert_eq!(r.summary.n_scenarios, 10);
        assert_eq!(r.scenario_steps, 10 * 300);
    }

    /// The two-level fold: chunks into blocks, blocks into the run; a run
    /// of one block is the plain chunk-order fold.
    #[test]
    fn the_fold_groups_chunks_into_blocks() {
        let study = tiny(N);
        let dir = tempfile::tempdir().unwrap();
        let r = run(&study, 2, dir.path());
        let csv = std::fs::read_to_string(&r.scenarios_csv).unwrap();
        assert_eq!(csv.lines().count() as u64, N + 1);
        // Recompute from the rows' outputs is not possible from the CSV
        // alone (it has the selected outputs only): check the grouping on
        // the in-memory path instead, which folds with the same code.
        let tables = RunTables::<f64>::of(&study);
        let pool = thread_pool(Some(1)).unwrap();
        let points = study.point_set_for(N, study.seed).unwrap();
        let point = |j: usize, s: &mut PointScratch| points.point(j as u64, &mut s.u);
        let _: &crate::sampling::PointSet = &points;
        let rows = simulate_points(
            &study,
            &tables,
            &pool,
            Kernels::default(),
            N as usize,
            &point,
            Watch {
                simulated: &|_| {},
                halted: &|| false,
            },
        )
        .unwrap();
        let chunk = |c: &[Row]| BlockTotals::of_rows(&study, c);
        let chunks: Vec<BlockTotals> = rows.chunks(TEST_CHUNK as usize).map(chunk).collect();
        let mut total = BlockTotals::empty(&study);
        for pair in chunks.chunks(2) {
            let mut block = BlockTotals::empty(&study);
            pair.iter().for_each(|c| block.merge(c));
            total.merge(&block);
        }
        assert_eq!(total.summary, r.summary);
        assert_eq!(total.clamped, r.clamped);
        assert_eq!(total.steps, r.scenario_steps);
        // One block: the same as folding the chunks straight.
        let mut flat = BlockTotals::empty(&study);
        chunks[..2].iter().for_each(|c| flat.merge(c));
        let mut fold = Fold::new(
            &study,
            Layout {
                chunk: TEST_CHUNK,
                block_chunks: 2,
            },
        );
        assert!(fold.absorb(&chunks[0]).is_none());
        let closed = fold.absorb(&chunks[1]).unwrap();
        assert_eq!(closed, flat);
        assert_eq!(fold.total, flat);
        assert!(fold.close().is_none());
    }

    #[test]
    fn saved_totals_read_back_exactly() {
        let study = tiny(N);
        let dir = tempfile::tempdir().unwrap();
        let r = run(&study, 1, dir.path());
        let t = BlockTotals {
            summary: r.summary.clone(),
            steps: r.scenario_steps,
            clamped: r.clamped.clone(),
            scenarios: N,
        };
        let text = serde_json::to_string(&t.to_saved()).unwrap();
        let back: SavedTotals = serde_json::from_str(&text).unwrap();
        let back = BlockTotals::from_saved(study.output_specs(), study.dims(), back).unwrap();
        assert_eq!(back, t);
        let wrong: SavedTotals = serde_json::from_str(&text).unwrap();
        assert!(BlockTotals::from_saved(study.output_specs(), 7, wrong).is_err());
    }
}
