//! The ride model on the GPU ([`RideKernel`], `shaders/ride/`): the host
//! derives each scenario's set-up and stability limits exactly as the CPU
//! engine does (f64, cast to f32: [`crate::models::ride::scenario_setup`]) and
//! orders the lanes; the driver ([`Kernel`]) uploads them, and the device
//! integrates — `step`, the in-step weighting, the tracker and the outcome
//! reduction `finish` — in slices of steps; only the `RideOutcome<f32>`
//! comes back. docs/ride.md §8.11.

use std::cmp::Reverse;

use rayon::prelude::*;

use crate::error::GpuError;
use crate::gpu::shaders::{
    DIST, KERNEL, RustValue, ShaderFile, VEC2, floats, ints, module_source, none, shader_file,
};
use crate::gpu::{Dispatch, Kernel, KernelModel, LOOP_BUDGET, Run};
use crate::models::ride::dynamics::RideState;
use crate::models::ride::filter::StreamingWeighting;
use crate::models::ride::outcome::STATUS_OK;
use crate::models::ride::profile::{MAX_VERTICES, Polyline};
use crate::models::ride::setup::{N_CHANNELS, N_DOF, N_WHEELS, PointJ, RideSetup, Wheel};
use crate::models::ride::{Limits, RideOutcome, RideParams, RideTables, Track, scenario_setup};

/// Where a WGSL `Line` reads its vertices (`Line::source`): the set-up's
/// left or right built-in track, or the study tables. The Rust twin takes
/// slices; the codes are the device's.
pub const LINE_LEFT: u32 = 0;
pub const LINE_RIGHT: u32 = 1;
pub const LINE_TABLE: u32 = 2;

/// Track codes of [`GpuWheel::track`] (WGSL `TRACK_LEFT`, `TRACK_RIGHT`).
pub const TRACK_LEFT: u32 = 0;
pub const TRACK_RIGHT: u32 = 1;

/// A wheel as the device reads it: `Wheel<f32>` with the track as a code
/// and without `static_load` (set-up only). WGSL `Wheel`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuWheel {
    pub radius: f32,
    pub stiffness: f32,
    pub damping: f32,
    pub half_contact: f32,
    pub x0: f32,
    pub track: u32,
    pub jx: [f32; N_DOF],
    pub jz: [f32; N_DOF],
    pub bump_m: f32,
    pub rebound_m: f32,
}

impl GpuWheel {
    pub fn new(w: &Wheel<f32>) -> Self {
        GpuWheel {
            radius: w.radius,
            stiffness: w.stiffness,
            damping: w.damping,
            half_contact: w.half_contact,
            x0: w.x0,
            track: match w.track {
                Track::Left => TRACK_LEFT,
                Track::Right => TRACK_RIGHT,
            },
            jx: w.jx,
            jz: w.jz,
            bump_m: w.bump_m,
            rebound_m: w.rebound_m,
        }
    }
}

/// A built-in road track: `Polyline<f32>` with its length as u32. WGSL
/// `Polyline`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuPolyline {
    pub x: [f32; MAX_VERTICES],
    pub z: [f32; MAX_VERTICES],
    pub len: u32,
}

impl GpuPolyline {
    pub fn new(p: &Polyline<f32>) -> Self {
        GpuPolyline {
            x: p.x,
            z: p.z,
            len: p.len as u32,
        }
    }
}

/// One scenario's set-up as the device reads it (WGSL `RideSetup`): the
/// fields of `RideSetup<f32>` the step, the weighting, the tracker and the
/// outcome reduction read, in `RideSetup`'s order and with its names.
/// Left out, being host-side only: `filter_rate_hz`, `free` (already folded
/// into `mass_inv`), `mass` and `gz` (energy, tests), `road_length` (already
/// in `steps`), `total_mass`, `cg`, `bodies` (the limits, computed on the
/// host), `unsprung_mass` and `drive_front` (set-up and limits only).
/// `from_file` is 0/1 and `invalid` the status code, `STATUS_OK` for
/// `None` (an invalid set-up never carries `STATUS_OK`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuRideSetup {
    pub dt: f32,
    pub steps: u32,
    pub decimation: u32,
    pub speed: f32,
    pub gravity: f32,
    pub mass_inv: [[f32; N_DOF]; N_DOF],
    pub kg: [[f32; N_DOF]; N_DOF],
    pub q_const: [f32; N_DOF],
    pub k_diag: [f32; N_DOF],
    pub c_diag: [f32; N_DOF],
    pub cushion_k: f32,
    pub cushion_c: f32,
    pub wheels: [GpuWheel; N_WHEELS],
    pub bump_stop_k: f32,
    pub drive_gain: f32,
    pub traction_mu: f32,
    pub drive_row: [f32; N_DOF],
    pub chest: PointJ<f32>,
    pub head: PointJ<f32>,
    pub seat: PointJ<f32>,
    pub chest_pitch: [f32; N_DOF],
    pub chest_roll: [f32; N_DOF],
    pub head_pitch: [f32; N_DOF],
    pub head_roll: [f32; N_DOF],
    pub strapdown: f32,
    pub filters: [StreamingWeighting<f32>; N_CHANNELS],
    pub left: GpuPolyline,
    pub right: GpuPolyline,
    pub from_file: u32,
    pub q0: [f32; N_DOF],
    pub invalid: u32,
}

