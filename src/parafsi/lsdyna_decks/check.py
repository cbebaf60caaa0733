"""Referential-integrity checker for decks parafsi writes (run on every deck before it is
written, and in the tests).

The rules come from the card schema itself: every field declares the id namespace it
defines (``Field(defines="part")``) or references (``Field(ref="curve")`` or a
:class:`~.fields.RefBy` whose namespace depends on a type flag). :func:`check_deck` checks

* every referenced PID, SECID, MID, EOSID, node, element, set, curve, AMMG exists;
* ids are unique within their namespace (all element types share one namespace);
* elements point to parts whose section matches the element type;
* every node of a *MAT_FABRIC shell part is in *AIRBAG_REFERENCE_GEOMETRY;
* AMMG numbering: every multi-material ALE part (ELFORM 11) is in exactly one
  *ALE_MULTI-MATERIAL_GROUP entry, and BAMMG/FAMMG lie in 1..number of groups;
* the structure/ALE sides of each *CONSTRAINED_LAGRANGE_IN_SOLID are Lagrangian shells and
  ALE solids;
* no line is longer than 80 columns (160 in long format); every *INCLUDE file exists;
* no field whose blank means a non-zero default (``Field(zero_default=...)``: SF, SFA/SFO,
  TSSFAC, PFAC, ...) is written as 0: a fixed-format reader takes 0 like a blank, so such a
  0 silently becomes the default (an inflow component of 0 m/s with SF = 0 moves at
  1 x curve). Write blank for the default, a non-zero value (or a zero curve) otherwise.

Blank and 0 references mean "none"; negative values (curve-or-value flags) are skipped.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from .._exceptions import WriteError
from ._base import Keyword, walk_fields
from .deck import Deck, RenderedDeck
from .fields import Field, IdList
from .keywords import (
    AleMultiMaterialGroup,
    ConstrainedLagrangeInSolid,
    InitialVolumeFractionGeometry,
    MatFabric,
    Part,
    PartInertia,
    SectionBeam,
    SectionSeatbelt,
    SectionShell,
    SectionSolid,
)
from .tables import (
    AirbagReferenceGeometry,
    ElementBeam,
    ElementSeatbelt,
    ElementShell,
    ElementShellBeta,
    ElementSolid,
    Include,
)

__all__ = ["MAX_LINE", "CheckReport", "check_deck"]

#: Longest data line in standard and long format [columns].
MAX_LINE = {False: 80, True: 160}
#: Element keyword -> the section keyword its parts must use.
_ELEMENT_SECTION = {ElementShell: SectionShell, ElementShellBeta: SectionShell,
                    ElementBeam: SectionBeam,
                    ElementSolid: SectionSolid, ElementSeatbelt: SectionSeatbelt}
#: ELFORM of a multi-material ALE solid (one-point multi-material element).
_MMALE_ELFORM = 11
_SHOW = 5        # ids shown per message


@dataclass(frozen=True, slots=True)
class CheckReport:
    """Result of :func:`check_deck`.

    Attributes
    ----------
    errors : tuple of str
        Broken rules; an empty tuple means the deck passed.
    counts : dict of str to int
        Number of ids defined per namespace (``part``, ``node``, ...).
    """

    errors: tuple[str, ...]
    counts: dict[str, int] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when no rule is broken."""
        return not self.errors

    def raise_if_failed(self, what: str = "deck") -> None:
        """Raise :class:`~parafsi.WriteError` listing the broken rules."""
        if self.errors:
            shown = "\n  ".join(self.errors[:20])
            more = f"\n  ... and {len(self.errors) - 20} more" if len(self.errors) > 20 else ""
            raise WriteError(f"{what} failed the referential-integrity check "
                             f"({len(self.errors)} problem(s)):\n  {shown}{more}")


