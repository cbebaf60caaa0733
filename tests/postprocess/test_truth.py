"""Issue 'post-processing that tells the truth': each defect built in the real layout.

No real R13/R14 spcforc, elout, dbfsi or error log could be found (see the fixtures'
MANIFEST), so the files are written here in the layouts the issue quotes.
"""

from __future__ import annotations

import numpy as np
import pytest

from parafsi import ReadError
from parafsi.postprocess import read_ascii, read_status

from . import writers as W


def test_r14_spcforc_setid_is_not_a_fourth_force(tmp_path):
    lines = [*W.header(version="smp d R14.1"), " single point constraint forces", "",
             " output at time =   1.00000E-03",
             " node=       7 local x,y,z forces =   1.0000E+00  -2.0000E+00   3.0000E+00"
             "   setid=      2",
             "             force resultants   =   1.0000E+00  -2.0000E+00   3.0000E+00",
             " output at time =   2.00000E-03",
             " node=       7 local x,y,z forces =   2.0000E+00  -4.0000E+00   6.0000E+00"
             "   setid=      2",
             "             force resultants   =   2.0000E+00  -4.0000E+00   6.0000E+00"]
    h = read_ascii(W.write(tmp_path / "spcforc", lines))
    assert h.channel("x_force").column(7).tolist() == [1.0, 2.0]
    assert h.channel("z_force").column(7).tolist() == [3.0, 6.0]


def test_r13_elout_beam_seventh_column_mapped_by_title(tmp_path):
    lines = W.header()
    for k, t in enumerate((0.001, 0.002)):
        lines += ["", " r e s u l t a n t s   a n d   s t r e s s e s   f o r   t i m e  s t e p"
                      f"{10 * k:9d}   ( at time{W.e(t, 12)} )",
                  "", f" beam/truss # ={5:8d}      material #  =    4", "",
                  " resultants      axial    shear-s    shear-t    moment-s   moment-t"
                  "   torsion     pl eps",
                  "           " + "".join(W.e(v, 11, 3) for v in (10.0 * (k + 1), 1, 2, 3, 4,
                                                                 5, 0.01))]
    h = read_ascii(W.write(tmp_path / "elout", lines))
    assert h.channel("axial").column(5).tolist() == [10.0, 20.0]
    assert h.channel("torsion").column(5).tolist() == [5.0, 5.0]
    assert h.channel("plastic_strain").dimension == "dimensionless"


def test_glstat_energy_ratio_with_one_dot(tmp_path):
    lines = [*W.header()]
    for t in (0.0, 1.0):
        lines += [" dt of cycle      1 is controlled by shell       1 of part       1",
                  f" time...........................{W.e(t, 16)}",
                  f" kinetic energy.................{W.e(2.0, 16)}",
                  f" energy ratio w/o eroded energy.{W.e(0.98, 16)}"]
    h = read_ascii(W.write(tmp_path / "glstat", lines))
    assert h.channel("energy_ratio_wo_eroded").values.tolist() == [0.98, 0.98]


def test_every_error_is_kept_first_cause_first(tmp_path):
    W.messag(tmp_path / "messag", end="error", error_text=(
        " *** Error 10246 (KEY+246)", "     improperly formatted data reading *DEFINE_CURVE "
        "card. At line# 91", "", " *** Error 10053 (KEY+53)",
        "     Load curve id 100 is undefined", "",
        " *** Error 10001 (KEY+1)", "     input phase completed with 1 fatal errors"))
    st = read_status(tmp_path)
    assert st.status == "error"
    msg = st.message
    assert msg.index("Error 10246") < msg.index("Load curve id 100") < msg.index(
        "input phase completed")


def test_user_stop_is_reported_as_such(tmp_path):
    W.messag(tmp_path / "messag", end="error", endtim=1.0, last_t=0.4,
             error_text=(" *** termination due to sense switch: stop ***",))
    st = read_status(tmp_path)
    assert st.status == "incomplete"
    assert "stopped by the user" in st.message and "banner without" not in st.message


@pytest.mark.parametrize(("box", "version"), [
    (["     |  Version : smp d R13            |",
      "     |  Revision: R13.0-205-g8e93ee2   |"], "smp d R13 (revision R13.0-205-g8e93ee2)"),
    (["     |  Version : mpp d R16.1.1  Date: 01/01/2024     |"], "mpp d R16.1.1"),
])
def test_version_of_r13_and_later(tmp_path, box, version):
    W.messag(tmp_path / "messag", end="normal")
    text = (tmp_path / "messag").read_text().splitlines()
    (tmp_path / "messag").write_text("\n".join(box + text[1:]) + "\n")
    assert read_status(tmp_path).version == version




# --- d3plot part identity, names, family gaps ---------------------------------------------

