"""The redistributable real LS-DYNA files ship with the tests: a clone without the shared
fixtures folder still reads them (tests/data/lsdyna/README.md)."""

from __future__ import annotations

import re
from pathlib import Path

from .conftest import LOCAL_FIXTURES, RealFiles

LICENCES = {"open-lasso-python__lasso-python": ("LICENSE.md", "Redistribution and use"),
            "ansys__example-data": ("LICENSE", "MIT License"),
            "qd-cae__qd-cae-python": ("LICENSE.txt", "Redistribution and use")}


def test_each_copied_source_carries_its_licence_and_is_listed():
    readme = (LOCAL_FIXTURES / "README.md").read_text()
    sources = sorted(p.name for p in LOCAL_FIXTURES.iterdir() if p.is_dir())
    assert sources == sorted(LICENCES)
    for src, (name, text) in LICENCES.items():
        assert text in (LOCAL_FIXTURES / src / name).read_text()
    files = [p for p in LOCAL_FIXTURES.rglob("*") if p.is_file() and p.name != "README.md"]
    total = sum(p.stat().st_size for p in files if not p.name.startswith("LICENSE"))
    stated = int(re.search(r"Total size: ([\d,]+) bytes", readme).group(1).replace(",", ""))
    # small: every licensed file the tests read, and nothing else, under 11 MB in all (the
    # only real swforc binout, 0.54 MB, took it past the former 10 MB)
    assert total == stated and total < 11_000_000
    for folder in {p.parent for p in files if not p.name.startswith("LICENSE")}:
        assert folder.name in readme or folder.parent.name in readme


def test_a_clone_without_the_shared_folder_finds_the_copied_files(tmp_path):
    files = RealFiles(LOCAL_FIXTURES, tmp_path / "no-shared-folder")
    for rel in ("open-lasso-python__lasso-python/test/test_data/d3plot_solid_int/d3plot",
                "ansys__example-data/result_files/binout/binout_glstat"):
        p = files / rel
        assert p.is_file() and LOCAL_FIXTURES in p.parents
    assert isinstance(files / "open-lasso-python__lasso-python/LICENSE.md", Path)
