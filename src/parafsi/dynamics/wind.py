"""Wind profiles (north/east interpolation, log law near the ground) and Dryden turbulence.

Conventions (DESIGN.md): a profile lists altitude above ground, speed and the direction the
wind blows *from* (clockwise from true north). The profile stores north/east components; it
interpolates them linearly between levels (never speed and direction), uses the neutral
logarithmic law ``W(h) = W(h1) ln(h/z0) / ln(h1/z0)`` below the lowest level h1 (zero below
the roughness length z0) and holds the top level above the highest one.

Turbulence follows the MIL-F-8785C low-altitude Dryden model (formulas in feet, converted
here once): ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2``, ``sigma_w = 0.1 W20``,
``sigma_u / sigma_w = sigma_v / sigma_w = 1 / (0.177 + 0.000823 h)^0.4`` with h and the
lengths in ft and W20 the wind speed at 20 ft. It is generated as a frozen field along the
descent path (path length = altitude lost), which suits a system that falls mostly vertically
through slowly drifting air better than Taylor's frozen-time hypothesis at the air speed.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError, ReadError
from .._validation import check_nonnegative, check_positive

__all__ = [
    "FOOT_M",
    "KNOT_M_S",
    "DrydenScales",
    "PerturbationField",
    "WindProfile",
    "dryden_field",
    "dryden_low_altitude",
    "read_wind_csv",
]

#: International foot [m] (exact, 1959 agreement).
FOOT_M = 0.3048
#: Knot [m/s] (exact, 1852 m per hour).
KNOT_M_S = 1852.0 / 3600.0
#: Height of the W20 reference wind in MIL-F-8785C [m] (20 ft).
W20_HEIGHT_M = 20.0 * FOOT_M
#: Validity band of the low-altitude Dryden model, MIL-F-8785C 3.7.3.3 [m] (10 ft to 1000 ft).
DRYDEN_LOW_MIN_M = 10.0 * FOOT_M
DRYDEN_LOW_MAX_M = 1000.0 * FOOT_M
#: Columns of a wind CSV file (docs/formats.md, "Wind profile").
WIND_COLUMNS = ("altitude_agl_m", "speed_m_s", "direction_deg")


#: Fastest wind accepted in a profile [m/s]: the strongest surface-layer gust on record
#: (113 m/s, Barrow Island 1996) rounded down; a sentinel such as 999 is refused.
MAX_WIND_SPEED_M_S = 100.0

@dataclass(frozen=True, kw_only=True, slots=True)
class WindProfile:
    """Horizontal wind versus altitude above ground, as north/east components.

    Parameters
    ----------
    altitude_m : array_like
        Levels above ground [m], strictly increasing, >= 0.
    north_m_s, east_m_s : array_like
        Wind velocity components toward north and east at each level [m/s].
    roughness_length_m : float, default: 0.03
        z0 of the log law below the lowest level [m] (0.03 m: open flat terrain,
        WMO-No. 8 (2018) Annex 5 Davenport-Wieringa class "open").

    Examples
    --------
    >>> w = WindProfile.from_speed_direction([10.0, 100.0], [5.0, 5.0], [0.0, 0.0])
    >>> [round(float(c), 6) for c in w.velocity(50.0)]   # from the north: toward south
    [-5.0, 0.0]
    """

    altitude_m: NDArray[np.float64]
    north_m_s: NDArray[np.float64]
    east_m_s: NDArray[np.float64]
    roughness_length_m: float = 0.03

    def __post_init__(self) -> None:
        h = np.atleast_1d(np.asarray(self.altitude_m, float))
        n = np.atleast_1d(np.asarray(self.north_m_s, float))
        e = np.atleast_1d(np.asarray(self.east_m_s, float))
        if h.ndim != 1 or h.shape != n.shape or h.shape != e.shape or h.size == 0:
            raise ParameterError(
                "WindProfile: 'altitude_m', 'north_m_s' and 'east_m_s' must be 1-D arrays of "
                f"one common, non-zero length. Got shapes {h.shape}, {n.shape}, {e.shape}.")
        if not (np.all(np.isfinite(h)) and np.all(np.isfinite(n)) and np.all(np.isfinite(e))):
            raise ParameterError("WindProfile: every altitude and component must be finite.")
        if h[0] < 0.0 or np.any(np.diff(h) <= 0.0):
            raise ParameterError(
                "WindProfile: 'altitude_m' must be >= 0 m and strictly increasing. "
                f"Got {h.tolist()} m.")
        speed = np.hypot(n, e)
        if np.max(speed) > MAX_WIND_SPEED_M_S:
            k = int(np.argmax(speed))
            raise ParameterError(
                f"WindProfile: wind speed must be <= {MAX_WIND_SPEED_M_S:g} m/s (beyond any "
                f"measured wind near the ground). Got {speed[k]:.6g} m/s at {h[k]:g} m.")
        check_positive("WindProfile", "roughness_length_m", self.roughness_length_m, unit="m")
        for name, arr in (("altitude_m", h), ("north_m_s", n), ("east_m_s", e)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def from_speed_direction(cls, altitude_m: ArrayLike, speed_m_s: ArrayLike,
                             direction_from_rad: ArrayLike, *,
                             roughness_length_m: float = 0.03) -> WindProfile:
        """Build from speed [m/s] and the direction the wind blows from [rad, clockwise
        from north]: ``W_N = -S cos(dir)``, ``W_E = -S sin(dir)``."""
        s = np.asarray(speed_m_s, float)
        d = np.asarray(direction_from_rad, float)
        if np.any(s < 0.0):
            raise ParameterError(f"WindProfile: speeds must be >= 0 m/s. Got {s.tolist()}.")
        return cls(altitude_m=np.asarray(altitude_m, float), north_m_s=-s * np.cos(d),
                   east_m_s=-s * np.sin(d), roughness_length_m=roughness_length_m)

    @classmethod
    def calm(cls) -> WindProfile:
        """No wind at any altitude."""
        return cls(altitude_m=np.array([10.0]), north_m_s=np.array([0.0]),
                   east_m_s=np.array([0.0]))

    def velocity(self, height_m: ArrayLike) -> NDArray[np.float64]:
        """Wind (north, east) [m/s] at ``height_m`` above ground; shape ``(2,) + h.shape``."""
        h = np.asarray(height_m, float)
        h1 = self.altitude_m[0]
        n = np.interp(h, self.altitude_m, self.north_m_s)
        e = np.interp(h, self.altitude_m, self.east_m_s)
        z0 = self.roughness_length_m
        if h1 > z0:
            factor = np.log(np.maximum(h, z0) / z0) / math.log(h1 / z0)
            below = h < h1
            n = np.where(below, self.north_m_s[0] * factor, n)
            e = np.where(below, self.east_m_s[0] * factor, e)
        return np.stack([n, e])

    def speed_m_s(self, height_m: ArrayLike) -> NDArray[np.float64]:
        """Horizontal wind speed at ``height_m`` [m/s]."""
        n, e = self.velocity(height_m)
        return np.hypot(n, e)

    def kernel_arrays(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(altitudes (L,), components (2, L))`` as contiguous arrays for the kernels."""
        return (np.ascontiguousarray(self.altitude_m),
                np.ascontiguousarray(np.stack([self.north_m_s, self.east_m_s])))


