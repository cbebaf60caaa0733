"""Structured ALE (S-ALE): the air box as a few cards LS-DYNA expands into the grid itself.

``air_box.mesh = "structured"`` replaces the millions of *NODE and *ELEMENT_SOLID lines of
the explicit air box by (Hao Chen's S-ALE notes, ftp.lstc.com/anonymous/outgoing/hao/sale/,
and the keyword classes of ansys-dyna-core, which are generated from the manual):

* three *ALE_STRUCTURED_MESH_CONTROL_POINTS (node index N, coordinate X per line; nodes
  between two control points are spaced evenly), one per axis, from
  :func:`control_points`: the ends of every uniform run of the explicit grid and every node
  of its graded runs, so the generated node planes are the explicit grid's
  (:func:`grid_from_control_points` is the expansion rule; the tests check it);
* *ALE_STRUCTURED_MESH: mesh id, the mesh part DPID (generated with the mesh, no *PART, no
  material), first node and element ids NBID/EBID, the three control-point ids and, for a
  mesh that moves, the origin node NID0 whose motion translates the grid;
* *ALE_STRUCTURED_MULTI-MATERIAL_GROUP: the air's material and EOS by name (the S-ALE form
  of the multi-material group, no material *PART; LS-DYNA R13 onwards, Oasys PRIMER 22.1
  manual, "ALE");
* *ALE_STRUCTURED_MESH_VOLUME_FILLING: fill the whole mesh with the air group, with an
  initial velocity from a *DEFINE_VECTOR;
* *BOUNDARY_SALE_MESH_FACE: non-reflecting mesh faces (flags -X +X -Y +Y -Z +Z);
* the inflow face's nodes as a *SET_NODE_GENERAL box (the generated node numbering is not
  needed), for the prescribed free stream.

Coupling stays *CONSTRAINED_LAGRANGE_IN_SOLID with the mesh part as the ALE side (the S-ALE
notes: "in all ALE related keywords, PID should be the mesh part ID"); it keeps the porous
leakage curve LCIDPOR. A structured deck needs :data:`STRUCTURED_ALE_SINCE` or newer
(:func:`check_structured_release`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from .._exceptions import ParameterError
from ._base import Keyword
from .fields import Card, Field, Rows
from .releases import release_key

__all__ = [
    "STRUCTURED_ALE_SINCE",
    "AleStructuredMesh",
    "AleStructuredMeshControlPoints",
    "AleStructuredMeshVolumeFilling",
    "AleStructuredMultiMaterialGroup",
    "BoundarySaleMeshFace",
    "DefineBox",
    "DefineVector",
    "SetNodeGeneral",
    "air_mesh_bytes",
    "check_structured_release",
    "control_points",
    "grid_from_control_points",
    "structured_ale_supported",
]

#: First release with every S-ALE card parafsi writes: *ALE_STRUCTURED_MULTI-MATERIAL_GROUP
#: arrived with R13 (Oasys PRIMER 22.1 manual, "ALE": "from Ansys LS-DYNA R13 onwards").
STRUCTURED_ALE_SINCE = "R13.0"
#: Relative tolerance for two neighbouring cells to be one uniform run [-].
_UNIFORM_RTOL = 1e-9


def structured_ale_supported(release: str) -> bool:
    """Whether LS-DYNA ``release`` (``"R13.1"``) reads every S-ALE card parafsi writes.

    Parameters
    ----------
    release : str
        ``R<major>.<minor>``.
    """
    return release_key(release) >= release_key(STRUCTURED_ALE_SINCE)


def check_structured_release(release: str) -> None:
    """Refuse a structured (S-ALE) deck for a release older than
    :data:`STRUCTURED_ALE_SINCE`.

    Parameters
    ----------
    release : str
        ``solver.release`` of the case.

    Raises
    ------
    ParameterError
        Naming the release, the rule and the two ways out.
    """
    if not structured_ale_supported(release):
        raise ParameterError(
            f"air_box.mesh = 'structured' writes S-ALE cards (*ALE_STRUCTURED_MESH, "
            f"*ALE_STRUCTURED_MULTI-MATERIAL_GROUP) that need LS-DYNA {STRUCTURED_ALE_SINCE} "
            f"or newer; solver.release is {release}. Set solver.release to "
            f"{STRUCTURED_ALE_SINCE} or newer, or air_box.mesh = 'explicit'.")


def control_points(coords: NDArray[np.float64]) -> tuple[NDArray[np.int64],
                                                         NDArray[np.float64]]:
    """Control points ``(N (1-based node index), X)`` reproducing ``coords``: both ends of
    every run of equal cells and every node inside graded runs.

    Parameters
    ----------
    coords : numpy.ndarray
        Increasing grid-line coordinates of one axis, shape ``(n + 1,)``.

    Returns
    -------
    n : numpy.ndarray of int
        Node indices, 1-based, increasing, first 1 and last ``n + 1``.
    x : numpy.ndarray
        Their coordinates (``coords[n - 1]``).
    """
    a = np.asarray(coords, dtype=np.float64)
    d = np.diff(a)
    same = np.abs(d[1:] - d[:-1]) <= _UNIFORM_RTOL * np.maximum(d[1:], d[:-1])
    # node k (1 .. n-1) is interior to a uniform run when the cells on both sides are equal
    keep = np.ones(a.size, dtype=bool)
    keep[1:-1] = ~same
    idx = np.flatnonzero(keep)
    return idx + 1, a[idx]


def grid_from_control_points(n: NDArray[np.int64], x: NDArray[np.float64]
                             ) -> NDArray[np.float64]:
    """The node coordinates LS-DYNA generates from control points without RATIO: nodes
    between two control points evenly spaced.

    Parameters
    ----------
    n : numpy.ndarray of int
        1-based node indices of the control points, increasing.
    x : numpy.ndarray
        Their coordinates.
    """
    n = np.asarray(n, dtype=np.int64)
    return np.interp(np.arange(1, n[-1] + 1, dtype=np.float64), n.astype(np.float64),
                     np.asarray(x, dtype=np.float64))


#: Bytes of one *NODE row (I8 + 3 x E16 + newline) and one one-line *ELEMENT_SOLID row
#: (10 x I8 + newline) in standard format; of one control-point row (3 x 20 + newline).
NODE_ROW_BYTES, SOLID_ROW_BYTES, CONTROL_POINT_ROW_BYTES = 57, 81, 61
#: Bytes of the fixed S-ALE cards besides the control-point rows (mesh, group, filling,
#: faces, box, vector, with their comment lines), rounded up.
SALE_FIXED_BYTES = 2048


def air_mesh_bytes(box) -> dict[str, int]:
    """Size of the air mesh in the deck for both choices [bytes]: ``explicit`` (its *NODE
    and *ELEMENT_SOLID rows, standard format; boundary sets not counted) and ``structured``
    (control-point rows plus the fixed S-ALE cards).

    Parameters
    ----------
    box : parafsi.meshing.AirBoxMesh
        The air box.
    """
    cps = sum(int(control_points(a)[0].size) for a in box.axes_m)
    return {"explicit": NODE_ROW_BYTES * box.n_nodes + SOLID_ROW_BYTES * box.n_cells,
            "structured": CONTROL_POINT_ROW_BYTES * cps + SALE_FIXED_BYTES}


def _i(name: str, **kw) -> Field:
    return Field(name, int, **kw)


def _f(name: str, **kw) -> Field:
    return Field(name, float, **kw)


_U = Field("_", float)


@dataclass(frozen=True, kw_only=True, slots=True)
class AleStructuredMeshControlPoints(Keyword):
    """*ALE_STRUCTURED_MESH_CONTROL_POINTS: CPID (blank) ICASE SFO (blank) OFFO, then one
    ``N X RATIO`` line per point (3 x 20 columns; PyDyna
    ``ale/ale_structured_mesh_control_points.py``)."""

    keyword: ClassVar[str] = "*ALE_STRUCTURED_MESH_CONTROL_POINTS"
    cards: ClassVar = (
        Card((_i("cpid", defines="control_points"), _U, _i("icase"),
              _f("sfo", zero_default=1.0), _U,
              _f("offo"))),
        Rows((Field("n", int, 20), Field("x", float, 20, style="sci"),
              Field("ratio", float, 20))),
    )
    cpid: int
    icase: int | None = None
    sfo: float | None = None
    offo: float | None = None
    n: NDArray[np.int64]
    x: NDArray[np.float64]
    ratio: None = None

    def __post_init__(self) -> None:
        n = np.asarray(self.n, dtype=np.int64)
        x = np.asarray(self.x, dtype=np.float64)
        if n.shape != x.shape or n.size < 2 or n[0] != 1 or np.any(np.diff(n) <= 0) \
                or np.any(np.diff(x) <= 0):
            raise ParameterError(f"AleStructuredMeshControlPoints {self.cpid}: needs >= 2 "
                                 "points, N from 1 increasing and X increasing.")
        object.__setattr__(self, "n", n)
        object.__setattr__(self, "x", x)


@dataclass(frozen=True, kw_only=True, slots=True)
class AleStructuredMesh(Keyword):
    """*ALE_STRUCTURED_MESH: MSHID DPID NBID EBID (3 blank) TDEATH / CPIDX CPIDY CPIDZ NID0
    LCSID (PyDyna ``ale/ale_structured_mesh.py``). DPID is the mesh part, generated with
    the mesh (no *PART); NID0's motion translates the generated grid."""

    keyword: ClassVar[str] = "*ALE_STRUCTURED_MESH"
    cards: ClassVar = (
        Card((_i("mshid", defines="sale_mesh"), _i("dpid", defines="part"), _i("nbid"),
              _i("ebid"), _U, _U, _U, _f("tdeath", zero_default=1e16))),
        Card((_i("cpidx", ref="control_points"), _i("cpidy", ref="control_points"),
              _i("cpidz", ref="control_points"), _i("nid0", ref="node"), _i("lcsid"))),
    )
    mshid: int
    dpid: int
    nbid: int
    ebid: int
    tdeath: float | None = None
    cpidx: int
    cpidy: int
    cpidz: int
    nid0: int | None = None
    lcsid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class AleStructuredMultiMaterialGroup(Keyword):
    """*ALE_STRUCTURED_MULTI-MATERIAL_GROUP: AMMGNM MID EOSID (4 blank) PREF, one group per
    keyword here (PyDyna ``ale/ale_structured_multi__material_group.py``)."""

    keyword: ClassVar[str] = "*ALE_STRUCTURED_MULTI-MATERIAL_GROUP"
    cards: ClassVar = (Card((Field("ammgnm", str, 10), _i("mid", ref="material"),
                             _i("eosid", ref="eos"), _U, _U, _U, _U, _f("pref"))),)
    ammgnm: str
    mid: int
    eosid: int
    pref: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class AleStructuredMeshVolumeFilling(Keyword):
    """*ALE_STRUCTURED_MESH_VOLUME_FILLING: MSHID (blank) AMMGTO (blank) NSAMPLE (2 blank)
    VID / GEOM IN/OUT E1..E5 (PyDyna ``ale/ale_structured_mesh_volume_filling.py``);
    ``GEOM = ALL`` fills the whole mesh, VID's XT YT ZT give the initial velocity."""

    keyword: ClassVar[str] = "*ALE_STRUCTURED_MESH_VOLUME_FILLING"
    cards: ClassVar = (
        Card((_i("mshid", ref="sale_mesh"), _U, Field("ammgto", str, 10), _U,
              _i("nsample", zero_default=3), _U, _U, _i("vid", ref="vector"))),
        Card((Field("geom", str, 10), _i("in_out", label="in/out"), _f("e1"), _f("e2"),
              _f("e3"), _f("e4"), _f("e5"))),
    )
    mshid: int
    ammgto: str
    nsample: int | None = None
    vid: int | None = None
    geom: str = "ALL"
    in_out: int | None = None
    e1: float | None = None
    e2: float | None = None
    e3: float | None = None
    e4: float | None = None
    e5: float | None = None


