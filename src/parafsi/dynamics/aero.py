"""Aerodynamic data as the descent kernels use it, built from an AeroTable or an analytic model.

The kernels evaluate coefficients on uniform grids (one index computation, no search), so every
source is resampled once, with shape-preserving cubic (PCHIP) interpolation, onto:

* total angle of attack alpha_T in [0, pi] (``N_ALPHA`` points); outside the source's sampled
  range the end values are held (no polynomial extrapolation);
* t / t_fill in [0, tau_max] for the opening model, where tau_max is the source's last point;
  afterwards the ratios keep their last values.

Sign conventions are those of docs/formats.md ("Aerodynamic sign conventions"): C_T > 0 pulls
the canopy away from the confluence point, C_N > 0 pushes it along the lateral component of the
inflow, C_m about the confluence point > 0 turns the canopy axis toward the inflow. The canopy's
apparent mass follows the projected area: m_a(t) / m_a = (A_p(t) / A_p)^(3/2).

The opening-load factor table (C_x versus mass ratio) is kept for reporting only: the
trajectory models the opening through the drag-area growth and the added-mass momentum rate,
and applying C_x on top would count the opening shock twice.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator

from .._exceptions import ParameterError
from .._validation import check_nonnegative, check_positive

__all__ = ["N_ALPHA", "N_TAU", "AeroData", "AnalyticAero", "as_aero_data",
           "register_aero_source"]

#: Points of the uniform alpha_T grid on [0, pi] (0.25 deg spacing).
N_ALPHA = 721
#: Points of the uniform opening grid on [0, tau_max].
N_TAU = 401
_STATIC = ("c_t", "c_n", "c_m", "c_t_sigma", "c_n_sigma", "c_m_sigma")


def _resample(x: NDArray, y: NDArray, grid: NDArray) -> tuple[NDArray, NDArray]:
    """PCHIP through (x, y) on ``grid`` (held outside [x0, xn]); value and derivative."""
    if x.size == 1:
        return np.full_like(grid, y[0]), np.zeros_like(grid)
    f = PchipInterpolator(x, y, extrapolate=False)
    xc = np.clip(grid, x[0], x[-1])
    val = f(xc)
    der = f.derivative()(xc)
    der[(grid < x[0]) | (grid > x[-1])] = 0.0
    return val, der


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class AeroData:
    """Canopy aerodynamics on the kernels' uniform grids (build with a ``from_*`` method).

    Parameters
    ----------
    static : ndarray, shape (n_q, 6, N_ALPHA)
        c_t, c_n, c_m and their 1-sigma on the alpha_T grid, per dynamic-pressure level.
    dynamic_pressure_pa : ndarray, shape (n_q,)
        Dynamic-pressure levels [Pa] (one level: no q dependence).
    opening : ndarray, shape (5, N_TAU)
        Drag-area ratio, its d/dtau, its 1-sigma, apparent-mass ratio and its d/dtau.
    tau_max : float
        Last t / t_fill of the opening curves [-].
    fill_constant : float
        n in t_fill = n D0 / V at line stretch [-].
    fill_constant_sigma : float
        1-sigma of n [-].
    reference_area_m2, reference_length_m : float
        S0 and D0 of the coefficients [m2], [m].
    includes_munk_moment : bool
        True when C_m comes from a steady flow solution (FSI, wind tunnel) and therefore
        contains the potential-flow Munk couple, which the dynamics then subtracts because the
        Kirchhoff terms add it again.
    cx : ndarray, shape (3, k)
        Mass ratio, opening-load factor C_x and its 1-sigma (reporting only).
    source : str
        Where the data came from.
    mass_ratio : float or None, default: None
        Mass ratio R_m [-] at which the opening curves and the fill constant were taken from
        a table that tabulates them against it (None: the source has one set for all).
    """

    static: NDArray[np.float64]
    dynamic_pressure_pa: NDArray[np.float64]
    opening: NDArray[np.float64]
    tau_max: float
    fill_constant: float
    fill_constant_sigma: float
    reference_area_m2: float
    reference_length_m: float
    includes_munk_moment: bool = True
    cx: NDArray[np.float64] = field(default_factory=lambda: np.zeros((3, 0)))
    source: str = ""
    mass_ratio: float | None = None

    def __post_init__(self) -> None:
        if self.static.ndim != 3 or self.static.shape[1:] != (6, N_ALPHA):
            raise ParameterError(f"AeroData: 'static' must have shape (n_q, 6, {N_ALPHA}). "
                                 f"Got {self.static.shape}.")
        if self.dynamic_pressure_pa.shape != (self.static.shape[0],):
            raise ParameterError("AeroData: one dynamic pressure per static level needed. "
                                 f"Got {self.dynamic_pressure_pa.shape} for "
                                 f"{self.static.shape[0]} levels.")
        if self.opening.shape != (5, N_TAU):
            raise ParameterError(f"AeroData: 'opening' must have shape (5, {N_TAU}). "
                                 f"Got {self.opening.shape}.")
        check_positive("AeroData", "tau_max", self.tau_max)
        check_positive("AeroData", "fill_constant", self.fill_constant)
        check_nonnegative("AeroData", "fill_constant_sigma", self.fill_constant_sigma)
        check_positive("AeroData", "reference_area_m2", self.reference_area_m2, unit="m2")
        check_positive("AeroData", "reference_length_m", self.reference_length_m, unit="m")
        for name in ("static", "dynamic_pressure_pa", "opening", "cx"):
            arr = np.ascontiguousarray(getattr(self, name), dtype=float)
            if not np.all(np.isfinite(arr)):
                raise ParameterError(f"AeroData: {name!r} contains non-finite values.")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_arrays(cls, *, alpha_rad: ArrayLike, c_t: ArrayLike, c_n: ArrayLike,
                    c_m: ArrayLike, t_over_t_fill: ArrayLike, drag_area_ratio: ArrayLike,
                    projected_area_ratio: ArrayLike, fill_constant: float,
                    reference_area_m2: float, reference_length_m: float,
                    c_t_sigma: ArrayLike | None = None, c_n_sigma: ArrayLike | None = None,
                    c_m_sigma: ArrayLike | None = None,
                    drag_area_ratio_sigma: ArrayLike | None = None,
                    fill_constant_sigma: float = 0.0,
                    dynamic_pressure_pa: ArrayLike | None = None,
                    includes_munk_moment: bool = True, cx: ArrayLike | None = None,
                    source: str = "arrays", mass_ratio: float | None = None) -> AeroData:
        """Resample tabulated coefficients onto the kernel grids.

        ``alpha_rad`` is 1-D (length m); the static columns are shape (m,) or, with
        ``dynamic_pressure_pa`` (length n_q), shape (n_q, m). Negative angles are dropped
        (the kernels use the total angle of attack, >= 0).
        """
        alpha = np.asarray(alpha_rad, float)
        if alpha.ndim != 1 or alpha.size < 1 or np.any(np.diff(alpha) <= 0):
            raise ParameterError("AeroData: 'alpha_rad' must be 1-D and strictly increasing.")
        keep = alpha >= -1e-12
        if not np.any(keep):
            raise ParameterError("AeroData: 'alpha_rad' has no angle >= 0.")
        qs = np.array([0.0]) if dynamic_pressure_pa is None else np.asarray(
            dynamic_pressure_pa, float).ravel()
        cols = {"c_t": c_t, "c_n": c_n, "c_m": c_m, "c_t_sigma": c_t_sigma,
                "c_n_sigma": c_n_sigma, "c_m_sigma": c_m_sigma}
        grid = np.linspace(0.0, math.pi, N_ALPHA)
        static = np.zeros((qs.size, 6, N_ALPHA))
        for j, name in enumerate(_STATIC):
            raw = cols[name]
            if raw is None:
                continue
            arr = np.asarray(raw, float).reshape(qs.size, alpha.size)
            for i in range(qs.size):
                static[i, j] = _resample(alpha[keep], arr[i, keep], grid)[0]
        tau = np.asarray(t_over_t_fill, float)
        if tau.ndim != 1 or tau.size < 2 or np.any(np.diff(tau) <= 0) or tau[0] < 0:
            raise ParameterError("AeroData: 't_over_t_fill' must be 1-D, >= 0, strictly "
                                 "increasing, with at least 2 points.")
        tgrid = np.linspace(0.0, tau[-1], N_TAU)
        rd, rdd = _resample(tau, np.asarray(drag_area_ratio, float), tgrid)
        rds = (np.zeros(N_TAU) if drag_area_ratio_sigma is None else
               _resample(tau, np.asarray(drag_area_ratio_sigma, float), tgrid)[0])
        rp, rpd = _resample(tau, np.asarray(projected_area_ratio, float), tgrid)
        rp = np.maximum(rp, 0.0)
        ra = rp**1.5
        rad = 1.5 * np.sqrt(rp) * rpd
        cx_arr = np.zeros((3, 0)) if cx is None else np.asarray(cx, float).reshape(3, -1)
        return cls(static=static, dynamic_pressure_pa=qs,
                   opening=np.stack([np.maximum(rd, 0.0), rdd, rds, ra, rad]),
                   tau_max=float(tau[-1]), fill_constant=float(fill_constant),
                   fill_constant_sigma=float(fill_constant_sigma),
                   reference_area_m2=float(reference_area_m2),
                   reference_length_m=float(reference_length_m),
                   includes_munk_moment=includes_munk_moment, cx=cx_arr, source=source,
                   mass_ratio=None if mass_ratio is None else float(mass_ratio))

    @classmethod
    def zero(cls, *, reference_area_m2: float = 1.0, reference_length_m: float = 1.0,
             fill_constant: float = 1.0) -> AeroData:
        """No aerodynamic force or moment at all (energy checks); opening ratios are 1."""
        return cls.from_arrays(alpha_rad=[0.0, math.pi], c_t=[0.0, 0.0], c_n=[0.0, 0.0],
                               c_m=[0.0, 0.0], t_over_t_fill=[0.0, 1.0],
                               drag_area_ratio=[1.0, 1.0], projected_area_ratio=[1.0, 1.0],
                               fill_constant=fill_constant,
                               reference_area_m2=reference_area_m2,
                               reference_length_m=reference_length_m,
                               includes_munk_moment=False, source="zero")

    # -- evaluation (the same interpolation as the kernels, for checks and reports) -----
    def coefficients(self, alpha_rad: ArrayLike, dynamic_pressure_pa: float = 0.0
                     ) -> dict[str, NDArray[np.float64]]:
        """c_t, c_n, c_m and their sigmas at ``alpha_rad`` (linear on the grid)."""
        grid = np.linspace(0.0, math.pi, N_ALPHA)
        a = np.clip(np.asarray(alpha_rad, float), 0.0, math.pi)
        qs = self.dynamic_pressure_pa
        if qs.size == 1:
            block = self.static[0]
        else:
            qc = float(np.clip(dynamic_pressure_pa, qs[0], qs[-1]))
            i = min(int(np.searchsorted(qs, qc, side="right")) - 1, qs.size - 2)
            w = (qc - qs[i]) / (qs[i + 1] - qs[i])
            block = (1 - w) * self.static[i] + w * self.static[i + 1]
        return {name: np.interp(a, grid, block[j]) for j, name in enumerate(_STATIC)}

    @property
    def steady_axial_coefficient(self) -> float:
        """C_T at alpha_T = 0 (first dynamic-pressure level) [-]."""
        return float(self.static[0, 0, 0])

    def opening_ratios(self, t_over_t_fill: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Drag-area and apparent-mass ratios at ``t_over_t_fill`` (held after tau_max)."""
        tgrid = np.linspace(0.0, self.tau_max, N_TAU)
        tau = np.clip(np.asarray(t_over_t_fill, float), 0.0, self.tau_max)
        return {"drag_area_ratio": np.interp(tau, tgrid, self.opening[0]),
                "apparent_mass_ratio": np.interp(tau, tgrid, self.opening[3])}

    def opening_load_factor(self, mass_ratio: float) -> float | None:
        """C_x of the source's table at ``mass_ratio`` (None when the table is empty)."""
        if self.cx.shape[1] == 0:
            return None
        return float(np.interp(mass_ratio, self.cx[0], self.cx[1]))


