//! Unit-hypercube samplers: the `dims` coordinates in (0, 1) of point `index`
//! of a study of `n` points, before the input distributions
//! ([`crate::sampling::dist`]) map them to parameter values.
//!
//! Point `index` is a pure function of (sampler, `n`, seed, `index`): there is
//! no state and nothing of size O(n), so CPU threads, shards and GPU
//! invocations each compute their own points and all agree. Coordinate `d`
//! does not depend on how many dimensions the study has, so adding an input
//! leaves the others' samples as they were. The random words come from
//! Philox4x32-10 with the counter layout of [`crate::sampling::rng`] (the stream
//! numbers are in [`crate::sampling::rng::stream`]).
//!
//! * [`Sampler::Random`]: independent uniforms.
//! * [`Sampler::Lhs`]: a Latin hypercube. In each dimension `d` the points
//!   take the `n` strata `[k/n, (k+1)/n)` in the order of a keyed
//!   pseudo-random permutation `π_d`, evaluated per index by a Feistel
//!   network with cycle walking (never materialised), jittered uniformly
//!   inside the stratum.
//! * [`Sampler::Sobol`]: Sobol' points with the Joe–Kuo direction numbers
//!   (new-joe-kuo-6.21201), up to [`SOBOL_MAX_DIMS`] dimensions and
//!   [`SOBOL_MAX_POINTS`] points, Owen-scrambled per dimension by Burley's
//!   hash (2020) and jittered below the 32-bit resolution of the net. The
//!   points keep their index order, so every prefix of 2^m points is a
//!   scrambled (t, m, s)-net: use powers of two for `n`.
//!
//! Every coordinate is strictly inside (0, 1) (never 0 or 1), on the 53-bit
//! lattice of [`crate::sampling::rng::u32_to_unit_f64`] for Random and Sobol'.

pub mod dist;
pub mod rng;
pub mod space;

use std::fmt;
use std::str::FromStr;

use thiserror::Error;

use crate::sampling::rng::{Philox, stream, u32_to_unit_f64};

/// The number of dimensions the Sobol' sampler supports: the first 1024
/// dimensions of Joe and Kuo's new-joe-kuo-6.21201 table (dimension 1, the
/// van der Corput sequence, and rows d = 2..=1024).
pub const SOBOL_MAX_DIMS: u32 = 1024;

/// The number of points the Sobol' sampler supports: indices are 32-bit.
pub const SOBOL_MAX_POINTS: u64 = 1 << 32;

/// Rounds of the Latin-hypercube Feistel network. With a pseudo-random round
/// function four rounds give a strong pseudo-random permutation (Luby and
/// Rackoff 1988); more would buy nothing a Latin hypercube can use.
pub const LHS_FEISTEL_ROUNDS: u32 = 4;

/// The largest `f64` below 1.
const ONE_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;

/// How the unit-hypercube points of a study are chosen.
///
/// `"saltelli"` and `"morris"` designs are planned: add the variant here, to
/// [`Sampler::ALL`] and [`Sampler::name`], and the parser and the error
/// messages follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sampler {
    /// Independent uniform points (plain Monte Carlo).
    Random,
    /// Latin hypercube: each dimension's `n` strata hold one point each.
    Lhs,
    /// Owen-scrambled Sobol' points (randomised quasi-Monte Carlo).
    Sobol,
}

impl Sampler {
    /// Every sampler, in the order the error messages list them.
    pub const ALL: [Sampler; 3] = [Sampler::Random, Sampler::Lhs, Sampler::Sobol];

