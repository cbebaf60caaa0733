"""Unit systems: conversions against published values and dimensional consistency, and the
values the builders put into the cards in each system."""

from __future__ import annotations

import math

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi import ParameterError
from parafsi.constants import GAMMA_AIR, ISA_SEA_LEVEL_PRESSURE_PA
from parafsi.lsdyna_decks.builders import build_deck

from .conftest import tiny_air_box, tiny_case, tiny_structure

#: lsdyna_decks.md section 2.3 table (air at sea level, quoted to 5 significant digits):
#: unit system -> (RO, E0, PREF, sound speed).
PUBLISHED = {
    "kg-m-s": (1.225, 2.5331e5, 101325.0, 340.3),
    "t-mm-s": (1.225e-12, 2.5331e-1, 0.101325, 3.403e5),
    "kg-mm-ms": (1.225e-9, 2.5331e-4, 1.01325e-4, 340.3),
}


@pytest.mark.parametrize("name", list(L.UNIT_SYSTEMS))
def test_air_matches_published_table(name):
    us = L.UNIT_SYSTEMS[name]
    ro, e0, pref, c = PUBLISHED[name]
    e0_si = ISA_SEA_LEVEL_PRESSURE_PA / (GAMMA_AIR - 1.0)
    c_si = math.sqrt(GAMMA_AIR * ISA_SEA_LEVEL_PRESSURE_PA / 1.225)
    # the table is quoted to 5 significant digits: rtol 1e-4
    assert us.to_deck(1.225, "density") == pytest.approx(ro, rel=1e-4)
    assert us.to_deck(e0_si, "pressure") == pytest.approx(e0, rel=1e-4)
    assert us.to_deck(ISA_SEA_LEVEL_PRESSURE_PA, "pressure") == pytest.approx(pref, rel=1e-9)
    assert us.to_deck(c_si, "velocity") == pytest.approx(c, rel=1e-4)
    # dimensional consistency: c = sqrt(gamma p / rho) holds in deck units too
    c_deck = math.sqrt(GAMMA_AIR * us.to_deck(ISA_SEA_LEVEL_PRESSURE_PA, "pressure")
                       / us.to_deck(1.225, "density"))
    assert c_deck == pytest.approx(us.to_deck(c_si, "velocity"), rel=1e-12)


@pytest.mark.parametrize(("name", "gravity", "modulus", "speed", "mass", "force"), [
    ("kg-m-s", 9.80665, 4.3e8, 28.6, 200.0, 1.0),
    ("t-mm-s", 9806.65, 430.0, 28600.0, 0.2, 1.0),          # mm/s2, MPa, mm/s, t, N
    ("kg-mm-ms", 9.80665e-3, 0.43, 28.6, 200.0, 1e-3),      # mm/ms2, GPa, mm/ms, kg, kN
])
def test_conversions_by_hand(name, gravity, modulus, speed, mass, force):
    us = L.UNIT_SYSTEMS[name]
    # hand-derived factors are exact powers of ten: rtol at double rounding
    assert us.to_deck(9.80665, "acceleration") == pytest.approx(gravity, rel=1e-14)
    assert us.to_deck(4.3e8, "pressure") == pytest.approx(modulus, rel=1e-14)
    assert us.to_deck(28.6, "velocity") == pytest.approx(speed, rel=1e-14)
    assert us.to_deck(200.0, "mass") == pytest.approx(mass, rel=1e-14)
    assert us.to_deck(1.0, "force") == pytest.approx(force, rel=1e-14)
    assert us.to_si(us.to_deck(3.7, "inertia"), "inertia") == pytest.approx(3.7, rel=1e-14)


def test_unknown_system_and_dimension():
    with pytest.raises(ParameterError, match="Choose one of: kg-m-s, t-mm-s, kg-mm-ms"):
        L.unit_system("g-cm-s")
    with pytest.raises(ParameterError, match="unknown dimension 'speed'"):
        L.UNIT_SYSTEMS["kg-m-s"].to_deck(1.0, "speed")


def _one(deck, cls):
    (kw,) = [k for k in deck.find(cls)]
    return kw


@pytest.mark.parametrize("name", list(L.UNIT_SYSTEMS))
def test_builders_convert_every_dimension_once(name):
    """The same case in each system: every card value is the SI value over the unit."""
    us = L.UNIT_SYSTEMS[name]
    fm = build_deck(tiny_case("finite_mass", case__unit_system=name,
                              flow__angle_of_attack_rad=0.0),
                    tiny_structure(payload=True), tiny_air_box())
    im = build_deck(tiny_case("infinite_mass", case__unit_system=name),
                    tiny_structure(), tiny_air_box())
    cfg = tiny_case()
    length, pressure = us.scale("length"), us.scale("pressure")
    assert _one(fm, L.MatNull).ro * us.scale("density") == pytest.approx(1.225, rel=1e-12)
    eos = _one(fm, L.EosLinearPolynomial)
    assert eos.c4 == eos.c5 == pytest.approx(0.4, rel=1e-15)
    # ideal gas at rest: p0 = (C4 + C5 mu) E0 = 0.4 E0 equals PREF
    assert 0.4 * eos.e0 == pytest.approx(_one(fm, L.ControlAle).pref, rel=1e-12)
    assert _one(fm, L.ControlAle).pref * pressure == pytest.approx(101325.0, rel=1e-12)
    fab = fm.find(L.MatFabric)[0]
    assert fab.ea * pressure == pytest.approx(cfg.fabric.youngs_modulus_pa, rel=1e-12)
    assert fab.ro * us.scale("density") == pytest.approx(cfg.fabric.density_kg_m3, rel=1e-12)
    assert fm.find(L.SectionShell)[0].t1 * length == pytest.approx(1e-4, rel=1e-12)
    gravity = next(c for c in fm.find(L.DefineCurve) if c.lcid == 2)
    assert np.allclose(gravity.o1 * us.scale("acceleration"), 9.80665, rtol=1e-12)
    assert _one(fm, L.ControlTermination).endtim * us.scale("time") == pytest.approx(1.0)
    pi = _one(fm, L.PartInertia)
    assert pi.tm * us.scale("mass") == pytest.approx(200.0, rel=1e-12)
    assert pi.vtz * us.scale("velocity") == pytest.approx(-28.6, rel=1e-12)
    assert pi.ixx * us.scale("inertia") == pytest.approx(
        200.0 * (3 * 0.15**2 + 0.8**2) / 12, rel=1e-12)
    motion = [k for k in im.find(L.BoundaryPrescribedMotionSet) if k.dof == 3]
    inflow = next(c for c in im.find(L.DefineCurve) if c.lcid == motion[0].lcid)
    assert motion[0].sf == 1.0
    assert inflow.o1[-1] * us.scale("velocity") == pytest.approx(28.6, rel=1e-12)
    assert inflow.a1[1] * us.scale("time") == pytest.approx(0.01, rel=1e-12)   # the ramp
    node = im.find(L.Node)[0]
    assert np.allclose(node.xyz * length, tiny_structure().points_m, rtol=0, atol=1e-15)
