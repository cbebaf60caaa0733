"""The online loop end to end: a replayed balloon-drift log with injected garbage, a 5 s GPS
gap, wind-file swaps and a lost wind file; plus CSV NaN fixes, predictor failures, layer
streams, coverage, limits, UDP and serial sources on the loopback interface."""

from __future__ import annotations

import datetime as dt
import json
import math
import socket
import threading
import time

import numpy as np
import pytest

from parafsi.groundstation import (
    DecisionSettings,
    EstimatorSettings,
    SerialSource,
    UdpSource,
    WatchLoop,
    WatchSettings,
    format_gga,
    format_rmc,
    run_watch,
)
from parafsi.groundstation.simulate import write_wind_csv

from . import _scenario as sc

FAST = WatchSettings(speed=math.inf, view_png=False)


def _expected_codes() -> dict[float, str]:
    """Decision code per epoch (seconds after start) of the standard scenario."""
    codes: dict[float, str] = {0.0: "no_velocity"}
    for t in range(1, 81):
        codes[float(t)] = "overlap_low"
    codes[22.0] = "confirming"
    codes.update({float(t): "go" for t in range(23, 30)})
    for t in range(30, 35):                      # the 5 s gap: no fixes, three timer lines
        del codes[float(t)]
    codes.update({30.5: "go", 32.0: "stale_fix", 33.5: "stale_fix"})
    codes.update({35.0: "no_velocity", 36.0: "confirming"})
    codes.update({float(t): "go" for t in range(37, 41)})
    codes.update({float(t): "overlap_low" for t in range(41, 46)})
    codes.update({46.0: "confirming"})
    codes.update({float(t): "go" for t in range(47, 51)})
    codes.update({51.0: "wind_lost", 52.0: "wind_lost", 53.0: "confirming"})
    codes.update({float(t): "go" for t in range(54, 61)})
    codes.update({61.0: "go_held"})
    return codes


@pytest.fixture
def replay(tmp_path):
    log = tmp_path / "balloon.nmea"
    lines = sc.write_log(log)
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    return log, wind, lines


