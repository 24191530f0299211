"""Speeds as decisions: the speed curve, a sortie's time-energy frontier, the evaluator and the solvers.

Reference numbers are Raj & Murray's (2020) for their nonlinear model (their code's constants):
the maximum-range speeds of their Table (exact argmin before rounding to 0.01 m/s) and one sortie of
their problem 20191118T122820306867 (3-lb parcel, legs of 1845.598826 m and 1039.559288 m).
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from truckdrone import MaxRuntime, Model, Solution, Sortie, Speeds, evaluate, solve
from truckdrone.cli.main import main
from truckdrone.energy import Battery, Drone, Environment, get_model
from truckdrone.energy.errors import FormatError, SpecError
from truckdrone.energy.speeds import SpeedCurve, max_range_speed_m_s
from truckdrone.instances import read_problem, read_solution, write_solution
from truckdrone.instances.json_write import write_problem
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav
from truckdrone.routing.sorties import energy_j, endurance_s, flight_time_s
from truckdrone.routing.sortie_table import sortie_table
from truckdrone.routing.speeds import SortieSpeeds, policy_speeds

LB = 0.453592


def raj_murray_model():
    drone = Drone(name="vds", body_mass_kg=1.5, battery_mass_kg=0.0, payload_kg=0.0, max_payload_kg=5 * LB,
                  takeoff_speed_m_s=10.0, cruise_speed_m_s=40.0, landing_speed_m_s=5.0, cruise_altitude_m=50.0,
                  yaw_rate_deg_s=360.0)
    return get_model("mfstsp-nonlinear", drone, Environment(gravity_m_s2=9.8))


def one_sortie_problem(model, d_out: float, d_back: float, parcel_kg: float, battery_j: float = 500_000.0,
                       policy: str = "variable", low: float = 1.0, high: float = 40.0) -> Problem:
    """Nodes 0 (launch), 1 (customer), 2 (recovery at the end depot); the truck takes 1000 s."""
    d = np.array([[0.0, d_out, 1500.0], [d_out, 0.0, d_back], [1500.0, d_back, 0.0]])
    moving = d > 1.0
    tt = np.where(moving, 5.5, 0.0)
    lt = np.where(moving, 10.0, 0.0)
    dtype = DroneType("vds", model, Battery(capacity_j=battery_j), capacity_kg=5 * LB, launch_time_s=60.0,
                      recovery_time_s=30.0, service_time_s=60.0, takeoff_s=tt, cruise_s=d / high, landing_s=lt,
                      distance_m=d, speeds=Speeds(low, high, policy))
    tau = np.array([[0.0, 800.0, 0.0], [800.0, 0.0, 800.0], [0.0, 800.0, 0.0]]) + 200.0 * (1 - np.eye(3))
    return Problem("one", tau, np.array([0.0, parcel_kg, 0.0]), np.array([0.0, 30.0, 0.0]),
                   np.array([False, True, False]), (Uav(1, dtype),), Rules())


STOPS = [np.array([0]), np.array([1]), np.array([2])]


def test_max_range_speeds_match_raj_and_murray():
    model = raj_murray_model()
    speeds = max_range_speed_m_s(model, np.arange(6) * LB, 1.0, 40.0)
    np.testing.assert_allclose(speeds, [13.9585, 15.9297, 17.6826, 19.2767, 20.7488, 22.1230], atol=2e-4)
    epm = model.power_w(model.total_mass_kg(np.arange(6) * LB), speeds) / speeds
    np.testing.assert_allclose(epm, [13.983, 18.212, 22.440, 26.669, 30.897, 35.126], atol=1e-3)


def test_speed_curve_is_convex_and_its_grid_loss_is_small():
    model = raj_murray_model()
    for payload in (0.0, 2 * LB, 5 * LB):
        c = SpeedCurve.build(model, payload, 1.0, 40.0)
        assert np.all(np.diff(c.slopes_w) > 0)
        assert np.all(np.diff(c.speeds_m_s) < 0)
        assert abs(c.max_range_speed_m_s - max_range_speed_m_s(model, payload, 1.0, 40.0)) < 0.011
        assert 0 <= c.grid_loss_j_per_m < 1e-3


def test_limit_models_cannot_choose_speeds():
    drone = raj_murray_model().drone
    with pytest.raises(SpecError, match="no power curve"):
        SpeedCurve.build(get_model("unlimited", drone), 0.0, 1.0, 40.0)


def test_raj_murray_worked_sortie_at_their_speeds():
    p = one_sortie_problem(raj_murray_model(), 1845.598826, 1039.559288, 3 * LB)
    dtype = p.uavs[0].type
    for speeds, e_fly, t_min, end in (((19.28, 13.96), 75_817.836, 261.193, 2672.381),
                                      ((29.28, 23.96), 111_898.851, 197.420, 2403.512),
                                      ((40.0, 40.0), 232_630.855, None, 1682.941)):
        q = np.array([speeds])
        assert energy_j(p, dtype, STOPS, speeds=q)[0] == pytest.approx(e_fly, abs=2e-3)
        if t_min is not None:
            assert flight_time_s(p, dtype, STOPS, speeds=q)[0] == pytest.approx(t_min, abs=1e-3)
        assert endurance_s(p, dtype, STOPS, speeds=q)[0] == pytest.approx(end, abs=1e-3)


def brute_force(p: Problem, step: float = 0.25):
    """Shortest flight and longest window over a grid of speed pairs, by the independent energy functions."""
    dtype = p.uavs[0].type
    grid = np.arange(dtype.speeds.min_m_s, dtype.speeds.max_m_s + 1e-9, step)
    qo, qb = (a.ravel() for a in np.meshgrid(grid, grid, indexing="ij"))
    q = np.column_stack([qo, qb])
    stops = [np.zeros(q.shape[0], int), np.ones(q.shape[0], int), np.full(q.shape[0], 2)]
    e = energy_j(p, dtype, stops, speeds=q)
    f = flight_time_s(p, dtype, stops, speeds=q)
    end = endurance_s(p, dtype, stops, speeds=q)
    ok = e <= dtype.battery.usable_j
    return (f[ok].min() if ok.any() else np.inf), (end[ok].max() if ok.any() else -np.inf)


@pytest.mark.parametrize("model_name", ["mfstsp-nonlinear", "r3"])
@pytest.mark.parametrize("battery_j", [500_000.0, 120_000.0, 60_000.0])
def test_frontier_matches_brute_force_and_its_speeds_fly(model_name, battery_j):
    """flight_s / window_s are at least as good as any speed pair of a 0.25 m/s grid, and achievable."""
    base = raj_murray_model()
    model = base if model_name == "mfstsp-nonlinear" else get_model("r3", dataclasses.replace(
        base.drone, body_mass_kg=3.0, rotor_area_m2=0.2, n_rotors=4), Environment())
    rng = np.random.default_rng(int(battery_j))
    for _ in range(3):
        d_out, d_back = rng.uniform(300, 5000, 2)
        p = one_sortie_problem(model, d_out, d_back, float(rng.uniform(0, 5)) * LB, battery_j, high=30.0)
        dtype = p.uavs[0].type
        frontier = SortieSpeeds(p, dtype, STOPS)
        f_brute, w_brute = brute_force(p)
        if not np.isfinite(f_brute):
            assert not np.isfinite(frontier.flight_s[0]) or frontier.flight_s[0] > 0
            continue
        assert frontier.flight_s[0] <= f_brute + 1e-6
        assert frontier.window_s[0] >= w_brute - 1e-6
        for window, policy in ((frontier.flight_s[0], "variable"), (frontier.window_s[0], "variable"),
                               (0.5 * (frontier.flight_s[0] + frontier.window_s[0]), "endurance")):
            q = np.array([frontier.choose(0, window, policy)])
            f = flight_time_s(p, dtype, STOPS, speeds=q)[0]
            assert f <= window + 1e-6
            assert energy_j(p, dtype, STOPS, hover_s=window - f, speeds=q)[0] <= battery_j * (1 + 1e-9)


def test_fixed_policies_and_the_sortie_table():
    model = raj_murray_model()
    p = one_sortie_problem(model, 2000.0, 1500.0, 2 * LB, policy="maximum-range", high=20.0)
    np.testing.assert_allclose(policy_speeds(p, p.uavs[0].type, STOPS), [[17.6826, 13.9585]], atol=2e-4)
    slow = one_sortie_problem(model, 2000.0, 1500.0, 2 * LB, policy="maximum-range", high=15.0)
    np.testing.assert_allclose(policy_speeds(slow, slow.uavs[0].type, STOPS), [[15.0, 13.9585]], atol=2e-4)
    fast = p.with_speed_policy("maximum")
    assert policy_speeds(fast, fast.uavs[0].type, STOPS).tolist() == [[20.0, 20.0]]
    chosen = p.with_speed_policy("variable")
    t_fast, t_mr, t_var = (sortie_table(q, q.uavs[0].type) for q in (fast, p, chosen))
    assert t_var.flight[0, 1, 2] == pytest.approx(t_fast.flight[0, 1, 2])
    assert t_var.end[0, 1, 2] >= max(t_fast.end[0, 1, 2], t_mr.end[0, 1, 2])


def small_model(policy="variable", n=7, seed=5, high=30.0):
    rng = np.random.default_rng(seed)
    m = Model()
    m.add_depot(0, 0)
    for _ in range(n):
        m.add_customer(*rng.uniform(-4000, 4000, 2), parcel_kg=float(rng.uniform(0.2, 2.0)), truck_service_s=30)
    m.add_truck(speed_m_s=8)
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=1, launch_time_s=60, recovery_time_s=30,
                     service_time_s=60, speeds=Speeds(2.0, high, policy))
    return m.data()


def test_evaluator_checks_named_speeds():
    p = small_model("maximum-range")
    route = (0, 2, 3, 4, 5, 6, 7, 8)
    ok = evaluate(p, Solution(route, (Sortie(1, 0, (1,), 2),)))
    assert ok.feasible, ok.violations
    speeds = ok.schedule.sorties[0].speeds_m_s
    named = evaluate(p, Solution(route, (Sortie(1, 0, (1,), 2, speeds),)))
    assert named.makespan_s == pytest.approx(ok.makespan_s, abs=1e-9)
    off = evaluate(p, Solution(route, (Sortie(1, 0, (1,), 2, (speeds[0] + 1.0, speeds[1])),)))
    assert any("policy maximum-range" in v for v in off.violations)
    free = p.with_speed_policy("variable")
    assert evaluate(free, Solution(route, (Sortie(1, 0, (1,), 2, (speeds[0] + 1.0, speeds[1])),))).feasible
    too_fast = evaluate(free, Solution(route, (Sortie(1, 0, (1,), 2, (31.0, 10.0)),)))
    assert any("outside [2, 30] m/s" in v for v in too_fast.violations)
    wrong = evaluate(free, Solution(route, (Sortie(1, 0, (1,), 2, (10.0,)),)))
    assert not wrong.feasible and any("1 leg speeds for 2 legs" in v for v in wrong.violations)


def test_tabulated_types_take_no_speeds():
    p = small_model()
    uavs = [Uav(u.id, dataclasses.replace(u.type, speeds=None)) for u in p.uavs]
    tab = p.with_uavs(uavs)
    ev = evaluate(tab, Solution((0, 2, 3, 4, 5, 6, 7, 8), (Sortie(1, 0, (1,), 2, (10.0, 10.0)),)))
    assert any("no speed bounds" in v for v in ev.violations)
    with pytest.raises(SpecError, match="no speed bounds"):
        tab.with_speed_policy("variable")


def test_chosen_speeds_are_never_worse_than_fixed_ones_exactly():
    """Exact optima: variable <= maximum and <= maximum-range; every plan names its speeds and re-evaluates."""
    p = small_model(n=6, seed=11)
    best = {}
    for policy in ("maximum", "maximum-range", "variable", "endurance"):
        r = solve(p.with_speed_policy(policy), MaxRuntime(60), method="exact")
        assert r.status == "optimal" and r.evaluation.feasible, (policy, r.status, r.evaluation.violations)
        assert all(s.speeds_m_s is not None for s in r.solution.sorties)
        assert evaluate(p.with_speed_policy(policy), r.solution).makespan_s == pytest.approx(r.objective_s, abs=1e-6)
        best[policy] = r
    assert best["variable"].objective_s <= min(best["maximum"].objective_s, best["maximum-range"].objective_s) + 1e-6
    assert best["endurance"].objective_s == pytest.approx(best["variable"].objective_s, abs=1e-6)


def test_heuristic_plans_name_their_speeds():
    p = small_model(n=10, seed=2)
    r = solve(p, MaxRuntime(2))
    assert r.evaluation.feasible
    for t in r.evaluation.schedule.sorties:
        assert t.sortie.speeds_m_s == t.speeds_m_s
        assert all(2.0 - 1e-9 <= v <= 30.0 + 1e-9 for v in t.speeds_m_s)


def test_speeds_round_trip_through_json(tmp_path):
    p = small_model("endurance")
    write_problem(tmp_path / "p.json", p)
    q = read_problem(tmp_path / "p.json")
    assert q.uavs[0].type.speeds == Speeds(2.0, 30.0, "endurance")
    route = (0, 2, 3, 4, 5, 6, 7, 8)
    sol = Solution(route, (Sortie(1, 0, (1,), 2, (12.5, 7.25)),))
    ev = evaluate(q, sol)
    write_solution(tmp_path / "s.json", q, sol, ev, format="json")
    back = read_solution(tmp_path / "s.json", q).solution
    assert back.sorties[0].speeds_m_s == (12.5, 7.25)
    assert evaluate(q, back).makespan_s == ev.makespan_s


def test_json_speeds_bad_input(tmp_path):
    p = small_model()
    write_problem(tmp_path / "p.json", p)
    doc = json.loads((tmp_path / "p.json").read_text())
    doc["drone_types"][0]["speeds"] = {"min_m_s": 5.0, "max_m_s": 3.0, "policy": "variable"}
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    with pytest.raises(FormatError, match=r"drone_types\[0\]\.speeds\.min_m_s"):
        read_problem(tmp_path / "bad.json")
    doc["drone_types"][0]["speeds"] = {"min_m_s": 1.0, "max_m_s": 3.0, "policy": "fast"}
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    with pytest.raises(FormatError, match="unknown speed policy .fast."):
        read_problem(tmp_path / "bad.json")


def test_cli_speeds(tmp_path, capsys):
    p = small_model("maximum")
    write_problem(tmp_path / "p.json", p)
    assert main(["solve", str(tmp_path / "p.json"), "--speeds", "maximum-range", "--iterations", "30", "--quiet",
                 "--json", "--out", str(tmp_path / "s.json")]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["feasible"] and all(len(s["speeds_m_s"]) == 2 for s in doc["sorties"])
    assert main(["show", str(tmp_path / "p.json"), "--speeds", "maximum-range", "--solution",
                 str(tmp_path / "s.json")]) == 0
    assert "speeds " in capsys.readouterr().out
    tab = small_model()
    write_problem(tmp_path / "t.json", tab.with_uavs([Uav(u.id, dataclasses.replace(u.type, speeds=None))
                                                      for u in tab.uavs]))
    assert main(["solve", str(tmp_path / "t.json"), "--speeds", "variable", "--iterations", "5", "--quiet"]) == 2
    assert "error: --speeds variable" in capsys.readouterr().err


def test_exact_proves_what_the_speed_grid_loses():
    """With a small battery the speeds are bound by energy; the bound over continuous speeds meets the
    optimum at grid speeds, so the 0.01-m/s grid loses nothing here (up to the model's time rounding)."""
    from truckdrone.energy import preset
    from truckdrone.routing.fstsp.exact import solve_exact

    rng = np.random.default_rng(11)
    m = Model()
    m.add_depot(0, 0)
    for _ in range(6):
        m.add_customer(*rng.uniform(-4000, 4000, 2), parcel_kg=float(rng.uniform(0.2, 2.0)), truck_service_s=30)
    m.add_truck(speed_m_s=8)
    b = preset("matternet-m2").battery
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", launch_time_s=60, recovery_time_s=30,
                     service_time_s=60, speeds=Speeds(2.0, 30.0, "variable"),
                     battery=dataclasses.replace(b, capacity_j=0.25 * b.capacity_j))
    p = m.data()
    grid = solve_exact(p, 60)
    relaxed = solve_exact(p, 60, relaxed_speeds=True)
    assert grid.status == relaxed.status == "optimal"
    assert relaxed.bound_s <= grid.objective_s + 1e-9
    assert grid.objective_s - relaxed.bound_s < 0.01
    tables = [SortieSpeeds(p, p.uavs[0].type, STOPS6, relaxed=r) for r in (False, True)]
    assert np.all(tables[1].flight_s <= tables[0].flight_s + 1e-9)
    assert np.all(tables[1].window_s >= tables[0].window_s - 1e-9)


STOPS6 = [np.array([0, 0, 1, 2]), np.array([1, 2, 3, 4]), np.array([2, 3, 4, 7])]


def test_a_slow_type_searches_one_fixed_speed_start():
    """Capped at 10 m/s, every leg's maximum-range speed is the maximum: the two starts are one problem."""
    from truckdrone.routing.solve import _range_is_maximum
    model = raj_murray_model()
    slow = one_sortie_problem(model, 1800.0, 1000.0, 3 * LB, high=10.0)
    fast = one_sortie_problem(model, 1800.0, 1000.0, 3 * LB, high=40.0)
    assert _range_is_maximum(slow) and not _range_is_maximum(fast)
    capped = policy_speeds(slow.with_speed_policy("maximum-range"), slow.carried[0].type.with_speed_policy(
        "maximum-range"), STOPS)
    assert np.allclose(capped, 10.0, rtol=1e-6)
