"""Murray & Raj's ``tbl_solutions_*.csv`` files (mFSTSP and mFSTSP-VDS): read and write.

Layouts in ``docs/formats.md`` §"Murray & Raj solution files" and §"mFSTSP-VDS folders and solution
files".  Two header blocks exist: the mFSTSP one (``problemName, vehicleFileID, cutoffTime, …,
Etype, ITER``) and the mFSTSP-VDS one of Raj & Murray's variable-speed study
(``problemName,vehicleFileID,UAVSpeedType,numUAVs,numTrucks``), whose rows
write vehicle ids and nodes as floats (``2.0``).  Reading extracts only the
decisions: the route (the ``Travel from node i to node j`` rows), the sorties
(``Prepare to launch`` → ``Serving UAV customer`` → ``Recovered …``), the
order of the truck's operations at each stop and, in a VDS file, the duration
of each sortie leg's cruise row, which with the leg's length gives the speed it
was flown at (:func:`solution_with_speeds`).  Writing produces the same
layouts from an evaluated schedule, one row per activity, so that tools
written for their archives can read our plans.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from pathlib import Path

from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.energy.errors import FormatError, SolutionError
from truckdrone.instances.fields import parse_number, read_text, require_file
from truckdrone.instances.mfstsp import ETYPES, fmt_hms
from truckdrone.routing.problem import SPEED_POLICIES, Problem
from truckdrone.routing.solution import Evaluation, Solution, Sortie
from truckdrone.routing.walks import revisited

HEADER_FIELDS = ["problemName", "vehicleFileID", "cutoffTime", "problemTypeString", "numUAVs", "numTrucks",
                 "requireTruckAtDepot", "requireDriver", "Etype", "ITER"]
VDS_HEADER_FIELDS = ["problemName", "vehicleFileID", "UAVSpeedType", "numUAVs", "numTrucks"]
ASSIGNMENT_FIELDS = ["vehicleID", "vehicleType", "activityType", "startTime", "startNode", "endTime", "endNode",
                     "Description", "Status"]
VDS_ETYPE = 1
"""The mFSTSP-VDS files are all under Murray & Raj's nonlinear model (their Etype 1)."""

_TRAVEL = re.compile(r"Travel from node (\d+) to node (\d+)")
_LAUNCH = re.compile(r"Launching UAV (\d+)")
_RETRIEVE = re.compile(r"Retrieving UAV (\d+)")
_DROP = re.compile(r"Dropping off package to Customer (\d+)")
_SERVE = re.compile(r"Serving UAV customer (\d+)")
_CRUISE = re.compile(r"Fly to (?:UAV customer \d+|truck at customer \d+|depot)")


@dataclass(frozen=True)
class CruiseRow:
    """The cruise row of one sortie leg in an mFSTSP-VDS file.

    Attributes
    ----------
    line : int
        Its line in the file.
    start_node, end_node : int
        The leg (the depot copy ``c + 1`` for a return to the depot).
    duration_s : float
        endTime − startTime [s], positive.
    """

    line: int
    start_node: int
    end_node: int
    duration_s: float


@dataclass(frozen=True)
class MfstspSolutionFile:
    """A parsed solution file: its header, objective and decisions.

    ``speed_policy`` is the ``UAVSpeedType`` of an mFSTSP-VDS file (None for
    an mFSTSP file); then ``cruise_rows`` holds, for each sortie of
    ``solution`` in order, the cruise rows of its legs, and the sorties name
    no speeds until :func:`solution_with_speeds` computes them against a
    problem.  A VDS file states no cutoff, rule flags or Etype: its
    ``problem_type`` is ``"mFSTSP-VDS"``, both rule flags are True and the
    Etype is the nonlinear model's.
    """

    path: Path
    problem_name: str
    vehicle_file: int
    n_uavs: int
    require_truck_at_depot: bool
    require_driver: bool
    etype: int
    problem_type: str
    objective_s: float
    solution: Solution
    speed_policy: str | None = None
    cruise_rows: tuple[tuple[CruiseRow, ...], ...] = ()

    @property
    def energy_model(self) -> str:
        """Our name of the file's ``Etype``."""
        return ETYPES[self.etype]


