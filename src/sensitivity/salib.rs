//! SALib's files: its problem definition, its headerless sample files and
//! the headerless result files its `analyze` reads.
//!
//! * A problem is SALib's parameter file (`salib sample -p FILE`: a line
//!   per factor, `name lower upper [group] [dist]`, comma- or
//!   space-separated, `#` comments, `NA` for no group) or the problem dict
//!   as JSON (`{"names": [...], "bounds": [...], "groups": [...],
//!   "dists": [...]}`, the form that also holds the three- and four-value
//!   bounds of `triang` and `truncnorm`). [`Problem::space`] is the same
//!   factor space as a chairsim space file: SALib's `unif`, `norm`,
//!   `truncnorm`, `lognorm` and `triang` map to chairsim's uniform, normal,
//!   truncnormal, lognormal and triangular, and groups are ordered by their
//!   first member, as SALib orders them.
//! * A sample file is what `salib sample` writes (`np.savetxt`): one row
//!   per scenario, one column per factor in the problem's order, no header,
//!   separated by spaces (or commas, or tabs); SALib's Saltelli and Morris
//!   row orders are chairsim's ([`crate::sensitivity::samples`]), so
//!   [`Samples::table`] only adds the layout columns and the results.
//! * A result file is what SALib's `analyze -Y` reads (`np.loadtxt`): one
//!   row per scenario, no header; [`export`] writes one with a `#`
//!   comment naming its columns, which `np.loadtxt` skips.
//!
//! Written by hand: SALib's formats are a few lines of numbers, and no
//! crate reads them.

use std::path::Path;

use crate::error::{Error, Result};
use crate::sampling::space::Space;
use crate::sensitivity::design::{Block, saltelli_blocks};
use crate::sensitivity::samples::{
    OK_STATUS, STATUS_COLUMN, SampleFile, csv_error, csv_reader, find, headers,
};

/// The largest SALib file read (a sample or result file): 256 MiB of text,
/// some 15 million numbers, held as text cells while they are checked.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// SALib's problem definition.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The file it came from, for messages.
    pub file: String,
    pub names: Vec<String>,
    /// Per factor: its distribution's parameters as SALib gives them
    /// (lower and upper for `unif`; mean and sd for `norm`; …).
    pub bounds: Vec<Vec<f64>>,
    /// Per factor, its group; `None` when every factor is its own.
    pub groups: Option<Vec<String>>,
    /// Per factor, SALib's distribution name (`unif` when not given).
    pub dists: Vec<String>,
}

/// The distributions SALib names that chairsim has.
const DISTS: &str = "unif, norm, truncnorm, lognorm, triang";

impl Problem {
    /// Reads a problem: JSON if the name ends in `.json`, else SALib's
    /// parameter file.
    pub fn from_file(path: &Path) -> Result<Problem> {
        let text = crate::limits::read_input_text(path)?;
        let file = path.display().to_string();
        if path.extension().is_some_and(|x| x == "json") {
            Problem::from_json(&file, &text)
        } else {
            Problem::from_param_text(&file, &text)
        }
    }

