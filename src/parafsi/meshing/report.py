"""The mesh quality report (a plain dict, JSON-ready): counts, shapes, areas, fold, air box.

Every number is measured on the meshes (and set beside the configured or exact value it is
checked against). Field definitions: docs/meshing.md, "Report".
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .. import __version__
from .layers import LAYER_WARNING_LIMIT, layers_per_cell
from .mass import descent_masses, mass_properties
from .model import AirBoxMesh, StructureMesh
from .quality import (
    clearance_search_distance,
    edge_length_deviation,
    min_clearance,
    polygon_area,
    shell_areas,
    shell_quality,
    unique_edges,
)

__all__ = ["REPORT_FORMAT", "canopy_areas", "mesh_report"]

#: ``format`` tag and version of mesh_report.json.
REPORT_FORMAT = ("parafsi-mesh-report", 1)


def _rel(measured: float, exact: float) -> float:
    return (measured - exact) / exact if exact else measured


def canopy_areas(mesh: StructureMesh, geometry) -> dict[str, dict[str, float]]:
    """Mesh areas of disk cloth, band, vent and gap against the exact ones [m2].

    The vent is the polygon of the vent-edge nodes, the gap the quads spanned between the
    disk-edge and band-top nodes (same azimuths) in the reference shape; ``total`` is
    cloth + vent + gap against S0 = pi D0^2 / 4.

    Parameters
    ----------
    mesh : StructureMesh
        The structure; its ``disk`` and ``band`` parts and the ``vent_edge``, ``disk_edge``
        and ``band_top`` node sets are measured in the reference shape.
    geometry : DgbGeometry
        The canopy geometry giving the exact areas and D0.

    Returns
    -------
    dict
        Per entry (``disk``, ``band``, ``vent``, ``gap``, ``cloth``, ``total``) a dict with
        ``mesh_m2``, ``exact_m2`` and ``relative_error``.
    """
    ref = mesh.reference_points_m
    disk = float(shell_areas(ref, mesh.part("disk").cells).sum())
    band = float(shell_areas(ref, mesh.part("band").cells).sum())
    vent_nodes = mesh.node_set("vent_edge")
    vent = polygon_area(ref[vent_nodes, :2]) if vent_nodes.size else 0.0
    edge, top = mesh.node_set("disk_edge"), mesh.node_set("band_top")
    gap_q = np.stack([edge, top, np.roll(top, -1), np.roll(edge, -1)], axis=1)
    d1 = ref[gap_q[:, 2]] - ref[gap_q[:, 0]]
    d2 = ref[gap_q[:, 3]] - ref[gap_q[:, 1]]
    gap = float(0.5 * np.linalg.norm(np.cross(d1, d2), axis=1).sum())
    exact = {"disk": geometry.disk_cloth_area_m2, "band": geometry.band_area_m2,
             "vent": geometry.vent_area_m2, "gap": geometry.gap_area_m2}
    got = {"disk": disk, "band": band, "vent": vent, "gap": gap}
    out = {k: {"mesh_m2": got[k], "exact_m2": exact[k], "relative_error": _rel(got[k], exact[k])}
           for k in exact}
    total = sum(got.values())
    s0 = math.pi / 4 * geometry.nominal_diameter_m**2
    out["cloth"] = {"mesh_m2": disk + band, "exact_m2": geometry.cloth_area_m2,
                    "relative_error": _rel(disk + band, geometry.cloth_area_m2)}
    out["total"] = {"mesh_m2": total, "exact_m2": s0, "relative_error": _rel(total, s0)}
    return out


def _dimensions(mesh: StructureMesh, geometry) -> dict[str, dict[str, float]]:
    ref = mesh.reference_points_m
    edge, vent = mesh.node_set("disk_edge"), mesh.node_set("vent_edge")
    top, skirt = mesh.node_set("band_top"), mesh.node_set("skirt")
    disk_z = float(ref[mesh.node_set("disk"), 2].mean())
    meas = {
        "disk_diameter_m": 2 * float(np.hypot(*ref[edge, :2].T).mean()),
        "vent_diameter_m": 2 * float(np.hypot(*ref[vent, :2].T).mean()) if vent.size else 0.0,
        "band_diameter_m": 2 * float(np.hypot(*ref[top, :2].T).mean()),
        "gap_height_m": disk_z - float(ref[top, 2].mean()),
        "band_height_m": float(ref[top, 2].mean() - ref[skirt, 2].mean()),
    }
    conf = {"disk_diameter_m": geometry.disk_diameter_m,
            "vent_diameter_m": geometry.vent_diameter_m,
            "band_diameter_m": geometry.disk_diameter_m,
            "gap_height_m": geometry.gap_height_m, "band_height_m": geometry.band_height_m}
    return {k: {"mesh": meas[k], "configured": conf[k]} for k in conf}


def _line_lengths(points: np.ndarray, paths: np.ndarray) -> np.ndarray:
    return np.linalg.norm(np.diff(points[paths], axis=1), axis=2).sum(axis=1)


def _part_stats(mesh: StructureMesh) -> tuple[dict[str, Any], dict[str, Any]]:
    parts, quality = {}, {}
    for p in mesh.parts:
        parts[p.name] = {"part_id": p.part_id, "cell_type": p.cell_type, "cells": p.n_cells,
                         "triangles": p.n_triangles,
                         "quads": p.n_cells - p.n_triangles if p.cell_type == "quad" else 0,
                         "nodes": int(p.node_indices().size)}
        if p.cell_type == "line":
            e = mesh.reference_points_m[p.cells]
            length = np.linalg.norm(e[:, 1] - e[:, 0], axis=1)
            quality[p.name] = {"min_edge_m": float(length.min()),
                               "max_edge_m": float(length.max())}
            continue
        q_entry = {}
        for state in ("reference", "folded"):
            q = shell_quality(mesh.coordinates(state), p.cells)
            q_entry[state] = {
                "min_edge_m": float(q["min_edge_m"].min()),
                "max_edge_m": float(q["max_edge_m"].max()),
                "max_aspect_ratio": float(q["aspect_ratio"].max()),
                "mean_aspect_ratio": float(q["aspect_ratio"].mean()),
                "min_angle_deg": float(np.nanmin(q["min_angle_deg"])),
                "max_angle_deg": float(np.nanmax(q["max_angle_deg"])),
                "max_warpage_deg": float(q["warpage_deg"].max()),
                "area_m2": float(q["area_m2"].sum()),
            }
        quality[p.name] = q_entry
    return parts, quality


def _air_box_entry(box: AirBoxMesh, mesh: StructureMesh, cfg) -> dict[str, Any]:
    d0 = cfg.geometry.nominal_diameter_m
    both = np.concatenate([mesh.points_m, mesh.reference_points_m])
    lo, hi = both.min(axis=0), both.max(axis=0)
    (x0, x1), (y0, y1), (z0, z1) = box.bounds_m
    a = cfg.air_box
    return {
        "shape": list(box.shape), "cells": box.n_cells, "nodes": box.n_nodes,
        "bounds_m": [list(b) for b in box.bounds_m],
        "core_lo_m": list(box.core_lo_m), "core_hi_m": list(box.core_hi_m),
        "volume_m3": box.volume_m3,
        "structure_bounds_m": [[float(lo[i]), float(hi[i])] for i in range(3)],
        "margins_d0": {
            "upstream": {"mesh": (lo[2] - z0) / d0, "configured": a.upstream_d0},
            "downstream": {"mesh": (z1 - hi[2]) / d0, "configured": a.downstream_d0},
            "lateral": {"mesh": min(lo[0] - x0, x1 - hi[0], lo[1] - y0, y1 - hi[1]) / d0,
                        "configured": a.lateral_d0},
        },
        "growth_ratio_configured": a.growth_ratio,
        "cell_sizes": box.cell_size_stats(),
        "faces": {name: int(box.face_segments(name).shape[0]) for name in box.face_names()},
    }


def mesh_report(structure: StructureMesh, air_box: AirBoxMesh | None, cfg, *,
                minimum_folded_radius_m: float | None = None) -> dict[str, Any]:
    """Quality report of a structure mesh (and air box) for case ``cfg``.

    Parameters
    ----------
    structure : StructureMesh
        The structure built for ``cfg``.
    air_box : AirBoxMesh or None
        The air box, or None to leave that section out.
    cfg : parafsi.config.CaseConfig
        The case the meshes were built for (geometry and configured values).
    minimum_folded_radius_m : float, optional
        The smallest admissible folded radius, if computed
        (:func:`parafsi.meshing.find_minimum_folded_radius`).

    Returns
    -------
    dict
        JSON-ready; sections ``geometry``, ``areas``, ``dimensions``, ``parts``,
        ``quality``, ``fold``, ``lines``, ``tapes`` (gap spans, ``radial`` skirt-to-vent
        tapes, ``rings``), ``mass`` (parachute mass properties, descent masses),
        ``layers_per_cell`` (folded fabric layers per ALE cell), ``payload``, ``air_box``,
        ``node_sets`` (see docs/meshing.md).
    """
    g = cfg.geometry
    ref, fold = structure.reference_points_m, structure.points_m
    parts, quality = _part_stats(structure)
    edges = np.concatenate([unique_edges(p.cells) for p in structure.parts
                            if p.name != "payload"])
    canopy = structure.node_set("canopy")
    canopy_cells = np.concatenate([structure.part("disk").cells, structure.part("band").cells])
    search = clearance_search_distance(cfg.mesh.canopy_element_size_m,
                                       cfg.mesh.contact_thickness_m)
    f = structure.fold
    fold_entry = {
        "folded_radius_m": {"mesh": float(np.hypot(*fold[canopy, :2].T).max()),
                            "configured": cfg.mesh.folded_radius_m},
        "minimum_folded_radius_m": minimum_folded_radius_m,
        "seam_cone_angle_deg": math.degrees(f.seam_cone_angle_rad),
        "centre_cone_angle_deg": math.degrees(f.centre_cone_angle_rad),
        "seam_radius_m": f.seam_radius_m,
        "disk_outer_radius_m": f.disk_outer_radius_m,
        "band_outer_radius_m": f.band_outer_radius_m,
        "apex_z_m": f.apex_z_m, "skirt_z_m": f.skirt_z_m,
        "max_edge_length_deviation": edge_length_deviation(fold, ref, edges),
        "edges_checked": int(edges.shape[0]),
        "contact_thickness_m": f.contact_thickness_m,
        "min_clearance_m": f.min_clearance_m,
        "min_clearance_reference_m": min_clearance(ref, canopy_cells, search_m=search)[0],
        "clearance_search_m": search,
        "height_m": float(fold[canopy, 2].max() - fold[canopy, 2].min()),
    }
    lp = structure.line_paths
    attach = structure.node_set("skirt_attachments")
    lines_entry = {
        "count": int(lp.shape[0]), "elements_per_line": int(lp.shape[1] - 1),
        "length_configured_m": g.line_length_m,
        "attached_to_skirt": bool(np.array_equal(lp[:, 0], attach)),
        "to_confluence": bool(np.all(lp[:, -1] == structure.confluence_node)),
    }
    for state, pts in (("reference", ref), ("folded", fold)):
        length = _line_lengths(pts, lp)
        lines_entry[f"length_{state}_min_m"] = float(length.min())
        lines_entry[f"length_{state}_max_m"] = float(length.max())
    tp = structure.tape_paths
    tapes_entry = {"count": int(tp.shape[0]), "elements_per_tape": int(tp.shape[1] - 1),
                   "length_configured_m": g.gap_height_m}
    for state, pts in (("reference", ref), ("folded", fold)):
        length = _line_lengths(pts, tp)
        tapes_entry[f"length_{state}_min_m"] = float(length.min())
        tapes_entry[f"length_{state}_max_m"] = float(length.max())
    rp = structure.radial_tape_paths
    if rp.size:
        radial = {"count": int(rp.shape[0]), "elements_per_tape": int(rp.shape[1] - 1),
                  "length_configured_m": (g.band_height_m + g.gap_height_m
                                          + (g.disk_diameter_m - g.vent_diameter_m) / 2)}
        for state, pts in (("reference", ref), ("folded", fold)):
            length = _line_lengths(pts, rp)
            radial[f"length_{state}_min_m"] = float(length.min())
            radial[f"length_{state}_max_m"] = float(length.max())
        tapes_entry["radial"] = radial
    if structure.has_part("ring_tapes"):
        rings = {}
        for name in ("vent_edge", "disk_edge", "band_top", "skirt"):
            nodes = structure.node_set(name)
            if nodes.size:
                loop = np.append(nodes, nodes[0])
                rings[name] = {"elements": int(nodes.size),
                               "length_reference_m": float(_line_lengths(ref, loop[None])[0]),
                               "length_folded_m": float(_line_lengths(fold, loop[None])[0])}
        tapes_entry["rings"] = rings
    mass_entry = mass_properties(structure, cfg).as_dict()
    mass_entry["descent"] = descent_masses(cfg, structure)
    layers_entry = None
    if air_box is not None:
        layers_entry = layers_per_cell(structure, air_box, g.n_gores)
        if layers_entry["max"] > LAYER_WARNING_LIMIT:
            warnings.warn(
                f"{cfg.case_id}: up to {layers_entry['max']} folded fabric layers share one "
                f"ALE cell ({layers_entry['cells_above_limit']} cells above the limit of "
                f"{LAYER_WARNING_LIMIT}); refine the air around the fold "
                "(air_box.fold_cell_size_m) or fold less compactly (mesh.folded_radius_m)",
                stacklevel=2)
    payload_entry = None
    if structure.has_part("payload"):
        pn = structure.node_set("payload")
        pts = fold[pn]
        payload_entry = {
            "top_z_m": float(pts[:, 2].max()), "bottom_z_m": float(pts[:, 2].min()),
            "radius_m": float(np.hypot(*pts[:, :2].T).max()),
            "riser_length_configured_m": cfg.payload.riser_length_m,
            "top_centre_m": fold[structure.node_set("payload_top_centre")[0]].tolist(),
            "surface": "closed shell of quads (O-grid end caps), outward normals",
        }
    report = {
        "format": REPORT_FORMAT[0], "format_version": REPORT_FORMAT[1],
        "parafsi_version": __version__,
        "geometry": {"nominal_diameter_m": g.nominal_diameter_m,
                     "nominal_area_m2": g.nominal_area_m2, "disk_diameter_m": g.disk_diameter_m,
                     "vent_diameter_m": g.vent_diameter_m, "gap_height_m": g.gap_height_m,
                     "band_height_m": g.band_height_m, "n_gores": g.n_gores,
                     "n_lines": g.n_lines, "line_length_m": g.line_length_m,
                     "geometric_porosity": g.geometric_porosity},
        "areas": canopy_areas(structure, g),
        "dimensions": _dimensions(structure, g),
        "nodes": structure.n_nodes,
        "parts": parts,
        "quality": quality,
        "fold": fold_entry,
        "lines": lines_entry,
        "tapes": tapes_entry,
        "mass": mass_entry,
        "layers_per_cell": layers_entry,
        "payload": payload_entry,
        "node_sets": {k: int(v.size) for k, v in structure.node_sets.items()},
        "air_box": None if air_box is None else _air_box_entry(air_box, structure, cfg),
    }
    return report
