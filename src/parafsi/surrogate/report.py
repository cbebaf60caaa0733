"""Write a fit's outputs: the AeroTable, the fit report (JSON + text) and the plots."""

from __future__ import annotations

import math
import os
from pathlib import Path

from .._io import atomic_write_json, atomic_write_text
from .fit import FitResult
from .table import source_label

__all__ = ["REPORT_JSON", "REPORT_TEXT", "report_text", "source_label", "write_fit"]

REPORT_JSON = "fit_report.json"
REPORT_TEXT = "fit_report.txt"
PLOTS_DIR = "plots"
_OUTPUT_UNITS = {"c_t": "-", "c_n": "-", "c_m": "-", "cx": "-", "fill_constant": "-",
                 "drag_area_ratio": "-", "projected_area_ratio": "-"}


def _fmt(x: object, spec: str = ".4g") -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else \
        format(x, spec)


def report_text(result: FitResult) -> str:
    """The fit report as plain text (what ``fit_report.txt`` holds).

    Parameters
    ----------
    result : FitResult
        A fit (:func:`~parafsi.surrogate.fit_aero_table`); its ``report`` and ``table`` are
        summarised: source, runs used and left out, cross-validation scores, noise sigmas,
        physics checks, optimizer warnings and the residual of every run.

    Returns
    -------
    str
        The report, every line (the last too) ending in a newline.
    """
    rep = result.report
    table = result.table
    n = rep["n_runs"]
    lines = [
        "parafsi fit report",
        "==================",
        f"source: {source_label(rep['source'])}",
        f"method: {rep['fit_method']}",
        f"        {rep['fit_description']}",
        f"inputs: {', '.join(rep['inputs'])}",
        f"runs: {n['summary']} in the summary, {n['normal']} normal; used for "
        f"c_t {n['c_t']}, c_n {n['c_n']}, c_m {n['c_m']}, opening {n['opening']}, "
        f"cx {n['cx']}",
    ]
    s = rep["sampled"]
    lines.append(f"sampled: alpha 0-{math.degrees(s['alpha_rad'][1]):.4g} deg, q "
                 f"{s['dynamic_pressure_pa'][0]:.5g}-{s['dynamic_pressure_pa'][1]:.5g} Pa, "
                 f"mass ratio {s['mass_ratio'][0]:.4g}-{s['mass_ratio'][1]:.4g}")
    lines.append(f"reference: S0 {table.reference_area_m2:.6g} m2, D0 "
                 f"{table.reference_length_m:.6g} m, moments about the {table.moment_point} "
                 f"point")
    cxf = table.opening_cx
    lines.append("fill constant n (t_fill = n D0 / V) against the mass ratio R_m:")
    for r in cxf.itertuples(index=False):
        lines.append(f"  R_m {r.mass_ratio:<10.4g} n = {r.fill_constant:.4g} +- "
                     f"{r.fill_constant_sigma:.2g}   Cx = {r.cx:.4g} +- {r.cx_sigma:.2g}")
    for name, items in rep.get("dropped_inputs", {}).items():
        for d in items:
            lines.append(f"kernel of {name}: {d['input']} dropped ({d['reason']})")
    for name, items in rep.get("length_scale_at_lower_bound", {}).items():
        for d in items:
            lines.append(f"kernel of {name}: {d['input']} {d['reason']}")
    lines += ["", "Runs left out"]
    if not rep["excluded"] and not rep["left_out"]:
        lines.append("  none")
    for d in rep["excluded"]:
        lines.append(f"  {d['case_id']}: all outputs ({d['reason']})")
    for d in rep["left_out"]:
        lines.append(f"  {d['case_id']}: {d['output']} ({d['reason']})")
    lines += ["", "Cross-validation (out-of-sample errors, output units)",
              f"  {'output':<22}{'scheme':<10}{'n':>5}{'rmse':>11}{'mae':>11}{'max':>11}"
              f"{'cover1s':>9}{'band1s':>12}{'cover2s':>9}{'band2s':>12}{'sigma x':>9}"]
    for name, sc in rep["cv_scores"].items():
        if sc is None:
            lines.append(f"  {name:<22}too few runs for cross-validation")
            continue
        b1, b2 = sc.get("band_1sigma"), sc.get("band_2sigma")
        band1 = f"{b1[0]:.2f}-{b1[1]:.2f}" if b1 else "-"
        band2 = f"{b2[0]:.2f}-{b2[1]:.2f}" if b2 else "-"
        factor = sc.get("calibration_factor")
        lines.append(f"  {name:<22}{sc['scheme']:<10}{sc['n']:>5}{_fmt(sc['rmse']):>11}"
                     f"{_fmt(sc['mae']):>11}{_fmt(sc['max_abs']):>11}"
                     f"{_fmt(sc['coverage_1sigma'], '.2f'):>9}{band1:>12}"
                     f"{_fmt(sc.get('coverage_2sigma'), '.2f'):>9}{band2:>12}"
                     f"{_fmt(factor, '.3g'):>9}")
    lines.append("  (cover1s/2s: share of held-out runs inside the calibrated predictive 1- and "
                 "2-sigma, judged against the factor\n   fitted without them; band: 90 % "
                 "binomial band around 0.683 / 0.954 for that many runs; sigma x: the\n   "
                 "calibration factor: RMS z-score when > 1, or the 68.3 % quantile of |z| "
                 "when the coverage misses the band)")
    lines += ["", "Fitted run-to-run scatter (noise sigma)"]
    for name, v in rep["noise_sigma"].items():
        lines.append(f"  {name:<22}{_fmt(v)}")
    lines += ["", "Physics checks"]
    for name, v in rep["physics_checks"].items():
        lines.append(f"  {name:<34}{v}")
    warned = {k: v for k, v in rep["fit_warnings"].items() if v}
    if warned:
        lines += ["", "Optimizer warnings"]
        for name, msgs in warned.items():
            lines += [f"  {name}: {m}" for m in msgs]
    lines += ["", "Residuals (observed - fitted; cv = leave-out prediction)",
              f"  {'output':<6}{'case_id':<28}{'alpha_deg':>10}{'q_pa':>10}{'observed':>11}"
              f"{'fitted':>11}{'sigma':>10}{'cv':>11}"]
    for r in rep["residuals"]["static"]:
        lines.append(f"  {r['output']:<6}{r['case_id']:<28}"
                     f"{math.degrees(r['alpha_rad']):>10.3f}{r['dynamic_pressure_pa']:>10.1f}"
                     f"{_fmt(r['value']):>11}{_fmt(r['fitted']):>11}"
                     f"{_fmt(r['fitted_sigma'], '.2g'):>10}{_fmt(r['cv_prediction']):>11}")
    for r in rep["residuals"]["cx"]:
        lines.append(f"  {'cx':<6}{r['case_id']:<28}{'R_m=' + _fmt(r['mass_ratio']):>20}"
                     f"{_fmt(r['observed']):>11}{_fmt(r['fitted']):>11}{'':>10}"
                     f"{_fmt(r['cv_prediction']):>11}")
    return "\n".join(lines) + "\n"


