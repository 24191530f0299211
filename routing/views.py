"""The parts of a problem each solver plans: the truck with its carried drones, and the based drones.

A :class:`~truckdrone.routing.problem.Problem` may mix a truck, carried drones
and based drones.  The solvers of each part work on a *view*: the truck part
(:func:`truck_part`, a problem with the carried drones only) and the based
part (:func:`based_part`, the multi-trip problem of the based drones), each
over a chosen subset of the customers, renumbered ``1..m``.  A :class:`Part`
keeps the map back to the problem's nodes and drone ids, so a plan of a part
becomes a plan of the problem (:meth:`Part.node`, :func:`merge`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np

from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem
from truckdrone.routing.problem import DroneType, Problem, Uav
from truckdrone.routing.solution import Solution, Trip


@dataclass(frozen=True)
class Part:
    """A view of a problem over some customers.

    Attributes
    ----------
    problem : Problem or MultiTripProblem
        The view, customers renumbered ``1..m`` in the order of ``nodes``.
    nodes : ndarray of int
        Problem node of every view node (the view's depot 0 is node 0; for a
        truck part the view's end depot m + 1 is the problem's c + 1).
    drone_ids : tuple of int
        Problem drone id of every view drone (a based part numbers its drones
        0..K-1 class after class).
    """

    problem: object
    nodes: np.ndarray
    drone_ids: tuple[int, ...]

    def node(self, local: int) -> int:
        """The problem node of view node ``local``."""
        return int(self.nodes[local])


def _index(problem: Problem, customers: Sequence[int] | None) -> np.ndarray:
    if customers is None:
        return np.arange(problem.n_customers + 2)
    chosen = sorted(int(c) for c in customers)
    return np.array([0, *chosen, problem.end_depot], dtype=int)


def _sub(value, idx: np.ndarray):
    if value is None:
        return None
    arr = np.asarray(value)
    return arr[np.ix_(idx, idx)] if arr.ndim == 2 else arr[idx]


def _sub_type(dtype: DroneType, idx: np.ndarray) -> DroneType:
    return replace(dtype, takeoff_s=_sub(dtype.takeoff_s, idx), cruise_s=_sub(dtype.cruise_s, idx),
                   landing_s=_sub(dtype.landing_s, idx), distance_m=_sub(dtype.distance_m, idx))


def restrict(problem: Problem, customers: Sequence[int] | None, uavs: Sequence[Uav]) -> Problem:
    """``problem`` over ``customers`` only (renumbered in increasing order) with the drones ``uavs``."""
    idx = _index(problem, customers)
    if customers is None or len(idx) == problem.n_customers + 2:
        return replace(problem, uavs=tuple(uavs))
    return take(problem, idx, uavs)


def take(problem: Problem, idx, uavs: Sequence[Uav]) -> Problem:
    """The problem whose node p is ``problem``'s node ``idx[p]`` (an index may repeat), with the drones ``uavs``."""
    idx = np.asarray(idx, dtype=int)
    types: dict[int, DroneType] = {}
    fleet = []
    for u in uavs:
        if id(u.type) not in types:
            types[id(u.type)] = _sub_type(u.type, idx)
        fleet.append(Uav(u.id, types[id(u.type)]))
    return replace(problem, name=problem.name, truck_time_s=_sub(problem.truck_time_s, idx),
                   parcel_kg=_sub(problem.parcel_kg, idx), truck_service_s=_sub(problem.truck_service_s, idx),
                   drone_eligible=_sub(problem.drone_eligible, idx), uavs=tuple(fleet),
                   coordinates=None if problem.coordinates is None else np.asarray(problem.coordinates)[idx],
                   truck_distance_m=_sub(problem.truck_distance_m, idx), drone_service_s=_sub(problem.drone_service_s, idx),
                   ready_s=_sub(problem.ready_s, idx), due_s=_sub(problem.due_s, idx),
                   node_ids=tuple(problem.node_ids[i] for i in idx))


def truck_part(problem: Problem, customers: Sequence[int] | None = None) -> Part:
    """The truck and its carried drones over ``customers`` (default: all)."""
    sub = restrict(problem, customers, problem.carried)
    return Part(sub, _index(problem, customers), tuple(u.id for u in problem.carried))


