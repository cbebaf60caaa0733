"""Writers of LS-DYNA result files for tests, following the format notes.

No real dbfsi, spcforc, sbtout, rbdout, secforc, matsum, nodfor, jntforc or elout file and no
error-terminated log could be found (../shared/fixtures/MANIFEST.md), so the tests write
them here in the layouts of ../shared/reference/lsdyna_results_formats.md (field widths of
LSTC's binout-to-ASCII converter), including the awkward parts: fields that touch when a
value is negative, 3-digit exponents without the ``E``, CRLF line ends, legend blocks.
d3plots are written with lasso-python's ``D3plot.write_d3plot``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from parafsi.postprocess._lasso import lasso_dyna


def e(x: float, width: int = 12, dec: int = 5) -> str:
    """Fortran E-format field: ``%w.dE``, with the ``E`` dropped when |exponent| >= 100."""
    if isinstance(x, float) and math.isnan(x):
        return "NaN".rjust(width)
    s = f"{x:.{dec}E}"
    mant, exp = s.split("E")
    if abs(int(exp)) >= 100:
        s = f"{mant}{int(exp):+04d}"
    return s.rjust(width)


def header(title: str = "parafsi test deck", version: str = "smp d R13.1") -> list[str]:
    return [f" {title}", f"                         ls-dyna {version}  date 01/01/2025", ""]


def legend(entries: dict[int, str]) -> list[str]:
    out = ["{BEGIN LEGEND}", " Entity #        Title"]
    out += [f"{i:9d}     {t:<70s}" for i, t in entries.items()]
    return [*out, "{END LEGEND}", ""]


def write(path: Path, lines: list[str], *, crlf: bool = False) -> Path:
    path.write_bytes(("\r\n" if crlf else "\n").join(lines).encode("latin-1") + (
        b"\r\n" if crlf else b"\n"))
    return path


def spcforc(path: Path, times, forces: dict[int, np.ndarray], *, moments=None,
            crlf: bool = False) -> Path:
    """forces: node id -> (n_times, 3); the resultant is their sum."""
    lines = [*header(), " single point constraint forces", ""]
    for k, t in enumerate(times):
        lines.append(f" output at time ={e(t, 14)}")
        total = np.zeros(3)
        for nid, f in forces.items():
            lines.append(f" node={nid:8d} local x,y,z forces ={e(f[k][0], 14, 4)}"
                         f"{e(f[k][1], 14, 4)}{e(f[k][2], 14, 4)}")
            total += f[k]
            if moments and nid in moments:
                m = moments[nid][k]
                lines.append(f" node={nid:8d} local x,y,z moments={e(m[0], 14, 4)}"
                             f"{e(m[1], 14, 4)}{e(m[2], 14, 4)}")
        lines.append(f"             force resultants   ={e(total[0], 14, 4)}"
                     f"{e(total[1], 14, 4)}{e(total[2], 14, 4)}")
    return write(path, lines, crlf=crlf)


def dbfsi(path: Path, times, surfaces: dict[int, dict[str, np.ndarray]], *,
          layout: str = "converter") -> Path:
    """surfaces: id -> {"p", "fx", "fy", "fz", "mout"} arrays over time.

    ``converter``: title rows, a ``time=`` banner and two rows per surface (LSTC l2a);
    ``rows``: one row per surface with the time on it under one title row.
    """
    lines = ["     Fluid-structure interaction output",
             f"     Number of surfaces:{len(surfaces):10d}", ""]
    if layout == "converter":
        lines += ["        id          p            fx            fy            fz"
                  "             mout",
                  "                obsolete         fx-lc         fy-lc         fz-lc"
                  "         Ptemp         PDtmp"]
        for k, t in enumerate(times):
            lines.append(f"         time={e(t, 13)}")
            for sid, q in surfaces.items():
                lines.append(f"{sid:10d}" + "".join(e(q[c][k], 14, 4) for c in
                                                   ("p", "fx", "fy", "fz", "mout")))
                lines.append("          " + "".join(e(v, 14, 4) for v in
                                                    (0.0, q["fx"][k], q["fy"][k], q["fz"][k],
                                                     293.0, 0.0)))
                lines.append("")
    else:
        lines += ["      time        id         pres           fx           fy           fz"
                  "        pleak           mx           my           mz"]
        for k, t in enumerate(times):
            for sid, q in surfaces.items():
                lines.append(e(t, 12) + f"{sid:8d}" + "".join(
                    e(q.get(c, np.zeros(len(times)))[k], 13, 4)
                    for c in ("p", "fx", "fy", "fz", "mout", "mx", "my", "mz")))
    return write(path, lines)


def sbtout(path: Path, times, belts: dict[int, tuple[np.ndarray, np.ndarray]], *,
           rings: dict[int, np.ndarray] | None = None,
           retractors: dict[int, tuple[np.ndarray, np.ndarray]] | None = None) -> Path:
    """belts: id -> (force, length) over time."""
    lines = [*header(), "", " S E A T B E L T    O U T P U T", ""]
    for k, t in enumerate(times):
        lines += ["", f" time...........................{e(t, 16)}"]
        for bid, (force, length) in belts.items():
            lines += ["", f" seat belt number...............{bid:8d}",
                      f" force..........................{e(force[k], 16)}",
                      f" current length.................{e(length[k], 16)}"]
        for rid, slip in (rings or {}).items():
            lines += ["", f" slip ring number...............{rid:8d}",
                      f" total slip from side 1 to .....{e(slip[k], 16)}"]
        for rid, (pull, force) in (retractors or {}).items():
            lines += ["", f" retractor number...............{rid:8d}",
                      f" pull-out to date...............{e(pull[k], 14)}",
                      f" force in attached element......{e(force[k], 14)}"]
    return write(path, lines)


def rbdout(path: Path, times, bodies: dict[int, dict[str, np.ndarray]], *,
           nodal: tuple[int, ...] = ()) -> Path:
    """bodies: id -> {"x": (n,3), "d": (n,6), "v": (n,6), "a": (n,6)[, "R": (n,3,3)]}.

    ``R``: the direction-cosine rows (identity by default)."""
    lines = header()
    for k, t in enumerate(times):
        lines += ["1", "", f"  r i g i d   b o d y   m o t i o n   a t  cycle={100 * k:8d}"
                           f"    time={e(t, 15, 6)}"]
        for bid, q in bodies.items():
            lines.append(f" nodal rigid body{bid:8d}" if bid in nodal else
                         f"\n rigid body{bid:8d}")
            lines += ["   global             x           y           z          x-rot"
                      "       y-rot       z-rot",
                      "   coordinates:  " + "".join(e(v, 12, 4) for v in q["x"][k]),
                      " displacements:  " + "".join(e(v, 12, 4) for v in q["d"][k]),
                      "    velocities:  " + "".join(e(v, 12, 4) for v in q["v"][k]),
                      " accelerations:  " + "".join(e(v, 12, 4) for v in q["a"][k]),
                      "", "principal or user defined local coordinate direction vectors",
                      "                     a           b           c",
                      *(f"     row {r + 1}" + "".join(e(float(v), 15, 4) for v in (
                          q["R"][k][r] if "R" in q else np.eye(3)[r])) for r in range(3)),
                      "",
                      " output in principal or user defined local coordinate directions",
                      "                      a           b           c          a-rot"
                      "       b-rot       c-rot",
                      " displacements:  " + "".join(e(v, 12, 4) for v in q["d"][k]),
                      "    velocities:  " + "".join(e(v, 12, 4) for v in q["v"][k]),
                      " accelerations:  " + "".join(e(v, 12, 4) for v in q["a"][k])]
    text = "\n".join(lines).split("\n")
    return write(path, text)


def secforc(path: Path, times, sections: dict[int, dict[str, np.ndarray]], *,
            titles: dict[int, str] | None = None) -> Path:
    """sections: id -> {"f": (n,3), "m": (n,3), "c": (n,3), "area": (n,)}."""
    lines = header() + legend(titles or {i: "" for i in sections}) + [
        "", " line#1  section#     time        x-force     y-force     z-force    magnitude",
        " line#2  resultant  moments       x-moment    y-moment    z-moment   magnitude",
        " line#3  centroids                x           y           z            area  "]
    for k, t in enumerate(times):
        for sid, q in sections.items():
            f, m, c = q["f"][k], q["m"][k], q["c"][k]
            lines.append(f"{sid:12d}{e(t, 15)}{e(f[0], 15, 4)}{e(f[1], 12, 4)}"
                         f"{e(f[2], 12, 4)}{e(float(np.linalg.norm(f)), 12, 4)}")
            lines.append("global system              " + f"{e(m[0], 15, 4)}{e(m[1], 12, 4)}"
                         f"{e(m[2], 12, 4)}{e(float(np.linalg.norm(m)), 12, 4)}")
            lines.append("                           " + f"{e(c[0], 15, 4)}{e(c[1], 12, 4)}"
                         f"{e(c[2], 12, 4)}{e(q['area'][k], 12, 4)}")
            lines.append("")
    return write(path, lines)


def elout_beams(path: Path, times, axial: dict[int, np.ndarray]) -> Path:
    """Beam resultants (axial force; shear and moments zero)."""
    lines = header()
    for k, t in enumerate(times):
        lines += ["", " r e s u l t a n t s   a n d   s t r e s s e s   f o r   t i m e  s t e p"
                      f"{10 * k:9d}   ( at time{e(t, 12)} )"]
        for bid, f in axial.items():
            lines += ["", "", "", f" beam/truss # ={bid:8d}      material #  =    4", "", "",
                      " resultants      axial    shear-s    shear-t    moment-s   moment-t"
                      "   torsion",
                      "           " + "".join(e(v, 11, 3) for v in (f[k], 0, 0, 0, 0, 0))]
    return write(path, lines)


def matsum(path: Path, times, parts: dict[int, dict[str, np.ndarray]]) -> Path:
    lines = header() + legend({i: f"part {i}" for i in parts})
    for k, t in enumerate(times):
        lines += ["", f" time ={e(t, 13, 4)}"]
        for pid, q in parts.items():
            lines.append(f" mat.#={pid:5d}             inten={e(q['ie'][k], 13, 4)}     "
                         f"kinen={e(q['ke'][k], 13, 4)}")
            lines.append(f" x-mom={e(q['mom'][k][0], 13, 4)}     y-mom="
                         f"{e(q['mom'][k][1], 13, 4)}     z-mom={e(q['mom'][k][2], 13, 4)}")
            lines.append(f" x-rbv={e(0.0, 13, 4)}     y-rbv={e(0.0, 13, 4)}     z-rbv="
                         f"{e(0.0, 13, 4)}")
            lines.append(f"                         hgeng={e(0.0, 13, 4)}     +mass="
                         f"{e(q['mass'][k], 13, 4)}")
    return write(path, lines)


def nodfor(path: Path, times, groups: dict[int, dict[int, np.ndarray]]) -> Path:
    """groups: group -> {node: (n,3) force}."""
    lines = header()
    for k, t in enumerate(times):
        lines += ["", "", f" n o d a l   f o r c e   g r o u p    o u t p u t   t={e(t, 9, 3)}"]
        for g, nodes in groups.items():
            lines += ["", f" nodal group output number {g:2d}", ""]
            tot = np.zeros(3)
            for nid, f in nodes.items():
                lines.append(f" nd#{nid:8d}  xforce={e(f[k][0], 13, 4)}   yforce="
                             f"{e(f[k][1], 13, 4)}  zforce={e(f[k][2], 13, 4)}   energy="
                             f"{e(0.0, 13, 4)}")
                tot += f[k]
            lines.append(f"              xtotal={e(tot[0], 13, 4)}   ytotal={e(tot[1], 13, 4)}"
                         f"  ztotal={e(tot[2], 13, 4)}   etotal={e(0.0, 13, 4)}")
    return write(path, lines)


def jntforc(path: Path, times, joints: dict[int, np.ndarray]) -> Path:
    """joints: id -> (n, 3) force (moments zero)."""
    lines = header() + legend({i: f"joint {i}" for i in joints})
    for k, t in enumerate(times):
        lines += ["", f" time.......................{e(t, 14)}"]
        for jid, f in joints.items():
            lines += [f" joint number.................{jid:10d}",
                      f" x-force......................{e(f[k][0], 14)}",
                      f" y-force......................{e(f[k][1], 14)}",
                      f" z-force......................{e(f[k][2], 14)}",
                      f" x-moment.....................{e(0.0, 14)}",
                      f" y-moment.....................{e(0.0, 14)}",
                      f" z-moment.....................{e(0.0, 14)}",
                      f" resultant force..............{e(float(np.linalg.norm(f[k])), 14)}",
                      f" resultant moment.............{e(0.0, 14)}"]
    return write(path, lines)


def messag(path: Path, *, end: str, endtim: float = 1.0, last_t: float = 1.0,
           error_text: tuple[str, ...] = ()) -> Path:
    """A run log ending normally (``end="normal"``), in error or killed (``"killed"``)."""
    lines = ["     |  Version : mpp d R13.1.1  Date: 01/01/2024     |",
             "     |  Precision  : Double precision (I8R8)           |", "",
             f"    termination time...............................{e(endtim, 11, 4)}", ""]
    n = 5
    for k in range(n + 1):
        t = last_t * k / n
        lines.append(f"{1000 * k:8d} t {t:10.4E} dt 1.00E-06 write d3plot file"
                     "            01/01/24 10:00:00")
    if end == "normal":
        lines += [" ", " *** termination time reached ***", "",
                  " N o r m a l    t e r m i n a t i o n                          01/01/24",
                  "", " Problem time       =    " + f"{last_t:10.4E}"]
    elif end == "error":
        lines += ["", *error_text, "",
                  " E r r o r   t e r m i n a t i o n                     01/01/24"]
    return write(path, lines)


def d3plot(path: Path, states, shells, times, *, part_index=None, part_ids=(1,),
           titles=("canopy disk",), double: bool = False, numbering: bool = True,
           single_file: bool = False, alive=None, title_ids=None) -> Path:
    """Write a d3plot family with lasso-python (node positions per state).

    ``title_ids``: the ids the part-title section numbers its titles with (default the part
    ids; ``range(1, n + 1)`` writes the ordinal numbering some R14 families use).
    """
    dyna = lasso_dyna()
    at = dyna.ArrayType
    d = dyna.D3plot()
    ftype = np.float64 if double else np.float32
    if double:
        d.header.wordsize, d.header.ftype, d.header.itype = 8, np.float64, np.int64
    states = np.asarray(states, dtype=ftype)
    d.arrays[at.node_coordinates] = states[0]
    d.arrays[at.element_shell_node_indexes] = np.asarray(shells)
    d.arrays[at.element_shell_part_indexes] = np.asarray(
        part_index if part_index is not None else np.zeros(len(shells), int))
    if numbering:
        d.arrays[at.part_ids] = np.asarray(part_ids)
    d.arrays[at.part_titles_ids] = np.asarray(part_ids if title_ids is None else title_ids)
    d.arrays[at.part_titles] = np.array([t.encode().ljust(72) for t in titles])
    d.arrays[at.global_timesteps] = np.asarray(times, dtype=ftype)
    d.arrays[at.node_displacement] = states
    if alive is not None:
        d.arrays[at.element_shell_is_alive] = np.asarray(alive, dtype=ftype)
    path.parent.mkdir(parents=True, exist_ok=True)
    d.write_d3plot(str(path), single_file=single_file)
    return path
