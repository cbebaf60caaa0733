"""Parsers for LS-DYNA ASCII time-history files, one declarative description per format.

Every format is an :class:`AsciiFormat` in :data:`ASCII_FORMATS`: its file name, the layout
parser it uses and a table from the labels printed in the file to channel names (binout's
names) and physical dimensions. Thirteen layout parsers (three of them for fixed multi-line
blocks) cover the nineteen formats:

========== ================================================================== ==============
layout     how records look                                                   formats
========== ================================================================== ==============
dotted     ``label......... value`` lines, entity-number lines open a scope   glstat, sbtout,
                                                                              jntforc, deforc
keyed      ``name= value`` pairs, an id pattern opens a scope, a heading      matsum, nodfor,
           a section                                                          bndout
table      a ``( at time t )`` banner, a column header, one row per entity    nodout
resultants beam banners with a ``resultants axial ...`` row per beam          elout
records    one line per entity with the time on the line                      rcforc
blocks     fixed multi-line records per entity (secforc, spcforc, rbdout)     secforc,
                                                                              spcforc, rbdout
columns    column-title lines define the values of the rows                   dbfsi
titled     rows under a title line, mapped by title phrase; ``label = value`` abstat, slefsi
           lines of a sub-entity
sleout     time banner, ``# slave master cycle= n`` titles, summary block     sleout
swforc     title row, one row per constraint ending ``<type> ID n`` + fields  swforc
ncforc     ``forces (t= ) for interface n side`` banner, two rows per node    ncforc
========== ================================================================== ==============

All parsers share the tolerance rules of ../shared/reference/lsdyna_results_formats.md
section 0: numbers may touch (matched by regular expression, never split on blanks),
three-digit exponents without ``E``, asterisk overflow (NaN, with a warning), ``NaN``, CRLF
or CR line ends, legend blocks with or without the closing brace, old and new labels
(``master``/``slave`` and ``SURFA``/``SURFB``). A malformed line raises
:class:`~parafsi.ReadError` naming the file and the line; a malformed *last* line is a
truncated file (a killed run): the incomplete last record is dropped with a warning that
names the file and the line.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._exceptions import ReadError
from ._channels import dimension_of
from ._history import Channel, TimeHistory
from ._numbers import NUMBER_PATTERN, parse_numbers, to_float

__all__ = ["ASCII_FORMATS", "AsciiFormat", "EmptyDatabase", "read_ascii", "register_ascii_format"]

_NUM = NUMBER_PATTERN
_FIRST_NUM = re.compile(_NUM)


@dataclass(frozen=True, kw_only=True, slots=True)
class AsciiFormat:
    """Declarative description of one ASCII database.

    Parameters
    ----------
    name : str
        Database and file name (``glstat``).
    description : str
        What the file gives for a parachute run.
    layout : str
        Name of the layout parser (a key of ``_LAYOUTS``).
    fields : mapping of str to (str, str)
        Printed label (lower case, blanks collapsed) -> (channel name, dimension). For
        scoped layouts the key is ``"<scope>:<label>"``.
    scopes : mapping of str to str
        Entity label or pattern -> scope name (layout specific).
    time_label : str
        Label (or key) that opens a new output time.
    """

    name: str
    description: str
    layout: str
    fields: Mapping[str, tuple[str, str]] = field(default_factory=dict)
    scopes: Mapping[str, str] = field(default_factory=dict)
    time_label: str = "time"


#: Registered ASCII formats by file name.
ASCII_FORMATS: dict[str, AsciiFormat] = {}


def register_ascii_format(fmt: AsciiFormat) -> None:
    """Add (or replace) an ASCII format in :data:`ASCII_FORMATS`.

    Parameters
    ----------
    fmt : AsciiFormat
        The format; it is stored under ``fmt.name`` (the file name :func:`read_ascii`
        recognises), replacing any format of that name.

    Raises
    ------
    ValueError
        If ``fmt.layout`` names no known layout parser.
    """
    if fmt.layout not in _LAYOUTS:
        raise ValueError(f"register_ascii_format: unknown layout {fmt.layout!r}; "
                         f"choose one of: {', '.join(sorted(_LAYOUTS))}.")
    ASCII_FORMATS[fmt.name] = fmt


def read_ascii(path: str | os.PathLike, *, file_type: str | None = None,
               notes: list[str] | None = None, warn: bool = True) -> TimeHistory:
    """Read one ASCII time-history file into a :class:`TimeHistory` (model units).

    Parameters
    ----------
    path : path-like
        The file.
    file_type : str, optional
        Format name; by default the file name (``glstat``, ``secforc``, ...).
    notes : list of str, optional
        Collects the recoverable oddities (asterisks, truncated last record).
    warn : bool, default: True
        Also issue each oddity as a warning.

    Returns
    -------
    TimeHistory
        Times and channels in the deck's units (call ``to_si``).

    Raises
    ------
    ReadError
        Unknown format, empty file, no records, or a malformed line (file and line named).
    """
    p = Path(path)
    name = (file_type or p.name).lower()
    if name not in ASCII_FORMATS:
        raise ReadError(f"Unknown ASCII result format {name!r} for {str(p)!r}. Choose one of: "
                        f"{', '.join(sorted(ASCII_FORMATS))}.")
    fmt = ASCII_FORMATS[name]
    src = _Source(p, fmt)
    history = _LAYOUTS[fmt.layout](src)
    for note in src.notes:
        if warn:
            warnings.warn(note, stacklevel=2)
        if notes is not None:
            notes.append(note)
    return history


# ---------------------------------------------------------------------------------------
# shared machinery


class EmptyDatabase(ReadError):
    """A database file that holds only its header lines (requested, nothing written)."""


class _Truncated(Exception):
    """Raised by a layout parser when the last line of the file is incomplete."""


class _Source:
    """Lines of one file with header, legend and error helpers."""

    def __init__(self, path: Path, fmt: AsciiFormat) -> None:
        self.path = path
        self.fmt = fmt
        self.notes: list[str] = []
        try:
            raw = path.read_bytes()
        except OSError as err:
            raise ReadError(f"Cannot read {str(path)!r}: {err.strerror or err}.") from err
        text = raw.decode("latin-1")
        self.lines = [ln.rstrip() for ln in text.splitlines()]
        self.last = max((i for i, ln in enumerate(self.lines) if ln.strip()), default=-1)
        if self.last < 0:
            raise ReadError(f"{path}: empty file ({len(raw)} bytes); no {fmt.name} records.")
        self.title = self.lines[0].strip() if self.lines else ""
        self.version = ""
        self.start = 0
        if len(self.lines) > 1 and "ls-dyna" in self.lines[1].lower():
            self.version = " ".join(self.lines[1].split())
            self.start = 2
        self.legend: dict[int, str] = {}
        self._read_legend()
        self.overflow = 0

    def _read_legend(self) -> None:
        for i in range(self.start, min(len(self.lines), self.start + 20)):
            if self.lines[i].strip().upper().startswith("{BEGIN LEGEND"):
                j = i + 1
                while j < len(self.lines) and not self.lines[j].strip().upper().startswith(
                        "{END LEGEND"):
                    m = re.match(r"^\s*(\d+)\s*(.*)$", self.lines[j])
                    if m:
                        self.legend[int(m.group(1))] = m.group(2).strip()
                    j += 1
                if j >= len(self.lines):
                    raise ReadError(f"{self.path} line {i + 1}: legend block opened but never "
                                    "closed ({END LEGEND} missing).")
                self.start = j + 1
                return

    def error(self, index: int, message: str) -> ReadError | _Truncated:
        """A ReadError for line ``index`` (0-based), or _Truncated for the last line."""
        if index >= self.last:
            return _Truncated(index)
        shown = self.lines[index].strip()
        if len(shown) > 90:
            shown = shown[:87] + "..."
        return ReadError(f"{self.path} line {index + 1}: {message} (line: {shown!r}).")

    def numbers(self, index: int, text: str) -> list[float]:
        values, n_ovf = parse_numbers(text)
        self.overflow += n_ovf
        return values


class _Records:
    """Accumulates (time, {channel: {id: value}}) records and builds channel arrays."""

    def __init__(self, src: _Source) -> None:
        self.src = src
        self.times: list[float] = []
        self.data: list[dict[str, dict[int | None, float]]] = []
        self.dims: dict[str, str] = {}
        self.first_line: list[int] = []

    def new(self, time: float, index: int) -> None:
        if self.times and time < self.times[-1]:
            # a restart re-writes from an earlier time: keep the newest records
            keep = [k for k, t in enumerate(self.times) if t < time]
            self.src.notes.append(f"{self.src.path} line {index + 1}: time goes back from "
                                  f"{self.times[-1]:g} to {time:g} (restart); the "
                                  f"{len(self.times) - len(keep)} overwritten records are "
                                  "replaced by the restart's.")
            self.times = [self.times[k] for k in keep]
            self.data = [self.data[k] for k in keep]
            self.first_line = [self.first_line[k] for k in keep]
        self.times.append(time)
        self.data.append({})
        self.first_line.append(index)

    def put(self, channel: str, dimension: str, entity: int | None, value: float,
            index: int) -> None:
        if not self.data:
            raise self.src.error(index, f"value of {channel!r} before the first output time")
        self.dims.setdefault(channel, dimension)
        self.data[-1].setdefault(channel, {})[entity] = value

    def drop_last(self, reason: str) -> None:
        if self.times:
            t = self.times.pop()
            self.data.pop()
            line = self.first_line.pop()
            self.src.notes.append(f"{self.src.path} line {line + 1}: last {self.src.fmt.name} "
                                  f"record (time {t:g}) is incomplete ({reason}); "
                                  f"{len(self.times)} complete records kept.")

    def check_last_complete(self) -> None:
        """Drop the last record when it lacks entries the previous record has."""
        if len(self.data) < 2:
            return
        prev, last = self.data[-2], self.data[-1]
        missing = [(c, e) for c, vals in prev.items() for e in vals
                   if e not in last.get(c, {})]
        if missing:
            c, e = missing[0]
            what = c if e is None else f"{c} of {e}"
            self.drop_last(f"{len(missing)} values missing, e.g. {what}")

    def build(self) -> TimeHistory:
        src = self.src
        if not self.times:
            raise EmptyDatabase(f"{src.path}: {src.fmt.name} holds only its header lines "
                                f"({src.last + 1} lines, no record): nothing to read.")
        if src.overflow:
            src.notes.append(f"{src.path}: {src.overflow} overflowed fields (asterisks) "
                             "read as NaN.")
        channels = {}
        n = len(self.times)
        for name, dim in self.dims.items():
            if dim == "unknown":
                dim = dimension_of(name)
            ids: list[int | None] = []
            seen: set[int | None] = set()
            for rec in self.data:
                for e in rec.get(name, {}):
                    if e not in seen:
                        seen.add(e)
                        ids.append(e)
            if ids == [None]:
                vals = np.array([rec.get(name, {}).get(None, np.nan) for rec in self.data])
                channels[name] = Channel(values=vals, ids=None, dimension=dim)
                continue
            ids_int = [e for e in ids if e is not None]
            arr = np.full((n, len(ids_int)), np.nan)
            col = {e: k for k, e in enumerate(ids_int)}
            for r, rec in enumerate(self.data):
                for e, v in rec.get(name, {}).items():
                    if e is not None:
                        arr[r, col[e]] = v
            channels[name] = Channel(values=arr, ids=np.array(ids_int, dtype=np.int64),
                                     dimension=dim)
        return TimeHistory(file_type=src.fmt.name, path=src.path, backend="ascii",
                           time=np.array(self.times, dtype=float), channels=channels,
                           legend=dict(src.legend), title=src.title, version=src.version)


def _norm(label: str) -> str:
    return " ".join(label.lower().replace("(local)", " ").split()).strip(" .")


def _slug(label: str) -> str:
    s = re.sub(r"[^a-z0-9]+", "_", label.lower()).strip("_")
    return s or "value"


def _lookup(fmt: AsciiFormat, scope: str | None, label: str) -> tuple[str, str]:
    key = f"{scope}:{label}" if scope else label
    if key in fmt.fields:
        return fmt.fields[key]
    return (f"{scope}_{_slug(label)}" if scope else _slug(label)), "unknown"


def _run(src: _Source, recs: _Records, body: Callable[[int, str], None]) -> TimeHistory:
    try:
        for i in range(src.start, len(src.lines)):
            line = src.lines[i]
            if line.strip():
                body(i, line)
    except _Truncated as tr:
        recs.drop_last(f"line {tr.args[0] + 1} is cut short")
    else:
        recs.check_last_complete()
    return recs.build()


# ---------------------------------------------------------------------------------------
# layouts

_DOTTED = re.compile(r"^\s*(?P<label>[A-Za-z(][^.]*?(?:\.[^.\s][^.]*?)*?)\s*\.{2,}\s*"
                     r"(?P<rest>.*)$")
#: A label closed by a single dot before its value (glstat's ``energy ratio w/o eroded
#: energy.``): accepted only when the label is one the format knows.
_ONE_DOT = re.compile(rf"^\s*(?P<label>[A-Za-z(][^.]*?)\s*\.\s+(?P<rest>{_NUM}.*)$")


def _parse_dotted(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)
    scope: list[str | None] = [None]
    ent: list[int | None] = [None]

    def body(i: int, line: str) -> None:
        m = _DOTTED.match(line)
        if not m:
            m = _ONE_DOT.match(line)
            if not m or not (_norm(m.group("label")) in fmt.fields or any(
                    k.endswith(":" + _norm(m.group("label"))) for k in fmt.fields)):
                return  # banners, "dt of cycle ..." lines, blank-padded titles
        label = _norm(m.group("label"))
        rest = m.group("rest")
        values = src.numbers(i, rest)
        if label == fmt.time_label:
            if not values:
                raise src.error(i, f"no value after the {label!r} label")
            recs.new(values[0], i)
            scope[0], ent[0] = None, None
            return
        if label in fmt.scopes:
            if not values:
                raise src.error(i, f"no entity number after {label!r}")
            scope[0], ent[0] = fmt.scopes[label], int(values[0])
            return
        if not values:
            raise src.error(i, f"no number after the label {label!r}")
        name, dim = _lookup(fmt, scope[0], label)
        entity = ent[0]
        wall = re.search(r"wall#\s*(\d+)", rest)
        if wall:
            entity = int(wall.group(1))
        recs.put(name, dim, entity, values[0], i)

    return _run(src, recs, body)


_PAIR = re.compile(rf"(?P<key>[A-Za-z+][\w.#+\-]*?)\s*=\s*(?P<val>{_NUM})")


def _parse_keyed(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)
    current: dict[str, int | None] = {}
    last_scope: list[str | None] = [None]
    patterns = [(re.compile(p, re.I), s) for p, s in fmt.scopes.items()
                if not p.startswith("section:")]
    sections = [(p[8:], s) for p, s in fmt.scopes.items() if p.startswith("section:")]
    section: list[str] = [""]

    def body(i: int, line: str) -> None:
        low = line.lower()
        if low.strip().startswith("maximum mass increase"):
            return
        if sections:
            text = " ".join(low.split())
            for phrase, name in sections:
                if phrase in text:
                    section[0] = f"{name}_"
                    current.clear()
                    return
        line_scope = None
        for pat, scope in patterns:
            m = pat.search(line)
            if m:
                current[scope] = int(m.group(1))
                last_scope[0] = line_scope = scope
        for m in _PAIR.finditer(line):
            key = m.group("key").lower()
            value = to_float(m.group("val"))
            if m.group("val").startswith("**"):
                src.overflow += 1
            if key == fmt.time_label:
                # bndout repeats the banner with the same time before each section: one
                # record per output time
                if not recs.times or value != recs.times[-1]:
                    recs.new(value, i)
                section[0] = ""
                continue
            # "<scope>:<key>" when the same key means another entity's value (bndout's
            # xforce of a node and of a rigid body)
            spec = (fmt.fields.get(f"{line_scope}:{key}") if line_scope else None) or \
                fmt.fields.get(key)
            if spec is None:
                if key.endswith("#"):
                    continue  # id keys such as "mat.#" are scopes, handled above
                name, dim, scope = _slug(key), "unknown", last_scope[0]
            else:
                name, dim, scope = spec[0], spec[1], spec[2] if len(spec) > 2 else None
            entity = current.get(scope) if scope else None
            if scope and entity is None:
                raise src.error(i, f"{key!r} before any {scope} id")
            recs.put(section[0] + name, dim, entity, value, i)

    return _run(src, recs, body)


_AT_TIME = re.compile(rf"\(\s*at\s+time\s*(?P<t>{_NUM})\s*\)", re.I)
_ROW = re.compile(r"^\s*(?P<id>\d+)(?P<rest>(?:\s|-).*)$")


def _parse_table(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)
    columns: list[list[tuple[str, str]] | None] = [None]
    last_time: list[float | None] = [None]

    def body(i: int, line: str) -> None:
        m = _AT_TIME.search(line)
        if m:
            t = to_float(m.group("t"))
            if last_time[0] is None or t != last_time[0]:
                recs.new(t, i)
                last_time[0] = t
            columns[0] = None
            return
        low = " ".join(line.lower().split())
        for header, cols in fmt.scopes.items():  # header text -> column set name
            if low.startswith(header):
                columns[0] = [fmt.fields[f"{cols}:{k}"] for k in range(len(
                    [f for f in fmt.fields if f.startswith(cols + ":")]))]
                return
        r = _ROW.match(line)
        if not r:
            return
        if columns[0] is None:
            raise src.error(i, "data row before a column header")
        values = src.numbers(i, r.group("rest"))
        if len(values) != len(columns[0]):
            raise src.error(i, f"expected {len(columns[0])} values after the id, found "
                               f"{len(values)}")
        entity = int(r.group("id"))
        for (name, dim), v in zip(columns[0], values, strict=True):
            recs.put(name, dim, entity, v, i)

    return _run(src, recs, body)


def _parse_resultants(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)
    state: dict[str, object] = {"beam": None, "expect": False, "in_beams": False}
    cols: list[list[tuple[str, str]]] = [[]]
    last_time: list[float | None] = [None]

    def titles(line: str) -> list[tuple[str, str]]:
        # column titles after "resultants": single words except the two-word "pl eps"
        # (R13 adds the beam's plastic strain as a seventh column)
        text = " ".join(line.lower().split()[1:]).replace("pl eps", "pl_eps")
        out = []
        for t in text.split():
            spec = fmt.fields.get(f"beam:{t}")
            out.append(spec if spec is not None else (_slug(t), "unknown"))
        return out

    def body(i: int, line: str) -> None:
        low = " ".join(line.lower().split())
        m = _AT_TIME.search(line)
        if m:
            state["in_beams"] = low.startswith("r e s u l t a n t s")
            t = to_float(m.group("t"))
            if last_time[0] is None or t != last_time[0]:
                recs.new(t, i)
                last_time[0] = t
            return
        if not state["in_beams"]:
            return
        b = re.search(r"beam/truss\s*#\s*=\s*(\d+)", line, re.I)
        if b:
            state["beam"] = int(b.group(1))
            return
        if low.startswith("resultants"):
            state["expect"] = True
            cols[0] = titles(line)
            return
        if state["expect"]:
            values = src.numbers(i, line)
            if len(values) != len(cols[0]) or not cols[0]:
                raise src.error(i, f"expected {len(cols[0])} beam resultants "
                                   f"({' '.join(n for n, _ in cols[0])}), found {len(values)}")
            for (name, dim), v in zip(cols[0], values, strict=True):
                recs.put(name, dim, state["beam"], v, i)
            state["expect"] = False

    return _run(src, recs, body)


_RC = re.compile(r"^\s*(?P<side>master|slave|surfa|surfb)\s+(?P<id>\d+)\s+time\s*(?P<rest>.*)$",
                 re.I)
_RC_PAIR = re.compile(rf"(?P<key>[a-z]+)\s*(?P<val>{_NUM})", re.I)


def _parse_records(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)
    single: set[int] = set()
    last_time: list[float | None] = [None]

    def body(i: int, line: str) -> None:
        s = re.match(r"^\s*interface number,\s*(\d+)\s*,\s*is single surface", line, re.I)
        if s:
            single.add(int(s.group(1)))
            return
        m = _RC.match(line)
        if not m:
            return
        rest = m.group("rest")
        t = _FIRST_NUM.match(rest.strip())
        if not t:
            raise src.error(i, "no time after 'time'")
        time = to_float(t.group(0))
        if last_time[0] is None or time != last_time[0]:
            recs.new(time, i)
            last_time[0] = time
        side = "surfa" if m.group("side").lower() in {"slave", "surfa"} else "surfb"
        pairs = list(_RC_PAIR.finditer(rest[t.end() + (len(rest) - len(rest.lstrip())):]))
        if not pairs:
            raise src.error(i, "no force values after the time")
        for p in pairs:
            key = p.group("key").lower()
            name, dim = fmt.fields.get(key, (_slug(key), "unknown"))
            if p.group("val").startswith("**"):
                src.overflow += 1
            recs.put(f"{side}_{name}", dim, int(m.group("id")), to_float(p.group("val")), i)
        for key in ("x", "y", "z"):
            if not any(p.group("key").lower() == key for p in pairs):
                raise src.error(i, f"force component {key!r} missing")

    hist = _run(src, recs, body)
    return dataclasses.replace(hist, meta={"single_surface_ids": sorted(single)})


def _parse_secforc(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)
    state: dict[str, object] = {"line": 0, "id": None}
    frames: dict[int, str] = {}
    last_time: list[float | None] = [None]

    def body(i: int, line: str) -> None:
        low = line.strip().lower()
        if low.startswith("line#"):
            return
        values = src.numbers(i, line)
        if state["line"] == 0:
            head = re.match(r"^\s*(\d+)\s", line)
            if not head:
                return
            if len(values) != 6:
                raise src.error(i, f"expected section id, time and 4 force values, found "
                                   f"{len(values)} numbers")
            sid, time = int(values[0]), values[1]
            if last_time[0] is None or time != last_time[0]:
                recs.new(time, i)
                last_time[0] = time
            for k, v in enumerate(values[2:]):
                recs.put(*fmt.fields[f"force:{k}"], sid, v, i)
            state["id"], state["line"] = sid, 1
        elif state["line"] == 1:
            fm = re.match(r"^\s*((?:rb|ac)\s+ID\s*=\s*\d+|global system|[A-Za-z][^0-9+\-.]*)",
                          line, re.I)
            label = fm.group(1).strip() if fm else ""
            vals = src.numbers(i, line[fm.end():] if fm else line)
            if len(vals) != 4:
                raise src.error(i, f"expected 4 moment values, found {len(vals)}")
            frames[int(state["id"])] = label  # type: ignore[arg-type]
            for k, v in enumerate(vals):
                recs.put(*fmt.fields[f"moment:{k}"], state["id"], v, i)
            state["line"] = 2
        else:
            if len(values) != 4:
                raise src.error(i, f"expected centroid x, y, z and area, found {len(values)}")
            for k, v in enumerate(values):
                recs.put(*fmt.fields[f"centroid:{k}"], state["id"], v, i)
            state["line"] = 0

    hist = _run(src, recs, body)
    return dataclasses.replace(hist, meta={"frames": dict(frames)})


_SPC_TIME = re.compile(rf"output at time\s*=\s*(?P<t>{_NUM})", re.I)
_SPC_NODE = re.compile(r"node\s*=\s*(?P<id>\d+)\s+local\s+x,\s*y,\s*z\s+(?P<kind>forces|moments)"
                       r"\s*=\s*(?P<rest>.*)$", re.I)
_SPC_SETID = re.compile(r"\bsetid\s*=\s*\d+", re.I)
_SPC_RES = re.compile(r"(?P<kind>force|moment)\s+resultants\s*=\s*(?P<rest>.*)$", re.I)


def _parse_spcforc(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)

    def body(i: int, line: str) -> None:
        m = _SPC_TIME.search(line)
        if m:
            recs.new(to_float(m.group("t")), i)
            return
        m = _SPC_NODE.search(line)
        if m:
            # R14 and later end the line with the constraint set: "... setid= N"
            vals = src.numbers(i, _SPC_SETID.sub("", m.group("rest")))
            if len(vals) != 3:
                raise src.error(i, f"expected 3 {m.group('kind')}, found {len(vals)}")
            kind = "force" if m.group("kind").lower() == "forces" else "moment"
            for axis, v in zip("xyz", vals, strict=True):
                recs.put(*fmt.fields[f"{kind}:{axis}"], int(m.group("id")), v, i)
            return
        m = _SPC_RES.search(line)
        if m:
            vals = src.numbers(i, m.group("rest"))
            if len(vals) != 3:
                raise src.error(i, f"expected 3 resultant components, found {len(vals)}")
            for axis, v in zip("xyz", vals, strict=True):
                recs.put(*fmt.fields[f"{m.group('kind').lower()}_resultant:{axis}"], None, v,
                         i)

    return _run(src, recs, body)


_RB_TIME = re.compile(rf"r\s*i\s*g\s*i\s*d\s+b\s*o\s*d\s*y\s+m\s*o\s*t\s*i\s*o\s*n.*?time\s*=\s*"
                      rf"(?P<t>{_NUM})", re.I)
_RB_BODY = re.compile(r"^\s*(?P<nodal>nodal\s+)?rigid\s+body\s+(?P<id>\d+)\s*$", re.I)
_RB_ROW = re.compile(r"^\s*(?P<key>coordinates|displacements|velocities|accelerations|row\s+[123])"
                     r"\s*:?\s*(?P<rest>.*)$", re.I)


def _parse_rbdout(src: _Source) -> TimeHistory:
    fmt = src.fmt
    recs = _Records(src)
    state: dict[str, object] = {"id": None, "frame": "global"}
    nodal: set[int] = set()

    def body(i: int, line: str) -> None:
        m = _RB_TIME.search(line)
        if m:
            recs.new(to_float(m.group("t")), i)
            return
        m = _RB_BODY.match(line)
        if m:
            state["id"], state["frame"] = int(m.group("id")), "global"
            if m.group("nodal"):
                nodal.add(int(m.group("id")))
            return
        if "output in principal or user defined local" in line.lower():
            state["frame"] = "local"
            return
        m = _RB_ROW.match(line)
        if not m or state["id"] is None:
            return
        key = " ".join(m.group("key").lower().split())
        vals = src.numbers(i, m.group("rest"))
        spec = fmt.fields.get(f"{state['frame']}:{key}") or fmt.fields.get(f"dircos:{key}")
        if spec is None:
            return
        names = spec[0].split(",")
        if len(vals) != len(names):
            raise src.error(i, f"expected {len(names)} values for {key!r}, found {len(vals)}")
        dims = spec[1].split(",")
        for k, (name, v) in enumerate(zip(names, vals, strict=True)):
            recs.put(name, dims[k if len(dims) > 1 else 0], state["id"], v, i)

    hist = _run(src, recs, body)
    return dataclasses.replace(hist, meta={"nodal_rigid_bodies": sorted(nodal)})


def _parse_columns(src: _Source) -> TimeHistory:
    """dbfsi: column-title lines name the values of the data rows (mapped by title)."""
    fmt = src.fmt
    recs = _Records(src)
    rows: list[list[str]] = []   # title tokens per row of one entity record
    state: dict[str, object] = {"row": 0, "id": None, "collect": True}
    extra = [0]
    last_time: list[float | None] = [None]
    spec_cache: dict[tuple[str, ...], dict[str, tuple[str, str]]] = {}

    def body(i: int, line: str) -> None:
        low = line.strip().lower()
        tm = re.match(rf"^time\s*=\s*(?P<t>{_NUM})", low)
        if tm:
            t = to_float(tm.group("t"))
            if last_time[0] is None or t != last_time[0]:
                recs.new(t, i)
                last_time[0] = t
            state["row"], state["collect"] = 0, False
            return
        tokens = low.split()
        if tokens and not _FIRST_NUM.fullmatch(tokens[0]) and any(
                t in fmt.fields for t in tokens):
            if not state["collect"]:
                rows.clear()
                state["collect"] = True
            rows.append(tokens)
            return
        if low.startswith(("fluid-structure", "number of")):
            return
        if not rows:
            if _FIRST_NUM.match(low):
                raise ReadError(f"{src.path} line {i + 1}: data row before any column-title "
                                f"line (the {fmt.name} title lines, e.g. 'id p fx fy fz mout', "
                                "are missing), so its values cannot be mapped to quantities; "
                                "the file is not used.")
            return
        state["collect"] = False
        values = src.numbers(i, line)
        titles = rows[int(state["row"]) % len(rows)]
        if len(values) < len(titles):
            raise src.error(i, f"expected {len(titles)} values ({' '.join(titles)}), found "
                               f"{len(values)}")
        if len(values) > len(titles):
            extra[0] += 1
        vals = dict(zip(titles, values, strict=False))
        specs = spec_cache.get(tuple(titles))
        if specs is None:
            specs = spec_cache[tuple(titles)] = {
                t: fmt.fields.get(t, (_slug(t), "unknown")) for t in titles}
        if "time" in vals and "id" in vals:
            t = vals["time"]
            if last_time[0] is None or t != last_time[0]:
                recs.new(t, i)
                last_time[0] = t
        if "id" in vals:
            state["id"] = int(vals["id"])
        if state["id"] is None:
            raise src.error(i, "data row without a surface id")
        for title, v in vals.items():
            if title in ("id", "time"):
                continue
            name, dim = specs[title]
            recs.put(name, dim, state["id"], v, i)
        state["row"] = int(state["row"]) + 1

    hist = _run(src, recs, body)
    if extra[0]:
        src.notes.append(f"{src.path}: {extra[0]} rows carry more values than column titles; "
                         "the extra trailing values were ignored.")
    return hist


_LABEL_PAIR = re.compile(rf"(?P<label>[A-Za-z][A-Za-z .]*?)\s*=\s*(?P<val>{_NUM})")
_BANNER_TIME = re.compile(rf"(?:\bat\s+time|\btime\s*=|\bt\s*=)\s*(?P<t>{_NUM})", re.I)
_SIDE = re.compile(r"\b(master|slave|surfa|surfb)\b", re.I)


def _titles(fmt: AsciiFormat, line: str) -> list[tuple[str, str]] | None:
    """Column titles of a title line by the longest known phrase, or None (not a title line).

    ``id`` and ``time`` are the channel names of the id and time columns.
    """
    text = " ".join(line.lower().replace("(local)", " ").split())
    phrases = sorted((k for k in fmt.fields if ":" not in k), key=len, reverse=True)
    out: list[tuple[str, str]] = []
    pos, known = 0, 0
    while pos < len(text):
        if text[pos] == " ":
            pos += 1
            continue
        for ph in phrases:
            end = pos + len(ph)
            if text.startswith(ph, pos) and (end == len(text) or text[end] == " "):
                out.append(fmt.fields[ph][:2])
                pos, known = end, known + 1
                break
        else:
            end = text.find(" ", pos)
            end = len(text) if end < 0 else end
            word = text[pos:end]
            if _FIRST_NUM.fullmatch(word):
                return None
            out.append((_slug(word), "unknown"))
            pos = end
    return out if known >= 2 else None


def _parse_titled(src: _Source) -> TimeHistory:
    """Rows of numbers under a column-title line, mapped by title (abstat, sleout, ...).

    The time is a ``time`` column or the last time banner (``time = t``, ``at time t``,
    ``t= t``); the entity is the ``id`` column (a single unnamed entity otherwise); a row
    opened by a word of ``scopes`` (``summary``, ``total``) is a global row whose channels
    get that prefix; a line matching a ``re:`` scope (abstat's ``Material I.D.=  5
    Unblocked  Area = 1.2E+03    Blocked  Area= 0.0E+00``) holds ``label = value`` pairs of
    that sub-entity (the material id is the entity, the labels map through ``fields``);
    ``master``/``slave`` in a banner prefix the channels with ``surfb_``/``surfa_``.
    """
    fmt = src.fmt
    recs = _Records(src)
    words = {k: v for k, v in fmt.scopes.items() if not k.startswith("re:")}
    subs = [(re.compile(k[3:], re.I), v) for k, v in fmt.scopes.items()
            if k.startswith("re:")]
    state: dict[str, object] = {"cols": None, "time": None, "sub": None, "side": ""}
    last_time: list[float | None] = [None]

    def new_time(t: float, i: int) -> None:
        if last_time[0] is None or t != last_time[0]:
            recs.new(t, i)
            last_time[0] = t

    def body(i: int, line: str) -> None:
        low = " ".join(line.lower().split())
        for pat, _prefix in subs:
            m = pat.search(line)
            if m:
                if last_time[0] is None:
                    raise src.error(i, f"{fmt.name} sub-entity line before any output time")
                entity = int(m.group(1))
                pairs = list(_LABEL_PAIR.finditer(line[m.end():]))
                if not pairs:
                    raise src.error(i, f"no 'label = value' pair after the {fmt.name} "
                                       "sub-entity id")
                for pm in pairs:
                    name, dim = _lookup(fmt, None, _norm(pm.group("label")))
                    recs.put(name, dim, entity, to_float(pm.group("val")), i)
                return
        first = low.split(" ", 1)[0] if low else ""
        if not _FIRST_NUM.fullmatch(first) and first not in words:
            titles = _titles(fmt, line)
            if titles is not None:
                state["cols"], state["sub"] = titles, None
                return
            m = _BANNER_TIME.search(line)
            if m:
                state["time"] = to_float(m.group("t"))
                if not any(n == "time" for n, _ in (state["cols"] or [])):
                    new_time(float(state["time"]), i)
                side = _SIDE.search(line)
                state["side"] = "" if side is None else (
                    "surfa_" if side.group(1).lower() in ("slave", "surfa") else "surfb_")
            return
        cols = state["cols"]
        if cols is None:
            raise src.error(i, f"data row before a {fmt.name} column-title line")
        label = None
        if first in words:
            label, line = words[first], line.split(None, 1)[1] if " " in line.strip() else ""
        values = src.numbers(i, line)
        names = [c for c in cols if not (label and c[0] == "id")]
        tcol = [n for n, _ in names].index("time") if any(n == "time" for n, _ in names) \
            else -1
        if len(values) != len(names) and 0 <= tcol < len(values):
            new_time(values[tcol], i)     # a cut last row drops its own record, no other
        if len(values) != len(names):
            raise src.error(i, f"expected {len(names)} values "
                               f"({' '.join(n for n, _ in names)}), found {len(values)}")
        row = dict(zip([n for n, _ in names], values, strict=True))
        if "time" in row:
            new_time(row["time"], i)
        elif last_time[0] is None:
            raise src.error(i, f"{fmt.name} row before any output time")
        entity = int(row["id"]) if "id" in row and label is None else None
        prefix = f"{label}_" if label else str(state["side"])
        sub = state["sub"]
        if sub is not None and label is None:
            prefix, entity = f"{prefix}{sub[0]}_", sub[1]   # type: ignore[index]
        for (name, dim), v in zip(names, values, strict=True):
            if name in ("id", "time"):
                continue
            recs.put(prefix + name, dim, entity, v, i)

    return _run(src, recs, body)


_SLE_TIME = re.compile(rf"contact\s+interface\s+energy\s+file\s*,\s*time\s*=\s*(?P<t>{_NUM})",
                       re.I)
_SLE_TITLE = re.compile(r"^\s*#\s+(?P<titles>.*)$")
_SLE_SUMMARY = re.compile(rf"^\s*(?:summary\s+)?(?P<label>[a-z][a-z ]*?)\s*=\s*(?P<val>{_NUM})",
                          re.I)


def _parse_sleout(src: _Source) -> TimeHistory:
    """sleout: a time banner, a ``#  slave master cycle= N  frictional`` title row, one row
    per interface (id, then the values under those titles) and the ``summary`` block.

    Side titles ``slave``/``master`` (older files) and ``surfa``/``surfb`` (R16) name the
    same columns. A row holds one value per title, or one value only (a single-sided
    interface in LSTC's 2002 converter, which prints the slave value alone).
    """
    fmt = src.fmt
    recs = _Records(src)
    cols: list[tuple[str, str]] = []

    def body(i: int, line: str) -> None:
        nonlocal cols
        m = _SLE_TIME.search(line)
        if m:
            recs.new(to_float(m.group("t")), i)
            cols = []
            return
        m = _SLE_TITLE.match(line)
        if m:
            words = m.group("titles").lower().split()
            cols = []
            k = 0
            while k < len(words):
                w = words[k]
                if w == "cycle=":
                    if k + 1 < len(words) and words[k + 1].isdigit():
                        recs.put("cycle", "count", None, float(words[k + 1]), i)
                        k += 2
                        continue
                    raise src.error(i, "sleout title row: no cycle number after 'cycle='")
                if w.startswith("cycle="):
                    recs.put("cycle", "count", None, float(w[6:]), i)
                elif w in fmt.fields:
                    cols.append(fmt.fields[w][:2])
                else:
                    cols.append((_slug(w), "unknown"))
                k += 1
            return
        low = line.strip().lower()
        if low.startswith("summary") or (not _FIRST_NUM.match(low) and "=" in low):
            sm = _SLE_SUMMARY.match(line.strip()[7:] if low.startswith("summary") else line)
            if not sm:
                raise src.error(i, "sleout summary line without 'label = value'")
            label = " ".join(sm.group("label").lower().split())
            name, dim = fmt.fields.get(f"summary:{label}", (f"total_{_slug(label)}",
                                                            "unknown"))
            recs.put(name, dim, None, to_float(sm.group("val")), i)
            return
        row = _ROW.match(line)
        if not row:
            return
        if not cols:
            raise src.error(i, "sleout interface row before a '#  slave  master' title row")
        values = src.numbers(i, row.group("rest"))
        if len(values) not in (1, len(cols)):   # 1: a single-sided interface (2002 l2a)
            raise src.error(i, f"expected {len(cols)} values "
                               f"({' '.join(n for n, _ in cols)}) or 1, found {len(values)}")
        for (name, dim), v in zip(cols, values, strict=False):
            recs.put(name, dim, int(row.group("id")), v, i)

    return _run(src, recs, body)


_SW_TITLE = re.compile(r"^\s*constraint\s+#\s+axial", re.I)
#: ordinal, axial, shear, time, then the failure field: the word ``failure``, a failure
#: value (``%8.4f`` or a 7-character number whose exponent may be 2 digits without ``E``)
#: or blanks, then the constraint type and ``ID n``.
_SW_ROW = re.compile(
    rf"^\s*(?P<ord>\d+)\s*(?P<axial>{_NUM})\s*(?P<shear>{_NUM})\s*(?P<time>{_NUM})"
    r"\s*(?P<fail>failure|[+-]?(?:\d+\.\d*|\.\d+)(?:[EeDd]?[+-]\d{2,3})?)?\s+"
    r"(?P<type>[A-Za-z][A-Za-z/ ]*?)\s+ID\s+(?P<id>\d+)(?P<rest>.*)$")
_SW_KEYED = re.compile(rf"(?P<key>failure\s+time|fcmx|t)\s*=\s*(?P<val>{_NUM})", re.I)


def _parse_swforc(src: _Source) -> TimeHistory:
    """swforc: per output time a title row (``constraint #  axial  shear  time  failure ...
    length  rslt moment  torsion [fp1 fn1 fp2 fn2]``), then one row per constraint: its
    ordinal, axial and shear force, the time, the failure field, the type (``constraint/weld``,
    ``spotweld beam``, ``spotweld solid``, ...) and ``ID n`` (the entity), then the values
    after the id, each assigned to the title whose right edge it shares (LS-DYNA leaves a
    field blank when it does not apply), or a ``failure time=`` / ``fcmx= t=`` pair.
    """
    fmt = src.fmt
    recs = _Records(src)
    ends: list[tuple[int, str, str]] = []
    last_t: list[float | None] = [None]

    def body(i: int, line: str) -> None:
        nonlocal ends
        if _SW_TITLE.match(line):
            low = line.lower()
            ends = []
            for ph in ("length", "rslt moment", "torsion", "fp1", "fn1", "fp2", "fn2"):
                k = low.find(ph)
                if k >= 0:
                    name, dim = fmt.fields.get(ph, (_slug(ph), "unknown"))
                    ends.append((k + len(ph), name, dim))
            ends.sort()
            return
        m = _SW_ROW.match(line)
        if not m:
            if _FIRST_NUM.match(line.strip()):
                raise src.error(i, "swforc row not of the form 'n axial shear time [failure]"
                                   " <type> ID id ...'")
            return
        t = to_float(m.group("time"))
        if last_t[0] is None or t != last_t[0]:
            recs.new(t, i)
            last_t[0] = t
        ent = int(m.group("id"))
        f = fmt.fields
        recs.put(*f["axial"], ent, to_float(m.group("axial")), i)
        recs.put(*f["shear"], ent, to_float(m.group("shear")), i)
        fail = m.group("fail")
        recs.put(*f["failure"], ent,
                 1.0 if fail and fail.lower() == "failure" else
                 (to_float(re.sub(r"(\d)([+-]\d{2,3})$", r"\1E\2", fail)) if fail else 0.0), i)
        rest = m.group("rest")
        base = m.start("rest")
        seen = {f["failure time"][0]}
        recs.put(*f["failure time"], ent, 0.0, i)   # binout's value until a failure
        for km in _SW_KEYED.finditer(rest):
            name, dim = f[" ".join(km.group("key").lower().split())]
            recs.put(name, dim, ent, to_float(km.group("val")), i)
            seen.add(name)
        plain = _SW_KEYED.sub(lambda x: " " * len(x.group(0)), rest)
        left = re.sub(_NUM, " ", plain).strip()
        if left:
            raise src.error(i, f"swforc text {left[:20]!r} after the id is neither a value "
                               "nor a 'failure time=' / 'fcmx= t=' pair")
        nums = list(re.finditer(_NUM, plain))
        # LSTC prints a constraint/weld's length only when it is > 0, its resultant moment
        # always (when the run has one): a lone value is the moment, printed in the length
        # field
        lone_moment = (len(nums) == 1 and m.group("type").lower().startswith("constraint")
                       and any(n == f["rslt moment"][0] for _, n, _ in ends))
        for nm in nums:
            end = base + nm.end()
            if not ends:
                raise src.error(i, "swforc value after the id but no column titles")
            if lone_moment:
                recs.put(*f["rslt moment"], ent, to_float(nm.group(0)), i)
                seen.add(f["rslt moment"][0])
                continue
            near = min(ends, key=lambda e: abs(e[0] - end))
            if abs(near[0] - end) > 2:      # the converter right-aligns under the title
                raise src.error(i, f"swforc value at column {end} under no title "
                                   f"({', '.join(n for _, n, _ in ends)})")
            recs.put(near[1], near[2], ent, to_float(nm.group(0)), i)
            seen.add(near[1])
        for _end, name, dim in ends:       # a blank field: not printed for this constraint
            if name not in seen:
                recs.put(name, dim, ent, math.nan, i)

    return _run(src, recs, body)


_NC_BANNER = re.compile(rf"forces\s*\(\s*t\s*=\s*(?P<t>{_NUM})\s*\)\s*for\s+interface\s*"
                        r"(?P<iface>\d+)\s+(?P<side>master|slave|surfa|surfb)\s+side", re.I)


def _parse_ncforc(src: _Source) -> TimeHistory:
    """ncforc: per time and interface side a banner ``forces (t= t) for interface n master
    side``, the two title rows (``node  x-force/  y-force/  z-force/  pressure/`` over
    ``coordinate  coordinate  coordinate``) and two rows per node: the id with the forces and
    pressure, then the coordinates. Channels are ``i<n>_<side>_<quantity>`` (side ``surfa``
    for ``slave``, ``surfb`` for ``master``) with the node ids as entities, because one node
    can belong to several interfaces.
    """
    fmt = src.fmt
    recs = _Records(src)
    state: dict[str, object] = {"prefix": None, "node": None}
    last_t: list[float | None] = [None]
    force_cols = [fmt.fields[k][:2] for k in ("x-force/", "y-force/", "z-force/",
                                               "pressure/")]
    coord_cols = [fmt.fields[k][:2] for k in ("x-coordinate", "y-coordinate",
                                               "z-coordinate")]

    def body(i: int, line: str) -> None:
        m = _NC_BANNER.search(line)
        if m:
            t = to_float(m.group("t"))
            if last_t[0] is None or t != last_t[0]:
                recs.new(t, i)
                last_t[0] = t
            side = "surfa" if m.group("side").lower() in ("slave", "surfa") else "surfb"
            state["prefix"], state["node"] = f"i{int(m.group('iface'))}_{side}_", None
            return
        low = line.strip().lower()
        if low.startswith("node") or low.startswith("coordinate"):
            return
        row = _ROW.match(line)
        prefix = state["prefix"]
        if prefix is None:
            raise src.error(i, "ncforc value row before a 'forces (t= ...) for interface' "
                               "banner")
        vals = parse_numbers(row.group("rest"))[0] if row else []
        if row and len(vals) == len(force_cols):
            node = int(row.group("id"))
            for (name, dim), v in zip(force_cols, src.numbers(i, row.group("rest")),
                                      strict=True):
                recs.put(f"{prefix}{name}", dim, node, v, i)
            state["node"] = node
            return
        values = src.numbers(i, line)
        if len(values) != len(coord_cols) or state["node"] is None:
            raise src.error(i, "expected a node row (id, 4 values) or its coordinate row "
                               f"(3 values), found {len(values)} values")
        for (name, dim), v in zip(coord_cols, values, strict=True):
            recs.put(f"{prefix}{name}", dim, state["node"], v, i)   # type: ignore[arg-type]
        state["node"] = None

    return _run(src, recs, body)


_LAYOUTS: dict[str, Callable[[_Source], TimeHistory]] = {
    "dotted": _parse_dotted,
    "keyed": _parse_keyed,
    "table": _parse_table,
    "resultants": _parse_resultants,
    "records": _parse_records,
    "secforc": _parse_secforc,
    "spcforc": _parse_spcforc,
    "rbdout": _parse_rbdout,
    "columns": _parse_columns,
    "titled": _parse_titled,
    "sleout": _parse_sleout,
    "swforc": _parse_swforc,
    "ncforc": _parse_ncforc,
}

# ---------------------------------------------------------------------------------------
# the formats

_E, _V = "energy", "velocity"
register_ascii_format(AsciiFormat(
    name="glstat", layout="dotted",
    description="global energies, time step, added mass: energy balance and mass-scaling QA",
    fields={
        "time step": ("time_step", "time"),
        "kinetic energy": ("kinetic_energy", _E),
        "internal energy": ("internal_energy", _E),
        "spring and damper energy": ("spring_and_damper_energy", _E),
        "hourglass energy": ("hourglass_energy", _E),
        "stonewall energy": ("stonewall_energy", _E),
        "rigid body stopper energy": ("rb_stopper_energy", _E),
        "system damping energy": ("system_damping_energy", _E),
        "sliding interface energy": ("sliding_interface_energy", _E),
        "external work": ("external_work", _E),
        "eroded kinetic energy": ("eroded_kinetic_energy", _E),
        "eroded internal energy": ("eroded_internal_energy", _E),
        "eroded hourglass energy": ("eroded_hourglass_energy", _E),
        "total energy": ("total_energy", _E),
        "total energy / initial energy": ("energy_ratio", "dimensionless"),
        "energy ratio w/o eroded energy": ("energy_ratio_wo_eroded", "dimensionless"),
        "global x velocity": ("global_x_velocity", _V),
        "global y velocity": ("global_y_velocity", _V),
        "global z velocity": ("global_z_velocity", _V),
        "dissipated kinetic energy": ("dissipated_kinetic_energy", _E),
        "dissipated internal energy": ("dissipated_internal_energy", _E),
        "drilling energy": ("drilling_energy", _E),
        "joint internal energy": ("joint_internal_energy", _E),
        "time per zone cycle.(nanosec)": ("nzc", "count"),
        "reached the minimum time step": ("num_bad_shells", "count"),
        "added mass": ("added_mass", "mass"),
        "percentage increase": ("percent_increase", "dimensionless"),
    }))

register_ascii_format(AsciiFormat(
    name="matsum", layout="keyed",
    description="per-part energies, momenta and rigid-body velocities (payload momentum)",
    scopes={r"mat\.#\s*=\s*(\d+)": "part"},
    fields={
        "inten": ("internal_energy", _E, "part"),
        "kinen": ("kinetic_energy", _E, "part"),
        "eroded_ie": ("eroded_internal_energy", _E, "part"),
        "eroded_ke": ("eroded_kinetic_energy", _E, "part"),
        "eroded_he": ("eroded_hourglass_energy", _E, "part"),
        "x-mom": ("x_momentum", "momentum", "part"),
        "y-mom": ("y_momentum", "momentum", "part"),
        "z-mom": ("z_momentum", "momentum", "part"),
        "x-rbv": ("x_rbvelocity", _V, "part"),
        "y-rbv": ("y_rbvelocity", _V, "part"),
        "z-rbv": ("z_rbvelocity", _V, "part"),
        "hgeng": ("hourglass_energy", _E, "part"),
        "+mass": ("mass", "mass", "part"),
    }))

_NOD_T = ("x_displacement", "y_displacement", "z_displacement", "x_velocity", "y_velocity",
          "z_velocity", "x_acceleration", "y_acceleration", "z_acceleration", "x_coordinate",
          "y_coordinate", "z_coordinate")
_NOD_T_DIM = ("length",) * 3 + (_V,) * 3 + ("acceleration",) * 3 + ("length",) * 3
_NOD_R = ("rx_displacement", "ry_displacement", "rz_displacement", "rx_velocity",
          "ry_velocity", "rz_velocity", "rx_acceleration", "ry_acceleration",
          "rz_acceleration")
_NOD_R_DIM = ("angle",) * 3 + ("angular_velocity",) * 3 + ("angular_acceleration",) * 3
register_ascii_format(AsciiFormat(
    name="nodout", layout="table",
    description="nodal displacement, velocity, acceleration, coordinates (payload, apex)",
    scopes={"nodal point x-disp": "trans", "nodal point x-rot": "rot"},
    fields={**{f"trans:{k}": (n, d) for k, (n, d) in enumerate(zip(_NOD_T, _NOD_T_DIM,
                                                                   strict=True))},
            **{f"rot:{k}": (n, d) for k, (n, d) in enumerate(zip(_NOD_R, _NOD_R_DIM,
                                                                 strict=True))}}))

register_ascii_format(AsciiFormat(
    name="rcforc", layout="records",
    description="contact resultant forces per side (canopy-payload, line-canopy contact)",
    fields={"x": ("x_force", "force"), "y": ("y_force", "force"), "z": ("z_force", "force"),
            "mass": ("mass", "mass"), "mx": ("x_moment", "moment"),
            "my": ("y_moment", "moment"), "mz": ("z_moment", "moment")}))

register_ascii_format(AsciiFormat(
    name="secforc", layout="secforc",
    description="cross-section forces: one section through all lines gives the riser force",
    fields={"force:0": ("x_force", "force"), "force:1": ("y_force", "force"),
            "force:2": ("z_force", "force"), "force:3": ("total_force", "force"),
            "moment:0": ("x_moment", "moment"), "moment:1": ("y_moment", "moment"),
            "moment:2": ("z_moment", "moment"), "moment:3": ("total_moment", "moment"),
            "centroid:0": ("x_centroid", "length"), "centroid:1": ("y_centroid", "length"),
            "centroid:2": ("z_centroid", "length"), "centroid:3": ("area", "area")}))

register_ascii_format(AsciiFormat(
    name="spcforc", layout="spcforc",
    description="SPC reaction forces: the fixed confluence point's reaction = opening force",
    fields={"force:x": ("x_force", "force"), "force:y": ("y_force", "force"),
            "force:z": ("z_force", "force"), "moment:x": ("x_moment", "moment"),
            "moment:y": ("y_moment", "moment"), "moment:z": ("z_moment", "moment"),
            "force_resultant:x": ("x_resultant", "force"),
            "force_resultant:y": ("y_resultant", "force"),
            "force_resultant:z": ("z_resultant", "force"),
            "moment_resultant:x": ("x_moment_resultant", "moment"),
            "moment_resultant:y": ("y_moment_resultant", "moment"),
            "moment_resultant:z": ("z_moment_resultant", "moment")}))

register_ascii_format(AsciiFormat(
    name="sbtout", layout="dotted",
    description="seat-belt (line) axial forces and lengths; their sum is the riser force",
    scopes={"seat belt number": "belt", "slip ring number": "slipring",
            "retractor number": "retractor"},
    fields={"belt:force": ("belt_force", "force"),
            "belt:current length": ("belt_length", "length"),
            "slipring:total slip from side 1 to": ("ring_slip", "length"),
            "retractor:pull-out to date": ("retractor_pull_out", "length"),
            "retractor:force in attached element": ("retractor_force", "force")}))

_RB = "length,length,length"
register_ascii_format(AsciiFormat(
    name="rbdout", layout="rbdout",
    description="rigid-body (payload) motion: velocity and deceleration, m (a - g) load",
    fields={
        "global:coordinates": ("global_x,global_y,global_z", "length"),
        "global:displacements": ("global_dx,global_dy,global_dz,global_rdx,global_rdy,"
                                 "global_rdz", "length,length,length,angle,angle,angle"),
        "global:velocities": ("global_vx,global_vy,global_vz,global_rvx,global_rvy,"
                              "global_rvz", "velocity,velocity,velocity,angular_velocity,"
                              "angular_velocity,angular_velocity"),
        "global:accelerations": ("global_ax,global_ay,global_az,global_rax,global_ray,"
                                 "global_raz", "acceleration,acceleration,acceleration,"
                                 "angular_acceleration,angular_acceleration,"
                                 "angular_acceleration"),
        "dircos:row 1": ("dircos_11,dircos_12,dircos_13", "dimensionless"),
        "dircos:row 2": ("dircos_21,dircos_22,dircos_23", "dimensionless"),
        "dircos:row 3": ("dircos_31,dircos_32,dircos_33", "dimensionless"),
        "local:displacements": ("local_dx,local_dy,local_dz,local_rdx,local_rdy,local_rdz",
                                "length,length,length,angle,angle,angle"),
        "local:velocities": ("local_vx,local_vy,local_vz,local_rvx,local_rvy,local_rvz",
                             "velocity,velocity,velocity,angular_velocity,angular_velocity,"
                             "angular_velocity"),
        "local:accelerations": ("local_ax,local_ay,local_az,local_rax,local_ray,local_raz",
                                "acceleration,acceleration,acceleration,"
                                "angular_acceleration,angular_acceleration,"
                                "angular_acceleration"),
    }))

register_ascii_format(AsciiFormat(
    name="elout", layout="resultants",
    description="beam/cable resultants (axial force per line element); shell and solid "
                "stress blocks are skipped",
    fields={"beam:axial": ("axial", "force"), "beam:shear-s": ("shear_s", "force"),
            "beam:shear-t": ("shear_t", "force"), "beam:moment-s": ("moment_s", "moment"),
            "beam:moment-t": ("moment_t", "moment"), "beam:torsion": ("torsion", "moment"),
            "beam:pl_eps": ("plastic_strain", "dimensionless")}))

register_ascii_format(AsciiFormat(
    name="nodfor", layout="keyed", time_label="t",
    description="nodal force groups: internal force across a cut of nodes",
    scopes={r"nd#\s*(\d+)": "node", r"nodal group output number\s+(\d+)": "group"},
    fields={"xforce": ("x_force", "force", "node"), "yforce": ("y_force", "force", "node"),
            "zforce": ("z_force", "force", "node"), "energy": ("energy", _E, "node"),
            "xtotal": ("x_total", "force", "group"), "ytotal": ("y_total", "force", "group"),
            "ztotal": ("z_total", "force", "group"), "etotal": ("e_total", _E, "group"),
            "xlocal": ("x_local", "force", "group"), "ylocal": ("y_local", "force", "group"),
            "zlocal": ("z_local", "force", "group")}))

register_ascii_format(AsciiFormat(
    name="jntforc", layout="dotted",
    description="joint forces and moments (riser swivel or payload joint)",
    scopes={"joint number": "joint", "joint stiffness id number": "stiffness"},
    fields={"joint:x-force": ("x_force", "force"), "joint:y-force": ("y_force", "force"),
            "joint:z-force": ("z_force", "force"), "joint:x-moment": ("x_moment", "moment"),
            "joint:y-moment": ("y_moment", "moment"), "joint:z-moment": ("z_moment", "moment"),
            "joint:resultant force": ("resultant_force", "force"),
            "joint:resultant moment": ("resultant_moment", "moment"),
            "stiffness:joint energy": ("stiffness_joint_energy", _E)}))

register_ascii_format(AsciiFormat(
    name="dbfsi", layout="columns",
    description="ALE coupling force and mean pressure per FSI surface: the canopy's "
                "aerodynamic force",
    fields={"p": ("pressure", "pressure"), "pres": ("pressure", "pressure"),
            "fx": ("x_force", "force"), "fy": ("y_force", "force"),
            "fz": ("z_force", "force"), "mout": ("mout", "mass"),
            "pleak": ("mout", "mass"), "obsolete": ("obsolete", "unknown"),
            "fx-lc": ("x_force_local", "force"), "fy-lc": ("y_force_local", "force"),
            "fz-lc": ("z_force_local", "force"), "ptemp": ("temperature", "temperature"),
            "pdtmp": ("temperature_rate", "unknown"), "mx": ("x_moment", "moment"),
            "my": ("y_moment", "moment"), "mz": ("z_moment", "moment"),
            "time": ("time", "time"), "id": ("id", "count")}))

# ---------------------------------------------------------------------------------------
# more databases (no real file of these was available: layouts from the format notes and
# the binout variable names; every column is mapped by its printed title)

_ID = ("id", "count")
_T = ("time", "time")
register_ascii_format(AsciiFormat(
    name="abstat", layout="titled",
    description="airbag / control-volume histories (volume, pressure, temperature, mass "
                "flow in/out, blocked/unblocked areas): the closest analogue of a canopy's "
                "inflation",
    scopes={r"re:material\s+i\.d\.\s*=\s*(\d+)": "material"},
    fields={
        # the title row of LSTC's converter (and of the solver's file), read by phrase
        "time": _T, "airbag/cv #": _ID,
        "volume": ("volume", "volume"), "pressure": ("pressure", "pressure"),
        "internal energy": ("internal_energy", _E), "dm/dt in": ("dm_dt_in", "mass_rate"),
        "density": ("density", "density"), "dm/dt out": ("dm_dt_out", "mass_rate"),
        "total mass": ("total_mass", "mass"), "gas temp.": ("gas_temp", "temperature"),
        "surface area": ("surface_area", "area"), "reaction": ("reaction", "force"),
        "dm/dt outp": ("dm_dt_outp", "mass_rate"), "dm/dt outv": ("dm_dt_outv", "mass_rate"),
        # "Material I.D.=  N  Unblocked  Area = x    Blocked  Area= y" (per material/part)
        "unblocked area": ("unblocked_area", "area"), "blocked area": ("blocked_area", "area"),
    }))

register_ascii_format(AsciiFormat(
    name="slefsi", layout="titled",
    description="ALE fluid-structure coupling energy per coupling (energy through the "
                "canopy's FSI surface)",
    scopes={"summary": "total", "total": "total"},
    fields={"time": _T, "coupling #": _ID, "coupling": _ID, "id": _ID,
            "structure": ("structure_energy", _E), "slave": ("structure_energy", _E),
            "fluid": ("fluid_energy", _E), "master": ("fluid_energy", _E),
            "coupling energy": ("coupling_energy", _E), "energy": ("coupling_energy", _E),
            "total energy": ("total_energy", _E), "total": ("total_energy", _E)}))

register_ascii_format(AsciiFormat(
    name="sleout", layout="sleout",
    description="contact interface energies per side (line-canopy, canopy self contact)",
    fields={"slave": ("surfa_energy", _E), "surfa": ("surfa_energy", _E),
            "master": ("surfb_energy", _E), "surfb": ("surfb_energy", _E),
            "frictional": ("frictional_energy", _E),
            "transducer": ("is_transducer", "count"),
            "summary:total slave side": ("total_surfa_energy", _E),
            "summary:total surfa side": ("total_surfa_energy", _E),
            "summary:total mastr side": ("total_surfb_energy", _E),
            "summary:total master side": ("total_surfb_energy", _E),
            "summary:total surfb side": ("total_surfb_energy", _E),
            "summary:total energy": ("total_energy", _E),
            "summary:friction energy": ("total_frictional_energy", _E)}))

register_ascii_format(AsciiFormat(
    name="swforc", layout="swforc",
    description="spot-weld / constraint forces: axial and shear force, moments, failure",
    fields={"axial": ("axial_force", "force"), "shear": ("shear_force", "force"),
            "failure": ("failure", "dimensionless"),
            "failure time": ("failure_time", "time"),
            "fcmx": ("max_failure", "dimensionless"), "t": ("max_failure_time", "time"),
            "length": ("length", "length"), "rslt moment": ("resultant_moment", "moment"),
            "torsion": ("torsion", "moment")}))

register_ascii_format(AsciiFormat(
    name="deforc", layout="dotted",
    description="discrete element (spring/damper) forces: a riser or line modelled by "
                "springs",
    scopes={"spring/damper number": "element"},
    fields={"element:x-force": ("x_force", "force"), "element:y-force": ("y_force", "force"),
            "element:z-force": ("z_force", "force"),
            "element:resultant force": ("resultant_force", "force"),
            "element:change in length": ("displacement", "length"),
            "element:x-moment": ("x_moment", "moment"),
            "element:y-moment": ("y_moment", "moment"),
            "element:z-moment": ("z_moment", "moment"),
            "element:resultant moment": ("resultant_moment", "moment"),
            "element:relative rotation": ("rotation", "angle")}))

register_ascii_format(AsciiFormat(
    name="ncforc", layout="ncforc",
    description="nodal contact forces per interface side (where the lines load the canopy)",
    fields={"x-force/": ("x_force", "force"), "y-force/": ("y_force", "force"),
            "z-force/": ("z_force", "force"), "pressure/": ("pressure", "pressure"),
            "x-coordinate": ("x_coordinate", "length"),
            "y-coordinate": ("y_coordinate", "length"),
            "z-coordinate": ("z_coordinate", "length")}))

register_ascii_format(AsciiFormat(
    name="bndout", layout="keyed", time_label="t",
    description="reaction forces at prescribed-motion nodes and rigid bodies (a confluence "
                "point held by a prescribed velocity)",
    scopes={r"nd#\s*(\d+)": "node", r"mt#\s*(\d+)": "rigid_body",
            r"mat#\s*(\d+)": "rigid_body",
            # section headings: channels of a section carry its name as prefix
            "section:discrete nodal point forces": "discrete",
            "section:pressure boundary condition forces": "pressure",
            "section:velocity boundary condition forces": "velocity",
            "section:orientation boundary condition": "orientation"},
    fields={"xforce": ("x_force", "force", "node"), "yforce": ("y_force", "force", "node"),
            "zforce": ("z_force", "force", "node"), "energy": ("energy", _E, "node"),
            "setid": ("setid", "count", "node"),
            "rigid_body:xforce": ("rb_x_force", "force", "rigid_body"),
            "rigid_body:yforce": ("rb_y_force", "force", "rigid_body"),
            "rigid_body:zforce": ("rb_z_force", "force", "rigid_body"),
            "rigid_body:energy": ("rb_energy", _E, "rigid_body"),
            "rigid_body:setid": ("rb_setid", "count", "rigid_body"),
            "xmoment": ("rb_x_moment", "moment", "rigid_body"),
            "ymoment": ("rb_y_moment", "moment", "rigid_body"),
            "zmoment": ("rb_z_moment", "moment", "rigid_body"),
            "xtotal": ("x_total", "force"), "ytotal": ("y_total", "force"),
            "ztotal": ("z_total", "force"), "etotal": ("e_total", _E)}))
