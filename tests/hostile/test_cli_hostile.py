"""Hostile inputs to the CLI outside ``parafsi post``: each gives one ``error:`` line, exit 2,
no traceback (issue: "Clear errors instead of tracebacks", "range checks")."""

from __future__ import annotations

import pytest

from ._cli import AREA, CASE, GPS, TABLE, WIND, assert_one_error, run_cli, write_geojson

PREDICT = ["predict", "--case", CASE, "--table", TABLE, "--wind", WIND,
           "--release", "40.0,116.0,146", "--samples", "20"]
WATCH = ["watch", "--case", CASE, "--table", TABLE, "--predictor", "analytic", "--no-png",
         "--speed", "max", "--max-fixes", "3"]
SQUARE = [[116.0, 40.0], [116.001, 40.0], [116.001, 40.001], [116.0, 40.001], [116.0, 40.0]]


def _case(tmp_path, text: str, name="case.toml"):
    p = tmp_path / name
    p.write_text(CASE.read_text(encoding="utf-8") + "\n" + text, encoding="utf-8")
    return p


def _replace(tmp_path, old: str, new: str):
    text = CASE.read_text(encoding="utf-8")
    assert old in text
    p = tmp_path / "case.toml"
    p.write_text(text.replace(old, new), encoding="utf-8")
    return p


def test_non_utf8_case_file(tmp_path, capsys):
    p = tmp_path / "case.toml"
    p.write_bytes(b"[case]\nname = \"caf\xe9\"\n")
    code, _, err = run_cli(["decks", p, "-o", tmp_path / "d"], capsys)
    assert_one_error(code, err, "not UTF-8", "0xe9", "line 2")
    assert not (tmp_path / "d").exists()


def test_zero_byte_case_file(tmp_path, capsys):
    p = tmp_path / "case.toml"
    p.write_bytes(b"")
    code, _, err = run_cli(["mesh", p, "-o", tmp_path / "m"], capsys)
    assert_one_error(code, err, "is empty", "0 bytes")


def test_non_utf8_wind_csv(tmp_path, capsys):
    w = tmp_path / "wind.csv"
    w.write_bytes(WIND.read_bytes().replace(b"# Illustrative", b"# Illustr\xff\xfetive"))
    code, _, err = run_cli([*PREDICT[:5], "--wind", w, *PREDICT[7:], "-o", tmp_path / "p"],
                           capsys)
    assert_one_error(code, err, "wind profile", "not UTF-8")


def test_non_utf8_geojson(tmp_path, capsys):
    g = tmp_path / "area.geojson"
    g.write_bytes(AREA.read_bytes().replace(b"example landing field", b"ex\x80mple"))
    code, _, err = run_cli([*PREDICT, "--area", g, "-o", tmp_path / "p"], capsys)
    assert_one_error(code, err, "landing area", "not UTF-8")


def test_non_utf8_case_json(tmp_path, capsys):
    d = tmp_path / "deck"
    d.mkdir()
    (d / "case.json").write_bytes(b'{"format": "\xc3\x28"}')
    code, out, err = run_cli(["solve", d], capsys)
    # solve reports each case's failure in its table and exits 1 (some cases failed)
    assert code == 1 and "Traceback" not in out + err
    assert "case description" in out and "is not UTF-8 text: byte 0xc3 at offset 12" in out


@pytest.mark.parametrize("ring, needle", [
    ('{"type": "Polygon", "coordinates": [[[116.0, NaN], [116.001, 40.0], [116.001, 40.001],'
     ' [116.0, 40.0]]]}', "NaN"),
    ([[40.0, 116.0], [40.0, 116.001], [40.001, 116.001], [40.001, 116.0], [40.0, 116.0]],
     "looks like [lat, lon]"),
    ([[200.0, 40.0], [200.001, 40.0], [200.001, 40.001], [200.0, 40.0]], "outside longitude"),
    ([[10.0, 40.0], [10.001, 40.0], [10.001, 40.001], [10.0, 40.0]], "km from the release"),
])
def test_bad_geojson_coordinates(tmp_path, capsys, ring, needle):
    g = write_geojson(tmp_path / "area.geojson", ring)
    code, _, err = run_cli([*PREDICT, "--area", g, "-o", tmp_path / "p"], capsys)
    assert_one_error(code, err, needle)
    if needle == "km from the release":   # watch's frame is the area's own: NO-GO, far away
        return
    code, _, err = run_cli([*WATCH, "--gps", GPS, "--wind", WIND, "--area", g,
                            "-o", tmp_path / "w"], capsys)
    assert_one_error(code, err)


