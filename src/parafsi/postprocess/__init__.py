"""Post-processing of LS-DYNA and embedded-model inflation runs.

One entry point, :func:`read_run`, reads a run directory (d3plot family, binout, the ASCII
time-history files, d3hsp/messag/stdout, or the embedded model's native files) into a
:class:`RunResult` of SI time series; :func:`inflation_metrics` turns it into
:class:`InflationMetrics`; :func:`projected_area` is the area of the union of projected
shells. See docs/postprocess.md.

Examples
--------
>>> import numpy as np
>>> from parafsi.postprocess import projected_area
>>> square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.]])
>>> round(float(projected_area(square, np.array([[0, 1, 2, 3]])).area_m2[0]), 3)
1.0
"""

from __future__ import annotations

from ..units import DIMENSIONS, UNIT_SYSTEMS, UnitSystem
from ._area import DEFAULT_RESOLUTION, ProjectedArea, projected_area
from ._ascii import ASCII_FORMATS, AsciiFormat, read_ascii, register_ascii_format
from ._binout import read_binout
from ._d3plot import AreaHistory, D3plotInfo, d3plot_area, inspect_d3plot
from ._history import Channel, TimeHistory
from ._metrics import (
    InflationMetrics,
    SteadySettings,
    SteadyWindow,
    inflation_metrics,
    steady_window,
)
from ._native import read_native
from ._result import RunResult, Series
from ._run import RESULT_FORMATS, ResultFormat, read_run, register_format
from ._status import TerminationStatus, read_status
from ._summary import SUMMARY_COLUMNS, summary_row, write_history, write_summary

__all__ = [
    "ASCII_FORMATS",
    "DEFAULT_RESOLUTION",
    "DIMENSIONS",
    "RESULT_FORMATS",
    "SUMMARY_COLUMNS",
    "UNIT_SYSTEMS",
    "AreaHistory",
    "AsciiFormat",
    "Channel",
    "D3plotInfo",
    "InflationMetrics",
    "ProjectedArea",
    "ResultFormat",
    "RunResult",
    "Series",
    "SteadySettings",
    "SteadyWindow",
    "TerminationStatus",
    "TimeHistory",
    "UnitSystem",
    "d3plot_area",
    "inflation_metrics",
    "inspect_d3plot",
    "projected_area",
    "read_ascii",
    "read_binout",
    "read_native",
    "read_run",
    "read_status",
    "register_ascii_format",
    "register_format",
    "steady_window",
    "summary_row",
    "write_history",
    "write_summary",
]
