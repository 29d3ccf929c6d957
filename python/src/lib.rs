//! `chairsim._native`: the chairsim library behind the Python package.
//!
//! A thin layer: every call builds the same [`Study`] the command line
//! builds, with the same checks, and runs it with the same library calls
//! (`chairsim run` is [`chairsim::report::run_with_report`] or, for a
//! ranking study, [`chairsim::report::run_ranking_with_report`]), so a
//! Python result is the CLI's result and a bad input raises the CLI's
//! message. The Python side (`chairsim/__init__.py`) turns the files a run
//! writes into data frames.
//!
//! A run goes on a worker thread while the calling thread, with the GIL
//! released between polls, reports progress and checks for Ctrl-C every
//! 100 ms; an interrupt cancels the run ([`RunOptions::cancel`]), waits for
//! its workers and raises `KeyboardInterrupt`, with nothing written.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use chairsim::error::Error;
use chairsim::models::ModelKind;
use chairsim::run::{Backend, Precision, RunOptions, ScenarioFormat};
use chairsim::study::Study;
use chairsim::study::design::GivenDesign;

pyo3::create_exception!(
    _native,
    InputError,
    PyValueError,
    "Bad input: a study file, a design, a parameter value or an argument. The message is the \
     one `chairsim` prints (and exits 2 on): it names the file, the field and the allowed values."
);
pyo3::create_exception!(
    _native,
    ChairsimError,
    PyRuntimeError,
    "A run failed for a reason other than its input: a file that could not be written, a GPU \
     that failed."
);

/// Where argument errors point, as `command line` does for the binary.
const ARGUMENT: &str = "python";

/// The error as the binary prints it (`error: ` aside): the message and its
/// causes, joined by ": " like anyhow's `{:#}`, clipped to 1000 characters.
fn message(e: &Error) -> String {
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    chairsim::error::clipped(text, 1000)
}

fn to_py(e: Error) -> PyErr {
    if e.is_input() {
        InputError::new_err(message(&e))
    } else {
        ChairsimError::new_err(message(&e))
    }
}

fn argument_error(field: &str, text: String) -> PyErr {
    to_py(Error::input(ARGUMENT, field, text))
}

fn model_kind(name: &str) -> PyResult<ModelKind> {
    ModelKind::named(name).ok_or_else(|| {
        let names: Vec<&str> = ModelKind::names().collect();
        argument_error(
            "model",
            format!("unknown model `{name}`; allowed: {}", names.join(", ")),
        )
    })
}

/// The study a call runs: the file, or the model's defaults (every
/// parameter at its default, nothing varied), with `sets` applied as
/// `--set NAME=VALUE` overrides.
fn study_of(study: Option<PathBuf>, model: &str, sets: &[String]) -> PyResult<Study> {
    let mut s = match study {
        Some(path) => Study::from_file(&path).map_err(to_py)?,
        None => Study::from_defaults_for(model_kind(model)?),
    };
    s.apply_overrides(sets.iter().map(String::as_str))
        .map_err(to_py)?;
    Ok(s)
}

/// `chairsim params --json`: the model's parameters, as a JSON list.
#[pyfunction]
fn params_json(model: &str) -> PyResult<String> {
    let list: Vec<serde_json::Value> = model_kind(model)?
        .registry()
        .all_params()
        .map(chairsim::registry::ParamSpec::to_json)
        .collect();
    Ok(serde_json::Value::from(list).to_string())
}

/// `chairsim outputs --json`: the model's outputs, as a JSON list.
#[pyfunction]
fn outputs_json(model: &str) -> PyResult<String> {
    let list: Vec<serde_json::Value> = model_kind(model)?
        .outputs()
        .iter()
        .map(chairsim::registry::OutputSpec::to_json)
        .collect();
    Ok(serde_json::Value::from(list).to_string())
}

/// One scenario's outputs (a JSON object, as `chairsim simulate` prints
/// it), the study's warnings and, with `trace_every > 0`, the trace: its
/// column names and one list per column.
type Simulated = (String, Vec<String>, Option<(Vec<String>, Vec<Vec<f64>>)>);

