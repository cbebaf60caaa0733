"""Job scripts: restart from the latest dump, the three parallel modes, relocatable folders,
byte-identical trees, bash -n and shellcheck."""

from __future__ import annotations

import filecmp
import os
import shutil
import stat
import subprocess
import textwrap

import pytest

from parafsi.config import load_sweep
from parafsi.lsdyna_decks.jobs import (
    ERROR_TERMINATION,
    NORMAL_TERMINATION,
    render_run_local,
    render_submit_sbatch,
)
from parafsi.lsdyna_decks.sweep import write_sweep

from .conftest import tiny_case

BASH = shutil.which("bash")
SHELLCHECK = shutil.which("shellcheck")
pytestmark = pytest.mark.skipif(BASH is None, reason="needs bash")

CASE_TOML = textwrap.dedent("""
    [case]
    name = "jb"
    [mesh]
    canopy_element_size_m = 0.25
    [air_box]
    core_cell_size_m = 0.5
    max_cell_size_m = 1.0
    [solver]
    parallel = "smp"
    ncpu = 3
    [sweep.flow]
    speed_m_s = [20.0, 30.0]
""")

#: A fake LS-DYNA that runs out of "wall time" on its first attempt: with i=main.k it writes
#: restart dumps (one file per rank, as MPP does) and stops without a termination message;
#: with r=<dump> it ends normally. Every call is logged.
FAKE_DYNA = textwrap.dedent(f"""\
    #!/bin/bash
    echo "$*" >> calls.log
    case " $* " in
      *" i=main.k "*)
        [ -f main.k ] || exit 7
        echo "args: $*" > d3hsp
        for n in 01 02; do : > "d3dump$n.0000"; : > "d3dump$n.0001"; done
        exit 137 ;;
      *" r=d3dump"*)
        echo "restart args: $*" >> d3hsp
        echo " {NORMAL_TERMINATION}" >> d3hsp ;;
    esac
""")


def _exe(path, text):
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


def _run(script, cwd, env=None, args=()):
    full = {k: v for k, v in os.environ.items() if k not in
            ("LSDYNA", "PARAFSI_SOLVER_CMD", "PARAFSI_FORCE", "SLURM_ARRAY_TASK_ID",
             "PARAFSI_SWEEP_DIR")}
    full.update(env or {})
    return subprocess.run([BASH, str(script), *args], cwd=cwd, env=full,
                          capture_output=True, text=True, timeout=60)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("jobs")
    (root / "case.toml").write_text(CASE_TOML)
    out = root / "out"
    result = write_sweep(load_sweep(root / "case.toml"), out)
    return root, out, result


def test_restart_from_the_latest_dump_after_running_out_of_wall_time(folder, tmp_path):
    _, out, result = folder
    work = tmp_path / "copy"
    shutil.copytree(out, work)
    dyna = _exe(tmp_path / "fake_dyna", FAKE_DYNA)
    env = {"LSDYNA": str(dyna)}
    first = _run(work / "run_local.sh", tmp_path, env)
    assert first.returncode == 1                          # both stopped early
    case = work / result.cases[0].case_id
    assert (case / "calls.log").read_text().splitlines() == [
        "ncpu=3 memory=200m i=main.k"]
    second = _run(work / "run_local.sh", tmp_path, env)
    assert second.returncode == 0, second.stderr
    assert "restarting from d3dump02" in second.stdout
    # the newest dump (02, not 01; the MPP rank suffix stripped), same command line
    assert (case / "calls.log").read_text().splitlines() == [
        "ncpu=3 memory=200m i=main.k", "ncpu=3 memory=200m r=d3dump02"]
    third = _run(work / "run_local.sh", tmp_path, env)
    assert third.stdout.count("already ended normally; skipped") == 2
    # an error termination is not restarted (it would repeat): it starts again at t = 0
    (case / "d3hsp").write_text(f" {ERROR_TERMINATION}\n")
    _run(work / "run_local.sh", tmp_path, env, args=(result.cases[0].case_id,))
    assert (case / "calls.log").read_text().splitlines()[-1] == "ncpu=3 memory=200m i=main.k"
    # PARAFSI_FORCE=1 removes the dumps and starts at t = 0
    (case / "d3hsp").unlink()
    _run(work / "run_local.sh", tmp_path, {**env, "PARAFSI_FORCE": "1"},
         args=(result.cases[0].case_id,))
    assert (case / "calls.log").read_text().splitlines()[-1] == "ncpu=3 memory=200m i=main.k"


def test_array_task_restarts_too(folder, tmp_path):
    _, out, result = folder
    work = tmp_path / "copy"
    shutil.copytree(out, work)
    dyna = _exe(tmp_path / "fake_dyna", FAKE_DYNA)
    env = {"LSDYNA": str(dyna), "SLURM_ARRAY_TASK_ID": "2"}
    assert _run(work / "submit.sbatch", work, env).returncode != 0
    r = _run(work / "submit.sbatch", work, env)
    assert r.returncode == 0, r.stderr
    calls = (work / result.cases[1].case_id / "calls.log").read_text().splitlines()
    assert calls == ["ncpu=1 memory=200m i=main.k", "ncpu=1 memory=200m r=d3dump02"]
    # submitted from a folder without manifest.csv: a clear message, nothing run
    r = _run(work / "submit.sbatch", tmp_path, env)
    assert r.returncode == 2 and "submit from the sweep folder" in r.stderr


