"""The Python package against the command line it wraps, and against its
own promises: row order, missing values, errors, the GIL and Ctrl-C.

The command-line comparisons need the `chairsim` binary: CHAIRSIM_BIN, or
the repository's target/release/chairsim (`cargo build --release`).
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import chairsim
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

REPO = Path(__file__).resolve().parents[2]
STUDIES = REPO / "studies"


def binary() -> Path:
    named = os.environ.get("CHAIRSIM_BIN")
    if named:
        path = Path(named)
        assert path.is_file(), f"CHAIRSIM_BIN={named} is not a file"
        return path
    path = REPO / "target" / "release" / "chairsim"
    if not path.is_file():
        pytest.skip("no chairsim binary: set CHAIRSIM_BIN or run cargo build --release")
    return path


def cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(binary()), *args], capture_output=True, text=True, cwd=cwd, check=False
    )


def cli_json(*args: str):
    done = cli(*args)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def same(a, b) -> bool:
    """Equal, with NaN equal to NaN and None."""
    if isinstance(a, float) and math.isnan(a):
        return b is None or (isinstance(b, float) and math.isnan(b))
    return a == b


# ---------------------------------------------------------------------------
# params, outputs, simulate


@pytest.mark.parametrize("model", ["crash", "ride"])
def test_params_and_outputs_are_the_command_lines(model):
    assert chairsim.params(model) == cli_json("params", "--json", "--model", model)
    assert chairsim.outputs(model) == cli_json("outputs", "--json", "--model", model)


def test_simulate_is_chairsim_simulate():
    sets = {"mu_seat": 0.3, "lap_belt": True, "obstacle": "bulkhead", "pulse_peak_g": 7.5}
    args = [f"--set={k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in sets.items()]
    assert chairsim.simulate(**sets) == cli_json("simulate", *args)
    ride = chairsim.simulate(model="ride", speed_mps=1.2)
    assert ride == cli_json("simulate", "--model", "ride", "--set", "speed_mps=1.2")
    # A study's nominal scenario, with a value set on top.
    study = STUDIES / "rail-reference.toml"
    assert chairsim.simulate(study=study, mu_seat=0.5) == cli_json(
        "simulate", str(study), "--set", "mu_seat=0.5"
    )


def test_a_value_that_does_not_exist_is_none():
    out = chairsim.simulate(obstacle="none")
    assert out["contact"] is False
    assert out["impact_speed_mps"] is None
    assert out["status"] == "ok"


def test_the_trace_is_the_command_lines(tmp_path):
    outputs, trace = chairsim.simulate(mu_seat=0.4, trace=True, trace_every=5)
    assert outputs == chairsim.simulate(mu_seat=0.4)
    path = tmp_path / "trace.csv"
    done = cli("simulate", "--set", "mu_seat=0.4", "--trace", str(path), "--trace-every", "5")
    assert done.returncode == 0, done.stderr
    written = pd.read_csv(path)
    assert list(trace.columns) == list(written.columns)
    assert len(trace) == len(written) > 100
    # The file prints time to the nanosecond; every other value round-trips.
    assert (trace["time_s"] - written["time_s"]).abs().max() < 1e-9
    rest = [c for c in trace.columns if c != "time_s"]
    pd.testing.assert_frame_equal(trace[rest], written[rest], check_exact=True, check_dtype=False)
    assert trace["time_s"].is_monotonic_increasing


def test_bad_values_raise_the_command_lines_message():
    with pytest.raises(
        chairsim.InputError, match=r"--set: field `mu_seat`: 3 is out of range: allowed 0 to 2"
    ):
        chairsim.simulate(mu_seat=3)
    with pytest.raises(chairsim.InputError, match="did you mean `mu_seat`"):
        chairsim.simulate(mu_sea=0.3)
    with pytest.raises(chairsim.InputError, match="unknown model `bus`"):
        chairsim.simulate(model="bus")
    with pytest.raises(chairsim.InputError, match="cannot read `no-such-study.toml`"):
        chairsim.run("no-such-study.toml")
    # The exception is a ValueError, for callers that catch those.
    assert issubclass(chairsim.InputError, ValueError)


# ---------------------------------------------------------------------------
# evaluate


def design_frame() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "mu_seat": [0.3, 0.45, 0.6, 0.35],
            "pulse_peak_g": [4, 5, 6, 8],
            "lap_belt": [True, False, False, True],
            "obstacle": ["table", "none", "bulkhead", "seatback"],
        },
        index=[101, 102, 103, 104],
    )


def test_evaluate_is_simulate_row_by_row():
    design = design_frame()
    results = chairsim.evaluate(design, fixed={"pulse_duration_ms": 150})
    assert list(results.index) == list(design.index)
    assert list(results["index"]) == [0, 1, 2, 3]
    names = [o["name"] for o in chairsim.outputs()]
    assert names == [c for c in results.columns if c in names]
    for (_, row), (_, result) in zip(design.iterrows(), results.iterrows()):
        one = chairsim.simulate(pulse_duration_ms=150, **row.to_dict())
        for name in names:
            assert same(result[name], one[name]), (name, result[name], one[name])
    # The unbelted occupant without an obstacle strikes nothing, so has no
    # impact speed: missing, not zero.
    assert not results.loc[102, "contact"]
    assert math.isnan(results.loc[102, "impact_speed_mps"])
    assert results["contact"].sum() >= 1


def test_evaluate_keeps_the_designs_order():
    design = design_frame()
    forward = chairsim.evaluate(design)
    backward = chairsim.evaluate(design.iloc[::-1])
    assert list(backward.index) == list(design.index[::-1])
    outputs = [o["name"] for o in chairsim.outputs()]
    pd.testing.assert_frame_equal(backward.loc[design.index, outputs], forward[outputs])


def test_evaluate_takes_arrow_and_dicts_and_categories():
    design = design_frame()
    reference = chairsim.evaluate(design).reset_index(drop=True)
    table = pa.Table.from_pandas(design, preserve_index=False)
    pd.testing.assert_frame_equal(chairsim.evaluate(table), reference)
    as_dict = {c: list(design[c]) for c in design.columns}
    pd.testing.assert_frame_equal(chairsim.evaluate(as_dict), reference)
    categorical = design.assign(obstacle=design["obstacle"].astype("category")).reset_index(
        drop=True
    )
    pd.testing.assert_frame_equal(chairsim.evaluate(categorical), reference)
    arrow = chairsim.evaluate(design, frame="arrow")
    assert isinstance(arrow, pa.Table) and arrow.num_rows == 4


def test_evaluate_matches_run_design_on_the_same_file(tmp_path):
    design = design_frame().reset_index(drop=True)
    path = tmp_path / "design.parquet"
    pq.write_table(pa.Table.from_pandas(design, preserve_index=False), path)
    study = tmp_path / "study.toml"
    study.write_text('[study]\nname = "mine"\nmodel = "crash"\n')
    out = tmp_path / "out"
    done = cli("run", str(study), "--design", str(path), "--format", "parquet", "--out", str(out))
    assert done.returncode == 0, done.stderr
    written = pq.read_table(out / "scenarios.parquet").to_pandas()
    ours = chairsim.evaluate(design, study=study)
    pd.testing.assert_frame_equal(ours, written)


def test_a_bad_design_raises_naming_row_and_column():
    with pytest.raises(
        chairsim.InputError, match=r"field `mu_sea \(column 1\)`.*did you mean `mu_seat`"
    ):
        chairsim.evaluate(pd.DataFrame({"mu_sea": [0.3]}))
    with pytest.raises(
        chairsim.InputError, match=r"field `pulse_peak_g at row 2`: 5000 is out of range"
    ):
        chairsim.evaluate(pd.DataFrame({"pulse_peak_g": [5.0, 5000.0]}))
    with pytest.raises(chairsim.InputError, match="missing values"):
        chairsim.evaluate(pd.DataFrame({"mu_seat": [0.3, None]}))
    with pytest.raises(chairsim.InputError, match=r'unknown value "tabel".*did you mean `table`'):
        chairsim.evaluate(pd.DataFrame({"obstacle": ["tabel"]}))
    with pytest.raises(chairsim.InputError, match="expected a pandas, polars or pyarrow table"):
        chairsim.evaluate([0.3, 0.4])
    with pytest.raises(chairsim.InputError, match="unknown backend `cuda`"):
        chairsim.evaluate(design_frame(), backend="cuda")
    with pytest.raises(chairsim.InputError, match="varies"):
        chairsim.evaluate(pd.DataFrame({"mu_seat": [0.3]}), study=STUDIES / "rail-reference.toml")


# ---------------------------------------------------------------------------
# run


def test_run_is_chairsim_run(tmp_path):
    study = STUDIES / "rail-reference.toml"
    out = tmp_path / "cli"
    done = cli(
        "run",
        str(study),
        "--samples",
        "48",
        "--seed",
        "7",
        "--format",
        "parquet",
        "--out",
        str(out),
    )
    assert done.returncode == 0, done.stderr
    frame, summary = chairsim.run(study, samples=48, seed=7, out_dir=tmp_path / "py")
    written = pq.read_table(out / "scenarios.parquet").to_pandas()
    pd.testing.assert_frame_equal(frame, written)
    with open(out / "summary.json", encoding="utf-8") as f:
        expected = json.load(f)
    for key in ("summary", "varied", "fixed", "study"):
        assert summary[key] == expected[key], key
    # out_dir keeps the files, as the command line writes them.
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == sorted(
        p.name for p in out.iterdir()
    )
    # CSV, and a pyarrow Table.
    table, _ = chairsim.run(study, samples=48, seed=7, format="csv", frame="arrow")
    assert isinstance(table, pa.Table) and table.num_rows == 48
    assert table.column("head_excursion_m").to_pylist() == list(frame["head_excursion_m"])


def test_a_ranking_study_is_ranked():
    frame, summary = chairsim.run(STUDIES / "rail-ranking.toml", samples=8, seed=3)
    factors = {v["name"] for v in summary["varied"]}
    assert factors <= set(frame.columns)
    # Saltelli's N (k + 2) rows, and every factor ranked.
    assert summary["sampler"] == "saltelli"
    assert len(frame) == summary["samples"] > 8
    ranking = summary["ranking_table"]
    assert {"factor", "output", "method", "index", "rank"} <= set(ranking.columns)
    groups = {g["name"] for g in summary["groups"]} if summary["groups"] else factors
    assert set(ranking["factor"]) == groups


def test_progress_is_reported_and_ends_at_the_total():
    seen: list[tuple[int, int]] = []
    chairsim.run(
        STUDIES / "rail-reference.toml", samples=200, progress=lambda d, t: seen.append((d, t))
    )
    assert seen, "no progress call"
    assert all(t == 200 for _, t in seen)
    done = [d for d, _ in seen]
    assert done == sorted(done) and done[-1] == 200


def test_a_long_run_releases_the_gil():
    result: dict[str, object] = {}

    def work() -> None:
        result["frame"], _ = chairsim.run(
            STUDIES / "rail-reference.toml", samples=400, threads=1, progress=False
        )

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    spins = 0
    while worker.is_alive():
        spins += 1
        sum(range(100))
    elapsed = time.perf_counter() - start
    worker.join()
    assert len(result["frame"]) == 400
    # Holding the GIL for the run would leave this thread a handful of turns.
    assert elapsed > 0.3 and spins > 1000 * elapsed, (spins, elapsed)


CHILD = """
import sys, chairsim
from pathlib import Path
out = Path(sys.argv[1])
def progress(done, total):
    print("running", flush=True)
