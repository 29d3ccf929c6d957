//! Sample files: the designs written as CSV for any model to evaluate, and
//! read back with the model's output columns appended.
//!
//! Layouts (factor columns in the space's `[vary]` order, values through
//! the factors' quantiles; outputs follow, in any number and order):
//!
//! * Saltelli: `[replicate,]base_index,block,<factors>`; for each base
//!   index the rows A, AB1, …, ABG, [BA1, …, BAG,] B (SALib's order). The
//!   `replicate` column appears when the file holds several independent
//!   scrambles.
//! * Morris: `trajectory,step,<factors>`; steps 0..=G of each trajectory.
//! * Random and Latin hypercube: `index,<factors>`.
//!
//! Reading checks the layout (every block of every base row present once,
//! base rows contiguous and increasing, AB/BA rows equal to A or B column
//! by column as the design says) so that a reordered or edited file is an
//! input error, not silently wrong indices. A `status` column, when
//! present, marks scenarios as usable only if it reads `ok`; an empty,
//! `nan` or infinite output is missing. Outputs `true`/`false` read as 1/0.

use std::fs::File;
use std::io::{BufReader, Write};
use std::path::Path;

use rayon::prelude::*;

use super::design::{Block, MorrisDesign, SaltelliDesign};
use super::morris::MorrisOutputs;
use super::sobol::SaltelliOutputs;
use crate::error::{Error, Result, did_you_mean};
use crate::sampling::PointSet;
use crate::sampling::dist::Distribution;
use crate::sampling::space::Space;

/// The column whose value says whether a scenario is usable.
pub const STATUS_COLUMN: &str = "status";
/// The one usable status.
pub const OK_STATUS: &str = "ok";

/// Base rows formatted per parallel chunk when writing.
const WRITE_CHUNK: u64 = 2048;

fn push_row(line: &mut String, lead: &[String], space: &Space, u: &[f64]) {
    for l in lead {
        line.push_str(l);
        line.push(',');
    }
    for (i, (f, &x)) in space.factors.iter().zip(u).enumerate() {
        if i > 0 {
            line.push(',');
        }
        line.push_str(&f.text(x));
    }
    line.push('\n');
}

fn header(lead: &[&str], space: &Space) -> String {
    let mut h: Vec<&str> = lead.to_vec();
    h.extend(space.factors.iter().map(|f| f.name.as_str()));
    h.join(",") + "\n"
}

/// Writes the Saltelli designs (one per replicate; the `replicate` column
/// appears when there are several).
pub fn write_saltelli<W: Write + ?Sized>(
    w: &mut W,
    space: &Space,
    designs: &[SaltelliDesign],
) -> std::io::Result<()> {
    let replicated = designs.len() > 1;
    let lead: &[&str] = if replicated {
        &["replicate", "base_index", "block"]
    } else {
        &["base_index", "block"]
    };
    w.write_all(header(lead, space).as_bytes())?;
    let k = space.k();
    for (m, d) in designs.iter().enumerate() {
        let blocks = d.blocks();
        let labels: Vec<String> = blocks.iter().map(|b| b.label()).collect();
        let chunks = d.n().div_ceil(WRITE_CHUNK);
        // Format chunks in parallel, a bounded window at a time, and write
        // them in order.
        let window = 4 * rayon::current_num_threads() as u64;
        let mut c0 = 0;
        while c0 < chunks {
            let texts: Vec<String> = (c0..(c0 + window).min(chunks))
                .into_par_iter()
                .map(|c| {
                    let mut s = String::new();
                    let mut ab = vec![0.0; 2 * k];
                    let mut u = vec![0.0; k];
                    for base in c * WRITE_CHUNK..((c + 1) * WRITE_CHUNK).min(d.n()) {
                        d.base_point(base, &mut ab);
                        for (b, label) in blocks.iter().zip(&labels) {
                            d.block_point(&ab, *b, &mut u);
                            let mut lead = Vec::with_capacity(3);
                            if replicated {
                                lead.push(m.to_string());
                            }
                            lead.push(base.to_string());
                            lead.push(label.clone());
                            push_row(&mut s, &lead, space, &u);
                        }
                    }
                    s
                })
                .collect();
            for t in texts {
                w.write_all(t.as_bytes())?;
            }
            c0 += window;
        }
    }
    Ok(())
}

