"""Evaluator of multi-trip solutions, written independently of the solvers' vectorised code.

Each trip is rebuilt segment by segment with :mod:`energy.profile` (climb,
cruise, descent per leg with the payload then on board; ground or hover
service at each customer) and checked with the class's energy model and
battery.  Then capacity, parcel count, time windows (early arrivals wait on
the ground), the horizon, the order and turnaround of every drone's trips,
and that every customer is served exactly once.  A plan may declare
customers unserved; the plan is then infeasible, and the violation says
whether a drone class could have served the customer on a trip of its own
(if none can, neither can any trip, and the problem itself is infeasible).
"""

from __future__ import annotations

import math

import numpy as np

from truckdrone.energy.profile import FlightProfile, Segment, SegmentKind as K
from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.solution import MultiTripEvaluation, MultiTripSolution, Trip, TripReport
from truckdrone.routing.problem import J_PER_KWH

TOL_S = 1e-6
"""Time tolerance [s]."""


def trip_segments(problem: MultiTripProblem, class_index: int, customers) -> list[Segment]:
    """Segments of a trip of class ``class_index`` through ``customers`` in flight order."""
    cls = problem.fleet[class_index]
    drone = cls.drone
    stops = [0, *customers, 0]
    on_board = float(sum(problem.parcel_kg[c] for c in customers))
    segments = []
    for leg in range(len(stops) - 1):
        a, b = stops[leg], stops[leg + 1]
        tt, ft, lt, d = cls.takeoff_s[a, b], cls.cruise_s[a, b], cls.landing_s[a, b], cls.distance_m[a, b]
        if tt > 0:
            segments.append(Segment(K.CLIMB, tt, 0.0, drone.takeoff_speed_m_s, on_board))
        if ft > 0:
            segments.append(Segment(K.CRUISE, ft, d / ft, 0.0, on_board))
        if lt > 0:
            segments.append(Segment(K.DESCENT, lt, 0.0, -drone.landing_speed_m_s, on_board))
        if leg < len(customers):
            c = customers[leg]
            if cls.service_mode == "hover":
                segments.append(Segment(K.HOVER, problem.service_s[c], 0.0, 0.0, on_board))
            else:
                segments.append(Segment(K.SERVICE, problem.service_s[c]))
            on_board = max(on_board - float(problem.parcel_kg[c]), 0.0)
    return segments


def trip_energy(problem: MultiTripProblem, class_index: int, customers) -> tuple[float, bool, float]:
    """(energy [J], battery allows it, take-off-to-touchdown time [s]) of one trip."""
    cls = problem.fleet[class_index]
    profile = FlightProfile.from_segments(trip_segments(problem, class_index, customers))
    energy = float(cls.model.profile_energy_j(profile)) if cls.model.kind != "limit" else math.nan
    ok = bool(np.asarray(cls.model.is_feasible(profile, cls.battery)))
    return energy, ok, float(profile.total_duration_s)


def _walk(problem: MultiTripProblem, class_index: int, trip: Trip, out: list[str]) -> float:
    """Follow a trip in time, noting time-window violations; returns its end [s]."""
    cls = problem.fleet[class_index]
    t, here = trip.start_s, 0
    for c in trip.customers:
        t += cls.time_s[here, c]
        t = max(t, problem.ready_s[c])
        if t > problem.due_s[c] + TOL_S:
            out.append(f"drone {trip.drone}: customer {problem.node_ids[c]} served at {t:.3f} s, "
                       f"after its due time {problem.due_s[c]:.3f} s")
        t += problem.service_s[c]
        here = c
    return t + cls.time_s[here, 0]