@pytest.mark.parametrize(("parallel", "want_sbatch", "want_local", "env"), [
    ("mpp", ['srun "$SOLVER" memory=300m memory2=80m'],
     ['mpirun -np 4 "$SOLVER" memory=300m memory2=80m'], None),
    ("hybrid", ['srun "$SOLVER" ncpu=-8 memory=300m memory2=80m'],
     ['mpirun -np 4 "$SOLVER" ncpu=-2 memory=300m memory2=80m'], "OMP_NUM_THREADS"),
    ("smp", ['"$SOLVER" ncpu=8 memory=300m'], ['"$SOLVER" ncpu=4 memory=300m'],
     "OMP_NUM_THREADS"),
])
def test_parallel_modes_give_their_command_lines(parallel, want_sbatch, want_local, env):
    cfg = tiny_case(solver__parallel=parallel, solver__memory="300m",
                    solver__memory2="80m", solver__ncpu=4, solver__threads=2,
                    solver__launcher="mpirun -np 4", hpc__cpus_per_task=8, hpc__ntasks=16)
    sb = render_submit_sbatch(cfg, n_cases=2)
    rl = render_run_local(cfg, n_cases=2)
    solve_sb = [ln for ln in sb.splitlines() if ln.startswith('solve "$CASE_DIR"')]
    solve_rl = [ln.strip() for ln in rl.splitlines() if "if ! solve " in ln]
    assert solve_sb == ['solve "$CASE_DIR" ' + w for w in want_sbatch]
    assert solve_rl == [f'if ! solve "$SWEEP_DIR/$rel" {w} || ! finished "$SWEEP_DIR/$rel"; '
                        "then" for w in want_local]
    lines = sb.splitlines()
    if parallel == "smp":
        # one process: one task, its threads, no MPI fan-out
        assert "#SBATCH --ntasks=1" in lines and "#SBATCH --cpus-per-task=8" in lines
        assert "srun" not in solve_sb[0] and "memory2" not in solve_sb[0]
        assert "export OMP_NUM_THREADS=8" in lines
    elif parallel == "hybrid":
        assert "#SBATCH --ntasks=16" in lines and "#SBATCH --cpus-per-task=8" in lines
        assert "export OMP_NUM_THREADS=8" in lines
    else:
        # pure MPP: ranks from srun, no ncpu= (pure MPP ignores it), one CPU per rank
        assert "#SBATCH --ntasks=16" in lines and "ncpu" not in solve_sb[0]
        assert not any(ln.startswith("#SBATCH --cpus-per-task") for ln in lines)
        assert env is None and "OMP_NUM_THREADS" not in sb
    for text in (sb, rl):
        r = subprocess.run([BASH, "-n"], input=text, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    # without a launcher an MPP executable starts as one rank: no guessed mpirun
    plain = render_run_local(tiny_case(solver__parallel=parallel), n_cases=1)
    assert "mpirun" not in plain


def test_no_machine_path_and_byte_identical_trees(tmp_path):
    (tmp_path / "case.toml").write_text(CASE_TOML)
    sweep = load_sweep(tmp_path / "case.toml")
    a, b = tmp_path / "first" / "decks", tmp_path / "second_folder"
    write_sweep(sweep, a)
    write_sweep(sweep, b)
    names_a = sorted(p.relative_to(a).as_posix() for p in a.rglob("*"))
    names_b = sorted(p.relative_to(b).as_posix() for p in b.rglob("*"))
    assert names_a == names_b and "logs" in names_a
    for rel in names_a:
        pa, pb = a / rel, b / rel
        if pa.is_file():
            assert filecmp.cmp(pa, pb, shallow=False), rel
            text = pa.read_bytes()
            for path in (tmp_path, a, b):
                assert str(path).encode() not in text, rel


def test_moved_folder_still_runs(tmp_path):
    (tmp_path / "case.toml").write_text(CASE_TOML)
    out = tmp_path / "written_here"
    write_sweep(load_sweep(tmp_path / "case.toml"), out)
    moved = tmp_path / "elsewhere" / "on" / "the_cluster"
    moved.parent.mkdir(parents=True)
    shutil.move(str(out), str(moved))
    assert not out.exists()
    dyna = _exe(tmp_path / "fake_dyna", FAKE_DYNA)
    # run from an unrelated working directory, twice (stop early, then restart)
    _run(moved / "run_local.sh", tmp_path, {"LSDYNA": str(dyna)})
    r = _run(moved / "run_local.sh", tmp_path, {"LSDYNA": str(dyna)})
    assert r.returncode == 0, r.stderr
    for case in sorted(p for p in moved.iterdir() if (p / "main.k").is_file()):
        assert NORMAL_TERMINATION in (case / "d3hsp").read_text()


@pytest.mark.skipif(SHELLCHECK is None,
                    reason="shellcheck is not installed (apt-get install -y shellcheck; "
                           "the Makefile's system-packages step installs it)")
@pytest.mark.parametrize("parallel", ["mpp", "hybrid", "smp"])
def test_scripts_are_shellcheck_clean(tmp_path, parallel):
    cfg = tiny_case(solver__parallel=parallel, solver__memory2="80m", hpc__setup="true",
                    hpc__account="proj")
    for name, text in (("submit.sbatch", render_submit_sbatch(cfg, n_cases=3)),
                       ("run_local.sh", render_run_local(cfg, n_cases=3,
                                                         command="parafsi solve"))):
        path = tmp_path / name
        path.write_text(text)
        r = subprocess.run([SHELLCHECK, "-s", "bash", str(path)], capture_output=True,
                           text=True)
        assert r.returncode == 0, f"{name}:\n{r.stdout}"
