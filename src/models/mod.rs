//! One model shape: the [`Model`] trait that the crash model ([`Crash`],
//! docs/brief.md §2) and the ride model ([`Ride`], docs/brief.md §3, after
//! Luo et al.) implement, so that the study, the engine and the summaries
//! are written once against it.
//!
//! A model is a zero-sized type naming its parameter struct (`#[repr(C)]`,
//! every field an f64 in the reference: [`CrashParams`], [`RideParams`]),
//! its study-wide tables ([`Tables`], [`RideTables`]), its registries, its
//! own study checks ([`Model::check_study`]), how one scenario (or a batch)
//! runs on the CPU and its GPU kernel ([`Model::Kernel`]). The run-time
//! choice of model is a [`ModelKind`]; the few places that hold a model's
//! data without knowing its type hold it model-tagged ([`ModelTables`],
//! [`ModelKernel`]) and reach the typed value through the trait.

pub mod crash;
pub mod files;
pub mod ride;

use std::fmt::Debug;
use std::path::Path;

use crate::error::{Error, GpuError, Result};
use crate::gpu::Gpu;
use crate::models::crash::injury::INJURY_BIN_S;
use crate::models::crash::params::{self, CRASH_PARAMS, CrashParams, OBSTACLE_NONE, PULSE_FILE};
use crate::num::real::Real;
use crate::registry::{self, Headlines, OutputSpec, ParamSpec};
pub use crash::BatchReal;
use crash::gpu::CrashKernel;
use crash::{CRASH_OUTPUTS, Tables};
use ride::gpu::RideKernel;
use ride::{RIDE_OUTPUTS, RIDE_PARAMS, RideParams, RideTables};

use files::{load_road, load_table};

/// The most integration steps (settling included) one scenario may take: a
/// guard against a runaway study, far above any sensible one (the rail
/// reference takes 7000).
pub const MAX_SCENARIO_STEPS: f64 = 2e7;

/// Every WGSL kernel, by name, and its files: each model's and the Philox
/// test kernel (the constants and layout checks go through them all).
pub const KERNELS: &[(&str, &[crate::gpu::shaders::ShaderFile])] = &[
    ("crash", crash::gpu::FILES),
    ("ride", ride::gpu::FILES),
    ("philox", crate::gpu::shaders::PHILOX_FILES),
];

/// Which model a study runs: the run-time tag of a [`Model`] type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// The crash model (docs/brief.md §2): [`Crash`].
    Crash,
    /// The ride model (docs/brief.md §3, after Luo et al.): [`Ride`].
    Ride,
}

/// A model's registries and names, the part of its shape that needs no
/// type: what [`ModelKind`] answers at run time.
#[derive(Clone, Copy, Debug)]
pub struct Registry {
    /// As a study file names it (`model = "..."`).
    pub name: &'static str,
    /// The per-scenario numeric parameters, in struct order.
    pub params: &'static [ParamSpec],
    /// The file parameters (paths), not in the struct.
    pub path_params: &'static [ParamSpec],
    /// The outputs, in outcome order.
    pub outputs: &'static [OutputSpec],
    /// The title of the report's section of the headline events'
    /// probabilities ([`crate::registry::Show::Probability`]).
    pub events_title: &'static str,
    /// The command that lists the parameters (for messages).
    pub params_command: &'static str,
    /// [`Model::check_value`].
    pub check_value: fn(&str, &str, &ParamSpec, f64) -> Result<()>,
    /// Outputs an earlier version had, each with what took its place (for
    /// the message a study naming one gets).
    pub removed_outputs: &'static [(&'static str, &'static str)],
    /// Parameters an earlier version had, each with what took its place.
    pub removed_params: &'static [(&'static str, &'static str)],
}

impl Registry {
    /// Every parameter, file parameters included.
    pub fn all_params(self) -> impl Iterator<Item = &'static ParamSpec> {
        self.params.iter().chain(self.path_params)
    }
}

/// The note on what replaced `name` in a list of removed names.
fn replacement(removed: &[(&'static str, &'static str)], name: &str) -> Option<&'static str> {
    removed
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, why)| *why)
}

impl ModelKind {
    /// Every model, in registry order.
    pub const ALL: [ModelKind; 2] = [ModelKind::Crash, ModelKind::Ride];

    /// The model's registries.
    pub const fn registry(self) -> Registry {
        match self {
            ModelKind::Crash => Crash::REGISTRY,
            ModelKind::Ride => Ride::REGISTRY,
        }
    }

