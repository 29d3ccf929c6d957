//! Design-space maps (issue 15, item 3): for two parameters a study names
//! (`[report] maps = [["obstacle_distance_m", "tilt_deg"]]`), each event's
//! probability, and the 95th percentile of each real output given a limit,
//! over a grid of the two, with the contour where it crosses its limit
//! (`[report] limits`; an event's is P = 5 % unless given), so that a
//! designer reads off the region that keeps below it.
//!
//! The grid is [`CELLS`] × [`CELLS`] equal-width cells over the values the
//! rows have; a cell of fewer than [`MIN_CELL_ROWS`] rows is left blank
//! (grey). The contour is traced by marching squares through the cells'
//! centres, linear between neighbours; it marks where the estimate
//! crosses the limit, each cell's estimate carrying its own sampling
//! error (shown beside as the cells' row counts).

use std::fmt::Write as _;

use plotters::prelude::*;
use serde_json::Value;

use super::{Columns, Result, axis_label, draw_err, esc, figure, fmt, tick, varies};
use crate::sampling::space::Space;
use crate::study::DEFAULT_EVENT_LIMIT;

/// Cells per axis.
pub const CELLS: usize = 10;
/// The fewest rows a cell needs to be drawn.
pub const MIN_CELL_ROWS: usize = 5;

/// Pairs of parameters to map (x, y).
type Pairs = Vec<(String, String)>;
/// Outputs and their limits.
type Limits = Vec<(String, f64)>;

/// The maps and limits of summary.json's `report` object.
pub(super) fn requested(s: &Value) -> (Pairs, Limits) {
    let maps = s
        .pointer("/report/maps")
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|p| {
                    let p = p.as_array()?;
                    Some((
                        p.first()?.as_str()?.to_string(),
                        p.get(1)?.as_str()?.to_string(),
                    ))
                })
                .collect()
        })
        .unwrap_or_default();
    let limits = s
        .pointer("/report/limits")
        .and_then(Value::as_object)
        .map(|m| {
            m.iter()
                .filter_map(|(k, v)| Some((k.clone(), v.as_f64()?)))
                .collect()
        })
        .unwrap_or_default();
    (maps, limits)
}

/// One output's map: per cell (x-major) its value and row count.
struct Map {
    values: Vec<f64>,
    counts: Vec<usize>,
}

/// The cell of `v` on an axis from `lo` to `hi`.
fn cell_of(v: f64, lo: f64, hi: f64) -> Option<usize> {
    if !v.is_finite() {
        return None;
    }
    let w = (hi - lo) / CELLS as f64;
    Some((((v - lo) / w) as usize).min(CELLS - 1))
}

fn make_map(
    x: &[f64],
    y: &[f64],
    out: &[f64],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    probability: bool,
) -> Map {
    let mut cells: Vec<Vec<f64>> = vec![Vec::new(); CELLS * CELLS];
    for r in 0..out.len() {
        if let (Some(i), Some(j)) = (cell_of(x[r], x0, x1), cell_of(y[r], y0, y1))
            && out[r].is_finite()
        {
            cells[i * CELLS + j].push(out[r]);
        }
    }
    let counts = cells.iter().map(Vec::len).collect();
    let values = cells
        .into_iter()
        .map(|mut c| {
            if c.len() < MIN_CELL_ROWS {
                f64::NAN
            } else if probability {
                c.iter().filter(|&&v| v == 1.0).count() as f64 / c.len() as f64
            } else {
                c.sort_by(f64::total_cmp);
                crate::sensitivity::sorted_quantile(&c, 0.95)
            }
        })
        .collect();
    Map { values, counts }
}

/// The contour of `values` (x-major, at the cells' centres `xc`, `yc`) at
/// `level`, as segments, by marching squares.
pub(super) fn contour(values: &[f64], xc: &[f64], yc: &[f64], level: f64) -> Vec<[(f64, f64); 2]> {
    let (nx, ny) = (xc.len(), yc.len());
    let v = |i: usize, j: usize| values[i * ny + j];
    let mut segments = Vec::new();
    for i in 0..nx.saturating_sub(1) {
        for j in 0..ny.saturating_sub(1) {
            // The square's corners in order round it, with their points.
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let vals = corners.map(|(a, b)| v(a, b));
            if vals.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let mut crossings = Vec::new();
            for k in 0..4 {
                let (a, b) = (k, (k + 1) % 4);
                let (va, vb) = (vals[a], vals[b]);
                if (va >= level) != (vb >= level) {
                    let t = (level - va) / (vb - va);
                    let (pa, pb) = (corners[a], corners[b]);
                    let p = |c: (usize, usize)| (xc[c.0], yc[c.1]);
                    let (qa, qb) = (p(pa), p(pb));
                    crossings.push((qa.0 + t * (qb.0 - qa.0), qa.1 + t * (qb.1 - qa.1)));
                }
            }
            // Two crossings: one segment; four (a saddle): two, pairing
            // each crossing with the next round the square.
            for pair in crossings.chunks_exact(2) {
                segments.push([pair[0], pair[1]]);
            }
        }
    }
    segments
}

