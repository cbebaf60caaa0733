"""Infinite- and finite-mass builders: every card the issue lists, with the right values."""

from __future__ import annotations

import math

import numpy as np
import pytest

import parafsi.lsdyna_decks as L
from parafsi import ParameterError
from parafsi.lsdyna_decks.builders import IDS, build_deck, coupling_nquad
from parafsi.meshing.model import PART_IDS, AirBoxMesh

from .conftest import tiny_air_box, tiny_case, tiny_structure


def one(deck, cls):
    found = deck.find(cls)
    assert len(found) == 1, f"{cls.__name__}: {len(found)}"
    return found[0]


def ids_to_index(ids, offset=0):
    return np.asarray(ids) - 1 - offset


@pytest.fixture
def im():
    cfg = tiny_case(flow__angle_of_attack_rad=math.radians(10))
    return cfg, build_deck(cfg, tiny_structure(payload=True), tiny_air_box())


@pytest.fixture
def fm():
    cfg = tiny_case("finite_mass", flow__angle_of_attack_rad=math.radians(10))
    return cfg, build_deck(cfg, tiny_structure(payload=True), tiny_air_box())


def test_infinite_mass_confluence_fixed_and_inflow(im):
    cfg, deck = im
    s, box = tiny_structure(payload=True), tiny_air_box()
    spc = one(deck, L.BoundarySpcSet)
    assert (spc.dofx, spc.dofy, spc.dofz) == (1, 1, 1)
    conf = next(k for k in deck.find(L.SetNodeList) if k.sid == spc.nsid)
    assert ids_to_index(conf.nodes).tolist() == [s.confluence_node]
    a = cfg.flow.angle_of_attack_rad
    v = cfg.flow.speed_m_s * np.array([math.sin(a), 0.0, math.cos(a)])
    motions = sorted(deck.find(L.BoundaryPrescribedMotionSet), key=lambda k: k.dof)
    assert [m.dof for m in motions] == [1, 2, 3] and all(m.vad == 0 for m in motions)
    # one curve per component, SF = 1 (never 0, which LS-DYNA reads as 1.0): the curve is
    # the ramped component, zero for y
    assert all(m.sf == 1.0 for m in motions)
    ramp = cfg.run.inflow_ramp_s
    for m, comp in zip(motions, v, strict=True):
        curve = next(c for c in deck.find(L.DefineCurve) if c.lcid == m.lcid)
        assert curve.a1[:2].tolist() == [0.0, ramp] and curve.a1[-1] > cfg.run.end_time_s
        assert curve.o1.tolist() == pytest.approx([0.0, comp, comp], rel=1e-15, abs=0)
    assert len({m.lcid for m in motions}) == 3
    inflow = next(k for k in deck.find(L.SetNodeList) if k.sid == motions[0].nsid)
    # a positive angle of attack blows toward +x: air enters through -Z and -X faces
    expected = np.union1d(box.face_nodes("inflow"), box.face_nodes("side_xmin"))
    assert np.array_equal(np.sort(inflow.nodes - s.n_nodes - 1), expected)
    seg = one(deck, L.SetSegment)
    assert one(deck, L.BoundaryNonReflecting).ssid == seg.sid
    # the outflow face is an ambient pressure-outflow layer, the sides non-reflecting
    assert seg.nodes.shape[0] == sum(box.face_segments(f).shape[0] for f in
                                     ("side_xmax", "side_ymin", "side_ymax"))
    outflow = next(p for p in deck.find(L.Part) if p.pid == IDS["part_air_outflow"])
    assert next(k for k in deck.find(L.SectionSolid) if k.secid == outflow.secid).aet == 3
    amb = one(deck, L.BoundaryAmbientEos)
    assert amb.pid == outflow.pid
    e0 = next(c for c in deck.find(L.DefineCurve) if c.lcid == amb.lc1)
    assert e0.o1 == pytest.approx(cfg.flow.pressure_pa / 0.4, rel=1e-15)
    solids = one(deck, L.ElementSolid)
    nx, ny, _ = box.shape
    assert np.all(solids.pid[-nx * ny:] == outflow.pid)
    assert np.all(solids.pid[:-nx * ny] == PART_IDS["air"])
    # ramped inflow: the air starts at rest, so there is no fill velocity
    assert not deck.find(L.InitialVolumeFractionGeometry)
    assert not deck.find(L.LoadBodyZ) and not deck.find(L.PartInertia)
    assert PART_IDS["payload"] not in {p.pid for p in deck.find(L.Part)}
    one(deck, L.DatabaseSpcforc)


