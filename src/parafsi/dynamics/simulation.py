"""Adaptive descent simulation: release -> free fall -> line stretch -> inflation -> impact.

:class:`DescentSimulation` chains ``solve_ivp`` segments (one per stage, each ended by a
terminal event or a stage time) over the compiled derivative of :mod:`._kernels`; loads,
angles and energies come from :meth:`DescentResult.diagnostics` after the solve.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from .._exceptions import ParameterError, SimulationError
from .._validation import check_choice, check_positive
from . import _kernels as kn
from .aero import AeroData, as_aero_data
from .atmosphere import Atmosphere, UniformAtmosphere
from .geodesy import LocalFrame
from .parameters import DelayTrigger, DescentSystem, Release
from .state import (
    I_QS,
    I_QW,
    I_WS,
    I_WW,
    LABELS,
    MODEL_6DOF,
    MODEL_9DOF,
    MODEL_FIXED_HINGE,
    N_PAR,
    N_STATE,
    P_ATM_A,
    P_ATM_E,
    P_CDA_AX,
    P_CDA_CR,
    P_D0,
    P_FILL_N,
    P_G,
    P_HW,
    P_IS_A,
    P_IS_T,
    P_IW_A,
    P_IW_T,
    P_JA_A,
    P_JA_T,
    P_LS,
    P_LW,
    P_MA_AX,
    P_MA_LAT,
    P_MODEL,
    P_MS,
    P_MUNK,
    P_MW,
    P_QGAIN,
    P_RHO_G,
    P_RW,
    P_S0,
    P_T_FILL,
    P_TAU_MAX,
    P_TURB_DH,
    P_Z0,
    P_ZA,
    P_ZC,
)
from .wind import PerturbationField, WindProfile

__all__ = [
    "MODELS",
    "DescentResult",
    "DescentSimulation",
    "Impact",
    "KernelInputs",
    "SolverSettings",
    "build_inputs",
    "descent_mass_ratio",
    "initial_state",
    "predict_impact",
    "system_energy",
]

#: Model name -> (kernel kind, 9-DOF variant). "9dof_fixed_hinge" holds the confluence point
#: fixed in space (wind-tunnel / tethered configuration; used for the pendulum check).
MODELS: dict[str, tuple[int, int]] = {
    "9dof": (kn.KIND_9DOF, MODEL_9DOF),
    "6dof": (kn.KIND_9DOF, MODEL_6DOF),
    "3dof": (kn.KIND_3DOF, MODEL_9DOF),
    "9dof_fixed_hinge": (kn.KIND_9DOF, MODEL_FIXED_HINGE),
}
#: Quaternion norm-restoring gain [1/s]: pulls |q| back to 1 without touching the attitude
#: (the rotation matrices use q/|q|, so the physics never sees the norm).
QUATERNION_GAIN_1_S = 1.0
#: Relative mismatch of the table's and the case's S0 above which a warning is issued [-].
_S0_MISMATCH = 0.01


@dataclass(frozen=True, kw_only=True, slots=True)
class SolverSettings:
    """Numerical settings of the adaptive integration.

    Parameters
    ----------
    method : str, default: "DOP853"
        A ``scipy.integrate.solve_ivp`` method.
    rtol, atol : float, default: 1e-9
        Tolerances; the impact point changes by < 1 mm between 1e-7 and 1e-11
        (tests/dynamics/test_simulation.py).
    max_step_s : float, default: 0.05
        Largest step [s] (keeps short stage features such as the opening resolved).
    t_max_s : float, default: 600.0
        Give up when no impact happened by then [s].
    """

    method: str = "DOP853"
    rtol: float = 1e-9
    atol: float = 1e-9
    max_step_s: float = 0.05
    t_max_s: float = 600.0

    def __post_init__(self) -> None:
        check_positive("SolverSettings", "rtol", self.rtol)
        check_positive("SolverSettings", "atol", self.atol)
        check_positive("SolverSettings", "max_step_s", self.max_step_s, unit="s")
        check_positive("SolverSettings", "t_max_s", self.t_max_s, unit="s")


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class KernelInputs:
    """Everything the compiled kernels read, for one sample (``par``) or a batch.

    Built by :func:`build_inputs`; the Monte Carlo copies ``par`` into one row per sample
    for its batch kernel.

    Parameters
    ----------
    kind : int
        Kernel family: ``_kernels.KIND_9DOF`` (0; the 9-DOF, 6-DOF and fixed-hinge models,
        told apart by ``par[P_MODEL]``) or ``_kernels.KIND_3DOF`` (3).
    par : ndarray, shape (N_PAR,)
        Packed scalar parameters (masses, inertias, lengths, reference area, atmosphere,
        fill constant, ...), SI, at the indices ``P_*`` of :mod:`parafsi.dynamics.state`.
    aero : AeroData
        Canopy aerodynamics on the kernels' grids.
    wind_h : ndarray, shape (L,)
        Altitudes of the wind profile's levels above ground [m].
    wind_ne : ndarray, shape (2, L)
        Wind velocity (north, east) at those levels [m/s].
    turb : ndarray, shape (3, n_grid)
        Wind perturbation (north, east, down) on the grid of step ``par[P_TURB_DH]`` from
        the ground [m/s] (one sample of a :class:`~parafsi.dynamics.wind.PerturbationField`).
    fill_constant_origin : str, default: ""
        Where ``par[P_FILL_N]`` came from: the table at the descent's mass ratio, the
        source's single value, or the case file's explicit override.
    """

    kind: int
    par: NDArray[np.float64]
    aero: AeroData
    wind_h: NDArray[np.float64]
    wind_ne: NDArray[np.float64]
    turb: NDArray[np.float64]
    fill_constant_origin: str = ""

    def deriv(self, stage: int, t: float, y: NDArray, par: NDArray | None = None
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Derivative and joint force (NED) [N] at (t, y)."""
        dy = np.empty(N_STATE)
        a = np.empty((12, 12))
        b = np.empty(12)
        fc = kn.deriv(stage, self.kind, t, np.ascontiguousarray(y, float),
                      self.par if par is None else par, self.aero.static,
                      self.aero.dynamic_pressure_pa, self.aero.opening, self.wind_h,
                      self.wind_ne, self.turb, dy, a, b)
        return dy, np.array(fc)


