//! Where the occupant goes: one scenario's wheelchair, occupant, belts and
//! obstacle as named points in the vehicle's x-z plane over time, and the
//! moments that matter (first contact, a wheel lifting, the chair passing its
//! tip angle, the head's acceleration peak, the pulse's end). What
//! `chairsim simulate --animate` draws and the trace plot marks.
//!
//! Frame: x toward travel from the initial front-castor contact (the model's
//! x times `facing`, so a rearward-facing occupant looks toward −x), z up
//! the floor normal, both in m. The model's wheels are contact points with
//! no radius; [`REAR_WHEEL_DRAWN_RADIUS_M`] and [`CASTOR_DRAWN_RADIUS_M`]
//! only draw them.

use super::dynamics::{CrashState, FLOOR_PART_CODES, StepReport, TrackedReport, Trig};
use super::geometry::{ANKLE_HEIGHT, FOOT_LENGTH, HEAD, PELVIS, SHANK, Setup, TIP_LIFT_M, TORSO};
use super::outcome::CONTACT_PARTS;
use super::params::{CrashParams, OBSTACLE_BULKHEAD, OBSTACLE_SEATBACK, OBSTACLE_TABLE};
use super::pulse::G;
use super::{CrashOutcome, FOOT_CODE, Tables, head_acceleration, points, run, trace_row};
use crate::num::real::Real;
use crate::num::vec2::{V2, v2};

/// A 24-inch rear wheel, as drawn (m).
pub const REAR_WHEEL_DRAWN_RADIUS_M: f64 = 0.30;
/// A 6-inch castor, as drawn (m).
pub const CASTOR_DRAWN_RADIUS_M: f64 = 0.075;

/// The named points of every frame, in [`SceneFrame::points`] order.
pub const SCENE_POINTS: &[&str] = &[
    "castor",
    "rear_wheel",
    "castor_axle",
    "rear_axle",
    "seat_rear",
    "seat_front",
    "back_top",
    "plate_rear",
    "plate_front",
    "tiedown_rear",
    "tiedown_front",
    "hip",
    "knee",
    "ankle",
    "heel",
    "toe",
    "neck",
    "head",
    "lap_belt",
    "shoulder_belt",
];

/// The position of `name` in [`SCENE_POINTS`].
pub fn point_index(name: &str) -> usize {
    SCENE_POINTS
        .iter()
        .position(|p| *p == name)
        .expect("a scene point")
}

/// What a rod is part of (its style in the drawing).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    Chair,
    Occupant,
}

/// The figure's rods: from point, to point, part, drawn width (m; the
/// segment's depth, roughly: thigh 15 cm, torso 24 cm).
pub const SCENE_RODS: &[(&str, &str, Part, f64)] = &[
    ("seat_rear", "rear_axle", Part::Chair, 0.025),
    ("seat_front", "castor_axle", Part::Chair, 0.025),
    ("seat_front", "plate_rear", Part::Chair, 0.02),
    ("seat_rear", "seat_front", Part::Chair, 0.05),
    ("seat_rear", "back_top", Part::Chair, 0.05),
    ("plate_rear", "plate_front", Part::Chair, 0.025),
    ("hip", "neck", Part::Occupant, 0.24),
    ("neck", "head", Part::Occupant, 0.09),
    ("hip", "knee", Part::Occupant, 0.15),
    ("knee", "ankle", Part::Occupant, 0.10),
    ("heel", "toe", Part::Occupant, 0.06),
];

/// A belt or tie-down: vehicle-fixed anchor to a body point, with the
/// frame's tension in it.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneTether {
    /// "lap belt", "shoulder belt", "rear tie-down", "front tie-down".
    pub name: &'static str,
    pub anchor: [f64; 2],
    /// Index into [`SCENE_POINTS`].
    pub point: usize,
    /// Index into [`SceneFrame::tension_n`].
    pub tension: usize,
}

/// The obstacle ahead of the occupant, as drawn: a box in the vehicle frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneObstacle {
    /// "table", "bulkhead" or "seatback".
    pub kind: &'static str,
    pub x0_m: f64,
    pub x1_m: f64,
    pub z0_m: f64,
    pub z1_m: f64,
}

