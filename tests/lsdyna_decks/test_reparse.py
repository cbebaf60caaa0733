"""Every generated deck re-reads with independent readers, with identical values and counts.

* ansys-dyna-core (PyDyna) ``Deck.loads`` for the control, part, section, material, EOS,
  boundary, load and database cards of ``main.k`` (not for the three keywords PyDyna
  mishandles, reference section 8.1: *CONSTRAINED_LAGRANGE_IN_SOLID,
  *INITIAL_VOLUME_FRACTION_GEOMETRY, *AIRBAG_REFERENCE_GEOMETRY);
* dynars and lsdyna-mesh-reader for *NODE, *ELEMENT_* (and dynars for the reference
  geometry) of the include files.

The decks come from the real meshing of a coarse case, in every unit system and both kinds.
"""

from __future__ import annotations

import collections
import warnings

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi.lsdyna_decks._base import walk_fields
from parafsi.lsdyna_decks.builders import AIR_FILE, STRUCTURE_FILE, build_deck
from parafsi.lsdyna_decks.fields import FLOAT_RTOL, Field
from parafsi.meshing import build_air_box, build_structure_mesh

from .conftest import tiny_case

pydyna = pytest.importorskip("ansys.dyna.core")
dynars = pytest.importorskip("dynars")
lsdyna_mesh_reader = pytest.importorskip("lsdyna_mesh_reader")

#: Our keywords PyDyna reads correctly (checked field by field below).
PYDYNA_CHECKED = (
    L.ControlTermination, L.ControlTimestep, L.ControlAle, L.ControlEnergy, L.ControlShell,
    L.Part, L.PartInertia, L.SectionShell, L.SectionBeam, L.SectionSolid, L.SectionSeatbelt,
    L.MatFabric, L.MatCableDiscreteBeam, L.MatNull, L.MatRigid, L.MatSeatbelt,
    L.EosLinearPolynomial, L.BoundarySpcSet, L.BoundaryPrescribedMotionSet,
    L.BoundaryNonReflecting, L.LoadBodyZ, L.LoadBodyParts, L.InitialVelocityGeneration,
    L.ConstrainedExtraNodesSet, L.DatabaseBinaryD3plot, L.DatabaseGlstat, L.DatabaseMatsum,
    L.DatabaseNodout, L.DatabaseSpcforc, L.DatabaseRbdout, L.DatabaseSecforc,
    L.DatabaseElout, L.DatabaseSbtout, L.Hourglass, L.ControlBulkViscosity,
    L.BoundaryAmbientEos, L.DatabaseBinaryD3part, L.DatabaseBinaryD3dump, L.LoadBodyX,
    L.DatabaseCrossSectionSet, L.DampingPartStiffness,
)
#: Where PyDyna's attribute names differ (it calls PRCA "prab", a heading "title").
PYDYNA_NAMES = {("*MAT_FABRIC", "prca"): "prab", ("*PART_INERTIA", "heading"): "title"}


def coarse_case(kind: str, **values):
    return tiny_case(kind, mesh__canopy_element_size_m=0.2, air_box__core_cell_size_m=0.4,
                     air_box__max_cell_size_m=0.8, air_box__fold_cell_size_m=0.0,
                     flow__angle_of_attack_rad=0.15, **values)


@pytest.fixture(scope="module")
def meshes():
    cfg = coarse_case("finite_mass")
    structure = build_structure_mesh(cfg, payload=True)
    return structure, build_air_box(cfg, structure)


def py_title(kw) -> str:
    sub = "" if kw.subkeyword == kw.keyword else "_" + kw.subkeyword
    return f"*{kw.keyword}{sub}"


def pydyna_keywords(text: str) -> list:
    deck = pydyna.Deck()
    with warnings.catch_warnings():
        # PyDyna warns about the CLIS cards it misreads (reference section 8.1)
        warnings.simplefilter("ignore")
        deck.loads(text)
    return list(deck.keywords)


def _pydyna_value(pk, ours, name):
    if isinstance(ours, (L.Part,)) and not isinstance(ours, L.PartInertia):
        return pk.parts.iloc[0][name]
    return getattr(pk, PYDYNA_NAMES.get((ours.keyword, name), name))


def assert_same(ours, pk) -> None:
    for _, f, value in walk_fields(ours):
        if value is None or not isinstance(f, Field):
            continue
        got = _pydyna_value(pk, ours, f.name)
        where = f"{ours.keyword_line} {f.name}"
        if f.kind is str:
            assert str(got).strip() == value, where
        elif f.kind is int:
            assert int(got) == int(value), where
        else:
            # a float shortened to fit its field keeps FLOAT_RTOL (6 significant digits)
            assert float(got) == pytest.approx(float(value), rel=FLOAT_RTOL, abs=0.0), where


@pytest.mark.parametrize(("units", "kind", "lines", "long_format"), [
    (u, k, ln, False) for u in ("kg-m-s", "t-mm-s", "kg-mm-ms")
    for k, ln in (("infinite_mass", "cable"), ("finite_mass", "cable"),
                  ("finite_mass", "seatbelt"))
] + [("kg-m-s", "infinite_mass", "cable", True), ("kg-m-s", "finite_mass", "cable", True)])
def test_main_cards_reparse_with_pydyna(meshes, units, kind, lines, long_format):
    cfg = coarse_case(kind, case__unit_system=units, lines__model=lines,
                      payload__riser_length_m=0.3 if lines == "seatbelt" else 0.0)
    structure = build_structure_mesh(cfg, payload=True) if lines == "seatbelt" else meshes[0]
    deck = build_deck(cfg, structure, build_air_box(cfg, structure)
                      if lines == "seatbelt" else meshes[1])
    rendered = deck.render(long_format=long_format)
    ours = [kw for kw in deck.files["main.k"] if type(kw) in PYDYNA_CHECKED]
    theirs = [pk for pk in pydyna_keywords(rendered.text())
              if py_title(pk) in {kw.keyword_line for kw in ours}]
    assert collections.Counter(kw.keyword_line for kw in ours) == \
        collections.Counter(py_title(pk) for pk in theirs)
    by_title = collections.defaultdict(list)
    for pk in theirs:
        by_title[py_title(pk)].append(pk)
    for kw in ours:
        assert_same(kw, by_title[kw.keyword_line].pop(0))


