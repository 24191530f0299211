"""Linear relaxation of the set-partitioning master: its bound and every trip's reduced cost.

The master of :func:`routing.multitrip.setpartition.solve_pool`'s decomposition
chooses trips so that every customer is served exactly once, within one load
row per drone class (Σ (D_t + turn) x_t ≤ count × (horizon + turn)).  Its LP
relaxation (GLOP) gives a bound z_LP and, from the optimal duals, a reduced
cost r_t ≥ 0 for every trip, such that every integer choice that uses trip t
costs at least z_LP + r_t (the duals of the load rows are ≤ 0 and their
rows hold, so dropping them only lowers the cost).  A choice costing at most
z_LP + Δ thus uses only trips with r_t ≤ Δ: the restricted pools of
:func:`routing.multitrip.setpartition.solve_pool`'s reduced-cost rounds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ortools.linear_solver import pywraplp


@dataclass(frozen=True)
class MasterLP:
    """The optimum of the LP relaxation.

    Attributes
    ----------
    bound : float
        z_LP, in the units of the costs given.
    reduced_cost : ndarray (n,)
        r_t ≥ 0 per trip, same units (clipped at 0 against round-off).
    """

    bound: float
    reduced_cost: np.ndarray


def master_lp(customers, costs, load_rows=()) -> MasterLP | None:
    """Solve the LP relaxation of the set-partitioning master with GLOP.

    Parameters
    ----------
    customers : sequence of tuple of int
        The customers of each trip.
    costs : array-like (n,)
        Each trip's cost (the first objective, in model units).
    load_rows : sequence of (indices, weights, capacity)
        One ≤ row per drone class: Σ weights[i] x[indices[i]] ≤ capacity.

    Returns
    -------
    MasterLP or None
        None when the LP is infeasible or GLOP stops without an optimum.
    """
    solver = pywraplp.Solver.CreateSolver("GLOP")
    n = len(customers)
    x = [solver.NumVar(0.0, 1.0, "") for _ in range(n)]
    rows: dict[int, object] = {}
    for t, trip in enumerate(customers):
        for c in trip:
            row = rows.get(c)
            if row is None:
                row = rows[c] = solver.Constraint(1.0, 1.0)
            row.SetCoefficient(x[t], 1.0)
    for indices, weights, capacity in load_rows:
        row = solver.Constraint(-solver.infinity(), float(capacity))
        for t, w in zip(indices, weights):
            row.SetCoefficient(x[int(t)], float(w))
    objective = solver.Objective()
    for t, c in enumerate(np.asarray(costs, dtype=float)):
        objective.SetCoefficient(x[t], float(c))
    objective.SetMinimization()
    if solver.Solve() != pywraplp.Solver.OPTIMAL:
        return None
    reduced = np.fromiter((v.reduced_cost() for v in x), dtype=float, count=n)
    return MasterLP(float(objective.Value()), np.maximum(reduced, 0.0))
