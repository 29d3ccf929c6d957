//! Streaming, mergeable summary statistics of a study's outputs.
//!
//! Memory does not grow with the number of scenarios: every accumulator here
//! is a fixed set of counters, except [`QuantileSketch`], whose buckets grow
//! with the decades the data spans (about 1150 per decade and sign, at most
//! ≈ 727 000 per sign for data spanning the whole finite f64 range).
//!
//! Parallel use: an engine builds one [`StudySummary`] per chunk of scenarios
//! and merges them **in a fixed order and grouping** (the engine: chunks in
//! order into blocks, blocks in order into the run). Counts, proportions, label counts and
//! the quantile sketch merge exactly (integer counters; the merged sketch is
//! bit-identical to the sketch of the whole sequence, whatever the chunking
//! or the merge order). The floating-point moments (mean, sd) merge by Chan et
//! al.'s formula, which is deterministic for a fixed chunking and merge order
//! but may differ from a single sequential pass in the last few bits.
//!
//! Saved state: [`StudySummary::to_saved`] and [`StudySummary::from_saved`]
//! turn a summary into serde data and back exactly (every f64 bit for bit,
//! non-finite values included; serde_json's `float_roundtrip` parser reads
//! back the shortest text it writes as the same f64). Shard sidecars and
//! run checkpoints store summaries this way, so that a summary folded from
//! saved pieces equals the one a single run folds.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value, json};

use crate::registry::{OutputKind, OutputSpec};

/// Two-sided standard-normal quantile for a 95 % interval, Φ⁻¹(0.975).
pub const Z95: f64 = 1.959_963_984_540_054;

/// Text of the statistics rule, also written into the summary JSON.
pub const SUMMARY_RULE: &str = "statistics over status = ok scenarios";

// ---------------------------------------------------------------------------
// Moments
// ---------------------------------------------------------------------------

/// Count, mean, sum of squared deviations (M2), min and max of a stream.
///
/// Welford's update avoids the cancellation of the naive Σx² − (Σx)²/n when
/// the mean is large compared with the spread.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunningMoments {
    pub count: u64,
    #[serde(with = "exact_f64")]
    pub mean: f64,
    #[serde(with = "exact_f64")]
    pub m2: f64,
    /// +∞ while empty.
    #[serde(with = "exact_f64")]
    pub min: f64,
    /// −∞ while empty.
    #[serde(with = "exact_f64")]
    pub max: f64,
}

/// Serde for an f64 that must come back bit for bit: a JSON number when
/// finite (shortest text, read back exactly), else `"inf"`, `"-inf"` or
/// `"NaN"` (JSON has no non-finite numbers; serde_json would write null).
pub(crate) mod exact_f64 {
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        if x.is_finite() {
            s.serialize_f64(*x)
        } else if x.is_nan() {
            s.serialize_str("NaN")
        } else if *x > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Repr {
        Number(f64),
        Text(String),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match Repr::deserialize(d)? {
            Repr::Number(x) => Ok(x),
            Repr::Text(t) => match t.as_str() {
                "inf" => Ok(f64::INFINITY),
                "-inf" => Ok(f64::NEG_INFINITY),
                "NaN" => Ok(f64::NAN),
                _ => Err(D::Error::custom(format!(
                    "expected a number, \"inf\", \"-inf\" or \"NaN\", found \"{t}\""
                ))),
            },
        }
    }
}

impl Default for RunningMoments {
    fn default() -> Self {
        Self::new()
    }
}

