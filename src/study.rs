//! Study files: TOML → raw serde structs → validated [`Study`].
//!
//! A study file has three sections (docs/brief.md §4) and an optional fourth:
//!
//! ```toml
//! [study]
//! name = "rail-reference"   # default: the file stem
//! model = "crash"           # default "crash"; or "ride" (docs/brief.md §3, after Luo et al.)
//! samples = 10000           # default 1000
//! sampler = "sobol"         # random | lhs | sobol (default random) | saltelli | morris
//! seed = 42                 # default 0
//! outputs = ["head_excursion_m", "contact"]   # scenarios.csv columns and summary.json
//!                                             # entries; default: every output
//! # ranking designs only (see [`Design`]):
//! replicates = 8            # saltelli: independent scrambles (default 8)
//! second_order = false      # saltelli: add the BA blocks for S2 (default false)
//! target_ci = 0.05          # saltelli: stop doubling N once every ST half-width ≤ this
//! levels = 4                # morris: grid levels (even, default 4)
//! candidates = 500          # morris: draw this many trajectories, keep the `samples` most spread
//! rank_outputs = ["head_excursion_m"]         # default head and knee excursion, contact
//!
//! [fixed]                   # parameter = value (number, true/false, choice label, CSV path)
//! pulse_peak_g = 5
//! obstacle = "table"
//!
//! [vary]                    # parameter = distribution
//! mu_seat = { dist = "uniform", min = 0.3, max = 0.6 }
//!
//! [groups]                  # ranking designs: factors moved and ranked together
//! frictions = ["mu_seat", "mu_backrest"]
//! ```
//!
//! Parsing ([`RawFile`]) only checks TOML syntax and collects every key in
//! document order; [`Study::from_file`] then validates everything against the
//! parameter registry in one step, so every error names the file, the dotted
//! field and the allowed values. Varied parameters become the dimensions of
//! the study's [`PointSet`] in the order they appear in `[vary]`.
//!
//! The study is written once for both models ([`Model`]): it keeps the base
//! parameters as fields ([`Study::base`]) and the tables tagged with the
//! model ([`Study::tables()`]); [`Study::scenario_at`] and [`Study::nominal`]
//! make the model's parameter struct, and the model's own cross-parameter
//! rules are its [`Model::check_study`].

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result, did_you_mean};
use crate::models::{Crash, Model, ModelTables, Ride, StudyView};
use crate::registry::{Kind, OutputKind, OutputSpec, ParamSpec};
use crate::sampling::dist::Distribution;
use crate::sampling::space::{self, Ordered, Space, as_number, quoted, type_name};
use crate::sampling::{PointSet, Sampler, SamplingError};

pub use crate::models::MAX_SCENARIO_STEPS;
/// Which model a study runs (see [`crate::models`]).
pub use crate::models::ModelKind;

pub mod design;
pub use crate::models::files::{load_road, load_table};
use design::GivenDesign;

/// How a study lays out its scenarios.
///
/// `Points` is the Monte Carlo study of [`Study::sampler`]; the other two are
/// the ranking designs of [`crate::sensitivity`], run by
/// [`crate::ranking`]: `samples` is then the number of base rows N
/// (Saltelli: each gives k + 2 scenarios, 2k + 2 with second order, in each
/// of the `replicates` independent scrambles) or of trajectories (Morris:
/// k + 1 scenarios each).
#[derive(Clone, Debug, PartialEq)]
pub enum Design {
    Points,
    Saltelli(SaltelliSettings),
    Morris(MorrisSettings),
}

/// The `[study]` options of `sampler = "saltelli"`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SaltelliSettings {
    /// Independent Owen scrambles (replicate m has seed `seed + m`): the
    /// Student-t intervals over them are honest under QMC.
    pub replicates: u64,
    /// Whether to add the BA blocks (second-order indices).
    pub second_order: bool,
    /// The stopping rule: double N from [`TARGET_N_START`] until every ST
    /// interval's half-width of every ranked output is at most this
    /// (`samples` is then the most N may reach).
    pub target_ci: Option<f64>,
}

/// The `[study]` options of `sampler = "morris"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MorrisSettings {
    /// Grid levels p (even): each step moves a factor by p / (2(p − 1)).
    pub levels: u32,
    /// Campolongo et al. (2007) spread optimisation: draw this many
    /// trajectories and keep the `samples` most spread; `None`: no selection.
    pub candidates: Option<u64>,
}

/// Default independent scrambles of a Saltelli study. Eight: the interval's
/// Student-t factor is t(0.975, 7) = 2.36 against 3.18 at four (for the
/// same total of scenarios the half-width is proportional to it), the
/// standard deviation over the replicates rests on 7 degrees of freedom,
/// and each replicate stays large enough (N per replicate) to be a
/// scrambled net of its own.
pub const DEFAULT_REPLICATES: u64 = 8;
/// Default Morris grid levels.
pub const DEFAULT_MORRIS_LEVELS: u32 = 4;
/// Default base rows of a Saltelli study (a power of two).
pub const DEFAULT_SALTELLI_SAMPLES: u64 = 1024;
/// Default trajectories of a Morris study.
pub const DEFAULT_MORRIS_SAMPLES: u64 = 100;
/// The first N of the `target_ci` doubling.
pub const TARGET_N_START: u64 = 256;
/// One varied parameter: a dimension of the study's point set.
#[derive(Clone, Debug)]
pub struct Varied {
    /// Registry name.
    pub name: &'static str,
    /// Index into the model's parameters ([`ModelKind::params`],
    /// [`Model::PARAMS`]) = field position in the model's parameter struct
    /// ([`Model::Params`]).
    pub field: usize,
    spec: &'static ParamSpec,
    pub dist: Distribution,
    /// For `choice`: the registry code of each of the distribution's values
    /// (the distribution's quantile is an index into its own `values`).
    codes: Option<Vec<f64>>,
    /// `Some(p)`: the distribution (normal, lognormal) reaches beyond the
    /// parameter's valid range, with probability `p` ≤
    /// [`MAX_CLAMP_PROBABILITY`], and values out there are clamped to the
    /// range. `None`: every value lies within the range.
    pub clamp: Option<f64>,
    /// The distribution as written, for summary.json.
    written: serde_json::Value,
    /// Set by a design the user brings ([`Study::with_design`]): the
    /// "coordinate" is the value itself, checked when the design was read.
    given: bool,
}

impl Varied {
    /// The registry entry of this parameter.
    pub fn spec(&self) -> &'static ParamSpec {
        self.spec
    }

    /// Maps a coordinate `u` in (0, 1) to the value stored in the model's
    /// parameter struct (booleans 0/1, choices as their registry index).
    pub fn value(&self, u: f64) -> f64 {
        self.sample(u).0
    }

    /// [`Varied::value`], and whether it was clamped into the valid range.
    pub fn sample(&self, u: f64) -> (f64, bool) {
        if self.given {
            return (u, false);
        }
        let q = self.dist.quantile(u);
        match &self.codes {
            Some(codes) => (codes[(q.max(0.0) as usize).min(codes.len() - 1)], false),
            None if self.clamp.is_some() => {
                let spec = self.spec();
                let x = q.clamp(spec.min, spec.max);
                (x, x != q)
            }
            None => (q, false),
        }
    }

    /// The distribution as written in the study file (JSON).
    pub fn written(&self) -> &serde_json::Value {
        &self.written
    }

    /// Whether the values come from a design the user brought
    /// ([`Study::with_design`]), not from [`Varied::dist`].
    pub fn is_given(&self) -> bool {
        self.given
    }
}

/// `[report]` of a study file: what the report draws beyond its defaults.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportSpec {
    /// Design-space maps: pairs of varied real parameters (x, y).
    pub maps: Vec<(String, String)>,
    /// The limit each named output's map marks with a contour: an event's
    /// probability, or a real output's 95th percentile, in its unit.
    pub limits: Vec<(String, f64)>,
}

impl ReportSpec {
    /// summary.json's `report` object; `None` when the study has no
    /// `[report]` (so earlier runs' summaries are unchanged).
    pub fn to_json(&self) -> Option<serde_json::Value> {
        if self.maps.is_empty() && self.limits.is_empty() {
            return None;
        }
        let limits: serde_json::Map<String, serde_json::Value> = self
            .limits
            .iter()
            .map(|(k, v)| (k.clone(), serde_json::json!(v)))
            .collect();
        Some(serde_json::json!({
            "maps": self.maps.iter().map(|(x, y)| [x, y]).collect::<Vec<_>>(),
            "limits": limits,
        }))
    }
}

/// A validated study.
#[derive(Clone, Debug)]
pub struct Study {
    pub name: String,
    pub model: ModelKind,
    pub samples: u64,
    /// The point sampler of a `Points` design (a Saltelli design's base is
    /// scrambled Sobol'; Morris does not use it).
    pub sampler: Sampler,
    /// Monte Carlo points, or a ranking design.
    pub design: Design,
    pub seed: u64,
    /// Selected outputs: indices into the model's outputs
    /// ([`ModelKind::outputs`]), in the order given.
    pub outputs: Vec<usize>,
    /// Ranking designs: the outputs to rank the factors by (indices into
    /// [`ModelKind::outputs`], real or boolean); empty for `Points`.
    pub rank_outputs: Vec<usize>,
    /// The model's defaults overridden by `[fixed]` (and `--set`): one f64
    /// per [`ModelKind::params`] entry, in struct order. Every use but the
    /// simulation is by field (`[vary]`, `[fixed]`, `--set`, summary.json),
    /// so the study keeps the fields; [`Study::base_params`] and
    /// [`Study::scenario_at`] make the model's parameter struct of them.
    pub base: Vec<f64>,
    /// Varied parameters, in `[vary]` order.
    pub varied: Vec<Varied>,
    /// `[groups]`: name and member names of each group of more than one
    /// factor (or renamed), in file order; see [`Study::factor_groups`].
    pub groups: Vec<(String, Vec<String>)>,
    /// The model's tables, loaded from its files (crash: `pulse_file`,
    /// `obstacle_law_file`; ride: `profile_file`), tagged with the model;
    /// [`Study::tables()`] gives the model's own type.
    pub tables: ModelTables<f64>,
    pub pulse_file: Option<PathBuf>,
    pub obstacle_law_file: Option<PathBuf>,
    pub profile_file: Option<PathBuf>,
    /// Where the study came from (for messages and the manifest).
    pub source: String,
    /// `[report]`: the design-space maps the report draws, and the limits
    /// their contours mark.
    pub report: ReportSpec,
    /// Things worth telling the user that do not stop the study (clamped
    /// distributions, settings that are not used), each a line starting
    /// with the source; `run` and `simulate` print them as `warning: ...`.
    pub warnings: Vec<String>,
    /// The design the user brought, if any ([`Study::with_design`]): its
    /// rows are the scenarios, its columns the varied parameters.
    pub given: Option<std::sync::Arc<GivenDesign>>,
}

/// The largest probability of a distribution's values lying outside its
/// parameter's valid range that a study accepts (those values are clamped
/// to the range); above it the study is rejected.
pub const MAX_CLAMP_PROBABILITY: f64 = 1e-3;

/// Which varied parameters a scenario clamped: bit `k` for `varied[k]`.
pub type ClampMask = u128;

// Every parameter is varied at most once, so a mask bit per varied one fits.
const _: () = {
    let mut k = 0;
    while k < ModelKind::ALL.len() {
        assert!(ModelKind::ALL[k].params().len() <= ClampMask::BITS as usize);
        k += 1;
    }
};

