"""Registry of solver backends: name -> how to solve a deck or sweep directory.

A backend module ends with ``register_backend(Backend(...))``; :func:`solve`, error messages
and the CLI's ``--backend`` choices read :data:`BACKENDS`.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .._exceptions import ParameterError
from ._cases import SolveOptions, SolveReport

__all__ = ["BACKENDS", "Backend", "get_backend", "register_backend", "solve"]

#: A backend's entry point: ``run(directory, options, progress) -> SolveReport``.
BackendRun = Callable[[Path, SolveOptions, Callable[[int, int], None] | None], SolveReport]


@dataclass(frozen=True, kw_only=True, slots=True)
class Backend:
    """One way of turning deck directories into run directories.

    Parameters
    ----------
    name : str
        Registry key (``--backend`` value).
    description : str
        One line for help texts.
    run : callable
        ``run(directory, options, progress) -> SolveReport``.
    source : str
        What the results' ``source`` will be (``embedded`` or ``lsdyna``).
    """

    name: str
    description: str
    run: BackendRun
    source: str


#: Registered backends by name (filled by the backend modules on import).
BACKENDS: dict[str, Backend] = {}


def register_backend(backend: Backend) -> Backend:
    """Add ``backend`` to :data:`BACKENDS` (a second registration of a name is an error).

    Parameters
    ----------
    backend : Backend
        The backend to register under ``backend.name``; registering the same object again
        is a no-op.

    Returns
    -------
    Backend
        ``backend`` itself.

    Raises
    ------
    ValueError
        Another backend is already registered under that name.
    """
    if backend.name in BACKENDS and BACKENDS[backend.name] is not backend:
        raise ValueError(f"register_backend: a backend named {backend.name!r} exists")
    BACKENDS[backend.name] = backend
    return backend


def get_backend(name: str) -> Backend:
    """The backend registered as ``name``.

    Parameters
    ----------
    name : str
        Registry key: ``embedded``, ``lsdyna``, ``slurm`` or any other registered name.

    Raises
    ------
    ParameterError
        Unknown name (the message lists the registered ones).
    """
    try:
        return BACKENDS[name]
    except KeyError:
        raise ParameterError(f"Unknown solver backend {name!r}. Choose one of: "
                             f"{', '.join(sorted(BACKENDS))}.") from None


def solve(directory: str | os.PathLike, *, backend: str = "embedded",
          options: SolveOptions | None = None,
          progress: Callable[[int, int], None] | None = None) -> SolveReport:
    """Solve every case of a deck or sweep directory in place.

    Parameters
    ----------
    directory : path
        A deck directory (holding ``case.json``) or a sweep directory (the cases its
        ``manifest.csv`` lists; without one every ``*/case.json``).
    backend : str, default: "embedded"
        A name in :data:`BACKENDS`: ``embedded``, ``lsdyna`` or ``slurm``.
    options : SolveOptions, optional
        Jobs, solver path, ... (default: ``SolveOptions()``).
    progress : callable, optional
        ``progress(done, total)`` after each case.

    Returns
    -------
    SolveReport

    Examples
    --------
    >>> import tempfile
    >>> from parafsi.config import CaseConfig, write_case_json
    >>> d = tempfile.mkdtemp()
    >>> _ = write_case_json(d, CaseConfig())
    >>> report = solve(d, backend="embedded")
    >>> report.count("normal")
    1
    """
    import dataclasses

    from ._cases import stale_cases

    report = get_backend(backend).run(Path(directory), options or SolveOptions(), progress)
    return dataclasses.replace(report, stale=tuple(stale_cases(directory)))