    /// SALib's parameter file (`SALib.util.read_param_file`).
    pub fn from_param_text(file: &str, text: &str) -> Result<Problem> {
        let mut p = Problem {
            file: file.to_string(),
            names: Vec::new(),
            bounds: Vec::new(),
            groups: None,
            dists: Vec::new(),
        };
        let mut groups = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let field = format!("line {}", i + 1);
            let cells = split_cells(line);
            if !(3..=5).contains(&cells.len()) {
                return Err(Error::input(
                    file,
                    field,
                    format!(
                        "{} values; a SALib parameter line is `name lower upper [group] [dist]`",
                        cells.len()
                    ),
                ));
            }
            let number = |c: &str, what: &str| {
                c.parse::<f64>().map_err(|_| {
                    Error::input(file, &field, format!("{what} `{c}` is not a number"))
                })
            };
            p.names.push(cells[0].to_string());
            p.bounds
                .push(vec![number(cells[1], "lower")?, number(cells[2], "upper")?]);
            let group = cells.get(3).filter(|g| **g != "NA").unwrap_or(&cells[0]);
            groups.push(group.to_string());
            p.dists
                .push(cells.get(4).map_or("unif", |d| *d).to_string());
        }
        p.set_groups(groups);
        p.check()?;
        Ok(p)
    }

    /// The problem dict as JSON.
    pub fn from_json(file: &str, text: &str) -> Result<Problem> {
        let err = |field: &str, m: String| Error::input(file, field, m);
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| err("file", format!("not JSON: {e}")))?;
        let strings = |key: &str| -> Result<Option<Vec<String>>> {
            match v.get(key) {
                None | Some(serde_json::Value::Null) => Ok(None),
                Some(serde_json::Value::Array(a)) => a
                    .iter()
                    .map(|x| {
                        x.as_str()
                            .map(str::to_string)
                            .ok_or_else(|| err(key, format!("expected strings, found {x}")))
                    })
                    .collect::<Result<Vec<_>>>()
                    .map(Some),
                Some(other) => Err(err(key, format!("expected a list, found {other}"))),
            }
        };
        let names = strings("names")?
            .ok_or_else(|| err("names", "missing: the factors' names".to_string()))?;
        let bounds = match v.get("bounds") {
            Some(serde_json::Value::Array(a)) => a
                .iter()
                .map(|b| {
                    b.as_array()
                        .and_then(|b| b.iter().map(serde_json::Value::as_f64).collect())
                        .ok_or_else(|| {
                            err("bounds", format!("expected lists of numbers, found {b}"))
                        })
                })
                .collect::<Result<Vec<Vec<f64>>>>()?,
            _ => return Err(err("bounds", "missing: a list per factor".to_string())),
        };
        if let Some(n) = v.get("num_vars").and_then(serde_json::Value::as_u64)
            && n != names.len() as u64
        {
            return Err(err(
                "num_vars",
                format!("is {n}, but `names` has {}", names.len()),
            ));
        }
        let dists = strings("dists")?.unwrap_or_else(|| vec!["unif".to_string(); names.len()]);
        let mut p = Problem {
            file: file.to_string(),
            names,
            bounds,
            groups: None,
            dists,
        };
        if let Some(groups) = strings("groups")? {
            if groups.len() != p.names.len() {
                return Err(err(
                    "groups",
                    format!("{} entries for {} names", groups.len(), p.names.len()),
                ));
            }
            p.set_groups(groups);
        }
        p.check()?;
        Ok(p)
    }

    /// SALib's D: the groups, or the factors when there are none.
    pub fn group_count(&self) -> usize {
        match &self.groups {
            Some(g) => g
                .iter()
                .enumerate()
                .filter(|(i, x)| !g[..*i].contains(x))
                .count(),
            None => self.names.len(),
        }
    }

    fn set_groups(&mut self, groups: Vec<String>) {
        self.groups = (groups != self.names).then_some(groups);
    }

    fn check(&self) -> Result<()> {
        let err = |field: String, m: String| Error::input(&self.file, field, m);
        if self.names.is_empty() {
            return Err(err("names".into(), "no factors".into()));
        }
        for (what, n) in [("bounds", self.bounds.len()), ("dists", self.dists.len())] {
            if n != self.names.len() {
                return Err(err(
                    what.into(),
                    format!("{n} entries for {} names", self.names.len()),
                ));
            }
        }
        if let Some(g) = &self.groups {
            let first = &g[0];
            if g.iter().all(|x| x == first) {
                return Err(err(
                    "groups".into(),
                    "one group holds every factor: the indices would say nothing (SALib refuses it too)"
                        .into(),
                ));
            }
        }
        Ok(())
    }

    /// The factor space: the problem as a chairsim space file would give
    /// it (and checked as one is).
    pub fn space(&self) -> Result<Space> {
        // Written as text, line by line: a TOML table would sort the
        // factors, and their order is the sample files' column order.
        let key = |name: &str| toml::Value::String(name.to_string()).to_string();
        let mut text = String::from("[vary]\n");
        for ((name, b), dist) in self.names.iter().zip(&self.bounds).zip(&self.dists) {
            let field = format!("{name} ({dist})");
            let need = |n: usize, form: &str| -> Result<()> {
                if b.len() == n {
                    Ok(())
                } else {
                    Err(Error::input(
                        &self.file,
                        &field,
                        format!("{} bounds; SALib's {dist} takes {n}: {form}", b.len()),
                    ))
                }
            };
            let mut t: Vec<String> = Vec::new();
            let mut put = |k: &str, x: f64| {
                t.push(format!("{k} = {}", toml::Value::Float(x)));
            };
            let kind = match dist.as_str() {
                "unif" => {
                    need(2, "[lower, upper]")?;
                    put("min", b[0]);
                    put("max", b[1]);
                    "uniform"
                }
                "norm" => {
                    need(2, "[mean, sd]")?;
                    put("mean", b[0]);
                    put("sd", b[1]);
                    "normal"
                }
                "truncnorm" => {
                    need(4, "[lower, upper, mean, sd]")?;
                    put("min", b[0]);
                    put("max", b[1]);
                    put("mean", b[2]);
                    put("sd", b[3]);
                    "truncnormal"
                }
                "lognorm" => {
                    need(2, "[mean, sd] of ln x")?;
                    put("mu_ln", b[0]);
                    put("sigma_ln", b[1]);
                    "lognormal"
                }
                "triang" => {
                    // SALib's [start, end, peak as a fraction of the width]
                    // (the old two-value form: start 0).
                    let (start, end, c) = match b.len() {
                        3 => (b[0], b[1], b[2]),
                        2 => (0.0, b[0], b[1]),
                        _ => {
                            need(3, "[start, end, peak fraction in 0..1]")?;
                            unreachable!()
                        }
                    };
                    if !(0.0..=1.0).contains(&c) {
                        return Err(Error::input(
                            &self.file,
                            &field,
                            format!("peak fraction {c} is not in 0..1"),
                        ));
                    }
                    put("min", start);
                    put("max", end);
                    put("mode", start + c * (end - start));
                    "triangular"
                }
                other => {
                    return Err(Error::input(
                        &self.file,
                        &field,
                        format!("SALib's `{other}` has no chairsim twin; allowed: {DISTS}"),
                    ));
                }
            };
            text.push_str(&format!(
                "{} = {{ dist = \"{kind}\", {} }}\n",
                key(name),
                t.join(", ")
            ));
        }
        if let Some(groups) = &self.groups {
            // A group named like a factor of its own is that factor alone.
            let mut named: Vec<(&String, Vec<String>)> = Vec::new();
            for (name, group) in self.names.iter().zip(groups) {
                if group == name {
                    continue;
                }
                match named.iter_mut().find(|(g, _)| *g == group) {
                    Some((_, members)) => members.push(key(name)),
                    None => named.push((group, vec![key(name)])),
                }
            }
            text.push_str("[groups]\n");
            for (group, members) in named {
                text.push_str(&format!("{} = [{}]\n", key(group), members.join(", ")));
            }
        }
        Space::from_toml_str(&text, &self.file)
    }
}

