"""Wind profiles (components, log law, exact integral), file re-reading and layer streams."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from parafsi import ParameterError, ReadError
from parafsi.groundstation.wind import (
    ROUGHNESS_LENGTH_M,
    LayerStream,
    WindFileSource,
    WindLayer,
    WindProfile,
    parse_layer_line,
    read_profile_text,
)


def test_direction_is_where_the_wind_blows_from():
    p = WindProfile.from_speed_direction([10.0], [4.0], [math.radians(270.0)])   # westerly
    n, e = p.velocity(10.0)
    assert float(n) == pytest.approx(0.0, abs=1e-12)
    assert float(e) == pytest.approx(4.0, abs=1e-12)


def test_interpolates_components_across_north():
    # 350 deg and 10 deg: halfway is a pure northerly (toward south), not a southerly.
    p = WindProfile.from_speed_direction([0.0, 100.0], [5.0, 5.0],
                                         [math.radians(350.0), math.radians(10.0)])
    n, e = p.velocity(50.0)
    assert float(e) == pytest.approx(0.0, abs=1e-12)
    assert float(n) == pytest.approx(-5.0 * math.cos(math.radians(10.0)), rel=1e-12)


def test_log_law_below_the_lowest_level_and_hold_above_the_top():
    p = WindProfile(altitude_m=(10.0, 100.0), north_m_s=(2.0, 4.0), east_m_s=(0.0, 0.0))
    n, _ = p.velocity(np.array([0.0, ROUGHNESS_LENGTH_M, 1.0, 10.0, 500.0]))
    expected = 2.0 * math.log(1.0 / ROUGHNESS_LENGTH_M) / math.log(10.0 / ROUGHNESS_LENGTH_M)
    np.testing.assert_allclose(n, [0.0, 0.0, expected, 2.0, 4.0], atol=1e-12)


@pytest.mark.parametrize("top", [0.02, 4.0, 10.0, 60.0, 100.0, 333.0])
def test_integral_matches_fine_quadrature(top):
    p = WindProfile(altitude_m=(10.0, 50.0, 100.0), north_m_s=(2.0, -1.0, 4.0),
                    east_m_s=(1.0, 3.0, 3.0))
    z = np.linspace(0.0, top, 400_001)
    n, e = p.velocity(z)
    # Trapezoid error on 4e5 panels is ~1e-7 m2/s near the log-law kink; 1e-5 rel is ample.
    ref = (np.trapezoid(n, z), np.trapezoid(e, z))
    np.testing.assert_allclose(p.integral(top), ref, rtol=1e-5, atol=1e-7)


def test_profile_rules():
    with pytest.raises(ParameterError, match="strictly increasing"):
        WindProfile(altitude_m=(10.0, 10.0), north_m_s=(0, 0), east_m_s=(0, 0))
    with pytest.raises(ParameterError, match="finite"):
        WindProfile(altitude_m=(10.0,), north_m_s=(math.nan,), east_m_s=(0,))


def test_profile_csv_and_json_formats():
    text = "# comment\naltitude_agl_m,speed_m_s,direction_deg\n100,5,180\n10,2,180\n"
    p = read_profile_text(text, source="w.csv")
    assert tuple(p.altitude_m) == (10.0, 100.0)           # sorted
    assert tuple(p.north_m_s) == pytest.approx((2.0, 5.0))  # from the south: toward north
    q = read_profile_text('{"altitude_m": [10, 100], "north_m_s": [1, 2], "east_m_s": [0, 0]}',
                          source="w.json", suffix=".json")
    assert tuple(q.north_m_s) == (1.0, 2.0)
    with pytest.raises(ReadError, match="needs an altitude column"):
        read_profile_text("a,b\n1,2\n", source="bad.csv")
    with pytest.raises(ReadError, match="line 3"):
        read_profile_text("altitude_m,speed_m_s,direction_deg\n1,2,3\n4,x,6\n", source="b.csv")


def test_file_source_rereads_on_change_and_reports_loss(tmp_path):
    path = tmp_path / "wind.csv"
    path.write_text("altitude_m,speed_m_s,direction_deg\n0,5,270\n300,5,270\n")
    src = WindFileSource(path)
    first = src.poll()
    assert first.status == "ok" and first.changed and first.profile.version == 1
    again = src.poll()
    assert not again.changed and again.profile is first.profile
    # In-place rewrite with the same size and mtime still changes the content hash.
    st = os.stat(path)
    path.write_text("altitude_m,speed_m_s,direction_deg\n0,5,180\n300,5,180\n")
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns))
    second = src.poll()
    assert second.changed and second.profile.version == 2
    assert second.profile.north_m_s[0] == pytest.approx(5.0)
    path.unlink()
    lost = src.poll()
    assert lost.profile is None and lost.status == "missing" and lost.changed
    path.write_text("altitude_m,speed_m_s\n0,5\n")                # no direction column
    bad = src.poll()
    assert bad.profile is None and bad.status == "unreadable"
    path.write_text("altitude_m,speed_m_s,direction_deg\n0,1,0\n")
    back = src.poll()
    assert back.status == "ok" and back.profile.version == 3


def test_layer_lines():
    a = parse_layer_line("2024-05-03T10:00:00Z,120,4,90")
    assert a.altitude_m == 120.0 and a.east_m_s == pytest.approx(-4.0)
    assert a.time_s == pytest.approx(1714730400.0)
    b = parse_layer_line('{"altitude_m": 50, "north_m_s": 1.5, "east_m_s": -2}')
    assert (b.time_s, b.north_m_s, b.east_m_s) == (None, 1.5, -2.0)
    c = parse_layer_line("30,2,0", header=["altitude_m", "speed_m_s", "direction_deg"])
    assert c.north_m_s == pytest.approx(-2.0)
    for bad in ("1,2", "2024-05-03T10:00:00Z,-5,4,90", '{"altitude_m": 5}', "{oops"):
        with pytest.raises(ReadError):
            parse_layer_line(bad)


def test_layer_stream_merges_and_expires():
    s = LayerStream(max_age_s=100.0, merge_m=5.0)
    assert s.poll(0.0).status == "empty"
    s.add(WindLayer(time_s=0.0, altitude_m=100.0, north_m_s=1.0, east_m_s=0.0), 0.0)
    s.add(WindLayer(time_s=10.0, altitude_m=10.0, north_m_s=2.0, east_m_s=0.0), 10.0)
    s.add(WindLayer(time_s=20.0, altitude_m=103.0, north_m_s=3.0, east_m_s=0.0), 20.0)
    p = s.poll(30.0)
    assert p.status == "ok" and tuple(p.profile.altitude_m) == (10.0, 103.0)
    assert tuple(p.profile.north_m_s) == (2.0, 3.0) and p.profile.time_s == 20.0
    s.add(WindLayer(time_s=None, altitude_m=50.0, north_m_s=0.0, east_m_s=0.0), 115.0)
    p = s.poll(115.0)                                     # the 10 m layer (t = 10) expired
    assert tuple(p.profile.altitude_m) == (50.0, 103.0)
    gone = s.poll(300.0)
    assert gone.profile is None and gone.status == "expired"
