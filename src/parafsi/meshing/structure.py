"""Assemble the structure mesh: canopy (reference + folded), tapes, lines, payload.

Placement in the deck frame (Z up, confluence point at the origin):

* reference shape: skirt plane at ``z_s = sqrt(L^2 - R^2)`` (taut lines of length ``L``
  from the skirt radius ``R`` to the origin), band from ``z_s`` to ``z_s + h_b``, flat disk
  at ``z_s + h_b + h_g``;
* folded shape: the bundle's outer radius (gore centrelines) is ``r_f``; the gore seams
  gather inside at radius ``r_in`` (see :mod:`parafsi.meshing.folding`), so the skirt
  attachment points are at ``r_in`` and the skirt plane at ``sqrt(L^2 - r_in^2)``: every line
  keeps its length. The disk-edge seams sit right above the band-top seams at the gap
  height, so every tape keeps its length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .._exceptions import ParameterError
from .folding import (
    FoldGeometry,
    band_strip_width,
    fold_band,
    fold_disk,
    fold_geometry,
    geometric_minimum_radius,
)
from .geometry import DgbGeometry
from .gores import CanopyLayout, build_reference_canopy
from .model import FoldInfo, MeshPart, StructureMesh
from .payload import build_payload_surface
from .quality import clearance_search_distance, min_clearance

__all__ = [
    "StructureSettings",
    "build_structure",
    "build_structure_mesh",
    "find_minimum_folded_radius",
    "find_minimum_radius",
    "path_segments",
    "radial_tape_paths",
    "ring_segments",
    "settings_from_config",
]


@dataclass(frozen=True, kw_only=True, slots=True)
class StructureSettings:
    """Numerical settings of the structure mesh (lengths [m], angles [rad]).

    Parameters
    ----------
    canopy_element_size_m : float
        Target canopy shell edge length [m].
    max_arc_angle_rad : float
        Largest azimuthal angle of one canopy element [rad].
    folded_radius_m : float
        Outer radius of the folded bundle [m].
    contact_thickness_m : float
        Clearance the folded creases keep [m].
    tape_elements : int
        Line elements per radial tape.
    elements_per_line : int
        Line elements per suspension line.
    payload : tuple of float or None, default: None
        ``(radius_m, height_m, riser_length_m, element_size_m)`` of the payload cylinder,
        or None for no payload.
    """

    canopy_element_size_m: float
    max_arc_angle_rad: float
    folded_radius_m: float
    contact_thickness_m: float
    tape_elements: int
    elements_per_line: int
    payload: tuple[float, float, float, float] | None = None


def _line_nodes(start: NDArray, end: NDArray, n_el: int) -> NDArray:
    """Interior nodes (n_lines, n_el - 1, 3) of straight lines from ``start`` to ``end``."""
    f = np.arange(1, n_el, dtype=np.float64) / n_el
    return start[:, None, :] + f[None, :, None] * (end - start)[:, None, :]


def _fold(geometry: DgbGeometry, layout: CanopyLayout, s: StructureSettings, r_f: float
          ) -> tuple[NDArray, NDArray, FoldGeometry, float, float]:
    """Folded disk and band nodes (deck frame) for bundle radius ``r_f``; returns
    ``(disk, band, fold geometry, apex z, skirt z)``."""
    r_d = geometry.disk_diameter_m / 2
    hb, hg, length = geometry.band_height_m, geometry.gap_height_m, geometry.line_length_m
    fold = fold_geometry(geometry, folded_radius_m=r_f,
                         contact_thickness_m=s.contact_thickness_m,
                         first_ring_radius_m=float(layout.ring_radius_m[1]),
                         band_divisions=layout.band_divisions)
    z_skirt_ref = geometry.skirt_height_m
    # disk-edge seams right above the band-top seams (same radius and azimuth): vertical
    # tapes of the gap height; lines from the seams at the skirt to the confluence point
    z_skirt_f = math.sqrt(length**2 - fold.seam_radius_m**2)
    apex_z = z_skirt_f + hb + hg + r_d * math.cos(fold.seam_cone_angle_rad)
    disk = fold_disk(layout.disk_points_m, layout.disk_panel, fold,
                     centre_m=np.zeros(3), apex_m=np.array([0.0, 0.0, apex_z]))
    band_ref = layout.band_points_m + np.array([0.0, 0.0, z_skirt_ref + hb])
    band = fold_band(band_ref, layout.band_panel, layout.band_position, fold,
                     divisions=layout.band_divisions, dz_m=z_skirt_f - z_skirt_ref)
    return disk, band, fold, apex_z, z_skirt_f


def radial_tape_paths(layout: CanopyLayout, gap_paths: NDArray[np.int64], *,
                      band_offset: int) -> NDArray[np.int64]:
    """Node indices (n_gores, k) of each gore seam's radial tape, from the skirt to the vent.

    A seam's path runs over the band's seam nodes (skirt row to band-top row), across the
    gap (``gap_paths`` reversed: band-top seam to disk-edge seam) and over the disk's seam
    nodes, ring by ring, from the disk edge to the vent ring (or to the centre node of a
    disk without vent). Every canopy node on the path is a mesh node of the cloth, so the
    tape shares them.

    Parameters
    ----------
    layout : CanopyLayout
        The reference canopy (rings, band rows, seam positions).
    gap_paths : numpy.ndarray of int
        Tapes across the gap, shape ``(n_gores, n + 1)``, disk-edge seam node first, in the
        structure's numbering.
    band_offset : int
        Index of the first band node in the structure's numbering (disk nodes come first).
    """
    n = layout.n_gores
    gores = np.arange(n)
    mb = layout.band_divisions
    band = [band_offset + layout.band_ring_nodes(i)[layout.seam_position(mb, gores)]
            for i in range(layout.band_rows, -1, -1)]
    gap = [gap_paths[:, k] for k in range(gap_paths.shape[1] - 2, 0, -1)]
    disk = []
    for j in range(layout.ring_radius_m.size - 1, -1, -1):
        ring = layout.ring_nodes(j)
        m = int(layout.ring_divisions[j])
        disk.append(ring[layout.seam_position(m, gores)] if m else np.full(n, ring[0]))
    return np.stack(band + gap + disk, axis=1)


def path_segments(paths: NDArray[np.int64]) -> NDArray[np.int64]:
    """2-node elements (n_paths * (k - 1), 2) joining consecutive nodes of each path.

    Parameters
    ----------
    paths : numpy.ndarray of int
        Node paths, shape ``(n_paths, k)``.
    """
    return np.stack([paths[:, :-1], paths[:, 1:]], -1).reshape(-1, 2)


def ring_segments(ring: NDArray[np.int64]) -> NDArray[np.int64]:
    """2-node elements (n, 2) closing a ring of nodes (listed in order around it).

    Parameters
    ----------
    ring : numpy.ndarray of int
        Node indices around a circle, shape ``(n,)``, n >= 3.
    """
    return np.stack([ring, np.roll(ring, -1)], axis=1)


def _clearance_search_m(s: StructureSettings) -> float:
    return clearance_search_distance(s.canopy_element_size_m, s.contact_thickness_m)


def _clearance(layout: CanopyLayout, folded: tuple, search_m: float) -> float:
    """Folded-shape clearance of the canopy [m]: node-to-shell distances measured from the
    nodes of gore 0 (every gore is the same up to a rotation by 2 pi / n_gores, so that is
    the clearance of all), and the height between the disk's lowest and the band's highest
    point."""
    disk, band = folded[0], folded[1]
    pts = np.concatenate([disk, band])
    n_disk = disk.shape[0]
    cells = np.concatenate([layout.disk_cells, layout.band_cells + n_disk])
    probe = np.concatenate([np.flatnonzero(layout.disk_panel <= 1),
                            n_disk + np.flatnonzero(layout.band_panel <= 1)])
    # disk above band: a positive height gap rules out any disk-band intersection
    vertical = float(disk[:, 2].min() - band[:, 2].max())
    return min(min_clearance(pts, cells, search_m=search_m, nodes=probe)[0], vertical)


def find_minimum_radius(geometry: DgbGeometry, layout: CanopyLayout, s: StructureSettings,
                        *, rel_tol: float = 1e-4) -> float:
    """Smallest folded radius whose folded canopy keeps ``s.contact_thickness_m`` clearance
    [m] (bisection on the measured clearance, to ``rel_tol`` of the disk radius; rounded
    up, so the returned radius is admissible). ``inf`` when even an almost unfolded canopy
    lacks the clearance (contact thickness above the mesh's own node spacing).

    Parameters
    ----------
    geometry : DgbGeometry
        The canopy in its constructed shape.
    layout : CanopyLayout
        Its reference canopy mesh, from :func:`parafsi.meshing.build_reference_canopy`.
    s : StructureSettings
        Mesh settings; ``contact_thickness_m`` and ``canopy_element_size_m`` are used (its
        ``folded_radius_m`` is ignored).
    rel_tol : float, default: 1e-4
        Bisection tolerance, relative to the disk radius [-].
    """
    r_d = geometry.disk_diameter_m / 2
    t = s.contact_thickness_m
    search = _clearance_search_m(s)

    def ok(r: float) -> bool:
        try:
            return _clearance(layout, _fold(geometry, layout, s, r), search) >= t
        except ParameterError:
            return False

    lo = geometric_minimum_radius(
        geometry, contact_thickness_m=t, first_ring_radius_m=float(layout.ring_radius_m[1]),
        band_strip_width_m=band_strip_width(geometry, layout.band_divisions))
    hi = r_d * (1 - rel_tol)
    if not math.isfinite(lo) or not ok(hi):
        return math.inf
    if ok(lo):
        return lo
    while hi - lo > rel_tol * r_d:
        mid = 0.5 * (lo + hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi


def build_structure(geometry: DgbGeometry, settings: StructureSettings) -> StructureMesh:
    """Build the structure mesh from a geometry and settings (see the module docstring).

    Parameters
    ----------
    geometry : DgbGeometry
        The canopy and line geometry in its constructed shape.
    settings : StructureSettings
        Element sizes, fold radius, contact thickness and optional payload.

    Returns
    -------
    StructureMesh

    Raises
    ------
    ParameterError
        When the folded canopy at ``settings.folded_radius_m`` does not keep the contact
        clearance (the message gives the smallest admissible radius).
    """
    s = settings
    layout: CanopyLayout = build_reference_canopy(
        geometry, element_size_m=s.canopy_element_size_m,
        max_arc_angle_rad=s.max_arc_angle_rad)
    r_d = geometry.disk_diameter_m / 2
    hb, hg = geometry.band_height_m, geometry.gap_height_m
    r_f = s.folded_radius_m

    # --- reference placement
    z_skirt_ref = geometry.skirt_height_m
    z_disk_ref = z_skirt_ref + hb + hg
    disk_ref = layout.disk_points_m + np.array([0.0, 0.0, z_disk_ref])
    band_ref = layout.band_points_m + np.array([0.0, 0.0, z_skirt_ref + hb])

    # --- folded placement, checked for the contact clearance
    search = _clearance_search_m(s)
    try:
        folded = _fold(geometry, layout, s, r_f)
        clearance = _clearance(layout, folded, search)
    except ParameterError:
        clearance = -1.0
    if clearance < s.contact_thickness_m:
        r_min = find_minimum_radius(geometry, layout, s)
        chord = band_strip_width(geometry, layout.band_divisions)
        if not math.isfinite(r_min):
            raise ParameterError(
                f"MeshSection: no 'folded_radius_m' keeps the folded layers "
                f"'contact_thickness_m' = {s.contact_thickness_m} m apart with this canopy and "
                "mesh (the contact thickness exceeds the node spacing near the vent); lower "
                "contact_thickness_m or max_arc_angle_deg, or use fewer gores.")
        raise ParameterError(
            f"MeshSection: 'folded_radius_m' must be >= {r_min:.4g} m for this canopy and "
            f"mesh (below it the folded layers come closer than 'contact_thickness_m' = "
            f"{s.contact_thickness_m} m; the bare geometric limit, the band's flat "
            f"half-gore strip, is {chord:.4g} m) and smaller than the disk radius {r_d:.4g} m. "
            f"Got {r_f} m instead.")
    disk_f, band_f, fold, apex_z, z_skirt_f = folded

    n_disk, n_band = disk_ref.shape[0], band_ref.shape[0]
    off_band = n_disk
    n = geometry.n_gores
    gores = np.arange(n)
    edge_nodes = layout.ring_nodes(-1)
    edge_seams = edge_nodes[layout.seam_position(int(layout.ring_divisions[-1]), gores)]
    band_top_seams = off_band + layout.band_ring_nodes(0)[
        layout.seam_position(layout.band_divisions, gores)]
    skirt_ring = off_band + layout.band_ring_nodes(-1)

    ref_parts = [disk_ref, band_ref]
    fold_parts = [disk_f, band_f]
    n_nodes = n_disk + n_band

    # --- tapes: disk-edge seam -> band-top seam
    canopy_ref = np.concatenate(ref_parts)
    canopy_f = np.concatenate(fold_parts)
    nt = s.tape_elements
    tape_paths = np.empty((n, nt + 1), dtype=np.int64)
    tape_paths[:, 0], tape_paths[:, -1] = edge_seams, band_top_seams
    if nt > 1:
        ref_parts.append(_line_nodes(canopy_ref[edge_seams], canopy_ref[band_top_seams],
                                     nt).reshape(-1, 3))
        fold_parts.append(_line_nodes(canopy_f[edge_seams], canopy_f[band_top_seams],
                                      nt).reshape(-1, 3))
        tape_paths[:, 1:-1] = n_nodes + np.arange(n * (nt - 1)).reshape(n, nt - 1)
        n_nodes += n * (nt - 1)

    # --- lines: skirt attachment (one per line, on gore seams) -> confluence
    n_lines = geometry.n_lines
    seam_step = n // n_lines
    attach = skirt_ring[layout.seam_position(layout.band_divisions,
                                             np.arange(n_lines) * seam_step)]
    ne = s.elements_per_line
    confluence = n_nodes + n_lines * (ne - 1)
    line_paths = np.empty((n_lines, ne + 1), dtype=np.int64)
    line_paths[:, 0], line_paths[:, -1] = attach, confluence
    origin = np.zeros((n_lines, 3))
    if ne > 1:
        ref_parts.append(_line_nodes(canopy_ref[attach], origin, ne).reshape(-1, 3))
        fold_parts.append(_line_nodes(canopy_f[attach], origin, ne).reshape(-1, 3))
        line_paths[:, 1:-1] = n_nodes + np.arange(n_lines * (ne - 1)).reshape(n_lines, ne - 1)
    ref_parts.append(np.zeros((1, 3)))
    fold_parts.append(np.zeros((1, 3)))
    line_interior = line_paths[:, 1:-1].ravel()
    n_nodes = confluence + 1

    radial = radial_tape_paths(layout, tape_paths, band_offset=off_band)
    vent_edge = layout.ring_nodes(0) if geometry.vent_diameter_m > 0 else np.empty(0, np.int64)
    rings = {"vent_edge": vent_edge, "disk_edge": edge_nodes,
             "band_top": off_band + layout.band_ring_nodes(0), "skirt": skirt_ring}
    parts = [
        MeshPart(name="disk", cell_type="quad", cells=layout.disk_cells),
        MeshPart(name="band", cell_type="quad", cells=layout.band_cells + off_band),
        MeshPart(name="tapes", cell_type="line", cells=path_segments(radial)),
        MeshPart(name="lines", cell_type="line",
                 cells=np.stack([line_paths[:, :-1], line_paths[:, 1:]], -1).reshape(-1, 2)),
        MeshPart(name="ring_tapes", cell_type="line",
                 cells=np.concatenate([ring_segments(r) for r in rings.values() if r.size])),
    ]
    node_sets: dict[str, NDArray] = {
        "confluence": np.array([confluence]),
        "skirt_attachments": attach,
        "canopy": np.arange(n_disk + n_band),
        "disk": np.arange(n_disk),
        "band": np.arange(n_disk, n_disk + n_band),
        "vent_edge": vent_edge,
        "disk_edge": edge_nodes,
        "band_top": off_band + layout.band_ring_nodes(0),
        "skirt": skirt_ring,
        "tapes": np.unique(radial),
        "ring_tapes": np.unique(np.concatenate(list(rings.values()))),
        "lines": np.sort(np.concatenate([attach, line_interior, [confluence]])),
    }

    # --- payload (finite mass): shell surface below the confluence point
    if s.payload is not None:
        radius, height, riser, size = s.payload
        surf = build_payload_surface(radius_m=radius, height_m=height, top_z_m=0.0 - riser,
                                     element_size_m=size)
        ref_parts.append(surf.points_m)
        fold_parts.append(surf.points_m)
        parts.append(MeshPart(name="payload", cell_type="quad", cells=surf.cells + n_nodes))
        node_sets["payload"] = n_nodes + np.arange(surf.points_m.shape[0])
        node_sets["payload_top_centre"] = np.array([n_nodes + surf.top_centre])

    info = FoldInfo(folded_radius_m=fold.folded_radius_m,
                    seam_cone_angle_rad=fold.seam_cone_angle_rad,
                    centre_cone_angle_rad=fold.centre_cone_angle_rad,
                    seam_radius_m=fold.seam_radius_m,
                    disk_outer_radius_m=fold.disk_outer_radius_m,
                    band_outer_radius_m=fold.band_outer_radius_m, apex_z_m=apex_z,
                    skirt_z_m=z_skirt_f, contact_thickness_m=s.contact_thickness_m,
                    min_clearance_m=clearance)
    return StructureMesh(points_m=np.concatenate(fold_parts),
                         reference_points_m=np.concatenate(ref_parts), parts=tuple(parts),
                         node_sets=node_sets, line_paths=line_paths, tape_paths=tape_paths,
                         radial_tape_paths=radial, fold=info)


def settings_from_config(cfg, *, payload: bool | None = None) -> StructureSettings:
    """StructureSettings from a CaseConfig; the payload follows ``cfg.case.kind`` unless
    ``payload`` says otherwise.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case; its ``[mesh]``, ``[lines]`` and ``[payload]`` sections are used.
    payload : bool, optional
        Include the payload cylinder; default: when ``cfg.case.kind == "finite_mass"``.
    """
    m, p = cfg.mesh, cfg.payload
    with_payload = cfg.case.kind == "finite_mass" if payload is None else payload
    return StructureSettings(
        canopy_element_size_m=m.canopy_element_size_m, max_arc_angle_rad=m.max_arc_angle_rad,
        folded_radius_m=m.folded_radius_m, contact_thickness_m=m.contact_thickness_m,
        tape_elements=m.tape_elements, elements_per_line=cfg.lines.elements_per_line,
        payload=((p.radius_m, p.height_m, p.riser_length_m, m.payload_element_size_m)
                 if with_payload else None))


def build_structure_mesh(cfg, *, payload: bool | None = None) -> StructureMesh:
    """The structure mesh of a case: canopy (folded and reference), tapes, lines, payload.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case; its geometry, ``[mesh]``, ``[lines]`` and ``[payload]`` sections are used.
    payload : bool, optional
        Include the payload cylinder; default: when ``cfg.case.kind == "finite_mass"``.

    Returns
    -------
    StructureMesh

    Raises
    ------
    ParameterError
        For a folded radius below the canopy's minimum (the message states it) or above the
        disk radius.

    Examples
    --------
    >>> from parafsi.config import CaseConfig
    >>> mesh = build_structure_mesh(CaseConfig())
    >>> mesh.part_names
    ('disk', 'band', 'tapes', 'lines')
    """
    return build_structure(cfg.geometry, settings_from_config(cfg, payload=payload))


def find_minimum_folded_radius(cfg) -> float:
    """Smallest ``[mesh] folded_radius_m`` the case's canopy and mesh allow [m].

    Below it the folded layers come closer than ``[mesh] contact_thickness_m`` (measured on
    the mesh, bisection to 1e-4 of the disk radius); ``inf`` when no fold keeps that
    clearance.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case; its geometry and ``[mesh]`` settings are used (the payload is not).
    """
    geometry = cfg.geometry
    s = settings_from_config(cfg, payload=False)
    layout = build_reference_canopy(geometry, element_size_m=s.canopy_element_size_m,
                                    max_arc_angle_rad=s.max_arc_angle_rad)
    return find_minimum_radius(geometry, layout, s)
