"""``parafsi post``: sweep expansion, summary.csv, history.csv, inflation.png, errors."""

from __future__ import annotations

import csv
import importlib
import re

import numpy as np
import pytest

from parafsi.cli import COMMANDS, main
from parafsi.postprocess import SUMMARY_COLUMNS

from ..helpers import paper_case
from ..postprocess import runs as R
from ..postprocess.test_run import _lsdyna_run

# main() imports every registered command module; some import scipy, whose import adds
# warning filters. Import them at collection, so the global-state guard sees only what the
# post command itself does.
for _module, _ in COMMANDS.values():
    importlib.import_module(_module)

T = np.arange(0.0, 0.8 + 1e-9, 2e-3)
FORMATS_DOC_COLUMNS = (
    "case_id", "source", "status", "reason", "kind", "speed_m_s", "angle_of_attack_rad",
    "density_kg_m3", "payload_mass_kg", "nominal_diameter_m", "reference_area_m2",
    "force_source", "peak_force_n", "peak_time_s", "steady_start_s", "steady_end_s",
    "steady_force_n", "cd0", "drag_area_m2", "cx", "fill_time_s", "time_max_projected_area_s",
    "max_projected_area_m2", "steady_projected_area_m2", "dp_over_d0", "breathing_amplitude_n",
    "breathing_frequency_hz", "mass_ratio", "c_t", "c_n", "c_m", "moment_reference")


def _rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """A sweep directory: two embedded cases (manifest.csv), one of them in error."""
    root = tmp_path_factory.mktemp("sweep")
    good = paper_case(case__case_id="paper_dgb_im_v28p6")
    R.write_embedded(root / good.case_id, good, R.embedded_columns(T))
    bad = paper_case(case__case_id="paper_dgb_im_v40")
    R.write_embedded(root / bad.case_id, bad, R.embedded_columns(T[:50]), status="error",
                     message="canopy collapse: negative drag area at t = 0.1 s")
    (root / "manifest.csv").write_text("case_id,directory,kind\n"
                                       "paper_dgb_im_v28p6,paper_dgb_im_v28p6,infinite_mass\n"
                                       "paper_dgb_im_v40,paper_dgb_im_v40,infinite_mass\n")
    return root


def test_summary_columns_match_the_formats_doc():
    assert SUMMARY_COLUMNS == FORMATS_DOC_COLUMNS


def test_sweep_and_lsdyna_run(sweep, tmp_path, capsys):
    lsd = _lsdyna_run(tmp_path / "runs" / "fsi", units="t-mm-s")
    out = tmp_path / "out"
    assert main(["post", str(sweep), str(lsd), "-o", str(out)]) == 0
    rows = {r["case_id"]: r for r in _rows(out / "summary.csv")}
    assert list(_rows(out / "summary.csv")[0]) == list(FORMATS_DOC_COLUMNS)
    assert set(rows) == {"paper_dgb_im_v28p6", "paper_dgb_im_v40", "paper_dgb_im"}
    good, bad, fsi = rows["paper_dgb_im_v28p6"], rows["paper_dgb_im_v40"], rows["paper_dgb_im"]
    assert good["source"] == "embedded" and good["status"] == "normal"
    assert float(good["peak_force_n"]) == pytest.approx(R.PEAK_N, rel=1e-3)
    assert float(good["cd0"]) == pytest.approx(0.55, abs=0.005)
    assert float(good["mass_ratio"]) == 0.0 and good["moment_reference"] == "confluence point"
    # the run in error stays in the table with its reason, without metrics
    assert bad["status"] == "error" and bad["peak_force_n"] == "" and bad["cd0"] == ""
    assert "solver error, left out of the metrics: canopy collapse" in bad["reason"]
    assert fsi["source"] == "lsdyna" and fsi["force_source"].startswith("dbfsi")
    assert float(fsi["fill_time_s"]) == pytest.approx(R.FILL_S, abs=0.01)
    hist = _rows(out / "paper_dgb_im_v28p6" / "history.csv")
    assert list(hist[0])[:6] == ["time_s", "opening_force_n", "canopy_force_x_n",
                                 "canopy_force_y_n", "canopy_force_z_n", "projected_area_m2"]
    assert len(hist) == T.size and float(hist[-1]["time_s"]) == pytest.approx(T[-1])
    for case in rows:
        png = (out / case / "inflation.png").read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    text = capsys.readouterr().out
    assert re.search(r"paper_dgb_im_v28p6\s+embedded\s+normal\s+peak 17\d\d N", text)
    assert "wrote" in text and "3 runs: 2 with force metrics, 1 listed" in text


def test_run_without_case_json_reports_what_is_missing(tmp_path, capsys):
    d = _lsdyna_run(tmp_path / "bare", units="kg-m-s", case=False)
    out = tmp_path / "out"
    assert main(["post", str(d), "-o", str(out), "--axis", "z", "--no-plot"]) == 0
    captured = capsys.readouterr()
    # the CLI shows library warnings as one line, without Python's source-line echo
    assert re.search(r"^warning: bare: unit system not declared", captured.err, re.M)
    row = _rows(out / "summary.csv")[0]
    assert row["case_id"] == "bare" and row["kind"] == "" and row["cd0"] == ""
    assert float(row["peak_force_n"]) == pytest.approx(R.PEAK_N, rel=1e-3)
    assert "no case.json" in row["reason"]
    assert not (out / "bare" / "inflation.png").exists()
    assert "missing for the metrics: case.json" in captured.out


def test_filter_option_is_stated(sweep, tmp_path):
    out = tmp_path / "f"
    assert main(["post", str(sweep / "paper_dgb_im_v28p6"), "-o", str(out), "--filter-hz",
                 "30", "--no-plot"]) == 0
    assert float(_rows(out / "summary.csv")[0]["peak_force_n"]) == pytest.approx(
        R.PEAK_N, rel=2e-3)


@pytest.mark.parametrize(("args", "match"), [
    (["post", "no/such/dir", "-o", "x"], "no such run or sweep directory"),
    (["post", ".", "-o", "x", "--axis", "up"], "--axis must be"),
])
def test_errors_exit_2(args, match, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    assert re.search(match, capsys.readouterr().err)


def test_directory_of_runs_without_manifest_and_duplicate_ids(tmp_path):
    root = tmp_path / "runs"
    cfg = paper_case()
    for name in ("a", "b"):        # two runs of the same case id
        R.write_embedded(root / name, cfg, R.embedded_columns(T[:300]))
    out = tmp_path / "out"
    assert main(["post", str(root), "-o", str(out), "--no-plot"]) == 0
    rows = _rows(out / "summary.csv")
    # rows name the folders of their histories: unique like the folders
    assert [r["case_id"] for r in rows] == ["paper_dgb_im", "paper_dgb_im_1"]
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == ["paper_dgb_im",
                                                                   "paper_dgb_im_1"]


def test_sweep_folder_with_slurm_logs_is_still_a_sweep(sweep, tmp_path):
    (sweep / "slurm-1234_0.out").write_text("N o r m a l    t e r m i n a t i o n\n")
    try:
        out = tmp_path / "out"
        assert main(["post", str(sweep), "-o", str(out), "--no-plot"]) == 0
        assert len(_rows(out / "summary.csv")) == 2
    finally:
        (sweep / "slurm-1234_0.out").unlink()