def _bool(path, line, field, text):
    if text not in ("True", "False"):
        raise FormatError(path, f"expected True or False, got {text!r}", line, field)
    return text == "True"


def _integer(path, line: int, field: str, text: str) -> int:
    """An integer written as ``12``; :class:`FormatError` otherwise."""
    return parse_number(path, line, field, text, int)


def _integral(path, line: int, field: str, text: str) -> int:
    """An integer written as ``12`` or ``12.0`` (pandas' float columns); :class:`FormatError` otherwise."""
    value = parse_number(path, line, field, text)
    if not (math.isfinite(value) and value == int(value)):
        raise FormatError(path, f"{text!r} is not a whole number", line, field)
    return int(value)


def _header(path, numbered) -> tuple[bool, list[str], int]:
    """Whether the file has the VDS header, the values line's fields and its line number."""
    (l1, head), (l2, vals) = numbered[0], numbered[1]
    names = [h.strip() for h in head.split(",")]
    while names and names[-1] == "":
        names.pop()
    vds = names == VDS_HEADER_FIELDS
    if not vds and names[:len(HEADER_FIELDS)] != HEADER_FIELDS:
        raise FormatError(path, f"expected the header {', '.join(HEADER_FIELDS)} (mFSTSP) or "
                                f"{','.join(VDS_HEADER_FIELDS)} (mFSTSP-VDS)", l1)
    v = [x.strip() for x in vals.split(",")]
    while v and v[-1] == "":
        v.pop()
    fields = VDS_HEADER_FIELDS if vds else HEADER_FIELDS
    if (len(v) != len(fields)) if vds else (len(v) < len(fields)):
        raise FormatError(path, f"expected {len(fields)} header values, got {len(v)}", l2)
    return vds, v, l2


