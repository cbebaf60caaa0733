"""The air of a deck as S-ALE cards (``air_box.mesh = "structured"``); called by the deck
builder in place of its explicit air mesh, air part, fill and boundary cards."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._exceptions import ParameterError
from ..meshing.model import PART_IDS
from . import sale as S
from . import tables as T
from ._air import air_material_cards
from ._ids import AIR_FILE, IDS

__all__ = ["SALE_IDS", "sale_air", "sale_fill_velocity", "sale_inflow_nodes", "sale_mesh",
           "sale_nonreflecting"]

#: Ids of the S-ALE cards (control points per axis, mesh, vector, box).
SALE_IDS = {"mesh": 1, "cp_x": 1, "cp_y": 2, "cp_z": 3, "vector_fill": 1, "box_inflow": 1}
#: Name of the air's multi-material group.
AIR_GROUP = "air"


def sale_air(b: Any) -> None:
    """Air material and EOS, the S-ALE multi-material group (no air *PART: the mesh part is
    generated with the mesh), and the air part set holding the mesh part."""
    fl = b.cfg.flow
    pid = PART_IDS["air"]
    b.deck.add(
        *air_material_cards(b),
        S.AleStructuredMultiMaterialGroup(ammgnm=AIR_GROUP, mid=pid, eosid=IDS["eos_air"],
                                          pref=b.u(fl.pressure_pa, "pressure")),
        T.SetPartList(title="air (the S-ALE mesh part)", sid=IDS["part_set_air"],
                      parts=np.array([pid])))


def _origin(b: Any) -> tuple[int | None, NDArray[np.float64]]:
    """(NID0, its position [m]): the confluence node for a moving (finite-mass) mesh."""
    if not b.finite:
        return None, np.zeros(3)
    c = b.s.confluence_node
    return int(b.num.struct_nodes(np.array([c]))[0]), b.s.points_m[c]


def sale_mesh(b: Any, next_eid: int) -> None:
    """Three control-point cards and *ALE_STRUCTURED_MESH in the air file; node and element
    ids start where the explicit mesh's would (NBID, EBID)."""
    box, us = b.box, b.us
    nid0, origin = _origin(b)
    counts = []
    for axis, (name, coords) in enumerate(zip("xyz", box.axes_m, strict=True)):
        n, x = S.control_points(coords)
        # with NID0 the control points are measured from the origin node (at the origin
        # here, so local and global coordinates coincide; the shift is kept general)
        b.deck.add(S.AleStructuredMeshControlPoints(
            cpid=SALE_IDS[f"cp_{name}"],
            n=n, x=us.to_deck_array(x - origin[axis], "length")), file=AIR_FILE)
        counts.append(int(n.size))
    nbid = int(b.num.air_nodes(np.array([0]))[0])
    b.deck.add(S.AleStructuredMesh(mshid=SALE_IDS["mesh"], dpid=PART_IDS["air"], nbid=nbid,
                                   ebid=next_eid, cpidx=SALE_IDS["cp_x"],
                                   cpidy=SALE_IDS["cp_y"], cpidz=SALE_IDS["cp_z"],
                                   nid0=nid0), file=AIR_FILE)
    b.element_ids["air"] = np.array([next_eid, next_eid + box.n_cells - 1], np.int64)
    b.info["element_id_ranges"] = {k: [int(v[0]), int(v[-1])]
                                   for k, v in b.element_ids.items()}
    b.info["air_mesh"] = {"kind": "structured", "control_points": counts,
                          "cells": box.n_cells, "nodes": box.n_nodes,
                          "first_node_id": nbid, "first_element_id": next_eid,
                          "moves_with_node": nid0,
                          "bytes_by_choice": S.air_mesh_bytes(box)}


def sale_nonreflecting(b: Any, faces: list[str]) -> None:
    """*BOUNDARY_SALE_MESH_FACE NONREFL on ``faces`` (air-box face names)."""
    flags = {flag: 1 if face in faces else None for flag, face in S.SALE_FACES}
    b.deck.add(S.BoundarySaleMeshFace(option="NONREFL", mshid=SALE_IDS["mesh"], **flags))


def sale_inflow_nodes(b: Any, inflow: list[str], sid: int) -> None:
    """The inflow faces' nodes as *SET_NODE_GENERAL boxes around each face (half a cell
    thick; one box for one face, else the union is refused)."""
    if len(inflow) != 1:
        # several inflow faces (inclined wind) need a union of boxes; one set per box
        # would need one prescribed-motion card per set
        raise ParameterError(
            f"{b.cfg.case_id}: air_box.mesh = 'structured' prescribes the inflow on one box "
            f"face; this wind enters through {', '.join(inflow)} (angle of attack "
            f"{b.cfg.flow.angle_of_attack_rad:.4g} rad). Use air_box.mesh = 'explicit' for "
            "an inclined free stream.")
    face = inflow[0]
    (x0, x1), (y0, y1), (z0, z1) = b.box.bounds_m
    lo, hi = [x0, y0, z0], [x1, y1, z1]
    axis, side = {"inflow": (2, 0), "outflow": (2, 1), "side_xmin": (0, 0),
                  "side_xmax": (0, 1), "side_ymin": (1, 0), "side_ymax": (1, 1)}[face]
    coords = b.box.axes_m[axis]
    half = 0.5 * float(coords[1] - coords[0] if side == 0 else coords[-1] - coords[-2])
    plane = coords[0] if side == 0 else coords[-1]
    lo = [v - 1e-6 * abs(v) - 1e-9 for v in lo]
    hi = [v + 1e-6 * abs(v) + 1e-9 for v in hi]
    lo[axis], hi[axis] = plane - half, plane + half
    u = b.u
    b.deck.add(S.DefineBox(boxid=SALE_IDS["box_inflow"], xmn=u(lo[0], "length"),
                           xmx=u(hi[0], "length"), ymn=u(lo[1], "length"),
                           ymx=u(hi[1], "length"), zmn=u(lo[2], "length"),
                           zmx=u(hi[2], "length")),
               S.SetNodeGeneral(sid=sid, e1=SALE_IDS["box_inflow"]))
    b.info.setdefault("air_mesh", {})["inflow_node_box_m"] = [lo, hi]


def sale_fill_velocity(b: Any, v: NDArray[np.float64] | None) -> None:
    """Fill the whole mesh with the air group, at velocity ``v`` [m/s] (None: at rest)."""
    if v is not None:
        b.deck.add(S.DefineVector(vid=SALE_IDS["vector_fill"], xt=b.u(v[0], "velocity"),
                                  yt=b.u(v[1], "velocity"), zt=b.u(v[2], "velocity")))
    b.deck.add(S.AleStructuredMeshVolumeFilling(
        mshid=SALE_IDS["mesh"], ammgto=AIR_GROUP, nsample=3,
        vid=None if v is None else SALE_IDS["vector_fill"]))