def build_inputs(system: DescentSystem, aero: Any, *, wind: WindProfile | None = None,
                 atmosphere: Atmosphere | UniformAtmosphere | None = None,
                 model: str = "9dof", perturbation: PerturbationField | None = None
                 ) -> KernelInputs:
    """Pack the system, aerodynamics and environment into the kernels' arrays.

    Warns when the aerodynamic data's reference area differs from the canopy's S0 by more
    than 1 % (the data's value is used).

    Parameters
    ----------
    system : DescentSystem
        Canopy, payload, gravity, trigger and (optionally) fill constant.
    aero : AeroTable, AnalyticAero or AeroData
        Canopy aerodynamics (converted by :func:`~parafsi.dynamics.aero.as_aero_data`).
    wind : WindProfile, optional
        Mean wind; calm when omitted.
    atmosphere : Atmosphere or UniformAtmosphere, optional
        ISA at sea-level ground conditions when omitted.
    model : {"9dof", "6dof", "3dof", "9dof_fixed_hinge"}, default: "9dof"
        Equations of motion (a key of :data:`MODELS`).
    perturbation : PerturbationField, optional
        Wind perturbation, first sample used (e.g. Dryden turbulence); none when omitted.

    Returns
    -------
    KernelInputs
    """
    check_choice("build_inputs", "model", model, MODELS)
    wind = WindProfile.calm() if wind is None else wind
    atmosphere = Atmosphere() if atmosphere is None else atmosphere
    data = as_aero_data(aero, descent_mass_ratio(system, aero, atmosphere))
    cp, pp = system.canopy, system.payload
    if abs(data.reference_area_m2 / cp.reference_area_m2 - 1.0) > _S0_MISMATCH:
        warnings.warn(
            f"The aerodynamic table's reference area ({data.reference_area_m2:.4g} m2) differs "
            f"from the canopy's S0 ({cp.reference_area_m2:.4g} m2) by more than "
            f"{_S0_MISMATCH:.0%}; the table's value is used with its coefficients.",
            stacklevel=2)
    kind, variant = MODELS[model]
    par = np.zeros(N_PAR)
    par[P_MS] = cp.mass_kg
    par[P_IS_T], par[P_IS_A] = cp.inertia_kg_m2
    par[P_LS] = cp.cg_to_hinge_m
    par[P_ZC] = cp.cg_to_apparent_centre_m
    par[P_ZA] = cp.cg_to_aero_point_m
    r0 = cp.inflated_radius_m
    par[P_MA_AX] = cp.apparent_mass_axial_coefficient * r0**3
    par[P_MA_LAT] = cp.apparent_mass_lateral_coefficient * r0**3
    par[P_JA_T] = cp.apparent_inertia_coefficient * r0**5
    par[P_JA_A] = 0.0
    par[P_MW] = pp.mass_kg
    par[P_IW_T], par[P_IW_A] = pp.inertia_kg_m2
    par[P_LW] = pp.cg_to_hinge_m
    par[P_HW] = pp.height_m
    par[P_RW] = pp.radius_m
    par[P_S0] = data.reference_area_m2
    par[P_D0] = data.reference_length_m
    if pp.aero:
        par[P_CDA_AX] = pp.axial_drag_coefficient * math.pi * pp.radius_m**2
        par[P_CDA_CR] = pp.crossflow_drag_coefficient * 2.0 * pp.radius_m * pp.height_m
    par[P_G] = system.gravity_m_s2
    par[P_RHO_G], par[P_ATM_A], par[P_ATM_E] = atmosphere.coefficients()
    par[P_Z0] = wind.roughness_length_m
    par[P_TAU_MAX] = data.tau_max
    par[P_FILL_N] = data.fill_constant if system.fill_constant is None \
        else system.fill_constant
    if system.fill_constant is not None:
        origin = (f"explicit override n = {system.fill_constant:.4g} (case file "
                  f"descent.fill_constant; the table gives {data.fill_constant:.4g})")
    elif data.mass_ratio is not None:
        origin = (f"table at the descent's mass ratio R_m = {data.mass_ratio:.4g}: "
                  f"n = {data.fill_constant:.4g}")
    else:
        origin = f"{data.source or 'aerodynamic data'}: n = {data.fill_constant:.4g}"
    par[P_MUNK] = 1.0 if data.includes_munk_moment else 0.0
    par[P_MODEL] = variant
    par[P_QGAIN] = QUATERNION_GAIN_1_S
    pert = PerturbationField.zeros() if perturbation is None else perturbation
    par[P_TURB_DH] = pert.step_m
    wind_h, wind_ne = wind.kernel_arrays()
    return KernelInputs(kind=kind, par=par, aero=data, wind_h=wind_h, wind_ne=wind_ne,
                        turb=np.ascontiguousarray(pert.values[0]), fill_constant_origin=origin)


