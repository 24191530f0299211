"""Truck tours by the OR-Tools routing library (directed times, guided local search)."""

from __future__ import annotations

import numpy as np
from ortools.constraint_solver import pywrapcp, routing_enums_pb2

SCALE = 1000
"""Travel times are given to OR-Tools in ms (integers)."""


def truck_tour(tau: np.ndarray, nodes, start: int, end: int, time_limit_s: float = 1.0,
               solution_limit: int | None = None) -> list[int]:
    """Shortest directed path start → every node of ``nodes`` → end.

    Parameters
    ----------
    tau : ndarray (n, n)
        Travel times [s].
    nodes : sequence of int
        Nodes to visit (without start and end).
    time_limit_s : float
        Time limit of the guided local search [s].
    solution_limit : int, optional
        Stop the search after this many solutions (makes the result independent
        of the machine's speed when it binds before the time limit).

    Returns
    -------
    list of int
        ``[start, …, end]``.
    """
    nodes = [int(x) for x in nodes]
    if len(nodes) <= 1:
        return [start, *nodes, end]
    allnodes = [start, end, *nodes]
    sub = np.rint(np.asarray(tau)[np.ix_(allnodes, allnodes)] * SCALE).astype(np.int64)
    sub[:, 0] = 0        # nothing returns to the start
    sub[1, :] = 0        # the end is last
    found = _solve(sub, time_limit_s, solution_limit)
    if found is None:
        # the time limit ran out before the first tour (a busy machine): the first-solution heuristic alone
        found = _solve(sub, None, 1)
    if found is None:
        raise RuntimeError("OR-Tools found no truck tour")
    manager, routing, sol = found
    out = []
    index = routing.Start(0)
    while True:
        out.append(allnodes[manager.IndexToNode(index)])
        if routing.IsEnd(index):
            break
        index = sol.Value(routing.NextVar(index))
    return out



def _solve(sub: np.ndarray, time_limit_s: float | None, solution_limit: int | None):
    """OR-Tools on the integer matrix ``sub`` (start 0, end 1): (manager, model, solution), or None."""
    manager = pywrapcp.RoutingIndexManager(len(sub), 1, [0], [1])
    routing = pywrapcp.RoutingModel(manager)
    routing.SetArcCostEvaluatorOfAllVehicles(routing.RegisterTransitMatrix(sub.tolist()))
    params = pywrapcp.DefaultRoutingSearchParameters()
    params.first_solution_strategy = routing_enums_pb2.FirstSolutionStrategy.PATH_CHEAPEST_ARC
    params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    if time_limit_s is not None:
        params.time_limit.FromMilliseconds(max(int(time_limit_s * 1000), 1))
    if solution_limit is not None:
        params.solution_limit = int(solution_limit)
    sol = routing.SolveWithParameters(params)
    return None if sol is None else (manager, routing, sol)
