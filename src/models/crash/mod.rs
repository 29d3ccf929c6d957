//! The crash model (docs/brief.md §2): bodies, contacts, restraints, pulse and the
//! fixed-step integrator. Derivation in `docs/model.md`.

pub mod animation;
pub mod dynamics;
pub mod geometry;
pub mod gpu;
pub mod injury;
pub mod outcome;
pub mod params;
pub mod pulse;
pub mod scene;

pub use outcome::{CRASH_OUTPUTS, CrashOutcome, crash_output};

use crate::models::crash::injury::{HeadInjury, INJURY_BIN_S};
use crate::models::crash::params::CrashParams;
use crate::num::real::{Lane, LaneCopy, LaneMask, Lanes, Real, with_lanes};
use crate::num::vec2::{V2, v2};
use dynamics::{
    CrashState, FLOOR_PART_CODES, N_OBSTACLE_PARTS, StepReport, TrackedReport, Trig, step_at,
};
use geometry::{
    ENERGY_GAIN_FLOOR_J, ENERGY_GAIN_FRACTION, Gather, HEAD, KNEE_EXTENSION_STOP_SHORT_RAD,
    KNEE_FLEXION_LIMIT_RAD, KNEE_HYPEREXTENSION_LIMIT_RAD, LUMBAR_EXTENSION_LIMIT_RAD,
    LUMBAR_FLEXION_LIMIT_RAD, NECK_EXTENSION_LIMIT_RAD, NECK_FLEXION_LIMIT_RAD, PELVIS,
    REST_HOLD_S, REST_RATE_RAD_PER_S, REST_SPEED_MPS, SHANK, Setup, TIP_LIFT_M, TORSO,
};
use outcome::{
    STATUS_ENERGY_GAIN, STATUS_JOINT_LIMIT, STATUS_NONFINITE, STATUS_OK, STATUS_PENETRATED,
    STATUS_UNSTABLE,
};
use pulse::G;

/// The `contact_part` code of the feet, which do not count as striking the
/// floor (they reach it off the footplate).
pub const FOOT_CODE: u32 = 5;

/// Study-wide tabulated inputs shared by every scenario: a CSV crash pulse and
/// a CSV obstacle force–deflection law. Empty when unused.
#[derive(Clone, Debug, Default)]
pub struct Tables<T> {
    /// Pulse sample times, s, strictly increasing from 0.
    pub pulse_time_s: Vec<T>,
    /// Floor deceleration at those times, g.
    pub pulse_decel_g: Vec<T>,
    /// Obstacle deflection, m, strictly increasing from 0.
    pub law_deflection_m: Vec<T>,
    /// Obstacle force at that deflection, N.
    pub law_force_n: Vec<T>,
}

impl Tables<f64> {
    pub fn cast<T: Real>(&self) -> Tables<T> {
        let c = |v: &Vec<f64>| v.iter().map(|&x| T::of(x)).collect();
        Tables {
            pulse_time_s: c(&self.pulse_time_s),
            pulse_decel_g: c(&self.pulse_decel_g),
            law_deflection_m: c(&self.law_deflection_m),
            law_force_n: c(&self.law_force_n),
        }
    }
}

/// A per-step callback: set-up, state after the step, and the step's report.
pub type Observer<'a, T> = dyn FnMut(&Setup<T>, &CrashState<T>, &StepReport<T>) + 'a;

/// Names of the trace columns, in order. Positions are displacements in the
/// vehicle frame from the initial (settled) position, angles are from the
/// initial posture, forces are magnitudes.
pub const TRACE_COLUMNS: &[&str] = &[
    "time_s",
    "pulse_g",
    "wheelchair_x_m",
    "wheelchair_z_m",
    "wheelchair_pitch_deg",
    "hip_x_m",
    "hip_z_m",
    "pelvis_slide_m",
    "pelvis_pitch_deg",
    "torso_pitch_deg",
    "head_pitch_deg",
    "shank_pitch_deg",
    "head_x_m",
    "head_z_m",
    "knee_x_m",
    "knee_z_m",
    "head_accel_g",
    "seat_normal_n",
    "seat_friction_n",
    "backrest_normal_n",
    "footrest_normal_n",
    "footrest_friction_n",
    "rear_wheel_normal_n",
    "castor_normal_n",
    "wheel_friction_n",
    "lap_belt_n",
    "shoulder_belt_n",
    "tiedown_n",
    "obstacle_force_n",
    "floor_body_force_n",
    "energy_j",
    "kinetic_energy_j",
    "pelvis_behind_backrest_m",
    "lumbar_angle_deg",
    "neck_angle_deg",
    "knee_flexion_deg",
    "beyond_joint_limit_deg",
    "chest_thigh_n",
];

/// World positions of the tracked points.
#[derive(Clone, Copy)]
struct Points<T> {
    head: V2<T>,
    knee: V2<T>,
    hip: V2<T>,
    chair: V2<T>,
    /// Hip along the seat, relative to the chair.
    hip_on_seat: T,
    rear_wheel_z: T,
    castor_z: T,
}

