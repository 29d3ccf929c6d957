//! Road profiles and the wheel-radius geometric filter.
//!
//! A wheel track's profile is a polyline z(x) with x non-decreasing: a
//! repeated x is a vertical face (a step's edge, a ditch wall). Beyond its
//! ends the road continues level at the end heights.
//!
//! **Envelope.** A rigid wheel of radius r whose centre is at road position
//! x_c rests with its centre at the lowest height E(x_c) at which the circle
//! clears every point of the profile:
//!
//! `E(x_c) = max over profile points p with |x_p − x_c| ≤ r of z_p + √(r² − (x_p − x_c)²)`.
//!
//! Over one segment of slope m the maximum is either at an end (a vertex
//! candidate, `z_i + √(r² − u²)`, u = x_i − x_c) or at the interior point
//! where the circle is tangent to the segment: the centre sits r along the
//! segment's unit normal (−m, 1)/√(1+m²), so the tangent point is at
//! `x_t = x_c + r m/√(1+m²)` and `E = z(x_t) + r/√(1+m²)` when x_t lies on
//! the segment. A vertical face contributes only its upper end. So E is the
//! maximum over the vertices within reach and the tangent points that fall
//! inside their segments — exact for a polyline, with no small-angle
//! approximation — and dE/dx_c is the slope of the winning candidate
//! (u/√(r² − u²) for a vertex, m for a segment): the direction of the
//! contact normal, which tilts the tyre force at an edge.
//!
//! For a rectangular ditch of width w and depth d the centre dips
//! `min(d, r − √(r² − (w/2)²))` at mid-ditch (w < 2r), the closed form the
//! tests check: a castor drops in, a large wheel bridges most of it.
//!
//! The window [x_c − r, x_c + r] is found by bisection, so a study-wide table
//! costs O(log N + vertices in reach) per wheel and step; everything is
//! index loops over slices, as the WGSL twin will have it.

use super::params::{
    PROFILE_COMBINED, PROFILE_DITCH, PROFILE_FILE, PROFILE_FLAT, PROFILE_STEP, RideParams,
    SIDE_LEFT, SIDE_RIGHT,
};
use crate::num::real::Real;

/// Capacity of a built-in profile's polyline.
pub const MAX_VERTICES: usize = 16;

/// Length of the `flat` road, m.
pub const FLAT_LENGTH_M: f64 = 5.0;

/// A fixed-capacity polyline (a built-in profile for one wheel track).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polyline<T> {
    pub x: [T; MAX_VERTICES],
    pub z: [T; MAX_VERTICES],
    pub len: usize,
}

impl<T: Real> Polyline<T> {
    pub fn new() -> Self {
        Polyline {
            x: [T::zero(); MAX_VERTICES],
            z: [T::zero(); MAX_VERTICES],
            len: 0,
        }
    }

    pub fn push(&mut self, x: T, z: T) {
        assert!(self.len < MAX_VERTICES, "built-in profile too long");
        self.x[self.len] = x;
        self.z[self.len] = z;
        self.len += 1;
    }

    pub fn xs(&self) -> &[T] {
        &self.x[..self.len]
    }

    pub fn zs(&self) -> &[T] {
        &self.z[..self.len]
    }

    /// The x of the last vertex (the road's length from its origin).
    pub fn end_x(&self) -> T {
        self.x[self.len - 1]
    }

    pub fn cast<U: Real>(&self) -> Polyline<U> {
        let mut out = Polyline::<U>::new();
        for i in 0..self.len {
            out.push(U::of(self.x[i].f64()), U::of(self.z[i].f64()));
        }
        out
    }
}

impl<T: Real> Default for Polyline<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// The obstacle track and the level track of a built-in profile, from the
/// parameters (Luo et al. §5.1; docs/ride.md §8.1 gives the reading). `None`
/// for `profile = "file"`.
pub fn builtin_track(p: &RideParams<f64>) -> Option<Polyline<f64>> {
    let code = RideParams::code(p.profile);
    let mut line = Polyline::new();
    line.push(0.0, 0.0);
    let ditch = |line: &mut Polyline<f64>, x0: f64| {
        let x1 = x0 + p.ditch_run_in_m;
        let x2 = x1 + p.ditch_width_m;
        line.push(x1, 0.0);
        line.push(x1, -p.ditch_depth_m);
        line.push(x2, -p.ditch_depth_m);
        line.push(x2, 0.0);
        x2
    };
    let step = |line: &mut Polyline<f64>, x0: f64| {
        let x1 = x0 + p.step_run_in_m;
        let x2 = x1 + p.step_length_m;
        line.push(x1, 0.0);
        line.push(x1, p.step_height_m);
        line.push(x2, p.step_height_m);
        line.push(x2, p.step_back_height_m);
        line.push(x2 + p.step_run_out_m, p.step_back_height_m);
    };
    match code {
        PROFILE_DITCH => {
            let x2 = ditch(&mut line, 0.0);
            line.push(x2 + p.ditch_run_out_m, 0.0);
        }
        PROFILE_STEP => step(&mut line, 0.0),
        PROFILE_COMBINED => {
            // One road, as Luo et al. drove it: the ditch, then the step; the
            // ditch road's 1400 mm run-out is the step road's 1400 mm run-in,
            // so step_run_in_m is the gap between them.
            let x2 = ditch(&mut line, 0.0);
            step(&mut line, x2);
        }
        PROFILE_FLAT => line.push(FLAT_LENGTH_M, 0.0),
        PROFILE_FILE => return None,
        _ => return None,
    }
    Some(line)
}