def _three_parts():
    """Canopy disk (part 6 = ordinal 3 of 1, 2, 6), a band ring and a payload square."""
    from .meshes import annulus_with_gap

    xyz, shells, ring, exact = annulus_with_gap()
    sq = np.array([[-0.05, -0.05, -3.0], [0.05, -0.05, -3.0], [0.05, 0.05, -3.0],
                   [-0.05, 0.05, -3.0]])
    n = len(xyz)
    return (np.vstack([xyz, sq]), np.vstack([shells, [[n, n + 1, n + 2, n + 3]]]),
            np.concatenate([ring, [2]]), exact)


@pytest.mark.parametrize("title_ids", [(1, 2, 6), (1, 2, 3)])
def test_part_titles_by_value_or_by_ordinal(tmp_path, title_ids):
    from parafsi.postprocess import UNIT_SYSTEMS, d3plot_area, inspect_d3plot

    xyz, shells, pidx, exact = _three_parts()
    # user part ids 1, 2, 6; the title section numbers them by value or by ordinal
    p = W.d3plot(tmp_path / "d3plot", [xyz, xyz], shells, [0.0, 1.0], part_index=pidx,
                 part_ids=(1, 2, 6), titles=("disk", "band", "payload box"),
                 title_ids=title_ids)
    info = inspect_d3plot(p)
    assert [(i, t) for i, t, _ in info.parts] == [(1, "disk"), (2, "band"), (6, "payload box")]
    assert bool(info.notes) is (title_ids == (1, 2, 3))   # by position: said so
    area = d3plot_area(p, units=UNIT_SYSTEMS["kg-m-s"], warn=False)
    assert area.parts == (1, 2)
    assert np.all(np.abs(area.area_m2 - exact) <= area.error_bound_m2)


def test_uncertain_titles_are_said(tmp_path):
    from parafsi.postprocess import inspect_d3plot

    xyz, shells, pidx, _ = _three_parts()
    p = W.d3plot(tmp_path / "d3plot", [xyz, xyz], shells, [0.0, 1.0], part_index=pidx,
                 part_ids=(1, 2, 6), titles=("disk", "band", "payload"), title_ids=(1, 2, 9))
    info = inspect_d3plot(p)
    assert any("uncertain" in n for n in info.notes)
    assert [t for _, t, _ in info.parts] == ["disk", "band", ""]


@pytest.mark.parametrize(("title", "canopy"), [
    ("Left ventricle", False), ("repair patch", False), ("boxer", False),
    ("vent band", True), ("disk_1", True), ("band-gores", True), ("canopy gores", True),
    ("suspension lines", False), ("ALE air", False), ("fabric", True)])
def test_canopy_titles_match_words(title, canopy):
    from parafsi.postprocess._d3plot import CANOPY_TITLE, NOT_CANOPY_TITLE

    assert (bool(CANOPY_TITLE.search(title)) and not NOT_CANOPY_TITLE.search(title)) is canopy


def test_d3plot_under_another_base_name_and_family_gap(tmp_path):
    from parafsi.postprocess import read_run
    from parafsi.postprocess._run import detect_files

    from .meshes import disk_with_vent

    xyz, shells, _ = disk_with_vent(radius=1.0, vent=0.1)
    states = [xyz * s for s in np.linspace(0.2, 1.0, 30)]
    for name in ("iter3.d3plot", "result"):
        d = tmp_path / name.replace(".", "_")
        W.d3plot(d / name, states, shells, np.linspace(0, 0.3, 30), titles=("canopy",))
        assert [p.name for p in detect_files(d)["d3plot"]] == [name]
        run = read_run(d)
        assert run.has("projected_area_m2"), run.problems
    # a family with a member missing: d3plot, d3plot02 (no d3plot01)
    d = tmp_path / "gap"
    W.d3plot(d / "d3plot", states, shells, np.linspace(0, 0.3, 30), titles=("canopy",))
    members = sorted(p.name for p in d.iterdir())
    assert len(members) >= 3, members
    (d / members[1]).unlink()
    with pytest.warns(UserWarning, match="not contiguous"):
        run = read_run(d)
    assert any("not contiguous" in n and members[1] in n for n in run.notes)


def test_unread_files_are_listed(tmp_path):
    from parafsi.postprocess import read_run

    W.messag(tmp_path / "messag", end="normal")
    (tmp_path / "deforc").write_text(" nothing\n")
    (tmp_path / "mystery_database").write_bytes(b"\x08\x04\x08\x01\x08" + b"\0" * 300)
    run = read_run(tmp_path)
    note = next(n for n in run.notes if "not read by parafsi" in n)
    assert "mystery_database (LSDA)" in note


# --- forces in a local frame --------------------------------------------------------------

