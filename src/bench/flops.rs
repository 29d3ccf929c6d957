//! Counted floating-point operations of the crash model, for `chairsim
//! bench`'s fraction of the machine's peak.
//!
//! [`Counted`] is a [`Real`] that computes in f64 (every result is the f64
//! result, bit for bit, so a scenario takes the same path as the reference)
//! and counts each operation, per thread, by category ([`Ops`]). Running
//! the model with it counts the scalar operations the source code asks for:
//! not hardware counters, and not what the compiler emits (it may fold
//! constants, hoist, or vectorise; libm's `sin` is many instructions).
//!
//! It is written out by hand, with no macro-generated blanket forwarding
//! or derived arithmetic, because it is the measuring instrument: each
//! method says which category it charges, so a reader can check that
//! nothing is counted twice (a default method calling another counted one)
//! or not at all. Every method of `num_traits::Float` (0.2) is implemented
//! explicitly, defaults included, and forwards to `<f64 as Float>`, so the
//! values are exactly what the generic model computes with `T = f64`.
//!
//! Not counted: conversions (`Real::of`, `Real::f64`, `NumCast`,
//! `ToPrimitive`: free in f64, constant-folded or a cvt in f32) and
//! constants (`zero`, `one`, `epsilon`, ...).

use std::cell::Cell;
use std::cmp::Ordering;
use std::fmt;
use std::num::FpCategory;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

use num_traits::{Float, Num, NumCast, One, ToPrimitive, Zero};
use serde::Serialize;

use crate::models::Crash;
use crate::models::crash::dynamics::{CrashState, step};
use crate::models::crash::geometry::Setup;
use crate::models::crash::params::CrashParams;
use crate::models::crash::{self, CRASH_OUTPUTS, CrashOutcome, Tables};
use crate::num::real::Real;
use crate::study::Study;

/// The operation categories, indices into the per-thread counters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(usize)]
enum Cat {
    /// `+`, `-` (and `abs_sub`'s subtraction).
    Add,
    /// `*`.
    Mul,
    /// `mul_add`: one fused multiply-add.
    Fma,
    /// `/`, `recip`, `%`.
    Div,
    Sqrt,
    /// libm calls: trigonometric, hyperbolic, exponential, logarithmic,
    /// powers, `cbrt`, `hypot`.
    Transcendental,
    /// `<`, `==`, ..., `min`, `max`, `clamp`, `abs`, classification
    /// (`is_nan`, `is_finite`, sign tests): not flops.
    Compare,
    /// Negation, rounding (`floor`, `round`, `fract`, ...), `signum`,
    /// `copysign`, `to_degrees`/`to_radians` (a multiply, but a fixed one):
    /// not counted as flops.
    Other,
}

const CATS: usize = 8;

thread_local! {
    static COUNTS: [Cell<u64>; CATS] = const { [const { Cell::new(0) }; CATS] };
}

#[inline(always)]
fn tick(c: Cat) {
    COUNTS.with(|k| {
        let k = &k[c as usize];
        k.set(k.get() + 1);
    });
}

/// This thread's counters since it started.
fn snapshot() -> [u64; CATS] {
    COUNTS.with(|k| std::array::from_fn(|i| k[i].get()))
}

/// Operation counts by category: totals (integers, exact as f64 below 2^53)
/// or averages (per step).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Ops {
    /// Additions and subtractions.
    pub add: f64,
    pub mul: f64,
    /// Fused multiply-adds (`mul_add`), each 2 flops in [`Ops::basic`].
    pub fma: f64,
    /// Divisions, reciprocals, remainders.
    pub div: f64,
    pub sqrt: f64,
    /// sin, cos, tan, atan2, exp, ln, powf, ...: libm calls.
    pub transcendental: f64,
    /// Comparisons, min, max, abs, classification: not flops.
    pub compare: f64,
    /// Negation, rounding, sign manipulation: not flops.
    pub other: f64,
}

