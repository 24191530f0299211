"""What a solver returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import pandas as pd

from truckdrone.routing.solution import Evaluation, Solution

Status = Literal["optimal", "feasible", "infeasible", "unknown"]


@dataclass(frozen=True)
class Statistics:
    """Search statistics.

    Attributes
    ----------
    iterations : int
        Iterations (or nodes) of the search.
    time_to_best_s : float
        Wall time when the best solution was found [s].
    objective_trace : tuple of (float, float)
        (wall time [s], best objective [s]) each time the best improved.
    evaluations : int
        Candidate schedules evaluated.
    """

    iterations: int = 0
    time_to_best_s: float = 0.0
    objective_trace: tuple[tuple[float, float], ...] = ()
    evaluations: int = 0


@dataclass(frozen=True)
class Result:
    """Best solution of a run, its evaluation and how the run went.

    ``summary()`` gives the headline numbers, ``schedule_frame()`` one row per
    activity of every vehicle and ``flights_frame()`` one row per sortie and
    trip with its energy and slack.

    Attributes
    ----------
    solution : Solution or None
        Best solution found (None if none).
    evaluation : Evaluation or None
        Its evaluation by :func:`routing.evaluate.evaluate`.
    status : {"optimal", "feasible", "infeasible", "unknown"}
    objective_s : float
        Makespan of ``solution`` [s] (``inf`` if none).
    bound_s : float or None
        Proven lower bound [s] (exact methods), else None.
    runtime_s : float
        Wall time of the run [s].
    statistics : Statistics
    """

    solution: Solution | None
    evaluation: Evaluation | None
    status: Status
    objective_s: float
    bound_s: float | None
    runtime_s: float
    statistics: Statistics = field(default_factory=Statistics)

    def summary(self) -> dict:
        """Status, objective [s], bound [s], gap, feasibility, run time [s], iterations, plan size and energy [J]."""
        ev = self.evaluation
        sol = self.solution
        return {"status": self.status, "objective_s": self.objective_s, "bound_s": self.bound_s, "gap": self.gap,
                "feasible": bool(ev.feasible) if ev else False, "runtime_s": self.runtime_s,
                "iterations": self.statistics.iterations,
                "truck_customers": max(len(sol.truck_route) - 2, 0) if sol else 0,
                "sorties": len(sol.sorties) if sol else 0, "trips": len(sol.trips) if sol else 0,
                "drone_energy_j": ev.energy_j if ev else float("nan")}

    def schedule_frame(self) -> pd.DataFrame:
        """One row per activity of every vehicle (:meth:`Evaluation.to_dataframe`); empty without a plan."""
        if self.evaluation is None:
            return pd.DataFrame(columns=["vehicle", "activity", "from_node", "to_node", "start_s", "end_s"])
        return self.evaluation.to_dataframe()

    def flights_frame(self) -> pd.DataFrame:
        """One row per sortie and trip with energy [J] and slack [s] (:meth:`Evaluation.flights_frame`)."""
        if self.evaluation is None:
            return pd.DataFrame(columns=["drone", "kind", "customers", "start_s", "end_s", "energy_j", "slack_s"])
        return self.evaluation.flights_frame()

    @property
    def gap(self) -> float | None:
        """Relative gap (objective − bound) / objective, or None without a bound."""
        if self.bound_s is None or not self.objective_s or self.objective_s == float("inf"):
            return None
        return max(self.objective_s - self.bound_s, 0.0) / self.objective_s
