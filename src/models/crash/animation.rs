//! `chairsim simulate --animate`: one scenario's [`Scene`] as a
//! self-contained HTML page (no file or network fetched): the wheelchair,
//! occupant, belts and obstacle in the vehicle's x-z plane, played in slow
//! motion with a time slider, the events marked on a timeline of the pulse
//! and the head's acceleration, and the poses at each event drawn faintly
//! over the scene so the page reads as a still figure too (and without
//! script).
//!
//! One description of the figure ([`SCENE_RODS`], the wheels, head and
//! tethers) drives both drawers: Rust writes the still poses and the
//! page's first frame, and the page's script moves the same elements.

use std::fmt::Write as _;

use super::scene::{
    CASTOR_DRAWN_RADIUS_M, EventKind, Part, REAR_WHEEL_DRAWN_RADIUS_M, SCENE_POINTS, SCENE_RODS,
    Scene, SceneFrame, point_index,
};
use crate::html::escape;

/// Frames kept on the page at most: a run of sim_duration_ms at 1 ms a
/// frame is far below this; the bound keeps a hostile frame count from
/// making a page no browser opens.
pub const MAX_FRAMES: usize = 20_000;

/// A value rounded to 0.1 mm (positions) or 0.001 of its unit, so the page
/// carries no digits the eye cannot use.
fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// The drawing's bounds, m: every frame's points, the wheels' rims and the
/// head, the obstacle clipped to 0.4 m above the figure.
fn bounds(scene: &Scene) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut z1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for f in &scene.frames {
        for p in &f.points {
            if p[0].is_finite() && p[1].is_finite() {
                x0 = x0.min(p[0]);
                x1 = x1.max(p[0]);
                z1 = z1.max(p[1]);
            }
        }
    }
    for t in &scene.tethers {
        x0 = x0.min(t.anchor[0]);
        x1 = x1.max(t.anchor[0]);
    }
    if let Some(o) = &scene.obstacle {
        x0 = x0.min(o.x0_m);
        x1 = x1.max(o.x1_m.min(o.x0_m + 0.6));
        z1 = z1.max(o.z1_m.min(z1 + 0.4));
    }
    // No finite point at all (a run that failed at once): a 2 m window.
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) {
        (x0, x1) = (-1.0, 1.0);
    }
    let pad = REAR_WHEEL_DRAWN_RADIUS_M + 0.1;
    (x0 - pad, x1 + pad, -0.05, z1.max(1.0) + 0.2)
}

fn part_style(part: Part) -> &'static str {
    match part {
        Part::Chair => "chair",
        Part::Occupant => "body",
    }
}

/// One pose as SVG elements (in the flipped, metre-scaled group), in the
/// order the page's script updates them: rods, rear wheel, castor, head,
/// tethers.
fn pose_svg(scene: &Scene, f: &SceneFrame, out: &mut String) {
    let p = |i: usize| f.points[i];
    for (a, b, part, width) in SCENE_RODS {
        let (a, b) = (p(point_index(a)), p(point_index(b)));
        let _ = write!(
            out,
            r#"<line class="{}" x1="{:.4}" y1="{:.4}" x2="{:.4}" y2="{:.4}" stroke-width="{width}"/>"#,
            part_style(*part),
            a[0],
            a[1],
            b[0],
            b[1],
        );
    }
    for (name, r) in [
        ("rear_axle", REAR_WHEEL_DRAWN_RADIUS_M),
        ("castor_axle", CASTOR_DRAWN_RADIUS_M),
    ] {
        let c = p(point_index(name));
        let _ = write!(
            out,
            r#"<circle class="wheel" cx="{:.4}" cy="{:.4}" r="{r}"/>"#,
            c[0], c[1]
        );
    }
    let h = p(point_index("head"));
    let _ = write!(
        out,
        r#"<circle class="head" cx="{:.4}" cy="{:.4}" r="{:.4}"/>"#,
        h[0], h[1], scene.head_radius_m
    );
    for t in &scene.tethers {
        let b = p(t.point);
        let taut = f.tension_n[t.tension] > 0.0;
        let _ = write!(
            out,
            r#"<line class="{}" x1="{:.4}" y1="{:.4}" x2="{:.4}" y2="{:.4}"/>"#,
            if taut { "tether taut" } else { "tether" },
            t.anchor[0],
            t.anchor[1],
            b[0],
            b[1],
        );
    }
}

