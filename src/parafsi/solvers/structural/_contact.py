"""Penalty self-contact of the canopy, candidates found with a spatial hash.

Node-to-triangle contact (LS-DYNA's *CONTACT_AUTOMATIC_SINGLE_SURFACE idea, both sides of
the membrane): a node closer than the contact thickness SST to a triangle it does not
belong to, with its projection inside the triangle (the nearest such triangle only, as a
node-to-segment search keeps one segment per node), is pushed away along the triangle's
normal, on the side it is on, by ``k (SST - d)``; a node that projects onto no triangle
(over a convex corner of the other layer) is pushed away from the nearest vertex closer than
SST; the reaction goes to the triangle's nodes by the barycentric weights (momentum is
conserved). The stiffness is LS-DYNA's soft-constraint form, ``k = SOFSCL m / dt^2``
with SOFSCL 0.1 and ``m`` the smaller of the node's and the triangle's (mean nodal) mass,
so that it never limits the time step.

Candidates: every triangle's bounding box, grown by SST, is binned into cubic cells of the
largest triangle size (hashed into a table of twice the number of entries, sorted by key);
a node looks up its own cell only (a box grown by SST covers every node within SST of it).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["SelfContact"]

_P1, _P2, _P3 = 73856093, 19349663, 83492791


@numba.njit(cache=True)
def _key(i, j, k, size):
    return ((i * _P1) ^ (j * _P2) ^ (k * _P3)) % size


@numba.njit(cache=True)
def _build(x, tri, thickness, cell, size):
    keys = []
    ids = []
    for t in range(tri.shape[0]):
        lo = np.empty(3)
        hi = np.empty(3)
        for d in range(3):
            a, b, c = x[tri[t, 0], d], x[tri[t, 1], d], x[tri[t, 2], d]
            lo[d] = min(a, b, c) - thickness
            hi[d] = max(a, b, c) + thickness
        i0, i1 = math.floor(lo[0] / cell), math.floor(hi[0] / cell)
        j0, j1 = math.floor(lo[1] / cell), math.floor(hi[1] / cell)
        k0, k1 = math.floor(lo[2] / cell), math.floor(hi[2] / cell)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for k in range(k0, k1 + 1):
                    keys.append(_key(i, j, k, size))
                    ids.append(t)
    keys_a = np.array(keys, dtype=np.int64)
    ids_a = np.array(ids, dtype=np.int64)
    order = np.argsort(keys_a, kind="mergesort")
    return keys_a[order], ids_a[order]


@numba.njit(cache=True)
def _contact(x, tri, nodes, node_mass, tri_mass, thickness, cell, size, keys, ids, scale,
             force):
    energy = 0.0
    count = 0
    for n in nodes:
        key = _key(math.floor(x[n, 0] / cell), math.floor(x[n, 1] / cell),
                   math.floor(x[n, 2] / cell), size)
        lo = np.searchsorted(keys, key)
        hi = np.searchsorted(keys, key, side="right")
        best_d, best_t, best_s = thickness, -1, 1.0
        best_n = (0.0, 0.0, 0.0)
        best_w = (0.0, 0.0, 0.0)
        best_v, best_j = thickness, -1
        for s in range(lo, hi):
            t = ids[s]
            a, b, c = tri[t, 0], tri[t, 1], tri[t, 2]
            if n == a or n == b or n == c:
                continue
            ux, uy, uz = x[b, 0] - x[a, 0], x[b, 1] - x[a, 1], x[b, 2] - x[a, 2]
            vx, vy, vz = x[c, 0] - x[a, 0], x[c, 1] - x[a, 1], x[c, 2] - x[a, 2]
            nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
            nn = math.sqrt(nx * nx + ny * ny + nz * nz)
            if nn == 0.0:
                continue
            for q in range(3):                 # nearest vertex (convex corners)
                j = tri[t, q]
                dd = math.sqrt((x[n, 0] - x[j, 0]) ** 2 + (x[n, 1] - x[j, 1]) ** 2
                               + (x[n, 2] - x[j, 2]) ** 2)
                if dd < best_v:
                    best_v, best_j = dd, j
            nx, ny, nz = nx / nn, ny / nn, nz / nn
            px, py, pz = x[n, 0] - x[a, 0], x[n, 1] - x[a, 1], x[n, 2] - x[a, 2]
            dist = px * nx + py * ny + pz * nz
            if abs(dist) >= thickness:
                continue
            # barycentric coordinates of the projection
            d00 = ux * ux + uy * uy + uz * uz
            d01 = ux * vx + uy * vy + uz * vz
            d11 = vx * vx + vy * vy + vz * vz
            d20 = px * ux + py * uy + pz * uz
            d21 = px * vx + py * vy + pz * vz
            den = d00 * d11 - d01 * d01
            if den <= 0.0:
                continue
            wb = (d11 * d20 - d01 * d21) / den
            wc = (d00 * d21 - d01 * d20) / den
            wa = 1.0 - wb - wc
            # a node over a shared edge or vertex belongs to every triangle there: accept a
            # projection up to 1e-6 outside, weights clipped to the triangle
            if wa < -1e-6 or wb < -1e-6 or wc < -1e-6:
                continue
            wa, wb, wc = max(wa, 0.0), max(wb, 0.0), max(wc, 0.0)
            ws = wa + wb + wc
            wa, wb, wc = wa / ws, wb / ws, wc / ws
            if abs(dist) < best_d:
                best_d, best_t, best_s = abs(dist), t, 1.0 if dist >= 0.0 else -1.0
                best_n = (nx, ny, nz)
                best_w = (wa, wb, wc)
        if best_t < 0:
            # no face projection (a node over a convex corner of the other layer): push
            # the two nodes apart along their distance
            if best_j >= 0 and best_v > 0.0:
                j = best_j
                m = min(node_mass[n], node_mass[j])
                k = scale * m
                pen = thickness - best_v
                energy += 0.5 * k * pen * pen
                count += 1
                for d in range(3):
                    f = k * pen * (x[n, d] - x[j, d]) / best_v
                    force[n, d] += f
                    force[j, d] -= f
            continue
        t = best_t
        m = min(node_mass[n], tri_mass[t])
        k = scale * m
        pen = thickness - best_d
        f = k * pen * best_s
        energy += 0.5 * k * pen * pen
        count += 1
        nx, ny, nz = best_n
        force[n, 0] += f * nx
        force[n, 1] += f * ny
        force[n, 2] += f * nz
        for q in range(3):
            i, w = tri[t, q], best_w[q]
            force[i, 0] -= w * f * nx
            force[i, 1] -= w * f * ny
            force[i, 2] -= w * f * nz
    return energy, count


class SelfContact:
    """Self-contact of a set of triangles as an external load of the integrator.

    Parameters
    ----------
    tri : ndarray (m, 3)
        Contact triangles (node indices).
    mass_kg : ndarray (n,)
        Nodal masses.
    thickness_m : float
        Contact thickness SST [m].
    sofscl : float, default: 0.1
        Soft-constraint scale factor (LS-DYNA's default).
    """

    def __init__(self, tri, mass_kg, thickness_m: float, *, sofscl: float = 0.1) -> None:
        self.tri = np.asarray(tri, dtype=np.int64)
        self.nodes = np.unique(self.tri)
        self.mass = np.asarray(mass_kg, float)
        self.tri_mass = self.mass[self.tri].mean(axis=1)
        self.thickness = float(thickness_m)
        self.sofscl = float(sofscl)
        self._t_prev: float | None = None
        self.energy_j = 0.0
        self.active = 0

    def __call__(self, x, v, t, force) -> None:
        dt = None if self._t_prev is None else t - self._t_prev
        self._t_prev = t
        if not dt or dt <= 0:
            return
        edges = np.concatenate([x[self.tri[:, 1]] - x[self.tri[:, 0]],
                                x[self.tri[:, 2]] - x[self.tri[:, 1]]])
        cell = max(float(np.abs(edges).max()), 2.0 * self.thickness)
        size = 2 * len(self.tri) * 8 + 1
        keys, ids = _build(x, self.tri, self.thickness, cell, size)
        self.energy_j, self.active = _contact(x, self.tri, self.nodes, self.mass, self.tri_mass,
                                              self.thickness, cell, size, keys, ids,
                                              self.sofscl / (dt * dt), force)
