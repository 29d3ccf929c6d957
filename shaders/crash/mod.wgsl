// Twin of src/models/crash/mod.rs: the outcome tracker and the scenario loop
// (settle, then integrate from the pulse onset), and the crash model's side
// of the kernel protocol (shaders/common/kernel.wgsl): its host-shared
// globals and progress (src/models/crash/gpu.rs), its hooks, and the `probe` entry
// point. One invocation per scenario.

// Host-shared: mirrors `chairsim::gpu::CrashGlobals` (checked by
// tests/suite/gpu.rs).
struct CrashGlobals {
    dispatch: Dispatch,
    // Rows of the tabulated pulse and of the obstacle law (0 when unused).
    n_pulse: u32,
    n_law: u32,
    pad0: u32,
    pad1: u32,
}

// A scenario's run between dispatches: the state, the head-injury and
// outcome trackers, and where the run stands. Host-shared (mirrors
// `chairsim::gpu::CrashProgress`, checked by tests/suite/gpu.rs).
struct CrashProgress {
    state: CrashState,
    // With the state, an even number of words: Tracker (8-aligned)
    // follows with no padding, as in the Rust mirror.
    injury: HeadInjury,
    tracker: Tracker,
    run: Run,
}

// The names the kernel protocol reads.
alias Globals = CrashGlobals;
alias Progress = CrashProgress;
alias Outcome = CrashOutcome;

@group(0) @binding(5) var<storage, read> params: array<CrashParams>;

// Per-invocation model state (the Rust twin's `s`, `st`, `f` and tracker);
// the run's position `k` and `status` are the protocol's.
var<private> s: Setup;
var<private> st: CrashState;
var<private> forces: Forces;
var<private> tracker: Tracker;
var<private> injury: HeadInjury;

// World positions of the tracked points.
struct Points {
    head: vec2<f32>,
    knee: vec2<f32>,
    hip: vec2<f32>,
    chair: vec2<f32>,
    // Hip along the seat, relative to the chair.
    hip_on_seat: f32,
    rear_wheel_z: f32,
    castor_z: f32,
}

// `trig` is the state's Trig: rot(v, c, s) with its (cos, sin) is
// rotated(v, angle).
fn points(trig: Trig) -> Points {
    let q = st.occ_q;
    let pelvis = trig.occ[PELVIS];
    let torso = trig.occ[TORSO];
    let head_cs = trig.occ[HEAD];
    let pc = trig.chair.x;
    let ps = trig.chair.y;
    let hip = vec2<f32>(q[0], q[1]);
    let neck = rot(s.neck, torso.x, torso.y);
    let head = hip + neck + rot(s.cg[HEAD], head_cs.x, head_cs.y);
    let knee = hip + rot(s.knee, pelvis.x, pelvis.y);
    let chair = vec2<f32>(st.chair_q[0], st.chair_q[1]);
    let seat_o = chair + rot(s.seat.origin, pc, ps);
    let seat_t = rot(s.seat.tangent, pc, ps);
    return Points(
        head,
        knee,
        hip,
        chair,
        dot2(hip - seat_o, seat_t),
        (chair + rot(s.rear_wheel, pc, ps)).y,
        (chair + rot(s.castor, pc, ps)).y,
    );
}

// Head CG acceleration in the inertial frame, m/s² (gravity excluded).
fn head_acceleration(trig: Trig, rep: StepReport) -> vec2<f32> {
    let v = st.occ_v;
    let a = rep.occ_acc;
    let torso = trig.occ[TORSO];
    let head_cs = trig.occ[HEAD];
    let neck = rot(s.neck, torso.x, torso.y);
    let head = rot(s.cg[HEAD], head_cs.x, head_cs.y);
    let rel = vec2<f32>(a[0], a[1]) + perp(neck) * a[3] + perp(head) * a[4]
        - neck * (v[3] * v[3])
        - head * (v[4] * v[4]);
    return rel - vec2<f32>(s.facing * rep.pulse_mps2, 0.0);
}

// Running maxima and first-contact bookkeeping over t ≥ 0 (the head-injury
// state is the private `injury`).
struct Tracker {
    origin: Points,
    torso0: f32,
    pitch0: f32,
    out: CrashOutcome,
    pitch_extreme: f32,
    // Largest excess of a joint angle over its anatomical limit, rad.
    joint_overrun: f32,
    // How far past the depth its contact holds a body part went, m.
    overrun_m: f32,
    // The energy audit (Tracker's kinetic0_j and the rest).
    kinetic0_j: f32,
    load_work_j: f32,
    load_work_in_j: f32,
    energy_excess_j: f32,
    audit_started: u32,
    // When the pulse is over, s; consecutive steps at rest after it, and
    // the steps at rest that end the run.
    pulse_end_s: f32,
    rest_steps: u32,
    hold_steps: u32,
    bin_sum: f32,
    bin_count: u32,
    steps_per_bin: u32,
}

