//! The WGSL engine: the crash and ride models on the GPU through wgpu
//! (headless), one invocation per scenario, held to the CPU engine's f32
//! results.
//!
//! One driver, [`Kernel<M>`], runs every model: it owns the pipeline, the
//! buffers, the dispatch loop and its slicing, the progress and fault
//! protocol, the readback and the pass timing. A model implements
//! [`KernelModel`] with what differs — its WGSL files, its `#[repr(C)]`
//! parameters / set-up, outcome, progress and globals, its tables as words,
//! the host's share of a batch (set-up, lane order) and its steps per
//! dispatch — and [`CrashKernel`] (`Kernel<CrashModel>`, crash.rs) and
//! [`RideKernel`] (`Kernel<RideModel>`, ride.rs; docs/ride.md §8.11) are
//! the driver instantiated for each.
//!
//! The kernels live in `shaders/` ([`shaders`]): `common/` holds what every
//! kernel shares — `kernel.wgsl`, the device side of the driver's protocol
//! (bindings, `Dispatch`, `Run`, slices, faults, the canary, the `simulate`
//! entry point), written once; `vec2.wgsl`; `rng.wgsl` (Philox4x32-10); `dist.wgsl` — and
//! `crash/` and `ride/` one file per Rust module they mirror, named like it
//! (`crash/dynamics.wgsl` ↔ `src/models/crash/dynamics.rs`, `ride/setup.wgsl` ↔
//! `src/models/ride/setup.rs`, `crash/injury.wgsl` ↔ `src/models/crash/injury.rs`,
//! `common/rng.wgsl` ↔ `src/sampling/rng.rs`, …; [`shaders::ShaderFile::twin`]).
//! Each WGSL function has a same-named Rust twin (`setup` ↔ `Setup::new`,
//! `contact_force`, `edge_contact`, `face_probe`, `box_depth`, `box_clear`,
//! `obstacle_contact`, `tether_force`, `joint_torque`, `cholesky_factor`,
//! `cholesky_solve`, `segment_cgs` (`segment_cg`), `occupant_inertia`,
//! `occupant_loads`, `body_load`, `accelerations`, `step`, `push_bin`,
//! `run_setup`, …), so the two read side by side. A model's `mod.wgsl`
//! declares its host-shared types under the names the protocol reads
//! (`Globals`, `Progress`, `Outcome`) and the protocol's hooks
//! (`begin_scenario`, `run_length`, `start_run`, `load_run`, `store_run`,
//! `advance_run`, `finish_run`).
//!
//! The host-shared structs (`CrashParams`, `CrashOutcome`, `CrashState`,
//! `HeadInjury`, [`CrashGlobals`], [`CrashProgress`], the ride set-up and
//! its parts, [`Dispatch`], [`Run`], [`PhiloxJob`], [`PhiloxResult`], …)
//! mirror the `#[repr(C)]` Rust types field for field: `tests/suite/gpu.rs` and
//! `tests/suite/ride_gpu.rs` parse the WGSL with naga and check every name,
//! offset and size against Rust (names against the `CRASH_PARAMS` /
//! `CRASH_OUTPUTS` / `RIDE_OUTPUTS` registries too). Every `const` of
//! every WGSL file has its Rust value in [`shaders::ShaderFile::constants`],
//! and `tests/suite/gpu.rs` finds each and compares: a WGSL constant without a
//! Rust counterpart fails. `shaders/common/rng.wgsl` is Philox4x32-10
//! with the cross-backend counter layout of [`crate::sampling::rng`], tested on the
//! device against Random123's known answers; parameters are still sampled
//! on the CPU.
//!
//! Data flow: parameters are sampled on the CPU (as for the CPU engine),
//! uploaded (`CrashParams<f32>` as they are; the ride set-ups derived on
//! the host first, as the CPU engine does), integrated on the device, and
//! only the per-scenario outcome comes back. Batches are split so that no
//! storage binding exceeds the device's limit (at most 128 MiB) and no
//! dispatch exceeds its workgroup limit (65 535 per dimension). The engine
//! keeps two batches in flight: while one is sampled, integrated and read
//! back, the rows of the one before are summarised and written.
//!
//! Dispatch slicing: a batch is integrated in slices of steps, one dispatch
//! each (all in one submission), with every scenario's run state (its
//! model's progress: state, trackers, and a [`Run`]: step count, health)
//! kept in a storage buffer in between. Mesa's lavapipe ends all loops of
//! an invocation after 65 535 iterations in total, far fewer than one
//! scenario needs; short dispatches also stay clear of desktop drivers'
//! watchdogs. Each dispatch checks that every scenario is where it should
//! be and ends with a canary loop of [`CANARY_LOOPS`] iterations, and
//! counts once each scenario that is not or whose canary came short, so a
//! driver that cuts a loop short is an error (or, for a model with
//! [`KernelModel::ADAPTIVE_SLICING`], a reason to slice finer), not a wrong
//! outcome. Results do not depend on the slicing (tested).
//!
//! Errors: each batch runs inside out-of-memory and validation error scopes,
//! and a device-lost callback records the loss; either ends the batch with a
//! [`GpuError`](crate::error::GpuError) that says what happened (the engine then stops, or falls back
//! to the CPU under `--backend auto`).
//!
//! Timing (for `bench`): [`Kernel::compile_s`] is the wall time of
//! compiling the kernel; with [`Kernel::with_pass_timing`] on a device
//! with `TIMESTAMP_QUERY` (requested where the adapter has it), each batch's
//! compute pass writes timestamps at its start and end, and
//! [`Kernel::take_gpu_pass_s`] sums the device time. Off by default:
//! no query sets, no extra readback.
//!
//! # Mirroring notes
//!
//! * WGSL has no references into structs: the set-up, the state, the force
//!   accumulators and the tracker are private-address-space globals of the
//!   invocation, and a contact's stick–slip element is named by its slot.
//!   The arithmetic is the Rust twin's, in the same order.
//! * Constants are WGSL abstract floats, so `f(A * B)` products fold in f64
//!   and round once, as in Rust; `round` is Rust's half-away-from-zero
//!   (`round_half_away`), not WGSL's half-to-even.
//! * The rigid occupant's 3×3 solve is a 6×6 solve padded with an identity
//!   block, which gives the same three solutions bit for bit.
//! * Not mirrored: elastic energy (traces only), the trace rows, and the
//!   physics tests' coordinate pins (`Setup::occ_free`).
//! * Loops: the Rust twin writes out (unrolls) the Cholesky columns and
//!   rows, the mass matrix's segments and the per-part contact loops so that
//!   every index is a compile-time constant (the matrix and the force sums
//!   then stay in CPU registers); the WGSL keeps the loops. Same operations
//!   in the same order. The WGSL passes the matrix to `cholesky_factor` /
//!   `cholesky_solve` by pointer and computes one segment's CG point at a
//!   time: by-value arrays of them doubled lavapipe's run time.
//! * What cannot match bit for bit: `sin`, `cos` and `sqrt` of the device
//!   (and any fused multiply-adds its compiler forms) round differently from
//!   the CPU's libm, so trajectories differ at the f32 rounding level and
//!   near-threshold events (a contact that barely happens, a wheel that
//!   barely lifts past the tip limit) can flip. `tests/suite/gpu.rs` measures it.

mod context;
mod kernel;
mod philox;
pub mod shaders;

pub use context::{Gpu, GpuInfo};
pub use kernel::{
    CANARY_LOOPS, Dispatch, Kernel, KernelModel, LOOP_BUDGET, MAX_BATCH, RUN_ENDED, RUN_FAULTED,
    Run,
};
pub(crate) use kernel::{Pass, Readback};
pub use philox::{PhiloxJob, PhiloxKernel, PhiloxResult};

/// Invocations per workgroup of every kernel (WGSL `WORKGROUP_SIZE`).
pub const WORKGROUP_SIZE: u32 = 64;

/// The largest storage binding a batch will use, even where the device
/// allows more: 128 MiB, WebGPU's default `max_storage_buffer_binding_size`.
pub const MAX_BINDING_BYTES: u64 = 128 << 20;