def read_wind_csv(path: str | os.PathLike, *, roughness_length_m: float = 0.03) -> WindProfile:
    """Read a wind profile CSV (``altitude_agl_m, speed_m_s, direction_deg``; '#' comments).

    The direction is where the wind blows *from*, degrees clockwise from true north.

    Parameters
    ----------
    path : path
        The CSV file; rows may come in any altitude order (they are sorted).
    roughness_length_m : float, default: 0.03
        z0 of the log law below the lowest level [m] (see :class:`WindProfile`).

    Raises
    ------
    ReadError
        The file is unreadable, lacks a column, has a non-numeric cell or an invalid
        profile (e.g. a repeated altitude or a negative speed).
    """
    p = Path(path)
    from .._io import read_utf8

    lines = read_utf8(p, "wind profile").splitlines()
    rows = [(i + 1, ln) for i, ln in enumerate(lines) if ln.strip() and
            not ln.lstrip().startswith("#")]
    if not rows:
        raise ReadError(f"{p}: empty wind profile; expected a header "
                        f"{','.join(WIND_COLUMNS)} and at least one row.")
    header = [c.strip() for c in next(csv.reader([rows[0][1]]))]
    missing = [c for c in WIND_COLUMNS if c not in header]
    if missing:
        raise ReadError(f"{p} line {rows[0][0]}: missing column(s) {', '.join(missing)}; "
                        f"expected {','.join(WIND_COLUMNS)} (direction the wind blows from, "
                        f"degrees clockwise from north). Found {header}.")
    idx = [header.index(c) for c in WIND_COLUMNS]
    values = []
    for lineno, text in rows[1:]:
        cells = next(csv.reader([text]))
        try:
            values.append([float(cells[i]) for i in idx])
        except (ValueError, IndexError) as err:
            raise ReadError(f"{p} line {lineno}: expected numbers in columns "
                            f"{', '.join(WIND_COLUMNS)}; got {text!r}.") from err
    if not values:
        raise ReadError(f"{p}: no data rows after the header.")
    arr = np.array(values)
    order = np.argsort(arr[:, 0], kind="stable")
    arr = arr[order]
    try:
        return WindProfile.from_speed_direction(arr[:, 0], arr[:, 1], np.radians(arr[:, 2]),
                                                roughness_length_m=roughness_length_m)
    except ParameterError as err:
        raise ReadError(f"{p}: {err}") from err


