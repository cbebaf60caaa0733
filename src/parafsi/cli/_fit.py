"""``parafsi fit SUMMARY_DIR -o TABLE_DIR``: fit the AeroTable from post-processed runs."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from ._progress import progress_bar


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("summary_dir", type=Path, metavar="SUMMARY_DIR",
                        help="output of 'parafsi post' (summary.csv + <case_id>/history.csv)")
    parser.add_argument("-o", "--output", type=Path, required=True, metavar="TABLE_DIR",
                        help="folder for the AeroTable, the fit report and the plots")
    parser.add_argument("--alpha-step-deg", type=float, default=1.0,
                        help="angle-of-attack grid step of the table [deg] (default 1)")
    parser.add_argument("--alpha-margin-deg", type=float, default=10.0,
                        help="the grid extends this far beyond the largest sampled angle; "
                             "those rows are flagged extrapolated [deg] (default 10)")
    parser.add_argument("--dynamic-pressure", choices=("auto", "always", "never"),
                        default="auto",
                        help="use dynamic pressure as a second input: auto when the runs' "
                             "q spans more than --min-q-span (default auto)")
    parser.add_argument("--min-q-span", type=float, default=0.2,
                        help="relative q span (max - min) / median that makes q an input "
                             "under auto (default 0.2)")
    parser.add_argument("--opening-end", type=float, default=None,
                        help="last t/t_fill of the opening table (default: where the "
                             "runs' steady windows start, at least 2)")
    parser.add_argument("--restarts", type=int, default=2,
                        help="extra GP optimizer starts (default 2)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")


def run(args: argparse.Namespace) -> int:
    from ..surrogate.fit import FitSettings, fit_summary_dir
    from ..surrogate.report import source_label, write_fit

    settings = FitSettings(alpha_step_rad=math.radians(args.alpha_step_deg),
                           alpha_margin_rad=math.radians(args.alpha_margin_deg),
                           dynamic_pressure=args.dynamic_pressure,
                           min_dynamic_pressure_span=args.min_q_span,
                           opening_end=args.opening_end, n_restarts_optimizer=args.restarts,
                           seed=args.seed)
    with progress_bar("fitting", quiet=args.quiet) as progress:
        result = fit_summary_dir(args.summary_dir, settings, progress=progress)
    paths = write_fit(result, args.output, plots=not args.no_plots)
    rep = result.report
    table = result.table
    n = rep["n_runs"]
    print(f"fit: {len(table.provenance['run_ids'])} runs used of {n['summary']} "
          f"({n['normal']} normal); source: {source_label(table.source)}")
    for d in rep["excluded"]:
        print(f"  left out {d['case_id']}: {d['reason']}")
    for d in rep["left_out"]:
        print(f"  left out {d['case_id']} for {d['output']}: {d['reason']}")
    s = rep["sampled"]["alpha_rad"]
    print(f"inputs: {', '.join(rep['inputs'])}; sampled alpha 0-{math.degrees(s[1]):.4g} deg")
    for name, sc in rep["cv_scores"].items():
        if sc is None:
            print(f"  cv {name:<21} too few runs")
            continue
        cover = ""
        if sc.get("coverage_1sigma") is not None and "band_1sigma" in sc:
            b1, b2 = sc["band_1sigma"], sc["band_2sigma"]
            cover = (f", inside 1-sigma {sc['coverage_1sigma']:.0%} (90% band "
                     f"{b1[0]:.0%}-{b1[1]:.0%}), 2-sigma {sc['coverage_2sigma']:.0%} "
                     f"(band {b2[0]:.0%}-{b2[1]:.0%})")
            if sc["calibration_rule"] != "none":
                cover += (f"; sigma x {sc['calibration_factor']:.3g} ({sc['calibration_rule']}"
                          f", raw 1-sigma {sc['coverage_1sigma_raw']:.0%})")
        print(f"  cv {name:<21} {sc['scheme']}: rmse {sc['rmse']:.3g}, "
              f"max {sc['max_abs']:.3g}{cover}")
    for name, items in rep.get("dropped_inputs", {}).items():
        for d in items:
            print(f"  {name}: {d['input']} dropped from its kernel ({d['reason']})")
    cx_frame = table.opening_cx
    rm = cx_frame["mass_ratio"].to_numpy()
    picks = sorted({0, rm.size // 2, rm.size - 1})
    parts = [f"{cx_frame['fill_constant'].iloc[i]:.4g} +- "
             f"{cx_frame['fill_constant_sigma'].iloc[i]:.2g} at R_m {rm[i]:.3g}" for i in picks]
    print(f"fill constant n(R_m) = {'; '.join(parts)}")
    print(f"Cx(R_m={table.mass_ratio_range[0]:.3g}) = "
          f"{float(table.cx(table.mass_ratio_range[0], warn=False)):.4g}")
    bad = [k for k, v in rep["physics_checks"].items() if v is False]
    if bad:
        print(f"warning: physics checks failed: {', '.join(bad)} (see the report)")
    plots = f" and {len(paths['plots'])} plots (plots/)" if paths["plots"] else ""
    print(f"wrote {Path(paths['table']).name} + 3 CSV tables, {paths['report_json'].name}, "
          f"{paths['report_text'].name}{plots} in {args.output}")
    return 0
