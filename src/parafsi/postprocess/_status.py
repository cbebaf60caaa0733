"""Termination status of an LS-DYNA run from d3hsp, messag (mesNNNN) and captured stdout.

Rules (../shared/reference/lsdyna_results_formats.md section 14), in this order:

1. a spaced ``E r r o r   t e r m i n a t i o n`` banner (spacing and case vary) -> ``error``,
   with every ``*** Error ...`` block printed above it as the message, first cause first
   (a closing "input phase completed with N fatal errors" never hides the cause); a user
   stop (``*** termination due to sense switch: stop ***``) without an error block is
   ``incomplete`` with "stopped by the user" (the states up to the stop are valid);
2. a ``N o r m a l    t e r m i n a t i o n`` banner -> ``normal`` (the exit code is never
   trusted);
3. a log without either banner -> ``incomplete`` (killed, wall time, disk full): the message
   compares the last cycle line ``<cycle> t <time> dt ...`` with the termination time echoed
   in d3hsp (``termination time....... <endtim>``);
4. no log at all -> ``unknown``.

Files are read line by line (a d3hsp can be tens of MB).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from .._exceptions import ReadError
from ._numbers import NUMBER_PATTERN, to_float

__all__ = ["STATUSES", "TerminationStatus", "log_files", "read_status"]

#: Run statuses of DESIGN contract 4.
STATUSES = ("normal", "error", "incomplete", "unknown")


def _banner(first: str, second: str) -> re.Pattern[str]:
    # The solver prints the banner with its letters spaced ("E r r o r   t e r m i n a t i o n",
    # 3 or 4 blanks between the words depending on the version). The plain phrase counts only
    # when a line starts with it: d3hsp echoes options such as "(error termination if ...)".
    spaced = r"\s".join(re.escape(c) for c in first) + r"\s{2,}" + r"\s".join(
        re.escape(c) for c in second)
    return re.compile(rf"{spaced}|^\s*{first}\s+{second}\b(?!\s+(if|for|of)\b)", re.I)


_NORMAL = _banner("normal", "termination")
_ERROR = _banner("error", "termination")
_ERROR_LINE = re.compile(r"\*\*\*\s*(error|fatal)\b", re.I)
_WARNING_LINE = re.compile(r"\*\*\*\s*warning\b", re.I)
_CYCLE = re.compile(rf"^\s*(?P<cycle>\d+)\s+t\s+(?P<t>{NUMBER_PATTERN})\s+dt\s+{NUMBER_PATTERN}")
_ENDTIM = re.compile(rf"^\s*termination time\s*\.{{3,}}\s*(?P<t>{NUMBER_PATTERN})", re.I)
_PROBLEM_TIME = re.compile(rf"^\s*problem time\s*=\s*(?P<t>{NUMBER_PATTERN})", re.I)
_PROBLEM_CYCLE = re.compile(r"^\s*problem cycle\s*=\s*(?P<c>\d+)", re.I)
_VERSION = re.compile(r"\|\s*Version\s*:\s*(?P<v>.*?)\s*(?:Date\b|\|)", re.I)
_REVISION = re.compile(r"\|\s*Revision\s*:\s*(?P<v>.*?)\s*(?:Time\b|\|)", re.I)
_USER_STOP = re.compile(r"termination\s+due\s+to\s+sense\s+switch\s*:?\s*(?P<what>[\w.]*)",
                        re.I)
_PRECISION = re.compile(r"\|\s*Precision\s*:\s*(?P<p>.*?)\s*\|", re.I)
_STDOUT_NAMES = re.compile(r"^(d3hsp|messag|mes\d{4}|stdout|lsrun\.out\.txt|.*\.log|"
                           r"(?!status\.out$).*\.out)$", re.I)


@dataclass(frozen=True, kw_only=True, slots=True)
class TerminationStatus:
    """How a run ended.

    Parameters
    ----------
    status : str
        ``normal``, ``error``, ``incomplete`` or ``unknown``.
    message : str
        The solver's own text for an error, else a short statement of what was found.
    files : tuple of Path
        Logs read.
    termination_time : float or None
        ENDTIM echoed in d3hsp [model time units].
    last_time : float or None
        Time of the last cycle line or ``Problem time`` [model time units].
    last_cycle : int or None
        Last cycle number printed.
    version, precision : str
        Solver build and precision from the banner box.
    n_warnings : int
        Number of ``*** Warning`` lines.
    """

    status: str
    message: str
    files: tuple[Path, ...] = ()
    termination_time: float | None = None
    last_time: float | None = None
    last_cycle: int | None = None
    version: str = ""
    precision: str = ""
    n_warnings: int = 0


def log_files(directory: str | os.PathLike) -> list[Path]:
    """d3hsp, messag/mesNNNN and stdout captures of a run directory."""
    d = Path(directory)
    return sorted(p for p in d.iterdir() if p.is_file() and _STDOUT_NAMES.match(p.name))


def _scan(path: Path) -> dict:
    info: dict = {"normal": False, "error": False, "error_text": [], "endtim": None,
                  "last_time": None, "last_cycle": None, "version": "", "revision": "",
                  "precision": "", "warnings": 0, "reached": False, "user_stop": ""}
    block: list[str] = []
    in_block = False
    try:
        fh = open(path, encoding="latin-1", errors="replace")
    except OSError as err:
        raise ReadError(f"Cannot read {str(path)!r}: {err.strerror or err}.") from err
    with fh:
        for raw in fh:
            line = raw.rstrip("\r\n")
            if in_block:
                if line.strip() and (line.startswith(" ") or line.startswith("\t")) \
                        and not _CYCLE.match(line) and not _ERROR.search(line):
                    block.append(" ".join(line.split()))
                    continue
                in_block = False
            if _ERROR_LINE.search(line):
                # every error block is kept, in file order: the first is usually the cause,
                # the last a generic "input phase completed with N fatal errors"
                block = [" ".join(line.split())]
                in_block = True
                info["error_text"].append(block)
                continue
            m = _USER_STOP.search(line)
            if m:
                info["user_stop"] = m.group("what") or "stop"
                continue
            if _ERROR.search(line):
                info["error"] = True
                continue
            if _NORMAL.search(line):
                info["normal"] = True
                continue
            if "termination time reached" in line.lower():
                info["reached"] = True
            if _WARNING_LINE.search(line):
                info["warnings"] += 1
            m = _CYCLE.match(line)
            if m:
                info["last_cycle"] = int(m.group("cycle"))
                info["last_time"] = to_float(m.group("t"))
                continue
            m = _ENDTIM.match(line)
            if m and info["endtim"] is None:
                info["endtim"] = to_float(m.group("t"))
                continue
            m = _PROBLEM_TIME.match(line)
            if m:
                info["last_time"] = to_float(m.group("t"))
                continue
            m = _PROBLEM_CYCLE.match(line)
            if m:
                info["last_cycle"] = int(m.group("c"))
                continue
            if not info["version"]:
                m = _VERSION.search(line)
                if m:
                    info["version"] = m.group("v")
            if not info["revision"]:
                m = _REVISION.search(line)
                if m:
                    info["revision"] = m.group("v")
            if not info["precision"]:
                m = _PRECISION.search(line)
                if m:
                    info["precision"] = m.group("p")
    return info


def read_status(paths: str | os.PathLike | list[Path], *,
                termination_time: float | None = None) -> TerminationStatus:
    """Termination status from a run directory or a list of log files.

    Parameters
    ----------
    paths : path-like or list of Path
        A run directory (its logs are found by name) or the log files.
    termination_time : float, optional
        ENDTIM to compare with when d3hsp does not echo it [model time units].

    Returns
    -------
    TerminationStatus
    """
    if isinstance(paths, (str, os.PathLike)):
        p = Path(paths)
        files = log_files(p) if p.is_dir() else [p]
    else:
        files = [Path(x) for x in paths]
    if not files:
        return TerminationStatus(status="unknown",
                                 message="no d3hsp, messag or stdout log in the run directory")
    infos = [(f, _scan(f)) for f in files]
    endtim = next((i["endtim"] for _, i in infos if i["endtim"] is not None), termination_time)
    last_time = max((i["last_time"] for _, i in infos if i["last_time"] is not None),
                    default=None)
    last_cycle = max((i["last_cycle"] for _, i in infos if i["last_cycle"] is not None),
                     default=None)
    version = next((i["version"] for _, i in infos if i["version"]), "")
    revision = next((i["revision"] for _, i in infos if i["revision"]), "")
    # R13 and later print only the major release on the Version line ("smp d R13") and
    # the full build on a separate Revision line
    if revision and revision not in version and not re.search(r"R\d+\.\d", version):
        version = f"{version} (revision {revision})" if version else revision
    precision = next((i["precision"] for _, i in infos if i["precision"]), "")
    warnings_n = max((i["warnings"] for _, i in infos), default=0)
    common = dict(files=tuple(files), termination_time=endtim, last_time=last_time,
                  last_cycle=last_cycle, version=version, precision=precision,
                  n_warnings=warnings_n)
    errors = [(f, i) for f, i in infos if i["error"]]
    when = f"t = {last_time:g}" if last_time is not None else "an unknown time"
    stop = next((i["user_stop"] for _, i in infos if i["user_stop"]), "")
    if stop and not any(i["error_text"] for _, i in infos):
        of = f" of the termination time {endtim:g}" if endtim is not None else ""
        cyc = f"cycle {last_cycle}, " if last_cycle is not None else ""
        return TerminationStatus(
            status="incomplete", message=f"stopped by the user (sense switch {stop!r}) at "
                                         f"{cyc}{when}{of}", **common)
    if errors:
        f, i = next(((f, i) for f, i in errors if i["error_text"]), errors[0])
        blocks = [" ".join(b) for b in i["error_text"]]
        text = "; ".join(dict.fromkeys(blocks)) or "error termination banner without an error text"
        where = f" (cycle {last_cycle}, t = {last_time:g})" if last_time is not None else ""
        return TerminationStatus(status="error", message=f"{f.name}: {text}{where}", **common)
    if any(i["normal"] for _, i in infos):
        if endtim is not None and last_time is not None and last_time < endtim * (1 - 1e-6):
            msg = (f"normal termination at {when}, before the termination time {endtim:g} "
                   "(another termination criterion stopped the run)")
        else:
            msg = f"normal termination at {when}" + (
                f" (termination time {endtim:g} reached)" if endtim is not None else "")
        return TerminationStatus(status="normal", message=msg, **common)
    if endtim is not None and last_time is not None:
        msg = (f"no termination banner: last cycle {last_cycle} at t = {last_time:g} of the "
               f"termination time {endtim:g} ({100 * last_time / endtim:.1f} %); the run was "
               "killed or is still running")
    else:
        msg = (f"no termination banner in {', '.join(f.name for f in files)}; last output at "
               f"{when}; the run was killed or is still running")
    return TerminationStatus(status="incomplete", message=msg, **common)