impl GpuRideSetup {
    /// The device's copy of a set-up (already cast to f32: no rounding
    /// here).
    pub fn new(s: &RideSetup<f32>) -> Self {
        GpuRideSetup {
            dt: s.dt,
            steps: s.steps,
            decimation: s.decimation,
            speed: s.speed,
            gravity: s.gravity,
            mass_inv: s.mass_inv,
            kg: s.kg,
            q_const: s.q_const,
            k_diag: s.k_diag,
            c_diag: s.c_diag,
            cushion_k: s.cushion_k,
            cushion_c: s.cushion_c,
            wheels: s.wheels.map(|w| GpuWheel::new(&w)),
            bump_stop_k: s.bump_stop_k,
            drive_gain: s.drive_gain,
            traction_mu: s.traction_mu,
            drive_row: s.drive_row,
            chest: s.chest,
            head: s.head,
            seat: s.seat,
            chest_pitch: s.chest_pitch,
            chest_roll: s.chest_roll,
            head_pitch: s.head_pitch,
            head_roll: s.head_roll,
            strapdown: s.strapdown,
            filters: s.filters,
            left: GpuPolyline::new(&s.left),
            right: GpuPolyline::new(&s.right),
            from_file: s.from_file as u32,
            q0: s.q0,
            invalid: s.invalid.unwrap_or(STATUS_OK),
        }
    }

    /// The order scenarios run in within a batch: longest runs first, in
    /// buckets of 2048 steps, and within a bucket those on the same road
    /// shapes, tyre models (one envelope or two tandem cams) and filter
    /// rate together, so that neighbouring lanes take the same branches and
    /// finish together.
    fn lane_key(&self) -> (Reverse<u32>, [u32; 5], Reverse<u32>) {
        let steps = self.run_steps();
        let tandem = self
            .wheels
            .iter()
            .enumerate()
            .map(|(w, wh)| ((wh.half_contact > 0.0) as u32) << w)
            .sum();
        (
            Reverse(steps / 2048),
            [
                self.from_file,
                self.left.len,
                self.right.len,
                tandem,
                self.decimation,
            ],
            Reverse(steps),
        )
    }

    /// Steps the device will integrate: none for an invalid set-up.
    pub fn run_steps(&self) -> u32 {
        if self.invalid == STATUS_OK {
            self.steps
        } else {
            0
        }
    }
}

/// The stability limits, radians, rounded to f32 (WGSL `Limits`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuLimits {
    pub roll: f32,
    pub pitch_up: f32,
    pub pitch_down: f32,
    pub slip_up: f32,
    pub slip_down: f32,
}

impl GpuLimits {
    pub fn new(l: &Limits) -> Self {
        GpuLimits {
            roll: l.roll as f32,
            pitch_up: l.pitch_up as f32,
            pitch_down: l.pitch_down as f32,
            slip_up: l.slip_up as f32,
            slip_down: l.slip_down as f32,
        }
    }
}

/// Per-dispatch constants of the ride kernel (WGSL `RideGlobals`, the
/// uniform at binding 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct RideGlobals {
    pub dispatch: Dispatch,
    /// Points of the left and right road tables (0 when unused).
    pub n_left: u32,
    pub n_right: u32,
    pub pad0: u32,
    pub pad1: u32,
}

/// Words of the WGSL ride `Tracker` (opaque to the host).
pub const RIDE_TRACKER_WORDS: usize = 6;

/// A ride scenario's run between dispatches (WGSL `RideProgress`): the
/// state, the tracker, and where the run stands.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct RideProgress {
    pub state: RideState<f32>,
    pub tracker: [u32; RIDE_TRACKER_WORDS],
    pub run: Run,
}

/// Loop iterations of one ride step outside the road envelope, every loop
/// counted as written in the WGSL (forces 563, step 435, weighting 36,
/// tracker 4, a health check's 28 as if every step had one, the step loop's
/// own), rounded up.
const STEP_LOOPS_ROLLED: u64 = 1100;

