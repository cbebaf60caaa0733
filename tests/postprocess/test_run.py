"""read_run on LS-DYNA and embedded run directories: units, force-source order, defects."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from parafsi import ReadError
from parafsi.config import write_case_json
from parafsi.postprocess import inflation_metrics, read_binout, read_run

from ..helpers import paper_case
from . import runs as R
from . import writers as W
from .meshes import disk_with_vent

T = np.arange(0.0, 0.8 + 1e-9, 2e-3)
T_D3 = np.arange(0.0, 0.8 + 1e-9, 0.02)
DECK_IDS = {"dbfsi_canopy": 1, "dbfsi_disk": 2, "dbfsi_band": 3, "part_disk": 1,
            "part_band": 2, "part_payload": 5}


def _lsdyna_run(d, *, units="t-mm-s", case=True, dbfsi=True, spcforc=True, d3plot=True,
                log="normal", cfg=None):
    """An infinite-mass LS-DYNA run in ``units``: force = R.inflation_force, a disk whose
    radius follows sqrt(R.inflation_area / pi)."""
    d.mkdir(parents=True, exist_ok=True)
    lf = {"t-mm-s": 1e-3, "kg-m-s": 1.0, "kg-mm-ms": 1e-3}[units]
    tf = {"t-mm-s": 1.0, "kg-m-s": 1.0, "kg-mm-ms": 1e-3}[units]
    ff = {"t-mm-s": 1.0, "kg-m-s": 1.0, "kg-mm-ms": 1e3}[units]     # model force unit [N]
    cfg = cfg or paper_case(case__unit_system=units)
    if case:
        write_case_json(d, cfg, extra={"deck": {"ids": DECK_IDS}})
    f = R.inflation_force(T)
    n = T.size
    tm = T / tf
    if dbfsi:
        surf = {1: {"p": np.full(n, 100.0), "fx": np.zeros(n), "fy": np.zeros(n),
                    "fz": f / ff, "mout": np.zeros(n)},
                2: {"p": np.full(n, 100.0), "fx": np.zeros(n), "fy": np.zeros(n),
                    "fz": 0.7 * f / ff, "mout": np.zeros(n)},
                3: {"p": np.full(n, 100.0), "fx": np.zeros(n), "fy": np.zeros(n),
                    "fz": 0.3 * f / ff, "mout": np.zeros(n)}}
        W.dbfsi(d / "dbfsi", tm, surf)
    if spcforc:   # reaction at the fixed confluence point: minus the line force, 2 % lower
        W.spcforc(d / "spcforc", tm, {7: np.column_stack([np.zeros(n), np.zeros(n),
                                                           -0.98 * f / ff])})
    if d3plot:
        xyz, shells, a_unit = disk_with_vent(radius=1.0, vent=0.1)
        scale = np.sqrt(np.maximum(R.inflation_area(T_D3), 1e-6) / a_unit)
        states = [xyz * s / lf for s in scale]
        W.d3plot(d / "d3plot", states, shells, T_D3 / tf, part_ids=(1,),
                 titles=("canopy disk (MAT_FABRIC membrane)",))
    if log:
        W.messag(d / "messag", end=log, endtim=0.8 / tf, last_t=0.8 / tf if log == "normal"
                 else 0.4 / tf)
    return d


def test_lsdyna_run_in_t_mm_s(tmp_path):
    run = read_run(_lsdyna_run(tmp_path / "im"))
    assert (run.source, run.status, run.case_id) == ("lsdyna", "normal", "paper_dgb_im")
    assert run.unit_system == "t-mm-s" and run.unit_system_source == "case.json"
    # dbfsi comes first in the source order; surface 1 is the canopy per the id plan
    assert "dbfsi: |coupling force| of FSI surface 1 (canopy, from case.json)" in \
        run.force_source
    assert np.allclose(run.time_s, T)
    # dbfsi prints 5 significant digits (%14.4E): 5e-5 relative
    assert np.allclose(run.get("opening_force_n").values, R.inflation_force(T), rtol=6e-5,
                       atol=1e-9)
    assert np.all(run.get("canopy_force_z_n").values >= 0)
    area = run.get("projected_area_m2")
    assert np.allclose(area.native_time_s, T_D3, atol=1e-7)
    err = np.abs(area.native_values - R.inflation_area(T_D3))
    assert np.all(err <= run.area_error_m2 + 1e-6 * R.AREA_M2)   # + float32 coordinates
    assert run.termination_time_s == pytest.approx(0.8) and run.last_time_s == pytest.approx(
        0.8)
    m = inflation_metrics(run)
    assert m.peak_force_n == pytest.approx(R.PEAK_N, rel=1e-3)
    assert m.fill_time_s == pytest.approx(R.FILL_S, abs=0.01)
    assert m.cd0 == pytest.approx(0.55, abs=0.005)


def test_without_case_json(tmp_path):
    d = _lsdyna_run(tmp_path / "bare", units="kg-m-s", case=False)
    with pytest.warns(UserWarning, match="unit system not declared"):
        run = read_run(d)
    assert run.case is None and run.parameters == {} and run.case_id == "bare"
    # surface 1 is recognised as the union of surfaces 2 and 3
    assert "FSI surface 1, equal to the sum of the other surfaces 2, 3" in run.force_source
    assert any("free-stream direction unknown" in n for n in run.notes)
    assert any(m.startswith("case.json") for m in run.missing)
    m = inflation_metrics(run)
    assert math.isnan(m.cd0) and m.peak_force_n == pytest.approx(R.PEAK_N, rel=1e-3)
    assert any("no case.json" in r for r in m.reasons)


def test_user_unit_system_and_axis(tmp_path):
    d = _lsdyna_run(tmp_path / "ms", units="kg-mm-ms", case=False, dbfsi=False)
    run = read_run(d, unit_system="kg-mm-ms", axis=(1, 0, 0))
    assert run.unit_system_source == "user" and run.axis == (1.0, 0.0, 0.0)
    assert np.allclose(run.time_s, T)
    # spcforc in kN: the line force is minus the reaction
    assert np.allclose(run.get("canopy_force_z_n").values, 0.98 * R.inflation_force(T),
                       rtol=6e-5, atol=1e-6)
    # a flat disk seen edge-on
    assert np.all(run.get("projected_area_m2").native_values < 1e-6)


def test_force_source_order(tmp_path):
    cfg = paper_case()
    n = T.size
    f = R.inflation_force(T)
    d = _lsdyna_run(tmp_path / "order", units="kg-m-s", dbfsi=False, spcforc=True,
                    d3plot=False)
    W.secforc(d / "secforc", T, {
        1: {"f": np.column_stack([np.zeros(n), np.zeros(n), -f]), "m": np.zeros((n, 3)),
            "c": np.zeros((n, 3)), "area": np.ones(n)},
        2: {"f": np.zeros((n, 3)), "m": np.zeros((n, 3)), "c": np.zeros((n, 3)),
            "area": np.ones(n)}}, titles={1: "", 2: "cut through the lines"})
    run = read_run(d)
    assert "secforc: total_force of section 2 (titled 'cut through the lines')" in \
        run.force_source
    (d / "secforc").unlink()
    g = cfg.geometry
    cos_t = math.cos(math.asin(g.disk_diameter_m / 2 / g.line_length_m))
    W.elout_beams(d / "elout", T, {100 + k: f / (24 * cos_t) for k in range(24)})
    run = read_run(d)
    assert "elout: axial, 24 lines x mean of 24 listed elements x cos(" in run.force_source
    assert np.allclose(run.get("opening_force_n").values, f, rtol=1e-3, atol=0.5)
    assert "canopy_force_z_n" not in run.series       # tensions have no direction
    (d / "elout").unlink()
    run = read_run(d)
    assert run.force_source.startswith("spcforc: |SPC reaction|")


def test_finite_mass_payload_m_a_minus_g(tmp_path):
    cfg = paper_case(case__kind="finite_mass", payload__mass_kg=200.0)
    d = tmp_path / "fm"
    d.mkdir()
    write_case_json(d, cfg, extra={"deck": {"ids": DECK_IDS}})
    n = T.size
    a_z = R.inflation_force(T) / 200.0 - 9.80665      # riser pull up, gravity down
    body = {"x": np.zeros((n, 3)), "d": np.zeros((n, 6)),
            "v": np.column_stack([np.zeros((n, 2)), -28.6 + np.cumsum(a_z) * 2e-3,
                                  np.zeros((n, 3))]),
            "a": np.column_stack([np.zeros((n, 2)), a_z, np.zeros((n, 3))])}
    W.rbdout(d / "rbdout", T, {5: body})
    run = read_run(d)
    assert "rbdout: payload m (a - g) of rigid body 5, m = 200 kg" in run.force_source
    # rbdout prints 5 significant digits (%12.4E)
    assert np.allclose(run.get("opening_force_n").values, R.inflation_force(T), rtol=2e-4,
                       atol=0.05)
    assert run.has("payload_velocity_z_m_s") and run.status == "unknown"


def test_bad_files_are_reported_and_the_rest_still_reads(tmp_path):
    d = _lsdyna_run(tmp_path / "bad", units="kg-m-s")
    lines = (d / "dbfsi").read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.strip().startswith("time=")) + 1
    lines[k] = lines[k][:30]
    (d / "dbfsi").write_text("\n".join(lines) + "\n")
    (d / "glstat").write_text("")
    (d / "binout").write_text("this is not a binout\n")
    run = read_run(d)
    problems = " | ".join(run.problems)
    assert f"dbfsi line {k + 1}: expected 6 values" in problems
    assert "glstat: empty file" in problems and "binout: not a binout" in problems
    # dbfsi lost: the next source in the order, spcforc, gives the force
    assert run.force_source.startswith("spcforc") and run.has("projected_area_m2")


def test_error_and_killed_runs(tmp_path):
    err = read_run(_lsdyna_run(tmp_path / "err", units="kg-m-s", log="error"))
    assert err.status == "error"
    killed = read_run(_lsdyna_run(tmp_path / "killed", units="kg-m-s", log="killed"))
    assert killed.status == "incomplete" and "50.0 %" in killed.message


def test_empty_directory(tmp_path):
    with pytest.raises(ReadError, match="no LS-DYNA or embedded-model results"):
        read_run(tmp_path)
    with pytest.raises(ReadError, match="no such run directory"):
        read_run(tmp_path / "missing" / "x")


def test_embedded_run_is_the_same_result(tmp_path):
    cfg = paper_case()
    d = R.write_embedded(tmp_path / "emb", cfg, R.embedded_columns(T))
    run = read_run(d)
    assert (run.source, run.status, run.unit_system) == ("embedded", "normal", "SI")
    assert set(run.series) >= {"opening_force_n", "canopy_force_x_n", "canopy_force_y_n",
                               "canopy_force_z_n", "projected_area_m2", "canopy_moment_y_n_m"}
    assert np.allclose(run.get("opening_force_n").values, R.inflation_force(T), rtol=1e-9)
    assert "source embedded" in run.force_source and run.moment_reference == "confluence point"
    assert run.parameters["flow.speed_m_s"] == cfg.flow.speed_m_s


@pytest.mark.parametrize(("edit", "match"), [
    (lambda d: d.update(format="other"), "not an embedded-model result"),
    (lambda d: d.update(format_version=9), "format_version 9"),
    (lambda d: d.update(status="done"), "'status' must be"),
])
def test_embedded_header_errors(tmp_path, edit, match):
    d = R.write_embedded(tmp_path / "e", paper_case(), R.embedded_columns(T[:20]))
    doc = json.loads((d / "embedded_result.json").read_text())
    edit(doc)
    (d / "embedded_result.json").write_text(json.dumps(doc))
    with pytest.raises(ReadError, match=match):
        read_run(d)


def test_embedded_history_errors(tmp_path):
    d = R.write_embedded(tmp_path / "e", paper_case(), R.embedded_columns(T[:20]))
    hist = d / "embedded_history.csv"
    lines = hist.read_text().splitlines()
    lines[5] = lines[5].replace(lines[5].split(",")[1], "abc", 1)
    hist.write_text("\n".join(lines) + "\n")
    with pytest.raises(ReadError, match=r"embedded_history.csv line 6: column "
                                        r"'opening_force_n' is not a number"):
        read_run(d)
    hist.write_text("time_s,opening_force_n\n0,1\n")
    with pytest.raises(ReadError, match="required columns missing: canopy_force_x_n"):
        read_run(d)


def test_embedded_error_without_history(tmp_path):
    d = R.write_embedded(tmp_path / "e", paper_case(), R.embedded_columns(T[:20]),
                         status="error", message="integrator failed at t = 0.1 s")
    (d / "embedded_history.csv").unlink()
    run = read_run(d)
    assert run.status == "error" and run.message.startswith("integrator failed")
    assert run.time_s.size == 0 and not run.has("opening_force_n")


def test_binout_refusals(tmp_path, shared_fixtures):
    (tmp_path / "binout").write_bytes(b"")
    with pytest.raises(ReadError, match=r"empty file \(0 bytes\); not a binout"):
        read_binout(tmp_path / "binout")
    (tmp_path / "binout").write_text("glstat\n")
    with pytest.raises(ReadError, match="not a binout"):
        read_binout(tmp_path / "binout")
    real = read_binout(shared_fixtures / "ansys__example-data/result_files/binout/"
                                         "binout_glstat")
    assert real["glstat"].n_times == 251 and real["rwforc/forces"].n_times == 271


def test_real_binout_secforc(shared_fixtures):
    # a source without a licence: only in the shared fixtures folder
    secforc = read_binout(shared_fixtures / "scheckmate__test_fe_simulation/binout")["secforc"]
    assert secforc.n_times == 1000 and secforc.legend == {1: "Force"}
    assert secforc.channel("total_force").values.shape == (1000, 1)