/// A line's cells: comma-separated if it has a comma, else separated by
/// runs of spaces or tabs (numpy's `savetxt` with `delimiter=" "`).
fn split_cells(line: &str) -> Vec<&str> {
    if line.contains(',') {
        line.split(',').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

/// A file's bytes, refused above [`MAX_FILE_BYTES`] before it is read.
pub fn read_bounded(path: &Path) -> Result<Vec<u8>> {
    let size = std::fs::metadata(path)
        .map_err(|e| Error::unreadable(path, e))?
        .len();
    if size > MAX_FILE_BYTES {
        return Err(Error::input(
            path.display().to_string(),
            "file",
            format!("{size} bytes; a SALib file is at most {MAX_FILE_BYTES} (256 MiB)"),
        ));
    }
    std::fs::read(path).map_err(|e| Error::unreadable(path, e))
}

/// A headerless table (`np.loadtxt`'s input): its rows' cells, `#`
/// comments and blank lines skipped, every row `width` wide (or as wide as
/// the first).
pub fn read_rows(path: &Path, width: Option<usize>) -> Result<Vec<Vec<String>>> {
    let bytes = read_bounded(path)?;
    rows_of_text(&path.display().to_string(), &bytes, width)
}

/// [`read_rows`] of a file's bytes, named `file` in messages.
pub fn rows_of_text(file: &str, bytes: &[u8], width: Option<usize>) -> Result<Vec<Vec<String>>> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| Error::input(file, "file", format!("not UTF-8 text: {e}")))?;
    let mut rows = Vec::new();
    let mut width = width;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<String> = split_cells(line).into_iter().map(str::to_string).collect();
        let w = *width.get_or_insert(cells.len());
        if cells.len() != w {
            return Err(Error::input(
                file,
                format!("line {}", i + 1),
                format!("{} values where the file's rows have {w}", cells.len()),
            ));
        }
        rows.push(cells);
    }
    if rows.is_empty() {
        return Err(Error::input(file, "rows", "no rows".to_string()));
    }
    Ok(rows)
}