/// The same where the compiler unrolls the loops of fixed trip count (all
/// but the wheel loops, the envelope's and the step loop), as lavapipe does:
/// the tyre and stop loops' 4 each, the step loop's 1, and a margin.
const STEP_LOOPS_UNROLLED: u64 = 12;

/// Envelope evaluations per step: four wheels, two tandem cams each.
const ENVELOPES_PER_STEP: u64 = 8;

/// Bisection iterations over `n` vertices.
fn bisection(n: usize) -> u64 {
    (usize::BITS - n.leading_zeros()) as u64
}

/// The most vertices of `xs` (non-decreasing) within any window of width
/// `width`.
fn max_in_window(xs: &[f32], width: f64) -> usize {
    let mut best = 0;
    let mut lo = 0;
    for hi in 0..xs.len() {
        while (xs[hi] as f64) - (xs[lo] as f64) > width {
            lo += 1;
        }
        best = best.max(hi + 1 - lo);
    }
    best
}

/// Integration steps per dispatch for these set-ups and tables: the loop
/// budget over a generous count of one step's loop iterations, every loop
/// counted (`unrolled = false`: safe on any driver) or only those whose trip
/// count depends on data (`unrolled = true`: what a driver that unrolls the
/// others runs). An envelope evaluation bisects the polyline and then visits
/// the vertices within a wheel radius of the centre, one before them and
/// the one that ends the scan: at most 16 for a built-in road, for a `file`
/// table as many as its densest stretch of one wheel diameter holds.
pub fn ride_steps_per_dispatch(
    setups: &[GpuRideSetup],
    tables: &RideTables<f32>,
    unrolled: bool,
) -> u32 {
    let builtin = bisection(MAX_VERTICES) + MAX_VERTICES as u64;
    let mut per_envelope = builtin;
    if setups.iter().any(|s| s.from_file != 0) {
        let r = setups
            .iter()
            .flat_map(|s| s.wheels.iter())
            .map(|w| w.radius as f64)
            .fold(0.0, f64::max);
        // A little wider than the diameter, for the rounding of x − r.
        let width = 2.0 * r * (1.0 + 1e-6) + 1e-6;
        for xs in [&tables.left_x_m, &tables.right_x_m] {
            let window = (max_in_window(xs, width) as u64 + 2).min(xs.len() as u64);
            per_envelope = per_envelope.max(bisection(xs.len()) + window);
        }
    }
    let fixed = if unrolled {
        STEP_LOOPS_UNROLLED
    } else {
        STEP_LOOPS_ROLLED
    };
    let per_step = fixed + ENVELOPES_PER_STEP * per_envelope;
    (LOOP_BUDGET / per_step).clamp(1, 4000) as u32
}

/// A batch as the host prepared it: the set-ups and limits in lane order,
/// the scenario each lane runs, and each scenario's step count.
pub struct RideBatch {
    setups: Vec<GpuRideSetup>,
    limits: Vec<GpuLimits>,
    order: Vec<usize>,
    /// Each scenario's `steps` (its set-up's, as the CPU engine counts
    /// them), in input order.
    steps: Vec<u32>,
}

/// The ride model, for [`Kernel`].
#[derive(Clone, Copy, Debug)]
pub struct RideModel;

