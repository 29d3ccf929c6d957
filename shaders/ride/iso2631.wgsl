// Twins of what RideOutcome's reduction (src/ride/mod.rs `finish`) calls
// in src/comfort and src/dist.rs: the ISO 2631-1 total value
// (iso2631.rs `total_value`), seed 001's comfort classes (`comfort_class`,
// `ComfortClass::contains`), the annoyance rate (annoyance.rs
// `Annoyance::rate` for Annoyance::SEED_001) and the standard normal upper
// tail it needs (dist.rs `normal_sf`, Cody's rational approximations).
// The Rust twins run in f64 on the f32 run's sums; these run in f32, so
// they agree to f32 rounding (and a class can flip where a_v sits on a
// class boundary to within it).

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

// Annoyance::SEED_001: a = 0.48, b = 0.56, δ = 0.3, u_min = 0.315 m/s²,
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

const FRAC_1_SQRT_2PI = 0.398942280401432677939946059934;
const CODY_SPLIT = 0.66291;
const SQRT_32 = 5.656854249492380195206754896838;
const CODY_A = array<f32, 5>(
    2.2352520354606839287,
    161.02823106855587881,
    1067.6894854603709582,
    18154.981253343561249,
    0.065682337918207449113,
);
const CODY_B = array<f32, 4>(
    47.20258190468824187,
    976.09855173777669322,
    10260.932208618978205,
    45507.789335026729956,
);
const CODY_C = array<f32, 9>(
    0.39894151208813466764,
    8.8831497943883759412,
    93.506656132177855979,
    597.27027639480026226,
    2494.5375852903726711,
    6848.1904505362823326,
    11602.651437647350124,
    9842.7148383839780218,
    1.0765576773720192317e-8,
);
const CODY_D = array<f32, 8>(
    22.266688044328115691,
    235.38790178262499861,
    1519.377599407554805,
    6485.558298266760755,
    18615.571640885098091,
    34900.952721145977266,
    38912.003286093271411,
    19685.429676859990727,
);
const CODY_P = array<f32, 6>(
    0.21589853405795699,
    0.1274011611602473639,
    0.022235277870649807,
    0.001421619193227893466,
    2.9112874951168792e-5,
    0.02307344176494017303,
);
const CODY_Q = array<f32, 5>(
    1.28426009614491121,
    0.468238212480865118,
    0.0659881378689285515,
    0.00378239633202758244,
    7.29751555083966205e-5,
);

// std_normal_pdf: 1/√(2π) e^{−z²/2}.
fn std_normal_pdf(z: f32) -> f32 {
    return FRAC_1_SQRT_2PI * exp(-0.5 * z * z);
}

// cody_central: Φ(x) − ½ for |x| ≤ CODY_SPLIT.
fn cody_central(x: f32) -> f32 {
    let xsq = x * x;
    var num = CODY_A[4] * xsq;
    var den = xsq;
    for (var i = 0u; i < 3u; i++) {
        num = (num + CODY_A[i]) * xsq;
        den = (den + CODY_B[i]) * xsq;
    }
    return x * (num + CODY_A[3]) / (den + CODY_B[3]);
}

// cody_tail_scaled: Q(y)·e^{y²/2} for y > CODY_SPLIT.
fn cody_tail_scaled(y: f32) -> f32 {
    if y <= SQRT_32 {
        var num = CODY_C[8] * y;
        var den = y;
        for (var i = 0u; i < 7u; i++) {
            num = (num + CODY_C[i]) * y;
            den = (den + CODY_D[i]) * y;
        }
        return (num + CODY_C[7]) / (den + CODY_D[7]);
    }
    let z = 1.0 / (y * y);
    var num = CODY_P[5] * z;
    var den = z;
    for (var i = 0u; i < 4u; i++) {
        num = (num + CODY_P[i]) * z;
        den = (den + CODY_Q[i]) * z;
    }
    let t = z * (num + CODY_P[4]) / (den + CODY_Q[4]);
    return (FRAC_1_SQRT_2PI - t) / y;
}

// neg_half_square: −y²/2 as two parts whose exponentials are accurate.
fn neg_half_square(y: f32) -> vec2<f32> {
    let ys = trunc(y * 16.0) / 16.0;
    let del = (y - ys) * (y + ys);
    return vec2<f32>(-0.5 * ys * ys, -0.5 * del);
}

// normal_sf: the standard normal upper tail Q(x) = P(Z > x).
fn normal_sf(x: f32) -> f32 {
    let y = abs(x);
    if y <= CODY_SPLIT {
        return 0.5 - cody_central(x);
    }
    if y == infinity() {
        if x > 0.0 {
            return 0.0;
        }
        return 1.0;
    }
    let e = neg_half_square(y);
    let tail = exp(e.x) * exp(e.y) * cody_tail_scaled(y);
    if x > 0.0 {
        return tail;
    }
    return 1.0 - tail;
}
