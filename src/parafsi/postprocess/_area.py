"""Projected area of a shell surface: area of the union of the projected shells.

The canopy's projected area on the plane normal to the free stream is the area of the
**union** of its projected shells, so folds that overlap count once and the vent and the gap
stay open (neither the sum of the shell areas nor a convex hull).

Method (see docs/postprocess.md, "Projected area"): every shell is split into triangles
(a quadrilateral into two along its 1-3 diagonal, a degenerate quadrilateral with n3 == n4
is one triangle), the nodes are projected onto two unit vectors ``e1, e2`` orthogonal to the
projection axis, and the triangles are scan-converted into a bitmap of square pixels of side
``h = max(extent) / resolution`` covering the bounding box of the projected surface. A pixel
is in the union when its centre lies in at least one closed triangle; the union is the
bitwise OR of the rows and the area is ``h^2`` times the number of set pixels. Shared edges
are evaluated with one canonical formula, so no pixel centre falls between two neighbours.

Error bound: for a union whose boundary has total x- and y-variation ``P_x`` and ``P_y``
(each at most the perimeter P), centre sampling gives
``|A_h - A| <= (h/2) (P_x + P_y) <= (h/sqrt(2)) P`` to first order in h. The reported
``error_bound_m2`` evaluates this bound on the bitmap itself:
``h^2 (N_h + N_v) / 2``, with ``N_h`` (``N_v``) the number of horizontal (vertical) pixel
transitions, since ``h N_h -> P_y`` and ``h N_v -> P_x``. Tests check the bound on meshes of
known area; features thinner than a pixel need a finer ``resolution``.

The kernel is compiled with numba (``cache=True``) and runs states in parallel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError
from .._validation import check_positive

__all__ = ["DEFAULT_RESOLUTION", "ProjectedArea", "projected_area", "shell_triangles"]

#: Pixels across the larger extent of the projected surface. At 1024 the first-order bound
#: is 8 / (pi * 1024) = 0.25 % of a disk's area; the measured error is about 100 times
#: smaller (tests, benchmarks/bench_post.py).
DEFAULT_RESOLUTION = 1024
_MAX_RESOLUTION = 32768

_U1 = np.uint64(1)
_ONES = np.uint64(0xFFFFFFFFFFFFFFFF)
_M1 = np.uint64(0x5555555555555555)
_M2 = np.uint64(0x3333333333333333)
_M4 = np.uint64(0x0F0F0F0F0F0F0F0F)
_H01 = np.uint64(0x0101010101010101)


@dataclass(frozen=True, kw_only=True, slots=True)
class ProjectedArea:
    """Projected area per state and its error bound.

    Parameters
    ----------
    area_m2 : ndarray, shape (n_states,)
        Area of the union of the projected shells [m2].
    error_bound_m2 : ndarray, shape (n_states,)
        First-order bound on ``|area - exact|``, ``h^2 (N_h + N_v) / 2`` [m2].
    pixel_size_m : ndarray, shape (n_states,)
        Pixel side h of each state's bitmap [m].
    axis : tuple of float
        Unit projection axis (the free-stream direction) [-].
    resolution : int
        Pixels across the larger extent of the projected surface.
    n_shells : int
        Number of shells projected.
    """

    area_m2: NDArray[np.float64]
    error_bound_m2: NDArray[np.float64]
    pixel_size_m: NDArray[np.float64]
    axis: tuple[float, float, float]
    resolution: int
    n_shells: int


def shell_triangles(shells: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Split shells into triangles.

    Parameters
    ----------
    shells : array_like of int, shape (n_shells, 4) or (n_shells, 3)
        0-based node indexes; a quadrilateral with n3 == n4 is a triangle.

    Returns
    -------
    triangles : ndarray, shape (n_triangles, 3)
        0-based node indexes.
    owner : ndarray, shape (n_triangles,)
        Index of the shell each triangle belongs to.
    """
    conn = np.asarray(shells)
    if conn.ndim != 2 or conn.shape[1] not in (3, 4) or not np.issubdtype(conn.dtype, np.integer):
        raise ParameterError(f"projected_area: 'shells' must be an integer array of shape "
                             f"(n_shells, 3 or 4) of 0-based node indexes. Got shape "
                             f"{conn.shape}, dtype {conn.dtype} instead.")
    conn = conn.astype(np.int64, copy=False)
    n = conn.shape[0]
    first = conn[:, :3]
    if conn.shape[1] == 3:
        return first.copy(), np.arange(n, dtype=np.int64)
    quad = conn[:, 2] != conn[:, 3]
    second = conn[quad][:, [0, 2, 3]]
    tris = np.concatenate([first, second])
    owner = np.concatenate([np.arange(n, dtype=np.int64), np.flatnonzero(quad)])
    return tris, owner


