"""Solutions (the decisions), schedules (every event time) and evaluations.

A :class:`Solution` holds only decisions: the truck route, the sorties and,
optionally, the order of the operations at each truck stop.  Operations are
written ``"S"`` (the truck serves the stop's customer), ``"L<v>"`` (launch of
drone v) and ``"R<v>"`` (recovery of drone v), e.g. ``("R2", "S", "L2")``.
A sortie recovered at its launch stop (a round trip, see
:class:`routing.problem.Rules`) has no place in those orders; a schedule
lists it as one operation ``"W<v>"``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping

import pandas as pd


@dataclass(frozen=True)
class Sortie:
    """Drone ``drone`` leaves the truck at ``launch``, serves ``customers`` in order, meets it at ``recovery``.

    ``speeds_m_s`` gives the cruise ground speed of each leg [m/s] (one per
    leg: launch → first customer, …, last customer → recovery) for a drone
    type whose speeds are decisions (:class:`routing.problem.Speeds`); None
    leaves them to the type's speed policy.

    ``launch_visit`` and ``recovery_visit`` say which visit of the launch and
    recovery node they are (0 = the first) when the truck reaches a node
    more than once (:attr:`routing.problem.Rules.allow_truck_revisits`); a
    sortie launched and recovered at the same visit is a round trip.
    """

    drone: int
    launch: int
    customers: tuple[int, ...]
    recovery: int
    speeds_m_s: tuple[float, ...] | None = None
    launch_visit: int = 0
    recovery_visit: int = 0

    def __post_init__(self):
        object.__setattr__(self, "customers", tuple(int(c) for c in self.customers))
        if self.speeds_m_s is not None:
            object.__setattr__(self, "speeds_m_s", tuple(float(v) for v in self.speeds_m_s))
        object.__setattr__(self, "launch_visit", int(self.launch_visit))
        object.__setattr__(self, "recovery_visit", int(self.recovery_visit))

    def with_speeds(self, speeds_m_s) -> "Sortie":
        """The same sortie flown at ``speeds_m_s`` (None: the policy's)."""
        return replace(self, speeds_m_s=None if speeds_m_s is None else tuple(speeds_m_s))

    @property
    def stops(self) -> tuple[int, ...]:
        """(launch, customers…, recovery)."""
        return (self.launch, *self.customers, self.recovery)


def op_kind(op: str) -> str:
    """``"S"``, ``"L"`` or ``"R"``."""
    return op[0]


def op_drone(op: str) -> int | None:
    """The drone an operation handles, or ``None`` for ``"S"``."""
    return int(op[1:]) if op[0] in "LR" else None


@dataclass(frozen=True)
class Trip:
    """One trip: drone ``drone`` leaves the depot at ``start_s`` and serves ``customers`` in order.

    Attributes
    ----------
    drone : int
        Drone id (in a multi-trip solver's own view: number 0..K-1, classes in fleet order).
    customers : tuple of int
        Customers in visiting order.
    start_s : float
        Take-off time at the depot [s].
    """

    drone: int
    customers: tuple[int, ...]
    start_s: float


@dataclass(frozen=True)
class TripReport:
    """What the evaluator found for one trip.

    ``flight_s`` is take-off to touchdown without ground waiting; ``travel_s``
    the flight time of the legs alone (Cheng et al.'s arc cost, service
    excluded); ``energy_cost`` the energy priced at the problem's δ [$].
    """

    drone: int
    customers: tuple[int, ...]
    start_s: float
    end_s: float
    energy_j: float
    payload_kg: float
    flight_s: float
    energy_ok: bool
    travel_s: float
    energy_cost: float


@dataclass(frozen=True)
class Solution:
    """Decisions of a plan: the truck route, the carried drones' sorties, the based drones' trips.

    Parameters
    ----------
    truck_route : tuple of int
        Nodes the truck visits, from the depot 0 to the end depot c + 1;
        empty when the problem has no truck.
    sorties : tuple of Sortie
        Flights of carried drones.
    operation_order : mapping of int to tuple of str, optional
        For some or all stops, the order of their operations; a stop without
        one gets the best order the evaluator finds.
    trips : tuple of Trip
        Flights of based drones from the depot.
    """

    truck_route: tuple[int, ...] = ()
    sorties: tuple[Sortie, ...] = ()
    operation_order: Mapping[int, tuple[str, ...]] = field(default_factory=dict)
    trips: tuple[Trip, ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "truck_route", tuple(int(n) for n in self.truck_route))
        object.__setattr__(self, "sorties", tuple(self.sorties))
        object.__setattr__(self, "trips", tuple(Trip(int(t.drone), tuple(int(c) for c in t.customers), float(t.start_s))
                                                for t in self.trips))
        object.__setattr__(self, "operation_order",
                           {int(k): tuple(v) for k, v in dict(self.operation_order).items()})

    @property
    def drone_customers(self) -> list[int]:
        """Customers served by carried drones."""
        return [c for s in self.sorties for c in s.customers]

    @property
    def trip_customers(self) -> list[int]:
        """Customers served by based drones."""
        return [c for t in self.trips for c in t.customers]

    def truck_customers(self, end_depot: int) -> list[int]:
        """Customers served by the truck (route without the depots)."""
        return [n for n in self.truck_route if n not in (0, end_depot)]

    def without_order(self) -> "Solution":
        """The same route, sorties and trips, every operation order left to the evaluator."""
        return Solution(self.truck_route, self.sorties, trips=self.trips)


@dataclass(frozen=True)
class Operation:
    """One timed operation at a truck stop."""

    node: int
    op: str
    start_s: float
    end_s: float


@dataclass(frozen=True)
class SortieTiming:
    """Times and energy of one sortie in a schedule.

    Attributes
    ----------
    sortie : Sortie
    takeoff_s, touchdown_s : float
        Take-off at the launch node and touchdown at the recovery node [s].
    arrivals_s, departures_s : tuple of float
        Arrival at and departure from each customer [s].
    hover_s : float
        Hovering while waiting for the truck at the recovery node [s].
    endurance_s : float
        The endurance window End of the sortie [s] (``inf`` if unlimited).
    slack_s : float
        End − (touchdown − take-off) [s], under the endurance rule in force.
    energy_j : float
        Energy used, hover included [J]; NaN for limit models.
    speeds_m_s : tuple of float
        Cruise ground speed of each leg [m/s] (0 for a leg of no length), as
        given by the sortie or chosen under its type's speed policy.
    """

    sortie: Sortie
    takeoff_s: float
    touchdown_s: float
    arrivals_s: tuple[float, ...]
    departures_s: tuple[float, ...]
    hover_s: float
    endurance_s: float
    slack_s: float
    energy_j: float
    speeds_m_s: tuple[float, ...] = ()


@dataclass(frozen=True)
class Schedule:
    """Every event time of a plan (the least schedule for its decisions).

    ``arrival_s`` and ``departure_s`` give, per node, the truck's first
    arrival and last departure [s]; ``visits`` gives ``(node, arrival,
    departure)`` for every stop of the route in order, which differs only
    when the truck reaches a node twice.
    """

    arrival_s: Mapping[int, float]
    departure_s: Mapping[int, float]
    operations: tuple[Operation, ...]
    sorties: tuple[SortieTiming, ...]
    makespan_s: float
    visits: tuple[tuple[int, float, float], ...] = ()

    def to_dataframe(self) -> pd.DataFrame:
        """One row per activity, sorted by start time.

        Columns: ``vehicle`` (``"truck"`` or ``"drone <id>"``), ``activity``
        (travel, serve, launch, recover, fly, service, hover), ``from_node``,
        ``to_node``, ``start_s``, ``end_s`` [s].
        """
        rows = []
        for (a, _, leave), (b, arrive, _) in zip(self.visits, self.visits[1:]):
            rows.append(("truck", "travel", a, b, leave, arrive))
        for o in self.operations:
            label = {"S": "serve", "L": f"launch drone {o.op[1:]}", "R": f"recover drone {o.op[1:]}",
                     "W": f"round trip of drone {o.op[1:]}"}[o.op[0]]
            rows.append(("truck", label, o.node, o.node, o.start_s, o.end_s))
        for t in self.sorties:
            s = t.sortie
            drone = f"drone {s.drone}"
            stops = s.stops
            leave = t.takeoff_s
            for leg, customer in enumerate(s.customers):
                rows.append((drone, "fly", stops[leg], customer, leave, t.arrivals_s[leg]))
                rows.append((drone, "service", customer, customer, t.arrivals_s[leg], t.departures_s[leg]))
                leave = t.departures_s[leg]
            rows.append((drone, "fly", stops[-2], stops[-1], leave, t.touchdown_s - t.hover_s))
            if t.hover_s > 1e-9:
                rows.append((drone, "hover", stops[-1], stops[-1], t.touchdown_s - t.hover_s, t.touchdown_s))
        df = pd.DataFrame(rows, columns=["vehicle", "activity", "from_node", "to_node", "start_s", "end_s"])
        return df.sort_values(["start_s", "vehicle"], kind="stable").reset_index(drop=True)


@dataclass(frozen=True)
class Evaluation:
    """Result of :func:`routing.evaluate.evaluate`.

    Attributes
    ----------
    makespan_s : float
        Objective: when the truck and every drone are back [s] (``inf`` when no
        schedule exists).
    feasible : bool
        No rule and no energy limit is violated.
    violations : tuple of str
        Human-readable descriptions, empty when feasible.
    schedule : Schedule or None
        The least schedule of the truck and its carried drones (None when the
        decisions admit none; empty when there is no truck).
    operation_order : dict
        The order of operations used at every stop.
    trips : tuple of TripReport
        Every based drone's trip: times, energy, payload.
    """

    makespan_s: float
    feasible: bool
    violations: tuple[str, ...]
    schedule: Schedule | None
    operation_order: Mapping[int, tuple[str, ...]]
    trips: tuple[TripReport, ...] = ()

    @property
    def energy_j(self) -> float:
        """Energy of every sortie and trip [J] (NaN when a limit model gives none)."""
        values = self.sortie_energy_j + [t.energy_j for t in self.trips]
        return float(sum(values)) if values else 0.0

    @property
    def flight_time_s(self) -> float:
        """Take-off-to-touchdown time of every sortie and trip [s] (ground waiting excluded)."""
        sorties = [t.touchdown_s - t.takeoff_s for t in self.schedule.sorties] if self.schedule else []
        return float(sum(sorties) + sum(t.flight_s for t in self.trips))

    @property
    def objectives(self) -> dict[str, float]:
        """Every objective of the plan: ``makespan`` [s], ``energy`` [J], ``flight_time`` [s], ``drones``,
        and over the based drones' trips ``travel`` [s], ``energy-cost`` [$], ``travel+energy-cost``."""
        drones = {t.drone for t in self.trips} | ({t.sortie.drone for t in self.schedule.sorties} if self.schedule else set())
        travel = float(sum(t.travel_s for t in self.trips))
        cost = float(sum(t.energy_cost for t in self.trips))
        return {"makespan": self.makespan_s, "energy": self.energy_j, "flight_time": self.flight_time_s,
                "drones": float(len(drones)), "travel": travel, "energy-cost": cost, "travel+energy-cost": travel + cost}

    def flights_frame(self) -> pd.DataFrame:
        """One row per sortie and trip: drone, kind, customers, start, end [s], energy [J], slack [s].

        ``slack_s`` is the endurance slack of a sortie; trips have none (NaN).
        """
        rows = []
        if self.schedule:
            for t in self.schedule.sorties:
                s = t.sortie
                rows.append((s.drone, "sortie", s.customers, t.takeoff_s, t.touchdown_s, t.energy_j, t.slack_s))
        for t in self.trips:
            rows.append((t.drone, "trip", t.customers, t.start_s, t.end_s, t.energy_j, float("nan")))
        return pd.DataFrame(rows, columns=["drone", "kind", "customers", "start_s", "end_s", "energy_j", "slack_s"])

    def to_dataframe(self) -> pd.DataFrame:
        """One row per activity of every vehicle, sorted by start time (see :meth:`Schedule.to_dataframe`).

        A based drone's trip is one ``trip`` row from take-off to touchdown.
        """
        frame = self.schedule.to_dataframe() if self.schedule else pd.DataFrame(
            columns=["vehicle", "activity", "from_node", "to_node", "start_s", "end_s"])
        rows = [(f"drone {t.drone}", "trip", 0, 0, t.start_s, t.end_s) for t in self.trips]
        if rows:
            extra = pd.DataFrame(rows, columns=frame.columns)
            frame = extra if frame.empty else pd.concat([frame, extra], ignore_index=True)
            frame = frame.sort_values(["start_s", "vehicle"], kind="stable").reset_index(drop=True)
        return frame

    @property
    def sortie_energy_j(self) -> list[float]:
        """Energy of each sortie [J]."""
        return [t.energy_j for t in self.schedule.sorties] if self.schedule else []

    @property
    def sortie_slack_s(self) -> list[float]:
        """Endurance slack of each sortie [s]."""
        return [t.slack_s for t in self.schedule.sorties] if self.schedule else []