/// The left and right tracks of a built-in profile: the obstacle under the
/// track(s) `obstacle_side` names, the other level over the same length.
pub fn builtin_tracks(p: &RideParams<f64>) -> Option<(Polyline<f64>, Polyline<f64>)> {
    let obstacle = builtin_track(p)?;
    let mut level = Polyline::new();
    level.push(0.0, 0.0);
    level.push(obstacle.end_x(), 0.0);
    Some(match RideParams::code(p.obstacle_side) {
        SIDE_LEFT => (obstacle, level),
        SIDE_RIGHT => (level, obstacle),
        _ => (obstacle, obstacle),
    })
}

/// The first index i with `xs[i] >= target` (`xs.len()` if none), by
/// bisection on the non-decreasing `xs`.
#[inline(always)]
fn lower_bound<T: Real>(xs: &[T], target: T) -> usize {
    let (mut lo, mut hi) = (0usize, xs.len());
    while lo < hi {
        let mid = (lo + hi) / 2;
        if xs[mid] < target {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The wheel-centre envelope of a polyline profile (`xs` non-decreasing,
/// at least one vertex) for a rigid wheel of radius `r` centred over road
/// position `xc`: the centre height E and its slope dE/dx_c (module docs).
pub fn envelope<T: Real>(xs: &[T], zs: &[T], xc: T, r: T) -> (T, T) {
    let n = xs.len();
    let zero = T::zero();
    let mut best = T::neg_infinity();
    let mut slope = zero;
    // Level continuation before the first and after the last vertex.
    if xc <= xs[0] {
        best = zs[0] + r;
    }
    if xc >= xs[n - 1] && zs[n - 1] + r > best {
        best = zs[n - 1] + r;
    }
    let lo = lower_bound(xs, xc - r);
    let start = if lo > 0 { lo - 1 } else { 0 };
    let r2 = r * r;
    let mut i = start;
    while i < n {
        let u = xs[i] - xc;
        if u > r {
            break;
        }
        if u.abs() < r {
            let root = (r2 - u * u).sqrt();
            let h = zs[i] + root;
            if h > best {
                best = h;
                slope = u / root;
            }
        }
        if i + 1 < n {
            let dx = xs[i + 1] - xs[i];
            if dx > zero {
                let m = (zs[i + 1] - zs[i]) / dx;
                let inv = T::one() / (T::one() + m * m).sqrt();
                let xt = xc + r * m * inv;
                if xt >= xs[i] && xt <= xs[i + 1] {
                    let h = zs[i] + m * (xt - xs[i]) + r * inv;
                    if h > best {
                        best = h;
                        slope = m;
                    }
                }
            }
        }
        i += 1;
    }
    (best, slope)
}

/// The profile height under road position `x` (linear between vertices;
/// at a vertical face, the height after it; level beyond the ends).
pub fn height<T: Real>(xs: &[T], zs: &[T], x: T) -> T {
    let n = xs.len();
    if x < xs[0] {
        return zs[0];
    }
    // Last index with xs[i] <= x.
    let (mut lo, mut hi) = (0usize, n);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if xs[mid] <= x {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    let i = lo - 1;
    if i + 1 >= n {
        return zs[n - 1];
    }
    let dx = xs[i + 1] - xs[i];
    if dx > T::zero() {
        zs[i] + (zs[i + 1] - zs[i]) * (x - xs[i]) / dx
    } else {
        zs[i + 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_road_holds_the_centre_at_r() {
        let xs = [0.0f64, 1.0];
        let zs = [0.0f64, 0.0];
        for xc in [-1.0, 0.0, 0.3, 1.0, 2.0] {
            let (e, s) = envelope(&xs, &zs, xc, 0.1);
            assert!((e - 0.1).abs() < 1e-15 && s == 0.0, "{xc}: {e} {s}");
        }
    }

    #[test]
    fn a_slope_lifts_the_centre_by_r_over_cos() {
        // z = 0.2 x: centre at r/cos γ above the line at x_t, slope 0.2.
        let xs = [0.0, 10.0];
        let zs = [0.0, 2.0];
        let (r, m) = (0.3, 0.2f64);
        let (e, s) = envelope(&xs, &zs, 5.0, r);
        let expect = m * 5.0 + r * (1.0 + m * m).sqrt();
        assert!((e - expect).abs() < 1e-12 && (s - m).abs() < 1e-15);
    }

    #[test]
    fn height_interpolates_and_takes_the_upper_side_of_a_face() {
        let xs = [0.0, 1.0, 1.0, 2.0];
        let zs = [0.0, 0.0, 0.04, 0.04];
        assert_eq!(height(&xs, &zs, -1.0), 0.0);
        assert_eq!(height(&xs, &zs, 0.5), 0.0);
        assert_eq!(height(&xs, &zs, 1.0), 0.04);
        assert_eq!(height(&xs, &zs, 3.0), 0.04);
    }
}
