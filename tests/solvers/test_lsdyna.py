"""The lsdyna backend with a fake solver (a tiny shell script), and its error paths."""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

import pytest

from parafsi import ParameterError
from parafsi.solvers import SolveOptions, solve
from parafsi.solvers.lsdyna import lsdyna_command, resolve_solver, termination
from tests.helpers import paper_case
from tests.solvers._helpers import deck_dir

#: A stand-in for LS-DYNA: records its arguments and working directory, then ends the way
#: $FAKE_MODE says (the banners are LS-DYNA's own spacing, lsdyna_results_formats.md 8).
FAKE_SOLVER = """#!/bin/sh
echo "$@" > argv.txt
pwd > cwd.txt
case "${FAKE_MODE:-normal}" in
  normal) echo " N o r m a l    t e r m i n a t i o n                   12/14/26 17:00:00"
          echo "d3hsp of the fake run" > d3hsp ;;
  error)  echo " *** Error 10246 (STR+123)"
          echo "     negative volume in element 42"
          echo " E r r o r   t e r m i n a t i o n" ;;
  silent) echo "     1 t 0.0000E+00 dt 1.00E-06 write d3plot file" ;;
  sleep)  sleep 10 ;;
esac
exit 0
"""


def _script(directory: Path, name: str, text: str) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    p = directory / name
    p.write_text(text)
    p.chmod(p.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return p


@pytest.fixture
def fake_solver(tmp_path, monkeypatch):
    exe = _script(tmp_path / "bin", "fake-dyna", FAKE_SOLVER)
    monkeypatch.setenv("LSDYNA", str(exe))
    return exe


def _deck(root: Path, name: str = "c1", **values) -> Path:
    d = deck_dir(root, paper_case(case__case_id=name, **values))
    (d / "main.k").write_text("*KEYWORD\n*END\n")
    return d


def test_runs_the_solver_in_each_case_directory(tmp_path, fake_solver):
    cases = [_deck(tmp_path / "sweep", f"c{i}") for i in range(2)]
    report = solve(tmp_path / "sweep", backend="lsdyna")
    assert [o.status for o in report.outcomes] == ["normal", "normal"]
    assert report.jobs == 1                         # LS-DYNA cases run one at a time
    for d in cases:
        # the job scripts' command line of solver.parallel = mpp (no launcher: one rank)
        assert (d / "argv.txt").read_text().split() == ["memory=200m", "i=main.k"]
        assert Path((d / "cwd.txt").read_text().strip()).resolve() == d.resolve()
        log = (d / "lsdyna.log").read_text()
        assert log.startswith("parafsi: (cd ") and "N o r m a l" in log
    assert termination(cases[0]) == ("normal", "lsdyna.log: normal termination")


def test_solver_option_wins_over_the_environment(tmp_path, fake_solver, monkeypatch):
    monkeypatch.setenv("LSDYNA", str(tmp_path / "missing-solver"))
    d = _deck(tmp_path)
    report = solve(d, backend="lsdyna", options=SolveOptions(solver=str(fake_solver)))
    assert report.outcomes[0].status == "normal"
    assert resolve_solver(override=str(fake_solver)) == (str(fake_solver.resolve()),
                                                         "--solver")


def test_case_executable_used_without_the_environment(tmp_path, fake_solver, monkeypatch):
    monkeypatch.delenv("LSDYNA")
    d = _deck(tmp_path, solver__executable=str(fake_solver), solver__ncpu=4,
              solver__parallel="smp")
    assert solve(d, backend="lsdyna").outcomes[0].status == "normal"
    assert "ncpu=4" in (d / "argv.txt").read_text()           # smp: ncpu = threads


def test_no_solver_is_an_error_before_anything_runs(tmp_path, monkeypatch):
    monkeypatch.delenv("LSDYNA", raising=False)
    d = _deck(tmp_path)
    with pytest.raises(ParameterError, match=r"No LS-DYNA solver: set the LSDYNA environment "
                                             r"variable.*--backend embedded"):
        solve(d, backend="lsdyna")
    assert not (d / "lsdyna.log").exists()


def test_solver_that_is_not_executable(tmp_path, monkeypatch):
    monkeypatch.setenv("LSDYNA", str(tmp_path / "ls-dyna"))
    (tmp_path / "ls-dyna").write_text("not a program")
    with pytest.raises(ParameterError, match=r"'.*ls-dyna' \(from \$LSDYNA\) not found or "
                                             r"not executable"):
        solve(_deck(tmp_path), backend="lsdyna")


def test_missing_main_k_fails_that_case_only(tmp_path, fake_solver):
    _deck(tmp_path / "sweep", "a")
    no_deck = deck_dir(tmp_path / "sweep", paper_case(case__case_id="b"))
    report = solve(tmp_path / "sweep", backend="lsdyna")
    assert [o.status for o in report.outcomes] == ["normal", "error"]
    assert "no main.k in" in report.outcomes[1].message
    assert not (no_deck / "argv.txt").exists()


@pytest.mark.parametrize("mode, text", [
    ("error", r"error termination: \*\*\* Error 10246 \(STR\+123\).*exit code 0"),
    ("silent", r"no normal-termination banner in lsdyna.log; last output: .*write d3plot"),
])
def test_a_run_without_normal_termination_is_an_error(tmp_path, fake_solver, monkeypatch,
                                                       mode, text):
    # the exit code is 0 in both: the status comes from the text, never from the exit code
    monkeypatch.setenv("FAKE_MODE", mode)
    outcome = solve(_deck(tmp_path), backend="lsdyna").outcomes[0]
    assert outcome.status == "error"
    assert re.search(text, outcome.message), outcome.message


def test_timeout_kills_the_run(tmp_path, fake_solver, monkeypatch):
    monkeypatch.setenv("FAKE_MODE", "sleep")
    outcome = solve(_deck(tmp_path), backend="lsdyna",
                    options=SolveOptions(timeout_s=0.5)).outcomes[0]
    assert outcome.status == "error"
    assert "killed after the 0.5 s time limit" in outcome.message
    assert outcome.wall_time_s < 5.0


def test_command_line_follows_the_parallel_mode():
    assert lsdyna_command("dyna", ncpu=4, memory="300m", parallel="smp") == [
        "dyna", "ncpu=4", "memory=300m", "i=main.k"]
    assert lsdyna_command("dyna", ncpu=4, memory="300m", parallel="hybrid", threads=2,
                          launcher="mpirun -np 4", memory2="50m") == [
        "mpirun", "-np", "4", "dyna", "ncpu=-2", "memory=300m", "memory2=50m", "i=main.k"]
    assert lsdyna_command("dyna", ncpu=4, memory="300m", parallel="mpp",
                          launcher="mpirun -np 4") == [
        "mpirun", "-np", "4", "dyna", "memory=300m", "i=main.k"]


def test_command_line_with_a_launcher():
    cmd = lsdyna_command("/opt/lsdyna/mpp", ncpu=8, memory="400m",
                         launcher="mpirun -np 8 --bind-to core")
    assert cmd == ["mpirun", "-np", "8", "--bind-to", "core", "/opt/lsdyna/mpp", "i=main.k",
                   "ncpu=8", "memory=400m"]
    assert lsdyna_command("dyna", ncpu=1, memory="20m")[0] == "dyna"


def test_environment_is_restored():
    # monkeypatch undoes LSDYNA changes; a guard that the tests above leak nothing
    assert os.environ.get("FAKE_MODE") is None
