"""AeroTable: round trip, plain readability, checks on read, symmetry, interpolation, flags."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pandas as pd
import pytest
from scipy.interpolate import PchipInterpolator

from parafsi import ParameterError, ReadError
from parafsi.surrogate import AeroTable, AeroTableExtrapolationWarning
from parafsi.surrogate._interp import pchip_rows

from ._tables import D0_M, law_c_n, law_c_t, simple_table


def _no_warnings():
    ctx = warnings.catch_warnings()
    ctx.__enter__()
    warnings.simplefilter("error")
    return ctx


# ---------------------------------------------------------------- round trip / readability
@pytest.mark.parametrize("with_q", [False, True])
def test_round_trip_is_exact(tmp_path, with_q):
    table = simple_table(with_q=with_q)
    table.write(tmp_path / "t")
    back = AeroTable.read(tmp_path / "t")
    for key in ("static", "opening", "opening_cx"):
        # CSV floats are written in shortest round-trip form: exact equality (atol 0).
        pd.testing.assert_frame_equal(getattr(table, key), getattr(back, key), rtol=0,
                                      atol=0, check_exact=True)
    assert back.header() == table.header()
    assert back.alpha_range_rad == table.alpha_range_rad
    q = 450.0 if with_q else None
    alpha = np.linspace(-0.5, 0.5, 11)
    np.testing.assert_array_equal(back.c_n(alpha, q, warn=False), table.c_n(alpha, q, warn=False))


def test_files_readable_with_plain_pandas_and_json(tmp_path):
    simple_table(with_q=True).write(tmp_path)
    code = f"""
import json, sys
import pandas as pd
root = {str(tmp_path)!r}
head = json.load(open(root + '/aero_table.json'))
static = pd.read_csv(root + '/' + head['files']['static'])
opening = pd.read_csv(root + '/' + head['files']['opening'])
cx = pd.read_csv(root + '/' + head['files']['cx'])
assert head['format'] == 'parafsi-aerotable', head['format']
assert static['extrapolated'].dtype == bool
assert set(head['units']) >= set(static.columns) | set(opening.columns) | set(cx.columns)
assert not any(m.startswith(('parafsi', 'sklearn')) for m in sys.modules)
print(len(static), static['c_t'].max(), head['provenance']['source'], opening.shape[1])
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out[0] == str(17 * 3)            # 17 angles x 3 dynamic pressures
    assert float(out[1]) == pytest.approx(0.6 * (1 + 0.1 * np.log(800 / 500)), rel=1e-15)
    assert out[2] == "synthetic"
    assert out[3] == "5"


