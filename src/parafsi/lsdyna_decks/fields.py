"""Declarative card schema and the one generic formatter for LS-DYNA fixed-format cards.

A keyword is described, never hand-written: its cards are tuples of :class:`Field` (name,
type, width, and which id namespace the field defines or references); optional cards carry a
:class:`When` condition; repeated data are :class:`Rows` (a vectorised table), :class:`IdList`
(ids, eight per line) or :class:`Repeat` (one group of cards per sub-record).
:func:`format_value` and :func:`format_card` turn values into columns; bulk rows go through
the vectorised kernel in :mod:`parafsi.lsdyna_decks._rows`.

Format rules (LS-DYNA Keyword User's Manual, Vol. I, "General card format"; see
docs/lsdyna_decks.md): standard cards are 8 fields of 10 columns; *NODE uses I8 + 3 x E16 +
2 x I8 and element cards 8-column integers; in long format (``*KEYWORD LONG=Y``) every field
narrower than 20 columns becomes 20 wide. Numbers are right-justified, text left-justified.
A value that does not fit is never truncated: :class:`FieldOverflow` (a
:class:`~parafsi.WriteError`) names the keyword, the field and the value.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from decimal import Decimal
from typing import Any

from .._exceptions import WriteError

__all__ = [
    "LONG_WIDTH",
    "Card",
    "Field",
    "FieldOverflow",
    "IdList",
    "RefBy",
    "Repeat",
    "Rows",
    "When",
    "field_width",
    "format_card",
    "format_value",
    "header_line",
]

#: Width of every field narrower than this in long format [columns].
LONG_WIDTH = 20
#: Significant digits a float in a card field must keep when it is shortened to fit: six
#: (relative error <= 5e-6, far below the precision of any material or flow datum) is what
#: a positive value with a one-digit exponent keeps in 10 columns ("2.53313e-4"); a value
#: that cannot keep them makes the deck switch to long format.
MIN_SIGNIFICANT_DIGITS = 6
#: Largest relative rounding error accepted when a float is shortened to fit its field.
FLOAT_RTOL = 0.5 * 10.0 ** (1 - MIN_SIGNIFICANT_DIGITS)


class FieldOverflow(WriteError):
    """A value does not fit its field: raised instead of truncating.

    Attributes
    ----------
    keyword, field : str
        Where it happened.
    value : object
        The value that does not fit.
    width : int
        The field width [columns].
    long_would_fit : bool
        Whether long format (20-column fields) could hold it; :class:`~.deck.Deck` then
        switches the whole deck to ``*KEYWORD LONG=Y``.
    """

    def __init__(self, keyword: str, field: str, value: Any, width: int, *,
                 reason: str = "does not fit", long_would_fit: bool = False) -> None:
        hint = (" (long format, *KEYWORD LONG=Y, would hold it)" if long_would_fit else "")
        super().__init__(f"{keyword} field {field!r}: value {value!r} {reason} in {width} "
                         f"columns{hint}; values are never truncated.")
        self.keyword, self.field, self.value, self.width = keyword, field, value, width
        self.long_would_fit = long_would_fit


@dataclass(frozen=True, slots=True)
class RefBy:
    """A reference whose id namespace depends on another field (e.g. LSTRSTYP selects part
    set, part or segment set for LSTRSID). ``table`` maps that field's value to the
    namespace; a value not in the table means "no reference".

    Parameters
    ----------
    field : str
        Attribute of the record whose value selects the namespace (e.g. ``"lstrstyp"``).
    table : mapping
        That field's value -> id namespace of the reference (``"part_set"``, ``"part"``,
        ...).
    default : object, default: 0
        Value the selecting field takes when it is blank (None): LS-DYNA's default for it.
    """

    field: str
    table: Mapping[Any, str]
    default: Any = 0

    def namespace(self, record: Any) -> str | None:
        value = getattr(record, self.field)
        return self.table.get(self.default if value is None else value)


@dataclass(frozen=True, slots=True)
class Field:
    """One field of a card.

    Parameters
    ----------
    name : str
        Attribute of the keyword dataclass holding the value.
    kind : type
        ``int``, ``float`` or ``str``.
    width : int, default: 10
        Columns in standard format; long format widens fields below 20 to 20.
    label : str, optional
        Manual name for the ``$#`` comment header when it differs from ``name``
        (e.g. ``as`` for the attribute ``as_``); comma-separated names for a multi-column
        field (``"x,y,z"``).
    defines : str, optional
        Id namespace this field defines (``"part"``, ``"node_set"``, ...); the
        referential-integrity checker collects these.
    ref : str or RefBy, optional
        Id namespace this field references; 0 and blank mean "none".
    count : int, default: 1
        For :class:`Rows` only: the attribute is an (n, count) array written as ``count``
        adjacent columns (``n1..n8``).
    style : str, default: "fixed"
        For float :class:`Rows` columns: ``"fixed"`` (absolute resolution, coordinates) or
        ``"sci"`` (relative resolution).
    zero_default : int or float, optional
        The value LS-DYNA uses when this field is blank *or 0*, where that value is not 0
        (SF, SFA/SFO: 1.0; TSSFAC: 0.9; PFAC: 0.1, ...). A fixed-format reader reads a blank
        field as 0 and then replaces 0 by the default, so an explicit 0 never means zero in
        such a field; :func:`~.check.check_deck` refuses a deck that writes 0 into one
        (write blank for the default, a non-zero value otherwise). Default: None (0 is 0).
    """

    name: str
    kind: type = float
    width: int = 10
    label: str | None = None
    defines: str | None = None
    ref: str | RefBy | None = None
    count: int = 1
    style: str = "fixed"
    zero_default: int | float | None = None

    @property
    def header(self) -> str:
        """Label written in the ``$#`` comment line."""
        return self.label or self.name

    def column_labels(self) -> tuple[str, ...]:
        """One label per written column (``n1 .. n8`` for a multi-column field)."""
        if self.name.startswith("_"):
            return ("",) * self.count
        if self.count == 1:
            return (self.header,)
        names = self.header.split(",")
        if len(names) == self.count:
            return tuple(names)
        return tuple(f"{self.header}{k + 1}" for k in range(self.count))


