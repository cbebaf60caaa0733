"""The opening force of an LS-DYNA run and where it comes from.

Sources are tried in the order of ../shared/reference/lsdyna_readers.md section 5; the
first one the run has is used and named in ``force_source``:

1. ``dbfsi``: sum of the ALE coupling forces of the FSI surfaces (the canopy's aerodynamic
   force); opening force = its magnitude;
2. ``secforc``: a cross section through the lines or riser (the one whose title names
   lines/riser/confluence, else the only or first section); opening force = ``total_force``;
3. line tensions: ``elout`` beam/cable axial forces, ``sbtout`` belt forces, or ``jntforc``
   joint resultants. Tension is nearly uniform along a light line, so the riser force is
   ``n_lines * mean(T) * cos(theta)`` with ``theta = asin(skirt radius / line length)`` of the
   constructed canopy (case.json); without a case the listed elements are taken as one per
   line and summed unprojected (said so);
4. ``spcforc``: the SPC reaction at the fixed confluence point (infinite mass); the force on
   the structure is minus the reaction;
5. ``rbdout``: the payload's ``m (a - g)`` with the case's payload mass and gravity -Z.

No filter is applied here; :func:`parafsi.postprocess.inflation_metrics` filters on request.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ._history import TimeHistory

__all__ = ["FORCE_SOURCES", "ForceData", "find_force", "local_frame"]

_LINE_TITLE = re.compile(r"line|riser|confluence|suspension|bridle|cut", re.I)


@dataclass(frozen=True, kw_only=True, slots=True)
class ForceData:
    """The force series of one source (SI)."""

    time_s: NDArray[np.float64]
    opening_n: NDArray[np.float64]
    vector_n: NDArray[np.float64] | None      # (n, 3): force on the canopy, deck frame
    source: str
    moment_y_n_m: NDArray[np.float64] | None = None
    moment_reference: str = ""


def _sum_xyz(h: TimeHistory, names=("x_force", "y_force", "z_force")) -> NDArray:
    cols = []
    for n in names:
        v = h.channel(n).values
        cols.append(v.sum(axis=1) if v.ndim == 2 else v)
    return np.stack(cols, axis=1)


def _orient(vec: NDArray, axis: NDArray) -> tuple[NDArray, bool]:
    """Flip a force history whose sign is set by a section normal so it points downstream."""
    proj = np.nanmean(vec @ axis) if vec.size else 0.0
    if proj < 0:
        return -vec, True
    return vec, False


def _dbfsi_surfaces(d: TimeHistory, ctx: dict) -> tuple[list[int], str]:
    """Columns of the canopy surface: the id recorded in case.json, else a surface that is
    the union of the others (parafsi decks write canopy = disk + band), else all summed."""
    ids = d.channel("x_force").ids
    if ids is None:
        return [0], "the FSI surface"
    ids = [int(i) for i in ids]
    canopy = ctx.get("deck_ids", {}).get("dbfsi_canopy")
    if canopy in ids:
        return [ids.index(canopy)], f"FSI surface {canopy} (canopy, from case.json)"
    if len(ids) > 2:
        f = np.stack([d.channel(f"{c}_force").values for c in "xyz"], axis=2)  # (t, ids, 3)
        total = f.sum(axis=1)
        for k, i in enumerate(ids):
            rest = total - f[:, k]
            scale = np.nanmean(np.linalg.norm(f[:, k], axis=1))
            if scale > 0 and np.nanmean(np.linalg.norm(f[:, k] - rest, axis=1)) <= 0.02 * scale:
                return [k], (f"FSI surface {i}, equal to the sum of the other surfaces "
                             f"{', '.join(str(j) for j in ids if j != i)}")
    return list(range(len(ids))), f"sum of FSI surfaces {', '.join(map(str, ids))}"


def _from_dbfsi(h: dict[str, TimeHistory], ctx: dict) -> ForceData | None:
    d = h.get("dbfsi")
    if d is None or not {"x_force", "y_force", "z_force"} <= set(d.channels):
        return None
    cols, what = _dbfsi_surfaces(d, ctx)

    def pick(name: str) -> NDArray:
        v = d.channel(name).values
        return v[:, cols].sum(axis=1) if v.ndim == 2 else v

    vec = np.stack([pick(f"{c}_force") for c in "xyz"], axis=1)
    moment = None
    ref = ""
    if "y_moment" in d.channels:
        moment = pick("y_moment")
        ref = "dbfsi moment about its NDSETID node (the confluence point in parafsi decks)"
    return ForceData(time_s=d.time, opening_n=np.linalg.norm(vec, axis=1), vector_n=vec,
                     source=f"{d.path.name}: |coupling force| of {what}", moment_y_n_m=moment,
                     moment_reference=ref)


def _from_secforc(h: dict[str, TimeHistory], ctx: dict) -> ForceData | None:
    s = h.get("secforc")
    if s is None or "total_force" not in s.channels:
        return None
    ids = s.channel("total_force").ids
    k, why = 0, "the only section"
    if ids is not None and len(ids) > 1:
        named = [j for j, i in enumerate(ids) if _LINE_TITLE.search(s.legend.get(int(i), ""))]
        k, why = (named[0], f"titled {s.legend[int(ids[named[0]])]!r}") if named else (
            0, f"the first of {len(ids)} sections (none titled as a line cut)")
    def col(name: str) -> NDArray:
        v = s.channel(name).values
        return v[:, k] if v.ndim == 2 else v

    sid = int(ids[k]) if ids is not None else 1
    frame = local_frame(s, sid)
    rot = _body_axes(h.get("rbdout"), frame, s.time) if frame else None
    if rot is not None:
        local = np.stack([col("x_force"), col("y_force"), col("z_force")], axis=1)
        vec = np.einsum("tij,ti->tj", rot, local)       # F = sum_i F_i' e_i'
        vec, flipped = _orient(vec, ctx["axis"])
        return ForceData(time_s=s.time, opening_n=np.abs(col("total_force")), vector_n=vec,
                         source=f"{s.path.name}: total_force of section {sid} ({why}); "
                                f"components in the local frame of {frame} turned into the "
                                "deck frame with its rbdout direction cosines (row i = local "
                                "axis i in deck coordinates, assumed)"
                                + ("; sign flipped to point downstream" if flipped else ""))
    if frame:
        # components in a moving (or unknown) local frame are not deck-frame vectors: the
        # orientation history of that body is not in secforc, so only the magnitude is used
        return ForceData(time_s=s.time, opening_n=np.abs(col("total_force")), vector_n=None,
                         source=f"{s.path.name}: total_force of section {sid} ({why}); "
                                f"components in the local frame of {frame} withheld "
                                "(magnitude only)")
    vec = np.stack([col("x_force"), col("y_force"), col("z_force")], axis=1)
    vec, flipped = _orient(vec, ctx["axis"])
    return ForceData(time_s=s.time, opening_n=np.abs(col("total_force")), vector_n=vec,
                     source=f"{s.path.name}: total_force of section {sid} ({why})"
                            + ("; sign flipped to point downstream" if flipped else ""))


def _body_axes(rb: TimeHistory | None, frame: str, time: NDArray) -> NDArray | None:
    """Local axes (n, 3, 3) of a rigid body at ``time`` from rbdout's direction cosines.

    Row i of rbdout's matrix is taken as local axis i in deck coordinates (said in the force
    source); None when the frame is not a rigid body's or rbdout lacks its cosines or times.
    """
    if rb is None or not frame.startswith("rigid body "):
        return None
    body = int(frame.split()[-1])
    names = [f"dircos_{i}{j}" for i in "123" for j in "123"]
    if not set(names) <= set(rb.channels) or rb.n_times < 2:
        return None
    if time.size and (time.min() < rb.time.min() - 1e-12 or time.max() > rb.time.max() + 1e-12):
        return None
    cols = []
    for n in names:
        ch = rb.channel(n)
        if ch.ids is not None and body not in set(int(i) for i in ch.ids):
            return None
        cols.append(np.interp(time, rb.time, ch.column(body)))
    m = np.stack(cols, axis=1).reshape(-1, 3, 3)
    # linear interpolation of a rotation shrinks it: re-orthonormalise (polar factor)
    u, _, vt = np.linalg.svd(m)
    return u @ vt


_LOCAL = re.compile(r"^\s*(?P<kind>rb|ac|cs|cid)\s*id\s*=\s*(?P<id>\d+)", re.I)
_FRAME_KIND = {"rb": "rigid body", "ac": "accelerometer", "cs": "coordinate system",
               "cid": "coordinate system"}


def local_frame(h: TimeHistory, entity: int) -> str:
    """The local frame a database writes ``entity``'s components in ('' for the deck frame).

    Parameters
    ----------
    h : TimeHistory
        A database with ``meta["frames"]`` (entity id -> frame label as printed: ``global
        system``, ``rb ID = 5``, ``ac ID = 3``; binout's rigidbody / accelerometer /
        coordinate_system ids give the same labels).
    entity : int
        The entity (section) id.

    Returns
    -------
    str
        ``"rigid body 5"``, ``"accelerometer 3"``, ``"coordinate system 2"``, or '' when the
        components are in the global (deck) frame or no frame is recorded.
    """
    label = str(h.meta.get("frames", {}).get(int(entity), "")).strip()
    if not label or label.lower().startswith("global"):
        return ""
    m = _LOCAL.match(label)
    if m:
        return f"{_FRAME_KIND[m.group('kind').lower()]} {m.group('id')}"
    return f"the frame {label!r}"


def _line_factor(ctx: dict, n_elements: int) -> tuple[float, str]:
    case = ctx.get("case")
    if case is None:
        return 1.0, (f"sum of the {n_elements} listed elements (no case.json: taken as one "
                     "per line, not projected on the axis)")
    g = case.geometry
    n_lines = int(g.n_lines)
    theta = math.asin(min(1.0, (g.disk_diameter_m / 2) / g.line_length_m))
    return n_lines * math.cos(theta) / n_elements, (
        f"{n_lines} lines x mean of {n_elements} listed elements x cos({math.degrees(theta):.1f}"
        " deg) (line angle of the constructed canopy)")


def _from_lines(h: dict[str, TimeHistory], ctx: dict) -> ForceData | None:
    for name, channel in (("elout", "axial"), ("sbtout", "belt_force"),
                          ("jntforc", "resultant_force")):
        d = h.get(name)
        if d is None or channel not in d.channels:
            continue
        v = d.channel(channel).values
        v = v if v.ndim == 2 else v[:, None]
        if name == "jntforc":
            total = np.nansum(np.abs(v), axis=1)
            how = f"sum of {v.shape[1]} joint resultant forces"
        else:
            factor, how = _line_factor(ctx, v.shape[1])
            total = np.nansum(v, axis=1) * factor
        return ForceData(time_s=d.time, opening_n=np.abs(total), vector_n=None,
                         source=f"{d.path.name}: {channel}, {how}")
    return None


def _from_spcforc(h: dict[str, TimeHistory], ctx: dict) -> ForceData | None:
    s = h.get("spcforc")
    if s is None:
        return None
    if {"x_resultant", "y_resultant", "z_resultant"} <= set(s.channels):
        react = _sum_xyz(s, ("x_resultant", "y_resultant", "z_resultant"))
        what = "force resultants"
    elif {"x_force", "y_force", "z_force"} <= set(s.channels):
        react = _sum_xyz(s)
        what = f"sum of {s.channel('x_force').values.shape[-1]} constrained nodes"
    else:
        return None
    vec = -react
    return ForceData(time_s=s.time, opening_n=np.linalg.norm(vec, axis=1), vector_n=vec,
                     source=f"{s.path.name}: |SPC reaction| ({what}; force on the structure "
                            "= -reaction)")


def _from_rbdout(h: dict[str, TimeHistory], ctx: dict) -> ForceData | None:
    r = h.get("rbdout")
    case = ctx.get("case")
    if r is None or case is None or "global_ax" not in r.channels:
        if r is not None and case is None:
            ctx["skipped"].append("rbdout present but no case.json (payload mass unknown)")
        return None
    ids = r.channel("global_ax").ids
    payload = ctx.get("deck_ids", {}).get("part_payload")
    k = int(np.flatnonzero(ids == payload)[0]) if ids is not None and payload in ids else 0
    m = case.payload.mass_kg
    g = case.flow.gravity_m_s2 if case.case.kind == "finite_mass" else 0.0
    def col(name: str) -> NDArray:
        v = r.channel(name).values
        return v[:, k] if v.ndim == 2 else v

    acc = np.stack([col("global_ax"), col("global_ay"), col("global_az")], axis=1)
    vec = m * (acc - np.array([0.0, 0.0, -g]))
    body = int(ids[k]) if ids is not None else 1
    note = "" if ids is None or len(ids) == 1 or payload in ids else (
        f" (first of {len(ids)} rigid bodies)")
    return ForceData(time_s=r.time, opening_n=np.linalg.norm(vec, axis=1), vector_n=vec,
                     source=f"{r.path.name}: payload m (a - g) of rigid body {body}{note}, "
                            f"m = {m:g} kg, g = {g:g} m/s2 along -Z")


#: Ordered force sources (name, function); the first that applies is used.
FORCE_SOURCES: tuple[tuple[str, Callable[[dict, dict], ForceData | None]], ...] = (
    ("dbfsi", _from_dbfsi),
    ("secforc", _from_secforc),
    ("line tensions", _from_lines),
    ("spcforc", _from_spcforc),
    ("rbdout", _from_rbdout),
)


def find_force(histories: dict[str, TimeHistory], *, case, axis: NDArray,
               deck_ids: dict | None = None) -> tuple[ForceData | None, list[str]]:
    """The first applicable force source, and why the others were skipped.

    ``deck_ids`` is the id plan the deck writer records in case.json (``deck.ids``): it names
    the canopy FSI surface and the payload part.
    """
    ctx = {"case": case, "axis": np.asarray(axis, dtype=float), "skipped": [],
           "deck_ids": dict(deck_ids or {})}
    for _, fn in FORCE_SOURCES:
        found = fn(histories, ctx)
        if found is not None and np.isfinite(found.opening_n).any():
            return found, ctx["skipped"]
    return None, ctx["skipped"]