/// Writes a Morris design.
pub fn write_morris<W: Write + ?Sized>(
    w: &mut W,
    space: &Space,
    d: &MorrisDesign,
) -> std::io::Result<()> {
    w.write_all(header(&["trajectory", "step"], space).as_bytes())?;
    let mut u = vec![0.0; space.k()];
    let mut s = String::new();
    for t in 0..d.trajectories() {
        for step in 0..=d.groups() {
            d.point(t, step, &mut u);
            push_row(&mut s, &[t.to_string(), step.to_string()], space, &u);
        }
        w.write_all(s.as_bytes())?;
        s.clear();
    }
    Ok(())
}

/// Writes a random or Latin-hypercube point set.
pub fn write_points<W: Write + ?Sized>(
    w: &mut W,
    space: &Space,
    p: &PointSet,
) -> std::io::Result<()> {
    w.write_all(header(&["index"], space).as_bytes())?;
    let mut u = vec![0.0; space.k()];
    let mut s = String::new();
    for i in 0..p.n() {
        p.point(i, &mut u);
        push_row(&mut s, &[i.to_string()], space, &u);
        if s.len() > 1 << 16 {
            w.write_all(s.as_bytes())?;
            s.clear();
        }
    }
    w.write_all(s.as_bytes())
}

// ---------------------------------------------------------------------------
// Reading

/// Units dropped from one output's analysis, and why.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Exclusions {
    /// Units with a scenario whose status is not ok.
    pub not_ok: usize,
    /// Units (all ok) with a missing or non-finite value of the output.
    pub missing: usize,
}

impl Exclusions {
    pub fn total(&self) -> usize {
        self.not_ok + self.missing
    }
}

/// A Saltelli sample file read back.
#[derive(Clone, Debug)]
pub struct SaltelliTable {
    /// The group names (factor names when ungrouped), in AB order.
    pub groups: Vec<String>,
    pub second_order: bool,
    /// The analysed output columns.
    pub columns: Vec<String>,
    /// The replicate ids, in file order.
    pub replicates: Vec<u64>,
    /// `data[o][m]`: output `o`'s kept base rows of replicate `m`.
    pub data: Vec<Vec<SaltelliOutputs>>,
    /// Base-row groups dropped, per output (over all replicates).
    pub excluded: Vec<Exclusions>,
    /// Base-row groups in the file (over all replicates).
    pub base_rows: usize,
    /// One more than the largest base index (the design's N).
    pub n: u64,
}

fn input(path: &Path, field: &str, message: String) -> Error {
    Error::input(path.display().to_string(), field, message)
}

/// A sample file to read: on disk, or its text made in memory (a SALib
/// sample file and its results in this layout,
/// [`crate::sensitivity::salib::sample_table`]), named by `path` in
/// messages either way.
pub struct SampleFile<'a> {
    pub path: &'a Path,
    pub text: Option<Vec<u8>>,
}

impl<'a> SampleFile<'a> {
    pub fn on_disk(path: &'a Path) -> Self {
        SampleFile { path, text: None }
    }
}

pub(crate) type Reader = csv::Reader<Box<dyn std::io::Read>>;

pub(crate) fn csv_reader(file: SampleFile<'_>) -> Result<Reader> {
    let source: Box<dyn std::io::Read> = match file.text {
        Some(text) => Box::new(std::io::Cursor::new(text)),
        None => {
            let f = File::open(file.path).map_err(|e| Error::unreadable(file.path, e))?;
            Box::new(BufReader::with_capacity(1 << 20, f))
        }
    };
    Ok(csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(source))
}

pub(crate) fn csv_error(path: &Path, e: csv::Error) -> Error {
    if let csv::ErrorKind::Io(_) = e.kind() {
        let csv::ErrorKind::Io(io) = e.into_kind() else {
            unreachable!()
        };
        return Error::unreadable(path, io);
    }
    Error::Csv {
        path: path.to_path_buf(),
        source: e,
    }
}

/// The header's column names; a name given twice is refused, since every
/// column is looked up by name and the second would be silently ignored.
pub(crate) fn headers(path: &Path, r: &mut Reader) -> Result<Vec<String>> {
    let h = r.byte_headers().map_err(|e| csv_error(path, e))?;
    let head: Vec<String> = h
        .iter()
        .map(|f| String::from_utf8_lossy(f).trim().to_string())
        .collect();
    crate::limits::repeated_column(&path.display().to_string(), &head)?;
    Ok(head)
}

pub(crate) fn find(path: &Path, head: &[String], name: &str, what: &str) -> Result<usize> {
    head.iter().position(|h| h == name).ok_or_else(|| {
        let hint = match head.iter().find(|h| h.eq_ignore_ascii_case(name)) {
            Some(h) => format!("; did you mean `{h}`?"),
            None => did_you_mean(name, head.iter().map(String::as_str)),
        };
        input(
            path,
            name,
            format!(
                "no such column in the header; {what}; columns: {}{hint}",
                head.join(", "),
            ),
        )
    })
}

