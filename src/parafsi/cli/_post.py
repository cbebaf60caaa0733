"""``parafsi post RUN_DIR... -o OUT``: summary table, per-run histories and inflation plots.

Each RUN_DIR is a run directory (LS-DYNA outputs or the embedded model's native files, with
or without ``case.json``) or a sweep directory (its ``manifest.csv`` cases, or every
sub-directory holding results). Writes ``OUT/summary.csv``, ``OUT/<case_id>/history.csv``
and ``OUT/<case_id>/inflation.png``. A run that ended in error or has no usable force is
listed with its status and reason and left out of the metrics, never dropped.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._exceptions import ParafsiError, ParameterError, ReadError
from ._progress import progress_bar

__all__ = ["add_args", "expand_run_dirs", "measure_run", "run"]

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0),
         "-x": (-1.0, 0.0, 0.0), "-y": (0.0, -1.0, 0.0), "-z": (0.0, 0.0, -1.0)}


def add_args(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``parafsi post``."""
    from ..postprocess import DEFAULT_RESOLUTION, UNIT_SYSTEMS

    parser.add_argument("run_dirs", nargs="+", metavar="RUN_DIR",
                        help="run directory (LS-DYNA or embedded) or sweep directory")
    parser.add_argument("-o", "--out", required=True, metavar="OUT",
                        help="output folder (created; files in it are replaced)")
    parser.add_argument("--axis", default=None, metavar="AXIS",
                        help="free-stream direction for the projected area: x, y, z, -z or "
                             "'ux,uy,uz' (default: from case.json, +Z without it)")
    parser.add_argument("--unit-system", default=None, choices=sorted(UNIT_SYSTEMS),
                        help="deck unit system when case.json does not say (default "
                             "kg-m-s, stated as an assumption)")
    parser.add_argument("--parts", default=None, metavar="ID,...",
                        help="canopy part ids or titles in the d3plot (default: from "
                             "case.json or the part titles)")
    parser.add_argument("--filter-hz", type=float, default=None, metavar="HZ",
                        help="low-pass the force before the metrics (zero-phase "
                             "Butterworth); no filter by default")
    parser.add_argument("--resolution", type=int, default=DEFAULT_RESOLUTION, metavar="N",
                        help=f"projected-area raster pixels across the canopy (default "
                             f"{DEFAULT_RESOLUTION})")
    parser.add_argument("--no-plot", action="store_true", help="do not draw inflation.png")
    parser.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                        help="read runs in N local processes (default 1)")
    parser.add_argument("--dask", default=None, metavar="ADDRESS",
                        help="read runs on a Dask cluster, e.g. tcp://host:8786 (default: "
                             "none; see docs/hpc.md)")


def _axis(text: str | None) -> tuple[float, float, float] | None:
    if text is None:
        return None
    t = text.strip().lower()
    if t in _AXES:
        return _AXES[t]
    try:
        vals = tuple(float(x) for x in t.split(","))
    except ValueError:
        vals = ()
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals) or not any(vals):
        raise ParameterError(f"--axis must be x, y, z, -x, -y, -z or three numbers "
                             f"'ux,uy,uz' (not all zero). Got {text!r} instead.")
    return vals  # type: ignore[return-value]


def _has_results(d: Path) -> bool:
    """Result files other than logs (a sweep folder may hold Slurm ``*.out`` logs)."""
    from ..postprocess._run import detect_files

    return bool(set(detect_files(d)) - {"log"})