impl KernelModel for RideModel {
    const NAME: &'static str = "ride";
    const KERNEL: &'static str = "RideKernel";
    const STAGE: &'static str = "ride simulate";
    const SCENARIO: &'static str = "ride scenario";
    const FILES: &'static [ShaderFile] = FILES;
    const EXTRA_ENTRY_POINTS: &'static [&'static str] = &[];
    const INPUT_BYTES: &'static [usize] = &[size_of::<GpuRideSetup>(), size_of::<GpuLimits>()];
    const ADAPTIVE_SLICING: bool = true;

    type Params = RideParams<f32>;
    type Tables = RideTables<f32>;
    type Outcome = RideOutcome<f32>;
    type Progress = RideProgress;
    type Globals = RideGlobals;
    type Batch = RideBatch;

    /// The host's share, exactly as the CPU engine does it; then the lanes
    /// longest run first (fewer idle lanes), grouped as
    /// `GpuRideSetup::lane_key` says.
    fn prepare(params: &[RideParams<f32>], tables: &RideTables<f32>) -> RideBatch {
        let prepared: Vec<(GpuRideSetup, GpuLimits)> = params
            .par_iter()
            .map(|p| {
                let (s, lim) = scenario_setup(p, tables);
                (GpuRideSetup::new(&s), GpuLimits::new(&lim))
            })
            .collect();
        let mut order: Vec<usize> = (0..params.len()).collect();
        order.sort_by_key(|&k| prepared[k].0.lane_key());
        RideBatch {
            setups: order.iter().map(|&k| prepared[k].0).collect(),
            limits: order.iter().map(|&k| prepared[k].1).collect(),
            steps: prepared.iter().map(|p| p.0.steps).collect(),
            order,
        }
    }

    fn inputs<'a>(_: &'a [RideParams<f32>], batch: &'a RideBatch) -> Vec<&'a [u8]> {
        vec![
            bytemuck::cast_slice(&batch.setups),
            bytemuck::cast_slice(&batch.limits),
        ]
    }

    fn order(batch: &RideBatch) -> Option<&[usize]> {
        Some(&batch.order)
    }

    fn run_steps(batch: &RideBatch) -> u32 {
        batch
            .setups
            .iter()
            .map(|s| s.run_steps())
            .max()
            .unwrap_or(0)
    }

    fn steps_per_dispatch(batch: &RideBatch, tables: &RideTables<f32>, unrolled: bool) -> u32 {
        ride_steps_per_dispatch(&batch.setups, tables, unrolled)
    }

    /// Left x, left z, right x, right z; one dummy element when all are
    /// empty (a binding cannot be empty).
    fn table_words(tables: &RideTables<f32>) -> Vec<f32> {
        let mut t = Vec::new();
        t.extend_from_slice(&tables.left_x_m);
        t.extend_from_slice(&tables.left_z_m);
        t.extend_from_slice(&tables.right_x_m);
        t.extend_from_slice(&tables.right_z_m);
        if t.is_empty() {
            t.push(0.0);
        }
        t
    }

    fn globals(dispatch: Dispatch, tables: &RideTables<f32>) -> RideGlobals {
        RideGlobals {
            dispatch,
            n_left: tables.left_x_m.len() as u32,
            n_right: tables.right_x_m.len() as u32,
            ..Default::default()
        }
    }

    fn unfinished() -> RideOutcome<f32> {
        RideOutcome {
            status: -1.0,
            ..Default::default()
        }
    }

    fn finished(o: &RideOutcome<f32>) -> bool {
        o.status >= 0.0
    }
}

/// The ride model kernel: parameters → outcomes, the GPU twin of
/// [`crate::models::ride::simulate`] for `f32` (`simulate`, in input order).
pub type RideKernel = Kernel<RideModel>;

impl Kernel<RideModel> {
    /// `simulate`, with each scenario's step count (its set-up's `steps`,
    /// as the CPU engine counts them).
    pub fn simulate_with_steps(
        &self,
        params: &[RideParams<f32>],
        tables: &RideTables<f32>,
    ) -> Result<Vec<(RideOutcome<f32>, u32)>, GpuError> {
        let mut out = Vec::with_capacity(params.len());
        self.simulate_batches(params, tables, |batch, outcomes| {
            out.extend(outcomes.into_iter().zip(batch.steps.iter().copied()));
        })?;
        Ok(out)
    }
}

// ---------------------------------------------------------------------------
// The WGSL files (shaders/ride/), each with its constants' Rust values

pub const RIDE_SETUP: ShaderFile =
    shader_file!("ride/setup.wgsl", "src/models/ride/setup.rs", || {
        use crate::models::ride::setup::*;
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
            Q_SUSPENSION,
            N_WHEELS,
            N_CHANNELS,
            TRACK_LEFT,
            TRACK_RIGHT,
        )
    });

pub const RIDE_PROFILE: ShaderFile =
    shader_file!("ride/profile.wgsl", "src/models/ride/profile.rs", || {
        use crate::models::ride::profile::MAX_VERTICES;
        ints!(MAX_VERTICES, LINE_LEFT, LINE_RIGHT, LINE_TABLE)
    });

pub const RIDE_FILTER: ShaderFile =
    shader_file!("ride/filter.wgsl", "src/models/ride/filter.rs", || {
        use crate::models::ride::filter::*;
        ints!(MAX_SECTIONS, FILTER_STATE)
    });

pub const RIDE_DYNAMICS: ShaderFile =
    shader_file!("ride/dynamics.wgsl", "src/models/ride/dynamics.rs", none);

pub const RIDE_OUTCOME: ShaderFile =
    shader_file!("ride/outcome.wgsl", "src/models/ride/outcome.rs", || {
        use crate::models::ride::outcome::*;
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
pub const RIDE_MOD: ShaderFile = shader_file!("ride/mod.wgsl", "src/models/ride/mod.rs", || {
    use std::f64::consts::PI;
    floats!(PI)
});

/// The ride model kernel (`simulate`; [`RideKernel`]); vec2.wgsl for
/// the IEEE classification helpers.
pub const FILES: &[ShaderFile] = &[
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

/// The kernel's WGSL source.
pub fn source() -> String {
    module_source(FILES)
}