def read_solution(path) -> MfstspSolutionFile:
    """Read a ``tbl_solutions_*.csv`` file (mFSTSP or mFSTSP-VDS header)."""
    path = require_file(Path(path), "solution file")
    lines = read_text(path).splitlines()
    numbered = [(k + 1, ln.strip()) for k, ln in enumerate(lines) if ln.strip()]
    if len(numbered) < 4:
        raise FormatError(path, "too short for a solution file (header, values, objective, assignments)")
    vds, v, l2 = _header(path, numbered)
    if vds:
        vehicle = parse_number(path, l2, "vehicleFileID", v[1], int)
        policy = v[2]
        if policy not in SPEED_POLICIES:
            raise FormatError(path, f"unknown speed type {policy!r}; known: {', '.join(SPEED_POLICIES)}", l2,
                              "UAVSpeedType")
        n_uavs = parse_number(path, l2, "numUAVs", v[3], int)
        truck_at_depot = driver = True
        etype, problem_type = VDS_ETYPE, "mFSTSP-VDS"
        number = _integral
    else:
        vehicle = parse_number(path, l2, "vehicleFileID", v[1], int)
        policy = None
        n_uavs = parse_number(path, l2, "numUAVs", v[4], int)
        truck_at_depot = _bool(path, l2, "requireTruckAtDepot", v[6])
        driver = _bool(path, l2, "requireDriver", v[7])
        etype = parse_number(path, l2, "Etype", v[8], int)
        if etype not in ETYPES:
            raise FormatError(path, f"unknown Etype {etype} (1–5)", l2, "Etype")
        problem_type = v[3]
        number = _integer
    if n_uavs < 1:
        raise FormatError(path, f"numUAVs must be at least 1, got {n_uavs}", l2, "numUAVs")
    objective = None
    start = None
    for k, (ln, text) in enumerate(numbered[2:], start=2):
        if text.startswith("Objective Function Value:"):
            objective = parse_number(path, ln, "Objective Function Value", text.split(":", 1)[1].strip())
        if text.startswith("Assignments:"):
            start = k + 1
            break
    if objective is None:
        raise FormatError(path, "no 'Objective Function Value:' line")
    if start is None or start >= len(numbered):
        raise FormatError(path, "no 'Assignments:' section")
    ln, text = numbered[start]
    if [h.strip() for h in text.split(",")][: len(ASSIGNMENT_FIELDS)] != ASSIGNMENT_FIELDS:
        raise FormatError(path, f"expected the assignment header {', '.join(ASSIGNMENT_FIELDS)}", ln)
    route: list[int] = []
    order: dict[int, list[str]] = {}
    uav_events: dict[int, list[tuple]] = {}
    for ln, text in numbered[start + 1:]:
        f = [x.strip() for x in text.split(",")]
        while f and f[-1] == "":
            f.pop()
        if len(f) != len(ASSIGNMENT_FIELDS):
            raise FormatError(path, f"expected {len(ASSIGNMENT_FIELDS)} fields, got {len(f)}", ln)
        vid = number(path, ln, "vehicleID", f[0])
        start_time = parse_number(path, ln, "startTime", f[3])
        node = number(path, ln, "startNode", f[4])
        end_node = number(path, ln, "endNode", f[6])
        if start_time < 0:
            raise FormatError(path, f"negative start time {start_time}", ln, "startTime")
        desc = f[7]
        if f[1] == "Truck":
            m = _TRAVEL.fullmatch(desc)
            if m:
                i, j = int(m.group(1)), int(m.group(2))
                if not route:
                    route.append(i)
                elif route[-1] != i:
                    raise SolutionError(path, f"truck travels from node {i} but is at node {route[-1]}", ln, "Description")
                route.append(j)
                continue
            for pattern, kind in ((_LAUNCH, "L"), (_RETRIEVE, "R"), (_DROP, "S")):
                m = pattern.fullmatch(desc)
                if m:
                    op = kind if kind == "S" else f"{kind}{int(m.group(1))}"
                    order.setdefault(node, []).append(op)
        elif f[1] == "UAV":
            if desc == "Prepare to launch from truck":
                uav_events.setdefault(vid, []).append(("launch", node, ln))
            elif _SERVE.fullmatch(desc):
                uav_events.setdefault(vid, []).append(("serve", int(_SERVE.fullmatch(desc).group(1)), ln))
            elif desc.startswith("Recovered"):
                uav_events.setdefault(vid, []).append(("recover", node, ln))
            elif vds and _CRUISE.fullmatch(desc):
                duration = parse_number(path, ln, "endTime", f[5]) - start_time
                if not duration > 0:
                    raise FormatError(path, f"a cruise row must last a positive time (its speed is the leg's length "
                                            f"over it), got {duration:.9g} s", ln, "endTime")
                uav_events.setdefault(vid, []).append(("cruise", CruiseRow(ln, node, end_node, duration), ln))
        else:
            raise FormatError(path, f"vehicleType must be Truck or UAV, got {f[1]!r}", ln, "vehicleType")
    if not route:
        route = [0]
    sorties, cruise_rows = [], []
    for vid, events in uav_events.items():
        current: dict = {}
        for kind, node, ln in events:
            if kind == "launch":
                if current:
                    raise SolutionError(path, f"UAV {vid} is launched again before it was recovered", ln)
                current = {"launch": node, "customers": [], "cruise": []}
            elif not current:
                what = {"serve": f"serves customer {node}", "cruise": "flies", "recover": "is recovered"}[kind]
                raise SolutionError(path, f"UAV {vid} {what} without being launched", ln)
            elif kind == "serve":
                current["customers"].append(node)
            elif kind == "cruise":
                current["cruise"].append(node)
            else:
                sortie = Sortie(vid, current["launch"], tuple(current["customers"]), node)
                if vds:
                    cruise_rows.append(_check_cruise(path, sortie, current["cruise"], ln))
                sorties.append(sortie)
                current = {}
        if current:
            raise SolutionError(path, f"UAV {vid} is launched at node {current['launch']} and never recovered")
    solution = Solution(tuple(route), tuple(sorties), {k: tuple(o) for k, o in order.items()})
    return MfstspSolutionFile(path, v[0], vehicle, n_uavs, truck_at_depot, driver, etype,
                              problem_type, objective, solution, policy, tuple(cruise_rows))


