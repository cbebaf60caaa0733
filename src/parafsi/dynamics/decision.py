"""Release decision: the fraction of the predicted target circle inside the landing area.

The criterion (the seed's "coincidence area ... reached 80 %") is read as the fraction of the
*predicted circle* that lies inside the landing area, f = |C ∩ L| / |C|; GO when
f >= threshold. Circles use the exact lens formula; polygons use shapely with the circle as a
64-segments-per-quadrant buffer, normalised by the buffer's own area (the polygonal circle
is 0.01 % smaller than pi r^2, which would otherwise bias f).

Coordinates are metres in the release frame: x = east, y = north (north up in plots).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError, ReadError
from .._validation import check_interval, check_nonnegative, check_positive
from .geodesy import LocalFrame

__all__ = [
    "RELEASE_DECISION_CODES",
    "CircleArea",
    "PolygonArea",
    "ReleaseDecision",
    "check_lonlat",
    "circle_intersection_area",
    "decide_release",
    "first_area_feature",
    "load_geojson",
    "overlap_fraction",
    "read_landing_area",
]

#: Every ``ReleaseDecision.code``.
RELEASE_DECISION_CODES = ("go", "overlap_low", "area_too_small", "below_deployment_height")
#: Farthest landing-area position from the release frame's origin [m]: beyond it a file
#: is taken for a wrong one (or a swapped [lat, lon]) rather than an airdrop target.
MAX_AREA_DISTANCE_M = 200_000.0
#: Segments per quarter circle of the shapely buffer (area error 0.01 %).
QUAD_SEGMENTS = 64


def circle_intersection_area(distance_m: float, r1_m: float, r2_m: float) -> float:
    """Area of the intersection of two circles with centres ``distance_m`` apart [m2].

    Exact lens formula; 0 for disjoint circles, the smaller circle's area when one lies
    inside the other.

    Parameters
    ----------
    distance_m : float
        Distance between the two centres [m], >= 0.
    r1_m, r2_m : float
        Radii of the two circles [m].
    """
    d, r, big = float(distance_m), float(r1_m), float(r2_m)
    if d >= r + big:
        return 0.0
    if d <= abs(big - r):
        return math.pi * min(r, big) ** 2
    a1 = r * r * math.acos(np.clip((d * d + r * r - big * big) / (2 * d * r), -1.0, 1.0))
    a2 = big * big * math.acos(np.clip((d * d + big * big - r * r) / (2 * d * big), -1.0, 1.0))
    k = (-d + r + big) * (d + r - big) * (d - r + big) * (d + r + big)
    return a1 + a2 - 0.5 * math.sqrt(max(k, 0.0))


@dataclass(frozen=True, kw_only=True, slots=True)
class CircleArea:
    """Circular landing area.

    Parameters
    ----------
    center_ne_m : array_like
        Centre (north, east) in the release frame [m].
    radius_m : float
        Radius [m].
    """

    center_ne_m: NDArray[np.float64]
    radius_m: float

    def __post_init__(self) -> None:
        c = np.asarray(self.center_ne_m, float)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise ParameterError(f"CircleArea: 'center_ne_m' must be 2 finite numbers "
                                 f"(north, east) in m. Got {self.center_ne_m!r}.")
        object.__setattr__(self, "center_ne_m", c)
        check_positive("CircleArea", "radius_m", self.radius_m, unit="m")

    @classmethod
    def from_geodetic(cls, latitude_deg: float, longitude_deg: float, radius_m: float,
                      frame: LocalFrame) -> CircleArea:
        """A circle given by its centre's latitude/longitude [deg] and radius [m] (the
        centre within :data:`MAX_AREA_DISTANCE_M` of the frame's origin)."""
        check_interval("CircleArea", "latitude_deg", latitude_deg, low=-90.0, high=90.0,
                       unit="deg")
        check_interval("CircleArea", "longitude_deg", longitude_deg, low=-180.0, high=360.0,
                       unit="deg")
        ned = frame.to_ned(latitude_deg, longitude_deg)
        dist = float(np.hypot(ned[0], ned[1]))
        if dist > MAX_AREA_DISTANCE_M:
            raise ParameterError(
                f"CircleArea: the centre {latitude_deg:g}, {longitude_deg:g} lies "
                f"{dist / 1000:.0f} km from the release (more than "
                f"{MAX_AREA_DISTANCE_M / 1000:.0f} km); check the coordinates (LAT,LON).")
        return cls(center_ne_m=ned[:2], radius_m=radius_m)

    @property
    def area_m2(self) -> float:
        """Area [m2]."""
        return math.pi * self.radius_m**2

    def outline_ne_m(self, n: int = 256) -> NDArray[np.float64]:
        """Closed outline (north, east) [m], shape (n + 1, 2)."""
        a = np.linspace(0.0, 2 * math.pi, n + 1)
        return self.center_ne_m + self.radius_m * np.stack([np.cos(a), np.sin(a)], axis=1)


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class PolygonArea:
    """Polygonal landing area (a shapely Polygon or MultiPolygon, x = east, y = north [m]).

    Parameters
    ----------
    geometry : shapely geometry
        Valid polygon(s) with a positive area.
    """

    geometry: Any

    def __post_init__(self) -> None:
        g = self.geometry
        if getattr(g, "geom_type", None) not in {"Polygon", "MultiPolygon"}:
            raise ParameterError(f"PolygonArea: 'geometry' must be a shapely Polygon or "
                                 f"MultiPolygon. Got {type(g).__name__}.")
        if not g.is_valid or g.area <= 0.0:
            raise ParameterError("PolygonArea: the landing polygon must be valid (no "
                                 f"self-intersections) with area > 0 m2. Got {g.area:.3g} m2.")

    @classmethod
    def from_ne(cls, vertices_ne_m: ArrayLike) -> PolygonArea:
        """A polygon from (north, east) vertices [m]."""
        from shapely.geometry import Polygon

        v = np.asarray(vertices_ne_m, float)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise ParameterError("PolygonArea.from_ne: need >= 3 (north, east) vertices in m.")
        return cls(geometry=Polygon(v[:, ::-1]))

    @property
    def area_m2(self) -> float:
        """Area [m2]."""
        return float(self.geometry.area)

    def outlines_ne_m(self) -> list[NDArray[np.float64]]:
        """Exterior rings as (north, east) arrays [m]."""
        geoms = getattr(self.geometry, "geoms", [self.geometry])
        return [np.asarray(g.exterior.coords)[:, ::-1] for g in geoms]


