//! Regression-based measures on random or Latin-hypercube samples.
//!
//! * SRC, standardised regression coefficients: the least-squares
//!   coefficients of the standardised output on the standardised factors,
//!   β_i·sd(x_i)/sd(y). Meaningful when the model is nearly linear (R²
//!   near 1, reported). Interval: the normal-theory OLS interval,
//!   β_i ± t_{n−k−1}·se(β_i).
//! * PRCC, partial rank correlation coefficients: the correlation of the
//!   ranks of x_i and y after removing the linear effect of the other
//!   factors' ranks, from the inverse P of the rank correlation matrix:
//!   PRCC_i = −P_iy / √(P_ii·P_yy). Meaningful for monotone models.
//!   Interval: Fisher's z, tanh(atanh r ± z_α/√(n − 3 − (k − 1))).
//!
//! Rows whose status is not ok or whose output is missing are dropped one
//! by one (the rows are independent) and counted by the reader.

use super::{AnalysisError, Interval, SCALE_LOG2, normal_critical, student_t_quantile};
use crate::num::overflow_scale;

/// One coefficient per factor, with its interval.
#[derive(Clone, Debug, PartialEq)]
pub struct RegressionIndices {
    pub coef: Vec<f64>,
    pub ci: Vec<Interval>,
    /// SRC: the R² of the linear fit (on ranks for PRCC).
    pub r2: f64,
    pub n: usize,
    pub level: f64,
}

/// Inverts a symmetric positive-definite matrix (Gauss–Jordan with partial
/// pivoting); `None` if it is singular to working precision.
fn invert(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut inv: Vec<f64> = (0..n * n)
        .map(|i| f64::from(u8::from(i / n == i % n)))
        .collect();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| m[i * n + c].abs().total_cmp(&m[j * n + c].abs()))?;
        if m[p * n + c].abs() < 1e-12 {
            return None;
        }
        for j in 0..n {
            m.swap(c * n + j, p * n + j);
            inv.swap(c * n + j, p * n + j);
        }
        let d = m[c * n + c];
        for j in 0..n {
            m[c * n + j] /= d;
            inv[c * n + j] /= d;
        }
        for i in 0..n {
            if i != c {
                let f = m[i * n + c];
                if f != 0.0 {
                    for j in 0..n {
                        m[i * n + j] -= f * m[c * n + j];
                        inv[i * n + j] -= f * inv[c * n + j];
                    }
                }
            }
        }
    }
    Some(inv)
}

/// The correlation matrix of the columns of `cols` (each of length n), or
/// the index of a constant column.
fn correlation(cols: &[Vec<f64>]) -> Result<Vec<f64>, usize> {
    let p = cols.len();
    let n = cols[0].len() as f64;
    let z: Vec<Vec<f64>> = cols
        .iter()
        .enumerate()
        .map(|(j, c)| {
            // Correlation ignores scale: a power of two (exact, 1 for
            // ordinary values) keeps Σv and Σ(v − mean)² finite for values
            // like 1e308, whose sum or square overflows.
            let p = overflow_scale(c.iter().fold(0.0, |m: f64, v| m.max(v.abs())), SCALE_LOG2);
            let c: Vec<f64> = c.iter().map(|v| v * p).collect();
            let mean = c.iter().sum::<f64>() / n;
            let ss: f64 = c.iter().map(|v| (v - mean).powi(2)).sum();
            if ss <= 0.0 {
                return Err(j);
            }
            let s = ss.sqrt();
            Ok(c.iter().map(|v| (v - mean) / s).collect())
        })
        .collect::<Result<_, _>>()?;
    let mut r = vec![0.0; p * p];
    for i in 0..p {
        for j in i..p {
            let v: f64 = z[i].iter().zip(&z[j]).map(|(a, b)| a * b).sum();
            r[i * p + j] = v;
            r[j * p + i] = v;
        }
    }
    Ok(r)
}