/// `trig` is the state's [`Trig`]: `v.rot(c, s)` with its (cos, sin) is
/// `v.rotated(angle)`. Always inlined, as are [`head_acceleration`] and
/// [`HeadInjury::push_bin`]: out of line they were compiled for the
/// baseline's SSE2, not the batch step's vector width.
#[inline(always)]
fn points<T: Lane>(s: &Setup<T>, st: &CrashState<T>, trig: &Trig<T>) -> Points<T> {
    let q = &st.occ_q;
    let [pelvis, torso, head_cs, _] = trig.occ;
    let (pc, ps) = trig.chair;
    let hip = v2(q[0], q[1]);
    let neck = s.neck.rot(torso.0, torso.1);
    let head = hip + neck + s.cg[HEAD].rot(head_cs.0, head_cs.1);
    let knee = hip + s.knee.rot(pelvis.0, pelvis.1);
    let chair = v2(st.chair_q[0], st.chair_q[1]);
    let seat_o = chair + s.seat.origin.rot(pc, ps);
    let seat_t = s.seat.tangent.rot(pc, ps);
    Points {
        head,
        knee,
        hip,
        chair,
        hip_on_seat: (hip - seat_o).dot(seat_t),
        rear_wheel_z: (chair + s.rear_wheel.rot(pc, ps)).z,
        castor_z: (chair + s.castor.rot(pc, ps)).z,
    }
}

/// How far the pelvis's back contact point lies behind the backrest
/// surface, m (> 0 inside the padding or beyond it; the trace's
/// `pelvis_behind_backrest_m`).
fn pelvis_behind_backrest<T: Lane>(s: &Setup<T>, st: &CrashState<T>, trig: &Trig<T>) -> T {
    let [pelvis, ..] = trig.occ;
    let (pc, ps) = trig.chair;
    let hip = v2(st.occ_q[0], st.occ_q[1]);
    let chair = v2(st.chair_q[0], st.chair_q[1]);
    let back_o = chair + s.back.origin.rot(pc, ps);
    let back_n = s.back.normal.rot(pc, ps);
    let pelvis_back = hip + s.pelvis_back.rot(pelvis.0, pelvis.1);
    -(pelvis_back - back_o).dot(back_n)
}

/// Head CG acceleration in the inertial frame, m/s² (gravity excluded).
#[inline(always)]
fn head_acceleration<T: Lane>(
    s: &Setup<T>,
    st: &CrashState<T>,
    trig: &Trig<T>,
    rep: &TrackedReport<T>,
) -> V2<T> {
    let v = &st.occ_v;
    let a = &rep.occ_acc;
    let [_, torso, head_cs, _] = trig.occ;
    let neck = s.neck.rot(torso.0, torso.1);
    let head = s.cg[HEAD].rot(head_cs.0, head_cs.1);
    let rel = v2(a[0], a[1]) + neck.perp() * a[3] + head.perp() * a[4]
        - neck * (v[3] * v[3])
        - head * (v[4] * v[4]);
    // The vehicle frame decelerates: a_inertial = a_rel − facing·a_T x̂.
    rel - v2(s.facing * rep.pulse_mps2, T::zero())
}

/// Running maxima and first-contact bookkeeping over t ≥ 0.
#[derive(Clone, Copy)]
struct Tracker<T: Lane> {
    origin: Points<T>,
    torso0: T,
    pitch0: T,
    out: CrashOutcome<T>,
    pitch_extreme: T,
    /// Largest excess of a joint angle over its anatomical limit, rad
    /// (negative within every limit).
    joint_overrun: T,
    /// How far past the depth its contact holds a body part went, m
    /// ([`StepReport::overrun_m`]): above 0,
    /// the status is `penetrated`.
    overrun_m: T,
    /// The energy audit ([`ENERGY_GAIN_FRACTION`]): the kinetic energy at
    /// the onset, J; the work of the body load (gravity and pulse) since, J,
    /// and the sum of its positive steps, J; the largest excess of the
    /// kinetic energy's gain over that work and its allowance, J.
    kinetic0_j: T,
    load_work_j: T,
    load_work_in_j: T,
    energy_excess_j: T,
    /// Lanes whose audit waits for its onset values (the first update's
    /// report).
    audit_pending: T::Mask,
    /// When the pulse is over, s from the onset.
    pulse_end_s: T,
    /// Consecutive steps at rest after the pulse (a whole number).
    rest_steps: T,
    /// Steps at rest that end the run ([`REST_HOLD_S`]).
    hold_steps: f64,
    injury: HeadInjury<T>,
    bin_sum: T,
    bin_count: u32,
    steps_per_bin: u32,
}

/// Steps per head-injury bin: lane 0's, as a batch's lanes share dt
/// (`Setup::batch_key`).
fn steps_per_bin<T: Lane>(s: &Setup<T>) -> u32 {
    let bin = <T::Scalar as Real>::of(INJURY_BIN_S) / s.dt.lane(0);
    (num_traits::Float::round(bin).f64() as u32).max(1)
}

impl<T: LaneCopy> LaneCopy for Points<T> {
    fn with_lane(self, l: usize, from: Self) -> Self {
        Points {
            head: self.head.with_lane(l, from.head),
            knee: self.knee.with_lane(l, from.knee),
            hip: self.hip.with_lane(l, from.hip),
            chair: self.chair.with_lane(l, from.chair),
            hip_on_seat: self.hip_on_seat.with_lane(l, from.hip_on_seat),
            rear_wheel_z: self.rear_wheel_z.with_lane(l, from.rear_wheel_z),
            castor_z: self.castor_z.with_lane(l, from.castor_z),
        }
    }
}

