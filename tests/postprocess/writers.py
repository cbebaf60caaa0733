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

from parafsi._lasso import lasso_dyna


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


# --- more databases: layouts of LSTC's binout-to-ASCII converter (l2a.c, the 2002 source and
# the later revision 93473 kept in qd-cae-python) and of a solver-written R16 sleout; the
# structure is copied, never the data ------------------------------------------------------

def l2a_header(title: str = "parafsi test deck", version: str = "mpp d R13.1.1",
               date: str = "01/01/2025") -> list[str]:
    """The two header lines of the converter (``output_title``, "revision" format)."""
    return [f" {title}", f"                         ls-dyna {version:<22s} date {date}"]


def abstat(path: Path, times, bags: dict[int, dict[str, np.ndarray]], *,
           materials: dict[int, list[tuple[int, np.ndarray, np.ndarray]]] | None = None,
           outp: bool = True, titles: dict[int, str] | None = None,
           version: str = "mpp d R13.1.1") -> Path:
    """bags: id -> {"v","p","ie","din","den","dout","tm","gt","sa","r"[,"doutp","doutv"]}.

    ``materials``: bag id -> [(material id, unblocked area, blocked area)] printed after the
    bag's row as ``Material I.D.=`` lines; ``outp``: the two porous/vent outflow columns of the
    later converter (absent in the 2002 one)."""
    lines = l2a_header(version=version) + legend(titles or {i: f"bag {i}" for i in bags})
    head = ("      time   airbag/cv #  volume        pressure    internal energy"
            "      dm/dt in      density dm/dt out  total mass gas temp. surface area"
            "   reaction" + (" dm/dt outp dm/dt outv" if outp else ""))
    for k, t in enumerate(times):
        lines += ["", "", head]
        for bid, q in bags.items():
            row = (e(t, 12, 5) + f"{bid:8d}" + "".join(e(q[c][k], 15, 4) for c in
                                                    ("v", "p", "ie", "din", "den"))
                   + "".join(e(q[c][k], 11, 3) for c in ("dout", "tm", "gt", "sa", "r")))
            if outp:
                row += e(q["doutp"][k], 11, 3) + e(q["doutv"][k], 11, 3)
            lines.append(row)
            for mid, ub, b in (materials or {}).get(bid, []):
                lines.append(f"   Material I.D.={mid:8d}  Unblocked  Area ={e(ub[k], 12, 4)}"
                             f"    Blocked  Area={e(b[k], 12, 4)}")
    return write(path, lines)


def _e4(x: float, width: int) -> str:
    """Fortran ``E`` edit with a leading zero (``0.1234E+01``), as the solver prints."""
    if x == 0.0:
        return f"{'0.0000E+00':>{width}s}"
    exp = math.floor(math.log10(abs(x))) + 1
    mant = abs(x) / 10.0 ** exp
    if round(mant, 4) >= 1.0:
        mant, exp = mant / 10.0, exp + 1
    s = f"{'-' if x < 0 else ''}0.{round(mant * 1e4):04d}E{exp:+03d}"
    return s.rjust(width)


def _e7(x: float, width: int = 14) -> str:
    if x == 0.0:
        return "0.0000000E+00".rjust(width)
    exp = math.floor(math.log10(abs(x))) + 1
    mant = abs(x) / 10.0 ** exp
    if round(mant, 7) >= 1.0:
        mant, exp = mant / 10.0, exp + 1
    return f"{'-' if x < 0 else ''}0.{round(mant * 1e7):07d}E{exp:+03d}".rjust(width)


