"""Physical parameters of the parachute-payload system, the deployment trigger and the release.

Geometry (canopy body axis z_s from the canopy toward the hinge, payload axis z_w away from
it), as derived in docs/dynamics.md:

* inflated canopy: a spherical cap of projected radius R0 and height H0 (the seed: "resembles a
  hemisphere"; R0 = H0 = 0.326 D0 gives the seed's 0.163 D0 = R0/2 centroid term in Eq. (20));
* lines of length l_s from the skirt rim (radius R0) to the hinge; the cap's centroid (thin
  shell) H0/2 above the skirt plane, ``H0/2 + sqrt(l_s^2 - R0^2)`` from the hinge: the point
  whose air-relative velocity gives the angle of attack;
* apparent mass attached at the cap's centre of curvature, radius ``Rc = (R0^2 + H0^2)/(2 H0)``
  below the apex, ``sqrt(l_s^2 - R0^2) + H0 - Rc`` from the hinge (potential flow: no
  translation-rotation coupling and zero rotational added inertia about that point);
* physical mass properties of canopy + lines: centre of mass ``L_s`` from the hinge and
  inertia about it as built (:meth:`DescentSystem.from_case`: the mesh,
  :func:`parafsi.meshing.mass.descent_masses`) or given; when not given, those of the cap
  (thin shell): ``L_s`` = the centroid's distance and seed Eq. (20), transverse
  ``m (R0^2 + H0^2)/3 - m (H0/2)^2``, axial ``2 m R0^2 / 3``;
* payload: homogeneous cylinder, seed Eq. (10), CG ``riser + h/2`` below the hinge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._exceptions import ParameterError
from .._validation import check_finite, check_interval, check_nonnegative, check_positive
from ..constants import STANDARD_GRAVITY_M_S2

__all__ = [
    "CanopyParams",
    "DelayTrigger",
    "DescentSystem",
    "PayloadParams",
    "Release",
    "StaticLineTrigger",
]

#: Highest release accepted [m above ground]: the model's ISA troposphere (one lapse rate)
#: ends at 11 km.
MAX_RELEASE_HEIGHT_M = 11_000.0
#: Fastest release accepted [m/s]: the descent model is incompressible (Mach < ~0.7).
MAX_RELEASE_SPEED_M_S = 250.0
#: Potential-flow added mass of a thin hemispherical cup, axial / (rho R0^3) [-]
#: (vortex-ring panel method, ../shared/reference/dynamics.md section 2.2).
HEMISPHERE_AXIAL_COEFFICIENT = 4.49
#: Same, lateral / (rho R0^3) [-].
HEMISPHERE_LATERAL_COEFFICIENT = 1.70


@dataclass(frozen=True, kw_only=True, slots=True)
class CanopyParams:
    """Inflated canopy with its lines, as one rigid body.

    Parameters
    ----------
    nominal_diameter_m : float
        D0, reference length of the coefficients [m].
    reference_area_m2 : float
        S0 [m2].
    mass_kg : float
        Canopy + lines mass [kg].
    inflated_radius_m : float
        R0, projected radius of the inflated canopy [m].
    inflated_height_m : float
        H0, height of the inflated canopy above its skirt plane [m].
    line_length_m : float
        Skirt to confluence point [m].
    apparent_mass_axial_coefficient : float, default: 4.49
        Axial apparent mass / (rho R0^3) [-] (hemisphere, potential flow).
    apparent_mass_lateral_coefficient : float, default: 1.70
        Lateral apparent mass / (rho R0^3) [-].
    apparent_inertia_coefficient : float, default: 0.0
        Transverse apparent inertia about the apparent-mass centre / (rho R0^5) [-]
        (exactly 0 for a spherical cap in potential flow).
    centre_of_mass_to_hinge_m : float, optional
        L_s, canopy + lines centre of mass to the confluence point along the canopy axis [m];
        default: the inflated cap's centroid, ``H0/2 + sqrt(l_s^2 - R0^2)``.
    inertia_transverse_kg_m2 : float, optional
        Canopy + lines inertia about a transverse axis through the centre of mass [kg m2];
        default: seed Eq. (20), ``m (R0^2 + H0^2)/3 - m (H0/2)^2``.
    inertia_axial_kg_m2 : float, optional
        Same about the canopy axis [kg m2]; default: ``2 m R0^2 / 3``.
    """

    nominal_diameter_m: float
    reference_area_m2: float
    mass_kg: float
    inflated_radius_m: float
    inflated_height_m: float
    line_length_m: float
    apparent_mass_axial_coefficient: float = HEMISPHERE_AXIAL_COEFFICIENT
    apparent_mass_lateral_coefficient: float = HEMISPHERE_LATERAL_COEFFICIENT
    apparent_inertia_coefficient: float = 0.0
    centre_of_mass_to_hinge_m: float | None = None
    inertia_transverse_kg_m2: float | None = None
    inertia_axial_kg_m2: float | None = None

    def __post_init__(self) -> None:
        for name, unit in (("nominal_diameter_m", "m"), ("reference_area_m2", "m2"),
                           ("mass_kg", "kg"), ("inflated_radius_m", "m"),
                           ("inflated_height_m", "m"), ("line_length_m", "m")):
            check_positive("CanopyParams", name, getattr(self, name), unit=unit)
        for name, unit in (("centre_of_mass_to_hinge_m", "m"),
                           ("inertia_transverse_kg_m2", "kg m2"),
                           ("inertia_axial_kg_m2", "kg m2")):
            if getattr(self, name) is not None:
                check_positive("CanopyParams", name, getattr(self, name), unit=unit)
        for name in ("apparent_mass_axial_coefficient", "apparent_mass_lateral_coefficient",
                     "apparent_inertia_coefficient"):
            check_nonnegative("CanopyParams", name, getattr(self, name))
        if self.line_length_m <= self.inflated_radius_m:
            raise ParameterError(
                f"CanopyParams: 'line_length_m' ({self.line_length_m} m) must exceed the "
                f"inflated radius ({self.inflated_radius_m} m) for the lines to meet at the "
                "confluence point.")

    @property
    def length_below_hinge_m(self) -> float:
        """Hinge to the payload's lowest point when hanging straight (riser + cylinder) [m]."""
        return self.riser_length_m + self.height_m

    @property
    def _skirt_to_hinge_m(self) -> float:
        """Inflated skirt plane to the confluence point [m]."""
        return math.sqrt(self.line_length_m**2 - self.inflated_radius_m**2)

    @property
    def hinge_to_aero_point_m(self) -> float:
        """Confluence point to the inflated cap's centroid (thin shell, H0/2 above the skirt
        plane), where the angle of attack is taken [m]."""
        return 0.5 * self.inflated_height_m + self._skirt_to_hinge_m

    @property
    def hinge_to_apparent_centre_m(self) -> float:
        """Confluence point to the cap's centre of curvature [m]."""
        r0, h0 = self.inflated_radius_m, self.inflated_height_m
        return self._skirt_to_hinge_m + h0 - (r0**2 + h0**2) / (2.0 * h0)

    @property
    def cg_to_hinge_m(self) -> float:
        """L_s: canopy + lines centre of mass to the confluence point [m]."""
        if self.centre_of_mass_to_hinge_m is not None:
            return self.centre_of_mass_to_hinge_m
        return self.hinge_to_aero_point_m

    @property
    def cg_to_apparent_centre_m(self) -> float:
        """Canopy CG to the centre of curvature, toward the hinge [m] (negative when the
        centre lies beyond the CG, seen from the hinge)."""
        if self.centre_of_mass_to_hinge_m is None:
            r0, h0 = self.inflated_radius_m, self.inflated_height_m
            return (r0**2 + h0**2) / (2.0 * h0) - 0.5 * h0
        return self.cg_to_hinge_m - self.hinge_to_apparent_centre_m

    @property
    def cg_to_aero_point_m(self) -> float:
        """Canopy CG to the cap's centroid, toward the hinge [m] (0 for the cap's CG)."""
        if self.centre_of_mass_to_hinge_m is None:
            return 0.0
        return self.cg_to_hinge_m - self.hinge_to_aero_point_m

    @property
    def inertia_kg_m2(self) -> tuple[float, float]:
        """(transverse, axial) inertia about the CG [kg m2]: as given, else seed Eq. (20)."""
        m, r0, h0 = self.mass_kg, self.inflated_radius_m, self.inflated_height_m
        trans = (m * (r0**2 + h0**2) / 3.0 - m * (0.5 * h0) ** 2
                 if self.inertia_transverse_kg_m2 is None else self.inertia_transverse_kg_m2)
        axial = (2.0 * m * r0**2 / 3.0 if self.inertia_axial_kg_m2 is None
                 else self.inertia_axial_kg_m2)
        return trans, axial

    def apparent_mass_kg(self, density_kg_m3: float) -> tuple[float, float]:
        """(axial, lateral) apparent mass at full inflation [kg]."""
        r3 = density_kg_m3 * self.inflated_radius_m**3
        return (self.apparent_mass_axial_coefficient * r3,
                self.apparent_mass_lateral_coefficient * r3)