impl RunningMoments {
    pub const fn new() -> Self {
        Self {
            count: 0,
            mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Adds one value. The caller keeps non-finite values out (see
    /// [`OutputSummary::push`]); one NaN here would poison mean and M2.
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        let d = x - self.mean;
        self.mean += d / self.count as f64;
        // (x − old mean)(x − new mean): Welford's numerically stable M2 step.
        self.m2 += d * (x - self.mean);
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    /// Adds another stream's moments (Chan, Golub & LeVeque 1979 pairwise
    /// update): M2 = M2a + M2b + δ²·na·nb/n with δ = mean_b − mean_a.
    pub fn merge(&mut self, other: &Self) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let na = self.count as f64;
        let nb = other.count as f64;
        let n = na + nb;
        let d = other.mean - self.mean;
        self.mean += d * (nb / n);
        self.m2 += other.m2 + d * d * (na * nb / n);
        self.count += other.count;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// Mean; NaN when empty.
    pub fn mean(&self) -> f64 {
        if self.count == 0 { f64::NAN } else { self.mean }
    }

    /// Sample variance (divisor n − 1); NaN for fewer than two values.
    pub fn variance(&self) -> f64 {
        if self.count < 2 {
            f64::NAN
        } else {
            // M2 can come out a hair negative after merging identical values.
            (self.m2 / (self.count - 1) as f64).max(0.0)
        }
    }

    /// Sample standard deviation (divisor n − 1); NaN for fewer than two values.
    pub fn sd(&self) -> f64 {
        self.variance().sqrt()
    }

    /// Smallest value; NaN when empty.
    pub fn min(&self) -> f64 {
        if self.count == 0 { f64::NAN } else { self.min }
    }

    /// Largest value; NaN when empty.
    pub fn max(&self) -> f64 {
        if self.count == 0 { f64::NAN } else { self.max }
    }
}

// ---------------------------------------------------------------------------
// Quantile sketch
// ---------------------------------------------------------------------------

/// Relative accuracy α of [`QuantileSketch`]: every quantile estimate x̂ of a
/// value x satisfies |x̂ − x| ≤ α·|x|, for every normal f64 (|x| ≥ 2.2·10⁻³⁰⁸;
/// a subnormal one is off by at most α·|x| + 2⁻¹⁰⁷⁴, its rounding step).
pub const SKETCH_ALPHA: f64 = 1e-3;

/// ln γ with γ = (1 + α)/(1 − α), i.e. 2·atanh(α), written out so every
/// platform uses the same bucket boundaries (and so it is a `const`).
const SKETCH_LN_GAMMA: f64 = 0.002_000_000_666_667_066_6;

/// One sign's logarithmic buckets: the number of values of each bucket key
/// that has any. No bucket is ever collapsed to bound memory (a dense store
/// capped at 8192 buckets used to fold everything more than seven decades
/// below the largest value into one bucket).
///
/// Counts live in a dense window of consecutive keys, grown to cover each
/// new key while the window spans at most [`DENSE_SPAN`] keys (an insert is
/// an index, not a tree search: the run's summary makes one per output and
/// scenario), and in a sparse map for the keys beyond it. The window only
/// grows, so a key once refused lies outside it for good and every key is
/// in exactly one of the two. Memory is at most `DENSE_SPAN` counts plus
/// one map entry per distinct key outside the window (at most the number of
/// values, at most the ≈ 727 000 keys of the finite f64 range,
/// [`key_range`]). Equality and the saved form are the contents', whatever
/// the window's place, insertion or merge order.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(try_from = "SavedStore", into = "SavedStore")]
struct BucketStore {
    /// Key of `dense[0]`.
    lo: i64,
    /// Counts of the keys `lo..lo + dense.len()`, zero for a key with none.
    dense: Vec<u64>,
    /// Counts of the keys outside the window.
    sparse: BTreeMap<i64, u64>,
}

/// Most keys in a [`BucketStore`]'s dense window: 64 KiB of counts, seven
/// decades of values at α = 10⁻³, wider than an output's spread in
/// practice.
const DENSE_SPAN: i64 = 8192;

impl PartialEq for BucketStore {
    fn eq(&self, other: &Self) -> bool {
        self.iter().eq(other.iter())
    }
}

impl Eq for BucketStore {}

/// [`BucketStore`] as saved: keys ascending, each with its (non-zero) count.
#[derive(Serialize, Deserialize)]
struct SavedStore {
    keys: Vec<i64>,
    counts: Vec<u64>,
}

impl From<BucketStore> for SavedStore {
    fn from(s: BucketStore) -> Self {
        let (keys, counts) = s.iter().unzip();
        Self { keys, counts }
    }
}

impl TryFrom<SavedStore> for BucketStore {
    type Error = String;

    /// Refuses what `add` could not have made: a key outside the finite
    /// range, keys out of order or repeated, an empty bucket.
    fn try_from(s: SavedStore) -> Result<Self, String> {
        if s.keys.len() != s.counts.len() {
            return Err(format!(
                "bucket store with {} keys but {} counts",
                s.keys.len(),
                s.counts.len()
            ));
        }
        let (lo, hi) = key_range();
        if let Some(k) = s.keys.iter().find(|k| !(lo..=hi).contains(*k)) {
            return Err(format!(
                "bucket key {k} outside {lo}..={hi} (finite values)"
            ));
        }
        if s.keys.windows(2).any(|w| w[0] >= w[1]) {
            return Err("bucket keys not strictly ascending".into());
        }
        if s.counts.contains(&0) {
            return Err("a bucket store holds an empty bucket".into());
        }
        let mut store = Self::default();
        for (key, count) in s.keys.into_iter().zip(s.counts) {
            store.add(key, count);
        }
        Ok(store)
    }
}

impl BucketStore {
    /// Values stored; `None` if the counts overflow u64 (only corrupt saved
    /// state can do that).
    fn total(&self) -> Option<u64> {
        self.iter().try_fold(0u64, |sum, (_, c)| sum.checked_add(c))
    }

    /// Buckets in use.
    fn len(&self) -> usize {
        self.dense.iter().filter(|&&c| c != 0).count() + self.sparse.len()
    }

    /// The non-empty buckets, `(key, count)` by ascending key.
    fn iter(&self) -> impl DoubleEndedIterator<Item = (i64, u64)> + '_ {
        let lo = self.lo;
        let entry = |(&k, &c): (&i64, &u64)| (k, c);
        let dense = self
            .dense
            .iter()
            .enumerate()
            .filter(|&(_, &c)| c != 0)
            .map(move |(i, &c)| (lo + i as i64, c));
        // No sparse key lies inside the window: those below it, then it,
        // then those above.
        self.sparse
            .range(..lo)
            .map(entry)
            .chain(dense)
            .chain(self.sparse.range(lo..).map(entry))
    }

    /// Adds `n` (> 0) values of bucket `key`.
    fn add(&mut self, key: i64, n: u64) {
        debug_assert!(n > 0);
        if self.dense.is_empty() {
            self.lo = key;
            self.dense.push(0);
        }
        let hi = self.lo + self.dense.len() as i64;
        if key >= hi && key - self.lo < DENSE_SPAN {
            self.dense.resize((key - self.lo + 1) as usize, 0);
        } else if key < self.lo && hi - key <= DENSE_SPAN {
            let grow = (self.lo - key) as usize;
            self.dense.splice(0..0, std::iter::repeat_n(0, grow));
            self.lo = key;
        } else if key < self.lo || key >= hi {
            // Beyond what the window may span, now and (as it only grows)
            // for good.
            *self.sparse.entry(key).or_insert(0) += n;
            return;
        }
        self.dense[(key - self.lo) as usize] += n;
    }

    fn merge(&mut self, other: &Self) {
        for (key, c) in other.iter() {
            self.add(key, c);
        }
    }
}

/// Bucket key of a positive finite magnitude: ⌈log_γ x⌉, so bucket k holds
/// (γ^(k−1), γ^k].
fn sketch_key(x: f64) -> i64 {
    ceil_to_i64(x.ln() / SKETCH_LN_GAMMA)
}

/// `y.ceil() as i64` for |y| < 2^53 (every key: |ln x| ≤ 745 for finite
/// x), without the call to libm's `ceil` that the baseline x86-64 target
/// makes (it has no rounding instruction), which was a fifth of the
/// sketch's cost: the truncation toward zero, plus one where it fell below.
#[inline(always)]
fn ceil_to_i64(y: f64) -> i64 {
    let t = y as i64;
    // Branch-free: which way a key rounds is a coin toss to the predictor.
    t + i64::from((t as f64) < y)
}

/// Keys of the smallest positive subnormal and of `f64::MAX`: every finite
/// non-zero magnitude's key lies in between.
fn key_range() -> (i64, i64) {
    (sketch_key(f64::from_bits(1)), sketch_key(f64::MAX))
}

/// Representative value of bucket k: 2γ^k/(γ + 1), the point whose relative
/// distance to both ends of (γ^(k−1), γ^k] is (γ − 1)/(γ + 1) = α.
fn sketch_value(key: i64) -> f64 {
    let gamma = SKETCH_LN_GAMMA.exp();
    // Summed in the exponent so the top bucket near f64::MAX does not overflow.
    (key as f64 * SKETCH_LN_GAMMA + (2.0 / (gamma + 1.0)).ln()).exp()
}

/// Deterministic, mergeable quantile sketch with relative accuracy
/// [`SKETCH_ALPHA`] (DDSketch, Masson, Rim & Lee, VLDB 2019).
///
/// Positive values go to logarithmic buckets of x, negative values to
/// logarithmic buckets of |x|, exact zeros (±0) to a counter. The exact
/// min and max are kept too: q = 0 and q = 1 return them and every estimate
/// is clamped into [min, max] (which only moves it closer to the truth).
///
/// [`QuantileSketch::merge`] is commutative and associative and gives exactly
/// (`==`) the sketch of inserting all values into one sketch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuantileSketch {
    positive: BucketStore,
    negative: BucketStore,
    zeros: u64,
    count: u64,
    #[serde(with = "exact_f64")]
    min: f64,
    #[serde(with = "exact_f64")]
    max: f64,
}

impl Default for QuantileSketch {
    fn default() -> Self {
        Self::new()
    }
}

impl QuantileSketch {
    pub fn new() -> Self {
        Self {
            positive: BucketStore::default(),
            negative: BucketStore::default(),
            zeros: 0,
            count: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Adds a value. Non-finite values are ignored (callers count them, see
    /// [`OutputSummary`]).
    pub fn insert(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        // −0 → +0, so min/max do not depend on which zero came first.
        let x = if x == 0.0 { 0.0 } else { x };
        self.count += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        if x > 0.0 {
            self.positive.add(sketch_key(x), 1);
        } else if x < 0.0 {
            self.negative.add(sketch_key(-x), 1);
        } else {
            self.zeros += 1;
        }
    }

    /// Adds another sketch's values.
    pub fn merge(&mut self, other: &Self) {
        self.positive.merge(&other.positive);
        self.negative.merge(&other.negative);
        self.zeros += other.zeros;
        self.count += other.count;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// Number of values inserted.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Why a sketch read back from saved state is inconsistent, if it is.
    /// (Each bucket store's shape is checked as it is read, see
    /// [`SavedStore`].)
    fn check(&self) -> Result<(), String> {
        let stored = [
            self.positive.total(),
            self.negative.total(),
            Some(self.zeros),
        ]
        .into_iter()
        .try_fold(0u64, |sum, c| sum.checked_add(c?));
        if stored != Some(self.count) {
            return Err(format!(
                "sketch count {} but {} values in its buckets",
                self.count,
                stored.map_or("more than 2^64".to_string(), |n| n.to_string())
            ));
        }
        if self.count > 0 && !(self.min.is_finite() && self.max.is_finite() && self.min <= self.max)
        {
            return Err(format!(
                "sketch min {} and max {} of {} values",
                self.min, self.max, self.count
            ));
        }
        Ok(())
    }

    /// Buckets in use (both signs): at most the number of non-zero values.
    pub fn bucket_count(&self) -> usize {
        self.positive.len() + self.negative.len()
    }

    /// Estimate of the q-quantile, q ∈ [0, 1]: the order statistic of 0-based
    /// rank ⌊q·(n − 1)⌋ (no interpolation), within relative error α.
    /// NaN when empty or q is outside [0, 1].
    pub fn quantile(&self, q: f64) -> f64 {
        if self.count == 0 || !(0.0..=1.0).contains(&q) {
            return f64::NAN;
        }
        if q == 0.0 {
            return self.min;
        }
        if q == 1.0 {
            return self.max;
        }
        let rank = (q * (self.count - 1) as f64).floor() as u64;
        let estimate = self.rank_value(rank);
        estimate.clamp(self.min, self.max)
    }

    /// Value of the bucket holding the 0-based `rank`-th smallest value.
    fn rank_value(&self, rank: u64) -> f64 {
        let mut seen = 0u64;
        // Most negative first: the negative store's highest |x| keys.
        for (key, c) in self.negative.iter().rev() {
            seen += c;
            if seen > rank {
                return -sketch_value(key);
            }
        }
        seen += self.zeros;
        if seen > rank {
            return 0.0;
        }
        for (key, c) in self.positive.iter() {
            seen += c;
            if seen > rank {
                return sketch_value(key);
            }
        }
        self.max
    }
}

// ---------------------------------------------------------------------------
// Proportions and label counts
// ---------------------------------------------------------------------------

/// Count of trues out of n.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Proportion {
    pub successes: u64,
    pub n: u64,
}

impl Proportion {
    pub fn push(&mut self, success: bool) {
        self.n += 1;
        self.successes += success as u64;
    }

    pub fn merge(&mut self, other: &Self) {
        self.n += other.n;
        self.successes += other.successes;
    }

    /// Point estimate successes / n; NaN when n = 0.
    pub fn p(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.successes as f64 / self.n as f64
        }
    }

    /// Wilson score interval (Wilson 1927) for standard-normal quantile `z`
    /// ([`Z95`] for 95 %). Unlike the Wald interval p ± z√(p(1−p)/n) it stays
    /// inside [0, 1] and keeps its coverage near p = 0 or 1, where the rare
    /// events of interest (tip-over, ejection) sit. (0, 1) when n = 0.
    pub fn wilson_interval(&self, z: f64) -> (f64, f64) {
        if self.n == 0 {
            return (0.0, 1.0);
        }
        let n = self.n as f64;
        let p = self.successes as f64 / n;
        let z2 = z * z;
        let denom = 1.0 + z2 / n;
        let centre = (p + z2 / (2.0 * n)) / denom;
        let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
        // At k = 0 (k = n) the lower (upper) bound is exactly 0 (1): centre
        // and half are then equal in exact arithmetic, and their rounded
        // difference would print as 1e-19 rather than 0.
        let lo = if self.successes == 0 {
            0.0
        } else {
            (centre - half).max(0.0)
        };
        let hi = if self.successes >= self.n {
            1.0
        } else {
            (centre + half).min(1.0)
        };
        (lo, hi)
    }
}

/// Counts of a label output by label code.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LabelCounts {
    pub labels: &'static [&'static str],
    /// `counts[i]` counts code i, i.e. `labels[i]`.
    pub counts: Vec<u64>,
    /// Values that are not a valid code (non-finite, fractional, out of range).
    pub invalid: u64,
}

impl LabelCounts {
    pub fn new(labels: &'static [&'static str]) -> Self {
        Self {
            labels,
            counts: vec![0; labels.len()],
            invalid: 0,
        }
    }