def test_replay_decision_sequence_with_faults(replay, tmp_path):
    log, wind, lines = replay
    out = tmp_path / "out"
    records, emitted = [], []

    def on_decision(rec):
        records.append(rec)
        rel = rec["time_s"] - sc.START_S
        if rec["trigger"] != "fix":
            return
        if rel == 40.0:
            write_wind_csv(wind, sc.WIND_B)          # atomic swap to another wind
        elif rel == 45.0:
            write_wind_csv(wind, sc.WIND_A)
        elif rel == 50.0:
            wind.unlink()                            # profile lost
        elif rel == 52.0:
            write_wind_csv(wind, sc.WIND_A)          # and back

    summary = run_watch(gps=str(log), wind=str(wind), area=sc.area(), predictor=sc.predictor(),
                        settings=WatchSettings(speed=math.inf), out_dir=out,
                        emit=emitted.append, on_decision=on_decision)

    got = {round(r["time_s"] - sc.START_S, 3): r["code"] for r in records}
    assert got == _expected_codes()
    assert [r["trigger"] for r in records if r["trigger"] == "timer"] == ["timer"] * 3
    assert summary.stop_reason == "end_of_replay"
    # GO exactly when the code says so; never on a fault.
    for r in records:
        assert (r["decision"] == "GO") == (r["code"] in ("go", "go_held")), r

    # Counts: every injected fault counted, every good fix decided.
    n_epochs = 81 - 5
    kept = [k for k in range(81) if not (sc.GAP[0] <= k < sc.GAP[1])]
    assert summary.counts["fix"] == n_epochs == summary.fixes
    assert summary.counts["garbage"] == sum(1 for k in kept if (k + 1) % sc.GARBAGE_EVERY == 0)
    assert summary.counts["checksum"] == sum(1 for k in kept if (k + 1) % sc.CORRUPT_EVERY == 0)
    assert summary.decisions == len(records) == n_epochs + 3
    assert summary.go_decisions == sum(r["decision"] == "GO" for r in records)

    # The impact point against the independent closed form: true balloon position + 0.5 s of
    # drift + (wind x 15 s). NMEA positions carry 2 cm; 0.1 m covers the velocity fit too.
    tr = sc.track()
    for r in records:
        if r["impact_east_m"] is None or r["trigger"] != "fix":
            continue
        k = round(r["time_s"] - sc.START_S)
        w = sc.WIND_B if 41 <= k <= 45 else sc.WIND_A
        fall = sc.HEIGHT_M / sc.DESCENT_M_S
        exp_n = tr.north_m[k] + tr.v_north_m_s[k] * sc.LATENCY_S + w.north_m_s[0] * fall
        exp_e = tr.east_m[k] + tr.v_east_m_s[k] * sc.LATENCY_S + w.east_m_s[0] * fall
        assert r["impact_north_m"] == pytest.approx(exp_n, abs=0.1)
        assert r["impact_east_m"] == pytest.approx(exp_e, abs=0.1)
        assert r["release_height_agl_m"] == pytest.approx(sc.HEIGHT_M, abs=0.02)
        assert r["radius_probability"] == 0.95
        assert r["impact_lat_deg"] is not None and r["fix_age_s"] == 0.0
    assert [r["wind_version"] for r in records if r["time_s"] - sc.START_S in (40, 41, 46, 53)
            ] == [1, 2, 3, 4]

    # Nothing lost: every input line and every decision is in the logs.
    decisions = [json.loads(x) for x in (out / "decisions.jsonl").read_text().splitlines()]
    assert decisions[0]["type"] == "start" and decisions[-1]["type"] == "end"
    assert (out / "decisions.jsonl").read_text().splitlines()[1:-1] == emitted
    inputs = [json.loads(x) for x in (out / "input.jsonl").read_text().splitlines()]
    raw = [x for x in inputs if x["type"] == "input"]
    assert [x.get("line") for x in raw] == lines
    assert sum(x["status"] == "garbage" for x in raw) == summary.counts["garbage"]
    profiles = [x for x in inputs if x["type"] == "wind_profile" and x["status"] == "ok"]
    assert len(profiles) == 4 and "altitude_m,speed_m_s,direction_deg" in profiles[0]["text"]
    assert any(x["type"] == "wind_status" and x["status"] == "missing" for x in inputs)
    assert json.loads((out / "summary.json").read_text())["decisions"] == len(records)
    assert json.loads((out / "latest.json").read_text())["seq"] == len(records)
    assert (out / "live.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "NO-GO" in (out / "index.html").read_text()


def test_csv_nan_fix_gives_no_go_and_recovery(tmp_path):
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    tr = sc.track(10.0)
    f = sc.area().frame
    rows = ["time_utc,lat_deg,lon_deg,alt_msl_m"]
    for k, t in enumerate(tr.time_s):
        if k in (6, 7):                          # silence after the bad fix
            continue
        lat, lon, alt = f.from_ground_ned(tr.north_m[k], tr.east_m[k], -tr.height_m[k])
        lat_txt = "nan" if k == 5 else f"{math.degrees(float(lat)):.9f}"
        rows.append(f"{t:.3f},{lat_txt},{math.degrees(float(lon)):.9f},{float(alt):.3f}")
    gps = tmp_path / "gps.csv"
    gps.write_text("\n".join(rows) + "\n")
    recs = []
    run_watch(gps=str(gps), wind=str(wind), area=sc.area(), predictor=sc.predictor(),
              settings=FAST, on_decision=recs.append)
    codes = [r["code"] for r in recs]
    assert codes[5] == "invalid_fix" and "not finite" in recs[5]["reason"]
    assert recs[5]["decision"] == "NO-GO"
    # The timer 1.5 s later must not fall back on the last good fix (4 s old at 6.5 s is
    # still within the velocity window): the receiver's last word was a bad fix.
    assert recs[6]["trigger"] == "timer" and codes[6] == "invalid_fix"
    assert "no good fix since" in recs[6]["reason"]
    assert codes[4] == "overlap_low"
    assert recs[7]["trigger"] == "fix" and codes[7] == "overlap_low"   # recovered at once
    assert len([r for r in recs if r["trigger"] == "fix"]) == 9 and len(recs) == 10


class _FlakyPredictor:
    name = "flaky"

    def __init__(self, inner, fail_on):
        self.inner, self.fail_on, self.calls = inner, fail_on, 0

    def predict(self, release, wind):
        self.calls += 1
        if self.calls in self.fail_on:
            raise RuntimeError("solver diverged")
        if self.calls == 7:
            p = self.inner.predict(release, wind)
            return type(p)(**{**{k: getattr(p, k) for k in p.__dataclass_fields__},
                              "north_m": math.nan})
        return self.inner.predict(release, wind)


def test_predictor_failure_and_nan_prediction_give_no_go(replay, caplog):
    log, wind, _ = replay
    recs = []
    run_watch(gps=str(log), wind=str(wind), area=sc.area(),
              predictor=_FlakyPredictor(sc.predictor(), fail_on={3, 4}),
              settings=WatchSettings(speed=math.inf, max_fixes=10, view_png=False),
              on_decision=recs.append)
    codes = [r["code"] for r in recs]
    assert codes[3:5] == ["prediction_failed", "prediction_failed"]
    assert "solver diverged" in recs[3]["reason"]
    assert codes[7] == "not_finite"
    assert codes[5] == codes[8] == "overlap_low"
    assert len(recs) == 10                                      # --max-fixes honoured
    assert "predictor failed" in caplog.text


def test_wind_layer_stream_replay_and_expiry(tmp_path):
    gps = tmp_path / "gps.nmea"
    sc.write_log(gps, duration_s=30.0, gaps=(), garbage_every=0, corrupt_every=0)
    t0 = sc.START_S
    stream = tmp_path / "layers.csv"
    # Layers at t0 + 5 s (two altitudes) and a garbage row; they expire 20 s later.
    stream.write_text("time,altitude_m,speed_m_s,direction_deg\n"
                      f"{t0 + 5},0,5,270\n{t0 + 5},400,5,270\nnot,a,layer,row\n")
    recs = []
    summary = run_watch(gps=str(gps), wind=str(stream), area=sc.area(),
                        predictor=sc.predictor(),
                        settings=WatchSettings(speed=math.inf, wind_max_age_s=20.0,
                                               view_png=False), on_decision=recs.append)
    by_t = {round(r["time_s"] - t0): r for r in recs}
    assert [by_t[t]["code"] for t in (1, 4)] == ["no_wind", "no_wind"]
    assert by_t[5]["code"] == "overlap_low" and by_t[5]["wind_top_m"] == 400.0
    assert by_t[25]["code"] == "go"                          # layers 20 s old: still used
    assert by_t[26]["code"] == "wind_expired"
    assert summary.counts["wind_layer"] == 2 and summary.counts["wind_garbage"] == 1


def test_release_above_the_wind_profile_is_no_go(replay, tmp_path):
    log, _, _ = replay
    low = tmp_path / "low.csv"
    write_wind_csv(low, type(sc.WIND_A)(altitude_m=(0.0, 50.0), north_m_s=(0.0, 0.0),
                                        east_m_s=(5.0, 5.0)))
    recs = []
    run_watch(gps=str(log), wind=str(low), area=sc.area(), predictor=sc.predictor(),
              settings=WatchSettings(speed=math.inf, max_fixes=3, view_png=False),
              on_decision=recs.append)
    assert recs[2]["code"] == "wind_coverage" and "150 m" in recs[2]["reason"]
    ok = []
    run_watch(gps=str(log), wind=str(low), area=sc.area(), predictor=sc.predictor(),
              settings=WatchSettings(speed=math.inf, max_fixes=3, view_png=False,
                                     decision=DecisionSettings(max_wind_extrapolation_m=200)),
              on_decision=ok.append)
    assert ok[2]["code"] == "overlap_low"


def test_missing_wind_file_at_start_is_no_go_until_it_appears(replay, tmp_path):
    log, _, _ = replay
    later = tmp_path / "later.csv"
    recs = []

    def on_decision(rec):
        recs.append(rec)
        if len(recs) == 3:
            sc.write_wind(later)

    run_watch(gps=str(log), wind=str(later), area=sc.area(), predictor=sc.predictor(),
              settings=WatchSettings(speed=math.inf, max_fixes=6, view_png=False),
              on_decision=on_decision)
    assert [r["code"] for r in recs] == ["no_velocity", "wind_lost", "wind_lost",
                                         "overlap_low", "overlap_low", "overlap_low"]


def test_duration_and_paced_replay(replay):
    log, wind, _ = replay
    recs = []
    t = time.perf_counter()
    s = run_watch(gps=str(log), wind=str(wind), area=sc.area(), predictor=sc.predictor(),
                  settings=WatchSettings(speed=20.0, duration_s=3.0, view_png=False),
                  on_decision=recs.append)
    wall = time.perf_counter() - t
    assert s.stop_reason == "duration"
    assert [round(r["time_s"] - sc.START_S) for r in recs] == [0, 1, 2]
    assert wall >= 2.0 / 20.0                    # paced, not as fast as possible
    assert all(r["fix_age_s"] >= 0.0 for r in recs)


def _epoch_lines(k: int) -> list[bytes]:
    tr = sc.track(10.0)
    f = sc.area().frame
    lat, lon, alt = f.from_ground_ned(tr.north_m[k], tr.east_m[k], -tr.height_m[k])
    tod = 36000.0 + k
    return [format_rmc(time_of_day_s=tod, date=dt.date(2024, 5, 3), lat_rad=float(lat),
                       lon_rad=float(lon), speed_m_s=5.0, course_rad=math.pi / 2).encode(),
            format_gga(time_of_day_s=tod, lat_rad=float(lat), lon_rad=float(lon),
                       altitude_msl_m=float(alt)).encode()]


def _run_in_thread(loop):
    box = {}
    th = threading.Thread(target=lambda: box.update(summary=loop.run()), daemon=True)
    th.start()
    return th, box


def test_udp_source_on_loopback(tmp_path):
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    src = UdpSource("127.0.0.1", 0, channel="gps")
    port = src.address[1]
    recs = []
    loop = WatchLoop(gps=src, wind=str(wind), area=sc.area(), predictor=sc.predictor(),
                     settings=WatchSettings(max_fixes=5, duration_s=20.0, view_png=False),
                     out_dir=tmp_path / "out", on_decision=recs.append)
    th, box = _run_in_thread(loop)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
        tx.sendto(b"\x00\x01 radio noise\r\n", ("127.0.0.1", port))
        for k in range(5):
            tx.sendto(b"\r\n".join(_epoch_lines(k)) + b"\r\n", ("127.0.0.1", port))
            time.sleep(0.05)
    th.join(timeout=20.0)
    assert not th.is_alive()
    s = box["summary"]
    assert s.stop_reason == "max_fixes" and s.counts["garbage"] == 1
    fixes = [r for r in recs if r["trigger"] == "fix"]
    assert len(fixes) == 5 and fixes[-1]["code"] == "overlap_low"
    assert fixes[-1]["release_v_east_m_s"] == pytest.approx(5.0, abs=0.05)
    assert s.latency_s["n"] == 5 and s.latency_s["p95"] < 5.0


def test_serial_source_through_a_pyserial_url(tmp_path):
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]

    def serve():
        conn, _ = server.accept()
        with conn:
            time.sleep(0.3)        # pyserial discards what is buffered while it opens
            for k in range(4):
                conn.sendall(b"\r\n".join(_epoch_lines(k)) + b"\r\n")
                time.sleep(0.05)
            time.sleep(1.0)

    threading.Thread(target=serve, daemon=True).start()
    recs = []
    src = SerialSource(f"socket://127.0.0.1:{port}", 9600, channel="gps")
    s = run_watch(gps=src, wind=str(wind), area=sc.area(), predictor=sc.predictor(),
                  settings=WatchSettings(max_fixes=4, duration_s=20.0, view_png=False),
                  on_decision=recs.append)
    server.close()
    assert s.stop_reason == "max_fixes"
    assert [r["code"] for r in recs if r["trigger"] == "fix"][-1] == "overlap_low"


