// Twin of src/sampling/dist.rs, the part the ride kernel's annoyance rate needs:
// the standard normal upper tail (`normal_sf`) by Cody's rational
// approximations, with their coefficients, in f32 (the Rust twin's in f64).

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
