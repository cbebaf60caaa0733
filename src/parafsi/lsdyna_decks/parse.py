"""Read keyword decks back through the same card schema that writes them.

The writer's schema (:mod:`.fields`, :mod:`.keywords`, :mod:`.tables`) is read in reverse:
every keyword line is matched to its :class:`~._base.Keyword` class (option suffixes such as
``_TITLE`` included), each :class:`~.fields.Card` takes one data line sliced at the schema's
column widths, :class:`~.fields.Rows` take every remaining line (two per row where the
schema breaks rows), :class:`~.fields.IdList` the remaining ids and :class:`~.fields.Repeat`
one sub-record after the other. ``*INCLUDE`` files are read in place, relative to the
including file. There is one schema, so a keyword parafsi writes is always one it reads.

Reading rules (LS-DYNA Keyword User's Manual, "General card format"):

* ``$`` lines are comments; a blank field reads as None (LS-DYNA's blank, *not* 0: the
  caller applies the default; :func:`field_value` does it with the schema's
  ``zero_default``, where an explicit 0 means the default too);
* ``*KEYWORD LONG=Y`` widens every field narrower than 20 columns to 20 (as the writer);
* an optional card (``When`` condition) is read when its condition holds on the fields
  read so far; a trailing card that is missing reads as all blank (LS-DYNA's defaults);
* a keyword the schema does not describe is kept as raw text lines (:class:`RawKeyword`)
  so that a caller can refuse it by name.
"""

from __future__ import annotations

import dataclasses
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._exceptions import ReadError
from . import keywords as _keywords
from . import tables as _tables
from ._base import Keyword, Record
from .fields import Card, Field, IdList, Repeat, Rows, field_width

__all__ = ["ParsedDeck", "RawKeyword", "field_value", "keyword_classes", "parse_deck",
           "parse_text"]

#: Header line of every file parafsi writes naming the deck's unit system.
_UNIT_LINE = re.compile(r"^\$\s*unit system:\s*(\S+)", re.IGNORECASE)


def keyword_classes() -> dict[str, type[Keyword]]:
    """Every keyword class of the schema by its keyword name (``"*SECTION_SHELL"``)."""
    out: dict[str, type[Keyword]] = {}
    for module in (_keywords, _tables):
        for name in module.__all__:
            cls = getattr(module, name)
            if isinstance(cls, type) and issubclass(cls, Keyword) and cls.keyword:
                out[cls.keyword] = cls
    return out


@dataclass(frozen=True, slots=True)
class RawKeyword:
    """A keyword the schema does not describe: its line and its data lines, unparsed.

    Parameters
    ----------
    keyword : str
        The keyword line (upper case, without trailing blanks).
    lines : tuple of str
        Its data lines (comments removed).
    file : str
        The file it came from.
    """

    keyword: str
    lines: tuple[str, ...]
    file: str


@dataclass(frozen=True, slots=True)
class ParsedDeck:
    """A deck read back: keywords in file order, the files read and the declared units.

    Parameters
    ----------
    keywords : tuple
        :class:`~._base.Keyword` instances (and :class:`RawKeyword` for keywords outside the
        schema), main file first, each include in place of its ``*INCLUDE``.
    files : tuple of Path
        Every file read, in reading order.
    unit_system : str or None
        The unit system the main file's header declares (``$ unit system: kg-m-s``), None
        when it declares none.
    long_format : bool
        Whether the main file is ``*KEYWORD LONG=Y``.
    """

    keywords: tuple[Any, ...]
    files: tuple[Path, ...] = field(default_factory=tuple)
    unit_system: str | None = None
    long_format: bool = False

    def find(self, cls: type[Keyword]) -> list[Any]:
        """Every keyword of class ``cls``, in order.

        Parameters
        ----------
        cls : type
            A keyword class of the schema.
        """
        return [k for k in self.keywords if type(k) is cls]

    @property
    def raw(self) -> list[RawKeyword]:
        """The keywords outside the schema."""
        return [k for k in self.keywords if isinstance(k, RawKeyword)]


