"""Greedy list scheduling of trips onto drones, and the objective of a plan.

Given trips (class, customers, duration D, release end M, latest start), each
list order places the next trip on a drone of its class: the start is the
drone's free time (previous end + turnaround), the end ``max(start + D, M)``.
Several orders are tried (latest start first, longest first, earliest
release first; spreading over drones or packing onto used ones) and the best
plan for the problem's lexicographic objective is kept.  A trip that cannot
start by its latest start is placed anyway and its lateness counted as a
penalty, which the search drives to zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.solution import Trip
from truckdrone.routing.problem import J_PER_KWH


@dataclass(frozen=True)
class PlannedTrip:
    """A trip with the numbers the scheduler needs."""

    class_index: int
    customers: tuple[int, ...]
    energy_j: float
    duration_s: float
    release_end_s: float
    latest_start_s: float


@dataclass(frozen=True)
class Plan:
    """Trips placed on drones, and the objective key of the plan."""

    trips: tuple[Trip, ...]
    key: tuple[float, ...]
    penalty_s: float
    makespan_s: float


def objective_key(problem: MultiTripProblem, penalty: float, makespan: float, energy: float, flight: float,
                  drones: int, travel: float) -> tuple[float, ...]:
    """(lateness penalty, objectives in the problem's order, tie-breakers); smaller is better.

    ``travel`` is the leg flight time [s] (flight time without service).  The
    objectives not chosen follow as tie-breakers (flight time, energy,
    makespan), so that the search moves on plateaus of the chosen objective
    towards plans that are shorter and cheaper.
    """
    energy = 0.0 if np.isnan(energy) else energy
    cost = problem.energy_cost_per_kwh * energy / J_PER_KWH
    values = {"makespan": makespan, "energy": energy, "flight_time": flight, "drones": float(drones),
              "travel": travel, "energy-cost": cost, "travel+energy-cost": travel + cost}
    ties = tuple(values[name] for name in ("flight_time", "energy", "makespan") if name not in problem.objective)
    return (round(penalty, 6),) + tuple(values[name] for name in problem.objective) + ties


def travel_s(problem: MultiTripProblem, trips) -> float:
    """Leg flight time of ``trips`` [s]: their durations without the service at their customers."""
    return float(sum(t.duration_s - problem.service_s[list(t.customers)].sum() for t in trips))


def _place(problem: MultiTripProblem, trips: list[PlannedTrip], order, pack: bool):
    free = {d: 0.0 for d in range(problem.n_drones)}
    used: set[int] = set()
    placed, penalty, makespan = [], 0.0, 0.0
    for i in order:
        t = trips[i]
        drones = problem.drones_of(t.class_index)
        turn = problem.fleet[t.class_index].turnaround_s
        ok = [d for d in drones if free[d] <= t.latest_start_s + 1e-9]
        if ok:
            pool = [d for d in ok if d in used] if pack and any(d in used for d in ok) else ok
            d = max(pool, key=lambda d: free[d]) if pack else min(pool, key=lambda d: free[d])
        else:
            d = min(drones, key=lambda d: free[d])
        start = free[d]
        penalty += max(0.0, start - t.latest_start_s)
        end = max(start + t.duration_s, t.release_end_s)
        free[d] = end + turn
        used.add(d)
        makespan = max(makespan, end)
        placed.append(Trip(d, t.customers, start))
    return tuple(placed), penalty, makespan, len(used)


def schedule(problem: MultiTripProblem, trips: list[PlannedTrip]) -> Plan:
    """Best greedy placement of ``trips`` on the fleet."""
    energy = float(np.nansum([t.energy_j for t in trips])) if trips else 0.0
    flight = float(sum(t.duration_s for t in trips))
    idx = range(len(trips))
    orders = [sorted(idx, key=lambda i: (trips[i].latest_start_s, -trips[i].duration_s)),
              sorted(idx, key=lambda i: -trips[i].duration_s),
              sorted(idx, key=lambda i: (trips[i].release_end_s - trips[i].duration_s, trips[i].latest_start_s))]
    best = None
    for order in orders:
        for pack in (False, True):
            placed, penalty, makespan, used = _place(problem, trips, order, pack)
            key = objective_key(problem, penalty, makespan, energy, flight, used, travel_s(problem, trips))
            if best is None or key < best.key:
                best = Plan(placed, key, penalty, makespan)
    return best
