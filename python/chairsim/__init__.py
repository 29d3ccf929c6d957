"""chairsim from Python: crash and ride simulation of wheelchair occupants.

The same library as the ``chairsim`` command line, called in process:

* :func:`params` and :func:`outputs` list a model's parameters and outputs
  (``chairsim params --json``, ``chairsim outputs --json``);
* :func:`simulate` runs one scenario and returns its outputs, and its trace
  as a data frame (``chairsim simulate``);
* :func:`run` runs a study file (``chairsim run``) and returns the
  per-scenario table and summary.json;
* :func:`evaluate` runs a design you bring, one scenario per row, in row
  order (``chairsim run --design``): a pandas, polars or pyarrow table whose
  columns are parameter names.

Long calls release the GIL, show a progress bar (tqdm, in terminals and
notebooks) and stop on Ctrl-C with ``KeyboardInterrupt``,
leaving no files behind. Bad input raises :class:`InputError` with the
message the command line prints; other failures :class:`ChairsimError`.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, overload

from . import _native
from ._native import ChairsimError, InputError

if TYPE_CHECKING:
    import pandas
    import pyarrow

__all__ = [
    "ChairsimError",
    "InputError",
    "evaluate",
    "outputs",
    "params",
    "run",
    "simulate",
]

Model = Literal["crash", "ride"]
Backend = Literal["cpu", "gpu", "auto"]
Precision = Literal["f64", "f32"]
Frame = Literal["pandas", "arrow"]
StudyPath = str | os.PathLike[str]
#: ``True``: a tqdm bar (shown on a terminal or in a notebook, hidden when
#: output is piped); ``False``: none; a callable: called as
#: ``progress(done, total)`` about ten times a second.
Progress = bool | Callable[[int, int], Any] | None


def params(model: Model = "crash") -> list[dict[str, Any]]:
    """The model's parameters, as ``chairsim params --json`` lists them.

    Each is a dict with ``name``, ``unit``, ``doc``, ``kind`` (``real``,
    ``bool``, ``choice`` or ``path``) and ``default``; a real also has its
    valid range (``min``, ``max``: values outside are rejected) and its
    typical range (``typical_min``, ``typical_max``); a choice its
    ``values``.
    """
    return json.loads(_native.params_json(model))


def outputs(model: Model = "crash") -> list[dict[str, Any]]:
    """The model's outputs, as ``chairsim outputs --json`` lists them.

    Each is a dict with ``name``, ``unit``, ``doc``, ``kind`` (``real``,
    ``bool`` or ``label``, with ``values``), ``headline``,
    ``ranked_by_default`` and ``defined_when``: the boolean output whose
    event the output measures (``impact_speed_mps`` exists only given a
    ``contact``); where the event did not happen the value is missing.
    """
    return json.loads(_native.outputs_json(model))


def _setting(name: str, value: Any) -> str:
    """A ``NAME=VALUE`` override as ``--set`` takes it."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, os.PathLike):
        text = os.fspath(value)
    elif isinstance(value, float):
        text = repr(value)
    else:
        text = str(value)
    return f"{name}={text}"


def _settings(values: Mapping[str, Any] | None) -> list[str]:
    return [_setting(k, v) for k, v in (values or {}).items()]


def _warn(messages: list[str]) -> None:
    for m in messages:
        warnings.warn(m, stacklevel=3)


def _path(study: StudyPath | None) -> str | None:
    return None if study is None else os.fspath(study)


@overload
def simulate(
    *,
    model: Model = ...,
    study: StudyPath | None = ...,
    trace: Literal[False] = ...,
    trace_every: int = ...,
    **params: Any,
) -> dict[str, Any]: ...
@overload
def simulate(
    *,
    model: Model = ...,
    study: StudyPath | None = ...,
    trace: Literal[True],
    trace_every: int = ...,
    **params: Any,
) -> tuple[dict[str, Any], pandas.DataFrame]: ...
def simulate(
    *,
    model: Model = "crash",
    study: StudyPath | None = None,
    trace: bool = False,
    trace_every: int = 1,
    **params: Any,
) -> dict[str, Any] | tuple[dict[str, Any], pandas.DataFrame]:
    """Simulates one scenario: ``chairsim simulate --set NAME=VALUE ...``.

    The scenario is the study's nominal one (its fixed values, every varied
    parameter at its median) or, without ``study``, the model's defaults,
    with ``params`` set on top (``mu_seat=0.3``, ``lap_belt=True``,
    ``obstacle="table"``), checked as the command line checks them.

    Returns the outputs as a dict, name to value: a float, a bool, a label
    (``status``, ``contact_part``) or ``None`` for a value that does not
    exist (the impact speed of a scenario without contact). With
    ``trace=True``, also the trace as a pandas DataFrame, one row every
    ``trace_every`` integration steps (the columns of ``simulate --trace``).
    """
    if isinstance(trace_every, bool) or not isinstance(trace_every, int) or trace_every < 1:
        raise InputError(
            "python: field `trace_every`: expected a whole number of steps "
            f"of at least 1, found {trace_every!r}"
        )
    values, notes, traced = _native.simulate(
        _path(study), model, _settings(params), trace_every if trace else 0
    )
    _warn(notes)
    result = json.loads(values)
    if not trace:
        return result
    import pandas

    assert traced is not None
    columns, data = traced
    return result, pandas.DataFrame(dict(zip(columns, data)))


