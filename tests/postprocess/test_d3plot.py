"""d3plot reading and projected area on d3plots written with lasso-python, and on the real
fixtures (each one reads or is refused with the documented error)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from parafsi import ParameterError, ReadError
from parafsi.postprocess import UNIT_SYSTEMS, d3plot_area, inspect_d3plot
from parafsi.postprocess._area import shell_triangles

from . import writers as W
from .meshes import annulus_with_gap, disk_with_vent, fold_half, polygon_ring_area, rotate_x

SI = UNIT_SYSTEMS["kg-m-s"]
LASSO = "open-lasso-python__lasso-python/test/test_data"


def _within(area, exact):
    err = np.abs(area.area_m2 - exact)
    assert np.all(err <= area.error_bound_m2), (area.area_m2, exact, area.error_bound_m2)


def _disk_and_payload():
    """Canopy disk (with vent) plus a payload square of shells in part 2."""
    xyz, shells, exact = disk_with_vent(radius=1.0, vent=0.25)
    sq = np.array([[-0.1, -0.1, -3.0], [0.1, -0.1, -3.0], [0.1, 0.1, -3.0], [-0.1, 0.1, -3.0]])
    n = len(xyz)
    return (np.vstack([xyz, sq]), np.vstack([shells, [[n, n + 1, n + 2, n + 3]]]),
            np.array([0] * len(shells) + [1]), exact)


def test_states_flat_tilted_folded_scaled(tmp_path):
    xyz, shells, pidx, exact = _disk_and_payload()
    tilt = xyz.copy()
    tilt[:-4] = rotate_x(xyz[:-4], math.radians(30))
    fold = xyz.copy()
    fold[:-4] = fold_half(xyz[:-4])
    small = xyz.copy()
    small[:-4] *= 0.5
    states = [xyz, tilt, fold, small]
    times = [0.0, 0.1, 0.2, 0.3]
    p = W.d3plot(tmp_path / "d3plot", states, shells, times, part_index=pidx,
                 part_ids=(1, 5), titles=("canopy disk (MAT_FABRIC membrane)",
                                          "payload (rigid cylinder)"))
    info = inspect_d3plot(p)
    assert info.n_states == 4 and info.precision == "single"
    assert info.parts == ((1, "canopy disk (MAT_FABRIC membrane)", len(shells) - 1),
                          (5, "payload (rigid cylinder)", 1))
    area = d3plot_area(p, units=SI)
    assert area.parts == (1,) and "titled as canopy" in area.part_rule
    assert np.allclose(area.time_s, times, atol=1e-7)
    _within(area, np.array([exact, exact * math.cos(math.radians(30)), exact / 2,
                            exact / 4]))
    with_payload = d3plot_area(p, units=SI, parts=[1, 5])
    # the payload square sits inside the vent: it adds its full 0.04 m2 in state 1
    assert with_payload.area_m2[0] - area.area_m2[0] == pytest.approx(0.04, abs=2e-3)


def test_part_titles_when_there_is_no_user_numbering(tmp_path):
    xyz, shells, ring, exact = annulus_with_gap()
    p = W.d3plot(tmp_path / "d3plot", [xyz, xyz], shells, [0.0, 1.0], part_index=ring,
                 part_ids=(1, 2), titles=("disk", "band"), numbering=False)
    info = inspect_d3plot(p)
    assert [i for i, _, _ in info.parts] == [1, 2]
    _within(d3plot_area(p, units=SI), exact)
    only_disk = d3plot_area(p, units=SI, parts=["disk"])
    _within(only_disk, polygon_ring_area(0.1, 0.7, 64))
    assert only_disk.part_rule == "parts given by the user"
    with pytest.raises(ParameterError, match=r"Canopy part 'lines' is not a shell part.*"
                                             r"1 \(disk\), 2 \(band\)"):
        d3plot_area(p, units=SI, parts=["lines"])


def test_double_precision_keeps_small_features_far_from_the_origin(tmp_path):
    xyz, shells, exact = disk_with_vent(radius=0.01, vent=0.002)   # 2 cm canopy...
    far = xyz + np.array([2.0e5, 0.0, 0.0])                          # ...200 km away
    p = W.d3plot(tmp_path / "d3plot", [far, far], shells, [0.0, 1.0], double=True)
    assert inspect_d3plot(p).precision == "double"
    # float32 spacing at 2e5 m is 0.016 m: a single-precision file could not hold the disk
    _within(d3plot_area(p, units=SI), exact)


@pytest.mark.parametrize(("units", "l_m", "t_s"), [("t-mm-s", 1e-3, 1.0),
                                                    ("kg-mm-ms", 1e-3, 1e-3)])
def test_unit_conversion(tmp_path, units, l_m, t_s):
    xyz, shells, exact = disk_with_vent(radius=1360.0, vent=280.0)   # deck in mm
    p = W.d3plot(tmp_path / "d3plot", [xyz, xyz], shells, [0.0, 250.0])
    area = d3plot_area(p, units=UNIT_SYSTEMS[units])
    assert np.allclose(area.time_s, [0.0, 250.0 * t_s])
    _within(area, exact * l_m**2)


def test_deleted_shells_are_left_out(tmp_path):
    xyz, shells, ring, exact = annulus_with_gap()
    alive = np.ones((2, len(shells)))
    alive[1, ring == 1] = 0.0
    p = W.d3plot(tmp_path / "d3plot", [xyz, xyz], shells, [0.0, 1.0], part_index=ring,
                 part_ids=(1, 2), titles=("canopy disk", "canopy band"), alive=alive)
    area = d3plot_area(p, units=SI)
    _within(area, np.array([exact, polygon_ring_area(0.1, 0.7, 64)]))


def test_truncated_family_reads_complete_states_with_a_warning(tmp_path):
    xyz, shells, exact = disk_with_vent()
    p = W.d3plot(tmp_path / "d3plot", [xyz * (1 + 0.1 * k) for k in range(5)], shells,
                 [0.1 * k for k in range(5)])
    family = inspect_d3plot(p).files
    assert len(family) == 6                  # geometry file + one file per state
    last = family[-1]
    last.write_bytes(last.read_bytes()[:40])  # the run was killed while writing state 5
    notes: list[str] = []
    with pytest.warns(UserWarning, match=rf"truncated d3plot family: {last.name} ends "
                                         r"inside a state"):
        area = d3plot_area(p, units=SI, notes=notes)
    assert area.time_s.size == 4 and len(notes) == 1
    _within(area, exact * (1 + 0.1 * np.arange(4)) ** 2)


def test_not_a_d3plot(tmp_path):
    p = tmp_path / "d3plot"
    p.write_bytes(b"")
    with pytest.raises(ReadError, match=r"empty file \(0 bytes\)"):
        inspect_d3plot(p)
    p.write_text("*KEYWORD\n*END\n" * 200)
    with pytest.raises(ReadError, match=r"d3plot"):
        inspect_d3plot(p)


# --- real files -----------------------------------------------------------------------


def test_real_plate_area_matches_shapely(shared_fixtures):
    run = shared_fixtures / "scheckmate__test_fe_simulation/Element_Types/01_Shell/T1_NIP3"
    units = UNIT_SYSTEMS["kg-mm-ms"]          # the deck: kg, mm, ms (rho 7.8e-6, g 0.00981)
    info = inspect_d3plot(run / "d3plot")
    assert (info.n_states, info.n_nodes, info.n_shells) == (12, 124, 90)
    assert [f.name for f in info.files] == ["d3plot", "d3plot01", "d3plot02"]
    z = d3plot_area(run / "d3plot", units=units)
    x = d3plot_area(run / "d3plot", units=units, axis=(1, 0, 0))
    assert z.area_m2[0] == pytest.approx(300 * 30 * 1e-6, abs=z.error_bound_m2[0])
    # the last state against an independent exact union (shapely) of its triangles
    from parafsi._lasso import lasso_dyna

    d = lasso_dyna().D3plot(str(run / "d3plot"), buffered_reading=True, state_filter={11},
                            state_array_filter=["node_displacement"])
    xyz = d.arrays["node_displacement"][0].astype(float) * 1e-3
    tris, _ = shell_triangles(d.arrays["element_shell_node_indexes"])
    for area, cols in ((z, [0, 1]), (x, [1, 2])):
        exact = shapely.unary_union([shapely.Polygon(xyz[t][:, cols]) for t in tris]).area
        assert abs(area.area_m2[-1] - exact) <= area.error_bound_m2[-1]
    # the last state is written at the first cycle past ENDTIM = 10 ms (dt = 1.65e-3 ms)
    assert x.area_m2[0] == 0.0 and z.time_s[-1] == pytest.approx(10.0e-3, abs=1.7e-6)


@pytest.mark.parametrize(("path", "expect"), [
    (f"{LASSO}/simple_d3plot/d3plot", 1),
    (f"{LASSO}/d3plot_solid_int/d3plot", 22),
    (f"{LASSO}/order_d3plot/d3plot", 7),
    (f"{LASSO}/d3plot_beamip/d3plot", "no shell parts"),
    (f"{LASSO}/d3plot_node_temperature/d3plot", "no nodal coordinates"),
    ("ansys__example-data/result_files/d3plot/d3plot", "no shell parts"),
    ("ansys__example-data/result_files/d3plot_beam/d3plot", "no shell parts"),
    (f"{LASSO}/femzip/d3plot.fz", "unsupported compression"),
])
def test_real_d3plots_read_or_are_refused(shared_fixtures, path, expect):
    p = shared_fixtures / path
    if isinstance(expect, int):
        area = d3plot_area(p, units=SI)
        assert area.time_s.size == expect
        assert np.all(np.diff(area.time_s) > 0)       # numeric family order
        assert np.all(area.area_m2 >= 0) and np.all(np.isfinite(area.area_m2))
    else:
        with pytest.raises(ReadError, match=expect):
            d3plot_area(p, units=SI)


def test_order_d3plot_numeric_family(shared_fixtures):
    info = inspect_d3plot(shared_fixtures / f"{LASSO}/order_d3plot/d3plot")
    assert [f.name for f in info.files] == ["d3plot", "d3plot01", "d3plot02", "d3plot10",
                                            "d3plot11", "d3plot12", "d3plot22", "d3plot100"]
