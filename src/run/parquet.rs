//! `scenarios.parquet`: a run's per-scenario rows as Apache Parquet
//! (`chairsim run --format parquet`), the columnar twin of scenarios.csv.
//!
//! The columns are scenarios.csv's, in its order, typed: `index` a u64,
//! each varied input a float64 (booleans `bool`, choices their label as a
//! string), each output a float of the run's precision (float32 for an f32
//! run, so nothing is claimed the run did not compute), booleans `bool` and
//! labels (`status`, `contact_part`) strings. A value that does not exist
//! (the impact speed of a scenario with no contact) is null, as its cell is
//! empty in the CSV; a non-finite result stays NaN or ±inf. Each field's
//! Arrow metadata holds its `unit` and `description`; the schema's metadata
//! holds the study (`chairsim.study`: name, model, sampler, seed, precision,
//! the varied inputs' distributions and the fixed inputs), and the file's
//! key-value metadata the run's whole summary.json (`chairsim.summary`,
//! written with the footer), so a file read on its own says what it is.
//! pandas, polars and pyarrow read it directly.
//!
//! Row groups of one block (65 536 scenarios) keep memory flat however
//! long the run; pages are Snappy-compressed; dictionary encoding is on
//! for the string columns only (a float column's values are all distinct).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::builder::{BooleanBuilder, Float32Builder, Float64Builder, StringBuilder};
use arrow_array::{ArrayRef, RecordBatch, UInt64Array};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;
use serde_json::Value;

use crate::error::{Error, Result};
use crate::registry::{Kind, OutputKind, OutputSpec};
use crate::run::fold::{BLOCK_CHUNKS, CHUNK, Row};
use crate::run::output::AtomicFile;
use crate::study::Study;

/// The file's name in a results directory.
pub const FILE: &str = "scenarios.parquet";

/// The key of the run's summary.json in the file's key-value metadata.
pub const SUMMARY_KEY: &str = "chairsim.summary";

/// Scenarios per row group: one block.
const ROW_GROUP: usize = (CHUNK * BLOCK_CHUNKS) as usize;

/// The key of the study (what the run is, before it runs) in the Arrow
/// schema's metadata, which pyarrow shows as `schema.metadata`.
pub const STUDY_KEY: &str = "chairsim.study";

/// The columns of a run of `study` writing `outputs`, as [`super::csv_header`]
/// names them (a plain point set's: `index` first), with `about` (the
/// study, [`STUDY_KEY`]) in the schema's metadata.
pub(crate) fn schema(study: &Study, outputs: &[usize], f32_out: bool, about: &Value) -> SchemaRef {
    let meta = |unit: &str, doc: &str| {
        HashMap::from([
            ("unit".to_string(), unit.to_string()),
            ("description".to_string(), doc.to_string()),
        ])
    };
    let mut fields = vec![
        Field::new("index", DataType::UInt64, false)
            .with_metadata(meta("-", "the scenario's index in the study's point set")),
    ];
    for v in &study.varied {
        let spec = v.spec();
        let ty = match spec.kind {
            Kind::Real | Kind::Path => DataType::Float64,
            Kind::Bool => DataType::Boolean,
            Kind::Choice(_) => DataType::Utf8,
        };
        fields.push(Field::new(v.name, ty, false).with_metadata(meta(spec.unit, spec.doc)));
    }
    let specs = study.output_specs();
    for &o in outputs {
        let spec = &specs[o];
        let ty = match spec.kind {
            OutputKind::Real if f32_out => DataType::Float32,
            OutputKind::Real => DataType::Float64,
            OutputKind::Bool => DataType::Boolean,
            OutputKind::Label(_) => DataType::Utf8,
        };
        let nullable = spec.defined_when.is_some();
        fields.push(Field::new(spec.name, ty, nullable).with_metadata(meta(spec.unit, spec.doc)));
    }
    let about = HashMap::from([(STUDY_KEY.to_string(), about.to_string())]);
    Arc::new(Schema::new(fields).with_metadata(about))
}