/// `chairsim simulate`: the study's nominal scenario (or the model's
/// defaults) with `sets` applied; a trace row every `trace_every` steps.
#[pyfunction]
#[pyo3(signature = (study, model, sets, trace_every))]
fn simulate(
    py: Python<'_>,
    study: Option<PathBuf>,
    model: &str,
    sets: Vec<String>,
    trace_every: usize,
) -> PyResult<Simulated> {
    use chairsim::models::{Crash, Ride, crash, ride};
    let study = study_of(study, model, &sets)?;
    let warnings = study.warnings.clone();
    let (specs, values, trace) = py.detach(|| match study.model {
        ModelKind::Crash => {
            let params = study.nominal::<Crash>();
            let tables = study.tables::<Crash>();
            if trace_every == 0 {
                let values = crash::simulate(&params, tables).values().to_vec();
                (crash::CRASH_OUTPUTS, values, None)
            } else {
                let every = crash::scene::RecordEvery {
                    trace_steps: trace_every,
                    frame_steps: 0,
                };
                let r = crash::scene::simulate_recorded(&params, tables, every);
                let values = r.outcome.values().to_vec();
                (
                    crash::CRASH_OUTPUTS,
                    values,
                    Some((crash::TRACE_COLUMNS, r.trace)),
                )
            }
        }
        ModelKind::Ride => {
            let params = study.nominal::<Ride>();
            let tables = study.tables::<Ride>();
            if trace_every == 0 {
                let values = ride::simulate(&params, tables).values().to_vec();
                (ride::RIDE_OUTPUTS, values, None)
            } else {
                let (outcome, rows) = ride::simulate_traced(&params, tables, trace_every);
                (
                    ride::RIDE_OUTPUTS,
                    outcome.values().to_vec(),
                    Some((ride::RIDE_TRACE_COLUMNS, rows)),
                )
            }
        }
    });
    let mut object = serde_json::Map::new();
    for (spec, &v) in specs.iter().zip(values.iter()) {
        object.insert(spec.name.into(), chairsim::run::output_json(spec, v));
    }
    let trace = trace.map(|(columns, rows)| {
        let by_column = (0..columns.len())
            .map(|c| rows.iter().map(|r| r[c]).collect())
            .collect();
        (columns.iter().map(|c| c.to_string()).collect(), by_column)
    });
    Ok((
        serde_json::Value::Object(object).to_string(),
        warnings,
        trace,
    ))
}

