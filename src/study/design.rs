//! A design the user brings (`chairsim run STUDY --design FILE.csv`): one
//! row per scenario, one column per parameter, read and checked whole
//! before anything runs, by the checks `[fixed]` and `--set` use. The
//! study supplies every parameter the design does not set
//! ([`crate::study::Study::with_design`]); the run then goes
//! through the same runner as a Monte Carlo study, its scenarios in the
//! design's row order ([`crate::run::source::PointSource::Given`]).
//!
//! The file, CSV or Apache Parquet (by its `.parquet` extension): columns
//! named for parameters of the study's model, one row per scenario. Reals
//! are numbers within the parameter's valid range; booleans `true`/`false`
//! or 1/0; choices a label or its index. A column named `index` (what a
//! run's `scenarios.csv` begins with) or `__index_level_0__` (the index
//! pandas writes to Parquet) is skipped, so the inputs of an earlier run can
//! be fed back.

use std::fmt;
use std::path::Path;

use sha2::{Digest, Sha256};

use super::{check_choice, check_real, lookup_param};
use crate::error::{Error, Result};
use crate::models::ModelKind;
use crate::registry::{Kind, ParamSpec};

/// The most rows a design may have: its values are held in memory
/// (8 bytes a cell).
pub const MAX_DESIGN_ROWS: u64 = 1 << 24;

/// The most columns a design may have (more than any model has parameters).
const MAX_DESIGN_COLUMNS: usize = 256;

/// The most values a design may hold (1 GiB of f64), whatever its shape.
pub const MAX_DESIGN_CELLS: usize = 1 << 27;

/// The largest design file read (it is read whole, then checked).
pub const MAX_DESIGN_BYTES: u64 = 1 << 30;

/// A checked design: the parameters it sets, in its column order, and its
/// values row by row, as the model's parameter fields store them
/// (booleans 0/1, choices their index).
#[derive(Clone)]
pub struct GivenDesign {
    /// The file, as named on the command line (for messages and the
    /// summary).
    pub file: String,
    /// The parameters the columns set, in column order.
    pub columns: Vec<&'static ParamSpec>,
    /// Row-major values, `columns.len()` per row.
    values: Vec<f64>,
    /// SHA-256 of the file's bytes (hex): the run's identity records it.
    pub sha256: String,
}

// The fingerprint of a study is its Debug text: a design is named by its
// file and digest, not its (perhaps millions of) values.
impl fmt::Debug for GivenDesign {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GivenDesign")
            .field(
                "columns",
                &self.columns.iter().map(|s| s.name).collect::<Vec<_>>(),
            )
            .field("rows", &self.rows())
            .field("sha256", &self.sha256)
            .finish()
    }
}

impl GivenDesign {
    /// Reads and checks the design in `path` for `model`: Parquet if its
    /// name ends in `.parquet`, else CSV.
    pub fn read(path: &Path, model: ModelKind) -> Result<Self> {
        let file = path.display().to_string();
        let cannot =
            |e: std::io::Error| Error::input(&file, "design", format!("cannot read the file: {e}"));
        let size = std::fs::metadata(path).map_err(cannot)?.len();
        if size > MAX_DESIGN_BYTES {
            return Err(Error::input(
                &file,
                "design",
                format!("{size} bytes; a design file is at most {MAX_DESIGN_BYTES} (1 GiB)"),
            ));
        }
        let bytes = std::fs::read(path).map_err(cannot)?;
        if path.extension().is_some_and(|x| x == "parquet") {
            Self::from_parquet_bytes(&file, bytes, model)
        } else {
            Self::from_csv_bytes(&file, &bytes, model)
        }
    }

