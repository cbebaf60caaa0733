"""``parafsi fit SUMMARY_DIR -o TABLE_DIR``: fit the AeroTable from post-processed runs."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from .._exceptions import ParameterError
from ._progress import progress_bar

#: Most angle-of-attack rows an AeroTable may get (--alpha-step-deg is refused beyond).
MAX_ALPHA_ROWS = 100_000


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("summary_dir", type=Path, metavar="SUMMARY_DIR",
                        help="output of 'parafsi post' (summary.csv + <case_id>/history.csv)")
    parser.add_argument("-o", "--output", required=True, metavar="TABLE_DIR",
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
    parser.add_argument("--suggest", type=int, default=None, metavar="N",
                        help="also propose the N next runs that most reduce the table's "
                             "uncertainty over the descent envelope (needs --suggest-case); "
                             "written as TABLE_DIR/suggested_cases.toml for parafsi decks")
    parser.add_argument("--suggest-case", type=Path, default=None, metavar="CASE.toml",
                        help="case file of the descent (payload, deployment, [descent]) "
                             "whose envelope weights the suggestion")
    parser.add_argument("--suggest-height", type=float, default=150.0, metavar="M",
                        help="release height of the envelope's descents [m] (default 150)")
    parser.add_argument("--suggest-wind", type=Path, default=None, metavar="WIND.csv",
                        help="wind profile of the envelope's descents (default calm)")


def _suggest(args: argparse.Namespace, result) -> None:
    from .._io import atomic_write_text
    from ..config import load_sweep
    from ..surrogate.suggest import (
        descent_envelope,
        plot_suggestion,
        suggest_runs,
        suggestion_case_text,
    )

    sweep = load_sweep(args.suggest_case)
    cases = sweep.cases()
    base = next((c for c in cases if c.case.kind == "finite_mass"), sweep.base)
    wind = None
    if args.suggest_wind is not None:
        from ..dynamics import read_wind_csv

        wind = read_wind_csv(args.suggest_wind,
                             roughness_length_m=base.descent.wind_roughness_length_m)
    env = descent_envelope(base, result.table, height_m=args.suggest_height, wind=wind)
    sug = suggest_runs(result, env, args.suggest, payload_mass_kg=base.payload.mass_kg)
    out = Path(args.output)
    path = atomic_write_text(out / "suggested_cases.toml",
                             suggestion_case_text(base, sug, source=str(args.summary_dir)))
    before, after = sum(sug.imse_before.values()), sum(sug.imse_after.values())
    print(f"suggest: {len(sug.cases)} next runs over the descent envelope "
          f"({env.source}); envelope-integrated variance {before:.3g} -> {after:.3g} "
          f"({after / before:.0%})")
    for k, r in enumerate(sug.cases.itertuples(index=False)):
        print(f"  {k + 1}: angle of attack {math.degrees(r.angle_of_attack_rad):.4g} deg, "
              f"{r.speed_m_s:.4g} m/s (q {r.dynamic_pressure_pa:.4g} Pa), payload "
              f"{r.payload_mass_kg:.5g} kg")
    print(f"  wrote {path} (parafsi decks {path} -o DECKS)")
    if not args.no_plots:
        plot_suggestion(result, sug, out / "plots" / "suggestion.png")


def run(args: argparse.Namespace) -> int:
    from ..surrogate.fit import FitSettings, fit_summary_dir
    from ..surrogate.report import source_label, write_fit

    if args.alpha_step_deg > 0 and math.isfinite(args.alpha_step_deg):
        rows = (90.0 + max(args.alpha_margin_deg, 0.0)) / args.alpha_step_deg
        if rows > MAX_ALPHA_ROWS:
            raise ParameterError(
                f"--alpha-step-deg {args.alpha_step_deg:g}: the table would have about "
                f"{rows:.3g} angle-of-attack rows (up to 90 deg + the margin), more than the "
                f"limit {MAX_ALPHA_ROWS}; use a step >= "
                f"{(90.0 + max(args.alpha_margin_deg, 0.0)) / MAX_ALPHA_ROWS:.2g} deg.")
    settings = FitSettings(alpha_step_rad=math.radians(args.alpha_step_deg),
                           alpha_margin_rad=math.radians(args.alpha_margin_deg),
                           dynamic_pressure=args.dynamic_pressure,
                           min_dynamic_pressure_span=args.min_q_span,
                           opening_end=args.opening_end, n_restarts_optimizer=args.restarts,
                           seed=args.seed)
    if args.suggest is not None:
        if args.suggest < 1:
            raise ParameterError(f"--suggest must be a number of runs >= 1; got "
                                 f"{args.suggest}.")
        if args.suggest_case is None:
            raise ParameterError("--suggest needs --suggest-case CASE.toml: the descent whose "
                                 "envelope (angles of attack, dynamic pressures) the next "
                                 "runs should cover.")
        if not args.suggest_height > 0:
            raise ParameterError(f"--suggest-height must be > 0 m; got "
                                 f"{args.suggest_height} m.")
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
    if args.suggest is not None:
        _suggest(args, result)
    plots = f" and {len(paths['plots'])} plots (plots/)" if paths["plots"] else ""
    print(f"wrote {Path(paths['table']).name} + 3 CSV tables, {paths['report_json'].name}, "
          f"{paths['report_text'].name}{plots} in {args.output}")
    return 0