def _basis(axis: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray]:
    u = np.asarray(axis, dtype=float).reshape(-1)
    norm = float(np.linalg.norm(u)) if u.shape == (3,) else 0.0
    if not (u.shape == (3,) and math.isfinite(norm) and norm > 0.0):
        raise ParameterError(f"projected_area: 'axis' must be a non-zero finite 3-vector. "
                             f"Got {axis!r} instead.")
    u = u / norm
    helper = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(helper, u)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    return e1, e2, u


def check_resolution(resolution: object, where: str = "projected_area") -> int:
    """The raster resolution, checked: an integer in [8, 32768] pixels.

    Parameters
    ----------
    resolution : object
        The value given.
    where : str, default: "projected_area"
        Name of the caller or option for the message (``--resolution``).

    Returns
    -------
    int

    Raises
    ------
    ParameterError
        Not an integer in the range.
    """
    if (isinstance(resolution, bool) or not isinstance(resolution, (int, np.integer))
            or not 8 <= resolution <= _MAX_RESOLUTION):
        raise ParameterError(f"{where}: 'resolution' must be an integer in "
                             f"[8, {_MAX_RESOLUTION}] pixels. Got {resolution!r} instead.")
    return int(resolution)


def projected_area(coordinates: ArrayLike, shells: ArrayLike, *,
                   axis: ArrayLike = (0.0, 0.0, 1.0), alive: ArrayLike | None = None,
                   resolution: int = DEFAULT_RESOLUTION,
                   pixel_size_m: float | None = None) -> ProjectedArea:
    """Area of the union of the shells projected along ``axis``, per state.

    Parameters
    ----------
    coordinates : array_like, shape (n_nodes, 3) or (n_states, n_nodes, 3)
        Current node coordinates [m].
    shells : array_like of int, shape (n_shells, 4) or (n_shells, 3)
        0-based node indexes (degenerate quadrilaterals are triangles).
    axis : array_like, shape (3,), default: (0, 0, 1)
        Projection direction (the free stream); normalised here [-].
    alive : array_like of bool, shape (n_states, n_shells) or (n_shells,), optional
        Shells to include (deleted shells excluded); all when omitted.
    resolution : int, default: DEFAULT_RESOLUTION
        Pixels across the largest extent of the projected surface over the states given
        (one pixel size for all of them, so a compact folded state is not rasterised
        finer than the open canopy); the error bound scales with 1 / resolution.
    pixel_size_m : float, optional
        Pixel side to use instead of ``resolution`` [m] (a state is never given more than
        32768 pixels across).

    Returns
    -------
    ProjectedArea
        Area, error bound and pixel size per state.

    Examples
    --------
    >>> import numpy as np
    >>> xyz = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.]])
    >>> pa = projected_area(xyz, np.array([[0, 1, 2, 3]]), resolution=512)
    >>> abs(pa.area_m2[0] - 1.0) <= pa.error_bound_m2[0]
    True
    """
    check_resolution(resolution, "projected_area")
    xyz = np.asarray(coordinates, dtype=float)
    single = xyz.ndim == 2
    if single:
        xyz = xyz[None]
    if xyz.ndim != 3 or xyz.shape[2] != 3:
        raise ParameterError(f"projected_area: 'coordinates' must have shape (n_nodes, 3) or "
                             f"(n_states, n_nodes, 3) [m]. Got {np.shape(coordinates)} instead.")
    n_states, n_nodes, _ = xyz.shape
    shell_triangles(shells)  # validates the connectivity
    quads = np.asarray(shells).astype(np.int64)
    if quads.shape[1] == 3:
        quads = np.concatenate([quads, quads[:, 2:3]], axis=1)
    n_shells = quads.shape[0]
    if quads.size and (quads.min() < 0 or quads.max() >= n_nodes):
        raise ParameterError(f"projected_area: shell node indexes must lie in [0, {n_nodes}) "
                             f"(0-based). Got [{quads.min()}, {quads.max()}] instead.")
    if alive is None:
        el_alive = np.ones((n_states, n_shells), dtype=np.bool_)
    else:
        a = np.asarray(alive).astype(bool)
        if a.ndim == 1:
            a = np.broadcast_to(a, (n_states, a.shape[0]))
        if a.shape != (n_states, n_shells):
            raise ParameterError(f"projected_area: 'alive' must have shape ({n_states}, "
                                 f"{n_shells}) or ({n_shells},). Got {a.shape} instead.")
        el_alive = np.ascontiguousarray(a)
    e1, e2, u = _basis(axis)
    # Only the nodes the shells use are projected.
    used, compact = np.unique(quads, return_inverse=True)
    compact = compact.reshape(quads.shape).astype(np.int64)
    sub = xyz if used.size == n_nodes else xyz[:, used, :]
    px = np.ascontiguousarray(sub @ e1)
    py = np.ascontiguousarray(sub @ e2)
    area = np.zeros(n_states)
    err = np.zeros(n_states)
    pix = np.zeros(n_states)
    if n_shells:
        if alive is None:  # every used node belongs to an alive shell: plain reductions
            box = np.column_stack([px.min(axis=1), px.max(axis=1), py.min(axis=1),
                                   py.max(axis=1)])
            bad = ~np.isfinite(box).all(axis=1)
            box[bad] = np.array([np.inf, np.nan, np.nan, np.nan])
        else:
            box = _bboxes(px, py, compact, el_alive)
        extent = np.maximum(box[:, 1] - box[:, 0], box[:, 3] - box[:, 2])
        finite = np.isfinite(extent)
        if pixel_size_m is None:
            top = float(extent[finite].max()) if finite.any() else 0.0
            h = np.full(n_states, top / resolution)
        else:
            check_positive("projected_area", "pixel_size_m", pixel_size_m, unit="m")
            h = np.full(n_states, float(pixel_size_m))
        h = np.maximum(h, np.where(finite, extent, 0.0) / _MAX_RESOLUTION)
        _raster_states(px, py, compact, el_alive, box, h, area, err, pix)
    return ProjectedArea(area_m2=area, error_bound_m2=err, pixel_size_m=pix,
                         axis=(float(u[0]), float(u[1]), float(u[2])),
                         resolution=int(resolution), n_shells=int(n_shells))


