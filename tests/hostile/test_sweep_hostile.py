"""Interrupted or repeated ``parafsi decks`` runs: no mixed sweep is solved or trusted."""

from __future__ import annotations

import csv
import json

import pytest

import parafsi.lsdyna_decks.sweep as sweep_mod
from parafsi import ReadError
from parafsi.config import read_case_json
from parafsi.solvers import find_cases, solve
from parafsi.solvers._cases import stale_cases

from ._cli import CASE, run_cli

SMALL = ["--set", "mesh.canopy_element_size_m=0.2", "--set", "air_box.core_cell_size_m=0.2",
         "--set", "air_box.max_cell_size_m=0.6",
         "--set", "air_box.fold_cell_size_m=0", "--set", "lines.elements_per_line=2",
         "--set", "run.end_time_s=0.2", "--set", "run.d3plot_interval_s=0.1"]


def _decks(out, capsys, *extra):
    code, stdout, err = run_cli(["-q", "decks", CASE, "-o", out, *SMALL, *extra], capsys)
    assert code == 0, err
    return stdout


def test_manifest_lists_each_case_digest_and_is_written_last(tmp_path, capsys):
    out = tmp_path / "sweep"
    _decks(out, capsys)
    rows = list(csv.DictReader((out / "manifest.csv").open(encoding="utf-8")))
    assert rows
    for row in rows:
        doc = json.loads((out / row["directory"] / "case.json").read_text(encoding="utf-8"))
        assert row["deck_sha256"] == doc["deck_checksum_sha256"]
        head = (out / row["directory"] / "main.k").read_text(encoding="utf-8")[:2000]
        assert f"$ sha256 {row['deck_sha256']}" in head
    # the manifest is the last file written
    mtimes = {p.name: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    assert mtimes["manifest.csv"] == max(mtimes.values())


def test_interrupted_rerun_is_not_solved_or_trusted(tmp_path, capsys, monkeypatch):
    out = tmp_path / "sweep"
    _decks(out, capsys)
    cases = find_cases(out)
    assert len(cases) >= 2
    old_main = {c.name: (c / "main.k").read_bytes() for c in cases}
    # rerun at another speed, interrupted after the first case's main.k (before its
    # case.json): the first folder must not be a case, and the sweep not complete
    real = sweep_mod.write_case_json
    calls = []

    def dying(d, cfg, **kw):
        calls.append(d)
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep_mod, "write_case_json", dying)
    code, _, err = run_cli(["-q", "decks", CASE, "-o", out, *SMALL,
                            "--set", "flow.speed_m_s=35.0"], capsys)
    assert code == 130 and "Traceback" not in err
    monkeypatch.setattr(sweep_mod, "write_case_json", real)
    first = calls[0]
    assert not (first / "case.json").exists()           # invalidated before the new files
    assert (first / "main.k").read_bytes() != old_main[first.name]   # the new deck
    assert not (out / "manifest.csv").exists()          # the sweep is not complete
    with pytest.raises(ReadError, match="incomplete"):
        find_cases(out)
    code, _, err = run_cli(["solve", out], capsys)
    assert code == 2 and err.count("error:") == 1 and "incomplete" in err


def test_main_k_of_another_deck_is_refused(tmp_path, capsys):
    out = tmp_path / "sweep"
    _decks(out, capsys)
    a, b = find_cases(out)[:2]
    (a / "main.k").write_bytes((b / "main.k").read_bytes())       # a mixed folder
    with pytest.raises(ReadError, match="mixes two decks"):
        read_case_json(a)
    report = solve(out, backend="embedded")
    bad = [o for o in report.outcomes if o.directory == a]
    assert bad[0].status == "error" and "mixes two decks" in bad[0].message
    assert report.count("normal") == len(report.outcomes) - 1


def test_solve_follows_the_manifest_and_reports_stale_folders(tmp_path, capsys):
    out = tmp_path / "sweep"
    _decks(out, capsys, "--set", "sweep.flow.speed_m_s=[20.0,25.0,30.0]")
    before = {p.name for p in find_cases(out)}
    _decks(out, capsys)                      # a smaller sweep into the same folder
    after = find_cases(out)
    rows = list(csv.DictReader((out / "manifest.csv").open(encoding="utf-8")))
    assert [p.name for p in after] == [r["directory"] for r in rows]
    stale = {p.name for p in stale_cases(out)}
    assert stale == before - {p.name for p in after} and stale
    code, stdout, err = run_cli(["solve", out, "-j", "1"], capsys)
    assert code == 0, err
    assert f"{len(after)} case(s)" in stdout
    assert f"warning: {len(stale)} stale case folder(s)" in err
    for name in stale:
        assert not (out / name / "embedded_result.json").exists()
