//! Counter-based random numbers: Philox4x32-10 (Salmon, Moraes, Dror and
//! Shaw 2011, "Parallel random numbers: as easy as 1, 2, 3", the Random123
//! library).
//!
//! Philox is a keyed bijection of a 128-bit counter, so the random numbers
//! of scenario `i` are a pure function of (seed, `i`, coordinate): every CPU
//! thread, shard and GPU invocation computes them independently and they all
//! agree bit for bit. Nothing here has state, allocates, or uses more than
//! `u32` arithmetic (the one 32×32→64 multiply has a 16-bit-limb twin,
//! [`mulhilo_u32`], for WGSL, which has no `u64`).
//!
//! # The cross-backend contract
//!
//! Every backend (CPU, WGSL, anything later) derives its uniforms exactly so:
//!
//! * key = `[seed as u32, (seed >> 32) as u32]` for the study's 64-bit seed;
//! * counter = `[index as u32, (index >> 32) as u32, dim, stream]`, where
//!   `index` is the 64-bit scenario (point) index, `dim` the 0-based
//!   coordinate (input dimension) and `stream` one of the [`stream`]
//!   constants, which keep the different uses of one (index, dim) pair apart;
//! * the block's words 0 and 1 become an `f64` by [`u32_to_unit_f64`]
//!   (`w[0]` the high bits), or word 0 an `f32` by [`u32_to_unit_f32`].
//!
//! Changing any of this changes every study's samples: treat it as a file
//! format.

/// Philox4x32 multipliers (Random123 `PHILOX_M4x32_0`, `PHILOX_M4x32_1`).
pub const PHILOX_M0: u32 = 0xD251_1F53;
pub const PHILOX_M1: u32 = 0xCD9E_8D57;
/// Philox4x32 Weyl key increments (Random123 `PHILOX_W32_0`, `PHILOX_W32_1`:
/// the golden ratio and √3 − 1 in 0.32 fixed point).
pub const PHILOX_W0: u32 = 0x9E37_79B9;
pub const PHILOX_W1: u32 = 0xBB67_AE85;
/// Rounds of Philox4x32-10; the paper finds 7 pass BigCrush, 10 leave margin.
pub const PHILOX_ROUNDS: u32 = 10;

/// The stream numbers (counter word 3) in use. One registry so that no two
/// uses of the same (seed, index, dim) ever read the same Philox block.
pub mod stream {
    /// The random sampler (`Sampler::Random`): the coordinate itself.
    pub const RANDOM: u32 = 0;
    /// Latin hypercube: the jitter inside the chosen stratum.
    pub const LHS_JITTER: u32 = 1;
    /// Latin hypercube: the Feistel round function of the stratum permutation
    /// (counter `[half, round, dim, LHS_PERMUTATION]`).
    pub const LHS_PERMUTATION: u32 = 2;
    /// Sobol': the per-dimension Owen-scramble seed (counter `[0, 0, dim, ·]`).
    pub const SOBOL_SCRAMBLE: u32 = 3;
    /// Sobol': the jitter below the 2^-32 resolution of the 32-bit net.
    pub const SOBOL_JITTER: u32 = 4;
}

/// The full 64-bit product of two `u32`, as `(hi, lo)`.
#[inline(always)]
pub fn mulhilo(a: u32, b: u32) -> (u32, u32) {
    let p = a as u64 * b as u64;
    ((p >> 32) as u32, p as u32)
}

/// [`mulhilo`] with 16-bit limbs and `u32` arithmetic only: the form the
/// WGSL kernel must use (WGSL has no 64-bit integers). Equal to
/// [`mulhilo`] for every input (tested).
#[inline(always)]
pub fn mulhilo_u32(a: u32, b: u32) -> (u32, u32) {
    let (a0, a1) = (a & 0xFFFF, a >> 16);
    let (b0, b1) = (b & 0xFFFF, b >> 16);
    // Each partial product is < 2^32, so none overflows.
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
    // Bits 16..48 of the product: the carry out of the low word lives in
    // `mid >> 16`, and `mid` < 3·2^16 cannot overflow.
    let mid = (p00 >> 16) + (p01 & 0xFFFF) + (p10 & 0xFFFF);
    let hi = p11 + (p01 >> 16) + (p10 >> 16) + (mid >> 16);
    (hi, a.wrapping_mul(b))
}

