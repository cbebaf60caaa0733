"""A seeded randomised hostile-input test over the CLI (issue "Tests must show").

Each generated case runs ``parafsi`` in this process with a mutated command line in a fresh
working directory. The only outcomes allowed: exit 0 with valid outputs (every file under
``-o`` non-empty, JSON files and JSON lines parse, no hidden temporaries left), or exit 2
with exactly one ``error:`` line and no traceback. Nothing may be written outside ``-o``.
"""

from __future__ import annotations

import json
import random

import pytest

from ._cli import AREA, CASE, GPS, TABLE, WIND, run_cli, write_geojson

SEED = 20261217
N_CASES = 320
#: Full mesh/decks runs allowed (each takes seconds); other mesh/decks cases carry one
#: invalid value.
VALID_HEAVY = 3

HOSTILE_NUMBERS = ["", " ", "nan", "inf", "-inf", "-1", "0", "1e308", "-1e308", "1e-9",
                   "99999", "70000", "1e7", "abc", "1,2", "0x10", "\u00e9", "--", "1e-300"]
HOSTILE_TRIPLES = ["", "1,2", "nan,0,0", "40,116", "91,0,100", "40,400,100", "40,116,-5",
                   "40,116,0", "40,116,0.5", "40,116,1e9", "a,b,c", "40,116,inf",
                   "1e6,0,0", "40,116,146,9"]
HOSTILE_SETS = ["mesh.canopy_element_size_m=1e-9", "air_box.core_cell_size_m=1e-9",
                "flow.speed_m_s=1e6", "flow.speed_m_s=-3", "flow.speed_m_s=nan",
                "run.d3plot_interval_s=5", "run.history_interval_s=3", "run.end_time_s=0",
                "nosuch.key=1", "case.kind=banana", "payload.mass_kg=0", "mesh=1",
                "descent.mc_samples=10000000", "flow.density_kg_m3=1e9",
                "lines.count=-2", "case.case_id=../../x", "case.case_id=/abs/x",
                "=", "flow.speed_m_s", "canopy.n_gores=3.5"]


def _inputs(root):
    """Hostile input files in ``root``; returns name -> path."""
    d = root / "in"
    d.mkdir()
    files = {}

    def put(name, data):
        p = d / name
        p.write_bytes(data)
        files[name] = p

    put("nonutf8.toml", b"[case]\nname = \"x\xff\"\n")
    put("empty.toml", b"")
    put("binary.bin", bytes(random.Random(1).randrange(256) for _ in range(300)))
    put("nonutf8.csv", b"altitude_agl_m,speed_m_s,direction_deg\n10,5,27\xe90\n")
    put("sentinel.csv", b"altitude_agl_m,speed_m_s,direction_deg\n10,5,270\n100,999,270\n")
    put("neg.csv", b"altitude_agl_m,speed_m_s,direction_deg\n10,-5,270\n")
    put("future.csv", b"time,altitude_m,speed_m_s,direction_deg\n"
                      b"2099-01-01T00:00:00Z,100,5,270\n")
    put("nan.geojson", b'{"type": "Polygon", "coordinates": [[[116, NaN], [116.001, 40],'
                       b' [116.001, 40.001], [116, 40]]]}')
    put("text.geojson", b"not json at all")
    files["swapped.geojson"] = write_geojson(
        d / "swapped.geojson",
        [[40.0, 116.0], [40.0, 116.001], [40.001, 116.001], [40.001, 116.0], [40.0, 116.0]])
    (d / "adir").mkdir()
    files["adir"] = d / "adir"
    files["missing"] = d / "missing.file"
    return files


def _snapshot(root, out_rel):
    skip = root / out_rel if out_rel else None
    found = set()
    for p in root.rglob("*"):
        if skip is not None and (p == skip or skip in p.parents):
            continue
        found.add((str(p.relative_to(root)), p.is_dir()))
    return found


def _valid_outputs(out):
    assert out.is_dir(), f"exit 0 but no output folder {out}"
    for p in out.rglob("*"):
        if p.is_dir():
            continue
        assert not (p.name.startswith(".") and p.name.endswith(".tmp")), p
        assert p.stat().st_size > 0, p
        if p.suffix == ".json":
            json.loads(p.read_text(encoding="utf-8"))
        elif p.suffix == ".jsonl":
            for line in p.read_text(encoding="utf-8").splitlines():
                json.loads(line)


