// Twin of src/models/crash/dynamics.rs: equations of motion and the fixed-step
// integrator, function for function.
//
// Differences of form, not of arithmetic: WGSL has no references into
// structs, so the per-invocation set-up `s`, state `st` and force
// accumulators `forces` are private-address-space globals (mod.wgsl) that
// these functions read and write, where the Rust twin passes `s`, `st`,
// `slip` and `f`; a contact's stick–slip element is named by its slot in
// `st.slip`. Elastic energy (for traces only) is not accumulated, and the
// step report carries only what the outcome tracker reads.

const N_CONTACTS: u32 = 25u;

const C_REAR_WHEEL: u32 = 0u;
const C_CASTOR: u32 = 1u;
const C_PLATE_EDGE_FLOOR: u32 = 2u;
const C_BACK_TOP_FLOOR: u32 = 3u;
const C_SEAT_ISCHIAL: u32 = 4u;
const C_SEAT_THIGH: u32 = 5u;
const C_BACK_PELVIS: u32 = 6u;
const C_BACK_LUMBAR: u32 = 7u;
const C_BACK_UPPER: u32 = 8u;
const C_PLATE_HEEL: u32 = 9u;
const C_PLATE_BALL: u32 = 10u;
const C_PLATE_EDGE_SOLE: u32 = 11u;
const C_OBSTACLE: u32 = 12u;
const N_OBSTACLE_SPHERES: u32 = 6u;
const C_OBSTACLE_EDGES: u32 = 23u;
const N_OBSTACLE_EDGES: u32 = 2u;
const N_OBSTACLE_PARTS: u32 = 8u;
const MAX_EDGE_DEFLECTION_M = 0.3;
const C_FLOOR: u32 = 18u;
const N_FLOOR_PARTS: u32 = 5u;

// CONTACT_PARTS codes of the obstacle spheres and of the floor parts.
fn obstacle_sphere_code(i: u32) -> u32 {
    return array<u32, 6>(1u, 2u, 3u, 4u, 5u, 7u)[i];
}

fn floor_part_code(i: u32) -> u32 {
    return array<u32, 5>(1u, 2u, 4u, 5u, 6u)[i];
}

// Same fields and layout as CrashState<f32> (checked by tests/suite/gpu.rs).
struct CrashState {
    chair_q: array<f32, 3>,
    chair_v: array<f32, 3>,
    occ_q: array<f32, 6>,
    occ_v: array<f32, 6>,
    slip: array<f32, 25>,
    entered: array<f32, 25>,
    time_s: f32,
}

// CrashState::initial.
fn initial_state() -> CrashState {
    var o: CrashState;
    o.chair_q = array<f32, 3>(s.chair_cg0.x, s.chair_cg0.y, 0.0);
    o.occ_q = array<f32, 6>(s.hip0.x, s.hip0.y, 0.0, 0.0, 0.0, 0.0);
    o.time_s = -(s.dt * f32(s.settle_steps));
    return o;
}

// The part of the Rust StepReport the outcome tracker reads.
struct StepReport {
    pulse_mps2: f32,
    occ_acc: array<f32, 6>,
    chair_acc: array<f32, 3>,
    obstacle_n: array<f32, 8>,
    obstacle_speed: array<f32, 8>,
    obstacle_part: array<u32, 8>,
    floor_n: array<f32, 5>,
    floor_speed: array<f32, 5>,
    // How far the deepest contact is past the depth it holds, m (Rust twin).
    overrun_m: f32,
    ischial_along_seat: f32,
    // Kinetic energy (J) and momentum (kg m/s) of occupant and chair, the
    // energy audit's inputs (kinetic_and_momentum).
    kinetic_j: f32,
    momentum: vec2<f32>,
}

struct OccPoint {
    p: vec2<f32>,
    v: vec2<f32>,
    a1: u32,
    w1: vec2<f32>,
    a2: u32,
    w2: vec2<f32>,
}

// Trig: (cos, sin) of the four segment angles and the chair pitch of `st`,
// computed once per state and shared by the step and the tracker.
struct Trig {
    occ: array<vec2<f32>, 4>,
    chair: vec2<f32>,
}

// Trig::of the private state `st`.
fn trig_of() -> Trig {
    let q = st.occ_q;
    let pitch = st.chair_q[2];
    return Trig(
        array<vec2<f32>, 4>(
            vec2<f32>(cos(q[2]), sin(q[2])),
            vec2<f32>(cos(q[3]), sin(q[3])),
            vec2<f32>(cos(q[4]), sin(q[4])),
            vec2<f32>(cos(q[5]), sin(q[5])),
        ),
        vec2<f32>(cos(pitch), sin(pitch)),
    );
}

struct OccFrame {
    hip: vec2<f32>,
    hip_v: vec2<f32>,
    // (cos, sin) of each segment angle.
    cs: array<vec2<f32>, 4>,
    omega: array<f32, 4>,
    neck: vec2<f32>,
    knee: vec2<f32>,
}

// OccFrame::new, from (cos, sin) of the segment angles.
fn occ_frame(q: array<f32, 6>, v: array<f32, 6>, cs: array<vec2<f32>, 4>) -> OccFrame {
    var fr: OccFrame;
    fr.cs = cs;
    fr.hip = vec2<f32>(q[0], q[1]);
    fr.hip_v = vec2<f32>(v[0], v[1]);
    fr.neck = rot(s.neck, fr.cs[TORSO].x, fr.cs[TORSO].y);
    fr.knee = rot(s.knee, fr.cs[PELVIS].x, fr.cs[PELVIS].y);
    fr.omega = array<f32, 4>(v[2], v[3], v[4], v[5]);
    return fr;
}

