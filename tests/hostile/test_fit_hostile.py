"""Hostile inputs of ``parafsi fit`` and of the AeroTable reader (issue: physical ranges).

* one ``c_t = 1e30`` summary row used to become C_T(0) = 58,633 without a word: rows out of
  their physical range are now listed and left out of the fit;
* a table whose C_T has the wrong sign was accepted by ``predict`` (651 m/s impact, a circle
  of 7.9e8 m): the reader checks the same physical ranges (one table,
  ``parafsi.surrogate._frames.PHYSICAL_RANGES``).
"""

from __future__ import annotations

import pandas as pd
import pytest

from parafsi import ReadError
from parafsi.cli import main
from parafsi.surrogate import AeroTable, FitSettings, fit_summary_dir

from ..surrogate._synthetic import true_c_t, write_summary_dir
from ..surrogate._tables import simple_table

FAST = FitSettings(n_restarts_optimizer=0, cv_max_loo=4, cv_folds=4)


def test_fit_leaves_out_a_row_with_an_impossible_c_t(tmp_path):
    write_summary_dir(tmp_path, alphas_deg=[0, 5, 10, 15, 20, 25], noise=0.002, seed=2)
    summary = pd.read_csv(tmp_path / "summary.csv")
    summary.loc[2, "c_t"] = 1e30
    summary.to_csv(tmp_path / "summary.csv", index=False)
    result = fit_summary_dir(tmp_path, FAST)
    bad_id = summary.loc[2, "case_id"]
    excluded = {d["case_id"]: d for d in result.report["excluded"]}
    assert bad_id in excluded
    assert excluded[bad_id]["status"] == "out_of_range"
    assert "c_t = 1e+30" in excluded[bad_id]["reason"]
    assert "0 < c_t <= 3" in excluded[bad_id]["reason"]
    assert bad_id not in result.table.provenance["run_ids"]
    # the fitted C_T(0) stays on the true law (0.55), not pulled towards 1e30
    assert float(result.table.c_t(0.0)) == pytest.approx(float(true_c_t(0.0)), abs=0.01)


@pytest.mark.parametrize(("column", "value", "rule"), [
    ("c_n", 7.0, "-2 <= c_n <= 2"), ("cx", -1.0, "0 < cx <= 10"),
    ("c_m", -40.0, "-3 <= c_m <= 3")])
def test_fit_lists_every_out_of_range_column(tmp_path, column, value, rule):
    write_summary_dir(tmp_path, alphas_deg=[0, 5, 10, 15, 20, 25], noise=0.002, seed=2)
    summary = pd.read_csv(tmp_path / "summary.csv")
    summary.loc[3, column] = value
    summary.to_csv(tmp_path / "summary.csv", index=False)
    result = fit_summary_dir(tmp_path, FAST)
    reasons = [d["reason"] for d in result.report["excluded"]
               if d["case_id"] == summary.loc[3, "case_id"]]
    assert len(reasons) == 1 and rule in reasons[0]


def test_reader_refuses_a_table_with_c_t_of_the_wrong_sign(tmp_path):
    simple_table().write(tmp_path)
    path = tmp_path / "static.csv"
    frame = pd.read_csv(path)
    frame["c_t"] = -frame["c_t"]
    frame.to_csv(path, index=False)
    with pytest.raises(ReadError, match=r"static\.csv.*'c_t' must satisfy 0 < c_t <= 3.*row 0"):
        AeroTable.read(tmp_path)


def test_predict_refuses_a_table_with_c_t_of_the_wrong_sign(tmp_path, capsys):
    from pathlib import Path

    examples = Path(__file__).resolve().parents[2] / "examples"
    table = tmp_path / "table"
    AeroTable.read(examples / "aero_table").write(table)
    frame = pd.read_csv(table / "static.csv")
    frame["c_t"] = -frame["c_t"]
    frame.to_csv(table / "static.csv", index=False)
    code = main(["-q", "predict", "--case", str(examples / "paper_dgb.toml"),
                 "--table", str(table), "--wind", str(examples / "wind_profile.csv"),
                 "--release", "40.0,116.0,251", "--samples", "20", "-o",
                 str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2
    assert "error:" in err and "c_t" in err and "physical range" in err
    assert "Traceback" not in err
    assert not (tmp_path / "out" / "prediction.json").exists()


def test_reader_and_fit_share_one_range_table():
    from parafsi.surrogate._frames import PHYSICAL_RANGES

    # every coefficient the table stores and the summary feeds is in the one range table
    for name in ("c_t", "c_n", "c_m", "cx", "fill_constant", "drag_area_ratio",
                 "projected_area_ratio"):
        lo, hi, _ = PHYSICAL_RANGES[name]
        assert lo < hi