impl Study {
    /// The nominal study: every parameter at its default, nothing varied,
    /// one sample. What `chairsim simulate` runs without a study file.
    pub fn from_defaults() -> Self {
        Study {
            name: "defaults".to_string(),
            model: ModelKind::Crash,
            samples: 1,
            sampler: Sampler::Random,
            design: Design::Points,
            seed: 0,
            outputs: (0..ModelKind::Crash.outputs().len()).collect(),
            rank_outputs: Vec::new(),
            base: ModelKind::Crash.default_fields(),
            varied: Vec::new(),
            groups: Vec::new(),
            report: ReportSpec::default(),
            tables: ModelKind::Crash.default_tables(),
            pulse_file: None,
            obstacle_law_file: None,
            profile_file: None,
            source: "defaults".to_string(),
            warnings: Vec::new(),
            given: None,
        }
    }

    /// The study that evaluates `design`: one scenario per row, in row
    /// order, each the study's base (defaults, `[fixed]`) with the row's
    /// values; the design's columns are the varied parameters. Only for a
    /// Monte Carlo study (a ranking design makes its own rows), and every
    /// parameter the study varies must be a column (else it would
    /// silently stay at its base value).
    pub fn with_design(&self, design: GivenDesign) -> Result<Study> {
        let err = |m: String| Error::input(&design.file, "design", m);
        if self.is_ranking() {
            return Err(err(format!(
                "{} is a {} study, which makes its own rows; a design runs with a Monte Carlo study (or none of [vary])",
                self.source,
                self.sampler_name()
            )));
        }
        if let Some(v) = self
            .varied
            .iter()
            .find(|v| !design.columns.iter().any(|c| c.name == v.name))
        {
            return Err(err(format!(
                "has no column `{}`, which {} varies: add the column, or set the parameter in [fixed]",
                v.name, self.source
            )));
        }
        let mut study = self.clone();
        study.varied = design
            .columns
            .iter()
            .map(|&spec| {
                let field = self
                    .field_index(spec.name)
                    .expect("design columns are the model's parameters");
                // Not how the values were drawn (the design decides them) but
                // what they range over, for the report and `rank`, which read
                // the kind of each factor from its distribution: a real over
                // its valid range, a boolean, a choice of the model's labels
                // (the values are their indices).
                let dist = match spec.kind {
                    Kind::Bool => Distribution::Bernoulli { p: 0.5 },
                    Kind::Choice(labels) => Distribution::Choice {
                        values: labels.iter().map(|l| l.to_string()).collect(),
                        weights: Vec::new(),
                    },
                    Kind::Real | Kind::Path => Distribution::Uniform {
                        min: spec.min,
                        max: spec.max,
                    },
                };
                let written = match &dist {
                    Distribution::Bernoulli { p } => {
                        serde_json::json!({ "dist": "bernoulli", "p": p })
                    }
                    Distribution::Choice { values, .. } => {
                        serde_json::json!({ "dist": "choice", "values": values })
                    }
                    _ => serde_json::json!({ "dist": "uniform", "min": spec.min, "max": spec.max }),
                };
                Varied {
                    name: spec.name,
                    field,
                    spec,
                    dist,
                    codes: None,
                    clamp: None,
                    written,
                    given: true,
                }
            })
            .collect();
        study.samples = design.rows();
        study.given = Some(std::sync::Arc::new(design));
        Ok(study)
    }

    /// [`Study::from_defaults`] for a model: `simulate --model ride`.
    pub fn from_defaults_for(model: ModelKind) -> Self {
        let mut s = Self::from_defaults();
        s.set_model(model);
        s
    }

    /// Makes this a study of `model` with its defaults: every parameter,
    /// the tables and the outputs (before `[fixed]` and `[vary]`).
    fn set_model(&mut self, model: ModelKind) {
        self.model = model;
        self.base = model.default_fields();
        self.tables = model.default_tables();
        self.outputs = (0..model.outputs().len()).collect();
    }

