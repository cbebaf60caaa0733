"""``parafsi watch``: replay of the example log, the Monte Carlo predictor, live UDP with the
local web page, Ctrl-C, and one-line errors."""

from __future__ import annotations

import datetime as dt
import json
import math
import signal
import socket
import threading
import time
import urllib.request
from pathlib import Path

import pytest

from parafsi.cli import main
from parafsi.groundstation import format_gga, format_rmc, read_landing_area

REPO = Path(__file__).resolve().parents[2]
EX = REPO / "examples"
BASE = ["watch", "--case", str(EX / "paper_dgb.toml"), "--table", str(EX / "aero_table")]
AREA = ["--area", str(EX / "landing_area.geojson"), "--ground-altitude", "50"]


def _lines(out: str) -> list[dict]:
    return [json.loads(x) for x in out.splitlines() if x.strip()]


def test_replay_of_the_example_log(tmp_path, capsys):
    out = tmp_path / "w"
    code = main([*BASE, "--gps", str(EX / "balloon_drift.nmea"), "--wind",
                 str(EX / "wind_profile.csv"), *AREA, "--speed", "max",
                 "--predictor", "analytic", "-o", str(out)])
    cap = capsys.readouterr()
    assert code == 0
    recs = _lines(cap.out)
    assert all(r["type"] == "decision" for r in recs)
    fixes = [r for r in recs if r["trigger"] == "fix"]
    # The generator's log: 121 epochs, 5 of them in the 5 s gap.
    assert len(fixes) == 116
    codes = [r["code"] for r in recs]
    assert "stale_fix" in codes and "no_velocity" in codes
    go = [r for r in recs if r["decision"] == "GO"]
    assert go, "the example's predicted circle crosses the landing field"
    # Every GO has >= 80 % of its circle inside the field (75 % while held), checked
    # independently from the printed centre and radius; they are rounded to 1 cm, which moves
    # the overlap of an ~8 m circle by up to ~2e-3.
    area = read_landing_area(EX / "landing_area.geojson", ground_altitude_m=50.0)
    for r in go:
        f = area.overlap(r["impact_north_m"], r["impact_east_m"], r["radius_m"])
        assert f >= 0.75 - 2e-3 and r["overlap"] == pytest.approx(f, abs=2e-3)
    assert "watch: end_of_replay" in cap.err and "garbage 13" in cap.err
    assert "p95" in cap.err
    # the table uncertainty the analytic predictor uses, with its size
    assert "table uncertainties in the circle (analytic predictor" in cap.err
    assert "C_T: +-0.03 (5.5 %)" in cap.err and "C_N:" not in cap.err
    logged = (out / "decisions.jsonl").read_text().splitlines()
    assert logged[1:-1] == cap.out.splitlines()
    n_in = sum(1 for x in (out / "input.jsonl").read_text().splitlines()
               if json.loads(x)["type"] == "input")
    assert n_in == len((EX / "balloon_drift.nmea").read_bytes().splitlines())
    assert (out / "live.png").stat().st_size > 1000


@pytest.mark.slow   # the first Monte Carlo call compiles the numba kernels (~50 s when cold)
def test_monte_carlo_predictor_states_its_sample_count(tmp_path, capsys):
    code = main([*BASE, "--gps", str(EX / "balloon_drift.nmea"), "--wind",
                 str(EX / "wind_profile.csv"), *AREA, "--speed", "max", "--no-png",
                 "--samples", "16", "--max-fixes", "4", "-o", str(tmp_path / "w")])
    cap = capsys.readouterr()
    assert code == 0
    recs = _lines(cap.out)
    assert len(recs) == 4
    assert recs[-1]["predictor"] == "montecarlo" and recs[-1]["samples"] == 16
    assert recs[-1]["radius_probability"] == 0.95
    # 146 m with the example case takes 6.2 s (the seed's test 1: 6.19 s).
    assert recs[-1]["fall_time_s"] == pytest.approx(6.19, abs=0.15)
    assert "16 samples" in cap.err
    # every table uncertainty the Monte Carlo draws, with its size and where n came from
    for name in ("C_T:", "C_N:", "C_m:", "opening drag-area ratio:", "fill time:"):
        assert name in cap.err
    assert "explicit override n = 4.965" in cap.err