/// What a finished run tells the Python side: the results directory's
/// per-scenario file (None for format "none"), its format and the study's
/// warnings.
type RunDone = (Option<PathBuf>, &'static str, Vec<String>);

/// `chairsim run`: runs the study (the file, or the model's defaults with
/// `sets`), or evaluates `design` (a Parquet file's bytes) with it, into
/// `out_dir`, which gets scenarios.*, summary.json and report.html as one
/// set (ranking.csv too for a ranking study). `progress(done, total)` is
/// called with the GIL held about every 100 ms.
#[pyfunction]
#[pyo3(signature = (study, model, sets, design, samples, seed, backend, precision, threads, out_dir, format, progress))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    study: Option<PathBuf>,
    model: &str,
    sets: Vec<String>,
    design: Option<(String, Bound<'_, PyBytes>)>,
    samples: Option<u64>,
    seed: Option<u64>,
    backend: &str,
    precision: &str,
    threads: Option<usize>,
    out_dir: PathBuf,
    format: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<RunDone> {
    let mut study = study_of(study, model, &sets)?;
    if let Some((label, bytes)) = design {
        let bytes = bytes.as_bytes().to_vec();
        let given = py
            .detach(|| GivenDesign::from_parquet_bytes(&label, bytes, study.model))
            .map_err(to_py)?;
        study = study.with_design(given).map_err(to_py)?;
    }
    let backend = match backend {
        "cpu" => Backend::Cpu,
        "gpu" => Backend::Gpu,
        "auto" => Backend::Auto,
        other => {
            return Err(argument_error(
                "backend",
                format!("unknown backend `{other}`; allowed: cpu, gpu, auto"),
            ));
        }
    };
    let precision: Precision = precision
        .parse()
        .map_err(|e: String| argument_error("precision", e))?;
    let mut format = match format {
        "parquet" => ScenarioFormat::Parquet,
        "csv" => ScenarioFormat::Csv,
        "none" => ScenarioFormat::None,
        other => {
            return Err(argument_error(
                "format",
                format!("unknown format `{other}`; allowed: parquet, csv, none"),
            ));
        }
    };
    if study.is_ranking() {
        // A ranking reads its rows back from scenarios.csv.
        format = ScenarioFormat::Csv;
    }
    if threads == Some(0) {
        return Err(argument_error(
            "threads",
            "must be at least 1 (or None: one per core)".to_string(),
        ));
    }
    let mut warnings = study.warnings.clone();
    warnings.extend(chairsim::ranking::saltelli_samples_warning(
        &study,
        samples,
        "samples =",
    ));
    let activity = Arc::new(AtomicU64::new(0));
    let cancel = Arc::new(AtomicBool::new(false));
    let opts = RunOptions {
        out_dir: out_dir.clone(),
        samples,
        seed,
        precision,
        threads,
        backend,
        format,
        activity: Some(activity.clone()),
        cancel: Some(cancel.clone()),
        ..Default::default()
    };
    let ranking = study.is_ranking();
    // A Monte Carlo run's size is known now; a ranking's largest size
    // comes with its first progress call.
    let total = AtomicU64::new(if ranking {
        0
    } else {
        let (_, _, range) = chairsim::run::planned(&study, &opts).map_err(to_py)?;
        range.end - range.start
    });
    let written = AtomicU64::new(0);
    let work = || -> chairsim::error::Result<()> {
        if ranking {
            chairsim::report::run_ranking_with_report(&study, &opts, &|done, most| {
                total.store(most, Ordering::Relaxed);
                written.store(done, Ordering::Relaxed);
            })?;
        } else {
            chairsim::report::run_with_report(&study, &opts, &|done| {
                written.store(done, Ordering::Relaxed);
            })?;
        }
        Ok(())
    };
    let outcome = std::thread::scope(|scope| -> PyResult<chairsim::error::Result<()>> {
        let worker = scope.spawn(work);
        // Whether the run finished within `polls` polls of 5 ms (None: no
        // limit), with the GIL released.
        let wait = |polls: Option<u32>| {
            py.detach(|| {
                let mut left = polls;
                while !worker.is_finished() && left != Some(0) {
                    std::thread::sleep(Duration::from_millis(5));
                    left = left.map(|n| n - 1);
                }
                worker.is_finished()
            })
        };
        let stop = |e: PyErr| {
            cancel.store(true, Ordering::Relaxed);
            // Waits for the workers to leave what they started, so that
            // nothing runs on once the exception is raised.
            wait(None);
            e
        };
        loop {
            let finished = wait(Some(20));
            py.check_signals().map_err(stop)?;
            if let Some(callback) = &progress {
                let total = total.load(Ordering::Relaxed);
                let done = written
                    .load(Ordering::Relaxed)
                    .max(activity.load(Ordering::Relaxed))
                    .min(total);
                callback.call1(py, (done, total)).map_err(stop)?;
            }
            if finished {
                break;
            }
        }
        Ok(match worker.join() {
            Ok(r) => r,
            Err(panic) => std::panic::resume_unwind(panic),
        })
    })?;
    outcome.map_err(to_py)?;
    let file = format.file_name().map(|name| out_dir.join(name));
    Ok((file, format.name(), warnings))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("ChairsimError", m.py().get_type::<ChairsimError>())?;
    m.add_function(wrap_pyfunction!(params_json, m)?)?;
    m.add_function(wrap_pyfunction!(outputs_json, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    Ok(())
}
