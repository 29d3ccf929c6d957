//! Where the occupant goes (`chairsim simulate --animate`): the recorded
//! scene is the simulated one (the outcome unchanged, rigid segments
//! rigid, the head's path the head excursion), its events are the outcome's,
//! and the page is self-contained and names them.

use chairsim::models::crash::animation::{MAX_FRAMES, animation_html};
use chairsim::models::crash::params::CrashParams;
use chairsim::models::crash::scene::{
    EventKind, RecordEvery, Recording, SCENE_POINTS, Scene, simulate_recorded,
};
use chairsim::models::crash::{Tables, simulate, simulate_traced};

use crate::harness::cli::Sandbox;
use crate::harness::crash::{HELD_CHAIR, RAIL_REFERENCE_FIXED, params};

fn at(name: &str) -> usize {
    SCENE_POINTS.iter().position(|p| *p == name).unwrap()
}

fn record(p: &CrashParams<f64>) -> Recording<f64> {
    simulate_recorded(
        p,
        &Tables::default(),
        RecordEvery {
            trace_steps: 1,
            frame_steps: 1,
        },
    )
}

fn event(scene: &Scene, kind: EventKind) -> Option<f64> {
    scene
        .events
        .iter()
        .find(|e| e.kind == kind)
        .map(|e| e.time_s)
}

/// Physics' tipping set-up ([`HELD_CHAIR`]: its static tip threshold is
/// 0.35 g) under a pulse of `peak_g` for `duration_ms`.
fn held_chair(peak_g: f64, duration_ms: f64) -> CrashParams<f64> {
    let mut o = HELD_CHAIR.to_vec();
    o.extend([("pulse_peak_g", peak_g), ("pulse_duration_ms", duration_ms)]);
    params(&o)
}

#[test]
fn recording_leaves_the_outcome_and_the_trace_as_they_were() {
    let belted = [("lap_belt", 1.0), ("shoulder_belt", 1.0), ("tiedowns", 1.0)];
    for p in [
        params(&RAIL_REFERENCE_FIXED),
        params(&belted),
        params(&[("facing", 1.0)]),
    ] {
        let plain = simulate(&p, &Tables::default()).values();
        let r = record(&p);
        let recorded = r.outcome.values();
        for (a, b) in plain.iter().zip(&recorded) {
            assert!(a.to_bits() == b.to_bits(), "{plain:?}\n{recorded:?}");
        }
        let (_, rows) = simulate_traced(&p, &Tables::default(), 1);
        assert_eq!(rows, r.trace);
        assert_eq!(r.scene.frames.len(), rows.len());
    }
}

#[test]
fn rigid_segments_keep_their_lengths_and_the_head_path_is_the_excursion() {
    let p = params(&RAIL_REFERENCE_FIXED);
    let r = record(&p);
    let frames = &r.scene.frames;
    let dist = |f: &chairsim::models::crash::scene::SceneFrame, a: &str, b: &str| {
        let (a, b) = (f.points[at(a)], f.points[at(b)]);
        (a[0] - b[0]).hypot(a[1] - b[1])
    };
    // Each rod joins two points of one rigid body (pelvis+thigh, torso,
    // head, foot, the chair's seat and backrest): its length cannot change.
    for (a, b) in [
        ("hip", "knee"),
        ("hip", "neck"),
        ("neck", "head"),
        ("heel", "toe"),
        ("knee", "ankle"),
        ("seat_rear", "seat_front"),
        ("seat_rear", "back_top"),
        ("castor", "rear_wheel"),
    ] {
        let l0 = dist(&frames[0], a, b);
        assert!(l0 > 0.03, "{a}-{b} {l0}");
        for f in frames {
            let l = dist(f, a, b);
            assert!(
                (l - l0).abs() < 1e-9,
                "{a}-{b}: {l} at {} s, {l0} at 0",
                f.time_s
            );
        }
    }
    // The head's largest forward displacement is the head_excursion_m
    // output. The frames start one step (0.1 ms) after the onset, from
    // rest: the head has moved less than 0.1 mm by then.
    let x0 = frames[0].points[at("head")][0];
    let most = frames
        .iter()
        .map(|f| f.points[at("head")][0] - x0)
        .fold(f64::NEG_INFINITY, f64::max);
    let excursion = r.outcome.head_excursion_m;
    assert!(excursion > 0.3, "{excursion}");
    assert!((most - excursion).abs() < 1e-4, "{most} vs {excursion}");
    // The table is where the study put it: obstacle_distance_m ahead of
    // the knee's front.
    let table = r.scene.obstacle.as_ref().expect("a table");
    assert_eq!(table.kind, "table");
    assert!((table.z1_m - 0.72).abs() < 1e-12);
    assert!(table.x0_m > frames[0].points[at("knee")][0]);
}

