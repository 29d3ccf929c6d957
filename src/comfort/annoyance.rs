//! The annoyance rate of Luo et al. (2023) §3.2: the expected
//! fuzzy membership of "annoyed" for people whose perceived vibration
//! magnitude u is lognormally scattered about the weighted RMS a_w.
//!
//! Luo et al. write
//!
//! `A(a_w) = ∫_{u_min}^{∞} f(u | a_w) v(u) du`
//!
//! with the lognormal density `f(u | a_w)` of mean a_w and coefficient of
//! variation δ (σ² = ln(1 + δ²), μ = ln a_w − σ²/2) and the Fechner-law
//! membership `v(u) = a ln u + b`, fixed by v(r1) = 0 at the perceptible
//! limit r1 = 0.315 m/s² and v(r2) = 1 at the tolerance limit r2 = 2.5 m/s².
//!
//! The reading that reproduces its Tables 4 and 5 (docs/ride.md §3): the
//! coefficients as printed, a = 0.48 and b = 0.56 (the exact values from r1
//! and r2 are 0.4827 and 0.5577 and give 0.16 %, 3.31 %, 1.44 %, 3.56 %
//! instead of 0.18 %, 3.48 %, 1.54 %, 3.74 %); the lower limit u_min = r1;
//! δ = 0.3; and the membership clipped at 1 (a fuzzy membership cannot
//! exceed 1; immaterial for the tables, where P(u > r2) < 1e-12).
//!
//! The integral has a closed form: with y = ln u ~ N(μ, σ²) and v linear in
//! y, `∫_{y_l}^{y_u} (a y + b) φ((y−μ)/σ)/σ dy` equals
//! `(a μ + b)[Q(z_l) − Q(z_u)] + a σ [φ(z_l) − φ(z_u)]` with z = (y − μ)/σ,
//! and the part above the clip, where v = 1, adds Q(z_u). No quadrature.

use crate::sampling::dist::normal_sf;

/// The parameters of the annoyance-rate model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Annoyance {
    /// Membership slope a (per unit ln(m/s²)).
    pub a: f64,
    /// Membership intercept b.
    pub b: f64,
    /// Coefficient of variation δ of the perceived magnitude (0.2–0.5 in
    /// the literature Luo et al. cite).
    pub delta: f64,
    /// Lower integration limit u_min, m/s² (the perceptible limit).
    pub lower_limit: f64,
}

/// Luo et al.'s perceptible limit r1, m/s².
pub const PERCEPTIBLE_LIMIT: f64 = 0.315;
/// Luo et al.'s tolerance limit r2, m/s².
pub const TOLERANCE_LIMIT: f64 = 2.5;

impl Annoyance {
    /// Luo et al. as printed: a = 0.48, b = 0.56, δ = 0.3, u_min = 0.315 m/s².
    /// Reproduces its Tables 4 and 5.
    pub const LUO_2023: Annoyance = Annoyance {
        a: 0.48,
        b: 0.56,
        delta: 0.3,
        lower_limit: PERCEPTIBLE_LIMIT,
    };

    /// The model with unrounded coefficients from v(r1) = 0, v(r2) = 1:
    /// a = 1/ln(r2/r1), b = −a ln r1; u_min = r1.
    pub fn from_limits(perceptible: f64, tolerance: f64, delta: f64) -> Self {
        let a = 1.0 / (tolerance / perceptible).ln();
        Annoyance {
            a,
            b: -a * perceptible.ln(),
            delta,
            lower_limit: perceptible,
        }
    }

    /// σ of ln u: σ² = ln(1 + δ²).
    pub fn sigma(&self) -> f64 {
        (self.delta * self.delta).ln_1p().sqrt()
    }

    /// The membership v(u): 0 below u_min, a ln u + b clipped to [0, 1] above.
    pub fn membership(&self, u: f64) -> f64 {
        if u < self.lower_limit {
            0.0
        } else {
            self.a.mul_add(u.ln(), self.b).clamp(0.0, 1.0)
        }
    }

    /// The annoyance rate A(a_w) as a fraction (0.0018 = 0.18 %) for a
    /// weighted RMS `a_w` in m/s². 0 for a_w = 0; NaN for a negative or
    /// non-finite a_w.
    pub fn rate(&self, a_w: f64) -> f64 {
        if !(a_w.is_finite() && a_w >= 0.0) {
            return f64::NAN;
        }
        if a_w == 0.0 {
            return 0.0;
        }
        let sigma = self.sigma();
        let mu = a_w.ln() - 0.5 * sigma * sigma;
        // Where the clipped membership is linear, in y = ln u: from the lower
        // limit (or v's zero, if that is higher) to v's reaching 1.
        let y_lo = self.lower_limit.ln().max(-self.b / self.a);
        let y_hi = ((1.0 - self.b) / self.a).max(y_lo);
        let (z_lo, z_hi) = ((y_lo - mu) / sigma, (y_hi - mu) / sigma);
        let (q_lo, q_hi) = (normal_sf(z_lo), normal_sf(z_hi));
        let linear = self.a.mul_add(mu, self.b) * (q_lo - q_hi)
            + self.a * sigma * (std_normal_pdf(z_lo) - std_normal_pdf(z_hi));
        linear + q_hi
    }
}

fn std_normal_pdf(z: f64) -> f64 {
    // 1/√(2π) e^{−z²/2}; 0 at ±∞.
    const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
    FRAC_1_SQRT_2PI * (-0.5 * z * z).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_coefficients_round_to_the_printed_ones() {
        let m = Annoyance::from_limits(PERCEPTIBLE_LIMIT, TOLERANCE_LIMIT, 0.3);
        assert!((m.a - 0.4827).abs() < 1e-4 && (m.b - 0.5577).abs() < 1e-4);
        assert_eq!((m.a * 100.0).round() / 100.0, 0.48);
        assert_eq!((m.b * 100.0).round() / 100.0, 0.56);
        assert!(m.membership(PERCEPTIBLE_LIMIT).abs() < 1e-15);
        assert!((m.membership(TOLERANCE_LIMIT) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn rate_is_a_probability_increasing_with_a_w() {
        let m = Annoyance::LUO_2023;
        let mut last = 0.0;
        for i in 1..400 {
            let r = m.rate(i as f64 * 0.025);
            assert!((0.0..=1.0).contains(&r) && r >= last, "{i}: {r}");
            last = r;
        }
        assert_eq!(m.rate(0.0), 0.0);
        assert!(m.rate(-1.0).is_nan());
        assert!((m.rate(1e3) - 1.0).abs() < 1e-9);
    }
}