// OccFrame::point: a point fixed to segment `seg`, `r` relative to the
// segment origin (hip for pelvis and torso, neck for head, knee for shank).
fn point(fr: OccFrame, seg: u32, r: vec2<f32>) -> OccPoint {
    let c = fr.cs[seg];
    let rr = rot(r, c.x, c.y);
    var base = fr.hip;
    var a1 = 2u + seg;
    var w1 = vec2<f32>(0.0, 0.0);
    if seg == HEAD {
        base = fr.hip + fr.neck;
        a1 = 3u;
        w1 = perp(fr.neck);
    } else if seg == SHANK {
        base = fr.hip + fr.knee;
        a1 = 2u;
        w1 = perp(fr.knee);
    }
    let a2 = 2u + seg;
    let w2 = perp(rr);
    var o: OccPoint;
    o.p = base + rr;
    o.v = fr.hip_v + w1 * fr.omega[a1 - 2u] + w2 * fr.omega[seg];
    o.a1 = a1;
    o.w1 = w1;
    o.a2 = a2;
    o.w2 = w2;
    return o;
}

struct ChairFrame {
    cg: vec2<f32>,
    v: vec2<f32>,
    omega: f32,
    c: f32,
    sn: f32,
}

// ChairFrame::point: position, velocity and lever of a chair point.
struct ChairPoint {
    p: vec2<f32>,
    v: vec2<f32>,
    w: vec2<f32>,
}

fn chair_point(ch: ChairFrame, r: vec2<f32>) -> ChairPoint {
    let rr = rot(r, ch.c, ch.sn);
    let w = perp(rr);
    return ChairPoint(ch.cg + rr, ch.v + w * ch.omega, w);
}

// ChairFrame::at: velocity of the chair material point at `p`, and its lever.
fn chair_at(ch: ChairFrame, p: vec2<f32>) -> ChairPoint {
    let w = perp(p - ch.cg);
    return ChairPoint(p, ch.v + w * ch.omega, w);
}

// ChairFrame::surface: a chair surface in the model frame.
fn chair_surface(ch: ChairFrame, surf: Surface) -> Surface {
    return Surface(
        ch.cg + rot(surf.origin, ch.c, ch.sn),
        rot(surf.tangent, ch.c, ch.sn),
        rot(surf.normal, ch.c, ch.sn),
        surf.length,
    );
}

struct Forces {
    occ: array<f32, 6>,
    chair: array<f32, 3>,
    // How far the deepest contact is past the depth it holds (Rust twin).
    overrun_m: f32,
}

// Forces::on_occ.
fn on_occ(pt: OccPoint, f: vec2<f32>) {
    forces.occ[0] = forces.occ[0] + f.x;
    forces.occ[1] = forces.occ[1] + f.y;
    forces.occ[pt.a1] = forces.occ[pt.a1] + dot2(pt.w1, f);
    forces.occ[pt.a2] = forces.occ[pt.a2] + dot2(pt.w2, f);
}

// Forces::on_chair.
fn on_chair(w: vec2<f32>, f: vec2<f32>) {
    forces.chair[0] = forces.chair[0] + f.x;
    forces.chair[1] = forces.chair[1] + f.y;
    forces.chair[2] = forces.chair[2] + dot2(w, f);
}

// The penalty normal force of `contact_force` alone (0 out of contact).
fn contact_normal(depth: f32, depth_rate: f32, law: ContactLaw, max_depth: f32, shell_k: f32) -> f32 {
    if depth <= 0.0 || depth > max_depth {
        return 0.0;
    }
    let bottomed = max(depth - CUSHION_BOTTOM_M, 0.0);
    let shell_c = select(
        0.0,
        shell_k * (SHELL_DAMPING / SHELL_STIFFNESS),
        bottomed > 0.0 && law.damping > 0.0,
    );
    return max(
        law.stiffness * depth + law.damping * depth_rate
            + (shell_k * bottomed * bottomed + shell_c * depth_rate),
        0.0,
    );
}

// Penalty normal force and stick–slip friction; returns (N, F_t) and
// updates the element `st.slip[slot]`.
// `shell_k` > 0 (the seat and backrest) adds the padding's densification;
// 0 adds exactly zero. (The Rust twin's `PADDED` leaves the term out of the
// CPU step; here a branch instead changed the compiled rounding on lavapipe.)
fn contact_force(
    depth: f32,
    depth_rate: f32,
    vt: f32,
    law: ContactLaw,
    max_depth: f32,
    shell_k: f32,
    slot: u32,
) -> vec2<f32> {
    if depth <= 0.0 || depth > max_depth {
        st.slip[slot] = 0.0;
        return vec2<f32>(0.0, 0.0);
    }
    let k = law.stiffness;
    let normal = contact_normal(depth, depth_rate, law, max_depth, shell_k);
    let cap = law.mu * normal;
    let u = st.slip[slot] + vt * s.dt;
    let trial = -k * u - law.damping * vt;
    let ft = min(max(trial, -cap), cap);
    // Sliding: re-anchor so the spring alone carries the capped force.
    st.slip[slot] = select(u, -ft / k, abs(trial) > cap);
    return vec2<f32>(normal, ft);
}

struct Hit {
    normal: f32,
    friction: f32,
    force: vec2<f32>,
    along: f32,
}

// entered_depth: the depth a padded chair surface or edge contact acts
// with (−1 when not engaged); engages only from the front, then holds
// (Rust twin).
// An engaged contact pushed past `max_depth` has gone through: overrun.
fn entered_depth(depth: f32, closing: f32, max_depth: f32, slot: u32) -> f32 {
    let was = st.entered[slot] > 0.5;
    let from_front = depth <= 2.0 * max(closing, 0.0) * s.dt + ENTRY_SLACK_M;
    let engaged = depth > 0.0 && depth <= max_depth && (was || from_front);
    forces.overrun_m = max(forces.overrun_m, through_m(was, depth, max_depth));
    st.entered[slot] = select(0.0, 1.0, engaged);
    return select(-1.0, depth, engaged);
}

// thin_held: a thin contact keeps the plain rule; its slot only remembers
// that it engaged (Rust twin).
fn thin_held(depth: f32, max_depth: f32, slot: u32) {
    let was = st.entered[slot] > 0.5;
    forces.overrun_m = max(forces.overrun_m, through_m(was, depth, max_depth));
    st.entered[slot] = select(0.0, 1.0, depth > 0.0 && depth <= max_depth);
}