def _check_cruise(path, sortie: Sortie, rows: list[CruiseRow], line: int) -> tuple[CruiseRow, ...]:
    """The cruise rows of a VDS sortie, one per leg in order; :class:`FormatError` naming the line otherwise."""
    legs = list(zip(sortie.stops, sortie.stops[1:]))
    if len(rows) != len(legs):
        raise FormatError(path, f"UAV {sortie.drone}: the sortie recovered here has {len(legs)} legs but "
                                f"{len(rows)} cruise rows ('Fly to …'); each leg's speed comes from its cruise row", line)
    for row, (i, j) in zip(rows, legs):
        if (row.start_node, row.end_node) != (i, j):
            field = "startNode" if row.start_node != i else "endNode"
            raise FormatError(path, f"UAV {sortie.drone}: cruise row from node {row.start_node} to {row.end_node}, "
                                    f"but the sortie's leg is {i} → {j}", row.line, field)
    return tuple(rows)


def check_against_problem(sol: MfstspSolutionFile, problem: Problem) -> None:
    """Raise :class:`SolutionError` if the file names nodes or drones the problem lacks."""
    c1 = problem.end_depot
    for n in sol.solution.truck_route:
        if not 0 <= n <= c1:
            raise SolutionError(sol.path, f"node {n} does not exist in problem {problem.name} (nodes 0..{c1})")
    ids = set(problem.drone_ids)
    for s in sol.solution.sorties:
        if s.drone not in ids:
            raise SolutionError(sol.path, f"UAV {s.drone} is not among the problem's drones {sorted(ids)}")
        for n in s.stops:
            if not 0 <= n <= c1:
                raise SolutionError(sol.path, f"UAV {s.drone}: node {n} does not exist (nodes 0..{c1})")


def solution_with_speeds(sol: MfstspSolutionFile, problem: Problem) -> Solution:
    """The decisions of a VDS file with every sortie leg's speed: the leg's length over its cruise row's duration.

    The length is the drone type's ``distance_m`` (haversine with Murray &
    Raj's Earth radius for their folders).  A file without a speed type (an
    mFSTSP file) gives its decisions unchanged.  Call
    :func:`check_against_problem` first.

    Raises
    ------
    SolutionError
        The problem's drone type has no speed bounds, or a leg has no length.
    """
    if sol.speed_policy is None:
        return sol.solution
    sorties = []
    for s, rows in zip(sol.solution.sorties, sol.cruise_rows):
        dtype = problem.uav(s.drone).type
        if dtype.speeds is None:
            raise SolutionError(sol.path, f"the file's UAV speeds are decisions ({sol.speed_policy}), but drone "
                                          f"type {dtype.name!r} of problem {problem.name} has none (read the folder "
                                          f"as mfstsp-vds)")
        speeds = []
        for row in rows:
            length_m = float(dtype.distance_m[row.start_node, row.end_node])
            if not length_m > 0:
                raise SolutionError(sol.path, f"UAV {s.drone}: leg {row.start_node} → {row.end_node} has no length in "
                                              f"problem {problem.name}, so its cruise row gives no speed", row.line)
            speeds.append(length_m / row.duration_s)
        sorties.append(s.with_speeds(speeds))
    return replace(sol.solution, sorties=tuple(sorties))


