"""Release state from fixes: least-squares velocity, gaps, outliers, latency compensation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parafsi.groundstation import LocalFrame
from parafsi.groundstation.estimator import EstimatorSettings, ReleaseStateEstimator
from parafsi.groundstation.fixes import GpsFix

FRAME = LocalFrame.on_ground(lat0_rad=math.radians(40.0), lon0_rad=math.radians(116.0),
                   ground_altitude_m=100.0)


def _fix(t, n, e, h, **kw) -> GpsFix:
    lat, lon, alt = FRAME.from_ground_ned(n, e, -h)
    return GpsFix(time_s=t, lat_rad=float(lat), lon_rad=float(lon), altitude_msl_m=float(alt),
                  **kw)


def test_constant_velocity_is_recovered_and_extrapolated():
    est = ReleaseStateEstimator(FRAME, EstimatorSettings(release_latency_s=0.5,
                                                         gps_latency_s=0.2))
    v = np.array([2.0, -3.0, -1.0])                        # NED; climbing 1 m/s
    for k in range(6):
        p = np.array([10.0, 20.0, -150.0]) + v * k
        assert est.add(_fix(1000.0 + k, p[0], p[1], -p[2]), arrival_s=1000.3 + k).accepted
    state, code, _ = est.release_state(now_s=1005.6)
    assert code == "ok" and state.fixes_used == 5           # 4 s window: t = 1001..1005
    np.testing.assert_allclose([state.v_north_m_s, state.v_east_m_s, state.v_down_m_s], v,
                               atol=1e-6)
    horizon = (1005.6 - 1005.3) + 0.2 + 0.5
    assert state.extrapolation_s == pytest.approx(horizon)
    last = np.array([10.0, 20.0, -150.0]) + v * 5
    np.testing.assert_allclose([state.north_m, state.east_m, state.down_m],
                               last + v * horizon, atol=1e-6)
    assert state.height_agl_m == pytest.approx(-(last[2] + v[2] * horizon), abs=1e-6)
    assert state.time_s == pytest.approx(1005.0 + horizon)


def test_least_squares_beats_the_last_difference_on_noisy_fixes():
    rng = np.random.default_rng(3)
    est = ReleaseStateEstimator(FRAME, EstimatorSettings(velocity_window_s=10.0))
    errs_fit, errs_diff = [], []
    prev = None
    for k in range(200):
        n = 5.0 * k + rng.normal(0.0, 1.0)
        est.add(_fix(float(k), n, 0.0, 150.0), arrival_s=float(k))
        if k >= 10:
            errs_fit.append(est.velocity()[0][0] - 5.0)
            errs_diff.append(n - prev - 5.0)
        prev = n
    # 11-point fit: sigma_v = sigma sqrt(12 / (n (n^2 - 1))) = 0.095 m/s vs sqrt(2) = 1.41.
    assert np.std(errs_fit) < 0.2 < 1.0 < np.std(errs_diff)


def test_gap_empties_the_window_then_two_fixes_recover():
    est = ReleaseStateEstimator(FRAME)
    for k in range(5):
        est.add(_fix(float(k), 5.0 * k, 0.0, 150.0), arrival_s=float(k))
    est.add(_fix(10.0, 50.0, 0.0, 150.0), arrival_s=10.0)
    state, code, msg = est.release_state(10.0)
    assert state is None and code == "no_velocity" and "1 fix" in msg
    est.add(_fix(11.0, 55.0, 0.0, 150.0), arrival_s=11.0)
    state, code, _ = est.release_state(11.0)
    assert code == "ok" and state.v_north_m_s == pytest.approx(5.0, abs=1e-6)


def test_duplicates_out_of_order_and_poor_fixes():
    est = ReleaseStateEstimator(FRAME)
    assert est.release_state(0.0)[1] == "no_fix"
    assert est.add(_fix(1.0, 0.0, 0.0, 150.0), 1.0).accepted
    assert est.add(_fix(1.0, 0.0, 0.0, 150.0), 1.1).code == "duplicate"
    assert est.add(_fix(0.5, 0.0, 0.0, 150.0), 1.2).code == "out_of_order"
    v = est.add(_fix(2.0, 1.0, 0.0, 150.0, hdop=7.5), 2.0)
    assert v.code == "poor_fix" and "HDOP 7.5" in v.message


def test_outlier_rejected_then_track_restarts_after_three():
    est = ReleaseStateEstimator(FRAME, EstimatorSettings(max_speed_m_s=50.0))
    est.add(_fix(0.0, 0.0, 0.0, 150.0), 0.0)
    est.add(_fix(1.0, 1.0, 0.0, 150.0), 1.0)
    assert est.add(_fix(2.0, 900.0, 0.0, 150.0), 2.0).code == "outlier"
    assert est.add(_fix(3.0, 3.0, 0.0, 150.0), 3.0).accepted       # single spike dropped
    # A real jump (receiver re-acquired far away): rejected twice, accepted the third time.
    assert est.add(_fix(4.0, 2000.0, 0.0, 150.0), 4.0).code == "outlier"
    assert est.add(_fix(5.0, 2001.0, 0.0, 150.0), 5.0).code == "outlier"
    assert est.add(_fix(6.0, 2002.0, 0.0, 150.0), 6.0).accepted
    assert est.track_ne_m() == [pytest.approx((2002.0, 0.0), abs=1e-6)]
