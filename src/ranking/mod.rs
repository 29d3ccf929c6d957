//! Ranking runs: a study with `sampler = "saltelli"` or `"morris"` run
//! through the crash model, and the factors of any finished run ranked by
//! their influence on chosen outputs (issue 4).
//!
//! # A ranking run ([`run_ranking`])
//!
//! The study's design ([`crate::study::Design`]) is generated in the unit
//! cube by [`crate::sensitivity::design`]: Saltelli's blocks A, AB_1..AB_k,
//! [BA_1..BA_k,] B on a 2k-dimensional scrambled Sobol' base, in `replicates`
//! independent scrambles (replicate m has seed `seed + m`), or Morris
//! trajectories on a `levels`-level grid. The design is a point source of
//! the engine's one runner ([`crate::run::source::PointSource`]): the engine
//! simulates, writes and folds its scenarios in chunks of whole base rows or
//! trajectories (each replicate chunked on its own), with checkpoints,
//! shards and the GPU's batches exactly as for any study
//! ([`crate::run`]), so a ranking study can be sharded
//! (`--shard I/N`, then `chairsim merge`, which ranks the merged run:
//! [`rank_merged`]) and resumed (`--resume`). This module adds the ranking
//! to the finished run ([`RunHooks`]).
//!
//! Files, all put in place only when everything has succeeded:
//!
//! * `scenarios.csv`: Saltelli `replicate,base_index,block,<inputs>,<outputs>`
//!   with each base row's blocks in SALib's order (A, AB1..ABk, [BA1..BAk,]
//!   B), replicates one after the other; Morris `trajectory,step,<inputs>,
//!   <outputs>`. Inputs are written as in ordinary runs (numbers, `true` /
//!   `false`, choice labels); the outputs are the study's `outputs`, plus
//!   the ranked outputs and `status` if the study left them out (the
//!   analysis needs them: [`crate::run::written_outputs`]). This is the
//!   layout `chairsim sa analyze` reads.
//! * `summary.json`: the [`StudySummary`] of every scenario (as ordinary
//!   runs), the study, the manifest, the `groups` and a `ranking` object
//!   with the design (what `chairsim rank` needs to recompute the ranking).
//! * `ranking.csv`: `factor,output,method,index,ci_low,ci_high,rank`
//!   ([`write_ranking_csv`]).
//! * and whatever the caller writes beside them from the finished run
//!   ([`Beside`]; the binary's `run` writes `report.html` so, through
//!   `report::run_ranking_with_report`), put in place last.
//!
//! The ranking is computed by reading the written `scenarios.csv` back
//! ([`compute_ranking`]), exactly as `chairsim rank` does, so that `rank`
//! reproduces `ranking.csv` byte for byte.
//!
//! # Stopping rule
//!
//! With `target_ci = W`, `samples` is the most base rows N may reach: the
//! run evaluates N = [`crate::study::TARGET_N_START`] base rows per
//! replicate, then doubles N (the runner goes over the new base rows of
//! every replicate: design points are pure functions of their index) until
//! every ST interval of every ranked output has a half-width of at most W,
//! or N reaches `samples`. The files hold the N used, the rows in
//! replicate order. Since the scenario count is known only at the end,
//! such a run can be neither sharded nor resumed (exit code 2 saying so).
//!
//! # Failed scenarios
//!
//! The library's rule ([`crate::sensitivity`]): a scenario whose status is
//! not `ok`, or whose analysed output is missing, takes the smallest unit
//! its estimator needs with it — a Saltelli base row (all its blocks), a
//! Morris trajectory, a regression row — and the dropped units are counted
//! per output ([`OutputRanking::excluded`]), printed and reported.
//!
//! # Methods
//!
//! * `sobol` (Saltelli runs): ranks by the total index ST; S1 (and S2 with
//!   second order) are reported too. Intervals: Student-t over the
//!   independent replicates when there are two or more, else the
//!   percentile bootstrap over base rows.
//! * `morris` (Morris runs): ranks by μ*; σ and μ too; bootstrap intervals
//!   over trajectories.
//! * `prcc`, `src` (any run): partial rank correlation or standardised
//!   regression coefficients, ranked by magnitude; on a Saltelli run only
//!   the A and B rows are used (the independent draws).

use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;
use serde_json::{Value, json};

use crate::error::{Error, Result};
use crate::registry::{OutputKind, OutputSpec};
use crate::run::fold::Row;
use crate::run::outdir::OutDir;
use crate::run::output::AtomicFile;
use crate::run::source::PointSource;
pub use crate::run::source::{CONFIDENCE, DesignInfo, RESAMPLES};
use crate::run::{Engine, RunHooks, run_with_hooks};
use crate::sampling::space::{Factor, Group, Space, parse_distribution};
use crate::sensitivity::morris::morris_indices;
use crate::sensitivity::samples::{self, Exclusions};
use crate::sensitivity::sobol::{self, CiChoice, SaltelliOutputs, SobolOptions};
use crate::sensitivity::{AnalysisError, Interval, regression};
use crate::stats::StudySummary;
use crate::study::{Design, ModelKind, Study};

/// Scenarios per chunk, nominally (as the engine's [`crate::run::fold::CHUNK`]):
/// a ranking design's chunks are the whole base rows or trajectories that
/// fit in it.
pub const CHUNK_SCENARIOS: u64 = crate::run::fold::CHUNK;
/// The smallest prefix of the convergence curves.
const CONVERGENCE_START: u64 = 16;

/// A ranking method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Sobol,
    Morris,
    Prcc,
    Src,
    /// First-order indices from the run's own rows
    /// ([`crate::sensitivity::given_data`]), with PRCC beside them for the
    /// direction: the ranking every Monte Carlo report shows.
    GivenData,
}

impl Method {
    pub const ALL: [Method; 5] = [
        Method::Sobol,
        Method::Morris,
        Method::Prcc,
        Method::Src,
        Method::GivenData,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Method::Sobol => "sobol",
            Method::Morris => "morris",
            Method::Prcc => "prcc",
            Method::Src => "src",
            Method::GivenData => "given-data",
        }
    }

    pub fn parse(s: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == s)
    }

    /// The method a run of `sampler` is ranked with by default.
    pub fn default_for(sampler: &str) -> Method {
        match sampler {
            "saltelli" => Method::Sobol,
            "morris" => Method::Morris,
            _ => Method::Prcc,
        }
    }

    /// The file `chairsim rank` writes for this method on a run of
    /// `sampler`: `ranking.csv` for the run's own method, else
    /// `ranking-<method>.csv`.
    pub fn file_name(self, sampler: &str) -> String {
        if self == Method::default_for(sampler) {
            "ranking.csv".to_string()
        } else {
            format!("ranking-{}.csv", self.name())
        }
    }
}

// ---------------------------------------------------------------------------
// What a run directory says about itself

/// Reads summary.json's `ranking` object.
fn design_from_json(source: &str, v: &Value) -> Result<DesignInfo> {
    let bad = |key: &str, what: &str| {
        Error::input(
            source,
            format!("ranking.{key}"),
            format!("expected {what}; summary.json is written by `chairsim run`"),
        )
    };
    let u = |key: &str| {
        v.get(key)
            .and_then(Value::as_u64)
            .ok_or_else(|| bad(key, "a whole number"))
    };
    let f = |key: &str| {
        v.get(key)
            .and_then(Value::as_f64)
            .ok_or_else(|| bad(key, "a number"))
    };
    Ok(DesignInfo {
        sampler: v
            .get("sampler")
            .and_then(Value::as_str)
            .ok_or_else(|| bad("sampler", "\"saltelli\" or \"morris\""))?
            .to_string(),
        n: u("n")?,
        n_max: u("n_max")?,
        replicates: u("replicates")?,
        second_order: v
            .get("second_order")
            .and_then(Value::as_bool)
            .ok_or_else(|| bad("second_order", "true or false"))?,
        levels: u("levels")? as u32,
        target_ci: v.get("target_ci").and_then(Value::as_f64),
        rows_per_unit: u("rows_per_unit")? as usize,
        rank_outputs: v
            .get("rank_outputs")
            .and_then(Value::as_array)
            .ok_or_else(|| bad("rank_outputs", "an array of output names"))?
            .iter()
            .map(|x| x.as_str().map(str::to_string))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| bad("rank_outputs", "an array of output names"))?,
        resamples: u("resamples")? as usize,
        bootstrap_seed: u("bootstrap_seed")?,
        confidence: f("confidence")?,
    })
}

