"""Leftovers of killed writes: our own stale hidden temporaries go on the next write."""

from __future__ import annotations

import os
import time

from parafsi._io import STALE_TEMPORARY_AGE_S, atomic_path, atomic_write_text


def _age(path, seconds):
    t = time.time() - seconds
    os.utime(path, (t, t))


def test_stale_temporaries_of_a_killed_write_are_removed_on_the_next_write(tmp_path):
    target = tmp_path / "summary.csv"
    stale = tmp_path / ".summary.csv.k3j_x9q2.tmp"        # what mkstemp gave a killed write
    stale.write_bytes(b"x" * 1000)
    _age(stale, STALE_TEMPORARY_AGE_S + 60)
    fresh = tmp_path / ".summary.csv.abcdefgh.tmp"        # a write going on right now
    fresh.write_bytes(b"y")
    other = tmp_path / ".summary.csv.notours.tmp"         # not our pattern (7 characters)
    other.write_bytes(b"z")
    _age(other, STALE_TEMPORARY_AGE_S + 60)
    user = tmp_path / ".other.csv.k3j_x9q2.tmp"           # another file's temporary
    user.write_bytes(b"w")
    _age(user, STALE_TEMPORARY_AGE_S + 60)
    atomic_write_text(target, "a,b\n")
    assert target.read_text() == "a,b\n"
    assert not stale.exists()
    assert fresh.exists() and other.exists() and user.exists()


def test_atomic_path_cleans_its_own_pattern(tmp_path):
    target = tmp_path / "mesh.vtu"
    stale = tmp_path / ".mesh.a1b2c3d4.vtu"
    stale.write_bytes(b"x")
    _age(stale, STALE_TEMPORARY_AGE_S + 1)
    with atomic_path(target) as tmp:
        tmp.write_bytes(b"<VTKFile/>")
    assert target.read_bytes() == b"<VTKFile/>" and not stale.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mesh.vtu"]
