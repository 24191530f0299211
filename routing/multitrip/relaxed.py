"""OR-Tools routing with a range limit in place of the energy model ("energy-relaxed").

Multi-trip by chained vehicles: drone d gets R routing vehicles (its trips
1..R); vehicle r + 1 of a drone starts no earlier than vehicle r ends plus
the turnaround.  Dimensions: time (leg time + service, waiting allowed,
time windows, horizon), payload (capacity of a trip), parcels (most per
trip) and distance (the range limit of :func:`range_limit_m`).  The
objective is the total flight time plus, when the makespan leads, a large
weight on the span of the time dimension.  The energy of the trips it
returns is not checked here; callers do that with the true model.
"""

from __future__ import annotations

import math

import numpy as np
from ortools.constraint_solver import pywrapcp, routing_enums_pb2

from truckdrone.energy.models.fixed import FixedRange, FixedTime, Unlimited
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem
from truckdrone.routing.stop import StoppingCriterion, stopped

TIME_UNIT = 10.0
"""Routing time units per second (0.1 s)."""


def range_limit_m(problem: MultiTripProblem, cls: DroneClass) -> float:
    """Longest trip distance of the relaxed model [m].

    Power models: Zhang et al. (2020) eq. (17) out-and-back range at the mean
    parcel mass of the instance, doubled (the whole trip's distance).  Fixed
    range: its limit; fixed time: the endurance at cruise speed; unlimited: ∞.
    """
    model = cls.model
    if isinstance(model, FixedRange):
        return model.range_m_limit
    if isinstance(model, FixedTime):
        return model.endurance_s_limit * cls.drone.cruise_speed_m_s
    if isinstance(model, Unlimited) or model.kind == "limit":
        return math.inf
    mean = float(np.mean(problem.parcel_kg[1:]))
    return 2.0 * float(model.range_m(cls.battery, payload_kg=mean))


def relaxed_routes(problem: MultiTripProblem, customers, time_limit_s: float = 10.0,
                   trips_per_drone: int | None = None, guided: bool = True,
                   stop: StoppingCriterion | None = None) -> list[tuple[int, int, tuple[int, ...]]]:
    """Trips of the energy-relaxed routing model as (drone, slot, customers); empty if none found.

    ``guided``: guided local search until ``time_limit_s`` [s]; otherwise the first local optimum
    (sooner, within the same limit).  ``stop``: the search also ends at the first solution it
    finds once ``stop`` has no time left (e.g. an interrupt).
    """
    customers = [int(c) for c in customers]
    if not customers:
        return []
    nodes = [0] + customers
    n_drones = problem.n_drones
    if trips_per_drone is None:
        per_trip = max(1, min(min(c.max_parcels for c in problem.fleet), 3))
        trips_per_drone = max(1, math.ceil(len(customers) / (n_drones * per_trip)) + 1)
    trips_per_drone = max(1, min(trips_per_drone, max(1, 400 // n_drones)))
    vehicles = [(d, r) for d in range(n_drones) for r in range(trips_per_drone)]
    manager = pywrapcp.RoutingIndexManager(len(nodes), len(vehicles), 0)
    routing = pywrapcp.RoutingModel(manager)
    classes = problem.drone_class_index
    node_arr = np.asarray(nodes)

    def callbacks(matrix):
        mat = np.round(matrix).astype(np.int64)
        return routing.RegisterTransitMatrix(mat[np.ix_(node_arr, node_arr)].tolist())

    time_cb, dist_cb = [], []
    for cls in problem.fleet:
        t = (cls.time_s + problem.service_s[:, None]) * TIME_UNIT
        time_cb.append(callbacks(t))
        dist_cb.append(callbacks(cls.distance_m))
    v_cls = [int(classes[d]) for d, _ in vehicles]
    horizon = problem.horizon_s if np.isfinite(problem.horizon_s) else 1e6
    cap_t = int(horizon * TIME_UNIT)
    routing.AddDimensionWithVehicleTransits([time_cb[k] for k in v_cls], cap_t, cap_t, False, "time")
    tdim = routing.GetDimensionOrDie("time")
    for v, k in enumerate(v_cls):
        routing.SetArcCostEvaluatorOfVehicle(time_cb[k], v)
    limits = [range_limit_m(problem, c) for c in problem.fleet]
    if any(np.isfinite(limits)):
        routing.AddDimensionWithVehicleTransitAndCapacity(
            [dist_cb[k] for k in v_cls], 0, [int(min(limits[k], 1e9)) for k in v_cls], True, "distance")
    load_cb = routing.RegisterUnaryTransitVector([int(round(problem.parcel_kg[c] * 1000)) for c in nodes])
    routing.AddDimensionWithVehicleCapacity(load_cb, 0, [int(round(min(problem.fleet[k].capacity_kg, 1e6) * 1000)) for k in v_cls],
                                            True, "payload")
    count_cb = routing.RegisterUnaryTransitVector([0] + [1] * len(customers))
    routing.AddDimensionWithVehicleCapacity(count_cb, 0, [int(min(problem.fleet[k].max_parcels, 10_000)) for k in v_cls],
                                            True, "parcels")
    for pos, c in enumerate(nodes[1:], start=1):
        index = manager.NodeToIndex(pos)
        lo = int(math.ceil(problem.ready_s[c] * TIME_UNIT))
        hi = int(math.floor(min(problem.due_s[c], horizon) * TIME_UNIT))
        tdim.CumulVar(index).SetRange(lo, max(lo, hi))
        routing.AddDisjunction([index], 10 ** 9)
    solver = routing.solver()
    for v, (d, r) in enumerate(vehicles):
        if r > 0:
            turn = int(math.ceil(problem.fleet[v_cls[v]].turnaround_s * TIME_UNIT))
            solver.Add(tdim.CumulVar(routing.Start(v)) >= tdim.CumulVar(routing.End(v - 1)) + turn)
        tdim.CumulVar(routing.End(v)).SetMax(cap_t)
    if problem.objective[0] == "makespan":
        tdim.SetGlobalSpanCostCoefficient(100)
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PARALLEL_CHEAPEST_INSERTION
    params.local_search_metaheuristic = (routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH if guided
                                         else routing_enums_pb2.LocalSearchMetaheuristic.GREEDY_DESCENT)
    params.time_limit.FromMilliseconds(max(100, int(time_limit_s * 1000)))
    if stop is not None:
        routing.AddAtSolutionCallback(lambda: solver.FinishCurrentSearch() if stopped(stop) else None)
    solution = routing.SolveWithParameters(params)
    if solution is None:
        return []
    out = []
    for v, (d, r) in enumerate(vehicles):
        index = routing.Start(v)
        seq = []
        index = solution.Value(routing.NextVar(index))
        while not routing.IsEnd(index):
            seq.append(nodes[manager.IndexToNode(index)])
            index = solution.Value(routing.NextVar(index))
        if seq:
            out.append((d, r, tuple(seq)))
    return out
