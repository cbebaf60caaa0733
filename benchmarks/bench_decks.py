"""Deck-writing throughput: a 1,000,000-cell ALE air box (*NODE + *ELEMENT_SOLID), against a
plain f-string writer and ansys-dyna-core (PyDyna) on the same data, measured in the same run
(ratios, not absolute times, are the result; the machine may be shared).

Three writers of the same nodes and hexahedra (fixed format, one-line solids):

1. parafsi: ``Deck`` with ``Node`` and ``ElementSolid`` keywords, rendered by the vectorised
   kernel and written atomically (fsync included), SHA-256 checksum included;
2. plain Python: one f-string per line (``%8d%16.8f...``), ``file.write`` per line;
3. PyDyna: ``keywords.Node`` / ``keywords.ElementSolid`` DataFrames and ``Deck.export_file``
   (it writes the two-card solid form, so its file is larger; MB/s compares fairly).

Also timed: the whole infinite-mass deck of the same box (builder, checker, all files), and
that deck with the air box explicit against S-ALE cards (``air_box.mesh``): size and time
ratios of the two choices.

    .venv/bin/python benchmarks/bench_decks.py [--cells 1000000] [--pydyna-cells N]
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from parafsi.lsdyna_decks import UNIT_SYSTEMS, Deck, ElementSolid, Node, check_deck
from parafsi.meshing.model import AirBoxMesh

#: Target of the issue: a 1,000,000-cell air-box deck in under 1.5 s (>= 150 MB/s).
TARGET_S = 1.5
TARGET_MB_S = 150.0


def air_box(cells: int) -> AirBoxMesh:
    n = round(cells ** (1 / 3))
    axis = np.linspace(-3.0, 3.0, n + 1)
    z = np.linspace(-3.0, 9.0, max(1, cells // (n * n)) + 1)
    return AirBoxMesh(x_m=axis, y_m=axis, z_m=z, core_lo_m=(-1, -1, -1), core_hi_m=(1, 1, 1))


def data(box: AirBoxMesh):
    nid = np.arange(1, box.n_nodes + 1, dtype=np.int64)
    return nid, box.points_m(), np.arange(1, box.n_cells + 1, dtype=np.int64), box.cells() + 1


def write_parafsi(path: Path, nid, xyz, eid, cells) -> tuple[float, int]:
    t = time.perf_counter()
    deck = Deck(title="bench", units=UNIT_SYSTEMS["kg-m-s"], case_id="bench")
    deck.add(Node(nid=nid, xyz=xyz), ElementSolid(eid=eid, pid=1, nodes=cells),
             file="air.k")
    rendered = deck.write(path)
    dt = time.perf_counter() - t
    return dt, rendered.size_bytes("air.k")


def write_fstring(path: Path, nid, xyz, eid, cells) -> tuple[float, int]:
    t = time.perf_counter()
    with open(path, "w") as fh:
        fh.write("*KEYWORD\n*NODE\n")
        for i, (x, y, z) in zip(nid.tolist(), xyz.tolist(), strict=True):
            fh.write(f"{i:8d}{x:16.8f}{y:16.8f}{z:16.8f}\n")
        fh.write("*ELEMENT_SOLID\n")
        for e, c in zip(eid.tolist(), cells.tolist(), strict=True):
            fh.write(f"{e:8d}{1:8d}" + "".join(f"{k:8d}" for k in c) + "\n")
        fh.write("*END\n")
        fh.flush()
        os.fsync(fh.fileno())
    return time.perf_counter() - t, path.stat().st_size


def write_pydyna(path: Path, nid, xyz, eid, cells) -> tuple[float, int] | None:
    try:
        import pandas as pd
        from ansys.dyna.core import Deck as PyDeck
        from ansys.dyna.core import keywords as kwd
    except ImportError:
        return None
    t = time.perf_counter()
    node = kwd.Node()
    node.nodes = pd.DataFrame({"nid": nid, "x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2]})
    solid = kwd.ElementSolid()
    frame = {"eid": eid, "pid": np.ones_like(eid)}
    frame.update({f"n{k + 1}": cells[:, k] for k in range(8)})
    solid.elements = pd.DataFrame(frame)
    deck = PyDeck()
    deck.extend([node, solid])
    deck.export_file(str(path))
    return time.perf_counter() - t, path.stat().st_size


def whole_deck(box: AirBoxMesh, folder: Path) -> tuple[float, float, int]:
    """Builder + checker + every file of an infinite-mass deck on ``box`` (tiny structure)."""
    import sys
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from tests.lsdyna_decks.conftest import tiny_case, tiny_structure

    from parafsi.lsdyna_decks.builders import build_deck

    t = time.perf_counter()
    deck = build_deck(tiny_case(), tiny_structure(), box)
    rendered = deck.render()
    t_check = time.perf_counter()
    report = check_deck(deck, rendered)
    check_s = time.perf_counter() - t_check
    report.raise_if_failed()
    deck.write(folder, rendered=rendered)
    return time.perf_counter() - t, check_s, rendered.size_bytes()


def structured_vs_explicit(box: AirBoxMesh, folder: Path) -> dict[str, tuple[float, int]]:
    """The same infinite-mass deck (tiny structure) with the air box explicit and as S-ALE
    cards: (build + check + render + write seconds, bytes) for each choice."""
    import sys
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from tests.lsdyna_decks.conftest import tiny_case, tiny_structure

    from parafsi.lsdyna_decks.builders import build_deck

    out = {}
    for mesh in ("explicit", "structured"):
        t = time.perf_counter()
        deck = build_deck(tiny_case(air_box__mesh=mesh, flow__angle_of_attack_rad=0.0),
                          tiny_structure(), box)
        rendered = deck.render()
        check_deck(deck, rendered).raise_if_failed()
        deck.write(folder / mesh, rendered=rendered)
        out[mesh] = (time.perf_counter() - t, rendered.size_bytes())
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cells", type=int, default=1_000_000)
    ap.add_argument("--pydyna-cells", type=int, default=None,
                    help="cells for the PyDyna writer (default: --cells; it is slow)")
    args = ap.parse_args()
    box = air_box(args.cells)
    arrays = data(box)
    print(f"air box: {box.n_cells:,} hexahedra, {box.n_nodes:,} nodes")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        write_parafsi(tmp / "warm", *(a[:1000] for a in arrays))   # JIT cache load
        ours_s, ours_b = write_parafsi(tmp / "p", *arrays)
        plain_s, plain_b = write_fstring(tmp / "plain.k", *arrays)
        pyd_box = box if args.pydyna_cells is None else air_box(args.pydyna_cells)
        pyd = write_pydyna(tmp / "pydyna.k", *data(pyd_box))
        whole_s, check_s, whole_b = whole_deck(box, tmp / "whole")
        choice = structured_vs_explicit(box, tmp / "choice")
    mb = ours_b / 1e6
    rate = mb / ours_s
    print(f"parafsi      {ours_s:7.3f} s  {mb:7.1f} MB  {rate:7.1f} MB/s")
    print(f"f-string     {plain_s:7.3f} s  {plain_b / 1e6:7.1f} MB  "
          f"{plain_b / 1e6 / plain_s:7.1f} MB/s   parafsi is {plain_s / ours_s:5.1f}x faster "
          "(same bytes/line layout)")
    if pyd is None:
        print("ansys-dyna-core not installed: no PyDyna ratio")
    else:
        pyd_s, pyd_b = pyd
        pyd_rate = pyd_b / 1e6 / pyd_s
        print(f"PyDyna       {pyd_s:7.3f} s  {pyd_b / 1e6:7.1f} MB  {pyd_rate:7.1f} MB/s   "
              f"parafsi is {rate / pyd_rate:5.1f}x faster in MB/s "
              f"({pyd_box.n_cells:,} cells, two-card solids)")
    print(f"whole infinite-mass deck (build + check + render + write, all files): "
          f"{whole_s:.3f} s for {whole_b / 1e6:.1f} MB (checker {check_s:.3f} s)")
    (ex_s, ex_b), (st_s, st_b) = choice["explicit"], choice["structured"]
    print(f"air_box.mesh: explicit {ex_b / 1e6:.2f} MB in {ex_s:.3f} s, structured (S-ALE) "
          f"{st_b / 1e6:.3f} MB in {st_s:.3f} s: deck size ratio explicit/structured "
          f"{ex_b / st_b:.0f}x, time ratio {ex_s / st_s:.0f}x (whole deck, same run)")
    limit_s = TARGET_S * box.n_cells / 1e6
    print(f"target time: < {limit_s:.2f} s for {box.n_cells:,} cells: "
          f"{'met' if ours_s < limit_s else 'missed'} ({ours_s:.3f} s)")
    print(f"target rate: >= {TARGET_MB_S:.0f} MB/s: "
          f"{'met' if rate >= TARGET_MB_S else 'missed'} ({rate:.0f} MB/s)")
    print(f"machine: {os.cpu_count()} cores, 1-minute load {os.getloadavg()[0]:.1f} "
          "(a shared machine slows every writer; compare the ratios)")
    if not math.isfinite(rate):
        raise SystemExit(1)


if __name__ == "__main__":
    main()