    pub fn name(self) -> &'static str {
        self.registry().name
    }

    /// The model's per-scenario numeric parameters, in struct order
    /// ([`crate::study::Varied::field`] indexes this).
    pub const fn params(self) -> &'static [ParamSpec] {
        self.registry().params
    }

    /// The model's outputs, in outcome order
    /// ([`crate::study::Study::outputs`] indexes this).
    pub fn outputs(self) -> &'static [OutputSpec] {
        self.registry().outputs
    }

    /// What took the place of an output this model no longer has.
    pub fn removed_output(self, name: &str) -> Option<&'static str> {
        replacement(self.registry().removed_outputs, name)
    }

    /// What took the place of a parameter this model no longer has.
    pub fn removed_param(self, name: &str) -> Option<&'static str> {
        replacement(self.registry().removed_params, name)
    }

    /// The outputs a ranking study of this model ranks by default (the
    /// output registry's [`crate::registry::Headline::rank`]).
    pub fn default_rank_outputs(self) -> Vec<&'static str> {
        registry::default_rank_outputs(self.outputs())
    }

    /// The outputs the summaries show first (the output registry's
    /// [`crate::registry::Headline::show`]).
    pub fn headlines(self) -> Headlines {
        registry::headlines(self.outputs())
    }

    /// The model a summary.json's `model` names; the crash model when it
    /// names none (or one unknown).
    pub fn named_or_crash(name: Option<&str>) -> ModelKind {
        name.and_then(ModelKind::named).unwrap_or(ModelKind::Crash)
    }

    /// The model a study file's `model` names (its registry's name).
    pub fn named(name: &str) -> Option<ModelKind> {
        ModelKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Every model's name, in registry order.
    pub fn names() -> impl Iterator<Item = &'static str> {
        ModelKind::ALL.into_iter().map(ModelKind::name)
    }

    /// Looks a parameter up by name, file parameters included.
    pub fn spec(self, name: &str) -> Option<&'static ParamSpec> {
        self.registry().all_params().find(|s| s.name == name)
    }

    /// Every parameter name, file parameters included (for suggestions).
    pub fn param_names(self) -> Vec<&'static str> {
        self.registry().all_params().map(|s| s.name).collect()
    }

    /// The model's default parameters, one f64 per [`ModelKind::params`]
    /// entry.
    pub fn default_fields(self) -> Vec<f64> {
        match self {
            ModelKind::Crash => Crash::fields(&Crash::defaults()).to_vec(),
            ModelKind::Ride => Ride::fields(&Ride::defaults()).to_vec(),
        }
    }

    /// The model's empty tables.
    pub fn default_tables<T: Real>(self) -> ModelTables<T> {
        match self {
            ModelKind::Crash => ModelTables::Crash(Tables::default()),
            ModelKind::Ride => ModelTables::Ride(RideTables::default()),
        }
    }
}

/// A model's study-wide tables, tagged with the model (what a
/// [`crate::study::Study`] holds; [`Model::tables`] gives the typed ones).
#[derive(Clone, Debug)]
pub enum ModelTables<T> {
    Crash(Tables<T>),
    Ride(RideTables<T>),
}

impl ModelTables<f64> {
    /// The tables in the engine's float type.
    pub fn cast<T: Real>(&self) -> ModelTables<T> {
        match self {
            ModelTables::Crash(t) => ModelTables::Crash(t.cast()),
            ModelTables::Ride(t) => ModelTables::Ride(t.cast()),
        }
    }
}

/// A model's started GPU kernel, tagged with the model (what an
/// [`crate::run::Engine`] holds; [`Model::kernel`] gives the typed one).
pub enum ModelKernel {
    Crash(CrashKernel),
    Ride(RideKernel),
}

impl ModelKernel {
    /// Whose kernel it is.
    pub fn kind(&self) -> ModelKind {
        match self {
            ModelKernel::Crash(_) => ModelKind::Crash,
            ModelKernel::Ride(_) => ModelKind::Ride,
        }
    }

    /// Scenarios per device batch.
    pub fn batch_size(&self) -> usize {
        match self {
            ModelKernel::Crash(k) => k.batch_size(),
            ModelKernel::Ride(k) => k.batch_size(),
        }
    }

    /// The crash model's kernel, if it is that.
    pub fn crash(&self) -> Option<&CrashKernel> {
        Crash::kernel(self)
    }