/// The output value of a cell: `Ok(None)` when missing.
fn output_value(field: &[u8]) -> std::result::Result<Option<f64>, ()> {
    let text = std::str::from_utf8(field).map_err(|_| ())?.trim();
    match text {
        "" => Ok(None),
        "true" => Ok(Some(1.0)),
        "false" => Ok(Some(0.0)),
        _ => match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            // A written non-finite result (inf, NaN) is a missing value; a
            // number beyond ±f64::MAX (1e309) is an overflowing input.
            Ok(v) if v.is_nan() || is_infinity_word(text) => Ok(None),
            Ok(_) | Err(_) => Err(()),
        },
    }
}

/// `inf`, `-Infinity` and the like, as opposed to a numeral that overflows.
fn is_infinity_word(text: &str) -> bool {
    let t = text.trim_start_matches(['+', '-']);
    t.eq_ignore_ascii_case("inf") || t.eq_ignore_ascii_case("infinity")
}

fn bad_output(path: &Path, column: &str, line: u64, field: &[u8]) -> Error {
    input(
        path,
        column,
        format!(
            "line {line}: expected a number within ±{:e}, true/false, or an empty cell for a missing value, found `{}`",
            f64::MAX,
            String::from_utf8_lossy(field)
        ),
    )
}

fn parse_u64(path: &Path, column: &str, line: u64, field: &[u8]) -> Result<u64> {
    std::str::from_utf8(field)
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
        .ok_or_else(|| {
            input(
                path,
                column,
                format!(
                    "line {line}: expected a whole number ≥ 0, found `{}`",
                    String::from_utf8_lossy(field)
                ),
            )
        })
}

/// A 64-bit hash of a cell's bytes, to compare factor values between blocks
/// without parsing them (8 bytes per step).
#[inline]
fn cell_hash(field: &[u8]) -> u64 {
    const K: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut h = field.len() as u64;
    let mut chunks = field.chunks_exact(8);
    for c in &mut chunks {
        let w = u64::from_le_bytes(c.try_into().expect("8 bytes"));
        h = (h ^ w).wrapping_mul(K).rotate_left(29);
    }
    let mut tail = [0u8; 8];
    tail[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
    h = (h ^ u64::from_le_bytes(tail)).wrapping_mul(K);
    h ^ (h >> 32)
}

/// Which factor columns a file has and how they group.
struct FactorColumns {
    /// Header index of each factor.
    cols: Vec<usize>,
    names: Vec<String>,
    groups: Vec<String>,
    members: Vec<Vec<usize>>,
    /// Choice labels per factor (for Morris directions).
    labels: Vec<Option<Vec<String>>>,
}

fn space_columns(path: &Path, head: &[String], space: &Space) -> Result<FactorColumns> {
    let mut cols = Vec::new();
    for f in &space.factors {
        cols.push(find(
            path,
            head,
            &f.name,
            &format!("every factor of `{}` must have a column", space.source),
        )?);
    }
    Ok(FactorColumns {
        cols,
        names: space.factors.iter().map(|f| f.name.clone()).collect(),
        groups: space.group_names(),
        members: space.group_members(),
        labels: space
            .factors
            .iter()
            .map(|f| match &f.dist {
                Distribution::Choice { values, .. } => Some(values.clone()),
                _ => None,
            })
            .collect(),
    })
}

/// Without a space: `count` ungrouped factors in the columns after `after`.
fn inferred_columns(
    path: &Path,
    head: &[String],
    after: usize,
    count: usize,
    taken: &[usize],
) -> Result<FactorColumns> {
    let cols: Vec<usize> = (after + 1..after + 1 + count).collect();
    if cols.last().is_some_and(|&c| c >= head.len()) || cols.iter().any(|c| taken.contains(c)) {
        return Err(input(
            path,
            &head[after],
            format!(
                "the design has {count} factors, expected as the {count} columns after `{}`; pass --space SPACE.toml to name them",
                head[after]
            ),
        ));
    }
    let names: Vec<String> = cols.iter().map(|&c| head[c].clone()).collect();
    Ok(FactorColumns {
        cols,
        groups: names.clone(),
        members: (0..count).map(|i| vec![i]).collect(),
        labels: vec![None; count],
        names,
    })
}

/// Puts the rows of each base index together, checks them against the
/// design, and files the outputs. The rows of the base index being read are
/// held in flat per-slot buffers, reused from one base index to the next.
struct Assembler<'a> {
    path: &'a Path,
    fc: FactorColumns,
    grouped_hint: bool,
    g_count: usize,
    width: usize,
    n_out: usize,
    k: usize,
    /// `in_group[g * k + f]`: factor f is in group g.
    in_group: Vec<bool>,
    filled: Vec<bool>,
    line: Vec<u64>,
    ok: Vec<bool>,
    /// `width × n_out` outputs (NaN: missing).
    y: Vec<f64>,
    /// `width × k` factor-cell hashes.
    hashes: Vec<u64>,
    /// (replicate, base index, first line) of the base index being read.
    current: Option<(u64, u64, u64)>,
    values: Vec<f64>,
    table: SaltelliTable,
}

