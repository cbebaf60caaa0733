"""Live wind for the ground station: profile files re-read on change, streams of layers.

The wind model is :class:`parafsi.dynamics.WindProfile` (north/east components interpolated
linearly, the neutral log law below the lowest level, the top value held above the highest),
read by :func:`parafsi.dynamics.wind.read_profile_text` with the same column names,
formats and plausibility limits as ``parafsi predict``. This module adds only what is live:
a file re-read whenever its content changes (:class:`WindFileSource`), a profile assembled
from a stream of measured layers (:class:`LayerStream`) and the expiry of old layers.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .._exceptions import ReadError
from .._validation import check_nonnegative, check_positive
from ..dynamics.wind import (
    MAX_WIND_ALTITUDE_M,
    MAX_WIND_SPEED_M_S,
    PROFILE_READERS,
    ROUGHNESS_LENGTH_M,
    WindProfile,
    pick_column,
    read_profile_text,
    row_components,
)
from ._timefmt import parse_time

__all__ = [
    "PROFILE_READERS",
    "ROUGHNESS_LENGTH_M",
    "LayerStream",
    "WindFileSource",
    "WindLayer",
    "WindProfile",
    "parse_layer_line",
    "read_profile_text",
]


@dataclass(frozen=True, kw_only=True, slots=True)
class WindPoll:
    """Result of polling a wind source: the profile (None when unusable) and, when it
    changed, the event to log."""

    profile: WindProfile | None
    status: str                  # "ok" | "missing" | "unreadable" | "empty" | "expired"
    message: str
    changed: bool = False
    text: str | None = None      # the file content of a new version (logged once)
    sha256: str | None = None


class WindFileSource:
    """A wind profile file, re-read whenever its content changes.

    The file is read on every :meth:`poll` (a profile is a few hundred bytes) and parsed
    again only when its SHA-256 differs, so atomic replacements, in-place rewrites and
    coarse file-system timestamps are all seen. A missing or unreadable file makes the
    profile unusable (``profile is None``) until a readable file returns: the station never
    falls back silently to an older profile.

    Parameters
    ----------
    path : path-like
        Profile file (``.csv``, ``.txt`` or ``.json``, see :data:`PROFILE_READERS`).
    roughness_length_m : float, default: 0.03
        z0 of the log law below the lowest level [m].
    """

    def __init__(self, path: str | os.PathLike, *,
                 roughness_length_m: float = ROUGHNESS_LENGTH_M) -> None:
        self.path = Path(path)
        self.roughness_length_m = check_positive("WindFileSource", "roughness_length_m",
                                                 roughness_length_m, unit="m")
        self._sha: str | None = None
        self._profile: WindProfile | None = None
        self._status = "missing"
        self._message = "not read yet"
        self._version = 0

    @property
    def name(self) -> str:
        return f"file:{self.path.name}"

    def poll(self) -> WindPoll:
        """Read the file; return the current profile and whether it changed."""
        try:
            data = self.path.read_bytes()
        except FileNotFoundError:
            changed = self._status != "missing"
            self._sha, self._profile, self._status = None, None, "missing"
            self._message = f"wind profile file {self.path.name!r} is missing"
            return WindPoll(profile=None, status="missing", message=self._message,
                            changed=changed)
        except OSError as err:
            changed = self._status != "unreadable"
            self._sha, self._profile, self._status = None, None, "unreadable"
            self._message = f"wind profile file {self.path.name!r} cannot be read: {err}"
            return WindPoll(profile=None, status="unreadable", message=self._message,
                            changed=changed)
        sha = hashlib.sha256(data).hexdigest()
        if sha == self._sha:
            return WindPoll(profile=self._profile, status=self._status, message=self._message)
        self._sha = sha
        text = data.decode("utf-8", errors="replace")
        try:
            prof = read_profile_text(text, source=self.path.name, suffix=self.path.suffix,
                                     roughness_length_m=self.roughness_length_m)
        except ReadError as err:
            self._profile, self._status = None, "unreadable"
            self._message = f"wind profile unreadable: {err}"
        else:
            self._version += 1
            self._profile = WindProfile(altitude_m=prof.altitude_m, north_m_s=prof.north_m_s,
                                        east_m_s=prof.east_m_s, source=self.name,
                                        roughness_length_m=self.roughness_length_m,
                                        version=self._version)
            self._status = "ok"
            self._message = (f"{self.path.name} v{self._version}: {len(prof.altitude_m)} "
                             f"levels up to {prof.top_m:g} m")
        return WindPoll(profile=self._profile, status=self._status, message=self._message,
                        changed=True, text=text, sha256=sha)


# --------------------------------------------------------------------------------------------
# Streams of measured layers


@dataclass(frozen=True, kw_only=True, slots=True)
class WindLayer:
    """One measured wind layer.

    Parameters
    ----------
    time_s : float or None
        Measurement time (POSIX UTC) [s]; None: the arrival time is used.
    altitude_m : float
        Height above ground [m].
    north_m_s, east_m_s : float
        Wind components (direction of motion) [m/s].
    """

    time_s: float | None
    altitude_m: float
    north_m_s: float
    east_m_s: float


def parse_layer_line(line: str, header: Sequence[str] | None = None) -> WindLayer:
    """Parse one layer of a wind stream.

    Accepted: a JSON object with ``altitude_m`` and ``speed_m_s`` + ``direction_deg`` (or
    ``north_m_s`` + ``east_m_s``) and optionally ``time``; or a CSV row, either in the
    columns of ``header`` or, without a header, ``time, altitude_m, speed_m_s,
    direction_deg`` (``time`` ISO 8601 or POSIX seconds; may be empty).

    Parameters
    ----------
    line : str
        One line of the stream, JSON object or CSV row (surrounding white space ignored).
    header : sequence of str or None, default: None
        Column names of CSV rows (lower case, as returned by ``is_layer_header``); None for
        the default order above. Ignored for JSON lines, which name their own fields.

    Returns
    -------
    WindLayer
        The layer; ``time_s`` is None when the line has no time.

    Raises
    ------
    ReadError
        When the line is not a layer.
    """
    text = line.strip()
    if text.startswith("{"):
        try:
            obj = json.loads(text)
        except json.JSONDecodeError as err:
            raise ReadError(f"wind layer is not valid JSON: {err}") from err
        if not isinstance(obj, dict):
            raise ReadError(f"wind layer {text[:60]!r}: expected a JSON object")
        header = list(obj)
        row = [str(obj[k]) if obj[k] is not None else "" for k in header]
    else:
        row = next(csv.reader([text]))
        if header is None:
            header = ["time", "altitude_m", "speed_m_s", "direction_deg"]
    it = pick_column(header, "time")
    try:
        if len(row) != len(header):
            raise ValueError(f"{len(row)} fields for {len(header)} columns")
        z, n, e = row_components(header, row)
        t = parse_time(row[it]) if it is not None and row[it].strip() else None
    except ValueError as err:
        raise ReadError(f"wind layer {text[:60]!r}: {err}") from err
    if z < 0 or z > MAX_WIND_ALTITUDE_M or math.hypot(n, e) > MAX_WIND_SPEED_M_S:
        raise ReadError(f"wind layer {text[:60]!r}: altitude must be in [0, "
                        f"{MAX_WIND_ALTITUDE_M:g}] m and the speed at most "
                        f"{MAX_WIND_SPEED_M_S:g} m/s (plausibility limits)")
    return WindLayer(time_s=t, altitude_m=z, north_m_s=n, east_m_s=e)


def is_layer_header(line: str) -> list[str] | None:
    """The column names when ``line`` is a CSV header of a layer stream, else None."""
    row = [c.strip().lower() for c in next(csv.reader([line.strip()]), [])]
    if pick_column(row, "altitude") is not None and (
            (pick_column(row, "speed") is not None
             and pick_column(row, "direction") is not None)
            or (pick_column(row, "north") is not None
                and pick_column(row, "east") is not None)):
        return row
    return None


@dataclass(kw_only=True)
class LayerStream:
    """A wind profile assembled from a stream of measured layers.

    A new layer replaces every stored layer within ``merge_m`` of its altitude; layers older
    than ``max_age_s`` expire. The profile is the stored layers sorted by altitude.

    Parameters
    ----------
    max_age_s : float, default: 600.0
        Layers older than this are dropped [s]. Ten minutes is the usual refresh of sodar and
        wind-profiler averages (WMO-No. 8, 2018, vol. I ch. 5: 10-min wind averages).
    merge_m : float, default: 5.0
        Layers closer than this in altitude are the same layer [m].
    name : str, default: "stream"
        Source name for the log.
    roughness_length_m : float, default: 0.03
        z0 of the log law below the lowest layer [m].
    """

    max_age_s: float = 600.0
    merge_m: float = 5.0
    name: str = "stream"
    roughness_length_m: float = ROUGHNESS_LENGTH_M
    _layers: list[tuple[float, float, float, float]] = field(default_factory=list, init=False)
    _version: int = field(default=0, init=False)
    _profile: WindProfile | None = field(default=None, init=False)
    _expired_any: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        check_positive("LayerStream", "max_age_s", self.max_age_s, unit="s")
        check_nonnegative("LayerStream", "merge_m", self.merge_m, unit="m")
        check_positive("LayerStream", "roughness_length_m", self.roughness_length_m, unit="m")

    def add(self, layer: WindLayer, arrival_s: float) -> None:
        """Store one layer (timestamped at ``arrival_s`` [s] when it carries no time)."""
        t = layer.time_s if layer.time_s is not None else arrival_s
        self._layers = [x for x in self._layers if abs(x[1] - layer.altitude_m) > self.merge_m]
        self._layers.append((t, layer.altitude_m, layer.north_m_s, layer.east_m_s))
        self._layers.sort(key=lambda x: x[1])
        self._version += 1
        self._profile = None

    def poll(self, now_s: float) -> WindPoll:
        """The profile of the layers younger than ``max_age_s`` at ``now_s`` [s]."""
        keep = [x for x in self._layers if now_s - x[0] <= self.max_age_s]
        if len(keep) != len(self._layers):
            self._layers = keep
            self._version += 1
            self._profile = None
            self._expired_any = True
        if not self._layers:
            status = "expired" if self._expired_any else "empty"
            msg = (f"no wind layer younger than {self.max_age_s:g} s" if self._expired_any
                   else "no wind layer received yet")
            return WindPoll(profile=None, status=status, message=msg)
        changed = self._profile is None
        if changed:
            t, z, n, e = zip(*self._layers, strict=True)
            self._profile = WindProfile(altitude_m=z, north_m_s=n, east_m_s=e,
                                        roughness_length_m=self.roughness_length_m,
                                        source=self.name, version=self._version,
                                        time_s=max(t))
        p = self._profile
        return WindPoll(profile=p, status="ok", changed=changed,
                        message=f"{self.name} v{p.version}: {len(p.altitude_m)} layers up to "
                                f"{p.top_m:g} m")
