"""GPS lines (NMEA 0183 or CSV) into time-stamped fixes, one line at a time.

:class:`GpsDecoder` classifies every line (:data:`LINE_STATUSES`) so the loop can count and
log it. A *fix* needs a time, a position and an altitude: GGA gives them, RMC gives the date
(GGA has only the time of day), speed and course over ground. GSA gives the fix type: while
the latest GSA says "no fix" or "2-D fix" (the altitude is held, not measured), GGAs are
invalid fixes. GSA carries no time; receivers send it once per epoch, before or after the
GGA, so a drop to 2-D is seen at the latest one epoch late. CSV lines carry the full time
stamp themselves.
"""

from __future__ import annotations

import csv
import datetime as _dt
import math
from dataclasses import dataclass

from ._timefmt import parse_time
from .nmea import (
    VALID_GGA_QUALITIES,
    GgaSentence,
    GsaSentence,
    NmeaError,
    RmcSentence,
    parse_sentence,
)

__all__ = ["CSV_COLUMNS", "LINE_STATUSES", "DecodedLine", "GpsDecoder", "GpsFix"]

#: What a line was: ``fix`` (a usable fix), ``invalid_fix`` (a fix-bearing line whose
#: content is unusable: no satellite fix, NaN, out of range; the loop answers NO-GO),
#: ``aux`` (a good line without a fix: RMC, CSV header), ``garbage``, ``checksum``,
#: ``unsupported`` (a good NMEA sentence of another type), ``malformed`` (an RMC or CSV row
#: with bad fields), ``empty``.
LINE_STATUSES = ("fix", "invalid_fix", "aux", "garbage", "checksum", "unsupported",
                 "malformed", "empty")
#: Canonical CSV column -> accepted header names (case-insensitive). Without a header the
#: order is ``time, lat_deg, lon_deg, alt_msl_m``.
CSV_COLUMNS: dict[str, tuple[str, ...]] = {
    "time": ("time", "time_utc", "timestamp", "utc", "time_s"),
    "lat_deg": ("lat_deg", "lat", "latitude", "latitude_deg"),
    "lon_deg": ("lon_deg", "lon", "lng", "longitude", "longitude_deg"),
    "alt_msl_m": ("alt_msl_m", "alt_m", "alt", "altitude_m", "altitude", "altitude_msl_m",
                  "height_msl_m"),
    "hdop": ("hdop",),
    "satellites": ("satellites", "sats", "num_sats"),
    "quality": ("quality", "fix_quality"),
    "geoid_separation_m": ("geoid_separation_m",),
}
_DEFAULT_CSV = ("time", "lat_deg", "lon_deg", "alt_msl_m")
_DAY_S = 86400.0
#: Fewest satellites for a three-dimensional fix (four unknowns: position and clock).
MIN_SATELLITES_3D = 4


@dataclass(frozen=True, kw_only=True, slots=True)
class GpsFix:
    """One GPS fix.

    Parameters
    ----------
    time_s : float
        UTC time of the fix (POSIX) [s].
    lat_rad, lon_rad : float
        Geodetic latitude and longitude [rad].
    altitude_msl_m : float
        Altitude above mean sea level [m].
    quality : int, default: 1
        GGA fix quality (1 for CSV fixes without a quality column).
    satellites : int or None
        Satellites used.
    hdop : float or None
        Horizontal dilution of precision [-].
    speed_m_s, course_rad : float or None
        RMC speed [m/s] and course over ground [rad] of the same epoch, when received.
    geoid_separation_m : float or None
        Geoid above ellipsoid [m] (GGA).
    """

    time_s: float
    lat_rad: float
    lon_rad: float
    altitude_msl_m: float
    quality: int = 1
    satellites: int | None = None
    hdop: float | None = None
    speed_m_s: float | None = None
    course_rad: float | None = None
    geoid_separation_m: float | None = None


