"""Fields where 0 means "use the default", the release table and the cost preview.

* the schema marks every field whose LS-DYNA default is not 0 (PyDyna's schema defaults,
  generated from the manual, plus the manual-only TSSFAC 0.9);
* a randomised sweep of 240 decks (4 geometries x angles x speeds x unit systems x
  releases x kinds x boundary options) passes the checker, including the zero-default and
  release rules, with 0 violations;
* a deck for an old release leaves out what that release does not read, and refuses a
  physics field it lacks;
* the cost preview reproduces the hand calculation of the deck review.
"""

from __future__ import annotations

import dataclasses
import math
import random
import warnings

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi import ParameterError
from parafsi.config._sections import LSDYNA_RELEASES
from parafsi.lsdyna_decks import keywords as K
from parafsi.lsdyna_decks import tables as T
from parafsi.lsdyna_decks._base import Keyword
from parafsi.lsdyna_decks.builders import build_deck
from parafsi.lsdyna_decks.cost import estimate_cost
from parafsi.lsdyna_decks.releases import (
    RELEASE_FEATURES,
    apply_release,
    release_key,
    release_table_markdown,
)
from parafsi.meshing import build_air_box, build_structure_mesh

from .conftest import tiny_air_box, tiny_case, tiny_structure

#: Defaults the manual states but PyDyna's schema leaves blank (keyword, field) -> value.
MANUAL_ONLY = {("*CONTROL_TIMESTEP", "tssfac"): 0.9}
#: Our attribute name -> PyDyna's, where they differ.
PYDYNA_NAMES = {"prca": "prab", "qb": "qb_vdc"}


def _keyword_classes():
    for mod in (K, T):
        for name in mod.__all__:
            cls = getattr(mod, name)
            if isinstance(cls, type) and issubclass(cls, Keyword) and cls.keyword:
                yield cls


def _pydyna_blank(keyword: str):
    pydyna = pytest.importorskip("ansys.dyna.core")
    deck = pydyna.Deck()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            deck.loads(keyword + "\n")
        except Exception:
            return None
    found = list(deck.keywords)
    return None if not found or isinstance(found[0], str) else found[0]


def test_schema_marks_every_field_whose_default_is_not_zero():
    checked = 0
    for cls in _keyword_classes():
        pk = _pydyna_blank(cls.keyword)
        for item in cls.cards:
            for f in getattr(item, "fields", ()):
                if f.name.startswith("_") or f.kind is str or f.count > 1:
                    continue
                want = MANUAL_ONLY.get((cls.keyword, f.name))
                if want is None and pk is not None:
                    try:
                        got = getattr(pk, PYDYNA_NAMES.get(f.name, f.name))
                    except Exception:
                        got = None
                    if isinstance(got, (int, float)) and not isinstance(got, bool) and got:
                        want = got
                assert f.zero_default == want, (cls.keyword, f.name, f.zero_default, want)
                checked += 1
    assert checked > 300                       # every scalar numeric field was looked at
    marked = {(c.keyword, f.name) for c in _keyword_classes() for i in c.cards
              for f in getattr(i, "fields", ()) if f.zero_default is not None}
    for key in [("*BOUNDARY_PRESCRIBED_MOTION_SET", "sf"), ("*DEFINE_CURVE", "sfa"),
                ("*DEFINE_CURVE", "sfo"), ("*CONTROL_TIMESTEP", "tssfac"),
                ("*CONSTRAINED_LAGRANGE_IN_SOLID", "pfac"), ("*LOAD_BODY_Z", "sf"),
                ("*CONTROL_BULK_VISCOSITY", "q1"), ("*HOURGLASS", "qm")]:
        assert key in marked


GEOMETRIES = {
    "paper_24": dict(),
    "small_12": dict(canopy__nominal_diameter_m=1.6, lines__count=12, canopy__n_gores=12,
                     mesh__folded_radius_m=0.2),
    "large_12_seatbelt": dict(canopy__nominal_diameter_m=3.5, lines__count=12,
                              lines__model="seatbelt",
                              mesh__folded_radius_m=0.35, payload__riser_length_m=0.5),
    "vent_free_riser": dict(canopy__vent_diameter_m=0.3, payload__riser_length_m=0.3,
                            mesh__folded_radius_m=0.25),
}
COARSE = dict(mesh__canopy_element_size_m=0.3, air_box__core_cell_size_m=0.5,
              air_box__max_cell_size_m=1.0)