/// The frame nearest `time_s`.
fn frame_at(scene: &Scene, time_s: f64) -> Option<&SceneFrame> {
    scene.frames.iter().min_by(|a, b| {
        (a.time_s - time_s)
            .abs()
            .total_cmp(&(b.time_s - time_s).abs())
    })
}

/// The page's data: every frame's points and readings, the figure's
/// description and the events (JSON; non-finite numbers are `null`).
fn scene_json(scene: &Scene) -> serde_json::Value {
    use serde_json::json;
    let frames = &scene.frames[..scene.frames.len().min(MAX_FRAMES)];
    let flat: Vec<f64> = frames
        .iter()
        .flat_map(|f| f.points.iter().flat_map(|p| [round4(p[0]), round4(p[1])]))
        .collect();
    let col = |g: &dyn Fn(&SceneFrame) -> f64| -> Vec<f64> {
        frames.iter().map(|f| round4(g(f))).collect()
    };
    json!({
        "points": SCENE_POINTS,
        "rods": SCENE_RODS
            .iter()
            .map(|(a, b, part, _)| json!([point_index(a), point_index(b), part_style(*part)]))
            .collect::<Vec<_>>(),
        "wheels": [point_index("rear_axle"), point_index("castor_axle")],
        "head": point_index("head"),
        "tethers": scene
            .tethers
            .iter()
            .map(|t| json!({"name": t.name, "point": t.point, "tension": t.tension}))
            .collect::<Vec<_>>(),
        "time_s": col(&|f| f.time_s),
        "xz": flat,
        "pulse_g": col(&|f| f.pulse_g),
        "head_accel_g": col(&|f| f.head_accel_g),
        "obstacle_force_n": col(&|f| f.obstacle_force_n),
        "tension_n": [
            col(&|f| f.tension_n[0]),
            col(&|f| f.tension_n[1]),
            col(&|f| f.tension_n[2]),
        ],
        "events": scene
            .events
            .iter()
            .map(|e| json!({"kind": e.kind.name(), "time_s": e.time_s, "label": e.label}))
            .collect::<Vec<_>>(),
    })
}

