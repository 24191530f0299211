"""Multi-trip solutions: which drone flies which customers, in which order, leaving when."""

from __future__ import annotations

from dataclasses import dataclass, field

from truckdrone.routing.problem import OBJECTIVES
from truckdrone.routing.solution import Trip, TripReport

__all__ = ["MultiTripEvaluation", "MultiTripSolution", "Trip", "TripReport"]


@dataclass(frozen=True)
class MultiTripSolution:
    """Trips of every drone and the customers left unserved.

    Attributes
    ----------
    trips : tuple of Trip
    unserved : tuple of int
        Customers no drone can serve (parcel over every capacity, or no
        energy- and time-feasible round trip).
    """

    trips: tuple[Trip, ...]
    unserved: tuple[int, ...] = ()

    def drone_trips(self, drone: int) -> list[Trip]:
        """Trips of ``drone`` by start time."""
        return sorted((t for t in self.trips if t.drone == drone), key=lambda t: t.start_s)


@dataclass(frozen=True)
class MultiTripEvaluation:
    """Objective values and violations of a multi-trip solution.

    Attributes
    ----------
    feasible : bool
        No violation.
    violations : tuple of str
    makespan_s : float
        End of the last trip [s].
    energy_j : float
        Total energy of all trips [J] (NaN for limit models).
    flight_time_s : float
        Total take-off-to-touchdown time, ground waiting excluded [s].
    drones_used : int
    trips : tuple of TripReport
    unserved : tuple of int
    travel_s : float
        Total leg flight time, Cheng et al.'s travel cost R [s].
    energy_cost : float
        Energy priced at the problem's δ, Cheng et al.'s E [$].
    """

    feasible: bool
    violations: tuple[str, ...]
    makespan_s: float
    energy_j: float
    flight_time_s: float
    drones_used: int
    trips: tuple[TripReport, ...] = field(default_factory=tuple)
    unserved: tuple[int, ...] = ()
    travel_s: float = 0.0
    energy_cost: float = 0.0

    def objective(self, name: str) -> float:
        """Value of objective ``name`` (see :data:`truckdrone.routing.problem.OBJECTIVES`)."""
        return {"makespan": self.makespan_s, "energy": self.energy_j, "flight_time": self.flight_time_s,
                "drones": float(self.drones_used), "travel": self.travel_s, "energy-cost": self.energy_cost,
                "travel+energy-cost": self.travel_s + self.energy_cost}[name]

    @property
    def objectives(self) -> dict[str, float]:
        """Every objective's value, by name."""
        return {name: self.objective(name) for name in OBJECTIVES}