// through_m: how far past `max_depth` an engaged contact now is (−1 if not).
fn through_m(was: bool, depth: f32, max_depth: f32) -> f32 {
    return select(-1.0, depth - max_depth, was && depth > max_depth);
}

// Contact of an occupant point with a chair surface.
fn chair_surface_contact(
    ch: ChairFrame,
    surf: Surface,
    pt: OccPoint,
    law: ContactLaw,
    shell_k: f32,
    enabled: f32,
    slot: u32,
) -> Hit {
    let w = chair_surface(ch, surf);
    let o = w.origin;
    let t = w.tangent;
    let n = w.normal;
    let rel = pt.p - o;
    let along = dot2(rel, t);
    let inside = along >= 0.0 && along <= surf.length;
    let at = chair_at(ch, pt.p);
    let vrel = pt.v - at.v;
    let hold = select(MAX_PENETRATION_M, PADDED_MAX_PENETRATION_M, shell_k > 0.0);
    var depth = select(-1.0, -dot2(rel, n), inside && enabled > 0.0);
    if shell_k > 0.0 {
        depth = entered_depth(depth, -dot2(vrel, n), hold, slot);
    } else {
        thin_held(depth, hold, slot);
    }
    let nf = contact_force(
        depth,
        -dot2(vrel, n),
        dot2(vrel, t),
        law,
        hold,
        shell_k,
        slot,
    );
    let force = n * nf.x + t * nf.y;
    on_occ(pt, force);
    on_chair(at.w, -force);
    return Hit(nf.x, nf.y, force, along);
}

// A chair edge (chair-fixed point `edge`) against a flat face of an
// occupant segment.
fn edge_contact(
    ch: ChairFrame,
    edge: vec2<f32>,
    fr: OccFrame,
    seg: u32,
    origin: vec2<f32>,
    tangent: vec2<f32>,
    normal: vec2<f32>,
    length: f32,
    law: ContactLaw,
    shell_k: f32,
    enabled: f32,
    slot: u32,
) -> Hit {
    let e = chair_point(ch, edge);
    let face = Surface(origin, tangent, normal, length);
    let probe = face_probe(fr, seg, face, e.p, enabled);
    let vrel = e.v - probe.point.v;
    let hold = select(MAX_PENETRATION_M, PADDED_MAX_PENETRATION_M, shell_k > 0.0);
    var depth = probe.depth;
    if shell_k > 0.0 {
        depth = entered_depth(depth, -dot2(vrel, probe.normal), hold, slot);
    } else {
        thin_held(depth, hold, slot);
    }
    let nf = contact_force(
        depth,
        -dot2(vrel, probe.normal),
        dot2(vrel, probe.tangent),
        law,
        hold,
        shell_k,
        slot,
    );
    let force = probe.normal * nf.x + probe.tangent * nf.y;
    on_chair(e.w, force);
    on_occ(probe.point, -force);
    return Hit(nf.x, -nf.y, -force, probe.along);
}

struct FaceProbe {
    depth: f32,
    normal: vec2<f32>,
    tangent: vec2<f32>,
    along: f32,
    point: OccPoint,
}

// Where `p` lies against a flat face of an occupant segment.
fn face_probe(fr: OccFrame, seg: u32, face: Surface, p: vec2<f32>, enabled: f32) -> FaceProbe {
    let c = fr.cs[seg];
    let tangent = rot(face.tangent, c.x, c.y);
    let normal = rot(face.normal, c.x, c.y);
    let o = point(fr, seg, face.origin);
    let rel = p - o.p;
    let along = dot2(rel, tangent);
    let on_face = along >= 0.0 && along <= face.length && enabled > 0.0;
    let depth = select(-1.0, -dot2(rel, normal), on_face);
    var under = point(fr, seg, face.origin + face.tangent * min(max(along, 0.0), face.length));
    under.p = p;
    return FaceProbe(depth, normal, tangent, along, under);
}

struct BoxHit {
    depth: f32,
    normal: vec2<f32>,
}

// Sphere (centre `c`, radius `r`) against the axis-aligned obstacle box;
// inside, the depth below the face the centre came in by, remembered in
// `st.entered[slot]` (0 clear; 1 + k outside beyond face k most; 5 + k
// inside by face k). A centre that leaves across the face opposite its
// entry face has gone through: overrun (Rust twin).
fn box_depth(c: vec2<f32>, r: f32, b: ObstacleBox, slot: u32) -> BoxHit {
    let q = vec2<f32>(min(max(c.x, b.x0), b.x1), min(max(c.y, b.z0), b.z1));
    let d = c - q;
    let dist = norm(d);
    let outside = dist > 1e-9;
    // The face gaps by a running minimum and `box_gap`, not an array read
    // at a runtime index (which a GPU keeps in memory); the same values
    // and comparisons.
    var best = 0u;
    var best_gap = box_gap(c, b, 0u);
    for (var i = 1u; i < 4u; i++) {
        let gap = box_gap(c, b, i);
        if gap < best_gap {
            best = i;
            best_gap = gap;
        }
    }
    let prev = st.entered[slot];
    let was_inside = prev > 4.5;
    var entry = best;
    if was_inside {
        entry = u32(prev - 5.0);
    } else if prev > 0.5 {
        entry = u32(prev - 1.0);
    }
    if outside {
        let opposite = box_gap(c, b, entry ^ 1u);
        if was_inside && opposite < 0.0 && s.obstacle_on > 0.0 {
            forces.overrun_m = max(forces.overrun_m, -opposite);
        }
        st.entered[slot] = f32(best) + 1.0;
        return BoxHit(r - dist, d * (1.0 / dist));
    }
    st.entered[slot] = f32(entry) + 5.0;
    return BoxHit(r + box_gap(c, b, entry), box_normal(entry));
}

