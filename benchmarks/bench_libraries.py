"""The well-kept libraries parafsi uses instead of its own code, timed against the obvious
alternative in the same run (ratios, not absolute times, are the result).

1. PCHIP of many curves, one query each (the AeroTable's dynamic-pressure axis):
   ``surrogate._interp.pchip_rows`` (one scipy ``PchipInterpolator`` over all curves,
   evaluated per row) against one scipy interpolator per curve.
2. Geodetic -> local NED (the ground station's per-fix conversion, pymap3d) against the
   same conversion written out in numpy through ECEF (the former own implementation).
3. NMEA sentence parsing (pynmea2 under ``groundstation.nmea``) per line.

    .venv/bin/python benchmarks/bench_libraries.py [--rows 2000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.interpolate import PchipInterpolator

from parafsi.dynamics.geodesy import WGS84_A_M, WGS84_F, LocalFrame
from parafsi.groundstation.nmea import format_gga, parse_sentence
from parafsi.surrogate._interp import pchip_rows


def _best(fn, repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def _ecef_ned(lat_deg, lon_deg, h, lat0, lon0, h0):
    e2 = WGS84_F * (2.0 - WGS84_F)

    def ecef(la, lo, hh):
        n = WGS84_A_M / np.sqrt(1.0 - e2 * np.sin(la) ** 2)
        return np.stack([(n + hh) * np.cos(la) * np.cos(lo), (n + hh) * np.cos(la) * np.sin(lo),
                         (n * (1.0 - e2) + hh) * np.sin(la)], axis=-1)

    la0, lo0 = math.radians(lat0), math.radians(lon0)
    sl, cl, so, co = math.sin(la0), math.cos(la0), math.sin(lo0), math.cos(lo0)
    rot = np.array([[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]])
    d = ecef(np.radians(lat_deg), np.radians(lon_deg), h) - ecef(la0, lo0, h0)
    return d @ rot.T


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--rows", type=int, default=2000, help="curves / queries (PCHIP)")
    p.add_argument("--repeat", type=int, default=5, help="repetitions (best is kept)")
    args = p.parse_args(argv)
    rng = np.random.default_rng(0)
    x = np.array([0.0, 200.0, 400.0, 800.0, 1600.0])
    y = np.cumsum(rng.uniform(0.0, 1.0, (args.rows, x.size)), axis=1)
    xq = rng.uniform(0.0, 1600.0, args.rows)
    t_rows = _best(lambda: pchip_rows(x, y, xq), args.repeat)
    t_loop = _best(lambda: [PchipInterpolator(x, y[i])(xq[i]) for i in range(args.rows)],
                   args.repeat)
    err = np.abs(pchip_rows(x, y, xq) - [PchipInterpolator(x, y[i])(xq[i])
                                         for i in range(args.rows)]).max()
    print(f"pchip_rows ({args.rows} curves): {t_loop / t_rows:.1f}x faster than one scipy "
          f"interpolator per curve (max difference {err:.1e})")
    frame = LocalFrame(latitude_deg=40.0, longitude_deg=116.0, height_m=50.0)
    lat, lon = 40.001, 116.002
    n_calls = 2000
    t_lib = _best(lambda: [frame.to_ned(lat, lon, 146.0) for _ in range(n_calls)], args.repeat)
    t_own = _best(lambda: [_ecef_ned(lat, lon, 196.0, 40.0, 116.0, 50.0)
                           for _ in range(n_calls)], args.repeat)
    print(f"geodetic -> NED, one fix per call: pymap3d {t_lib / n_calls * 1e6:.0f} us, "
          f"numpy ECEF {t_own / n_calls * 1e6:.0f} us per call (ratio {t_lib / t_own:.2f})")
    line = format_gga(time_of_day_s=36000.0, lat_rad=math.radians(40.0),
                      lon_rad=math.radians(116.0), altitude_msl_m=246.0)
    t_nmea = _best(lambda: [parse_sentence(line) for _ in range(n_calls)], args.repeat)
    need = 10 * 2                     # a 10 Hz receiver sending GGA + RMC each epoch
    print(f"NMEA GGA parse (pynmea2 + our fault rules): {t_nmea / n_calls * 1e6:.0f} us per "
          f"sentence, {n_calls / t_nmea:.0f} sentences/s (a 10 Hz receiver needs {need})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
