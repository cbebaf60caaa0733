"""``parafsi plan`` end to end on the bundled examples."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import shape

import parafsi.dynamics  # noqa: F401  (loads numba at collection, before the state guard)
from parafsi.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
BASE = ["plan", "--case", str(EXAMPLES / "paper_dgb.toml"),
        "--table", str(EXAMPLES / "aero_table"), "--wind", str(EXAMPLES / "wind_profile.csv")]


def test_plan_polygon_balloon(tmp_path, capsys):
    out = tmp_path / "plan"
    code = main(["-q", *BASE, "--area", str(EXAMPLES / "landing_area.geojson"),
                 "--height", "251", "--samples", "200", "--model", "3dof", "--grid", "80",
                 "--check-points", "1", "-o", str(out)])
    assert code == 0
    text = capsys.readouterr().out
    doc = json.loads((out / "plan.json").read_text())
    assert doc["format"] == "parafsi-plan" and doc["format_version"] == 1
    assert doc["method"]["name"] == "translated_cloud" and doc["method"]["translation_invariant"]
    assert len(doc["method"]["checks"]) == 1
    assert doc["grid"]["n_north"] == doc["grid"]["n_east"] == 80
    carp = doc["carp"]
    # the example wind carries the payload south-east: release north-west of the field
    assert carp["north_m"] > 0 > carp["east_m"]
    assert carp["probability"] == pytest.approx(doc["regions"]["probability"]["max_value"])
    assert carp["mean_impact_from_centroid_m"] < 1e-6
    assert f"{doc['regions']['go_rule']['area_m2']:.0f} m2" in text
    assert doc["release_window"] == {}                      # tethered balloon: no track
    gj = json.loads((out / "release_region.geojson").read_text())
    regions = [f for f in gj["features"] if "criterion" in f["properties"]]
    assert len(regions) == 2 and all(shape(f["geometry"]).is_valid for f in regions)
    png = (out / "plan.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_plan_aircraft_window(tmp_path, capsys):
    out = tmp_path / "air"
    code = main(["-q", *BASE, "--area-circle", "40.0,116.0,60", "--height", "300",
                 "--carrier", "aircraft", "--heading", "90", "--airspeed", "30",
                 "--samples", "100", "--model", "3dof", "--grid", "60", "--check-points",
                 "0", "-o", str(out)])
    assert code == 0
    doc = json.loads((out / "plan.json").read_text())
    v = doc["carrier"]["release_velocity_ned_m_s"]
    assert doc["carrier"]["kind"] == "aircraft" and doc["carrier"]["heading_deg"] == 90.0
    assert v[1] > 20.0                                        # eastward, airspeed + wind
    win = doc["release_window"]["go_rule"]
    assert win["start_m"] < 0.0 < win["end_m"]
    assert win["start_s"] == pytest.approx(win["start_m"] / math.hypot(v[0], v[1]))
    assert win["ground_speed_m_s"] == pytest.approx(math.hypot(v[0], v[1]))
    # the aircraft releases upwind of the field by more than the balloon would
    assert doc["carp"]["east_m"] < -40.0
    assert "release window (go_rule)" in capsys.readouterr().out
    gj = json.loads((out / "release_region.geojson").read_text())
    line = next(f for f in gj["features"] if f["properties"]["name"] == "release window")
    lon, lat = np.asarray(line["geometry"]["coordinates"]).T
    assert np.all(np.abs(lat - 40.0) < 0.01) and np.all(np.abs(lon - 116.0) < 0.01)


def test_plan_bad_inputs(tmp_path, capsys):
    area = ["--area-circle", "40.0,116.0,60"]
    assert main(["-q", *BASE, *area, "--height", "-3", "-o", str(tmp_path / "a")]) == 2
    assert "--height" in capsys.readouterr().err
    assert main(["-q", *BASE, *area, "--height", "100", "--heading", "10",
                 "-o", str(tmp_path / "b")]) == 2
    assert "--carrier aircraft" in capsys.readouterr().err
    assert main(["-q", *BASE, *area, "--height", "100", "--grid", "2",
                 "-o", str(tmp_path / "c")]) == 2
    assert not (tmp_path / "c").exists()
    with pytest.raises(SystemExit):
        main([*BASE, "--height", "100", "-o", str(tmp_path / "d")])     # no area


def test_plan_direct_grid_is_stated(tmp_path, capsys):
    out = tmp_path / "direct"
    code = main(["-q", *BASE, "--area-circle", "40.0,116.0,40", "--height", "150",
                 "--samples", "20", "--model", "3dof", "--direct", "--direct-grid", "4",
                 "-o", str(out)])
    assert code == 0
    doc = json.loads((out / "plan.json").read_text())
    assert doc["method"]["name"] == "direct_grid"
    assert doc["method"]["translation_invariant"] is False
    assert "direct evaluation requested" in doc["method"]["reason"]
    assert doc["method"]["checks"] == [] and doc["grid"]["n_north"] == 4
    assert "method: direct_grid" in capsys.readouterr().out
