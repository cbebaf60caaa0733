"""Which LS-DYNA release has which keyword, card or field (``solver.release``).

:data:`RELEASE_FEATURES` is the table, one row per keyword, card or field that a release
older than ``since`` does not read, with its source. :func:`apply_release` runs on every
built deck: a row whose action is ``"omit"`` (an optimisation LS-DYNA can do without, like
OPTIMPP or OVERLAP) is left out of the deck for an older release; a row whose action is
``"refuse"`` (a field that changes the physics) raises :class:`~parafsi.ParameterError`
naming the keyword, the field, the release that introduced it and the chosen one.
:func:`release_violations` is the same rule as a check (used by
:func:`~.check.check_deck`), and :func:`release_table_markdown` the table in
docs/lsdyna_decks.md.

Sources: Altair's per-release LS-DYNA reader layouts in OpenRadioss
(``hm_cfg_files/config/CFG/Keyword971_R<x>/...``; a layout appears in the folder of the
release that changed it) and the keyword classes of ansys-dyna-core, generated from the
current manual. A release not named in a source is assumed to read what its predecessor
reads.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass

from .._exceptions import ParameterError
from ..config._sections import LSDYNA_RELEASES

__all__ = ["LSDYNA_RELEASES", "RELEASE_FEATURES", "ReleaseFeature", "apply_release",
           "release_key", "release_table_markdown", "release_violations"]

_OR = "OpenRadioss hm_cfg_files/config/CFG/"


@dataclass(frozen=True, slots=True)
class ReleaseFeature:
    """One keyword field (or the card it opens) and the first release that reads it.

    Parameters
    ----------
    keyword : str
        Keyword line it belongs to (``"*CONTROL_ALE"``).
    field : str
        The field (attribute name); for a whole optional card, its first field.
    since : str
        First release that reads it (``"R10.1"``).
    action : {"omit", "refuse"}
        What a deck for an older release does when the field is set: leave it out, or stop
        with an error.
    what : str
        Short description for the docs (``"card 4 (OPTIMPP)"``).
    source : str
        Where the release comes from.
    """

    keyword: str
    field: str
    since: str
    action: str
    what: str
    source: str


#: The release table (docs/lsdyna_decks.md section 11 shows it).
RELEASE_FEATURES: tuple[ReleaseFeature, ...] = (
    ReleaseFeature("*CONTROL_ALE", "dtmufac", "R9.3", "refuse", "card 3 field 8 (DTMUFAC)",
                   _OR + "Keyword971_R9.3/CONTROL_CARDS/control_ALE1.cfg (first layout with "
                   "DTMUFAC; the R8.0 card 3 ends at PDIFMX)"),
    ReleaseFeature("*CONTROL_ALE", "optimpp", "R10.1", "omit", "card 4 (OPTIMPP)",
                   _OR + "Keyword971_R10.1/CONTROL_CARDS/control_ALE1.cfg (first layout with "
                   "a 4th card; R9.3 has 3 cards)"),
    ReleaseFeature("*CONTROL_ALE", "ialedr", "R11.1", "refuse", "card 4 field 2 (IALEDR)",
                   _OR + "Keyword971_R11.1/CONTROL_CARDS/control_ALE1.cfg (card 4 = OPTIMPP "
                   "IALEDR BNDFLX; R10.1 has OPTIMPP only)"),
    ReleaseFeature("*CONTROL_ALE", "bndflx", "R11.1", "refuse", "card 4 field 3 (BNDFLX)",
                   _OR + "Keyword971_R11.1/CONTROL_CARDS/control_ALE1.cfg"),
    ReleaseFeature("*CONTROL_MPP_DECOMPOSITION_DISTRIBUTE_ALE_ELEMENTS", "overlap", "R12.0",
                   "omit", "card 1 (OVERLAP)",
                   "ansys-dyna-core keyword class (current manual) and the deck review "
                   "(section 3m): OVERLAP is an R12 addition; older releases read the "
                   "keyword without a card"),
    ReleaseFeature("*CONTROL_ENERGY", "irgen", "R11.1", "refuse", "field 5 (IRGEN)",
                   _OR + "Keyword971_R11.1/CONTROL_CARDS/control_energy.cfg (HGEN RWEN "
                   "SLNTEN RYLEN IRGEN)"),
    ReleaseFeature("*ALE_STRUCTURED_MULTI-MATERIAL_GROUP", "ammgnm", "R13.0", "refuse",
                   "the keyword (S-ALE air, air_box.mesh = 'structured')",
                   "Oasys PRIMER 22.1 manual, 'ALE': the keyword was introduced with Ansys "
                   "LS-DYNA R13 (mid 2021); parafsi.lsdyna_decks.sale"),
)


def release_key(release: str) -> tuple[int, int]:
    """``"R13.1"`` -> ``(13, 1)`` for ordering.

    Parameters
    ----------
    release : str
        ``R<major>.<minor>``.

    Returns
    -------
    tuple of int
    """
    m = re.fullmatch(r"R(\d+)\.(\d+)", release)
    if m is None:
        raise ParameterError(f"LS-DYNA release {release!r} must look like R13.1 (one of "
                             f"{', '.join(LSDYNA_RELEASES)}).")
    return int(m.group(1)), int(m.group(2))


def _older(release: str, since: str) -> bool:
    return release_key(release) < release_key(since)


def _matches(kw, feature: ReleaseFeature) -> bool:
    return kw.keyword == feature.keyword and hasattr(kw, feature.field)


def release_violations(deck, release: str) -> list[str]:
    """Fields set in ``deck`` that ``release`` does not read (empty list: none).

    Parameters
    ----------
    deck : Deck
        The keywords.
    release : str
        Target release (``"R13.1"``).

    Returns
    -------
    list of str
        One message per field.
    """
    out = []
    for _, kw in deck.keywords():
        for feat in RELEASE_FEATURES:
            if (_matches(kw, feat) and getattr(kw, feat.field) is not None
                    and _older(release, feat.since)):
                out.append(f"{kw.keyword_line} {feat.what} exists from LS-DYNA {feat.since}; "
                           f"the deck targets {release} (solver.release)")
    return out


def apply_release(deck, release: str) -> list[str]:
    """Leave out of ``deck`` (in place) what ``release`` does not read; refuse the rest.

    Parameters
    ----------
    deck : Deck
        The built deck; its keywords are replaced in place.
    release : str
        Target release (``"R13.1"``).

    Returns
    -------
    list of str
        What was left out (for case.json), e.g. ``"*CONTROL_ALE card 4 (OPTIMPP)"``.

    Raises
    ------
    ParameterError
        When a field with action ``"refuse"`` is set and ``release`` is older than its
        ``since``.
    """
    release_key(release)
    omitted: list[str] = []
    for name, kws in deck.files.items():
        for i, kw in enumerate(kws):
            for feat in RELEASE_FEATURES:
                if not (_matches(kw, feat) and getattr(kw, feat.field) is not None
                        and _older(release, feat.since)):
                    continue
                if feat.action == "refuse":
                    raise ParameterError(
                        f"{kw.keyword_line} {feat.what} = {getattr(kw, feat.field)!r} needs "
                        f"LS-DYNA {feat.since} or newer; solver.release is {release}. Set "
                        f"solver.release to {feat.since} or newer, or do not set the field "
                        f"(source: {feat.source}).")
                kw = dataclasses.replace(kw, **{feat.field: None})
                omitted.append(f"{feat.keyword} {feat.what}")
            kws[i] = kw
        deck.files[name] = kws
    return omitted


def release_table_markdown() -> str:
    """The release table as a Markdown table (docs/lsdyna_decks.md).

    Returns
    -------
    str
        Header and one row per :data:`RELEASE_FEATURES` entry.
    """
    rows = ["| keyword | card / field | first release | older release | source |",
            "|---|---|---|---|---|"]
    for f in RELEASE_FEATURES:
        act = "left out" if f.action == "omit" else "refused (error)"
        rows.append(f"| {f.keyword} | {f.what} | {f.since} | {act} | {f.source} |")
    return "\n".join(rows) + "\n"