impl Ops {
    fn of_counts(c: [u64; CATS]) -> Self {
        let f = |c: Cat| c as usize;
        let v = |cat: Cat| c[f(cat)] as f64;
        Ops {
            add: v(Cat::Add),
            mul: v(Cat::Mul),
            fma: v(Cat::Fma),
            div: v(Cat::Div),
            sqrt: v(Cat::Sqrt),
            transcendental: v(Cat::Transcendental),
            compare: v(Cat::Compare),
            other: v(Cat::Other),
        }
    }

    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Ops {
            add: f(self.add, o.add),
            mul: f(self.mul, o.mul),
            fma: f(self.fma, o.fma),
            div: f(self.div, o.div),
            sqrt: f(self.sqrt, o.sqrt),
            transcendental: f(self.transcendental, o.transcendental),
            compare: f(self.compare, o.compare),
            other: f(self.other, o.other),
        }
    }

    /// Every field divided by `n`.
    pub fn per(self, n: f64) -> Self {
        self.zip(self, |a, _| a / n)
    }

    /// Basic flops: add + sub + mul + div, an fma counted as 2.
    pub fn basic(&self) -> f64 {
        self.add + self.mul + 2.0 * self.fma + self.div
    }

    /// sqrt and transcendental calls.
    pub fn special(&self) -> f64 {
        self.sqrt + self.transcendental
    }

    /// [`Ops::basic`] plus each sqrt and transcendental call at
    /// `special_cost` flops (1: a lower bound).
    pub fn flops(&self, special_cost: f64) -> f64 {
        self.basic() + special_cost * self.special()
    }
}

impl Add for Ops {
    type Output = Ops;
    fn add(self, o: Ops) -> Ops {
        self.zip(o, |a, b| a + b)
    }
}

impl Sub for Ops {
    type Output = Ops;
    fn sub(self, o: Ops) -> Ops {
        self.zip(o, |a, b| a - b)
    }
}

/// Runs `f` and returns what it counted on this thread (nested calls and
/// other threads do not disturb it).
pub fn counting<R>(f: impl FnOnce() -> R) -> (R, Ops) {
    let before = snapshot();
    let r = f();
    let after = snapshot();
    let d = std::array::from_fn(|i| after[i] - before[i]);
    (r, Ops::of_counts(d))
}

// ---------------------------------------------------------------------------
// The counting float

/// An f64 that counts the operations done on it ([module docs](self)).
#[derive(Clone, Copy, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(transparent)]
pub struct Counted(pub f64);

impl fmt::Debug for Counted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&self.0, f)
    }
}

impl fmt::Display for Counted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

impl Real for Counted {
    type MaskBits = u64;
    #[inline(always)]
    fn of(v: f64) -> Self {
        Counted(v)
    }
    #[inline(always)]
    fn f64(self) -> f64 {
        self.0
    }
}

/// A binary operator and its assign form, charged to `cat`.
macro_rules! binop {
    ($Tr:ident, $m:ident, $TrA:ident, $ma:ident, $op:tt, $cat:expr) => {
        impl $Tr for Counted {
            type Output = Counted;
            #[inline(always)]
            fn $m(self, o: Counted) -> Counted {
                tick($cat);
                Counted(self.0 $op o.0)
            }
        }
        impl $TrA for Counted {
            #[inline(always)]
            fn $ma(&mut self, o: Counted) {
                *self = $Tr::$m(*self, o);
            }
        }
    };
}

binop!(Add, add, AddAssign, add_assign, +, Cat::Add);
binop!(Sub, sub, SubAssign, sub_assign, -, Cat::Add);
binop!(Mul, mul, MulAssign, mul_assign, *, Cat::Mul);
binop!(Div, div, DivAssign, div_assign, /, Cat::Div);
binop!(Rem, rem, RemAssign, rem_assign, %, Cat::Div);

impl Neg for Counted {
    type Output = Counted;
    #[inline(always)]
    fn neg(self) -> Counted {
        tick(Cat::Other);
        Counted(-self.0)
    }
}

impl PartialEq for Counted {
    #[inline(always)]
    fn eq(&self, o: &Counted) -> bool {
        tick(Cat::Compare);
        self.0 == o.0
    }
}