/// A pale-to-dark colour for `t` in [0, 1] (yellow to dark red).
fn shade(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + t * (b - a)).round() as u8;
    RGBColor(lerp(255.0, 140.0), lerp(247.0, 20.0), lerp(200.0, 30.0))
}

#[allow(clippy::too_many_arguments)]
fn map_svg(
    title: &str,
    x_name: &str,
    y_name: &str,
    map: &Map,
    xr: (f64, f64),
    yr: (f64, f64),
    colour_range: (f64, f64),
    segments: &[[(f64, f64); 2]],
) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (520, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 14))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(58)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(axis_label(x_name))
            .y_desc(axis_label(y_name))
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .label_style(("sans-serif", 11))
            .axis_desc_style(("sans-serif", 12))
            .draw()
            .map_err(draw_err)?;
        let (wx, wy) = ((xr.1 - xr.0) / CELLS as f64, (yr.1 - yr.0) / CELLS as f64);
        let (c0, c1) = colour_range;
        for i in 0..CELLS {
            for j in 0..CELLS {
                let v = map.values[i * CELLS + j];
                let colour = if v.is_finite() {
                    shade(if c1 > c0 { (v - c0) / (c1 - c0) } else { 0.5 })
                } else {
                    RGBColor(225, 225, 225)
                };
                let (xa, ya) = (xr.0 + i as f64 * wx, yr.0 + j as f64 * wy);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(xa, ya), (xa + wx, ya + wy)],
                        colour.filled(),
                    )))
                    .map_err(draw_err)?;
            }
        }
        chart
            .draw_series(
                segments
                    .iter()
                    .map(|s| PathElement::new(vec![s[0], s[1]], BLACK.stroke_width(3))),
            )
            .map_err(draw_err)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// The section, if the study asked for maps.
