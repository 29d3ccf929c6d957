// Twin of src/models/ride/dynamics.rs: the forces, the semi-implicit Euler step
// and the in-step weighting, on the invocation's private state `st` and
// its set-up rs. Not mirrored: mechanical_energy (tests and traces
// only).

// The integrated state of one scenario. Host-shared through RideProgress
// (mirrors `RideState<f32>`, checked by tests/suite/ride_gpu.rs).
struct RideState {
    q: Row,
    v: Row,
    filter_state: array<array<f32, FILTER_STATE>, N_CHANNELS>,
    block: Channels,
    sum_sq: Channels,
    weighted: Channels,
}

// What one step computed, for the tracker (RideReport<f32>; private).
struct RideReport {
    acc: Row,
    wheel_x: Wheels,
    envelope: Wheels,
    deflection: Wheels,
    load: Wheels,
    cushion_n: f32,
    stop_n: Wheels,
    traction_n: f32,
    signals: Channels,
    seat_az: f32,
}

// RideState::initial: at rest in the set-up's static equilibrium, filters
// at zero.
fn initial_state() -> RideState {
    var st0: RideState;
    st0.q = rs.q0;
    return st0;
}

fn dot(a: Row, b: Row) -> f32 {
    var s = 0.0;
    for (var i = 0u; i < N_DOF; i++) {
        s = s + a[i] * b[i];
    }
    return s;
}

// time_of: step i's time, i · dt (not a running sum).
fn time_of(i: u32) -> f32 {
    return f32(i) * rs.dt;
}

// forces: the generalised force and the contact report at the state st,
// step i.
fn forces(i: u32, rep: ptr<function, RideReport>) -> Row {
    let s = &rs;
    let q = st.q;
    let v = st.v;
    var f = s.q_const;
    // Row by row with a constant row (see wheel_contact).
    stiffness_row(0u, q, v, &f);
    stiffness_row(1u, q, v, &f);
    stiffness_row(2u, q, v, &f);
    stiffness_row(3u, q, v, &f);
    stiffness_row(4u, q, v, &f);
    stiffness_row(5u, q, v, &f);
    stiffness_row(6u, q, v, &f);
    stiffness_row(7u, q, v, &f);
    stiffness_row(8u, q, v, &f);
    stiffness_row(9u, q, v, &f);
    stiffness_row(10u, q, v, &f);
    stiffness_row(11u, q, v, &f);
    stiffness_row(12u, q, v, &f);
    stiffness_row(13u, q, v, &f);
    stiffness_row(14u, q, v, &f);
    let compression = -q[Q_PELVIS];
    var cushion = 0.0;
    if compression > 0.0 {
        cushion = max(s.cushion_k * compression - s.cushion_c * v[Q_PELVIS], 0.0);
    }
    f[Q_PELVIS] = f[Q_PELVIS] + cushion;
    (*rep).cushion_n = cushion;

    let travel = s.speed * time_of(i);
    wheel_contact(0u, travel, q, v, &f, rep);
    wheel_contact(1u, travel, q, v, &f, rep);
    wheel_contact(2u, travel, q, v, &f, rep);
    wheel_contact(3u, travel, q, v, &f, rep);
    // The suspensions' end stops (zero without suspension).
    for (var w = 0u; w < N_WHEELS; w++) {
        let wh = &s.wheels[w];
        let sw = q[Q_SUSPENSION + w];
        let stop = s.bump_stop_k * (max(-wh.rebound_m - sw, 0.0) - max(sw - wh.bump_m, 0.0));
        f[Q_SUSPENSION + w] = f[Q_SUSPENSION + w] + stop;
        (*rep).stop_n[w] = stop;
    }
    // The drive's speed loop, traction-limited, at the drive contacts.
    let cap = s.traction_mu * ((*rep).load[0] + (*rep).load[1]);
    let traction = min(max(-s.drive_gain * v[Q_X], -cap), cap);
    for (var k = 0u; k < N_DOF; k++) {
        f[k] = f[k] + traction * s.drive_row[k];
    }
    (*rep).traction_n = traction;
    return f;
}

// Row r of the spring and damper forces: f[r] −= (K q)[r] + k_r q_r +
// c_r v_r, the sum (K q)[r] in the plain loop's order.
fn stiffness_row(r: u32, q: Row, v: Row, f: ptr<function, Row>) {
    let s = &rs;
    let kq = dot(s.kg[r], q);
    (*f)[r] = (*f)[r] - kq - s.k_diag[r] * q[r] - s.c_diag[r] * v[r];
}

