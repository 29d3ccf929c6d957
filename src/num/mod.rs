//! Numbers: the [`real::Real`] trait (f32, f64 and eight-lane SIMD
//! [`real::Lanes`]) the models are generic over, the 2-D vector. No
//! model code: a model uses these, never the other way round.

pub mod real;
pub mod trig;
pub mod vec2;

/// A power of two `p` that brings `max_abs` into [1, 2) when `max_abs`
/// lies outside [2^−`limit_log2`, 2^`limit_log2`], else 1 (also for 0 and
/// non-finite `max_abs`). Scaling by it is exact, so squares and sums of
/// the scaled values cannot overflow (1e308² does), and values that never
/// needed it keep every bit of their results.
pub fn overflow_scale(max_abs: f64, limit_log2: i32) -> f64 {
    if !(max_abs.is_finite() && max_abs > 0.0) {
        return 1.0;
    }
    // The binary exponent; a subnormal counts as the smallest normal one.
    let e = (((max_abs.to_bits() >> 52) & 0x7ff) as i32 - 1023).max(-1022);
    if e.abs() <= limit_log2 {
        return 1.0;
    }
    // 2^k for |k| ≤ 1020 is a normal f64 built from its exponent bits.
    let k = (-e).clamp(-1020, 1020);
    f64::from_bits(((k + 1023) as u64) << 52)
}

#[cfg(test)]
mod tests {
    use super::overflow_scale;

    #[test]
    fn overflow_scale_is_a_power_of_two_only_where_needed() {
        assert_eq!(overflow_scale(1e9, 256), 1.0);
        assert_eq!(overflow_scale(0.0, 256), 1.0);
        assert_eq!(overflow_scale(f64::INFINITY, 256), 1.0);
        for x in [1e308, f64::MAX, 1e-300, f64::from_bits(1), 3e80] {
            let p = overflow_scale(x, 64);
            assert_eq!(p.to_bits() & ((1 << 52) - 1), 0, "{p} is a power of two");
            let y = x * p;
            assert!(y.is_finite() && y > 0.0 && (y * y).is_finite(), "{x}: {y}");
            if x >= f64::MIN_POSITIVE {
                assert!((1.0..16.0).contains(&y), "{x}: {y}");
            }
        }
    }
}
