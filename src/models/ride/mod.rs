//! The ride model (docs/brief.md §3, after Luo et al.): a wheelchair and its seated
//! occupant driven at constant speed over a road profile; ISO 2631-1
//! weighted chest and head accelerations, comfort, annoyance and the static
//! stability limits with the margins the run left. Derivation, parameter
//! sources and calibration in docs/ride.md §8.
//!
//! * [`params`]: the parameter registry ([`RIDE_PARAMS`], [`RideParams`]);
//! * [`outcome`]: the output registry ([`RIDE_OUTPUTS`], [`RideOutcome`]);
//! * [`profile`]: built-in roads (Luo et al.'s ditch and step) and the exact
//!   wheel-radius envelope;
//! * [`setup`]: lumped occupant from Luo et al. Table 3, Jacobians, mass and
//!   geometric stiffness matrices, static equilibrium;
//! * [`dynamics`]: forces, the semi-implicit Euler step, in-step weighting;
//! * [`filter`]: the ISO 2631-1 weightings as streaming biquads.
//!
//! `simulate::<T>` is the scenario function the engines call: the same
//! code path for every scenario, a fixed-size state, no allocation in the
//! step. Its WGSL twin is `shaders/ride/` ([`crate::gpu::RideKernel`],
//! docs/ride.md §8.11): the set-up and limits of [`scenario_setup`] stay on
//! the host, the step, the weighting, the `Tracker` and `finish` run on
//! the device.

pub mod dynamics;
pub mod filter;
pub mod gpu;
pub mod outcome;
pub mod params;
pub mod profile;
pub mod setup;

pub use outcome::{RIDE_OUTPUTS, RIDE_STATUSES, RideOutcome, ride_output};
pub use params::{RIDE_PARAMS, RideParams, ride_param_specs, ride_spec};
pub use setup::RideSetup;

use crate::comfort::Annoyance;
use crate::comfort::iso2631::{HEALTH_SEATED, comfort_class, total_value};
use crate::comfort::stability::{
    DriveAxle, PitchGeometry, RollModel, downhill_pitch_limit, downhill_slip_angle,
    suspension_roll_stiffness, uphill_pitch_limit, uphill_slip_angle,
};
use crate::num::real::Real;
use dynamics::{RideReport, RideState, mechanical_energy, step, time_of, weigh};
use outcome::{STATUS_NONFINITE, STATUS_OK, STATUS_UNSTABLE, comfort_code};
use setup::{N_CHANNELS, N_DOF, N_WHEELS, Q_PELVIS};

/// Which wheel track a wheel runs on (y > 0 is left).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Track {
    Left,
    Right,
}

/// Study-wide tabulated inputs: the road of `profile = "file"`, one
/// polyline per wheel track (x along the road from the leading axle's start,
/// non-decreasing, a repeated x a vertical face; z the height), so a
/// one-sided obstacle excites roll. Empty when unused.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RideTables<T> {
    pub left_x_m: Vec<T>,
    pub left_z_m: Vec<T>,
    pub right_x_m: Vec<T>,
    pub right_z_m: Vec<T>,
}

