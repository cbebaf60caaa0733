"""NMEA 0183 sentences: checksum verification, GGA and RMC parsing, and writing.

A sentence is ``$<talker><type>,<field>,...*<hh>``: ``hh`` is the XOR of every character
between ``$`` and ``*`` as two hexadecimal digits (NMEA 0183 v4.11, section 5.2.1; also
gpsd's "NMEA Revealed", https://gpsd.gitlab.io/gpsd/NMEA.html). A sentence without a
checksum is rejected: the position of a release decision must never rest on an
unverified line.

Framing, checksum verification and the field layout of each sentence type are pynmea2's
(``pynmea2.parse(line, check=True)``, its GGA and RMC field tables); parafsi keeps on top of
it what a release decision needs: the fault classification (a line is ``garbage``, fails
its ``checksum``, is of an ``unsupported`` type, or is ``malformed``), strict range checks of
every field it uses, SI units and the writers. Parsers are registered by sentence type in
:data:`SENTENCE_PARSERS` (GGA: time, position, fix quality, satellites, HDOP, altitude; RMC:
time, status, position, speed and course over ground, date; GSA: fix type 1/2/3 and the
dilutions of precision). Every failure raises
:class:`NmeaError` whose ``kind`` is one of :data:`ERROR_KINDS`, so the caller can count
failures by kind.
"""

from __future__ import annotations

import datetime as _dt
import math
from collections.abc import Callable
from dataclasses import dataclass

import pynmea2

from .._exceptions import ReadError

__all__ = [
    "ERROR_KINDS",
    "KNOT_M_S",
    "SENTENCE_PARSERS",
    "VALID_GGA_QUALITIES",
    "GgaSentence",
    "GsaSentence",
    "NmeaError",
    "RmcSentence",
    "format_gga",
    "format_rmc",
    "nmea_checksum",
    "parse_sentence",
]

#: One international knot [m/s]: 1852 m per hour (nautical mile: BIPM SI brochure, table 8).
KNOT_M_S = 1852.0 / 3600.0
#: GGA fix-quality codes that are measured positions: 1 GPS/SPS, 2 DGPS, 3 PPS, 4 RTK fixed,
#: 5 RTK float. 0 (invalid), 6 (dead reckoning), 7 (manual input) and 8 (simulator) are not.
VALID_GGA_QUALITIES = frozenset({1, 2, 3, 4, 5})
#: Failure kinds: ``garbage`` (not an NMEA sentence), ``checksum`` (missing or wrong),
#: ``unsupported`` (a valid sentence of a type parafsi does not use), ``malformed`` (a GGA or
#: RMC whose fields cannot be read).
ERROR_KINDS = ("garbage", "checksum", "unsupported", "malformed")


class NmeaError(ReadError):
    """A line is not a usable NMEA sentence; ``kind`` is one of :data:`ERROR_KINDS`.

    ``sentence_type`` is the type (``GGA``, ...) when the checksum passed, else None.
    """

    def __init__(self, kind: str, message: str, *, sentence_type: str | None = None) -> None:
        super().__init__(message)
        self.kind = kind
        self.sentence_type = sentence_type


@dataclass(frozen=True, kw_only=True, slots=True)
class GgaSentence:
    """GGA: global positioning system fix data.

    Parameters
    ----------
    talker : str
        Talker id (``GP``, ``GN``, ``GL``, ...).
    time_of_day_s : float
        UTC time of the fix, seconds since midnight [s].
    lat_rad, lon_rad : float or None
        Geodetic latitude and longitude [rad]; None when the fields are empty.
    quality : int
        Fix quality indicator (see :data:`VALID_GGA_QUALITIES`).
    satellites : int or None
        Satellites used.
    hdop : float or None
        Horizontal dilution of precision [-].
    altitude_msl_m : float or None
        Antenna altitude above mean sea level (geoid) [m].
    geoid_separation_m : float or None
        Geoid height above the WGS-84 ellipsoid [m].
    """

    talker: str
    time_of_day_s: float
    lat_rad: float | None
    lon_rad: float | None
    quality: int
    satellites: int | None
    hdop: float | None
    altitude_msl_m: float | None
    geoid_separation_m: float | None

    sentence_type = "GGA"


@dataclass(frozen=True, kw_only=True, slots=True)
class RmcSentence:
    """RMC: recommended minimum specific GNSS data.

    Parameters
    ----------
    talker : str
        Talker id.
    time_of_day_s : float
        UTC time of the fix, seconds since midnight [s].
    valid : bool
        Status ``A`` (and a mode indicator other than ``N``/``E`` when present).
    lat_rad, lon_rad : float or None
        Geodetic latitude and longitude [rad].
    speed_m_s : float or None
        Speed over ground [m/s] (converted from knots).
    course_rad : float or None
        Course over ground, clockwise from true north [rad].
    date : datetime.date or None
        UTC date (two-digit years 80-99 are 19xx, 00-79 are 20xx).
    """

    talker: str
    time_of_day_s: float
    valid: bool
    lat_rad: float | None
    lon_rad: float | None
    speed_m_s: float | None
    course_rad: float | None
    date: _dt.date | None

    sentence_type = "RMC"