/// The models' headline outputs (shown as quantiles, then as events)
/// among `columns`, in that order.
pub fn headline_outputs(columns: &[String]) -> Vec<String> {
    ModelKind::ALL
        .into_iter()
        .flat_map(|m| {
            let h = m.headlines();
            h.quantiles.into_iter().chain(h.events)
        })
        .filter(|n| columns.iter().any(|o| o == n))
        .map(str::to_string)
        .collect()
}

/// A finished run, as its summary.json describes it.
#[derive(Clone, Debug)]
pub struct RunInfo {
    /// The summary.json path (for messages).
    pub source: String,
    pub study: String,
    /// "random", "lhs", "sobol", "saltelli" or "morris".
    pub sampler: String,
    /// The varied parameters as factors (names, distributions, labels).
    pub space: Space,
    /// The output columns of scenarios.csv.
    pub outputs: Vec<String>,
    /// Ranking runs only.
    pub design: Option<DesignInfo>,
    pub seed: u64,
}

impl RunInfo {
    /// Reads `dir/summary.json`.
    pub fn from_dir(dir: &Path) -> Result<Self> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path).map_err(|e| Error::unreadable(&path, e))?;
        let source = path.display().to_string();
        let v: Value = serde_json::from_str(&text).map_err(|e| {
            Error::input(
                &source,
                "summary.json",
                format!("not valid JSON ({e}); it is written by `chairsim run`"),
            )
        })?;
        RunInfo::from_json(&source, &v)
    }

    /// Reads a summary.json value; `source` names it in errors.
    pub fn from_json(source: &str, v: &Value) -> Result<Self> {
        let missing = |key: &str, what: &str| {
            Error::input(
                source,
                key,
                format!("missing or not {what}; summary.json is written by `chairsim run`"),
            )
        };
        let sampler = v
            .get("sampler")
            .and_then(Value::as_str)
            .ok_or_else(|| missing("sampler", "a string"))?
            .to_string();
        let varied = v
            .get("varied")
            .and_then(Value::as_array)
            .ok_or_else(|| missing("varied", "an array"))?;
        let mut factors = Vec::new();
        for (i, item) in varied.iter().enumerate() {
            let name = item
                .get("name")
                .and_then(Value::as_str)
                .ok_or_else(|| missing(&format!("varied[{i}].name"), "a string"))?;
            let field = format!("varied[{i}].distribution");
            let dist_json = item
                .get("distribution")
                .ok_or_else(|| missing(&field, "a distribution"))?;
            let dist_toml = toml::Value::try_from(dist_json).map_err(|e| {
                Error::input(source, &field, format!("not a distribution table: {e}"))
            })?;
            let dist = parse_distribution(source, &field, &dist_toml)?;
            factors.push(Factor {
                name: name.to_string(),
                dist,
            });
        }
        let mut space = Space::new(factors);
        space.source = source.to_string();
        // Ranking runs record the groups their design moved together (a
        // summary.json without them: every factor its own group).
        if let Some(groups) = v.get("groups").and_then(Value::as_array) {
            let mut parsed = Vec::new();
            let mut seen = vec![false; space.k()];
            for (g, item) in groups.iter().enumerate() {
                let field = format!("groups[{g}]");
                let name = item
                    .get("name")
                    .and_then(Value::as_str)
                    .ok_or_else(|| missing(&format!("{field}.name"), "a string"))?;
                let names = item
                    .get("members")
                    .and_then(Value::as_array)
                    .filter(|a| !a.is_empty())
                    .ok_or_else(|| missing(&format!("{field}.members"), "a non-empty array"))?;
                let mut members = Vec::new();
                for m in names {
                    let i = m
                        .as_str()
                        .and_then(|m| space.factors.iter().position(|f| f.name == m))
                        .filter(|&i| !seen[i])
                        .ok_or_else(|| {
                            missing(
                                &format!("{field}.members"),
                                "names of varied parameters, each in one group",
                            )
                        })?;
                    seen[i] = true;
                    members.push(i);
                }
                members.sort_unstable();
                parsed.push(Group {
                    name: name.to_string(),
                    members,
                });
            }
            if seen.iter().any(|s| !s) {
                return Err(missing("groups", "a grouping of every varied parameter"));
            }
            parsed.sort_by_key(|g| g.members[0]);
            space.groups = parsed;
        }
        let outputs = v
            .get("outputs")
            .and_then(Value::as_array)
            .ok_or_else(|| missing("outputs", "an array"))?
            .iter()
            .map(|x| x.as_str().map(str::to_string))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| missing("outputs", "an array of output names"))?;
        let design = match v.get("ranking") {
            Some(r) if !r.is_null() => Some(design_from_json(source, r)?),
            _ => None,
        };
        Ok(RunInfo {
            source: source.to_string(),
            study: v
                .get("study")
                .and_then(Value::as_str)
                .unwrap_or("study")
                .to_string(),
            sampler,
            space,
            outputs,
            design,
            seed: v.get("seed").and_then(Value::as_u64).unwrap_or(0),
        })
    }

    /// The outputs a Monte Carlo report ranks ([`Method::GivenData`]'s
    /// default): the models' headline outputs (quantiles, then events)
    /// among the run's columns.
    pub fn headline_outputs(&self) -> Vec<String> {
        headline_outputs(&self.outputs)
    }

    /// The outputs ranked when none are named: the design's, else the
    /// default rank outputs among the run's columns.
    pub fn default_rank_outputs(&self) -> Vec<String> {
        match &self.design {
            Some(d) => d.rank_outputs.clone(),
            None => ModelKind::Crash
                .default_rank_outputs()
                .into_iter()
                .chain(ModelKind::Ride.default_rank_outputs())
                .filter(|n| self.outputs.iter().any(|o| o == n))
                .map(|n| n.to_string())
                .collect(),
        }
    }
}

// ---------------------------------------------------------------------------
// Rankings

/// One kind of index over the factors (or factor pairs, for S2).
#[derive(Clone, Debug, PartialEq)]
pub struct IndexSet {
    /// The `method` column: "ST", "S1", "S2", "mu_star", "sigma", "mu",
    /// "PRCC", "SRC".
    pub name: &'static str,
    /// The factor (or `a:b` pair) of each value.
    pub labels: Vec<String>,
    pub values: Vec<f64>,
    pub ci: Vec<Interval>,
    /// Ranked by magnitude (signed indices) rather than value.
    pub signed: bool,
}

impl IndexSet {
    /// The 1-based rank of each value: the largest (in magnitude for
    /// signed indices) first, ties in label order.
    pub fn ranks(&self) -> Vec<usize> {
        let order = self.order();
        let mut ranks = vec![0; self.values.len()];
        for (r, &i) in order.iter().enumerate() {
            ranks[i] = r + 1;
        }
        ranks
    }

    /// The indices of the values from rank 1 down (a value that does not
    /// exist, NaN, last).
    pub fn order(&self) -> Vec<usize> {
        let key = |i: usize| {
            let v = self.values[i];
            if v.is_nan() {
                f64::NEG_INFINITY
            } else if self.signed {
                v.abs()
            } else {
                v
            }
        };
        let mut order: Vec<usize> = (0..self.values.len()).collect();
        order.sort_by(|&a, &b| key(b).total_cmp(&key(a)).then(a.cmp(&b)));
        order
    }
}

/// The main index per factor at one prefix of the data.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergencePoint {
    /// Base rows per replicate, trajectories or rows in the prefix.
    pub n: u64,
    pub values: Vec<f64>,
    pub ci: Vec<Interval>,
}

