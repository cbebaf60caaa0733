"""``parafsi mesh``: files written and round-tripping through meshio, report, summary, errors."""

from __future__ import annotations

import contextlib
import ctypes.util
import importlib
import io
import json
import os
from pathlib import Path

import meshio
import numpy as np
import pytest

from parafsi.cli import COMMANDS, main
from parafsi.meshing import PART_IDS

# main() imports every registered command module and runs its add_args; some import
# libraries that add warning filters on import, which the global-state guard would blame on
# the first test that calls main(). Build the parser once here, at collection.
for _module, _ in COMMANDS.values():
    importlib.import_module(_module)
with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):
    main(["--version"])

REPO = Path(__file__).resolve().parents[2]
SMALL = """
[case]
name = "small"
[canopy]
proportions = "explicit"
disk_diameter_m = 1.0
gap_height_m = 0.06
band_height_m = 0.16
vent_diameter_m = 0.1
n_gores = 8
[lines]
count = 8
length_m = 1.2
elements_per_line = 4
[payload]
radius_m = 0.1
height_m = 0.3
riser_length_m = 0.1
[mesh]
canopy_element_size_m = 0.08
folded_radius_m = 0.3
[air_box]
core_cell_size_m = 0.1
max_cell_size_m = 0.3
upstream_d0 = 0.5
downstream_d0 = 1.0
lateral_d0 = 0.5
fold_cell_size_m = 0.0
[sweep.case]
kind = ["infinite_mass", "finite_mass"]
"""
FILES = {"canopy_reference.vtu", "canopy_folded.vtu", "lines.vtu", "payload.vtu",
         "fluid.vtu", "mesh_report.json"}


@pytest.fixture
def small_file(tmp_path) -> Path:
    path = tmp_path / "small.toml"
    path.write_text(SMALL)
    return path


def _run(*argv: str) -> int:
    args = [str(a) for a in argv]
    quiet = ["-q"] if "-q" in args else []            # a global option, before the command
    return main([*quiet, "mesh", *(a for a in args if a != "-q")])


def test_mesh_writes_every_file_and_they_round_trip(small_file, tmp_path, capsys):
    out = tmp_path / "out"
    assert _run(small_file, "-o", out, "--no-preview", "-q") == 0
    assert {p.name for p in out.iterdir()} == FILES
    report = json.loads((out / "mesh_report.json").read_text())
    assert report["cases"] == ["small_im", "small_fm"]
    assert set(report["files"]) == FILES
    ids = PART_IDS
    expected_ids = {"canopy_reference.vtu": {ids["disk"], ids["band"], ids["tapes"],
                                             ids["ring_tapes"]},
                    "canopy_folded.vtu": {ids["disk"], ids["band"], ids["tapes"],
                                          ids["ring_tapes"]},
                    "lines.vtu": {ids["lines"]}, "payload.vtu": {ids["payload"]},
                    "fluid.vtu": {ids["air"]}}
    for name, ids in expected_ids.items():
        mesh = meshio.read(out / name)
        got = {int(i) for block in mesh.cell_data["part_id"] for i in np.unique(block)}
        assert got == ids, name
        assert mesh.points.shape[1] == 3 and np.all(np.isfinite(mesh.points))
    fluid = meshio.read(out / "fluid.vtu")
    assert fluid.cells_dict["hexahedron"].shape[0] == report["air_box"]["cells"]
    lines = meshio.read(out / "lines.vtu")
    # the file carries the offset to the reference shape: both shapes keep the line length
    for pts in (lines.points, lines.points + lines.point_data["to_reference_m"]):
        seg = lines.cells_dict["line"]
        length = np.linalg.norm(pts[seg[:, 0]] - pts[seg[:, 1]], axis=1).sum()
        assert length == pytest.approx(8 * 1.2, rel=1e-12)
    assert capsys.readouterr().out == ""                      # -q: nothing printed


def test_summary_numbers_come_from_the_report(small_file, tmp_path, capsys):
    out = tmp_path / "out"
    assert _run(small_file, "-o", out, "--no-preview") == 0
    text = capsys.readouterr().out
    report = json.loads((out / "mesh_report.json").read_text())
    assert f"disk {report['parts']['disk']['cells']} shells" in text
    assert f"{report['air_box']['cells']:,} hexahedra" in text
    assert f"radius {report['fold']['folded_radius_m']['mesh']:.4f} m" in text
    assert f"S0 {report['areas']['total']['exact_m2']:.4f} m2" in text
    assert "small_im, small_fm" in text


