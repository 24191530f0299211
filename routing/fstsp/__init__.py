"""Heuristic solver for one truck with k ≥ 1 drones (FSTSP, mFSTSP) under any energy model.

>>> from routing.fstsp import solve
>>> from routing.stop import MaxRuntime
>>> result = solve(problem, stop=MaxRuntime(10), seed=0)    # doctest: +SKIP
>>> result.objective_s, result.evaluation.feasible               # doctest: +SKIP
>>> truck_work_bound(problem, time_limit_s=30).bound_s          # doctest: +SKIP
"""

from truckdrone.routing.fstsp.bound import Bound, truck_work_bound
from truckdrone.routing.fstsp.search import Progress, SearchParameters
from truckdrone.routing.fstsp.solver import solve

__all__ = ["solve", "Progress", "SearchParameters", "truck_work_bound", "Bound"]