@dataclass(frozen=True, kw_only=True, slots=True)
class PayloadParams:
    """Homogeneous rigid cylinder below the hinge.

    Parameters
    ----------
    mass_kg, radius_m, height_m : float
        Cylinder mass [kg], radius [m] and height [m].
    riser_length_m : float, default: 0.0
        Hinge to the cylinder's top face [m].
    aero : bool, default: False
        Apply cylinder drag (off in the seed: "aerodynamic forces of the warhead neglected").
    axial_drag_coefficient : float, default: 0.82
        Drag coefficient on the end face for axial flow [-] (Hoerner, *Fluid-Dynamic Drag*,
        1965, ch. 3: blunt cylinder, length/diameter ~ 2-3).
    crossflow_drag_coefficient : float, default: 1.2
        Drag coefficient on the side area 2 r h for cross flow [-] (Hoerner ch. 3:
        circular cylinder, subcritical Reynolds number).
    """

    mass_kg: float
    radius_m: float
    height_m: float
    riser_length_m: float = 0.0
    aero: bool = False
    axial_drag_coefficient: float = 0.82
    crossflow_drag_coefficient: float = 1.2

    def __post_init__(self) -> None:
        for name, unit in (("mass_kg", "kg"), ("radius_m", "m"), ("height_m", "m")):
            check_positive("PayloadParams", name, getattr(self, name), unit=unit)
        check_nonnegative("PayloadParams", "riser_length_m", self.riser_length_m, unit="m")
        check_nonnegative("PayloadParams", "axial_drag_coefficient",
                          self.axial_drag_coefficient)
        check_nonnegative("PayloadParams", "crossflow_drag_coefficient",
                          self.crossflow_drag_coefficient)
        if not isinstance(self.aero, bool):
            raise ParameterError(f"PayloadParams: 'aero' must be True or False. "
                                 f"Got {self.aero!r}.")

    @property
    def length_below_hinge_m(self) -> float:
        """Hinge to the payload's lowest point when hanging straight (riser + cylinder) [m]."""
        return self.riser_length_m + self.height_m

    @property
    def cg_to_hinge_m(self) -> float:
        """L_w: payload CG to the hinge [m]."""
        return self.riser_length_m + 0.5 * self.height_m

    @property
    def inertia_kg_m2(self) -> tuple[float, float]:
        """(transverse, axial) inertia about the CG, seed Eq. (10) [kg m2]."""
        m, r, h = self.mass_kg, self.radius_m, self.height_m
        return m * (3 * r**2 + h**2) / 12.0, 0.5 * m * r**2


