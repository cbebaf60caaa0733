"""The embedded DGB inflation model: pure right-hand side, integration, diagnostics.

State (docs/solvers.md, section "Model equations")::

    s     fill progress: travelled air distance / filling distance n D0        [-]
    x     projected-radius ratio R(t) / (Dp/2), the canopy shape               [-]
    xd    dx/dt                                                                [1/s]
    c     drag-area ratio (C_D S)(t) / (Cd0 S0), the pressure build-up          [-]
    cd    dc/dt                                                                [1/s]
    wx, wz  canopy/payload velocity relative to the undisturbed air, deck axes  [m/s]

Equations (V = |w|, a = angle of the inflow -w from +Z, positive toward +X)::

    ds/dt  = V / (n D0)                      (x k_ff for finite mass)
    x_t(s) = sqrt(a0 + (1 - a0) min(s, 1)^j)
    x''    = w_s^2 (x_t - x) - 2 z_s w_s x',     w_s = 2 pi St_s V / Dp
    c''    = w_p^2 (x^2 - c) - 2 z_p w_p c',     w_p = 2 pi St_p V / Dp
    m_a(t) = m_a,s max(c, 0)^(3/2)             (axial; lateral x 1.70/4.49)
    F_qs   = q S0 c (C_N(a), C_T(a))            (x, z components)
    finite mass:  (M + m_a) w' = M g + F_qs + F_pay - m_a' w   (per axis, g = (0, -g))
    infinite mass: w' = 0, w = -V (sin a, cos a)

The fluid force on the canopy is ``F_qs - d(m_a w)/dt``; the line force is that force for
infinite mass (the canopy is held at rest), and ``m_p w' - m_p g - F_pay`` (the force the
lines put on the payload) for finite mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from types import SimpleNamespace
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from ..._exceptions import ParameterError, SimulationError
from ..._validation import check_positive
from ._aero import LATERAL_TO_AXIAL_ADDED_MASS
from ._params import EmbeddedSettings, InflationParameters

__all__ = ["LABELS", "N_STATE", "InflationHistory", "InflationModelError", "rhs", "simulate"]

# --- state layout: the only place indices are written ------------------------------------
S, X, XD, C, CD, WX, WZ = range(7)
N_STATE = 7
LABELS = ("fill_progress", "radius_ratio", "radius_ratio_rate_1_s", "drag_area_ratio",
          "drag_area_ratio_rate_1_s", "velocity_x_m_s", "velocity_z_m_s")

#: Name of the model in result files.
MODEL_NAME = "parafsi-embedded-dgb"
#: Version of the model equations (bumped whenever they change).
MODEL_VERSION = 1

_TWO_PI = 2.0 * math.pi


class _Coefficients(NamedTuple):
    """Constants of one run, precomputed from InflationParameters (floats only: fast RHS)."""

    finite: bool
    a0: float
    j: float
    fill_distance_m: float
    dp_m: float
    st_shape: float
    z_shape: float
    st_pressure: float
    z_pressure: float
    rho: float
    s0_m2: float
    cd0: float
    kn: float
    ma_axial_kg: float
    ma_lateral_kg: float
    system_mass_kg: float
    payload_mass_kg: float
    g: float
    payload_cda_m2: float


def _coefficients(p: InflationParameters) -> _Coefficients:
    return _Coefficients(
        finite=p.finite_mass, a0=p.initial_area_ratio, j=p.growth_exponent,
        fill_distance_m=p.fill_distance_m, dp_m=p.projected_diameter_m,
        st_shape=p.shape_strouhal, z_shape=p.shape_damping_ratio,
        st_pressure=p.pressure_strouhal, z_pressure=p.pressure_damping_ratio,
        rho=p.density_kg_m3, s0_m2=p.reference_area_m2, cd0=p.drag_coefficient,
        kn=p.normal_force_factor, ma_axial_kg=p.axial_added_mass_kg,
        ma_lateral_kg=p.axial_added_mass_kg * LATERAL_TO_AXIAL_ADDED_MASS,
        system_mass_kg=p.system_mass_kg, payload_mass_kg=p.payload_mass_kg,
        g=p.gravity_m_s2,
        payload_cda_m2=p.payload_drag_coefficient * math.pi * p.payload_radius_m**2)


def _clip(v, lo, hi):  # scalar clip
    return lo if v < lo else hi if v > hi else v


# The same equations serve the integrator (Python floats: fast) and the diagnostics (arrays
# over the whole history): one formulation, two sets of elementary functions.
_SCALAR = SimpleNamespace(sqrt=math.sqrt, hypot=math.hypot, atan2=math.atan2, cos=math.cos,
                          sin=math.sin, clip=_clip, maximum=max)
_VECTOR = SimpleNamespace(sqrt=np.sqrt, hypot=np.hypot, atan2=np.arctan2, cos=np.cos,
                          sin=np.sin, clip=np.clip, maximum=np.maximum)


def _terms(y, k: _Coefficients, xp) -> dict:
    """Every term of the equations for state ``y`` (shape (7,) or (7, n))."""
    s, x, xd, c, cd, wx, wz = y
    speed = xp.hypot(wx, wz)
    alpha = xp.atan2(-wx, -wz)
    cos_a, sin_a = xp.cos(alpha), xp.sin(alpha)
    x_target = xp.sqrt(k.a0 + (1.0 - k.a0) * xp.clip(s, 0.0, 1.0) ** k.j)
    w_shape = _TWO_PI * k.st_shape * speed / k.dp_m
    w_pressure = _TWO_PI * k.st_pressure * speed / k.dp_m
    xdd = w_shape * w_shape * (x_target - x) - 2.0 * k.z_shape * w_shape * xd
    cdd = w_pressure * w_pressure * (x * x - c) - 2.0 * k.z_pressure * w_pressure * cd
    q = 0.5 * k.rho * speed * speed
    c_t = k.cd0 * cos_a * cos_a
    c_n = k.kn * k.cd0 * sin_a * cos_a
    fqs_x = q * k.s0_m2 * c * c_n
    fqs_z = q * k.s0_m2 * c * c_t
    c_pos = xp.maximum(c, 0.0)
    growth = c_pos * xp.sqrt(c_pos)
    growth_rate = 1.5 * xp.sqrt(c_pos) * cd
    ma_z, ma_x = k.ma_axial_kg * growth, k.ma_lateral_kg * growth
    ma_z_dot, ma_x_dot = k.ma_axial_kg * growth_rate, k.ma_lateral_kg * growth_rate
    if k.finite:
        drag_pay = 0.5 * k.rho * speed * k.payload_cda_m2
        fpay_x, fpay_z = -drag_pay * wx, -drag_pay * wz
        wxd = (fqs_x + fpay_x - ma_x_dot * wx) / (k.system_mass_kg + ma_x)
        wzd = (-k.system_mass_kg * k.g + fqs_z + fpay_z - ma_z_dot * wz) / (
            k.system_mass_kg + ma_z)
    else:
        fpay_x = fpay_z = wxd = wzd = 0.0 * speed
    # fluid force on the canopy: quasi-steady part minus the rate of the entrained momentum
    fc_x = fqs_x - ma_x_dot * wx - ma_x * wxd
    fc_z = fqs_z - ma_z_dot * wz - ma_z * wzd
    if k.finite:
        line_x = k.payload_mass_kg * wxd - fpay_x
        line_z = k.payload_mass_kg * (wzd + k.g) - fpay_z
    else:
        line_x, line_z = fc_x, fc_z
    return dict(ds=speed / k.fill_distance_m, xdd=xdd, cdd=cdd, wxd=wxd, wzd=wzd,
                speed=speed, alpha=alpha, q=q, c_t=c_t, c_n=c_n, fc_x=fc_x, fc_z=fc_z,
                line_x=line_x, line_z=line_z, ma_z=ma_z, fpay_x=fpay_x, fpay_z=fpay_z)


def rhs(t: float, y: NDArray[np.float64], k: _Coefficients) -> list[float]:
    """Time derivative of the state (pure; ``k`` from the run's parameters).

    The ``fun(t, y, *args)`` of :func:`scipy.integrate.solve_ivp`, as :func:`simulate` calls
    it.

    Parameters
    ----------
    t : float
        Time from line stretch [s]; unused (the equations are autonomous), kept for the
        integrator's signature.
    y : ndarray, shape (7,)
        The state, in the order of :data:`LABELS` (fill progress, radius ratio and its rate,
        drag-area ratio and its rate, velocity X and Z relative to the air [m/s]).
    k : _Coefficients
        The run's constants (masses, areas, response frequencies...) precomputed once from
        its :class:`InflationParameters` by :func:`simulate`.

    Returns
    -------
    list of float
        ``dy/dt``, 7 values in the order of ``y``.
    """
    d = _terms(y, k, _SCALAR)
    return [d["ds"], y[XD], d["xdd"], y[CD], d["cdd"], d["wxd"], d["wzd"]]


#: Most integration steps one embedded run may need at its largest step (end time /
#: max step); beyond it the case is refused before solving.
MAX_STEPS = 2_000_000
#: Most right-hand-side evaluations of one embedded run (a stiff case stops with an error).
MAX_RHS_EVALUATIONS = 2_000_000


class _EvaluationLimit(Exception):
    def __init__(self, t_s: float) -> None:
        super().__init__(t_s)
        self.t_s = float(t_s)


class InflationModelError(SimulationError):
    """The integration failed; ``history`` holds the part computed before (or None)."""

    def __init__(self, message: str, history: InflationHistory | None = None) -> None:
        super().__init__(message)
        self.history = history


@dataclass(frozen=True, kw_only=True, slots=True)
class InflationHistory:
    """Time histories of one embedded run, SI, deck frame (docs/formats.md).

    Attributes
    ----------
    time_s : ndarray, shape (n,)
        From line stretch [s].
    opening_force_n : ndarray, shape (n,)
        Magnitude of the line (riser) force at the confluence point [N].
    line_force_n : ndarray, shape (n, 3)
        Line force vector: on the fixed confluence point (infinite mass) or on the payload
        (finite mass) [N].
    canopy_force_n : ndarray, shape (n, 3)
        Fluid force on the canopy, added-mass reaction included [N].
    canopy_moment_y_n_m : ndarray, shape (n,)
        Moment of the canopy force about the confluence point [N m].
    projected_area_m2 : ndarray, shape (n,)
        Canopy area projected on the plane normal to the inflow [m2].
    drag_area_m2 : ndarray, shape (n,)
        Quasi-steady drag area (force along the inflow / q, added mass excluded) [m2].
    payload_velocity_m_s : ndarray, shape (n, 3), or None
        Payload velocity relative to the undisturbed air (finite mass only) [m/s].
    states : ndarray, shape (n, 7)
        The integrated state, columns :data:`LABELS`.
    angle_of_attack_rad : ndarray, shape (n,)
        Inflow angle from the canopy axis [rad].
    dynamic_pressure_pa : ndarray, shape (n,)
        q of the canopy's air-relative speed [Pa].
    added_mass_kg : ndarray, shape (n,)
        Axial added mass [kg].
    message : str
        Integrator outcome and model notes (e.g. slack lines).
    """

    time_s: NDArray[np.float64]
    opening_force_n: NDArray[np.float64]
    line_force_n: NDArray[np.float64]
    canopy_force_n: NDArray[np.float64]
    canopy_moment_y_n_m: NDArray[np.float64]
    projected_area_m2: NDArray[np.float64]
    drag_area_m2: NDArray[np.float64]
    payload_velocity_m_s: NDArray[np.float64] | None
    states: NDArray[np.float64]
    angle_of_attack_rad: NDArray[np.float64]
    dynamic_pressure_pa: NDArray[np.float64]
    added_mass_kg: NDArray[np.float64]
    message: str

    @property
    def end_time_s(self) -> float:
        """Last output time [s] (0 for an empty history)."""
        return float(self.time_s[-1]) if self.time_s.size else 0.0


def _history(t: NDArray, y: NDArray, p: InflationParameters, k: _Coefficients,
             message: str) -> InflationHistory:
    d = _terms(y, k, _VECTOR)
    n = t.size
    zeros = np.zeros(n)
    line = np.column_stack([d["line_x"] + zeros, zeros, d["line_z"] + zeros])
    canopy = np.column_stack([d["fc_x"] + zeros, zeros, d["fc_z"] + zeros])
    alpha = d["alpha"] + zeros
    cos_a, sin_a = np.cos(alpha), np.sin(alpha)
    mouth = math.pi * (p.projected_radius_m * y[X]) ** 2
    drag_coefficient = d["c_t"] * cos_a + d["c_n"] * sin_a
    payload = (np.column_stack([y[WX], zeros, y[WZ]]) if p.finite_mass else None)
    return InflationHistory(
        time_s=t, opening_force_n=np.hypot(line[:, 0], line[:, 2]), line_force_n=line,
        canopy_force_n=canopy, canopy_moment_y_n_m=p.pressure_centre_height_m * canopy[:, 0],
        projected_area_m2=mouth * 0.5 * (1.0 + cos_a),
        drag_area_m2=y[C] * p.reference_area_m2 * drag_coefficient,
        payload_velocity_m_s=payload, states=y.T.copy(), angle_of_attack_rad=alpha,
        dynamic_pressure_pa=d["q"] + zeros, added_mass_kg=d["ma_z"] + zeros, message=message)


def output_times(end_time_s: float, interval_s: float) -> NDArray[np.float64]:
    """Output grid 0, dt, 2 dt, ... up to and including ``end_time_s`` [s]."""
    check_positive("simulate", "end_time_s", end_time_s, unit="s")
    check_positive("simulate", "interval_s", interval_s, unit="s")
    if interval_s > end_time_s:
        raise ParameterError(f"simulate: 'interval_s' ({interval_s} s) must not exceed "
                             f"'end_time_s' ({end_time_s} s).")
    n = math.floor(end_time_s / interval_s + 1e-9)
    t = np.arange(n + 1) * interval_s
    if end_time_s - t[-1] > 1e-9 * end_time_s:
        t = np.append(t, end_time_s)
    return t


def simulate(params: InflationParameters, *, end_time_s: float, interval_s: float,
             settings: EmbeddedSettings | None = None) -> InflationHistory:
    """Integrate the inflation from line stretch (t = 0) to ``end_time_s``.

    Parameters
    ----------
    params : InflationParameters
        The case.
    end_time_s : float
        Simulated time [s].
    interval_s : float
        Output interval [s].
    settings : EmbeddedSettings, optional
        Integrator settings (default: ``EmbeddedSettings()``).

    Returns
    -------
    InflationHistory

    Raises
    ------
    InflationModelError
        When the integrator fails; its ``history`` is the part before the failure.

    Examples
    --------
    >>> from parafsi.config import CaseConfig
    >>> p = InflationParameters.from_case(CaseConfig())
    >>> h = simulate(p, end_time_s=1.0, interval_s=0.001)
    >>> 1550 < h.opening_force_n[-1] < 1650
    True
    """
    s = settings or EmbeddedSettings()
    t_out = output_times(end_time_s, interval_s)
    k = _coefficients(params)
    a = params.angle_of_attack_rad
    y0 = np.zeros(N_STATE)
    y0[X] = math.sqrt(k.a0)
    y0[C] = k.a0
    y0[WX] = -params.speed_m_s * math.sin(a)
    y0[WZ] = -params.speed_m_s * math.cos(a)
    max_step = s.max_step_fraction * params.fill_time_s
    n_steps = float(t_out[-1]) / max_step
    if n_steps > MAX_STEPS:
        raise ParameterError(
            f"simulate: {end_time_s:g} s of simulated time at the largest step "
            f"{max_step:.3g} s (max_step_fraction x the fill time {params.fill_time_s:.3g} s) "
            f"needs at least {n_steps:.3g} steps, more than the limit {MAX_STEPS:.0e}: "
            "check flow.speed_m_s and canopy.nominal_diameter_m, or shorten "
            "run.end_time_s.")
    evaluations = [0]

    def fun(t, y, k):
        evaluations[0] += 1
        if evaluations[0] > MAX_RHS_EVALUATIONS:
            raise _EvaluationLimit(t)
        return rhs(t, y, k)

    try:
        sol = solve_ivp(fun, (0.0, float(t_out[-1])), y0, method=s.method, t_eval=t_out,
                        args=(k,), rtol=s.rtol, atol=s.atol, max_step=max_step)
    except _EvaluationLimit as stop:
        raise InflationModelError(
            f"Embedded inflation model stopped at t={stop.t_s:.6g} s of {end_time_s:g} s: "
            f"more than {MAX_RHS_EVALUATIONS:.0e} right-hand-side evaluations (a stiff or "
            "runaway case; check the case's speeds, masses and diameters).") from None
    if not sol.success or not np.all(np.isfinite(sol.y)):
        partial = (_history(sol.t, sol.y, params, k, sol.message) if sol.t.size else None)
        reached = float(sol.t[-1]) if sol.t.size else 0.0
        reason = sol.message if not sol.success else "the state became non-finite"
        raise InflationModelError(
            f"Embedded inflation model failed at t={reached:.6g} s ({s.method}): {reason}",
            partial)
    notes = [f"{s.method}: {sol.message} ({sol.nfev} right-hand-side evaluations)"]
    hist = _history(sol.t, sol.y, params, k, "")
    if params.finite_mass:
        slack = hist.line_force_n[:, 2] < 0.0
        if slack.any():
            notes.append(f"lines in compression (slack) at {int(slack.sum())} output times "
                         f"from t={hist.time_s[slack][0]:.4g} s; the model assumes taut lines")
    return replace(hist, message="; ".join(notes))