/// Why a road table is unusable.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileError {
    #[error("the {track} track needs at least two points, found {found}")]
    TooShort { track: &'static str, found: usize },
    #[error("the {track} track's x must not decrease: point {index} has x = {x} after {previous}")]
    Decreasing {
        track: &'static str,
        index: usize,
        x: f64,
        previous: f64,
    },
    #[error("the {track} track has a non-finite value at point {index}")]
    NonFinite { track: &'static str, index: usize },
}

impl<T: Real> RideTables<T> {
    /// Both tracks hold a usable polyline (the checks of [`Self::from_tracks`]
    /// passed, or were built in).
    pub fn is_loaded(&self) -> bool {
        self.left_x_m.len() >= 2
            && self.right_x_m.len() >= 2
            && self.left_x_m.len() == self.left_z_m.len()
            && self.right_x_m.len() == self.right_z_m.len()
    }
}

impl RideTables<f64> {
    /// Builds the tables from (x, z) points per track, checked: at least two
    /// points, finite, x non-decreasing. (The CSV reader of `profile_file`,
    /// [`crate::study::load_road`], feeds this.)
    pub fn from_tracks(left: &[(f64, f64)], right: &[(f64, f64)]) -> Result<Self, ProfileError> {
        fn check(track: &'static str, pts: &[(f64, f64)]) -> Result<(), ProfileError> {
            if pts.len() < 2 {
                return Err(ProfileError::TooShort {
                    track,
                    found: pts.len(),
                });
            }
            for (index, &(x, z)) in pts.iter().enumerate() {
                if !(x.is_finite() && z.is_finite()) {
                    return Err(ProfileError::NonFinite { track, index });
                }
                if index > 0 && x < pts[index - 1].0 {
                    return Err(ProfileError::Decreasing {
                        track,
                        index,
                        x,
                        previous: pts[index - 1].0,
                    });
                }
            }
            Ok(())
        }
        check("left", left)?;
        check("right", right)?;
        Ok(RideTables {
            left_x_m: left.iter().map(|p| p.0).collect(),
            left_z_m: left.iter().map(|p| p.1).collect(),
            right_x_m: right.iter().map(|p| p.0).collect(),
            right_z_m: right.iter().map(|p| p.1).collect(),
        })
    }

    pub fn cast<T: Real>(&self) -> RideTables<T> {
        let c = |v: &Vec<f64>| v.iter().map(|&x| T::of(x)).collect();
        RideTables {
            left_x_m: c(&self.left_x_m),
            left_z_m: c(&self.left_z_m),
            right_x_m: c(&self.right_x_m),
            right_z_m: c(&self.right_z_m),
        }
    }
}

/// Names of the trace columns, in order. Wheels: drive left/right (`dl`,
/// `dr`; `rl`, `rr` before the drive could be at the front), castor
/// left/right (`cl`, `cr`). `ground_*` is the raw profile under
/// the wheel centre, `effective_*` the wheel-radius-filtered profile
/// (envelope − radius). Frame z is the CG's vertical displacement from the
/// unloaded geometry; pitch and roll are from level. Accelerations are the
/// chest and head signals before weighting; `*_aw*` the weighted ones (held
/// between filter samples).
pub const RIDE_TRACE_COLUMNS: &[&str] = &[
    "time_s",
    "position_m",
    "speed_mps",
    "ground_dl_m",
    "ground_dr_m",
    "ground_cl_m",
    "ground_cr_m",
    "effective_dl_m",
    "effective_dr_m",
    "effective_cl_m",
    "effective_cr_m",
    "frame_z_m",
    "frame_pitch_deg",
    "frame_roll_deg",
    "load_dl_n",
    "load_dr_n",
    "load_cl_n",
    "load_cr_n",
    "suspension_dl_m",
    "suspension_dr_m",
    "suspension_cl_m",
    "suspension_cr_m",
    "cushion_n",
    "cushion_compression_m",
    "chest_pitch_deg",
    "chest_roll_deg",
    "head_pitch_deg",
    "head_roll_deg",
    "seat_az_mps2",
    "chest_ax_mps2",
    "chest_ay_mps2",
    "chest_az_mps2",
    "head_ax_mps2",
    "head_ay_mps2",
    "head_az_mps2",
    "chest_awx_mps2",
    "chest_awy_mps2",
    "chest_awz_mps2",
    "head_awx_mps2",
    "head_awy_mps2",
    "head_awz_mps2",
    "energy_j",
];

/// The static stability limits of the scenario's chair (Luo et al. §2, as
/// corrected in src/comfort/stability.rs), radians.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits {
    pub roll: f64,
    pub pitch_up: f64,
    pub pitch_down: f64,
    pub slip_up: f64,
    pub slip_down: f64,
}

