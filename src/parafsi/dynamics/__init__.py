"""Nine-degree-of-freedom parachute-payload descent, impact prediction and release decision.

Two rigid bodies (canopy with lines, cylindrical payload) joined at the confluence point by a
spherical hinge; canopy apparent mass with the complete Kirchhoff coupling; aerodynamics from
an AeroTable; ISA atmosphere through measured ground values; wind profiles with a log law
near the ground and optional Dryden turbulence; stages from release to ground impact.
Reduced 6-DOF (locked hinge) and 3-DOF (point mass) models share the inputs. See
docs/dynamics.md for the equations and docs/validation.md for the checks.

Importing this package compiles nothing; the numba kernels compile (or load from the cache)
on first use.
"""

from __future__ import annotations

from .aero import AeroData, AnalyticAero, as_aero_data
from .atmosphere import Atmosphere, UniformAtmosphere
from .calibration import DropCalibration, calibrate_drop, drop_fall_time
from .decision import (
    CircleArea,
    PolygonArea,
    ReleaseDecision,
    circle_intersection_area,
    decide_release,
    overlap_fraction,
    parse_area_circle,
    read_landing_area,
)
from .document import PREDICTION_FORMAT, prediction_document
from .geodesy import LocalFrame
from .montecarlo import MonteCarloSettings, Prediction, Uncertainty, monte_carlo
from .parameters import (
    CanopyParams,
    DelayTrigger,
    DescentSystem,
    PayloadParams,
    Release,
    StaticLineTrigger,
)
from .simulation import (
    MODELS,
    DescentResult,
    DescentSimulation,
    Impact,
    SolverSettings,
    predict_impact,
    system_energy,
)
from .wind import (
    DrydenScales,
    PerturbationField,
    WindCoverage,
    WindProfile,
    dryden_field,
    dryden_low_altitude,
    read_profile_text,
    read_wind_csv,
    read_wind_file,
)

__all__ = [
    "MODELS",
    "PREDICTION_FORMAT",
    "AeroData",
    "AnalyticAero",
    "Atmosphere",
    "CanopyParams",
    "CircleArea",
    "DelayTrigger",
    "DescentResult",
    "DescentSimulation",
    "DescentSystem",
    "DropCalibration",
    "DrydenScales",
    "Impact",
    "LocalFrame",
    "MonteCarloSettings",
    "PayloadParams",
    "PerturbationField",
    "PolygonArea",
    "Prediction",
    "Release",
    "ReleaseDecision",
    "SolverSettings",
    "StaticLineTrigger",
    "Uncertainty",
    "UniformAtmosphere",
    "WindCoverage",
    "WindProfile",
    "as_aero_data",
    "calibrate_drop",
    "circle_intersection_area",
    "decide_release",
    "drop_fall_time",
    "dryden_field",
    "dryden_low_altitude",
    "monte_carlo",
    "overlap_fraction",
    "parse_area_circle",
    "predict_impact",
    "prediction_document",
    "read_landing_area",
    "read_profile_text",
    "read_wind_csv",
    "read_wind_file",
    "system_energy",
]