@dataclass(frozen=True, kw_only=True, slots=True)
class GsaSentence:
    """GSA: GNSS DOP and active satellites.

    Parameters
    ----------
    talker : str
        Talker id.
    fix_type : int or None
        1 no fix, 2 2-D fix (altitude not measured), 3 3-D fix; None when empty.
    pdop, hdop, vdop : float or None
        Position, horizontal and vertical dilution of precision [-].
    """

    talker: str
    fix_type: int | None
    pdop: float | None
    hdop: float | None
    vdop: float | None

    sentence_type = "GSA"


def nmea_checksum(body: str) -> str:
    """Two upper-case hex digits: XOR of the characters of ``body`` (between ``$`` and ``*``).

    Parameters
    ----------
    body : str
        The sentence between ``$`` and ``*``, e.g. ``"GPGGA,123519.00,..."``; ASCII only
        (anything else raises ``UnicodeEncodeError``).

    Returns
    -------
    str
        The checksum, e.g. ``"4F"``.
    """
    x = 0
    for ch in body.encode("ascii"):
        x ^= ch
    return f"{x:02X}"


def _checked_message(line: str) -> tuple[str, pynmea2.NMEASentence]:
    """The address field and pynmea2's sentence object of a checksum-verified line."""
    text = line.strip()
    if not text.startswith("$"):
        raise NmeaError("garbage", f"not an NMEA sentence (does not start with '$'): "
                                   f"{text[:40]!r}")
    if any(not (32 <= ord(c) <= 126) for c in text):
        raise NmeaError("garbage", "NMEA sentence holds non-printable or non-ASCII characters")
    star = text.rfind("*")
    if star < 0:
        raise NmeaError("checksum", f"NMEA sentence without checksum ('*hh' missing): "
                                    f"{text[:40]!r}")
    body, given = text[1:star], text[star + 1:]
    if len(given) != 2 or any(c not in "0123456789abcdefABCDEF" for c in given):
        raise NmeaError("checksum", f"NMEA checksum field {given!r} is not two hex digits")
    address = body.split(",")[0]
    if not (len(address) >= 3 and address.isalnum() and address.isupper()):
        raise NmeaError("garbage", f"NMEA address field {address!r} is not a talker + type")
    try:
        msg = pynmea2.parse(text, check=True)
    except pynmea2.ChecksumError as err:
        raise NmeaError("checksum", f"NMEA checksum mismatch: sentence says {given.upper()}, "
                                    f"characters give {nmea_checksum(body)}") from err
    except pynmea2.SentenceTypeError as err:
        kind = address[-3:] if not address.startswith("P") else address
        raise NmeaError("unsupported", f"NMEA sentence type {address!r} is not used "
                                       f"(parafsi reads: {', '.join(SENTENCE_PARSERS)})",
                        sentence_type=kind) from err
    except pynmea2.ParseError as err:
        raise NmeaError("garbage", f"not an NMEA sentence: {text[:40]!r}") from err
    return address, msg


def _fields(msg: pynmea2.NMEASentence, names: tuple[str, ...]) -> list[str]:
    """The raw text of ``names`` (pynmea2's field names); '' for fields past the end."""
    return [msg.data[i] if (i := msg.name_to_idx[n]) < len(msg.data) else "" for n in names]


def _time_of_day(field: str) -> float:
    if len(field) < 6 or not field[:6].isdigit():
        raise ValueError(f"time {field!r} is not hhmmss[.ss]")
    h, m, s = int(field[0:2]), int(field[2:4]), float(field[4:])
    if not (h < 24 and m < 60 and 0.0 <= s < 61.0):
        raise ValueError(f"time {field!r} out of range")
    return 3600.0 * h + 60.0 * m + s


def _angle(value: str, hemi: str, *, lat: bool) -> float | None:
    if value == "" and hemi == "":
        return None
    limit, hemis = (90.0, "NS") if lat else (180.0, "EW")
    if hemi not in hemis or hemi == "":
        raise ValueError(f"hemisphere {hemi!r} is not one of {hemis}")
    v = float(value)
    deg = math.floor(v / 100.0)
    minutes = v - 100.0 * deg
    if not (math.isfinite(v) and 0.0 <= minutes < 60.0 and 0.0 <= deg + minutes / 60 <= limit):
        raise ValueError(f"{'latitude' if lat else 'longitude'} {value!r} out of range")
    x = math.radians(deg + minutes / 60.0)
    return -x if hemi in "SW" else x