#[test]
fn events_are_the_outcomes() {
    // The reference scenario strikes the table: the contact event is the
    // contact_time_s output, the head peak is at least head_peak_g (its
    // 3 ms clip), and the pulse ends at pulse_duration_ms.
    let p = params(&RAIL_REFERENCE_FIXED);
    let r = record(&p);
    let s = &r.scene;
    let contact = event(s, EventKind::Contact).expect("a contact event");
    assert_eq!(contact, r.outcome.contact_time_s);
    let label = &s
        .events
        .iter()
        .find(|e| e.kind == EventKind::Contact)
        .unwrap()
        .label;
    assert!(label.contains("on the table"), "{label}");
    let peak = s
        .events
        .iter()
        .find(|e| e.kind == EventKind::HeadPeak)
        .unwrap();
    let peak_g: f64 = peak
        .label
        .split(": ")
        .nth(1)
        .unwrap()
        .trim_end_matches(" g")
        .parse()
        .unwrap();
    assert!(
        peak_g + 0.05 >= r.outcome.head_peak_g,
        "{peak_g} < {}",
        r.outcome.head_peak_g
    );
    assert!((event(s, EventKind::PulseEnd).unwrap() - 0.2).abs() < 1e-12);
    assert!(s.events.windows(2).all(|w| w[0].time_s <= w[1].time_s));
    // A wheel-lift event exactly when the outcome says a wheel lifted.
    assert_eq!(r.outcome.tipped_over, 0.0);
    assert_eq!(
        r.outcome.wheelie == 1.0,
        event(s, EventKind::WheelLift).is_some()
    );

    // Without an obstacle or a fall there is no contact event.
    let open = record(&params(&[("obstacle", 0.0)]));
    assert_eq!(open.outcome.contact, 0.0);
    assert!(event(&open.scene, EventKind::Contact).is_none());

    // A short pulse past the tip threshold: the trailing (rear) wheels
    // lift and come back down: a wheelie, no tip-over.
    let wheelie = record(&held_chair(1.0, 150.0));
    assert_eq!(wheelie.outcome.wheelie, 1.0);
    assert_eq!(wheelie.outcome.tipped_over, 0.0);
    let lift = event(&wheelie.scene, EventKind::WheelLift).expect("a wheel-lift event");
    assert!(lift > 0.0 && lift < 0.3, "{lift}");
    assert!(event(&wheelie.scene, EventKind::PastTipAngle).is_none());
    // A long one: the chair goes over the castors, lifting first.
    let over = record(&held_chair(1.0, 2000.0));
    assert_eq!(over.outcome.tipped_over, 1.0);
    let lift = event(&over.scene, EventKind::WheelLift).expect("a wheel-lift event");
    let tip = event(&over.scene, EventKind::PastTipAngle).expect("a tip event");
    assert!(lift < tip, "lift {lift} s, tip {tip} s");
    let label = &over
        .scene
        .events
        .iter()
        .find(|e| e.kind == EventKind::PastTipAngle)
        .unwrap()
        .label;
    assert!(label.contains("forward"), "{label}");
}

#[test]
fn a_rearward_occupant_faces_away_from_travel_and_belts_are_drawn_when_worn() {
    let r = record(&params(&[("facing", 1.0)]));
    assert!(!r.scene.facing_forward);
    let f = &r.scene.frames[0];
    assert!(f.points[at("knee")][0] < f.points[at("hip")][0]);
    assert!(r.scene.tethers.is_empty());

    let r = record(&params(&[
        ("lap_belt", 1.0),
        ("shoulder_belt", 1.0),
        ("tiedowns", 1.0),
    ]));
    assert!(r.scene.facing_forward);
    let names: Vec<&str> = r.scene.tethers.iter().map(|t| t.name).collect();
    assert_eq!(
        names,
        [
            "lap belt",
            "shoulder belt",
            "rear tie-down",
            "front tie-down"
        ]
    );
    // The lap belt carries the pulse: taut at some frame.
    let lap = &r.scene.tethers[0];
    assert!(
        r.scene
            .frames
            .iter()
            .any(|f| f.tension_n[lap.tension] > 100.0)
    );
}

