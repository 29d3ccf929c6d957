//! Global sensitivity analysis: which factors drive an output, with honest
//! confidence intervals.
//!
//! * [`crate::sampling::space`] (a module of its own, which study files share): the
//!   factors (a `[vary]` table) and their groups.
//! * [`design`]: the Saltelli design (blocks A, B, AB_g, optional BA_g on
//!   one 2k-dimensional scrambled Sobol' sequence) and Morris trajectories;
//!   random and Latin-hypercube samples for the regression methods come from
//!   [`crate::sampling`].
//! * [`sobol`]: first-order (Saltelli 2010), total (Jansen 1999) and
//!   second-order (Saltelli 2002) indices; intervals by bootstrap or by
//!   independent randomised replicates; the `--target-ci` stopping rule.
//! * [`morris`]: elementary effects μ, μ*, σ with bootstrap intervals.
//! * [`given_data`]: first-order indices from any run's own scenarios (the
//!   default ranking of a Monte Carlo report).
//! * [`regression`]: SRC and PRCC with intervals.
//! * [`samples`]: the sample-file layouts (SALib's row order), written and
//!   read back with any model's outputs appended.
//! * [`salib`]: SALib's problem definitions, headerless sample files and
//!   result files.
//! * [`testfn`]: Ishigami and the Sobol' G-function with their analytic
//!   indices (validation and benchmarks).
//!
//! Scenarios whose status is not `ok` (or whose analysed output is missing)
//! are never turned into NaN indices: each method drops the smallest unit
//! its estimator needs whole (a Saltelli base-row group, a Morris
//! trajectory, a regression row), counts it, and reports the count.

pub mod design;
pub mod given_data;
pub mod morris;
pub mod regression;
pub mod salib;
pub mod samples;
pub mod sobol;
pub mod testfn;

pub use design::{Block, MorrisDesign, SaltelliDesign};
pub use morris::{MorrisIndices, MorrisOutputs};
pub use regression::RegressionIndices;
pub use sobol::{CiChoice, CiMethod, SaltelliOutputs, SobolIndices};

/// Why an analysis has no answer (the data, not the code, is at fault).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error(
        "the output is constant over the {n} rows used: its variance is 0 and the indices are undefined"
    )]
    ConstantOutput { n: usize },
    #[error("{have} usable {unit} after exclusions; the analysis needs at least {need}")]
    TooFew {
        have: usize,
        need: usize,
        unit: &'static str,
    },
    #[error("{0}")]
    Invalid(String),
}

/// A confidence interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub low: f64,
    pub high: f64,
}

impl Interval {
    /// Half the width: the `± W` of the `--target-ci` rule.
    pub fn half_width(&self) -> f64 {
        0.5 * (self.high - self.low)
    }

    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }
}

/// Philox streams (counter word 3) of this module, far above the sampler's
/// [`crate::sampling::rng::stream`] numbers so that no two uses share a block.
pub mod stream {
    /// Morris: the base level of each factor (counter `[t, 0, d, ·]`).
    pub const MORRIS_LEVEL: u32 = 0x5341_0001;
    /// Morris: the direction of each factor's move.
    pub const MORRIS_DIRECTION: u32 = 0x5341_0002;
    /// Morris: the sort keys of the group order.
    pub const MORRIS_ORDER: u32 = 0x5341_0003;
    /// Bootstrap: the seed of resample `r`'s index generator (counter
    /// `[r lo, r hi, word, ·]`).
    pub const BOOTSTRAP: u32 = 0x5341_0010;
}

/// xoshiro256++ (Blackman and Vigna 2018), seeded from Philox: the bootstrap
/// draws N indices per resample, and one Philox block per index would cost
/// more than the estimator sums themselves. Every resample's generator is a
/// pure function of (seed, resample), so results do not depend on threads.
pub(crate) struct Xoshiro256 {
    s: [u64; 4],
}

impl Xoshiro256 {
    /// The generator of resample `r` under `seed`.
    pub(crate) fn for_resample(seed: u64, r: u64) -> Self {
        let philox = crate::sampling::rng::Philox::new(seed);
        let a = philox.block(r as u32, (r >> 32) as u32, 0, stream::BOOTSTRAP);
        let b = philox.block(r as u32, (r >> 32) as u32, 1, stream::BOOTSTRAP);
        let w = |x: [u32; 4], i: usize| (x[i] as u64) << 32 | x[i + 1] as u64;
        let mut s = [w(a, 0), w(a, 2), w(b, 0), w(b, 2)];
        if s == [0; 4] {
            s[0] = 1; // the one state xoshiro cannot leave
        }
        Xoshiro256 { s }
    }

    #[inline(always)]
    pub(crate) fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let out = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }

    /// An index in `0..n` by Lemire's multiply-shift: the bias is below
    /// n / 2^64, far under anything a bootstrap can see.
    #[inline(always)]
    pub(crate) fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