/// The ranking of the factors for one output.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputRanking {
    pub output: String,
    /// The index sets, the ranked one first; `Err`: why there are none
    /// (e.g. the output is constant).
    pub indices: std::result::Result<Vec<IndexSet>, String>,
    /// Units dropped by the failure rule.
    pub excluded: Exclusions,
    /// Units in the file.
    pub units: usize,
    /// The R² of the fit (src; prcc: on ranks).
    pub r2: Option<f64>,
    /// The ranked index on prefixes 2^m of the data, and on all of it.
    pub convergence: Vec<ConvergencePoint>,
}

impl OutputRanking {
    /// The ranked index set.
    pub fn main(&self) -> Option<&IndexSet> {
        self.indices.as_ref().ok().and_then(|v| v.first())
    }

    /// The units the estimate used.
    pub fn used(&self) -> usize {
        self.units.saturating_sub(self.excluded.total())
    }

    /// Why this ranking cannot bear weight, if it cannot, with the sample
    /// count that would let it: the top factor's interval wider than its
    /// index, or the first two factors' intervals overlapping. Intervals
    /// shrink as 1/√N, so an interval of width w on N units reaches width v
    /// at about N·(w/v)². `unit` names the units ("rows", "base rows").
    pub fn weakness(&self, unit: &str) -> Option<Weakness> {
        let m = self.main()?;
        let order = m.order();
        let &top = order.first()?;
        let n = self.used() as f64;
        let size = |i: usize| {
            if m.signed {
                m.values[i].abs()
            } else {
                m.values[i]
            }
        };
        let width = |i: usize| m.ci[i].high - m.ci[i].low;
        let (v, w) = (size(top), width(top));
        if !(v.is_finite() && w.is_finite()) {
            return None;
        }
        if v <= 0.0 || w > v {
            return Some(Weakness {
                message: format!(
                    "the intervals are wider than the indices they rank: the top factor `{}` has {} {} with a {:.0} % interval {} wide",
                    m.labels[top],
                    m.name,
                    short(m.values[top]),
                    100.0 * CONFIDENCE,
                    short(w),
                ),
                needed: (v > 0.0).then(|| (n * (w / v).powi(2)).ceil()),
                unit: unit.to_string(),
            });
        }
        let &second = order.get(1)?;
        let (lo_top, hi_second) = if m.signed {
            // In magnitude: the nearer-to-0 bound of the top, the farther
            // of the second.
            let near = |i: usize| {
                let c = m.ci[i];
                if c.low <= 0.0 && c.high >= 0.0 {
                    0.0
                } else {
                    c.low.abs().min(c.high.abs())
                }
            };
            let far = |i: usize| m.ci[i].low.abs().max(m.ci[i].high.abs());
            (near(top), far(second))
        } else {
            (m.ci[top].low, m.ci[second].high)
        };
        if !(lo_top.is_finite() && hi_second.is_finite()) || lo_top > hi_second {
            return None;
        }
        let gap = v - size(second);
        let spread = 0.5 * (w + width(second));
        Some(Weakness {
            message: format!(
                "the order of the first two factors is not resolved: the {:.0} % intervals of `{}` ({} {}) and `{}` ({}) overlap",
                100.0 * CONFIDENCE,
                m.labels[top],
                m.name,
                short(m.values[top]),
                m.labels[second],
                short(m.values[second]),
            ),
            needed: (gap > 0.0 && spread.is_finite()).then(|| (n * (spread / gap).powi(2)).ceil()),
            unit: unit.to_string(),
        })
    }
}

/// A ranking that cannot bear weight ([`OutputRanking::weakness`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Weakness {
    pub message: String,
    /// About how many units would resolve it (`None`: no estimate, the
    /// index being 0 or the two equal).
    pub needed: Option<f64>,
    pub unit: String,
}

impl std::fmt::Display for Weakness {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.message)?;
        match self.needed {
            Some(n) if n <= 1e12 => write!(
                f,
                "; about {} {} would resolve it (intervals shrink as 1/√N)",
                round_up_2(n),
                self.unit
            ),
            Some(_) => write!(
                f,
                "; more than 10^12 {} would be needed: the factors' effects may be equal",
                self.unit
            ),
            None => write!(
                f,
                "; no sample count would settle it: the estimates are equal (or the index is 0)"
            ),
        }
    }
}

/// A count rounded up to two significant digits (12 345 → 13 000).
fn round_up_2(n: f64) -> u64 {
    if n < 100.0 {
        return n.ceil() as u64;
    }
    let p = 10f64.powi(n.log10().floor() as i32 - 1);
    ((n / p).ceil() * p) as u64
}

/// A number in a message: 3 significant digits.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    if x.abs() >= 1e-3 {
        format!("{x:.digits$}")
    } else {
        format!("{x:.2e}")
    }
}

/// The factors of a run ranked for each of some outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Ranking {
    pub method: Method,
    pub factors: Vec<String>,
    pub outputs: Vec<OutputRanking>,
    /// What the excluded units are: "base rows", "trajectories", "rows".
    pub unit: &'static str,
    /// How the intervals were made, for people.
    pub intervals: String,
    pub confidence: f64,
}

fn sobol_sets(factors: &[String], ix: &sobol::SobolIndices, second_order: bool) -> Vec<IndexSet> {
    let mut sets = vec![
        IndexSet {
            name: "ST",
            labels: factors.to_vec(),
            values: ix.st.clone(),
            ci: ix.st_ci.clone(),
            signed: false,
        },
        IndexSet {
            name: "S1",
            labels: factors.to_vec(),
            values: ix.s1.clone(),
            ci: ix.s1_ci.clone(),
            signed: false,
        },
    ];
    if second_order {
        sets.push(IndexSet {
            name: "S2",
            labels: sobol::pairs(factors.len())
                .into_iter()
                .map(|(g, h)| format!("{}:{}", factors[g], factors[h]))
                .collect(),
            values: ix.s2.clone(),
            ci: ix.s2_ci.clone(),
            signed: false,
        });
    }
    sets
}

/// Prefix sizes for convergence: 16, 32, … below `n`, then `n`.
fn prefixes(n: u64, start: u64) -> Vec<u64> {
    let mut v = Vec::new();
    let mut p = start;
    while p < n {
        v.push(p);
        p *= 2;
    }
    v.push(n);
    v
}

/// An index of independent rows on the prefixes 16, 32, … (from `start`)
/// and on all of them: `at(x, y)` on each prefix of the factor columns `x`
/// and the output `y` gives its values and intervals (`None`: none there).
fn row_prefix_curve(
    x: &[Vec<f64>],
    y: &[f64],
    start: u64,
    mut at: impl FnMut(&[Vec<f64>], &[f64]) -> Option<(Vec<f64>, Vec<Interval>)>,
) -> Vec<ConvergencePoint> {
    prefixes(y.len() as u64, start)
        .into_iter()
        .filter_map(|n| {
            let n = n as usize;
            let xs: Vec<Vec<f64>> = x.iter().map(|c| c[..n].to_vec()).collect();
            let (values, ci) = at(&xs, &y[..n])?;
            Some(ConvergencePoint {
                n: n as u64,
                values,
                ci,
            })
        })
        .collect()
}

fn around(x: f64, h: f64) -> Interval {
    Interval {
        low: x - h,
        high: x + h,
    }
}

