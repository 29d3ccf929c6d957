// Twin of src/comfort/iso2631.rs, the part RideOutcome's reduction
// (src/models/ride/mod.rs `finish`) calls: the ISO 2631-1 total value
// (`total_value`) and Luo et al.'s comfort classes (`comfort_class`,
// `ComfortClass::contains`). The Rust twins run in f64 on the f32 run's
// sums; these run in f32, so they agree to f32 rounding (and a class can
// flip where a_v sits on a class boundary to within it).

// HEALTH_SEATED's direction factors k (x, y, z).
const HEALTH_SEATED_K = array<f32, 3>(1.4, 1.4, 1.0);

// total_value: a_v = (Σ (k a_w)²)^½.
fn total_value(a_w: array<f32, 3>, k: array<f32, 3>) -> f32 {
    var sum = 0.0;
    for (var i = 0u; i < 3u; i++) {
        sum = sum + (k[i] * a_w[i]) * (k[i] * a_w[i]);
    }
    return sqrt(sum);
}

// ComfortClass::range of each class, in code order (COMFORT_CLASSES); the
// last class has no upper bound (its `hi` is not read).
const N_COMFORT_CLASSES: u32 = 6u;
const COMFORT_LO = array<f32, 6>(0.0, 0.315, 0.5, 0.8, 1.25, 2.0);
const COMFORT_HI = array<f32, 6>(0.315, 0.63, 1.0, 1.6, 2.5, 0.0);

// ComfortClass::contains.
fn contains(c: u32, a_v: f32) -> bool {
    let lo = COMFORT_LO[c];
    let hi = COMFORT_HI[c];
    if c == 0u {
        return a_v < hi;
    }
    if c == N_COMFORT_CLASSES - 1u {
        return a_v > lo;
    }
    return a_v >= lo && a_v <= hi;
}

// comfort_class(a_v).map_or(0, comfort_code): the code of the most severe
// class holding a_v; 0 for a negative or NaN a_v.
fn comfort_class(a_v: f32) -> u32 {
    if is_nan(a_v) || a_v < 0.0 {
        return 0u;
    }
    var code = 0u;
    for (var c = 0u; c < N_COMFORT_CLASSES; c++) {
        if contains(c, a_v) {
            code = c;
        }
    }
    return code;
}