def _opt_float(field: str) -> float | None:
    if field == "":
        return None
    v = float(field)
    if not math.isfinite(v):
        raise ValueError(f"{field!r} is not finite")
    return v


def _opt_int(field: str) -> int | None:
    return None if field == "" else int(field)


_GGA_FIELDS = ("timestamp", "lat", "lat_dir", "lon", "lon_dir", "gps_qual", "num_sats",
               "horizontal_dil", "altitude", "altitude_units", "geo_sep")


def _parse_gga(msg: pynmea2.NMEASentence) -> GgaSentence:
    if len(msg.data) < 14:
        raise ValueError(f"GGA needs 14 fields, has {len(msg.data)}")
    t, lat, lat_h, lon, lon_h, qual, sats, hdop, alt, _, sep = _fields(msg, _GGA_FIELDS)
    return GgaSentence(
        talker=msg.talker, time_of_day_s=_time_of_day(t),
        lat_rad=_angle(lat, lat_h, lat=True), lon_rad=_angle(lon, lon_h, lat=False),
        quality=int(qual) if qual else 0, satellites=_opt_int(sats), hdop=_opt_float(hdop),
        altitude_msl_m=_opt_float(alt), geoid_separation_m=_opt_float(sep))


def _parse_date(field: str) -> _dt.date | None:
    if field == "":
        return None
    if len(field) != 6 or not field.isdigit():
        raise ValueError(f"date {field!r} is not ddmmyy")
    yy = int(field[4:6])
    return _dt.date(2000 + yy if yy < 80 else 1900 + yy, int(field[2:4]), int(field[0:2]))


_RMC_FIELDS = ("timestamp", "status", "lat", "lat_dir", "lon", "lon_dir", "spd_over_grnd",
               "true_course", "datestamp")


def _parse_rmc(msg: pynmea2.NMEASentence) -> RmcSentence:
    if len(msg.data) < 11:
        raise ValueError(f"RMC needs at least 11 fields, has {len(msg.data)}")
    t, status, lat, lat_h, lon, lon_h, sog, cog, date = _fields(msg, _RMC_FIELDS)
    mode = msg.data[11] if len(msg.data) > 11 else ""         # NMEA 2.3 mode indicator
    if status not in ("A", "V"):
        raise ValueError(f"status {status!r} is not A or V")
    speed = _opt_float(sog)
    course = _opt_float(cog)
    return RmcSentence(
        talker=msg.talker, time_of_day_s=_time_of_day(t),
        valid=status == "A" and mode not in ("N", "E"),
        lat_rad=_angle(lat, lat_h, lat=True), lon_rad=_angle(lon, lon_h, lat=False),
        speed_m_s=None if speed is None else speed * KNOT_M_S,
        course_rad=None if course is None else math.radians(course),
        date=_parse_date(date))


_GSA_FIELDS = ("mode_fix_type", "pdop", "hdop", "vdop")


def _parse_gsa(msg: pynmea2.NMEASentence) -> GsaSentence:
    if len(msg.data) < 17:
        raise ValueError(f"GSA needs 17 fields, has {len(msg.data)}")
    fix, pdop, hdop, vdop = _fields(msg, _GSA_FIELDS)
    fix_type = _opt_int(fix)
    if fix_type is not None and fix_type not in (1, 2, 3):
        raise ValueError(f"fix type {fix!r} is not 1, 2 or 3")
    return GsaSentence(talker=msg.talker, fix_type=fix_type, pdop=_opt_float(pdop),
                       hdop=_opt_float(hdop), vdop=_opt_float(vdop))


#: Sentence type -> parser(pynmea2 sentence) (a new type is one entry).
SENTENCE_PARSERS: dict[str, Callable[[pynmea2.NMEASentence],
                                     GgaSentence | RmcSentence | GsaSentence]] = {
    "GGA": _parse_gga,
    "RMC": _parse_rmc,
    "GSA": _parse_gsa,
}


def parse_sentence(line: str) -> GgaSentence | RmcSentence | GsaSentence:
    """Verify the checksum of one NMEA line and parse it.

    Parameters
    ----------
    line : str
        One sentence, with or without the trailing CR LF.

    Returns
    -------
    GgaSentence, RmcSentence or GsaSentence

    Raises
    ------
    NmeaError
        With ``kind`` ``garbage``, ``checksum``, ``unsupported`` or ``malformed``.

    Examples
    --------
    >>> s = parse_sentence("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,"
    ...                    "46.9,M,,*47")
    >>> s.quality, s.satellites, s.altitude_msl_m
    (1, 8, 545.4)
    """
    address, msg = _checked_message(line)
    kind = msg.sentence_type if isinstance(msg, pynmea2.TalkerSentence) else address
    parser = SENTENCE_PARSERS.get(kind)
    if parser is None:
        raise NmeaError("unsupported", f"NMEA sentence type {address!r} is not used "
                                       f"(parafsi reads: {', '.join(SENTENCE_PARSERS)})",
                        sentence_type=kind)
    try:
        return parser(msg)
    except (ValueError, IndexError) as err:
        raise NmeaError("malformed", f"{address} sentence has a bad field: {err}",
                        sentence_type=kind) from err


