"""Structural inflation solver: the deck's own canopy, lines and payload, integrated in time.

``parafsi solve DIR --backend structural`` reads each case's ``main.k`` and includes through
the deck writer's card schema (:func:`read_model`, SI), integrates the membranes
(constant-strain triangles, MAT_FABRIC orthotropic with a tension-field rule), the cables
(tension only), the rigid payload, gravity and self-contact with LS-DYNA's explicit central
difference scheme and time step, drives the canopy with a control-volume air model (one
uniform internal pressure; not FSI) and writes LS-DYNA's own result files (glstat, spcforc,
secforc, d3plot, d3hsp) plus ``structural_run.json`` with ``source = structural``.
Equations, sources and limits: docs/solvers.md, "Structural backend".
"""

from __future__ import annotations

from ._air import AirModel, AirSettings, CanopyAirGeometry, canopy_geometry
from ._contact import SelfContact
from ._model import AirConditions, DeckModelError, StructuralModel, read_model
from ._runner import AIR_FILE, RESULT_FILE, SOURCE, run_case, simulate_model
from ._solver import Integrator, StructuralRunError

__all__ = [
    "AIR_FILE",
    "RESULT_FILE",
    "SOURCE",
    "AirConditions",
    "AirModel",
    "AirSettings",
    "CanopyAirGeometry",
    "DeckModelError",
    "Integrator",
    "SelfContact",
    "StructuralModel",
    "StructuralRunError",
    "canopy_geometry",
    "read_model",
    "run_case",
    "simulate_model",
]
