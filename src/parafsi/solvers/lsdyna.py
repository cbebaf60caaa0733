"""Run the real LS-DYNA solver in each case directory (backend ``lsdyna``).

Each case runs with the command line of ``[solver] parallel`` that the sweep's
``run_local.sh`` uses (:func:`parafsi.lsdyna_decks.jobs.solver_command`: mpp ``<launcher>
<solver> memory= [memory2=]``, hybrid ``... ncpu=-<threads>`` with OMP_NUM_THREADS, smp
``<solver> ncpu=<ncpu> memory=``) and ``i=main.k``, inside its directory, with stdout and
stderr captured in ``lsdyna.log``. The solver is, in this order: the ``solver`` option
(CLI ``--solver``), the ``LSDYNA`` environment variable, ``[solver] executable`` of the case
(the order of the job scripts, where ``$LSDYNA`` wins too); ``ncpu``, ``memory`` and
``launcher`` come from ``[solver]``.

LS-DYNA's exit code is not reliable (it may return 0 after an error termination), so the
outcome is read from the text: the ``N o r m a l    t e r m i n a t i o n`` banner in the
log, d3hsp or messag means ``normal``; anything else is ``error`` with the solver's own
lines. The post-processor classifies the run again from the same files.
"""

from __future__ import annotations

import contextlib
import os
import re
import shlex
import shutil
import signal
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

from .._exceptions import ParafsiError, ParameterError
from ..config import read_case_json
from ._cases import CaseOutcome, SolveOptions, SolveReport, find_cases
from ._parallel import map_cases
from ._registry import Backend, register_backend

__all__ = ["INPUT_FILE", "LOG_FILE", "SOLVER_ENV", "lsdyna_command", "resolve_solver",
           "run_case", "termination"]

#: Environment variable naming the LS-DYNA executable.
SOLVER_ENV = "LSDYNA"
#: Main input deck of a case directory (written by parafsi.lsdyna_decks).
INPUT_FILE = "main.k"
#: Captured stdout + stderr of the solver.
LOG_FILE = "lsdyna.log"
_SPACED = r"\s*".join
_NORMAL = re.compile(_SPACED("normal") + r"\s+" + _SPACED("termination"), re.I)
_ERROR = re.compile(_SPACED("error") + r"\s+" + _SPACED("termination"), re.I)
_ERROR_LINE = re.compile(r"\*\*\*\s*error", re.I)
#: Grace period between SIGTERM and SIGKILL when a run is stopped (timeout, Ctrl-C) [s].
_KILL_GRACE_S = 10.0
#: Files holding the termination banner besides the captured log.
_STATUS_FILES = ("d3hsp", "messag", "mes0000")


def resolve_solver(*, override: str | None = None, case_executable: str | None = None
                   ) -> tuple[str, str]:
    """The LS-DYNA executable to run and where it was set.

    The first one set of ``override``, ``$LSDYNA`` and ``case_executable`` wins.

    Parameters
    ----------
    override : str, optional
        Executable given by the caller (CLI ``--solver``): a path or a name on ``PATH``.
    case_executable : str, optional
        ``[solver] executable`` of the case: a path or a name on ``PATH``.

    Returns
    -------
    path : str
        Absolute path of the executable.
    origin : str
        ``"--solver"``, ``"$LSDYNA"`` or ``"[solver] executable"``.

    Raises
    ------
    ParameterError
        None is set, or the one set is not an executable file.
    """
    env = os.environ.get(SOLVER_ENV) or None
    for value, origin in ((override, "--solver"), (env, f"${SOLVER_ENV}"),
                          (case_executable, "[solver] executable")):
        if not value:
            continue
        found = shutil.which(value)
        if found is None:
            raise ParameterError(
                f"LS-DYNA executable {value!r} (from {origin}) not found or not executable; "
                f"give the full path of the solver, e.g. export {SOLVER_ENV}=/opt/lsdyna/"
                "lsdyna_smp_d_R13.")
        return str(Path(found).resolve()), origin
    raise ParameterError(
        f"No LS-DYNA solver: set the {SOLVER_ENV} environment variable (export "
        f"{SOLVER_ENV}=/path/to/ls-dyna), [solver] executable in the case file, or pass "
        "--solver PATH; without a licence use --backend embedded.")


