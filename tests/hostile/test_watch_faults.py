"""``parafsi watch`` under faults: a future-dated wind layer, a full disk, a UDP garbage
flood, a cut log line, SIGTERM/SIGHUP and log caps, each with its decision sequence."""

from __future__ import annotations

import errno
import json
import math
import signal
import socket
import threading
import time

import pytest

import parafsi.groundstation.logs as logs_mod
import parafsi.groundstation.loop as loop_mod
from parafsi import WriteError
from parafsi.groundstation import UdpSource, WatchLoop, WatchSettings, run_watch
from parafsi.groundstation.logs import JsonlLog

from ..groundstation import _scenario as sc
from ..groundstation.test_loop import _epoch_lines, _run_in_thread
from ._cli import CASE, TABLE, run_cli

FAST = WatchSettings(speed=math.inf, view_png=False)


def _gps(tmp_path, duration_s=30.0):
    gps = tmp_path / "gps.nmea"
    sc.write_log(gps, duration_s=duration_s, gaps=(), garbage_every=0, corrupt_every=0)
    return gps


def _codes(recs):
    return [(round(r["time_s"] - sc.START_S, 1), r["code"]) for r in recs]


def _jsonl(path):
    return [json.loads(x) for x in path.read_text(encoding="utf-8").splitlines()]


def test_future_dated_wind_layer_is_rejected_and_the_replay_ends(tmp_path):
    gps = _gps(tmp_path)
    t0 = sc.START_S
    good = tmp_path / "layers.csv"
    good.write_text("time,altitude_m,speed_m_s,direction_deg\n"
                    f"{t0 + 5},0,5,270\n{t0 + 5},400,5,270\n", encoding="utf-8")
    bad = tmp_path / "layers_future.csv"
    # one more layer dated 75 years ahead: it used to keep the replay alive (about 1,200
    # heartbeat lines per second) until the disk filled
    bad.write_text(good.read_text(encoding="utf-8") + "2099-01-01T00:00:00Z,200,30,90\n",
                   encoding="utf-8")
    ref, recs = [], []
    run_watch(gps=str(gps), wind=str(good), area=sc.area(), predictor=sc.predictor(),
              settings=FAST, on_decision=ref.append)
    t_start = time.perf_counter()
    summary = run_watch(gps=str(gps), wind=str(bad), area=sc.area(), predictor=sc.predictor(),
                        settings=FAST, out_dir=tmp_path / "out", on_decision=recs.append)
    assert time.perf_counter() - t_start < 30.0
    assert summary.stop_reason == "end_of_replay"
    assert summary.counts["wind_future"] == 1 and summary.counts["wind_layer"] == 2
    # the same decisions as without the future layer (it was never used)
    assert _codes(recs) == _codes(ref)
    assert len(recs) == summary.decisions <= 35
    fut = [r for r in _jsonl(tmp_path / "out" / "input.jsonl") if r.get("status") == "future"]
    assert len(fut) == 1 and "rejected" in fut[0]["message"]


def test_future_layer_on_a_live_stream_is_rejected(tmp_path):
    from parafsi.groundstation.loop import MAX_LAYER_LEAD_S

    gps = _gps(tmp_path, 5.0)
    loop = WatchLoop(gps=str(gps), wind=UdpSource("127.0.0.1", 0, channel="wind"),
                     area=sc.area(), predictor=sc.predictor(), settings=FAST)
    now = time.time()
    status, msg = loop._ingest_layer(f"{now + 2 * MAX_LAYER_LEAD_S},100,5,270", now)
    assert status == "future" and "rejected" in msg
    assert loop._ingest_layer(f"{now + 1.0},100,5,270", now)[0] == "layer"


