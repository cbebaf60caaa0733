"""Empty-tunnel check: written empty-tunnel decks, synthetic d3plot air states (lasso-python
writer) with known deviations, and the ``parafsi post`` report."""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest

from parafsi import ReadError
from parafsi.config import CaseConfig
from parafsi.lsdyna_decks import Node
from parafsi.lsdyna_decks.builders import AIR_FILE, build_deck
from parafsi.lsdyna_decks.sweep import write_case_deck
from parafsi.lsdyna_decks.units import unit_system
from parafsi.meshing import build_air_box, build_structure_mesh
from parafsi.postprocess.tunnel import (
    PRESSURE_TOLERANCE,
    VELOCITY_TOLERANCE,
    check_empty_tunnel,
)

lasso = pytest.importorskip("lasso.dyna")


def _case(units="kg-m-s", angle=0.0):
    cfg = CaseConfig().with_value("case.kind", "empty_tunnel")
    for k, v in {"case.unit_system": units, "mesh.canopy_element_size_m": 0.3,
                 "air_box.core_cell_size_m": 0.6, "air_box.max_cell_size_m": 1.2,
                 "flow.angle_of_attack_rad": angle}.items():
        cfg = cfg.with_value(k, v)
    return cfg


def _write_run(tmp_path, cfg, *, du=(0.0, 0.0, 0.0), dp=0.0, after_s=0.0):
    """Deck folder + a d3plot whose air moves at the ramped free stream (+ du after
    ``after_s``) with pressure PREF (+ dp after ``after_s``), in deck units."""
    structure = build_structure_mesh(cfg)
    box = build_air_box(cfg, structure)
    d = tmp_path / cfg.case_id
    write_case_deck(cfg, d, structure=structure, air_box=box)
    deck = build_deck(cfg, structure, box)
    node = next(k for k in deck.files[AIR_FILE] if isinstance(k, Node))
    us = unit_system(cfg.case.unit_system)
    at = lasso.ArrayType
    plot = lasso.D3plot()
    xyz = node.xyz.astype(np.float32)
    plot.arrays[at.node_coordinates] = xyz
    plot.arrays[at.element_solid_node_indexes] = box.cells()
    plot.arrays[at.element_solid_part_indexes] = np.zeros(box.n_cells, int)
    plot.arrays[at.part_ids] = np.array([6])
    plot.arrays[at.part_titles_ids] = np.array([6])
    plot.arrays[at.part_titles] = np.array([b"air".ljust(72)])
    t = np.arange(0.0, 0.1 + 1e-9, 0.004)
    a = cfg.flow.angle_of_attack_rad
    v = cfg.flow.speed_m_s * np.array([math.sin(a), 0.0, math.cos(a)])
    ramp = np.clip(t / cfg.run.inflow_ramp_s, 0, 1)
    vel = ramp[:, None] * v[None, :] + (t >= after_s)[:, None] * np.asarray(du)[None, :]
    p = cfg.flow.pressure_pa + dp * (t >= after_s)
    plot.arrays[at.global_timesteps] = us.to_deck_array(t, "time").astype(np.float32)
    plot.arrays[at.node_displacement] = np.repeat(xyz[None], t.size, 0)
    plot.arrays[at.node_velocity] = np.repeat(
        us.to_deck_array(vel, "velocity")[:, None, :], box.n_nodes, 1).astype(np.float32)
    stress = np.zeros((t.size, box.n_cells, 1, 6), np.float32)
    stress[..., :3] = -us.to_deck_array(p, "pressure")[:, None, None, None]
    plot.arrays[at.element_solid_stress] = stress
    plot.write_d3plot(str(d / "d3plot"))
    return d, box


@pytest.mark.parametrize("units", ["kg-m-s", "t-mm-s"])
def test_a_tunnel_that_holds_the_flow_passes(tmp_path, units):
    cfg = _case(units, angle=0.2)
    d, box = _write_run(tmp_path, cfg)
    check = check_empty_tunnel(d)
    # float32 states: deviations at rounding level (1e-6 relative)
    assert check.velocity_deviation < 1e-5 and check.pressure_deviation < 1e-2
    assert check.passed and check.n_solids == box.n_cells and check.n_nodes == box.n_nodes
    # settled after the ramp and one acoustic transit of the box along the flow
    c = math.sqrt(1.4 * cfg.flow.pressure_pa / cfg.flow.density_kg_m3)
    pts = box.points_m()
    direction = np.array([math.sin(0.2), 0.0, math.cos(0.2)])
    assert check.settled_from_s == pytest.approx(
        cfg.run.inflow_ramp_s + np.ptp(pts @ direction) / c, rel=1e-6)
    assert 0 < check.settled.sum() < check.times_s.size
    np.testing.assert_allclose(check.velocity_intended_m_s[-1],
                               cfg.flow.speed_m_s * direction, rtol=1e-12)


def test_the_former_zero_scale_factor_skew_and_a_pressurised_box_fail(tmp_path):
    cfg = _case()
    # SF = 0 read as 1: the inlet moved at (1, 1, 28.6) m/s, 4.9 % off
    d, _ = _write_run(tmp_path / "skew", cfg, du=(1.0, 1.0, 0.0))
    check = check_empty_tunnel(d)
    assert check.velocity_deviation == pytest.approx(math.sqrt(2) / 28.6, rel=1e-5)
    assert check.velocity_deviation > VELOCITY_TOLERANCE and not check.passed
    # a dashpot outflow pressurising the box by rho c V = 12 kPa (24 q)
    d, _ = _write_run(tmp_path / "dashpot", cfg, dp=1.225 * 340.3 * 28.6, after_s=0.03)
    check = check_empty_tunnel(d)
    assert check.pressure_deviation == pytest.approx(
        1.225 * 340.3 * 28.6 / cfg.flow.dynamic_pressure_pa, rel=1e-4)
    assert check.pressure_deviation > PRESSURE_TOLERANCE and not check.passed
    assert check.pressure_max_dev_pa[0] < 1.0                  # before the disturbance


def test_post_reports_the_tunnel_check(tmp_path):
    from parafsi.cli import main

    cfg = _case()
    d, _ = _write_run(tmp_path, cfg, du=(0.0, 0.0, 0.2))     # 0.7 % of V: passes
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["-q", "post", str(d), "-o", str(tmp_path / "post")]) == 0
    text = out.getvalue()
    assert cfg.case_id in text and "tunnel   PASS" in text and "0.70 % of V" in text
    doc = json.loads((tmp_path / "post" / cfg.case_id / "tunnel_check.json").read_text())
    assert doc["passed"] and doc["velocity_deviation"] == pytest.approx(0.2 / 28.6, rel=1e-4)
    history = (tmp_path / "post" / cfg.case_id / "tunnel_history.csv").read_text()
    assert history.count("\n") == 1 + 26


def test_clear_errors(tmp_path):
    cfg = _case()
    d, _ = _write_run(tmp_path, cfg)
    (d / "d3plot").unlink()
    with pytest.raises(ReadError, match="no d3plot; run the empty-tunnel deck first"):
        check_empty_tunnel(d)
    im = CaseConfig()
    write_case_deck(im.with_value("mesh.canopy_element_size_m", 0.3)
                    .with_value("air_box.core_cell_size_m", 0.6)
                    .with_value("air_box.max_cell_size_m", 1.2), tmp_path / "im")
    with pytest.raises(ReadError, match="not 'empty_tunnel'"):
        check_empty_tunnel(tmp_path / "im")