try:
    chairsim.run(sys.argv[2], samples=1_000_000, threads=1, out_dir=out, progress=progress)
    print("finished", flush=True)
except KeyboardInterrupt:
    left = sorted(p.name for p in out.iterdir()) if out.exists() else []
    print("interrupted", left, flush=True)
    sys.exit(3)
"""


def test_ctrl_c_stops_a_run_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(out), str(STUDIES / "rail-reference.toml")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "running"
    time.sleep(0.5)
    sent = time.perf_counter()
    child.send_signal(signal.SIGINT)
    try:
        rest, errors = child.communicate(timeout=30)
    finally:
        child.kill()
    stopped_s = time.perf_counter() - sent
    assert child.returncode == 3, (rest, errors)
    assert "interrupted []" in rest, rest
    assert stopped_s < 5, stopped_s


def test_the_gpu_engine_runs_from_python():
    """The WGSL engine (lavapipe in CI) against the CPU engine in f32, at
    the agreement the Rust suite holds the two to: 1e-3 relative."""
    study = STUDIES / "rail-reference.toml"
    try:
        gpu, summary = chairsim.run(
            study, samples=64, backend="gpu", precision="f32", progress=False
        )
    except chairsim.ChairsimError as e:
        if "no GPU adapter found" in str(e):
            pytest.skip(str(e))
        raise
    assert summary["manifest"]["backend"] == "gpu"
    cpu, _ = chairsim.run(study, samples=64, backend="cpu", precision="f32", progress=False)
    assert list(gpu["status"]) == list(cpu["status"])
    for name in ("head_excursion_m", "knee_excursion_m"):
        worst = ((gpu[name] - cpu[name]).abs() / cpu[name].abs()).max()
        assert worst <= 1e-3, (name, worst)


def test_a_progress_bar_goes_to_stderr(capsys):
    chairsim.run(STUDIES / "rail-reference.toml", samples=32, progress=True)
    assert "scenarios" in capsys.readouterr().err


def test_the_salib_example_shows_the_same_indices():
    """examples/salib_sobol.py: SALib's sample, chairsim.evaluate, SALib's
    analysis and `chairsim sa analyze` on the same files agree."""
    pytest.importorskip("SALib")
    done = subprocess.run(
        [sys.executable, str(REPO / "examples" / "salib_sobol.py"), "--n", "32"]
        + ["--chairsim", str(binary())],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "the two agree" in done.stdout, done.stdout
