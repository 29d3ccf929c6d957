//! SVG plots of scenario traces and output distributions (plotters, SVG
//! backend).
//!
//! Text: with plotters' `ttf` / `ab_glyph` features off, the SVG backend
//! writes titles, labels and legends as SVG `<text>` elements for the viewer
//! to render, and plotters sizes them with its built-in estimate (0.7 em per
//! character); no font feature is needed.
//!
//! Files are rendered into memory and written with
//! [`crate::run::output::write_atomically`] (a temporary file in the target
//! directory, renamed over the target, mode 0666 less the umask), so a reader
//! never sees a partial plot and a failed plot leaves nothing behind.

use std::fmt::Display;
use std::path::Path;

use plotters::prelude::*;

#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The data cannot be plotted as given.
    #[error("plot input: {0}")]
    Input(String),
    /// plotters failed while drawing.
    #[error("drawing: {0}")]
    Draw(String),
    /// The SVG file could not be written.
    #[error(transparent)]
    Io(#[from] crate::error::Error),
}

fn draw_err<E: Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// One panel of a trace plot: a y axis (label with unit, e.g.
/// `"head acceleration (g)"`) and the series drawn on it, each `(name,
/// values)` with one value per time sample.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    pub y_label: String,
    pub series: Vec<(String, Vec<f64>)>,
}

/// A moment marked on every panel of a trace plot: a dashed vertical
/// line, numbered, with the number and `label` listed beside the top panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    pub time_s: f64,
    pub label: String,
}

/// Line colours (the Tableau 10 palette: distinct, readable on white).
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

const WIDTH: u32 = 1000;
const PANEL_HEIGHT: u32 = 280;
const TITLE_HEIGHT: u32 = 40;
/// The trace plot's right-hand column, where the legends and the event
/// list go: off the data, whatever the lines do.
const LEGEND_WIDTH: u32 = 250;
const MARKER_COLOUR: RGBColor = RGBColor(214, 39, 40);

