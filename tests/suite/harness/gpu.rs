//! The GPU device for the device tests, and their skip rule.
//!
//! Device tests need an adapter (Mesa lavapipe in CI). Without one they
//! skip with a message, except where `CI` is set (not to "", "false" or
//! "0"), where they fail. One device serves every test in the process; the
//! crash, Philox and ride kernels are compiled on it once, when a test first
//! asks for them. A test that must own its device (to destroy it, or to
//! time a first compile) asks for [`own_gpu`].

use std::sync::OnceLock;

use chairsim::gpu::{Gpu, PhiloxKernel};
use chairsim::models::crash::gpu::CrashKernel;
use chairsim::models::ride::gpu::RideKernel;

/// Whether this is CI, where a missing adapter is a failure, not a skip.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "false" && v != "0")
}

/// Says that (and why) the running test skips, straight to stderr past the
/// test harness's capture, so that the skip is seen.
pub fn skip(why: &str) {
    use std::io::Write;
    let thread = std::thread::current();
    let test = thread.name().unwrap_or("a test");
    let _ = writeln!(std::io::stderr(), "skipping {test}: {why}");
}

/// `Some` where there is a device; else `None` after [`skip`], or a panic
/// under CI.
fn or_skip<T>(device: Result<T, String>) -> Option<T> {
    match device {
        Ok(d) => Some(d),
        Err(e) if in_ci() => panic!("CI is set and there is no GPU adapter: {e}"),
        Err(e) => {
            skip(&format!("no GPU adapter: {e}"));
            None
        }
    }
}

/// The shared device, or why there is none. Neither skips nor panics: for
/// tests that decide themselves (the golden hashes, the CLI's benches).
pub fn adapter() -> Result<&'static Gpu, &'static str> {
    static GPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    GPU.get_or_init(|| {
        let gpu = Gpu::new().map_err(|e| e.to_string())?;
        eprintln!(
            "GPU tests on {} ({}, {}, {})",
            gpu.info.name, gpu.info.backend, gpu.info.device_type, gpu.info.driver
        );
        Ok(gpu)
    })
    .as_ref()
    .map_err(String::as_str)
}

/// The shared device, or `None` (skip) without an adapter outside CI.
pub fn shared_gpu() -> Option<&'static Gpu> {
    or_skip(adapter().map_err(str::to_string))
}

/// A device of the test's own, or `None` (skip) without an adapter outside
/// CI.
pub fn own_gpu() -> Option<Gpu> {
    or_skip(Gpu::new().map_err(|e| e.to_string()))
}

/// The shared device with the crash and Philox kernels compiled, or `None`
/// (skip) without an adapter outside CI.
pub fn crash_device() -> Option<(&'static Gpu, &'static CrashKernel, &'static PhiloxKernel)> {
    static KERNELS: OnceLock<(CrashKernel, PhiloxKernel)> = OnceLock::new();
    let gpu = shared_gpu()?;
    let (crash, philox) = KERNELS.get_or_init(|| {
        let t0 = std::time::Instant::now();
        let crash = CrashKernel::new(gpu).unwrap_or_else(|e| panic!("{e}"));
        let philox = PhiloxKernel::new(gpu).unwrap_or_else(|e| panic!("{e}"));
        eprintln!(
            "crash and Philox kernels compiled in {:.1} s",
            t0.elapsed().as_secs_f64()
        );
        (crash, philox)
    });
    Some((gpu, crash, philox))
}

/// The shared device with the ride kernel compiled, or `None` (skip)
/// without an adapter outside CI.
pub fn ride_device() -> Option<(&'static Gpu, &'static RideKernel)> {
    static KERNEL: OnceLock<RideKernel> = OnceLock::new();
    let gpu = shared_gpu()?;
    let kernel = KERNEL.get_or_init(|| {
        let t0 = std::time::Instant::now();
        let kernel = RideKernel::new(gpu).unwrap_or_else(|e| panic!("{e}"));
        eprintln!(
            "ride kernel compiled in {:.1} s",
            t0.elapsed().as_secs_f64()
        );
        kernel
    });
    Some((gpu, kernel))
}
