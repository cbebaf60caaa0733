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
from .._validation import check_finite, check_interval, check_nonnegative, check_positive
from .geodesy import LocalFrame
from .wind import MAX_EXTRAPOLATION_M, MAX_LEVEL_GAP_M, WindProfile

__all__ = [
    "RELEASE_CODES",
    "CircleArea",
    "PolygonArea",
    "ReleaseDecision",
    "check_lonlat",
    "circle_intersection_area",
    "decide_release",
    "first_area_feature",
    "load_geojson",
    "meets_threshold",
    "overlap_fraction",
    "parse_area_circle",
    "read_landing_area",
]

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


def _describe_origin(frame: LocalFrame | None, centre_ne_m: NDArray) -> dict:
    if frame is None:
        return {"center_north_m": float(centre_ne_m[0]), "center_east_m": float(centre_ne_m[1])}
    if np.any(centre_ne_m):
        lat, lon = frame.to_geodetic(centre_ne_m[0], centre_ne_m[1])
        lat, lon = float(lat), float(lon)
    else:
        lat, lon = frame.latitude_deg, frame.longitude_deg
    return {"lat_deg": lat, "lon_deg": lon, "ground_altitude_m": frame.ground_altitude_m}


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class CircleArea:
    """Circular landing area.

    Parameters
    ----------
    center_ne_m : array_like
        Centre (north, east) in ``frame`` [m] (the release frame of ``parafsi predict``, or
        the landing area's own ground frame of ``parafsi watch``, centred on it: (0, 0)).
    radius_m : float
        Radius [m].
    frame : LocalFrame or None, default: None
        The frame the centre is given in (for logs and geodetic output).
    name : str, default: "circle"
        Label for logs and plots.
    """

    center_ne_m: NDArray[np.float64]
    radius_m: float
    frame: LocalFrame | None = None
    name: str = "circle"

    def __post_init__(self) -> None:
        c = np.asarray(self.center_ne_m, float)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise ParameterError(f"CircleArea: 'center_ne_m' must be 2 finite numbers "
                                 f"(north, east) in m. Got {self.center_ne_m!r}.")
        c.setflags(write=False)
        object.__setattr__(self, "center_ne_m", c)
        check_positive("CircleArea", "radius_m", self.radius_m, unit="m")

    @classmethod
    def from_geodetic(cls, latitude_deg: float, longitude_deg: float, radius_m: float,
                      frame: LocalFrame, *, name: str = "circle") -> CircleArea:
        """A circle given by its centre's latitude/longitude [deg] and radius [m], the centre
        within :data:`MAX_AREA_DISTANCE_M` of the frame's origin.

        Parameters
        ----------
        latitude_deg, longitude_deg : float
            Centre [deg].
        radius_m : float
            Radius [m].
        frame : LocalFrame
            The frame to place it in.
        name : str, default: "circle"
            Label.

        Returns
        -------
        CircleArea
        """
        check_interval("CircleArea", "latitude_deg", latitude_deg, low=-90.0, high=90.0,
                       unit="deg")
        check_interval("CircleArea", "longitude_deg", longitude_deg, low=-180.0, high=360.0,
                       unit="deg")
        ned = frame.to_ned(latitude_deg, longitude_deg)
        dist = float(np.hypot(ned[0], ned[1]))
        if dist > MAX_AREA_DISTANCE_M:
            raise ParameterError(
                f"CircleArea: the centre {latitude_deg:g}, {longitude_deg:g} lies "
                f"{dist / 1000:.0f} km from the release (the frame's origin; more than "
                f"{MAX_AREA_DISTANCE_M / 1000:.0f} km); check the coordinates (LAT,LON).")
        return cls(center_ne_m=ned[:2], radius_m=radius_m, frame=frame, name=name)

    @property
    def area_m2(self) -> float:
        """Area [m2]."""
        return math.pi * self.radius_m**2

    @property
    def centre_ne_m(self) -> NDArray[np.float64]:
        """Reference point of the area (north, east) [m]: its centre."""
        return self.center_ne_m

    def overlap(self, north_m: float, east_m: float, radius_m: float) -> float:
        """Fraction of the circle (centre north/east [m], radius [m] >= 0) inside the area
        [-]: the exact lens formula (:func:`circle_intersection_area`); radius 0 is a point
        test."""
        r = check_nonnegative("CircleArea.overlap", "radius_m", radius_m, unit="m")
        d = math.hypot(north_m - self.center_ne_m[0], east_m - self.center_ne_m[1])
        if r == 0.0:
            return 1.0 if d < self.radius_m else 0.0
        lens = circle_intersection_area(d, r, self.radius_m)
        return min(1.0, max(0.0, lens / (math.pi * r * r)))

    def outline_ne_m(self, n: int = 256) -> NDArray[np.float64]:
        """Closed outline (north, east) [m], shape (n + 1, 2)."""
        a = np.linspace(0.0, 2 * math.pi, n + 1)
        return self.center_ne_m + self.radius_m * np.stack([np.cos(a), np.sin(a)], axis=1)

    def outlines_ne_m(self) -> list[NDArray[np.float64]]:
        """The outline as a one-ring list (the same shape as :meth:`PolygonArea.outlines_ne_m`)."""
        return [self.outline_ne_m()]

    def describe(self) -> dict:
        """Plain-dict description for the logs."""
        return {"kind": "circle", "name": self.name, "radius_m": self.radius_m,
                **_describe_origin(self.frame, self.center_ne_m)}


