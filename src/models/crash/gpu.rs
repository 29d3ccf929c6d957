//! The crash model on the GPU ([`CrashKernel`], `shaders/crash/`): what the
//! driver ([`Kernel`]) needs of it — the host-shared globals and progress,
//! the tables as words, each run's length and the steps per dispatch — and
//! its `probe` entry point. Parameters go up as sampled (`CrashParams<f32>`);
//! the device derives each set-up itself (bit-identical to the host's f32
//! set-up), so the lanes run in input order.

use crate::error::GpuError;
use crate::gpu::shaders::{
    KERNEL, RustValue, ShaderFile, VEC2, floats, ints, module_source, shader_file,
};
use crate::gpu::{Dispatch, Kernel, KernelModel, LOOP_BUDGET, Pass, Readback, Run};
use crate::models::crash::dynamics::CrashState;
use crate::models::crash::geometry::Setup;
use crate::models::crash::injury::HeadInjury;
use crate::models::crash::params::CrashParams;
use crate::models::crash::{CrashOutcome, Tables};

/// Per-dispatch constants of the crash kernel (WGSL `CrashGlobals`, the
/// uniform at binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct CrashGlobals {
    pub dispatch: Dispatch,
    /// Rows of the tabulated pulse (0 when unused).
    pub n_pulse: u32,
    /// Rows of the tabulated obstacle law (0 when unused).
    pub n_law: u32,
    pub pad0: u32,
    pub pad1: u32,
}

/// Words of the WGSL `Tracker` (outcome bookkeeping; opaque to the host).
pub const TRACKER_WORDS: usize = 56;

/// A scenario's run between dispatches (WGSL `CrashProgress`): the state,
/// the head-injury and outcome trackers, and where the run stands.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct CrashProgress {
    pub state: CrashState<f32>,
    /// With the state, an even number of words, so the 8-byte aligned
    /// `Tracker` (its points are `vec2`s) follows with no padding.
    pub injury: HeadInjury<f32>,
    pub tracker: [u32; TRACKER_WORDS],
    pub run: Run,
}

/// Integration steps per dispatch for these tables: the loop budget over a
/// generous count of one step's loop iterations (the obstacle law's linear
/// search runs for each of 8 contacts, the pulse's binary search once).
pub fn steps_per_dispatch(tables: &Tables<f32>) -> u32 {
    let law = tables.law_deflection_m.len() as u64;
    let pulse_bits = 64 - (tables.pulse_time_s.len() as u64).leading_zeros() as u64;
    let per_step = 320 + 8 * law + 2 * pulse_bits;
    (LOOP_BUDGET / per_step).clamp(1, 1000) as u32
}

/// The crash model, for [`Kernel`].
#[derive(Clone, Copy, Debug)]
pub struct CrashModel;

impl KernelModel for CrashModel {
    const NAME: &'static str = "crash";
    const KERNEL: &'static str = "CrashKernel";
    const STAGE: &'static str = "simulate";
    const SCENARIO: &'static str = "scenario";
    const FILES: &'static [ShaderFile] = FILES;
    const EXTRA_ENTRY_POINTS: &'static [&'static str] = &["probe"];
    const INPUT_BYTES: &'static [usize] = &[size_of::<CrashParams<f32>>()];
    const ADAPTIVE_SLICING: bool = false;

    type Params = CrashParams<f32>;
    type Tables = Tables<f32>;
    type Outcome = CrashOutcome<f32>;
    type Progress = CrashProgress;
    type Globals = CrashGlobals;
    /// The steps of the longest run, as the kernel derives them (the f32
    /// set-up is bit-identical on both sides).
    type Batch = u32;

    fn prepare(params: &[CrashParams<f32>], _: &Tables<f32>) -> u32 {
        params
            .iter()
            .map(|p| {
                let s = Setup::new(p);
                s.settle_steps + s.sim_steps
            })
            .max()
            .unwrap_or(0)
    }

    fn inputs<'a>(params: &'a [CrashParams<f32>], _: &'a u32) -> Vec<&'a [u8]> {
        vec![bytemuck::cast_slice(params)]
    }

    fn order(_: &u32) -> Option<&[usize]> {
        None
    }

    fn run_steps(longest: &u32) -> u32 {
        *longest
    }

    fn steps_per_dispatch(_: &u32, tables: &Tables<f32>, _unrolled: bool) -> u32 {
        steps_per_dispatch(tables)
    }

    /// Pulse times, pulse decelerations, law deflections, law forces; one
    /// dummy element when all are empty (a binding cannot be empty).
    fn table_words(tables: &Tables<f32>) -> Vec<f32> {
        let mut t = Vec::new();
        t.extend_from_slice(&tables.pulse_time_s);
        t.extend_from_slice(&tables.pulse_decel_g);
        t.extend_from_slice(&tables.law_deflection_m);
        t.extend_from_slice(&tables.law_force_n);
        if t.is_empty() {
            t.push(0.0);
        }
        t
    }

    fn globals(dispatch: Dispatch, tables: &Tables<f32>) -> CrashGlobals {
        CrashGlobals {
            dispatch,
            n_pulse: tables.pulse_time_s.len() as u32,
            n_law: tables.law_deflection_m.len() as u32,
            ..Default::default()
        }
    }

    fn unfinished() -> CrashOutcome<f32> {
        CrashOutcome {
            status: -1.0,
            ..Default::default()
        }
    }

    fn finished(o: &CrashOutcome<f32>) -> bool {
        o.status >= 0.0
    }

    /// The kernel writes an output whose event did not happen as 0.
    fn complete(o: &mut CrashOutcome<f32>) {
        o.mark_undefined();
    }
}