/// Ranks the factors of the run described by `info` from its scenario file
/// `scenarios`, for `outputs` by `method`. An output without indices (a
/// constant output, too few usable units) gets an `Err` entry, not an error.
pub fn compute_ranking(
    scenarios: &Path,
    info: &RunInfo,
    method: Method,
    outputs: &[String],
) -> Result<Ranking> {
    let wrong = |need: &str| {
        Error::input(
            "command line",
            "--method",
            format!(
                "{} needs a run of sampler = \"{need}\"; this run's sampler is \"{}\" (prcc and src rank any run)",
                method.name(),
                info.sampler
            ),
        )
    };
    if info.space.k() == 0 {
        return Err(Error::input(
            &info.source,
            "varied",
            "the run varies no parameter: there is nothing to rank",
        ));
    }
    for (i, o) in outputs.iter().enumerate() {
        if !info.outputs.contains(o) {
            return Err(Error::input(
                "command line",
                "--output",
                format!(
                    "`{o}` is not an output column of this run; its columns are {}",
                    info.outputs.join(", ")
                ),
            ));
        }
        let rankable = crate::study::output_spec_named(o)
            .is_none_or(|s| !matches!(s.kind, OutputKind::Label(_)));
        if !rankable {
            return Err(Error::input(
                "command line",
                "--output",
                format!("`{o}` is a label output; rank a real or true/false output"),
            ));
        }
        if outputs[..i].contains(o) {
            return Err(Error::input(
                "command line",
                "--output",
                format!("`{o}` is given twice"),
            ));
        }
        let estimator = match method {
            Method::Sobol => Some("Sobol' indices"),
            Method::Morris => Some("Morris elementary effects"),
            Method::Prcc | Method::Src | Method::GivenData => None,
        };
        let refusal = estimator.and_then(|e| {
            crate::study::output_spec_named(o).and_then(|s| s.design_rank_refusal(e))
        });
        if let Some(why) = refusal {
            return Err(Error::input("command line", "--output", why));
        }
    }
    let design = info.design.as_ref();
    let confidence = design.map_or(CONFIDENCE, |d| d.confidence);
    let resamples = design.map_or(RESAMPLES, |d| d.resamples);
    let boot_seed = design.map_or(info.seed, |d| d.bootstrap_seed);
    let factors: Vec<String> = info.space.factors.iter().map(|f| f.name.clone()).collect();
    // The designs' estimators rank groups (each factor its own when the run
    // has no [groups]); the regression methods rank factors.
    let groups = info.space.group_names();
    let space = &info.space;
    match method {
        Method::Sobol => {
            if info.sampler != "saltelli" {
                return Err(wrong("saltelli"));
            }
            let t = samples::read_saltelli(scenarios, outputs, Some(space))?;
            let opts = SobolOptions {
                ci: CiChoice::Auto,
                resamples,
                seed: boot_seed,
                level: confidence,
            };
            let out = t
                .data
                .par_iter()
                .enumerate()
                .map(|(o, reps)| {
                    let indices = sobol::sobol_indices(reps, &opts)
                        .map(|ix| sobol_sets(&groups, &ix, t.second_order))
                        .map_err(|e| e.to_string());
                    let convergence = if indices.is_ok() {
                        prefixes(t.n, CONVERGENCE_START)
                            .into_iter()
                            .filter_map(|n| {
                                let pre: Vec<SaltelliOutputs> =
                                    reps.iter().map(|r| r.prefix(n)).collect();
                                let ix = sobol::sobol_indices(&pre, &opts).ok()?;
                                Some(ConvergencePoint {
                                    n,
                                    values: ix.st,
                                    ci: ix.st_ci,
                                })
                            })
                            .collect()
                    } else {
                        Vec::new()
                    };
                    OutputRanking {
                        output: outputs[o].clone(),
                        indices,
                        excluded: t.excluded[o],
                        units: t.base_rows,
                        r2: None,
                        convergence,
                    }
                })
                .collect();
            let m = t.replicates.len();
            Ok(Ranking {
                method,
                factors: groups,
                outputs: out,
                unit: "base rows",
                intervals: if m >= 2 {
                    format!(
                        "Student-t over {m} independent scrambles (honest under QMC), {:.0} %",
                        100.0 * confidence
                    )
                } else {
                    format!(
                        "percentile bootstrap over base rows, {resamples} resamples, {:.0} % (treats the QMC rows as independent: conservative)",
                        100.0 * confidence
                    )
                },
                confidence,
            })
        }
        Method::Morris => {
            if info.sampler != "morris" {
                return Err(wrong("morris"));
            }
            let levels = design.map_or(crate::study::DEFAULT_MORRIS_LEVELS, |d| d.levels);
            let t = samples::read_morris(scenarios, outputs, Some(space), levels)?;
            let out = t
                .data
                .par_iter()
                .enumerate()
                .map(|(o, d)| {
                    let sets = |m: &crate::sensitivity::MorrisIndices| {
                        let g = m.mu.len();
                        vec![
                            IndexSet {
                                name: "mu_star",
                                labels: groups.clone(),
                                values: m.mu_star.clone(),
                                ci: (0..g)
                                    .map(|i| around(m.mu_star[i], m.mu_star_ci[i]))
                                    .collect(),
                                signed: false,
                            },
                            IndexSet {
                                name: "sigma",
                                labels: groups.clone(),
                                values: m.sigma.clone(),
                                ci: (0..g).map(|i| around(m.sigma[i], m.sigma_ci[i])).collect(),
                                signed: false,
                            },
                            IndexSet {
                                name: "mu",
                                labels: groups.clone(),
                                values: m.mu.clone(),
                                ci: (0..g).map(|i| around(m.mu[i], m.mu_ci[i])).collect(),
                                signed: true,
                            },
                        ]
                    };
                    let indices = morris_indices(d, resamples, boot_seed, confidence)
                        .map(|m| sets(&m))
                        .map_err(|e| e.to_string());
                    let r = d.trajectories() as u64;
                    let convergence = if indices.is_ok() {
                        prefixes(r, 8)
                            .into_iter()
                            .filter_map(|n| {
                                let m = morris_indices(
                                    &d.prefix(n as usize),
                                    resamples,
                                    boot_seed,
                                    confidence,
                                )
                                .ok()?;
                                let g = m.mu.len();
                                Some(ConvergencePoint {
                                    n,
                                    ci: (0..g)
                                        .map(|i| around(m.mu_star[i], m.mu_star_ci[i]))
                                        .collect(),
                                    values: m.mu_star,
                                })
                            })
                            .collect()
                    } else {
                        Vec::new()
                    };
                    OutputRanking {
                        output: outputs[o].clone(),
                        indices,
                        excluded: t.excluded[o],
                        units: t.trajectories,
                        r2: None,
                        convergence,
                    }
                })
                .collect();
            Ok(Ranking {
                method,
                factors: groups,
                outputs: out,
                unit: "trajectories",
                intervals: format!(
                    "bootstrap over trajectories, {resamples} resamples, half-widths z·sd, {:.0} %",
                    100.0 * confidence
                ),
                confidence,
            })
        }
        Method::GivenData => {
            let keep: &[&str] = &["A", "B"];
            let keep = (info.sampler == "saltelli").then_some(("block", keep));
            let t = samples::read_points_where(scenarios, outputs, space, keep)?;
            Ok(given_data_ranking(
                space,
                outputs,
                t.data,
                &t.excluded,
                t.rows,
                &info.sampler,
                boot_seed,
            ))
        }
        Method::Prcc | Method::Src => {
            let keep: &[&str] = &["A", "B"];
            let keep = (info.sampler == "saltelli").then_some(("block", keep));
            let t = samples::read_points_where(scenarios, outputs, space, keep)?;
            type F = fn(
                &[Vec<f64>],
                &[f64],
                f64,
            )
                -> std::result::Result<regression::RegressionIndices, AnalysisError>;
            let (name, f): (&'static str, F) = match method {
                Method::Src => ("SRC", regression::src),
                _ => ("PRCC", regression::prcc),
            };
            let k = factors.len();
            let out = t
                .data
                .par_iter()
                .enumerate()
                .map(|(o, (x, y))| {
                    let fit = f(x, y, confidence);
                    let r2 = fit.as_ref().ok().map(|r| r.r2);
                    let indices = fit
                        .map(|r| {
                            vec![IndexSet {
                                name,
                                labels: factors.clone(),
                                values: r.coef,
                                ci: r.ci,
                                signed: true,
                            }]
                        })
                        .map_err(|e| e.to_string());
                    let convergence = if indices.is_ok() {
                        let start = ((k + 4) as u64).next_power_of_two().max(CONVERGENCE_START);
                        row_prefix_curve(x, y, start, |xs, ys| {
                            f(xs, ys, confidence).ok().map(|r| (r.coef, r.ci))
                        })
                    } else {
                        Vec::new()
                    };
                    OutputRanking {
                        output: outputs[o].clone(),
                        indices,
                        excluded: t.excluded[o],
                        units: t.rows,
                        r2,
                        convergence,
                    }
                })
                .collect();
            Ok(Ranking {
                method,
                factors,
                outputs: out,
                unit: "rows",
                intervals: if method == Method::Src {
                    format!(
                        "normal-theory OLS (t, n − k − 1 degrees of freedom), {:.0} %",
                        100.0 * confidence
                    )
                } else {
                    format!(
                        "Fisher z (n − k − 2 degrees of freedom), {:.0} %",
                        100.0 * confidence
                    )
                },
                confidence,
            })
        }
    }
}