@pytest.fixture(scope="module")
def geometries():
    out = {}
    for name, values in GEOMETRIES.items():
        cfg = tiny_case("finite_mass", **{**COARSE, **values})
        structure = build_structure_mesh(cfg, payload=True)
        out[name] = (values, structure, build_air_box(cfg, structure))
    return out


def test_randomised_sweep_of_decks_has_no_violation(geometries):
    rng = random.Random(20261217)
    n_decks, violations, zero_fields, kinds = 0, [], 0, set()
    for name, (values, structure, box) in geometries.items():
        for _ in range(60):
            kind = rng.choice(["infinite_mass", "finite_mass", "empty_tunnel"])
            angle = rng.choice([0.0, rng.uniform(-30.0, 30.0)])
            case = dict(
                case__unit_system=rng.choice(["kg-m-s", "t-mm-s", "kg-mm-ms"]),
                solver__release=rng.choice(LSDYNA_RELEASES),
                flow__angle_of_attack_rad=math.radians(angle),
                flow__speed_m_s=rng.uniform(15.0, 60.0),
                run__inflow_ramp_s=rng.choice([0.0, 0.01, rng.uniform(0.001, 0.05)]),
                solver__inflow=rng.choice(["prescribed_velocity", "ambient"]),
                solver__outflow=rng.choice(["ambient", "non_reflecting"]),
                solver__mass_scaling_timestep_s=rng.choice([0.0, 1e-6]),
                solver__self_contact=rng.choice([True, False]))
            cfg = tiny_case(kind, **{**COARSE, **values, **case})
            deck = build_deck(cfg, structure, box)
            rendered = deck.render() if n_decks % 10 == 0 else None
            report = L.check_deck(deck, rendered, release=cfg.solver.release)
            violations += [f"{name} {case}: {e}" for e in report.errors]
            # count the fields the zero rule looked at, so the test cannot pass vacuously
            zero_fields += sum(1 for _, kw in deck.keywords() for item in kw.cards
                               if item.active(kw) for f in getattr(item, "fields", ())
                               if f.zero_default is not None
                               and getattr(kw, f.name, None) is not None)
            n_decks += 1
            kinds.add(kind)
    assert n_decks >= 200 and kinds == {"infinite_mass", "finite_mass", "empty_tunnel"}
    assert zero_fields > 10 * n_decks
    assert violations == []


def test_old_release_leaves_out_optimisations_and_refuses_physics():
    deck = build_deck(tiny_case(solver__release="R9.3"), tiny_structure(), tiny_air_box())
    ale = deck.find(L.ControlAle)[0]
    assert ale.optimpp is None                    # no 4th card before R10.1
    assert "*CONTROL_ALE" in deck.render().text() and "optimpp" not in deck.render().text()
    assert deck.find(L.ControlMppDecompositionDistributeAleElements)[0].overlap is None
    assert deck.info["release"]["left_out"] == [
        "*CONTROL_ALE card 4 (OPTIMPP)",
        "*CONTROL_MPP_DECOMPOSITION_DISTRIBUTE_ALE_ELEMENTS card 1 (OVERLAP)"]
    new = build_deck(tiny_case(solver__release="R12.0"), tiny_structure(), tiny_air_box())
    assert new.find(L.ControlAle)[0].optimpp == 1
    assert new.find(L.ControlMppDecompositionDistributeAleElements)[0].overlap == 1
    r10 = build_deck(tiny_case(solver__release="R10.2"), tiny_structure(), tiny_air_box())
    assert r10.find(L.ControlAle)[0].optimpp == 1 and r10.info["release"]["left_out"] == [
        "*CONTROL_MPP_DECOMPOSITION_DISTRIBUTE_ALE_ELEMENTS card 1 (OVERLAP)"]
    # a physics field the release lacks is refused with the release that introduced it
    d = L.Deck(title="t", units=L.unit_system("kg-m-s"), case_id="t")
    d.add(L.ControlAle(dct=-1, bndflx=1))
    with pytest.raises(ParameterError, match=r"BNDFLX\) = 1 needs LS-DYNA R11.1 or newer; "
                                             r"solver.release is R10.2"):
        apply_release(d, "R10.2")
    assert apply_release(d, "R11.1") == []


