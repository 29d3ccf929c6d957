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

use crate::num::real::{Lane, LaneCopy, LaneMask};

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
/// Layout (mirrored in WGSL): 72 bin averages, four maxima and a bound, all `T`, then two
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
    /// At least the largest value in `ring`, g (the largest when the windows
    /// were last searched, or any bin pushed since): bounds every window's
    /// HIC from above, so a search that cannot win is skipped.
    ring_bound_g: T,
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
            ring_bound_g: T::zero(),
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
    /// Two kinds of window cannot raise a maximum, and are not evaluated
    /// (the search of all 72 at every bin was about a fifth of an f32 step's
    /// time on the reference study, docs/performance.md):
    ///
    /// * windows longer than the bins pushed so far: they add only the
    ///   zeros the ring starts with, so their integral is the same and
    ///   HIC = bin·(Σ a)^2.5 / j^1.5 falls with j;
    /// * every window, while 72 bins of the ring's largest value could not
    ///   reach the HIC36 so far, nor 30 of them the HIC15 (`ring_bound_g`
    ///   bounds that value from above; the test keeps a 1 % margin, far above
    ///   the rounding of either precision, and needs the bound ≥ 1e-6 g, so
    ///   nothing it compares is subnormal).
    ///
    /// So the maxima are bit for bit those of evaluating all 72 windows at
    /// every bin (`pruned_search_equals_exhaustive_search` checks it), unless
    /// the acceleration is below about 1e-19 g, where every HIC underflows.
    ///
    /// 3 ms clip: the running maximum of min(last 6 bins), i.e. the highest
    /// level the acceleration stayed at or above for a continuous 3 ms.
    /// SAE J211 / FMVSS 208 define the clip as the level exceeded for a
    /// *cumulative* 3 ms (possibly in several pieces); this is the
    /// continuous-window variant, equal to it for single-peaked pulses and
    /// never above it otherwise.
    // Always inlined: called from the batch step's loop, it is then
    // compiled for its vector width (AVX2, AVX-512), not the baseline's
    // SSE2 (as an out-of-line function it ran at half width).
    #[inline(always)]
    pub fn push_bin(&mut self, mean_accel_g: T) {
        let n = INJURY_RING_LEN as u32;
        let head = if self.head >= n - 1 { 0 } else { self.head + 1 };
        self.head = head;
        self.ring[head as usize] = mean_accel_g;
        self.bins = self.bins.saturating_add(1);
        self.peak_g = max_nan(self.peak_g, mean_accel_g);

        // The clip: the newest six bins (zeros before the first).
        let mut low = mean_accel_g;
        let mut i = head;
        for _ in 1..CLIP_BINS {
            i = if i == 0 { n - 1 } else { i - 1 };
            let a = self.ring[i as usize];
            low = T::select(a.lt(low) | a.is_nan(), a, low);
        }
        self.clip3ms_g = max_nan(self.clip3ms_g, low);

        // No window can win while the ring's bound could not (see above).
        let bin = T::of(INJURY_BIN_S);
        let bound = max_nan(self.ring_bound_g, mean_accel_g);
        let reach = bound * bound * bound.sqrt() * T::of(1.01 * INJURY_BIN_S);
        let hopeless = bound.le(T::zero())
            | (bound.ge(T::of(1e-6))
                & (reach * T::of(HIC36_BINS as f64)).le(self.hic36)
                & (reach * T::of(HIC15_BINS as f64)).le(self.hic15));
        if hopeless.all() {
            self.ring_bound_g = bound;
            return;
        }

        let windows = self.bins.min(HIC36_BINS as u32) as usize;
        let mut sum = T::zero();
        let mut ring_max = T::zero();
        let mut h15 = T::zero();
        let mut h36 = T::zero();
        let mut i = head;
        let mut j = 1usize;
        while j <= windows {
            let a = self.ring[i as usize];
            sum = sum + a;
            ring_max = max_nan(ring_max, a);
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
        // The bins not read are the ring's initial zeros.
        self.ring_bound_g = ring_max;
        self.hic15 = max_nan(self.hic15, h15);
        self.hic36 = max_nan(self.hic36, h36);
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

/// The ring position and the bin count are the batch's, not the lane's: a
/// lane restarted with a fresh scenario (its values zeroed by `from`, a new
/// `HeadInjury`) takes the next bins at the shared position, and its windows
/// longer than its own bins read the zeros it restarted with, as a fresh
/// ring's do; the count, never below the lane's own, only widens the search
/// by windows that cannot win (see [`HeadInjury::push_bin`]).
impl<T: LaneCopy> LaneCopy for HeadInjury<T> {
    fn with_lane(self, l: usize, from: Self) -> Self {
        HeadInjury {
            ring: self.ring.with_lane(l, from.ring),
            hic15: self.hic15.with_lane(l, from.hic15),
            hic36: self.hic36.with_lane(l, from.hic36),
            clip3ms_g: self.clip3ms_g.with_lane(l, from.clip3ms_g),
            peak_g: self.peak_g.with_lane(l, from.peak_g),
            ring_bound_g: self.ring_bound_g.with_lane(l, from.ring_bound_g),
            head: self.head,
            bins: self.bins,
        }
    }
}

// SAFETY: `#[repr(C)]`; fields are `T` and `u32`, both Pod; 77 `T` followed by
// two `u32` leave no padding for T = f32 (align 4) or f64 (77·8 + 8 is a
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

    /// The search before it was pruned: every window of 1..=72 bins at
    /// every bin. Returns (HIC15, HIC36) after each bin.
    fn exhaustive<T: Real>(bins: &[f64]) -> Vec<(T, T)> {
        let mut ring = [T::zero(); INJURY_RING_LEN];
        let (mut hic15, mut hic36) = (T::zero(), T::zero());
        let bin = T::of(INJURY_BIN_S);
        let mut out = Vec::new();
        for (k, &x) in bins.iter().enumerate() {
            ring[k % INJURY_RING_LEN] = T::of(x);
            let (mut sum, mut h15, mut h36) = (T::zero(), T::zero(), T::zero());
            for j in 1..=HIC36_BINS {
                sum = sum + ring[(k + INJURY_RING_LEN * 2 - (j - 1)) % INJURY_RING_LEN];
                let width = T::of(j as f64);
                let avg = sum / width;
                if avg.gt(T::zero()) | avg.is_nan() {
                    let hic = width * bin * avg * avg * avg.sqrt();
                    if j <= HIC15_BINS {
                        h15 = max_nan(h15, hic);
                    }
                    h36 = max_nan(h36, hic);
                }
            }
            hic15 = max_nan(hic15, h15);
            hic36 = max_nan(hic36, h36);
            out.push((hic15, hic36));
        }
        out
    }

    /// Pulses that exercise both prunings: short runs, peaks that leave the
    /// ring, plateaus (where the bound sits within 1 % of the maximum), a
    /// second peak above the first, exact zeros, noise and a NaN.
    fn pruning_cases() -> Vec<Vec<f64>> {
        let mut cases = vec![vec![3.0], vec![0.0, 0.0, 7.5], vec![40.0; 150]];
        let mut two_peaks = half_sine_bins(60.0, 0.010);
        two_peaks.extend(vec![0.5; 100]);
        two_peaks.extend(half_sine_bins(90.0, 0.004));
        two_peaks.extend(vec![0.0; 80]);
        two_peaks.extend(half_sine_bins(30.0, 0.050));
        cases.push(two_peaks);
        // A decaying, noisy tail: the head at rest after a blow.
        let mut state = 12345u64;
        let mut noisy = half_sine_bins(120.0, 0.008);
        for k in 0..600 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = (state >> 40) as f64 / (1u64 << 24) as f64;
            noisy.push(80.0 * (-(k as f64) / 40.0).exp() + 2.0 * noise);
        }
        cases.push(noisy);
        let mut with_nan = vec![10.0; 100];
        with_nan.push(f64::NAN);
        with_nan.extend(vec![1.0; 100]);
        cases.push(with_nan);
        cases
    }

    fn pruned_equals_exhaustive<T: Real>() {
        for bins in pruning_cases() {
            let want = exhaustive::<T>(&bins);
            let mut h = HeadInjury::<T>::new();
            for (k, &x) in bins.iter().enumerate() {
                h.push_bin(T::of(x));
                let ring_max = h.ring.iter().fold(T::zero(), |m, &a| max_nan(m, a));
                // A NaN bound passes: it stops every skip.
                let (bound, ring_max) = (h.ring_bound_g.f64(), ring_max.f64());
                assert!(
                    bound >= ring_max || bound.is_nan(),
                    "bin {k}: bound {bound} below the ring's {ring_max}"
                );
                let (h15, h36) = want[k];
                let same = |a: T, b: T| a.f64().to_bits() == b.f64().to_bits();
                assert!(
                    same(h.hic15(), h15) && same(h.hic36(), h36),
                    "bin {k} of {}: pruned ({}, {}), exhaustive ({}, {})",
                    bins.len(),
                    h.hic15().f64(),
                    h.hic36().f64(),
                    h15.f64(),
                    h36.f64()
                );
            }
        }
    }

    #[test]
    fn pruned_search_equals_exhaustive_search() {
        pruned_equals_exhaustive::<f64>();
        pruned_equals_exhaustive::<f32>();
    }

    #[test]
    fn a_quiet_tail_skips_the_search() {
        // Once the blow has left the ring, 72 bins of the tail's level are
        // far below the HIC36, so the windows are no longer searched: the
        // bound stays where the last search left it, above every bin of
        // the tail (a search would have lowered it to 3 g), and a bin above
        // it still raises it.
        let mut bins = half_sine_bins(100.0, 0.010);
        bins.extend(vec![2.0; 200]);
        bins.push(3.0);
        bins.extend(vec![2.0; 100]);
        let mut h = HeadInjury::<f64>::new();
        for &x in &bins {
            h.push_bin(x);
        }
        assert!(h.ring_bound_g > 3.0, "the search ran in the tail");
        let above = h.ring_bound_g * 1.5;
        h.push_bin(above);
        assert_eq!(h.ring_bound_g, above);
    }

    #[test]
    fn layout_has_no_padding() {
        use std::mem::size_of;
        assert_eq!(
            size_of::<HeadInjury<f32>>(),
            (INJURY_RING_LEN + 5) * 4 + 2 * 4
        );
        assert_eq!(
            size_of::<HeadInjury<f64>>(),
            (INJURY_RING_LEN + 5) * 8 + 2 * 4
        );
        let z: HeadInjury<f32> = bytemuck::Zeroable::zeroed();
        assert_eq!(bytemuck::bytes_of(&z).len(), size_of::<HeadInjury<f32>>());
        // A zeroed state is a valid fresh state.
        let mut z: HeadInjury<f64> = bytemuck::Zeroable::zeroed();
        z.push_bin(5.0);
        assert_eq!(z.peak_g(), 5.0);
    }
}