/// Whether every cell of the row reads as a number: a result file's first
/// row is data, not a header.
fn all_numbers(cells: &[String]) -> bool {
    cells.iter().all(|c| c.parse::<f64>().is_ok())
}

/// The results of a sample file's scenarios, in its row order: a CSV with
/// a header (a `chairsim run --design` scenarios.csv, whose `index` and
/// factor columns are dropped) or a headerless SALib result file, whose
/// columns are named by their position from 0 (`-c 0` in SALib).
struct Results {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

/// Reads a result file (see [`Results`]), dropping the columns in `inputs`.
fn read_results(path: &Path, inputs: &[String]) -> Result<Results> {
    let rows = read_csv_or_text(path)?;
    let (header, body) = if all_numbers(&rows[0]) {
        (
            (0..rows[0].len()).map(|c| c.to_string()).collect(),
            &rows[..],
        )
    } else {
        (rows[0].clone(), &rows[1..])
    };
    let keep: Vec<usize> = (0..header.len())
        .filter(|&c| header[c] != "index" && !inputs.contains(&header[c]))
        .collect();
    Ok(Results {
        header: keep.iter().map(|&c| header[c].clone()).collect(),
        rows: body
            .iter()
            .map(|r| keep.iter().map(|&c| r[c].clone()).collect())
            .collect(),
    })
}

/// A CSV file (quoted cells, empty cells kept) or a space-separated one.
fn read_csv_or_text(path: &Path) -> Result<Vec<Vec<String>>> {
    let bytes = read_bounded(path)?;
    let file = path.display().to_string();
    // The first data line decides; 64 KiB holds it.
    let first = String::from_utf8_lossy(&bytes[..bytes.len().min(1 << 16)])
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("")
        .to_string();
    if !first.contains(',') {
        return rows_of_text(&file, &bytes, None);
    }
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .from_reader(&bytes[..]);
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| Error::Csv {
            path: path.to_path_buf(),
            source: e,
        })?;
        rows.push(rec.iter().map(str::to_string).collect());
    }
    if rows.is_empty() {
        return Err(Error::input(&file, "rows", "no rows".to_string()));
    }
    Ok(rows)
}

/// Which of chairsim's sample layouts a SALib sample file has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// `sobol.sample` / `saltelli.sample`: per base row A, AB_1..AB_D,
    /// [BA_1..BA_D,] B.
    Saltelli { second_order: bool },
    /// `morris.sample`: D + 1 rows per trajectory.
    Morris,
    /// Independent rows (`latin.sample`, random).
    Points,
}

