"""Issue 'post-processing that tells the truth': each defect built in the real layout.

No real R13/R14 spcforc, elout, dbfsi or error log could be found (see the fixtures'
MANIFEST), so the files are written here in the layouts the issue quotes.
"""

from __future__ import annotations

import numpy as np
import pytest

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
# None of the shared fixtures holds abstat, slefsi, sleout, swforc, bndout, deforc or ncforc
# (see their MANIFEST): the files are written here in the converter's look (header, column
# titles, E-format fields that may touch) and read back; the fixtures still read as before
# (test_ascii, test_d3plot, test_run).

def _rows_file(path, titles, rows, *, banner=None):
    lines = [*W.header(), titles]
    for k, r in enumerate(rows):
        if banner is not None:
            lines.append(banner(k))
        lines.append(r)
    return W.write(path, lines)


def test_abstat_with_material_lines_and_units(tmp_path):
    from parafsi.postprocess import UNIT_SYSTEMS

    titles = ("      time     airbag/cv #      volume       pressure   internal energy"
              "    dm/dt in      density     dm/dt out    total mass     gas temp."
              "   surface area    reaction")
    lines = [*W.header(version="smp d R14.1"), " airbag statistics", "", titles]
    for k, t in enumerate((0.0, 1.0, 2.0)):
        vals = (t, 1, 1e6 * (k + 1), 1e-4 * (k + 1), 5.0, 0.1, 1.2e-9, 0.05, 1e-3 * (k + 1),
                300.0 + k, 2e4, 10.0)
        lines.append(W.e(t, 12) + f"{1:8d}" + "".join(W.e(v, 15, 5) for v in vals[2:]))
        lines.append(f"   Material I.D. = {7:5d}" + "".join(W.e(v, 15, 5) for v in (
            0.5e-3 * (k + 1), 0.05)))
        lines.append(titles)
    lines = lines[:-1]
    # the material rows name their own columns
    text = "\n".join(lines).replace(
        "   Material I.D. =", "      total mass     dm/dt in\n   Material I.D. =")
    path = tmp_path / "abstat"
    path.write_text(text + "\n")
    h = read_ascii(path, warn=False)
    si = h.to_si(UNIT_SYSTEMS["t-mm-s"])
    assert si.channel("volume").column(1) == pytest.approx([1e-3, 2e-3, 3e-3])   # mm3 -> m3
    assert si.channel("pressure").column(1) == pytest.approx([100.0, 200.0, 300.0])  # MPa
    assert si.channel("total_mass").column(1) == pytest.approx([1.0, 2.0, 3.0])   # t -> kg
    assert si.channel("gas_temp").column(1) == pytest.approx([300.0, 301.0, 302.0])
    assert si.channel("material_total_mass").column(7) == pytest.approx([0.5, 1.0, 1.5])
    assert not any(c.model_units for c in si.channels.values())


def test_sleout_slefsi_summary_rows(tmp_path):
    for name, a, b in (("sleout", "slave", "master"), ("slefsi", "structure", "fluid")):
        lines = [*W.header()]
        for k, t in enumerate((0.0, 1e-3)):
            lines += [f" time = {W.e(t, 12)}",
                      f"    contact #       {a:>10s}      {b:>10s}     frictional"
                      if name == "sleout" else
                      f"    coupling #      {a:>10s}      {b:>10s}      total energy",
                      f"{3:12d}" + "".join(W.e(v, 13, 4) for v in (1.0 + k, 2.0, 3.0)),
                      f"{4:12d}" + "".join(W.e(v, 13, 4) for v in (4.0, 5.0 + k, 6.0)),
                      " summary    " + "".join(W.e(v, 13, 4) for v in (5.0 + k, 7.0 + k,
                                                                       9.0))]
        h = read_ascii(W.write(tmp_path / name, lines))
        first = "surfa_energy" if name == "sleout" else "structure_energy"
        assert h.channel(first).column(3).tolist() == [1.0, 2.0]
        assert h.channel(f"total_{first}").values.tolist() == [5.0, 6.0]
        assert h.time.tolist() == [0.0, 1e-3]
        assert all(c.dimension == "energy" for c in h.channels.values())


