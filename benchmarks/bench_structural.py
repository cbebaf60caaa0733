"""Speed of ``parafsi solve --backend structural`` against the embedded backend.

Writes the seed's infinite-mass deck (``--element-size`` canopy mesh, default the seed's
0.05 m; the air box coarse, it is only read) into a temporary folder, runs the structural
solver for ``--sim-time`` seconds of simulated time (default 0.02 s) and the embedded model
for the whole run (1 s) on the same case, both in this run, and prints the structural
solver's wall time per simulated second, its extrapolation to 1 s and the ratio to the
embedded backend. The issue's target: the seed's default canopy mesh, 1 s simulated, under
60 s on 2 cores.

    .venv/bin/python benchmarks/bench_structural.py [--element-size 0.05] [--sim-time 0.02]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from parafsi.config import load_sweep
from parafsi.lsdyna_decks import write_case_deck
from parafsi.solvers.embedded import run_case as run_embedded
from parafsi.solvers.structural import read_model, simulate_model

TARGET_S = 60.0
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "paper_dgb.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--element-size", type=float, default=0.05,
                        help="canopy element size [m] (the seed's default 0.05)")
    parser.add_argument("--sim-time", type=float, default=0.02,
                        help="simulated time of the structural run [s]")
    args = parser.parse_args()
    sweep = load_sweep(EXAMPLE)
    cfg = next(c for c in sweep.cases() if c.case.kind == "infinite_mass")
    for key, value in (("mesh.canopy_element_size_m", args.element_size),
                       ("air_box.core_cell_size_m", 0.4), ("air_box.max_cell_size_m", 0.8),
                       ("air_box.fold_cell_size_m", 0.0)):
        cfg = cfg.with_value(key, value)
    with tempfile.TemporaryDirectory(prefix="parafsi-bench-") as tmp:
        d = Path(tmp) / cfg.case_id
        write_case_deck(cfg, d)
        model = read_model(d)
        t0 = time.perf_counter()
        h = simulate_model(model, end_time_s=args.sim_time)
        wall = time.perf_counter() - t0
        t0 = time.perf_counter()
        emb = run_embedded(d)
        wall_emb = time.perf_counter() - t0
    if emb.status != "normal":
        raise SystemExit(f"embedded run failed: {emb.message}")
    per_s = wall / h.end_time_s
    print(f"structural backend, seed deck, canopy elements {args.element_size} m: "
          f"{model.n_nodes} nodes, {len(model.membranes.tri)} membrane triangles, "
          f"{len(model.cables.nodes)} cables")
    print(f"  structural: {h.cycles} cycles to {h.end_time_s:.4g} s in {wall:.2f} s "
          f"({wall / h.cycles * 1e3:.3f} ms/cycle) -> {per_s:.1f} s per simulated second")
    print(f"  embedded  : 1 s simulated in {wall_emb:.3f} s (baseline)")
    print(f"  ratio structural / embedded for 1 s simulated: x{per_s / wall_emb:.0f}")
    verdict = "meets" if per_s < TARGET_S else "MISSES"
    print(f"  target: 1 s simulated in < {TARGET_S:.0f} s -> {verdict} "
          f"(extrapolated {per_s:.0f} s)")


if __name__ == "__main__":
    main()
