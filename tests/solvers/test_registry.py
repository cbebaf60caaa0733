"""Backend registry and case discovery."""

from __future__ import annotations

import pytest

from parafsi import ParameterError, ReadError
from parafsi.solvers import BACKENDS, Backend, SolveOptions, find_cases, get_backend, solve
from parafsi.solvers._registry import register_backend
from tests.solvers._helpers import deck_dir, sweep_dir


def test_registered_backends():
    assert sorted(BACKENDS) == ["embedded", "lsdyna", "slurm", "structural"]
    assert BACKENDS["structural"].source == "structural"
    assert BACKENDS["embedded"].source == "embedded"
    assert BACKENDS["lsdyna"].source == BACKENDS["slurm"].source == "lsdyna"
    assert get_backend("embedded") is BACKENDS["embedded"]


def test_unknown_backend_lists_the_choices(tmp_path):
    with pytest.raises(ParameterError, match=r"Unknown solver backend 'fluent'\. Choose one "
                                             r"of: embedded, lsdyna, slurm, structural\."):
        solve(tmp_path, backend="fluent")


def test_a_name_cannot_be_registered_twice():
    other = Backend(name="embedded", description="x", run=lambda *a: None, source="x")
    with pytest.raises(ValueError, match="exists"):
        register_backend(other)
    assert BACKENDS["embedded"] is not other


def test_find_cases_in_deck_and_sweep_directories(tmp_path):
    single = deck_dir(tmp_path / "one")
    assert find_cases(single) == [single]
    cases = sweep_dir(tmp_path / "sweep", 3)
    (tmp_path / "sweep" / "logs").mkdir()            # other folders are not cases
    assert find_cases(tmp_path / "sweep") == sorted(cases)      # no manifest: every case
    # with a manifest: the cases it lists, in its order (the others are stale)
    listed = sorted(cases)[::-1][:2]
    (tmp_path / "sweep" / "manifest.csv").write_text(
        "case_id,directory\n" + "".join(f"{c.name},{c.name}\n" for c in listed))
    assert find_cases(tmp_path / "sweep") == listed


def test_find_cases_errors_say_what_is_missing(tmp_path):
    with pytest.raises(ReadError, match="does not exist"):
        find_cases(tmp_path / "nope")
    with pytest.raises(ReadError, match=r"No case in .*case\.json.*parafsi decks"):
        find_cases(tmp_path)


def test_jobs_must_be_a_positive_integer():
    with pytest.raises(ParameterError, match=r"'jobs' must be an integer >= 1"):
        SolveOptions(jobs=0)