    /// Seconds the kernel took to compile (for `bench`).
    pub fn compile_s(&self) -> f64 {
        match self {
            ModelKernel::Crash(k) => k.compile_s(),
            ModelKernel::Ride(k) => k.compile_s(),
        }
    }

    /// The kernel with its compute passes timed by timestamp queries, where
    /// the device has them (for `bench`).
    pub fn with_pass_timing(self) -> Self {
        match self {
            ModelKernel::Crash(k) => ModelKernel::Crash(k.with_pass_timing()),
            ModelKernel::Ride(k) => ModelKernel::Ride(k.with_pass_timing()),
        }
    }

    /// The device seconds of the passes timed since the last call, or why
    /// there are none.
    pub fn take_gpu_pass_s(&self) -> std::result::Result<f64, String> {
        match self {
            ModelKernel::Crash(k) => k.take_gpu_pass_s(),
            ModelKernel::Ride(k) => k.take_gpu_pass_s(),
        }
    }

    /// The device the kernel runs on.
    pub fn gpu(&self) -> &Gpu {
        match self {
            ModelKernel::Crash(k) => k.gpu(),
            ModelKernel::Ride(k) => k.gpu(),
        }
    }
}

/// One scenario's result on the CPU or the GPU: the outcome's values in
/// output order and the integration steps it took (settling included).
#[derive(Clone, Debug)]
pub struct Simulated {
    pub outputs: Vec<f64>,
    pub steps: u64,
}

/// What a model's study checks ([`Model::check_study`]) ask of the study:
/// implemented by [`crate::study::Study`].
pub trait StudyView {
    /// Whether `name` is varied in `[vary]`.
    fn is_varied(&self, name: &str) -> bool;
    /// The base (fixed or default) value of a numeric parameter.
    fn base_value(&self, name: &str) -> f64;
    /// The registry codes a choice (or boolean) parameter can take.
    fn choice_codes(&self, name: &str) -> Vec<u32>;
    /// The largest value a real parameter takes.
    fn largest(&self, name: &str) -> f64;
    /// The smallest value a real parameter takes.
    fn smallest(&self, name: &str) -> f64;
    /// The path of a file parameter, if set.
    fn file(&self, name: &str) -> Option<&Path>;
    /// Forgets a file parameter that is not read (`--set`).
    fn drop_file(&mut self, name: &str);
    /// A warning for each varied parameter whose distribution is clamped.
    fn clamp_warnings(&self) -> Vec<String>;
    /// Whether the design and the point set can be built (both models), with
    /// the design's warnings.
    fn check_points(&self, source: &str, strict: bool, warnings: &mut Vec<String>) -> Result<()>;
}

/// A model's GPU kernel, as the engine drives it.
pub trait DeviceKernel<M: Model>: Sized + Send + Sync {
    /// Compiles the kernel on the adapter.
    fn start(gpu: &Gpu) -> std::result::Result<Self, GpuError>;
    /// Scenarios per device batch.
    fn batch_size(&self) -> usize;
    /// Simulates the scenarios (f64 parameters, cast to f32 for the device)
    /// with the study's tables.
    fn simulate(
        &self,
        params: &[M::Params<f64>],
        tables: &M::Tables<f64>,
    ) -> std::result::Result<Vec<Simulated>, GpuError>;
}

