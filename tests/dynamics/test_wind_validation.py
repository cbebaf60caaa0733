"""Wind profiles that cannot be real are refused, and a release needs levels close around
its height: the 99999 m / 1e12 m "missing" sentinels of issue 15 at a 146 m release."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from parafsi import ParameterError, ReadError
from parafsi.dynamics import CircleArea, WindProfile, decide_release, read_wind_file
from parafsi.dynamics.wind import (
    MAX_EXTRAPOLATION_M,
    MAX_LEVEL_GAP_M,
    MAX_WIND_ALTITUDE_M,
    MAX_WIND_SPEED_M_S,
)

RELEASE_M = 146.0


def _csv(tmp_path, rows):
    p = tmp_path / "wind.csv"
    p.write_text("# sentinel test\naltitude_agl_m,speed_m_s,direction_deg\n"
                 + "".join(f"{r}\n" for r in rows))
    return p


@pytest.mark.parametrize("sentinel", ["99999", "1e12"])
def test_sentinel_level_is_refused_with_its_line(tmp_path, sentinel):
    p = _csv(tmp_path, ["20,5,270", f"{sentinel},5,270"])
    # the file's line 4 (comment, header, 20 m level, sentinel)
    with pytest.raises(ReadError, match=rf"line 4: altitude {re.escape(f'{float(sentinel):g}')}"
                                        rf" m is outside \[0, {MAX_WIND_ALTITUDE_M:g}\] m"):
        read_wind_file(p)
    with pytest.raises(ParameterError, match="above the highest plausible wind level"):
        WindProfile(altitude_m=[20.0, float(sentinel)], north_m_s=[0.0, 0.0],
                    east_m_s=[0.0, 0.0])


def test_impossible_speed_is_refused():
    with pytest.raises(ParameterError, match=r"level 2 \(100 m\) is 151 m/s"):
        WindProfile(altitude_m=[10.0, 100.0], north_m_s=[1.0, 151.0], east_m_s=[0.0, 0.0])
    # the limit itself is accepted
    WindProfile(altitude_m=[10.0], north_m_s=[MAX_WIND_SPEED_M_S], east_m_s=[0.0])


def test_coverage_at_a_146_m_release():
    stops_low = WindProfile.from_speed_direction([20.0], [5.0], [math.radians(270.0)])
    c = stops_low.coverage(RELEASE_M)
    assert not c.ok and c.code == "wind_coverage" and "20 m" in c.reason
    # plausible altitude, but the 146 m wind would be interpolated over 29,980 m
    wide = WindProfile.from_speed_direction([20.0, 30000.0], [5.0, 5.0], [0.0, 0.0])
    c = wide.coverage(RELEASE_M)
    assert not c.ok and c.code == "wind_gap" and (c.below_m, c.above_m) == (20.0, 30000.0)
    dense = WindProfile.from_speed_direction([10.0, 50.0, 100.0, 150.0, 200.0], [5.0] * 5,
                                             [0.0] * 5)
    c = dense.coverage(RELEASE_M)
    assert c.ok and (c.below_m, c.above_m) == (100.0, 150.0)


def test_coverage_edges():
    w = WindProfile.from_speed_direction([100.0, 100.0 + MAX_LEVEL_GAP_M], [3.0, 3.0],
                                         [0.0, 0.0])
    assert w.coverage(300.0).ok                                   # gap exactly at the limit
    assert w.coverage(100.0).ok                                   # on a level
    assert w.coverage(50.0).ok                                    # ground to 100 m
    assert w.coverage(100.0 + MAX_LEVEL_GAP_M + MAX_EXTRAPOLATION_M).ok
    assert w.coverage(100.0 + MAX_LEVEL_GAP_M + MAX_EXTRAPOLATION_M + 0.1).code == \
        "wind_coverage"
    high_first = WindProfile.from_speed_direction([600.0, 700.0], [3.0, 3.0], [0.0, 0.0])
    assert high_first.coverage(RELEASE_M).code == "wind_gap"       # ground to 600 m
    assert w.coverage(math.nan).code == "wind_coverage"
    narrow = w.coverage(300.0, max_gap_m=100.0)
    assert narrow.code == "wind_gap"


def test_decide_release_states_the_wind_rule():
    area = CircleArea(center_ne_m=[0.0, 0.0], radius_m=100.0)

    class Pred:
        mean_ne_m = np.array([0.0, 0.0])
        radius_m = 10.0
        probability = 0.95

    wide = WindProfile.from_speed_direction([20.0, 30000.0], [5.0, 5.0], [0.0, 0.0])
    d = decide_release(Pred(), area, wind=wide, release_height_m=RELEASE_M)
    assert not d.go and d.code == "wind_gap" and d.fraction == 1.0
    ok = WindProfile.from_speed_direction([0.0, 100.0, 200.0], [5.0] * 3, [0.0] * 3)
    d = decide_release(Pred(), area, wind=ok, release_height_m=RELEASE_M)
    assert d.go and d.code == "go"
    assert decide_release(Pred(), area).code == "go"               # no wind: overlap only
    with pytest.raises(ParameterError, match="release_height_m"):
        decide_release(Pred(), area, wind=ok)


def test_one_reader_aliases_components_json_and_line_numbers(tmp_path):
    p = tmp_path / "w.csv"
    p.write_text("# station mast\nHeight_m, wind_north_m_s, wind_east_m_s\n100,1,2\n10,0.5,1\n")
    w = read_wind_file(p)
    np.testing.assert_allclose(w.altitude_m, [10.0, 100.0])
    np.testing.assert_allclose(w.velocity(100.0), [1.0, 2.0])
    j = tmp_path / "w.json"
    j.write_text('{"levels": {"alt_m": [10, 100], "speed": [4, 4], "dir_deg": [90, 90]}}')
    np.testing.assert_allclose(read_wind_file(j).velocity(50.0), [0.0, -4.0], atol=1e-12)
    j.write_text('{"alt_m": [10, 100], "speed": [4, -1], "dir_deg": [90, 90]}')
    with pytest.raises(ReadError, match=r"level 2.*negative speed"):
        read_wind_file(j)
    p.write_text("altitude_m,speed_m_s,direction_deg\n10,3,270\n\n# gap\n20,x,270\n")
    with pytest.raises(ReadError, match="line 5"):
        read_wind_file(p)
    p.write_bytes(b"altitude_m,speed_m_s,direction_deg\n10,3,270\xff\n")
    with pytest.raises(ReadError, match="not UTF-8"):
        read_wind_file(p)