@dataclass(frozen=True, kw_only=True, slots=True)
class DrydenScales:
    """MIL-F-8785C low-altitude turbulence intensities [m/s] and scale lengths [m].

    Built by :func:`dryden_low_altitude`; every array has the shape of its ``height_m``.

    Parameters
    ----------
    sigma_u_m_s, sigma_v_m_s : ndarray
        Longitudinal (along the mean wind) and lateral intensities [m/s].
    sigma_w_m_s : ndarray
        Vertical intensity, 0.1 W20 [m/s].
    length_u_m, length_v_m : ndarray
        Longitudinal and lateral scale lengths [m].
    length_w_m : ndarray
        Vertical scale length, the height itself (clamped to the model's band) [m].
    """

    sigma_u_m_s: NDArray[np.float64]
    sigma_v_m_s: NDArray[np.float64]
    sigma_w_m_s: NDArray[np.float64]
    length_u_m: NDArray[np.float64]
    length_v_m: NDArray[np.float64]
    length_w_m: NDArray[np.float64]


def dryden_low_altitude(height_m: ArrayLike, w20_m_s: float) -> DrydenScales:
    """Dryden intensities and scale lengths of MIL-F-8785C, low altitude, in SI.

    Parameters
    ----------
    height_m : array_like
        Height above ground [m]; clamped to the model's 10-1000 ft band (3.05-304.8 m).
    w20_m_s : float
        Mean wind speed at 20 ft (6.1 m) above ground [m/s].
    """
    check_nonnegative("dryden_low_altitude", "w20_m_s", w20_m_s, unit="m/s")
    h_ft = np.clip(np.asarray(height_m, float), DRYDEN_LOW_MIN_M, DRYDEN_LOW_MAX_M) / FOOT_M
    base = 0.177 + 0.000823 * h_ft
    sigma_w = np.full_like(h_ft, 0.1 * w20_m_s)
    sigma_u = sigma_w / base**0.4
    length_u = h_ft / base**1.2 * FOOT_M
    return DrydenScales(sigma_u_m_s=sigma_u, sigma_v_m_s=sigma_u.copy(),
                        sigma_w_m_s=sigma_w, length_u_m=length_u,
                        length_v_m=length_u.copy(), length_w_m=h_ft * FOOT_M)


@dataclass(frozen=True, kw_only=True, slots=True)
class PerturbationField:
    """Wind perturbations (north, east, down) on a uniform altitude grid from the ground.

    ``values[k, :, i]`` is sample k's perturbation at altitude ``i * step_m`` [m/s]; the
    kernels interpolate it linearly and hold it above the top.

    Parameters
    ----------
    step_m : float
        Altitude step of the grid [m]; 0 means no perturbation (the kernels skip it).
    values : ndarray, shape (n_samples, 3, n_grid)
        Perturbation velocity (north, east, down) of each sample at each grid altitude,
        from the ground up [m/s].
    """

    step_m: float
    values: NDArray[np.float64]

    @classmethod
    def zeros(cls, n_samples: int = 1) -> PerturbationField:
        """No perturbation (a 0-step field the kernels skip)."""
        return cls(step_m=0.0, values=np.zeros((n_samples, 3, 1)))


