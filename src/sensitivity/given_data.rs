//! First-order Sobol' indices from given data: the factors of any
//! Monte Carlo run ranked from the run's own scenarios, with no design of
//! its own (issue 15, item 1).
//!
//! S1_i = Var(E[Y | X_i]) / Var(Y), the share of the output's variance that
//! factor i explains alone. From a sample (x, y) it is estimated by
//! conditioning on a partition of each factor's values (Pearson's
//! correlation ratio; Plischke, Borgonovo and Smith 2013, "Global
//! sensitivity measures from given data"):
//!
//! * a choice or true/false factor: one class per value;
//! * a real factor: M classes of equal count on its sorted values,
//!   M = round(∛n) within [2, [`MAX_BINS`]], so that classes grow with n
//!   and the discretisation error (the variation of E[Y | X_i] inside a
//!   class) shrinks with it.
//!
//! With the between-class and within-class sums of squares SS_b and SS_w
//! (SS_t = SS_b + SS_w), the estimate is the bias-corrected ratio
//!
//! S1_i = (SS_b − (M − 1)·SS_w/(n − M)) / SS_t,
//!
//! whose numerator has expectation 0 for a factor without effect (the raw
//! ratio SS_b/SS_t would report (M − 1)/(n − 1) for it). It can therefore
//! be slightly negative for an inert factor; it is not clipped, since
//! clipping would bias the inert factors upwards again. The correction is
//! exact for independent rows; on the quasi-random `sobol` sampler's rows
//! the classes of one factor are more even in the others than chance
//! makes them, so an inert factor reads a little below 0, by up to
//! (M − 1)/(n − M) (−0.002 at 10 000 scenarios, −0.02 at 256).
//!
//! Why this estimator and not PRCC or SRC as the default ranking: it needs
//! nothing of the model (neither linearity as SRC nor monotonicity as PRCC:
//! a friction that helps up to a point and then lets the chair slide is
//! ranked as strongly as a monotone one), it treats choice and boolean
//! factors (securement, brakes) as classes rather than as numbers, and its
//! value is a variance share, the same scale as the Saltelli design's S1.
//! Unlike a Saltelli design it gives no total or interaction indices; a
//! factor whose effect lies only in interactions shows S1 near 0. That is
//! what `sampler = "saltelli"` studies are for.
//!
//! Interval: percentile bootstrap over rows (the classes kept from the
//! whole sample), resample r drawn by [`super::Xoshiro256::for_resample`]
//! so the result does not depend on the threads, recentred on the
//! estimate: a resample repeats rows, which raises every class's apparent
//! between-class variance by about (M − 1)/n, so the raw percentiles sit
//! that far above the estimate (for an inert factor, above 0). The shift
//! is measured as the resamples' mean minus the estimate and taken off
//! both bounds.
//!
//! Written by hand because it is one of the estimators chairsim exists for
//! (no maintained crate provides given-data Sobol' indices).

use rayon::prelude::*;

use super::{AnalysisError, Interval, Xoshiro256, percentile_interval};

/// The most classes of a real factor.
pub const MAX_BINS: usize = 64;
/// The most distinct values a class-per-value factor may have; beyond it
/// the factor is partitioned as a real one.
pub const MAX_CATEGORIES: usize = 256;
/// The fewest rows the estimator accepts.
pub const MIN_ROWS: usize = 16;

/// How a factor's values are classed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FactorKind {
    /// Real-valued: equal-count classes.
    Real,
    /// A choice or true/false factor: one class per value.
    Categorical,
}

/// The first-order indices of every factor, with their intervals.
#[derive(Clone, Debug, PartialEq)]
pub struct GivenDataIndices {
    pub s1: Vec<f64>,
    pub ci: Vec<Interval>,
    /// The classes of each factor.
    pub classes: Vec<usize>,
    pub n: usize,
}

/// The options of [`first_order`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GivenDataOptions {
    pub resamples: usize,
    pub seed: u64,
    pub level: f64,
}

/// The classes of a real factor of `n` rows.
pub fn real_bins(n: usize) -> usize {
    ((n as f64).cbrt().round() as usize).clamp(2, MAX_BINS)
}

/// The class of every row of one factor, and the class count.
fn partition(x: &[f64], kind: FactorKind) -> (Vec<u32>, usize) {
    let n = x.len();
    if kind == FactorKind::Categorical {
        let mut values: Vec<f64> = x.to_vec();
        values.sort_by(f64::total_cmp);
        values.dedup_by(|a, b| a.total_cmp(b).is_eq());
        if values.len() <= MAX_CATEGORIES {
            let class = x
                .iter()
                .map(|v| {
                    values
                        .binary_search_by(|p| p.total_cmp(v))
                        .expect("every value is among the sorted values") as u32
                })
                .collect();
            return (class, values.len());
        }
    }
    let m = real_bins(n);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]).then(a.cmp(&b)));
    let mut class = vec![0u32; n];
    for (p, &i) in order.iter().enumerate() {
        class[i] = (p * m / n) as u32;
    }
    (class, m)
}