/// The shape of a model: what the study, the engine and the summaries need
/// of it.
pub trait Model: Sized + Send + Sync + 'static {
    /// The run-time tag.
    const KIND: ModelKind;
    /// The registries ([`ModelKind::registry`]).
    const REGISTRY: Registry;
    /// The per-scenario numeric parameters, in struct order.
    const PARAMS: &'static [ParamSpec] = Self::REGISTRY.params;
    /// The outputs, in outcome order.
    const OUTPUTS: &'static [OutputSpec] = Self::REGISTRY.outputs;
    /// Scenarios per CPU task of the engine, at least (the batch step's
    /// lanes run side by side within one); a large run's tasks take up to
    /// [`crate::run::CPU_TASK_GROWTH`] times as many ([`crate::run::cpu_task_len`]).
    const CPU_TASK: usize = 1;

    /// The outputs a ranking study ranks unless `rank_outputs` says
    /// otherwise ([`crate::registry::Headline::rank`] in [`Model::OUTPUTS`]).
    fn default_rank_outputs() -> Vec<&'static str> {
        registry::default_rank_outputs(Self::OUTPUTS)
    }

    /// The parameter struct: `#[repr(C)]`, one `T` per [`Model::PARAMS`]
    /// entry.
    type Params<T: Real>: Copy + Send + Sync + Debug;
    /// The study-wide tables (loaded from the model's files).
    type Tables<T: Real>: Clone + Send + Sync + Debug + Default;
    /// The model's GPU kernel.
    type Kernel: DeviceKernel<Self>;

    /// The defaults of every parameter.
    fn defaults() -> Self::Params<f64>;
    /// The parameters as a slice, one f64 per [`Model::PARAMS`] entry.
    fn fields(p: &Self::Params<f64>) -> &[f64];
    /// The parameters from their fields (panics unless there is one per
    /// [`Model::PARAMS`] entry).
    fn from_fields(fields: &[f64]) -> Self::Params<f64>;

    /// This model's tables out of tagged ones (panics if they are another
    /// model's).
    fn tables<T: Real>(t: &ModelTables<T>) -> &Self::Tables<T>;
    /// The tables, tagged.
    fn tag_tables<T: Real>(t: Self::Tables<T>) -> ModelTables<T>;
    /// This model's kernel out of a tagged one, if it is this model's.
    fn kernel(k: &ModelKernel) -> Option<&Self::Kernel>;
    /// The kernel, tagged.
    fn tag_kernel(k: Self::Kernel) -> ModelKernel;

    /// The model's checks of a parameter value beyond its registry range
    /// (`[fixed]`, `[vary]` values and `--set`).
    fn check_value(_source: &str, _field: &str, _spec: &ParamSpec, _v: f64) -> Result<()> {
        Ok(())
    }

    /// The model's cross-parameter checks of a study once every value is
    /// in, the shared ones included in the model's order
    /// ([`StudyView::clamp_warnings`], [`StudyView::check_points`]), and
    /// its tables loaded: the tables and the study's warnings. `strict`: a
    /// table file that is never read is an error (study files); otherwise
    /// it is dropped (`--set`).
    fn check_study(
        study: &mut dyn StudyView,
        source: &str,
        strict: bool,
    ) -> Result<(Self::Tables<f64>, Vec<String>)>;

    /// One scenario on the CPU in `T`.
    fn simulate<T: BatchReal>(p: &Self::Params<f64>, tables: &Self::Tables<T>) -> Simulated;

    /// Scenarios on the CPU in `T`, in order: the same values as
    /// [`Model::simulate`] on each, bit for bit.
    fn simulate_batch<T: BatchReal>(
        ps: &[Self::Params<f64>],
        tables: &Self::Tables<T>,
    ) -> Vec<Simulated> {
        ps.iter().map(|p| Self::simulate(p, tables)).collect()
    }
}

/// The crash model (docs/brief.md §2): [`CrashParams`], [`Tables`],
/// [`CRASH_OUTPUTS`], [`crash::simulate`] and [`crash::simulate_batch`],
/// [`CrashKernel`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Crash;

/// The ride model (docs/brief.md §3, after Luo et al.): [`RideParams`], [`RideTables`],
/// [`RIDE_OUTPUTS`], [`ride::simulate`], [`RideKernel`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Ride;

/// Integration steps of one crash scenario, settling included:
/// (settle_ms + sim_duration_ms) / dt_ms, rounded.
/// The steps a crash scenario took: its settling, then the steps to its
/// end (`end_time_s`, at rest or at `sim_duration_ms`).
pub fn crash_steps(p: &CrashParams<f64>, end_time_s: f64) -> u64 {
    let dt_s = p.dt_ms * 1e-3;
    let settle = (p.settle_ms * 1e-3 / dt_s).round();
    let run = if end_time_s.is_finite() {
        (end_time_s / dt_s).round()
    } else {
        0.0
    };
    (settle + run).max(0.0) as u64
}

pub fn scenario_steps(p: &CrashParams<f64>) -> u64 {
    ((p.settle_ms + p.sim_duration_ms) / p.dt_ms)
        .round()
        .max(0.0) as u64
}

/// The step must divide the head-injury bin ([`INJURY_BIN_S`]): the model
/// averages the head acceleration over round(bin / dt) steps, so any other
/// step would give bins of the wrong width and wrong HIC windows.
fn check_dt(source: &str, field: &str, dt_ms: f64) -> Result<()> {
    let bin_ms = INJURY_BIN_S * 1e3;
    let steps = bin_ms / dt_ms;
    if steps >= 1.0 && (steps - steps.round()).abs() <= 1e-9 * steps {
        return Ok(());
    }
    Err(Error::input(
        source,
        field,
        format!(
            "dt_ms = {dt_ms} does not divide the {bin_ms} ms head-injury bin ({bin_ms} / {dt_ms} = {steps:.4} steps), so HIC15, HIC36 and the 3 ms clip would be computed over wrong windows; use {bin_ms}/n ms, e.g. 0.5, 0.25, 0.125, 0.1, 0.05, 0.025, 0.01"
        ),
    ))
}