class _IdTable:
    """Ids defined in one namespace, with a fast membership test."""

    def __init__(self) -> None:
        self.parts: list[NDArray[np.int64]] = []
        self._ids: NDArray[np.int64] | None = None
        self._mask: NDArray[np.bool_] | None = None

    def add(self, ids: Any) -> None:
        self.parts.append(np.atleast_1d(np.asarray(ids, dtype=np.int64)).ravel())
        self._ids = self._mask = None

    @property
    def ids(self) -> NDArray[np.int64]:
        if self._ids is None:
            self._ids = (np.concatenate(self.parts) if self.parts
                         else np.empty(0, np.int64))
        return self._ids

    def duplicates(self) -> NDArray[np.int64]:
        ids = self.ids
        if ids.size < 2:
            return np.empty(0, np.int64)
        if ids.min() >= 0 and ids.max() < 50_000_000:
            counts = np.bincount(ids)
            return np.flatnonzero(counts > 1)
        u, c = np.unique(ids, return_counts=True)
        return u[c > 1]

    def missing(self, refs: NDArray[np.int64]) -> NDArray[np.int64]:
        """The referenced ids (> 0) that are not defined (sorted, unique)."""
        ids = self.ids
        if ids.size and ids.min() >= 0 and ids.max() < 50_000_000:
            if self._mask is None:
                self._mask = np.zeros(int(ids.max()) + 1, dtype=bool)
                self._mask[ids] = True
            return np.unique(_undefined(np.ascontiguousarray(refs, dtype=np.int64),
                                        self._mask))
        refs = refs[refs > 0]
        return np.unique(refs[~np.isin(refs, ids)])


@numba.njit(cache=True, nogil=True)
def _undefined(refs, mask):  # pragma: no cover - compiled
    """The entries of ``refs`` that are > 0 and not set in ``mask`` (one pass)."""
    out = np.empty(0, np.int64)
    n_bad = 0
    for r in refs:
        if r > 0 and (r >= mask.size or not mask[r]):
            n_bad += 1
    if n_bad:
        out = np.empty(n_bad, np.int64)
        k = 0
        for r in refs:
            if r > 0 and (r >= mask.size or not mask[r]):
                out[k] = r
                k += 1
    return out


@numba.njit(cache=True, nogil=True)
def _long_lines(buf, limit):  # pragma: no cover - compiled
    """(number of lines, 0-based index of the first line longer than ``limit`` or -1, its
    length, number of such lines, whether any byte is not ASCII)."""
    n_lines = 0
    start = 0
    first, first_len, n_long = -1, 0, 0
    non_ascii = False
    for i in range(buf.size):
        b = buf[i]
        if b == 10:
            length = i - start
            if length > limit:
                if first < 0:
                    first, first_len = n_lines, length
                n_long += 1
            n_lines += 1
            start = i + 1
        elif b >= 128:
            non_ascii = True
    return n_lines, first, first_len, n_long, non_ascii


def _show(ids: NDArray[np.int64]) -> str:
    head = ", ".join(str(int(i)) for i in ids[:_SHOW])
    return head + (f", ... ({ids.size} in all)" if ids.size > _SHOW else "")


def _namespace(f: Field | IdList, record: Any, attr: str) -> str | None:
    spec = getattr(f, attr)
    if spec is None:
        return None
    return spec if isinstance(spec, str) else spec.namespace(record)


