"""ASCII time-history parsers: real files, files written per the format notes, defects."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from parafsi import ReadError
from parafsi.postprocess import ASCII_FORMATS, read_ascii, read_binout
from parafsi.postprocess._numbers import parse_numbers

from . import writers as W

T1 = "scheckmate__test_fe_simulation/Element_Types/01_Shell/T1_NIP3"
R16 = "_transcribed_excerpts/praveenvenky110395__LS-DYNA-Crimping-Simulation/results"
TIMES = np.array([0.0, 1.0e-3, 2.0e-3, 3.0e-3])


def _printed_precision(binary, ascii_values):
    """Half a unit of the 6th significant digit (E format with 5 decimals), + roundoff."""
    mag = np.where(binary == 0, 0.0, np.floor(np.log10(np.abs(np.where(binary == 0, 1,
                                                                           binary)))))
    return 0.5 * 10.0 ** (mag - 5) * (1 + 1e-6) + 1e-30


def test_number_tokens():
    vals, n_ovf = parse_numbers("0.00000E+00-9.81000E-03 1.23456-100-2.5+101 ***** NaN "
                                "-Infinity 1.0D+03 42")
    assert vals[:5] == [0.0, -9.81e-3, 1.23456e-100, -2.5e101, vals[4]]
    assert np.isnan(vals[4]) and n_ovf == 1
    assert np.isnan(vals[5]) and vals[6] == -np.inf and vals[7:] == [1000.0, 42.0]


@pytest.mark.parametrize("name", ["glstat", "nodout"])
def test_real_ascii_matches_binout_to_printed_precision(shared_fixtures, name):
    run = shared_fixtures / T1
    ascii_h = read_ascii(run / name)
    binary = read_binout(run / "binout")[name]
    assert ascii_h.n_times == binary.n_times == 101
    assert np.all(np.abs(ascii_h.time - binary.time) <= _printed_precision(binary.time,
                                                                          ascii_h.time))
    assert set(ascii_h.channels) <= set(binary.channels)
    for q, ch in ascii_h.channels.items():
        b = binary.channels[q]
        if ch.ids is not None:
            assert np.array_equal(ch.ids, b.ids), q
        diff = np.abs(ch.values - b.values)
        tol = _printed_precision(b.values, ch.values)
        assert np.all(diff <= tol), (q, float((diff - tol).max()))


def test_real_nodout_touching_numbers_and_crlf(shared_fixtures):
    raw = (shared_fixtures / T1 / "nodout").read_bytes()
    assert b"\r\n" in raw and b"E+00-9.81000E-03" in raw
    h = read_ascii(shared_fixtures / T1 / "nodout")
    assert np.allclose(h.channel("z_acceleration").values[0], -9.81e-3)
    assert list(h.channel("x_coordinate").ids) == [5, 6, 9, 11]
    assert h.legend == {5: "", 6: "", 9: "", 11: ""}


def test_r16_glstat_extra_lines(shared_fixtures):
    h = read_ascii(shared_fixtures / R16 / "glstat.excerpt", file_type="glstat")
    assert h.n_times == 2
    assert np.allclose(h.channel("added_mass").values, 0.28468e-3)
    assert np.allclose(h.channel("percent_increase").values, 0.22936e5)
    assert {"drilling_energy", "dissipated_kinetic_energy", "num_bad_shells",
            "hourglass_energy"} <= set(h.channels)
    assert "R16" in h.version


def test_r16_rcforc_surfa_surfb_moments(shared_fixtures):
    h = read_ascii(shared_fixtures / R16 / "rcforc.excerpt", file_type="rcforc")
    assert h.meta["single_surface_ids"] == [3, 4]
    assert list(h.channel("surfa_x_force").ids) == [1, 2, 5, 6, 7]
    assert h.legend[1] == "FERRULE_TO_ANVIL"
    assert np.allclose(h.time, [0.0, 1.298e-1, 1.300e-1])
    assert h.channel("surfa_y_force").column(1)[1] == pytest.approx(5.78648e3)
    assert h.channel("surfb_x_moment").column(1)[1] == pytest.approx(1.42286e4)
    # the two sides of one contact are equal and opposite (to printed precision)
    a, b = h.channel("surfa_y_force").values, h.channel("surfb_y_force").values
    assert np.allclose(a, -b, rtol=1e-5)


def test_old_rcforc_master_slave(tmp_path):
    lines = W.header() + [f"  slave {1:11d} time{W.e(t, 12)}  x {W.e(1.0 + t, 12)}  y "
                          f"{W.e(-2.0, 12)}  z {W.e(3.0e-101, 12)} mass {W.e(0.5, 12)}\n"
                          f"  master{1:11d} time{W.e(t, 12)}  x {W.e(-1.0 - t, 12)}  y "
                          f"{W.e(2.0, 12)}  z {W.e(-3.0e-101, 12)} mass {W.e(0.5, 12)}"
                          for t in TIMES]
    h = read_ascii(W.write(tmp_path / "rcforc", "\n".join(lines).split("\n")))
    assert np.allclose(h.channel("surfa_x_force").values[:, 0], 1.0 + TIMES)
    assert np.allclose(h.channel("surfb_x_force").values[:, 0], -1.0 - TIMES)
    assert h.channel("surfa_z_force").values[0, 0] == pytest.approx(3.0e-101)


def test_spcforc_crlf_touching_and_three_digit_exponent(tmp_path):
    f = {7: np.array([[0.0, -1.5e-120, -1600.0 * k] for k in range(len(TIMES))]),
         8: np.array([[-2.0, 3.0, -40.0 * k] for k in range(len(TIMES))])}
    path = W.spcforc(tmp_path / "spcforc", TIMES, f, crlf=True,
                     moments={8: np.ones((len(TIMES), 3))})
    text = path.read_bytes()
    assert b"\r\n" in text and b"-1.5000-120" in text
    h = read_ascii(path)
    assert np.allclose(h.time, TIMES)
    assert np.allclose(h.channel("z_resultant").values, -1640.0 * np.arange(len(TIMES)))
    assert h.channel("y_force").column(7)[1] == pytest.approx(-1.5e-120)
    assert list(h.channel("x_moment").ids) == [8]


@pytest.mark.parametrize("layout", ["converter", "rows"])
def test_dbfsi_layouts(tmp_path, layout):
    n = len(TIMES)
    surf = {1: {"p": np.full(n, 120.0), "fx": np.zeros(n), "fy": -np.ones(n),
                "fz": 1600.0 * np.arange(n), "mout": np.full(n, 1e-3), "my": np.full(n, 5.0)},
            2: {"p": np.full(n, 80.0), "fx": np.ones(n), "fy": np.zeros(n),
                "fz": 800.0 * np.arange(n), "mout": np.zeros(n)}}
    h = read_ascii(W.dbfsi(tmp_path / "dbfsi", TIMES, surf, layout=layout))
    assert np.allclose(h.time, TIMES)
    assert list(h.channel("z_force").ids) == [1, 2]
    assert np.allclose(h.channel("z_force").values, [[1600 * k, 800 * k] for k in range(n)])
    assert np.allclose(h.channel("pressure").column(2), 80.0)
    assert h.channel("pressure").dimension == "pressure"
    if layout == "converter":
        assert np.allclose(h.channel("temperature").values, 293.0)
    else:
        assert np.allclose(h.channel("y_moment").column(1), 5.0)


def test_sbtout_belts_rings_retractors(tmp_path):
    n = len(TIMES)
    h = read_ascii(W.sbtout(tmp_path / "sbtout", TIMES,
                            {11: (60.0 * np.arange(n), np.full(n, 2.72)),
                             12: (61.0 * np.arange(n), np.full(n, 2.73))},
                            rings={1: np.linspace(0, 0.1, n)},
                            retractors={5: (np.zeros(n), np.full(n, 7.0))}))
    assert list(h.channel("belt_force").ids) == [11, 12]
    assert np.allclose(h.channel("belt_force").column(12), 61.0 * np.arange(n))
    assert np.allclose(h.channel("belt_length").column(11), 2.72)
    assert np.allclose(h.channel("ring_slip").values[:, 0], np.linspace(0, 0.1, n))
    assert np.allclose(h.channel("retractor_force").values, 7.0)


def test_rbdout_global_and_local(tmp_path):
    n = len(TIMES)
    body = {"x": np.tile([0.0, 0.0, -3.0], (n, 1)), "d": np.zeros((n, 6)),
            "v": np.column_stack([np.zeros((n, 2)), -28.0 + TIMES, np.zeros((n, 3))]),
            "a": np.column_stack([np.zeros((n, 2)), np.full(n, -9.81), np.zeros((n, 3))])}
    h = read_ascii(W.rbdout(tmp_path / "rbdout", TIMES, {5: body, 9: body}, nodal=(9,)))
    assert h.meta["nodal_rigid_bodies"] == [9]
    assert np.allclose(h.channel("global_vz").column(5), -28.0 + TIMES)
    assert np.allclose(h.channel("global_az").values, -9.81)
    assert np.allclose(h.channel("local_vz").column(9), -28.0 + TIMES)
    assert np.allclose(h.channel("dircos_22").values, 1.0)
    assert h.channel("global_rvx").dimension == "angular_velocity"


def test_secforc_picks_values_by_line(tmp_path):
    n = len(TIMES)
    sec = {1: {"f": np.column_stack([np.zeros(n), np.zeros(n), -1600.0 * np.arange(n)]),
               "m": np.zeros((n, 3)), "c": np.tile([0, 0, -2.5], (n, 1)),
               "area": np.full(n, 0.01)}}
    h = read_ascii(W.secforc(tmp_path / "secforc", TIMES, sec, titles={1: "line cut"}))
    assert h.legend == {1: "line cut"}
    assert np.allclose(h.channel("total_force").values[:, 0], 1600.0 * np.arange(n))
    assert np.allclose(h.channel("z_centroid").values, -2.5)
    assert h.meta["frames"] == {1: "global system"}


def test_elout_matsum_nodfor_jntforc(tmp_path):
    n = len(TIMES)
    el = read_ascii(W.elout_beams(tmp_path / "elout", TIMES, {101: 70.0 * np.arange(n),
                                                              102: -1.0 * np.arange(n)}))
    assert np.allclose(el.channel("axial").column(101), 70.0 * np.arange(n))
    assert np.allclose(el.channel("axial").column(102), -np.arange(n))
    ms = read_ascii(W.matsum(tmp_path / "matsum", TIMES, {
        1: {"ie": np.arange(n) * 1.0, "ke": np.arange(n) * 2.0,
            "mom": np.tile([0, 0, -5.0], (n, 1)), "mass": np.zeros(n)},
        5: {"ie": np.zeros(n), "ke": np.arange(n) * 3.0, "mom": np.tile([0, 0, -7.0], (n, 1)),
            "mass": np.full(n, 1e-3)}}))
    assert np.allclose(ms.channel("kinetic_energy").column(5), 3.0 * np.arange(n))
    assert np.allclose(ms.channel("z_momentum").column(1), -5.0)
    assert ms.channel("mass").dimension == "mass"
    nf = read_ascii(W.nodfor(tmp_path / "nodfor", TIMES, {
        1: {3: np.tile([1.0, 0, -2.0], (n, 1)), 4: np.tile([1.0, 0, -3.0], (n, 1))}}))
    assert np.allclose(nf.channel("z_total").values[:, 0], -5.0)
    assert list(nf.channel("z_force").ids) == [3, 4]
    jf = read_ascii(W.jntforc(tmp_path / "jntforc", TIMES, {2: np.tile([3.0, 4.0, 0.0],
                                                                       (n, 1))}))
    assert np.allclose(jf.channel("resultant_force").values[:, 0], 5.0)


def test_every_registered_format_is_exercised():
    tested = {"glstat", "nodout", "rcforc", "spcforc", "dbfsi", "sbtout", "rbdout",
              "secforc", "elout", "matsum", "nodfor", "jntforc",
              # exercised in test_truth.py
              "abstat", "slefsi", "sleout", "swforc", "deforc", "ncforc", "bndout"}
    assert set(ASCII_FORMATS) == tested


def _spc(tmp_path, **kw):
    f = {7: np.array([[0.0, 1.0, -100.0 * (k + 1)] for k in range(len(TIMES))])}
    return W.spcforc(tmp_path / "spcforc", TIMES, f, **kw)


def test_asterisks_become_nan_with_a_warning(tmp_path):
    p = _spc(tmp_path)
    text = p.read_text().replace("-2.0000E+02", "***********", 1)
    p.write_text(text)
    with pytest.warns(UserWarning, match=r"spcforc: 1 overflowed fields"):
        h = read_ascii(p)
    assert np.isnan(h.channel("z_force").values[1, 0])


def test_truncated_file_keeps_complete_records(tmp_path):
    p = _spc(tmp_path)
    text = p.read_text()
    p.write_text(text[: text.rindex("force resultants") + 25])  # cut inside the last line
    notes: list[str] = []
    with pytest.warns(UserWarning, match=r"spcforc line \d+: last spcforc record \(time "
                                         r"0\.003\) is incomplete"):
        h = read_ascii(p, notes=notes)
    assert h.n_times == 3 and len(notes) == 1


def test_record_missing_lines_at_the_end_is_dropped(tmp_path):
    p = _spc(tmp_path)
    lines = p.read_text().splitlines()
    p.write_text("\n".join(lines[:-1]) + "\n")         # last resultant line lost
    with pytest.warns(UserWarning, match="incomplete"):
        assert read_ascii(p).n_times == 3


def test_corrupted_line_names_file_and_line(tmp_path):
    p = _spc(tmp_path)
    lines = p.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if "node=" in ln)
    lines[k] = lines[k][:40]                            # two of three values lost
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(ReadError, match=rf"spcforc line {k + 1}: expected 3 forces, found"):
        read_ascii(p)


@pytest.mark.parametrize(("content", "match"), [
    (b"", r"empty file \(0 bytes\)"),
    (b"\n  \n", "empty file"),
    ("\n".join(W.header()).encode(), "spcforc holds only its header lines"),
    ("\n".join([*W.header(), "{BEGIN LEGEND", " Entity #   Title", "   1  a"]).encode(),
     r"legend block opened but never closed"),
])
def test_empty_and_broken_files(tmp_path, content, match):
    p = tmp_path / "spcforc"
    p.write_bytes(content)
    with pytest.raises(ReadError, match=match):
        read_ascii(p)


def test_unknown_format_lists_the_known_ones(tmp_path):
    p = tmp_path / "ssstat"
    p.write_text("x\n")
    with pytest.raises(ReadError, match=r"Unknown ASCII result format 'ssstat'.*glstat"):
        read_ascii(p)


def test_nan_values_read_without_warning(tmp_path):
    p = _spc(tmp_path)
    text = p.read_text().replace("-4.0000E+02", "        NaN", 1)
    p.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        h = read_ascii(p)
    assert np.isnan(h.channel("z_force").column(7)[3])
    assert h.channel("z_resultant").values[3] == -400.0
