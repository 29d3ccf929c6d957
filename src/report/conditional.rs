//! Conditional views (issue 15, item 2): how each headline output and event
//! depends on each factor, read from the run's own rows.
//!
//! * Per factor, its rows in classes: one per value for a choice or a
//!   true/false factor, ten of equal count (deciles of its sampled values)
//!   for a real one.
//! * Per class: the headline outputs' median and 95th percentile, and each
//!   event's probability with its Wilson 95 % interval.
//! * Tables by category for the choice and true/false factors, and for
//!   each pair of them a grid (the restraint matrix's tie-downs × lap belt:
//!   head excursion p50 / p95 and P(event) in each cell), so that a pooled
//!   histogram does not hide what each design does.
//!
//! The rows are those the report's ranking uses ([`super::RANK_ROWS`]).

use std::fmt::Write as _;

use plotters::prelude::*;

use super::{
    COLOURS, Columns, Result, SmallAxes, axis_label, draw_err, esc, figure, fmt, padded,
    small_chart, varies, x_range,
};
use crate::ranking::Ranking;
use crate::sampling::dist::Distribution;
use crate::sampling::space::Space;
use crate::stats::{Proportion, Z95};

/// Classes of a real factor.
const REAL_CLASSES: usize = 10;
/// The fewest rows a class needs to be shown.
const MIN_CLASS_ROWS: usize = 5;

/// One class of a factor's rows.
struct Class {
    /// For people: the value, or the range of values.
    label: String,
    /// Where it sits on the chart's x axis: the category's index, or the
    /// median of the class's values.
    x: f64,
    rows: Vec<usize>,
}

/// A factor's classes, and its category labels if it has them.
fn classes(x: &[f64], dist: &Distribution) -> (Vec<Class>, Option<Vec<String>>) {
    let labels = match dist {
        Distribution::Choice { values, .. } => Some(values.clone()),
        Distribution::Bernoulli { .. } => Some(vec!["false".into(), "true".into()]),
        _ => None,
    };
    if let Some(labels) = labels {
        let classes = labels
            .iter()
            .enumerate()
            .map(|(i, l)| Class {
                label: l.clone(),
                x: i as f64,
                rows: (0..x.len()).filter(|&r| x[r] == i as f64).collect(),
            })
            .collect();
        return (classes, Some(labels));
    }
    let mut order: Vec<usize> = (0..x.len()).filter(|&r| x[r].is_finite()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let n = order.len();
    let m = REAL_CLASSES.min(n / MIN_CLASS_ROWS.max(1)).max(1);
    let classes = (0..m)
        .map(|c| {
            let part = &order[c * n / m..(c + 1) * n / m];
            let lo = part.first().map_or(f64::NAN, |&r| x[r]);
            let hi = part.last().map_or(f64::NAN, |&r| x[r]);
            Class {
                label: format!("{} to {}", fmt(lo), fmt(hi)),
                x: part.get(part.len() / 2).map_or(f64::NAN, |&r| x[r]),
                rows: part.to_vec(),
            }
        })
        .collect();
    (classes, None)
}

/// The median and 95th percentile of an output over some rows (NaN when
/// none has a value).
fn p50_p95(y: &[f64], rows: &[usize]) -> (f64, f64, usize) {
    let mut v: Vec<f64> = rows
        .iter()
        .map(|&r| y[r])
        .filter(|v| v.is_finite())
        .collect();
    if v.is_empty() {
        return (f64::NAN, f64::NAN, 0);
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| crate::sensitivity::sorted_quantile(&v, p);
    (q(0.5), q(0.95), v.len())
}

/// An event's proportion over some rows (cells that are not 0 or 1 left out).
fn proportion(y: &[f64], rows: &[usize]) -> Proportion {
    let mut p = Proportion::default();
    for &r in rows {
        if y[r] == 0.0 || y[r] == 1.0 {
            p.push(y[r] == 1.0);
        }
    }
    p
}

fn p_text(p: &Proportion) -> String {
    if p.n == 0 {
        return "–".into();
    }
    let (lo, hi) = p.wilson_interval(Z95);
    format!("{} [{}, {}]", fmt(p.p()), fmt(lo), fmt(hi))
}

/// One class on a chart: x, the value and, for a probability, its
/// interval.
type Point = (f64, f64, Option<(f64, f64)>);

/// What one chart draws: a named series of points per class.
struct Series {
    name: &'static str,
    points: Vec<Point>,
}

fn conditional_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    categories: Option<&[String]>,
    series: &[Series],
    probability: bool,
) -> Result<String> {
    let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let axes = SmallAxes {
        title,
        x_label,
        y_label,
        categories,
        x: x_range(categories, xs),
        y: if probability {
            (0.0, 1.0)
        } else {
            padded(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)))
        },
    };
    let legend = series.len() > 1 && categories.is_none();
    small_chart(280, &axes, legend, |chart| {
        for (k, s) in series.iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|p| (p.0, p.1))
                .collect();
            for p in &s.points {
                if let Some((lo, hi)) = p.2 {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(p.0, lo), (p.0, hi)],
                            colour.stroke_width(2),
                        )))
                        .map_err(draw_err)?;
                }
            }
            if categories.is_none() {
                chart
                    .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                    .map_err(draw_err)?
                    .label(s.name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2))
                    });
            }
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(draw_err)?;
        }
        Ok(())
    })
}