def test_release_table_is_data_with_sources():
    keys = [release_key(r) for r in LSDYNA_RELEASES]
    assert keys == sorted(keys)
    for f in RELEASE_FEATURES:
        assert f.since in LSDYNA_RELEASES and f.action in {"omit", "refuse"} and f.source
        cls = next(c for c in _keyword_classes() if c.keyword == f.keyword)
        assert f.field in {x.name for x in dataclasses.fields(cls)}
    table = release_table_markdown()
    assert table.count("\n") == len(RELEASE_FEATURES) + 2
    from pathlib import Path
    doc = (Path(__file__).resolve().parents[2] / "docs" / "lsdyna_decks.md").read_text()
    assert table in doc                                    # the docs show the table


def test_clis_title_form_rereads_with_pydyna():
    pydyna = pytest.importorskip("ansys.dyna.core")
    kw = L.ConstrainedLagrangeInSolid(coupid=9, title="canopy-air", lstrsid=1, alesid=6,
                                      lstrstyp=0, alestyp=1, nquad=3, ctype=4, direc=2,
                                      pfac=0.1, ileak=2, pleak=0.1, ipenchk=1)
    deck = pydyna.Deck()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        deck.loads(kw.to_text())
    (pk,) = deck.keywords
    for name in ("coupid", "lstrsid", "alesid", "nquad", "ctype", "direc", "pfac", "ileak",
                 "pleak", "ipenchk"):
        assert getattr(pk, name) == pytest.approx(getattr(kw, name)), name
    assert pk.title.strip() == "canopy-air"


def _smallest_membrane_length(structure) -> float:
    """Independent loop: L_s = (1 + beta) A / longest edge per shell, A by Heron."""
    best = math.inf
    pts = structure.points_m
    for name in ("disk", "band"):
        for cell in structure.part(name).cells.tolist():
            uniq = list(dict.fromkeys(cell))
            p = [pts[i] for i in uniq]
            edges = [float(np.linalg.norm(p[(k + 1) % len(p)] - p[k])) for k in range(len(p))]
            area = 0.0
            for a, b, c in ([(0, 1, 2)] if len(p) == 3 else [(0, 1, 2), (0, 2, 3)]):
                x = float(np.linalg.norm(p[b] - p[a]))
                y = float(np.linalg.norm(p[c] - p[b]))
                z = float(np.linalg.norm(p[a] - p[c]))
                h = 0.5 * (x + y + z)
                area += math.sqrt(max(h * (h - x) * (h - y) * (h - z), 0.0))
            best = min(best, (2.0 if len(p) == 3 else 1.0) * area / max(edges))
    return best


def test_cost_preview_reproduces_the_hand_calculation():
    # the deck review computed by hand, for the default case: plate wave speed of the
    # fabric sqrt(E / (rho (1 - nu^2))) = 907 m/s, air step 0.67 x 0.04 / (c + V) = 7.3e-5 s
    # (c = 340 m/s); the preview must agree to 1 % (the review rounds to 3 digits), and its
    # fabric step must equal TSSFAC x L_s / 907 m/s with L_s from an independent loop
    cfg = tiny_case("finite_mass")
    structure = build_structure_mesh(cfg, payload=True)
    box = build_air_box(cfg, structure)
    cost = estimate_cost(cfg, structure, box)
    c_fabric = math.sqrt(4.3e8 / (533.0 * (1 - 0.14**2)))
    assert c_fabric == pytest.approx(907.0, rel=1e-3)
    assert cost["timestep_fabric_s"] == pytest.approx(
        0.67 * _smallest_membrane_length(structure) / c_fabric, rel=1e-9)
    assert cost["timestep_air_s"] == pytest.approx(7.3e-5, rel=0.01)
    assert cost["controlled_by"] == "fabric" and cost["timestep_s"] == cost[
        "timestep_fabric_s"]
    assert cost["cycles"] == math.ceil(1.0 / cost["timestep_s"])
    assert cost["cells_x_cycles"] == box.n_cells * cost["cycles"]
    # mass scaling lifts the structural step to TSSFAC |DT2MS|, never the air's
    scaled = estimate_cost(cfg.with_value("solver.mass_scaling_timestep_s", 5e-5),
                           structure, box)
    assert scaled["timestep_fabric_s"] == pytest.approx(0.67 * 5e-5)
    assert scaled["timestep_air_s"] == cost["timestep_air_s"]
    empty = estimate_cost(tiny_case("empty_tunnel"), None, box)
    assert empty["controlled_by"] == "air" and empty["end_time_s"] == 0.1
    assert empty["memory_words"] < cost["memory_words"]
    assert np.isfinite(cost["memory_gb"]) and cost["memory_gb"] > 0