/// A SALib sample file with its results, row for row.
pub struct Samples {
    problem: Problem,
    /// The sample file, for messages.
    file: String,
    rows: Vec<Vec<String>>,
    results: Results,
}

impl Samples {
    /// Reads the sample file `x` (one column per factor of `problem`) and
    /// its result file (see [`Samples::table`]); they must have as many
    /// rows.
    pub fn read(problem: Problem, x: &Path, results: &Path) -> Result<Samples> {
        let rows = read_rows(x, Some(problem.names.len()))?;
        let results = read_results(results, &problem.names)?;
        let file = x.display().to_string();
        if rows.len() != results.rows.len() {
            return Err(Error::input(
                &file,
                "rows",
                format!(
                    "{} rows, but the results have {}: one result row per sample row, in order",
                    rows.len(),
                    results.rows.len()
                ),
            ));
        }
        Ok(Samples {
            problem,
            file,
            rows,
            results,
        })
    }

    /// Scenarios (rows).
    pub fn rows(&self) -> usize {
        self.rows.len()
    }

    /// SALib's D ([`Problem::group_count`]).
    pub fn groups(&self) -> usize {
        self.problem.group_count()
    }

    /// The rows of one unit of `layout`: a base row's blocks, a trajectory.
    pub fn unit_rows(&self, layout: Layout) -> usize {
        let d = self.groups();
        match layout {
            Layout::Saltelli { second_order } => saltelli_blocks(d, second_order).len(),
            Layout::Morris => d + 1,
            Layout::Points => 1,
        }
    }

    /// The file as a chairsim sample file's text in `layout` (the layout
    /// columns, the factors, the results), for the readers of
    /// [`crate::sensitivity::samples`], which check the layout. A result
    /// file's columns are those of [`Samples::read`]'s: a CSV with a header
    /// (a `chairsim run --design` scenarios.csv, whose `index` and factor
    /// columns are dropped) or a headerless SALib result file, whose columns
    /// are named by their position from 0 (`-c 0` in SALib).
    pub fn table(&self, layout: Layout) -> Result<Vec<u8>> {
        let per = self.unit_rows(layout);
        let rows = &self.rows;
        if !rows.len().is_multiple_of(per) {
            return Err(Error::input(
                &self.file,
                "rows",
                format!(
                    "{} rows is not a whole number of {per}-row units ({layout:?} with {} groups)",
                    rows.len(),
                    self.groups()
                ),
            ));
        }
        let labels: Vec<String> = match layout {
            Layout::Saltelli { second_order } => saltelli_blocks(self.groups(), second_order)
                .into_iter()
                .map(Block::label)
                .collect(),
            _ => Vec::new(),
        };
        let lead: &[&str] = match layout {
            Layout::Saltelli { .. } => &["base_index", "block"],
            Layout::Morris => &["trajectory", "step"],
            Layout::Points => &["index"],
        };
        let mut out = Vec::with_capacity(rows.len() * 16 * (self.problem.names.len() + 3));
        let mut w = csv::Writer::from_writer(&mut out);
        let csv_err = |e: csv::Error| Error::input(&self.file, "rows", e.to_string());
        let header = lead
            .iter()
            .map(|s| s.to_string())
            .chain(self.problem.names.iter().cloned())
            .chain(self.results.header.iter().cloned());
        w.write_record(header).map_err(csv_err)?;
        for (i, (row, res)) in rows.iter().zip(&self.results.rows).enumerate() {
            let (unit, k) = (i / per, i % per);
            let lead: Vec<String> = match layout {
                Layout::Saltelli { .. } => vec![unit.to_string(), labels[k].clone()],
                Layout::Morris => vec![unit.to_string(), k.to_string()],
                Layout::Points => vec![i.to_string()],
            };
            w.write_record(lead.iter().chain(row).chain(res))
                .map_err(csv_err)?;
        }
        w.flush()
            .map_err(|e| Error::input(&self.file, "rows", e.to_string()))?;
        drop(w);
        Ok(out)
    }
}