// How far `c` is inside the box's face k (0 x0, 1 x1, 2 z0, 3 z1).
fn box_gap(c: vec2<f32>, b: ObstacleBox, k: u32) -> f32 {
    let x = select(b.x1 - c.x, c.x - b.x0, k == 0u);
    let z = select(b.z1 - c.y, c.y - b.z0, k == 2u);
    return select(z, x, k < 2u);
}

// The outward normal of the box's face k.
fn box_normal(k: u32) -> vec2<f32> {
    let side = select(1.0, -1.0, (k & 1u) == 0u);
    return select(vec2<f32>(0.0, side), vec2<f32>(side, 0.0), k < 2u);
}

// box_clear: whether a sphere is certainly clear of the box (squared
// distance of its centre above (1.01 r)², and finite): its contact would add
// nothing, so the caller skips it.
fn box_clear(c: vec2<f32>, r: f32, b: ObstacleBox) -> bool {
    let q = vec2<f32>(min(max(c.x, b.x0), b.x1), min(max(c.y, b.z0), b.z1));
    let d = c - q;
    let d2 = dot2(d, d);
    return d2 > r * r * 1.0201 && is_finite(d2);
}

fn law_deflection_m(k: u32) -> f32 {
    return tables[2u * globals.n_pulse + k];
}

fn law_force_n(k: u32) -> f32 {
    return tables[2u * globals.n_pulse + globals.n_law + k];
}

// Force–deflection law: linear, or the tabulated law (linear interpolation,
// extrapolated with the last slope).
fn obstacle_elastic(depth: f32) -> f32 {
    if !s.obstacle_tabulated {
        return s.obstacle_law.stiffness * depth;
    }
    let n = globals.n_law;
    var i = 1u;
    while i < n - 1u && law_deflection_m(i) < depth {
        i += 1u;
    }
    let slope = (law_force_n(i) - law_force_n(i - 1u))
        / (law_deflection_m(i) - law_deflection_m(i - 1u));
    return law_force_n(i - 1u) + slope * (depth - law_deflection_m(i - 1u));
}

// Tension-only spring from a vehicle anchor to a body point: (force on the
// body, tension).
fn tether_force(t: Tether, p: vec2<f32>, v: vec2<f32>) -> vec3<f32> {
    let d = t.anchor - p;
    let len = max(norm(d), 1e-9);
    let u = d * (1.0 / len);
    let stretch = len - t.free_length;
    if stretch <= 0.0 || t.on <= 0.0 {
        return vec3<f32>(0.0, 0.0, 0.0);
    }
    let rate = -dot2(v, u);
    // Webbing's hysteresis: damped harder while it shortens.
    let c = select(BELT_DAMPING, BELT_UNLOADING_DAMPING, rate < 0.0);
    let tension = max(t.stiffness * stretch + c * rate, 0.0);
    let f = u * tension;
    return vec3<f32>(f, tension);
}

// Joint torque on the distal segment: spring and damper plus stops.
fn joint_torque(theta: f32, omega: f32, k: f32, c: f32, flex: f32, ext: f32, ks: f32, cs: f32, flex_end: f32, ext_end: f32) -> f32 {
    var tau = -k * theta - c * omega;
    tau = one_sided_stops(tau, theta, omega, flex, ext, ks, cs);
    // The end of the range of motion: the hard stop.
    return one_sided_stops(tau, theta, omega, flex_end, ext_end, JOINT_HARD_STOP_STIFFNESS, JOINT_HARD_STOP_DAMPING);
}

// one_sided_stops: a pair of stops at [flex, ext] (damping resisting only)
// added to the torque `tau`.
fn one_sided_stops(tau_in: f32, theta: f32, omega: f32, flex: f32, ext: f32, ks: f32, cs: f32) -> f32 {
    var tau = tau_in;
    let over = theta - flex;
    if over > 0.0 {
        tau = tau + min(-ks * over - cs * omega, 0.0);
    }
    let under = theta - ext;
    if under < 0.0 {
        tau = tau + max(-ks * under - cs * omega, 0.0);
    }
    return tau;
}

// cholesky_factor: factors the symmetric positive definite m in place
// (m = L Lᵀ): L in the lower triangle, with the reciprocals 1/L[j][j] on the
// diagonal (the solve multiplies by them); the upper triangle is m's.
// Always 6×6: the rigid occupant's 3×3 system is padded with an identity
// block (and its right-hand side with zeros), which leaves its three
// solutions bit-identical to the Rust twin's 3×3 solve.
//
// Column by column with a constant column, as the Rust twin is: once the
// call is inlined every loop has a constant trip count and every index is
// a constant, so the matrix lives in registers. The plain loop over a
// runtime column kept it in memory, which a GPU (and lavapipe, lane by
// lane) reads and writes slowly.
fn cholesky_factor(m: ptr<function, array<array<f32, 6>, 6>>) {
    cholesky_column(m, 0u);
    cholesky_column(m, 1u);
    cholesky_column(m, 2u);
    cholesky_column(m, 3u);
    cholesky_column(m, 4u);
    cholesky_column(m, 5u);
}

// Column j of cholesky_factor (a constant at every call).
fn cholesky_column(m: ptr<function, array<array<f32, 6>, 6>>, j: u32) {
    var d = (*m)[j][j];
    for (var k = 0u; k < j; k++) {
        d = d - (*m)[j][k] * (*m)[j][k];
    }
    d = sqrt(max(d, 1e-12));
    let inv = 1.0 / d;
    (*m)[j][j] = inv;
    for (var i = j + 1u; i < 6u; i++) {
        var sum = (*m)[i][j];
        for (var k = 0u; k < j; k++) {
            sum = sum - (*m)[i][k] * (*m)[j][k];
        }
        (*m)[i][j] = sum * inv;
    }
}