impl Assembler<'_> {
    /// Starts a row of `block`, finishing the previous base index when this
    /// row starts a new one; returns the row's slot.
    fn start_row(&mut self, line: u64, rep: u64, base: u64, block: Block) -> Result<usize> {
        match self.current {
            Some((r, b, _)) if (r, b) == (rep, base) => {}
            prev => {
                self.finish()?;
                if let Some((r, b, _)) = prev {
                    let seen = self.table.replicates.contains(&rep);
                    if (r == rep && base <= b) || (r != rep && seen) {
                        return Err(input(
                            self.path,
                            "base_index",
                            format!(
                                "line {line}: replicate {rep}, base index {base} comes after replicate {r}, base index {b}; keep the rows of each base index together and in increasing order, as `sa sample` writes them"
                            ),
                        ));
                    }
                }
                self.current = Some((rep, base, line));
            }
        }
        let slot = block.slot(self.g_count);
        if self.filled[slot] {
            return Err(input(
                self.path,
                "block",
                format!(
                    "line {line}: base index {base} has a second row for block {}",
                    block.label()
                ),
            ));
        }
        self.filled[slot] = true;
        self.line[slot] = line;
        Ok(slot)
    }

    fn slot_label(&self, slot: usize) -> String {
        match slot {
            0 => Block::A,
            1 => Block::B,
            s if s < 2 + self.g_count => Block::AB(s - 2),
            s => Block::BA(s - 2 - self.g_count),
        }
        .label()
    }

    fn finish(&mut self) -> Result<()> {
        let Some((rep, base, line0)) = self.current.take() else {
            return Ok(());
        };
        let (g_count, k, width, n_out) = (self.g_count, self.k, self.width, self.n_out);
        if let Some(slot) = self.filled.iter().position(|f| !f) {
            return Err(input(
                self.path,
                "block",
                format!(
                    "line {line0}: base index {base} has no row for block {}",
                    self.slot_label(slot)
                ),
            ));
        }
        self.filled.fill(false);
        // The blocks must be the design's: AB_g takes group g from B and the
        // rest from A; BA_g the reverse.
        for slot in 2..width {
            let (g, own, other) = if slot < 2 + g_count {
                (slot - 2, 0, 1)
            } else {
                (slot - 2 - g_count, 1, 0)
            };
            for f in 0..k {
                let from = if self.in_group[g * k + f] { other } else { own };
                if self.hashes[slot * k + f] != self.hashes[from * k + f] {
                    let hint = if self.grouped_hint {
                        "; if the design is grouped, pass --space SPACE.toml"
                    } else {
                        ""
                    };
                    return Err(input(
                        self.path,
                        &self.fc.names[f],
                        format!(
                            "line {}: base index {base}, block {}: expected block {}'s value, as `sa sample` writes it{hint}",
                            self.line[slot],
                            self.slot_label(slot),
                            if from == 0 { "A" } else { "B" },
                        ),
                    ));
                }
            }
        }
        let table = &mut self.table;
        let m = match table.replicates.iter().position(|&r| r == rep) {
            Some(m) => m,
            None => {
                table.replicates.push(rep);
                for d in &mut table.data {
                    d.push(SaltelliOutputs::new(g_count, width > 2 + g_count));
                }
                table.replicates.len() - 1
            }
        };
        table.base_rows += 1;
        table.n = table.n.max(base + 1);
        let ok = self.ok.iter().all(|&ok| ok);
        for o in 0..n_out {
            if !ok {
                table.excluded[o].not_ok += 1;
                continue;
            }
            for (slot, v) in self.values.iter_mut().enumerate() {
                *v = self.y[slot * n_out + o];
            }
            if self.values.iter().all(|v| !v.is_nan()) {
                table.data[o][m].push(base, &self.values);
            } else {
                table.excluded[o].missing += 1;
            }
        }
        Ok(())
    }
}

