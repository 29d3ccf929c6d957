// Twin of src/models/crash/pulse.rs: the crash pulse a_T(t), m/s², t from the onset.
//
// The study's tables live in one storage buffer `tables` (bound by
// common/kernel.wgsl): pulse times, pulse decelerations (`globals.n_pulse`
// each), then obstacle-law deflections and forces (`globals.n_law` each).
// Empty tables are a single unused element.

// Standard gravity, m/s².
const G: f32 = 9.80665;
// Abstract (f64 in constant expressions), as the Rust twin folds `2.0 / PI`
// in f64 before rounding to f32.
const PI = 3.14159265358979323846;

struct Pulse {
    shape: u32,
    peak_mps2: f32,
    duration_s: f32,
    rise_fraction: f32,
}

fn pulse_time_s(k: u32) -> f32 {
    return tables[k];
}

fn pulse_decel_g(k: u32) -> f32 {
    return tables[globals.n_pulse + k];
}

// Pulse::new: when delta_v_mps > 0 the duration follows from ∫a dt = Δv.
fn pulse_new(shape: u32, peak_g: f32, duration_ms: f32, delta_v_mps: f32, rise_fraction: f32) -> Pulse {
    let peak = peak_g * G;
    var duration_s = duration_ms * 1e-3;
    if delta_v_mps > 0.0 && peak > 0.0 {
        var area = 1.0;
        switch shape {
            case PULSE_HALF_SINE: {
                area = 2.0 / PI;
            }
            case PULSE_TRIANGLE: {
                area = 0.5;
            }
            case PULSE_TRAPEZOID: {
                area = 1.0 - rise_fraction;
            }
            default: {}
        }
        duration_s = delta_v_mps / (peak * area);
    }
    return Pulse(shape, peak, duration_s, rise_fraction);
}

// Pulse::at: deceleration at t_s ≥ 0, m/s².
fn pulse_at(p: Pulse, t_s: f32) -> f32 {
    if p.shape == PULSE_FILE {
        return table_decel_g(t_s) * G;
    }
    if t_s < 0.0 || t_s >= p.duration_s {
        return 0.0;
    }
    let u = t_s / p.duration_s;
    let a = p.peak_mps2;
    switch p.shape {
        case PULSE_HALF_SINE: {
            return a * sin(PI * u);
        }
        case PULSE_TRIANGLE: {
            return a * (1.0 - abs(2.0 * u - 1.0));
        }
        case PULSE_RECT: {
            return a;
        }
        case PULSE_TRAPEZOID: {
            let r = p.rise_fraction;
            let ramp = min(min(u / r, (1.0 - u) / r), 1.0);
            return a * ramp;
        }
        default: {
            return 0.0;
        }
    }
}

// Linear interpolation of the tabulated pulse; zero outside the table.
fn table_decel_g(t_s: f32) -> f32 {
    let n = globals.n_pulse;
    if n < 2u || t_s < pulse_time_s(0u) || t_s > pulse_time_s(n - 1u) {
        return 0.0;
    }
    var lo = 0u;
    var hi = n - 1u;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if pulse_time_s(mid) <= t_s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let w = (t_s - pulse_time_s(lo)) / (pulse_time_s(hi) - pulse_time_s(lo));
    return pulse_decel_g(lo) + (pulse_decel_g(hi) - pulse_decel_g(lo)) * w;
}
