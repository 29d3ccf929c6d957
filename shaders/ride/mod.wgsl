// Twin of src/ride/mod.rs: the tracker, the health check, the scenario loop
// (run_setup) and the outcome reduction (finish), and the kernel entry
// point. One invocation per scenario.

// Host-shared: mirrors `chairsim::gpu::RideGlobals` (tests/ride_gpu.rs).
struct RideGlobals {
    // Scenarios in this dispatch.
    n_scenarios: u32,
    // This dispatch advances every scenario from step `step_begin` to
    // `step_end` of its run (clipped to its length).
    step_begin: u32,
    step_end: u32,
    // Points of the study's left and right road tables (0 when unused).
    n_left: u32,
    n_right: u32,
    // Iterations of the canary loop (CANARY_LOOPS, 2).
    canary: u32,
    pad1: u32,
    pad2: u32,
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

// A scenario's run between dispatches: the state, the tracker, the steps
// taken (Rust's `done`), the health status and whether the run has ended.
// Host-shared (mirrors `chairsim::gpu::RideProgress`).
struct RideProgress {
    state: RideState,
    tracker: Tracker,
    step: u32,
    status: u32,
    finished: u32,
    pad0: u32,
}

@group(0) @binding(0) var<uniform> globals: RideGlobals;
@group(0) @binding(1) var<storage, read> setups: array<RideSetup>;
@group(0) @binding(2) var<storage, read> limits: array<Limits>;
// The study's road tables: left x, left z, right x, right z.
@group(0) @binding(3) var<storage, read> tables: array<f32>;
@group(0) @binding(4) var<storage, read_write> outcomes: array<RideOutcome>;
@group(0) @binding(5) var<storage, read_write> progress: array<RideProgress>;
// Scenarios that found their run not where this dispatch expects it: a
// driver cut a loop short (lavapipe caps loop iterations per invocation).
@group(0) @binding(6) var<storage, read_write> faults: atomic<u32>;

// Per-invocation model state: the scenario's index (its set-up is
// setups[si], read in place), the Rust twin's `st` and tracker, and the
// run's position: `k` steps taken, health `status`, `finished`.
var<private> si: u32;
var<private> st: RideState;
var<private> tracker: Tracker;
var<private> k: u32;
var<private> status: u32;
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
    k = 0u;
    let invalid = setups[si].invalid;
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
    if k == setups[si].steps {
        status = max(status, state_status());
        finished = true;
    }
}

// finish: the outcome from the final state, the tracker and the limits.
// The Rust twin reduces in f64 (the f32 sums cast up); this reduces in f32.
fn finish(steps_done: u32, status: u32) -> RideOutcome {
    let s = &setups[si];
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

// RideProgress::finished: 0 running, 1 ended (outcome written), FAULTED.
const FAULTED: u32 = 2u;

fn load(i: u32) {
    st = progress[i].state;
    tracker = progress[i].tracker;
    k = progress[i].step;
    status = progress[i].status;
    finished = progress[i].finished != 0u;
}

fn store(i: u32) {
    progress[i] = RideProgress(st, tracker, k, status, u32(finished), 0u);
}

// simulate: one scenario per invocation; each dispatch advances it by the
// steps [step_begin, step_end), and the one in which its run ends writes
// its outcome.
@compute @workgroup_size(64)
fn simulate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= globals.n_scenarios {
        return;
    }
    si = i;
    if globals.step_begin == 0u {
        begin_run();
    } else {
        if progress[i].finished != 0u {
            return;
        }
        load(i);
        if k != globals.step_begin {
            fault(i);
            return;
        }
    }
    var out: RideOutcome;
    var end = k;
    if !finished {
        end = min(globals.step_end, setups[si].steps);
        run_setup(end);
    }
    if finished {
        out = finish(k, status);
    }
    if !loops_intact() || (!finished && k != end) {
        fault(i);
        return;
    }
    if finished {
        outcomes[i] = out;
    }
    store(i);
}

// The canary: a loop of `globals.canary` iterations, run last. Lavapipe
// ends every loop of an invocation once 65 535 iterations have run in
// total, so a dispatch that met the limit anywhere (in the middle of a
// step, where no step count would show it) runs fewer.
fn loops_intact() -> bool {
    var n = 0u;
    for (var j = 0u; j < globals.canary; j++) {
        n += 1u;
    }
    return n == globals.canary;
}

// A scenario whose run is not where the dispatch expects it, or whose
// loops were cut short: counted once, and left unfinished (its outcome
// keeps the host's status −1).
fn fault(i: u32) {
    atomicAdd(&faults, 1u);
    progress[i].finished = FAULTED;
}
