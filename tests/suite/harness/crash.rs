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