def test_local_frame_secforc_gives_the_magnitude_only(tmp_path):
    from parafsi.postprocess import read_run

    t = np.linspace(0.0, 0.1, 11)
    n = t.size
    # the section's components in the payload's rotating frame: the deck -Z force appears
    # along the body's +x; its magnitude is frame independent
    f = np.column_stack([np.linspace(0, 100, n), np.zeros(n), np.zeros(n)])
    sec = {1: {"f": f, "m": np.zeros((n, 3)), "c": np.zeros((n, 3)), "area": np.ones(n)}}
    path = W.secforc(tmp_path / "secforc", t, sec, titles={1: "riser cut"})
    text = path.read_text().replace("global system   ", "rb ID =      5  ")
    path.write_text(text)
    W.messag(tmp_path / "messag", end="normal", endtim=0.1, last_t=0.1)
    run = read_run(tmp_path, unit_system="kg-m-s")
    assert "local frame of rigid body 5" in run.force_source
    assert "canopy_force_z_n" not in run.series
    assert np.allclose(run.get("opening_force_n").values, f[:, 0])
    assert any("magnitudes only" in m for m in run.missing)


# --- channel dimensions, empty databases, dbfsi without titles ------------------------------

def test_every_channel_has_a_dimension_or_the_model_units_flag(tmp_path):
    from parafsi.postprocess import UNIT_SYSTEMS

    lines = W.header() + W.legend({1: "canopy"})
    for t in (0.0, 1.0):
        lines += ["", f" time ={W.e(t, 13, 4)}",
                  f" mat.#={1:5d}             inten={W.e(5.0, 13, 4)}     kinen="
                  f"{W.e(7.0, 13, 4)}",
                  f" total_kinetic_energy={W.e(7.0, 13, 4)}     xyzzy={W.e(3.0, 13, 4)}"]
    h = read_ascii(W.write(tmp_path / "matsum", lines))
    si = h.to_si(UNIT_SYSTEMS["g-mm-ms"])
    ke = si.channel("kinetic_energy").column(1)
    assert np.allclose(si.channel("total_kinetic_energy").column(1), ke)   # both converted
    assert ke[0] == pytest.approx(7.0e-3)
    raw = si.channel("xyzzy")
    assert raw.model_units and raw.column(1)[0] == 3.0
    assert si.meta["model_units_channels"] == ["xyzzy"]
    assert not si.channel("kinetic_energy").model_units


@pytest.mark.parametrize(("name", "dim"), [
    ("total_kinetic_energy", "energy"), ("ICV_Volume", "volume"), ("ICV_Pressure", "pressure"),
    ("ICVI_Area", "area"), ("axial_force", "force"), ("x_moment", "moment"),
    ("energy_ratio", "dimensionless"), ("rx_displacement", "angle"), ("sig_xx", "pressure"),
    ("mass_flow_rate_in", "mass_rate"), ("ICVI_flow_rate", "unknown"), ("values", "unknown")])
def test_dimension_table(name, dim):
    from parafsi.postprocess._channels import dimension_of

    assert dimension_of(name) == dim


def test_real_binout_channels_have_dimensions(shared_fixtures):
    from parafsi.postprocess import read_binout

    for rel in ("scheckmate__test_fe_simulation/binout",
                "ansys__example-data/result_files/binout/binout_glstat"):
        for name, h in read_binout(shared_fixtures / rel).items():
            unknown = {n for n, c in h.channels.items() if c.dimension == "unknown"}
            # curve values and solid yield flags have no dimension parafsi can know
            assert unknown <= {"values", "yield"}, (name, unknown)


def test_header_only_database_is_a_note_and_dbfsi_without_titles_is_said(tmp_path):
    from parafsi.postprocess import read_run

    t = np.linspace(0.0, 0.1, 11)
    W.spcforc(tmp_path / "spcforc", t, {7: np.column_stack([np.zeros(11), np.zeros(11),
                                                             -np.linspace(0, 9, 11)])})
    W.write(tmp_path / "jntforc", W.header())
    rows = [f"{1:10d}" + "".join(W.e(v, 14, 4) for v in (1.0, 0.0, 0.0, 5.0, 0.0))
            for _ in t]
    W.write(tmp_path / "dbfsi", ["     Fluid-structure interaction output",
                                 "     Number of surfaces:         1", "", *rows])
    W.messag(tmp_path / "messag", end="normal", endtim=0.1, last_t=0.1)
    run = read_run(tmp_path, unit_system="kg-m-s")
    assert not any("jntforc" in p for p in run.problems)
    assert any("jntforc holds only its header" in n for n in run.notes)
    assert any("column-title" in p for p in run.problems)
    assert any("dbfsi present but not readable" in n and "spcforc" in n for n in run.notes)
    assert run.force_source.startswith("spcforc")


# --- more databases -----------------------------------------------------------------------
# None of the shared fixtures holds these databases in ASCII. The layouts are those of LSTC's
# binout-to-ASCII converter l2a.c (the 2002 source and revision 93473, both public; the
# widths are its C formats) and, for sleout, of a solver-written R16 file (a public crimping
# run whose results carry no licence: its structure is written here, not its data). The
# one real file copied is a BSD-3-Clause R6.1.2 MPP binout with a swforc branch.