def test_legacy_set_up_stays_selectable():
    cfg = tiny_case(flow__angle_of_attack_rad=0.2, run__inflow_ramp_s=0.0,
                    solver__outflow="non_reflecting")
    box = tiny_air_box()
    deck = build_deck(cfg, tiny_structure(), box)
    v = cfg.flow.speed_m_s * np.array([math.sin(0.2), 0.0, math.cos(0.2)])
    (c,) = one(deck, L.InitialVolumeFractionGeometry).containers
    assert c.conttyp == 3 and c.zcos == 1.0 and c.z0 < box.bounds_m[2][0]
    assert np.allclose([c.vx, c.vy, c.vz], v, rtol=1e-15)
    assert "outflow" in deck.info["boundaries"]["nonreflecting_faces"]
    assert not deck.find(L.BoundaryAmbientEos)
    for m in deck.find(L.BoundaryPrescribedMotionSet):
        curve = next(k for k in deck.find(L.DefineCurve) if k.lcid == m.lcid)
        assert curve.o1.tolist() == [v[m.dof - 1]] * 2 and m.sf == 1.0
    assert L.check_deck(deck, deck.render()).ok


def test_ambient_inflow_layer_holds_the_inlet():
    cfg = tiny_case(flow__angle_of_attack_rad=0.2, solver__inflow="ambient")
    box, s = tiny_air_box(), tiny_structure()
    deck = build_deck(cfg, s, box)
    parts = {p.pid: p for p in deck.find(L.Part)}
    aet = {k.secid: k.aet for k in deck.find(L.SectionSolid)}
    assert aet[parts[IDS["part_air_inflow"]].secid] == 4
    assert aet[parts[IDS["part_air_outflow"]].secid] == 3
    assert {a.pid for a in deck.find(L.BoundaryAmbientEos)} == {IDS["part_air_inflow"],
                                                              IDS["part_air_outflow"]}
    pid = one(deck, L.ElementSolid).pid.reshape(box.shape[::-1])
    assert np.all(pid[0] == IDS["part_air_inflow"])          # the -Z layer
    assert np.all(pid[:, :, 0] == IDS["part_air_inflow"])    # the -X layer (inclined wind)
    # every air part is in the one multi-material group, through the air part set
    (g,) = one(deck, L.AleMultiMaterialGroup).groups
    air_set = next(k for k in deck.find(L.SetPartList) if k.sid == g.sid)
    assert g.idtype == 0 and sorted(air_set.parts) == [6, 8, 9]
    inflow = next(k for k in deck.find(L.SetNodeList) if k.sid == IDS["node_set_inflow"])
    layer = box.cells()[pid.ravel() == IDS["part_air_inflow"]]
    assert np.array_equal(inflow.nodes - s.n_nodes - 1, np.unique(layer))
    assert L.check_deck(deck, deck.render()).ok


def test_air_hourglass_bulk_viscosity_and_no_shell_sorting(im):
    cfg, deck = im
    hg = one(deck, L.Hourglass)
    assert (hg.ihq, hg.qm) == (cfg.solver.air_hourglass_type,
                               cfg.solver.air_hourglass_coefficient)
    for p in deck.find(L.Part):
        if p.pid in (PART_IDS["air"], IDS["part_air_outflow"]):
            assert p.hgid == hg.hgid
        else:
            assert p.hgid is None
    bv = one(deck, L.ControlBulkViscosity)
    assert (bv.q1, bv.q2, bv.type) == (1.5, 0.06, 1)
    assert not deck.find(L.ControlShell)                      # ESORT off