/// Lane `l` restarted from `from`, a tracker started now ([`Tracker::new`]):
/// the onset of the scenario that lane `l` took when its last one ended.
/// The step clock's fields (`bin_count`, the injury ring's position and
/// count) stay the batch's: the lane's scenario began on a bin boundary,
/// so its bins are those of a tracker of its own (see `run_lanes`). Every
/// lane restarted at once ([`with_lanes`]) takes `from`'s clock as well,
/// as a batch that starts now would.
impl<S: Real, const L: usize> LaneCopy for Tracker<Lanes<S, L>> {
    fn with_lane(self, l: usize, from: Self) -> Self {
        Tracker {
            origin: self.origin.with_lane(l, from.origin),
            torso0: self.torso0.with_lane(l, from.torso0),
            pitch0: self.pitch0.with_lane(l, from.pitch0),
            out: self.out.with_lane(l, from.out),
            pitch_extreme: self.pitch_extreme.with_lane(l, from.pitch_extreme),
            joint_overrun: self.joint_overrun.with_lane(l, from.joint_overrun),
            overrun_m: self.overrun_m.with_lane(l, from.overrun_m),
            kinetic0_j: self.kinetic0_j.with_lane(l, from.kinetic0_j),
            load_work_j: self.load_work_j.with_lane(l, from.load_work_j),
            load_work_in_j: self.load_work_in_j.with_lane(l, from.load_work_in_j),
            energy_excess_j: self.energy_excess_j.with_lane(l, from.energy_excess_j),
            audit_pending: self.audit_pending.with_lane(l, from.audit_pending),
            pulse_end_s: self.pulse_end_s.with_lane(l, from.pulse_end_s),
            rest_steps: self.rest_steps.with_lane(l, from.rest_steps),
            hold_steps: self.hold_steps,
            injury: self.injury.with_lane(l, from.injury),
            bin_sum: self.bin_sum.with_lane(l, from.bin_sum),
            bin_count: self.bin_count,
            steps_per_bin: self.steps_per_bin,
        }
    }
}

impl<T: Lane> Tracker<T> {
    fn new(s: &Setup<T>, st: &CrashState<T>, trig: &Trig<T>, tables: &Tables<T::Scalar>) -> Self {
        let steps_per_bin = steps_per_bin(s);
        let hold = <T::Scalar as Real>::of(REST_HOLD_S) / s.dt.lane(0);
        let pulse_end_s = s.pulse.end_s(tables);
        Tracker {
            origin: points(s, st, trig),
            torso0: st.occ_q[3],
            pitch0: st.chair_q[2],
            out: CrashOutcome {
                tip_threshold_g: s.tip_threshold_g,
                slide_threshold_g: s.slide_threshold_g,
                ..Default::default()
            },
            pitch_extreme: T::zero(),
            joint_overrun: T::of(-1.0),
            overrun_m: T::of(-1.0),
            kinetic0_j: T::zero(),
            load_work_j: T::zero(),
            load_work_in_j: T::zero(),
            energy_excess_j: T::of(-ENERGY_GAIN_FLOOR_J),
            audit_pending: T::Mask::splat(true),
            pulse_end_s,
            rest_steps: T::zero(),
            hold_steps: num_traits::Float::round(hold).f64().max(1.0),
            injury: HeadInjury::new(),
            bin_sum: T::zero(),
            bin_count: 0,
            steps_per_bin,
        }
    }

