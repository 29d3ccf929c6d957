// Twin of src/models/ride/mod.rs: the tracker, the health check, the scenario loop
// (run_setup) and the outcome reduction (finish), and the ride model's side
// of the kernel protocol (shaders/common/kernel.wgsl): its host-shared
// globals, limits and progress (src/models/ride/gpu.rs) and its hooks. One
// invocation per scenario.

// Host-shared: mirrors `chairsim::gpu::RideGlobals` (tests/suite/ride_gpu.rs).
struct RideGlobals {
    dispatch: Dispatch,
    // Points of the study's left and right road tables (0 when unused).
    n_left: u32,
    n_right: u32,
    pad0: u32,
    pad1: u32,
}

// The stability limits of the scenario's chair, radians (Limits, computed
// on the host in f64 and rounded to f32; mirrors `chairsim::gpu::GpuLimits`).
struct Limits {
    roll: f32,
    pitch_up: f32,
    pitch_down: f32,
    slip_up: f32,
    slip_down: f32,
}

// Running extremes over the run (Tracker<f32>; lift_off 0/1).
struct Tracker {
    pitch_extreme: f32,
    roll_extreme: f32,
    pitch_min: f32,
    pitch_max: f32,
    load_min: f32,
    lift_off: u32,
}

// A scenario's run between dispatches: the state, the tracker, and where
// the run stands. Host-shared (mirrors `chairsim::gpu::RideProgress`).
struct RideProgress {
    state: RideState,
    tracker: Tracker,
    run: Run,
}

// The names the kernel protocol reads.
alias Globals = RideGlobals;
alias Progress = RideProgress;
alias Outcome = RideOutcome;

@group(0) @binding(5) var<storage, read> setups: array<RideSetup>;
@group(0) @binding(6) var<storage, read> limits: array<Limits>;

// Per-invocation model state: the scenario's index `si` and its set-up
// `rs` (setups[si], copied once per dispatch: each invocation reads its
// own 4.3 kB record, which lavapipe loads lane by lane behind a bounds
// check, and reading it from the buffer at every step was most of the
// kernel's time), the Rust twin's `st` and tracker, and whether the run
// has ended; its position `k` and `status` are the protocol's.
var<private> si: u32;
var<private> rs: RideSetup;
var<private> st: RideState;
var<private> tracker: Tracker;
var<private> finished: bool;

const PI = 3.141592653589793;

// Tracker::new.
fn tracker_new() -> Tracker {
    return Tracker(st.q[Q_PITCH], st.q[Q_ROLL], st.q[Q_PITCH], st.q[Q_PITCH], infinity(), 0u);
}

// Tracker::update.
fn tracker_update(rep: RideReport) {
    let pitch = st.q[Q_PITCH];
    let roll = st.q[Q_ROLL];
    if abs(pitch) > abs(tracker.pitch_extreme) {
        tracker.pitch_extreme = pitch;
    }
    if abs(roll) > abs(tracker.roll_extreme) {
        tracker.roll_extreme = roll;
    }
    tracker.pitch_min = min(tracker.pitch_min, pitch);
    tracker.pitch_max = max(tracker.pitch_max, pitch);
    for (var w = 0u; w < N_WHEELS; w++) {
        tracker.load_min = min(tracker.load_min, rep.load[w]);
        if rep.deflection[w] <= 0.0 {
            tracker.lift_off = 1u;
        }
    }
}

// state_status: finite, and within the small-angle model's reach.
fn state_status() -> u32 {
    var finite = true;
    var bounded = true;
    for (var i = 0u; i < N_DOF; i++) {
        finite = finite && is_finite(st.q[i]) && is_finite(st.v[i]);
        bounded = bounded && abs(st.v[i]) < 50.0;
    }
    let angles = array<u32, 6>(Q_PITCH, Q_ROLL, Q_CHEST_PITCH, Q_CHEST_ROLL, Q_HEAD_PITCH, Q_HEAD_ROLL);
    for (var j = 0u; j < 6u; j++) {
        bounded = bounded && abs(st.q[angles[j]]) < 0.5;
    }
    let relative = array<u32, 3>(Q_PELVIS, Q_SPINE, Q_NECK);
    for (var j = 0u; j < 3u; j++) {
        bounded = bounded && abs(st.q[relative[j]]) < 0.2;
    }
    for (var w = 0u; w < N_WHEELS; w++) {
        bounded = bounded && abs(st.q[Q_SUSPENSION + w]) < 0.2;
    }
    if !finite {
        return STATUS_NONFINITE;
    } else if !bounded {
        return STATUS_UNSTABLE;
    }
    return STATUS_OK;
}

