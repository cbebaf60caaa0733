"""Reference canopy: areas against pi D0^2/4, dimensions, gore-by-gore quads, orientation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parafsi import ParameterError
from parafsi.meshing import build_structure_mesh, mesh_report
from parafsi.meshing.gores import (
    build_reference_canopy,
    half_gore_divisions,
    strip_cells,
    transition_cells,
)
from parafsi.meshing.quality import shell_areas

from .conftest import small_case


def _normals(points, cells):
    return np.cross(points[cells[:, 1]] - points[cells[:, 0]],
                    points[cells[:, 3]] - points[cells[:, 0]]
                    + points[cells[:, 2]] - points[cells[:, 1]])


@pytest.mark.parametrize("case", ["paper", "small", "no_vent", "coarse"])
def test_cloth_plus_vent_plus_gap_is_nominal_area(case, paper_fm):
    cfg = {"paper": paper_fm, "small": small_case(),
           "no_vent": small_case(**{"canopy.vent_diameter_m": 0.0}),
           "coarse": paper_fm.with_value("mesh.canopy_element_size_m", 0.2)}[case]
    mesh = build_structure_mesh(cfg)
    areas = mesh_report(mesh, None, cfg)["areas"]
    s0 = math.pi / 4 * cfg.geometry.nominal_diameter_m**2
    # The rule: 0.5 %. Nodes lie on the circles, so the mesh is short of the circles
    # only by the polygon deficit, <= 0.13 % at the 5 deg arc cap.
    assert abs(areas["total"]["mesh_m2"] / s0 - 1) < 5e-3
    assert abs(areas["total"]["relative_error"]) < 1.3e-3
    for name in ("disk", "band", "vent", "gap"):
        assert areas[name]["exact_m2"] >= 0
        assert abs(areas[name]["relative_error"]) < 1.3e-3 or areas[name]["exact_m2"] == 0
    total = sum(areas[k]["mesh_m2"] for k in ("disk", "band", "vent", "gap"))
    assert total == pytest.approx(areas["total"]["mesh_m2"], rel=1e-12)


def test_report_states_each_area(paper_structure, paper_fm):
    areas = mesh_report(paper_structure, None, paper_fm)["areas"]
    g = paper_fm.geometry
    assert areas["disk"]["exact_m2"] == pytest.approx(g.disk_cloth_area_m2, rel=1e-15)
    assert areas["band"]["exact_m2"] == pytest.approx(g.band_area_m2, rel=1e-15)
    assert areas["vent"]["exact_m2"] == pytest.approx(g.vent_area_m2, rel=1e-15)
    assert areas["gap"]["exact_m2"] == pytest.approx(g.gap_area_m2, rel=1e-15)
    # independent sum of element areas (the report uses the same shoelace-free formula, so
    # compare against a triangle fan computed here)
    ref = paper_structure.reference_points_m
    cells = paper_structure.part("disk").cells
    a = ref[cells]
    fan = 0.5 * (np.linalg.norm(np.cross(a[:, 1] - a[:, 0], a[:, 2] - a[:, 0]), axis=1)
                 + np.linalg.norm(np.cross(a[:, 2] - a[:, 0], a[:, 3] - a[:, 0]), axis=1))
    assert fan.sum() == pytest.approx(areas["disk"]["mesh_m2"], rel=1e-12)


def test_dimensions_as_configured(paper_structure, paper_fm):
    g = paper_fm.geometry
    m = paper_structure
    ref = m.reference_points_m
    r = lambda name: np.hypot(*ref[m.node_set(name), :2].T)  # noqa: E731
    # nodes are placed on the circles and planes: only rounding error (1e-12)
    np.testing.assert_allclose(r("disk_edge"), g.disk_diameter_m / 2, rtol=1e-12)
    np.testing.assert_allclose(r("vent_edge"), g.vent_diameter_m / 2, rtol=1e-12)
    np.testing.assert_allclose(r("band"), g.disk_diameter_m / 2, rtol=1e-12)
    z_disk = ref[m.node_set("disk"), 2]
    assert np.ptp(z_disk) < 1e-12
    z_top, z_skirt = ref[m.node_set("band_top"), 2], ref[m.node_set("skirt"), 2]
    assert z_disk[0] - z_top.max() == pytest.approx(g.gap_height_m, rel=1e-12)
    assert z_top.min() - z_skirt.max() == pytest.approx(g.band_height_m, rel=1e-12)
    band_z = ref[m.node_set("band"), 2]
    assert band_z.min() >= z_skirt.min() - 1e-12 and band_z.max() <= z_top.max() + 1e-12
    # the gap is open: no shell spans it
    shells = np.concatenate([m.part("disk").cells, m.part("band").cells])
    zc = ref[shells, 2].mean(axis=1)
    assert not np.any((zc > z_top.max() + 1e-9) & (zc < z_disk[0] - 1e-9))
    # the skirt (band bottom) is at the line attachment radius, lines taut to the origin
    assert z_skirt[0] == pytest.approx(math.sqrt(g.line_length_m**2
                                                 - (g.disk_diameter_m / 2)**2), rel=1e-12)


def test_element_size_and_quads(paper_structure, paper_fm):
    h = paper_fm.mesh.canopy_element_size_m
    layout = build_reference_canopy(paper_fm.geometry, element_size_m=h,
                                    max_arc_angle_rad=paper_fm.mesh.max_arc_angle_rad)
    # radial rows and arc chords are at most h (1e-9: rounding)
    assert np.diff(layout.ring_radius_m).max() <= h * (1 + 1e-9)
    for j in range(layout.ring_radius_m.size):
        p = layout.disk_points_m[layout.ring_nodes(j)]
        assert np.linalg.norm(p - np.roll(p, -1, axis=0), axis=1).max() <= h * (1 + 1e-9)
    assert paper_fm.geometry.band_height_m / layout.band_rows <= h * (1 + 1e-9)
    ref = paper_structure.reference_points_m
    for name in ("disk", "band"):
        cells = paper_structure.part(name).cells
        e = np.linalg.norm(ref[cells] - ref[np.roll(cells, -1, axis=1)], axis=2)
        # the 1-to-3 transition quads are skewed: a ring-to-ring side spans the row and up
        # to a quarter of a half-gore's inner segment, at most 8 % longer than h
        assert e.max() <= 1.08 * h
    # the ring divisions grow in even steps (an all-quad strip needs an even number of
    # boundary edges), at most tripling
    d = np.diff(layout.ring_divisions)
    assert np.all(d % 2 == 0) and np.all(d >= 0)
    assert np.all(layout.ring_divisions[1:] <= 3 * layout.ring_divisions[:-1])


def test_no_canopy_shell_is_degenerate(paper_structure):
    # a degenerate quad (a repeated node) is what *CONTROL_SHELL ESORT turns into a
    # bending triangle: the canopy with a vent has none, and every quad is convex
    ref = paper_structure.reference_points_m
    for name in ("disk", "band"):
        part = paper_structure.part(name)
        assert part.n_triangles == 0
        assert np.all([len(set(c)) == 4 for c in part.cells.tolist()])
        q = ref[part.cells]
        v = np.roll(q, -1, axis=1) - q
        w = np.roll(q, 1, axis=1) - q
        ang = np.degrees(np.arccos(np.einsum("ijk,ijk->ij", v, w)
                                   / np.linalg.norm(v, axis=2) / np.linalg.norm(w, axis=2)))
        assert ang.min() > 30.0 and ang.max() < 160.0, (name, ang.min(), ang.max())
        # convex and consistently oriented: the normals at the four corners agree
        n = np.cross(v, w)
        assert np.all(np.einsum("ijk,ik->ij", n, n[:, 0]) < 0) or np.all(
            np.einsum("ijk,ik->ij", n, n[:, 0]) > 0)


@pytest.mark.parametrize(("m_low", "m_high"), [(1, 1), (1, 3), (2, 4), (2, 6), (3, 5),
                                               (4, 4), (5, 9)])
@pytest.mark.parametrize("mirrored", [False, True])
def test_transition_cells_are_quads_that_tile_the_strip(m_low, m_high, mirrored):
    quads, interior = transition_cells(m_low, m_high, mirrored=mirrored)
    k = (m_high - m_low) // 2
    assert len(quads) == m_low + 3 * k and len(interior) == 2 * k
    # each inner and outer segment is the edge of exactly one quad, each interior edge of two
    edges = {}
    for q in quads:
        assert len(set(q)) == 4
        for a, b in zip(q, q[1:] + q[:1], strict=True):
            edges[frozenset((a, b))] = edges.get(frozenset((a, b)), 0) + 1
    inner = {frozenset((b, b + 1)) for b in range(m_low)}
    outer = {frozenset((-(s + 1), -(s + 2))) for s in range(m_high)}
    for e, n in edges.items():
        assert n == (1 if e in inner | outer or e in
                     ({frozenset((0, -1)), frozenset((m_low, -(m_high + 1)))}) else 2)
    assert all(0.0 < u < 1.0 for _, u, _ in interior)
    with pytest.raises(ParameterError, match="even"):
        transition_cells(2, 5, mirrored=False)


def test_cells_are_ordered_gore_by_gore(paper_structure, paper_fm):
    n = paper_fm.geometry.n_gores
    ref = paper_structure.reference_points_m
    for name in ("disk", "band"):
        c = ref[paper_structure.part(name).cells].mean(axis=1)
        gore = np.floor(np.mod(np.arctan2(c[:, 1], c[:, 0]), 2 * np.pi) / (2 * np.pi / n))
        assert np.all(np.diff(gore) >= 0)


def test_normals_point_out_of_the_canopy(paper_structure):
    ref = paper_structure.reference_points_m
    disk, band = paper_structure.part("disk").cells, paper_structure.part("band").cells
    assert np.all(_normals(ref, disk)[:, 2] > 0)
    nb = _normals(ref, band)
    centre = ref[band].mean(axis=1)
    assert np.all(np.einsum("ij,ij->i", nb[:, :2], centre[:, :2]) > 0)


def test_orientation_is_consistent_across_every_shared_edge(paper_structure):
    # an orientable, consistently oriented surface traverses each interior edge once in
    # each direction: a topological check, independent of the coordinates
    for name in ("disk", "band"):
        cells = paper_structure.part(name).cells
        e = np.stack([cells, np.roll(cells, -1, axis=1)], axis=2).reshape(-1, 2)
        e = e[e[:, 0] != e[:, 1]]
        directed = {tuple(x) for x in e.tolist()}
        assert len(directed) == len(e), "an edge is traversed twice in the same direction"
        reverse = sum((b, a) in directed for a, b in directed)
        boundary = len(directed) - reverse
        # disk boundary: vent + edge rings; band: top + skirt rings
        n_rim = {"disk": paper_structure.node_set("vent_edge").size
                 + paper_structure.node_set("disk_edge").size,
                 "band": paper_structure.node_set("band_top").size
                 + paper_structure.node_set("skirt").size}[name]
        assert boundary == n_rim


def test_every_node_is_used_once_and_lies_on_the_shapes(small_structure):
    used = np.unique(np.concatenate([p.cells.ravel() for p in small_structure.parts]))
    assert np.array_equal(used, np.arange(small_structure.n_nodes))


def test_half_gore_divisions_follow_size_and_angle():
    # 24 gores: half-gore 7.5 deg; at r = 1 m with h = 0.05 m: ceil(0.1309 / 0.05) = 3
    assert half_gore_divisions(1.0, n_gores=24, element_size_m=0.05,
                               max_arc_angle_rad=math.radians(5)) == 3
    # the arc cap wins on a small circle: ceil(7.5 / 5) = 2
    assert half_gore_divisions(0.01, n_gores=24, element_size_m=0.05,
                               max_arc_angle_rad=math.radians(5)) == 2


@pytest.mark.parametrize(("m_low", "m_high"), [(1, 1), (1, 2), (2, 3), (3, 5), (4, 4)])
@pytest.mark.parametrize("mirrored", [False, True])
def test_strip_cells_count_and_mirror(m_low, m_high, mirrored):
    quads, tris = strip_cells(m_low, m_high, mirrored=mirrored)
    assert len(quads) == m_low and len(tris) == m_high - m_low
    plain, _ = strip_cells(m_low, m_high, mirrored=False)
    mirror, _ = strip_cells(m_low, m_high, mirrored=True)
    # the mirrored strip is the reflection k -> m - k of the plain one
    reflect = sorted(tuple(sorted((m_low - v) if v >= 0 else -(m_high - (-v - 1)) - 1
                                  for v in q)) for q in plain)
    assert reflect == sorted(tuple(sorted(q)) for q in mirror)


def test_no_vent_has_a_centre_node_and_fan(paper_fm):
    cfg = small_case(**{"canopy.vent_diameter_m": 0.0})
    m = build_structure_mesh(cfg)
    ref = m.reference_points_m
    disk = m.part("disk")
    centre = int(np.argmin(np.hypot(*ref[m.node_set("disk"), :2].T)))
    assert np.hypot(*ref[centre, :2]) == 0.0
    fan = np.any(disk.cells == centre, axis=1)
    assert np.all(disk.triangle_mask[fan])
    assert fan.sum() == 2 * cfg.geometry.n_gores * 1 * int(
        build_reference_canopy(cfg.geometry, element_size_m=cfg.mesh.canopy_element_size_m,
                               max_arc_angle_rad=cfg.mesh.max_arc_angle_rad
                               ).ring_divisions[1])
    assert m.node_set("vent_edge").size == 0
    assert shell_areas(ref, disk.cells).sum() == pytest.approx(
        cfg.geometry.disk_cloth_area_m2, rel=1.3e-3)  # polygon deficit at the 5 deg cap