def sleout(path: Path, times, interfaces: dict[int, tuple[np.ndarray, ...]], *,
           layout: str = "r16", titles: dict[int, str] | None = None,
           single_sided: tuple[int, ...] = ()) -> Path:
    """interfaces: id -> (surfa, surfb, frictional) energies over time.

    ``r16``: the solver-written R16 file (``surfa surfb``, a ``frictional`` column, the
    ``friction energy`` summary line, leading-zero E fields); ``l2a2002``: LSTC's 2002
    converter (``slave master``, no friction, a single-sided interface prints one value).
    """
    r16 = layout == "r16"
    lines = ([" parafsi test deck", "                    ls-dyna smp d R16 R16.1_180_d50332d"
              " date 07/09/2025", ""] if r16 else l2a_header())
    lines += [*legend(titles or {i: f"contact {i}" for i in interfaces}), "", ""]
    a, b = ("surfa", "surfb") if r16 else ("slave", "master")
    for k, t in enumerate(times):
        lines += ["", "", f" contact interface energy file, time={_e7(t)}",
                  f"    #             {a}       {b}        cycle={100 * k + 1:14d}"
                  + ("    frictional" if r16 else ""), ""]
        tot = np.zeros(3)
        for cid, (ea, eb, ef) in interfaces.items():
            tot += (ea[k], eb[k], ef[k])
            if r16:
                lines.append(f"{cid:10d}{_e4(ea[k], 13)}{_e4(eb[k], 13)}{' ' * 28}"
                             f"{_e4(ef[k], 13)}")
            elif cid in single_sided:
                lines.append(f"{cid:10d}{e(ea[k], 13, 4)}")
            else:
                lines.append(f"{cid:10d}{e(ea[k], 13, 4)}{e(eb[k], 13, 4)}")
        side_b = "surfb" if r16 else "mastr"
        lines += ["", f" summary   total {a} side={_e7(tot[0])}",
                  f"           total {side_b} side={_e7(tot[1])}",
                  f"           total energy    ={_e7(tot[0] + tot[1])}"]
        if r16:
            lines.append(f"           friction energy ={_e7(tot[2])}")
        lines += ["", ""]
    return write(path, lines)


def swforc(path: Path, times, welds: dict[int, dict[str, np.ndarray]], *,
           layout: str = "l2a", kind: str = "spotweld beam  ID   ") -> Path:
    """welds: id -> {"axial","shear","length"[,"rmom"],"failure"(0/1)[,"ftime"]} over time.

    ``l2a``: the later converter (``failure`` column, ``rslt moment``, ``torsion`` titles);
    ``l2a2002``: the 2002 converter (``time ... length`` only, blank failure field).
    ``kind``: the type text before the id (``"constraint/weld  ID "`` prints the length only
    when it is > 0, as l2a does)."""
    new = layout == "l2a"
    lines = l2a_header() if new else l2a_header(version="(version ls971)")
    for k, t in enumerate(times):
        if new:
            lines += ["", " constraint #      axial        shear         time  failure"
                          "                                       length  rslt moment"
                          "      torsion"]
        else:
            lines += ["", " constraint #      axial        shear         time"
                          "                                                length"]
        for n, (wid, q) in enumerate(welds.items(), start=1):
            failed = q["failure"][k] >= 1.0
            row = (f"      {n:5d}{e(q['axial'][k], 13, 5)}{e(q['shear'][k], 13, 5)}"
                   f"{e(t, 13, 5)}  {'failure' if failed else ('0.0E+00' if new else ''):<7s}"
                   f"    {kind}{wid:8d}")
            if failed:
                row += f"               failure time={e(q['ftime'][k], 12, 4)}"
            elif kind.startswith("constraint"):
                # l2a: the length only when > 0, then the resultant moment
                row += e(q["length"][k], 13, 5) if q["length"][k] > 0.0 else ""
                row += e(q["rmom"][k], 13, 5) if new and "rmom" in q else ""
            else:
                row += e(q["length"][k], 13, 5)
                if new:
                    row += e(q["rmom"][k], 13, 5) if "rmom" in q else " " * 13
            lines.append(row)
    return write(path, lines)