// The start of the run (run_setup before its loop): the initial state, the
// tracker, the status (the set-up's `invalid` code, else the health check).
fn begin_run() {
    st = initial_state();
    tracker = tracker_new();
    let invalid = rs.invalid;
    if invalid != STATUS_OK {
        status = invalid;
    } else {
        status = state_status();
    }
    finished = status != STATUS_OK;
}

// run_setup, resumable: the Rust twin's loop (step, weigh, track, a health
// check every 64 steps, stopping on a failed one) from step `k` up to step
// `end`; at the run's last step, the final health check. Sets `finished`
// when the run has ended.
fn run_setup(end: u32) {
    while k < end {
        let i = k;
        let rep = step(i);
        weigh(rep, i);
        tracker_update(rep);
        k = i + 1u;
        if i % 64u == 63u {
            status = state_status();
            if status != STATUS_OK {
                finished = true;
                return;
            }
        }
    }
    if k == rs.steps {
        status = max(status, state_status());
        finished = true;
    }
}

// finish: the outcome from the final state, the tracker and the limits.
// The Rust twin reduces in f64 (the f32 sums cast up); this reduces in f32.
fn finish(steps_done: u32, status: u32) -> RideOutcome {
    let s = &rs;
    let lim = limits[si];
    let samples = f32(max(steps_done / s.decimation, 1u));
    var aw: Channels;
    for (var c = 0u; c < N_CHANNELS; c++) {
        aw[c] = sqrt(st.sum_sq[c] / samples);
    }
    let chest_av = total_value(array<f32, 3>(aw[0], aw[1], aw[2]), HEALTH_SEATED_K);
    let head_av = total_value(array<f32, 3>(aw[3], aw[4], aw[5]), HEALTH_SEATED_K);
    let code = comfort_class(max(chest_av, head_av));
    let deg: f32 = 180.0 / PI;
    let up = max(-tracker.pitch_min, 0.0);
    let down = max(tracker.pitch_max, 0.0);
    let roll = abs(tracker.roll_extreme);
    var load_min = 0.0;
    if is_finite(tracker.load_min) {
        load_min = tracker.load_min;
    }
    return RideOutcome(
        aw[0],
        aw[1],
        aw[2],
        aw[3],
        aw[4],
        aw[5],
        chest_av,
        head_av,
        f32(code),
        100.0 * rate(chest_av),
        100.0 * rate(head_av),
        tracker.pitch_extreme * deg,
        tracker.roll_extreme * deg,
        lim.roll * deg,
        (lim.roll - roll) * deg,
        lim.pitch_up * deg,
        (lim.pitch_up - up) * deg,
        lim.pitch_down * deg,
        (lim.pitch_down - down) * deg,
        lim.slip_up * deg,
        (lim.slip_up - up) * deg,
        lim.slip_down * deg,
        (lim.slip_down - down) * deg,
        load_min,
        f32(tracker.lift_off),
        f32(status),
    );
}

// The kernel protocol's hooks.

fn begin_scenario(i: u32) {
    si = i;
    rs = setups[i];
}

fn run_length() -> u32 {
    return rs.steps;
}

fn start_run() {
    begin_run();
}

// A resumed run has not ended (the protocol leaves ended ones alone).
fn load_run(i: u32) {
    st = progress[i].state;
    tracker = progress[i].tracker;
    finished = false;
}

fn store_run(i: u32) {
    progress[i].state = st;
    progress[i].tracker = tracker;
}

fn advance_run(end: u32) -> bool {
    if !finished {
        run_setup(end);
    }
    return finished;
}

fn finish_run() -> Outcome {
    return finish(k, status);
}