/// The limits for the combined CG of the set-up: a from the rear axle, h
/// above the ground, wheelbase L; the drive on the axle `drive_position`
/// names (docs/ride.md §5.3–§5.4): climbing, the drive wheels' adhesion
/// `mu_tyre_ground` against the castors' `rolling_resistance`; descending,
/// the drive wheels held (`mu_tyre_ground`) and the castors rolling. Roll
/// (§5.5): the chair on its tyres (k_t per side = drive + castor tyre) and,
/// with `suspension = "independent"`, on its springs (roll centre on the
/// ground, K_r = Σ ½ k_w B² over the axles from the wheel rates, the
/// unsprung weight at the wheel centres); the track is the lateral distance
/// between the two side lines of the support polygon at the CG's x
/// (docs/ride.md §8.5).
pub fn limits(p: &RideParams<f64>, s: &RideSetup<f64>) -> Limits {
    let (a, h, l) = (s.cg[0], s.cg[2], p.wheelbase_m);
    let g = PitchGeometry {
        cg_to_rear_axle_m: a,
        cg_height_m: h,
        wheelbase_m: l,
    };
    let (rear_track, front_track) = if s.drive_front {
        (p.castor_track_m, p.drive_track_m)
    } else {
        (p.drive_track_m, p.castor_track_m)
    };
    let track = rear_track + (front_track - rear_track) * a / l;
    let unsprung: f64 = s.unsprung_mass.iter().sum();
    let (unsprung_height, roll_stiffness) = if unsprung > 0.0 {
        let mut first = 0.0;
        let mut k_r = 0.0;
        for (w, wheel) in s.wheels.iter().enumerate() {
            first += s.unsprung_mass[w] * wheel.radius;
            // Half of each axle's ½ k B²: the two wheels of an axle are
            // counted one by one.
            let axle_track = if w < 2 {
                p.drive_track_m
            } else {
                p.castor_track_m
            };
            k_r += 0.5
                * suspension_roll_stiffness(
                    s.k_diag[setup::Q_SUSPENSION + w],
                    1.0,
                    1.0,
                    axle_track,
                );
        }
        (first / unsprung, k_r)
    } else {
        (0.0, f64::INFINITY)
    };
    let sprung_mass = s.total_mass - unsprung;
    let sprung_height = (s.total_mass * h - unsprung * unsprung_height) / sprung_mass;
    let roll = RollModel {
        sprung_weight_n: sprung_mass * setup::G,
        unsprung_weight_n: unsprung * setup::G,
        track_m: track,
        sprung_cg_height_m: sprung_height,
        roll_centre_height_m: 0.0,
        unsprung_cg_height_m: unsprung_height,
        roll_stiffness_nm_per_rad: roll_stiffness,
        tyre_stiffness_n_per_m: p.drive_tyre_stiffness_n_per_m + p.castor_tyre_stiffness_n_per_m,
    };
    let (drive, mu_front, mu_rear) = if s.drive_front {
        (DriveAxle::Front, p.mu_tyre_ground, p.rolling_resistance)
    } else {
        (DriveAxle::Rear, p.rolling_resistance, p.mu_tyre_ground)
    };
    Limits {
        roll: roll.roll_limit(),
        pitch_up: uphill_pitch_limit(&g),
        pitch_down: downhill_pitch_limit(&g),
        slip_up: uphill_slip_angle(&g, drive, p.mu_tyre_ground, p.rolling_resistance),
        slip_down: downhill_slip_angle(&g, mu_front, mu_rear),
    }
}

/// A per-step callback: set-up, step index, state after the step, and the
/// step's report.
pub type Observer<'a, T> = dyn FnMut(&RideSetup<T>, u32, &RideState<T>, &RideReport<T>) + 'a;

/// The scenario's set-up in the engine's float type and its stability
/// limits, both derived in f64 (`RideSetup::new`, [`limits`]) and the set-up
/// cast: what [`simulate`] integrates from, and what the GPU engine uploads.
pub fn scenario_setup<T: Real>(
    params: &RideParams<T>,
    tables: &RideTables<T>,
) -> (RideSetup<T>, Limits) {
    let p = params.to_f64();
    let s64 = RideSetup::new(&p, tables);
    let lim = limits(&p, &s64);
    (s64.cast(), lim)
}

/// Runs one scenario to completion.
pub fn simulate<T: Real>(params: &RideParams<T>, tables: &RideTables<T>) -> RideOutcome<T> {
    let (s, lim) = scenario_setup(params, tables);
    run_setup(&s, &lim, tables, 0, &mut |_, _, _, _| {})
}

/// Runs one scenario and records a trace row (see [`RIDE_TRACE_COLUMNS`])
/// every `every_steps` steps.
pub fn simulate_traced<T: Real>(
    params: &RideParams<T>,
    tables: &RideTables<T>,
    every_steps: usize,
) -> (RideOutcome<T>, Vec<Vec<f64>>) {
    let (s, lim) = scenario_setup(params, tables);
    let mut rows = Vec::new();
    let out = run_setup(
        &s,
        &lim,
        tables,
        every_steps.max(1),
        &mut |s, i, st, rep| rows.push(trace_row(s, i, st, rep, tables)),
    );
    (out, rows)
}

