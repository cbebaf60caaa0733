"""Shape-preserving piecewise-cubic (PCHIP) interpolation of many curves, one query each.

:class:`scipy.interpolate.PchipInterpolator` interpolates one set of nodes for many query
points. A two-axis table (angle of attack x dynamic pressure) also needs the transpose: for
each query point, its own curve over the dynamic-pressure nodes. :func:`pchip_rows` builds
one scipy interpolator over all the curves (``axis=1``: scipy's Fritsch-Carlson derivatives
with its shape-preserving end slopes) and evaluates each curve's cubic only at its own
query, so the cost stays linear in the number of queries (evaluating every curve at every
query and taking the diagonal would be quadratic).

Values between two nodes stay between the node values (no overshoot): monotone data give
a monotone interpolant, non-negative data a non-negative one.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import PchipInterpolator

__all__ = ["pchip_rows"]


def pchip_rows(x: NDArray, y: NDArray, xq: NDArray) -> NDArray:
    """Evaluate row ``i`` of ``y`` (its own PCHIP curve over ``x``) at ``xq[i]``.

    Parameters
    ----------
    x : ndarray, shape (n,)
        Strictly increasing nodes. One node means a constant curve.
    y : ndarray, shape (m, n)
        One curve per row.
    xq : ndarray, shape (m,)
        One query per row; values outside ``[x[0], x[-1]]`` are clamped to the ends (the
        caller flags them).

    Returns
    -------
    ndarray, shape (m,)
    """
    y = np.asarray(y, dtype=float)
    x = np.asarray(x, dtype=float)
    if x.size == 1:
        return y[:, 0].copy()
    xq = np.clip(np.asarray(xq, dtype=float), x[0], x[-1])
    coef = PchipInterpolator(x, y, axis=1).c          # (4, n - 1, m): power basis per piece
    k = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, x.size - 2)
    c = coef[:, k, np.arange(y.shape[0])]
    dx = xq - x[k]
    return ((c[0] * dx + c[1]) * dx + c[2]) * dx + c[3]