@dataclass(frozen=True, kw_only=True, slots=True, eq=False)
class PolygonArea:
    """Polygonal landing area (a shapely Polygon or MultiPolygon, x = east, y = north [m]).

    Parameters
    ----------
    geometry : shapely geometry
        Valid polygon(s) with a positive area.
    frame : LocalFrame or None, default: None
        The frame the coordinates are in (for logs and geodetic output).
    name : str, default: "polygon"
        Label for logs and plots.
    """

    geometry: Any
    frame: LocalFrame | None = None
    name: str = "polygon"

    def __post_init__(self) -> None:
        g = self.geometry
        if getattr(g, "geom_type", None) not in {"Polygon", "MultiPolygon"}:
            raise ParameterError(f"PolygonArea: 'geometry' must be a shapely Polygon or "
                                 f"MultiPolygon. Got {type(g).__name__}.")
        if not g.is_valid or g.area <= 0.0:
            raise ParameterError(f"PolygonArea {self.name!r}: the landing polygon must be "
                                 "valid (no self-intersections) with area > 0 m2. Got "
                                 f"{g.area:.3g} m2.")

    @classmethod
    def from_ne(cls, vertices_ne_m: ArrayLike, *, frame: LocalFrame | None = None,
                name: str = "polygon") -> PolygonArea:
        """A polygon from (north, east) vertices [m].

        Parameters
        ----------
        vertices_ne_m : array_like, shape (k, 2)
            Vertices (north, east) [m], k >= 3.
        frame : LocalFrame or None, default: None
            The frame of the vertices.
        name : str, default: "polygon"
            Label.

        Returns
        -------
        PolygonArea
        """
        from shapely.geometry import Polygon

        v = np.asarray(vertices_ne_m, float)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise ParameterError("PolygonArea.from_ne: need >= 3 (north, east) vertices in m.")
        return cls(geometry=Polygon(v[:, ::-1]), frame=frame, name=name)

    @property
    def area_m2(self) -> float:
        """Area [m2]."""
        return float(self.geometry.area)

    @property
    def centre_ne_m(self) -> NDArray[np.float64]:
        """Reference point of the area (north, east) [m]: its centroid."""
        c = self.geometry.centroid
        return np.array([c.y, c.x])

    def overlap(self, north_m: float, east_m: float, radius_m: float) -> float:
        """Fraction of the circle (centre north/east [m], radius [m] >= 0) inside the area
        [-]: shapely with the circle as a ``4 * QUAD_SEGMENTS``-gon, normalised by that
        polygon's own area; radius 0 is a point test."""
        from shapely.geometry import Point

        r = check_nonnegative("PolygonArea.overlap", "radius_m", radius_m, unit="m")
        if r == 0.0:
            return 1.0 if self.geometry.contains(Point(east_m, north_m)) else 0.0
        disc = Point(east_m, north_m).buffer(r, quad_segs=QUAD_SEGMENTS)
        return min(1.0, max(0.0, float(disc.intersection(self.geometry).area / disc.area)))

    def outlines_ne_m(self) -> list[NDArray[np.float64]]:
        """Exterior rings as (north, east) arrays [m]."""
        geoms = getattr(self.geometry, "geoms", [self.geometry])
        return [np.asarray(g.exterior.coords)[:, ::-1] for g in geoms]

    def describe(self) -> dict:
        """Plain-dict description for the logs."""
        return {"kind": "polygon", "name": self.name, "area_m2": self.area_m2,
                **_describe_origin(self.frame, self.centre_ne_m)}