def test_reader_imports_no_scikit_learn():
    code = ("import sys; from parafsi.surrogate import AeroTable; "
            "print(any(m.startswith(('sklearn', 'matplotlib')) for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"


# ---------------------------------------------------------------- checks on read
def _edit_csv(path, edit):
    frame = pd.read_csv(path)
    edit(frame)
    frame.to_csv(path, index=False)


@pytest.mark.parametrize(("file", "edit", "match"), [
    ("static.csv", lambda f: f.drop(columns="c_n_sigma", inplace=True),
     r"static\.csv.*missing column.*'c_n_sigma'"),
    ("static.csv", lambda f: f.__setitem__("c_t_sigma", -f["c_t_sigma"]),
     r"static\.csv.*'c_t_sigma' must be a finite number >= 0"),
    ("static.csv", lambda f: f.loc.__setitem__((0, "c_n"), 0.1),
     r"static\.csv.*'c_n' must be 0 at alpha_rad = 0"),
    ("static.csv", lambda f: f.loc.__setitem__((3, "alpha_rad"), 1.0),
     r"static\.csv.*(strictly increasing|regular grid)"),
    ("static.csv", lambda f: f.loc.__setitem__((2, "c_m"), np.nan),
     r"static\.csv.*'c_m' must be a finite number.*row 2"),
    ("static.csv", lambda f: f.__setitem__("extrapolated", False),
     r"static\.csv.*'extrapolated' must be true exactly outside"),
    ("static.csv", lambda f: f.__setitem__("extrapolated", "maybe"),
     r"static\.csv.*'extrapolated' must be true/false.*'maybe'"),
    ("opening.csv", lambda f: f.__setitem__("t_over_t_fill", f["t_over_t_fill"] + 0.1),
     r"opening\.csv.*'t_over_t_fill' must start at 0"),
    ("opening_cx.csv", lambda f: f.__setitem__("cx", 0.0),
     r"opening_cx\.csv.*'cx' must satisfy 0 < cx <= 10"),
])
def test_read_rejects_broken_tables_naming_file_and_column(tmp_path, file, edit, match):
    simple_table().write(tmp_path)
    _edit_csv(tmp_path / file, edit)
    with pytest.raises(ReadError, match=match):
        AeroTable.read(tmp_path)


@pytest.mark.parametrize(("edit", "match"), [
    (lambda h: h.__setitem__("format", "other"), r"'format' must be 'parafsi-aerotable'"),
    (lambda h: h.__setitem__("format_version", 9), r"'format_version' 9 is not supported"),
    (lambda h: h["provenance"].__setitem__("source", "cfd"), r"'source' must be one of"),
    (lambda h: h["reference"].__setitem__("area_m2", -1.0), r"'reference_area_m2' must be"),
    (lambda h: h["ranges"].__setitem__("alpha_rad", [0.0, 2.0]),
     r"sampled range 'alpha_rad'.*inside the table grid"),
    (lambda h: h.pop("opening"), r"missing or malformed header entry 'opening'"),
    (lambda h: h["files"].__setitem__("cx", "nope.csv"), r"nope\.csv.*missing"),
])
def test_read_rejects_broken_headers(tmp_path, edit, match):
    simple_table().write(tmp_path)
    path = tmp_path / "aero_table.json"
    head = json.loads(path.read_text())
    edit(head)
    path.write_text(json.dumps(head))
    with pytest.raises(ReadError, match=match):
        AeroTable.read(tmp_path)


def test_read_missing_directory_names_it(tmp_path):
    with pytest.raises(ReadError, match=r"aero_table\.json.*no AeroTable header"):
        AeroTable.read(tmp_path / "absent")


def test_from_arrays_checks_shapes_and_rules():
    kw = dict(reference_area_m2=5.81, reference_length_m=2.72, t_over_t_fill=[0, 1],
              drag_area_ratio=[0, 1], projected_area_ratio=[0, 1], fill_constant=2.3,
              mass_ratio=[0.0], cx=[1.1], provenance={"source": "synthetic"})
    with pytest.raises(ParameterError, match=r"'c_n' must have shape \(3,\)"):
        AeroTable.from_arrays(alpha_rad=[0, 0.1, 0.2], c_t=[1, 1, 1], c_n=[0, 1], c_m=[0, 0, 0],
                              **kw)
    with pytest.raises(ParameterError, match=r"'alpha_rad' must start at 0"):
        AeroTable.from_arrays(alpha_rad=[0.1, 0.2], c_t=[1, 1], c_n=[1, 1], c_m=[0, 0], **kw)
    with pytest.raises(ParameterError, match=r"provenance must be JSON-serialisable"):
        AeroTable.from_arrays(alpha_rad=[0, 0.1], c_t=[1, 1], c_n=[0, 1], c_m=[0, 0],
                              **{**kw, "provenance": {"source": "synthetic", "x": object()}})


# ---------------------------------------------------------------- interpolation
def test_nodes_reproduced_and_symmetry_exact():
    table = simple_table()
    alpha = table.static["alpha_rad"].to_numpy()
    inside = alpha <= table.alpha_range_rad[1]
    # At the nodes PCHIP returns the node values (1e-15: float rounding of the cubic basis).
    np.testing.assert_allclose(table.c_t(alpha[inside]), law_c_t(alpha[inside]), rtol=0,
                               atol=1e-15)
    a = np.linspace(0.0, table.alpha_range_rad[1], 301)
    np.testing.assert_array_equal(table.c_n(-a), -table.c_n(a))
    np.testing.assert_array_equal(table.c_m(-a), -table.c_m(a))
    np.testing.assert_array_equal(table.c_t(-a), table.c_t(a))
    np.testing.assert_array_equal(table.c_n_sigma(-a), table.c_n_sigma(a))
    assert table.c_n(0.0) == 0.0 and table.c_m(0.0) == 0.0


def test_smooth_through_zero():
    table = simple_table()
    h = 1e-6
    # Even C_T: zero slope at 0 (the mirrored PCHIP has an extremum there).
    slope_t = (table.c_t(h) - table.c_t(0.0)) / h
    assert abs(slope_t) < 1e-4
    # Odd C_N: the slope is continuous through 0 and close to the law's 0.6 /rad; the
    # 2.5-deg grid limits it to the PCHIP harmonic-mean estimate (a few per cent).
    left = (table.c_n(0.0) - table.c_n(-h)) / h
    right = (table.c_n(h) - table.c_n(0.0)) / h
    assert abs(left - right) < 1e-6
    assert right == pytest.approx(0.6, rel=0.03)


def test_interpolation_accuracy_and_monotone():
    table = simple_table()
    a = np.linspace(0.0, table.alpha_range_rad[1], 500)
    # PCHIP on a 2.5-deg grid of a smooth law: error O(h^3), under 2e-4 here.
    np.testing.assert_allclose(table.c_t(a), law_c_t(a), rtol=0, atol=2e-4)
    np.testing.assert_allclose(table.c_n(a), law_c_n(a), rtol=0, atol=2e-4)
    # The law C_T is monotone decreasing for alpha in (0, 90 deg): so is the interpolant.
    assert np.all(np.diff(table.c_t(a)) <= 0.0)
    tau = np.linspace(0.0, table.opening_end, 400)
    assert np.all(np.diff(table.drag_area_ratio(tau)) >= 0.0)
    assert np.all(np.diff(table.projected_area_ratio(tau)) >= 0.0)


def test_dynamic_pressure_axis():
    table = simple_table(with_q=True)
    assert table.has_dynamic_pressure_axis
    a = np.radians(12.5)                     # a grid node
    for q in (300.0, 500.0, 800.0):
        expected = law_c_t(a) * (1.0 + 0.1 * np.log(q / 500.0))
        assert table.c_t(a, q) == pytest.approx(expected, rel=1e-14)
    qs = np.linspace(300.0, 800.0, 200)
    assert np.all(np.diff(table.c_t(a, qs)) > 0.0)    # monotone in q like the data
    np.testing.assert_array_equal(table.c_n(-a, qs), -table.c_n(a, qs))
    with pytest.raises(ParameterError, match="depends on dynamic pressure"):
        table.c_t(a)
    out = table.coefficients(np.zeros((2, 3)), 400.0)
    assert out.c_t.shape == (2, 3) and out.extrapolated.shape == (2, 3)


def test_pchip_rows_matches_scipy():
    rng = np.random.default_rng(7)
    x = np.array([0.0, 0.3, 1.0, 1.2, 2.5])
    y = rng.normal(size=(40, x.size))
    y[:20] = np.cumsum(np.abs(y[:20]), axis=1)   # monotone rows too
    xq = rng.uniform(0.0, 2.5, 40)
    expected = np.array([PchipInterpolator(x, y[i])(xq[i]) for i in range(40)])
    # Same formulas as scipy: agreement to float rounding.
    np.testing.assert_allclose(pchip_rows(x, y, xq), expected, rtol=0, atol=1e-13)


# ---------------------------------------------------------------- extrapolation flags
def test_extrapolation_flag_and_one_warning_per_call():
    table = simple_table(alpha_hi_deg=30.0, grid_hi_deg=40.0)
    a = np.radians([0.0, 10.0, -29.0, 31.0, -35.0, 60.0])
    flags = table.static_extrapolated(a)
    np.testing.assert_array_equal(flags, [False, False, False, True, True, True])
    with pytest.warns(AeroTableExtrapolationWarning, match=r"3 of 6 static queries") as rec:
        table.c_n(a)
    assert len(rec) == 1
    assert rec[0].filename == __file__           # points at the caller
    # Beyond the grid (60 deg > 40 deg) the value is held at the end node, not smoothed on.
    assert table.c_t(np.radians(60.0), warn=False) == table.c_t(np.radians(40.0), warn=False)
    ctx = _no_warnings()
    try:
        table.c_n(np.radians([5.0, -20.0]))
        table.coefficients(a, warn=False)
    finally:
        ctx.__exit__(None, None, None)
    with pytest.warns(AeroTableExtrapolationWarning) as rec:
        out = table.coefficients(a)
    assert len(rec) == 1
    np.testing.assert_array_equal(out.extrapolated, flags)
    assert table.static["extrapolated"].to_numpy().sum() == 4    # 32.5 ... 40 deg rows


def test_opening_and_cx_flags():
    table = simple_table()
    with pytest.warns(AeroTableExtrapolationWarning, match=r"1 of 3 opening"):
        table.drag_area_ratio([0.0, 0.5, 2.0])
    np.testing.assert_array_equal(table.opening_extrapolated([-0.1, 0.5, 1.6]),
                                  [True, False, True])
    assert table.cx(0.0) == pytest.approx(1.10, rel=1e-15)
    with pytest.warns(AeroTableExtrapolationWarning, match=r"mass ratio in \[0, 0.05\]"):
        table.cx(0.08)
    assert table.cx_extrapolated(0.08) and not table.cx_extrapolated(0.05)
    assert table.opening_cx["extrapolated"].tolist() == [False, False, True]


def test_fill_time_and_provenance():
    table = simple_table()
    assert table.fill_time_s(28.6) == pytest.approx(2.3 * D0_M / 28.6, rel=1e-15)
    with pytest.raises(ParameterError, match="speed_m_s"):
        table.fill_time_s(0.0)
    assert table.source == "synthetic"
    assert table.cv_scores == {"c_t": {"rmse": 0.01}}
    assert "synthetic" in repr(table)
    with pytest.raises(TypeError):
        table.provenance["source"] = "lsdyna"          # read-only mapping