    /// The label index of a stored code, if valid.
    pub fn code(&self, value: f64) -> Option<usize> {
        if value.is_finite() && value >= 0.0 && value.fract() == 0.0 {
            let i = value as usize;
            (i < self.labels.len()).then_some(i)
        } else {
            None
        }
    }

    pub fn push(&mut self, value: f64) {
        match self.code(value) {
            Some(i) => self.counts[i] += 1,
            None => self.invalid += 1,
        }
    }

    pub fn merge(&mut self, other: &Self) {
        assert_eq!(self.labels, other.labels, "merging different label sets");
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            *a += b;
        }
        self.invalid += other.invalid;
    }

    /// Count of a label by name.
    pub fn get(&self, label: &str) -> Option<u64> {
        self.labels
            .iter()
            .position(|l| *l == label)
            .map(|i| self.counts[i])
    }

    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.invalid
    }

    /// `{label: count, …}` in label order, plus `"invalid"` when non-zero.
    pub fn to_json(&self) -> Value {
        let mut m = Map::new();
        for (l, c) in self.labels.iter().zip(&self.counts) {
            m.insert((*l).to_string(), json!(c));
        }
        if self.invalid > 0 {
            m.insert("invalid".into(), json!(self.invalid));
        }
        Value::Object(m)
    }
}

// ---------------------------------------------------------------------------
// Per-output and per-study summaries
// ---------------------------------------------------------------------------

/// Summary of one numeric (real or boolean) output.
///
/// Non-finite values are counted in `nonfinite` and excluded from everything
/// else, never averaged. Values that do not exist (an output whose event
/// did not happen, [`OutputSpec::defined_when`]) are counted in `undefined`
/// ([`OutputSummary::skip_undefined`]) and excluded likewise. `proportion`
/// counts non-zero values as true; it is kept for every output (two
/// counters) but only reported for booleans.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OutputSummary {
    pub moments: RunningMoments,
    pub sketch: QuantileSketch,
    pub proportion: Proportion,
    pub nonfinite: u64,
    /// Scenarios where the value does not exist (its event did not happen).
    #[serde(default)]
    pub undefined: u64,
}