#: Face flag names of *BOUNDARY_SALE_MESH_FACE in card order, and the air-box face each is.
SALE_FACES = (("xneg", "side_xmin"), ("xpos", "side_xmax"), ("yneg", "side_ymin"),
              ("ypos", "side_ymax"), ("zneg", "inflow"), ("zpos", "outflow"))


@dataclass(frozen=True, kw_only=True, slots=True)
class BoundarySaleMeshFace(Keyword):
    """*BOUNDARY_SALE_MESH_FACE: OPTION MSHID -X +X -Y +Y -Z +Z (1 = the face gets the
    condition; OPTION FIXED, NOFLOW, SYMM or NONREFL; PyDyna
    ``boundary/boundary_sale_mesh_face.py``)."""

    keyword: ClassVar[str] = "*BOUNDARY_SALE_MESH_FACE"
    cards: ClassVar = (Card((Field("option", str, 10), _i("mshid", ref="sale_mesh"),
                             _i("xneg", label="-x"), _i("xpos", label="+x"),
                             _i("yneg", label="-y"), _i("ypos", label="+y"),
                             _i("zneg", label="-z"), _i("zpos", label="+z"))),)
    option: str
    mshid: int
    xneg: int | None = None
    xpos: int | None = None
    yneg: int | None = None
    ypos: int | None = None
    zneg: int | None = None
    zpos: int | None = None

    def __post_init__(self) -> None:
        if self.option not in ("FIXED", "NOFLOW", "SYMM", "NONREFL"):
            raise ParameterError(f"BoundarySaleMeshFace: 'option' must be one of FIXED, "
                                 f"NOFLOW, SYMM, NONREFL. Got {self.option!r}.")


