"""Record and Keyword: dataclasses whose class-level schema drives the generic formatter.

A :class:`Keyword` is a frozen keyword-only dataclass plus two class attributes: ``keyword``
(``"*SECTION_SHELL"``) and ``cards`` (a tuple of :class:`~.fields.Card`, :class:`~.fields.Rows`,
:class:`~.fields.IdList`, :class:`~.fields.Repeat`). :meth:`Keyword.render` is the only
writer; no keyword has its own. A :class:`Record` is a group of cards without a keyword line,
repeated inside a keyword (a volume-fraction container, a DATABASE_FSI surface).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from .._exceptions import WriteError
from ._rows import ColumnOverflow, ColumnSpec, format_matrix, format_rows
from .fields import (
    Card,
    Field,
    FieldOverflow,
    IdList,
    Repeat,
    Rows,
    When,
    field_width,
    format_card,
    header_line,
)

__all__ = ["Chunk", "Keyword", "Record", "walk_fields"]

#: A piece of rendered deck text: bytes, or a uint8 array from the vectorised kernel.
Chunk = bytes | NDArray[np.uint8]
CardItem = Card | Rows | IdList | Repeat


@dataclass(frozen=True, kw_only=True, slots=True)
class Record:
    """A group of cards rendered from the dataclass's own fields (see module docstring)."""

    cards: ClassVar[tuple[CardItem, ...]] = ()

    def render_cards(self, *, keyword: str, long_format: bool = False,
                     comments: bool = True) -> list[Chunk]:
        """The record's active cards as text chunks (no keyword line)."""
        out: list[Chunk] = []
        for item in self.cards:
            if not item.active(self):
                continue
            if isinstance(item, Card):
                if comments and not _text_only(item):
                    out.append((header_line(item.fields, long_format=long_format)
                                + "\n").encode())
                out.append((format_card(item.fields, self, keyword=keyword,
                                        long_format=long_format) + "\n").encode())
            elif isinstance(item, Rows):
                out.extend(_render_rows(item, self, keyword, long_format, comments))
            elif isinstance(item, IdList):
                out.extend(_render_ids(item, self, keyword, long_format))
            else:
                for sub in getattr(self, item.name):
                    out.extend(sub.render_cards(keyword=keyword, long_format=long_format,
                                                comments=comments))
        return out


@dataclass(frozen=True, kw_only=True, slots=True)
class Keyword(Record):
    """One LS-DYNA keyword. ``options`` are title suffixes added when their condition holds
    (``("_TITLE", When("coupid", "given"))``)."""

    keyword: ClassVar[str] = ""
    options: ClassVar[tuple[tuple[str, When], ...]] = ()

    @property
    def keyword_line(self) -> str:
        """The keyword line, options included (``*CONSTRAINED_LAGRANGE_IN_SOLID_ID``)."""
        return self.keyword + "".join(s for s, cond in self.options if cond(self))

    def render(self, *, long_format: bool = False, comments: bool = True) -> list[Chunk]:
        """Keyword line and cards as text chunks."""
        line = self.keyword_line
        return [(line + "\n").encode(),
                *self.render_cards(keyword=line, long_format=long_format, comments=comments)]

    def to_text(self, *, long_format: bool = False, comments: bool = True) -> str:
        """The rendered keyword as one string (small keywords, tests)."""
        return b"".join(bytes(c) for c in self.render(long_format=long_format,
                                                      comments=comments)).decode()


def _text_only(card: Card) -> bool:
    """A card of one text field (a title, a heading, a file name) needs no ``$#`` line."""
    return len(card.fields) == 1 and card.fields[0].kind is str


def _row_count(item: Rows, record: Any) -> int:
    for f in item.fields:
        v = getattr(record, f.name)
        if v is not None and np.ndim(v) > 0:
            return int(np.shape(v)[0])
    return 0