impl OutputSummary {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            self.nonfinite += 1;
            return;
        }
        self.moments.push(x);
        self.sketch.insert(x);
        self.proportion.push(x != 0.0);
    }

    /// Counts a scenario where the value does not exist.
    pub fn skip_undefined(&mut self) {
        self.undefined += 1;
    }

    pub fn merge(&mut self, other: &Self) {
        self.moments.merge(&other.moments);
        self.sketch.merge(&other.sketch);
        self.proportion.merge(&other.proportion);
        self.nonfinite += other.nonfinite;
        self.undefined += other.undefined;
    }

    /// `{n, n_defined, nonfinite, mean, sd, min, max, p5, p50, p95, p99}`
    /// (`n` the finite values summarised, `n_defined` the scenarios where
    /// the value exists, non-finite ones included) and, for
    /// [`OutputKind::Bool`], `{probability, ci_low, ci_high}` (Wilson 95 %).
    /// Undefined statistics (empty, or sd of one value) are `null`.
    pub fn to_json(&self, kind: OutputKind) -> Value {
        // serde_json turns a non-finite f64 into null.
        let mut m = Map::new();
        m.insert("n".into(), json!(self.moments.count));
        m.insert(
            "n_defined".into(),
            json!(self.moments.count + self.nonfinite),
        );
        m.insert("nonfinite".into(), json!(self.nonfinite));
        m.insert("mean".into(), Value::from(self.moments.mean()));
        m.insert("sd".into(), Value::from(self.moments.sd()));
        m.insert("min".into(), Value::from(self.moments.min()));
        m.insert("max".into(), Value::from(self.moments.max()));
        for (key, q) in [("p5", 0.05), ("p50", 0.5), ("p95", 0.95), ("p99", 0.99)] {
            m.insert(key.into(), Value::from(self.sketch.quantile(q)));
        }
        if kind == OutputKind::Bool {
            let (lo, hi) = if self.proportion.n == 0 {
                (f64::NAN, f64::NAN)
            } else {
                self.proportion.wilson_interval(Z95)
            };
            m.insert("probability".into(), Value::from(self.proportion.p()));
            m.insert("ci_low".into(), Value::from(lo));
            m.insert("ci_high".into(), Value::from(hi));
        }
        Value::Object(m)
    }
}

/// Accumulator of one output within a [`StudySummary`].
#[derive(Clone, Debug, PartialEq)]
pub enum OutputStat {
    /// Real and boolean outputs.
    Numeric(OutputSummary),
    /// Label outputs, counted by label rather than averaged.
    Label(LabelCounts),
}

/// A [`StudySummary`] as serde data ([`StudySummary::to_saved`]).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SavedSummary {
    pub n_scenarios: u64,
    pub n_ok: u64,
    /// One per output, in registry order.
    pub outputs: Vec<SavedOutput>,
}

/// One output of a [`SavedSummary`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SavedOutput {
    pub name: String,
    pub stat: SavedStat,
}

/// The accumulator of a [`SavedOutput`].
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SavedStat {
    Numeric(OutputSummary),
    Label { counts: Vec<u64>, invalid: u64 },
}

/// Summary of a whole study: one accumulator per output in registry order.
///
/// Rule: `status` is counted over **all** scenarios; every other output
/// (including the other label outputs such as `contact_part`) is summarised
/// over the scenarios whose status is `ok` only, since a failed scenario's
/// outputs are not results. The JSON records this as
/// `"rule": "statistics over status = ok scenarios"`.
///
/// Chunked use: build one summary per chunk, merge them in chunk order (see
/// the module documentation for what is exact).
#[derive(Clone, Debug)]
pub struct StudySummary {
    specs: &'static [OutputSpec],
    /// Index of the `status` output, if the registry has one.
    status_index: Option<usize>,
    /// Code of the `ok` status label.
    ok_code: usize,
    /// Per output, its [`OutputSpec::event_index`], found once here rather
    /// than by name for every row.
    event_index: Vec<Option<usize>>,
    /// Accumulators, one per `specs` entry.
    pub outputs: Vec<OutputStat>,
    /// Rows pushed.
    pub n_scenarios: u64,
    /// Rows with status `ok` (all rows when the registry has no status).
    pub n_ok: u64,
}

/// Equal registries (by output name) and equal accumulators, f64 by `==`.
impl PartialEq for StudySummary {
    fn eq(&self, other: &Self) -> bool {
        self.specs.len() == other.specs.len()
            && self
                .specs
                .iter()
                .zip(other.specs)
                .all(|(a, b)| a.name == b.name)
            && self.outputs == other.outputs
            && self.n_scenarios == other.n_scenarios
            && self.n_ok == other.n_ok
    }
}

impl StudySummary {
    /// A summary of rows in `specs` order. The status output is the label
    /// output named `status`; without one every row counts as ok.
    pub fn for_outputs(specs: &'static [OutputSpec]) -> Self {
        let status_index = specs
            .iter()
            .position(|s| s.name == "status" && matches!(s.kind, OutputKind::Label(_)));
        let ok_code = match status_index.map(|i| specs[i].kind) {
            Some(OutputKind::Label(labels)) => labels
                .iter()
                .position(|l| *l == "ok")
                .expect("status labels must include \"ok\""),
            _ => 0,
        };
        let outputs = specs
            .iter()
            .map(|s| match s.kind {
                OutputKind::Label(labels) => OutputStat::Label(LabelCounts::new(labels)),
                OutputKind::Real | OutputKind::Bool => OutputStat::Numeric(OutputSummary::new()),
            })
            .collect();
        let event_index = (0..specs.len())
            .map(|j| OutputSpec::event_index(specs, j))
            .collect();
        Self {
            specs,
            status_index,
            ok_code,
            event_index,
            outputs,
            n_scenarios: 0,
            n_ok: 0,
        }
    }

