"""Landing areas and the overlap of a predicted impact circle with them.

The release criterion of the seed paper is the *coincidence area* of the predicted target
circle and the predefined landing area reaching 80 %. parafsi reads it as the fraction of
the **predicted circle** that lies inside the landing area,
``f = area(circle ∩ landing area) / area(circle)`` (reference/dynamics.md §5.6): ``f = 1``
when the whole circle is inside, and the criterion can only be met when the landing area is
large enough to hold 80 % of the circle.

The overlap itself is computed by :mod:`parafsi.dynamics.decision`, the module behind
``parafsi predict``: the exact circle-circle lens formula for a circular area, Shapely with the
circle as a 256-gon (normalised by the polygon circle's own area) for a polygon. This module
adds the landing area's own frame (origin at its centre on its ground) and GeoJSON reading
with the ground altitude.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .._exceptions import ParameterError, ReadError
from .._validation import check_finite, check_interval, check_positive
from .geodesy import LocalFrame

__all__ = [
    "CircleArea",
    "PolygonArea",
    "circle_circle_overlap",
    "parse_area_circle",
    "read_area_geojson",
]

def circle_circle_overlap(distance_m: float, radius_m: float, area_radius_m: float) -> float:
    """Fraction of a circle of radius ``radius_m`` inside another of radius
    ``area_radius_m`` whose centre is ``distance_m`` away [-].

    The lens area is :func:`parafsi.dynamics.decision.circle_intersection_area` (the formula
    ``parafsi predict`` decides with); a zero radius gives 1 inside and 0 outside.

    Parameters
    ----------
    distance_m : float
        Distance between the two centres [m].
    radius_m : float
        Radius of the circle whose fraction is measured (the predicted impact circle) [m];
        zero or negative turns it into a point test.
    area_radius_m : float
        Radius of the containing circle (the landing area) [m].

    Returns
    -------
    float
        Fraction of the ``radius_m`` circle's area inside the other circle, in [0, 1].

    Examples
    --------
    >>> round(circle_circle_overlap(1.0, 1.0, 1.0) * math.pi, 4)   # 2 pi/3 - sqrt(3)/2
    1.2284
    """
    from ..dynamics.decision import circle_intersection_area

    r = float(radius_m)
    if r <= 0.0:
        return 1.0 if float(distance_m) < float(area_radius_m) else 0.0
    lens = circle_intersection_area(distance_m, r, area_radius_m)
    return min(1.0, max(0.0, lens / (math.pi * r * r)))


@dataclass(frozen=True, kw_only=True, slots=True)
class CircleArea:
    """A circular landing area; its centre on the ground is the origin of ``frame``.

    Parameters
    ----------
    frame : LocalFrame
        North-East-Down frame at the area centre.
    radius_m : float
        Area radius [m].
    name : str, default: "circle"
        Label for logs and the live view.
    """

    frame: LocalFrame
    radius_m: float
    name: str = "circle"

    def __post_init__(self) -> None:
        check_positive("CircleArea", "radius_m", self.radius_m, unit="m")

    @property
    def centre_ne_m(self) -> tuple[float, float]:
        """Reference point of the area in the frame (north, east) [m]."""
        return (0.0, 0.0)

    def overlap(self, north_m: float, east_m: float, radius_m: float) -> float:
        """Fraction of the circle (centre north/east [m], radius [m]) inside the area [-]."""
        return circle_circle_overlap(math.hypot(north_m, east_m), radius_m, self.radius_m)

    def boundary_ne_m(self, n: int = 181) -> NDArray:
        """Closed boundary, shape (n, 2): north, east [m] (for plotting)."""
        a = np.linspace(0.0, 2.0 * math.pi, n)
        return np.column_stack([self.radius_m * np.cos(a), self.radius_m * np.sin(a)])

    def describe(self) -> dict:
        """Plain-dict description for the logs."""
        return {"kind": "circle", "name": self.name, "radius_m": self.radius_m,
                "lat_deg": math.degrees(self.frame.lat0_rad),
                "lon_deg": math.degrees(self.frame.lon0_rad),
                "ground_altitude_m": self.frame.ground_altitude_m}


@dataclass(frozen=True, kw_only=True, slots=True)
class PolygonArea:
    """A polygonal landing area (one or more polygons, holes allowed) in a local frame.

    Parameters
    ----------
    frame : LocalFrame
        North-East-Down frame; its origin is the centroid of the area on the ground.
    polygons_ne_m : tuple
        Each polygon as (exterior, holes...), every ring a tuple of (north, east) [m].
    name : str, default: "polygon"
        Label for logs and the live view.
    """

    frame: LocalFrame
    polygons_ne_m: tuple
    name: str = "polygon"
    _decision_area: object = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from shapely.geometry import MultiPolygon, Polygon

        from ..dynamics.decision import PolygonArea as DecisionPolygon

        polys = []
        for rings in self.polygons_ne_m:
            # Shapely works in (x=east, y=north).
            ext, *holes = ([(e, n) for n, e in ring] for ring in rings)
            polys.append(Polygon(ext, holes))
        shape = MultiPolygon(polys) if len(polys) > 1 else polys[0]
        try:
            area = DecisionPolygon(geometry=shape)
        except ParameterError as err:
            raise ParameterError(f"PolygonArea {self.name!r}: {err}") from err
        object.__setattr__(self, "_decision_area", area)

    @property
    def centre_ne_m(self) -> tuple[float, float]:
        """Centroid of the area (north, east) [m]."""
        c = self._decision_area.geometry.centroid
        return (c.y, c.x)

    def overlap(self, north_m: float, east_m: float, radius_m: float) -> float:
        """Fraction of the circle (centre north/east [m], radius [m]) inside the area [-]
        (:func:`parafsi.dynamics.decision.overlap_fraction`, the function ``parafsi
        predict`` decides with)."""
        from shapely.geometry import Point

        from ..dynamics.decision import overlap_fraction

        if radius_m <= 0.0:
            return 1.0 if self._decision_area.geometry.contains(Point(east_m, north_m)) else 0.0
        return float(overlap_fraction((north_m, east_m), radius_m, self._decision_area))

    def boundary_ne_m(self) -> list[NDArray]:
        """Exterior rings, each shape (k, 2): north, east [m] (for plotting)."""
        return self._decision_area.outlines_ne_m()

    def describe(self) -> dict:
        """Plain-dict description for the logs."""
        return {"kind": "polygon", "name": self.name, "area_m2": self._decision_area.area_m2,
                "lat_deg": math.degrees(self.frame.lat0_rad),
                "lon_deg": math.degrees(self.frame.lon0_rad),
                "ground_altitude_m": self.frame.ground_altitude_m}


def parse_area_circle(text: str, *, ground_altitude_m: float) -> CircleArea:
    """``LAT,LON,RADIUS_M`` (degrees, degrees, metres) into a :class:`CircleArea`.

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
        With its frame's origin at the given centre, named ``"circle r=<radius> m"``.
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
    frame = LocalFrame(lat0_rad=math.radians(lat), lon0_rad=math.radians(lon),
                       ground_altitude_m=ground_altitude_m)
    return CircleArea(frame=frame, radius_m=radius, name=f"circle r={radius:g} m")