@dataclass(frozen=True, kw_only=True, slots=True)
class DelayTrigger:
    """Line stretch a fixed time after release (timer or measured deployment delay).

    Parameters
    ----------
    delay_s : float
        Release to line stretch [s].
    """

    delay_s: float

    def __post_init__(self) -> None:
        check_nonnegative("DelayTrigger", "delay_s", self.delay_s, unit="s")


@dataclass(frozen=True, kw_only=True, slots=True)
class StaticLineTrigger:
    """Line stretch when the hinge is ``length_m`` from the (moving) release platform.

    Parameters
    ----------
    length_m : float
        Static line plus deployment-bag and line length at stretch [m].
    """

    length_m: float

    def __post_init__(self) -> None:
        check_positive("StaticLineTrigger", "length_m", self.length_m, unit="m")


@dataclass(frozen=True, kw_only=True, slots=True)
class DescentSystem:
    """Everything physical about the system except the aerodynamic table.

    Parameters
    ----------
    canopy : CanopyParams
    payload : PayloadParams
    trigger : DelayTrigger or StaticLineTrigger
        Line-stretch trigger.
    fill_constant : float, optional
        Overrides the AeroTable's fill constant n (t_fill = n D0 / V) [-].
    gravity_m_s2 : float, default: 9.80665
        Gravity [m/s2].
    """

    canopy: CanopyParams
    payload: PayloadParams
    trigger: DelayTrigger | StaticLineTrigger = field(
        default_factory=lambda: DelayTrigger(delay_s=0.0))
    fill_constant: float | None = None
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2

    def __post_init__(self) -> None:
        if not isinstance(self.trigger, (DelayTrigger, StaticLineTrigger)):
            raise ParameterError("DescentSystem: 'trigger' must be a DelayTrigger or a "
                                 f"StaticLineTrigger. Got {self.trigger!r}.")
        if self.fill_constant is not None:
            check_positive("DescentSystem", "fill_constant", self.fill_constant)
        check_nonnegative("DescentSystem", "gravity_m_s2", self.gravity_m_s2, unit="m/s2")

    @property
    def total_mass_kg(self) -> float:
        """Canopy + payload mass [kg]."""
        return self.canopy.mass_kg + self.payload.mass_kg

    def check_release(self, release: Release) -> None:
        """Refuse a release whose hinge is not above the payload's own length (the payload
        would start on or in the ground).

        Parameters
        ----------
        release : Release
            The release to check.

        Raises
        ------
        ParameterError
            ``release.height_m`` <= ``payload.length_below_hinge_m``.
        """
        low = self.payload.length_below_hinge_m
        if not release.height_m > low:
            raise ParameterError(
                f"Release: 'height_m' ({release.height_m:g} m, the hinge above ground) must "
                f"exceed the payload's length below the hinge ({low:g} m = riser + "
                "cylinder height): the payload would start on the ground.")

    @classmethod
    def from_case(cls, case) -> DescentSystem:
        """Build from a :class:`parafsi.config.CaseConfig` (its canopy, lines, payload and
        descent sections). The canopy + lines mass, centre of mass and inertia are the built
        mesh's (constructed shape; :func:`parafsi.meshing.mass.descent_masses`) unless
        ``[descent] canopy_mass_kg``, ``line_mass_kg``, ``canopy_cg_to_hinge_m``,
        ``canopy_inertia_transverse_kg_m2`` / ``canopy_inertia_axial_kg_m2`` override them;
        the aerodynamics and the apparent mass stay on the inflated cap."""
        from ..meshing.mass import descent_masses

        d, geo, pay = case.descent, case.geometry, case.payload
        d0 = geo.nominal_diameter_m
        mass = descent_masses(case)
        canopy = CanopyParams(
            nominal_diameter_m=d0, reference_area_m2=geo.nominal_area_m2,
            mass_kg=float(mass["mass_kg"]),
            centre_of_mass_to_hinge_m=float(mass["canopy_cg_to_hinge_m"]),
            inertia_transverse_kg_m2=float(mass["canopy_inertia_transverse_kg_m2"]),
            inertia_axial_kg_m2=float(mass["canopy_inertia_axial_kg_m2"]),
            inflated_radius_m=d.inflated_radius_d0 * d0,
            inflated_height_m=d.inflated_height_d0 * d0, line_length_m=case.lines.length_m,
            apparent_mass_axial_coefficient=d.apparent_mass_axial_coefficient,
            apparent_mass_lateral_coefficient=d.apparent_mass_lateral_coefficient,
            apparent_inertia_coefficient=d.apparent_inertia_coefficient)
        payload = PayloadParams(
            mass_kg=pay.mass_kg, radius_m=pay.radius_m, height_m=pay.height_m,
            riser_length_m=pay.riser_length_m, aero=d.payload_aero,
            axial_drag_coefficient=d.payload_axial_drag_coefficient,
            crossflow_drag_coefficient=d.payload_crossflow_drag_coefficient)
        trigger = (DelayTrigger(delay_s=d.deployment_delay_s)
                   if d.deployment_trigger == "delay"
                   else StaticLineTrigger(length_m=d.static_line_length_m))
        return cls(canopy=canopy, payload=payload, trigger=trigger,
                   fill_constant=d.fill_constant)


