"""Release planning: the release region, the computed air release point (CARP) and the window.

The inverse of :func:`~parafsi.dynamics.montecarlo.monte_carlo` + :func:`decide_release`:
instead of "where does a release here land", *which* release points at height H are
acceptable, and which one is best.

Two criteria, both reported:

* **GO rule** -- the release point's predicted target circle (centre = mean impact, radius =
  the ``circle_probability`` quantile of the radial miss) has at least ``go_threshold`` of
  its area inside the landing area: the rule of ``parafsi predict`` and ``parafsi watch``.
* **probability** -- the fraction of Monte Carlo impacts inside the landing area is at
  least ``landing_probability`` (0.95).

The CARP maximises the probability of landing inside; ties (a plateau of probability 1 in
a large area) are broken by the distance of the mean impact from the area's centroid.

**Translation invariance.** With a wind that depends on height only and a release velocity
that does not depend on where the carrier is, a release displaced by ``p`` on the flat
ground has its impact cloud displaced rigidly by ``p`` (the same equations with the same
inputs, shifted). One cloud ``d_i`` (impacts minus release point) then gives every release
point: the impacts of a release at ``p`` are ``p + d_i``, so the probability grid is the
count of translated copies ``A - d_i`` of the landing area covering each grid node (exact
point-in-polygon by scanlines) and the GO-rule grid is the exact disc-area overlap of the
circle of radius R at ``p + mean(d)`` (lens formula for circles, edge-sum formula for
polygons). Where that does not hold (a :class:`StationWinds` wind varying horizontally, a
position-dependent carrier velocity) :func:`plan_release` runs a Monte Carlo at every node
of a coarser grid instead, and says so (``Plan.method``).

Coordinates: the *plan frame* is the :class:`LocalFrame` tangent at the landing area's
centroid; points are (north, east) [m] there, x = east, y = north for shapely.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError
from .._validation import check_integer, check_interval, check_positive
from .decision import CircleArea, PolygonArea, overlap_fraction
from .geodesy import LocalFrame
from .montecarlo import MonteCarloSettings, Prediction, Uncertainty, monte_carlo
from .parameters import DescentSystem, Release
from .wind import WindProfile

__all__ = [
    "CARRIERS",
    "Carrier",
    "Plan",
    "PlanCriterion",
    "ReleaseWindow",
    "StationWinds",
    "area_centroid_ne_m",
    "check_translation",
    "grid_overlap",
    "grid_probability",
    "is_circle_area",
    "plan_release",
    "points_inside",
    "quantile_se",
    "region_polygon",
    "release_window",
]

#: Carrier kinds and how their release velocity follows from the wind at the release height.
CARRIERS = ("balloon_tethered", "balloon_free", "aircraft")
#: Method names written to ``plan.json``.
METHOD_CLOUD = "translated_cloud"
METHOD_DIRECT = "direct_grid"


# ----------------------------------------------------------------------------- carriers
@dataclass(frozen=True, kw_only=True, slots=True)
class Carrier:
    """The platform the payload leaves and its ground velocity at release.

    Parameters
    ----------
    kind : {"balloon_tethered", "balloon_free", "aircraft"}
        At rest over the ground, drifting with the wind at the release height, or an
        aircraft in level flight (airspeed along the heading plus the wind).
    heading_rad : float, default: 0.0
        Aircraft heading, clockwise from north [rad] (aircraft only).
    airspeed_m_s : float, default: 0.0
        Aircraft true airspeed [m/s], > 0 for an aircraft.
    velocity_field : callable, optional
        ``velocity_field(north_m, east_m) -> (vn, ve, vd)`` [m/s]: a release velocity that
        depends on the position (plan frame); it replaces the rule of ``kind`` and forces
        the direct grid evaluation.
    """

    kind: str = "balloon_tethered"
    heading_rad: float = 0.0
    airspeed_m_s: float = 0.0
    velocity_field: Callable[[float, float], ArrayLike] | None = None

    def __post_init__(self) -> None:
        if self.kind not in CARRIERS:
            raise ParameterError(f"Carrier: 'kind' must be one of {', '.join(CARRIERS)}. "
                                 f"Got {self.kind!r}.")
        if not math.isfinite(self.heading_rad):
            raise ParameterError(f"Carrier: 'heading_rad' must be finite. Got "
                                 f"{self.heading_rad!r} rad.")
        if self.kind == "aircraft":
            check_positive("Carrier", "airspeed_m_s", self.airspeed_m_s, unit="m/s")

    @property
    def position_dependent(self) -> bool:
        """True when the release velocity depends on where the release happens."""
        return self.velocity_field is not None

    def velocity_ned(self, wind: WindProfile, height_m: float, north_m: float = 0.0,
                     east_m: float = 0.0) -> NDArray[np.float64]:
        """Ground velocity at release (north, east, down) [m/s].

        Parameters
        ----------
        wind : WindProfile
            The wind at the release point.
        height_m : float
            Release height above ground [m].
        north_m, east_m : float, default: 0.0
            Release position in the plan frame [m] (used by ``velocity_field`` only).
        """
        if self.velocity_field is not None:
            v = np.asarray(self.velocity_field(north_m, east_m), float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ParameterError("Carrier.velocity_field must return 3 finite numbers "
                                     f"(north, east, down) in m/s. Got {v!r}.")
            return v
        v = np.zeros(3)
        if self.kind in ("balloon_free", "aircraft"):
            v[:2] = wind.velocity(height_m)
        if self.kind == "aircraft":
            v[0] += self.airspeed_m_s * math.cos(self.heading_rad)
            v[1] += self.airspeed_m_s * math.sin(self.heading_rad)
        return v


# ------------------------------------------------------------------ horizontally varying wind
@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class StationWinds:
    """A wind that varies horizontally: profiles measured at several stations.

    The profile at a release point is the inverse-distance-squared weighted mean of the
    stations' north/east components on the union of their levels (a station closer than
    1 m is taken as is). The descent of one release uses the profile at its release point
    (the footprint of one descent, tens to a few hundred metres, is small against the
    station spacing). This breaks translation invariance: :func:`plan_release` evaluates
    such a wind on the direct grid.

    Parameters
    ----------
    positions_ne_m : array_like, shape (n, 2)
        Station positions (north, east) in the plan frame [m].
    profiles : sequence of WindProfile
        One profile per station.
    """

    positions_ne_m: NDArray[np.float64]
    profiles: tuple[WindProfile, ...]

    def __post_init__(self) -> None:
        pos = np.asarray(self.positions_ne_m, float).reshape(-1, 2)
        if len(pos) != len(self.profiles) or len(pos) < 1 or not np.all(np.isfinite(pos)):
            raise ParameterError("StationWinds: need one finite (north, east) position [m] "
                                 f"per profile. Got {len(pos)} positions and "
                                 f"{len(self.profiles)} profiles.")
        object.__setattr__(self, "positions_ne_m", pos)
        object.__setattr__(self, "profiles", tuple(self.profiles))

    def at(self, north_m: float, east_m: float) -> WindProfile:
        """The profile at a point of the plan frame.

        Parameters
        ----------
        north_m, east_m : float
            The point (plan frame) [m].
        """
        d = np.hypot(self.positions_ne_m[:, 0] - north_m, self.positions_ne_m[:, 1] - east_m)
        if d.min() < 1.0:
            return self.profiles[int(d.argmin())]
        w = 1.0 / d**2
        w /= w.sum()
        levels = np.unique(np.concatenate([p.altitude_m for p in self.profiles]))
        comps = sum(wi * p.velocity(levels) for wi, p in zip(w, self.profiles, strict=True))
        return WindProfile(altitude_m=levels, north_m_s=comps[0], east_m_s=comps[1],
                           roughness_length_m=self.profiles[0].roughness_length_m)


# ------------------------------------------------------------------------- area geometry
def is_circle_area(area: Any) -> bool:
    """A circular area (by type, or anything with a centre and a radius and no polygon).

    Parameters
    ----------
    area : object
        A landing area.
    """
    return isinstance(area, CircleArea) or (
        not isinstance(area, PolygonArea) and hasattr(area, "radius_m")
        and hasattr(area, "center_ne_m"))


def _polygon_edges(area: PolygonArea) -> NDArray[np.float64]:
    """Every ring edge (x1, y1, x2, y2) [m], exterior rings counter-clockwise, holes
    clockwise (so signed sums give areas)."""
    from shapely.geometry.polygon import orient

    edges = []
    for poly in getattr(area.geometry, "geoms", [area.geometry]):
        poly = orient(poly, 1.0)
        for ring in (poly.exterior, *poly.interiors):
            c = np.asarray(ring.coords)[:, :2]
            edges.append(np.concatenate([c[:-1], c[1:]], axis=1))
    return np.concatenate(edges, axis=0)


def _scan_intervals(area: CircleArea | PolygonArea, y: NDArray[np.float64]
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Inside intervals ``[start, end]`` in x (east) of the area on horizontal lines ``y``.

    Returns arrays of shape ``y.shape + (k,)``; missing intervals are NaN.
    """
    if is_circle_area(area):
        cy, cx = area.center_ne_m
        s2 = area.radius_m**2 - (y - cy) ** 2
        s = np.sqrt(np.where(s2 >= 0.0, s2, np.nan))
        return (cx - s)[..., None], (cx + s)[..., None]
    e = _polygon_edges(area)
    x1, y1, x2, y2 = (c.reshape((1,) * y.ndim + (-1,)) for c in e.T)
    yy = y[..., None]
    crosses = (y1 <= yy) != (y2 <= yy)                 # half-open: each vertex counted once
    with np.errstate(divide="ignore", invalid="ignore"):
        x = x1 + (yy - y1) * (x2 - x1) / (y2 - y1)
    x = np.sort(np.where(crosses, x, np.nan), axis=-1)   # NaN last; crossings come in pairs
    if x.shape[-1] % 2:
        x = np.concatenate([x, np.full((*x.shape[:-1], 1), np.nan)], axis=-1)
    return x[..., 0::2], x[..., 1::2]