/// The factors of a sample ranked by their first-order indices from the
/// given data ([`crate::sensitivity::given_data`]), with PRCC beside them
/// for the direction of the factors that have one (every factor but a
/// choice of more than two values). `data` holds, per output, the factor
/// columns (in `space`'s order, choices as label indices) and the output
/// over the rows kept; `excluded` the rows dropped, of `units` rows.
pub fn given_data_ranking(
    space: &Space,
    outputs: &[String],
    data: Vec<(Vec<Vec<f64>>, Vec<f64>)>,
    excluded: &[Exclusions],
    units: usize,
    sampler: &str,
    seed: u64,
) -> Ranking {
    use crate::sensitivity::given_data::{self, FactorKind, GivenDataOptions};
    let factors: Vec<String> = space.factors.iter().map(|f| f.name.clone()).collect();
    let kinds: Vec<FactorKind> = space
        .factors
        .iter()
        .map(|f| match f.dist {
            crate::sampling::dist::Distribution::Choice { .. }
            | crate::sampling::dist::Distribution::Bernoulli { .. } => FactorKind::Categorical,
            _ => FactorKind::Real,
        })
        .collect();
    // A direction exists for a real or true/false factor and for a choice
    // of two values (the second against the first), not for more.
    let ordered: Vec<usize> = space
        .factors
        .iter()
        .enumerate()
        .filter(|(_, f)| {
            !matches!(&f.dist, crate::sampling::dist::Distribution::Choice { values, .. } if values.len() > 2)
        })
        .map(|(i, _)| i)
        .collect();
    let opts = GivenDataOptions {
        resamples: RESAMPLES,
        seed,
        level: CONFIDENCE,
    };
    let nan = Interval {
        low: f64::NAN,
        high: f64::NAN,
    };
    let out = data
        .into_par_iter()
        .enumerate()
        .map(|(o, (x, y))| {
            let fit = given_data::first_order(&x, &kinds, &y, &opts);
            let indices = fit
                .map(|ix| {
                    let mut sets = vec![IndexSet {
                        name: "S1",
                        labels: factors.clone(),
                        values: ix.s1,
                        ci: ix.ci,
                        signed: false,
                    }];
                    let xo: Vec<Vec<f64>> = ordered.iter().map(|&i| x[i].clone()).collect();
                    if let Ok(p) = regression::prcc(&xo, &y, CONFIDENCE) {
                        let mut values = vec![f64::NAN; factors.len()];
                        let mut ci = vec![nan; factors.len()];
                        for (j, &i) in ordered.iter().enumerate() {
                            values[i] = p.coef[j];
                            ci[i] = p.ci[j];
                        }
                        sets.push(IndexSet {
                            name: "PRCC",
                            labels: factors.clone(),
                            values,
                            ci,
                            signed: true,
                        });
                    }
                    sets
                })
                .map_err(|e| e.to_string());
            // The curves' intervals with a fifth of the resamples: they show
            // how the estimate settles, the last point's (all rows) are
            // the ranking's own.
            let curve_opts = GivenDataOptions {
                resamples: RESAMPLES / 5,
                ..opts
            };
            let convergence = match &indices {
                Ok(sets) => row_prefix_curve(&x, &y, 64, |xs, ys| {
                    if ys.len() == y.len() {
                        return Some((sets[0].values.clone(), sets[0].ci.clone()));
                    }
                    given_data::first_order(xs, &kinds, ys, &curve_opts)
                        .ok()
                        .map(|r| (r.s1, r.ci))
                }),
                Err(_) => Vec::new(),
            };
            OutputRanking {
                output: outputs[o].clone(),
                indices,
                excluded: excluded[o],
                units,
                r2: None,
                convergence,
            }
        })
        .collect();
    Ranking {
        method: Method::GivenData,
        factors,
        outputs: out,
        unit: "rows",
        intervals: format!(
            "S1: percentile bootstrap over rows, recentred on the estimate, {RESAMPLES} resamples{}; PRCC: Fisher z; {:.0} %",
            if sampler == "sobol" || sampler == "saltelli" {
                " (treats the quasi-random rows as independent: conservative)"
            } else {
                ""
            },
            100.0 * CONFIDENCE
        ),
        confidence: CONFIDENCE,
    }
}

/// Ranks a finished run in `dir` (its summary.json and scenarios.csv): by
/// `method` (default: the run's own, [`Method::default_for`]), for
/// `outputs` (default: [`RunInfo::default_rank_outputs`]).
pub fn rank_dir(
    dir: &Path,
    method: Option<Method>,
    outputs: Option<&[String]>,
) -> Result<(RunInfo, Ranking)> {
    let info = RunInfo::from_dir(dir)?;
    let method = method.unwrap_or(Method::default_for(&info.sampler));
    let outputs = match outputs {
        Some(o) => o.to_vec(),
        // The outputs the report ranks by this method, for the same table.
        None if method == Method::GivenData && info.design.is_none() => info.headline_outputs(),
        None => info.default_rank_outputs(),
    };
    if outputs.is_empty() {
        return Err(Error::input(
            "command line",
            "--output",
            format!(
                "the run has none of the default outputs ({}, {}); name one with --output; its columns are {}",
                ModelKind::Crash.default_rank_outputs().join(", "),
                ModelKind::Ride.default_rank_outputs().join(", "),
                info.outputs.join(", ")
            ),
        ));
    }
    let ranking = compute_ranking(&dir.join("scenarios.csv"), &info, method, &outputs)?;
    Ok((info, ranking))
}

/// The outputs a ranking file (`ranking.csv`, `ranking-<method>.csv`)
/// ranks, in its order.
fn ranked_outputs(path: &Path) -> Result<Vec<String>> {
    let file = std::fs::File::open(path).map_err(|e| Error::unreadable(path, e))?;
    let mut r = csv::Reader::from_reader(std::io::BufReader::new(file));
    let csv_error = |e: csv::Error| Error::Csv {
        path: path.to_path_buf(),
        source: e,
    };
    let column = r
        .headers()
        .map_err(csv_error)?
        .iter()
        .position(|h| h == "output")
        .ok_or_else(|| {
            Error::input(
                path.display().to_string(),
                "output",
                "no `output` column; ranking files are written by chairsim rank",
            )
        })?;
    let mut outputs: Vec<String> = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(csv_error)?;
        let o = rec.get(column).unwrap_or("");
        if !outputs.iter().any(|x| x == o) {
            outputs.push(o.to_string());
        }
    }
    Ok(outputs)
}

/// The rankings of the run in `dir` once `new` is added: `new`, and every
/// other method whose file is in `dir` recomputed from scenarios.csv for
/// the outputs that file lists (so `chairsim rank` adds a section to the
/// report beside the earlier ones instead of replacing them), in
/// [`Method::ALL`] order.
pub fn rankings_beside(dir: &Path, info: &RunInfo, new: Ranking) -> Result<Vec<Ranking>> {
    let mut all = Vec::new();
    let mut new = Some(new);
    for m in Method::ALL {
        if new.as_ref().is_some_and(|n| n.method == m) {
            all.extend(new.take());
            continue;
        }
        let file = dir.join(m.file_name(&info.sampler));
        if !file.is_file() {
            continue;
        }
        let outputs = ranked_outputs(&file)?;
        if outputs.is_empty() {
            continue;
        }
        all.push(compute_ranking(
            &dir.join("scenarios.csv"),
            info,
            m,
            &outputs,
        )?);
    }
    Ok(all)
}