// Each comparison is one count: the defaults of `lt` etc. would go through
// `partial_cmp`, which is also counted once, but spelling them out keeps the
// tally obvious.
impl PartialOrd for Counted {
    #[inline(always)]
    fn partial_cmp(&self, o: &Counted) -> Option<Ordering> {
        tick(Cat::Compare);
        self.0.partial_cmp(&o.0)
    }
    #[inline(always)]
    fn lt(&self, o: &Counted) -> bool {
        tick(Cat::Compare);
        self.0 < o.0
    }
    #[inline(always)]
    fn le(&self, o: &Counted) -> bool {
        tick(Cat::Compare);
        self.0 <= o.0
    }
    #[inline(always)]
    fn gt(&self, o: &Counted) -> bool {
        tick(Cat::Compare);
        self.0 > o.0
    }
    #[inline(always)]
    fn ge(&self, o: &Counted) -> bool {
        tick(Cat::Compare);
        self.0 >= o.0
    }
}

impl Zero for Counted {
    #[inline(always)]
    fn zero() -> Self {
        Counted(0.0)
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        tick(Cat::Compare);
        self.0 == 0.0
    }
}

impl One for Counted {
    #[inline(always)]
    fn one() -> Self {
        Counted(1.0)
    }
}

impl Num for Counted {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        <f64 as Num>::from_str_radix(s, radix).map(Counted)
    }
}

/// Conversions: not counted (see the module docs).
impl ToPrimitive for Counted {
    fn to_isize(&self) -> Option<isize> {
        self.0.to_isize()
    }
    fn to_i8(&self) -> Option<i8> {
        self.0.to_i8()
    }
    fn to_i16(&self) -> Option<i16> {
        self.0.to_i16()
    }
    fn to_i32(&self) -> Option<i32> {
        self.0.to_i32()
    }
    fn to_i64(&self) -> Option<i64> {
        self.0.to_i64()
    }
    fn to_i128(&self) -> Option<i128> {
        self.0.to_i128()
    }
    fn to_usize(&self) -> Option<usize> {
        self.0.to_usize()
    }
    fn to_u8(&self) -> Option<u8> {
        self.0.to_u8()
    }
    fn to_u16(&self) -> Option<u16> {
        self.0.to_u16()
    }
    fn to_u32(&self) -> Option<u32> {
        self.0.to_u32()
    }
    fn to_u64(&self) -> Option<u64> {
        self.0.to_u64()
    }
    fn to_u128(&self) -> Option<u128> {
        self.0.to_u128()
    }
    fn to_f32(&self) -> Option<f32> {
        self.0.to_f32()
    }
    fn to_f64(&self) -> Option<f64> {
        Some(self.0)
    }
}

impl NumCast for Counted {
    fn from<N: ToPrimitive>(n: N) -> Option<Self> {
        <f64 as NumCast>::from(n).map(Counted)
    }
}

/// A `Float` method of one argument, charged to `cat`.
macro_rules! unary {
    ($($m:ident: $cat:expr;)*) => {$(
        #[inline(always)]
        fn $m(self) -> Self {
            tick($cat);
            Counted(<f64 as Float>::$m(self.0))
        }
    )*};
}

/// A `Float` method of two arguments, charged to `cat`.
macro_rules! binary {
    ($($m:ident: $cat:expr;)*) => {$(
        #[inline(always)]
        fn $m(self, o: Self) -> Self {
            tick($cat);
            Counted(<f64 as Float>::$m(self.0, o.0))
        }
    )*};
}

/// A `Float` predicate, charged to `Compare`.
macro_rules! test {
    ($($m:ident;)*) => {$(
        #[inline(always)]
        fn $m(self) -> bool {
            tick(Cat::Compare);
            <f64 as Float>::$m(self.0)
        }
    )*};
}

/// Every method of `num_traits::Float` 0.2.19, in the trait's order.
impl Float for Counted {
    // Constants: not counted.
    fn nan() -> Self {
        Counted(f64::NAN)
    }
    fn infinity() -> Self {
        Counted(f64::INFINITY)
    }
    fn neg_infinity() -> Self {
        Counted(f64::NEG_INFINITY)
    }
    fn neg_zero() -> Self {
        Counted(-0.0)
    }
    fn min_value() -> Self {
        Counted(f64::MIN)
    }
    fn min_positive_value() -> Self {
        Counted(f64::MIN_POSITIVE)
    }
    fn epsilon() -> Self {
        Counted(f64::EPSILON)
    }
    fn max_value() -> Self {
        Counted(f64::MAX)
    }