/// One recorded instant.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneFrame {
    /// From the pulse onset, s.
    pub time_s: f64,
    /// [x, z] of each of [`SCENE_POINTS`], m.
    pub points: Vec<[f64; 2]>,
    /// Floor deceleration, g.
    pub pulse_g: f64,
    /// Resultant head acceleration in the inertial frame, g (unfiltered).
    pub head_accel_g: f64,
    /// Total force between the occupant or chair and the obstacle, N.
    pub obstacle_force_n: f64,
    /// Lap belt, shoulder belt and tie-down tension, N.
    pub tension_n: [f64; 3],
}

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// The first secondary collision (the `contact_time_s` output).
    Contact,
    /// A wheel (rear wheels or castors) first lifted [`TIP_LIFT_M`].
    WheelLift,
    /// The chair first pitched past its static tip angle.
    PastTipAngle,
    /// The largest resultant head acceleration (unfiltered; `head_peak_g`
    /// is its 3 ms clip).
    HeadPeak,
    /// The crash pulse ended.
    PulseEnd,
}

impl EventKind {
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Contact => "contact",
            EventKind::WheelLift => "wheel_lift",
            EventKind::PastTipAngle => "past_tip_angle",
            EventKind::HeadPeak => "head_peak",
            EventKind::PulseEnd => "pulse_end",
        }
    }
}

/// A moment that matters, with words for it.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneEvent {
    pub kind: EventKind,
    /// From the pulse onset, s.
    pub time_s: f64,
    /// E.g. "first contact: knee on the table".
    pub label: String,
}

/// One scenario drawn over time.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Whether the occupant faces the direction of travel.
    pub facing_forward: bool,
    pub obstacle: Option<SceneObstacle>,
    /// Worn belts and fitted tie-downs.
    pub tethers: Vec<SceneTether>,
    /// Head radius, m (the model's head contact sphere).
    pub head_radius_m: f64,
    pub frames: Vec<SceneFrame>,
    /// In time order.
    pub events: Vec<SceneEvent>,
}

/// Everything one recorded run gives.
pub struct Recording<T> {
    pub outcome: CrashOutcome<T>,
    /// Trace rows ([`super::TRACE_COLUMNS`]), every `trace_every` steps.
    pub trace: Vec<Vec<f64>>,
    pub scene: Scene,
}

/// How often to record, in integration steps (0: not at all).
#[derive(Clone, Copy, Debug, Default)]
pub struct RecordEvery {
    pub trace_steps: usize,
    pub frame_steps: usize,
}

/// Runs one scenario as [`super::simulate`] does (the same outcome, bit for
/// bit: recording only reads the state), recording trace rows, scene
/// frames and the events. Events are found at every step, whatever the
/// recording intervals.
pub fn simulate_recorded<T: Real>(
    params: &CrashParams<T>,
    tables: &Tables<T>,
    every: RecordEvery,
) -> Recording<T> {
    let mut trace = Vec::new();
    let mut frames = Vec::new();
    let mut watch: Option<Watch<T>> = None;
    let mut step = 0usize;
    let outcome = run(params, tables, 1, &mut |s, st, rep| {
        let trig = Trig::of(st);
        // Resultant head acceleration, g: the events, the trace and the
        // frames all read it.
        let head_g = head_acceleration(s, st, &trig, &TrackedReport::of(rep))
            .norm()
            .f64()
            / G;
        let w = watch.get_or_insert_with(|| Watch::new(s, st, &trig));
        w.update(s, st, &trig, rep, head_g);
        if every.trace_steps > 0 && step.is_multiple_of(every.trace_steps) {
            trace.push(trace_row(
                s,
                st,
                &trig,
                rep,
                head_g,
                tables,
                &w.trace_origin,
            ));
        }
        if every.frame_steps > 0 && step.is_multiple_of(every.frame_steps) {
            frames.push(frame(s, st, &trig, rep, head_g));
        }
        step += 1;
    });
    let setup = super::setup_of(params, tables);
    let events = watch.map_or_else(Vec::new, |w| w.events(&setup, params, &outcome, tables));
    let scene = Scene {
        facing_forward: setup.facing.f64() > 0.0,
        obstacle: obstacle(&setup, params),
        tethers: tethers(&setup),
        head_radius_m: setup.radius_head.f64(),
        frames,
        events,
    };
    Recording {
        outcome,
        trace,
        scene,
    }
}

/// The origin a trace row's displacements and angles are measured from:
/// the first recorded state.
#[derive(Clone, Copy)]
pub(super) struct TraceOrigin<T> {
    pub points: super::Points<T>,
    /// Pelvis, torso and head angles, and the chair's pitch, rad.
    pub angles: [T; 4],
}

impl<T: Real> TraceOrigin<T> {
    pub fn of(s: &Setup<T>, st: &CrashState<T>, trig: &Trig<T>) -> Self {
        TraceOrigin {
            points: points(s, st, trig),
            angles: [st.occ_q[2], st.occ_q[3], st.occ_q[4], st.chair_q[2]],
        }
    }
}

