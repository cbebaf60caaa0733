"""Hostile inputs to ``parafsi post``: each is handled without a traceback, nothing is
written outside ``-o``, and a run that cannot be read is listed while the others are written.

Self-contained: the runs are written here (embedded native format and LS-DYNA files in the
layouts of tests/postprocess/writers.py); the real R10.1 d3plot is used truncated when the
shared fixtures are present (skipped with the reason otherwise).
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from parafsi.cli import main
from parafsi.config import write_case_json

from ..helpers import paper_case
from ..postprocess import runs as R
from ..postprocess import writers as W
from ..postprocess.meshes import disk_with_vent

T = np.arange(0.0, 0.8 + 1e-9, 2e-3)
T1 = "scheckmate__test_fe_simulation/Element_Types/01_Shell/T1_NIP3"


def _rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _embedded(d, case_id="good_run"):
    cfg = paper_case(case__case_id=case_id)
    return R.write_embedded(d, cfg, R.embedded_columns(T))


def _one_error_line(err: str) -> None:
    assert "Traceback" not in err
    assert sum(1 for ln in err.splitlines() if ln.startswith("error:")) == 1, err


def _tree(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


@pytest.mark.parametrize("case_id", ["../../escaped", "ABSOLUTE", "a/../../b", "..", "x y;rm"])
def test_case_id_never_leaves_out(tmp_path, case_id, capsys):
    if case_id == "ABSOLUTE":
        case_id = str(tmp_path / "abs_escape")
    run = tmp_path / "runs" / "r1"
    _embedded(run, "placeholder")
    for name in ("embedded_result.json", "case.json"):
        doc = json.loads((run / name).read_text())
        doc["case_id"] = case_id
        if "case" in doc and isinstance(doc["case"], dict) and "case" in doc["case"]:
            doc["case"]["case"]["case_id"] = case_id
        (run / name).write_text(json.dumps(doc))
    out = tmp_path / "deep" / "out"
    before = _tree(tmp_path)
    main(["post", str(run), "-o", str(out), "--no-plot"])
    capsys.readouterr()
    after = _tree(tmp_path)
    new = [p for p in after if p not in before]
    assert new and all(p == "deep" or p.startswith(os.path.join("deep", "out")) for p in new), new
    assert not (tmp_path / "abs_escape").exists()
    rows = _rows(out / "summary.csv")
    assert len(rows) == 1
    assert (out / rows[0]["case_id"] / "history.csv").is_file()
    from parafsi._validation import CASE_ID_RE

    assert CASE_ID_RE.match(rows[0]["case_id"])        # the decks rule names the folder
    assert "cannot name a folder" in rows[0]["reason"]


def _truncated_synthetic(d):
    xyz, shells, _ = disk_with_vent(radius=1.0, vent=0.1)
    W.d3plot(d / "d3plot", [xyz * s for s in np.linspace(0.3, 1.0, 20)], shells,
             np.linspace(0.0, 0.2, 20), titles=("canopy",))
    data = (d / "d3plot").read_bytes()
    (d / "d3plot").write_bytes(data[:700])        # header cut: no geometry
    W.messag(d / "messag", end="normal", endtim=0.2, last_t=0.2)
    return d


def _check_bad_run_listed(tmp_path, bad, capsys):
    good = _embedded(tmp_path / "good")
    out = tmp_path / "out"
    code = main(["post", str(good), str(bad), "-o", str(out), "--no-plot",
                 "--unit-system", "kg-m-s"])
    err = capsys.readouterr().err
    assert code == 2
    _one_error_line(err)
    rows = {r["case_id"]: r for r in _rows(out / "summary.csv")}
    assert float(rows["good_run"]["peak_force_n"]) == pytest.approx(R.PEAK_N, rel=2e-3)
    assert (out / "good_run" / "history.csv").is_file()
    bad_row = next(r for k, r in rows.items() if k != "good_run")
    assert bad_row["reason"], bad_row


def test_one_bad_d3plot_never_kills_post(tmp_path, capsys):
    _check_bad_run_listed(tmp_path, _truncated_synthetic(tmp_path / "bad"), capsys)


def test_truncated_real_r10_d3plot(tmp_path, capsys, shared_fixtures):
    bad = tmp_path / "bad"
    shutil.copytree(shared_fixtures / T1, bad)
    (bad / "binout").unlink()
    for name in ("glstat", "nodout"):
        (bad / name).unlink()
    data = (bad / "d3plot").read_bytes()
    (bad / "d3plot").write_bytes(data[:1200])
    # read as a run (its logs say normal termination) with the d3plot listed as not read
    good = _embedded(tmp_path / "good")
    out = tmp_path / "out"
    code = main(["post", str(good), str(bad), "-o", str(out), "--no-plot", "--unit-system",
                 "kg-m-s"])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "KeyError" not in err
    rows = _rows(out / "summary.csv")
    assert len(rows) == 2 and code == 2, (rows, err)      # written, then exit 2
    _one_error_line(err)
    bad_row = next(r for r in rows if r["case_id"] != "good_run")
    assert "d3plot" in bad_row["reason"], bad_row


def test_unreadable_run_listed_and_others_written(tmp_path, capsys, monkeypatch):
    from parafsi.postprocess import _run

    def boom(*a, **k):
        raise KeyError("element_shell_node_indexes")

    bad = _truncated_synthetic(tmp_path / "bad")
    monkeypatch.setattr(_run, "d3plot_area", boom)      # a reader defect of any kind
    _check_bad_run_listed(tmp_path, bad, capsys)


def _fsi_run(d, spike=None, units="kg-m-s", case=True):
    d.mkdir(parents=True)
    cfg = paper_case(case__unit_system=units)
    if case:
        write_case_json(d, cfg)
    f = R.inflation_force(T)
    if spike is not None:
        f = f.copy()
        f[spike] = 1.0e38
    n = T.size
    W.dbfsi(d / "dbfsi", T, {1: {"p": np.full(n, 10.0), "fx": np.zeros(n),
                                 "fy": np.zeros(n), "fz": f, "mout": np.zeros(n)}})
    W.messag(d / "messag", end="normal", endtim=0.8, last_t=0.8)
    return d


@pytest.mark.parametrize("case", [True, False])
def test_1e38_sample_is_not_the_peak(tmp_path, capsys, case):
    run = _fsi_run(tmp_path / "spike", spike=200, case=case)
    out = tmp_path / "out"
    args = ["post", str(run), "-o", str(out), "--no-plot"]
    assert main(args if case else [*args, "--unit-system", "kg-m-s"]) == 0
    text = capsys.readouterr().out
    row = _rows(out / "summary.csv")[0]
    assert float(row["peak_force_n"]) == pytest.approx(R.PEAK_N, rel=2e-3)
    assert "implausible sample" in text


def test_unit_system_conflict_is_refused_unless_forced(tmp_path, capsys):
    run = _fsi_run(tmp_path / "run", units="kg-m-s")
    out = tmp_path / "out"
    code = main(["post", str(run), "-o", str(out), "--no-plot", "--unit-system", "t-mm-s"])
    err = capsys.readouterr().err
    assert code == 2 and "unit system conflict" in _rows(out / "summary.csv")[0]["reason"]
    _one_error_line(err)
    code = main(["post", str(run), "-o", str(out), "--no-plot", "--unit-system", "t-mm-s",
                 "--force-unit-system"])
    text = capsys.readouterr().out
    assert code == 0 and "unit system t-mm-s (user (forced over case.json))" in text
    assert float(_rows(out / "summary.csv")[0]["peak_force_n"]) == pytest.approx(
        R.PEAK_N, rel=2e-3)       # t-mm-s forces are N as well


@pytest.mark.parametrize("value", ["0", "-5", "3", "100000"])
def test_resolution_out_of_range(tmp_path, capsys, value):
    run = _embedded(tmp_path / "run")
    assert main(["post", str(run), "-o", str(tmp_path / "out"), "--resolution", value]) == 2
    err = capsys.readouterr().err
    _one_error_line(err)
    assert "--resolution" in err and value in err
    assert not (tmp_path / "out").exists()


def test_output_folder_in_use_is_refused(tmp_path, capsys):
    run = _embedded(tmp_path / "run")
    out = tmp_path / "out"
    out.mkdir()
    (out / ".parafsi-post.lock").write_text(f"{os.getpid()} {os.uname().nodename}\n")
    assert main(["post", str(run), "-o", str(out), "--no-plot"]) == 2
    err = capsys.readouterr().err
    _one_error_line(err)
    assert "in use by another 'parafsi post'" in err
    assert not (out / "summary.csv").exists()
    assert (out / ".parafsi-post.lock").exists()       # the other post keeps its lock


def test_interrupted_post_is_taken_over_and_nothing_mixes(tmp_path, capsys):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    pid = int(dead.stdout)
    out = tmp_path / "out"
    out.mkdir()
    (out / ".parafsi-post.lock").write_text(f"{pid} {os.uname().nodename}\n")
    (out / f".parafsi-post-staging-{pid}" / "half").mkdir(parents=True)
    # a previous post of another sweep wrote old_case; this one must not leave it beside
    (out / "old_case").mkdir()
    (out / "old_case" / "history.csv").write_text("time_s\n0\n")
    (out / "summary.csv").write_text("case_id,source,status,reason\nold_case,embedded,"
                                     "normal,\n")
    (out / "notes_of_mine.txt").write_text("user file")
    run = _embedded(tmp_path / "run")
    assert main(["post", str(run), "-o", str(out), "--no-plot"]) == 0
    err = capsys.readouterr().err
    assert "was interrupted" in err
    assert sorted(p.name for p in out.iterdir()) == ["good_run", "notes_of_mine.txt",
                                                     "summary.csv"]
    assert [r["case_id"] for r in _rows(out / "summary.csv")] == ["good_run"]


def test_lasso_tracebacks_do_not_reach_the_terminal(tmp_path, shared_fixtures):
    # a separate process: inside pytest the logging plugin, not the terminal, gets them
    bad = tmp_path / "bad"
    shutil.copytree(shared_fixtures / T1, bad)
    for name in ("binout", "glstat", "nodout"):
        (bad / name).unlink()
    (bad / "d3plot").write_bytes((bad / "d3plot").read_bytes()[:1200])
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    proc = subprocess.run([sys.executable, "-m", "parafsi.cli", "post", str(bad), "-o",
                           str(tmp_path / "out"), "--no-plot", "--unit-system", "kg-m-s"],
                          capture_output=True, text=True, env=env, timeout=300)
    assert "Traceback" not in proc.stderr + proc.stdout, proc.stderr[-2000:]
    assert proc.returncode == 2
    assert "lasso-python" in proc.stdout            # lasso's complaint is a note of the run


def test_empty_out_is_an_error(tmp_path, capsys, monkeypatch):
    run = _embedded(tmp_path / "run")
    monkeypatch.chdir(tmp_path / "run")       # '' would be the working folder
    assert main(["post", str(run), "-o", ""]) == 2
    _one_error_line(capsys.readouterr().err)
    assert not (tmp_path / "run" / "summary.csv").exists()


def test_dbfsi_without_titles_and_missing_family_member_are_said(tmp_path, capsys):
    d = tmp_path / "run"
    d.mkdir()
    n = T.size
    W.spcforc(d / "spcforc", T, {7: np.column_stack([np.zeros(n), np.zeros(n),
                                                     -R.inflation_force(T)])})
    rows = [f"{1:10d}" + "".join(W.e(v, 14, 4) for v in (1.0, 0.0, 0.0, 5.0, 0.0))
            for _ in T]
    W.write(d / "dbfsi", ["     Fluid-structure interaction output",
                          "     Number of surfaces:         1", "", *rows])
    xyz, shells, _ = disk_with_vent(radius=1.0, vent=0.1)
    W.d3plot(d / "d3plot", [xyz * s for s in np.linspace(0.3, 1.0, 30)], shells,
             np.linspace(0.0, 0.3, 30), titles=("canopy",))
    members = sorted(p.name for p in d.iterdir() if p.name.startswith("d3plot0"))
    assert len(members) >= 2
    (d / members[0]).unlink()
    W.messag(d / "messag", end="normal", endtim=0.8, last_t=0.8)
    main(["post", str(d), "-o", str(tmp_path / "out"), "--no-plot", "--unit-system",
          "kg-m-s"])
    text = capsys.readouterr().out
    assert "column-title" in text and "dbfsi present but not readable" in text
    assert "not contiguous" in text and members[0] in text


def test_case_id_rule_is_the_decks_rule():
    # one rule: the deck writer refuses exactly the ids that post would have to rename
    from parafsi._exceptions import WriteError
    from parafsi._validation import CASE_ID_RE
    from parafsi.lsdyna_decks import sweep

    assert sweep.CASE_ID_RE is CASE_ID_RE
    for bad in ("../x", "/abs", ".hidden", "a/b", ""):
        with pytest.raises(WriteError, match="cannot name a directory"):
            sweep._check_case_id(bad)
    assert sweep._check_case_id("paper_dgb_im_v28p6_a5") == "paper_dgb_im_v28p6_a5"


def test_secondary_broken_file_is_listed_without_failing(tmp_path, capsys):
    run = _fsi_run(tmp_path / "run")
    (run / "glstat").write_text(" title\n garbage that is no glstat\n time....... 1.0\n"
                                " kinetic energy....... x\n more\n")
    out = tmp_path / "out"
    assert main(["post", str(run), "-o", str(out), "--no-plot"]) == 0
    row = _rows(out / "summary.csv")[0]
    assert "not read:" in row["reason"] and "glstat" in row["reason"]
    assert float(row["peak_force_n"]) == pytest.approx(R.PEAK_N, rel=2e-3)