/// A number of ranking.csv; a value that does not exist (the PRCC of a
/// choice of more than two values) is empty.
fn num(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

/// `factor,output,method,index,ci_low,ci_high,rank`: per output (in order),
/// per index set (the ranked one first), the factors from rank 1 down.
pub fn ranking_csv(r: &Ranking) -> String {
    let mut s = String::from("factor,output,method,index,ci_low,ci_high,rank\n");
    for o in &r.outputs {
        let Ok(sets) = &o.indices else { continue };
        for set in sets {
            let ranks = set.ranks();
            for i in set.order() {
                s.push_str(&format!(
                    "{},{},{},{},{},{},{}\n",
                    set.labels[i],
                    o.output,
                    set.name,
                    num(set.values[i]),
                    num(set.ci[i].low),
                    num(set.ci[i].high),
                    if set.values[i].is_nan() {
                        String::new()
                    } else {
                        ranks[i].to_string()
                    }
                ));
            }
        }
    }
    s
}

/// Writes [`ranking_csv`] to `path`, atomically.
pub fn write_ranking_csv(path: &Path, r: &Ranking) -> Result<()> {
    crate::run::output::write_atomically(path, |w| w.write_all(ranking_csv(r).as_bytes()))
}

// ---------------------------------------------------------------------------
// Running a ranking study

/// How to run a ranking study: the engine's options ([`crate::run::RunOptions`];
/// `samples` overrides the study's base rows or trajectories).
pub use crate::run::RunOptions;

/// The warning a Saltelli ranking run gets when its base-row count
/// (`samples`, as the caller names it in `given`: `--samples`) is not a
/// power of two, where the scrambled Sobol' base loses its net property.
pub fn saltelli_samples_warning(
    study: &Study,
    samples: Option<u64>,
    given: &str,
) -> Option<String> {
    let n = samples.filter(|n| !n.is_power_of_two())?;
    (study.sampler_name() == "saltelli").then(|| {
        format!(
            "{given} {n} is not a power of two: the Saltelli base is a scrambled Sobol' net only at powers of two ({} is the next)",
            n.next_power_of_two()
        )
    })
}

/// The stopping rule's course.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetOutcome {
    pub target: f64,
    /// Whether every ST half-width reached the target.
    pub reached: bool,
    /// (N, widest ST half-width) after each stage.
    pub history: Vec<(u64, f64)>,
}

/// What a ranking run did.
#[derive(Clone, Debug)]
pub struct RunResult {
    pub design: DesignInfo,
    /// Scenarios simulated (all replicates and blocks).
    pub scenarios: u64,
    pub seed: u64,
    pub threads: usize,
    /// Wall time of the simulation and the scenario file, s.
    pub wall_s: f64,
    /// Wall time of everything (analysis and the files written beside
    /// included), s.
    pub total_s: f64,
    pub scenario_steps: u64,
    pub summary: StudySummary,
    /// Per varied parameter: the scenarios whose value was clamped.
    pub clamped: Vec<u64>,
    pub ranking: Ranking,
    pub target: Option<TargetOutcome>,
    pub summary_json: Value,
    pub scenarios_csv: PathBuf,
    pub summary_path: PathBuf,
    pub ranking_csv: PathBuf,
    /// The engine's account of the run (backend, resumption, …).
    pub run: crate::run::RunResult,
}

/// A finished ranking run whose files are written but not yet in place:
/// what a file written beside them ([`Beside`]) is made from.
pub struct Finished<'a> {
    /// Where the run's files are written: the results directory's staging
    /// directory ([`crate::run::outdir`]).
    pub dir: &'a Path,
    /// The run's summary.json.
    pub summary: &'a Value,
    /// The run's scenarios.csv, still the partial file.
    pub scenarios: &'a Path,
    /// The varied parameters, as factors.
    pub space: &'a Space,
    pub ranking: &'a Ranking,
}

/// Writes files beside a ranking run's own from the finished run (the
/// binary's `report.html`): they are put in place after the run's files,
/// in the order returned, and an error leaves none of them. `&|_|
/// Ok(Vec::new())` writes none.
pub type Beside<'a> = dyn Fn(&Finished<'_>) -> Result<Vec<AtomicFile>> + 'a;

/// The column index of the `status` output and its `ok` code.
fn status_ok(registry: &[OutputSpec]) -> (usize, f64) {
    let i = registry
        .iter()
        .position(|o| o.name == "status")
        .expect("every output registry has a status");
    let OutputKind::Label(labels) = registry[i].kind else {
        unreachable!("status is a label")
    };
    (
        i,
        labels.iter().position(|l| *l == "ok").expect("ok status") as f64,
    )
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |e| Error::io("cannot write", path, e)
}

/// Adds what the ranking says about itself to a ranking run's summary.json
/// `ranking` object: the method, the intervals, the exclusions per output
/// and, under target_ci, the stopping rule's course.
fn amend_summary(
    summary: &mut Value,
    method: Method,
    ranking: &Ranking,
    target: Option<&TargetOutcome>,
) {
    let mut excl = serde_json::Map::new();
    for o in &ranking.outputs {
        excl.insert(
            o.output.clone(),
            json!({
                "units": o.units,
                "unit": ranking.unit,
                "not_ok": o.excluded.not_ok,
                "missing": o.excluded.missing,
                "error": o.indices.as_ref().err(),
            }),
        );
    }
    if let Some(Value::Object(r)) = summary.get_mut("ranking") {
        r.insert("method".into(), json!(method.name()));
        r.insert("intervals".into(), json!(ranking.intervals));
        r.insert("exclusions".into(), Value::Object(excl));
        if let Some(t) = target {
            r.insert(
                "target_history".into(),
                json!(
                    t.history
                        .iter()
                        .map(|(n, w)| json!({"n": n, "widest_st_half_width": w}))
                        .collect::<Vec<_>>()
                ),
            );
            r.insert("target_reached".into(), json!(t.reached));
        }
    }
}

/// Puts a staged run's scenario file (stage after stage, each replicate
/// after replicate) back in replicate order, as the file of a run of its
/// final N holds it: the rows of each replicate keep their order.
fn in_replicate_order(csv: &Path, replicates: u64) -> Result<()> {
    use std::io::BufRead;
    let rerr = |e| Error::io("cannot read", csv, e);
    let werr = io_err(csv);
    let dir = csv.parent().unwrap_or(Path::new("."));
    let mut parts: Vec<BufWriter<std::fs::File>> = (0..replicates)
        .map(|_| {
            tempfile::tempfile_in(dir)
                .map(|f| BufWriter::with_capacity(1 << 20, f))
                .map_err(|e| Error::io("cannot create a temporary file in", dir, e))
        })
        .collect::<Result<_>>()?;
    let mut r = std::io::BufReader::with_capacity(1 << 20, std::fs::File::open(csv).map_err(rerr)?);
    let mut header = Vec::new();
    r.read_until(b'\n', &mut header).map_err(rerr)?;
    let mut line = Vec::new();
    loop {
        line.clear();
        if r.read_until(b'\n', &mut line).map_err(rerr)? == 0 {
            break;
        }
        let m: usize = line
            .split(|&b| b == b',')
            .next()
            .and_then(|f| std::str::from_utf8(f).ok())
            .and_then(|f| f.parse().ok())
            .filter(|&m| m < parts.len())
            .ok_or_else(|| {
                Error::input(
                    csv.display().to_string(),
                    "replicate",
                    "a row without its replicate",
                )
            })?;
        parts[m].write_all(&line).map_err(&werr)?;
    }
    let mut out = tempfile::NamedTempFile::new_in(dir)
        .map_err(|e| Error::io("cannot create a temporary file in", dir, e))?;
    {
        let mut w = BufWriter::with_capacity(1 << 20, out.as_file_mut());
        w.write_all(&header).map_err(&werr)?;
        for p in parts {
            let mut f = p.into_inner().map_err(|e| werr(e.into_error()))?;
            f.rewind().map_err(&werr)?;
            std::io::copy(&mut f, &mut w).map_err(&werr)?;
        }
        w.flush().map_err(&werr)?;
    }
    out.as_file().sync_data().map_err(&werr)?;
    out.persist(csv)
        .map_err(|e| Error::io("cannot rename into", csv, e.error))?;
    Ok(())
}