def check_deck(deck: Deck, rendered: RenderedDeck | None = None, *,
               require_reference_geometry: bool = True,
               release: str | None = None) -> CheckReport:
    """Check ``deck`` (and, when given, its rendered text) against the rules above.

    Parameters
    ----------
    deck : Deck
        The keywords.
    rendered : RenderedDeck, optional
        Its rendered files, for the line-length and include checks.
    require_reference_geometry : bool, default: True
        A *MAT_FABRIC part without *AIRBAG_REFERENCE_GEOMETRY is an error (parafsi's canopy
        is always folded from a reference shape).
    release : str, optional
        LS-DYNA release the deck targets (``"R13.1"``): every set field that release does
        not read (:data:`~.releases.RELEASE_FEATURES`) is an error; default: None (no
        release rule).

    Returns
    -------
    CheckReport
    """
    errors: list[str] = []
    tables: dict[str, _IdTable] = defaultdict(_IdTable)
    refs: list[tuple[str, str, str, NDArray[np.int64]]] = []
    keywords = [kw for _, kw in deck.keywords()]

    for kw in keywords:
        for record, f, value in walk_fields(kw):
            if value is None:
                continue
            name = f.name
            if (isinstance(f, Field) and f.zero_default is not None and np.ndim(value) == 0
                    and float(value) == 0.0):
                errors.append(f"{kw.keyword_line} field {name!r} is 0, which LS-DYNA reads "
                              f"like a blank field as its default {f.zero_default!r}; write "
                              "blank for the default, or a non-zero value (a zero curve for "
                              "a zero motion)")
            ns_def = _namespace(f, record, "defines") if isinstance(f, Field) else None
            ns_ref = _namespace(f, record, "ref")
            if ns_def is not None:
                tables[ns_def].add(value)
            if ns_ref is not None:
                arr = np.atleast_1d(np.asarray(value, dtype=np.int64)).ravel()
                refs.append((kw.keyword_line, name, ns_ref, arr))
    # AMMG ids are positions in *ALE_MULTI-MATERIAL_GROUP
    groups = [g for kw in keywords if isinstance(kw, AleMultiMaterialGroup) for g in kw.groups]
    if groups:
        tables["ammg"].add(np.arange(1, len(groups) + 1))

    for ns, table in sorted(tables.items()):
        dup = table.duplicates()
        if dup.size:
            errors.append(f"{ns} ids defined more than once: {_show(dup)}")
    for where, name, ns, arr in refs:
        missing = (tables[ns].missing(arr) if ns in tables
                   else np.unique(arr[arr > 0]))
        if missing.size:
            errors.append(f"{where} field {name!r} references undefined {ns} id(s) "
                          f"{_show(missing)}")

    parts = {kw.pid: kw for kw in keywords if isinstance(kw, (Part, PartInertia))}
    sections = {kw.secid: kw for kw in keywords
                if isinstance(kw, (SectionShell, SectionBeam, SectionSolid, SectionSeatbelt))}
    materials = {kw.mid: kw for kw in keywords if hasattr(kw, "mid")
                 and "material" == _defines_of(kw, "mid")}
    errors += _check_elements(keywords, parts, sections)
    errors += _check_reference_geometry(keywords, parts, materials, require_reference_geometry)
    errors += _check_ammg(keywords, parts, sections, groups)
    errors += _check_coupling(keywords, parts, sections)
    if release is not None:
        from .releases import release_violations
        errors += release_violations(deck, release)
    if rendered is not None:
        errors += _check_text(rendered)
        included = {kw.filename for kw in keywords if isinstance(kw, Include)}
        included |= set(deck.include_names)
        for n in sorted(included - set(rendered.files)):
            errors.append(f"*INCLUDE {n!r} is not a file of the deck")
    counts = {ns: int(t.ids.size) for ns, t in sorted(tables.items())}
    return CheckReport(errors=tuple(errors), counts=counts)


def _defines_of(kw: Keyword, attr: str) -> str | None:
    for item in kw.cards:
        for f in getattr(item, "fields", ()):
            if f.name == attr:
                return f.defines if isinstance(f.defines, str) else None
    return None


def _check_elements(keywords, parts, sections) -> list[str]:
    errors = []
    for kw in keywords:
        want = _ELEMENT_SECTION.get(type(kw))
        if want is None:
            continue
        for pid in np.unique(np.atleast_1d(kw.pid)):
            part = parts.get(int(pid))
            if part is None:
                continue                                  # reported as a missing reference
            sec = sections.get(part.secid)
            if sec is not None and not isinstance(sec, want):
                errors.append(f"{kw.keyword} elements of part {int(pid)} need a "
                              f"{want.keyword} but SECID {part.secid} is a {sec.keyword}")
    return errors


def _part_nodes(keywords, pids: set[int]) -> NDArray[np.int64]:
    chunks = []
    for kw in keywords:
        if isinstance(kw, (ElementShell, ElementShellBeta, ElementBeam, ElementSolid,
                           ElementSeatbelt)):
            pid = np.broadcast_to(np.asarray(kw.pid), kw.eid.shape)
            sel = np.isin(pid, list(pids))
            if sel.any():
                chunks.append(kw.nodes[sel].ravel())
    return np.unique(np.concatenate(chunks)) if chunks else np.empty(0, np.int64)


def _check_reference_geometry(keywords, parts, materials, required) -> list[str]:
    fabric_pids = {pid for pid, p in parts.items()
                   if isinstance(materials.get(p.mid), MatFabric)}
    if not fabric_pids:
        return []
    refs = [kw for kw in keywords if isinstance(kw, AirbagReferenceGeometry)]
    if not refs:
        return (["*MAT_FABRIC parts " + ", ".join(map(str, sorted(fabric_pids)))
                 + " have no *AIRBAG_REFERENCE_GEOMETRY"] if required else [])
    listed = np.concatenate([r.nid for r in refs])
    nodes = _part_nodes(keywords, fabric_pids)
    missing = np.setdiff1d(nodes, listed)
    if missing.size:
        return [f"*AIRBAG_REFERENCE_GEOMETRY misses canopy (MAT_FABRIC) node(s) "
                f"{_show(missing)}"]
    return []