    /// Reads and validates a study file. Relative paths inside it are
    /// resolved against its directory.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::limits::read_input_text(path)?;
        // "" for a bare file name: relative paths then stay as written.
        let dir = path.parent().unwrap_or(Path::new(""));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".to_string());
        Self::from_toml_str(&text, &path.display().to_string(), dir, &stem)
    }

    /// Parses and validates study text. `source` names it in errors, `dir`
    /// resolves relative file paths, `stem` is the default study name.
    pub fn from_toml_str(text: &str, source: &str, dir: &Path, stem: &str) -> Result<Self> {
        let raw: RawFile = toml::from_str(text).map_err(|e| Error::Toml {
            path: PathBuf::from(source),
            source: e,
        })?;
        let has_groups = raw.groups.is_some();
        let cx = Cx { source, dir };
        let mut study = cx.validate(raw, stem)?;
        if has_groups {
            // The space parser validates `[groups]` against `[vary]` exactly
            // as for `sa` space files (a study file is a space file).
            let space = Space::from_toml_str(text, source)?;
            study.groups = space
                .groups
                .iter()
                .filter(|g| g.members.len() > 1 || g.name != space.factors[g.members[0]].name)
                .map(|g| {
                    let names = g.members.iter().map(|&i| space.factors[i].name.clone());
                    (g.name.clone(), names.collect())
                })
                .collect();
            if !study.is_ranking() {
                study.warnings.push(format!(
                    "{source}: groups: only the saltelli and morris designs move and rank factors in groups; this study's sampler is \"{}\", so [groups] is not used",
                    study.sampler_name()
                ));
            }
            // The designs are built with the groups now known.
            let mut warnings = Vec::new();
            study.check_design(source, true, &mut warnings)?;
        }
        Ok(study)
    }

    /// The groups the ranking designs move and rank together: every varied
    /// parameter in exactly one, ordered by first member (indices into
    /// `varied`, increasing); a parameter outside `[groups]` is a group of
    /// its own named after it.
    pub fn factor_groups(&self) -> Vec<(String, Vec<usize>)> {
        let mut out: Vec<(String, Vec<usize>)> = Vec::new();
        for (i, v) in self.varied.iter().enumerate() {
            match self
                .groups
                .iter()
                .find(|(_, m)| m.iter().any(|n| n == v.name))
            {
                Some((name, members)) => {
                    if out.iter().any(|(n, _)| n == name) {
                        continue;
                    }
                    let idx = self
                        .varied
                        .iter()
                        .enumerate()
                        .filter(|(_, w)| members.iter().any(|n| n == w.name))
                        .map(|(j, _)| j)
                        .collect();
                    out.push((name.clone(), idx));
                }
                None => out.push((v.name.to_string(), vec![i])),
            }
        }
        out
    }

    /// The group memberships as the designs take them ([`Study::factor_groups`]).
    pub fn group_members(&self) -> Vec<Vec<usize>> {
        self.factor_groups().into_iter().map(|(_, m)| m).collect()
    }

    /// The number of point-set dimensions (varied parameters).
    pub fn dims(&self) -> usize {
        self.varied.len()
    }

    /// The study's point set.
    pub fn point_set(&self) -> std::result::Result<PointSet, SamplingError> {
        self.point_set_for(self.samples, self.seed)
    }

    /// The point set with `samples` and `seed` overridden (`--samples`,
    /// `--seed`).
    pub fn point_set_for(
        &self,
        samples: u64,
        seed: u64,
    ) -> std::result::Result<PointSet, SamplingError> {
        PointSet::new(self.sampler, self.varied.len() as u32, samples, seed)
    }

    /// Scenario `index` of the study: point `index` of its point set, each
    /// coordinate mapped through its distribution's quantile onto the base
    /// parameters. `scratch` must hold at least [`Study::dims`] values.
    ///
    /// Builds the point set on every call (cheap); a loop over many
    /// scenarios should build it once and call [`Study::scenario_in`].
    /// Panics if `index >= samples`.
    pub fn scenario<M: Model>(&self, index: u64, scratch: &mut [f64]) -> M::Params<f64> {
        let points = self
            .point_set()
            .expect("a validated study has a valid point set");
        self.scenario_in::<M>(&points, index, scratch)
    }

    /// [`Study::scenario`] with an explicit point set (for `--samples` /
    /// `--seed` overrides; build it once with [`Study::point_set_for`]).
    pub fn scenario_in<M: Model>(
        &self,
        points: &PointSet,
        index: u64,
        scratch: &mut [f64],
    ) -> M::Params<f64> {
        self.scenario_with_clamps::<M>(points, index, scratch).0
    }

    /// [`Study::scenario_in`], with the varied parameters whose value was
    /// clamped into the valid range (see [`Varied::clamp`]).
    pub fn scenario_with_clamps<M: Model>(
        &self,
        points: &PointSet,
        index: u64,
        scratch: &mut [f64],
    ) -> (M::Params<f64>, ClampMask) {
        let u = &mut scratch[..self.varied.len()];
        if !u.is_empty() {
            points.point(index, u);
        }
        self.scenario_at::<M>(u)
    }

    /// The scenario at the unit point `u` (one coordinate per varied
    /// parameter, in `[vary]` order), each mapped through its distribution
    /// ([`Varied::sample`]) onto the base parameters, and the varied
    /// parameters whose value was clamped. What the ranking designs use.
    /// `M` is the study's model (checked in debug builds).
    pub fn scenario_at<M: Model>(&self, u: &[f64]) -> (M::Params<f64>, ClampMask) {
        debug_assert_eq!(self.model, M::KIND);
        let mut fields = self.base.clone();
        let clamped = self.apply_point(u, &mut fields);
        (M::from_fields(&fields), clamped)
    }

    /// Writes each varied parameter's value at `u` into its field of the
    /// model's parameter struct (as a slice); returns the clamp mask.
    fn apply_point(&self, u: &[f64], fields: &mut [f64]) -> ClampMask {
        assert_eq!(
            u.len(),
            self.varied.len(),
            "one coordinate per varied parameter"
        );
        let mut clamped: ClampMask = 0;
        for (k, (v, &x)) in self.varied.iter().zip(u).enumerate() {
            let (value, was_clamped) = v.sample(x);
            fields[v.field] = value;
            clamped |= ClampMask::from(was_clamped) << k;
        }
        clamped
    }

    /// The model's base parameters as a slice, one f64 per
    /// [`ModelKind::params`] entry.
    pub fn base_fields(&self) -> &[f64] {
        &self.base
    }

    /// The base parameters as the model's parameter struct (`M` is the
    /// study's model).
    pub fn base_params<M: Model>(&self) -> M::Params<f64> {
        debug_assert_eq!(self.model, M::KIND);
        M::from_fields(&self.base)
    }

    /// The study's tables as the model's type (`M` is the study's model;
    /// panics otherwise).
    pub fn tables<M: Model>(&self) -> &M::Tables<f64> {
        M::tables(&self.tables)
    }

    /// The model's outputs ([`Study::outputs`] indexes them).
    pub fn output_specs(&self) -> &'static [OutputSpec] {
        self.model.outputs()
    }

    /// A base parameter's value by name (the study's model).
    fn base_get(&self, name: &str) -> Option<f64> {
        self.field_index(name).map(|i| self.base[i])
    }

    /// A numeric parameter's position in [`Study::base`].
    fn field_index(&self, name: &str) -> Option<usize> {
        self.model.params().iter().position(|s| s.name == name)
    }

    /// The sampler's name as a study file writes it: "saltelli" and
    /// "morris" for the ranking designs.
    pub fn sampler_name(&self) -> &'static str {
        if self.given.is_some() {
            return "design";
        }
        match self.design {
            Design::Points => self.sampler.name(),
            Design::Saltelli(_) => "saltelli",
            Design::Morris(_) => "morris",
        }
    }

    /// A fingerprint (16 hex digits) of everything in the validated study
    /// that decides a run's rows and summary: name, model, sampler and
    /// design, outputs, every base parameter, every varied distribution and
    /// the loaded tables. Not the file's path, its warnings, or `samples`
    /// and `seed` (a run records those after `--samples`/`--seed`). Shard
    /// sidecars and checkpoints carry it, so that `merge` and `--resume`
    /// refuse pieces of another study. FNV-1a over the `Debug` text, which
    /// prints every f64 exactly: stable within one chairsim build (the
    /// version is checked beside it).
    pub fn fingerprint(&self) -> String {
        let mut s = self.clone();
        s.source.clear();
        s.warnings.clear();
        s.samples = 0;
        s.seed = 0;
        s.pulse_file = None;
        s.obstacle_law_file = None;
        s.profile_file = None;
        let text = format!("{s:?}");
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// Whether the study is a ranking design (saltelli or morris).
    pub fn is_ranking(&self) -> bool {
        self.design != Design::Points
    }

    /// The nominal scenario: base parameters with every varied parameter at
    /// its distribution's median (quantile 0.5; for bernoulli and choice the
    /// category the 0.5 quantile falls in). `M` is the study's model.
    pub fn nominal<M: Model>(&self) -> M::Params<f64> {
        debug_assert_eq!(self.model, M::KIND);
        let mut fields = self.base.clone();
        for v in &self.varied {
            fields[v.field] = v.value(0.5);
        }
        M::from_fields(&fields)
    }

    /// Applies `--set NAME=VALUE` overrides, parsed by the parameter's kind
    /// (numbers, `true`/`false`, choice labels, file paths relative to the
    /// working directory) and validated like `[fixed]`, with the source
    /// named `--set`. A parameter that the study varies is fixed instead.
    pub fn apply_overrides<'a>(&mut self, sets: impl IntoIterator<Item = &'a str>) -> Result<()> {
        const SRC: &str = "--set";
        let mut any = false;
        for assignment in sets {
            any = true;
            let Some((name, value)) = assignment.split_once('=') else {
                return Err(Error::input(
                    SRC,
                    assignment,
                    "expected NAME=VALUE, e.g. --set mu_seat=0.3",
                ));
            };
            let (name, value) = (name.trim(), value.trim());
            let spec = lookup_param(self.model, SRC, name, name)?;
            let parsed = match spec.kind {
                Kind::Real => match value.parse::<f64>() {
                    Ok(v) => ParamValue::Number(check_real(self.model, SRC, name, spec, v)?),
                    Err(_) => {
                        return Err(Error::input(
                            SRC,
                            name,
                            format!(
                                "expected a number from {}, found `{value}`",
                                spec.allowed_text()
                            ),
                        ));
                    }
                },
                Kind::Bool => match value {
                    "true" => ParamValue::Number(1.0),
                    "false" => ParamValue::Number(0.0),
                    _ => {
                        return Err(Error::input(
                            SRC,
                            name,
                            format!("expected true or false, found `{value}`"),
                        ));
                    }
                },
                Kind::Choice(values) => {
                    ParamValue::Number(check_choice(SRC, name, spec, values, value)?)
                }
                Kind::Path => ParamValue::Path(check_path(SRC, name, Path::new(""), value)?),
            };
            self.varied.retain(|v| v.name != spec.name);
            self.set_value(spec, parsed);
        }
        if any {
            self.finish(SRC, false)?;
        }
        Ok(())
    }

    fn set_value(&mut self, spec: &ParamSpec, value: ParamValue) {
        match value {
            ParamValue::Number(v) => {
                let i = self
                    .field_index(spec.name)
                    .expect("non-path parameters are in the model's registry");
                self.base[i] = v;
            }
            ParamValue::Path(p) => match spec.name {
                "pulse_file" => self.pulse_file = Some(p),
                "obstacle_law_file" => self.obstacle_law_file = Some(p),
                "profile_file" => self.profile_file = Some(p),
                other => unreachable!("unknown path parameter {other}"),
            },
        }
    }

    /// Cross-parameter checks and table loading, after every value is in:
    /// the model's rules ([`Model::check_study`]), which include the shared
    /// ones ([`Study::clamp_warnings`], [`Study::check_points`]).
    /// `strict`: a table file that the model never reads is an error (study
    /// files); otherwise it is dropped (`--set pulse_shape=...`).
    fn finish(&mut self, source: &str, strict: bool) -> Result<()> {
        match self.model {
            ModelKind::Crash => self.finish_model::<Crash>(source, strict),
            ModelKind::Ride => self.finish_model::<Ride>(source, strict),
        }
    }

    /// [`Study::finish`] for the study's model `M`.
    fn finish_model<M: Model>(&mut self, source: &str, strict: bool) -> Result<()> {
        let (tables, warnings) = M::check_study(self, source, strict)?;
        self.tables = M::tag_tables(tables);
        self.warnings = warnings;
        Ok(())
    }

    /// A warning for each varied parameter whose distribution is clamped.
    fn clamp_warnings(&self) -> Vec<String> {
        let mut warnings = Vec::new();
        for v in &self.varied {
            if let Some(p) = v.clamp.filter(|&p| p > 0.0) {
                let spec = v.spec();
                warnings.push(format!(
                    "{}: {}: {} puts {p:.1e} of its mass outside {} {}; samples there are clamped",
                    self.source,
                    v.name,
                    v.dist.name(),
                    spec.allowed_text(),
                    unit_text(spec)
                ));
            }
        }
        warnings
    }

    /// Whether the design and the point set can be built (both models), with
    /// the design's warnings.
    fn check_points(&self, source: &str, strict: bool, warnings: &mut Vec<String>) -> Result<()> {
        self.check_design(source, strict, warnings)?;
        if let Err(e) = self.point_set() {
            let field = match e {
                SamplingError::TooManyDimensions { .. } => "vary",
                _ => "study.samples",
            };
            let field = if strict { field } else { "--set" };
            return Err(Error::input(source, field, e.to_string()));
        }
        Ok(())
    }

    /// Whether the ranking design can be built, with its warnings.
    fn check_design(&self, source: &str, strict: bool, warnings: &mut Vec<String>) -> Result<()> {
        let field = |f: &str| {
            if strict {
                f.to_string()
            } else {
                "--set".to_string()
            }
        };
        if self.design == Design::Points {
            return Ok(());
        }
        if self.varied.is_empty() {
            return Err(Error::input(
                source,
                field("vary"),
                format!(
                    "sampler \"{}\" ranks the [vary] parameters; vary at least one",
                    self.sampler_name()
                ),
            ));
        }
        match self.design {
            Design::Points => Ok(()),
            Design::Saltelli(_) => {
                let k = self.varied.len();
                // The design's base, on which the Saltelli design of the
                // analysis is built (and fails exactly when it fails): a
                // scrambled Sobol' set of 2k dimensions.
                if let Err(e) =
                    PointSet::new(Sampler::Sobol, (2 * k) as u32, self.samples, self.seed)
                {
                    let f = match e {
                        SamplingError::TooManyDimensions { .. } => "vary",
                        _ => "study.samples",
                    };
                    return Err(Error::input(
                        source,
                        field(f),
                        format!(
                            "the Saltelli design's base has 2k = {} dimensions: {e}",
                            2 * k
                        ),
                    ));
                }
                if !self.samples.is_power_of_two() {
                    warnings.push(format!(
                        "{}: study.samples = {} is not a power of two: the Saltelli base is a scrambled Sobol' net only at powers of two ({} is the next)",
                        self.source,
                        self.samples,
                        self.samples.next_power_of_two()
                    ));
                }
                Ok(())
            }
            Design::Morris(m) => {
                let p = m.levels;
                let grid = |l: u32| f64::from(l) / f64::from(p - 1);
                for v in &self.varied {
                    let (lo, hi) = v.dist.support();
                    if !(lo.is_finite() && hi.is_finite()) {
                        return Err(Error::input(
                            source,
                            field(&format!("vary.{}", v.name)),
                            format!(
                                "Morris levels include both ends of the distribution (u = 0 and 1), but {} is unbounded; use truncnormal with finite min and max, uniform or triangular",
                                v.dist.name()
                            ),
                        ));
                    }
                    // A discrete factor must change value at every step of
                    // the grid (level l ↔ l + p/2), or its effect is 0 by
                    // construction and the sample file cannot show the move.
                    for l in 0..p / 2 {
                        let (a, b) = (v.value(grid(l)), v.value(grid(l + p / 2)));
                        if a == b {
                            let spec = v.spec();
                            return Err(Error::input(
                                source,
                                field(&format!("vary.{}", v.name)),
                                format!(
                                    "with levels = {p}, a Morris step from u = {:.3} to {:.3} leaves {} at {}: its probabilities put both grid levels in one category; give a bernoulli p = 0.5 or a choice equal weights",
                                    grid(l),
                                    grid(l + p / 2),
                                    v.name,
                                    param_text(spec, a)
                                ),
                            ));
                        }
                    }
                }
                Ok(())
            }
        }
    }

    /// The varied parameter `name`, if it is varied.
    fn varied_named(&self, name: &str) -> Option<&Varied> {
        self.varied.iter().find(|v| v.name == name)
    }

    /// The registry codes a choice (or boolean) parameter can take: its
    /// distribution's values when varied, else its base value.
    fn choice_codes(&self, name: &str) -> Vec<u32> {
        match self.varied_named(name) {
            Some(v) => match &v.codes {
                Some(codes) => codes.iter().map(|&c| c as u32).collect(),
                None => vec![0, 1],
            },
            None => vec![self.base_get(name).expect("a registered parameter").round() as u32],
        }
    }

    /// The largest value a real parameter takes: its base value, or the top
    /// of its distribution's values within the valid range when varied.
    fn largest(&self, name: &str) -> f64 {
        match self.varied_named(name) {
            Some(v) => v.dist.support().1.min(v.spec().max),
            None => self.base_get(name).expect("a registered parameter"),
        }
    }

    /// The smallest value a real parameter takes (see [`Study::largest`]).
    fn smallest(&self, name: &str) -> f64 {
        match self.varied_named(name) {
            Some(v) => v.dist.support().0.max(v.spec().min),
            None => self.base_get(name).expect("a registered parameter"),
        }
    }

    /// Every base parameter as a JSON object (labels for choices, booleans
    /// for bools), plus the file parameters in use.
    pub fn base_json(&self) -> serde_json::Value {
        let mut map = serde_json::Map::new();
        for (spec, &v) in self.model.params().iter().zip(self.base_fields()) {
            map.insert(spec.name.to_string(), param_json(spec, v));
        }
        for (name, path) in [
            ("pulse_file", &self.pulse_file),
            ("obstacle_law_file", &self.obstacle_law_file),
            ("profile_file", &self.profile_file),
        ] {
            if let Some(p) = path {
                map.insert(name.to_string(), p.display().to_string().into());
            }
        }
        serde_json::Value::Object(map)
    }
}

impl StudyView for Study {
    fn is_varied(&self, name: &str) -> bool {
        self.varied_named(name).is_some()
    }

    fn base_value(&self, name: &str) -> f64 {
        self.base_get(name).expect("a registered parameter")
    }

    fn choice_codes(&self, name: &str) -> Vec<u32> {
        Study::choice_codes(self, name)
    }

    fn largest(&self, name: &str) -> f64 {
        Study::largest(self, name)
    }

    fn smallest(&self, name: &str) -> f64 {
        Study::smallest(self, name)
    }

    fn file(&self, name: &str) -> Option<&Path> {
        match name {
            "pulse_file" => self.pulse_file.as_deref(),
            "obstacle_law_file" => self.obstacle_law_file.as_deref(),
            "profile_file" => self.profile_file.as_deref(),
            other => unreachable!("unknown path parameter {other}"),
        }
    }