def test_stop_event_ends_a_live_run_with_timer_decisions(tmp_path):
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    stop = threading.Event()
    recs = []
    loop = WatchLoop(gps="udp://127.0.0.1:0", wind=str(wind), area=sc.area(),
                     predictor=sc.predictor(), stop=stop, on_decision=recs.append,
                     settings=WatchSettings(heartbeat_s=0.1, duration_s=20.0,
                                            view_png=False))
    th, box = _run_in_thread(loop)
    time.sleep(0.5)
    stop.set()
    th.join(timeout=5.0)
    assert box["summary"].stop_reason == "stopped"
    assert recs and all(r["code"] == "no_fix" and r["trigger"] == "timer" for r in recs)


class _SlowPredictor:
    name = "slow"

    def __init__(self, inner):
        self.inner, self.started = inner, threading.Event()

    def predict(self, release, wind):
        self.started.set()
        time.sleep(0.4)
        return self.inner.predict(release, wind)


def test_waiting_fixes_are_coalesced_when_the_predictor_lags(tmp_path):
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    src = UdpSource("127.0.0.1", 0, channel="gps")
    port = src.address[1]
    slow = _SlowPredictor(sc.predictor())
    recs = []
    loop = WatchLoop(gps=src, wind=str(wind), area=sc.area(), predictor=slow,
                     on_decision=recs.append,
                     settings=WatchSettings(max_fixes=5, duration_s=20.0, view_png=False,
                                            estimator=EstimatorSettings(min_fixes=2)))
    th, _box = _run_in_thread(loop)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
        for k in range(2):
            tx.sendto(b"\r\n".join(_epoch_lines(k)), ("127.0.0.1", port))
            time.sleep(0.05)
        assert slow.started.wait(5.0)            # the second fix is being predicted
        for k in range(2, 5):
            tx.sendto(b"\r\n".join(_epoch_lines(k)), ("127.0.0.1", port))
    th.join(timeout=20.0)
    codes = [r["code"] for r in recs]
    assert codes == ["no_velocity", "overlap_low", "skipped", "skipped", "overlap_low"]
    assert np.all(np.diff([r["seq"] for r in recs]) == 1)


