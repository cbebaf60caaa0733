"""Release-state estimation from successive GPS fixes, with latency compensation.

Position is the latest accepted fix, in the landing-area frame. Velocity is the
least-squares slope of position against GPS time over the fixes of the last
``velocity_window_s`` (two fixes give the finite difference), so it uses the receiver's own
time stamps, not the jittery arrival times. The release state is extrapolated at constant
velocity to the moment the payload would actually separate:

    t_release - t_fix = (now - arrival of the fix) + gps_latency_s + release_latency_s

(reference/dynamics.md §5.6: predict from the state at t + latency).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from .._validation import check_integer, check_interval, check_positive
from ..dynamics.geodesy import LocalFrame
from .fixes import GpsFix
from .predictor import ReleaseState

__all__ = ["EstimatorSettings", "FixVerdict", "ReleaseStateEstimator"]


#: Longest GPS or release latency accepted [s].
MAX_LATENCY_S = 10.0


@dataclass(frozen=True, kw_only=True, slots=True)
class EstimatorSettings:
    """Settings of :class:`ReleaseStateEstimator`.

    Parameters
    ----------
    velocity_window_s : float, default: 4.0
        Fixes younger than this (GPS time, relative to the latest) enter the velocity fit
        [s]: five fixes at 1 Hz, which averages GPS position noise while following the slow
        accelerations of a drifting balloon.
    min_fixes : int, default: 2
        Fewest fixes in the window for a velocity (2 = finite difference).
    max_hdop : float, default: 5.0
        Fixes with a larger horizontal dilution of precision are rejected [-] (the usual DOP
        rating: 2-5 good, 5-10 moderate).
    max_speed_m_s : float, default: 100.0
        A fix implying a faster jump from the previous accepted fix is an outlier [m/s]
        (well above any balloon drift at release heights).
    outlier_reset_count : int, default: 3
        After this many consecutive outliers the track restarts from the newest fix (the
        previous fix was the bad one).
    gps_latency_s : float, default: 0.0
        Assumed delay between the fix epoch and its arrival (receiver + link) [s]; measure it
        for the receiver and radio used.
    release_latency_s : float, default: 0.5
        Delay between a GO and the physical separation (operator + release mechanism) [s]
        (reference/dynamics.md §5.4 uses 0.5 s); both latencies in [0, ``MAX_LATENCY_S``].
    """

    velocity_window_s: float = 4.0
    min_fixes: int = 2
    max_hdop: float = 5.0
    max_speed_m_s: float = 100.0
    outlier_reset_count: int = 3
    gps_latency_s: float = 0.0
    release_latency_s: float = 0.5

    def __post_init__(self) -> None:
        check_positive("EstimatorSettings", "velocity_window_s", self.velocity_window_s,
                       unit="s")
        check_integer("EstimatorSettings", "min_fixes", self.min_fixes, minimum=2)
        check_positive("EstimatorSettings", "max_hdop", self.max_hdop)
        check_positive("EstimatorSettings", "max_speed_m_s", self.max_speed_m_s, unit="m/s")
        check_integer("EstimatorSettings", "outlier_reset_count", self.outlier_reset_count,
                      minimum=1)
        # latencies beyond MAX_LATENCY_S extrapolate a balloon's drift far past what the
        # velocity fit supports: a typo (ms for s), not a release mechanism
        check_interval("EstimatorSettings", "gps_latency_s", self.gps_latency_s, low=0.0,
                       high=MAX_LATENCY_S, unit="s")
        check_interval("EstimatorSettings", "release_latency_s", self.release_latency_s,
                       low=0.0, high=MAX_LATENCY_S, unit="s")


@dataclass(frozen=True, kw_only=True, slots=True)
class FixVerdict:
    """Whether a fix was accepted; ``code`` is ``accepted``, ``duplicate``,
    ``out_of_order``, ``poor_fix`` or ``outlier``, with a message for rejections.

    Parameters
    ----------
    code : str
        ``"accepted"``, or why the fix was rejected: ``"duplicate"`` (same epoch as the
        previous fix), ``"out_of_order"``, ``"poor_fix"`` (not finite or HDOP too high) or
        ``"outlier"`` (implied speed above the limit).
    message : str, default: ""
        Human-readable explanation of a rejection; empty for accepted fixes.
    """

    code: str
    message: str = ""

    @property
    def accepted(self) -> bool:
        return self.code == "accepted"


@dataclass(frozen=True, slots=True)
class _Track:
    time_s: float
    arrival_s: float
    ned: tuple[float, float, float]
    fix: GpsFix


class ReleaseStateEstimator:
    """Keeps the recent accepted fixes and turns them into a :class:`ReleaseState`.

    Parameters
    ----------
    frame : LocalFrame
        Landing-area frame.
    settings : EstimatorSettings
        Windows, thresholds and latencies.
    """

    def __init__(self, frame: LocalFrame, settings: EstimatorSettings | None = None) -> None:
        self.frame = frame
        self.settings = settings or EstimatorSettings()
        self._track: deque[_Track] = deque()
        self._outliers = 0

    @property
    def last_fix(self) -> GpsFix | None:
        """The latest accepted fix."""
        return self._track[-1].fix if self._track else None

    @property
    def last_arrival_s(self) -> float | None:
        """Station time at which the latest accepted fix arrived [s]."""
        return self._track[-1].arrival_s if self._track else None

    def track_ne_m(self) -> list[tuple[float, float]]:
        """(north, east) of the fixes in the window [m], for the live view."""
        return [(t.ned[0], t.ned[1]) for t in self._track]

    def add(self, fix: GpsFix, arrival_s: float) -> FixVerdict:
        """Offer a fix that arrived at station time ``arrival_s`` [s]."""
        s = self.settings
        n, e, d = self.frame.to_ground_ned(fix.lat_rad, fix.lon_rad, fix.altitude_msl_m)
        ned = (float(n), float(e), float(d))
        if not all(math.isfinite(v) for v in ned):
            return FixVerdict(code="poor_fix", message="fix position is not finite")
        if fix.hdop is not None and fix.hdop > s.max_hdop:
            return FixVerdict(code="poor_fix",
                              message=f"HDOP {fix.hdop:g} > {s.max_hdop:g}")
        if self._track:
            last = self._track[-1]
            dt = fix.time_s - last.time_s
            if abs(dt) < 1e-6:
                return FixVerdict(code="duplicate", message="same epoch as the previous fix")
            if dt < 0:
                return FixVerdict(code="out_of_order",
                                  message=f"fix is {-dt:.2f} s older than the previous one")
            jump = math.dist(ned, last.ned)
            if jump / dt > s.max_speed_m_s:
                self._outliers += 1
                if self._outliers < s.outlier_reset_count:
                    return FixVerdict(code="outlier",
                                      message=f"jump of {jump:.1f} m in {dt:.2f} s "
                                              f"(> {s.max_speed_m_s:g} m/s)")
                self._track.clear()               # the old track was the outlier
        self._outliers = 0
        self._track.append(_Track(time_s=fix.time_s, arrival_s=arrival_s, ned=ned, fix=fix))
        while self._track and self._track[0].time_s < fix.time_s - s.velocity_window_s - 1e-6:
            self._track.popleft()
        return FixVerdict(code="accepted")

    def velocity(self) -> tuple[np.ndarray, int] | None:
        """Least-squares velocity over the window [m/s] and the number of fixes used."""
        if len(self._track) < self.settings.min_fixes:
            return None
        t = np.array([x.time_s for x in self._track])
        p = np.array([x.ned for x in self._track])
        tc = t - t.mean()
        denom = float(tc @ tc)
        if denom <= 0.0:
            return None
        return (tc @ (p - p.mean(axis=0))) / denom, len(t)

    def release_state(self, now_s: float) -> tuple[ReleaseState | None, str, str]:
        """The release state for a GO given at station time ``now_s`` [s].

        Returns
        -------
        state : ReleaseState or None
        code : str
            ``ok``, ``no_fix`` or ``no_velocity``.
        message : str
            Why there is no state.
        """
        if not self._track:
            return None, "no_fix", "no GPS fix yet"
        vel = self.velocity()
        if vel is None:
            return None, "no_velocity", (
                f"velocity unknown: {len(self._track)} fix(es) in the last "
                f"{self.settings.velocity_window_s:g} s, need {self.settings.min_fixes}")
        v, used = vel
        last = self._track[-1]
        s = self.settings
        horizon = max(0.0, now_s - last.arrival_s) + s.gps_latency_s + s.release_latency_s
        n, e, d = (last.ned[i] + v[i] * horizon for i in range(3))
        lat, lon, alt = self.frame.from_ground_ned(n, e, d)
        state = ReleaseState(time_s=last.time_s + horizon, north_m=float(n), east_m=float(e),
                             down_m=float(d), v_north_m_s=float(v[0]),
                             v_east_m_s=float(v[1]), v_down_m_s=float(v[2]),
                             lat_rad=float(lat), lon_rad=float(lon),
                             altitude_msl_m=float(alt), fix_time_s=last.time_s,
                             extrapolation_s=horizon, fixes_used=used)
        return state, "ok", ""

    def reset(self) -> None:
        """Forget every fix (used after a restart)."""
        self._track.clear()
        self._outliers = 0
