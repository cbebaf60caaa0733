"""Sweep directories, manifest.csv and the job scripts (syntax, skipping, solver choice)."""

from __future__ import annotations

import csv
import math
import os
import shutil
import stat
import subprocess
import textwrap

import pytest

from parafsi.config import load_sweep, read_case_json
from parafsi.lsdyna_decks import verify_checksum
from parafsi.lsdyna_decks.jobs import NORMAL_TERMINATION
from parafsi.lsdyna_decks.sweep import write_sweep

BASH = shutil.which("bash")
pytestmark = pytest.mark.skipif(BASH is None, reason="needs bash")

CASE_TOML = textwrap.dedent("""
    [case]
    name = "sw"
    [mesh]
    canopy_element_size_m = 0.25
    [air_box]
    core_cell_size_m = 0.5
    max_cell_size_m = 1.0
    fold_cell_size_m = 0.0
    [hpc]
    partition = "debug"
    ntasks = 4
    time_limit = "0:10:00"
    memory = "2G"
    account = "proj42"
    launcher = "env"
    max_concurrent = 2
    [solver]
    launcher = "env"
    [sweep.case]
    kind = ["infinite_mass", "finite_mass"]
    [sweep.flow]
    speed_m_s = [20.0, 30.5]
""")

FAKE_DYNA = textwrap.dedent(f"""\
    #!/bin/bash
    # fake LS-DYNA: records its arguments, ends normally when main.k is here
    echo "args: $*" > d3hsp
    [ -f main.k ] || exit 7
    echo " {NORMAL_TERMINATION}" >> d3hsp
""")

FAKE_EMBEDDED = textwrap.dedent("""\
    #!/bin/bash
    # fake embedded backend: CMD <case dir>
    echo '{"status": "normal"}' > "$1/embedded_result.json"
""")


def _exe(path, text):
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep")
    toml = root / "case.toml"
    toml.write_text(CASE_TOML)
    sweep = load_sweep(toml)
    out = root / "out"
    result = write_sweep(sweep, out)
    return sweep, result, out, root


def run(script, cwd, env=None, args=()):
    full = {k: v for k, v in os.environ.items() if k not in
            ("LSDYNA", "PARAFSI_SOLVER_CMD", "PARAFSI_FORCE", "SLURM_ARRAY_TASK_ID")}
    full.update(env or {})
    return subprocess.run([BASH, str(script), *args], cwd=cwd, env=full,
                          capture_output=True, text=True, timeout=60)


def test_manifest_matches_the_sweep(sweep_dir):
    sweep, result, out, _ = sweep_dir
    with open(out / "manifest.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["case_id", "directory", "kind", "flow.speed_m_s", "timestep_s",
                       "cycles", "cells_x_cycles", "memory_gb", "deck_sha256"]
    cases = sweep.cases()
    assert len(rows) - 1 == len(cases) == 4
    for row, cfg in zip(rows[1:], cases, strict=True):
        assert row[0] == cfg.case_id and row[2] == cfg.case.kind
        assert float(row[3]) == cfg.flow.speed_m_s
        d = out / row[1]
        assert {p.name for p in d.iterdir()} == {"main.k", "structure.k", "air.k", "case.json"}
        got, doc = read_case_json(d)
        assert got == cfg
        ok, recorded, _ = verify_checksum(d)
        assert ok and recorded == doc["deck_checksum_sha256"]
        assert doc["deck"]["files"] == ["main.k", "structure.k", "air.k"]
        assert doc["deck"]["output"]["confluence_node"] > 0
        # the cost preview: the same numbers in case.json and manifest.csv
        cost = doc["deck"]["cost"]
        assert float(row[4]) == cost["timestep_s"] and int(row[5]) == cost["cycles"]
        assert int(row[6]) == cost["cells_x_cycles"] == cost["air_cells"] * cost["cycles"]
        assert float(row[7]) == cost["memory_gb"] > 0
        assert cost["cycles"] == math.ceil(cfg.run.end_time_s / cost["timestep_s"])
    assert [c.case_id for c in result.cases] == [c.case_id for c in cases]


def test_both_kinds_use_the_same_air_mesh(sweep_dir):
    _, result, out, _ = sweep_dir
    by_speed = {}
    for c in result.cases:
        body = (out / c.case_id / "air.k").read_bytes().split(b"*KEYWORD", 1)[1]
        by_speed.setdefault(c.case_id.split("_v")[1], set()).add(body)
    # the infinite-mass deck differs only in its boundary sets (after the mesh) and in the
    # part id of its ambient outflow layer: same nodes, same element ids and connectivity
    for bodies in by_speed.values():
        meshes = set()
        for b in bodies:
            mesh = b.split(b"*SET_", 1)[0].decode()
            meshes.add("\n".join(ln[:8] + ln[16:] if ln[:1] == " " and len(ln) == 80
                                 else ln for ln in mesh.splitlines()))
        assert len(bodies) == 2 and len(meshes) == 1


def test_scripts_pass_bash_n_and_carry_the_hpc_settings(sweep_dir):
    _, result, out, _ = sweep_dir
    for script in (result.scripts.submit_sbatch, result.scripts.run_local):
        assert subprocess.run([BASH, "-n", str(script)], capture_output=True).returncode == 0
        assert os.access(script, os.X_OK)
    sb = result.scripts.submit_sbatch.read_text()
    for line in ("#SBATCH --array=1-4%2", "#SBATCH --partition=debug", "#SBATCH --ntasks=4",
                 "#SBATCH --nodes=1", "#SBATCH --time=0:10:00", "#SBATCH --mem=2G",
                 "#SBATCH --account=proj42"):
        assert line in sb.splitlines()
    assert "--chdir" not in sb.replace("sbatch --chdir=DIR", "")
    assert 'solve "$CASE_DIR" env "$SOLVER" memory=200m' in sb.splitlines()
    assert (out / "logs").is_dir()


