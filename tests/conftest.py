"""Shared fixtures: real LS-DYNA files (tests/data first), --runslow, a global-state guard."""

from __future__ import annotations

import logging
import warnings
from pathlib import Path

import numpy as np
import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
#: Real LS-DYNA result files of BSD-3-Clause / MIT sources, copied with their licences
#: (tests/data/lsdyna/README.md); every clone has them.
LOCAL_FIXTURES = Path(__file__).resolve().parent / "data" / "lsdyna"
#: The larger shared folder beside the repository: the files not copied (too large, or from
#: a source without a licence), read in place when present.
SHARED_FIXTURES = REPO_ROOT.parent / "shared" / "fixtures"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--runslow", action="store_true", default=False,
                     help="also run tests marked slow")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--runslow"):
        return
    skip_slow = pytest.mark.skip(reason="slow test: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip_slow)


class RealFiles:
    """``real_files / "<owner>__<repo>/<path>"``: the file from tests/data/lsdyna, else from
    the shared folder; a file in neither skips the test with the reason."""

    def __init__(self, *roots: Path) -> None:
        self.roots = roots

    def __truediv__(self, relative: str) -> Path:
        for root in self.roots:
            if (root / relative).exists():
                return root / relative
        pytest.skip(f"real LS-DYNA file {relative!r} is not in tests/data/lsdyna (only "
                    "BSD-3-Clause / MIT sources are copied there) and the shared fixtures "
                    "folder ../shared/fixtures is absent or lacks it")


@pytest.fixture(scope="session")
def shared_fixtures() -> RealFiles:
    """Real LS-DYNA result files: tests/data/lsdyna first, then ../shared/fixtures."""
    return RealFiles(LOCAL_FIXTURES, SHARED_FIXTURES)


def pytest_sessionstart(session: pytest.Session) -> None:
    """Import every parafsi module once before any test.

    Third-party libraries (scipy, dask, matplotlib, ...) install warning filters when first
    imported; importing them here keeps those one-off import effects out of the per-test
    global-state guard below, which then sees only what parafsi code does while running.
    """
    import importlib
    import pkgutil

    import parafsi

    # walk_packages imports packages to find their children; an import error there is
    # likewise left to tests/test_api.py
    for info in pkgutil.walk_packages(parafsi.__path__, "parafsi.", onerror=lambda name: None):
        if info.name.endswith("__main__"):
            continue
        try:
            importlib.import_module(info.name)
        except Exception:  # a broken module is reported by tests/test_api.py
            continue


@pytest.fixture(autouse=True)
def _global_state_untouched():
    """The library must not touch warning filters, logging handlers or numpy's global RNG."""
    filters = list(warnings.filters)
    root_handlers = list(logging.getLogger().handlers)
    pkg_handlers = list(logging.getLogger("parafsi").handlers)
    rng_state = np.random.get_state()[1].copy()
    yield
    assert list(warnings.filters) == filters, "warning filters changed"
    assert logging.getLogger().handlers == root_handlers, "root logging handlers changed"
    assert logging.getLogger("parafsi").handlers == pkg_handlers, "parafsi handlers changed"
    assert np.array_equal(np.random.get_state()[1], rng_state), "global numpy RNG used"
