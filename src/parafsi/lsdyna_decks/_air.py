"""The air's material and equation of state: one definition for the explicit ALE air
(``builders``) and the S-ALE air (``_sale_build``)."""

from __future__ import annotations

from typing import Any

from ..constants import GAMMA_AIR
from ..meshing.model import PART_IDS
from . import keywords as K
from ._ids import IDS

__all__ = ["air_internal_energy_pa", "air_material_cards"]


def air_internal_energy_pa(cfg: Any) -> float:
    """Initial internal energy per unit volume of the free-stream air, e0 = p / (gamma - 1)
    [Pa] (ideal gas through the linear-polynomial EOS, C4 = C5 = gamma - 1).

    Parameters
    ----------
    cfg : CaseConfig
        The case; ``flow.pressure_pa`` is the free-stream pressure.

    Returns
    -------
    float
    """
    return cfg.flow.pressure_pa / (GAMMA_AIR - 1.0)


def air_material_cards(b: Any) -> tuple[K.MatNull, K.EosLinearPolynomial]:
    """``*MAT_NULL`` (density, optional viscosity) and ``*EOS_LINEAR_POLYNOMIAL`` (ideal gas
    at the free-stream state) of the air, in the deck's units.

    Parameters
    ----------
    b : deck builder
        Gives the case (``b.cfg``) and the SI -> deck conversion ``b.u(value, dimension)``.

    Returns
    -------
    tuple
        The two keywords, material first.
    """
    fl, sv, pid = b.cfg.flow, b.cfg.solver, PART_IDS["air"]
    return (
        K.MatNull(mid=pid, ro=b.u(fl.density_kg_m3, "density"),
                  mu=(b.u(sv.air_viscosity_pa_s, "viscosity")
                      if sv.air_viscosity_pa_s else None)),
        K.EosLinearPolynomial(eosid=IDS["eos_air"], c0=0.0, c1=0.0, c2=0.0, c3=0.0,
                              c4=GAMMA_AIR - 1.0, c5=GAMMA_AIR - 1.0, c6=0.0,
                              e0=b.u(air_internal_energy_pa(b.cfg), "pressure"), v0=1.0))
