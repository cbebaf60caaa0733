"""The mesh data API: validation, read-only arrays, lookups by name, triangle blocks."""

from __future__ import annotations

import numpy as np
import pytest

from parafsi import ParameterError
from parafsi.meshing import PART_IDS, AirBoxMesh, MeshPart


def test_mesh_part_validates_type_and_shape():
    with pytest.raises(ParameterError, match=r"'cell_type' must be one of: quad, triangle, "
                                             r"line, hexahedron. Got 'tet'"):
        MeshPart(name="disk", cell_type="tet", cells=[[0, 1, 2, 3]])
    with pytest.raises(ParameterError, match=r"must have shape \(n, 4\). Got shape \(1, 3\)"):
        MeshPart(name="disk", cell_type="quad", cells=[[0, 1, 2]])


def test_mesh_part_splits_degenerate_quads():
    p = MeshPart(name="disk", cell_type="quad", cells=[[0, 1, 2, 3], [3, 2, 4, 4]])
    assert p.n_triangles == 1 and p.part_id == PART_IDS["disk"]
    blocks = dict(p.cell_blocks())
    assert blocks["quad"].tolist() == [[0, 1, 2, 3]]
    assert blocks["triangle"].tolist() == [[3, 2, 4]]
    with pytest.raises(ValueError, match="read-only"):
        p.cells[0, 0] = 7


def test_structure_lookups_name_what_exists(small_structure):
    with pytest.raises(ParameterError, match=r"no part 'canopy'. Parts: disk, band, tapes, "
                                             r"lines, ring_tapes, payload"):
        small_structure.part("canopy")
    with pytest.raises(ParameterError, match=r"no node set 'apex'. Node sets: confluence"):
        small_structure.node_set("apex")
    with pytest.raises(ParameterError, match=r"'state' must be one of: folded, reference"):
        small_structure.coordinates("inflated")
    assert small_structure.node_set("confluence").size == 1
    assert small_structure.points_m.flags.writeable is False
    assert small_structure.reference_points_m.flags.writeable is False


def test_structure_node_sets_are_consistent(small_structure, small_cfg):
    m = small_structure
    canopy = set(m.node_set("canopy").tolist())
    assert canopy == set(m.node_set("disk").tolist()) | set(m.node_set("band").tolist())
    for name in ("vent_edge", "disk_edge"):
        assert set(m.node_set(name).tolist()) <= set(m.node_set("disk").tolist())
    for name in ("band_top", "skirt", "skirt_attachments"):
        assert set(m.node_set(name).tolist()) <= set(m.node_set("band").tolist())
    assert m.node_set("skirt_attachments").size == small_cfg.lines.count
    assert set(m.node_set("lines").tolist()) == set(m.part("lines").cells.ravel().tolist())
    assert set(m.node_set("tapes").tolist()) == set(m.part("tapes").cells.ravel().tolist())
    assert set(m.node_set("payload").tolist()) == set(m.part("payload").cells.ravel().tolist())
    assert m.node_set("payload_top_centre")[0] in m.node_set("payload")


def test_air_box_validates_its_axes():
    with pytest.raises(ParameterError, match=r"'z_m' must be >= 2 finite, strictly increasing"):
        AirBoxMesh(x_m=[0, 1], y_m=[0, 1], z_m=[0, 0], core_lo_m=(0, 0, 0), core_hi_m=(1, 1, 1))
    with pytest.raises(ParameterError, match=r"core_lo_m .* must lie below core_hi_m"):
        AirBoxMesh(x_m=[0, 1], y_m=[0, 1], z_m=[0, 1], core_lo_m=(0, 0, 1), core_hi_m=(1, 1, 1))
    box = AirBoxMesh(x_m=[0, 1], y_m=[0, 1], z_m=[0, 1], core_lo_m=(0, 0, 0),
                     core_hi_m=(1, 1, 1))
    with pytest.raises(ParameterError, match=r"unknown face 'top'. Choose one of: inflow, "
                                             r"outflow, side_xmin"):
        box.face_segments("top")
    assert box.node_index(1, 1, 1) == 7
    assert np.array_equal(box.points_m()[7], [1.0, 1.0, 1.0])
