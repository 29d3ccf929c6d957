//! Where a run's scenarios come from: a [`PointSource`] gives, for each
//! scenario index, its unit point and the lead columns of its
//! `scenarios.csv` row, and lays the indices out in chunks ([`Plan`]).
//! The engine's one runner ([`crate::run`]) runs every kind alike
//! (chunked fold, checkpoints, shards, the GPU's two batches in flight):
//!
//! * [`PointSource::Plain`]: a Monte Carlo point set (random, lhs, sobol);
//!   lead column `index`; chunks of [`Layout::chunk`] scenarios.
//! * [`PointSource::Saltelli`]: Saltelli's blocks A, AB_1..AB_k,
//!   [BA_1..BA_k,] B of each base row, in `replicates` independent
//!   scrambles (replicate m has seed `seed + m`); lead columns
//!   `replicate,base_index,block`. The indices run replicate after
//!   replicate; each replicate is chunked on its own, in whole base rows
//!   (`⌊chunk / rows per base⌋` of them a chunk).
//! * [`PointSource::Morris`]: Morris trajectories; lead columns
//!   `trajectory,step`; chunks of whole trajectories.
//!
//! Saltelli's stopping rule (`target_ci`) evaluates N base rows per
//! replicate, then the next N (doubling) until it is met: its indices run
//! stage after stage, each stage replicate after replicate
//! ([`Plan::stage_ends`]); the runner stops at a stage's end when told to,
//! and the scenario file is put back in replicate order before it is
//! written. The total is not known in advance, so such a run can be
//! neither sharded nor resumed.

use serde_json::{Value, json};

use std::sync::Arc;

use crate::error::{Error, Result};
use crate::run::fold::Layout;
use crate::sampling::PointSet;
use crate::sensitivity::design::{Block, MorrisDesign, SaltelliDesign, replicate_seed};
use crate::study::design::GivenDesign;
use crate::study::{Design, Study, TARGET_N_START};

/// Bootstrap resamples (Sobol' with one replicate, Morris).
pub const RESAMPLES: usize = 1000;
/// The confidence level of every interval.
pub const CONFIDENCE: f64 = 0.95;

/// The design of a ranking run, as summary.json records it.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignInfo {
    /// "saltelli" or "morris".
    pub sampler: String,
    /// Base rows per replicate (Saltelli) or trajectories (Morris) in the
    /// files.
    pub n: u64,
    /// The most N could reach (`samples`; above `n` only under `target_ci`).
    pub n_max: u64,
    pub replicates: u64,
    pub second_order: bool,
    pub levels: u32,
    pub target_ci: Option<f64>,
    /// Scenarios per base row or trajectory.
    pub rows_per_unit: usize,
    pub rank_outputs: Vec<String>,
    pub resamples: usize,
    pub bootstrap_seed: u64,
    pub confidence: f64,
}

impl DesignInfo {
    pub fn to_json(&self) -> Value {
        json!({
            "sampler": self.sampler,
            "n": self.n,
            "n_max": self.n_max,
            "replicates": self.replicates,
            "second_order": self.second_order,
            "levels": self.levels,
            "target_ci": self.target_ci,
            "rows_per_unit": self.rows_per_unit,
            "rank_outputs": self.rank_outputs,
            "resamples": self.resamples,
            "bootstrap_seed": self.bootstrap_seed,
            "confidence": self.confidence,
        })
    }
}

/// A run of consecutive indices chunked alike.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Segment {
    start: u64,
    len: u64,
    chunk: u64,
    /// Chunks before this segment.
    chunks_before: u64,
}

impl Segment {
    fn end(&self) -> u64 {
        self.start + self.len
    }
    fn chunks(&self) -> u64 {
        self.len.div_ceil(self.chunk)
    }
}

