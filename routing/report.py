"""Readable text of schedules and evaluation summaries (used by the command line)."""

from __future__ import annotations

from truckdrone.routing.problem import Problem
from truckdrone.routing.solution import Evaluation, Solution


def summary(problem: Problem, solution: Solution, evaluation: Evaluation) -> dict:
    """The keys every command reports about one evaluated solution."""
    return {
        "makespan_s": evaluation.makespan_s,
        "feasible": evaluation.feasible,
        "violations": list(evaluation.violations),
        "n_drone_customers": len(solution.drone_customers) + len(solution.trip_customers),
        "n_truck_customers": len(solution.truck_customers(problem.end_depot)),
    }


def schedule_text(problem: Problem, evaluation: Evaluation) -> str:
    """The schedule as a Gantt-like list: one block for the truck, one per drone."""
    sch = evaluation.schedule
    if sch is None:
        return "no schedule: " + "; ".join(evaluation.violations)
    df = evaluation.to_dataframe()
    lines = [f"problem {problem.name}: makespan {evaluation.makespan_s:.3f} s "
             f"({'feasible' if evaluation.feasible else 'INFEASIBLE'})"]
    groups = dict(tuple(df.groupby("vehicle", sort=False)))
    stops = {(f"drone {t.drone}", t.start_s): ",".join(map(str, t.customers)) for t in evaluation.trips}
    for vehicle in ["truck"] + [f"drone {d}" for d in problem.drone_ids]:
        part = groups.get(vehicle)
        if part is None:
            continue
        lines.append(f"{vehicle}:")
        for r in part.itertuples():
            if r.activity == "trip":
                where = f"0 -> {stops.get((vehicle, r.start_s), '?')} -> 0"
            else:
                where = f"{r.from_node}" if r.from_node == r.to_node else f"{r.from_node} -> {r.to_node}"
            lines.append(f"  {r.start_s:10.3f} - {r.end_s:10.3f}  {r.activity:<16} {where}")
    for t in sch.sorties:
        s = t.sortie
        energy = "" if t.energy_j != t.energy_j else f", energy {t.energy_j / 3600:.2f} Wh"
        speeds = "/".join(f"{v:.2f}" for v in t.speeds_m_s)
        lines.append(f"sortie drone {s.drone} {s.launch} -> {','.join(map(str, s.customers))} -> {s.recovery}: "
                     f"speeds {speeds} m/s, hover {t.hover_s:.1f} s, window {t.endurance_s:.1f} s, "
                     f"slack {t.slack_s:.1f} s{energy}")
    for t in evaluation.trips:
        energy = "" if t.energy_j != t.energy_j else f", energy {t.energy_j / 3600:.2f} Wh"
        lines.append(f"trip drone {t.drone} 0 -> {','.join(map(str, t.customers))} -> 0: "
                     f"{t.start_s:.1f} - {t.end_s:.1f} s, payload {t.payload_kg:.3f} kg{energy}")
    for v in evaluation.violations:
        lines.append(f"violation: {v}")
    return "\n".join(lines)


def sustainability_table(problem: Problem, solution: Solution, evaluation: Evaluation, truck=None):
    """Energy [Wh], CO₂e [kg] and cost per delivery of the truck and the drones (Figliozzi 2018).

    The truck's energy follows from its road distance (``Problem.truck_distance_m``)
    and the ground vehicle's energy per km (default the diesel van of
    Figliozzi's Table 3); the drones' from the energy of every sortie under
    the problem's energy model.  Returns None when the problem has no road
    distances or the energy model has no power (limit models).
    """
    import math

    from truckdrone.energy.sustainability.plan import plan_report
    from truckdrone.energy.sustainability.vehicles import DIESEL_VAN

    if problem.truck_distance_m is None or evaluation.schedule is None:
        return None
    energies = evaluation.sortie_energy_j
    if any(not math.isfinite(e) for e in energies):
        return None
    route = solution.truck_route
    distance = float(sum(problem.truck_distance_m[a, b] for a, b in zip(route, route[1:])))
    return plan_report(n_truck_deliveries=len(solution.truck_customers(problem.end_depot)),
                       n_drone_deliveries=len(solution.drone_customers), drone_energies_j=energies,
                       truck_distance_m=distance, truck=truck or DIESEL_VAN)