    /// [`GivenDesign::read`] of a Parquet file's bytes: every column a
    /// float, integer, boolean or string column without nulls.
    pub fn from_parquet_bytes(file: &str, bytes: Vec<u8>, model: ModelKind) -> Result<Self> {
        use arrow_array::{Array, cast::AsArray, types};
        use arrow_schema::DataType;
        use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
        let err = |field: String, message: String| Error::input(file, field, message);
        let digest = sha256_hex(&bytes);
        let builder = ParquetRecordBatchReaderBuilder::try_new(bytes::Bytes::from(bytes))
            .map_err(|e| err("file".into(), format!("not Parquet: {e}")))?;
        let header: Vec<String> = builder
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect();
        let mut checker = Checker::new(file, &header, model, false)?;
        let reader = builder
            .build()
            .map_err(|e| err("file".into(), format!("not Parquet: {e}")))?;
        for batch in reader {
            let batch = batch.map_err(|e| err("file".into(), format!("not Parquet: {e}")))?;
            let mut cells: Vec<Vec<Cell>> =
                vec![Vec::with_capacity(header.len()); batch.num_rows()];
            for (c, column) in batch.columns().iter().enumerate() {
                let name = &header[c];
                if column.null_count() > 0 {
                    return Err(err(
                        format!("column `{name}`"),
                        "has missing values (nulls): every scenario needs a value".into(),
                    ));
                }
                for (r, row) in cells.iter_mut().enumerate() {
                    let cell = match column.data_type() {
                        DataType::Float64 => {
                            Cell::Number(column.as_primitive::<types::Float64Type>().value(r))
                        }
                        DataType::Float32 => Cell::Number(f64::from(
                            column.as_primitive::<types::Float32Type>().value(r),
                        )),
                        DataType::Int64 => {
                            Cell::Number(column.as_primitive::<types::Int64Type>().value(r) as f64)
                        }
                        DataType::Int32 => Cell::Number(f64::from(
                            column.as_primitive::<types::Int32Type>().value(r),
                        )),
                        DataType::Boolean => Cell::Bool(column.as_boolean().value(r)),
                        DataType::Utf8 => {
                            Cell::Text(column.as_string::<i32>().value(r).to_string())
                        }
                        DataType::LargeUtf8 => {
                            Cell::Text(column.as_string::<i64>().value(r).to_string())
                        }
                        other => {
                            return Err(err(
                                format!("column `{name}`"),
                                format!(
                                    "is {other}; a design column is a float, integer, boolean or string column"
                                ),
                            ));
                        }
                    };
                    row.push(cell);
                }
            }
            for row in &cells {
                checker.push(row)?;
            }
        }
        checker.finish(digest)
    }

    /// [`GivenDesign::read`] of a CSV file's bytes, named `file` in
    /// messages.
    pub fn from_csv_bytes(file: &str, bytes: &[u8], model: ModelKind) -> Result<Self> {
        let err = |field: String, message: String| Error::input(file, field, message);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            // A short or long row gets this file's message, naming the line.
            .flexible(true)
            .from_reader(bytes);
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| err("header".into(), format!("not CSV: {e}")))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut checker = Checker::new(file, &header, model, true)?;
        for record in reader.records() {
            let line = checker.rows + 2;
            let record =
                record.map_err(|e| err(format!("line {line}"), format!("not CSV: {e}")))?;
            if record.len() != header.len() {
                return Err(err(
                    format!("line {line}"),
                    format!(
                        "{} cells where the header has {}",
                        record.len(),
                        header.len()
                    ),
                ));
            }
            let cells: Vec<Cell> = record.iter().map(|c| Cell::Text(c.to_string())).collect();
            checker.push(&cells)?;
        }
        checker.finish(sha256_hex(bytes))
    }

    /// A headerless design, its rows' cells already split (a SALib sample
    /// file: `crate::sensitivity::salib::rows_of_text`), whose columns are
    /// `header`; `bytes` is the file, for its digest. Messages name rows
    /// counted from 1 (the file's lines, blank and `#` lines aside).
    pub fn from_rows(
        file: &str,
        header: &[String],
        rows: &[Vec<String>],
        bytes: &[u8],
        model: ModelKind,
    ) -> Result<Self> {
        let mut checker = Checker::new(file, header, model, false)?;
        for row in rows {
            if row.len() != header.len() {
                return Err(Error::input(
                    file,
                    format!("row {}", checker.rows + 1),
                    format!("{} cells for {} columns", row.len(), header.len()),
                ));
            }
            let cells: Vec<Cell> = row.iter().map(|c| Cell::Text(c.clone())).collect();
            checker.push(&cells)?;
        }
        checker.finish(sha256_hex(bytes))
    }

    /// Scenarios (rows).
    pub fn rows(&self) -> u64 {
        (self.values.len() / self.columns.len()) as u64
    }

    /// Row `i`'s values, in column order.
    pub fn row(&self, i: u64) -> &[f64] {
        let w = self.columns.len();
        let start = i as usize * w;
        &self.values[start..start + w]
    }
}

