"""Wind profiles (north/east interpolation, log law near the ground) and Dryden turbulence.

Conventions (DESIGN.md): a profile lists altitude above ground, speed and the direction the
wind blows *from* (clockwise from true north). The profile stores north/east components; it
interpolates them linearly between levels (never speed and direction), uses the neutral
logarithmic law ``W(h) = W(h1) ln(h/z0) / ln(h1/z0)`` below the lowest level h1 (zero below
the roughness length z0) and holds the top level above the highest one. This is the one wind
profile of parafsi (``predict``, ``plan``, ``watch``, the demo); the ground station adds only
what is live (re-reading a file on change, layer streams, expiry).

Plausibility (documented limits, :data:`MAX_WIND_ALTITUDE_M`, :data:`MAX_WIND_SPEED_M_S`): a
level above 50 km or a wind faster than 150 m/s is refused; such values are "missing"
sentinels (99999, 1e12) or unit mistakes, never a measured wind. Coverage
(:meth:`WindProfile.coverage`): a release needs levels close around its height; the gap
between the levels that bracket it (the ground counts as a level) is bounded
(:data:`MAX_LEVEL_GAP_M`), and the release may lie at most
:data:`MAX_EXTRAPOLATION_M` above the highest level.

Files (:func:`read_wind_file`, :func:`read_profile_text`, registry :data:`PROFILE_READERS`):
CSV with a header (``#`` comments) or a JSON object of columns (optionally under
``"levels"``); an altitude column and either speed + direction (where the wind blows *from*,
degrees clockwise from true north) or north + east components, under the column names of
:data:`WIND_COLUMN_ALIASES`; errors name the file and the line.

Turbulence follows the MIL-F-8785C low-altitude Dryden model (formulas in feet, converted
here once): ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2``, ``sigma_w = 0.1 W20``,
``sigma_u / sigma_w = sigma_v / sigma_w = 1 / (0.177 + 0.000823 h)^0.4`` with h and the
lengths in ft and W20 the wind speed at 20 ft. It is generated as a frozen field along the
descent path (path length = altitude lost), which suits a system that falls mostly vertically
through slowly drifting air better than Taylor's frozen-time hypothesis at the air speed.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError, ReadError
from .._validation import check_nonnegative, check_positive

__all__ = [
    "FOOT_M",
    "KNOT_M_S",
    "MAX_EXTRAPOLATION_M",
    "MAX_LEVEL_GAP_M",
    "MAX_WIND_ALTITUDE_M",
    "MAX_WIND_SPEED_M_S",
    "PROFILE_READERS",
    "ROUGHNESS_LENGTH_M",
    "WIND_COLUMN_ALIASES",
    "DrydenScales",
    "PerturbationField",
    "WindCoverage",
    "WindProfile",
    "dryden_field",
    "dryden_low_altitude",
    "pick_column",
    "read_profile_text",
    "read_wind_csv",
    "read_wind_file",
    "row_components",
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
#: Columns of a wind CSV file (docs/formats.md, "Wind profile"): the canonical names.
WIND_COLUMNS = ("altitude_agl_m", "speed_m_s", "direction_deg")
#: Roughness length z0 of the log law below the lowest level [m]: open flat terrain, WMO-No. 8
#: (2018) Annex 5 (Davenport-Wieringa class "open").
ROUGHNESS_LENGTH_M = 0.03
#: Highest wind level accepted above ground [m]: 50 km, the stratopause; radiosondes burst at
#: 30-35 km and no parachute release is planned above that. Larger values are sentinels
#: ("99999") or unit mistakes (feet, centimetres).
MAX_WIND_ALTITUDE_M = 50_000.0
#: Fastest wind accepted [m/s]: 150 m/s, above the strongest jet-stream winds measured
#: (about 110 m/s) and the record surface gust (113 m/s, Barrow Island 1996, WMO archive).
MAX_WIND_SPEED_M_S = 150.0
#: Largest gap between the two levels that bracket the release height [m] (the ground counts
#: as a level). 500 m keeps the boundary-layer spacing of radiosonde and lidar/sodar profiles
#: (5-100 m) and of forecast model levels in the lowest kilometre (100-400 m), and refuses a
#: profile whose wind at the release height is an interpolation over kilometres.
MAX_LEVEL_GAP_M = 500.0
#: How far a release may lie above the highest level, whose value is held above it [m].
MAX_EXTRAPOLATION_M = 50.0
#: Accepted column names (lower case) of wind files and layer streams, by meaning.
WIND_COLUMN_ALIASES: Mapping[str, tuple[str, ...]] = MappingProxyType({
    "altitude": ("altitude_agl_m", "altitude_m", "height_m", "height_agl_m", "alt_m",
                 "altitude", "height", "alt", "z_m"),
    "speed": ("speed_m_s", "wind_speed_m_s", "speed", "wind_speed"),
    "direction": ("direction_deg", "direction_from_deg", "wind_direction_deg", "direction",
                  "wind_direction", "dir_deg"),
    "north": ("north_m_s", "wind_north_m_s", "v_north_m_s", "v_m_s"),
    "east": ("east_m_s", "wind_east_m_s", "v_east_m_s", "u_m_s"),
    "time": ("time", "time_utc", "timestamp", "utc", "time_s"),
})


@dataclass(frozen=True, kw_only=True, slots=True)
class WindCoverage:
    """Whether a profile covers a release height (:meth:`WindProfile.coverage`).

    Parameters
    ----------
    ok : bool
        True when the profile may be used for a release at this height.
    code : str
        ``"ok"``, ``"wind_coverage"`` (release too far above the highest level) or
        ``"wind_gap"`` (the levels around the release height are too far apart).
    reason : str
        One sentence with the numbers.
    below_m, above_m : float
        The levels that bracket the release height [m] (0 = the ground; ``above_m`` is the
        top level when the release is above it).
    """

    ok: bool
    code: str
    reason: str
    below_m: float
    above_m: float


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
    source : str, default: ""
        Where the profile came from (file name, stream), for logs.
    version : int, default: 0
        Incremented by live sources each time the profile changes.
    time_s : float or None, default: None
        Time of the newest measurement (POSIX UTC) [s], when known.

    Levels above :data:`MAX_WIND_ALTITUDE_M` and winds faster than :data:`MAX_WIND_SPEED_M_S`
    are refused (ParameterError naming the level).

    Examples
    --------
    >>> w = WindProfile.from_speed_direction([10.0, 100.0], [5.0, 5.0], [0.0, 0.0])
    >>> [round(float(c), 6) for c in w.velocity(50.0)]   # from the north: toward south
    [-5.0, 0.0]
    """

    altitude_m: NDArray[np.float64]
    north_m_s: NDArray[np.float64]
    east_m_s: NDArray[np.float64]
    roughness_length_m: float = ROUGHNESS_LENGTH_M
    source: str = field(default="", compare=False)
    version: int = field(default=0, compare=False)
    time_s: float | None = field(default=None, compare=False)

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
        if h[-1] > MAX_WIND_ALTITUDE_M:
            k = int(np.argmax(h > MAX_WIND_ALTITUDE_M))
            raise ParameterError(
                f"WindProfile: level {k + 1} at {h[k]:g} m is above the highest plausible "
                f"wind level, {MAX_WIND_ALTITUDE_M:g} m above ground (a 'missing' sentinel "
                "such as 99999, or a unit mistake?).")
        speed = np.hypot(n, e)
        if np.any(speed > MAX_WIND_SPEED_M_S):
            k = int(np.argmax(speed > MAX_WIND_SPEED_M_S))
            raise ParameterError(
                f"WindProfile: the wind at level {k + 1} ({h[k]:g} m) is {speed[k]:g} m/s, "
                f"faster than the plausible limit of {MAX_WIND_SPEED_M_S:g} m/s.")
        check_positive("WindProfile", "roughness_length_m", self.roughness_length_m, unit="m")
        for name, arr in (("altitude_m", h), ("north_m_s", n), ("east_m_s", e)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def from_speed_direction(cls, altitude_m: ArrayLike, speed_m_s: ArrayLike,
                             direction_from_rad: ArrayLike, **kw) -> WindProfile:
        """Build from speed [m/s] and the direction the wind blows from [rad, clockwise
        from north]: ``W_N = -S cos(dir)``, ``W_E = -S sin(dir)``; ``kw``: the other
        fields (``roughness_length_m``, ``source``, ``version``, ``time_s``)."""
        s = np.asarray(speed_m_s, float)
        d = np.asarray(direction_from_rad, float)
        if np.any(s < 0.0):
            raise ParameterError(f"WindProfile: speeds must be >= 0 m/s. Got {s.tolist()}.")
        return cls(altitude_m=np.asarray(altitude_m, float), north_m_s=-s * np.cos(d),
                   east_m_s=-s * np.sin(d), **kw)

    @property
    def top_m(self) -> float:
        """Highest level [m]."""
        return float(self.altitude_m[-1])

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

    def integral(self, height_m: float) -> tuple[float, float]:
        """Exact integral of the north/east wind from the ground to ``height_m`` [m^2/s].

        Piecewise-linear between levels (trapezoids are exact), the log law below the
        lowest level h1 in closed form (integral of ln(z/z0) from z0 to h is
        h ln(h/z0) - h + z0) and the held top value above the highest level.
        """
        h = float(height_m)
        if h <= 0.0:
            return 0.0, 0.0
        zs, ns, es = self.altitude_m, self.north_m_s, self.east_m_s
        total = np.zeros(2)
        z0, h1 = self.roughness_length_m, zs[0]
        lo_level = 0.0
        if h1 > z0:
            top = min(h, h1)
            if top > z0:
                log_part = (top * math.log(top / z0) - top + z0) / math.log(h1 / z0)
                total += log_part * np.array([ns[0], es[0]])
            lo_level = h1
        if h > lo_level:
            knots = np.concatenate([zs[(zs > lo_level) & (zs < h)], [h]])
            lo = np.concatenate([[lo_level], knots[:-1]])
            vn_lo, ve_lo = self.velocity(lo)
            vn_hi, ve_hi = self.velocity(knots)
            dz = knots - lo
            total += np.array([np.sum(0.5 * (vn_lo + vn_hi) * dz),
                               np.sum(0.5 * (ve_lo + ve_hi) * dz)])
        return float(total[0]), float(total[1])

    def coverage(self, height_m: float, *, max_gap_m: float = MAX_LEVEL_GAP_M,
                 max_extrapolation_m: float = MAX_EXTRAPOLATION_M) -> WindCoverage:
        """Whether the levels cover a release at ``height_m`` above ground.

        The release may lie at most ``max_extrapolation_m`` above the highest level, and
        the two levels that bracket it (the ground, at 0 m, counts as the level below the
        lowest one) may be at most ``max_gap_m`` apart: a wind interpolated over a larger
        gap is a guess, not a measurement.

        Parameters
        ----------
        height_m : float
            Release height above ground [m].
        max_gap_m : float, default: MAX_LEVEL_GAP_M
            Largest gap between the bracketing levels [m].
        max_extrapolation_m : float, default: MAX_EXTRAPOLATION_M
            Largest height of the release above the highest level [m].

        Returns
        -------
        WindCoverage
        """
        h = float(height_m)
        check_positive("WindProfile.coverage", "max_gap_m", max_gap_m, unit="m")
        check_nonnegative("WindProfile.coverage", "max_extrapolation_m", max_extrapolation_m,
                          unit="m")
        levels = self.altitude_m
        top = float(levels[-1])
        if not math.isfinite(h):
            return WindCoverage(ok=False, code="wind_coverage", below_m=math.nan,
                                above_m=math.nan,
                                reason=f"release height {h} m is not finite")
        if h > top:
            ok = h <= top + max_extrapolation_m
            return WindCoverage(
                ok=ok, code="ok" if ok else "wind_coverage", below_m=top, above_m=top,
                reason=(f"release height {h:.0f} m is within {max_extrapolation_m:g} m of the "
                        f"highest wind level ({top:g} m)") if ok else
                       (f"release height {h:.0f} m is more than {max_extrapolation_m:g} m above "
                        f"the highest wind level ({top:g} m)"))
        k = int(np.searchsorted(levels, h, side="left"))       # levels[k] >= h
        above = float(levels[k])
        below = 0.0 if k == 0 else float(levels[k - 1])
        if above == h:
            below = above
        gap = above - below
        if gap > max_gap_m:
            return WindCoverage(
                ok=False, code="wind_gap", below_m=below, above_m=above,
                reason=(f"release height {h:.0f} m lies between wind levels {below:g} m and "
                        f"{above:g} m, {gap:g} m apart (more than {max_gap_m:g} m): the "
                        "wind there is not measured"))
        return WindCoverage(ok=True, code="ok", below_m=below, above_m=above,
                            reason=(f"release height {h:.0f} m lies between wind levels "
                                    f"{below:g} m and {above:g} m"))

    def describe(self) -> dict:
        """Plain-dict summary for logs."""
        return {"source": self.source, "version": self.version,
                "levels": int(self.altitude_m.size), "top_m": self.top_m,
                "time_s": self.time_s}

    def kernel_arrays(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(altitudes (L,), components (2, L))`` as contiguous arrays for the kernels."""
        return (np.ascontiguousarray(self.altitude_m),
                np.ascontiguousarray(np.stack([self.north_m_s, self.east_m_s])))


def pick_column(header: Sequence[str], meaning: str) -> int | None:
    """Index of the first column of ``header`` named as one of ``meaning``'s aliases.

    Parameters
    ----------
    header : sequence of str
        Column names (compared stripped and lower case).
    meaning : str
        A key of :data:`WIND_COLUMN_ALIASES` (``"altitude"``, ``"speed"``, ...).

    Returns
    -------
    int or None
    """
    low = [h.strip().lower() for h in header]
    for name in WIND_COLUMN_ALIASES[meaning]:
        if name in low:
            return low.index(name)
    return None


def _wind_header_error(source: str, where: str, header: Sequence[str]) -> ReadError:
    a = WIND_COLUMN_ALIASES
    return ReadError(
        f"Wind profile {source!r}{where}: header {list(header)} needs an altitude column "
        f"({a['altitude'][0]}) and either {a['speed'][0]} + {a['direction'][0]} (direction "
        f"the wind blows from, degrees clockwise from true north) or {a['north'][0]} + "
        f"{a['east'][0]}.")


def row_components(header: Sequence[str], row: Sequence[str]) -> tuple[float, float, float]:
    """``(altitude_m, north_m_s, east_m_s)`` of one row of a wind table.

    Speed + direction (where the wind blows from, degrees clockwise from true north) give
    ``north = -speed cos(dir)``, ``east = -speed sin(dir)``; north + east are taken as they
    are; speed + direction win when both are present.

    Parameters
    ----------
    header : sequence of str
        Column names (:data:`WIND_COLUMN_ALIASES`).
    row : sequence of str
        The row's cells.

    Returns
    -------
    tuple of float

    Raises
    ------
    ValueError
        A missing column, a non-numeric cell, a negative speed or a non-finite value.
    """
    ia = pick_column(header, "altitude")
    isp, idr = pick_column(header, "speed"), pick_column(header, "direction")
    inn, iee = pick_column(header, "north"), pick_column(header, "east")
    if ia is None:
        raise ValueError("no altitude column")
    z = float(row[ia])
    if isp is not None and idr is not None:
        s = float(row[isp])
        if s < 0:
            raise ValueError(f"negative speed {s:g} m/s")
        d = math.radians(float(row[idr]))
        n, e = -s * math.cos(d), -s * math.sin(d)
    elif inn is not None and iee is not None:
        n, e = float(row[inn]), float(row[iee])
    else:
        raise ValueError("needs speed + direction or north + east columns")
    if not all(math.isfinite(v) for v in (z, n, e)):
        raise ValueError(f"altitude {z} m and wind ({n}, {e}) m/s must be finite")
    return z, float(n), float(e)


def _profile_from_rows(header: Sequence[str], rows: Sequence[tuple[str, Sequence[str]]],
                       source: str, roughness_length_m: float) -> WindProfile:
    if pick_column(header, "altitude") is None or not (
            (pick_column(header, "speed") is not None
             and pick_column(header, "direction") is not None)
            or (pick_column(header, "north") is not None
                and pick_column(header, "east") is not None)):
        raise _wind_header_error(source, "", header)
    values = []
    for where, row in rows:
        try:
            z, n, e = row_components(header, row)
        except (ValueError, IndexError) as err:
            raise ReadError(f"Wind profile {source!r} {where}: {list(row)} is not a valid "
                            f"level ({err}).") from err
        if not 0.0 <= z <= MAX_WIND_ALTITUDE_M:
            raise ReadError(f"Wind profile {source!r} {where}: altitude {z:g} m is outside "
                            f"[0, {MAX_WIND_ALTITUDE_M:g}] m above ground (a 'missing' "
                            "sentinel such as 99999, or a unit mistake?).")
        if math.hypot(n, e) > MAX_WIND_SPEED_M_S:
            raise ReadError(f"Wind profile {source!r} {where}: wind speed "
                            f"{math.hypot(n, e):g} m/s is above the plausible limit of "
                            f"{MAX_WIND_SPEED_M_S:g} m/s.")
        values.append((z, n, e))
    if not values:
        raise ReadError(f"Wind profile {source!r} has a header but no levels.")
    arr = np.array(values)
    arr = arr[np.argsort(arr[:, 0], kind="stable")]
    try:
        return WindProfile(altitude_m=arr[:, 0], north_m_s=arr[:, 1], east_m_s=arr[:, 2],
                           roughness_length_m=roughness_length_m, source=source)
    except ParameterError as err:
        raise ReadError(f"Wind profile {source!r}: {err}") from err


def _read_csv_profile(text: str, source: str, roughness_length_m: float) -> WindProfile:
    numbered = [(i + 1, ln) for i, ln in enumerate(text.splitlines())
                if ln.strip() and not ln.lstrip().startswith("#")]
    if not numbered:
        raise ReadError(f"Wind profile {source!r} is empty; expected a header "
                        f"{','.join(WIND_COLUMNS)} and at least one row.")
    parsed = [(n, row) for n, row in zip(
        (n for n, _ in numbered), csv.reader(io.StringIO("\n".join(ln for _, ln in numbered))),
        strict=True)]
    header = [c.strip() for c in parsed[0][1]]
    return _profile_from_rows(header, [(f"line {n}", row) for n, row in parsed[1:]], source,
                              roughness_length_m)


def _read_json_profile(text: str, source: str, roughness_length_m: float) -> WindProfile:
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as err:
        raise ReadError(f"Wind profile {source!r} is not valid JSON: {err}.") from err
    cols = obj.get("levels", obj) if isinstance(obj, dict) else None
    if not isinstance(cols, dict):
        raise ReadError(f"Wind profile {source!r}: expected a JSON object of columns "
                        "(optionally under \"levels\").")
    header = list(cols)
    try:
        length = {len(v) for v in cols.values()}
    except TypeError as err:
        raise ReadError(f"Wind profile {source!r}: every column must be a list.") from err
    if len(length) != 1:
        raise ReadError(f"Wind profile {source!r}: columns have different lengths {length}.")
    rows = [(f"level {i + 1}", [str(cols[h][i]) for h in header])
            for i in range(length.pop())]
    return _profile_from_rows(header, rows, source, roughness_length_m)


#: File suffix -> reader(text, source, roughness_length_m) of a wind profile.
PROFILE_READERS: Mapping[str, Callable[[str, str, float], WindProfile]] = MappingProxyType({
    ".csv": _read_csv_profile,
    ".txt": _read_csv_profile,
    ".json": _read_json_profile,
})


def read_profile_text(text: str, *, source: str, suffix: str = ".csv",
                      roughness_length_m: float = ROUGHNESS_LENGTH_M) -> WindProfile:
    """Parse a wind profile file's text (format chosen by ``suffix``, :data:`PROFILE_READERS`).

    Parameters
    ----------
    text : str
        Content of the file: CSV with a header row (``#`` comment lines and blank lines
        skipped), or a JSON object of columns (optionally under ``"levels"``).
    source : str
        Name of the profile for error messages and the profile's ``source``.
    suffix : str, default: ".csv"
        File suffix choosing the reader (case-insensitive): ``.csv``, ``.txt`` or ``.json``.
    roughness_length_m : float, default: 0.03
        z0 of the log law below the lowest level [m].

    Returns
    -------
    WindProfile
        Levels sorted by altitude, version 0.

    Raises
    ------
    ReadError
        For an unknown suffix, missing columns, a bad cell (with its line), implausible
        levels or an invalid profile.
    """
    reader = PROFILE_READERS.get(suffix.lower())
    if reader is None:
        raise ReadError(f"Unknown wind profile format {suffix!r} for {source!r}. Choose one "
                        f"of: {', '.join(sorted(PROFILE_READERS))}.")
    return reader(text, source, roughness_length_m)


def read_wind_file(path: str | os.PathLike, *,
                   roughness_length_m: float = ROUGHNESS_LENGTH_M) -> WindProfile:
    """Read a wind profile file (CSV, TXT or JSON by suffix; see :func:`read_profile_text`).

    The direction is where the wind blows *from*, degrees clockwise from true north.

    Parameters
    ----------
    path : path
        The file; rows may come in any altitude order (they are sorted).
    roughness_length_m : float, default: 0.03
        z0 of the log law below the lowest level [m] (see :class:`WindProfile`).

    Raises
    ------
    ReadError
        The file is unreadable or not UTF-8, lacks a column, has a non-numeric cell or an
        invalid profile (e.g. a repeated altitude, a negative speed, a 99999 m level).
    """
    p = Path(path)
    from .._io import read_utf8

    text = read_utf8(p, "wind profile")
    suffix = p.suffix if p.suffix.lower() in PROFILE_READERS else ".csv"
    return read_profile_text(text, source=str(p), suffix=suffix,
                             roughness_length_m=roughness_length_m)


#: The former name of :func:`read_wind_file` (it reads JSON too).
read_wind_csv = read_wind_file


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
