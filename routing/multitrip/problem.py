"""The multi-trip drone delivery problem: drones based at a depot, several parcels per trip, several trips per drone.

Node ``0`` is the depot and ``1..n`` are the customers; every matrix is
indexed on ``0..n``.  A *trip* leaves the depot with the parcels of its
customers on board, visits them in order (dropping one parcel at each, so the
payload falls along the trip) and returns to the depot.  A drone flies
trips one after another, with a turnaround (battery swap or recharge) of
``turnaround_s`` between the end of one and the start of the next.

Times are in s, masses in kg, distances in m, energies in J.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from truckdrone.energy.battery import BatteryModel
from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.specs import Drone
from truckdrone.routing.problem import (ENERGY_COST_PER_KWH, MAX_DRONES, ServiceMode, energy_price, node_labels,
                                        objective_names)


CACHED_MODELS = ("r2", "r3")
"""Models whose power the solvers cache per flight state (measured 1.7x faster on
three-customer trips; cheaper closed-form models are faster uncached)."""


def _number(name: str, value, allow_inf: bool = False, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or math.isnan(value):
        raise SpecError(name, f"must be a number, got {value!r}")
    if math.isinf(value) and not allow_inf:
        raise SpecError(name, f"must be finite, got {value!r}")
    if value < 0 or (positive and value == 0):
        raise SpecError(name, f"must be {'positive' if positive else 'non-negative'}, got {value!r}")
    return float(value)


def _matrix(name: str, value, n: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (n, n):
        raise SpecError(name, f"must be a {n}x{n} matrix, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise SpecError(name, "must hold finite non-negative values")
    return arr


@dataclass(frozen=True, eq=False)
class DroneClass:
    """Identical drones with one energy model, battery and set of leg data.

    Parameters
    ----------
    name : str
        Label.
    model : EnergyModel
        Energy model bound to the drone's spec (``model.drone``).
    battery : BatteryModel
        Battery each trip starts with (full after every turnaround): an
        :class:`energy.specs.Battery` or any object with the battery protocol.
    count : int
        Number of drones of the class.
    takeoff_s, cruise_s, landing_s : ndarray, shape (n + 1, n + 1)
        Climb (with any yaw), cruise and descent times of each leg i → j [s].
    distance_m : ndarray, shape (n + 1, n + 1)
        Horizontal length of each leg [m].
    capacity_kg : float
        Payload capacity of one trip [kg].
    max_parcels : int
        Most parcels on one trip.
    turnaround_s : float
        Time on the ground between two trips of a drone [s].
    service_mode : {"ground", "hover"}
        At a customer the drone lands and waits on the ground, motors off
        (``"ground"``, no energy) or hovers at cruise altitude with the parcel
        still on board for the service time before it is dropped (``"hover"``).
        The climb and descent at each stop are flown in both cases.
    """

    name: str
    model: EnergyModel
    battery: BatteryModel
    count: int
    takeoff_s: np.ndarray
    cruise_s: np.ndarray
    landing_s: np.ndarray
    distance_m: np.ndarray
    capacity_kg: float = math.inf
    max_parcels: int = 1_000_000
    turnaround_s: float = 0.0
    service_mode: ServiceMode = "ground"

    def validate(self, n_nodes: int, prefix: str) -> None:
        """Check every field; :class:`SpecError` names ``prefix.field``."""
        if not isinstance(self.name, str) or not self.name:
            raise SpecError(f"{prefix}.name", "must be a non-empty string")
        if not isinstance(self.model, EnergyModel):
            raise SpecError(f"{prefix}.model", f"must be an EnergyModel, got {type(self.model).__name__}")
        if not isinstance(self.battery, BatteryModel):
            raise SpecError(f"{prefix}.battery", "must implement the battery protocol (usable_j, feasible, reserve_time_s)")
        for name in ("count", "max_parcels"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise SpecError(f"{prefix}.{name}", f"must be a positive integer, got {value!r}")
        _number(f"{prefix}.capacity_kg", self.capacity_kg, allow_inf=True, positive=True)
        _number(f"{prefix}.turnaround_s", self.turnaround_s)
        if self.service_mode not in ("ground", "hover"):
            raise SpecError(f"{prefix}.service_mode", f"must be 'ground' or 'hover', got {self.service_mode!r}")
        for name in ("takeoff_s", "cruise_s", "landing_s", "distance_m"):
            object.__setattr__(self, name, _matrix(f"{prefix}.{name}", getattr(self, name), n_nodes))

    @property
    def drone(self) -> Drone:
        """The drone spec of the class."""
        return self.model.drone

    @cached_property
    def time_s(self) -> np.ndarray:
        """Leg flight time take-off + cruise + landing [s]."""
        return self.takeoff_s + self.cruise_s + self.landing_s

    @cached_property
    def search_model(self) -> EnergyModel:
        """The model the solvers evaluate: ``model``, behind :class:`energy.cache.CachedModel`
        for the models whose power needs an induced-velocity solve (``r2``, ``r3``)."""
        if self.model.name in CACHED_MODELS:
            from truckdrone.energy.cache import CachedModel
            return CachedModel(self.model)
        return self.model


@dataclass(frozen=True, eq=False)
class MultiTripProblem:
    """A depot, customers and a fleet of drones that fly several trips each.

    Parameters
    ----------
    name : str
        Instance name.
    parcel_kg : ndarray, shape (n + 1,)
        Parcel mass of each customer [kg]; entry 0 (depot) is ignored and set to 0.
    service_s : ndarray, shape (n + 1,)
        Service time at each customer [s].
    fleet : tuple of DroneClass
        The drone classes; drones are numbered 0, 1, … class after class.
    ready_s, due_s : ndarray, shape (n + 1,), optional
        Time window of each customer: the service starts in [ready, due] [s]
        (a drone arriving early lands and waits, no energy).  Default: none.
    horizon_s : float
        Every trip ends by this time [s] (default: none).
    objective : tuple of str
        Lexicographic objective, names from :data:`truckdrone.routing.problem.OBJECTIVES`.
    coordinates : ndarray, shape (n + 1, 2), optional
        Node coordinates for reports and plots.
    node_ids : tuple of int, optional
        Customer labels of the source file (default ``0..n``).
    energy_cost_per_kwh : float
        δ, the price of battery energy in the ``energy-cost`` objective [$/kWh].
    """

    name: str
    parcel_kg: np.ndarray
    service_s: np.ndarray
    fleet: tuple[DroneClass, ...]
    ready_s: np.ndarray | None = None
    due_s: np.ndarray | None = None
    horizon_s: float = math.inf
    objective: tuple[str, ...] = ("makespan",)
    coordinates: np.ndarray | None = None
    node_ids: tuple[int, ...] | None = None
    info: dict = field(default_factory=dict)
    energy_cost_per_kwh: float = ENERGY_COST_PER_KWH

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise SpecError("name", "must be a string")
        parcel = np.asarray(self.parcel_kg, dtype=float)
        if parcel.ndim != 1 or parcel.size < 2:
            raise SpecError("parcel_kg", "must be a vector over the depot and at least one customer")
        n = parcel.size
        if not np.all(np.isfinite(parcel[1:])) or np.any(parcel[1:] < 0):
            raise SpecError("parcel_kg", "must hold finite non-negative masses")
        parcel = parcel.copy()
        parcel[0] = 0.0
        object.__setattr__(self, "parcel_kg", parcel)
        vectors = {"service_s": (self.service_s, 0.0), "ready_s": (self.ready_s, 0.0), "due_s": (self.due_s, math.inf)}
        for name, (value, default) in vectors.items():
            arr = np.full(n, default) if value is None else np.asarray(value, dtype=float).copy()
            if arr.shape != (n,):
                raise SpecError(name, f"must have {n} entries (depot and customers), got shape {arr.shape}")
            if np.any(np.isnan(arr)) or np.any(arr < 0):
                raise SpecError(name, "must hold non-negative numbers")
            arr[0] = default
            object.__setattr__(self, name, arr)
        if not np.all(np.isfinite(self.service_s)) or not np.all(np.isfinite(self.ready_s)):
            raise SpecError("service_s" if not np.all(np.isfinite(self.service_s)) else "ready_s", "must be finite")
        bad = np.flatnonzero(self.ready_s > self.due_s)
        if bad.size:
            raise SpecError(f"due_s[{int(bad[0])}]", f"due {self.due_s[bad[0]]} s is before ready {self.ready_s[bad[0]]} s")
        _number("horizon_s", self.horizon_s, allow_inf=True, positive=True)
        if not isinstance(self.fleet, tuple) or not self.fleet:
            raise SpecError("fleet", "must be a non-empty tuple of DroneClass")
        for k, cls in enumerate(self.fleet):
            if not isinstance(cls, DroneClass):
                raise SpecError(f"fleet[{k}]", f"must be a DroneClass, got {type(cls).__name__}")
            cls.validate(n, f"fleet[{k}]")
            if cls.count > MAX_DRONES:
                raise SpecError(f"fleet[{k}].count", f"{cls.count} drones; at most {MAX_DRONES} per class (a plan "
                                f"flies at most one drone per customer, the others stay idle)")
        object.__setattr__(self, "objective", objective_names(self.objective, SpecError))
        if self.coordinates is not None:
            coords = np.asarray(self.coordinates, dtype=float)
            if coords.shape != (n, 2):
                raise SpecError("coordinates", f"must have shape ({n}, 2), got {coords.shape}")
            object.__setattr__(self, "coordinates", coords)
        object.__setattr__(self, "node_ids", node_labels(self.node_ids, n, SpecError))
        object.__setattr__(self, "energy_cost_per_kwh", energy_price(self.energy_cost_per_kwh, SpecError))

    @property
    def n_customers(self) -> int:
        """Number of customers n."""
        return self.parcel_kg.size - 1

    @property
    def customers(self) -> np.ndarray:
        """Customer indices 1..n."""
        return np.arange(1, self.parcel_kg.size)

    @property
    def n_drones(self) -> int:
        """Drones in the fleet."""
        return sum(c.count for c in self.fleet)

    @cached_property
    def drone_class_index(self) -> np.ndarray:
        """Class index of every drone 0..K-1."""
        return np.repeat(np.arange(len(self.fleet)), [c.count for c in self.fleet])

    def drones_of(self, class_index: int) -> range:
        """Drone numbers of class ``class_index``."""
        first = sum(c.count for c in self.fleet[:class_index])
        return range(first, first + self.fleet[class_index].count)

    @property
    def has_time_windows(self) -> bool:
        """Whether any customer has a window narrower than [0, ∞)."""
        return bool(np.any(self.ready_s[1:] > 0) or np.any(np.isfinite(self.due_s[1:])))


def only_customers(problem: MultiTripProblem, customers) -> MultiTripProblem:
    """The problem restricted to the depot and ``customers`` (indices 1..n, kept in increasing order).

    Node labels stay those of the source (``node_ids``), so plans of the
    restricted problem name the same customers.  Used to study the
    customers a fleet can serve when others are beyond every drone
    (``servable_customers``): the full problem is then infeasible.
    """
    keep = np.asarray([0, *sorted({int(c) for c in customers})], dtype=int)
    if keep.size < 2 or keep[1] < 1 or keep[-1] > problem.n_customers:
        raise SpecError("customers", f"must name at least one customer in 1..{problem.n_customers}")
    grid = np.ix_(keep, keep)
    fleet = tuple(dataclasses.replace(cls, takeoff_s=cls.takeoff_s[grid], cruise_s=cls.cruise_s[grid],
                                      landing_s=cls.landing_s[grid], distance_m=cls.distance_m[grid])
                  for cls in problem.fleet)
    return dataclasses.replace(
        problem, parcel_kg=problem.parcel_kg[keep], service_s=problem.service_s[keep], fleet=fleet,
        ready_s=problem.ready_s[keep], due_s=problem.due_s[keep],
        coordinates=None if problem.coordinates is None else problem.coordinates[keep],
        node_ids=tuple(problem.node_ids[k] for k in keep), info=dict(problem.info))
