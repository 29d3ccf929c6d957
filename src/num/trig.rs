//! The f32 sine and cosine of the CPU engine's step: a branch-free
//! polynomial, so that the batch step's loop over its lanes compiles to
//! vector instructions instead of one libm `sincosf` call per lane.
//!
//! Written here rather than taken from a crate because the engine needs one
//! function that is both the scalar step's sine and each lane of the batch
//! step's, bit for bit (the batch tests hold every lane to its scalar
//! scenario); a SIMD library's vector sine is a second implementation with
//! its own roundings. This one is plain scalar arithmetic, no fused
//! multiply–add, which LLVM vectorises across the lanes of a
//! [`Lanes`](super::real::Lanes) loop and leaves scalar elsewhere: the same
//! IEEE operations either way.
//!
//! The method is Cephes' `sinf`/`cosf` (Moshier): the argument reduced by
//! the nearest multiple of π/2 in three parts (Cody–Waite), minimax
//! polynomials for sine and cosine on [−π/4, π/4], and the quadrant picking
//! and signing the two. Arguments beyond [`COS_SIN_F32_LIMIT`] (and NaN and
//! infinities) go to libm instead, where the three-part reduction would
//! lose digits.

/// The largest |x| the polynomial takes: the multiple of π/2 then fits in
/// 13 bits, so its products with the first two parts of π/2 (8 and 11
/// significant bits) are exact.
pub const COS_SIN_F32_LIMIT: f32 = 8192.0;

/// π/2 in three parts: `PIO2_1 + PIO2_2` carries 19 bits exactly,
/// `PIO2_3` the rest (Cephes' DP1..DP3 for π/4, doubled).
const PIO2_1: f32 = 1.570_312_5;
const PIO2_2: f32 = 4.837_513e-4; // 0x39fd_a000: 11 significant bits
const PIO2_3: f32 = 7.549_79e-8; // 0x33a2_2169

/// 1.5 · 2^23: added to |k| < 2^22 it rounds k to the nearest integer
/// (ties to even) in the low bits of the sum's mantissa.
const ROUNDING_MAGIC: f32 = 12_582_912.0;

/// Whether [`cos_sin_f32_poly`] is valid for `x` (false for NaN and ±∞).
#[inline(always)]
pub fn cos_sin_f32_in_range(x: f32) -> bool {
    x.abs() <= COS_SIN_F32_LIMIT
}