def points_inside(area: CircleArea | PolygonArea, points_ne_m: ArrayLike
                  ) -> NDArray[np.bool_]:
    """Whether each (north, east) point [m] lies inside the area (boundary inside).

    Parameters
    ----------
    area : CircleArea or PolygonArea
        The landing area (plan frame).
    points_ne_m : array_like, shape (..., 2)
        The points (north, east) [m].
    """
    p = np.asarray(points_ne_m, float)
    a, b = _scan_intervals(area, p[..., 0])
    x = p[..., 1][..., None]
    return np.any((x >= a) & (x <= b), axis=-1)


def grid_probability(area: CircleArea | PolygonArea, offsets_ne_m: ArrayLike,
                     north_m: ArrayLike, east_m: ArrayLike) -> NDArray[np.float64]:
    """Fraction of a translated impact cloud inside the area, for every grid node.

    Node ``(j, k)`` is the release point ``(north_m[j], east_m[k])``; its impacts are that
    point plus ``offsets_ne_m``. Exact point-in-area counts: for each offset and grid row the
    area's inside intervals are turned into column ranges (a difference array summed along
    the row), so the cost is (offsets x rows x edges), not (offsets x nodes).

    Parameters
    ----------
    area : CircleArea or PolygonArea
        The landing area (plan frame).
    offsets_ne_m : array_like, shape (n, 2)
        Impacts minus release point (north, east) [m].
    north_m, east_m : array_like
        Uniformly spaced, increasing grid coordinates [m] (rows, columns).

    Returns
    -------
    ndarray, shape (len(north_m), len(east_m))
    """
    d = np.asarray(offsets_ne_m, float).reshape(-1, 2)
    yn, xe = np.asarray(north_m, float), np.asarray(east_m, float)
    nj, nk = yn.size, xe.size
    hx = (xe[-1] - xe[0]) / (nk - 1) if nk > 1 else 1.0
    rows = yn[None, :] + d[:, 0:1]                             # (n, J)
    a, b = _scan_intervals(area, rows)                         # (n, J, m)
    dx = d[:, 1][:, None, None]
    with np.errstate(invalid="ignore"):
        k0 = np.ceil((a - dx - xe[0]) / hx - 1e-9)
        k1 = np.floor((b - dx - xe[0]) / hx + 1e-9) + 1.0
    ok = np.isfinite(k0) & np.isfinite(k1)
    k0 = np.clip(np.where(ok, k0, 0.0), 0, nk).astype(np.int64)
    k1 = np.clip(np.where(ok, k1, 0.0), 0, nk).astype(np.int64)
    ok &= k1 > k0
    j = np.broadcast_to(np.arange(nj)[None, :, None], k0.shape)
    diff = np.bincount((j * (nk + 1) + k0)[ok], minlength=nj * (nk + 1)).astype(float)
    diff -= np.bincount((j * (nk + 1) + k1)[ok], minlength=nj * (nk + 1))
    return np.cumsum(diff.reshape(nj, nk + 1), axis=1)[:, :nk] / len(d)


