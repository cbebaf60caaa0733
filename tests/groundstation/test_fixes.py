"""GPS lines into fixes: date from RMC, midnight roll-over, CSV columns, fix validity."""

from __future__ import annotations

import datetime as dt
import math

import pytest

from parafsi.groundstation.fixes import GpsDecoder
from parafsi.groundstation.nmea import format_gga, format_rmc, nmea_checksum

LAT, LON = math.radians(40.0), math.radians(116.0)


def _utc(*args) -> float:
    return dt.datetime(*args, tzinfo=dt.UTC).timestamp()


def test_rmc_date_gives_gga_its_absolute_time_and_speed():
    d = GpsDecoder()
    rmc = format_rmc(time_of_day_s=3600.0, date=dt.date(2024, 5, 3), lat_rad=LAT, lon_rad=LON,
                     speed_m_s=4.0, course_rad=1.0)
    assert d.decode(rmc).status == "aux"
    out = d.decode(format_gga(time_of_day_s=3600.0, lat_rad=LAT, lon_rad=LON,
                              altitude_msl_m=300.0))
    assert out.status == "fix"
    assert out.fix.time_s == _utc(2024, 5, 3, 1, 0, 0)
    assert out.fix.speed_m_s == pytest.approx(4.0, abs=3e-4)     # knots to 3 decimals
    # A GGA of another epoch does not inherit that RMC's speed.
    other = d.decode(format_gga(time_of_day_s=3601.0, lat_rad=LAT, lon_rad=LON,
                                altitude_msl_m=300.0))
    assert other.fix.speed_m_s is None


def test_midnight_roll_over_after_the_last_rmc():
    d = GpsDecoder()
    d.decode(format_rmc(time_of_day_s=86399.0, date=dt.date(2024, 12, 31), lat_rad=LAT,
                        lon_rad=LON, speed_m_s=0.0, course_rad=0.0))
    out = d.decode(format_gga(time_of_day_s=1.0, lat_rad=LAT, lon_rad=LON, altitude_msl_m=5.0))
    assert out.fix.time_s == _utc(2025, 1, 1, 0, 0, 1)


def test_fallback_date_before_any_rmc():
    d = GpsDecoder(fallback_date=dt.date(2020, 2, 29))
    out = d.decode(format_gga(time_of_day_s=60.0, lat_rad=LAT, lon_rad=LON, altitude_msl_m=5.0))
    assert out.fix.time_s == _utc(2020, 2, 29, 0, 1, 0)


@pytest.mark.parametrize(("quality", "sats", "why"), [
    (0, 8, "fix quality 0"), (6, 8, "fix quality 6"), (1, 3, "3 satellites")])
def test_unusable_gga_is_an_invalid_fix(quality, sats, why):
    line = format_gga(time_of_day_s=1.0, lat_rad=LAT, lon_rad=LON, altitude_msl_m=5.0,
                      quality=quality, satellites=sats)
    out = GpsDecoder(fallback_date=dt.date(2024, 1, 1)).decode(line)
    assert out.status == "invalid_fix"
    assert why in out.message


def test_void_rmc_of_the_same_epoch_invalidates_the_gga():
    d = GpsDecoder()
    d.decode(format_rmc(time_of_day_s=5.0, date=dt.date(2024, 1, 1), lat_rad=LAT, lon_rad=LON,
                        speed_m_s=0.0, course_rad=0.0, valid=False))
    out = d.decode(format_gga(time_of_day_s=5.0, lat_rad=LAT, lon_rad=LON, altitude_msl_m=5.0))
    assert out.status == "invalid_fix" and "void" in out.message


def test_empty_position_and_malformed_gga():
    d = GpsDecoder(fallback_date=dt.date(2024, 1, 1))
    body = "GPGGA,000001,,,,,0,00,,,M,,M,,"
    assert d.decode(f"${body}*{nmea_checksum(body)}").status == "invalid_fix"
    body = "GPGGA,000001,4000.0,N,11600.0,E,1,08,0.9,nan,M,0,M,,"
    assert d.decode(f"${body}*{nmea_checksum(body)}").status == "invalid_fix"


def test_line_classification():
    d = GpsDecoder()
    assert d.decode("").status == "empty"
    assert d.decode("# a comment").status == "aux"
    assert d.decode("\x00\x01garbage").status == "garbage"
    assert d.decode("just words").status == "garbage"
    assert d.decode("$GPGSV,1,1,00*79").status == "unsupported"
    assert d.decode("$GPGGA,1,2,3*00").status == "checksum"


def test_csv_with_header_and_without():
    d = GpsDecoder()
    assert d.decode("Time_UTC,Latitude,Longitude,alt_msl_m,hdop").status == "aux"
    out = d.decode("2024-05-03T10:00:00Z,40.0,116.0,250.5,0.8")
    assert out.status == "fix"
    assert out.fix.time_s == _utc(2024, 5, 3, 10, 0, 0)
    assert (math.degrees(out.fix.lat_rad), out.fix.altitude_msl_m, out.fix.hdop) == \
        pytest.approx((40.0, 250.5, 0.8))
    plain = GpsDecoder().decode("1714730400.5,-40,116,12")        # default column order
    assert plain.status == "fix" and plain.fix.time_s == 1714730400.5


@pytest.mark.parametrize("row", ["1714730400,nan,116,12", "1714730400,40,116,inf",
                                 "1714730400,95,116,12", "1714730400,40,116,x"])
def test_csv_nan_or_out_of_range_is_an_invalid_fix(row):
    assert GpsDecoder().decode(row).status == "invalid_fix"


def test_csv_bad_time_is_garbage():
    assert GpsDecoder().decode("yesterday,40,116,12").status == "garbage"


def _gsa(fix_type: int, pdop: str = "1.8", hdop: str = "1.0", vdop: str = "1.5") -> str:
    body = f"GPGSA,A,{fix_type},04,05,09,12,,,,,,,,,{pdop},{hdop},{vdop}"
    return f"${body}*{nmea_checksum(body)}"


def test_gsa_fix_type_gates_the_gga():
    from parafsi.groundstation.nmea import GsaSentence, parse_sentence

    s = parse_sentence(_gsa(3))
    assert isinstance(s, GsaSentence) and (s.fix_type, s.pdop, s.hdop, s.vdop) == \
        (3, 1.8, 1.0, 1.5)
    d = GpsDecoder(fallback_date=dt.date(2024, 5, 3))
    gga = format_gga(time_of_day_s=3600.0, lat_rad=LAT, lon_rad=LON, altitude_msl_m=300.0)
    assert d.decode(gga).status == "fix"                          # no GSA seen: GGA decides
    assert d.decode(_gsa(2)).message == "GSA (2-D fix)"
    out = d.decode(format_gga(time_of_day_s=3601.0, lat_rad=LAT, lon_rad=LON,
                              altitude_msl_m=300.0))
    assert out.status == "invalid_fix" and "2-D fix" in out.message
    d.decode(_gsa(1))
    assert "no fix" in d.decode(gga).message
    d.decode(_gsa(3))
    assert d.decode(format_gga(time_of_day_s=3602.0, lat_rad=LAT, lon_rad=LON,
                               altitude_msl_m=300.0)).status == "fix"
    bad = "GPGSA,A,7,04,05,09,12,,,,,,,,,1.8,1.0,1.5"
    assert d.decode(f"${bad}*{nmea_checksum(bad)}").status == "malformed"