@numba.njit(cache=True)
def _popcount(v):  # pragma: no cover - compiled
    v = v - ((v >> _U1) & _M1)
    v = (v & _M2) + ((v >> np.uint64(2)) & _M2)
    v = (v + (v >> np.uint64(4))) & _M4
    return (v * _H01) >> np.uint64(56)


@numba.njit(cache=True)
def _slope(xa, ya, xb, yb):  # pragma: no cover - compiled
    # Endpoints come in canonical (y, x) order, so the two triangles sharing an edge compute
    # bit-identical slopes and crossings for every row.
    if yb == ya:
        return 0.0
    return (xb - xa) / (yb - ya)


@numba.njit(cache=True)
def _fill(bits, r, c0, c1):  # pragma: no cover - compiled
    w0 = c0 >> 6
    w1 = c1 >> 6
    lo = _ONES << np.uint64(c0 & 63)
    hi = _ONES >> np.uint64(63 - (c1 & 63))
    if w0 == w1:
        bits[r, w0] |= lo & hi
        return
    bits[r, w0] |= lo
    for w in range(w0 + 1, w1):
        bits[r, w] = _ONES
    bits[r, w1] |= hi


@numba.njit(cache=True)
def _span(bits, r, xl, xr, n_cols):  # pragma: no cover - compiled
    c0 = math.ceil(xl)
    c1 = math.floor(xr)
    if c0 < 0:
        c0 = 0
    if c1 > n_cols - 1:
        c1 = n_cols - 1
    if c1 >= c0:
        _fill(bits, r, c0, c1)


@numba.njit(cache=True)
def _bboxes(px, py, tris, alive):  # pragma: no cover - compiled
    """(xmin, xmax, ymin, ymax) of the alive shells per state (NaN when none)."""
    n_s = px.shape[0]
    out = np.full((n_s, 4), np.nan)
    for s in range(n_s):
        x = px[s]
        y = py[s]
        xmin = np.inf
        xmax = -np.inf
        ymin = np.inf
        ymax = -np.inf
        for t in range(tris.shape[0]):
            if not alive[s, t]:
                continue
            for k in range(4):
                i = tris[t, k]
                xmin = min(xmin, x[i])
                xmax = max(xmax, x[i])
                ymin = min(ymin, y[i])
                ymax = max(ymax, y[i])
        if xmin <= xmax:
            out[s, 0] = xmin
            out[s, 1] = xmax
            out[s, 2] = ymin
            out[s, 3] = ymax
        elif not np.isinf(xmin):  # NaN coordinates
            out[s, 0] = np.inf
    return out