// cholesky_solve: solves L Lᵀ x = b in place for the factor of
// cholesky_factor, forward for rows 0, 1, …, then back for rows 5, …, 0 (a
// constant row at each call, as in cholesky_factor). L[1][0] = +0
// (M[1][0] = 0: the translations are decoupled), so its two terms are
// skipped where the other factor is finite, as in the Rust twin. Each row
// ends with a multiply by the stored 1/L[i][i].
fn cholesky_solve(m: ptr<function, array<array<f32, 6>, 6>>, b: ptr<function, array<f32, 6>>) {
    forward_row(m, b, 0u);
    forward_row(m, b, 1u);
    forward_row(m, b, 2u);
    forward_row(m, b, 3u);
    forward_row(m, b, 4u);
    forward_row(m, b, 5u);
    back_row(m, b, 5u);
    back_row(m, b, 4u);
    back_row(m, b, 3u);
    back_row(m, b, 2u);
    back_row(m, b, 1u);
    back_row(m, b, 0u);
}

// Row i of the forward substitution L y = b.
fn forward_row(m: ptr<function, array<array<f32, 6>, 6>>, b: ptr<function, array<f32, 6>>, i: u32) {
    var sum = (*b)[i];
    for (var k = 0u; k < i; k++) {
        if i == 1u && k == 0u && is_finite((*b)[0]) {
            continue;
        }
        sum = sum - (*m)[i][k] * (*b)[k];
    }
    (*b)[i] = sum * (*m)[i][i];
}

// Row i of the back substitution Lᵀ x = y.
fn back_row(m: ptr<function, array<array<f32, 6>, 6>>, b: ptr<function, array<f32, 6>>, i: u32) {
    var sum = (*b)[i];
    for (var k = i + 1u; k < 6u; k++) {
        if i == 0u && k == 1u && is_finite((*b)[1]) {
            continue;
        }
        sum = sum - (*m)[k][i] * (*b)[k];
    }
    (*b)[i] = sum * (*m)[i][i];
}

// segment_cgs, one segment at a time: the CG of segment `seg` as an
// occupant point. (Passing the four as an array of structs, and the matrix
// by value, doubled lavapipe's run time.)
fn segment_cg(fr: OccFrame, seg: u32) -> OccPoint {
    return point(fr, seg, s.cg[seg]);
}

// kinetic_and_momentum: occupant and chair, vehicle frame.
fn kinetic_and_momentum(fr: OccFrame, chair: ChairFrame, rep: ptr<function, StepReport>) {
    var kinetic = 0.5 * (s.chair_mass * dot2(chair.v, chair.v) + s.chair_inertia * chair.omega * chair.omega);
    var momentum = chair.v * s.chair_mass;
    for (var seg = 0u; seg < 4u; seg++) {
        let v = segment_cg(fr, seg).v;
        let w = fr.omega[seg];
        kinetic = kinetic + 0.5 * (s.seg_mass[seg] * dot2(v, v) + s.seg_inertia[seg] * w * w);
        momentum = momentum + v * s.seg_mass[seg];
    }
    (*rep).kinetic_j = kinetic;
    (*rep).momentum = momentum;
}

// The occupant mass matrix at q from the segment CG Jacobians.
fn occupant_inertia(fr: OccFrame) -> array<array<f32, 6>, 6> {
    var m: array<array<f32, 6>, 6>;
    for (var seg = 0u; seg < 4u; seg++) {
        let pt = segment_cg(fr, seg);
        let ms = s.seg_mass[seg];
        let ca = array<u32, 2>(pt.a1, pt.a2);
        let cw = array<vec2<f32>, 2>(pt.w1, pt.w2);
        m[0][0] = m[0][0] + ms;
        m[1][1] = m[1][1] + ms;
        for (var c = 0u; c < 2u; c++) {
            let a = ca[c];
            let w = cw[c];
            m[0][a] = m[0][a] + ms * w.x;
            m[1][a] = m[1][a] + ms * w.y;
            for (var c2 = 0u; c2 < 2u; c2++) {
                let a2 = ca[c2];
                m[a][a2] = m[a][a2] + ms * dot2(w, cw[c2]);
            }
        }
        m[seg + 2u][seg + 2u] = m[seg + 2u][seg + 2u] + s.seg_inertia[seg];
    }
    mirror_row(&m, 1u);
    mirror_row(&m, 2u);
    mirror_row(&m, 3u);
    mirror_row(&m, 4u);
    mirror_row(&m, 5u);
    return m;
}

// Row i of the lower triangle from the upper (a constant row at each call,
// as in cholesky_factor).
fn mirror_row(m: ptr<function, array<array<f32, 6>, 6>>, i: u32) {
    for (var j = 0u; j < i; j++) {
        (*m)[i][j] = (*m)[j][i];
    }
}

// Row i of the rigid fold Tᵀ M T: m's row i added into mr's row min(i, 2)
// (a constant row at each call, as in cholesky_factor).
fn fold_row(mr: ptr<function, array<array<f32, 6>, 6>>, m: ptr<function, array<array<f32, 6>, 6>>, i: u32) {
    let r = min(i, 2u);
    for (var j = 0u; j < 6u; j++) {
        (*mr)[r][min(j, 2u)] = (*mr)[r][min(j, 2u)] + (*m)[i][j];
    }
}

// occupant_loads: adds the velocity-product and body-load forces (load per
// unit mass `b`) into `q_force`.
fn occupant_loads(fr: OccFrame, b: vec2<f32>, q_force: ptr<function, array<f32, 6>>) {
    for (var seg = 0u; seg < 4u; seg++) {
        let pt = segment_cg(fr, seg);
        let ms = s.seg_mass[seg];
        // Centripetal acceleration of the CG (r = −perp(w)).
        let w1r = vec2<f32>(-pt.w1.y, pt.w1.x);
        let w2r = vec2<f32>(-pt.w2.y, pt.w2.x);
        let o1 = fr.omega[pt.a1 - 2u];
        let o2 = fr.omega[pt.a2 - 2u];
        let centripetal = (w1r * (o1 * o1) + w2r * (o2 * o2)) * (-1.0);
        let load = (b - centripetal) * ms;
        (*q_force)[0] = (*q_force)[0] + load.x;
        (*q_force)[1] = (*q_force)[1] + load.y;
        (*q_force)[pt.a1] = (*q_force)[pt.a1] + dot2(pt.w1, load);
        (*q_force)[pt.a2] = (*q_force)[pt.a2] + dot2(pt.w2, load);
    }
}