def _written_decimals_tol(coords: np.ndarray, width: int = 16) -> float:
    """Resolution of the fixed-point column: 14 digits in 16 columns (sign and one blank
    taken), so half a unit of the last decimal for the column's largest magnitude."""
    amax = float(np.abs(coords).max())
    k = 1 if amax < 1 else int(np.floor(np.log10(amax))) + 1
    return 0.5 * 10.0 ** -(width - 3 - k) * (1 + 1e-9) + 4e-16 * amax


@pytest.mark.parametrize("units", ["kg-m-s", "t-mm-s"])
def test_mesh_files_reparse_with_dynars_and_lsdyna_mesh_reader(meshes, tmp_path, units):
    structure, box = meshes
    cfg = coarse_case("finite_mass", case__unit_system=units)
    deck = build_deck(cfg, structure, box)
    deck.write(tmp_path)
    scale = L.UNIT_SYSTEMS[units].scale("length")
    nodes = {name: next(kw for kw in deck.files[name] if isinstance(kw, L.Node))
             for name in (STRUCTURE_FILE, AIR_FILE)}
    solids = next(kw for kw in deck.files[AIR_FILE] if isinstance(kw, L.ElementSolid))
    shells = [kw for kw in deck.files[STRUCTURE_FILE] if isinstance(kw, L.ElementShell)]
    beams = [kw for kw in deck.files[STRUCTURE_FILE] if isinstance(kw, L.ElementBeam)]
    ref = next(kw for kw in deck.files[STRUCTURE_FILE]
               if isinstance(kw, L.AirbagReferenceGeometry))
    # coordinates in deck units are the SI mesh divided by the length unit
    assert np.allclose(nodes[AIR_FILE].xyz * scale, box.points_m(), rtol=0, atol=1e-12)

    for name, node in nodes.items():
        path = tmp_path / name
        d = dynars.parse_deck(str(path))
        t = d.table("NODE")
        assert np.array_equal(t["nid"], node.nid)
        xyz = np.column_stack([t["x"], t["y"], t["z"]])
        assert np.allclose(xyz, node.xyz, rtol=0, atol=_written_decimals_tol(node.xyz))
        m = lsdyna_mesh_reader.Deck(str(path))
        assert sum(s.nid.size for s in m.node_sections) == node.nid.size
        assert np.array_equal(np.concatenate([s.nid for s in m.node_sections]), node.nid)
        got = np.concatenate([np.asarray(s.coordinates) for s in m.node_sections])
        assert np.allclose(got, node.xyz, rtol=0, atol=_written_decimals_tol(node.xyz))

    air = dynars.parse_deck(str(tmp_path / AIR_FILE)).table("ELEMENT_SOLID")
    assert air["EID"].size == solids.eid.size == box.n_cells
    assert np.array_equal(air["EID"], solids.eid) and np.all(air["PID"] == solids.pid)
    conn = np.column_stack([air[f"N{k}"] for k in range(1, 9)])
    assert np.array_equal(conn, solids.nodes)
    m = lsdyna_mesh_reader.Deck(str(tmp_path / AIR_FILE))
    (sec,) = m.element_solid_sections
    assert np.array_equal(sec.eid, solids.eid)
    assert np.array_equal(np.asarray(sec.node_ids).reshape(-1, 8), solids.nodes)

    st = dynars.parse_deck(str(tmp_path / STRUCTURE_FILE))
    sh = st.table("ELEMENT_SHELL")
    assert np.array_equal(sh["EID"], np.concatenate([k.eid for k in shells]))
    assert np.array_equal(np.column_stack([sh[f"N{k}"] for k in range(1, 5)]),
                          np.concatenate([k.nodes for k in shells]))
    bm = st.table("ELEMENT_BEAM")
    assert np.array_equal(bm["EID"], np.concatenate([k.eid for k in beams]))
    assert np.array_equal(np.column_stack([bm["N1"], bm["N2"]]),
                          np.concatenate([k.nodes for k in beams]))
    rg = st.table("AIRBAG_REFERENCE_GEOMETRY")
    assert np.array_equal(rg["NID"], ref.nid)
    assert np.allclose(np.column_stack([rg["X"], rg["Y"], rg["Z"]]) * scale,
                       structure.reference_points_m[structure.node_set("canopy")],
                       rtol=0, atol=_written_decimals_tol(ref.xyz) * scale)
    ms = lsdyna_mesh_reader.Deck(str(tmp_path / STRUCTURE_FILE))
    # lsdyna-mesh-reader knows no *ELEMENT_SHELL_BETA: it reads each of its two-line rows
    # as two shells (the THIC/BETA line as eid 0), so its odd rows are ours
    betas = [k for k in deck.files[STRUCTURE_FILE] if isinstance(k, L.ElementShellBeta)]
    assert betas and not any(isinstance(k, L.ElementShell) and k.pid in (1, 2)
                             for k in shells)
    got_eids = np.concatenate([s.eid for s in ms.element_shell_sections])
    want = np.concatenate([np.column_stack([k.eid, np.zeros_like(k.eid)]).ravel()
                           for k in betas] + [k.eid for k in shells])
    assert np.array_equal(got_eids, want)