def test_infinite_mass_only_writes_no_payload(small_file, tmp_path):
    text = small_file.read_text().replace('kind = ["infinite_mass", "finite_mass"]',
                                          'kind = ["infinite_mass"]')
    small_file.write_text(text)
    out = tmp_path / "out"
    assert _run(small_file, "-o", out, "--no-preview", "-q") == 0
    assert not (out / "payload.vtu").exists()
    assert json.loads((out / "mesh_report.json").read_text())["payload"] is None


def test_sweep_over_mesh_inputs_meshes_each(small_file, tmp_path):
    out = tmp_path / "out"
    assert _run(small_file, "-o", out, "--no-preview", "-q",
                "--set", "sweep.mesh.canopy_element_size_m=[0.08, 0.1]") == 0
    folders = sorted(p.name for p in out.iterdir())
    assert len(folders) == 2
    cells = [json.loads((out / f / "mesh_report.json").read_text())["parts"]["disk"]["cells"]
             for f in folders]
    assert cells[0] != cells[1]


@pytest.mark.parametrize(
    ("override", "match"),
    [
        ("canopy.vent_diameter_m=1.5", "'vent_diameter_m' (1.5 m) must be smaller"),
        ("mesh.canopy_element_size_m=-1", "'canopy_element_size_m' must be a finite number > 0"),
        ("canopy.n_gores=7", "'n_gores' must be an even integer >= 4. Got 7"),
        ("mesh.bogus=1", "unknown key 'mesh.bogus'"),
        ("mesh.folded_radius_m=0.05", "'folded_radius_m' must be >="),
    ],
)
def test_bad_input_is_one_error_line_and_exit_code_2(small_file, tmp_path, capsys, override,
                                                     match):
    code = _run(small_file, "-o", tmp_path / "out", "--no-preview", "--set", override)
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("error: ") and match in err and err.count("\n") == 1
    assert not (tmp_path / "out" / "fluid.vtu").exists()


def test_missing_file_is_an_error(tmp_path, capsys):
    assert _run(tmp_path / "nope.toml", "-o", tmp_path / "out") == 2
    assert "Cannot read case file" in capsys.readouterr().err


HAS_GL = bool(os.environ.get("DISPLAY") or ctypes.util.find_library("EGL")
              or ctypes.util.find_library("OSMesa"))


@pytest.mark.skipif(not HAS_GL, reason="no display, libEGL or OSMesa for off-screen VTK")
def test_preview_png_is_rendered(small_file, tmp_path):
    out = tmp_path / "out"
    assert _run(small_file, "-o", out, "-q") == 0
    data = (out / "preview.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    from matplotlib.image import imread

    image = imread(out / "preview.png")
    assert image.shape[:2] == (1000, 1600)
    # something is drawn in both halves (reference left, folded right): many colours, and
    # a fair share of pixels differing from the background (the corner pixel)
    rgb = image[..., :3]
    drawn = np.abs(rgb - rgb[0, 0]).max(axis=-1) > 0.05
    width = rgb.shape[1]
    for half in (drawn[:, : width // 2], drawn[:, width // 2:]):
        assert half.mean() > 0.005
    assert np.unique(np.round(rgb.reshape(-1, 3) * 255), axis=0).shape[0] > 20
    assert "preview.png" in json.loads((out / "mesh_report.json").read_text())["files"]


def test_example_case_meshes_quickly_with_a_coarse_air_box(tmp_path):
    # the example file as `make demo` meshes it, with a coarser air box to keep the test fast
    out = tmp_path / "demo"
    assert _run(REPO / "examples" / "paper_dgb.toml", "-o", out, "--no-preview", "-q",
                "--set", "air_box.core_cell_size_m=0.12",
                "--set", "air_box.fold_cell_size_m=0.01") == 0
    report = json.loads((out / "mesh_report.json").read_text())
    assert report["cases"] == ["paper_dgb_im", "paper_dgb_fm"]
    assert abs(report["areas"]["total"]["relative_error"]) < 5e-3
    assert report["fold"]["max_edge_length_deviation"] < 1e-9
    assert (out / "payload.vtu").exists()


@pytest.mark.slow
def test_make_demo_command(tmp_path):
    # exactly what `make demo` runs (2M-cell air box, preview): seconds, not minutes
    out = tmp_path / "mesh"
    assert _run(REPO / "examples" / "paper_dgb.toml", "-o", out, "-q") == 0
    assert FILES | {"preview.png"} == {p.name for p in out.iterdir()}
