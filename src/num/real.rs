//! The float type the model is generic over: `f64` is the reference, `f32` is
//! what the GPU kernel runs. A thin trait over `num_traits::Float` with the
//! conversions the model needs spelled short, so the step reads like the WGSL.
//!
//! The crash step is generic over [`Lane`] instead, which both a scalar and
//! [`Lanes`] (a batch of scenarios side by side, the CPU engine's SIMD
//! form) implement.

// The lane loops index several arrays by one lane number on purpose: that
// is the form the vectoriser turns into one instruction per operation.
#![allow(clippy::needless_range_loop)]

use num_traits::Float;

use super::trig;

/// libm's (cos, sin): the reference trigonometry, and the fallback where a
/// type's [`Real::cos_sin_kernel`] is not valid.
#[inline(always)]
fn libm_cos_sin<S: Float>(x: S) -> (S, S) {
    let (s, c) = x.sin_cos();
    (c, s)
}

pub trait Real:
    Float + bytemuck::Pod + Send + Sync + std::fmt::Debug + std::fmt::Display + Default + 'static
{
    /// Converts an f64 constant or parameter into this type.
    fn of(v: f64) -> Self;
    /// Converts to f64 for reporting.
    fn f64(self) -> f64;
    /// The integer as wide as this float: a [`Mask`] lane of [`Lanes`] of it.
    type MaskBits: MaskBits;
    /// (cos, sin) by a branch-free method, valid where
    /// [`Real::cos_sin_kernel_valid`] holds: a loop of it over lanes
    /// vectorises. libm's `sin_cos` unless the type has one (f32 has
    /// [`trig::cos_sin_f32_poly`]; f64, the reference, keeps libm).
    #[inline(always)]
    fn cos_sin_kernel(self) -> (Self, Self) {
        libm_cos_sin(self)
    }
    /// Whether [`Real::cos_sin_kernel`] is valid for `self`; where it is
    /// not, the step takes libm's `sin_cos`.
    #[inline(always)]
    fn cos_sin_kernel_valid(self) -> bool {
        true
    }
}

impl Real for f32 {
    type MaskBits = u32;
    #[inline(always)]
    fn of(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn cos_sin_kernel(self) -> (Self, Self) {
        trig::cos_sin_f32_poly(self)
    }
    #[inline(always)]
    fn cos_sin_kernel_valid(self) -> bool {
        trig::cos_sin_f32_in_range(self)
    }
}

impl Real for f64 {
    type MaskBits = u64;
    #[inline(always)]
    fn of(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn f64(self) -> f64 {
        self
    }
}

/// What the crash step is generic over: one scenario's scalar (any [`Real`],
/// through the blanket impl) or [`Lanes`], `L` scenarios side by side.
///
/// The step's branches are written as masks: a comparison gives a
/// [`Lane::Mask`], and [`Lane::select`] / [`Lane::choose`] pick per lane.
/// For a scalar the mask is a `bool` and `choose` is the `if` it replaces,
/// so the scalar step is the same code it was; for lanes both sides are
/// computed and blended. Every lane operation is the scalar operation on
/// that lane (no fused multiply–add, the same libm calls and the same f32
/// trigonometric polynomial), so each lane of a
/// [`Lanes`] step is its scenario's scalar step bit for bit.
///
/// The methods repeat `Float`'s names so the step reads as before; only
/// code bounded by `Lane` sees them (`Real` code keeps `Float`'s).
pub trait Lane:
    Copy
    + Default
    + Send
    + Sync
    + std::fmt::Debug
    + 'static
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// The scalar of one lane.
    type Scalar: Real;
    /// The result of a comparison, one truth value per lane.
    type Mask: LaneMask;
    fn of(v: f64) -> Self;
    fn zero() -> Self;
    fn one() -> Self;
    fn infinity() -> Self;
    /// Lane `i`'s value.
    fn lane(self, i: usize) -> Self::Scalar;
    /// Lane `i` set to `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> Self::Scalar) -> Self;

    fn max(self, o: Self) -> Self;
    fn min(self, o: Self) -> Self;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    /// (cos, sin): the scalar's [`Real::cos_sin_kernel`] where it is valid,
    /// else libm's `sin_cos` (for f64 always libm; for f32 a polynomial that
    /// vectorises across lanes, within 2 ulp for a turn either way).
    fn cos_sin(self) -> (Self, Self);
    fn is_finite(self) -> Self::Mask;
    fn is_nan(self) -> Self::Mask;

