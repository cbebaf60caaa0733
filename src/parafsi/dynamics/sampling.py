"""Sampling error of a Monte Carlo prediction, from repeated independent runs.

For quasi-random (scrambled Sobol) sampling no per-run formula gives the error; the standard
recipe (Owen 1997; L'Ecuyer 2018) is to repeat the run with independent scramblings and take
the spread of the results. The same repetition with independent pseudo-random seeds gives
the pseudo-random error on an equal footing.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import check_integer
from .montecarlo import MonteCarloSettings, Uncertainty, monte_carlo
from .parameters import DescentSystem, Release

__all__ = ["SamplingError", "samples_for", "sampling_error"]


@dataclass(frozen=True, kw_only=True, slots=True)
class SamplingError:
    """Spread of a prediction over independent repetitions.

    Attributes
    ----------
    sampling : str
        ``"pseudo"`` or ``"sobol"``.
    n_samples : int
        Samples per run.
    repeats : int
        Independent runs (seeds ``seed, seed + 1, ...``).
    radius_mean_m : float
        Mean of the target-circle radius over the runs [m].
    radius_se_m : float
        Standard error of the radius of *one* run (sample standard deviation over the
        runs) [m].
    probability_mean : float or None
        Mean fraction of impacts inside the area (None without an area) [-].
    probability_se : float or None
        Standard error of that fraction for one run [-].
    """

    sampling: str
    n_samples: int
    repeats: int
    radius_mean_m: float
    radius_se_m: float
    probability_mean: float | None = None
    probability_se: float | None = None

    @property
    def radius_relative_se(self) -> float:
        """``radius_se_m / radius_mean_m`` [-]."""
        return self.radius_se_m / self.radius_mean_m


def sampling_error(release: Release, wind: Any, table: Any, system: DescentSystem,
                   uncertainty: Uncertainty | None = None, *,
                   settings: MonteCarloSettings | None = None, repeats: int = 8,
                   area: Any = None, atmosphere: Any = None, model: str = "9dof"
                   ) -> SamplingError:
    """Standard errors of the radius and of the probability of landing inside.

    Parameters
    ----------
    release : Release
        The release.
    wind : WindProfile
        Best-estimate wind.
    table : AeroTable, AnalyticAero or AeroData
        Aerodynamics.
    system : DescentSystem
        The parachute-payload system.
    uncertainty : Uncertainty, optional
        Input uncertainties (default :class:`Uncertainty` ()).
    settings : MonteCarloSettings, optional
        Samples, sampling method and the first seed.
    repeats : int, default: 8
        Independent runs, >= 2.
    area : CircleArea or PolygonArea, optional
        Landing area in the prediction's frame (origin under the release point).
    atmosphere : Atmosphere, optional
        Default ISA.
    model : {"9dof", "6dof", "3dof"}, default: "9dof"
        Descent model.
    """
    from .planning import points_inside

    check_integer("sampling_error", "repeats", repeats, minimum=2)
    s = MonteCarloSettings() if settings is None else settings
    radii, probs = [], []
    for r in range(repeats):
        pred = monte_carlo(release, wind, table, system, uncertainty, atmosphere=atmosphere,
                           model=model, settings=dataclasses.replace(s, seed=s.seed + r),
                           nominal=False)
        radii.append(pred.radius_m)
        if area is not None:
            probs.append(float(points_inside(area, pred.impacts_ne_m).mean()))
    radii_a = np.asarray(radii)
    out = {"radius_mean_m": float(radii_a.mean()), "radius_se_m": float(radii_a.std(ddof=1))}
    if probs:
        p = np.asarray(probs)
        out.update(probability_mean=float(p.mean()), probability_se=float(p.std(ddof=1)))
    return SamplingError(sampling=s.sampling, n_samples=s.n_samples, repeats=repeats, **out)


def samples_for(target_se: float, n: Any, se: Any) -> float:
    """Samples needed for a standard error ``target_se``, from a power law
    ``se = c n^-a`` fitted (least squares in logs) to measured ``(n, se)`` pairs.

    Parameters
    ----------
    target_se : float
        The wanted standard error (same unit as ``se``).
    n : array_like
        Sample counts measured.
    se : array_like
        Their standard errors.
    """
    ln, ls = np.log(np.asarray(n, float)), np.log(np.asarray(se, float))
    slope, icpt = np.polyfit(ln, ls, 1)
    return float(math.exp((math.log(target_se) - icpt) / slope))
