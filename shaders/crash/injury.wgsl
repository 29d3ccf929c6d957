// Twin of src/models/crash/injury.rs: streaming HIC15, HIC36, 3 ms clip and peak of the
// resultant head acceleration, fed one 0.5 ms bin average at a time. Same
// layout as HeadInjury<f32> (checked by tests/suite/gpu.rs), the same sums in
// the same rounding order, and so the same maxima.

const INJURY_BIN_S: f32 = 0.0005;
const HIC15_BINS: u32 = 30u;
const HIC36_BINS: u32 = 72u;
const CLIP_BINS: u32 = 6u;
const INJURY_RING_LEN: u32 = 72u;

struct HeadInjury {
    // Bin averages of the last 72 bins, g; ring[head] is the newest.
    ring: array<f32, 72>,
    hic15: f32,
    hic36: f32,
    clip3ms_g: f32,
    peak_g: f32,
    // The Rust twin's bound of the ring, for its pruned search; not used
    // here (zero), kept for the shared layout.
    ring_bound_g: f32,
    head: u32,
    bins: u32,
}

// HeadInjury::new: all zero (a WGSL var starts zeroed).
fn head_injury_new() -> HeadInjury {
    var h: HeadInjury;
    return h;
}

// max(m, x) that keeps a NaN once seen.
fn max_nan(m: f32, x: f32) -> f32 {
    return select(m, x, x > m || is_nan(x));
}

// HeadInjury::push_bin, searching every window at every bin: the Rust
// twin's two prunings (windows longer than the bins pushed, and the whole
// search while the ring's bound cannot win) leave the maxima bit for bit as
// they are, and here made the kernel slower on lavapipe (a loop of runtime
// length and a branch that differs between scenarios, for a search that is
// a few per cent of the step: docs/performance.md), so `ring_bound_g` is
// left as it starts. The state lives in the kernel's private `injury`.
fn push_bin(mean_accel_g: f32) {
    let n = INJURY_RING_LEN;
    let head = select(injury.head + 1u, 0u, injury.head >= n - 1u);
    injury.head = head;
    injury.ring[head] = mean_accel_g;
    injury.bins = select(injury.bins + 1u, injury.bins, injury.bins == 0xffffffffu);
    injury.peak_g = max_nan(injury.peak_g, mean_accel_g);

    let bin = INJURY_BIN_S;
    var sum = 0.0;
    var low = mean_accel_g;
    var h15 = 0.0;
    var h36 = 0.0;
    var i = head;
    var j = 1u;
    while j <= HIC36_BINS {
        let a = injury.ring[i];
        sum = sum + a;
        if j <= CLIP_BINS && (a < low || is_nan(a)) {
            low = a;
        }
        let width = f32(j);
        let avg = sum / width;
        if avg > 0.0 || is_nan(avg) {
            // avg^2.5 as avg²·√avg.
            let hic = width * bin * avg * avg * sqrt(avg);
            if j <= HIC15_BINS {
                h15 = max_nan(h15, hic);
            }
            h36 = max_nan(h36, hic);
        }
        i = select(i - 1u, n - 1u, i == 0u);
        j += 1u;
    }
    injury.hic15 = max_nan(injury.hic15, h15);
    injury.hic36 = max_nan(injury.hic36, h36);
    injury.clip3ms_g = max_nan(injury.clip3ms_g, low);
}
