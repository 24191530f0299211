"""CP-SAT model of the FSTSP / mFSTSP on integer time (the relaxation the exact solver optimises).

Decisions
---------
* ``arc[a, b]``: the truck drives a → b; an ``AddCircuit`` over nodes 0..c+1
  with the fixed arc c+1 → 0 and a self-loop on every customer the truck skips;
* ``x[t, i, j, k]``: a drone of type ``t`` flies the sortie i → j → k, one
  variable per candidate of the type's :class:`routing.sortie_table.SortieTable`
  (energy feasibility is settled there, before the search, for any energy
  model).  Drones of one type are interchangeable, so the model does not name
  them; a cumulative constraint of capacity "number of drones of the type"
  over the drones' busy intervals (start of launch → end of recovery) is
  exactly the condition that the sorties can be given to that many drones
  (an interval graph is coloured with as many colours as its largest clique);
  names are given afterwards (:func:`extract`);
* times: truck arrival ``a[n]`` and departure ``h[n]``, and per drone customer
  j the start and end of its launch and recovery.  The operations at a stop are
  optional intervals in one ``AddNoOverlap`` (the delivery, every launch and
  every recovery when ``require_driver``; launches and recoveries only
  otherwise), inside [a[n], h[n]].  Under ``relaunch_overlaps_launch`` a
  sortie also has a take-off time, after its launch's end and (through the
  drone's busy intervals, which then start at take-off) after the recovery
  that precedes it: a relaunch's launch interval may lie before that
  recovery, i.e. during the wait for the drone, which is Murray & Chu's
  max(arrival + s_L + s_R, touchdown + s_R) (see :func:`check_rules` for the
  rules this needs).  A depot launch that does not hold the truck
  (``depot_launch_holds_truck``) is not bounded by h[0].

Rounding
--------
Every duration [s] is multiplied by ``scale`` and rounded **down**, every
endurance window rounded **up** plus one unit.  Take any schedule of the
real problem and map each primary time t (arrivals, departures, starts of
operations) to ⌊t·scale⌋ and each end of an operation to its rounded start
plus its rounded duration.  Because ⌊x + y⌋ ≥ ⌊x⌋ + ⌊y⌋ every constraint
``t_b ≥ t_a + w`` holds for the mapped times with ⌊w·scale⌋, and because
⌊x⌋ − ⌊y⌋ ≤ ⌈x − y⌉ an endurance ``D − T ≤ End`` holds with ⌈End·scale⌉ + 1
(the extra unit covers the end of a launch, which is a derived time).  So the
integer model is a relaxation: its optimum, divided by ``scale``, is a valid
lower bound of the real optimum.  A solution of the model is re-timed exactly
by :func:`routing.evaluate.evaluate`; it is at most a few units per
operation on the critical chain above the model's value.

With ``relaunch_overlaps_launch``, map a relaunch's launch interval to start
where the recovery before it could have started without waiting, that
recovery to the later of its own start and the launch's end, and the
take-off to the later of the two ends: every constraint still holds (the
recovery may start later than in the schedule, which no endurance window
allowed with these rules counts).

Redundant constraints (valid for every schedule; they give the LP relaxation
its strength): the truck's chain — with ``require_driver`` every operation is
done by the driver, so the makespan is at least the route's travel time plus
the durations of all deliveries, launches and recoveries — and, per drone
type, the total busy time of its sorties is at most (number of drones) ×
makespan.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from ortools.sat.python import cp_model

from truckdrone.energy.errors import InputError
from truckdrone.routing.problem import DroneType, Problem
from truckdrone.routing.sortie_table import sortie_table

_EPS = 1e-7
"""Guard of the floor/ceil roundings against binary noise, in units."""


def floor_units(seconds: float, scale: float) -> int:
    """⌊seconds·scale⌋ (with a guard of 1e-7 unit against binary noise)."""
    return int(math.floor(seconds * scale + _EPS))


def ceil_units(seconds: float, scale: float) -> int:
    """⌈seconds·scale⌉ (with the same guard)."""
    return int(math.ceil(seconds * scale - _EPS))


@dataclass
class TypeData:
    """Drones of one type: how many, their candidates and their durations."""

    dtype: DroneType
    drone_ids: list[int]
    candidates: list[tuple[int, int, int]]
    flight_s: dict
    end_s: dict
    launch_s: np.ndarray
    recovery_s: float


def drone_types(problem: Problem, relaxed_speeds: bool = False) -> list[TypeData]:
    """Group the fleet by drone type, with each type's candidate sorties (i, j, k).

    ``relaxed_speeds``: chosen-speed types get the sortie table's bounds over
    continuous speeds (:class:`routing.sortie_table.SortieTable` ``relaxed``).
    """
    groups: dict[int, TypeData] = {}
    n = problem.truck_time_s.shape[0]
    for u in problem.uavs:
        key = id(u.type)
        if key not in groups:
            table = sortie_table(problem, u.type, relaxed_speeds)
            cand = [tuple(int(v) for v in ijk) for ijk in np.argwhere(table.candidate)]
            launch = np.array([problem.launch_time_s(u.type, node) for node in range(n)])
            groups[key] = TypeData(u.type, [], cand, {s: float(table.flight[s]) for s in cand},
                                   {s: float(table.end[s]) for s in cand}, launch, float(u.type.recovery_time_s))
        groups[key].drone_ids.append(u.id)
    return list(groups.values())


@dataclass
class Model:
    """The CP-SAT model and the handles :func:`extract` needs."""

    cp: cp_model.CpModel
    scale: float
    horizon: int
    makespan: cp_model.IntVar
    arcs: dict
    visit: dict
    x: dict
    launch_start: dict
    launch_end: dict
    recovery_start: dict
    recovery_end: dict
    serve_start: dict
    types: list[TypeData]
    arrival: dict
    depart: dict
    launch_lit: dict = field(default_factory=dict)
    recovery_lit: dict = field(default_factory=dict)
    takeoff: dict = field(default_factory=dict)


def build(problem: Problem, types: list[TypeData], upper_bound_s: float, scale: float) -> Model:
    """The CP-SAT model of ``problem`` with makespan ≤ ``upper_bound_s``.

    Parameters
    ----------
    problem : Problem
    types : list of TypeData
        From :func:`drone_types`.
    upper_bound_s : float
        Makespan of a known solution [s]; the model looks for one at least as good.
    scale : float
        Time units per second.
    """
    rules = problem.rules
    driver = rules.require_driver
    at_depot = rules.require_truck_at_depot
    overlap = rules.relaunch_overlaps_launch
    check_rules(rules, types)
    depot_holds = at_depot and rules.depot_launch_holds_truck
    c1 = problem.end_depot
    nodes = range(c1 + 1)
    customers = list(problem.customers)
    tau = problem.truck_time_s
    fl = lambda s: floor_units(s, scale)  # noqa: E731
    limit = ceil_units(upper_bound_s, scale)
    horizon = limit + 1
    if not at_depot:
        # drones recovered at the end depot without the truck may land after the makespan: leave room
        # for every sortie done one after the other after it
        longest: dict[int, float] = {}
        for t in types:
            for s in t.candidates:
                d = t.launch_s[s[0]] + t.flight_s[s] + t.recovery_s
                longest[s[1]] = max(longest.get(s[1], 0.0), d)
        horizon += ceil_units(sum(longest.values()), scale)
    m = cp_model.CpModel()

    def time_var(name):
        return m.NewIntVar(0, horizon, name)

    # ---- truck route ---------------------------------------------------------------------------------
    drone_able = {j for t in types for (_, j, _) in t.candidates}
    visit = {j: m.NewBoolVar(f"visit{j}") for j in customers if j in drone_able}
    visit_of = lambda j: visit.get(j, 1)  # noqa: E731
    arcs = {}
    circuit = [(c1, 0, m.NewConstant(1))]
    for a in nodes:
        if a == c1:
            continue
        for b in nodes:
            if b == 0 or b == a:
                continue
            arcs[a, b] = m.NewBoolVar(f"arc{a}_{b}")
            circuit.append((a, b, arcs[a, b]))
    for j in customers:
        if j in drone_able:
            circuit.append((j, j, visit[j].Not()))
    m.AddCircuit(circuit)
    arrival = {n: time_var(f"a{n}") for n in nodes}
    depart = {n: time_var(f"h{n}") for n in nodes}
    m.Add(arrival[0] == 0)
    if not at_depot:
        m.Add(depart[0] == 0)
    for (a, b), lit in arcs.items():
        m.Add(arrival[b] >= depart[a] + fl(tau[a, b])).OnlyEnforceIf(lit)
    for n in nodes:
        m.Add(depart[n] >= arrival[n])
    makespan = depart[c1] if at_depot else arrival[c1]

    # ---- sorties -------------------------------------------------------------------------------------
    x = {}
    for ti, t in enumerate(types):
        for s in t.candidates:
            x[ti, s] = m.NewBoolVar(f"x{ti}_{s[0]}_{s[1]}_{s[2]}")
    by_customer: dict[int, list] = {}
    launch_lit: dict = {}
    recovery_lit: dict = {}
    for (ti, (i, j, k)), lit in x.items():
        by_customer.setdefault(j, []).append(((ti, (i, j, k)), lit))
        launch_lit.setdefault((ti, i, j), []).append(lit)
        recovery_lit.setdefault((ti, k, j), []).append(lit)
    for j in drone_able:
        m.Add(visit[j] + sum(lit for _, lit in by_customer[j]) == 1)

    def presence(lits, name):
        if len(lits) == 1:
            return lits[0]
        b = m.NewBoolVar(name)
        m.Add(b == sum(lits))
        return b

    launch_lit = {key: presence(lits, f"yl{key}") for key, lits in launch_lit.items()}
    recovery_lit = {key: presence(lits, f"yr{key}") for key, lits in recovery_lit.items()}
    for (ti, n, j), lit in list(launch_lit.items()) + list(recovery_lit.items()):
        if n in visit:
            m.AddImplication(lit, visit[n])
    for ti, t in enumerate(types):
        for n in nodes:
            for table in (launch_lit, recovery_lit):
                lits = [lit for (tj, node, _), lit in table.items() if tj == ti and node == n]
                if len(lits) > len(t.drone_ids):
                    m.Add(sum(lits) <= len(t.drone_ids))

    ls, le, rs, re_ = {}, {}, {}, {}
    for j in by_customer:
        ls[j], le[j], rs[j], re_[j] = (time_var(f"{p}{j}") for p in ("ls", "le", "rs", "re"))
    ops: dict[int, list] = {n: [] for n in nodes}
    busy: dict[int, list] = {ti: [] for ti in range(len(types))}
    serve_start = {}
    for j in customers:
        serve_start[j] = time_var(f"ss{j}")
        end = time_var(f"se{j}")
        dur = fl(problem.truck_service_s[j])
        if j in visit:
            interval = m.NewOptionalIntervalVar(serve_start[j], dur, end, visit[j], f"S{j}")
        else:
            interval = m.NewIntervalVar(serve_start[j], dur, end, f"S{j}")
        m.Add(serve_start[j] >= arrival[j])
        m.Add(end <= depart[j])
        if driver:
            ops[j].append(interval)
    for (ti, n, j), lit in launch_lit.items():
        t = types[ti]
        interval = m.NewOptionalIntervalVar(ls[j], fl(t.launch_s[n]), le[j], lit, f"L{ti}_{n}_{j}")
        ops[n].append(interval)
        m.Add(ls[j] >= arrival[n]).OnlyEnforceIf(lit)
        if depot_holds or n != 0:
            m.Add(le[j] <= depart[n]).OnlyEnforceIf(lit)
    for (ti, n, j), lit in recovery_lit.items():
        t = types[ti]
        interval = m.NewOptionalIntervalVar(rs[j], fl(t.recovery_s), re_[j], lit, f"R{ti}_{n}_{j}")
        ops[n].append(interval)
        if at_depot or n != c1:
            m.Add(rs[j] >= arrival[n]).OnlyEnforceIf(lit)
            m.Add(re_[j] <= depart[n]).OnlyEnforceIf(lit)
    for n in nodes:
        if len(ops[n]) > 1:
            m.AddNoOverlap(ops[n])

    # ---- drone timing and endurance ----------------------------------------------------------------
    lag_end = rules.drone_departs_at == "launch_end"
    window = rules.endurance_window
    tk = {}
    for j, items in by_customer.items():
        if overlap:
            # the launch interval may lie before the recovery of the same drone (its s_L overlapping the
            # wait); the drone takes off at the later of the launch's end and that recovery's end, which
            # the busy intervals below enforce
            takeoff = tk[j] = time_var(f"tk{j}")
            m.Add(takeoff >= le[j])
            for (_, (i, _, _)), lit in items:
                if depot_holds or i != 0:
                    m.Add(takeoff <= depart[i]).OnlyEnforceIf(lit)
        else:
            takeoff = le[j] if lag_end else ls[j]
        m.Add(rs[j] >= takeoff + sum(fl(types[ti].flight_s[s]) * lit for (ti, s), lit in items))
        # drone j is busy from the start of its launch (its take-off when launches overlap recoveries)
        # to the end of its recovery
        start, end = _busy_window(m, at_depot, c1, j, items, takeoff if overlap else ls[j], re_[j], horizon)
        for ti in {ti for (ti, _), _ in items}:
            lits = [lit for (tj, _), lit in items if tj == ti]
            present = presence(lits, f"d{ti}_{j}")
            size = m.NewIntVar(0, horizon, f"busy{ti}_{j}")
            busy[ti].append(m.NewOptionalIntervalVar(start, size, end, present, f"B{ti}_{j}"))
        if window == "takeoff_to_touchdown":
            terms = []
            for (ti, s), lit in items:
                e = types[ti].end_s[s]
                terms.append((min(ceil_units(e, scale) + 1, horizon) if math.isfinite(e) else horizon, lit))
            if any(w < horizon for w, _ in terms):
                m.Add(rs[j] - takeoff <= sum(w * lit for w, lit in terms) + horizon * visit_of(j))
        elif window == "launch_to_recovery_end":
            terms = []
            for (ti, s), lit in items:
                e = types[ti].end_s[s]
                w = horizon if s[0] == 0 or not math.isfinite(e) else min(ceil_units(e, scale) + 1, horizon)
                terms.append((w, lit))
            if any(w < horizon for w, _ in terms):
                m.Add(re_[j] - ls[j] <= sum(w * lit for w, lit in terms) + horizon * visit_of(j))
    for ti, t in enumerate(types):
        intervals = busy[ti]
        if len(t.drone_ids) == 1:
            m.AddNoOverlap(intervals)
        else:
            m.AddCumulative(intervals, [1] * len(intervals), len(t.drone_ids))

    # ---- redundant linear bounds --------------------------------------------------------------------
    chain = [fl(tau[a, b]) * lit for (a, b), lit in arcs.items()]
    if driver:
        chain += [fl(problem.truck_service_s[j]) * visit[j] for j in customers if j in drone_able]
        fixed = sum(fl(problem.truck_service_s[j]) for j in customers if j not in drone_able)
    else:
        fixed = 0
    for (ti, n, j), lit in launch_lit.items():
        if depot_holds or n != 0:
            chain.append(fl(types[ti].launch_s[n]) * lit)
    for (ti, n, j), lit in recovery_lit.items():
        if at_depot or n != c1:
            chain.append(fl(types[ti].recovery_s) * lit)
    m.Add(makespan >= sum(chain) + fixed)
    if at_depot:
        for ti, t in enumerate(types):
            work = []
            for (tj, (i, j, k)), lit in x.items():
                if tj != ti:
                    continue
                sl, f = fl(t.launch_s[i]), fl(t.flight_s[(i, j, k)])
                if overlap:
                    sl = 0  # a relaunch's s_L may overlap the recovery before it
                work.append(((sl + f if lag_end else max(sl, f)) + fl(t.recovery_s)) * lit)
            if work:
                m.Add(sum(work) <= len(t.drone_ids) * makespan)
    m.Add(makespan <= limit)
    m.Minimize(makespan)
    return Model(m, scale, horizon, makespan, arcs, visit, x, ls, le, rs, re_, serve_start, types, arrival, depart,
                 launch_lit, recovery_lit, tk)


def check_rules(rules, types: list[TypeData]) -> None:
    """Refuse the ``relaunch_overlaps_launch`` combinations the model does not bound correctly.

    The model pairs a launch with the recovery before it through the drone's
    busy intervals, which needs one drone per type, take-off at the end of the
    launch, and no endurance window that counts the touchdown (the launch may
    be placed before the recovery, which can then start later than in the
    evaluator's schedule).

    Raises
    ------
    InputError
        Naming the rule combination.
    """
    if not rules.relaunch_overlaps_launch:
        return
    if any(len(t.drone_ids) > 1 for t in types):
        raise InputError("rules: relaunch_overlaps_launch is supported by the exact solver only with one drone "
                         "of each type")
    if rules.drone_departs_at != "launch_end" or rules.endurance_window != "flight_plus_recovery":
        raise InputError("rules: relaunch_overlaps_launch is supported by the exact solver only with "
                         "drone_departs_at='launch_end' and endurance_window='flight_plus_recovery'")


def _busy_window(m: cp_model.CpModel, at_depot: bool, c1: int, j: int, items, launch_start, recovery_end,
                 horizon: int):
    """Start and end of the time a drone serving j is unavailable to others.

    With the truck at the depots this is launch start → recovery end: depot
    launches come before, and end-depot recoveries after, every other
    operation of the truck, so the time order of the intervals is the route
    order.  Without it, depot launches may happen while the truck is away and
    end-depot recoveries before it is back; a drone launched at the depot
    must then be on its first sortie (its interval starts at 0) and one
    recovered at the end depot on its last (its interval ends at the horizon).
    """
    if at_depot:
        return launch_start, recovery_end
    out = []
    for var, node, pos, bound in ((launch_start, 0, 0, 0), (recovery_end, c1, 2, horizon)):
        lits = [lit for (_, s), lit in items if s[pos] == node]
        if not lits:
            out.append(var)
            continue
        at = m.NewBoolVar(f"depot{pos}_{j}")
        m.Add(at == sum(lits))
        window = m.NewIntVar(0, horizon, f"busy{pos}_{j}")
        m.Add(window == bound).OnlyEnforceIf(at)
        m.Add(window == var).OnlyEnforceIf(at.Not())
        out.append(window)
    return out[0], out[1]
