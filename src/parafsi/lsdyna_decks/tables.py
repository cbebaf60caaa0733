"""Bulk and list keywords: nodes, elements, reference geometry, sets, curves, includes.

Their data are numpy arrays written by the vectorised kernel (one line per row). Layouts
(LS-DYNA manual; reference section 1): *NODE ``NID X Y Z TC RC`` as I8 + 3 x E16 + 2 x I8;
element cards 8-column integers; *ELEMENT_SOLID in the one-line form ``EID PID N1..N8``
(80 columns; dynars 1.1 and lsdyna-mesh-reader 0.2 misread the two-card form) except in long
format, where the one-line form would need 200 columns and the two-card form (``EID PID`` /
``N1..N8``, 160 columns) is written instead; *AIRBAG_REFERENCE_GEOMETRY rows like *NODE;
*DEFINE_CURVE points in 2 x 20 columns.

Examples
--------
>>> import numpy as np
>>> nodes = Node(nid=np.array([1, 2]), xyz=np.array([[0.0, 0.0, 0.0], [1.5, -2.0, 0.25]]))
>>> print(nodes.to_text(comments=False), end="")
*NODE
       1 0.0000000000000 0.0000000000000 0.0000000000000
       2 1.5000000000000-2.0000000000000 0.2500000000000
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError
from ._base import Keyword
from .fields import Card, Field, IdList, Rows, When

__all__ = [
    "AirbagReferenceGeometry",
    "DefineCurve",
    "ElementBeam",
    "ElementSeatbelt",
    "ElementShell",
    "ElementShellBeta",
    "ElementSolid",
    "Include",
    "Node",
    "SetBeam",
    "SetNodeList",
    "SetPartList",
    "SetSegment",
    "Title",
]


def _ids(a: ArrayLike, name: str) -> NDArray[np.int64]:
    arr = np.asarray(a)
    if arr.dtype.kind not in "iu":
        raise ParameterError(f"{name} must be integers. Got dtype {arr.dtype}.")
    return arr.astype(np.int64, copy=False)


def _table(a: ArrayLike, name: str, width: int, dtype: type) -> NDArray:
    arr = np.asarray(a, dtype=dtype)
    if arr.ndim != 2 or arr.shape[1] != width:
        raise ParameterError(f"{name} must have shape (n, {width}). Got {arr.shape}.")
    return arr


def _same_length(owner: str, **arrays: NDArray | None) -> None:
    lengths = {k: len(v) for k, v in arrays.items() if v is not None and np.ndim(v) > 0}
    if len(set(lengths.values())) > 1:
        raise ParameterError(f"{owner}: columns must have the same length. Got {lengths}.")


_SET_CARD = (Field("da1"), Field("da2"), Field("da3"), Field("da4"),
             Field("solver", str, 10))
_TITLE_OPTION = (("_TITLE", When("title", "given")),)
_TITLE_CARD = Card((Field("title", str, 80),), when=When("title", "given"))


@dataclass(frozen=True, kw_only=True, slots=True)
class Node(Keyword):
    """*NODE: ids (n,) and coordinates (n, 3) in the deck's length unit."""

    keyword: ClassVar[str] = "*NODE"
    cards: ClassVar = (Rows((Field("nid", int, 8, defines="node"),
                             Field("xyz", float, 16, label="x,y,z", count=3),
                             Field("tc", int, 8), Field("rc", int, 8))),)
    nid: NDArray[np.int64]
    xyz: NDArray[np.float64]
    tc: NDArray[np.int64] | int | None = None
    rc: NDArray[np.int64] | int | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "nid", _ids(self.nid, "Node nid"))
        object.__setattr__(self, "xyz", _table(self.xyz, "Node xyz", 3, np.float64))
        _same_length("Node", nid=self.nid, xyz=self.xyz)