def test_live_reader_reports_a_lost_device_and_reconnects(tmp_path):
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]

    def serve():
        for first in (0, 2):                     # the device goes away after two epochs
            conn, _ = server.accept()
            with conn:
                time.sleep(0.3)
                for k in range(first, first + 2):
                    conn.sendall(b"\r\n".join(_epoch_lines(k)) + b"\r\n")
                    time.sleep(0.05)
                time.sleep(0.2)

    threading.Thread(target=serve, daemon=True).start()
    src = SerialSource(f"socket://127.0.0.1:{port}", 9600, channel="gps")
    src.reconnect_s = 0.1
    recs = []
    out = tmp_path / "out"
    s = run_watch(gps=src, wind=str(wind), area=sc.area(), predictor=sc.predictor(),
                  settings=WatchSettings(max_fixes=4, duration_s=20.0, view_png=False),
                  out_dir=out, on_decision=recs.append)
    server.close()
    assert s.stop_reason == "max_fixes" and s.counts["source_errors"] >= 1
    fixes = [r for r in recs if r["trigger"] == "fix"]
    assert len(fixes) == 4 and fixes[-1]["code"] == "overlap_low"
    events = [json.loads(x) for x in (out / "input.jsonl").read_text().splitlines()]
    assert any(e["type"] == "source_error" and "disconnected" in e["message"] for e in events)