impl Model for Crash {
    const KIND: ModelKind = ModelKind::Crash;
    const REGISTRY: Registry = Registry {
        name: "crash",
        params: CRASH_PARAMS,
        path_params: params::CRASH_PATH_PARAMS,
        outputs: CRASH_OUTPUTS,
        events_title: "Contact, tipping and ejection",
        params_command: "chairsim params",
        check_value: <Crash as Model>::check_value,
        removed_outputs: &[(
            "tipped",
            "`tipped` counted any 50 mm wheel lift; since issue 11 it is two outputs: `tipped_over` (the chair went past its static tip angle and stayed) and `wheelie` (a wheel lifted 50 mm and the chair came back)",
        )],
        removed_params: &[(
            "belt_stiffness_n_per_m",
            "`belt_stiffness_n_per_m` set both belts alike; since issue 11 each belt has its own: `lap_belt_stiffness_n_per_m` (both sides together; default 1.6e5, was 8e4) and `shoulder_belt_stiffness_n_per_m` (with the chest's deflection; default 2e4, was 8e4), calibrated to ISO 7176-19 sled kinematics (docs/validation.md)",
        )],
    };
    // Tasks of a few rounds of lanes each: the batch step runs
    // `crash::BATCH_LANES` scenarios side by side, refilling a lane as its
    // run ends, so only a task's last round leaves lanes idle.
    const CPU_TASK: usize = 4 * crash::BATCH_LANES;

    type Params<T: Real> = CrashParams<T>;
    type Tables<T: Real> = Tables<T>;
    type Kernel = CrashKernel;

    fn defaults() -> CrashParams<f64> {
        CrashParams::defaults()
    }

    fn fields(p: &CrashParams<f64>) -> &[f64] {
        bytemuck::cast_slice(std::slice::from_ref(p))
    }

    fn from_fields(fields: &[f64]) -> CrashParams<f64> {
        bytemuck::pod_read_unaligned(bytemuck::cast_slice(fields))
    }

    fn tables<T: Real>(t: &ModelTables<T>) -> &Tables<T> {
        match t {
            ModelTables::Crash(t) => t,
            ModelTables::Ride(_) => panic!("a ride study's tables used as the crash model's"),
        }
    }

    fn tag_tables<T: Real>(t: Tables<T>) -> ModelTables<T> {
        ModelTables::Crash(t)
    }

    fn kernel(k: &ModelKernel) -> Option<&CrashKernel> {
        match k {
            ModelKernel::Crash(k) => Some(k),
            ModelKernel::Ride(_) => None,
        }
    }

    fn tag_kernel(k: CrashKernel) -> ModelKernel {
        ModelKernel::Crash(k)
    }

    fn check_value(source: &str, field: &str, spec: &ParamSpec, v: f64) -> Result<()> {
        // Only the crash model bins the head acceleration.
        if spec.name == "dt_ms" {
            check_dt(source, field, v)?;
        }
        Ok(())
    }