/// Range of the finite values, widened when empty or degenerate so the axis
/// has a non-zero span, and padded by 5 % so lines do not sit on the frame.
fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else if lo != 0.0 {
        0.05 * lo.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

/// The maximal runs of consecutive points where both coordinates are finite:
/// a NaN (a failed step, a missing sample) breaks the line instead of
/// sending it to a nonsense coordinate.
fn finite_runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            run.push((a, b));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Writes the rendered SVG to `path`, atomically.
fn write_svg(path: &Path, svg: &str) -> Result<(), PlotError> {
    crate::run::output::write_atomically(path, |w| w.write_all(svg.as_bytes()))?;
    Ok(())
}

/// Plots time traces as stacked panels sharing the time axis (s), one line
/// per series with a legend per panel beside it, and the `markers` as
/// numbered dashed lines across every panel (listed beside the top one);
/// writes the SVG to `path`.
///
/// Every series must have one value per entry of `time_s`; non-finite values
/// break the line.
pub fn plot_trace_svg(
    path: &Path,
    title: &str,
    time_s: &[f64],
    panels: &[Panel],
    markers: &[Marker],
) -> Result<(), PlotError> {
    if panels.is_empty() {
        return Err(PlotError::Input("no panels".into()));
    }
    if time_s.is_empty() {
        return Err(PlotError::Input("no time samples".into()));
    }
    for p in panels {
        for (name, ys) in &p.series {
            if ys.len() != time_s.len() {
                return Err(PlotError::Input(format!(
                    "series \"{name}\" has {} values for {} time samples",
                    ys.len(),
                    time_s.len()
                )));
            }
        }
    }
    let svg = render_trace(title, time_s, panels, markers)?;
    write_svg(path, &svg)
}

fn render_trace(
    title: &str,
    time_s: &[f64],
    panels: &[Panel],
    markers: &[Marker],
) -> Result<String, PlotError> {
    let height = TITLE_HEIGHT + PANEL_HEIGHT * panels.len() as u32;
    let (t0, t1) = {
        let (lo, hi) = time_s
            .iter()
            .filter(|t| t.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &t| {
                (lo.min(t), hi.max(t))
            });
        if lo > hi {
            (0.0, 1.0)
        } else if hi > lo {
            // A trace from the onset starts a step after 0: the axis
            // starts at 0, so its first tick is there.
            let lo = if lo > 0.0 && lo < 0.05 * (hi - lo) {
                0.0
            } else {
                lo
            };
            (lo, hi)
        } else {
            (lo, lo + 1.0)
        }
    };
    let markers: Vec<&Marker> = markers
        .iter()
        .filter(|m| m.time_s.is_finite() && (t0..=t1).contains(&m.time_s))
        .collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let body = root.titled(title, ("sans-serif", 24)).map_err(draw_err)?;
        let areas = body.split_evenly((panels.len(), 1));
        for (k, (area, panel)) in areas.iter().zip(panels).enumerate() {
            let (plot_area, legend_area) = area.split_horizontally(WIDTH - LEGEND_WIDTH);
            let (y0, y1) = padded_range(panel.series.iter().flat_map(|(_, ys)| ys.iter().copied()));
            let mut chart = ChartBuilder::on(&plot_area)
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(80)
                .build_cartesian_2d(t0..t1, y0..y1)
                .map_err(draw_err)?;
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(panel.y_label.as_str())
                .label_style(("sans-serif", 14))
                .axis_desc_style(("sans-serif", 16))
                .x_label_formatter(&|t| crate::html::tick(*t))
                .y_label_formatter(&|y| crate::html::tick(*y))
                .light_line_style(WHITE.mix(0.0));
            // The shared time axis is named once, under the bottom panel.
            if k + 1 == panels.len() {
                mesh.x_desc("time (s)");
            }
            mesh.draw().map_err(draw_err)?;
            for (s, (_, ys)) in panel.series.iter().enumerate() {
                let style = COLOURS[s % COLOURS.len()].stroke_width(2);
                for run in finite_runs(time_s, ys) {
                    chart
                        .draw_series(LineSeries::new(
                            decimate(run, t0, t1, DECIMATE_BUCKETS),
                            style,
                        ))
                        .map_err(draw_err)?;
                }
            }
            for (i, m) in markers.iter().enumerate() {
                let dashes = dashed_vertical(m.time_s, y0, y1);
                chart
                    .draw_series(
                        dashes
                            .into_iter()
                            .map(|d| PathElement::new(d, MARKER_COLOUR.stroke_width(1))),
                    )
                    .map_err(draw_err)?;
                // The number at the top, staggered so close events stay legible.
                let stagger = (i % 3) as f64 * 0.07;
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{}", i + 1),
                        (
                            m.time_s + 0.004 * (t1 - t0),
                            y1 - (0.02 + stagger) * (y1 - y0),
                        ),
                        ("sans-serif", 13).into_font().color(&MARKER_COLOUR),
                    )))
                    .map_err(draw_err)?;
            }
            draw_legend(&legend_area, panel, if k == 0 { &markers } else { &[] })?;
        }
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// Time buckets a trace line is drawn with: about two per pixel of the
/// plot's width, so the line looks as it would with every sample.
const DECIMATE_BUCKETS: usize = 1400;

