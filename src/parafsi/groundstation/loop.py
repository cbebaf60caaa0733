"""The online loop: GPS and wind in, one decision line per fix out.

On every GPS fix the loop updates the release state, polls the wind, predicts, decides and
emits one JSON line (to the ``emit`` callback - the CLI's stdout - and to
``decisions.jsonl``). When no decision has been emitted for ``heartbeat_s`` it emits a
*timer* decision, so a GPS gap shows as NO-GO ("stale fix") while it lasts rather than as
silence. Every input line is logged to ``input.jsonl`` with its verdict.

Time: with a replayed file the station clock is the recording's clock (UTC of the fixes),
run at ``speed`` times real time (``math.inf``: as fast as possible, deterministic);
otherwise it is the system clock. Fix age and latency compensation use arrival times on
that clock, never the receiver's time stamps, so an unsynchronised PC clock cannot make a
stale fix look fresh. Decision latency is measured on ``time.perf_counter`` from the moment
a line is read (or delivered, in a replay) to the moment its decision is written.
"""

from __future__ import annotations

import collections
import logging
import math
import queue
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from .._exceptions import ParameterError, WriteError
from .._io import atomic_write_json
from .._validation import check_integer, check_nonnegative, check_positive
from ..dynamics.decision import CircleArea, PolygonArea
from ._clock import ReplayClock, WallClock, drain
from ._timefmt import format_time
from .decision import Decision, DecisionSettings, ReleaseDecider
from .dynamics_adapter import BelowDeploymentHeight
from .estimator import EstimatorSettings, ReleaseStateEstimator
from .fixes import GpsDecoder
from .liveview import LiveView, ViewSnapshot
from .logs import JsonlLog, encode_line, to_json_line
from .predictor import Prediction, Predictor, ReleaseState
from .sources import (
    DEFAULT_BAUD,
    SOURCE_SCHEMES,
    LiveSource,
    RawLine,
    ReplayFile,
    gps_timeline,
    layer_timeline,
    parse_source,
)
from .timetogo import RegionTracker
from .wind import (
    ROUGHNESS_LENGTH_M,
    LayerStream,
    WindFileSource,
    WindPoll,
    is_layer_header,
    parse_layer_line,
)

__all__ = ["WatchLoop", "WatchSettings", "WatchSummary", "run_watch"]

logger = logging.getLogger(__name__)

_TIME_EPS_S = 1e-6       # POSIX-second floats resolve 0.24 us; compare with 1 us [s]

#: Slowest replay accepted (a recording of minutes must not take years).
MIN_REPLAY_SPEED = 0.01
#: Shortest heartbeat accepted [s].
MIN_HEARTBEAT_S = 0.05
#: A wind layer stamped more than this after its arrival is rejected (``future``) [s]:
#: clocks of a wind sensor and the station may disagree by seconds, not minutes.
MAX_LAYER_LEAD_S = 60.0
#: Bad input lines (garbage, checksum, malformed) logged to input.jsonl per second of
#: station time; the rest are counted (``log_suppressed``) with one ``suppressed`` record.
MAX_BAD_LINES_LOGGED_PER_S = 20
_BAD_LINE_STATUSES = frozenset({"garbage", "checksum", "malformed"})

#: Wind-source status -> decision code when the profile is unusable.
_WIND_FAULTS = {"missing": "wind_lost", "unreadable": "wind_unreadable",
                "expired": "wind_expired", "empty": "no_wind"}