@numba.njit(cache=True)
def _triangle(bits, X, Y, a, b, c, n_rows, n_cols):  # pragma: no cover - compiled
    if Y[b] < Y[a] or (Y[b] == Y[a] and X[b] < X[a]):
        a, b = b, a
    if Y[c] < Y[b] or (Y[c] == Y[b] and X[c] < X[b]):
        b, c = c, b
        if Y[b] < Y[a] or (Y[b] == Y[a] and X[b] < X[a]):
            a, b = b, a
    xa = X[a]
    ya = Y[a]
    xb = X[b]
    yb = Y[b]
    xc = X[c]
    yc = Y[c]
    r0 = max(math.ceil(ya), 0)
    r1 = min(math.floor(yc), n_rows - 1)
    if r1 < r0:
        return
    s_ac = _slope(xa, ya, xc, yc)
    # which side the long edge a-c is on (fixed for the whole triangle)
    long_left = xa + (yb - ya) * s_ac <= xb
    rb0 = math.ceil(yb)
    rb1 = math.floor(yb)
    if r0 < rb0:
        s_ab = _slope(xa, ya, xb, yb)
        for r in range(r0, min(rb0 - 1, r1) + 1):
            xl = xa + (r - ya) * s_ac
            xr = xa + (r - ya) * s_ab
            if long_left:
                _span(bits, r, xl, xr, n_cols)
            else:
                _span(bits, r, xr, xl, n_cols)
    if rb0 == rb1 and r0 <= rb0 <= r1:
        xl = xa + (rb0 - ya) * s_ac if yc != ya else xa
        _span(bits, rb0, min(xl, xb), max(xl, xb), n_cols)
        if yc == yb:
            _span(bits, rb0, min(xb, xc), max(xb, xc), n_cols)
        if ya == yb:
            _span(bits, rb0, min(xa, xb), max(xa, xb), n_cols)
    if rb1 < r1:
        s_bc = _slope(xb, yb, xc, yc)
        for r in range(max(rb1 + 1, r0), r1 + 1):
            xl = xa + (r - ya) * s_ac
            xr = xb + (r - yb) * s_bc
            if long_left:
                _span(bits, r, xl, xr, n_cols)
            else:
                _span(bits, r, xr, xl, n_cols)


@numba.njit(cache=True)
def _convex(X, Y, a, b, c, d):  # pragma: no cover - compiled
    z1 = (X[b] - X[a]) * (Y[c] - Y[b]) - (Y[b] - Y[a]) * (X[c] - X[b])
    z2 = (X[c] - X[b]) * (Y[d] - Y[c]) - (Y[c] - Y[b]) * (X[d] - X[c])
    z3 = (X[d] - X[c]) * (Y[a] - Y[d]) - (Y[d] - Y[c]) * (X[a] - X[d])
    z4 = (X[a] - X[d]) * (Y[b] - Y[a]) - (Y[a] - Y[d]) * (X[b] - X[a])
    return (z1 >= 0 and z2 >= 0 and z3 >= 0 and z4 >= 0) or (
        z1 <= 0 and z2 <= 0 and z3 <= 0 and z4 <= 0)


@numba.njit(cache=True)
def _edge(X, Y, p, q):  # pragma: no cover - compiled
    """Edge in canonical (y, x) order: (x start, y start, y end, slope, x end)."""
    if Y[q] < Y[p] or (Y[q] == Y[p] and X[q] < X[p]):
        p, q = q, p
    # the slope is only needed when a pixel-centre row falls on the edge
    sl = _slope(X[p], Y[p], X[q], Y[q]) if math.ceil(Y[p]) <= math.floor(Y[q]) else 0.0
    return X[p], Y[p], Y[q], sl, X[q]


@numba.njit(cache=True)
def _cut(r, xs, ys, ye, sl, xe, lo, hi):  # pragma: no cover - compiled
    if ys <= r <= ye:
        if ye == ys:
            lo = min(lo, xs)
            hi = max(hi, xe)
        else:
            x = xs + (r - ys) * sl
            lo = min(lo, x)
            hi = max(hi, x)
    return lo, hi


