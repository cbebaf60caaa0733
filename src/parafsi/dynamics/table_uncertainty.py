"""Which aerodynamic-table uncertainties enter a Monte Carlo circle, and how large they are.

The Monte Carlo (:func:`parafsi.dynamics.montecarlo.monte_carlo`) draws, per sample, one
standard normal per static coefficient (C_T, C_N, C_m; each fully correlated over the angle
of attack) and one for the opening drag-area curve, all multiplied by the table's 1-sigma
and ``Uncertainty.aero_sigma_scale``, and a relative fill-time error (the table's fill
constant 1-sigma over n at the descent's own mass ratio, unless the case file sets
``descent.opening_time_sigma_fraction``). :func:`table_uncertainties` states exactly those,
from the same kernel data the Monte Carlo uses, for ``parafsi predict`` and ``parafsi watch``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["table_uncertainties", "uncertainty_lines"]


def table_uncertainties(table: Any, system: Any, uncertainty: Any = None, *,
                        atmosphere: Any = None) -> list[dict[str, Any]]:
    """The table uncertainties a Monte Carlo of ``system`` under ``table`` draws.

    Parameters
    ----------
    table : AeroTable, AnalyticAero or AeroData
        The canopy aerodynamics.
    system : DescentSystem
        Payload mass (its mass ratio selects the fill constant) and any fill-constant
        override.
    uncertainty : Uncertainty or None, default: None
        ``aero_sigma_scale`` and ``opening_time_sigma_fraction``; None: the defaults.
    atmosphere : Atmosphere, UniformAtmosphere or None, default: None
        For the mass ratio's density (ISA sea level when omitted).

    Returns
    -------
    list of dict
        One entry per drawn quantity: ``name``, ``sigma`` (1-sigma as drawn, after the
        scale), ``unit``, ``relative`` (to the nominal value, or None), ``at`` (where the
        size was taken), ``entered`` (False when switched off) and ``source``.
    """
    from .montecarlo import Uncertainty
    from .simulation import build_inputs

    unc = Uncertainty() if uncertainty is None else uncertainty
    inputs = build_inputs(system, table, atmosphere=atmosphere)
    data = inputs.aero
    scale = float(unc.aero_sigma_scale)
    hi = math.pi
    rng = getattr(table, "alpha_range_rad", None)
    if rng is not None:
        hi = float(rng[1])
    alpha = np.linspace(0.0, hi, 91)
    c = data.coefficients(alpha, float(data.dynamic_pressure_pa[0]))
    src = data.source or "aerodynamic data"
    out: list[dict[str, Any]] = []
    ct0 = float(c["c_t"][0])
    out.append({"name": "C_T", "sigma": scale * float(c["c_t_sigma"][0]), "unit": "1",
                "relative": scale * float(c["c_t_sigma"][0]) / ct0 if ct0 else None,
                "at": "alpha 0", "entered": scale > 0.0, "source": src})
    for name in ("c_n", "c_m"):
        s = c[f"{name}_sigma"]
        k = int(np.argmax(s))
        out.append({"name": {"c_n": "C_N", "c_m": "C_m"}[name], "sigma": scale * float(s[k]),
                    "unit": "1", "relative": None,
                    "at": f"largest over the sampled alpha 0-{math.degrees(hi):.3g} deg "
                          f"(at {math.degrees(alpha[k]):.3g} deg)",
                    "entered": scale > 0.0, "source": src})
    rds = data.opening[2]
    k = int(np.argmax(rds))
    tau = np.linspace(0.0, data.tau_max, rds.size)
    out.append({"name": "opening drag-area ratio", "sigma": scale * float(rds[k]),
                "unit": "1", "relative": None,
                "at": f"largest over t/t_fill 0-{data.tau_max:.3g} (at {tau[k]:.3g})",
                "entered": scale > 0.0, "source": src})
    n = float(data.fill_constant)
    rm = data.mass_ratio
    where = "" if rm is None else f" at the descent's mass ratio R_m = {rm:.4g}"
    if unc.opening_time_sigma_fraction is not None:
        frac = float(unc.opening_time_sigma_fraction)
        source = "case file descent.opening_time_sigma_fraction (override of the table)"
    else:
        frac = float(data.fill_constant_sigma) / n
        source = (f"{src}: fill constant n = {n:.4g} +- {data.fill_constant_sigma:.3g}"
                  f"{where}")
    out.append({"name": "fill time", "sigma": frac, "unit": "relative", "relative": frac,
                "at": inputs.fill_constant_origin, "entered": frac > 0.0, "source": source})
    return out


def uncertainty_lines(entries: list[dict[str, Any]]) -> list[str]:
    """Human-readable lines of :func:`table_uncertainties` (one per drawn quantity).

    Parameters
    ----------
    entries : list of dict
        The output of :func:`table_uncertainties`.

    Returns
    -------
    list of str
    """
    lines = []
    for e in entries:
        if not e["entered"]:
            lines.append(f"  {e['name']}: not drawn (switched off)")
            continue
        if e["unit"] == "relative":
            size = f"+-{100 * e['sigma']:.2g} %"
        else:
            size = f"+-{e['sigma']:.3g}" + (f" ({100 * e['relative']:.2g} %)"
                                             if e["relative"] else "")
        lines.append(f"  {e['name']}: {size}, {e['at']}; {e['source']}")
    return lines