@dataclass(frozen=True, kw_only=True, slots=True)
class Release:
    """Where and how the payload leaves the platform.

    Parameters
    ----------
    latitude_deg, longitude_deg : float
        GPS fix of the payload at release [deg].
    height_m : float
        Hinge height above the (flat) ground at release [m].
    velocity_ned_m_s : array_like, default: (0, 0, 0)
        Ground velocity at release, NED [m/s] (a tethered balloon: zero).
    heading_rad : float, default: 0.0
        Payload yaw at release [rad] (matters only with payload aerodynamics).
    drifts_with_wind : bool, default: False
        The platform drifts with the wind (a free balloon, or an aircraft whose ground
        velocity is airspeed plus wind): the Monte Carlo adds each sample's wind error at
        the release height to the release velocity, so a wind bias moves the whole
        descent with the air (docs/dynamics.md, "Uncertainties").
    """

    latitude_deg: float
    longitude_deg: float
    height_m: float
    velocity_ned_m_s: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    heading_rad: float = 0.0
    drifts_with_wind: bool = False

    def __post_init__(self) -> None:
        check_interval("Release", "latitude_deg", self.latitude_deg, low=-90, high=90,
                       unit="deg")
        check_interval("Release", "longitude_deg", self.longitude_deg, low=-180, high=360,
                       unit="deg")
        check_positive("Release", "height_m", self.height_m, unit="m")
        check_finite("Release", "heading_rad", self.heading_rad, unit="rad")
        if self.height_m > MAX_RELEASE_HEIGHT_M:
            raise ParameterError(f"Release: 'height_m' must be <= {MAX_RELEASE_HEIGHT_M:g} m "
                                 "above ground (the descent model's atmosphere and wind "
                                 f"end there). Got {self.height_m!r} m instead.")
        v = np.asarray(self.velocity_ned_m_s, float)
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise ParameterError("Release: 'velocity_ned_m_s' must be 3 finite numbers "
                                 f"(north, east, down) in m/s. Got {self.velocity_ned_m_s!r}.")
        speed = float(np.linalg.norm(v))
        if speed > MAX_RELEASE_SPEED_M_S:
            raise ParameterError(f"Release: the release speed |velocity_ned_m_s| must be <= "
                                 f"{MAX_RELEASE_SPEED_M_S:g} m/s (subsonic airdrop). Got "
                                 f"{speed:.6g} m/s instead.")
        if not isinstance(self.drifts_with_wind, bool):
            raise ParameterError(f"Release: 'drifts_with_wind' must be True or False. "
                                 f"Got {self.drifts_with_wind!r}.")
        v.setflags(write=False)
        object.__setattr__(self, "velocity_ned_m_s", v)

    @classmethod
    def balloon(cls, latitude_deg: float, longitude_deg: float, height_m: float, *,
                wind=None) -> Release:
        """From a balloon: at rest over the ground, or drifting with ``wind`` when given."""
        v = np.zeros(3)
        if wind is not None:
            v[:2] = wind.velocity(height_m)
        return cls(latitude_deg=latitude_deg, longitude_deg=longitude_deg,
                   height_m=height_m, velocity_ned_m_s=v, drifts_with_wind=wind is not None)

    @classmethod
    def aircraft(cls, latitude_deg: float, longitude_deg: float, height_m: float, *,
                 airspeed_m_s: float, heading_rad: float, wind=None) -> Release:
        """From an aircraft in level flight: airspeed along ``heading_rad`` plus the wind."""
        check_positive("Release.aircraft", "airspeed_m_s", airspeed_m_s, unit="m/s")
        v = np.array([airspeed_m_s * math.cos(heading_rad),
                      airspeed_m_s * math.sin(heading_rad), 0.0])
        if wind is not None:
            v[:2] += wind.velocity(height_m)
        return cls(latitude_deg=latitude_deg, longitude_deg=longitude_deg,
                   height_m=height_m, velocity_ned_m_s=v, heading_rad=heading_rad,
                   drifts_with_wind=wind is not None)

    def with_velocity(self, velocity_ned_m_s: ArrayLike) -> Release:
        """A copy with another (measured) release velocity [m/s]; no longer tied to the
        wind (``drifts_with_wind`` False)."""
        return Release(latitude_deg=self.latitude_deg, longitude_deg=self.longitude_deg,
                       height_m=self.height_m, velocity_ned_m_s=np.asarray(velocity_ned_m_s),
                       heading_rad=self.heading_rad)
