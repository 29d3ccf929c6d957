//! The WGSL sources, in `shaders/`, one file per Rust twin. WGSL has no
//! imports, so a module is its files concatenated in dependency order (the
//! order is for the reader: WGSL declarations may appear in any order).

/// One WGSL file: its path under `shaders/` and its text.
#[derive(Clone, Copy, Debug)]
pub struct ShaderFile {
    pub name: &'static str,
    pub source: &'static str,
}

macro_rules! shader_file {
    ($name:literal) => {
        ShaderFile {
            name: $name,
            source: include_str!(concat!("../../shaders/", $name)),
        }
    };
}

/// The crash model kernel (`simulate`, `probe`), each file the twin of the
/// Rust module named in its header: vec2.rs, gpu/kernel.rs (the driver's
/// protocol), params.rs, outcome.rs, injury.rs, pulse.rs, geometry.rs,
/// dynamics.rs, model/mod.rs.
pub const CRASH_FILES: &[ShaderFile] = &[
    shader_file!("common/vec2.wgsl"),
    shader_file!("common/kernel.wgsl"),
    shader_file!("crash/params.wgsl"),
    shader_file!("crash/outcome.wgsl"),
    shader_file!("crash/injury.wgsl"),
    shader_file!("crash/pulse.wgsl"),
    shader_file!("crash/geometry.wgsl"),
    shader_file!("crash/dynamics.wgsl"),
    shader_file!("crash/mod.wgsl"),
];

/// Philox4x32-10 (twin of rng.rs) and its test kernel (`philox_blocks`).
pub const PHILOX_FILES: &[ShaderFile] = &[
    shader_file!("common/philox.wgsl"),
    shader_file!("common/philox_blocks.wgsl"),
];

/// The ride model kernel (`simulate`), each file the twin of the Rust
/// module named in its header: ride/setup.rs, ride/profile.rs,
/// ride/filter.rs, ride/dynamics.rs, ride/outcome.rs, the comfort and
/// normal-tail functions the outcome reduction calls, ride/mod.rs; vec2.wgsl
/// for the IEEE classification helpers.
pub const RIDE_FILES: &[ShaderFile] = &[
    shader_file!("common/vec2.wgsl"),
    shader_file!("common/kernel.wgsl"),
    shader_file!("ride/setup.wgsl"),
    shader_file!("ride/profile.wgsl"),
    shader_file!("ride/filter.wgsl"),
    shader_file!("ride/dynamics.wgsl"),
    shader_file!("ride/outcome.wgsl"),
    shader_file!("ride/iso2631.wgsl"),
    shader_file!("ride/annoyance.wgsl"),
    shader_file!("common/dist.wgsl"),
    shader_file!("ride/mod.wgsl"),
];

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

/// The crash kernel's WGSL source.
pub fn crash_source() -> String {
    module_source(CRASH_FILES)
}

/// The Philox test kernel's WGSL source.
pub fn philox_source() -> String {
    module_source(PHILOX_FILES)
}

/// The ride kernel's WGSL source.
pub fn ride_source() -> String {
    module_source(RIDE_FILES)
}
