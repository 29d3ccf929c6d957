// Twin of src/comfort/annoyance.rs, the part RideOutcome's reduction
// (src/models/ride/mod.rs `finish`) calls: the annoyance rate (`Annoyance::rate`
// for Annoyance::LUO_2023) and the standard normal density it needs; the
// upper tail is normal_sf (shaders/common/dist.wgsl). The Rust twin runs in
// f64, this in f32: they agree to f32 rounding.

// Annoyance::LUO_2023: a = 0.48, b = 0.56, δ = 0.3, u_min = 0.315 m/s²,
// and what Annoyance::rate derives from them (host f64, rounded once):
// σ = (ln(1 + δ²))^½, y_lo = max(ln u_min, −b/a), y_hi = max((1 − b)/a, y_lo).
const ANNOYANCE_A = 0.48;
const ANNOYANCE_B = 0.56;
const ANNOYANCE_SIGMA = 0.29356037920852385;
const ANNOYANCE_Y_LO = -1.155182640156504;
const ANNOYANCE_Y_HI = 0.9166666666666666;

// Annoyance::rate: the expected membership of "annoyed" at a_w (closed
// form; NaN for a negative or non-finite a_w).
fn rate(a_w: f32) -> f32 {
    if !(is_finite(a_w) && a_w >= 0.0) {
        return bitcast<f32>(0x7fc00000u);
    }
    if a_w == 0.0 {
        return 0.0;
    }
    let sigma: f32 = ANNOYANCE_SIGMA;
    let mu = log(a_w) - 0.5 * sigma * sigma;
    let y_lo: f32 = ANNOYANCE_Y_LO;
    let y_hi: f32 = ANNOYANCE_Y_HI;
    let z_lo = (y_lo - mu) / sigma;
    let z_hi = (y_hi - mu) / sigma;
    let q_lo = normal_sf(z_lo);
    let q_hi = normal_sf(z_hi);
    let a: f32 = ANNOYANCE_A;
    let b: f32 = ANNOYANCE_B;
    let linear = fma(a, mu, b) * (q_lo - q_hi)
        + a * sigma * (std_normal_pdf(z_lo) - std_normal_pdf(z_hi));
    return linear + q_hi;
}

// std_normal_pdf: 1/√(2π) e^{−z²/2}.
fn std_normal_pdf(z: f32) -> f32 {
    return FRAC_1_SQRT_2PI * exp(-0.5 * z * z);
}