T3 = np.array([0.0, 1.0, 2.0])


def _bag(scale=1.0):
    base = dict(v=1e6, p=1e-4, ie=5.0, din=0.1, den=1.2e-9, dout=0.05, tm=1e-3, gt=300.0,
                sa=2e4, r=10.0, doutp=0.02, doutv=0.03)
    return {c: v * scale * np.array([1.0, 2.0, 3.0]) for c, v in base.items()}


@pytest.mark.parametrize("outp", [True, False], ids=["l2a-93473", "l2a-2002"])
def test_abstat_converter_layouts_material_lines_and_units(tmp_path, outp):
    from parafsi.postprocess import UNIT_SYSTEMS

    mats = {1: [(7, np.array([5.0, 4.0, 3.0]), np.array([0.0, 1.0, 2.0])),
                (8, np.ones(3), np.zeros(3))]}
    path = W.abstat(tmp_path / "abstat", T3, {1: _bag(), 2: _bag(2.0)},
                    materials=mats if outp else None, outp=outp,
                    titles={1: "canopy", 2: "bag two"})
    h = read_ascii(path, warn=False)
    assert h.legend == {1: "canopy", 2: "bag two"}
    assert h.channel("volume").column(2).tolist() == [2e6, 4e6, 6e6]
    si = h.to_si(UNIT_SYSTEMS["t-mm-s"])
    assert si.channel("volume").column(1) == pytest.approx([1e-3, 2e-3, 3e-3])   # mm3 -> m3
    assert si.channel("pressure").column(1) == pytest.approx([100.0, 200.0, 300.0])  # MPa
    assert si.channel("total_mass").column(1) == pytest.approx([1.0, 2.0, 3.0])    # t -> kg
    assert si.channel("dm_dt_in").column(1) == pytest.approx([100.0, 200.0, 300.0])  # t/s
    assert si.channel("surface_area").column(1) == pytest.approx([0.02, 0.04, 0.06])
    assert si.channel("gas_temp").column(1) == pytest.approx([300.0, 600.0, 900.0])
    assert not any(c.model_units for c in si.channels.values())
    if outp:
        assert si.channel("dm_dt_outv").column(2) == pytest.approx([60.0, 120.0, 180.0])
        # "Material I.D.=  7  Unblocked  Area = ...    Blocked  Area= ..." belong to material 7
        assert h.channel("unblocked_area").column(7).tolist() == [5.0, 4.0, 3.0]
        assert si.channel("blocked_area").column(7) == pytest.approx([0.0, 1e-6, 2e-6])
        assert h.channel("blocked_area").ids.tolist() == [7, 8]
    else:
        assert "dm_dt_outp" not in h.channels and "unblocked_area" not in h.channels


def test_abstat_material_line_with_an_unknown_pair_keeps_it_in_model_units(tmp_path):
    from parafsi.postprocess import UNIT_SYSTEMS

    # a "Leakage =" pair after the areas (met in a public reader's sample, not in LSTC's
    # converter): read, but its dimension is unknown, so it is never labelled SI
    path = W.abstat(tmp_path / "abstat", T3, {1: _bag()},
                    materials={1: [(7, np.ones(3), np.zeros(3))]})
    path.write_text(path.read_text().replace(
        "Blocked  Area=  0.0000E+00", "Blocked  Area=  0.0000E+00    Leakage      =  2.5E-01"))
    si = read_ascii(path).to_si(UNIT_SYSTEMS["t-mm-s"])
    assert si.channel("leakage").column(7).tolist() == [0.25] * 3
    assert si.channel("leakage").model_units
    assert si.channel("unblocked_area").column(7) == pytest.approx([1e-6] * 3)


def test_binout_abstat_material_areas_take_the_material_ids():
    from parafsi.postprocess import _binout

    data = {"time": np.array([0.0, 1.0]), "ids": np.array([1]), "mat_ids": np.array([7, 8]),
            "mat_counts": np.array([2]), "volume": np.array([[1.0], [2.0]]),
            "blocked_area": np.array([[0.0, 1.0], [0.5, 1.0]]),
            "unblocked_area": np.array([[3.0, 2.0], [2.5, 2.0]])}

    class Fake:
        """The lasso Binout calls _read_branch makes, on an abstat branch (2 materials)."""

        def read(self, *path):
            return list(data) if len(path) == 1 else data[path[1]]

    (_, h), = _binout._read_branch(Fake(), ("abstat",), None)
    assert h.channel("volume").column(1).tolist() == [1.0, 2.0]
    assert h.channel("unblocked_area").ids.tolist() == [7, 8]
    assert h.channel("blocked_area").column(7).tolist() == [0.0, 0.5]
    assert h.channel("blocked_area").dimension == "area"
    assert "mat_counts" not in h.channels