/// One Philox4x32 round (Random123 `_philox4x32round`).
#[inline(always)]
fn philox_round(c: [u32; 4], k: [u32; 2]) -> [u32; 4] {
    let (hi0, lo0) = mulhilo(PHILOX_M0, c[0]);
    let (hi1, lo1) = mulhilo(PHILOX_M1, c[2]);
    [hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0]
}

/// Philox4x32-10: the 128-bit counter `counter` encrypted under the 64-bit
/// `key`. Matches Random123's `philox4x32(ctr, key)` (10 rounds), including
/// its known-answer vectors.
#[inline]
pub fn philox4x32_10(counter: [u32; 4], key: [u32; 2]) -> [u32; 4] {
    let mut c = counter;
    let mut k = key;
    c = philox_round(c, k);
    // The key is bumped by the Weyl increments before each further round.
    for _ in 1..PHILOX_ROUNDS {
        k = [k[0].wrapping_add(PHILOX_W0), k[1].wrapping_add(PHILOX_W1)];
        c = philox_round(c, k);
    }
    c
}

/// 2^-52, the lattice spacing of [`u32_to_unit_f64`].
const TWO_POW_M52: f64 = 1.0 / (1u64 << 52) as f64;
/// 2^-23, the lattice spacing of [`u32_to_unit_f32`].
const TWO_POW_M23: f32 = 1.0 / (1u32 << 23) as f32;

/// Two random words to a uniform `f64` in the open interval (0, 1).
///
/// The result is `(k + ½)·2^-52` with `k` the 52-bit integer `a·2^20 +
/// (b >> 12)`: an odd multiple of 2^-53, i.e. a value with a full 53-bit
/// significand whose last bit is fixed at 1. This is the finest uniform
/// lattice of power-of-two size that a `f64` can hold strictly inside (0, 1)
/// (a 53-bit `k·2^-53` would include 0, and `(k + ½)·2^-53` rounds to 1 at
/// the top), so:
///
/// * the smallest value is 2^-53 ≈ 1.1e-16 and the largest 1 − 2^-53: never
///   0 or 1, so inverse CDFs stay finite (Φ⁻¹ stays within ±8.21);
/// * the lattice is symmetric, `1 − x` is exact and is another lattice value;
/// * `a` is the leading 32 bits: `floor(x·2^32) == a` exactly, which is what
///   lets the Sobol' sampler put a 32-bit net point in `a` and a jitter in `b`
///   without leaving the point's elementary interval.
#[inline(always)]
pub fn u32_to_unit_f64(a: u32, b: u32) -> f64 {
    let k = ((a as u64) << 20) | (b >> 12) as u64;
    // k < 2^52, so k + 0.5 is exact and so is the scaling by 2^-52.
    (k as f64 + 0.5) * TWO_POW_M52
}

/// One random word to a uniform `f32` in the open interval (0, 1): `(k + ½)·2^-23`
/// with `k = a >> 9`, the same construction as [`u32_to_unit_f64`] at 24
/// bits (values 2^-24 ..= 1 − 2^-24; `floor(x·2^23) == a >> 9`).
#[inline(always)]
pub fn u32_to_unit_f32(a: u32) -> f32 {
    ((a >> 9) as f32 + 0.5) * TWO_POW_M23
}

/// The Philox key of a study seed: `[seed lo, seed hi]`.
#[inline(always)]
pub const fn key_from_seed(seed: u64) -> [u32; 2] {
    [seed as u32, (seed >> 32) as u32]
}

