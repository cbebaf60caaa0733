"""The mesh data API that the deck writer and the exporters consume (pure numpy).

Frame (the deck frame of DESIGN.md): Z up, the suspension-line confluence point at the origin,
the canopy apex toward +Z, the payload below the origin. Every coordinate is in metres.

Two objects:

* :class:`StructureMesh` - canopy (disk, band), radial tapes across the gap, suspension lines
  and, for finite-mass cases, the payload surface. Nodes are numbered 0..N-1 in one array;
  every part refers to them by 0-based index. Node and element *ids* are assigned by the deck
  writer, not here. Two coordinate arrays share those indices: ``points_m`` (the folded
  initial shape the simulation starts from) and ``reference_points_m`` (the constructed,
  stress-free shape).
* :class:`AirBoxMesh` - the ALE air box, a structured hexahedral grid given by its three
  coordinate vectors; nodes and cells are generated on demand (also in chunks) so that a
  writer never has to hold 1M x 8 arrays unless it wants to.

Conventions
-----------
Shell cells (``cell_type == "quad"``) have 4 nodes; a triangle inside a quad part is stored
as a degenerate quad whose last two nodes are equal (``cells[:, 2] == cells[:, 3]``), which is
LS-DYNA's *ELEMENT_SHELL convention, so each canopy part is one part card. Canopy shell
normals, ``(n1 - n0) x (n3 - n0)``, point out of the canopy in the reference shape (disk:
+Z, band: radially outward) and stay consistent in the folded shape (every fold motion is a
proper rigid motion). The edge n0 -> n1 runs along the gore's meridian (from the vent toward
the skirt), so an element-based material axis (LS-DYNA AOPT = 0) is the meridional
direction.

Hexahedra: n0..n3 the bottom face counter-clockwise seen from +Z, n4..n7 the top face above
them (positive Jacobian, the LS-DYNA and VTK ordering).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError

__all__ = [
    "AIR_BOX_FACES",
    "CELL_TYPES",
    "PART_IDS",
    "AirBoxMesh",
    "FoldInfo",
    "MeshPart",
    "StructureMesh",
]

#: Cell type -> nodes per cell (meshio names).
CELL_TYPES: Mapping[str, int] = MappingProxyType(
    {"quad": 4, "triangle": 3, "line": 2, "hexahedron": 8})

#: Part name -> part id carried as the ``part_id`` cell data of every written mesh file
#: (the deck writer may use the same numbers as LS-DYNA PIDs).
PART_IDS: Mapping[str, int] = MappingProxyType(
    {"disk": 1, "band": 2, "tapes": 3, "lines": 4, "payload": 5, "air": 6, "ring_tapes": 10})

#: Air-box face name -> (axis 0/1/2 for x/y/z, 0 = low side, 1 = high side). ``inflow`` is the
#: -Z face (the relative wind blows toward +Z), ``outflow`` the +Z face; ``sides`` (not listed
#: here) is the union of the four side faces.
AIR_BOX_FACES: Mapping[str, tuple[int, int]] = MappingProxyType({
    "inflow": (2, 0),
    "outflow": (2, 1),
    "side_xmin": (0, 0),
    "side_xmax": (0, 1),
    "side_ymin": (1, 0),
    "side_ymax": (1, 1),
})


def _frozen_array(a: ArrayLike, dtype: type, *, name: str, ndim: int,
                  width: int | None = None) -> NDArray:
    arr = np.array(a, dtype=dtype, copy=True)
    if arr.ndim != ndim or (width is not None and arr.shape[-1] != width):
        want = f"(n, {width})" if width is not None else f"{ndim}-D"
        raise ParameterError(f"{name} must have shape {want}. Got shape {arr.shape} instead.")
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, kw_only=True, slots=True)
class MeshPart:
    """One named part: cells of one type referring to the mesh's nodes by 0-based index.

    Parameters
    ----------
    name : str
        ``"disk"``, ``"band"``, ``"tapes"``, ``"lines"``, ``"ring_tapes"`` or
        ``"payload"``.
    cell_type : str
        One of :data:`CELL_TYPES` (``"quad"``, ``"triangle"``, ``"line"``,
        ``"hexahedron"``). Quad parts may hold triangles as degenerate quads
        (``n2 == n3``).
    cells : array_like of int, shape (n_cells, nodes_per_cell)
        Connectivity, 0-based node indices (stored read-only, int64).
    """

    name: str
    cell_type: str
    cells: NDArray[np.int64]

    def __post_init__(self) -> None:
        if self.cell_type not in CELL_TYPES:
            raise ParameterError(
                f"MeshPart {self.name!r}: 'cell_type' must be one of: "
                f"{', '.join(CELL_TYPES)}. Got {self.cell_type!r} instead.")
        object.__setattr__(self, "cells", _frozen_array(
            self.cells, np.int64, name=f"MeshPart {self.name!r} cells", ndim=2,
            width=CELL_TYPES[self.cell_type]))

    @property
    def part_id(self) -> int:
        """The part's id from :data:`PART_IDS` (0 for a name not listed there)."""
        return PART_IDS.get(self.name, 0)

    @property
    def n_cells(self) -> int:
        """Number of cells [-]."""
        return int(self.cells.shape[0])

    @property
    def triangle_mask(self) -> NDArray[np.bool_]:
        """Boolean (n_cells,): True where a quad cell is a degenerate quad (a triangle)."""
        if self.cell_type == "triangle":
            return np.ones(self.n_cells, dtype=bool)
        if self.cell_type != "quad":
            return np.zeros(self.n_cells, dtype=bool)
        return self.cells[:, 2] == self.cells[:, 3]

    @property
    def n_triangles(self) -> int:
        """Number of triangles (degenerate quads included) [-]."""
        return int(np.count_nonzero(self.triangle_mask))

    def cell_blocks(self) -> list[tuple[str, NDArray[np.int64]]]:
        """``[(meshio cell type, cells)]``: quads and triangles split, empty blocks left out."""
        if self.cell_type != "quad":
            return [(self.cell_type, self.cells)] if self.n_cells else []
        tri = self.triangle_mask
        blocks = [("quad", self.cells[~tri]), ("triangle", self.cells[tri][:, :3])]
        return [(t, c) for t, c in blocks if len(c)]

    def node_indices(self) -> NDArray[np.int64]:
        """Sorted unique node indices used by the part."""
        return np.unique(self.cells)


