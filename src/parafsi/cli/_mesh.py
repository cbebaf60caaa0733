"""``parafsi mesh CASE.toml -o OUT``: canopy, lines, payload and air-box meshes, report, preview.

A case file with a [sweep] is meshed once per distinct mesh input (the canopy, lines, mesh,
payload and air-box sections): usually once for the whole sweep, into OUT; when the sweep
changes the mesh, into OUT/<first case id of each group>. A payload is meshed when any case
of the group is finite mass, and the air box then encloses it.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from .._io import atomic_write_json
from ..config import load_sweep
from ..meshing.cases import mesh_groups
from ._progress import progress_bar

__all__ = ["add_args", "run"]

#: Sections whose values change the meshes (a sweep over anything else is meshed once).
CANOPY_PARTS = ("disk", "band", "tapes", "ring_tapes")


def add_args(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``parafsi mesh``."""
    parser.add_argument("case_file", metavar="CASE.toml", help="case or sweep file (TOML)")
    parser.add_argument("-o", "--out", required=True, metavar="OUT",
                        help="output folder (created; files in it are replaced)")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a case value, e.g. --set mesh.canopy_element_size_m="
                             "0.03 (repeatable)")
    parser.add_argument("--no-preview", action="store_true",
                        help="do not render preview.png (needs no OpenGL then)")
    parser.add_argument("--compress-fluid", action="store_true",
                        help="zlib-compress fluid.vtu (about 7x smaller, about 5x slower "
                             "to write); the other files are always compressed")




def _mesh_group(cases: list, out: Path, args: argparse.Namespace, progress) -> dict:
    from ..meshing import (
        air_box_to_meshio,
        build_air_box,
        build_structure_mesh,
        find_minimum_folded_radius,
        mesh_report,
        structure_to_meshio,
        write_vtu,
    )
    from ..meshing._render import render_preview

    finite = [c for c in cases if c.case.kind == "finite_mass"]
    cfg = finite[0] if finite else cases[0]
    steps = 9
    done = 0

    def step() -> None:
        nonlocal done
        done += 1
        progress(done, steps)

    structure = build_structure_mesh(cfg, payload=bool(finite))
    step()
    box = build_air_box(cfg, structure)
    step()
    r_min = find_minimum_folded_radius(cfg)
    report = mesh_report(structure, box, cfg, minimum_folded_radius_m=r_min)
    step()
    files = {}
    files["canopy_reference.vtu"] = write_vtu(
        structure_to_meshio(structure, parts=CANOPY_PARTS, state="reference"),
        out / "canopy_reference.vtu")
    step()
    files["canopy_folded.vtu"] = write_vtu(
        structure_to_meshio(structure, parts=CANOPY_PARTS, state="folded",
                            with_reference_offset=True), out / "canopy_folded.vtu")
    files["lines.vtu"] = write_vtu(
        structure_to_meshio(structure, parts=("lines",), state="folded",
                            with_reference_offset=True), out / "lines.vtu")
    step()
    if structure.has_part("payload"):
        files["payload.vtu"] = write_vtu(structure_to_meshio(structure, parts=("payload",)),
                                         out / "payload.vtu")
    step()
    files["fluid.vtu"] = write_vtu(air_box_to_meshio(box), out / "fluid.vtu",
                                   compression="zlib" if args.compress_fluid else None)
    step()
    if not args.no_preview:
        f = report["fold"]
        titles = (f"reference (constructed): disk {cfg.geometry.disk_diameter_m:.3f} m, "
                  f"lines {report['lines']['length_reference_max_m']:.3f} m",
                  f"folded (initial): bundle radius {f['folded_radius_m']['mesh']:.3f} m, "
                  f"lines {report['lines']['length_folded_max_m']:.3f} m")
        files["preview.png"] = render_preview(
            out / "preview.png", reference_vtu=files["canopy_reference.vtu"],
            folded_vtu=files["canopy_folded.vtu"], lines_vtu=files["lines.vtu"],
            payload_vtu=files.get("payload.vtu"), titles=titles)
    step()
    report["cases"] = [c.case_id for c in cases]
    report["meshed_case"] = cfg.to_dict()
    report["files"] = sorted([*files, "mesh_report.json"])
    files["mesh_report.json"] = atomic_write_json(out / "mesh_report.json", report)
    step()
    report["_paths"] = files
    return report


def _pct(x: float) -> str:
    return f"{100 * x:+.3f} %"


