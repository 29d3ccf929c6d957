//! The WGSL sources, in `shaders/`: `common/` (the kernel protocol, vec2,
//! Philox, the normal tail) and one folder per model (`crash/`, `ride/`),
//! one file per Rust twin, named like it. WGSL has no imports, so a kernel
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

macro_rules! shader_file {
    ($name:literal, $twin:literal, $constants:expr) => {
        ShaderFile {
            name: $name,
            twin: $twin,
            source: include_str!(concat!("../../shaders/", $name)),
            constants: $constants,
        }
    };
}

/// `(name, RustValue::Int(NAME))` for Rust constants of the WGSL's names.
macro_rules! ints {
    ($($c:ident),* $(,)?) => {
        vec![$((stringify!($c), RustValue::Int($c as i64))),*]
    };
}

/// `(name, RustValue::Float(NAME))` for Rust constants of the WGSL's names.
macro_rules! floats {
    ($($c:ident),* $(,)?) => {
        vec![$((stringify!($c), RustValue::Float($c))),*]
    };
}

type Constants = Vec<(&'static str, RustValue)>;

fn none() -> Constants {
    Vec::new()
}

// ---------------------------------------------------------------------------
// shaders/common

/// The vector helpers and IEEE classification (twin of model/vec2.rs).
pub const VEC2: ShaderFile = shader_file!("common/vec2.wgsl", "src/model/vec2.rs", none);

/// The kernel protocol: bindings, progress, slices, faults, canary, the
/// `simulate` entry point (twin of gpu/kernel.rs).
pub const KERNEL: ShaderFile = shader_file!("common/kernel.wgsl", "src/gpu/kernel.rs", || {
    use super::WORKGROUP_SIZE;
    use super::kernel::{RUN_ENDED, RUN_FAULTED};
    ints!(WORKGROUP_SIZE, RUN_ENDED, RUN_FAULTED)
});

/// The standard normal tail (twin of dist.rs `normal_sf`).
pub const DIST: ShaderFile = shader_file!("common/dist.wgsl", "src/dist.rs", || {
    use crate::dist::*;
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
pub const PHILOX: ShaderFile = shader_file!("common/philox.wgsl", "src/rng.rs", || {
    use crate::rng::*;
    ints!(PHILOX_M0, PHILOX_M1, PHILOX_W0, PHILOX_W1, PHILOX_ROUNDS)
});

/// The Philox test kernel (twin of gpu/philox.rs).
pub const PHILOX_BLOCKS: ShaderFile =
    shader_file!("common/philox_blocks.wgsl", "src/gpu/philox.rs", none);

// ---------------------------------------------------------------------------
// shaders/crash

pub const CRASH_PARAMS: ShaderFile = shader_file!("crash/params.wgsl", "src/params.rs", || {
    use crate::params::*;
    ints!(
        OCCUPANT_RIGID,
        TIEDOWNS_NONE,
        TIEDOWNS_STRAPS,
        TIEDOWNS_DOCKING,
        FACING_REARWARD,
        OBSTACLE_NONE,
        OBSTACLE_TABLE,
        OBSTACLE_BULKHEAD,
        OBSTACLE_SEATBACK,
        PULSE_HALF_SINE,
        PULSE_TRIANGLE,
        PULSE_RECT,
        PULSE_TRAPEZOID,
        PULSE_FILE,
    )
});

pub const CRASH_OUTCOME: ShaderFile =
    shader_file!("crash/outcome.wgsl", "src/model/outcome.rs", || {
        use crate::model::outcome::*;
        ints!(STATUS_OK, STATUS_NONFINITE, STATUS_UNSTABLE)
    });

pub const CRASH_INJURY: ShaderFile = shader_file!("crash/injury.wgsl", "src/injury.rs", || {
    use crate::injury::*;
    let mut c = floats!(INJURY_BIN_S);
    c.extend(ints!(HIC15_BINS, HIC36_BINS, CLIP_BINS, INJURY_RING_LEN));
    c
});

pub const CRASH_PULSE: ShaderFile = shader_file!("crash/pulse.wgsl", "src/model/pulse.rs", || {
    use crate::model::pulse::G;
    use std::f64::consts::PI;
    floats!(G, PI)
});

pub const CRASH_GEOMETRY: ShaderFile =
    shader_file!("crash/geometry.wgsl", "src/model/geometry.rs", || {
        use crate::model::geometry::*;
        let mut c = ints!(PELVIS, TORSO, HEAD, SHANK);
        for (name, k) in [
            ("MASS_FRACTION_PELVIS", PELVIS),
            ("MASS_FRACTION_TORSO", TORSO),
            ("MASS_FRACTION_HEAD", HEAD),
            ("MASS_FRACTION_SHANK", SHANK),
        ] {
            c.push((name, RustValue::Float(MASS_FRACTION[k])));
        }
        c.extend(floats!(
            THIGH_LENGTH,
            SHANK_LENGTH,
            FOOT_LENGTH,
            ANKLE_HEIGHT,
            HIP_TO_SHOULDER,
            NECK_TO_HEAD_CG,
            HIP_HEIGHT,
            HIP_FORWARD_OF_BACK,
            TORSO_HALF_DEPTH,
            HEAD_RADIUS,
            CHEST_RADIUS,
            KNEE_RADIUS,
            TOE_RADIUS,
            BUTTOCK_RADIUS,
            LUMBAR_EXTENSION_STOP_RAD,
            LUMBAR_STOP_STIFFNESS,
            LUMBAR_STOP_DAMPING,
            NECK_EXTENSION_STOP_RAD,
            NECK_STOP_STIFFNESS,
            NECK_STOP_DAMPING,
            KNEE_FLEXION_STOP_RAD,
            KNEE_STOP_STIFFNESS,
            KNEE_STOP_DAMPING,
            BELT_DAMPING,
            MAX_PENETRATION_M,
            TIP_LIFT_M,
            SETTLE_TAU_S,
        ));
        c
    });

pub const CRASH_DYNAMICS: ShaderFile =
    shader_file!("crash/dynamics.wgsl", "src/model/dynamics.rs", || {
        use crate::model::dynamics::*;
        let mut c = ints!(
            N_CONTACTS,
            C_REAR_WHEEL,
            C_CASTOR,
            C_PLATE_EDGE_FLOOR,
            C_BACK_TOP_FLOOR,
            C_SEAT_ISCHIAL,
            C_SEAT_THIGH,
            C_BACK_PELVIS,
            C_BACK_LUMBAR,
            C_BACK_UPPER,
            C_PLATE_HEEL,
            C_PLATE_BALL,
            C_PLATE_EDGE_SOLE,
            C_OBSTACLE,
            N_OBSTACLE_SPHERES,
            C_OBSTACLE_EDGES,
            N_OBSTACLE_EDGES,
            N_OBSTACLE_PARTS,
            C_FLOOR,
            N_FLOOR_PARTS,
        );
        c.extend(floats!(MAX_EDGE_DEFLECTION_M));
        c
    });

/// The tracker, the scenario loop and the crash model's protocol hooks.
pub const CRASH_MOD: ShaderFile = shader_file!("crash/mod.wgsl", "src/model/mod.rs", none);

/// The crash model kernel (`simulate`, `probe`; [`super::CrashKernel`]).
pub const CRASH_FILES: &[ShaderFile] = &[
    VEC2,
    KERNEL,
    CRASH_PARAMS,
    CRASH_OUTCOME,
    CRASH_INJURY,
    CRASH_PULSE,
    CRASH_GEOMETRY,
    CRASH_DYNAMICS,
    CRASH_MOD,
];

// ---------------------------------------------------------------------------
// shaders/ride

pub const RIDE_SETUP: ShaderFile = shader_file!("ride/setup.wgsl", "src/ride/setup.rs", || {
    use super::{TRACK_LEFT, TRACK_RIGHT};
    use crate::ride::setup::*;
    ints!(
        N_DOF,
        Q_Z,
        Q_PITCH,
        Q_ROLL,
        Q_PELVIS,
        Q_SPINE,
        Q_CHEST_PITCH,
        Q_CHEST_ROLL,
        Q_NECK,
        Q_HEAD_PITCH,
        Q_HEAD_ROLL,
        Q_X,
        N_WHEELS,
        N_CHANNELS,
        TRACK_LEFT,
        TRACK_RIGHT,
    )
});

pub const RIDE_PROFILE: ShaderFile =
    shader_file!("ride/profile.wgsl", "src/ride/profile.rs", || {
        use super::{LINE_LEFT, LINE_RIGHT, LINE_TABLE};
        use crate::ride::profile::MAX_VERTICES;
        ints!(MAX_VERTICES, LINE_LEFT, LINE_RIGHT, LINE_TABLE)
    });

pub const RIDE_FILTER: ShaderFile = shader_file!("ride/filter.wgsl", "src/ride/filter.rs", || {
    use crate::ride::filter::*;
    ints!(MAX_SECTIONS, FILTER_STATE)
});

pub const RIDE_DYNAMICS: ShaderFile =
    shader_file!("ride/dynamics.wgsl", "src/ride/dynamics.rs", none);

pub const RIDE_OUTCOME: ShaderFile =
    shader_file!("ride/outcome.wgsl", "src/ride/outcome.rs", || {
        use crate::ride::outcome::*;
        ints!(
            STATUS_OK,
            STATUS_NONFINITE,
            STATUS_UNSTABLE,
            STATUS_NO_PROFILE
        )
    });

pub const RIDE_ISO2631: ShaderFile =
    shader_file!("ride/iso2631.wgsl", "src/comfort/iso2631.rs", || {
        use crate::comfort::ComfortClass;
        use crate::comfort::iso2631::HEALTH_SEATED;
        let classes = ComfortClass::ALL;
        // The last class is open above: its `hi`, never read, is 0.
        let hi = classes.map(|c| c.range().1);
        vec![
            ("HEALTH_SEATED_K", RustValue::F32s(HEALTH_SEATED.k.to_vec())),
            ("N_COMFORT_CLASSES", RustValue::Int(classes.len() as i64)),
            (
                "COMFORT_LO",
                RustValue::F32s(classes.map(|c| c.range().0).to_vec()),
            ),
            (
                "COMFORT_HI",
                RustValue::F32s(hi.map(|h| if h.is_finite() { h } else { 0.0 }).to_vec()),
            ),
        ]
    });

pub const RIDE_ANNOYANCE: ShaderFile =
    shader_file!("ride/annoyance.wgsl", "src/comfort/annoyance.rs", || {
        // Annoyance::LUO_2023 and what Annoyance::rate derives from it, in
        // f64 on the host; the device rounds them to f32.
        let m = crate::comfort::Annoyance::LUO_2023;
        let y_lo = m.lower_limit.ln().max(-m.b / m.a);
        let y_hi = ((1.0 - m.b) / m.a).max(y_lo);
        vec![
            ("ANNOYANCE_A", RustValue::F32(m.a)),
            ("ANNOYANCE_B", RustValue::F32(m.b)),
            ("ANNOYANCE_SIGMA", RustValue::F32(m.sigma())),
            ("ANNOYANCE_Y_LO", RustValue::F32(y_lo)),
            ("ANNOYANCE_Y_HI", RustValue::F32(y_hi)),
        ]
    });

/// The tracker, the scenario loop, the outcome reduction and the ride
/// model's protocol hooks.
pub const RIDE_MOD: ShaderFile = shader_file!("ride/mod.wgsl", "src/ride/mod.rs", || {
    use std::f64::consts::PI;
    floats!(PI)
});

/// The ride model kernel (`simulate`; [`super::RideKernel`]); vec2.wgsl for
/// the IEEE classification helpers.
pub const RIDE_FILES: &[ShaderFile] = &[
    VEC2,
    KERNEL,
    RIDE_SETUP,
    RIDE_PROFILE,
    RIDE_FILTER,
    RIDE_DYNAMICS,
    RIDE_OUTCOME,
    RIDE_ISO2631,
    RIDE_ANNOYANCE,
    DIST,
    RIDE_MOD,
];

/// Philox4x32-10 and its test kernel (`philox_blocks`;
/// [`super::PhiloxKernel`]).
pub const PHILOX_FILES: &[ShaderFile] = &[PHILOX, PHILOX_BLOCKS];

/// Every kernel, by name, and its files.
pub const KERNELS: &[(&str, &[ShaderFile])] = &[
    ("crash", CRASH_FILES),
    ("ride", RIDE_FILES),
    ("philox", PHILOX_FILES),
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
