"""Write examples/balloon_drift.nmea: a synthetic balloon-drift GPS log for ``parafsi watch``.

The balloon floats 146 m above the example landing field (the seed's airdrop test 1 height)
and drifts with the wind of examples/wind_profile.csv at that height (4.6 m/s from 309 deg).
Its track is laid so that the predicted impact (about 27 m downwind of the release with
examples/paper_dgb.toml and examples/aero_table) crosses examples/landing_area.geojson about
70 s into the log. Ground altitude: 50 m above mean sea level (pass ``--ground-altitude 50``).

Like a real radio link the log has faults: a garbage line every 9 epochs, a corrupted RMC
checksum every 13, and a 5 s gap with no data from 20 s to 25 s. Positions carry 0.5 m of
white noise (seeded, so the file is reproducible).

Run from the repository root::

    .venv/bin/python benchmarks/make_balloon_drift.py            # writes the example
    .venv/bin/python benchmarks/make_balloon_drift.py -o my.nmea --duration 300
"""

from __future__ import annotations

import argparse
import datetime as dt
import math
from pathlib import Path

from parafsi._io import atomic_write_text
from parafsi.groundstation import WindFileSource, read_landing_area
from parafsi.groundstation.simulate import balloon_track, nmea_log_lines

ROOT = Path(__file__).resolve().parents[1]
GROUND_ALTITUDE_M = 50.0
HEIGHT_M = 146.0
#: Impact offset from the release point (north, east) [m] for this wind, case and table: the
#: Monte Carlo mean of ``parafsi watch`` at the default settings (200 samples).
DRIFT_NE_M = (-16.7, 21.7)
CROSSING_S = 70.0
START = dt.datetime(2024, 5, 3, 10, 0, 0, tzinfo=dt.UTC)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-o", "--out", default=str(ROOT / "examples" / "balloon_drift.nmea"))
    p.add_argument("--duration", type=float, default=120.0, help="log length [s]")
    args = p.parse_args(argv)
    area = read_landing_area(ROOT / "examples" / "landing_area.geojson",
                             ground_altitude_m=GROUND_ALTITUDE_M)
    wind = WindFileSource(ROOT / "examples" / "wind_profile.csv").poll().profile
    vn, ve = (float(v) for v in wind.velocity(HEIGHT_M))
    cn, ce = area.centre_ne_m
    # Where the balloon must be at CROSSING_S for the impact to land on the area centre.
    n0 = cn - DRIFT_NE_M[0] - vn * CROSSING_S
    e0 = ce - DRIFT_NE_M[1] - ve * CROSSING_S
    track = balloon_track(frame=area.frame, wind=wind, start_time_s=START.timestamp(),
                          start_north_m=n0, start_east_m=e0, height_m=HEIGHT_M,
                          duration_s=args.duration)
    lines = nmea_log_lines(track, gaps=[(20.0, 25.0)], garbage_every=9, corrupt_every=13,
                           position_noise_m=0.5, seed=146)
    atomic_write_text(args.out, "\r\n".join(lines) + "\r\n")
    print(f"wrote {args.out}: {len(lines)} lines, {len(track.time_s)} epochs, wind at "
          f"{HEIGHT_M:g} m {math.hypot(vn, ve):.2f} m/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