/// One cell of a design file as read.
#[derive(Clone, Debug)]
enum Cell {
    /// CSV, or a Parquet string column.
    Text(String),
    Number(f64),
    Bool(bool),
}

impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Cell::Text(t) => f.write_str(t),
            Cell::Number(x) => write!(f, "{x}"),
            Cell::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// The checks both formats share: the header, then row after row.
struct Checker<'a> {
    file: &'a str,
    model: ModelKind,
    /// Which column sets which parameter (None: a skipped index column).
    columns: Vec<Option<&'static ParamSpec>>,
    /// The parameters set: the values per row.
    width: usize,
    values: Vec<f64>,
    rows: u64,
    /// A CSV file, whose messages also name the line (a Parquet file has
    /// none).
    lines: bool,
}

impl<'a> Checker<'a> {
    fn new(file: &'a str, header: &[String], model: ModelKind, lines: bool) -> Result<Self> {
        let err = |field: String, message: String| Error::input(file, field, message);
        if header.len() > MAX_DESIGN_COLUMNS {
            return Err(err(
                "header".into(),
                format!(
                    "{} columns; a design has at most {MAX_DESIGN_COLUMNS}",
                    header.len()
                ),
            ));
        }
        let mut columns: Vec<Option<&'static ParamSpec>> = Vec::with_capacity(header.len());
        for (c, name) in header.iter().enumerate() {
            let field = format!("{name} (column {})", c + 1);
            if name == "index" || name == "__index_level_0__" {
                columns.push(None);
                continue;
            }
            let spec = lookup_param(model, file, &field, name)?;
            if matches!(spec.kind, Kind::Path) {
                return Err(err(
                    field,
                    "a file parameter cannot vary row by row; set it in the study's [fixed]".into(),
                ));
            }
            if columns.iter().flatten().any(|s| s.name == name.as_str()) {
                return Err(err(field, "named twice".into()));
            }
            columns.push(Some(spec));
        }
        if columns.iter().flatten().next().is_none() {
            return Err(err(
                "header".into(),
                "names no parameter: the columns are named for the parameters they set".into(),
            ));
        }
        let width = columns.iter().flatten().count();
        Ok(Checker {
            file,
            model,
            columns,
            width,
            values: Vec::new(),
            rows: 0,
            lines,
        })
    }

    /// The next row's cells (one per header column).
    fn push(&mut self, cells: &[Cell]) -> Result<()> {
        self.rows += 1;
        let row = self.rows;
        if row > MAX_DESIGN_ROWS {
            return Err(Error::input(
                self.file,
                format!("row {row}"),
                format!("a design has at most {MAX_DESIGN_ROWS} (2^24) rows"),
            ));
        }
        if self.values.len() + self.width > MAX_DESIGN_CELLS {
            return Err(Error::input(
                self.file,
                format!("row {row}"),
                format!("a design holds at most {MAX_DESIGN_CELLS} (2^27) values"),
            ));
        }
        for (cell, spec) in cells.iter().zip(&self.columns) {
            let Some(spec) = spec else { continue };
            let field = if self.lines {
                // The header is line 1.
                format!("{} at row {row} (line {})", spec.name, row + 1)
            } else {
                format!("{} at row {row}", spec.name)
            };
            let value = parse_cell(self.model, self.file, &field, spec, cell)?;
            self.values.push(value);
        }
        Ok(())
    }

