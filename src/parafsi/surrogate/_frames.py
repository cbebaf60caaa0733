"""Checks of the AeroTable's three CSV tables, shared by the reader and ``from_arrays``.

Each check raises the error class it is given (``ReadError`` when reading a file,
``ParameterError`` when building from arrays), naming the place, the column, the rule and
the offending value, so a hand-edited table fails with a message that points at the cell.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from .._exceptions import ParafsiError

__all__ = [
    "CX_COLUMNS",
    "CX_COLUMNS_V1",
    "OPENING_COLUMNS",
    "PHYSICAL_RANGES",
    "STATIC_COEFFICIENTS",
    "check_bool_column",
    "check_columns",
    "check_float_column",
    "check_grid",
    "check_physical",
    "check_range",
    "out_of_physical_range",
]

#: Static coefficient columns of ``static.csv`` with their parity in angle of attack.
STATIC_COEFFICIENTS: dict[str, str] = {"c_t": "even", "c_n": "odd", "c_m": "odd"}
OPENING_COLUMNS = ("t_over_t_fill", "drag_area_ratio", "drag_area_ratio_sigma",
                   "projected_area_ratio", "projected_area_ratio_sigma")
CX_COLUMNS = ("mass_ratio", "cx", "cx_sigma", "fill_constant", "fill_constant_sigma",
              "extrapolated")
#: Columns of ``opening_cx.csv`` in format version 1 (one fill constant in the header).
CX_COLUMNS_V1 = ("mass_ratio", "cx", "cx_sigma", "extrapolated")

#: Physical range of every aerodynamic quantity, used both on the summary rows before a fit
#: and when a table is read or built: name -> (low, high, low_open). ``low_open`` True means
#: low itself is out of range. The bounds are far outside any parachute's values (a DGB has
#: C_T ~ 0.55, |C_N| < 0.3, Cx 1-2, n 2-12) and only catch impossible numbers: a sign error,
#: a unit slip (1e3), a 1e30 "missing" sentinel. C_T, C_N: force over q S0 (no canopy drags
#: more than ~1.5 S0 q); C_m: moment over q S0 D0 about the confluence point (the force's arm
#: is below ~1.5 D0); Cx: peak over steady force; n: t_fill V / D0; the opening ratios: a
#: normalised drag or projected area during the opening (overshoot included).
PHYSICAL_RANGES: dict[str, tuple[float, float, bool]] = {
    "c_t": (0.0, 3.0, True),
    "cd0": (0.0, 3.0, True),
    "c_n": (-2.0, 2.0, False),
    "c_m": (-3.0, 3.0, False),
    "cx": (0.0, 10.0, True),
    "fill_constant": (0.0, 50.0, True),
    "drag_area_ratio": (0.0, 5.0, False),
    "projected_area_ratio": (0.0, 5.0, False),
}


def _range_text(name: str) -> str:
    lo, hi, lo_open = PHYSICAL_RANGES[name]
    return f"{lo:g} {'<' if lo_open else '<='} {name} <= {hi:g}"


def out_of_physical_range(name: str, values: NDArray) -> tuple[NDArray, str]:
    """Mask of the finite values of ``name`` outside :data:`PHYSICAL_RANGES`, and the rule.

    Non-finite values are not flagged here (missing values have their own rules).
    """
    lo, hi, lo_open = PHYSICAL_RANGES[name]
    v = np.asarray(values, dtype=float)
    with np.errstate(invalid="ignore"):
        bad = np.isfinite(v) & (((v <= lo) if lo_open else (v < lo)) | (v > hi))
    return bad, _range_text(name)


def check_physical(values: NDArray, name: str, where: str, error: type[ParafsiError], *,
                   column: str | None = None) -> NDArray:
    """Raise unless every value of ``name`` lies in its physical range (names the row)."""
    bad, rule = out_of_physical_range(name, values)
    if bad.any():
        row = int(np.flatnonzero(bad.ravel())[0])
        raise error(f"{where}: column {column or name!r} must satisfy {rule} (physical "
                    f"range, docs/formats.md); row {row} holds {values.ravel()[row]!r}.")
    return values


def check_columns(frame: pd.DataFrame, required: Sequence[str], where: str,
                  error: type[ParafsiError]) -> None:
    """Raise unless ``frame`` has every required column and no unknown one."""
    missing = [c for c in required if c not in frame.columns]
    unknown = [c for c in frame.columns if c not in required]
    if missing or unknown:
        parts = []
        if missing:
            parts.append(f"missing column(s) {', '.join(map(repr, missing))}")
        if unknown:
            parts.append(f"unknown column(s) {', '.join(map(repr, map(str, unknown)))}")
        raise error(f"{where}: {'; '.join(parts)}. Expected exactly: {', '.join(required)}.")
    if len(frame) == 0:
        raise error(f"{where}: the table has no rows.")


def check_float_column(frame: pd.DataFrame, column: str, where: str,
                       error: type[ParafsiError], *, minimum: float | None = None,
                       unit: str = "") -> NDArray:
    """Return ``frame[column]`` as float array; raise unless finite (and >= ``minimum``)."""
    try:
        values = pd.to_numeric(frame[column], errors="raise").to_numpy(dtype=float)
    except (TypeError, ValueError) as err:
        raise error(f"{where}: column {column!r} must hold numbers; {err}.") from err
    bad = ~np.isfinite(values)
    if minimum is not None:
        bad |= values < minimum
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        rule = "a finite number" + (f" >= {minimum:g}" if minimum is not None else "")
        u = f" {unit}" if unit else ""
        raise error(f"{where}: column {column!r} must be {rule}{u} in every row; "
                    f"row {row} holds {values[row]!r}{u}.")
    return values


def check_bool_column(frame: pd.DataFrame, column: str, where: str,
                      error: type[ParafsiError]) -> NDArray:
    """Return ``frame[column]`` as bool array; accepts True/False (any case) and 0/1."""
    col = frame[column]
    if col.dtype == bool:
        return col.to_numpy(dtype=bool)
    mapping = {"true": True, "false": False, "1": True, "0": False}
    text = col.astype(str).str.strip().str.lower()
    bad = ~text.isin(list(mapping))
    if bad.any():
        row = int(np.flatnonzero(bad.to_numpy())[0])
        raise error(f"{where}: column {column!r} must be true/false in every row; "
                    f"row {row} holds {col.iloc[row]!r}.")
    return text.map(mapping).to_numpy(dtype=bool)


def check_grid(values: NDArray, name: str, where: str, error: type[ParafsiError], *,
               unit: str = "", start: float | None = None, minimum: float | None = None,
               maximum: float | None = None) -> NDArray:
    """Raise unless ``values`` is strictly increasing (and starts at ``start``, within bounds)."""
    u = f" {unit}" if unit else ""
    if values.size > 1 and not np.all(np.diff(values) > 0.0):
        k = int(np.flatnonzero(np.diff(values) <= 0.0)[0])
        raise error(f"{where}: {name!r} must be strictly increasing; it goes from "
                    f"{values[k]!r} to {values[k + 1]!r}{u} at row {k + 1}.")
    if start is not None and values[0] != start:
        raise error(f"{where}: {name!r} must start at {start:g}{u} (the table is mirrored "
                    f"about it); it starts at {values[0]!r}{u}.")
    if minimum is not None and values[0] < minimum:
        raise error(f"{where}: {name!r} must be >= {minimum:g}{u}; got {values[0]!r}{u}.")
    if maximum is not None and values[-1] > maximum:
        raise error(f"{where}: {name!r} must be <= {maximum:g}{u}; got {values[-1]!r}{u}.")
    return values


def check_range(value: object, name: str, grid: NDArray, where: str,
                error: type[ParafsiError], *, unit: str = "") -> tuple[float, float]:
    """Return a sampled range ``(lo, hi)``; raise unless lo <= hi and the grid covers it."""
    u = f" {unit}" if unit else ""
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       and math.isfinite(v) for v in value)):
        raise error(f"{where}: range {name!r} must be [low, high] (two finite numbers{u}); "
                    f"got {value!r}.")
    lo, hi = float(value[0]), float(value[1])
    if lo > hi:
        raise error(f"{where}: range {name!r} must have low <= high; got [{lo!r}, {hi!r}]{u}.")
    if lo < grid[0] or hi > grid[-1]:
        raise error(f"{where}: the sampled range {name!r} [{lo!r}, {hi!r}]{u} must lie inside "
                    f"the table grid [{grid[0]!r}, {grid[-1]!r}]{u}.")
    return lo, hi