@pytest.mark.parametrize("cmd", ["mesh", "decks"])
def test_empty_output_folder(tmp_path, capsys, cmd, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli([cmd, CASE, "-o", ""], capsys)
    assert_one_error(code, err, "must name a folder")
    assert list(tmp_path.iterdir()) == []


def test_empty_output_folder_predict_and_fit(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli([*PREDICT, "-o", ""], capsys)
    assert_one_error(code, err, "must name a folder")
    code, _, err = run_cli(["fit", tmp_path, "-o", " "], capsys)
    assert_one_error(code, err, "must name a folder")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("old, new, needle", [
    ("canopy_element_size_m = 0.05", "canopy_element_size_m = 1e-9",
     "mesh.canopy_element_size_m: about"),
    ("core_cell_size_m = 0.04", "core_cell_size_m = 1e-9", "air_box.core_cell_size_m: about"),
    ("d3plot_interval_s = 0.01", "d3plot_interval_s = 5.0", "'d3plot_interval_s' (5 s)"),
    ("history_interval_s = 0.001", "history_interval_s = 2.0", "'history_interval_s' (2 s)"),
    ("speed_m_s = 28.6 ", "speed_m_s = 1e6 ", "'speed_m_s' must lie in"),
])
def test_absurd_case_values_refused_before_work(tmp_path, capsys, old, new, needle):
    case = _replace(tmp_path, old, new)
    for cmd in ("mesh", "decks"):
        code, _, err = run_cli([cmd, case, "-o", tmp_path / cmd], capsys)
        assert_one_error(code, err, needle)
        assert not (tmp_path / cmd).exists()


def test_absurd_sample_count(tmp_path, capsys):
    code, _, err = run_cli([*PREDICT[:-2], "--samples", "10000000", "-o", tmp_path / "p"],
                           capsys)
    assert_one_error(code, err, "n_samples", "1000000")
    code, _, err = run_cli([*WATCH[:5], "--samples", "10000000", "--gps", GPS, "--wind", WIND,
                            "--area", AREA, "--ground-altitude", "50", "-o", tmp_path / "w"],
                           capsys)
    assert_one_error(code, err, "n_samples")


def test_alpha_step_too_fine(tmp_path, capsys):
    code, _, err = run_cli(["fit", tmp_path, "-o", tmp_path / "t", "--alpha-step-deg", "1e-6"],
                           capsys)
    assert_one_error(code, err, "--alpha-step-deg", "rows")


@pytest.mark.parametrize("extra, needle", [
    (["--gps", "udp://127.0.0.1:99999"], "[0, 65535]"),
    (["--gps", GPS, "--http-port", "70000"], "[0, 65535]"),
    (["--gps", GPS, "--release-latency", "1e6"], "release_latency_s"),
    (["--gps", GPS, "--release-latency", "-1"], "release_latency_s"),
])
def test_watch_argument_ranges(tmp_path, capsys, extra, needle):
    code, _, err = run_cli([*WATCH, *extra, "--wind", WIND, "--area", AREA,
                            "--ground-altitude", "50", "-o", tmp_path / "w"], capsys)
    assert_one_error(code, err, needle)


@pytest.mark.parametrize("release, extra, needle", [
    ("40.0,116.0,146", ["--release-velocity", "1e6,0,0"], "release speed"),
    ("40.0,400.0,146", [], "longitude_deg"),
    ("40.0,116.0,0.5", [], "payload's length below the hinge"),
    ("40.0,116.0,1e7", [], "height_m"),
])
def test_predict_release_ranges(tmp_path, capsys, release, extra, needle):
    code, _, err = run_cli([*PREDICT[:7], "--release", release, *extra, "--samples", "20",
                            "-o", tmp_path / "p"], capsys)
    assert_one_error(code, err, needle)


@pytest.mark.parametrize("circle, needle", [
    ("40,400,100", "longitude_deg"),
    ("116,40,100", "latitude_deg"),
    ("40,100,100", "km from the release"),
])
def test_predict_area_circle_ranges(tmp_path, capsys, circle, needle):
    code, _, err = run_cli([*PREDICT, "--area-circle", circle, "-o", tmp_path / "p"], capsys)
    assert_one_error(code, err, needle)


def test_absurd_wind_speed(tmp_path, capsys):
    w = tmp_path / "wind.csv"
    w.write_text("altitude_agl_m,speed_m_s,direction_deg\n10,5,270\n100,999,270\n",
                 encoding="utf-8")
    code, _, err = run_cli([*PREDICT[:5], "--wind", w, *PREDICT[7:], "-o", tmp_path / "p"],
                           capsys)
    assert_one_error(code, err, "plausible limit of 150 m/s", "999")


def test_ctrl_c_in_decks_prints_no_traceback(tmp_path, capsys, monkeypatch):
    import parafsi.lsdyna_decks.sweep as sweep

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep, "write_sweep", interrupted)
    code, _, err = run_cli(["decks", CASE, "-o", tmp_path / "d"], capsys)
    assert code == 130
    assert "Traceback" not in err and err.count("error:") == 1 and "interrupted" in err