def field_value(record: Any, name: str) -> Any:
    """A field's value with LS-DYNA's default applied: blank, or 0 where the schema marks a
    ``zero_default``, gives that default; otherwise the value as read (None when blank).

    Parameters
    ----------
    record : Keyword or Record
        A parsed keyword.
    name : str
        Attribute (field) name.
    """
    value = getattr(record, name)
    for item in type(record).cards:
        fields = item.fields if isinstance(item, (Card, Rows)) else ()
        for f in fields:
            if f.name == name and f.zero_default is not None and (value is None or value == 0):
                return f.zero_default
    return value


class _Lines:
    """The data lines of one keyword block, consumed card by card."""

    def __init__(self, lines: list[str]) -> None:
        self.lines, self.pos = lines, 0

    def more(self) -> bool:
        return self.pos < len(self.lines)

    def take(self) -> str | None:
        if self.pos >= len(self.lines):
            return None
        self.pos += 1
        return self.lines[self.pos - 1]


def _columns(fields: tuple[Field, ...], long_format: bool) -> list[tuple[Field, int, int]]:
    """(field, start, width) of every written column, a multi-column field once per column."""
    out, col = [], 0
    for f in fields:
        w = field_width(f, long_format)
        for _ in range(f.count):
            out.append((f, col, w))
            col += w
    return out