/// Reads a Saltelli sample file with the outputs `columns`. Without
/// `space`, the factors are the columns after `block`, one per AB block:
/// a grouped design must be read with its space (its extra factor columns
/// cannot be told from output columns, so this is not detected).
pub fn read_saltelli(
    path: &Path,
    columns: &[String],
    space: Option<&Space>,
) -> Result<SaltelliTable> {
    read_saltelli_in(SampleFile::on_disk(path), columns, space)
}

/// [`read_saltelli`] of a [`SampleFile`].
pub fn read_saltelli_in(
    file: SampleFile<'_>,
    columns: &[String],
    space: Option<&Space>,
) -> Result<SaltelliTable> {
    let path = file.path;
    let mut r = csv_reader(file)?;
    let head = headers(path, &mut r)?;
    let layout =
        "the Saltelli layout of `chairsim sa sample` is [replicate,]base_index,block,<factors>";
    let c_base = find(path, &head, "base_index", layout)?;
    let c_block = find(path, &head, "block", layout)?;
    let c_rep = head.iter().position(|h| h == "replicate");
    let c_status = head.iter().position(|h| h == STATUS_COLUMN);
    let mut c_out = Vec::new();
    for c in columns {
        c_out.push(find(path, &head, c, "--column names an output column")?);
    }
    let mut records = r
        .byte_records()
        .map(|rec| -> Result<(u64, csv::ByteRecord)> {
            let rec = rec.map_err(|e| csv_error(path, e))?;
            let line = rec.position().map_or(0, |p| p.line());
            Ok((line, rec))
        });
    // The first base row's records fix the number of groups (and so the
    // factor columns when there is no space file).
    let key = |rec: &csv::ByteRecord| (c_rep.map(|c| rec[c].to_vec()), rec[c_base].to_vec());
    let mut first: Vec<(u64, csv::ByteRecord)> = Vec::new();
    let mut pending = None;
    for item in records.by_ref() {
        let (line, rec) = item?;
        if first.first().is_some_and(|(_, r0)| key(r0) != key(&rec)) {
            pending = Some((line, rec));
            break;
        }
        first.push((line, rec));
    }
    if first.is_empty() {
        return Err(input(path, "base_index", "no rows after the header".into()));
    }
    let mut g_count = 0;
    let mut second_order = false;
    for (l, rec) in &first {
        match Block::parse(std::str::from_utf8(&rec[c_block]).unwrap_or("")) {
            Some(Block::AB(_)) => g_count += 1,
            Some(Block::BA(_)) => second_order = true,
            Some(_) => {}
            None => {
                return Err(input(
                    path,
                    "block",
                    format!(
                        "line {l}: unknown block `{}`; allowed A, B, AB1, AB2, …, BA1, BA2, …",
                        String::from_utf8_lossy(&rec[c_block])
                    ),
                ));
            }
        }
    }
    let mut taken = vec![c_base, c_block];
    taken.extend(c_rep);
    taken.extend(c_status);
    taken.extend(&c_out);
    let fc = match space {
        Some(s) => space_columns(path, &head, s)?,
        None => inferred_columns(path, &head, c_block, g_count, &taken)?,
    };
    if fc.groups.len() != g_count {
        return Err(input(
            path,
            "block",
            format!(
                "base index {}: {g_count} AB blocks, but the space has {} groups",
                String::from_utf8_lossy(&first[0].1[c_base]),
                fc.groups.len()
            ),
        ));
    }
    let blocks_text = super::design::saltelli_blocks(g_count, second_order)
        .iter()
        .map(|b| b.label())
        .collect::<Vec<_>>()
        .join(", ");
    let width = 2 + g_count * if second_order { 2 } else { 1 };
    let n_out = columns.len();
    let k = fc.cols.len();
    let mut in_group = vec![false; g_count * k];
    for (g, m) in fc.members.iter().enumerate() {
        for &f in m {
            in_group[g * k + f] = true;
        }
    }
    let cols = fc.cols.clone();
    let mut asm = Assembler {
        path,
        grouped_hint: space.is_none(),
        table: SaltelliTable {
            groups: fc.groups.clone(),
            second_order,
            columns: columns.to_vec(),
            replicates: Vec::new(),
            data: vec![Vec::new(); n_out],
            excluded: vec![Exclusions::default(); n_out],
            base_rows: 0,
            n: 0,
        },
        fc,
        g_count,
        width,
        n_out,
        k,
        in_group,
        filled: vec![false; width],
        line: vec![0; width],
        ok: vec![true; width],
        y: vec![0.0; width * n_out],
        hashes: vec![0; width * k],
        current: None,
        values: vec![0.0; width],
    };
    for item in first
        .into_iter()
        .map(Ok)
        .chain(pending.map(Ok))
        .chain(records)
    {
        let (line, rec) = item?;
        let replicate = match c_rep {
            Some(c) => parse_u64(path, "replicate", line, &rec[c])?,
            None => 0,
        };
        let base = parse_u64(path, "base_index", line, &rec[c_base])?;
        let label = std::str::from_utf8(&rec[c_block]).unwrap_or("");
        let block = Block::parse(label)
            .filter(|b| match b {
                Block::AB(g) => *g < g_count,
                Block::BA(g) => second_order && *g < g_count,
                _ => true,
            })
            .ok_or_else(|| {
                input(
                    path,
                    "block",
                    format!(
                        "line {line}: unexpected block `{label}`; this design's blocks are {blocks_text}"
                    ),
                )
            })?;
        let slot = asm.start_row(line, replicate, base, block)?;
        asm.ok[slot] = c_status.is_none_or(|c| rec[c].trim_ascii() == OK_STATUS.as_bytes());
        for (o, &c) in c_out.iter().enumerate() {
            let v =
                output_value(&rec[c]).map_err(|_| bad_output(path, &columns[o], line, &rec[c]))?;
            asm.y[slot * n_out + o] = v.unwrap_or(f64::NAN);
        }
        for (f, &c) in cols.iter().enumerate() {
            asm.hashes[slot * k + f] = cell_hash(&rec[c]);
        }
    }
    asm.finish()?;
    Ok(asm.table)
}

