"""Fit an :class:`~parafsi.surrogate.AeroTable` from a summary table and per-run histories.

Static coefficients: one :class:`ParityGaussianProcess` per output on the total angle of
attack (and dynamic pressure where the runs span it): C_T even and positive (fitted in
log), C_N and C_m odd (so C_N(0) = C_m(0) = 0 exactly). The table's 1-sigma is that of
the fitted mean curve; the fitted run-to-run scatter is stored in the header.

Opening model: each run's history is normalised (drag area and projected area by their
steady-window values, time by its fill time) and resampled on one t/t_fill grid; the table
holds the mean curve and the run-to-run spread (1-sigma, ddof = 1). The fill constant is
n = t_fill V / D0 per run (mean and spread); Cx = peak / steady force against the mass ratio
is a positive GP.

Every output gets leave-one-out (or k-fold, for many runs) cross-validation scores.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from .._exceptions import ParameterError
from .._validation import check_choice, check_integer, check_positive
from ._cv import calibration, cross_validate, n_splits, scores
from ._frames import out_of_physical_range
from ._population import PopulationFit
from .estimator import ParityGaussianProcess
from .runs import RunSet, read_summary_dir
from .table import AeroTable

__all__ = ["FitResult", "FitSettings", "fit_aero_table", "fit_summary_dir"]

#: Static outputs: name -> (parity, positive).
STATIC_OUTPUTS = {"c_t": ("even", True), "c_n": ("odd", False), "c_m": ("odd", False)}
#: Relative tolerance on "all runs share one parachute" (D0, S0 as printed by the summary).
_SAME_PARACHUTE_RTOL = 1e-6
FIT_METHOD = "gaussian-process/parity-kernel (parafsi.surrogate.ParityGaussianProcess)"
FIT_DESCRIPTION = (
    "Gaussian-process regression (scikit-learn; kernel C*RBF symmetrised in alpha + white "
    "noise, hyperparameters by maximum marginal likelihood): C_T even and fitted in log "
    "(> 0), C_N and C_m odd (0 at alpha = 0); sigma = posterior std of the mean. Opening "
    "curves, fill constant and Cx: population mean and predictive run-to-run spread as "
    "Gaussian-kernel averages in the mass ratio (bandwidth by leave-one-out). Every sigma "
    "calibrated on cross-validation when its 1-sigma coverage misses the 90 % binomial "
    "band.")
SIGMA_DEFINITION = {
    "static": "posterior 1-sigma of the fitted mean coefficient (fit uncertainty), scaled "
              "up by provenance.sigma_calibration where held-out errors showed it too small; "
              "the run-to-run scatter the fit attributes to noise is provenance.noise_sigma",
    "opening": "predictive run-to-run spread of the normalised curves at the mass ratio "
               "(kernel-weighted spread x sqrt(1 + 1/n_eff)), calibrated as the static "
               "outputs; 0 for a single run",
    "fill_constant": "predictive run-to-run spread at the mass ratio (as the opening "
                     "curves)",
    "cx": "predictive run-to-run spread at the mass ratio (as the opening curves)",
    "calibration": "when the held-out 1-sigma coverage lies outside the 90 % binomial band "
                   "around 0.683, the sigma is multiplied by the 68.3 % quantile of the "
                   "held-out |residual / sigma| (provenance.sigma_calibration); else 1",
}


@dataclass(frozen=True, kw_only=True, slots=True)
class FitSettings:
    """Numerical settings of the fit (not physics).

    Parameters
    ----------
    alpha_step_rad : float, default: 1 deg
        Grid step of the static table [rad].
    alpha_margin_rad : float, default: 10 deg
        The grid extends this far beyond the largest sampled angle (those rows are flagged
        ``extrapolated``) [rad]; capped at pi.
    dynamic_pressure : {"auto", "always", "never"}, default: "auto"
        Use q as a second input: ``auto`` when (max - min) / median of the runs' q exceeds
        ``min_dynamic_pressure_span``.
    min_dynamic_pressure_span : float, default: 0.2
        Relative q span that makes q an input under ``auto`` [-].
    n_dynamic_pressure : int, default: 9
        q grid nodes across the sampled range.
    opening_end : float or None, default: None
        Last t/t_fill of the opening table [-]. None: where the last run's steady window
        starts (at least 2), so the curves run into the steady state; always shortened to
        the shortest usable history.
    n_opening : int, default: 81
        Opening grid nodes.
    n_mass_ratio : int, default: 21
        Mass-ratio grid nodes when the runs span mass ratio.
    min_runs : int, default: 3
        Fewest runs for a GP fit of an output (the static fit needs this many).
    cv_max_loo : int, default: 40
        Leave-one-out up to this many runs, k-fold above.
    cv_folds : int, default: 5
        k of the k-fold cross-validation.
    calibrate_sigma : bool, default: True
        Calibrate every output's sigma on cross-validation: scale it up by the RMS z-score
        of the held-out residuals when that exceeds 1; when the 1-sigma coverage then lies
        outside the 90 % binomial band around 0.683, multiply it by the 68.3 % quantile of
        the held-out |z| instead (:func:`parafsi.surrogate._cv.calibration`).
    n_restarts_optimizer : int, default: 2
        Extra starts of the GP hyperparameter optimizer.
    seed : int, default: 0
        Seed of the optimizer restarts and of the k-fold shuffling.
    """

    alpha_step_rad: float = math.radians(1.0)
    alpha_margin_rad: float = math.radians(10.0)
    dynamic_pressure: str = "auto"
    min_dynamic_pressure_span: float = 0.2
    n_dynamic_pressure: int = 9
    opening_end: float | None = None
    n_opening: int = 81
    n_mass_ratio: int = 21
    min_runs: int = 3
    cv_max_loo: int = 40
    cv_folds: int = 5
    calibrate_sigma: bool = True
    n_restarts_optimizer: int = 2
    seed: int = 0

    def __post_init__(self) -> None:
        o = "FitSettings"
        check_positive(o, "alpha_step_rad", self.alpha_step_rad, unit="rad")
        check_positive(o, "alpha_margin_rad", self.alpha_margin_rad, unit="rad")
        check_choice(o, "dynamic_pressure", self.dynamic_pressure, ("auto", "always", "never"))
        check_positive(o, "min_dynamic_pressure_span", self.min_dynamic_pressure_span)
        check_integer(o, "n_dynamic_pressure", self.n_dynamic_pressure, minimum=2)
        if self.opening_end is not None:
            check_positive(o, "opening_end", self.opening_end)
        check_integer(o, "n_opening", self.n_opening, minimum=3)
        check_integer(o, "n_mass_ratio", self.n_mass_ratio, minimum=2)
        check_integer(o, "min_runs", self.min_runs, minimum=2)
        check_integer(o, "cv_max_loo", self.cv_max_loo, minimum=2)
        check_integer(o, "cv_folds", self.cv_folds, minimum=2)
        if not isinstance(self.calibrate_sigma, bool):
            raise ParameterError(f"{o}: 'calibrate_sigma' must be true or false. Got "
                                 f"{self.calibrate_sigma!r} instead.")
        check_integer(o, "n_restarts_optimizer", self.n_restarts_optimizer, minimum=0)
        check_integer(o, "seed", self.seed, minimum=0)


@dataclass(frozen=True, kw_only=True, eq=False)
class FitResult:
    """The fitted table with everything the report and the plots need.

    Parameters
    ----------
    table : AeroTable
    report : dict
        JSON-serialisable fit report (runs used and left out, scores, residuals).
    static_runs : pandas.DataFrame
        One row per run used in the static fit: inputs, observed, fitted, CV prediction.
    opening_runs : dict of str to pandas.DataFrame
        Per run: its normalised curves on the opening grid.
    models : dict
        The fitted estimators per output (``c_t``, ``c_n``, ``c_m``, ``cx``).
    """

    table: AeroTable
    report: dict[str, Any]
    static_runs: pd.DataFrame
    opening_runs: dict[str, pd.DataFrame] = field(default_factory=dict)
    models: dict[str, Any] = field(default_factory=dict)


def _source(sources: set[str]) -> str:
    return sources.pop() if len(sources) == 1 else "mixed"


def _one_value(runs: pd.DataFrame, column: str, unit: str) -> float:
    values = runs[column].to_numpy(dtype=float)
    good = values[np.isfinite(values)]
    if good.size == 0 or np.any(good <= 0.0):
        raise ParameterError(f"fit: column {column!r} must be > 0 {unit} for every normal "
                             f"run; got {values.tolist()!r}.")
    if np.any(np.abs(good - good[0]) > _SAME_PARACHUTE_RTOL * good[0]):
        raise ParameterError(
            f"fit: the runs are of different parachutes ({column} ranges "
            f"{good.min():.6g}-{good.max():.6g} {unit}); an AeroTable describes one canopy. "
            f"Fit each canopy's runs separately.")
    return float(good[0])


#: Summary columns checked against their physical range before the fit (docs/formats.md).
_CHECKED_COLUMNS = ("c_t", "cd0", "c_n", "c_m", "cx")


def _physical_range_rows(runs: pd.DataFrame) -> tuple[pd.DataFrame, list[dict]]:
    """Leave out the rows with a value outside its physical range (listed with the rule).

    A value like ``c_t = 1e30`` (a missing-value sentinel, a unit slip) is not a measurement
    to fit through: the whole run is suspect, so the whole row is left out. The fill constant
    (t_fill V / D0 of the row) is checked with the same table.
    """
    reasons: dict[int, list[str]] = {}
    checks = {c: runs[c].to_numpy(dtype=float) for c in _CHECKED_COLUMNS if c in runs}
    checks["fill_constant"] = (runs["fill_time_s"] * runs["speed_m_s"]
                               / runs["nominal_diameter_m"]).to_numpy(dtype=float)
    for name, values in checks.items():
        bad, rule = out_of_physical_range(name, values)
        label = name if name != "fill_constant" else "fill constant fill_time_s V / D0"
        for i in np.flatnonzero(bad):
            reasons.setdefault(int(i), []).append(f"{label} = {values[i]:.6g} outside the "
                                                  f"physical range {rule}")
    dropped = [{"case_id": runs["case_id"].iloc[i], "status": "out_of_range",
                "reason": "; ".join(r)} for i, r in sorted(reasons.items())]
    keep = np.ones(len(runs), dtype=bool)
    keep[list(reasons)] = False
    return runs[keep].reset_index(drop=True), dropped


def _static_data(runs: pd.DataFrame, left_out: list[dict]) -> dict[str, pd.DataFrame]:
    """Per output, the runs with a usable value (missing values at alpha 0 are filled)."""
    alpha = runs["angle_of_attack_rad"].abs()
    q = 0.5 * runs["density_kg_m3"] * runs["speed_m_s"] ** 2
    axial = alpha == 0.0
    values = {
        "c_t": runs["c_t"].where(runs["c_t"].notna() | ~axial, runs["cd0"]),
        "c_n": runs["c_n"].where(runs["c_n"].notna() | ~axial, 0.0),
        "c_m": runs["c_m"].where(runs["c_m"].notna() | ~axial, 0.0),
    }
    moment_ok = runs["moment_reference"].str.lower().isin(["", "confluence",
                                                           "confluence point"])
    out = {}
    for name, v in values.items():
        ok = v.notna() & np.isfinite(alpha) & np.isfinite(q) & (q > 0)
        why = pd.Series(f"no {name} value", index=runs.index)
        if name == "c_t":
            why[ok & (v <= 0)] = "c_t <= 0 (no drag-producing steady state)"
            ok &= v > 0
        if name == "c_m":
            why[ok & ~moment_ok] = ("moment reference " + runs["moment_reference"]
                                    + " is not the confluence point")
            ok &= moment_ok
        for case_id, reason in zip(runs.loc[~ok, "case_id"], why[~ok], strict=True):
            left_out.append({"case_id": case_id, "output": name, "reason": reason})
        out[name] = pd.DataFrame({"case_id": runs.loc[ok, "case_id"],
                                  "alpha_rad": alpha[ok], "dynamic_pressure_pa": q[ok],
                                  "value": v[ok].astype(float)})
    return out


#: Smallest length scale of the Cx(R_m) fit, in units of the runs' mass-ratio spread [-]: the
#: runs' Cx scatters at one mass ratio with inputs the fit does not see (angle of attack,
#: speed), which a shorter length would chase as wiggles between clusters of runs.
CX_MIN_LENGTH_SCALE = 1.0


def _estimator(settings: FitSettings, parity: str, positive: bool, *,
               min_length_scale: float = 0.3) -> ParityGaussianProcess:
    return ParityGaussianProcess(parity=parity, positive=positive,
                                 min_length_scale=min_length_scale,
                                 n_restarts_optimizer=settings.n_restarts_optimizer,
                                 random_state=settings.seed)


#: Upper bound of the GP length scales in scaled units (estimator.py) [-].
_MAX_LENGTH_SCALE = 1e3
#: Relative distance to a bound that counts as "at the bound" [-].
_AT_BOUND_RTOL = 1e-2


def _length_scales_at_bounds(model: ParityGaussianProcess) -> tuple[list[int], list[int]]:
    """Indices of the inputs whose fitted RBF length scale ends at its lower / upper bound."""
    k1 = model.gp_.kernel_.k1
    base = getattr(k1, "kernel", k1)          # ParityKernel wraps C * RBF
    rbf = base.k2
    ls = np.atleast_1d(np.asarray(rbf.length_scale, dtype=float))
    lo, hi = (float(b) for b in np.asarray(rbf.length_scale_bounds, dtype=float).ravel()[:2])
    lower = [j for j, v in enumerate(ls) if v <= lo * (1.0 + _AT_BOUND_RTOL)]
    upper = [j for j, v in enumerate(ls) if v >= hi * (1.0 - _AT_BOUND_RTOL)]
    return lower, upper


def _fit_output(X: NDArray, y: NDArray, est: ParityGaussianProcess, settings: FitSettings,
                tick: Callable[[], None]
                ) -> tuple[ParityGaussianProcess, dict | None, NDArray, float]:
    """Fit, cross-validate, and return the sigma calibration factor (>= 1)."""
    model = est.fit(X, y)
    tick()
    if len(y) >= settings.min_runs:
        cv, cv_pred, cv_sig = cross_validate(est, X, y, max_loo=settings.cv_max_loo,
                                             folds=settings.cv_folds, seed=settings.seed,
                                             tick=tick)
        cal = _calibrate(cv, (y - cv_pred) / cv_sig, settings)
        factor = cal["factor"]
    else:
        cv, cv_pred, factor = None, np.full(len(y), np.nan), 1.0
    return model, cv, cv_pred, factor


def _calibrate(cv: dict, z: NDArray, settings: FitSettings, *,
               groups: NDArray | None = None) -> dict:
    """Apply the calibration rule (:func:`._cv.calibration`) and record it in ``cv``."""
    with np.errstate(invalid="ignore", divide="ignore"):
        cal = calibration(z, enabled=settings.calibrate_sigma, groups=groups)
    cv.update({k: v for k, v in cal.items() if k != "n"})
    cv["coverage_n"] = cal["n"]
    cv["calibration_factor"] = cal.pop("factor")
    cv["calibration_rule"] = cal.pop("rule")
    return {"factor": cv["calibration_factor"], **cal}


def _steady_mean(t: NDArray, y: NDArray, row: Any, fallback: float) -> float:
    """Mean of ``y`` over the run's steady window (summary columns), else ``fallback``."""
    lo, hi = row.steady_start_s, row.steady_end_s
    if np.isfinite(lo) and np.isfinite(hi) and hi > lo:
        inside = (t >= lo) & (t <= hi)
        if np.count_nonzero(inside) >= 2:
            return float(np.mean(y[inside]))
    return fallback


