"""``parafsi decks``: every case's deck directory, manifest, scripts, summary and errors."""

from __future__ import annotations

import contextlib
import csv
import importlib
import io
import subprocess
from pathlib import Path

import pytest

from parafsi.cli import COMMANDS, main
from parafsi.config import read_case_json
from parafsi.lsdyna_decks import verify_checksum

# main() imports every registered command module; some import libraries that add warning
# filters on import, which the global-state guard would blame on the first test calling
# main(). Build the parser once here, at collection.
for _module, _ in COMMANDS.values():
    importlib.import_module(_module)
with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):
    main(["--version"])

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "paper_dgb.toml"
#: Coarse meshes keep the example's two decks small (a few thousand cells).
COARSE = ["--set", "mesh.canopy_element_size_m=0.25", "--set", "air_box.core_cell_size_m=0.5",
          "--set", "air_box.max_cell_size_m=1.0", "--set", "air_box.fold_cell_size_m=0"]


def run_cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["-q", *args])
    return code, out.getvalue(), err.getvalue()


def test_example_writes_both_kinds(tmp_path):
    code, out, err = run_cli("decks", str(EXAMPLE), "-o", str(tmp_path / "d"), *COARSE)
    assert code == 0, err
    d = tmp_path / "d"
    with open(d / "manifest.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["kind"] for r in rows] == ["infinite_mass", "finite_mass"]
    for r in rows:
        case_dir = d / r["directory"]
        for f in ("main.k", "structure.k", "air.k", "case.json"):
            assert (case_dir / f).is_file()
        cfg, doc = read_case_json(case_dir)
        assert cfg.case_id == r["case_id"] and doc["unit_system"] == "kg-m-s"
        assert verify_checksum(case_dir)[0]
        # the summary names every case with its checksum, computed, not hard-coded
        assert r["case_id"] in out and doc["deck_checksum_sha256"][:12] in out
        cost = doc["deck"]["cost"]
        assert f"{cost['cycles']:>9,} cycles" in out and f"dt {cost['timestep_s']:.3g} s" in out
        assert float(r["timestep_s"]) == cost["timestep_s"]
    for script in ("submit.sbatch", "run_local.sh"):
        assert subprocess.run(["bash", "-n", str(d / script)]).returncode == 0
    assert "2 case(s)" in out and "sbatch" in out


def test_overrides_and_sweeps_from_the_command_line(tmp_path):
    code, _out, err = run_cli("decks", str(EXAMPLE), "-o", str(tmp_path / "d"), *COARSE,
                             "--set", "case.unit_system=kg-mm-ms",
                             "--set", "sweep.flow.speed_m_s=[20.0, 25.0]",
                             "--command", "parafsi solve --backend embedded")
    assert code == 0, err
    with open(tmp_path / "d" / "manifest.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4 and [float(r["flow.speed_m_s"]) for r in rows] == [20, 25, 20, 25]
    main_k = (tmp_path / "d" / rows[0]["directory"] / "main.k").read_text()
    assert "$ unit system: kg-mm-ms" in main_k
    sb = (tmp_path / "d" / "submit.sbatch").read_text()
    assert 'PARAFSI_SOLVER_CMD="${PARAFSI_SOLVER_CMD-parafsi solve --backend embedded}"' in sb


@pytest.mark.parametrize(("args", "message"), [
    (["--set", "flow.speed_m_s=-3"], "'speed_m_s' must be a finite number > 0"),
    (["--set", "solver.coupling_type=7"], "'coupling_type' must be one of: 4, 5, 6"),
    (["--set", "hpc.time_limit=soon"], "'time_limit' must be a Slurm time"),
    (["--set", "case.name=a/b"], "cannot name a directory"),
])
def test_bad_input_is_a_one_line_error(tmp_path, args, message):
    code, _out, err = run_cli("decks", str(EXAMPLE), "-o", str(tmp_path / "d"), *COARSE,
                             *args)
    assert code == 2
    assert err.startswith("error: ") and message in err and err.count("\n") == 1
    assert not (tmp_path / "d" / "manifest.csv").exists()


def test_missing_case_file(tmp_path):
    code, _, err = run_cli("decks", str(tmp_path / "nope.toml"), "-o", str(tmp_path / "d"))
    assert code == 2 and "Cannot read case file" in err