    pub fn specs(&self) -> &'static [OutputSpec] {
        self.specs
    }

    /// Adds one scenario's outputs, in registry order.
    pub fn push(&mut self, values: &[f64]) {
        assert_eq!(values.len(), self.specs.len(), "row length != output count");
        self.n_scenarios += 1;
        let ok = match self.status_index {
            None => true,
            Some(si) => {
                let OutputStat::Label(status) = &mut self.outputs[si] else {
                    unreachable!("status is a label output")
                };
                status.push(values[si]);
                status.code(values[si]) == Some(self.ok_code)
            }
        };
        if !ok {
            return;
        }
        self.n_ok += 1;
        for (i, (stat, &v)) in self.outputs.iter_mut().zip(values).enumerate() {
            if Some(i) == self.status_index {
                continue;
            }
            match stat {
                OutputStat::Numeric(s) if !OutputSpec::is_defined(self.event_index[i], values) => {
                    s.skip_undefined()
                }
                OutputStat::Numeric(s) => s.push(v),
                OutputStat::Label(c) => c.push(v),
            }
        }
    }

    /// Adds another summary of the same registry (the next chunk).
    pub fn merge(&mut self, other: &Self) {
        assert!(
            self.specs.len() == other.specs.len()
                && self
                    .specs
                    .iter()
                    .zip(other.specs)
                    .all(|(a, b)| a.name == b.name),
            "merging summaries of different registries"
        );
        for (a, b) in self.outputs.iter_mut().zip(&other.outputs) {
            match (a, b) {
                (OutputStat::Numeric(a), OutputStat::Numeric(b)) => a.merge(b),
                (OutputStat::Label(a), OutputStat::Label(b)) => a.merge(b),
                _ => unreachable!("same registry, same kinds"),
            }
        }
        self.n_scenarios += other.n_scenarios;
        self.n_ok += other.n_ok;
    }

    /// The accumulator of an output by name.
    pub fn output(&self, name: &str) -> Option<&OutputStat> {
        self.specs
            .iter()
            .position(|s| s.name == name)
            .map(|i| &self.outputs[i])
    }

    /// The label counts of a label output by name.
    pub fn label_counts(&self, name: &str) -> Option<&LabelCounts> {
        match self.output(name)? {
            OutputStat::Label(c) => Some(c),
            OutputStat::Numeric(_) => None,
        }
    }

    /// The summary of a numeric output by name.
    pub fn numeric(&self, name: &str) -> Option<&OutputSummary> {
        match self.output(name)? {
            OutputStat::Numeric(s) => Some(s),
            OutputStat::Label(_) => None,
        }
    }

    /// Status counts over all scenarios.
    pub fn status_counts(&self) -> Option<&LabelCounts> {
        self.label_counts("status")
    }

    /// The summary as serde data: [`StudySummary::from_saved`] turns it back
    /// into an equal summary, every f64 bit for bit.
    pub fn to_saved(&self) -> SavedSummary {
        SavedSummary {
            n_scenarios: self.n_scenarios,
            n_ok: self.n_ok,
            outputs: self
                .specs
                .iter()
                .zip(&self.outputs)
                .map(|(spec, stat)| SavedOutput {
                    name: spec.name.to_string(),
                    stat: match stat {
                        OutputStat::Numeric(s) => SavedStat::Numeric(s.clone()),
                        OutputStat::Label(c) => SavedStat::Label {
                            counts: c.counts.clone(),
                            invalid: c.invalid,
                        },
                    },
                })
                .collect(),
        }
    }

    /// A summary of rows in `specs` order from [`StudySummary::to_saved`]'s
    /// data, or why the data is not a summary of that registry.
    pub fn from_saved(specs: &'static [OutputSpec], saved: SavedSummary) -> Result<Self, String> {
        let mut s = Self::for_outputs(specs);
        if saved.outputs.len() != specs.len() {
            return Err(format!(
                "{} outputs saved, the registry has {}",
                saved.outputs.len(),
                specs.len()
            ));
        }
        for ((spec, stat), out) in specs.iter().zip(&mut s.outputs).zip(saved.outputs) {
            if out.name != spec.name {
                return Err(format!(
                    "output `{}` saved where the registry has `{}`",
                    out.name, spec.name
                ));
            }
            match (stat, out.stat) {
                (OutputStat::Numeric(a), SavedStat::Numeric(b)) => {
                    b.sketch
                        .check()
                        .map_err(|e| format!("output `{}`: {e}", spec.name))?;
                    *a = b;
                }
                (OutputStat::Label(a), SavedStat::Label { counts, invalid })
                    if counts.len() == a.labels.len() =>
                {
                    a.counts = counts;
                    a.invalid = invalid;
                }
                _ => {
                    return Err(format!(
                        "output `{}`: saved statistics of another kind",
                        spec.name
                    ));
                }
            }
        }
        s.n_scenarios = saved.n_scenarios;
        s.n_ok = saved.n_ok;
        Ok(s)
    }

    /// `{"rule", "n_scenarios", "n_ok", <output>: {…, "unit"}, …,
    /// "<label output>_counts": {label: count}}`, i.e. `"status_counts"` and
    /// `"contact_part_counts"` for the crash registry.
    pub fn to_json(&self) -> Value {
        let mut m = Map::new();
        m.insert("rule".into(), json!(SUMMARY_RULE));
        m.insert("n_scenarios".into(), json!(self.n_scenarios));
        m.insert("n_ok".into(), json!(self.n_ok));
        for (spec, stat) in self.specs.iter().zip(&self.outputs) {
            match stat {
                OutputStat::Numeric(s) => {
                    let mut v = s.to_json(spec.kind);
                    if let Value::Object(o) = &mut v {
                        o.insert("unit".into(), json!(spec.unit));
                        if let Some(event) = spec.defined_when {
                            // The statistics are of the scenarios where the
                            // event happened, not of every ok scenario.
                            o.insert("defined_when".into(), json!(event));
                        }
                    }
                    m.insert(spec.name.to_string(), v);
                }
                OutputStat::Label(c) => {
                    m.insert(format!("{}_counts", spec.name), c.to_json());
                }
            }
        }
        Value::Object(m)
    }
}