pub(super) fn section(
    h: &mut String,
    s: &Value,
    cols: &Columns,
    space: &Space,
    events: &[String],
) -> Result<()> {
    let (maps, limits) = requested(s);
    if maps.is_empty() {
        return Ok(());
    }
    let column = |name: &str| {
        cols.index(name)
            .map(|i| cols.ranked[i].as_slice())
            .filter(|c| !c.is_empty())
    };
    let limit_of = |name: &str| limits.iter().find(|(n, _)| n == name).map(|l| l.1);
    // Events that happen in some rows and not in all; real outputs with a
    // limit (their 95th percentile).
    let mapped: Vec<(String, bool, f64)> = events
        .iter()
        .filter(|e| column(e).is_some_and(varies))
        .map(|e| (e.clone(), true, limit_of(e).unwrap_or(DEFAULT_EVENT_LIMIT)))
        .chain(limits.iter().filter_map(|(name, l)| {
            let real = !events.contains(name) && column(name).is_some();
            real.then(|| (name.clone(), false, *l))
        }))
        .collect();
    let rows = space
        .factors
        .first()
        .and_then(|f| column(&f.name))
        .map_or(0, <[f64]>::len);
    let _ = writeln!(
        h,
        "<h2>Design-space maps</h2>\n<p>Over the {rows} ok rows the ranking uses, on a {CELLS} × {CELLS} grid of the two parameters: each event's probability, and the 95th percentile of each output given a limit in <code>[report] limits</code>; paler is lower. The black line is where the map crosses its limit (an event's is P = {} unless the study gives one): the side where the map is paler keeps below it. Grey cells have fewer than {MIN_CELL_ROWS} rows. {}</p>",
        tick(DEFAULT_EVENT_LIMIT),
        if !limits.is_empty() {
            ""
        } else {
            "Name an output and its limit in [report] limits (e.g. head_excursion_m = 0.6) to map its 95th percentile too."
        }
    );
    if mapped.is_empty() {
        h.push_str("<p class=\"note\">No event happens in some rows and not in others, and no output has a limit: nothing to map.</p>\n");
        return Ok(());
    }
    for (xn, yn) in &maps {
        let (Some(x), Some(y)) = (column(xn), column(yn)) else {
            let _ = writeln!(
                h,
                "<p class=\"warn\">No map of {} × {}: the rows do not hold both.</p>",
                esc(xn),
                esc(yn)
            );
            continue;
        };
        let range = |c: &[f64]| super::min_max(c.iter().copied());
        let (xr, yr) = (range(x), range(y));
        if !(xr.1 > xr.0 && yr.1 > yr.0) {
            continue;
        }
        let centres = |r: (f64, f64)| -> Vec<f64> {
            (0..CELLS)
                .map(|i| r.0 + (i as f64 + 0.5) * (r.1 - r.0) / CELLS as f64)
                .collect()
        };
        let (xc, yc) = (centres(xr), centres(yr));
        let _ = writeln!(
            h,
            "<h3>{} × {}</h3>\n<div class=\"grid\">",
            esc(xn),
            esc(yn)
        );
        let mut notes = Vec::new();
        for (name, probability, limit) in &mapped {
            let Some(out) = column(name) else { continue };
            let map = make_map(x, y, out, xr, yr, *probability);
            let finite: Vec<f64> = map
                .values
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            let colour_range = if *probability {
                (0.0, 1.0)
            } else {
                super::min_max(finite.iter().copied())
            };
            let segments = contour(&map.values, &xc, &yc, *limit);
            let below = finite.iter().filter(|&&v| v < *limit).count();
            let what = if *probability {
                format!("P({name})")
            } else {
                format!("{name} p95")
            };
            let title = format!("{what}; line: {what} = {}", tick(*limit));
            h.push_str(&figure(map_svg(
                &title,
                xn,
                yn,
                &map,
                xr,
                yr,
                colour_range,
                &segments,
            )?));
            notes.push(format!(
                "{}: {} of {} cells below {} ({} to {} over the cells; fewest rows in a drawn cell {})",
                esc(&what),
                below,
                finite.len(),
                tick(*limit),
                fmt(colour_range.0),
                fmt(colour_range.1),
                map.counts
                    .iter()
                    .filter(|&&n| n >= MIN_CELL_ROWS)
                    .min()
                    .map_or("–".into(), |n| n.to_string())
            ));
        }
        h.push_str("</div>\n<ul class=\"note\">\n");
        for n in notes {
            let _ = writeln!(h, "<li>{n}</li>");
        }
        h.push_str("</ul>\n");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_contour_of_a_plane_is_its_level_line() {
        // v = x + y on a 10 × 10 lattice of centres 0.5, 1.5, …: the level
        // 10 line is x + y = 10, and every segment lies on it.
        let c: Vec<f64> = (0..CELLS).map(|i| i as f64 + 0.5).collect();
        let values: Vec<f64> = (0..CELLS * CELLS)
            .map(|k| c[k / CELLS] + c[k % CELLS])
            .collect();
        let segs = contour(&values, &c, &c, 10.0);
        assert!(segs.len() >= CELLS - 1, "{} segments", segs.len());
        for s in &segs {
            for p in s {
                assert!((p.0 + p.1 - 10.0).abs() < 1e-9, "{p:?} off the line");
            }
        }
        // A level outside the values has no contour; a blank cell breaks
        // the squares that touch it.
        assert!(contour(&values, &c, &c, 100.0).is_empty());
        let mut holed = values.clone();
        holed[5 * CELLS + 5] = f64::NAN;
        assert!(contour(&holed, &c, &c, 10.0).len() < segs.len());
    }

    #[test]
    fn cells_hold_their_rows_and_leave_sparse_ones_blank() {
        // 100 rows on a 10 × 10 grid of x, y in [0, 10), one per cell, and
        // 400 more in the first cell: only that cell has enough rows.
        let mut x: Vec<f64> = (0..100).map(|k| f64::from(k / 10) + 0.5).collect();
        let mut y: Vec<f64> = (0..100).map(|k| f64::from(k % 10) + 0.5).collect();
        x.extend([0.1; 400]);
        y.extend([0.1; 400]);
        x.push(10.0);
        y.push(10.0);
        let out: Vec<f64> = (0..x.len()).map(|k| f64::from(k % 4 == 0)).collect();
        let m = make_map(&x, &y, &out, (0.0, 10.0), (0.0, 10.0), true);
        assert_eq!(m.counts[0], 401);
        assert_eq!(
            m.counts[CELLS * CELLS - 1],
            2,
            "the top edge falls in the last cell"
        );
        assert!(m.values[0].is_finite() && m.values[1].is_nan());
        let expected = (0..x.len())
            .filter(|&k| m.counts[0] > 0 && x[k] < 1.0 && y[k] < 1.0 && k % 4 == 0)
            .count() as f64
            / 401.0;
        assert!((m.values[0] - expected).abs() < 1e-12);
    }
}
