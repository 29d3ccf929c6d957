//! chairsim's integration tests, as one test binary: one module per area
//! (each says what it tests) and the [`harness`] they share.
//!
//! One binary links the library and instantiates its generic code once,
//! where a binary per file did so fourteen times. The tests run in parallel
//! threads of one process, so none of them changes what the process shares:
//! no test sets environment variables, the current directory, the umask or
//! rayon's global pool, and none needs a fresh process (the SIGKILL and
//! CLI tests spawn `chairsim` as a child); each works in a temporary
//! directory of its own, and commands get their directory and environment
//! from the harness. So there is no second binary. The GPU tests share one
//! device (`harness::gpu`), as each GPU file's tests did before.
//!
//! Run all: `XDG_RUNTIME_DIR=$(mktemp -d) cargo test --release`; one
//! module: `cargo test --release --test suite physics::` (test names are
//! `module::test`, and a filter matches any part of a name, so `gpu::`
//! also runs `ride_gpu::`: add `-- --skip ride_gpu::` for the crash kernel's
//! tests alone).

mod harness;

mod batch;
mod belted;
mod bench;
mod cli;
mod comfort;
mod design;
mod formats;
mod golden;
mod gpu;
mod integrity;
mod missing;
mod pavement;
mod physics;
mod progress;
mod ranking;
mod reports;
mod ride;
mod ride_gpu;
mod scenarios;
mod scene;
mod sensitivity;
mod shards;
