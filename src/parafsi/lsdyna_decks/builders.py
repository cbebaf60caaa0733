"""Inflation decks of both cases from one case and its meshes.

:func:`build_deck` dispatches on ``cfg.case.kind`` through :data:`BUILDERS`:

* ``infinite_mass`` (wind tunnel): confluence node fixed (*BOUNDARY_SPC_SET, reaction in
  spcforc); the whole box starts with the free-stream velocity (plane container of
  *INITIAL_VOLUME_FRACTION_GEOMETRY) and the inflow faces (those the inclined wind enters
  through) keep it (*BOUNDARY_PRESCRIBED_MOTION_SET, all three components); outflow and side
  faces are non-reflecting; no gravity; a payload in the mesh is ignored.
* ``finite_mass`` (airdrop, earth frame): rigid payload (*MAT_RIGID + *PART_INERTIA with the
  case's mass and solid-cylinder inertia) carrying the lines; structure at the deployment
  speed (*INITIAL_VELOCITY_GENERATION), air at rest; gravity on the structure only
  (*LOAD_BODY_Z + *LOAD_BODY_PARTS); the ALE mesh translates with the payload's
  mass-averaged velocity (*ALE_REFERENCE_SYSTEM_GROUP PRTYPE 4, no expansion, no rotation);
  every box face non-reflecting.

Both share the canopy (*MAT_FABRIC membranes with *AIRBAG_REFERENCE_GEOMETRY holding every
canopy node at its constructed position), the lines and tapes (cables or seatbelts), the
air (*MAT_NULL + ideal-gas *EOS_LINEAR_POLYNOMIAL on ELFORM 11 solids, one
*ALE_MULTI-MATERIAL_GROUP), the penalty coupling and the output requests. Every SI value of
the case is converted once into the deck unit system. docs/lsdyna_decks.md lists every card
and every default with its source.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._exceptions import ParameterError
from ..meshing.material_axes import warp_angles_deg
from ..meshing.model import PART_IDS, AirBoxMesh, StructureMesh
from ..units import UnitSystem
from ..units import deck_unit_system as unit_system
from . import keywords as K
from . import tables as T
from ._air import air_internal_energy_pa, air_material_cards
from ._ids import AIR_FILE, IDS, STRUCTURE_FILE
from ._sale_build import (
    sale_air,
    sale_fill_velocity,
    sale_inflow_nodes,
    sale_mesh,
    sale_nonreflecting,
)
from .cost import estimate_cost
from .deck import Deck
from .porosity import porous_leakage_curve
from .releases import apply_release
from .sale import air_mesh_bytes, check_structured_release

__all__ = ["BUILDERS", "IDS", "build_deck", "build_empty_tunnel_deck",
           "build_finite_mass_deck", "build_infinite_mass_deck", "coupling_nquad"]

#: SECTION_SOLID AET of the ambient layers: 3 pressure outflow, 4 pressure inflow.
AET_OUTFLOW, AET_INFLOW = 3, 4
#: Automatic NQUAD range: 2 (LS-DYNA's own default) to 6 (cost grows as NQUAD^2).
NQUAD_RANGE = (2, 6)
#: Payload rigid-body contact stiffness only (mass and inertia come from *PART_INERTIA):
#: steel, E = 210 GPa, nu = 0.3.
PAYLOAD_MODULUS_PA = 2.1e11
PAYLOAD_POISSON = 0.3
#: Thickness given to the payload's rigid shells (their mass is overridden) [m].
PAYLOAD_SHELL_THICKNESS_M = 1.0e-3
#: Largest strain of the linear seatbelt force-strain curve (beyond it LS-DYNA extrapolates).
SEATBELT_CURVE_STRAIN = 1.0
#: Directions whose free-stream component is below this fraction are not inflow faces.
_INFLOW_TOL = 1e-9
#: BINARY flag of the ASCII databases by ``run.history_files``.
_BINARY = {"ascii": 1, "binout": 2, "both": 3}


@dataclass(frozen=True, slots=True)
class _Numbering:
    """Deck ids of the structure and air-box nodes and elements."""

    n_struct: int
    air_node_offset: int

    def struct_nodes(self, idx: NDArray[np.int64]) -> NDArray[np.int64]:
        return np.asarray(idx, np.int64) + 1

    def air_nodes(self, idx: NDArray[np.int64]) -> NDArray[np.int64]:
        return np.asarray(idx, np.int64) + (self.air_node_offset + 1)


def coupling_nquad(cfg, structure: StructureMesh, air_box: AirBoxMesh) -> int:
    """CLIS NQUAD: the configured value, or ``ceil(k h_seg / h_ale)`` clipped to [2, 6]
    with ``k = solver.coupling_points_per_cell``, ``h_seg`` the longest canopy element edge
    (reference shape, i.e. the inflated size) and ``h_ale`` the core cell size, so that the
    coupling points are at most ``1/k`` of an ALE cell apart.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case; ``solver.coupling_nquad`` (a positive value is returned as is) and
        ``solver.coupling_points_per_cell`` (``k``) are read.
    structure : StructureMesh
        The structure mesh; the longest edge of its canopy parts (disk, band) in the
        reference shape gives ``h_seg`` [m].
    air_box : AirBoxMesh
        The ALE air box; its core cell size gives ``h_ale`` [m].

    Returns
    -------
    int
        NQUAD, the number of coupling points per canopy element edge.
    """
    if cfg.solver.coupling_nquad:
        return int(cfg.solver.coupling_nquad)
    h_seg = _longest_canopy_edge_m(structure)
    h_ale = air_box.cell_size_stats()["core_cell_size_m"]
    n = math.ceil(cfg.solver.coupling_points_per_cell * h_seg / h_ale - 1e-9)
    return int(min(max(n, NQUAD_RANGE[0]), NQUAD_RANGE[1]))


def _longest_canopy_edge_m(structure: StructureMesh) -> float:
    pts = structure.reference_points_m
    longest = 0.0
    for name in ("disk", "band"):
        if not structure.has_part(name):
            continue
        c = structure.part(name).cells
        edges = pts[np.roll(c, -1, axis=1)] - pts[c]
        longest = max(longest, float(np.sqrt((edges**2).sum(axis=2)).max()))
    return longest


def _inflow_direction(cfg) -> NDArray[np.float64]:
    a = cfg.flow.angle_of_attack_rad
    return np.array([math.sin(a), 0.0, math.cos(a)])


def _canopy_parts(structure: StructureMesh) -> list[str]:
    return [n for n in ("disk", "band") if structure.has_part(n)]


def _line_end_cells(structure: StructureMesh) -> NDArray[np.int64]:
    """Index (in the "lines" part) of each line's element at the confluence node."""
    cells = structure.part("lines").cells
    lookup = {tuple(sorted(map(int, c))): k for k, c in enumerate(cells)}
    out = []
    for path in structure.line_paths:
        key = tuple(sorted((int(path[-2]), int(path[-1]))))
        if key not in lookup:
            raise ParameterError("StructureMesh: the last segment of a line path is not an "
                                 "element of part 'lines'.")
        out.append(lookup[key])
    return np.array(out, np.int64)


