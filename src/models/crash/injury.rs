//! Streaming head-injury metrics: HIC15, HIC36, the 3 ms clip and the peak of
//! the resultant head acceleration.
//!
//! Runs inside the per-step loop of every scenario and is ported to WGSL, so:
//! generic over [`Lane`], fixed-size arrays, no allocation, no recursion, no
//! trait objects, and a `#[repr(C)]` state with no padding.
//!
//! The caller averages the resultant head acceleration (g) over bins of
//! [`INJURY_BIN_S`] = 0.5 ms and calls [`HeadInjury::push_bin`] once per bin.
//! Windows start and end on bin boundaries, so HIC15 looks at widths of
//! 1..=30 bins and HIC36 at 1..=72 bins. Because the bin averages carry the
//! exact integral of the acceleration, the binned HIC is the continuous HIC
//! maximised over the windows on the 0.5 ms grid: never above the continuous
//! value, and within 1 % of it for pulses of 10 ms or longer (tested).
//!
//! The state keeps the last 72 bin averages rather than a running integral
//! V(t): the window integral V_k − V_{k−j} is the same quantity, bin·Σ a, but
//! summing the window afresh keeps its f32 rounding proportional to the
//! window alone, whereas differences of a running integral lose digits as V
//! grows over a long run.

use crate::num::real::{Lane, LaneMask};

/// Width of one acceleration bin, s.
pub const INJURY_BIN_S: f64 = 0.0005;
/// Bins in the longest HIC15 window (15 ms).
pub const HIC15_BINS: usize = 30;
/// Bins in the longest HIC36 window (36 ms).
pub const HIC36_BINS: usize = 72;
/// Bins in the 3 ms clip window.
pub const CLIP_BINS: usize = 6;
/// Length of the ring of bin averages: the longest window.
pub const INJURY_RING_LEN: usize = HIC36_BINS;

/// Running head-injury metrics of one scenario.
///
/// Layout (mirrored in WGSL): 72 bin averages, four maxima, all `T`, then two
/// `u32` (ring position and bin count). For f32 and f64 alike the total is a
/// multiple of the alignment, so there is no padding (checked by a test).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct HeadInjury<T> {
    /// Bin-average resultant head acceleration of the last 72 bins, g;
    /// `ring[head]` is the newest. Bins before the first are 0 (no
    /// acceleration before the pulse), so early windows are still valid.
    ring: [T; INJURY_RING_LEN],
    /// Maximum HIC over windows up to 15 ms.
    hic15: T,
    /// Maximum HIC over windows up to 36 ms.
    hic36: T,
    /// Maximum over time of the minimum of the last 6 bins, g.
    clip3ms_g: T,
    /// Maximum bin-average acceleration, g.
    peak_g: T,
    /// Index of the newest bin in `ring`.
    head: u32,
    /// Bins pushed (saturating).
    bins: u32,
}

impl<T: Lane> Default for HeadInjury<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// max(m, x) that keeps a NaN once seen: a non-finite acceleration must show
/// in the outputs (so the engine's non-finite check fires), not be skipped as
/// `f32::max` would.
#[inline(always)]
fn max_nan<T: Lane>(m: T, x: T) -> T {
    T::select(x.gt(m) | x.is_nan(), x, m)
}

impl<T: Lane> HeadInjury<T> {
    pub fn new() -> Self {
        Self {
            ring: [T::zero(); INJURY_RING_LEN],
            hic15: T::zero(),
            hic36: T::zero(),
            clip3ms_g: T::zero(),
            peak_g: T::zero(),
            head: 0,
            bins: 0,
        }
    }

