"""The id plan and include-file names of every deck: one table, used by the deck builder and
the S-ALE air builder (``builders``, ``_sale_build``), recorded in case.json under "deck"."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from ..meshing.model import PART_IDS

__all__ = ["AIR_FILE", "IDS", "STRUCTURE_FILE"]

#: Include file names.
STRUCTURE_FILE = "structure.k"
AIR_FILE = "air.k"

#: The id plan of every deck (also recorded in case.json under "deck"). Parts keep the
#: mesh's part ids (parafsi.meshing.PART_IDS); each part has its own section and material
#: with the same id.
IDS: Mapping[str, int] = MappingProxyType({
    **{f"part_{k}": v for k, v in PART_IDS.items()},
    "part_riser": 7, "part_air_outflow": 8, "part_air_inflow": 9,
    "eos_air": PART_IDS["air"], "hourglass_air": PART_IDS["air"],
    "node_set_confluence": 1, "node_set_inflow": 2, "node_set_payload": 3,
    "part_set_canopy": 1, "part_set_air": 2, "part_set_structure": 3,
    "segment_set_nonreflecting": 1,
    "beam_set_line_ends": 1,
    "curve_gravity": 2, "curve_line_force": 3, "curve_riser_force": 4,
    "curve_inflow_x": 5, "curve_inflow_y": 6, "curve_inflow_z": 7, "curve_gravity_x": 8,
    "curve_ambient_energy": 9, "curve_ambient_volume": 10,
    "curve_radial_tape_force": 11, "curve_ring_tape_force": 12, "curve_porous_leakage": 13,
    "dbfsi_canopy": 1, "dbfsi_disk": 2, "dbfsi_band": 3,
    "cross_section_lines": 1,
})
