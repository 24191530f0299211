"""PyVRP's multi-trip (reload) model without the energy model ("energy-relaxed"), its trips re-checked.

Each drone is one PyVRP vehicle that reloads at the depot between trips
(``reload_depots=[depot]``); the parcels of a trip are a delivery load of two
dimensions, mass in integer grams (capacity: the class's payload per trip, rounded like the parcels)
and parcel count (capacity: the class's most parcels per trip).  Durations
are in 0.1 s (:data:`routing.multitrip.relaxed.TIME_UNIT`): leg time,
customer service, the turnaround (the shortest of the fleet) as the service of the depot, customer time
windows and the horizon as the end of the shift; distances are integer
metres.  Each drone class has its own PyVRP profile and vehicle type.
Customers are optional with a prize far above any route cost, so PyVRP
drops one only when it cannot fit it.  The objective is the total duration.

Range limit: PyVRP 0.14 has ``max_distance`` on a *route* (all trips of a
vehicle together), not on a trip, so the per-trip limit of
:func:`routing.multitrip.relaxed.range_limit_m` — the limit the OR-Tools
energy-relaxed comparison is given — cannot be stated to PyVRP.  It is
therefore checked afterwards: :func:`pyvrp_row` counts the trips that exceed
it as well as the trips the true energy model rejects.  Requires the
optional package ``pyvrp`` (extra ``bench``; written against 0.14, whose routes list their activities with a trip index).
"""

from __future__ import annotations

import math
import time

import numpy as np

from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.relaxed import TIME_UNIT, range_limit_m

PRIZE = 10 ** 12
"""Prize of a customer: above the cost of any route, so a customer is dropped only if it cannot be served."""


def pyvrp_available() -> bool:
    """Whether the optional package ``pyvrp`` can be imported."""
    try:
        import pyvrp  # noqa: F401
    except ImportError:
        return False
    return True


def pyvrp_routes(problem: MultiTripProblem, customers, time_limit_s: float = 10.0,
                 seed: int = 0) -> list[tuple[int, int, tuple[int, ...]]]:
    """Trips of PyVRP's reload model as (drone, trip index, customers in flight order).

    Parameters
    ----------
    problem : MultiTripProblem
    customers : iterable of int
        Customers (node indices) to offer; the others are left out of the model.
    time_limit_s : float
        PyVRP's ``MaxRuntime`` [s].
    seed : int
        PyVRP's random seed.

    Returns
    -------
    list of (int, int, tuple of int)
        One entry per non-empty trip; the drone is a fleet index
        (:attr:`MultiTripProblem.drone_class_index`).  Empty when PyVRP finds
        no feasible solution.
    """
    from pyvrp import Model
    from pyvrp.stop import MaxRuntime
    customers = [int(c) for c in customers]
    if not customers:
        return []
    nodes = np.asarray([0] + customers)
    horizon = problem.horizon_s if np.isfinite(problem.horizon_s) else 1e6
    end = int(horizon * TIME_UNIT)
    model = Model()
    turnaround = min(int(math.ceil(c.turnaround_s * TIME_UNIT)) for c in problem.fleet)
    locations = [model.add_location(0, 0) for _ in nodes]
    depot = model.add_depot(locations[0], tw_late=end, service_duration=turnaround)
    for loc, c in zip(locations[1:], customers):
        lo = int(math.ceil(problem.ready_s[c] * TIME_UNIT))
        hi = int(math.floor(min(problem.due_s[c], horizon) * TIME_UNIT))
        model.add_client(loc, delivery=[int(round(problem.parcel_kg[c] * 1000)), 1],
                         service_duration=int(round(problem.service_s[c] * TIME_UNIT)),
                         tw_early=lo, tw_late=max(lo, hi), prize=PRIZE, required=False)
    for k, cls in enumerate(problem.fleet):
        profile = model.add_profile(name=cls.name)
        model.add_vehicle_type(num_available=cls.count, start_depot=depot, end_depot=depot,
                               capacity=[int(round(min(cls.capacity_kg, 1e6) * 1000)), int(min(cls.max_parcels, 10_000))],
                               tw_late=end, unit_distance_cost=0, unit_duration_cost=1, profile=profile,
                               reload_depots=[depot], name=f"class{k}")
        dist = np.round(cls.distance_m[np.ix_(nodes, nodes)]).astype(np.int64)
        dur = np.round(cls.time_s[np.ix_(nodes, nodes)] * TIME_UNIT).astype(np.int64)
        for i, frm in enumerate(locations):
            for j, to in enumerate(locations):
                if i != j:
                    model.add_edge(frm, to, distance=int(dist[i, j]), duration=int(dur[i, j]), profile=profile)
    result = model.solve(stop=MaxRuntime(max(0.1, time_limit_s)), seed=seed, display=False)
    if not result.best.is_feasible():
        return []
    drones = {k: list(problem.drones_of(k)) for k in range(len(problem.fleet))}
    out = []
    for route in result.best.routes():
        drone = drones[route.vehicle_type()].pop(0)
        trips: dict[int, list[int]] = {}
        for act in route:  # a client activity's index is the client's, in the order they were added
            if act.is_client():
                trips.setdefault(int(act.trip), []).append(customers[int(act.idx)])
        out.extend((drone, r, tuple(seq)) for r, (_, seq) in enumerate(sorted(trips.items())))
    return out


