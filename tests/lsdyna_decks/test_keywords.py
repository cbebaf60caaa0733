"""Keyword definitions: schema meta-test and the conditional cards."""

from __future__ import annotations

import dataclasses
import sys

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi import ParameterError
from parafsi.lsdyna_decks._base import Keyword, Record, data_field_names, schema_names


def _all_records() -> list[type[Record]]:
    seen, todo = set(), [Record]
    while todo:
        cls = todo.pop()
        for sub in cls.__subclasses__():
            if sub not in seen:
                seen.add(sub)
                todo.append(sub)
    # dataclass(slots=True) replaces each class; keep the one its module exports, and only
    # concrete keywords (abstract bases start with "_")
    live = [c for c in seen if getattr(sys.modules[c.__module__], c.__name__, None) is c
            and not c.__name__.startswith("_") and c is not Keyword]
    return sorted(live, key=lambda c: c.__name__)


RECORDS = _all_records()


def test_every_public_keyword_is_covered():
    names = {c.__name__ for c in RECORDS}
    assert len(names) >= 55
    for name in ("MatFabric", "ConstrainedLagrangeInSolid", "InitialVolumeFractionGeometry",
                 "Node", "ElementSolid", "AirbagReferenceGeometry", "DefineCurve"):
        assert name in names


@pytest.mark.parametrize("cls", RECORDS, ids=lambda c: c.__name__)
def test_schema_names_are_the_dataclass_fields(cls):
    """Every value the schema writes is a dataclass field and every field is written."""
    assert schema_names(cls) == data_field_names(cls)
    assert dataclasses.is_dataclass(cls)
    assert cls.__dataclass_params__.frozen
    if issubclass(cls, Keyword):
        assert cls.keyword.startswith("*") and cls.keyword.upper() == cls.keyword


def lines(kw: Keyword, **kw_args) -> list[str]:
    return kw.to_text(comments=False, **kw_args).splitlines()


FABRIC = dict(mid=1, ro=533.0, ea=4.3e8, eb=4.3e8, prba=0.14, prca=0.14, gab=1.5e7)


@pytest.mark.parametrize(("form", "fvopt", "cards"), [
    (0, 0, [1, 2, 3, 5, 6]),          # LS-PrePost writes exactly these for FORM 0, FVOPT >= 0
    (1, 2, [1, 2, 3, 5, 6]),          # PyDyna issue #1152: no card 7 for FORM 1
    (0, -1, [1, 2, 3, 4, 5, 6]),
    (4, 0, [1, 2, 3, 5, 6, 7]),
    (14, -2, [1, 2, 3, 4, 5, 6, 7]),
    (24, 0, [1, 2, 3, 5, 6, 7]),
    (-14, 0, [1, 2, 3, 5, 6, 7, 8]),
])
def test_mat_fabric_conditional_cards(form, fvopt, cards):
    kw = L.MatFabric(**FABRIC, form=form, fvopt=fvopt, l=1.0, lca=5, lcaa=6)
    got = lines(kw)[1:]
    assert len(got) == len(cards)
    if 4 in cards:
        assert float(got[cards.index(4)][:10]) == 1.0       # card 4 is the leakage card
    if 7 in cards:
        assert int(got[cards.index(7)][:10]) == 5            # LCA
    if 8 in cards:
        assert int(got[cards.index(8)][:10]) == 6            # LCAA
    assert int(got[2][50:60]) == form


@pytest.mark.parametrize(("conttyp", "extra", "first"), [
    (1, dict(sid=3, stype=1), 3.0), (2, dict(sgsid=4), 4.0),
    (3, dict(x0=0.5, zcos=1.0), 0.5), (4, dict(x0=1.5, r1=0.2), 1.5),
    (5, dict(x0=-2.0, x1=2.0), -2.0), (6, dict(x0=7.0, r0=1.0), 7.0),
])
def test_volume_fraction_container_card_by_conttyp(conttyp, extra, first):
    c = L.VolumeFractionContainer(conttyp=conttyp, fammg=1, vz=30.0, **extra)
    kw = L.InitialVolumeFractionGeometry(fmsid=6, fmidtyp=1, bammg=1, containers=(c, c))
    got = lines(kw)
    assert len(got) == 1 + 1 + 2 * 2                 # title, card 1, two containers x 2
    assert float(got[3][:10]) == first and got[3] == got[5]
    assert float(got[2][50:60]) == 30.0