def _disc_polygon_area(cx: NDArray, cy: NDArray, r: float, edges: NDArray) -> NDArray:
    """Exact area of disc (centre (cx, cy), radius r) intersected with a polygon, given its
    oriented edges: the sum over edges of the signed area of disc ∩ triangle(centre, a, b)
    (outside parts are circular sectors, the inside part a triangle)."""
    total = np.zeros(np.shape(cx))
    for x1, y1, x2, y2 in edges:
        ax, ay = x1 - cx, y1 - cy
        bx, by = x2 - cx, y2 - cy
        dx, dy = bx - ax, by - ay
        dd = dx * dx + dy * dy
        ad = ax * dx + ay * dy
        disc = ad * ad - dd * (ax * ax + ay * ay - r * r)
        sq = np.sqrt(np.maximum(disc, 0.0))
        s1 = np.where(disc > 0.0, np.clip((-ad - sq) / dd, 0.0, 1.0), 1.0)
        s2 = np.where(disc > 0.0, np.clip((-ad + sq) / dd, 0.0, 1.0), 1.0)
        p1x, p1y = ax + s1 * dx, ay + s1 * dy
        p2x, p2y = ax + s2 * dx, ay + s2 * dy
        total += 0.5 * r * r * np.arctan2(ax * p1y - ay * p1x, ax * p1x + ay * p1y)
        total += 0.5 * (p1x * p2y - p1y * p2x)
        total += 0.5 * r * r * np.arctan2(p2x * by - p2y * bx, p2x * bx + p2y * by)
    return total


