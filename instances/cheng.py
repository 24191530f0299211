"""Cheng, Adulyasak & Rousseau (2020) drone routing "Set A" instances as multi-trip problems.

C. Cheng, Y. Adulyasak and L.-M. Rousseau, *Drone routing with energy
function: formulation and exact algorithm*, Transportation Research Part B
139 (2020) 364–387.  File format (``docs/formats.md`` §"Multi-trip"):
``CustNum n``, ``DroneNum K``, a ``#`` header, then ``node x y demand_kg
ready due`` for nodes 0 (depot, its due time the horizon), 1..n, n + 1 (the
depot again).

Their arc energy is P(q)·t with P(q) = k (W + m + q)^{3/2}, the hover-power
model ``rh`` of Dorling et al. (2017) (:class:`energy.models.dorling.RotorcraftHover`).
The paper's parameter table is not in the data; the values assumed here
(all keyword arguments of :func:`read_cheng`, documented in
``docs/formats.md``) are:

* frame W = 1.5 kg, battery m = 1.5 kg, h = 6 rotors of disc area
  ζ = 0.0064 m² each, air density ρ = 1.204 kg/m³, g = 9.81 m/s², η = 1;
* battery 0.27 kWh (972 kJ), all of it usable;
* payload capacity 2.0 kg per trip, no limit on parcels per trip;
* the time of an arc equals the Euclidean distance between its nodes in
  seconds (coordinates read as units of 10 m flown at 10 m/s); no climb or
  descent (cruise altitude 0: the arc energy is P(q) × arc time, as in the paper);
* no service time, no turnaround between trips; an early drone lands and
  waits for the window at no energy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.views import problem_of
from truckdrone.energy import Battery, Drone, Environment, get_model
from truckdrone.instances.errors import FormatError, parse_number
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem

COLUMNS = ["node", "x", "y", "demand", "ready", "due"]


def read_cheng(path, frame_kg: float = 1.5, battery_kg: float = 1.5, n_rotors: int = 6, rotor_area_m2: float = 0.0064,
               air_density_kg_m3: float = 1.204, battery_wh: float = 270.0, capacity_kg: float = 2.0,
               distance_unit_m: float = 10.0, speed_m_s: float = 10.0, n_drones: int | None = None,
               objective: tuple[str, ...] = ("makespan",), energy: str = "rh") -> MultiTripProblem:
    """Read one ``Set_A*_Cust_<n>_<k>.txt`` file.

    Parameters
    ----------
    path : str or Path
    frame_kg, battery_kg : float
        W and m [kg].
    n_rotors : int
        h.
    rotor_area_m2 : float
        ζ, one rotor's disc [m²].
    air_density_kg_m3 : float
        ρ [kg/m³].
    battery_wh : float
        Battery energy [Wh], all usable.
    capacity_kg : float
        Payload capacity of a trip [kg].
    distance_unit_m : float
        Metres per coordinate unit.
    speed_m_s : float
        Cruise speed [m/s]; with the defaults one coordinate unit takes 1 s.
    n_drones : int, optional
        Fleet size (default the file's ``DroneNum``).
    objective : tuple of str
    energy : str
        Energy model name (default ``rh``, the paper's).
    """
    path = Path(path)
    if not path.is_file():
        raise FormatError(path, "no such file")
    lines = path.read_text().splitlines()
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
    drone = Drone(name="cheng-set-a", body_mass_kg=frame_kg, battery_mass_kg=battery_kg, payload_kg=0.0,
                  max_payload_kg=capacity_kg, n_rotors=n_rotors, rotor_area_m2=rotor_area_m2, efficiency=1.0,
                  cruise_speed_m_s=speed_m_s, cruise_altitude_m=0.0)
    model = get_model(energy, drone, Environment(air_density_kg_m3=air_density_kg_m3, gravity_m_s2=9.81))
    xy = data[:, 1:3] * distance_unit_m
    d = np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])
    zero = np.zeros_like(d)
    cls = DroneClass(name="cheng-set-a", model=model, battery=Battery(capacity_j=battery_wh * 3600.0), count=drones,
                     takeoff_s=zero, cruise_s=d / speed_m_s, landing_s=zero, distance_m=d, capacity_kg=capacity_kg)
    return MultiTripProblem(name=path.stem, parcel_kg=data[:, 3], service_s=np.zeros(n + 1), fleet=(cls,),
                            ready_s=data[:, 4], due_s=np.r_[np.inf, data[1:, 5]], horizon_s=float(data[0, 5]),
                            objective=objective, coordinates=xy,
                            info={"source": "Cheng, Adulyasak & Rousseau (2020), Set A", "energy": energy})


def read_problem(path, n_drones: int | None = None, energy: str = "rh",
                 objective: tuple[str, ...] = ("makespan",)) -> Problem:
    """A Cheng et al. Set A file as a drone-only :class:`Problem` (see :func:`read_cheng` for the parameters)."""
    return problem_of(read_cheng(path, n_drones=n_drones, energy=energy, objective=objective))