    fn finish(self, sha256: String) -> Result<GivenDesign> {
        if self.rows == 0 {
            return Err(Error::input(
                self.file,
                "rows",
                "no rows: one row per scenario",
            ));
        }
        Ok(GivenDesign {
            file: self.file.to_string(),
            columns: self.columns.into_iter().flatten().collect(),
            values: self.values,
            sha256,
        })
    }
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// One cell as the parameter's field stores it, checked as `[fixed]` and
/// `--set` check a value (`file` and `field` name it in errors); a design
/// also takes booleans as 1/0 and choices by index.
fn parse_cell(
    model: ModelKind,
    file: &str,
    field: &str,
    spec: &ParamSpec,
    cell: &Cell,
) -> Result<f64> {
    let err = |m: String| Error::input(file, field, m);
    let number = match cell {
        Cell::Number(x) => Some(*x),
        Cell::Text(t) => t.parse::<f64>().ok(),
        Cell::Bool(_) => None,
    };
    match spec.kind {
        Kind::Real => {
            let x = number.ok_or_else(|| err(format!("`{cell}` is not a number")))?;
            check_real(model, file, field, spec, x)
        }
        Kind::Bool => match (cell, number) {
            (Cell::Bool(b), _) => Ok(f64::from(u8::from(*b))),
            (Cell::Text(t), _) if t == "true" => Ok(1.0),
            (Cell::Text(t), _) if t == "false" => Ok(0.0),
            (_, Some(x)) if x == 0.0 || x == 1.0 => Ok(x),
            _ => Err(err(format!("`{cell}` is not true, false, 1 or 0"))),
        },
        Kind::Choice(labels) => match (cell, number) {
            (_, Some(x)) if x >= 0.0 && x.fract() == 0.0 && (x as usize) < labels.len() => Ok(x),
            (Cell::Text(t), None) => check_choice(file, field, spec, labels, t),
            _ => Err(err(format!(
                "`{cell}` is not one of {} (or its index, 0 to {})",
                spec.allowed_text(),
                labels.len() - 1
            ))),
        },
        // The header refuses the file parameters.
        Kind::Path => Err(err("a file parameter cannot vary row by row".into())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<GivenDesign> {
        GivenDesign::from_csv_bytes("d.csv", text.as_bytes(), ModelKind::Crash)
    }

    #[test]
    fn reads_rows_in_order_with_labels_and_booleans() {
        let d =
            read("index,mu_seat,pulse_shape,lap_belt\n0,0.3,triangle,true\n1,0.5,0,0\n").unwrap();
        let names: Vec<&str> = d.columns.iter().map(|s| s.name).collect();
        assert_eq!(names, ["mu_seat", "pulse_shape", "lap_belt"]);
        assert_eq!(d.rows(), 2);
        let triangle = match ModelKind::Crash
            .params()
            .iter()
            .find(|p| p.name == "pulse_shape")
            .unwrap()
            .kind
        {
            Kind::Choice(l) => l.iter().position(|x| *x == "triangle").unwrap() as f64,
            _ => unreachable!(),
        };
        assert_eq!(d.row(0), [0.3, triangle, 1.0]);
        assert_eq!(d.row(1), [0.5, 0.0, 0.0]);
        assert_eq!(d.sha256.len(), 64);
    }

    #[test]
    fn an_unknown_column_names_the_nearest_parameter() {
        let e = read("mu_seta\n0.3\n").unwrap_err().to_string();
        assert!(
            e.contains("d.csv") && e.contains("`mu_seta (column 1)`"),
            "{e}"
        );
        assert!(e.contains("did you mean `mu_seat`"), "{e}");
    }

    #[test]
    fn an_out_of_range_value_names_its_row_and_column() {
        let e = read("mu_seat,pulse_peak_g\n0.3,5\n0.4,5000\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`pulse_peak_g at row 2 (line 3)`"), "{e}");
        assert!(e.contains("is out of range: allowed 0 to 60"), "{e}");
    }

    fn parquet_of(batch: &arrow_array::RecordBatch) -> Vec<u8> {
        let mut bytes = Vec::new();
        let mut w = parquet::arrow::ArrowWriter::try_new(&mut bytes, batch.schema(), None).unwrap();
        w.write(batch).unwrap();
        w.close().unwrap();
        bytes
    }

    #[test]
    fn reads_a_parquet_design_as_its_csv_twin() {
        use std::sync::Arc;

        use arrow_array::{
            ArrayRef, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray,
        };
        let columns: Vec<(&str, ArrayRef)> = vec![
            ("__index_level_0__", Arc::new(Int64Array::from(vec![0, 1]))),
            ("mu_seat", Arc::new(Float64Array::from(vec![0.3, 0.5]))),
            (
                "pulse_shape",
                Arc::new(StringArray::from(vec!["triangle", "half_sine"])),
            ),
            ("lap_belt", Arc::new(BooleanArray::from(vec![true, false]))),
            ("pulse_peak_g", Arc::new(Int64Array::from(vec![4, 9]))),
        ];
        let batch = RecordBatch::try_from_iter(columns).unwrap();
        let bytes = parquet_of(&batch);
        let p = GivenDesign::from_parquet_bytes("d.parquet", bytes, ModelKind::Crash).unwrap();
        let c = read(
            "mu_seat,pulse_shape,lap_belt,pulse_peak_g\n0.3,triangle,true,4\n0.5,half_sine,0,9\n",
        )
        .unwrap();
        assert_eq!(p.columns.len(), 4);
        assert_eq!((p.row(0), p.row(1)), (c.row(0), c.row(1)));
        // A null is a missing value, not a zero.
        let batch = RecordBatch::try_from_iter(vec![(
            "mu_seat",
            Arc::new(Float64Array::from(vec![Some(0.3), None])) as ArrayRef,
        )])
        .unwrap();
        let bytes = parquet_of(&batch);
        let e = GivenDesign::from_parquet_bytes("d.parquet", bytes, ModelKind::Crash)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("column `mu_seat`") && e.contains("missing values"),
            "{e}"
        );
        // A Parquet file has rows but no lines: the message names the row.
        let batch = RecordBatch::try_from_iter(vec![(
            "pulse_peak_g",
            Arc::new(Float64Array::from(vec![5.0, 5000.0])) as ArrayRef,
        )])
        .unwrap();
        let bytes = parquet_of(&batch);
        let e = GivenDesign::from_parquet_bytes("d.parquet", bytes, ModelKind::Crash)
            .unwrap_err()
            .to_string();
        assert!(e.contains("field `pulse_peak_g at row 2`:"), "{e}");
    }

    #[test]
    fn refuses_what_is_not_a_design() {
        for (text, what) in [
            ("", "no parameter"),
            ("mu_seat\n", "no rows"),
            ("mu_seat,mu_seat\n0.3,0.3\n", "named twice"),
            ("mu_seat\nNaN\n", "must be a finite number"),
            ("mu_seat\nabc\n", "not a number"),
            (
                "mu_seat,pulse_peak_g\n0.3\n",
                "1 cells where the header has 2",
            ),
            ("pulse_file\nx.csv\n", "cannot vary row by row"),
            ("lap_belt\nmaybe\n", "not true, false"),
        ] {
            let e = read(text).unwrap_err().to_string();
            assert!(e.contains(what), "{text:?}: {e}");
        }
    }
}
