"""Tiny hand-built meshes (4 gores, 80 air cells) so deck tests need no meshing run."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from parafsi.config import CaseConfig
from parafsi.meshing.model import AirBoxMesh, FoldInfo, MeshPart, StructureMesh


def tiny_structure(*, payload: bool = False, riser_length_m: float = 0.0) -> StructureMesh:
    """A 4-gore canopy-like structure in the deck frame (apex +Z, confluence at 0) [m].

    Band: 4 quads between the skirt (z = 1.0) and the band top (z = 1.2) at radius 0.5;
    disk: 4 quads from a vent ring (r = 0.1) to the disk edge (r = 0.5) at z = 1.3, one of
    them a degenerate quad (a triangle); tapes: disk edge -> band top; ring tapes around the
    vent, disk edge, band top and skirt (4 elements each); lines: skirt ->
    confluence in 2 elements each; payload: a closed 0.2 m cube below the origin (riser
    attachment at the centre of its top face). Reference coordinates are the folded ones
    shifted by +0.01 m in x for canopy nodes, so tests can tell them apart.
    """
    pts: list[tuple[float, float, float]] = []

    def ring(r: float, z: float) -> list[int]:
        idx = []
        for k in range(4):
            a = k * math.pi / 2
            idx.append(len(pts))
            pts.append((r * math.cos(a), r * math.sin(a), z))
        return idx

    skirt, band_top = ring(0.5, 1.0), ring(0.5, 1.2)
    vent, disk_edge = ring(0.1, 1.3), ring(0.5, 1.3)
    band = [[skirt[k], skirt[(k + 1) % 4], band_top[(k + 1) % 4], band_top[k]]
            for k in range(4)]
    disk = [[vent[k], disk_edge[k], disk_edge[(k + 1) % 4], vent[(k + 1) % 4]]
            for k in range(4)]
    disk[3] = [vent[3], disk_edge[3], disk_edge[0], disk_edge[0]]      # a triangle
    canopy = sorted(set(skirt + band_top + vent + disk_edge))
    confluence = len(pts)
    pts.append((0.0, 0.0, 0.0))
    lines, paths = [], []
    for k in range(4):
        mid = len(pts)
        x, y, z = pts[skirt[k]]
        pts.append((x / 2, y / 2, z / 2))
        lines += [[skirt[k], mid], [mid, confluence]]
        paths.append([skirt[k], mid, confluence])
    tapes = [[disk_edge[k], band_top[k]] for k in range(4)]
    parts = [MeshPart(name="disk", cell_type="quad", cells=disk),
             MeshPart(name="band", cell_type="quad", cells=band),
             MeshPart(name="tapes", cell_type="line", cells=tapes),
             MeshPart(name="lines", cell_type="line", cells=lines),
             MeshPart(name="ring_tapes", cell_type="line",
                      cells=[[r[k], r[(k + 1) % 4]] for r in (vent, disk_edge, band_top, skirt)
                             for k in range(4)])]
    sets = {"confluence": [confluence], "skirt_attachments": skirt, "canopy": canopy,
            "disk": sorted(set(vent + disk_edge)), "band": sorted(set(skirt + band_top)),
            "vent_edge": vent, "disk_edge": disk_edge, "band_top": band_top, "skirt": skirt,
            "tapes": sorted(set(disk_edge + band_top)),
            "ring_tapes": sorted(set(vent + disk_edge + band_top + skirt)),
            "lines": sorted({n for ln in lines for n in ln})}
    if payload:
        z_top = -riser_length_m
        c = len(pts)
        corners = [(x, y, z) for z in (z_top - 0.2, z_top) for y in (-0.1, 0.1)
                   for x in (-0.1, 0.1)]
        pts.extend(corners)
        centre = len(pts)
        pts.append((0.0, 0.0, z_top))
        b = [c + i for i in range(4)]          # bottom (x fastest, then y)
        t = [c + 4 + i for i in range(4)]      # top
        quads = [[b[0], b[2], b[3], b[1]],                      # bottom, normal -z
                 [b[0], b[1], t[1], t[0]], [b[1], b[3], t[3], t[1]],
                 [b[3], b[2], t[2], t[3]], [b[2], b[0], t[0], t[2]],
                 # top face as four triangles around its centre node, normal +z
                 [centre, t[0], t[1], t[1]], [centre, t[1], t[3], t[3]],
                 [centre, t[3], t[2], t[2]], [centre, t[2], t[0], t[0]]]
        parts.append(MeshPart(name="payload", cell_type="quad", cells=quads))
        sets["payload"] = [*b, *t, centre]
        sets["payload_top_centre"] = [centre]
    points = np.array(pts)
    reference = points.copy()
    reference[canopy, 0] += 0.01
    # the deck writer does not read FoldInfo; fill whatever fields it has
    fold = FoldInfo(**{f.name: 0.5 for f in dataclasses.fields(FoldInfo)})
    return StructureMesh(points_m=points, reference_points_m=reference, parts=tuple(parts),
                         node_sets=sets, line_paths=paths, tape_paths=tapes, fold=fold)


def tiny_air_box() -> AirBoxMesh:
    """4 x 4 x 5 = 80 hexahedra around the tiny structure [m]."""
    xy = [-1.0, -0.5, 0.0, 0.5, 1.0]
    return AirBoxMesh(x_m=xy, y_m=xy, z_m=[-1.5, -0.75, 0.0, 0.75, 1.5, 2.25],
                      core_lo_m=(-0.5, -0.5, 0.0), core_hi_m=(0.5, 0.5, 1.5))


def tiny_case(kind: str = "infinite_mass", **values) -> CaseConfig:
    """The default case of the given kind with ``section__key`` overrides."""
    cfg = CaseConfig().with_value("case.kind", kind)
    for k, v in values.items():
        cfg = cfg.with_value(k.replace("__", "."), v)
    return cfg


@pytest.fixture
def structure() -> StructureMesh:
    return tiny_structure()


@pytest.fixture
def structure_with_payload() -> StructureMesh:
    return tiny_structure(payload=True)


@pytest.fixture
def air_box() -> AirBoxMesh:
    return tiny_air_box()