/// The crash model kernel: `simulate` (parameters → outcomes, the GPU twin
/// of [`crate::models::crash::simulate`] for `f32`) and [`Kernel::probe`]
/// (parameters → state after N steps).
pub type CrashKernel = Kernel<CrashModel>;

impl Kernel<CrashModel> {
    /// The state of each scenario after `steps` integration steps from its
    /// initial state (settling included): the GPU side of the step tests.
    pub fn probe(
        &self,
        params: &[CrashParams<f32>],
        tables: &Tables<f32>,
        steps: u32,
    ) -> Result<Vec<CrashState<f32>>, GpuError> {
        let pass = Pass {
            entry: "probe",
            stage: "probe",
            steps,
            readback: Readback::Progress,
        };
        let mut out = Vec::with_capacity(params.len());
        for batch in params.chunks(self.batch_size()) {
            // Every probe runs `steps` (the kernel's set-up is not needed).
            let staging = self.run_batch(&pass, batch, &steps, tables)?;
            let progress: Vec<CrashProgress> = self.gpu().read(&staging)?;
            if let Some(k) = progress.iter().position(|p| p.run.step != steps) {
                return Err(self.device_error(
                    pass.stage,
                    format!(
                        "scenario {k} of the batch took {} steps, not {steps}",
                        progress[k].run.step
                    ),
                ));
            }
            out.extend(progress.iter().map(|p| p.state));
        }
        Ok(out)
    }
}

// ---------------------------------------------------------------------------
// The WGSL files (shaders/crash/), each with its constants' Rust values

pub const CRASH_PARAMS: ShaderFile =
    shader_file!("crash/params.wgsl", "src/models/crash/params.rs", || {
        use crate::models::crash::params::*;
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
    shader_file!("crash/outcome.wgsl", "src/models/crash/outcome.rs", || {
        use crate::models::crash::outcome::*;
        ints!(
            STATUS_OK,
            STATUS_NONFINITE,
            STATUS_UNSTABLE,
            STATUS_JOINT_LIMIT,
            STATUS_PENETRATED,
            STATUS_ENERGY_GAIN
        )
    });

pub const CRASH_INJURY: ShaderFile =
    shader_file!("crash/injury.wgsl", "src/models/crash/injury.rs", || {
        use crate::models::crash::injury::*;
        let mut c = floats!(INJURY_BIN_S);
        c.extend(ints!(HIC15_BINS, HIC36_BINS, CLIP_BINS, INJURY_RING_LEN));
        c
    });

pub const CRASH_PULSE: ShaderFile =
    shader_file!("crash/pulse.wgsl", "src/models/crash/pulse.rs", || {
        use crate::models::crash::pulse::G;
        use std::f64::consts::PI;
        floats!(G, PI)
    });

pub const CRASH_GEOMETRY: ShaderFile = shader_file!(
    "crash/geometry.wgsl",
    "src/models/crash/geometry.rs",
    || {
        use crate::models::crash::geometry::*;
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
            THIGH_TOP_ABOVE_HIP,
            THIGH_TOP_START,
            CHEST_THIGH_STIFFNESS,
            CHEST_THIGH_DAMPING,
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
            KNEE_EXTENSION_STOP_SHORT_RAD,
            LUMBAR_FLEXION_ROM_RAD,
            LUMBAR_EXTENSION_ROM_RAD,
            NECK_FLEXION_ROM_RAD,
            NECK_EXTENSION_ROM_RAD,
            KNEE_FLEXION_ROM_RAD,
            KNEE_HYPEREXTENSION_ROM_RAD,
            JOINT_HARD_STOP_STIFFNESS,
            JOINT_HARD_STOP_DAMPING,
            LUMBAR_FLEXION_LIMIT_RAD,
            LUMBAR_EXTENSION_LIMIT_RAD,
            NECK_FLEXION_LIMIT_RAD,
            NECK_EXTENSION_LIMIT_RAD,
            KNEE_FLEXION_LIMIT_RAD,
            KNEE_HYPEREXTENSION_LIMIT_RAD,
            BELT_DAMPING,
            BELT_UNLOADING_DAMPING,
            MAX_PENETRATION_M,
            ENTRY_SLACK_M,
            CUSHION_BOTTOM_M,
            SHELL_STIFFNESS,
            SHELL_DAMPING,
            PADDED_MAX_PENETRATION_M,
            ENERGY_GAIN_FRACTION,
            ENERGY_GAIN_FLOOR_J,
            TIP_LIFT_M,
            REST_SPEED_MPS,
            REST_RATE_RAD_PER_S,
            REST_HOLD_S,
            SETTLE_TAU_S,
        ));
        c
    }
);

pub const CRASH_DYNAMICS: ShaderFile = shader_file!(
    "crash/dynamics.wgsl",
    "src/models/crash/dynamics.rs",
    || {
        use crate::models::crash::dynamics::*;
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
    }
);

/// The tracker, the scenario loop and the crash model's protocol hooks.
pub const CRASH_MOD: ShaderFile = shader_file!("crash/mod.wgsl", "src/models/crash/mod.rs", || {
    use crate::models::crash::FOOT_CODE;
    ints!(FOOT_CODE)
});

/// The crash model kernel (`simulate`, `probe`; [`CrashKernel`]).
pub const FILES: &[ShaderFile] = &[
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

/// The kernel's WGSL source.
pub fn source() -> String {
    module_source(FILES)
}