/// Philox4x32-10 under one key (one study seed), with the counter layout of
/// the cross-backend contract (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Philox {
    key: [u32; 2],
}

impl Philox {
    /// The generator of a study seed (key = `[seed lo, seed hi]`).
    #[inline]
    pub const fn new(seed: u64) -> Self {
        Self {
            key: key_from_seed(seed),
        }
    }

    /// A generator with an explicit key.
    #[inline]
    pub const fn from_key(key: [u32; 2]) -> Self {
        Self { key }
    }

    /// The key.
    #[inline]
    pub const fn key(&self) -> [u32; 2] {
        self.key
    }

    /// The block at an explicit counter.
    #[inline(always)]
    pub fn block(&self, c0: u32, c1: u32, c2: u32, c3: u32) -> [u32; 4] {
        philox4x32_10([c0, c1, c2, c3], self.key)
    }

    /// The block at counter `[index lo, index hi, dim, stream]`.
    #[inline(always)]
    pub fn at(&self, stream: u32, index: u64, dim: u32) -> [u32; 4] {
        self.block(index as u32, (index >> 32) as u32, dim, stream)
    }

    /// The uniform in (0, 1) at counter `[index lo, index hi, dim, stream]`:
    /// block words 0 and 1 through [`u32_to_unit_f64`].
    #[inline(always)]
    pub fn uniform(&self, stream: u32, index: u64, dim: u32) -> f64 {
        let w = self.at(stream, index, dim);
        u32_to_unit_f64(w[0], w[1])
    }