def overlap_fraction(center_ne_m: ArrayLike, radius_m: float,
                     area: CircleArea | PolygonArea) -> float:
    """Fraction of the circle (centre (north, east) [m], radius [m]) inside ``area`` [-].

    Parameters
    ----------
    center_ne_m : array_like, shape (2,)
        Centre of the circle (north, east) in the release frame [m].
    radius_m : float
        Radius of the circle [m], > 0.
    area : CircleArea or PolygonArea
        The landing area, in the same frame.
    """
    check_positive("overlap_fraction", "radius_m", radius_m, unit="m")
    c = np.asarray(center_ne_m, float)
    if isinstance(area, CircleArea):
        d = float(np.hypot(*(c - area.center_ne_m)))
        return circle_intersection_area(d, radius_m, area.radius_m) / (math.pi * radius_m**2)
    from shapely.geometry import Point

    disc = Point(c[1], c[0]).buffer(radius_m, quad_segs=QUAD_SEGMENTS)
    return float(disc.intersection(area.geometry).area / disc.area)


@dataclass(frozen=True, kw_only=True, slots=True)
class ReleaseDecision:
    """GO / NO-GO with its reason.

    Attributes
    ----------
    go : bool
    fraction : float
        Fraction of the predicted circle inside the landing area [-].
    threshold : float
        GO when fraction >= threshold [-].
    radius_m : float
        Radius of the predicted circle [m].
    probability : float
        Its probability content [-].
    distance_m : float
        From the predicted centre to the landing area (its centroid) [m].
    reason : str
        One sentence with the numbers behind the decision.
    code : str
        Machine-readable reason: ``go``, ``overlap_low``, ``area_too_small`` or
        ``below_deployment_height`` (:data:`RELEASE_DECISION_CODES`).
    n_not_deployed : int
        Monte Carlo samples that reached the ground before line stretch (counted outside
        the circle).
    """

    go: bool
    fraction: float
    threshold: float
    radius_m: float
    probability: float
    distance_m: float
    reason: str
    code: str = "go"
    n_not_deployed: int = 0


