"""A balloon-drift scenario with a known wind, shared by the loop, CLI and benchmark tests.

The balloon floats at 150 m above a circular landing area (radius 110 m, ground 100 m MSL)
and drifts east with a uniform 5 m/s westerly. With the analytic predictor at a 10 m/s
descent rate the impact lies 75 m downwind of the release point, plus 2.5 m for the 0.5 s
release latency, and moves east at 5 m/s: impact_east(t) = -206.5 + 5 t [m]. The target
circle (R95 of the default uncertainties) has a radius of 23.32 m, so f >= 0.8 for
|impact_east| <= 97.88 m and f >= 0.75 for <= 99.87 m; every epoch's impact lies at least
1 m from those limits, so the decision sequence is exact.
"""

from __future__ import annotations

import datetime as dt
import math
from pathlib import Path

from parafsi.groundstation import parse_area_circle
from parafsi.groundstation.predictor import AnalyticPredictor
from parafsi.groundstation.simulate import balloon_track, nmea_log_lines, write_wind_csv
from parafsi.groundstation.wind import WindProfile

START_S = dt.datetime(2024, 5, 3, 10, 0, 0, tzinfo=dt.UTC).timestamp()
AREA_TEXT = "40.0,116.0,110"
GROUND_M = 100.0
HEIGHT_M = 150.0
DESCENT_M_S = 10.0
LATENCY_S = 0.5
START_EAST_M = -206.5 - 75.0 - 2.5
DURATION_S = 80.0
GAP = (30.0, 35.0)
GARBAGE_EVERY = 7
CORRUPT_EVERY = 11
#: 5 m/s from the west (toward east) and 10 m/s from the north (toward south).
WIND_A = WindProfile.from_speed_direction([0.0, 500.0], [5.0, 5.0], [math.radians(270.0)] * 2)
WIND_B = WindProfile.from_speed_direction([0.0, 500.0], [10.0, 10.0], [0.0, 0.0])


def area():
    return parse_area_circle(AREA_TEXT, ground_altitude_m=GROUND_M)


def predictor() -> AnalyticPredictor:
    return AnalyticPredictor(descent_rate_m_s=DESCENT_M_S)


def track(duration_s: float = DURATION_S):
    return balloon_track(frame=area().frame, wind=WIND_A, start_time_s=START_S,
                         start_north_m=0.0, start_east_m=START_EAST_M, height_m=HEIGHT_M,
                         duration_s=duration_s)


def write_log(path: Path, *, duration_s: float = DURATION_S, gaps=(GAP,),
              garbage_every: int = GARBAGE_EVERY, corrupt_every: int = CORRUPT_EVERY) -> list[str]:
    lines = nmea_log_lines(track(duration_s), gaps=gaps, garbage_every=garbage_every,
                           corrupt_every=corrupt_every)
    path.write_bytes(("\r\n".join(lines) + "\r\n").encode("utf-8"))
    return lines


def write_wind(path: Path, wind: WindProfile = WIND_A) -> None:
    write_wind_csv(path, wind)
