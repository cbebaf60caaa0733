"""Hostile descent-model inputs: releases too low to deploy, drifting releases, limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parafsi import ParameterError
from parafsi.dynamics import Release, WindProfile
from parafsi.dynamics.decision import CircleArea, decide_release
from parafsi.dynamics.montecarlo import (
    DEPLOYMENT_MARGIN_M,
    MonteCarloSettings,
    Uncertainty,
    monte_carlo,
)
from parafsi.dynamics.parameters import MAX_RELEASE_HEIGHT_M, MAX_RELEASE_SPEED_M_S

from ..dynamics._helpers import analytic_aero, paper_system

WIND = WindProfile.from_speed_direction([10.0, 50.0, 100.0, 200.0, 300.0],
                                        [3.0, 4.0, 5.0, 6.0, 7.0],
                                        np.radians([300.0, 310.0, 320.0, 330.0, 340.0]))


def _system():
    # the seed's test-1 calibration: line stretch 2.93 s after release (about 42 m of fall)
    return paper_system(descent__deployment_delay_s=2.93, descent__fill_constant=4.965)


def test_release_too_low_to_deploy_is_no_go_with_count():
    # 44 m: about 37 % of the samples hit the ground before line stretch. They used to be
    # dropped silently and the decision said GO for 100 % of the circle.
    rel = Release.balloon(40.0, 116.0, 44.0)
    pred = monte_carlo(rel, WIND, analytic_aero(), _system(), nominal=False,
                       settings=MonteCarloSettings(n_samples=200))
    assert 0 < pred.n_not_deployed < 200
    assert pred.n_not_deployed == pred.n_failed
    assert pred.n_samples + pred.n_not_deployed == 200
    assert pred.probability < 0.95      # the circle cannot hold 95 % of all samples
    assert not pred.deploys
    big = CircleArea(center_ne_m=pred.mean_ne_m, radius_m=1000.0)
    d = decide_release(pred, big, threshold=0.8)
    assert not d.go and d.code == "below_deployment_height"
    assert str(pred.n_not_deployed) in d.reason and "200" in d.reason


def test_high_release_deploys_with_margin_and_is_go():
    rel = Release.balloon(40.0, 116.0, 146.0)
    pred = monte_carlo(rel, WIND, analytic_aero(), _system(), nominal=False,
                       settings=MonteCarloSettings(n_samples=100))
    assert pred.deploys and pred.full_inflation_height_m > DEPLOYMENT_MARGIN_M
    # 146 m - 42 m free fall - the opening: well above ground, below the release
    assert 20.0 < pred.full_inflation_height_m < 146.0 - 40.0
    assert pred.n_not_deployed == 0 and pred.probability == 0.95
    d = decide_release(pred, CircleArea(center_ne_m=pred.mean_ne_m, radius_m=1000.0))
    assert d.go and d.code == "go"


def test_samples_not_deployed_count_against_the_circle():
    # a height where a few samples do not deploy but the nominal does: the radius grows to
    # hold 95 % of *all* samples
    rel = Release.balloon(40.0, 116.0, 50.0)
    s = MonteCarloSettings(n_samples=300)
    pred = monte_carlo(rel, WIND, analytic_aero(), _system(),
                       Uncertainty(release_height_sigma_m=3.0), nominal=False, settings=s)
    n_all = pred.n_samples + pred.n_failed
    miss = np.linalg.norm(pred.impacts_ne_m - pred.mean_ne_m, axis=1)
    inside = np.count_nonzero(miss <= pred.radius_m)
    assert inside / n_all == pytest.approx(pred.probability, abs=1.0 / n_all)
    if pred.n_failed:
        assert np.quantile(miss, 0.95) <= pred.radius_m


def test_release_below_payload_length_refused_at_once():
    system = _system()
    low = system.payload.length_below_hinge_m          # 0.8 m cylinder, no riser
    assert low == pytest.approx(0.8)
    with pytest.raises(ParameterError, match="payload's length below the hinge"):
        monte_carlo(Release.balloon(40.0, 116.0, 0.7), WIND, analytic_aero(), system,
                    settings=MonteCarloSettings(n_samples=10))
    from parafsi.dynamics import predict_impact

    with pytest.raises(ParameterError, match="payload's length below the hinge"):
        predict_impact(Release.balloon(40.0, 116.0, 0.5), WIND, analytic_aero(), system)


def test_monte_carlo_height_clamp_keeps_the_payload_above_ground():
    # a 50 m height sigma on a 5 m release: no sample may start with the payload in the
    # ground (the clamp used to be 0.5 m, below the 0.8 m payload)
    from parafsi.dynamics.montecarlo import _sample
    from parafsi.dynamics.simulation import build_inputs

    system = _system()
    inputs = build_inputs(system, analytic_aero(), wind=WIND)
    y0 = _sample(inputs, Release.balloon(40.0, 116.0, 5.0), WIND,
                 Uncertainty(release_height_sigma_m=50.0), 500, 3)[0]
    heights = -y0[:, 2]
    assert np.count_nonzero(heights < 1.0) > 100          # the clamp is active
    assert heights.min() >= system.payload.length_below_hinge_m + 0.01 - 1e-12


def test_drifting_release_moves_with_the_sampled_wind_bias_exactly():
    # A free balloon drifts with the air: with only a wind bias b (constant in altitude),
    # the whole descent is the nominal one in a frame moving with b, so each impact is the
    # nominal impact + b * fall time, exactly (Galilean invariance). Before, the release
    # velocity ignored the sampled bias: scatter 0.36x the exact value.
    sigma = 1.0
    unc = Uncertainty(wind_bias_sigma_m_s=sigma, wind_error_sigma_m_s=0.0,
                      release_position_sigma_m=0.0, release_height_sigma_m=0.0,
                      release_velocity_sigma_m_s=0.0, payload_mass_sigma_kg=0.0,
                      aero_sigma_scale=0.0, opening_time_sigma_fraction=0.0)
    rel = Release.balloon(40.0, 116.0, 146.0, wind=WIND)
    assert rel.drifts_with_wind
    s = MonteCarloSettings(n_samples=200, seed=7)
    pred = monte_carlo(rel, WIND, analytic_aero(), _system(), unc, nominal=False, settings=s)
    none = monte_carlo(rel, WIND, analytic_aero(), _system(), Uncertainty.none(),
                       nominal=False, settings=MonteCarloSettings(n_samples=2, seed=7))
    t_fall = float(none.times_s[0])
    # the bias draws: stream "wind" of SeedSequence(seed), first call standard_normal((n, 2))
    streams = np.random.SeedSequence(s.seed).spawn(6)
    bias = sigma * np.random.default_rng(streams[1]).standard_normal((s.n_samples, 2))
    expected = none.impacts_ne_m[0] + bias * t_fall
    assert np.max(np.abs(pred.impacts_ne_m - expected)) < 1e-6
    np.testing.assert_allclose(pred.times_s, t_fall, atol=1e-9)
    # so the 95 % circle is the 2-D Gaussian's: sigma T sqrt(-2 ln 0.05), to sampling error
    exact = sigma * t_fall * math.sqrt(-2.0 * math.log(0.05))
    assert pred.radius_m == pytest.approx(exact, rel=0.15)


def test_tethered_release_does_not_drift():
    rel = Release.balloon(40.0, 116.0, 146.0)
    assert not rel.drifts_with_wind
    assert not rel.with_velocity([1.0, 0.0, 0.0]).drifts_with_wind
    assert Release.aircraft(40.0, 116.0, 146.0, airspeed_m_s=40.0, heading_rad=0.0,
                            wind=WIND).drifts_with_wind


@pytest.mark.parametrize("kw, match", [
    ({"height_m": MAX_RELEASE_HEIGHT_M * 2}, "height_m"),
    ({"height_m": 100.0, "velocity_ned_m_s": [MAX_RELEASE_SPEED_M_S + 1, 0.0, 0.0]},
     "release speed"),
    ({"height_m": 100.0, "velocity_ned_m_s": [1e6, 0.0, 0.0]}, "release speed"),
])
def test_release_limits(kw, match):
    with pytest.raises(ParameterError, match=match):
        Release(latitude_deg=40.0, longitude_deg=116.0, **kw)


def test_watch_monte_carlo_predictor_says_below_deployment_height():
    # the ground station's Monte Carlo predictor turns a release too low to deploy into
    # the NO-GO code below_deployment_height (not a GO on the deployed samples)
    from pathlib import Path

    from parafsi.config import load_sweep
    from parafsi.dynamics import LocalFrame, WindProfile
    from parafsi.groundstation.dynamics_adapter import (
        BelowDeploymentHeight,
        MonteCarloPredictor,
    )
    from parafsi.groundstation.predictor import ReleaseState
    from parafsi.surrogate import AeroTable

    ex = Path(__file__).resolve().parents[2] / "examples"
    cfg = next(c for c in load_sweep(ex / "paper_dgb.toml").cases()
               if c.case.kind == "finite_mass")
    frame = LocalFrame.on_ground(lat0_rad=math.radians(40.0), lon0_rad=math.radians(116.0),
                                 ground_altitude_m=50.0)
    pred = MonteCarloPredictor.from_case(cfg, AeroTable.read(ex / "aero_table"), samples=100,
                                         frame=frame)
    wind = WindProfile.from_speed_direction([0.0, 500.0], [3.0, 3.0], [0.0, 0.0])
    for height, deploys in ((44.0, False), (146.0, True)):
        lat, lon, alt = frame.from_ground_ned(0.0, 0.0, -height)
        state = ReleaseState(time_s=0.0, north_m=0.0, east_m=0.0, down_m=-height,
                             v_north_m_s=0.0, v_east_m_s=0.0, v_down_m_s=0.0,
                             lat_rad=float(lat), lon_rad=float(lon),
                             altitude_msl_m=float(alt), fix_time_s=0.0, extrapolation_s=0.0,
                             fixes_used=4)
        if deploys:
            assert pred.predict(state, wind).radius_m > 0
        else:
            with pytest.raises(BelowDeploymentHeight, match="below deployment height"):
                pred.predict(state, wind)