    /// One step's update. Written with masks, like the step, so a batch's
    /// lanes update together; a lane whose run has ended goes on being
    /// updated from its (discarded) state, its outcome already taken.
    #[inline(always)]
    fn update(&mut self, s: &Setup<T>, st: &CrashState<T>, trig: &Trig<T>, rep: &TrackedReport<T>) {
        let (z, one) = (T::zero(), T::one());
        let p = points(s, st, trig);
        let o = &self.origin;
        let out = &mut self.out;
        let fwd = |now: V2<T>, then: V2<T>| s.facing * (now.x - then.x);
        out.head_excursion_m = out.head_excursion_m.max(fwd(p.head, o.head));
        out.knee_excursion_m = out.knee_excursion_m.max(fwd(p.knee, o.knee));
        out.pelvis_excursion_m = out.pelvis_excursion_m.max(fwd(p.hip, o.hip));
        out.wheelchair_travel_m = out.wheelchair_travel_m.max(fwd(p.chair, o.chair));
        out.pelvis_slide_m = out.pelvis_slide_m.max(p.hip_on_seat - o.hip_on_seat);
        let deg = T::of(180.0 / std::f64::consts::PI);
        out.torso_flexion_max_deg = out
            .torso_flexion_max_deg
            .max((st.occ_q[3] - self.torso0) * deg);
        let pitch = st.chair_q[2] - self.pitch0;
        self.pitch_extreme = T::select(
            pitch.abs().gt(self.pitch_extreme.abs()),
            pitch,
            self.pitch_extreme,
        );
        // Pitch extremes in rad until `outcome` (in degrees there).
        out.wheelchair_pitch_forward_max_deg = out.wheelchair_pitch_forward_max_deg.max(pitch);
        out.wheelchair_pitch_rearward_max_deg = out.wheelchair_pitch_rearward_max_deg.max(-pitch);
        // A wheel lifted; `outcome` tells a wheelie from a tip-over.
        let lift = (p.rear_wheel_z - o.rear_wheel_z).max(p.castor_z - o.castor_z);
        out.wheelie = T::select(lift.gt(T::of(TIP_LIFT_M)), one, out.wheelie);
        self.joint_overrun = self.joint_overrun.max(joint_overrun(s, st));
        self.overrun_m = self.overrun_m.max(rep.overrun_m);
        // The energy audit. The report is the step's start state's, so the
        // first one is the onset's.
        self.kinetic0_j = T::select(self.audit_pending, rep.kinetic_j, self.kinetic0_j);
        self.audit_pending = T::Mask::splat(false);
        let gain = rep.kinetic_j - self.kinetic0_j - self.load_work_j;
        let allowed = T::of(ENERGY_GAIN_FRACTION) * self.load_work_in_j;
        self.energy_excess_j = self.energy_excess_j.max(gain - allowed);
        let load = s.gravity + v2(s.facing * rep.pulse_mps2, z);
        let work = load.dot(rep.momentum) * s.dt;
        self.load_work_j = self.load_work_j + work;
        self.load_work_in_j = self.load_work_in_j + work.max(z);
        // Off the seat: the hip joint past the seat's front edge. (The
        // ischial point, used before, swings 0.1 m along the seat when the
        // pelvis rotates 90°, and so counted occupants still seated.)
        out.ejected = T::select(p.hip_on_seat.gt(s.seat.length), one, out.ejected);

        // Secondary collision: the obstacle's parts (zero forces without
        // one), then the floor's (the feet left out: they reach the floor
        // off the footplate without striking it).
        let mut total = z;
        let (mut first_force, mut first_code, mut first_speed) = (
            rep.obstacle_n[0],
            rep.obstacle_part[0],
            rep.obstacle_speed[0],
        );
        let mut consider = |force: T, code: T, speed: T| {
            total = total + force;
            // The first part of largest force (strict `>`).
            let larger = force.gt(first_force);
            first_force = T::select(larger, force, first_force);
            first_code = T::select(larger, code, first_code);
            first_speed = T::select(larger, speed, first_speed);
        };
        for i in 0..N_OBSTACLE_PARTS {
            consider(
                rep.obstacle_n[i],
                rep.obstacle_part[i],
                rep.obstacle_speed[i],
            );
        }
        for (i, &code) in FLOOR_PART_CODES.iter().enumerate() {
            if code != FOOT_CODE {
                consider(rep.floor_n[i], T::of(code as f64), rep.floor_speed[i]);
            }
        }
        let new_contact = total.gt(z) & out.contact.lt(T::of(0.5));
        if new_contact.any() {
            out.contact = T::select(new_contact, one, out.contact);
            out.contact_part = T::select(new_contact, first_code, out.contact_part);
            out.contact_time_s = T::select(new_contact, st.time_s, out.contact_time_s);
            out.impact_speed_mps = T::select(new_contact, first_speed.max(z), out.impact_speed_mps);
        }
        out.contact_force_peak_n = out.contact_force_peak_n.max(total);

        // At rest relative to the vehicle, after the pulse.
        let (speed, rate) = (T::of(REST_SPEED_MPS), T::of(REST_RATE_RAD_PER_S));
        let v = &st.occ_v;
        let cv = &st.chair_v;
        let mut still = st.time_s.gt(self.pulse_end_s)
            & v[0].abs().lt(speed)
            & v[1].abs().lt(speed)
            & cv[0].abs().lt(speed)
            & cv[1].abs().lt(speed)
            & cv[2].abs().lt(rate);
        for w in &v[2..6] {
            still = still & w.abs().lt(rate);
        }
        self.rest_steps = T::select(still, self.rest_steps + one, z);

        let a = head_acceleration(s, st, trig, rep).norm() / T::of(G);
        self.bin_sum = self.bin_sum + a;
        self.bin_count += 1;
        if self.bin_count == self.steps_per_bin {
            self.injury
                .push_bin(self.bin_sum / T::of(self.steps_per_bin as f64));
            self.bin_sum = T::zero();
            self.bin_count = 0;
        }
    }

    /// Lane `l`'s outcome, the run having ended with `status` in the state
    /// `st`; outputs of events that did not happen are NaN.
    fn outcome(
        &self,
        s: &Setup<T>,
        st: &CrashState<T>,
        l: usize,
        status: u32,
    ) -> CrashOutcome<T::Scalar> {
        let deg = <T::Scalar as Real>::of(180.0 / std::f64::consts::PI);
        let o = &self.out;
        let lane = |v: T| v.lane(l);
        // Past its static tip angle at the end: gravity holds it over.
        let pitch = lane(st.chair_q[2] - self.pitch0);
        let tipped_over = pitch > lane(s.tip_angle_forward) || -pitch > lane(s.tip_angle_rearward);
        let lifted = lane(o.wheelie) > <T::Scalar as Real>::of(0.5);
        let status = if status != STATUS_OK {
            status
        } else if lane(self.energy_excess_j) > <T::Scalar as Real>::of(ENERGY_GAIN_FLOOR_J) {
            STATUS_ENERGY_GAIN
        } else if lane(self.joint_overrun) > <T::Scalar as Real>::of(0.0) {
            STATUS_JOINT_LIMIT
        } else if lane(self.overrun_m) > <T::Scalar as Real>::of(0.0) {
            STATUS_PENETRATED
        } else {
            status
        };
        let flag = |b: bool| <T::Scalar as Real>::of(b as u8 as f64);
        let truncated = !self.rested(l);
        let mut outcome = CrashOutcome {
            head_excursion_m: lane(o.head_excursion_m),
            knee_excursion_m: lane(o.knee_excursion_m),
            pelvis_excursion_m: lane(o.pelvis_excursion_m),
            pelvis_slide_m: lane(o.pelvis_slide_m),
            torso_flexion_max_deg: lane(o.torso_flexion_max_deg),
            wheelchair_travel_m: lane(o.wheelchair_travel_m),
            wheelchair_pitch_max_deg: lane(self.pitch_extreme) * deg,
            wheelchair_pitch_forward_max_deg: lane(o.wheelchair_pitch_forward_max_deg) * deg,
            wheelchair_pitch_rearward_max_deg: lane(o.wheelchair_pitch_rearward_max_deg) * deg,
            tipped_over: flag(tipped_over),
            wheelie: flag(lifted && !tipped_over),
            ejected: lane(o.ejected),
            contact: lane(o.contact),
            contact_part: lane(o.contact_part),
            contact_time_s: lane(o.contact_time_s),
            impact_speed_mps: lane(o.impact_speed_mps),
            contact_force_peak_n: lane(o.contact_force_peak_n),
            head_peak_g: lane(self.injury.clip3ms_g()),
            hic15: lane(self.injury.hic15()),
            hic36: lane(self.injury.hic36()),
            tip_threshold_g: lane(o.tip_threshold_g),
            slide_threshold_g: lane(o.slide_threshold_g),
            tip_angle_forward_deg: lane(s.tip_angle_forward) * deg,
            tip_angle_rearward_deg: lane(s.tip_angle_rearward) * deg,
            end_time_s: lane(st.time_s),
            truncated: flag(truncated),
            status: <T::Scalar as Real>::of(status as f64),
        };
        outcome.mark_undefined();
        outcome
    }

