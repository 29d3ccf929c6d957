//! A planar vector generic over the engine's float type. glam has no generic
//! vector (only `Vec2`/`DVec2`), and the model must compile for f32 and f64
//! from one source, so this small type is written here; it mirrors WGSL's
//! `vec2<f32>` one to one.

use crate::num::real::{Lane, LaneCopy};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// (x forward, z up) in the model frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V2<T> {
    pub x: T,
    pub z: T,
}

impl<T: LaneCopy> LaneCopy for V2<T> {
    #[inline]
    fn with_lane(self, l: usize, from: Self) -> Self {
        v2(self.x.with_lane(l, from.x), self.z.with_lane(l, from.z))
    }
}

#[inline(always)]
pub fn v2<T>(x: T, z: T) -> V2<T> {
    V2 { x, z }
}

impl<T: Lane> V2<T> {
    #[inline(always)]
    pub fn zero() -> Self {
        v2(T::zero(), T::zero())
    }
    #[inline(always)]
    pub fn of(x: f64, z: f64) -> Self {
        v2(T::of(x), T::of(z))
    }
    #[inline(always)]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.z * o.z
    }
    #[inline(always)]
    pub fn norm(self) -> T {
        self.dot(self).sqrt()
    }
    /// d/dθ of `R(θ)·v` is `perp(R(θ)·v)`: the lever of a pitch rate.
    #[inline(always)]
    pub fn perp(self) -> Self {
        v2(self.z, -self.x)
    }
    /// Rotation by pitch θ (positive turns +z toward +x, nose-down), given
    /// (cos θ, sin θ).
    #[inline(always)]
    pub fn rot(self, c: T, s: T) -> Self {
        v2(c * self.x + s * self.z, -s * self.x + c * self.z)
    }
    #[inline(always)]
    pub fn rotated(self, angle: T) -> Self {
        self.rot(angle.cos(), angle.sin())
    }
    #[inline(always)]
    pub fn scale(self, k: T) -> Self {
        v2(self.x * k, self.z * k)
    }
    /// `a` where `m`, else `b`, lane by lane ([`Lane::select`]).
    #[inline(always)]
    pub fn select(m: T::Mask, a: Self, b: Self) -> Self {
        v2(T::select(m, a.x, b.x), T::select(m, a.z, b.z))
    }
}

impl<T: Lane> Add for V2<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        v2(self.x + o.x, self.z + o.z)
    }
}
impl<T: Lane> Sub for V2<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        v2(self.x - o.x, self.z - o.z)
    }
}
impl<T: Lane> Neg for V2<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        v2(-self.x, -self.z)
    }
}
impl<T: Lane> Mul<T> for V2<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, k: T) -> Self {
        self.scale(k)
    }
}
impl<T: Lane> AddAssign for V2<T> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.x = self.x + o.x;
        self.z = self.z + o.z;
    }
}
impl<T: Lane> SubAssign for V2<T> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        self.x = self.x - o.x;
        self.z = self.z - o.z;
    }
}