def descent_mass_ratio(system: DescentSystem, aero: Any,
                       atmosphere: Atmosphere | UniformAtmosphere | None = None
                       ) -> float | None:
    """Mass ratio R_m = rho (C_D S0)^1.5 / m of the descent, or None for a source without
    a mass-ratio axis (AeroData, AnalyticAero).

    Parameters
    ----------
    system : DescentSystem
        The payload mass m [kg].
    aero : AeroTable, AnalyticAero or AeroData
        For an AeroTable, C_D S0 = C_T(0) S0 of the table.
    atmosphere : Atmosphere or UniformAtmosphere, optional
        rho is its ground density [kg/m3] (ISA sea level when omitted); over a few hundred
        metres of descent it changes R_m by a few per cent.

    Returns
    -------
    float or None
    """
    from .aero import _table_converter, table_mass_ratio

    if _table_converter(aero) is None:
        return None
    atmosphere = Atmosphere() if atmosphere is None else atmosphere
    rho = float(atmosphere.density(0.0))
    return table_mass_ratio(aero, system.payload.mass_kg, rho)


def initial_state(release: Release) -> NDArray[np.float64]:
    """State at release in the NED frame whose origin is the release point's ground
    projection: hinge at (0, 0, -h), both bodies hanging vertically, yawed by the heading.

    Parameters
    ----------
    release : Release
        Height, ground velocity and heading at release (the latitude and longitude only
        place the frame).

    Returns
    -------
    ndarray, shape (N_STATE,)
        Columns :data:`~parafsi.dynamics.state.LABELS`; angular velocities zero.
    """
    y = np.zeros(N_STATE)
    y[2] = -release.height_m
    y[3:6] = release.velocity_ned_m_s
    half = 0.5 * release.heading_rad
    q = (math.cos(half), 0.0, 0.0, math.sin(half))
    y[I_QW:I_QW + 4] = q
    y[I_QS:I_QS + 4] = q
    return y


