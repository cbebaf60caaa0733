"""Deck directories: one per case, plus manifest.csv and the job scripts for a sweep.

Layout (DESIGN contract 2; docs/formats.md)::

    OUT/manifest.csv          case_id, directory, kind, <swept section.key> ...
    OUT/submit.sbatch         Slurm job array (task n = data row n)
    OUT/run_local.sh          sequential local runner
    OUT/logs/                 Slurm output
    OUT/<case_id>/main.k      + structure.k, air.k (includes)
    OUT/<case_id>/case.json   resolved case, unit system, deck checksum, id plan

Both kinds come from the same meshes: cases that agree on every mesh input
(:data:`MESH_SECTIONS`, the grouping ``parafsi mesh`` uses) share one structure mesh and one
air box, with the payload meshed when any case of the group is finite mass (an
infinite-mass deck leaves the payload out). Every deck passes :func:`~.check.check_deck`
before it is written; every file is written atomically.
"""

from __future__ import annotations

import csv
import io
import os
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._exceptions import WriteError
from .._io import atomic_write_text
from ..config import Sweep, write_case_json
from ..meshing.cases import MESH_SECTIONS, mesh_groups
from .builders import IDS, build_deck
from .check import CheckReport, check_deck
from .deck import write_rendered
from .jobs import JobScripts, write_job_scripts

__all__ = ["MANIFEST", "MESH_SECTIONS", "CaseDeck", "SweepDecks", "manifest_rows",
           "mesh_groups", "write_case_deck", "write_sweep"]

#: File name of the sweep manifest.
MANIFEST = "manifest.csv"
#: Sections whose values change the meshes (as in ``parafsi mesh``).
_CASE_ID_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]*$")


@dataclass(frozen=True, slots=True)
class CaseDeck:
    """One written deck directory.

    Attributes
    ----------
    case_id, kind : str
    directory : Path
    files : tuple of str
        Deck file names (``main.k`` first).
    checksum : str
        SHA-256 of the deck (also in case.json and main.k).
    long_format : bool
    size_bytes : int
    report : CheckReport
    air_mesh : dict
        The deck's ``air_mesh`` entry: ``kind`` (explicit or structured), cells, and
        ``bytes_by_choice`` (air-mesh size for both choices).
    cost : dict
        The cost preview (:func:`~.cost.estimate_cost`: time step, cycles, cells x cycles,
        memory), also in case.json under ``deck.cost``.
    """

    case_id: str
    kind: str
    directory: Path
    files: tuple[str, ...]
    checksum: str
    long_format: bool
    size_bytes: int
    report: CheckReport
    cost: dict[str, Any]
    air_mesh: dict = field(default_factory=dict)


@dataclass(frozen=True, slots=True)
class SweepDecks:
    """A written sweep directory: its decks, manifest and scripts.

    Attributes
    ----------
    directory : Path
        The sweep directory.
    cases : tuple of CaseDeck
        One written deck directory per case, in the sweep's case order.
    manifest : Path
        The written ``<directory>/manifest.csv``.
    scripts : JobScripts
        The written ``submit.sbatch`` and ``run_local.sh``.
    """

    directory: Path
    cases: tuple[CaseDeck, ...]
    manifest: Path
    scripts: JobScripts


def _check_case_id(case_id: str) -> str:
    if not _CASE_ID_RE.match(case_id):
        raise WriteError(f"Case id {case_id!r} cannot name a directory: use letters, digits "
                         "and . _ + - (set case.name or case.case_id).")
    return case_id


