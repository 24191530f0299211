"""Truck-and-drone problems: one model for every fleet the package plans.

A :class:`Problem` has a depot, customers, at most one truck and drones of
one or more :class:`DroneType`. A drone type is either *carried* by the truck
(launched and recovered along its tour: FSTSP, mFSTSP, TSP-D) or *based* at
the depot (several trips, several parcels per trip: the multi-trip drone
routing problem). Both together, with a truck, are the parallel drone
scheduling TSP (PDSTSP, Murray & Chu 2015) and its generalisations.

Node numbering follows Murray & Chu (2015) and Murray & Raj (2020): ``0`` is
the depot the truck leaves, ``1..c`` are the customers and ``c + 1`` is a copy
of the depot where the tour ends.  Every matrix is indexed on ``0..c+1``; row
and column ``c + 1`` repeat those of the depot.  Times are in s, masses in kg,
distances in m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Literal

import numpy as np

from truckdrone.energy.battery import BatteryModel
from truckdrone.energy.errors import InputError, SpecError
from truckdrone.energy.models.base import EnergyModel

EnduranceWindow = Literal["takeoff_to_touchdown", "flight_plus_recovery", "launch_to_recovery_end"]

DroneMode = Literal["carried", "based"]
"""How a drone type works: launched and recovered by the truck, or flying trips from the depot."""

ServiceMode = Literal["ground", "hover"]

SPEED_POLICIES = ("maximum", "maximum-range", "variable", "endurance")
"""How the cruise speed of each sortie leg is set (``docs/speeds.md``): the drone's maximum; the speed of
least energy per metre for the leg's payload (capped by the bounds); chosen by the planner for the least
makespan, then the least energy (``variable``); or the same timing flown as slowly as the window and the
battery allow (``endurance``)."""

OBJECTIVES = ("makespan", "energy", "flight_time", "drones", "travel", "energy-cost", "travel+energy-cost")
"""Objective names: when the last vehicle is back [s], total drone energy [J], total drone
take-off-to-touchdown time [s], number of based drones used, total arc cost R of the based
drones (the flight time of their legs, service and waiting excluded) [s], their energy cost
E = δ × energy [$] and R + E (``docs/multitrip.md`` §"Objectives")."""

ENERGY_COST_PER_KWH = 360.0
"""Default δ of the ``energy-cost`` objective [$/kWh]: Cheng, Adulyasak & Rousseau's (2020)."""

J_PER_KWH = 3.6e6


def objective_names(value, error: type[SpecError] = SpecError) -> tuple[str, ...]:
    """A lexicographic objective as a tuple of distinct names from :data:`OBJECTIVES`; ``error`` names the field."""
    obj = (value,) if isinstance(value, str) else tuple(value)
    if not obj:
        raise error("objective", "give at least one objective")
    for name in obj:
        if name not in OBJECTIVES:
            raise error("objective", f"unknown objective {name!r}; known: {', '.join(OBJECTIVES)}")
    if len(set(obj)) != len(obj):
        raise error("objective", f"repeats an objective: {obj}")
    return obj


