//! Numbers as scenarios.csv writes them: the text of Rust's `Display` (the
//! shortest digits that read back exactly, positional, never an exponent),
//! produced faster.
//!
//! Formatting was the largest single cost of a CSV run (two-fifths of
//! `run --format csv` at two steps per scenario): `std::fmt` finds the
//! shortest digits with Grisu and then lays them out through its
//! `Formatter` machinery. Żmij (the `zmij` crate, which serde_json uses)
//! finds the shortest, closest digits several times faster but writes them
//! in its own layout, with an exponent for large and small values, and it
//! breaks an exact tie between two shortest candidates to the even one,
//! where `Display` takes the one of larger magnitude (2⁻¹² is
//! `0.00024414063` to `Display`, `0.00024414062` to Żmij). The text is the
//! product's public output, so two things are done here by hand: the digits
//! and the decimal point's place are read back from Żmij's literal and
//! written positionally, and a tie is detected exactly (integer arithmetic
//! on the float's significand and exponent) and broken as `Display` breaks
//! it. Tests check the result against `Display`; every finite f32 was
//! compared once, off-line, and matched.

/// A float that [`push_display`] writes.
pub trait Shortest: Copy + zmij::Float {
    fn finite(self) -> bool;
    /// The finite, non-zero value as `significand × 2^exponent`, the
    /// significand odd.
    fn exact(self) -> (u64, i32);
}

impl Shortest for f32 {
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn exact(self) -> (u64, i32) {
        exact_of(u64::from(self.to_bits()), 23, 8)
    }
}

impl Shortest for f64 {
    fn finite(self) -> bool {
        self.is_finite()
    }
    fn exact(self) -> (u64, i32) {
        exact_of(self.to_bits(), 52, 11)
    }
}

/// A finite IEEE value's magnitude from its bits (`fraction_bits` stored
/// significand bits under `exponent_bits` of biased exponent) as
/// `m × 2^e` with `m` odd, or `m = 0` for zero.
fn exact_of(bits: u64, fraction_bits: u32, exponent_bits: u32) -> (u64, i32) {
    let fraction = bits & ((1 << fraction_bits) - 1);
    let field = ((bits >> fraction_bits) & ((1 << exponent_bits) - 1)) as i32;
    // The exponent bias, counted from the significand's last bit.
    let bias = (1 << (exponent_bits - 1)) - 1 + fraction_bits as i32;
    let (m, e) = if field == 0 {
        (fraction, 1 - bias)
    } else {
        (fraction | 1 << fraction_bits, field - bias)
    };
    let shift = m.trailing_zeros().min(63);
    (m >> shift, e + shift as i32)
}

/// Appends `x` to `line` exactly as `write!(line, "{x}")` would.
pub fn push_display<F: Shortest>(line: &mut String, x: F) {
    let mut buffer = zmij::Buffer::new();
    let literal = buffer.format(x);
    // Żmij writes `NaN`, `inf` and `-inf` as `Display` does.
    if !x.finite() {
        line.push_str(literal);
        return;
    }
    let (m, e) = x.exact();
    // The common case: Żmij wrote the value positionally (`12.34`,
    // `0.001234`, `1200.0`), and it is no tie. Its digits then carry
    // `10^s` with `s` minus the fraction's length, or the integer's
    // trailing zeros for `N.0`, and a tie needs `e = s − 1`
    // ([`is_upper_midpoint`]); else the text is Display's, less a `.0`.
    let bytes = literal.as_bytes();
    if let Some(dot) = bytes.iter().position(|&b| b == b'.')
        && !bytes.contains(&b'e')
    {
        let frac = &bytes[dot + 1..];
        let integral = frac == b"0";
        let s = if integral {
            bytes[..dot]
                .iter()
                .rev()
                .take_while(|&&b| b == b'0')
                .count() as i32
        } else {
            -(frac.len() as i32)
        };
        if m == 0 || e != s - 1 {
            line.push_str(if integral { &literal[..dot] } else { literal });
            return;
        }
    }
    push_positional(line, literal, (m != 0).then_some((m, e)));
}

