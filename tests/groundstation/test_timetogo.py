"""Time-to-go: entry time and dwell in the release region, and the replay that checks it."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from parafsi.dynamics.decision import CircleArea, PolygonArea, overlap_fraction
from parafsi.groundstation import WatchSettings, run_watch
from parafsi.groundstation.decision import DecisionSettings
from parafsi.groundstation.liveview import go_in_text
from parafsi.groundstation.simulate import balloon_track, nmea_log_lines
from parafsi.groundstation.timetogo import RegionTracker, time_to_region

from . import _scenario as sc


def test_entry_and_dwell_of_the_scenario_circle():
    """The scenario's numbers (its docstring): R = 23.32 m, f >= 0.8 for |east| <= 97.88 m
    in the 110 m circle; a centre at -206.5 m moving east at 5 m/s enters after
    (206.5 - 97.88) / 5 s and stays 2 x 97.88 / 5 s."""
    area = CircleArea(center_ne_m=np.zeros(2), radius_m=110.0)
    edge = brentq(lambda x: overlap_fraction((0.0, x), 23.32, area) - 0.8, 50.0, 110.0)
    assert edge == pytest.approx(97.88, abs=0.01)
    ttg = time_to_region(area, (0.0, -206.5), 23.32, (0.0, 5.0), 0.8)
    assert ttg.time_to_region_s == pytest.approx((206.5 - edge) / 5.0, abs=2e-3)
    assert ttg.time_in_region_s == pytest.approx(2 * edge / 5.0, abs=4e-3)


def test_polygon_diagonal_crossing_against_shapely_overlap():
    area = PolygonArea.from_ne([[-40, -60], [-40, 60], [40, 60], [40, -60]])
    c0, v = np.array([-90.0, -120.0]), np.array([3.0, 4.0])

    def f(t):
        return overlap_fraction(c0 + v * t, 12.0, area) - 0.8

    t_in = brentq(f, 0.0, 25.0)
    t_out = brentq(f, 25.0, 80.0)
    ttg = time_to_region(area, c0, 12.0, v, 0.8)
    assert ttg.time_to_region_s == pytest.approx(t_in, abs=5e-3)
    assert ttg.time_in_region_s == pytest.approx(t_out - t_in, abs=1e-2)


def test_inside_at_rest_and_never():
    area = CircleArea(center_ne_m=np.zeros(2), radius_m=50.0)
    inside_rest = time_to_region(area, (0.0, 0.0), 10.0, (0.0, 0.0), 0.8)
    assert inside_rest.time_to_region_s == 0.0 and inside_rest.time_in_region_s is None
    inside = time_to_region(area, (0.0, 0.0), 10.0, (2.0, 0.0), 0.8)
    assert inside.time_to_region_s == 0.0 and inside.time_in_region_s > 0.0
    away = time_to_region(area, (0.0, 100.0), 10.0, (0.0, 3.0), 0.8)
    assert away.time_to_region_s is None and away.time_in_region_s is None
    miss = time_to_region(area, (80.0, -200.0), 10.0, (0.0, 3.0), 0.8)   # passes north
    assert miss.time_to_region_s is None
    assert time_to_region(area, (0.0, 200.0), 10.0, (0.0, 0.0), 0.8).time_to_region_s is None


def test_region_polygon_is_recomputed_on_wind_change():
    area = CircleArea(center_ne_m=np.zeros(2), radius_m=110.0)
    tr = RegionTracker(area, 0.8)
    kw = dict(release_ne_m=(0.0, -300.0), centre_ne_m=(0.0, -220.0), radius_m=23.32,
              velocity_ne_m_s=(0.0, 5.0))
    tr.update(wind_version=1, **kw)
    tr.update(wind_version=1, **kw)
    assert tr.recomputed == 1
    # the region is the circle-centre set shifted back by the 80 m offset
    ring = tr.rings[0]
    dist = np.hypot(ring[:, 0] - 0.0, ring[:, 1] + 80.0)
    assert np.allclose(dist, 97.88, atol=3.0)
    tr.update(wind_version=2, **kw)
    assert tr.recomputed == 2


def test_replay_predicted_entry_matches_the_first_go(tmp_path):
    """A balloon drifting east over the field: the time-to-go of the decision 30 s before the
    first GO predicts it within the fix period times the confirmation count."""
    start_east = sc.START_EAST_M - 5.0 * 40.0            # 40 s further upwind
    track = balloon_track(frame=sc.area().frame, wind=sc.WIND_A, start_time_s=sc.START_S,
                          start_north_m=0.0, start_east_m=start_east, height_m=sc.HEIGHT_M,
                          duration_s=140.0)
    log = tmp_path / "crossing.nmea"
    log.write_bytes(("\r\n".join(nmea_log_lines(track)) + "\r\n").encode())
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    recs = []
    confirm, period = 2, 1.0
    out = tmp_path / "out"
    run_watch(gps=str(log), wind=str(wind), area=sc.area(), predictor=sc.predictor(),
              settings=WatchSettings(speed=math.inf, view_png=True,
                                     decision=DecisionSettings(confirm_count=confirm,
                                                               hysteresis=0.0)),
              out_dir=out, on_decision=recs.append)
    fixes = [r for r in recs if r["trigger"] == "fix"]
    go = [r for r in fixes if r["decision"] == "GO"]
    assert go, "the carrier must cross the region"
    t_go = go[0]["time_s"]
    before = min(fixes, key=lambda r: abs(r["time_s"] - (t_go - 30.0)))
    assert t_go - before["time_s"] == pytest.approx(30.0, abs=0.5)
    predicted = before["time_s"] + before["time_to_region_s"]
    # raw GO at the first fix after entry, GO after (confirm - 1) more fixes
    assert 0.0 <= t_go - predicted <= period * confirm + 1e-6
    # the dwell: the last GO (no hysteresis) ends within one fix period of the prediction
    t_last = go[-1]["time_s"]
    assert abs(t_last - (predicted + before["time_in_region_s"])) <= period + 1e-6
    inside = [r for r in fixes if r["decision"] == "GO"]
    assert all(r["time_to_region_s"] == 0.0 for r in inside)
    after = [r for r in fixes if r["time_s"] > t_last + 2.0]
    assert after and all(r["time_to_region_s"] is None for r in after)
    # the live page says it
    page = (out / "index.html").read_text()
    assert "GO" in page
    assert go_in_text(before) == f"GO in {before['time_to_region_s']:.0f} s (for " \
        f"{before['time_in_region_s']:.0f} s)"
    latest = json.loads((out / "latest.json").read_text())
    assert "time_to_region_s" in latest


def test_go_in_text_cases():
    assert go_in_text({"decision": "GO"}) == "GO now"
    assert "no prediction" in go_in_text({"decision": "NO-GO", "impact_north_m": None})
    assert go_in_text({"decision": "NO-GO", "impact_north_m": 1.0,
                       "time_to_region_s": None}) == "no GO ahead on the present track"
    assert go_in_text({"decision": "NO-GO", "impact_north_m": 1.0, "time_to_region_s": 12.4,
                       "time_in_region_s": None}) == "GO in 12 s"