// Tracker::new.
fn tracker_new(trig: Trig) -> Tracker {
    var t: Tracker;
    t.steps_per_bin = max(u32(round_half_away(INJURY_BIN_S / s.dt)), 1u);
    t.origin = points(trig);
    t.torso0 = st.occ_q[3];
    t.pitch0 = st.chair_q[2];
    t.out.tip_threshold_g = s.tip_threshold_g;
    t.out.slide_threshold_g = s.slide_threshold_g;
    t.joint_overrun = -1.0;
    t.overrun_m = -1.0;
    t.energy_excess_j = -ENERGY_GAIN_FLOOR_J;
    t.hold_steps = max(u32(round_half_away(REST_HOLD_S / s.dt)), 1u);
    t.pulse_end_s = s.pulse.duration_s;
    if s.pulse.shape == PULSE_FILE {
        t.pulse_end_s = 0.0;
        if globals.n_pulse > 0u {
            t.pulse_end_s = pulse_time_s(globals.n_pulse - 1u);
        }
    }
    injury = head_injury_new();
    return t;
}

// Forward displacement in the vehicle frame.
fn fwd(now: vec2<f32>, then: vec2<f32>) -> f32 {
    return s.facing * (now.x - then.x);
}

// Tracker::update.
fn tracker_update(trig: Trig, rep: StepReport) {
    let p = points(trig);
    let o = tracker.origin;
    tracker.out.head_excursion_m = max(tracker.out.head_excursion_m, fwd(p.head, o.head));
    tracker.out.knee_excursion_m = max(tracker.out.knee_excursion_m, fwd(p.knee, o.knee));
    tracker.out.pelvis_excursion_m = max(tracker.out.pelvis_excursion_m, fwd(p.hip, o.hip));
    tracker.out.wheelchair_travel_m = max(tracker.out.wheelchair_travel_m, fwd(p.chair, o.chair));
    tracker.out.pelvis_slide_m = max(tracker.out.pelvis_slide_m, p.hip_on_seat - o.hip_on_seat);
    let deg_per_rad = 180.0 / PI;
    tracker.out.torso_flexion_max_deg = max(
        tracker.out.torso_flexion_max_deg,
        (st.occ_q[3] - tracker.torso0) * deg_per_rad,
    );
    let pitch = st.chair_q[2] - tracker.pitch0;
    if abs(pitch) > abs(tracker.pitch_extreme) {
        tracker.pitch_extreme = pitch;
    }
    // Pitch extremes in rad until tracker_finish.
    tracker.out.wheelchair_pitch_forward_max_deg = max(tracker.out.wheelchair_pitch_forward_max_deg, pitch);
    tracker.out.wheelchair_pitch_rearward_max_deg = max(tracker.out.wheelchair_pitch_rearward_max_deg, -pitch);
    // A wheel lifted; tracker_finish tells a wheelie from a tip-over.
    let lift = max(p.rear_wheel_z - o.rear_wheel_z, p.castor_z - o.castor_z);
    if lift > TIP_LIFT_M {
        tracker.out.wheelie = 1.0;
    }
    tracker.joint_overrun = max(tracker.joint_overrun, joint_overrun());
    tracker.overrun_m = max(tracker.overrun_m, rep.overrun_m);
    // The energy audit (the first report is the onset's).
    if tracker.audit_started == 0u {
        tracker.kinetic0_j = rep.kinetic_j;
        tracker.audit_started = 1u;
    }
    let gain = rep.kinetic_j - tracker.kinetic0_j - tracker.load_work_j;
    let allowed = ENERGY_GAIN_FRACTION * tracker.load_work_in_j;
    tracker.energy_excess_j = max(tracker.energy_excess_j, gain - allowed);
    let load = s.gravity + vec2<f32>(s.facing * rep.pulse_mps2, 0.0);
    let work = dot2(load, rep.momentum) * s.dt;
    tracker.load_work_j = tracker.load_work_j + work;
    tracker.load_work_in_j = tracker.load_work_in_j + max(work, 0.0);
    // Off the seat: the hip joint past the seat's front edge.
    if p.hip_on_seat > s.seat.length {
        tracker.out.ejected = 1.0;
    }

    // Secondary collision: the obstacle's parts (zero forces without one),
    // then the floor's (the feet left out).
    var total = 0.0;
    var first_force = rep.obstacle_n[0];
    var first_speed = rep.obstacle_speed[0];
    var first_code = rep.obstacle_part[0];
    for (var i = 0u; i < N_OBSTACLE_PARTS; i++) {
        let force = rep.obstacle_n[i];
        total = total + force;
        if force > first_force {
            first_force = force;
            first_speed = rep.obstacle_speed[i];
            first_code = rep.obstacle_part[i];
        }
    }
    for (var i = 0u; i < N_FLOOR_PARTS; i++) {
        let code = floor_part_code(i);
        if code != FOOT_CODE {
            let force = rep.floor_n[i];
            total = total + force;
            if force > first_force {
                first_force = force;
                first_speed = rep.floor_speed[i];
                first_code = code;
            }
        }
    }
    if total > 0.0 && tracker.out.contact == 0.0 {
        tracker.out.contact = 1.0;
        tracker.out.contact_part = f32(first_code);
        tracker.out.contact_time_s = st.time_s;
        tracker.out.impact_speed_mps = max(first_speed, 0.0);
    }
    tracker.out.contact_force_peak_n = max(tracker.out.contact_force_peak_n, total);

    // At rest relative to the vehicle, after the pulse.
    let v = st.occ_v;
    let cv = st.chair_v;
    var still = st.time_s > tracker.pulse_end_s
        && abs(v[0]) < REST_SPEED_MPS
        && abs(v[1]) < REST_SPEED_MPS
        && abs(cv[0]) < REST_SPEED_MPS
        && abs(cv[1]) < REST_SPEED_MPS
        && abs(cv[2]) < REST_RATE_RAD_PER_S;
    for (var i = 2u; i < 6u; i++) {
        still = still && abs(v[i]) < REST_RATE_RAD_PER_S;
    }
    if still {
        tracker.rest_steps += 1u;
    } else {
        tracker.rest_steps = 0u;
    }

    let a = norm(head_acceleration(trig, rep)) / G;
    tracker.bin_sum = tracker.bin_sum + a;
    tracker.bin_count += 1u;
    if tracker.bin_count == tracker.steps_per_bin {
        push_bin(tracker.bin_sum / f32(tracker.steps_per_bin));
        tracker.bin_sum = 0.0;
        tracker.bin_count = 0u;
    }
}

