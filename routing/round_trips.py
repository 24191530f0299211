"""Round trips: sorties recovered at the stop they were launched from while the truck waits.

Allowed by :attr:`routing.problem.Rules.allow_return_to_launch` (the TSP-D of
Agatz et al. 2018, :meth:`routing.problem.Rules.tspd`).  The round trips of a
drone at a stop form one block, back to back in the solution's order, after
the drone's recovery there and before its next launch there; the evaluator
(:mod:`routing.evaluate`) and the search for operation orders
(:mod:`routing.operation_order`) time them alike.
"""

from __future__ import annotations

from truckdrone.routing.problem import Problem
from truckdrone.routing.solution import Solution, Sortie


def round_trips(solution: Solution) -> dict[int, dict[int, list[Sortie]]]:
    """Sorties recovered where they were launched: node -> drone -> sorties, in the solution's order."""
    out: dict[int, dict[int, list[Sortie]]] = {}
    for s in solution.sorties:
        if s.launch == s.recovery:
            out.setdefault(s.launch, {}).setdefault(s.drone, []).append(s)
    return out


def round_trip_s(problem: Problem, s: Sortie, flight_s: float) -> tuple[float, float, float]:
    """Take-off, touchdown and end of a round trip ``s`` from its start at the stop [s after the start].

    The launch takes s_L; the drone takes off at its end (or start, see
    :class:`routing.problem.Rules`), flies ``flight_s`` and is recovered, in s_R, once it is
    back and the launch is over.
    """
    dtype = problem.uav(s.drone).type
    launch = problem.launch_time_s(dtype, s.launch)
    takeoff = launch if problem.rules.drone_departs_at == "launch_end" else 0.0
    touchdown = takeoff + flight_s
    return takeoff, touchdown, max(touchdown, launch) + float(dtype.recovery_time_s)


def round_trip_blocks(problem: Problem, solution: Solution, flight: dict) -> dict[int, dict[int, float]]:
    """Duration of all round trips of each drone at each stop, back to back: node -> drone -> [s]."""
    return {node: {v: sum(round_trip_s(problem, s, flight[s])[2] for s in lst) for v, lst in by_drone.items()}
            for node, by_drone in round_trips(solution).items()}
