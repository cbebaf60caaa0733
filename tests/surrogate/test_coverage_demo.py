"""Honest uncertainty on the demo sweep (48 embedded runs, as ``parafsi demo`` builds it).

Every output's held-out 1-sigma coverage lies inside the 90 % binomial band around 0.683
(on the code before the mass-ratio model the fill constant's was 0.17 and Cx's 0.81); the
inputs whose length scale ended at the upper bound are dropped from their output's kernel
and the table header says so.
"""

from __future__ import annotations

import json

import pytest

from parafsi.config import load_sweep
from parafsi.pipeline.demo import DemoSettings, _sweep_overrides
from parafsi.pipeline.embedded import run_embedded_sweep
from parafsi.surrogate import FitSettings, fit_summary_dir

from ..cli.test_predict import EXAMPLES


@pytest.fixture(scope="module")
def demo_fit(tmp_path_factory):
    root = tmp_path_factory.mktemp("demo")
    case = EXAMPLES / "paper_dgb.toml"
    settings = DemoSettings()
    base_mass = load_sweep(case).base.payload.mass_kg
    sweep = load_sweep(case, overrides=_sweep_overrides(settings, base_mass))
    assert len(sweep) == 48
    post = run_embedded_sweep(sweep, root)
    # the demo's own fit settings (no optimiser restarts)
    return fit_summary_dir(post, FitSettings(n_restarts_optimizer=settings.fit_restarts,
                                             seed=settings.seed))


def test_every_output_covers_inside_the_binomial_band(demo_fit):
    cv = demo_fit.report["cv_scores"]
    expected = {"c_t", "c_n", "c_m", "cx", "fill_constant", "drag_area_ratio",
                "projected_area_ratio"}
    assert expected <= set(cv)
    for name in expected:
        sc = cv[name]
        lo, hi = sc["band_1sigma"]
        assert sc["coverage_n"] == 48            # runs (a curve's nodes count as one run)
        # 90 % band of 48 runs around 0.683: [0.5625, 0.7917]
        assert lo == pytest.approx(27 / 48) and hi == pytest.approx(38 / 48)
        assert lo <= sc["coverage_1sigma"] <= hi, (name, sc)
        assert sc["inside_band_1sigma"] is True
        assert sc["coverage_2sigma"] >= sc["band_2sigma"][0], (name, sc)
        assert sc["calibration_rule"] in ("none", "z_rms", "quantile")


def test_irrelevant_inputs_are_dropped_and_stated(demo_fit, tmp_path):
    rep = demo_fit.report
    assert rep["kernel_inputs"]["c_t"] == ["alpha_rad", "dynamic_pressure_pa"]
    for name in ("c_n", "c_m"):
        assert rep["kernel_inputs"][name] == ["alpha_rad"]
        (d,) = rep["dropped_inputs"][name]
        assert d["input"] == "dynamic_pressure_pa" and "upper bound" in d["reason"]
    assert not any("upper bound" in w for msgs in rep["fit_warnings"].values() for w in msgs)
    demo_fit.table.write(tmp_path)
    head = json.loads((tmp_path / "aero_table.json").read_text())
    assert head["format_version"] == 2
    assert head["provenance"]["dropped_inputs"]["c_n"][0]["input"] == "dynamic_pressure_pa"


def test_fill_constant_per_population_on_the_demo(demo_fit):
    table = demo_fit.table
    lo, hi = table.mass_ratio_range
    n_inf, n_fin = float(table.fill_constant_at(lo)), float(table.fill_constant_at(hi))
    # embedded model: infinite mass fills at n = 2.10, the finite-mass runs at 3.5-3.8
    assert n_inf == pytest.approx(2.0995, abs=0.01)
    assert 3.4 < n_fin < 3.9
    assert float(table.fill_constant_sigma_at(lo)) < 0.01