def deforc(path: Path, times, springs: dict[int, tuple[np.ndarray, np.ndarray]], *,
           rotational: tuple[int, ...] = ()) -> Path:
    """springs: id -> (force vector (n, 3), change in length (n,)); rotational ids print
    moments and the relative rotation."""
    lines = l2a_header() + legend({i: f"spring {i}" for i in springs})
    for k, t in enumerate(times):
        lines += ["", f" time.........................{e(t, 14)}"]
        for sid, (f, d) in springs.items():
            lines.append(f" spring/damper number.........{sid:10d}")
            rot = sid in rotational
            for ax in "xyz":
                lab = f"{ax}-moment" if rot else f"{ax}-force"
                lines.append(f" {lab:.<29s}{e(f[k]['xyz'.index(ax)], 14)}")
            lines.append(f" {'resultant moment' if rot else 'resultant force':.<29s}"
                         f"{e(float(np.linalg.norm(f[k])), 14)}")
            lines.append(f" {'relative rotation' if rot else 'change in length':.<29s}"
                         f"{e(d[k], 14)}")
    return write(path, lines)


def ncforc(path: Path, times, sides: dict[tuple[int, str], dict[int, np.ndarray]]) -> Path:
    """sides: (interface, "slave"|"master") -> {node: (n, 7) = fx fy fz p x y z}."""
    lines = l2a_header() + legend({i: f"contact {i}" for i, _ in sides})
    for k, t in enumerate(times):
        for (iface, side), nodes in sides.items():
            lines += ["", "", f" forces (t={e(t, 11, 5)}) for interface{iface:10d} "
                              f"{side:<6s} side", "",
                      "     node           x-force/      y-force/      z-force/     pressure/",
                      "                   coordinate    coordinate    coordinate"]
            for nid, q in nodes.items():
                lines.append(f"{nid:10d}      " + "".join(e(v, 14, 5) for v in q[k][:4]))
                lines.append(" " * 16 + "".join(e(v, 14, 5) for v in q[k][4:]))
    return write(path, lines)


def bndout(path: Path, times, *, discrete: dict[int, np.ndarray] | None = None,
           velocity: dict[int, np.ndarray] | None = None,
           bodies: dict[int, tuple[np.ndarray, np.ndarray]] | None = None,
           setids: dict[int, int] | None = None) -> Path:
    """discrete / velocity: node -> (n, 3) force; bodies: rigid body -> ((n, 3) force,
    (n, 3) moment) in the velocity section. Totals per section are the sums."""
    lines = l2a_header()

    def banner(t):
        return ["", "", "", "", "", f" n o d a l   f o r c e/e n e r g y    o u t p u t   "
                                    f"t={e(t, 9, 3)}"]

    def nd(tag, i, f, tail=""):
        return (f"{tag}{i:8d}  xforce={e(f[0], 13, 4)}   yforce={e(f[1], 13, 4)}  zforce="
                f"{e(f[2], 13, 4)}   energy={e(0.0, 13, 4)}{tail}")

    def total(f):
        return (f"              xtotal={e(f[0], 13, 4)}   ytotal={e(f[1], 13, 4)}  ztotal="
                f"{e(f[2], 13, 4)}   etotal={e(0.0, 13, 4)}")

    for k, t in enumerate(times):
        if discrete:
            lines += [*banner(t), "", "", "", "", "", " discrete nodal point forces ", ""]
            tot = np.zeros(3)
            for nid, f in discrete.items():
                lines.append(nd(" nd#", nid, f[k]))
                tot += f[k]
            lines.append(total(tot))
        if velocity or bodies:
            lines += [*banner(t), "", "", "", "", "",
                      " velocity boundary condition forces/rigid body moments ", ""]
            tot = np.zeros(3)
            for nid, f in (velocity or {}).items():
                lines.append(nd(" nd#", nid, f[k], f"   setid ={(setids or {}).get(nid, 0):8d}"))
                tot += f[k]
            for bid, (f, m) in (bodies or {}).items():
                lines.append(nd("mat#", bid, f[k]))
                lines.append(f"             xmoment={e(m[k][0], 13, 4)}  ymoment="
                             f"{e(m[k][1], 13, 4)} zmoment={e(m[k][2], 13, 4)}")
                tot += f[k]
            lines.append(total(tot))
    return write(path, lines)
