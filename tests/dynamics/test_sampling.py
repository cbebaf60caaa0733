"""Quasi-random (scrambled Sobol) sampling of the Monte Carlo and its sampling error."""

from __future__ import annotations

import numpy as np
import pytest

from parafsi._exceptions import ParameterError
from parafsi.dynamics import MonteCarloSettings, Release, Uncertainty, WindProfile, monte_carlo
from parafsi.dynamics._qmc import SobolNormals, gauss_markov_kl, sobol_columns
from parafsi.dynamics.montecarlo import _draw_layout
from parafsi.dynamics.sampling import samples_for, sampling_error

from ._helpers import analytic_aero, paper_system

REL = Release(latitude_deg=40.0, longitude_deg=116.0, height_m=146.0)
WIND = WindProfile.from_speed_direction([10.0, 100.0], [3.0, 5.0], np.radians([270.0, 290.0]))
SYSTEM = paper_system()


def test_bad_sampling_is_a_parameter_error():
    with pytest.raises(ParameterError, match="sampling"):
        MonteCarloSettings(sampling="latin")


def test_kl_factor_reproduces_the_exponential_covariance():
    lf = gauss_markov_kl(120, 1.0, 30.0)
    i = np.arange(120)
    np.testing.assert_allclose(lf @ lf.T, np.exp(-np.abs(i[:, None] - i[None, :]) / 30.0),
                               atol=1e-10)
    var = (lf**2).sum(axis=0)
    assert np.all(np.diff(var) <= 1e-12)                     # modes by decreasing variance


def test_sobol_normals_are_standard_normal_and_follow_the_layout():
    layout = _draw_layout(50)
    cols = sobol_columns(layout)
    assert sorted(cols.tolist()) == list(range(len(cols)))   # a permutation
    assert cols[7 + 3 + 1 + 1] == 0                          # wind bias first
    z = SobolNormals(1024, len(cols), seed=3, columns=cols)
    a = z.standard_normal((1024, 6))
    assert np.abs(a.mean(axis=0)).max() < 2e-3               # QMC: far below 1/sqrt(n)
    assert np.abs(a.std(axis=0) - 1.0).max() < 0.01
    gm = z.gauss_markov(1024, 50, 1.0, 30.0)
    i = np.arange(50)
    cov = np.cov(gm, rowvar=False)
    assert np.abs(cov - np.exp(-np.abs(i[:, None] - i[None, :]) / 30.0)).max() < 0.12
    with pytest.raises(ValueError, match="coordinates"):
        z.standard_normal((1024, len(cols)))


def test_sobol_reproduces_and_agrees_with_pseudo_random():
    s = MonteCarloSettings(n_samples=256, seed=5, sampling="sobol")
    a = monte_carlo(REL, WIND, analytic_aero(), SYSTEM, model="3dof", settings=s,
                    nominal=False)
    b = monte_carlo(REL, WIND, analytic_aero(), SYSTEM, model="3dof", settings=s,
                    nominal=False)
    np.testing.assert_array_equal(a.impacts_ne_m, b.impacts_ne_m)
    ref = monte_carlo(REL, WIND, analytic_aero(), SYSTEM, model="3dof",
                      settings=MonteCarloSettings(n_samples=2000, seed=9), nominal=False)
    se = np.sqrt(np.diag(ref.covariance_m2) / 256)
    assert np.all(np.abs(a.mean_ne_m - ref.mean_ne_m) < 4 * se)
    np.testing.assert_allclose(np.sqrt(np.diag(a.covariance_m2)),
                               np.sqrt(np.diag(ref.covariance_m2)), rtol=0.1)
    assert a.radius_m == pytest.approx(ref.radius_m, rel=0.08)


def test_sobol_has_the_smaller_radius_error():
    """Repeated scrambles vs repeated seeds at equal sample counts (3-DOF, default
    uncertainties): the quasi-random radius error is smaller (measured ~2x at 256)."""
    aero = analytic_aero()
    errs = {}
    for sampling in ("pseudo", "sobol"):
        errs[sampling] = sampling_error(
            REL, WIND, aero, SYSTEM, Uncertainty(), model="3dof", repeats=10,
            settings=MonteCarloSettings(n_samples=256, seed=100, sampling=sampling))
    assert errs["sobol"].radius_se_m < 0.8 * errs["pseudo"].radius_se_m
    assert errs["sobol"].radius_mean_m == pytest.approx(errs["pseudo"].radius_mean_m,
                                                        rel=0.05)
    assert errs["sobol"].sampling == "sobol" and errs["sobol"].repeats == 10


def test_probability_error_and_samples_for():
    from parafsi.dynamics.decision import CircleArea

    probe = monte_carlo(REL, WIND, analytic_aero(), SYSTEM, model="3dof", nominal=False,
                        settings=MonteCarloSettings(n_samples=64))
    area = CircleArea(center_ne_m=probe.mean_ne_m, radius_m=0.5 * probe.radius_m)
    err = sampling_error(REL, WIND, analytic_aero(), SYSTEM, model="3dof", repeats=4,
                         area=area, settings=MonteCarloSettings(n_samples=128))
    assert 0.2 < err.probability_mean < 0.95 and err.probability_se > 0.0
    # a power law recovers its own exponent
    n = np.array([100.0, 400.0, 1600.0])
    assert samples_for(0.01, n, 0.2 / np.sqrt(n)) == pytest.approx(400.0, rel=1e-9)