/// A Morris sample file read back.
#[derive(Clone, Debug)]
pub struct MorrisTable {
    pub groups: Vec<String>,
    pub columns: Vec<String>,
    /// Per output, the kept trajectories.
    pub data: Vec<MorrisOutputs>,
    /// Trajectories dropped, per output.
    pub excluded: Vec<Exclusions>,
    /// Trajectories in the file.
    pub trajectories: usize,
}

/// Reads a Morris sample file with the outputs `columns`, for a design of
/// `levels` levels (Δ = p / (2(p − 1))). Which group moved at each step, and
/// which way, is read from the factor columns (a choice factor's direction
/// from its label order when `space` is given, else +1).
pub fn read_morris(
    path: &Path,
    columns: &[String],
    space: Option<&Space>,
    levels: u32,
) -> Result<MorrisTable> {
    read_morris_in(SampleFile::on_disk(path), columns, space, levels)
}

/// [`read_morris`] of a [`SampleFile`].
pub fn read_morris_in(
    file: SampleFile<'_>,
    columns: &[String],
    space: Option<&Space>,
    levels: u32,
) -> Result<MorrisTable> {
    let path = file.path;
    let mut r = csv_reader(file)?;
    let head = headers(path, &mut r)?;
    let layout = "the Morris layout of `chairsim sa sample` is trajectory,step,<factors>";
    let c_traj = find(path, &head, "trajectory", layout)?;
    let c_step = find(path, &head, "step", layout)?;
    let c_status = head.iter().position(|h| h == STATUS_COLUMN);
    let mut c_out = Vec::new();
    for c in columns {
        c_out.push(find(path, &head, c, "--column names an output column")?);
    }
    let mut recs = Vec::new();
    for rec in r.byte_records() {
        let rec = rec.map_err(|e| csv_error(path, e))?;
        let line = rec.position().map_or(0, |p| p.line());
        recs.push((line, rec));
    }
    if recs.is_empty() {
        return Err(input(path, "trajectory", "no rows after the header".into()));
    }
    // Steps per trajectory from the first one.
    let first_t = recs[0].1[c_traj].to_vec();
    let steps = recs
        .iter()
        .take_while(|(_, r)| r[c_traj] == first_t[..])
        .count();
    if steps < 2 {
        return Err(input(
            path,
            "step",
            "a trajectory needs at least 2 steps".into(),
        ));
    }
    let mut taken = vec![c_traj, c_step];
    taken.extend(c_status);
    taken.extend(&c_out);
    let fc = match space {
        Some(s) => space_columns(path, &head, s)?,
        None => inferred_columns(path, &head, c_step, steps - 1, &taken)?,
    };
    let g_count = fc.groups.len();
    if steps != g_count + 1 {
        return Err(input(
            path,
            "step",
            format!(
                "trajectory 0 has {steps} steps, but {g_count} groups need {}",
                g_count + 1
            ),
        ));
    }
    if recs.len() % steps != 0 {
        return Err(input(
            path,
            "step",
            format!(
                "{} rows is not a whole number of trajectories of {steps} steps",
                recs.len()
            ),
        ));
    }
    let delta = super::design::morris_delta(levels);
    let mut table = MorrisTable {
        groups: fc.groups.clone(),
        columns: columns.to_vec(),
        data: vec![MorrisOutputs::new(g_count, delta); columns.len()],
        excluded: vec![Exclusions::default(); columns.len()],
        trajectories: 0,
    };
    let group_of: Vec<usize> = {
        let mut v = vec![0; fc.cols.len()];
        for (g, m) in fc.members.iter().enumerate() {
            for &f in m {
                v[f] = g;
            }
        }
        v
    };
    let numeric = |f: usize, cell: &[u8]| -> Option<f64> {
        let s = std::str::from_utf8(cell).ok()?.trim();
        factor_number(&fc.labels[f], s)
    };
    let mut prev_traj: Option<u64> = None;
    for chunk in recs.chunks(steps) {
        let (line0, _) = chunk[0];
        let t = parse_u64(path, "trajectory", line0, &chunk[0].1[c_traj])?;
        if prev_traj.is_some_and(|p| t <= p) {
            return Err(input(
                path,
                "trajectory",
                format!(
                    "line {line0}: trajectory {t} is out of order; keep each trajectory's {steps} rows together, in increasing order"
                ),
            ));
        }
        prev_traj = Some(t);
        let mut moves = Vec::with_capacity(g_count);
        let mut moved = vec![false; g_count];
        for (s, (line, rec)) in chunk.iter().enumerate() {
            if rec[c_traj] != chunk[0].1[c_traj]
                || parse_u64(path, "step", *line, &rec[c_step])? != s as u64
            {
                return Err(input(
                    path,
                    "step",
                    format!("line {line}: expected trajectory {t}, step {s}"),
                ));
            }
            if s == 0 {
                continue;
            }
            let before = &chunk[s - 1].1;
            let changed: Vec<usize> = (0..fc.cols.len())
                .filter(|&f| rec[fc.cols[f]] != before[fc.cols[f]])
                .collect();
            let Some(&f0) = changed.first() else {
                return Err(input(
                    path,
                    "step",
                    format!(
                        "line {line}: no factor changed from step {}; a Morris step moves one group (a discrete factor whose two levels give one value cannot be analysed)",
                        s - 1
                    ),
                ));
            };
            let g = group_of[f0];
            if changed.iter().any(|&f| group_of[f] != g) || moved[g] {
                return Err(input(
                    path,
                    &fc.names[f0],
                    format!(
                        "line {line}: step {s} changes {}; a Morris step moves one group, each group once per trajectory",
                        changed
                            .iter()
                            .map(|&f| format!("`{}`", fc.names[f]))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            moved[g] = true;
            let dir = match (
                numeric(f0, &before[fc.cols[f0]]),
                numeric(f0, &rec[fc.cols[f0]]),
            ) {
                (Some(a), Some(b)) if b < a => -1.0,
                _ => 1.0,
            };
            moves.push((g, dir));
        }
        table.trajectories += 1;
        let ok = chunk
            .iter()
            .all(|(_, r)| c_status.is_none_or(|c| r[c].trim_ascii() == OK_STATUS.as_bytes()));
        for (o, &c) in c_out.iter().enumerate() {
            if !ok {
                table.excluded[o].not_ok += 1;
                continue;
            }
            let mut y = Vec::with_capacity(steps);
            for (line, rec) in chunk {
                match output_value(&rec[c]) {
                    Ok(Some(v)) => y.push(v),
                    Ok(None) => break,
                    Err(()) => return Err(bad_output(path, &columns[o], *line, &rec[c])),
                }
            }
            if y.len() == steps {
                table.data[o].push(&y, &moves);
            } else {
                table.excluded[o].missing += 1;
            }
        }
    }
    Ok(table)
}

/// A random or Latin-hypercube sample file read back.
#[derive(Clone, Debug)]
pub struct PointTable {
    pub factors: Vec<String>,
    pub columns: Vec<String>,
    /// Per output: the factor columns and the output over the kept rows.
    pub data: Vec<(Vec<Vec<f64>>, Vec<f64>)>,
    /// Rows dropped, per output.
    pub excluded: Vec<Exclusions>,
    pub rows: usize,
}

/// A factor cell as a number: a choice as its label's index, `true` and
/// `false` (a study's boolean parameters) as 1 and 0, else the number.
fn factor_number(labels: &Option<Vec<String>>, s: &str) -> Option<f64> {
    match labels {
        Some(labels) => labels.iter().position(|l| l == s).map(|i| i as f64),
        None => match s {
            "true" => Some(1.0),
            "false" => Some(0.0),
            _ => s.parse::<f64>().ok().filter(|v| v.is_finite()),
        },
    }
}

/// Reads a sample file for the regression methods: the factors of `space`
/// (choice factors as their label index) and the outputs `columns`.
pub fn read_points(path: &Path, columns: &[String], space: &Space) -> Result<PointTable> {
    read_points_where(path, columns, space, None)
}

/// [`read_points`] on the rows whose column `keep.0` reads one of `keep.1`
/// (e.g. the A and B blocks of a Saltelli file, which are independent
/// draws); the others are skipped and not counted.
pub fn read_points_where(
    path: &Path,
    columns: &[String],
    space: &Space,
    keep: Option<(&str, &[&str])>,
) -> Result<PointTable> {
    read_points_in(SampleFile::on_disk(path), columns, space, keep)
}

/// [`read_points_where`] of a [`SampleFile`].
pub fn read_points_in(
    file: SampleFile<'_>,
    columns: &[String],
    space: &Space,
    keep: Option<(&str, &[&str])>,
) -> Result<PointTable> {
    let path = file.path;
    let mut r = csv_reader(file)?;
    let head = headers(path, &mut r)?;
    let fc = space_columns(path, &head, space)?;
    let keep = match keep {
        Some((column, values)) => Some((
            find(path, &head, column, "the rows to keep are chosen by it")?,
            values,
        )),
        None => None,
    };
    let c_status = head.iter().position(|h| h == STATUS_COLUMN);
    let mut c_out = Vec::new();
    for c in columns {
        c_out.push(find(path, &head, c, "--column names an output column")?);
    }
    let k = fc.cols.len();
    let mut table = PointTable {
        factors: fc.names.clone(),
        columns: columns.to_vec(),
        data: vec![(vec![Vec::new(); k], Vec::new()); columns.len()],
        excluded: vec![Exclusions::default(); columns.len()],
        rows: 0,
    };
    let mut x = vec![0.0; k];
    for rec in r.byte_records() {
        let rec = rec.map_err(|e| csv_error(path, e))?;
        let line = rec.position().map_or(0, |p| p.line());
        if let Some((c, values)) = keep {
            let cell = std::str::from_utf8(&rec[c]).unwrap_or("").trim();
            if !values.contains(&cell) {
                continue;
            }
        }
        table.rows += 1;
        for (f, &c) in fc.cols.iter().enumerate() {
            let s = std::str::from_utf8(&rec[c]).unwrap_or("").trim();
            x[f] = factor_number(&fc.labels[f], s).ok_or_else(|| {
                input(
                    path,
                    &fc.names[f],
                    format!("line {line}: expected a factor value, found `{s}`"),
                )
            })?;
        }
        let ok = c_status.is_none_or(|c| rec[c].trim_ascii() == OK_STATUS.as_bytes());
        for (o, &c) in c_out.iter().enumerate() {
            if !ok {
                table.excluded[o].not_ok += 1;
                continue;
            }
            match output_value(&rec[c]) {
                Ok(Some(v)) => {
                    let (xs, ys) = &mut table.data[o];
                    for (col, &v) in xs.iter_mut().zip(&x) {
                        col.push(v);
                    }
                    ys.push(v);
                }
                Ok(None) => table.excluded[o].missing += 1,
                Err(()) => return Err(bad_output(path, &columns[o], line, &rec[c])),
            }
        }
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_hash_separates_nearby_values() {
        let a = cell_hash(b"0.123456789012345");
        assert_ne!(a, cell_hash(b"0.123456789012346"));
        assert_ne!(cell_hash(b"1"), cell_hash(b"1.0"));
        assert_eq!(a, cell_hash(b"0.123456789012345"));
    }

    #[test]
    fn output_cells() {
        assert_eq!(output_value(b"1.5"), Ok(Some(1.5)));
        assert_eq!(output_value(b" true"), Ok(Some(1.0)));
        assert_eq!(output_value(b""), Ok(None));
        assert_eq!(output_value(b"NaN"), Ok(None));
        assert_eq!(output_value(b"inf"), Ok(None));
        assert_eq!(output_value(b"ok"), Err(()));
        assert_eq!(output_value(b"-Infinity"), Ok(None));
        assert_eq!(output_value(b"1e308"), Ok(Some(1e308)));
        assert_eq!(output_value(b"1e309"), Err(()));
        assert_eq!(output_value(b"-2e400"), Err(()));
    }
}