_OPS: dict[str, Callable[[Any, Any], bool]] = {
    "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
    "==": operator.eq, "!=": operator.ne, "in": lambda a, b: a in b,
    "not in": lambda a, b: a not in b,
}


@dataclass(frozen=True, slots=True)
class When:
    """Condition for an optional card: ``getattr(record, field) <op> value``.

    ``op`` is one of ``< <= > >= == != in "not in"``, ``"given"`` (the field is not
    None) or ``"any_given"`` (any of the fields named in ``value`` is not None; ``field`` is
    the first of them). A blank (None) field takes ``blank``, LS-DYNA's default, before
    comparing.

    Parameters
    ----------
    field : str
        Attribute of the record the condition reads.
    op : str
        Comparison operator, ``"given"`` or ``"any_given"`` (see above); anything else
        raises ``ValueError``.
    value : object, optional
        Right-hand side of the comparison (a container for ``in`` / ``"not in"``, the tuple
        of attribute names for ``"any_given"``); unused by ``"given"``; default: None.
    blank : object, default: 0
        Value a blank (None) field takes before comparing: LS-DYNA's default for it.
    """

    field: str
    op: str
    value: Any = None
    blank: Any = 0

    def __post_init__(self) -> None:
        if self.op not in {"given", "any_given"} and self.op not in _OPS:
            raise ValueError(f"When: unknown operator {self.op!r}")

    @property
    def names(self) -> tuple[str, ...]:
        """Every attribute the condition reads."""
        return tuple(self.value) if self.op == "any_given" else (self.field,)

    def __call__(self, record: Any) -> bool:
        if self.op == "any_given":
            return any(getattr(record, n) is not None for n in self.value)
        v = getattr(record, self.field)
        if self.op == "given":
            return v is not None
        return bool(_OPS[self.op](self.blank if v is None else v, self.value))


@dataclass(frozen=True, slots=True)
class Card:
    """One line of fields, written when ``when`` (optional) holds.

    Parameters
    ----------
    fields : tuple of Field
        The fields of the line, left to right (at most 80 columns in standard format).
    when : When, optional
        Condition on the record for writing the card; default: None (always written).
    """

    fields: tuple[Field, ...]
    when: When | None = None

    def active(self, record: Any) -> bool:
        return self.when is None or self.when(record)