def overlap_fraction(center_ne_m: ArrayLike, radius_m: float,
                     area: CircleArea | PolygonArea) -> float:
    """Fraction of the circle (centre (north, east) [m], radius [m]) inside ``area`` [-].

    The one overlap rule of parafsi, dispatched to the area type: the exact lens formula
    (:func:`circle_intersection_area`) for a :class:`CircleArea`, shapely with the circle as a
    ``4 * QUAD_SEGMENTS``-gon (normalised by that polygon's own area) for a
    :class:`PolygonArea`. A zero radius is a point test (1 inside, 0 outside); the result is
    clipped to [0, 1].

    Parameters
    ----------
    center_ne_m : array_like, shape (2,)
        Centre of the circle (north, east) in the area's frame [m].
    radius_m : float
        Radius of the circle [m], >= 0.
    area : CircleArea or PolygonArea
        The landing area, in the same frame.
    """
    r = check_nonnegative("overlap_fraction", "radius_m", radius_m, unit="m")
    c = np.asarray(center_ne_m, float)
    if c.shape != (2,):
        raise ParameterError(f"overlap_fraction: 'center_ne_m' must be (north, east) in m. "
                             f"Got {center_ne_m!r}.")
    return area.overlap(float(c[0]), float(c[1]), r)


#: Codes of :class:`ReleaseDecision`: GO, or why not.
RELEASE_CODES = ("go", "overlap_low", "area_too_small", "below_deployment_height",
                 "wind_coverage", "wind_gap")


@dataclass(frozen=True, kw_only=True, slots=True)
class ReleaseDecision:
    """GO / NO-GO with its reason.

    Attributes
    ----------
    go : bool
    code : str
        Machine-readable reason, one of :data:`RELEASE_CODES`.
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
    n_not_deployed : int
        Monte Carlo samples that reached the ground before line stretch (counted outside
        the circle).
    """

    go: bool
    code: str
    fraction: float
    threshold: float
    radius_m: float
    probability: float
    distance_m: float
    reason: str
    n_not_deployed: int = 0


def meets_threshold(fraction: float, threshold: float) -> bool:
    """The GO criterion on the overlap: ``fraction >= threshold``.

    Parameters
    ----------
    fraction : float
        Fraction of the predicted circle inside the landing area [-].
    threshold : float
        The required fraction [-].

    Returns
    -------
    bool
    """
    return fraction >= threshold