def lsdyna_command(solver: str, *, ncpu: int, memory: str, launcher: str | None = None,
                   parallel: str | None = None, threads: int = 1,
                   memory2: str | None = None) -> list[str]:
    """The LS-DYNA argument list with ``i=main.k``.

    Without ``parallel``: ``[launcher...] solver i=main.k ncpu=<ncpu> memory=<memory>``.
    With it: the job scripts' command line of that mode (see the module docstring), so
    ``parafsi solve --backend lsdyna`` and ``run_local.sh`` launch the same way.

    Parameters
    ----------
    solver : str
        LS-DYNA executable (as returned by :func:`resolve_solver`).
    ncpu : int
        CPU count passed as ``ncpu=`` (``[solver] ncpu``).
    memory : str
        Memory passed as ``memory=``, in LS-DYNA words, e.g. ``"200m"`` (``[solver] memory``).
    launcher : str, optional
        Command put in front of the solver, split like a shell would (e.g.
        ``"mpirun -np 4"``; ``[solver] launcher``); default: none (with ``parallel`` mpp or
        hybrid: ``mpirun -np <ncpu>``).
    parallel : {"mpp", "hybrid", "smp"}, optional
        ``[solver] parallel``; default: None (the plain form above).
    threads : int, default: 1
        OpenMP threads per rank for hybrid (``[solver] threads``).
    memory2 : str, optional
        ``memory2=`` words for mpp and hybrid (``[solver] memory2``); default: not written.
    """
    if parallel is None:
        return [*shlex.split(launcher or ""), solver, f"i={INPUT_FILE}", f"ncpu={ncpu}",
                f"memory={memory}"]
    from ..lsdyna_decks.jobs import solver_command

    text, _ = solver_command(parallel=parallel, launcher=launcher or "", ranks=ncpu,
                             threads=ncpu if parallel == "smp" else threads, memory=memory,
                             memory2=memory2)
    return [solver if w == "$SOLVER" else w for w in shlex.split(text)] + [f"i={INPUT_FILE}"]


def termination(directory: str | os.PathLike) -> tuple[str, str]:
    """``(status, message)`` from the log, d3hsp and messag of a finished run.

    ``normal`` when a normal-termination banner is found; otherwise ``error`` with the
    ``*** Error`` lines (or the last log lines when there are none).

    Parameters
    ----------
    directory : path
        The case (run) directory where LS-DYNA ran.
    """
    d = Path(directory)
    texts = []
    for name in (LOG_FILE, *_STATUS_FILES):
        p = d / name
        if p.is_file():
            texts.append((name, p.read_text(encoding="utf-8", errors="replace")))
    for name, text in texts:
        if _NORMAL.search(text):
            return "normal", f"{name}: normal termination"
    for name, text in texts:
        if _ERROR.search(text):
            lines = [ln.strip() for ln in text.splitlines() if _ERROR_LINE.search(ln)]
            return "error", f"{name}: error termination: " + (" | ".join(lines[:3]) or
                                                              "no '*** Error' line")
    tail = " | ".join(ln.strip() for ln in (texts[0][1].splitlines() if texts else [])
                      if ln.strip())[-300:]
    return "error", ("no normal-termination banner in " +
                     ", ".join(n for n, _ in texts or [(LOG_FILE, "")]) +
                     (f"; last output: {tail}" if tail else "; the solver wrote nothing"))


