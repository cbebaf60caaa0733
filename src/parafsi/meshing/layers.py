"""How many fabric layers share one ALE cell in the folded state (pure numpy).

Penalty coupling (*CONSTRAINED_LAGRANGE_IN_SOLID) sees, in each ALE cell, one fluid state:
when several fabric layers pass through one cell, the air between them is not resolved,
the layers cannot carry different pressures, and the coupling leaks (the folds open
wrongly or air crosses the cloth). A cell that holds one crease of a pleat holds two layers
(the two sides of the V) and is the least a folded canopy allows; more than
:data:`LAYER_WARNING_LIMIT` layers per cell is reported as a warning
(docs/meshing.md, "Layers per ALE cell").

A layer is one half-gore panel of the disk or of the band: the fold moves each panel as one
flat rigid body (:mod:`parafsi.meshing.folding`), so two shells of one panel never lie
above each other. Each canopy shell is sampled on a triangular lattice whose spacing is at
most a third of the smallest cell size it can meet; every (ALE cell, panel) pair hit counts
once.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .model import AirBoxMesh, StructureMesh

__all__ = ["LAYER_WARNING_LIMIT", "layers_per_cell", "panel_of_cells"]

#: More fabric layers than this in one ALE cell is warned about [-] (2 = one pleat crease).
LAYER_WARNING_LIMIT = 2
#: Sample spacing as a fraction of the smallest ALE cell size [-].
_SAMPLES_PER_CELL = 3


def panel_of_cells(structure: StructureMesh, part: str, n_gores: int) -> NDArray[np.int64]:
    """Half-gore panel (n_cells,) of each shell of ``part``, from its reference centroid's
    azimuth: panel ``p`` spans ``[p, p + 1] pi / n_gores``.

    Parameters
    ----------
    structure : StructureMesh
        The structure; reference coordinates are used.
    part : str
        ``"disk"`` or ``"band"``.
    n_gores : int
        Number of gores.
    """
    cells = structure.part(part).cells
    pts = structure.reference_points_m
    tri = cells[:, 2] == cells[:, 3]
    c = pts[cells].sum(axis=1)
    c[tri] -= pts[cells[tri, 3]]
    c /= np.where(tri, 3.0, 4.0)[:, None]
    phi = np.mod(np.arctan2(c[:, 1], c[:, 0]), 2 * math.pi)
    return np.minimum((phi / (math.pi / n_gores)).astype(np.int64), 2 * n_gores - 1)


def _lattice(k: int) -> NDArray[np.float64]:
    """Barycentric points (m, 3) of a triangle lattice with k divisions per edge."""
    i, j = np.meshgrid(np.arange(k + 1), np.arange(k + 1), indexing="ij")
    keep = i + j <= k
    a, b = i[keep] / k, j[keep] / k
    return np.stack([1 - a - b, a, b], axis=1)


def layers_per_cell(structure: StructureMesh, box: AirBoxMesh, n_gores: int, *,
                    state: str = "folded") -> dict:
    """Fabric layers per ALE cell of ``box``.

    Parameters
    ----------
    structure : StructureMesh
        The structure (disk and band are sampled).
    box : AirBoxMesh
        The ALE grid.
    n_gores : int
        Number of gores (2 n_gores panels per canopy part).
    state : {"folded", "reference"}, default: "folded"
        Which shape.

    Returns
    -------
    dict
        ``max`` (most layers in one cell), ``distribution`` (``{layers: cells}`` over the
        cells holding fabric, as string keys for JSON), ``cells_with_fabric``,
        ``cells_above_limit``, ``limit`` (:data:`LAYER_WARNING_LIMIT`),
        ``sample_spacing_m``, ``smallest_cell_m``.
    """
    pts = structure.coordinates(state)
    h_min = float(min(np.diff(a).min() for a in box.axes_m))
    spacing = h_min / _SAMPLES_PER_CELL
    keys = []
    for offset, part in enumerate(("disk", "band")):
        cells = structure.part(part).cells
        panel = panel_of_cells(structure, part, n_gores) + offset * 2 * n_gores
        for tri_idx in ((0, 1, 2), (0, 2, 3)):
            tri = cells[:, tri_idx]
            ok = tri[:, 1] != tri[:, 2]
            v = pts[tri[ok]]                                          # (n, 3, 3)
            edge = max(float(np.linalg.norm(v[:, 1] - v[:, 0], axis=1).max()),
                       float(np.linalg.norm(v[:, 2] - v[:, 0], axis=1).max()),
                       float(np.linalg.norm(v[:, 2] - v[:, 1], axis=1).max()))
            bary = _lattice(max(1, math.ceil(edge / spacing)))
            for start in range(0, v.shape[0], 2048):                  # bounded memory
                vs = v[start:start + 2048]
                p = np.einsum("mk,nkd->nmd", bary, vs).reshape(-1, 3)
                ijk = [np.clip(np.searchsorted(a, p[:, d], side="right") - 1, 0, a.size - 2)
                       for d, a in enumerate(box.axes_m)]
                cell = ijk[0] + box.shape[0] * (ijk[1] + box.shape[1] * ijk[2])
                lay = np.repeat(panel[ok][start:start + 2048], bary.shape[0])
                keys.append(np.unique(cell.astype(np.int64) * (4 * n_gores) + lay))
    pairs = np.unique(np.concatenate(keys))
    cell_ids, counts = np.unique(pairs // (4 * n_gores), return_counts=True)
    values, freq = np.unique(counts, return_counts=True)
    return {
        "max": int(counts.max()),
        "distribution": {str(int(v)): int(f) for v, f in zip(values, freq, strict=True)},
        "cells_with_fabric": int(cell_ids.size),
        "cells_above_limit": int(np.count_nonzero(counts > LAYER_WARNING_LIMIT)),
        "limit": LAYER_WARNING_LIMIT,
        "sample_spacing_m": spacing,
        "smallest_cell_m": h_min,
    }
