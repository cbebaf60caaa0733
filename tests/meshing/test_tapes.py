"""Reinforcement tapes: radial seam tapes skirt -> vent and the four ring tapes lie exactly on
the seams and circles in both shapes, share the cloth's nodes, and keep their lengths."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parafsi.meshing import build_structure_mesh
from parafsi.meshing.folding import fold_geometry
from parafsi.meshing.gores import build_reference_canopy

from .conftest import small_case

REL = 1e-12


@pytest.fixture(scope="module", params=["paper", "small", "no_vent"])
def built(request, paper_fm):
    cfg = {"paper": paper_fm, "small": small_case(),
           "no_vent": small_case(**{"canopy.vent_diameter_m": 0.0,
                                    "mesh.contact_thickness_m": 1e-4})}[request.param]
    return cfg, build_structure_mesh(cfg)


def _cloth_edges(m):
    edges = set()
    for name in ("disk", "band"):
        for c in m.part(name).cells:
            for a, b in zip(c, np.roll(c, -1), strict=True):
                if a != b:
                    edges.add((min(a, b), max(a, b)))
    return edges


def test_radial_tapes_run_along_every_seam_from_skirt_to_vent(built):
    cfg, m = built
    g = cfg.geometry
    rp = m.radial_tape_paths
    assert rp.shape[0] == g.n_gores
    assert np.all(np.isin(rp[:, 0], m.node_set("skirt")))
    end = m.node_set("vent_edge") if g.vent_diameter_m else m.node_set("disk")[:1]
    assert np.all(np.isin(rp[:, -1], end))
    # the gap span is the old gap tape, reversed
    assert all(np.isin(m.tape_paths[k], rp[k]).all() for k in range(g.n_gores))
    # reference: on the seam half-plane of azimuth 2 g pi / n (to 1e-12 of the disk radius)
    ref = m.reference_points_m[rp]
    phi = 2 * np.arange(g.n_gores) * math.pi / g.n_gores
    across = ref[..., 0] * np.sin(phi)[:, None] - ref[..., 1] * np.cos(phi)[:, None]
    along = ref[..., 0] * np.cos(phi)[:, None] + ref[..., 1] * np.sin(phi)[:, None]
    r_d = g.disk_diameter_m / 2
    assert np.abs(across).max() <= REL * r_d
    assert along.min() >= -REL * r_d
    # and the tape is straight along the meridian: total length = band + gap + disk radius
    length = np.linalg.norm(np.diff(ref, axis=1), axis=2).sum(axis=1)
    want = g.band_height_m + g.gap_height_m + r_d - g.vent_diameter_m / 2
    np.testing.assert_allclose(length, want, rtol=REL)


def test_radial_tapes_lie_on_the_folded_seam_creases(built):
    cfg, m = built
    g = cfg.geometry
    layout = build_reference_canopy(g, element_size_m=cfg.mesh.canopy_element_size_m,
                                    max_arc_angle_rad=cfg.mesh.max_arc_angle_rad)
    fold = fold_geometry(g, folded_radius_m=cfg.mesh.folded_radius_m,
                         contact_thickness_m=cfg.mesh.contact_thickness_m,
                         first_ring_radius_m=float(layout.ring_radius_m[1]),
                         band_divisions=layout.band_divisions)
    rp = m.radial_tape_paths
    pts = m.points_m[rp]
    disk = np.isin(rp, m.node_set("disk"))
    r_d = g.disk_diameter_m / 2
    d = fold.crease_directions()[0::2]                    # seam creases, one per gore
    apex = np.array([0.0, 0.0, m.fold.apex_z_m])
    rel = pts - apex
    off_line = np.linalg.norm(np.cross(rel, d[:, None, :]), axis=2)
    assert np.abs(off_line[disk]).max() <= 10 * REL * r_d
    # band and gap nodes: plan position of the seam vertex of the star
    v = fold.band_vertices_m()[0::2]
    plan = np.linalg.norm(pts[..., :2] - v[:, None, :], axis=2)
    assert np.abs(plan[~disk]).max() <= 10 * REL * r_d


def test_tapes_share_the_cloth_nodes_and_edges(built):
    _, m = built
    cloth = _cloth_edges(m)
    canopy = set(m.node_set("canopy").tolist())
    tp = m.tape_paths
    gap = {(min(a, b), max(a, b)) for a, b in zip(tp[:, :-1].ravel(), tp[:, 1:].ravel(),
                                                  strict=True)}
    n_gap = 0
    for name in ("tapes", "ring_tapes"):
        for a, b in m.part(name).cells:
            key = (min(a, b), max(a, b))
            if key in gap:
                n_gap += 1
                continue                                   # free span across the gap
            assert a in canopy and b in canopy
            assert key in cloth, f"{name} element {key} is not a cloth edge"
    assert n_gap == tp.shape[0] * (tp.shape[1] - 1)


def test_ring_tapes_lie_on_the_four_circles(built):
    cfg, m = built
    g = cfg.geometry
    r_d, r_v = g.disk_diameter_m / 2, g.vent_diameter_m / 2
    ref = m.reference_points_m
    rings = {"disk_edge": r_d, "band_top": r_d, "skirt": r_d}
    if r_v:
        rings["vent_edge"] = r_v
    cells = m.part("ring_tapes").cells
    used = set(cells.ravel().tolist())
    total = 0
    for name, radius in rings.items():
        nodes = m.node_set(name)
        assert set(nodes.tolist()) <= used
        r = np.hypot(ref[nodes, 0], ref[nodes, 1])
        np.testing.assert_allclose(r, radius, rtol=REL)
        assert np.ptp(ref[nodes, 2]) <= REL * r_d         # one plane per ring
        total += nodes.size
    assert cells.shape[0] == total                         # closed rings: n elements each


def test_fold_is_isometric_for_cloth_and_tapes(built):
    _, m = built
    for name in ("disk", "band", "tapes", "ring_tapes"):
        c = m.part(name).cells
        e = np.stack([c, np.roll(c, -1, axis=1)], -1).reshape(-1, 2)
        lf = np.linalg.norm(np.diff(m.points_m[e], axis=1)[:, 0], axis=1)
        lr = np.linalg.norm(np.diff(m.reference_points_m[e], axis=1)[:, 0], axis=1)
        keep = lr > 0
        np.testing.assert_allclose(lf[keep], lr[keep], rtol=1e-12, atol=0,
                                   err_msg=name)