// Wheel w's tyre on the ground, into the generalised force `f` and the
// report: the body of the Rust twin's loop over the wheels, one call per
// wheel with a constant index (a loop over a runtime index, which the
// profile search inside keeps rolled, kept the set-up, the force and the
// report in memory, read lane by lane on lavapipe).
fn wheel_contact(w: u32, travel: f32, q: Row, v: Row, f: ptr<function, Row>, rep: ptr<function, RideReport>) {
    let s = &rs;
    let wh = &s.wheels[w];
    let xw = wh.x0 + travel + dot(wh.jx, q);
    let xdot = s.speed + dot(wh.jx, v);
    let zw = wh.radius + dot(wh.jz, q);
    let zdot = dot(wh.jz, v);
    let g = ground(w, xw);
    let e = g.height;
    let de = g.slope;
    let defl = e - zw;
    // Radial tyre: deflection and rate along the contact normal.
    let cos_a = 1.0 / sqrt(1.0 + de * de);
    var load = 0.0;
    if defl > 0.0 {
        load = max((wh.stiffness * defl + wh.damping * (de * xdot - zdot)) * cos_a, 0.0);
    }
    let lc = load * cos_a;
    for (var k = 0u; k < N_DOF; k++) {
        (*f)[k] = (*f)[k] + lc * (wh.jz[k] - de * wh.jx[k]);
    }
    (*rep).wheel_x[w] = xw;
    (*rep).envelope[w] = e;
    (*rep).deflection[w] = defl;
    (*rep).load[w] = load;
}

// step: advances st by one step from step index i; returns the report
// (accelerations and signals at the step's start).
fn step(i: u32) -> RideReport {
    let s = &rs;
    var rep: RideReport;
    let f = forces(i, &rep);
    // M⁻¹ f row by row with a constant row (see wheel_contact); each row
    // the plain loop's sum, a + m[r][c] f[c] from c = 0.
    var acc: Row;
    acc[0u] = dot(s.mass_inv[0u], f);
    acc[1u] = dot(s.mass_inv[1u], f);
    acc[2u] = dot(s.mass_inv[2u], f);
    acc[3u] = dot(s.mass_inv[3u], f);
    acc[4u] = dot(s.mass_inv[4u], f);
    acc[5u] = dot(s.mass_inv[5u], f);
    acc[6u] = dot(s.mass_inv[6u], f);
    acc[7u] = dot(s.mass_inv[7u], f);
    acc[8u] = dot(s.mass_inv[8u], f);
    acc[9u] = dot(s.mass_inv[9u], f);
    acc[10u] = dot(s.mass_inv[10u], f);
    acc[11u] = dot(s.mass_inv[11u], f);
    acc[12u] = dot(s.mass_inv[12u], f);
    acc[13u] = dot(s.mass_inv[13u], f);
    acc[14u] = dot(s.mass_inv[14u], f);
    rep.acc = acc;

    // Chest and head signals at this instant.
    let g = s.gravity;
    var dq: Row;
    for (var k = 0u; k < N_DOF; k++) {
        dq[k] = st.q[k] - s.q0[k];
    }
    let tilt = array<f32, 4>(
        dot(s.chest_pitch, dq),
        dot(s.chest_roll, dq),
        dot(s.head_pitch, dq),
        dot(s.head_roll, dq),
    );
    let sd = s.strapdown * g;
    rep.signals = Channels(
        dot(s.chest.x, acc) - sd * tilt[0],
        dot(s.chest.y, acc) - sd * tilt[1],
        dot(s.chest.z, acc),
        dot(s.head.x, acc) - sd * tilt[2],
        dot(s.head.y, acc) - sd * tilt[3],
        dot(s.head.z, acc),
    );
    rep.seat_az = dot(s.seat.z, acc);

    let dt = s.dt;
    for (var k = 0u; k < N_DOF; k++) {
        st.v[k] = st.v[k] + acc[k] * dt;
        st.q[k] = st.q[k] + st.v[k] * dt;
    }
    return rep;
}

// weigh: feeds step i's signals into the weighting filters; every
// `decimation` steps the block mean is one filter sample, weighted and
// squared into the running sums.
fn weigh(rep: RideReport, i: u32) {
    let s = &rs;
    for (var c = 0u; c < N_CHANNELS; c++) {
        st.block[c] = st.block[c] + rep.signals[c];
    }
    if (i + 1u) % s.decimation == 0u {
        let inv = 1.0 / f32(s.decimation);
        for (var c = 0u; c < N_CHANNELS; c++) {
            let y = push(c, st.block[c] * inv);
            st.sum_sq[c] = st.sum_sq[c] + y * y;
            st.weighted[c] = y;
            st.block[c] = 0.0;
        }
    }
}