def test_run_local_runs_skips_and_reruns(sweep_dir, tmp_path):
    _, result, out, _ = sweep_dir
    work = tmp_path / "copy"
    shutil.copytree(out, work)
    dyna = _exe(tmp_path / "fake_dyna", FAKE_DYNA)
    script = work / "run_local.sh"
    r = run(script, tmp_path, {"LSDYNA": str(dyna)})
    assert r.returncode == 0, r.stderr
    first = result.cases[0].case_id
    assert (work / first / "d3hsp").read_text().startswith("args: memory=200m i=main.k")
    r = run(script, tmp_path, {"LSDYNA": str(dyna)})
    assert r.returncode == 0 and r.stdout.count("already ended normally; skipped") == 4
    (work / first / "d3hsp").unlink()
    r = run(script, tmp_path, {"LSDYNA": str(dyna)})
    assert r.stdout.count("skipped") == 3 and (work / first / "d3hsp").exists()
    r = run(script, tmp_path, {"LSDYNA": str(dyna), "PARAFSI_FORCE": "1"})
    assert "skipped" not in r.stdout and r.stdout.count("i=main.k") == 4
    r = run(script, tmp_path, {"LSDYNA": str(dyna)}, args=(result.cases[1].case_id,))
    assert r.stdout.count("skipped") == 1              # only the case asked for


def test_missing_solver_and_failed_case_give_clear_errors(sweep_dir, tmp_path):
    _, _, out, _ = sweep_dir
    work = tmp_path / "copy"
    shutil.copytree(out, work)
    r = run(work / "run_local.sh", tmp_path)
    assert r.returncode == 1
    assert "no LS-DYNA executable: set LSDYNA=" in r.stderr
    assert "4 case(s) did not end normally" in r.stderr


def test_solver_command_replaces_lsdyna(sweep_dir, tmp_path):
    _, result, out, _ = sweep_dir
    work = tmp_path / "copy"
    shutil.copytree(out, work)
    cmd = _exe(tmp_path / "fake_embedded", FAKE_EMBEDDED)
    r = run(work / "run_local.sh", tmp_path, {"PARAFSI_SOLVER_CMD": str(cmd)})
    assert r.returncode == 0, r.stderr
    assert all((work / c.case_id / "embedded_result.json").exists() for c in result.cases)
    r = run(work / "run_local.sh", tmp_path, {"PARAFSI_SOLVER_CMD": str(cmd)})
    assert r.stdout.count("skipped") == 4


def test_array_task_finds_its_case_from_the_manifest(sweep_dir, tmp_path):
    _, result, out, _ = sweep_dir
    work = tmp_path / "copy"
    shutil.copytree(out, work)
    dyna = _exe(tmp_path / "fake_dyna", FAKE_DYNA)
    env = {"LSDYNA": str(dyna), "SLURM_ARRAY_TASK_ID": "3", "PARAFSI_SWEEP_DIR": str(work)}
    r = run(work / "submit.sbatch", tmp_path, env)
    assert r.returncode == 0, r.stderr
    done = [c.case_id for c in result.cases if (work / c.case_id / "d3hsp").exists()]
    assert done == [result.cases[2].case_id]
    assert "args: memory=200m i=main.k" in (work / done[0] / "d3hsp").read_text()
    r = run(work / "submit.sbatch", tmp_path, env)
    assert r.returncode == 0 and "already ended normally; skipped" in r.stdout
    r = run(work / "submit.sbatch", tmp_path, {**env, "SLURM_ARRAY_TASK_ID": "9"})
    assert r.returncode == 2 and "has no data row 9" in r.stderr


def _slurm_up() -> bool:
    if shutil.which("sbatch") is None or shutil.which("sinfo") is None:
        return False
    try:
        r = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True,
                           timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0 and any(s.startswith(("idle", "mixed")) for s in
                                     r.stdout.split())


@pytest.mark.slurm
@pytest.mark.skipif(not _slurm_up(), reason="no Slurm cluster answers sinfo (make test starts "
                                            "a local one)")
def test_job_array_runs_under_slurm(tmp_path):
    toml = tmp_path / "case.toml"
    text = CASE_TOML.replace('partition = "debug"', 'partition = "debug"\nnodes = 1')
    text = text.replace("ntasks = 4", "ntasks = 1").replace('memory = "2G"', 'memory = "100M"')
    text = text.replace('account = "proj42"\n', "").replace("max_concurrent = 2", "")
    toml.write_text(text)
    out = tmp_path / "out"
    result = write_sweep(load_sweep(toml), out)
    dyna = _exe(tmp_path / "fake_dyna", FAKE_DYNA)
    env = {**os.environ, "LSDYNA": str(dyna)}
    # submitted from the sweep folder, as the docs say (cd OUT && sbatch submit.sbatch): the
    # script holds no path, so the folder can be moved to the cluster first
    r = subprocess.run(["sbatch", "--wait", result.scripts.submit_sbatch.name], env=env,
                       cwd=out, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for c in result.cases:
        assert NORMAL_TERMINATION in (out / c.case_id / "d3hsp").read_text()