/// One trace row for the state after step `i` (the report is the step's).
pub fn trace_row<T: Real>(
    s: &RideSetup<T>,
    i: u32,
    st: &RideState<T>,
    rep: &RideReport<T>,
    tables: &RideTables<T>,
) -> Vec<f64> {
    let deg = 180.0 / std::f64::consts::PI;
    let mut row = Vec::with_capacity(RIDE_TRACE_COLUMNS.len());
    row.push(time_of(s, i).f64());
    row.push((s.speed * time_of(s, i) + st.q[setup::Q_X]).f64());
    row.push((s.speed + st.v[setup::Q_X]).f64());
    for w in 0..N_WHEELS {
        let (xs, zs) = s.track(s.wheels[w].track, tables);
        row.push(profile::height(xs, zs, rep.wheel_x[w]).f64());
    }
    for w in 0..N_WHEELS {
        row.push((rep.envelope[w] - s.wheels[w].radius).f64());
    }
    let q = &st.q;
    row.push(q[setup::Q_Z].f64());
    row.push(q[setup::Q_PITCH].f64() * deg);
    row.push(q[setup::Q_ROLL].f64() * deg);
    for w in 0..N_WHEELS {
        row.push(rep.load[w].f64());
    }
    for w in 0..N_WHEELS {
        row.push(q[setup::Q_SUSPENSION + w].f64());
    }
    row.push(rep.cushion_n.f64());
    row.push((-q[Q_PELVIS]).f64());
    for k in [
        setup::Q_CHEST_PITCH,
        setup::Q_CHEST_ROLL,
        setup::Q_HEAD_PITCH,
        setup::Q_HEAD_ROLL,
    ] {
        row.push(q[k].f64() * deg);
    }
    row.push(rep.seat_az.f64());
    for c in 0..N_CHANNELS {
        row.push(rep.signals[c].f64());
    }
    for c in 0..N_CHANNELS {
        row.push(st.weighted[c].f64());
    }
    row.push(mechanical_energy(s, st, tables, i + 1).f64());
    row
}

/// Running extremes over the run.
struct Tracker<T> {
    pitch_extreme: T,
    roll_extreme: T,
    pitch_min: T,
    pitch_max: T,
    load_min: T,
    lift_off: bool,
}

impl<T: Real> Tracker<T> {
    fn new(st: &RideState<T>) -> Self {
        Tracker {
            pitch_extreme: st.q[setup::Q_PITCH],
            roll_extreme: st.q[setup::Q_ROLL],
            pitch_min: st.q[setup::Q_PITCH],
            pitch_max: st.q[setup::Q_PITCH],
            load_min: T::infinity(),
            lift_off: false,
        }
    }

    fn update(&mut self, st: &RideState<T>, rep: &RideReport<T>) {
        let (pitch, roll) = (st.q[setup::Q_PITCH], st.q[setup::Q_ROLL]);
        if pitch.abs() > self.pitch_extreme.abs() {
            self.pitch_extreme = pitch;
        }
        if roll.abs() > self.roll_extreme.abs() {
            self.roll_extreme = roll;
        }
        self.pitch_min = self.pitch_min.min(pitch);
        self.pitch_max = self.pitch_max.max(pitch);
        for w in 0..N_WHEELS {
            self.load_min = self.load_min.min(rep.load[w]);
            if rep.deflection[w] <= T::zero() {
                self.lift_off = true;
            }
        }
    }
}

/// Health check of the state: finite, and within the small-angle model's
/// reach (angles under 0.5 rad, relative displacements under 0.2 m; the
/// frame's height and the drive lag follow the road and are not bounded).
fn state_status<T: Real>(st: &RideState<T>) -> u32 {
    let mut finite = true;
    let mut bounded = true;
    for i in 0..N_DOF {
        finite &= st.q[i].is_finite() && st.v[i].is_finite();
        bounded &= st.v[i].abs() < T::of(50.0);
    }
    for i in [
        setup::Q_PITCH,
        setup::Q_ROLL,
        setup::Q_CHEST_PITCH,
        setup::Q_CHEST_ROLL,
        setup::Q_HEAD_PITCH,
        setup::Q_HEAD_ROLL,
    ] {
        bounded &= st.q[i].abs() < T::of(0.5);
    }
    for i in [Q_PELVIS, setup::Q_SPINE, setup::Q_NECK] {
        bounded &= st.q[i].abs() < T::of(0.2);
    }
    for w in 0..N_WHEELS {
        bounded &= st.q[setup::Q_SUSPENSION + w].abs() < T::of(0.2);
    }
    if !finite {
        STATUS_NONFINITE
    } else if !bounded {
        STATUS_UNSTABLE
    } else {
        STATUS_OK
    }
}

