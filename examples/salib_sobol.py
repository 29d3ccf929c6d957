"""Sobol' indices of the crash model, sampled and analysed with SALib,
evaluated with chairsim, and the same data through `chairsim sa analyze`.

    pip install ./python SALib
    python examples/salib_sobol.py [--n 256] [--chairsim target/release/chairsim]

1. SALib samples a Saltelli design (``SALib.sample.sobol``, with the BA
   blocks of its default second order) over four of Matsika et al.'s
   factors: seat friction, backrest recline, pulse peak and the table's
   distance.
2. ``chairsim.evaluate`` runs it, one scenario per row, in row order.
3. SALib analyses the head excursion (``SALib.analyze.sobol``).
4. The design, the problem and the outputs are saved as SALib saves them
   (the problem as JSON, ``np.savetxt`` for the rest) and the binary
   analyses the same files: ``chairsim sa analyze --method sobol
   --salib-problem problem.json --samples X.txt --results Y.txt --column 0``.

The two tables are printed side by side; the script exits 1 if any S1,
ST or S2 differs by more than 1e-9 (both implement Saltelli 2010's S1 and
Jansen's ST over var(A ∪ B), so they agree to rounding). SALib cannot drop
a failed scenario, so the script checks first that every scenario is ok.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import chairsim
import numpy as np
import pandas as pd
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

PROBLEM = {
    "num_vars": 4,
    "names": ["mu_seat", "recline_deg", "pulse_peak_g", "obstacle_distance_m"],
    "bounds": [[0.3, 0.6], [0.0, 20.0], [3.0, 6.0], [0.4, 0.8]],
}
FIXED = {"obstacle": "table", "pulse_shape": "half_sine", "pulse_duration_ms": 200}
OUTPUT = "head_excursion_m"
TOLERANCE = 1e-9


def chairsim_binary(given: str | None) -> str:
    for candidate in (
        given,
        os.environ.get("CHAIRSIM_BIN"),
        shutil.which("chairsim"),
        str(Path(__file__).resolve().parents[1] / "target" / "release" / "chairsim"),
    ):
        if candidate and Path(candidate).is_file():
            return candidate
    sys.exit("no chairsim binary: pass --chairsim, set CHAIRSIM_BIN or cargo build --release")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=256, help="base rows (a power of two)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--chairsim", help="the chairsim binary")
    args = parser.parse_args()

    x = sobol_sample.sample(PROBLEM, args.n, calc_second_order=True, seed=args.seed)
    design = pd.DataFrame(x, columns=PROBLEM["names"])
    results = chairsim.evaluate(design, fixed=FIXED)
    failed = results[results["status"] != "ok"]
    if len(failed):
        print(
            f"{len(failed)} scenarios are not ok; SALib cannot drop them",
            file=sys.stderr,
        )
        return 1
    y = results[OUTPUT].to_numpy()
    salib = sobol_analyze.analyze(PROBLEM, y, calc_second_order=True, seed=args.seed)

    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        (work / "problem.json").write_text(json.dumps(PROBLEM))
        np.savetxt(work / "X.txt", x)
        np.savetxt(work / "Y.txt", y)
        subprocess.run(
            [
                chairsim_binary(args.chairsim),
                "sa",
                "analyze",
                "--method",
                "sobol",
                "--salib-problem",
                str(work / "problem.json"),
                "--samples",
                str(work / "X.txt"),
                "--results",
                str(work / "Y.txt"),
                "--column",
                "0",
                "--out",
                str(work / "indices.csv"),
            ],
            check=True,
            stderr=subprocess.DEVNULL,
        )
        with open(work / "indices.csv", newline="") as f:
            ours = {row["factor"]: row for row in csv.DictReader(f)}
        with open(work / "indices_s2.csv", newline="") as f:
            ours_s2 = list(csv.DictReader(f))

    print(f"{OUTPUT}: {args.n} base rows, {len(x)} scenarios, all ok\n")
    print(f"{'factor':<22}{'S1 SALib':>12}{'S1 chairsim':>13}{'ST SALib':>12}{'ST chairsim':>13}")
    worst = 0.0
    for i, name in enumerate(PROBLEM["names"]):
        s1, st = salib["S1"][i], salib["ST"][i]
        c1, ct = float(ours[name]["S1"]), float(ours[name]["ST"])
        worst = max(worst, abs(s1 - c1), abs(st - ct))
        print(f"{name:<22}{s1:12.6f}{c1:13.6f}{st:12.6f}{ct:13.6f}")
    names = PROBLEM["names"]
    for row in ours_s2:
        i, j = names.index(row["factor_1"]), names.index(row["factor_2"])
        worst = max(worst, abs(salib["S2"][i][j] - float(row["S2"])))
    verdict = "agree" if worst <= TOLERANCE else "DIFFER"
    print(f"\nlargest difference in S1, ST and S2: {worst:.3g}: the two {verdict}")
    return 0 if worst <= TOLERANCE else 1


if __name__ == "__main__":
    sys.exit(main())