def test_swforc_deforc_ncforc(tmp_path):
    sw = _rows_file(tmp_path / "swforc",
                    "      time     constraint #     axial       shear     failure",
                    [W.e(t, 12) + f"{11:8d}" + "".join(W.e(v, 12, 4) for v in (
                        100.0 * t, -5.0, 0.0)) for t in (0.0, 1.0)])
    h = read_ascii(sw)
    assert h.channel("axial_force").column(11).tolist() == [0.0, 100.0]
    assert h.channel("shear_force").dimension == "force"
    de = tmp_path / "deforc"
    lines = [*W.header()]
    for t in (0.0, 0.5):
        lines += [f" d i s c r e t e   e l e m e n t   f o r c e s   at time {W.e(t, 12)}",
                  "   element       x-force     y-force     z-force   resultant force",
                  f"{21:10d}" + "".join(W.e(v, 12, 4) for v in (0.0, 0.0, -10.0 * (1 + t),
                                                                10.0 * (1 + t)))]
    h = read_ascii(W.write(de, lines))
    assert h.channel("resultant_force").column(21).tolist() == [10.0, 15.0]
    nc = tmp_path / "ncforc"
    lines = [*W.header()]
    for t in (0.0, 0.5):
        for side in ("slave", "master"):
            lines += [f" contact interface   1 {side} side   time= {W.e(t, 12)}",
                      "      node       x-force     y-force     z-force    pressure",
                      f"{5:10d}" + "".join(W.e(v, 12, 4) for v in (1.0, 2.0, 3.0 + t,
                                                                   0.5))]
    h = read_ascii(W.write(nc, lines))
    assert h.channel("surfa_z_force").column(5).tolist() == [3.0, 3.5]
    assert h.channel("surfb_pressure").dimension == "pressure"


def test_bndout_nodes_and_rigid_bodies(tmp_path):
    lines = [*W.header()]
    for k, t in enumerate((0.0, 1.0)):
        lines += ["", f" n o d a l   f o r c e/e n e r g y    o u t p u t  t={W.e(t, 9, 3)}",
                  "", " velocity boundary condition forces/energy",
                  f" nd#{7:8d}  xforce={W.e(1.0, 13, 4)}   yforce={W.e(0.0, 13, 4)}  zforce="
                  f"{W.e(-50.0 * (k + 1), 13, 4)}   energy={W.e(0.0, 13, 4)}",
                  f" mat#{5:7d}  xforce={W.e(2.0, 13, 4)}   yforce={W.e(0.0, 13, 4)}  zforce="
                  f"{W.e(9.0, 13, 4)}   energy={W.e(0.0, 13, 4)}",
                  f"              xmoment={W.e(0.0, 13, 4)}  ymoment={W.e(3.0, 13, 4)}  "
                  f"zmoment={W.e(0.0, 13, 4)}",
                  f"              xtotal={W.e(3.0, 13, 4)}   ytotal={W.e(0.0, 13, 4)}  "
                  f"ztotal={W.e(9.0 - 50.0 * (k + 1), 13, 4)}   etotal={W.e(0.0, 13, 4)}"]
    h = read_ascii(W.write(tmp_path / "bndout", lines))
    assert h.channel("z_force").column(7).tolist() == [-50.0, -100.0]
    assert h.channel("rb_z_force").column(5).tolist() == [9.0, 9.0]
    assert h.channel("rb_y_moment").column(5).tolist() == [3.0, 3.0]
    assert h.channel("z_total").values.tolist() == [-41.0, -91.0]


def test_new_databases_are_read_in_a_run(tmp_path):
    from parafsi.postprocess import read_run

    _rows_file(tmp_path / "swforc", "      time     constraint #     axial       shear",
               [W.e(t, 12) + f"{11:8d}" + "".join(W.e(v, 12, 4) for v in (1.0, 2.0))
                for t in (0.0, 1.0)])
    W.messag(tmp_path / "messag", end="normal")
    run = read_run(tmp_path, unit_system="kg-mm-ms")
    assert run.histories["swforc"].channel("axial_force").column(11)[0] == pytest.approx(1e3)
    assert not any("not read by parafsi" in n for n in run.notes)


def test_binout_branches_of_the_new_databases_get_dimensions():
    from parafsi.postprocess._binout import _RENAME, _dims

    ab = _dims("abstat")
    assert (ab["volume"], ab["pressure"], ab["dm_dt_in"], ab["gas_temp"],
            ab["surface_area"]) == ("volume", "pressure", "mass_rate", "temperature", "area")
    sl = _dims("sleout")
    assert sl[_RENAME["sleout"]["slave"]] == "energy"
    assert _dims("swforc")[_RENAME["swforc"]["axial"]] == "force"
    assert _dims("bndout")["rb_z_force"] == "force"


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
