"""Release planning: geometry kernels, CARP analytic limit, region boundaries, translation
invariance against direct Monte Carlo, the direct-grid fallback, GeoJSON output."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely import contains_xy
from shapely.geometry import MultiPolygon, Polygon, shape

from parafsi._exceptions import ParameterError
from parafsi.dynamics import LocalFrame, MonteCarloSettings, Release, Uncertainty, WindProfile
from parafsi.dynamics.decision import CircleArea, PolygonArea, overlap_fraction
from parafsi.dynamics.montecarlo import monte_carlo
from parafsi.dynamics.planning import (
    METHOD_CLOUD,
    METHOD_DIRECT,
    Carrier,
    StationWinds,
    area_centroid_ne_m,
    check_translation,
    grid_overlap,
    grid_probability,
    plan_release,
    points_inside,
    quantile_se,
    region_polygon,
)

from ._helpers import analytic_aero, paper_system

FRAME = LocalFrame(latitude_deg=40.0, longitude_deg=116.0)
HEIGHT_M = 146.0


def uniform_wind(vn: float, ve: float) -> WindProfile:
    # levels from the ground up: no log-law layer, the same wind at every height
    levels = np.arange(0.0, 501.0, 100.0)
    return WindProfile(altitude_m=levels, north_m_s=np.full(levels.size, vn),
                       east_m_s=np.full(levels.size, ve))


def holed_area() -> PolygonArea:
    return PolygonArea(geometry=Polygon([(-40, -30), (45, -25), (40, 35), (-35, 30)],
                                        [[(-5, -5), (10, -5), (10, 8), (-5, 8)]]))


SYSTEM = paper_system()
AERO = analytic_aero()


# ------------------------------------------------------------------------ geometry kernels
@pytest.mark.parametrize("area", [holed_area(), CircleArea(center_ne_m=np.array([3.0, -4.0]),
                                                           radius_m=30.0)])
def test_grid_overlap_equals_the_decision_overlap(area):
    rng = np.random.default_rng(3)
    centres = rng.uniform(-60, 60, (40, 2))
    for r in (4.0, 15.0, 45.0):
        fast = grid_overlap(area, centres, r)
        slow = np.array([overlap_fraction(c, r, area) for c in centres])
        # shapely's 256-gon in overlap_fraction vs the exact formula: < 1e-4
        np.testing.assert_allclose(fast, slow, atol=2e-4)
    assert np.ptp(grid_overlap(area, centres, 15.0)) > 0.5       # the test spans 0..1


def test_points_inside_matches_shapely():
    area = PolygonArea(geometry=MultiPolygon([holed_area().geometry,
                                              Polygon([(60, 60), (80, 60), (70, 80)])]))
    pts = np.random.default_rng(4).uniform(-50, 90, (5000, 2))
    inside = points_inside(area, pts)
    np.testing.assert_array_equal(inside, contains_xy(area.geometry, pts[:, 1], pts[:, 0]))
    assert 0.2 < inside.mean() < 0.8
    circ = CircleArea(center_ne_m=np.array([1.0, 2.0]), radius_m=20.0)
    np.testing.assert_array_equal(points_inside(circ, pts),
                                  np.hypot(pts[:, 0] - 1.0, pts[:, 1] - 2.0) <= 20.0)


@pytest.mark.parametrize("area", [holed_area(), CircleArea(center_ne_m=np.array([0.0, 5.0]),
                                                           radius_m=25.0)])
def test_grid_probability_equals_brute_force(area):
    rng = np.random.default_rng(5)
    offsets = rng.normal([-10.0, 6.0], 9.0, (300, 2))
    north, east = np.linspace(-50, 60, 23), np.linspace(-45, 55, 19)
    fast = grid_probability(area, offsets, north, east)
    nn, ee = np.meshgrid(north, east, indexing="ij")
    slow = np.array([[points_inside(area, np.array([a, b]) + offsets).mean()
                      for a, b in zip(rn, re_, strict=True)] for rn, re_ in zip(nn, ee,
                                                                                strict=True)])
    np.testing.assert_allclose(fast, slow, atol=1e-12)
    assert fast.max() > 0.9 and fast.min() == 0.0


def test_region_polygon_of_a_known_field():
    x = np.linspace(-10, 10, 81)
    z = 1.0 - np.hypot(*np.meshgrid(x, x, indexing="ij")) / 8.0   # >= 0.5 inside r = 4
    reg = region_polygon(x, x, z, 0.5)
    assert reg.area == pytest.approx(math.pi * 16.0, rel=0.01)
    assert region_polygon(x, x, z, 2.0).is_empty


# ---------------------------------------------------------------------- analytic limit
def _calm_fall(carrier: Carrier) -> tuple[float, np.ndarray]:
    """Fall time and horizontal throw of the point-mass model in calm air."""
    calm = WindProfile.calm()
    rel = Release(latitude_deg=40.0, longitude_deg=116.0, height_m=HEIGHT_M,
                  velocity_ned_m_s=carrier.velocity_ned(calm, HEIGHT_M))
    pred = monte_carlo(rel, calm, AERO, SYSTEM, Uncertainty.none(), model="3dof",
                       settings=MonteCarloSettings(n_samples=2), nominal=False)
    return float(pred.times_s[0]), pred.impacts_ne_m[0]


@pytest.mark.parametrize("carrier", [Carrier(kind="balloon_free"),
                                     Carrier(kind="aircraft", heading_rad=math.radians(60.0),
                                             airspeed_m_s=35.0)])
def test_carp_is_target_minus_analytic_drift_and_throw(carrier):
    """Uniform wind W: the air-relative motion does not see W (Galilean invariance), so the
    impact is release + W T + throw with T and the throw of the calm-air fall; the CARP
    puts that on the area's centroid. 1 m tolerance (the issue's), met to ~1e-6 m."""
    w = np.array([2.5, -4.0])
    area = PolygonArea.from_ne([[-30, -40], [-30, 40], [30, 40], [30, -40]])
    plan = plan_release(area, FRAME, HEIGHT_M, uniform_wind(*w), AERO, SYSTEM,
                        carrier=carrier, uncertainty=Uncertainty.none(), model="3dof",
                        settings=MonteCarloSettings(n_samples=2), grid_points=60)
    t_fall, throw = _calm_fall(carrier)
    expected = area_centroid_ne_m(area) - w * t_fall - throw
    assert np.linalg.norm(plan.carp_ne_m - expected) < 1.0
    assert np.linalg.norm(plan.carp_ne_m - expected) < 1e-3   # what it really achieves
    assert plan.carp_probability == 1.0 and plan.method == METHOD_CLOUD
    if carrier.kind == "aircraft":
        assert np.linalg.norm(throw) > 50.0                   # the throw matters here
        v = plan.release_velocity_ned_m_s
        np.testing.assert_allclose(v[:2], 35.0 * np.array([math.cos(math.radians(60)),
                                                           math.sin(math.radians(60))]) + w)
        win = plan.windows["probability"]
        assert win.start_m < 0.0 < win.end_m
        assert win.start_s == pytest.approx(win.start_m / np.hypot(*v[:2]))
        # the probability-1 region is the area translated: chord through the CARP
        assert win.length_m > 50.0


# ------------------------------------------------------------- realistic clouds (shared)
@pytest.fixture(scope="module")
def wind():
    return WindProfile.from_speed_direction([10.0, 50.0, 150.0], [3.0, 4.5, 6.0],
                                            np.radians([290.0, 300.0, 310.0]))


@pytest.fixture(scope="module")
def settings():
    return MonteCarloSettings(n_samples=400, seed=11)


@pytest.fixture(scope="module")
def plan(wind, settings):
    return plan_release(holed_area(), FRAME, HEIGHT_M, wind, AERO, SYSTEM,
                        carrier=Carrier(kind="balloon_free"), model="3dof",
                        settings=settings, grid_points=120)


def test_region_boundaries_sit_at_the_threshold(plan):
    """Every boundary vertex of both regions has the criterion crossing its threshold within
    one grid spacing (direct evaluation on a +-h stencil around the vertex)."""
    h = max(plan.grid_spacing_m)
    offsets = plan.cloud.impacts_ne_m
    mean = offsets.mean(axis=0)
    stencil = np.array([(a, b) for a in (-h, 0, h) for b in (-h, 0, h)])
    for crit in (plan.go_rule, plan.probability):
        assert not crit.region.is_empty
        verts = np.concatenate([np.asarray(g.exterior.coords) for g in crit.region.geoms])
        for x, y in verts[:: max(len(verts) // 40, 1)]:
            pts = np.array([y, x]) + stencil
            if crit.name == "go_rule":
                vals = grid_overlap(plan.area, pts + mean, plan.radius_m)
            else:
                vals = np.array([points_inside(plan.area, p + offsets).mean() for p in pts])
            assert vals.min() <= crit.threshold <= vals.max(), (crit.name, x, y, vals)


def test_carp_maximises_probability(plan):
    assert plan.carp_probability == pytest.approx(plan.probability.values.max(), abs=1e-12)
    assert plan.probability.region.buffer(1e-6).contains(
        shape({"type": "Point", "coordinates": [plan.carp_ne_m[1], plan.carp_ne_m[0]]}))
    assert plan.go_rule.area_m2 > 0 and plan.probability.area_m2 > 0


def test_translation_invariance_against_direct_monte_carlo(plan, wind, settings):
    """Independent seeds: mean impact, radius and probability of direct runs equal the
    translated cloud's within 4 standard errors (sampling error only)."""
    ring = list(plan.probability.region.geoms[0].exterior.coords)
    points = [plan.carp_ne_m, (ring[0][1], ring[0][0]), (ring[len(ring) // 2][1],
                                                         ring[len(ring) // 2][0]),
              (40.0, -60.0)]
    checks = check_translation(plan, wind, AERO, SYSTEM, points, settings=settings,
                               model="3dof")
    for c in checks:
        assert c["mean_difference_m"] < 4.0 * c["mean_se_m"], c
        assert abs(c["radius_difference_m"]) < 4.0 * c["radius_se_m"], c
        assert abs(c["probability_direct"] - c["probability_translated"]) <= (
            4.0 * c["probability_se"] + 2.0 / settings.n_samples), c
    # common random numbers: the same seed at another release point gives the cloud
    # translated, to the millimetres of the two tangent planes
    p = np.array([35.0, -50.0])
    lat, lon = FRAME.to_geodetic(*p)
    rel = Release(latitude_deg=float(lat), longitude_deg=float(lon), height_m=HEIGHT_M,
                  velocity_ned_m_s=plan.release_velocity_ned_m_s)
    pred = monte_carlo(rel, wind, AERO, SYSTEM, model="3dof", settings=settings,
                       nominal=False)
    la, lo = pred.frame.to_geodetic(pred.impacts_ne_m[:, 0], pred.impacts_ne_m[:, 1])
    direct = FRAME.to_ned(la, lo)[:, :2]
    assert np.abs(direct - (p + plan.cloud.impacts_ne_m)).max() < 0.02


def test_quantile_se_matches_repeated_samples():
    rng = np.random.default_rng(8)
    radii, ses = [], []
    for _ in range(200):
        d = rng.normal(0.0, 5.0, (400, 2))
        radii.append(np.quantile(np.linalg.norm(d - d.mean(axis=0), axis=1), 0.95))
        ses.append(quantile_se(d, 0.95))
    assert np.mean(ses) == pytest.approx(np.std(radii), rel=0.25)


# ----------------------------------------------------------------------------- fallback
def test_horizontally_varying_wind_falls_back_to_the_direct_grid(wind, settings):
    s = MonteCarloSettings(n_samples=60, seed=11)
    same = StationWinds(positions_ne_m=[[0.0, -500.0], [0.0, 500.0]],
                        profiles=[wind, wind])
    area = holed_area()
    direct = plan_release(area, FRAME, HEIGHT_M, same, AERO, SYSTEM,
                          carrier=Carrier(kind="balloon_free"), model="3dof", settings=s,
                          direct_grid_points=7)
    assert direct.method == METHOD_DIRECT and "horizontally" in direct.method_reason
    assert direct.cloud is None
    # with identical stations the direct grid equals the translated cloud at its nodes
    cloud = plan_release(area, FRAME, HEIGHT_M, wind, AERO, SYSTEM,
                         carrier=Carrier(kind="balloon_free"), model="3dof", settings=s)
    ref = grid_probability(area, cloud.cloud.impacts_ne_m, direct.north_m, direct.east_m)
    assert np.abs(direct.probability.values - ref).max() <= 1.0 / s.n_samples + 1e-12
    assert direct.probability.values.max() > 0.5
    # a wind that really varies moves the answer: stronger wind in the west
    strong = WindProfile(altitude_m=wind.altitude_m, north_m_s=2.0 * wind.north_m_s,
                         east_m_s=2.0 * wind.east_m_s)
    varying = StationWinds(positions_ne_m=[[0.0, -300.0], [0.0, 300.0]],
                           profiles=[strong, wind])
    assert not np.allclose(varying.at(0.0, -100.0).velocity(50.0), wind.velocity(50.0))
    moved = plan_release(area, FRAME, HEIGHT_M, varying, AERO, SYSTEM,
                         carrier=Carrier(kind="balloon_free"), model="3dof", settings=s,
                         direct_grid_points=7)
    assert np.linalg.norm(moved.carp_ne_m - direct.carp_ne_m) > 1.0


def test_position_dependent_carrier_velocity_falls_back(wind):
    car = Carrier(kind="balloon_free", velocity_field=lambda n, e: (0.0, 0.02 * n, 0.0))
    plan = plan_release(holed_area(), FRAME, HEIGHT_M, wind, AERO, SYSTEM, carrier=car,
                        model="3dof", settings=MonteCarloSettings(n_samples=20),
                        direct_grid_points=4)
    assert plan.method == METHOD_DIRECT and "carrier velocity" in plan.method_reason


def test_bad_parameters():
    with pytest.raises(ParameterError, match="airspeed_m_s"):
        Carrier(kind="aircraft", airspeed_m_s=0.0)
    with pytest.raises(ParameterError, match="kind"):
        Carrier(kind="rocket")
    with pytest.raises(ParameterError, match="height_m"):
        plan_release(holed_area(), FRAME, -5.0, WindProfile.calm(), AERO, SYSTEM)
    with pytest.raises(ParameterError, match="does not cover"):
        plan_release(holed_area(), FRAME, 400.0, WindProfile.from_speed_direction(
            [10.0, 100.0], [3.0, 4.0], [0.0, 0.0]), AERO, SYSTEM)
    with pytest.raises(ParameterError, match="positions"):
        StationWinds(positions_ne_m=[[0.0, 0.0]], profiles=[])


# ------------------------------------------------------------------------------ GeoJSON
def test_geojson_is_valid_lonlat_and_round_trips(plan):
    from parafsi.cli._plan import region_geojson

    doc = region_geojson(plan)
    regions = [f for f in doc["features"] if "criterion" in f["properties"]]
    assert {f["properties"]["criterion"] for f in regions} == {"go_rule", "probability"}
    for feat in regions:
        geom = shape(feat["geometry"])
        assert geom.is_valid and geom.geom_type == "MultiPolygon"
        for poly in feat["geometry"]["coordinates"]:
            for k, ring in enumerate(poly):
                assert ring[0] == ring[-1] and len(ring) >= 4          # closed rings
                lon, lat = np.asarray(ring).T
                assert np.all(np.abs(lon - 116.0) < 0.01) and np.all(np.abs(lat - 40.0) < 0.01)
                # RFC 7946: exteriors counter-clockwise, holes clockwise
                signed = 0.5 * np.sum(lon[:-1] * lat[1:] - lon[1:] * lat[:-1])
                assert (signed > 0) == (k == 0)
        # back to metres: the same region
        crit = plan.go_rule if feat["properties"]["criterion"] == "go_rule" \
            else plan.probability
        back = []
        for poly in feat["geometry"]["coordinates"]:
            rings = []
            for ring in poly:
                lon, lat = np.asarray(ring).T
                ned = plan.frame.to_ned(lat, lon)
                rings.append(np.stack([ned[:, 1], ned[:, 0]], axis=1))
            back.append(Polygon(rings[0], rings[1:]))
        back = MultiPolygon(back)
        assert back.symmetric_difference(crit.region).area < 1e-4 * crit.area_m2
        assert feat["properties"]["area_m2"] == pytest.approx(crit.area_m2, rel=1e-6)
    carp = next(f for f in doc["features"] if f["properties"]["name"] == "CARP")
    lon, lat = carp["geometry"]["coordinates"]
    np.testing.assert_allclose(plan.frame.to_ned(lat, lon)[:2], plan.carp_ne_m, atol=1e-3)
