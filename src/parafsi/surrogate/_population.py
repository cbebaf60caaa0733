"""Run-to-run statistics as smooth functions of the mass ratio (fill constant, Cx, curves).

The opening of a canopy differs between populations of runs that the steady coefficients do
not see: infinite-mass runs (R_m = 0, constant inflow) fill at another n than finite-mass
runs, and a light payload's opening load (Cx) differs from a heavy one's. Each of these
outputs is therefore a *population* quantity: at a mass ratio, the mean of the runs there
and their spread (what the next drop at that mass ratio will show).

Both come from a Gaussian-kernel local regression in R_m with weights
``w_i = exp(-((R_m - R_m,i) / h)^2 / 2)``, local constant (Nadaraya-Watson) or local linear:
the mean is ``l . y`` with the equivalent kernel l, the variance the weighted residual
variance ``sum w r^2 / (V1 (1 - p / n_eff))`` (p = 1 or 2 local parameters, V1 = sum w,
``n_eff = V1^2 / sum w^2``), and the 1-sigma the predictive one for a new run,
``s sqrt(1 + sum l^2)`` (the spread plus the uncertainty of the local mean). Where too few
runs carry weight the variance is the pooled one of all runs about their local means. The
degree and the bandwidth h (:data:`BANDWIDTHS` times the sampled mass-ratio span) are chosen
by the smallest leave-one-out RMSE; within 1 % the local constant and the wider h win. The
local fit is clipped to the range of the runs that carry weight, so between and beyond the
sampled mass ratios it stays between the nearby populations' values instead of
extrapolating a slope.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["BANDWIDTHS", "PopulationFit", "fit_population"]

#: Candidate bandwidths in units of the sampled mass-ratio span [-].
BANDWIDTHS = (0.05, 0.1, 0.2, 0.5, 1.0, 3.0)
#: Fewest effective runs for a local variance [-].
_MIN_N_EFF = 1.5


def _stats(x: NDArray, rm: NDArray, Y: NDArray, h: float, degree: int, *, loo: bool,
           pooled_var: NDArray | None = None) -> tuple[NDArray, NDArray, NDArray]:
    """Local mean, predictive sigma and n_eff at ``x`` (rows), columns of ``Y``."""
    if h > 0:
        logw = -0.5 * ((x[:, None] - rm[None, :]) / h) ** 2
    else:
        logw = np.zeros((x.size, rm.size))
    if loo:
        np.fill_diagonal(logw, -np.inf)
    logw = logw - logw.max(axis=1, keepdims=True)
    w = np.exp(logw)
    v1 = w.sum(axis=1)
    v2 = (w**2).sum(axis=1)
    n_eff = v1**2 / v2
    # Equivalent kernel l (mean = l . y): local constant l = w / V1; local linear
    # l = e1' (D' W D)^-1 D' W with D = [1, rm - x], where the local design allows it.
    ell = w / v1[:, None]
    n_par = np.ones(x.size)
    if degree == 1:
        d = rm[None, :] - x[:, None]
        s1 = (w * d).sum(axis=1)
        s2 = (w * d * d).sum(axis=1)
        det = v1 * s2 - s1**2
        spread = s2 / v1 - (s1 / v1) ** 2
        scale = max(float(np.ptp(rm)), 1e-300)
        ok = (spread > (1e-3 * scale) ** 2) & (n_eff > 3.0) & (det > 0)
        lin = w * (s2[:, None] - s1[:, None] * d) / np.where(ok, det, 1.0)[:, None]
        ell = np.where(ok[:, None], lin, ell)
        n_par = np.where(ok, 2.0, 1.0)
    mean = ell @ Y
    # A local fit never leaves the range of the runs that carry weight there.
    heavy = w > 1e-3
    big = np.where(heavy[:, :, None], Y[None, :, :], -np.inf).max(axis=1)
    small = np.where(heavy[:, :, None], Y[None, :, :], np.inf).min(axis=1)
    mean = np.clip(mean, small, big)
    resid2 = (Y[None, :, :] - mean[:, None, :]) ** 2
    denom = v1 * (1.0 - n_par / n_eff)
    with np.errstate(invalid="ignore", divide="ignore"):
        var = np.einsum("ij,ijk->ik", w, resid2) / denom[:, None]
    thin = n_eff < n_par + _MIN_N_EFF - 1.0
    var[thin] = np.nan if pooled_var is None else pooled_var[None, :]
    lever = (ell**2).sum(axis=1)
    sigma = np.sqrt(np.maximum(var, 0.0) * (1.0 + lever[:, None]))
    return mean, sigma, n_eff


class PopulationFit:
    """Kernel-weighted mean and predictive spread of per-run values against the mass ratio.

    Parameters
    ----------
    mass_ratio : numpy.ndarray, shape (n,)
        R_m of the runs [-].
    values : numpy.ndarray, shape (n,) or (n, k)
        Per-run values (k columns fitted with one bandwidth).
    """

    def __init__(self, mass_ratio: NDArray, values: NDArray) -> None:
        rm = np.asarray(mass_ratio, dtype=float)
        Y = np.asarray(values, dtype=float)
        self.one_column = Y.ndim == 1
        Y = Y[:, None] if Y.ndim == 1 else Y
        self.mass_ratio, self.values = rm, Y
        span = float(rm.max() - rm.min()) if rm.size else 0.0
        self.span = span
        scale = Y.std(axis=0)
        scale[~(scale > 0)] = 1.0
        self.scores: dict[tuple[int, float], float] = {}
        candidates = [0.0] if span == 0.0 else [b * span for b in BANDWIDTHS]
        for degree in (0, 1) if span > 0.0 else (0,):
            for h in candidates:
                mean, _, _ = _stats(rm, rm, Y, h, degree, loo=True,
                                    pooled_var=self._pooled(h, degree))
                self.scores[(degree, h)] = float(np.sqrt(np.nanmean(((mean - Y) / scale)
                                                                    ** 2)))
        lowest = min(self.scores.values())
        # the simplest, smoothest fit within 1 % of the best leave-one-out RMSE: local
        # constant before local linear, then the widest bandwidth
        near = [k for k, r in self.scores.items() if r <= 1.01 * lowest]
        self.degree = min(d for d, _ in near)
        self.bandwidth = max(h for d, h in near if d == self.degree)
        self.pooled_var = self._pooled(self.bandwidth, self.degree)

    def _pooled(self, h: float, degree: int) -> NDArray:
        rm, Y = self.mass_ratio, self.values
        if rm.size < 2:
            return np.zeros(Y.shape[1])
        mean, _, _ = _stats(rm, rm, Y, h, degree, loo=False)
        return ((Y - mean) ** 2).sum(axis=0) / (rm.size - 1)

    def predict(self, x: NDArray) -> tuple[NDArray, NDArray]:
        """Mean and predictive 1-sigma at mass ratios ``x`` (shape (m,) or (m, k))."""
        mean, sigma, _ = _stats(np.asarray(x, dtype=float), self.mass_ratio, self.values,
                                self.bandwidth, self.degree, loo=False,
                                pooled_var=self.pooled_var)
        return (mean[:, 0], sigma[:, 0]) if self.one_column else (mean, sigma)

    def loo(self) -> tuple[NDArray, NDArray]:
        """Leave-one-run-out mean and predictive 1-sigma at every run (shape of values)."""
        if self.mass_ratio.size < 2:
            nan = np.full_like(self.values, np.nan)
            return (nan[:, 0], nan[:, 0]) if self.one_column else (nan, nan)
        mean, sigma, _ = _stats(self.mass_ratio, self.mass_ratio, self.values,
                                self.bandwidth, self.degree, loo=True,
                                pooled_var=self.pooled_var)
        return (mean[:, 0], sigma[:, 0]) if self.one_column else (mean, sigma)


def fit_population(mass_ratio: NDArray, values: NDArray) -> PopulationFit:
    """Fit a :class:`PopulationFit` (convenience)."""
    return PopulationFit(mass_ratio, values)