class _Builder:
    """Shared state of one deck build: case, meshes, units, numbering, the deck."""

    def __init__(self, cfg, structure: StructureMesh, air_box: AirBoxMesh) -> None:
        self.cfg = cfg
        self.s = structure
        self.box = air_box
        self.us: UnitSystem = unit_system(cfg.case.unit_system)
        self.num = _Numbering(n_struct=structure.n_nodes, air_node_offset=structure.n_nodes)
        self.finite = cfg.case.kind == "finite_mass"
        self.empty = cfg.case.kind == "empty_tunnel"
        self.binary = _BINARY[cfg.run.history_files]
        self.deck = Deck(title=f"parafsi {cfg.case.kind.replace('_', ' ')} inflation: "
                               f"{cfg.case_id}"[:80],
                         units=self.us, case_id=cfg.case_id,
                         notes=(f"case kind: {cfg.case.kind}",))
        self.element_ids: dict[str, NDArray[np.int64]] = {}
        self.info: dict[str, Any] = {}
        # S-ALE: LS-DYNA generates the air grid from control points (lsdyna_decks.sale)
        self.structured = cfg.air_box.mesh == "structured"
        if self.structured:
            check_structured_release(cfg.solver.release)
            if not self.finite and cfg.solver.inflow == "ambient":
                raise ParameterError(
                    f"{cfg.case_id}: solver.inflow = 'ambient' (an AET 4 element layer) has "
                    "no S-ALE form here; use solver.inflow = 'prescribed_velocity' with "
                    "air_box.mesh = 'structured', or air_box.mesh = 'explicit'.")

    # unit conversion, once per value
    def u(self, value: float, dim: str) -> float:
        return self.us.to_deck(value, dim)

    @property
    def end_time_s(self) -> float:
        return (self.cfg.run.empty_tunnel_end_time_s if self.empty
                else self.cfg.run.end_time_s)

    @property
    def structure_parts(self) -> list[str]:
        names = [n for n in self.s.part_names if n != "payload" or self.finite]
        return names + (["riser"] if self.riser is not None else [])

    @property
    def riser(self) -> tuple[int, int] | None:
        """(confluence index, payload attachment index) when a riser element is needed."""
        if not (self.finite and self.s.has_part("payload")):
            return None
        a, b = self.s.confluence_node, int(self.s.node_set("payload_top_centre")[0])
        gap = float(np.linalg.norm(self.s.points_m[a] - self.s.points_m[b]))
        return (a, b) if gap > 1e-9 else None

    # --- assembly ----------------------------------------------------------------------------
    def build(self) -> Deck:
        if self.finite and not self.s.has_part("payload"):
            raise ParameterError(f"{self.cfg.case_id}: a finite_mass deck needs the payload "
                                 "in the structure mesh (build_structure_mesh(cfg) adds it "
                                 "for finite_mass cases).")
        self.info["cost"] = estimate_cost(self.cfg, None if self.empty else self.s, self.box)
        self.controls()
        if not self.empty:
            self.canopy()
            self.lines()
        if self.finite:
            self.payload()
        self.air()
        if not self.empty:
            self.coupling()
        self.mesh()
        if self.finite:
            self.finite_mass_conditions()
        else:
            self.infinite_mass_conditions()
        self.outputs()
        self.info["release"] = {"target": self.cfg.solver.release,
                                "left_out": apply_release(self.deck, self.cfg.solver.release)}
        self.deck.info.update(self.info)
        return self.deck

    def controls(self) -> None:
        cfg, d = self.cfg, self.deck
        sv = cfg.solver
        d.add(K.ControlTermination(endtim=self.u(self.end_time_s, "time"),
                                   nosol=1 if cfg.run.initialization_only else None))
        dt2ms = (-self.u(sv.mass_scaling_timestep_s, "time") if sv.mass_scaling_timestep_s
                 else None)
        d.add(K.ControlTimestep(tssfac=sv.timestep_scale_factor, dt2ms=dt2ms))
        d.add(K.ControlAle(dct=sv.ale_dct, nadv=1, meth=sv.ale_advection, afac=sv.ale_afac,
                           pref=self.u(cfg.flow.pressure_pa, "pressure"), optimpp=1))
        d.add(K.ControlEnergy(hgen=2, rwen=2, slnten=2, rylen=2))
        # no *CONTROL_SHELL: ESORT stays 0 (off), the membranes keep their formulation on
        # degenerate quads; the mesher writes none in the canopy (docs/lsdyna_decks.md)
        d.add(K.ControlBulkViscosity(q1=sv.bulk_viscosity_q1, q2=sv.bulk_viscosity_q2, type=1))
        d.add(K.ControlMppDecompositionDistributeAleElements(overlap=None if self.empty
                                                             else 1))

    def canopy(self) -> None:
        f = self.cfg.fabric
        for name in _canopy_parts(self.s):
            pid = PART_IDS[name]
            self.deck.add(
                K.Part(heading=f"canopy {name} (MAT_FABRIC membrane)", pid=pid, secid=pid,
                       mid=pid),
                K.SectionShell(secid=pid, elform=f.shell_formulation, nip=1,
                               t1=self.u(f.thickness_m, "length"),
                               t2=self.u(f.thickness_m, "length"),
                               t3=self.u(f.thickness_m, "length"),
                               t4=self.u(f.thickness_m, "length")),
                K.MatFabric(mid=pid, ro=self.u(f.density_kg_m3, "density"),
                            ea=self.u(f.youngs_modulus_pa, "pressure"),
                            eb=self.u(f.youngs_modulus_pa, "pressure"),
                            prba=f.poisson_ratio, prca=f.poisson_ratio,
                            gab=self.u(f.shear_modulus_pa, "pressure"),
                            cse=1.0 if f.compression_elimination else 0.0, damp=f.damping,
                            aopt=0.0, form=f.formulation, fvopt=0))
        self.deck.add(T.SetPartList(title="canopy (disk and band)", sid=IDS["part_set_canopy"],
                                    parts=np.array([PART_IDS[n] for n in
                                                    _canopy_parts(self.s)])))

    def _line_material(self, pid: int, area_m2: float, title: str) -> None:
        ln = self.cfg.lines
        if ln.model == "cable":
            self.deck.add(
                K.Part(heading=title, pid=pid, secid=pid, mid=pid),
                K.SectionBeam(secid=pid, elform=6, ca=self.u(area_m2, "area"), offset=0.0),
                K.MatCableDiscreteBeam(mid=pid, ro=self.u(ln.density_kg_m3, "density"),
                                       e=self.u(ln.youngs_modulus_pa, "pressure")))
            return
        # lines and tapes share one force-strain curve (same cord); the riser has its own
        curve = IDS["curve_riser_force"] if pid == IDS["part_riser"] else IDS["curve_line_force"]
        ea = self.u(ln.youngs_modulus_pa * area_m2, "force")
        self.deck.add(
            K.Part(heading=title, pid=pid, secid=pid, mid=pid),
            K.SectionSeatbelt(secid=pid, area=self.u(area_m2, "area")),
            K.MatSeatbelt(mid=pid, mpul=self.u(ln.density_kg_m3 * area_m2, "mass_per_length"),
                          llcid=curve, ulcid=curve))
        if curve not in {c.lcid for c in self.deck.find(T.DefineCurve)}:
            self.deck.add(T.DefineCurve(lcid=curve, title=f"{title}: force vs engineering "
                                                          "strain",
                                        a1=np.array([0.0, SEATBELT_CURVE_STRAIN]),
                                        o1=np.array([0.0, ea * SEATBELT_CURVE_STRAIN])))

    def lines(self) -> None:
        ln = self.cfg.lines
        self._line_material(PART_IDS["lines"], ln.cross_section_area_m2,
                            f"suspension lines ({ln.model})")
        if self.s.has_part("tapes"):
            self._tape_material(PART_IDS["tapes"], "radial",
                                f"radial seam tapes from skirt to vent ({ln.model})")
        if self.s.has_part("ring_tapes"):
            self._tape_material(PART_IDS["ring_tapes"], "ring",
                                "ring tapes: vent band + disk edge + band top + skirt "
                                f"({ln.model})")
        if self.riser is not None:
            area = ln.riser_cross_section_area_m2 or ln.count * ln.cross_section_area_m2
            self._line_material(IDS["part_riser"], area, f"riser ({ln.model})")
        self.line_damping()

    def _tape_material(self, pid: int, family: str, title: str) -> None:
        """Tapes: cables of section CA = width x thickness whose density and modulus give the
        case's mass per length and EA exactly (or seatbelts with MPUL and an EA curve)."""
        t = self.cfg.tapes
        area = t.cross_section_area_m2(family)
        ea = getattr(t, f"{family}_stiffness_n")
        mpl = getattr(t, f"{family}_mass_per_length_kg_m")
        if self.cfg.lines.model == "cable":
            self.deck.add(
                K.Part(heading=title, pid=pid, secid=pid, mid=pid),
                K.SectionBeam(secid=pid, elform=6, ca=self.u(area, "area"), offset=0.0),
                K.MatCableDiscreteBeam(mid=pid, ro=self.u(mpl / area, "density"),
                                       e=self.u(ea / area, "pressure")))
            return
        curve = IDS[f"curve_{family}_tape_force"]
        self.deck.add(
            K.Part(heading=title, pid=pid, secid=pid, mid=pid),
            K.SectionSeatbelt(secid=pid, area=self.u(area, "area")),
            K.MatSeatbelt(mid=pid, mpul=self.u(mpl, "mass_per_length"), llcid=curve,
                          ulcid=curve),
            T.DefineCurve(lcid=curve, title=f"{family} tapes: force vs engineering strain",
                          a1=np.array([0.0, SEATBELT_CURVE_STRAIN]),
                          o1=np.array([0.0, self.u(ea, "force") * SEATBELT_CURVE_STRAIN])))

    def line_damping(self) -> None:
        """*DAMPING_PART_STIFFNESS on every line and tape part (stiffness-weighted Rayleigh
        damping against the undamped cable oscillation and snap loads)."""
        coef = self.cfg.tapes.damping
        if not coef:
            return
        pids = [PART_IDS[n] for n in ("lines", "tapes", "ring_tapes") if self.s.has_part(n)]
        if self.riser is not None:
            pids.append(IDS["part_riser"])
        for pid in pids:
            self.deck.add(K.DampingPartStiffness(pid=pid, coef=coef))
        self.info["line_damping"] = {"parts": pids, "coef": coef}

    def payload(self) -> None:
        p, pid = self.cfg.payload, PART_IDS["payload"]
        cells = self.s.part("payload").cells
        pts = self.s.points_m
        # surface area of the rigid shells, so that their nominal mass equals the payload's
        a, b, c = pts[cells[:, 0]], pts[cells[:, 1]], pts[cells[:, 2]]
        d4 = pts[cells[:, 3]]
        area = 0.5 * (np.linalg.norm(np.cross(b - a, c - a), axis=1)
                      + np.linalg.norm(np.cross(c - a, d4 - a), axis=1)).sum()
        rho = p.mass_kg / (area * PAYLOAD_SHELL_THICKNESS_M)
        m, r, h = p.mass_kg, p.radius_m, p.height_m
        z_cg = -(p.riser_length_m + 0.5 * h)
        i_axis = 0.5 * m * r**2                       # solid cylinder about its axis
        i_trans = m * (3.0 * r**2 + h**2) / 12.0      # about a diameter through the CG
        v = -self.cfg.flow.speed_m_s * _inflow_direction(self.cfg)
        self.deck.add(
            K.PartInertia(heading="payload (rigid cylinder with PART_INERTIA)", pid=pid,
                          secid=pid, mid=pid, xc=0.0, yc=0.0, zc=self.u(z_cg, "length"),
                          tm=self.u(m, "mass"), ixx=self.u(i_trans, "inertia"),
                          iyy=self.u(i_trans, "inertia"), izz=self.u(i_axis, "inertia"),
                          ixy=0.0, ixz=0.0, iyz=0.0,
                          vtx=self.u(v[0], "velocity"), vty=0.0, vtz=self.u(v[2], "velocity")),
            K.SectionShell(secid=pid, elform=2, t1=self.u(PAYLOAD_SHELL_THICKNESS_M, "length")),
            K.MatRigid(mid=pid, ro=self.u(rho, "density"),
                       e=self.u(PAYLOAD_MODULUS_PA, "pressure"), pr=PAYLOAD_POISSON))
        self.deck.add(T.SetNodeList(title="payload nodes", sid=IDS["node_set_payload"],
                                    nodes=self.num.struct_nodes(self.s.node_set("payload"))))
        if self.riser is None:
            self.deck.add(K.ConstrainedExtraNodesSet(pid=pid, nsid=IDS["node_set_confluence"]))
        self.info["payload"] = {"mass_kg": m, "centre_of_mass_m": [0.0, 0.0, z_cg],
                                "inertia_kg_m2": {"ixx": i_trans, "iyy": i_trans,
                                                  "izz": i_axis}}

    @property
    def ambient_parts(self) -> dict[str, int]:
        """Ambient air layers of this deck: name -> AET (infinite mass and empty tunnel)."""
        if self.finite or self.structured:
            return {}                        # S-ALE: NONREFL mesh faces instead (sale.py)
        sv, out = self.cfg.solver, {}
        if sv.outflow == "ambient":
            out["air_outflow"] = AET_OUTFLOW
        if sv.inflow == "ambient":
            out["air_inflow"] = AET_INFLOW
        return out

    def air_cell_parts(self) -> NDArray[np.int64] | int:
        """Part id of every air cell: the ambient layers (outflow face layer, inflow face
        layers) get their own parts; a cell on both is an inflow cell."""
        amb = self.ambient_parts
        if not amb:
            return PART_IDS["air"]
        nx, ny, nz = self.box.shape
        pid = np.full((nz, ny, nx), PART_IDS["air"], np.int64)
        if "air_outflow" in amb:
            pid[-1] = IDS["part_air_outflow"]
        if "air_inflow" in amb:
            for face in self._box_faces()[0]:
                sel = {"inflow": (0, slice(None), slice(None)),
                       "side_xmin": (slice(None), slice(None), 0),
                       "side_xmax": (slice(None), slice(None), -1)}[face]
                pid[sel] = IDS["part_air_inflow"]
        return pid.ravel()

    def air(self) -> None:
        if self.structured:
            return sale_air(self)
        sv, pid = self.cfg.solver, PART_IDS["air"]
        e0 = air_internal_energy_pa(self.cfg)
        hg = IDS["hourglass_air"]
        self.deck.add(K.Hourglass(hgid=hg, ihq=sv.air_hourglass_type,
                                  qm=sv.air_hourglass_coefficient))
        air_parts = [pid, *(IDS[f"part_{n}"] for n in self.ambient_parts)]
        self.deck.add(
            K.Part(heading="air (multi-material ALE)", pid=pid, secid=pid, mid=pid,
                   eosid=IDS["eos_air"], hgid=hg),
            K.SectionSolid(secid=pid, elform=11),
            *air_material_cards(self),
            K.AleMultiMaterialGroup(groups=(K.AmmgEntry(sid=IDS["part_set_air"], idtype=0),)),
            T.SetPartList(title="air (every air part)", sid=IDS["part_set_air"],
                          parts=np.array(air_parts)))
        for name, aet in self.ambient_parts.items():
            apid = IDS[f"part_{name}"]
            what = "pressure outflow" if aet == AET_OUTFLOW else "pressure inflow"
            self.deck.add(
                K.Part(heading=f"air ambient {what} layer (AET {aet})", pid=apid,
                       secid=apid, mid=pid, eosid=IDS["eos_air"], hgid=hg),
                K.SectionSolid(secid=apid, elform=11, aet=aet),
                K.BoundaryAmbientEos(pid=apid, lc1=IDS["curve_ambient_energy"],
                                     lc2=IDS["curve_ambient_volume"]))
        if self.ambient_parts:
            until = self.u(10.0 * self.end_time_s, "time")
            self.deck.add(
                T.DefineCurve.constant(IDS["curve_ambient_energy"], self.u(e0, "pressure"),
                                       until=until, title="ambient internal energy per "
                                                          "reference volume E0"),
                T.DefineCurve.constant(IDS["curve_ambient_volume"], 1.0, until=until,
                                       title="ambient relative volume (1: rho0)"))

    def coupling(self) -> None:
        sv = self.cfg.solver
        nquad = coupling_nquad(self.cfg, self.s, self.box)
        porous = porous_leakage_curve(self.cfg, self.us, IDS["curve_porous_leakage"])
        if porous is not None:
            self.deck.add(porous)
            self.info["porous_leakage"] = {
                "permeability_cfm_ft2": self.cfg.fabric.permeability_cfm_ft2,
                "test_pressure_pa": self.cfg.fabric.permeability_test_pressure_pa,
                "curve": IDS["curve_porous_leakage"]}
        self.deck.add(K.ConstrainedLagrangeInSolid(
            lstrsid=IDS["part_set_canopy"], alesid=PART_IDS["air"], lstrstyp=0, alestyp=1,
            nquad=nquad, ctype=sv.coupling_type, direc=sv.coupling_direction, mcoup=0,
            start=0.0, pfac=sv.coupling_pfac, frcmin=sv.coupling_frcmin,
            ileak=sv.coupling_ileak, pleak=sv.coupling_pleak, ipenchk=1,
            lcidpor=None if porous is None else IDS["curve_porous_leakage"]))
        self.info["coupling_nquad"] = nquad
        if sv.self_contact:
            self.deck.add(K.ContactAutomaticSingleSurface(
                ssid=IDS["part_set_canopy"], sstyp=2,
                sst=self.u(self.cfg.mesh.contact_thickness_m, "length"), soft=2, ignore=1))

    # --- mesh (include files) -------------------------------------------------------------------
    def mesh(self) -> None:
        s, us, num = self.s, self.us, self.num
        if self.empty:
            return self._air_mesh(1)
        names = [n for n in s.part_names if n != "payload" or self.finite]
        used = np.unique(np.concatenate([s.part(n).cells.ravel() for n in names]))
        self.deck.add(T.Node(nid=num.struct_nodes(used),
                             xyz=us.to_deck_array(s.points_m[used], "length")),
                      file=STRUCTURE_FILE)
        # element ids follow every part of the mesh (and one id for a riser) whether or not
        # this kind writes it, so both kinds number the same mesh the same way
        next_eid = 1
        line_kw = T.ElementBeam if self.cfg.lines.model == "cable" else T.ElementSeatbelt
        for name in s.part_names:
            part = s.part(name)
            eids = np.arange(next_eid, next_eid + part.n_cells, dtype=np.int64)
            next_eid += part.n_cells
            if name not in names:
                continue
            self.element_ids[name] = eids
            conn = num.struct_nodes(part.cells)
            if name in _canopy_parts(s):
                # warp along each gore's centreline: BETA from edge N1 -> N2 (AOPT = 0)
                beta = warp_angles_deg(s, name, self.cfg.geometry.n_gores)
                self.deck.add(T.ElementShellBeta(eid=eids, pid=PART_IDS[name], nodes=conn,
                                                 beta=beta), file=STRUCTURE_FILE)
                continue
            kw = T.ElementShell if part.cell_type == "quad" else line_kw
            self.deck.add(kw(eid=eids, pid=PART_IDS[name], nodes=conn), file=STRUCTURE_FILE)
        riser_eid = next_eid
        next_eid += 1
        if self.riser is not None:
            eid = np.array([riser_eid], np.int64)
            self.element_ids["riser"] = eid
            self.deck.add(line_kw(eid=eid, pid=IDS["part_riser"],
                                  nodes=num.struct_nodes(np.array([self.riser]))),
                          file=STRUCTURE_FILE)
        canopy = s.node_set("canopy")
        self.deck.add(T.AirbagReferenceGeometry(
            nid=num.struct_nodes(canopy),
            xyz=us.to_deck_array(s.reference_points_m[canopy], "length")), file=STRUCTURE_FILE)
        self._air_mesh(next_eid)

    def _air_mesh(self, next_eid: int) -> None:
        if self.structured:
            return sale_mesh(self, next_eid)
        # air box, written layer by layer would be possible; one block keeps the deck simple
        box, num, us = self.box, self.num, self.us
        self.deck.add(T.Node(nid=num.air_nodes(np.arange(box.n_nodes)),
                             xyz=us.to_deck_array(box.points_m(), "length")), file=AIR_FILE)
        air_eids = np.arange(next_eid, next_eid + box.n_cells, dtype=np.int64)
        self.element_ids["air"] = air_eids[[0, -1]]
        self.deck.add(T.ElementSolid(eid=air_eids, pid=self.air_cell_parts(),
                                     nodes=num.air_nodes(box.cells())), file=AIR_FILE)
        self.info["element_id_ranges"] = {k: [int(v[0]), int(v[-1])]
                                          for k, v in self.element_ids.items()}
        self.info["air_mesh"] = {"kind": "explicit", "cells": box.n_cells,
                                 "nodes": box.n_nodes, "bytes_by_choice": air_mesh_bytes(box)}

    # --- case-specific conditions ---------------------------------------------------------------
    def _box_faces(self) -> tuple[list[str], list[str]]:
        """(inflow faces, other faces) for the free-stream direction (outward normals)."""
        u = _inflow_direction(self.cfg)
        normals = {"inflow": (2, -1.0), "outflow": (2, 1.0), "side_xmin": (0, -1.0),
                   "side_xmax": (0, 1.0), "side_ymin": (1, -1.0), "side_ymax": (1, 1.0)}
        inflow = [f for f, (ax, sign) in normals.items() if sign * u[ax] < -_INFLOW_TOL]
        return inflow, [f for f in normals if f not in inflow]

    def _confluence_set(self) -> None:
        self.deck.add(T.SetNodeList(title="confluence point", sid=IDS["node_set_confluence"],
                                    nodes=self.num.struct_nodes(
                                        np.array([self.s.confluence_node]))))

    def _nonreflecting(self, faces: list[str]) -> None:
        if self.structured:
            return sale_nonreflecting(self, faces)
        seg = np.concatenate([self.box.face_segments(f) for f in faces])
        self.deck.add(T.SetSegment(title="non-reflecting faces: " + " ".join(faces),
                                   sid=IDS["segment_set_nonreflecting"],
                                   nodes=self.num.air_nodes(seg)), file=AIR_FILE)
        self.deck.add(K.BoundaryNonReflecting(ssid=IDS["segment_set_nonreflecting"]))

    def _inflow_curve(self, lcid: int, value: float, title: str) -> None:
        """Curve ``lcid``: 0 -> ``value`` (deck units) over the ramp, then constant."""
        ramp = self.u(self.cfg.run.inflow_ramp_s, "time")
        until = self.u(10.0 * self.end_time_s, "time")
        if ramp > 0:
            a, o = np.array([0.0, ramp, until]), np.array([0.0, value, value])
        else:
            a, o = np.array([0.0, until]), np.array([value, value])
        self.deck.add(T.DefineCurve(lcid=lcid, title=title, a1=a, o1=o))

    def _inflow_nodes(self, inflow: list[str]) -> NDArray[np.int64]:
        """Nodes whose velocity is prescribed: the inflow faces, or every node of the
        ambient inflow layer."""
        if "air_inflow" not in self.ambient_parts:
            return np.unique(np.concatenate([self.box.face_nodes(f) for f in inflow]))
        cells = self.box.cells()[self.air_cell_parts() == IDS["part_air_inflow"]]
        return np.unique(cells)

    def infinite_mass_conditions(self) -> None:
        d, us = self.deck, self.us
        v = self.cfg.flow.speed_m_s * _inflow_direction(self.cfg)
        if not self.empty:
            self._confluence_set()
            d.add(K.BoundarySpcSet(nsid=IDS["node_set_confluence"], dofx=1, dofy=1, dofz=1))
        inflow, others = self._box_faces()
        if self.structured:
            sale_inflow_nodes(self, inflow, IDS["node_set_inflow"])
        else:
            d.add(T.SetNodeList(title="inflow: " + " ".join(inflow)
                                + (" (ambient layer)" if "air_inflow" in self.ambient_parts
                                   else ""),
                                sid=IDS["node_set_inflow"],
                                nodes=self.num.air_nodes(self._inflow_nodes(inflow))),
                  file=AIR_FILE)
        # one curve per component in deck velocity units, SF = 1: a zero component is a
        # zero curve, never SF = 0 (LS-DYNA reads SF = 0 as its default 1.0)
        ramp = self.cfg.run.inflow_ramp_s
        for dof, comp in zip((1, 2, 3), v, strict=True):
            axis = "xyz"[dof - 1]
            lcid = IDS[f"curve_inflow_{axis}"]
            self._inflow_curve(lcid, us.to_deck(comp, "velocity"),
                               f"inflow velocity {axis}" + (f" (ramp {ramp:g} s)" if ramp
                                                            else ""))
            d.add(K.BoundaryPrescribedMotionSet(nsid=IDS["node_set_inflow"], dof=dof, vad=0,
                                                lcid=lcid, sf=1.0))
        if "air_outflow" in self.ambient_parts:
            others = [f for f in others if f != "outflow"]
        if others:
            self._nonreflecting(others)
        if self.structured:
            sale_fill_velocity(self, v if ramp == 0 else None)
        elif ramp == 0:
            self._fill_velocity(v)
        self.info["boundaries"] = {
            "inflow_faces": inflow, "nonreflecting_faces": others,
            "inflow": self.cfg.solver.inflow,
            "outflow": self.cfg.solver.outflow, "inflow_ramp_s": ramp,
            "initial_air_velocity_m_s": (v.tolist() if ramp == 0 else [0.0, 0.0, 0.0])}
        if self.structured:
            self.info["boundaries"]["outflow"] = "non_reflecting (S-ALE mesh face)"

    def _fill_velocity(self, v: NDArray[np.float64]) -> None:
        """Plane container below the box (normal +Z, head side = the whole box) giving the air
        the free-stream velocity at t = 0."""
        z0 = self.box.bounds_m[2][0] - float(np.diff(self.box.z_m[:2])[0])
        self.deck.add(K.InitialVolumeFractionGeometry(
            fmsid=IDS["part_set_air"], fmidtyp=0, bammg=1,
            containers=(K.VolumeFractionContainer(
                conttyp=3, fillopt=0, fammg=1, vx=self.u(v[0], "velocity"),
                vy=self.u(v[1], "velocity"), vz=self.u(v[2], "velocity"), x0=0.0, y0=0.0,
                z0=self.u(z0, "length"), xcos=0.0, ycos=0.0, zcos=1.0),)))

    def finite_mass_conditions(self) -> None:
        d, cfg = self.deck, self.cfg
        self._confluence_set()
        structure = [PART_IDS.get(n, IDS["part_riser"]) for n in self.structure_parts]
        d.add(T.SetPartList(title="structure (gravity and initial velocity)",
                            sid=IDS["part_set_structure"], parts=np.array(structure)))
        v = -cfg.flow.speed_m_s * _inflow_direction(cfg)
        d.add(K.InitialVelocityGeneration(id=IDS["part_set_structure"], styp=1,
                                          vx=self.u(v[0], "velocity"), vy=0.0,
                                          vz=self.u(v[2], "velocity")))
        # gravity along the flight path (the structure falls along -(sin a, 0, cos a)), not
        # along the tilted canopy axis; a positive base acceleration pushes toward -axis
        g_dir = _inflow_direction(cfg)
        until = self.u(10.0 * cfg.run.end_time_s, "time")
        for axis, lcid, kw in ((0, IDS["curve_gravity_x"], K.LoadBodyX),
                               (2, IDS["curve_gravity"], K.LoadBodyZ)):
            comp = cfg.flow.gravity_m_s2 * g_dir[axis]
            if abs(g_dir[axis]) <= _INFLOW_TOL or comp == 0.0:
                continue
            name = "XZ"[axis // 2]
            d.add(T.DefineCurve.constant(lcid, self.u(comp, "acceleration"), until=until,
                                         title=f"gravity {name} component (positive: body "
                                               f"force toward -{name})"),
                  kw(lcid=lcid, sf=1.0))
        d.add(K.LoadBodyParts(psid=IDS["part_set_structure"]))
        z_cg = -(cfg.payload.riser_length_m + 0.5 * cfg.payload.height_m)
        if self.structured:
            # the S-ALE grid translates with its origin node NID0 (the confluence point),
            # the counterpart of PRTYPE 4 without expansion and rotation; air at rest
            sale_fill_velocity(self, None)
        else:
            d.add(K.AleReferenceSystemGroup(sid=IDS["part_set_air"], stype=0, prtype=4,
                                            prid=IDS["node_set_payload"], bctran=0,
                                            bcexp=7, bcrot=7, xc=0.0, yc=0.0,
                                            zc=self.u(z_cg, "length")))
        faces = ["inflow", "outflow", "side_xmin", "side_xmax", "side_ymin", "side_ymax"]
        self._nonreflecting(faces)
        self.info["boundaries"] = {"inflow_faces": [], "nonreflecting_faces": faces,
                                   "initial_structure_velocity_m_s": v.tolist(),
                                   "gravity_m_s2": (-cfg.flow.gravity_m_s2
                                                    * g_dir).tolist()}

    # --- output -------------------------------------------------------------------------------
    def outputs(self) -> None:
        cfg, d, b = self.cfg, self.deck, self.binary
        dt = self.u(cfg.run.history_interval_s, "time")
        cycles = max(1, round(cfg.run.restart_interval_s / self.info["cost"]["timestep_s"]))
        d.add(K.DatabaseBinaryD3dump(cycl=float(cycles)))
        self.info["restart"] = {"d3dump_cycles": cycles,
                                "interval_s": cycles * self.info["cost"]["timestep_s"]}
        if self.empty:
            # air only: the air is in d3plot, every d3plot interval
            d.add(K.DatabaseBinaryD3plot(dt=self.u(cfg.run.d3plot_interval_s, "time")),
                  K.DatabaseGlstat(dt=dt, binary=b), K.DatabaseMatsum(dt=dt, binary=b))
            self.info["output"] = {"air_in_d3plot": True, "binary": b}
            return
        d.add(K.DatabaseBinaryD3plot(dt=self.u(cfg.run.d3plot_interval_s, "time"),
                                     psetid=IDS["part_set_air"]),
              K.DatabaseBinaryD3part(dt=self.u(cfg.run.air_output_interval_s, "time"),
                                     psetid=IDS["part_set_air"]))
        surfaces = [K.FsiSurface(dbfsi_id=IDS["dbfsi_canopy"], sid=IDS["part_set_canopy"],
                                 sidtype=0, ndsetid=IDS["node_set_confluence"])]
        surfaces += [K.FsiSurface(dbfsi_id=IDS[f"dbfsi_{n}"], sid=PART_IDS[n], sidtype=1)
                     for n in _canopy_parts(self.s)]
        d.add(K.DatabaseFsi(dtout=dt, binary=b, surfaces=tuple(surfaces)))
        d.add(K.DatabaseGlstat(dt=dt, binary=b), K.DatabaseMatsum(dt=dt, binary=b),
              K.DatabaseNodout(dt=dt, binary=b))
        history = [np.array([self.s.confluence_node]), self.s.node_set("skirt_attachments"),
                   self.s.node_set("vent_edge")]
        if self.finite:
            history.append(self.s.node_set("payload_top_centre"))
            d.add(K.DatabaseRbdout(dt=dt, binary=b))
        else:
            d.add(K.DatabaseSpcforc(dt=dt, binary=b))
        hist_ids = self.num.struct_nodes(np.concatenate(history))
        d.add(K.DatabaseHistoryNode(ids=tuple(int(i) for i in hist_ids)))
        ends = self.element_ids["lines"][_line_end_cells(self.s)]
        if cfg.lines.model == "cable":
            d.add(T.SetBeam(title="line elements at the confluence point",
                            sid=IDS["beam_set_line_ends"], elements=ends),
                  K.DatabaseElout(dt=dt, binary=b),
                  K.DatabaseHistoryBeamSet(ids=(IDS["beam_set_line_ends"],)),
                  K.DatabaseSecforc(dt=dt, binary=b),
                  K.DatabaseCrossSectionSet(nsid=IDS["node_set_confluence"],
                                            bsid=IDS["beam_set_line_ends"]))
        else:
            d.add(K.DatabaseSbtout(dt=dt, binary=b))
        self.info["output"] = {
            "history_nodes": [int(i) for i in hist_ids],
            "confluence_node": int(self.num.struct_nodes(self.s.confluence_node)),
            "line_end_elements": [int(e) for e in ends],
            "opening_force_source": ("rbdout/secforc" if self.finite else "spcforc")
            if cfg.lines.model == "cable" else ("rbdout/sbtout" if self.finite
                                                 else "spcforc"),
            "binary": b,
            "air_in_d3plot": False, "air_in_d3part": True,
        }


def build_infinite_mass_deck(cfg, structure: StructureMesh, air_box: AirBoxMesh) -> Deck:
    """The wind-tunnel (infinite-mass) deck of ``cfg`` on ``structure`` and ``air_box``.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case (SI); ``case.unit_system`` selects the deck units. Any other
        ``case.kind`` is replaced by ``infinite_mass`` for this build.
    structure : StructureMesh
        The canopy, lines (and tapes) mesh; a payload part in it is ignored.
    air_box : AirBoxMesh
        The ALE air box around the structure.

    Returns
    -------
    Deck
        Not yet written: ``deck.write(directory)``.
    """
    if cfg.case.kind != "infinite_mass":
        cfg = cfg.with_value("case.kind", "infinite_mass")
    return _Builder(cfg, structure, air_box).build()


def build_finite_mass_deck(cfg, structure: StructureMesh, air_box: AirBoxMesh) -> Deck:
    """The airdrop (finite-mass) deck of ``cfg`` on ``structure`` (with its payload) and
    ``air_box``.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case (SI); ``case.unit_system`` selects the deck units and ``payload`` gives the
        rigid payload's mass and size. Any other ``case.kind`` is replaced by
        ``finite_mass`` for this build.
    structure : StructureMesh
        The canopy, lines (and tapes) mesh; it must contain the payload part
        (``build_structure_mesh(cfg)`` adds it for finite-mass cases).
    air_box : AirBoxMesh
        The ALE air box around the structure (it translates with the payload).

    Returns
    -------
    Deck
        Not yet written: ``deck.write(directory)``.

    Raises
    ------
    ParameterError
        If ``structure`` has no payload part.
    """
    if cfg.case.kind != "finite_mass":
        cfg = cfg.with_value("case.kind", "finite_mass")
    return _Builder(cfg, structure, air_box).build()


def build_empty_tunnel_deck(cfg, structure: StructureMesh, air_box: AirBoxMesh) -> Deck:
    """The infinite-mass wind tunnel of ``cfg`` without the structure: the same air box,
    inflow, outflow and numerical set-up, the air in d3plot, ENDTIM =
    ``run.empty_tunnel_end_time_s``. A cheap first run that shows whether u = V and
    p = PREF hold across the box (``parafsi post`` reports the deviation).

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case (SI); any other ``case.kind`` is replaced by ``empty_tunnel``.
    structure : StructureMesh
        The structure mesh of the case (not written; its node count offsets the air-box
        node ids so they equal those of the infinite-mass deck).
    air_box : AirBoxMesh
        The ALE air box.

    Returns
    -------
    Deck
        Not yet written: ``deck.write(directory)``.
    """
    if cfg.case.kind != "empty_tunnel":
        cfg = cfg.with_value("case.kind", "empty_tunnel")
    return _Builder(cfg, structure, air_box).build()


#: Case kind -> deck builder (the registry :func:`build_deck` and the CLI read).
BUILDERS: Mapping[str, Callable[..., Deck]] = MappingProxyType({
    "infinite_mass": build_infinite_mass_deck,
    "finite_mass": build_finite_mass_deck,
    "empty_tunnel": build_empty_tunnel_deck,
})


def build_deck(cfg, structure: StructureMesh | None = None,
               air_box: AirBoxMesh | None = None) -> Deck:
    """The deck of one case (its kind picks the builder); meshes are built when omitted.

    Parameters
    ----------
    cfg : parafsi.config.CaseConfig
        The case (SI); ``case.unit_system`` selects the deck units.
    structure : StructureMesh, optional
        Default: ``parafsi.meshing.build_structure_mesh(cfg)``.
    air_box : AirBoxMesh, optional
        Default: ``parafsi.meshing.build_air_box(cfg, structure)``.

    Returns
    -------
    Deck
        Not yet written: ``deck.write(directory)`` or :func:`parafsi.lsdyna_decks.sweep.
        write_case_deck`.
    """
    if structure is None or air_box is None:
        from ..meshing import build_air_box, build_structure_mesh

        structure = structure or build_structure_mesh(cfg)
        air_box = air_box or build_air_box(cfg, structure)
    return BUILDERS[cfg.case.kind](cfg, structure, air_box)
