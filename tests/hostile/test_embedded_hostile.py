"""The embedded inflation model never runs without end: case limits, step and evaluation caps."""

from __future__ import annotations

import re

import pytest

from parafsi import ConfigError, ParameterError
from parafsi.config import CaseConfig
from parafsi.solvers.embedded import _model
from parafsi.solvers.embedded._model import MAX_STEPS, InflationModelError, simulate
from parafsi.solvers.embedded._params import InflationParameters


def test_absurd_speed_is_refused_by_the_case_limits():
    # 1e6 m/s used to make the solver run without end
    with pytest.raises((ConfigError, ParameterError), match=r"'speed_m_s' must lie in"):
        CaseConfig().with_value("flow.speed_m_s", 1.0e6)


def test_too_many_steps_refused_before_solving():
    cfg = CaseConfig().with_value("flow.speed_m_s", 250.0)
    p = InflationParameters.from_case(cfg)
    with pytest.raises(ParameterError, match=re.escape(f"more than the limit {MAX_STEPS:.0e}")):
        simulate(p, end_time_s=1.0e4, interval_s=1.0)


def test_evaluation_cap_stops_a_runaway_integration(monkeypatch):
    p = InflationParameters.from_case(CaseConfig())
    normal = simulate(p, end_time_s=0.5, interval_s=0.01)
    n_normal = int(normal.message.split("(")[1].split()[0])
    assert 100 < n_normal < _model.MAX_RHS_EVALUATIONS / 100       # a wide safety margin
    monkeypatch.setattr(_model, "MAX_RHS_EVALUATIONS", n_normal // 4)
    with pytest.raises(InflationModelError, match="right-hand-side evaluations"):
        simulate(p, end_time_s=0.5, interval_s=0.01)