def write_fit(result: FitResult, directory: str | os.PathLike, *, plots: bool = True
              ) -> dict[str, Path | list[Path]]:
    """Write the table, ``fit_report.json``, ``fit_report.txt`` and (optionally) the plots.

    Every file is written atomically; ``directory`` is created if needed.

    Parameters
    ----------
    result : FitResult
        The fit to write (:func:`~parafsi.surrogate.fit_aero_table`).
    directory : path-like
        Output directory: the AeroTable files (:meth:`AeroTable.write`) and the two reports
        go here, the plots into its ``plots/`` subdirectory.
    plots : bool, default: True
        Also draw the PNG plots (:func:`~parafsi.surrogate.plots.write_plots`); False
        skips matplotlib.

    Returns
    -------
    dict
        ``table`` (header path), ``report_json``, ``report_text`` and ``plots`` (list).
    """
    out = Path(directory)
    paths: dict[str, Path | list[Path]] = {"table": result.table.write(out)}
    paths["report_json"] = atomic_write_json(out / REPORT_JSON, result.report)
    paths["report_text"] = atomic_write_text(out / REPORT_TEXT, report_text(result))
    if plots:
        from .plots import write_plots

        paths["plots"] = write_plots(result, out / PLOTS_DIR)
    else:
        paths["plots"] = []
    return paths
