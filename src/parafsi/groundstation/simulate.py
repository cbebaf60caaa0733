"""Synthetic balloon-drift GPS logs with a known wind, for tests, examples and benchmarks.

The balloon floats at a given height (optionally climbing) and moves with the wind at its
height (a balloon has no airspeed), integrated with the midpoint rule at 10 steps per fix.
Each epoch gives an RMC then a GGA sentence (the order of u-blox receivers). Faults can be
injected where a real radio link produces them: garbage lines, sentences with a corrupted
checksum, and gaps with no data at all.
"""

from __future__ import annotations

import datetime as _dt
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._validation import check_nonnegative, check_positive
from ..dynamics.geodesy import LocalFrame
from .nmea import format_gga, format_rmc
from .wind import WindProfile

__all__ = ["BalloonTrack", "balloon_track", "nmea_log_lines", "write_wind_csv"]


@dataclass(frozen=True, kw_only=True, slots=True)
class BalloonTrack:
    """Balloon positions at each epoch.

    ``time_s`` UTC POSIX [s]; ``north_m``, ``east_m`` in ``frame`` [m]; ``height_m`` above
    the frame's ground [m]; ``v_north_m_s``, ``v_east_m_s``, ``v_up_m_s`` [m/s].

    Parameters
    ----------
    frame : LocalFrame
        North-East-Down frame of the positions.
    time_s : numpy.ndarray
        UTC time of each epoch (POSIX) [s], shape (n,).
    north_m, east_m : numpy.ndarray
        Horizontal position in ``frame`` at each epoch [m], shape (n,).
    height_m : numpy.ndarray
        Height above the frame's ground at each epoch [m], shape (n,).
    v_north_m_s, v_east_m_s : numpy.ndarray
        Horizontal velocity at each epoch (the wind at the balloon's height) [m/s],
        shape (n,).
    v_up_m_s : float
        Constant vertical speed, up positive [m/s].
    """

    frame: LocalFrame
    time_s: np.ndarray
    north_m: np.ndarray
    east_m: np.ndarray
    height_m: np.ndarray
    v_north_m_s: np.ndarray
    v_east_m_s: np.ndarray
    v_up_m_s: float


def balloon_track(*, frame: LocalFrame, wind: WindProfile, start_time_s: float,
                  start_north_m: float, start_east_m: float, height_m: float,
                  duration_s: float, rate_hz: float = 1.0, climb_rate_m_s: float = 0.0
                  ) -> BalloonTrack:
    """Positions of a balloon drifting with ``wind`` (see the module docstring).

    Parameters
    ----------
    frame : LocalFrame
        Frame of the start position and of the output.
    wind : WindProfile
        Wind the balloon moves with.
    start_time_s : float
        UTC of the first epoch (POSIX) [s].
    start_north_m, start_east_m : float
        First position [m].
    height_m : float
        Height above ground at the start [m].
    duration_s : float
        Length of the track [s] (epochs 0, 1/rate, ... <= duration).
    rate_hz : float, default: 1.0
        Fix rate [Hz].
    climb_rate_m_s : float, default: 0.0
        Vertical speed, up positive [m/s].
    """
    check_positive("balloon_track", "height_m", height_m, unit="m")
    check_positive("balloon_track", "duration_s", duration_s, unit="s")
    check_positive("balloon_track", "rate_hz", rate_hz, unit="Hz")
    dt = 1.0 / rate_hz
    n = math.floor(duration_s * rate_hz + 1e-9) + 1
    t = start_time_s + dt * np.arange(n)
    pos = np.empty((n, 2))
    vel = np.empty((n, 2))
    pos[0] = (start_north_m, start_east_m)
    sub = 10
    for i in range(n):
        hi = height_m + climb_rate_m_s * (t[i] - start_time_s)
        vn, ve = wind.velocity(hi)
        vel[i] = (float(vn), float(ve))
        if i + 1 < n:
            p = pos[i].copy()
            for k in range(sub):
                hm = hi + climb_rate_m_s * (k + 0.5) * dt / sub
                mn, me = wind.velocity(hm)
                p += np.array([float(mn), float(me)]) * dt / sub
            pos[i + 1] = p
    heights = height_m + climb_rate_m_s * (t - start_time_s)
    return BalloonTrack(frame=frame, time_s=t, north_m=pos[:, 0], east_m=pos[:, 1],
                        height_m=heights, v_north_m_s=vel[:, 0], v_east_m_s=vel[:, 1],
                        v_up_m_s=climb_rate_m_s)