def grid_overlap(area: CircleArea | PolygonArea, centres_ne_m: ArrayLike, radius_m: float
                 ) -> NDArray[np.float64]:
    """Fraction of circles of radius ``radius_m`` inside the area, for many centres.

    The GO rule's overlap (:func:`~parafsi.dynamics.decision.overlap_fraction`) vectorised
    and exact: the lens formula for a circular area, the disc-polygon edge sum for polygons
    (shapely's 256-gon in ``overlap_fraction`` differs by < 1e-4).

    Parameters
    ----------
    area : CircleArea or PolygonArea
        The landing area (plan frame).
    centres_ne_m : array_like, shape (..., 2)
        Circle centres (north, east) [m].
    radius_m : float
        Circle radius [m], > 0.
    """
    check_positive("grid_overlap", "radius_m", radius_m, unit="m")
    c = np.asarray(centres_ne_m, float)
    r = float(radius_m)
    if is_circle_area(area):
        big = area.radius_m
        d = np.hypot(c[..., 0] - area.center_ne_m[0], c[..., 1] - area.center_ne_m[1])
        with np.errstate(divide="ignore", invalid="ignore"):
            a1 = r * r * np.arccos(np.clip((d * d + r * r - big * big) / (2 * d * r), -1, 1))
            a2 = big * big * np.arccos(np.clip((d * d + big * big - r * r) / (2 * d * big),
                                               -1, 1))
            a3 = 0.5 * np.sqrt(np.maximum((-d + r + big) * (d + r - big) * (d - r + big)
                                          * (d + r + big), 0.0))
        lens = np.where(d >= r + big, 0.0,
                        np.where(d <= abs(big - r), math.pi * min(r, big) ** 2,
                                 a1 + a2 - a3))
        return lens / (math.pi * r * r)
    inter = _disc_polygon_area(c[..., 1], c[..., 0], r, _polygon_edges(area))
    return np.clip(inter / (math.pi * r * r), 0.0, 1.0)


# --------------------------------------------------------------------------- regions
def region_polygon(north_m: ArrayLike, east_m: ArrayLike, values: ArrayLike,
                   threshold: float):
    """The set ``values >= threshold`` of a grid as a shapely (Multi)Polygon (x = east,
    y = north [m]); marching squares with linear interpolation (contourpy), so the boundary
    is within one grid spacing of the true level set. Empty when no node reaches it.

    Parameters
    ----------
    north_m, east_m : array_like
        Grid coordinates [m] (rows, columns).
    values : array_like, shape (len(north_m), len(east_m))
        The criterion on the grid.
    threshold : float
        The level.
    """
    import contourpy
    from shapely.geometry import MultiPolygon, Polygon
    from shapely.validation import make_valid

    z = np.asarray(values, float)
    if not np.any(z >= threshold):
        return MultiPolygon()
    x, y = np.meshgrid(np.asarray(east_m, float), np.asarray(north_m, float))
    top = max(float(np.nanmax(z)), threshold) + 1.0
    gen = contourpy.contour_generator(x, y, z, fill_type=contourpy.FillType.OuterOffset)
    points, offsets = gen.filled(threshold, top)
    polys = []
    for pts, off in zip(points, offsets, strict=True):
        rings = [pts[off[i]:off[i + 1]] for i in range(len(off) - 1)]
        rings = [r for r in rings if len(r) >= 4]
        if rings:
            polys.append(Polygon(rings[0], rings[1:]))
    geom = make_valid(MultiPolygon(polys)) if polys else MultiPolygon()
    parts = [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon"
             and g.area > 0.0]
    return MultiPolygon(parts)


@dataclass(frozen=True, kw_only=True, slots=True)
class ReleaseWindow:
    """The interval of the carrier's straight track through the CARP inside a region.

    Attributes
    ----------
    start_m, end_m : float
        Along-track distance of entry and exit from the CARP [m] (negative: before).
    start_s, end_s : float
        The same in time at the ground speed [s] (negative: before the CARP).
    ground_speed_m_s : float
        Carrier ground speed [m/s].
    track_rad : float
        Ground track, clockwise from north [rad].
    """

    start_m: float
    end_m: float
    start_s: float
    end_s: float
    ground_speed_m_s: float
    track_rad: float

    @property
    def length_m(self) -> float:
        """Window length along the track [m]."""
        return self.end_m - self.start_m

    @property
    def duration_s(self) -> float:
        """Window duration [s]."""
        return self.end_s - self.start_s


def release_window(region, carp_ne_m: ArrayLike, velocity_ne_m_s: ArrayLike
                   ) -> ReleaseWindow | None:
    """The along-track interval through the CARP inside ``region`` (None when the carrier
    is at rest, the region is empty or the track through the CARP misses it).

    Parameters
    ----------
    region : shapely geometry
        The release region (x = east, y = north [m]).
    carp_ne_m : array_like, shape (2,)
        The CARP (north, east) [m].
    velocity_ne_m_s : array_like, shape (2,)
        Carrier ground velocity (north, east) [m/s].
    """
    from shapely.geometry import LineString, Point

    v = np.asarray(velocity_ne_m_s, float)[:2]
    speed = float(np.hypot(*v))
    if speed < 1e-9 or region.is_empty:
        return None
    u = v / speed
    c = np.asarray(carp_ne_m, float)
    minx, miny, maxx, maxy = region.bounds
    reach = float(np.hypot(maxx - minx, maxy - miny) + np.hypot(
        c[1] - 0.5 * (minx + maxx), c[0] - 0.5 * (miny + maxy))) + 1.0
    a, b = c - reach * u, c + reach * u
    inter = LineString([(a[1], a[0]), (b[1], b[0])]).intersection(region)
    segs = [g for g in getattr(inter, "geoms", [inter]) if g.geom_type == "LineString"
            and not g.is_empty]
    if not segs:
        return None
    carp = Point(c[1], c[0])
    seg = min(segs, key=lambda g: g.distance(carp))
    s = [float(np.dot(np.array([y, x]) - c, u)) for x, y in seg.coords]
    s0, s1 = min(s), max(s)
    return ReleaseWindow(start_m=s0, end_m=s1, start_s=s0 / speed, end_s=s1 / speed,
                         ground_speed_m_s=speed,
                         track_rad=math.atan2(u[1], u[0]) % (2 * math.pi))