    /// Adds one bin: `mean_accel_g` is the average of the resultant head
    /// acceleration over the bin, g (≥ 0).
    ///
    /// For every window of j bins (1 ≤ j ≤ 72) ending at this bin:
    /// avg = Σ a / j (= (V_k − V_{k−j}) / (j·bin)) and
    /// HIC = (j·bin)·avg^2.5 when avg > 0; the maxima over j ≤ 30 and j ≤ 72
    /// update HIC15 and HIC36. Every window ends at some bin, so the running
    /// maxima are the maxima over all grid windows of the run.
    ///
    /// 3 ms clip: the running maximum of min(last 6 bins), i.e. the highest
    /// level the acceleration stayed at or above for a continuous 3 ms.
    /// SAE J211 / FMVSS 208 define the clip as the level exceeded for a
    /// *cumulative* 3 ms (possibly in several pieces); this is the
    /// continuous-window variant, equal to it for single-peaked pulses and
    /// never above it otherwise.
    #[inline]
    pub fn push_bin(&mut self, mean_accel_g: T) {
        let n = INJURY_RING_LEN as u32;
        let head = if self.head >= n - 1 { 0 } else { self.head + 1 };
        self.head = head;
        self.ring[head as usize] = mean_accel_g;
        self.bins = self.bins.saturating_add(1);
        self.peak_g = max_nan(self.peak_g, mean_accel_g);

        let bin = T::of(INJURY_BIN_S);
        let mut sum = T::zero();
        let mut low = mean_accel_g;
        let mut h15 = T::zero();
        let mut h36 = T::zero();
        let mut i = head;
        let mut j = 1usize;
        while j <= HIC36_BINS {
            let a = self.ring[i as usize];
            sum = sum + a;
            if j <= CLIP_BINS {
                low = T::select(a.lt(low) | a.is_nan(), a, low);
            }
            let width = T::of(j as f64);
            let avg = sum / width;
            // NaN passes too, so a non-finite input propagates.
            let counts = avg.gt(T::zero()) | avg.is_nan();
            if counts.any() {
                // avg^2.5 as avg²·√avg: one sqrt instead of a pow. Lanes
                // where it does not count keep their maxima.
                let hic = width * bin * avg * avg * avg.sqrt();
                if j <= HIC15_BINS {
                    h15 = T::select(counts, max_nan(h15, hic), h15);
                }
                h36 = T::select(counts, max_nan(h36, hic), h36);
            }
            i = if i == 0 { n - 1 } else { i - 1 };
            j += 1;
        }
        self.hic15 = max_nan(self.hic15, h15);
        self.hic36 = max_nan(self.hic36, h36);
        self.clip3ms_g = max_nan(self.clip3ms_g, low);
    }

    /// HIC over windows up to 15 ms so far.
    pub fn hic15(&self) -> T {
        self.hic15
    }

    /// HIC over windows up to 36 ms so far.
    pub fn hic36(&self) -> T {
        self.hic36
    }

    /// 3 ms clip (continuous-window definition) so far, g.
    pub fn clip3ms_g(&self) -> T {
        self.clip3ms_g
    }

    /// Peak bin-average resultant acceleration so far, g.
    pub fn peak_g(&self) -> T {
        self.peak_g
    }

    /// Bins pushed (saturating at `u32::MAX`).
    pub fn bins(&self) -> u32 {
        self.bins
    }
}

// SAFETY: `#[repr(C)]`; fields are `T` and `u32`, both Pod; 76 `T` followed by
// two `u32` leave no padding for T = f32 (align 4) or f64 (76·8 + 8 is a
// multiple of 8) — `layout_has_no_padding` checks the sizes. Any bit pattern
// is a valid value (the ring index is only used modulo-checked: `push_bin`
// wraps any `head` ≥ 72 to 0 before indexing).
unsafe impl bytemuck::Zeroable for HeadInjury<f32> {}
unsafe impl bytemuck::Pod for HeadInjury<f32> {}
unsafe impl bytemuck::Zeroable for HeadInjury<f64> {}
unsafe impl bytemuck::Pod for HeadInjury<f64> {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::num::real::Real;
    use std::f64::consts::PI;