def _progress_callback(
    progress: Progress, label: str
) -> tuple[Callable[[int, int], Any] | None, Callable[[], None]]:
    """The callback the native run calls, and what closes its bar."""
    if progress is False:
        return None, lambda: None
    if callable(progress):
        return progress, lambda: None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, lambda: None
    # disable=None: hidden when the output is not a terminal (a notebook's
    # widget shows regardless), as the command line's bar.
    bar = tqdm(
        total=0,
        desc=label,
        unit=" scenarios",
        disable=None if progress is None else False,
        file=sys.stderr,
    )

    def update(done: int, total: int) -> None:
        if total and bar.total != total:
            bar.total = total
            bar.refresh()
        if done > bar.n:
            bar.update(done - bar.n)

    return update, bar.close


def _read_results(
    file: str | None, fmt: str, out: Path, frame: Frame
) -> tuple[pandas.DataFrame | pyarrow.Table | None, dict[str, Any]]:
    import pyarrow
    import pyarrow.csv
    import pyarrow.parquet

    with open(out / "summary.json", encoding="utf-8") as f:
        summary = json.load(f)
    ranking = out / "ranking.csv"
    if ranking.exists():
        table = pyarrow.csv.read_csv(ranking)
        summary["ranking_table"] = table.to_pandas() if frame == "pandas" else table
    if file is None:
        return None, summary
    if fmt == "parquet":
        table = pyarrow.parquet.read_table(file)
    else:
        # Every text column as text (labels like "ok"); empty cells missing.
        options = pyarrow.csv.ConvertOptions(strings_can_be_null=True)
        table = pyarrow.csv.read_csv(file, convert_options=options)
    if frame == "arrow":
        return table, summary
    return table.to_pandas(), summary


def _check_frame(frame: str) -> None:
    if frame not in ("pandas", "arrow"):
        raise InputError(f"python: field `frame`: unknown frame `{frame}`; allowed: pandas, arrow")


def _run(
    *,
    study: StudyPath | None,
    model: str,
    sets: list[str],
    design: tuple[str, bytes] | None,
    samples: int | None,
    seed: int | None,
    backend: str,
    precision: str,
    threads: int | None,
    out_dir: StudyPath | None,
    fmt: str,
    frame: Frame,
    progress: Progress,
    label: str,
) -> tuple[pandas.DataFrame | pyarrow.Table | None, dict[str, Any]]:
    _check_frame(frame)
    callback, close = _progress_callback(progress, label)
    with tempfile.TemporaryDirectory(prefix="chairsim-") as scratch:
        # A run puts its files in place together; a fresh directory holds
        # only this run's.
        out = Path(out_dir) if out_dir is not None else Path(scratch) / "run"
        try:
            file, written, notes = _native.run(
                _path(study),
                model,
                sets,
                design,
                samples,
                seed,
                backend,
                precision,
                threads,
                os.fspath(out),
                fmt,
                callback,
            )
        finally:
            close()
        _warn(notes)
        return _read_results(None if file is None else os.fspath(file), written, out, frame)