# ------------------------------------------------------------------------------ plan
@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class PlanCriterion:
    """One release-region criterion on the grid.

    Attributes
    ----------
    name : str
        ``"go_rule"`` or ``"probability"``.
    threshold : float
        The level the region's points reach [-].
    values : ndarray, shape (n_north, n_east)
        The criterion at every grid node [-].
    region : shapely MultiPolygon
        ``values >= threshold`` (x = east, y = north [m], plan frame).
    """

    name: str
    threshold: float
    values: NDArray[np.float64]
    region: Any

    @property
    def area_m2(self) -> float:
        """Region area [m2]."""
        return float(self.region.area)


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class Plan:
    """Result of :func:`plan_release`.

    Attributes
    ----------
    frame : LocalFrame
        The plan frame (tangent at the landing area's centroid).
    area : CircleArea or PolygonArea
        The landing area in that frame.
    height_m : float
        Release height above ground [m].
    carrier : Carrier
    method : str
        ``"translated_cloud"`` or ``"direct_grid"``.
    method_reason : str
        Why that method was used.
    north_m, east_m : ndarray
        Grid coordinates of release points [m].
    go_rule, probability : PlanCriterion
        The two release regions.
    carp_ne_m : ndarray, shape (2,)
        The computed air release point [m].
    carp_probability : float
        Probability of landing inside for a release at the CARP [-].
    carp_overlap : float
        GO-rule overlap at the CARP [-].
    carp_mean_impact_ne_m : ndarray, shape (2,)
        Mean impact of a release at the CARP [m].
    carp_impacts_ne_m : ndarray, shape (n, 2)
        Impact cloud of a release at the CARP [m].
    radius_m : float
        Target-circle radius at the CARP [m].
    circle_probability : float
        Its probability content [-].
    release_velocity_ned_m_s : ndarray, shape (3,)
        Carrier ground velocity at the CARP [m/s].
    cloud : Prediction or None
        The one Monte Carlo cloud (translated-cloud method).
    n_samples : int
        Monte Carlo samples per release point.
    grid_seconds : float
        Wall time of the grid evaluation after the cloud(s) [s].
    cloud_seconds : float
        Wall time of the Monte Carlo run(s) [s].
    windows : dict
        ``{"go_rule": ReleaseWindow | None, "probability": ...}`` along the carrier's
        track through the CARP; empty for a carrier at rest.
    """

    frame: LocalFrame
    area: CircleArea | PolygonArea
    height_m: float
    carrier: Carrier
    method: str
    method_reason: str
    north_m: NDArray[np.float64]
    east_m: NDArray[np.float64]
    go_rule: PlanCriterion
    probability: PlanCriterion
    carp_ne_m: NDArray[np.float64]
    carp_probability: float
    carp_overlap: float
    carp_mean_impact_ne_m: NDArray[np.float64]
    carp_impacts_ne_m: NDArray[np.float64]
    radius_m: float
    circle_probability: float
    release_velocity_ned_m_s: NDArray[np.float64]
    cloud: Prediction | None = None
    n_samples: int = 0
    grid_seconds: float = 0.0
    cloud_seconds: float = 0.0
    windows: dict[str, ReleaseWindow | None] = field(default_factory=dict)

    @property
    def grid_spacing_m(self) -> tuple[float, float]:
        """(north, east) spacing of the grid [m]."""
        return (float(self.north_m[1] - self.north_m[0]),
                float(self.east_m[1] - self.east_m[0]))

    @property
    def carp_latlon_deg(self) -> tuple[float, float]:
        """CARP latitude and longitude [deg]."""
        lat, lon = self.frame.to_geodetic(self.carp_ne_m[0], self.carp_ne_m[1])
        return float(lat), float(lon)


def area_centroid_ne_m(area: CircleArea | PolygonArea) -> NDArray[np.float64]:
    """Centroid (north, east) of a landing area [m].

    Parameters
    ----------
    area : CircleArea or PolygonArea
        The landing area.
    """
    if is_circle_area(area):
        return np.asarray(area.center_ne_m, float).copy()
    c = area.geometry.centroid
    return np.array([c.y, c.x])


def _grid_axes(area, offsets: NDArray, n: int, margin: float
               ) -> tuple[NDArray, NDArray]:
    """Release points p for which p + d_i can reach the area: area bounds minus the cloud's
    bounds, with a margin of ``margin`` times the span on each side."""
    if is_circle_area(area):
        (cn, ce), r = area.center_ne_m, area.radius_m
        lo, hi = np.array([cn - r, ce - r]), np.array([cn + r, ce + r])
    else:
        minx, miny, maxx, maxy = area.geometry.bounds
        lo, hi = np.array([miny, minx]), np.array([maxy, maxx])
    lo = lo - offsets.max(axis=0)
    hi = hi - offsets.min(axis=0)
    span = np.maximum(hi - lo, 1.0)
    side = float(span.max()) * (1.0 + 2.0 * margin)     # square cells
    mid = 0.5 * (lo + hi)
    return (np.linspace(mid[0] - side / 2, mid[0] + side / 2, n),
            np.linspace(mid[1] - side / 2, mid[1] + side / 2, n))