@dataclass(frozen=True, kw_only=True, slots=True)
class AirbagReferenceGeometry(Keyword):
    """*AIRBAG_REFERENCE_GEOMETRY: stress-free positions of fabric nodes (same ids as the
    folded mesh), one ``NID X Y Z`` row per node."""

    keyword: ClassVar[str] = "*AIRBAG_REFERENCE_GEOMETRY"
    cards: ClassVar = (Rows((Field("nid", int, 8, ref="node"),
                             Field("xyz", float, 16, label="x,y,z", count=3))),)
    nid: NDArray[np.int64]
    xyz: NDArray[np.float64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "nid", _ids(self.nid, "AirbagReferenceGeometry nid"))
        object.__setattr__(self, "xyz", _table(self.xyz, "AirbagReferenceGeometry xyz", 3,
                                               np.float64))
        _same_length("AirbagReferenceGeometry", nid=self.nid, xyz=self.xyz)


def _element_init(self, owner: str, n_nodes: int) -> None:
    object.__setattr__(self, "eid", _ids(self.eid, f"{owner} eid"))
    if np.ndim(self.pid) > 0:
        object.__setattr__(self, "pid", _ids(self.pid, f"{owner} pid"))
    object.__setattr__(self, "nodes", _table(_ids(self.nodes, f"{owner} nodes"),
                                             f"{owner} nodes", n_nodes, np.int64))
    _same_length(owner, eid=self.eid, pid=self.pid, nodes=self.nodes)


@dataclass(frozen=True, kw_only=True, slots=True)
class ElementShell(Keyword):
    """*ELEMENT_SHELL: ``EID PID N1 N2 N3 N4`` (a triangle repeats N3 as N4)."""

    keyword: ClassVar[str] = "*ELEMENT_SHELL"
    cards: ClassVar = (Rows((Field("eid", int, 8, defines="element"),
                             Field("pid", int, 8, ref="part"),
                             Field("nodes", int, 8, label="n", count=4, ref="node"))),)
    eid: NDArray[np.int64]
    pid: NDArray[np.int64] | int
    nodes: NDArray[np.int64]

    def __post_init__(self) -> None:
        _element_init(self, "ElementShell", 4)


@dataclass(frozen=True, kw_only=True, slots=True)
class ElementShellBeta(Keyword):
    """*ELEMENT_SHELL_BETA: ``EID PID N1..N8`` (8 x I8), then ``THIC1..THIC4 BETA``
    (5 x E16): BETA [deg] turns the material a-axis about the shell normal from the edge
    N1 -> N2 (MAT_FABRIC AOPT = 0); blank thicknesses take the section's (PyDyna's
    ``element/element_shell_beta.py`` has the same two cards)."""

    keyword: ClassVar[str] = "*ELEMENT_SHELL_BETA"
    cards: ClassVar = (Rows((Field("eid", int, 8, defines="element"),
                             Field("pid", int, 8, ref="part"),
                             Field("nodes", int, 8, label="n", count=4, ref="node"),
                             Field("n5_n8", int, 8, label="n", count=4),
                             Field("thic", float, 16, count=4),
                             Field("beta", float, 16)), line_break=4),)
    eid: NDArray[np.int64]
    pid: NDArray[np.int64] | int
    nodes: NDArray[np.int64]
    beta: NDArray[np.float64]
    n5_n8: None = None
    thic: None = None

    def __post_init__(self) -> None:
        _element_init(self, "ElementShellBeta", 4)
        beta = np.asarray(self.beta, dtype=np.float64)
        if beta.shape != (len(self.eid),) or not np.all(np.isfinite(beta)):
            raise ParameterError(f"ElementShellBeta: 'beta' must be {len(self.eid)} finite "
                                 f"angles [deg]. Got shape {beta.shape}.")
        object.__setattr__(self, "beta", beta)


