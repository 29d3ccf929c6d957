// Twin of src/models/ride/profile.rs: the polyline (a built-in track of the
// set-up, mirroring `chairsim::gpu::GpuPolyline`) and the exact
// wheel-radius envelope. WGSL has no slices: a `Line` names which polyline
// a function reads, and xs(line, i) / zs(line, i) stand for Rust's xs[i] /
// zs[i].

// Capacity of a built-in profile's polyline.
const MAX_VERTICES: u32 = 16u;

// A fixed-capacity polyline (Polyline<f32>; `len` as u32).
struct Polyline {
    x: array<f32, MAX_VERTICES>,
    z: array<f32, MAX_VERTICES>,
    len: u32,
}

// Where a Line's vertices are: the set-up's left or right built-in track,
// or the study tables (`tables`, at offsets x_at and z_at).
const LINE_LEFT: u32 = 0u;
const LINE_RIGHT: u32 = 1u;
const LINE_TABLE: u32 = 2u;

struct Line {
    source: u32,
    n: u32,
    x_at: u32,
    z_at: u32,
}

fn xs(l: Line, i: u32) -> f32 {
    if l.source == LINE_TABLE {
        return tables[l.x_at + i];
    }
    if l.source == LINE_LEFT {
        return rs.left.x[i];
    }
    return rs.right.x[i];
}

fn zs(l: Line, i: u32) -> f32 {
    if l.source == LINE_TABLE {
        return tables[l.z_at + i];
    }
    if l.source == LINE_LEFT {
        return rs.left.z[i];
    }
    return rs.right.z[i];
}

// The centre height E and its slope dE/dx_c (Rust's `(T, T)`).
struct Envelope {
    height: f32,
    slope: f32,
}

// −∞ and +∞ from their bits (WGSL has no infinite literals).
fn neg_infinity() -> f32 {
    return bitcast<f32>(0xff800000u);
}

fn infinity() -> f32 {
    return bitcast<f32>(0x7f800000u);
}

// lower_bound: the first index i with xs[i] >= target (n if none; `target`
// is a WGSL reserved word, hence target_x), by
// bisection.
fn lower_bound(l: Line, target_x: f32) -> u32 {
    var lo = 0u;
    var hi = l.n;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        if xs(l, mid) < target_x {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// envelope: the wheel-centre envelope of the polyline for a rigid wheel of
// radius r centred over road position xc.
fn envelope(l: Line, xc: f32, r: f32) -> Envelope {
    let n = l.n;
    var best = neg_infinity();
    var slope = 0.0;
    // Level continuation before the first and after the last vertex.
    if xc <= xs(l, 0u) {
        best = zs(l, 0u) + r;
    }
    if xc >= xs(l, n - 1u) && zs(l, n - 1u) + r > best {
        best = zs(l, n - 1u) + r;
    }
    let lo = lower_bound(l, xc - r);
    var start = 0u;
    if lo > 0u {
        start = lo - 1u;
    }
    let r2 = r * r;
    var i = start;
    // Vertex i, carried from one pass to the next, so that each pass reads
    // one vertex (i + 1) where it read two, some of them twice: each read
    // is at a runtime index, from memory (lane by lane on lavapipe), and
    // the compiler did not merge them (docs/performance.md, change 10).
    var xi = xs(l, i);
    var zi = zs(l, i);
    while i < n {
        let u = xi - xc;
        if u > r {
            break;
        }
        if abs(u) < r {
            let root = sqrt(r2 - u * u);
            let h = zi + root;
            if h > best {
                best = h;
                slope = u / root;
            }
        }
        var xn = xi;
        var zn = zi;
        if i + 1u < n {
            xn = xs(l, i + 1u);
            zn = zs(l, i + 1u);
            let dx = xn - xi;
            if dx > 0.0 {
                let m = (zn - zi) / dx;
                let inv = 1.0 / sqrt(1.0 + m * m);
                let xt = xc + r * m * inv;
                if xt >= xi && xt <= xn {
                    let h = zi + m * (xt - xi) + r * inv;
                    if h > best {
                        best = h;
                        slope = m;
                    }
                }
            }
        }
        xi = xn;
        zi = zn;
        i += 1u;
    }
    return Envelope(best, slope);
}
