"""Arrays the FSTSP/mFSTSP search reads in its hot loops, computed once per problem.

Per drone: the sortie table of its type (:class:`routing.sortie_table.SortieTable`:
endurance window ``End[i, j, k]``, flight time ``τ'(i,j) + σ' + τ'(j,k)`` and
the candidate mask, which applies the structural rules, capacity and energy),
launch durations per node and the recovery duration.  Times in s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.sortie_table import SortieTable, sortie_table


@dataclass(frozen=True, eq=False)
class DroneData:
    """Hot-loop data of one drone."""

    id: int
    table: SortieTable
    launch_s: np.ndarray
    recovery_s: float

    @property
    def candidate(self) -> np.ndarray:
        """candidate[i, j, k]: sortie i → j → k is allowed (rules, capacity, energy)."""
        return self.table.candidate

    @property
    def end(self) -> np.ndarray:
        """End[i, j, k]: endurance window [s] (−inf if the energy is insufficient)."""
        return self.table.end

    @property
    def flight(self) -> np.ndarray:
        """flight[i, j, k]: take-off to touchdown without waiting [s]."""
        return self.table.flight


class Data:
    """Problem data for the search.

    Attributes
    ----------
    problem : Problem
    n, c1 : int
        Number of nodes (c + 2) and the end depot c + 1.
    tau : ndarray (n, n)
        Truck travel times [s].
    service : ndarray (n,)
        Truck service time per node [s].
    drones : list of DroneData
        In the problem's drone order; ``drone_index[id]`` gives the position.
    drone_ok : ndarray of bool (n,)
        Customers some drone can serve in some sortie.
    """

    def __init__(self, problem: Problem):
        self.problem = problem
        self.rules = problem.rules
        self.n = problem.truck_time_s.shape[0]
        self.c1 = problem.end_depot
        self.tau = np.asarray(problem.truck_time_s, dtype=float)
        self.tau_list = self.tau.tolist()
        self.service = np.asarray(problem.truck_service_s, dtype=float)
        self.service_list = self.service.tolist()
        self.drones = []
        for u in problem.uavs:
            launch = np.array([problem.launch_time_s(u.type, node) for node in range(self.n)])
            self.drones.append(DroneData(u.id, sortie_table(problem, u.type), launch, float(u.type.recovery_time_s)))
        self.drone_index = {d.id: x for x, d in enumerate(self.drones)}
        self.drone_ok = np.zeros(self.n, dtype=bool)
        for d in self.drones:
            self.drone_ok |= d.candidate.any(axis=(0, 2))
        self.lag_at_end = self.rules.drone_departs_at == "launch_end"
        self.window = self.rules.endurance_window
        self.sortie_info: dict = {}
        """Sortie (v, i, j, k) -> durations, flight time and End, filled on first use (see timing)."""

    def drone(self, drone_id: int) -> DroneData:
        """The data of drone ``drone_id``."""
        return self.drones[self.drone_index[drone_id]]
