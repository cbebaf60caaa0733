"""Case files: TOML to SI objects, sweeps, and errors naming key, value, rule and unit."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from parafsi import ConfigError
from parafsi.config import CaseConfig, load_case, load_sweep, parse_overrides

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper_dgb.toml"


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "case.toml"
    p.write_text(text)
    return p


def test_example_has_both_inflation_cases():
    sweep = load_sweep(EXAMPLE)
    cases = sweep.cases()
    assert [c.case.kind for c in cases] == ["infinite_mass", "finite_mass"]
    assert [c.case_id for c in cases] == ["paper_dgb_im", "paper_dgb_fm"]
    g = cases[0].geometry
    assert g.nominal_diameter_m == pytest.approx(2.72, rel=1e-12)
    assert (g.vent_diameter_m, g.n_gores, g.n_lines, g.line_length_m) == (0.56, 24, 24, 2.72)


def test_degrees_become_radians(tmp_path):
    cfg = load_case(write(tmp_path, "[flow]\nangle_of_attack_deg = 10\nspeed_m_s = 30\n"))
    assert cfg.flow.angle_of_attack_rad == pytest.approx(math.radians(10), rel=1e-15)
    assert isinstance(cfg.flow.speed_m_s, float)


def test_unknown_key_names_key_value_and_known_keys(tmp_path):
    p = write(tmp_path, "[flow]\nsped_m_s = 30\n")
    with pytest.raises(ConfigError, match=r"unknown key 'flow.sped_m_s' \(value 30\)"
                                          r".*Known keys in \[flow\]:.*speed_m_s"):
        load_case(p)


def test_unknown_table(tmp_path):
    with pytest.raises(ConfigError, match=r"unknown table \[flw\]"):
        load_case(write(tmp_path, "[flw]\nspeed_m_s = 30\n"))


def test_bad_value_names_rule_and_unit(tmp_path):
    p = write(tmp_path, "[canopy]\nvent_diameter_m = -0.5\n")
    with pytest.raises(ConfigError, match=r"\[canopy\] CanopySection: 'vent_diameter_m' must be "
                                          r"a finite number >= 0 m. Got -0.5 m"):
        load_case(p)


def test_odd_gores_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"'n_gores' must be an even integer >= 4. Got 23"):
        load_case(write(tmp_path, "[canopy]\nn_gores = 23\n"))


def test_wrong_type_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"'speed_m_s' must be a number in m/s. Got 'fast'"):
        load_case(write(tmp_path, '[flow]\nspeed_m_s = "fast"\n'))


def test_vent_larger_than_disk_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"must be smaller than 'disk_diameter_m'"):
        load_case(write(tmp_path, "[canopy]\nvent_diameter_m = 2.5\n"))


def test_sweep_expansion_and_ids(tmp_path):
    p = write(tmp_path, """
[case]
name = "s"
[sweep.flow]
speed_m_s = [20, 28.6]
angle_of_attack_deg = [0, 5]
[sweep.payload]
mass_kg = [100]
""")
    sweep = load_sweep(p)
    cases = sweep.cases()
    assert len(sweep) == len(cases) == 4
    assert [c.case_id for c in cases] == ["s_im_v20_a0_m100", "s_im_v20_a5_m100",
                                          "s_im_v28p6_a0_m100", "s_im_v28p6_a5_m100"]
    assert cases[3].flow.angle_of_attack_rad == pytest.approx(math.radians(5), rel=1e-15)
    # each case round-trips through its plain-dict (case.json) form
    for c in cases:
        assert CaseConfig.from_dict(c.to_dict()).to_dict() == c.to_dict()


def test_sweep_with_a_bad_value_is_refused_before_anything_runs(tmp_path):
    p = write(tmp_path, "[sweep.flow]\nspeed_m_s = [20, -1]\n")
    with pytest.raises(ConfigError, match=r"'speed_m_s' must lie in \[0.1, 250.0\] m/s"):
        load_sweep(p)


def test_load_case_refuses_sweeps():
    with pytest.raises(ConfigError, match="has a \\[sweep\\] table with 2 cases"):
        load_case(EXAMPLE)


def test_overrides():
    assert parse_overrides(["flow.speed_m_s=30", "case.name=abc"]) == {
        "flow.speed_m_s": 30, "case.name": "abc"}
    cfg = load_sweep(EXAMPLE, overrides=["flow.speed_m_s=31.5"]).base
    assert cfg.flow.speed_m_s == 31.5
    with pytest.raises(ConfigError, match=r"expected section\.key=value"):
        parse_overrides(["speed=3"])


def test_explicit_proportions(tmp_path):
    p = write(tmp_path, """
[canopy]
proportions = "explicit"
nominal_diameter_m = 2.0
disk_diameter_m = 1.0
gap_height_m = 0.1
band_height_m = 0.2
""")
    with pytest.raises(ConfigError, match="disagrees with the explicit dimensions"):
        load_case(p)
    p = write(tmp_path, """
[canopy]
proportions = "explicit"
disk_diameter_m = 1.0
gap_height_m = 0.1
band_height_m = 0.2
""")
    g = load_case(p).geometry
    assert g.nominal_area_m2 == pytest.approx(math.pi / 4 + math.pi * 0.3, rel=1e-12)
