"""TSP-D instances and solutions of Agatz, Bouman & Schmidt (2018).

N. Agatz, P. Bouman and M. Schmidt, *Optimization approaches for the
traveling salesman problem with drone*, Transportation Science 52(4) (2018)
965–981; P. Bouman, N. Agatz and M. Schmidt, *Dynamic programming approaches
for the traveling salesman problem with drone*, Networks 72 (2018) 528–542.
Format (``docs/formats.md`` §"Agatz TSP-D files"):

* an **instance** file holds, after removing every ``/* … */`` comment (which
  may span lines): the truck's cost factor per unit of Euclidean distance, the
  drone's, the number of nodes n (depot included), then ``x y name`` for each
  node, the depot first.  Lines ``#MAXFLY d`` (the most the drone may fly in
  one operation, both legs together, as flying time: the drone's cost factor
  times the distance flown, which is how Agatz et al.'s code compares it;
  ``Infinity`` for no limit) and
  ``#NOVISIT i`` (node i may not be served by the drone) may follow;
* a **solution** file holds the number of operations, then one operation per
  line: ``start end fly k i₁ … i_k``, the truck going from ``start`` through
  the k internal nodes to ``end`` while the drone flies from ``start`` to
  ``fly`` and on to ``end``; ``fly = -1`` means the drone rides on the truck.
  ``start = end`` with no internal node is a round trip of the drone while
  the truck waits (with ``fly = -1`` an empty operation).  Node 0 is the
  depot, where the tour starts and ends.  A comment ``/* Total cost : c */``
  states the completion time.

Units: coordinates are read as metres and a cost factor as seconds per metre,
so the truck takes factor × distance seconds on an arc and the drone its own
factor × distance.  The :class:`Problem` has the end-depot copy n (see
:mod:`routing.problem`), no launch, recovery or service times, the TSP-D rules
(:meth:`Rules.tspd`) and the energy model ``unlimited``, or ``fixed-range``
with ``range_m`` = ``#MAXFLY`` / drone factor.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from truckdrone.energy import Drone, Environment
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import write_text_atomic
from truckdrone.energy.errors import FormatError, SolutionError
from truckdrone.instances.fields import parse_number, read_text
from truckdrone.instances.model_spec import make_model
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav
from truckdrone.routing.solution import Solution, Sortie
from truckdrone.routing.walks import visit_positions

NO_DRONE_NODE = -1
"""The drone node of an operation in which the drone rides on the truck."""

_SOLUTION_NAME = re.compile(r"^(?P<instance>.+?)(-lim_\d+)?-(DP|sMIP|ASTAR|tsp)$")
_TOTAL_COST = re.compile(r"Total\s+cost\s*:\s*(\S+)")


@dataclass(frozen=True)
class AgatzInstance:
    """The contents of one instance file.

    Attributes
    ----------
    name : str
        Instance name (the file name without ``.txt``).
    truck_factor_s_m, drone_factor_s_m : float
        Time per metre of the truck and of the drone [s/m].
    xy_m : ndarray, shape (n, 2)
        Coordinates [m], the depot first.
    names : tuple of str
        Node names of the file (``depot``, ``loc1`` …).
    max_fly_s : float
        Most the drone flies in one operation, both legs together, as flying
        time [s] (the ``#MAXFLY`` value); ``inf`` for no limit.  The files set
        it to a percentage of the longest drone flight time between two nodes.
    no_visit : tuple of int
        Nodes the drone may not serve, in file order.
    """

    name: str
    truck_factor_s_m: float
    drone_factor_s_m: float
    xy_m: np.ndarray
    names: tuple[str, ...]
    max_fly_s: float = math.inf
    no_visit: tuple[int, ...] = ()

    @property
    def n_nodes(self) -> int:
        """Number of nodes n, depot included."""
        return int(self.xy_m.shape[0])


def _strip_comments(path: Path, text: str) -> list[str]:
    """The lines of ``text`` with every ``/* … */`` replaced by a space (line numbers kept)."""
    pieces, pos = [], 0
    while True:
        start = text.find("/*", pos)
        if start < 0:
            pieces.append(text[pos:])
            return "".join(pieces).split("\n")
        stop = text.find("*/", start + 2)
        if stop < 0:
            raise FormatError(path, "comment opened with '/*' is never closed with '*/'", text.count("\n", 0, start) + 1)
        pieces.append(text[pos:start])
        pieces.append(" " + "\n" * text.count("\n", start, stop))
        pos = stop + 2


def _head(path: Path) -> str:
    """The first 4 KiB of a file without its comments, cut at an unclosed one; empty if unreadable."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096).decode("utf-8", "replace").lstrip("\ufeff")
    except OSError:
        return ""
    head = re.sub(r"/\*.*?\*/", " ", head, flags=re.S)
    return head.split("/*", 1)[0]


def is_instance_file(path) -> bool:
    """Whether ``path`` looks like an Agatz instance: a file whose first token is a cost factor.

    Cheng et al.'s Set A ``.txt`` files start with ``CustNum``; Agatz solution
    files start with an integer count followed by operation lines, which
    :func:`is_solution_file` tells apart.
    """
    path = Path(path)
    if not path.is_file() or path.suffix.lower() != ".txt":
        return False
    tokens = _head(path).split()
    try:
        float(tokens[0])
    except (IndexError, ValueError):
        return False
    return not is_solution_file(path)


def is_solution_file(path) -> bool:
    """Whether ``path`` looks like an Agatz solution: an integer, then a line of four or more integers."""
    lines = [ln.split() for ln in _head(Path(path)).split("\n") if ln.strip()]
    if len(lines) < 2 or len(lines[0]) != 1 or not re.fullmatch(r"\d+", lines[0][0]):
        return False
    return len(lines[1]) >= 4 and all(re.fullmatch(r"-?\d+", t) for t in lines[1][:4])


def read_instance(path) -> AgatzInstance:
    """Read one instance file (see the module docstring).

    Raises
    ------
    FormatError
        Naming the file, the line and the field that is wrong.
    """
    path = Path(path)
    lines = _strip_comments(path, read_text(path))
    tokens: list[tuple[int, str]] = []
    max_fly, no_visit, max_fly_line = math.inf, [], None
    for no, raw in enumerate(lines, start=1):
        text = raw.strip()
        if text.startswith("#"):
            f = text.split()
            if f[0] == "#MAXFLY":
                if len(f) != 2:
                    raise FormatError(path, "expected '#MAXFLY <flying time>'", no, "MAXFLY")
                if max_fly_line is not None:
                    raise FormatError(path, f"second #MAXFLY line (the first is line {max_fly_line})", no, "MAXFLY")
                max_fly, max_fly_line = parse_number(path, no, "MAXFLY", f[1], allow_infinity=True), no
                if not max_fly > 0:
                    raise FormatError(path, f"the flying time limit must be positive, got {f[1]}", no, "MAXFLY")
            elif f[0] == "#NOVISIT":
                if len(f) != 2:
                    raise FormatError(path, "expected '#NOVISIT <node>'", no, "NOVISIT")
                no_visit.append((no, parse_number(path, no, "NOVISIT", f[1], int)))
            else:
                raise FormatError(path, f"unknown directive {f[0]!r} (known: #MAXFLY, #NOVISIT)", no)
            continue
        tokens.extend((no, t) for t in text.split())
    header = ("truck factor", "drone factor", "node count")
    if len(tokens) < 3:
        last = tokens[-1][0] if tokens else None
        raise FormatError(path, f"the file ends before the {header[len(tokens)]}", last, header[len(tokens)])
    truck = parse_number(path, tokens[0][0], header[0], tokens[0][1])
    drone = parse_number(path, tokens[1][0], header[1], tokens[1][1])
    for value, (no, _), field in ((truck, tokens[0], header[0]), (drone, tokens[1], header[1])):
        if not value > 0:
            raise FormatError(path, f"must be a positive finite number, got {value}", no, field)
    n = parse_number(path, tokens[2][0], header[2], tokens[2][1], int)
    if n < 2:
        raise FormatError(path, f"needs the depot and at least one customer, got {n} nodes", tokens[2][0], header[2])
    body = tokens[3:]
    if len(body) < 3 * n:
        k = len(body) // 3
        last = body[-1][0] if body else tokens[2][0]
        raise FormatError(path, f"{n} nodes announced but the file ends after {k} complete 'x y name' "
                                f"entries", last, f"node {k}")
    if len(body) > 3 * n:
        no, text = body[3 * n]
        raise FormatError(path, f"unexpected {text!r} after the {n} nodes announced", no)
    xy, names = [], []
    for i in range(n):
        (lx, x), (ly, y), (_, name) = body[3 * i: 3 * i + 3]
        xy.append((parse_number(path, lx, f"x of node {i}", x), parse_number(path, ly, f"y of node {i}", y)))
        names.append(name)
    seen = set()
    for no, node in no_visit:
        if not 1 <= node < n:
            raise FormatError(path, f"{node} is not a customer (1..{n - 1})", no, "NOVISIT")
        if node in seen:
            raise FormatError(path, f"node {node} is listed twice", no, "NOVISIT")
        seen.add(node)
    return AgatzInstance(name=path.stem, truck_factor_s_m=truck, drone_factor_s_m=drone,
                         xy_m=np.array(xy, dtype=float), names=tuple(names), max_fly_s=max_fly,
                         no_visit=tuple(node for _, node in no_visit))


def write_instance(instance: AgatzInstance, path) -> Path:
    """Write ``instance`` in the layout of the published files (numbers written to round-trip exactly)."""
    path = Path(path)
    lines = ["/*The speed of the Truck*/", repr(float(instance.truck_factor_s_m)),
             "/*The speed of the Drone*/", repr(float(instance.drone_factor_s_m)),
             "/*Number of Nodes*/", str(instance.n_nodes)]
    for i, ((x, y), name) in enumerate(zip(instance.xy_m, instance.names)):
        if i == 0:
            lines.append("/*The Depot*/")
        elif i == 1:
            lines.append("/*The Locations (x_coor y_coor name)*/")
        if not name or any(ch.isspace() for ch in name) or "/*" in name:
            raise InputError(f"node {i}: name {name!r} must be one word without '/*'")
        lines.append(f"{float(x)!r} {float(y)!r} {name}")
    if math.isfinite(instance.max_fly_s) or instance.no_visit:
        lines.append("")
        lines.append(f"#MAXFLY {'Infinity' if math.isinf(instance.max_fly_s) else repr(float(instance.max_fly_s))}")
        lines.extend(f"#NOVISIT {i}" for i in instance.no_visit)
    write_text_atomic(path, "\n".join(lines) + "\n")
    return path


def to_problem(instance: AgatzInstance, n_drones: int = 1, energy: str | None = None,
               energy_params: dict | None = None) -> Problem:
    """The TSP-D :class:`Problem` of ``instance``.

    Parameters
    ----------
    instance : AgatzInstance
    n_drones : int
        Drones on the truck (Agatz et al. have one).
    energy : str, optional
        Energy model name; default ``fixed-range`` with ``range_m`` the
        distance the drone covers in the ``#MAXFLY`` time (``max_fly_s`` /
        ``drone_factor_s_m``), or ``unlimited`` when the instance has no limit.
    energy_params : dict, optional
        Parameters of that model.
    """
    if isinstance(n_drones, bool) or not isinstance(n_drones, int) or n_drones < 1:
        raise InputError(f"n_drones: must be a positive integer, got {n_drones!r}")
    xy = np.vstack([instance.xy_m, instance.xy_m[:1]])
    n = xy.shape[0]
    dist = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
    params = dict(energy_params or {})
    if energy is None:
        energy = "fixed-range" if math.isfinite(instance.max_fly_s) else "unlimited"
    if energy == "fixed-range" and math.isfinite(instance.max_fly_s):
        params.setdefault("range_m", float(instance.max_fly_s / instance.drone_factor_s_m))
    drone = Drone(name=f"agatz-{instance.name}", body_mass_kg=1.0, cruise_speed_m_s=1.0 / instance.drone_factor_s_m,
                  cruise_altitude_m=0.0)
    model = make_model(energy, drone, Environment(), params)
    zeros = np.zeros((n, n))
    dtype = DroneType(name="drone", model=model, battery=None, capacity_kg=math.inf, launch_time_s=0.0,
                      recovery_time_s=0.0, service_time_s=0.0, takeoff_s=zeros, cruise_s=instance.drone_factor_s_m * dist,
                      landing_s=zeros.copy(), distance_m=dist)
    eligible = np.ones(n, dtype=bool)
    eligible[[0, n - 1]] = False
    eligible[list(instance.no_visit)] = False
    return Problem(name=instance.name, truck_time_s=instance.truck_factor_s_m * dist, parcel_kg=np.zeros(n),
                   truck_service_s=np.zeros(n), drone_eligible=eligible,
                   uavs=tuple(Uav(v, dtype) for v in range(1, n_drones + 1)), rules=Rules.tspd(),
                   coordinates=xy, coordinate_system="xy", truck_distance_m=dist)


def read_problem(path, n_drones: int = 1, energy: str | None = None, energy_params: dict | None = None) -> Problem:
    """Read an instance file as a TSP-D :class:`Problem` (see :func:`to_problem` for the options)."""
    return to_problem(read_instance(path), n_drones, energy, energy_params)


@dataclass(frozen=True)
class AgatzSolution:
    """A solution file read by :func:`read_solution`.

    The truck may pass a node more than once (Agatz et al.'s operations may
    meet at any node, the depot included); :attr:`solution` then is a walk
    (:attr:`routing.problem.Rules.allow_truck_revisits`).

    Attributes
    ----------
    path : Path
    instance_name : str or None
        The instance the file name points to (``uniform-1-n11`` for
        ``uniform-1-n11-DP.txt``), None if it follows no known pattern.
    n_nodes : int
        Nodes of the instance, depot included.
    visits : tuple of int
        The truck's stops in order, from the depot 0 back to the depot 0.
    sorties : tuple of (int, int, int)
        ``(launch, customer, recovery)`` with launch and recovery as positions
        in :attr:`visits`, in file order.
    total_cost_s : float or None
        The ``Total cost`` the file states [s], None if it states none.
    """

    path: Path
    instance_name: str | None
    n_nodes: int
    visits: tuple[int, ...]
    sorties: tuple[tuple[int, int, int], ...]
    total_cost_s: float | None

    @property
    def revisited(self) -> list[int]:
        """Nodes the truck reaches more than once before its return (the depot counts), sorted."""
        inner = self.visits[1:-1]
        return sorted({x for x in inner if x == 0 or inner.count(x) > 1})

    @property
    def solution(self) -> Solution:
        """The plan on the instance's own nodes (end depot ``n_nodes``), drone 1 doing every sortie.

        Where the truck reaches a node again, the route lists it again and the
        sorties name the visit they launch or land at.
        """
        last = len(self.visits) - 1
        visit, seen = [], {}
        for p, x in enumerate(self.visits):
            node = self.n_nodes if p == last else x
            visit.append((node, seen.get(node, 0)))
            seen[node] = visit[-1][1] + 1
        return Solution(tuple(node for node, _ in visit),
                        tuple(Sortie(1, visit[i][0], (j,), visit[k][0], launch_visit=visit[i][1],
                                     recovery_visit=visit[k][1]) for i, j, k in self.sorties))


def instance_name(path) -> str | None:
    """The instance a solution file's name points to, or None."""
    m = _SOLUTION_NAME.match(Path(path).stem)
    return m.group("instance") if m else None


def read_solution(path, n_nodes: int | None = None) -> AgatzSolution:
    """Read a solution file (``*-DP.txt``, ``*-tsp.txt`` …).

    Parameters
    ----------
    path : str or Path
    n_nodes : int, optional
        Nodes of the instance, depot included (the end depot is then node
        ``n_nodes``); default: one more than the largest node the file names.

    Raises
    ------
    FormatError
        Naming the file, the line and the field that is wrong; a
        :class:`SolutionError` when the operations do not chain into a tour
        from the depot back to it.
    """
    path = Path(path)
    text = read_text(path)
    lines = [(no, raw.split()) for no, raw in enumerate(_strip_comments(path, text), start=1) if raw.strip()]
    total = None
    for comment in re.finditer(r"/\*(.*?)\*/", text, flags=re.S):
        m = _TOTAL_COST.search(comment.group(1))
        if m:
            total = parse_number(path, text.count("\n", 0, comment.start()) + 1, "Total cost", m.group(1))
    if not lines:
        raise FormatError(path, "empty file: expected the number of operations", None, "operation count")
    no, f = lines[0]
    if len(f) != 1:
        raise FormatError(path, f"expected the number of operations alone on the line, got {len(f)} fields", no,
                          "operation count")
    count = parse_number(path, no, "operation count", f[0], int)
    if count < 0:
        raise FormatError(path, f"must not be negative, got {count}", no, "operation count")
    ops = lines[1:]
    if len(ops) != count:
        raise FormatError(path, f"{count} operations announced, {len(ops)} found", no, "operation count")
    parsed = []
    for no, f in ops:
        if len(f) < 4:
            raise FormatError(path, f"an operation needs at least 4 fields (start end fly count), got {len(f)}", no)
        start, end, fly, k = (parse_number(path, no, name, t, int) for name, t in zip(("start", "end", "fly", "count"), f))
        if k < 0 or len(f) != 4 + k:
            raise FormatError(path, f"{k} internal nodes announced, {len(f) - 4} given", no, "count")
        internal = [parse_number(path, no, f"internal node {i + 1}", t, int) for i, t in enumerate(f[4:])]
        for name, node in (("start", start), ("end", end), *((f"internal node {i + 1}", v) for i, v in enumerate(internal))):
            if node < 0:
                raise FormatError(path, f"node ids are non-negative, got {node}", no, name)
        if fly == 0:
            raise FormatError(path, f"the drone node 0 is the depot; {NO_DRONE_NODE} marks an operation without a "
                                    f"drone node", no, "fly")
        if fly < NO_DRONE_NODE:
            raise FormatError(path, f"the drone node must be a customer or {NO_DRONE_NODE}, got {fly}", no, "fly")
        parsed.append((no, start, end, fly, internal))
    largest = max([0] + [max(s, e, fl, *i) for _, s, e, fl, i in parsed])
    n = largest + 1 if n_nodes is None else int(n_nodes)
    if largest >= n:
        no = next(no for no, s, e, fl, i in parsed if max(s, e, fl, *i) == largest)
        raise SolutionError(path, f"node {largest} does not exist: the instance has nodes 0..{n - 1}", no)
    visits, sorties = _chain(path, parsed)
    return AgatzSolution(path, instance_name(path), n, visits, sorties, total)



def _chain(path: Path, parsed: list) -> tuple[tuple[int, ...], tuple[tuple[int, int, int], ...]]:
    """The truck's visits and the sorties (launch, customer, recovery as visit positions) of chained operations."""
    visits, sorties, last_line = [0], [], None
    for no, start, end, fly, internal in parsed:
        if start != visits[-1]:
            raise SolutionError(path, f"the operation starts at node {start} but the truck is at node {visits[-1]}",
                                no, "start")
        launch = len(visits) - 1
        if start != end or internal:
            visits.extend((*internal, end))
            last_line = no
        if fly != NO_DRONE_NODE:
            sorties.append((launch, fly, len(visits) - 1))
    if visits[-1] != 0:
        raise SolutionError(path, f"the tour ends at node {visits[-1]}, not at the depot 0", last_line, "end")
    if len(visits) == 1:
        visits.append(0)  # the truck never left: every customer is served by round trips from the depot
    return tuple(visits), tuple(sorties)


def evaluate_solution(instance: AgatzInstance, record: AgatzSolution, n_drones: int = 1, energy: str | None = None,
                      energy_params: dict | None = None):
    """Evaluate a solution file on its instance: :func:`routing.evaluate.evaluate` of :attr:`AgatzSolution.solution`."""
    from truckdrone.routing.evaluate import evaluate

    if record.n_nodes != instance.n_nodes:
        raise InputError(f"{record.path}: read for {record.n_nodes} nodes, the instance has {instance.n_nodes}")
    return evaluate(to_problem(instance, n_drones, energy, energy_params), record.solution)


def solution_operations(solution: Solution, end_depot: int) -> list[tuple[int, int, int, tuple[int, ...]]]:
    """The operations ``(start, end, fly, internal nodes)`` of ``solution`` in Agatz's numbering.

    Each truck arc without a drone is an operation of its own (as in the
    ``*-tsp.txt`` files); a round trip is ``(i, i, j, ())``.  Raises
    :class:`InputError` for what the format cannot hold: sorties with more
    than one customer, or two sorties in the air at once.
    """
    route = solution.truck_route
    where = visit_positions(route)
    agatz = (lambda node: 0 if node == end_depot else node)
    trips: dict[int, list[Sortie]] = {}
    launched: dict[int, tuple[Sortie, int]] = {}
    for s in solution.sorties:
        if len(s.customers) != 1:
            raise InputError(f"sortie {s}: Agatz's format holds one customer per sortie")
        a, b = where.get((s.launch, s.launch_visit)), where.get((s.recovery, s.recovery_visit))
        for node, p in ((s.launch, a), (s.recovery, b)):
            if p is None:
                raise InputError(f"sortie {s}: node {node} is not on the truck route (at that visit)")
        if a == b:
            trips.setdefault(a, []).append(s)
        elif a in launched:
            raise InputError(f"sorties {launched[a][0]} and {s} leave node {s.launch} together; "
                             f"Agatz's format has one drone")
        else:
            launched[a] = (s, b)
    ops = []
    p = 0
    while True:
        node = route[p]
        ops.extend((agatz(node), agatz(node), t.customers[0], ()) for t in trips.get(p, ()))
        if p == len(route) - 1:
            break
        if p not in launched:
            ops.append((agatz(node), agatz(route[p + 1]), NO_DRONE_NODE, ()))
            p += 1
            continue
        s, q = launched[p]
        if q <= p:
            raise InputError(f"sortie {s}: recovered before its launch along the truck route")
        ops.append((agatz(node), agatz(route[q]), s.customers[0], tuple(agatz(x) for x in route[p + 1: q])))
        p = q
    if sum(fly != NO_DRONE_NODE for _, _, fly, _ in ops) != len(solution.sorties):
        raise InputError("sorties overlap (a launch or round trip while the drone is in the air); "
                         "Agatz's format has one drone")
    return ops


def write_solution(solution: Solution, end_depot: int, path, total_cost_s: float | None = None) -> Path:
    """Write ``solution`` as an Agatz solution file.

    Parameters
    ----------
    solution : Solution
    end_depot : int
        Its end depot (written as the depot 0).
    path : str or Path
    total_cost_s : float, optional
        Written as the ``Total cost`` comment [s].
    """
    ops = solution_operations(solution, end_depot)
    lines = ["/* Number of Operations */", str(len(ops)), "/* List of Operations. */",
             "/* Start\tEnd\tFly\t#Internal\tLocations...*/"]
    for start, end, fly, internal in ops:
        fields = (start, end, fly, len(internal), *internal)
        lines.append("\t".join(str(v) for v in fields))
    if total_cost_s is not None:
        lines.append(f"/* Total cost : {float(total_cost_s)!r} */")
    path = Path(path)
    write_text_atomic(path, "\n".join(lines) + "\n")
    return path