@dataclass(frozen=True, kw_only=True, slots=True)
class WatchSettings:
    """Settings of the online loop.

    Parameters
    ----------
    speed : float, default: 1.0
        Replay speed, a multiple of the recorded speed, >= :data:`MIN_REPLAY_SPEED`
        (``math.inf``: as fast as possible).
    heartbeat_s : float, default: 1.5
        A timer decision is emitted when none was for this long [s]: 1.5 periods of a 1 Hz
        receiver, so timer lines appear only when a fix is late; >= :data:`MIN_HEARTBEAT_S`.
    max_fixes : int or None, default: None
        Stop after this many fix lines (usable or not).
    duration_s : float or None, default: None
        Stop after this much station time [s].
    estimator : EstimatorSettings
        Velocity window, fix checks, latencies.
    decision : DecisionSettings
        Thresholds, hysteresis, staleness.
    wind_max_age_s : float, default: 600.0
        Age at which streamed wind layers expire [s].
    wind_merge_m : float, default: 5.0
        Streamed layers closer than this in altitude replace each other [m].
    wind_roughness_length_m : float, default: 0.03
        z0 of the log law below the lowest wind level [m] (``[descent]
        wind_roughness_length_m`` of the case).
    baud : int, default: 9600
        Serial speed when a SOURCE does not say [baud].
    coalesce : bool, default: True
        When several fixes are waiting (the predictor fell behind), predict only the newest;
        the older ones get a NO-GO line with code ``skipped``.
    view_png : bool, default: True
        Draw ``live.png`` (needs matplotlib); the page and ``latest.json`` are always kept.
    view_interval_s : float, default: 1.0
        Shortest wall time between two live-view frames [s].
    track_points : int, default: 600
        Recent positions shown in the live view.
    """

    speed: float = 1.0
    heartbeat_s: float = 1.5
    max_fixes: int | None = None
    duration_s: float | None = None
    estimator: EstimatorSettings = field(default_factory=EstimatorSettings)
    decision: DecisionSettings = field(default_factory=DecisionSettings)
    wind_max_age_s: float = 600.0
    wind_merge_m: float = 5.0
    wind_roughness_length_m: float = ROUGHNESS_LENGTH_M
    baud: int = DEFAULT_BAUD
    coalesce: bool = True
    view_png: bool = True
    view_interval_s: float = 1.0
    track_points: int = 600

    def __post_init__(self) -> None:
        if not (isinstance(self.speed, (int, float)) and self.speed >= MIN_REPLAY_SPEED
                and not math.isnan(self.speed)):
            raise ParameterError(f"WatchSettings: 'speed' must be >= {MIN_REPLAY_SPEED:g} "
                                 f"(math.inf: as fast as possible). Got {self.speed!r} "
                                 "instead.")
        check_positive("WatchSettings", "heartbeat_s", self.heartbeat_s, unit="s")
        if self.heartbeat_s < MIN_HEARTBEAT_S:
            raise ParameterError(f"WatchSettings: 'heartbeat_s' must be >= "
                                 f"{MIN_HEARTBEAT_S:g} s (timer lines at most 20 per second). "
                                 f"Got {self.heartbeat_s!r} s instead.")
        if self.max_fixes is not None:
            check_integer("WatchSettings", "max_fixes", self.max_fixes, minimum=1)
        if self.duration_s is not None:
            check_positive("WatchSettings", "duration_s", self.duration_s, unit="s")
        check_positive("WatchSettings", "wind_max_age_s", self.wind_max_age_s, unit="s")
        check_nonnegative("WatchSettings", "wind_merge_m", self.wind_merge_m, unit="m")
        check_positive("WatchSettings", "wind_roughness_length_m",
                       self.wind_roughness_length_m, unit="m")
        check_integer("WatchSettings", "baud", self.baud, minimum=1)
        check_nonnegative("WatchSettings", "view_interval_s", self.view_interval_s, unit="s")
        check_integer("WatchSettings", "track_points", self.track_points, minimum=1)


@dataclass(frozen=True, kw_only=True, slots=True)
class WatchSummary:
    """What a run did: why it stopped, counts, decisions and the latency distribution.

    ``latency_s`` has ``n``, ``p50``, ``p95``, ``max`` and ``mean`` [s] over the evaluated
    fix decisions (not the ``skipped`` ones; None when there were none); ``latencies_s``
    holds every value.

    Parameters
    ----------
    stop_reason : str
        Why the run ended: ``"end_of_replay"``, ``"max_fixes"``, ``"duration"``,
        ``"stopped"`` (the ``stop`` event was set) or ``"interrupted"`` (Ctrl-C).
    lines : int
        Input lines read from every source (GPS and wind layers), source errors excluded.
    fixes : int
        Fix events: accepted fixes plus fix-bearing lines that were rejected or unusable
        (duplicates of the previous epoch not counted).
    decisions : int
        Decision records written, fix-driven and timer (heartbeat) ones alike.
    go_decisions : int
        How many of them were GO.
    counts : dict of str to int
        Occurrences by key, sorted: line statuses (:data:`~parafsi.groundstation.fixes.
        LINE_STATUSES`), fix rejections (``outlier``, ``duplicate``, ...), ``wind_<status>``
        of layer lines, ``skipped``, ``source_errors``, ``internal_errors`` and
        ``log_write_errors``.
    latency_s : dict of str to float or None
        Arrival-to-decision latency statistics [s]: ``n`` (an int), ``p50``, ``p95``,
        ``max``, ``mean``.
    latencies_s : tuple of float
        Every arrival-to-decision latency [s], in decision order; left out of
        :meth:`to_dict`.
    first_go_utc : str or None
        Time of the first GO decision (ISO 8601 UTC), None when there was none.
    started_utc : str or None
        Start of the run on its clock (ISO 8601 UTC): the first input time of a replay, the
        wall clock of a live run.
    ended_utc : str or None
        End of the run on the same clock (ISO 8601 UTC).
    out_dir : str or None
        Output folder of the logs, ``summary.json`` and the live view; None when nothing
        was written.
    """

    stop_reason: str
    lines: int
    fixes: int
    decisions: int
    go_decisions: int
    counts: dict[str, int]
    latency_s: dict[str, float | None]
    latencies_s: tuple[float, ...]
    first_go_utc: str | None
    started_utc: str | None
    ended_utc: str | None
    out_dir: str | None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (without the individual latencies)."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "latencies_s"}