/// The chunks of a run's indices: segments of consecutive indices, each cut
/// into chunks of its own size from its start (the last one ragged), and
/// blocks of `block_chunks` consecutive chunks. A plain point set is one
/// segment.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    segs: Vec<Segment>,
    block_chunks: u64,
    /// Indices after which a staged run (target_ci) may stop.
    stage_ends: Vec<u64>,
}

impl Plan {
    /// Segments of `(len, chunk)`; `stage_ends` empty: one stage.
    fn new(parts: &[[u64; 2]], block_chunks: u64, stage_ends: Vec<u64>) -> Self {
        let mut segs = Vec::with_capacity(parts.len());
        let (mut start, mut before) = (0u64, 0u64);
        for &[len, chunk] in parts {
            let s = Segment {
                start,
                len,
                chunk: chunk.max(1),
                chunks_before: before,
            };
            start += len;
            before += s.chunks();
            segs.push(s);
        }
        let stage_ends = if stage_ends.is_empty() {
            vec![start]
        } else {
            stage_ends
        };
        Plan {
            segs,
            block_chunks: block_chunks.max(1),
            stage_ends,
        }
    }

    /// One segment of `samples` indices in chunks of `layout.chunk`.
    pub fn plain(samples: u64, layout: Layout) -> Self {
        Plan::new(&[[samples, layout.chunk]], layout.block_chunks, Vec::new())
    }

    /// The plan of the segments `(len, chunk)` a [`crate::run::shard::RunIdentity`]
    /// records (none: [`Plan::plain`]).
    pub fn from_segments(samples: u64, layout: Layout, segments: &[[u64; 2]]) -> Self {
        if segments.is_empty() {
            Plan::plain(samples, layout)
        } else {
            Plan::new(segments, layout.block_chunks, Vec::new())
        }
    }

    /// The segments as `(len, chunk)`, for a run's identity: empty for a
    /// plain plan (one segment in chunks of the layout's).
    pub fn segments(&self, layout: Layout) -> Vec<[u64; 2]> {
        if self.segs.len() == 1 && self.segs[0].chunk == layout.chunk {
            return Vec::new();
        }
        self.segs.iter().map(|s| [s.len, s.chunk]).collect()
    }

    /// Every index.
    pub fn total(&self) -> u64 {
        self.segs.last().map_or(0, Segment::end)
    }

    /// The segment holding index `i` (`i < total`).
    fn seg(&self, i: u64) -> &Segment {
        let k = self.segs.partition_point(|s| s.end() <= i);
        &self.segs[k.min(self.segs.len() - 1)]
    }

    /// Chunks in all.
    pub fn chunks(&self) -> u64 {
        self.segs.last().map_or(0, |s| s.chunks_before + s.chunks())
    }

    /// The chunk number of index `i`.
    pub fn chunk_of(&self, i: u64) -> u64 {
        let s = self.seg(i);
        s.chunks_before + (i - s.start) / s.chunk
    }

    /// The first index of chunk `c` (the total for `c` at or past the end).
    pub fn chunk_start(&self, c: u64) -> u64 {
        if c >= self.chunks() {
            return self.total();
        }
        let k = self
            .segs
            .partition_point(|s| s.chunks_before + s.chunks() <= c);
        let s = &self.segs[k];
        s.start + (c - s.chunks_before) * s.chunk
    }

    /// The end of the chunk starting at or holding `i`.
    pub fn chunk_end(&self, i: u64) -> u64 {
        let s = self.seg(i);
        (s.start + ((i - s.start) / s.chunk + 1) * s.chunk).min(s.end())
    }

    /// Whether `i` starts a chunk (or is the end).
    pub fn is_chunk_start(&self, i: u64) -> bool {
        i >= self.total() || self.chunk_start(self.chunk_of(i)) == i
    }

    /// The block number of index `i`.
    pub fn block_of(&self, i: u64) -> u64 {
        self.chunk_of(i) / self.block_chunks
    }

    /// Blocks in all.
    pub fn blocks(&self) -> u64 {
        self.chunks().div_ceil(self.block_chunks)
    }

