"""Cross-validation scores for the surrogate's outputs (leave-one-out or k-fold)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from sklearn.base import clone
from sklearn.model_selection import KFold, LeaveOneOut

__all__ = ["cross_validate", "scores"]


def _split(n: int, max_loo: int, folds: int, seed: int):
    if n <= max_loo:
        return "loo", LeaveOneOut().split(np.zeros(n))
    return f"kfold-{folds}", KFold(folds, shuffle=True, random_state=seed).split(np.zeros(n))


def scores(scheme: str, residual: NDArray, sigma: NDArray | None) -> dict:
    """Summary scores of out-of-sample residuals (units of the output)."""
    r = np.asarray(residual, dtype=float)
    out = {"scheme": scheme, "n": int(r.size),
           "rmse": float(np.sqrt(np.mean(r**2))), "mae": float(np.mean(np.abs(r))),
           "max_abs": float(np.max(np.abs(r)))}
    if sigma is None:
        out["coverage_1sigma"] = out["z_rms"] = None
    else:
        s = np.asarray(sigma, dtype=float)
        out["coverage_1sigma"] = float(np.mean(np.abs(r) <= s))
        # RMS of the standardised held-out residuals: 1 for an honest sigma (Bachoc 2013).
        z = r[s > 0] / s[s > 0]
        out["z_rms"] = float(np.sqrt(np.mean(z**2))) if z.size else None
    return out


def cross_validate(estimator, X: NDArray, y: NDArray, *, max_loo: int, folds: int, seed: int,
                   tick: Callable[[], None] | None = None) -> tuple[dict, NDArray, NDArray]:
    """Out-of-sample prediction of every sample; returns (scores, prediction, sigma).

    The sigma is the predictive one (fit uncertainty plus fitted run-to-run scatter), the
    spread a held-out run should show; ``coverage_1sigma`` near 0.68 means it is honest.
    """
    n = len(y)
    scheme, splits = _split(n, max_loo, folds, seed)
    pred = np.empty(n)
    sig = np.empty(n)
    for train, test in splits:
        model = clone(estimator).fit(X[train], y[train])
        pred[test], sig[test] = model.predict(X[test], return_std=True, include_noise=True)
        if tick is not None:
            tick()
    return scores(scheme, pred - y, sig), pred, sig


def n_splits(n: int, max_loo: int, folds: int) -> int:
    """Number of refits :func:`cross_validate` does for ``n`` samples."""
    return n if n <= max_loo else folds


#: Normal probability inside +-1 and +-2 sigma.
P_1SIGMA = 0.6826894921370859
P_2SIGMA = 0.9544997361036416
#: Probability content of the binomial sampling band the coverage is judged against.
BAND_PROBABILITY = 0.90


def binomial_band(n: int, p: float, level: float = BAND_PROBABILITY) -> tuple[float, float]:
    """Central ``level`` band of the share of ``n`` held-out runs inside a p-interval."""
    from scipy.stats import binom

    a = (1.0 - level) / 2.0
    return float(binom.ppf(a, n, p) / n), float(binom.ppf(1.0 - a, n, p) / n)


def _rule(a: NDArray, n_runs: int) -> tuple[float, str]:
    """The calibration factor for held-out ``|z|`` values ``a`` of ``n_runs`` runs."""
    z_rms = float(np.sqrt(np.mean(a**2)))
    factor = max(1.0, z_rms)
    lo, hi = binomial_band(n_runs, P_1SIGMA)
    if lo <= float(np.mean(a <= factor)) <= hi:
        return factor, "z_rms" if factor > 1.0 else "none"
    q = float(np.quantile(a, P_1SIGMA))
    return (q, "quantile") if q > 0.0 else (factor, "z_rms" if factor > 1.0 else "none")


def calibration(z: NDArray, *, enabled: bool = True, groups: NDArray | None = None) -> dict:
    """The sigma calibration rule on held-out standardised residuals ``z = r / sigma``.

    Rule: (1) as the cross-validation estimate of the GP variance (Bachoc 2013), the sigma
    is scaled up by the RMS of ``z`` when that exceeds 1; (2) when the share of held-out
    runs then inside 1 sigma still lies outside the 90 % binomial band around 0.683 for
    that many runs (heavy tails, or a sigma too wide), the sigma is instead multiplied by
    the 68.3 % quantile of ``|z|`` (up or down), which puts 68.3 % of the held-out runs
    inside 1 sigma. The calibrated coverage is estimated cross-fitted: each run is judged
    against the factor the rule gives without it, so the reported number is out-of-sample
    and not 0.683 by construction.

    Parameters
    ----------
    z : numpy.ndarray
        Standardised held-out residuals (non-finite entries are ignored).
    enabled : bool, default: True
        Apply the rule (False: factor 1, coverage still reported).
    groups : numpy.ndarray or None, default: None
        Run of each entry when a run contributes several (an opening curve's nodes): the
        band is that of the number of runs, and the cross-fit leaves out whole runs.

    Returns
    -------
    dict
        ``factor``, ``rule`` ("none" | "z_rms" | "quantile"), raw and calibrated coverage
        at 1 and 2 sigma, the 90 % bands and whether the calibrated coverage lies inside.
    """
    a = np.abs(np.asarray(z, dtype=float)).ravel()
    g = (np.arange(a.size) if groups is None else np.asarray(groups).ravel())
    ok = np.isfinite(a)
    a, g = a[ok], g[ok]
    labels = np.unique(g)
    n = int(labels.size)
    if n < 3:
        return {"factor": 1.0, "rule": "none", "n": n}
    band1, band2 = binomial_band(n, P_1SIGMA), binomial_band(n, P_2SIGMA)
    raw1, raw2 = float(np.mean(a <= 1.0)), float(np.mean(a <= 2.0))
    factor, rule = _rule(a, n) if enabled else (1.0, "none")
    per_run = np.empty((n, 2))
    for k, lab in enumerate(labels):
        mine = g == lab
        f = _rule(a[~mine], n - 1)[0] if enabled else 1.0
        per_run[k] = np.mean(a[mine] <= f), np.mean(a[mine] <= 2.0 * f)
    cal1, cal2 = (float(v) for v in per_run.mean(axis=0))
    return {"factor": factor, "rule": rule,
            "n": n, "coverage_1sigma_raw": raw1, "coverage_2sigma_raw": raw2,
            "coverage_1sigma": cal1, "coverage_2sigma": cal2,
            "band_1sigma": list(band1), "band_2sigma": list(band2),
            "inside_band_1sigma": bool(band1[0] <= cal1 <= band1[1]),
            "inside_band_2sigma": bool(band2[0] <= cal2 <= band2[1])}