@dataclass(frozen=True, kw_only=True, slots=True)
class DefineVector(Keyword):
    """*DEFINE_VECTOR: VID XT YT ZT XH YH ZH CID (PyDyna ``define/define_vector.py``)."""

    keyword: ClassVar[str] = "*DEFINE_VECTOR"
    cards: ClassVar = (Card((_i("vid", defines="vector"), _f("xt"), _f("yt"), _f("zt"),
                             _f("xh"), _f("yh"), _f("zh"), _i("cid"))),)
    vid: int
    xt: float
    yt: float
    zt: float
    xh: float | None = None
    yh: float | None = None
    zh: float | None = None
    cid: int | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DefineBox(Keyword):
    """*DEFINE_BOX: BOXID XMN XMX YMN YMX ZMN ZMX (PyDyna ``define/define_box.py``)."""

    keyword: ClassVar[str] = "*DEFINE_BOX"
    cards: ClassVar = (Card((_i("boxid", defines="box"), _f("xmn"), _f("xmx"), _f("ymn"),
                             _f("ymx"), _f("zmn"), _f("zmx"))),)
    boxid: int
    xmn: float
    xmx: float
    ymn: float
    ymx: float
    zmn: float
    zmx: float


@dataclass(frozen=True, kw_only=True, slots=True)
class SetNodeGeneral(Keyword):
    """*SET_NODE_GENERAL with one ``BOX`` line: every node inside box E1 (PyDyna
    ``set/set_node_general.py``: SID DA1-DA4 SOLVER / OPTION E1..E7)."""

    keyword: ClassVar[str] = "*SET_NODE_GENERAL"
    cards: ClassVar = (
        Card((_i("sid", defines="node_set"),)),
        Card((Field("option", str, 10), _i("e1", ref="box"))),
    )
    sid: int
    option: str = "BOX"
    e1: int
