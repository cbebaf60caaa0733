"""LS-DYNA keyword decks: declarative cards, the deck writer, the inflation builders, sweeps
and HPC job scripts.

Layers, bottom up:

* :mod:`.fields` - the card schema (:class:`Field`, :class:`Card`, :class:`Rows`, ...) and the
  one generic formatter; :mod:`._rows` its vectorised kernel for bulk tables;
* :mod:`.keywords`, :mod:`.tables` - one small dataclass per keyword;
* :mod:`.units` - the deck unit systems; :mod:`.deck` - :class:`Deck` (files, includes,
  header, checksum, automatic long format); :mod:`.check` - the referential-integrity checker;
* :mod:`.builders` - infinite- and finite-mass inflation decks from a case and its meshes;
* :mod:`.sweep`, :mod:`.jobs` - deck directories for a sweep, manifest.csv, Slurm and local
  job scripts.
"""

from __future__ import annotations

from ..units import DECK_UNIT_SYSTEMS as UNIT_SYSTEMS
from ..units import DIMENSIONS, UnitSystem
from ..units import deck_unit_system as unit_system
from ._base import Keyword, Record
from .builders import BUILDERS, build_deck, build_finite_mass_deck, build_infinite_mass_deck
from .check import CheckReport, check_deck
from .deck import MAIN_FILE, Deck, RenderedDeck, verify_checksum
from .fields import Card, Field, FieldOverflow, IdList, RefBy, Repeat, Rows, When
from .jobs import write_job_scripts
from .keywords import *  # noqa: F403  (each module's __all__ is the public list)
from .keywords import __all__ as _keyword_names
from .sweep import write_case_deck, write_sweep
from .tables import *  # noqa: F403
from .tables import __all__ as _table_names

__all__ = [
    "BUILDERS",
    "DIMENSIONS",
    "MAIN_FILE",
    "UNIT_SYSTEMS",
    "Card",
    "CheckReport",
    "Deck",
    "Field",
    "FieldOverflow",
    "IdList",
    "Keyword",
    "Record",
    "RefBy",
    "RenderedDeck",
    "Repeat",
    "Rows",
    "UnitSystem",
    "When",
    "build_deck",
    "build_finite_mass_deck",
    "build_infinite_mass_deck",
    "check_deck",
    "unit_system",
    "verify_checksum",
    "write_case_deck",
    "write_job_scripts",
    "write_sweep",
    *_keyword_names,
    *_table_names,
]
