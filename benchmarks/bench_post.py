"""Projected-area speed: shell-states per second, against a per-state shapely union.

The canopy is the seed's DGB (parafsi.meshing, disk and band, ~14,000 shells at 20 mm);
its states interpolate from the folded bundle to the constructed shape, so early states
overlap heavily (folds) and late ones not at all. Measured in the same run:

* ``projected_area`` (numba raster, all states at once, both cores);
* the baseline: for each state, shapely ``unary_union`` of the projected triangles (the
  exact polygon union), on a few states, scaled per shell-state;
* the same area read end to end from a d3plot family written with lasso-python
  (``d3plot_area``: state chunks, I/O included).

The raster is also checked against the exact union: the difference must stay inside the
reported bound. Target (issue 4): >= 5 million shell-states per second.

Run: ``python benchmarks/bench_post.py [--repeat N] [--states N] [--element-size M]``.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import shapely

from parafsi._lasso import lasso_dyna
from parafsi.config import CaseConfig
from parafsi.meshing import build_structure_mesh
from parafsi.postprocess import UNIT_SYSTEMS, d3plot_area, projected_area
from parafsi.postprocess._area import shell_triangles

TARGET_SHELL_STATES_PER_S = 5.0e6


def best_of(repeat: int, fn):
    """(smallest wall time [s], last result) over ``repeat`` calls."""
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def canopy_states(element_size_m: float, n_states: int):
    cfg = CaseConfig().with_value("mesh.canopy_element_size_m", element_size_m)
    s = build_structure_mesh(cfg)
    shells = np.vstack([s.part("disk").cells, s.part("band").cells])
    used = np.unique(shells)
    remap = np.full(s.points_m.shape[0], -1)
    remap[used] = np.arange(used.size)
    shells = remap[shells]
    folded, ref = s.points_m[used], s.reference_points_m[used]
    w = np.linspace(0.0, 1.0, n_states)[:, None, None]
    return (1 - w) * folded[None] + w * ref[None], shells


def shapely_union(xyz: np.ndarray, tris: np.ndarray) -> float:
    polys = shapely.polygons(xyz[tris][:, :, :2])
    return float(shapely.unary_union(polys).area)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--states", type=int, default=40)
    ap.add_argument("--element-size", type=float, default=0.02)
    ap.add_argument("--shapely-states", type=int, default=3)
    args = ap.parse_args()

    load = os.getloadavg()[0]
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f} (timings are wall "
          "clock; other processes slow both parafsi and the baseline)")
    states, shells = canopy_states(args.element_size, args.states)
    n_sh, n_st = shells.shape[0], states.shape[0]
    print(f"canopy: {n_sh} shells, {states.shape[1]} nodes, {n_st} states "
          f"({n_sh * n_st / 1e6:.2f} M shell-states)")
    projected_area(states[:2], shells)                       # compile / load the kernel
    rates = {}
    for res in (1024, 2048):
        dt, pa = best_of(args.repeat, lambda r=res: projected_area(states, shells,
                                                                    resolution=r))
        rates[res] = n_sh * n_st / dt
        print(f"parafsi raster, resolution {res:5d}: {dt * 1e3:8.1f} ms  "
              f"{rates[res] / 1e6:6.2f} M shell-states/s")

    tris, _ = shell_triangles(shells)
    pick = np.linspace(0, n_st - 1, args.shapely_states).round().astype(int)
    t0 = time.perf_counter()
    exact = [shapely_union(states[k], tris) for k in pick]
    dt_ref = (time.perf_counter() - t0) / len(pick)
    ref_rate = n_sh / dt_ref
    print(f"shapely unary_union per state:     {dt_ref * 1e3:8.1f} ms/state "
          f"{ref_rate / 1e6:6.3f} M shell-states/s")
    for res, rate in rates.items():
        print(f"ratio parafsi/shapely at {res}: {rate / ref_rate:8.0f} x")

    pa = projected_area(states[pick], shells)
    for k, a_exact, a, bound in zip(pick, exact, pa.area_m2, pa.error_bound_m2,
                                    strict=True):
        ok = "inside" if abs(a - a_exact) <= bound else "OUTSIDE"
        print(f"  state {k:3d}: exact {a_exact:.5f} m2, raster {a:.5f} m2, "
              f"|diff| {abs(a - a_exact):.2e} {ok} bound {bound:.2e} m2 "
              f"({abs(a - a_exact) / a_exact:.1e} rel)")

    dyna = lasso_dyna()
    with tempfile.TemporaryDirectory() as tmp:
        d = dyna.D3plot()
        at = dyna.ArrayType
        d.arrays[at.node_coordinates] = states[0].astype(np.float32)
        d.arrays[at.element_shell_node_indexes] = shells
        d.arrays[at.element_shell_part_indexes] = np.zeros(n_sh, int)
        d.arrays[at.part_titles_ids] = np.array([1])
        d.arrays[at.part_titles] = np.array([b"canopy".ljust(72)])
        d.arrays[at.global_timesteps] = np.linspace(0, 0.5, n_st).astype(np.float32)
        d.arrays[at.node_displacement] = states.astype(np.float32)
        path = Path(tmp) / "d3plot"
        d.write_d3plot(str(path), single_file=False)
        size = sum(p.stat().st_size for p in Path(tmp).iterdir())
        dt_io, area = best_of(args.repeat, lambda: d3plot_area(path,
                                                               units=UNIT_SYSTEMS["kg-m-s"]))
        print(f"d3plot_area end to end ({size / 2**20:.1f} MB family, {area.time_s.size} "
              f"states): {dt_io * 1e3:8.1f} ms  {n_sh * n_st / dt_io / 1e6:6.2f} M "
              "shell-states/s")
    verdict = "meets" if rates[1024] >= TARGET_SHELL_STATES_PER_S else "misses"
    print(f"target {TARGET_SHELL_STATES_PER_S / 1e6:.0f} M shell-states/s at the default "
          f"resolution: {verdict} ({rates[1024] / 1e6:.2f} M)")


if __name__ == "__main__":
    main()
