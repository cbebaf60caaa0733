"""``parafsi predict``: impact point, target circle and release decision for one release.

Reads a case file (its [descent] and [payload] tables), an AeroTable directory, a wind
profile CSV and the release fix; runs the deterministic 9-DOF prediction and the Monte Carlo;
prints the impact, the circle radius with its probability and the GO/NO-GO decision; writes
``prediction.json`` and ``prediction.png`` into the output folder.
"""

from __future__ import annotations

import argparse
import io
import math
from pathlib import Path
from typing import Any

from .._exceptions import ParameterError

__all__ = ["add_args", "run"]


def _floats(text: str, n: int, what: str) -> list[float]:
    parts = [p.strip() for p in text.split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected {what} ({n} comma-separated numbers), "
                                         f"got {text!r}")
    return values


def add_descent_inputs(parser: argparse.ArgumentParser) -> None:
    """The options every descent command reads: ``--case``, ``--table``, ``--wind``
    (``parafsi predict`` and ``parafsi plan``)."""
    parser.add_argument("--case", required=True, metavar="CASE.toml",
                        help="case file ([payload], [descent]; a [sweep] uses its "
                             "finite-mass case, else its base)")
    parser.add_argument("--table", required=True, metavar="TABLE_DIR",
                        help="AeroTable directory (parafsi fit output)")
    parser.add_argument("--wind", required=True, metavar="WIND",
                        help="wind profile, CSV or JSON: altitude above ground, speed and "
                             "direction the wind blows from, or north/east components "
                             "(docs/formats.md)")


def add_monte_carlo_options(parser: argparse.ArgumentParser) -> None:
    """``--samples``, ``--seed`` and ``--model``, each defaulting to the case's
    ``[descent]`` value (``parafsi predict`` and ``parafsi plan``)."""
    parser.add_argument("--samples", type=int, default=None,
                        help="Monte Carlo samples (default descent.mc_samples)")
    parser.add_argument("--seed", type=int, default=None,
                        help="Monte Carlo seed (default descent.mc_seed)")
    parser.add_argument("--model", choices=("9dof", "6dof", "3dof"), default=None,
                        help="descent model (default descent.model)")


def add_args(parser: argparse.ArgumentParser) -> None:
    """Options of ``parafsi predict``."""
    add_descent_inputs(parser)
    parser.add_argument("--release", required=True, metavar="LAT,LON,HEIGHT_M",
                        type=lambda s: _floats(s, 3, "LAT,LON,HEIGHT_M"),
                        help="release fix: latitude, longitude [deg], height above ground [m]")
    parser.add_argument("--release-velocity", metavar="VN,VE,VD", default=None,
                        type=lambda s: _floats(s, 3, "VN,VE,VD"),
                        help="measured ground velocity at release [m/s] (default from "
                             "descent.release_platform)")
    area = parser.add_mutually_exclusive_group()
    area.add_argument("--area", metavar="AREA.geojson", default=None,
                      help="landing area: GeoJSON polygon, or point with radius_m")
    area.add_argument("--area-circle", metavar="LAT,LON,RADIUS_M", default=None,
                      type=lambda s: _floats(s, 3, "LAT,LON,RADIUS_M"),
                      help="circular landing area")
    parser.add_argument("-o", "--output", default="prediction", metavar="DIR",
                        help="output folder (default: ./prediction)")
    add_monte_carlo_options(parser)
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a case value, e.g. descent.turbulence=true")
    parser.add_argument("--dask", default=None, metavar="tcp://HOST:PORT",
                        help="run the Monte Carlo's chunks of samples on this Dask scheduler "
                             "(docs/hpc.md); default: here")


def _pick_case(sweep) -> Any:
    for case in sweep.cases():
        if case.case.kind == "finite_mass":
            return case
    return sweep.base


def _release(args, cfg, wind) -> Any:
    from ..dynamics import Release

    lat, lon, height = args.release
    d = cfg.descent
    try:
        if args.release_velocity is not None:
            base = Release(latitude_deg=lat, longitude_deg=lon, height_m=height)
            return base.with_velocity(args.release_velocity)
        if d.release_platform == "aircraft":
            return Release.aircraft(lat, lon, height, airspeed_m_s=d.aircraft_airspeed_m_s,
                                    heading_rad=d.aircraft_heading_rad, wind=wind)
        return Release.balloon(lat, lon, height,
                               wind=wind if d.release_platform == "balloon_free" else None)
    except ParameterError as err:
        raise ParameterError(f"--release {lat},{lon},{height}: {err}") from err


