"""Summary table (DESIGN contract 6) and per-run history.csv, written atomically.

Columns are those of docs/formats.md ("Summary table"): identity and termination, case
columns, then metric columns, SI units in the names, empty cells where a metric does not
apply; ``status`` and ``reason`` say why.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_write_text
from ._metrics import InflationMetrics
from ._result import HISTORY_COLUMNS, OPTIONAL_COLUMNS, RunResult

__all__ = ["CASE_COLUMNS", "METRIC_COLUMNS", "SUMMARY_COLUMNS", "history_table",
           "summary_row", "write_history", "write_summary"]

CASE_COLUMNS = ("kind", "speed_m_s", "angle_of_attack_rad", "density_kg_m3",
                "payload_mass_kg", "nominal_diameter_m", "reference_area_m2")
METRIC_COLUMNS = ("force_source", "peak_force_n", "peak_time_s", "steady_start_s",
                  "steady_end_s", "steady_force_n", "cd0", "drag_area_m2", "cx",
                  "fill_time_s", "time_max_projected_area_s", "max_projected_area_m2",
                  "steady_projected_area_m2", "dp_over_d0", "breathing_amplitude_n",
                  "breathing_frequency_hz", "mass_ratio", "c_t", "c_n", "c_m",
                  "moment_reference")
SUMMARY_COLUMNS = ("case_id", "source", "status", "reason", *CASE_COLUMNS, *METRIC_COLUMNS)


def _case_values(run: RunResult) -> dict[str, Any]:
    c = run.case
    if c is None:
        return {}
    return {"kind": c.case.kind, "speed_m_s": c.flow.speed_m_s,
            "angle_of_attack_rad": c.flow.angle_of_attack_rad,
            "density_kg_m3": c.flow.density_kg_m3, "payload_mass_kg": c.payload.mass_kg,
            "nominal_diameter_m": c.geometry.nominal_diameter_m,
            "reference_area_m2": c.reference_area_m2}


def summary_row(run: RunResult, metrics: InflationMetrics | None, *,
                reason: str = "") -> dict[str, Any]:
    """One summary-table row: identity, status, case columns, metrics (or a reason).

    Parameters
    ----------
    run : RunResult
        The read run: its case id, source, status, case (for the case columns; none when
        the run has no case) and, without metrics, its force source and missing data.
    metrics : InflationMetrics or None
        The run's metrics (SI); None when they could not be computed (the metric columns
        stay empty and the run's missing data become reasons).
    reason : str, default: ""
        A reason put first in the ``reason`` column (e.g. why there are no metrics).

    Returns
    -------
    dict of str to object
        Column name -> value; the ``reason`` cell joins every distinct reason with ``; ``.
    """
    row: dict[str, Any] = {"case_id": run.case_id, "source": run.source,
                           "status": run.status}
    row.update(_case_values(run))
    reasons = [reason] if reason else []
    if metrics is not None:
        m = asdict(metrics)
        for col in METRIC_COLUMNS:
            row[col] = m.get(col)
        reasons.extend(metrics.reasons)  # they cover what the run misses
        # except a flag on the data themselves (implausible samples left out)
        reasons.extend(f"flagged: {x}" for x in run.missing if x.startswith("plausible "))
    else:
        row["force_source"] = run.force_source
        reasons.extend(f"missing {x}" for x in run.missing)
    reasons.extend(f"not read: {p}" for p in run.problems)
    row["reason"] = "; ".join(dict.fromkeys(r for r in reasons if r))
    return row


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, (float, np.floating)):
        return "" if not math.isfinite(float(v)) else f"{float(v):.10g}"
    return str(v)


def _csv(columns: Iterable[str], rows: Iterable[Mapping[str, Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = list(columns)
    w.writerow(cols)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in cols])
    return buf.getvalue()


def write_summary(path: str | os.PathLike, rows: Iterable[Mapping[str, Any]]) -> Path:
    """Write ``summary.csv`` (columns :data:`SUMMARY_COLUMNS`) atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (replaced atomically).
    rows : iterable of mapping
        One mapping of column name -> value per run (as :func:`summary_row` gives); a
        missing column, None or a non-finite float is an empty cell.

    Returns
    -------
    Path
        The written file.
    """
    return atomic_write_text(path, _csv(SUMMARY_COLUMNS, rows))


def history_table(run: RunResult) -> tuple[list[str], np.ndarray]:
    """history.csv columns and values: the fixed columns, then the optional ones present."""
    cols = list(HISTORY_COLUMNS) + [c for c in OPTIONAL_COLUMNS if c in run.series]
    n = run.time_s.size
    data = np.full((n, len(cols)), np.nan)
    data[:, 0] = run.time_s
    for j, c in enumerate(cols[1:], start=1):
        if c in run.series:
            data[:, j] = run.series[c].values
    return cols, data


def write_history(path: str | os.PathLike, run: RunResult) -> Path:
    """Write the run's SI time series (``history.csv``) atomically.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (replaced atomically).
    run : RunResult
        The read run; its time and series (SI) give the columns of :func:`history_table`,
        NaN written as an empty cell.

    Returns
    -------
    Path
        The written file.
    """
    cols, data = history_table(run)
    rows = ({c: data[i, j] for j, c in enumerate(cols)} for i in range(data.shape[0]))
    return atomic_write_text(path, _csv(cols, rows))