def test_abstat_material_line_without_values_is_refused(tmp_path):
    path = W.abstat(tmp_path / "abstat", T3, {1: _bag()},
                    materials={1: [(7, np.ones(3), np.ones(3))]})
    text = path.read_text().splitlines()
    k = next(i for i, ln in enumerate(text) if "Material I.D." in ln)
    text[k] = "   Material I.D.=       7  Unblocked  Area"
    path.write_text("\n".join(text) + "\n")
    with pytest.raises(ReadError, match=r"line \d+: no 'label = value' pair"):
        read_ascii(path, warn=False)


def test_sleout_r16_solver_layout(tmp_path):
    e = {1: (np.zeros(3), np.zeros(3), np.zeros(3)),
         2: (np.array([0.0, -1.504e-3, -0.1449]), np.array([0.0, 2.2e-3, 0.225]),
             np.array([0.0, 6.964e-4, 7.963e-2]))}
    path = W.sleout(tmp_path / "sleout", T3, e, titles={1: "FERRULE", 2: "PUNCH"})
    lines = path.read_text().splitlines()
    # the R16 row: id, surfa, surfb (E13.4 with a leading zero), 28 blanks, frictional
    assert "         2  -0.1504E-02   0.2200E-02" + " " * 31 + "0.6964E-03" in lines
    h = read_ascii(path)
    assert h.version.startswith("ls-dyna smp d R16")
    assert h.legend[2] == "PUNCH"
    assert h.channel("surfa_energy").column(2).tolist() == [0.0, -1.504e-3, -0.1449]
    assert h.channel("frictional_energy").column(2).tolist() == [0.0, 6.964e-4, 7.963e-2]
    assert h.channel("total_surfb_energy").values.tolist() == [0.0, 2.2e-3, 0.225]
    assert h.channel("total_frictional_energy").values.tolist() == [0.0, 6.964e-4, 7.963e-2]
    assert h.channel("total_energy").values == pytest.approx([0.0, 6.96e-4, 0.0801])
    assert h.channel("cycle").values.tolist() == [1.0, 101.0, 201.0]
    assert all(c.dimension == "energy" for n, c in h.channels.items() if n != "cycle")


def test_sleout_2002_converter_layout_single_sided_row(tmp_path):
    e = {3: (np.array([1.0, 2.0, 3.0]), np.zeros(3), np.zeros(3)),
         4: (np.array([4.0, 4.0, 4.0]), np.array([5.0, 6.0, 7.0]), np.zeros(3))}
    path = W.sleout(tmp_path / "sleout", T3, e, layout="l2a2002", single_sided=(3,))
    assert "frictional" not in path.read_text()
    h = read_ascii(path)
    assert h.channel("surfa_energy").column(3).tolist() == [1.0, 2.0, 3.0]
    assert h.channel("surfb_energy").ids.tolist() == [4]     # single-sided 3: no surfb value
    assert h.channel("surfb_energy").column(4).tolist() == [5.0, 6.0, 7.0]
    assert h.channel("total_surfb_energy").values.tolist() == [5.0, 6.0, 7.0]   # "mastr"
    assert "frictional_energy" not in h.channels


def _welds():
    return {52890: dict(axial=np.array([0.0, 0.5, -0.9]), shear=np.array([0.0, 1.0, 2.49]),
                        length=np.full(3, 2.5), rmom=np.array([0.0, 3.0, 6.23]),
                        failure=np.zeros(3)),
            52891: dict(axial=np.array([0.0, 0.1, 0.0]), shear=np.array([0.0, 0.2, 0.0]),
                        length=np.full(3, 2.5), rmom=np.zeros(3),
                        failure=np.array([0.0, 0.0, 1.0]), ftime=np.array([0.0, 0.0, 1.5]))}


@pytest.mark.parametrize("layout", ["l2a", "l2a2002"])
def test_swforc_converter_layouts_ids_failure_and_blank_fields(tmp_path, layout):
    path = W.swforc(tmp_path / "swforc", T3, _welds(), layout=layout)
    h = read_ascii(path)
    # the entity is the id after "ID", not the ordinal the row starts with
    assert h.channel("axial_force").ids.tolist() == [52890, 52891]
    assert h.channel("shear_force").column(52890).tolist() == [0.0, 1.0, 2.49]
    assert h.channel("failure").column(52891).tolist() == [0.0, 0.0, 1.0]
    assert h.channel("failure_time").column(52891).tolist() == [0.0, 0.0, 1.5]
    assert h.channel("length").column(52890).tolist() == [2.5, 2.5, 2.5]
    assert np.isnan(h.channel("length").column(52891)[2])        # failed: not printed
    assert h.channel("length").dimension == "length"
    if layout == "l2a":
        assert h.channel("resultant_moment").column(52890).tolist() == [0.0, 3.0, 6.23]
        assert h.channel("resultant_moment").dimension == "moment"
    else:
        assert "resultant_moment" not in h.channels