/// Per-step watch for the events.
struct Watch<T> {
    trace_origin: TraceOrigin<T>,
    wheel_lift: Option<(f64, &'static str)>,
    past_tip: Option<(f64, &'static str)>,
    head_peak: (f64, f64),
    /// Whether the first contact was with the obstacle (else the floor).
    first_contact_obstacle: Option<bool>,
}

impl<T: Real> Watch<T> {
    fn new(s: &Setup<T>, st: &CrashState<T>, trig: &Trig<T>) -> Self {
        Watch {
            trace_origin: TraceOrigin::of(s, st, trig),
            wheel_lift: None,
            past_tip: None,
            head_peak: (f64::NAN, f64::NEG_INFINITY),
            first_contact_obstacle: None,
        }
    }

    fn update(
        &mut self,
        s: &Setup<T>,
        st: &CrashState<T>,
        trig: &Trig<T>,
        rep: &StepReport<T>,
        head_g: f64,
    ) {
        let t = st.time_s.f64();
        let o = &self.trace_origin;
        let p = points(s, st, trig);
        if self.wheel_lift.is_none() {
            let rear = (p.rear_wheel_z - o.points.rear_wheel_z).f64();
            let castor = (p.castor_z - o.points.castor_z).f64();
            if rear > TIP_LIFT_M {
                self.wheel_lift = Some((t, "rear wheels"));
            } else if castor > TIP_LIFT_M {
                self.wheel_lift = Some((t, "castors"));
            }
        }
        if self.past_tip.is_none() {
            let pitch = (st.chair_q[2] - o.angles[3]).f64();
            if pitch > s.tip_angle_forward.f64() {
                self.past_tip = Some((t, "forward, over the castors"));
            } else if -pitch > s.tip_angle_rearward.f64() {
                self.past_tip = Some((t, "rearward, over the rear wheels"));
            }
        }
        if head_g > self.head_peak.1 {
            self.head_peak = (t, head_g);
        }
        if self.first_contact_obstacle.is_none() {
            let obstacle: f64 = rep.obstacle_n.iter().map(|f| f.f64()).sum();
            let floor: f64 = FLOOR_PART_CODES
                .iter()
                .zip(&rep.floor_n)
                .filter(|(code, _)| **code != FOOT_CODE)
                .map(|(_, f)| f.f64())
                .sum();
            if obstacle + floor > 0.0 {
                self.first_contact_obstacle = Some(obstacle >= floor);
            }
        }
    }

    fn events(
        &self,
        s: &Setup<T>,
        params: &CrashParams<T>,
        outcome: &CrashOutcome<T>,
        tables: &Tables<T>,
    ) -> Vec<SceneEvent> {
        let mut events = Vec::new();
        let contact_s = outcome.contact_time_s.f64();
        if outcome.contact.f64() > 0.5 && contact_s.is_finite() {
            let part = CONTACT_PARTS
                .get(outcome.contact_part.f64().round() as usize)
                .copied()
                .unwrap_or("body");
            let with = match (self.first_contact_obstacle, obstacle_kind(params)) {
                (Some(true), Some(kind)) => format!("the {kind}"),
                _ => "the floor".to_string(),
            };
            events.push(SceneEvent {
                kind: EventKind::Contact,
                time_s: contact_s,
                label: format!("first contact: {part} on {with}"),
            });
        }
        if let Some((t, which)) = self.wheel_lift {
            events.push(SceneEvent {
                kind: EventKind::WheelLift,
                time_s: t,
                label: format!("{which} lift {:.0} mm", TIP_LIFT_M * 1e3),
            });
        }
        if let Some((t, way)) = self.past_tip {
            events.push(SceneEvent {
                kind: EventKind::PastTipAngle,
                time_s: t,
                label: format!("past the static tip angle, {way}"),
            });
        }
        let (t, g) = self.head_peak;
        if t.is_finite() {
            events.push(SceneEvent {
                kind: EventKind::HeadPeak,
                time_s: t,
                label: format!("head acceleration peak: {g:.1} g"),
            });
        }
        let end = s.pulse.end_s(tables).f64();
        if end.is_finite() && end > 0.0 {
            events.push(SceneEvent {
                kind: EventKind::PulseEnd,
                time_s: end,
                label: "pulse ends".to_string(),
            });
        }
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        events
    }
}

/// Vehicle-frame [x, z] of a model-frame point.
fn vehicle<T: Real>(s: &Setup<T>, p: V2<T>) -> [f64; 2] {
    [(s.facing * p.x).f64(), p.z.f64()]
}

fn frame<T: Real>(
    s: &Setup<T>,
    st: &CrashState<T>,
    trig: &Trig<T>,
    rep: &StepReport<T>,
    head_g: f64,
) -> SceneFrame {
    let (pc, ps) = trig.chair;
    let chair = v2(st.chair_q[0], st.chair_q[1]);
    let on_chair = |r: V2<T>| chair + r.rot(pc, ps);
    let up = |r: f64| v2(T::zero(), T::of(r));
    let q = &st.occ_q;
    let hip = v2(q[0], q[1]);
    let seg = |i: usize, r: V2<T>| r.rot(trig.occ[i].0, trig.occ[i].1);
    let neck = hip + seg(TORSO, s.neck);
    let knee = hip + seg(PELVIS, s.knee);
    let stature = s.foot_length * T::of(1.0 / FOOT_LENGTH);
    // The ankle, from the heel (see `Setup::new`): above the sole, a
    // quarter of the foot forward of the heel.
    let ankle_r = s.heel - s.sole_normal.scale(T::of(ANKLE_HEIGHT) * stature)
        + s.sole_tangent.scale(T::of(0.25) * s.foot_length);
    let seat_end = s.seat.origin + s.seat.tangent.scale(s.seat.length);
    let plate_end = s.plate.origin + s.plate.tangent.scale(s.plate.length);
    let world: [V2<T>; 20] = [
        on_chair(s.castor),
        on_chair(s.rear_wheel),
        on_chair(s.castor + up(CASTOR_DRAWN_RADIUS_M)),
        on_chair(s.rear_wheel + up(REAR_WHEEL_DRAWN_RADIUS_M)),
        on_chair(s.seat.origin),
        on_chair(seat_end),
        on_chair(s.back_top),
        on_chair(s.plate.origin),
        on_chair(plate_end),
        on_chair(s.tiedown_rear.point),
        on_chair(s.tiedown_front.point),
        hip,
        knee,
        knee + seg(SHANK, ankle_r),
        knee + seg(SHANK, s.heel),
        knee + seg(SHANK, s.toe),
        neck,
        neck + seg(HEAD, s.cg[HEAD]),
        hip + seg(PELVIS, s.lap_belt.point),
        hip + seg(TORSO, s.shoulder_belt.point),
    ];
    debug_assert_eq!(world.len(), SCENE_POINTS.len());
    SceneFrame {
        time_s: st.time_s.f64(),
        points: world.iter().map(|p| vehicle(s, *p)).collect(),
        pulse_g: rep.pulse_mps2.f64() / G,
        head_accel_g: head_g,
        obstacle_force_n: rep.obstacle_n.iter().map(|f| f.f64()).sum(),
        tension_n: [
            rep.lap_belt_n.f64(),
            rep.shoulder_belt_n.f64(),
            rep.tiedown_n.f64(),
        ],
    }
}

fn obstacle_kind<T: Real>(params: &CrashParams<T>) -> Option<&'static str> {
    match CrashParams::<T>::code(params.obstacle) {
        OBSTACLE_TABLE => Some("table"),
        OBSTACLE_BULKHEAD => Some("bulkhead"),
        OBSTACLE_SEATBACK => Some("seatback"),
        _ => None,
    }
}

fn obstacle<T: Real>(s: &Setup<T>, params: &CrashParams<T>) -> Option<SceneObstacle> {
    let kind = obstacle_kind(params)?;
    let b = &s.obstacle;
    let (a, c) = (vehicle(s, v2(b.x0, b.z0))[0], vehicle(s, v2(b.x1, b.z0))[0]);
    Some(SceneObstacle {
        kind,
        x0_m: a.min(c),
        x1_m: a.max(c),
        z0_m: b.z0.f64(),
        z1_m: b.z1.f64(),
    })
}

fn tethers<T: Real>(s: &Setup<T>) -> Vec<SceneTether> {
    [
        ("lap belt", &s.lap_belt, "lap_belt", 0),
        ("shoulder belt", &s.shoulder_belt, "shoulder_belt", 1),
        ("rear tie-down", &s.tiedown_rear, "tiedown_rear", 2),
        ("front tie-down", &s.tiedown_front, "tiedown_front", 2),
    ]
    .into_iter()
    .filter(|(_, t, _, _)| t.on.f64() > 0.5)
    .map(|(name, t, point, tension)| SceneTether {
        name,
        anchor: vehicle(s, t.anchor),
        point: point_index(point),
        tension,
    })
    .collect()
}
