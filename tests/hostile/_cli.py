"""Shared helpers of the hostile CLI probes: run ``parafsi`` in process, classify the outcome."""

from __future__ import annotations

import json
from pathlib import Path

from parafsi.cli import main

REPO = Path(__file__).resolve().parents[2]
EX = REPO / "examples"
CASE = EX / "paper_dgb.toml"
TABLE = EX / "aero_table"
WIND = EX / "wind_profile.csv"
GPS = EX / "balloon_drift.nmea"
AREA = EX / "landing_area.geojson"


def run_cli(argv: list[str], capsys) -> tuple[int, str, str]:
    """``(exit code, stdout, stderr)`` of ``parafsi argv`` run in this process (argparse's
    ``SystemExit`` becomes its code)."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 2
    out = capsys.readouterr()
    return code, out.out, out.err


def assert_one_error(code: int, err: str, *needles: str) -> None:
    """Exit 2 with exactly one ``error:`` line, no traceback, containing ``needles``."""
    assert code == 2, err
    assert "Traceback" not in err, err
    errors = [ln for ln in err.splitlines() if "error:" in ln]
    assert len(errors) == 1, err
    for n in needles:
        assert n in errors[0], errors[0]


def write_geojson(path: Path, ring: list[list[float]] | str) -> Path:
    """A FeatureCollection with one Polygon of ``ring`` (or the raw text)."""
    if isinstance(ring, str):
        path.write_text(ring, encoding="utf-8")
        return path
    doc = {"type": "FeatureCollection", "features": [{
        "type": "Feature", "properties": {"ground_altitude_m": 50.0},
        "geometry": {"type": "Polygon", "coordinates": [ring]}}]}
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path