def energy_price(value, error: type[SpecError] = SpecError) -> float:
    """δ [$/kWh] checked finite and non-negative; ``error`` names the field."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) or not 0 <= value < math.inf:
        raise error("energy_cost_per_kwh", f"must be a finite non-negative price, got {value!r}")
    return float(value)


def node_labels(value, n: int, error: type[SpecError] = SpecError) -> tuple[int, ...]:
    """Labels of ``n`` nodes (default ``0..n-1``); ``error`` names the field."""
    ids = tuple(range(n)) if value is None else tuple(int(i) for i in value)
    if len(ids) != n:
        raise error("node_ids", f"must have {n} entries, got {len(ids)}")
    return ids


@dataclass(frozen=True)
class Rules:
    """Timing rules of launches, recoveries and endurance.

    Parameters
    ----------
    name : str
        A label for reports (``"mfstsp"``, ``"murray-chu-mc"`` …).
    require_truck_at_depot : bool
        Murray & Raj's ``requireTruckAtDepot``: depot launches happen with the
        truck there (it leaves after the last), and drones returning to the end
        depot are recovered by the truck after it has arrived.  When False the
        truck leaves at time 0, drones land at the end depot without it, and
        the makespan is the truck's return time.
    require_driver : bool
        Murray & Raj's ``requireDriver``: the truck's own delivery, every launch
        and every recovery at a stop are serialised (the driver does them all).
        When False the delivery runs in parallel with launches and recoveries,
        which stay serialised among themselves.
    depot_launch_time_s : float or None
        Launch time at the depot [s]; ``None`` uses the drone type's launch
        time (Murray & Raj); Murray & Chu's model charges none (0).
    drone_departs_at : {"launch_end", "launch_start"}
        Whether the drone takes off when its launch ends (Murray & Raj, Murray
        & Chu) or when it starts (Freitas et al.'s reading: s_L delays only the
        truck).
    endurance_window : {"takeoff_to_touchdown", "flight_plus_recovery", "launch_to_recovery_end"}
        What the drone's endurance must cover: the time from take-off to
        touchdown including hovering while waiting (Murray & Raj); only the
        flight time plus the recovery time, waiting never charged (Murray &
        Chu's model); or, for launches at customers, the whole operation from
        the start of the launch to the end of the recovery (Ponza's rules).
    allow_depot_round_trip : bool
        Whether a sortie may leave from and return to the depot, ``(v, 0, j, c+1)``.
    relaunch_overlaps_launch : bool
        Murray & Chu's MILP (constraints c12–c16): where a launch directly
        follows the recovery of the same drone, the stop's handling ends at
        max(ready + s_R + s_L, touchdown + s_R), ``ready`` being when the
        recovery could start without waiting for the drone; the launch time
        may overlap the wait.  In difference form the launch starts no earlier
        than recovery end − s_L and than ready + s_R.  When False the launch
        starts after the recovery ends.
    depot_launch_holds_truck : bool
        Whether the truck waits at the start depot until its launches end.
        When False (Ponza's rules) a depot launch still takes its launch time
        before the drone leaves, but the truck leaves at time 0.
    allow_return_to_launch : bool
        Whether a sortie may be recovered at the stop it was launched from
        while the truck waits there (the TSP-D of Agatz et al. 2018).  Such a
        *round trip* is one block at the stop: launch, flight, recovery; it
        follows the drone's recovery there and precedes its next launch there,
        and the truck leaves after it.  Its own launch and recovery are not
        serialised with the other operations at the stop.
    allow_truck_revisits : bool
        Whether the truck may reach a node more than once, the start depot
        included (Agatz et al.'s operations may end at a node already
        visited): the route is then a walk, a customer is served at its first
        visit, and a sortie names the visit of its launch and recovery node
        (:attr:`routing.solution.Sortie.launch_visit`).
    """

    name: str = "mfstsp"
    require_truck_at_depot: bool = True
    require_driver: bool = True
    depot_launch_time_s: float | None = None
    drone_departs_at: Literal["launch_end", "launch_start"] = "launch_end"
    endurance_window: EnduranceWindow = "takeoff_to_touchdown"
    allow_depot_round_trip: bool = True
    relaunch_overlaps_launch: bool = False
    depot_launch_holds_truck: bool = True
    allow_return_to_launch: bool = False
    allow_truck_revisits: bool = False

    @classmethod
    def murray_chu(cls, reading: str = "mc") -> "Rules":
        """Murray & Chu's FSTSP rules in one of three readings (``docs/rules.md`` §"Murray & Chu's readings").

        ``"mc"`` Murray & Chu's MILP; ``"fm"`` Freitas et al. with Murray's timing;
        ``"po"`` Ponza's rules.
        """
        if reading == "mc":
            return cls(name="murray-chu-mc", depot_launch_time_s=0.0, endurance_window="flight_plus_recovery",
                       relaunch_overlaps_launch=True)
        if reading == "fm":
            return cls(name="murray-chu-fm", depot_launch_time_s=0.0, drone_departs_at="launch_start",
                       endurance_window="flight_plus_recovery")
        if reading == "po":
            return cls(name="murray-chu-po", endurance_window="launch_to_recovery_end",
                       depot_launch_holds_truck=False)
        raise InputError(f"rules: unknown reading {reading!r} of Murray & Chu's rules; use mc, fm or po")

    @classmethod
    def tspd(cls) -> "Rules":
        """The TSP with drone of Agatz, Bouman & Schmidt (2018).

        The objective is the completion time; launch, recovery and service take
        the times of the drone type and problem (zero in their instances); a
        drone may be launched and recovered at the depot and may return to the
        stop it left while the truck waits (``allow_return_to_launch``); the
        truck may reach a node again to meet the drone there
        (``allow_truck_revisits``).
        """
        return cls(name="tspd", depot_launch_time_s=None, allow_depot_round_trip=True,
                   allow_return_to_launch=True, allow_truck_revisits=True)


@dataclass(frozen=True)
class Speeds:
    """Cruise speed as a decision: bounds and policy of a drone type's sortie legs.

    Parameters
    ----------
    min_m_s, max_m_s : float
        Slowest and fastest cruise ground speed [m/s], 0 < min <= max.
    policy : {"maximum", "maximum-range", "variable", "endurance"}
        How the planner sets each leg's speed (:data:`SPEED_POLICIES`).
    """

    min_m_s: float
    max_m_s: float
    policy: str = "maximum"

    def __post_init__(self):
        for name in ("min_m_s", "max_m_s"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)) or not 0 < value < math.inf:
                raise SpecError(f"speeds.{name}", f"must be a positive finite speed, got {value!r}")
        if self.min_m_s > self.max_m_s:
            raise SpecError("speeds.min_m_s", f"{self.min_m_s} m/s is above the maximum {self.max_m_s} m/s")
        if self.policy not in SPEED_POLICIES:
            raise SpecError("speeds.policy", f"unknown speed policy {self.policy!r}; known: {', '.join(SPEED_POLICIES)}")
        object.__setattr__(self, "min_m_s", float(self.min_m_s))
        object.__setattr__(self, "max_m_s", float(self.max_m_s))


@dataclass(frozen=True, eq=False)
class DroneType:
    """A kind of drone with its energy model, battery and travel data.

    Parameters
    ----------
    name : str
        Label, e.g. ``"101"`` for Murray & Raj's vehicle file.
    model : EnergyModel
        Energy model bound to the drone's spec.
    battery : BatteryModel or None
        Battery (an :class:`energy.specs.Battery` or a state-of-charge-aware
        one); None for limit models, which need none.
    capacity_kg : float
        Largest parcel the drone carries [kg].
    launch_time_s, recovery_time_s : float
        Handling time of one launch s_L and one recovery s_R at the truck [s].
    service_time_s : float
        Time on the ground at a drone customer σ' [s] (no energy).
    takeoff_s, cruise_s, landing_s : ndarray, shape (n, n)
        Per leg i → j: take-off (climb and yaw), cruise and landing times [s].
    distance_m : ndarray, shape (n, n)
        Horizontal length of each leg [m].
    mode : {"carried", "based"}
        ``"carried"``: launched and recovered by the truck along its tour (one
        sortie at a time); ``"based"``: flies trips from the depot 0 and back,
        one after another, with ``turnaround_s`` between them.
    max_parcels : int
        Most parcels on one trip (based drones).
    turnaround_s : float
        Time on the ground at the depot between two trips (battery swap) [s] (based drones).
    service_mode : {"ground", "hover"}
        At a customer a based drone lands and waits with motors off
        (``"ground"``) or hovers with the parcel on board for the service time
        (``"hover"``).
    speeds : Speeds or None
        Carried drones: the bounds and policy of each sortie leg's cruise speed.
        None: every leg takes its tabulated ``cruise_s`` and a sortie names no
        speeds.
    """

    name: str
    model: EnergyModel
    battery: BatteryModel | None
    capacity_kg: float
    launch_time_s: float
    recovery_time_s: float
    service_time_s: float
    takeoff_s: np.ndarray
    cruise_s: np.ndarray
    landing_s: np.ndarray
    distance_m: np.ndarray
    mode: DroneMode = "carried"
    max_parcels: int = 1_000_000
    turnaround_s: float = 0.0
    service_mode: ServiceMode = "ground"
    speeds: Speeds | None = None

    def __post_init__(self):
        for name in ("capacity_kg", "launch_time_s", "recovery_time_s", "service_time_s", "turnaround_s"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float, np.floating)) and value >= 0):
                raise SpecError(name, f"must be a non-negative number, got {value!r}")
        if self.mode not in ("carried", "based"):
            raise SpecError("mode", f"must be 'carried' or 'based', got {self.mode!r}")
        if self.service_mode not in ("ground", "hover"):
            raise SpecError("service_mode", f"must be 'ground' or 'hover', got {self.service_mode!r}")
        if isinstance(self.max_parcels, bool) or not isinstance(self.max_parcels, (int, np.integer)) or self.max_parcels < 1:
            raise SpecError("max_parcels", f"must be a positive integer, got {self.max_parcels!r}")
        shape = np.shape(self.cruise_s)
        for name in ("takeoff_s", "cruise_s", "landing_s", "distance_m"):
            arr = getattr(self, name)
            if np.shape(arr) != shape or len(shape) != 2 or shape[0] != shape[1]:
                raise SpecError(name, f"must be a square matrix of shape {shape}, got {np.shape(arr)}")
            if not np.all(np.isfinite(arr)) or np.any(np.asarray(arr) < 0):
                raise SpecError(name, "must hold finite non-negative values")

        if self.speeds is not None:
            if not isinstance(self.speeds, Speeds):
                raise SpecError("speeds", f"must be a Speeds or None, got {self.speeds!r}")
            if self.mode != "carried":
                raise SpecError("speeds", "speeds are decisions of carried drones' sorties only")
            if self.model.kind == "limit" and self.speeds.policy != "maximum":
                raise SpecError("speeds.policy", f"the {self.model.name} model has no power curve: "
                                                 f"only the policy 'maximum' applies, got {self.speeds.policy!r}")

    def with_speed_policy(self, policy: str) -> "DroneType":
        """The same type with another speed policy (it must have :attr:`speeds`)."""
        if self.speeds is None:
            raise SpecError("speeds", f"drone type {self.name!r} has no speed bounds: its legs take their tabulated times")
        return replace(self, speeds=replace(self.speeds, policy=policy))

    @cached_property
    def time_s(self) -> np.ndarray:
        """Leg flight time τ'(i, j) = take-off + cruise + landing [s]."""
        return self.takeoff_s + self.cruise_s + self.landing_s


MAX_DRONES = 10_000
"""Most drones of a problem (of one class in a multi-trip problem): plans fly at most one per customer."""


@dataclass(frozen=True)
class Uav:
    """One drone of the fleet: an id (as in the instance) and its type."""

    id: int
    type: DroneType


@dataclass(frozen=True, eq=False)
class Problem:
    """A depot, customers, at most one truck and drones; every customer is served once.

    A customer is served by the truck, by a sortie of a carried drone or on a
    trip of a based drone.  Without a truck (``truck_time_s`` None) every drone
    must be based; without based drones the problem is an FSTSP / mFSTSP /
    TSP-D, without carried drones and with a truck a PDSTSP.

    Parameters
    ----------
    name : str
        Instance name.
    truck_time_s : ndarray, shape (c + 2, c + 2), or None
        Directed truck travel times τ(i, j) [s]; row/column c + 1 repeat the
        depot's.  None: there is no truck.
    parcel_kg : ndarray, shape (c + 2,)
        Parcel mass of each customer [kg] (0 at the depots).
    truck_service_s : ndarray, shape (c + 2,)
        Truck service time σ at each node when the truck serves it [s].
    drone_eligible : ndarray of bool, shape (c + 2,)
        Customers a drone may serve at all (before capacity and energy checks).
    uavs : tuple of Uav
        The drones, carried and based (their type's ``mode`` says which).
    rules : Rules
        Timing rules of the truck and its carried drones.
    coordinates : ndarray, shape (c + 2, 2), optional
        Node coordinates (for plots): (lat, lon) in degrees or (x, y) in m.
    coordinate_system : {"latlon", "xy"}
    truck_distance_m : ndarray, shape (c + 2, c + 2), optional
        Road distance of each truck leg [m] (for energy and emission reports).
    drone_service_s : ndarray, shape (c + 2,), optional
        Service time of a based drone at each customer [s]; None: its type's
        ``service_time_s``.
    ready_s, due_s : ndarray, shape (c + 2,), optional
        Time window of each customer for based drones: the service starts in
        [ready, due] [s]; an early drone waits on the ground.  Default: none.
    horizon_s : float
        Every based drone's trips end by this time [s] (default: none).
    objective : tuple of str
        Lexicographic objective, names from :data:`OBJECTIVES`; problems with a
        truck support ``("makespan",)`` only.
    node_ids : tuple of int, optional
        Customer labels of the source file (default ``0..c+1``).
    energy_cost_per_kwh : float
        δ of the ``energy-cost`` objective [$/kWh].
    """

    name: str
    truck_time_s: np.ndarray | None
    parcel_kg: np.ndarray
    truck_service_s: np.ndarray
    drone_eligible: np.ndarray
    uavs: tuple[Uav, ...]
    rules: Rules = field(default_factory=Rules)
    coordinates: np.ndarray | None = None
    coordinate_system: str = "xy"
    truck_distance_m: np.ndarray | None = None
    drone_service_s: np.ndarray | None = None
    ready_s: np.ndarray | None = None
    due_s: np.ndarray | None = None
    horizon_s: float = math.inf
    objective: tuple[str, ...] = ("makespan",)
    node_ids: tuple[int, ...] | None = None
    energy_cost_per_kwh: float = ENERGY_COST_PER_KWH

    def __post_init__(self):
        size = int(np.size(self.parcel_kg))
        if np.ndim(self.parcel_kg) != 1 or size < 3:
            raise SpecError("parcel_kg", f"must have one entry per node: depot, customers and end depot, got shape "
                                         f"{np.shape(self.parcel_kg)}")
        n = (size, size)
        if self.truck_time_s is not None:
            if np.shape(self.truck_time_s) != n:
                raise SpecError("truck_time_s", f"must be a square matrix over depot, customers and end depot {n}, "
                                                f"got shape {np.shape(self.truck_time_s)}")
            if np.any(~np.isfinite(self.truck_time_s)) or np.any(self.truck_time_s < 0):
                raise SpecError("truck_time_s", "must hold finite non-negative times")
        for name in ("parcel_kg", "truck_service_s", "drone_eligible"):
            if np.shape(getattr(self, name)) != (size,):
                raise SpecError(name, f"must have one entry per node ({size}), got shape {np.shape(getattr(self, name))}")
        if np.any(~np.isfinite(self.parcel_kg)):
            bad = int(np.flatnonzero(~np.isfinite(self.parcel_kg))[0])
            raise SpecError("parcel_kg", f"node {bad} has a parcel mass that is not finite: {self.parcel_kg[bad]} kg")
        if np.any(self.parcel_kg < 0):
            bad = int(np.flatnonzero(self.parcel_kg < 0)[0])
            raise SpecError("parcel_kg", f"node {bad} has a negative parcel mass {self.parcel_kg[bad]} kg")
        if np.any(~np.isfinite(self.truck_service_s)) or np.any(self.truck_service_s < 0):
            raise SpecError("truck_service_s", "must hold finite non-negative times")
        if self.truck_distance_m is not None and np.shape(self.truck_distance_m) != n:
            raise SpecError("truck_distance_m", f"must have the shape of truck_time_s {n}, got {np.shape(self.truck_distance_m)}")
        if len(self.uavs) > MAX_DRONES:
            raise SpecError("uavs", f"{len(self.uavs)} drones; at most {MAX_DRONES} (a plan flies at most one drone "
                            f"per customer of each type, the others stay idle)")
        ids = [u.id for u in self.uavs]
        if len(set(ids)) != len(ids):
            raise SpecError("uavs", f"drone ids must be unique, got {ids}")
        for u in self.uavs:
            if u.type.cruise_s.shape != n:
                raise SpecError("uavs", f"drone {u.id}: travel data of shape {u.type.cruise_s.shape}, expected {n}")
        if self.truck_time_s is None and any(u.type.mode == "carried" for u in self.uavs):
            raise SpecError("uavs", "carried drones need a truck (truck_time_s is None)")
        vectors = {"drone_service_s": 0.0, "ready_s": 0.0, "due_s": math.inf}
        for name, default in vectors.items():
            value = getattr(self, name)
            if value is None:
                continue
            arr = np.asarray(value, dtype=float).copy()
            if arr.shape != (size,):
                raise SpecError(name, f"must have one entry per node ({size}), got shape {arr.shape}")
            if np.any(np.isnan(arr)) or np.any(arr < 0) or (name != "due_s" and not np.all(np.isfinite(arr))):
                raise SpecError(name, "must hold " + ("non-negative numbers" if name == "due_s" else "finite non-negative times"))
            arr[[0, size - 1]] = default
            object.__setattr__(self, name, arr)
        if self.ready_s is not None and self.due_s is not None:
            bad = np.flatnonzero(self.ready_s > self.due_s)
            if bad.size:
                raise SpecError(f"due_s[{int(bad[0])}]", f"due {self.due_s[bad[0]]} s is before ready {self.ready_s[bad[0]]} s")
        if isinstance(self.horizon_s, bool) or not isinstance(self.horizon_s, (int, float, np.number)) \
                or not self.horizon_s > 0:
            raise SpecError("horizon_s", f"must be positive, got {self.horizon_s!r}")
        obj = objective_names(self.objective)
        if obj != ("makespan",) and self.truck_time_s is not None:
            raise SpecError("objective", f"problems with a truck are planned for makespan only, got {obj}")
        object.__setattr__(self, "objective", obj)
        object.__setattr__(self, "node_ids", node_labels(self.node_ids, size))
        object.__setattr__(self, "energy_cost_per_kwh", energy_price(self.energy_cost_per_kwh))

    # --- fleet ---------------------------------------------------------------------------------------
    @property
    def has_truck(self) -> bool:
        """Whether the problem has a truck."""
        return self.truck_time_s is not None

    @property
    def carried(self) -> tuple[Uav, ...]:
        """Drones launched and recovered by the truck."""
        return tuple(u for u in self.uavs if u.type.mode == "carried")

    @property
    def based(self) -> tuple[Uav, ...]:
        """Drones that fly trips from the depot."""
        return tuple(u for u in self.uavs if u.type.mode == "based")

    @property
    def kind(self) -> str:
        """``"tsp"``, ``"fstsp"`` (one carried drone), ``"mfstsp"``, ``"multitrip"`` (no truck) or ``"pdstsp"``."""
        if not self.has_truck:
            return "multitrip"
        if self.based:
            return "pdstsp"
        return {0: "tsp", 1: "fstsp"}.get(len(self.carried), "mfstsp")

    @property
    def has_time_windows(self) -> bool:
        """Whether any customer has a window narrower than [0, ∞) or the horizon is finite."""
        ready = self.ready_s is not None and bool(np.any(self.ready_s > 0))
        due = self.due_s is not None and bool(np.any(np.isfinite(self.due_s[1:-1])))
        return ready or due or math.isfinite(self.horizon_s)

    # --- nodes ---------------------------------------------------------------------------------------
    @property
    def n_customers(self) -> int:
        """Number of customers c."""
        return self.parcel_kg.shape[0] - 2

    @property
    def depot(self) -> int:
        """The start depot, 0."""
        return 0

    @property
    def end_depot(self) -> int:
        """The end depot, c + 1."""
        return self.parcel_kg.shape[0] - 1

    @property
    def customers(self) -> range:
        """Customer nodes 1..c."""
        return range(1, self.n_customers + 1)

    @property
    def drone_ids(self) -> list[int]:
        """Ids of the drones, in order."""
        return [u.id for u in self.uavs]

    def uav(self, drone_id: int) -> Uav:
        """The drone with id ``drone_id``."""
        for u in self.uavs:
            if u.id == drone_id:
                return u
        raise InputError(f"no drone with id {drone_id}; drones are {self.drone_ids}")

    def launch_time_s(self, drone_type: DroneType, node: int) -> float:
        """Duration of a launch at ``node`` [s] (the depot may differ, see :class:`Rules`)."""
        if node == self.depot and self.rules.depot_launch_time_s is not None:
            return float(self.rules.depot_launch_time_s)
        return float(drone_type.launch_time_s)

    def with_rules(self, rules: Rules) -> "Problem":
        """The same problem under other rules."""
        return replace(self, rules=rules)

    def with_speed_policy(self, policy: str) -> "Problem":
        """The same problem with every carried drone type under speed policy ``policy``."""
        types: dict[int, DroneType] = {}
        uavs = []
        for u in self.uavs:
            t = u.type
            if t.mode == "carried":
                t = types.setdefault(id(t), t.with_speed_policy(policy))
            uavs.append(Uav(u.id, t))
        return replace(self, uavs=tuple(uavs))

    def with_uavs(self, uavs) -> "Problem":
        """The same problem with another fleet."""
        return replace(self, uavs=tuple(uavs))