@dataclass(frozen=True, kw_only=True, slots=True)
class ElementBeam(Keyword):
    """*ELEMENT_BEAM: ``EID PID N1 N2`` (N3, the orientation node, is not needed by cables
    and trusses)."""

    keyword: ClassVar[str] = "*ELEMENT_BEAM"
    cards: ClassVar = (Rows((Field("eid", int, 8, defines="element"),
                             Field("pid", int, 8, ref="part"),
                             Field("nodes", int, 8, label="n", count=2, ref="node"))),)
    eid: NDArray[np.int64]
    pid: NDArray[np.int64] | int
    nodes: NDArray[np.int64]

    def __post_init__(self) -> None:
        _element_init(self, "ElementBeam", 2)


@dataclass(frozen=True, kw_only=True, slots=True)
class ElementSeatbelt(Keyword):
    """*ELEMENT_SEATBELT: ``EID PID N1 N2 SBRID SLEN`` (SLEN, initial slack length, E16)."""

    keyword: ClassVar[str] = "*ELEMENT_SEATBELT"
    cards: ClassVar = (Rows((Field("eid", int, 8, defines="element"),
                             Field("pid", int, 8, ref="part"),
                             Field("nodes", int, 8, label="n", count=2, ref="node"),
                             Field("sbrid", int, 8), Field("slen", float, 16))),)
    eid: NDArray[np.int64]
    pid: NDArray[np.int64] | int
    nodes: NDArray[np.int64]
    sbrid: NDArray[np.int64] | int | None = None
    slen: NDArray[np.float64] | float | None = None

    def __post_init__(self) -> None:
        _element_init(self, "ElementSeatbelt", 2)


@dataclass(frozen=True, kw_only=True, slots=True)
class ElementSolid(Keyword):
    """*ELEMENT_SOLID, one-line form ``EID PID N1..N8`` (two-card form in long format)."""

    keyword: ClassVar[str] = "*ELEMENT_SOLID"
    cards: ClassVar = (Rows((Field("eid", int, 8, defines="element"),
                             Field("pid", int, 8, ref="part"),
                             Field("nodes", int, 8, label="n", count=8, ref="node")),
                            long_break=2),)
    eid: NDArray[np.int64]
    pid: NDArray[np.int64] | int
    nodes: NDArray[np.int64]

    def __post_init__(self) -> None:
        _element_init(self, "ElementSolid", 8)


@dataclass(frozen=True, kw_only=True, slots=True)
class SetNodeList(Keyword):
    """*SET_NODE_LIST(_TITLE): node set SID with its node ids, eight per card."""

    keyword: ClassVar[str] = "*SET_NODE_LIST"
    options: ClassVar = _TITLE_OPTION
    cards: ClassVar = (_TITLE_CARD, Card((Field("sid", int, defines="node_set"), *_SET_CARD)),
                       IdList("nodes", ref="node"))
    title: str | None = None
    sid: int
    da1: float | None = None
    da2: float | None = None
    da3: float | None = None
    da4: float | None = None
    solver: str | None = None
    nodes: NDArray[np.int64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _ids(self.nodes, "SetNodeList nodes").ravel())


@dataclass(frozen=True, kw_only=True, slots=True)
class SetPartList(Keyword):
    """*SET_PART_LIST(_TITLE): part set SID with its part ids."""

    keyword: ClassVar[str] = "*SET_PART_LIST"
    options: ClassVar = _TITLE_OPTION
    cards: ClassVar = (_TITLE_CARD, Card((Field("sid", int, defines="part_set"), *_SET_CARD)),
                       IdList("parts", ref="part"))
    title: str | None = None
    sid: int
    da1: float | None = None
    da2: float | None = None
    da3: float | None = None
    da4: float | None = None
    solver: str | None = None
    parts: NDArray[np.int64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "parts", _ids(self.parts, "SetPartList parts").ravel())


