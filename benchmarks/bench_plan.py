"""Release-region evaluation on a 200 x 200 grid of release points after one Monte Carlo
cloud, against direct evaluation (one Monte Carlo per grid node), measured in the same run.

The case is the seed's test 2 (251 m, examples/paper_dgb.toml, examples/aero_table,
examples/wind_profile.csv, examples/landing_area.geojson) with the default uncertainties and
the case's sample count. Timed:

1. the cloud: one ``monte_carlo`` at the area's centroid;
2. the region from the cloud: both criteria on the N x N grid (scanline point-in-area counts
   and the exact disc overlap) plus both region polygons -- the target is < 1 s;
3. direct evaluation: ``monte_carlo`` at a few grid nodes, extrapolated to N x N nodes (each
   node costs one Monte Carlo; running all 40 000 would take hours), plus the probability
   and overlap of those clouds.

    .venv/bin/python benchmarks/bench_plan.py [--grid 200] [--direct-nodes 3]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from parafsi.config import load_sweep
from parafsi.dynamics import (
    Atmosphere,
    DescentSystem,
    LocalFrame,
    MonteCarloSettings,
    Release,
    Uncertainty,
    monte_carlo,
    read_landing_area,
    read_wind_file,
)
from parafsi.dynamics.planning import (
    _grid_axes,
    area_centroid_ne_m,
    grid_overlap,
    grid_probability,
    points_inside,
    region_polygon,
)
from parafsi.surrogate import AeroTable

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
HEIGHT_M = 251.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=200, help="nodes per side")
    parser.add_argument("--direct-nodes", type=int, default=3,
                        help="grid nodes evaluated directly (extrapolated to the grid)")
    parser.add_argument("--repeat", type=int, default=5, help="repetitions of the region")
    args = parser.parse_args()
    cfg = load_sweep(EXAMPLES / "paper_dgb.toml").base
    d = cfg.descent
    table = AeroTable.read(EXAMPLES / "aero_table")
    wind = read_wind_file(EXAMPLES / "wind_profile.csv")
    system = DescentSystem.from_case(cfg)
    atm = Atmosphere(ground_pressure_pa=d.ground_pressure_pa,
                     ground_temperature_k=d.ground_temperature_k)
    unc = Uncertainty.from_case(cfg)
    mc = MonteCarloSettings.from_case(cfg)
    probe = LocalFrame(latitude_deg=40.0, longitude_deg=116.0)
    cen = area_centroid_ne_m(read_landing_area(EXAMPLES / "landing_area.geojson", probe))
    lat, lon = probe.to_geodetic(*cen)
    frame = LocalFrame(latitude_deg=float(lat), longitude_deg=float(lon))
    area = read_landing_area(EXAMPLES / "landing_area.geojson", frame)

    def cloud(p_ne):
        la, lo = frame.to_geodetic(*p_ne)
        rel = Release(latitude_deg=float(la), longitude_deg=float(lo), height_m=HEIGHT_M)
        return monte_carlo(rel, wind, table, system, unc, atmosphere=atm, settings=mc,
                           nominal=False).impacts_ne_m

    cloud(np.zeros(2))                                         # compile / load the kernels
    t = time.perf_counter()
    offsets = cloud(np.zeros(2))
    t_cloud = time.perf_counter() - t
    north, east = _grid_axes(area, offsets, args.grid, 0.05)
    mean = offsets.mean(axis=0)
    radius = float(np.quantile(np.linalg.norm(offsets - mean, axis=1), mc.probability))
    times = []
    for _ in range(args.repeat):
        t = time.perf_counter()
        prob = grid_probability(area, offsets, north, east)
        nn, ee = np.meshgrid(north, east, indexing="ij")
        over = grid_overlap(area, np.stack([nn + mean[0], ee + mean[1]], axis=-1), radius)
        go = region_polygon(north, east, over, d.go_threshold)
        pr = region_polygon(north, east, prob, d.landing_probability)
        times.append(time.perf_counter() - t)
    t_region = float(np.median(times))
    rng = np.random.default_rng(1)
    t = time.perf_counter()
    for j, k in rng.integers(0, args.grid, (args.direct_nodes, 2)):
        p = np.array([north[j], east[k]])
        pts = p + cloud(p)
        float(points_inside(area, pts).mean())
    t_node = (time.perf_counter() - t) / args.direct_nodes
    t_direct = t_node * args.grid**2
    print(f"cloud: {len(offsets)} samples in {t_cloud:.2f} s")
    print(f"region from the cloud, {args.grid} x {args.grid} grid (both criteria and "
          f"polygons): {t_region * 1e3:.0f} ms (median of {args.repeat}; target < 1000 ms)"
          f"  GO-rule region {go.area:.0f} m2, probability region {pr.area:.0f} m2")
    print(f"direct evaluation: {t_node:.2f} s per node x {args.grid**2} nodes = "
          f"{t_direct / 3600:.1f} h (extrapolated from {args.direct_nodes} nodes)")
    print(f"ratio direct / translated cloud (grid part): {t_direct / t_region:.3g}; "
          f"including the cloud: {t_direct / (t_region + t_cloud):.3g}")


if __name__ == "__main__":
    main()
