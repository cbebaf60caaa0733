"""Cases and meshes shared by the meshing tests (built once per session: they are pure)."""

from __future__ import annotations

import pytest

from parafsi.config import CaseConfig
from parafsi.meshing import build_air_box, build_structure_mesh


def small_case(**values) -> CaseConfig:
    """A coarse 6-gore DGB with explicit dimensions and a coarse air box (fast meshes)."""
    cfg = CaseConfig.from_dict({
        "case": {"name": "small", "kind": "finite_mass"},
        "canopy": {"proportions": "explicit", "disk_diameter_m": 1.0, "gap_height_m": 0.06,
                   "band_height_m": 0.16, "vent_diameter_m": 0.1, "n_gores": 6},
        "lines": {"count": 6, "length_m": 1.2, "elements_per_line": 4},
        "payload": {"radius_m": 0.1, "height_m": 0.3, "riser_length_m": 0.2},
        "mesh": {"canopy_element_size_m": 0.06, "folded_radius_m": 0.35,
                 "payload_element_size_m": 0.05, "tape_elements": 2},
        "air_box": {"core_cell_size_m": 0.08, "max_cell_size_m": 0.3, "growth_ratio": 1.2,
                    "upstream_d0": 0.5, "downstream_d0": 1.0, "lateral_d0": 0.5,
                    "fold_cell_size_m": 0.0},
    })
    for k, v in values.items():
        cfg = cfg.with_value(k, v)
    return cfg


@pytest.fixture(scope="session")
def paper_fm() -> CaseConfig:
    """The seed's parachute, finite mass (payload meshed)."""
    return CaseConfig().with_value("case.kind", "finite_mass")


@pytest.fixture(scope="session")
def paper_structure(paper_fm):
    return build_structure_mesh(paper_fm)


@pytest.fixture(scope="session")
def small_cfg() -> CaseConfig:
    return small_case()


@pytest.fixture(scope="session")
def small_structure(small_cfg):
    return build_structure_mesh(small_cfg)


@pytest.fixture(scope="session")
def small_box(small_cfg, small_structure):
    return build_air_box(small_cfg, small_structure)