def decide_release(prediction, area: CircleArea | PolygonArea, *,
                   threshold: float = 0.8, wind: WindProfile | None = None,
                   release_height_m: float | None = None,
                   max_level_gap_m: float = MAX_LEVEL_GAP_M,
                   max_extrapolation_m: float = MAX_EXTRAPOLATION_M) -> ReleaseDecision:
    """The GO rule for one prediction: enough of the predicted circle inside the area, and
    (when ``wind`` is given) a wind profile that covers the release height.

    Parameters
    ----------
    prediction : Prediction
        The predicted impact (a :class:`~parafsi.dynamics.montecarlo.Prediction` or
        anything with ``mean_ne_m``, ``radius_m`` and ``probability``): ``mean_ne_m`` the
        circle's centre (north, east) [m], ``radius_m`` its radius [m] (>= 0; 0 is treated
        as 1 um) and ``probability`` its probability content [-].
    area : CircleArea or PolygonArea
        The landing area, in the prediction's frame.
    threshold : float, default: 0.8
        GO when at least this fraction of the predicted circle is inside ``area``, in
        [0, 1] [-].
    wind : WindProfile or None, default: None
        The profile the prediction used; NO-GO (code ``wind_coverage`` / ``wind_gap``) when
        it does not cover ``release_height_m`` (:meth:`WindProfile.coverage`).
    release_height_m : float or None, default: None
        Release height above ground [m]; required with ``wind``.
    max_level_gap_m : float, default: MAX_LEVEL_GAP_M
        Largest gap between the wind levels around the release height [m].
    max_extrapolation_m : float, default: MAX_EXTRAPOLATION_M
        Largest height of the release above the highest wind level [m].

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
    target = np.asarray(area.centre_ne_m, float)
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
    coverage = None
    if wind is not None:
        if release_height_m is None:
            raise ParameterError("decide_release: 'release_height_m' is needed with 'wind'.")
        coverage = wind.coverage(release_height_m, max_gap_m=max_level_gap_m,
                                 max_extrapolation_m=max_extrapolation_m)
    if coverage is not None and not coverage.ok:
        code, go = coverage.code, False
        reason = (f"NO-GO: {coverage.reason} ({frac:.1%} of {circle} would lie inside the "
                  "landing area).")
    elif not getattr(prediction, "deploys", True):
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
    elif meets_threshold(frac, threshold):
        code, go = "go", True
        reason = (f"GO: {frac:.1%} of {circle} lies inside the landing area "
                  f"(threshold {threshold:.0%}).")
    elif area.area_m2 < threshold * math.pi * r * r:
        reason = (f"NO-GO: {frac:.1%} of {circle} is inside; the landing area "
                  f"({area.area_m2:.0f} m2) is smaller than {threshold:.0%} of the circle "
                  f"({threshold * math.pi * r * r:.0f} m2), so the criterion cannot be met "
                  "at this radius.")
        go, code = False, "area_too_small"
    else:
        code, go = "overlap_low", False
        reason = (f"NO-GO: only {frac:.1%} of {circle} is inside the landing area "
                  f"(threshold {threshold:.0%}); the area centre is {dist:.1f} m from the "
                  f"predicted impact, bearing {bearing:.0f} deg.")
    if go and n_nd:
        reason = reason[:-1] + f"; {n_nd} of {n_all} samples did not deploy (outside)."
    return ReleaseDecision(go=go, code=code, fraction=frac, threshold=threshold, radius_m=r,
                           probability=p, distance_m=dist, reason=reason,
                           n_not_deployed=n_nd)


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


def _project_rings(polys_deg: list, frame: LocalFrame, *, source: str = "",
                   check_distance: bool = False) -> Any:
    from shapely.geometry import MultiPolygon, Polygon

    polys = []
    for poly in polys_deg:
        rings = []
        for ring in poly:
            a = np.asarray([pt[:2] for pt in ring], float)
            ned = frame.to_ned(a[:, 1], a[:, 0])
            if check_distance:
                _check_distance(source, ned)
            rings.append(np.stack([ned[:, 1], ned[:, 0]], axis=1))      # x = east, y = north
        polys.append(Polygon(rings[0], rings[1:]))
    return MultiPolygon(polys) if len(polys) > 1 else polys[0]


def _ring_positions(kind: str, coords: Any, source: str) -> list:
    polys_deg = [coords] if kind == "Polygon" else list(coords)
    for poly in polys_deg:
        for ring in poly:
            arr = np.asarray([pt[:2] for pt in ring], float)
            if arr.ndim != 2 or arr.shape[0] < 4:
                raise ReadError(f"Landing area {source!r}: a polygon ring needs >= 4 "
                                "[lon, lat] positions (closed).")
            check_lonlat(arr, source)
    return polys_deg


def check_lonlat(positions: ArrayLike, where: str) -> NDArray[np.float64]:
    """GeoJSON [lon, lat] positions as an (n, 2) array, after the range checks.

    Parameters
    ----------
    positions : array_like, shape (n, >=2)
        [lon, lat(, alt)] positions [deg].
    where : str
        The file, for the message.

    Returns
    -------
    ndarray, shape (n, 2)
        [lon, lat] [deg].

    Raises
    ------
    ReadError
        A position is not finite (NaN), or outside longitude [-180, 180] / latitude
        [-90, 90] deg (the message says when it looks like a swapped [lat, lon]).
    """
    arr = np.asarray(positions, float)
    arr = arr.reshape(-1, arr.shape[-1])[:, :2]
    if not np.all(np.isfinite(arr)):
        raise ReadError(f"Landing area {where!r}: a position is not a finite number "
                        f"(e.g. NaN): {arr[~np.all(np.isfinite(arr), axis=1)][0].tolist()}.")
    bad = (np.abs(arr[:, 1]) > 90.0) | (np.abs(arr[:, 0]) > 180.0)
    if np.any(bad):
        first = arr[bad][0].tolist()
        hint = (" It looks like [lat, lon]: GeoJSON positions are [lon, lat] (RFC 7946)."
                if abs(first[0]) <= 90.0 and abs(first[1]) <= 180.0 else "")
        raise ReadError(f"Landing area {where!r}: position [lon, lat] = {first} deg is "
                        f"outside longitude [-180, 180] / latitude [-90, 90] deg.{hint}")
    return arr


def _check_distance(source: str, ned: NDArray) -> None:
    """Refuse an area farther than :data:`MAX_AREA_DISTANCE_M` from the frame's origin."""
    dist = float(np.max(np.hypot(ned[..., 0], ned[..., 1])))
    if dist > MAX_AREA_DISTANCE_M:
        raise ReadError(f"Landing area {source!r} lies {dist / 1000:.0f} km from the release "
                        f"(more than {MAX_AREA_DISTANCE_M / 1000:.0f} km); check the file and "
                        "its [lon, lat] order (RFC 7946).")


