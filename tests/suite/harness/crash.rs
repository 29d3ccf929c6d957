//! Crash-model scenarios for the tests.

use chairsim::models::crash::params::CrashParams;

/// The default scenario with `overrides` (registry names and values).
pub fn params(overrides: &[(&str, f64)]) -> CrashParams<f64> {
    let mut p = CrashParams::defaults();
    for (k, v) in overrides {
        assert!(p.set(k, *v), "unknown parameter {k}");
    }
    p
}

/// studies/iso7176-road.toml's fixed test: 20 g, Δv 13.3 m/s, strapped
/// chair at 45°, lap (45°) and shoulder belts, open space.
pub const ISO_7176_19: &[(&str, f64)] = &[
    ("pulse_peak_g", 20.0),
    ("pulse_delta_v_mps", 13.3),
    ("tiedowns", 1.0),
    ("tiedown_angle_deg", 45.0),
    ("lap_belt", 1.0),
    ("shoulder_belt", 1.0),
    ("lap_belt_angle_deg", 45.0),
    ("obstacle", 0.0),
];

/// studies/rail-reference.toml's fixed values: 5 g for 200 ms, a free
/// chair, the table.
pub const RAIL_REFERENCE_FIXED: [(&str, f64); 7] = [
    ("pulse_peak_g", 5.0),
    ("pulse_duration_ms", 200.0),
    ("tiedowns", 0.0),
    ("obstacle", 1.0),
    ("obstacle_height_m", 0.72),
    ("obstacle_stiffness_n_per_m", 2e5),
    ("obstacle_damping_ns_per_m", 400.0),
];

/// The rigid occupant on a chair whose wheels and seat cannot slide
/// (every friction at its maximum), in open space, under a trapezoidal
/// pulse (25 % rise), 1.4 s simulated: the tipping tests' set-up.
pub const HELD_CHAIR: &[(&str, f64)] = &[
    ("occupant_model", 1.0),
    ("mu_seat", 2.0),
    ("mu_footrest", 2.0),
    ("mu_backrest", 2.0),
    ("mu_wheel_floor", 2.0),
    ("rolling_resistance", 0.5),
    ("obstacle", 0.0),
    ("pulse_shape", 3.0),
    ("pulse_rise_fraction", 0.25),
    ("sim_duration_ms", 1400.0),
];