    /// Whether lane `l` has been at rest long enough to end its run.
    fn rested(&self, l: usize) -> bool {
        self.rest_steps.lane(l).f64() >= self.hold_steps
    }

    fn finish(self, s: &Setup<T>, st: &CrashState<T>, status: u32) -> CrashOutcome<T::Scalar> {
        self.outcome(s, st, 0, status)
    }
}

/// How far the joints are past their anatomical limits, rad: the largest
/// excess of the lumbar (torso on pelvis), neck (head on torso) and knee
/// (flexion from straight) angles over their flexion or extension limit
/// ([`geometry::LUMBAR_FLEXION_LIMIT_RAD`] and the rest; negative while
/// every joint is within them).
#[inline(always)]
fn joint_overrun<T: Lane>(s: &Setup<T>, st: &CrashState<T>) -> T {
    let beyond = |theta: T, flex: f64, ext: f64| (theta - T::of(flex)).max(T::of(ext) - theta);
    let [lumbar, neck, knee] = joint_angles(s, st);
    let lumbar = beyond(lumbar, LUMBAR_FLEXION_LIMIT_RAD, LUMBAR_EXTENSION_LIMIT_RAD);
    let neck = beyond(neck, NECK_FLEXION_LIMIT_RAD, NECK_EXTENSION_LIMIT_RAD);
    let knee = beyond(knee, KNEE_FLEXION_LIMIT_RAD, KNEE_HYPEREXTENSION_LIMIT_RAD);
    lumbar.max(neck).max(knee)
}

/// The lumbar and neck relative angles and the knee's flexion from
/// straight, rad (flexion positive).
#[inline(always)]
fn joint_angles<T: Lane>(s: &Setup<T>, st: &CrashState<T>) -> [T; 3] {
    let q = &st.occ_q;
    let straight = s.knee_ext_stop - T::of(KNEE_EXTENSION_STOP_SHORT_RAD);
    [q[3] - q[2], q[4] - q[3], q[5] - q[2] - straight]
}

/// Health check of the state: finite, and within physical bounds.
fn state_status<T: Real>(st: &CrashState<T>) -> u32 {
    let mut finite = true;
    let mut bounded = true;
    for i in 0..6 {
        finite &= st.occ_q[i].is_finite() && st.occ_v[i].is_finite();
        bounded &= st.occ_v[i].abs() < T::of(200.0);
    }
    for i in 0..3 {
        finite &= st.chair_q[i].is_finite() && st.chair_v[i].is_finite();
        bounded &= st.chair_v[i].abs() < T::of(200.0);
    }
    bounded &= st.occ_q[0].abs() < T::of(50.0) && st.occ_q[1].abs() < T::of(50.0);
    if !finite {
        STATUS_NONFINITE
    } else if !bounded {
        STATUS_UNSTABLE
    } else {
        STATUS_OK
    }
}

/// Runs one scenario to completion.
pub fn simulate<T: Real>(params: &CrashParams<T>, tables: &Tables<T>) -> CrashOutcome<T> {
    run(params, tables, 0, &mut |_, _, _| {})
}

/// Runs one scenario and records a trace row (see [`TRACE_COLUMNS`]) every
/// `every_steps` steps from the pulse onset.
pub fn simulate_traced<T: Real>(
    params: &CrashParams<T>,
    tables: &Tables<T>,
    every_steps: usize,
) -> (CrashOutcome<T>, Vec<Vec<f64>>) {
    let every = scene::RecordEvery {
        trace_steps: every_steps.max(1),
        frame_steps: 0,
    };
    let recording = scene::simulate_recorded(params, tables, every);
    (recording.outcome, recording.trace)
}

