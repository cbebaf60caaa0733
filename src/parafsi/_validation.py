"""Small checks that raise :class:`~parafsi.ParameterError` with the thing, rule, value and unit."""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from typing import Any

from ._exceptions import ParameterError

__all__ = [
    "CASE_ID_RE",
    "check_case_id",
    "check_choice",
    "check_finite",
    "check_integer",
    "check_interval",
    "check_nonnegative",
    "check_positive",
]


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


def _as_float(owner: str, name: str, value: Any, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(
            f"{owner}: {name!r} must be a number{' in ' + unit if unit else ''}. "
            f"Got {value!r} ({type(value).__name__}) instead."
        )
    return float(value)


def check_finite(owner: str, name: str, value: Any, *, unit: str = "") -> float:
    """Return ``value`` as float, raising unless it is a finite number."""
    x = _as_float(owner, name, value, unit)
    if not math.isfinite(x):
        raise ParameterError(f"{owner}: {name!r} must be a finite number. Got {value!r} instead.")
    return x


def check_positive(owner: str, name: str, value: Any, *, unit: str = "") -> float:
    """Return ``value`` as float, raising unless it is finite and > 0."""
    x = _as_float(owner, name, value, unit)
    if not (math.isfinite(x) and x > 0.0):
        raise ParameterError(
            f"{owner}: {name!r} must be a finite number > 0{_unit(unit)}. "
            f"Got {value!r}{_unit(unit)} instead."
        )
    return x


def check_nonnegative(owner: str, name: str, value: Any, *, unit: str = "") -> float:
    """Return ``value`` as float, raising unless it is finite and >= 0."""
    x = _as_float(owner, name, value, unit)
    if not (math.isfinite(x) and x >= 0.0):
        raise ParameterError(
            f"{owner}: {name!r} must be a finite number >= 0{_unit(unit)}. "
            f"Got {value!r}{_unit(unit)} instead."
        )
    return x


def check_interval(
    owner: str,
    name: str,
    value: Any,
    *,
    low: float,
    high: float,
    unit: str = "",
    closed: tuple[bool, bool] = (True, True),
) -> float:
    """Return ``value`` as float, raising unless it lies in the interval [low, high].

    ``closed`` tells whether each end belongs to the interval.
    """
    x = _as_float(owner, name, value, unit)
    lo_ok = x >= low if closed[0] else x > low
    hi_ok = x <= high if closed[1] else x < high
    if not (math.isfinite(x) and lo_ok and hi_ok):
        lb = "[" if closed[0] else "("
        rb = "]" if closed[1] else ")"
        raise ParameterError(
            f"{owner}: {name!r} must lie in {lb}{low}, {high}{rb}{_unit(unit)}. "
            f"Got {value!r}{_unit(unit)} instead."
        )
    return x


def check_integer(owner: str, name: str, value: Any, *, minimum: int | None = None,
                  even: bool = False) -> int:
    """Return ``value`` as int, raising unless it is an integer (>= minimum, even if asked)."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ParameterError(
            f"{owner}: {name!r} must be an integer. Got {value!r} ({type(value).__name__}) instead."
        )
    too_small = minimum is not None and value < minimum
    if too_small or (even and value % 2):
        rule = ("an even integer" if even else "an integer") + (
            f" >= {minimum}" if minimum is not None else "")
        raise ParameterError(f"{owner}: {name!r} must be {rule}. Got {value!r} instead.")
    return value


def check_choice(owner: str, name: str, value: Any, choices: Iterable[str]) -> str:
    """Return ``value``, raising unless it is one of ``choices`` (listed in the message)."""
    options = sorted(choices)
    if value not in options:
        raise ParameterError(
            f"{owner}: {name!r} must be one of: {', '.join(options)}. Got {value!r} instead."
        )
    return value


#: A case id that can name a folder: letters, digits and ``. _ + -``, starting with a letter
#: or digit (so never ``..``, an absolute path or a path separator). The rule of
#: ``parafsi decks`` (``lsdyna_decks.sweep``), used by every command that turns a case id
#: into a folder name.
CASE_ID_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]*$")


def check_case_id(owner: str, value: Any) -> str:
    """A case id that can name a folder (ParameterError naming the rule otherwise).

    Parameters
    ----------
    owner : str
        What the id came from, for the message (``case.json of run/x``).
    value : object
        The id.

    Returns
    -------
    str
        The id, unchanged.
    """
    if not isinstance(value, str) or len(value) > 200 or not CASE_ID_RE.match(value):
        raise ParameterError(f"{owner}: case id {value!r} cannot name a folder (rule: letters, "
                             "digits and . _ + -, starting with a letter or digit, at most 200 "
                             "characters).")
    return value