/// [`simulate`] from an already derived (and possibly modified) set-up and
/// its limits: the entry point of the physics tests. `observe` is called
/// every `every` steps (0: never), after the step.
pub fn run_setup<T: Real>(
    s: &RideSetup<T>,
    lim: &Limits,
    tables: &RideTables<T>,
    every: usize,
    observe: &mut Observer<T>,
) -> RideOutcome<T> {
    let mut st = RideState::initial(s);
    let mut tracker = Tracker::new(&st);
    let mut status = match s.invalid {
        Some(code) => code,
        None => state_status(&st),
    };
    let mut done = 0u32;
    if status == STATUS_OK {
        for i in 0..s.steps {
            let rep = step(s, &mut st, tables, i);
            weigh(s, &mut st, &rep, i);
            tracker.update(&st, &rep);
            if every > 0 && (i as usize).is_multiple_of(every) {
                observe(s, i, &st, &rep);
            }
            done = i + 1;
            if i % 64 == 63 {
                status = state_status(&st);
                if status != STATUS_OK {
                    break;
                }
            }
        }
        status = status.max(state_status(&st));
    }
    finish(s, lim, &st, &tracker, done, status)
}

fn finish<T: Real>(
    s: &RideSetup<T>,
    lim: &Limits,
    st: &RideState<T>,
    tr: &Tracker<T>,
    steps_done: u32,
    status: u32,
) -> RideOutcome<T> {
    let samples = (steps_done / s.decimation).max(1) as f64;
    let aw: [f64; N_CHANNELS] = std::array::from_fn(|c| (st.sum_sq[c].f64() / samples).sqrt());
    let chest_av = total_value([aw[0], aw[1], aw[2]], &HEALTH_SEATED);
    let head_av = total_value([aw[3], aw[4], aw[5]], &HEALTH_SEATED);
    let class = comfort_class(chest_av.max(head_av)).map_or(0, comfort_code);
    let annoy = |a: f64| 100.0 * Annoyance::LUO_2023.rate(a);
    let deg = 180.0 / std::f64::consts::PI;
    let up = (-tr.pitch_min.f64()).max(0.0);
    let down = tr.pitch_max.f64().max(0.0);
    let roll = tr.roll_extreme.f64().abs();
    let t = T::of;
    RideOutcome {
        chest_awx: t(aw[0]),
        chest_awy: t(aw[1]),
        chest_awz: t(aw[2]),
        head_awx: t(aw[3]),
        head_awy: t(aw[4]),
        head_awz: t(aw[5]),
        chest_av: t(chest_av),
        head_av: t(head_av),
        comfort_class: t(class as f64),
        annoyance_chest_pct: t(annoy(chest_av)),
        annoyance_head_pct: t(annoy(head_av)),
        pitch_max_deg: t(tr.pitch_extreme.f64() * deg),
        roll_max_deg: t(tr.roll_extreme.f64() * deg),
        roll_limit_deg: t(lim.roll * deg),
        roll_margin_deg: t((lim.roll - roll) * deg),
        pitch_limit_up_deg: t(lim.pitch_up * deg),
        pitch_margin_up_deg: t((lim.pitch_up - up) * deg),
        pitch_limit_down_deg: t(lim.pitch_down * deg),
        pitch_margin_down_deg: t((lim.pitch_down - down) * deg),
        slip_angle_up_deg: t(lim.slip_up * deg),
        slip_margin_up_deg: t((lim.slip_up - up) * deg),
        slip_angle_down_deg: t(lim.slip_down * deg),
        slip_margin_down_deg: t((lim.slip_down - down) * deg),
        wheel_load_min_n: if tr.load_min.is_finite() {
            tr.load_min
        } else {
            T::zero()
        },
        lift_off: if tr.lift_off { T::one() } else { T::zero() },
        status: t(status as f64),
    }
}