    fn check_study(
        study: &mut dyn StudyView,
        source: &str,
        strict: bool,
    ) -> Result<(Tables<f64>, Vec<String>)> {
        let shapes = study.choice_codes("pulse_shape");
        let file_possible = shapes.contains(&PULSE_FILE);
        let section = if strict { "fixed." } else { "" };
        if file_possible && study.file("pulse_file").is_none() {
            return Err(Error::input(
                source,
                format!("{section}pulse_shape"),
                "pulse_shape = \"file\" needs pulse_file = \"PULSE.csv\" (columns time_s,decel_g)",
            ));
        }
        let mut dropped = None;
        if !file_possible && study.file("pulse_file").is_some() {
            if strict {
                return Err(Error::input(
                    source,
                    "fixed.pulse_file",
                    "pulse_file is only read when pulse_shape = \"file\"; set pulse_shape = \"file\" or remove pulse_file",
                ));
            }
            study.drop_file("pulse_file");
            dropped = Some(format!(
                "{source}: pulse_file: not used, since pulse_shape is not \"file\"; add --set pulse_shape=file to run the pulse from the file"
            ));
        }
        let peak_is_zero =
            !study.is_varied("pulse_peak_g") && study.base_value("pulse_peak_g") == 0.0;
        let delta_v = if study.is_varied("pulse_delta_v_mps") {
            Some("varied in [vary]".to_string())
        } else {
            let dv = study.base_value("pulse_delta_v_mps");
            (dv > 0.0).then(|| format!("= {dv} m/s"))
        };
        if let Some(delta_v) =
            delta_v.filter(|_| peak_is_zero && shapes.iter().any(|&c| c != PULSE_FILE))
        {
            return Err(Error::input(
                source,
                format!("{section}pulse_peak_g"),
                format!(
                    "pulse_peak_g = 0 with pulse_delta_v_mps {delta_v}: the pulse duration follows from the velocity change and the peak, and a 0 g peak gives no pulse at all; set pulse_peak_g > 0 (typical {} g), or pulse_delta_v_mps = 0 to use pulse_duration_ms",
                    params::crash_spec("pulse_peak_g").map_or(String::new(), |s| s.typical_text())
                ),
            ));
        }
        // dt_ms cannot be varied; the other two are at most their tops.
        let dt_ms = study.base_value("dt_ms");
        let longest_ms = study.largest("settle_ms") + study.largest("sim_duration_ms");
        let steps = longest_ms / dt_ms;
        if steps > MAX_SCENARIO_STEPS {
            return Err(Error::input(
                source,
                format!("{section}sim_duration_ms"),
                format!(
                    "settle_ms + sim_duration_ms = {longest_ms} ms at dt_ms = {dt_ms} ms is {steps:.3e} integration steps per scenario, more than the {MAX_SCENARIO_STEPS:e} allowed (a guard against runaway runs); shorten settle_ms or sim_duration_ms, or use a larger dt_ms"
                ),
            ));
        }
        let mut warnings = study.clamp_warnings();
        warnings.extend(dropped);
        if study.file("obstacle_law_file").is_some()
            && study
                .choice_codes("obstacle")
                .iter()
                .all(|&c| c == OBSTACLE_NONE)
        {
            warnings.push(format!(
                "{source}: obstacle_law_file: not used, since obstacle = \"none\" (there is nothing to strike)"
            ));
        }
        study.check_points(source, strict, &mut warnings)?;
        let mut tables = Tables::default();
        if let Some(path) = study.file("pulse_file") {
            let (t, a) = load_table(path, ["time_s", "decel_g"])?;
            tables.pulse_time_s = t;
            tables.pulse_decel_g = a;
        }
        if let Some(path) = study.file("obstacle_law_file") {
            let (d, f) = load_table(path, ["deflection_m", "force_n"])?;
            tables.law_deflection_m = d;
            tables.law_force_n = f;
        }
        Ok((tables, warnings))
    }

    fn simulate<T: BatchReal>(p: &CrashParams<f64>, tables: &Tables<T>) -> Simulated {
        let outcome = crash::simulate::<T>(&p.cast(), tables);
        Simulated {
            outputs: outcome.values().to_vec(),
            steps: crash_steps(p, outcome.end_time_s.f64()),
        }
    }

    fn simulate_batch<T: BatchReal>(ps: &[CrashParams<f64>], tables: &Tables<T>) -> Vec<Simulated> {
        let cast: Vec<CrashParams<T>> = ps.iter().map(|p| p.cast()).collect();
        ps.iter()
            .zip(crash::simulate_batch::<T>(&cast, tables))
            .map(|(p, outcome)| Simulated {
                outputs: outcome.values().to_vec(),
                steps: crash_steps(p, outcome.end_time_s.f64()),
            })
            .collect()
    }
}

impl DeviceKernel<Crash> for CrashKernel {
    fn start(gpu: &Gpu) -> std::result::Result<Self, GpuError> {
        CrashKernel::new(gpu)
    }

    fn batch_size(&self) -> usize {
        CrashKernel::batch_size(self)
    }

    fn simulate(
        &self,
        params: &[CrashParams<f64>],
        tables: &Tables<f64>,
    ) -> std::result::Result<Vec<Simulated>, GpuError> {
        let p32: Vec<CrashParams<f32>> = params.iter().map(|p| p.cast()).collect();
        let outcomes = CrashKernel::simulate(self, &p32, &tables.cast())?;
        Ok(params
            .iter()
            .zip(outcomes)
            .map(|(p, o)| Simulated {
                outputs: o.values().to_vec(),
                steps: crash_steps(p, f64::from(o.end_time_s)),
            })
            .collect())
    }
}