    fn lt(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// [`Lane::select`] of two computed values: for a scalar only the side
    /// taken is computed (the `if` it replaces), for lanes both are.
    fn choose(m: Self::Mask, a: impl FnOnce() -> Self, b: impl FnOnce() -> Self) -> Self;
}

/// A [`Lane`] comparison result.
pub trait LaneMask:
    Copy
    + std::ops::BitAnd<Output = Self>
    + std::ops::BitOr<Output = Self>
    + std::ops::Not<Output = Self>
{
    /// True in every lane.
    fn all(self) -> bool;
    /// True in some lane.
    fn any(self) -> bool;
    /// `b` in every lane.
    fn splat(b: bool) -> Self;
}

impl LaneMask for bool {
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
    #[inline(always)]
    fn splat(b: bool) -> Self {
        b
    }
}

impl<T: Real> Lane for T {
    type Scalar = T;
    type Mask = bool;
    #[inline(always)]
    fn of(v: f64) -> Self {
        <T as Real>::of(v)
    }
    #[inline(always)]
    fn zero() -> Self {
        <T as num_traits::Zero>::zero()
    }
    #[inline(always)]
    fn one() -> Self {
        <T as num_traits::One>::one()
    }
    #[inline(always)]
    fn infinity() -> Self {
        <T as Float>::infinity()
    }
    #[inline(always)]
    fn lane(self, _: usize) -> T {
        self
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> T) -> Self {
        f(0)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Float::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Float::min(self, o)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Float::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Float::sqrt(self)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        Float::sin(self)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        Float::cos(self)
    }
    #[inline(always)]
    fn cos_sin(self) -> (Self, Self) {
        if self.cos_sin_kernel_valid() {
            self.cos_sin_kernel()
        } else {
            libm_cos_sin(self)
        }
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        Float::is_finite(self)
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        Float::is_nan(self)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline(always)]
    fn choose(m: bool, a: impl FnOnce() -> Self, b: impl FnOnce() -> Self) -> Self {
        if m { a() } else { b() }
    }
}

/// `L` scenarios' values of one quantity, side by side: the CPU engine's
/// batch type (structure of arrays, one scenario per lane).
///
/// Written as plain per-lane loops over an array rather than with explicit
/// SIMD intrinsics (or the `wide` crate): the loops are the scalar
/// operations by construction, which keeps each lane bit-identical to the
/// scalar engine, and LLVM turns them into vector instructions of whatever
/// width the function they are inlined into is compiled for (the engine
/// compiles the batch step for AVX-512 and AVX2 and picks at run time).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Lanes<S, const L: usize>(pub [S; L]);

/// Lane-wise truth values of a [`Lanes`] comparison: in each lane all ones
/// (true) or zero (false), an integer as wide as the lane's float (`B` is
/// [`Real::MaskBits`]). That is the form a vector compare writes and a
/// blend reads, so a mask goes from one to the other in its register; a
/// `bool` per lane would be packed to bytes after every compare and
/// widened again before every select.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Mask<B, const L: usize>(pub [B; L]);

/// A [`Mask`] lane: an unsigned integer the width of the lane's float.
pub trait MaskBits:
    Copy
    + PartialEq
    + Send
    + Sync
    + std::fmt::Debug
    + 'static
    + std::ops::BitAnd<Output = Self>
    + std::ops::BitOr<Output = Self>
    + std::ops::Not<Output = Self>
{
    /// All ones.
    const TRUE: Self;
    /// Zero.
    const FALSE: Self;
    /// Whether the lane is true, read from its sign bit (what a blend
    /// instruction reads).
    fn is_true(self) -> bool;
    #[inline(always)]
    fn of_bool(b: bool) -> Self {
        if b { Self::TRUE } else { Self::FALSE }
    }
}

impl MaskBits for u32 {
    const TRUE: Self = u32::MAX;
    const FALSE: Self = 0;
    #[inline(always)]
    fn is_true(self) -> bool {
        (self as i32) < 0
    }
}

impl MaskBits for u64 {
    const TRUE: Self = u64::MAX;
    const FALSE: Self = 0;
    #[inline(always)]
    fn is_true(self) -> bool {
        (self as i64) < 0
    }
}

impl<B: MaskBits, const L: usize> Mask<B, L> {
    /// Lane `i`'s truth value.
    #[inline(always)]
    pub fn lane(self, i: usize) -> bool {
        self.0[i].is_true()
    }
}

impl<B: MaskBits, const L: usize> std::ops::BitAnd for Mask<B, L> {
    type Output = Self;
    #[inline(always)]
    fn bitand(mut self, o: Self) -> Self {
        for i in 0..L {
            self.0[i] = self.0[i] & o.0[i];
        }
        self
    }
}
impl<B: MaskBits, const L: usize> std::ops::BitOr for Mask<B, L> {
    type Output = Self;
    #[inline(always)]
    fn bitor(mut self, o: Self) -> Self {
        for i in 0..L {
            self.0[i] = self.0[i] | o.0[i];
        }
        self
    }
}
impl<B: MaskBits, const L: usize> std::ops::Not for Mask<B, L> {
    type Output = Self;
    #[inline(always)]
    fn not(mut self) -> Self {
        for i in 0..L {
            self.0[i] = !self.0[i];
        }
        self
    }
}
impl<B: MaskBits, const L: usize> LaneMask for Mask<B, L> {
    #[inline(always)]
    fn all(self) -> bool {
        // Folded without short-circuit so it compiles to one vector test.
        self.0.iter().fold(true, |a, &b| a & b.is_true())
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.iter().fold(false, |a, &b| a | b.is_true())
    }
    #[inline(always)]
    fn splat(b: bool) -> Self {
        Mask([B::of_bool(b); L])
    }
}

/// One lane of a batch value replaced by another's: how the CPU engine
/// starts the next scenario in a lane whose run has ended while the other
/// lanes run on. Implemented for [`Lanes`], [`Mask`], arrays and the
/// structs the batch step carries (each listing its fields in a struct
/// expression, so a field added later cannot be forgotten).
pub trait LaneCopy: Copy {
    /// `self` with lane `l` taken from `from`.
    fn with_lane(self, l: usize, from: Self) -> Self;
}

/// `x` with the lanes `which` taken from `from`; with every lane, `from`
/// whole (fields a type's [`LaneCopy::with_lane`] keeps from `self`, such as
/// a batch's clock, then come from `from` too: the type's impl says why
/// that is the same).
pub fn with_lanes<X: LaneCopy, const L: usize>(x: X, which: &[bool; L], from: X) -> X {
    if which.iter().all(|&w| w) {
        return from;
    }
    (0..L)
        .filter(|&l| which[l])
        .fold(x, |x, l| x.with_lane(l, from))
}

impl<S: Real, const L: usize> LaneCopy for Lanes<S, L> {
    #[inline]
    fn with_lane(mut self, l: usize, from: Self) -> Self {
        self.0[l] = from.0[l];
        self
    }
}

impl<B: MaskBits, const L: usize> LaneCopy for Mask<B, L> {
    #[inline]
    fn with_lane(mut self, l: usize, from: Self) -> Self {
        self.0[l] = from.0[l];
        self
    }
}

impl<X: LaneCopy, const N: usize> LaneCopy for [X; N] {
    #[inline]
    fn with_lane(self, l: usize, from: Self) -> Self {
        std::array::from_fn(|j| self[j].with_lane(l, from[j]))
    }
}

impl<S: Real, const L: usize> Default for Lanes<S, L> {
    #[inline(always)]
    fn default() -> Self {
        Lanes([S::default(); L])
    }
}

macro_rules! lanes_binary {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<S: Real, const L: usize> std::ops::$trait for Lanes<S, L> {
            type Output = Self;
            #[inline(always)]
            fn $method(mut self, o: Self) -> Self {
                for i in 0..L {
                    self.0[i] = self.0[i] $op o.0[i];
                }
                self
            }
        }
    };
}
lanes_binary!(Add, add, +);
lanes_binary!(Sub, sub, -);
lanes_binary!(Mul, mul, *);
lanes_binary!(Div, div, /);

impl<S: Real, const L: usize> std::ops::Neg for Lanes<S, L> {
    type Output = Self;
    #[inline(always)]
    fn neg(mut self) -> Self {
        for i in 0..L {
            self.0[i] = -self.0[i];
        }
        self
    }
}

impl<S: Real, const L: usize> Lanes<S, L> {
    #[inline(always)]
    fn map(mut self, f: impl Fn(S) -> S) -> Self {
        for i in 0..L {
            self.0[i] = f(self.0[i]);
        }
        self
    }
    #[inline(always)]
    fn zip(mut self, o: Self, f: impl Fn(S, S) -> S) -> Self {
        for i in 0..L {
            self.0[i] = f(self.0[i], o.0[i]);
        }
        self
    }
    #[inline(always)]
    fn test(self, o: Self, f: impl Fn(S, S) -> bool) -> Mask<S::MaskBits, L> {
        let mut m = [<S::MaskBits as MaskBits>::FALSE; L];
        for i in 0..L {
            m[i] = MaskBits::of_bool(f(self.0[i], o.0[i]));
        }
        Mask(m)
    }
}

/// libm's (cos, sin) in the lanes of `x` where the branch-free kernel is
/// not valid: out of line and cold, so the batch step's vector loop carries
/// one call instead of a libm call per lane.
#[cold]
#[inline(never)]
fn libm_cos_sin_where_invalid<S: Real, const L: usize>(
    x: Lanes<S, L>,
    valid: Mask<S::MaskBits, L>,
    c: &mut Lanes<S, L>,
    s: &mut Lanes<S, L>,
) {
    for i in (0..L).filter(|&i| !valid.lane(i)) {
        (c.0[i], s.0[i]) = libm_cos_sin(x.0[i]);
    }
}

impl<S: Real, const L: usize> Lane for Lanes<S, L> {
    type Scalar = S;
    type Mask = Mask<S::MaskBits, L>;
    #[inline(always)]
    fn of(v: f64) -> Self {
        Lanes([<S as Real>::of(v); L])
    }
    #[inline(always)]
    fn zero() -> Self {
        Lanes([S::zero(); L])
    }
    #[inline(always)]
    fn one() -> Self {
        Lanes([S::one(); L])
    }
    #[inline(always)]
    fn infinity() -> Self {
        Lanes([S::infinity(); L])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> S {
        self.0[i]
    }
    #[inline(always)]
    fn from_fn(f: impl FnMut(usize) -> S) -> Self {
        Lanes(std::array::from_fn(f))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, Float::max)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, Float::min)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(Float::abs)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(Float::sqrt)
    }
    #[inline(always)]
    fn sin(self) -> Self {
        self.map(Float::sin)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        self.map(Float::cos)
    }
    #[inline(always)]
    fn cos_sin(self) -> (Self, Self) {
        // The branch-free kernel in every lane (one vector loop), then
        // libm in the rare lane it does not cover: each lane is the
        // scalar `cos_sin` of its value.
        let (mut c, mut s) = (self, self);
        for i in 0..L {
            (c.0[i], s.0[i]) = self.0[i].cos_sin_kernel();
        }
        let valid = self.test(self, |a, _| a.cos_sin_kernel_valid());
        if !valid.all() {
            libm_cos_sin_where_invalid(self, valid, &mut c, &mut s);
        }
        (c, s)
    }
    #[inline(always)]
    fn is_finite(self) -> Self::Mask {
        self.test(self, |a, _| a.is_finite())
    }
    #[inline(always)]
    fn is_nan(self) -> Self::Mask {
        self.test(self, |a, _| a.is_nan())
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self::Mask {
        self.test(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn select(m: Self::Mask, mut a: Self, b: Self) -> Self {
        for i in 0..L {
            a.0[i] = if m.0[i].is_true() { a.0[i] } else { b.0[i] };
        }
        a
    }
    #[inline(always)]
    fn choose(m: Self::Mask, a: impl FnOnce() -> Self, b: impl FnOnce() -> Self) -> Self {
        Self::select(m, a(), b())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mask_lane_is_all_ones_or_zero_and_picks_its_lane() {
        let a = Lanes([1.0f32, -2.0, f32::NAN, 4.0, 0.0, -0.0, 7.0, f32::INFINITY]);
        let b = Lanes([0.0f32; 8]);
        let gt = a.gt(b);
        assert_eq!(
            gt.0,
            [u32::MAX, 0, 0, u32::MAX, 0, 0, u32::MAX, u32::MAX],
            "a compare writes all ones or zero"
        );
        let not = !gt;
        let both = gt & not;
        let either = gt | not;
        for i in 0..8 {
            let want = a.0[i] > 0.0;
            assert_eq!(gt.lane(i), want);
            assert_eq!(not.lane(i), !want);
            assert!(!both.lane(i) && either.lane(i));
            let picked = Lane::select(gt, a, b).0[i];
            let expect = if want { a.0[i] } else { b.0[i] };
            assert_eq!(picked.to_bits(), expect.to_bits());
        }
        assert!(!gt.all() && gt.any() && either.all() && !both.any());
        assert_eq!(Mask::<u64, 4>::splat(true).0, [u64::MAX; 4]);
        assert_eq!(Mask::<u64, 3>::splat(false).0, [0; 3]);
        let m = Mask::<u32, 4>::splat(false).with_lane(2, Mask::splat(true));
        assert_eq!(m.0, [0, 0, u32::MAX, 0]);
        assert_eq!(
            (0..4).map(|i| m.lane(i)).collect::<Vec<_>>(),
            [false, false, true, false]
        );
    }
}
