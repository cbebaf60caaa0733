"""A Deck: keywords grouped into ``main.k`` and include files, rendered deterministically.

``main.k`` starts with ``$`` comment lines (parafsi version, case id, unit system, checksum,
include list), then ``*KEYWORD`` (``*KEYWORD LONG=Y`` when any id or value does not fit
standard format), ``*TITLE``, its keywords, one ``*INCLUDE`` per include file and ``*END``.
Each include file has its own comment header, ``*KEYWORD`` line and ``*END`` so that it
also reads on its own; LS-DYNA applies the main file's format to the includes.

Checksum: SHA-256 over, for each file in order (``main.k``, then the includes in
``*INCLUDE`` order), the UTF-8 file name, a newline and the file's bytes, where the hex
digest in ``main.k``'s checksum line is replaced by 64 zeros. :func:`verify_checksum`
recomputes it from the files on disk. The same case gives byte-identical files: nothing
depends on time, host or dictionary order.
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._exceptions import ReadError, WriteError
from .._io import atomic_open
from ..units import UnitSystem
from ._base import Chunk, Keyword
from .fields import FieldOverflow
from .tables import Include, Title

__all__ = ["MAIN_FILE", "Deck", "RenderedDeck", "compute_checksum", "verify_checksum"]

#: Name of the main keyword file in a deck directory.
MAIN_FILE = "main.k"
_CHECKSUM_NOTE = "$ checksum: sha256 of all deck files, with the digest below zeroed"
_CHECKSUM_PREFIX = "$ sha256 "
_ZERO_DIGEST = "0" * 64
_CHECKSUM_RE = re.compile(rb"^\$ sha256 ([0-9a-f]{64})$", re.M)
_FILE_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*\.k$")


def _version() -> str:
    from .. import __version__
    return __version__


@dataclass(frozen=True, slots=True)
class RenderedDeck:
    """The text of every file of a deck (chunks of bytes), ready to hash or write.

    Attributes
    ----------
    files : dict of str to list of Chunk
        File name -> content, ``main.k`` first, then the includes in order.
    long_format : bool
        Whether ``*KEYWORD LONG=Y`` was needed.
    checksum : str
        SHA-256 hex digest (see module docstring).
    """

    files: dict[str, list[Chunk]]
    long_format: bool
    checksum: str

    def text(self, name: str = MAIN_FILE) -> str:
        """One file as a string (small decks and tests)."""
        return b"".join(bytes(c) for c in self.files[name]).decode("ascii")

    def size_bytes(self, name: str | None = None) -> int:
        """Size of one file, or of all files when ``name`` is None [bytes]."""
        names = self.files if name is None else (name,)
        return sum(len(c) for n in names for c in self.files[n])


@dataclass(slots=True)
class Deck:
    """Keywords of one case, by file, plus the metadata written in the header.

    Parameters
    ----------
    title : str
        The *TITLE line (<= 80 characters).
    units : UnitSystem
        Unit system every value of the deck is in (recorded in the header).
    case_id : str
        Case id (recorded in the header).
    notes : tuple of str
        Extra header comment lines of ``main.k`` (each written after ``$ ``); default: ``()``.
    files : dict of str to list of Keyword
        File name -> its keywords in writing order: ``main.k`` first, then the include files
        in ``*INCLUDE`` order; default: ``{"main.k": []}``. Usually filled by :meth:`add`.
    info : dict
        Builder metadata (id plan, output ids) for ``case.json``; not written in the deck;
        default: ``{}``.

    Examples
    --------
    >>> from parafsi.lsdyna_decks import ControlTermination, UNIT_SYSTEMS
    >>> deck = Deck(title="demo", units=UNIT_SYSTEMS["kg-m-s"], case_id="demo")
    >>> deck.add(ControlTermination(endtim=0.5))
    >>> print(deck.render().text().splitlines()[6:9])
    ['*KEYWORD', '*TITLE', 'demo']
    """

    title: str
    units: UnitSystem
    case_id: str
    notes: tuple[str, ...] = ()
    files: dict[str, list[Keyword]] = field(default_factory=lambda: {MAIN_FILE: []})
    info: dict[str, Any] = field(default_factory=dict)

    def add(self, *keywords: Keyword, file: str = MAIN_FILE) -> None:
        """Append keywords to ``file`` (``main.k`` or an include file, created on first use)."""
        if file != MAIN_FILE and not _FILE_NAME_RE.match(file):
            raise WriteError(f"Deck: include file name {file!r} must be a plain name ending "
                             "in .k (letters, digits, '.', '_', '-').")
        for kw in keywords:
            if not isinstance(kw, Keyword):
                raise WriteError(f"Deck.add: {kw!r} is not a Keyword.")
        self.files.setdefault(file, []).extend(keywords)

    @property
    def include_names(self) -> tuple[str, ...]:
        """Include file names in ``*INCLUDE`` order."""
        return tuple(n for n in self.files if n != MAIN_FILE)

    def keywords(self) -> Iterator[tuple[str, Keyword]]:
        """Every (file, keyword) in writing order."""
        for name, kws in self.files.items():
            for kw in kws:
                yield name, kw

    def find(self, cls: type[Keyword]) -> list[Keyword]:
        """All keywords of class ``cls`` (any file), in order."""
        return [kw for _, kw in self.keywords() if isinstance(kw, cls)]

    # --- rendering ---------------------------------------------------------------------------
    def _header(self, name: str) -> list[str]:
        us = self.units
        lines = [f"$ parafsi {_version()} LS-DYNA keyword deck"
                 + ("" if name == MAIN_FILE else f", include file {name}"),
                 f"$ case id: {self.case_id}",
                 f"$ unit system: {us.description}"]
        if name == MAIN_FILE:
            lines.append(_CHECKSUM_NOTE)
            lines.append(_CHECKSUM_PREFIX + _ZERO_DIGEST)
            lines.append("$ includes: " + (" ".join(self.include_names) or "none"))
            lines.extend(f"$ {n}" for n in self.notes)
        return lines

    def _render_file(self, name: str, long_format: bool, comments: bool) -> list[Chunk]:
        head = [*self._header(name), "*KEYWORD LONG=Y" if long_format else "*KEYWORD"]
        chunks: list[Chunk] = [("\n".join(head) + "\n").encode("ascii")]
        body: list[Keyword] = list(self.files[name])
        if name == MAIN_FILE:
            body = [Title(title=self.title), *body,
                    *(Include(filename=n) for n in self.include_names)]
        for kw in body:
            chunks.extend(kw.render(long_format=long_format, comments=comments))
        chunks.append(b"*END\n")
        return chunks

    def render(self, *, long_format: bool | None = None, comments: bool = True
               ) -> RenderedDeck:
        """Render every file.

        Parameters
        ----------
        long_format : bool, optional
            Force long (True) or standard (False) format; by default standard, switching
            the whole deck to long format when a value does not fit.
        comments : bool, default: True
            Write ``$#`` field-name lines above the cards.

        Raises
        ------
        FieldOverflow
            A value fits neither format (never truncated).
        """
        if long_format is None:
            try:
                return self.render(long_format=False, comments=comments)
            except FieldOverflow:
                return self.render(long_format=True, comments=comments)
        files = {name: self._render_file(name, long_format, comments) for name in self.files}
        digest = compute_checksum(files)
        main = files[MAIN_FILE]
        main[0] = bytes(main[0]).replace(_ZERO_DIGEST.encode(), digest.encode(), 1)
        return RenderedDeck(files=files, long_format=long_format, checksum=digest)

    def write(self, directory: str | os.PathLike, *, rendered: RenderedDeck | None = None,
              long_format: bool | None = None, comments: bool = True) -> RenderedDeck:
        """Render (unless ``rendered`` is given) and write every file atomically into
        ``directory``; return the rendered deck (its ``checksum`` goes into case.json)."""
        out = rendered or self.render(long_format=long_format, comments=comments)
        write_rendered(directory, out)
        return out


def write_rendered(directory: str | os.PathLike, rendered: RenderedDeck) -> list[Path]:
    """Write the files of a rendered deck atomically; return their paths."""
    paths = []
    for name, chunks in rendered.files.items():
        path = Path(directory) / name
        with atomic_open(path, "wb") as fh:
            for c in chunks:
                fh.write(c if isinstance(c, bytes) else memoryview(np.ascontiguousarray(c)))
        paths.append(path)
    return paths


def compute_checksum(files: dict[str, Iterable[Chunk]]) -> str:
    """SHA-256 of a deck's files (``main.k`` with its digest zeroed) in the given order.

    Parameters
    ----------
    files : dict of str to iterable of Chunk
        File name -> its content as chunks of bytes (``bytes`` or uint8 arrays), in deck
        order: ``main.k`` first, then the includes in ``*INCLUDE`` order. A ``$ sha256``
        line in ``main.k`` is hashed with its digest replaced by 64 zeros.

    Returns
    -------
    str
        The hex digest (64 characters).
    """
    h = hashlib.sha256()
    for name, chunks in files.items():
        h.update(name.encode("utf-8") + b"\n")
        for c in chunks:
            b = c if isinstance(c, bytes) else memoryview(np.ascontiguousarray(c))
            if name == MAIN_FILE and isinstance(c, bytes) and _CHECKSUM_RE.search(c):
                b = _CHECKSUM_RE.sub(lambda m: m.group(0)[:-64] + _ZERO_DIGEST.encode(), c)
            h.update(b)
    return h.hexdigest()


def verify_checksum(directory: str | os.PathLike) -> tuple[bool, str, str]:
    """Recompute the checksum of a deck directory: ``(ok, recorded, computed)``.

    The files are ``main.k`` and the files named on its ``$ includes:`` header line.

    Parameters
    ----------
    directory : str or os.PathLike
        Deck directory holding ``main.k`` (written by parafsi) and its include files.

    Returns
    -------
    tuple of (bool, str, str)
        Whether the digests agree, the digest recorded in ``main.k`` and the recomputed one.

    Raises
    ------
    ReadError
        A file cannot be read, or ``main.k`` has no parafsi checksum header.
    """
    d = Path(directory)
    try:
        main = (d / MAIN_FILE).read_bytes()
    except OSError as err:
        raise ReadError(f"Cannot read {str(d / MAIN_FILE)!r}: {err.strerror or err}.") from err
    m = _CHECKSUM_RE.search(main)
    inc = re.search(rb"^\$ includes: (.*)$", main, re.M)
    if m is None or inc is None:
        raise ReadError(f"{d / MAIN_FILE}: no parafsi checksum header (was it written by "
                        "parafsi?).")
    names = [] if inc.group(1).strip() == b"none" else inc.group(1).decode().split()
    files: dict[str, list[Chunk]] = {MAIN_FILE: [main]}
    for n in names:
        try:
            files[n] = [(d / n).read_bytes()]
        except OSError as err:
            raise ReadError(f"Cannot read include {str(d / n)!r}: {err.strerror or err}."
                            ) from err
    computed = compute_checksum(files)
    recorded = m.group(1).decode()
    return computed == recorded, recorded, computed
