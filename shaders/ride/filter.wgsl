// Twin of src/models/ride/filter.rs: the ISO 2631-1 weightings as streaming
// biquads (transposed direct form II), coefficients designed on the host
// in f64 and cast. Mirrors `StreamingWeighting<f32>` (tests/suite/ride_gpu.rs).

const MAX_SECTIONS: u32 = 4u;
const FILTER_STATE: u32 = 8u;

struct StreamingWeighting {
    b: array<array<f32, 3>, MAX_SECTIONS>,
    a: array<array<f32, 2>, MAX_SECTIONS>,
}

// StreamingWeighting::push: weights one sample `x` of channel `c` (the
// set-up's filters[c]), advancing the state st.filter_state[c].
fn push(c: u32, x: f32) -> f32 {
    let f = &rs.filters[c];
    var u = x;
    for (var k = 0u; k < MAX_SECTIONS; k++) {
        let b = f.b[k];
        let a = f.a[k];
        let y = b[0] * u + st.filter_state[c][2u * k];
        st.filter_state[c][2u * k] = b[1] * u - a[0] * y + st.filter_state[c][2u * k + 1u];
        st.filter_state[c][2u * k + 1u] = b[2] * u - a[1] * y;
        u = y;
    }
    return u;
}