def expand_run_dirs(paths: list[str]) -> list[Path]:
    """Run directories of the arguments: sweeps expand to their case directories."""
    out: list[Path] = []
    for text in paths:
        p = Path(text)
        if not p.is_dir():
            raise ReadError(f"{text!r}: no such run or sweep directory.")
        manifest = p / "manifest.csv"
        if manifest.is_file() and not _has_results(p):
            with open(manifest, newline="", encoding="utf-8") as fh:
                rows = list(csv.DictReader(fh))
            for row in rows:
                sub = row.get("directory") or row.get("case_id") or ""
                d = (p / sub) if not Path(sub).is_absolute() else Path(sub)
                out.append(d if d.is_dir() else p / (row.get("case_id") or sub))
            continue
        if _has_results(p) or (p / "case.json").is_file():
            out.append(p)
            continue
        subs = sorted(d for d in p.iterdir() if d.is_dir() and (
            (d / "case.json").is_file() or _has_results(d)))
        if not subs and any(True for _ in p.iterdir()):
            from ..postprocess._run import detect_files

            if detect_files(p):  # only logs: still a run (status from them)
                out.append(p)
                continue
        if not subs:
            raise ReadError(f"{p}: neither a run directory (no LS-DYNA or embedded results) "
                            "nor a sweep directory (no manifest.csv, no case sub-directory).")
        out.extend(subs)
    return out


def _fmt(v: float, unit: str, digits: int = 4) -> str:
    return f"{v:.{digits}g} {unit}".strip() if v is not None and math.isfinite(v) else "-"


@dataclass(frozen=True, kw_only=True)
class _Options:
    """What every run is read and measured with (pickled to worker processes / Dask)."""

    unit_system: str | None
    axis: tuple[float, float, float] | None
    parts: list[str] | None
    resolution: int
    filter_hz: float | None


def measure_run(d: Path, opts: _Options, progress: Any = None) -> tuple[Any, Any, str]:
    """Read one run and compute its metrics: ``(result | None, metrics | None, reason)``.

    A module-level function so that ``--jobs`` and ``--dask`` can run it elsewhere; an
    unreadable run gives ``(None, None, "not readable: ...")`` instead of raising.
    """
    from ..postprocess import inflation_metrics, read_run

    try:
        result = read_run(d, unit_system=opts.unit_system, axis=opts.axis, parts=opts.parts,
                          resolution=opts.resolution, progress=progress)
    except ReadError as err:
        return None, None, f"not readable: {err}"
    metrics = None
    reason = ""
    if result.status == "error":
        reason = f"solver error, left out of the metrics: {result.message}"
    elif not (result.has("opening_force_n") or result.has("projected_area_m2")):
        reason = "no usable force or projected area, left out of the metrics"
    else:
        try:
            metrics = inflation_metrics(result, filter_hz=opts.filter_hz)
        except ReadError as err:
            reason = f"metrics not computed: {err}"
    return result, metrics, reason