fn prepare(x: &[Vec<f64>], y: &[f64]) -> Result<(usize, usize), AnalysisError> {
    let k = x.len();
    let n = y.len();
    assert!(x.iter().all(|c| c.len() == n), "columns of unequal length");
    if n < k + 4 {
        return Err(AnalysisError::TooFew {
            have: n,
            need: k + 4,
            unit: "rows (the factors plus 4)",
        });
    }
    Ok((n, k))
}

fn correlation_or_error(cols: &[Vec<f64>], k: usize) -> Result<Vec<f64>, AnalysisError> {
    correlation(cols).map_err(|j| {
        if j == k {
            AnalysisError::ConstantOutput { n: cols[0].len() }
        } else {
            AnalysisError::Invalid(format!("factor {} is constant over the rows used", j + 1))
        }
    })
}

/// Standardised regression coefficients of `y` on the factor columns `x`.
pub fn src(x: &[Vec<f64>], y: &[f64], level: f64) -> Result<RegressionIndices, AnalysisError> {
    let (n, k) = prepare(x, y)?;
    let mut cols = x.to_vec();
    cols.push(y.to_vec());
    let r = correlation_or_error(&cols, k)?;
    let p = k + 1;
    let rxx: Vec<f64> = (0..k * k).map(|i| r[(i / k) * p + i % k]).collect();
    let rxy: Vec<f64> = (0..k).map(|i| r[i * p + k]).collect();
    let inv = invert(&rxx, k).ok_or_else(|| {
        AnalysisError::Invalid("the factors are collinear over the rows used".into())
    })?;
    // β = R_xx⁻¹ r_xy, in standard units.
    let beta: Vec<f64> = (0..k)
        .map(|i| (0..k).map(|j| inv[i * k + j] * rxy[j]).sum())
        .collect();
    let r2: f64 = beta.iter().zip(&rxy).map(|(b, r)| b * r).sum();
    // Residual variance of the standardised model, and the OLS standard
    // errors se(β_i)² = σ² (Z'Z)⁻¹_ii with Z'Z = (n − 1) R_xx.
    let dof = (n - k - 1) as f64;
    let sigma2 = (1.0 - r2).max(0.0) * (n as f64 - 1.0) / dof;
    let t = student_t_quantile(0.5 + 0.5 * level, dof);
    let ci = (0..k)
        .map(|i| {
            let se = (sigma2 * inv[i * k + i] / (n as f64 - 1.0)).sqrt();
            Interval {
                low: beta[i] - t * se,
                high: beta[i] + t * se,
            }
        })
        .collect();
    Ok(RegressionIndices {
        coef: beta,
        ci,
        r2,
        n,
        level,
    })
}

/// Average ranks (1-based; ties share the mean of their ranks).
pub fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut out = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let rank = 0.5 * (i + j) as f64 + 1.0;
        for &o in &order[i..=j] {
            out[o] = rank;
        }
        i = j + 1;
    }
    out
}

/// Partial rank correlation coefficients of `y` with each factor column.
pub fn prcc(x: &[Vec<f64>], y: &[f64], level: f64) -> Result<RegressionIndices, AnalysisError> {
    let (n, k) = prepare(x, y)?;
    let mut cols: Vec<Vec<f64>> = x.iter().map(|c| ranks(c)).collect();
    cols.push(ranks(y));
    let r = correlation_or_error(&cols, k)?;
    let p = k + 1;
    let Some(inv) = invert(&r, p) else {
        return exact_rank_fit(&r, k, n, level);
    };
    let z = normal_critical(level);
    let se = 1.0 / ((n - 3 - (k - 1)) as f64).sqrt();
    let mut coef = Vec::new();
    let mut ci = Vec::new();
    for i in 0..k {
        let rho = (-inv[i * p + k] / (inv[i * p + i] * inv[k * p + k]).sqrt()).clamp(-1.0, 1.0);
        let zr = rho.clamp(-1.0 + 1e-15, 1.0 - 1e-15).atanh();
        coef.push(rho);
        ci.push(Interval {
            low: (zr - z * se).tanh(),
            high: (zr + z * se).tanh(),
        });
    }
    // R² of the rank regression: 1 − 1/P_yy.
    let r2 = 1.0 - 1.0 / inv[k * p + k];
    Ok(RegressionIndices {
        coef,
        ci,
        r2,
        n,
        level,
    })
}

