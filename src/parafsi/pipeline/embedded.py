"""Run a sweep on the embedded model end to end: decks, solve, post (a summary directory).

What ``parafsi decks`` + ``parafsi solve --backend embedded`` + ``parafsi post`` do on the
command line, as one call, for studies that need many small designs (the active-learning
benchmark of ``parafsi fit --suggest``, docs/surrogate.md).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

__all__ = ["STRATEGIES", "active_learning_study", "run_embedded_sweep"]


def run_embedded_sweep(sweep: Any, out: str | os.PathLike, *, jobs: int | None = None) -> Path:
    """Write the sweep's decks into ``out/decks``, solve them on the embedded model and
    post-process them into ``out/post``; return ``out/post`` (summary.csv + histories).

    Parameters
    ----------
    sweep : Sweep
        The cases (:func:`parafsi.config.load_sweep`).
    out : path-like
        Work folder (created).
    jobs : int or None, default: None
        Processes of the solve (default: the CPU count).

    Returns
    -------
    pathlib.Path
    """
    from ..lsdyna_decks.sweep import write_sweep
    from ..solvers import SolveOptions, solve
    from .demo import _post_stage

    root = Path(out)
    write_sweep(sweep, root / "decks")
    solved = solve(root / "decks", backend="embedded", options=SolveOptions(jobs=jobs))
    _post_stage([o.directory for o in solved.outcomes], root / "post", set(),
                lambda done, total: None)
    return root / "post"


#: Strategies of :func:`active_learning_study`.
STRATEGIES = ("suggest", "grid", "random")


def _points_case(base: Any, alpha_rad: Any, speed_m_s: Any, path: Path) -> Any:
    from ..config import load_sweep
    from ..config._toml import case_file_text

    path.write_text(case_file_text(base, {"flow.angle_of_attack_rad": list(alpha_rad),
                                          "flow.speed_m_s": list(speed_m_s)},
                                   combine="zip"), encoding="utf-8")
    return load_sweep(path)


def _merge(dirs: list[Path], out: Path) -> Path:
    import shutil

    import pandas as pd

    out.mkdir(parents=True, exist_ok=True)
    frames = []
    for k, d in enumerate(dirs):
        frame = pd.read_csv(d / "summary.csv", dtype={"reason": str})
        frame["case_id"] = [f"b{k}_{c}" for c in frame["case_id"]]
        for old, new in zip(pd.read_csv(d / "summary.csv")["case_id"], frame["case_id"],
                            strict=True):
            if (d / old).is_dir():
                shutil.copytree(d / old, out / new, dirs_exist_ok=True)
        frames.append(frame)
    pd.concat(frames, ignore_index=True).to_csv(out / "summary.csv", index=False)
    return out


def active_learning_study(base: Any, work: str | os.PathLike, *, seed: int = 0,
                          n_initial: int = 8, n_added: int = 8, n_test: int = 8,
                          height_m: float = 150.0, alpha_max_rad: float = 0.4363,
                          speed_range_m_s: tuple[float, float] = (20.0, 35.0),
                          fit_settings: Any = None, jobs: int | None = None
                          ) -> dict[str, dict[str, float]]:
    """Compare ``parafsi fit --suggest`` with a regular grid and random runs (one seed).

    A random initial design of ``n_initial`` embedded-model runs (angle of attack uniform in
    [0, ``alpha_max_rad``], speed uniform in ``speed_range_m_s``) is fitted; then
    ``n_added`` runs are added three ways: the suggestion (IMSE over the descent envelope),
    a regular grid (angles x speeds, the factorisation of ``n_added`` closest to square)
    over the same candidate box the suggestion chooses from (angle 0 to the
    larger of the envelope's and the sampled maximum, speed over the envelope's and the
    sampled range), and uniform random points in that box. Each enlarged design is fitted
    again and scored on what the descent model uses: the envelope-mean 1-sigma of C_T, C_N,
    C_m (the table's own uncertainty there) and the RMSE against ``n_test`` embedded-model
    runs at envelope states (the truth), plus the design's cross-validated RMSE.

    Parameters
    ----------
    base : CaseConfig
        The finite-mass case (canopy, payload, descent section, coarse mesh settings).
    work : path-like
        Work folder (created; one sub-folder per batch of runs).
    seed : int, default: 0
        Seed of the initial design, the random strategy and the test states.
    n_initial, n_added, n_test : int, default: 8, 8, 8
        Runs of the initial design, runs added per strategy, truth runs.
    height_m : float, default: 150.0
        Release height of the envelope's descents [m].
    alpha_max_rad : float, default: 25 deg
        Largest angle of the initial design [rad].
    speed_range_m_s : tuple of float, default: (20, 35)
        Speeds of the initial design [m/s].
    fit_settings : FitSettings or None, default: None
        Fit settings (default: no optimiser restarts, 4-fold cross-validation).
    jobs : int or None, default: None
        Processes of the embedded solves.

    Returns
    -------
    dict
        ``initial`` and each strategy -> ``sigma_<output>`` (envelope mean), ``sigma``
        (their sum), ``rmse_<output>`` and ``rmse`` (against the truth runs, summed),
        ``cv_rmse`` (sum over the outputs).
    """
    import math

    import numpy as np
    import pandas as pd

    from ..surrogate import FitSettings, fit_summary_dir
    from ..surrogate.suggest import OUTPUTS, descent_envelope, suggest_runs

    root = Path(work)
    root.mkdir(parents=True, exist_ok=True)
    settings = fit_settings or FitSettings(n_restarts_optimizer=0, cv_max_loo=4, cv_folds=4,
                                           seed=seed)
    rng = np.random.default_rng(seed)
    a0 = rng.uniform(0.0, alpha_max_rad, n_initial)
    v0 = rng.uniform(*speed_range_m_s, n_initial)
    first = run_embedded_sweep(_points_case(base, a0, v0, root / "initial.toml"),
                               root / "initial", jobs=jobs)
    fit0 = fit_summary_dir(first, settings)
    env = descent_envelope(base, fit0.table, height_m=height_m)
    sug = suggest_runs(fit0, env, n_added, payload_mass_kg=base.payload.mass_kg)
    cand = sug.candidates
    a_hi = float(cand["angle_of_attack_rad"].max())
    v_lo, v_hi = float(cand["speed_m_s"].min()), float(cand["speed_m_s"].max())
    # truth: embedded runs at envelope states
    pick = rng.choice(env.alpha_rad.size, n_test, replace=False)
    v_test = np.sqrt(2.0 * env.dynamic_pressure_pa[pick] / env.density_kg_m3)
    truth_dir = run_embedded_sweep(_points_case(base, env.alpha_rad[pick], v_test,
                                                root / "truth.toml"), root / "truth",
                                   jobs=jobs)
    truth = pd.read_csv(truth_dir / "summary.csv")
    truth_a = truth["angle_of_attack_rad"].abs().to_numpy()
    truth_q = (0.5 * truth["density_kg_m3"] * truth["speed_m_s"] ** 2).to_numpy()
    truth_vals = {"c_t": truth["c_t"].fillna(truth["cd0"]).to_numpy(),
                  "c_n": truth["c_n"].fillna(0.0).to_numpy(),
                  "c_m": truth["c_m"].fillna(0.0).to_numpy()}
    # the regular grid closest to square with exactly n_added points (angles x speeds)
    n_v = max(d for d in range(1, math.isqrt(n_added) + 1) if n_added % d == 0)
    n_a = n_added // n_v
    speeds = (np.linspace(v_lo, v_hi, n_v) if n_v > 1 else np.array([0.5 * (v_lo + v_hi)]))
    ga, gv = np.meshgrid(np.linspace(0.0, a_hi, n_a), speeds, indexing="ij")
    grid_a, grid_v = ga.ravel(), gv.ravel()
    added = {"suggest": (sug.cases["angle_of_attack_rad"].to_numpy(),
                         sug.cases["speed_m_s"].to_numpy()),
             "grid": (grid_a, grid_v),
             "random": (rng.uniform(0.0, a_hi, n_added), rng.uniform(v_lo, v_hi, n_added))}

    def score(result: Any) -> dict[str, float]:
        table = result.table
        out: dict[str, float] = {}
        q_env = env.dynamic_pressure_pa if table.has_dynamic_pressure_axis else None
        q_tr = truth_q if table.has_dynamic_pressure_axis else None
        c_env = table.coefficients(env.alpha_rad, q_env, warn=False)
        c_tr = table.coefficients(truth_a, q_tr, warn=False)
        for name in OUTPUTS:
            out[f"sigma_{name}"] = float(np.sum(env.weight * getattr(c_env, f"{name}_sigma")))
            out[f"rmse_{name}"] = float(np.sqrt(np.mean((getattr(c_tr, name)
                                                         - truth_vals[name]) ** 2)))
        out["sigma"] = sum(out[f"sigma_{k}"] for k in OUTPUTS)
        out["rmse"] = sum(out[f"rmse_{k}"] for k in OUTPUTS)
        cv = result.report["cv_scores"]
        out["cv_rmse"] = float(sum(cv[k]["rmse"] for k in OUTPUTS if cv.get(k)))
        return out

    results = {"initial": score(fit0)}
    for name in STRATEGIES:
        a, v = added[name]
        extra = run_embedded_sweep(_points_case(base, a, v, root / f"{name}.toml"),
                                   root / name, jobs=jobs)
        merged = _merge([first, extra], root / f"{name}_all")
        results[name] = score(fit_summary_dir(merged, settings))
    return results
