"""Append-only JSON-lines logs: every input line and every decision, flushed line by line.

Each line is flushed to the operating system as it is written, and the file is fsync'ed at
most every ``fsync_interval_s`` (default 1 s) and on close, so a crash of parafsi loses
nothing and a power cut loses at most that interval. Files are opened for appending: a new
run adds a ``{"type": "start", ...}`` record instead of overwriting an earlier run (after
terminating a line a crash cut). Write errors never stop the station, and each file is
capped (:class:`JsonlLog`).
"""

from __future__ import annotations

import base64
import json
import logging
import os
import time
from pathlib import Path
from typing import Any

from .._exceptions import WriteError

__all__ = ["MAX_LOG_BYTES", "JsonlLog", "encode_line", "to_json_line"]

logger = logging.getLogger(__name__)

#: Size at which decisions.jsonl and input.jsonl are rotated to ``<name>.1`` [bytes]
#: (64 MiB: about 150,000 decisions, two days at 1 Hz; each log takes at most twice this).
MAX_LOG_BYTES = 64 * 1024 * 1024


def to_json_line(obj: dict[str, Any]) -> str:
    """One compact JSON line (no NaN: non-finite floats must already be None).

    Parameters
    ----------
    obj : dict
        JSON-serialisable record; a non-finite float in it raises ``ValueError``.

    Returns
    -------
    str
        The record without spaces after separators, ASCII only, without a newline.
    """
    return json.dumps(obj, separators=(",", ":"), allow_nan=False, ensure_ascii=True)


def encode_line(data: bytes) -> dict[str, str]:
    """A raw input line as ``{"line": text}`` when it is UTF-8, else ``{"line_b64": ...}``
    (lossless either way).

    Parameters
    ----------
    data : bytes
        The line as received, without its line ending.

    Returns
    -------
    dict
        ``{"line": text}`` for valid UTF-8, otherwise ``{"line_b64": base64 text}``.
    """
    try:
        return {"line": data.decode("utf-8")}
    except UnicodeDecodeError:
        return {"line_b64": base64.b64encode(data).decode("ascii")}


class JsonlLog:
    """An append-only JSON-lines file that never stops the station.

    * A file whose last line was cut (a crash or a full disk during a write) gets its line
      terminated (``\\n``) before anything is appended, so the next record starts a line.
    * A write error (disk full, file system gone) is counted, logged once as a warning and
      the file is closed; writes are retried, reopening it, at most every ``retry_s``. The
      caller goes on (the decisions still reach stdout).
    * The file is capped at ``max_bytes``: the next line that would pass it moves the file
      to ``<name>.1`` (replacing an older one) and starts a new file with a ``rotated``
      record, so each log takes at most about twice ``max_bytes`` (:data:`MAX_LOG_BYTES`).

    Parameters
    ----------
    path : path-like
        The log file (its folder is created).
    fsync_interval_s : float, default: 1.0
        Longest time between two fsyncs [s].
    max_bytes : int, default: MAX_LOG_BYTES
        Size at which the file is rotated [bytes].
    retry_s : float, default: 5.0
        Shortest time between two attempts to write after a write error [s].
    """

    def __init__(self, path: str | os.PathLike, *, fsync_interval_s: float = 1.0,
                 max_bytes: int = MAX_LOG_BYTES, retry_s: float = 5.0) -> None:
        self.path = Path(path)
        self.fsync_interval_s = fsync_interval_s
        self.max_bytes = int(max_bytes)
        self.retry_s = retry_s
        self.errors = 0
        self.rotations = 0
        self.cut_lines_terminated = 0
        self._warned = False
        self._closed = False
        self._retry_at = 0.0
        self._fh = None
        self._size = 0
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._open()
        except OSError as err:
            raise WriteError(f"Cannot open log {str(self.path)!r}: "
                             f"{err.strerror or err}.") from err
        self._last_sync = time.monotonic()

    def _open(self) -> None:
        fh = open(self.path, "ab")
        try:
            size = fh.seek(0, os.SEEK_END)
            if size > 0:
                with open(self.path, "rb") as rd:
                    rd.seek(size - 1)
                    last = rd.read(1)
                if last != b"\n":           # a cut last line: terminate it first
                    fh.write(b"\n")
                    fh.flush()
                    size += 1
                    self.cut_lines_terminated += 1
        except BaseException:
            fh.close()
            raise
        self._fh, self._size = fh, size

    def _fail(self, err: OSError) -> None:
        self.errors += 1
        if not self._warned:
            self._warned = True
            logger.warning("cannot write %s (%s): going on without it (decisions still on "
                           "stdout); retrying every %g s", self.path, err.strerror or err,
                           self.retry_s)
        if self._fh is not None:
            try:
                self._fh.close()
            except OSError:
                pass
            self._fh = None
        self._retry_at = time.monotonic() + self.retry_s

    def _rotate(self) -> None:
        self._fh.close()
        self._fh = None
        os.replace(self.path, self.path.with_name(self.path.name + ".1"))
        self.rotations += 1
        self._open()
        rec = to_json_line({"type": "rotated", "previous": self.path.name + ".1",
                            "max_bytes": self.max_bytes}) + "\n"
        self._fh.write(rec.encode("utf-8"))
        self._size += len(rec)

    def write_line(self, line: str) -> None:
        """Append one already-serialised line; I/O errors are counted, not raised (the
        loop must keep running)."""
        if self._closed:
            return
        data = (line + "\n").encode("utf-8")
        try:
            if self._fh is None:
                if time.monotonic() < self._retry_at:
                    self.errors += 1
                    return
                self._open()
                self._warned = False
            if self._size and self._size + len(data) > self.max_bytes:
                self._rotate()
            self._fh.write(data)
            self._fh.flush()
            self._size += len(data)
            now = time.monotonic()
            if now - self._last_sync >= self.fsync_interval_s:
                os.fsync(self._fh.fileno())
                self._last_sync = now
        except OSError as err:
            self._fail(err)

    def write(self, obj: dict[str, Any]) -> str:
        """Serialise ``obj`` and append it; return the line."""
        line = to_json_line(obj)
        self.write_line(line)
        return line

    def close(self) -> None:
        """Flush, fsync and close."""
        self._closed = True
        if self._fh is None:
            return
        try:
            self._fh.flush()
            os.fsync(self._fh.fileno())
        except OSError:
            self.errors += 1
        finally:
            try:
                self._fh.close()
            except OSError:
                self.errors += 1
            self._fh = None