/// The record batch of `rows`, the scenarios from index `first` on: made
/// on a worker thread, so only the encoding is left to the writer.
pub(crate) fn batch(
    schema: &SchemaRef,
    study: &Study,
    outputs: &[usize],
    first: u64,
    rows: &[Row],
    f32_out: bool,
) -> RecordBatch {
    let n = rows.len();
    let mut columns: Vec<ArrayRef> = Vec::with_capacity(schema.fields().len());
    columns.push(Arc::new(UInt64Array::from_iter_values(
        first..first + n as u64,
    )));
    for (j, v) in study.varied.iter().enumerate() {
        let value = |r: &Row| r.inputs[j];
        columns.push(match v.spec().kind {
            Kind::Real | Kind::Path => {
                let mut b = Float64Builder::with_capacity(n);
                rows.iter().for_each(|r| b.append_value(value(r)));
                Arc::new(b.finish())
            }
            Kind::Bool => {
                let mut b = BooleanBuilder::with_capacity(n);
                rows.iter().for_each(|r| b.append_value(value(r) != 0.0));
                Arc::new(b.finish())
            }
            Kind::Choice(labels) => {
                let mut b = StringBuilder::with_capacity(n, 8 * n);
                for r in rows {
                    match labels.get(value(r) as usize) {
                        Some(l) => b.append_value(l),
                        None => b.append_value(value(r).to_string()),
                    }
                }
                Arc::new(b.finish())
            }
        });
    }
    let specs = study.output_specs();
    for &o in outputs {
        let spec = &specs[o];
        let event = OutputSpec::event_index(specs, o);
        let defined = |r: &Row| OutputSpec::is_defined(event, &r.outputs);
        columns.push(match spec.kind {
            OutputKind::Real if f32_out => {
                let mut b = Float32Builder::with_capacity(n);
                for r in rows {
                    b.append_option(defined(r).then_some(r.outputs[o] as f32));
                }
                Arc::new(b.finish())
            }
            OutputKind::Real => {
                let mut b = Float64Builder::with_capacity(n);
                for r in rows {
                    b.append_option(defined(r).then_some(r.outputs[o]));
                }
                Arc::new(b.finish())
            }
            OutputKind::Bool => {
                let mut b = BooleanBuilder::with_capacity(n);
                for r in rows {
                    b.append_option(defined(r).then_some(r.outputs[o] != 0.0));
                }
                Arc::new(b.finish())
            }
            OutputKind::Label(_) => {
                let mut b = StringBuilder::with_capacity(n, 8 * n);
                let mut text = String::new();
                for r in rows {
                    if defined(r) {
                        text.clear();
                        super::write_output(&mut text, spec, r.outputs[o], f32_out);
                        b.append_value(&text);
                    } else {
                        b.append_null();
                    }
                }
                Arc::new(b.finish())
            }
        });
    }
    RecordBatch::try_new(schema.clone(), columns).expect("columns built to the schema")
}

/// scenarios.parquet being written: into a temporary file that
/// [`ParquetRows::finish`] hands back to be put in place with the run's
/// other files.
pub(crate) struct ParquetRows {
    path: PathBuf,
    writer: ArrowWriter<AtomicFile>,
}

impl ParquetRows {
    /// Starts `path` (its temporary file) with `schema`.
    pub(crate) fn create(path: &Path, schema: &SchemaRef) -> Result<Self> {
        let file = AtomicFile::create(path)?;
        let mut props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_dictionary_enabled(false)
            .set_max_row_group_row_count(Some(ROW_GROUP))
            .set_created_by(format!("chairsim {}", env!("CARGO_PKG_VERSION")));
        for f in schema.fields() {
            if f.data_type() == &DataType::Utf8 {
                props =
                    props.set_column_dictionary_enabled(ColumnPath::from(f.name().as_str()), true);
            }
        }
        let writer = ArrowWriter::try_new(file, schema.clone(), Some(props.build()))
            .map_err(|e| parquet_error(path, e))?;
        Ok(ParquetRows {
            path: path.to_path_buf(),
            writer,
        })
    }

    pub(crate) fn write(&mut self, batch: &RecordBatch) -> Result<()> {
        self.writer
            .write(batch)
            .map_err(|e| parquet_error(&self.path, e))
    }

    /// Writes the footer with `summary` (the run's summary.json) in the
    /// metadata and returns the complete file, not yet in place.
    pub(crate) fn finish(mut self, summary: &Value) -> Result<AtomicFile> {
        let text = serde_json::to_string(summary).expect("JSON values serialise");
        self.writer
            .append_key_value_metadata(KeyValue::new(SUMMARY_KEY.to_string(), text));
        let path = self.path;
        self.writer
            .into_inner()
            .map_err(|e| parquet_error(&path, e))
    }
}

/// A Parquet writer's error as chairsim's: an I/O failure keeps its cause
/// (a full disk reads "no space left on device").
fn parquet_error(path: &Path, e: parquet::errors::ParquetError) -> Error {
    match e {
        parquet::errors::ParquetError::External(inner) => {
            match inner.downcast::<std::io::Error>() {
                Ok(io) => Error::io("cannot write", path, *io),
                Err(other) => Error::io("cannot write", path, std::io::Error::other(other)),
            }
        }
        other => Error::io(
            "cannot write",
            path,
            std::io::Error::other(other.to_string()),
        ),
    }
}
