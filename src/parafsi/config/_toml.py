"""Write a case (and a sweep of chosen points) back as a TOML case file.

Only what a case file holds is written: tables of ``key = value`` with text, booleans,
numbers and lists of them (``None`` values, meaning "use the default", are left out). The
written file reads back with :func:`parafsi.config.load_sweep` to the same cases.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

__all__ = ["case_file_text"]


def _value(v: Any) -> str:
    if hasattr(v, "item") and not isinstance(v, (list, tuple, str)):
        v = v.item()                       # numpy scalars
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"a case file cannot hold the number {v!r}")
        return repr(float(v))
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise ValueError(f"a case file cannot hold {type(v).__name__} values ({v!r})")


def case_file_text(case: Any, sweep: Mapping[str, Sequence[Any]] | None = None, *,
                   combine: str = "product", comment: str = "") -> str:
    """TOML text of ``case`` with an optional ``[sweep]`` of ``section.key`` lists.

    Parameters
    ----------
    case : CaseConfig
        The base case (``case.case_id`` is left out: a sweep names its cases).
    sweep : mapping of str to sequence, optional
        ``{"flow.speed_m_s": [...], ...}``; every list of one length when ``combine`` is
        ``"zip"``.
    combine : {"product", "zip"}, default: "product"
        How the lists combine (``[sweep] combine``).
    comment : str, default: ""
        Lines written first as TOML comments.

    Returns
    -------
    str
    """
    lines = [f"# {line}" if line else "#" for line in comment.splitlines()]
    data = case.to_dict()
    data["case"].pop("case_id", None)
    for section, values in data.items():
        lines += ["", f"[{section}]"]
        lines += [f"{k} = {_value(v)}" for k, v in values.items() if v is not None]
    if sweep:
        lines += ["", "[sweep]", f"combine = {_value(combine)}"]
        by_section: dict[str, list[str]] = {}
        for dotted, values in sweep.items():
            section, _, key = dotted.partition(".")
            by_section.setdefault(section, []).append(f"{key} = {_value(list(values))}")
        for section, entries in by_section.items():
            lines += ["", f"[sweep.{section}]", *entries]
    return "\n".join(lines) + "\n"