@pytest.mark.parametrize("field", ["0.00+00", " 0.4500", "4.50-01"])
def test_swforc_failure_field_forms(tmp_path, field):
    # l2a prints a non-failed weld's failure value in 7 characters (tochar2: the exponent may
    # lose its E and a digit) and a solid's as %8.4f
    path = W.swforc(tmp_path / "swforc", T3, _welds())
    path.write_text(path.read_text().replace("  0.0E+00    spotweld beam  ID      52890",
                                             f"  {field}    spotweld beam  ID      52890"))
    h = read_ascii(path, warn=False)
    assert h.channel("failure").column(52890) == pytest.approx(
        [0.45 if field.strip() != "0.00+00" else 0.0] * 3)
    assert h.channel("length").column(52890).tolist() == [2.5] * 3


def test_swforc_value_under_no_title_is_refused(tmp_path):
    path = W.swforc(tmp_path / "swforc", T3, _welds())
    text = path.read_text().replace("  2.50000E+00  0.00000E+00\n",
                                    "  2.50000E+00  0.00000E+00" + " " * 30 + "1.0E+00\n", 1)
    path.write_text(text)
    with pytest.raises(ReadError, match="under no title"):
        read_ascii(path)


def test_swforc_real_r6_binout_matches_ascii_names(shared_fixtures):
    from parafsi.postprocess import UNIT_SYSTEMS
    from parafsi.postprocess._binout import read_binout

    h = read_binout(shared_fixtures / "qd-cae__qd-cae-python/test/binout")["swforc"]
    assert h.version == "mpp d R6.1.2"
    assert h.time.size == 321 and h.time[-1] == pytest.approx(32.0, abs=1e-3)
    # the binout variables carry the ASCII reader's channel names (torsion: solids only)
    assert {"axial_force", "shear_force", "failure", "failure_time", "length",
            "resultant_moment"} <= set(h.channels)
    ax = h.channel("axial_force")
    assert ax.ids.tolist() == list(range(52890, 52916))        # 26 constraint welds
    assert ax.dimension == "force" and h.channel("resultant_moment").dimension == "moment"
    si = h.to_si(UNIT_SYSTEMS["kg-mm-ms"])                     # kN -> N, kN*mm -> N*m
    assert si.channel("axial_force").values.max() == pytest.approx(
        1e3 * ax.values.max(), rel=1e-12)
    assert si.channel("resultant_moment").values.max() == pytest.approx(
        h.channel("resultant_moment").values.max(), rel=1e-12)
    assert not any(c.model_units for c in si.channels.values())


def test_swforc_ascii_of_the_real_r6_binout_reads_back_equal(tmp_path, shared_fixtures):
    """A second formulation: the real binout's values, printed in the converter's layout for
    constraint welds (type 0: the length only when > 0), read back by the ASCII reader."""
    from parafsi.postprocess._binout import read_binout

    b = read_binout(shared_fixtures / "qd-cae__qd-cae-python/test/binout")["swforc"]
    ids = b.channel("axial_force").ids.tolist()
    welds = {wid: {"axial": b.channel("axial_force").column(wid),
                   "shear": b.channel("shear_force").column(wid),
                   "length": b.channel("length").column(wid),
                   "rmom": b.channel("resultant_moment").column(wid),
                   "failure": b.channel("failure").column(wid)} for wid in ids}
    path = W.swforc(tmp_path / "swforc", b.time, welds, kind="constraint/weld  ID ")
    a = read_ascii(path)
    assert a.time == pytest.approx(b.time, rel=1e-5, abs=1e-12)      # E13.5 print
    for name in ("axial_force", "shear_force", "resultant_moment"):
        assert a.channel(name).ids.tolist() == ids
        assert a.channel(name).values == pytest.approx(b.channel(name).values, rel=1e-5,
                                                       abs=1e-12)
    printed = b.channel("length").values > 0.0
    assert a.channel("length").values[printed] == pytest.approx(
        b.channel("length").values[printed], rel=1e-5)
    assert np.isnan(a.channel("length").values[~printed]).all()     # not printed by l2a
    assert printed.any() and (~printed).any()


def test_deforc_translational_and_rotational_springs(tmp_path):
    f = np.array([[0.0, 0.0, -1.0], [0.0, 0.0, -2.0], [0.0, 0.0, -3.0]])
    path = W.deforc(tmp_path / "deforc", T3, {101: (f, np.array([0.0, 0.1, 0.2])),
                                              102: (np.tile([1.0, 0.0, 0.0], (3, 1)),
                                                    np.array([0.0, 0.01, 0.02]))},
                    rotational=(102,))
    h = read_ascii(path)
    assert h.legend == {101: "spring 101", 102: "spring 102"}
    assert h.channel("resultant_force").column(101).tolist() == [1.0, 2.0, 3.0]
    assert h.channel("displacement").column(101).tolist() == [0.0, 0.1, 0.2]
    assert h.channel("displacement").dimension == "length"
    assert h.channel("x_moment").column(102).tolist() == [1.0, 1.0, 1.0]
    assert h.channel("rotation").dimension == "angle"
    assert h.channel("x_force").ids.tolist() == [101]          # moments are not forces