class _FullDisk:
    """An ``open`` for the logs whose files take ``budget`` bytes in all, then fail with
    ENOSPC (the write that crosses the budget writes its first part: a cut line)."""

    def __init__(self, budget: int):
        self.budget = budget
        self.real = open

    def __call__(self, path, mode="r", *a, **k):
        fh = self.real(path, mode, *a, **k)
        if "a" not in mode:
            return fh
        disk = self

        class _F:
            def write(self, data):
                room = max(disk.budget, 0)
                if len(data) > room:
                    fh.write(data[:room])
                    fh.flush()
                    disk.budget = 0
                    raise OSError(errno.ENOSPC, "No space left on device")
                disk.budget -= len(data)
                return fh.write(data)

            def __getattr__(self, name):
                return getattr(fh, name)

        return _F()


def test_full_disk_degrades_to_stdout_and_keeps_deciding(tmp_path, monkeypatch, caplog):
    gps = _gps(tmp_path)
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    ref = []
    run_watch(gps=str(gps), wind=str(wind), area=sc.area(), predictor=sc.predictor(),
              settings=FAST, on_decision=ref.append)
    monkeypatch.setattr(logs_mod, "open", _FullDisk(6000), raising=False)

    def no_space(path, obj):
        raise WriteError(f"Cannot write {str(path)!r}: No space left on device.")

    monkeypatch.setattr(loop_mod, "atomic_write_json", no_space)
    emitted = []
    out = tmp_path / "out"
    summary = WatchLoop(gps=str(gps), wind=str(wind), area=sc.area(),
                        predictor=sc.predictor(), settings=FAST, out_dir=out,
                        emit=emitted.append).run()
    recs = [json.loads(x) for x in emitted]
    assert _codes(recs) == _codes(ref)                   # every decision still made
    assert summary.counts["log_write_errors"] > 0
    assert any("going on without it" in r.message for r in caplog.records)
    assert not (out / "summary.json").exists()
    text = (out / "decisions.jsonl").read_text(encoding="utf-8")
    lines = text.split("\n")
    assert all(json.loads(x) for x in lines[:-1])        # complete lines, then the cut one
    assert lines[-1] and not text.endswith("\n")
    # the disk has room again: the next run terminates the cut line before appending
    monkeypatch.undo()
    run_watch(gps=str(gps), wind=str(wind), area=sc.area(), predictor=sc.predictor(),
              settings=FAST, out_dir=out)
    lines = (out / "decisions.jsonl").read_text(encoding="utf-8").splitlines()
    cut = [i for i, x in enumerate(lines) if not _parses(x)]
    assert len(cut) == 1
    assert json.loads(lines[cut[0] + 1])["type"] == "start"
    assert json.loads(lines[-1])["type"] == "end"


def _parses(x: str) -> bool:
    try:
        json.loads(x)
    except json.JSONDecodeError:
        return False
    return True


def test_cut_last_line_is_terminated_before_appending(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "decisions.jsonl").write_text('{"type":"start"}\n{"type":"decision","ti',
                                         encoding="utf-8")
    recs = []
    run_watch(gps=str(_gps(tmp_path, 5.0)), wind=str(_wind(tmp_path)), area=sc.area(),
              predictor=sc.predictor(), settings=FAST, out_dir=out, on_decision=recs.append)
    lines = (out / "decisions.jsonl").read_text(encoding="utf-8").splitlines()
    assert lines[1] == '{"type":"decision","ti'
    assert json.loads(lines[2])["type"] == "start"
    assert [json.loads(x)["code"] for x in lines[3:-1]] == [r["code"] for r in recs]
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["counts"]["cut_log_lines_terminated"] == 1


def _wind(tmp_path):
    wind = tmp_path / "wind.csv"
    sc.write_wind(wind)
    return wind