def _convert(text: str, f: Field, where: str) -> Any:
    s = text.strip()
    if not s or f.name.startswith("_"):
        return None
    if f.kind is str:
        return text.rstrip()
    try:
        if f.kind is int:
            x = float(s)
            if not x.is_integer():
                raise ValueError
            return int(x)
        return float(s.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise ReadError(f"{where}: field {f.header!r} holds {s!r}, which is not "
                        f"{'an integer' if f.kind is int else 'a number'}.") from None


def _read_card(card: Card, line: str | None, values: dict[str, Any], long_format: bool,
               where: str) -> None:
    line = line or ""
    if len(card.fields) == 1 and card.fields[0].kind is str:      # a title or file name
        f = card.fields[0]
        values[f.name] = line.rstrip()[: field_width(f, long_format) if f.width < 80 else None]
        return
    for f, start, w in _columns(card.fields, long_format):
        if not f.name.startswith("_"):
            values[f.name] = _convert(line[start:start + w], f, where)


def _column_values(block: np.ndarray, start: int, w: int, f: Field, where: str):
    """One fixed-width column of a row block (uint8 matrix) as an array, None when blank."""
    cells = np.ascontiguousarray(block[:, start:start + w]).view(f"S{w}").reshape(-1)
    stripped = np.char.strip(cells)
    blank = stripped == b""
    if blank.all():
        return None
    if blank.any():
        stripped = np.where(blank, b"0" if f.kind is int else b"nan", stripped)
    try:
        values = stripped.astype(np.float64)
    except ValueError:
        bad = next(c for c in stripped if not _is_number(c))
        raise ReadError(f"{where}: column {f.header!r} holds {bad.decode(errors='replace')!r}, "
                        "which is not a number.") from None
    if f.kind is int:
        if not np.all(values == np.round(values)):
            raise ReadError(f"{where}: column {f.header!r} holds a non-integer value.")
        return values.astype(np.int64)
    return values


def _is_number(text: bytes) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _matrix(lines: list[str], width: int) -> np.ndarray:
    """Lines as a (n, width) uint8 matrix, short lines padded with blanks."""
    data = "".join(line[:width].ljust(width) for line in lines).encode("ascii")
    return np.frombuffer(data, dtype=np.uint8).reshape(len(lines), width)


def _read_rows(rows: Rows, lines: _Lines, values: dict[str, Any], long_format: bool,
               where: str) -> None:
    brk = rows.line_break if rows.line_break is not None else (
        rows.long_break if long_format else None)
    parts = [rows.fields[:brk], rows.fields[brk:]] if brk is not None else [rows.fields]
    rest = lines.lines[lines.pos:]
    lines.pos = len(lines.lines)
    per_row = len(parts)
    if len(rest) % per_row:
        raise ReadError(f"{where}: {len(rest)} data lines, not a whole number of "
                        f"{per_row}-line rows.")
    for k, fields in enumerate(parts):
        cols = _columns(fields, long_format)
        width = max((s + w for _, s, w in cols), default=0)
        block = _matrix(rest[k::per_row], width)
        by_field: dict[str, list] = {}
        for f, start, w in cols:
            by_field.setdefault(f.name, []).append(
                _column_values(block, start, w, f, where) if len(block) else
                np.zeros(0, dtype=np.int64 if f.kind is int else np.float64))
        for f in fields:
            if f.name.startswith("_"):
                continue
            got = by_field[f.name]
            if all(g is None for g in got):
                values[f.name] = None
                continue
            fill = 0 if f.kind is int else np.nan
            got = [np.full(len(block), fill) if g is None else g for g in got]
            values[f.name] = np.column_stack(got) if f.count > 1 else got[0]


def _read_ids(item: IdList, lines: _Lines, values: dict[str, Any], long_format: bool,
              where: str) -> None:
    w = field_width(item.width, long_format)
    ids = []
    while lines.more():
        line = lines.take() or ""
        for start in range(0, len(line), w):
            v = _convert(line[start:start + w], Field(item.name, int, w), where)
            if v is not None:
                ids.append(v)
    values[item.name] = np.asarray(ids, dtype=np.int64)


def _sub_record_class(cls: type, name: str) -> type[Record]:
    """The record class of a Repeat attribute from its annotation (``tuple[X, ...]``)."""
    for klass in cls.__mro__:
        ann = getattr(klass, "__annotations__", {}).get(name)
        if ann is not None:
            break
    text = ann if isinstance(ann, str) else getattr(ann, "__name__", str(ann))
    m = re.search(r"tuple\[\s*([A-Za-z_]\w*)", text)
    sub = getattr(_keywords, m.group(1), None) or getattr(_tables, m.group(1), None) if m else None
    if not (isinstance(sub, type) and issubclass(sub, Record)):
        raise TypeError(f"{cls.__name__}.{name}: not a tuple of records ({text!r})")
    return sub


def _read_record(cls: type, lines: _Lines, long_format: bool, where: str,
                 preset: dict[str, Any] | None = None) -> Any:
    names = [f.name for f in dataclasses.fields(cls)]
    values: dict[str, Any] = dict.fromkeys(names)
    present = dict(preset or {})
    values.update(present)
    optional = {c.field for _, c in getattr(cls, "options", ())}
    for item in cls.cards:
        view = _View(values)
        if isinstance(item, Card):
            when = item.when
            own = {f.name for f in item.fields}
            if when is not None and (when.op == "any_given" or (
                    when.op == "given" and when.field in own and when.field not in optional
                    and values.get(when.field) is None)):
                # a card that exists when its own (or a later card's) fields are given
                if not lines.more():
                    continue
            elif when is not None and not when(view):
                continue
            _read_card(item, lines.take(), values, long_format, where)
        elif isinstance(item, Rows):
            if item.when is None or item.when(view):
                _read_rows(item, lines, values, long_format, where)
        elif isinstance(item, IdList):
            if item.when is None or item.when(view):
                _read_ids(item, lines, values, long_format, where)
        elif isinstance(item, Repeat):
            sub = _sub_record_class(cls, item.name)
            subs = []
            while lines.more():
                subs.append(_read_record(sub, lines, long_format, where))
            values[item.name] = tuple(subs)
    for k, v in present.items():
        if values.get(k) is v:
            values[k] = None
    try:
        return cls(**{k: v for k, v in values.items() if k in names})
    except (TypeError, ValueError) as err:
        raise ReadError(f"{where}: {err}") from None


class _View:
    """Attribute view of the values read so far (for ``When`` conditions)."""

    __slots__ = ("_v",)

    def __init__(self, values: dict[str, Any]) -> None:
        self._v = values

    def __getattr__(self, name: str) -> Any:
        return self._v.get(name)


_PRESENT = object()


def _match(line: str, classes: dict[str, type[Keyword]]) -> tuple[type[Keyword], dict] | None:
    """The keyword class of a keyword line and the option fields it switches on."""
    name = line.split()[0].upper() if line.split() else line.upper()
    for base in sorted((k for k in classes if name.startswith(k)), key=len, reverse=True):
        cls = classes[base]
        rest, preset = name[len(base):], {}
        for suffix, cond in cls.options:
            if rest.startswith(suffix):
                rest = rest[len(suffix):]
                if cond.op == "given":
                    preset[cond.field] = _PRESENT
        if not rest:
            return cls, preset
    return None


def parse_text(text: str, *, file: str = "<text>", long_format: bool = False,
               base_dir: str | os.PathLike | None = None
               ) -> tuple[list[Any], list[Path], bool]:
    """Keywords of one file's text (includes read from ``base_dir``).

    Parameters
    ----------
    text : str
        The file's text.
    file : str, default: "<text>"
        Its name, for error messages.
    long_format : bool, default: False
        Read in long format (an include inherits its main file's format; a
        ``*KEYWORD LONG=Y`` line switches it on).
    base_dir : path, optional
        Folder ``*INCLUDE`` names are relative to; default: None (includes are refused).

    Returns
    -------
    keywords : list
        Keyword instances and :class:`RawKeyword` in order, includes expanded.
    files : list of Path
        The include files read.
    long_format : bool
        Whether the text switched to long format.
    """
    return _parse_text(text, file=file, long_format=long_format, base_dir=base_dir, seen=())


def _parse_text(text: str, *, file: str, long_format: bool, base_dir, seen: tuple[Path, ...]
                ) -> tuple[list[Any], list[Path], bool]:
    classes = keyword_classes()
    blocks: list[tuple[str, list[str], int]] = []
    for lineno, raw in enumerate(text.splitlines(), 1):
        if raw.startswith("$"):
            continue
        if raw.startswith("*"):
            blocks.append((raw.rstrip(), [], lineno))
        elif blocks:
            blocks[-1][1].append(raw.rstrip("\r\n"))
    out: list[Any] = []
    files: list[Path] = []
    for kw_line, data, lineno in blocks:
        where = f"{file} line {lineno} ({kw_line.split()[0] if kw_line.split() else kw_line})"
        upper = kw_line.upper()
        if upper.startswith("*KEYWORD"):
            long_format = long_format or "LONG=Y" in upper.replace(" ", "")
            continue
        if upper.startswith("*END"):
            break
        hit = _match(kw_line, classes)
        if hit is None:
            out.append(RawKeyword(upper.split()[0], tuple(data), file))
            continue
        cls, preset = hit
        kw = _read_record(cls, _Lines(data), long_format, where, preset)
        out.append(kw)
        if cls is _tables.Include:
            if base_dir is None:
                raise ReadError(f"{where}: *INCLUDE {kw.filename!r} without a folder to "
                                "read it from.")
            path = Path(base_dir) / kw.filename.strip()
            if path.resolve() in {p.resolve() for p in seen}:
                raise ReadError(f"{where}: *INCLUDE {kw.filename!r} includes itself.")
            try:
                inc_text = path.read_text(encoding="ascii", errors="strict")
            except (OSError, UnicodeDecodeError) as err:
                raise ReadError(f"{where}: cannot read the include file {str(path)!r}: "
                                f"{err}") from None
            sub, sub_files, _ = _parse_text(inc_text, file=path.name, long_format=long_format,
                                            base_dir=path.parent, seen=(*seen, path))
            files.append(path)
            files.extend(sub_files)
            out.extend(sub)
    return out, files, long_format


def parse_deck(path: str | os.PathLike) -> ParsedDeck:
    """Read a deck (its main file and every include) through the card schema.

    Parameters
    ----------
    path : path
        The main file (``main.k``) or the deck directory holding it.

    Returns
    -------
    ParsedDeck

    Raises
    ------
    ReadError
        Missing or non-ASCII file, a field that is not a number, a missing include.
    """
    from .deck import MAIN_FILE

    p = Path(path)
    if p.is_dir():
        p = p / MAIN_FILE
    try:
        text = p.read_text(encoding="ascii", errors="strict")
    except (OSError, UnicodeDecodeError) as err:
        raise ReadError(f"Cannot read the deck {str(p)!r}: {err}") from None
    units = None
    for line in text.splitlines()[:40]:
        m = _UNIT_LINE.match(line)
        if m:
            units = m.group(1)
            break
    kws, files, long_format = _parse_text(text, file=p.name, long_format=False,
                                          base_dir=p.parent, seen=(p,))
    return ParsedDeck(keywords=tuple(kws), files=(p, *files), unit_system=units,
                      long_format=long_format)