def decide_release(prediction, area: CircleArea | PolygonArea, *,
                   threshold: float = 0.8) -> ReleaseDecision:
    """Decide from a :class:`~parafsi.dynamics.montecarlo.Prediction` (or anything with
    ``mean_ne_m``, ``radius_m`` and ``probability``) and a landing area.

    Parameters
    ----------
    prediction : Prediction
        The predicted impact: ``mean_ne_m`` the circle's centre (north, east) [m],
        ``radius_m`` its radius [m] (>= 0; 0 is treated as 1 um) and ``probability`` its
        probability content [-].
    area : CircleArea or PolygonArea
        The landing area, in the release frame.
    threshold : float, default: 0.8
        GO when at least this fraction of the predicted circle is inside ``area``, in
        [0, 1] [-].

    Returns
    -------
    ReleaseDecision
    """
    check_interval("decide_release", "threshold", threshold, low=0.0, high=1.0)
    r = float(prediction.radius_m)
    check_nonnegative("decide_release", "radius_m", r, unit="m")
    r = max(r, 1e-6)
    centre = np.asarray(prediction.mean_ne_m, float)
    frac = overlap_fraction(centre, r, area)
    if isinstance(area, CircleArea):
        target = area.center_ne_m
    else:
        cen = area.geometry.centroid
        target = np.array([cen.y, cen.x])
    off = target - centre
    dist = float(np.hypot(*off))
    bearing = math.degrees(math.atan2(off[1], off[0])) % 360.0
    p = prediction.probability
    circle = f"the {p:.0%} circle (r = {r:.1f} m)"
    n_nd = int(getattr(prediction, "n_not_deployed", 0))
    n_all = int(getattr(prediction, "n_samples", 0)) + int(getattr(prediction, "n_failed", 0))
    wanted = getattr(prediction, "requested_probability", math.nan)
    h_full = getattr(prediction, "full_inflation_height_m", None)
    margin = getattr(prediction, "deployment_margin_m", math.nan)
    code = "go"
    if not getattr(prediction, "deploys", True):
        where = ("the nominal descent lands before the end of opening"
                 if h_full is None or math.isnan(h_full) else
                 f"the nominal descent ends its opening {h_full:.1f} m above ground")
        reason = (f"NO-GO: below deployment height: {where}, less than the {margin:g} m "
                  f"margin; {n_nd} of {n_all} samples reached the ground before line "
                  "stretch.")
        go, code = False, "below_deployment_height"
    elif p < wanted - 1e-12:
        reason = (f"NO-GO: below deployment height: {n_nd} of {n_all} samples reached the "
                  f"ground before line stretch, so no circle holds {wanted:.0%} of the "
                  f"samples (the largest holds {p:.1%}).")
        go, code = False, "below_deployment_height"
    elif frac >= threshold:
        reason = (f"GO: {frac:.1%} of {circle} lies inside the landing area "
                  f"(threshold {threshold:.0%}).")
        go = True
    elif area.area_m2 < threshold * math.pi * r * r:
        reason = (f"NO-GO: {frac:.1%} of {circle} is inside; the landing area "
                  f"({area.area_m2:.0f} m2) is smaller than {threshold:.0%} of the circle "
                  f"({threshold * math.pi * r * r:.0f} m2), so the criterion cannot be met "
                  "at this radius.")
        go, code = False, "area_too_small"
    else:
        reason = (f"NO-GO: only {frac:.1%} of {circle} is inside the landing area "
                  f"(threshold {threshold:.0%}); the area centre is {dist:.1f} m from the "
                  f"predicted impact, bearing {bearing:.0f} deg.")
        go, code = False, "overlap_low"
    if go and n_nd:
        reason = reason[:-1] + f"; {n_nd} of {n_all} samples did not deploy (outside)."
    return ReleaseDecision(go=go, fraction=frac, threshold=threshold, radius_m=r,
                           probability=p, distance_m=dist, reason=reason, code=code,
                           n_not_deployed=n_nd)


