// Twin of src/sampling/rng.rs: Philox4x32-10 (Salmon et al. 2011, Random123) with
// 32-bit arithmetic only, and the cross-backend counter layout: key = [seed
// lo, seed hi], counter = [index lo, index hi, dim, stream]. The same
// (seed, index, dim, stream) gives the same bits on every backend.

const PHILOX_M0: u32 = 0xD2511F53u;
const PHILOX_M1: u32 = 0xCD9E8D57u;
const PHILOX_W0: u32 = 0x9E3779B9u;
const PHILOX_W1: u32 = 0xBB67AE85u;
const PHILOX_ROUNDS: u32 = 10u;

// The full 64-bit product of two u32 as (hi, lo), with 16-bit limbs.
fn mulhilo_u32(a: u32, b: u32) -> vec2<u32> {
    let a0 = a & 0xFFFFu;
    let a1 = a >> 16u;
    let b0 = b & 0xFFFFu;
    let b1 = b >> 16u;
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
    let mid = (p00 >> 16u) + (p01 & 0xFFFFu) + (p10 & 0xFFFFu);
    let hi = p11 + (p01 >> 16u) + (p10 >> 16u) + (mid >> 16u);
    return vec2<u32>(hi, a * b);
}

// One Philox4x32 round.
fn philox_round(c: vec4<u32>, k: vec2<u32>) -> vec4<u32> {
    let p0 = mulhilo_u32(PHILOX_M0, c.x);
    let p1 = mulhilo_u32(PHILOX_M1, c.z);
    return vec4<u32>(p1.x ^ c.y ^ k.x, p1.y, p0.x ^ c.w ^ k.y, p0.y);
}

// Philox4x32-10 of `counter` under `key`.
fn philox4x32_10(counter: vec4<u32>, key: vec2<u32>) -> vec4<u32> {
    var c = counter;
    var k = key;
    c = philox_round(c, k);
    for (var r = 1u; r < PHILOX_ROUNDS; r++) {
        k = k + vec2<u32>(PHILOX_W0, PHILOX_W1);
        c = philox_round(c, k);
    }
    return c;
}

// One random word to a uniform f32 in (0, 1): (k + ½)·2^-23, k = a >> 9.
fn u32_to_unit_f32(a: u32) -> f32 {
    return (f32(a >> 9u) + 0.5) * (1.0 / 8388608.0);
}

// Philox::uniform_f32: the f32 uniform at counter [index lo, index hi, dim, stream].
fn uniform_f32(key: vec2<u32>, stream: u32, index_lo: u32, index_hi: u32, dim: u32) -> f32 {
    return u32_to_unit_f32(philox4x32_10(vec4<u32>(index_lo, index_hi, dim, stream), key).x);
}
