"""One parachute, one mass: the mesh's mass properties, checked against independent
closed forms, and the descent model taking them."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from parafsi.config import CaseConfig
from parafsi.dynamics.parameters import DescentSystem
from parafsi.lsdyna_decks import build_deck
from parafsi.lsdyna_decks import keywords as K
from parafsi.meshing import build_structure_mesh
from parafsi.meshing.mass import CANOPY_PARTS, descent_masses, mass_properties


@pytest.fixture(scope="module")
def seed():
    cfg = CaseConfig()
    return cfg, build_structure_mesh(cfg)


def test_mesh_mass_is_the_sum_of_its_parts(seed):
    cfg, m = seed
    mp = mass_properties(m, cfg)
    assert set(mp.part_mass_kg) == {"disk", "band", "tapes", "ring_tapes", "lines"}
    assert mp.mass_kg == pytest.approx(sum(mp.part_mass_kg.values()), rel=1e-12)
    folded = mass_properties(m, cfg, state="folded")
    assert folded.mass_kg == pytest.approx(mp.mass_kg, rel=1e-12)     # isometric fold


def test_part_masses_match_closed_forms(seed):
    cfg, m = seed
    g, t, ln = cfg.geometry, cfg.tapes, cfg.lines
    mp = mass_properties(m, cfg).part_mass_kg
    # radial tapes are straight meridians: band + gap + disk radius minus the vent radius
    radial = g.n_gores * (g.band_height_m + g.gap_height_m
                          + (g.disk_diameter_m - g.vent_diameter_m) / 2)
    assert mp["tapes"] == pytest.approx(radial * t.radial_mass_per_length_kg_m, rel=1e-12)
    # ring tapes are regular polygons: N chords of 2 r sin(pi / N)
    ring_len = 0.0
    for name, r in (("vent_edge", g.vent_diameter_m / 2), ("disk_edge", g.skirt_radius_m),
                    ("band_top", g.skirt_radius_m), ("skirt", g.skirt_radius_m)):
        n = m.node_set(name).size
        ring_len += n * 2 * r * math.sin(math.pi / n)
    assert mp["ring_tapes"] == pytest.approx(ring_len * t.ring_mass_per_length_kg_m, rel=1e-12)
    lines = ln.count * ln.length_m * ln.density_kg_m3 * ln.cross_section_area_m2
    assert mp["lines"] == pytest.approx(lines, rel=1e-12)
    # cloth: the polygonal mesh area is within the 5 deg arc rule's 0.13 % of the circle's
    areal = cfg.fabric.density_kg_m3 * cfg.fabric.thickness_m
    assert mp["disk"] == pytest.approx(g.disk_cloth_area_m2 * areal, rel=2e-3)
    assert mp["band"] == pytest.approx(g.band_area_m2 * areal, rel=2e-3)


def test_band_inertia_matches_flat_strips_and_parallel_axes(seed):
    cfg, m = seed
    g = cfg.geometry
    band = mass_properties(m, cfg, parts=("band",))
    # N flat strips of chord 2c at distance d from the axis: Izz = m (d^2 + c^2 / 3)
    n = m.node_set("skirt").size
    half = math.pi / n
    r = g.skirt_radius_m
    d, c = r * math.cos(half), r * math.sin(half)
    assert band.inertia_kg_m2[2, 2] == pytest.approx(band.mass_kg * (d**2 + c**2 / 3),
                                                     rel=1e-12)
    # a thin tube about a diameter through its centre: m (d^2 + c^2/3) / 2 + m h^2 / 12
    ixx = band.mass_kg * ((d**2 + c**2 / 3) / 2 + g.band_height_m**2 / 12)
    assert band.inertia_kg_m2[0, 0] == pytest.approx(ixx, rel=1e-12)
    assert band.centre_of_mass_m[2] == pytest.approx(g.skirt_height_m + g.band_height_m / 2,
                                                     rel=1e-12)
    assert np.abs(band.centre_of_mass_m[:2]).max() < 1e-12


def test_descent_model_takes_the_mesh_mass(seed):
    cfg, m = seed
    built = mass_properties(m, cfg)
    system = DescentSystem.from_case(cfg)
    assert system.canopy.mass_kg == pytest.approx(built.mass_kg, rel=1e-12)
    masses = descent_masses(cfg)
    assert masses["canopy_source"] == masses["line_source"] == "mesh"
    assert masses["canopy_mass_kg"] == pytest.approx(
        mass_properties(m, cfg, parts=CANOPY_PARTS).mass_kg, rel=1e-12)


def test_deck_carries_the_same_tape_mass(seed):
    cfg, m = seed
    from parafsi.meshing import build_air_box

    coarse = cfg.with_value("air_box.core_cell_size_m", 0.3).with_value(
        "air_box.fold_cell_size_m", 0.0)
    deck = build_deck(coarse, m, build_air_box(coarse, m))
    sec = {s.secid: s for s in deck.find(K.SectionBeam)}
    mat = {x.mid: x for x in deck.find(K.MatCableDiscreteBeam)}
    for pid, mpl in ((3, cfg.tapes.radial_mass_per_length_kg_m),
                     (10, cfg.tapes.ring_mass_per_length_kg_m)):
        assert mat[pid].ro * sec[pid].ca == pytest.approx(mpl, rel=1e-12)


def test_override_far_from_the_mesh_warns_with_both_numbers(seed):
    cfg, m = seed
    built = mass_properties(m, cfg, parts=CANOPY_PARTS).mass_kg
    far = cfg.with_value("descent.canopy_mass_kg", 1.5)
    with pytest.warns(UserWarning, match=r"canopy_mass_kg = 1.5 kg differs from the built "
                                         rf"parachute's canopy .* mass {built:.4g} kg"):
        masses = descent_masses(far, m)
    assert masses["canopy_mass_kg"] == 1.5 and masses["canopy_source"] == "case"
    near = cfg.with_value("descent.line_mass_kg", 1.05 * mass_properties(
        m, cfg, parts=("lines",)).mass_kg)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert descent_masses(near, m)["line_source"] == "case"
    with pytest.warns(UserWarning, match="line_mass_kg"):
        descent_masses(cfg.with_value("descent.line_mass_kg", 0.5), m)


def _quadrature_mass_properties(m, cfg, parts):
    """Mass, centre of mass and inertia of ``parts`` by 3x3 (shells) and 3-point (lines)
    Gauss quadrature on the isoparametric elements: a formulation independent of
    :func:`mass_properties`' triangle and segment moments, exact for the planar quads and
    straight segments of the constructed shape."""
    f, t, ln = cfg.fabric, cfg.tapes, cfg.lines
    rho = {"disk": f.density_kg_m3 * f.thickness_m, "band": f.density_kg_m3 * f.thickness_m,
           "tapes": t.radial_mass_per_length_kg_m, "ring_tapes": t.ring_mass_per_length_kg_m,
           "lines": ln.density_kg_m3 * ln.cross_section_area_m2}
    g, w = np.polynomial.legendre.leggauss(3)
    pts = m.reference_points_m
    mass, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for name in parts:
        x = pts[m.part(name).cells]
        for gi, wi in zip(g, w, strict=True):
            if x.shape[1] == 2:                          # 2-node element, xi in [-1, 1]
                p = 0.5 * (1 - gi) * x[:, 0] + 0.5 * (1 + gi) * x[:, 1]
                jac = 0.5 * np.linalg.norm(x[:, 1] - x[:, 0], axis=1)
                wts = rho[name] * wi * jac
                mass += wts.sum()
                first += wts @ p
                second += np.einsum("n,ni,nj->ij", wts, p, p)
                continue
            for gj, wj in zip(g, w, strict=True):
                n = 0.25 * np.array([(1 - gi) * (1 - gj), (1 + gi) * (1 - gj),
                                     (1 + gi) * (1 + gj), (1 - gi) * (1 + gj)])
                dxi = 0.25 * np.array([-(1 - gj), (1 - gj), (1 + gj), -(1 + gj)])
                deta = 0.25 * np.array([-(1 - gi), -(1 + gi), (1 + gi), (1 - gi)])
                p = np.einsum("k,nki->ni", n, x)
                jac = np.linalg.norm(np.cross(np.einsum("k,nki->ni", dxi, x),
                                              np.einsum("k,nki->ni", deta, x)), axis=1)
                wts = rho[name] * wi * wj * jac
                mass += wts.sum()
                first += wts @ p
                second += np.einsum("n,ni,nj->ij", wts, p, p)
    com = first / mass
    s_c = second - mass * np.outer(com, com)
    return mass, com, np.trace(s_c) * np.eye(3) - s_c


def test_descent_model_takes_the_mesh_centre_of_mass_and_inertia(seed):
    # The descent model's canopy body is cloth, tapes and lines (its mass m_s includes the
    # lines), in the constructed shape; computed here by quadrature from the mesh parts.
    cfg, m = seed
    mass, com, inertia = _quadrature_mass_properties(m, cfg, (*CANOPY_PARTS, "lines"))
    hinge = m.reference_points_m[m.node_set("confluence")[0]]
    canopy = DescentSystem.from_case(cfg).canopy
    assert canopy.mass_kg == pytest.approx(mass, rel=1e-12)
    assert canopy.cg_to_hinge_m == pytest.approx(com[2] - hinge[2], rel=1e-12)
    transverse, axial = canopy.inertia_kg_m2
    assert transverse == pytest.approx(inertia[0, 0], rel=1e-12)
    assert transverse == pytest.approx(inertia[1, 1], rel=1e-12)
    assert axial == pytest.approx(inertia[2, 2], rel=1e-12)
    # the lines pull the centre of mass toward the hinge and raise the transverse inertia
    cloth = mass_properties(m, cfg, parts=CANOPY_PARTS)
    assert canopy.cg_to_hinge_m < cloth.centre_of_mass_m[2] - hinge[2]
    assert transverse > 2 * cloth.inertia_kg_m2[0, 0]
    # the aerodynamics and the apparent mass stay on the inflated cap, fixed to the hinge
    cap = dataclasses.replace(canopy, centre_of_mass_to_hinge_m=None,
                              inertia_transverse_kg_m2=None, inertia_axial_kg_m2=None)
    for c in (canopy, cap):
        assert c.cg_to_hinge_m - c.cg_to_apparent_centre_m == pytest.approx(
            cap.cg_to_hinge_m - cap.cg_to_apparent_centre_m, rel=1e-12)
        assert c.cg_to_hinge_m - c.cg_to_aero_point_m == pytest.approx(
            cap.hinge_to_aero_point_m, rel=1e-12)
    assert cap.cg_to_aero_point_m == 0.0


def test_centre_of_mass_and_inertia_overrides_warn_with_both_numbers(seed):
    cfg, m = seed
    built = descent_masses(cfg, m)
    for key, unit in (("canopy_cg_to_hinge_m", "m"),
                      ("canopy_inertia_transverse_kg_m2", "kg m2"),
                      ("canopy_inertia_axial_kg_m2", "kg m2")):
        value = float(built[key])
        near = cfg.with_value(f"descent.{key}", 1.08 * value)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            got = descent_masses(near, m)
        assert got[key] == pytest.approx(1.08 * value, rel=1e-15)
        assert got[key.removesuffix("_m").removesuffix("_kg_m2") + "_source"] == "case"
        far = cfg.with_value(f"descent.{key}", 1.5 * value)
        with pytest.warns(UserWarning, match=rf"\[descent\] {key} = {1.5 * value:.4g} {unit} "
                                             rf"differs from the built parachute's .* "
                                             rf"{value:.4g} {unit} by 50 %"):
            system = DescentSystem.from_case(far)
        field = {"canopy_cg_to_hinge_m": system.canopy.cg_to_hinge_m,
                 "canopy_inertia_transverse_kg_m2": system.canopy.inertia_kg_m2[0],
                 "canopy_inertia_axial_kg_m2": system.canopy.inertia_kg_m2[1]}[key]
        assert field == pytest.approx(1.5 * value, rel=1e-15)
        assert built[key.removesuffix("_m").removesuffix("_kg_m2") + "_source"] == "mesh"


def test_mass_override_scales_the_built_distribution(seed):
    # A heavier cloth on the same shape: the centre of mass moves toward the cloth and the
    # inertia follows the scaled parts, by the parallel-axis sum (computed here directly).
    cfg, m = seed
    cloth = mass_properties(m, cfg, parts=CANOPY_PARTS)
    lines = mass_properties(m, cfg, parts=("lines",))
    with pytest.warns(UserWarning, match="canopy_mass_kg"):
        got = descent_masses(cfg.with_value("descent.canopy_mass_kg", 2 * cloth.mass_kg), m)
    m1, m2 = 2 * cloth.mass_kg, lines.mass_kg
    z1, z2 = cloth.centre_of_mass_m[2], lines.centre_of_mass_m[2]
    z = (m1 * z1 + m2 * z2) / (m1 + m2)
    assert got["canopy_cg_to_hinge_m"] == pytest.approx(z, rel=1e-12)
    ixx = (2 * cloth.inertia_kg_m2[0, 0] + lines.inertia_kg_m2[0, 0]
           + m1 * (z1 - z)**2 + m2 * (z2 - z)**2)
    assert got["canopy_inertia_transverse_kg_m2"] == pytest.approx(ixx, rel=1e-12)
    assert got["canopy_inertia_axial_kg_m2"] == pytest.approx(
        2 * cloth.inertia_kg_m2[2, 2] + lines.inertia_kg_m2[2, 2], rel=1e-12)
    # nothing overridden but the mass: no warning about the centre of mass or inertia
    assert got["canopy_cg_to_hinge_source"] == got["canopy_inertia_axial_source"] == "mesh"


def test_mesh_report_states_what_the_descent_model_uses(seed):
    from parafsi.meshing import mesh_report

    cfg, m = seed
    dm = mesh_report(m, None, cfg)["mass"]["descent"]
    canopy = DescentSystem.from_case(cfg).canopy
    assert dm["canopy_cg_to_hinge_m"] == pytest.approx(canopy.cg_to_hinge_m, rel=1e-12)
    assert (dm["canopy_inertia_transverse_kg_m2"], dm["canopy_inertia_axial_kg_m2"]) == \
        pytest.approx(canopy.inertia_kg_m2, rel=1e-12)
    assert dm["canopy_cg_to_hinge_source"] == "mesh"
