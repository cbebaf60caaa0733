"""Fabric layers per ALE cell on the seed's fold, before and after the refined fold zone."""

from __future__ import annotations

import numpy as np
import pytest

from parafsi.meshing import build_air_box, build_structure_mesh
from parafsi.meshing.airbox import refine_axis
from parafsi.meshing.layers import LAYER_WARNING_LIMIT, layers_per_cell


def test_seed_fold_before_and_after_refinement(paper_fm):
    cfg = paper_fm.with_value("case.kind", "infinite_mass")
    s = build_structure_mesh(cfg)
    before = layers_per_cell(s, build_air_box(cfg.with_value("air_box.fold_cell_size_m", 0.0),
                                              s), cfg.geometry.n_gores)
    after = layers_per_cell(s, build_air_box(cfg, s), cfg.geometry.n_gores)
    print(f"layers per cell, seed fold: before {before['max']} {before['distribution']}, "
          f"after {after['max']} {after['distribution']}")
    assert before["max"] > LAYER_WARNING_LIMIT and before["cells_above_limit"] > 100
    assert after["max"] <= LAYER_WARNING_LIMIT and after["cells_above_limit"] == 0
    assert sum(after["distribution"].values()) == after["cells_with_fabric"]


def test_refined_axis_keeps_the_coarse_node_planes_and_growth():
    coarse = np.linspace(-1.0, 1.0, 51)                      # 0.04 m cells
    fine = refine_axis(coarse, lo_m=-0.03, hi_m=0.03, cell_m=0.0025, ratio=1.1)
    d = np.diff(fine)
    assert np.all(d > 0)
    assert d.min() == pytest.approx(0.0025, rel=1e-9)
    assert np.max(np.maximum(d[1:] / d[:-1], d[:-1] / d[1:])) <= 1.1 + 1e-9
    outside = (coarse < fine[np.argmax(d > 0.04 - 1e-9)]) | (coarse > 0.5)
    assert np.isin(np.round(coarse[outside], 12), np.round(fine, 12)).all()
    with pytest.raises(Exception, match="inside the uniform core"):
        refine_axis(coarse, lo_m=-0.99, hi_m=0.99, cell_m=0.0025, ratio=1.1)