/// What [`export`] made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Exported {
    /// The result file's text.
    pub text: String,
    pub rows: u64,
    /// Rows whose status is not ok, written as nan whole.
    pub not_ok: u64,
    /// Missing values of ok rows, written as nan.
    pub missing: u64,
}

/// `columns` of a results CSV (with a header: a run's scenarios.csv) as
/// SALib's `analyze -Y` reads them: one row per
/// scenario, space-separated, a `#` comment line first naming the columns
/// (`np.loadtxt` skips it). Booleans are 1/0; a missing value, and every
/// output of a scenario whose status is not ok, is `nan`, which SALib
/// carries into its indices (chairsim's own `sa analyze` drops such units).
pub fn export(scenarios: &Path, columns: &[String]) -> Result<Exported> {
    // Streamed by the sample files' reader: a results file has no size
    // bound, and a column named twice is refused, as by every reader.
    let mut r = csv_reader(SampleFile::on_disk(scenarios))?;
    let head = headers(scenarios, &mut r)?;
    let cols = columns
        .iter()
        .map(|c| find(scenarios, &head, c, "--column names an output column"))
        .collect::<Result<Vec<usize>>>()?;
    let status = head.iter().position(|h| h == STATUS_COLUMN);
    let mut done = Exported {
        text: format!("# {}\n", columns.join(" ")),
        rows: 0,
        not_ok: 0,
        missing: 0,
    };
    for rec in r.records() {
        let rec = rec.map_err(|e| csv_error(scenarios, e))?;
        let ok = status.is_none_or(|s| rec.get(s) == Some(OK_STATUS));
        done.rows += 1;
        done.not_ok += u64::from(!ok);
        let cells: Vec<&str> = cols
            .iter()
            .map(|&c| match rec.get(c).unwrap_or("") {
                _ if !ok => "nan",
                "" => {
                    done.missing += 1;
                    "nan"
                }
                "true" => "1",
                "false" => "0",
                v => v,
            })
            .collect();
        done.text.push_str(&cells.join(" "));
        done.text.push('\n');
    }
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::dist::Distribution;

    #[test]
    fn reads_salibs_parameter_file() {
        let text = "# SALib's example\nx1 -3.14159265359 3.14159265359\nx2,0,1,g,norm\nx3 0 2 g\n";
        let p = Problem::from_param_text("p.txt", text).unwrap();
        assert_eq!(p.names, ["x1", "x2", "x3"]);
        assert_eq!(p.bounds[1], [0.0, 1.0]);
        assert_eq!(p.dists, ["unif", "norm", "unif"]);
        assert_eq!(
            p.groups.as_deref(),
            Some(&["x1".into(), "g".into(), "g".into()][..])
        );
        let s = p.space().unwrap();
        assert_eq!(s.group_names(), ["x1", "g"]);
        assert_eq!(
            s.factors[1].dist,
            Distribution::Normal { mean: 0.0, sd: 1.0 }
        );
        // No groups when every factor is its own.
        let p = Problem::from_param_text("p.txt", "a 0 1\nb 0 1 NA\n").unwrap();
        assert_eq!(p.groups, None);
        // The factors keep the file's order: the sample files' columns.
        let p = Problem::from_param_text("p.txt", "zeta 0 1\nalpha 0 1\n").unwrap();
        let names: Vec<String> = p
            .space()
            .unwrap()
            .factors
            .into_iter()
            .map(|f| f.name)
            .collect();
        assert_eq!(names, ["zeta", "alpha"]);
    }

    #[test]
    fn reads_the_problem_dict_as_json_with_every_distribution() {
        let text = r#"{"num_vars": 5, "names": ["u", "n", "t", "l", "tr"],
            "bounds": [[1, 2], [0, 1], [0, 4, 1, 2], [0.1, 0.2], [1, 3, 0.25]],
            "dists": ["unif", "norm", "truncnorm", "lognorm", "triang"]}"#;
        let p = Problem::from_json("p.json", text).unwrap();
        let s = p.space().unwrap();
        let d: Vec<&Distribution> = s.factors.iter().map(|f| &f.dist).collect();
        assert_eq!(*d[0], Distribution::Uniform { min: 1.0, max: 2.0 });
        assert_eq!(
            *d[2],
            Distribution::TruncNormal {
                mean: 1.0,
                sd: 2.0,
                min: 0.0,
                max: 4.0
            }
        );
        assert_eq!(
            *d[3],
            Distribution::LogNormal {
                mu_ln: 0.1,
                sigma_ln: 0.2
            }
        );
        assert_eq!(
            *d[4],
            Distribution::Triangular {
                min: 1.0,
                mode: 1.5,
                max: 3.0
            }
        );
    }

    #[test]
    fn refuses_what_chairsim_cannot_take() {
        for (text, what) in [
            (
                r#"{"names": ["a"], "bounds": [[0, 1]], "dists": ["weibull"]}"#,
                "no chairsim twin",
            ),
            (
                r#"{"names": ["a", "b"], "bounds": [[0, 1]]}"#,
                "1 entries for 2 names",
            ),
            (
                r#"{"names": ["a"], "bounds": [[0, 1, 2]]}"#,
                "SALib's unif takes 2",
            ),
            (
                r#"{"names": ["a", "b"], "bounds": [[0, 1], [0, 1]], "groups": ["g", "g"]}"#,
                "one group",
            ),
            (
                r#"{"num_vars": 3, "names": ["a"], "bounds": [[0, 1]]}"#,
                "is 3",
            ),
        ] {
            let e = Problem::from_json("p.json", text)
                .and_then(|p| p.space().map(|_| ()))
                .unwrap_err()
                .to_string();
            assert!(e.contains(what), "{text}: {e}");
        }
        let e = Problem::from_param_text("p.txt", "a 0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("2 values"), "{e}");
    }

    #[test]
    fn a_salib_saltelli_file_becomes_chairsims_layout() {
        let dir = tempfile::tempdir().unwrap();
        let x = dir.path().join("x.txt");
        // One base row, D = 2, first order: A, AB1, AB2, B.
        std::fs::write(&x, "1 2\n9 2\n1 8\n9 8\n").unwrap();
        let y = dir.path().join("y.txt");
        std::fs::write(&y, "0.5\n0.7\n0.9\n1.1\n").unwrap();
        let p = Problem::from_param_text("p.txt", "a 0 10\nb 0 10\n").unwrap();
        let samples = Samples::read(p, &x, &y).unwrap();
        assert_eq!(samples.results.header, ["0"]);
        let table = samples
            .table(Layout::Saltelli {
                second_order: false,
            })
            .unwrap();
        assert_eq!(
            String::from_utf8(table).unwrap(),
            "base_index,block,a,b,0\n0,A,1,2,0.5\n0,AB1,9,2,0.7\n0,AB2,1,8,0.9\n0,B,9,8,1.1\n"
        );
        let e = samples
            .table(Layout::Saltelli { second_order: true })
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a whole number of 6-row units"), "{e}");
    }

    #[test]
    fn writes_what_np_loadtxt_reads() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("scenarios.csv");
        std::fs::write(
            &csv,
            "index,y,contact,status\n0,0.25,true,ok\n1,,false,ok\n",
        )
        .unwrap();
        let out = export(&csv, &["y".into(), "contact".into()]).unwrap();
        assert_eq!(out.text, "# y contact\n0.25 1\nnan 0\n");
        assert_eq!((out.rows, out.not_ok, out.missing), (2, 0, 1));
        // A column named twice is refused, not read from its first copy.
        std::fs::write(&csv, "index,y,y,status\n0,0.25,0.5,ok\n").unwrap();
        let e = export(&csv, &["y".into()]).unwrap_err().to_string();
        assert!(e.contains("names this column twice"), "{e}");
    }
}