def _rows_for(problem: Problem, solution: Solution, evaluation: Evaluation) -> list[tuple]:
    sch = evaluation.schedule
    c1 = problem.end_depot
    rows = []
    in_flight_at = {}
    for t in sch.sorties:
        in_flight_at.setdefault(t.sortie.drone, []).append((t.takeoff_s, t.touchdown_s))

    def uavs_on_board(t0, t1):
        flying = sum(1 for spans in in_flight_at.values() for a, b in spans if a < t1 - 1e-9 and b > t0 + 1e-9)
        return len(problem.uavs) - flying > 0

    def truck_row(kind, start, node, end, end_node, desc, status):
        board = "with UAV(s) on board" if uavs_on_board(start, max(end, start)) else "with no UAVs on board"
        rows.append((1, "Truck", f"Truck {kind} {board}", start, node, end, end_node, desc, status))

    route = solution.truck_route
    ops_by_node = {}
    for o in sch.operations:
        ops_by_node.setdefault(o.node, []).append(o)
    for p, node in enumerate(route):
        t = sch.arrival_s[node]
        for o in ops_by_node.get(node, []):
            if o.start_s > t + 1e-6:
                truck_row("is stationary", t, node, o.start_s, node, f"Idle for {int(o.start_s - t):3d} seconds", "Idle")
            if o.op == "S":
                truck_row("is stationary", o.start_s, node, o.end_s, node, f"Dropping off package to Customer {node}", "Making Delivery")
            elif o.op[0] == "L":
                truck_row("is stationary", o.start_s, node, o.end_s, node, f"Launching UAV {o.op[1:]}", "UAV Launch")
            else:
                truck_row("is stationary", o.start_s, node, o.end_s, node, f"Retrieving UAV {o.op[1:]}", "UAV Recovery")
            t = max(t, o.end_s)
        if p + 1 < len(route):
            dep = sch.departure_s[node]
            if dep > t + 1e-6:
                truck_row("is stationary", t, node, dep, node, f"Idle for {int(dep - t):3d} seconds before departing", "Idle")
            nxt = route[p + 1]
            truck_row("travels", dep, node, dep + float(problem.truck_time_s[node, nxt]), nxt,
                      f"Travel from node {node} to node {nxt}", "Traveling")
    rows.append((1, "Truck", "Truck is stationary with UAV(s) on board", sch.makespan_s, c1, -1.0, c1,
                 f"At the Depot.  Total Time = {fmt_hms(sch.makespan_s)}", "Vehicle Tasks Complete"))
    for t in sorted(sch.sorties, key=lambda t: (t.sortie.drone, t.takeoff_s)):
        s = t.sortie
        d = problem.uav(s.drone).type
        launch = next(o for o in sch.operations if o.node == s.launch and o.op == f"L{s.drone}")
        recover = next(o for o in sch.operations if o.node == s.recovery and o.op == f"R{s.drone}")
        v = s.drone
        rows.append((v, "UAV", "UAV is stationary with a parcel", launch.start_s, s.launch, launch.end_s, s.launch,
                     "Prepare to launch from truck", "UAV Launch"))
        time = t.takeoff_s
        stops = s.stops
        for leg in range(len(stops) - 1):
            i, j = stops[leg], stops[leg + 1]
            loaded = leg < len(s.customers)
            parcel = "with a parcel" if loaded else "with no parcels"
            where = "Depot" if i == 0 else (f"Customer {i}" if leg == 0 else f"UAV customer {i}")
            take = f"Takeoff from {'truck at ' if leg == 0 and i != 0 else ''}{where}"
            tt, ft, lt = float(d.takeoff_s[i, j]), float(d.cruise_s[i, j]), float(d.landing_s[i, j])
            if d.speeds is not None:
                ft = _cruise_time_s(d, t, leg, i, j)
            rows.append((v, "UAV", f"UAV taking off or landing {parcel}", time, i, time + tt, i, take, "Traveling"))
            time += tt
            if loaded:
                rows.append((v, "UAV", "UAV travels with parcel", time, i, time + ft, j, f"Fly to UAV customer {j}", "Traveling"))
                time += ft
                rows.append((v, "UAV", "UAV taking off or landing with a parcel", time, j, time + lt, j,
                             f"Land at UAV customer {j}", "Traveling"))
                time += lt
                rows.append((v, "UAV", "UAV is stationary with a parcel", time, j, time + d.service_time_s, j,
                             f"Serving UAV customer {j}", "Making Delivery"))
                time += d.service_time_s
            else:
                dest = "depot" if j == c1 else f"truck at customer {j}"
                rows.append((v, "UAV", "UAV travels empty", time, i, time + ft, j, f"Fly to {dest}", "Traveling"))
                time += ft
                if t.hover_s > 1e-9:
                    above = "depot location" if j == c1 else f"rendezvous location (customer {j})"
                    rows.append((v, "UAV", "UAV is stationary without a parcel", time, j, time + t.hover_s, j,
                                 f"Idle above {above}", "Idle"))
                    time += t.hover_s
                land = "Land at depot" if j == c1 else f"Land at truck rendezvous location (customer {j})"
                rows.append((v, "UAV", "UAV taking off or landing with no parcels", time, j, time + lt, j, land, "Traveling"))
        rec = "Recovered at depot" if s.recovery == c1 else f"Recovered by truck at customer {s.recovery}"
        rows.append((v, "UAV", "UAV is stationary without a parcel", recover.start_s, s.recovery, recover.end_s,
                     s.recovery, rec, "UAV Recovery"))
    truck = sorted((r for r in rows if r[0] == 1 and r[5] != -1.0), key=lambda r: r[3])
    final = [r for r in rows if r[0] == 1 and r[5] == -1.0]
    uav = [r for r in rows if r[0] != 1]
    return truck + final + uav