class _BrokenArea:
    """A landing area whose overlap raises on the third call (a stand-in for a defect)."""

    def __init__(self, inner):
        self.inner, self.calls = inner, 0
        self.frame = inner.frame

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def overlap(self, n, e, r):
        self.calls += 1
        if self.calls == 3:
            raise ZeroDivisionError("bug")
        return self.inner.overlap(n, e, r)


def test_an_internal_defect_gives_no_go_and_the_loop_goes_on(replay, caplog):
    log, wind, _ = replay
    recs = []
    s = run_watch(gps=str(log), wind=str(wind), area=_BrokenArea(sc.area()),
                  predictor=sc.predictor(),
                  settings=WatchSettings(speed=math.inf, max_fixes=6, view_png=False),
                  on_decision=recs.append)
    codes = [r["code"] for r in recs]
    assert codes[3] == "internal_error" and recs[3]["decision"] == "NO-GO"
    assert "ZeroDivisionError" in recs[3]["reason"]
    assert codes[4:] == ["overlap_low", "overlap_low"] and s.counts["internal_errors"] == 1
    assert "internal error in an evaluation" in caplog.text


def test_serial_line_without_newline_is_cut(tmp_path):
    from parafsi.groundstation.sources import MAX_LINE_BYTES

    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]

    def serve():
        conn, _ = server.accept()
        with conn:
            time.sleep(0.3)
            conn.sendall(b"x" * (MAX_LINE_BYTES + 10))
            time.sleep(0.2)
            conn.sendall(b"\r\n" + b"\r\n".join(_epoch_lines(0)) + b"\r\n")
            time.sleep(0.5)

    threading.Thread(target=serve, daemon=True).start()
    src = SerialSource(f"socket://127.0.0.1:{port}", 9600, channel="gps")
    s = run_watch(gps=src, wind=str(wind), area=sc.area(), predictor=sc.predictor(),
                  settings=WatchSettings(max_fixes=1, duration_s=20.0, view_png=False))
    server.close()
    assert s.stop_reason == "max_fixes" and s.counts["garbage"] >= 1 and s.counts["fix"] == 1