def recheck(problem: MultiTripProblem, routes) -> dict:
    """Trips of an energy-relaxed model re-checked with the true model.

    Each trip is evaluated by :func:`routing.multitrip.trips.evaluate_trips`
    for its drone's class; the drone flies its trips in order, each starting
    a turnaround after the previous one ends (waiting for release times as
    the evaluator does).

    Returns
    -------
    dict
        ``trips``, ``energy_violations`` (trips the battery rejects),
        ``range_violations`` (trips longer than :func:`range_limit_m`),
        ``served`` (customers on some trip) and ``makespan_s`` (end of the
        last trip, NaN without trips).
    """
    from truckdrone.routing.multitrip.trips import evaluate_trips
    classes = problem.drone_class_index
    limits = [range_limit_m(problem, cls) for cls in problem.fleet]
    bad = over = 0
    end: dict[int, float] = {}
    for drone, _, seq in routes:
        k = int(classes[drone])
        cls = problem.fleet[k]
        data = evaluate_trips(problem, k, np.asarray([seq]))
        bad += int(not data.energy_ok[0])
        path = np.asarray((0, *seq, 0))
        over += int(cls.distance_m[path[:-1], path[1:]].sum() > limits[k] + 1e-6)
        start = end.get(drone, 0.0)
        end[drone] = max(start + data.duration_s[0], data.release_end_s[0]) + cls.turnaround_s
    makespan = max((e - problem.fleet[int(classes[d])].turnaround_s for d, e in end.items()), default=math.nan)
    return {"trips": len(routes), "energy_violations": bad, "range_violations": over,
            "served": sum(len(s) for _, _, s in routes), "makespan_s": float(makespan)}


def pyvrp_row(problem: MultiTripProblem, servable, time_limit_s: float) -> dict:
    """Benchmark columns ``pyvrp_*`` of one case; NaN columns and ``pyvrp_note`` when PyVRP is not installed."""
    keys = ("trips", "served", "energy_violations", "range_violations", "makespan_s", "runtime_s")
    if not pyvrp_available():
        return {**{f"pyvrp_{k}": math.nan for k in keys}, "pyvrp_note": "pyvrp not installed"}
    t0 = time.perf_counter()
    routes = pyvrp_routes(problem, servable, time_limit_s=time_limit_s)
    row = {f"pyvrp_{k}": v for k, v in recheck(problem, routes).items()}
    row["pyvrp_runtime_s"] = time.perf_counter() - t0
    row["pyvrp_note"] = "" if routes else "no feasible solution"
    return row
