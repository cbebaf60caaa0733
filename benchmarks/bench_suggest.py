"""Active learning of the AeroTable: ``parafsi fit --suggest`` against a grid and random runs.

For each seed: a random 8-run design of the embedded model (finite mass, angle 0-25 deg,
20-35 m/s, coarse decks), then 8 runs added by the suggestion (IMSE over the descent
envelope of an aircraft release from 150 m), on a regular grid, or at random over the same
candidate box; each design refitted. Printed: the envelope-mean 1-sigma (C_T + C_N + C_m),
the RMSE against 8 embedded runs at envelope states (the truth) and the cross-validated
RMSE, each strategy's ratio to the suggestion measured in the same run.

Run: python benchmarks/bench_suggest.py [n_seeds]
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from parafsi.config import load_sweep
from parafsi.pipeline.demo import COARSE_OVERRIDES
from parafsi.pipeline.embedded import STRATEGIES, active_learning_study

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main(n_seeds: int = 4) -> None:
    base = load_sweep(EXAMPLES / "paper_dgb.toml",
                      overrides={**COARSE_OVERRIDES,
                                 "descent.release_platform": "aircraft"}).cases()[1]
    rows = []
    t0 = time.perf_counter()
    for seed in range(n_seeds):
        with tempfile.TemporaryDirectory() as tmp:
            rows.append(active_learning_study(base, tmp, seed=seed, jobs=2))
        r = rows[-1]
        print(f"seed {seed}: " + ", ".join(
            f"{k} sigma {r[k]['sigma']:.3g} rmse {r[k]['rmse']:.3g} cv {r[k]['cv_rmse']:.3g}"
            for k in ("initial", *STRATEGIES)), flush=True)
    print(f"\n{n_seeds} seeds in {time.perf_counter() - t0:.0f} s")
    print("| design | envelope sigma (sum) | ratio to suggest | truth RMSE (sum) | ratio | "
          "CV RMSE (sum) | ratio |")
    print("|---|---|---|---|---|---|---|")
    mean = {k: {m: float(np.mean([r[k][m] for r in rows])) for m in ("sigma", "rmse",
                                                                    "cv_rmse")}
            for k in ("initial", *STRATEGIES)}
    for k in ("initial", *STRATEGIES):
        m, s = mean[k], mean["suggest"]
        print(f"| {k} | {m['sigma']:.4g} | {m['sigma'] / s['sigma']:.2f} | {m['rmse']:.4g} | "
              f"{m['rmse'] / s['rmse']:.2f} | {m['cv_rmse']:.4g} | "
              f"{m['cv_rmse'] / s['cv_rmse']:.2f} |")
    wins = {k: sum(r["suggest"]["sigma"] < r[k]["sigma"] for r in rows) for k in ("grid",
                                                                                 "random")}
    print(f"suggest has the lower envelope sigma in {wins['grid']}/{n_seeds} seeds vs grid, "
          f"{wins['random']}/{n_seeds} vs random")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 4)
