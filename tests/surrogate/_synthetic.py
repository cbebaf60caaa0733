"""Synthetic post-processing output directories (summary.csv + histories) with known laws.

Columns follow docs/formats.md ("Summary table"); values are made from closed-form laws
plus seeded Gaussian noise so a fit can be checked against the truth.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

D0_M = 2.72
S0_M2 = np.pi / 4 * D0_M**2
RHO = 1.225


def true_c_t(alpha, q=None):
    """C_T = 0.55 - 0.4 sin^2(alpha) [-], times a mild q law when q is given."""
    base = 0.55 - 0.4 * np.sin(alpha) ** 2
    return base if q is None else base * (1.0 - 0.08 * np.log(q / 500.0))


def true_c_n(alpha):
    """C_N = 0.25 sin(2 alpha) - 0.1 sin(4 alpha) [-]: odd, stable trim at 0."""
    return 0.25 * np.sin(2 * alpha) - 0.1 * np.sin(4 * alpha)


def true_c_m(alpha):
    """C_m = -0.3 sin(2 alpha) [-]: odd."""
    return -0.3 * np.sin(2 * alpha)


def true_drag_area_ratio(tau):
    return np.minimum(tau, 1.0) ** 2


def true_projected_area_ratio(tau):
    return np.minimum(tau, 1.0) ** 1.5


def true_cx(mass_ratio):
    return 1.1 - 2.0 * mass_ratio


FILL_CONSTANT = 2.3


def write_summary_dir(root: Path, *, alphas_deg, speeds_m_s=(28.6,), mass_kg=None,
                      noise: float = 0.005, seed: int = 1, source: str = "embedded",
                      bad_runs: int = 0, use_q_law: bool = False,
                      end_t_over_t_fill: float = 2.5, fill_constant: float = FILL_CONSTANT,
                      prefix: str = "syn") -> pd.DataFrame:
    """Write ``root/summary.csv`` and ``root/<case_id>/history.csv``; return the summary.

    One run per (alpha, speed) pair; ``mass_kg`` None means infinite mass (R_m = 0). The
    first ``bad_runs`` runs get status ``error``; ``fill_constant`` is the mean n of the runs
    (2 % scatter) and ``prefix`` starts the case ids.
    """
    rng = np.random.default_rng(seed)
    rows = []
    k = 0
    for v in speeds_m_s:
        for a_deg in alphas_deg:
            a = np.radians(a_deg)
            q = 0.5 * RHO * v**2
            c_t = true_c_t(abs(a), q if use_q_law else None) + noise * rng.normal()
            c_n = np.sign(a) * true_c_n(a) + noise * rng.normal() if a != 0 else np.nan
            c_m = np.sign(a) * true_c_m(a) + noise * rng.normal() if a != 0 else np.nan
            cd0 = true_c_t(0.0, q if use_q_law else None) if a == 0 else np.nan
            if a == 0:
                c_t = np.nan                      # axial runs: post gives cd0 only
                cd0 = cd0 + noise * rng.normal()
            axial = c_t if np.isfinite(c_t) else cd0
            rm = 0.0 if mass_kg is None else RHO * (axial * S0_M2) ** 1.5 / mass_kg
            steady = axial * q * S0_M2
            n = fill_constant * (1 + 0.02 * rng.normal())
            t_fill = n * D0_M / v
            cid = f"{prefix}_{k:02d}"
            status = "error" if k < bad_runs else "normal"
            rows.append({
                "case_id": cid, "source": source, "status": status,
                "reason": "solver stopped: negative volume" if status == "error" else "",
                "kind": "infinite_mass" if mass_kg is None else "finite_mass",
                "speed_m_s": v, "angle_of_attack_rad": a, "density_kg_m3": RHO,
                "payload_mass_kg": np.nan if mass_kg is None else mass_kg,
                "nominal_diameter_m": D0_M, "reference_area_m2": S0_M2,
                "force_source": "embedded_history.csv:opening_force_n",
                "peak_force_n": steady * true_cx(rm), "peak_time_s": t_fill,
                "steady_start_s": 1.5 * t_fill, "steady_end_s": end_t_over_t_fill * t_fill,
                "steady_force_n": steady, "cd0": cd0, "drag_area_m2": axial * S0_M2,
                "cx": true_cx(rm) + noise * rng.normal(), "fill_time_s": t_fill,
                "time_max_projected_area_s": t_fill, "max_projected_area_m2": 2.2,
                "steady_projected_area_m2": 2.2, "dp_over_d0": np.sqrt(4 * 2.2 / np.pi) / D0_M,
                "breathing_amplitude_n": np.nan, "breathing_frequency_hz": np.nan,
                "mass_ratio": rm, "c_t": c_t, "c_n": c_n, "c_m": c_m,
                "moment_reference": "confluence",
            })
            t = np.linspace(0.0, end_t_over_t_fill * t_fill, 200)
            tau = t / t_fill
            hist = pd.DataFrame({
                "time_s": t,
                "opening_force_n": steady * (true_drag_area_ratio(tau)
                                             + noise * rng.normal(size=t.size)),
                "canopy_force_x_n": 0.0, "canopy_force_y_n": 0.0,
                "canopy_force_z_n": steady * true_drag_area_ratio(tau),
                "projected_area_m2": 2.2 * (true_projected_area_ratio(tau)
                                            + noise * rng.normal(size=t.size)),
            })
            if mass_kg is not None:
                hist["drag_area_m2"] = axial * S0_M2 * true_drag_area_ratio(tau)
            (root / cid).mkdir(parents=True, exist_ok=True)
            hist.to_csv(root / cid / "history.csv", index=False)
            k += 1
    summary = pd.DataFrame(rows)
    root.mkdir(parents=True, exist_ok=True)
    summary.to_csv(root / "summary.csv", index=False)
    return summary