@dataclass(frozen=True, kw_only=True, slots=True)
class FoldInfo:
    """How the folded (pleated) shape was built; every length in metres, angles in radians.

    Parameters
    ----------
    folded_radius_m : float
        Outer radius of the folded canopy bundle (gore-centreline creases of disk and
        band) [m].
    seam_cone_angle_rad : float
        Half-angle of the inner cone on which the disk's gore-seam creases lie [rad].
    centre_cone_angle_rad : float
        Half-angle of the outer cone on which the disk's gore-centreline creases lie [rad].
    seam_radius_m : float
        Radius of the gore-seam creases of disk edge and band in the folded shape (they
        gather inside the bundle), which is also the radius of the skirt attachment
        points [m].
    disk_outer_radius_m, band_outer_radius_m : float
        Radii of the disk's (at its edge) and the band's gore-centreline creases; the larger
        is ``folded_radius_m`` [m].
    apex_z_m : float
        Height of the (virtual) disk apex in the folded shape [m].
    skirt_z_m : float
        Height of the folded skirt (band bottom) above the confluence point [m];
        ``sqrt(line_length^2 - seam_radius^2)``.
    contact_thickness_m : float
        Contact thickness the fold keeps clear between layers [m].
    min_clearance_m : float
        Measured smallest distance from a canopy node to a canopy shell that does not
        contain it, folded shape [m] (>= ``contact_thickness_m``; capped at the search
        distance, see :func:`parafsi.meshing.quality.clearance_search_distance`).
    """

    folded_radius_m: float
    seam_cone_angle_rad: float
    centre_cone_angle_rad: float
    seam_radius_m: float
    disk_outer_radius_m: float
    band_outer_radius_m: float
    apex_z_m: float
    skirt_z_m: float
    contact_thickness_m: float
    min_clearance_m: float


def _frozen_sets(sets: Mapping[str, ArrayLike]) -> Mapping[str, NDArray[np.int64]]:
    return MappingProxyType({k: _frozen_array(v, np.int64, name=f"node set {k!r}", ndim=1)
                             for k, v in sets.items()})