def test_logs_are_capped_and_rotated(tmp_path):
    log = JsonlLog(tmp_path / "x.jsonl", max_bytes=2000)
    for i in range(200):
        log.write({"type": "decision", "n": i, "pad": "x" * 40})
    log.close()
    assert (tmp_path / "x.jsonl").stat().st_size <= 2000
    assert (tmp_path / "x.jsonl.1").stat().st_size <= 2000
    first = json.loads((tmp_path / "x.jsonl").read_text().splitlines()[0])
    assert first["type"] == "rotated" and log.rotations > 5
    last = json.loads((tmp_path / "x.jsonl").read_text().splitlines()[-1])
    assert last["n"] == 199


def test_udp_garbage_flood_is_rate_limited_and_valid_fixes_are_decided(tmp_path):
    from parafsi.groundstation.sources import MAX_UNCHECKED_LINES_PER_S

    src = UdpSource("127.0.0.1", 0, channel="gps")
    port = src.address[1]
    recs = []
    n_fixes = 12
    loop = WatchLoop(gps=src, wind=str(_wind(tmp_path)), area=sc.area(),
                     predictor=sc.predictor(),
                     settings=WatchSettings(max_fixes=n_fixes, duration_s=60.0,
                                            view_png=False, heartbeat_s=5.0),
                     out_dir=tmp_path / "out", on_decision=recs.append)
    th, box = _run_in_thread(loop)
    stop = threading.Event()
    sent = [0]

    def flood():                                   # 2,000 garbage datagrams per second
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
            while not stop.is_set():
                for _ in range(20):
                    tx.sendto(b"\x00\xff$GPGGA,garbage*ZZ " + b"x" * 200, ("127.0.0.1", port))
                    sent[0] += 1
                time.sleep(0.01)

    fl = threading.Thread(target=flood, daemon=True)
    fl.start()
    time.sleep(0.3)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
        for k in range(n_fixes):                      # fixes at 5 Hz wall, epochs 1 s apart
            tx.sendto(b"\r\n".join(_epoch_lines(k % 10)) + b"\r\n", ("127.0.0.1", port))
            time.sleep(0.2)
    th.join(timeout=30.0)
    stop.set()
    fl.join(timeout=5.0)
    assert not th.is_alive()
    s = box["summary"]
    fixes = [r for r in recs if r["trigger"] == "fix"]
    assert s.stop_reason == "max_fixes"
    assert len(fixes) >= 10                          # (12 fix lines; repeats are duplicates)
    assert "skipped" not in {r["code"] for r in fixes}
    assert s.counts["garbage_dropped"] > 0.5 * sent[0]
    wall = max(1.0, len(fixes) * 0.2 + 0.3)
    assert s.counts.get("garbage", 0) <= MAX_UNCHECKED_LINES_PER_S * (wall + 2)
    # input.jsonl grows by at most about 20 bad lines per second, not 40 MB/s
    assert (tmp_path / "out" / "input.jsonl").stat().st_size < 200_000


@pytest.mark.parametrize("sig", ["SIGTERM", "SIGHUP"])
def test_sigterm_and_sighup_end_like_ctrl_c(tmp_path, capsys, sig):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    signum = getattr(signal, sig)
    before = signal.getsignal(signum)
    threading.Timer(1.0, signal.raise_signal, args=(signum,)).start()
    out = tmp_path / "w"
    code, stdout, err = run_cli(
        ["watch", "--case", CASE, "--table", TABLE, "--gps", f"udp://127.0.0.1:{port}",
         "--wind", _wind(tmp_path), "--area-circle", sc.AREA_TEXT, "--ground-altitude",
         str(sc.GROUND_M), "--predictor", "analytic", "--no-png", "--heartbeat", "0.2",
         "--duration", "30", "-o", out], capsys)
    assert code == 0 and "watch: stopped" in err and "Traceback" not in err
    assert signal.getsignal(signum) is before
    assert {json.loads(x)["code"] for x in stdout.splitlines()} == {"no_fix"}
    assert _jsonl(out / "decisions.jsonl")[-1]["type"] == "end"
    assert json.loads((out / "summary.json").read_text())["stop_reason"] == "stopped"