    test! {
        is_nan;
        is_infinite;
        is_finite;
        is_normal;
        is_subnormal;
    }

    fn classify(self) -> FpCategory {
        tick(Cat::Compare);
        <f64 as Float>::classify(self.0)
    }

    unary! {
        floor: Cat::Other;
        ceil: Cat::Other;
        round: Cat::Other;
        trunc: Cat::Other;
        fract: Cat::Other;
        abs: Cat::Compare;
        signum: Cat::Other;
    }

    test! {
        is_sign_positive;
        is_sign_negative;
    }

    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        tick(Cat::Fma);
        Counted(<f64 as Float>::mul_add(self.0, a.0, b.0))
    }

    unary! {
        recip: Cat::Div;
    }

    #[inline(always)]
    fn powi(self, n: i32) -> Self {
        tick(Cat::Transcendental);
        Counted(<f64 as Float>::powi(self.0, n))
    }

    binary! {
        powf: Cat::Transcendental;
    }

    unary! {
        sqrt: Cat::Sqrt;
        exp: Cat::Transcendental;
        exp2: Cat::Transcendental;
        ln: Cat::Transcendental;
    }

    binary! {
        log: Cat::Transcendental;
    }

    unary! {
        log2: Cat::Transcendental;
        log10: Cat::Transcendental;
        to_degrees: Cat::Other;
        to_radians: Cat::Other;
    }

    binary! {
        max: Cat::Compare;
        min: Cat::Compare;
    }

    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        tick(Cat::Compare);
        Counted(<f64 as Float>::clamp(self.0, lo.0, hi.0))
    }

    binary! {
        abs_sub: Cat::Add;
    }

    unary! {
        cbrt: Cat::Transcendental;
    }

    binary! {
        hypot: Cat::Transcendental;
    }

    unary! {
        sin: Cat::Transcendental;
        cos: Cat::Transcendental;
        tan: Cat::Transcendental;
        asin: Cat::Transcendental;
        acos: Cat::Transcendental;
        atan: Cat::Transcendental;
    }

    binary! {
        atan2: Cat::Transcendental;
    }

    /// One call, both results: counted once.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        tick(Cat::Transcendental);
        let (s, c) = <f64 as Float>::sin_cos(self.0);
        (Counted(s), Counted(c))
    }

    unary! {
        exp_m1: Cat::Transcendental;
        ln_1p: Cat::Transcendental;
        sinh: Cat::Transcendental;
        cosh: Cat::Transcendental;
        tanh: Cat::Transcendental;
        asinh: Cat::Transcendental;
        acosh: Cat::Transcendental;
        atanh: Cat::Transcendental;
    }

    fn integer_decode(self) -> (u64, i16, i8) {
        <f64 as Float>::integer_decode(self.0)
    }

    binary! {
        copysign: Cat::Other;
    }
}

// ---------------------------------------------------------------------------
// The crash model's count

/// Counted operations of crash scenarios.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct FlopCount {
    /// Per integration step taken (settling included, to the run's end): the
    /// scenario loop after the set-up (initial state, settling, the steps
    /// with their outcome tracking and head-injury bins, the final
    /// criteria) over its step count.
    pub step: Ops,
    /// Of `step`, the integrator alone (`dynamics::step`).
    pub integrator: Ops,
    /// Per scenario: deriving the set-up (`Setup::new`: geometry, masses,
    /// contact points), which runs once, in the engine's float type.
    pub setup: Ops,
    /// Scenarios counted.
    pub scenarios: u64,
    /// Their integration steps.
    pub steps: u64,
}

/// Totals of one scenario, and its outcome.
struct ScenarioOps {
    total: Ops,
    setup: Ops,
    integrator: Ops,
    steps: u64,
    outcome: CrashOutcome<Counted>,
}

