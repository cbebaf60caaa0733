"""Warp and fill directions of the canopy cloth, gore by gore (pure numpy).

A gore is cut from the bolt with its warp parallel to the gore centreline: on the flat disk
the warp of gore ``g`` is the fixed direction of its centreline, azimuth ``(2 g + 1) pi /
n_gores`` (not the local radial direction, which turns by up to half a gore angle across the
gore); on the band the warp runs along the canopy axis (the band gores are sewn with the
warp vertical). The fill is normal to the warp in the cloth plane, so the shear-soft
directions (45 degrees to the yarns) are where the sewn cloth has them.

LS-DYNA takes the material a-axis (warp) of *MAT_FABRIC with AOPT = 0 from the element edge
N1 -> N2, turned about the shell normal by the element's BETA angle (*ELEMENT_SHELL_BETA).
:func:`warp_angles_deg` gives that angle per element in the reference (constructed) shape.
Because the fold moves each half-gore panel rigidly (:mod:`parafsi.meshing.folding`), the
angle between an element's edges and its warp is the same in the folded shape.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .model import StructureMesh

__all__ = ["gore_of_cells", "warp_angles_deg", "warp_directions"]


def _centroids(points_m: NDArray[np.float64], cells: NDArray[np.int64]) -> NDArray[np.float64]:
    tri = cells[:, 2] == cells[:, 3]
    c = points_m[cells].sum(axis=1)
    c[tri] -= points_m[cells[tri, 3]]
    return c / np.where(tri, 3.0, 4.0)[:, None]


def gore_of_cells(structure: StructureMesh, part: str, n_gores: int) -> NDArray[np.int64]:
    """Gore index (n_cells,) of each shell of ``part`` from its reference centroid's azimuth;
    gore ``g`` spans azimuths ``[2 g, 2 g + 2] pi / n_gores``.

    Parameters
    ----------
    structure : StructureMesh
        The structure; its reference coordinates are used.
    part : str
        A canopy shell part, ``"disk"`` or ``"band"``.
    n_gores : int
        Number of gores of the canopy.
    """
    c = _centroids(structure.reference_points_m, structure.part(part).cells)
    phi = np.mod(np.arctan2(c[:, 1], c[:, 0]), 2 * math.pi)
    return np.minimum((phi / (2 * math.pi / n_gores)).astype(np.int64), n_gores - 1)


def warp_directions(structure: StructureMesh, part: str, n_gores: int) -> NDArray[np.float64]:
    """Unit warp direction (n_cells, 3) of each shell of ``part``, reference shape: the gore
    centreline direction on the disk, -Z (along the axis, toward the skirt) on the band.

    Parameters
    ----------
    structure : StructureMesh
        The structure; its reference coordinates are used.
    part : str
        ``"disk"`` or ``"band"``.
    n_gores : int
        Number of gores of the canopy.
    """
    n = structure.part(part).n_cells
    if part == "band":
        return np.broadcast_to([0.0, 0.0, -1.0], (n, 3)).copy()
    g = gore_of_cells(structure, part, n_gores)
    phi = (2 * g + 1) * (math.pi / n_gores)
    return np.stack([np.cos(phi), np.sin(phi), np.zeros(n)], axis=1)


def warp_angles_deg(structure: StructureMesh, part: str, n_gores: int, *,
                    state: str = "reference",
                    warp: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """BETA (n_cells,) [deg]: the angle, about the shell normal ``(N2 - N1) x (N4 - N1)``
    (right-handed), from the edge N1 -> N2 to the warp projected on the shell plane; in
    (-180, 180].

    Parameters
    ----------
    structure : StructureMesh
        The structure.
    part : str
        ``"disk"`` or ``"band"``.
    n_gores : int
        Number of gores of the canopy.
    state : {"reference", "folded"}, default: "reference"
        Which coordinates the edges and normals come from.
    warp : numpy.ndarray, optional
        Warp direction per cell, shape ``(n_cells, 3)``, in the same state; default: the
        reference warp of :func:`warp_directions` (only meaningful with
        ``state="reference"``).
    """
    pts = structure.coordinates(state)
    cells = structure.part(part).cells
    w = warp_directions(structure, part, n_gores) if warp is None else np.asarray(warp, float)
    p0, p1, p3 = pts[cells[:, 0]], pts[cells[:, 1]], pts[cells[:, 3]]
    p2 = pts[cells[:, 2]]
    e = p1 - p0
    normal = np.cross(e, np.where((cells[:, 2] == cells[:, 3])[:, None], p2, p3) - p0)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    w_in = w - (w * normal).sum(axis=1, keepdims=True) * normal
    sin = (np.cross(e, w_in) * normal).sum(axis=1)
    cos = (e * w_in).sum(axis=1)
    return np.degrees(np.arctan2(sin, cos))
