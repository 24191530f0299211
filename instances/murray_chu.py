"""Murray & Chu (2015) FSTSP instance folders.

C. Murray and A. Chu, *The flying sidekick traveling salesman problem:
optimization of drone-assisted parcel delivery*, Transportation Research
Part C 54 (2015) 86–109.  Format: ``docs/formats.md``
§"Murray & Chu folders"; rules: ``docs/rules.md`` §"Murray & Chu's readings".  A folder holds (comma separated, no header):

* ``nodes.csv`` — rows ``id, x, y, flag`` for nodes 0..c+1; x, y in miles;
  for customers the flag is *isTooHeavy*, for the depot a speed label;
* ``tau.csv`` / ``tauprime.csv`` — (c+2) × (c+2) truck / drone travel times in
  **minutes**, row = from, column = to; row c+1 is all zeros (nothing leaves
  the end depot);
* ``Cprime.csv`` — one line, the customers a drone may serve.

The reader converts every time to seconds.  The drone's leg time τ'(i, j) is
taken whole as its cruise time (no separate take-off or landing), its leg
distance is the Euclidean distance of the coordinates (miles → m).  The drone
has the fixed-time endurance E of the instance runs (20 or 40 min), launch and
recovery take s_L = s_R = 1 min, and nobody spends time at a customer.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from truckdrone.energy import Drone, Environment
from truckdrone.energy.errors import InputError
from truckdrone.instances.csvrows import rows
from truckdrone.energy.errors import FormatError
from truckdrone.instances.fields import parse_number, require_file
from truckdrone.instances.model_spec import make_model
from truckdrone.routing.problem import DroneType, Problem, Rules, Uav

MILE_M = 1609.344
"""One international mile [m]."""

MINUTE_S = 60.0
"""One minute [s]."""

NODE_FIELDS = ["id", "x", "y", "flag"]
FILES = ("nodes.csv", "tau.csv", "tauprime.csv", "Cprime.csv")


def is_problem_folder(path) -> bool:
    """Whether ``path`` looks like a Murray & Chu FSTSP folder."""
    path = Path(path)
    return path.is_dir() and all((path / name).is_file() for name in FILES[:3])


def read_nodes(path) -> tuple[np.ndarray, np.ndarray]:
    """Read ``nodes.csv``: coordinates (n, 2) in miles and the flag column (n,)."""
    path = require_file(Path(path), "nodes.csv")
    xy, flags = [], []
    for line, f in rows(path, comment=""):
        if len(f) != 4:
            raise FormatError(path, f"expected 4 fields ({', '.join(NODE_FIELDS)}), got {len(f)}", line)
        node = parse_number(path, line, "id", f[0], int)
        if node != len(xy):
            message = f"duplicate node id {node}" if 0 <= node < len(xy) else \
                f"node ids must be 0, 1, 2, … in order; expected {len(xy)}, got {node}"
            raise FormatError(path, message, line, "id")
        xy.append((parse_number(path, line, "x", f[1]), parse_number(path, line, "y", f[2])))
        flags.append(parse_number(path, line, "flag", f[3]))
    if len(xy) < 3:
        raise FormatError(path, f"needs the depot, at least one customer and the end depot, got {len(xy)} rows")
    return np.array(xy, dtype=float), np.array(flags, dtype=float)


def read_matrix(path, n: int) -> np.ndarray:
    """Read an n × n matrix of times in minutes (``tau.csv``, ``tauprime.csv``) and return seconds.

    The all-zero row of the end depot c+1 becomes a copy of the depot's row
    (a matrix over 0..c+1 repeats the depot there, see :class:`Problem`).
    """
    path = require_file(Path(path), Path(path).name)
    out = []
    for line, f in rows(path, comment=""):
        if len(f) != n:
            raise FormatError(path, f"expected {n} fields (one per node of nodes.csv), got {len(f)}", line)
        row = len(out)
        if row >= n:
            raise FormatError(path, f"more than {n} rows (one per node of nodes.csv)", line)
        values = [parse_number(path, line, f"column {j}", text) for j, text in enumerate(f)]
        for j, v in enumerate(values):
            if v < 0:
                raise FormatError(path, f"time from node {row} to node {j} must be finite and non-negative, got {v}",
                                  line, f"column {j}")
        out.append(values)
    if len(out) != n:
        raise FormatError(path, f"expected {n} rows (one per node of nodes.csv), got {len(out)}")
    tau = np.array(out, dtype=float) * MINUTE_S
    end = n - 1
    if not tau[end].any():
        tau[end] = tau[0]
        tau[end, end] = tau[end, 0] = 0.0
    return tau


def read_cprime(path, n_customers: int) -> np.ndarray:
    """Read ``Cprime.csv``: the drone-eligible customers as a mask over nodes 0..c+1."""
    path = require_file(Path(path), "Cprime.csv")
    eligible = np.zeros(n_customers + 2, dtype=bool)
    for line, f in rows(path, comment=""):
        for k, text in enumerate(f):
            j = parse_number(path, line, f"entry {k + 1}", text, int)
            if not 1 <= j <= n_customers:
                raise FormatError(path, f"{j} is not a customer (1..{n_customers})", line, f"entry {k + 1}")
            eligible[j] = True
    return eligible


def fixed_time_model(drone: Drone, endurance_min: float, energy: str, energy_params: dict | None):
    """The drone's energy model: ``fixed-time`` with E = ``endurance_min`` minutes unless told otherwise."""
    params = dict(energy_params or {})
    if energy == "fixed-time":
        if not (isinstance(endurance_min, (int, float)) and endurance_min > 0):
            raise InputError(f"endurance: must be a positive number of minutes, got {endurance_min!r}")
        params.setdefault("endurance_s", float(endurance_min) * MINUTE_S)
    return make_model(energy, drone, Environment(), params)