/// A line of many points (a trace at every step: 14 000 samples of a
/// 1.4 s crash) thinned for drawing: per time bucket of `t0`..`t1`, its
/// first, lowest, highest and last points in time order, so every peak and
/// trough is drawn at its value and the SVG stays a few hundred kB. Lines
/// of at most four points per bucket are kept whole.
fn decimate(run: Vec<(f64, f64)>, t0: f64, t1: f64, buckets: usize) -> Vec<(f64, f64)> {
    if run.len() <= 4 * buckets || t1 <= t0 {
        return run;
    }
    let bucket = |t: f64| (((t - t0) / (t1 - t0) * buckets as f64) as usize).min(buckets - 1);
    let mut out = Vec::with_capacity(4 * buckets);
    let mut start = 0;
    while start < run.len() {
        let b = bucket(run[start].0);
        let mut end = start + 1;
        while end < run.len() && bucket(run[end].0) == b {
            end += 1;
        }
        let part = &run[start..end];
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in part.iter().enumerate() {
            if p.1 < part[lo].1 {
                lo = i;
            }
            if p.1 > part[hi].1 {
                hi = i;
            }
        }
        let mut keep = [0, lo, hi, part.len() - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for i in keep {
            if i != last {
                out.push(part[i]);
                last = i;
            }
        }
        start = end;
    }
    out
}

/// A vertical dashed line at `t` from `y0` to `y1`, as dash segments.
fn dashed_vertical(t: f64, y0: f64, y1: f64) -> Vec<Vec<(f64, f64)>> {
    const DASHES: usize = 40;
    let step = (y1 - y0) / DASHES as f64;
    (0..DASHES)
        .step_by(2)
        .map(|d| vec![(t, y0 + d as f64 * step), (t, y0 + (d as f64 + 1.0) * step)])
        .collect()
}

/// A panel's legend in the column beside it: a line swatch and the name
/// per series, then (beside the top panel) the numbered markers.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    markers: &[&Marker],
) -> Result<(), PlotError> {
    let font = ("sans-serif", 14).into_font();
    let mut y = 16i32;
    for (s, (name, _)) in panel.series.iter().enumerate() {
        let style = COLOURS[s % COLOURS.len()].stroke_width(2);
        area.draw(&PathElement::new(vec![(8, y), (32, y)], style))
            .map_err(draw_err)?;
        area.draw(&Text::new(name.as_str(), (40, y - 7), font.clone()))
            .map_err(draw_err)?;
        y += 20;
    }
    if !markers.is_empty() {
        y += 8;
        let marker_font = ("sans-serif", 13).into_font().color(&MARKER_COLOUR);
        for (i, m) in markers.iter().enumerate() {
            let text = format!(
                "{} {} s: {}",
                i + 1,
                crate::html::tick(round_time(m.time_s)),
                m.label
            );
            // Long labels wrap at a word onto a second line.
            let (first, rest) = wrap(&text, 34);
            area.draw(&Text::new(first, (8, y - 7), marker_font.clone()))
                .map_err(draw_err)?;
            y += 17;
            if let Some(rest) = rest {
                area.draw(&Text::new(
                    format!("   {rest}"),
                    (8, y - 7),
                    marker_font.clone(),
                ))
                .map_err(draw_err)?;
                y += 17;
            }
        }
    }
    Ok(())
}

/// A time to the 0.1 ms, as events are read.
fn round_time(t_s: f64) -> f64 {
    (t_s * 1e4).round() / 1e4
}

/// `text` split at the last space before `width` characters, if longer.
fn wrap(text: &str, width: usize) -> (String, Option<String>) {
    if text.chars().count() <= width {
        return (text.to_string(), None);
    }
    let cut: String = text.chars().take(width).collect();
    match cut.rfind(' ') {
        Some(at) if at > 0 => (text[..at].to_string(), Some(text[at + 1..].to_string())),
        _ => (cut.clone(), Some(text[cut.len()..].to_string())),
    }
}

/// Plots a histogram of `values` with `bins` equal-width bins over the range
/// of the finite values and writes the SVG to `path`. Non-finite values are
/// excluded and their number given in the caption.
pub fn histogram_svg(
    path: &Path,
    title: &str,
    x_label: &str,
    values: &[f64],
    bins: usize,
) -> Result<(), PlotError> {
    if bins == 0 {
        return Err(PlotError::Input("histogram needs at least one bin".into()));
    }
    let svg = render_histogram(title, x_label, values, bins)?;
    write_svg(path, &svg)
}

