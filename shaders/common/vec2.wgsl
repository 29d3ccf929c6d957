// Twin of src/num/vec2.rs. The model's planar vector (x forward, z up) is
// WGSL's vec2<f32> with .y standing for z. Dot products and norms are spelt
// out as in the Rust twin (x·x + z·z, then sqrt) rather than through the
// dot() and length() builtins, so both sides round the same expression.

fn dot2(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.x + a.y * b.y;
}

fn norm(a: vec2<f32>) -> f32 {
    return sqrt(dot2(a, a));
}

// d/dθ of R(θ)·v is perp(R(θ)·v): the lever of a pitch rate.
fn perp(a: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(a.y, -a.x);
}

// Rotation by pitch θ (positive turns +z toward +x), given (cos θ, sin θ).
fn rot(a: vec2<f32>, c: f32, sn: f32) -> vec2<f32> {
    return vec2<f32>(c * a.x + sn * a.y, -sn * a.x + c * a.y);
}

fn rotated(a: vec2<f32>, angle: f32) -> vec2<f32> {
    return rot(a, cos(angle), sin(angle));
}

// Rust's f32::round: half away from zero (WGSL's round() is half to even).
// x − trunc(x) is exact, so the comparison is too.
fn round_half_away(x: f32) -> f32 {
    let t = trunc(x);
    return select(t, t + sign(x), abs(x - t) >= 0.5);
}

// IEEE classification on the bits: WGSL has no isnan/isinf, and compilers
// may fold float comparisons that assume finite values.
fn is_nan(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7fffffffu) > 0x7f800000u;
}

fn is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}