@dataclass(frozen=True, kw_only=True, slots=True)
class Impact:
    """Ground impact of the payload's lowest point.

    Attributes
    ----------
    time_s : float
        Time after release [s].
    position_ned_m : ndarray, shape (3,)
        Hinge position at impact in the release frame (origin under the release point) [m].
    latitude_deg, longitude_deg : float
        Geodetic position of the impact (the hinge's ground projection) [deg].
    velocity_ned_m_s : ndarray, shape (3,)
        Hinge velocity at impact [m/s].
    line_stretch_time_s : float
        Time of line stretch [s] (nan when the payload hit the ground first).
    line_stretch_speed_m_s : float
        Air-relative speed at line stretch [m/s].
    """

    time_s: float
    position_ned_m: NDArray[np.float64]
    latitude_deg: float
    longitude_deg: float
    velocity_ned_m_s: NDArray[np.float64]
    line_stretch_time_s: float = math.nan
    line_stretch_speed_m_s: float = math.nan

    @property
    def north_m(self) -> float:
        """North of the release point [m]."""
        return float(self.position_ned_m[0])

    @property
    def east_m(self) -> float:
        """East of the release point [m]."""
        return float(self.position_ned_m[1])

    @property
    def speed_m_s(self) -> float:
        """Impact speed [m/s]."""
        return float(np.linalg.norm(self.velocity_ned_m_s))


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class DescentResult:
    """Trajectory of one descent (all stages on one time base) and its impact.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Times [s].
    y : ndarray, shape (n, 20)
        States (columns :data:`~parafsi.dynamics.state.LABELS`).
    stage : ndarray of int, shape (n,)
        0 free fall, 1 canopy.
    impact : Impact
    line_stretch_time_s, full_open_time_s : float
        Stage boundaries [s].
    inputs : KernelInputs
        The packed inputs (the canopy-stage parameters as set at line stretch).
    labels : tuple of str, default: LABELS
        Names of the columns of ``y`` (:data:`~parafsi.dynamics.state.LABELS`).
    """

    t_s: NDArray[np.float64]
    y: NDArray[np.float64]
    stage: NDArray[np.int64]
    impact: Impact
    line_stretch_time_s: float
    full_open_time_s: float
    inputs: KernelInputs
    labels: tuple[str, ...] = field(default=LABELS)

    def diagnostics(self) -> dict[str, NDArray[np.float64]]:
        """Loads and angles at every output time (computed after the solve).

        Keys: ``riser_force_n`` (|F_c|), ``joint_force_ned_n`` (n, 3), ``canopy_tilt_rad``,
        ``payload_tilt_rad`` (axis angle from the vertical), ``height_m`` (hinge),
        ``lowest_point_height_m``.
        """
        n = self.t_s.size
        fc = np.zeros((n, 3))
        low = np.empty(n)
        for i in range(n):
            _, fc[i] = self.inputs.deriv(int(self.stage[i]), float(self.t_s[i]), self.y[i])
            low[i] = kn.lowest_point_height(np.ascontiguousarray(self.y[i]), self.inputs.par)
        return {"joint_force_ned_n": fc, "riser_force_n": np.linalg.norm(fc, axis=1),
                "canopy_tilt_rad": _tilt(self.y[:, I_QS:I_QS + 4]),
                "payload_tilt_rad": _tilt(self.y[:, I_QW:I_QW + 4]),
                "height_m": -self.y[:, 2], "lowest_point_height_m": low}