def test_finite_mass_gravity_follows_the_flight_path():
    g = tiny_case().flow.gravity_m_s2
    for a in (0.0, math.radians(10), math.radians(-25)):
        cfg = tiny_case("finite_mass", flow__angle_of_attack_rad=a)
        deck = build_deck(cfg, tiny_structure(payload=True), tiny_air_box())
        curves = {c.lcid: c for c in deck.find(L.DefineCurve)}
        acc = np.zeros(3)
        for cls, axis in ((L.LoadBodyX, 0), (L.LoadBodyZ, 2)):
            for kw in deck.find(cls):
                acc[axis] -= kw.sf * curves[kw.lcid].o1[0]   # positive value pushes to -axis
        # along the structure's velocity -(sin a, 0, cos a), magnitude g
        assert np.allclose(acc, -g * np.array([math.sin(a), 0.0, math.cos(a)]), atol=1e-12)
        assert bool(deck.find(L.LoadBodyX)) == (a != 0.0)
        assert deck.info["boundaries"]["gravity_m_s2"] == pytest.approx(acc.tolist())


def test_negative_angle_enters_through_the_other_side():
    deck = build_deck(tiny_case(flow__angle_of_attack_rad=-0.2), tiny_structure(),
                      tiny_air_box())
    assert "side_xmax" in deck.info["boundaries"]["inflow_faces"]
    assert "side_xmin" in deck.info["boundaries"]["nonreflecting_faces"]
    deck0 = build_deck(tiny_case(), tiny_structure(), tiny_air_box())
    assert deck0.info["boundaries"]["inflow_faces"] == ["inflow"]


def test_nonreflecting_segments_point_out_of_the_box(im):
    _, deck = im
    box = tiny_air_box()
    seg = one(deck, L.SetSegment)
    p = box.points_m()[seg.nodes - tiny_structure(payload=True).n_nodes - 1]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 3] - p[:, 0])
    centre = np.array([np.mean(b) for b in box.bounds_m])
    assert np.all(np.einsum("ij,ij->i", normal, p.mean(axis=1) - centre) > 0)


def _cylinder_inertia_by_quadrature(m, r, h, n=120):
    """Independent formulation: midpoint quadrature over the cylinder's volume."""
    rr = (np.arange(n) + 0.5) / n * r
    tt = (np.arange(n) + 0.5) / n * 2 * np.pi
    zz = (np.arange(n) + 0.5) / n * h - h / 2
    R, T, Z = np.meshgrid(rr, tt, zz, indexing="ij")
    dv = (r / n) * (2 * np.pi / n) * (h / n) * R
    rho = m / (np.pi * r**2 * h)
    y = R * np.sin(T)
    return rho * np.sum((y**2 + Z**2) * dv), rho * np.sum(R**2 * dv)


def test_finite_mass_payload_gravity_and_moving_mesh(fm):
    cfg, deck = fm
    s = tiny_structure(payload=True)
    p = cfg.payload
    pi = one(deck, L.PartInertia)
    assert pi.pid == PART_IDS["payload"] and pi.tm == p.mass_kg
    assert isinstance(next(m for m in deck.find(L.MatRigid) if m.mid == pi.mid), L.MatRigid)
    i_trans, i_axis = _cylinder_inertia_by_quadrature(p.mass_kg, p.radius_m, p.height_m)
    # midpoint rule with 120 points per axis: relative error ~1e-4
    assert pi.ixx == pi.iyy == pytest.approx(i_trans, rel=1e-3)
    assert pi.izz == pytest.approx(i_axis, rel=1e-3)
    assert pi.zc == pytest.approx(-(p.riser_length_m + p.height_m / 2))
    a = cfg.flow.angle_of_attack_rad
    v = -cfg.flow.speed_m_s * np.array([math.sin(a), 0.0, math.cos(a)])
    assert np.allclose([pi.vtx, pi.vty, pi.vtz], v)
    ivg = one(deck, L.InitialVelocityGeneration)
    assert ivg.styp == 1 and np.allclose([ivg.vx, ivg.vy, ivg.vz], v)
    structure = next(k for k in deck.find(L.SetPartList) if k.sid == ivg.id)
    assert sorted(structure.parts) == [1, 2, 3, 4, 5, 10]       # no air; 10 = ring tapes
    body = one(deck, L.LoadBodyZ)
    g = next(c for c in deck.find(L.DefineCurve) if c.lcid == body.lcid)
    assert np.all(g.o1 == cfg.flow.gravity_m_s2 * math.cos(a)) and g.a1[-1] > cfg.run.end_time_s
    assert one(deck, L.LoadBodyParts).psid == structure.sid
    ale = one(deck, L.AleReferenceSystemGroup)
    assert (ale.prtype, ale.bctran, ale.bcexp, ale.bcrot) == (4, 0, 7, 7)
    payload_nodes = next(k for k in deck.find(L.SetNodeList) if k.sid == ale.prid)
    assert np.array_equal(ids_to_index(payload_nodes.nodes), s.node_set("payload"))
    assert one(deck, L.ConstrainedExtraNodesSet).pid == PART_IDS["payload"]
    assert len(deck.info["boundaries"]["nonreflecting_faces"]) == 6
    assert not deck.find(L.BoundarySpcSet) and not deck.find(L.BoundaryPrescribedMotionSet)
    one(deck, L.DatabaseRbdout)