// Tracker::rested: at rest long enough to end the run.
fn rested() -> bool {
    return tracker.rest_steps >= tracker.hold_steps;
}

// The feet's contact_part code: they do not count as striking the floor.
const FOOT_CODE: u32 = 5u;

// joint_overrun: how far the lumbar, neck and knee angles are past their
// anatomical limits, rad (negative within them).
fn joint_overrun() -> f32 {
    let q = st.occ_q;
    let lumbar = q[3] - q[2];
    let neck = q[4] - q[3];
    let knee = q[5] - q[2] - (s.knee_ext_stop - KNEE_EXTENSION_STOP_SHORT_RAD);
    let l = max(lumbar - LUMBAR_FLEXION_LIMIT_RAD, LUMBAR_EXTENSION_LIMIT_RAD - lumbar);
    let n = max(neck - NECK_FLEXION_LIMIT_RAD, NECK_EXTENSION_LIMIT_RAD - neck);
    let k = max(knee - KNEE_FLEXION_LIMIT_RAD, KNEE_HYPEREXTENSION_LIMIT_RAD - knee);
    return max(max(l, n), k);
}

// Tracker::outcome.
fn tracker_finish(status_in: u32) -> CrashOutcome {
    var out = tracker.out;
    let deg_per_rad = 180.0 / PI;
    // Past its static tip angle at the end: gravity holds it over.
    let pitch = st.chair_q[2] - tracker.pitch0;
    let tipped_over = pitch > s.tip_angle_forward || -pitch > s.tip_angle_rearward;
    let lifted = tracker.out.wheelie > 0.5;
    var final_status = status_in;
    if final_status == STATUS_OK && tracker.energy_excess_j > ENERGY_GAIN_FLOOR_J {
        final_status = STATUS_ENERGY_GAIN;
    } else if final_status == STATUS_OK && tracker.joint_overrun > 0.0 {
        final_status = STATUS_JOINT_LIMIT;
    } else if final_status == STATUS_OK && tracker.overrun_m > 0.0 {
        final_status = STATUS_PENETRATED;
    }
    out.wheelchair_pitch_forward_max_deg = tracker.out.wheelchair_pitch_forward_max_deg * deg_per_rad;
    out.wheelchair_pitch_rearward_max_deg = tracker.out.wheelchair_pitch_rearward_max_deg * deg_per_rad;
    out.tipped_over = select(0.0, 1.0, tipped_over);
    out.wheelie = select(0.0, 1.0, lifted && !tipped_over);
    out.tip_angle_forward_deg = s.tip_angle_forward * deg_per_rad;
    out.tip_angle_rearward_deg = s.tip_angle_rearward * deg_per_rad;
    out.end_time_s = st.time_s;
    out.truncated = select(1.0, 0.0, rested());
    out.wheelchair_pitch_max_deg = tracker.pitch_extreme * (180.0 / PI);
    out.hic15 = injury.hic15;
    out.hic36 = injury.hic36;
    out.head_peak_g = injury.clip3ms_g;
    out.status = f32(final_status);
    return out;
}