/// One trace row ([`TRACE_COLUMNS`]) of the state after a step, measured
/// from `origin`.
/// `trig` is the state's [`Trig`], `head_g` its resultant head
/// acceleration (g).
fn trace_row<T: Real>(
    s: &Setup<T>,
    st: &CrashState<T>,
    trig: &Trig<T>,
    rep: &StepReport<T>,
    head_g: f64,
    tables: &Tables<T>,
    origin: &scene::TraceOrigin<T>,
) -> Vec<f64> {
    let (o, angle0) = (&origin.points, &origin.angles);
    let p = points(s, st, trig);
    let deg = 180.0 / std::f64::consts::PI;
    let dx = |a: V2<T>, b: V2<T>| (s.facing * (a.x - b.x)).f64();
    let dz = |a: V2<T>, b: V2<T>| (a.z - b.z).f64();
    let q = &st.occ_q;
    let joints = joint_angles(s, st);
    vec![
        st.time_s.f64(),
        rep.pulse_mps2.f64() / G,
        dx(p.chair, o.chair),
        dz(p.chair, o.chair),
        (st.chair_q[2] - angle0[3]).f64() * deg,
        dx(p.hip, o.hip),
        dz(p.hip, o.hip),
        (p.hip_on_seat - o.hip_on_seat).f64(),
        (q[PELVIS + 2] - angle0[0]).f64() * deg,
        (q[TORSO + 2] - angle0[1]).f64() * deg,
        (q[HEAD + 2] - angle0[2]).f64() * deg,
        q[SHANK + 2].f64() * deg,
        dx(p.head, o.head),
        dz(p.head, o.head),
        dx(p.knee, o.knee),
        dz(p.knee, o.knee),
        head_g,
        rep.seat_normal_n.f64(),
        rep.seat_friction_n.f64().abs(),
        rep.back_normal_n.f64(),
        rep.foot_normal_n.f64(),
        rep.foot_friction_n.f64().abs(),
        rep.rear_wheel_n.f64(),
        rep.castor_n.f64(),
        rep.wheel_friction_n.f64().abs(),
        rep.lap_belt_n.f64(),
        rep.shoulder_belt_n.f64(),
        rep.tiedown_n.f64(),
        rep.obstacle_n.iter().map(|v| v.f64()).sum(),
        rep.floor_n.iter().map(|v| v.f64()).sum(),
        dynamics::mechanical_energy(s, st, tables).f64(),
        rep.kinetic_j.f64(),
        pelvis_behind_backrest(s, st, trig).f64(),
        joints[0].f64() * deg,
        joints[1].f64() * deg,
        joints[2].f64() * deg,
        joint_overrun(s, st).f64() * deg,
        rep.chest_thigh_n.f64(),
    ]
}

/// The scenario loop: settle, then integrate from the pulse onset, updating
/// the outcome each step; `observe` is called every `every` steps (0: never)
/// after the onset.
fn run<T: Real>(
    params: &CrashParams<T>,
    tables: &Tables<T>,
    every: usize,
    observe: &mut Observer<T>,
) -> CrashOutcome<T> {
    run_setup(&setup_of(params, tables), tables, every, observe)
}

/// A scenario's set-up, with the obstacle law the tables give.
fn setup_of<T: Real>(params: &CrashParams<T>, tables: &Tables<T>) -> Setup<T> {
    let mut setup = Setup::new(params);
    setup.obstacle_tabulated = tables.law_deflection_m.len() >= 2;
    setup
}

/// [`simulate`] from an already derived (and possibly modified) set-up: the
/// entry point of the physics tests, which pin coordinates or remove
/// contacts to isolate one mechanism.
pub fn run_setup<T: Real>(
    s: &Setup<T>,
    tables: &Tables<T>,
    every: usize,
    observe: &mut Observer<T>,
) -> CrashOutcome<T> {
    let mut st = CrashState::initial(s);
    // (cos, sin) of the state's angles, for the next step and the tracker.
    let mut trig = Trig::of(&st);
    for _ in 0..s.settle_steps {
        step_at(s, &mut st, tables, &trig);
        trig = Trig::of(&st);
    }
    let mut tracker = Tracker::new(s, &st, &trig, tables);
    let mut status = state_status(&st);
    for i in 0..s.sim_steps {
        if status != STATUS_OK {
            break;
        }
        let rep = step_at(s, &mut st, tables, &trig);
        trig = Trig::of(&st);
        tracker.update(s, &st, &trig, &TrackedReport::of(&rep));
        if every > 0 && (i as usize).is_multiple_of(every) {
            observe(s, &st, &rep);
        }
        if i % 64 == 63 {
            status = state_status(&st);
        }
        if tracker.rested(0) {
            break;
        }
    }
    status = status.max(state_status(&st));
    tracker.finish(s, &st, status)
}

/// Scenarios per batch of the CPU engine's batch step ([`simulate_batch`]):
/// eight f64 lanes fill an AVX-512 register (two AVX2 ones).
pub const BATCH_LANES: usize = 8;

/// Runs each scenario to completion, as [`simulate`] does, [`BATCH_LANES`]
/// side by side; returned in `params` order.
///
/// Each outcome is [`simulate`]'s bit for bit: the batch step is the same
/// code with each operation applied to every lane (see [`crate::num::real::Lane`]),
/// and each lane keeps its own outcome tracker, its own step count and its
/// own health check. Scenarios run side by side with others of the same
/// [`Setup::batch_key`] (in practice the whole call, unless the pulse shape,
/// occupant model or settling time is varied), longest first; a lane whose
/// run ends takes the next scenario of its key, and lanes left without one
/// repeat a scenario and discard it.
pub fn simulate_batch<S: BatchReal>(
    params: &[CrashParams<S>],
    tables: &Tables<S>,
) -> Vec<CrashOutcome<S>> {
    S::simulate_batch(params, tables)
}