def read_area_geojson(path: str | os.PathLike, *, ground_altitude_m: float | None = None
                      ) -> CircleArea | PolygonArea:
    """Read a GeoJSON landing area (RFC 7946: WGS-84 longitude, latitude in degrees).

    The first area of the file is used, as ``parafsi predict`` does: a Polygon or
    MultiPolygon (holes allowed), or a Point Feature with a ``radius_m`` property (a circle).

    Parameters
    ----------
    path : path-like
        ``.geojson`` file.
    ground_altitude_m : float or None
        Ground altitude above mean sea level [m]; when None, the feature's
        ``ground_altitude_m`` property is used.

    Returns
    -------
    PolygonArea or CircleArea
        With its frame's origin at the centroid (centre) of the area.
    """
    from ..dynamics.decision import check_lonlat, first_area_feature, load_geojson

    source = str(path)
    kind, coords, props = first_area_feature(load_geojson(path), source)
    if ground_altitude_m is None:
        if "ground_altitude_m" not in props:
            raise ParameterError(
                f"Landing area {source!r}: the ground altitude is unknown; give it with "
                "--ground-altitude (metres above mean sea level) or as the feature property "
                "'ground_altitude_m'.")
        ground_altitude_m = props["ground_altitude_m"]
    ground = check_finite("read_area_geojson", "ground_altitude_m", ground_altitude_m,
                          unit="m")
    name = str(props.get("name", Path(path).stem))
    try:
        if kind == "Point":
            lon, lat = (float(v) for v in coords[:2])
            check_lonlat([[lon, lat]], source)
            radius = check_positive("read_area_geojson", "radius_m", props["radius_m"],
                                    unit="m")
            frame = LocalFrame(lat0_rad=math.radians(lat), lon0_rad=math.radians(lon),
                               ground_altitude_m=ground)
            return CircleArea(frame=frame, radius_m=radius, name=name)
        polys_deg = [coords] if kind == "Polygon" else list(coords)
        pts = check_lonlat([pt[:2] for poly in polys_deg for ring in poly for pt in ring],
                           source)
    except (TypeError, ValueError, IndexError, ParameterError) as err:
        raise ReadError(f"Landing area {source!r}: invalid {kind} ({err}).") from err
    if pts.ndim != 2 or pts.shape[0] < 4:
        raise ReadError(f"Landing area {source!r}: a polygon needs closed rings of >= 4 "
                        "[lon, lat] positions.")
    lon0, lat0 = pts[:, 0].mean(), pts[:, 1].mean()
    frame0 = LocalFrame(lat0_rad=math.radians(lat0), lon0_rad=math.radians(lon0),
                        ground_altitude_m=ground)

    def to_ne(frame: LocalFrame) -> tuple:
        out = []
        for poly in polys_deg:
            rings = []
            for ring in poly:
                a = np.asarray([pt[:2] for pt in ring], float)
                n, e, _ = frame.to_ned(np.radians(a[:, 1]), np.radians(a[:, 0]), ground)
                rings.append(tuple(zip(n.tolist(), e.tolist(), strict=True)))
            out.append(tuple(rings))
        return tuple(out)

    first = PolygonArea(frame=frame0, polygons_ne_m=to_ne(frame0), name=name)
    cn, ce = first.centre_ne_m                  # re-centre the frame on the true centroid
    lat_c, lon_c, _ = frame0.to_geodetic(cn, ce, 0.0)
    frame = LocalFrame(lat0_rad=float(lat_c), lon0_rad=float(lon_c), ground_altitude_m=ground)
    return PolygonArea(frame=frame, polygons_ne_m=to_ne(frame), name=name)