/// The summary's JSON restricted to the selected outputs (indices into
/// `summary`'s registry; the status counts are always kept: they say which
/// scenarios the statistics cover).
pub(crate) fn selected_summary(selected: &[usize], summary: &StudySummary) -> Value {
    let mut v = summary.to_json();
    if let Value::Object(m) = &mut v {
        for (i, spec) in summary.specs().iter().enumerate() {
            if spec.name != "status" && !selected.contains(&i) {
                m.remove(spec.name);
                m.remove(&format!("{}_counts", spec.name));
            }
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::crash::CRASH_OUTPUTS;

    /// The sketch's rounding up equals `f64::ceil` at integers, just above
    /// and below them, at ±0, and across the whole key range.
    #[test]
    fn ceil_to_i64_is_ceil() {
        let mut ys = vec![0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 1e-300, -1e-300];
        for k in -400_000i64..=400_000 {
            if k % 997 == 0 || k.abs() < 3 {
                let y = k as f64;
                ys.extend([y, y.next_up(), y.next_down(), y + 0.5]);
            }
        }
        let mut rng = Rng(7);
        for _ in 0..100_000 {
            ys.push((rng.uniform() - 0.5) * 8e5);
        }
        for y in ys {
            assert_eq!(ceil_to_i64(y), y.ceil() as i64, "{y:e}");
        }
        let (lo, hi) = key_range();
        assert_eq!(lo, (f64::from_bits(1).ln() / SKETCH_LN_GAMMA).ceil() as i64);
        assert_eq!(hi, (f64::MAX.ln() / SKETCH_LN_GAMMA).ceil() as i64);
    }

    /// SplitMix64: a tiny deterministic generator for test data.
    struct Rng(u64);
    impl Rng {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        /// Uniform in (0, 1).
        fn uniform(&mut self) -> f64 {
            ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn normal(&mut self) -> f64 {
            let (u, v) = (self.uniform(), self.uniform());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        }
    }

    const N: usize = 100_000;

    fn shapes() -> Vec<(&'static str, Vec<f64>)> {
        let mut r = Rng(42);
        let uniform = (0..N).map(|_| r.uniform()).collect();
        let lognormal = (0..N).map(|_| r.normal().exp()).collect();
        let mixed = (0..N)
            .map(|_| {
                if r.uniform() < 0.3 {
                    -50.0 * r.normal().abs() - 1.0
                } else {
                    10.0 * r.normal()
                }
            })
            .collect();
        let zeros = (0..N)
            .map(|_| {
                let u = r.uniform();
                if u < 0.6 {
                    0.0
                } else if u < 0.7 {
                    -r.normal().exp()
                } else {
                    1e3 * r.normal().exp()
                }
            })
            .collect();
        let constant = vec![3.7; N];
        vec![
            ("uniform", uniform),
            ("lognormal", lognormal),
            ("mixed sign", mixed),
            ("many zeros", zeros),
            ("constant", constant),
        ]
    }

    fn sketch_of(xs: &[f64]) -> QuantileSketch {
        let mut s = QuantileSketch::new();
        for &x in xs {
            s.insert(x);
        }
        s
    }

    #[test]
    fn ln_gamma_literal_is_two_atanh_alpha() {
        let exact = (SKETCH_ALPHA.ln_1p() - (-SKETCH_ALPHA).ln_1p()).abs();
        assert!((SKETCH_LN_GAMMA - exact).abs() <= 2.0 * f64::EPSILON * exact);
        let gamma = SKETCH_LN_GAMMA.exp();
        assert!(((gamma - 1.0) / (gamma + 1.0) - SKETCH_ALPHA).abs() < 1e-15);
    }

    #[test]
    fn moments_match_two_pass_and_merge() {
        let mut r = Rng(7);
        // Large mean, small spread: where the naive formula loses digits.
        let xs: Vec<f64> = (0..N).map(|_| 1e6 + r.normal()).collect();
        // Reference: shifted two-pass (x − 10⁶ is exact for these x).
        let mean = 1e6 + xs.iter().map(|x| x - 1e6).sum::<f64>() / N as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (N - 1) as f64;
        let mut all = RunningMoments::new();
        xs.iter().for_each(|&x| all.push(x));
        assert!((all.mean() - mean).abs() < 1e-7, "{} vs {mean}", all.mean());
        assert!((all.variance() / var - 1.0).abs() < 1e-9);
        let mut merged = RunningMoments::new();
        for chunk in xs.chunks(7_777) {
            let mut m = RunningMoments::new();
            chunk.iter().for_each(|&x| m.push(x));
            merged.merge(&m);
        }
        assert_eq!(merged.count, all.count);
        assert!((merged.mean() - mean).abs() < 1e-7);
        assert!((merged.sd() / var.sqrt() - 1.0).abs() < 1e-9);
        assert_eq!(merged.min(), all.min());
        assert_eq!(merged.max(), all.max());
        let empty = RunningMoments::new();
        assert!(empty.mean().is_nan() && empty.sd().is_nan() && empty.min().is_nan());
    }

    #[test]
    fn sketch_relative_error_within_alpha() {
        let qs: Vec<f64> = (0..=1000).map(|i| i as f64 / 1000.0).collect();
        for (name, xs) in shapes() {
            let s = sketch_of(&xs);
            assert_eq!(s.count(), N as u64);
            let mut sorted = xs.clone();
            sorted.sort_by(f64::total_cmp);
            for &q in &qs {
                let exact = sorted[(q * (N - 1) as f64).floor() as usize];
                let est = s.quantile(q);
                let err = (est - exact).abs();
                assert!(
                    err <= SKETCH_ALPHA * exact.abs() * (1.0 + 1e-9),
                    "{name}: q = {q}: estimate {est}, exact {exact}"
                );
            }
            assert_eq!(s.quantile(0.0), sorted[0]);
            assert_eq!(s.quantile(1.0), sorted[N - 1]);
        }
    }

    #[test]
    fn sketch_merge_is_exact_commutative_associative() {
        for (name, xs) in shapes() {
            let whole = sketch_of(&xs);
            // Uneven shards, as a chunked engine with a ragged tail makes.
            let cuts = [0, 1, 13_000, 13_001, 40_000, 77_777, 99_999, N];
            let shards: Vec<QuantileSketch> = cuts
                .windows(2)
                .map(|w| sketch_of(&xs[w[0]..w[1]]))
                .collect();
            let mut forward = QuantileSketch::new();
            shards.iter().for_each(|s| forward.merge(s));
            let mut backward = QuantileSketch::new();
            shards.iter().rev().for_each(|s| backward.merge(s));
            // ((a b)(c d))((e f) g): a tree, as a parallel reduction makes.
            let pair = |a: &QuantileSketch, b: &QuantileSketch| {
                let mut m = a.clone();
                m.merge(b);
                m
            };
            let tree = pair(
                &pair(&pair(&shards[0], &shards[1]), &pair(&shards[2], &shards[3])),
                &pair(&pair(&shards[4], &shards[5]), &shards[6]),
            );
            assert_eq!(forward, whole, "{name}");
            assert_eq!(backward, whole, "{name}");
            assert_eq!(tree, whole, "{name}");
            // Insertion order does not matter either.
            let mut rev: Vec<f64> = xs.clone();
            rev.reverse();
            assert_eq!(sketch_of(&rev), whole, "{name}");
        }
    }

    /// Every quantile of `xs` from its sketch is within α of the exact
    /// order statistic (plus the 2⁻¹⁰⁷⁴ rounding step of a subnormal).
    fn assert_alpha_everywhere(name: &str, xs: &[f64], s: &QuantileSketch) {
        let mut sorted = xs.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        for i in 0..=2000 {
            let q = i as f64 / 2000.0;
            let exact = sorted[(q * (n - 1) as f64).floor() as usize];
            let est = s.quantile(q);
            assert!(
                (est - exact).abs()
                    <= SKETCH_ALPHA * exact.abs() * (1.0 + 1e-9) + f64::from_bits(1),
                "{name}: q = {q}: estimate {est}, exact {exact}"
            );
        }
    }

    #[test]
    fn sketch_keeps_alpha_over_any_range() {
        let mut r = Rng(12);
        // Log-uniform magnitudes over 1e-12 .. 1e9 on both signs, and exact
        // zeros: HIC15's spread (1.8e-11 .. 6.5e8), where the capped store
        // of 8192 buckets reported p5 = p50 = 50.149.
        let hic_like: Vec<f64> = (0..N)
            .map(|_| {
                let u = r.uniform();
                let m = 10f64.powf(21.0 * r.uniform() - 12.0);
                if u < 0.1 {
                    0.0
                } else if u < 0.4 {
                    -m
                } else {
                    m
                }
            })
            .collect();
        // And the whole normal f64 range, 1e-307 .. 1e308.
        let full: Vec<f64> = (0..N)
            .map(|_| {
                let m = 10f64.powf(615.0 * r.uniform() - 307.0);
                if r.uniform() < 0.5 { -m } else { m }
            })
            .collect();
        for (name, xs) in [("1e-12..1e9", hic_like), ("1e-307..1e308", full)] {
            let whole = sketch_of(&xs);
            assert_eq!(whole.count(), N as u64);
            assert!(whole.bucket_count() <= N, "{name}");
            assert_alpha_everywhere(name, &xs, &whole);
            // Split, merged in reverse and as a tree: the same sketch.
            let mut merged = QuantileSketch::new();
            for chunk in xs.chunks(3_333).rev() {
                merged.merge(&sketch_of(chunk));
            }
            assert_eq!(merged, whole, "{name}");
            let (left, right) = xs.split_at(N / 3);
            let mut tree = sketch_of(right);
            tree.merge(&sketch_of(left));
            assert_eq!(tree, whole, "{name}");
            let mut rev = xs.clone();
            rev.reverse();
            assert_eq!(sketch_of(&rev), whole, "{name}");
            // And read back from saved state, bit for bit.
            let text = serde_json::to_string(&whole).unwrap();
            let back: QuantileSketch = serde_json::from_str(&text).unwrap();
            back.check().unwrap();
            assert_eq!(back, whole, "{name}");
        }
        // The extremes of f64 one by one: the largest, the smallest normal,
        // subnormals, on both signs.
        let extremes = [
            f64::MAX,
            -f64::MAX,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 1024.0,
            f64::from_bits(1),
            -f64::from_bits(3),
            1.0,
            0.0,
        ];
        let xs: Vec<f64> = (0..2001).map(|i| extremes[i % extremes.len()]).collect();
        assert_alpha_everywhere("extremes", &xs, &sketch_of(&xs));
    }

    #[test]
    fn bucket_store_holds_exactly_what_a_map_would() {
        // Keys that grow the window both ways, overrun it both ways and come
        // back inside it, in several orders: the contents are a plain map's,
        // every key in one place, the window never wider than its cap.
        let mut r = Rng(5);
        let span = DENSE_SPAN;
        let mut keys: Vec<i64> = (0..20_000)
            .map(|i| match i % 4 {
                0 => (r.uniform() * 3.0 * span as f64) as i64 - span,
                1 => 100 - i / 4,
                2 => i / 2,
                _ => 7,
            })
            .collect();
        for order in 0..3 {
            match order {
                1 => keys.reverse(),
                2 => keys.sort_unstable_by_key(|&k| (k % 97, k)),
                _ => {}
            }
            let mut store = BucketStore::default();
            let mut map = BTreeMap::<i64, u64>::new();
            for (i, &k) in keys.iter().enumerate() {
                let n = 1 + (i % 3) as u64;
                store.add(k, n);
                *map.entry(k).or_insert(0) += n;
            }
            let want: Vec<(i64, u64)> = map.iter().map(|(&k, &c)| (k, c)).collect();
            assert_eq!(store.iter().collect::<Vec<_>>(), want, "order {order}");
            let back: Vec<(i64, u64)> = store.iter().rev().collect();
            assert!(back.iter().rev().eq(want.iter()), "order {order}");
            assert_eq!(store.len(), map.len());
            assert!(store.dense.len() as i64 <= span);
            assert!(
                !store.sparse.is_empty() && store.dense.iter().any(|&c| c != 0),
                "order {order}"
            );
            assert!(
                store
                    .sparse
                    .keys()
                    .all(|&k| k < store.lo || k >= store.lo + store.dense.len() as i64)
            );
            let mut merged = BucketStore::default();
            merged.merge(&store);
            assert_eq!(merged, store);
        }
    }

    #[test]
    fn saved_sketch_state_is_checked() {
        let s = sketch_of(&[-3.0, 1.0, 2.0, 1e9, 0.0]);
        let good = serde_json::to_value(&s).unwrap();
        assert!(good["positive"]["keys"].as_array().unwrap().len() == 3);
        let bad = |f: &dyn Fn(&mut Value)| {
            let mut v = good.clone();
            f(&mut v);
            serde_json::from_value::<QuantileSketch>(v)
                .map_err(|e| e.to_string())
                .and_then(|s| s.check())
                .unwrap_err()
        };
        let e = bad(&|v| v["positive"]["keys"].as_array_mut().unwrap().reverse());
        assert!(e.contains("ascending"), "{e}");
        let e = bad(&|v| v["positive"]["counts"][0] = json!(0));
        assert!(e.contains("empty bucket"), "{e}");
        let e = bad(&|v| v["negative"]["keys"][0] = json!(i64::MAX));
        assert!(e.contains("outside"), "{e}");
        let e = bad(&|v| v["negative"]["counts"] = json!([1, 1]));
        assert!(e.contains("keys but"), "{e}");
        let e = bad(&|v| v["positive"]["counts"][1] = json!(u64::MAX));
        assert!(e.contains("sketch count"), "{e}");
        let e = bad(&|v| v["count"] = json!(6));
        assert!(e.contains("sketch count 6 but 5"), "{e}");
    }

    #[test]
    fn sketch_edge_cases() {
        let mut s = QuantileSketch::new();
        assert!(s.quantile(0.5).is_nan());
        s.insert(f64::NAN);
        s.insert(f64::INFINITY);
        assert_eq!(s.count(), 0);
        s.insert(-0.0);
        s.insert(0.0);
        assert_eq!(s.quantile(0.5), 0.0);
        assert!(s.quantile(1.5).is_nan() && s.quantile(-0.1).is_nan());
        s.insert(f64::MAX);
        s.insert(f64::MIN_POSITIVE / 4.0); // subnormal
        s.insert(-f64::MAX);
        assert_eq!(s.quantile(1.0), f64::MAX);
        assert_eq!(s.quantile(0.0), -f64::MAX);
    }

    #[test]
    fn wilson_interval_textbook() {
        let p = Proportion {
            successes: 8,
            n: 10,
        };
        let (lo, hi) = p.wilson_interval(1.96);
        assert!((lo - 0.4902).abs() < 5e-5, "{lo}");
        assert!((hi - 0.9433).abs() < 5e-5, "{hi}");
        let none = Proportion {
            successes: 0,
            n: 10,
        }
        .wilson_interval(1.96);
        assert_eq!(none.0, 0.0);
        assert!((none.1 - 0.2775).abs() < 5e-5, "{}", none.1);
        let all = Proportion {
            successes: 10,
            n: 10,
        }
        .wilson_interval(1.96);
        assert!((all.0 - 0.7225).abs() < 5e-5 && all.1 == 1.0);
        assert_eq!(Proportion::default().wilson_interval(1.96), (0.0, 1.0));
    }

    #[test]
    fn wilson_bounds_are_exactly_0_and_1_at_no_and_every_success() {
        // Before: k = 0 of n = 64 gave a lower bound of 1.084e-19, which the
        // reports printed.
        for n in 1..=5000u64 {
            let none = Proportion { successes: 0, n }.wilson_interval(1.96);
            let all = Proportion { successes: n, n }.wilson_interval(1.96);
            assert_eq!((none.0, all.1), (0.0, 1.0), "n = {n}");
            assert!(none.1 > 0.0 && none.1 < 1.0 && all.0 > 0.0 && all.0 < 1.0);
        }
    }

    #[test]
    fn output_summary_excludes_nonfinite() {
        let mut s = OutputSummary::new();
        for x in [1.0, f64::NAN, 3.0, f64::INFINITY, 0.0, f64::NEG_INFINITY] {
            s.push(x);
        }
        assert_eq!(s.nonfinite, 3);
        assert_eq!(s.moments.count, 3);
        assert!((s.moments.mean() - 4.0 / 3.0).abs() < 1e-15);
        assert_eq!(s.proportion, Proportion { successes: 2, n: 3 });
        let j = s.to_json(OutputKind::Bool);
        assert_eq!(j["n"], 3);
        assert_eq!(j["nonfinite"], 3);
        assert_eq!(j["min"], 0.0);
        assert_eq!(j["max"], 3.0);
        assert!(j["ci_low"].as_f64().unwrap() < 2.0 / 3.0);
        let empty = OutputSummary::new().to_json(OutputKind::Bool);
        assert!(
            empty["mean"].is_null() && empty["p50"].is_null() && empty["probability"].is_null()
        );
        assert!(
            OutputSummary::new()
                .to_json(OutputKind::Real)
                .get("probability")
                .is_none()
        );
    }

    fn index(name: &str) -> usize {
        crate::models::crash::crash_output(name).unwrap().0
    }

    /// A synthetic crash row: status cycles ok, ok, ok, nonfinite, unstable.
    fn row(i: usize, r: &mut Rng) -> Vec<f64> {
        let mut v = vec![0.0; CRASH_OUTPUTS.len()];
        v[index("head_excursion_m")] = 0.4 + 0.1 * r.normal();
        v[index("wheelie")] = (r.uniform() < 0.1) as u8 as f64;
        v[index("contact_part")] = (i % 3) as f64;
        v[index("hic15")] = if i % 5 == 3 {
            f64::NAN
        } else {
            100.0 * r.normal().exp()
        };
        v[index("status")] = [0.0, 0.0, 0.0, 1.0, 2.0][i % 5];
        v
    }

    /// An output whose event did not happen is counted apart, neither
    /// averaged nor counted as non-finite; a NaN where the event did
    /// happen is non-finite.
    #[test]
    fn study_summary_leaves_undefined_values_out() {
        let mut s = StudySummary::for_outputs(CRASH_OUTPUTS);
        for i in 0..10 {
            let mut v = vec![0.0; CRASH_OUTPUTS.len()];
            let contact = i % 2 == 0;
            v[index("contact")] = contact as u8 as f64;
            v[index("impact_speed_mps")] = match (contact, i) {
                (true, 8) => f64::NAN,
                (true, _) => 1.0 + i as f64,
                (false, _) => f64::NAN,
            };
            s.push(&v);
        }
        let speed = s.numeric("impact_speed_mps").unwrap();
        assert_eq!(
            (speed.moments.count, speed.nonfinite, speed.undefined),
            (4, 1, 5)
        );
        assert_eq!(speed.moments.mean(), (1.0 + 3.0 + 5.0 + 7.0) / 4.0);
        let j = s.to_json();
        assert_eq!(j["impact_speed_mps"]["n"], 4);
        assert_eq!(j["impact_speed_mps"]["n_defined"], 5);
        assert_eq!(j["impact_speed_mps"]["defined_when"], "contact");
        assert_eq!(j["head_excursion_m"]["n_defined"], 10);
        // Saved and merged, the count survives.
        let back = StudySummary::from_saved(CRASH_OUTPUTS, s.to_saved()).unwrap();
        assert_eq!(back.numeric("impact_speed_mps").unwrap().undefined, 5);
        let mut twice = s.clone();
        twice.merge(&s);
        assert_eq!(twice.numeric("impact_speed_mps").unwrap().undefined, 10);
    }

    #[test]
    fn study_summary_counts_statistics_over_ok() {
        let mut r = Rng(3);
        let rows: Vec<Vec<f64>> = (0..10_000).map(|i| row(i, &mut r)).collect();
        let mut whole = StudySummary::for_outputs(CRASH_OUTPUTS);
        rows.iter().for_each(|v| whole.push(v));
        assert_eq!(whole.n_scenarios, 10_000);
        assert_eq!(whole.n_ok, 6_000);
        let status = whole.status_counts().unwrap();
        assert_eq!(status.get("ok"), Some(6_000));
        assert_eq!(status.get("nonfinite"), Some(2_000));
        assert_eq!(status.get("unstable"), Some(2_000));
        // Only ok rows: the NaN hic15 rows (status nonfinite) never enter.
        let hic = whole.numeric("hic15").unwrap();
        assert_eq!((hic.moments.count, hic.nonfinite), (6_000, 0));
        assert_eq!(whole.label_counts("contact_part").unwrap().total(), 6_000);

        // Chunked, merged in order: counts and sketches exact, moments close.
        let mut merged = StudySummary::for_outputs(CRASH_OUTPUTS);
        for chunk in rows.chunks(999) {
            let mut s = StudySummary::for_outputs(CRASH_OUTPUTS);
            chunk.iter().for_each(|v| s.push(v));
            merged.merge(&s);
        }
        assert_eq!(merged.n_ok, whole.n_ok);
        assert_eq!(merged.status_counts(), whole.status_counts());
        assert_eq!(
            merged.label_counts("contact_part"),
            whole.label_counts("contact_part")
        );
        let (a, b) = (merged.numeric("hic15").unwrap(), hic);
        assert_eq!(a.sketch, b.sketch);
        assert_eq!(a.proportion, b.proportion);
        assert!((a.moments.mean() / b.moments.mean() - 1.0).abs() < 1e-12);

        let j = whole.to_json();
        assert_eq!(j["rule"], SUMMARY_RULE);
        assert_eq!(j["status_counts"]["nonfinite"], 2_000);
        assert_eq!(j["contact_part_counts"]["head"], 2_000);
        assert_eq!(j["hic15"]["n"], 6_000);
        assert_eq!(j["hic15"]["unit"], "-");
        assert!(j["wheelie"]["probability"].as_f64().unwrap() < 0.2);
        assert!(j.get("status").is_none() && j.get("contact_part").is_none());
        for spec in CRASH_OUTPUTS {
            if !matches!(spec.kind, OutputKind::Label(_)) {
                let o = &j[spec.name];
                for key in [
                    "n",
                    "nonfinite",
                    "mean",
                    "sd",
                    "min",
                    "max",
                    "p5",
                    "p50",
                    "p95",
                    "p99",
                ] {
                    assert!(o.get(key).is_some(), "{}.{key}", spec.name);
                }
            }
        }
    }

    #[test]
    fn saved_summaries_read_back_bit_for_bit() {
        let mut r = Rng(11);
        let mut whole = StudySummary::for_outputs(CRASH_OUTPUTS);
        for i in 0..5_000 {
            whole.push(&row(i, &mut r));
        }
        // An untouched summary too: empty moments hold ±∞, sketches nothing.
        for s in [whole, StudySummary::for_outputs(CRASH_OUTPUTS)] {
            let text = serde_json::to_string(&s.to_saved()).unwrap();
            let saved: SavedSummary = serde_json::from_str(&text).unwrap();
            let back = StudySummary::from_saved(CRASH_OUTPUTS, saved).unwrap();
            assert_eq!(back, s);
            assert_eq!(back.to_json(), s.to_json());
            for (a, b) in back.outputs.iter().zip(&s.outputs) {
                if let (OutputStat::Numeric(a), OutputStat::Numeric(b)) = (a, b) {
                    let m = |x: &RunningMoments| [x.mean, x.m2, x.min, x.max].map(f64::to_bits);
                    assert_eq!(m(&a.moments), m(&b.moments));
                }
            }
        }
        // Another registry's data is refused, naming the output.
        let text =
            serde_json::to_string(&StudySummary::for_outputs(CRASH_OUTPUTS).to_saved()).unwrap();
        let saved: SavedSummary = serde_json::from_str(&text).unwrap();
        let e = StudySummary::from_saved(crate::models::ride::RIDE_OUTPUTS, saved).unwrap_err();
        assert!(
            e.contains("outputs saved") || e.contains("registry has"),
            "{e}"
        );
    }

    #[test]
    fn exact_f64_round_trips_every_kind_of_value() {
        #[derive(Serialize, Deserialize)]
        struct W(#[serde(with = "exact_f64")] f64);
        let mut r = Rng(5);
        let mut xs: Vec<f64> = (0..200_000).map(|_| f64::from_bits(r.next_u64())).collect();
        xs.extend([
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            5e-324,
            f64::MAX,
            -f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.1 + 0.2,
            1.0 / 3.0,
        ]);
        for x in xs {
            let text = serde_json::to_string(&W(x)).unwrap();
            let W(y) = serde_json::from_str(&text).unwrap();
            if x.is_nan() {
                assert!(y.is_nan(), "{text}");
            } else {
                assert_eq!(y.to_bits(), x.to_bits(), "{text}");
            }
        }
    }
}