def test_ncforc_interfaces_sides_and_coordinate_rows(tmp_path):
    def q(a):
        return np.column_stack([a] * 7) * np.arange(1, 8)

    path = W.ncforc(tmp_path / "ncforc", T3, {(1, "slave"): {5: q(T3 + 1), 6: q(T3 + 2)},
                                              (1, "master"): {5: q(-T3)},
                                              (2, "slave"): {5: q(np.full(3, 9.0))}})
    h = read_ascii(path)
    assert h.channel("i1_surfa_z_force").column(6).tolist() == [6.0, 9.0, 12.0]
    assert h.channel("i1_surfa_pressure").column(5).tolist() == [4.0, 8.0, 12.0]
    assert h.channel("i1_surfa_x_coordinate").column(5).tolist() == [5.0, 10.0, 15.0]
    assert h.channel("i1_surfb_x_force").column(5).tolist() == [0.0, -1.0, -2.0]
    # node 5 is in both interfaces: its values stay apart
    assert h.channel("i2_surfa_x_force").column(5).tolist() == [9.0, 9.0, 9.0]
    assert h.channel("i1_surfb_pressure").dimension == "pressure"
    assert h.channel("i2_surfa_z_coordinate").dimension == "length"


def test_bndout_sections_setid_rigid_bodies_and_totals(tmp_path):
    path = W.bndout(tmp_path / "bndout", T3, discrete={21: np.tile([1.0, -3.0, 2.0], (3, 1))},
                    velocity={11: np.tile([0.0, 0.0, -50.0], (3, 1)) * T3[:, None]},
                    bodies={5: (np.tile([2.0, 0.0, 9.0], (3, 1)),
                                np.tile([0.0, 3.0, 0.0], (3, 1)))}, setids={11: 901})
    h = read_ascii(path)
    assert h.time.tolist() == [0.0, 1.0, 2.0]                  # one record per time
    assert h.channel("discrete_y_force").column(21).tolist() == [-3.0, -3.0, -3.0]
    assert h.channel("velocity_z_force").column(11).tolist() == [0.0, -50.0, -100.0]
    assert h.channel("velocity_setid").column(11).tolist() == [901.0] * 3
    assert h.channel("velocity_setid").dimension == "count"
    assert h.channel("velocity_rb_z_force").column(5).tolist() == [9.0] * 3
    assert h.channel("velocity_rb_y_moment").column(5).tolist() == [3.0] * 3
    # each section keeps its own totals
    assert h.channel("discrete_y_total").values.tolist() == [-3.0] * 3
    assert h.channel("velocity_z_total").values.tolist() == [9.0, -41.0, -91.0]
    # solver files print a set id on rigid-body lines too (read like the nodes' one)
    text = path.read_text().replace("   energy=   0.0000E+00\n             xmoment",
                                    "   energy=   0.0000E+00   setid =      77\n"
                                    "             xmoment")
    (tmp_path / "b2").mkdir()
    h = read_ascii(W.write(tmp_path / "b2" / "bndout", text.splitlines()))
    assert h.channel("velocity_rb_setid").column(5).tolist() == [77.0] * 3
    assert h.channel("velocity_rb_z_force").column(5).tolist() == [9.0] * 3


def _cut_runs(tmp_path):
    f = np.tile([1.0, 2.0, 3.0], (3, 1))
    return {
        "abstat": lambda p: W.abstat(p, T3, {1: _bag()}),
        "sleout": lambda p: W.sleout(p, T3, {1: (np.ones(3), np.ones(3), np.ones(3))}),
        "swforc": lambda p: W.swforc(p, T3, _welds()),
        "deforc": lambda p: W.deforc(p, T3, {1: (f, np.ones(3))}),
        "ncforc": lambda p: W.ncforc(p, T3, {(1, "slave"): {5: np.ones((3, 7))}}),
        "bndout": lambda p: W.bndout(p, T3, velocity={11: f}),
    }


@pytest.mark.parametrize("name", ["abstat", "sleout", "swforc", "deforc", "ncforc",
                                  "bndout"])
def test_new_databases_cut_last_line_drops_the_last_record(tmp_path, name):
    path = _cut_runs(tmp_path)[name](tmp_path / name)
    lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    # a killed run: the last line stops inside its second-last field
    lines[-1] = lines[-1][: len(lines[-1]) - 20]
    path.write_text("\n".join(lines) + "\n")
    notes: list[str] = []
    h = read_ascii(path, notes=notes, warn=False)
    assert h.time.tolist() == [0.0, 1.0]
    assert any("incomplete" in n and name in n for n in notes)