def _unit_dryden_paths(n_samples: int, lengths: DrydenScales, step_m: float,
                       rng: np.random.Generator) -> NDArray[np.float64]:
    """Unit-variance u, v, w processes along a downward path; shape (n, 3, n_grid).

    u and v are first-order Gauss-Markov (exponential correlation, the Dryden longitudinal
    spectrum); w is the second-order Dryden transverse shaping filter, discretised exactly
    in normalised states so that the variance stays 1 when the scale length changes.
    """
    n_grid = lengths.length_u_m.size
    out = np.empty((n_samples, 3, n_grid))
    u = rng.standard_normal(n_samples)
    v = rng.standard_normal(n_samples)
    z = rng.standard_normal((2, n_samples))
    top = n_grid - 1
    for k in range(top, -1, -1):            # from the top (where the descent starts) down
        if k < top:
            xu = step_m / lengths.length_u_m[k]
            xv = step_m / lengths.length_v_m[k]
            au, av = math.exp(-xu), math.exp(-xv)
            u = au * u + math.sqrt(1.0 - au * au) * rng.standard_normal(n_samples)
            v = av * v + math.sqrt(1.0 - av * av) * rng.standard_normal(n_samples)
            x = step_m / lengths.length_w_m[k]
            ex = math.exp(-x)
            phi = ex * np.array([[1.0 + x, x], [-x, 1.0 - x]])
            q = np.eye(2) - phi @ phi.T
            chol = np.linalg.cholesky(q + 1e-15 * np.eye(2))
            z = phi @ z + chol @ rng.standard_normal((2, n_samples))
        out[:, 0, k] = u
        out[:, 1, k] = v
        out[:, 2, k] = 0.5 * z[0] + 0.5 * math.sqrt(3.0) * z[1]
    return out


def dryden_field(wind: WindProfile, top_m: float, rng: np.random.Generator, *,
                 n_samples: int = 1, step_m: float = 1.0,
                 w20_m_s: float | None = None) -> PerturbationField:
    """Dryden turbulence (NED components) from the ground to ``top_m``, one field per sample.

    The u component lies along the local mean wind (north when calm), v to its right, w down.

    Parameters
    ----------
    wind : WindProfile
        Mean wind, for the local direction and (unless given) W20.
    top_m : float
        Highest altitude of the grid [m].
    rng : numpy.random.Generator
        Source of the white noise (fixed seed for reproducible fields).
    n_samples : int, default: 1
        Independent fields.
    step_m : float, default: 1.0
        Grid step [m].
    w20_m_s : float, optional
        Wind at 20 ft [m/s]; by default the profile's speed at 6.1 m.
    """
    check_positive("dryden_field", "top_m", top_m, unit="m")
    check_positive("dryden_field", "step_m", step_m, unit="m")
    n_grid = math.ceil(top_m / step_m) + 1
    h = np.arange(n_grid) * step_m
    w20 = float(wind.speed_m_s(W20_HEIGHT_M)) if w20_m_s is None else w20_m_s
    scales = dryden_low_altitude(h, w20)
    unit = _unit_dryden_paths(n_samples, scales, step_m, rng)
    wn, we = wind.velocity(h)
    speed = np.hypot(wn, we)
    cos_d = np.where(speed > 1e-9, wn / np.maximum(speed, 1e-300), 1.0)
    sin_d = np.where(speed > 1e-9, we / np.maximum(speed, 1e-300), 0.0)
    gu = unit[:, 0] * scales.sigma_u_m_s
    gv = unit[:, 1] * scales.sigma_v_m_s
    values = np.empty((n_samples, 3, n_grid))
    values[:, 0] = gu * cos_d - gv * sin_d
    values[:, 1] = gu * sin_d + gv * cos_d
    values[:, 2] = unit[:, 2] * scales.sigma_w_m_s
    return PerturbationField(step_m=step_m, values=values)
