"""Plots of a fit (matplotlib, Agg canvas; no pyplot, so no global figure state).

* ``static_coefficients.png`` – C_T, C_N, C_m against angle of attack (both signs, so the
  symmetry shows) with the 1- and 2-sigma bands, the run points (hollow: their mirror
  images) and the extrapolated region shaded;
* ``opening_curves.png`` – drag-area and projected-area ratios against t/t_fill, every run
  overlaid on the mean and its 1-sigma spread;
* ``opening_cx.png`` – Cx and the fill constant against the mass ratio, with the runs.

Every title names the source of the runs, loudly when they are embedded-model runs.
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path

import numpy as np

from .._io import atomic_write_bytes
from .fit import STATIC_OUTPUTS, FitResult
from .table import source_label

__all__ = ["write_plots"]

_NAMES = {"c_t": "C_T (axial)", "c_n": "C_N (normal)", "c_m": "C_m (confluence point)"}


def _figure(nrows: int, ncols: int, size: tuple[float, float]):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.subplots(nrows, ncols, squeeze=False)


def _save(fig, path: Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return atomic_write_bytes(path, buf.getvalue())


def _static(result: FitResult, path: Path) -> Path:
    table = result.table
    a_grid = table.static["alpha_rad"].unique()
    top = float(a_grid[-1]) if a_grid[-1] > 0 else math.radians(10.0)
    a = np.linspace(-top, top, 401)
    deg = np.degrees(a)
    a_hi = table.alpha_range_rad[1]
    if table.dynamic_pressure_range_pa is not None:
        lo, hi = table.dynamic_pressure_range_pa
        levels = [lo, 0.5 * (lo + hi), hi]
    else:
        levels = [None]
    fig, axes = _figure(3, 1, (7.5, 9.0))
    runs = result.static_runs
    for ax, name in zip(axes[:, 0], STATIC_OUTPUTS, strict=True):
        for k, q in enumerate(levels):
            c = table.coefficients(a, q, warn=False)
            mean, sigma = getattr(c, name), getattr(c, f"{name}_sigma")
            color = f"C{k}"
            label = "fit" if q is None else f"fit, q = {q:.4g} Pa"
            ax.fill_between(deg, mean - 2 * sigma, mean + 2 * sigma, color=color, alpha=0.12,
                            lw=0)
            ax.fill_between(deg, mean - sigma, mean + sigma, color=color, alpha=0.25, lw=0)
            ax.plot(deg, mean, color=color, lw=1.6, label=label)
        pts = runs[runs["output"] == name]
        sign = -1.0 if STATIC_OUTPUTS[name][0] == "odd" else 1.0
        ax.plot(np.degrees(pts["alpha_rad"]), pts["value"], "ko", ms=4, label="runs")
        ax.plot(-np.degrees(pts["alpha_rad"]), sign * pts["value"], "o", mfc="none",
                mec="k", ms=4, label="runs, mirrored")
        if a_hi < top:
            for side in (-1, 1):
                ax.axvspan(*sorted((side * math.degrees(a_hi), side * math.degrees(top))),
                           color="0.85", zorder=0)
        ax.set_ylabel(_NAMES[name])
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("angle of attack [deg] (grey: outside the sampled range)")
    fig.suptitle(f"Static coefficients, 1/2-sigma bands\n{source_label(table.source)}, "
                 f"{len(table.provenance['run_ids'])} runs", fontsize=10)
    return _save(fig, path)


def _opening(result: FitResult, path: Path) -> Path:
    table = result.table
    frame = table.opening
    fig, axes = _figure(1, 2, (10.0, 4.2))
    tau = np.unique(frame["t_over_t_fill"].to_numpy())
    rm = table.opening_cx["mass_ratio"].to_numpy()
    shown = [float(rm[0])] if rm.size == 1 or not table.spans_mass_ratio else \
        [float(rm[0]), float(rm[-1])]
    for ax, col, title in zip(axes[0], ("drag_area_ratio", "projected_area_ratio"),
                              ("C_D S(t) / C_D S steady", "A_p(t) / A_p steady"),
                              strict=True):
        for k, run in enumerate(result.opening_runs.values()):
            ax.plot(run["t_over_t_fill"], run[col], color="0.6", lw=0.7,
                    label="runs" if k == 0 else None)
        for j, m in enumerate(shown):
            mean = table.opening_curve(col, m, warn=False)
            sigma = table.opening_curve(f"{col}_sigma", m, warn=False)
            ax.fill_between(tau, mean - sigma, mean + sigma, color=f"C{j}", alpha=0.3, lw=0,
                            label=f"1-sigma spread, R_m {m:.3g}")
            ax.plot(tau, mean, color=f"C{j}", lw=2.0, label=f"table, R_m {m:.3g}")
        ax.axvline(1.0, color="k", ls=":", lw=0.8)
        ax.set_xlabel("t / t_fill [-]")
        ax.set_ylabel(title)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="lower right")
    fig.suptitle(f"Opening model against the mass ratio R_m\n{source_label(table.source)}, "
                 f"{len(result.opening_runs)} runs", fontsize=10)
    return _save(fig, path)


def _cx(result: FitResult, path: Path) -> Path:
    table = result.table
    frame = table.opening_cx
    runs = result.models["cx_runs"]
    fig, axes = _figure(1, 2, (10.0, 4.2))
    ax = axes[0, 0]
    rm = frame["mass_ratio"].to_numpy()
    mean, sigma = frame["cx"].to_numpy(), frame["cx_sigma"].to_numpy()
    if rm.size > 1:
        ax.fill_between(rm, mean - sigma, mean + sigma, color="C0", alpha=0.3, lw=0,
                        label="1-sigma")
        ax.plot(rm, mean, color="C0", lw=2.0, label="fit (table)")
    else:
        ax.errorbar(rm, mean, yerr=sigma, fmt="s", color="C0", capsize=4, label="fit (table)")
    ax.plot(runs["mass_ratio"], runs["observed"], "ko", ms=4, label="runs")
    ax.set_xlabel("mass ratio R_m = rho (C_D S0)^1.5 / m [-]")
    ax.set_ylabel("Cx = peak / steady force [-]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax = axes[0, 1]
    fills = table.provenance["fill_constants"]
    by_id = dict(zip(runs["case_id"], runs["mass_ratio"], strict=True))
    ids = [cid for cid in fills if cid in by_id]
    x = np.array([by_id[c] for c in ids])
    y = np.array([fills[c] for c in ids])
    n, s = frame["fill_constant"].to_numpy(), frame["fill_constant_sigma"].to_numpy()
    if rm.size > 1:
        ax.fill_between(rm, n - s, n + s, color="C1", alpha=0.3, lw=0, label="1-sigma")
        ax.plot(rm, n, color="C1", lw=2.0, label="table")
    else:
        ax.errorbar(rm, n, yerr=s, fmt="s", color="C1", capsize=4, label="table")
    ax.plot(x, y, "ko", ms=4, label="runs")
    ax.set_xlabel("mass ratio R_m [-]")
    ax.set_ylabel("fill constant n = t_fill V / D0 [-]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.suptitle(f"Opening load factor and fill constant\n{source_label(table.source)}",
                 fontsize=10)
    return _save(fig, path)


def write_plots(result: FitResult, directory: str | os.PathLike) -> list[Path]:
    """Write the three PNG plots of a fit into ``directory``; return their paths.

    Parameters
    ----------
    result : FitResult
        The fit to draw: its table, the static run points, the opening curves and the Cx
        runs.
    directory : path-like
        Folder of ``static_coefficients.png``, ``opening_curves.png`` and
        ``opening_cx.png`` (created if needed; files replaced atomically).

    Returns
    -------
    list of pathlib.Path
        The three files, in that order.
    """
    out = Path(directory)
    return [_static(result, out / "static_coefficients.png"),
            _opening(result, out / "opening_curves.png"),
            _cx(result, out / "opening_cx.png")]
