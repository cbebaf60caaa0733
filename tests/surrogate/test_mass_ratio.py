"""Fill constant and opening curves against the mass ratio, and the descent model's pick."""

from __future__ import annotations

import shutil

import numpy as np
import pandas as pd
import pytest

import parafsi.dynamics  # noqa: F401  (loads numba at collection, before the state guard)
from parafsi.config import CaseConfig
from parafsi.dynamics import DescentSystem
from parafsi.dynamics.simulation import build_inputs, descent_mass_ratio
from parafsi.dynamics.state import P_FILL_N
from parafsi.surrogate import AeroTable, FitSettings, fit_summary_dir

from ._synthetic import write_summary_dir

ALPHAS = [0, 5, 10, 15, 20]
SPEEDS = (20.0, 28.6, 35.0)
N_INFINITE, N_FINITE = 2.1, 3.7
#: Payload of the finite-mass runs [kg]: R_m = 1.225 (0.55 x 5.81)^1.5 / 206 = 0.034.
MASS_KG = 206.0
FAST = FitSettings(n_restarts_optimizer=0, cv_max_loo=4, cv_folds=4)


@pytest.fixture(scope="module")
def two_populations(tmp_path_factory):
    """The same angles and speeds at infinite mass and at one finite mass: the runs differ
    only in their mass ratio (and their fill constant)."""
    root = tmp_path_factory.mktemp("two")
    other = tmp_path_factory.mktemp("finite")
    a = write_summary_dir(root, alphas_deg=ALPHAS, speeds_m_s=SPEEDS, seed=4, noise=0.003,
                          fill_constant=N_INFINITE, prefix="inf")
    b = write_summary_dir(other, alphas_deg=ALPHAS, speeds_m_s=SPEEDS, seed=5, noise=0.003,
                          mass_kg=MASS_KG, fill_constant=N_FINITE, prefix="fm")
    for cid in b["case_id"]:
        shutil.copytree(other / cid, root / cid)
    pd.concat([a, b], ignore_index=True).to_csv(root / "summary.csv", index=False)
    return root, fit_summary_dir(root, FAST)


def test_fill_constant_differs_between_infinite_and_finite_mass(two_populations, tmp_path):
    _, result = two_populations
    table = result.table
    rm_lo, rm_hi = table.mass_ratio_range
    assert rm_lo == 0.0 and rm_hi == pytest.approx(0.034, abs=0.002)
    n0, s0 = float(table.fill_constant_at(0.0)), float(table.fill_constant_sigma_at(0.0))
    n1 = float(table.fill_constant_at(rm_hi))
    s1 = float(table.fill_constant_sigma_at(rm_hi))
    # each population's own n (2 % run scatter: 0.04 and 0.07 over 15 runs) ...
    assert n0 == pytest.approx(N_INFINITE, abs=0.04)
    assert n1 == pytest.approx(N_FINITE, abs=0.06)
    # ... and its own spread: about the 2 % scatter, not the 0.8 of lumping both together
    assert 0.01 < s0 < 0.1 and 0.02 < s1 < 0.15
    assert n1 - n0 > 10 * max(s0, s1)
    # the one lumped value of a format-1 table would sit between the two
    assert abs(table.fill_constant - 0.5 * (N_INFINITE + N_FINITE)) < 0.3
    # the table keeps it through a write/read
    table.write(tmp_path / "t")
    back = AeroTable.read(tmp_path / "t")
    assert float(back.fill_constant_at(rm_hi)) == pytest.approx(n1, rel=1e-12)
    # the opening curves too are per mass ratio (finite-mass runs have a drag_area_m2 basis)
    assert "mass_ratio" in back.opening.columns


def test_descent_model_takes_the_fill_constant_of_its_own_mass_ratio(two_populations):
    _, result = two_populations
    table = result.table
    cfg = CaseConfig().with_value("payload.mass_kg", MASS_KG)
    system = DescentSystem.from_case(cfg)
    rm = descent_mass_ratio(system, table)
    assert rm == pytest.approx(table.mass_ratio_range[1], rel=0.05)
    inputs = build_inputs(system, table)
    assert inputs.par[P_FILL_N] == pytest.approx(float(table.fill_constant_at(rm)), rel=1e-12)
    assert inputs.par[P_FILL_N] == pytest.approx(N_FINITE, abs=0.08)
    assert inputs.aero.mass_ratio == pytest.approx(rm)
    assert "mass ratio" in inputs.fill_constant_origin
    # relative fill-time spread the Monte Carlo draws: that of the finite-mass population
    frac = inputs.aero.fill_constant_sigma / inputs.aero.fill_constant
    assert frac < 0.05
    # the case file's value stays an explicit override, reported as such
    forced = DescentSystem.from_case(cfg.with_value("descent.fill_constant", 5.0))
    inputs = build_inputs(forced, table)
    assert inputs.par[P_FILL_N] == 5.0
    assert "override" in inputs.fill_constant_origin
    # a very heavy payload (R_m -> 0) takes the infinite-mass population's n
    heavy = DescentSystem.from_case(CaseConfig().with_value("payload.mass_kg", 1e6))
    inputs = build_inputs(heavy, table)
    assert inputs.par[P_FILL_N] == pytest.approx(N_INFINITE, abs=0.05)


def test_format_1_table_still_reads_with_one_fill_constant(tmp_path):
    from pathlib import Path

    examples = Path(__file__).resolve().parents[2] / "examples" / "aero_table"
    table = AeroTable.read(examples)
    assert not table.spans_mass_ratio
    assert np.all(table.opening_cx["fill_constant"] == table.fill_constant)
    assert float(table.fill_constant_at(0.05)) == table.fill_constant