def _normalised(row: Any, hist: pd.DataFrame) -> tuple[NDArray, NDArray, str]:
    """Drag-area ratio and projected-area ratio histories of one run, and the basis used.

    The drag area is the effective one, line force / q(t) (what reproduces the measured
    opening load in a trajectory code without an added-mass-rate term): q constant for
    infinite mass; for finite mass q(t) from the air-relative payload speed, else the
    history's quasi-steady ``drag_area_m2``. Both ratios are to their steady-window means.
    """
    t = hist["time_s"].to_numpy()
    force = hist["opening_force_n"].to_numpy()
    vel = [f"payload_velocity_{a}_m_s" for a in "xyz"]
    if row.kind == "infinite_mass":
        area, basis = force, "line force / q (constant inflow)"
        fallback = row.steady_force_n
    elif all(c in hist for c in vel) and hist[vel].notna().all().all():
        speed2 = np.sum(hist[vel].to_numpy() ** 2, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            area = force / (0.5 * row.density_kg_m3 * speed2)
        basis, fallback = "line force / q(t), q from the air-relative payload speed", np.nan
    elif "drag_area_m2" in hist and hist["drag_area_m2"].notna().all():
        area, basis = hist["drag_area_m2"].to_numpy(), "history drag_area_m2 (quasi-steady)"
        fallback = row.drag_area_m2
    else:
        raise ValueError("finite-mass history without payload velocities or drag_area_m2 "
                         "(the drag area needs the instantaneous dynamic pressure)")
    steady = _steady_mean(t, area, row, fallback)
    a_p = hist["projected_area_m2"].to_numpy()
    steady_p = _steady_mean(t, a_p, row, row.steady_projected_area_m2)
    if not (steady > 0 and steady_p > 0):
        raise ValueError("no positive steady drag area / projected area to normalise by")
    dar, par = area / steady, a_p / steady_p
    if not (np.all(np.isfinite(dar)) and np.all(np.isfinite(par))):
        raise ValueError("non-finite force, speed or projected area in the history")
    return dar, par, basis


def _opening_curves(runs: pd.DataFrame, run_set: RunSet, settings: FitSettings,
                    d0_m: float, mass_grid: NDArray, left_out: list[dict]) -> dict[str, Any]:
    """Normalised per-run opening curves and the fill constants, as population statistics
    against the mass ratio (:class:`._population.PopulationFit`) on ``mass_grid``."""
    usable: dict[str, dict[str, NDArray]] = {}
    fill: dict[str, float] = {}
    basis: dict[str, str] = {}
    for row in runs.itertuples(index=False):
        cid = row.case_id
        t_fill = row.fill_time_s
        why = None
        if not (np.isfinite(t_fill) and t_fill > 0):
            why = "no fill time (fill_time_s empty or <= 0)"
        elif not (np.isfinite(row.mass_ratio) and row.mass_ratio >= 0):
            why = "no mass ratio (mass_ratio empty or < 0)"
        elif cid not in run_set.histories:
            why = run_set.problems.get(cid, "no history")
        else:
            hist = run_set.histories[cid]
            tau = hist["time_s"].to_numpy() / t_fill
            if tau[-1] < 1.0:
                why = f"history ends at t/t_fill = {tau[-1]:.3g} < 1 (before the canopy fills)"
            else:
                try:
                    dar, par, basis[cid] = _normalised(row, hist)
                except ValueError as err:
                    why = str(err)
                else:
                    usable[cid] = {"tau": tau, "dar": dar, "par": par}
                    fill[cid] = float(t_fill * row.speed_m_s / d0_m)
        if why is not None:
            left_out.append({"case_id": cid, "output": "opening", "reason": why})
    if not usable:
        raise ParameterError(
            "fit: no run has a usable opening history (a normal run with fill_time_s, steady "
            "values and history.csv reaching t_fill); see the left-out list: "
            + "; ".join(f"{d['case_id']}: {d['reason']}" for d in left_out
                        if d["output"] == "opening"))
    if settings.opening_end is None:
        starts = (runs["steady_start_s"] / runs["fill_time_s"])[
            runs["case_id"].isin(list(usable))].to_numpy(dtype=float)
        starts = starts[np.isfinite(starts)]
        wanted = max(2.0, float(starts.max())) if starts.size else 2.0
    else:
        wanted = settings.opening_end
    end = min(wanted, *(c["tau"][-1] for c in usable.values()))
    grid = np.linspace(0.0, end, settings.n_opening)
    per_run = {cid: pd.DataFrame({"t_over_t_fill": grid,
                                  "drag_area_ratio": np.interp(grid, c["tau"], c["dar"]),
                                  "projected_area_ratio": np.interp(grid, c["tau"], c["par"])})
               for cid, c in usable.items()}
    rm_of = dict(zip(runs["case_id"], runs["mass_ratio"].to_numpy(dtype=float), strict=True))
    rm = np.array([rm_of[cid] for cid in per_run])
    result: dict[str, Any] = {"grid": grid, "per_run": per_run, "fill": fill, "cv": {},
                              "clipped": {}, "basis": basis, "bandwidth": {},
                              "mass_ratio": {cid: float(rm_of[cid]) for cid in per_run}}
    ids = np.array(list(per_run))
    for col in ("drag_area_ratio", "projected_area_ratio"):
        stack = np.vstack([f[col].to_numpy() for f in per_run.values()])
        pop = PopulationFit(rm, stack)
        mean, sigma = pop.predict(mass_grid)           # (n_m, n_t)
        result["bandwidth"][col] = pop.bandwidth
        result["clipped"][col] = int(np.count_nonzero(mean < 0.0))
        factor = 1.0
        if len(per_run) >= 2:
            # Leave one run out: predict its curve from the runs at its mass ratio.
            loo, loo_sigma = pop.loo()
            cv = scores("loo-runs", (loo - stack).ravel(), None)
            with np.errstate(invalid="ignore", divide="ignore"):
                z = np.where(loo_sigma > 0, (stack - loo) / loo_sigma, np.nan)
            factor = _calibrate(cv, z, settings,
                                groups=np.repeat(ids, stack.shape[1]))["factor"]
            result["cv"][col] = cv
        result[col] = np.maximum(mean, 0.0).T                 # (n_t, n_m)
        result[f"{col}_sigma"] = (sigma * factor).T
        result.setdefault("calibration", {})[col] = factor
    nvals = np.array(list(fill.values()))
    pop = PopulationFit(rm, nvals)
    n_mean, n_sigma = pop.predict(mass_grid)
    result["bandwidth"]["fill_constant"] = pop.bandwidth
    factor = 1.0
    if nvals.size >= 2:
        loo, loo_sigma = pop.loo()
        cv = scores("loo", loo - nvals, loo_sigma)
        with np.errstate(invalid="ignore", divide="ignore"):
            factor = _calibrate(cv, (nvals - loo) / loo_sigma, settings)["factor"]
        result["cv"]["fill_constant"] = cv
    result["calibration"]["fill_constant"] = factor
    result["fill_constant"] = n_mean
    result["fill_constant_sigma"] = n_sigma * factor
    result["fill_observed"] = nvals
    result["fill_mass_ratio"] = rm
    return result


def _cx_fit(runs: pd.DataFrame, settings: FitSettings, mass_grid: NDArray,
            left_out: list[dict]) -> dict[str, Any]:
    """Cx = peak / steady force against the mass ratio, as population statistics."""
    rm = runs["mass_ratio"].to_numpy(dtype=float)
    cx = runs["cx"].to_numpy(dtype=float)
    ok = np.isfinite(rm) & (rm >= 0) & np.isfinite(cx) & (cx > 0)
    for cid in runs.loc[~ok, "case_id"]:
        left_out.append({"case_id": cid, "output": "cx", "reason": "no cx > 0 / mass_ratio"})
    rm, cx, ids = rm[ok], cx[ok], runs.loc[ok, "case_id"].tolist()
    if rm.size == 0:
        raise ParameterError("fit: no normal run has cx (peak / steady force) and a mass "
                             "ratio; the opening-load factor cannot be fitted.")
    out: dict[str, Any] = {"ids": ids, "mass_ratio": rm, "observed": cx}
    pop = PopulationFit(rm, cx)
    mean, sigma = pop.predict(mass_grid)
    factor, cv, cv_pred = 1.0, None, np.full(cx.size, np.nan)
    if rm.size >= 2:
        cv_pred, cv_sig = pop.loo()
        cv = scores("loo", cv_pred - cx, cv_sig)
        with np.errstate(invalid="ignore", divide="ignore"):
            factor = _calibrate(cv, (cx - cv_pred) / cv_sig, settings)["factor"]
    out.update(cx=mean, cx_sigma=sigma * factor, calibration=factor,
               fitted=pop.predict(rm)[0], model=None, cv=cv, cv_pred=cv_pred,
               noise=None, warnings=[], bandwidth=pop.bandwidth)
    return out


def fit_aero_table(run_set: RunSet, settings: FitSettings | None = None, *,
                   progress: Callable[[int, int], None] | None = None) -> FitResult:
    """Fit the AeroTable of one canopy from its runs.

    Parameters
    ----------
    run_set : RunSet
        Summary table and histories (:func:`~parafsi.surrogate.read_summary_dir`).
    settings : FitSettings, optional
        Grid and fit settings; default ``FitSettings()``.
    progress : callable, optional
        ``progress(done, total)`` after each GP fit (for a progress bar).

    Returns
    -------
    FitResult

    Raises
    ------
    ParameterError
        Too few usable runs, or runs of different parachutes.
    """
    settings = settings or FitSettings()
    summary = run_set.summary
    normal = summary[summary["status"] == "normal"].reset_index(drop=True)
    excluded = [{"case_id": r.case_id, "status": r.status,
                 "reason": f"status {r.status}" + (f": {r.reason}" if r.reason else "")}
                for r in summary[summary["status"] != "normal"].itertuples(index=False)]
    normal, out_of_range = _physical_range_rows(normal)
    excluded.extend(out_of_range)
    if len(normal) < settings.min_runs:
        raise ParameterError(
            f"fit: {len(normal)} run(s) with status normal in "
            f"{str(run_set.root / 'summary.csv')!r}; at least {settings.min_runs} are "
            f"needed (left out: {', '.join(d['case_id'] for d in excluded) or 'none'}).")
    d0_m = _one_value(normal, "nominal_diameter_m", "m")
    s0_m2 = _one_value(normal, "reference_area_m2", "m2")
    left_out: list[dict] = []
    data = _static_data(normal, left_out)
    for name, frame in data.items():
        if len(frame) < settings.min_runs:
            raise ParameterError(f"fit: only {len(frame)} run(s) have a usable {name}; at "
                                 f"least {settings.min_runs} are needed.")
    q_all = 0.5 * normal["density_kg_m3"] * normal["speed_m_s"] ** 2
    q_lo, q_hi = float(q_all.min()), float(q_all.max())
    span = (q_hi - q_lo) / float(q_all.median())
    use_q = {"auto": span > settings.min_dynamic_pressure_span, "always": q_hi > q_lo,
             "never": False}[settings.dynamic_pressure]
    features = ["alpha_rad", "dynamic_pressure_pa"] if use_q else ["alpha_rad"]

    n_static = sum(1 + n_splits(len(f), settings.cv_max_loo, settings.cv_folds)
                   for f in data.values())
    total = n_static
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(min(done, total), total)

    a_hi = float(max(f["alpha_rad"].max() for f in data.values()))
    if a_hi > 0.0:
        top = min(a_hi + settings.alpha_margin_rad, math.pi)
        n_steps = max(1, math.ceil(top / settings.alpha_step_rad - 1e-9))
        alpha_grid = np.linspace(0.0, top, n_steps + 1)
    else:
        alpha_grid = np.zeros(1)          # axial runs only: nothing known off the axis
    q_grid = np.linspace(q_lo, q_hi, settings.n_dynamic_pressure) if use_q else None
    if q_grid is None:
        X_grid = alpha_grid[:, None]
    else:
        X_grid = np.column_stack([np.repeat(alpha_grid, q_grid.size),
                                  np.tile(q_grid, alpha_grid.size)])
    shape = (alpha_grid.size,) if q_grid is None else (alpha_grid.size, q_grid.size)
    grid_values: dict[str, NDArray] = {}
    models: dict[str, Any] = {}
    cv_scores: dict[str, Any] = {}
    noise: dict[str, Any] = {}
    fit_warnings: dict[str, list[str]] = {}
    calibration: dict[str, float] = {}
    static_runs = []
    kernel_inputs: dict[str, list[str]] = {}
    dropped: dict[str, list[dict]] = {}
    at_lower: dict[str, list[dict]] = {}
    for name, (parity, positive) in STATIC_OUTPUTS.items():
        frame = data[name]
        y = frame["value"].to_numpy(dtype=float)
        keep = list(range(len(features)))
        dropped[name], at_lower[name] = [], []
        while True:
            X = frame[features].to_numpy(dtype=float)[:, keep]
            model = _estimator(settings, parity, positive).fit(X, y)
            lower, upper = _length_scales_at_bounds(model)
            # An input whose length scale ends at the upper bound does not change the output
            # over the sampled range: drop it from this output's kernel and refit (never the
            # angle of attack, the parity input).
            gone = [j for j in upper if j != 0]
            if not gone:
                break
            for j in gone:
                dropped[name].append({"input": features[keep[j]], "reason": (
                    f"length scale at its upper bound ({_MAX_LENGTH_SCALE:g} x the input's "
                    f"spread): {name} does not vary with {features[keep[j]]} over the "
                    f"sampled range")})
            keep = [k for j, k in enumerate(keep) if j not in gone]
        for j in lower:
            at_lower[name].append({"input": features[keep[j]], "reason": (
                "length scale at the smoothness prior's lower bound (min_length_scale = 0.3 "
                "x the input's spread, kept: a shorter one falls back to the mean between "
                "sampled angles, docs/surrogate.md)")})
        kernel_inputs[name] = [features[k] for k in keep]
        model, cv, cv_pred, factor = _fit_output(X, y, _estimator(settings, parity, positive),
                                                 settings, tick)
        calibration[name] = factor
        mean, sigma = model.predict(X_grid[:, keep], return_std=True)
        sigma = sigma * factor
        if parity == "odd":
            mean.reshape(shape)[0] = 0.0          # exact 0 at alpha 0 (odd)
            sigma.reshape(shape)[0] = 0.0
        grid_values[name], grid_values[f"{name}_sigma"] = mean.reshape(shape), \
            sigma.reshape(shape)
        fitted, fitted_sigma = model.predict(X, return_std=True)
        fitted_sigma = fitted_sigma * factor
        static_runs.append(frame.assign(output=name, fitted=fitted, fitted_sigma=fitted_sigma,
                                        residual=y - fitted, cv_prediction=cv_pred,
                                        cv_residual=y - cv_pred))
        models[name], cv_scores[name] = model, cv
        if positive:
            # Fitted in log: the scatter in absolute terms is ~ y * sigma_log (first order).
            noise[f"{name}_log"] = model.noise_std_
            noise[name] = model.noise_std_ * float(np.exp(np.mean(np.log(y))))
        else:
            noise[name] = model.noise_std_
        fit_warnings[name] = model.fit_warnings_
    rm_all = normal["mass_ratio"].to_numpy(dtype=float)
    rm_all = rm_all[np.isfinite(rm_all) & (rm_all >= 0)]
    if rm_all.size == 0:
        raise ParameterError("fit: no normal run has a mass ratio (summary column "
                             "mass_ratio, 0 for infinite mass); the opening model cannot be "
                             "fitted.")
    rm_lo, rm_hi = float(rm_all.min()), float(rm_all.max())
    mass_grid = (np.linspace(rm_lo, rm_hi, settings.n_mass_ratio) if rm_hi > rm_lo
                 else np.array([rm_lo]))
    opening = _opening_curves(normal, run_set, settings, d0_m, mass_grid, left_out)
    cx = _cx_fit(normal, settings, mass_grid, left_out)
    models["cx"] = cx["model"]
    cv_scores["cx"] = cx["cv"]
    fit_warnings["cx"] = cx["warnings"]
    calibration["cx"] = cx["calibration"]
    calibration.update(opening["calibration"])
    cv_scores.update(opening["cv"])
    single = mass_grid.size == 1
    curves = {k: (opening[k][:, 0] if single else opening[k])
              for k in ("drag_area_ratio", "drag_area_ratio_sigma", "projected_area_ratio",
                        "projected_area_ratio_sigma")}
    if progress is not None:
        progress(total, total)

    used = sorted(set().union(*(set(f["case_id"]) for f in data.values()),
                              opening["per_run"], cx["ids"]))
    source = _source(set(normal.loc[normal["case_id"].isin(used), "source"]))
    a_lo = float(min(f["alpha_rad"].min() for f in data.values()))
    provenance = {
        "source": source, "run_ids": used, "fit_method": FIT_METHOD,
        "fit_description": FIT_DESCRIPTION,
        "cv_scores": cv_scores, "noise_sigma": noise, "sigma_definition": SIGMA_DEFINITION,
        "sigma_calibration": calibration,
        "inputs": features, "kernel_inputs": kernel_inputs, "dropped_inputs": dropped,
        "length_scale_at_lower_bound": at_lower,
        "n_runs": {"summary": len(summary), "normal": len(normal),
                                       **{k: len(v) for k, v in data.items()},
                                       "opening": len(opening["per_run"]),
                                       "cx": len(cx["ids"])},
        "excluded": excluded, "left_out": left_out,
        "sampled": {"alpha_rad": [a_lo, a_hi], "dynamic_pressure_pa": [q_lo, q_hi],
                    "mass_ratio": [rm_lo, rm_hi]},
        "fill_constants": opening["fill"], "opening_basis": opening["basis"],
        "run_mass_ratios": opening["mass_ratio"],
        "mass_ratio_bandwidth": {**opening["bandwidth"], "cx": cx["bandwidth"]},
        "settings": asdict(settings),
    }
    table = AeroTable.from_arrays(
        alpha_rad=alpha_grid, dynamic_pressure_pa=q_grid,
        alpha_range_rad=(0.0, a_hi),
        dynamic_pressure_range_pa=(q_lo, q_hi) if use_q else None,
        **grid_values, reference_area_m2=s0_m2, reference_length_m=d0_m,
        t_over_t_fill=opening["grid"], **curves,
        fill_constant=opening["fill_constant"],
        fill_constant_sigma=opening["fill_constant_sigma"],
        mass_ratio=mass_grid, cx=cx["cx"], cx_sigma=cx["cx_sigma"],
        mass_ratio_range=(rm_lo, rm_hi), provenance=provenance)
    static_frame = pd.concat(static_runs, ignore_index=True)
    cx_runs = pd.DataFrame({"case_id": cx["ids"], "mass_ratio": cx["mass_ratio"],
                            "observed": cx["observed"], "fitted": cx["fitted"],
                            "cv_prediction": cx["cv_pred"]})
    report = _report(table, static_frame, cx_runs, opening, fit_warnings)
    return FitResult(table=table, report=report, static_runs=static_frame,
                     opening_runs=opening["per_run"],
                     models={**models, "cx_runs": cx_runs})


def _finite_or_none(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def _report(table: AeroTable, static_runs: pd.DataFrame, cx_runs: pd.DataFrame,
            opening: dict, fit_warnings: dict) -> dict[str, Any]:
    prov = table.header()["provenance"]
    residuals = [{k: (_finite_or_none(v) if isinstance(v, float) else v)
                  for k, v in row.items()}
                 for row in static_runs[["case_id", "output", "alpha_rad",
                                         "dynamic_pressure_pa", "value", "fitted",
                                         "fitted_sigma", "residual", "cv_prediction",
                                         "cv_residual"]].to_dict("records")]
    cx_res = [{k: (_finite_or_none(v) if isinstance(v, float) else v) for k, v in r.items()}
              for r in cx_runs.to_dict("records")]
    a = table.static["alpha_rad"].to_numpy()
    inside = ~table.static["extrapolated"].to_numpy()
    c_d = (table.static["c_t"] * np.cos(a) + table.static["c_n"] * np.sin(a)).to_numpy()
    checks = {
        "c_t_positive_on_grid": bool(np.all(table.static["c_t"] > 0)),
        "drag_positive_in_sampled_range": bool(np.all(c_d[inside] > 0)),
        "c_n_zero_at_alpha_0": bool(np.all(table.static.loc[a == 0, "c_n"] == 0)),
        "opening_mean_clipped_at_0": opening["clipped"],
    }
    return {"format": "parafsi-fit-report", "format_version": 1,
            "source": prov["source"], "fit_method": prov["fit_method"],
            "fit_description": prov["fit_description"],
            "inputs": prov["inputs"], "kernel_inputs": prov["kernel_inputs"],
            "dropped_inputs": prov["dropped_inputs"],
            "length_scale_at_lower_bound": prov["length_scale_at_lower_bound"],
            "mass_ratio_bandwidth": prov["mass_ratio_bandwidth"],
            "n_runs": prov["n_runs"],
            "cv_scores": prov["cv_scores"], "noise_sigma": prov["noise_sigma"],
            "sigma_calibration": prov["sigma_calibration"],
            "sigma_definition": prov["sigma_definition"], "sampled": prov["sampled"],
            "fill_constant": {"mass_ratio": table.opening_cx["mass_ratio"].tolist(),
                              "mean": table.opening_cx["fill_constant"].tolist(),
                              "sigma": table.opening_cx["fill_constant_sigma"].tolist(),
                              "per_run": prov["fill_constants"],
                              "run_mass_ratio": prov["run_mass_ratios"]},
            "opening_basis": prov["opening_basis"],
            "excluded": prov["excluded"], "left_out": prov["left_out"],
            "physics_checks": checks, "fit_warnings": fit_warnings,
            "residuals": {"static": residuals, "cx": cx_res},
            "settings": prov["settings"]}


def fit_summary_dir(directory: str | os.PathLike, settings: FitSettings | None = None, *,
                    progress: Callable[[int, int], None] | None = None) -> FitResult:
    """Read a post-processing output directory and fit it (see :func:`fit_aero_table`).

    Parameters
    ----------
    directory : path-like
        Output directory of ``parafsi post``: ``summary.csv`` plus ``<case_id>/history.csv``
        per run (read with :func:`~parafsi.surrogate.read_summary_dir`).
    settings : FitSettings or None, default: None
        Grid and fit settings; None means ``FitSettings()``.
    progress : callable or None, default: None
        ``progress(done, total)`` called after each GP fit (for a progress bar).

    Returns
    -------
    FitResult
        The table, the fit report and the data behind the plots.

    Raises
    ------
    ReadError
        When the summary table cannot be read (see :func:`read_summary_dir`).
    ParameterError
        Too few usable runs, or runs of different parachutes.
    """
    return fit_aero_table(read_summary_dir(directory), settings, progress=progress)
