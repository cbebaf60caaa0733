"""The one local frame of parafsi: tangent plane (NED) <-> WGS-84, exact through ECEF.

At the few-hundred-metre scale of a drop the flat tangent plane is exact to millimetres; the
conversion here is nevertheless the full ellipsoidal one (no small-angle approximation),
done by pymap3d (``geodetic2ned`` / ``ned2geodetic`` on the WGS-84 ellipsoid), which the
tests check against an independent ECEF formulation to 1e-6 m over 10 km.

Two views of the same :class:`LocalFrame`:

* the descent model's (:meth:`LocalFrame.to_ned`, :meth:`LocalFrame.to_geodetic`): degrees,
  heights above the origin, *down* along the tangent plane's normal;
* the ground station's (:meth:`LocalFrame.on_ground`, :meth:`LocalFrame.to_ground_ned`,
  :meth:`LocalFrame.from_ground_ned`): the origin on the landing area's ground, radians,
  altitudes above mean sea level, and *down* = minus the height above that ground (flat
  ground), so a payload 146 m above the drop zone has ``down = -146`` wherever it is. North
  and east are the exact tangent-plane ones; over the few kilometres of a balloon drop the
  tangent plane and the flat ground differ by d^2/(2 R_earth) (8 cm at 1 km), far below GPS
  noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymap3d
from numpy.typing import ArrayLike, NDArray

from .._validation import check_finite, check_interval

__all__ = ["WGS84_A_M", "WGS84_F", "LocalFrame"]

#: WGS-84 semi-major axis [m] (NIMA TR8350.2).
WGS84_A_M = 6378137.0
#: WGS-84 flattening [-] (NIMA TR8350.2).
WGS84_F = 1.0 / 298.257223563
_WGS84 = pymap3d.Ellipsoid(semimajor_axis=WGS84_A_M,
                           semiminor_axis=WGS84_A_M * (1.0 - WGS84_F), name="WGS-84")


@dataclass(frozen=True, kw_only=True, slots=True)
class LocalFrame:
    """North-East-Down frame tangent to the WGS-84 ellipsoid at a ground origin.

    Parameters
    ----------
    latitude_deg, longitude_deg : float
        Geodetic origin [deg].
    height_m : float, default: 0.0
        Ellipsoidal height of the origin [m]; heights in the frame are above it (the ground).
    geoid_separation_m : float, default: 0.0
        Height of the geoid (mean sea level) above the WGS-84 ellipsoid at the origin [m]
        (the GGA sentence's field 11); the origin's altitude above mean sea level is
        ``height_m - geoid_separation_m`` (:attr:`ground_altitude_m`).

    Examples
    --------
    >>> f = LocalFrame(latitude_deg=40.0, longitude_deg=116.0)
    >>> lat, lon = f.to_geodetic(100.0, 0.0)
    >>> round(float(f.to_ned(lat, lon)[0]), 6)
    100.0
    """

    latitude_deg: float
    longitude_deg: float
    height_m: float = 0.0
    geoid_separation_m: float = 0.0

    def __post_init__(self) -> None:
        check_interval("LocalFrame", "latitude_deg", self.latitude_deg, low=-90.0, high=90.0,
                       unit="deg")
        check_interval("LocalFrame", "longitude_deg", self.longitude_deg, low=-180.0,
                       high=360.0, unit="deg")
        check_finite("LocalFrame", "height_m", self.height_m, unit="m")
        check_finite("LocalFrame", "geoid_separation_m", self.geoid_separation_m, unit="m")

    @classmethod
    def on_ground(cls, *, lat0_rad: float, lon0_rad: float, ground_altitude_m: float,
                  geoid_separation_m: float = 0.0) -> LocalFrame:
        """The landing area's frame: origin on its ground, given in radians and MSL metres.

        Parameters
        ----------
        lat0_rad, lon0_rad : float
            Geodetic latitude and longitude of the origin [rad].
        ground_altitude_m : float
            Altitude of the ground at the origin above mean sea level [m]; in the ground
            view ``down`` is minus the altitude above this level.
        geoid_separation_m : float, default: 0.0
            Height of the geoid above the WGS-84 ellipsoid at the site [m] (GGA field 11);
            used only to place the tangent plane.

        Returns
        -------
        LocalFrame

        Examples
        --------
        >>> import math
        >>> f = LocalFrame.on_ground(lat0_rad=math.radians(40.0), lon0_rad=math.radians(116.0),
        ...                          ground_altitude_m=50.0)
        >>> n, e, d = f.to_ground_ned(math.radians(40.001), math.radians(116.0), 196.0)
        >>> round(float(n), 2), abs(round(float(e), 2)), round(float(d), 2)
        (111.04, 0.0, -146.0)
        """
        check_interval("LocalFrame", "lat0_rad", lat0_rad, low=-math.pi / 2, high=math.pi / 2,
                       unit="rad")
        check_interval("LocalFrame", "lon0_rad", lon0_rad, low=-math.pi, high=2 * math.pi,
                       unit="rad")
        check_finite("LocalFrame", "ground_altitude_m", ground_altitude_m, unit="m")
        check_finite("LocalFrame", "geoid_separation_m", geoid_separation_m, unit="m")
        return cls(latitude_deg=math.degrees(lat0_rad), longitude_deg=math.degrees(lon0_rad),
                   height_m=ground_altitude_m + geoid_separation_m,
                   geoid_separation_m=geoid_separation_m)

    @property
    def lat0_rad(self) -> float:
        """Latitude of the origin [rad]."""
        return math.radians(self.latitude_deg)

    @property
    def lon0_rad(self) -> float:
        """Longitude of the origin [rad]."""
        return math.radians(self.longitude_deg)

    @property
    def ground_altitude_m(self) -> float:
        """Altitude of the origin above mean sea level [m]."""
        return self.height_m - self.geoid_separation_m

    def to_ned(self, latitude_deg: ArrayLike, longitude_deg: ArrayLike,
               height_m: ArrayLike = 0.0) -> NDArray[np.float64]:
        """NED coordinates [m] of geodetic points (heights above the origin's height).

        Parameters
        ----------
        latitude_deg, longitude_deg : array_like
            Geodetic positions [deg].
        height_m : array_like, default: 0.0
            Heights above the origin's ellipsoidal height [m].

        Returns
        -------
        ndarray, shape (..., 3)
        """
        lat, lon, h = np.broadcast_arrays(np.asarray(latitude_deg, float),
                                          np.asarray(longitude_deg, float),
                                          np.asarray(height_m, float) + self.height_m)
        n, e, d = pymap3d.geodetic2ned(lat, lon, h, self.latitude_deg, self.longitude_deg,
                                       self.height_m, ell=_WGS84, deg=True)
        return np.stack(np.broadcast_arrays(n, e, d), axis=-1).astype(float)

    def to_geodetic(self, north_m: ArrayLike, east_m: ArrayLike, down_m: ArrayLike = 0.0
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Latitude and longitude [deg] of NED points (the height is dropped).

        Parameters
        ----------
        north_m, east_m : array_like
            Position on the tangent plane [m].
        down_m : array_like, default: 0.0
            Along the plane's downward normal [m].

        Returns
        -------
        tuple of ndarray
            ``(latitude_deg, longitude_deg)``.
        """
        n, e, d = np.broadcast_arrays(np.asarray(north_m, float), np.asarray(east_m, float),
                                      np.asarray(down_m, float))
        lat, lon, _ = pymap3d.ned2geodetic(n, e, d, self.latitude_deg, self.longitude_deg,
                                           self.height_m, ell=_WGS84, deg=True)
        return np.asarray(lat, float), np.asarray(lon, float)

    def to_ground_ned(self, lat_rad: ArrayLike, lon_rad: ArrayLike, altitude_msl_m: ArrayLike
                      ) -> tuple[NDArray, NDArray, NDArray]:
        """Ground view: north, east [m] on the tangent plane and down = -(altitude - ground).

        Parameters
        ----------
        lat_rad, lon_rad : array_like
            Geodetic latitude and longitude [rad].
        altitude_msl_m : array_like
            Altitude above mean sea level [m] (GGA field 9).

        Returns
        -------
        tuple of ndarray
            ``(north_m, east_m, down_m)``.
        """
        height = np.asarray(altitude_msl_m, float) - self.ground_altitude_m
        ned = self.to_ned(np.degrees(lat_rad), np.degrees(lon_rad), height)
        return ned[..., 0], ned[..., 1], -height

    def from_ground_ned(self, north_m: ArrayLike, east_m: ArrayLike, down_m: ArrayLike
                        ) -> tuple[NDArray, NDArray, NDArray]:
        """Inverse of :meth:`to_ground_ned`: latitude, longitude [rad] and altitude MSL [m].

        ``to_ground_ned(*from_ground_ned(n, e, d))`` returns ``(n, e, d)`` to well below a
        millimetre (a fixed-point correction of the tangent-plane point; the map is the
        identity to within ~(distance / earth radius)).

        Parameters
        ----------
        north_m, east_m : array_like
            Position on the ground view's tangent plane [m].
        down_m : array_like
            Minus the height above the origin's ground [m].

        Returns
        -------
        tuple of ndarray
            ``(lat_rad, lon_rad, altitude_msl_m)``.
        """
        n, e, d = np.broadcast_arrays(*(np.asarray(a, float) for a in (north_m, east_m,
                                                                        down_m)))
        alt = self.ground_altitude_m - d
        target = np.stack([n, e], axis=-1)
        plane = target.copy()
        lat = lon = np.zeros_like(n)
        for _ in range(3):     # the error falls by ~(distance / earth radius) per pass
            lat_deg, lon_deg = self.to_geodetic(plane[..., 0], plane[..., 1], d)
            lat, lon = np.radians(lat_deg), np.radians(lon_deg)
            n2, e2, _ = self.to_ground_ned(lat, lon, alt)
            plane = plane + target - np.stack([n2, e2], axis=-1)
        return lat, lon, alt
