"""What a solver returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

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
class SolveResult:
    """Best solution of a run, its evaluation and how the run went.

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

    @property
    def gap(self) -> float | None:
        """Relative gap (objective − bound) / objective, or None without a bound."""
        if self.bound_s is None or not self.objective_s or self.objective_s == float("inf"):
            return None
        return max(self.objective_s - self.bound_s, 0.0) / self.objective_s
