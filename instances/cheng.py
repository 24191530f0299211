"""Cheng, Adulyasak & Rousseau (2020) drone routing "Set A" instances as multi-trip problems.

C. Cheng, Y. Adulyasak and L.-M. Rousseau, *Drone routing with energy
function: formulation and exact algorithm*, Transportation Research Part B
139 (2020) 364–387.  File format (``docs/formats.md`` §"Multi-trip"):
``CustNum n``, ``DroneNum K``, a ``#`` header, then ``node x y demand_kg
ready due`` for nodes 0 (depot, its due time the horizon), 1..n, n + 1 (the
depot again).

The reader builds the paper's model by default (``docs/multitrip.md``
§"Cheng et al.'s model"): the drone, battery and air of preset
``cheng-2020`` (W = m = Q = 1.5 kg, h = 6 rotors of 0.0064 m², ρ = 1.204
kg/m³, g = 9.81 m/s², σ = 0.27 kWh), level flight only, an arc's time in s
equal to its Euclidean length in coordinate units (one unit is 10 m flown at
10 m/s), no service time, no turnaround, early drones wait on the ground at
no energy, hard windows on the start of service, the depot's due time as
the horizon, ``DroneNum`` drones, and δ = 360 $/kWh for the ``energy-cost``
objective.  Energy: ``rh``, P(q) = k (W + m + q)^{3/2} with
k = sqrt(g³ / (2 ρ ς h)), or ``linear`` with the paper's α = 0.217 kW/kg and
β = 0.185 kW on the battery and payload mass, P = α (m + q) + β.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from truckdrone.energy import get_model, preset as drone_preset
from truckdrone.energy.errors import FormatError
from truckdrone.instances.fields import parse_number, read_text
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem
from truckdrone.routing.problem import Problem
from truckdrone.routing.views import problem_of

COLUMNS = ["node", "x", "y", "demand", "ready", "due"]

PRESET = "cheng-2020"
"""The drone preset of the paper's Set A (``energy.presets``)."""

LINEAR_ALPHA_W_PER_KG = 217.0
"""α of the paper's linear approximation, per kg of battery and payload [W/kg]."""

LINEAR_BETA_W = 185.0
"""β of the paper's linear approximation [W]."""

ENERGY_COST_PER_KWH = 360.0
"""δ, the paper's battery-related energy cost [$/kWh]."""

DISTANCE_UNIT_M = 10.0
"""Metres per coordinate unit: with the preset's 10 m/s an arc takes its length in units, in s."""


def _model(energy: str, drone, environment):
    if energy == "linear":
        return get_model("linear", drone, environment, beta1_w_per_kg=LINEAR_ALPHA_W_PER_KG, beta0_w=LINEAR_BETA_W)
    return get_model(energy, drone, environment)


def read_cheng(path, n_drones: int | None = None, objective: tuple[str, ...] = ("makespan",), energy: str = "rh",
               preset: str = PRESET, energy_cost_per_kwh: float = ENERGY_COST_PER_KWH,
               distance_unit_m: float = DISTANCE_UNIT_M) -> MultiTripProblem:
    """Read one ``Set_A*_Cust_<n>_<k>.txt`` file under Cheng et al.'s model.

    Parameters
    ----------
    path : str or Path
    n_drones : int, optional
        Fleet size (default the file's ``DroneNum``).
    objective : tuple of str
        Lexicographic objective (:data:`truckdrone.routing.problem.OBJECTIVES`):
        the paper's R is ``travel``, E ``energy-cost``, R + E ``travel+energy-cost``.
    energy : str
        Energy model name: ``rh`` (default, the paper's function), ``linear``
        (the paper's α, β) or any registered model.
    preset : str
        Drone preset: frame, battery mass, payload capacity per trip
        (``max_payload_kg``), rotors, battery, air.
    energy_cost_per_kwh : float
        δ [$/kWh] of the ``energy-cost`` objective.
    distance_unit_m : float
        Metres per coordinate unit.
    """
    path = Path(path)
    lines = read_text(path).splitlines()
    header, rows = {}, []
    for no, raw in enumerate(lines, start=1):
        f = raw.split()
        if not f or f[0].startswith("#"):
            continue
        if f[0] in ("CustNum", "DroneNum"):
            if len(f) != 2:
                raise FormatError(path, f"expected '{f[0]} <integer>'", no, f[0])
            header[f[0]] = parse_number(path, no, f[0], f[1], int)
            continue
        if len(f) != 6:
            raise FormatError(path, f"expected 6 fields ({', '.join(COLUMNS)}), got {len(f)}", no)
        vals = [parse_number(path, no, COLUMNS[0], f[0], int)] + [parse_number(path, no, c, v) for c, v in zip(COLUMNS[1:], f[1:])]
        if vals[0] != len(rows):
            raise FormatError(path, f"nodes must be numbered 0, 1, … in order; expected {len(rows)}, got {vals[0]}", no, "node")
        for c, v in zip(COLUMNS[3:], vals[3:]):
            if v < 0:
                raise FormatError(path, f"negative {c} {v}", no, c)
        if vals[4] > vals[5]:
            raise FormatError(path, f"ready time {vals[4]} after due time {vals[5]}", no, "due")
        rows.append((no, vals))
    for key in ("CustNum", "DroneNum"):
        if key not in header:
            raise FormatError(path, f"missing the {key} line")
    n = header["CustNum"]
    if n < 1 or len(rows) != n + 2:
        raise FormatError(path, f"CustNum {n} needs {n + 2} node rows (depot, customers, end depot), got {len(rows)}")
    data = np.array([v for _, v in rows], dtype=float)
    if not np.allclose(data[0, 1:3], data[-1, 1:3]):
        raise FormatError(path, "the last node must repeat the depot's coordinates", rows[-1][0], "x")
    data = data[:-1]
    drones = header["DroneNum"] if n_drones is None else n_drones
    if drones < 1:
        raise FormatError(path, f"DroneNum must be positive, got {drones}", None, "DroneNum")
    spec = drone_preset(preset)
    drone = spec.drone
    model = _model(energy, drone, spec.environment)
    xy = data[:, 1:3] * distance_unit_m
    d = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
    zero = np.zeros_like(d)
    cls = DroneClass(name=preset, model=model, battery=spec.battery, count=drones,
                     takeoff_s=zero, cruise_s=d / drone.cruise_speed_m_s, landing_s=zero, distance_m=d,
                     capacity_kg=drone.max_payload_kg)
    return MultiTripProblem(name=path.stem, parcel_kg=data[:, 3], service_s=np.zeros(n + 1), fleet=(cls,),
                            ready_s=data[:, 4], due_s=np.r_[np.inf, data[1:, 5]], horizon_s=float(data[0, 5]),
                            objective=objective, coordinates=xy, energy_cost_per_kwh=energy_cost_per_kwh,
                            info={"source": "Cheng, Adulyasak & Rousseau (2020), Set A", "energy": energy,
                                  "preset": preset})


def read_problem(path, n_drones: int | None = None, energy: str = "rh",
                 objective: tuple[str, ...] = ("makespan",)) -> Problem:
    """A Cheng et al. Set A file as a drone-only :class:`Problem` (see :func:`read_cheng` for the model)."""
    return problem_of(read_cheng(path, n_drones=n_drones, energy=energy, objective=objective))