def _fmt_angle(x_rad: float, *, lat: bool) -> tuple[str, str]:
    deg_total = abs(math.degrees(x_rad))
    deg = int(deg_total)
    minutes = (deg_total - deg) * 60.0
    if round(minutes, 5) >= 60.0:
        deg, minutes = deg + 1, 0.0
    hemi = ("N" if x_rad >= 0 else "S") if lat else ("E" if x_rad >= 0 else "W")
    width = 2 if lat else 3
    return f"{deg:0{width}d}{minutes:08.5f}", hemi


def _fmt_time(time_of_day_s: float) -> str:
    t = round(time_of_day_s % 86400.0, 2)
    h, rem = divmod(t, 3600.0)
    m, s = divmod(rem, 60.0)
    return f"{int(h):02d}{int(m):02d}{s:05.2f}"


def _sentence(body: str) -> str:
    return f"${body}*{nmea_checksum(body)}"


def format_gga(*, time_of_day_s: float, lat_rad: float, lon_rad: float,
               altitude_msl_m: float, quality: int = 1, satellites: int = 10,
               hdop: float = 0.9, geoid_separation_m: float = 0.0,
               talker: str = "GP") -> str:
    """One GGA sentence with its checksum (no line ending).

    Positions are written to 1e-5 arc-minute (about 2 cm), altitude to 1 cm.

    Parameters
    ----------
    time_of_day_s : float
        UTC time of the fix, seconds since midnight [s]; taken modulo one day and written
        to 0.01 s.
    lat_rad, lon_rad : float
        Geodetic latitude and longitude [rad]; the sign gives the hemisphere (N/S, E/W).
    altitude_msl_m : float
        Antenna altitude above mean sea level [m].
    quality : int, default: 1
        Fix quality indicator (1 GPS fix; see :data:`VALID_GGA_QUALITIES`).
    satellites : int, default: 10
        Satellites used, written with two digits.
    hdop : float, default: 0.9
        Horizontal dilution of precision [-], written to 0.1.
    geoid_separation_m : float, default: 0.0
        Geoid height above the WGS-84 ellipsoid [m].
    talker : str, default: "GP"
        Talker id in front of the sentence type.

    Returns
    -------
    str
        ``$<talker>GGA,...*hh``.
    """
    lat, ns = _fmt_angle(lat_rad, lat=True)
    lon, ew = _fmt_angle(lon_rad, lat=False)
    body = (f"{talker}GGA,{_fmt_time(time_of_day_s)},{lat},{ns},{lon},{ew},{quality:d},"
            f"{satellites:02d},{hdop:.1f},{altitude_msl_m:.2f},M,{geoid_separation_m:.2f},M,,")
    return _sentence(body)


def format_rmc(*, time_of_day_s: float, date: _dt.date, lat_rad: float, lon_rad: float,
               speed_m_s: float, course_rad: float, valid: bool = True,
               talker: str = "GP") -> str:
    """One RMC sentence (NMEA 2.3 layout with mode indicator ``A``) with its checksum.

    Parameters
    ----------
    time_of_day_s : float
        UTC time of the fix, seconds since midnight [s]; taken modulo one day.
    date : datetime.date
        UTC date, written as ``ddmmyy``.
    lat_rad, lon_rad : float
        Geodetic latitude and longitude [rad]; the sign gives the hemisphere.
    speed_m_s : float
        Speed over ground [m/s]; written in knots.
    course_rad : float
        Course over ground, clockwise from true north [rad]; written in degrees in
        [0, 360).
    valid : bool, default: True
        Status ``A`` with mode ``A`` when True, status ``V`` with mode ``N`` (void) when
        False.
    talker : str, default: "GP"
        Talker id in front of the sentence type.

    Returns
    -------
    str
        ``$<talker>RMC,...*hh`` without a line ending.
    """
    lat, ns = _fmt_angle(lat_rad, lat=True)
    lon, ew = _fmt_angle(lon_rad, lat=False)
    course_deg = math.degrees(course_rad) % 360.0
    body = (f"{talker}RMC,{_fmt_time(time_of_day_s)},{'A' if valid else 'V'},{lat},{ns},"
            f"{lon},{ew},{speed_m_s / KNOT_M_S:.3f},{course_deg:.2f},"
            f"{date:%d%m}{date.year % 100:02d},,,{'A' if valid else 'N'}")
    return _sentence(body)
