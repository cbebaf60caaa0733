"""The generated Slurm job array on a real Slurm cluster (``make test`` starts one).

Skipped, with the reason, when ``SLURM_CONF`` is unset or ``sinfo`` does not answer. A small
sweep's decks are written with ``parafsi decks``; ``parafsi solve --slurm --backend
embedded`` submits ``submit.sbatch``, whose array tasks run ``parafsi solve --backend
embedded`` on their own case; the test waits for the array (bounded), post-processes with
``parafsi post`` and checks every case; a resubmission skips the finished cases.
"""

from __future__ import annotations

import csv
import json
import os
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from parafsi.cli import main

pytestmark = pytest.mark.slurm

REPO = Path(__file__).resolve().parents[1]
CASE = REPO / "examples" / "paper_dgb.toml"
#: Bounds of the waits: a 4-case embedded array takes ~10 s on one idle 2-core node.
ARRAY_TIMEOUT_S = 300.0
SLURM_QUERY_TIMEOUT_S = 20.0
#: A small sweep with coarse meshes (quick to write): 2 kinds x 2 angles = 4 array tasks.
SWEEP = ["--set", "mesh.canopy_element_size_m=0.15", "--set", "air_box.core_cell_size_m=0.25",
         "--set", "air_box.fold_cell_size_m=0",
         "--set", "air_box.upstream_d0=0.5", "--set", "air_box.downstream_d0=1.0",
         "--set", "air_box.lateral_d0=0.5", "--set", "sweep.flow.angle_of_attack_deg=[0,10]",
         "--set", "hpc.ntasks=1", "--set", "hpc.memory=500M",
         "--set", 'hpc.time_limit="00:10:00"']


def _partition() -> str:
    """The default (else first) partition of the cluster; skip when Slurm does not answer."""
    if not os.environ.get("SLURM_CONF"):
        pytest.skip("SLURM_CONF is not set: no local Slurm cluster (make test starts one "
                    "with scripts/slurm-local.sh)")
    if shutil.which("sinfo") is None or shutil.which("sbatch") is None:
        pytest.skip("Slurm client tools (sinfo, sbatch) not on PATH")
    try:
        done = subprocess.run(["sinfo", "-h", "-o", "%P %a"], capture_output=True, text=True,
                              timeout=SLURM_QUERY_TIMEOUT_S, check=False)
    except subprocess.TimeoutExpired:
        pytest.skip(f"sinfo did not answer within {SLURM_QUERY_TIMEOUT_S:g} s")
    parts = [line.split() for line in done.stdout.splitlines() if line.strip()]
    up = [p[0] for p in parts if len(p) > 1 and p[1] == "up"]
    if done.returncode != 0 or not up:
        pytest.skip(f"sinfo lists no partition that is up (exit {done.returncode}: "
                    f"{(done.stdout + done.stderr).strip()[:200]})")
    default = [p for p in up if p.endswith("*")]
    return (default or up)[0].rstrip("*")


def _wait(job_id: str) -> None:
    """Poll squeue until the array has left the queue, at most ARRAY_TIMEOUT_S."""
    t_end = time.monotonic() + ARRAY_TIMEOUT_S
    while time.monotonic() < t_end:
        q = subprocess.run(["squeue", "-h", "-j", job_id, "-o", "%i %T"], capture_output=True,
                           text=True, timeout=SLURM_QUERY_TIMEOUT_S, check=False)
        if q.returncode == 0 and not q.stdout.strip():
            return
        time.sleep(1.0)
    subprocess.run(["scancel", job_id], timeout=SLURM_QUERY_TIMEOUT_S, check=False)
    pytest.fail(f"Slurm job array {job_id} did not finish within {ARRAY_TIMEOUT_S:g} s "
                "(cancelled)")


def _parafsi_command() -> str:
    """The array tasks' solver command, with the venv's parafsi executable given explicitly
    (a batch job does not inherit an activated venv)."""
    exe = Path(sys.executable).parent / "parafsi"
    base = shlex.quote(str(exe)) if exe.is_file() else \
        f"{shlex.quote(sys.executable)} -m parafsi.cli"
    return f"{base} -q solve --backend embedded --jobs 1"


@pytest.fixture(scope="module")
def solved_sweep(tmp_path_factory):
    partition = _partition()
    root = tmp_path_factory.mktemp("slurm")
    decks = root / "decks"
    assert main(["-q", "decks", str(CASE), "-o", str(decks), *SWEEP,
                 "--set", f"hpc.partition={partition}",
                 "--command", _parafsi_command()]) == 0
    from parafsi.solvers import SolveOptions, solve

    report = solve(decks, backend="slurm", options=SolveOptions(task_backend="embedded"))
    assert report.job_id and report.count("submitted") == 4
    _wait(report.job_id)
    return decks, report.job_id


def test_array_tasks_ran_every_case(solved_sweep):
    decks, job_id = solved_sweep
    with open(decks / "manifest.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4
    for row in rows:
        res = json.loads((decks / row["directory"] / "embedded_result.json").read_text())
        assert res["status"] == "normal", res["message"]
        assert res["source"] == "embedded"
    logs = sorted((decks / "logs").glob(f"*_{job_id}_*.out"))
    assert len(logs) == 4
    for log in logs:
        assert "ended normally" in log.read_text(encoding="utf-8")


def test_post_processes_the_array_results(solved_sweep, tmp_path, capsys):
    decks, _ = solved_sweep
    assert main(["-q", "post", str(decks), "-o", str(tmp_path / "post"), "--no-plot"]) == 0
    capsys.readouterr()
    with open(tmp_path / "post" / "summary.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4
    assert {r["status"] for r in rows} == {"normal"}
    assert {r["source"] for r in rows} == {"embedded"}
    assert {r["kind"] for r in rows} == {"infinite_mass", "finite_mass"}
    assert all(float(r["peak_force_n"]) > 0 for r in rows)


def test_resubmission_skips_finished_cases(solved_sweep):
    """sbatch --wait on the same script: every task finds its case finished."""
    decks, first = solved_sweep
    done = subprocess.run(["sbatch", "--wait", "--parsable", "submit.sbatch"], cwd=decks,
                          capture_output=True, text=True, timeout=ARRAY_TIMEOUT_S,
                          check=False)
    assert done.returncode == 0, done.stderr
    job_id = done.stdout.strip().split(";")[0]
    assert job_id != first
    logs = sorted((decks / "logs").glob(f"*_{job_id}_*.out"))
    assert len(logs) == 4
    for log in logs:
        assert "already ended normally; skipped" in log.read_text(encoding="utf-8")