def test_riser_element_joins_confluence_and_payload():
    cfg = tiny_case("finite_mass", payload__riser_length_m=0.4)
    s = tiny_structure(payload=True, riser_length_m=0.4)
    deck = build_deck(cfg, s, tiny_air_box())
    assert not deck.find(L.ConstrainedExtraNodesSet)
    riser = [k for k in deck.find(L.ElementBeam) if np.all(k.pid == IDS["part_riser"])]
    assert len(riser) == 1
    ends = ids_to_index(riser[0].nodes[0])
    assert sorted(ends) == sorted([s.confluence_node, int(s.node_set("payload_top_centre")[0])])
    section = next(k for k in deck.find(L.SectionBeam) if k.secid == IDS["part_riser"])
    assert section.ca == pytest.approx(cfg.lines.count * cfg.lines.cross_section_area_m2)
    assert L.check_deck(deck, deck.render()).ok


def test_common_canopy_air_coupling(im):
    cfg, deck = im
    s = tiny_structure()
    ref = one(deck, L.AirbagReferenceGeometry)
    assert np.array_equal(ids_to_index(ref.nid), s.node_set("canopy"))
    assert np.allclose(ref.xyz, s.reference_points_m[s.node_set("canopy")])
    assert not np.allclose(ref.xyz, s.points_m[s.node_set("canopy")])    # not the folded
    for fab in deck.find(L.MatFabric):
        f = cfg.fabric
        assert (fab.ro, fab.ea, fab.eb, fab.prba, fab.gab, fab.cse, fab.damp, fab.form) == (
            f.density_kg_m3, f.youngs_modulus_pa, f.youngs_modulus_pa, f.poisson_ratio,
            f.shear_modulus_pa, 1.0, f.damping, 0)
    shell = deck.find(L.SectionShell)[0]
    assert shell.elform == 9 and shell.t1 == cfg.fabric.thickness_m
    cable = deck.find(L.SectionBeam)[0]
    assert cable.elform == 6 and cable.ca == cfg.lines.cross_section_area_m2
    assert deck.find(L.MatCableDiscreteBeam)[0].e == cfg.lines.youngs_modulus_pa
    assert {k.elform for k in deck.find(L.SectionSolid)} == {11}
    air = next(p for p in deck.find(L.Part) if p.pid == PART_IDS["air"])
    assert air.eosid == one(deck, L.EosLinearPolynomial).eosid
    assert [g.sid for g in one(deck, L.AleMultiMaterialGroup).groups] == [
        IDS["part_set_air"]]
    clis = one(deck, L.ConstrainedLagrangeInSolid)
    assert (clis.ctype, clis.direc, clis.ileak, clis.alesid, clis.ipenchk) == (4, 2, 2, 6, 1)
    assert clis.coupid is None and clis.nquad == deck.info["coupling_nquad"] >= 2
    canopy_set = next(k for k in deck.find(L.SetPartList) if k.sid == clis.lstrsid)
    assert sorted(canopy_set.parts) == [1, 2]
    ale = one(deck, L.ControlAle)
    assert (ale.meth, ale.dct, ale.afac, ale.pref) == (2, -1, -1.0, cfg.flow.pressure_pa)
    assert one(deck, L.ControlTimestep).tssfac == cfg.solver.timestep_scale_factor
    assert one(deck, L.ContactAutomaticSingleSurface).sst == cfg.mesh.contact_thickness_m