def write_case_deck(cfg, directory: str | os.PathLike, *, structure=None, air_box=None
                    ) -> CaseDeck:
    """Build, check and write the deck of one case into ``directory`` with its case.json.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case (SI); its kind picks the builder.
    directory : str or os.PathLike
        The case's deck directory (``main.k``, its includes and ``case.json`` go there).
    structure : StructureMesh, optional
        The structure mesh (with the payload for a finite-mass case); default: None
        (``parafsi.meshing.build_structure_mesh(cfg)``, as :func:`~.builders.build_deck`).
    air_box : AirBoxMesh, optional
        The ALE air box; default: None (``parafsi.meshing.build_air_box(cfg, structure)``).

    Returns
    -------
    CaseDeck
        The written directory, its files, checksum, size and check report.

    Raises
    ------
    WriteError
        When the deck fails the referential-integrity check (nothing is written) or a
        value does not fit.
    """
    deck = build_deck(cfg, structure, air_box)
    rendered = deck.render()
    report = check_deck(deck, rendered, release=cfg.solver.release)
    report.raise_if_failed(f"Deck of case {cfg.case_id!r}")
    d = Path(directory)
    write_rendered(d, rendered)
    files = tuple(rendered.files)
    extra: dict[str, Any] = {"deck": {
        "files": list(files),
        "long_format": rendered.long_format,
        "size_bytes": rendered.size_bytes(),
        "ids": dict(IDS),
        "id_counts": report.counts,
        **deck.info,
    }}
    write_case_json(d, cfg, deck_checksum_sha256=rendered.checksum, extra=extra)
    return CaseDeck(case_id=cfg.case_id, kind=cfg.case.kind, directory=d, files=files,
                    checksum=rendered.checksum, long_format=rendered.long_format,
                    size_bytes=rendered.size_bytes(), report=report,
                    cost=dict(deck.info["cost"]),
                    air_mesh=dict(deck.info.get("air_mesh", {})))


#: Cost-preview columns of manifest.csv (after the swept keys), from ``deck.cost``.
COST_COLUMNS = ("timestep_s", "cycles", "cells_x_cycles", "memory_gb")


def manifest_rows(sweep: Sweep, costs: dict[str, dict[str, Any]] | None = None
                  ) -> tuple[list[str], list[list[Any]]]:
    """Header and rows of manifest.csv: case_id, directory, kind, the swept keys, then the
    cost preview (:data:`COST_COLUMNS`) when ``costs`` is given.

    Parameters
    ----------
    sweep : parafsi.config.Sweep
        The expansion of a case file (``load_sweep``); its axes other than ``case.kind``
        become the extra columns.
    costs : dict, optional
        Case id -> cost preview (:attr:`CaseDeck.cost`); default: None (no cost columns).

    Returns
    -------
    header : list of str
        ``case_id``, ``directory``, ``kind`` and each swept ``section.key``.
    rows : list of list
        One row per case, in case order: its id, its directory (relative to the sweep
        directory, the case id), its kind and its value of each swept key.
    """
    keys = [k for k, _ in sweep.axes if k != "case.kind"]
    extra = list(COST_COLUMNS) if costs is not None else []
    rows = []
    for cfg in sweep.cases():
        cost = [costs[cfg.case_id][c] for c in extra] if costs is not None else []
        rows.append([cfg.case_id, cfg.case_id, cfg.case.kind, *(cfg.value(k) for k in keys),
                     *cost])
    return ["case_id", "directory", "kind", *keys, *extra], rows


def _manifest_text(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([repr(v) if isinstance(v, float) else v for v in r])
    return buf.getvalue()


def write_sweep(sweep: Sweep, directory: str | os.PathLike, *,
                command: str | None = None,
                progress: Callable[[int, int], None] | None = None) -> SweepDecks:
    """Write one deck directory per case of ``sweep``, manifest.csv and the job scripts.

    Parameters
    ----------
    sweep : parafsi.config.Sweep
        The expansion of a case file (``load_sweep``).
    directory : path
        The sweep directory (created).
    command : str, optional
        Default solver command of the job scripts instead of LS-DYNA (see
        :mod:`parafsi.lsdyna_decks.jobs`).
    progress : callable, optional
        ``progress(done, total)`` after each case.
    """
    from ..meshing import build_air_box, build_structure_mesh

    out = Path(directory)
    cases = sweep.cases()
    for cfg in cases:
        _check_case_id(cfg.case_id)
    decks: dict[str, CaseDeck] = {}
    done = 0
    for group in mesh_groups(cases):
        structure = build_structure_mesh(group[0], payload=any(
            c.case.kind == "finite_mass" for c in group))
        air_box = build_air_box(group[0], structure)
        for cfg in group:
            decks[cfg.case_id] = write_case_deck(cfg, out / cfg.case_id, structure=structure,
                                                 air_box=air_box)
            done += 1
            if progress is not None:
                progress(done, len(cases))
    header, rows = manifest_rows(sweep, {k: v.cost for k, v in decks.items()})
    manifest = atomic_write_text(out / MANIFEST, _manifest_text(header, rows))
    scripts = write_job_scripts(sweep.base, out, n_cases=len(cases), command=command)
    return SweepDecks(directory=out, cases=tuple(decks[c.case_id] for c in cases),
                      manifest=manifest, scripts=scripts)