def _radius(offsets: NDArray, probability: float) -> tuple[NDArray, float]:
    mean = offsets.mean(axis=0)
    return mean, float(np.quantile(np.linalg.norm(offsets - mean, axis=1), probability))


def _choose_carp(north, east, prob, mean_impacts, centroid) -> tuple[int, int]:
    """Grid node of maximal probability; ties by the mean impact's distance from the
    centroid."""
    best = prob >= prob.max() - 1e-12
    dist = np.hypot(mean_impacts[..., 0] - centroid[0], mean_impacts[..., 1] - centroid[1])
    j, k = np.unravel_index(np.argmin(np.where(best, dist, np.inf)), prob.shape)
    return int(j), int(k)


def plan_release(area: CircleArea | PolygonArea, frame: LocalFrame, height_m: float,
                 wind: WindProfile | StationWinds, table: Any, system: DescentSystem, *,
                 carrier: Carrier | None = None, uncertainty: Uncertainty | None = None,
                 settings: MonteCarloSettings | None = None, go_threshold: float = 0.8,
                 landing_probability: float = 0.95, atmosphere: Any = None,
                 model: str = "9dof", grid_points: int = 200, direct_grid_points: int = 15,
                 margin: float = 0.05, force_direct: bool = False,
                 progress: Callable[[int, int], None] | None = None) -> Plan:
    """Release regions, CARP and release window for a release at height ``height_m``.

    Parameters
    ----------
    area : CircleArea or PolygonArea
        Landing area in ``frame``.
    frame : LocalFrame
        The plan frame (ground origin; usually at the area's centroid).
    height_m : float
        Release height above ground [m], > 0.
    wind : WindProfile or StationWinds
        Best-estimate wind; a :class:`StationWinds` varies horizontally.
    table : AeroTable, AnalyticAero or AeroData
        Aerodynamics.
    system : DescentSystem
        The parachute-payload system.
    carrier : Carrier, optional
        Default a tethered balloon (at rest).
    uncertainty : Uncertainty, optional
        Monte Carlo uncertainties (default :class:`Uncertainty` ()).
    settings : MonteCarloSettings, optional
        Samples, seed, circle probability, step (default :class:`MonteCarloSettings` ()).
    go_threshold : float, default: 0.8
        GO-rule threshold: fraction of the target circle inside the area [-].
    landing_probability : float, default: 0.95
        Level of the probability region [-], in (0, 1].
    atmosphere : Atmosphere, optional
        Default ISA.
    model : {"9dof", "6dof", "3dof"}, default: "9dof"
        Descent model.
    grid_points : int, default: 200
        Grid nodes per side of the translated-cloud evaluation.
    direct_grid_points : int, default: 15
        Grid nodes per side of the direct evaluation (one Monte Carlo per node).
    margin : float, default: 0.05
        Extra grid extent on each side, as a fraction of the reachable span [-].
    force_direct : bool, default: False
        Use the direct grid even where translation invariance holds (validation).
    progress : callable, optional
        ``progress(done, total)`` over the Monte Carlo runs.

    Returns
    -------
    Plan

    Raises
    ------
    ParameterError
        Bad parameters, or a wind profile that does not cover ``height_m`` (the GO rule's
        wind coverage, :meth:`WindProfile.coverage`).
    """
    check_positive("plan_release", "height_m", height_m, unit="m")
    check_interval("plan_release", "go_threshold", go_threshold, low=0.0, high=1.0)
    check_interval("plan_release", "landing_probability", landing_probability, low=0.0,
                   high=1.0, closed=(False, True))
    check_integer("plan_release", "grid_points", grid_points, minimum=3)
    check_integer("plan_release", "direct_grid_points", direct_grid_points, minimum=3)
    carrier = Carrier() if carrier is None else carrier
    s = MonteCarloSettings() if settings is None else settings
    varying = isinstance(wind, StationWinds)
    for prof in (wind.profiles if varying else (wind,)):
        cover = prof.coverage(height_m)
        if not cover.ok:
            raise ParameterError(
                f"plan_release: the wind profile does not cover the release height "
                f"{height_m:g} m ({cover.reason}); the GO rule of parafsi predict and watch "
                f"is NO-GO ({cover.code}) there, so no release region can be planned.")
    if varying:
        method, why = METHOD_DIRECT, ("the wind varies horizontally (station profiles), so "
                                      "the impact cloud does not move rigidly with the "
                                      "release point: one Monte Carlo per grid node")
    elif carrier.position_dependent:
        method, why = METHOD_DIRECT, ("the carrier velocity depends on the release "
                                      "position: one Monte Carlo per grid node")
    elif force_direct:
        method, why = METHOD_DIRECT, "direct evaluation requested"
    else:
        method, why = METHOD_CLOUD, (
            "wind depends on height only and the carrier velocity is fixed, so the impact "
            "cloud moves rigidly with the release point: one Monte Carlo cloud, translated "
            "over the grid")
    centroid = area_centroid_ne_m(area)

    def cloud_at(p_ne: NDArray, seed_offset: int = 0) -> Prediction:
        w = wind.at(float(p_ne[0]), float(p_ne[1])) if varying else wind
        lat, lon = frame.to_geodetic(p_ne[0], p_ne[1])
        v = carrier.velocity_ned(w, height_m, float(p_ne[0]), float(p_ne[1]))
        rel = Release(latitude_deg=float(lat), longitude_deg=float(lon), height_m=height_m,
                      velocity_ned_m_s=v, heading_rad=carrier.heading_rad)
        st = s if not seed_offset else _with_seed(s, s.seed + seed_offset)
        return monte_carlo(rel, w, table, system, uncertainty, atmosphere=atmosphere,
                           model=model, settings=st, nominal=False)

    t0 = time.perf_counter()
    # the cloud at the area's centroid sizes the grid (and is the whole answer when invariant)
    first = cloud_at(centroid)
    if progress is not None:
        progress(1, 1 if method == METHOD_CLOUD else 1 + direct_grid_points**2)
    offsets = first.impacts_ne_m
    n_side = grid_points if method == METHOD_CLOUD else direct_grid_points
    north, east = _grid_axes(area, offsets, n_side, margin)
    cloud_seconds = time.perf_counter() - t0
    if method == METHOD_CLOUD:
        t1 = time.perf_counter()
        mean_d, radius = _radius(offsets, s.probability)
        prob = grid_probability(area, offsets, north, east)
        nn, ee = np.meshgrid(north, east, indexing="ij")
        means = np.stack([nn + mean_d[0], ee + mean_d[1]], axis=-1)
        over = grid_overlap(area, means, max(radius, 1e-6))
        j, k = _choose_carp(north, east, prob, means, centroid)
        carp = np.array([north[j], east[k]])
        # the tie-break optimum off the grid: the mean impact on the centroid
        target = centroid - mean_d
        p_target = float(grid_probability(area, offsets, target[:1], target[1:])[0, 0])
        if p_target >= prob[j, k] - 1e-12:
            carp = target
        go_region = region_polygon(north, east, over, go_threshold)
        prob_region = region_polygon(north, east, prob, landing_probability)
        grid_seconds = time.perf_counter() - t1
        carp_offsets = offsets
        velocity = carrier.velocity_ned(wind, height_m)
        cloud = first
    else:
        prob = np.empty((n_side, n_side))
        over = np.empty((n_side, n_side))
        means = np.empty((n_side, n_side, 2))
        clouds: dict[tuple[int, int], NDArray] = {}
        radius_grid = np.empty((n_side, n_side))
        total = 1 + n_side * n_side
        t1 = time.perf_counter()
        for j, pn in enumerate(north):
            for k, pe in enumerate(east):
                p = np.array([pn, pe])
                pred = cloud_at(p)
                # offsets from the release point; the prediction's tangent plane (under the
                # release) and the plan frame's differ by ~|p| |d| / R_earth (mm here)
                d = pred.impacts_ne_m
                pts = p + d
                clouds[j, k] = d
                prob[j, k] = float(points_inside(area, pts).mean())
                m, r = _radius(d, s.probability)
                means[j, k] = p + m
                radius_grid[j, k] = r
                over[j, k] = overlap_fraction(p + m, max(r, 1e-6), area)
                if progress is not None:
                    progress(2 + j * n_side + k, total)
        cloud_seconds += time.perf_counter() - t1
        t2 = time.perf_counter()
        j, k = _choose_carp(north, east, prob, means, centroid)
        carp = np.array([north[j], east[k]])
        carp_offsets = clouds[j, k]
        radius = float(radius_grid[j, k])
        go_region = region_polygon(north, east, over, go_threshold)
        prob_region = region_polygon(north, east, prob, landing_probability)
        grid_seconds = time.perf_counter() - t2
        w = wind.at(float(carp[0]), float(carp[1])) if varying else wind
        velocity = carrier.velocity_ned(w, height_m, float(carp[0]), float(carp[1]))
        cloud = None
    carp_pts = carp + carp_offsets
    carp_mean = carp_pts.mean(axis=0)
    carp_prob = float(points_inside(area, carp_pts).mean())
    carp_over = float(grid_overlap(area, carp_mean, max(radius, 1e-6)))
    windows = {}
    if np.hypot(*velocity[:2]) > 1e-9:
        windows = {"go_rule": release_window(go_region, carp, velocity[:2]),
                   "probability": release_window(prob_region, carp, velocity[:2])}
    return Plan(frame=frame, area=area, height_m=height_m, carrier=carrier, method=method,
                method_reason=why, north_m=north, east_m=east,
                go_rule=PlanCriterion(name="go_rule", threshold=go_threshold, values=over,
                                      region=go_region),
                probability=PlanCriterion(name="probability", threshold=landing_probability,
                                          values=prob, region=prob_region),
                carp_ne_m=carp, carp_probability=carp_prob, carp_overlap=carp_over,
                carp_mean_impact_ne_m=carp_mean, carp_impacts_ne_m=carp_pts,
                radius_m=radius, circle_probability=s.probability,
                release_velocity_ned_m_s=velocity, cloud=cloud, n_samples=len(carp_offsets),
                grid_seconds=grid_seconds, cloud_seconds=cloud_seconds, windows=windows)


