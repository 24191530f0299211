"""The plan report's tables and figures agree with the evaluator; the HTML file stands alone."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest


import truckdrone as td
from truckdrone.instances.generate import generate
from truckdrone.routing.html_report import PHASES, compare, report, write_html


@pytest.fixture(scope="module")
def mfstsp():
    problem = generate(12, seed=4, n_drones=2)
    return problem, td.solve(problem, stop=td.MaxIterations(40), seed=1)


@pytest.fixture(scope="module")
def multitrip():
    m = td.Model(name="trips")
    m.add_depot(0, 0)
    rng = np.random.default_rng(5)
    for k in range(7):
        x, y = rng.uniform(-2500, 2500, 2)
        m.add_customer(float(x), float(y), parcel_kg=float(rng.uniform(0.1, 0.8)), ready_s=900.0 if k == 3 else 0.0)
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=2, mode="based", service_time_s=30,
                     turnaround_s=60)
    problem = m.data()
    return problem, td.solve(problem, stop=td.MaxRuntime(2), seed=1)


def _segments(trace) -> int:
    """Polylines of a line trace whose polylines are separated by None."""
    xs = list(trace.x)
    return sum(1 for k, x in enumerate(xs) if x is not None and (k == 0 or xs[k - 1] is None))


def test_sortie_phases_add_up_to_the_evaluators_energy(mfstsp):
    problem, result = mfstsp
    rep = report(problem, result)
    timings = result.evaluation.schedule.sorties
    assert len(rep.flights) == len(timings) == len(result.solution.sorties) > 0
    by_flight = rep.phases.groupby("flight").energy_j.sum()
    for row, t in zip(rep.flights.itertuples(), timings):
        assert row.energy_j == t.energy_j
        assert by_flight[row.flight] == pytest.approx(t.energy_j, rel=1e-9)
        hover = rep.phases[(rep.phases.flight == row.flight) & (rep.phases.phase == "hover")].duration_s.iloc[0]
        assert hover == pytest.approx(t.hover_s)
        assert row.usable_j == problem.uav(t.sortie.drone).type.battery.usable_j
    assert set(rep.phases.phase) == set(PHASES)
    assert rep.energy_axis == "energy"


def test_timeline_covers_the_schedule(mfstsp):
    problem, result = mfstsp
    ev = result.evaluation
    rep = report(problem, result)
    tl = rep.timeline
    assert (tl.end_s > tl.start_s).all()
    assert tl.end_s.max() == pytest.approx(ev.makespan_s)
    truck = tl[tl.vehicle == "truck"]
    assert (truck.activity == "travel").sum() == len(result.solution.truck_route) - 1
    # the truck is busy or waiting from its first departure to its return, with no overlap
    covered = sorted(zip(truck.start_s, truck.end_s))
    for (a0, b0), (a1, b1) in zip(covered, covered[1:]):
        assert a1 >= b0 - 1e-6
    for s in result.solution.sorties:
        flights = tl[(tl.vehicle == f"drone {s.drone}") & (tl.activity == "fly")]
        assert len(flights[flights.to_node == s.recovery]) >= 1


def test_map_draws_one_line_per_flight(mfstsp):
    problem, result = mfstsp
    fig = report(problem, result).figures["map"]
    lines = [t for t in fig.data if t.mode == "lines"]
    assert lines[0].name == "truck" and _segments(lines[0]) == 1
    assert sum(_segments(t) for t in lines[1:]) == len(result.solution.sorties)
    markers = sum(len(t.x) for t in fig.data if t.mode != "lines")
    assert markers == problem.n_customers + 1
    assert fig.layout.yaxis.scaleanchor == "x" and fig.layout.yaxis.scaleratio == 1.0


def test_latlon_map_keeps_distances_true():
    m = td.Model(coordinates="latlon", name="lisbon")
    m.add_depot(38.72, -9.14)
    m.add_customer(38.73, -9.15, parcel_kg=0.5)
    m.add_customer(38.71, -9.12, parcel_kg=0.5)
    m.add_truck(speed_m_s=10)
    m.add_drone_type("matternet-m2", count=1)
    problem = m.data()
    solution = td.Solution(truck_route=(0, 1, 2, 3))
    fig = report(problem, solution).figures["map"]
    assert fig.layout.yaxis.scaleratio == pytest.approx(1 / math.cos(math.radians(np.mean(problem.coordinates[:, 0]))))
    assert fig.layout.xaxis.title.text == "longitude [deg]"
    truck = fig.data[0]
    assert list(truck.x) == list(problem.coordinates[[0, 1, 2, 3], 1])


def test_trip_phases_and_timeline_follow_the_multitrip_evaluator(multitrip):
    problem, result = multitrip
    ev = result.evaluation
    rep = report(problem, result)
    assert len(rep.flights) == len(ev.trips) > 0
    by_flight = rep.phases.groupby("flight").energy_j.sum()
    for row, trip in zip(rep.flights.itertuples(), ev.trips):
        assert by_flight[row.flight] == pytest.approx(trip.energy_j, rel=1e-9)
        assert row.flight_s == trip.flight_s and row.slack_s == pytest.approx(row.endurance_s - trip.flight_s)
        legs = rep.timeline[(rep.timeline.vehicle == f"drone {trip.drone}") & (rep.timeline.start_s >= trip.start_s - 1e-9)
                            & (rep.timeline.end_s <= trip.end_s + 1e-9)]
        assert (legs.activity == "service").sum() == len(trip.customers)
        assert legs.end_s.max() == pytest.approx(trip.end_s)
    waits = rep.timeline[rep.timeline.activity == "wait"]
    assert (waits.end_s <= 900.0 + 1e-9).all()


def test_limit_model_charts_time_against_the_endurance_window():
    problem = generate(8, seed=2, energy="fixed-time", energy_params={"endurance_s": 1800.0})
    result = td.solve(problem, stop=td.MaxIterations(20), seed=1)
    rep = report(problem, result)
    assert rep.energy_axis == "time"
    assert all(math.isnan(e) for e in rep.flights.energy_j)
    marks = [t for t in rep.figures["energy"].data if t.type == "scatter"][0]
    assert list(marks.x) == pytest.approx([t.endurance_s for t in result.evaluation.schedule.sorties])
    assert "drone energy [Wh]" not in rep.summary


def test_summary_reports_bound_gap_and_energy_per_delivery(mfstsp):
    problem, result = mfstsp
    s = report(problem, result).summary
    assert s["status"] == result.status and s["makespan [s]"] == result.evaluation.makespan_s
    drone = len(result.solution.drone_customers)
    assert s["drone customers"] == drone
    assert s["drone energy per drone delivery [Wh]"] == pytest.approx(result.evaluation.energy_j / 3600 / drone)
    assert 0 < s["CO₂e per delivery, all vehicles [kg]"] < math.inf


def test_compare_re_evaluates_every_plan_under_every_model():
    models = ("mfstsp-nonlinear", "linear", "fixed-time")
    base = generate(9, seed=6)
    problems = {m: generate(9, seed=6, energy=m, energy_params={"endurance_s": 900.0} if m == "fixed-time" else None)
                for m in models}
    assert all(p.parcel_kg.tolist() == base.parcel_kg.tolist() for p in problems.values())
    results = {m: td.solve(p, stop=td.MaxIterations(20), seed=1) for m, p in problems.items()}
    cmp = compare(problems, results)
    assert len(cmp.frame) == 9
    for row in cmp.frame.itertuples():
        ev = td.evaluate(problems[row.eval_model], results[row.plan_model].solution)
        assert row.makespan_s == pytest.approx(ev.makespan_s) and row.feasible == ev.feasible
    assert [r.title for r in cmp.reports] == [f"plan under {m}" for m in models]
    assert set(cmp.figures) == {"feasibility", "makespan", "energy", "maps"}
    assert cmp.figures["feasibility"].data[0].z.shape == (3, 3)


def test_write_html_is_one_offline_page(tmp_path, mfstsp, multitrip):
    reports = [report(*mfstsp), report(*multitrip)]
    path = write_html(tmp_path / "r.html", *reports, title="two plans")
    page = path.read_text(encoding="utf-8")
    assert not re.search(r"<script[^>]+src=", page)
    assert not re.search(r"<link[^>]+href=", page)
    assert page.count("Plotly.newPlot(") == 8
    assert page.count('data-figure="map"') == 2
    assert "<title>two plans</title>" in page


def test_bad_plan_argument_is_an_input_error(mfstsp):
    with pytest.raises(td.InputError, match="Result or a Solution"):
        report(mfstsp[0], "plan.json")
    with pytest.raises(td.InputError, match="nothing to write"):
        write_html("x.html")