def _rot(q: NDArray) -> NDArray[np.float64]:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def system_energy(inputs: KernelInputs, t: float, y: ArrayLike) -> float:
    """Kinetic energy of both bodies and of the apparent (fluid) mass plus the bodies'
    potential energy [J], with the wind and density at the canopy CG (no aerodynamics).

    Conserved by the 9-DOF equations without aerodynamics in calm air of uniform density,
    the energy check of docs/validation.md.

    Parameters
    ----------
    inputs : KernelInputs
        The packed system (masses, inertias, lengths, atmosphere, wind, opening).
    t : float
        Time after release [s]; sets the opening stage of the apparent mass.
    y : array_like, shape (N_STATE,)
        The state (columns :data:`~parafsi.dynamics.state.LABELS`).
    """
    y = np.asarray(y, float)
    par = inputs.par
    rs, rw = _rot(y[I_QS:I_QS + 4]), _rot(y[I_QW:I_QW + 4])
    ws, ww = y[I_WS:I_WS + 3], y[I_WW:I_WW + 3]
    rho_s, rho_w = np.array([0, 0, par[P_LS]]), np.array([0, 0, -par[P_LW]])
    rho_c = np.array([0, 0, par[P_ZC]])
    vs = y[3:6] - rs @ np.cross(ws, rho_s)
    vw = y[3:6] - rw @ np.cross(ww, rho_w)
    xs, xw = y[0:3] - rs @ rho_s, y[0:3] - rw @ rho_w
    h_air = -(xs + rs @ np.array([0, 0, par[P_ZA]]))[2]       # the air at the cap's centroid
    rho_air, _ = kn.density(h_air, par)
    _, ra, _ = kn.opening_at(t, par, inputs.aero.opening)
    wind = np.array(kn.wind_at(h_air, inputs.wind_h, inputs.wind_ne, inputs.turb, par))
    uc = rs.T @ (vs - wind) + np.cross(ws, rho_c)
    amass = rho_air * ra * np.array([par[P_MA_LAT], par[P_MA_LAT], par[P_MA_AX]])
    jc = rho_air * ra * np.array([par[P_JA_T], par[P_JA_T], par[P_JA_A]])
    i_s = np.array([par[P_IS_T], par[P_IS_T], par[P_IS_A]])
    i_w = np.array([par[P_IW_T], par[P_IW_T], par[P_IW_A]])
    kinetic = 0.5 * (par[P_MS] * vs @ vs + ws @ (i_s * ws) + uc @ (amass * uc)
                     + ws @ (jc * ws) + par[P_MW] * vw @ vw + ww @ (i_w * ww))
    potential = -par[P_G] * (par[P_MS] * xs[2] + par[P_MW] * xw[2])
    return float(kinetic + potential)


def _tilt(q: NDArray) -> NDArray[np.float64]:
    """Angle between a body z axis and NED down [rad]."""
    qn = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y = qn[:, 1], qn[:, 2]
    return np.arccos(np.clip(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0))


def _ground_event(inputs: KernelInputs, par: NDArray):
    def ev(t, y):
        return kn.lowest_point_height(y, par)
    ev.terminal = True
    ev.direction = -1
    return ev


def _static_line_event(release: Release, length_m: float):
    anchor = np.concatenate([[0.0, 0.0, -release.height_m], release.velocity_ned_m_s])

    def ev(t, y):
        return -kn.static_line_gap(t, y, anchor, length_m)
    ev.terminal = True
    ev.direction = -1
    return ev