@dataclass(frozen=True, kw_only=True, slots=True)
class StructureMesh:
    """Canopy, tapes, lines and payload in one node numbering, in two shapes.

    Parameters
    ----------
    points_m : array_like, shape (n_nodes, 3)
        Folded initial coordinates in the deck frame [m].
    reference_points_m : array_like, shape (n_nodes, 3)
        Constructed, stress-free coordinates of the same nodes [m]: flat disk, open gap,
        cylindrical band, taut tapes and lines in their constructed positions. Equal to
        ``points_m`` for the payload. The deck writer writes the reference geometry for node
        set ``"canopy"`` (LS-DYNA *AIRBAG_REFERENCE_GEOMETRY); every element edge of the
        canopy, the tapes and the lines has the same length in both shapes.
    parts : tuple of MeshPart
        ``"disk"`` and ``"band"`` (quad, triangles as degenerate quads), ``"tapes"`` (the
        radial seam tapes, skirt to vent), ``"lines"`` and ``"ring_tapes"`` (vent band,
        disk-edge band, band top and skirt band; all line), ``"payload"`` (quad;
        finite-mass cases only), in that order.
    node_sets : mapping of str to int array
        Node indices by name: ``"confluence"`` (1 node, the origin), ``"skirt_attachments"``
        (n_lines nodes, line order), ``"canopy"``, ``"disk"``, ``"band"``,
        ``"vent_edge"``, ``"disk_edge"``, ``"band_top"``, ``"skirt"``, ``"tapes"``,
        ``"ring_tapes"``, ``"lines"``, and for a payload ``"payload"`` and
        ``"payload_top_centre"`` (1 node, centre of the payload's top face, the riser
        attachment).
    line_paths : array_like of int, shape (n_lines, elements_per_line + 1)
        Node indices along each suspension line from its skirt attachment point to the
        confluence node.
    tape_paths : array_like of int, shape (n_gores, tape_elements + 1)
        Node indices along each radial tape's free span across the gap, from the disk-edge
        seam node to the band-top seam node.
    radial_tape_paths : array_like of int, shape (n_gores, k)
        Node indices along each gore seam's whole radial tape, skirt to vent (band seam
        nodes, the gap span, the disk seam nodes); part ``"tapes"`` joins consecutive ones.
    fold : FoldInfo
        Parameters of the folded shape.
    """

    points_m: NDArray[np.float64]
    reference_points_m: NDArray[np.float64]
    parts: tuple[MeshPart, ...]
    node_sets: Mapping[str, NDArray[np.int64]] = field(default_factory=dict)
    line_paths: NDArray[np.int64]
    tape_paths: NDArray[np.int64]
    fold: FoldInfo
    radial_tape_paths: NDArray[np.int64] = field(
        default_factory=lambda: np.empty((0, 2), np.int64))

    def __post_init__(self) -> None:
        pts = _frozen_array(self.points_m, np.float64, name="StructureMesh points_m",
                            ndim=2, width=3)
        ref = _frozen_array(self.reference_points_m, np.float64,
                            name="StructureMesh reference_points_m", ndim=2, width=3)
        if ref.shape != pts.shape:
            raise ParameterError(
                f"StructureMesh: reference_points_m has shape {ref.shape}, points_m "
                f"{pts.shape}; both must list the same nodes.")
        object.__setattr__(self, "points_m", pts)
        object.__setattr__(self, "reference_points_m", ref)
        object.__setattr__(self, "parts", tuple(self.parts))
        names = [p.name for p in self.parts]
        if len(set(names)) != len(names):
            raise ParameterError(f"StructureMesh: part names must be unique. Got {names}.")
        n = pts.shape[0]
        for p in self.parts:
            if p.n_cells and (p.cells.min() < 0 or p.cells.max() >= n):
                raise ParameterError(
                    f"StructureMesh: part {p.name!r} refers to nodes outside 0..{n - 1}.")
        object.__setattr__(self, "node_sets", _frozen_sets(self.node_sets))
        object.__setattr__(self, "line_paths", _frozen_array(
            self.line_paths, np.int64, name="StructureMesh line_paths", ndim=2))
        object.__setattr__(self, "tape_paths", _frozen_array(
            self.tape_paths, np.int64, name="StructureMesh tape_paths", ndim=2))
        object.__setattr__(self, "radial_tape_paths", _frozen_array(
            self.radial_tape_paths, np.int64, name="StructureMesh radial_tape_paths", ndim=2))

    @property
    def n_nodes(self) -> int:
        """Number of nodes [-]."""
        return int(self.points_m.shape[0])

    @property
    def part_names(self) -> tuple[str, ...]:
        """Part names in order."""
        return tuple(p.name for p in self.parts)

    def part(self, name: str) -> MeshPart:
        """The part called ``name`` (ParameterError listing the parts if absent)."""
        for p in self.parts:
            if p.name == name:
                return p
        raise ParameterError(f"StructureMesh has no part {name!r}. Parts: "
                             f"{', '.join(self.part_names)}.")

    def has_part(self, name: str) -> bool:
        """Whether a part called ``name`` exists."""
        return name in self.part_names

    def node_set(self, name: str) -> NDArray[np.int64]:
        """The node set called ``name`` (ParameterError listing the sets if absent)."""
        try:
            return self.node_sets[name]
        except KeyError:
            raise ParameterError(f"StructureMesh has no node set {name!r}. Node sets: "
                                 f"{', '.join(self.node_sets)}.") from None

    @property
    def confluence_node(self) -> int:
        """Index of the confluence node (at the origin)."""
        return int(self.node_sets["confluence"][0])

    def coordinates(self, state: str = "folded") -> NDArray[np.float64]:
        """``points_m`` for ``state="folded"``, ``reference_points_m`` for ``"reference"``."""
        if state == "folded":
            return self.points_m
        if state == "reference":
            return self.reference_points_m
        raise ParameterError(f"StructureMesh: 'state' must be one of: folded, reference. "
                             f"Got {state!r} instead.")