def _measure_all(dirs: list[Path], opts: _Options, args: argparse.Namespace
                 ) -> list[tuple[Any, Any, str]]:
    from .._dask import check_scheduler, map_items

    if args.jobs < 1:
        raise ParameterError(f"--jobs must be an integer >= 1. Got {args.jobs} instead.")
    scheduler = check_scheduler(args.dask)
    with progress_bar("post", quiet=args.quiet) as progress:
        if scheduler is not None or args.jobs > 1:
            return map_items(measure_run, dirs, scheduler=scheduler, jobs=args.jobs,
                             progress=progress, args=(opts,))
        out = []
        steps = 1000 * len(dirs)  # each run: its d3plot states drive the bar within it
        for k, d in enumerate(dirs):
            progress(1000 * k, steps)

            def inner(done: int, total: int, k: int = k) -> None:
                progress(1000 * k + (999 * done) // max(total, 1), steps)

            out.append(measure_run(d, opts, inner))
        progress(steps, steps)
        return out


def _tunnel_check(d: Path, out: Path) -> bool:
    """An empty-tunnel run: print and write its deviation from u = V, p = PREF
    (``parafsi.postprocess.tunnel``) and return True; any other run: False."""
    import json

    from .._io import atomic_write_text
    from ..config import read_case_json
    from ..postprocess.tunnel import check_empty_tunnel

    if not (d / "case.json").is_file():
        return False
    try:
        cfg, _ = read_case_json(d)
    except (ParafsiError, OSError, ValueError):
        return False                          # not readable as a parafsi case: post reads it
    if cfg.case.kind != "empty_tunnel":
        return False
    try:
        check = check_empty_tunnel(d)
    except ReadError as err:
        print(f"{cfg.case_id:28s} tunnel   unknown    not readable: {err}")
        return True
    s = check.summary()
    atomic_write_text(out / cfg.case_id / "tunnel_check.json", json.dumps(s, indent=2) + "\n")
    atomic_write_text(out / cfg.case_id / "tunnel_history.csv", check.history_csv())
    verdict = "PASS" if check.passed else "FAIL"
    print(f"{cfg.case_id:28s} tunnel   {verdict:10s} after {s['settled_from_s']:.3g} s "
          f"({s['n_settled_states']} states): max |u - V| {100 * s['velocity_deviation']:.2f} "
          f"% of V (tolerance {100 * s['velocity_tolerance']:g} %), max |p - PREF| "
          f"{100 * s['pressure_deviation']:.1f} % of q (tolerance "
          f"{100 * s['pressure_tolerance']:g} %)")
    return True


def run(args: argparse.Namespace) -> int:
    """Post-process the runs and write the summary, histories and plots."""
    from ..postprocess import summary_row, write_history, write_summary
    from ..postprocess._plot import plot_inflation

    parts = [p.strip() for p in args.parts.split(",") if p.strip()] if args.parts else None
    opts = _Options(unit_system=args.unit_system, axis=_axis(args.axis), parts=parts,
                    resolution=args.resolution, filter_hz=args.filter_hz)
    out = Path(args.out)
    dirs = expand_run_dirs(args.run_dirs)
    dirs = [d for d in dirs if not _tunnel_check(d, out)]
    rows = []
    used: set[str] = set()
    n_metrics = 0
    lines = []
    for d, (result, metrics, reason) in zip(dirs, _measure_all(dirs, opts, args),
                                             strict=True):
        if result is None:
            rows.append({"case_id": d.name, "source": "", "status": "unknown",
                         "reason": reason})
            lines.append(f"{d.name:28s} {'?':8s} {'unknown':10s} {reason}")
            continue
        name = result.case_id
        while name in used:
            name = f"{name}_{len(used)}"
        used.add(name)
        rows.append(summary_row(result, metrics, reason=reason))
        if metrics is not None and math.isfinite(metrics.peak_force_n):
            n_metrics += 1
        case_dir = out / name
        write_history(case_dir / "history.csv", result)
        if not args.no_plot:
            plot_inflation(case_dir / "inflation.png", result, metrics)
        if metrics is not None and not math.isfinite(metrics.peak_force_n):
            m = metrics
            text = (f"no force; projected area max {_fmt(m.max_projected_area_m2, 'm2')} "
                    f"at {_fmt(m.time_max_projected_area_s, 's', 3)}, steady "
                    f"{_fmt(m.steady_projected_area_m2, 'm2')}")
        elif metrics is not None:
            m = metrics
            text = (f"peak {_fmt(m.peak_force_n, 'N')} at {_fmt(m.peak_time_s, 's', 3)}, "
                    f"steady {_fmt(m.steady_force_n, 'N')}, Cd0 {_fmt(m.cd0, '', 3)}, "
                    f"Cx {_fmt(m.cx, '', 3)}, fill {_fmt(m.fill_time_s, 's', 3)}, "
                    f"Dp/D0 {_fmt(m.dp_over_d0, '', 3)}")
        else:
            text = reason
        lines.append(f"{name:28s} {result.source:8s} {result.status:10s} {text}")
        if result.missing:
            lines.append(f"{'':28s} missing for the metrics: {'; '.join(result.missing)}")
        for p in result.problems:
            lines.append(f"{'':28s} not read: {p}")
    summary = write_summary(out / "summary.csv", rows)
    for line in lines:
        print(line)
    print(f"wrote {summary} ({len(rows)} runs: {n_metrics} with force metrics, "
          f"{len(rows) - n_metrics} listed with their status and reason)", file=sys.stdout)
    return 0
