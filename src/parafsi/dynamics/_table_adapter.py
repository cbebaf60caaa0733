"""AeroTable -> AeroData: the dynamics reads tables only through parafsi.surrogate.AeroTable.

The static coefficients are sampled with the table's own (mirrored PCHIP) interpolation,
without extrapolation warnings: beyond the sampled range the table's fitted extrapolation and
its grown sigma are used as the table defines them, and beyond the grid its end values.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .aero import AeroData

#: Samples of the table's interpolation on [0, pi] before the kernels' resampling.
_N_SAMPLE = 361


def descent_mass_ratio(table: Any, payload_mass_kg: float, density_kg_m3: float) -> float:
    """R_m = rho (C_D S0)^1.5 / m of a descent under ``table`` [-].

    C_D S0 is the table's steady axial drag area C_T(0) S0 (at the lowest tabulated dynamic
    pressure for a q-dependent table), the definition the post-processor uses for the runs
    (summary column ``mass_ratio``).
    """
    q = None
    if table.has_dynamic_pressure_axis:
        q = float(table.static["dynamic_pressure_pa"].min())
    cds = float(table.c_t(0.0, q, warn=False)) * float(table.reference_area_m2)
    return float(density_kg_m3) * cds**1.5 / float(payload_mass_kg)


def from_aero_table(table: Any, mass_ratio: float | None = None) -> AeroData:
    """Convert a :class:`parafsi.surrogate.AeroTable` to the kernels' AeroData.

    ``mass_ratio`` [-] selects the opening curves and the fill constant (with its 1-sigma)
    of a table that tabulates them against the mass ratio; None takes the table's summary
    (mean over its mass-ratio nodes). ``includes_munk_moment`` is read from the provenance
    key of that name when present; by default tables of FSI/solver runs (source embedded,
    lsdyna, mixed) contain it and synthetic tables do not.
    """
    alpha = np.linspace(0.0, math.pi, _N_SAMPLE)
    static = table.static
    if "dynamic_pressure_pa" in static.columns:
        qs = np.unique(static["dynamic_pressure_pa"].to_numpy(float))
    else:
        qs = None
    cols: dict[str, np.ndarray] = {}
    for name in ("c_t", "c_n", "c_m", "c_t_sigma", "c_n_sigma", "c_m_sigma"):
        fn = getattr(table, name)
        if qs is None:
            cols[name] = np.asarray(fn(alpha, warn=False), float)
        else:
            cols[name] = np.stack([np.asarray(fn(alpha, np.full_like(alpha, q), warn=False),
                                              float) for q in qs])
    tau = np.unique(table.opening["t_over_t_fill"].to_numpy(float))

    def curve(name: str) -> np.ndarray:
        return np.asarray(table.opening_curve(name, mass_ratio, warn=False), float)

    if mass_ratio is None:
        n, n_sigma = float(table.fill_constant), float(table.fill_constant_sigma)
    else:
        n = float(table.fill_constant_at(mass_ratio, warn=False))
        n_sigma = float(table.fill_constant_sigma_at(mass_ratio, warn=False))
    cx = table.opening_cx
    prov = dict(table.provenance)
    munk = bool(prov.get("includes_munk_moment", prov.get("source") != "synthetic"))
    return AeroData.from_arrays(
        alpha_rad=alpha, dynamic_pressure_pa=qs, t_over_t_fill=tau,
        drag_area_ratio=curve("drag_area_ratio"),
        drag_area_ratio_sigma=curve("drag_area_ratio_sigma"),
        projected_area_ratio=curve("projected_area_ratio"),
        fill_constant=n, fill_constant_sigma=n_sigma, mass_ratio=mass_ratio,
        reference_area_m2=float(table.reference_area_m2),
        reference_length_m=float(table.reference_length_m),
        includes_munk_moment=munk,
        cx=np.stack([cx["mass_ratio"].to_numpy(float), cx["cx"].to_numpy(float),
                     cx["cx_sigma"].to_numpy(float)]),
        source=f"AeroTable ({prov.get('source', '?')})", **cols)


def converter_for(source: Any) -> Callable[[Any], AeroData] | None:
    """The converter for ``source`` when it is an AeroTable, else None."""
    try:
        from ..surrogate import AeroTable
    except ImportError:      # pragma: no cover - the surrogate ships with parafsi
        return None
    return from_aero_table if isinstance(source, AeroTable) else None