def _free_port(kind=socket.SOCK_DGRAM) -> int:
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _epoch(k: int) -> bytes:
    area = read_landing_area(EX / "landing_area.geojson", ground_altitude_m=50.0)
    lat, lon, alt = area.frame.from_ground_ned(-200.0 + 3.0 * k, 0.0, -146.0)
    tod = 36000.0 + k
    return (format_rmc(time_of_day_s=tod, date=dt.date(2024, 5, 3), lat_rad=float(lat),
                       lon_rad=float(lon), speed_m_s=3.0, course_rad=0.0) + "\r\n"
            + format_gga(time_of_day_s=tod, lat_rad=float(lat), lon_rad=float(lon),
                         altitude_msl_m=float(alt)) + "\r\n").encode()


def test_live_udp_with_local_web_page(tmp_path, capsys):
    udp, http = _free_port(), _free_port(socket.SOCK_STREAM)
    pages = []

    def feed():
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
            time.sleep(0.5)
            for k in range(5):
                tx.sendto(_epoch(k), ("127.0.0.1", udp))
                time.sleep(0.1)
            time.sleep(0.6)                    # let the view draw the last frame
            with urllib.request.urlopen(f"http://127.0.0.1:{http}/index.html",
                                        timeout=5) as resp:
                pages.append(resp.read().decode())

    th = threading.Thread(target=feed, daemon=True)
    th.start()
    code = main([*BASE, "--gps", f"udp://127.0.0.1:{udp}", "--wind",
                 str(EX / "wind_profile.csv"), *AREA, "--predictor", "analytic",
                 "--duration", "4", "--http-port", str(http), "-o", str(tmp_path / "w")])
    th.join(timeout=10)
    cap = capsys.readouterr()
    assert code == 0
    fixes = [r for r in _lines(cap.out) if r["trigger"] == "fix"]
    assert len(fixes) == 5
    assert fixes[-1]["release_v_north_m_s"] == pytest.approx(3.0, abs=0.05)
    assert pages and "parafsi watch" in pages[0] and "NO-GO" in pages[0]
    assert "watch: duration" in cap.err


def test_ctrl_c_stops_a_live_run(tmp_path, capsys):
    before = signal.getsignal(signal.SIGINT)
    threading.Timer(1.0, signal.raise_signal, args=(signal.SIGINT,)).start()
    code = main([*BASE, "--gps", f"udp://127.0.0.1:{_free_port()}", "--wind",
                 str(EX / "wind_profile.csv"), *AREA, "--predictor", "analytic", "--no-png",
                 "--heartbeat", "0.2", "--duration", "30", "-o", str(tmp_path / "w")])
    cap = capsys.readouterr()
    assert code == 0 and "watch: stopped" in cap.err
    assert signal.getsignal(signal.SIGINT) is before
    assert {r["code"] for r in _lines(cap.out)} == {"no_fix"}


@pytest.mark.parametrize(("extra", "message"), [
    (["--gps", "nowhere.nmea", "--wind", str(EX / "wind_profile.csv"), *AREA],
     "gps source 'nowhere.nmea' is neither"),
    (["--gps", "tcp://127.0.0.1:5", "--wind", str(EX / "wind_profile.csv"), *AREA],
     "Unknown gps source scheme"),
    (["--gps", str(EX / "balloon_drift.nmea"), "--wind", str(EX / "wind_profile.csv"),
      "--area-circle", "40,116,30"], "needs --ground-altitude"),
    (["--gps", str(EX / "balloon_drift.nmea"), "--wind", str(EX / "wind_profile.csv"),
      "--area", str(EX / "landing_area.geojson")], "ground altitude is unknown"),
    (["--gps", str(EX / "balloon_drift.nmea"), "--wind", "no/such/dir/w.csv", *AREA],
     "wind source"),
])
def test_bad_input_is_a_one_line_error(tmp_path, capsys, extra, message):
    code = main([*BASE, *extra, "--predictor", "analytic", "-o", str(tmp_path / "w")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("error: ") and message in err and err.count("\n") == 1


def test_speed_must_be_positive(capsys):
    with pytest.raises(SystemExit):
        main([*BASE, "--gps", "x", "--wind", "y", *AREA, "--speed", "-1"])
    assert "speed must be > 0" in capsys.readouterr().err


def test_no_nan_in_any_line(tmp_path, capsys):
    main([*BASE, "--gps", str(EX / "balloon_drift.nmea"), "--wind",
          str(EX / "wind_profile.csv"), *AREA, "--speed", "max", "--no-png",
          "--predictor", "analytic", "--max-fixes", "30", "-o", str(tmp_path / "w")])
    text = capsys.readouterr().out
    assert "NaN" not in text and "Infinity" not in text
    for r in _lines(text):
        for v in r.values():
            assert not (isinstance(v, float) and not math.isfinite(v))
