"""The next runs worth paying for: active learning of the AeroTable's static coefficients.

Every LS-DYNA inflation run costs hours, so the next runs should be the ones that most
reduce the table's uncertainty *where the descent model uses it*. The criterion is the
integrated posterior variance (IMSE) of each static coefficient's Gaussian process over the
descent envelope: the (total angle of attack, dynamic pressure) states of the descent,
weighted by the time the descent model spends at them. Adding a run at x lowers the
posterior variance at an envelope point e by ``cov(e, x)^2 / (var(x) + noise)`` whatever
the run's result (a GP's variance does not depend on the observed values), so N runs are
chosen greedily, one at a time, with the exact rank-one posterior update after each.
The score sums the reductions of C_T, C_N and C_m in coefficient units (C_T is fitted in
log, its variance is converted with C_T^2 at the data mean), so each counts by how much
force uncertainty it removes.

The envelope comes from the descent model itself (:func:`descent_envelope`): the nominal
9-DOF descent of the case under the fitted table, from line stretch to the ground, plus
releases with the Monte Carlo's 1-sigma wind bias (what the Monte Carlo draws) in both
horizontal directions. Angles are the canopy's total angle of attack, ``acos |z_s . v|``
between its axis and its air-relative velocity (hinge velocity minus the wind).

Proposals are written as a case file with a ``[sweep]`` (``combine = "zip"``) that
``parafsi decks`` takes directly: finite-mass cases at the case's payload mass (the
descent's own mass ratio, where the opening statistics are wanted), at the proposed angle
of attack and inflow speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.linalg import solve_triangular

from .._exceptions import ParameterError
from .._validation import check_integer

__all__ = ["Envelope", "Suggestion", "descent_envelope", "integrated_variance",
           "plot_suggestion", "suggest_runs", "suggestion_case_text"]

#: Static outputs the suggestion targets.
OUTPUTS = ("c_t", "c_n", "c_m")


@dataclass(frozen=True, kw_only=True, eq=False)
class Envelope:
    """States of the descent where the table is used, with weights (sum 1).

    Parameters
    ----------
    alpha_rad : numpy.ndarray
        Total angle of attack of the canopy [rad].
    dynamic_pressure_pa : numpy.ndarray
        Dynamic pressure of its air-relative velocity [Pa].
    weight : numpy.ndarray
        Share of descent time at each state [-].
    density_kg_m3 : float
        Air density of the proposed runs (the case's flow density) [kg/m3].
    source : str
        How the envelope was built.
    """

    alpha_rad: NDArray[np.float64]
    dynamic_pressure_pa: NDArray[np.float64]
    weight: NDArray[np.float64]
    density_kg_m3: float
    source: str = ""


@dataclass(frozen=True, kw_only=True, eq=False)
class Suggestion:
    """The proposed runs and what they are expected to do to the table's uncertainty.

    Parameters
    ----------
    cases : pandas.DataFrame
        One row per proposed run: ``angle_of_attack_rad``, ``speed_m_s``,
        ``dynamic_pressure_pa``, ``payload_mass_kg``, ``score`` (the envelope-integrated
        variance it removed when it was picked, coefficient units squared).
    imse_before, imse_after : dict of str to float
        Envelope-integrated posterior variance per output (coefficient units squared) now
        and after the proposed runs (the GP variance does not depend on their results).
    envelope : Envelope
    candidates : pandas.DataFrame
        The candidate grid (``angle_of_attack_rad``, ``speed_m_s``).
    """

    cases: pd.DataFrame
    imse_before: dict[str, float]
    imse_after: dict[str, float]
    envelope: Envelope
    candidates: pd.DataFrame = field(default_factory=pd.DataFrame)


def _axis(q: NDArray) -> NDArray:
    """Third column of the rotation of unit quaternions (w, x, y, z), rows."""
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    return np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)],
                    axis=1)


def descent_envelope(case: Any, table: Any, *, height_m: float = 150.0,
                     wind: Any = None, n_points: int = 150) -> Envelope:
    """The (angle of attack, dynamic pressure) states the descent model uses the table at.

    Parameters
    ----------
    case : CaseConfig
        Canopy, payload, deployment, atmosphere and uncertainty of the descent.
    table : AeroTable
        The fitted table (the descent flies under it).
    height_m : float, default: 150.0
        Release height above ground [m].
    wind : WindProfile or None, default: None
        Mean wind (calm when None); the Monte Carlo's 1-sigma wind bias is added to it in
        the four horizontal directions for the extra descents.
    n_points : int, default: 150
        States kept (resampled evenly in time over all descents).

    Returns
    -------
    Envelope
    """
    from ..dynamics import Atmosphere, DescentSimulation, DescentSystem, Release, WindProfile
    from ..dynamics.state import I_QS, I_VEL

    check_integer("descent_envelope", "n_points", n_points, minimum=10)
    d = case.descent
    system = DescentSystem.from_case(case)
    atmosphere = Atmosphere(ground_pressure_pa=d.ground_pressure_pa,
                            ground_temperature_k=d.ground_temperature_k)
    base = WindProfile.calm() if wind is None else wind
    sig = float(d.wind_bias_sigma_m_s)
    shifts = [(0.0, 0.0)] + ([(sig, 0.0), (-sig, 0.0), (0.0, sig), (0.0, -sig)]
                             if sig > 0 else [])
    alphas, qs, ws = [], [], []
    for dn, de in shifts:
        w = WindProfile(altitude_m=base.altitude_m, north_m_s=base.north_m_s + dn,
                        east_m_s=base.east_m_s + de,
                        roughness_length_m=base.roughness_length_m)
        if d.release_platform == "aircraft":
            release = Release.aircraft(40.0, 116.0, height_m,
                                       airspeed_m_s=d.aircraft_airspeed_m_s,
                                       heading_rad=d.aircraft_heading_rad, wind=w)
        else:
            release = Release.balloon(40.0, 116.0, height_m,
                                      wind=w if d.release_platform == "balloon_free" else None)
        res = DescentSimulation(system, table, wind=w, atmosphere=atmosphere,
                                model=d.model).run(release)
        t = res.t_s
        after = t >= (res.line_stretch_time_s if math.isfinite(res.line_stretch_time_s)
                      else t[-1])
        if np.count_nonzero(after) < 2:
            continue
        y = res.y[after]
        h = np.maximum(-y[:, 2], 0.0)
        vel = y[:, I_VEL:I_VEL + 3].copy()
        vel[:, 0:2] -= w.velocity(h).T
        speed = np.linalg.norm(vel, axis=1)
        axis = _axis(y[:, I_QS:I_QS + 4])
        with np.errstate(invalid="ignore", divide="ignore"):
            cos = np.abs(np.sum(axis * vel, axis=1)) / speed
        alpha = np.arccos(np.clip(np.nan_to_num(cos, nan=1.0), 0.0, 1.0))
        q = 0.5 * atmosphere.density(h) * speed**2
        dt = np.gradient(t[after])
        alphas.append(alpha)
        qs.append(q)
        ws.append(dt)
    if not alphas:
        raise ParameterError("descent_envelope: no descent reached line stretch above the "
                             f"ground from {height_m} m; nothing to weight the table by.")
    alpha, q, w = (np.concatenate(v) for v in (alphas, qs, ws))
    # even resampling in accumulated time (each state weighs the time spent there)
    cum = np.cumsum(w)
    picks = np.searchsorted(cum, np.linspace(0.0, cum[-1], n_points, endpoint=False)
                            + 0.5 * cum[-1] / n_points)
    picks = np.minimum(picks, alpha.size - 1)
    return Envelope(alpha_rad=alpha[picks], dynamic_pressure_pa=q[picks],
                    weight=np.full(n_points, 1.0 / n_points),
                    density_kg_m3=float(case.flow.density_kg_m3),
                    source=f"{len(alphas)} descents from {height_m:g} m (nominal wind and "
                           f"+-{sig:g} m/s bias), {d.model}, from line stretch to impact")


def _posterior(model: Any, Z: NDArray) -> NDArray:
    """Posterior covariance of the mean curve at raw inputs ``Z`` (scaled target units)."""
    zs = model._scale_x(Z)
    base = model.gp_.kernel_.k1
    v = solve_triangular(model.gp_.L_, base(model.gp_.X_train_, zs), lower=True,
                         check_finite=False)
    return base(zs) - v.T @ v


def _inputs(columns: list[str], alpha: NDArray, q: NDArray) -> NDArray:
    cols = {"alpha_rad": alpha, "dynamic_pressure_pa": q}
    return np.column_stack([cols[c] for c in columns])


def integrated_variance(result: Any, envelope: Envelope) -> dict[str, float]:
    """Envelope-weighted posterior variance of each static output's mean curve.

    Parameters
    ----------
    result : FitResult
        A fit (its GP models and kernel inputs).
    envelope : Envelope
        Where to integrate.

    Returns
    -------
    dict of str to float
        Output -> sum of weight x variance, in coefficient units squared (C_T's log
        variance converted with C_T^2 at the data mean).
    """
    out = {}
    kin = result.report["kernel_inputs"]
    for name in OUTPUTS:
        model = result.models[name]
        Z = _inputs(kin[name], envelope.alpha_rad, envelope.dynamic_pressure_pa)
        scale2 = model.y_scale_**2 * (math.exp(2.0 * model.y_offset_) if model.positive
                                      else 1.0)
        var = np.clip(np.diag(_posterior(model, Z)), 0.0, None) * scale2
        out[name] = float(np.sum(envelope.weight * var))
    return out


def suggest_runs(result: Any, envelope: Envelope, n: int, *, payload_mass_kg: float,
                 speed_range_m_s: tuple[float, float] | None = None,
                 alpha_max_rad: float | None = None, alpha_step_rad: float = math.radians(1.0),
                 n_speeds: int = 9) -> Suggestion:
    """Greedy IMSE design of ``n`` runs over a candidate grid of angle and speed.

    Parameters
    ----------
    result : FitResult
        The present fit (its GP models).
    envelope : Envelope
        Where the descent model uses the table (:func:`descent_envelope`).
    n : int
        Runs to propose.
    payload_mass_kg : float
        Payload mass of the proposed finite-mass runs [kg].
    speed_range_m_s : tuple of float or None, default: None
        Candidate inflow speeds [m/s]; default the envelope's air speeds joined with the
        sampled ones.
    alpha_max_rad : float or None, default: None
        Largest candidate angle [rad]; default the larger of the envelope's 99th percentile
        and the sampled maximum.
    alpha_step_rad : float, default: 1 deg
        Candidate angle step [rad].
    n_speeds : int, default: 9
        Candidate speeds across the range.

    Returns
    -------
    Suggestion
    """
    check_integer("suggest_runs", "n", n, minimum=1)
    check_integer("suggest_runs", "n_speeds", n_speeds, minimum=1)
    rho = envelope.density_kg_m3
    kin = result.report["kernel_inputs"]
    sampled = result.report["sampled"]
    if speed_range_m_s is None:
        v_env = np.sqrt(2.0 * envelope.dynamic_pressure_pa / rho)
        v_runs = np.sqrt(2.0 * np.asarray(sampled["dynamic_pressure_pa"]) / rho)
        speed_range_m_s = (float(min(v_env.min(), v_runs.min())),
                           float(max(v_env.max(), v_runs.max())))
    if alpha_max_rad is None:
        alpha_max_rad = max(float(np.quantile(envelope.alpha_rad, 0.99)),
                            float(sampled["alpha_rad"][1]))
    alpha_c = np.arange(0.0, alpha_max_rad + 0.5 * alpha_step_rad, alpha_step_rad)
    speed_c = np.linspace(*speed_range_m_s, n_speeds)
    A, V = np.meshgrid(alpha_c, speed_c, indexing="ij")
    cand_a, cand_v = A.ravel(), V.ravel()
    cand_q = 0.5 * rho * cand_v**2
    n_env = envelope.alpha_rad.size
    state = {}
    for name in OUTPUTS:
        model = result.models[name]
        Z = np.vstack([_inputs(kin[name], envelope.alpha_rad, envelope.dynamic_pressure_pa),
                       _inputs(kin[name], cand_a, cand_q)])
        scale2 = model.y_scale_**2
        if model.positive:
            scale2 *= math.exp(2.0 * model.y_offset_)     # log units -> coefficient units
        state[name] = {"P": _posterior(model, Z), "noise": model.noise_level_,
                       "scale2": scale2}
    w = envelope.weight
    before = {k: float(np.sum(w * np.clip(np.diag(s["P"])[:n_env], 0, None)) * s["scale2"])
              for k, s in state.items()}
    picked, scores = [], []
    for _ in range(n):
        total = np.zeros(cand_a.size)
        for s in state.values():
            P = s["P"]
            pe = P[:n_env, n_env:]
            pc = np.clip(np.diag(P)[n_env:], 0.0, None)
            total += s["scale2"] * (w[:, None] * pe**2).sum(axis=0) / (pc + s["noise"])
        total[picked] = -np.inf                 # one run per candidate (unique case ids)
        k = int(np.argmax(total))
        picked.append(k)
        scores.append(float(total[k]))
        for s in state.values():
            P = s["P"]
            col = P[:, n_env + k].copy()
            s["P"] = P - np.outer(col, col) / (col[n_env + k] + s["noise"])
    after = {k: float(np.sum(w * np.clip(np.diag(s["P"])[:n_env], 0, None)) * s["scale2"])
             for k, s in state.items()}
    cases = pd.DataFrame({"angle_of_attack_rad": cand_a[picked], "speed_m_s": cand_v[picked],
                          "dynamic_pressure_pa": cand_q[picked],
                          "payload_mass_kg": float(payload_mass_kg), "score": scores})
    return Suggestion(cases=cases, imse_before=before, imse_after=after, envelope=envelope,
                      candidates=pd.DataFrame({"angle_of_attack_rad": cand_a,
                                               "speed_m_s": cand_v}))


def suggestion_case_text(base: Any, suggestion: Suggestion, *, source: str = "") -> str:
    """The proposed runs as a case file (``[sweep] combine = "zip"``) for ``parafsi decks``.

    Parameters
    ----------
    base : CaseConfig
        The case the runs start from (made finite-mass at its payload mass).
    suggestion : Suggestion
        The proposed runs.
    source : str, default: ""
        Where the fit came from (written into the header comment).

    Returns
    -------
    str
    """
    from ..config._toml import case_file_text

    case = base.with_value("case.kind", "finite_mass")
    case = case.with_value("case.name", f"{base.case.name}_next")
    c = suggestion.cases
    before = sum(suggestion.imse_before.values())
    after = sum(suggestion.imse_after.values())
    comment = "\n".join([
        f"Next runs proposed by parafsi fit --suggest {len(c)}"
        + (f" from {source}" if source else ""),
        "Criterion: integrated posterior variance of C_T, C_N, C_m over the descent envelope",
        f"({suggestion.envelope.source}).",
        f"Envelope-integrated variance (coefficient units^2): {before:.4g} now, {after:.4g} "
        f"expected after these runs ({after / before:.1%}).",
        "Run: parafsi decks THIS_FILE -o DECKS (the [sweep] pairs the lists element-wise).",
    ])
    return case_file_text(case, {"flow.angle_of_attack_rad": c["angle_of_attack_rad"].tolist(),
                                 "flow.speed_m_s": c["speed_m_s"].tolist()},
                          combine="zip", comment=comment)


def plot_suggestion(result: Any, suggestion: Suggestion, path: Any) -> Any:
    """PNG of the present C_T sigma over (angle, dynamic pressure) with the envelope, the
    runs and the proposed points; returns the path.

    Parameters
    ----------
    result : FitResult
        The present fit.
    suggestion : Suggestion
        Its proposed runs.
    path : path-like
        The PNG file (written atomically).
    """
    import io
    from pathlib import Path

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .._io import atomic_write_bytes

    table = result.table
    env = suggestion.envelope
    cand = suggestion.candidates
    rho = env.density_kg_m3
    q_c = 0.5 * rho * cand["speed_m_s"].to_numpy() ** 2
    a_deg = np.degrees(np.unique(cand["angle_of_attack_rad"].to_numpy()))
    q_lin = np.unique(q_c)
    fig = Figure(figsize=(10.0, 4.4), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, squeeze=False)[0]
    A, Q = np.meshgrid(np.radians(a_deg), q_lin, indexing="ij")
    runs = result.static_runs
    for ax, name in zip(axes, ("c_t", "c_n"), strict=True):
        qq = Q.ravel() if table.has_dynamic_pressure_axis else None
        c = table.coefficients(A.ravel(), qq, warn=False)
        sig = getattr(c, f"{name}_sigma").reshape(A.shape)
        im = ax.pcolormesh(a_deg, q_lin, sig.T, shading="auto", cmap="viridis")
        fig.colorbar(im, ax=ax, label=f"present 1-sigma of {name.upper()} [-]")
        ax.plot(np.degrees(env.alpha_rad), env.dynamic_pressure_pa, ".", color="w", ms=3,
                label="descent envelope")
        mine = runs[runs["output"] == name]
        ax.plot(np.degrees(mine["alpha_rad"]), mine["dynamic_pressure_pa"], "ko", ms=4,
                label="runs")
        sc = suggestion.cases
        ax.plot(np.degrees(sc["angle_of_attack_rad"]), sc["dynamic_pressure_pa"], "r*",
                ms=11, label="proposed")
        for k, row in enumerate(sc.itertuples(index=False)):
            ax.annotate(str(k + 1), (math.degrees(row.angle_of_attack_rad),
                                     row.dynamic_pressure_pa), color="r", fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("total angle of attack [deg]")
        ax.set_ylabel("dynamic pressure [Pa]")
        ax.legend(fontsize=7, loc="upper right")
    before = sum(suggestion.imse_before.values())
    after = sum(suggestion.imse_after.values())
    fig.suptitle(f"Next {len(suggestion.cases)} runs: envelope-integrated variance "
                 f"{before:.3g} -> {after:.3g} (coefficient units^2)\n{env.source}",
                 fontsize=9)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return atomic_write_bytes(Path(path), buf.getvalue())
