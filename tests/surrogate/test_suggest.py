"""``parafsi fit --suggest``: the greedy IMSE design, its case file, and that it beats a grid
and random runs on the embedded model."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import cho_factor, cho_solve

import parafsi.dynamics  # noqa: F401  (loads numba at collection, before the state guard)
from parafsi.cli import main
from parafsi.config import load_sweep
from parafsi.pipeline.demo import COARSE_OVERRIDES
from parafsi.pipeline.embedded import active_learning_study
from parafsi.surrogate import FitSettings, fit_summary_dir
from parafsi.surrogate.suggest import Envelope, integrated_variance, suggest_runs

from ..cli.test_predict import EXAMPLES
from ._synthetic import RHO, write_summary_dir

FAST = FitSettings(n_restarts_optimizer=0, cv_max_loo=4, cv_folds=4)


@pytest.fixture(scope="module")
def small_fit(tmp_path_factory):
    root = tmp_path_factory.mktemp("small")
    write_summary_dir(root, alphas_deg=[0, 6, 12, 18], speeds_m_s=(20.0, 35.0), noise=0.003,
                      seed=7, use_q_law=True)
    return fit_summary_dir(root, FAST)


def _brute_imse(model, columns, X_new, env_X, w):
    """Posterior variance with the fitted hyperparameters, from a fresh Cholesky factor of
    the enlarged training set (independent of the rank-one updates)."""
    k_full = model.gp_.kernel_
    base = k_full.k1
    xs = np.vstack([model.gp_.X_train_, model._scale_x(X_new)])
    K = k_full(xs) + 1e-10 * np.eye(len(xs))
    c = cho_factor(K, lower=True)
    es = model._scale_x(env_X)
    kx = base(xs, es)
    var = np.diag(base(es)) - np.einsum("ij,ij->j", kx, cho_solve(c, kx))
    return float(np.sum(w * np.clip(var, 0, None)))


def test_greedy_update_matches_a_fresh_posterior(small_fit):
    kin = small_fit.report["kernel_inputs"]
    rng = np.random.default_rng(1)
    env = Envelope(alpha_rad=rng.uniform(0, math.radians(20), 40),
                   dynamic_pressure_pa=0.5 * RHO * rng.uniform(22, 40, 40) ** 2,
                   weight=np.full(40, 1 / 40), density_kg_m3=RHO, source="test")
    sug = suggest_runs(small_fit, env, 3, payload_mass_kg=200.0, n_speeds=4)
    assert len(sug.cases) == 3
    assert len({(r.angle_of_attack_rad, r.speed_m_s)
                for r in sug.cases.itertuples()}) == 3                      # no repeats
    now = integrated_variance(small_fit, env)
    for name in ("c_t", "c_n", "c_m"):
        assert sug.imse_before[name] == pytest.approx(now[name], rel=1e-9)
        assert sug.imse_after[name] < sug.imse_before[name]
        model = small_fit.models[name]
        cols = {"alpha_rad": sug.cases["angle_of_attack_rad"].to_numpy(),
                "dynamic_pressure_pa": sug.cases["dynamic_pressure_pa"].to_numpy()}
        X_new = np.column_stack([cols[c] for c in kin[name]])
        ecols = {"alpha_rad": env.alpha_rad, "dynamic_pressure_pa": env.dynamic_pressure_pa}
        env_X = np.column_stack([ecols[c] for c in kin[name]])
        scale2 = model.y_scale_**2 * (math.exp(2 * model.y_offset_) if model.positive
                                      else 1.0)
        brute = _brute_imse(model, kin[name], X_new, env_X, env.weight) * scale2
        # same posterior by two formulations, to 1e-5 of the prior integrated variance (the
        # nearly noise-free kernel matrices are ill-conditioned: ~1e-6 differences seen)
        assert sug.imse_after[name] == pytest.approx(brute, abs=1e-5 * now[name] + 1e-14)
    # the first pick is the best single run of the candidate grid (brute force)
    best = []
    for r in sug.candidates.itertuples():
        q = 0.5 * RHO * r.speed_m_s**2
        total = 0.0
        for name in ("c_t", "c_n", "c_m"):
            model = small_fit.models[name]
            vals = {"alpha_rad": r.angle_of_attack_rad, "dynamic_pressure_pa": q}
            X_new = np.array([[vals[c] for c in kin[name]]])
            ecols = {"alpha_rad": env.alpha_rad, "dynamic_pressure_pa": env.dynamic_pressure_pa}
            env_X = np.column_stack([ecols[c] for c in kin[name]])
            scale2 = model.y_scale_**2 * (math.exp(2 * model.y_offset_) if model.positive
                                          else 1.0)
            total += _brute_imse(model, kin[name], X_new, env_X, env.weight) * scale2
        best.append(total)
    k = int(np.argmin(best))
    first = sug.cases.iloc[0]
    assert first["angle_of_attack_rad"] == sug.candidates["angle_of_attack_rad"].iloc[k]
    assert first["speed_m_s"] == sug.candidates["speed_m_s"].iloc[k]


def test_cli_suggest_writes_a_case_file_decks_takes(tmp_path, capsys):
    # six embedded-model runs (coarse decks) as the present design
    from parafsi.config._toml import case_file_text
    from parafsi.pipeline.embedded import run_embedded_sweep

    base = load_sweep(EXAMPLES / "paper_dgb.toml", overrides=COARSE_OVERRIDES).cases()[1]
    design = tmp_path / "design.toml"
    design.write_text(case_file_text(base, {
        "flow.angle_of_attack_rad": [math.radians(a) for a in (0, 5, 10, 15, 20, 10)],
        "flow.speed_m_s": [20.0, 25.0, 30.0, 35.0, 28.0, 33.0]}, combine="zip"))
    root = run_embedded_sweep(load_sweep(design), tmp_path / "runs", jobs=2)
    out = tmp_path / "table"
    code = main(["-q", "fit", str(root), "-o", str(out), "--restarts", "0", "--suggest", "4",
                 "--suggest-case", str(EXAMPLES / "paper_dgb.toml")])
    assert code == 0
    text = capsys.readouterr().out
    assert "suggest: 4 next runs" in text and "suggested_cases.toml" in text
    sweep = load_sweep(out / "suggested_cases.toml")
    assert sweep.combine == "zip" and len(sweep) == 4
    cases = sweep.cases()
    assert all(c.case.kind == "finite_mass" for c in cases)
    assert len({c.case_id for c in cases}) == 4
    png = (out / "plots" / "suggestion.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    # `parafsi decks` takes the file as it is (coarse mesh to keep the test short)
    sets = [x for k, v in COARSE_OVERRIDES.items() for x in ("--set", f"{k}={v}")]
    code = main(["-q", "decks", str(out / "suggested_cases.toml"), "-o", str(tmp_path / "d"),
                 *sets])
    assert code == 0
    assert len([p for p in (tmp_path / "d").iterdir() if p.is_dir()]) >= 4


def test_cli_suggest_needs_a_case(tmp_path, capsys):
    root = tmp_path / "post"
    write_summary_dir(root, alphas_deg=[0, 6, 12], noise=0.003, seed=7)
    code = main(["-q", "fit", str(root), "-o", str(tmp_path / "t"), "--suggest", "2"])
    assert code == 2
    assert "--suggest needs --suggest-case" in capsys.readouterr().err


@pytest.mark.slow
def test_suggestion_beats_grid_and_random_on_the_embedded_model(tmp_path):
    """Seeds 0 and 1 of benchmarks/bench_suggest.py (8-run design + 8 runs per strategy, 8
    truth runs). Margin (loose, stated): in the mean over the seeds the suggestion's
    envelope sigma is below 0.8 x the grid's and the random design's, and its error against
    embedded runs at envelope states below theirs (the benchmark measured 2-10x lower
    sigma and 4-50x lower error over 4 seeds). Smaller designs (6 + 4) did not separate
    reliably: with few runs the refitted hyperparameters move the sigma as much as the
    design does."""
    base = load_sweep(EXAMPLES / "paper_dgb.toml",
                      overrides={**COARSE_OVERRIDES,
                                 "descent.release_platform": "aircraft"}).cases()[1]
    rows = [active_learning_study(base, tmp_path / f"s{seed}", seed=seed, jobs=2)
            for seed in (0, 1)]
    mean = {k: {m: np.mean([r[k][m] for r in rows]) for m in ("sigma", "rmse")}
            for k in ("initial", "suggest", "grid", "random")}
    for other in ("grid", "random"):
        assert mean["suggest"]["sigma"] < 0.8 * mean[other]["sigma"], mean
        assert mean["suggest"]["rmse"] < mean[other]["rmse"], mean