// Body load per unit mass at time t (model frame, m/s²) and the pulse.
struct BodyLoad {
    b: vec2<f32>,
    pulse: f32,
}

fn body_load(t: f32) -> BodyLoad {
    var a = 0.0;
    if t >= 0.0 {
        a = pulse_at(s.pulse, t);
    }
    return BodyLoad(s.gravity + vec2<f32>(s.facing * a, 0.0), a);
}

// Obstacle contact: the force–deflection law plus damping, and friction.
fn obstacle_contact(depth: f32, rate: f32, vt: f32, law: ContactLaw, slot: u32) -> vec2<f32> {
    if depth <= 0.0 {
        st.slip[slot] = 0.0;
        return vec2<f32>(0.0, 0.0);
    }
    let normal = max(obstacle_elastic(depth) + law.damping * rate, 0.0);
    let k = law.stiffness;
    let cap = law.mu * normal;
    let u = st.slip[slot] + vt * s.dt;
    let trial = -k * u - law.damping * vt;
    let ft = min(max(trial, -cap), cap);
    st.slip[slot] = select(u, -ft / k, abs(trial) > cap);
    return vec2<f32>(normal, ft);
}

// A chair point on the floor (tyre or frame): (N, F_t).
fn chair_floor(ch: ChairFrame, r: vec2<f32>, law: ContactLaw, slot: u32) -> vec2<f32> {
    let cp = chair_point(ch, r);
    let nf = contact_force(-cp.p.y, -cp.v.y, cp.v.x, law, 1e3, 0.0, slot);
    on_chair(cp.w, vec2<f32>(nf.y, nf.x));
    return nf;
}

// Forces and accelerations at the current state `st`.
fn accelerations() -> StepReport {
    return accelerations_at(trig_of());
}