/// (cos x, sin x) for |x| ≤ [`COS_SIN_F32_LIMIT`], within 2 ulp of the
/// exact values (the unit test sweeps the range against f64). Branch-free,
/// so a loop over lanes of it vectorises; outside the range its result is
/// meaningless and the step's `Lane::cos_sin` takes libm's.
#[inline(always)]
pub fn cos_sin_f32_poly(x: f32) -> (f32, f32) {
    let k = x * std::f32::consts::FRAC_2_PI;
    let biased = k + ROUNDING_MAGIC;
    let quadrant = biased.to_bits();
    let n = biased - ROUNDING_MAGIC;
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let z = r * r;
    let sin_r = r + r * z * ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1);
    let cos_r =
        1.0 - 0.5 * z + z * z * ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2);
    // Quadrant n mod 4 = 0, 1, 2, 3: (cos, sin) = (C, S), (−S, C), (−C, −S), (S, −C).
    let odd = quadrant & 1 != 0;
    let (c, s) = if odd { (sin_r, cos_r) } else { (cos_r, sin_r) };
    let sin_sign = (quadrant & 2) << 30;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 30;
    (
        f32::from_bits(c.to_bits() ^ cos_sign),
        f32::from_bits(s.to_bits() ^ sin_sign),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::num::real::Lane;

    /// The step's f32 (cos, sin): the polynomial where valid, else libm.
    fn cos_sin_f32(x: f32) -> (f32, f32) {
        Lane::cos_sin(x)
    }

    /// The f32 spacing at |v| (at the smallest normal for smaller |v|).
    fn ulp(v: f64) -> f64 {
        2f64.powi(v.abs().max(f64::from(f32::MIN_POSITIVE)).log2().floor() as i32 - 23)
    }

    /// The worst error of the polynomial over `xs`, as a multiple of
    /// `allowed(x, exact)`: (ratio, x).
    fn worst_error(xs: impl Iterator<Item = f32>, allowed: impl Fn(f64, f64) -> f64) -> (f64, f32) {
        let mut worst = (0.0, 0.0);
        for x in xs {
            let (c, s) = cos_sin_f32_poly(x);
            let xd = f64::from(x);
            for (got, exact) in [(c, xd.cos()), (s, xd.sin())] {
                let ratio = (f64::from(got) - exact).abs() / allowed(xd, exact);
                if ratio > worst.0 {
                    worst = (ratio, x);
                }
            }
        }
        worst
    }

    /// Every 97th f32 from −b to b.
    fn floats_to(b: f32) -> impl Iterator<Item = f32> {
        let top = b.to_bits();
        (0..=top / 97)
            .map(|i| f32::from_bits(i * 97))
            .flat_map(|x| [x, -x])
    }

    #[test]
    fn the_polynomial_is_within_two_ulp_for_a_turn_either_way() {
        // The model's body angles: within a turn of upright.
        let worst = worst_error(floats_to(std::f32::consts::TAU), |_, exact| ulp(exact));
        assert!(worst.0 <= 2.0, "{} ulp at x = {}", worst.0, worst.1);
    }

    #[test]
    fn the_polynomial_is_within_two_ulp_plus_its_reduction_error_to_the_limit() {
        // Far out the reduction's error dominates near a zero: the product
        // of the multiple n ≈ 0.64|x| with PIO2_3 rounded to f32
        // (≤ |x|·2.9e−15) and π/2's residual after its three parts
        // (1.8e−15 per multiple), under |x|·2^−47 together; still far below
        // the argument's own f32 spacing, |x|·2^−24.
        let xs = floats_to(COS_SIN_F32_LIMIT).filter(|x| x.abs() > 6.0);
        let worst = worst_error(xs, |x, exact| 2.0 * ulp(exact) + x.abs() * 2f64.powi(-47));
        assert!(
            worst.0 <= 1.0,
            "{} of the allowed error at x = {}",
            worst.0,
            worst.1
        );
    }

    #[test]
    fn pi_over_two_is_split_into_exact_parts() {
        assert_eq!(PIO2_1.to_bits(), 0x3fc9_0000);
        assert_eq!(PIO2_2.to_bits(), 0x39fd_a000);
        assert_eq!(PIO2_3.to_bits(), 0x33a2_2169);
        let sum = f64::from(PIO2_1) + f64::from(PIO2_2) + f64::from(PIO2_3);
        assert!((sum - std::f64::consts::FRAC_PI_2).abs() < 2e-15);
    }

    #[test]
    fn quadrants_and_signs_follow_the_circle() {
        use std::f32::consts::{FRAC_PI_2, PI};
        let (c, s) = cos_sin_f32(0.0);
        assert_eq!((c, s), (1.0, 0.0));
        for (x, want_c, want_s) in [
            (FRAC_PI_2, 0.0, 1.0),
            (PI, -1.0, 0.0),
            (-FRAC_PI_2, 0.0, -1.0),
            (3.0 * FRAC_PI_2, 0.0, -1.0),
        ] {
            let (c, s) = cos_sin_f32(x);
            assert!(
                (c - want_c).abs() < 1e-6 && (s - want_s).abs() < 1e-6,
                "{x}: {c} {s}"
            );
        }
        // Odd sine, even cosine, exactly.
        for x in [0.3f32, 1.9, 2.7, 4.4, 100.25, 8000.0] {
            let (c, s) = cos_sin_f32(x);
            let (cn, sn) = cos_sin_f32(-x);
            assert_eq!(
                (c.to_bits(), (-s).to_bits()),
                (cn.to_bits(), sn.to_bits()),
                "{x}"
            );
        }
    }

    #[test]
    fn outside_the_range_libm_answers() {
        for x in [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            8192.5,
            -1e6,
            3e38,
        ] {
            let (c, s) = cos_sin_f32(x);
            assert_eq!(c.to_bits(), x.cos().to_bits(), "{x}");
            assert_eq!(s.to_bits(), x.sin().to_bits(), "{x}");
        }
    }

    #[test]
    fn each_lane_of_a_batch_is_the_scalar_step_s_cos_sin() {
        use crate::num::real::Lanes;
        // Lanes in and out of the polynomial's range, so the batch takes
        // both its vector loop and its libm lanes.
        let rows: [[f32; 8]; 3] = [
            [0.0, -0.0, 0.7, -2.9, 6.3, 100.1, -8191.9, 8192.0],
            [0.1, f32::NAN, 1.5, 8192.001, -1e7, f32::INFINITY, 3.0, -0.4],
            [f32::NEG_INFINITY, 2.0, -1.0, 1e30, 0.25, 4.0, -7.0, 9e3],
        ];
        for row in rows {
            let (c, s) = Lanes(row).cos_sin();
            for (i, x) in row.into_iter().enumerate() {
                let (cx, sx) = Lane::cos_sin(x);
                assert_eq!(c.0[i].to_bits(), cx.to_bits(), "cos {x}");
                assert_eq!(s.0[i].to_bits(), sx.to_bits(), "sin {x}");
            }
        }
        // f64, the reference, keeps libm in every lane.
        let xs = [0.3f64, -4.0, 1e6, f64::NAN];
        let (c, s) = Lanes(xs).cos_sin();
        for (i, x) in xs.into_iter().enumerate() {
            assert_eq!(c.0[i].to_bits(), x.cos().to_bits());
            assert_eq!(s.0[i].to_bits(), x.sin().to_bits());
        }
    }
}