/// The ranking study's additions to the engine's run: the stopping rule's
/// data and decision (Saltelli with target_ci), then the ranking from the
/// finished scenario file, ranking.csv and the files written beside.
struct RankingHooks<'a> {
    study: &'a Study,
    dir: PathBuf,
    seed: u64,
    target: Option<f64>,
    second_order: bool,
    status_col: usize,
    ok_code: f64,
    /// Per ranked output, per replicate: the stopping rule's data.
    data: Vec<Vec<SaltelliOutputs>>,
    history: Vec<(u64, f64)>,
    outcome: Option<TargetOutcome>,
    ranking: Option<Ranking>,
    beside: &'a Beside<'a>,
    /// `--samples`: the most N may reach.
    n_max_override: Option<u64>,
}

impl RankingHooks<'_> {
    fn reset(&mut self) {
        let k = self.study.dims();
        let reps = match self.study.design {
            Design::Saltelli(set) => set.replicates as usize,
            _ => 0,
        };
        let second_order = self.second_order;
        self.data = self
            .study
            .rank_outputs
            .iter()
            .map(|_| vec![SaltelliOutputs::new(k, second_order); reps])
            .collect();
        self.history.clear();
        self.outcome = None;
        self.ranking = None;
    }
}

impl RunHooks for RankingHooks<'_> {
    fn start(&mut self) {
        self.reset();
    }

    fn rows(&mut self, source: &PointSource, first: u64, rows: &[Row]) {
        if self.target.is_none() {
            return;
        }
        let PointSource::Saltelli(s) = source else {
            return;
        };
        let k = self.study.dims();
        let rpb = s.rows_per_base() as usize;
        // A chunk is whole base rows.
        for (i, base_rows) in rows.chunks(rpb).enumerate() {
            let (m, base, _) = s.coords(first + (i * rpb) as u64);
            let ok = base_rows
                .iter()
                .all(|r| r.outputs[self.status_col] == self.ok_code);
            for (o, &oc) in self.study.rank_outputs.iter().enumerate() {
                let mut slots = vec![0.0; rpb];
                for (row, b) in base_rows.iter().zip(s.blocks()) {
                    slots[b.slot(k)] = row.outputs[oc];
                }
                if ok && slots.iter().all(|v| v.is_finite()) {
                    self.data[o][m as usize].push(base, &slots);
                }
            }
        }
    }

    fn stop(&mut self, end: u64) -> Result<bool> {
        let Some(w_target) = self.target else {
            return Ok(false);
        };
        let Design::Saltelli(set) = self.study.design else {
            return Ok(false);
        };
        let per_base =
            (self.study.group_members().len() as u64 * if set.second_order { 2 } else { 1 } + 2)
                * set.replicates;
        let n = end / per_base.max(1);
        let sopts = SobolOptions {
            ci: CiChoice::Auto,
            resamples: RESAMPLES,
            seed: self.seed,
            level: CONFIDENCE,
        };
        // The widest ST half-width over the ranked outputs that have
        // indices (a constant output has none, and no width).
        let width = self
            .data
            .par_iter()
            .filter_map(|reps| sobol::sobol_indices(reps, &sopts).ok())
            .map(|ix| ix.max_st_half_width())
            .reduce(|| 0.0, f64::max);
        self.history.push((n, width));
        let n_max = self.n_max();
        let reached = width <= w_target;
        if reached || n >= n_max {
            self.outcome = Some(TargetOutcome {
                target: w_target,
                reached,
                history: self.history.clone(),
            });
            return Ok(true);
        }
        Ok(false)
    }

    fn finish(
        &mut self,
        source: &PointSource,
        csv: &Path,
        summary: &mut Value,
        _result: &crate::run::RunResult,
    ) -> Result<Vec<AtomicFile>> {
        if let PointSource::Saltelli(s) = source
            && s.stages.len() > 1
            && s.replicates() > 1
        {
            in_replicate_order(csv, s.replicates())?;
        }
        let summary_path = self.dir.join("summary.json");
        let run_info = RunInfo::from_json(&summary_path.display().to_string(), summary)?;
        let method = Method::default_for(self.study.sampler_name());
        let rank_outputs: Vec<String> = self
            .study
            .rank_outputs
            .iter()
            .map(|&o| self.study.output_specs()[o].name.to_string())
            .collect();
        let ranking = compute_ranking(csv, &run_info, method, &rank_outputs)?;
        amend_summary(summary, method, &ranking, self.outcome.as_ref());
        let ranking_path = self.dir.join("ranking.csv");
        let mut ranking_file = AtomicFile::create(&ranking_path)?;
        ranking_file
            .write_all(ranking_csv(&ranking).as_bytes())
            .map_err(io_err(&ranking_path))?;
        let mut files = vec![ranking_file];
        files.extend((self.beside)(&Finished {
            dir: &self.dir,
            summary,
            scenarios: csv,
            space: &run_info.space,
            ranking: &ranking,
        })?);
        self.ranking = Some(ranking);
        Ok(files)
    }
}

impl RankingHooks<'_> {
    fn n_max(&self) -> u64 {
        self.n_max_override.unwrap_or(self.study.samples)
    }
}

/// Runs a ranking study (see the module documentation) on the engine's
/// one runner: writes scenarios.csv, summary.json and ranking.csv into
/// `opts.out_dir`, and what `beside` makes of the finished run after them.
/// `--resume` ([`RunOptions::resume`]) goes on from a checkpoint as for
/// any study; a shard ([`RunOptions::shard`]) is run with
/// [`crate::run::run_study`] and ranked after [`merge_ranked`].
/// `progress(done, most)` is called on the calling thread after each chunk
/// (`most`: the scenarios of the largest N).
pub fn run_ranking(
    study: &Study,
    opts: &RunOptions,
    progress: &dyn Fn(u64, u64),
    beside: &Beside<'_>,
) -> Result<RunResult> {
    if !study.is_ranking() {
        return Err(Error::input(
            &study.source,
            "study.sampler",
            format!(
                "sampler \"{}\" is not a ranking design; use \"saltelli\" or \"morris\" (or `chairsim rank DIR --method prcc` on a finished run)",
                study.sampler_name()
            ),
        ));
    }
    if opts.shard.is_some() {
        return Err(Error::input(
            "command line",
            "--shard",
            "a shard of a ranking study is ranked after `chairsim merge`: run it with engine::run_study",
        ));
    }
    let t_start = Instant::now();
    let out = &opts.out_dir;
    let (_, plan, _) = crate::run::planned(study, opts)?;
    let most = plan.total();
    let held = OutDir::acquire(out)?;
    let seed = opts.seed.unwrap_or(study.seed);
    let (status_col, ok_code) = status_ok(study.output_specs());
    let (target, second_order) = match study.design {
        Design::Saltelli(set) => (set.target_ci, set.second_order),
        _ => (None, false),
    };
    let mut hooks = RankingHooks {
        study,
        dir: held.staging().to_path_buf(),
        seed,
        target,
        second_order,
        status_col,
        ok_code,
        data: Vec::new(),
        history: Vec::new(),
        outcome: None,
        ranking: None,
        beside,
        n_max_override: opts.samples,
    };
    let result = Engine::for_study(study, opts.backend, opts.precision).and_then(|engine| {
        run_with_hooks(
            study,
            opts,
            &engine,
            &|done| progress(done, most),
            &mut hooks,
            held.staging(),
        )
    });
    let run = result?;
    held.commit()?;
    Ok(RunResult {
        design: run.design.clone().expect("a ranking run has a design"),
        scenarios: run.scenarios.end - run.scenarios.start,
        seed,
        threads: run.threads,
        wall_s: run.wall_s,
        total_s: t_start.elapsed().as_secs_f64(),
        scenario_steps: run.scenario_steps,
        summary: run.summary.clone(),
        clamped: run.clamped.clone(),
        ranking: hooks
            .ranking
            .take()
            .expect("a finished ranking run is ranked"),
        target: hooks.outcome.take(),
        summary_json: run.summary_json.clone(),
        scenarios_csv: run.scenarios_csv.clone(),
        summary_path: run.summary_path.clone(),
        ranking_csv: out.join("ranking.csv"),
        run,
    })
}