/// A float type the crash model's batch step ([`simulate_batch`]) runs in.
/// f32 and f64 run the lane-batched step, compiled here once for each (a
/// generic call in another crate would compile the step again); another
/// [`Real`] that implements this trait without overriding the method runs
/// one scenario at a time.
pub trait BatchReal: Real {
    /// [`simulate_batch`] in this type.
    fn simulate_batch(
        params: &[CrashParams<Self>],
        tables: &Tables<Self>,
    ) -> Vec<CrashOutcome<Self>> {
        params.iter().map(|p| simulate(p, tables)).collect()
    }
}

impl BatchReal for f32 {
    fn simulate_batch(
        params: &[CrashParams<Self>],
        tables: &Tables<Self>,
    ) -> Vec<CrashOutcome<Self>> {
        simulate_lanes(params, tables)
    }
}

impl BatchReal for f64 {
    fn simulate_batch(
        params: &[CrashParams<Self>],
        tables: &Tables<Self>,
    ) -> Vec<CrashOutcome<Self>> {
        simulate_lanes(params, tables)
    }
}

/// [`simulate_batch`]'s body, for [`BatchReal::simulate_batch`] to
/// instantiate.
fn simulate_lanes<S: Real>(params: &[CrashParams<S>], tables: &Tables<S>) -> Vec<CrashOutcome<S>> {
    let setups: Vec<Setup<S>> = params
        .iter()
        .map(|p| {
            let mut s = Setup::new(p);
            s.obstacle_tabulated = tables.law_deflection_m.len() >= 2;
            s
        })
        .collect();
    let mut order: Vec<usize> = (0..setups.len()).collect();
    order.sort_by_key(|&i| {
        (
            setups[i].batch_key(),
            std::cmp::Reverse(setups[i].sim_steps),
        )
    });
    let mut out = vec![CrashOutcome::default(); setups.len()];
    let mut outcomes = Vec::new();
    for group in order.chunk_by(|&a, &b| setups[a].batch_key() == setups[b].batch_key()) {
        let group_setups: Vec<&Setup<S>> = group.iter().map(|&i| &setups[i]).collect();
        outcomes.clear();
        outcomes.resize(group.len(), CrashOutcome::default());
        run_lanes_dispatch::<S, BATCH_LANES>(&group_setups, tables, &mut outcomes);
        for (&i, o) in group.iter().zip(&outcomes) {
            out[i] = *o;
        }
    }
    out
}