/// The `p` quantile of sorted data by linear interpolation (R's type 7).
pub(crate) fn sorted_quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The percentile interval of bootstrap replicates at `level` (e.g. 0.95).
pub(crate) fn percentile_interval(values: &mut [f64], level: f64) -> Interval {
    values.sort_by(f64::total_cmp);
    let a = 0.5 * (1.0 - level);
    Interval {
        low: sorted_quantile(values, a),
        high: sorted_quantile(values, 1.0 - a),
    }
}

/// Mean and sample standard deviation (n − 1).
/// Magnitudes beyond 2^±SCALE_LOG2 are rescaled by a power of two before
/// sums of squares ([`crate::num::overflow_scale`]); below it every value
/// is used as read, so ordinary data keeps its results bit for bit.
pub(crate) const SCALE_LOG2: i32 = 256;

pub(crate) fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let ss: f64 = xs.iter().map(|x| (x - mean).powi(2)).sum();
    (
        mean,
        if xs.len() > 1 {
            (ss / (n - 1.0)).sqrt()
        } else {
            0.0
        },
    )
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9; relative error ~1e-15).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection keeps the series in its accurate range.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularised incomplete beta I_x(a, b) (continued fraction by
/// Lentz's method, Numerical Recipes §6.4).
fn incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    // The fraction converges fast for x < (a + 1) / (a + b + 2); use the
    // symmetry I_x(a, b) = 1 − I_{1−x}(b, a) otherwise.
    if x > (a + 1.0) / (a + b + 2.0) {
        return 1.0 - incomplete_beta(1.0 - x, b, a);
    }
    let tiny = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - (a + b) * x / (a + 1.0);
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut f = d;
    for m in 1..300 {
        let m = m as f64;
        let num = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        for (num, last) in [
            (num, false),
            (
                -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
                true,
            ),
        ] {
            d = 1.0 + num * d;
            if d.abs() < tiny {
                d = tiny;
            }
            c = 1.0 + num / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = c * d;
            f *= delta;
            if last && (delta - 1.0).abs() < 1e-15 {
                return front * f / a;
            }
        }
    }
    front * f / a
}

/// The CDF of Student's t with `df` degrees of freedom.
pub fn student_t_cdf(t: f64, df: f64) -> f64 {
    let tail = 0.5 * incomplete_beta(df / (df + t * t), 0.5 * df, 0.5);
    if t >= 0.0 { 1.0 - tail } else { tail }
}

/// The `p` quantile of Student's t with `df` degrees of freedom (bisection
/// on the CDF: slow, exact to ~1e-12, called a handful of times).
pub fn student_t_quantile(p: f64, df: f64) -> f64 {
    if p == 0.5 {
        return 0.0;
    }
    if p < 0.5 {
        return -student_t_quantile(1.0 - p, df);
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while student_t_cdf(hi, df) < p {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if student_t_cdf(mid, df) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-13 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The two-sided normal critical value of `level` (1.96 at 0.95).
pub fn normal_critical(level: f64) -> f64 {
    crate::sampling::dist::normal_quantile(0.5 + 0.5 * level)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn student_t_matches_tables() {
        // Two-sided 95 % critical values.
        for (df, want) in [
            (1.0, 12.706_204_736),
            (2.0, 4.302_652_730),
            (4.0, 2.776_445_105),
            (9.0, 2.262_157_163),
            (19.0, 2.093_024_054),
            (100.0, 1.983_971_519),
        ] {
            let t = student_t_quantile(0.975, df);
            assert!((t - want).abs() < 1e-8, "df {df}: {t} vs {want}");
        }
        assert!((student_t_cdf(0.0, 3.0) - 0.5).abs() < 1e-15);
        assert!((normal_critical(0.95) - crate::stats::Z95).abs() < 1e-12);
    }

    #[test]
    fn percentile_interval_interpolates() {
        let mut v: Vec<f64> = (0..=100).rev().map(f64::from).collect();
        let i = percentile_interval(&mut v, 0.9);
        assert!((i.low - 5.0).abs() < 1e-12 && (i.high - 95.0).abs() < 1e-12);
        assert!((i.half_width() - 45.0).abs() < 1e-12);
        assert!(i.contains(5.0) && !i.contains(95.5));
    }

    #[test]
    fn resample_generators_are_reproducible_and_distinct() {
        let mut a = Xoshiro256::for_resample(7, 3);
        let mut b = Xoshiro256::for_resample(7, 3);
        let mut c = Xoshiro256::for_resample(7, 4);
        let xa: Vec<u64> = (0..8).map(|_| a.next_u64()).collect();
        let xb: Vec<u64> = (0..8).map(|_| b.next_u64()).collect();
        let xc: Vec<u64> = (0..8).map(|_| c.next_u64()).collect();
        assert_eq!(xa, xb);
        assert_ne!(xa, xc);
        let mut counts = [0u32; 10];
        for _ in 0..100_000 {
            counts[a.below(10)] += 1;
        }
        assert!(
            counts.iter().all(|&c| (9_500..10_500).contains(&c)),
            "{counts:?}"
        );
    }
}