/// The bias-corrected S1 from per-class counts and sums of the centred
/// output, and the total count, sum and sum of squares.
fn s1_from_sums(count: &[f64], sum: &[f64], n: f64, total: f64, total_sq: f64) -> f64 {
    let grand = total * total / n;
    let ss_t = total_sq - grand;
    let mut ss_b = -grand;
    let mut classes = 0usize;
    for (&c, &s) in count.iter().zip(sum) {
        if c > 0.0 {
            ss_b += s * s / c;
            classes += 1;
        }
    }
    let m = classes as f64;
    let ss_w = (ss_t - ss_b).max(0.0);
    if n - m <= 0.0 || ss_t <= 0.0 {
        return f64::NAN;
    }
    (ss_b - (m - 1.0) * ss_w / (n - m)) / ss_t
}

/// First-order indices of the factors `x` (one column per factor) on the
/// output `y`, with percentile-bootstrap intervals.
pub fn first_order(
    x: &[Vec<f64>],
    kinds: &[FactorKind],
    y: &[f64],
    opts: &GivenDataOptions,
) -> Result<GivenDataIndices, AnalysisError> {
    let n = y.len();
    let k = x.len();
    if kinds.len() != k || x.iter().any(|c| c.len() != n) {
        return Err(AnalysisError::Invalid(
            "every factor needs one value per row and one kind".into(),
        ));
    }
    if n < MIN_ROWS {
        return Err(AnalysisError::TooFew {
            have: n,
            need: MIN_ROWS,
            unit: "rows",
        });
    }
    if y.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::Invalid(
            "the output has a value that is not finite".into(),
        ));
    }
    // Centred on the mean (and scaled by the largest deviation) so that
    // the sums of squares do not cancel for outputs far from 0.
    let mean = y.iter().sum::<f64>() / n as f64;
    let scale = y.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
    if scale == 0.0 {
        return Err(AnalysisError::ConstantOutput { n });
    }
    let yc: Vec<f64> = y.iter().map(|v| (v - mean) / scale).collect();
    let parts: Vec<(Vec<u32>, usize)> = x
        .par_iter()
        .zip(kinds)
        .map(|(c, &kind)| partition(c, kind))
        .collect();
    let classes: Vec<usize> = parts.iter().map(|p| p.1).collect();
    let offsets: Vec<usize> = classes
        .iter()
        .scan(0, |acc, &m| {
            let o = *acc;
            *acc += m;
            Some(o)
        })
        .collect();
    let width: usize = classes.iter().sum();
    // Row-major classes, offset per factor, so one row's classes are
    // adjacent in memory for the bootstrap's random access.
    let mut row_class = vec![0u32; n * k];
    for (f, (class, _)) in parts.iter().enumerate() {
        for (r, &c) in class.iter().enumerate() {
            row_class[r * k + f] = c + offsets[f] as u32;
        }
    }
    // One estimate from the rows' weights (how often each row is in the
    // sample: all 1 for the estimate itself, a resample's multiplicities
    // for the bootstrap), in row order: a pass over memory in order
    // rather than a random access per draw, the rows a resample leaves
    // out (about 37 %) skipped.
    // `times`: each row's draw count (None: every row once).
    let estimate = |times: Option<&[u32]>| -> Vec<f64> {
        let mut count = vec![0.0; width];
        let mut sum = vec![0.0; width];
        let (mut total, mut total_sq) = (0.0, 0.0);
        // (With no factor there is nothing to estimate: no rows are visited.)
        for (r, (&v, row)) in yc.iter().zip(row_class.chunks_exact(k.max(1))).enumerate() {
            let w = times.map_or(1, |t| t[r]);
            if w == 0 {
                continue;
            }
            let w = f64::from(w);
            let wv = w * v;
            total += wv;
            total_sq += wv * v;
            for &c in row {
                count[c as usize] += w;
                sum[c as usize] += wv;
            }
        }
        (0..k)
            .map(|f| {
                let span = offsets[f]..offsets[f] + classes[f];
                s1_from_sums(&count[span.clone()], &sum[span], n as f64, total, total_sq)
            })
            .collect()
    };
    let s1 = estimate(None);
    let boot: Vec<Vec<f64>> = (0..opts.resamples)
        .into_par_iter()
        .map_init(
            || vec![0u32; n],
            |times, r| {
                // Resample r: n rows drawn with replacement.
                times.fill(0);
                let mut rng = Xoshiro256::for_resample(opts.seed, r as u64);
                for _ in 0..n {
                    times[rng.below(n)] += 1;
                }
                estimate(Some(times))
            },
        )
        .collect();
    let ci = (0..k)
        .map(|f| {
            let mut v: Vec<f64> = boot
                .iter()
                .map(|b| b[f])
                .filter(|v| v.is_finite())
                .collect();
            if v.is_empty() || !s1[f].is_finite() {
                return Interval {
                    low: f64::NAN,
                    high: f64::NAN,
                };
            }
            let shift = v.iter().sum::<f64>() / v.len() as f64 - s1[f];
            let i = percentile_interval(&mut v, opts.level);
            Interval {
                low: i.low - shift,
                high: i.high - shift,
            }
        })
        .collect();
    Ok(GivenDataIndices { s1, ci, classes, n })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::rng::Philox;
    use crate::sensitivity::testfn::{ishigami, ishigami_indices};

    const OPTS: GivenDataOptions = GivenDataOptions {
        resamples: 300,
        seed: 7,
        level: 0.95,
    };

    /// `n` rows of `k` uniform [0, 1) factors from Philox.
    fn uniform(n: usize, k: usize, seed: u64) -> Vec<Vec<f64>> {
        let p = Philox::new(seed);
        (0..k)
            .map(|f| {
                (0..n)
                    .map(|i| f64::from(p.block(i as u32, f as u32, 0, 0)[0]) / 4294967296.0)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn ishigami_first_order_indices_are_recovered_within_their_intervals() {
        let n = 1 << 14;
        let u = uniform(n, 3, 1);
        let x: Vec<Vec<f64>> = u
            .iter()
            .map(|c| {
                c.iter()
                    .map(|v| (2.0 * v - 1.0) * std::f64::consts::PI)
                    .collect()
            })
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|i| ishigami(&[x[0][i], x[1][i], x[2][i]], 7.0, 0.1))
            .collect();
        let exact = ishigami_indices(7.0, 0.1).s1;
        let r = first_order(&x, &[FactorKind::Real; 3], &y, &OPTS).unwrap();
        for (f, &exact) in exact.iter().enumerate() {
            assert!(
                (r.s1[f] - exact).abs() < 0.02,
                "S1[{f}] = {} against {exact}",
                r.s1[f]
            );
            assert!(
                r.ci[f].contains(exact),
                "S1[{f}]'s interval {:?} misses {exact}",
                r.ci[f]
            );
        }
        assert_eq!(r.classes, vec![25; 3]);
    }

    #[test]
    fn a_linear_model_gives_the_squared_coefficient_shares() {
        // y = 3 x0 + 2 x1 + x2 on uniform factors: S1_i = a_i² / Σ a².
        let n = 1 << 13;
        let x = uniform(n, 3, 2);
        let a = [3.0, 2.0, 1.0];
        let y: Vec<f64> = (0..n)
            .map(|i| (0..3).map(|f| a[f] * x[f][i]).sum())
            .collect();
        let r = first_order(&x, &[FactorKind::Real; 3], &y, &OPTS).unwrap();
        for (f, &a) in a.iter().enumerate() {
            let exact = a * a / 14.0;
            assert!(r.ci[f].contains(exact), "{f}: {:?} misses {exact}", r.ci[f]);
            assert!((r.s1[f] - exact).abs() < 0.01, "{f}: {}", r.s1[f]);
        }
    }

    #[test]
    fn a_choice_factor_explains_its_share_and_an_inert_one_none() {
        // y = c[class] + noise: S1 = Var(c) / (Var(c) + σ²), with the
        // classes equally likely; the second factor does nothing.
        let n = 6000;
        let u = uniform(n, 3, 3);
        let c = [0.0, 1.0, 3.0];
        let class: Vec<f64> = u[0].iter().map(|v| (v * 3.0).floor()).collect();
        let noise = |v: f64| (v - 0.5) * 12f64.sqrt(); // variance 1
        let y: Vec<f64> = (0..n)
            .map(|i| c[class[i] as usize] + noise(u[2][i]))
            .collect();
        let mean_c = c.iter().sum::<f64>() / 3.0;
        let var_c = c.iter().map(|v| (v - mean_c).powi(2)).sum::<f64>() / 3.0;
        let exact = var_c / (var_c + 1.0);
        let r = first_order(
            &[class, u[1].clone()],
            &[FactorKind::Categorical, FactorKind::Real],
            &y,
            &OPTS,
        )
        .unwrap();
        assert_eq!(r.classes, vec![3, real_bins(n)]);
        // The estimate's standard deviation here is about 0.005 (over
        // independent samples); coverage of the intervals is the next
        // test's.
        assert!(
            (r.s1[0] - exact).abs() < 0.02,
            "{} against {exact}",
            r.s1[0]
        );
        assert!(r.ci[0].contains(r.s1[0]) && r.ci[0].high - r.ci[0].low < 0.05);
        assert!(r.s1[1].abs() < 0.005, "inert factor: {}", r.s1[1]);
        assert!(
            r.ci[1].high - r.ci[1].low < 0.01,
            "inert factor: {:?}",
            r.ci[1]
        );
    }

    #[test]
    fn the_bias_correction_centres_an_inert_factor_on_zero() {
        // Pure noise: the raw ratio SS_b/SS_t averages (M − 1)/(n − 1),
        // 0.0048 here; the corrected one averages 0 (within 3 standard
        // errors over 40 independent samples).
        let n = 2000;
        let m = real_bins(n);
        let estimates: Vec<f64> = (0..40)
            .map(|s| {
                let u = uniform(n, 2, 100 + s);
                let opts = GivenDataOptions {
                    resamples: 0,
                    ..OPTS
                };
                first_order(&u[..1], &[FactorKind::Real], &u[1], &opts)
                    .unwrap()
                    .s1[0]
            })
            .collect();
        let mean = estimates.iter().sum::<f64>() / 40.0;
        let sd = (estimates.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / 39.0).sqrt();
        let raw_bias = (m - 1) as f64 / (n - 1) as f64;
        assert!(mean.abs() < 3.0 * sd / 40f64.sqrt(), "mean {mean}, sd {sd}");
        assert!(
            mean.abs() < 0.25 * raw_bias,
            "mean {mean} against the raw bias {raw_bias}"
        );
    }

    #[test]
    fn the_intervals_cover_the_true_index_at_about_their_level() {
        // 40 independent samples of y = 2 x0 + noise (S1 = 0.8) with an
        // inert x1: a 95 % interval misses in about 2 of 40; 7 misses
        // would happen by chance with probability below 0.005.
        let n = 1000;
        let mut covered = [0; 2];
        for s in 0..40 {
            let u = uniform(n, 3, 200 + s);
            // Var(2 x0) = 1/3; noise of variance 1/12: S1 = 0.8.
            let y: Vec<f64> = (0..n).map(|i| 2.0 * u[0][i] + u[2][i]).collect();
            let opts = GivenDataOptions {
                resamples: 200,
                seed: s,
                level: 0.95,
            };
            let r = first_order(&u[..2], &[FactorKind::Real; 2], &y, &opts).unwrap();
            covered[0] += usize::from(r.ci[0].contains(0.8));
            covered[1] += usize::from(r.ci[1].contains(0.0));
        }
        assert!(
            covered[0] >= 34 && covered[1] >= 34,
            "covered {covered:?} of 40"
        );
    }

    #[test]
    fn a_non_monotone_effect_is_ranked_which_rank_correlation_misses() {
        // y = (x0 − ½)² + 0.1 x1: x0's rank correlation with y is 0, its S1
        // is most of the variance.
        let n = 4096;
        let x = uniform(n, 2, 5);
        let y: Vec<f64> = (0..n)
            .map(|i| (x[0][i] - 0.5).powi(2) + 0.1 * x[1][i])
            .collect();
        let r = first_order(&x, &[FactorKind::Real; 2], &y, &OPTS).unwrap();
        assert!(r.s1[0] > 0.5 && r.s1[0] > 3.0 * r.s1[1], "{:?}", r.s1);
        let prcc = crate::sensitivity::regression::prcc(&x, &y, 0.95).unwrap();
        assert!(prcc.coef[0].abs() < 0.1, "PRCC of x0: {}", prcc.coef[0]);
    }

    #[test]
    fn bad_data_is_an_analysis_error_not_a_panic() {
        let x = uniform(100, 1, 9);
        let opts = OPTS;
        assert!(matches!(
            first_order(&x, &[FactorKind::Real], &[2.5; 100], &opts),
            Err(AnalysisError::ConstantOutput { n: 100 })
        ));
        assert!(matches!(
            first_order(&[x[0][..8].to_vec()], &[FactorKind::Real], &[1.0; 8], &opts),
            Err(AnalysisError::TooFew { have: 8, .. })
        ));
        let mut y = x[0].clone();
        y[3] = f64::NAN;
        assert!(first_order(&x, &[FactorKind::Real], &y, &opts).is_err());
        assert!(first_order(&x, &[], &x[0], &opts).is_err());
        // Results do not depend on the thread count: same seed, same bits.
        let a = first_order(&x, &[FactorKind::Real], &x[0], &opts).unwrap();
        let b = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| first_order(&x, &[FactorKind::Real], &x[0], &opts).unwrap());
        assert_eq!(a, b);
    }
}
