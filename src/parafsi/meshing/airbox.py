"""ALE air box: a structured hexahedral grid with a uniform core and geometric grading.

Layout along each axis: a uniform core of cells of size ``h`` (the core length is rounded up
to whole cells, symmetrically), then on each side a graded run of cells ``h r'^k`` (k = 1,
2, ...) capped at ``h_max``, with the smallest cell count that reaches the box face and the
ratio ``1 <= r' <= r`` chosen so that it ends exactly on the face (``r`` the configured
growth ratio). When even one cell of size ``h`` overshoots the face the side continues the
core's size and the face moves out by less than one cell, so margins are never smaller than
configured.

Extents (multiples of D0) are measured from the structure's bounding box over both shapes
(reference and folded, payload included when present): ``upstream_d0`` below its lowest
point, ``downstream_d0`` above its highest, ``lateral_d0`` beyond it on the four sides. The
core covers the canopy (both shapes): ``core_radius_d0`` half-width around the axis,
``core_upstream_d0`` below and ``core_downstream_d0`` above the canopy.

Refined fold zone (``fold_cell_size_m`` > 0): the folded canopy's pleats are vertical
sheets that converge on the axis (:mod:`parafsi.meshing.folding`), so their spacing shrinks
with the distance from it; a uniform zone of ``fold_cell_size_m`` cells within
``fold_zone_half_width_m`` of the axis in x and y, with geometric transitions back to the
core size (:func:`refine_axis`), keeps the fabric layers per ALE cell at or below
:data:`parafsi.meshing.layers.LAYER_WARNING_LIMIT` (measured by
:func:`parafsi.meshing.layers.layers_per_cell`). z is not refined: no layers stack along
the axis.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .._exceptions import ParameterError
from .model import AirBoxMesh, StructureMesh

__all__ = ["build_air_box", "graded_axis", "graded_sizes", "refine_axis", "structure_bounds"]

#: Relative slack when rounding lengths to whole cells (floating-point noise only) [-].
_ROUND_EPS = 1e-9


def graded_sizes(length_m: float, *, first_m: float, ratio: float, max_m: float
                 ) -> NDArray[np.float64]:
    """Cell sizes of one graded side, from the core outward, summing to at least ``length_m``.

    Sizes are ``min(first_m * q**k, max_m)`` for k = 1..N with the smallest N that reaches
    ``length_m`` at ``q = ratio``; ``q`` in [1, ratio] is then lowered (bisection) so that
    the sum equals ``length_m`` exactly. If ``N * first_m`` already exceeds ``length_m``,
    the sizes are all ``first_m`` (sum exceeds ``length_m`` by less than one cell).

    Parameters
    ----------
    length_m : float
        Length the side must cover, from the core edge to the box face [m]. Zero or negative
        gives no cells.
    first_m : float
        Core cell size ``h``; the first graded cell is ``first_m * q`` [m].
    ratio : float
        Largest allowed growth ratio ``r`` between neighbouring cells [-].
    max_m : float
        Cap on any graded cell size ``h_max`` [m].

    Returns
    -------
    numpy.ndarray
        Cell sizes, shape ``(N,)``, ordered from the core outward [m].
    """
    if length_m <= 0:
        return np.empty(0)

    def sizes(q: float, n: int) -> NDArray[np.float64]:
        k = np.arange(1, n + 1, dtype=np.float64)
        return np.minimum(first_m * q**k, max_m) if q > 1 else np.full(n, first_m)

    # smallest N at the full ratio: geometric part until the cap, then uniform
    n_geo = (0 if ratio <= 1 or first_m >= max_m
             else math.ceil(math.log(max_m / first_m) / math.log(ratio) - _ROUND_EPS))
    geo = sizes(ratio, max(n_geo, 0))
    csum = np.cumsum(geo)
    if csum.size and csum[-1] >= length_m * (1 - _ROUND_EPS):
        n = int(np.searchsorted(csum, length_m * (1 - _ROUND_EPS)) + 1)
    else:
        rest = length_m - (csum[-1] if csum.size else 0.0)
        n = geo.size + math.ceil(rest / max(max_m, first_m) - _ROUND_EPS)
    if n * first_m >= length_m * (1 - _ROUND_EPS):
        return np.full(n, first_m)
    lo, hi = 1.0, ratio
    for _ in range(100):                      # bisection on the monotone sum, to rounding
        mid = 0.5 * (lo + hi)
        if sizes(mid, n).sum() < length_m:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    out = sizes(hi, n)
    out[-1] += length_m - out.sum()             # remove the last rounding residue
    return out


def graded_axis(*, core_lo_m: float, core_hi_m: float, lo_m: float, hi_m: float,
                cell_m: float, ratio: float, max_cell_m: float
                ) -> tuple[NDArray[np.float64], float, float]:
    """Grid-line coordinates of one axis; returns ``(coords, core_lo, core_hi)`` [m].

    The core ``[core_lo_m, core_hi_m]`` is widened symmetrically to whole cells of
    ``cell_m``; the graded sides run to ``lo_m`` and ``hi_m`` (see :func:`graded_sizes`).

    Parameters
    ----------
    core_lo_m : float
        Lower end of the region the uniform core must cover [m].
    core_hi_m : float
        Upper end of the region the uniform core must cover [m].
    lo_m : float
        Lower box face; the low graded side ends here [m].
    hi_m : float
        Upper box face; the high graded side ends here (or less than one cell beyond) [m].
    cell_m : float
        Uniform core cell size ``h`` [m].
    ratio : float
        Largest growth ratio ``r`` of the graded sides [-].
    max_cell_m : float
        Cap on the graded cell size ``h_max`` [m].

    Returns
    -------
    coords : numpy.ndarray
        Increasing grid-line coordinates, shape ``(n_cells + 1,)`` [m].
    core_lo, core_hi : float
        Ends of the widened uniform core [m].

    Raises
    ------
    ParameterError
        When the widened core does not fit inside ``[lo_m, hi_m]``.
    """
    n_core = max(1, math.ceil((core_hi_m - core_lo_m) / cell_m - _ROUND_EPS))
    centre = 0.5 * (core_lo_m + core_hi_m)
    c_lo, c_hi = centre - 0.5 * n_core * cell_m, centre + 0.5 * n_core * cell_m
    if c_lo < lo_m or c_hi > hi_m:
        raise ParameterError(
            f"AirBoxSection: the uniform core [{c_lo:.4g}, {c_hi:.4g}] m must lie inside the "
            f"box [{lo_m:.4g}, {hi_m:.4g}] m; enlarge the box extents or shrink the core.")
    core = c_lo + cell_m * np.arange(n_core + 1)
    core[-1] = c_hi
    low = graded_sizes(c_lo - lo_m, first_m=cell_m, ratio=ratio, max_m=max_cell_m)
    high = graded_sizes(hi_m - c_hi, first_m=cell_m, ratio=ratio, max_m=max_cell_m)
    coords = np.concatenate([c_lo - np.cumsum(low)[::-1], core, c_hi + np.cumsum(high)])
    return coords, c_lo, c_hi


def refine_axis(coords_m: NDArray[np.float64], *, lo_m: float, hi_m: float, cell_m: float,
                ratio: float) -> NDArray[np.float64]:
    """Grid lines of one axis with a uniform fine zone covering ``[lo_m, hi_m]``.

    The fine zone has whole cells of (at most) ``cell_m`` centred on the requested range;
    on each side a geometric transition (ratio at most ``ratio``, see
    :func:`graded_sizes`) grows the cells back to the surrounding uniform size and ends on
    one of the original grid lines, beyond which ``coords_m`` is kept unchanged (so the
    coarse grid's node planes stay where they were).

    Parameters
    ----------
    coords_m : numpy.ndarray
        Original increasing grid lines, shape ``(n + 1,)``; uniform around the zone [m].
    lo_m, hi_m : float
        Range the fine cells must cover [m].
    cell_m : float
        Largest fine cell size [m].
    ratio : float
        Largest growth ratio of the transitions [-].

    Raises
    ------
    ParameterError
        When the zone and its transitions do not fit inside the uniform part of
        ``coords_m``.
    """
    a = np.asarray(coords_m, dtype=np.float64)
    d = np.diff(a)
    centre = 0.5 * (lo_m + hi_m)
    n_f = max(1, math.ceil((hi_m - lo_m) / cell_m - _ROUND_EPS))
    f_lo, f_hi = centre - 0.5 * n_f * cell_m, centre + 0.5 * n_f * cell_m
    k = int(np.searchsorted(a, centre) - 1)
    h = float(d[min(max(k, 0), d.size - 1)])
    # natural length of a transition from cell_m up to h at the full ratio
    n_geo = (0 if ratio <= 1 or cell_m >= h
             else math.ceil(math.log(h / cell_m) / math.log(ratio) - _ROUND_EPS))
    natural = float(np.minimum(cell_m * ratio ** np.arange(1, n_geo + 1), h).sum())
    i_lo = int(np.searchsorted(a, f_lo - natural * (1 - _ROUND_EPS), side="right") - 1)
    i_hi = int(np.searchsorted(a, f_hi + natural * (1 - _ROUND_EPS), side="left"))
    uniform = np.abs(d / h - 1.0) < 1e-6
    if i_lo < 0 or i_hi >= a.size or not uniform[i_lo:i_hi].all():
        raise ParameterError(
            f"AirBoxSection: the refined fold zone [{f_lo:.4g}, {f_hi:.4g}] m with its "
            f"{natural:.3g} m transitions (fold_cell_size_m {cell_m:g} m growing at "
            f"{ratio:g} to {h:g} m) must lie inside the uniform core; enlarge the core "
            "(core_radius_d0), shrink the zone (fold_zone_half_width_m) or coarsen it "
            "(fold_cell_size_m; 0 switches it off).")
    low = graded_sizes(f_lo - a[i_lo], first_m=cell_m, ratio=ratio, max_m=h)
    high = graded_sizes(a[i_hi] - f_hi, first_m=cell_m, ratio=ratio, max_m=h)
    fine = f_lo + cell_m * np.arange(n_f + 1)
    fine[-1] = f_hi
    mid = np.concatenate([f_lo - np.cumsum(low)[::-1][1:], fine, f_hi + np.cumsum(high)[:-1]])
    return np.concatenate([a[:i_lo + 1], mid, a[i_hi:]])


def structure_bounds(structure: StructureMesh, *, nodes: NDArray[np.int64] | None = None
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Bounding box ``(lo (3,), hi (3,))`` of the structure over both shapes [m].

    Parameters
    ----------
    structure : StructureMesh
        The structure; its folded (``points_m``) and reference coordinates both count.
    nodes : numpy.ndarray of int, optional
        Node indices, shape ``(k,)``, to restrict the box to (e.g. a node set); default: all
        nodes.
    """
    idx = slice(None) if nodes is None else nodes
    both = np.concatenate([structure.points_m[idx], structure.reference_points_m[idx]])
    return both.min(axis=0), both.max(axis=0)


def build_air_box(cfg, structure: StructureMesh | None = None) -> AirBoxMesh:
    """The ALE air box of a case around its structure mesh.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case; ``[air_box]`` and D0 are used.
    structure : StructureMesh, optional
        The structure to enclose; built from ``cfg`` when omitted.

    Returns
    -------
    AirBoxMesh

    Raises
    ------
    ParameterError
        When the core does not cover the constructed canopy or does not fit in the box.

    Examples
    --------
    >>> from parafsi.config import CaseConfig
    >>> box = build_air_box(CaseConfig())
    >>> box.n_cells > 0
    True
    """
    if structure is None:
        from .structure import build_structure_mesh

        structure = build_structure_mesh(cfg)
    a = cfg.air_box
    d0 = cfg.geometry.nominal_diameter_m
    lo, hi = structure_bounds(structure)
    c_lo, c_hi = structure_bounds(structure, nodes=structure.node_set("canopy"))
    core_half = a.core_radius_d0 * d0
    canopy_radius = float(max(np.abs(c_lo[:2]).max(), np.abs(c_hi[:2]).max()))
    if core_half < canopy_radius:
        raise ParameterError(
            f"AirBoxSection: 'core_radius_d0' ({a.core_radius_d0} D0 = {core_half:.4g} m) "
            f"must cover the constructed canopy radius {canopy_radius:.4g} m "
            f"({canopy_radius / d0:.4g} D0).")
    axes, core_lo, core_hi = [], [], []
    spans = [
        (-core_half, core_half, lo[0] - a.lateral_d0 * d0, hi[0] + a.lateral_d0 * d0),
        (-core_half, core_half, lo[1] - a.lateral_d0 * d0, hi[1] + a.lateral_d0 * d0),
        (c_lo[2] - a.core_upstream_d0 * d0, c_hi[2] + a.core_downstream_d0 * d0,
         lo[2] - a.upstream_d0 * d0, hi[2] + a.downstream_d0 * d0),
    ]
    for k_lo, k_hi, b_lo, b_hi in spans:
        coords, k0, k1 = graded_axis(core_lo_m=k_lo, core_hi_m=k_hi, lo_m=b_lo, hi_m=b_hi,
                                     cell_m=a.core_cell_size_m, ratio=a.growth_ratio,
                                     max_cell_m=max(a.max_cell_size_m, a.core_cell_size_m))
        axes.append(coords)
        core_lo.append(k0)
        core_hi.append(k1)
    if a.fold_cell_size_m > 0:
        # the folded pleats are vertical sheets converging on the axis: refine x and y there
        half = a.fold_zone_half_width_m
        axes[0], axes[1] = (refine_axis(ax, lo_m=-half, hi_m=half, cell_m=a.fold_cell_size_m,
                                        ratio=a.growth_ratio) for ax in axes[:2])
    return AirBoxMesh(x_m=axes[0], y_m=axes[1], z_m=axes[2], core_lo_m=tuple(core_lo),
                      core_hi_m=tuple(core_hi))
