"""Raj & Murray (2020) mFSTSP-VDS problem folders: Murray & Raj folders whose UAV speeds are decisions.

The folder layout and files are those of :mod:`instances.mfstsp`
(``docs/formats.md`` §"mFSTSP-VDS folders and solution files"); only the
meaning of the vehicle file's ``cruiseSpeed`` changes: it is the UAV's
*maximum* cruise speed.  Each sortie leg is flown at one cruise speed between
a lower bound and that maximum, set by a speed policy
(:data:`routing.problem.SPEED_POLICIES`).  The tabulated cruise times of the
drone type stay at the maximum speed.  The format is never detected: the
folders look exactly like mFSTSP folders, so it is always asked for.
"""

from __future__ import annotations

from dataclasses import replace

from truckdrone.energy.errors import InputError
from truckdrone.instances import mfstsp
from truckdrone.routing.problem import Problem, Speeds, Uav

MIN_SPEED_M_S = 1.0
"""Default lower bound of every leg's cruise speed [m/s]: the data sets state none (only 0 < q <= vmax)."""


def read_problem(folder, vehicles=101, n_uavs: int = 1, speeds: str = "maximum",
                 min_speed_m_s: float = MIN_SPEED_M_S, energy: str = "mfstsp-nonlinear", battery=None) -> Problem:
    """Read a Raj & Murray mFSTSP-VDS problem folder as a :class:`Problem` whose UAVs choose their speeds.

    Parameters
    ----------
    folder : str or Path
        Folder with ``tbl_locations.csv`` and ``tbl_truck_travel_data_PG.csv``.
    vehicles : int or path
        Vehicle file id (101–104: maximum speeds 10, 20, 30, 40 m/s in their
        data) or a path.
    n_uavs : int
        Number of UAVs (the first ``n_uavs`` UAV rows).
    speeds : {"maximum", "maximum-range", "variable", "endurance"}
        Speed policy of every sortie leg.
    min_speed_m_s : float
        Slowest cruise speed a leg may be flown at [m/s], at most the maximum.
    energy : str
        Energy model (default Murray & Raj's nonlinear model, the one of the
        data set); a model without a power curve allows only ``maximum``.
    battery : BatteryModel, optional
        Replaces the ideal battery of ``batteryPower`` J.
    """
    problem = mfstsp.read_problem(folder, vehicles, n_uavs, energy, battery=battery)
    dtype = problem.uavs[0].type
    if isinstance(min_speed_m_s, bool) or not isinstance(min_speed_m_s, (int, float)):
        raise InputError(f"min_speed_m_s: must be a speed in m/s, got {min_speed_m_s!r}")
    bounds = Speeds(min_speed_m_s, dtype.model.drone.cruise_speed_m_s, speeds)
    vds = replace(dtype, speeds=bounds)
    return problem.with_uavs(Uav(u.id, vds) for u in problem.uavs)
