"""One parachute, one mass: the mesh's mass properties, checked against independent
closed forms, and the descent model taking them."""

from __future__ import annotations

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