/// PRCC when the rank correlation matrix with the output is singular but
/// the factors' own is not: the output's ranks are then an exact linear
/// function of the factors' (R² = 1 on ranks; e.g. the output a monotone
/// function of one factor alone). With nothing left unexplained, a factor
/// in that fit has partial correlation ±1 (the sign of its coefficient)
/// and one outside it (coefficient 0) has none: NaN, a value that does not
/// exist, which the report shows as "–" and ranking.csv leaves empty.
/// Singular factors' ranks are an error, as before.
fn exact_rank_fit(
    r: &[f64],
    k: usize,
    n: usize,
    level: f64,
) -> Result<RegressionIndices, AnalysisError> {
    let p = k + 1;
    let rxx: Vec<f64> = (0..k * k).map(|e| r[(e / k) * p + e % k]).collect();
    let inv = invert(&rxx, k).ok_or_else(|| {
        AnalysisError::Invalid("the factors' ranks are collinear over the rows used".into())
    })?;
    // The standardised coefficients of the output's ranks on the factors'.
    let beta: Vec<f64> = (0..k)
        .map(|i| (0..k).map(|j| inv[i * k + j] * r[j * p + k]).sum())
        .collect();
    let coef: Vec<f64> = beta
        .iter()
        .map(|&b| if b.abs() < 1e-9 { f64::NAN } else { b.signum() })
        .collect();
    let ci = coef.iter().map(|&c| Interval { low: c, high: c }).collect();
    Ok(RegressionIndices {
        coef,
        ci,
        r2: 1.0,
        n,
        level,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_whose_ranks_are_one_factors_has_prcc_one_for_it_and_none_for_the_others() {
        // y = x0³ (ranks of y = ranks of x0), x1 unrelated: before, the
        // singular rank correlation matrix gave "collinear" and no ranking.
        let x0: Vec<f64> = (0..60).map(|i| f64::from((i * 7) % 60)).collect();
        let x1: Vec<f64> = (0..60).map(|i| f64::from((i * 13) % 17)).collect();
        let y: Vec<f64> = x0.iter().map(|v| -v.powi(3)).collect();
        let p = prcc(&[x0.clone(), x1.clone()], &y, 0.95).unwrap();
        assert_eq!(p.coef[0], -1.0);
        assert!(p.coef[1].is_nan(), "{:?}", p.coef);
        assert_eq!((p.ci[0].low, p.ci[0].high, p.r2), (-1.0, -1.0, 1.0));
        // Factors collinear among themselves are still an error.
        let twice: Vec<f64> = x0.iter().map(|v| 2.0 * v).collect();
        assert!(prcc(&[x0, twice], &y, 0.95).is_err());
    }

    #[test]
    fn ranks_average_ties() {
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), [3.5, 1.0, 3.5, 2.0]);
    }

    #[test]
    fn exact_linear_model_has_unit_r2_and_exact_src() {
        let x1: Vec<f64> = (0..50).map(|i| f64::from(i % 7)).collect();
        let x2: Vec<f64> = (0..50).map(|i| f64::from((i * 3) % 11)).collect();
        let y: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| 2.0 * a - b).collect();
        let s = src(&[x1.clone(), x2.clone()], &y, 0.95).unwrap();
        assert!((s.r2 - 1.0).abs() < 1e-12);
        let sd = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            (v.iter().map(|x| (x - m).powi(2)).sum::<f64>()).sqrt()
        };
        assert!((s.coef[0] - 2.0 * sd(&x1) / sd(&y)).abs() < 1e-12);
        assert!((s.coef[1] + sd(&x2) / sd(&y)).abs() < 1e-12);
        assert!(s.ci[0].half_width() < 1e-6);
        let c = vec![1.0; 50];
        assert!(src(&[x1, c], &y, 0.95).is_err());
    }
}