// accelerations_at: accelerations given the state's Trig.
fn accelerations_at(trig: Trig) -> StepReport {
    let load = body_load(st.time_s);
    let b = load.b;
    let fr = occ_frame(st.occ_q, st.occ_v, trig.occ);
    let chair = ChairFrame(
        vec2<f32>(st.chair_q[0], st.chair_q[1]),
        vec2<f32>(st.chair_v[0], st.chair_v[1]),
        st.chair_v[2],
        trig.chair.x,
        trig.chair.y,
    );

    // --- Mass matrix, factored first (it depends on the posture alone). ---
    var m = occupant_inertia(fr);
    if s.rigid {
        // Fold the four angles into one (Tᵀ M T), padded to 6×6.
        var mr: array<array<f32, 6>, 6>;
        fold_row(&mr, &m, 0u);
        fold_row(&mr, &m, 1u);
        fold_row(&mr, &m, 2u);
        fold_row(&mr, &m, 3u);
        fold_row(&mr, &m, 4u);
        fold_row(&mr, &m, 5u);
        mr[3][3] = 1.0;
        mr[4][4] = 1.0;
        mr[5][5] = 1.0;
        m = mr;
    }
    cholesky_factor(&m);

    forces = Forces();
    forces.overrun_m = -1.0;
    var rep: StepReport;
    rep.pulse_mps2 = load.pulse;
    kinetic_and_momentum(fr, chair, &rep);

    // --- Wheelchair on the floor: tyres, and frame strikes. ---
    let rear_law = ContactLaw(s.tyre.stiffness, s.tyre.damping, s.mu_rear);
    let castor_law = ContactLaw(s.tyre.stiffness, s.tyre.damping, s.castor_mu);
    chair_floor(chair, s.rear_wheel, rear_law, C_REAR_WHEEL);
    chair_floor(chair, s.castor, castor_law, C_CASTOR);
    chair_floor(chair, s.plate_edge, s.floor_law, C_PLATE_EDGE_FLOOR);
    chair_floor(chair, s.back_top, s.floor_law, C_BACK_TOP_FLOOR);

    // Tie-down straps and chair body load.
    tiedown(chair, s.tiedown_rear);
    tiedown(chair, s.tiedown_front);
    forces.chair[0] = forces.chair[0] + s.chair_mass * b.x;
    forces.chair[1] = forces.chair[1] + s.chair_mass * b.y;

    // --- Occupant on the wheelchair. ---
    let ischial = point(fr, PELVIS, s.ischial);
    let h1 = chair_surface_contact(
        chair,
        s.seat,
        ischial,
        s.seat_law,
        SHELL_STIFFNESS,
        1.0,
        C_SEAT_ISCHIAL,
    );
    // Padded, and only while the thighs' underside faces the seat.
    let pc = fr.cs[PELVIS];
    let thigh_down = rot(s.thigh_normal, pc.x, pc.y);
    let seat_up = rot(s.seat.normal, chair.c, chair.sn);
    edge_contact(
        chair,
        s.seat_edge,
        fr,
        PELVIS,
        s.ischial,
        s.thigh_tangent,
        s.thigh_normal,
        s.thigh_length,
        s.seat_law,
        SHELL_STIFFNESS,
        select(0.0, 1.0, dot2(thigh_down, seat_up) < -0.5),
        C_SEAT_THIGH,
    );
    rep.ischial_along_seat = h1.along;
    let back_pelvis = point(fr, PELVIS, s.pelvis_back);
    chair_surface_contact(chair, s.back, back_pelvis, s.back_law, SHELL_STIFFNESS, 1.0, C_BACK_PELVIS);
    let back_lumbar = point(fr, TORSO, s.lumbar);
    chair_surface_contact(chair, s.back, back_lumbar, s.back_law, SHELL_STIFFNESS, 1.0, C_BACK_LUMBAR);
    let back_upper = point(fr, TORSO, s.upper_back);
    chair_surface_contact(chair, s.back, back_upper, s.back_law, SHELL_STIFFNESS, 1.0, C_BACK_UPPER);
    let heel = point(fr, SHANK, s.heel);
    let ball = point(fr, SHANK, s.ball);
    chair_surface_contact(chair, s.plate, heel, s.foot_law, 0.0, s.feet_on, C_PLATE_HEEL);
    chair_surface_contact(chair, s.plate, ball, s.foot_law, 0.0, s.feet_on, C_PLATE_BALL);
    // The plate's front edge against the sole.
    edge_contact(
        chair,
        s.plate_edge,
        fr,
        SHANK,
        s.heel,
        s.sole_tangent,
        s.sole_normal,
        s.foot_length,
        s.foot_law,
        0.0,
        s.feet_on,
        C_PLATE_EDGE_SOLE,
    );

    // --- Restraints. ---
    let lap_pt = point(fr, PELVIS, s.lap_belt.point);
    let lap = tether_force(s.lap_belt, lap_pt.p, lap_pt.v);
    on_occ(lap_pt, lap.xy);
    let sb_pt = point(fr, TORSO, s.shoulder_belt.point);
    let sb = tether_force(s.shoulder_belt, sb_pt.p, sb_pt.v);
    on_occ(sb_pt, sb.xy);

    // --- Secondary collision with the obstacle (vehicle-fixed box). ---
    let head = point(fr, HEAD, s.cg[HEAD]);
    let chest = point(fr, TORSO, s.chest);
    let abdomen = point(fr, TORSO, s.abdomen);
    let knee = point(fr, SHANK, vec2<f32>(0.0, 0.0));
    let toe = point(fr, SHANK, s.toe);
    obstacle_sphere(head, s.radius_head, 0u, &rep);
    obstacle_sphere(chest, s.radius_chest, 1u, &rep);
    obstacle_sphere(abdomen, s.radius_chest, 2u, &rep);
    obstacle_sphere(knee, s.radius_knee, 3u, &rep);
    obstacle_sphere(toe, s.radius_toe, 4u, &rep);
    {
        let e = chair_point(chair, s.plate_edge);
        let i = N_OBSTACLE_SPHERES - 1u;
        rep.obstacle_part[i] = obstacle_sphere_code(i);
        if box_clear(e.p, 0.02, s.obstacle) {
            st.slip[C_OBSTACLE + i] = 0.0;
            st.entered[C_OBSTACLE + i] = 0.0;
            rep.obstacle_n[i] = 0.0;
            rep.obstacle_speed[i] = 0.0;
        } else {
            let hit = box_depth(e.p, 0.02, s.obstacle, C_OBSTACLE + i);
            let depth = select(-1.0, hit.depth, s.obstacle_on > 0.0);
            let n = hit.normal;
            let t = perp(n);
            let rate = -dot2(e.v, n);
            let nf = obstacle_contact(depth, rate, dot2(e.v, t), s.obstacle_law, C_OBSTACLE + i);
            on_chair(e.w, n * nf.x + t * nf.y);
            rep.obstacle_n[i] = nf.x;
            rep.obstacle_speed[i] = rate;
        }
    }
    // The box's near-face edges against the front of the torso.
    obstacle_edge(fr, vec2<f32>(s.obstacle.x0, s.obstacle.z0), 0u, &rep);
    obstacle_edge(fr, vec2<f32>(s.obstacle.x0, s.obstacle.z1), 1u, &rep);

    // --- The chest on the thighs: a force pair between two occupant
    // segments, frictionless (no element state of its own).
    {
        let probe = face_probe(fr, PELVIS, s.thigh_top, chest.p, 1.0);
        let depth = probe.depth + s.radius_chest;
        let rate = dot2(probe.point.v - chest.v, probe.normal);
        let law = ContactLaw(CHEST_THIGH_STIFFNESS, CHEST_THIGH_DAMPING, 0.0);
        let nf = contact_normal(depth, rate, law, PADDED_MAX_PENETRATION_M, SHELL_STIFFNESS);
        let push = probe.normal * nf;
        on_occ(chest, push);
        on_occ(probe.point, -push);
    }

    // --- Body parts on the floor (after ejection or tip-over). ---
    let buttock = point(fr, PELVIS, s.ischial + vec2<f32>(0.0, 1.0) * s.radius_buttock);
    floor_part(head, s.radius_head, 0u, &rep);
    floor_part(chest, s.radius_chest, 1u, &rep);
    floor_part(knee, s.radius_knee, 2u, &rep);
    floor_part(toe, s.radius_toe, 3u, &rep);
    floor_part(buttock, s.radius_buttock, 4u, &rep);

    // --- Joints. ---
    let q = st.occ_q;
    let v = st.occ_v;
    let tl = joint_torque(
        q[3] - q[2],
        v[3] - v[2],
        s.lumbar_k,
        s.lumbar_c,
        s.lumbar_flex_stop,
        LUMBAR_EXTENSION_STOP_RAD,
        LUMBAR_STOP_STIFFNESS,
        LUMBAR_STOP_DAMPING,
        LUMBAR_FLEXION_ROM_RAD,
        LUMBAR_EXTENSION_ROM_RAD,
    );
    let tn = joint_torque(
        q[4] - q[3],
        v[4] - v[3],
        s.neck_k,
        s.neck_c,
        s.neck_flex_stop,
        NECK_EXTENSION_STOP_RAD,
        NECK_STOP_STIFFNESS,
        NECK_STOP_DAMPING,
        NECK_FLEXION_ROM_RAD,
        NECK_EXTENSION_ROM_RAD,
    );
    // Straight is 5° past the knee's extension stop.
    let straight = s.knee_ext_stop - KNEE_EXTENSION_STOP_SHORT_RAD;
    let tk = joint_torque(
        q[5] - q[2],
        v[5] - v[2],
        s.knee_k,
        s.knee_c,
        KNEE_FLEXION_STOP_RAD,
        s.knee_ext_stop,
        KNEE_STOP_STIFFNESS,
        KNEE_STOP_DAMPING,
        straight + KNEE_FLEXION_ROM_RAD,
        straight + KNEE_HYPEREXTENSION_ROM_RAD,
    );
    forces.occ[3] = forces.occ[3] + tl;
    forces.occ[2] = forces.occ[2] - tl;
    forces.occ[4] = forces.occ[4] + tn;
    forces.occ[3] = forces.occ[3] - tn;
    forces.occ[5] = forces.occ[5] + tk;
    forces.occ[2] = forces.occ[2] - tk;

    // --- Solve. ---
    var qf = forces.occ;
    occupant_loads(fr, b, &qf);
    if s.rigid {
        var br: array<f32, 6>;
        for (var i = 0u; i < 6u; i++) {
            br[min(i, 2u)] = br[min(i, 2u)] + qf[i];
        }
        cholesky_solve(&m, &br);
        rep.occ_acc = array<f32, 6>(br[0], br[1], br[2], br[2], br[2], br[2]);
    } else {
        cholesky_solve(&m, &qf);
        rep.occ_acc = qf;
    }
    let free = s.chair_free;
    rep.chair_acc = array<f32, 3>(
        forces.chair[0] / s.chair_mass * free,
        forces.chair[1] / s.chair_mass * free,
        forces.chair[2] / s.chair_inertia * free,
    );
    rep.overrun_m = forces.overrun_m;
    return rep;
}