/// [`run_lanes`] compiled for the widest vector instructions the CPU has
/// (chosen at run time: the engine's build targets baseline x86-64).
fn run_lanes_dispatch<S: Real, const L: usize>(
    setups: &[&Setup<S>],
    tables: &Tables<S>,
    out: &mut [CrashOutcome<S>],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
            && std::arch::is_x86_feature_detected!("avx512vl")
        {
            // SAFETY: the features were just detected.
            return unsafe { run_lanes_avx512::<S, L>(setups, tables, out) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: as above.
            return unsafe { run_lanes_avx2::<S, L>(setups, tables, out) };
        }
    }
    // No vector unit worth a third compiled copy of the step: one
    // scenario at a time.
    for (s, o) in setups.iter().zip(out) {
        *o = run_setup(s, tables, 0, &mut |_, _, _| {});
    }
    0
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx2")]
unsafe fn run_lanes_avx512<S: Real, const L: usize>(
    setups: &[&Setup<S>],
    tables: &Tables<S>,
    out: &mut [CrashOutcome<S>],
) -> usize {
    run_lanes::<S, L>(setups, tables, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_lanes_avx2<S: Real, const L: usize>(
    setups: &[&Setup<S>],
    tables: &Tables<S>,
    out: &mut [CrashOutcome<S>],
) -> usize {
    run_lanes::<S, L>(setups, tables, out)
}

/// Where a lane of [`run_lanes`] is in its scenario's run.
#[derive(Clone, Copy, PartialEq)]
enum LanePhase {
    /// Settling, or waiting for its onset.
    Settling,
    /// Tracked, from the pulse onset on.
    Tracked,
    /// Its run ended (or it never had one): free for the next scenario.
    Free,
}

/// [`run_setup`] for scenarios of one [`Setup::batch_key`], `L` at a time
/// side by side; `out[j]` is scenario `setups[j]`'s outcome. Returns the
/// steps the batch took (each of them `L` lane-steps).
///
/// A lane whose run ends takes the next scenario, so the lanes stay full
/// until the last `L` runs: a batch that waited for its longest run left
/// a sixth of its lane-steps idle on the reference study
/// (docs/performance.md). A new scenario starts on a head-injury bin
/// boundary of the batch's clock (at most a bin's steps less one after its
/// lane frees): the tracker's bin count and the injury ring's position are
/// the batch's, so a scenario started there bins its head acceleration
/// exactly as a run of its own.
#[inline(always)]
fn run_lanes<S: Real, const L: usize>(
    setups: &[&Setup<S>],
    tables: &Tables<S>,
    out: &mut [CrashOutcome<S>],
) -> usize {
    let n = setups.len();
    if n == 0 {
        return 0;
    }
    // Lanes beyond the scenarios repeat the last one (and are discarded).
    let mut running: [&Setup<S>; L] = std::array::from_fn(|l| setups[l.min(n - 1)]);
    let mut scenario: [usize; L] = std::array::from_fn(|l| l);
    let mut phase: [LanePhase; L] = std::array::from_fn(|l| {
        if l < n {
            LanePhase::Settling
        } else {
            LanePhase::Free
        }
    });
    let mut next = L.min(n);
    let mut wide: Setup<Lanes<S, L>> = Gather::gather(running);
    let mut st = CrashState::initial(&wide);
    let mut trig = Trig::of(&st);
    let settle = wide.settle_steps as usize;
    let bin_steps = steps_per_bin(&wide) as usize;
    // Steps done when each lane's scenario began.
    let mut began = [0usize; L];
    let mut status = [STATUS_OK; L];
    let mut tracker: Option<Tracker<Lanes<S, L>>> = None;
    let mut i = 0;
    loop {
        // Free lanes take the next scenarios, on a bin boundary (the first
        // scenarios began at step 0, and the trackers' bins count from
        // their onset, `settle` steps on).
        if next < n && i % bin_steps == 0 && phase.contains(&LanePhase::Free) {
            let mut restarted = [false; L];
            for l in 0..L {
                if phase[l] == LanePhase::Free && next < n {
                    running[l] = setups[next];
                    scenario[l] = next;
                    phase[l] = LanePhase::Settling;
                    began[l] = i;
                    restarted[l] = true;
                    next += 1;
                }
            }
            wide = Gather::gather(running);
            let initial = CrashState::initial(&wide);
            st = with_lanes(st, &restarted, initial);
            trig = Trig::of(&st);
        }
        // Onsets due now: `run_setup`'s tracker and health check, after
        // the lane's last settling step.
        let due: [bool; L] =
            std::array::from_fn(|l| phase[l] == LanePhase::Settling && i - began[l] == settle);
        if due.contains(&true) {
            let started = Tracker::new(&wide, &st, &trig, tables);
            let tracker = match tracker.as_mut() {
                None => tracker.insert(started),
                Some(t) => {
                    *t = with_lanes(*t, &due, started);
                    t
                }
            };
            for l in 0..L {
                if !due[l] {
                    continue;
                }
                let sl = st.lane(l);
                status[l] = state_status(&sl);
                if status[l] != STATUS_OK || running[l].sim_steps == 0 {
                    // `run_setup`'s loop body never runs for this lane.
                    out[scenario[l]] =
                        tracker.outcome(&wide, &st, l, status[l].max(state_status(&sl)));
                    phase[l] = LanePhase::Free;
                } else {
                    phase[l] = LanePhase::Tracked;
                }
            }
            // A lane that ended at its onset is refilled before the step, if
            // this is a bin boundary (no lane is due twice: it is tracked
            // or free now).
            continue;
        }
        if next >= n && phase.iter().all(|&p| p == LanePhase::Free) {
            return i;
        }
        let rep = TrackedReport::of(&step_at(&wide, &mut st, tables, &trig));
        trig = Trig::of(&st);
        i += 1;
        let Some(tracker) = tracker.as_mut() else {
            continue;
        };
        tracker.update(&wide, &st, &trig, &rep);
        for l in 0..L {
            if phase[l] != LanePhase::Tracked {
                continue;
            }
            let k = i - began[l] - settle - 1;
            let check = k % 64 == 63;
            if check {
                status[l] = state_status(&st.lane(l));
            }
            // Where `run_setup` leaves its loop: the last step, at rest,
            // or the next step's health check failing.
            if k + 1 == running[l].sim_steps as usize || status[l] != STATUS_OK || tracker.rested(l)
            {
                let now = if check {
                    status[l]
                } else {
                    status[l].max(state_status(&st.lane(l)))
                };
                out[scenario[l]] = tracker.outcome(&wide, &st, l, now);
                phase[l] = LanePhase::Free;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scenarios of one batch key whose runs end at many different steps.
    fn spread_setups() -> Vec<Setup<f64>> {
        // Longest first, as `simulate_lanes` orders them.
        (0..45)
            .rev()
            .map(|j| {
                let mut p = CrashParams::defaults();
                assert!(p.set("sim_duration_ms", 20.0 + 9.0 * j as f64));
                assert!(p.set("pulse_peak_g", 4.0 + (j % 7) as f64 * 2.0));
                assert!(p.set("mu_seat", 0.2 + 0.04 * (j % 5) as f64));
                Setup::new(&p)
            })
            .collect()
    }

    #[test]
    fn a_free_lane_takes_the_next_scenario_and_keeps_its_outcome_exact() {
        let tables = Tables::default();
        let setups = spread_setups();
        let refs: Vec<&Setup<f64>> = setups.iter().collect();
        let mut out = vec![CrashOutcome::default(); refs.len()];
        let batch_steps = run_lanes::<f64, 8>(&refs, &tables, &mut out);
        let mut steps = Vec::new();
        for (j, s) in setups.iter().enumerate() {
            let mut tracked = 0;
            let one = run_setup(s, &tables, 1, &mut |_, _, _| tracked += 1);
            steps.push(s.settle_steps as usize + tracked);
            for (k, (x, y)) in one.values().iter().zip(out[j].values()).enumerate() {
                assert!(
                    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                    "scenario {j}, {}: alone {x:e}, in a refilled lane {y:e}",
                    CRASH_OUTPUTS[k].name
                );
            }
        }
        // Batches of eight that each wait for their longest run (the
        // engine before lanes were refilled), against the refilled lanes.
        let waited: usize = steps.chunks(8).map(|c| c.iter().max().unwrap()).sum();
        let useful: usize = steps.iter().sum();
        assert!(
            batch_steps < waited,
            "refilled {batch_steps} steps, batches {waited}"
        );
        let efficiency = useful as f64 / (8 * batch_steps) as f64;
        assert!(
            efficiency > 0.85,
            "lane-steps used {efficiency:.3} ({useful} of 8 × {batch_steps})"
        );
    }
}