    fn drop_file(&mut self, name: &str) {
        match name {
            "pulse_file" => self.pulse_file = None,
            "obstacle_law_file" => self.obstacle_law_file = None,
            "profile_file" => self.profile_file = None,
            other => unreachable!("unknown path parameter {other}"),
        }
    }

    fn clamp_warnings(&self) -> Vec<String> {
        Study::clamp_warnings(self)
    }

    fn check_points(&self, source: &str, strict: bool, warnings: &mut Vec<String>) -> Result<()> {
        Study::check_points(self, source, strict, warnings)
    }
}

/// An output of any model by name, the first model's first (the
/// registries share only `status`, a label in each).
pub fn output_spec_named(name: &str) -> Option<&'static OutputSpec> {
    ModelKind::ALL
        .iter()
        .flat_map(|k| k.outputs())
        .find(|o| o.name == name)
}

/// A parameter's stored value as a user writes it: a number, `true`/`false`,
/// or a choice label.
pub fn param_text(spec: &ParamSpec, v: f64) -> String {
    match spec.kind {
        Kind::Real | Kind::Path => format!("{v}"),
        Kind::Bool => (v != 0.0).to_string(),
        Kind::Choice(values) => values
            .get(v.round().max(0.0) as usize)
            .map(|s| s.to_string())
            .unwrap_or_else(|| format!("{v}")),
    }
}

/// A parameter's stored value as JSON (number, boolean or label).
pub fn param_json(spec: &ParamSpec, v: f64) -> serde_json::Value {
    match spec.kind {
        Kind::Real | Kind::Path => serde_json::Value::from(v),
        Kind::Bool => serde_json::Value::Bool(v != 0.0),
        Kind::Choice(_) => serde_json::Value::String(param_text(spec, v)),
    }
}

// ---------------------------------------------------------------------------
// Raw form: what serde reads, before any validation.

// `Ordered`: a TOML table with its keys in document order (crate::sampling::space).

/// A study file as parsed: sections are tables; unknown sections collected.
#[derive(Debug, Deserialize)]
struct RawFile {
    #[serde(default)]
    study: Option<RawStudy>,
    /// Checked by the space parser ([`Space`]).
    #[serde(default)]
    groups: Option<Ordered>,
    #[serde(default)]
    fixed: Option<Ordered>,
    #[serde(default)]
    vary: Option<Ordered>,
    #[serde(default)]
    report: Option<Ordered>,
    #[serde(flatten)]
    other: Ordered,
}

/// `[study]` as parsed: values untyped so that type errors get our messages.
#[derive(Debug, Deserialize)]
struct RawStudy {
    name: Option<toml::Value>,
    model: Option<toml::Value>,
    samples: Option<toml::Value>,
    sampler: Option<toml::Value>,
    seed: Option<toml::Value>,
    outputs: Option<toml::Value>,
    replicates: Option<toml::Value>,
    second_order: Option<toml::Value>,
    target_ci: Option<toml::Value>,
    levels: Option<toml::Value>,
    candidates: Option<toml::Value>,
    rank_outputs: Option<toml::Value>,
    #[serde(flatten)]
    other: Ordered,
}

const SECTIONS: &[&str] = &["study", "fixed", "vary", "groups", "report"];
const REPORT_KEYS: &[&str] = &["maps", "limits"];
/// The most maps a `[report]` may ask for (each is a chart per output).
pub const MAX_REPORT_MAPS: usize = 16;
/// The limit an event's map marks when `[report] limits` names none:
/// P(event) = 5 %.
pub const DEFAULT_EVENT_LIMIT: f64 = 0.05;
const STUDY_KEYS: &[&str] = &[
    "name",
    "model",
    "samples",
    "sampler",
    "seed",
    "outputs",
    "replicates",
    "second_order",
    "target_ci",
    "levels",
    "candidates",
    "rank_outputs",
];
/// The ranking designs' sampler names (beside [`Sampler::ALL`]).
const DESIGN_SAMPLERS: &[&str] = &["saltelli", "morris"];
const DEFAULT_SAMPLES: u64 = 1000;

enum ParamValue {
    Number(f64),
    Path(PathBuf),
}

/// Validation context: the source's name and the directory paths resolve in.
struct Cx<'a> {
    source: &'a str,
    dir: &'a Path,
}

fn lookup_param(
    model: ModelKind,
    source: &str,
    field: &str,
    name: &str,
) -> Result<&'static ParamSpec> {
    model.spec(name).ok_or_else(|| {
        if let Some(why) = model.removed_param(name) {
            return Error::input(
                source,
                field,
                format!("`{name}` is no longer a {} parameter: {why}", model.name()),
            );
        }
        let cmd = model.registry().params_command;
        Error::input(
            source,
            field,
            format!(
                "unknown {} parameter `{name}` (see `{cmd}`){}",
                model.name(),
                did_you_mean(name, model.param_names().into_iter())
            ),
        )
    })
}

fn check_real(
    model: ModelKind,
    source: &str,
    field: &str,
    spec: &ParamSpec,
    v: f64,
) -> Result<f64> {
    if !v.is_finite() {
        return Err(Error::input(
            source,
            field,
            format!(
                "must be a finite number from {}, found {v}",
                spec.allowed_text()
            ),
        ));
    }
    if v < spec.min || v > spec.max {
        return Err(Error::input(
            source,
            field,
            format!(
                "{v} is out of range: allowed {} {} (typical {})",
                spec.allowed_text(),
                unit_text(spec),
                spec.typical_text()
            ),
        ));
    }
    // The model's own rules (the crash model's step and injury bin).
    (model.registry().check_value)(source, field, spec, v)?;
    Ok(v)
}

fn unit_text(spec: &ParamSpec) -> &'static str {
    if spec.unit == "-" {
        "(dimensionless)"
    } else {
        spec.unit
    }
}

fn check_choice(
    source: &str,
    field: &str,
    spec: &ParamSpec,
    values: &[&str],
    label: &str,
) -> Result<f64> {
    match values.iter().position(|v| *v == label) {
        Some(i) => Ok(i as f64),
        None => Err(Error::input(
            source,
            field,
            format!(
                "unknown value \"{label}\"; allowed {}{}",
                spec.allowed_text(),
                did_you_mean(label, values.iter().copied())
            ),
        )),
    }
}

fn check_path(source: &str, field: &str, dir: &Path, text: &str) -> Result<PathBuf> {
    if text.is_empty() {
        return Err(Error::input(
            source,
            field,
            "expected a CSV file path, found \"\"",
        ));
    }
    let given = Path::new(text);
    let path = if given.is_absolute() {
        given.to_path_buf()
    } else {
        dir.join(given)
    };
    if !path.is_file() {
        let rel = if source == "--set" {
            "relative paths are resolved against the working directory"
        } else {
            "relative paths are resolved against the study file's directory"
        };
        return Err(Error::input(
            source,
            field,
            format!("file not found: `{}` ({rel})", path.display()),
        ));
    }
    Ok(path)
}