def _check_axis(name: str, values: ArrayLike) -> NDArray[np.float64]:
    v = _frozen_array(values, np.float64, name=f"AirBoxMesh {name}", ndim=1)
    if v.size < 2 or not np.all(np.isfinite(v)) or not np.all(np.diff(v) > 0):
        raise ParameterError(f"AirBoxMesh: {name!r} must be >= 2 finite, strictly increasing "
                             f"coordinates [m]. Got {v.size} values.")
    return v


@dataclass(frozen=True, kw_only=True, slots=True)
class AirBoxMesh:
    """Structured hexahedral ALE air box.

    Node ``(i, j, k)`` sits at ``(x_m[i], y_m[j], z_m[k])`` and has index
    ``i + nx1 * (j + ny1 * k)`` with ``nx1 = len(x_m)``, ``ny1 = len(y_m)`` (x fastest);
    cell ``(i, j, k)`` has index ``i + nx * (j + ny * k)`` with ``nx = nx1 - 1`` etc.

    Parameters
    ----------
    x_m, y_m, z_m : array_like, shape (n + 1,)
        Strictly increasing grid-line coordinates along each axis [m].
    core_lo_m, core_hi_m : array_like, shape (3,)
        Corners of the uniform fine core (grid lines) [m].

    Examples
    --------
    >>> box = AirBoxMesh(x_m=[0, 1, 2], y_m=[0, 1], z_m=[0, 1], core_lo_m=(0, 0, 0),
    ...                  core_hi_m=(2, 1, 1))
    >>> box.shape, box.n_nodes
    ((2, 1, 1), 12)
    >>> box.cells()[0].tolist()
    [0, 1, 4, 3, 6, 7, 10, 9]
    """

    x_m: NDArray[np.float64]
    y_m: NDArray[np.float64]
    z_m: NDArray[np.float64]
    core_lo_m: tuple[float, float, float]
    core_hi_m: tuple[float, float, float]

    def __post_init__(self) -> None:
        for name in ("x_m", "y_m", "z_m"):
            object.__setattr__(self, name, _check_axis(name, getattr(self, name)))
        lo = tuple(float(v) for v in self.core_lo_m)
        hi = tuple(float(v) for v in self.core_hi_m)
        if len(lo) != 3 or len(hi) != 3 or not all(a < b for a, b in zip(lo, hi, strict=True)):
            raise ParameterError(f"AirBoxMesh: core_lo_m {lo} must lie below core_hi_m {hi} "
                                 "on each axis [m].")
        object.__setattr__(self, "core_lo_m", lo)
        object.__setattr__(self, "core_hi_m", hi)

    # --- sizes ------------------------------------------------------------------------------
    @property
    def axes_m(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(x_m, y_m, z_m)``."""
        return (self.x_m, self.y_m, self.z_m)

    @property
    def shape(self) -> tuple[int, int, int]:
        """Cells along x, y, z."""
        return (self.x_m.size - 1, self.y_m.size - 1, self.z_m.size - 1)

    @property
    def n_cells(self) -> int:
        """Number of hexahedra [-]."""
        return math.prod(self.shape)

    @property
    def n_nodes(self) -> int:
        """Number of nodes [-]."""
        return self.x_m.size * self.y_m.size * self.z_m.size

    @property
    def bounds_m(self) -> tuple[tuple[float, float], ...]:
        """``((xmin, xmax), (ymin, ymax), (zmin, zmax))`` [m]."""
        return tuple((float(a[0]), float(a[-1])) for a in self.axes_m)

    @property
    def volume_m3(self) -> float:
        """Box volume [m3]."""
        return math.prod(hi - lo for lo, hi in self.bounds_m)

    # --- nodes and cells (vectorised) -----------------------------------------------------------
    def node_index(self, i: ArrayLike, j: ArrayLike, k: ArrayLike) -> NDArray[np.int64]:
        """Node index of grid point(s) ``(i, j, k)`` (broadcasting)."""
        nx1, ny1 = self.x_m.size, self.y_m.size
        return (np.asarray(i, np.int64)
                + nx1 * (np.asarray(j, np.int64) + ny1 * np.asarray(k, np.int64)))

    def points_m(self, k_range: tuple[int, int] | None = None) -> NDArray[np.float64]:
        """Node coordinates, shape (n_nodes, 3) [m], in node-index order.

        ``k_range=(k0, k1)`` returns only the node layers ``k0 <= k < k1`` (for streaming).
        """
        k0, k1 = (0, self.z_m.size) if k_range is None else k_range
        nx1, ny1, nk = self.x_m.size, self.y_m.size, k1 - k0
        out = np.empty((nk, ny1, nx1, 3), dtype=np.float64)
        out[..., 0] = self.x_m[None, None, :]
        out[..., 1] = self.y_m[None, :, None]
        out[..., 2] = self.z_m[k0:k1, None, None]
        return out.reshape(-1, 3)

    def cells(self, k_range: tuple[int, int] | None = None) -> NDArray[np.int64]:
        """Hexahedra, shape (n_cells, 8), 0-based node indices, in cell-index order.

        ``k_range=(k0, k1)`` returns only the cell layers ``k0 <= k < k1``.
        """
        nx, ny, nz = self.shape
        k0, k1 = (0, nz) if k_range is None else k_range
        nx1, ny1 = nx + 1, ny + 1
        i = np.arange(nx, dtype=np.int64)
        j = np.arange(ny, dtype=np.int64)
        k = np.arange(k0, k1, dtype=np.int64)
        base = (i[None, None, :] + nx1 * (j[None, :, None] + ny1 * k[:, None, None])).ravel()
        layer = nx1 * ny1
        offsets = np.array([0, 1, 1 + nx1, nx1, layer, layer + 1, layer + 1 + nx1,
                            layer + nx1], dtype=np.int64)
        return base[:, None] + offsets[None, :]

    def iter_cells(self, max_cells: int = 262144) -> Iterator[tuple[int, NDArray[np.int64]]]:
        """Yield ``(first cell index, cells)`` chunks of whole k-layers, about ``max_cells``
        cells each, so a writer can stream the connectivity."""
        nx, ny, nz = self.shape
        per = max(1, max_cells // max(1, nx * ny))
        for k0 in range(0, nz, per):
            k1 = min(nz, k0 + per)
            yield k0 * nx * ny, self.cells((k0, k1))

    def iter_points_m(self, max_nodes: int = 262144
                      ) -> Iterator[tuple[int, NDArray[np.float64]]]:
        """Yield ``(first node index, points)`` chunks of whole node layers [m]."""
        nx1, ny1, nz1 = self.x_m.size, self.y_m.size, self.z_m.size
        per = max(1, max_nodes // (nx1 * ny1))
        for k0 in range(0, nz1, per):
            k1 = min(nz1, k0 + per)
            yield k0 * nx1 * ny1, self.points_m((k0, k1))

    # --- boundary faces ----------------------------------------------------------------------
    def face_names(self) -> tuple[str, ...]:
        """Names accepted by :meth:`face_segments` and :meth:`face_nodes`."""
        return (*AIR_BOX_FACES, "sides")

    def face_segments(self, name: str) -> NDArray[np.int64]:
        """Boundary quads of face ``name``, shape (n, 4), normals pointing out of the box.

        ``name`` is one of :data:`AIR_BOX_FACES` or ``"sides"`` (the four side faces).
        """
        if name == "sides":
            return np.concatenate([self.face_segments(n) for n in
                                   ("side_xmin", "side_xmax", "side_ymin", "side_ymax")])
        axis, side = self._face(name)
        n1 = [a.size for a in self.axes_m]
        u_ax, v_ax = [(1, 2), (2, 0), (0, 1)][axis]    # (u, v, axis) is right-handed
        u = np.arange(n1[u_ax] - 1, dtype=np.int64)
        v = np.arange(n1[v_ax] - 1, dtype=np.int64)
        uu, vv = np.meshgrid(u, v, indexing="ij")
        uu, vv = uu.ravel(), vv.ravel()
        w = np.full_like(uu, 0 if side == 0 else n1[axis] - 1)

        def idx(du: int, dv: int) -> NDArray[np.int64]:
            ijk = [None, None, None]
            ijk[u_ax], ijk[v_ax], ijk[axis] = uu + du, vv + dv, w
            return self.node_index(*ijk)

        # (u, v) counter-clockwise seen from +axis has normal +axis: outward on the high side
        quad = np.stack([idx(0, 0), idx(1, 0), idx(1, 1), idx(0, 1)], axis=1)
        return quad if side == 1 else quad[:, ::-1].copy()

    def face_nodes(self, name: str) -> NDArray[np.int64]:
        """Sorted unique node indices on face ``name``."""
        return np.unique(self.face_segments(name))

    def _face(self, name: str) -> tuple[int, int]:
        try:
            return AIR_BOX_FACES[name]
        except KeyError:
            raise ParameterError(f"AirBoxMesh: unknown face {name!r}. Choose one of: "
                                 f"{', '.join(self.face_names())}.") from None

    # --- statistics ----------------------------------------------------------------------------
    def cell_size_stats(self) -> dict[str, float]:
        """Cell sizes per axis, largest neighbour growth ratio, largest aspect ratio.

        Keys: ``{x,y,z}_min_m``, ``{x,y,z}_max_m``, ``{x,y,z}_max_growth`` (largest ratio of
        neighbouring cell sizes, >= 1), ``max_aspect_ratio`` (largest over cells of longest
        / shortest edge), ``core_cell_size_m`` (largest cell size inside the core).
        """
        out: dict[str, float] = {}
        mins, maxs = [], []
        core = []
        for name, a, lo, hi in zip("xyz", self.axes_m, self.core_lo_m, self.core_hi_m,
                                   strict=True):
            d = np.diff(a)
            mins.append(d.min())
            maxs.append(d.max())
            out[f"{name}_min_m"] = float(d.min())
            out[f"{name}_max_m"] = float(d.max())
            ratio = d[1:] / d[:-1] if d.size > 1 else np.ones(1)
            out[f"{name}_max_growth"] = float(np.max(np.maximum(ratio, 1.0 / ratio)))
            mid = 0.5 * (a[1:] + a[:-1])
            inside = d[(mid > lo) & (mid < hi)]
            core.append(inside.max() if inside.size else np.nan)
        # every combination (dx_i, dy_j, dz_k) is a cell, so the worst aspect ratio pairs the
        # largest size on one axis with the smallest on another
        out["max_aspect_ratio"] = float(max(1.0, *(maxs[a] / mins[b] for a in range(3)
                                                   for b in range(3) if a != b)))
        out["core_cell_size_m"] = float(np.nanmax(core))
        return out
