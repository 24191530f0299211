"""Build a problem in a few lines: :class:`Model`, then :meth:`Model.data` or :meth:`Model.solve`.

>>> from truckdrone import Model, MaxRuntime
>>> m = Model()
>>> m.add_depot(0, 0)
>>> for x, y, kg in [(900, 400, 0.8), (-300, 1200, 1.5), (1500, -700, 0.4)]:
...     m.add_customer(x, y, parcel_kg=kg)
>>> m.add_truck(speed_m_s=10)
>>> m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=1)
>>> result = m.solve(stop=MaxRuntime(2))                    # doctest: +SKIP

Coordinates are (x, y) in m (``Model(coordinates="xy")``, straight-line
distances) or (lat, lon) in degrees (``"latlon"``, great-circle distances).
Drone legs climb to the drone's cruise altitude, cruise straight at its
cruise speed and descend (:func:`truckdrone.routing.legs.drone_legs`); the
truck drives at ``speed_m_s`` under a Euclidean or Manhattan metric, or along
a travel-time matrix you give.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from truckdrone.energy import Battery, Drone, Environment, get_model, preset
from truckdrone.energy.errors import InputError, SpecError
from truckdrone.routing.legs import METRICS, distance_m, drone_legs, latlon_error, truck_times_s, with_end_depot
from truckdrone.routing.problem import (ENERGY_COST_PER_KWH, MAX_DRONES, DroneMode, DroneType, Problem, Rules, Speeds,
                                        Uav)
from truckdrone.routing.result import Result
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import StoppingCriterion


@dataclass
class _Customer:
    x: float
    y: float
    parcel_kg: float
    truck_service_s: float
    drone_service_s: float | None
    drone_eligible: bool
    ready_s: float
    due_s: float


@dataclass
class _Fleet:
    name: str
    drone: Drone
    environment: Environment
    battery: Battery | None
    energy: str
    energy_params: dict
    count: int
    mode: DroneMode
    times: dict = field(default_factory=dict)


class Model:
    """A problem under construction: a depot, customers, a truck (optional) and drone types.

    Parameters
    ----------
    coordinates : {"xy", "latlon"}
        (x, y) in m or (lat, lon) in degrees.
    name : str
        Problem name.

    Attributes ``horizon_s``, ``objective`` (lexicographic names from
    :data:`truckdrone.routing.problem.OBJECTIVES`) and ``energy_cost_per_kwh``
    (δ of ``energy-cost`` [$/kWh]) may be set before :meth:`data`.
    """

    def __init__(self, coordinates: str = "xy", name: str = "model"):
        if coordinates not in ("xy", "latlon"):
            raise InputError(f"coordinates: expected 'xy' or 'latlon', got {coordinates!r}")
        self.coordinates = coordinates
        self.name = name
        self.rules = Rules()
        self.horizon_s = math.inf
        self.objective: tuple[str, ...] = ("makespan",)
        self.energy_cost_per_kwh = ENERGY_COST_PER_KWH      # δ of the energy-cost objective [$/kWh]
        self._depot: tuple[float, float] | None = None
        self._customers: list[_Customer] = []
        self._truck: dict | None = None
        self._fleet: list[_Fleet] = []

    # --- nodes ---------------------------------------------------------------------------------------
    def add_depot(self, x: float, y: float) -> int:
        """The depot at (x, y) [m] or (lat, lon) [deg]; returns its node, 0."""
        if self._depot is not None:
            raise InputError("add_depot: the model has a depot already")
        self._depot = self._position("depot", x, y)
        return 0

    def _position(self, name: str, x, y) -> tuple[float, float]:
        """``(x, y)`` as finite numbers; with ``"latlon"`` coordinates a latitude and longitude on the globe."""
        point = (_num(f"{name} x", x), _num(f"{name} y", y))
        wrong = latlon_error(*point) if self.coordinates == "latlon" else None
        if wrong:
            raise InputError(f"{name} {'xy'[wrong[0]]}: {wrong[1]}")
        return point

    def add_customer(self, x: float, y: float, parcel_kg: float = 0.0, truck_service_s: float = 0.0,
                     drone_service_s: float | None = None, drone_eligible: bool = True,
                     ready_s: float = 0.0, due_s: float = math.inf) -> int:
        """A customer; returns its node 1, 2, ….

        Parameters
        ----------
        x, y : float
            Position [m] or (lat, lon) [deg].
        parcel_kg : float
            Parcel mass [kg].
        truck_service_s : float
            Service time when the truck serves it [s].
        drone_service_s : float, optional
            Service time when a based drone serves it [s] (default: the drone type's).
        drone_eligible : bool
            Whether a drone may serve it.
        ready_s, due_s : float
            Time window of the start of service by a based drone [s].
        """
        k = len(self._customers) + 1
        self._customers.append(_Customer(*self._position(f"customer {k}", x, y),
                                         _num(f"customer {k} parcel_kg", parcel_kg, low=0.0),
                                         _num(f"customer {k} truck_service_s", truck_service_s, low=0.0),
                                         None if drone_service_s is None else
                                         _num(f"customer {k} drone_service_s", drone_service_s, low=0.0),
                                         bool(drone_eligible), _num(f"customer {k} ready_s", ready_s, low=0.0),
                                         float(due_s)))
        return k

    # --- vehicles ------------------------------------------------------------------------------------
    def add_truck(self, speed_m_s: float | None = None, metric: str = "euclidean", times_s=None) -> None:
        """The truck: at ``speed_m_s`` [m/s] under ``metric``, or along ``times_s``.

        ``times_s`` is a travel-time matrix [s] over the depot and the customers
        in the order they were added (the end depot is added for you).
        """
        if self._truck is not None:
            raise InputError("add_truck: the model has a truck already (one truck at most)")
        if (speed_m_s is None) == (times_s is None):
            raise InputError("add_truck: give speed_m_s or times_s")
        if metric not in METRICS:
            raise InputError(f"add_truck: metric must be one of {', '.join(METRICS)}, got {metric!r}")
        if metric != "euclidean" and self.coordinates == "latlon":
            raise InputError("add_truck: latlon coordinates support only the euclidean (great-circle) metric")
        if speed_m_s is not None:
            _num("truck speed_m_s", speed_m_s, low=0.0, positive=True)
        self._truck = {"speed_m_s": speed_m_s, "metric": metric, "times_s": times_s}

    def add_drone_type(self, drone: str | Drone, energy: str = "mfstsp-nonlinear", count: int = 1,
                       mode: DroneMode = "carried", battery: Battery | None = None,
                       environment: Environment | None = None, name: str | None = None,
                       capacity_kg: float | None = None, launch_time_s: float = 0.0, recovery_time_s: float = 0.0,
                       service_time_s: float = 0.0, turnaround_s: float = 0.0, max_parcels: int | None = None,
                       service_mode: str = "ground", speeds: Speeds | None = None, **energy_params) -> None:
        """``count`` drones of one type.

        Parameters
        ----------
        drone : str or Drone
            A preset name (:func:`truckdrone.energy.preset_names`) or a drone spec.
        energy : str
            Energy model name (:func:`truckdrone.energy.model_names`); extra
            keyword arguments are its parameters (e.g. ``endurance_s`` of ``fixed-time``).
        count : int
            Number of drones.
        mode : {"carried", "based"}
            Launched and recovered by the truck, or flying trips from the depot.
        battery, environment : optional
            Default: the preset's (required with a drone spec, except for limit models).
        capacity_kg : float, optional
            Largest load [kg] (default: the drone's ``max_payload_kg``).
        launch_time_s, recovery_time_s : float
            Launch and recovery at the truck [s] (carried drones).
        service_time_s : float
            Time at a customer [s].
        turnaround_s : float
            Time between two trips at the depot [s] (based drones).
        max_parcels : int, optional
            Most parcels on one flight (default: one for carried drones, no limit for based ones).
        service_mode : {"ground", "hover"}
            How a based drone waits at a customer.
        speeds : Speeds, optional
            Carried drones: bounds [m/s] and policy of each sortie leg's cruise
            speed (``docs/speeds.md``); default: legs at the drone's cruise speed.
        """
        if isinstance(drone, str):
            p = preset(drone)
            spec, env, batt = p.drone, environment or p.environment, battery or p.battery
        elif isinstance(drone, Drone):
            spec, env, batt = drone, environment or Environment(), battery
        else:
            raise InputError(f"add_drone_type: drone must be a preset name or a Drone, got {type(drone).__name__}")
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_DRONES:
            raise InputError(f"add_drone_type: count must be an integer in 1..{MAX_DRONES}, got {count!r} (a plan "
                             f"flies at most one drone per customer, the others stay idle)")
        if mode not in ("carried", "based"):
            raise InputError(f"add_drone_type: mode must be 'carried' or 'based', got {mode!r}")
        times = {"capacity_kg": spec.max_payload_kg if capacity_kg is None else capacity_kg,
                 "launch_time_s": launch_time_s, "recovery_time_s": recovery_time_s,
                 "service_time_s": service_time_s, "turnaround_s": turnaround_s,
                 "max_parcels": max_parcels or (1 if mode == "carried" else 1_000_000), "service_mode": service_mode,
                 "speeds": speeds}
        label = name or f"{spec.name}-{len(self._fleet) + 1}"
        self._fleet.append(_Fleet(label, spec, env, batt, energy, dict(energy_params), count, mode, times))

    # --- the problem ---------------------------------------------------------------------------------
    def data(self) -> Problem:
        """The :class:`~truckdrone.routing.problem.Problem` built so far."""
        if self._depot is None:
            raise InputError("the model has no depot (add_depot)")
        if not self._customers:
            raise InputError("the model has no customer (add_customer)")
        if not self._fleet and self._truck is None:
            raise InputError("the model has no vehicle (add_truck, add_drone_type)")
        pts = np.array([self._depot] + [(c.x, c.y) for c in self._customers])
        n = len(pts)
        truck = None
        if self._truck is not None:
            if self._truck["times_s"] is not None:
                tau = np.asarray(self._truck["times_s"], dtype=float)
                if tau.shape != (n, n):
                    raise SpecError("times_s", f"must be a {n}x{n} matrix over the depot and the customers, got {tau.shape}")
            else:
                tau = truck_times_s(pts, self._truck["speed_m_s"], self._truck["metric"], self.coordinates)
            truck = with_end_depot(tau)
        uavs, next_id = [], 1
        for f in self._fleet:
            model = get_model(f.energy, f.drone, f.environment, **f.energy_params)
            legs = [with_end_depot(m) for m in drone_legs(pts, f.drone, self.coordinates)]
            dtype = DroneType(f.name, model, f.battery, takeoff_s=legs[0], cruise_s=legs[1], landing_s=legs[2],
                              distance_m=legs[3], mode=f.mode, **f.times)
            for _ in range(f.count):
                uavs.append(Uav(next_id, dtype))
                next_id += 1
        cust = self._customers
        vec = lambda values, end: np.array([end, *values, end], dtype=float)   # noqa: E731
        drone_service = None
        if any(c.drone_service_s is not None for c in cust):
            default = {f.times["service_time_s"] for f in self._fleet if f.mode == "based"}
            fallback = default.pop() if len(default) == 1 else 0.0
            drone_service = vec([fallback if c.drone_service_s is None else c.drone_service_s for c in cust], 0.0)
        windows = any(c.ready_s > 0 or math.isfinite(c.due_s) for c in cust)
        return Problem(name=self.name, truck_time_s=truck, parcel_kg=vec([c.parcel_kg for c in cust], 0.0),
                       truck_service_s=vec([c.truck_service_s for c in cust], 0.0),
                       drone_eligible=np.array([False, *[c.drone_eligible for c in cust], False]),
                       uavs=tuple(uavs), rules=self.rules, coordinates=np.vstack([pts, pts[:1]]),
                       coordinate_system=self.coordinates,
                       truck_distance_m=None if truck is None or self._truck["times_s"] is not None else
                       with_end_depot(distance_m(pts, self.coordinates, self._truck["metric"])),
                       drone_service_s=drone_service,
                       ready_s=vec([c.ready_s for c in cust], 0.0) if windows else None,
                       due_s=vec([c.due_s for c in cust], math.inf) if windows else None,
                       horizon_s=self.horizon_s, objective=self.objective,
                       energy_cost_per_kwh=self.energy_cost_per_kwh)

    def solve(self, stop: StoppingCriterion | None = None, seed: int = 0, method: str = "heuristic") -> Result:
        """:func:`truckdrone.routing.solve.solve` on :meth:`data`."""
        return solve(self.data(), stop=stop, method=method, seed=seed)


def _num(name: str, value, low: float | None = None, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or not math.isfinite(value):
        raise InputError(f"{name}: expected a finite number, got {value!r}")
    if low is not None and (value < low or (positive and value <= low)):
        raise InputError(f"{name}: expected a {'positive' if positive else 'non-negative'} number, got {value!r}")
    return float(value)