def test_new_databases_are_read_in_a_run(tmp_path):
    from parafsi.postprocess import read_run

    W.swforc(tmp_path / "swforc", T3, _welds())
    W.sleout(tmp_path / "sleout", T3, {1: (np.ones(3), np.ones(3), np.zeros(3))})
    W.messag(tmp_path / "messag", end="normal")
    run = read_run(tmp_path, unit_system="kg-mm-ms")
    assert run.histories["swforc"].channel("shear_force").column(52890)[1] == \
        pytest.approx(1e3)                                       # kN -> N
    assert run.histories["sleout"].channel("surfa_energy").column(1)[0] == \
        pytest.approx(1.0)                                       # kN*mm = J
    assert not any("not read by parafsi" in n for n in run.notes)


def test_binout_branches_of_the_new_databases_get_dimensions():
    from parafsi.postprocess._binout import _ID_VARS, _RENAME, _dims

    ab = _dims("abstat")
    # l2a reads these binout names for abstat (revision 93473)
    assert (ab["volume"], ab["pressure"], ab["dm_dt_in"], ab["gas_temp"], ab["surface_area"],
            ab["dm_dt_outp"], ab["blocked_area"]) == (
        "volume", "pressure", "mass_rate", "temperature", "area", "mass_rate", "area")
    assert _ID_VARS["abstat"]["unblocked_area"] == "mat_ids"
    sl = _dims("sleout")
    assert sl[_RENAME["sleout"]["slave"]] == "energy"
    assert sl[_RENAME["sleout"]["total_friction"]] == "energy"
    assert _dims("swforc")[_RENAME["swforc"]["axial"]] == "force"
    assert _dims("ncforc/master_00001")[_RENAME["ncforc"]["x"]] == "length"
    assert _dims("bndout/velocity/nodes")[_RENAME["bndout"]["zforce"]] == "force"
    assert _dims("deforc")["rotation"] == "angle"


def test_binout_deforc_rotational_elements_split_by_irot():
    from parafsi.postprocess import _binout

    data = {"time": np.array([0.0, 1.0]), "ids": np.array([1, 2]), "irot": np.array([0, 1]),
            "x_force": np.array([[1.0, 7.0], [2.0, 8.0]]),
            "displacement": np.array([[0.1, 0.5], [0.2, 0.6]])}

    class Fake:
        """The lasso Binout calls _read_branch makes, on a deforc branch (irot: 0, 1)."""

        def read(self, *path):
            return list(data) if len(path) == 1 else data[path[1]]

    (_, h), = _binout._read_branch(Fake(), ("deforc",), None)
    assert h.channel("x_force").column(1).tolist() == [1.0, 2.0]
    assert h.channel("x_moment").column(2).tolist() == [7.0, 8.0]
    assert h.channel("x_moment").dimension == "moment"
    assert h.channel("rotation").column(2).tolist() == [0.5, 0.6]
    assert h.channel("rotation").dimension == "angle"


def test_local_frame_secforc_turned_with_rbdout_axes(tmp_path):
    from parafsi.postprocess import read_run

    t = np.linspace(0.0, 0.1, 11)
    n = t.size
    ang = np.linspace(0.0, 0.6, n)                     # the payload swings about y
    rot = np.array([[[np.cos(a), 0, -np.sin(a)], [0, 1, 0], [np.sin(a), 0, np.cos(a)]]
                    for a in ang])                     # rows: local axes in deck coords
    f_deck = np.column_stack([np.zeros(n), np.zeros(n), np.linspace(10, 100, n)])
    f_local = np.einsum("tij,tj->ti", rot, f_deck)
    sec = {1: {"f": f_local, "m": np.zeros((n, 3)), "c": np.zeros((n, 3)),
               "area": np.ones(n)}}
    path = W.secforc(tmp_path / "secforc", t, sec, titles={1: "riser cut"})
    path.write_text(path.read_text().replace("global system   ", "rb ID =      5  "))
    z6 = np.zeros((n, 6))
    W.rbdout(tmp_path / "rbdout", t, {5: {"x": np.zeros((n, 3)), "d": z6, "v": z6, "a": z6,
                                          "R": rot}})
    W.messag(tmp_path / "messag", end="normal", endtim=0.1, last_t=0.1)
    run = read_run(tmp_path, unit_system="kg-m-s")
    assert "turned into the deck frame" in run.force_source
    got = np.column_stack([run.get(f"canopy_force_{c}_n").values for c in "xyz"])
    # 5 printed digits of the cosines and forces
    assert np.allclose(got, f_deck, atol=2e-3 * 100)