def check_lonlat(positions: ArrayLike, where: str) -> NDArray[np.float64]:
    """GeoJSON [lon, lat] positions as an (n, 2) array, after the range checks.

    Parameters
    ----------
    positions : array_like, shape (n, >=2)
        [lon, lat(, alt)] positions [deg].
    where : str
        The file, for the message.

    Raises
    ------
    ReadError
        A position is not finite (NaN), or outside longitude [-180, 180] / latitude
        [-90, 90] deg (the message says when it looks like a swapped [lat, lon]).
    """
    arr = np.asarray(positions, float).reshape(-1, np.shape(positions)[-1])[:, :2]
    lon, lat = arr[:, 0], arr[:, 1]
    if not np.all(np.isfinite(arr)):
        raise ReadError(f"{where}: a landing-area position is not a finite number "
                        f"(e.g. NaN): {arr[~np.all(np.isfinite(arr), axis=1)][0].tolist()}.")
    bad = (np.abs(lat) > 90.0) | (np.abs(lon) > 180.0)
    if np.any(bad):
        first = arr[bad][0, :2].tolist()
        hint = (" It looks like [lat, lon]: GeoJSON positions are [lon, lat] (RFC 7946)."
                if abs(first[0]) <= 90.0 and abs(first[1]) <= 180.0 else "")
        raise ReadError(f"{where}: position {first} is outside longitude [-180, 180] deg, "
                        f"latitude [-90, 90] deg.{hint}")
    return arr


def _check_positions(arr: NDArray, frame: LocalFrame, where: str) -> NDArray:
    """The (north, east) [m] of GeoJSON [lon, lat] positions, after the range checks."""
    lon, lat = check_lonlat(arr, where).T
    ned = frame.to_ned(lat, lon)
    dist = np.hypot(ned[:, 0], ned[:, 1])
    if np.max(dist) > MAX_AREA_DISTANCE_M:
        raise ReadError(f"{where}: the landing area lies {np.max(dist) / 1000:.0f} km from the "
                        f"release (more than {MAX_AREA_DISTANCE_M / 1000:.0f} km); check the "
                        "file and its [lon, lat] order (RFC 7946).")
    return ned


def _polygon_rings(coords: Any, frame: LocalFrame, where: str) -> list[NDArray]:
    rings = []
    for ring in coords:
        try:
            arr = np.asarray(ring, float)
        except (TypeError, ValueError) as err:
            raise ReadError(f"{where}: a polygon ring must hold [lon, lat] number pairs: "
                            f"{err}.") from err
        if arr.ndim != 2 or arr.shape[1] < 2 or arr.shape[0] < 4:
            raise ReadError(f"{where}: a polygon ring needs >= 4 [lon, lat] positions "
                            "(closed).")
        ned = _check_positions(arr, frame, where)
        rings.append(np.stack([ned[:, 1], ned[:, 0]], axis=1))
    return rings


