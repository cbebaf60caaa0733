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


