"""Case and sweep files (TOML) into frozen parameter objects in SI.

Every table of a case file is one section dataclass; an unknown table or key, a value of the
wrong type or outside its rule raises :class:`~parafsi.ConfigError` naming the key, the value,
the rule and the unit. See ``docs/formats.md`` for the file layout.

Examples
--------
>>> from parafsi.config import CaseConfig
>>> cfg = CaseConfig()                       # the seed's parachute
>>> round(cfg.geometry.nominal_diameter_m, 3)
2.72
"""

from __future__ import annotations

from ._case import SECTIONS, CaseConfig, Sweep, load_case, load_sweep, parse_overrides
from ._casejson import CASE_JSON, read_case_json, write_case_json
from ._reference import keys_reference
from ._sections import (
    UNIT_SYSTEMS,
    AirBoxSection,
    CanopySection,
    CaseSection,
    DescentSection,
    FabricSection,
    FlowSection,
    HpcSection,
    InflationSection,
    LinesSection,
    MeshSection,
    PayloadSection,
    RunSection,
    SolverSection,
    TapesSection,
)

__all__ = [
    "CASE_JSON",
    "SECTIONS",
    "UNIT_SYSTEMS",
    "AirBoxSection",
    "CanopySection",
    "CaseConfig",
    "CaseSection",
    "DescentSection",
    "FabricSection",
    "FlowSection",
    "HpcSection",
    "InflationSection",
    "LinesSection",
    "MeshSection",
    "PayloadSection",
    "RunSection",
    "SolverSection",
    "Sweep",
    "TapesSection",
    "keys_reference",
    "load_case",
    "load_sweep",
    "parse_overrides",
    "read_case_json",
    "write_case_json",
]