    /// The name a study file uses.
    pub const fn name(self) -> &'static str {
        match self {
            Sampler::Random => "random",
            Sampler::Lhs => "lhs",
            Sampler::Sobol => "sobol",
        }
    }

    /// The most dimensions this sampler supports.
    pub const fn max_dims(self) -> u32 {
        match self {
            Sampler::Random | Sampler::Lhs => u32::MAX,
            Sampler::Sobol => SOBOL_MAX_DIMS,
        }
    }

    /// The most points this sampler supports.
    pub const fn max_points(self) -> u64 {
        match self {
            Sampler::Random | Sampler::Lhs => u64::MAX,
            Sampler::Sobol => SOBOL_MAX_POINTS,
        }
    }

    /// The allowed names, quoted and comma-separated, for messages.
    pub fn allowed_text() -> String {
        Sampler::ALL
            .iter()
            .map(|s| format!("\"{}\"", s.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for Sampler {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Sampler {
    type Err = SamplingError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Sampler::ALL
            .into_iter()
            .find(|sampler| sampler.name() == s)
            .ok_or_else(|| SamplingError::UnknownSampler {
                name: s.to_string(),
                allowed: Sampler::allowed_text(),
            })
    }
}

/// Why a point set cannot be built.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum SamplingError {
    #[error("unknown sampler \"{name}\"; allowed values: {allowed}")]
    UnknownSampler { name: String, allowed: String },
    #[error("the {sampler} sampler supports at most {max} dimensions, but the study needs {dims}")]
    TooManyDimensions {
        sampler: Sampler,
        dims: u32,
        max: u32,
    },
    #[error("the {sampler} sampler supports at most {max} points, but the study asks for {n}")]
    TooManyPoints { sampler: Sampler, n: u64, max: u64 },
    #[error("a study needs at least one sample, got n = 0")]
    NoPoints,
}

/// The `n` points of a study in the `dims`-dimensional unit hypercube.
///
/// Cheap to copy; building one checks the study against the sampler's limits
/// and caches what every point needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PointSet {
    sampler: Sampler,
    dims: u32,
    n: u64,
    seed: u64,
    philox: Philox,
    /// Latin hypercube: the Feistel half width h, the smallest with 4^h ≥ n
    /// (at least 1).
    lhs_half_bits: u32,
    /// Sobol': the Owen-scramble seeds of the first [`CACHED_SEEDS`]
    /// dimensions ([`PointSet::sobol_scramble_seed`]), so a point costs one
    /// Philox block per coordinate (its jitter), not two.
    scramble_seeds: [u32; CACHED_SEEDS],
}

/// Dimensions whose Sobol' scramble seed a [`PointSet`] keeps (beyond them
/// each coordinate derives its seed again): more than the studies vary,
/// few enough that the set stays small to copy.
const CACHED_SEEDS: usize = 32;

impl PointSet {
    /// The point set of a study, or why the sampler cannot serve it.
    pub fn new(sampler: Sampler, dims: u32, n: u64, seed: u64) -> Result<Self, SamplingError> {
        if n == 0 {
            return Err(SamplingError::NoPoints);
        }
        if dims > sampler.max_dims() {
            return Err(SamplingError::TooManyDimensions {
                sampler,
                dims,
                max: sampler.max_dims(),
            });
        }
        if n > sampler.max_points() {
            return Err(SamplingError::TooManyPoints {
                sampler,
                n,
                max: sampler.max_points(),
            });
        }
        let philox = Philox::new(seed);
        Ok(Self {
            sampler,
            dims,
            n,
            seed,
            philox,
            lhs_half_bits: lhs_half_bits(n),
            scramble_seeds: std::array::from_fn(|d| scramble_seed(&philox, d as u32)),
        })
    }

    pub fn sampler(&self) -> Sampler {
        self.sampler
    }

    pub fn dims(&self) -> u32 {
        self.dims
    }

    pub fn n(&self) -> u64 {
        self.n
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Fills `out` (of length `dims`) with the coordinates of point `index`,
    /// each strictly inside (0, 1).
    ///
    /// Panics if `index >= n` or `out.len() != dims`.
    #[inline]
    pub fn point(&self, index: u64, out: &mut [f64]) {
        assert_eq!(out.len(), self.dims as usize, "point buffer length != dims");
        for (d, x) in (0u32..).zip(out.iter_mut()) {
            *x = self.coordinate(index, d);
        }
    }

    /// Coordinate `d` (0-based) of point `index`, strictly inside (0, 1).
    ///
    /// Panics if `index >= n` or `d >= dims`.
    #[inline]
    pub fn coordinate(&self, index: u64, d: u32) -> f64 {
        assert!(
            index < self.n,
            "point index {index} out of range (n = {})",
            self.n
        );
        assert!(
            d < self.dims,
            "dimension {d} out of range (dims = {})",
            self.dims
        );
        match self.sampler {
            Sampler::Random => self.philox.uniform(stream::RANDOM, index, d),
            Sampler::Lhs => {
                let stratum = self.lhs_stratum(index, d);
                let jitter = self.philox.uniform(stream::LHS_JITTER, index, d);
                // Only for n beyond ~2^52 can the sum round up to 1.
                ((stratum as f64 + jitter) / self.n as f64).min(ONE_BELOW)
            }
            Sampler::Sobol => {
                let net = sobol_unscrambled(index as u32, d);
                let scrambled = owen_scramble(net, self.sobol_scramble_seed(d));
                // The net point is the leading 32 bits; the jitter fills the
                // 20 bits below, so the point stays in its elementary interval.
                let jitter = self.philox.at(stream::SOBOL_JITTER, index, d)[0];
                u32_to_unit_f64(scrambled, jitter)
            }
        }
    }

    /// Latin hypercube: the stratum `π_d(index)` in `0..n` of point `index` in
    /// dimension `d`.
    #[inline]
    pub fn lhs_stratum(&self, index: u64, d: u32) -> u64 {
        lhs_permute(&self.philox, self.n, self.lhs_half_bits, d, index)
    }

    /// Sobol': the Owen-scramble seed of dimension `d`, word 0 of the Philox
    /// block at `[0, 0, d, SOBOL_SCRAMBLE]` (kept for the first
    /// [`CACHED_SEEDS`] dimensions).
    #[inline]
    pub fn sobol_scramble_seed(&self, d: u32) -> u32 {
        match self.scramble_seeds.get(d as usize) {
            Some(&seed) => seed,
            None => scramble_seed(&self.philox, d),
        }
    }
}

/// [`PointSet::sobol_scramble_seed`], derived.
fn scramble_seed(philox: &Philox, d: u32) -> u32 {
    philox.at(stream::SOBOL_SCRAMBLE, 0, d)[0]
}

/// The Feistel half width `h` for `n` strata: the smallest `h ≥ 1` with
/// 4^h ≥ n, so the network permutes `[0, 4^h)`, less than 4n (and at least
/// 4) values, and cycle walking takes fewer than 4 steps on average.
pub fn lhs_half_bits(n: u64) -> u32 {
    let mut h = 1;
    while h < 32 && (1u128 << (2 * h)) < n as u128 {
        h += 1;
    }
    h
}

/// One pass of the balanced Feistel network on `[0, 4^h)`: the value is
/// split into two `h`-bit halves `(l, r)` and each round maps
/// `(l, r) → (r, l ^ F(r))`, a bijection whatever `F` is. The round
/// function `F` is Philox word 0 at counter `[r, round, d, LHS_PERMUTATION]`
/// (keyed by the study seed), masked to `h` bits.
#[inline]
fn feistel(philox: &Philox, half_bits: u32, d: u32, x: u64) -> u64 {
    // h ≤ 32, so each half fits a u32.
    let mask = u32::MAX >> (32 - half_bits);
    let mut l = (x >> half_bits) as u32 & mask;
    let mut r = x as u32 & mask;
    for round in 0..LHS_FEISTEL_ROUNDS {
        let f = philox.block(r, round, d, stream::LHS_PERMUTATION)[0] & mask;
        (l, r) = (r, l ^ f);
    }
    ((l as u64) << half_bits) | r as u64
}

/// The keyed permutation `π_d` of `[0, n)` at `i`: the Feistel permutation
/// of `[0, 4^h)` restricted to `[0, n)` by cycle walking (apply it again
/// until the value lands below `n`). Walking stays on `i`'s cycle, which
/// returns to `[0, n)` at the latest at `i` itself, so the restriction is a
/// bijection of `[0, n)`.
#[inline]
pub fn lhs_permute(philox: &Philox, n: u64, half_bits: u32, d: u32, i: u64) -> u64 {
    debug_assert!(i < n);
    let mut x = feistel(philox, half_bits, d, i);
    while x >= n {
        x = feistel(philox, half_bits, d, x);
    }
    x
}

/// The 32 direction numbers of Sobol' dimension `d` (0-based, so `d = 0` is
/// Joe–Kuo dimension 1): entry `j` is `v_{j+1}·2^32`, the word XORed in when
/// bit `j` of the index is set. `None` for `d >= SOBOL_MAX_DIMS`. This table
/// is what a GPU kernel uploads.
pub fn sobol_direction_numbers(d: u32) -> Option<&'static [u32; 32]> {
    SOBOL_DIRECTIONS.get(d as usize)
}

/// The unscrambled Sobol' point `index` in dimension `d` (0-based), as a
/// 0.32 fixed-point word: the XOR of the direction numbers of the set bits
/// of `index`. Computed directly from the index (no Gray-code recursion), so
/// each point is independent of the others; points come in natural
/// (binary-index) order, a reordering of the Gray-code order within each
/// block of 2^m.
///
/// Panics if `d >= SOBOL_MAX_DIMS`.
#[inline]
pub fn sobol_unscrambled(index: u32, d: u32) -> u32 {
    let v = &SOBOL_DIRECTIONS[d as usize];
    let mut x = 0u32;
    let mut bits = index;
    let mut j = 0;
    while bits != 0 {
        // Branch-free select (all ones when the bit is set), as on a GPU.
        x ^= v[j] & 0u32.wrapping_sub(bits & 1);
        bits >>= 1;
        j += 1;
    }
    x
}

/// The Laine–Karras permutation with Burley's constants (Burley 2020,
/// "Practical Hash-based Owen Scrambling", JCGT 9(4), listing 1). Adding a
/// seed and XORing with multiples by even constants both change bit `k`
/// only as a function of bits `0..=k`: the hash flips each bit depending
/// only on the bits below it.
#[inline(always)]
pub fn laine_karras_permutation(x: u32, seed: u32) -> u32 {
    let mut x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

/// Burley's hash-based nested uniform (Owen) scramble of a 0.32 fixed-point
/// coordinate: the Laine–Karras permutation on the bit-reversed word, so
/// each bit is flipped depending only on the bits *above* it. Points sharing
/// their leading `k` bits (one elementary interval of length 2^-k) map to
/// points sharing their leading `k` bits, and distinct intervals to distinct
/// intervals, so every (t, m, s)-net stays one.
#[inline(always)]
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras_permutation(x.reverse_bits(), seed).reverse_bits()
}

/// Sobol' direction numbers of dimensions 1..=SOBOL_MAX_DIMS, built at
/// compile time from [`JOE_KUO`].
static SOBOL_DIRECTIONS: [[u32; 32]; SOBOL_MAX_DIMS as usize] = build_sobol_directions();

/// The direction numbers from the primitive polynomials and initial `m_i`
/// (the construction of Joe and Kuo's `sobol.cc`, scaled by 2^32):
/// `V_i = m_i·2^(32-i)` for `i ≤ s`, then the recurrence
/// `V_i = V_{i-s} ^ (V_{i-s} >> s) ^ XOR_{k=1}^{s-1} a_k·V_{i-k}`.
const fn build_sobol_directions() -> [[u32; 32]; SOBOL_MAX_DIMS as usize] {
    let mut v = [[0u32; 32]; SOBOL_MAX_DIMS as usize];
    // Dimension 1: all m_i = 1, the van der Corput sequence.
    let mut j = 0;
    while j < 32 {
        v[0][j] = 1u32 << (31 - j);
        j += 1;
    }
    let mut d = 1;
    while d < SOBOL_MAX_DIMS as usize {
        let (s, a, m) = JOE_KUO[d - 1];
        let s = s as usize;
        let mut j = 0;
        while j < 32 {
            if j < s {
                v[d][j] = m[j] << (31 - j);
            } else {
                let mut x = v[d][j - s] ^ (v[d][j - s] >> s);
                let mut k = 1;
                while k < s {
                    if (a >> (s - 1 - k)) & 1 == 1 {
                        x ^= v[d][j - k];
                    }
                    k += 1;
                }
                v[d][j] = x;
            }
            j += 1;
        }
        d += 1;
    }
    v
}

// Joe–Kuo direction numbers, the first 1023 rows (d = 2..=1024) of
// new-joe-kuo-6.21201 (S. Joe and F. Y. Kuo, "Constructing Sobol sequences
// with better two-dimensional projections", SIAM J. Sci. Comput. 30 (2008)
// 2635–2654), as `(s, a, [m_1 .. m_s])`: the degree of the primitive
// polynomial, its interior coefficients as bits, and the initial direction
// integers. The trailing comment is d. Their licence requires this notice:
//
// -----------------------------------------------------------------------------
// Licence pertaining to sobol.cc and the accompanying sets of direction numbers
// -----------------------------------------------------------------------------
// Copyright (c) 2008, Frances Y. Kuo and Stephen Joe
// All rights reserved.
//
// Redistribution and use in source and binary forms, with or without
// modification, are permitted provided that the following conditions are met:
//
//     * Redistributions of source code must retain the above copyright
//       notice, this list of conditions and the following disclaimer.
//
//     * Redistributions in binary form must reproduce the above copyright
//       notice, this list of conditions and the following disclaimer in the
//       documentation and/or other materials provided with the distribution.
//
//     * Neither the names of the copyright holders nor the names of the
//       University of New South Wales and the University of Waikato
//       and its contributors may be used to endorse or promote products derived
//       from this software without specific prior written permission.
//
// THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS ``AS IS'' AND ANY
// EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED
// WARRANTIES OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE
// DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDERS BE LIABLE FOR ANY
// DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES
// (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES;
// LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND
// ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT
// (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS
// SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.
// A const, not a static, so that the const fn above can read it; it is only
// read at compile time (and by a test).
#[allow(clippy::large_const_arrays)]
#[rustfmt::skip]
const JOE_KUO: [(u32, u32, &[u32]); SOBOL_MAX_DIMS as usize - 1] = [
    (1, 0, &[1]), // 2
    (2, 1, &[1, 3]), // 3
    (3, 1, &[1, 3, 1]), // 4
    (3, 2, &[1, 1, 1]), // 5
    (4, 1, &[1, 1, 3, 3]), // 6
    (4, 4, &[1, 3, 5, 13]), // 7
    (5, 2, &[1, 1, 5, 5, 17]), // 8
    (5, 4, &[1, 1, 5, 5, 5]), // 9
    (5, 7, &[1, 1, 7, 11, 19]), // 10
    (5, 11, &[1, 1, 5, 1, 1]), // 11
    (5, 13, &[1, 1, 1, 3, 11]), // 12
    (5, 14, &[1, 3, 5, 5, 31]), // 13
    (6, 1, &[1, 3, 3, 9, 7, 49]), // 14
    (6, 13, &[1, 1, 1, 15, 21, 21]), // 15
    (6, 16, &[1, 3, 1, 13, 27, 49]), // 16
    (6, 19, &[1, 1, 1, 15, 7, 5]), // 17
    (6, 22, &[1, 3, 1, 15, 13, 25]), // 18
    (6, 25, &[1, 1, 5, 5, 19, 61]), // 19
    (7, 1, &[1, 3, 7, 11, 23, 15, 103]), // 20
    (7, 4, &[1, 3, 7, 13, 13, 15, 69]), // 21
    (7, 7, &[1, 1, 3, 13, 7, 35, 63]), // 22
    (7, 8, &[1, 3, 5, 9, 1, 25, 53]), // 23
    (7, 14, &[1, 3, 1, 13, 9, 35, 107]), // 24
    (7, 19, &[1, 3, 1, 5, 27, 61, 31]), // 25
    (7, 21, &[1, 1, 5, 11, 19, 41, 61]), // 26
    (7, 28, &[1, 3, 5, 3, 3, 13, 69]), // 27
    (7, 31, &[1, 1, 7, 13, 1, 19, 1]), // 28
    (7, 32, &[1, 3, 7, 5, 13, 19, 59]), // 29
    (7, 37, &[1, 1, 3, 9, 25, 29, 41]), // 30
    (7, 41, &[1, 3, 5, 13, 23, 1, 55]), // 31
    (7, 42, &[1, 3, 7, 3, 13, 59, 17]), // 32
    (7, 50, &[1, 3, 1, 3, 5, 53, 69]), // 33
    (7, 55, &[1, 1, 5, 5, 23, 33, 13]), // 34
    (7, 56, &[1, 1, 7, 7, 1, 61, 123]), // 35
    (7, 59, &[1, 1, 7, 9, 13, 61, 49]), // 36
    (7, 62, &[1, 3, 3, 5, 3, 55, 33]), // 37
    (8, 14, &[1, 3, 1, 15, 31, 13, 49, 245]), // 38
    (8, 21, &[1, 3, 5, 15, 31, 59, 63, 97]), // 39
    (8, 22, &[1, 3, 1, 11, 11, 11, 77, 249]), // 40
    (8, 38, &[1, 3, 1, 11, 27, 43, 71, 9]), // 41
    (8, 47, &[1, 1, 7, 15, 21, 11, 81, 45]), // 42
    (8, 49, &[1, 3, 7, 3, 25, 31, 65, 79]), // 43
    (8, 50, &[1, 3, 1, 1, 19, 11, 3, 205]), // 44
    (8, 52, &[1, 1, 5, 9, 19, 21, 29, 157]), // 45
    (8, 56, &[1, 3, 7, 11, 1, 33, 89, 185]), // 46
    (8, 67, &[1, 3, 3, 3, 15, 9, 79, 71]), // 47
    (8, 70, &[1, 3, 7, 11, 15, 39, 119, 27]), // 48
    (8, 84, &[1, 1, 3, 1, 11, 31, 97, 225]), // 49
    (8, 97, &[1, 1, 1, 3, 23, 43, 57, 177]), // 50
    (8, 103, &[1, 3, 7, 7, 17, 17, 37, 71]), // 51
    (8, 115, &[1, 3, 1, 5, 27, 63, 123, 213]), // 52
    (8, 122, &[1, 1, 3, 5, 11, 43, 53, 133]), // 53
    (9, 8, &[1, 3, 5, 5, 29, 17, 47, 173, 479]), // 54
    (9, 13, &[1, 3, 3, 11, 3, 1, 109, 9, 69]), // 55
    (9, 16, &[1, 1, 1, 5, 17, 39, 23, 5, 343]), // 56
    (9, 22, &[1, 3, 1, 5, 25, 15, 31, 103, 499]), // 57
    (9, 25, &[1, 1, 1, 11, 11, 17, 63, 105, 183]), // 58
    (9, 44, &[1, 1, 5, 11, 9, 29, 97, 231, 363]), // 59
    (9, 47, &[1, 1, 5, 15, 19, 45, 41, 7, 383]), // 60
    (9, 52, &[1, 3, 7, 7, 31, 19, 83, 137, 221]), // 61
    (9, 55, &[1, 1, 1, 3, 23, 15, 111, 223, 83]), // 62
    (9, 59, &[1, 1, 5, 13, 31, 15, 55, 25, 161]), // 63
    (9, 62, &[1, 1, 3, 13, 25, 47, 39, 87, 257]), // 64
    (9, 67, &[1, 1, 1, 11, 21, 53, 125, 249, 293]), // 65
    (9, 74, &[1, 1, 7, 11, 11, 7, 57, 79, 323]), // 66
    (9, 81, &[1, 1, 5, 5, 17, 13, 81, 3, 131]), // 67
    (9, 82, &[1, 1, 7, 13, 23, 7, 65, 251, 475]), // 68
    (9, 87, &[1, 3, 5, 1, 9, 43, 3, 149, 11]), // 69
    (9, 91, &[1, 1, 3, 13, 31, 13, 13, 255, 487]), // 70
    (9, 94, &[1, 3, 3, 1, 5, 63, 89, 91, 127]), // 71
    (9, 103, &[1, 1, 3, 3, 1, 19, 123, 127, 237]), // 72
    (9, 104, &[1, 1, 5, 7, 23, 31, 37, 243, 289]), // 73
    (9, 109, &[1, 1, 5, 11, 17, 53, 117, 183, 491]), // 74
    (9, 122, &[1, 1, 1, 5, 1, 13, 13, 209, 345]), // 75
    (9, 124, &[1, 1, 3, 15, 1, 57, 115, 7, 33]), // 76
    (9, 137, &[1, 3, 1, 11, 7, 43, 81, 207, 175]), // 77
    (9, 138, &[1, 3, 1, 1, 15, 27, 63, 255, 49]), // 78
    (9, 143, &[1, 3, 5, 3, 27, 61, 105, 171, 305]), // 79
    (9, 145, &[1, 1, 5, 3, 1, 3, 57, 249, 149]), // 80
    (9, 152, &[1, 1, 3, 5, 5, 57, 15, 13, 159]), // 81
    (9, 157, &[1, 1, 1, 11, 7, 11, 105, 141, 225]), // 82
    (9, 167, &[1, 3, 3, 5, 27, 59, 121, 101, 271]), // 83
    (9, 173, &[1, 3, 5, 9, 11, 49, 51, 59, 115]), // 84
    (9, 176, &[1, 1, 7, 1, 23, 45, 125, 71, 419]), // 85
    (9, 181, &[1, 1, 3, 5, 23, 5, 105, 109, 75]), // 86
    (9, 182, &[1, 1, 7, 15, 7, 11, 67, 121, 453]), // 87
    (9, 185, &[1, 3, 7, 3, 9, 13, 31, 27, 449]), // 88
    (9, 191, &[1, 3, 1, 15, 19, 39, 39, 89, 15]), // 89
    (9, 194, &[1, 1, 1, 1, 1, 33, 73, 145, 379]), // 90
    (9, 199, &[1, 3, 1, 15, 15, 43, 29, 13, 483]), // 91
    (9, 218, &[1, 1, 7, 3, 19, 27, 85, 131, 431]), // 92
    (9, 220, &[1, 3, 3, 3, 5, 35, 23, 195, 349]), // 93
    (9, 227, &[1, 3, 3, 7, 9, 27, 39, 59, 297]), // 94
    (9, 229, &[1, 1, 3, 9, 11, 17, 13, 241, 157]), // 95
    (9, 230, &[1, 3, 7, 15, 25, 57, 33, 189, 213]), // 96
    (9, 234, &[1, 1, 7, 1, 9, 55, 73, 83, 217]), // 97
    (9, 236, &[1, 3, 3, 13, 19, 27, 23, 113, 249]), // 98
    (9, 241, &[1, 3, 5, 3, 23, 43, 3, 253, 479]), // 99
    (9, 244, &[1, 1, 5, 5, 11, 5, 45, 117, 217]), // 100
    (9, 253, &[1, 3, 3, 7, 29, 37, 33, 123, 147]), // 101
    (10, 4, &[1, 3, 1, 15, 5, 5, 37, 227, 223, 459]), // 102
    (10, 13, &[1, 1, 7, 5, 5, 39, 63, 255, 135, 487]), // 103
    (10, 19, &[1, 3, 1, 7, 9, 7, 87, 249, 217, 599]), // 104
    (10, 22, &[1, 1, 3, 13, 9, 47, 7, 225, 363, 247]), // 105
    (10, 50, &[1, 3, 7, 13, 19, 13, 9, 67, 9, 737]), // 106
    (10, 55, &[1, 3, 5, 5, 19, 59, 7, 41, 319, 677]), // 107
    (10, 64, &[1, 1, 5, 3, 31, 63, 15, 43, 207, 789]), // 108
    (10, 69, &[1, 1, 7, 9, 13, 39, 3, 47, 497, 169]), // 109
    (10, 98, &[1, 3, 1, 7, 21, 17, 97, 19, 415, 905]), // 110
    (10, 107, &[1, 3, 7, 1, 3, 31, 71, 111, 165, 127]), // 111
    (10, 115, &[1, 1, 5, 11, 1, 61, 83, 119, 203, 847]), // 112
    (10, 121, &[1, 3, 3, 13, 9, 61, 19, 97, 47, 35]), // 113
    (10, 127, &[1, 1, 7, 7, 15, 29, 63, 95, 417, 469]), // 114
    (10, 134, &[1, 3, 1, 9, 25, 9, 71, 57, 213, 385]), // 115
    (10, 140, &[1, 3, 5, 13, 31, 47, 101, 57, 39, 341]), // 116
    (10, 145, &[1, 1, 3, 3, 31, 57, 125, 173, 365, 551]), // 117
    (10, 152, &[1, 3, 7, 1, 13, 57, 67, 157, 451, 707]), // 118
    (10, 158, &[1, 1, 1, 7, 21, 13, 105, 89, 429, 965]), // 119
    (10, 161, &[1, 1, 5, 9, 17, 51, 45, 119, 157, 141]), // 120
    (10, 171, &[1, 3, 7, 7, 13, 45, 91, 9, 129, 741]), // 121
    (10, 181, &[1, 3, 7, 1, 23, 57, 67, 141, 151, 571]), // 122
    (10, 194, &[1, 1, 3, 11, 17, 47, 93, 107, 375, 157]), // 123
    (10, 199, &[1, 3, 3, 5, 11, 21, 43, 51, 169, 915]), // 124
    (10, 203, &[1, 1, 5, 3, 15, 55, 101, 67, 455, 625]), // 125
    (10, 208, &[1, 3, 5, 9, 1, 23, 29, 47, 345, 595]), // 126
    (10, 227, &[1, 3, 7, 7, 5, 49, 29, 155, 323, 589]), // 127
    (10, 242, &[1, 3, 3, 7, 5, 41, 127, 61, 261, 717]), // 128
    (10, 251, &[1, 3, 7, 7, 17, 23, 117, 67, 129, 1009]), // 129
    (10, 253, &[1, 1, 3, 13, 11, 39, 21, 207, 123, 305]), // 130
    (10, 265, &[1, 1, 3, 9, 29, 3, 95, 47, 231, 73]), // 131
    (10, 266, &[1, 3, 1, 9, 1, 29, 117, 21, 441, 259]), // 132
    (10, 274, &[1, 3, 1, 13, 21, 39, 125, 211, 439, 723]), // 133
    (10, 283, &[1, 1, 7, 3, 17, 63, 115, 89, 49, 773]), // 134
    (10, 289, &[1, 3, 7, 13, 11, 33, 101, 107, 63, 73]), // 135
    (10, 295, &[1, 1, 5, 5, 13, 57, 63, 135, 437, 177]), // 136
    (10, 301, &[1, 1, 3, 7, 27, 63, 93, 47, 417, 483]), // 137
    (10, 316, &[1, 1, 3, 1, 23, 29, 1, 191, 49, 23]), // 138
    (10, 319, &[1, 1, 3, 15, 25, 55, 9, 101, 219, 607]), // 139
    (10, 324, &[1, 3, 1, 7, 7, 19, 51, 251, 393, 307]), // 140
    (10, 346, &[1, 3, 3, 3, 25, 55, 17, 75, 337, 3]), // 141
    (10, 352, &[1, 1, 1, 13, 25, 17, 65, 45, 479, 413]), // 142
    (10, 361, &[1, 1, 7, 7, 27, 49, 99, 161, 213, 727]), // 143
    (10, 367, &[1, 3, 5, 1, 23, 5, 43, 41, 251, 857]), // 144
    (10, 382, &[1, 3, 3, 7, 11, 61, 39, 87, 383, 835]), // 145
    (10, 395, &[1, 1, 3, 15, 13, 7, 29, 7, 505, 923]), // 146
    (10, 398, &[1, 3, 7, 1, 5, 31, 47, 157, 445, 501]), // 147
    (10, 400, &[1, 1, 3, 7, 1, 43, 9, 147, 115, 605]), // 148
    (10, 412, &[1, 3, 3, 13, 5, 1, 119, 211, 455, 1001]), // 149
    (10, 419, &[1, 1, 3, 5, 13, 19, 3, 243, 75, 843]), // 150
    (10, 422, &[1, 3, 7, 7, 1, 19, 91, 249, 357, 589]), // 151
    (10, 426, &[1, 1, 1, 9, 1, 25, 109, 197, 279, 411]), // 152
    (10, 428, &[1, 3, 1, 15, 23, 57, 59, 135, 191, 75]), // 153
    (10, 433, &[1, 1, 5, 15, 29, 21, 39, 253, 383, 349]), // 154
    (10, 446, &[1, 3, 3, 5, 19, 45, 61, 151, 199, 981]), // 155
    (10, 454, &[1, 3, 5, 13, 9, 61, 107, 141, 141, 1]), // 156
    (10, 457, &[1, 3, 1, 11, 27, 25, 85, 105, 309, 979]), // 157
    (10, 472, &[1, 3, 3, 11, 19, 7, 115, 223, 349, 43]), // 158
    (10, 493, &[1, 1, 7, 9, 21, 39, 123, 21, 275, 927]), // 159
    (10, 505, &[1, 1, 7, 13, 15, 41, 47, 243, 303, 437]), // 160
    (10, 508, &[1, 1, 1, 7, 7, 3, 15, 99, 409, 719]), // 161
    (11, 2, &[1, 3, 3, 15, 27, 49, 113, 123, 113, 67, 469]), // 162
    (11, 11, &[1, 3, 7, 11, 3, 23, 87, 169, 119, 483, 199]), // 163
    (11, 21, &[1, 1, 5, 15, 7, 17, 109, 229, 179, 213, 741]), // 164
    (11, 22, &[1, 1, 5, 13, 11, 17, 25, 135, 403, 557, 1433]), // 165
    (11, 35, &[1, 3, 1, 1, 1, 61, 67, 215, 189, 945, 1243]), // 166
    (11, 49, &[1, 1, 7, 13, 17, 33, 9, 221, 429, 217, 1679]), // 167
    (11, 50, &[1, 1, 3, 11, 27, 3, 15, 93, 93, 865, 1049]), // 168
    (11, 56, &[1, 3, 7, 7, 25, 41, 121, 35, 373, 379, 1547]), // 169
    (11, 61, &[1, 3, 3, 9, 11, 35, 45, 205, 241, 9, 59]), // 170
    (11, 70, &[1, 3, 1, 7, 3, 51, 7, 177, 53, 975, 89]), // 171
    (11, 74, &[1, 1, 3, 5, 27, 1, 113, 231, 299, 759, 861]), // 172
    (11, 79, &[1, 3, 3, 15, 25, 29, 5, 255, 139, 891, 2031]), // 173
    (11, 84, &[1, 3, 1, 1, 13, 9, 109, 193, 419, 95, 17]), // 174
    (11, 88, &[1, 1, 7, 9, 3, 7, 29, 41, 135, 839, 867]), // 175
    (11, 103, &[1, 1, 7, 9, 25, 49, 123, 217, 113, 909, 215]), // 176
    (11, 104, &[1, 1, 7, 3, 23, 15, 43, 133, 217, 327, 901]), // 177
    (11, 112, &[1, 1, 3, 3, 13, 53, 63, 123, 477, 711, 1387]), // 178
    (11, 115, &[1, 1, 3, 15, 7, 29, 75, 119, 181, 957, 247]), // 179
    (11, 117, &[1, 1, 1, 11, 27, 25, 109, 151, 267, 99, 1461]), // 180
    (11, 122, &[1, 3, 7, 15, 5, 5, 53, 145, 11, 725, 1501]), // 181
    (11, 134, &[1, 3, 7, 1, 9, 43, 71, 229, 157, 607, 1835]), // 182
    (11, 137, &[1, 3, 3, 13, 25, 1, 5, 27, 471, 349, 127]), // 183
    (11, 146, &[1, 1, 1, 1, 23, 37, 9, 221, 269, 897, 1685]), // 184
    (11, 148, &[1, 1, 3, 3, 31, 29, 51, 19, 311, 553, 1969]), // 185
    (11, 157, &[1, 3, 7, 5, 5, 55, 17, 39, 475, 671, 1529]), // 186
    (11, 158, &[1, 1, 7, 1, 1, 35, 47, 27, 437, 395, 1635]), // 187
    (11, 162, &[1, 1, 7, 3, 13, 23, 43, 135, 327, 139, 389]), // 188
    (11, 164, &[1, 3, 7, 3, 9, 25, 91, 25, 429, 219, 513]), // 189
    (11, 168, &[1, 1, 3, 5, 13, 29, 119, 201, 277, 157, 2043]), // 190
    (11, 173, &[1, 3, 5, 3, 29, 57, 13, 17, 167, 739, 1031]), // 191
    (11, 185, &[1, 3, 3, 5, 29, 21, 95, 27, 255, 679, 1531]), // 192
    (11, 186, &[1, 3, 7, 15, 9, 5, 21, 71, 61, 961, 1201]), // 193
    (11, 191, &[1, 3, 5, 13, 15, 57, 33, 93, 459, 867, 223]), // 194
    (11, 193, &[1, 1, 1, 15, 17, 43, 127, 191, 67, 177, 1073]), // 195
    (11, 199, &[1, 1, 1, 15, 23, 7, 21, 199, 75, 293, 1611]), // 196
    (11, 213, &[1, 3, 7, 13, 15, 39, 21, 149, 65, 741, 319]), // 197
    (11, 214, &[1, 3, 7, 11, 23, 13, 101, 89, 277, 519, 711]), // 198
    (11, 220, &[1, 3, 7, 15, 19, 27, 85, 203, 441, 97, 1895]), // 199
    (11, 227, &[1, 3, 1, 3, 29, 25, 21, 155, 11, 191, 197]), // 200
    (11, 236, &[1, 1, 7, 5, 27, 11, 81, 101, 457, 675, 1687]), // 201
    (11, 242, &[1, 3, 1, 5, 25, 5, 65, 193, 41, 567, 781]), // 202
    (11, 251, &[1, 3, 1, 5, 11, 15, 113, 77, 411, 695, 1111]), // 203
    (11, 256, &[1, 1, 3, 9, 11, 53, 119, 171, 55, 297, 509]), // 204
    (11, 259, &[1, 1, 1, 1, 11, 39, 113, 139, 165, 347, 595]), // 205
    (11, 265, &[1, 3, 7, 11, 9, 17, 101, 13, 81, 325, 1733]), // 206
    (11, 266, &[1, 3, 1, 1, 21, 43, 115, 9, 113, 907, 645]), // 207
    (11, 276, &[1, 1, 7, 3, 9, 25, 117, 197, 159, 471, 475]), // 208
    (11, 292, &[1, 3, 1, 9, 11, 21, 57, 207, 485, 613, 1661]), // 209
    (11, 304, &[1, 1, 7, 7, 27, 55, 49, 223, 89, 85, 1523]), // 210
    (11, 310, &[1, 1, 5, 3, 19, 41, 45, 51, 447, 299, 1355]), // 211
    (11, 316, &[1, 3, 1, 13, 1, 33, 117, 143, 313, 187, 1073]), // 212
    (11, 319, &[1, 1, 7, 7, 5, 11, 65, 97, 377, 377, 1501]), // 213
    (11, 322, &[1, 3, 1, 1, 21, 35, 95, 65, 99, 23, 1239]), // 214
    (11, 328, &[1, 1, 5, 9, 3, 37, 95, 167, 115, 425, 867]), // 215
    (11, 334, &[1, 3, 3, 13, 1, 37, 27, 189, 81, 679, 773]), // 216
    (11, 339, &[1, 1, 3, 11, 1, 61, 99, 233, 429, 969, 49]), // 217
    (11, 341, &[1, 1, 1, 7, 25, 63, 99, 165, 245, 793, 1143]), // 218
    (11, 345, &[1, 1, 5, 11, 11, 43, 55, 65, 71, 283, 273]), // 219
    (11, 346, &[1, 1, 5, 5, 9, 3, 101, 251, 355, 379, 1611]), // 220
    (11, 362, &[1, 1, 1, 15, 21, 63, 85, 99, 49, 749, 1335]), // 221
    (11, 367, &[1, 1, 5, 13, 27, 9, 121, 43, 255, 715, 289]), // 222
    (11, 372, &[1, 3, 1, 5, 27, 19, 17, 223, 77, 571, 1415]), // 223
    (11, 375, &[1, 1, 5, 3, 13, 59, 125, 251, 195, 551, 1737]), // 224
    (11, 376, &[1, 3, 3, 15, 13, 27, 49, 105, 389, 971, 755]), // 225
    (11, 381, &[1, 3, 5, 15, 23, 43, 35, 107, 447, 763, 253]), // 226
    (11, 385, &[1, 3, 5, 11, 21, 3, 17, 39, 497, 407, 611]), // 227
    (11, 388, &[1, 1, 7, 13, 15, 31, 113, 17, 23, 507, 1995]), // 228
    (11, 392, &[1, 1, 7, 15, 3, 15, 31, 153, 423, 79, 503]), // 229
    (11, 409, &[1, 1, 7, 9, 19, 25, 23, 171, 505, 923, 1989]), // 230
    (11, 415, &[1, 1, 5, 9, 21, 27, 121, 223, 133, 87, 697]), // 231
    (11, 416, &[1, 1, 5, 5, 9, 19, 107, 99, 319, 765, 1461]), // 232
    (11, 421, &[1, 1, 3, 3, 19, 25, 3, 101, 171, 729, 187]), // 233
    (11, 428, &[1, 1, 3, 1, 13, 23, 85, 93, 291, 209, 37]), // 234
    (11, 431, &[1, 1, 1, 15, 25, 25, 77, 253, 333, 947, 1073]), // 235
    (11, 434, &[1, 1, 3, 9, 17, 29, 55, 47, 255, 305, 2037]), // 236
    (11, 439, &[1, 3, 3, 9, 29, 63, 9, 103, 489, 939, 1523]), // 237
    (11, 446, &[1, 3, 7, 15, 7, 31, 89, 175, 369, 339, 595]), // 238
    (11, 451, &[1, 3, 7, 13, 25, 5, 71, 207, 251, 367, 665]), // 239
    (11, 453, &[1, 3, 3, 3, 21, 25, 75, 35, 31, 321, 1603]), // 240
    (11, 457, &[1, 1, 1, 9, 11, 1, 65, 5, 11, 329, 535]), // 241
    (11, 458, &[1, 1, 5, 3, 19, 13, 17, 43, 379, 485, 383]), // 242
    (11, 471, &[1, 3, 5, 13, 13, 9, 85, 147, 489, 787, 1133]), // 243
    (11, 475, &[1, 3, 1, 1, 5, 51, 37, 129, 195, 297, 1783]), // 244
    (11, 478, &[1, 1, 3, 15, 19, 57, 59, 181, 455, 697, 2033]), // 245
    (11, 484, &[1, 3, 7, 1, 27, 9, 65, 145, 325, 189, 201]), // 246
    (11, 493, &[1, 3, 1, 15, 31, 23, 19, 5, 485, 581, 539]), // 247
    (11, 494, &[1, 1, 7, 13, 11, 15, 65, 83, 185, 847, 831]), // 248
    (11, 499, &[1, 3, 5, 7, 7, 55, 73, 15, 303, 511, 1905]), // 249
    (11, 502, &[1, 3, 5, 9, 7, 21, 45, 15, 397, 385, 597]), // 250
    (11, 517, &[1, 3, 7, 3, 23, 13, 73, 221, 511, 883, 1265]), // 251
    (11, 518, &[1, 1, 3, 11, 1, 51, 73, 185, 33, 975, 1441]), // 252
    (11, 524, &[1, 3, 3, 9, 19, 59, 21, 39, 339, 37, 143]), // 253
    (11, 527, &[1, 1, 7, 1, 31, 33, 19, 167, 117, 635, 639]), // 254
    (11, 555, &[1, 1, 1, 3, 5, 13, 59, 83, 355, 349, 1967]), // 255
    (11, 560, &[1, 1, 1, 5, 19, 3, 53, 133, 97, 863, 983]), // 256
    (11, 565, &[1, 3, 1, 13, 9, 41, 91, 105, 173, 97, 625]), // 257
    (11, 569, &[1, 1, 5, 3, 7, 49, 115, 133, 71, 231, 1063]), // 258
    (11, 578, &[1, 1, 7, 5, 17, 43, 47, 45, 497, 547, 757]), // 259
    (11, 580, &[1, 3, 5, 15, 21, 61, 123, 191, 249, 31, 631]), // 260
    (11, 587, &[1, 3, 7, 9, 17, 7, 11, 185, 127, 169, 1951]), // 261
    (11, 589, &[1, 1, 5, 13, 11, 11, 9, 49, 29, 125, 791]), // 262
    (11, 590, &[1, 1, 1, 15, 31, 41, 13, 167, 273, 429, 57]), // 263
    (11, 601, &[1, 3, 5, 3, 27, 7, 35, 209, 65, 265, 1393]), // 264
    (11, 607, &[1, 3, 1, 13, 31, 19, 53, 143, 135, 9, 1021]), // 265
    (11, 611, &[1, 1, 7, 13, 31, 5, 115, 153, 143, 957, 623]), // 266
    (11, 614, &[1, 1, 5, 11, 25, 19, 29, 31, 297, 943, 443]), // 267
    (11, 617, &[1, 3, 3, 5, 21, 11, 127, 81, 479, 25, 699]), // 268
    (11, 618, &[1, 1, 3, 11, 25, 31, 97, 19, 195, 781, 705]), // 269
    (11, 625, &[1, 1, 5, 5, 31, 11, 75, 207, 197, 885, 2037]), // 270
    (11, 628, &[1, 1, 1, 11, 9, 23, 29, 231, 307, 17, 1497]), // 271
    (11, 635, &[1, 1, 5, 11, 11, 43, 111, 233, 307, 523, 1259]), // 272
    (11, 641, &[1, 1, 7, 5, 1, 21, 107, 229, 343, 933, 217]), // 273
    (11, 647, &[1, 1, 1, 11, 3, 21, 125, 131, 405, 599, 1469]), // 274
    (11, 654, &[1, 3, 5, 5, 9, 39, 33, 81, 389, 151, 811]), // 275
    (11, 659, &[1, 1, 7, 7, 7, 1, 59, 223, 265, 529, 2021]), // 276
    (11, 662, &[1, 3, 1, 3, 9, 23, 85, 181, 47, 265, 49]), // 277
    (11, 672, &[1, 3, 5, 11, 19, 23, 9, 7, 157, 299, 1983]), // 278
    (11, 675, &[1, 3, 1, 5, 15, 5, 21, 105, 29, 339, 1041]), // 279
    (11, 682, &[1, 1, 1, 1, 5, 33, 65, 85, 111, 705, 479]), // 280
    (11, 684, &[1, 1, 1, 7, 9, 35, 77, 87, 151, 321, 101]), // 281
    (11, 689, &[1, 1, 5, 7, 17, 1, 51, 197, 175, 811, 1229]), // 282
    (11, 695, &[1, 3, 3, 15, 23, 37, 85, 185, 239, 543, 731]), // 283
    (11, 696, &[1, 3, 1, 7, 7, 55, 111, 109, 289, 439, 243]), // 284
    (11, 713, &[1, 1, 7, 11, 17, 53, 35, 217, 259, 853, 1667]), // 285
    (11, 719, &[1, 3, 1, 9, 1, 63, 87, 17, 73, 565, 1091]), // 286
    (11, 724, &[1, 1, 3, 3, 11, 41, 1, 57, 295, 263, 1029]), // 287
    (11, 733, &[1, 1, 5, 1, 27, 45, 109, 161, 411, 421, 1395]), // 288
    (11, 734, &[1, 3, 5, 11, 25, 35, 47, 191, 339, 417, 1727]), // 289
    (11, 740, &[1, 1, 5, 15, 21, 1, 93, 251, 351, 217, 1767]), // 290
    (11, 747, &[1, 3, 3, 11, 3, 7, 75, 155, 313, 211, 491]), // 291
    (11, 749, &[1, 3, 3, 5, 11, 9, 101, 161, 453, 913, 1067]), // 292
    (11, 752, &[1, 1, 3, 1, 15, 45, 127, 141, 163, 727, 1597]), // 293
    (11, 755, &[1, 3, 3, 7, 1, 33, 63, 73, 73, 341, 1691]), // 294
    (11, 762, &[1, 3, 5, 13, 15, 39, 53, 235, 77, 99, 949]), // 295
    (11, 770, &[1, 1, 5, 13, 31, 17, 97, 13, 215, 301, 1927]), // 296
    (11, 782, &[1, 1, 7, 1, 1, 37, 91, 93, 441, 251, 1131]), // 297
    (11, 784, &[1, 3, 7, 9, 25, 5, 105, 69, 81, 943, 1459]), // 298
    (11, 787, &[1, 3, 7, 11, 31, 43, 13, 209, 27, 1017, 501]), // 299
    (11, 789, &[1, 1, 7, 15, 1, 33, 31, 233, 161, 507, 387]), // 300
    (11, 793, &[1, 3, 3, 5, 5, 53, 33, 177, 503, 627, 1927]), // 301
    (11, 796, &[1, 1, 7, 11, 7, 61, 119, 31, 457, 229, 1875]), // 302
    (11, 803, &[1, 1, 5, 15, 19, 5, 53, 201, 157, 885, 1057]), // 303
    (11, 805, &[1, 3, 7, 9, 1, 35, 51, 113, 249, 425, 1009]), // 304
    (11, 810, &[1, 3, 5, 7, 21, 53, 37, 155, 119, 345, 631]), // 305
    (11, 815, &[1, 3, 5, 7, 15, 31, 109, 69, 503, 595, 1879]), // 306
    (11, 824, &[1, 3, 3, 1, 25, 35, 65, 131, 403, 705, 503]), // 307
    (11, 829, &[1, 3, 7, 7, 19, 33, 11, 153, 45, 633, 499]), // 308
    (11, 830, &[1, 3, 3, 5, 11, 3, 29, 93, 487, 33, 703]), // 309
    (11, 832, &[1, 1, 3, 15, 21, 53, 107, 179, 387, 927, 1757]), // 310
    (11, 841, &[1, 1, 3, 7, 21, 45, 51, 147, 175, 317, 361]), // 311
    (11, 847, &[1, 1, 1, 7, 7, 13, 15, 243, 269, 795, 1965]), // 312
    (11, 849, &[1, 1, 3, 5, 19, 33, 57, 115, 443, 537, 627]), // 313
    (11, 861, &[1, 3, 3, 9, 3, 39, 25, 61, 185, 717, 1049]), // 314
    (11, 871, &[1, 3, 7, 3, 7, 37, 107, 153, 7, 269, 1581]), // 315
    (11, 878, &[1, 1, 7, 3, 7, 41, 91, 41, 145, 489, 1245]), // 316
    (11, 889, &[1, 1, 5, 9, 7, 7, 105, 81, 403, 407, 283]), // 317
    (11, 892, &[1, 1, 7, 9, 27, 55, 29, 77, 193, 963, 949]), // 318
    (11, 901, &[1, 1, 5, 3, 25, 51, 107, 63, 403, 917, 815]), // 319
    (11, 908, &[1, 1, 7, 3, 7, 61, 19, 51, 457, 599, 535]), // 320
    (11, 920, &[1, 3, 7, 1, 23, 51, 105, 153, 239, 215, 1847]), // 321
    (11, 923, &[1, 1, 3, 5, 27, 23, 79, 49, 495, 45, 1935]), // 322
    (11, 942, &[1, 1, 1, 11, 11, 47, 55, 133, 495, 999, 1461]), // 323
    (11, 949, &[1, 1, 3, 15, 27, 51, 93, 17, 355, 763, 1675]), // 324
    (11, 950, &[1, 3, 1, 3, 1, 3, 79, 119, 499, 17, 995]), // 325
    (11, 954, &[1, 1, 1, 1, 15, 43, 45, 17, 167, 973, 799]), // 326
    (11, 961, &[1, 1, 1, 3, 27, 49, 89, 29, 483, 913, 2023]), // 327
    (11, 968, &[1, 1, 3, 3, 5, 11, 75, 7, 41, 851, 611]), // 328
    (11, 971, &[1, 3, 1, 3, 7, 57, 39, 123, 257, 283, 507]), // 329
    (11, 973, &[1, 3, 3, 11, 27, 23, 113, 229, 187, 299, 133]), // 330
    (11, 979, &[1, 1, 3, 13, 9, 63, 101, 77, 451, 169, 337]), // 331
    (11, 982, &[1, 3, 7, 3, 3, 59, 45, 195, 229, 415, 409]), // 332
    (11, 986, &[1, 3, 5, 3, 11, 19, 71, 93, 43, 857, 369]), // 333
    (11, 998, &[1, 3, 7, 9, 19, 33, 115, 19, 241, 703, 247]), // 334
    (11, 1001, &[1, 3, 5, 11, 5, 35, 21, 155, 463, 1005, 1073]), // 335
    (11, 1010, &[1, 3, 7, 3, 25, 15, 109, 83, 93, 69, 1189]), // 336
    (11, 1012, &[1, 3, 5, 7, 5, 21, 93, 133, 135, 167, 903]), // 337
    (12, 41, &[1, 1, 7, 7, 3, 59, 121, 161, 285, 815, 1769, 3705]), // 338
    (12, 52, &[1, 3, 1, 1, 3, 47, 103, 171, 381, 609, 185, 373]), // 339
    (12, 61, &[1, 3, 3, 15, 23, 33, 107, 131, 441, 445, 689, 2059]), // 340
    (12, 62, &[1, 3, 3, 11, 7, 53, 101, 167, 435, 803, 1255, 3781]), // 341
    (12, 76, &[1, 1, 5, 11, 15, 59, 41, 19, 135, 835, 1263, 505]), // 342
    (12, 104, &[1, 1, 7, 11, 21, 49, 23, 219, 127, 961, 1065, 385]), // 343
    (12, 117, &[1, 3, 5, 15, 7, 47, 117, 217, 45, 731, 1639, 733]), // 344
    (12, 131, &[1, 1, 7, 11, 27, 57, 91, 87, 81, 35, 1269, 1007]), // 345
    (12, 143, &[1, 1, 3, 11, 15, 37, 53, 219, 193, 937, 1899, 3733]), // 346
    (12, 145, &[1, 3, 5, 3, 13, 11, 27, 19, 199, 393, 965, 2195]), // 347
    (12, 157, &[1, 3, 1, 3, 5, 1, 37, 173, 413, 1023, 553, 409]), // 348
    (12, 167, &[1, 3, 1, 7, 15, 29, 123, 95, 255, 373, 1799, 3841]), // 349
    (12, 171, &[1, 3, 5, 13, 21, 57, 51, 17, 511, 195, 1157, 1831]), // 350
    (12, 176, &[1, 1, 1, 15, 29, 19, 7, 73, 295, 519, 587, 3523]), // 351
    (12, 181, &[1, 1, 5, 13, 13, 35, 115, 191, 123, 535, 717, 1661]), // 352
    (12, 194, &[1, 3, 3, 5, 23, 21, 47, 251, 379, 921, 1119, 297]), // 353
    (12, 217, &[1, 3, 3, 9, 29, 53, 121, 201, 135, 193, 523, 2943]), // 354
    (12, 236, &[1, 1, 1, 7, 29, 45, 125, 9, 99, 867, 425, 601]), // 355
    (12, 239, &[1, 3, 1, 9, 13, 15, 67, 181, 109, 293, 1305, 3079]), // 356
    (12, 262, &[1, 3, 3, 9, 5, 35, 15, 209, 305, 87, 767, 2795]), // 357
    (12, 283, &[1, 3, 3, 11, 27, 57, 113, 123, 179, 643, 149, 523]), // 358
    (12, 286, &[1, 1, 3, 15, 11, 17, 67, 223, 63, 657, 335, 3309]), // 359
    (12, 307, &[1, 1, 1, 9, 25, 29, 109, 159, 39, 513, 571, 1761]), // 360
    (12, 313, &[1, 1, 3, 1, 5, 63, 75, 19, 455, 601, 123, 691]), // 361
    (12, 319, &[1, 1, 1, 3, 21, 5, 45, 169, 377, 513, 1951, 2565]), // 362
    (12, 348, &[1, 1, 3, 11, 3, 33, 119, 69, 253, 907, 805, 1449]), // 363
    (12, 352, &[1, 1, 5, 13, 31, 15, 17, 7, 499, 61, 687, 1867]), // 364
    (12, 357, &[1, 3, 7, 11, 17, 33, 73, 77, 299, 243, 641, 2345]), // 365
    (12, 391, &[1, 1, 7, 11, 9, 35, 31, 235, 359, 647, 379, 1161]), // 366
    (12, 398, &[1, 3, 3, 15, 31, 25, 5, 67, 33, 45, 437, 4067]), // 367
    (12, 400, &[1, 1, 3, 11, 7, 17, 37, 87, 333, 253, 1517, 2921]), // 368
    (12, 412, &[1, 1, 7, 15, 7, 15, 107, 189, 153, 769, 1521, 3427]), // 369
    (12, 415, &[1, 3, 5, 13, 5, 61, 113, 37, 293, 393, 113, 43]), // 370
    (12, 422, &[1, 1, 1, 15, 29, 43, 107, 31, 167, 147, 301, 1021]), // 371
    (12, 440, &[1, 1, 1, 13, 3, 1, 35, 93, 195, 181, 2027, 1491]), // 372
    (12, 460, &[1, 3, 3, 3, 13, 33, 77, 199, 153, 221, 1699, 3671]), // 373
    (12, 465, &[1, 3, 5, 13, 7, 49, 123, 155, 495, 681, 819, 809]), // 374
    (12, 468, &[1, 3, 5, 15, 27, 61, 117, 189, 183, 887, 617, 4053]), // 375
    (12, 515, &[1, 1, 1, 7, 31, 59, 125, 235, 389, 369, 447, 1039]), // 376
    (12, 536, &[1, 3, 5, 1, 5, 39, 115, 89, 249, 377, 431, 3747]), // 377
    (12, 539, &[1, 1, 1, 5, 7, 47, 59, 157, 77, 445, 699, 3439]), // 378
    (12, 551, &[1, 1, 3, 5, 11, 21, 19, 75, 11, 599, 1575, 735]), // 379
    (12, 558, &[1, 3, 5, 3, 19, 13, 41, 69, 199, 143, 1761, 3215]), // 380
    (12, 563, &[1, 3, 5, 7, 19, 43, 25, 41, 41, 11, 1647, 2783]), // 381
    (12, 570, &[1, 3, 1, 9, 19, 45, 111, 97, 405, 399, 457, 3219]), // 382
    (12, 595, &[1, 1, 3, 1, 23, 15, 65, 121, 59, 985, 829, 2259]), // 383
    (12, 598, &[1, 1, 3, 7, 17, 13, 107, 229, 75, 551, 1299, 2363]), // 384
    (12, 617, &[1, 1, 5, 5, 21, 57, 23, 199, 509, 139, 2007, 3875]), // 385
    (12, 647, &[1, 3, 1, 11, 19, 53, 15, 229, 215, 741, 695, 823]), // 386
    (12, 654, &[1, 3, 7, 1, 29, 3, 17, 163, 417, 559, 549, 319]), // 387
    (12, 678, &[1, 3, 1, 13, 17, 9, 47, 133, 365, 7, 1937, 1071]), // 388
    (12, 713, &[1, 3, 5, 7, 19, 37, 55, 163, 301, 249, 689, 2327]), // 389
    (12, 738, &[1, 3, 5, 13, 11, 23, 61, 205, 257, 377, 615, 1457]), // 390
    (12, 747, &[1, 3, 5, 1, 23, 37, 13, 75, 331, 495, 579, 3367]), // 391
    (12, 750, &[1, 1, 1, 9, 1, 23, 49, 129, 475, 543, 883, 2531]), // 392
    (12, 757, &[1, 3, 1, 5, 23, 59, 51, 35, 343, 695, 219, 369]), // 393
    (12, 772, &[1, 3, 3, 1, 27, 17, 63, 97, 71, 507, 1929, 613]), // 394
    (12, 803, &[1, 1, 5, 1, 21, 31, 11, 109, 247, 409, 1817, 2173]), // 395
    (12, 810, &[1, 1, 3, 15, 23, 9, 7, 209, 301, 23, 147, 1691]), // 396
    (12, 812, &[1, 1, 7, 5, 5, 19, 37, 229, 249, 277, 1115, 2309]), // 397
    (12, 850, &[1, 1, 1, 5, 5, 63, 5, 249, 285, 431, 343, 2467]), // 398
    (12, 862, &[1, 1, 1, 11, 7, 45, 35, 75, 505, 537, 29, 2919]), // 399
    (12, 906, &[1, 3, 5, 15, 11, 39, 15, 63, 263, 9, 199, 445]), // 400
    (12, 908, &[1, 3, 3, 3, 27, 63, 53, 171, 227, 63, 1049, 827]), // 401
    (12, 929, &[1, 1, 3, 13, 7, 11, 115, 183, 179, 937, 1785, 381]), // 402
    (12, 930, &[1, 3, 1, 11, 13, 15, 107, 81, 53, 295, 1785, 3757]), // 403
    (12, 954, &[1, 3, 3, 13, 11, 5, 109, 243, 3, 505, 323, 1373]), // 404
    (12, 964, &[1, 3, 3, 11, 21, 51, 17, 177, 381, 937, 1263, 3889]), // 405
    (12, 982, &[1, 3, 5, 9, 27, 25, 85, 193, 143, 573, 1189, 2995]), // 406
    (12, 985, &[1, 3, 5, 11, 13, 9, 81, 21, 159, 953, 91, 1751]), // 407
    (12, 991, &[1, 1, 3, 3, 27, 61, 11, 253, 391, 333, 1105, 635]), // 408
    (12, 992, &[1, 3, 3, 15, 9, 57, 95, 81, 419, 735, 251, 1141]), // 409
    (12, 1067, &[1, 1, 5, 9, 31, 39, 59, 13, 319, 807, 1241, 2433]), // 410
    (12, 1070, &[1, 3, 3, 5, 27, 13, 107, 141, 423, 937, 2027, 3233]), // 411
    (12, 1096, &[1, 3, 3, 9, 9, 25, 125, 23, 443, 835, 1245, 847]), // 412
    (12, 1099, &[1, 1, 7, 15, 17, 17, 83, 107, 411, 285, 847, 1571]), // 413
    (12, 1116, &[1, 1, 3, 13, 29, 61, 37, 81, 349, 727, 1453, 1957]), // 414
    (12, 1143, &[1, 3, 7, 11, 31, 13, 59, 77, 273, 591, 1265, 1533]), // 415
    (12, 1165, &[1, 1, 7, 7, 13, 17, 25, 25, 187, 329, 347, 1473]), // 416
    (12, 1178, &[1, 3, 7, 7, 5, 51, 37, 99, 221, 153, 503, 2583]), // 417
    (12, 1184, &[1, 3, 1, 13, 19, 27, 11, 69, 181, 479, 1183, 3229]), // 418
    (12, 1202, &[1, 3, 3, 13, 23, 21, 103, 147, 323, 909, 947, 315]), // 419
    (12, 1213, &[1, 3, 1, 3, 23, 1, 31, 59, 93, 513, 45, 2271]), // 420
    (12, 1221, &[1, 3, 5, 1, 7, 43, 109, 59, 231, 41, 1515, 2385]), // 421
    (12, 1240, &[1, 3, 1, 5, 31, 57, 49, 223, 283, 1013, 11, 701]), // 422
    (12, 1246, &[1, 1, 5, 1, 19, 53, 55, 31, 31, 299, 495, 693]), // 423
    (12, 1252, &[1, 3, 3, 9, 5, 33, 77, 253, 427, 791, 731, 1019]), // 424
    (12, 1255, &[1, 3, 7, 11, 1, 9, 119, 203, 53, 877, 1707, 3499]), // 425
    (12, 1267, &[1, 1, 3, 7, 13, 39, 55, 159, 423, 113, 1653, 3455]), // 426
    (12, 1293, &[1, 1, 3, 5, 21, 47, 51, 59, 55, 411, 931, 251]), // 427
    (12, 1301, &[1, 3, 7, 3, 31, 25, 81, 115, 405, 239, 741, 455]), // 428
    (12, 1305, &[1, 1, 5, 1, 31, 3, 101, 83, 479, 491, 1779, 2225]), // 429
    (12, 1332, &[1, 3, 3, 3, 9, 37, 107, 161, 203, 503, 767, 3435]), // 430
    (12, 1349, &[1, 3, 7, 9, 1, 27, 61, 119, 233, 39, 1375, 4089]), // 431
    (12, 1384, &[1, 1, 5, 9, 1, 31, 45, 51, 369, 587, 383, 2813]), // 432
    (12, 1392, &[1, 3, 7, 5, 31, 7, 49, 119, 487, 591, 1627, 53]), // 433
    (12, 1402, &[1, 1, 7, 1, 9, 47, 1, 223, 369, 711, 1603, 1917]), // 434
    (12, 1413, &[1, 3, 5, 3, 21, 37, 111, 17, 483, 739, 1193, 2775]), // 435
    (12, 1417, &[1, 3, 3, 7, 17, 11, 51, 117, 455, 191, 1493, 3821]), // 436
    (12, 1423, &[1, 1, 5, 9, 23, 39, 99, 181, 343, 485, 99, 1931]), // 437
    (12, 1451, &[1, 3, 1, 7, 29, 49, 31, 71, 489, 527, 1763, 2909]), // 438
    (12, 1480, &[1, 1, 5, 11, 5, 5, 73, 189, 321, 57, 1191, 3685]), // 439
    (12, 1491, &[1, 1, 5, 15, 13, 45, 125, 207, 371, 415, 315, 983]), // 440
    (12, 1503, &[1, 3, 3, 5, 25, 59, 33, 31, 239, 919, 1859, 2709]), // 441
    (12, 1504, &[1, 3, 5, 13, 27, 61, 23, 115, 61, 413, 1275, 3559]), // 442
    (12, 1513, &[1, 3, 7, 15, 5, 59, 101, 81, 47, 967, 809, 3189]), // 443
    (12, 1538, &[1, 1, 5, 11, 31, 15, 39, 25, 173, 505, 809, 2677]), // 444
    (12, 1544, &[1, 1, 5, 9, 19, 13, 95, 89, 511, 127, 1395, 2935]), // 445
    (12, 1547, &[1, 1, 5, 5, 31, 45, 9, 57, 91, 303, 1295, 3215]), // 446
    (12, 1555, &[1, 3, 3, 3, 19, 15, 113, 187, 217, 489, 1285, 1803]), // 447
    (12, 1574, &[1, 1, 3, 1, 13, 29, 57, 139, 255, 197, 537, 2183]), // 448
    (12, 1603, &[1, 3, 1, 15, 11, 7, 53, 255, 467, 9, 757, 3167]), // 449
    (12, 1615, &[1, 3, 3, 15, 21, 13, 9, 189, 359, 323, 49, 333]), // 450
    (12, 1618, &[1, 3, 7, 11, 7, 37, 21, 119, 401, 157, 1659, 1069]), // 451
    (12, 1629, &[1, 1, 5, 7, 17, 33, 115, 229, 149, 151, 2027, 279]), // 452
    (12, 1634, &[1, 1, 5, 15, 5, 49, 77, 155, 383, 385, 1985, 945]), // 453
    (12, 1636, &[1, 3, 7, 3, 7, 55, 85, 41, 357, 527, 1715, 1619]), // 454
    (12, 1639, &[1, 1, 3, 1, 21, 45, 115, 21, 199, 967, 1581, 3807]), // 455
    (12, 1657, &[1, 1, 3, 7, 21, 39, 117, 191, 169, 73, 413, 3417]), // 456
    (12, 1667, &[1, 1, 1, 13, 1, 31, 57, 195, 231, 321, 367, 1027]), // 457
    (12, 1681, &[1, 3, 7, 3, 11, 29, 47, 161, 71, 419, 1721, 437]), // 458
    (12, 1697, &[1, 1, 7, 3, 11, 9, 43, 65, 157, 1, 1851, 823]), // 459
    (12, 1704, &[1, 1, 1, 5, 21, 15, 31, 101, 293, 299, 127, 1321]), // 460
    (12, 1709, &[1, 1, 7, 1, 27, 1, 11, 229, 241, 705, 43, 1475]), // 461
    (12, 1722, &[1, 3, 7, 1, 5, 15, 73, 183, 193, 55, 1345, 49]), // 462
    (12, 1730, &[1, 3, 3, 3, 19, 3, 55, 21, 169, 663, 1675, 137]), // 463
    (12, 1732, &[1, 1, 1, 13, 7, 21, 69, 67, 373, 965, 1273, 2279]), // 464
    (12, 1802, &[1, 1, 7, 7, 21, 23, 17, 43, 341, 845, 465, 3355]), // 465
    (12, 1804, &[1, 3, 5, 5, 25, 5, 81, 101, 233, 139, 359, 2057]), // 466
    (12, 1815, &[1, 1, 3, 11, 15, 39, 55, 3, 471, 765, 1143, 3941]), // 467
    (12, 1826, &[1, 1, 7, 15, 9, 57, 81, 79, 215, 433, 333, 3855]), // 468
    (12, 1832, &[1, 1, 5, 5, 19, 45, 83, 31, 209, 363, 701, 1303]), // 469
    (12, 1843, &[1, 3, 7, 5, 1, 13, 55, 163, 435, 807, 287, 2031]), // 470
    (12, 1849, &[1, 3, 3, 7, 3, 3, 17, 197, 39, 169, 489, 1769]), // 471
    (12, 1863, &[1, 1, 3, 5, 29, 43, 87, 161, 289, 339, 1233, 2353]), // 472
    (12, 1905, &[1, 3, 3, 9, 21, 9, 77, 1, 453, 167, 1643, 2227]), // 473
    (12, 1928, &[1, 1, 7, 1, 15, 7, 67, 33, 193, 241, 1031, 2339]), // 474
    (12, 1933, &[1, 3, 1, 11, 1, 63, 45, 65, 265, 661, 849, 1979]), // 475
    (12, 1939, &[1, 3, 1, 13, 19, 49, 3, 11, 159, 213, 659, 2839]), // 476
    (12, 1976, &[1, 3, 5, 11, 9, 29, 27, 227, 253, 449, 1403, 3427]), // 477
    (12, 1996, &[1, 1, 3, 1, 7, 3, 77, 143, 277, 779, 1499, 475]), // 478
    (12, 2013, &[1, 1, 1, 5, 11, 23, 87, 131, 393, 849, 193, 3189]), // 479
    (12, 2014, &[1, 3, 5, 11, 3, 3, 89, 9, 449, 243, 1501, 1739]), // 480
    (12, 2020, &[1, 3, 1, 9, 29, 29, 113, 15, 65, 611, 135, 3687]), // 481
    (13, 13, &[1, 1, 1, 9, 21, 19, 39, 151, 395, 501, 1339, 959, 2725]), // 482
    (13, 19, &[1, 3, 7, 1, 7, 35, 45, 33, 119, 225, 1631, 1695, 1459]), // 483
    (13, 26, &[1, 1, 1, 3, 25, 55, 37, 79, 167, 907, 1075, 271, 4059]), // 484
    (13, 41, &[1, 3, 5, 13, 5, 13, 53, 165, 437, 67, 1705, 3177, 8095]), // 485
    (13, 50, &[1, 3, 3, 13, 27, 57, 95, 55, 443, 245, 1945, 1725, 1929]), // 486
    (13, 55, &[1, 3, 1, 9, 5, 33, 109, 35, 99, 827, 341, 2401, 2411]), // 487
    (13, 69, &[1, 1, 5, 9, 7, 33, 43, 39, 87, 799, 635, 3481, 7159]), // 488
    (13, 70, &[1, 3, 1, 1, 31, 15, 45, 27, 337, 113, 987, 2065, 2529]), // 489
    (13, 79, &[1, 1, 5, 9, 5, 15, 105, 123, 479, 289, 1609, 2177, 4629]), // 490
    (13, 82, &[1, 3, 5, 11, 31, 47, 97, 87, 385, 195, 1041, 651, 3271]), // 491
    (13, 87, &[1, 1, 3, 7, 17, 3, 101, 55, 87, 629, 1687, 1387, 2745]), // 492
    (13, 93, &[1, 3, 5, 5, 7, 21, 9, 237, 313, 549, 1107, 117, 6183]), // 493
    (13, 94, &[1, 1, 3, 9, 9, 5, 55, 201, 487, 851, 1103, 2993, 4055]), // 494
    (13, 97, &[1, 1, 5, 9, 31, 19, 59, 7, 363, 381, 1167, 2057, 5715]), // 495
    (13, 100, &[1, 3, 3, 15, 23, 63, 19, 227, 387, 827, 487, 1049, 7471]), // 496
    (13, 112, &[1, 3, 1, 5, 23, 25, 61, 245, 363, 863, 963, 3583, 6475]), // 497
    (13, 121, &[1, 1, 5, 1, 5, 27, 81, 85, 275, 49, 235, 3291, 1195]), // 498
    (13, 134, &[1, 1, 5, 7, 23, 53, 85, 107, 511, 779, 1265, 1093, 7859]), // 499
    (13, 138, &[1, 3, 3, 1, 9, 21, 75, 219, 59, 485, 1739, 3845, 1109]), // 500
    (13, 148, &[1, 3, 5, 1, 13, 41, 19, 143, 293, 391, 2023, 1791, 4399]), // 501
    (13, 151, &[1, 3, 7, 15, 21, 13, 21, 195, 215, 413, 523, 2099, 2341]), // 502
    (13, 157, &[1, 1, 1, 3, 29, 51, 47, 57, 135, 575, 943, 1673, 541]), // 503
    (13, 161, &[1, 3, 5, 1, 9, 13, 113, 175, 447, 115, 657, 4077, 5973]), // 504
    (13, 179, &[1, 1, 1, 11, 17, 41, 37, 95, 297, 579, 911, 2207, 2387]), // 505
    (13, 181, &[1, 3, 5, 3, 23, 11, 23, 231, 93, 667, 711, 1563, 7961]), // 506
    (13, 188, &[1, 1, 7, 3, 17, 59, 13, 181, 141, 991, 1817, 457, 1711]), // 507
    (13, 196, &[1, 3, 3, 5, 31, 59, 81, 205, 245, 537, 1049, 997, 1815]), // 508
    (13, 203, &[1, 3, 7, 5, 17, 13, 9, 79, 17, 185, 5, 2211, 6263]), // 509
    (13, 206, &[1, 3, 7, 13, 7, 53, 61, 145, 13, 285, 1203, 947, 2933]), // 510
    (13, 223, &[1, 1, 7, 3, 31, 19, 69, 217, 47, 441, 1893, 673, 4451]), // 511
    (13, 224, &[1, 1, 1, 1, 25, 9, 23, 225, 385, 629, 603, 3747, 4241]), // 512
    (13, 227, &[1, 3, 1, 9, 5, 37, 31, 237, 431, 79, 1521, 459, 2523]), // 513
    (13, 230, &[1, 3, 7, 3, 9, 43, 105, 179, 5, 225, 799, 1777, 4893]), // 514
    (13, 239, &[1, 1, 3, 1, 29, 45, 29, 159, 267, 247, 455, 847, 3909]), // 515
    (13, 241, &[1, 1, 3, 7, 25, 21, 121, 57, 467, 275, 719, 1521, 7319]), // 516
    (13, 248, &[1, 3, 1, 3, 11, 35, 119, 123, 81, 979, 1187, 3623, 4293]), // 517
    (13, 253, &[1, 1, 1, 7, 15, 25, 121, 235, 25, 487, 873, 1787, 1977]), // 518
    (13, 268, &[1, 1, 1, 11, 3, 7, 17, 135, 345, 353, 383, 4011, 2573]), // 519
    (13, 274, &[1, 3, 7, 15, 27, 13, 97, 123, 65, 675, 951, 1285, 6559]), // 520
    (13, 283, &[1, 3, 7, 3, 7, 1, 71, 19, 325, 765, 337, 1197, 2697]), // 521
    (13, 286, &[1, 3, 5, 1, 31, 37, 11, 71, 169, 283, 83, 3801, 7083]), // 522
    (13, 289, &[1, 1, 3, 15, 17, 29, 83, 65, 275, 679, 1749, 4007, 7749]), // 523
    (13, 301, &[1, 1, 3, 1, 21, 11, 41, 95, 237, 361, 1819, 2783, 2383]), // 524
    (13, 302, &[1, 3, 7, 11, 29, 57, 111, 187, 465, 145, 605, 1987, 8109]), // 525
    (13, 316, &[1, 1, 3, 3, 19, 15, 55, 83, 357, 1001, 643, 1517, 6529]), // 526
    (13, 319, &[1, 3, 1, 5, 29, 35, 73, 23, 77, 619, 1523, 1725, 8145]), // 527
    (13, 324, &[1, 1, 5, 5, 19, 23, 7, 197, 449, 337, 717, 2921, 315]), // 528
    (13, 331, &[1, 3, 5, 9, 7, 63, 117, 97, 97, 813, 1925, 2817, 1579]), // 529
    (13, 333, &[1, 1, 1, 11, 31, 7, 25, 235, 231, 133, 1007, 1371, 1553]), // 530
    (13, 345, &[1, 1, 7, 5, 19, 7, 47, 171, 267, 243, 1331, 567, 6033]), // 531
    (13, 351, &[1, 1, 5, 1, 7, 49, 55, 89, 109, 735, 1455, 3193, 6239]), // 532
    (13, 358, &[1, 1, 1, 7, 1, 61, 9, 103, 3, 929, 1481, 2927, 2957]), // 533
    (13, 375, &[1, 1, 5, 13, 17, 21, 75, 49, 255, 1019, 1161, 2133, 1177]), // 534
    (13, 379, &[1, 3, 1, 3, 13, 15, 41, 247, 211, 409, 1163, 523, 2635]), // 535
    (13, 381, &[1, 3, 7, 7, 21, 59, 91, 149, 479, 391, 681, 2311, 6249]), // 536
    (13, 386, &[1, 1, 5, 11, 27, 53, 21, 211, 197, 815, 719, 1605, 255]), // 537
    (13, 403, &[1, 1, 3, 3, 9, 33, 59, 3, 323, 1, 101, 1135, 8105]), // 538
    (13, 405, &[1, 3, 3, 1, 29, 5, 17, 141, 51, 991, 841, 327, 3859]), // 539
    (13, 419, &[1, 3, 1, 5, 11, 19, 23, 89, 175, 173, 165, 2881, 1881]), // 540
    (13, 426, &[1, 1, 1, 15, 13, 51, 87, 39, 495, 611, 1341, 1531, 7029]), // 541
    (13, 428, &[1, 1, 3, 11, 13, 55, 75, 185, 57, 61, 1917, 2051, 5965]), // 542
    (13, 439, &[1, 1, 5, 5, 7, 53, 11, 217, 213, 933, 921, 3607, 5175]), // 543
    (13, 440, &[1, 3, 3, 5, 17, 53, 103, 251, 369, 781, 1319, 3717, 4439]), // 544
    (13, 446, &[1, 3, 5, 13, 1, 39, 25, 235, 321, 773, 251, 3111, 6397]), // 545
    (13, 451, &[1, 1, 7, 3, 31, 5, 25, 29, 325, 385, 1313, 127, 4705]), // 546
    (13, 454, &[1, 1, 5, 15, 15, 27, 15, 85, 239, 243, 1633, 3473, 2621]), // 547
    (13, 458, &[1, 3, 3, 3, 9, 19, 113, 13, 137, 165, 25, 2957, 7549]), // 548
    (13, 465, &[1, 3, 1, 3, 11, 21, 3, 97, 417, 183, 1205, 1437, 247]), // 549
    (13, 468, &[1, 1, 7, 3, 17, 21, 125, 55, 67, 387, 385, 2323, 887]), // 550
    (13, 472, &[1, 3, 5, 5, 29, 11, 103, 223, 233, 641, 133, 415, 1297]), // 551
    (13, 475, &[1, 3, 3, 11, 1, 9, 5, 189, 235, 1007, 1363, 3985, 889]), // 552
    (13, 477, &[1, 3, 7, 9, 23, 19, 19, 183, 269, 403, 1643, 3559, 5189]), // 553
    (13, 496, &[1, 3, 7, 3, 29, 45, 17, 69, 475, 149, 1291, 2689, 7625]), // 554
    (13, 502, &[1, 3, 7, 3, 27, 37, 41, 73, 253, 1001, 431, 1111, 7887]), // 555
    (13, 508, &[1, 1, 7, 5, 3, 7, 87, 143, 289, 495, 631, 3011, 6151]), // 556
    (13, 517, &[1, 1, 1, 13, 5, 45, 17, 167, 23, 975, 801, 1975, 6833]), // 557
    (13, 521, &[1, 3, 1, 11, 7, 21, 39, 23, 213, 429, 1301, 2059, 197]), // 558
    (13, 527, &[1, 3, 3, 15, 3, 57, 121, 133, 29, 711, 1961, 2497, 189]), // 559
    (13, 530, &[1, 1, 3, 5, 11, 55, 115, 137, 233, 673, 985, 2849, 5911]), // 560
    (13, 532, &[1, 1, 7, 15, 29, 45, 1, 241, 329, 323, 925, 2821, 3331]), // 561
    (13, 542, &[1, 1, 5, 7, 13, 31, 81, 105, 199, 145, 195, 1365, 5119]), // 562
    (13, 552, &[1, 3, 7, 11, 3, 55, 11, 31, 117, 343, 1265, 1837, 2451]), // 563
    (13, 555, &[1, 1, 3, 7, 29, 57, 61, 179, 429, 591, 177, 1945, 2159]), // 564
    (13, 560, &[1, 3, 5, 11, 23, 49, 101, 137, 339, 323, 1035, 1749, 7737]), // 565
    (13, 566, &[1, 3, 1, 13, 21, 35, 55, 79, 19, 269, 1055, 2651, 7083]), // 566
    (13, 575, &[1, 3, 3, 11, 9, 9, 95, 167, 437, 361, 1185, 4083, 603]), // 567
    (13, 577, &[1, 1, 1, 7, 31, 61, 77, 65, 489, 657, 691, 2423, 4147]), // 568
    (13, 589, &[1, 3, 5, 7, 21, 37, 87, 191, 311, 453, 2013, 829, 2619]), // 569
    (13, 590, &[1, 1, 5, 9, 17, 47, 35, 101, 5, 813, 1157, 1279, 7365]), // 570
    (13, 602, &[1, 1, 5, 3, 11, 35, 113, 199, 369, 721, 901, 1471, 7801]), // 571
    (13, 607, &[1, 3, 1, 5, 9, 61, 83, 157, 391, 739, 1957, 2123, 4341]), // 572
    (13, 608, &[1, 3, 5, 11, 19, 19, 111, 225, 383, 219, 997, 717, 7505]), // 573
    (13, 611, &[1, 3, 1, 11, 13, 63, 35, 127, 209, 831, 501, 3017, 3507]), // 574
    (13, 613, &[1, 3, 7, 9, 29, 7, 11, 163, 81, 563, 1445, 3215, 6377]), // 575
    (13, 625, &[1, 3, 7, 11, 25, 3, 39, 195, 491, 45, 839, 4021, 4899]), // 576
    (13, 644, &[1, 3, 7, 15, 13, 5, 67, 143, 117, 505, 1281, 3679, 5695]), // 577
    (13, 651, &[1, 3, 7, 9, 9, 19, 21, 221, 147, 763, 683, 2211, 589]), // 578
    (13, 654, &[1, 1, 3, 5, 21, 47, 53, 109, 299, 807, 1153, 1209, 7961]), // 579
    (13, 656, &[1, 3, 7, 11, 9, 31, 45, 43, 505, 647, 1127, 2681, 4917]), // 580
    (13, 662, &[1, 1, 5, 15, 31, 41, 63, 113, 399, 727, 673, 2587, 5259]), // 581
    (13, 668, &[1, 1, 1, 13, 17, 53, 35, 99, 57, 243, 1447, 1919, 2831]), // 582
    (13, 681, &[1, 3, 7, 11, 23, 51, 13, 9, 49, 449, 997, 3073, 4407]), // 583
    (13, 682, &[1, 3, 5, 7, 23, 33, 89, 41, 415, 53, 697, 1113, 1489]), // 584
    (13, 689, &[1, 1, 3, 7, 1, 13, 29, 13, 255, 749, 77, 3463, 1761]), // 585
    (13, 696, &[1, 3, 3, 7, 13, 15, 93, 191, 309, 869, 739, 1041, 3053]), // 586
    (13, 699, &[1, 3, 5, 13, 5, 19, 109, 211, 347, 839, 893, 2947, 7735]), // 587
    (13, 707, &[1, 3, 1, 13, 27, 3, 119, 157, 485, 99, 1703, 3895, 573]), // 588
    (13, 709, &[1, 3, 7, 11, 1, 23, 123, 105, 31, 359, 275, 1775, 3685]), // 589
    (13, 714, &[1, 3, 3, 5, 27, 11, 125, 3, 413, 199, 2043, 2895, 2945]), // 590
    (13, 716, &[1, 3, 3, 3, 15, 49, 121, 159, 233, 543, 193, 4007, 321]), // 591
    (13, 719, &[1, 1, 3, 5, 9, 47, 87, 1, 51, 1011, 1595, 2239, 6467]), // 592
    (13, 727, &[1, 3, 7, 9, 1, 33, 87, 137, 469, 749, 1413, 805, 6817]), // 593
    (13, 734, &[1, 3, 1, 13, 19, 45, 95, 227, 29, 677, 1275, 3395, 4451]), // 594
    (13, 738, &[1, 1, 7, 5, 7, 63, 33, 71, 443, 561, 1311, 3069, 6943]), // 595
    (13, 743, &[1, 1, 1, 13, 9, 37, 23, 69, 13, 415, 1479, 1197, 861]), // 596
    (13, 747, &[1, 3, 3, 13, 27, 21, 13, 233, 105, 777, 345, 2443, 1105]), // 597
    (13, 757, &[1, 1, 7, 11, 23, 13, 21, 147, 221, 549, 73, 2729, 6279]), // 598
    (13, 769, &[1, 1, 7, 7, 25, 27, 15, 45, 227, 39, 75, 1191, 3563]), // 599
    (13, 770, &[1, 1, 5, 7, 13, 49, 99, 167, 227, 13, 353, 1047, 8075]), // 600
    (13, 776, &[1, 1, 3, 13, 31, 9, 27, 7, 461, 737, 1559, 3243, 53]), // 601
    (13, 790, &[1, 3, 1, 1, 21, 41, 97, 165, 171, 821, 587, 2137, 2293]), // 602
    (13, 799, &[1, 3, 1, 11, 17, 41, 29, 187, 87, 599, 1467, 1395, 5931]), // 603
    (13, 805, &[1, 1, 1, 9, 9, 49, 89, 205, 409, 453, 61, 1923, 1257]), // 604
    (13, 809, &[1, 3, 7, 3, 9, 43, 89, 143, 431, 83, 1243, 1795, 3599]), // 605
    (13, 812, &[1, 3, 5, 13, 3, 25, 59, 219, 43, 223, 797, 2651, 6015]), // 606
    (13, 820, &[1, 1, 5, 15, 7, 55, 65, 207, 213, 311, 1287, 1269, 6467]), // 607
    (13, 827, &[1, 3, 7, 11, 21, 57, 31, 183, 351, 857, 911, 1683, 7155]), // 608
    (13, 829, &[1, 3, 5, 11, 27, 1, 21, 47, 387, 383, 1593, 115, 3805]), // 609
    (13, 835, &[1, 3, 1, 1, 13, 23, 87, 173, 181, 619, 1653, 3931, 6073]), // 610
    (13, 841, &[1, 1, 7, 5, 17, 43, 37, 61, 307, 621, 1785, 55, 115]), // 611
    (13, 844, &[1, 3, 7, 15, 25, 61, 123, 15, 237, 671, 1473, 467, 1907]), // 612
    (13, 856, &[1, 1, 7, 5, 29, 57, 75, 237, 85, 699, 159, 3577, 4771]), // 613
    (13, 859, &[1, 1, 1, 11, 25, 19, 51, 1, 147, 31, 895, 2617, 625]), // 614
    (13, 862, &[1, 3, 7, 5, 29, 15, 115, 175, 395, 391, 1141, 1827, 1181]), // 615
    (13, 865, &[1, 3, 5, 7, 17, 7, 11, 193, 89, 243, 561, 3787, 4551]), // 616
    (13, 885, &[1, 3, 1, 11, 7, 57, 7, 125, 403, 947, 1261, 409, 8083]), // 617
    (13, 890, &[1, 1, 5, 13, 21, 63, 115, 233, 231, 921, 1747, 3635, 2519]), // 618
    (13, 905, &[1, 1, 5, 11, 3, 27, 15, 91, 505, 591, 1451, 3881, 2997]), // 619
    (13, 916, &[1, 1, 3, 11, 21, 9, 109, 153, 317, 533, 593, 3967, 2797]), // 620
    (13, 925, &[1, 3, 3, 13, 9, 57, 121, 245, 219, 867, 967, 791, 7095]), // 621
    (13, 935, &[1, 1, 1, 9, 29, 21, 99, 35, 375, 959, 329, 4087, 7171]), // 622
    (13, 939, &[1, 1, 1, 9, 11, 17, 17, 97, 89, 135, 631, 3809, 3253]), // 623
    (13, 942, &[1, 1, 1, 15, 21, 51, 91, 249, 459, 801, 757, 2353, 2033]), // 624
    (13, 949, &[1, 3, 5, 9, 23, 29, 77, 53, 399, 767, 1817, 2171, 1629]), // 625
    (13, 953, &[1, 1, 3, 5, 29, 5, 43, 121, 17, 859, 1479, 3785, 6641]), // 626
    (13, 956, &[1, 1, 3, 7, 7, 61, 45, 109, 371, 833, 91, 153, 4553]), // 627
    (13, 961, &[1, 1, 3, 11, 7, 55, 81, 123, 389, 139, 1933, 891, 1789]), // 628
    (13, 968, &[1, 3, 7, 15, 25, 17, 93, 165, 503, 717, 1553, 1475, 1627]), // 629
    (13, 976, &[1, 1, 1, 13, 13, 63, 13, 225, 357, 571, 33, 4073, 3795]), // 630
    (13, 988, &[1, 1, 3, 11, 1, 31, 107, 145, 407, 961, 501, 2987, 103]), // 631
    (13, 995, &[1, 1, 7, 1, 23, 63, 49, 193, 173, 281, 25, 2465, 5927]), // 632
    (13, 997, &[1, 1, 7, 1, 1, 1, 85, 77, 273, 693, 349, 1239, 4503]), // 633
    (13, 1007, &[1, 1, 5, 11, 7, 61, 9, 121, 25, 357, 1443, 405, 7827]), // 634
    (13, 1015, &[1, 1, 7, 13, 11, 53, 11, 207, 145, 211, 1703, 1081, 2117]), // 635
    (13, 1016, &[1, 1, 3, 11, 27, 23, 19, 9, 297, 279, 1481, 2273, 6387]), // 636
    (13, 1027, &[1, 3, 3, 5, 15, 45, 3, 41, 305, 87, 1815, 3461, 5349]), // 637
    (13, 1036, &[1, 3, 3, 13, 9, 37, 79, 125, 259, 561, 1087, 4091, 793]), // 638
    (13, 1039, &[1, 3, 5, 7, 31, 55, 7, 145, 347, 929, 589, 2783, 5905]), // 639
    (13, 1041, &[1, 1, 7, 15, 3, 25, 1, 181, 13, 243, 653, 2235, 7445]), // 640
    (13, 1048, &[1, 3, 5, 5, 17, 53, 65, 7, 33, 583, 1363, 1313, 2319]), // 641
    (13, 1053, &[1, 3, 3, 7, 27, 47, 97, 201, 187, 321, 63, 1515, 7917]), // 642
    (13, 1054, &[1, 1, 3, 5, 23, 9, 3, 165, 61, 19, 1789, 3783, 3037]), // 643
    (13, 1058, &[1, 3, 1, 13, 15, 43, 125, 191, 67, 273, 1551, 2227, 5253]), // 644
    (13, 1075, &[1, 1, 1, 13, 25, 53, 107, 33, 299, 249, 1475, 2233, 907]), // 645
    (13, 1082, &[1, 3, 5, 1, 23, 37, 85, 17, 207, 643, 665, 2933, 5199]), // 646
    (13, 1090, &[1, 1, 7, 7, 25, 57, 59, 41, 15, 751, 751, 1749, 7053]), // 647
    (13, 1109, &[1, 3, 3, 1, 13, 25, 127, 93, 281, 613, 875, 2223, 6345]), // 648
    (13, 1110, &[1, 1, 5, 3, 29, 55, 79, 249, 43, 317, 533, 995, 1991]), // 649
    (13, 1119, &[1, 3, 3, 15, 17, 49, 79, 31, 193, 233, 1437, 2615, 819]), // 650
    (13, 1126, &[1, 1, 5, 15, 25, 3, 123, 145, 377, 9, 455, 1191, 3953]), // 651
    (13, 1130, &[1, 3, 5, 3, 15, 19, 41, 231, 81, 393, 3, 19, 2409]), // 652
    (13, 1135, &[1, 1, 3, 1, 27, 43, 113, 179, 7, 853, 947, 2731, 297]), // 653
    (13, 1137, &[1, 1, 1, 11, 29, 39, 53, 191, 443, 689, 529, 3329, 7431]), // 654
    (13, 1140, &[1, 3, 7, 5, 3, 29, 19, 67, 441, 113, 949, 2769, 4169]), // 655
    (13, 1149, &[1, 3, 5, 11, 11, 55, 85, 169, 215, 815, 803, 2345, 3967]), // 656
    (13, 1156, &[1, 1, 7, 9, 5, 45, 111, 5, 419, 375, 303, 1725, 4489]), // 657
    (13, 1159, &[1, 3, 5, 15, 29, 43, 79, 19, 23, 417, 381, 541, 4923]), // 658
    (13, 1160, &[1, 1, 3, 15, 3, 31, 117, 39, 117, 305, 1227, 1223, 143]), // 659
    (13, 1165, &[1, 1, 5, 9, 5, 47, 87, 239, 181, 353, 1561, 3313, 1921]), // 660
    (13, 1173, &[1, 3, 3, 1, 3, 15, 53, 221, 441, 987, 1997, 2529, 8059]), // 661
    (13, 1178, &[1, 1, 7, 11, 15, 57, 111, 139, 137, 883, 1881, 2823, 5661]), // 662
    (13, 1183, &[1, 3, 5, 5, 21, 11, 5, 13, 27, 973, 587, 1331, 1373]), // 663
    (13, 1184, &[1, 1, 7, 11, 29, 51, 93, 29, 217, 221, 55, 2477, 1979]), // 664
    (13, 1189, &[1, 3, 3, 13, 3, 11, 49, 75, 379, 371, 1441, 793, 7633]), // 665
    (13, 1194, &[1, 1, 1, 13, 19, 45, 89, 249, 91, 649, 1695, 915, 5619]), // 666
    (13, 1211, &[1, 3, 1, 7, 7, 29, 1, 77, 313, 895, 519, 771, 295]), // 667
    (13, 1214, &[1, 3, 1, 15, 5, 3, 1, 57, 331, 109, 485, 2853, 6831]), // 668
    (13, 1216, &[1, 1, 1, 15, 17, 3, 35, 99, 245, 971, 839, 2509, 2803]), // 669
    (13, 1225, &[1, 3, 3, 3, 9, 37, 57, 251, 325, 317, 529, 1313, 6379]), // 670
    (13, 1231, &[1, 1, 1, 15, 25, 59, 1, 119, 95, 15, 795, 2375, 6463]), // 671
    (13, 1239, &[1, 3, 1, 5, 1, 49, 117, 21, 47, 179, 863, 85, 1669]), // 672
    (13, 1243, &[1, 3, 7, 3, 9, 37, 19, 221, 455, 973, 571, 1427, 817]), // 673
    (13, 1246, &[1, 1, 1, 15, 17, 9, 67, 213, 127, 887, 1299, 2913, 7451]), // 674
    (13, 1249, &[1, 3, 1, 13, 27, 27, 41, 43, 171, 623, 691, 391, 4885]), // 675
    (13, 1259, &[1, 3, 1, 13, 17, 17, 123, 239, 143, 227, 1151, 519, 6543]), // 676
    (13, 1273, &[1, 3, 7, 5, 7, 63, 97, 39, 101, 555, 1057, 381, 7891]), // 677
    (13, 1274, &[1, 3, 5, 1, 3, 27, 85, 129, 161, 875, 1945, 3541, 695]), // 678
    (13, 1281, &[1, 3, 3, 5, 21, 59, 25, 183, 35, 25, 987, 1459, 181]), // 679
    (13, 1287, &[1, 3, 5, 13, 1, 15, 127, 237, 349, 337, 1491, 2383, 7811]), // 680
    (13, 1294, &[1, 3, 5, 5, 31, 5, 109, 51, 409, 733, 1395, 3207, 6049]), // 681
    (13, 1296, &[1, 1, 5, 7, 13, 35, 113, 25, 263, 389, 299, 2521, 1783]), // 682
    (13, 1305, &[1, 3, 7, 11, 15, 47, 97, 73, 55, 75, 113, 2695, 1023]), // 683
    (13, 1306, &[1, 3, 1, 1, 3, 13, 69, 211, 289, 483, 1335, 787, 677]), // 684
    (13, 1318, &[1, 1, 3, 3, 17, 7, 37, 77, 505, 137, 1113, 345, 2975]), // 685
    (13, 1332, &[1, 1, 1, 13, 3, 11, 95, 199, 453, 109, 479, 3725, 239]), // 686
    (13, 1335, &[1, 1, 7, 15, 19, 53, 3, 145, 359, 863, 347, 3833, 3043]), // 687
    (13, 1336, &[1, 1, 7, 15, 25, 63, 127, 129, 125, 195, 155, 2211, 8153]), // 688
    (13, 1341, &[1, 1, 7, 13, 9, 49, 121, 115, 73, 119, 1851, 727, 47]), // 689
    (13, 1342, &[1, 3, 3, 13, 13, 11, 71, 7, 45, 591, 133, 2407, 5563]), // 690
    (13, 1362, &[1, 1, 1, 13, 23, 29, 87, 89, 501, 71, 1759, 1119, 687]), // 691
    (13, 1364, &[1, 1, 7, 7, 13, 7, 13, 183, 53, 951, 1877, 3991, 6771]), // 692
    (13, 1368, &[1, 3, 7, 11, 7, 1, 27, 47, 61, 21, 919, 961, 1091]), // 693
    (13, 1378, &[1, 3, 5, 5, 1, 27, 1, 5, 63, 157, 1297, 1049, 5893]), // 694
    (13, 1387, &[1, 3, 7, 9, 19, 33, 17, 133, 425, 797, 1721, 153, 119]), // 695
    (13, 1389, &[1, 3, 3, 7, 13, 37, 1, 215, 509, 1003, 61, 2353, 7511]), // 696
    (13, 1397, &[1, 1, 7, 1, 29, 19, 31, 79, 199, 555, 1209, 1603, 6089]), // 697
    (13, 1401, &[1, 3, 1, 1, 5, 31, 111, 127, 333, 429, 1863, 3925, 5411]), // 698
    (13, 1408, &[1, 1, 7, 5, 5, 5, 123, 191, 47, 993, 269, 4051, 2111]), // 699
    (13, 1418, &[1, 1, 5, 15, 1, 9, 87, 5, 47, 463, 865, 1813, 7357]), // 700
    (13, 1425, &[1, 3, 1, 3, 23, 63, 123, 83, 511, 777, 63, 1285, 4537]), // 701
    (13, 1426, &[1, 3, 3, 7, 27, 25, 31, 65, 441, 529, 1815, 1893, 323]), // 702
    (13, 1431, &[1, 3, 7, 5, 11, 19, 7, 5, 397, 811, 755, 2883, 4217]), // 703
    (13, 1435, &[1, 3, 1, 13, 9, 21, 13, 7, 271, 539, 1769, 3243, 5325]), // 704
    (13, 1441, &[1, 1, 7, 1, 31, 13, 47, 131, 181, 457, 1559, 2663, 6653]), // 705
    (13, 1444, &[1, 3, 3, 7, 29, 55, 25, 203, 419, 91, 437, 1159, 5691]), // 706
    (13, 1462, &[1, 1, 3, 13, 29, 19, 71, 217, 337, 329, 501, 939, 2205]), // 707
    (13, 1471, &[1, 1, 3, 1, 1, 27, 17, 201, 97, 285, 1269, 4043, 2207]), // 708
    (13, 1474, &[1, 1, 1, 1, 3, 41, 13, 199, 141, 129, 1515, 3129, 5969]), // 709
    (13, 1483, &[1, 3, 3, 9, 3, 17, 119, 41, 271, 933, 877, 701, 2197]), // 710
    (13, 1485, &[1, 1, 1, 7, 15, 47, 3, 195, 115, 821, 725, 843, 6071]), // 711
    (13, 1494, &[1, 3, 5, 15, 17, 33, 85, 65, 297, 571, 1123, 2743, 5727]), // 712
    (13, 1497, &[1, 1, 5, 11, 27, 15, 37, 235, 415, 293, 1439, 2739, 4171]), // 713
    (13, 1516, &[1, 3, 7, 7, 1, 55, 71, 35, 307, 11, 401, 1881, 933]), // 714
    (13, 1522, &[1, 3, 1, 11, 21, 37, 3, 177, 119, 339, 559, 3991, 3437]), // 715
    (13, 1534, &[1, 3, 3, 9, 17, 17, 97, 119, 301, 169, 157, 3267, 2261]), // 716
    (13, 1543, &[1, 3, 3, 9, 29, 3, 111, 101, 355, 869, 375, 2609, 7377]), // 717
    (13, 1552, &[1, 3, 5, 9, 7, 21, 123, 99, 343, 693, 1927, 1605, 4923]), // 718
    (13, 1557, &[1, 1, 3, 5, 13, 31, 99, 17, 75, 385, 1539, 1553, 7077]), // 719
    (13, 1558, &[1, 3, 3, 5, 31, 35, 107, 11, 407, 1019, 1317, 3593, 7203]), // 720
    (13, 1567, &[1, 3, 3, 13, 17, 33, 99, 245, 401, 957, 157, 1949, 1571]), // 721
    (13, 1568, &[1, 3, 1, 11, 27, 15, 11, 109, 429, 307, 1911, 2701, 861]), // 722
    (13, 1574, &[1, 1, 5, 13, 13, 35, 55, 255, 311, 957, 1803, 2673, 5195]), // 723
    (13, 1592, &[1, 1, 1, 11, 19, 3, 89, 37, 211, 783, 1355, 3567, 7135]), // 724
    (13, 1605, &[1, 1, 5, 5, 21, 49, 79, 17, 509, 331, 183, 3831, 855]), // 725
    (13, 1606, &[1, 3, 7, 5, 29, 19, 85, 109, 105, 523, 845, 3385, 7477]), // 726
    (13, 1610, &[1, 1, 1, 7, 25, 17, 125, 131, 53, 757, 253, 2989, 2939]), // 727
    (13, 1617, &[1, 3, 3, 9, 19, 23, 105, 39, 351, 677, 211, 401, 8103]), // 728
    (13, 1623, &[1, 3, 5, 1, 5, 11, 17, 3, 405, 469, 1569, 2865, 3133]), // 729
    (13, 1630, &[1, 1, 3, 13, 15, 5, 117, 179, 139, 145, 477, 1137, 2537]), // 730
    (13, 1634, &[1, 1, 7, 9, 5, 21, 9, 93, 211, 963, 1207, 3343, 4911]), // 731
    (13, 1640, &[1, 1, 1, 9, 13, 43, 17, 53, 81, 793, 1571, 2523, 3683]), // 732
    (13, 1643, &[1, 3, 3, 13, 25, 21, 5, 59, 489, 987, 1941, 171, 6009]), // 733
    (13, 1648, &[1, 3, 3, 7, 1, 39, 89, 171, 403, 467, 1767, 3423, 2791]), // 734
    (13, 1651, &[1, 1, 3, 9, 19, 49, 91, 125, 163, 1013, 89, 2849, 6785]), // 735
    (13, 1653, &[1, 1, 5, 9, 9, 11, 15, 241, 43, 297, 1719, 1541, 1821]), // 736
    (13, 1670, &[1, 3, 7, 15, 29, 23, 103, 239, 191, 33, 1043, 3649, 6579]), // 737
    (13, 1676, &[1, 3, 3, 9, 21, 51, 123, 55, 223, 645, 1463, 4021, 5891]), // 738
    (13, 1684, &[1, 1, 5, 7, 3, 41, 27, 235, 391, 303, 2021, 3187, 7607]), // 739
    (13, 1687, &[1, 1, 1, 9, 5, 49, 49, 29, 377, 251, 1887, 1017, 1301]), // 740
    (13, 1691, &[1, 1, 3, 3, 13, 41, 27, 47, 223, 23, 517, 3227, 6731]), // 741
    (13, 1693, &[1, 1, 7, 1, 31, 25, 47, 9, 511, 623, 2047, 1263, 1511]), // 742
    (13, 1698, &[1, 1, 3, 15, 15, 23, 53, 1, 261, 595, 85, 241, 7047]), // 743
    (13, 1709, &[1, 3, 3, 11, 17, 5, 81, 73, 149, 781, 2035, 3163, 4247]), // 744
    (13, 1715, &[1, 3, 7, 7, 29, 59, 49, 79, 397, 901, 1105, 2191, 6277]), // 745
    (13, 1722, &[1, 3, 3, 11, 13, 27, 25, 173, 107, 73, 1265, 585, 5251]), // 746
    (13, 1732, &[1, 1, 7, 15, 29, 23, 73, 229, 235, 887, 1469, 4073, 2591]), // 747
    (13, 1735, &[1, 1, 3, 9, 17, 15, 83, 173, 207, 879, 1701, 1509, 11]), // 748
    (13, 1747, &[1, 1, 3, 5, 5, 37, 65, 161, 39, 421, 1153, 2007, 5355]), // 749
    (13, 1749, &[1, 1, 7, 11, 23, 37, 5, 11, 9, 499, 17, 157, 5747]), // 750
    (13, 1754, &[1, 3, 7, 13, 25, 9, 49, 7, 39, 945, 1349, 1759, 1441]), // 751
    (13, 1777, &[1, 1, 5, 3, 21, 15, 113, 81, 265, 837, 333, 3625, 6133]), // 752
    (13, 1784, &[1, 3, 1, 11, 13, 27, 73, 109, 297, 327, 299, 3253, 6957]), // 753
    (13, 1790, &[1, 1, 3, 13, 19, 39, 123, 73, 65, 5, 1061, 2187, 5055]), // 754
    (13, 1795, &[1, 1, 3, 1, 11, 31, 21, 115, 453, 857, 711, 495, 549]), // 755
    (13, 1801, &[1, 3, 7, 7, 15, 29, 79, 103, 47, 713, 1735, 3121, 6321]), // 756
    (13, 1802, &[1, 1, 5, 5, 29, 9, 97, 33, 471, 705, 329, 1501, 1349]), // 757
    (13, 1812, &[1, 3, 3, 1, 21, 9, 111, 209, 71, 47, 491, 2143, 1797]), // 758
    (13, 1828, &[1, 3, 3, 3, 11, 39, 21, 135, 445, 259, 607, 3811, 5449]), // 759
    (13, 1831, &[1, 1, 7, 9, 11, 25, 113, 251, 395, 317, 317, 91, 1979]), // 760
    (13, 1837, &[1, 3, 1, 9, 3, 21, 103, 133, 389, 943, 1235, 1749, 7063]), // 761
    (13, 1838, &[1, 1, 3, 7, 1, 11, 5, 15, 497, 477, 479, 3079, 6969]), // 762
    (13, 1840, &[1, 1, 3, 3, 15, 39, 105, 131, 475, 465, 181, 865, 3813]), // 763
    (13, 1845, &[1, 1, 7, 9, 19, 63, 123, 131, 415, 525, 457, 2471, 3135]), // 764
    (13, 1863, &[1, 3, 7, 15, 25, 35, 123, 45, 341, 805, 485, 4049, 7065]), // 765
    (13, 1864, &[1, 1, 1, 5, 29, 9, 47, 227, 51, 867, 1873, 1593, 2271]), // 766
    (13, 1867, &[1, 1, 7, 15, 31, 9, 71, 117, 285, 711, 837, 1435, 6275]), // 767
    (13, 1870, &[1, 3, 1, 1, 5, 19, 79, 25, 301, 415, 1871, 645, 3251]), // 768
    (13, 1877, &[1, 3, 1, 3, 17, 51, 99, 185, 447, 43, 523, 219, 429]), // 769
    (13, 1881, &[1, 3, 1, 13, 29, 13, 51, 93, 7, 995, 757, 3017, 6865]), // 770
    (13, 1884, &[1, 1, 3, 15, 7, 25, 75, 17, 155, 981, 1231, 1229, 1995]), // 771
    (13, 1903, &[1, 3, 5, 3, 27, 45, 71, 73, 225, 763, 377, 1139, 2863]), // 772
    (13, 1917, &[1, 1, 3, 1, 1, 39, 69, 113, 29, 371, 1051, 793, 3749]), // 773
    (13, 1918, &[1, 1, 3, 13, 23, 61, 27, 183, 307, 431, 1345, 2757, 4031]), // 774
    (13, 1922, &[1, 3, 7, 5, 5, 59, 117, 197, 303, 721, 877, 723, 1601]), // 775
    (13, 1924, &[1, 3, 5, 1, 27, 33, 99, 237, 485, 711, 665, 3077, 5105]), // 776
    (13, 1928, &[1, 1, 3, 1, 13, 9, 103, 201, 23, 951, 2029, 165, 2093]), // 777
    (13, 1931, &[1, 3, 5, 13, 5, 29, 55, 85, 221, 677, 611, 3613, 4567]), // 778
    (13, 1951, &[1, 1, 1, 1, 7, 61, 9, 233, 261, 561, 953, 4023, 2443]), // 779
    (13, 1952, &[1, 3, 3, 13, 1, 17, 103, 71, 223, 213, 833, 1747, 6999]), // 780
    (13, 1957, &[1, 3, 5, 15, 25, 53, 57, 187, 25, 695, 1207, 4089, 2877]), // 781
    (13, 1958, &[1, 1, 7, 1, 7, 31, 87, 129, 493, 519, 1555, 1155, 4637]), // 782
    (13, 1964, &[1, 1, 1, 15, 21, 17, 23, 29, 19, 255, 927, 1791, 3093]), // 783
    (13, 1967, &[1, 1, 3, 9, 17, 33, 95, 129, 175, 461, 287, 2633, 2325]), // 784
    (13, 1970, &[1, 3, 5, 7, 23, 19, 63, 209, 249, 583, 1373, 2039, 2225]), // 785
    (13, 1972, &[1, 3, 3, 5, 5, 19, 79, 241, 459, 355, 1455, 3313, 3639]), // 786
    (13, 1994, &[1, 1, 7, 9, 21, 41, 97, 119, 129, 769, 1541, 3495, 7741]), // 787
    (13, 2002, &[1, 1, 7, 11, 9, 29, 35, 255, 141, 937, 1763, 41, 1393]), // 788
    (13, 2007, &[1, 3, 7, 1, 13, 51, 61, 157, 177, 847, 1829, 3539, 285]), // 789
    (13, 2008, &[1, 1, 1, 15, 21, 13, 9, 55, 397, 19, 1495, 1255, 7235]), // 790
    (13, 2023, &[1, 1, 7, 7, 25, 37, 53, 237, 319, 197, 269, 1205, 1485]), // 791
    (13, 2030, &[1, 1, 5, 15, 23, 17, 35, 247, 323, 807, 233, 3681, 4407]), // 792
    (13, 2035, &[1, 1, 3, 7, 9, 59, 85, 105, 493, 763, 1639, 391, 1451]), // 793
    (13, 2038, &[1, 3, 3, 9, 15, 33, 5, 253, 129, 625, 1527, 2793, 6057]), // 794
    (13, 2042, &[1, 3, 1, 1, 7, 47, 21, 161, 235, 83, 397, 3563, 5953]), // 795
    (13, 2047, &[1, 3, 7, 11, 3, 41, 25, 117, 375, 779, 1297, 3715, 8117]), // 796
    (13, 2051, &[1, 1, 3, 7, 31, 19, 103, 173, 475, 189, 2035, 2921, 1107]), // 797
    (13, 2058, &[1, 1, 7, 3, 25, 7, 93, 255, 307, 113, 1893, 2233, 6919]), // 798
    (13, 2060, &[1, 3, 5, 15, 9, 57, 79, 143, 165, 5, 1389, 193, 693]), // 799
    (13, 2071, &[1, 3, 5, 1, 29, 45, 91, 49, 189, 461, 439, 1283, 7835]), // 800
    (13, 2084, &[1, 1, 3, 13, 11, 61, 41, 231, 373, 695, 395, 915, 5393]), // 801
    (13, 2087, &[1, 3, 7, 11, 5, 51, 67, 53, 483, 95, 1943, 247, 5653]), // 802
    (13, 2099, &[1, 3, 7, 5, 5, 57, 45, 235, 137, 793, 1069, 1661, 1557]), // 803
    (13, 2108, &[1, 3, 5, 3, 25, 55, 103, 177, 81, 861, 1151, 143, 7655]), // 804
    (13, 2111, &[1, 1, 3, 1, 21, 41, 67, 131, 253, 431, 1269, 3181, 3429]), // 805
    (13, 2120, &[1, 3, 1, 1, 21, 7, 77, 221, 257, 663, 71, 2949, 2481]), // 806
    (13, 2128, &[1, 3, 5, 3, 3, 23, 45, 107, 299, 739, 1013, 3, 3165]), // 807
    (13, 2138, &[1, 1, 5, 1, 3, 37, 109, 37, 243, 983, 1221, 1691, 3869]), // 808
    (13, 2143, &[1, 1, 5, 5, 31, 7, 5, 193, 397, 867, 1495, 3435, 7441]), // 809
    (13, 2144, &[1, 1, 1, 1, 17, 59, 97, 233, 389, 597, 1013, 1631, 483]), // 810
    (13, 2153, &[1, 1, 1, 11, 7, 41, 107, 53, 111, 125, 1513, 1921, 7647]), // 811
    (13, 2156, &[1, 3, 3, 3, 31, 29, 117, 3, 365, 971, 1139, 2123, 5913]), // 812
    (13, 2162, &[1, 1, 1, 13, 23, 3, 1, 167, 475, 639, 1811, 3841, 3081]), // 813
    (13, 2167, &[1, 1, 5, 3, 5, 47, 65, 123, 275, 783, 95, 119, 7591]), // 814
    (13, 2178, &[1, 3, 1, 15, 13, 33, 93, 237, 467, 431, 705, 4013, 4035]), // 815
    (13, 2183, &[1, 3, 5, 1, 19, 7, 101, 231, 155, 737, 1381, 3343, 2051]), // 816
    (13, 2202, &[1, 1, 5, 9, 15, 49, 45, 163, 433, 765, 2031, 201, 2589]), // 817
    (13, 2211, &[1, 3, 7, 9, 19, 41, 31, 89, 93, 623, 105, 745, 4409]), // 818
    (13, 2214, &[1, 1, 5, 1, 11, 45, 127, 85, 389, 439, 829, 477, 7965]), // 819
    (13, 2223, &[1, 3, 3, 15, 13, 41, 1, 207, 435, 585, 311, 1725, 2737]), // 820
    (13, 2225, &[1, 3, 3, 3, 13, 49, 21, 31, 197, 799, 1411, 2959, 7133]), // 821
    (13, 2232, &[1, 3, 1, 3, 7, 43, 9, 141, 133, 579, 1059, 93, 957]), // 822
    (13, 2237, &[1, 3, 7, 1, 15, 51, 23, 213, 381, 851, 699, 2261, 3419]), // 823
    (13, 2257, &[1, 3, 5, 9, 25, 35, 67, 141, 35, 409, 1423, 365, 1645]), // 824
    (13, 2260, &[1, 3, 3, 11, 15, 33, 27, 181, 93, 87, 1761, 3511, 1353]), // 825
    (13, 2267, &[1, 3, 5, 3, 25, 63, 111, 137, 321, 819, 705, 1547, 7271]), // 826
    (13, 2274, &[1, 3, 1, 1, 5, 57, 99, 59, 411, 757, 1371, 3953, 3695]), // 827
    (13, 2276, &[1, 3, 5, 11, 11, 21, 25, 147, 239, 455, 709, 953, 7175]), // 828
    (13, 2285, &[1, 3, 3, 15, 5, 53, 91, 205, 341, 63, 723, 1565, 7135]), // 829
    (13, 2288, &[1, 1, 7, 15, 11, 21, 99, 79, 63, 593, 2007, 3629, 5271]), // 830
    (13, 2293, &[1, 3, 3, 1, 9, 21, 45, 175, 453, 435, 1855, 2649, 6959]), // 831
    (13, 2294, &[1, 1, 3, 15, 15, 33, 121, 121, 251, 431, 1127, 3305, 4199]), // 832
    (13, 2297, &[1, 1, 1, 9, 31, 15, 71, 29, 345, 391, 1159, 2809, 345]), // 833
    (13, 2303, &[1, 3, 7, 1, 23, 29, 95, 151, 327, 727, 647, 1623, 2971]), // 834
    (13, 2308, &[1, 1, 7, 7, 9, 29, 79, 91, 127, 909, 1293, 1315, 5315]), // 835
    (13, 2311, &[1, 1, 5, 11, 13, 37, 89, 73, 149, 477, 1909, 3343, 525]), // 836
    (13, 2318, &[1, 3, 5, 7, 5, 59, 55, 255, 223, 459, 2027, 237, 4205]), // 837
    (13, 2323, &[1, 1, 1, 7, 27, 11, 95, 65, 325, 835, 907, 3801, 3787]), // 838
    (13, 2332, &[1, 1, 1, 11, 27, 33, 99, 175, 51, 913, 331, 1851, 4133]), // 839
    (13, 2341, &[1, 3, 5, 5, 13, 37, 31, 99, 273, 409, 1827, 3845, 5491]), // 840
    (13, 2345, &[1, 1, 3, 7, 23, 19, 107, 85, 283, 523, 509, 451, 421]), // 841
    (13, 2348, &[1, 3, 5, 7, 13, 9, 51, 81, 87, 619, 61, 2803, 5271]), // 842
    (13, 2354, &[1, 1, 1, 15, 9, 45, 35, 219, 401, 271, 953, 649, 6847]), // 843
    (13, 2368, &[1, 1, 7, 11, 9, 45, 17, 219, 169, 837, 1483, 1605, 2901]), // 844
    (13, 2377, &[1, 1, 7, 7, 21, 43, 37, 33, 291, 359, 71, 2899, 7037]), // 845
    (13, 2380, &[1, 3, 3, 13, 31, 53, 37, 15, 149, 949, 551, 3445, 5455]), // 846
    (13, 2383, &[1, 3, 1, 5, 19, 45, 81, 223, 193, 439, 2047, 3879, 789]), // 847
    (13, 2388, &[1, 1, 7, 3, 11, 63, 35, 61, 255, 563, 459, 2991, 3359]), // 848
    (13, 2395, &[1, 1, 5, 9, 13, 49, 47, 185, 239, 221, 1533, 3635, 2045]), // 849
    (13, 2397, &[1, 3, 7, 3, 25, 37, 127, 223, 51, 357, 483, 3837, 6873]), // 850
    (13, 2401, &[1, 1, 7, 9, 31, 37, 113, 31, 387, 833, 1243, 1543, 5535]), // 851
    (13, 2411, &[1, 3, 1, 9, 23, 59, 119, 221, 73, 185, 2007, 2885, 2563]), // 852
    (13, 2413, &[1, 1, 1, 13, 7, 33, 53, 179, 67, 185, 1541, 1807, 4659]), // 853
    (13, 2419, &[1, 3, 1, 11, 31, 37, 23, 215, 269, 357, 207, 645, 4219]), // 854
    (13, 2435, &[1, 3, 3, 13, 19, 27, 107, 55, 91, 71, 1695, 1815, 89]), // 855
    (13, 2442, &[1, 1, 3, 15, 3, 19, 35, 247, 49, 529, 1523, 3317, 6151]), // 856
    (13, 2455, &[1, 1, 7, 7, 23, 25, 107, 139, 483, 503, 1277, 243, 7879]), // 857
    (13, 2472, &[1, 3, 3, 13, 3, 15, 11, 197, 135, 839, 985, 275, 5527]), // 858
    (13, 2478, &[1, 3, 5, 3, 25, 47, 95, 21, 113, 307, 1001, 3065, 295]), // 859
    (13, 2490, &[1, 1, 3, 9, 19, 19, 99, 213, 363, 449, 735, 2851, 2521]), // 860
    (13, 2507, &[1, 1, 3, 9, 5, 49, 63, 61, 157, 857, 497, 2801, 6987]), // 861
    (13, 2509, &[1, 1, 1, 9, 1, 41, 109, 119, 499, 939, 867, 3675, 8023]), // 862
    (13, 2517, &[1, 3, 1, 1, 13, 33, 109, 123, 289, 3, 1271, 2773, 4265]), // 863
    (13, 2524, &[1, 3, 1, 11, 9, 57, 83, 221, 95, 43, 1189, 457, 7133]), // 864
    (13, 2528, &[1, 1, 7, 3, 11, 49, 33, 219, 229, 289, 685, 3359, 4495]), // 865
    (13, 2531, &[1, 3, 1, 3, 19, 43, 67, 193, 41, 771, 407, 81, 3891]), // 866
    (13, 2538, &[1, 1, 7, 11, 5, 29, 51, 175, 297, 539, 1, 2245, 6439]), // 867
    (13, 2545, &[1, 3, 7, 15, 21, 33, 117, 183, 511, 489, 1283, 3281, 5979]), // 868
    (13, 2546, &[1, 3, 7, 5, 9, 3, 125, 147, 359, 549, 369, 3049, 2405]), // 869
    (13, 2555, &[1, 3, 5, 7, 19, 5, 65, 97, 483, 377, 1523, 1457, 2995]), // 870
    (13, 2557, &[1, 1, 5, 1, 11, 21, 41, 113, 277, 131, 1475, 1043, 2367]), // 871
    (13, 2564, &[1, 3, 3, 1, 15, 17, 101, 69, 443, 865, 817, 1421, 5231]), // 872
    (13, 2573, &[1, 1, 3, 3, 3, 55, 95, 99, 75, 195, 1929, 3931, 5855]), // 873
    (13, 2579, &[1, 3, 1, 3, 19, 23, 93, 213, 241, 551, 1307, 585, 7729]), // 874
    (13, 2592, &[1, 3, 1, 11, 23, 15, 53, 249, 467, 519, 95, 741, 409]), // 875
    (13, 2598, &[1, 1, 1, 15, 29, 37, 43, 203, 233, 877, 77, 1933, 2729]), // 876
    (13, 2607, &[1, 3, 7, 11, 27, 39, 43, 161, 255, 15, 1463, 833, 495]), // 877
    (13, 2612, &[1, 1, 7, 11, 3, 53, 81, 67, 375, 823, 1903, 3061, 395]), // 878
    (13, 2619, &[1, 1, 1, 1, 15, 37, 93, 233, 247, 501, 1321, 3275, 5409]), // 879
    (13, 2621, &[1, 3, 3, 7, 7, 11, 5, 105, 139, 983, 1239, 531, 3881]), // 880
    (13, 2627, &[1, 1, 5, 3, 19, 49, 107, 227, 361, 101, 355, 2649, 7383]), // 881
    (13, 2633, &[1, 1, 7, 5, 25, 41, 101, 121, 209, 293, 1937, 2259, 5557]), // 882
    (13, 2636, &[1, 1, 3, 7, 7, 1, 9, 13, 463, 1019, 995, 3159, 107]), // 883
    (13, 2642, &[1, 3, 5, 11, 5, 35, 127, 97, 261, 789, 807, 807, 6257]), // 884
    (13, 2654, &[1, 1, 7, 5, 11, 13, 45, 91, 417, 101, 1973, 3645, 2107]), // 885
    (13, 2660, &[1, 1, 3, 7, 5, 63, 57, 49, 203, 157, 115, 1393, 8117]), // 886
    (13, 2669, &[1, 3, 5, 5, 3, 43, 15, 155, 127, 489, 1165, 3701, 4867]), // 887
    (13, 2675, &[1, 1, 7, 7, 29, 29, 69, 215, 415, 367, 371, 1901, 6075]), // 888
    (13, 2684, &[1, 1, 1, 3, 11, 33, 89, 149, 433, 705, 1437, 1597, 505]), // 889
    (13, 2694, &[1, 3, 5, 1, 13, 37, 19, 119, 5, 581, 2037, 1633, 2099]), // 890
    (13, 2703, &[1, 3, 7, 13, 5, 49, 103, 245, 215, 515, 133, 2007, 1933]), // 891
    (13, 2706, &[1, 3, 1, 9, 1, 3, 25, 197, 253, 387, 1683, 2267, 221]), // 892
    (13, 2712, &[1, 3, 5, 15, 21, 9, 73, 201, 405, 999, 437, 3877, 6045]), // 893
    (13, 2715, &[1, 1, 3, 1, 31, 55, 25, 83, 421, 395, 1807, 2129, 7797]), // 894
    (13, 2722, &[1, 1, 3, 1, 23, 21, 121, 183, 125, 347, 143, 3685, 4317]), // 895
    (13, 2727, &[1, 3, 3, 3, 17, 45, 17, 223, 267, 795, 1815, 1309, 155]), // 896
    (13, 2734, &[1, 1, 1, 15, 17, 59, 5, 133, 15, 715, 1503, 153, 2887]), // 897
    (13, 2742, &[1, 1, 1, 1, 27, 13, 119, 77, 243, 995, 1851, 3719, 4695]), // 898
    (13, 2745, &[1, 3, 1, 5, 31, 49, 43, 165, 49, 609, 1265, 1141, 505]), // 899
    (13, 2751, &[1, 1, 7, 13, 11, 63, 21, 253, 229, 585, 1543, 3719, 4141]), // 900
    (13, 2766, &[1, 3, 7, 11, 23, 27, 17, 131, 295, 895, 1493, 1411, 3247]), // 901
    (13, 2768, &[1, 1, 5, 9, 29, 7, 97, 15, 113, 445, 859, 1483, 1121]), // 902
    (13, 2780, &[1, 3, 1, 9, 13, 49, 99, 107, 323, 201, 681, 3071, 5281]), // 903
    (13, 2790, &[1, 1, 1, 15, 9, 19, 61, 161, 7, 87, 587, 2199, 2811]), // 904
    (13, 2794, &[1, 3, 3, 15, 15, 19, 95, 45, 299, 829, 981, 3479, 487]), // 905
    (13, 2796, &[1, 1, 1, 9, 3, 37, 7, 19, 227, 13, 397, 513, 1257]), // 906
    (13, 2801, &[1, 1, 5, 15, 15, 13, 17, 111, 135, 929, 1145, 811, 1801]), // 907
    (13, 2804, &[1, 3, 1, 3, 27, 57, 31, 19, 279, 103, 693, 631, 3409]), // 908
    (13, 2807, &[1, 1, 1, 1, 15, 13, 67, 83, 23, 799, 1735, 2063, 3363]), // 909
    (13, 2816, &[1, 3, 3, 7, 3, 1, 61, 31, 41, 533, 2025, 4067, 6963]), // 910
    (13, 2821, &[1, 1, 5, 7, 17, 27, 81, 79, 107, 205, 29, 97, 4883]), // 911
    (13, 2831, &[1, 1, 1, 5, 19, 49, 91, 201, 283, 949, 651, 3819, 5073]), // 912
    (13, 2834, &[1, 1, 7, 9, 11, 13, 73, 197, 37, 219, 1931, 3369, 6017]), // 913
    (13, 2839, &[1, 1, 7, 15, 11, 7, 75, 205, 7, 819, 399, 661, 6487]), // 914
    (13, 2845, &[1, 3, 3, 3, 27, 37, 95, 41, 307, 165, 1077, 3485, 563]), // 915
    (13, 2852, &[1, 3, 5, 3, 21, 49, 57, 179, 109, 627, 1789, 431, 2941]), // 916
    (13, 2856, &[1, 1, 7, 5, 11, 19, 43, 137, 149, 679, 1543, 245, 1381]), // 917
    (13, 2861, &[1, 3, 5, 5, 15, 3, 69, 81, 135, 159, 1363, 3401, 6355]), // 918
    (13, 2873, &[1, 3, 5, 1, 9, 61, 49, 53, 319, 25, 1647, 1297, 615]), // 919
    (13, 2874, &[1, 3, 5, 11, 31, 43, 9, 101, 71, 919, 335, 3147, 5823]), // 920
    (13, 2888, &[1, 3, 1, 1, 15, 5, 29, 109, 511, 945, 867, 3677, 6915]), // 921
    (13, 2893, &[1, 3, 3, 15, 17, 49, 91, 111, 215, 29, 1879, 97, 2505]), // 922
    (13, 2894, &[1, 3, 1, 13, 19, 61, 11, 111, 163, 777, 533, 1113, 5339]), // 923
    (13, 2902, &[1, 1, 7, 9, 17, 55, 117, 91, 455, 289, 557, 913, 4455]), // 924
    (13, 2917, &[1, 3, 1, 7, 25, 19, 123, 37, 1, 277, 717, 2965, 4469]), // 925
    (13, 2921, &[1, 3, 7, 3, 19, 23, 87, 235, 209, 457, 2041, 2893, 1805]), // 926
    (13, 2922, &[1, 3, 3, 5, 5, 43, 23, 61, 351, 791, 59, 2009, 2909]), // 927
    (13, 2929, &[1, 1, 3, 7, 5, 1, 27, 231, 385, 257, 1261, 2701, 1807]), // 928
    (13, 2935, &[1, 3, 1, 1, 27, 19, 87, 253, 131, 685, 1743, 3983, 2651]), // 929
    (13, 2946, &[1, 3, 7, 11, 21, 17, 11, 81, 191, 641, 1821, 3005, 7251]), // 930
    (13, 2951, &[1, 3, 3, 5, 15, 31, 41, 213, 55, 931, 1953, 49, 6037]), // 931
    (13, 2957, &[1, 1, 7, 15, 7, 27, 65, 223, 113, 79, 1875, 911, 5445]), // 932
    (13, 2960, &[1, 3, 7, 7, 23, 55, 51, 167, 495, 25, 1585, 3447, 799]), // 933
    (13, 2966, &[1, 1, 3, 7, 27, 15, 95, 193, 337, 415, 975, 3085, 967]), // 934
    (13, 2972, &[1, 1, 7, 15, 19, 7, 93, 41, 433, 551, 401, 3169, 3971]), // 935
    (13, 2976, &[1, 1, 7, 11, 13, 15, 53, 69, 433, 59, 1117, 3359, 6231]), // 936
    (13, 2979, &[1, 1, 7, 3, 23, 5, 115, 201, 225, 109, 1903, 3897, 6265]), // 937
    (13, 2985, &[1, 1, 1, 11, 17, 1, 39, 143, 361, 659, 1105, 23, 4923]), // 938
    (13, 3000, &[1, 1, 1, 9, 27, 57, 85, 227, 261, 119, 1881, 3965, 6999]), // 939
    (13, 3003, &[1, 3, 7, 7, 15, 7, 107, 17, 315, 49, 1591, 905, 7789]), // 940
    (13, 3013, &[1, 3, 1, 7, 29, 3, 47, 237, 157, 769, 839, 3199, 3195]), // 941
    (13, 3018, &[1, 1, 3, 15, 25, 39, 63, 15, 111, 857, 881, 1505, 7671]), // 942
    (13, 3020, &[1, 1, 7, 1, 3, 35, 41, 215, 99, 895, 1025, 1483, 4707]), // 943
    (13, 3025, &[1, 3, 5, 1, 1, 31, 25, 247, 113, 841, 397, 1825, 6969]), // 944
    (13, 3042, &[1, 1, 3, 5, 19, 41, 49, 243, 225, 973, 241, 175, 1041]), // 945
    (13, 3047, &[1, 1, 1, 7, 15, 15, 105, 141, 83, 75, 1675, 3523, 5219]), // 946
    (13, 3048, &[1, 1, 7, 5, 13, 27, 47, 199, 445, 841, 959, 1157, 2209]), // 947
    (13, 3051, &[1, 3, 5, 15, 23, 31, 31, 81, 85, 33, 785, 2639, 7799]), // 948
    (13, 3054, &[1, 1, 5, 13, 21, 3, 47, 99, 235, 943, 1731, 2467, 7891]), // 949
    (13, 3056, &[1, 1, 1, 3, 17, 53, 85, 219, 73, 131, 1339, 875, 1191]), // 950
    (13, 3065, &[1, 1, 5, 7, 17, 63, 113, 7, 185, 557, 749, 3563, 4973]), // 951
    (13, 3073, &[1, 3, 3, 15, 15, 21, 43, 111, 155, 689, 345, 423, 3597]), // 952
    (13, 3074, &[1, 1, 5, 1, 15, 29, 93, 5, 361, 713, 695, 3937, 425]), // 953
    (13, 3083, &[1, 3, 7, 7, 13, 41, 115, 175, 315, 937, 123, 2841, 4457]), // 954
    (13, 3086, &[1, 1, 3, 11, 25, 5, 103, 53, 423, 811, 657, 399, 7257]), // 955
    (13, 3091, &[1, 1, 1, 1, 1, 13, 101, 211, 383, 325, 97, 1703, 4429]), // 956
    (13, 3097, &[1, 3, 7, 9, 31, 45, 83, 157, 509, 701, 841, 1105, 3643]), // 957
    (13, 3109, &[1, 1, 1, 7, 1, 9, 69, 17, 129, 281, 1161, 2945, 7693]), // 958
    (13, 3116, &[1, 3, 7, 1, 11, 29, 51, 143, 77, 433, 1723, 2317, 5641]), // 959
    (13, 3124, &[1, 1, 1, 1, 21, 43, 13, 67, 177, 505, 1629, 1267, 4885]), // 960
    (13, 3128, &[1, 1, 3, 11, 27, 63, 111, 47, 233, 781, 453, 1679, 3209]), // 961
    (13, 3153, &[1, 1, 3, 13, 29, 27, 119, 141, 493, 971, 461, 1159, 633]), // 962
    (13, 3160, &[1, 1, 3, 15, 23, 5, 79, 215, 163, 149, 1805, 2399, 61]), // 963
    (13, 3165, &[1, 3, 5, 13, 19, 5, 1, 39, 409, 561, 709, 829, 1357]), // 964
    (13, 3172, &[1, 3, 3, 13, 19, 43, 9, 177, 449, 447, 73, 2107, 5669]), // 965
    (13, 3175, &[1, 3, 5, 1, 23, 13, 63, 109, 203, 593, 829, 4017, 6881]), // 966
    (13, 3184, &[1, 1, 5, 7, 3, 9, 53, 175, 391, 169, 1283, 3793, 4451]), // 967
    (13, 3193, &[1, 1, 5, 7, 29, 43, 9, 5, 209, 77, 927, 2941, 8145]), // 968
    (13, 3196, &[1, 3, 5, 15, 17, 49, 5, 143, 131, 771, 1685, 925, 2175]), // 969
    (13, 3200, &[1, 1, 3, 11, 27, 27, 27, 159, 161, 1015, 1587, 4049, 1983]), // 970
    (13, 3203, &[1, 3, 1, 3, 23, 57, 119, 67, 481, 577, 389, 3319, 5325]), // 971
    (13, 3205, &[1, 3, 5, 1, 19, 39, 87, 61, 329, 657, 1773, 31, 1707]), // 972
    (13, 3209, &[1, 1, 3, 1, 5, 25, 15, 241, 131, 815, 1751, 3029, 8039]), // 973
    (13, 3224, &[1, 3, 3, 13, 27, 13, 77, 87, 437, 57, 621, 1031, 7891]), // 974
    (13, 3239, &[1, 3, 1, 13, 23, 51, 117, 37, 331, 745, 605, 3179, 4713]), // 975
    (13, 3251, &[1, 1, 5, 5, 19, 17, 99, 167, 87, 721, 737, 789, 2165]), // 976
    (13, 3254, &[1, 3, 5, 13, 1, 51, 119, 211, 165, 299, 1327, 3053, 3343]), // 977
    (13, 3265, &[1, 1, 5, 15, 29, 45, 17, 129, 67, 345, 1553, 2705, 7369]), // 978
    (13, 3266, &[1, 1, 1, 9, 23, 7, 13, 209, 7, 407, 317, 3077, 7287]), // 979
    (13, 3275, &[1, 1, 1, 5, 9, 59, 89, 3, 487, 451, 505, 2499, 7563]), // 980
    (13, 3280, &[1, 3, 1, 7, 21, 1, 21, 203, 101, 417, 1389, 2751, 1397]), // 981
    (13, 3283, &[1, 3, 7, 13, 7, 31, 3, 247, 349, 485, 1259, 549, 6321]), // 982
    (13, 3286, &[1, 1, 7, 7, 27, 33, 107, 197, 293, 729, 1753, 2571, 103]), // 983
    (13, 3301, &[1, 3, 5, 9, 25, 35, 5, 253, 137, 213, 2041, 3387, 1809]), // 984
    (13, 3302, &[1, 1, 7, 13, 15, 35, 67, 83, 295, 175, 839, 2831, 839]), // 985
    (13, 3305, &[1, 3, 3, 11, 3, 17, 55, 141, 247, 991, 117, 3799, 1221]), // 986
    (13, 3319, &[1, 1, 5, 1, 11, 37, 87, 233, 457, 653, 899, 2933, 3105]), // 987
    (13, 3323, &[1, 1, 3, 15, 3, 31, 67, 167, 437, 9, 651, 1109, 1139]), // 988
    (13, 3326, &[1, 1, 3, 1, 7, 63, 67, 17, 11, 883, 1855, 1941, 4751]), // 989
    (13, 3331, &[1, 3, 7, 9, 19, 33, 113, 117, 495, 39, 1795, 2561, 5519]), // 990
    (13, 3348, &[1, 1, 7, 5, 1, 3, 103, 37, 201, 223, 1101, 877, 6483]), // 991
    (13, 3351, &[1, 1, 5, 9, 29, 49, 51, 33, 439, 917, 861, 1321, 2135]), // 992
    (13, 3358, &[1, 1, 3, 3, 1, 5, 17, 93, 217, 619, 613, 1357, 6095]), // 993
    (13, 3368, &[1, 3, 1, 11, 3, 21, 5, 41, 15, 175, 843, 2937, 6849]), // 994
    (13, 3374, &[1, 3, 3, 7, 9, 57, 55, 127, 79, 287, 445, 2205, 7989]), // 995
    (13, 3376, &[1, 1, 7, 13, 23, 17, 93, 129, 157, 135, 1747, 1813, 4183]), // 996
    (13, 3379, &[1, 1, 1, 5, 31, 59, 99, 33, 425, 329, 887, 367, 1761]), // 997
    (13, 3385, &[1, 1, 7, 9, 17, 53, 77, 139, 435, 387, 49, 3649, 1773]), // 998
    (13, 3386, &[1, 3, 3, 15, 21, 57, 45, 161, 331, 719, 273, 3479, 4173]), // 999
    (13, 3396, &[1, 1, 3, 9, 3, 3, 105, 201, 373, 877, 919, 1263, 6649]), // 1000
    (13, 3420, &[1, 3, 1, 15, 13, 43, 13, 99, 73, 163, 353, 3569, 5601]), // 1001
    (13, 3423, &[1, 3, 7, 3, 5, 9, 69, 177, 449, 47, 781, 1125, 4245]), // 1002
    (13, 3430, &[1, 1, 1, 5, 3, 45, 1, 123, 409, 903, 205, 2057, 7637]), // 1003
    (13, 3433, &[1, 3, 5, 9, 19, 47, 87, 135, 481, 799, 101, 3409, 2241]), // 1004
    (13, 3434, &[1, 3, 1, 13, 3, 25, 15, 27, 181, 967, 669, 2577, 7249]), // 1005
    (13, 3439, &[1, 1, 7, 3, 31, 5, 103, 53, 1, 911, 1209, 3697, 6685]), // 1006
    (13, 3442, &[1, 1, 3, 1, 5, 5, 49, 135, 281, 747, 761, 2973, 7963]), // 1007
    (13, 3444, &[1, 3, 3, 5, 19, 61, 125, 199, 299, 515, 1365, 369, 7027]), // 1008
    (13, 3453, &[1, 3, 1, 7, 5, 41, 63, 229, 283, 571, 147, 447, 657]), // 1009
    (13, 3464, &[1, 3, 1, 11, 5, 15, 55, 7, 259, 61, 27, 1429, 5631]), // 1010
    (13, 3477, &[1, 1, 5, 1, 3, 53, 51, 253, 155, 553, 1293, 3735, 6567]), // 1011
    (13, 3478, &[1, 3, 5, 9, 5, 41, 21, 159, 101, 785, 1981, 3799, 7693]), // 1012
    (13, 3482, &[1, 3, 7, 7, 9, 3, 95, 105, 129, 213, 1215, 1027, 5699]), // 1013
    (13, 3487, &[1, 1, 3, 3, 29, 13, 9, 253, 449, 321, 341, 2879, 171]), // 1014
    (13, 3497, &[1, 3, 7, 11, 21, 11, 75, 35, 43, 965, 675, 2217, 7175]), // 1015
    (13, 3500, &[1, 1, 5, 15, 31, 5, 29, 137, 311, 751, 47, 1367, 5921]), // 1016
    (13, 3505, &[1, 1, 3, 15, 17, 1, 45, 69, 55, 649, 835, 569, 7615]), // 1017
    (13, 3506, &[1, 3, 1, 13, 31, 7, 23, 15, 391, 145, 1845, 1825, 1403]), // 1018
    (13, 3511, &[1, 1, 3, 15, 5, 9, 79, 77, 105, 399, 1933, 2503, 4781]), // 1019
    (13, 3512, &[1, 3, 1, 3, 17, 47, 19, 13, 107, 475, 759, 2933, 3761]), // 1020
    (13, 3515, &[1, 1, 7, 11, 3, 7, 121, 209, 397, 877, 293, 847, 7039]), // 1021
    (13, 3525, &[1, 1, 1, 15, 29, 45, 5, 109, 335, 461, 143, 931, 4045]), // 1022
    (13, 3532, &[1, 3, 1, 7, 11, 57, 73, 89, 201, 173, 803, 3953, 5205]), // 1023
    (13, 3538, &[1, 1, 5, 11, 11, 33, 37, 29, 263, 1019, 657, 1453, 7807]), // 1024
];

#[cfg(test)]
mod tests {
    use super::*;

    fn points(set: &PointSet) -> Vec<Vec<f64>> {
        (0..set.n())
            .map(|i| {
                let mut x = vec![0.0; set.dims() as usize];
                set.point(i, &mut x);
                x
            })
            .collect()
    }

    #[test]
    fn sampler_parses_names_and_lists_allowed_values_otherwise() {
        assert_eq!("random".parse::<Sampler>(), Ok(Sampler::Random));
        assert_eq!("lhs".parse::<Sampler>(), Ok(Sampler::Lhs));
        assert_eq!("sobol".parse::<Sampler>(), Ok(Sampler::Sobol));
        for s in Sampler::ALL {
            assert_eq!(s.to_string().parse::<Sampler>(), Ok(s));
        }
        let err = "saltelli".parse::<Sampler>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "unknown sampler \"saltelli\"; allowed values: \"random\", \"lhs\", \"sobol\""
        );
        assert!("Sobol".parse::<Sampler>().is_err());
    }

    #[test]
    fn point_set_rejects_studies_beyond_the_sampler() {
        let err = PointSet::new(Sampler::Sobol, SOBOL_MAX_DIMS + 1, 1024, 1).unwrap_err();
        assert_eq!(
            err.to_string(),
            "the sobol sampler supports at most 1024 dimensions, but the study needs 1025"
        );
        assert!(PointSet::new(Sampler::Sobol, SOBOL_MAX_DIMS, 1024, 1).is_ok());
        assert!(PointSet::new(Sampler::Random, SOBOL_MAX_DIMS + 1, 1024, 1).is_ok());
        assert_eq!(
            PointSet::new(Sampler::Sobol, 3, SOBOL_MAX_POINTS + 1, 1),
            Err(SamplingError::TooManyPoints {
                sampler: Sampler::Sobol,
                n: SOBOL_MAX_POINTS + 1,
                max: SOBOL_MAX_POINTS
            })
        );
        assert_eq!(
            PointSet::new(Sampler::Lhs, 3, 0, 1),
            Err(SamplingError::NoPoints)
        );
    }

    #[test]
    fn coordinates_are_strictly_inside_the_unit_interval() {
        for sampler in Sampler::ALL {
            for n in [1u64, 2, 3, 1000, 1 << 12] {
                let set = PointSet::new(sampler, 12, n, 7).unwrap();
                for x in points(&set).into_iter().flatten() {
                    assert!(x > 0.0 && x < 1.0, "{sampler} n={n}: {x}");
                }
            }
        }
        // The last Sobol' index and a huge Latin hypercube.
        let sobol = PointSet::new(Sampler::Sobol, SOBOL_MAX_DIMS, SOBOL_MAX_POINTS, 3).unwrap();
        for d in 0..SOBOL_MAX_DIMS {
            let x = sobol.coordinate(SOBOL_MAX_POINTS - 1, d);
            assert!(x > 0.0 && x < 1.0);
        }
        let lhs = PointSet::new(Sampler::Lhs, 4, u64::MAX, 3).unwrap();
        for i in [0, 1, u64::MAX / 2, u64::MAX - 1] {
            for d in 0..4 {
                let x = lhs.coordinate(i, d);
                assert!(x > 0.0 && x < 1.0);
            }
        }
    }

    #[test]
    fn point_fills_the_coordinates_and_ignores_the_dimension_count() {
        for sampler in Sampler::ALL {
            let small = PointSet::new(sampler, 3, 256, 11).unwrap();
            let large = PointSet::new(sampler, 40, 256, 11).unwrap();
            let mut a = [0.0; 3];
            let mut b = [0.0; 40];
            for i in [0, 1, 77, 255] {
                small.point(i, &mut a);
                large.point(i, &mut b);
                assert_eq!(a[..], b[..3], "{sampler}");
                for d in 0..3 {
                    assert_eq!(a[d as usize], small.coordinate(i, d));
                }
            }
        }
    }

    #[test]
    fn random_follows_the_counter_contract() {
        let set = PointSet::new(Sampler::Random, 5, 100, 0xDEAD_BEEF_0BAD_F00D).unwrap();
        let philox = Philox::new(0xDEAD_BEEF_0BAD_F00D);
        for i in 0..100 {
            for d in 0..5 {
                assert_eq!(set.coordinate(i, d), philox.uniform(stream::RANDOM, i, d));
            }
        }
    }

    #[test]
    fn lhs_permutation_is_a_bijection() {
        for n in [1u64, 2, 3, 17, 1000, 4096, 10007] {
            let set = PointSet::new(Sampler::Lhs, 3, n, 2024).unwrap();
            for d in 0..3 {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let k = set.lhs_stratum(i, d);
                    assert!(k < n, "n={n} d={d}: π({i}) = {k}");
                    assert!(!seen[k as usize], "n={n} d={d}: {k} taken twice");
                    seen[k as usize] = true;
                }
            }
        }
        assert_eq!(lhs_half_bits(1), 1);
        assert_eq!(lhs_half_bits(4), 1);
        assert_eq!(lhs_half_bits(5), 2);
        assert_eq!(lhs_half_bits(4096), 6);
        assert_eq!(lhs_half_bits(4097), 7);
        assert_eq!(lhs_half_bits(u64::MAX), 32);
    }

    #[test]
    fn lhs_permutations_differ_between_dimensions_and_seeds() {
        let n = 1000;
        let a = PointSet::new(Sampler::Lhs, 2, n, 1).unwrap();
        let b = PointSet::new(Sampler::Lhs, 2, n, 2).unwrap();
        let same = |f: &dyn Fn(u64) -> bool| (0..n).filter(|&i| f(i)).count();
        // A random permutation has about one fixed point; agreement between
        // two independent ones is about one point too.
        assert!(same(&|i| a.lhs_stratum(i, 0) == a.lhs_stratum(i, 1)) < 10);
        assert!(same(&|i| a.lhs_stratum(i, 0) == b.lhs_stratum(i, 0)) < 10);
        assert!(same(&|i| a.lhs_stratum(i, 0) == i) < 10);
    }

    #[test]
    fn lhs_each_stratum_holds_exactly_one_point() {
        let n = 1000u64;
        let set = PointSet::new(Sampler::Lhs, 8, n, 99).unwrap();
        let pts = points(&set);
        for d in 0..8 {
            let mut count = vec![0u32; n as usize];
            for (i, p) in pts.iter().enumerate() {
                let k = (p[d] * n as f64).floor() as usize;
                assert_eq!(k as u64, set.lhs_stratum(i as u64, d as u32));
                count[k] += 1;
            }
            assert!(count.iter().all(|&c| c == 1), "dimension {d}");
        }
    }

    #[test]
    fn sobol_unscrambled_first_points_match_the_definition() {
        // x_i = XOR of v_j over the set bits j of i; dimension 1 has
        // v_j = 2^-j (van der Corput), dimension 2 (m = 1, 3, recurrence of
        // x + 1) v = 1/2, 3/4, 5/8, 15/16, dimension 3 (m = 1, 3, x^2 + x + 1)
        // v = 1/2, 3/4, 3/8, 9/16
        let want: [[f64; 3]; 8] = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.5],
            [0.25, 0.75, 0.75],
            [0.75, 0.25, 0.25],
            [0.125, 0.625, 0.375],
            [0.625, 0.125, 0.875],
            [0.375, 0.375, 0.625],
            [0.875, 0.875, 0.125],
        ];
        for (i, w) in want.iter().enumerate() {
            for d in 0..3 {
                let x = sobol_unscrambled(i as u32, d) as f64 / 2f64.powi(32);
                assert_eq!(x, w[d as usize], "point {i} dimension {}", d + 1);
            }
        }
        // Joe and Kuo's sobol.cc lists them in Gray-code order: the point
        // with index gray(k) = k ^ (k >> 1) is their point k.
        let gray: [[f64; 3]; 8] = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.5],
            [0.75, 0.25, 0.25],
            [0.25, 0.75, 0.75],
            [0.375, 0.375, 0.625],
            [0.875, 0.875, 0.125],
            [0.625, 0.125, 0.875],
            [0.125, 0.625, 0.375],
        ];
        for (k, w) in gray.iter().enumerate() {
            let i = (k ^ (k >> 1)) as u32;
            for d in 0..3 {
                assert_eq!(
                    sobol_unscrambled(i, d) as f64 / 2f64.powi(32),
                    w[d as usize]
                );
            }
        }
    }

    #[test]
    fn sobol_matches_reference_values_in_high_dimensions() {
        // (index, Joe–Kuo dimension, 0.32 word), computed independently from
        // the new-joe-kuo-6.21201 numbers with the same construction.
        let refs: [(u32, u32, u32); 10] = [
            (0x1, 5, 0x80000000),
            (0x3, 13, 0x40000000),
            (0x7, 64, 0xa0000000),
            (0x64, 100, 0xee000000),
            (0x3e8, 500, 0x6dc00000),
            (0x3039, 1024, 0x72940000),
            (0x100007, 64, 0x1d061800),
            (0x80003039, 2, 0x8fbbffff),
            (0xffffffff, 1024, 0x596dacf7),
            (0xdeadbeef, 777, 0x5146300b),
        ];
        for (i, dim, want) in refs {
            assert_eq!(
                sobol_unscrambled(i, dim - 1),
                want,
                "index {i:#x} dimension {dim}"
            );
        }
        assert!(sobol_direction_numbers(SOBOL_MAX_DIMS - 1).is_some());
        assert!(sobol_direction_numbers(SOBOL_MAX_DIMS).is_none());
    }

    #[test]
    fn sobol_direction_numbers_are_well_formed() {
        // v_j = m_j / 2^j with m_j odd and below 2^j: as a 0.32 word, bit
        // 31 - j is set and the bits below it are clear.
        for d in 0..SOBOL_MAX_DIMS {
            let v = sobol_direction_numbers(d).unwrap();
            for (j, &w) in v.iter().enumerate() {
                assert_eq!(
                    w.trailing_zeros() as usize,
                    31 - j,
                    "dimension {} bit {j}",
                    d + 1
                );
            }
        }
        // The polynomials are distinct, and the degrees never fall.
        for w in JOE_KUO.windows(2) {
            assert!(w[0].0 <= w[1].0);
            assert!(w[0].0 < w[1].0 || w[0].1 < w[1].1);
        }
        for (s, a, m) in JOE_KUO {
            assert_eq!(m.len(), s as usize);
            assert!(a < 1 << (s - 1));
        }
    }

    #[test]
    fn sobol_unscrambled_prefixes_are_nets_in_every_dimension() {
        // Each dimension is a (0, m, 1)-net in base 2 for every m.
        let m = 10;
        for d in 0..SOBOL_MAX_DIMS {
            let mut seen = vec![false; 1 << m];
            for i in 0..1u32 << m {
                let k = (sobol_unscrambled(i, d) >> (32 - m)) as usize;
                assert!(!seen[k], "dimension {} interval {k} twice", d + 1);
                seen[k] = true;
            }
        }
    }

    #[test]
    fn sobol_points_use_each_dimensions_own_scramble_seed() {
        // The first CACHED_SEEDS dimensions read a kept seed, the others
        // derive it: both must be the point of the definition.
        let set = PointSet::new(Sampler::Sobol, CACHED_SEEDS as u32 + 8, 64, 17).unwrap();
        let philox = Philox::new(17);
        for d in [
            0,
            1,
            CACHED_SEEDS as u32 - 1,
            CACHED_SEEDS as u32,
            CACHED_SEEDS as u32 + 7,
        ] {
            let seed = philox.at(stream::SOBOL_SCRAMBLE, 0, d)[0];
            assert_eq!(set.sobol_scramble_seed(d), seed);
            for index in [0u64, 1, 37, 63] {
                let net = sobol_unscrambled(index as u32, d);
                let jitter = philox.at(stream::SOBOL_JITTER, index, d)[0];
                let expected = u32_to_unit_f64(owen_scramble(net, seed), jitter);
                assert_eq!(
                    set.coordinate(index, d).to_bits(),
                    expected.to_bits(),
                    "d {d}, index {index}"
                );
            }
        }
    }

    #[test]
    fn owen_scramble_is_nested() {
        // Words that share their leading k bits still share them after the
        // scramble, and the leading k bits map one to one.
        let philox = Philox::new(5);
        for t in 0..2000u64 {
            let w = philox.at(9, t, 0);
            let (x, y, seed) = (w[0], w[1], w[2]);
            let k = (w[3] % 31) + 1;
            let shift = 32 - k;
            let y = (x >> shift << shift) | (y & (u32::MAX >> k));
            assert_eq!(
                owen_scramble(x, seed) >> shift,
                owen_scramble(y, seed) >> shift
            );
        }
        for seed in [0, 1, 0x9e37_79b9, u32::MAX] {
            let mut seen = [false; 256];
            for top in 0..256u32 {
                let k = (owen_scramble(top << 24, seed) >> 24) as usize;
                assert!(!seen[k]);
                seen[k] = true;
            }
        }
    }

    #[test]
    fn scrambled_sobol_keeps_one_point_per_dyadic_interval() {
        let m = 10;
        let set = PointSet::new(Sampler::Sobol, SOBOL_MAX_DIMS, 1 << m, 12345).unwrap();
        let mut x = vec![0.0; SOBOL_MAX_DIMS as usize];
        let mut count = vec![0u8; (SOBOL_MAX_DIMS as usize) << m];
        for i in 0..set.n() {
            set.point(i, &mut x);
            for (d, &xd) in x.iter().enumerate() {
                count[(d << m) + (xd * (1 << m) as f64) as usize] += 1;
            }
        }
        assert!(count.iter().all(|&c| c == 1));
    }

    #[test]
    fn scrambled_sobol_first_two_dimensions_form_a_0_m_2_net() {
        // Every elementary interval of area 2^-8 (2^-a by 2^-(8-a)) holds one
        // of the first 2^8 points; the 2^-4 × 2^-4 grid is a = 4.
        let m = 8;
        for seed in [1, 2, 3] {
            let set = PointSet::new(Sampler::Sobol, 2, 1 << m, seed).unwrap();
            let pts = points(&set);
            for a in 0..=m {
                let mut count = vec![0u32; 1 << m];
                for p in &pts {
                    let i = (p[0] * (1u32 << a) as f64) as usize;
                    let j = (p[1] * (1u32 << (m - a)) as f64) as usize;
                    count[(i << (m - a)) + j] += 1;
                }
                assert!(count.iter().all(|&c| c == 1), "seed {seed} a {a}");
            }
        }
    }

    /// Mean of prod_d (1 + (x_d - 1/2)) over the first n points (integral 1).
    fn integrate(set: &PointSet) -> f64 {
        let mut x = vec![0.0; set.dims() as usize];
        let mut sum = 0.0;
        for i in 0..set.n() {
            set.point(i, &mut x);
            sum += x.iter().map(|&xd| 0.5 + xd).product::<f64>();
        }
        sum / set.n() as f64
    }

    #[test]
    fn scrambled_sobol_integrates_far_better_than_random() {
        let n = 1 << 14;
        let seeds = 1..=8u64;
        let rms = |sampler| {
            let sq: f64 = seeds
                .clone()
                .map(|s| (integrate(&PointSet::new(sampler, 8, n, s).unwrap()) - 1.0).powi(2))
                .sum();
            (sq / seeds.clone().count() as f64).sqrt()
        };
        let random = rms(Sampler::Random);
        let sobol = rms(Sampler::Sobol);
        let lhs = rms(Sampler::Lhs);
        // Random: sd of the integrand is sqrt((13/12)^8 - 1) ≈ 0.95, so
        // ≈ 0.0074 at n = 2^14.
        assert!(random > 0.002 && random < 0.02, "random {random}");
        assert!(sobol * 10.0 < random, "sobol {sobol} vs random {random}");
        assert!(lhs < random, "lhs {lhs} vs random {random}");
    }

    #[test]
    fn seeds_change_the_points_and_repeat_exactly() {
        for sampler in Sampler::ALL {
            let a = points(&PointSet::new(sampler, 4, 64, 1).unwrap());
            let a2 = points(&PointSet::new(sampler, 4, 64, 1).unwrap());
            let b = points(&PointSet::new(sampler, 4, 64, 2).unwrap());
            let c = points(&PointSet::new(sampler, 4, 64, 1 << 32).unwrap());
            assert_eq!(a, a2, "{sampler}");
            let differ = |p: &[Vec<f64>], q: &[Vec<f64>]| {
                p.iter()
                    .flatten()
                    .zip(q.iter().flatten())
                    .filter(|(x, y)| x != y)
                    .count()
            };
            assert_eq!(differ(&a, &b), 4 * 64, "{sampler}");
            assert_eq!(differ(&a, &c), 4 * 64, "{sampler}");
        }
    }
}