def _gather(item: Rows, record: Any, n: int, long_format: bool
            ) -> tuple[list[ColumnSpec], NDArray[np.int64], NDArray[np.float64], list[int]]:
    """Specs and the value matrices of a table, each value copied once into place."""
    specs: list[ColumnSpec] = []
    srcs: list[int] = []
    values: list[tuple[Field, Any]] = []
    ni = nf = 0
    for f in item.fields:
        width = field_width(f, long_format)
        kind = "int" if f.kind is int else f.style
        v = getattr(record, f.name)
        values.append((f, v))
        for label in f.column_labels():
            specs.append(ColumnSpec(label, kind, width))
            if v is None:
                srcs.append(-1)
            elif f.kind is int:
                srcs.append(ni)
                ni += 1
            else:
                srcs.append(nf)
                nf += 1
    while srcs and srcs[-1] < 0:                         # trailing blanks are not written
        srcs.pop()
        specs.pop()
    ints = np.empty((n, max(ni, 1)), np.int64)
    floats = np.empty((n, max(nf, 1)), np.float64)
    i = j = 0
    for f, v in values:
        if v is None:
            continue
        a = np.asarray(v)
        if f.kind is int and a.dtype.kind not in "iu":
            raise WriteError(f"field {f.name!r} needs integers, got dtype {a.dtype}")
        target, k = (ints, i) if f.kind is int else (floats, j)
        if a.ndim == 0:
            target[:, k:k + f.count] = a
        elif f.count == 1:
            target[:, k] = a
        else:
            target[:, k:k + f.count] = a
        if f.kind is int:
            i += f.count
        else:
            j += f.count
    return specs, ints, floats, srcs


def _render_rows(item: Rows, record: Any, keyword: str, long_format: bool,
                 comments: bool) -> list[Chunk]:
    n = _row_count(item, record)
    if n == 0:
        return []
    brk = item.line_break if item.line_break is not None else (
        item.long_break if long_format else None)
    if brk is not None:
        groups = [Rows(item.fields[:brk]), Rows(item.fields[brk:])]
    else:
        groups = [item]
    bodies, heads = [], []
    for group in groups:
        specs, ints, floats, srcs = _gather(group, record, n, long_format)
        try:
            bodies.append(format_matrix(tuple(specs), ints, floats, srcs))
        except ColumnOverflow as err:
            raise FieldOverflow(keyword, err.column, err.value, err.width,
                                reason=err.reason) from None
        heads.append((header_line(group.fields, long_format=long_format, columns=len(specs))
                      + "\n").encode())
    if len(bodies) == 1:
        body = bodies[0]
    else:                                            # interleave: line a_i, then line b_i
        body = np.concatenate([b.reshape(n, -1) for b in bodies], axis=1).ravel()
    return [*heads, body] if comments and item.header else [body]


def _render_ids(item: IdList, record: Any, keyword: str, long_format: bool) -> list[Chunk]:
    ids = np.asarray(getattr(record, item.name), dtype=np.int64).ravel()
    if ids.size == 0:
        return []
    width = field_width(item.width, long_format)
    per = item.per_line
    full = ids.size // per * per
    out: list[Chunk] = []
    try:
        if full:
            block = ids[:full].reshape(-1, per)
            specs = tuple(ColumnSpec(f"{item.name}[{k}]", "int", width) for k in range(per))
            out.append(format_rows(specs, [np.ascontiguousarray(block[:, k])
                                           for k in range(per)]))
        if ids.size > full:
            rest = ids[full:]
            specs = tuple(ColumnSpec(f"{item.name}[{k}]", "int", width)
                          for k in range(rest.size))
            out.append(format_rows(specs, [rest[k:k + 1] for k in range(rest.size)]))
    except ColumnOverflow as err:
        raise FieldOverflow(keyword, item.name, err.value, err.width,
                            reason=err.reason) from None
    return out


def walk_fields(record: Record) -> Iterator[tuple[Record, Field | IdList, Any]]:
    """Every (record, field, value) of the active cards, nested records included; Rows and
    IdList values are arrays. Used by the referential-integrity checker."""
    for item in record.cards:
        if not item.active(record):
            continue
        if isinstance(item, (Card, Rows)):
            for f in item.fields:
                if not f.name.startswith("_"):
                    yield record, f, getattr(record, f.name)
        elif isinstance(item, IdList):
            yield record, item, getattr(record, item.name)
        else:
            for sub in getattr(record, item.name):
                yield from walk_fields(sub)


def schema_names(cls: type[Record]) -> set[str]:
    """Attribute names the schema of ``cls`` uses (cards, rows, lists, repeats, conditions)."""
    names: set[str] = set()
    for item in cls.cards:
        if isinstance(item, (Card, Rows)):
            names.update(f.name for f in item.fields)
        else:
            names.add(item.name)
        if item.when is not None:
            names.update(item.when.names)
    for item in cls.cards:
        refs = [f.ref for f in getattr(item, "fields", ())] + [getattr(item, "ref", None)]
        names.update(r.field for r in refs if r is not None and not isinstance(r, str))
    if issubclass(cls, Keyword):
        for _, cond in cls.options:
            names.update(cond.names)
    return {n for n in names if not n.startswith("_")}


def data_field_names(cls: type[Record]) -> set[str]:
    """The dataclass fields of ``cls``."""
    return {f.name for f in dataclasses.fields(cls)}