fn count_scenario(params: &CrashParams<f64>, tables: &Tables<Counted>) -> ScenarioOps {
    // As the engine calls it: `crash::simulate::<T>(&params.cast(), tables)`.
    let p = params.cast::<Counted>();
    let (outcome, total) = counting(|| crash::simulate(&p, tables));
    let (setup, setup_ops) = counting(|| Setup::new(&p));
    // The integrator alone, along the same trajectory: the settling and the
    // simulated steps up to where the outcome loop stopped (at rest, or at
    // sim_duration_ms; its health checks end a run early only on a failed
    // scenario).
    let mut setup = setup;
    setup.obstacle_tabulated = tables.law_deflection_m.len() >= 2;
    let mut st = CrashState::initial(&setup);
    let steps = crate::models::crash_steps(params, outcome.end_time_s.f64());
    let n = steps as u32;
    let ((), integrator) = counting(|| {
        for _ in 0..n {
            step(&setup, &mut st, tables);
        }
    });
    ScenarioOps {
        total,
        setup: setup_ops,
        integrator,
        steps,
        outcome,
    }
}

fn tally(scenarios: impl IntoIterator<Item = ScenarioOps>) -> FlopCount {
    let (mut total, mut setup, mut integrator, mut n, mut steps) =
        (Ops::default(), Ops::default(), Ops::default(), 0u64, 0u64);
    for s in scenarios {
        total = total + s.total;
        setup = setup + s.setup;
        integrator = integrator + s.integrator;
        n += 1;
        steps += s.steps;
    }
    let per_step = steps.max(1) as f64;
    FlopCount {
        step: (total - setup).per(per_step),
        integrator: integrator.per(per_step),
        setup: setup.per(n.max(1) as f64),
        scenarios: n,
        steps,
    }
}

/// Counted operations of one crash scenario: per step (settling included),
/// and of its set-up.
pub fn crash_step_flops(params: &CrashParams<f64>, tables: &Tables<f64>) -> FlopCount {
    tally([count_scenario(params, &tables.cast())])
}

/// [`crash_step_flops`] and the outcome's values ([`CrashOutcome::values`]),
/// which are the f64 run's bit for bit (tested).
pub fn crash_scenario_counted(
    params: &CrashParams<f64>,
    tables: &Tables<f64>,
) -> (FlopCount, [f64; CRASH_OUTPUTS.len()]) {
    let s = count_scenario(params, &tables.cast());
    let values = s.outcome.values();
    (tally([s]), values)
}

/// The mean over the first `count` scenarios of a crash study run with
/// `samples` scenarios (the point set `run` and `bench` use), weighted by
/// steps: total operations over total steps; the set-up per scenario.
/// Counted in parallel on rayon's pool (per-thread counters).
pub fn study_step_flops(
    study: &Study,
    samples: u64,
    count: u64,
) -> crate::error::Result<FlopCount> {
    use rayon::prelude::*;
    let points = study
        .point_set_for(samples, study.seed)
        .map_err(|e| crate::error::Error::input("command line", "--scenarios", e.to_string()))?;
    let tables = study.tables::<Crash>().cast::<Counted>();
    let per: Vec<ScenarioOps> = (0..count.min(samples))
        .into_par_iter()
        .map_init(
            || vec![0.0; study.dims()],
            |u, i| {
                let p = study.scenario_in::<Crash>(&points, i, u);
                count_scenario(&p, &tables)
            },
        )
        .collect();
    Ok(tally(per))
}

// ---------------------------------------------------------------------------
// The machine's peak

/// The machine's f32 peak: cores × SIMD lanes × FMA units × 2 flops × clock.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// GFLOP/s.
    pub gflops: f64,
    /// From the command line (`--peak-gflops`): the fields below are unused.
    pub overridden: bool,
    pub cores: usize,
    /// "avx512f", "avx2", or "unknown" (then 4 lanes: 128-bit SIMD).
    pub simd: &'static str,
    pub f32_lanes: u32,
    /// Assumed 2 (most server cores; some AVX-512 parts have 1).
    pub fma_units: u32,
    pub ghz: f64,
    /// Where `ghz` came from.
    pub clock_source: &'static str,
}

/// FMA units per core assumed by [`Peak`].
pub const FMA_UNITS: u32 = 2;

/// The widest f32 SIMD the CPU runs: its name and lanes.
pub fn simd_lanes() -> (&'static str, u32) {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    {
        if std::is_x86_feature_detected!("avx512f") {
            return ("avx512f", 16);
        }
        if std::is_x86_feature_detected!("avx2") {
            return ("avx2", 8);
        }
    }
    ("unknown", 4)
}

