"""Porous cloth: the permeability a cloth spec quotes, as the coupling's leakage curve.

Parachute cloth is specified by its air permeability: the volume of air per minute that
passes one square foot of cloth at a fixed pressure difference, usually 0.5 inch of water
(MIL-C-7020 nylon cloth, test method FED-STD-191 5450; ASTM D737 is the civil equivalent).
A flow rate per area is a velocity (the superficial or Darcy velocity through the cloth):
``1 ft3/(min ft2) = 0.3048 m / 60 s = 5.08 mm/s``.

LS-DYNA's ALE coupling models porous flow through the coupled shell segments with a curve
(*CONSTRAINED_LAGRANGE_IN_SOLID card 3, LCIDPOR): the relative normal velocity of the fluid
through a segment (ordinate) against the pressure difference across it (abscissa), in the
deck's units. parafsi writes the linear (Darcy) law through the test point,
``v = v_test dp / dp_test``, from 0 to :data:`CURVE_PRESSURE_FACTOR` times the larger of the
case's dynamic pressure and the test pressure; the solver extrapolates beyond the last point.
Real cloth is somewhat non-linear (an inertial term, permeability growing with tension;
reference: Payne, Aeronautical Quarterly), which a measured curve would capture.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .._validation import check_nonnegative, check_positive
from ..units import UnitSystem
from . import tables as T

__all__ = ["CFM_PER_FT2_M_S", "CURVE_PRESSURE_FACTOR", "INCH_OF_WATER_PA",
           "leakage_velocity_m_s", "porous_leakage_curve", "porous_leakage_points"]

#: 1 ft3/(min ft2) as a velocity: 0.3048 m / 60 s (exact) [m/s].
CFM_PER_FT2_M_S = 0.3048 / 60.0
#: Conventional inch of water (NIST SP 811: 249.082 Pa) [Pa].
INCH_OF_WATER_PA = 249.082
#: The leakage curve ends at this multiple of max(dynamic pressure, test pressure) [-].
CURVE_PRESSURE_FACTOR = 4.0


def leakage_velocity_m_s(permeability_cfm_ft2: float, pressure_pa: float, *,
                         test_pressure_pa: float = 0.5 * INCH_OF_WATER_PA) -> float:
    """Darcy velocity through the cloth at ``pressure_pa`` [m/s]: the permeability (cfm/ft2
    at ``test_pressure_pa``) as a velocity, scaled linearly with the pressure difference.

    Parameters
    ----------
    permeability_cfm_ft2 : float
        Air permeability, ft3 of air per minute per ft2 of cloth [cfm/ft2].
    pressure_pa : float
        Pressure difference across the cloth [Pa].
    test_pressure_pa : float, default: 124.541 (0.5 inch of water)
        Pressure difference at which the permeability is quoted [Pa].

    Examples
    --------
    >>> round(leakage_velocity_m_s(100.0, 0.5 * INCH_OF_WATER_PA), 6)
    0.508
    """
    check_nonnegative("leakage_velocity_m_s", "permeability_cfm_ft2", permeability_cfm_ft2,
                      unit="cfm/ft2")
    check_positive("leakage_velocity_m_s", "test_pressure_pa", test_pressure_pa, unit="Pa")
    return permeability_cfm_ft2 * CFM_PER_FT2_M_S * pressure_pa / test_pressure_pa


def porous_leakage_points(cfg) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The leakage curve of a case in SI: ``(pressure difference [Pa], velocity [m/s])``,
    two points, 0 and :data:`CURVE_PRESSURE_FACTOR` x max(q, test pressure).

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case; ``[fabric] permeability_cfm_ft2``, ``permeability_test_pressure_pa`` and
        the flow's dynamic pressure are used.
    """
    f = cfg.fabric
    p_max = CURVE_PRESSURE_FACTOR * max(cfg.flow.dynamic_pressure_pa,
                                        f.permeability_test_pressure_pa)
    dp = np.array([0.0, p_max])
    v = np.array([leakage_velocity_m_s(f.permeability_cfm_ft2, p,
                                       test_pressure_pa=f.permeability_test_pressure_pa)
                  for p in dp])
    return dp, v


def porous_leakage_curve(cfg, units: UnitSystem, lcid: int) -> T.DefineCurve | None:
    """*DEFINE_CURVE ``lcid`` for CLIS LCIDPOR in ``units`` (abscissa pressure difference,
    ordinate velocity), or None for impermeable cloth (``permeability_cfm_ft2 = 0``).

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case (see :func:`porous_leakage_points`).
    units : UnitSystem
        The deck's unit system.
    lcid : int
        Curve id.
    """
    if cfg.fabric.permeability_cfm_ft2 == 0:
        return None
    dp, v = porous_leakage_points(cfg)
    return T.DefineCurve(
        lcid=lcid, title=(f"cloth leakage {cfg.fabric.permeability_cfm_ft2:g} cfm/ft2 at "
                          f"{cfg.fabric.permeability_test_pressure_pa:g} Pa: velocity vs "
                          "pressure difference")[:80],
        a1=units.to_deck_array(dp, "pressure"), o1=units.to_deck_array(v, "velocity"))