    /// The first index of block `b`.
    pub fn block_start(&self, b: u64) -> u64 {
        self.chunk_start(b.saturating_mul(self.block_chunks))
    }

    /// The indices after which a staged run may stop, in order; the last is
    /// the total.
    pub fn stage_ends(&self) -> &[u64] {
        &self.stage_ends
    }
}

/// A Saltelli design's segments: (replicate, first base row, base rows).
#[derive(Clone, Debug)]
struct SaltelliPart {
    start: u64,
    replicate: u64,
    base0: u64,
    bases: u64,
}

/// The Saltelli designs of a ranking run, one per replicate.
#[derive(Clone, Debug)]
pub struct SaltelliSource {
    designs: Vec<SaltelliDesign>,
    blocks: Vec<Block>,
    labels: Vec<String>,
    rpb: u64,
    parts: Vec<SaltelliPart>,
    /// Base rows per replicate after each stage.
    pub stages: Vec<u64>,
    /// Whether the stages are target_ci's.
    target_ci: bool,
}

impl SaltelliSource {
    /// Replicate, base row and block of index `i`.
    pub fn coords(&self, i: u64) -> (u64, u64, usize) {
        let k = self.parts.partition_point(|p| p.start <= i) - 1;
        let p = &self.parts[k];
        let off = i - p.start;
        (
            p.replicate,
            p.base0 + off / self.rpb,
            (off % self.rpb) as usize,
        )
    }

    /// The blocks of a base row, in order.
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    pub fn rows_per_base(&self) -> u64 {
        self.rpb
    }

    pub fn replicates(&self) -> u64 {
        self.designs.len() as u64
    }
}

/// The Morris design of a ranking run.
#[derive(Clone, Debug)]
pub struct MorrisSource {
    design: MorrisDesign,
    steps: u64,
}

/// What a run's scenarios are drawn from (see the module documentation).
#[derive(Clone, Debug)]
pub enum PointSource {
    Plain(PointSet),
    Saltelli(SaltelliSource),
    Morris(MorrisSource),
    /// The rows of a design the user brought ([`Study::with_design`]):
    /// "point" i is row i's values.
    Given(Arc<GivenDesign>),
}

impl PointSource {
    /// The source of a run of `study` with `samples` (scenarios, or base
    /// rows per replicate, or trajectories) and `seed`; `staged`: Saltelli's
    /// stopping rule, when the study has one, in stages up to `samples`.
    pub fn new(study: &Study, samples: u64, seed: u64) -> Result<Self> {
        let cmd = |m: String| Error::input("command line", "--samples", m);
        if let Some(design) = &study.given {
            if samples != design.rows() {
                return Err(cmd(format!(
                    "a design's rows are its scenarios: {} in {}, not {samples}",
                    design.rows(),
                    design.file
                )));
            }
            return Ok(PointSource::Given(design.clone()));
        }
        let k = study.dims();
        match study.design {
            Design::Points => Ok(PointSource::Plain(
                study
                    .point_set_for(samples, seed)
                    .map_err(|e| cmd(e.to_string()))?,
            )),
            Design::Saltelli(set) => {
                let members = study.group_members();
                let designs: Vec<SaltelliDesign> = (0..set.replicates)
                    .map(|m| {
                        SaltelliDesign::new(
                            k,
                            members.clone(),
                            samples,
                            replicate_seed(seed, m),
                            set.second_order,
                        )
                        .map_err(|e| cmd(e.to_string()))
                    })
                    .collect::<Result<_>>()?;
                let blocks = designs[0].blocks();
                let labels = blocks.iter().map(|b| b.label()).collect();
                let rpb = designs[0].rows_per_base() as u64;
                let mut stages = Vec::new();
                let mut n = match set.target_ci {
                    Some(_) => TARGET_N_START.clamp(1, samples),
                    None => samples,
                };
                loop {
                    stages.push(n);
                    if n >= samples {
                        break;
                    }
                    n = (2 * n).min(samples);
                }
                let mut parts = Vec::new();
                let (mut start, mut done) = (0u64, 0u64);
                for &n in &stages {
                    for m in 0..set.replicates {
                        parts.push(SaltelliPart {
                            start,
                            replicate: m,
                            base0: done,
                            bases: n - done,
                        });
                        start += (n - done) * rpb;
                    }
                    done = n;
                }
                Ok(PointSource::Saltelli(SaltelliSource {
                    designs,
                    blocks,
                    labels,
                    rpb,
                    parts,
                    stages,
                    target_ci: set.target_ci.is_some(),
                }))
            }
            Design::Morris(set) => {
                let r =
                    usize::try_from(samples).map_err(|_| cmd("too many trajectories".into()))?;
                let candidates = set.candidates.map(|c| c as usize);
                let design =
                    MorrisDesign::new(k, study.group_members(), set.levels, r, seed, candidates)
                        .map_err(|m| {
                            let field = if m.contains("candidate") {
                                "study.candidates"
                            } else {
                                "study.levels"
                            };
                            Error::input(&study.source, field, m)
                        })?;
                let steps = design.groups() as u64 + 1;
                Ok(PointSource::Morris(MorrisSource { design, steps }))
            }
        }
    }