// The parts of accelerations_at that the Rust twin runs in loops over
// body parts, one call per part with a constant index: a loop over a
// runtime index kept the contact state `st.slip`, `st.entered` and the
// report in memory, which a GPU (and lavapipe, lane by lane) reads and
// writes slowly. The arithmetic and its order are the loops'.

// A tie-down strap on the chair.
fn tiedown(chair: ChairFrame, tether: Tether) {
    let cp = chair_point(chair, tether.point);
    let tf = tether_force(tether, cp.p, cp.v);
    on_chair(cp.w, tf.xy);
}

// Obstacle sphere i of the occupant (head, chest, abdomen, knee, toe).
fn obstacle_sphere(pt: OccPoint, radius: f32, i: u32, rep: ptr<function, StepReport>) {
    (*rep).obstacle_part[i] = obstacle_sphere_code(i);
    if box_clear(pt.p, radius, s.obstacle) {
        st.slip[C_OBSTACLE + i] = 0.0;
        st.entered[C_OBSTACLE + i] = 0.0;
        (*rep).obstacle_n[i] = 0.0;
        (*rep).obstacle_speed[i] = 0.0;
        return;
    }
    let hit = box_depth(pt.p, radius, s.obstacle, C_OBSTACLE + i);
    let depth = select(-1.0, hit.depth, s.obstacle_on > 0.0);
    let n = hit.normal;
    let t = perp(n);
    let rate = -dot2(pt.v, n);
    let nf = obstacle_contact(depth, rate, dot2(pt.v, t), s.obstacle_law, C_OBSTACLE + i);
    on_occ(pt, n * nf.x + t * nf.y);
    (*rep).obstacle_n[i] = nf.x;
    (*rep).obstacle_speed[i] = rate;
}

// Near-face edge j of the box (its corner `corner`) against the front of
// the torso.
fn obstacle_edge(fr: OccFrame, corner: vec2<f32>, j: u32, rep: ptr<function, StepReport>) {
    let face = s.torso_front;
    let i = N_OBSTACLE_SPHERES + j;
    let probe = face_probe(fr, TORSO, face, corner, s.obstacle_on);
    let rate = dot2(probe.point.v, probe.normal);
    // From the face's front only, and no deeper than the obstacle law
    // can reach: past that the corner is beyond the body (Rust twin).
    let depth = entered_depth(
        probe.depth,
        rate,
        MAX_EDGE_DEFLECTION_M,
        C_OBSTACLE_EDGES + j,
    );
    let nf = obstacle_contact(
        depth,
        rate,
        -dot2(probe.point.v, probe.tangent),
        s.obstacle_law,
        C_OBSTACLE_EDGES + j,
    );
    on_occ(probe.point, -(probe.normal * nf.x + probe.tangent * nf.y));
    (*rep).obstacle_n[i] = nf.x;
    (*rep).obstacle_speed[i] = rate;
    (*rep).obstacle_part[i] = select(2u, 3u, probe.along < 0.5 * face.length);
}

// Floor part i of the occupant (head, chest, knee, toe, buttock).
fn floor_part(pt: OccPoint, radius: f32, i: u32, rep: ptr<function, StepReport>) {
    let rate = -pt.v.y;
    let depth = radius - pt.p.y;
    forces.overrun_m = max(forces.overrun_m, depth - MAX_PENETRATION_M);
    let nf = contact_force(depth, rate, pt.v.x, s.floor_law, 1e3, 0.0, C_FLOOR + i);
    on_occ(pt, vec2<f32>(0.0, 1.0) * nf.x + vec2<f32>(1.0, 0.0) * nf.y);
    (*rep).floor_n[i] = nf.x;
    (*rep).floor_speed[i] = rate;
}

// Advances `st` by one step (semi-implicit Euler; velocity decay while
// settling).
fn step() -> StepReport {
    return step_at(trig_of());
}

// step_at: step given the state's Trig (run_setup keeps the new state's
// trig_of for the tracker and the next step).
fn step_at(trig: Trig) -> StepReport {
    let rep = accelerations_at(trig);
    let dt = s.dt;
    var decay = 1.0;
    if st.time_s < 0.0 {
        decay = 1.0 - dt / SETTLE_TAU_S;
    }
    for (var i = 0u; i < 6u; i++) {
        st.occ_v[i] = (st.occ_v[i] + rep.occ_acc[i] * dt) * decay;
        st.occ_q[i] = st.occ_q[i] + st.occ_v[i] * dt;
    }
    for (var i = 0u; i < 3u; i++) {
        st.chair_v[i] = (st.chair_v[i] + rep.chair_acc[i] * dt) * decay;
        st.chair_q[i] = st.chair_q[i] + st.chair_v[i] * dt;
    }
    st.time_s = st.time_s + dt;
    return rep;
}