fn render_histogram(
    title: &str,
    x_label: &str,
    values: &[f64],
    bins: usize,
) -> Result<String, PlotError> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let excluded = values.len() - finite.len();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    // A constant sample gets a unit-wide (or 10 %-wide) range around it.
    let (lo, hi) = if lo > hi {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        let half = if lo != 0.0 { 0.05 * lo.abs() } else { 0.5 };
        (lo - half, lo + half)
    };
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0u64; bins];
    for &v in &finite {
        // The top edge belongs to the last bin.
        let i = (((v - lo) / width) as usize).min(bins - 1);
        counts[i] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(0).max(1) as f64 * 1.05;
    let caption = if excluded > 0 {
        format!(
            "{title} (n = {}, {excluded} non-finite excluded)",
            finite.len()
        )
    } else {
        format!("{title} (n = {})", finite.len())
    };

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(lo..hi, 0.0..top)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc("count")
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(draw_err)?;
        let fill = COLOURS[0].mix(0.7).filled();
        chart
            .draw_series(
                counts
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| **c > 0)
                    .map(|(i, &c)| {
                        let x0 = lo + i as f64 * width;
                        Rectangle::new([(x0, 0.0), (x0 + width, c as f64)], fill)
                    }),
            )
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::output::names_in as files_in;

    #[test]
    fn trace_writes_valid_svg() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trace.svg");
        let t: Vec<f64> = (0..300).map(|i| i as f64 * 1e-3).collect();
        let mut accel: Vec<f64> = t.iter().map(|t| 40.0 * (t * 30.0).sin().abs()).collect();
        accel[150] = f64::NAN; // breaks the line, must not break the plot
        let panels = vec![
            Panel {
                y_label: "head acceleration (g)".into(),
                series: vec![("head_accel".into(), accel)],
            },
            Panel {
                y_label: "excursion (m)".into(),
                series: vec![
                    ("head_x".into(), t.iter().map(|t| 2.0 * t).collect()),
                    ("knee_x".into(), t.iter().map(|t| t * t).collect()),
                    ("all_nan".into(), vec![f64::NAN; t.len()]),
                ],
            },
        ];
        plot_trace_svg(&path, "scenario 17 & co", &t, &panels, &[]).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..60]);
        assert!(svg.trim_end().ends_with("</svg>"));
        for s in [
            "head_accel",
            "head_x",
            "knee_x",
            "all_nan",
            "time (s)",
            "excursion (m)",
        ] {
            assert!(svg.contains(s), "missing {s}");
        }
        assert!(svg.contains("scenario 17 &amp; co"));
        assert!(!svg.contains("NaN"));
        assert_eq!(files_in(dir.path()), vec!["trace.svg"]);
        #[cfg(unix)]
        {
            // The mode of a plain file (0666 less the umask), not 0600.
            use std::os::unix::fs::PermissionsExt;
            let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
            let plain = tempfile::tempdir().unwrap();
            let plain = plain.path().join("plain");
            std::fs::File::create(&plain).unwrap();
            assert_eq!(mode(&path), mode(&plain));
        }
        // Overwrites in place.
        plot_trace_svg(&path, "again", &t, &panels[..1], &[]).unwrap();
        assert!(std::fs::read_to_string(&path).unwrap().contains("again"));
        assert_eq!(files_in(dir.path()), vec!["trace.svg"]);
    }

    /// The texts of an SVG with their x positions.
    fn texts(svg: &str) -> Vec<(f64, String)> {
        svg.split("<text ")
            .skip(1)
            .map(|t| {
                let x = t.split("x=\"").nth(1).unwrap().split('"').next().unwrap();
                let body = t.split('>').nth(1).unwrap().split('<').next().unwrap();
                (x.parse().unwrap(), body.trim().to_string())
            })
            .collect()
    }

    #[test]
    fn trace_marks_events_with_plain_ticks_and_legends_beside_the_data() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("trace.svg");
        // A trace from the first step (not 0) to 0.9 s with values in the
        // tens of thousands, as a contact force is.
        let t: Vec<f64> = (1..=900).map(|i| i as f64 * 1e-3).collect();
        let force: Vec<f64> = t.iter().map(|t| 25_000.0 * (t * 3.0).sin().abs()).collect();
        let panels = vec![Panel {
            y_label: "contact force (N)".into(),
            series: vec![("obstacle_force_n".into(), force)],
        }];
        let markers = vec![
            Marker {
                time_s: 0.2203,
                label: "first contact: knee on the table".into(),
            },
            Marker {
                time_s: 0.3329,
                label: "head acceleration peak: 64.2 g".into(),
            },
            Marker {
                time_s: 7.0,
                label: "after the trace: not drawn".into(),
            },
        ];
        plot_trace_svg(&path, "t", &t, &panels, &markers).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let texts = texts(&svg);
        let legend_x = f64::from(WIDTH - LEGEND_WIDTH);
        let find = |s: &str| {
            texts
                .iter()
                .find(|(_, t)| t.contains(s))
                .unwrap_or_else(|| panic!("no text {s:?} in {texts:?}"))
        };
        // Legends and the event list sit in the column beside the data.
        assert!(find("obstacle_force_n").0 > legend_x);
        assert!(find("0.2203 s: first contact").0 > legend_x);
        assert!(find("0.3329 s: head acceleration").0 > legend_x);
        assert!(!svg.contains("after the trace"));
        // Numbered at the lines, inside the plot.
        let numbers: Vec<f64> = texts
            .iter()
            .filter(|(_, t)| t == "1" || t == "2")
            .map(|(x, _)| *x)
            .collect();
        assert_eq!(numbers.len(), 2, "{texts:?}");
        assert!(numbers.iter().all(|x| *x < legend_x));
        // Ticks as people write them: no "25000.0", and time from 0.
        let ticks: Vec<&str> = texts.iter().map(|(_, t)| t.as_str()).collect();
        assert!(ticks.contains(&"0") && ticks.contains(&"0.2"), "{ticks:?}");
        assert!(
            ticks.iter().any(|t| *t == "20000" || *t == "25000"),
            "{ticks:?}"
        );
        assert!(!ticks.iter().any(|t| t.ends_with(".0")), "{ticks:?}");
    }

    #[test]
    fn a_long_trace_is_thinned_for_drawing_keeping_its_extremes_in_order() {
        // 100 000 samples of a fast oscillation with one sharp spike and
        // one sharp trough.
        let n = 100_000;
        let run: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = i as f64 * 1e-5;
                let y = match i {
                    31_415 => 90.0,
                    77_777 => -50.0,
                    _ => (t * 2000.0).sin(),
                };
                (t, y)
            })
            .collect();
        let (t0, t1) = (0.0, run[n - 1].0);
        let thin = decimate(run.clone(), t0, t1, 1400);
        assert!(
            thin.len() <= 4 * 1400 && thin.len() > 1400,
            "{}",
            thin.len()
        );
        // The ends, the spike and the trough are kept exactly, and time
        // still increases.
        assert_eq!(thin[0], run[0]);
        assert_eq!(*thin.last().unwrap(), run[n - 1]);
        assert!(thin.contains(&run[31_415]) && thin.contains(&run[77_777]));
        assert!(thin.windows(2).all(|w| w[0].0 < w[1].0));
        // No stretch of time is left out: consecutive kept points are at
        // most two buckets apart.
        let max_gap = thin.windows(2).map(|w| w[1].0 - w[0].0).fold(0.0, f64::max);
        assert!(max_gap <= 2.0 * (t1 - t0) / 1400.0, "{max_gap}");
        // A short line is drawn whole.
        let short: Vec<(f64, f64)> = run[..3000].to_vec();
        assert_eq!(decimate(short.clone(), t0, t1, 1400), short);
        // The plot of the long trace stays small.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("long.svg");
        let t: Vec<f64> = run.iter().map(|p| p.0).collect();
        let panels = vec![Panel {
            y_label: "y".into(),
            series: vec![("y".into(), run.iter().map(|p| p.1).collect())],
        }];
        plot_trace_svg(&path, "long", &t, &panels, &[]).unwrap();
        let size = std::fs::metadata(&path).unwrap().len();
        assert!(size < 400_000, "{size} bytes");
    }

    #[test]
    fn trace_rejects_bad_input_and_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.svg");
        let panels = vec![Panel {
            y_label: "x (m)".into(),
            series: vec![("short".into(), vec![1.0])],
        }];
        let err = plot_trace_svg(&path, "t", &[0.0, 1.0], &panels, &[]).unwrap_err();
        assert!(matches!(err, PlotError::Input(_)), "{err}");
        assert!(plot_trace_svg(&path, "t", &[0.0], &[], &[]).is_err());
        assert!(files_in(dir.path()).is_empty());
        let missing = dir.path().join("no/such/dir/x.svg");
        let ok_panels = vec![Panel {
            y_label: "x (m)".into(),
            series: vec![("s".into(), vec![1.0])],
        }];
        assert!(matches!(
            plot_trace_svg(&missing, "t", &[0.0], &ok_panels, &[]),
            Err(PlotError::Io { .. })
        ));
    }

    #[test]
    fn histogram_writes_valid_svg() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("hist.svg");
        let mut values: Vec<f64> = (0..1000).map(|i| ((i * 37) % 101) as f64 * 0.01).collect();
        values.push(f64::NAN);
        histogram_svg(&path, "hic15", "HIC15 (-)", &values, 20).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("HIC15 (-)") && svg.contains("count"));
        assert!(svg.contains("n = 1000, 1 non-finite excluded"));
        assert!(svg.contains("<rect"));
        // Degenerate inputs still plot.
        histogram_svg(&path, "const", "x", &[2.0; 10], 5).unwrap();
        histogram_svg(&path, "empty", "x", &[], 5).unwrap();
        assert!(histogram_svg(&path, "no bins", "x", &[1.0], 0).is_err());
        assert_eq!(files_in(dir.path()), vec!["hist.svg"]);
    }
}
