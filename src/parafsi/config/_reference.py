"""The reference of every case-file key, generated from the section dataclasses.

``docs/case_keys.md`` is this text; a test keeps the two equal, so the documentation of
units, defaults and rules cannot drift from the code.
"""

from __future__ import annotations

import dataclasses
import math

from ._case import SECTIONS

__all__ = ["keys_reference"]


def _rule_text(meta: dict) -> str:
    rule, unit = meta.get("rule", "finite"), meta.get("unit", "")
    u = f" {unit}" if unit else ""
    if rule == "positive":
        return f"> 0{u}"
    if rule == "optional_positive":
        return f"> 0{u}, or omitted"
    if rule == "nonnegative":
        return f">= 0{u}"
    if rule == "interval":
        lo = -math.inf if meta.get("low") is None else meta["low"]
        hi = math.inf if meta.get("high") is None else meta["high"]
        if unit == "rad":
            return f"[{math.degrees(lo):g}, {math.degrees(hi):g}] deg"
        return f"[{lo:g}, {hi:g}]{u}"
    if rule == "integer":
        parts = ["even integer" if meta.get("even") else "integer"]
        if meta.get("minimum") is not None:
            parts.append(f">= {meta['minimum']}")
        return " ".join(parts)
    if rule == "choice":
        return "one of " + ", ".join(f"`{c}`" for c in meta["choices"])
    if rule == "text":
        return "text"
    if rule == "optional_text":
        return "text, or omitted"
    if rule == "bool":
        return "true / false"
    if rule == "positive_list":
        return f"list of numbers > 0{u}"
    return f"finite number{u}"


def _default_text(value: object, unit: str) -> str:
    if value is None:
        return "(none)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and unit == "rad":
        return f"{math.degrees(value):g}"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, tuple):
        return "[" + ", ".join(str(v) for v in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def keys_reference() -> str:
    """Markdown reference of every table and key of a case file (TOML names, SI units)."""
    lines = [
        "# Case-file keys",
        "",
        "Generated from the section dataclasses of `parafsi.config` by",
        "`parafsi.config.keys_reference()` (a test keeps this file equal to it). Every value is",
        "SI with the unit in the key name; `*_deg` keys are converted to radians on reading.",
        "A `[sweep.<table>]` table takes a list of values for any key below; the lists combine",
        "as every combination, or element-wise with `combine = \"zip\"` directly under",
        "`[sweep]` (lists of one length, case i takes the i-th values).",
        "",
    ]
    for table, cls in SECTIONS.items():
        doc = (cls.__doc__ or "").strip().splitlines()[0]
        lines += [f"## `[{table}]`", "", doc, "",
                  "| key | default | rule | meaning |", "|---|---|---|---|"]
        for f in dataclasses.fields(cls):
            meta = dict(f.metadata)
            unit = meta.get("unit", "")
            key = f.name[:-4] + "_deg" if unit == "rad" and f.name.endswith("_rad") else f.name
            default = f.default if f.default is not dataclasses.MISSING else None
            text = meta.get("doc", "").replace("|", "\\|")
            lines.append(f"| `{key}` | {_default_text(default, unit)} | {_rule_text(meta)} | "
                         f"{text} |")
        lines.append("")
    return "\n".join(lines)
