"""Off-screen preview rendering with pyvista, run in a child process.

VTK without a usable OpenGL context (no display, no EGL, no OSMesa) crashes the process with
a segmentation fault that Python cannot catch, so :func:`render_preview` runs this module as
``python -m parafsi.meshing._render ...`` and turns any failure into a
:class:`~parafsi.WriteError`. The child reads the .vtu files the command has just written.
"""

from __future__ import annotations

import argparse
import ctypes.util
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from .._exceptions import WriteError
from .._io import atomic_path

__all__ = ["render_preview"]

#: Part id -> colour in the preview (Okabe-Ito colour-blind-safe palette).
PART_COLOURS = {1: "#0072B2", 2: "#E69F00", 3: "#009E73", 4: "#555555", 5: "#CC79A7",
                10: "#D55E00"}
#: Seconds the child may take before it is stopped (rendering takes 1-3 s).
RENDER_TIMEOUT_S = 180.0
WINDOW_SIZE = (1600, 1000)


def _opengl_window() -> str | None:
    """The VTK render window class to ask for, or None when a display is there."""
    if os.environ.get("VTK_DEFAULT_OPENGL_WINDOW"):
        return os.environ["VTK_DEFAULT_OPENGL_WINDOW"]
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    if ctypes.util.find_library("EGL"):
        return "vtkEGLRenderWindow"
    if ctypes.util.find_library("OSMesa"):
        return "vtkOSOpenGLRenderWindow"
    raise WriteError(
        "Cannot render preview.png: no display, and neither libEGL nor OSMesa was found "
        "(install libegl1, see the Makefile's system packages), or skip it with "
        "--no-preview.")


def render_preview(png_path: str | os.PathLike, *, reference_vtu: Path, folded_vtu: Path,
                   lines_vtu: Path, payload_vtu: Path | None, titles: tuple[str, str]
                   ) -> Path:
    """Render reference and folded canopy with lines side by side into ``png_path``
    (atomically), in a child process. Raises WriteError when rendering fails."""
    env = dict(os.environ)
    window = _opengl_window()
    if window:
        env["VTK_DEFAULT_OPENGL_WINDOW"] = window
    target = Path(png_path)
    with atomic_path(target) as tmp:
        cmd = [sys.executable, "-m", "parafsi.meshing._render", "--out", str(tmp),
               "--reference", str(reference_vtu), "--folded", str(folded_vtu),
               "--lines", str(lines_vtu), "--title-left", titles[0],
               "--title-right", titles[1]]
        if payload_vtu is not None:
            cmd += ["--payload", str(payload_vtu)]
        try:
            done = subprocess.run(cmd, env=env, capture_output=True, text=True,
                                  timeout=RENDER_TIMEOUT_S, check=False)
        except subprocess.TimeoutExpired as err:
            raise WriteError(f"Cannot render {str(target)!r}: pyvista did not finish within "
                             f"{RENDER_TIMEOUT_S:g} s.") from err
        if done.returncode != 0 or not tmp.stat().st_size:
            tail = (done.stderr or "").strip().splitlines()[-3:]
            raise WriteError(
                f"Cannot render {str(target)!r}: the pyvista child process exited with code "
                f"{done.returncode} ({' | '.join(tail) or 'no message'}); skip the preview "
                "with --no-preview.")
    return target


def _main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m parafsi.meshing._render")
    parser.add_argument("--out", required=True)
    parser.add_argument("--reference", required=True)
    parser.add_argument("--folded", required=True)
    parser.add_argument("--lines", required=True)
    parser.add_argument("--payload")
    parser.add_argument("--title-left", default="reference")
    parser.add_argument("--title-right", default="folded")
    args = parser.parse_args(argv)

    import numpy as np
    import pyvista as pv

    pv.OFF_SCREEN = True
    lines = pv.read(args.lines)
    lines_ref = lines.copy()
    lines_ref.points = lines.points + lines.point_data["to_reference_m"]
    payload = pv.read(args.payload) if args.payload else None
    plotter = pv.Plotter(off_screen=True, shape=(1, 2), window_size=WINDOW_SIZE,
                         border=False)
    for col, (canopy_file, line_mesh, title) in enumerate(
            ((args.reference, lines_ref, args.title_left),
             (args.folded, lines, args.title_right))):
        plotter.subplot(0, col)
        canopy = pv.read(canopy_file)
        for part_id, colour in PART_COLOURS.items():
            for mesh in (canopy, line_mesh, payload):
                if mesh is None:
                    continue
                ids = np.asarray(mesh.cell_data["part_id"])
                if not np.any(ids == part_id):
                    continue
                piece = mesh.extract_cells(np.flatnonzero(ids == part_id))
                plotter.add_mesh(piece, color=colour, show_edges=part_id in (1, 2, 5),
                                 edge_color="#333333", line_width=3 if part_id in (3, 4, 10)
                                 else 1, smooth_shading=False)
        plotter.add_text(title, font_size=11, position="upper_left")
        plotter.camera_position = "xz"
        plotter.camera.elevation = 15.0
        plotter.camera.azimuth = 25.0
        plotter.reset_camera()
    plotter.link_views()
    plotter.reset_camera()
    plotter.camera.zoom(0.92)            # a margin around the taller (folded) view
    plotter.screenshot(args.out)
    plotter.close()
    return 0


if __name__ == "__main__":
    sys.exit(_main())
