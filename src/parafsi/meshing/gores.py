"""Gore-by-gore canopy shell mesh in the constructed (reference) shape (pure numpy).

The disk is meshed on rings: ring ``j`` at radius ``r_j`` (uniform from the vent circle to
the disk edge, so the vent and edge nodes lie *on* the circles) carries ``m_j`` segments per
half-gore; the 2 n_gores radial crease lines (gore seams at even, gore centrelines at odd
crease indices) are mesh lines. Each half-gore is meshed with quads only: ``m`` grows from
one ring to the next in steps of two (an all-quad strip needs an even number of boundary
edges), each step of two by a 1-to-3 template (:func:`transition_cells`: the inner segment
splits into three outer ones through two interior nodes halfway between the rings), placed
mirror-symmetrically in the two halves of a gore. So the canopy has no degenerate quad
(which *CONTROL_SHELL ESORT would turn into a bending triangle) except the fan around the
centre node of a canopy without vent. The band is a structured grid of quads with the same
azimuthal nodes as the disk edge. Cells are ordered gore by gore.

Everything here works in a canopy-local frame (disk centre at the origin of the disk plane,
band top at z = 0); :mod:`parafsi.meshing.structure` places it in the deck frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._exceptions import ParameterError
from .geometry import DgbGeometry

__all__ = ["CanopyLayout", "build_reference_canopy", "even_growth", "half_gore_divisions",
           "strip_cells", "transition_cells"]

#: Local code of the i-th interior node of a transition strip (see transition_cells).
_INTERIOR = 1 << 30
#: Radial position of the transition's interior nodes between the rings (0 inner, 1 outer).
_INTERIOR_V = 0.5


def half_gore_divisions(radius_m: NDArray[np.float64] | float, *, n_gores: int,
                        element_size_m: float, max_arc_angle_rad: float) -> NDArray[np.int64]:
    """Segments per half-gore on a circle of radius ``radius_m`` [-].

    The arc of a half-gore (angle pi / n_gores) is split so that each segment is at most
    ``element_size_m`` long and spans at most ``max_arc_angle_rad``; at least one segment.

    Parameters
    ----------
    radius_m : float or numpy.ndarray
        Circle radius, scalar or any shape (e.g. the ring radii ``(n_rings,)``) [m].
    n_gores : int
        Number of gores; a half-gore spans ``pi / n_gores``.
    element_size_m : float
        Longest allowed segment (arc length) [m].
    max_arc_angle_rad : float
        Largest allowed azimuthal angle of one segment [rad].

    Returns
    -------
    numpy.ndarray of int
        Segments per half-gore, same shape as ``radius_m``.
    """
    alpha = math.pi / n_gores
    r = np.asarray(radius_m, dtype=np.float64)
    by_size = np.ceil(r * alpha / element_size_m - 1e-9)
    by_angle = math.ceil(alpha / max_arc_angle_rad - 1e-9)
    return np.maximum(np.maximum(by_size, by_angle), 1).astype(np.int64)


def strip_cells(m_low: int, m_high: int, *, mirrored: bool) -> tuple[list[tuple[int, ...]],
                                                                     list[tuple[int, ...]]]:
    """Cells of one half-gore strip between a ring of ``m_low`` and one of ``m_high`` segments.

    Returns ``(quads, triangles)`` in local indices: ``("b", k)`` nodes are encoded as ``k``
    and ``("t", k)`` as ``-(k + 1)``. Quads are ``(b_k, t_s, t_s+1, b_k+1)`` (inner edge
    first, meridional n0 -> n1, counter-clockwise seen from +Z); triangles ``(b_k, t_s,
    t_s+1)``. ``m_high - m_low`` triangles are spread evenly; ``mirrored`` places them as the
    mirror image (for the second half of a gore).

    Parameters
    ----------
    m_low : int
        Segments per half-gore on the inner ring (``b`` nodes ``0 .. m_low``), at least 1.
    m_high : int
        Segments per half-gore on the outer ring (``t`` nodes ``0 .. m_high``), at least
        ``m_low``.
    mirrored : bool
        Place the triangles as the mirror image, for the second half-gore of a gore.

    Raises
    ------
    ParameterError
        When ``m_low < 1`` or ``m_high < m_low``.
    """
    d = m_high - m_low
    if d < 0 or m_low < 1:
        raise ParameterError(f"strip_cells: need 1 <= m_low <= m_high, got {m_low}, {m_high}.")
    tri_at = {math.floor((i + 0.5) * m_high / d) for i in range(d)} if d else set()
    if mirrored:
        tri_at = {m_high - 1 - s for s in tri_at}
    quads, tris = [], []
    b = 0
    for s in range(m_high):
        if s in tri_at:
            tris.append((b, -(s + 1), -(s + 2)))
        else:
            quads.append((b, -(s + 1), -(s + 2), b + 1))
            b += 1
    return quads, tris


def even_growth(m: NDArray[np.int64], first: int = 0) -> NDArray[np.int64]:
    """Ring divisions from ``first`` on that grow by an even number per ring, at most
    tripling (what :func:`transition_cells` can mesh with quads): each ring gets at least
    the divisions it asks for, rounded up to the next even step.

    Parameters
    ----------
    m : numpy.ndarray of int
        Requested segments per half-gore per ring, non-decreasing.
    first : int, default: 0
        First ring that takes part (1 for a centre node at ring 0).

    Returns
    -------
    numpy.ndarray of int
        The adjusted divisions (a copy).
    """
    out = np.array(m, dtype=np.int64)
    for j in range(first + 1, out.size):
        d = max(int(out[j]), int(out[j - 1])) - int(out[j - 1])
        d = min(d + d % 2, 2 * int(out[j - 1]))
        out[j] = out[j - 1] + d
    return out


def transition_cells(m_low: int, m_high: int, *, mirrored: bool
                     ) -> tuple[list[tuple[int, ...]], list[tuple[int, float, float]]]:
    """All-quad cells of one half-gore strip between a ring of ``m_low`` and one of
    ``m_high = m_low + 2k`` segments.

    Each of ``k`` inner segments ``b .. b+1`` (spread evenly; mirrored for the second half
    of a gore) meets three outer segments ``s .. s+3`` through two interior nodes q1, q2:
    quads ``(b, t_s, t_s+1, q1)``, ``(q1, t_s+1, t_s+2, q2)``, ``(q2, t_s+2, t_s+3, b+1)``
    and ``(b, q1, q2, b+1)``; every other inner segment is a plain quad
    ``(b, t_s, t_s+1, b+1)``. All quads run inner edge -> outer edge first (meridional
    n1 -> n2) and counter-clockwise seen from +Z, like :func:`strip_cells`.

    Parameters
    ----------
    m_low : int
        Segments per half-gore on the inner ring, at least 1.
    m_high : int
        Segments per half-gore on the outer ring: ``m_low + 2k`` with ``0 <= k <= m_low``.
    mirrored : bool
        Place the templates as the mirror image, for the second half-gore of a gore.

    Returns
    -------
    quads : list of tuple of int
        Local codes: inner node ``k`` is ``k``, outer node ``k`` is ``-(k + 1)``, interior
        node ``i`` is ``_INTERIOR + i``.
    interior : list of tuple
        ``(i, u, v)`` of each interior node: its angle as a fraction ``u`` of the half-gore
        (0 .. 1) and ``v`` = 0.5 (halfway between the rings).

    Raises
    ------
    ParameterError
        When ``m_high - m_low`` is odd, negative or more than ``2 m_low``.
    """
    d = m_high - m_low
    if m_low < 1 or d < 0 or d % 2 or d > 2 * m_low:
        raise ParameterError(f"transition_cells: need m_high - m_low even, in 0 .. 2 m_low; "
                             f"got m_low = {m_low}, m_high = {m_high}.")
    k = d // 2
    at = {math.floor((i + 0.5) * m_low / k) for i in range(k)} if k else set()
    if mirrored:
        at = {m_low - 1 - b for b in at}
    quads: list[tuple[int, ...]] = []
    interior: list[tuple[int, float, float]] = []
    s = 0
    for b in range(m_low):
        if b in at:
            q1, q2 = _INTERIOR + len(interior), _INTERIOR + len(interior) + 1
            for so, bo in ((s + 1, b + 1 / 3), (s + 2, b + 2 / 3)):
                interior.append((len(interior), 0.5 * (so / m_high + bo / m_low), 0.5))
            t = [-(s + 1), -(s + 2), -(s + 3), -(s + 4)]
            quads += [(b, t[0], t[1], q1), (q1, t[1], t[2], q2), (q2, t[2], t[3], b + 1),
                      (b, q1, q2, b + 1)]
            s += 3
        else:
            quads.append((b, -(s + 1), -(s + 2), b + 1))
            s += 1
    return quads, interior


@dataclass(frozen=True, kw_only=True, slots=True)
class CanopyLayout:
    """Reference canopy nodes and cells in the canopy-local frame, with per-node metadata.

    Attributes
    ----------
    disk_points_m : ndarray (n_disk, 3)
        Disk nodes, disk plane z = 0, centre on the axis [m].
    disk_cells : ndarray (n, 4)
        Disk shells, all quads (a canopy without vent: its centre fan is triangles written
        as degenerate quads), indices into ``disk_points_m``.
    disk_panel : ndarray (n_disk,)
        Half-gore panel of each disk node (crease nodes get the panel on their +theta side;
        -1 for a centre node when there is no vent).
    disk_radius_m, disk_theta_rad : ndarray (n_disk,)
        Polar coordinates of the disk nodes [m], [rad].
    band_points_m : ndarray (n_band, 3)
        Band nodes on the cylinder of the disk's radius, band top at z = 0, bottom at
        z = -band height [m].
    band_cells : ndarray (n, 4)
        Band shells, indices into ``band_points_m``.
    band_panel : ndarray (n_band,)
        Half-gore panel of each band node (crease nodes: the panel on their +theta side).
    band_position : ndarray (n_band,)
        Position of each band node within its panel, 0..band_divisions - 1.
    ring_radius_m : ndarray (n_rings,)
        Disk ring radii, vent (or centre) to edge [m].
    ring_divisions : ndarray (n_rings,)
        Segments per half-gore on each ring (0 for a centre node).
    ring_start : ndarray (n_rings + 1,)
        First disk node index of each ring (and the number of ring nodes; the interior
        nodes of the ring transitions follow them).
    band_divisions : int
        Segments per half-gore around the band (equal to the disk edge's).
    band_rows : int
        Element rows over the band height.
    n_gores : int
        Number of gores of the canopy.
    """

    disk_points_m: NDArray[np.float64]
    disk_cells: NDArray[np.int64]
    disk_panel: NDArray[np.int64]
    disk_radius_m: NDArray[np.float64]
    disk_theta_rad: NDArray[np.float64]
    band_points_m: NDArray[np.float64]
    band_cells: NDArray[np.int64]
    band_panel: NDArray[np.int64]
    band_position: NDArray[np.int64]
    ring_radius_m: NDArray[np.float64]
    ring_divisions: NDArray[np.int64]
    ring_start: NDArray[np.int64]
    band_divisions: int
    band_rows: int
    n_gores: int

    def ring_nodes(self, j: int) -> NDArray[np.int64]:
        """Disk node indices of ring ``j`` (``-1`` is the disk edge), counter-clockwise from
        theta = 0."""
        j = j % self.ring_radius_m.size
        return np.arange(self.ring_start[j], self.ring_start[j + 1], dtype=np.int64)

    def band_ring_nodes(self, i: int) -> NDArray[np.int64]:
        """Band node indices of row ``i`` (0 = band top, ``-1`` = skirt)."""
        n = 2 * self.n_gores * self.band_divisions
        i = i % (self.band_rows + 1)
        return np.arange(i * n, (i + 1) * n, dtype=np.int64)

    def seam_position(self, ring_divisions: int, gore: NDArray[np.int64] | int
                      ) -> NDArray[np.int64]:
        """Position, on a ring of ``ring_divisions`` segments per half-gore, of gore seams."""
        return 2 * np.asarray(gore, dtype=np.int64) * ring_divisions


def _transition_ring_cells(start_low: int, m_low: int, start_high: int, m_high: int,
                           n_half: int, start_int: int
                           ) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64],
                                      NDArray[np.float64]]:
    """All-quad cells between two rings for all half-gores, their half-gores, and the
    interior nodes ``(half-gore, angle fraction)`` numbered from ``start_int``."""
    n_low, n_high = n_half * m_low, n_half * m_high
    per_half = m_high - m_low                   # interior nodes per half-gore (2 per step)
    out_cells, out_half = [], []
    int_half = np.repeat(np.arange(n_half, dtype=np.int64), per_half)
    int_u = np.zeros(n_half * per_half)
    for parity in (0, 1):
        quads, interior = transition_cells(m_low, m_high, mirrored=bool(parity))
        loc = np.array(quads, dtype=np.int64)                      # (c, 4) encoded
        halves = np.arange(parity, n_half, 2, dtype=np.int64)       # (h,)
        inner = (loc >= 0) & (loc < _INTERIOR)
        top = loc < 0
        k = np.where(top, -loc - 1, np.where(inner, loc, loc - _INTERIOR))
        ring_idx = ((halves[:, None, None] * np.where(top, m_high, m_low)[None] + k[None])
                    % np.where(top, n_high, n_low)[None]
                    + np.where(top, start_high, start_low)[None])
        int_idx = start_int + halves[:, None, None] * per_half + k[None]
        idx = np.where((top | inner)[None], ring_idx, int_idx)
        out_cells.append(idx.reshape(-1, 4))
        out_half.append(np.repeat(halves, len(quads)))
        for i, u, _ in interior:
            int_u[halves * per_half + i] = u
    return (np.concatenate(out_cells), np.concatenate(out_half), int_half, int_u)


def build_reference_canopy(geometry: DgbGeometry, *, element_size_m: float,
                           max_arc_angle_rad: float) -> CanopyLayout:
    """Mesh disk and band in the constructed shape, gore by gore (canopy-local frame).

    Parameters
    ----------
    geometry : DgbGeometry
        Canopy dimensions.
    element_size_m : float
        Target shell edge length [m]; radial and band rows are uniform and at most this
        long, arcs at most this long.
    max_arc_angle_rad : float
        Largest azimuthal angle one element spans [rad] (circle-polygon accuracy).

    Returns
    -------
    CanopyLayout
    """
    n = geometry.n_gores
    n_half = 2 * n
    alpha = math.pi / n
    r_v, r_d = geometry.vent_diameter_m / 2, geometry.disk_diameter_m / 2
    n_rad = max(1, math.ceil((r_d - r_v) / element_size_m - 1e-9))
    radii = np.linspace(r_v, r_d, n_rad + 1)
    m = half_gore_divisions(radii, n_gores=n, element_size_m=element_size_m,
                            max_arc_angle_rad=max_arc_angle_rad)
    centre = r_v == 0.0
    m = even_growth(m, first=1 if centre else 0)
    counts = n_half * m
    if centre:
        m[0] = 0
        counts[0] = 1
    start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)

    # --- disk nodes
    rad_list, th_list, panel_list = [], [], []
    for j in range(radii.size):
        if centre and j == 0:
            rad_list.append(np.zeros(1))
            th_list.append(np.zeros(1))
            panel_list.append(np.full(1, -1, dtype=np.int64))
            continue
        l_pos = np.arange(counts[j], dtype=np.int64)
        rad_list.append(np.full(counts[j], radii[j]))
        th_list.append(l_pos * (alpha / m[j]))
        panel_list.append(l_pos // m[j])
    disk_r = np.concatenate(rad_list)
    disk_th = np.concatenate(th_list)
    disk_panel = np.concatenate(panel_list)
    disk_pts = np.stack([disk_r * np.cos(disk_th), disk_r * np.sin(disk_th),
                         np.zeros_like(disk_r)], axis=1)

    # --- disk cells, ring strip by ring strip (vectorised over half-gores); the interior
    # nodes of the transition strips are numbered after every ring node
    cells, halves, rings = [], [], []
    extra_r, extra_th, extra_panel = [], [], []
    next_int = int(start[-1])
    for j in range(radii.size - 1):
        if centre and j == 0:
            mh = int(m[1])
            h = np.repeat(np.arange(n_half, dtype=np.int64), mh)
            k = np.tile(np.arange(mh, dtype=np.int64), n_half)
            a = start[1] + (h * mh + k) % counts[1]
            b = start[1] + (h * mh + k + 1) % counts[1]
            c = np.stack([np.zeros_like(a), a, b, b], axis=1)       # centre, outer, outer
            cells.append(c)
            halves.append(h)
        else:
            c, h, ih, iu = _transition_ring_cells(int(start[j]), int(m[j]), int(start[j + 1]),
                                                  int(m[j + 1]), n_half, next_int)
            cells.append(c)
            halves.append(h)
            next_int += ih.size
            extra_r.append(np.full(ih.size, (1 - _INTERIOR_V) * radii[j]
                                   + _INTERIOR_V * radii[j + 1]))
            extra_th.append((ih + iu) * alpha)
            extra_panel.append(ih)
        rings.append(np.full(len(halves[-1]), j))
    if extra_r:
        r_in, th_in = np.concatenate(extra_r), np.concatenate(extra_th)
        disk_r = np.concatenate([disk_r, r_in])
        disk_th = np.concatenate([disk_th, th_in])
        disk_panel = np.concatenate([disk_panel, *extra_panel])
        disk_pts = np.concatenate([disk_pts, np.stack([r_in * np.cos(th_in),
                                                       r_in * np.sin(th_in),
                                                       np.zeros_like(r_in)], axis=1)])
    disk_cells = np.concatenate(cells)
    order = np.lexsort((np.concatenate(rings), np.concatenate(halves) // 2))
    disk_cells = disk_cells[order]

    # --- band: rows from the band top (z = 0) down to the skirt, same azimuths as the edge
    mb = int(m[-1])
    nb = n_half * mb
    rows = max(1, math.ceil(geometry.band_height_m / element_size_m - 1e-9))
    z = -np.linspace(0.0, geometry.band_height_m, rows + 1)
    l_pos = np.arange(nb, dtype=np.int64)
    th = l_pos * (alpha / mb)
    band_pts = np.stack([np.tile(r_d * np.cos(th), rows + 1), np.tile(r_d * np.sin(th), rows + 1),
                         np.repeat(z, nb)], axis=1)
    band_panel = np.tile(l_pos // mb, rows + 1)
    band_position = np.tile(l_pos % mb, rows + 1)
    i = np.arange(rows, dtype=np.int64)[:, None]
    k = l_pos[None, :]
    up, lo = i * nb, (i + 1) * nb
    band_cells = np.stack([up + k, lo + k, lo + (k + 1) % nb, up + (k + 1) % nb],
                          axis=-1).reshape(-1, 4)
    band_half = np.tile(l_pos // mb, rows)
    band_row = np.repeat(np.arange(rows), nb)
    band_cells = band_cells[np.lexsort((band_row, band_half // 2))]

    return CanopyLayout(
        disk_points_m=disk_pts, disk_cells=disk_cells, disk_panel=disk_panel,
        disk_radius_m=disk_r, disk_theta_rad=disk_th, band_points_m=band_pts,
        band_cells=band_cells, band_panel=band_panel, band_position=band_position,
        ring_radius_m=radii,
        ring_divisions=m, ring_start=start, band_divisions=mb, band_rows=rows, n_gores=n)