@numba.njit(cache=True)
def _quad(bits, X, Y, a, b, c, d, n_rows, n_cols):  # pragma: no cover - compiled
    """Convex quadrilateral: each row cuts the boundary in one span."""
    ymin = min(min(Y[a], Y[b]), min(Y[c], Y[d]))
    ymax = max(max(Y[a], Y[b]), max(Y[c], Y[d]))
    r0 = max(math.ceil(ymin), 0)
    r1 = min(math.floor(ymax), n_rows - 1)
    if r1 < r0:
        return
    x0, y0, e0, s0, w0 = _edge(X, Y, a, b)
    x1, y1, e1, s1, w1 = _edge(X, Y, b, c)
    x2, y2, e2, s2, w2 = _edge(X, Y, c, d)
    x3, y3, e3, s3, w3 = _edge(X, Y, d, a)
    for r in range(r0, r1 + 1):
        lo = np.inf
        hi = -np.inf
        lo, hi = _cut(r, x0, y0, e0, s0, w0, lo, hi)
        lo, hi = _cut(r, x1, y1, e1, s1, w1, lo, hi)
        lo, hi = _cut(r, x2, y2, e2, s2, w2, lo, hi)
        lo, hi = _cut(r, x3, y3, e3, s3, w3, lo, hi)
        if lo <= hi:
            _span(bits, r, lo, hi, n_cols)


@numba.njit(cache=True)
def _raster_one(x, y, tris, alive, xmin, xmax, ymin, ymax, h):  # pragma: no cover
    if np.isnan(xmin):
        return 0.0, 0.0, 0.0          # no alive shell
    if not (np.isfinite(xmin) and np.isfinite(xmax) and np.isfinite(ymin)
            and np.isfinite(ymax)):
        return np.nan, np.nan, np.nan
    if max(xmax - xmin, ymax - ymin) <= 0.0 or not h > 0.0:
        return 0.0, 0.0, 0.0
    inv_h = 1.0 / h
    n_cols = int((xmax - xmin) * inv_h) + 1
    n_rows = int((ymax - ymin) * inv_h) + 1
    n_words = (n_cols + 63) >> 6
    bits = np.zeros((n_rows, n_words), dtype=np.uint64)
    # Pixel space: pixel (r, c) has its centre at integer coordinates (c, r).
    X = (x - xmin) * inv_h - 0.5
    Y = (y - ymin) * inv_h - 0.5
    for t in range(tris.shape[0]):
        if not alive[t]:
            continue
        i0 = tris[t, 0]
        i1 = tris[t, 1]
        i2 = tris[t, 2]
        i3 = tris[t, 3]
        if i2 == i3:
            _triangle(bits, X, Y, i0, i1, i2, n_rows, n_cols)
        elif _convex(X, Y, i0, i1, i2, i3):
            _quad(bits, X, Y, i0, i1, i2, i3, n_rows, n_cols)
        else:  # bow-tie or dart in projection: the two triangles of the 1-3 diagonal
            _triangle(bits, X, Y, i0, i1, i2, n_rows, n_cols)
            _triangle(bits, X, Y, i0, i2, i3, n_rows, n_cols)
    count = np.uint64(0)
    runs = np.uint64(0)
    vert = np.uint64(0)
    for r in range(n_rows):
        carry = np.uint64(0)
        for w in range(n_words):
            word = bits[r, w]
            count += _popcount(word)
            starts = word & ~((word << _U1) | carry)
            runs += _popcount(starts)
            carry = word >> np.uint64(63)
            if r + 1 < n_rows:
                vert += _popcount(word ^ bits[r + 1, w])
            else:
                vert += _popcount(word)
            if r == 0:
                vert += _popcount(word)
    area = float(count) * h * h
    err = 0.5 * h * h * (2.0 * float(runs) + float(vert))
    return area, err, h


@numba.njit(cache=True, parallel=True)
def _raster_states(px, py, tris, alive, box, hs, area, err, pix):  # pragma: no cover
    for s in numba.prange(px.shape[0]):
        a, e, h = _raster_one(px[s], py[s], tris, alive[s], box[s, 0], box[s, 1], box[s, 2],
                              box[s, 3], hs[s])
        area[s] = a
        err[s] = e
        pix[s] = h