class DescentSimulation:
    """One deterministic descent with adaptive integration (cheap to build; :meth:`run`
    does the work).

    Parameters
    ----------
    system : DescentSystem
    aero : AeroTable, AnalyticAero or AeroData
    wind : WindProfile, optional
        Calm when omitted.
    atmosphere : Atmosphere or UniformAtmosphere, optional
        ISA at sea-level ground conditions when omitted.
    model : {"9dof", "6dof", "3dof", "9dof_fixed_hinge"}, default: "9dof"
    settings : SolverSettings, optional
    perturbation : PerturbationField, optional
        Wind perturbation (first sample used), e.g. Dryden turbulence.
    """

    def __init__(self, system: DescentSystem, aero: Any, *, wind: WindProfile | None = None,
                 atmosphere: Atmosphere | UniformAtmosphere | None = None,
                 model: str = "9dof", settings: SolverSettings | None = None,
                 perturbation: PerturbationField | None = None) -> None:
        self.system = system
        self.settings = SolverSettings() if settings is None else settings
        self.inputs = build_inputs(system, aero, wind=wind, atmosphere=atmosphere,
                                   model=model, perturbation=perturbation)

    def _solve(self, stage: int, t0: float, t1: float, y0: NDArray, par: NDArray,
               events: list) -> Any:
        inp, s = self.inputs, self.settings
        a = np.empty((12, 12))
        b = np.empty(12)
        st, aq, op = inp.aero.static, inp.aero.dynamic_pressure_pa, inp.aero.opening

        def fun(t, y):
            dy = np.empty(N_STATE)
            kn.deriv(stage, inp.kind, t, y, par, st, aq, op, inp.wind_h, inp.wind_ne,
                     inp.turb, dy, a, b)
            return dy

        sol = solve_ivp(fun, (t0, t1), y0, method=s.method, rtol=s.rtol, atol=s.atol,
                        max_step=s.max_step_s, events=events or None)
        if not sol.success:
            raise SimulationError(f"Descent integration failed at t={sol.t[-1]:.3f} s "
                                  f"(stage {stage}): {sol.message}")
        if not np.all(np.isfinite(sol.y[:, -1])):
            raise SimulationError(f"Descent integration produced non-finite states at "
                                  f"t={sol.t[-1]:.3f} s (stage {stage}).")
        return sol

    def integrate(self, y0: ArrayLike, t_span: tuple[float, float], *, stage: int = 1,
                  par: NDArray | None = None, t_eval: ArrayLike | None = None) -> Any:
        """Integrate one stage from an arbitrary state without events (analytic checks).

        Returns the ``solve_ivp`` solution (dense output on).
        """
        inp, s = self.inputs, self.settings
        p = inp.par.copy() if par is None else np.asarray(par, float)
        a = np.empty((12, 12))
        b = np.empty(12)

        def fun(t, y):
            dy = np.empty(N_STATE)
            kn.deriv(stage, inp.kind, t, y, p, inp.aero.static, inp.aero.dynamic_pressure_pa,
                     inp.aero.opening, inp.wind_h, inp.wind_ne, inp.turb, dy, a, b)
            return dy

        sol = solve_ivp(fun, t_span, np.asarray(y0, float), method=s.method, rtol=s.rtol,
                        atol=s.atol, max_step=s.max_step_s, t_eval=t_eval, dense_output=True)
        if not sol.success:
            raise SimulationError(f"Integration failed at t={sol.t[-1]:.3f} s: {sol.message}")
        return sol

    def run(self, release: Release) -> DescentResult:
        """Simulate from release to the impact of the payload's lowest point."""
        self.system.check_release(release)
        inp, s = self.inputs, self.settings
        par = inp.par.copy()
        y0 = initial_state(release)
        ground = _ground_event(inp, par)
        trig = self.system.trigger
        ts, ys, stages = [], [], []
        if isinstance(trig, DelayTrigger):
            t_end = min(trig.delay_s, s.t_max_s)
            events = [ground]
        else:
            t_end = s.t_max_s
            events = [ground, _static_line_event(release, trig.length_m)]
        t, y = 0.0, y0
        stretched = False
        if t_end > 0.0:
            sol = self._solve(kn.STAGE_FREE_FALL, 0.0, t_end, y0, par, events)
            ts.append(sol.t)
            ys.append(sol.y.T)
            stages.append(np.zeros(sol.t.size, int))
            t, y = float(sol.t[-1]), sol.y[:, -1].copy()
            hit = sol.t_events[0].size > 0
            if isinstance(trig, DelayTrigger):
                stretched = not hit and t >= trig.delay_s - 1e-12
            else:
                stretched = sol.t_events[1].size > 0
        else:
            stretched = isinstance(trig, DelayTrigger)
            ts.append(np.array([0.0]))
            ys.append(y0[None, :])
            stages.append(np.zeros(1, int))
        t_ls = t_full = math.nan
        v_ls = math.nan
        if stretched:
            y = np.ascontiguousarray(y)
            v_ls = kn.start_canopy(t, y, par, inp.kind, inp.wind_h, inp.wind_ne, inp.turb)
            t_ls = t
            t_full = t + par[P_TAU_MAX] * par[P_T_FILL]
            for t1 in (t_full, s.t_max_s):
                if t1 <= t:
                    continue
                sol = self._solve(kn.STAGE_CANOPY, t, t1, y, par, [ground])
                ts.append(sol.t)
                ys.append(sol.y.T)
                stages.append(np.ones(sol.t.size, int))
                t, y = float(sol.t[-1]), sol.y[:, -1].copy()
                if sol.t_events[0].size:
                    break
            else:
                raise SimulationError(
                    f"No ground impact within t_max_s = {s.t_max_s} s (height of the lowest "
                    f"point {kn.lowest_point_height(y, par):.2f} m); raise "
                    "SolverSettings.t_max_s.")
        elif not (ts and kn.lowest_point_height(np.ascontiguousarray(y), par) <= 1e-6):
            raise SimulationError(f"No line stretch and no impact within t_max_s = "
                                  f"{s.t_max_s} s.")
        frame = LocalFrame(latitude_deg=release.latitude_deg,
                           longitude_deg=release.longitude_deg)
        lat, lon = frame.to_geodetic(y[0], y[1])
        impact = Impact(time_s=t, position_ned_m=y[0:3].copy(), latitude_deg=float(lat),
                        longitude_deg=float(lon), velocity_ned_m_s=y[3:6].copy(),
                        line_stretch_time_s=t_ls, line_stretch_speed_m_s=v_ls)
        return DescentResult(t_s=np.concatenate(ts), y=np.concatenate(ys),
                             stage=np.concatenate(stages), impact=impact,
                             line_stretch_time_s=t_ls, full_open_time_s=t_full,
                             inputs=replace(inp, par=par))