impl Model for Ride {
    const KIND: ModelKind = ModelKind::Ride;
    const REGISTRY: Registry = Registry {
        name: "ride",
        params: RIDE_PARAMS,
        path_params: ride::params::RIDE_PATH_PARAMS,
        outputs: RIDE_OUTPUTS,
        events_title: "Wheel lift-off",
        params_command: "chairsim params --model ride",
        check_value: <Ride as Model>::check_value,
        removed_outputs: &[],
        removed_params: &[
            (
                "rear_wheel_radius_m",
                "renamed `drive_wheel_radius_m`: the drive wheels can be at the front since issue 13 (`drive_position`), so the wheel parameters are named by role",
            ),
            (
                "rear_track_m",
                "renamed `drive_track_m`: the drive wheels can be at the front since issue 13 (`drive_position`), so the wheel parameters are named by role",
            ),
            (
                "rear_tyre_stiffness_n_per_m",
                "renamed `drive_tyre_stiffness_n_per_m`: the drive wheels can be at the front since issue 13 (`drive_position`), so the wheel parameters are named by role",
            ),
            (
                "rear_tyre_damping_ns_per_m",
                "renamed `drive_tyre_damping_ns_per_m`: the drive wheels can be at the front since issue 13 (`drive_position`), so the wheel parameters are named by role",
            ),
            (
                "rear_tyre_contact_length_m",
                "renamed `drive_tyre_contact_length_m`: the drive wheels can be at the front since issue 13 (`drive_position`), so the wheel parameters are named by role",
            ),
        ],
    };

    type Params<T: Real> = RideParams<T>;
    type Tables<T: Real> = RideTables<T>;
    type Kernel = RideKernel;

    fn defaults() -> RideParams<f64> {
        RideParams::defaults()
    }

    fn fields(p: &RideParams<f64>) -> &[f64] {
        bytemuck::cast_slice(std::slice::from_ref(p))
    }

    fn from_fields(fields: &[f64]) -> RideParams<f64> {
        bytemuck::pod_read_unaligned(bytemuck::cast_slice(fields))
    }

    fn tables<T: Real>(t: &ModelTables<T>) -> &RideTables<T> {
        match t {
            ModelTables::Ride(t) => t,
            ModelTables::Crash(_) => panic!("a crash study's tables used as the ride model's"),
        }
    }

    fn tag_tables<T: Real>(t: RideTables<T>) -> ModelTables<T> {
        ModelTables::Ride(t)
    }

    fn kernel(k: &ModelKernel) -> Option<&RideKernel> {
        match k {
            ModelKernel::Ride(k) => Some(k),
            ModelKernel::Crash(_) => None,
        }
    }

    fn tag_kernel(k: RideKernel) -> ModelKernel {
        ModelKernel::Ride(k)
    }

    /// The road file, the step guard, the design and the point set.
    fn check_study(
        study: &mut dyn StudyView,
        source: &str,
        strict: bool,
    ) -> Result<(RideTables<f64>, Vec<String>)> {
        use crate::models::ride::params::PROFILE_FILE;
        let section = if strict { "fixed." } else { "" };
        let file_possible = study.choice_codes("profile").contains(&PROFILE_FILE);
        if file_possible && study.file("profile_file").is_none() {
            return Err(Error::input(
                source,
                format!("{section}profile"),
                "profile = \"file\" needs profile_file = \"ROAD.csv\" (columns x_m,left_z_m,right_z_m)",
            ));
        }
        let mut dropped = None;
        if !file_possible && study.file("profile_file").is_some() {
            if strict {
                return Err(Error::input(
                    source,
                    "fixed.profile_file",
                    "profile_file is only read when profile = \"file\"; set profile = \"file\" or remove profile_file",
                ));
            }
            study.drop_file("profile_file");
            dropped = Some(format!(
                "{source}: profile_file: not used, since profile is not \"file\"; add --set profile=file to ride over the road from the file"
            ));
        }
        let mut tables = RideTables::default();
        if let Some(path) = study.file("profile_file") {
            tables = load_road(path)?;
        }
        // The longest record: duration_s, or the road at the slowest speed
        // (the built-in roads' longest is the combined one).
        let slowest = study.smallest("speed_mps").max(1e-9);
        let duration_s = if study.largest("duration_s") > 0.0 {
            study.largest("duration_s")
        } else {
            let builtin = ["ditch_run_in_m", "ditch_width_m", "ditch_run_out_m"]
                .iter()
                .chain(&["step_run_in_m", "step_length_m", "step_run_out_m"])
                .map(|n| study.largest(n))
                .sum::<f64>()
                + study.largest("wheelbase_m");
            let file = tables
                .left_x_m
                .last()
                .copied()
                .unwrap_or(0.0)
                .max(tables.right_x_m.last().copied().unwrap_or(0.0));
            builtin.max(file) / slowest
        };
        let dt_ms = study.base_value("dt_ms");
        let steps = duration_s / (dt_ms * 1e-3);
        if steps > MAX_SCENARIO_STEPS {
            return Err(Error::input(
                source,
                format!("{section}duration_s"),
                format!(
                    "a record of up to {duration_s:.1} s at dt_ms = {dt_ms} ms is {steps:.3e} integration steps per scenario, more than the {MAX_SCENARIO_STEPS:e} allowed (a guard against runaway runs); shorten the road or duration_s, raise speed_mps, or use a larger dt_ms"
                ),
            ));
        }
        let mut warnings = study.clamp_warnings();
        warnings.extend(dropped);
        study.check_points(source, strict, &mut warnings)?;
        Ok((tables, warnings))
    }

