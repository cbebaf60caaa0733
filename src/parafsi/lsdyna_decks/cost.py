"""Cost preview of a deck before it is submitted: time step, cycles, cells x cycles, memory.

The explicit time step is the smallest stable step of every element, times TSSFAC (LS-DYNA
Theory Manual, "Time step control"; reference section 3.4):

* membrane shells: ``L_s / c`` with ``c = sqrt(E / (rho (1 - nu^2)))`` (plane-stress plate
  wave speed) and ``L_s = (1 + beta) A / max edge`` (ISDO = 0; ``beta`` = 0 for a
  quadrilateral, 1 for a triangle or degenerate quad);
* cables and seatbelts: ``L / sqrt(E / rho)`` (a lumped two-node spring of the element's
  own mass);
* ALE air cells: ``L_e / (c + |u|)`` with ``L_e = V / largest face area`` (the smallest edge
  of a box cell), ``c = sqrt(gamma p / rho)`` and ``|u|`` the free-stream speed.

With DT2MS (mass scaling) the structural step is at least ``TSSFAC |DT2MS|``; the air is
never mass-scaled (CONTROL_ALE IMASCL = 0). The memory figure is an order-of-magnitude
estimate from entity counts (:data:`WORDS_PER`); d3hsp reports the real figure after an
initialisation-only run (``run.initialization_only``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np

from ..constants import GAMMA_AIR
from ..meshing.model import AirBoxMesh, StructureMesh

__all__ = ["WORDS_PER", "estimate_cost", "memory_words"]

#: Words LS-DYNA stores per entity, an order-of-magnitude assumption for the preview
#: (double-precision words of 8 bytes): a node (coordinates, velocities, accelerations,
#: forces, masses, ids) ~30, a multi-material ALE solid (stress, history, EOS state, volume
#: fraction and advection work arrays for one material group) ~150, a shell ~60, a beam ~30.
WORDS_PER: Mapping[str, int] = MappingProxyType({"node": 30, "ale_solid": 150, "shell": 60,
                                                 "beam": 30})
#: Bytes per word of a double-precision LS-DYNA executable.
BYTES_PER_WORD = 8


def _shell_steps(structure: StructureMesh, names: list[str], wave_speed: float) -> float:
    pts = structure.points_m
    best = math.inf
    for name in names:
        c = structure.part(name).cells
        p = pts[c]                                                     # (n, 4, 3)
        edges = np.linalg.norm(np.roll(p, -1, axis=1) - p, axis=2)      # (n, 4)
        tri = (c[:, 2] == c[:, 3]) | (c[:, 3] == c[:, 0]) | (c[:, 0] == c[:, 1]) | (
            c[:, 1] == c[:, 2])
        area = 0.5 * (np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
                      + np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]),
                                       axis=1))
        ls = (1.0 + tri) * area / edges.max(axis=1)
        ok = ls > 0
        if ok.any():
            best = min(best, float(ls[ok].min()) / wave_speed)
    return best


def _line_steps(structure: StructureMesh, names: list[str], wave_speed: float) -> float:
    pts = structure.points_m
    best = math.inf
    for name in names:
        c = structure.part(name).cells
        length = np.linalg.norm(pts[c[:, 1]] - pts[c[:, 0]], axis=1)
        length = length[length > 0]
        if length.size:
            best = min(best, float(length.min()) / wave_speed)
    return best


def memory_words(counts: Mapping[str, int]) -> int:
    """Estimated LS-DYNA memory [words] of ``counts`` (``node``, ``ale_solid``, ``shell``,
    ``beam``) with :data:`WORDS_PER`.

    Parameters
    ----------
    counts : mapping of str to int
        Entity counts.

    Returns
    -------
    int
    """
    return int(sum(WORDS_PER[k] * int(n) for k, n in counts.items()))


def estimate_cost(cfg, structure: StructureMesh | None, air_box: AirBoxMesh) -> dict[str, Any]:
    """Expected time step, cycles to ENDTIM, cells x cycles and memory of a deck (SI).

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case: fabric and line materials, TSSFAC, DT2MS, flow state, end time.
    structure : StructureMesh or None
        The structure mesh (None: an empty-tunnel deck, air only).
    air_box : AirBoxMesh
        The ALE air box.

    Returns
    -------
    dict
        ``timestep_s`` (the expected step), ``timestep_fabric_s``, ``timestep_lines_s``,
        ``timestep_air_s`` (each element group's stable step times TSSFAC; None when absent),
        ``controlled_by``, ``end_time_s``, ``cycles``, ``air_cells``, ``cells_x_cycles``,
        ``memory_words`` and ``memory_gb`` (estimate, 8-byte words).
    """
    sv, fl = cfg.solver, cfg.flow
    tssfac = sv.timestep_scale_factor
    end = cfg.run.empty_tunnel_end_time_s if cfg.case.kind == "empty_tunnel" \
        else cfg.run.end_time_s
    steps: dict[str, float | None] = {"fabric": None, "lines": None}
    counts = {"node": air_box.n_nodes, "ale_solid": air_box.n_cells, "shell": 0, "beam": 0}
    if structure is not None:
        f = cfg.fabric
        c_fab = math.sqrt(f.youngs_modulus_pa / (f.density_kg_m3 * (1.0 - f.poisson_ratio**2)))
        canopy = [n for n in ("disk", "band") if structure.has_part(n)]
        steps["fabric"] = tssfac * _shell_steps(structure, canopy, c_fab)
        ln = cfg.lines
        c_line = math.sqrt(ln.youngs_modulus_pa / ln.density_kg_m3)
        lines = [n for n in ("lines", "tapes") if structure.has_part(n)]
        steps["lines"] = tssfac * _line_steps(structure, lines, c_line)
        counts["node"] += structure.n_nodes
        for name in structure.part_names:
            part = structure.part(name)
            counts["shell" if part.cell_type == "quad" else "beam"] += part.n_cells
        if sv.mass_scaling_timestep_s > 0:
            floor = tssfac * sv.mass_scaling_timestep_s
            steps = {k: (None if v is None else max(v, floor)) for k, v in steps.items()}
    c_air = math.sqrt(GAMMA_AIR * fl.pressure_pa / fl.density_kg_m3)
    h_air = min(float(np.diff(a).min()) for a in air_box.axes_m)
    steps["air"] = tssfac * h_air / (c_air + fl.speed_m_s)
    finite = {k: v for k, v in steps.items() if v is not None and math.isfinite(v)}
    controlled = min(finite, key=finite.get)
    dt = finite[controlled]
    cycles = math.ceil(end / dt)
    words = memory_words(counts)
    return {
        "timestep_s": dt,
        "timestep_fabric_s": steps["fabric"],
        "timestep_lines_s": steps["lines"],
        "timestep_air_s": steps["air"],
        "timestep_scale_factor": tssfac,
        "controlled_by": controlled,
        "end_time_s": end,
        "cycles": cycles,
        "air_cells": air_box.n_cells,
        "cells_x_cycles": air_box.n_cells * cycles,
        "memory_words": words,
        "memory_gb": words * BYTES_PER_WORD / 1e9,
    }