def read_landing_area(path: str | os.PathLike, frame: LocalFrame | None = None, *,
                      ground_altitude_m: float | None = None) -> CircleArea | PolygonArea:
    """Read a landing area from GeoJSON (RFC 7946, [lon, lat] order): the one reader.

    Accepted (:func:`first_area_feature`): a Polygon or MultiPolygon (holes allowed;
    geometry, Feature or the first such Feature of a FeatureCollection), or a Point Feature
    with a ``radius_m`` property (a circle). The ``name`` property (else the file's stem)
    names the area.

    Parameters
    ----------
    path : path
        The GeoJSON file.
    frame : LocalFrame or None, default: None
        The frame the positions are projected into (north, east) [m] (``parafsi predict``:
        the release frame). None: the area's own ground frame (``parafsi watch``), with the
        origin on the ground at the circle's centre or the polygon's centroid.
    ground_altitude_m : float or None, default: None
        Only with ``frame=None``: the ground altitude above mean sea level [m]; when None,
        the feature's ``ground_altitude_m`` property.

    Raises
    ------
    ReadError
        The file is unreadable, not JSON, or holds no valid landing area.
    ParameterError
        The ground frame is asked for and the ground altitude is unknown.
    """
    source = str(path)
    kind, coords, props = first_area_feature(load_geojson(path), source)
    name = str(props.get("name", Path(path).stem))
    if frame is None:
        if ground_altitude_m is None:
            if "ground_altitude_m" not in props:
                raise ParameterError(
                    f"Landing area {source!r}: the ground altitude is unknown; give it with "
                    "--ground-altitude (metres above mean sea level) or as the feature "
                    "property 'ground_altitude_m'.")
            ground_altitude_m = props["ground_altitude_m"]
        ground_altitude_m = check_finite("read_landing_area", "ground_altitude_m",
                                         ground_altitude_m, unit="m")
    try:
        if kind == "Point":
            lon, lat = (float(v) for v in coords[:2])
            check_lonlat([[lon, lat]], source)
            radius = check_positive("read_landing_area", "radius_m", props["radius_m"],
                                    unit="m")
            if frame is not None:
                return CircleArea.from_geodetic(lat, lon, radius, frame, name=name)
            ground = LocalFrame.on_ground(lat0_rad=math.radians(lat), lon0_rad=math.radians(lon),
                                          ground_altitude_m=ground_altitude_m)
            return CircleArea(center_ne_m=(0.0, 0.0), radius_m=radius, frame=ground, name=name)
        polys_deg = _ring_positions(kind, coords, source)
        if frame is not None:
            return PolygonArea(geometry=_project_rings(polys_deg, frame, source=source,
                                                       check_distance=True),
                               frame=frame, name=name)
        pts = np.array([pt[:2] for poly in polys_deg for ring in poly for pt in ring], float)
        lon0, lat0 = pts[:, 0].mean(), pts[:, 1].mean()
        frame0 = LocalFrame.on_ground(lat0_rad=math.radians(lat0), lon0_rad=math.radians(lon0),
                                      ground_altitude_m=ground_altitude_m)
        first = PolygonArea(geometry=_project_rings(polys_deg, frame0), name=name)
        cn, ce = first.centre_ne_m                # re-centre the frame on the true centroid
        lat_c, lon_c, _ = frame0.from_ground_ned(cn, ce, 0.0)
        ground = LocalFrame.on_ground(lat0_rad=float(lat_c), lon0_rad=float(lon_c),
                                      ground_altitude_m=ground_altitude_m)
        return PolygonArea(geometry=_project_rings(polys_deg, ground), frame=ground, name=name)
    except ReadError:
        raise
    except (KeyError, TypeError, ValueError, IndexError, ParameterError) as err:
        raise ReadError(f"Landing area {source!r}: invalid {kind} ({err}).") from err