def _no_constant(name: str):
    raise json.JSONDecodeError(f"{name} is not a number in JSON (RFC 8259)", name, 0)


def load_geojson(path: str | os.PathLike) -> dict:
    """The GeoJSON object of a landing-area file.

    Parameters
    ----------
    path : path
        The GeoJSON file.

    Raises
    ------
    ReadError
        The file is unreadable, not JSON, or not a JSON object.
    """
    p = Path(path)
    from .._io import read_utf8

    try:
        doc = json.loads(read_utf8(p, "landing area", allow_empty=False),
                         parse_constant=_no_constant)
    except json.JSONDecodeError as err:
        raise ReadError(f"Landing area {str(p)!r} is not valid JSON: {err}.") from err
    if not isinstance(doc, dict):
        raise ReadError(f"Landing area {str(p)!r}: expected a GeoJSON object.")
    return doc


def first_area_feature(doc: dict, source: str) -> tuple[str, Any, dict]:
    """``(kind, coordinates, properties)`` of the first landing area in a GeoJSON object.

    An area is a Polygon or MultiPolygon (a bare geometry, a Feature or in a
    FeatureCollection), or a Point Feature with a ``radius_m`` property (a circle); other
    features are passed over. The one rule ``parafsi predict`` and ``parafsi watch`` share.

    Parameters
    ----------
    doc : dict
        The GeoJSON object (:func:`load_geojson`).
    source : str
        The file name, for the error message.

    Raises
    ------
    ReadError
        The object holds no landing area.
    """
    feats = doc.get("features") if doc.get("type") == "FeatureCollection" else [doc]
    for feat in feats or []:
        if not isinstance(feat, dict):
            continue
        geom = feat.get("geometry") if feat.get("type") == "Feature" else feat
        props = dict(feat.get("properties") or {}) if feat.get("type") == "Feature" else {}
        kind = geom.get("type") if isinstance(geom, dict) else None
        if kind in ("Polygon", "MultiPolygon") or (kind == "Point" and "radius_m" in props):
            return kind, geom.get("coordinates"), props
    raise ReadError(f"Landing area {source!r}: no area found; expected a GeoJSON Polygon or "
                    "MultiPolygon (geometry, Feature or FeatureCollection) or a Point Feature "
                    "with a 'radius_m' property.")


def read_landing_area(path: str | os.PathLike, frame: LocalFrame
                      ) -> CircleArea | PolygonArea:
    """Read a landing area from GeoJSON (RFC 7946, [lon, lat] order) into ``frame``.

    Accepted: a Polygon or MultiPolygon (geometry, Feature or the first such Feature of a
    FeatureCollection), or a Point Feature with a ``radius_m`` property (a circle).

    Parameters
    ----------
    path : path
        The GeoJSON file.
    frame : LocalFrame
        The release frame the [lon, lat] positions are projected into (north, east) [m].

    Raises
    ------
    ReadError
        The file is unreadable, not JSON, or holds no valid landing area.
    """
    from shapely.geometry import MultiPolygon, Polygon

    p = Path(path)
    kind, coords, props = first_area_feature(load_geojson(p), str(p))
    try:
        if kind == "Polygon":
            rings = _polygon_rings(coords, frame, str(p))
            return PolygonArea(geometry=Polygon(rings[0], rings[1:]))
        if kind == "MultiPolygon":
            polys = []
            for poly in coords:
                rings = _polygon_rings(poly, frame, str(p))
                polys.append(Polygon(rings[0], rings[1:]))
            return PolygonArea(geometry=MultiPolygon(polys))
        lon, lat = (float(v) for v in coords[:2])
        _check_positions(np.array([[lon, lat]]), frame, str(p))
        return CircleArea.from_geodetic(lat, lon, float(props["radius_m"]), frame)
    except (KeyError, TypeError, ValueError, ParameterError) as err:
        raise ReadError(f"{p}: invalid {kind} landing area: {err}") from err
