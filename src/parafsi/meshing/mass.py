"""Mass, centre of mass and inertia of the parachute as it is meshed (pure numpy).

One parachute, one mass: the deck's cloth (shell area x fabric density x thickness), tapes
(length x mass per length) and lines (length x density x section) are the numbers the
descent model uses unless the case overrides them (``[descent] canopy_mass_kg``,
``line_mass_kg``), and so are their centre of mass and inertia (constructed shape; keys
``canopy_cg_to_hinge_m``, ``canopy_inertia_transverse_kg_m2``,
``canopy_inertia_axial_kg_m2``); :func:`descent_masses` resolves that and warns when an
override differs from the built parachute by more than :data:`MASS_MISMATCH_WARNING` (10 %).

Every integral is exact for the mesh: a shell is split into triangles, whose first and
second moments are ``A (v0 + v1 + v2) / 3`` and ``A / 12 (sum_k v_k v_k^T + S S^T)`` with
``S = v0 + v1 + v2``; a 2-node element's are ``L (a + b) / 2`` and ``L (a a^T + (a d^T +
d a^T) / 2 + d d^T / 3)`` with ``d = b - a``. The payload is not part of the parachute (the
descent model and the deck give it its own mass), nor is a riser.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from .model import StructureMesh

__all__ = ["CANOPY_PARTS", "MASS_MISMATCH_WARNING", "MassProperties", "descent_masses",
           "mass_properties", "part_masses_per_unit"]

#: Parts that make the "canopy" of the descent model (cloth and its tapes); the lines are
#: counted on their own.
CANOPY_PARTS = ("disk", "band", "tapes", "ring_tapes")
#: Relative difference between a case's mass (centre of mass, inertia) override and the
#: built parachute above which a warning names both numbers [-].
MASS_MISMATCH_WARNING = 0.10


@dataclass(frozen=True, kw_only=True, slots=True)
class MassProperties:
    """Mass properties of a set of parts, one shape (deck frame, SI).

    Parameters
    ----------
    part_mass_kg : mapping of str to float
        Mass of each part [kg].
    mass_kg : float
        Total mass [kg].
    centre_of_mass_m : numpy.ndarray
        Centre of mass, shape ``(3,)`` [m].
    inertia_kg_m2 : numpy.ndarray
        Inertia tensor about the centre of mass, shape ``(3, 3)`` [kg m2].
    """

    part_mass_kg: Mapping[str, float]
    mass_kg: float
    centre_of_mass_m: NDArray[np.float64]
    inertia_kg_m2: NDArray[np.float64]

    def as_dict(self) -> dict:
        """JSON-ready dictionary (for the mesh report)."""
        return {"part_mass_kg": dict(self.part_mass_kg), "mass_kg": self.mass_kg,
                "centre_of_mass_m": self.centre_of_mass_m.tolist(),
                "inertia_kg_m2": self.inertia_kg_m2.tolist()}


def part_masses_per_unit(cfg) -> dict[str, tuple[str, float]]:
    """Per part, ``("area", kg/m2)`` or ``("length", kg/m)``: how the case's materials give
    the mesh its mass.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case; ``[fabric]`` density and thickness, ``[tapes]`` masses per length and
        ``[lines]`` density and section are used.
    """
    f, t, ln = cfg.fabric, cfg.tapes, cfg.lines
    areal = f.density_kg_m3 * f.thickness_m
    return {"disk": ("area", areal), "band": ("area", areal),
            "tapes": ("length", t.radial_mass_per_length_kg_m),
            "ring_tapes": ("length", t.ring_mass_per_length_kg_m),
            "lines": ("length", ln.density_kg_m3 * ln.cross_section_area_m2)}


def _moments(pts: NDArray, cells: NDArray, kind: str
             ) -> tuple[NDArray, NDArray, NDArray]:
    """(measure (n,), first moment (n, 3), second moment (n, 3, 3)) per cell."""
    if kind == "area":
        tris = [cells[:, [0, 1, 2]], cells[:, [0, 2, 3]]]
        meas, first, second = [], [], []
        for tri in tris:
            v = pts[tri]                                    # (n, 3, 3)
            a = 0.5 * np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
            s = v.sum(axis=1)
            meas.append(a)
            first.append(a[:, None] * s / 3.0)
            second.append(a[:, None, None] / 12.0 * (np.einsum("nki,nkj->nij", v, v)
                                                     + np.einsum("ni,nj->nij", s, s)))
        return meas[0] + meas[1], first[0] + first[1], second[0] + second[1]
    a, b = pts[cells[:, 0]], pts[cells[:, 1]]
    d = b - a
    length = np.linalg.norm(d, axis=1)
    first = length[:, None] * 0.5 * (a + b)
    aa = np.einsum("ni,nj->nij", a, a)
    ad = np.einsum("ni,nj->nij", a, d)
    dd = np.einsum("ni,nj->nij", d, d)
    second = length[:, None, None] * (aa + 0.5 * (ad + ad.transpose(0, 2, 1)) + dd / 3.0)
    return length, first, second


def mass_properties(structure: StructureMesh, cfg, *, parts: tuple[str, ...] | None = None,
                    state: str = "reference") -> MassProperties:
    """Mass, centre of mass and inertia (about it) of ``parts`` of ``structure``.

    Parameters
    ----------
    structure : StructureMesh
        The structure mesh.
    cfg : parafsi.config.CaseConfig
        The case whose materials give the masses (:func:`part_masses_per_unit`).
    parts : tuple of str, optional
        Parts to include; default: every part of :func:`part_masses_per_unit` the mesh has
        (cloth, tapes, lines; no payload).
    state : {"reference", "folded"}, default: "reference"
        Which coordinates; the mass is the same in both (the fold is an isometry).
    """
    per_unit = part_masses_per_unit(cfg)
    names = tuple(n for n in (parts or tuple(per_unit)) if structure.has_part(n))
    pts = structure.coordinates(state)
    masses: dict[str, float] = {}
    m_tot = 0.0
    first = np.zeros(3)
    second = np.zeros((3, 3))
    for name in names:
        kind, rho = per_unit[name]
        meas, f1, f2 = _moments(pts, structure.part(name).cells, kind)
        masses[name] = float(rho * meas.sum())
        m_tot += masses[name]
        first += rho * f1.sum(axis=0)
        second += rho * f2.sum(axis=0)
    com = first / m_tot if m_tot > 0 else np.zeros(3)
    # about the origin: I = tr(S) 1 - S with S = int x x^T dm; shift to the CoM
    s_c = second - m_tot * np.outer(com, com)
    inertia = np.trace(s_c) * np.eye(3) - s_c
    com.setflags(write=False)
    inertia.setflags(write=False)
    return MassProperties(part_mass_kg=MappingProxyType(masses), mass_kg=m_tot,
                          centre_of_mass_m=com, inertia_kg_m2=inertia)


def _combine(groups: list[tuple[float, NDArray, NDArray]]
             ) -> tuple[float, NDArray, NDArray]:
    """(mass, centre of mass, inertia about it) of rigidly joined (m, c, I about c) groups."""
    m = sum(g[0] for g in groups)
    com = sum(g[0] * g[1] for g in groups) / m
    inertia = np.zeros((3, 3))
    for mi, ci, ii in groups:
        d = ci - com
        inertia += ii + mi * (d @ d * np.eye(3) - np.outer(d, d))
    return m, com, inertia


def _resolve(out: dict, cfg, key: str, built: float, what: str, unit: str,
             source: str) -> None:
    """``out[key]`` from ``[descent] key`` or ``built`` (``out[source + "_source"]`` says
    which); an override more than 10 % off warns with both numbers."""
    override = getattr(cfg.descent, key)
    out[f"mesh_{key}"] = built
    if override is None:
        out[key], out[f"{source}_source"] = built, "mesh"
        return
    out[key], out[f"{source}_source"] = float(override), "case"
    if abs(override - built) > MASS_MISMATCH_WARNING * abs(built):
        warnings.warn(
            f"{cfg.case_id}: [descent] {key} = {override:.4g} {unit} differs from the "
            f"built parachute's {what} {built:.4g} {unit} by "
            f"{100 * abs(override / built - 1):.0f} % (more than "
            f"{100 * MASS_MISMATCH_WARNING:.0f} %); the descent model uses the case's "
            "value", stacklevel=3)


def descent_masses(cfg, structure: StructureMesh | None = None) -> dict[str, float | str]:
    """Physical mass properties of the descent model's canopy body (cloth, tapes and
    suspension lines as one rigid body): from the mesh's constructed shape, unless the
    ``[descent]`` keys ``canopy_mass_kg``, ``line_mass_kg``, ``canopy_cg_to_hinge_m``,
    ``canopy_inertia_transverse_kg_m2``, ``canopy_inertia_axial_kg_m2`` override them; an
    override more than 10 % from the built value logs a warning naming both numbers.

    A mass override scales its parts' mass distribution (cloth and tapes, or lines), so the
    centre of mass and inertia then default to the built shape carrying the case's masses
    (identical to the mesh's when no mass is overridden). The centre of mass is measured
    from the confluence node along the canopy axis (deck +Z, toward the apex); the
    transverse inertia is the mean of I_xx and I_yy about the centre of mass (equal for
    three or more evenly spaced gores and lines).

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case.
    structure : StructureMesh, optional
        The built structure; default: ``build_structure_mesh(cfg, payload=False)``.

    Returns
    -------
    dict
        ``canopy_mass_kg``, ``line_mass_kg``, ``mass_kg`` (their sum),
        ``canopy_cg_to_hinge_m`` [m], ``canopy_inertia_transverse_kg_m2``,
        ``canopy_inertia_axial_kg_m2`` (about the centre of mass) [kg m2]; each also as
        ``mesh_<key>`` (the built value it is compared with) and ``canopy_source``,
        ``line_source``, ``canopy_cg_to_hinge_source``,
        ``canopy_inertia_transverse_source``, ``canopy_inertia_axial_source``
        (``"mesh"`` or ``"case"``).
    """
    if structure is None:
        from .structure import build_structure_mesh

        structure = build_structure_mesh(cfg, payload=False)
    cloth = mass_properties(structure, cfg, parts=CANOPY_PARTS)
    lines = mass_properties(structure, cfg, parts=("lines",))
    out: dict[str, float | str] = {}
    _resolve(out, cfg, "canopy_mass_kg", cloth.mass_kg, "canopy (cloth and tapes) mass",
             "kg", "canopy")
    _resolve(out, cfg, "line_mass_kg", lines.mass_kg, "suspension-line mass", "kg", "line")
    groups = [(float(out[f"{key}_mass_kg"]), mp.centre_of_mass_m,
               np.asarray(mp.inertia_kg_m2) * (float(out[f"{key}_mass_kg"]) / mp.mass_kg))
              for key, mp in (("canopy", cloth), ("line", lines)) if mp.mass_kg > 0]
    _, com, inertia = _combine(groups)
    hinge = structure.coordinates("reference")[structure.node_set("confluence")[0]]
    _resolve(out, cfg, "canopy_cg_to_hinge_m", float(com[2] - hinge[2]),
             "canopy + lines centre-of-mass distance from the confluence point", "m",
             "canopy_cg_to_hinge")
    _resolve(out, cfg, "canopy_inertia_transverse_kg_m2",
             float(0.5 * (inertia[0, 0] + inertia[1, 1])),
             "canopy + lines transverse inertia about its centre of mass", "kg m2",
             "canopy_inertia_transverse")
    _resolve(out, cfg, "canopy_inertia_axial_kg_m2", float(inertia[2, 2]),
             "canopy + lines axial inertia about its centre of mass", "kg m2",
             "canopy_inertia_axial")
    out["mass_kg"] = float(out["canopy_mass_kg"]) + float(out["line_mass_kg"])
    return out