    /// The `f32` uniform in (0, 1) at the same counter: block word 0 through
    /// [`u32_to_unit_f32`] (what an `f32`-only kernel reads).
    #[inline(always)]
    pub fn uniform_f32(&self, stream: u32, index: u64, dim: u32) -> f32 {
        u32_to_unit_f32(self.at(stream, index, dim)[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random123 `kat_vectors`, philox4x32 with 10 rounds.
    #[test]
    fn philox4x32_10_known_answers() {
        assert_eq!(
            philox4x32_10([0, 0, 0, 0], [0, 0]),
            [0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8]
        );
        assert_eq!(
            philox4x32_10([u32::MAX; 4], [u32::MAX; 2]),
            [0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd]
        );
        assert_eq!(
            philox4x32_10(
                [0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344],
                [0xa4093822, 0x299f31d0]
            ),
            [0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1]
        );
    }

    #[test]
    fn philox_struct_follows_the_counter_layout() {
        let seed = 0x299f31d0_a4093822u64;
        let g = Philox::new(seed);
        assert_eq!(g.key(), [0xa4093822, 0x299f31d0]);
        assert_eq!(
            g.block(0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344),
            [0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1]
        );
        // counter = [index lo, index hi, dim, stream]
        let index = 0x85a308d3_243f6a88u64;
        assert_eq!(
            g.at(0x03707344, index, 0x13198a2e),
            [0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1]
        );
        assert_eq!(
            g.uniform(0x03707344, index, 0x13198a2e),
            u32_to_unit_f64(0xd16cfe09, 0x94fdcceb)
        );
        assert_eq!(
            g.uniform_f32(0x03707344, index, 0x13198a2e),
            u32_to_unit_f32(0xd16cfe09)
        );
        assert_eq!(Philox::from_key([1, 2]), Philox::new(0x2_0000_0001));
    }

    #[test]
    fn mulhilo_u32_matches_the_u64_product() {
        let edge = [
            0u32,
            1,
            2,
            0xFFFF,
            0x1_0000,
            0x8000_0000,
            u32::MAX - 1,
            u32::MAX,
        ];
        for &a in &edge {
            for &b in &edge {
                assert_eq!(mulhilo_u32(a, b), mulhilo(a, b), "{a:#x} * {b:#x}");
            }
        }
        for i in 0..100_000u64 {
            let w = philox4x32_10([i as u32, 7, 0, 0], [3, 5]);
            assert_eq!(mulhilo_u32(w[0], w[1]), mulhilo(w[0], w[1]));
            assert_eq!(mulhilo_u32(PHILOX_M0, w[2]), mulhilo(PHILOX_M0, w[2]));
            assert_eq!(mulhilo_u32(PHILOX_M1, w[3]), mulhilo(PHILOX_M1, w[3]));
        }
    }

    #[test]
    fn unit_f64_is_open_and_keeps_the_leading_word() {
        let lo = u32_to_unit_f64(0, 0);
        let hi = u32_to_unit_f64(u32::MAX, u32::MAX);
        assert_eq!(lo, 2f64.powi(-53));
        assert_eq!(hi, 1.0 - 2f64.powi(-53));
        assert!(lo > 0.0 && hi < 1.0);
        // Symmetric lattice: 1 - x is the mirrored lattice value, exactly.
        assert_eq!(1.0 - lo, hi);
        assert_eq!(
            1.0 - u32_to_unit_f64(0x1234_5678, 0x9abc_def0),
            u32_to_unit_f64(!0x1234_5678, !0x9abc_def0)
        );
        for (a, b) in [
            (0, u32::MAX),
            (1, 0),
            (0x8000_0000, 0),
            (u32::MAX, 0),
            (12345, 999),
        ] {
            let x = u32_to_unit_f64(a, b);
            assert_eq!((x * 2f64.powi(32)).floor() as u32, a);
        }
        // 52 bits of b's high part matter, the low 12 do not.
        assert_ne!(u32_to_unit_f64(5, 1 << 12), u32_to_unit_f64(5, 0));
        assert_eq!(u32_to_unit_f64(5, (1 << 12) - 1), u32_to_unit_f64(5, 0));
    }

    #[test]
    fn unit_f32_is_open() {
        let lo = u32_to_unit_f32(0);
        let hi = u32_to_unit_f32(u32::MAX);
        assert_eq!(lo, 2f32.powi(-24));
        assert_eq!(hi, 1.0 - 2f32.powi(-24));
        assert!(lo > 0.0 && hi < 1.0);
        assert_eq!(
            (u32_to_unit_f32(0xdead_beef) * 2f32.powi(23)).floor() as u32,
            0xdead_beef >> 9
        );
    }

    #[test]
    fn uniforms_look_uniform() {
        // Mean and variance of 2^16 uniforms, and their bucket counts: coarse
        // checks that the layout is wired up (Philox itself is vetted by its
        // KATs and by TestU01 upstream).
        let g = Philox::new(42);
        let n = 1u64 << 16;
        let mut sum = 0.0;
        let mut sum2 = 0.0;
        let mut buckets = [0u32; 16];
        for i in 0..n {
            let u = g.uniform(stream::RANDOM, i, 3);
            assert!(u > 0.0 && u < 1.0);
            sum += u;
            sum2 += u * u;
            buckets[(u * 16.0) as usize] += 1;
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        assert!(
            (mean - 0.5).abs() < 4.0 * (1.0f64 / 12.0 / n as f64).sqrt(),
            "{mean}"
        );
        assert!((var - 1.0 / 12.0).abs() < 2e-3, "{var}");
        let expect = n as f64 / 16.0;
        let chi2: f64 = buckets
            .iter()
            .map(|&c| (c as f64 - expect).powi(2) / expect)
            .sum();
        assert!(chi2 < 40.0, "chi2 {chi2} on 15 degrees of freedom");
        // Different streams, dims and seeds give different numbers.
        assert_ne!(g.uniform(0, 1, 3), g.uniform(1, 1, 3));
        assert_ne!(g.uniform(0, 1, 3), g.uniform(0, 1, 4));
        assert_ne!(g.uniform(0, 1, 3), Philox::new(43).uniform(0, 1, 3));
        assert_eq!(g.uniform(0, 1, 3), Philox::new(42).uniform(0, 1, 3));
    }
}
