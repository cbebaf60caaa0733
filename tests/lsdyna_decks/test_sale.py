"""S-ALE (air_box.mesh = "structured"): control points reproduce the explicit grid, the
cards read back with PyDyna's classes, both air-mesh choices pass the checker in every unit
system and case kind, and an old release is refused."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi._exceptions import ParameterError
from parafsi.config import CaseConfig
from parafsi.lsdyna_decks import sale as S
from parafsi.lsdyna_decks.builders import AIR_FILE, build_deck
from parafsi.meshing import build_air_box, build_structure_mesh

from .conftest import tiny_air_box, tiny_case, tiny_structure

UNITS = ("kg-m-s", "t-mm-s", "kg-mm-ms")


def test_control_points_reproduce_the_default_explicit_grid():
    cfg = CaseConfig()                           # the seed's box, refined fold zone included
    box = build_air_box(cfg, build_structure_mesh(cfg))
    for coords in box.axes_m:
        n, x = S.control_points(coords)
        assert n[0] == 1 and n[-1] == coords.size and n.size < coords.size
        got = S.grid_from_control_points(n, x)
        extent = float(coords[-1] - coords[0])
        np.testing.assert_allclose(got, coords, rtol=0, atol=1e-12 * extent)


def _control_point_grid(text: str) -> list[np.ndarray]:
    """Node planes from the rendered control-point cards (as LS-DYNA expands them)."""
    out = []
    for block in text.split("*ALE_STRUCTURED_MESH_CONTROL_POINTS")[1:]:
        lines = [ln for ln in block.split("*")[0].splitlines()[1:]
                 if ln.strip() and not ln.startswith("$")]
        rows = np.array([[float(v) for v in ln.split()] for ln in lines[1:]])
        out.append(S.grid_from_control_points(rows[:, 0].astype(int), rows[:, 1]))
    return out


@pytest.mark.parametrize("units", UNITS)
def test_written_control_points_match_the_explicit_node_planes(units):
    cfg = tiny_case(case__unit_system=units, mesh__canopy_element_size_m=0.2,
                    air_box__core_cell_size_m=0.3, air_box__max_cell_size_m=0.6,
                    air_box__fold_cell_size_m=0.05, air_box__fold_zone_half_width_m=0.05,
                    air_box__growth_ratio=1.3)
    s = build_structure_mesh(cfg)
    box = build_air_box(cfg, s)
    explicit = build_deck(cfg, s, box).render()
    structured = build_deck(cfg.with_value("air_box.mesh", "structured"), s, box).render()
    node = next(k for k in build_deck(cfg, s, box).files[AIR_FILE] if isinstance(k, L.Node))
    planes = [np.unique(node.xyz[:, d]) for d in range(3)]
    grids = _control_point_grid(structured.text(AIR_FILE))
    for d in range(3):
        assert grids[d].size == planes[d].size == box.axes_m[d].size
        scale = float(np.abs(planes[d]).max())
        # both are written with 13-14 significant digits: equal to the written resolution
        np.testing.assert_allclose(grids[d], planes[d], rtol=0, atol=2e-12 * scale)
    ratio = structured.size_bytes(AIR_FILE) / explicit.size_bytes(AIR_FILE)
    assert ratio < 0.01


@pytest.mark.parametrize("units", UNITS)
@pytest.mark.parametrize("kind", ["infinite_mass", "finite_mass"])
@pytest.mark.parametrize("mesh", ["explicit", "structured"])
def test_both_air_meshes_pass_the_checker(units, kind, mesh):
    cfg = tiny_case(kind, case__unit_system=units, air_box__mesh=mesh,
                    flow__angle_of_attack_rad=0.0)
    deck = build_deck(cfg, tiny_structure(payload=kind == "finite_mass"), tiny_air_box())
    report = L.check_deck(deck, deck.render())
    assert report.ok, report.errors
    names = {kw.keyword for _, kw in deck.keywords()}
    sale = {"*ALE_STRUCTURED_MESH", "*ALE_STRUCTURED_MESH_CONTROL_POINTS",
            "*ALE_STRUCTURED_MULTI-MATERIAL_GROUP", "*ALE_STRUCTURED_MESH_VOLUME_FILLING",
            "*BOUNDARY_SALE_MESH_FACE"}
    if mesh == "structured":
        assert sale <= names
        assert not names & {"*ELEMENT_SOLID", "*ALE_MULTI-MATERIAL_GROUP",
                            "*ALE_REFERENCE_SYSTEM_GROUP", "*BOUNDARY_NON_REFLECTING"}
        (m,) = deck.find(S.AleStructuredMesh)
        assert (m.nid0 is not None) == (kind == "finite_mass")     # the mesh follows
        (clis,) = deck.find(L.ConstrainedLagrangeInSolid)
        assert clis.alesid == m.dpid and clis.alestyp == 1
    else:
        assert not names & sale


def test_sale_cards_read_back_with_pydyna():
    pydyna = pytest.importorskip("ansys.dyna.core")
    cfg = tiny_case(air_box__mesh="structured", flow__angle_of_attack_rad=0.0,
                    run__inflow_ramp_s=0.0)
    deck = build_deck(cfg, tiny_structure(), tiny_air_box())
    ours = [kw for _, kw in deck.keywords() if type(kw).__module__ == S.__name__]
    text = "*KEYWORD\n" + "".join(kw.to_text() for kw in ours) + "*END\n"
    d = pydyna.Deck()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        d.loads(text)
    theirs = {}
    for pk in d.keywords:
        theirs.setdefault(f"*{pk.keyword}_{pk.subkeyword}", []).append(pk)
    mesh = theirs["*ALE_STRUCTURED_MESH"][0]
    (m,) = deck.find(S.AleStructuredMesh)
    for f in ("mshid", "dpid", "nbid", "ebid", "cpidx", "cpidy", "cpidz"):
        assert getattr(mesh, f) == getattr(m, f), f
    cps = {k.cpid: k for k in deck.find(S.AleStructuredMeshControlPoints)}
    for pk in theirs["*ALE_STRUCTURED_MESH_CONTROL_POINTS"]:
        ours_cp = cps[pk.cpid]
        table = pk.control_points
        np.testing.assert_array_equal(table["n"].to_numpy(), ours_cp.n)
        np.testing.assert_allclose(table["x"].to_numpy(), ours_cp.x, rtol=1e-12)
    grp = theirs["*ALE_STRUCTURED_MULTI-MATERIAL_GROUP"][0]
    (g,) = deck.find(S.AleStructuredMultiMaterialGroup)
    assert grp.ammg_name.strip() == g.ammgnm and grp.mid == g.mid and grp.eosid == g.eosid
    assert grp.pref == pytest.approx(g.pref)
    fill = theirs["*ALE_STRUCTURED_MESH_VOLUME_FILLING"][0]
    (v,) = deck.find(S.AleStructuredMeshVolumeFilling)
    assert fill.mshid == v.mshid and fill.ammgto.strip() == v.ammgto
    assert fill.nsample == v.nsample and fill.vid == v.vid and fill.geom.strip() == "ALL"
    face = theirs["*BOUNDARY_SALE_MESH_FACE"][0]
    (bf,) = deck.find(S.BoundarySaleMeshFace)
    assert face.option.strip() == bf.option and face.mshid == bf.mshid
    # PyDyna names the six face flags "_x", "_x", "_y", ... (it cannot tell them apart):
    # check our columns against its offsets 20, 30, ..., 70 on the written line instead
    line = bf.to_text(comments=False).splitlines()[1]
    got = [line[20 + 10 * k:30 + 10 * k].strip() for k in range(6)]
    assert got == [str(getattr(bf, flag)) if getattr(bf, flag) else ""
                   for flag, _ in S.SALE_FACES]
    assert sorted(f for (flag, f) in S.SALE_FACES if getattr(bf, flag)) == sorted(
        deck.info["boundaries"]["nonreflecting_faces"])
    (vec,) = [pk for pk in d.keywords if type(pk).__name__ == "DefineVector"]
    (dv,) = deck.find(S.DefineVector)
    assert (vec.vid, vec.zt) == (dv.vid, pytest.approx(dv.zt))
    assert dv.zt == pytest.approx(cfg.flow.speed_m_s)


def test_old_release_is_refused_and_the_rule_is_named():
    assert S.structured_ale_supported("R13.0") and S.structured_ale_supported("R14.1")
    assert not S.structured_ale_supported("R12.1")
    cfg = tiny_case(air_box__mesh="structured", solver__release="R12.1",
                    flow__angle_of_attack_rad=0.0)
    with pytest.raises(ParameterError, match=r"need LS-DYNA R13\.0 or newer; "
                                             r"solver\.release is R12\.1"):
        build_deck(cfg, tiny_structure(), tiny_air_box())
    # the explicit air mesh has no such rule
    build_deck(cfg.with_value("air_box.mesh", "explicit"), tiny_structure(), tiny_air_box())


def test_unsupported_combinations_are_refused():
    with pytest.raises(ParameterError, match="inflow = 'ambient'"):
        build_deck(tiny_case(air_box__mesh="structured", solver__inflow="ambient",
                             flow__angle_of_attack_rad=0.0), tiny_structure(), tiny_air_box())
    with pytest.raises(ParameterError, match="inclined free stream"):
        build_deck(tiny_case(air_box__mesh="structured", flow__angle_of_attack_rad=0.2),
                   tiny_structure(), tiny_air_box())


def test_inflow_box_holds_exactly_the_inflow_face_nodes():
    cfg = tiny_case(air_box__mesh="structured", flow__angle_of_attack_rad=0.0)
    box = tiny_air_box()
    deck = build_deck(cfg, tiny_structure(), box)
    (b,) = deck.find(S.DefineBox)
    pts = box.points_m()
    inside = ((pts[:, 0] >= b.xmn) & (pts[:, 0] <= b.xmx) & (pts[:, 1] >= b.ymn)
              & (pts[:, 1] <= b.ymx) & (pts[:, 2] >= b.zmn) & (pts[:, 2] <= b.zmx))
    np.testing.assert_array_equal(np.flatnonzero(inside), np.sort(box.face_nodes("inflow")))
    assert re.search(r"\*SET_NODE_GENERAL", deck.render().text())