impl Cx<'_> {
    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::input(self.source, field, message)
    }

    fn unknown_key(&self, prefix: &str, key: &str, allowed: &[&str]) -> Error {
        let list = allowed
            .iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ");
        self.err(
            format!("{prefix}{key}"),
            format!(
                "unknown key; allowed {list}{}",
                did_you_mean(key, allowed.iter().copied())
            ),
        )
    }

    fn string<'v>(&self, field: &str, v: &'v toml::Value, what: &str) -> Result<&'v str> {
        v.as_str()
            .ok_or_else(|| self.err(field, format!("expected {what}, found {}", type_name(v))))
    }

    fn validate(&self, raw: RawFile, stem: &str) -> Result<Study> {
        if let Some((key, _)) = raw.other.0.first() {
            return Err(self.err(
                key.clone(),
                format!(
                    "unknown section; allowed [study], [fixed], [vary], [groups], [report]{}",
                    did_you_mean(key, SECTIONS.iter().copied())
                ),
            ));
        }
        let mut study = Study::from_defaults();
        study.source = self.source.to_string();
        study.name = stem.to_string();
        study.samples = DEFAULT_SAMPLES;
        if let Some(s) = raw.study {
            self.study_section(s, &mut study)?;
        }
        validate_name(self.source, "study.name", &study.name)?;

        let model = study.model;
        let mut fixed_names: Vec<&'static str> = Vec::new();
        for (key, value) in raw.fixed.unwrap_or_default().0 {
            let field = format!("fixed.{key}");
            let spec = lookup_param(model, self.source, &field, &key)?;
            let v = self.fixed_value(model, &field, spec, &value)?;
            study.set_value(spec, v);
            fixed_names.push(spec.name);
        }

        for (key, value) in raw.vary.unwrap_or_default().0 {
            let field = format!("vary.{key}");
            let spec = lookup_param(model, self.source, &field, &key)?;
            if fixed_names.contains(&spec.name) {
                return Err(self.err(
                    field,
                    format!("`{key}` is in both [fixed] and [vary]; keep one"),
                ));
            }
            let varied = self.varied(model, &field, spec, &value)?;
            study.varied.push(varied);
        }
        if let Some(report) = raw.report {
            study.report = self.report_section(report, &study)?;
        }
        study.finish(self.source, true)?;
        Ok(study)
    }

    /// `[report]`: `maps = [["x", "y"], …]`, pairs of varied real
    /// parameters, and `limits = { output = value, … }`.
    fn report_section(&self, raw: Ordered, study: &Study) -> Result<ReportSpec> {
        let mut spec = ReportSpec::default();
        for (key, value) in raw.0 {
            match key.as_str() {
                "maps" => {
                    let real: Vec<&str> = study
                        .varied
                        .iter()
                        .filter(|v| {
                            !matches!(
                                v.dist,
                                Distribution::Choice { .. } | Distribution::Bernoulli { .. }
                            )
                        })
                        .map(|v| v.name)
                        .collect();
                    let allowed = if real.is_empty() {
                        "the study varies no real parameter".to_string()
                    } else {
                        format!("varied real parameters: {}", real.join(", "))
                    };
                    let maps = value.as_array().ok_or_else(|| {
                        self.err("report.maps", "expected an array of pairs, e.g. [[\"obstacle_distance_m\", \"tilt_deg\"]]")
                    })?;
                    if maps.len() > MAX_REPORT_MAPS {
                        return Err(self.err(
                            "report.maps",
                            format!("{} maps; at most {MAX_REPORT_MAPS}", maps.len()),
                        ));
                    }
                    for (i, pair) in maps.iter().enumerate() {
                        let field = format!("report.maps[{i}]");
                        let names: Vec<&str> = pair
                            .as_array()
                            .map(|a| a.iter().filter_map(toml::Value::as_str).collect())
                            .unwrap_or_default();
                        let [x, y] = names[..] else {
                            return Err(self.err(
                                field,
                                format!("expected two parameter names, e.g. [\"obstacle_distance_m\", \"tilt_deg\"]; {allowed}"),
                            ));
                        };
                        for n in [x, y] {
                            if !real.contains(&n) {
                                return Err(self.err(
                                    field,
                                    format!(
                                        "`{n}` is not a varied real parameter of this study; {allowed}{}",
                                        did_you_mean(n, real.iter().copied())
                                    ),
                                ));
                            }
                        }
                        if x == y {
                            return Err(
                                self.err(field, format!("`{x}` twice; a map needs two parameters"))
                            );
                        }
                        spec.maps.push((x.to_string(), y.to_string()));
                    }
                }
                "limits" => {
                    let table = value.as_table().ok_or_else(|| {
                        self.err(
                            "report.limits",
                            "expected a table, e.g. { contact = 0.05, head_excursion_m = 0.6 }",
                        )
                    })?;
                    for (name, v) in table {
                        let field = format!("report.limits.{name}");
                        let out = study
                            .model
                            .outputs()
                            .iter()
                            .find(|o| o.name == name)
                            .ok_or_else(|| {
                                self.err(
                                &field,
                                format!(
                                    "not an output of the {} model (chairsim outputs lists them){}",
                                    study.model.name(),
                                    did_you_mean(name, study.model.outputs().iter().map(|o| o.name))
                                ),
                            )
                            })?;
                        let x = v
                            .as_float()
                            .or_else(|| v.as_integer().map(|i| i as f64))
                            .filter(|x| x.is_finite())
                            .ok_or_else(|| self.err(&field, "expected a finite number"))?;
                        match out.kind {
                            OutputKind::Bool if !(0.0..=1.0).contains(&x) => {
                                return Err(self.err(
                                    &field,
                                    format!(
                                        "{x} is not a probability; an event's limit is in [0, 1]"
                                    ),
                                ));
                            }
                            OutputKind::Label(_) => {
                                return Err(self.err(
                                    &field,
                                    "a label output has no limit; give a real or true/false output",
                                ));
                            }
                            _ => {}
                        }
                        spec.limits.push((out.name.to_string(), x));
                    }
                }
                _ => return Err(self.unknown_key("report.", &key, REPORT_KEYS)),
            }
        }
        Ok(spec)
    }

    fn study_section(&self, s: RawStudy, study: &mut Study) -> Result<()> {
        if let Some((key, _)) = s.other.0.first() {
            return Err(self.unknown_key("study.", key, STUDY_KEYS));
        }
        if let Some(v) = &s.name {
            study.name = self.string("study.name", v, "a string")?.to_string();
        }
        if let Some(v) = &s.model {
            let quoted: Vec<String> = ModelKind::names().map(|n| format!("\"{n}\"")).collect();
            let m = self.string("study.model", v, &quoted.join(" or "))?;
            match ModelKind::named(m) {
                Some(kind) => study.set_model(kind),
                None => {
                    return Err(self.err(
                        "study.model",
                        format!(
                            "unknown model \"{m}\"; allowed {}{}",
                            quoted.join(", "),
                            did_you_mean(m, ModelKind::names())
                        ),
                    ));
                }
            }
        }
        if let Some(v) = &s.samples {
            study.samples = match v {
                toml::Value::Integer(n) if (1..=crate::limits::MAX_SAMPLES as i64).contains(n) => {
                    *n as u64
                }
                _ => {
                    return Err(self.err(
                        "study.samples",
                        format!(
                            "expected a whole number from 1 to {} (2^40), found {}",
                            crate::limits::MAX_SAMPLES,
                            type_name(v)
                        ),
                    ));
                }
            };
        }
        if let Some(v) = &s.sampler {
            let allowed = format!(
                "allowed {}, {}",
                Sampler::allowed_text(),
                quoted(DESIGN_SAMPLERS)
            );
            let name = self.string("study.sampler", v, &allowed)?;
            (study.sampler, study.design) = match name {
                "saltelli" => (
                    Sampler::Sobol,
                    Design::Saltelli(SaltelliSettings {
                        replicates: DEFAULT_REPLICATES,
                        second_order: false,
                        target_ci: None,
                    }),
                ),
                "morris" => (
                    Sampler::Random,
                    Design::Morris(MorrisSettings {
                        levels: DEFAULT_MORRIS_LEVELS,
                        candidates: None,
                    }),
                ),
                _ => match name.parse::<Sampler>() {
                    Ok(sampler) => (sampler, Design::Points),
                    Err(_) => {
                        return Err(self.err(
                            "study.sampler",
                            format!(
                                "unknown sampler \"{name}\"; {allowed}{}",
                                did_you_mean(
                                    name,
                                    Sampler::ALL
                                        .iter()
                                        .map(|s| s.name())
                                        .chain(DESIGN_SAMPLERS.iter().copied())
                                )
                            ),
                        ));
                    }
                },
            };
            if s.samples.is_none() {
                match study.design {
                    Design::Points => {}
                    Design::Saltelli(_) => study.samples = DEFAULT_SALTELLI_SAMPLES,
                    Design::Morris(_) => study.samples = DEFAULT_MORRIS_SAMPLES,
                }
            }
        }
        self.design_options(&s, study)?;
        if let Some(v) = &s.seed {
            study.seed = match v {
                toml::Value::Integer(n) if *n >= 0 => *n as u64,
                _ => {
                    return Err(self.err(
                        "study.seed",
                        format!("expected a whole number ≥ 0, found {}", type_name(v)),
                    ));
                }
            };
        }
        if let Some(v) = &s.outputs {
            let registry = study.model.outputs();
            let all = registry.iter().map(|o| o.name);
            let Some(items) = v.as_array() else {
                return Err(self.err(
                    "study.outputs",
                    format!("expected an array of output names, found {}", type_name(v)),
                ));
            };
            if items.is_empty() {
                return Err(self.err(
                    "study.outputs",
                    "empty; list at least one output or leave `outputs` out for all",
                ));
            }
            let mut outputs = Vec::new();
            for (i, item) in items.iter().enumerate() {
                let field = format!("study.outputs[{i}]");
                let name = self.string(&field, item, "an output name")?;
                let Some(index) = registry.iter().position(|o| o.name == name) else {
                    if let Some(why) = study.model.removed_output(name) {
                        return Err(self.err(field, why.to_string()));
                    }
                    return Err(self.err(
                        field,
                        format!(
                            "unknown output `{name}`; allowed {}{}",
                            all.clone().collect::<Vec<_>>().join(", "),
                            did_you_mean(name, all.clone())
                        ),
                    ));
                };
                if outputs.contains(&index) {
                    return Err(self.err(field, format!("output `{name}` is listed twice")));
                }
                outputs.push(index);
            }
            study.outputs = outputs;
        }
        Ok(())
    }

    /// The ranking designs' `[study]` options, each accepted only with its
    /// sampler.
    fn design_options(&self, s: &RawStudy, study: &mut Study) -> Result<()> {
        let sampler = study.sampler_name();
        let only = |key: &str, v: &Option<toml::Value>, which: &str| -> Result<()> {
            if v.is_some() && !which.split(" or ").any(|w| w.trim_matches('"') == sampler) {
                return Err(self.err(
                    format!("study.{key}"),
                    format!(
                        "applies only to sampler = {which}; this study's sampler is \"{sampler}\""
                    ),
                ));
            }
            Ok(())
        };
        only("replicates", &s.replicates, "\"saltelli\"")?;
        only("second_order", &s.second_order, "\"saltelli\"")?;
        only("target_ci", &s.target_ci, "\"saltelli\"")?;
        only("levels", &s.levels, "\"morris\"")?;
        only("candidates", &s.candidates, "\"morris\"")?;
        if s.rank_outputs.is_some() && !study.is_ranking() {
            return Err(self.err(
                "study.rank_outputs",
                format!(
                    "applies only to sampler = \"saltelli\" or \"morris\"; this study's sampler is \"{sampler}\" (rank a finished run with `chairsim rank DIR --method prcc`)"
                ),
            ));
        }
        match &mut study.design {
            Design::Points => {}
            Design::Saltelli(set) => {
                if let Some(v) = &s.replicates {
                    set.replicates = match v {
                        toml::Value::Integer(n)
                            if (1..=crate::limits::MAX_REPLICATES as i64).contains(n) =>
                        {
                            *n as u64
                        }
                        _ => {
                            return Err(self.err(
                                "study.replicates",
                                format!(
                                    "expected a whole number from 1 to {}, found {}",
                                    crate::limits::MAX_REPLICATES,
                                    type_name(v)
                                ),
                            ));
                        }
                    };
                }
                if let Some(v) = &s.second_order {
                    let Some(b) = v.as_bool() else {
                        return Err(self.err(
                            "study.second_order",
                            format!("expected true or false, found {}", type_name(v)),
                        ));
                    };
                    set.second_order = b;
                }
                if let Some(v) = &s.target_ci {
                    set.target_ci = match as_number(v) {
                        Some(w) if w > 0.0 && w.is_finite() => Some(w),
                        _ => {
                            return Err(self.err(
                                "study.target_ci",
                                format!(
                                    "expected a positive half-width of the ST intervals (e.g. 0.05), found {}",
                                    type_name(v)
                                ),
                            ));
                        }
                    };
                }
            }
            Design::Morris(set) => {
                if let Some(v) = &s.levels {
                    set.levels = match v {
                        toml::Value::Integer(n) if *n >= 2 && *n % 2 == 0 && *n <= 1024 => {
                            *n as u32
                        }
                        _ => {
                            return Err(self.err(
                                "study.levels",
                                format!(
                                    "expected an even whole number from 2 to 1024 (so that a step of p/(2(p − 1)) stays on the grid), found {}",
                                    type_name(v)
                                ),
                            ));
                        }
                    };
                }
                if let Some(v) = &s.candidates {
                    let samples = study.samples;
                    set.candidates = match v {
                        toml::Value::Integer(n)
                            if u64::try_from(*n).is_ok_and(|n| {
                                n >= samples && n <= crate::limits::MAX_MORRIS_CANDIDATES
                            }) =>
                        {
                            Some(*n as u64)
                        }
                        _ => {
                            return Err(self.err(
                                "study.candidates",
                                format!(
                                    "expected a whole number of candidate trajectories from samples ({samples}) to {}, found {}",
                                    crate::limits::MAX_MORRIS_CANDIDATES,
                                    type_name(v)
                                ),
                            ));
                        }
                    };
                }
            }
        }
        if !study.is_ranking() {
            return Ok(());
        }
        let registry = study.model.outputs();
        let rankable = || {
            registry
                .iter()
                .filter(|o| !matches!(o.kind, OutputKind::Label(_)))
                .map(|o| o.name)
        };
        study.rank_outputs = match &s.rank_outputs {
            None => study
                .model
                .default_rank_outputs()
                .iter()
                .map(|n| {
                    registry
                        .iter()
                        .position(|o| o.name == *n)
                        .expect("default rank outputs are the model's outputs")
                })
                .collect(),
            Some(v) => {
                let Some(items) = v.as_array().filter(|a| !a.is_empty()) else {
                    return Err(self.err(
                        "study.rank_outputs",
                        format!(
                            "expected a non-empty array of output names, found {}",
                            type_name(v)
                        ),
                    ));
                };
                let mut out = Vec::new();
                for (i, item) in items.iter().enumerate() {
                    let field = format!("study.rank_outputs[{i}]");
                    let name = self.string(&field, item, "an output name")?;
                    let index = registry
                        .iter()
                        .position(|o| o.name == name)
                        .filter(|&o| !matches!(registry[o].kind, OutputKind::Label(_)));
                    let Some(index) = index else {
                        if let Some(why) = study.model.removed_output(name) {
                            return Err(self.err(field, why.to_string()));
                        }
                        return Err(self.err(
                            field,
                            format!(
                                "`{name}` cannot be ranked; allowed (real and true/false outputs) {}{}",
                                rankable().collect::<Vec<_>>().join(", "),
                                did_you_mean(name, rankable())
                            ),
                        ));
                    };
                    if out.contains(&index) {
                        return Err(self.err(field, format!("output `{name}` is listed twice")));
                    }
                    let estimator = match study.design {
                        Design::Saltelli(_) => Some("Sobol' indices"),
                        Design::Morris(_) => Some("Morris elementary effects"),
                        Design::Points => None,
                    };
                    let refusal = estimator.and_then(|e| registry[index].design_rank_refusal(e));
                    if let Some(why) = refusal {
                        return Err(self.err(field, why));
                    }
                    out.push(index);
                }
                out
            }
        };
        Ok(())
    }

    fn fixed_value(
        &self,
        model: ModelKind,
        field: &str,
        spec: &ParamSpec,
        v: &toml::Value,
    ) -> Result<ParamValue> {
        match spec.kind {
            Kind::Real => match as_number(v) {
                Some(x) => Ok(ParamValue::Number(check_real(
                    model,
                    self.source,
                    field,
                    spec,
                    x,
                )?)),
                None => Err(self.err(
                    field,
                    format!(
                        "expected a number from {}, found {}",
                        spec.allowed_text(),
                        type_name(v)
                    ),
                )),
            },
            Kind::Bool => match v {
                toml::Value::Boolean(b) => Ok(ParamValue::Number(f64::from(u8::from(*b)))),
                _ => Err(self.err(
                    field,
                    format!("expected true or false, found {}", type_name(v)),
                )),
            },
            Kind::Choice(values) => {
                let label = self.string(field, v, &format!("one of {}", spec.allowed_text()))?;
                Ok(ParamValue::Number(check_choice(
                    self.source,
                    field,
                    spec,
                    values,
                    label,
                )?))
            }
            Kind::Path => {
                let text = self.string(field, v, "a CSV file path string")?;
                Ok(ParamValue::Path(check_path(
                    self.source,
                    field,
                    self.dir,
                    text,
                )?))
            }
        }
    }

    fn varied(
        &self,
        model: ModelKind,
        field: &str,
        spec: &'static ParamSpec,
        v: &toml::Value,
    ) -> Result<Varied> {
        if spec.kind == Kind::Path {
            return Err(self.err(
                field,
                "file parameters cannot be varied; set them in [fixed]",
            ));
        }
        if spec.name == "dt_ms" {
            return Err(self.err(
                field,
                "dt_ms is a numerical setting (the integration step), not an uncertain input, so it cannot be varied; set it in [fixed] (0.5/n ms, e.g. 0.1 or 0.05) and check convergence by rerunning with a smaller step",
            ));
        }
        // Which distributions fit which kinds of parameter.
        let fit = |dist: &str| -> Option<String> {
            let kind_ok = match spec.kind {
                Kind::Real => !matches!(dist, "bernoulli" | "choice"),
                Kind::Bool => dist == "bernoulli",
                Kind::Choice(_) => dist == "choice",
                Kind::Path => false,
            };
            if kind_ok {
                return None;
            }
            let hint = match spec.kind {
                Kind::Real => format!(
                    "`{}` is a number ({}): use uniform, normal, truncnormal, lognormal or triangular",
                    spec.name,
                    spec.allowed_text()
                ),
                Kind::Bool => format!("`{}` is true/false: use bernoulli", spec.name),
                _ => format!(
                    "`{}` takes one of {}: use choice",
                    spec.name,
                    spec.allowed_text()
                ),
            };
            Some(format!("{dist} does not fit: {hint}"))
        };
        // A choice's labels are the parameter's; their registry codes are
        // what the scenario stores.
        let codes = std::cell::RefCell::new(None);
        let choice = |table: &toml::Table| -> Result<Distribution> {
            let Kind::Choice(labels) = spec.kind else {
                unreachable!("fit admits choice only for choice parameters")
            };
            let (values, c, weights) = self.choice(field, spec, labels, table)?;
            *codes.borrow_mut() = Some(c);
            Ok(Distribution::Choice { values, weights })
        };
        let d = space::parse_vary_entry(self.source, field, v, &fit, &choice)?;
        let codes = codes.into_inner();
        let dist = d.name();
        let mut clamp = None;
        if spec.kind == Kind::Real {
            let range = format!("{} {}", spec.allowed_text(), unit_text(spec));
            if let Some(p) = d.mass_outside(spec.min, spec.max) {
                // Unbounded: a little mass outside is clamped, more is an error.
                if p > MAX_CLAMP_PROBABILITY {
                    let p = if p >= 0.01 {
                        format!("{p:.3}")
                    } else {
                        format!("{p:.1e}")
                    };
                    let fix = match d {
                        Distribution::Normal { mean, sd } => format!(
                            "use truncnormal with min and max inside that range, e.g. {{ dist = \"truncnormal\", mean = {mean}, sd = {sd}, min = {}, max = {} }}",
                            spec.min, spec.max
                        ),
                        _ => "use truncnormal or triangular with bounds inside that range, or a smaller sigma_ln".to_string(),
                    };
                    return Err(self.err(
                        field,
                        format!(
                            "{dist} puts {p} of its mass outside the valid range of `{}`, {range}, more than the {MAX_CLAMP_PROBABILITY} accepted (and clamped to the range); {fix}",
                            spec.name
                        ),
                    ));
                }
                clamp = Some(p);
            } else {
                let (lo, hi) = d.support();
                if lo < spec.min || hi > spec.max {
                    return Err(self.err(
                        field,
                        format!(
                            "{dist} spans {lo} to {hi}, outside the valid range of `{}`: {range}",
                            spec.name
                        ),
                    ));
                }
            }
        }
        let written = serde_json::to_value(v).unwrap_or(serde_json::Value::Null);
        let index = model
            .params()
            .iter()
            .position(|s| s.name == spec.name)
            .expect("non-path parameters are in the model's registry");
        Ok(Varied {
            name: spec.name,
            field: index,
            spec,
            dist: d,
            codes,
            clamp,
            written,
            given: false,
        })
    }

    /// A `choice` distribution's values (checked labels), their registry
    /// codes, and weights (default: equal).
    fn choice(
        &self,
        field: &str,
        spec: &ParamSpec,
        labels: &[&str],
        table: &toml::Table,
    ) -> Result<(Vec<String>, Vec<f64>, Vec<f64>)> {
        let vf = format!("{field}.values");
        let Some(v) = table.get("values") else {
            return Err(self.err(
                &vf,
                format!(
                    "missing; choice needs values = [...] from {}",
                    spec.allowed_text()
                ),
            ));
        };
        let Some(items) = v.as_array().filter(|a| !a.is_empty()) else {
            return Err(self.err(
                &vf,
                format!(
                    "expected a non-empty array of labels from {}, found {}",
                    spec.allowed_text(),
                    type_name(v)
                ),
            ));
        };
        let mut values = Vec::new();
        let mut codes = Vec::new();
        for (i, item) in items.iter().enumerate() {
            let f = format!("{vf}[{i}]");
            let label = self.string(&f, item, &format!("one of {}", spec.allowed_text()))?;
            let code = check_choice(self.source, &f, spec, labels, label)?;
            if values.iter().any(|v: &String| v == label) {
                return Err(self.err(f, format!("\"{label}\" is listed twice")));
            }
            values.push(label.to_string());
            codes.push(code);
        }
        let weights = match table.get("weights") {
            None => vec![1.0; values.len()],
            Some(w) => {
                let wf = format!("{field}.weights");
                let Some(ws) = w.as_array() else {
                    return Err(self.err(
                        wf,
                        format!("expected an array of numbers, found {}", type_name(w)),
                    ));
                };
                if ws.len() != values.len() {
                    return Err(self.err(
                        wf,
                        format!(
                            "{} weights for {} values; give one weight per value",
                            ws.len(),
                            values.len()
                        ),
                    ));
                }
                let mut out = Vec::new();
                for (i, x) in ws.iter().enumerate() {
                    match as_number(x) {
                        Some(x) if x.is_finite() && x >= 0.0 => out.push(x),
                        _ => {
                            return Err(self.err(
                                format!("{wf}[{i}]"),
                                format!("expected a finite number ≥ 0, found {}", type_name(x)),
                            ));
                        }
                    }
                }
                if out.iter().sum::<f64>() <= 0.0 {
                    return Err(self.err(wf, "weights must not all be 0"));
                }
                out
            }
        };
        Ok((values, codes, weights))
    }
}

