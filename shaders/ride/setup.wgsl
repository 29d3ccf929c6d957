// Twin of src/models/ride/setup.rs, the part the step reads: the set-up itself is
// derived on the host in f64 (RideSetup::new, static equilibrium, matrices,
// built-in road polylines) and cast to f32 exactly as the CPU engine casts
// it. The structs mirror the host-shared `chairsim::gpu::GpuRideSetup`,
// `GpuWheel`, `GpuPolyline` and `chairsim::ride::setup::PointJ<f32>`
// (checked by tests/suite/ride_gpu.rs); the host-only fields of RideSetup (mass,
// free, gz, filter_rate_hz, road_length, total_mass, cg, bodies,
// unsprung_mass, drive_front, Wheel::static_load) are left out.

const N_DOF: u32 = 15u;
const Q_Z: u32 = 0u;
const Q_PITCH: u32 = 1u;
const Q_ROLL: u32 = 2u;
const Q_PELVIS: u32 = 3u;
const Q_SPINE: u32 = 4u;
const Q_CHEST_PITCH: u32 = 5u;
const Q_CHEST_ROLL: u32 = 6u;
const Q_NECK: u32 = 7u;
const Q_HEAD_PITCH: u32 = 8u;
const Q_HEAD_ROLL: u32 = 9u;
const Q_X: u32 = 10u;
// Wheel w's suspension coordinate is Q_SUSPENSION + w.
const Q_SUSPENSION: u32 = 11u;

// Wheels: drive left, drive right, castor left, castor right.
const N_WHEELS: u32 = 4u;
// Weighted channels: chest x, y, z, head x, y, z.
const N_CHANNELS: u32 = 6u;

// Track codes (the Rust `Track` enum).
const TRACK_LEFT: u32 = 0u;
const TRACK_RIGHT: u32 = 1u;

alias Row = array<f32, N_DOF>;
alias Wheels = array<f32, N_WHEELS>;
alias Channels = array<f32, N_CHANNELS>;

// A point's displacement rows: d(X, Y, Z) = (x·q, y·q, z·q).
struct PointJ {
    x: Row,
    y: Row,
    z: Row,
}

// One wheel (Wheel<f32>; the track as a code).
struct Wheel {
    radius: f32,
    stiffness: f32,
    damping: f32,
    half_contact: f32,
    x0: f32,
    track: u32,
    jx: Row,
    jz: Row,
    bump_m: f32,
    rebound_m: f32,
}

// Everything the step needs, derived once per scenario on the host.
struct RideSetup {
    dt: f32,
    steps: u32,
    decimation: u32,
    speed: f32,
    gravity: f32,
    mass_inv: array<Row, N_DOF>,
    kg: array<Row, N_DOF>,
    q_const: Row,
    k_diag: Row,
    c_diag: Row,
    cushion_k: f32,
    cushion_c: f32,
    wheels: array<Wheel, N_WHEELS>,
    bump_stop_k: f32,
    drive_gain: f32,
    traction_mu: f32,
    drive_row: Row,
    chest: PointJ,
    head: PointJ,
    seat: PointJ,
    chest_pitch: Row,
    chest_roll: Row,
    head_pitch: Row,
    head_roll: Row,
    strapdown: f32,
    filters: array<StreamingWeighting, N_CHANNELS>,
    left: Polyline,
    right: Polyline,
    // 1 for profile = "file" (the study tables), 0 for a built-in road.
    from_file: u32,
    q0: Row,
    // Why the scenario cannot run (an outcome status); STATUS_OK (0) for
    // Rust's `None`.
    invalid: u32,
}

// tandem: the tandem-cam effective road, the mean height and mean slope of
// the wheel-radius envelopes at x ± `half` (one envelope for half = 0).
fn tandem(line: Line, x: f32, r: f32, half: f32) -> Envelope {
    if half > 0.0 {
        let e1 = envelope(line, x - half, r);
        let e2 = envelope(line, x + half, r);
        let h = 0.5;
        return Envelope(h * (e1.height + e2.height), h * (e1.slope + e2.slope));
    }
    return envelope(line, x, r);
}

// RideSetup::ground: the effective road of wheel `w` with its centre over
// road position `x`.
fn ground(w: u32, x: f32) -> Envelope {
    let wh = &rs.wheels[w];
    return tandem(track(wh.track), x, wh.radius, wh.half_contact);
}

// RideSetup::track: the polyline of `track`, the set-up's built-in one or
// the study table's.
fn track(t: u32) -> Line {
    let s = &rs;
    if s.from_file == 0u {
        if t == TRACK_LEFT {
            return Line(LINE_LEFT, s.left.len, 0u, 0u);
        }
        return Line(LINE_RIGHT, s.right.len, 0u, 0u);
    }
    let nl = globals.n_left;
    let nr = globals.n_right;
    if t == TRACK_LEFT {
        return Line(LINE_TABLE, nl, 0u, nl);
    }
    return Line(LINE_TABLE, nr, 2u * nl, 2u * nl + nr);
}
