"""Run one function over many case directories, in worker processes, with progress."""

from __future__ import annotations

import concurrent.futures as cf
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ._cases import CaseOutcome, SolveOptions, SolveReport, default_jobs, find_cases

__all__ = ["case_backend_run", "map_cases"]


def map_cases(worker: Callable[..., CaseOutcome], directories: Sequence[Path], *,
              jobs: int, progress: Callable[[int, int], None] | None = None,
              args: tuple[Any, ...] = (), scheduler: str | None = None
              ) -> list[CaseOutcome]:
    """``worker(directory, *args)`` for every directory; outcomes in the input order.

    ``jobs == 1`` (or a single case) runs in this process; otherwise a process pool of
    ``min(jobs, len(directories))`` workers does, so a crash of one worker process turns
    into an ``error`` outcome for the cases it had, and the others still run. ``worker``
    must be a module-level function (it is pickled) that never raises for a case failure.
    With ``scheduler`` (a Dask address) the cases run on that cluster's workers instead.
    """
    if scheduler is not None:
        from .._dask import map_items

        return map_items(worker, list(directories), scheduler=scheduler, progress=progress,
                         args=args)
    n = len(directories)
    done = 0
    if progress:
        progress(0, n)
    if jobs <= 1 or n <= 1:
        out = []
        for d in directories:
            out.append(worker(d, *args))
            done += 1
            if progress:
                progress(done, n)
        return out
    results: dict[int, CaseOutcome] = {}
    with cf.ProcessPoolExecutor(max_workers=min(jobs, n)) as pool:
        futures = {pool.submit(worker, d, *args): i for i, d in enumerate(directories)}
        for fut in cf.as_completed(futures):
            i = futures[fut]
            try:
                results[i] = fut.result()
            except Exception as err:  # the worker process died (e.g. out of memory)
                results[i] = CaseOutcome(
                    case_id=directories[i].name, directory=directories[i], status="error",
                    message=f"worker process failed: {type(err).__name__}: {err}")
            done += 1
            if progress:
                progress(done, n)
    return [results[i] for i in range(n)]



def case_backend_run(backend: str, worker: Callable[[Path], CaseOutcome]
                     ) -> Callable[[Path, SolveOptions, Callable[[int, int], None] | None],
                                   SolveReport]:
    """The ``run`` of a backend that solves every case of a directory with ``worker``.

    The run finds the cases (:func:`~._cases.find_cases`), maps ``worker`` over them
    (:func:`map_cases`: ``options.jobs`` processes, or the Dask scheduler) and reports
    them under ``backend``; the embedded and structural backends share it.

    Parameters
    ----------
    backend : str
        The backend's registry name, recorded in the report.
    worker : callable
        ``worker(case_dir) -> CaseOutcome``, module level (it is pickled), never raising for
        a case failure.

    Returns
    -------
    callable
        ``run(directory, options, progress) -> SolveReport``.
    """

    def run(directory: Path, options: SolveOptions,
            progress: Callable[[int, int], None] | None) -> SolveReport:
        t0 = time.perf_counter()
        cases = find_cases(directory)
        jobs = options.jobs or default_jobs()
        outcomes = map_cases(worker, cases, jobs=jobs, progress=progress,
                             scheduler=options.dask_scheduler)
        return SolveReport(backend=backend, directory=directory, outcomes=tuple(outcomes),
                           wall_time_s=time.perf_counter() - t0, jobs=min(jobs, len(cases)))

    return run
