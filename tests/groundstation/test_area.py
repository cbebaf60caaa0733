"""Landing areas: exact circle-circle overlap against Shapely, GeoJSON polygons."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq
from shapely.geometry import Point

from parafsi import ParameterError, ReadError
from parafsi.dynamics.decision import CircleArea, overlap_fraction
from parafsi.groundstation import parse_area_circle, read_landing_area


def circle_circle_overlap(d, r, big_r):
    """Fraction of a circle of radius r at distance d inside a circle of radius big_r."""
    return overlap_fraction((d, 0.0), r, CircleArea(center_ne_m=(0.0, 0.0), radius_m=big_r))


def test_lens_sanity_value():
    # r = R = d = 1: lens area 2 pi / 3 - sqrt(3) / 2 (reference/dynamics.md 5.6).
    assert circle_circle_overlap(1, 1, 1) * math.pi == pytest.approx(
        2 * math.pi / 3 - math.sqrt(3) / 2, rel=1e-14)


@pytest.mark.parametrize(("d", "r", "big_r"), [
    (0.0, 3.0, 10.0), (7.0, 3.0, 10.0), (9.5, 3.0, 10.0), (12.9, 3.0, 10.0),
    (13.5, 3.0, 10.0), (2.0, 12.0, 10.0), (5.0, 6.0, 6.0)])
def test_lens_matches_a_polygon_intersection(d, r, big_r):
    a = Point(d, 0).buffer(r, quad_segs=512)
    b = Point(0, 0).buffer(big_r, quad_segs=512)
    ref = a.intersection(b).area / a.area
    # 2048-gons: relative area error ~ (2 pi / 2048)^2 / 6 ~ 1.6e-6.
    assert circle_circle_overlap(d, r, big_r) == pytest.approx(ref, abs=5e-6)


@pytest.mark.parametrize(("big_r", "r", "d_max"), [(10.0, 6.0, 6.52), (10.0, 4.5, 7.50),
                                                   (6.0, 6.0, 1.89), (20.0, 6.0, 16.81)])
def test_published_offset_limits_for_80_percent(big_r, r, d_max):
    # reference/dynamics.md 5.6 table: largest centre offset with f >= 0.8 (2 decimals).
    d = brentq(lambda x: circle_circle_overlap(x, r, big_r) - 0.8, 0.0, big_r + r)
    assert d == pytest.approx(d_max, abs=0.006)


def test_circle_too_small_for_the_criterion():
    # R < 0.894 r: even concentric, f = (R/r)^2 < 0.8.
    assert circle_circle_overlap(0.0, 6.0, 5.0) == pytest.approx((5 / 6) ** 2)


def test_area_circle_text():
    a = parse_area_circle("40.5, -105.25, 30", ground_altitude_m=1500.0)
    assert a.radius_m == 30.0 and a.frame.ground_altitude_m == 1500.0
    assert math.degrees(a.frame.lon0_rad) == pytest.approx(-105.25)
    assert a.overlap(0.0, 0.0, 10.0) == 1.0
    for bad in ("40,116", "40,116,-3", "95,116,3", "a,b,c"):
        with pytest.raises(ParameterError):
            parse_area_circle(bad, ground_altitude_m=0.0)


def _square_geojson(path, half_deg_lat, half_deg_lon, **props):
    lat0, lon0 = 40.0, 116.0
    ring = [[lon0 - half_deg_lon, lat0 - half_deg_lat], [lon0 + half_deg_lon, lat0 - half_deg_lat],
            [lon0 + half_deg_lon, lat0 + half_deg_lat], [lon0 - half_deg_lon, lat0 + half_deg_lat],
            [lon0 - half_deg_lon, lat0 - half_deg_lat]]
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": props,
         "geometry": {"type": "Polygon", "coordinates": [ring]}}]}))


def test_geojson_polygon_overlap(tmp_path):
    path = tmp_path / "dz.geojson"
    _square_geojson(path, 0.0005, 0.0005, name="DZ", ground_altitude_m=80.0)
    area = read_landing_area(path)
    assert area.name == "DZ" and area.frame.ground_altitude_m == 80.0
    ring = area.outlines_ne_m()[0]
    half_n = 0.5 * (ring[:, 0].max() - ring[:, 0].min())
    half_e = 0.5 * (ring[:, 1].max() - ring[:, 1].min())
    # 0.0005 deg of latitude is ~55.5 m; the frame is centred on the centroid.
    assert half_n == pytest.approx(55.5, abs=0.2)
    np.testing.assert_allclose(area.centre_ne_m, (0.0, 0.0), atol=1e-6)
    assert area.overlap(0.0, 0.0, 10.0) == pytest.approx(1.0, abs=1e-12)
    # A circle centred on the east edge is half inside (to the polygonal circle's 1e-4).
    assert area.overlap(0.0, half_e, 10.0) == pytest.approx(0.5, abs=1e-3)
    assert area.overlap(0.0, half_e + 11.0, 10.0) == 0.0


def test_geojson_needs_a_ground_altitude_and_an_area(tmp_path):
    path = tmp_path / "dz.geojson"
    _square_geojson(path, 0.0005, 0.0005)
    with pytest.raises(ParameterError, match="ground altitude"):
        read_landing_area(path)
    assert read_landing_area(path, ground_altitude_m=5.0).frame.ground_altitude_m == 5.0
    path.write_text(json.dumps({"type": "Point", "coordinates": [116, 40]}))
    with pytest.raises(ReadError, match="no area found"):
        read_landing_area(path, ground_altitude_m=0.0)
    path.write_text("{")
    with pytest.raises(ReadError, match="not valid JSON"):
        read_landing_area(path, ground_altitude_m=0.0)


def test_geojson_point_with_radius_is_a_circle_and_first_area_wins(tmp_path):
    path = tmp_path / "dz.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "tower"},
         "geometry": {"type": "Point", "coordinates": [116.1, 40.1]}},
        {"type": "Feature", "properties": {"radius_m": 25, "ground_altitude_m": 12.5},
         "geometry": {"type": "Point", "coordinates": [116.0, 40.0]}},
        {"type": "Feature", "properties": {},
         "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}},
    ]}))
    area = read_landing_area(path)
    assert area.radius_m == 25.0 and area.frame.ground_altitude_m == 12.5
    assert math.degrees(area.frame.lat0_rad) == pytest.approx(40.0)
