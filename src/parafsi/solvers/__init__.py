"""Solver backends: deck directories in, run directories out (in place).

``embedded`` (the semi-empirical inflation model of :mod:`parafsi.solvers.embedded`, no
licence needed), ``structural`` (the deck's own structure with a control-volume air
model, :mod:`parafsi.solvers.structural`), ``lsdyna`` (the real solver, run locally) and
``slurm`` (the sweep's job array submitted with sbatch). They sit beside each other in the flow
``deck dirs -> (LS-DYNA | embedded model | structural solver) -> run dirs`` and never
import ``parafsi.postprocess`` or ``parafsi.dynamics``; only the structural backend imports
``parafsi.lsdyna_decks`` (its card schema, to read the decks back).

Examples
--------
>>> from parafsi.solvers import BACKENDS
>>> sorted(BACKENDS)
['embedded', 'lsdyna', 'slurm', 'structural']
"""

from __future__ import annotations

from . import embedded, lsdyna, slurm, structural  # noqa: F401  (each registers its backend)
from ._cases import CaseOutcome, SolveOptions, SolveReport, default_jobs, find_cases
from ._registry import BACKENDS, Backend, get_backend, register_backend, solve

__all__ = [
    "BACKENDS",
    "Backend",
    "CaseOutcome",
    "SolveOptions",
    "SolveReport",
    "default_jobs",
    "find_cases",
    "get_backend",
    "register_backend",
    "solve",
]