def _summary(report: dict, out: Path, elapsed_s: float) -> list[str]:
    parts, fold, a = report["parts"], report["fold"], report["areas"]
    lines_, tapes = report["lines"], report["tapes"]
    box = report["air_box"]
    cs = box["cell_sizes"]
    size_mb = sum(p.stat().st_size for p in report["_paths"].values()) / 1e6
    growth = max(cs["x_max_growth"], cs["y_max_growth"], cs["z_max_growth"])
    text = [
        f"  cases    {', '.join(report['cases'])}",
        f"  canopy   disk {parts['disk']['cells']} shells ({parts['disk']['triangles']} "
        f"triangles), band {parts['band']['cells']} quads, {tapes['count']} tapes; "
        f"cloth+vent+gap {a['total']['mesh_m2']:.4f} m2 vs S0 {a['total']['exact_m2']:.4f} m2 "
        f"({_pct(a['total']['relative_error'])})",
        f"  fold     radius {fold['folded_radius_m']['mesh']:.4f} m (minimum "
        f"{fold['minimum_folded_radius_m']:.4f} m), max edge-length change "
        f"{fold['max_edge_length_deviation']:.1e}, clearance "
        f"{1e3 * fold['min_clearance_m']:.2f} mm (contact {1e3 * fold['contact_thickness_m']:g}"
        " mm)",
        f"  lines    {lines_['count']} x {lines_['elements_per_line']} elements, length "
        f"{lines_['length_folded_min_m']:.4f}-{lines_['length_folded_max_m']:.4f} m "
        f"(configured {lines_['length_configured_m']:g} m)",
    ]
    rings = tapes.get("rings", {})
    if "radial" in tapes:
        text.append(
            f"  tapes    {tapes['radial']['count']} radial skirt-to-vent "
            f"({tapes['radial']['length_folded_max_m']:.4f} m folded, "
            f"{tapes['radial']['length_reference_max_m']:.4f} m built), rings "
            + ", ".join(f"{k} {v['elements']}" for k, v in rings.items()))
    mass = report["mass"]
    dm = mass["descent"]
    text.append(
        f"  mass     parachute {mass['mass_kg']:.4f} kg ("
        + ", ".join(f"{k} {v:.3f}" for k, v in mass["part_mass_kg"].items())
        + f"); descent model canopy {dm['canopy_mass_kg']:.4f} kg ({dm['canopy_source']}), "
        f"lines {dm['line_mass_kg']:.4f} kg ({dm['line_source']}), centre of mass "
        f"{dm['canopy_cg_to_hinge_m']:.4f} m from the confluence point "
        f"({dm['canopy_cg_to_hinge_source']}), inertia transverse "
        f"{dm['canopy_inertia_transverse_kg_m2']:.4f} / axial "
        f"{dm['canopy_inertia_axial_kg_m2']:.4f} kg m2 "
        f"({dm['canopy_inertia_transverse_source']}/{dm['canopy_inertia_axial_source']})")
    lay = report["layers_per_cell"]
    if lay is not None:
        dist = ", ".join(f"{k}: {v}" for k, v in lay["distribution"].items())
        text.append(f"  layers   folded fabric layers per ALE cell: max {lay['max']} (limit "
                    f"{lay['limit']}), cells by layers {{{dist}}}")
    if report["payload"] is not None:
        p = report["payload"]
        text.append(f"  payload  {parts['payload']['cells']} quads, top at "
                    f"{p['top_z_m']:.3f} m, bottom {p['bottom_z_m']:.3f} m")
    nx, ny, nz = box["shape"]
    text += [
        f"  air box  {nx} x {ny} x {nz} = {box['cells']:,} hexahedra, cells "
        f"{cs['core_cell_size_m']:.3f}-{max(cs['x_max_m'], cs['y_max_m'], cs['z_max_m']):.3f} m,"
        f" growth <= {growth:.3f}",
        f"  wrote    {len(report['_paths'])} files ({size_mb:.1f} MB) to {out} in "
        f"{elapsed_s:.1f} s",
    ]
    return text


def run(args: argparse.Namespace) -> int:
    """Mesh the case file; print a short summary; return 0."""
    t0 = time.perf_counter()
    sweep = load_sweep(args.case_file, overrides=args.set)
    groups = mesh_groups(sweep.cases())
    out = Path(args.out)
    lines: list[str] = []
    with progress_bar("mesh", quiet=args.quiet) as progress:
        for group in groups:
            folder = out if len(groups) == 1 else out / group[0].case_id
            t = time.perf_counter()
            report = _mesh_group(group, folder, args, progress)
            lines.append(f"parafsi mesh: {args.case_file} -> {folder}")
            lines += _summary(report, folder, time.perf_counter() - t)
    if not args.quiet:
        if len(groups) > 1:
            lines.append(f"{len(groups)} distinct meshes in {time.perf_counter() - t0:.1f} s")
        print("\n".join(lines))
    return 0