# -- issue 15: bogus wind profiles at a 146 m release ------------------------------------


def _drift_log(path, height_m):
    """A balloon at ``height_m`` whose predicted impact sits on the area centre (GO)."""
    from parafsi.groundstation.simulate import balloon_track, nmea_log_lines

    drift = sc.WIND_A.integral(height_m)[1] / sc.DESCENT_M_S + 5.0 * sc.LATENCY_S
    tr = balloon_track(frame=sc.area().frame, wind=sc.WIND_A, start_time_s=sc.START_S,
                       start_north_m=0.0, start_east_m=-drift, height_m=height_m,
                       duration_s=8.0)
    path.write_bytes(("\r\n".join(nmea_log_lines(tr)) + "\r\n").encode())


@pytest.mark.parametrize(("levels", "codes"), [
    (["0,5,270", "100,5,270", "200,5,270"], {"go"}),               # control: real coverage
    (["20,5,270"], {"wind_coverage"}),                              # stops at 20 m
    (["20,5,270", "99999,5,270"], {"wind_unreadable"}),             # sentinel: refused
    (["20,5,270", "1e12,5,270"], {"wind_unreadable"}),
    (["20,5,270", "30000,5,270"], {"wind_gap"}),                    # plausible but no coverage
])
def test_bogus_wind_profile_is_no_go_at_146_m(tmp_path, levels, codes):
    log, wind = tmp_path / "b.nmea", tmp_path / "wind.csv"
    _drift_log(log, 146.0)
    wind.write_text("altitude_m,speed_m_s,direction_deg\n" + "\n".join(levels) + "\n")
    recs = []
    run_watch(gps=str(log), wind=str(wind), area=sc.area(), predictor=sc.predictor(),
              settings=WatchSettings(speed=math.inf, max_fixes=6, view_png=False),
              on_decision=recs.append)
    got = {r["code"] for r in recs[1:]}                 # the first fix has no velocity yet
    assert codes <= got and (("go" in got) == ("go" in codes))
    assert all(r["decision"] == "NO-GO" for r in recs if r["code"] != "go")


@pytest.mark.parametrize(("layers", "code"), [
    (["20,5,270", "99999,5,270"], "wind_coverage"),     # the sentinel layer is refused
    (["20,5,270", "1e12,5,270"], "wind_coverage"),
    (["20,5,270", "30000,5,270"], "wind_gap"),
])
def test_bogus_wind_layers_are_no_go_at_146_m(tmp_path, layers, code):
    log, stream = tmp_path / "b.nmea", tmp_path / "layers.csv"
    _drift_log(log, 146.0)
    t0 = sc.START_S - 1.0
    stream.write_text("time,altitude_m,speed_m_s,direction_deg\n"
                      + "".join(f"{t0:.1f},{row}\n" for row in layers))
    recs = []
    s = run_watch(gps=str(log), wind=str(stream), area=sc.area(), predictor=sc.predictor(),
                  settings=WatchSettings(speed=math.inf, max_fixes=6, view_png=False),
                  on_decision=recs.append)
    assert {r["code"] for r in recs[1:]} == {code}
    if "e12" in layers[1] or "99999" in layers[1]:
        assert s.counts["wind_garbage"] == 1
