"""The plan report shows each sortie leg at the speed its schedule flies, and prices its phases at that speed."""

from __future__ import annotations

import numpy as np
import pytest


import truckdrone as td
from truckdrone.routing.html_report import report


def _problem(policy: str):
    m = td.Model(name="speeds")
    m.add_depot(0, 0)
    rng = np.random.default_rng(3)
    for _ in range(6):
        x, y = rng.uniform(-3000, 3000, 2)
        m.add_customer(float(x), float(y), parcel_kg=float(rng.uniform(0.2, 1.5)))
    m.add_truck(speed_m_s=9)
    m.add_drone_type("matternet-m2", count=2, launch_time_s=60, recovery_time_s=30, service_time_s=30,
                     speeds=td.Speeds(6.0, 25.0, policy))
    return m.data()


@pytest.mark.parametrize("policy", ["maximum-range", "endurance"])
def test_flights_show_the_schedules_leg_speeds(policy):
    problem = _problem(policy)
    result = td.solve(problem, stop=td.MaxIterations(30), seed=2)
    rep = report(problem, result)
    timings = result.evaluation.schedule.sorties
    assert timings
    by_flight = rep.phases.groupby("flight").energy_j.sum()
    for row, t in zip(rep.flights.itertuples(), timings):
        assert row.cruise_speeds_m_s == t.speeds_m_s
        assert len(row.legs) == len(t.sortie.stops) - 1 == len(t.speeds_m_s)
        assert by_flight[row.flight] == pytest.approx(t.energy_j, rel=1e-9)
    # the speeds are decisions here: some leg is flown below the drone's maximum
    assert min(v for t in timings for v in t.speeds_m_s if v > 0) < 25.0 - 1e-6
    marks = [tr for tr in rep.figures["energy"].data if tr.type == "scatter"][0]
    first = rep.flights.iloc[0]
    assert f"{first.legs[0]} {first.cruise_speeds_m_s[0]:.2f} m/s" in marks.hovertext[0]