@dataclass(frozen=True, kw_only=True, slots=True)
class DecodedLine:
    """The verdict on one GPS line: status (:data:`LINE_STATUSES`), message, fix if any,
    and the line's time stamp (UTC POSIX seconds) when it has one.

    Parameters
    ----------
    status : str
        What the line was, one of :data:`LINE_STATUSES` (``"fix"``, ``"invalid_fix"``,
        ``"aux"``, ``"garbage"``, ...).
    message : str, default: ""
        Short description: the sentence type (``"GGA"``, ``"RMC"``, ``"CSV"``) or why the
        line was not usable.
    fix : GpsFix or None, default: None
        The decoded fix; set only when ``status`` is ``"fix"``.
    time_s : float or None, default: None
        UTC time stamp of the line (POSIX) [s], when the line carries one (also for
        ``invalid_fix`` lines and RMC sentences).
    """

    status: str
    message: str = ""
    fix: GpsFix | None = None
    time_s: float | None = None


def _finite(*values: float | None) -> bool:
    return all(v is None or math.isfinite(v) for v in values)


class GpsDecoder:
    """Stateful decoder: remembers the date (from RMC), the last RMC and the CSV header.

    Parameters
    ----------
    fallback_date : datetime.date or None
        UTC date for GGA sentences that arrive before any RMC (None: today's UTC date
        from the system clock, taken when needed).
    """

    def __init__(self, *, fallback_date: _dt.date | None = None) -> None:
        self._date: _dt.date | None = None
        self._fallback = fallback_date
        self._date_tod = 0.0
        self._fallback_tod: float | None = None
        self._last_rmc: RmcSentence | None = None
        self._last_gsa: GsaSentence | None = None
        self._csv_columns: dict[str, int] | None = None

    # -- NMEA -----------------------------------------------------------------------------
    def _absolute(self, time_of_day_s: float) -> float:
        """UTC POSIX time of a time of day: the date of the last RMC (or the fallback),
        moved by a day when the time of day is more than 12 h from the reference epoch
        (midnight roll-over between the RMC and this sentence)."""
        if self._date is not None:
            date, ref = self._date, self._date_tod
        else:
            date = self._fallback or _dt.datetime.now(_dt.UTC).date()
            if self._fallback_tod is None:
                self._fallback_tod = time_of_day_s
            ref = self._fallback_tod
        midnight = _dt.datetime(date.year, date.month, date.day, tzinfo=_dt.UTC).timestamp()
        t = midnight + time_of_day_s
        if time_of_day_s < ref - _DAY_S / 2:
            t += _DAY_S
        elif time_of_day_s > ref + _DAY_S / 2:
            t -= _DAY_S
        return t

    def _nmea(self, line: str) -> DecodedLine:
        try:
            s = parse_sentence(line)
        except NmeaError as err:
            if err.kind == "malformed" and err.sentence_type == "GGA":
                return DecodedLine(status="invalid_fix", message=str(err))
            return DecodedLine(status=err.kind, message=str(err))
        if isinstance(s, GsaSentence):
            self._last_gsa = s
            kind = {1: "no fix", 2: "2-D fix", 3: "3-D fix", None: "fix type empty"}
            return DecodedLine(status="aux", message=f"GSA ({kind[s.fix_type]})")
        if isinstance(s, RmcSentence):
            if s.date is not None:
                self._date, self._date_tod = s.date, s.time_of_day_s
            self._last_rmc = s
            t = self._absolute(s.time_of_day_s)
            return DecodedLine(status="aux", message="RMC" + ("" if s.valid else " (void)"),
                               time_s=t)
        return self._gga(s)

    def _gga(self, s: GgaSentence) -> DecodedLine:
        t = self._absolute(s.time_of_day_s)
        rmc = self._last_rmc
        same_epoch = rmc is not None and abs(rmc.time_of_day_s - s.time_of_day_s) < 1e-3
        problems = []
        if s.quality not in VALID_GGA_QUALITIES:
            problems.append(f"fix quality {s.quality} is not a measured fix")
        if s.lat_rad is None or s.lon_rad is None or s.altitude_msl_m is None:
            problems.append("position or altitude field empty")
        if s.satellites is not None and s.satellites < MIN_SATELLITES_3D:
            problems.append(f"{s.satellites} satellites < {MIN_SATELLITES_3D} for a 3-D fix")
        if same_epoch and not rmc.valid:
            problems.append("RMC of the same epoch says void")
        gsa = self._last_gsa
        if gsa is not None and gsa.fix_type in (1, 2):
            what = "no fix" if gsa.fix_type == 1 else "a 2-D fix"
            problems.append(f"the latest GSA reports {what} (altitude not measured)")
        if problems:
            return DecodedLine(status="invalid_fix", message="GGA: " + "; ".join(problems),
                               time_s=t)
        fix = GpsFix(time_s=t, lat_rad=s.lat_rad, lon_rad=s.lon_rad,
                     altitude_msl_m=s.altitude_msl_m, quality=s.quality,
                     satellites=s.satellites, hdop=s.hdop,
                     speed_m_s=rmc.speed_m_s if same_epoch else None,
                     course_rad=rmc.course_rad if same_epoch else None,
                     geoid_separation_m=s.geoid_separation_m)
        return DecodedLine(status="fix", message="GGA", fix=fix, time_s=t)

    # -- CSV ------------------------------------------------------------------------------
    def _csv_header(self, row: list[str]) -> dict[str, int] | None:
        low = [c.strip().lower() for c in row]
        cols: dict[str, int] = {}
        for key, names in CSV_COLUMNS.items():
            for n in names:
                if n in low:
                    cols[key] = low.index(n)
                    break
        return cols if all(k in cols for k in _DEFAULT_CSV) else None

    def _csv(self, line: str) -> DecodedLine:
        row = next(csv.reader([line.strip()]))
        header = self._csv_header(row)
        if header is not None:
            self._csv_columns = header
            return DecodedLine(status="aux", message="CSV header")
        cols = self._csv_columns or {k: i for i, k in enumerate(_DEFAULT_CSV)}
        if len(row) < max(cols.values()) + 1:
            return DecodedLine(status="garbage" if len(row) < 3 else "malformed",
                               message=f"CSV row has {len(row)} fields, expected "
                                       f"{max(cols.values()) + 1}")
        try:
            t = parse_time(row[cols["time"]])
        except ValueError as err:
            return DecodedLine(status="garbage", message=f"CSV row: {err}")
        try:
            lat, lon, alt = (float(row[cols[k]]) for k in ("lat_deg", "lon_deg", "alt_msl_m"))
            opt = {k: (row[cols[k]].strip() if k in cols else "")
                   for k in ("hdop", "satellites", "quality", "geoid_separation_m")}
            hdop = float(opt["hdop"]) if opt["hdop"] else None
            sats = int(opt["satellites"]) if opt["satellites"] else None
            quality = int(opt["quality"]) if opt["quality"] else 1
            sep = float(opt["geoid_separation_m"]) if opt["geoid_separation_m"] else None
        except ValueError as err:
            return DecodedLine(status="invalid_fix", message=f"CSV fix: {err}", time_s=t)
        problems = []
        if not _finite(lat, lon, alt, hdop, sep):
            problems.append(f"not finite (lat {lat}, lon {lon}, alt {alt})")
        elif not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 360.0):
            problems.append(f"latitude {lat} or longitude {lon} out of range (deg)")
        if quality not in VALID_GGA_QUALITIES:
            problems.append(f"fix quality {quality} is not a measured fix")
        if sats is not None and sats < MIN_SATELLITES_3D:
            problems.append(f"{sats} satellites < {MIN_SATELLITES_3D} for a 3-D fix")
        if problems:
            return DecodedLine(status="invalid_fix", message="CSV fix: " + "; ".join(problems),
                               time_s=t)
        fix = GpsFix(time_s=t, lat_rad=math.radians(lat), lon_rad=math.radians(lon),
                     altitude_msl_m=alt, quality=quality, satellites=sats, hdop=hdop,
                     geoid_separation_m=sep)
        return DecodedLine(status="fix", message="CSV", fix=fix, time_s=t)

    # -- public ---------------------------------------------------------------------------
    def decode(self, line: str) -> DecodedLine:
        """Classify and decode one line (NMEA when it starts with ``$``, else CSV)."""
        text = line.strip()
        if not text:
            return DecodedLine(status="empty")
        if text.startswith("$"):
            return self._nmea(text)
        if text.startswith("#"):
            return DecodedLine(status="aux", message="comment")
        if any(not (32 <= ord(c) <= 126) for c in text) or "," not in text:
            return DecodedLine(status="garbage", message=f"neither NMEA nor CSV: "
                                                         f"{text[:40]!r}")
        return self._csv(text)