    /// Whether the run has a stopping rule (Saltelli's target_ci): its
    /// total is known only as the run goes (even where N starts at the
    /// most, its last stage decides what the files record).
    pub fn is_staged(&self) -> bool {
        matches!(self, PointSource::Saltelli(s) if s.target_ci)
    }

    /// The chunk plan of the source's indices under `layout`.
    pub fn plan(&self, layout: Layout) -> Plan {
        match self {
            PointSource::Plain(p) => Plan::plain(p.n(), layout),
            PointSource::Given(d) => Plan::plain(d.rows(), layout),
            PointSource::Saltelli(s) => {
                let chunk = (layout.chunk / s.rpb).max(1) * s.rpb;
                let parts: Vec<[u64; 2]> =
                    s.parts.iter().map(|p| [p.bases * s.rpb, chunk]).collect();
                let per_stage = s.designs.len();
                let ends = if s.target_ci {
                    s.stages
                        .iter()
                        .enumerate()
                        .map(|(i, _)| {
                            s.parts
                                .get((i + 1) * per_stage)
                                .map_or_else(|| parts_end(s), |p| p.start)
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                Plan::new(&parts, layout.block_chunks, ends)
            }
            PointSource::Morris(m) => {
                let chunk = (layout.chunk / m.steps).max(1) * m.steps;
                let total = m.design.trajectories() as u64 * m.steps;
                Plan::new(&[[total, chunk]], layout.block_chunks, Vec::new())
            }
        }
    }

    /// Unit point `i` into `u` (`ab`: room for a Saltelli base row, 2k); for
    /// a design, row `i`'s values.
    pub fn point(&self, i: u64, u: &mut [f64], ab: &mut [f64]) {
        match self {
            PointSource::Plain(p) => {
                if !u.is_empty() {
                    p.point(i, u);
                }
            }
            PointSource::Saltelli(s) => {
                let (m, base, block) = s.coords(i);
                let d = &s.designs[m as usize];
                d.base_point(base, ab);
                d.block_point(ab, s.blocks[block], u);
            }
            PointSource::Morris(m) => {
                m.design
                    .point((i / m.steps) as usize, (i % m.steps) as usize, u);
            }
            PointSource::Given(d) => u.copy_from_slice(d.row(i)),
        }
    }

    /// The lead columns of `scenarios.csv`.
    pub fn lead_header(&self) -> &'static [&'static str] {
        match self {
            PointSource::Plain(_) | PointSource::Given(_) => &["index"],
            PointSource::Saltelli(_) => &["replicate", "base_index", "block"],
            PointSource::Morris(_) => &["trajectory", "step"],
        }
    }

    /// Appends scenario `i`'s lead cells (no trailing comma).
    pub fn write_lead(&self, i: u64, line: &mut String) {
        use std::fmt::Write as _;
        let _ = match self {
            PointSource::Plain(_) | PointSource::Given(_) => write!(line, "{i}"),
            PointSource::Saltelli(s) => {
                let (m, base, block) = s.coords(i);
                write!(line, "{m},{base},{}", s.labels[block])
            }
            PointSource::Morris(m) => write!(line, "{},{}", i / m.steps, i % m.steps),
        };
    }

    /// The design summary.json records for a ranking run of `study` that
    /// ended after `done` scenarios (`None` for a plain point set).
    pub fn design_info(&self, study: &Study, done: u64, seed: u64) -> Option<DesignInfo> {
        let rank_outputs = study
            .rank_outputs
            .iter()
            .map(|&o| study.output_specs()[o].name.to_string())
            .collect();
        match (self, &study.design) {
            (PointSource::Saltelli(s), Design::Saltelli(set)) => {
                let reps = s.designs.len() as u64;
                Some(DesignInfo {
                    sampler: "saltelli".into(),
                    n: done / (s.rpb * reps).max(1),
                    n_max: *s.stages.last().expect("a stage"),
                    replicates: set.replicates,
                    second_order: set.second_order,
                    levels: 0,
                    target_ci: set.target_ci,
                    rows_per_unit: s.rpb as usize,
                    rank_outputs,
                    resamples: RESAMPLES,
                    bootstrap_seed: seed,
                    confidence: CONFIDENCE,
                })
            }
            (PointSource::Morris(m), Design::Morris(set)) => {
                let r = m.design.trajectories() as u64;
                Some(DesignInfo {
                    sampler: "morris".into(),
                    n: r,
                    n_max: r,
                    replicates: 1,
                    second_order: false,
                    levels: set.levels,
                    target_ci: None,
                    rows_per_unit: m.steps as usize,
                    rank_outputs,
                    resamples: RESAMPLES,
                    bootstrap_seed: seed,
                    confidence: CONFIDENCE,
                })
            }
            _ => None,
        }
    }
}

fn parts_end(s: &SaltelliSource) -> u64 {
    s.parts.last().map_or(0, |p| p.start + p.bases * s.rpb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plain_plan_is_the_layout() {
        let layout = Layout {
            chunk: 16,
            block_chunks: 4,
        };
        let p = Plan::plain(100, layout);
        assert_eq!(p.chunks(), 7);
        assert_eq!(p.chunk_end(0), 16);
        assert_eq!(p.chunk_end(97), 100);
        assert_eq!(p.block_of(64), 1);
        assert_eq!(p.block_start(1), 64);
        assert_eq!(p.block_start(2), 100);
        assert!(p.is_chunk_start(32) && !p.is_chunk_start(33));
        assert!(p.segments(layout).is_empty());
    }

    #[test]
    fn segments_are_chunked_each_from_its_start() {
        let p = Plan::new(&[[10, 4], [7, 4]], 2, Vec::new());
        // Chunks 0..4, 4..8, 8..10 | 10..14, 14..17.
        assert_eq!(p.chunks(), 5);
        assert_eq!(
            (0..5).map(|c| p.chunk_start(c)).collect::<Vec<_>>(),
            [0, 4, 8, 10, 14]
        );
        assert_eq!(p.chunk_end(8), 10);
        assert_eq!(p.chunk_end(10), 14);
        assert_eq!(p.chunk_of(16), 4);
        assert_eq!(p.block_of(10), 1);
        assert_eq!(p.block_start(1), 8);
        assert_eq!(p.block_start(2), 14);
        assert!(p.is_chunk_start(10) && !p.is_chunk_start(11));
        let back = Plan::from_segments(17, Layout::default(), &p.segments(Layout::default()));
        assert_eq!(back.segs, p.segs);
    }
}
