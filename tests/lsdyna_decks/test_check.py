"""The referential-integrity checker finds each kind of broken deck."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi import WriteError
from parafsi.lsdyna_decks.builders import build_deck

from .conftest import tiny_air_box, tiny_case, tiny_structure


@pytest.fixture
def deck() -> L.Deck:
    # the fill-velocity start (no ramp) keeps *INITIAL_VOLUME_FRACTION_GEOMETRY in the deck
    return build_deck(tiny_case(run__inflow_ramp_s=0.0), tiny_structure(), tiny_air_box())


def replace_first(deck: L.Deck, cls, **changes) -> None:
    for kws in deck.files.values():
        for k, kw in enumerate(kws):
            if isinstance(kw, cls):
                kws[k] = dataclasses.replace(kw, **changes)
                return
    raise AssertionError(f"no {cls.__name__}")


def errors(deck: L.Deck) -> tuple[str, ...]:
    return L.check_deck(deck, deck.render()).errors


def test_built_decks_pass(deck):
    report = L.check_deck(deck, deck.render())
    assert report.ok, report.errors
    # disk, band, tapes, lines, ring tapes, air and the ambient outflow layer; one group
    assert report.counts["part"] == 7 and report.counts["ammg"] == 1
    fm = build_deck(tiny_case("finite_mass"), tiny_structure(payload=True), tiny_air_box())
    assert L.check_deck(fm, fm.render()).ok


def test_missing_references(deck):
    replace_first(deck, L.Part, mid=99)
    replace_first(deck, L.BoundarySpcSet, nsid=42)
    replace_first(deck, L.DatabaseBinaryD3plot, psetid=7)
    e = errors(deck)
    assert any("*PART field 'mid' references undefined material id(s) 99" in s for s in e)
    assert any("'nsid' references undefined node_set id(s) 42" in s for s in e)
    assert any("'psetid' references undefined part_set id(s) 7" in s for s in e)


def test_type_flag_selects_the_namespace(deck):
    # LSTRSTYP 1 makes LSTRSID a part id: part 1 exists, so this stays valid ...
    replace_first(deck, L.ConstrainedLagrangeInSolid, lstrstyp=1)
    assert errors(deck) == ()
    # ... but as a segment set (LSTRSTYP 2) id 1 is the non-reflecting set: still defined;
    # id 5 is not
    replace_first(deck, L.ConstrainedLagrangeInSolid, lstrstyp=2, lstrsid=5)
    assert any("undefined segment_set id(s) 5" in s for s in errors(deck))


def test_duplicate_ids_and_dangling_element_nodes(deck):
    deck.add(L.Node(nid=np.array([1, 10_000]), xyz=np.zeros((2, 3))), file="extra.k")
    deck.add(L.ElementBeam(eid=np.array([100_000]), pid=4, nodes=np.array([[1, 77_777]])),
             file="extra.k")
    e = errors(deck)
    assert any(s.startswith("node ids defined more than once: 1") for s in e)
    assert any("'nodes' references undefined node id(s) 77777" in s for s in e)


def test_element_section_type_and_reference_geometry(deck):
    replace_first(deck, L.Part, secid=6)          # canopy disk pointing at the solid section
    replace_first(deck, L.AirbagReferenceGeometry,
                  nid=deck.find(L.AirbagReferenceGeometry)[0].nid[1:],
                  xyz=deck.find(L.AirbagReferenceGeometry)[0].xyz[1:])
    e = errors(deck)
    assert any("*ELEMENT_SHELL_BETA elements of part 1 need a *SECTION_SHELL but SECID 6 is a "
               "*SECTION_SOLID" in s for s in e)
    assert any("*AIRBAG_REFERENCE_GEOMETRY misses canopy (MAT_FABRIC) node(s) 1" in s
               for s in e)


def test_ammg_numbering(deck):
    replace_first(deck, L.AleMultiMaterialGroup, groups=(L.AmmgEntry(sid=6, idtype=1),
                                                         L.AmmgEntry(sid=6, idtype=1)))
    replace_first(deck, L.InitialVolumeFractionGeometry, bammg=3)
    e = errors(deck)
    assert any("ALE part 6 (ELFORM 11) is in 2 *ALE_MULTI-MATERIAL_GROUP" in s for s in e)
    assert any("'bammg' references undefined ammg id(s) 3" in s for s in e)


def test_line_length_and_include_checks(deck):
    r = deck.render()
    r.files["main.k"].append(b"x" * 81 + b"\n")
    r.files.pop("air.k")
    e = L.check_deck(deck, r).errors
    assert any("main.k line" in s and "81 columns, more than 80" in s for s in e)
    assert any("*INCLUDE 'air.k' is not a file of the deck" in s for s in e)


def test_report_raises_with_every_problem(deck):
    replace_first(deck, L.Part, mid=99)
    with pytest.raises(WriteError, match=r"failed the referential-integrity check \(1 "):
        L.check_deck(deck).raise_if_failed()


def test_zero_in_a_default_meaning_field_is_refused(deck):
    # SF = 0 of *BOUNDARY_PRESCRIBED_MOTION_SET is read as SF = 1.0 (the zero-velocity
    # component would move at 1 x curve): refused
    replace_first(deck, L.BoundaryPrescribedMotionSet, sf=0.0)
    replace_first(deck, L.ControlTimestep, tssfac=0.0)
    e = errors(deck)
    assert any("*BOUNDARY_PRESCRIBED_MOTION_SET field 'sf' is 0" in s and "default 1.0" in s
               for s in e)
    assert any("*CONTROL_TIMESTEP field 'tssfac' is 0" in s and "default 0.9" in s
               for s in e)
    # blank (None) is the default and allowed; a field where 0 is a real zero is allowed
    replace_first(deck, L.BoundaryPrescribedMotionSet, sf=None)
    replace_first(deck, L.ControlTimestep, tssfac=0.67)
    replace_first(deck, L.ConstrainedLagrangeInSolid, start=0.0)
    assert errors(deck) == ()


def test_release_rule_of_the_checker(deck):
    assert L.check_deck(deck, release="R13.1").ok
    e = L.check_deck(deck, release="R9.3").errors
    assert any("*CONTROL_ALE card 4 (OPTIMPP) exists from LS-DYNA R10.1" in s for s in e)
    assert any("OVERLAP" in s and "R12.0" in s for s in e)
