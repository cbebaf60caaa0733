"""Atomic file writing: write to a temporary file in the same folder, then rename.

A reader never sees a half-written file, and a failed write leaves the old file intact.
The hidden temporary of a write killed outright (SIGKILL, power loss) is removed by the
next write of the same file once it is :data:`STALE_TEMPORARY_AGE_S` old.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from ._exceptions import ReadError, WriteError

__all__ = ["STALE_TEMPORARY_AGE_S", "atomic_open", "atomic_path", "atomic_write_bytes",
           "atomic_write_json", "atomic_write_text", "clean_stale_temporaries", "read_utf8"]


def read_utf8(path: str | os.PathLike, what: str, *, error: type[Exception] = ReadError,
              allow_empty: bool = True) -> str:
    """The text of a UTF-8 file (a BOM is dropped), or ``error`` with the file, the rule and
    the first bad byte.

    Parameters
    ----------
    path : path
        The file.
    what : str
        What the file is, for the message (``"case file"``, ``"wind profile"``).
    error : type, default: ReadError
        Exception class raised (a :class:`~parafsi.ParafsiError` subclass).
    allow_empty : bool, default: True
        False: a file with nothing but white space is an error too.
    """
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as err:
        raise error(f"Cannot read {what} {str(p)!r}: {err.strerror or err}.") from err
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = data[:err.start].count(b"\n") + 1
        raise error(f"{what} {str(p)!r} is not UTF-8 text: byte 0x{data[err.start]:02x} at "
                    f"offset {err.start} (line {line}) cannot be decoded; save the file as "
                    "UTF-8.") from err
    if not allow_empty and not text.strip():
        raise error(f"{what} {str(p)!r} is empty ({len(data)} bytes); expected its "
                    "contents.")
    return text


def _ordinary_mode() -> int:
    """The mode an ordinary ``open()`` gives a new file: 0666 minus the umask."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


#: A hidden temporary of ours untouched for this long is a leftover of a killed write and
#: is removed by the next write of the same file [s] (a live write keeps its mtime fresh).
STALE_TEMPORARY_AGE_S = 15 * 60.0


def clean_stale_temporaries(target: Path, prefix: str, suffix: str) -> int:
    """Remove ``prefix + 8 random characters + suffix`` files beside ``target`` (the names
    :func:`tempfile.mkstemp` gave our own temporaries) not modified for
    :data:`STALE_TEMPORARY_AGE_S`; return how many were removed. Errors are ignored: the
    cleaning never stops a write.

    Parameters
    ----------
    target : Path
        The file about to be written.
    prefix, suffix : str
        The temporary-name pattern of that file's writes.
    """
    pattern = re.compile(re.escape(prefix) + r"[A-Za-z0-9_]{8}" + re.escape(suffix) + "$")
    now = time.time()
    removed = 0
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return 0
    for e in entries:
        if not pattern.match(e.name):
            continue
        try:
            if e.is_file(follow_symlinks=False) and \
                    now - e.stat(follow_symlinks=False).st_mtime > STALE_TEMPORARY_AGE_S:
                os.unlink(e.path)
                removed += 1
        except OSError:
            continue
    return removed


def _fail(target: Path, err: OSError) -> WriteError:
    return WriteError(f"Cannot write {str(target)!r}: {err.strerror or err}.")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix) for a library that opens the
    file itself (meshio, VTK, matplotlib); on success it replaces ``path`` atomically, on
    any exception it is removed and ``path`` is left as it was.
    """
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        clean_stale_temporaries(target, f".{target.stem}.", target.suffix or ".tmp")
        fd, tmp = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=target.suffix or ".tmp",
                                   dir=target.parent)
        os.close(fd)
        os.chmod(tmp, _ordinary_mode())
    except OSError as err:
        raise _fail(target, err) from err
    try:
        yield Path(tmp)
        os.replace(tmp, target)
    except BaseException as err:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(err, OSError) and not isinstance(err, WriteError):
            raise _fail(target, err) from err
        raise


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w", *, encoding: str | None = "utf-8",
                newline: str | None = "\n") -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; on success it replaces ``path`` atomically.

    On any exception the temporary file is removed and ``path`` is left as it was.
    ``mode`` is ``"w"`` (text) or ``"wb"`` (binary).
    """
    if mode not in {"w", "wb"}:
        raise ValueError(f"atomic_open: mode must be 'w' or 'wb', got {mode!r}")
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        clean_stale_temporaries(target, f".{target.name}.", ".tmp")
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as err:
        raise _fail(target, err) from err
    binary = mode == "wb"
    try:
        # mkstemp creates 0600; give the file the mode an ordinary open() would
        os.chmod(tmp, _ordinary_mode())
        with os.fdopen(fd, mode, **({} if binary else {"encoding": encoding,
                                                       "newline": newline})) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException as err:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(err, OSError) and not isinstance(err, WriteError):
            raise _fail(target, err) from err
        raise


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8, ``\\n`` newlines) to ``path`` atomically; return the path."""
    with atomic_open(path, "w") as fh:
        fh.write(text)
    return Path(path)


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; return the path."""
    with atomic_open(path, "wb") as fh:
        fh.write(data)
    return Path(path)


def atomic_write_json(path: str | os.PathLike, obj: Any) -> Path:
    """Write ``obj`` as indented, key-sorted JSON (deterministic) atomically."""
    return atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=True,
                                              allow_nan=False) + "\n")
