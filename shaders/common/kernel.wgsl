// Twin of src/gpu/kernel.rs: the protocol every model's kernel runs, one
// invocation per scenario, the host side of which is `Kernel<M>`.
//
// A batch is integrated in slices of steps, one dispatch each: dispatch d
// advances every scenario from step `step_begin` to `step_end` of its run
// (clipped to its length), and each run's whole state is kept in
// `progress` between dispatches. Mesa's lavapipe ends all loops of an
// invocation once 65 535 iterations have run in total, far fewer than one
// run needs, so a driver that cuts a loop short must be seen: a scenario
// that is not where the dispatch expects it, or whose canary loop (run
// last) comes short, is counted in `faults` once and left unfinished.
//
// The model (shaders/crash/mod.wgsl, shaders/ride/mod.wgsl) declares its
// host-shared types under the names the protocol reads — `Globals` (with
// `dispatch: Dispatch` first), `Progress` (with `run: Run` last) and
// `Outcome` — its inputs at bindings 5 and on, a `STATUS_OK` constant,
// and the hooks:
//
//   begin_scenario(i)  the scenario's set-up, in every dispatch;
//   run_length()       the steps of its run;
//   start_run()        a fresh run at step 0 (`k` = 0, `status` = STATUS_OK
//                      on entry; may end it at once, as an invalid set-up);
//   load_run(i)        the model's part of `progress[i]`, on resuming;
//   store_run(i)       the same, written back;
//   advance_run(end)   integrates from step `k` up to `end`, or until the
//                      run ends early; whether it has ended;
//   finish_run()       the outcome of an ended run.

// Invocations per workgroup of every kernel (gpu::WORKGROUP_SIZE).
const WORKGROUP_SIZE: u32 = 64u;

// Run::step once the run has ended and its outcome is written, and once it
// has faulted: later dispatches leave it alone.
const RUN_ENDED: u32 = 0xFFFFFFFFu;
const RUN_FAULTED: u32 = 0xFFFFFFFEu;

// Where this dispatch takes the scenarios. Host-shared: mirrors
// `chairsim::gpu::Dispatch`, the first member of every model's globals.
struct Dispatch {
    // Scenarios in this dispatch.
    n_scenarios: u32,
    // The dispatch advances every scenario from step `step_begin` to
    // `step_end` of its run (clipped to its length).
    step_begin: u32,
    step_end: u32,
    // Iterations of the canary loop (CANARY_LOOPS, 2).
    canary: u32,
}

// Where a scenario's run stands between dispatches. Host-shared: mirrors
// `chairsim::gpu::Run`, the last member of every model's progress.
struct Run {
    // Steps taken (Rust's `done`), or RUN_ENDED / RUN_FAULTED.
    step: u32,
    // The health status (the model's STATUS_* code).
    status: u32,
}

@group(0) @binding(0) var<uniform> globals: Globals;
// The study's tables, in the order the model's `table_words` writes them.
@group(0) @binding(1) var<storage, read> tables: array<f32>;
// The host writes every outcome with status −1 first: any left so did not
// finish.
@group(0) @binding(2) var<storage, read_write> outcomes: array<Outcome>;
@group(0) @binding(3) var<storage, read_write> progress: array<Progress>;
// Scenarios that found their run not where this dispatch expects it, or
// whose loops were cut short.
@group(0) @binding(4) var<storage, read_write> faults: atomic<u32>;

// The run's position: `k` steps taken, health `status`.
var<private> k: u32;
var<private> status: u32;

// Starts scenario i's run (the first dispatch) or resumes it where the last
// dispatch left it; false where there is nothing to do: the run has ended
// or faulted, or is not where this dispatch expects it (a fault).
//
// The set-up comes first, on every path: a set-up derived on the device
// (the crash model's) then reaches the step as the values it computed, not
// as a merge of two branches, and the compiler forms the same fused
// multiply-adds from it whichever way the run began.
fn enter(i: u32) -> bool {
    begin_scenario(i);
    if globals.dispatch.step_begin == 0u {
        k = 0u;
        status = STATUS_OK;
        start_run();
        return true;
    }
    let run = progress[i].run;
    if run.step == RUN_ENDED || run.step == RUN_FAULTED {
        return false;
    }
    if run.step != globals.dispatch.step_begin {
        fault(i);
        return false;
    }
    k = run.step;
    status = run.status;
    load_run(i);
    return true;
}

// Saves the run for the next dispatch.
fn leave(i: u32) {
    store_run(i);
    progress[i].run = Run(k, status);
}

// The canary: a loop of `globals.dispatch.canary` iterations, run last.
// Lavapipe ends every loop of an invocation once 65 535 iterations have run
// in total, so a dispatch that met the limit anywhere (in the middle of a
// step, where no step count would show it) runs fewer.
fn loops_intact() -> bool {
    var n = 0u;
    for (var j = 0u; j < globals.dispatch.canary; j++) {
        n += 1u;
    }
    return n == globals.dispatch.canary;
}

// A scenario whose run is not where the dispatch expects it, or whose
// loops were cut short: counted once, and left unfinished (its outcome
// keeps the host's status −1).
fn fault(i: u32) {
    atomicAdd(&faults, 1u);
    progress[i].run.step = RUN_FAULTED;
}

// simulate: each dispatch advances the scenario by the steps
// [step_begin, step_end), and the one in which its run ends writes its
// outcome.
@compute @workgroup_size(WORKGROUP_SIZE)
fn simulate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= globals.dispatch.n_scenarios {
        return;
    }
    if !enter(i) {
        return;
    }
    let end = min(globals.dispatch.step_end, run_length());
    let ended = advance_run(end);
    var out: Outcome;
    if ended {
        out = finish_run();
    }
    if !loops_intact() || (!ended && k != end) {
        fault(i);
        return;
    }
    if ended {
        outcomes[i] = out;
        k = RUN_ENDED;
    }
    leave(i);
}
