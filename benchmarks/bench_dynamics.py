"""Monte Carlo throughput of the 9-DOF descent model, against the same model one sample at a
time, measured in the same run (ratios, not absolute times, are the result).

The case is the seed's test 2 (251 m, examples/paper_dgb.toml, examples/aero_table,
examples/wind_profile.csv) with the default uncertainties. Three ways to run N samples:

1. ``monte_carlo``: the vectorised batch (parallel fixed-step RK4 over samples);
2. the same compiled RK4 kernel called once per sample from Python (serial);
3. the adaptive solver (scipy DOP853 over the same compiled derivative) once per sample.

    .venv/bin/python benchmarks/bench_dynamics.py [--samples 1000]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from parafsi.config import load_sweep
from parafsi.dynamics import (
    Atmosphere,
    DescentSystem,
    MonteCarloSettings,
    Release,
    Uncertainty,
    monte_carlo,
    predict_impact,
    read_wind_file,
)
from parafsi.dynamics import _kernels as kn
from parafsi.dynamics.montecarlo import _sample
from parafsi.dynamics.simulation import build_inputs
from parafsi.surrogate import AeroTable

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1000)
    parser.add_argument("--serial-samples", type=int, default=200,
                        help="samples for the one-at-a-time kernel baseline")
    parser.add_argument("--adaptive-samples", type=int, default=20,
                        help="samples for the adaptive one-at-a-time baseline")
    args = parser.parse_args()
    cfg = load_sweep(EXAMPLES / "paper_dgb.toml").base
    table = AeroTable.read(EXAMPLES / "aero_table")
    wind = read_wind_file(EXAMPLES / "wind_profile.csv")
    system = DescentSystem.from_case(cfg)
    atm = Atmosphere()
    release = Release(latitude_deg=40.0, longitude_deg=116.0, height_m=251.0)
    unc = Uncertainty.from_case(cfg)
    settings = MonteCarloSettings(n_samples=args.samples)

    t0 = time.perf_counter()
    monte_carlo(release, wind, table, system, unc, atmosphere=atm, nominal=False,
                settings=MonteCarloSettings(n_samples=10))      # compile / load the cache
    warm = time.perf_counter() - t0

    t0 = time.perf_counter()
    pred = monte_carlo(release, wind, table, system, unc, atmosphere=atm, nominal=False,
                       settings=settings)
    t_batch = time.perf_counter() - t0
    rate_batch = args.samples / t_batch

    inputs = build_inputs(system, table, wind=wind, atmosphere=atm)
    n1 = args.serial_samples
    y0, pars, anchors, _, values = _sample(inputs, release, wind, unc, n1, settings.seed)
    out = np.empty((1, kn.N_OUT))
    d = inputs.aero
    trig = system.trigger
    t0 = time.perf_counter()
    for k in range(n1):
        kn.integrate_batch(inputs.kind, y0[k:k + 1].copy(), pars[k:k + 1].copy(), d.static,
                           d.dynamic_pressure_pa, d.opening, inputs.wind_h, inputs.wind_ne,
                           np.ascontiguousarray(values[k:k + 1]), kn.TRIGGER_DELAY,
                           trig.delay_s, anchors[k:k + 1].copy(), settings.time_step_s,
                           settings.t_max_s, out)
    t_serial = time.perf_counter() - t0
    rate_serial = n1 / t_serial

    n2 = args.adaptive_samples
    rng = np.random.default_rng(1)
    t0 = time.perf_counter()
    for _ in range(n2):
        v = rng.normal(0.0, unc.release_velocity_sigma_m_s, 3)
        predict_impact(release.with_velocity(v), wind, table, system, atmosphere=atm)
    t_adapt = time.perf_counter() - t0
    rate_adapt = n2 / t_adapt

    print(f"case: seed test 2, {release.height_m:.0f} m, 9-DOF, RK4 step "
          f"{settings.time_step_s} s; first call (compile or cache load) {warm:.2f} s")
    print(f"{'method':<44}{'samples':>8}{'time [s]':>10}{'samples/s':>12}{'ratio':>8}")
    rows = [("monte_carlo batch (parallel RK4)", args.samples, t_batch, rate_batch),
            ("same kernel, one sample per call", n1, t_serial, rate_serial),
            ("adaptive DOP853, one sample per call", n2, t_adapt, rate_adapt)]
    for name, n, t, r in rows:
        print(f"{name:<44}{n:>8}{t:>10.3f}{r:>12.1f}{rate_batch / r:>8.1f}")
    print(f"batch: {pred.n_samples} impacts, circle r = {pred.radius_m:.2f} m "
          f"({pred.probability:.0%}); target 1000 samples < 5 s: "
          f"{'met' if 1000 / rate_batch < 5.0 else 'NOT met'} "
          f"({1000 / rate_batch:.2f} s per 1000)")


if __name__ == "__main__":
    main()