/// The nominal clock from `/proc/cpuinfo` text, GHz: the `@ 2.60GHz` of the
/// first `model name`, else its first `cpu MHz` (on a VM usually the
/// nominal clock; on bare metal the current one).
pub fn nominal_ghz(cpuinfo: &str) -> Option<(f64, &'static str)> {
    let field = |name: &str| {
        cpuinfo
            .lines()
            .filter_map(|l| l.split_once(':'))
            .find(|(k, _)| k.trim() == name)
            .map(|(_, v)| v.trim().to_string())
    };
    let from_model = field("model name").and_then(|m| {
        let at = m.rsplit_once('@')?.1.trim().to_ascii_lowercase();
        let v: f64 = at.strip_suffix("ghz")?.trim().parse().ok()?;
        (v > 0.0).then_some(v)
    });
    if let Some(v) = from_model {
        return Some((v, "model name in /proc/cpuinfo"));
    }
    let mhz: f64 = field("cpu MHz")?.parse().ok()?;
    (mhz > 0.0).then_some((mhz / 1e3, "cpu MHz in /proc/cpuinfo"))
}

impl Peak {
    /// `cores` at the clock `ghz` with this CPU's SIMD.
    pub fn compute(cores: usize, ghz: f64, clock_source: &'static str) -> Self {
        let (simd, f32_lanes) = simd_lanes();
        Peak {
            gflops: cores as f64 * f32_lanes as f64 * FMA_UNITS as f64 * 2.0 * ghz,
            overridden: false,
            cores,
            simd,
            f32_lanes,
            fma_units: FMA_UNITS,
            ghz,
            clock_source,
        }
    }

    /// This machine's, with the clock read from `/proc/cpuinfo`; `None`
    /// where it cannot be read.
    pub fn of_machine(cores: usize) -> Option<Self> {
        let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
        let (ghz, source) = nominal_ghz(&text)?;
        Some(Self::compute(cores, ghz, source))
    }

    /// A peak given on the command line.
    pub fn given(gflops: f64, cores: usize) -> Self {
        let (simd, f32_lanes) = simd_lanes();
        Peak {
            gflops,
            overridden: true,
            cores,
            simd,
            f32_lanes,
            fma_units: FMA_UNITS,
            ghz: gflops / (cores as f64 * f32_lanes as f64 * FMA_UNITS as f64 * 2.0),
            clock_source: "--peak-gflops",
        }
    }