@dataclass(frozen=True, kw_only=True, slots=True)
class AnalyticAero:
    """Smooth closed-form DGB-like aerodynamics (tests, examples, sensitivity studies).

    ``C_T = c_t0 (1 - c_t_drop sin^2 a)``, ``C_N = c_n_slope sin a cos a`` (statically stable
    trim at a = 0 for ``c_n_slope > 0``), ``C_m = C_N x_cp / D0`` (force acting ``x_cp`` above
    the confluence point), drag-area growth ``tau^j`` to ``tau = 1`` followed by a sine-shaped
    overshoot of height ``overshoot`` lasting ``overshoot_duration`` (in t_fill), projected
    area ``3 tau^2 - 2 tau^3``.

    Parameters
    ----------
    reference_area_m2, reference_length_m : float
        S0, D0 [m2], [m].
    c_t0 : float, default: 0.55
        Axial coefficient at zero incidence [-] (1600 N at 28.6 m/s on S0 = 5.81 m2: the
        seed's steady FSI force with Knacke's DGB C_D0 range 0.52-0.58).
    c_t_drop, c_n_slope : float, default: 0.2, 0.35
        Shape of C_T and C_N [-].
    centre_of_pressure_m : float, default: 3.0
        x_cp above the confluence point [m] (the seed's "pressure centre at the canopy CG").
    c_t_sigma, c_n_sigma, c_m_sigma : float, default: 0.03, 0.02, 0.02
        1-sigma of the coefficients [-].
    growth_exponent : float, default: 2.0
        j of the drag-area growth [-] (Knacke's common default).
    overshoot : float, default: 0.09
        Peak drag-area overshoot (the seed's FSI 1740 N / 1600 N - 1) [-].
    overshoot_duration : float, default: 0.4
        Duration of the overshoot in t_fill [-].
    fill_constant : float, default: 4.94
        n; 0.47 s at 28.6 m/s for D0 = 2.72 m (the seed's airdrop opening time).
    fill_constant_sigma : float, default: 0.25
        1-sigma of n [-] (5 %).
    includes_munk_moment : bool, default: False
        Whether C_m is taken to contain the steady Munk couple.
    """

    reference_area_m2: float
    reference_length_m: float
    c_t0: float = 0.55
    c_t_drop: float = 0.2
    c_n_slope: float = 0.35
    centre_of_pressure_m: float = 3.0
    c_t_sigma: float = 0.03
    c_n_sigma: float = 0.02
    c_m_sigma: float = 0.02
    growth_exponent: float = 2.0
    overshoot: float = 0.09
    overshoot_duration: float = 0.4
    fill_constant: float = 4.94
    fill_constant_sigma: float = 0.25
    includes_munk_moment: bool = False

    def static(self, alpha_rad: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Coefficients at ``alpha_rad``."""
        a = np.asarray(alpha_rad, float)
        c_n = self.c_n_slope * np.sin(a) * np.cos(a)
        ones = np.ones_like(a)
        return {"c_t": self.c_t0 * (1.0 - self.c_t_drop * np.sin(a) ** 2), "c_n": c_n,
                "c_m": c_n * self.centre_of_pressure_m / self.reference_length_m,
                "c_t_sigma": self.c_t_sigma * ones, "c_n_sigma": self.c_n_sigma * ones,
                "c_m_sigma": self.c_m_sigma * ones}

    def opening(self, t_over_t_fill: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Drag-area and projected-area ratios at ``t_over_t_fill``."""
        tau = np.asarray(t_over_t_fill, float)
        t1 = np.clip(tau, 0.0, 1.0)
        s = np.clip((tau - 1.0) / self.overshoot_duration, 0.0, 1.0)
        drag = t1**self.growth_exponent + self.overshoot * np.sin(np.pi * s) ** 2
        return {"drag_area_ratio": drag, "drag_area_ratio_sigma": 0.05 * drag,
                "projected_area_ratio": 3 * t1**2 - 2 * t1**3}

    def tabulate(self) -> AeroData:
        """Sample onto the kernel grids."""
        alpha = np.linspace(0.0, math.pi, 181)
        st = self.static(alpha)
        tau = np.linspace(0.0, 1.0 + self.overshoot_duration, 141)
        op = self.opening(tau)
        return AeroData.from_arrays(
            alpha_rad=alpha, t_over_t_fill=tau, fill_constant=self.fill_constant,
            fill_constant_sigma=self.fill_constant_sigma,
            reference_area_m2=self.reference_area_m2,
            reference_length_m=self.reference_length_m,
            includes_munk_moment=self.includes_munk_moment, source="analytic", **st, **op)


#: type -> converter to AeroData (the AeroTable adapter registers itself lazily).
_SOURCES: dict[type, Callable[[Any], AeroData]] = {
    AeroData: lambda d: d,
    AnalyticAero: AnalyticAero.tabulate,
}


# ------------------------------------------------------------------------------------------
# AeroTable -> AeroData (the dynamics reads tables only through parafsi.surrogate.AeroTable)

#: Samples of the table's interpolation on [0, pi] before the kernels' resampling.
_N_SAMPLE = 361


def table_mass_ratio(table: Any, payload_mass_kg: float, density_kg_m3: float) -> float:
    """R_m = rho (C_D S0)^1.5 / m of a descent under ``table`` [-].

    C_D S0 is the table's steady axial drag area C_T(0) S0 (at the lowest tabulated dynamic
    pressure for a q-dependent table), the definition the post-processor uses for the runs
    (summary column ``mass_ratio``).

    Parameters
    ----------
    table : AeroTable
        The aerodynamic table.
    payload_mass_kg : float
        Payload mass m [kg].
    density_kg_m3 : float
        Air density rho [kg/m3].

    Returns
    -------
    float
    """
    q = None
    if table.has_dynamic_pressure_axis:
        q = float(table.static["dynamic_pressure_pa"].min())
    cds = float(table.c_t(0.0, q, warn=False)) * float(table.reference_area_m2)
    return float(density_kg_m3) * cds**1.5 / float(payload_mass_kg)


def _from_aero_table(table: Any, mass_ratio: float | None = None) -> AeroData:
    """Convert a :class:`parafsi.surrogate.AeroTable` to the kernels' AeroData.

    The static coefficients are sampled with the table's own (PCHIP) interpolation, without
    extrapolation warnings: beyond the sampled range the table's fitted extrapolation and its
    grown sigma are used as the table defines them, and beyond the grid its end values.

    ``mass_ratio`` [-] selects the opening curves and the fill constant (with its 1-sigma)
    of a table that tabulates them against the mass ratio; None takes the table's summary
    (mean over its mass-ratio nodes).

    ``includes_munk_moment`` is read from the provenance key of that name when present; by
    default tables of FSI/solver runs (source embedded, lsdyna, mixed) contain it and
    synthetic tables do not.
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


def _table_converter(source: Any) -> Callable[[Any], AeroData] | None:
    """The converter for ``source`` when it is an AeroTable, else None."""
    from ..surrogate import AeroTable  # only when a table is used: importing dynamics stays light

    return _from_aero_table if isinstance(source, AeroTable) else None


def register_aero_source(kind: type, converter: Callable[[Any], AeroData]) -> None:
    """Teach :func:`as_aero_data` a new source type.

    Parameters
    ----------
    kind : type
        The source class; instances of it (and of its subclasses) are converted. A second
        registration of the same class replaces the first converter.
    converter : callable
        ``converter(source) -> AeroData``.
    """
    _SOURCES[kind] = converter


def as_aero_data(source: Any, mass_ratio: float | None = None) -> AeroData:
    """Convert an AeroTable, an :class:`AnalyticAero` or an :class:`AeroData` to AeroData.

    Parameters
    ----------
    source : AeroTable, AnalyticAero, AeroData or a registered type
        The canopy aerodynamics; an AeroData is returned as is, other types go through
        their converter (:func:`register_aero_source`).
    mass_ratio : float or None, default: None
        Mass ratio R_m [-] of the descent: an AeroTable's opening curves and fill constant
        are taken there (other sources have one set for every mass ratio).

    Raises
    ------
    ParameterError
        ``source`` is of no known type.
    """
    for kind, conv in _SOURCES.items():
        if isinstance(source, kind):
            return conv(source)
    conv = _table_converter(source)
    if conv is not None:
        return conv(source, mass_ratio)
    raise ParameterError(
        f"Unknown aerodynamic source {type(source).__name__!r}: expected a "
        "parafsi.surrogate.AeroTable, an AnalyticAero or an AeroData.")
