//! ISO 2631-1 frequency weighting, one sample at a time, with fixed-size
//! state: the ride step weights the chest and head signals as it goes, so a
//! scenario needs no time-history buffer.
//!
//! The coefficients are [`crate::comfort::WeightingFilter`]'s — the same
//! bilinear-transform biquads, pre-warped at each section's pole frequency,
//! designed once per scenario in f64 — and the recursion is the same
//! transposed direct form II, here in the engine's float type. A weighting
//! with fewer than [`MAX_SECTIONS`] sections (Wd has three) is padded with
//! identity sections, so every channel runs the same loop.
//!
//! `comfort::WeightingFilter::apply` works on a whole record; this streams
//! it. The test `streaming_weighting_matches_the_record_filter` checks the
//! two agree sample for sample.

use crate::comfort::{Weighting, WeightingError, WeightingFilter};
use crate::num::real::Real;

/// Largest number of second-order sections of a weighting (Wk, Wj, Wf: 4).
pub const MAX_SECTIONS: usize = 4;
/// State words per channel: two per section.
pub const FILTER_STATE: usize = 2 * MAX_SECTIONS;

/// A weighting filter's coefficients, padded to [`MAX_SECTIONS`] sections.
/// `#[repr(C)]`: the GPU set-up (`chairsim::gpu::GpuRideSetup`) holds it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StreamingWeighting<T> {
    /// Numerators b0, b1, b2 of each section.
    pub b: [[T; 3]; MAX_SECTIONS],
    /// Denominators a1, a2 of each section (a0 = 1).
    pub a: [[T; 2]; MAX_SECTIONS],
}

// SAFETY: `#[repr(C)]` with only arrays of `T`: no padding, any bits valid.
unsafe impl bytemuck::Zeroable for StreamingWeighting<f32> {}
unsafe impl bytemuck::Pod for StreamingWeighting<f32> {}

impl StreamingWeighting<f64> {
    /// The digital weighting `w` for sample rate `fs_hz` (refused below the
    /// weighting's sample-rate floor, as `WeightingFilter::new` does).
    pub fn new(w: Weighting, fs_hz: f64) -> Result<Self, WeightingError> {
        let f = WeightingFilter::new(w, fs_hz)?;
        let mut out = StreamingWeighting {
            b: [[1.0, 0.0, 0.0]; MAX_SECTIONS],
            a: [[0.0, 0.0]; MAX_SECTIONS],
        };
        for (k, s) in f.sections().iter().enumerate() {
            out.b[k] = s.b;
            out.a[k] = s.a;
        }
        Ok(out)
    }
}

impl<T: Real> StreamingWeighting<T> {
    pub fn cast<U: Real>(&self) -> StreamingWeighting<U> {
        let mut out = StreamingWeighting {
            b: [[U::zero(); 3]; MAX_SECTIONS],
            a: [[U::zero(); 2]; MAX_SECTIONS],
        };
        for k in 0..MAX_SECTIONS {
            for j in 0..3 {
                out.b[k][j] = U::of(self.b[k][j].f64());
            }
            for j in 0..2 {
                out.a[k][j] = U::of(self.a[k][j].f64());
            }
        }
        out
    }

    /// Weights one sample `x`, advancing `state` (zero before the first
    /// sample: the signal is taken as zero before the record starts).
    #[inline(always)]
    pub fn push(&self, state: &mut [T; FILTER_STATE], x: T) -> T {
        let mut u = x;
        for k in 0..MAX_SECTIONS {
            let b = self.b[k];
            let a = self.a[k];
            let y = b[0] * u + state[2 * k];
            state[2 * k] = b[1] * u - a[0] * y + state[2 * k + 1];
            state[2 * k + 1] = b[2] * u - a[1] * y;
            u = y;
        }
        u
    }
}