/// Appends a decimal literal (`-`, digits with an optional `.`, an optional
/// exponent `e±N`) in `Display`'s layout: its significant digits with the
/// point in place, zeros to fill, no exponent, no trailing `.0`. `exact` is
/// the value the literal stands for (`significand × 2^exponent`, odd
/// significand; `None` for zero): where the literal is the lower of two
/// equally near shortest candidates, the upper one is written, as
/// `Display` does.
fn push_positional(line: &mut String, literal: &str, exact: Option<(u64, i32)>) {
    let bytes = literal.as_bytes();
    let (negative, body) = match bytes.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, bytes),
    };
    let (mantissa, exponent) = match body.iter().position(|&b| b == b'e' || b == b'E') {
        Some(e) => (&body[..e], parse_exponent(&body[e + 1..])),
        None => (body, 0),
    };
    // The significant digits (at most 17 for an f64, with room to spare),
    // and the point's place: the value is 0.DIGITS × 10^point.
    let mut digits = [0u8; 40];
    let mut n = 0usize;
    let mut point = exponent;
    let mut seen_point = false;
    for &b in mantissa {
        match b {
            b'.' => seen_point = true,
            b'0'..=b'9' => {
                if n == 0 && b == b'0' {
                    // A leading zero: before the point it holds no place; after
                    // it, it moves the point left.
                    if seen_point {
                        point -= 1;
                    }
                    continue;
                }
                if !seen_point {
                    point += 1;
                }
                if n < digits.len() {
                    digits[n] = b;
                    n += 1;
                }
            }
            _ => {}
        }
    }
    while n > 0 && digits[n - 1] == b'0' {
        n -= 1;
    }
    if let Some((m, e)) = exact {
        // A tie's lower candidate is even (Żmij's rule), so its last digit
        // is at most 8 and goes up without a carry.
        if n > 0 && digits[n - 1] < b'9' && is_upper_midpoint(&digits[..n], point, m, e) {
            digits[n - 1] += 1;
        }
    }
    if negative {
        line.push('-');
    }
    if n == 0 {
        line.push('0');
        return;
    }
    // ASCII digits only, so the slices are valid UTF-8.
    let text = std::str::from_utf8(&digits[..n]).unwrap_or("0");
    let n = n as i32;
    if point <= 0 {
        line.push_str("0.");
        push_zeros(line, -point);
        line.push_str(text);
    } else if point < n {
        let (int, frac) = text.split_at(point as usize);
        line.push_str(int);
        line.push('.');
        line.push_str(frac);
    } else {
        line.push_str(text);
        push_zeros(line, point - n);
    }
}

/// Whether `m × 2^e` is exactly halfway between the decimal
/// `0.DIGITS × 10^point` and the next one up at the same length, i.e.
/// equals `(2d + 1) × 10^s / 2` with `d` the digits as an integer and
/// `s = point − len`: `(2d + 1) × 2^(s−1) × 5^s`. Both sides' odd parts
/// and powers of two must match; a product that overflows is larger than
/// any significand, so no match.
fn is_upper_midpoint(digits: &[u8], point: i32, m: u64, e: i32) -> bool {
    let s = point - digits.len() as i32;
    if e != s - 1 || digits.len() > 19 {
        return false;
    }
    let d = digits
        .iter()
        .fold(0u128, |acc, &b| acc * 10 + u128::from(b - b'0'));
    let odd = 2 * d + 1;
    let five_pow = |k: i32| -> Option<u128> { (0..k).try_fold(1u128, |acc, _| acc.checked_mul(5)) };
    if s >= 0 {
        // m = (2d + 1) × 5^s
        five_pow(s)
            .and_then(|p| odd.checked_mul(p))
            .is_some_and(|v| v == u128::from(m))
    } else {
        // m × 5^(−s) = 2d + 1
        five_pow(-s)
            .and_then(|p| u128::from(m).checked_mul(p))
            .is_some_and(|v| v == odd)
    }
}

fn parse_exponent(text: &[u8]) -> i32 {
    let (sign, digits) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    let magnitude = digits
        .iter()
        .filter(|b| b.is_ascii_digit())
        .fold(0i32, |acc, &b| {
            acc.saturating_mul(10).saturating_add(i32::from(b - b'0'))
        });
    sign * magnitude
}