/// The page's embedded data.
fn page_data(html: &str) -> serde_json::Value {
    let start = html
        .find(r#"<script id="scene-data" type="application/json">"#)
        .unwrap();
    let body = &html[start..];
    let body = &body[body.find('>').unwrap() + 1..body.find("</script>").unwrap()];
    serde_json::from_str(body).unwrap()
}

#[test]
fn the_page_is_self_contained_and_carries_every_frame() {
    let p = params(&[("lap_belt", 1.0), ("obstacle", 1.0)]);
    let r = simulate_recorded(
        &p,
        &Tables::default(),
        RecordEvery {
            trace_steps: 0,
            frame_steps: 10,
        },
    );
    let summary = [("head_excursion_m".to_string(), "0.5 m".to_string())];
    let html = animation_html("study <b>&</b>", &r.scene, &summary);
    assert!(html.contains("study &lt;b&gt;&amp;&lt;/b&gt;"));
    assert!(!html.contains("<b>"));
    // Nothing fetched: no links, sources or imports; the one address is
    // the SVG namespace the script creates elements in.
    for bad in ["<link", " src=", "href=", "@import", "https://"] {
        assert!(!html.contains(bad), "{bad}");
    }
    assert_eq!(html.matches("http://").count(), 1);
    assert!(html.contains("http://www.w3.org/2000/svg"));
    let d = page_data(&html);
    let n = r.scene.frames.len();
    assert!(n > 50);
    assert_eq!(d["time_s"].as_array().unwrap().len(), n);
    assert_eq!(
        d["xz"].as_array().unwrap().len(),
        n * SCENE_POINTS.len() * 2
    );
    assert_eq!(d["events"].as_array().unwrap().len(), r.scene.events.len());
    // The live pose has the elements the script moves: rods, two wheels,
    // the head and the worn belt.
    let live = &html[html.find(r#"<g id="live">"#).unwrap()..];
    let live = &live[..live.find("</g>").unwrap()];
    let rods = d["rods"].as_array().unwrap().len();
    assert_eq!(live.matches("<line").count(), rods + 1);
    assert_eq!(live.matches("<circle").count(), 3);
    // Each event but the pulse's end has its still pose.
    let poses = r
        .scene
        .events
        .iter()
        .filter(|e| e.kind != EventKind::PulseEnd)
        .count();
    assert!(poses >= 2);
    assert_eq!(html.matches(r#"<g class="ghost">"#).count(), poses);
    for e in &r.scene.events {
        assert!(html.contains(&e.label), "{}", e.label);
    }
}

#[test]
fn a_page_of_too_many_frames_plays_the_first_and_says_so() {
    let p = params(&[]);
    let mut r = simulate_recorded(
        &p,
        &Tables::default(),
        RecordEvery {
            trace_steps: 0,
            frame_steps: 100,
        },
    );
    let frame = r.scene.frames[0].clone();
    r.scene.frames = vec![frame; MAX_FRAMES + 7];
    let html = animation_html("t", &r.scene, &[]);
    assert_eq!(
        page_data(&html)["time_s"].as_array().unwrap().len(),
        MAX_FRAMES
    );
    assert!(html.contains(&format!("the page plays the first {MAX_FRAMES}")));
}

#[test]
fn simulate_animate_writes_the_page_and_prints_the_same_outcome() {
    let sb = Sandbox::new();
    let study = crate::harness::cli::root().join("studies/rail-reference.toml");
    let plain = sb.cmd().arg("simulate").arg(&study).output().unwrap();
    assert!(plain.status.success());
    let page = sb.path("where.html");
    let plot = sb.path("trace.svg");
    let animated = sb
        .cmd()
        .arg("simulate")
        .arg(&study)
        .arg("--animate")
        .arg(&page)
        .arg("--plot")
        .arg(&plot)
        .output()
        .unwrap();
    assert!(
        animated.status.success(),
        "{}",
        String::from_utf8_lossy(&animated.stderr)
    );
    assert_eq!(plain.stdout, animated.stdout);
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(
        html.contains("first contact: knee on the table"),
        "no contact event"
    );
    assert!(html.contains("<th>head_excursion_m</th>"));
    // One frame per simulated millisecond.
    let d = page_data(&html);
    let t = d["time_s"].as_array().unwrap();
    let step = t[1].as_f64().unwrap() - t[0].as_f64().unwrap();
    assert!((step - 1e-3).abs() < 1e-9, "{step}");
    // The trace plot marks the same events.
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("first contact: knee"), "no marker in the plot");

    // A ride study has no occupant to draw: bad input, exit 2, no file.
    let ride = crate::harness::cli::root().join("studies/pavement-step.toml");
    let out = sb
        .cmd()
        .arg("simulate")
        .arg(&ride)
        .arg("--animate")
        .arg(sb.path("ride.html"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--animate"));
    assert!(!sb.path("ride.html").exists());
}
