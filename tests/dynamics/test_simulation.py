"""Stages, events, tolerances, conventions and reduced models of the adaptive simulation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parafsi import ParameterError, SimulationError
from parafsi.dynamics import (
    AeroData,
    DescentSimulation,
    Release,
    SolverSettings,
    StaticLineTrigger,
    UniformAtmosphere,
    WindProfile,
    as_aero_data,
    predict_impact,
)

from ._helpers import D0_M, S0_M2, analytic_aero, paper_system, write_table

LAT, LON = 40.0, 116.0


def _release(h=251.0, v=(0.0, 0.0, 0.0)):
    return Release(latitude_deg=LAT, longitude_deg=LON, height_m=h, velocity_ned_m_s=v)


def _wind():
    return WindProfile.from_speed_direction([10.0, 50.0, 100.0, 200.0, 300.0],
                                            [3.0, 4.0, 5.0, 6.0, 7.0],
                                            np.radians([300.0, 310.0, 320.0, 330.0, 340.0]))


def test_seed_inertia_formulas():
    # the thin inflated cap (a CanopyParams without the mesh's mass properties)
    import dataclasses

    s = paper_system()
    c = dataclasses.replace(s.canopy, centre_of_mass_to_hinge_m=None,
                            inertia_transverse_kg_m2=None, inertia_axial_kg_m2=None)
    p = s.payload
    r0 = 0.326 * D0_M
    # Eq. (20) with H0 = R0: (1/3) m 2 R0^2 - m (0.163 D0)^2 = (5/12) m R0^2
    assert c.inertia_kg_m2[0] == pytest.approx(5.0 / 12.0 * c.mass_kg * r0**2, rel=1e-12)
    assert c.inertia_kg_m2[1] == pytest.approx(2.0 / 3.0 * c.mass_kg * r0**2, rel=1e-12)
    # Eq. (10), homogeneous cylinder
    assert p.inertia_kg_m2[0] == pytest.approx(p.mass_kg * (3 * 0.15**2 + 0.8**2) / 12,
                                               rel=1e-12)
    # reference notes 1.2: L_s = 0.163 D0 + sqrt(2.72^2 - R0^2) = 3.01 m
    assert c.cg_to_hinge_m == pytest.approx(0.163 * D0_M + math.sqrt(2.72**2 - r0**2),
                                            rel=1e-12)
    assert c.cg_to_hinge_m == pytest.approx(3.01, abs=0.01)
    # the case's canopy takes the mesh's centre of mass, the cap's centroid stays the
    # aerodynamic reference point and the centre of curvature the apparent-mass centre
    assert s.canopy.cg_to_hinge_m != pytest.approx(c.cg_to_hinge_m, rel=0.1)
    assert s.canopy.hinge_to_aero_point_m == pytest.approx(c.cg_to_hinge_m, rel=1e-12)
    assert s.canopy.cg_to_hinge_m - s.canopy.cg_to_apparent_centre_m == pytest.approx(
        math.sqrt(2.72**2 - r0**2), rel=1e-12)             # R0 = H0: centre on the skirt plane


def test_impact_independent_of_tolerance():
    # rtol 1e-7 vs 1e-11: the impact point must agree to 1 mm (it is the product we sell)
    aero, wind, system = analytic_aero(), _wind(), paper_system()
    loose = predict_impact(_release(), wind, aero, system,
                           settings=SolverSettings(rtol=1e-7, atol=1e-7))
    tight = predict_impact(_release(), wind, aero, system,
                           settings=SolverSettings(rtol=1e-11, atol=1e-11))
    assert np.hypot(*(loose.position_ned_m[:2] - tight.position_ned_m[:2])) < 1e-3
    assert abs(loose.time_s - tight.time_s) < 1e-4


def test_wind_from_north_moves_impact_south():
    aero, system = analytic_aero(), paper_system()
    calm = predict_impact(_release(), WindProfile.calm(), aero, system)
    assert abs(calm.north_m) < 1e-9 and abs(calm.east_m) < 1e-9
    north = WindProfile.from_speed_direction([10.0, 300.0], [5.0, 5.0], [0.0, 0.0])
    imp = predict_impact(_release(), north, aero, system)
    assert imp.north_m < -5.0 and abs(imp.east_m) < 1e-6
    # released at rest in a uniform 5 m/s wind: drift lags W T by about W tau with
    # tau ~ v_t / g ~ 3 s (reference notes 5.4); bound it between W (T - 2 tau) and W T
    tau = 32.8 / 9.80665
    assert 5.0 * (imp.time_s - 2 * tau) < -imp.north_m < 5.0 * imp.time_s
    west = WindProfile.from_speed_direction([10.0, 300.0], [5.0, 5.0], [math.radians(270)] * 2)
    assert predict_impact(_release(), west, aero, system).east_m > 5.0


def test_lowest_point_reaches_ground():
    res = DescentSimulation(paper_system(), analytic_aero()).run(_release(146.0))
    low = res.diagnostics()["lowest_point_height_m"]
    assert abs(low[-1]) < 1e-7
    p = paper_system().payload
    # hanging vertically in calm air: hinge at riser + height above ground
    assert res.impact.position_ned_m[2] == pytest.approx(-(p.riser_length_m + p.height_m),
                                                         abs=1e-6)
    assert res.line_stretch_time_s == pytest.approx(2.9, abs=1e-12)
    assert res.full_open_time_s > res.line_stretch_time_s


def test_opening_load_and_steady_riser_force():
    # Seed-like balloon drop: line stretch (28.4 m/s) below v_t (32 m/s), no opening shock;
    # the riser force ends at the payload weight. Fast line stretch (aircraft, 60 m/s): the
    # opening decelerates the system and the peak riser force exceeds twice the weight,
    # during the opening.
    import dataclasses

    from parafsi.dynamics import DelayTrigger

    system = paper_system()
    w = system.payload.mass_kg * 9.80665
    res = DescentSimulation(system, analytic_aero()).run(_release(600.0))
    f = res.diagnostics()["riser_force_n"]
    assert f[-1] == pytest.approx(w, rel=0.02)
    assert f.max() < 1.1 * w
    fast = dataclasses.replace(system, trigger=DelayTrigger(delay_s=0.3))
    res = DescentSimulation(fast, analytic_aero()).run(_release(600.0, v=(60.0, 0.0, 0.0)))
    f = res.diagnostics()["riser_force_n"]
    i = int(f.argmax())
    assert f[i] > 2.0 * w
    assert res.line_stretch_time_s < res.t_s[i] < res.full_open_time_s + 0.2
    assert f[-1] == pytest.approx(w, rel=0.02)


def test_static_line_trigger_time():
    # calm air, at rest, payload aero off: the hinge falls g t^2 / 2; the line is taut at
    # t = sqrt(2 L / g) (exact for a ballistic fall)
    import dataclasses

    system = dataclasses.replace(paper_system(), trigger=StaticLineTrigger(length_m=30.0))
    res = DescentSimulation(system, analytic_aero()).run(_release())
    assert res.line_stretch_time_s == pytest.approx(math.sqrt(60.0 / 9.80665), rel=1e-8)


def test_ground_before_line_stretch():
    res = DescentSimulation(paper_system(), analytic_aero()).run(_release(20.0))
    assert math.isnan(res.impact.line_stretch_time_s)
    assert res.impact.time_s == pytest.approx(math.sqrt(2 * (20.0 - 0.8) / 9.80665), rel=1e-8)


def test_reduced_models_agree_in_calm_air_and_differ_in_wind():
    aero, system = analytic_aero(), paper_system()
    t9 = predict_impact(_release(), WindProfile.calm(), aero, system)
    t6 = predict_impact(_release(), WindProfile.calm(), aero, system, model="6dof")
    t3 = predict_impact(_release(), WindProfile.calm(), aero, system, model="3dof")
    # vertical descent: no swing, the 6-DOF is exact; the 3-DOF only lacks the apparent-mass
    # anisotropy (same axial value) -> within 0.01 s
    assert t6.time_s == pytest.approx(t9.time_s, abs=1e-9)
    assert t3.time_s == pytest.approx(t9.time_s, abs=0.01)
    w9 = predict_impact(_release(), _wind(), aero, system)
    w3 = predict_impact(_release(), _wind(), aero, system, model="3dof")
    d = np.hypot(*(w9.position_ned_m[:2] - w3.position_ned_m[:2]))
    assert 1e-3 < d < 3.0                 # different physics, same drift to a few metres


def test_aero_table_from_disk_equals_analytic(tmp_path):
    aero = analytic_aero()
    table = write_table(tmp_path / "tab", aero)
    data = as_aero_data(table)
    ref = aero.tabulate()
    alpha = np.radians([0.0, 3.0, 12.5, 40.0])
    got, want = data.coefficients(alpha), ref.coefficients(alpha)
    for k in ("c_t", "c_n", "c_m"):
        # 5-deg table nodes + PCHIP vs the closed form: < 2e-4 (the curves are smooth)
        np.testing.assert_allclose(got[k], want[k], rtol=0, atol=2e-4)
    assert data.includes_munk_moment is False          # synthetic table
    assert data.opening_load_factor(0.0) == pytest.approx(1.09)
    imp_t = predict_impact(_release(), _wind(), table, paper_system())
    imp_a = predict_impact(_release(), _wind(), aero, paper_system())
    assert np.hypot(*(imp_t.position_ned_m[:2] - imp_a.position_ned_m[:2])) < 0.05
    lsdyna = write_table(tmp_path / "t2", aero, includes_munk_moment=True)
    assert as_aero_data(lsdyna).includes_munk_moment is True


def test_q_dependent_table(tmp_path):
    from parafsi.surrogate import AeroTable

    alpha = np.radians([0.0, 10.0, 20.0])
    q = np.array([300.0, 700.0])
    c_t = np.array([[0.5, 0.6], [0.49, 0.59], [0.47, 0.57]])
    table = AeroTable.from_arrays(
        alpha_rad=alpha, dynamic_pressure_pa=q, c_t=c_t, c_n=np.zeros((3, 2)),
        c_m=np.zeros((3, 2)), reference_area_m2=S0_M2, reference_length_m=D0_M,
        t_over_t_fill=[0.0, 1.0], drag_area_ratio=[1.0, 1.0],
        projected_area_ratio=[1.0, 1.0], fill_constant=4.0, mass_ratio=[0.0], cx=[1.1],
        provenance={"source": "synthetic"})
    data = as_aero_data(table)
    assert data.coefficients(0.0, 500.0)["c_t"] == pytest.approx(0.55, rel=1e-9)
    assert data.coefficients(0.0, 100.0)["c_t"] == pytest.approx(0.5, rel=1e-9)  # held


def test_errors_name_the_problem():
    with pytest.raises(ParameterError, match="model"):
        predict_impact(_release(), _wind(), analytic_aero(), paper_system(), model="12dof")
    with pytest.raises(ParameterError, match="Unknown aerodynamic source"):
        as_aero_data({"c_t": 1})
    with pytest.raises(ParameterError, match="height_m"):
        Release(latitude_deg=LAT, longitude_deg=LON, height_m=-3.0)
    sim = DescentSimulation(paper_system(), AeroData.zero(reference_area_m2=S0_M2,
                                                          reference_length_m=D0_M),
                            atmosphere=UniformAtmosphere(density_kg_m3=0.0),
                            settings=SolverSettings(t_max_s=5.0))
    with pytest.raises(SimulationError, match="t_max_s"):
        sim.run(_release(2000.0))