@dataclass(frozen=True, slots=True)
class Rows:
    """A table: one line per row; every field's attribute is an array (or a scalar that is
    broadcast, or None for a blank column). Written by the vectorised kernel.

    ``long_break=k`` writes each row on two lines in long format, after the first ``k``
    fields (the two-card *ELEMENT_SOLID form, which keeps long lines within 160 columns).

    Parameters
    ----------
    fields : tuple of Field
        The columns of a row, left to right; each names an array attribute of shape ``(n,)``
        (``(n, count)`` for a multi-column field) of the record.
    when : When, optional
        Condition on the record for writing the table; default: None (always written).
    header : bool, default: True
        Write the ``$#`` field-name comment line above the rows (when comments are on).
    long_break : int, optional
        Number of fields on the first line of a row in long format, the rest going on a
        second line; default: None (one line per row in both formats).
    line_break : int, optional
        Number of fields on the first line of a row in both formats, the rest going on a
        second line (two-card rows such as *ELEMENT_SHELL_BETA); default: None.
    """

    fields: tuple[Field, ...]
    when: When | None = None
    header: bool = True
    long_break: int | None = None
    line_break: int | None = None

    def active(self, record: Any) -> bool:
        return self.when is None or self.when(record)


@dataclass(frozen=True, slots=True)
class IdList:
    """A 1-D array of ids written ``per_line`` per line (e.g. *SET_NODE_LIST).

    Parameters
    ----------
    name : str
        Attribute of the record holding the ids, an integer array of shape ``(n,)``.
    width : int, default: 10
        Columns of each id in standard format; 20 in long format.
    per_line : int, default: 8
        Ids per line; the last line holds the remainder.
    ref : str or RefBy, optional
        Id namespace the ids reference (checked by the referential-integrity checker);
        default: None.
    when : When, optional
        Condition on the record for writing the list; default: None (always written).
    """

    name: str
    width: int = 10
    per_line: int = 8
    ref: str | RefBy | None = None
    when: When | None = None

    def active(self, record: Any) -> bool:
        return self.when is None or self.when(record)


@dataclass(frozen=True, slots=True)
class Repeat:
    """The cards of every sub-record in the tuple attribute ``name``, in order.

    Parameters
    ----------
    name : str
        Attribute of the record holding the tuple of sub-records (each a ``Record`` that
        renders its own cards).
    when : When, optional
        Condition on the record for writing the sub-records; default: None (always written).
    """

    name: str
    when: When | None = None

    def active(self, record: Any) -> bool:
        return self.when is None or self.when(record)


def field_width(field_or_width: Field | int, long_format: bool) -> int:
    """Width of a field in the chosen format [columns].

    Parameters
    ----------
    field_or_width : Field or int
        The field, or its standard-format width [columns].
    long_format : bool
        Whether the deck is in long format (``*KEYWORD LONG=Y``): widths below
        :data:`LONG_WIDTH` become :data:`LONG_WIDTH`.

    Returns
    -------
    int
        The width [columns].
    """
    w = field_or_width if isinstance(field_or_width, int) else field_or_width.width
    return max(w, LONG_WIDTH) if long_format else w


def _compact_float(s: str) -> str:
    """``1e-05`` -> ``1.e-5``, ``2.5e+20`` -> ``2.5e20``: shortest text a Fortran and a Python
    reader both read as the same number; always with a decimal point."""
    if "e" in s:
        mant, exp = s.split("e")
        e = int(exp)
        mant = mant.rstrip("0") if "." in mant else mant + "."
        return f"{mant}e{e}"
    if "." not in s and "inf" not in s and "nan" not in s:
        s += "."
    return s


def _shortest(value: float, prec: int) -> str:
    """The shorter of the exponent and the positional text of ``value`` at ``prec``
    significant digits (positional on a tie: ``28600.`` rather than ``2.86e4``)."""
    sci = _compact_float(f"{value:.{prec - 1}e}")
    pos = format(Decimal(f"{value:.{prec}g}"), "f")
    pos = pos.rstrip("0") if "." in pos else pos + "."
    return pos if len(pos) <= len(sci) else sci


def _float_text(value: float, width: int) -> str | None:
    """Shortest text of ``value`` within ``width`` columns keeping FLOAT_RTOL, or None.

    First the fewest significant digits that give back exactly the same double (so
    ``4.3e8`` rather than ``430000000.``); when that is too wide, the most digits that fit,
    accepted only within FLOAT_RTOL.
    """
    exact = None
    for prec in range(1, 18):
        s = f"{value:.{prec}g}"
        if float(s) == value:
            exact = prec
            break
    s = _shortest(value, exact)
    if len(s) <= width:
        return s
    for prec in range(exact - 1, 0, -1):
        s = _shortest(value, prec)
        if len(s) <= width:
            if abs(float(s) - value) <= FLOAT_RTOL * abs(value):
                return s
            return None
    return None