    /// One ride scenario, as [`ride::simulate`] runs it, with its set-up's
    /// step count.
    fn simulate<T: BatchReal>(p: &RideParams<f64>, tables: &RideTables<T>) -> Simulated {
        let (setup, limits) = ride::scenario_setup(&p.cast::<T>(), tables);
        let outcome = ride::run_setup(&setup, &limits, tables, 0, &mut |_, _, _, _| {});
        Simulated {
            outputs: outcome.values().to_vec(),
            steps: u64::from(setup.steps),
        }
    }
}

impl DeviceKernel<Ride> for RideKernel {
    fn start(gpu: &Gpu) -> std::result::Result<Self, GpuError> {
        RideKernel::new(gpu)
    }

    fn batch_size(&self) -> usize {
        RideKernel::batch_size(self)
    }

    fn simulate(
        &self,
        params: &[RideParams<f64>],
        tables: &RideTables<f64>,
    ) -> std::result::Result<Vec<Simulated>, GpuError> {
        let p32: Vec<RideParams<f32>> = params.iter().map(|p| p.cast()).collect();
        let outcomes = self.simulate_with_steps(&p32, &tables.cast())?;
        Ok(outcomes
            .into_iter()
            .map(|(o, steps)| Simulated {
                outputs: o.values().to_vec(),
                steps: u64::from(steps),
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The headline outputs the registries give are those the summaries
    /// and the ranking defaults always showed, in the same order.
    #[test]
    fn headlines_are_the_summaries_outputs() {
        let crash = ModelKind::Crash.headlines();
        assert_eq!(
            crash.quantiles,
            [
                "head_excursion_m",
                "knee_excursion_m",
                "pelvis_slide_m",
                "wheelchair_travel_m",
                "head_peak_g",
                "hic15",
                "impact_speed_mps",
            ]
        );
        assert_eq!(
            crash.events,
            ["contact", "tipped_over", "ejected", "wheelie", "truncated"]
        );
        assert_eq!(
            Crash::default_rank_outputs(),
            ["head_excursion_m", "knee_excursion_m", "contact"]
        );
        let ride = ModelKind::Ride.headlines();
        assert_eq!(
            ride.quantiles,
            [
                "chest_av",
                "head_av",
                "annoyance_head_pct",
                "pitch_max_deg",
                "roll_max_deg",
                "roll_margin_deg",
                "pitch_margin_up_deg",
                "pitch_margin_down_deg",
                "wheel_load_min_n",
            ]
        );
        assert_eq!(ride.events, ["lift_off"]);
        assert_eq!(Ride::default_rank_outputs(), ["head_av", "chest_av"]);
    }

    /// Each model's parameter struct has one field per registry entry, in
    /// order, and the trait's field views round-trip.
    #[test]
    fn fields_round_trip() {
        let c = Crash::defaults();
        assert_eq!(Crash::fields(&c).len(), Crash::PARAMS.len());
        assert_eq!(Crash::from_fields(Crash::fields(&c)), c);
        let r = Ride::defaults();
        assert_eq!(Ride::fields(&r).len(), Ride::PARAMS.len());
        assert_eq!(Ride::from_fields(Ride::fields(&r)), r);
        assert_eq!(ModelKind::Ride.default_fields(), Ride::fields(&r));
    }
}