def based_part(problem: Problem, customers: Sequence[int] | None = None) -> Part:
    """The based drones over ``customers`` (default: all) as a multi-trip problem.

    Drones of one type form one class; the view's drones are numbered
    0..K-1 class after class, ``Part.drone_ids`` maps them back.
    """
    if not problem.based:
        raise ValueError("the problem has no based drones")
    idx = _index(problem, customers)[:-1]            # depot and customers; trips end at the depot 0
    groups: dict[int, list[Uav]] = {}
    for u in problem.based:
        groups.setdefault(id(u.type), []).append(u)
    fleet, ids = [], []
    for members in groups.values():
        t = members[0].type
        fleet.append(DroneClass(name=t.name, model=t.model, battery=t.battery, count=len(members),
                                takeoff_s=_sub(t.takeoff_s, idx), cruise_s=_sub(t.cruise_s, idx),
                                landing_s=_sub(t.landing_s, idx), distance_m=_sub(t.distance_m, idx),
                                capacity_kg=t.capacity_kg, max_parcels=t.max_parcels, turnaround_s=t.turnaround_s,
                                service_mode=t.service_mode))
        ids.extend(u.id for u in members)
    if problem.drone_service_s is not None:
        service = problem.drone_service_s[idx]
    else:
        times = {u.type.service_time_s for u in problem.based}
        if len(times) > 1:
            raise ValueError("based drone types with different service times need the problem's drone_service_s")
        service = np.full(len(idx), times.pop())
    service = np.asarray(service, dtype=float).copy()
    service[0] = 0.0
    mt = MultiTripProblem(name=problem.name, parcel_kg=problem.parcel_kg[idx], service_s=service, fleet=tuple(fleet),
                          ready_s=None if problem.ready_s is None else problem.ready_s[idx],
                          due_s=None if problem.due_s is None else problem.due_s[idx], horizon_s=problem.horizon_s,
                          objective=problem.objective, energy_cost_per_kwh=problem.energy_cost_per_kwh,
                          coordinates=None if problem.coordinates is None else np.asarray(problem.coordinates)[idx],
                          node_ids=tuple(problem.node_ids[i] for i in idx))
    return Part(mt, idx, tuple(ids))


def lift_truck(part: Part, solution: Solution) -> Solution:
    """A truck part's plan in the problem's nodes."""
    node = part.node
    sorties = tuple(replace(s, launch=node(s.launch), customers=tuple(node(c) for c in s.customers),
                            recovery=node(s.recovery)) for s in solution.sorties)
    order = {node(k): v for k, v in solution.operation_order.items()}
    return Solution(tuple(node(n) for n in solution.truck_route), sorties, order)


def lift_trips(part: Part, trips) -> tuple[Trip, ...]:
    """A based part's trips (view drone numbers, view customers) in the problem's drone ids and nodes."""
    return tuple(Trip(part.drone_ids[t.drone], tuple(part.node(c) for c in t.customers), float(t.start_s))
                 for t in trips)


def local_trips(part: Part, trips) -> tuple[Trip, ...]:
    """The problem's trips in a based part's drone numbers and nodes (the inverse of :func:`lift_trips`)."""
    drone = {d: k for k, d in enumerate(part.drone_ids)}
    local = {int(n): k for k, n in enumerate(part.nodes)}
    return tuple(Trip(drone[t.drone], tuple(local[c] for c in t.customers), float(t.start_s)) for t in trips)


def problem_of(mt: MultiTripProblem) -> Problem:
    """A multi-trip problem (drones only) as a :class:`Problem`: no truck, one based drone type per class.

    Drones get ids 1..K class after class (the multi-trip view's drone k is id k + 1).
    """
    from truckdrone.routing.legs import with_end_depot

    uavs, next_id = [], 1
    for cls in mt.fleet:
        dtype = DroneType(cls.name, cls.model, cls.battery, capacity_kg=cls.capacity_kg, launch_time_s=0.0,
                          recovery_time_s=0.0, service_time_s=0.0, takeoff_s=with_end_depot(cls.takeoff_s),
                          cruise_s=with_end_depot(cls.cruise_s), landing_s=with_end_depot(cls.landing_s),
                          distance_m=with_end_depot(cls.distance_m), mode="based", max_parcels=cls.max_parcels,
                          turnaround_s=cls.turnaround_s, service_mode=cls.service_mode)
        for _ in range(cls.count):
            uavs.append(Uav(next_id, dtype))
            next_id += 1
    n = mt.parcel_kg.size
    eligible = np.ones(n + 1, dtype=bool)
    eligible[[0, n]] = False
    windows = mt.has_time_windows
    return Problem(name=mt.name, truck_time_s=None, parcel_kg=with_end_depot(mt.parcel_kg),
                   truck_service_s=np.zeros(n + 1), drone_eligible=eligible, uavs=tuple(uavs),
                   coordinates=None if mt.coordinates is None else with_end_depot_rows(mt.coordinates),
                   drone_service_s=with_end_depot(mt.service_s),
                   ready_s=with_end_depot(mt.ready_s) if windows else None,
                   due_s=with_end_depot(mt.due_s) if windows else None, horizon_s=mt.horizon_s,
                   objective=mt.objective, node_ids=(*mt.node_ids, mt.node_ids[0]),
                   energy_cost_per_kwh=mt.energy_cost_per_kwh)


def with_end_depot_rows(points: np.ndarray) -> np.ndarray:
    """Point rows (n, 2) with the depot's row repeated at the end."""
    points = np.asarray(points)
    return np.vstack([points, points[:1]])