def predict_impact(release: Release, wind: WindProfile, table: Any, system: DescentSystem,
                   *, atmosphere: Atmosphere | UniformAtmosphere | None = None,
                   model: str = "9dof", settings: SolverSettings | None = None) -> Impact:
    """Deterministic impact point of one release (adaptive integration).

    Parameters
    ----------
    release : Release
        GPS fix, height above ground and velocity at release.
    wind : WindProfile
    table : AeroTable, AnalyticAero or AeroData
        Canopy aerodynamics (an AeroTable as read by ``parafsi.surrogate.AeroTable.read``).
    system : DescentSystem
    atmosphere : Atmosphere, optional
        ISA through the measured ground pressure and temperature.
    model : {"9dof", "6dof", "3dof"}, default: "9dof"
    settings : SolverSettings, optional

    Returns
    -------
    Impact

    Examples
    --------
    >>> from parafsi.dynamics import (AnalyticAero, DescentSystem, Release, WindProfile,
    ...                               predict_impact)
    >>> from parafsi.config import CaseConfig
    >>> cfg = CaseConfig()
    >>> system = DescentSystem.from_case(cfg)
    >>> aero = AnalyticAero(reference_area_m2=cfg.reference_area_m2, reference_length_m=2.72)
    >>> imp = predict_impact(Release(latitude_deg=40.0, longitude_deg=116.0, height_m=146.0),
    ...                      WindProfile.calm(), aero, system)
    >>> abs(imp.north_m) < 1e-6
    True
    """
    if model not in MODELS or model == "9dof_fixed_hinge":
        raise ParameterError(f"predict_impact: 'model' must be one of: 3dof, 6dof, 9dof. "
                             f"Got {model!r} instead.")
    sim = DescentSimulation(system, table, wind=wind, atmosphere=atmosphere, model=model,
                            settings=settings)
    return sim.run(release).impact
