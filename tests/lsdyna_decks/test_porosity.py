"""Cloth permeability (cfm/ft2 at 0.5 inch of water) -> CLIS LCIDPOR curve, against a hand
calculation in each deck unit system."""

from __future__ import annotations

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi.lsdyna_decks.builders import IDS, build_deck
from parafsi.lsdyna_decks.porosity import leakage_velocity_m_s, porous_leakage_curve

from .conftest import tiny_air_box, tiny_case, tiny_structure

# hand calculation: 100 ft3/min through 1 ft2 = 100 ft/min = 100 x 0.3048 m / 60 s
V_100_CFM = 0.508                       # m/s
DP_TEST = 124.54                        # Pa, 0.5 inch of water (249.08 Pa per inch)
# (pressure unit in Pa, velocity unit in m/s) of each deck system
UNITS = {"kg-m-s": (1.0, 1.0), "t-mm-s": (1e6, 1e-3), "kg-mm-ms": (1e9, 1.0)}


def test_velocity_of_the_quoted_permeability():
    assert leakage_velocity_m_s(100.0, DP_TEST, test_pressure_pa=DP_TEST) == \
        pytest.approx(V_100_CFM, rel=1e-12)
    assert leakage_velocity_m_s(100.0, 0.5 * 249.082) == pytest.approx(V_100_CFM, rel=1e-12)
    # Darcy: linear in the pressure difference and in the permeability
    assert leakage_velocity_m_s(50.0, 2 * DP_TEST, test_pressure_pa=DP_TEST) == \
        pytest.approx(V_100_CFM, rel=1e-12)


@pytest.mark.parametrize("units", sorted(UNITS))
def test_curve_in_each_unit_system(units):
    cfg = tiny_case(case__unit_system=units, fabric__permeability_cfm_ft2=100.0)
    p_unit, v_unit = UNITS[units]
    curve = porous_leakage_curve(cfg, L.UNIT_SYSTEMS[units], 7)
    assert curve.a1[0] == 0.0 and curve.o1[0] == 0.0
    # hand: the slope is 0.508 m/s per 124.54 Pa, expressed in deck units
    slope_hand = (V_100_CFM / v_unit) / (DP_TEST / p_unit)
    assert curve.o1[1] / curve.a1[1] == pytest.approx(slope_hand, rel=1e-12)
    # the last point covers 4 x the dynamic pressure (28.6 m/s: 501 Pa > 124.54 Pa)
    q = 0.5 * cfg.flow.density_kg_m3 * cfg.flow.speed_m_s**2
    assert curve.a1[1] == pytest.approx(4 * q / p_unit, rel=1e-12)


@pytest.mark.parametrize("units", sorted(UNITS))
def test_deck_couples_with_the_leakage_curve(units):
    cfg = tiny_case(case__unit_system=units)
    deck = build_deck(cfg, tiny_structure(), tiny_air_box())
    (clis,) = deck.find(L.ConstrainedLagrangeInSolid)
    assert clis.lcidpor == IDS["curve_porous_leakage"]
    curve = next(c for c in deck.find(L.DefineCurve) if c.lcid == clis.lcidpor)
    p_unit, v_unit = UNITS[units]
    slope_hand = (cfg.fabric.permeability_cfm_ft2 * 0.3048 / 60 / v_unit) / (DP_TEST / p_unit)
    assert np.diff(curve.o1)[0] / np.diff(curve.a1)[0] == pytest.approx(slope_hand,
                                                                       rel=1e-12)
    assert L.check_deck(deck, deck.render()).ok


def test_impermeable_cloth_writes_no_curve():
    cfg = tiny_case(fabric__permeability_cfm_ft2=0.0)
    deck = build_deck(cfg, tiny_structure(), tiny_air_box())
    (clis,) = deck.find(L.ConstrainedLagrangeInSolid)
    assert clis.lcidpor is None
    assert IDS["curve_porous_leakage"] not in {c.lcid for c in deck.find(L.DefineCurve)}


def test_line_and_tape_parts_are_stiffness_damped():
    cfg = tiny_case("finite_mass", payload__riser_length_m=0.3)
    deck = build_deck(cfg, tiny_structure(payload=True, riser_length_m=0.3), tiny_air_box())
    damped = {d.pid: d.coef for d in deck.find(L.DampingPartStiffness)}
    assert damped == {3: cfg.tapes.damping, 4: cfg.tapes.damping, 10: cfg.tapes.damping,
                      IDS["part_riser"]: cfg.tapes.damping}
    none = build_deck(tiny_case(tapes__damping=0.0), tiny_structure(), tiny_air_box())
    assert not none.find(L.DampingPartStiffness)