def _with_seed(s: MonteCarloSettings, seed: int) -> MonteCarloSettings:
    import dataclasses

    return dataclasses.replace(s, seed=seed)


def check_translation(plan: Plan, wind: WindProfile, table: Any, system: DescentSystem,
                      points_ne_m: Sequence[ArrayLike], *,
                      uncertainty: Uncertainty | None = None,
                      settings: MonteCarloSettings | None = None, atmosphere: Any = None,
                      model: str = "9dof") -> list[dict[str, float]]:
    """Direct Monte Carlo runs at release points against the translated cloud.

    Each run uses an independent seed (``seed + 1 + i``), so the differences are pure
    sampling error when the invariance holds: the mean impact's difference is compared with
    its standard error ``sqrt(diag(C) (1/n + 1/n))`` and the radius difference with the
    asymptotic standard error of the quantile (order statistics), both per point.

    Parameters
    ----------
    plan : Plan
        A translated-cloud plan.
    wind : WindProfile
        The plan's wind.
    table : AeroTable, AnalyticAero or AeroData
        The plan's aerodynamics.
    system : DescentSystem
        The plan's system.
    points_ne_m : sequence of array_like
        Release points (north, east) in the plan frame [m].
    uncertainty : Uncertainty, optional
        The plan's uncertainties.
    settings : MonteCarloSettings, optional
        The plan's settings.
    atmosphere : Atmosphere, optional
        The plan's atmosphere.
    model : str, default: "9dof"
        The plan's descent model.

    Returns
    -------
    list of dict
        Per point: ``north_m``, ``east_m``, ``mean_difference_m``, ``mean_se_m``,
        ``radius_difference_m``, ``radius_se_m``, ``probability_direct``,
        ``probability_translated``, ``probability_se``.
    """
    if plan.cloud is None:
        raise ParameterError("check_translation: the plan has no translated cloud (it was "
                             "evaluated on the direct grid).")
    s = MonteCarloSettings() if settings is None else settings
    d0 = plan.cloud.impacts_ne_m
    m0, r0 = _radius(d0, s.probability)
    out = []
    for i, p in enumerate(points_ne_m):
        p = np.asarray(p, float)
        lat, lon = plan.frame.to_geodetic(p[0], p[1])
        rel = Release(latitude_deg=float(lat), longitude_deg=float(lon),
                      height_m=plan.height_m,
                      velocity_ned_m_s=plan.carrier.velocity_ned(wind, plan.height_m),
                      heading_rad=plan.carrier.heading_rad)
        pred = monte_carlo(rel, wind, table, system, uncertainty, atmosphere=atmosphere,
                           model=model, settings=_with_seed(s, s.seed + 1 + i),
                           nominal=False)
        # the prediction's frame is tangent under the release point: map to the plan frame
        la, lo = pred.frame.to_geodetic(pred.impacts_ne_m[:, 0], pred.impacts_ne_m[:, 1])
        pts = plan.frame.to_ned(la, lo)[:, :2]
        d1 = pts - p
        m1, r1 = _radius(d1, s.probability)
        n0, n1 = len(d0), len(d1)
        cov = 0.5 * (np.cov(d0, rowvar=False) + np.cov(d1, rowvar=False))
        se_mean = float(np.sqrt(np.trace(cov) * (1.0 / n0 + 1.0 / n1)))
        se_r = math.hypot(quantile_se(d0, s.probability), quantile_se(d1, s.probability))
        p_dir = float(points_inside(plan.area, pts).mean())
        p_tr = float(points_inside(plan.area, p + d0).mean())
        pbar = 0.5 * (p_dir + p_tr)
        out.append({"north_m": float(p[0]), "east_m": float(p[1]),
                    "mean_difference_m": float(np.hypot(*(m1 - m0))), "mean_se_m": se_mean,
                    "radius_difference_m": float(r1 - r0), "radius_se_m": se_r,
                    "probability_direct": p_dir, "probability_translated": p_tr,
                    "probability_se": math.sqrt(max(pbar * (1 - pbar), 0.0)
                                                * (1.0 / n0 + 1.0 / n1))})
    return out


def quantile_se(offsets_ne_m: ArrayLike, probability: float) -> float:
    """Asymptotic standard error of the empirical ``probability`` quantile of the radial
    miss about the mean: ``sqrt(p (1 - p) / n) / f(r_p)`` with the density ``f`` from the
    quantile's slope over +-0.02 in probability [m].

    Parameters
    ----------
    offsets_ne_m : array_like, shape (n, 2)
        Impact points (north, east) [m].
    probability : float
        Quantile level [-].
    """
    d = np.asarray(offsets_ne_m, float)
    miss = np.linalg.norm(d - d.mean(axis=0), axis=1)
    n, p = len(miss), float(probability)
    dp = min(0.02, 0.5 * p, 0.5 * (1.0 - p))
    slope = (np.quantile(miss, p + dp) - np.quantile(miss, p - dp)) / (2.0 * dp)
    return float(slope * math.sqrt(p * (1.0 - p) / n))