def evaluate(problem: MultiTripProblem, solution: MultiTripSolution, elsewhere: frozenset = frozenset()) -> MultiTripEvaluation:
    """Recompute every trip of ``solution`` and list what breaks a rule.

    ``elsewhere``: customers other vehicles serve (a truck); the coverage check leaves them to the caller.
    """
    v: list[str] = []
    classes = problem.drone_class_index
    reports = []
    served: dict[int, int] = {}
    by_drone: dict[int, list[tuple[Trip, float]]] = {}
    for trip in solution.trips:
        if not (isinstance(trip.drone, (int, np.integer)) and 0 <= trip.drone < problem.n_drones):
            v.append(f"trip {trip.customers}: no drone {trip.drone} (fleet has {problem.n_drones})")
            continue
        k = int(classes[trip.drone])
        cls = problem.fleet[k]
        bad = [c for c in trip.customers if not (isinstance(c, (int, np.integer)) and 1 <= c <= problem.n_customers)]
        if bad or not trip.customers:
            v.append(f"drone {trip.drone}: trip {trip.customers} names no customer or a node that is not one")
            continue
        for c in trip.customers:
            served[c] = served.get(c, 0) + 1
        payload = float(sum(problem.parcel_kg[c] for c in trip.customers))
        if payload > cls.capacity_kg + 1e-9:
            v.append(f"drone {trip.drone}: trip {list(trip.customers)} carries {payload:.3f} kg > capacity {cls.capacity_kg:.3f} kg")
        if len(trip.customers) > cls.max_parcels:
            v.append(f"drone {trip.drone}: trip {list(trip.customers)} carries {len(trip.customers)} parcels > {cls.max_parcels}")
        if trip.start_s < -TOL_S:
            v.append(f"drone {trip.drone}: trip {list(trip.customers)} starts at {trip.start_s} s < 0")
        energy, ok, flight = trip_energy(problem, k, trip.customers)
        if not ok:
            v.append(f"drone {trip.drone}: trip {list(trip.customers)} is beyond the battery "
                     f"({energy:.1f} J vs usable {cls.battery.usable_j:.1f} J)")
        end = _walk(problem, k, trip, v)
        stops = [0, *trip.customers, 0]
        travel = float(sum(cls.time_s[a, b] for a, b in zip(stops, stops[1:])))
        if end > problem.horizon_s + TOL_S:
            v.append(f"drone {trip.drone}: trip {list(trip.customers)} ends at {end:.3f} s, after the horizon {problem.horizon_s} s")
        reports.append(TripReport(int(trip.drone), tuple(trip.customers), float(trip.start_s), end, energy, payload, flight, ok,
                                  travel, problem.energy_cost_per_kwh * energy / J_PER_KWH))
        by_drone.setdefault(int(trip.drone), []).append((trip, end))
    for drone, trips in by_drone.items():
        trips.sort(key=lambda te: te[0].start_s)
        turn = problem.fleet[int(classes[drone])].turnaround_s
        for (prev, prev_end), (nxt, _) in zip(trips, trips[1:]):
            if nxt.start_s < prev_end + turn - TOL_S:
                v.append(f"drone {drone}: trip {list(nxt.customers)} starts at {nxt.start_s:.3f} s, before the "
                         f"previous trip's end {prev_end:.3f} s + turnaround {turn} s")
    unserved = set(int(c) for c in solution.unserved)
    for c in problem.customers:
        if int(c) in elsewhere:
            continue
        count = served.get(int(c), 0)
        if count > 1:
            v.append(f"customer {problem.node_ids[c]} is served {count} times")
        if count and c in unserved:
            v.append(f"customer {problem.node_ids[c]} is served and declared unserved")
        if not count and c not in unserved:
            v.append(f"customer {problem.node_ids[c]} is not served")
        if not count and c in unserved:
            v.append(_unserved(problem, int(c)))
    makespan = max((r.end_s for r in reports), default=0.0)
    energies = [r.energy_j for r in reports]
    return MultiTripEvaluation(feasible=not v, violations=tuple(v), makespan_s=float(makespan),
                               energy_j=float(sum(energies)) if energies else 0.0,
                               flight_time_s=float(sum(r.flight_s for r in reports)),
                               drones_used=len(by_drone), trips=tuple(reports),
                               unserved=tuple(sorted(unserved)),
                               travel_s=float(sum(r.travel_s for r in reports)),
                               energy_cost=float(sum(r.energy_cost for r in reports)))


def _unserved(problem: MultiTripProblem, c: int) -> str:
    """The violation of a customer a plan declares unserved: which class could serve it alone, or none."""
    for k, cls in enumerate(problem.fleet):
        if problem.parcel_kg[c] <= cls.capacity_kg + 1e-12 and trip_energy(problem, k, (c,))[1]:
            probe = _walk(problem, k, Trip(-1, (c,), 0.0), [])
            late = problem.ready_s[c] > problem.due_s[c] or probe > problem.horizon_s + TOL_S
            if not late and max(cls.time_s[0, c], problem.ready_s[c]) <= problem.due_s[c] + TOL_S:
                return f"customer {problem.node_ids[c]} is declared unserved but class {cls.name!r} can serve it on a round trip"
    return (f"customer {problem.node_ids[c]} is not served: no drone class can serve it, even alone "
            f"(parcel {problem.parcel_kg[c]:.3f} kg)")