def format_value(value: Any, field: Field, *, keyword: str, long_format: bool = False) -> str:
    """One field as text of exactly its width (blank for None).

    Parameters
    ----------
    value : int, float, str or None
        The value; None writes a blank field. Integer fields take integral floats and bools;
        float fields must be finite.
    field : Field
        The field (its kind and width).
    keyword : str
        Keyword name, for error messages.
    long_format : bool, default: False
        Write in long format (fields at least 20 columns wide).

    Returns
    -------
    str
        The text, numbers right-justified and text left-justified.

    Raises
    ------
    FieldOverflow
        When the value does not fit (never truncated).
    WriteError
        When the value has the wrong type (e.g. 2.5 for an integer field).
    """
    width = field_width(field, long_format)
    if value is None:
        return " " * width
    kind = field.kind
    if kind is str:
        s = str(value)
        if len(s) > width:
            raise FieldOverflow(keyword, field.name, value, width)
        if not s.isascii() or "\n" in s:
            raise WriteError(f"{keyword} field {field.name!r}: {value!r} must be one line "
                             "of ASCII text.")
        return s.ljust(width)
    if isinstance(value, bool):
        value = int(value)
    if kind is int:
        if isinstance(value, float):
            if not value.is_integer():
                raise WriteError(f"{keyword} field {field.name!r}: {value!r} is not an "
                                 "integer.")
            value = int(value)
        try:
            s = str(int(value))
        except (TypeError, ValueError) as err:
            raise WriteError(f"{keyword} field {field.name!r}: {value!r} is not an "
                             "integer.") from err
        if len(s) > width:
            raise FieldOverflow(keyword, field.name, value, width,
                                long_would_fit=len(s) <= LONG_WIDTH and not long_format)
        return s.rjust(width)
    try:
        x = float(value)
    except (TypeError, ValueError) as err:
        raise WriteError(f"{keyword} field {field.name!r}: {value!r} is not a number.") from err
    if not math.isfinite(x):
        raise WriteError(f"{keyword} field {field.name!r}: {value!r} is not a finite number "
                         "and cannot be written.")
    # floats keep one blank in front so that adjacent fields stay apart for the eye, unless
    # the full width is needed to keep the precision
    s = _float_text(x, width - 1) or _float_text(x, width)
    if s is None:
        fits_long = (not long_format
                     and _float_text(x, max(width, LONG_WIDTH)) is not None)
        raise FieldOverflow(keyword, field.name, value, width,
                            reason=f"cannot keep {MIN_SIGNIFICANT_DIGITS} significant digits",
                            long_would_fit=fits_long)
    return s.rjust(width)


def format_card(fields: tuple[Field, ...], record: Any, *, keyword: str,
                long_format: bool = False) -> str:
    """One card (line) of ``record``'s values; trailing blank fields are dropped.

    A field whose name starts with ``_`` is an unused column and always blank.

    Parameters
    ----------
    fields : tuple of Field
        The fields of the card, left to right.
    record : object
        The record (keyword dataclass) holding a value for each field name.
    keyword : str
        Keyword name, for error messages.
    long_format : bool, default: False
        Write in long format (fields at least 20 columns wide).

    Returns
    -------
    str
        The line, without a newline.

    Raises
    ------
    FieldOverflow, WriteError
        As :func:`format_value`.
    """
    return "".join(
        " " * field_width(f, long_format) if f.name.startswith("_")
        else format_value(getattr(record, f.name), f, keyword=keyword, long_format=long_format)
        for f in fields).rstrip()


def header_line(fields: tuple[Field, ...], *, long_format: bool = False,
                columns: int | None = None) -> str:
    """``$#`` comment naming the fields above their columns (as LS-PrePost and PyDyna write);
    only the first ``columns`` columns when given (trailing blank columns are not written).

    Parameters
    ----------
    fields : tuple of Field
        The fields of the card or table, left to right; unused (``_``) fields get blank
        labels and a multi-column field one label per column.
    long_format : bool, default: False
        Lay the labels out for long format (fields at least 20 columns wide).
    columns : int, optional
        Number of written columns to label (a multi-column field counts ``count``);
        default: None (all).

    Returns
    -------
    str
        The comment line, starting with ``$#``, without a newline.
    """
    parts = []
    for f in fields:
        w = field_width(f, long_format)
        for label in f.column_labels():
            keep = w - 2 if not parts else w - 1      # the first column also holds "$#"
            parts.append(label[:keep].rjust(w))
    text = "".join(parts[:columns])
    return ("$#" + text[2:]).rstrip()