def _plot(path: Path, result, prediction, area, decision) -> None:
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    from .._io import atomic_write_bytes

    fig = Figure(figsize=(7.0, 6.5), dpi=120)
    ax = fig.add_subplot(1, 1, 1)
    y = result.y
    ax.plot(y[:, 1], y[:, 0], color="0.3", lw=1.2, label="nominal ground track")
    ax.plot([0.0], [0.0], marker="^", color="k", ls="none", label="release point")
    pts = prediction.impacts_ne_m
    ax.scatter(pts[:, 1], pts[:, 0], s=4, color="tab:blue", alpha=0.35, lw=0,
               label=f"Monte Carlo impacts ({prediction.n_samples})")
    t = [2 * math.pi * k / 256 for k in range(257)]
    cn, ce = prediction.mean_ne_m
    r = prediction.radius_m
    ax.plot([ce + r * math.sin(a) for a in t], [cn + r * math.cos(a) for a in t],
            color="tab:red", ls="--", lw=1.5,
            label=f"target circle r = {r:.1f} m ({prediction.probability:.0%})")
    ax.plot([ce], [cn], marker="o", color="tab:red", ls="none", label="predicted impact")
    if area is not None:
        from ..dynamics.decision import CircleArea

        rings = [area.outline_ne_m()] if isinstance(area, CircleArea) else area.outlines_ne_m()
        for i, ring in enumerate(rings):
            ax.plot(ring[:, 1], ring[:, 0], color="tab:green", lw=1.5,
                    label="landing area" if i == 0 else None)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east of release [m]")
    ax.set_ylabel("north of release [m]")
    title = f"Impact prediction, {prediction.n_samples} samples"
    if decision is not None:
        title += f": {'GO' if decision.go else 'NO-GO'} ({decision.fraction:.0%} inside)"
    ax.set_title(title)
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    atomic_write_bytes(path, buf.getvalue())


def run(args: argparse.Namespace) -> int:
    """Run ``parafsi predict``."""
    import dataclasses

    from .._io import atomic_write_json
    from ..config import load_sweep
    from ..dynamics import (
        Atmosphere,
        DescentSimulation,
        DescentSystem,
        prediction_document,
        read_wind_file,
    )
    from ..dynamics.decision import CircleArea, decide_release, read_landing_area
    from ..dynamics.montecarlo import MonteCarloSettings, Uncertainty, monte_carlo
    from ..dynamics.table_uncertainty import table_uncertainties, uncertainty_lines
    from ..surrogate import AeroTable
    from ._progress import progress_bar

    sweep = load_sweep(args.case, overrides=args.set)
    cfg = _pick_case(sweep)
    d = cfg.descent
    table = AeroTable.read(args.table)
    wind = read_wind_file(args.wind, roughness_length_m=d.wind_roughness_length_m)
    release = _release(args, cfg, wind)
    atmosphere = Atmosphere(ground_pressure_pa=d.ground_pressure_pa,
                            ground_temperature_k=d.ground_temperature_k)
    system = DescentSystem.from_case(cfg)
    model = args.model or d.model
    mc = MonteCarloSettings.from_case(cfg)
    if args.samples is not None or args.seed is not None:
        mc = dataclasses.replace(mc, n_samples=mc.n_samples if args.samples is None
                                 else args.samples,
                                 seed=mc.seed if args.seed is None else args.seed)
    result = DescentSimulation(system, table, wind=wind, atmosphere=atmosphere,
                               model=model).run(release)
    with progress_bar("Monte Carlo", quiet=getattr(args, "quiet", False)) as progress:
        pred = monte_carlo(release, wind, table, system, Uncertainty.from_case(cfg),
                           atmosphere=atmosphere, model=model, settings=mc, nominal=False,
                           progress=progress, scheduler=args.dask)
    frame = pred.frame
    area = None
    if args.area is not None:
        area = read_landing_area(args.area, frame)
    elif args.area_circle is not None:
        lat, lon, radius = args.area_circle
        area = CircleArea.from_geodetic(lat, lon, radius, frame)
    decision = (decide_release(pred, area, threshold=d.go_threshold, wind=wind,
                               release_height_m=release.height_m) if area else None)
    entered = table_uncertainties(table, system, Uncertainty.from_case(cfg),
                                  atmosphere=atmosphere)
    imp = result.impact
    out = Path(args.output)
    doc = prediction_document(
        case_id=cfg.case_id, model=model, release=release, result=result, prediction=pred,
        settings=mc, decision=decision, area=area,
        inputs={"case": str(args.case), "table": str(args.table), "wind": str(args.wind),
                "table_source": table.source, "table_uncertainties": entered})
    atomic_write_json(out / "prediction.json", doc)
    _plot(out / "prediction.png", result, pred, area, decision)
    print(f"impact (nominal, {model}): {imp.latitude_deg:.7f}, {imp.longitude_deg:.7f}  "
          f"({imp.north_m:+.1f} m N, {imp.east_m:+.1f} m E of release) after "
          f"{imp.time_s:.2f} s at {imp.speed_m_s:.1f} m/s")
    print(f"target circle: centre {pred.latitude_deg:.7f}, {pred.longitude_deg:.7f}, "
          f"radius {pred.radius_m:.1f} m with probability {pred.probability:.0%} "
          f"({pred.n_samples} samples, seed {mc.seed}"
          + (f", {pred.n_failed} without impact under canopy, of them "
             f"{pred.n_not_deployed} not deployed, counted outside" if pred.n_failed else "")
          + ")")
    print("table uncertainties in the circle (1-sigma as drawn per sample):")
    for line in uncertainty_lines(entered):
        print(line)
    if decision is None:
        print("decision: no landing area given (--area or --area-circle)")
    else:
        print(f"decision: {decision.reason}")
    print(f"wrote {out / 'prediction.json'} and {out / 'prediction.png'}")
    return 0
