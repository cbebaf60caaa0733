"""The landing-area frame: radii of curvature, heights above the ground, exact inverse."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parafsi import ParameterError
from parafsi.dynamics.geodesy import WGS84_A_M, WGS84_F
from parafsi.groundstation import LocalFrame

E2 = WGS84_F * (2 - WGS84_F)


@pytest.mark.parametrize("lat_deg", [0.0, 40.0, 67.5])
def test_small_offsets_follow_the_radii_of_curvature(lat_deg):
    lat0 = math.radians(lat_deg)
    f = LocalFrame.on_ground(lat0_rad=lat0, lon0_rad=math.radians(116.0), ground_altitude_m=0.0)
    s = math.sin(lat0)
    meridian = WGS84_A_M * (1 - E2) / (1 - E2 * s * s) ** 1.5
    prime = WGS84_A_M / math.sqrt(1 - E2 * s * s)
    d = 1e-6                                       # rad: 6 m, second-order terms ~1e-6 m
    n, _, _ = f.to_ground_ned(lat0 + d, math.radians(116.0), 0.0)
    assert float(n) == pytest.approx(meridian * d, rel=1e-6)
    _, e, _ = f.to_ground_ned(lat0, math.radians(116.0) + d, 0.0)
    assert float(e) == pytest.approx(prime * math.cos(lat0) * d, rel=1e-6)


def test_down_is_minus_height_above_ground_and_inverse_is_exact():
    f = LocalFrame.on_ground(lat0_rad=math.radians(-33.0), lon0_rad=math.radians(151.0),
                   ground_altitude_m=120.0, geoid_separation_m=22.0)
    n0, e0, d0 = np.array([1500.0, -20.0, 0.0]), np.array([-800.0, 3.0, 0.0]), \
        np.array([-251.0, -146.0, 0.0])
    lat, lon, alt = f.from_ground_ned(n0, e0, d0)
    np.testing.assert_allclose(alt, 120.0 - d0, atol=1e-12)
    n, e, d = f.to_ground_ned(lat, lon, alt)
    # 1e-6 m: the fixed-point inverse converges far below GPS resolution.
    np.testing.assert_allclose(n, n0, atol=1e-6)
    np.testing.assert_allclose(e, e0, atol=1e-6)
    np.testing.assert_allclose(d, d0, atol=1e-12)


def test_bad_origin_is_rejected():
    with pytest.raises(ParameterError, match="lat0_rad"):
        LocalFrame.on_ground(lat0_rad=2.0, lon0_rad=0.0, ground_altitude_m=0.0)
