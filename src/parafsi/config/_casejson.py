"""``case.json``: the resolved case beside a deck or run (DESIGN contract 2).

Layout (see docs/formats.md)::

    {"format": "parafsi-case", "format_version": 1, "parafsi_version": "...",
     "case_id": "...", "unit_system": "kg-m-s", "case": {<CaseConfig.to_dict()>},
     "deck_checksum_sha256": "..." | null, ...extra keys of the writer}
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

from .._exceptions import ConfigError, ReadError
from .._io import atomic_write_json
from ._case import CaseConfig

__all__ = ["CASE_JSON", "read_case_json", "write_case_json"]

#: File name of the resolved case in deck and run directories.
CASE_JSON = "case.json"
_FORMAT = "parafsi-case"
_FORMAT_VERSION = 1


def write_case_json(directory: str | os.PathLike, cfg: CaseConfig, *,
                    deck_checksum_sha256: str | None = None,
                    extra: dict[str, Any] | None = None) -> Path:
    """Write ``directory/case.json`` atomically and return its path.

    Parameters
    ----------
    directory : str or os.PathLike
        Existing deck or run directory to write into.
    cfg : CaseConfig
        The resolved case; stored as ``cfg.to_dict()`` with its case id and unit system.
    deck_checksum_sha256 : str, optional
        SHA-256 hex digest of the deck the case belongs to; default: None (stored as null).
    extra : dict, optional
        Further top-level keys of the writer (JSON-serialisable); default: none.

    Raises
    ------
    ValueError
        When a key of ``extra`` would overwrite one of the core keys.
    """
    from .. import __version__

    doc: dict[str, Any] = {
        "format": _FORMAT,
        "format_version": _FORMAT_VERSION,
        "parafsi_version": __version__,
        "case_id": cfg.case_id,
        "unit_system": cfg.case.unit_system,
        "case": cfg.to_dict(),
        "deck_checksum_sha256": deck_checksum_sha256,
    }
    for key, value in (extra or {}).items():
        if key in doc:
            raise ValueError(f"write_case_json: extra key {key!r} would overwrite a core key")
        doc[key] = value
    return atomic_write_json(Path(directory) / CASE_JSON, doc)


def read_case_json(path: str | os.PathLike) -> tuple[CaseConfig, dict[str, Any]]:
    """Read a ``case.json`` (or the folder holding one): the case and the whole document.

    Parameters
    ----------
    path : str or os.PathLike
        A ``case.json`` file, or a directory containing one.

    Returns
    -------
    cfg : CaseConfig
        The case, validated again.
    doc : dict
        The whole JSON document (including the writer's extra keys).

    Raises
    ------
    ReadError
        When the file is missing, not JSON, not a parafsi case file of a supported
        format version, or holds an invalid case.
    """
    p = Path(path)
    if p.is_dir():
        p = p / CASE_JSON
    from .._io import read_utf8

    text = read_utf8(p, "case description", allow_empty=False)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as err:
        raise ReadError(f"{p} line {err.lineno}: not valid JSON ({err.msg}).") from err
    if not isinstance(doc, dict) or doc.get("format") != _FORMAT:
        raise ReadError(f"{p}: not a parafsi case file (expected \"format\": \"{_FORMAT}\").")
    if doc.get("format_version") != _FORMAT_VERSION:
        raise ReadError(f"{p}: case.json format_version {doc.get('format_version')!r} is not "
                        f"supported (this parafsi reads {_FORMAT_VERSION}).")
    try:
        cfg = CaseConfig.from_dict(doc["case"], source=str(p))
    except (KeyError, ConfigError) as err:
        raise ReadError(f"{p}: invalid case: {err}") from err
    _check_deck_digest(p, doc.get("deck_checksum_sha256"))
    return cfg, doc


#: The digest line of a parafsi main.k (``parafsi.lsdyna_decks.deck``), in its header.
_DECK_DIGEST_RE = re.compile(rb"^\$ sha256 ([0-9a-f]{64})\r?$", re.M)
_DECK_HEADER_BYTES = 4096


def _check_deck_digest(case_json: Path, recorded: Any) -> None:
    """Refuse a case.json beside a main.k of another deck (an interrupted or mixed rewrite)."""
    main = case_json.parent / "main.k"
    if not recorded or not main.is_file():
        return
    try:
        with open(main, "rb") as fh:
            head = fh.read(_DECK_HEADER_BYTES)
    except OSError as err:
        raise ReadError(f"Cannot read {str(main)!r}: {err.strerror or err}.") from err
    m = _DECK_DIGEST_RE.search(head)
    found = None if m is None else m.group(1).decode()
    if found != recorded:
        raise ReadError(
            f"{case_json.parent}: main.k (sha256 {found[:12] if found else 'missing'}) is not "
            f"the deck case.json describes (sha256 {str(recorded)[:12]}): the folder mixes "
            "two decks (an interrupted `parafsi decks` rerun?); rewrite it with parafsi "
            "decks.")