def nmea_log_lines(track: BalloonTrack, *, gaps: Sequence[tuple[float, float]] = (),
                   garbage_every: int = 0, corrupt_every: int = 0,
                   position_noise_m: float = 0.0, seed: int = 0) -> list[str]:
    """NMEA lines (RMC + GGA per epoch) of a track, with injected faults.

    Parameters
    ----------
    track : BalloonTrack
        The positions.
    gaps : sequence of (start, end)
        Seconds after the first epoch; epochs with start <= t < end send nothing.
    garbage_every : int, default: 0
        After every k-th epoch insert one garbage line (0: none).
    corrupt_every : int, default: 0
        Corrupt the checksum of the RMC of every k-th epoch (0: none); RMC, so the epoch's
        fix (GGA) survives and the decision sequence stays predictable.
    position_noise_m : float, default: 0.0
        1-sigma white noise added to north and east [m].
    seed : int, default: 0
        Seed of the noise and of the garbage bytes.
    """
    check_nonnegative("nmea_log_lines", "position_noise_m", position_noise_m, unit="m")
    rng = np.random.default_rng(seed)
    lines: list[str] = []
    t0 = float(track.time_s[0])
    f = track.frame
    # Junk a radio link produces; none of it starts with '$', so every line counts as
    # "garbage" (truncated sentences count as checksum failures instead).
    garbage = ("GARBAGE \x7f\x01 radio noise", "lorem ipsum", "\xff\xfe\x00", "@@@@!!!!")
    for i, t in enumerate(track.time_s):
        rel = float(t) - t0
        if any(a <= rel < b for a, b in gaps):
            continue
        n = track.north_m[i] + rng.normal(0.0, position_noise_m) if position_noise_m else \
            track.north_m[i]
        e = track.east_m[i] + rng.normal(0.0, position_noise_m) if position_noise_m else \
            track.east_m[i]
        lat, lon, alt = f.from_ground_ned(n, e, -track.height_m[i])
        utc = _dt.datetime.fromtimestamp(float(t), tz=_dt.UTC)
        tod = utc.hour * 3600 + utc.minute * 60 + utc.second + utc.microsecond * 1e-6
        speed = math.hypot(track.v_north_m_s[i], track.v_east_m_s[i])
        course = math.atan2(track.v_east_m_s[i], track.v_north_m_s[i])
        rmc = format_rmc(time_of_day_s=tod, date=utc.date(), lat_rad=float(lat),
                         lon_rad=float(lon), speed_m_s=speed, course_rad=course)
        if corrupt_every and (i + 1) % corrupt_every == 0:
            bad = "0" if rmc[-1] != "0" else "1"
            rmc = rmc[:-1] + bad
        lines.append(rmc)
        lines.append(format_gga(time_of_day_s=tod, lat_rad=float(lat), lon_rad=float(lon),
                                altitude_msl_m=float(alt),
                                geoid_separation_m=f.geoid_separation_m))
        if garbage_every and (i + 1) % garbage_every == 0:
            lines.append(garbage[int(rng.integers(len(garbage)))])
    return lines


def write_wind_csv(path, wind: WindProfile, *, comment: str = "") -> None:
    """Write ``wind`` as a profile CSV (altitude_m, speed_m_s, direction_deg) atomically.

    Parameters
    ----------
    path : path-like
        CSV file to write (replaced atomically).
    wind : WindProfile
        The profile; each level is written as altitude above ground [m], speed [m/s] and
        the direction the wind blows from [deg, clockwise from true north].
    comment : str, default: ""
        Text written before the header, each non-empty line as a ``# `` comment.
    """
    from .._io import atomic_write_text

    rows = [f"# {c}" for c in comment.splitlines() if c] + [
        "altitude_m,speed_m_s,direction_deg"]
    for z, n, e in zip(wind.altitude_m, wind.north_m_s, wind.east_m_s, strict=True):
        speed = math.hypot(n, e)
        direction = math.degrees(math.atan2(-e, -n)) % 360.0     # blows *from*
        rows.append(f"{z:.3f},{speed:.6f},{direction:.6f}")
    atomic_write_text(path, "\n".join(rows) + "\n")