def test_clis_plain_has_no_id_line_and_title_form_has_one():
    base = dict(lstrsid=1, alesid=6, lstrstyp=0, alestyp=1, nquad=3, ctype=4, direc=2)
    plain = lines(L.ConstrainedLagrangeInSolid(**base))
    assert plain[0] == "*CONSTRAINED_LAGRANGE_IN_SOLID" and len(plain) == 5
    assert [int(plain[1][i:i + 10]) for i in range(0, 70, 10)] == [1, 6, 0, 1, 3, 4, 2]
    with_id = lines(L.ConstrainedLagrangeInSolid(coupid=9, title="canopy-air", **base))
    assert with_id[0] == "*CONSTRAINED_LAGRANGE_IN_SOLID_TITLE" and len(with_id) == 6
    assert int(with_id[1][:10]) == 9 and with_id[1][10:].strip() == "canopy-air"
    assert with_id[2:] == plain[1:]
    porous = lines(L.ConstrainedLagrangeInSolid(**{**base, "ctype": 11}, a1=1.0))
    assert len(porous) == 6                            # Ergun card only for CTYPE 11/12
    vented = L.ConstrainedLagrangeInSolid(**base, nvent=1, vents=(L.ClisVent(ventsid=2),))
    assert len(lines(vented)) == 6
    with pytest.raises(ParameterError, match="NVENT"):
        L.ConstrainedLagrangeInSolid(**base, nvent=2)


@pytest.mark.parametrize(("elform", "n_cards", "value_col"), [(6, 2, 30), (3, 2, 0),
                                                               (1, 2, 0), (2, 2, 0)])
def test_section_beam_second_card_by_elform(elform, n_cards, value_col):
    kw = L.SectionBeam(secid=4, elform=elform, ca=4e-6, a=5e-6, ts1=0.01)
    got = lines(kw)[1:]
    assert len(got) == n_cards
    assert float(got[1][value_col:value_col + 10]) > 0


def test_contact_optional_cards_come_in_order():
    kw = L.ContactAutomaticSingleSurface(ssid=1, sstyp=2, soft=2)
    assert len(lines(kw)) == 1 + 4                   # cards 1-3 and A
    kw = L.ContactAutomaticSingleSurface(ssid=1, sstyp=2, ignore=1)
    got = lines(kw)
    assert len(got) == 1 + 6                         # C needs A and B before it
    assert int(got[6][10:20]) == 1


def test_tables_validate_shapes():
    with pytest.raises(ParameterError, match=r"shape \(n, 3\)"):
        L.Node(nid=np.array([1, 2]), xyz=np.zeros((2, 2)))
    with pytest.raises(ParameterError, match="same length"):
        L.ElementShell(eid=np.array([1, 2]), pid=np.array([1]), nodes=np.ones((2, 4), int))
    with pytest.raises(ParameterError, match="increasing"):
        L.DefineCurve(lcid=1, a1=np.array([0.0, 0.0]), o1=np.array([1.0, 1.0]))


def test_element_solid_one_line_and_long_two_line_forms():
    kw = L.ElementSolid(eid=np.array([1, 2]), pid=6, nodes=np.arange(1, 17).reshape(2, 8))
    std = lines(kw)
    assert len(std) == 3 and all(len(s) == 80 for s in std[1:])
    assert [int(std[2][i:i + 8]) for i in range(0, 80, 8)] == [2, 6, *range(9, 17)]
    long = lines(kw, long_format=True)
    assert len(long) == 5 and len(long[1]) == 40 and len(long[2]) == 160
    assert [int(long[4][i:i + 20]) for i in range(0, 160, 20)] == list(range(9, 17))


@pytest.mark.parametrize(("conttyp", "extra", "columns"), [
    # CONTTYP 1: SID STYPE NORMDIR XOFFSET ICUT (XOFFSET field 4, ICUT field 5)
    (1, dict(sid=3, stype=1, normdir=2, xoffset=0.004, icut=1),
     [(0, int, 3), (10, int, 1), (20, int, 2), (30, float, 0.004), (40, int, 1)]),
    # CONTTYP 2: SGSID NORMDIR XOFFSET ICUT (XOFFSET field 3, not 4)
    (2, dict(sgsid=5, normdir=1, xoffset=-0.002, icut=1),
     [(0, int, 5), (10, int, 1), (20, float, -0.002), (30, int, 1)]),
])
def test_volume_fraction_container_layouts_of_conttyp_1_and_2(conttyp, extra, columns):
    c = L.VolumeFractionContainer(conttyp=conttyp, fammg=1, **extra)
    card = lines(L.InitialVolumeFractionGeometry(fmsid=6, fmidtyp=1, bammg=1,
                                                 containers=(c,)))[3]
    for col, kind, want in columns:
        assert kind(card[col:col + 10]) == want, (conttyp, col)
    assert len(card.rstrip()) == columns[-1][0] + 10          # nothing after the last field


def test_cross_section_set_hsid_is_a_solid_set_and_ssid_a_shell_set():
    fields = {f.name: f for f in L.DatabaseCrossSectionSet.cards[0].fields}
    assert fields["hsid"].ref == "solid_set" and fields["ssid"].ref == "shell_set"
    card = lines(L.DatabaseCrossSectionSet(nsid=1, hsid=2, bsid=3, ssid=4))[1]
    assert [int(card[i:i + 10]) for i in range(0, 40, 10)] == [1, 2, 3, 4]