@dataclass(frozen=True, kw_only=True, slots=True)
class SetSegment(Keyword):
    """*SET_SEGMENT(_TITLE): segments ``N1 N2 N3 N4`` (normal by the right-hand rule)."""

    keyword: ClassVar[str] = "*SET_SEGMENT"
    options: ClassVar = _TITLE_OPTION
    cards: ClassVar = (_TITLE_CARD,
                       Card((Field("sid", int, defines="segment_set"), *_SET_CARD)),
                       Rows((Field("nodes", int, 10, label="n", count=4, ref="node"),),
                            header=False))
    title: str | None = None
    sid: int
    da1: float | None = None
    da2: float | None = None
    da3: float | None = None
    da4: float | None = None
    solver: str | None = None
    nodes: NDArray[np.int64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _table(_ids(self.nodes, "SetSegment nodes"),
                                                 "SetSegment nodes", 4, np.int64))


@dataclass(frozen=True, kw_only=True, slots=True)
class SetBeam(Keyword):
    """*SET_BEAM(_TITLE): beam element set SID with its element ids."""

    keyword: ClassVar[str] = "*SET_BEAM"
    options: ClassVar = _TITLE_OPTION
    cards: ClassVar = (_TITLE_CARD, Card((Field("sid", int, defines="beam_set"),)),
                       IdList("elements", ref="element"))
    title: str | None = None
    sid: int
    elements: NDArray[np.int64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "elements", _ids(self.elements, "SetBeam elements").ravel())


@dataclass(frozen=True, kw_only=True, slots=True)
class DefineCurve(Keyword):
    """*DEFINE_CURVE(_TITLE): abscissa/ordinate pairs (2 x E20) with scale factors."""

    keyword: ClassVar[str] = "*DEFINE_CURVE"
    options: ClassVar = _TITLE_OPTION
    cards: ClassVar = (
        _TITLE_CARD,
        Card((Field("lcid", int, defines="curve"), Field("sidr", int),
              Field("sfa", zero_default=1.0), Field("sfo", zero_default=1.0), Field("offa"),
              Field("offo"), Field("dattyp", int), Field("lcint", int))),
        Rows((Field("a1", float, 20, style="sci"), Field("o1", float, 20, style="sci"))),
    )
    title: str | None = None
    lcid: int
    sidr: int | None = None
    sfa: float | None = None
    sfo: float | None = None
    offa: float | None = None
    offo: float | None = None
    dattyp: int | None = None
    lcint: int | None = None
    a1: NDArray[np.float64]
    o1: NDArray[np.float64]

    def __post_init__(self) -> None:
        a = np.asarray(self.a1, dtype=np.float64).ravel()
        o = np.asarray(self.o1, dtype=np.float64).ravel()
        if a.size != o.size or a.size < 2 or np.any(np.diff(a) <= 0):
            raise ParameterError(f"DefineCurve {self.lcid}: needs >= 2 points with strictly "
                                 f"increasing abscissae. Got {a.size} abscissae, "
                                 f"{o.size} ordinates.")
        object.__setattr__(self, "a1", a)
        object.__setattr__(self, "o1", o)

    @classmethod
    def constant(cls, lcid: int, value: float, *, until: float,
                 title: str | None = None) -> DefineCurve:
        """A constant curve: ``value`` from 0 to ``until`` (beyond the end time)."""
        return cls(lcid=lcid, title=title, a1=np.array([0.0, until]),
                   o1=np.array([value, value]))


@dataclass(frozen=True, kw_only=True, slots=True)
class Include(Keyword):
    """*INCLUDE: one file name relative to the including file (up to 80 characters)."""

    keyword: ClassVar[str] = "*INCLUDE"
    cards: ClassVar = (Card((Field("filename", str, 80),)),)
    filename: str


@dataclass(frozen=True, kw_only=True, slots=True)
class Title(Keyword):
    """*TITLE: one 80-character line shown in d3hsp and LS-PrePost."""

    keyword: ClassVar[str] = "*TITLE"
    cards: ClassVar = (Card((Field("title", str, 80),)),)
    title: str