def run_case(directory: str | os.PathLike, solver_override: str | None = None,
             timeout_s: float | None = None) -> CaseOutcome:
    """Run LS-DYNA in one case directory; never raises for a case failure.

    Parameters
    ----------
    directory : path
        The case directory, holding ``case.json`` and ``main.k``; the solver runs in it and
        its output goes to ``lsdyna.log`` there.
    solver_override : str, optional
        LS-DYNA executable that wins over ``$LSDYNA`` and ``[solver] executable`` (see
        :func:`resolve_solver`).
    timeout_s : float, optional
        Wall-time limit of the run [s]; on expiry the solver's process group is stopped
        and the case ends in ``error``. Default: no limit.
    """
    d = Path(directory)
    t0 = time.perf_counter()
    case_id = d.name

    def outcome(status: str, message: str) -> CaseOutcome:
        return CaseOutcome(case_id=case_id, directory=d, status=status, message=message,
                           wall_time_s=time.perf_counter() - t0)

    try:
        cfg, doc = read_case_json(d)
        case_id = str(doc.get("case_id") or cfg.case_id)
        if not (d / INPUT_FILE).is_file():
            return outcome("error", f"no {INPUT_FILE} in {str(d)!r}: write the deck with "
                                    "`parafsi decks` (the embedded backend needs only "
                                    "case.json)")
        solver, _ = resolve_solver(override=solver_override,
                                   case_executable=cfg.solver.executable)
        sv = cfg.solver
        cmd = lsdyna_command(solver, ncpu=sv.ncpu, memory=sv.memory, launcher=sv.launcher,
                             parallel=sv.parallel, threads=sv.threads, memory2=sv.memory2)
        threads = sv.ncpu if sv.parallel == "smp" else sv.threads
        env = None if sv.parallel == "mpp" else {**os.environ,
                                                 "OMP_NUM_THREADS": str(threads)}
    except ParafsiError as err:
        return outcome("error", str(err))
    try:
        with open(d / LOG_FILE, "w", encoding="utf-8") as log:
            log.write(f"parafsi: (cd {shlex.quote(str(d))} && {shlex.join(cmd)})\n")
            log.flush()
            returncode = _run_process_group(cmd, cwd=d, log=log, timeout_s=timeout_s,
                                            env=env)
    except subprocess.TimeoutExpired:
        return outcome("error", f"LS-DYNA killed after the {timeout_s:g} s time limit "
                                f"(see {LOG_FILE})")
    except OSError as err:
        return outcome("error", f"cannot start {cmd[0]!r}: {err.strerror or err}")
    status, message = termination(d)
    return outcome(status, f"{message} (exit code {returncode})")


def _run_process_group(cmd: list[str], *, cwd: Path, log, timeout_s: float | None,
                       env: dict[str, str] | None = None) -> int:
    """Run ``cmd`` in its own process group; on timeout or interrupt end the whole group
    (an MPI launcher's ranks too), SIGTERM first, SIGKILL after a grace period."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=log, stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL, start_new_session=True, env=env)
    try:
        return proc.wait(timeout=timeout_s)
    except BaseException:
        for sig, grace_s in ((signal.SIGTERM, _KILL_GRACE_S), (signal.SIGKILL, None)):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, sig)
            try:
                proc.wait(timeout=grace_s)
                break
            except subprocess.TimeoutExpired:
                continue
        raise


def _run(directory: Path, options: SolveOptions,
         progress: Callable[[int, int], None] | None) -> SolveReport:
    t0 = time.perf_counter()
    cases = find_cases(directory)
    # fail before running anything when no solver is configured at all
    try:
        case_exe = read_case_json(cases[0])[0].solver.executable
    except ParafsiError:
        case_exe = None
    resolve_solver(override=options.solver, case_executable=case_exe)
    jobs = options.jobs or 1
    outcomes = map_cases(run_case, cases, jobs=jobs, progress=progress,
                         args=(options.solver, options.timeout_s))
    return SolveReport(backend="lsdyna", directory=directory, outcomes=tuple(outcomes),
                       wall_time_s=time.perf_counter() - t0, jobs=min(jobs, len(cases)))


register_backend(Backend(name="lsdyna", source="lsdyna", run=_run,
                         description="the LS-DYNA solver, run locally in each case "
                                     f"directory ({SOLVER_ENV} or [solver] executable)"))