/// The factors in the order the ranking puts them for `output` (S1, rank 1
/// first), else in the study's order.
fn factor_order(space: &Space, ranking: Option<&Ranking>, output: &str) -> Vec<usize> {
    let ranked = ranking
        .and_then(|r| r.outputs.iter().find(|o| o.output == output))
        .and_then(|o| o.main())
        .map(|m| {
            m.order()
                .into_iter()
                .filter_map(|i| space.factors.iter().position(|f| f.name == m.labels[i]))
                .collect::<Vec<_>>()
        });
    match ranked {
        Some(v) if v.len() == space.factors.len() => v,
        _ => (0..space.factors.len()).collect(),
    }
}

/// The section: charts per output and factor, tables by category, grids of
/// pairs of categories. `quantities` and `events` are the headline outputs
/// among the columns.
pub(super) fn section(
    h: &mut String,
    cols: &Columns,
    space: &Space,
    quantities: &[String],
    events: &[String],
    ranking: Option<&Ranking>,
) -> Result<()> {
    let column = |name: &str| cols.index(name).map(|i| cols.ranked[i].as_slice());
    let Some(first) = space.factors.first().and_then(|f| column(&f.name)) else {
        return Ok(());
    };
    let rows = first.len();
    if rows == 0 || (quantities.is_empty() && events.is_empty()) {
        return Ok(());
    }
    let factor_classes: Vec<(Vec<Class>, Option<Vec<String>>)> = space
        .factors
        .iter()
        .map(|f| classes(column(&f.name).unwrap_or(&[]), &f.dist))
        .collect();
    let _ = writeln!(
        h,
        "<h2>How the outputs depend on each factor</h2>\n<p>Over the {rows} ok rows the ranking uses: a real factor's rows in {REAL_CLASSES} classes of equal count (its deciles), a choice or true/false factor's by value. Each output's median and 95th percentile per class, and each event's probability with its Wilson 95 % interval (whiskers). Factors in the order the ranking puts them for that output; a class of fewer than {MIN_CLASS_ROWS} rows is left out.</p>"
    );
    let chart = |output: &str, f: usize, probability: bool| -> Result<String> {
        let y = column(output).unwrap_or(&[]);
        let (cls, labels) = &factor_classes[f];
        let points = |which: usize| -> Vec<Point> {
            cls.iter()
                .filter(|c| c.rows.len() >= MIN_CLASS_ROWS)
                .map(|c| {
                    if probability {
                        let p = proportion(y, &c.rows);
                        let (lo, hi) = p.wilson_interval(Z95);
                        (c.x, p.p(), Some((lo, hi)))
                    } else {
                        let (p50, p95, _) = p50_p95(y, &c.rows);
                        (c.x, if which == 0 { p50 } else { p95 }, None)
                    }
                })
                .collect()
        };
        let series = if probability {
            vec![Series {
                name: "P",
                points: points(0),
            }]
        } else {
            vec![
                Series {
                    name: "median",
                    points: points(0),
                },
                Series {
                    name: "95th percentile",
                    points: points(1),
                },
            ]
        };
        let name = &space.factors[f].name;
        conditional_svg(
            &format!("{output} against {name}"),
            &axis_label(name),
            &if probability {
                format!("P({output})")
            } else {
                axis_label(output)
            },
            labels.as_deref(),
            &series,
            probability,
        )
    };
    for (output, probability) in quantities
        .iter()
        .map(|o| (o, false))
        .chain(events.iter().map(|o| (o, true)))
    {
        let order = factor_order(space, ranking, output);
        let _ = writeln!(
            h,
            "<h3>{}</h3>\n<div class=\"grid3\">",
            esc(&axis_label(output))
        );
        for &f in order.iter().take(3) {
            h.push_str(&figure(chart(output, f, probability)?));
        }
        h.push_str("</div>\n");
        if order.len() > 3 {
            let _ = writeln!(
                h,
                "<details><summary>the other {} factors</summary><div class=\"grid3\">",
                order.len() - 3
            );
            for &f in &order[3..] {
                h.push_str(&figure(chart(output, f, probability)?));
            }
            h.push_str("</div></details>\n");
        }
    }
    // Tables by category, then grids of pairs of categorical factors.
    let categorical: Vec<usize> = (0..space.factors.len())
        .filter(|&f| factor_classes[f].1.is_some())
        .collect();
    if categorical.is_empty() {
        return Ok(());
    }
    let shown_q: Vec<&String> = quantities.iter().take(3).collect();
    h.push_str("<h3>By category</h3>\n");
    for &f in &categorical {
        let name = &space.factors[f].name;
        let _ = write!(
            h,
            "<table><tr><th><code>{}</code></th><th>rows</th>",
            esc(name)
        );
        for q in &shown_q {
            let _ = write!(h, "<th><code>{}</code> p50 / p95</th>", esc(q));
        }
        for e in events {
            let _ = write!(h, "<th>P(<code>{}</code>) [95 %]</th>", esc(e));
        }
        h.push_str("</tr>\n");
        for c in &factor_classes[f].0 {
            let _ = write!(
                h,
                "<tr><td><code>{}</code></td><td class=\"n\">{}</td>",
                esc(&c.label),
                c.rows.len()
            );
            for q in &shown_q {
                let (p50, p95, _) = p50_p95(column(q).unwrap_or(&[]), &c.rows);
                let _ = write!(h, "<td class=\"n\">{} / {}</td>", fmt(p50), fmt(p95));
            }
            for e in events {
                let p = proportion(column(e).unwrap_or(&[]), &c.rows);
                let _ = write!(h, "<td class=\"n\">{}</td>", p_text(&p));
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table>\n");
    }
    // The grid's cells: the first headline output's p50 / p95 and the
    // probability of the first event that happens at all.
    let q = quantities.first();
    let e = events.iter().find(|e| column(e).is_some_and(varies));
    for (i, &a) in categorical.iter().enumerate() {
        for &b in &categorical[i + 1..] {
            let (na, nb) = (&space.factors[a].name, &space.factors[b].name);
            let _ = write!(
                h,
                "<h3>{} × {}</h3>\n<p class=\"note\">Each cell: rows{}{}.</p>\n<table><tr><th><code>{}</code> \\ <code>{}</code></th>",
                esc(na),
                esc(nb),
                q.map_or(String::new(), |q| format!(", {} p50 / p95", esc(q))),
                e.map_or(String::new(), |e| format!(", P({}) [95 %]", esc(e))),
                esc(na),
                esc(nb)
            );
            for cb in &factor_classes[b].0 {
                let _ = write!(h, "<th><code>{}</code></th>", esc(&cb.label));
            }
            h.push_str("</tr>\n");
            for ca in &factor_classes[a].0 {
                let _ = write!(h, "<tr><th><code>{}</code></th>", esc(&ca.label));
                for cb in &factor_classes[b].0 {
                    let cell: Vec<usize> = ca
                        .rows
                        .iter()
                        .copied()
                        .filter(|r| cb.rows.binary_search(r).is_ok())
                        .collect();
                    let mut text = format!("{}", cell.len());
                    if let Some(q) = q {
                        let (p50, p95, _) = p50_p95(column(q).unwrap_or(&[]), &cell);
                        let _ = write!(text, "; {} / {}", fmt(p50), fmt(p95));
                    }
                    if let Some(e) = e {
                        let _ = write!(
                            text,
                            "; {}",
                            p_text(&proportion(column(e).unwrap_or(&[]), &cell))
                        );
                    }
                    let _ = write!(h, "<td class=\"n\">{text}</td>");
                }
                h.push_str("</tr>\n");
            }
            h.push_str("</table>\n");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_factors_fall_in_deciles_and_categories_by_value() {
        let x: Vec<f64> = (0..100).map(|i| f64::from((i * 37) % 100)).collect();
        let (c, labels) = classes(
            &x,
            &Distribution::Uniform {
                min: 0.0,
                max: 100.0,
            },
        );
        assert!(labels.is_none());
        assert_eq!(c.len(), 10);
        for (k, class) in c.iter().enumerate() {
            assert_eq!(class.rows.len(), 10);
            assert!(
                class
                    .rows
                    .iter()
                    .all(|&r| (x[r] / 10.0).floor() as usize == k)
            );
        }
        let b: Vec<f64> = (0..9).map(|i| f64::from(i % 3 == 0)).collect();
        let (c, labels) = classes(&b, &Distribution::Bernoulli { p: 0.5 });
        assert_eq!(labels.unwrap(), ["false", "true"]);
        assert_eq!(c[1].rows, [0, 3, 6]);
        assert_eq!(c[0].rows.len(), 6);
    }

    #[test]
    fn class_statistics_are_the_rows_own() {
        let y: Vec<f64> = (1..=100).map(f64::from).collect();
        let rows: Vec<usize> = (0..100).collect();
        let (p50, p95, n) = p50_p95(&y, &rows);
        assert_eq!((p50, n), (50.5, 100));
        assert!((p95 - 95.05).abs() < 1e-9);
        let e = [1.0, 0.0, 1.0, f64::NAN];
        let p = proportion(&e, &[0, 1, 2, 3]);
        assert_eq!((p.successes, p.n), (2, 3));
    }
}