    /// "332.8 GFLOP/s = 2 cores × 16 f32 lanes (avx512f) × 2 FMA units × 2 flops × 2.60 GHz (...)".
    pub fn describe(&self) -> String {
        if self.overridden {
            return format!("{:.1} GFLOP/s (--peak-gflops)", self.gflops);
        }
        format!(
            "{:.1} GFLOP/s = {} cores × {} f32 lanes ({}) × {} FMA units × 2 flops × {:.2} GHz ({})",
            self.gflops,
            self.cores,
            self.f32_lanes,
            self.simd,
            self.fma_units,
            self.ghz,
            self.clock_source
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::scenario_steps;
    use std::path::Path;

    fn c(v: f64) -> Counted {
        Counted(v)
    }

    /// What `f` counted.
    fn ops<R>(f: impl FnOnce() -> R) -> Ops {
        counting(|| std::hint::black_box(f())).1
    }

    fn only(field: &str, n: f64, o: Ops) {
        let all = [
            ("add", o.add),
            ("mul", o.mul),
            ("fma", o.fma),
            ("div", o.div),
            ("sqrt", o.sqrt),
            ("transcendental", o.transcendental),
            ("compare", o.compare),
            ("other", o.other),
        ];
        for (name, v) in all {
            let want = if name == field { n } else { 0.0 };
            assert_eq!(v, want, "{name} in {o:?}, expected {n} {field}");
        }
    }

    #[test]
    fn each_operation_is_counted_once_in_its_category() {
        let (a, b, d) = (c(1.5), c(-0.25), c(2.0));
        only("add", 1.0, ops(|| a + b));
        only("add", 1.0, ops(|| a - b));
        only("add", 1.0, ops(|| a.abs_sub(b)));
        let mut x = a;
        only(
            "add",
            2.0,
            ops(|| {
                x += b;
                x -= b;
            }),
        );
        only("mul", 1.0, ops(|| a * b));
        only("mul", 1.0, ops(|| x *= b));
        only("fma", 1.0, ops(|| a.mul_add(b, d)));
        only("div", 1.0, ops(|| a / b));
        only("div", 1.0, ops(|| a.recip()));
        only("div", 1.0, ops(|| a % b));
        only("div", 1.0, ops(|| x /= b));
        only("sqrt", 1.0, ops(|| d.sqrt()));
        let calls: [fn(Counted) -> Counted; 14] = [
            Float::sin,
            Float::cos,
            Float::tan,
            Float::exp,
            Float::ln,
            Float::asin,
            Float::atan,
            Float::exp2,
            Float::log2,
            Float::log10,
            Float::cbrt,
            Float::tanh,
            Float::exp_m1,
            Float::ln_1p,
        ];
        for f in calls {
            only("transcendental", 1.0, ops(|| f(c(0.3))));
        }
        only("transcendental", 1.0, ops(|| a.atan2(b)));
        only("transcendental", 1.0, ops(|| a.powf(d)));
        only("transcendental", 1.0, ops(|| a.powi(3)));
        only("transcendental", 1.0, ops(|| a.hypot(b)));
        only("transcendental", 1.0, ops(|| a.sin_cos()));
        only("compare", 1.0, ops(|| a < b));
        only("compare", 1.0, ops(|| a >= b));
        only("compare", 1.0, ops(|| a == b));
        only("compare", 1.0, ops(|| a.partial_cmp(&b)));
        only("compare", 1.0, ops(|| a.max(b)));
        only("compare", 1.0, ops(|| a.min(b)));
        only("compare", 1.0, ops(|| a.abs()));
        only("compare", 1.0, ops(|| a.clamp(b, d)));
        only("compare", 1.0, ops(|| a.is_finite()));
        only("compare", 1.0, ops(|| a.is_nan()));
        only("other", 1.0, ops(|| -a));
        only("other", 1.0, ops(|| a.round()));
        only("other", 1.0, ops(|| a.floor()));
        only("other", 1.0, ops(|| a.signum()));
        only("other", 1.0, ops(|| a.to_degrees()));
        // Constants and conversions: nothing.
        only(
            "add",
            0.0,
            ops(|| {
                let z = Counted::of(2.5);
                (
                    Counted::zero(),
                    Counted::one(),
                    Counted::epsilon(),
                    z.f64(),
                    <Counted as NumCast>::from(3u8),
                    z.to_f32(),
                )
            }),
        );
    }

    #[test]
    fn values_are_f64_bit_for_bit() {
        let xs = [0.3, -1.7, 2.0, 1e-300, 7.25e5, -0.0];
        for &x in &xs {
            for &y in &xs {
                let (a, b) = (c(x), c(y));
                let pairs = [
                    ((a + b).0, x + y),
                    ((a - b).0, x - y),
                    ((a * b).0, x * y),
                    ((a / b).0, x / y),
                    ((a % b).0, x % y),
                    (a.mul_add(b, a).0, x.mul_add(y, x)),
                    (a.atan2(b).0, x.atan2(y)),
                    (a.abs().powf(b).0, x.abs().powf(y)),
                    (a.max(b).0, x.max(y)),
                    (a.min(b).0, x.min(y)),
                    (a.hypot(b).0, x.hypot(y)),
                    (a.abs().sqrt().0, x.abs().sqrt()),
                    (a.sin().0, x.sin()),
                    (a.cos().0, x.cos()),
                    (a.exp().0, x.exp()),
                    (a.abs().ln().0, x.abs().ln()),
                    ((-a).0, -x),
                    (a.round().0, x.round()),
                    (a.to_degrees().0, x.to_degrees()),
                    (
                        ((a * b + a) / (b - a)).sqrt().0,
                        ((x * y + x) / (y - x)).sqrt(),
                    ),
                ];
                for (i, (got, want)) in pairs.into_iter().enumerate() {
                    assert_eq!(got.to_bits(), want.to_bits(), "#{i} at ({x}, {y})");
                }
                assert_eq!(a < b, x < y);
                assert_eq!(a == b, x == y);
                assert_eq!(a.partial_cmp(&b), x.partial_cmp(&y));
            }
        }
        let mut v = c(1.0);
        v += c(0.1);
        v *= c(3.0);
        v /= c(7.0);
        v -= c(0.2);
        assert_eq!(
            v.0.to_bits(),
            (((1.0f64 + 0.1) * 3.0) / 7.0 - 0.2).to_bits()
        );
        assert_eq!(format!("{} {:?}", c(0.1), c(0.1)), "0.1 0.1");
    }

    #[test]
    fn counters_are_per_thread() {
        let ((), mine) = counting(|| {
            std::thread::spawn(|| std::hint::black_box(c(1.0) + c(2.0)))
                .join()
                .unwrap();
        });
        assert_eq!(mine, Ops::default());
    }

    fn reference() -> Study {
        Study::from_file(Path::new("studies/rail-reference.toml")).unwrap()
    }

    #[test]
    fn crash_step_count_is_stable_and_plausible() {
        let study = reference();
        let p = study.nominal::<Crash>();
        let a = crash_step_flops(&p, study.tables::<Crash>());
        let b = crash_step_flops(&p, study.tables::<Crash>());
        assert_eq!(a, b);
        // The steps the run took: it ends at rest, before sim_duration_ms.
        assert!(
            a.steps > 0 && a.steps <= scenario_steps(&p),
            "{} steps",
            a.steps
        );
        let flops = a.step.flops(1.0);
        assert!((1e3..1e5).contains(&flops), "{flops} per step: {a:?}");
        // The integrator is most, not all, of the step.
        let i = a.integrator.flops(1.0);
        assert!(i <= flops && i > 0.5 * flops, "{i} of {flops}");
        // The set-up runs once: more than nothing, less than a few steps'
        // worth of the scenario's total.
        let s = a.setup.flops(1.0);
        assert!(s > 10.0 && s < flops * a.steps as f64 / 10.0, "{s}");
        assert!(a.step.transcendental > 0.0 && a.step.sqrt > 0.0);
        // The mean over sampled scenarios is of the same order.
        let m = study_step_flops(&study, 256, 4).unwrap();
        assert_eq!(m.scenarios, 4);
        let mf = m.step.flops(1.0);
        assert!(mf > 0.5 * flops && mf < 2.0 * flops, "{mf} vs {flops}");
    }

    #[test]
    fn counted_scenario_matches_f64_bit_for_bit() {
        let study = reference();
        let mut u = vec![0.0; study.dims()];
        let points = study.point_set_for(8, study.seed).unwrap();
        let mut params = vec![study.nominal::<Crash>()];
        params.extend((0..3).map(|i| study.scenario_in::<Crash>(&points, i, &mut u)));
        for p in &params {
            let want = crash::simulate::<f64>(&p.cast(), &study.tables::<Crash>().cast());
            let (_, got) = crash_scenario_counted(p, study.tables::<Crash>());
            assert_eq!(got.map(f64::to_bits), want.values().map(f64::to_bits));
        }
    }
    #[test]
    fn clock_from_cpuinfo() {
        let model = "processor\t: 0\nmodel name\t: Intel(R) Xeon(R) Gold 6148 CPU @ 2.40GHz\ncpu MHz\t\t: 3100.000\n";
        assert_eq!(
            nominal_ghz(model),
            Some((2.4, "model name in /proc/cpuinfo"))
        );
        let vm = "model name\t: Intel(R) Xeon(R) Processor\ncpu MHz\t\t: 2600.000\ncpu MHz\t\t: 2600.000\n";
        assert_eq!(nominal_ghz(vm), Some((2.6, "cpu MHz in /proc/cpuinfo")));
        assert_eq!(nominal_ghz("model name\t: ARM\n"), None);
        let p = Peak::compute(2, 2.6, "test");
        let want = 2.0 * p.f32_lanes as f64 * 2.0 * 2.0 * 2.6;
        assert!((p.gflops - want).abs() < 1e-9, "{p:?}");
        let g = Peak::given(p.gflops, 2);
        assert!((g.ghz - 2.6).abs() < 1e-9 && g.overridden);
    }
}