def _cruise_time_s(dtype, timing, leg: int, i: int, j: int) -> float:
    """Cruise time of leg ``leg`` (i → j) of a sortie at the speed its evaluation flew [s]."""
    length_m = float(dtype.distance_m[i, j])
    speed = timing.speeds_m_s[leg] if leg < len(timing.speeds_m_s) else 0.0
    if not (length_m > 0 and speed > 0):
        raise InputError(f"cannot write the mFSTSP-VDS layout: leg {i} → {j} of UAV {timing.sortie.drone} has no "
                         "length or speed, and the layout gives each leg's speed as its length over its cruise time")
    return length_m / speed


def _speed_policy(problem: Problem) -> str | None:
    """The one speed policy of the problem's carried drone types, None if their legs take tabulated times."""
    policies = {None if u.type.speeds is None else u.type.speeds.policy for u in problem.carried}
    if len(policies) > 1:
        raise InputError("cannot write a tbl_solutions file for drones under different speed policies "
                         f"({', '.join(sorted(str(p) for p in policies))}): its header names one UAVSpeedType")
    return policies.pop() if policies else None


def write_solution(path, problem: Problem, solution: Solution, evaluation: Evaluation, vehicle_file: int = 101,
                   etype: int = 1, problem_type: str = "mFSTSP Heuristic", cutoff_s: float = 0.0) -> Path:
    """Write an evaluated plan as a ``tbl_solutions`` file (atomically: nothing is left on error).

    For drones whose speeds are decisions (:class:`routing.problem.Speeds`)
    the file has the mFSTSP-VDS layout: the five-field header with the speed
    policy as ``UAVSpeedType``, vehicle ids and nodes as floats, every time as
    the shortest decimal that reads back to the same float, and each cruise
    row lasting the leg's length over the speed the evaluation flew it at, so
    that reading the file recovers the speeds.  Otherwise the mFSTSP layout;
    ``etype``, ``problem_type`` and ``cutoff_s`` fill its header.
    """
    if evaluation.schedule is None:
        raise InputError("cannot write an mFSTSP solution file for a plan without a schedule")
    if revisited(solution):
        raise InputError(f"cannot write an mFSTSP solution file for a walk: the truck reaches node "
                         f"{revisited(solution)[0]} twice, which Murray & Raj's format cannot hold")
    if any(s.launch == s.recovery for s in solution.sorties):
        raise InputError("cannot write an mFSTSP solution file for a plan with round trips (a sortie recovered "
                         "at its launch stop): the tbl_solutions layout has none")
    path = Path(path)
    policy = _speed_policy(problem)
    if policy is not None:
        lines = [",".join(VDS_HEADER_FIELDS),
                 f"{problem.name},{vehicle_file},{policy},{len(problem.uavs)},-1",
                 "",
                 f"Objective Function Value: {evaluation.makespan_s:.6f} ",
                 "",
                 "Assignments: ",
                 ",".join(ASSIGNMENT_FIELDS)]
        for r in _rows_for(problem, solution, evaluation):
            lines.append(",".join([repr(float(r[0])), r[1], r[2], *(repr(float(x)) for x in r[3:7]), r[7], r[8]]))
        return write_text_atomic(path, "\r\n".join(lines) + "\r\n", newline="")
    rules = problem.rules
    lines = [", ".join(HEADER_FIELDS) + " ",
             f"{problem.name}, {vehicle_file}, {cutoff_s:.6f}, {problem_type}, {len(problem.uavs)}, -1, "
             f"{rules.require_truck_at_depot}, {rules.require_driver}, {etype}, -1 ",
             "",
             f"Objective Function Value: {evaluation.makespan_s:.6f} ",
             "",
             "Assignments: ",
             ", ".join(ASSIGNMENT_FIELDS) + " "]
    for r in _rows_for(problem, solution, evaluation):
        lines.append(f"{r[0]}, {r[1]}, {r[2]}, {r[3]:.6f}, {r[4]}, {r[5]:.6f}, {r[6]}, {r[7]}, {r[8]} ")
    text = "\r\n".join(lines) + "\r\n"
    return write_text_atomic(path, text, newline="")