fn push_zeros(line: &mut String, count: i32) {
    line.extend(std::iter::repeat_n('0', count.max(0) as usize));
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt::Write as _;

    fn std_text<F: std::fmt::Display>(x: F) -> String {
        let mut s = String::new();
        let _ = write!(s, "{x}");
        s
    }

    fn ours<F: Shortest>(x: F) -> String {
        let mut s = String::new();
        push_display(&mut s, x);
        s
    }

    #[test]
    fn exact_is_the_value_with_an_odd_significand() {
        assert_eq!(1.0f32.exact(), (1, 0));
        assert_eq!((-0.75f32).exact(), (3, -2));
        assert_eq!(f32::from_bits(1).exact(), (1, -149));
        assert_eq!(f32::MAX.exact(), ((1 << 24) - 1, 104));
        assert_eq!(0.0f32.exact().0, 0);
        assert_eq!(6.0f64.exact(), (3, 1));
        assert_eq!(f64::from_bits(1).exact(), (1, -1074));
        assert_eq!(f64::MAX.exact(), ((1 << 53) - 1, 971));
        assert_eq!((-0.0f64).exact().0, 0);
    }

    #[test]
    fn writes_what_display_writes_at_the_edges() {
        let f32s = [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            0.1,
            1e-7,
            1.5e-45,
            f32::MIN_POSITIVE,
            f32::MAX,
            f32::MIN,
            123456790.0,
            16777216.0,
            0.000123,
            2.5,
            // Exact ties between two shortest candidates (2⁻¹², 2²¹ + ¼).
            f32::from_bits(0x3980_0000),
            f32::from_bits(0x4A00_0001),
            f32::from_bits(0x3C88_0000),
            1e10,
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        for x in f32s {
            assert_eq!(ours(x), std_text(x), "f32 {x:e}");
        }
        let f64s = [
            0.0f64,
            -0.0,
            1.0,
            0.1,
            0.3,
            1e-300,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            9007199254740993.0,
            1e16,
            1e21,
            123.456,
            -0.000_001_5,
            f64::from(f32::from_bits(0x3980_0000)),
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for x in f64s {
            assert_eq!(ours(x), std_text(x), "f64 {x:e}");
        }
    }

    /// Every power of two, and values a quarter or a half past an integer
    /// at the top of the significand (where ties between two shortest
    /// candidates are common), both widths, against `Display`.
    #[test]
    fn breaks_ties_as_display_does() {
        for k in -1074..=1023 {
            let x = 2f64.powi(k);
            assert_eq!(ours(x), std_text(x), "2^{k}");
            let y = x as f32;
            assert_eq!(ours(y), std_text(y), "2^{k} as f32");
        }
        for j in 0..4096u64 {
            for frac in [0.25f32, 0.5, 0.75] {
                let x = (1u64 << 21) as f32 + j as f32 + frac;
                assert_eq!(ours(x), std_text(x), "f32 {x}");
                let y = (1u64 << 50) as f64 + j as f64 + f64::from(frac);
                assert_eq!(ours(y), std_text(y), "f64 {y}");
            }
        }
    }

    /// Random bit patterns (every exponent) and random values of the sizes
    /// the outputs take, both widths, against `Display`.
    #[test]
    fn writes_what_display_writes_for_sampled_bit_patterns() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for i in 0..200_000u32 {
            let bits = next();
            let x32 = f32::from_bits(bits as u32);
            assert_eq!(ours(x32), std_text(x32), "f32 bits {:#x}", bits as u32);
            let x64 = f64::from_bits(bits);
            assert_eq!(ours(x64), std_text(x64), "f64 bits {bits:#x}");
            let scale = 10f64.powi((i % 24) as i32 - 12);
            let v = (next() >> 11) as f64 / (1u64 << 53) as f64 * scale;
            assert_eq!(ours(v), std_text(v), "f64 {v:e}");
            assert_eq!(ours(v as f32), std_text(v as f32), "f32 {v:e}");
        }
    }
}