def parse_area_circle(text: str, *, ground_altitude_m: float) -> CircleArea:
    """``LAT,LON,RADIUS_M`` (degrees, degrees, metres) into a circle in its own ground frame.

    Parameters
    ----------
    text : str
        The ``--area-circle`` value: latitude [deg] in [-90, 90], longitude [deg] in
        [-180, 360] and a positive radius [m], separated by commas.
    ground_altitude_m : float
        Ground altitude of the area above mean sea level [m]; the frame's origin height.

    Returns
    -------
    CircleArea
        Centred on its frame's origin, named ``"circle r=<radius> m"``.
    """
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 3:
        raise ParameterError(f"--area-circle must be LAT,LON,RADIUS_M (degrees, degrees, "
                             f"metres). Got {text!r}.")
    try:
        lat, lon, radius = (float(p) for p in parts)
    except ValueError as err:
        raise ParameterError(f"--area-circle {text!r}: {err}.") from err
    check_interval("--area-circle", "latitude", lat, low=-90.0, high=90.0, unit="deg")
    check_interval("--area-circle", "longitude", lon, low=-180.0, high=360.0, unit="deg")
    check_positive("--area-circle", "radius", radius, unit="m")
    check_finite("--area-circle", "ground altitude", ground_altitude_m, unit="m")
    frame = LocalFrame.on_ground(lat0_rad=math.radians(lat), lon0_rad=math.radians(lon),
                                 ground_altitude_m=ground_altitude_m)
    return CircleArea(center_ne_m=(0.0, 0.0), radius_m=radius, frame=frame,
                      name=f"circle r={radius:g} m")