def run(
    study: StudyPath,
    *,
    samples: int | None = None,
    seed: int | None = None,
    backend: Backend = "cpu",
    precision: Precision = "f64",
    threads: int | None = None,
    out_dir: StudyPath | None = None,
    format: Literal["parquet", "csv"] = "parquet",
    frame: Frame = "pandas",
    progress: Progress = None,
) -> tuple[pandas.DataFrame | pyarrow.Table, dict[str, Any]]:
    """Runs a study file: ``chairsim run STUDY``.

    ``samples`` and ``seed`` override the study's; ``backend`` is the CPU
    engine, the WGSL engine (``"gpu"``, which computes in ``"f32"``) or
    ``"auto"`` (the GPU if one works, else the CPU); ``threads`` the CPU
    engine's worker threads (one per core by default).

    Returns the per-scenario table (one row per scenario in index order:
    ``index``, the varied inputs and the study's outputs, missing values as
    NaN or None) as a pandas DataFrame, or with ``frame="arrow"`` a pyarrow
    Table, and summary.json as a dict. A ranking study (``sampler =
    "saltelli"`` or ``"morris"``) is ranked as ``chairsim run`` ranks it; its
    ranking.csv is also in the summary under ``ranking_table``.

    With ``out_dir`` the run's files (scenarios.parquet or scenarios.csv,
    summary.json, report.html) are kept there, as the command line writes
    them; without, they are read and removed.
    """
    if format not in ("parquet", "csv"):
        raise InputError(
            f"python: field `format`: unknown format `{format}`; allowed: parquet, csv"
        )
    table, summary = _run(
        study=study,
        model="crash",
        sets=[],
        design=None,
        samples=samples,
        seed=seed,
        backend=backend,
        precision=precision,
        threads=threads,
        out_dir=out_dir,
        fmt=format,
        frame=frame,
        progress=progress,
        label=Path(study).stem,
    )
    assert table is not None
    return table, summary


def _design_table(design: Any) -> pyarrow.Table:
    """A design as a pyarrow Table: from pandas (its index dropped),
    polars, pyarrow or a dict of columns; categories as their labels,
    small integers and floats widened."""
    import pyarrow

    if isinstance(design, pyarrow.Table):
        table = design
    elif type(design).__module__.startswith("polars"):
        table = design.to_arrow()
    elif hasattr(design, "columns") and hasattr(design, "iloc"):
        table = pyarrow.Table.from_pandas(design, preserve_index=False)
    elif isinstance(design, Mapping):
        table = pyarrow.table(dict(design))
    else:
        raise InputError(
            "python: field `design`: expected a pandas, polars or pyarrow table "
            f"or a dict of columns, found {type(design).__name__}"
        )
    columns = []
    for field, column in zip(table.schema, table.columns):
        t = field.type
        if pyarrow.types.is_dictionary(t):
            t = t.value_type
        if pyarrow.types.is_integer(t):
            t = pyarrow.int64()
        elif pyarrow.types.is_floating(t):
            t = pyarrow.float64()
        elif getattr(pyarrow.types, "is_string_view", lambda _: False)(t):
            t = pyarrow.large_string()
        columns.append(column.cast(t) if t != field.type else column)
    return pyarrow.Table.from_arrays(columns, names=table.column_names)


def evaluate(
    design: Any,
    *,
    model: Model = "crash",
    study: StudyPath | None = None,
    fixed: Mapping[str, Any] | None = None,
    backend: Backend = "cpu",
    precision: Precision = "f64",
    threads: int | None = None,
    frame: Frame = "pandas",
    progress: Progress = None,
) -> pandas.DataFrame | pyarrow.Table:
    """Evaluates a design you bring: ``chairsim run --design``.

    ``design`` is a table (pandas or polars DataFrame, pyarrow Table, or a
    dict of columns) with one row per scenario and one column per parameter
    (numbers; ``True``/``False`` or ``"true"``/``"false"`` for booleans;
    labels for choices). Each scenario is the model's defaults (or the
    ``study`` file's fixed values) with ``fixed`` set on top, then the row's
    values. Every value is checked as a study file's is: an unknown column
    raises :class:`InputError` naming the nearest parameter, a value out of
    range names its row (counted from 1, as in the file) and column.

    Returns one row per design row, in the design's order (a pandas
    DataFrame keeps the design's index): ``index``, the design's columns as
    run and every output of the model (or the study's ``outputs``); a value
    that does not exist is NaN (numbers) or None (labels).
    """
    import pyarrow
    import pyarrow.parquet

    table = _design_table(design)
    sink = pyarrow.BufferOutputStream()
    pyarrow.parquet.write_table(table, sink)
    label = "design" if study is None else f"design for {os.fspath(study)}"
    result, _ = _run(
        study=study,
        model=model,
        sets=_settings(fixed),
        design=(label, sink.getvalue().to_pybytes()),
        samples=None,
        seed=None,
        backend=backend,
        precision=precision,
        threads=threads,
        out_dir=None,
        fmt="parquet",
        frame=frame,
        progress=progress,
        label="evaluate",
    )
    assert result is not None
    if frame == "pandas" and hasattr(design, "index") and hasattr(design, "iloc"):
        result.index = design.index
    return result
