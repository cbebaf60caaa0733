"""``parafsi decks CASE.toml -o OUT``: LS-DYNA decks for every case, manifest and job scripts.

Writes ``OUT/<case_id>/main.k`` (+ ``structure.k``, ``air.k``, ``case.json``) for every case
of the case file's sweep, ``OUT/manifest.csv``, ``OUT/submit.sbatch`` and
``OUT/run_local.sh`` (see docs/lsdyna_decks.md).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from ..config import load_sweep
from ._progress import progress_bar

__all__ = ["add_args", "run"]


def add_args(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``parafsi decks``."""
    parser.add_argument("case_file", metavar="CASE.toml", help="case or sweep file (TOML)")
    parser.add_argument("-o", "--out", required=True, metavar="OUT",
                        help="sweep folder (created; files in it are replaced)")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a case value, e.g. --set case.unit_system=t-mm-s or "
                             "--set sweep.flow.speed_m_s=[20,30] (repeatable)")
    parser.add_argument("--command", metavar="CMD", default=None,
                        help="default solver command of the job scripts, run as CMD <case "
                             "dir> (e.g. 'parafsi solve --backend embedded'); default: "
                             "LS-DYNA (PARAFSI_SOLVER_CMD overrides either at run time)")


def run(args: argparse.Namespace) -> int:
    """Write the decks; print one line per case and how to run them."""
    from ..lsdyna_decks.sweep import write_sweep

    t0 = time.perf_counter()
    sweep = load_sweep(args.case_file, overrides=args.set)
    out = Path(args.out)
    with progress_bar("decks", quiet=getattr(args, "quiet", False)) as progress:
        result = write_sweep(sweep, out, command=args.command, progress=progress)
    total = sum(c.size_bytes for c in result.cases)
    print(f"parafsi decks: {len(result.cases)} case(s) in {out} "
          f"({total / 1e6:.1f} MB, {time.perf_counter() - t0:.1f} s)")
    width = max(len(c.case_id) for c in result.cases)
    for c in result.cases:
        counts = c.report.counts
        fmt = "long format" if c.long_format else "standard format"
        print(f"  {c.case_id:<{width}}  {c.kind:<13}  {counts.get('node', 0):>9} nodes  "
              f"{counts.get('element', 0):>9} elements  {c.size_bytes / 1e6:7.1f} MB  {fmt}  "
              f"sha256 {c.checksum[:12]}")
    print("  cost preview (expected explicit step from the smallest structural element and "
          "the air cells, x TSSFAC):")
    for c in result.cases:
        k = c.cost
        print(f"  {c.case_id:<{width}}  dt {k['timestep_s']:.3g} s ({k['controlled_by']})  "
              f"{k['cycles']:>9,} cycles to {k['end_time_s']:g} s  "
              f"{k['air_cells']:>9,} air cells  {k['cells_x_cycles']:.3g} cell-cycles  "
              f"memory ~{k['memory_gb']:.2g} GB ({k['memory_words'] / 1e6:.0f}M words)")
    print(f"  manifest: {result.manifest}")
    print(f"  Slurm:    cd {out} && sbatch {result.scripts.submit_sbatch.name}   "
          f"(LSDYNA or [solver] executable; resubmit to run unfinished cases, stopped "
          f"ones restart from their d3dump)")
    print(f"  local:    {result.scripts.run_local}")
    return 0
