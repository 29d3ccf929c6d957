//! The WGSL sources, in `shaders/`: `common/` (the kernel protocol, vec2,
//! Philox, the normal tail) and one folder per model (`crash/`, `ride/`),
//! one file per Rust twin, named like it. This file lists the common ones;
//! each model's own are listed by its `gpu.rs` (`crate::models::crash::gpu::FILES`,
//! `crate::models::ride::gpu::FILES`), and `crate::models::KERNELS` names them all. WGSL has no imports, so a kernel
//! is its files concatenated (the order is for the reader: WGSL
//! declarations may appear in any order).
//!
//! Each file lists the Rust counterpart of every `const` it declares
//! ([`ShaderFile::constants`]); `tests/suite/gpu.rs` finds every `const` of every
//! file and requires it there, with an equal value.

/// One WGSL file: its path under `shaders/`, its Rust twin, its text and
/// the Rust values of its constants.
#[derive(Clone, Copy, Debug)]
pub struct ShaderFile {
    pub name: &'static str,
    /// The Rust module it mirrors, from the crate's root.
    pub twin: &'static str,
    pub source: &'static str,
    /// Every `const` the file declares, by name, with its Rust value.
    pub constants: fn() -> Vec<(&'static str, RustValue)>,
}

/// The Rust value of a WGSL constant, as the constants check compares it.
#[derive(Clone, Debug, PartialEq)]
pub enum RustValue {
    /// A WGSL integer (`u32`, `i32`, abstract): equal.
    Int(i64),
    /// A WGSL float: equal to an abstract one (which folds in f64), and to
    /// a typed `f32` one once rounded to f32.
    Float(f64),
    /// A value the device uses in f32 (a WGSL float of either kind):
    /// equal once both are rounded to f32.
    F32(f64),
    /// A WGSL `array<f32, N>`: element for element, rounded to f32.
    F32s(Vec<f64>),
}

/// A [`ShaderFile`] of `shaders/$name`, its twin and its constants
/// (shared by each model's `gpu.rs`, which lists its own files).
macro_rules! shader_file {
    ($name:literal, $twin:literal, $constants:expr) => {
        ShaderFile {
            name: $name,
            twin: $twin,
            source: include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/", $name)),
            constants: $constants,
        }
    };
}
pub(crate) use shader_file;

/// `(name, RustValue::Int(NAME))` for Rust constants of the WGSL's names.
macro_rules! ints {
    ($($c:ident),* $(,)?) => {
        vec![$((stringify!($c), RustValue::Int($c as i64))),*]
    };
}
pub(crate) use ints;

/// `(name, RustValue::Float(NAME))` for Rust constants of the WGSL's names.
macro_rules! floats {
    ($($c:ident),* $(,)?) => {
        vec![$((stringify!($c), RustValue::Float($c))),*]
    };
}
pub(crate) use floats;

/// The Rust values of a file's constants.
pub type Constants = Vec<(&'static str, RustValue)>;

/// A file that declares no constant.
pub fn none() -> Constants {
    Vec::new()
}

// ---------------------------------------------------------------------------
// shaders/common

/// The vector helpers and IEEE classification (twin of num/vec2.rs).
pub const VEC2: ShaderFile = shader_file!("common/vec2.wgsl", "src/num/vec2.rs", none);

/// The kernel protocol: bindings, progress, slices, faults, canary, the
/// `simulate` entry point (twin of gpu/kernel.rs).
pub const KERNEL: ShaderFile = shader_file!("common/kernel.wgsl", "src/gpu/kernel.rs", || {
    use super::WORKGROUP_SIZE;
    use super::kernel::{RUN_ENDED, RUN_FAULTED};
    ints!(WORKGROUP_SIZE, RUN_ENDED, RUN_FAULTED)
});

/// The standard normal tail (twin of dist.rs `normal_sf`).
pub const DIST: ShaderFile = shader_file!("common/dist.wgsl", "src/sampling/dist.rs", || {
    use crate::sampling::dist::*;
    let mut c = floats!(FRAC_1_SQRT_2PI, CODY_SPLIT, SQRT_32);
    for (name, v) in [
        ("CODY_A", &CODY_A[..]),
        ("CODY_B", &CODY_B),
        ("CODY_C", &CODY_C),
        ("CODY_D", &CODY_D),
        ("CODY_P", &CODY_P),
        ("CODY_Q", &CODY_Q),
    ] {
        c.push((name, RustValue::F32s(v.to_vec())));
    }
    c
});

/// Philox4x32-10 (twin of rng.rs).
pub const PHILOX: ShaderFile = shader_file!("common/rng.wgsl", "src/sampling/rng.rs", || {
    use crate::sampling::rng::*;
    ints!(PHILOX_M0, PHILOX_M1, PHILOX_W0, PHILOX_W1, PHILOX_ROUNDS)
});

/// The Philox test kernel (twin of gpu/philox.rs).
pub const PHILOX_BLOCKS: ShaderFile = shader_file!("common/philox.wgsl", "src/gpu/philox.rs", none);

/// Philox4x32-10 and its test kernel (`philox_blocks`;
/// [`super::PhiloxKernel`]).
pub const PHILOX_FILES: &[ShaderFile] = &[PHILOX, PHILOX_BLOCKS];

/// The files concatenated, each introduced by a comment naming it (so a
/// compiler message's line can be traced back to its file).
pub fn module_source(files: &[ShaderFile]) -> String {
    let mut text = String::new();
    for f in files {
        text.push_str("// ---- shaders/");
        text.push_str(f.name);
        text.push_str(" ----\n");
        text.push_str(f.source);
        if !f.source.ends_with('\n') {
            text.push('\n');
        }
    }
    text
}

/// The Philox test kernel's WGSL source.
pub fn philox_source() -> String {
    module_source(PHILOX_FILES)
}