/// After [`crate::run::shard::merge_shards`] of a ranking study's shards into
/// `dir`: ranks the merged scenarios.csv as the unsharded run does, adds
/// the ranking's keys to summary.json and writes ranking.csv. `None` (and
/// nothing written) for the merge of an ordinary study.
pub fn rank_merged(dir: &Path) -> Result<Option<(RunInfo, Ranking)>> {
    let info = RunInfo::from_dir(dir)?;
    let Some(design) = &info.design else {
        return Ok(None);
    };
    let summary_path = dir.join("summary.json");
    let text =
        std::fs::read_to_string(&summary_path).map_err(|e| Error::unreadable(&summary_path, e))?;
    let mut summary: Value = serde_json::from_str(&text).map_err(|e| {
        Error::input(
            summary_path.display().to_string(),
            "summary.json",
            format!("not valid JSON: {e}"),
        )
    })?;
    let method = Method::default_for(&info.sampler);
    let ranking = compute_ranking(
        &dir.join("scenarios.csv"),
        &info,
        method,
        &design.rank_outputs,
    )?;
    amend_summary(&mut summary, method, &ranking, None);
    let ranking_path = dir.join("ranking.csv");
    let mut ranking_file = AtomicFile::create(&ranking_path)?;
    ranking_file
        .write_all(ranking_csv(&ranking).as_bytes())
        .map_err(io_err(&ranking_path))?;
    let text = serde_json::to_string_pretty(&summary).expect("JSON values serialise");
    let mut json_file = AtomicFile::create(&summary_path)?;
    json_file
        .write_all(text.as_bytes())
        .and_then(|_| json_file.write_all(b"\n"))
        .map_err(io_err(&summary_path))?;
    json_file.commit()?;
    ranking_file.commit()?;
    Ok(Some((info, ranking)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(values: &[f64], signed: bool) -> IndexSet {
        IndexSet {
            name: "X",
            labels: (0..values.len()).map(|i| format!("f{i}")).collect(),
            values: values.to_vec(),
            ci: values.iter().map(|&v| around(v, 0.125)).collect(),
            signed,
        }
    }

    #[test]
    fn ranks_follow_the_index_with_ties_in_factor_order() {
        let s = set(&[0.2, 0.5, 0.2, -0.1], false);
        assert_eq!(s.order(), [1, 0, 2, 3]);
        assert_eq!(s.ranks(), [2, 1, 3, 4]);
        // Signed indices rank by magnitude.
        let s = set(&[0.2, -0.5, 0.1], true);
        assert_eq!(s.ranks(), [2, 1, 3]);
    }

    /// One output's ranking over 1000 rows by one set with these values
    /// and intervals.
    fn ranked(values: &[f64], ci: &[(f64, f64)], signed: bool) -> OutputRanking {
        OutputRanking {
            output: "y".into(),
            indices: Ok(vec![IndexSet {
                ci: ci
                    .iter()
                    .map(|&(low, high)| Interval { low, high })
                    .collect(),
                ..set(values, signed)
            }]),
            excluded: Exclusions {
                not_ok: 150,
                missing: 50,
            },
            units: 1200,
            r2: None,
            convergence: Vec::new(),
        }
    }

    #[test]
    fn a_ranking_too_uncertain_to_bear_weight_says_so_with_the_count_needed() {
        // The top index 0.1 with an interval 0.2 wide over 1000 used rows:
        // a width of 0.1 needs 1000·(0.2/0.1)² = 4000 rows.
        let wide = ranked(&[0.1, 0.02], &[(0.0, 0.2), (-0.05, 0.09)], false);
        let w = wide.weakness("rows").expect("too wide");
        assert_eq!(w.needed, Some(4000.0));
        let text = w.to_string();
        assert!(
            text.contains("wider than the indices") && text.contains("about 4000 rows"),
            "{text}"
        );
        // Overlapping first two: 0.5 [0.375, 0.625] and 0.375 [0.25, 0.5].
        // They separate when the two half-widths (0.25 together) fit in
        // the gap 0.125: at 1000·(0.25/0.125)² = 4000 rows.
        let close = ranked(&[0.5, 0.375], &[(0.375, 0.625), (0.25, 0.5)], false);
        let w = close.weakness("rows").expect("overlap");
        assert!(w.message.contains("not resolved"), "{}", w.message);
        assert_eq!(w.needed, Some(4000.0));
        // Signed (PRCC): magnitudes. −0.6 [−0.65, −0.55] against 0.3
        // [0.25, 0.35] is settled; against −0.58 [−0.62, −0.54] it is not.
        let apart = ranked(&[-0.6, 0.3], &[(-0.65, -0.55), (0.25, 0.35)], true);
        assert_eq!(apart.weakness("rows"), None);
        let near = ranked(&[-0.6, -0.58], &[(-0.65, -0.55), (-0.62, -0.54)], true);
        assert!(near.weakness("rows").is_some());
        // A tie has no count that settles it; a settled ranking no warning.
        let tie = ranked(&[0.3, 0.3], &[(0.25, 0.35), (0.25, 0.35)], false);
        assert_eq!(tie.weakness("rows").unwrap().needed, None);
        let settled = ranked(&[0.6, 0.2], &[(0.55, 0.65), (0.15, 0.25)], false);
        assert_eq!(settled.weakness("base rows"), None);
        assert_eq!(round_up_2(12_345.0), 13_000);
        assert_eq!(round_up_2(87.2), 88);
    }

    #[test]
    fn ranking_csv_lists_each_output_in_rank_order() {
        let r = Ranking {
            method: Method::Prcc,
            factors: vec!["f0".into(), "f1".into()],
            outputs: vec![
                OutputRanking {
                    output: "y".into(),
                    indices: Ok(vec![set(&[0.25, -0.75], true)]),
                    excluded: Exclusions::default(),
                    units: 10,
                    r2: Some(0.9),
                    convergence: Vec::new(),
                },
                OutputRanking {
                    output: "z".into(),
                    indices: Err("constant".into()),
                    excluded: Exclusions::default(),
                    units: 10,
                    r2: None,
                    convergence: Vec::new(),
                },
            ],
            unit: "rows",
            intervals: String::new(),
            confidence: 0.95,
        };
        assert_eq!(
            ranking_csv(&r),
            "factor,output,method,index,ci_low,ci_high,rank\nf1,y,X,-0.75,-0.875,-0.625,1\nf0,y,X,0.25,0.125,0.375,2\n"
        );
    }

    #[test]
    fn methods_and_their_files() {
        assert_eq!(Method::default_for("saltelli"), Method::Sobol);
        assert_eq!(Method::default_for("lhs"), Method::Prcc);
        assert_eq!(Method::Sobol.file_name("saltelli"), "ranking.csv");
        assert_eq!(Method::Src.file_name("saltelli"), "ranking-src.csv");
        assert_eq!(Method::parse("morris"), Some(Method::Morris));
        assert_eq!(prefixes(100, 16), [16, 32, 64, 100]);
        assert_eq!(prefixes(64, 16), [16, 32, 64]);
        assert_eq!(prefixes(8, 16), [8]);
    }
}