def test_nquad_follows_segment_to_cell_ratio():
    s = tiny_structure()
    cfg = tiny_case()
    coarse = tiny_air_box()
    h_core = coarse.cell_size_stats()["core_cell_size_m"]          # 0.75 m
    fine = AirBoxMesh(x_m=np.linspace(-1, 1, 41), y_m=np.linspace(-1, 1, 41),
                      z_m=np.linspace(-1.5, 2.25, 76), core_lo_m=(-1, -1, -1.5),
                      core_hi_m=(1, 1, 2.25))           # 0.05 m
    edge = max(np.linalg.norm(np.diff(s.reference_points_m[c[[0, 1, 2, 3, 0]]], axis=0),
                              axis=1).max()
               for c in np.concatenate([s.part("disk").cells, s.part("band").cells]))
    assert coupling_nquad(cfg, s, coarse) == max(2, math.ceil(2 * edge / h_core))
    assert coupling_nquad(cfg, s, fine) == 6             # capped
    assert coupling_nquad(cfg.with_value("solver.coupling_nquad", 3), s, fine) == 3


def test_outputs_and_run_options(fm):
    cfg, deck = fm
    d3 = one(deck, L.DatabaseBinaryD3plot)
    air_set = next(k for k in deck.find(L.SetPartList) if k.sid == d3.psetid)
    assert air_set.parts.tolist() == [PART_IDS["air"]]
    assert d3.dt == cfg.run.d3plot_interval_s == 0.002
    part = one(deck, L.DatabaseBinaryD3part)                 # the air, coarser
    assert part.psetid == d3.psetid and part.dt == cfg.run.air_output_interval_s > d3.dt
    dump = one(deck, L.DatabaseBinaryD3dump)
    dt = deck.info["cost"]["timestep_s"]
    assert dump.cycl == round(cfg.run.restart_interval_s / dt)
    fsi = one(deck, L.DatabaseFsi)
    assert fsi.surfaces[0].sidtype == 0 and fsi.binary == 3
    for cls in (L.DatabaseGlstat, L.DatabaseMatsum, L.DatabaseNodout, L.DatabaseElout,
                L.DatabaseSecforc):
        db = one(deck, cls)
        assert db.dt == cfg.run.history_interval_s and db.binary == 3
    hist = one(deck, L.DatabaseHistoryNode)
    assert hist.ids[0] == deck.info["output"]["confluence_node"]
    cut = one(deck, L.DatabaseCrossSectionSet)
    beams = next(k for k in deck.find(L.SetBeam) if k.sid == cut.bsid)
    assert beams.elements.size == 4 and one(deck, L.DatabaseHistoryBeamSet).ids == (cut.bsid,)
    deck2 = build_deck(tiny_case("finite_mass", run__initialization_only=True,
                                 run__history_files="binout",
                                 solver__mass_scaling_timestep_s=1e-6),
                       tiny_structure(payload=True), tiny_air_box())
    assert one(deck2, L.ControlTermination).nosol == 1
    assert one(deck2, L.ControlTimestep).dt2ms == -1e-6
    assert one(deck2, L.DatabaseGlstat).binary == 2


def test_seatbelt_lines():
    cfg = tiny_case("finite_mass", lines__model="seatbelt")
    deck = build_deck(cfg, tiny_structure(payload=True), tiny_air_box())
    ln = cfg.lines
    belts = deck.find(L.MatSeatbelt)
    assert len(belts) == 3 and not deck.find(L.MatCableDiscreteBeam)   # lines, 2 tapes
    by_mid = {b.mid: b for b in belts}
    t = cfg.tapes
    for mid, mpl, ea in ((4, ln.density_kg_m3 * ln.cross_section_area_m2,
                          ln.youngs_modulus_pa * ln.cross_section_area_m2),
                         (3, t.radial_mass_per_length_kg_m, t.radial_stiffness_n),
                         (10, t.ring_mass_per_length_kg_m, t.ring_stiffness_n)):
        assert by_mid[mid].mpul == pytest.approx(mpl, rel=1e-12)
        curve = next(c for c in deck.find(L.DefineCurve) if c.lcid == by_mid[mid].llcid)
        slope = np.diff(curve.o1) / np.diff(curve.a1)
        assert slope[0] == pytest.approx(ea, rel=1e-12)
    assert deck.find(L.ElementSeatbelt) and not deck.find(L.ElementBeam)
    one(deck, L.DatabaseSbtout)
    assert not deck.find(L.DatabaseElout)
    assert L.check_deck(deck, deck.render()).ok


def test_finite_mass_needs_a_payload():
    with pytest.raises(ParameterError, match="needs the payload"):
        build_deck(tiny_case("finite_mass"), tiny_structure(), tiny_air_box())