def _generate(files):
    rng = random.Random(SEED)
    heavy_left = VALID_HEAVY
    small = ["--set", "mesh.canopy_element_size_m=0.2", "--set", "air_box.core_cell_size_m=0.2",
             "--set", "air_box.max_cell_size_m=0.6",
             "--set", "air_box.fold_cell_size_m=0", "--set", "lines.elements_per_line=2"]
    bad_files = [files[k] for k in ("nonutf8.toml", "empty.toml", "binary.bin", "adir",
                                    "missing")]
    cases = []
    for i in range(N_CASES):
        cmd = rng.choice(["predict"] * 4 + ["watch"] * 4 + ["mesh", "decks", "fit", "solve",
                                                             "demo", "bogus"])
        out = f"out{i}"
        if cmd == "predict":
            opts = {"--case": CASE, "--table": TABLE, "--wind": WIND,
                    "--release": "40.0,116.0,146", "--samples": "20", "-o": out}
            for _ in range(rng.choice([0, 1, 1, 2])):
                key = rng.choice(["--case", "--table", "--wind", "--release", "--samples",
                                  "--release-velocity", "--area", "--area-circle", "-o",
                                  "--seed", "--set", "--model"])
                opts[key] = _hostile(rng, key, files, bad_files, out)
            argv = ["predict", *[x for k, v in opts.items() for x in (k, v)]]
        elif cmd == "watch":
            opts = {"--case": CASE, "--table": TABLE, "--gps": GPS, "--wind": WIND,
                    "--area": AREA, "--ground-altitude": "50", "--predictor": "analytic",
                    "--speed": "max", "--max-fixes": "5", "-o": out}
            for _ in range(rng.choice([0, 1, 1, 2])):
                key = rng.choice(["--case", "--table", "--gps", "--wind", "--area",
                                  "--ground-altitude", "--max-fixes", "--http-port",
                                  "--release-latency", "--gps-latency", "--go-threshold",
                                  "--hysteresis", "--confirm", "--heartbeat", "--speed",
                                  "--samples", "-o", "--wind-max-age", "--max-hdop"])
                opts[key] = _hostile(rng, key, files, bad_files, out)
            opts["--no-png"] = None
            argv = ["watch", *[x for k, v in opts.items() for x in ((k,) if v is None
                                                                    else (k, v))]]
        elif cmd in ("mesh", "decks"):
            case = rng.choice([CASE, *bad_files])
            sets = [] if case != CASE else ["--set", rng.choice(HOSTILE_SETS)]
            if case == CASE and heavy_left and rng.random() < 0.05:
                heavy_left -= 1
                sets = []
            extra = ["--no-preview"] if cmd == "mesh" else []
            argv = [cmd, case, "-o", rng.choice([out, out, ""]), *small, *sets, *extra]
        elif cmd == "fit":
            argv = ["fit", rng.choice([files["adir"], files["missing"], files["binary.bin"],
                                       files["nonutf8.csv"]]), "-o", out,
                    "--alpha-step-deg", rng.choice(["1", "0", "-1", "nan", "1e-6"])]
        elif cmd == "solve":
            argv = ["solve", rng.choice([files["adir"], files["missing"], files["empty.toml"]]),
                    "-j", rng.choice(["1", "0", "-3"])]
        elif cmd == "demo":
            argv = ["demo", rng.choice([files["nonutf8.toml"], files["empty.toml"],
                                        files["missing"]]), "-o", out]
        else:
            argv = [rng.choice(["bogus", "", "--nope", "mesh"])]
        cases.append((i, [str(a) for a in argv], out if "-o" in argv or cmd in (
            "predict", "watch") else None))
    return cases


def _hostile(rng, key, files, bad_files, out):
    if key in ("--case", "--table", "--gps", "--wind", "--area"):
        pool = [*bad_files]
        if key == "--wind":
            pool += [files["nonutf8.csv"], files["sentinel.csv"], files["neg.csv"],
                     files["future.csv"] if rng.random() < 0.5 else WIND]
        if key == "--area":
            pool += [files["nan.geojson"], files["text.geojson"], files["swapped.geojson"]]
        if key == "--gps":
            pool += ["udp://127.0.0.1:99999", "tcp://x:1", "serial:", files["nonutf8.csv"]]
        return rng.choice(pool)
    if key in ("--release", "--release-velocity", "--area-circle"):
        return rng.choice(HOSTILE_TRIPLES)
    if key == "-o":
        return rng.choice(["", " ", out])
    if key == "--set":
        return rng.choice(HOSTILE_SETS)
    if key == "--model":
        return rng.choice(["9dof", "12dof", ""])
    if key == "--predictor":
        return rng.choice(["analytic", "magic"])
    return rng.choice(HOSTILE_NUMBERS)


def test_randomised_hostile_cli(tmp_path, capsys, monkeypatch):
    files = _inputs(tmp_path)
    cases = _generate(files)
    assert len(cases) >= 300
    outcomes = {0: 0, 2: 0}
    for i, argv, out in cases:
        root = tmp_path / f"run{i}"
        root.mkdir()
        monkeypatch.chdir(root)
        before = _snapshot(root, None)
        code, _, err = run_cli(argv, capsys)
        where = f"case {i}: parafsi {' '.join(argv)}\n{err}"
        assert "Traceback" not in err, where
        assert code in (0, 2), where
        outcomes[code] += 1
        if code == 2:
            assert len([ln for ln in err.splitlines() if "error:" in ln]) == 1, where
        else:
            assert out is not None and out.strip(), where
            _valid_outputs(root / out)
        after = _snapshot(root, out.strip() if out and out.strip() else None)
        assert after == before, f"{where}\nwritten outside -o: {sorted(after - before)}"
        # nothing beside the inputs either
        assert {p.name for p in (tmp_path / "in").iterdir()} == {
            p.name for p in files.values() if p.exists()}, where
    # the generator exercises both outcomes
    assert outcomes[0] >= 30 and outcomes[2] >= 150, outcomes


@pytest.mark.parametrize("seed", [SEED])
def test_generator_is_seeded(tmp_path, seed):
    files = _inputs(tmp_path)
    assert _generate(files) == _generate(files)
