"""The frame's conversions (pymap3d) against an independent exact ECEF formulation.

The reference below is parafsi's former own implementation (geodetic -> ECEF with the prime
vertical radius N, the NED rotation, and the fixed-point ECEF -> geodetic iteration that
converges to 1e-15 rad); the library must agree with it to 1 mm over 10 km (issue 17), and it
does to a few nanometres.
"""

from __future__ import annotations

import numpy as np
import pytest

from parafsi.dynamics.geodesy import WGS84_A_M, WGS84_F, LocalFrame

E2 = WGS84_F * (2.0 - WGS84_F)


def _ecef(lat, lon, h):
    n = WGS84_A_M / np.sqrt(1.0 - E2 * np.sin(lat) ** 2)
    return np.stack([(n + h) * np.cos(lat) * np.cos(lon), (n + h) * np.cos(lat) * np.sin(lon),
                     (n * (1.0 - E2) + h) * np.sin(lat)], axis=-1)


def _geodetic(xyz):
    x, y, z = xyz[..., 0], xyz[..., 1], xyz[..., 2]
    p = np.hypot(x, y)
    lat = np.arctan2(z, p * (1.0 - E2))
    for _ in range(6):
        n = WGS84_A_M / np.sqrt(1.0 - E2 * np.sin(lat) ** 2)
        h = p / np.cos(lat) - n
        lat = np.arctan2(z, p * (1.0 - E2 * n / (n + h)))
    return lat, np.arctan2(y, x)


def _rotation(lat0, lon0):
    sl, cl, so, co = np.sin(lat0), np.cos(lat0), np.sin(lon0), np.cos(lon0)
    return np.array([[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]])


def _ref_to_ned(frame, lat_deg, lon_deg, h):
    lat0, lon0 = np.radians(frame.latitude_deg), np.radians(frame.longitude_deg)
    d = _ecef(np.radians(lat_deg), np.radians(lon_deg), h + frame.height_m) \
        - _ecef(lat0, lon0, frame.height_m)
    return d @ _rotation(lat0, lon0).T


def _ref_to_geodetic(frame, ned):
    lat0, lon0 = np.radians(frame.latitude_deg), np.radians(frame.longitude_deg)
    lat, lon = _geodetic(_ecef(lat0, lon0, frame.height_m) + ned @ _rotation(lat0, lon0))
    return np.degrees(lat), np.degrees(lon)


@pytest.mark.parametrize(("lat0", "lon0", "h0"), [(40.0, 116.0, 50.0), (-33.9, 151.2, 120.0),
                                                  (0.0, -0.5, 0.0), (67.5, 350.0, 1500.0)])
def test_pymap3d_matches_the_exact_ecef_formulation_over_10_km(lat0, lon0, h0):
    frame = LocalFrame(latitude_deg=lat0, longitude_deg=lon0, height_m=h0)
    rng = np.random.default_rng(17)
    ned = np.column_stack([rng.uniform(-1e4, 1e4, 500), rng.uniform(-1e4, 1e4, 500),
                           rng.uniform(-3000.0, 100.0, 500)])
    lat_ref, lon_ref = _ref_to_geodetic(frame, ned)
    lat, lon = frame.to_geodetic(ned[:, 0], ned[:, 1], ned[:, 2])
    # 1e-6 m on the ground is ~9e-12 deg: the two agree to float rounding of the angles
    assert np.abs(lat - lat_ref).max() < 1e-11 and np.abs(lon - lon_ref).max() < 1e-11
    h = rng.uniform(-100.0, 3000.0, 500)
    got = frame.to_ned(lat_ref, lon_ref, h)
    want = _ref_to_ned(frame, lat_ref, lon_ref, h)
    # the issue asks for 1 mm over 10 km; the library is within 1e-6 m (measured ~3e-9 m)
    assert np.abs(got - want).max() < 1e-6