// Health check of the state: finite, and within physical bounds.
fn state_status() -> u32 {
    var finite = true;
    var bounded = true;
    for (var i = 0u; i < 6u; i++) {
        finite = finite && is_finite(st.occ_q[i]) && is_finite(st.occ_v[i]);
        bounded = bounded && abs(st.occ_v[i]) < 200.0;
    }
    for (var i = 0u; i < 3u; i++) {
        finite = finite && is_finite(st.chair_q[i]) && is_finite(st.chair_v[i]);
        bounded = bounded && abs(st.chair_v[i]) < 200.0;
    }
    bounded = bounded && abs(st.occ_q[0]) < 50.0 && abs(st.occ_q[1]) < 50.0;
    if !finite {
        return STATUS_NONFINITE;
    } else if !bounded {
        return STATUS_UNSTABLE;
    }
    return STATUS_OK;
}

// The start of the pulse phase: the tracker's origin, the first health check.
fn begin_sim(trig: Trig) {
    tracker = tracker_new(trig);
    status = state_status();
}

// run_setup, resumable: the Rust twin's scenario loop (settle, then
// integrate from the pulse onset, a health check every 64 steps, stopping
// early on a failed one) from step `k` up to step `end` of the run. Returns
// whether the run is complete.
fn run_setup(end: u32) -> bool {
    let settle = s.settle_steps;
    let total = settle + s.sim_steps;
    // (cos, sin) of the state's angles, for the next step and the tracker
    // (recomputed from the state when a dispatch resumes the run).
    var trig = trig_of();
    // Settling and the tracked steps share one call of the step, as in the
    // CPU engine's lane loop: the compiler inlines every call, and a second
    // copy of the step ran the whole kernel at 0.65x on lavapipe. The work
    // of a few steps (the pulse onset's tracker, the health check every 64
    // steps) leaves the stepping loop and runs in the outer one: lavapipe
    // (Mesa 22's gallivm) runs the body of every branch under a mask,
    // taken or not, so a branch in the stepping loop cost its body at
    // every step (docs/performance.md, changes 8 and 9).
    var onset = false;
    var health = false;
    loop {
        while k < end {
            let settling = k < settle;
            if !settling && status != STATUS_OK {
                k = total;
                break;
            }
            let rep = step_at(trig);
            trig = trig_of();
            if settling {
                k += 1u;
                if k == settle {
                    onset = true;
                    break;
                }
                continue;
            }
            let i = k - settle;
            tracker_update(trig, rep);
            k += 1u;
            if i % 64u == 63u {
                health = true;
                break;
            }
            if rested() {
                k = total;
                break;
            }
        }
        if onset {
            onset = false;
            begin_sim(trig);
            continue;
        }
        if health {
            health = false;
            status = state_status();
            if rested() {
                k = total;
                break;
            }
            continue;
        }
        break;
    }
    return k == total;
}

// The kernel protocol's hooks.

// The scenario's set-up, derived afresh in every dispatch.
fn begin_scenario(i: u32) {
    s = setup(params[i]);
    s.obstacle_tabulated = globals.n_law >= 2u;
}

fn run_length() -> u32 {
    return s.settle_steps + s.sim_steps;
}

fn start_run() {
    st = initial_state();
    if s.settle_steps == 0u {
        begin_sim(trig_of());
    }
}

fn load_run(i: u32) {
    st = progress[i].state;
    injury = progress[i].injury;
    tracker = progress[i].tracker;
}

fn store_run(i: u32) {
    progress[i].state = st;
    progress[i].injury = injury;
    progress[i].tracker = tracker;
}

fn advance_run(end: u32) -> bool {
    return run_setup(end);
}

// The final health check, and the outcome.
fn finish_run() -> Outcome {
    status = max(status, state_status());
    return tracker_finish(status);
}

// probe: the raw state after `step_end` steps from the initial state
// (settling included, no outcome tracking), for the CPU-versus-GPU step
// tests; resumable like `simulate`, and never ended.
@compute @workgroup_size(WORKGROUP_SIZE)
fn probe(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= globals.dispatch.n_scenarios {
        return;
    }
    if !enter(i) {
        return;
    }
    let end = globals.dispatch.step_end;
    while k < end {
        step();
        k += 1u;
    }
    if !loops_intact() || k != end {
        fault(i);
        return;
    }
    leave(i);
}
