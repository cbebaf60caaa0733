"""Parameters of the embedded inflation model (physical) and of its integrator (numerical)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from ..._exceptions import ParameterError
from ..._validation import (
    check_choice,
    check_interval,
    check_nonnegative,
    check_positive,
)
from ...config import FlowSection, InflationSection, PayloadSection
from ._aero import LATERAL_TO_AXIAL_ADDED_MASS, porosity_factor

__all__ = ["CASE_KINDS", "EmbeddedSettings", "InflationParameters"]

#: Inflation case kinds the model runs (the [case] kind of a case file).
CASE_KINDS = ("infinite_mass", "finite_mass")
#: Defaults come from the case-file sections, declared once there (with their sources).
_FLOW, _PAYLOAD, _INFLATION = FlowSection(), PayloadSection(), InflationSection()
#: Integrators of scipy.integrate.solve_ivp the model accepts (explicit ones suffice: the
#: stiffest mode, the shape response, has a period of ~0.1 s).
_METHODS = ("RK45", "DOP853", "RK23", "LSODA", "Radau", "BDF")


@dataclass(frozen=True, kw_only=True, slots=True)
class EmbeddedSettings:
    """Numerical settings of the embedded model (kept apart from the physics).

    Parameters
    ----------
    method : str, default: "RK45"
        ``scipy.integrate.solve_ivp`` method.
    rtol : float, default: 1e-7
        Relative tolerance. Halving it changes the seed metrics by < 1e-4 relative
        (tests/solvers/test_model.py).
    atol : float, default: 1e-9
        Absolute tolerance on the states (all O(1) or m/s).
    max_step_fraction : float, default: 0.02
        Largest step as a fraction of the fill time n D0 / V, so the steps resolve the end of
        the growth law (a kink in its slope) [-].
    """

    method: str = "RK45"
    rtol: float = 1e-7
    atol: float = 1e-9
    max_step_fraction: float = 0.02

    def __post_init__(self) -> None:
        check_choice("EmbeddedSettings", "method", self.method, _METHODS)
        check_interval("EmbeddedSettings", "rtol", self.rtol, low=1e-13, high=1e-2)
        check_positive("EmbeddedSettings", "atol", self.atol)
        check_interval("EmbeddedSettings", "max_step_fraction", self.max_step_fraction,
                       low=1e-4, high=1.0)


@dataclass(frozen=True, kw_only=True, slots=True)
class InflationParameters:
    """Everything the embedded inflation model needs, in SI.

    Build it from a case with :meth:`from_case`; the model coefficients are those of
    ``[inflation]`` (``parafsi.config.InflationSection``, docs/solvers.md). Every default is
    the default of the matching case-file key (``[flow]``, ``[payload]``, ``[inflation]``),
    declared once there with its source.

    Parameters
    ----------
    kind : {"infinite_mass", "finite_mass"}
        Confluence point fixed in a uniform stream, or payload free under gravity.
    nominal_diameter_m : float
        D0 [m].
    line_length_m : float
        Suspension lines, skirt to confluence point [m].
    geometric_porosity : float
        (Vent + gap area) / S0 [-].
    initial_radius_m : float
        Radius of the canopy bundle at line stretch [m].
    canopy_mass_kg : float
        Canopy cloth plus suspension lines [kg].
    speed_m_s : float
        Inflow speed (infinite mass) or speed at line stretch (finite mass) [m/s].
    angle_of_attack_rad : float
        Inflow inclination in the deck X-Z plane [rad].
    density_kg_m3 : float
        Air density [kg/m3].
    gravity_m_s2 : float
        Gravity along -Z (finite mass only) [m/s2].
    payload_mass_kg, payload_radius_m : float
        Payload cylinder [kg], [m] (finite mass only).
    drag_coefficient : float
        Cd0 on S0 [-].
    projected_diameter_ratio : float
        Dp / D0 [-].
    fill_constant : float
        n, filling distance n D0 [-].
    growth_exponent : float
        j of the growth law [-].
    shape_strouhal, shape_damping_ratio : float
        Shape (breathing) response: f Dp / V and damping ratio [-].
    pressure_strouhal, pressure_damping_ratio : float
        Drag build-up response: f Dp / V and damping ratio [-].
    added_mass_coefficient : float
        Impermeable axial added mass / (rho 2/3 pi (Dp/2)^3) [-].
    free_flight_fill_factor : float
        Filling-distance factor of finite-mass runs [-].
    normal_force_factor : float
        k_N of the static normal force [-].
    payload_drag_coefficient : float
        Payload drag on its end face [-].
    """

    kind: str
    nominal_diameter_m: float
    line_length_m: float
    geometric_porosity: float
    initial_radius_m: float
    canopy_mass_kg: float
    speed_m_s: float
    angle_of_attack_rad: float = _FLOW.angle_of_attack_rad
    density_kg_m3: float = _FLOW.density_kg_m3
    gravity_m_s2: float = _FLOW.gravity_m_s2
    payload_mass_kg: float = _PAYLOAD.mass_kg
    payload_radius_m: float = _PAYLOAD.radius_m
    drag_coefficient: float = _INFLATION.drag_coefficient
    projected_diameter_ratio: float = _INFLATION.projected_diameter_ratio
    fill_constant: float = _INFLATION.fill_constant
    growth_exponent: float = _INFLATION.growth_exponent
    shape_strouhal: float = _INFLATION.shape_strouhal
    shape_damping_ratio: float = _INFLATION.shape_damping_ratio
    pressure_strouhal: float = _INFLATION.pressure_strouhal
    pressure_damping_ratio: float = _INFLATION.pressure_damping_ratio
    added_mass_coefficient: float = _INFLATION.added_mass_coefficient
    free_flight_fill_factor: float = _INFLATION.free_flight_fill_factor
    normal_force_factor: float = _INFLATION.normal_force_factor
    payload_drag_coefficient: float = _INFLATION.payload_drag_coefficient

    def __post_init__(self) -> None:
        owner = "InflationParameters"
        check_choice(owner, "kind", self.kind, CASE_KINDS)
        for name, unit in (("nominal_diameter_m", "m"), ("line_length_m", "m"),
                           ("initial_radius_m", "m"), ("speed_m_s", "m/s"),
                           ("density_kg_m3", "kg/m3"), ("payload_mass_kg", "kg"),
                           ("payload_radius_m", "m"), ("drag_coefficient", ""),
                           ("fill_constant", ""), ("growth_exponent", ""),
                           ("shape_strouhal", ""), ("shape_damping_ratio", ""),
                           ("pressure_strouhal", ""), ("pressure_damping_ratio", ""),
                           ("free_flight_fill_factor", "")):
            check_positive(owner, name, getattr(self, name), unit=unit)
        for name, unit in (("canopy_mass_kg", "kg"), ("gravity_m_s2", "m/s2"),
                           ("added_mass_coefficient", ""), ("normal_force_factor", ""),
                           ("payload_drag_coefficient", "")):
            check_nonnegative(owner, name, getattr(self, name), unit=unit)
        check_interval(owner, "geometric_porosity", self.geometric_porosity, low=0.0, high=1.0)
        check_interval(owner, "projected_diameter_ratio", self.projected_diameter_ratio,
                       low=0.0, high=1.0, closed=(False, True))
        check_interval(owner, "angle_of_attack_rad", self.angle_of_attack_rad,
                       low=-math.pi / 2, high=math.pi / 2, unit="rad", closed=(False, False))
        if not self.initial_radius_m < self.projected_radius_m:
            raise ParameterError(
                f"{owner}: 'initial_radius_m' ({self.initial_radius_m} m, the folded bundle) "
                f"must be smaller than the steady projected radius Dp/2 = "
                f"{self.projected_radius_m:.4g} m; lower mesh.folded_radius_m or raise "
                "inflation.projected_diameter_ratio.")
        if not self.line_length_m > self.projected_radius_m:
            raise ParameterError(
                f"{owner}: 'line_length_m' ({self.line_length_m} m) must exceed the steady "
                f"projected radius Dp/2 = {self.projected_radius_m:.4g} m so that the lines "
                "reach the skirt.")

    @classmethod
    def from_case(cls, cfg: Any) -> InflationParameters:
        """Parameters of the case ``cfg`` (a :class:`parafsi.config.CaseConfig`).

        The canopy mass is the built parachute's (cloth, tapes and lines of the mesh, or
        the ``[descent]`` overrides; :func:`parafsi.meshing.mass.descent_masses`); the
        initial radius is the folded bundle's (``mesh.folded_radius_m``).
        """
        g = cfg.geometry
        inf = cfg.inflation
        from ...meshing.mass import descent_masses

        canopy_mass = float(descent_masses(cfg)["mass_kg"])
        coefficients = {f.name: getattr(inf, f.name) for f in dataclasses.fields(inf)}
        return cls(
            kind=cfg.case.kind,
            nominal_diameter_m=g.nominal_diameter_m,
            line_length_m=g.line_length_m,
            geometric_porosity=g.geometric_porosity,
            initial_radius_m=cfg.mesh.folded_radius_m,
            canopy_mass_kg=canopy_mass,
            speed_m_s=cfg.flow.speed_m_s,
            angle_of_attack_rad=cfg.flow.angle_of_attack_rad,
            density_kg_m3=cfg.flow.density_kg_m3,
            gravity_m_s2=cfg.flow.gravity_m_s2,
            payload_mass_kg=cfg.payload.mass_kg,
            payload_radius_m=cfg.payload.radius_m,
            **coefficients,
        )

    # --- derived quantities -------------------------------------------------------------
    @property
    def finite_mass(self) -> bool:
        """True for the free-payload (airdrop) case."""
        return self.kind == "finite_mass"

    @property
    def reference_area_m2(self) -> float:
        """S0 = pi D0^2 / 4 [m2]."""
        return math.pi / 4 * self.nominal_diameter_m**2

    @property
    def projected_diameter_m(self) -> float:
        """Steady projected diameter Dp [m]."""
        return self.projected_diameter_ratio * self.nominal_diameter_m

    @property
    def projected_radius_m(self) -> float:
        """Steady projected radius Dp / 2 [m]."""
        return 0.5 * self.projected_diameter_m

    @property
    def steady_drag_area_m2(self) -> float:
        """Cd0 S0 [m2]."""
        return self.drag_coefficient * self.reference_area_m2

    @property
    def initial_area_ratio(self) -> float:
        """a0 = (bundle radius / (Dp/2))^2, projected area at line stretch / steady [-]."""
        return (self.initial_radius_m / self.projected_radius_m) ** 2

    @property
    def axial_added_mass_kg(self) -> float:
        """Steady axial added mass, C_a k(lambda) rho (2/3) pi (Dp/2)^3 [kg]."""
        volume = 2.0 / 3.0 * math.pi * self.projected_radius_m**3
        return (self.added_mass_coefficient * porosity_factor(self.geometric_porosity)
                * self.density_kg_m3 * volume)

    @property
    def lateral_added_mass_kg(self) -> float:
        """Steady lateral added mass (axial x the hemisphere ratio 1.70/4.49) [kg]."""
        return LATERAL_TO_AXIAL_ADDED_MASS * self.axial_added_mass_kg

    @property
    def pressure_centre_height_m(self) -> float:
        """Height of the pressure centre above the confluence point [m]: the inflated skirt
        plane (lines taut to the projected radius) plus the centroid of a hemispherical
        shell, R/2 above its rim (the seed's 0.163 D0 for Dp/D0 = 0.65)."""
        rp = self.projected_radius_m
        return math.sqrt(self.line_length_m**2 - rp**2) + 0.5 * rp

    @property
    def fill_distance_m(self) -> float:
        """Filling distance n D0, times the free-flight factor for finite mass [m]."""
        factor = self.free_flight_fill_factor if self.finite_mass else 1.0
        return self.fill_constant * factor * self.nominal_diameter_m

    @property
    def fill_time_s(self) -> float:
        """Nominal fill time at the initial speed, fill distance / V [s]."""
        return self.fill_distance_m / self.speed_m_s

    @property
    def system_mass_kg(self) -> float:
        """Payload plus canopy and lines (finite mass) [kg]."""
        return self.payload_mass_kg + self.canopy_mass_kg

    @property
    def mass_ratio(self) -> float:
        """R_m = rho (Cd0 S0)^(3/2) / m_payload (French; 0 for infinite mass) [-]."""
        if not self.finite_mass:
            return 0.0
        return self.density_kg_m3 * self.steady_drag_area_m2**1.5 / self.payload_mass_kg

    def to_dict(self) -> dict[str, Any]:
        """The parameters and the main derived values (for the result file's ``model``)."""
        out: dict[str, Any] = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        out.update(
            reference_area_m2=self.reference_area_m2,
            projected_diameter_m=self.projected_diameter_m,
            steady_drag_area_m2=self.steady_drag_area_m2,
            initial_area_ratio=self.initial_area_ratio,
            axial_added_mass_kg=self.axial_added_mass_kg,
            lateral_added_mass_kg=self.lateral_added_mass_kg,
            porosity_factor=porosity_factor(self.geometric_porosity),
            pressure_centre_height_m=self.pressure_centre_height_m,
            fill_distance_m=self.fill_distance_m,
            fill_time_s=self.fill_time_s,
            mass_ratio=self.mass_ratio,
        )
        return out
