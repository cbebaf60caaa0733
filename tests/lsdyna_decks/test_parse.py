"""Decks read back through the writer's own schema (parafsi.lsdyna_decks.parse).

Every keyword of a generated deck (both kinds, the three unit systems, both formats) is
rendered, written, parsed and compared field by field with the keyword that was written:
integers and text exactly, card floats within FLOAT_RTOL (the writer keeps 6 significant
digits when it shortens), table floats within the written column's resolution.
"""

from __future__ import annotations

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi import ReadError
from parafsi.lsdyna_decks._base import walk_fields
from parafsi.lsdyna_decks.builders import build_deck
from parafsi.lsdyna_decks.fields import FLOAT_RTOL, Field
from parafsi.lsdyna_decks.parse import field_value, parse_deck, parse_text

from .conftest import tiny_air_box, tiny_case, tiny_structure


def _same(a, b, where: str) -> None:
    if a is None or b is None:
        assert a is None and b is None, where
        return
    if isinstance(a, str):
        assert str(b).strip() == a.strip(), where
        return
    a_arr, b_arr = np.asarray(a), np.asarray(b)
    if a_arr.dtype.kind in "iub":
        np.testing.assert_array_equal(b_arr.reshape(a_arr.shape), a_arr, err_msg=where)
        return
    a_arr = a_arr.astype(float)
    scale = np.max(np.abs(a_arr)) if a_arr.size else 0.0
    np.testing.assert_allclose(b_arr.reshape(a_arr.shape).astype(float), a_arr,
                               rtol=FLOAT_RTOL, atol=1e-12 * max(scale, 1.0), err_msg=where)


@pytest.mark.parametrize(("units", "kind", "long_format"), [
    (u, k, False) for u in ("kg-m-s", "t-mm-s", "kg-mm-ms")
    for k in ("infinite_mass", "finite_mass")] + [("kg-m-s", "finite_mass", True)])
def test_every_keyword_reads_back(tmp_path, units, kind, long_format):
    cfg = tiny_case(kind, case__unit_system=units)
    structure = tiny_structure(payload=kind == "finite_mass")
    deck = build_deck(cfg, structure, tiny_air_box())
    deck.write(tmp_path, rendered=deck.render(long_format=long_format))
    parsed = parse_deck(tmp_path)
    assert parsed.unit_system == units
    assert parsed.long_format is long_format
    assert not parsed.raw
    written = [kw for _, kw in deck.keywords()]
    back_kws = [k for k in parsed.keywords if not isinstance(k, (L.Title, L.Include))]
    assert [type(k) for k in back_kws] == [type(k) for k in written]
    assert [k.filename for k in parsed.find(L.Include)] == list(deck.include_names)
    assert parsed.find(L.Title)[0].title == deck.title
    for ours, back in zip(written, back_kws, strict=True):
        for record, f, value in walk_fields(ours):
            name = f.name
            if name.startswith("_"):
                continue
            where = f"{ours.keyword_line} {name} ({units})"
            got = _lookup(back, ours, record, name)
            if np.ndim(value) == 0 and np.ndim(got) == 1 and isinstance(f, Field) \
                    and value is not None:
                value = np.full(np.shape(got), value)      # broadcast scalar column
            _same(value, got, where)


def _lookup(back, ours, record, name):
    if record is ours:
        return getattr(back, name)
    # a sub-record of a Repeat: the same position in the parsed keyword
    for attr in ("groups", "containers", "vents", "surfaces"):
        subs = getattr(ours, attr, None)
        if subs and record in subs:
            return getattr(getattr(back, attr)[subs.index(record)], name)
    raise AssertionError(f"{name}: record not found")


def test_blank_and_zero_defaults_follow_the_schema():
    kws, _, _ = parse_text("*CONTROL_TIMESTEP\n        0.        0.\n*CONTROL_TERMINATION\n"
                           "       1.5\n*END\n")
    ts, term = kws
    assert ts.tssfac == 0.0 and field_value(ts, "tssfac") == 0.9      # 0 means the default
    assert field_value(ts, "dtinit") == 0.0 and ts.isdo is None          # 0 is 0 here
    assert term.endtim == 1.5 and field_value(term, "endmas") == 1e8
    kws, _, _ = parse_text("*CONTROL_TIMESTEP\n\n*END\n")
    assert kws[0].tssfac is None and field_value(kws[0], "tssfac") == 0.9


def test_unknown_keywords_are_kept_raw_and_bad_numbers_named():
    kws, _, _ = parse_text("*MAT_ELASTIC\n         1      7.8e3\n*END\n")
    assert kws[0].keyword == "*MAT_ELASTIC" and kws[0].lines == ("         1      7.8e3",)
    with pytest.raises(ReadError, match=r"line 1 \(\*CONTROL_TERMINATION\).*'endtim'.*'x'"):
        parse_text("*CONTROL_TERMINATION\n         x\n")
    with pytest.raises(ReadError, match="not a number"):
        parse_text("*NODE\n       1 zero            0.0             0.0\n")


def test_missing_include_is_a_read_error(tmp_path):
    (tmp_path / "main.k").write_text("*KEYWORD\n*INCLUDE\nnothere.k\n*END\n")
    with pytest.raises(ReadError, match=r"nothere\.k"):
        parse_deck(tmp_path)
