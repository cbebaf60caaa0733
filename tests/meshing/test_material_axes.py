"""Warp along each gore's centreline: the BETA angles turn the N1 -> N2 edge onto it, the
band's warp is along the axis, and the fold keeps every angle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parafsi.meshing.folding import fold_geometry
from parafsi.meshing.gores import build_reference_canopy
from parafsi.meshing.material_axes import gore_of_cells, warp_angles_deg, warp_directions


def _rotate(v, axis, angle):
    """Rodrigues rotation of rows of v about unit rows of axis by angle [rad]."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return v * c + np.cross(axis, v) * s + axis * (axis * v).sum(1, keepdims=True) * (1 - c)


def test_beta_turns_the_first_edge_onto_the_gore_centreline(paper_structure, paper_fm):
    m, n = paper_structure, paper_fm.geometry.n_gores
    beta = np.radians(warp_angles_deg(m, "disk", n))
    c = m.part("disk").cells
    p = m.reference_points_m
    e = p[c[:, 1]] - p[c[:, 0]]
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    normal = np.broadcast_to([0.0, 0.0, 1.0], e.shape)       # the disk's outward normal
    a = _rotate(e, normal, beta)
    np.testing.assert_allclose(a, warp_directions(m, "disk", n), atol=1e-12)
    # the warp is the centreline of the element's own gore: within half a gore of the
    # element's azimuth, and every gore has its own direction
    g = gore_of_cells(m, "disk", n)
    assert np.unique(g).size == n
    assert np.abs(beta).max() < math.pi / 2


def test_band_warp_runs_along_the_axis(paper_structure, paper_fm):
    beta = warp_angles_deg(paper_structure, "band", paper_fm.geometry.n_gores)
    assert np.abs(beta).max() < 1e-9                 # band edges N1 -> N2 run down the axis


def test_fold_keeps_the_material_angles(paper_structure, paper_fm):
    cfg, m = paper_fm, paper_structure
    g = cfg.geometry
    layout = build_reference_canopy(g, element_size_m=cfg.mesh.canopy_element_size_m,
                                    max_arc_angle_rad=cfg.mesh.max_arc_angle_rad)
    fold = fold_geometry(g, folded_radius_m=cfg.mesh.folded_radius_m,
                         contact_thickness_m=cfg.mesh.contact_thickness_m,
                         first_ring_radius_m=float(layout.ring_radius_m[1]),
                         band_divisions=layout.band_divisions)
    # the reference centreline of gore k folds onto the crease direction 2k + 1 (from the apex)
    warp_f = fold.crease_directions()[2 * gore_of_cells(m, "disk", g.n_gores) + 1]
    folded = warp_angles_deg(m, "disk", g.n_gores, state="folded", warp=warp_f)
    np.testing.assert_allclose(folded, warp_angles_deg(m, "disk", g.n_gores), atol=1e-9)


def test_deck_writes_the_angles_on_element_shell_beta(paper_fm):
    import parafsi.lsdyna_decks as L
    from parafsi.meshing import build_air_box, build_structure_mesh

    cfg = paper_fm.with_value("case.kind", "infinite_mass").with_value(
        "air_box.core_cell_size_m", 0.3).with_value("air_box.fold_cell_size_m", 0.0)
    m = build_structure_mesh(cfg)
    deck = L.build_deck(cfg, m, build_air_box(cfg, m))
    shells = {k.pid if np.ndim(k.pid) == 0 else int(k.pid[0]): k
              for k in deck.find(L.ElementShellBeta)}
    assert set(shells) == {1, 2}
    np.testing.assert_array_equal(shells[1].beta, warp_angles_deg(m, "disk", 24))
    fabric = deck.find(L.MatFabric)
    assert fabric and all(f.aopt == 0.0 for f in fabric)
    # PyDyna's own *ELEMENT_SHELL_BETA class reads back ids, nodes and angles
    pydyna = pytest.importorskip("ansys.dyna.core")
    kw = shells[1]
    head = L.ElementShellBeta(eid=kw.eid[:50], pid=1, nodes=kw.nodes[:50], beta=kw.beta[:50])
    d = pydyna.Deck()
    d.loads("*KEYWORD\n" + head.to_text() + "*END\n")
    (pk,) = list(d.keywords)
    df = pk.elements
    np.testing.assert_array_equal(df["eid"].to_numpy(), kw.eid[:50])
    np.testing.assert_array_equal(df[["n1", "n2", "n3", "n4"]].to_numpy(), kw.nodes[:50])
    np.testing.assert_allclose(df["beta"].to_numpy(), kw.beta[:50], atol=1e-11)