# --------------------------------------------------------------------------------------------
# The loop


@dataclass(slots=True)
class _FixEvent:
    code: str                 # "accepted" or a fault code
    message: str
    arrival_s: float
    perf_s: float
    fix_time_s: float | None


def _num(x: float | None, nd: int | None = None) -> float | None:
    if x is None:
        return None
    x = float(x)
    if not math.isfinite(x):
        return None
    return round(x, nd) if nd is not None else x


def _deg(x_rad: float | None) -> float | None:
    return None if x_rad is None else _num(math.degrees(x_rad), 8)


class WatchLoop:
    """The online decision loop (see the module docstring); :meth:`run` runs it.

    Parameters
    ----------
    gps : str, path, LiveSource or ReplayFile
        GPS SOURCE (:func:`parafsi.groundstation.sources.parse_source`).
    wind : str, path, WindFileSource, LiveSource or ReplayFile
        Wind SOURCE: a profile file (re-read on change) or a stream of layers (a live
        source, or a file with a time column, replayed).
    area : CircleArea or PolygonArea
        Landing area; its frame is the NED frame of the predictions.
    predictor : Predictor
        Impact predictor.
    settings : WatchSettings
        Loop settings.
    out_dir : path-like or None
        Folder for ``decisions.jsonl``, ``input.jsonl``, ``summary.json`` and the live view
        (None: no files).
    emit : callable or None
        ``emit(line)`` for each decision line (the CLI prints it).
    on_decision : callable or None
        ``on_decision(record)`` after each decision is written (for embedding and tests).
    stop : threading.Event or None
        Set it to stop the loop (the CLI sets it on SIGINT).
    progress : callable or None
        ``progress(done, total)``.
    """

    def __init__(self, *, gps: Any, wind: Any, area: CircleArea | PolygonArea,
                 predictor: Predictor, settings: WatchSettings | None = None,
                 out_dir: str | Path | None = None, emit: Callable[[str], None] | None = None,
                 on_decision: Callable[[dict[str, Any]], None] | None = None,
                 stop: threading.Event | None = None,
                 progress: Callable[[int, int], None] | None = None) -> None:
        self.settings = settings or WatchSettings()
        self.area = area
        self.predictor = predictor
        self.out_dir = None if out_dir is None else Path(out_dir)
        self._emit_cb, self._on_decision, self._progress = emit, on_decision, progress
        self.stop = stop or threading.Event()
        s = self.settings
        self._replays: list[ReplayFile] = []
        self._live: list[LiveSource] = []
        self._gps_source = self._make_gps(gps)
        self._wind_file: WindFileSource | None = None
        self._wind_stream: LayerStream | None = None
        self._wind_header: list[str] | None = None
        self._wind_source = self._make_wind(wind)
        self.decoder = GpsDecoder()
        self.estimator = ReleaseStateEstimator(area.frame, s.estimator)
        self.decider = ReleaseDecider(s.decision)
        self._region = RegionTracker(area, s.decision.go_threshold)
        self._queue: queue.Queue = queue.Queue()
        self.counts: collections.Counter = collections.Counter()
        self._track: collections.deque = collections.deque(maxlen=s.track_points)
        self._latencies: list[float] = []
        self._lines = self._fix_events = self._decisions = self._go = 0
        self._first_go: float | None = None
        self._wind_status: str | None = None
        self._last_poll: WindPoll | None = None
        self._fix_fault: _FixEvent | None = None
        self._stop_reason = "running"
        self._decision_log: JsonlLog | None = None
        self._input_log: JsonlLog | None = None
        self._view: LiveView | None = None
        self._started: float | None = None
        self._bad_second, self._bad_logged, self._bad_suppressed_in_second = -1, 0, 0
        self._cap_future_replay_layers()

    def _cap_future_replay_layers(self) -> None:
        """A replayed layer log must not outlast the replayed GPS log: a layer dated after
        the last fix is delivered at that fix's time (and, more than MAX_LAYER_LEAD_S ahead,
        rejected as ``future`` on arrival) instead of keeping the replay alive until then."""
        gps = [r for r in self._replays if r.channel == "gps" and r.times]
        if not gps:
            return
        limit = max(r.times[-1] for r in gps)
        for r in self._replays:
            if r.channel == "wind" and r.times and r.times[-1] > limit:
                r.times = [min(t, limit) for t in r.times]

    # -- construction -----------------------------------------------------------------
    def _make_gps(self, gps: Any) -> str:
        src = parse_source(gps, channel="gps", baud=self.settings.baud) if isinstance(
            gps, str) else gps
        if isinstance(src, Path):
            src = ReplayFile(src, "gps", gps_timeline)
        if isinstance(src, ReplayFile):
            self._replays.append(src)
        elif isinstance(src, LiveSource):
            self._live.append(src)
        else:
            raise ParameterError(f"WatchLoop: gps must be a SOURCE string, a path, a "
                                 f"LiveSource or a ReplayFile. Got {type(gps).__name__}.")
        return src.name

    def _make_wind(self, wind: Any) -> str:
        src = wind
        if isinstance(wind, str):
            try:
                src = parse_source(wind, channel="wind", baud=self.settings.baud)
            except ParameterError:
                # A profile file that does not exist yet is allowed (NO-GO until it
                # appears) when its folder exists; a typo in a URL or folder is not.
                schemes = tuple(f"{k}:" for k in SOURCE_SCHEMES)
                if ("://" in wind or wind.lower().startswith(schemes)
                        or not Path(wind).parent.is_dir()):
                    raise
                src = Path(wind)
        if isinstance(src, Path):
            src = self._wind_path(src, self.settings.wind_roughness_length_m)
        if isinstance(src, WindFileSource):
            self._wind_file = src
            return src.name
        self._wind_stream = LayerStream(max_age_s=self.settings.wind_max_age_s,
                                        merge_m=self.settings.wind_merge_m,
                                        roughness_length_m=self.settings.wind_roughness_length_m,
                                        name=getattr(src, "name", "stream"))
        if isinstance(src, ReplayFile):
            self._replays.append(src)
        elif isinstance(src, LiveSource):
            self._live.append(src)
        else:
            raise ParameterError(f"WatchLoop: wind must be a SOURCE string, a path, a "
                                 f"WindFileSource, a LiveSource or a ReplayFile. Got "
                                 f"{type(wind).__name__}.")
        return self._wind_stream.name

    @staticmethod
    def _wind_path(path: Path, z0_m: float) -> WindFileSource | ReplayFile:
        """A profile file, or a layer log (a CSV whose header has a time column, or JSON
        lines) to replay."""
        if not path.exists():
            logger.warning("wind profile file %s does not exist yet: NO-GO until it does",
                           path)
            return WindFileSource(path, roughness_length_m=z0_m)
        if path.suffix.lower() == ".jsonl":
            return ReplayFile(path, "wind", layer_timeline)
        with open(path, encoding="utf-8", errors="replace") as fh:
            first = next((ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")),
                         "")
        header = is_layer_header(first)
        if header is not None and any(h in header for h in ("time", "time_utc", "timestamp",
                                                             "utc", "time_s")):
            return ReplayFile(path, "wind", layer_timeline)
        return WindFileSource(path, roughness_length_m=z0_m)

    # -- run --------------------------------------------------------------------------
    def _open(self) -> None:
        if self.out_dir is not None:
            self._decision_log = JsonlLog(self.out_dir / "decisions.jsonl")
            self._input_log = JsonlLog(self.out_dir / "input.jsonl")
            self._view = LiveView(self.out_dir, png=self.settings.view_png,
                                  min_interval_s=self.settings.view_interval_s)
        warm_up = getattr(self.predictor, "warm_up", None)
        if callable(warm_up):
            try:
                warm_up()
            except Exception as err:  # a failing warm-up shows again, as NO-GO, per fix
                logger.warning("predictor warm-up failed: %s", err)
        for src in self._live:
            src.start(self._queue)

    def _close(self) -> None:
        for src in self._live:
            src.close()
        for ln in drain(self._queue):            # lines that arrived during shutdown
            self._ingest_safely(self._clock.stamp(ln), ln)
        if self._view is not None:
            self._view.close()

    def run(self) -> WatchSummary:
        """Run until the replay ends, ``max_fixes``/``duration_s`` is reached or
        :attr:`stop` is set; return the summary (also written to ``summary.json``)."""
        self._clock: WallClock | ReplayClock = WallClock()
        try:
            self._open()
            if self._replays:          # the clock starts after the warm-up and the openings
                first = [r.peek_time() for r in self._replays if r.peek_time() is not None]
                self._clock = ReplayClock(min(first) if first else time.time(),
                                          self.settings.speed)
                self._started = self._clock.start_s
            else:
                self._started = self._clock.now()
            self._write_start()
            self._loop(self._clock)
        except KeyboardInterrupt:
            self._stop_reason = "interrupted"
        finally:
            self._close()
            summary = self._summary(self._clock.now())
            if self._decision_log is not None:
                self._decision_log.write({"type": "end", **summary.to_dict()})
                self._decision_log.close()
            if self._input_log is not None:
                self._input_log.close()
            if self.out_dir is not None:
                try:
                    atomic_write_json(self.out_dir / "summary.json", summary.to_dict())
                except WriteError as err:      # a full disk must not end in a traceback
                    logger.warning("summary.json not written: %s", err)
        return summary

    def _next_replay(self) -> ReplayFile | None:
        best = None
        for r in self._replays:
            t = r.peek_time()
            if t is not None and (best is None or t < best.peek_time()):
                best = r
        return best

    def _loop(self, clock: WallClock | ReplayClock) -> None:
        s = self.settings
        start = self._started
        end = None if s.duration_s is None else start + s.duration_s
        next_timer = start + s.heartbeat_s
        total = sum(len(r) for r in self._replays)
        while True:
            if self.stop.is_set():
                self._stop_reason = "stopped"
                return
            if s.max_fixes is not None and self._fix_events >= s.max_fixes:
                self._stop_reason = "max_fixes"
                return
            if end is not None and clock.now() >= end - _TIME_EPS_S:
                self._stop_reason = "duration"
                return
            nxt = self._next_replay()
            if nxt is None and not self._live:
                self._stop_reason = "end_of_replay"
                return
            target = min(t for t in (None if nxt is None else nxt.peek_time(), next_timer,
                                     end) if t is not None)
            live = clock.wait(target, self._queue, self.stop)
            now = clock.now()
            # The run covers [start, start + duration): nothing at or after the end.
            horizon = now + _TIME_EPS_S if end is None else min(now + _TIME_EPS_S,
                                                                end - _TIME_EPS_S)
            batch = [(clock.stamp(ln), ln) for ln in live]
            while (r := self._next_replay()) is not None and r.peek_time() <= horizon:
                ln = r.pop()
                batch.append((ln.record_time_s, ln))
            events = [ev for t, ln in batch if (ev := self._ingest_safely(t, ln)) is not None]
            if events:
                self._decide_batch(events, now)
                next_timer = now + s.heartbeat_s
            elif next_timer - _TIME_EPS_S <= now < (math.inf if end is None else end):
                self._evaluate_and_emit("timer", now, None)
                next_timer = now + s.heartbeat_s
            if self._progress is not None:
                if total:
                    self._progress(sum(r.position for r in self._replays), total)
                elif s.max_fixes:
                    self._progress(self._fix_events, s.max_fixes)
                elif end is not None:
                    self._progress(int(now - start), int(s.duration_s))

    # -- input ------------------------------------------------------------------------
    def _log_input_event(self, obj: dict[str, Any]) -> None:
        if self._input_log is not None:
            self._input_log.write(obj)

    def _ingest_safely(self, t: float, ln: RawLine) -> _FixEvent | None:
        """:meth:`_ingest`, but a defect on one line is logged and counted, never fatal."""
        try:
            return self._ingest(t, ln)
        except Exception as err:  # the station must outlive a bug on one odd line
            logger.exception("internal error on an input line")
            self.counts["internal_errors"] += 1
            self._log_input_event({"type": "internal_error", "time_s": t,
                                   "time_utc": format_time(t), "channel": ln.channel,
                                   "source": ln.source, "message": repr(err),
                                   **encode_line(ln.data)})
            return None

    def _ingest(self, t: float, ln: RawLine) -> _FixEvent | None:
        if ln.error is not None:
            self.counts["source_errors"] += 1
            self._log_input_event({"type": "source_error", "time_s": t,
                                   "time_utc": format_time(t), "channel": ln.channel,
                                   "source": ln.source, "message": ln.error})
            return None
        self._lines += 1
        text = ln.data.decode("ascii", errors="replace")
        event = None
        if ln.channel == "gps":
            d = self.decoder.decode(text)
            status, message = d.status, d.message
            self.counts[status] += 1
            if d.fix is not None:
                verdict = self.estimator.add(d.fix, t)
                if verdict.accepted:
                    f = d.fix
                    self._track.append(self.estimator.track_ne_m()[-1])
                    event = _FixEvent("accepted", "", t, ln.perf_s, f.time_s)
                else:
                    status, message = verdict.code, verdict.message
                    self.counts[verdict.code] += 1
                    if verdict.code != "duplicate":
                        event = _FixEvent(verdict.code, verdict.message, t, ln.perf_s,
                                          d.fix.time_s)
            elif status == "invalid_fix":
                event = _FixEvent("invalid_fix", message, t, ln.perf_s, d.time_s)
        else:
            status, message = self._ingest_layer(text, t)
            self.counts[f"wind_{status}"] += 1
        if status in _BAD_LINE_STATUSES and not self._bad_line_budget(t):
            self.counts["log_suppressed"] += 1
        else:
            self._log_input_event({"type": "input", "n": self._lines, "time_s": t,
                                   "time_utc": format_time(t), "channel": ln.channel,
                                   "source": ln.source, "status": status, "message": message,
                                   **encode_line(ln.data)})
        if event is not None:
            self._fix_events += 1
        return event

    def _bad_line_budget(self, t: float) -> bool:
        """True while fewer than MAX_BAD_LINES_LOGGED_PER_S bad lines were logged in the
        current second of station time (a flood does not fill the disk)."""
        second = math.floor(t)
        if second != self._bad_second:
            if self._bad_suppressed_in_second:
                self._log_input_event({"type": "suppressed", "time_s": float(self._bad_second),
                                       "time_utc": format_time(self._bad_second),
                                       "lines": self._bad_suppressed_in_second})
            self._bad_second, self._bad_logged, self._bad_suppressed_in_second = second, 0, 0
        if self._bad_logged < MAX_BAD_LINES_LOGGED_PER_S:
            self._bad_logged += 1
            return True
        self._bad_suppressed_in_second += 1
        return False

    def _ingest_layer(self, text: str, t: float) -> tuple[str, str]:
        if self._wind_stream is None:                   # pragma: no cover - guarded above
            return "ignored", "no layer stream"
        if not text.strip() or text.lstrip().startswith("#"):
            return "empty", ""
        header = is_layer_header(text)
        if header is not None:
            self._wind_header = header
            return "header", "layer header"
        try:
            layer = parse_layer_line(text, self._wind_header)
        except Exception as err:
            return "garbage", str(err)
        if layer.time_s is not None and layer.time_s > t + MAX_LAYER_LEAD_S:
            return "future", (f"layer time {format_time(layer.time_s)} is "
                              f"{layer.time_s - t:.0f} s after its arrival "
                              f"{format_time(t)} (more than {MAX_LAYER_LEAD_S:g} s): rejected")
        self._wind_stream.add(layer, t)
        return "layer", f"{layer.altitude_m:g} m"

    def _poll_wind(self, now: float) -> WindPoll:
        poll = (self._wind_file.poll() if self._wind_file is not None
                else self._wind_stream.poll(now))
        if poll.text is not None:
            self._log_input_event({"type": "wind_profile", "time_s": now,
                                   "time_utc": format_time(now), "source": self._wind_source,
                                   "status": poll.status, "message": poll.message,
                                   "sha256": poll.sha256, "text": poll.text})
        elif poll.status != self._wind_status:
            self._log_input_event({"type": "wind_status", "time_s": now,
                                   "time_utc": format_time(now), "source": self._wind_source,
                                   "status": poll.status, "message": poll.message})
        self._wind_status = poll.status
        self._last_poll = poll
        return poll

    # -- decisions --------------------------------------------------------------------
    def _decide_batch(self, events: Sequence[_FixEvent], now: float) -> None:
        if self.settings.coalesce and len(events) > 1:
            for ev in events[:-1]:
                self._emit(self._record("fix", now, ev, Decision(
                    go=False, code="skipped",
                    reason="not evaluated: a newer fix was already waiting"),
                    None, None, None), ev.perf_s)
            events = events[-1:]
        for ev in events:
            self._evaluate_and_emit("fix", now, ev)

    def _evaluate(self, now: float, ev: _FixEvent | None
                  ) -> tuple[Decision, ReleaseState | None, Prediction | None, float | None]:
        dec = self.decider
        poll = self._poll_wind(now)
        arrival = self.estimator.last_arrival_s
        age = None if arrival is None else now - arrival
        if ev is not None and ev.code != "accepted":
            self._fix_fault = ev
            return dec.fault(ev.code, ev.message), None, None, None
        if ev is not None:
            self._fix_fault = None
        elif self._fix_fault is not None:     # timer after a bad fix: still no good fix
            f = self._fix_fault
            return dec.fault(f.code, f"no good fix since: {f.message}"), None, None, None
        state, code, msg = self.estimator.release_state(now)
        if state is None:
            return dec.fault(code, msg), None, None, None
        stale = self.settings.decision.stale_after_s
        if age is not None and age > stale:
            return dec.fault("stale_fix", f"last fix is {age:.1f} s old (> {stale:g} s)"), \
                None, None, None
        if not state.is_finite():
            return dec.fault("not_finite", "release state is not finite"), None, None, None
        if poll.profile is None:
            return dec.fault(_WIND_FAULTS.get(poll.status, "no_wind"), poll.message), \
                state, None, None
        if state.height_agl_m <= 0.0:
            return dec.fault("below_ground", f"release height {state.height_agl_m:.1f} m is "
                                             "not above the landing area"), state, None, None
        ds = self.settings.decision
        cover = poll.profile.coverage(state.height_agl_m, max_gap_m=ds.max_wind_gap_m,
                                      max_extrapolation_m=ds.max_wind_extrapolation_m)
        if not cover.ok:
            return dec.fault(cover.code, cover.reason), state, None, None
        try:
            pred = self.predictor.predict(state, poll.profile)
        except BelowDeploymentHeight as err:
            return dec.fault("below_deployment_height", str(err)), state, None, None
        except Exception as err:
            logger.warning("predictor failed: %s", err, exc_info=True)
            return dec.fault("prediction_failed", f"predictor failed: {err}"), state, None, None
        if not pred.is_finite():
            return dec.fault("not_finite", "prediction is not finite"), state, pred, None
        decision, single = dec.decide(pred, self.area, new_fix=ev is not None)
        return decision, state, pred, single.fraction

    def _evaluate_and_emit(self, trigger: str, now: float, ev: _FixEvent | None) -> None:
        try:
            decision, state, pred, overlap = self._evaluate(now, ev)
        except Exception as err:  # a defect gives NO-GO with the reason, never a dead station
            logger.exception("internal error in an evaluation")
            self.counts["internal_errors"] += 1
            decision = self.decider.fault("internal_error", f"internal error: {err!r}")
            state = pred = overlap = None
        self._emit(self._record(trigger, now, ev, decision, state, pred, overlap),
                   None if ev is None else ev.perf_s)

    def _record(self, trigger: str, now: float, ev: _FixEvent | None, decision: Decision,
                state: ReleaseState | None, pred: Prediction | None,
                overlap: float | None) -> dict[str, Any]:
        arrival = self.estimator.last_arrival_s
        last = self.estimator.last_fix
        frame = self.area.frame
        rec: dict[str, Any] = {
            "type": "decision", "seq": self._decisions + 1, "trigger": trigger,
            "time_utc": format_time(now), "time_s": _num(now, 3),
            "fix_time_utc": format_time(last.time_s) if last else None,
            "fix_age_s": None if arrival is None else _num(now - arrival, 3),
            "decision": decision.label, "code": decision.code, "reason": decision.reason,
            "overlap": _num(overlap, 4), "raw_go": decision.raw_go,
        }
        if pred is not None:
            lat, lon, _ = frame.from_ground_ned(pred.north_m, pred.east_m, 0.0)
            rec.update({
                "impact_lat_deg": _deg(float(lat)), "impact_lon_deg": _deg(float(lon)),
                "impact_north_m": _num(pred.north_m, 2), "impact_east_m": _num(pred.east_m, 2),
                "impact_down_m": 0.0, "radius_m": _num(pred.radius_m, 2),
                "radius_probability": _num(pred.probability, 4),
                "fall_time_s": _num(pred.fall_time_s, 2), "samples": pred.samples,
                "predictor": pred.predictor})
        else:
            rec.update({k: None for k in (
                "impact_lat_deg", "impact_lon_deg", "impact_north_m", "impact_east_m",
                "impact_down_m", "radius_m", "radius_probability", "fall_time_s", "samples")})
            rec["predictor"] = getattr(self.predictor, "name", type(self.predictor).__name__)
        rec.update(self._time_to_go(state, pred))
        if state is not None:
            rec.update({
                "release_lat_deg": _deg(state.lat_rad), "release_lon_deg": _deg(state.lon_rad),
                "release_alt_msl_m": _num(state.altitude_msl_m, 2),
                "release_height_agl_m": _num(state.height_agl_m, 2),
                "release_north_m": _num(state.north_m, 2),
                "release_east_m": _num(state.east_m, 2),
                "release_v_north_m_s": _num(state.v_north_m_s, 3),
                "release_v_east_m_s": _num(state.v_east_m_s, 3),
                "release_v_down_m_s": _num(state.v_down_m_s, 3),
                "extrapolation_s": _num(state.extrapolation_s, 3)})
        poll = self._last_poll
        prof = None if poll is None else poll.profile
        rec.update({"wind_source": self._wind_source,
                    "wind_status": None if poll is None else poll.status,
                    "wind_version": None if prof is None else prof.version,
                    "wind_top_m": None if prof is None else _num(prof.top_m, 1)})
        rec["counts"] = {k: self.counts[k] for k in sorted(self.counts)}
        return rec

    def _time_to_go(self, state: ReleaseState | None, pred: Prediction | None
                    ) -> dict[str, float | None]:
        """``time_to_region_s`` / ``time_in_region_s`` on the present velocity (None
        without a prediction)."""
        none = {"time_to_region_s": None, "time_in_region_s": None}
        if state is None or pred is None or not (state.is_finite() and pred.is_finite()):
            return none
        poll = self._last_poll
        version = None if poll is None or poll.profile is None else poll.profile.version
        try:
            ttg = self._region.update(release_ne_m=(state.north_m, state.east_m),
                                      centre_ne_m=pred.mean_ne_m, radius_m=pred.radius_m,
                                      velocity_ne_m_s=(state.v_north_m_s, state.v_east_m_s),
                                      wind_version=version)
        except Exception:  # time-to-go is advice: a defect there never costs a decision
            logger.exception("internal error in the time-to-go")
            self.counts["internal_errors"] += 1
            return none
        return {"time_to_region_s": _num(ttg.time_to_region_s, 2),
                "time_in_region_s": _num(ttg.time_in_region_s, 2)}

    def _emit(self, rec: dict[str, Any], perf_arrival: float | None) -> None:
        if perf_arrival is not None:
            rec["latency_s"] = round(time.perf_counter() - perf_arrival, 6)
        else:
            rec["latency_s"] = None
        line = to_json_line(rec)
        if self._emit_cb is not None:
            self._emit_cb(line)
        if self._decision_log is not None:
            self._decision_log.write_line(line)
        if perf_arrival is not None and rec["code"] != "skipped":
            self._latencies.append(time.perf_counter() - perf_arrival)
        elif rec["code"] == "skipped":
            self.counts["skipped"] += 1
        self._decisions += 1
        if rec["decision"] == "GO":
            self._go += 1
            if self._first_go is None:
                self._first_go = rec["time_s"]
        if self._view is not None:
            rings = self.area.outlines_ne_m()
            centre = tuple(float(c) for c in self.area.centre_ne_m)
            self._view.submit(ViewSnapshot(area_rings=rings, area_centre=centre,
                                           track=list(self._track), record=rec,
                                           region_rings=list(self._region.rings)))
        if self._on_decision is not None:
            self._on_decision(rec)

    # -- bookkeeping ------------------------------------------------------------------
    def _write_start(self) -> None:
        if self._decision_log is None:
            return
        start = {"type": "start", "parafsi_version": __version__,
                 "time_utc": format_time(self._started), "gps_source": self._gps_source,
                 "wind_source": self._wind_source, "area": self.area.describe(),
                 "predictor": getattr(self.predictor, "name", "?"),
                 "predictor_settings": _describe(self.predictor),
                 "settings": _describe(self.settings)}
        self._decision_log.write(start)

    def _summary(self, now: float) -> WatchSummary:
        lat = np.asarray(self._latencies)
        stats: dict[str, float | None] = {"n": int(lat.size), "p50": None, "p95": None,
                                          "max": None, "mean": None}
        if lat.size:
            stats.update(p50=float(np.percentile(lat, 50)), p95=float(np.percentile(lat, 95)),
                         max=float(lat.max()), mean=float(lat.mean()))
        counts = collections.Counter(self.counts)
        for log in (self._decision_log, self._input_log):
            if log is not None:
                counts["log_write_errors"] += log.errors
                counts["log_rotations"] += log.rotations
                counts["cut_log_lines_terminated"] += log.cut_lines_terminated
        for src in self._live:
            counts["garbage_dropped"] += getattr(src, "dropped", 0)
        counts = {k: v for k, v in sorted(counts.items()) if v}
        return WatchSummary(stop_reason=self._stop_reason, lines=self._lines,
                            fixes=self._fix_events, decisions=self._decisions,
                            go_decisions=self._go, counts=counts, latency_s=stats,
                            latencies_s=tuple(self._latencies),
                            first_go_utc=format_time(self._first_go),
                            started_utc=format_time(self._started),
                            ended_utc=format_time(now),
                            out_dir=None if self.out_dir is None else str(self.out_dir))


def _describe(obj: Any) -> Any:
    """Plain JSON-ready view of a (nested) settings dataclass."""
    import dataclasses

    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: _describe(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                if not f.name.startswith("_")}
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else str(obj)
    if isinstance(obj, (int, str, bool)) or obj is None:
        return obj
    if isinstance(obj, (list, tuple)):
        return [_describe(v) for v in obj]
    return type(obj).__name__


def run_watch(**kwargs: Any) -> WatchSummary:
    """``WatchLoop(**kwargs).run()``; see :class:`WatchLoop` for the arguments."""
    return WatchLoop(**kwargs).run()