/// Study names become directory names (`results/<name>`).
fn validate_name(source: &str, field: &str, name: &str) -> Result<()> {
    // It names the default results directory: a file name's length at most.
    if name.len() > 100 {
        return Err(Error::input(
            source,
            field,
            format!(
                "a name of {} characters is too long: at most 100 (it names the results directory)",
                name.len()
            ),
        ));
    }
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        Ok(())
    } else {
        Err(Error::input(
            source,
            field,
            format!(
                "\"{name}\" is not a usable name: use letters, digits, '-', '_' and '.', not starting with '.'"
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::crash::CRASH_OUTPUTS;
    use crate::models::crash::params::{self, CRASH_PARAMS, CrashParams};
    use crate::models::ride::{RIDE_OUTPUTS, RIDE_PARAMS, RideParams};

    /// The crash base parameters of a crash study.
    fn crash_base(s: &Study) -> CrashParams<f64> {
        s.base_params::<Crash>()
    }

    /// Sets a crash base parameter (bypassing the checks).
    fn set_base(s: &mut Study, name: &str, v: f64) {
        let i = s.field_index(name).unwrap();
        s.base[i] = v;
    }

    fn parse(text: &str) -> Result<Study> {
        Study::from_toml_str(text, "t.toml", Path::new("."), "t")
    }

    fn input_message(r: Result<Study>) -> String {
        match r {
            Err(e @ Error::Input { .. }) => e.to_string(),
            Err(e) => panic!("expected an input error, got {e}"),
            Ok(_) => panic!("expected an error"),
        }
    }

    #[test]
    fn field_index_matches_struct_order() {
        let mut p = CrashParams::defaults();
        for (i, spec) in CRASH_PARAMS.iter().enumerate() {
            p.set(spec.name, i as f64);
        }
        let fields = Crash::fields(&p);
        for (i, v) in fields.iter().enumerate() {
            assert_eq!(*v, i as f64);
        }
    }

    #[test]
    fn empty_file_is_the_defaults() {
        let s = parse("").unwrap();
        assert_eq!(s.name, "t");
        assert_eq!(s.samples, DEFAULT_SAMPLES);
        assert_eq!(crash_base(&s), CrashParams::defaults());
        assert_eq!(s.outputs.len(), CRASH_OUTPUTS.len());
    }

    #[test]
    fn fixed_and_vary_apply() {
        let s = parse(
            r#"
            [study]
            name = "x"
            samples = 16
            sampler = "lhs"
            seed = 3
            outputs = ["contact", "head_excursion_m"]
            [fixed]
            mu_seat = 0.3
            obstacle = "bulkhead"
            rear_brakes = false
            [vary]
            tilt_deg = { dist = "uniform", min = 0, max = 30 }
            tiedowns = { dist = "choice", values = ["docking", "none"], weights = [1, 3] }
            lap_belt = { dist = "bernoulli", p = 0.5 }
            "#,
        )
        .unwrap();
        assert_eq!(crash_base(&s).mu_seat, 0.3);
        assert_eq!(crash_base(&s).obstacle, 2.0);
        assert_eq!(crash_base(&s).rear_brakes, 0.0);
        assert_eq!(s.outputs.len(), 2);
        assert_eq!(
            s.varied.iter().map(|v| v.name).collect::<Vec<_>>(),
            ["tilt_deg", "tiedowns", "lap_belt"]
        );
        let mut scratch = vec![0.0; s.dims()];
        for i in 0..16 {
            let p = s.scenario::<Crash>(i, &mut scratch);
            assert!((0.0..=30.0).contains(&p.tilt_deg));
            assert!(p.tiedowns == 2.0 || p.tiedowns == 0.0, "{}", p.tiedowns);
            assert!(p.lap_belt == 0.0 || p.lap_belt == 1.0);
            assert_eq!(p.mu_seat, 0.3);
        }
        let n = s.nominal::<Crash>();
        assert!((n.tilt_deg - 15.0).abs() < 1e-9);
    }

    #[test]
    fn misspelt_parameter_suggests_the_name() {
        let m = input_message(parse("[fixed]\nmu_set = 0.3\n"));
        assert!(m.contains("t.toml: field `fixed.mu_set`"), "{m}");
        assert!(m.contains("did you mean `mu_seat`?"), "{m}");
    }

    #[test]
    fn unknown_section_and_key() {
        let m = input_message(parse("[fixd]\nmu_seat = 0.3\n"));
        assert!(m.contains("did you mean `fixed`"), "{m}");
        let m = input_message(parse("[study]\nsampels = 3\n"));
        assert!(
            m.contains("field `study.sampels`") && m.contains("`samples`"),
            "{m}"
        );
    }

    #[test]
    fn values_are_checked_against_the_registry() {
        let m = input_message(parse("[fixed]\nmu_seat = 3.5\n"));
        assert!(m.contains("out of range") && m.contains("0 to 2"), "{m}");
        let m = input_message(parse("[fixed]\nmu_seat = \"high\"\n"));
        assert!(m.contains("expected a number"), "{m}");
        let m = input_message(parse("[fixed]\nrear_brakes = 1\n"));
        assert!(m.contains("true or false"), "{m}");
        let m = input_message(parse("[fixed]\nobstacle = \"bulkhed\"\n"));
        assert!(m.contains("did you mean `bulkhead`"), "{m}");
        let m = input_message(parse(
            "[fixed]\npulse_file = \"no-such.csv\"\npulse_shape = \"file\"\n",
        ));
        assert!(m.contains("file not found"), "{m}");
    }

    #[test]
    fn distributions_are_checked() {
        let m = input_message(parse(
            "[vary]\nmu_seat = { dist = \"normal\", mean = 0.4, sd = 0.3 }\n",
        ));
        assert!(
            m.contains("normal puts 0.091 of its mass outside")
                && m.contains("0 to 2")
                && m.contains("{ dist = \"truncnormal\", mean = 0.4, sd = 0.3, min = 0, max = 2 }"),
            "{m}"
        );
        let m = input_message(parse(
            "[vary]\nmu_seat = { dist = \"unifrom\", min = 0.3, max = 0.6 }\n",
        ));
        assert!(m.contains("did you mean `uniform`"), "{m}");
        let m = input_message(parse(
            "[vary]\nmu_seat = { dist = \"uniform\", min = 0.3, max = 2.5 }\n",
        ));
        assert!(m.contains("outside the valid range"), "{m}");
        let m = input_message(parse(
            "[vary]\nmu_seat = { dist = \"bernoulli\", p = 0.5 }\n",
        ));
        assert!(m.contains("does not fit"), "{m}");
        let m = input_message(parse(
            "[vary]\nrear_brakes = { dist = \"uniform\", min = 0, max = 1 }\n",
        ));
        assert!(m.contains("bernoulli"), "{m}");
        let m = input_message(parse(
            "[vary]\nobstacle = { dist = \"choice\", values = [\"tabel\"] }\n",
        ));
        assert!(m.contains("did you mean `table`"), "{m}");
        let m = input_message(parse(
            "[vary]\nmu_seat = { dist = \"uniform\", min = 0.3 }\n",
        ));
        assert!(
            m.contains("vary.mu_seat.max") && m.contains("missing"),
            "{m}"
        );
        let m = input_message(parse(
            "[vary]\nmu_seat = { dist = \"uniform\", min = 0.3, max = 0.5, mean = 1 }\n",
        ));
        assert!(m.contains("vary.mu_seat.mean"), "{m}");
        let m = input_message(parse(
            "[fixed]\nmu_seat = 0.4\n[vary]\nmu_seat = { dist = \"uniform\", min = 0.3, max = 0.5 }\n",
        ));
        assert!(m.contains("both"), "{m}");
    }

    /// docs/brief.md §4's examples of the unbounded distributions.
    const MODEL_MD_UNBOUNDED: &str = r#"
        [vary]
        occupant_mass_kg = { dist = "normal", mean = 78, sd = 12 }
        wheelchair_mass_kg = { dist = "lognormal", mu_ln = 2.8, sigma_ln = 0.3 }
    "#;

    #[test]
    fn unbounded_distributions_with_little_mass_outside_are_clamped() {
        let s = parse(MODEL_MD_UNBOUNDED).unwrap();
        let (mass, chair) = (&s.varied[0], &s.varied[1]);
        // Φ(−4) (the upper tail is below 1e-23), and Φ((ln 4 − 2.8)/0.3).
        let p = mass.clamp.unwrap();
        assert!((p - 3.167124183311992e-5).abs() < 1e-18, "{p:e}");
        let q = chair.clamp.unwrap();
        assert!((q - crate::sampling::dist::normal_cdf((4f64.ln() - 2.8) / 0.3)).abs() < 1e-18);
        assert_eq!(
            s.warnings,
            [
                "t.toml: occupant_mass_kg: normal puts 3.2e-5 of its mass outside 30 to 200 kg; samples there are clamped",
                "t.toml: wheelchair_mass_kg: lognormal puts 1.2e-6 of its mass outside 4 to 250 kg; samples there are clamped",
            ]
        );
        // Far tails are clamped and say so; the bulk is untouched.
        assert_eq!(mass.sample(1e-9), (30.0, true));
        assert!(!mass.sample(1.0 - 1e-16).1);
        assert_eq!(mass.sample(0.5), (78.0, false));
        assert_eq!(chair.sample(1e-9), (4.0, true));
        assert!((chair.value(0.5) - 2.8f64.exp()).abs() < 1e-12);
        // A bounded distribution is never clamped.
        let b = parse("[vary]\nmu_seat = { dist = \"uniform\", min = 0, max = 2 }\n").unwrap();
        assert_eq!(b.varied[0].clamp, None);
        assert!(b.warnings.is_empty());
        // Which scenarios were clamped, bit k for varied[k].
        let many = parse(
            "[study]\nsamples = 4096\nsampler = \"sobol\"\n[vary]\ntilt_deg = { dist = \"uniform\", min = 0, max = 30 }\noccupant_mass_kg = { dist = \"normal\", mean = 40, sd = 3.2 }\n",
        )
        .unwrap();
        let points = many.point_set().unwrap();
        let mut scratch = vec![0.0; many.dims()];
        let mut clamped = 0;
        for i in 0..many.samples {
            let (p, mask) = many.scenario_with_clamps::<Crash>(&points, i, &mut scratch);
            assert_eq!(mask & 1, 0);
            assert_eq!(mask >> 1 == 1, p.occupant_mass_kg == 30.0, "{i}");
            clamped += mask.count_ones();
        }
        // 4096 · Φ(−3.125) = 3.6 expected; Sobol' stratifies it to 3 or 4.
        assert!((3..=4).contains(&clamped), "{clamped}");
        // Fixing the parameter with --set drops its warning.
        let mut s = s;
        s.apply_overrides(["occupant_mass_kg=80"]).unwrap();
        assert_eq!(s.warnings.len(), 1);
        assert!(s.warnings[0].contains("wheelchair_mass_kg"));
    }

    #[test]
    fn unbounded_distributions_with_much_mass_outside_are_rejected() {
        let m = input_message(parse(
            "[vary]\noccupant_mass_kg = { dist = \"normal\", mean = 78, sd = 60 }\n",
        ));
        assert!(
            m.starts_with(
                "t.toml: field `vary.occupant_mass_kg`: normal puts 0.233 of its mass outside"
            ) && m.contains("30 to 200 kg")
                && m.contains("more than the 0.001 accepted")
                && m.contains("truncnormal"),
            "{m}"
        );
        // Just above the limit.
        let m = input_message(parse(
            "[vary]\noccupant_mass_kg = { dist = \"normal\", mean = 40, sd = 3.3 }\n",
        ));
        assert!(m.contains("puts 1.2e-3 of its mass"), "{m}");
        let m = input_message(parse(
            "[vary]\nwheelchair_mass_kg = { dist = \"lognormal\", mu_ln = 2.8, sigma_ln = 1 }\n",
        ));
        assert!(
            m.contains("lognormal puts") && m.contains("4 to 250 kg") && m.contains("sigma_ln"),
            "{m}"
        );
    }

    #[test]
    fn dt_must_divide_the_injury_bin() {
        for dt in [
            "0.5", "0.25", "0.125", "0.1", "0.05", "0.02", "0.01", "0.005",
        ] {
            let s = parse(&format!("[fixed]\ndt_ms = {dt}\n"))
                .unwrap_or_else(|e| panic!("dt_ms = {dt}: {e}"));
            assert_eq!(crash_base(&s).dt_ms, dt.parse::<f64>().unwrap());
        }
        for dt in ["0.3", "0.2", "0.15", "0.0051"] {
            let m = input_message(parse(&format!("[fixed]\ndt_ms = {dt}\n")));
            assert!(
                m.starts_with("t.toml: field `fixed.dt_ms`:")
                    && m.contains("0.5 ms head-injury bin")
                    && m.contains("0.5, 0.25, 0.125, 0.1, 0.05"),
                "dt_ms = {dt}: {m}"
            );
        }
        // Issue 12 item 9: `params` listed dt_ms up to 1 ms, but every value
        // above 0.5 ms was refused: the valid range is the accepted one.
        for dt in ["0.75", "1"] {
            let m = input_message(parse(&format!("[fixed]\ndt_ms = {dt}\n")));
            assert!(
                m.starts_with("t.toml: field `fixed.dt_ms`:") && m.contains("out of range"),
                "dt_ms = {dt}: {m}"
            );
        }
        let m = input_message(parse(
            "[vary]\ndt_ms = { dist = \"uniform\", min = 0.05, max = 0.1 }\n",
        ));
        assert!(
            m.contains("field `vary.dt_ms`") && m.contains("numerical setting"),
            "{m}"
        );
        let e = Study::from_defaults()
            .apply_overrides(["dt_ms=0.3"])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("--set: field `dt_ms`") && e.contains("0.125"),
            "{e}"
        );
        let mut s = Study::from_defaults();
        s.apply_overrides(["dt_ms=0.025"]).unwrap();
        assert_eq!(crash_base(&s).dt_ms, 0.025);
    }

    #[test]
    fn a_velocity_change_needs_a_peak() {
        let m = input_message(parse("[fixed]\npulse_peak_g = 0\npulse_delta_v_mps = 3\n"));
        assert!(
            m.starts_with("t.toml: field `fixed.pulse_peak_g`:")
                && m.contains("pulse_delta_v_mps = 3 m/s")
                && m.contains("typical 3–8 g"),
            "{m}"
        );
        let m = input_message(parse(
            "[fixed]\npulse_peak_g = 0\n[vary]\npulse_delta_v_mps = { dist = \"uniform\", min = 1, max = 5 }\n",
        ));
        assert!(m.contains("pulse_delta_v_mps varied in [vary]"), "{m}");
        // No Δv, a varied peak, or a tabulated pulse (which ignores both): fine.
        parse("[fixed]\npulse_peak_g = 0\n").unwrap();
        parse(
            "[fixed]\npulse_delta_v_mps = 3\n[vary]\npulse_peak_g = { dist = \"uniform\", min = 0, max = 5 }\n",
        )
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("p.csv"), "time_s,decel_g\n0,0\n0.1,5\n").unwrap();
        let file = "[fixed]\npulse_shape = \"file\"\npulse_file = \"p.csv\"\npulse_peak_g = 0\npulse_delta_v_mps = 3\n";
        Study::from_toml_str(file, "s.toml", dir.path(), "s").unwrap();
        let e = Study::from_defaults()
            .apply_overrides(["pulse_peak_g=0", "pulse_delta_v_mps=2"])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("--set: field `pulse_peak_g`"), "{e}");
    }

    #[test]
    fn runaway_step_counts_are_rejected() {
        // The registry's own limits stay far below the guard: at most
        // (2000 + 5000) ms / 0.005 ms = 1.4e6 steps.
        let top = |name: &str| params::crash_spec(name).unwrap().max;
        let bottom = params::crash_spec("dt_ms").unwrap().min;
        assert!((top("settle_ms") + top("sim_duration_ms")) / bottom < MAX_SCENARIO_STEPS);
        parse("[fixed]\nsettle_ms = 2000\nsim_duration_ms = 5000\ndt_ms = 0.005\n").unwrap();
        // Past them (should the limits ever widen), the guard holds.
        let mut s = Study::from_defaults();
        set_base(&mut s, "settle_ms", 1e5);
        set_base(&mut s, "sim_duration_ms", 5000.0);
        set_base(&mut s, "dt_ms", 0.005);
        let m = s.finish("t.toml", true).unwrap_err().to_string();
        assert!(
            m.starts_with("t.toml: field `fixed.sim_duration_ms`:")
                && m.contains("2.100e7 integration steps")
                && m.contains("settle_ms"),
            "{m}"
        );
    }

    #[test]
    fn an_obstacle_law_without_an_obstacle_is_a_warning() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("law.csv"),
            "deflection_m,force_n\n0,0\n0.01,1000\n",
        )
        .unwrap();
        let text = "[fixed]\nobstacle = \"none\"\nobstacle_law_file = \"law.csv\"\n";
        let s = Study::from_toml_str(text, "s.toml", dir.path(), "s").unwrap();
        assert_eq!(
            s.warnings,
            [
                "s.toml: obstacle_law_file: not used, since obstacle = \"none\" (there is nothing to strike)"
            ]
        );
        let table = text.replace("\"none\"", "\"table\"");
        let s = Study::from_toml_str(&table, "s.toml", dir.path(), "s").unwrap();
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
        let varied = "[fixed]\nobstacle_law_file = \"law.csv\"\n[vary]\nobstacle = { dist = \"choice\", values = [\"none\", \"table\"] }\n";
        let s = Study::from_toml_str(varied, "s.toml", dir.path(), "s").unwrap();
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
        // And through --set.
        let mut s = Study::from_toml_str(&table, "s.toml", dir.path(), "s").unwrap();
        s.apply_overrides(["obstacle=none"]).unwrap();
        assert_eq!(s.warnings.len(), 1);
        assert!(
            s.warnings[0].starts_with("--set: obstacle_law_file"),
            "{:?}",
            s.warnings
        );
    }

    #[test]
    fn ride_studies_use_the_ride_registries() {
        let s = parse(
            "[study]\nmodel = \"ride\"\nsamples = 8\n[fixed]\ndt_ms = 0.3\n[vary]\nspeed_mps = { dist = \"uniform\", min = 0.2, max = 0.4 }\nprofile = { dist = \"choice\", values = [\"ditch\", \"step\"] }\n",
        )
        .unwrap();
        assert_eq!(s.model, ModelKind::Ride);
        assert_eq!(s.outputs.len(), RIDE_OUTPUTS.len());
        // Fields index the ride registry.
        assert_eq!(RIDE_PARAMS[s.varied[0].field].name, "speed_mps");
        assert_eq!(RIDE_PARAMS[s.varied[1].field].name, "profile");
        // dt_ms = 0.3 is fine for the ride model (no head-injury bins).
        assert_eq!(s.base_params::<Ride>().dt_ms, 0.3);
        // The base is the ride model's fields: its defaults but dt_ms.
        let mut want = RideParams::defaults();
        want.dt_ms = 0.3;
        assert_eq!(s.base, Ride::fields(&want));
        let (p, clamped) = s.scenario_at::<Ride>(&[0.5, 0.9]);
        assert_eq!(clamped, 0);
        assert!((p.speed_mps - 0.3).abs() < 1e-12);
        assert_eq!(p.profile, 1.0);
        assert_eq!(p.dt_ms, 0.3);
        let nominal = s.nominal::<Ride>();
        assert!((nominal.speed_mps - 0.3).abs() < 1e-12);
        // A crash parameter is not a ride parameter, and the message says
        // where to look.
        let m = input_message(parse("[study]\nmodel = \"ride\"\n[fixed]\nmu_seat = 0.3\n"));
        assert!(
            m.contains("fixed.mu_seat") && m.contains("params --model ride"),
            "{m}"
        );
        let m = input_message(parse("[study]\nmodel = \"ride\"\n[fixed]\nspeed_mps = 9\n"));
        assert!(
            m.contains("fixed.speed_mps") && m.contains("0.02 to 3"),
            "{m}"
        );
        // Ride outputs, and ride rank outputs by default.
        let m = input_message(parse(
            "[study]\nmodel = \"ride\"\noutputs = [\"head_excursion_m\"]\n",
        ));
        assert!(
            m.contains("study.outputs[0]") && m.contains("head_av"),
            "{m}"
        );
        let s = parse(
            "[study]\nmodel = \"ride\"\nsampler = \"saltelli\"\nsamples = 4\n[vary]\nspeed_mps = { dist = \"uniform\", min = 0.2, max = 0.4 }\n",
        )
        .unwrap();
        let names: Vec<_> = s
            .rank_outputs
            .iter()
            .map(|&o| RIDE_OUTPUTS[o].name)
            .collect();
        assert_eq!(names, ["head_av", "chest_av"]);
        assert_eq!(names, ModelKind::Ride.default_rank_outputs());
        // The road file: needed by profile = "file", read only then.
        let m = input_message(parse(
            "[study]\nmodel = \"ride\"\n[fixed]\nprofile = \"file\"\n",
        ));
        assert!(
            m.contains("fixed.profile") && m.contains("profile_file"),
            "{m}"
        );
        // The step guard sees the slowest speed on the longest road.
        let m = input_message(parse(
            "[study]\nmodel = \"ride\"\n[fixed]\ndt_ms = 0.02\nspeed_mps = 0.02\nditch_run_in_m = 50\nditch_run_out_m = 50\n",
        ));
        assert!(
            m.contains("fixed.duration_s") && m.contains("integration steps"),
            "{m}"
        );
    }

    #[test]
    fn road_files_are_read_and_checked() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("road.csv");
        std::fs::write(
            &good,
            "x_m,left_z_m,right_z_m\n0,0,0\n1,0,0\n1,0.02,0\n2,0.02,0\n",
        )
        .unwrap();
        let text = format!(
            "[study]\nmodel = \"ride\"\n[fixed]\nprofile = \"file\"\nprofile_file = \"{}\"\n",
            good.display()
        );
        let s = parse(&text).unwrap();
        assert_eq!(s.tables::<Ride>().left_x_m, [0.0, 1.0, 1.0, 2.0]);
        assert_eq!(s.tables::<Ride>().left_z_m, [0.0, 0.0, 0.02, 0.02]);
        assert_eq!(s.tables::<Ride>().right_z_m, [0.0; 4]);
        assert_eq!(s.base_json()["profile_file"], good.display().to_string());
        for (body, field, what) in [
            (
                "x,left_z_m,right_z_m\n0,0,0\n1,0,0\n",
                "header",
                "expected the header",
            ),
            (
                "x_m,left_z_m,right_z_m\n0.5,0,0\n1,0,0\n",
                "x_m",
                "must be 0",
            ),
            (
                "x_m,left_z_m,right_z_m\n0,0,0\n2,0,0\n1,0,0\n",
                "x_m",
                "must not decrease",
            ),
            (
                "x_m,left_z_m,right_z_m\n0,0,0\n1,nan,0\n",
                "left_z_m",
                "finite number",
            ),
            ("x_m,left_z_m,right_z_m\n0,0,0\n", "x_m", "at least two"),
        ] {
            let bad = dir.path().join("bad.csv");
            std::fs::write(&bad, body).unwrap();
            let m = match load_road(&bad) {
                Err(e @ Error::Input { .. }) => e.to_string(),
                other => panic!("expected an input error, got {other:?}"),
            };
            assert!(m.contains(field) && m.contains(what), "{m}");
        }
    }

    #[test]
    fn study_section_is_checked() {
        let m = input_message(parse("[study]\nsampler = \"sobel\"\n"));
        assert!(
            m.contains("did you mean `sobol`") && m.contains("\"lhs\""),
            "{m}"
        );
        let m = input_message(parse("[study]\nmodel = \"rid\"\n"));
        assert!(m.contains("did you mean `ride`"), "{m}");
        let m = input_message(parse("[study]\noutputs = [\"head_excurs\"]\n"));
        assert!(m.contains("did you mean `head_excursion_m`"), "{m}");
        let m = input_message(parse("[study]\nsamples = 0\n"));
        assert!(m.contains("study.samples"), "{m}");
        let m = input_message(parse(
            "[study]\nsampler = \"sobol\"\nsamples = 8589934592\n[vary]\ntilt_deg = { dist = \"uniform\", min = 0, max = 1 }\n",
        ));
        assert!(m.contains("study.samples") && m.contains("at most"), "{m}");
        let m = input_message(parse("[study]\nname = \"../x\"\n"));
        assert!(m.contains("study.name"), "{m}");
    }

    #[test]
    fn pulse_file_is_loaded_and_checked() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("p.csv"),
            "time_s,decel_g\n0,0\n0.1,5\n0.2,0\n",
        )
        .unwrap();
        std::fs::write(dir.path().join("bad.csv"), "time_s,decel_g\n0,0\n0.1,x\n").unwrap();
        std::fs::write(
            dir.path().join("dec.csv"),
            "time_s,decel_g\n0,0\n0.1,1\n0.1,2\n",
        )
        .unwrap();
        let ok = "[fixed]\npulse_shape = \"file\"\npulse_file = \"p.csv\"\n";
        let s = Study::from_toml_str(ok, "s.toml", dir.path(), "s").unwrap();
        assert_eq!(s.tables::<Crash>().pulse_time_s, [0.0, 0.1, 0.2]);
        assert_eq!(s.tables::<Crash>().pulse_decel_g, [0.0, 5.0, 0.0]);
        let bad = ok.replace("p.csv", "bad.csv");
        let m = input_message(Study::from_toml_str(&bad, "s.toml", dir.path(), "s"));
        assert!(
            m.contains("bad.csv") && m.contains("line 3, column 2"),
            "{m}"
        );
        let dec = ok.replace("p.csv", "dec.csv");
        let m = input_message(Study::from_toml_str(&dec, "s.toml", dir.path(), "s"));
        assert!(m.contains("line 4") && m.contains("increase"), "{m}");
        let m = input_message(parse("[fixed]\npulse_shape = \"file\"\n"));
        assert!(m.contains("needs pulse_file"), "{m}");
    }

    #[test]
    fn overrides_parse_by_kind() {
        let mut s = Study::from_defaults();
        s.apply_overrides(["mu_seat=0.3", "obstacle=bulkhead", "rear_brakes=false"])
            .unwrap();
        assert_eq!(crash_base(&s).mu_seat, 0.3);
        assert_eq!(crash_base(&s).obstacle, 2.0);
        assert_eq!(crash_base(&s).rear_brakes, 0.0);
        let e = Study::from_defaults()
            .apply_overrides(["mu_set=0.3"])
            .unwrap_err();
        let m = e.to_string();
        assert!(
            m.starts_with("--set: field `mu_set`") && m.contains("did you mean `mu_seat`"),
            "{m}"
        );
        assert!(Study::from_defaults().apply_overrides(["mu_seat"]).is_err());
        assert!(
            Study::from_defaults()
                .apply_overrides(["mu_seat=9"])
                .is_err()
        );
    }
}
