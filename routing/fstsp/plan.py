"""The search's mutable plan: a truck route and single-customer sorties (v, i, j, k)."""

from __future__ import annotations

from dataclasses import dataclass, field

from truckdrone.routing.solution import Solution, Sortie


@dataclass
class Plan:
    """Truck route (0 … c+1) and sorties as tuples (drone id, launch, customer, recovery)."""

    route: list
    sorties: list = field(default_factory=list)

    def key(self) -> tuple:
        """Hashable identity of the decisions."""
        return tuple(self.route), tuple(sorted(self.sorties))

    def to_solution(self, orders: dict | None = None) -> Solution:
        """The plan as a :class:`routing.solution.Solution` (with ``orders`` if given)."""
        sorties = tuple(Sortie(v, i, (j,), k) for v, i, j, k in sorted(self.sorties))
        return Solution(tuple(self.route), sorties, orders or {})

    @classmethod
    def from_solution(cls, solution: Solution) -> "Plan":
        """A plan from a solution whose sorties serve one customer each."""
        sorties = []
        for s in solution.sorties:
            if len(s.customers) != 1:
                raise ValueError(f"sortie of drone {s.drone} serves {len(s.customers)} customers; "
                                 "the FSTSP search handles single-customer sorties")
            sorties.append((s.drone, s.launch, s.customers[0], s.recovery))
        return cls(list(solution.truck_route), sorties)