def _set_parts(keywords, sid: int, idtype: int | None) -> set[int]:
    from .tables import SetPartList
    if idtype == 1:
        return {sid}
    for kw in keywords:
        if isinstance(kw, SetPartList) and kw.sid == sid:
            return {int(p) for p in kw.parts}
    return set()


def _check_ammg(keywords, parts, sections, groups) -> list[str]:
    errors = []
    mm_parts = {pid for pid, p in parts.items()
                if isinstance(sections.get(p.secid), SectionSolid)
                and sections[p.secid].elform == _MMALE_ELFORM}
    membership: dict[int, list[int]] = defaultdict(list)
    for k, g in enumerate(groups, start=1):
        for pid in _set_parts(keywords, g.sid, g.idtype if g.idtype is not None else 0):
            membership[pid].append(k)
            if pid in parts and pid not in mm_parts:
                errors.append(f"*ALE_MULTI-MATERIAL_GROUP {k} holds part {pid}, which is not "
                              f"an ELFORM {_MMALE_ELFORM} ALE part")
    for pid in sorted(mm_parts):
        n = len(membership.get(pid, []))
        if n != 1:
            errors.append(f"ALE part {pid} (ELFORM {_MMALE_ELFORM}) is in {n} "
                          "*ALE_MULTI-MATERIAL_GROUP entries; it must be in exactly one")
    if mm_parts and not groups:
        errors.append("multi-material ALE parts exist but there is no "
                      "*ALE_MULTI-MATERIAL_GROUP")
    if any(isinstance(kw, InitialVolumeFractionGeometry) for kw in keywords) and not groups:
        errors.append("*INITIAL_VOLUME_FRACTION_GEOMETRY needs *ALE_MULTI-MATERIAL_GROUP")
    return errors


def _check_coupling(keywords, parts, sections) -> list[str]:
    errors = []
    for kw in keywords:
        if not isinstance(kw, ConstrainedLagrangeInSolid):
            continue
        if (kw.lstrstyp or 0) in (0, 1):
            for pid in _set_parts(keywords, kw.lstrsid, kw.lstrstyp or 0):
                sec = sections.get(parts[pid].secid) if pid in parts else None
                if sec is not None and not isinstance(sec, (SectionShell, SectionBeam)):
                    errors.append(f"{kw.keyword_line}: structure part {pid} is a "
                                  f"{sec.keyword} part, not a Lagrangian shell/beam part")
        # an S-ALE mesh part (*ALE_STRUCTURED_MESH DPID) has no *PART and is an ALE part
        sale_parts = {getattr(k, "dpid", None) for k in keywords
                      if k.keyword == "*ALE_STRUCTURED_MESH"}
        for pid in _set_parts(keywords, kw.alesid, kw.alestyp or 0):
            if pid not in parts and pid not in sale_parts:
                errors.append(f"{kw.keyword_line}: fluid part {pid} is neither a *PART nor "
                              "an *ALE_STRUCTURED_MESH part")
                continue
            sec = sections.get(parts[pid].secid) if pid in parts else None
            if sec is not None and not (isinstance(sec, SectionSolid)
                                        and sec.elform in (5, 6, 7, 11, 12)):
                errors.append(f"{kw.keyword_line}: fluid part {pid} is not an ALE solid part")
    return errors


def _check_text(rendered: RenderedDeck) -> list[str]:
    errors = []
    limit = MAX_LINE[rendered.long_format]
    for name, chunks in rendered.files.items():
        line_no = 0
        for c in chunks:
            buf = np.frombuffer(c, dtype=np.uint8) if isinstance(c, bytes) else c
            n_lines, first, first_len, n_long, non_ascii = _long_lines(buf, limit)
            if first >= 0:
                errors.append(f"{name} line {line_no + first + 1}: {first_len} columns, more "
                              f"than {limit} ({n_long} such line(s))")
            if non_ascii:
                errors.append(f"{name}: non-ASCII characters")
            line_no += n_lines
    return errors