def read_problem(folder, endurance_min: float = 20.0, rules: str = "mc", energy: str = "fixed-time",
                 energy_params: dict | None = None, launch_time_s: float = 60.0,
                 recovery_time_s: float = 60.0) -> Problem:
    """Read a Murray & Chu FSTSP folder as a one-drone :class:`Problem` (times in s).

    Parameters
    ----------
    folder : str or Path
        Folder with ``nodes.csv``, ``tau.csv``, ``tauprime.csv`` and ``Cprime.csv``.
    endurance_min : float
        Drone endurance E [min] of the ``fixed-time`` model (the literature
        runs use 20 and 40).
    rules : {"mc", "fm", "po"}
        Reading of the timing rules (:meth:`Rules.murray_chu`).
    energy : str
        Energy model name; the drone has no physical data, so only the limit
        models (``fixed-time``, ``fixed-range``, ``unlimited``) are meaningful.
    energy_params : dict, optional
        Parameters of that model (e.g. ``{"range_m": 16000}`` for ``fixed-range``).
    launch_time_s, recovery_time_s : float
        s_L and s_R [s]; 1 min each in Murray & Chu.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise FormatError(folder, "not a Murray & Chu FSTSP folder")
    rule_set = Rules.murray_chu(rules)
    xy_mi, _ = read_nodes(folder / "nodes.csv")
    n = xy_mi.shape[0]
    tau = read_matrix(folder / "tau.csv", n)
    tau_drone = read_matrix(folder / "tauprime.csv", n)
    eligible = read_cprime(folder / "Cprime.csv", n - 2)
    xy_m = xy_mi * MILE_M
    dist = np.hypot(xy_m[:, None, 0] - xy_m[None, :, 0], xy_m[:, None, 1] - xy_m[None, :, 1])
    dist = np.where(tau_drone > 0, dist, 0.0)
    moving = (tau_drone > 0) & (dist > 0)
    speed = float(np.median(dist[moving] / tau_drone[moving])) if moving.any() else 1.0
    drone = Drone(name=f"murray-chu-{folder.name}", body_mass_kg=1.0, cruise_speed_m_s=speed,
                  cruise_altitude_m=0.0)
    model = fixed_time_model(drone, endurance_min, energy, energy_params)
    zeros = np.zeros_like(tau_drone)
    dtype = DroneType(name="uav", model=model, battery=None, capacity_kg=math.inf,
                      launch_time_s=float(launch_time_s), recovery_time_s=float(recovery_time_s),
                      service_time_s=0.0, takeoff_s=zeros, cruise_s=tau_drone, landing_s=zeros.copy(),
                      distance_m=dist)
    return Problem(name=folder.name, truck_time_s=tau, parcel_kg=np.zeros(n), truck_service_s=np.zeros(n),
                   drone_eligible=eligible, uavs=(Uav(1, dtype),), rules=rule_set, coordinates=xy_m,
                   coordinate_system="xy")