    fn run<T: Real>(bins: &[f64]) -> HeadInjury<T> {
        let mut h = HeadInjury::<T>::new();
        for &a in bins {
            h.push_bin(T::of(a));
        }
        h
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Integral of A·sin(πt/T) over [0, t] (zero outside [0, T]), g·s.
    fn half_sine_integral(a: f64, t_pulse: f64, t: f64) -> f64 {
        let t = t.clamp(0.0, t_pulse);
        a * t_pulse / PI * (1.0 - (PI * t / t_pulse).cos())
    }

    /// Bin averages of the half sine from 0 to T + 40 ms.
    fn half_sine_bins(a: f64, t_pulse: f64) -> Vec<f64> {
        let n = ((t_pulse + 0.040) / INJURY_BIN_S).round() as usize;
        (0..n)
            .map(|k| {
                let t0 = k as f64 * INJURY_BIN_S;
                let t1 = t0 + INJURY_BIN_S;
                (half_sine_integral(a, t_pulse, t1) - half_sine_integral(a, t_pulse, t0))
                    / INJURY_BIN_S
            })
            .collect()
    }

    /// Brute-force HIC of the half sine over all windows on a 0.01 ms grid
    /// with width ≤ `max_width_s`, from the exact integral. Windows outside
    /// [0, T] never win (HIC = I^2.5 / Δt^1.5 falls as Δt grows at fixed I).
    /// Returns (HIC, t1, t2).
    fn brute_hic(a: f64, t_pulse: f64, max_width_s: f64) -> (f64, f64, f64) {
        let h = 1e-5;
        let m = (t_pulse / h).round() as usize;
        let max_w = (max_width_s / h).round() as usize;
        let v: Vec<f64> = (0..=m)
            .map(|i| half_sine_integral(a, t_pulse, i as f64 * h))
            .collect();
        let mut best = (0.0, 0.0, 0.0);
        for i in 0..m {
            for k in i + 1..=(i + max_w).min(m) {
                let dt = (k - i) as f64 * h;
                let avg = (v[k] - v[i]) / dt;
                let hic = dt * avg.powf(2.5);
                if hic > best.0 {
                    best = (hic, i as f64 * h, k as f64 * h);
                }
            }
        }
        best
    }

    #[test]
    fn constant_acceleration_gives_exact_hic() {
        let a = 60.0;
        let bins = vec![a; 100]; // 50 ms > 36 ms
        let h = run::<f64>(&bins);
        assert!(rel(h.hic15(), 0.015 * a.powf(2.5)) < 1e-12, "{}", h.hic15());
        assert!(rel(h.hic36(), 0.036 * a.powf(2.5)) < 1e-12, "{}", h.hic36());
        assert_eq!(h.clip3ms_g(), a);
        assert_eq!(h.peak_g(), a);
        assert_eq!(h.bins(), 100);
        // Non-integer level too.
        let a = 47.3;
        let h = run::<f64>(&vec![a; 200]);
        assert!(rel(h.hic15(), 0.015 * a.powf(2.5)) < 1e-12);
        assert!(rel(h.hic36(), 0.036 * a.powf(2.5)) < 1e-12);
    }

    #[test]
    fn half_sine_matches_brute_force_and_window_is_centred() {
        let a = 80.0;
        for t_ms in [10.0, 20.0, 50.0] {
            let t_pulse = t_ms * 1e-3;
            let h = run::<f64>(&half_sine_bins(a, t_pulse));
            for (name, binned, width) in [("hic15", h.hic15(), 0.015), ("hic36", h.hic36(), 0.036)]
            {
                let (brute, t1, t2) = brute_hic(a, t_pulse, width);
                assert!(
                    rel(binned, brute) < 0.01,
                    "T = {t_ms} ms {name}: binned {binned}, brute {brute}"
                );
                // The grid windows are a subset of all windows.
                assert!(binned <= brute * (1.0 + 1e-9), "{name}: {binned} > {brute}");
                let centre = 0.5 * (t1 + t2);
                assert!(
                    (centre - 0.5 * t_pulse).abs() <= 1.01e-5,
                    "T = {t_ms} ms {name}: window [{t1}, {t2}] not centred"
                );
            }
            assert!(h.clip3ms_g() < h.peak_g() && h.peak_g() <= a);
        }
    }

    #[test]
    fn clip_of_rectangular_pulses() {
        let a = 42.5;
        let mut five_ms = vec![a; 10];
        five_ms.extend([0.0; 20]);
        assert_eq!(run::<f64>(&five_ms).clip3ms_g(), a);
        let mut two_ms = vec![a; 4];
        two_ms.extend([0.0; 20]);
        let h = run::<f64>(&two_ms);
        assert!(h.clip3ms_g() < a, "{}", h.clip3ms_g());
        assert_eq!(h.peak_g(), a);
    }

    #[test]
    fn f32_agrees_with_f64() {
        // A long run, so the f32 state sees many ring wraps.
        let mut bins = vec![1.0; 200];
        bins.extend(half_sine_bins(80.0, 0.020));
        bins.extend(vec![1.0; 400]);
        let d = run::<f64>(&bins);
        let s = run::<f32>(&bins);
        for (name, x, y) in [
            ("hic15", d.hic15(), s.hic15().f64()),
            ("hic36", d.hic36(), s.hic36().f64()),
            ("clip", d.clip3ms_g(), s.clip3ms_g().f64()),
            ("peak", d.peak_g(), s.peak_g().f64()),
        ] {
            assert!(rel(y, x) < 1e-4, "{name}: f32 {y}, f64 {x}");
        }
    }

    #[test]
    fn nan_propagates() {
        let mut bins = vec![10.0; 10];
        bins.push(f64::NAN);
        bins.extend(vec![10.0; 200]);
        let h = run::<f64>(&bins);
        assert!(h.hic15().is_nan() && h.hic36().is_nan());
        assert!(h.clip3ms_g().is_nan() && h.peak_g().is_nan());
    }

    #[test]
    fn layout_has_no_padding() {
        use std::mem::size_of;
        assert_eq!(
            size_of::<HeadInjury<f32>>(),
            (INJURY_RING_LEN + 4) * 4 + 2 * 4
        );
        assert_eq!(
            size_of::<HeadInjury<f64>>(),
            (INJURY_RING_LEN + 4) * 8 + 2 * 4
        );
        let z: HeadInjury<f32> = bytemuck::Zeroable::zeroed();
        assert_eq!(bytemuck::bytes_of(&z).len(), size_of::<HeadInjury<f32>>());
        // A zeroed state is a valid fresh state.
        let mut z: HeadInjury<f64> = bytemuck::Zeroable::zeroed();
        z.push_bin(5.0);
        assert_eq!(z.peak_g(), 5.0);
    }
}
