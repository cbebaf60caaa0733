"""Job scripts of a sweep directory: a Slurm job array and a plain local runner.

``OUT/submit.sbatch`` (one array task per manifest row; task ``n`` runs the case on data row
``n`` of ``OUT/manifest.csv``) and ``OUT/run_local.sh`` (every case in manifest order, or the
case ids given as arguments). Both

* skip a case whose ``d3hsp``, ``messag`` or ``mes0000`` already says
  ``N o r m a l    t e r m i n a t i o n`` (and, when a custom command is used, whose
  ``embedded_result.json`` has ``"status": "normal"``), so a resubmission reruns only the rest;
  ``PARAFSI_FORCE=1`` reruns everything;
* run LS-DYNA inside the case directory with the command line of ``solver.parallel``
  (:func:`solver_command`: mpp ``srun $SOLVER memory= memory2=``, hybrid ``... ncpu=-N``
  with OMP_NUM_THREADS, smp ``$SOLVER ncpu=N memory=`` without a launcher), the solver
  being ``$LSDYNA`` or else ``[solver] executable``, with a clear message when neither is
  set;
* restart a case that stopped without an error (wall time, node failure) from its latest
  ``d3dumpNN`` (``r=d3dumpNN``); a case that ended in an error, or ``PARAFSI_FORCE=1``,
  starts again at t = 0;
* hold no absolute path: ``run_local.sh`` finds its folder from its own location and
  ``submit.sbatch`` uses the folder it is submitted from, so a copied folder runs as is;
* run ``$PARAFSI_SOLVER_CMD <case dir>`` instead when that variable is set (for example
  ``parafsi solve --backend embedded``); :func:`write_job_scripts` ``command=`` makes such a
  command the default.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .._io import atomic_write_text

__all__ = ["ERROR_TERMINATION", "NORMAL_TERMINATION", "RUN_LOCAL", "SUBMIT_SBATCH",
           "JobScripts", "render_run_local", "render_submit_sbatch", "solver_command",
           "write_job_scripts"]

#: File names of the scripts in a sweep directory.
SUBMIT_SBATCH = "submit.sbatch"
RUN_LOCAL = "run_local.sh"
#: What LS-DYNA writes to d3hsp/messag at a normal end.
NORMAL_TERMINATION = "N o r m a l    t e r m i n a t i o n"
#: Slurm log folder inside the sweep directory (Slurm does not create it).
LOG_DIR = "logs"


@dataclass(frozen=True, slots=True)
class JobScripts:
    """Paths of the written scripts.

    Attributes
    ----------
    submit_sbatch : Path
        The Slurm job-array script, ``<sweep dir>/submit.sbatch``.
    run_local : Path
        The sequential local runner, ``<sweep dir>/run_local.sh``.
    """

    submit_sbatch: Path
    run_local: Path


#: What LS-DYNA writes to d3hsp/messag at an error end.
ERROR_TERMINATION = "E r r o r   t e r m i n a t i o n"


def _functions(*, solver_default: str, command: str | None) -> str:
    """Shell functions shared by both scripts: finished(), skip(), latest_dump(),
    error_end() and solve()."""
    cmd_default = "" if command is None else command
    return f'''# --- shared by submit.sbatch and run_local.sh ------------------------------------
PARAFSI_SOLVER_CMD="${{PARAFSI_SOLVER_CMD-{_dq(cmd_default)}}}"
SOLVER="${{LSDYNA:-{_dq(solver_default)}}}"

finished() {{  # $1 = case directory; true when its last run ended normally
  local d=$1 f
  for f in "$d/d3hsp" "$d/messag" "$d/mes0000"; do
    if [ -f "$f" ] && grep -q "{NORMAL_TERMINATION}" "$f"; then return 0; fi
  done
  if [ -n "$PARAFSI_SOLVER_CMD" ] && [ -f "$d/embedded_result.json" ] \\
      && grep -Eq '"status": *"normal"' "$d/embedded_result.json"; then
    return 0
  fi
  return 1
}}

skip() {{  # $1 = case directory; true when it need not run (PARAFSI_FORCE=1 reruns all)
  [ "${{PARAFSI_FORCE:-0}}" != 1 ] && finished "$1"
}}

error_end() {{  # $1 = case directory; true when its last run stopped with an error
  local d=$1 f
  for f in "$d/d3hsp" "$d/messag" "$d/mes0000"; do
    if [ -f "$f" ] && grep -q "{ERROR_TERMINATION}" "$f"; then return 0; fi
  done
  return 1
}}

latest_dump() {{  # $1 = case directory; prints the newest restart dump (d3dumpNN) or nothing
  local d=$1 f name n best="" bestn=-1
  for f in "$d"/d3dump[0-9][0-9]*; do
    [ -e "$f" ] || continue
    name=${{f##*/}}
    name=${{name%%.*}}            # MPP: d3dump07.0003 (one file per rank) -> d3dump07
    n=${{name#d3dump}}
    case $n in *[!0-9]*|"") continue ;; esac
    n=$((10#$n))
    if [ "$n" -gt "$bestn" ]; then bestn=$n; best=$name; fi
  done
  if [ -n "$best" ]; then echo "$best"; fi
}}

solve() {{  # $1 = case directory, then the LS-DYNA command line without i= / r=
  local d=$1 input=i=main.k dump
  shift
  if [ -n "$PARAFSI_SOLVER_CMD" ]; then
    echo "parafsi: $PARAFSI_SOLVER_CMD $d"
    # word splitting of the command line is intended
    $PARAFSI_SOLVER_CMD "$d"
    return
  fi
  if [ -z "$SOLVER" ]; then
    echo "parafsi: no LS-DYNA executable: set LSDYNA=/path/to/ls-dyna (or [solver]" \\
         "executable in the case file), or PARAFSI_SOLVER_CMD for another backend" >&2
    return 3
  fi
  if [ "${{PARAFSI_FORCE:-0}}" = 1 ]; then
    rm -f "$d"/d3dump[0-9][0-9]*      # a forced rerun starts at t = 0
  else
    dump=$(latest_dump "$d")
    # a run that stopped without an error (wall time, node failure) restarts from its
    # latest dump; one that ended in an error starts again at t = 0
    if [ -n "$dump" ] && ! error_end "$d"; then
      input="r=$dump"
      echo "parafsi: $d did not finish; restarting from $dump"
    fi
  fi
  echo "parafsi: (cd $d && $* $input)"
  (cd "$d" && "$@" "$input")
}}
'''


def _dq(text: str) -> str:
    """Escape ``text`` for a double-quoted shell string."""
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("$", "\\$").replace("`",
                                                                                    "\\`")


def _header(title: str, n_cases: int, name: str) -> str:
    from .. import __version__
    return (f"#!/bin/bash\n# parafsi {__version__}: {title} for the {n_cases} case(s) of "
            f"sweep {name} (one per data row of manifest.csv).")


def solver_command(*, parallel: str, launcher: str, ranks: int, threads: int, memory: str,
                   memory2: str | None) -> tuple[str, dict[str, str]]:
    """The LS-DYNA command line (without ``i=``/``r=``) and environment of one mode.

    Parameters
    ----------
    parallel : {"mpp", "hybrid", "smp"}
        ``mpp``: ``<launcher> $SOLVER memory= [memory2=]`` (the ranks come from the
        launcher; ncpu= is not written, pure MPP ignores it); ``hybrid``: ``<launcher>
        $SOLVER ncpu=-<threads> ...`` with OMP_NUM_THREADS (ranks x threads); ``smp``:
        ``$SOLVER ncpu=<threads> memory=`` (one process, no launcher, no memory2).
    launcher : str
        MPI launcher text (``srun``, ``mpirun -np 4``), used by mpp and hybrid; empty: the
        executable starts as one MPI rank.
    ranks : int
        MPI ranks the launcher starts (recorded for the script header only).
    threads : int
        OpenMP threads per rank (hybrid) or SMP threads (smp).
    memory, memory2 : str
        LS-DYNA memory= and memory2= words; memory2 None is not written.

    Returns
    -------
    command : str
        Shell words, ``"$SOLVER"`` standing for the executable.
    env : dict of str to str
        Variables to export before it (``OMP_NUM_THREADS``).
    """
    mem = [f"memory={memory}"]
    if parallel == "smp":
        return " ".join(['"$SOLVER"', f"ncpu={threads}", *mem]), {
            "OMP_NUM_THREADS": str(threads)}
    if memory2:
        mem.append(f"memory2={memory2}")
    # no launcher: the MPP executable starts as a single rank (MPI singleton start); the
    # number of ranks is the launcher's business, never guessed here
    head = [launcher.strip()] if launcher.strip() else []
    if parallel == "hybrid":
        return " ".join([*head, '"$SOLVER"', f"ncpu=-{threads}", *mem]), {
            "OMP_NUM_THREADS": str(threads)}
    return " ".join([*head, '"$SOLVER"', *mem]), {}


def render_submit_sbatch(cfg, *, n_cases: int, command: str | None = None) -> str:
    """Text of ``submit.sbatch`` for ``n_cases`` manifest rows (settings from ``cfg.hpc``,
    ``cfg.solver``). It holds no path: submitted from the sweep folder (``cd OUT && sbatch
    submit.sbatch``, or ``sbatch --chdir=OUT OUT/submit.sbatch``) it works wherever the
    folder was copied.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        Any case of the sweep: its [hpc] section gives the Slurm settings (job name, nodes,
        tasks, CPUs per task, time, memory, partition, account, launcher, setup line) and
        its [solver] section the executable, parallel mode and memory; ``case.name`` names
        the sweep.
    n_cases : int
        Number of manifest data rows: the job array is ``1-n_cases``.
    command : str, optional
        Default for PARAFSI_SOLVER_CMD (e.g. ``"parafsi solve --backend embedded"``);
        default: None (the script runs LS-DYNA).

    Returns
    -------
    str
        The script text.
    """
    h, sv = cfg.hpc, cfg.solver
    array = f"1-{n_cases}" + (f"%{h.max_concurrent}" if h.max_concurrent else "")
    smp = sv.parallel == "smp"
    threads = h.cpus_per_task
    cmd, env = solver_command(parallel=sv.parallel, launcher=h.launcher, ranks=h.ntasks,
                              threads=threads, memory=sv.memory, memory2=sv.memory2)
    lines = [
        _header("Slurm job array", n_cases, cfg.case.name),
        "#   cd <this folder> && sbatch submit.sbatch   submit (again): finished cases are",
        "#                                              skipped, stopped ones restart",
        "#   sbatch --chdir=DIR DIR/submit.sbatch       the same from anywhere",
        "#   sbatch --array=3,5 submit.sbatch           only some rows",
        "#   PARAFSI_SOLVER_CMD='parafsi solve --backend embedded' sbatch submit.sbatch",
        "#                                      another backend, run as CMD <case dir>",
        f"# LS-DYNA {sv.release}, {sv.parallel}: {_mode_text(sv.parallel, h.ntasks, threads)}",
        f"#SBATCH --job-name={h.job_name or cfg.case.name}",
        f"#SBATCH --array={array}",
        f"#SBATCH --nodes={h.nodes}",
        f"#SBATCH --ntasks={1 if smp else h.ntasks}",
        *([f"#SBATCH --cpus-per-task={threads}"] if sv.parallel != "mpp" else []),
        f"#SBATCH --time={h.time_limit}",
        f"#SBATCH --mem={h.memory}",
        f"#SBATCH --partition={h.partition}",
        *([f"#SBATCH --account={h.account}"] if h.account else []),
        f"#SBATCH --output={LOG_DIR}/%x_%A_%a.out",
        "#SBATCH --export=ALL",
        "set -uo pipefail",
        "",
        _functions(solver_default=sv.executable or "", command=command),
        "# --- this array task ------------------------------------------------------------------",
        'SWEEP_DIR="${PARAFSI_SWEEP_DIR:-$(pwd)}"',
        'MANIFEST="$SWEEP_DIR/manifest.csv"',
        'if [ ! -f "$MANIFEST" ]; then',
        '  echo "parafsi: no manifest.csv in $SWEEP_DIR: submit from the sweep folder (cd' \
        ' DIR && sbatch submit.sbatch, or sbatch --chdir=DIR DIR/submit.sbatch)" >&2',
        "  exit 2",
        "fi",
        'TASK="${SLURM_ARRAY_TASK_ID:?submit with sbatch (a job array); run_local.sh runs '
        'locally}"',
        "CASE_REL=$(awk -F, -v n=\"$TASK\" 'NR == n + 1 { print $2; exit }' \"$MANIFEST\")",
        'if [ -z "$CASE_REL" ]; then',
        '  echo "parafsi: manifest $MANIFEST has no data row $TASK" >&2',
        "  exit 2",
        "fi",
        'CASE_DIR="$SWEEP_DIR/$CASE_REL"',
        'if skip "$CASE_DIR"; then',
        '  echo "parafsi: $CASE_REL already ended normally; skipped (PARAFSI_FORCE=1 reruns)"',
        "  exit 0",
        "fi",
        *([h.setup] if h.setup else []),
        *[f"export {k}={v}" for k, v in env.items()],
        f'solve "$CASE_DIR" {cmd}',
        "rc=$?",
        'if finished "$CASE_DIR"; then',
        '  echo "parafsi: $CASE_REL ended normally"',
        "  exit 0",
        "fi",
        'echo "parafsi: $CASE_REL did not end normally (solver exit code $rc)" >&2',
        'exit $(( rc == 0 ? 1 : rc ))',
        "",
    ]
    return "\n".join(lines)


def _mode_text(parallel: str, ranks: int, threads: int) -> str:
    if parallel == "smp":
        return f"one process with {threads} thread(s)"
    if parallel == "hybrid":
        return f"{ranks} MPI rank(s) x {threads} OpenMP thread(s)"
    return f"{ranks} MPI rank(s)"


def render_run_local(cfg, *, n_cases: int, command: str | None = None) -> str:
    """Text of ``run_local.sh`` (settings from ``cfg.solver``); it finds its sweep folder
    from its own location, so it runs wherever the folder was copied.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        Any case of the sweep: its [solver] section gives the executable, parallel mode,
        launcher, CPU count (ranks, or SMP threads), threads per rank and memory;
        ``case.name`` names the sweep.
    n_cases : int
        Number of manifest data rows (recorded in the script header).
    command : str, optional
        Default for PARAFSI_SOLVER_CMD (e.g. ``"parafsi solve --backend embedded"``);
        default: None (the script runs LS-DYNA).

    Returns
    -------
    str
        The script text.
    """
    sv = cfg.solver
    threads = sv.ncpu if sv.parallel == "smp" else sv.threads
    cmd, env = solver_command(parallel=sv.parallel, launcher=sv.launcher or "",
                              ranks=sv.ncpu, threads=threads, memory=sv.memory,
                              memory2=sv.memory2)
    lines = [
        _header("sequential local runner", n_cases, cfg.case.name),
        "#   ./run_local.sh              every unfinished case, in manifest order",
        "#   ./run_local.sh CASE_ID ...  only these cases",
        "#   PARAFSI_SOLVER_CMD='parafsi solve --backend embedded' ./run_local.sh",
        "# A case that stopped without an error restarts from its latest d3dump.",
        "# Exit code: 0 when every case ended normally (or was already finished), else 1.",
        f"# LS-DYNA {sv.release}, {sv.parallel}: {_mode_text(sv.parallel, sv.ncpu, threads)}",
        "set -uo pipefail",
        "",
        _functions(solver_default=sv.executable or "", command=command),
        "# --- all cases ----------------------------------------------------------------------",
        'SWEEP_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"',
        'MANIFEST="$SWEEP_DIR/manifest.csv"',
        *[f"export {k}={v}" for k, v in env.items()],
        "mapfile -t ROWS < <(tail -n +2 \"$MANIFEST\" | cut -d, -f1,2)",
        "failed=0",
        'for row in "${ROWS[@]}"; do',
        '  case_id=${row%%,*}',
        '  rel=${row#*,}',
        '  if [ $# -gt 0 ] && [[ " $* " != *" $case_id "* ]]; then continue; fi',
        '  if skip "$SWEEP_DIR/$rel"; then',
        '    echo "parafsi: $case_id already ended normally; skipped"',
        "    continue",
        "  fi",
        f'  if ! solve "$SWEEP_DIR/$rel" {cmd} || ! finished "$SWEEP_DIR/$rel"; then',
        '    echo "parafsi: $case_id did not end normally" >&2',
        "    failed=$((failed + 1))",
        "  fi",
        "done",
        'if [ "$failed" -gt 0 ]; then',
        '  echo "parafsi: $failed case(s) did not end normally" >&2',
        "  exit 1",
        "fi",
        "",
    ]
    return "\n".join(lines)


def write_job_scripts(cfg, sweep_dir: str | os.PathLike, *, n_cases: int,
                      command: str | None = None) -> JobScripts:
    """Write ``submit.sbatch`` and ``run_local.sh`` (executable) into ``sweep_dir``.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        Any case of the sweep (its [hpc] and [solver] sections are used).
    sweep_dir : path
        The sweep directory holding manifest.csv.
    n_cases : int
        Number of manifest rows (array size).
    command : str, optional
        Default for PARAFSI_SOLVER_CMD (e.g. ``"parafsi solve --backend embedded"``); by
        default the scripts run LS-DYNA.
    """
    d = Path(sweep_dir)
    (d / LOG_DIR).mkdir(parents=True, exist_ok=True)
    sb = atomic_write_text(d / SUBMIT_SBATCH, render_submit_sbatch(
        cfg, n_cases=n_cases, command=command))
    rl = atomic_write_text(d / RUN_LOCAL, render_run_local(cfg, n_cases=n_cases,
                                                           command=command))
    for p in (sb, rl):
        p.chmod(0o755)
    return JobScripts(submit_sbatch=sb, run_local=rl)