/// The animation page. `title` names the study; `summary` is what the
/// page states above the figure (output name and value as text, e.g.
/// ("head_excursion_m", "0.612 m")).
pub fn animation_html(title: &str, scene: &Scene, summary: &[(String, String)]) -> String {
    let (x0, x1, z0, z1) = bounds(scene);
    let (w, h) = (x1 - x0, z1 - z0);
    let mut scene_svg = String::new();
    let _ = write!(
        scene_svg,
        r#"<svg id="scene" viewBox="{x0:.3} {:.3} {w:.3} {h:.3}" preserveAspectRatio="xMidYMid meet" role="img" aria-label="the occupant and wheelchair in the vehicle's x-z plane"><g transform="scale(1,-1)">"#,
        -z1,
    );
    let _ = write!(
        scene_svg,
        r#"<line class="floor" x1="{x0:.3}" y1="0" x2="{x1:.3}" y2="0"/>"#
    );
    // A metre scale bar, on the floor at the left.
    let _ = write!(
        scene_svg,
        r#"<line class="scale" x1="{:.3}" y1="-0.03" x2="{:.3}" y2="-0.03"/>"#,
        x0 + 0.05,
        x0 + 0.55
    );
    if let Some(o) = &scene.obstacle {
        let _ = write!(
            scene_svg,
            r#"<rect id="obstacle" class="obstacle" x="{:.4}" y="{:.4}" width="{:.4}" height="{:.4}"/>"#,
            o.x0_m,
            o.z0_m,
            o.x1_m - o.x0_m,
            o.z1_m - o.z0_m
        );
    }
    // Paths of the head and knee over the whole run.
    for (name, class) in [("head", "path head-path"), ("knee", "path")] {
        let i = point_index(name);
        let pts: Vec<String> = scene
            .frames
            .iter()
            .map(|f| f.points[i])
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .map(|p| format!("{:.3},{:.3}", p[0], p[1]))
            .collect();
        let _ = write!(
            scene_svg,
            r#"<polyline class="{class}" points="{}"/>"#,
            pts.join(" ")
        );
    }
    // The still poses: the first frame and each event's (not the pulse's
    // end, which is a time, not a pose).
    scene_svg.push_str(r#"<g id="ghosts">"#);
    for e in scene
        .events
        .iter()
        .filter(|e| e.kind != EventKind::PulseEnd)
    {
        if let Some(f) = frame_at(scene, e.time_s) {
            scene_svg.push_str(r#"<g class="ghost">"#);
            pose_svg(scene, f, &mut scene_svg);
            scene_svg.push_str("</g>");
        }
    }
    scene_svg.push_str("</g>");
    scene_svg.push_str(r#"<g id="live">"#);
    if let Some(f) = scene.frames.first() {
        pose_svg(scene, f, &mut scene_svg);
    }
    scene_svg.push_str("</g></g>");
    // Text outside the flipped group, so it reads the right way up.
    let _ = write!(
        scene_svg,
        r#"<text class="label" x="{:.3}" y="0.0" font-size="{:.3}">0.5 m</text>"#,
        x0 + 0.05,
        0.04f64.max(h / 40.0),
    );
    let travel = if scene.facing_forward {
        "travel → (the occupant faces it)"
    } else {
        "travel → (the occupant faces away)"
    };
    let _ = write!(
        scene_svg,
        r#"<text class="label" x="{:.3}" y="{:.3}" font-size="{:.3}" text-anchor="end">{travel}</text></svg>"#,
        x1 - 0.05,
        -z1 + 0.08,
        0.04f64.max(h / 40.0),
    );

    let mut events_html = String::new();
    for (k, e) in scene.events.iter().enumerate() {
        let _ = write!(
            events_html,
            r#"<tr><td>{}</td><td><button type="button" data-t="{}">{:.4} s</button></td><td>{}</td></tr>"#,
            k + 1,
            e.time_s,
            e.time_s,
            escape(&e.label)
        );
    }
    if scene.events.is_empty() {
        events_html.push_str(r#"<tr><td colspan="3">no events</td></tr>"#);
    }
    let mut summary_html = String::new();
    for (name, value) in summary {
        let _ = write!(
            summary_html,
            "<tr><th>{}</th><td>{}</td></tr>",
            escape(name),
            escape(value)
        );
    }
    let data = scene_json(scene).to_string().replace("</", "<\\/");
    let truncated = if scene.frames.len() > MAX_FRAMES {
        format!(
            "<p class=\"warn\">The run has {} frames; the page plays the first {MAX_FRAMES}.</p>",
            scene.frames.len()
        )
    } else {
        String::new()
    };
    let obstacle = scene
        .obstacle
        .as_ref()
        .map_or("no obstacle".to_string(), |o| {
            format!("{} {:.2} m ahead of the castors", o.kind, o.x0_m)
        });
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title} — chairsim simulate --animate</title>
<style>{STYLE}</style></head>
<body>
<h1>Where the occupant goes: {title}</h1>
<p>One scenario at the study's nominal values, in the vehicle's x-z plane
(x toward travel from the front castors' contact, z up from the floor);
{obstacle}. The faint figures are the poses at the marked events; the
dashed line is the head's path, the dotted one the knee's. Wheels are
drawn at nominal sizes (24-inch rear, 6-inch castor): the model's wheels
are contact points.</p>
{truncated}
<div class="stage">{scene_svg}</div>
<div class="controls">
<button type="button" id="play">▶ play</button>
<input type="range" id="slider" min="0" max="0" value="0" step="1" aria-label="time">
<label>speed <select id="speed">
<option value="0.02">1/50</option><option value="0.05" selected>1/20</option>
<option value="0.1">1/10</option><option value="0.25">1/4</option><option value="1">real time</option>
</select></label>
<label><input type="checkbox" id="ghosts-on" checked> event poses</label>
</div>
<p id="readout" class="readout">t = 0 s</p>
<svg id="timeline" viewBox="0 0 1000 170" role="img" aria-label="pulse and head acceleration over time"></svg>
<h2>Events</h2>
<table class="events"><tr><th>#</th><th>time</th><th>what</th></tr>{events_html}</table>
<h2>Outcome</h2>
<table class="summary">{summary_html}</table>
<script id="scene-data" type="application/json">{data}</script>
<script>{SCRIPT}</script>
</body></html>
"#,
        title = escape(title),
    )
}

const STYLE: &str = r##"
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1040px; color: #222; padding: 0 1em; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.4em; }
.stage { border: 1px solid #ccc; background: #fcfcfc; }
#scene { width: 100%; height: 520px; display: block; }
.floor { stroke: #666; stroke-width: 0.01; }
.scale { stroke: #222; stroke-width: 0.012; }
.obstacle { fill: #c9c9c9; stroke: #888; stroke-width: 0.006; }
.obstacle.hit { fill: #e8a09a; stroke: #d62728; }
.chair { stroke: #555; stroke-linecap: round; }
.wheel { fill: none; stroke: #333; stroke-width: 0.02; }
.body { stroke: #1f77b4; stroke-linecap: round; stroke-opacity: 0.85; }
.head { fill: #1f77b4; fill-opacity: 0.9; }
.tether { stroke: #999; stroke-width: 0.008; stroke-dasharray: 0.02 0.015; }
.tether.taut { stroke: #d62728; stroke-width: 0.014; stroke-dasharray: none; }
.path { fill: none; stroke: #ff7f0e; stroke-width: 0.006; stroke-dasharray: 0.004 0.012; }
.head-path { stroke-dasharray: 0.03 0.015; }
.ghost { opacity: 0.16; }
.label { fill: #333; font-family: system-ui, sans-serif; }
.controls { display: flex; gap: 1em; align-items: center; margin: 0.6em 0; }
#slider { flex: 1; }
.readout { font-family: ui-monospace, monospace; margin: 0.2em 0 0.6em; }
#timeline { width: 100%; height: 170px; display: block; border: 1px solid #eee; }
table { border-collapse: collapse; }
td, th { padding: 0.2em 0.8em; text-align: left; border-bottom: 1px solid #eee; }
.warn { color: #a15c00; }
"##;

/// The page's script: moves the live pose's elements (the order
/// [`pose_svg`] writes them), draws the timeline and runs the controls.
const SCRIPT: &str = r##"
"use strict";
const D = JSON.parse(document.getElementById("scene-data").textContent);
const n = D.time_s.length, np = D.points.length;
const live = document.getElementById("live").children;
const slider = document.getElementById("slider");
const readout = document.getElementById("readout");
const obstacle = document.getElementById("obstacle");
slider.max = Math.max(0, n - 1);
function pt(k, i) { const o = (k * np + i) * 2; return [D.xz[o], D.xz[o + 1]]; }
function setLine(el, a, b) {
  if (a[0] === null || b[0] === null) return;
  el.setAttribute("x1", a[0]); el.setAttribute("y1", a[1]);
  el.setAttribute("x2", b[0]); el.setAttribute("y2", b[1]);
}
function setCircle(el, c) {
  if (c[0] === null) return;
  el.setAttribute("cx", c[0]); el.setAttribute("cy", c[1]);
}
const anchors = [];
for (let j = 0; j < D.tethers.length; j++) {
  const el = live[D.rods.length + 3 + j];
  anchors.push([+el.getAttribute("x1"), +el.getAttribute("y1")]);
}
function fmt(v, d) { return v === null ? "–" : v.toFixed(d); }
function show(k) {
  let e = 0;
  for (const r of D.rods) setLine(live[e++], pt(k, r[0]), pt(k, r[1]));
  for (const w of D.wheels) setCircle(live[e++], pt(k, w));
  setCircle(live[e++], pt(k, D.head));
  D.tethers.forEach((t, j) => {
    const el = live[e++];
    setLine(el, anchors[j], pt(k, t.point));
    el.setAttribute("class", D.tension_n[t.tension][k] > 0 ? "tether taut" : "tether");
  });
  if (obstacle) obstacle.setAttribute("class", D.obstacle_force_n[k] > 0 ? "obstacle hit" : "obstacle");
  let text = "t = " + fmt(D.time_s[k], 4) + " s   pulse " + fmt(D.pulse_g[k], 1) +
    " g   head " + fmt(D.head_accel_g[k], 1) + " g   obstacle " + fmt(D.obstacle_force_n[k], 0) + " N";
  D.tethers.forEach(t => { text += "   " + t.name + " " + fmt(D.tension_n[t.tension][k], 0) + " N"; });
  readout.textContent = text;
  cursor.setAttribute("x1", tx(D.time_s[k])); cursor.setAttribute("x2", tx(D.time_s[k]));
  slider.value = k;
}
// Timeline: pulse (g) and head acceleration (g) on one axis, events as lines.
const svgNS = "http://www.w3.org/2000/svg";
const tl = document.getElementById("timeline");
// From the onset: the first frame is a step after it.
const t0 = n && D.time_s[0] > 0.01 ? D.time_s[0] : 0, t1 = n ? D.time_s[n - 1] : 1;
let gmax = 1;
for (let k = 0; k < n; k++) gmax = Math.max(gmax, D.pulse_g[k] || 0, D.head_accel_g[k] || 0);
const L = 60, Rm = 20, T = 18, B = 30, W = 1000, H = 170;
function tx(t) { return L + (t - t0) / ((t1 - t0) || 1) * (W - L - Rm); }
function gy(g) { return H - B - g / gmax * (H - B - T); }
function el(name, attrs, text) {
  const e = document.createElementNS(svgNS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (text !== undefined) e.textContent = text;
  tl.appendChild(e); return e;
}
el("line", {x1: L, y1: H - B, x2: W - Rm, y2: H - B, stroke: "#888"});
el("line", {x1: L, y1: T, x2: L, y2: H - B, stroke: "#888"});
el("text", {x: L - 6, y: gy(gmax) + 4, "text-anchor": "end", "font-size": 12}, gmax.toFixed(0) + " g");
el("text", {x: L - 6, y: gy(0) + 4, "text-anchor": "end", "font-size": 12}, "0");
// Ticks at a round step (1, 2 or 5 times a power of ten), about eight of them.
const raw = ((t1 - t0) || 1) / 8, pow = Math.pow(10, Math.floor(Math.log10(raw)));
const step = [1, 2, 5, 10].map(m => m * pow).find(s => s >= raw);
const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
for (let t = Math.ceil(t0 / step) * step; t <= t1 + 1e-9; t += step) {
  el("text", {x: tx(t), y: H - B + 16, "text-anchor": "middle", "font-size": 12}, t.toFixed(digits) + " s");
}
function curve(ys, colour, name, at) {
  const pts = [];
  for (let k = 0; k < n; k++) if (ys[k] !== null) pts.push(tx(D.time_s[k]).toFixed(1) + "," + gy(ys[k]).toFixed(1));
  el("polyline", {points: pts.join(" "), fill: "none", stroke: colour, "stroke-width": 1.5});
  el("line", {x1: at, y1: 10, x2: at + 18, y2: 10, stroke: colour, "stroke-width": 2});
  el("text", {x: at + 22, y: 14, "font-size": 12}, name);
}
curve(D.pulse_g, "#1f77b4", "pulse (g)", L + 10);
curve(D.head_accel_g, "#ff7f0e", "head acceleration (g)", L + 120);
D.events.forEach((e, i) => {
  el("line", {x1: tx(e.time_s), y1: T, x2: tx(e.time_s), y2: H - B, stroke: "#d62728", "stroke-dasharray": "4 3"});
  el("text", {x: tx(e.time_s) + 3, y: T + 12 + (i % 3) * 13, "font-size": 12, fill: "#d62728"}, String(i + 1));
});
const cursor = el("line", {x1: L, y1: T, x2: L, y2: H - B, stroke: "#222", "stroke-width": 1.5});
// Controls.
let playing = false, simT = t0, last = null;
const play = document.getElementById("play"), speed = document.getElementById("speed");
function nearest(t) {
  let lo = 0, hi = n - 1;
  while (lo < hi) { const m = (lo + hi) >> 1; if (D.time_s[m] < t) lo = m + 1; else hi = m; }
  return lo;
}
function tick(now) {
  if (!playing) return;
  if (last !== null) simT += (now - last) / 1000 * (+speed.value);
  last = now;
  if (simT >= t1) { simT = t1; playing = false; play.textContent = "▶ play"; }
  show(nearest(simT));
  if (playing) requestAnimationFrame(tick);
}
play.addEventListener("click", () => {
  playing = !playing; last = null;
  if (playing && simT >= t1) simT = t0;
  play.textContent = playing ? "⏸ pause" : "▶ play";
  if (playing) requestAnimationFrame(tick);
});
slider.addEventListener("input", () => { const k = +slider.value; simT = D.time_s[k]; show(k); });
document.getElementById("ghosts-on").addEventListener("change", ev => {
  document.getElementById("ghosts").style.display = ev.target.checked ? "" : "none";
});
document.querySelectorAll("button[data-t]").forEach(b => b.addEventListener("click", () => {
  playing = false; play.textContent = "▶ play"; simT = +b.dataset.t; show(nearest(simT));
}));
if (n) show(0);
"##;
