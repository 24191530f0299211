"""The table T[w, d, v, SoC] of Baek et al. (2018, §4.2.3, Fig. 7): SoC drop of a delivery task.

For every payload w, distance d, cruise speed v and starting SoC on a grid,
the table stores ΔSoC of one delivery task (eq. 8: out loaded, back empty)
run through a battery from a rested state, or ``inf`` where the battery
reaches cut-off during the task.  Queries interpolate linearly in w, d and
SoC (exact at grid nodes), so a sequence or an order search costs a few array
look-ups instead of a battery simulation.  The whole table is built in one
vectorised battery call.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.soc import soc_battery

PAPER_SPEEDS_M_S = np.arange(1.0, 11.0 + 1e-9, 1.0)
"""Cruise speeds of Baek et al.'s table: 1–11 m/s, step 1 m/s (§4.2.3)."""

DEFAULT_SOC_GRID = np.linspace(0.0, 1.0, 101)
"""Starting SoC grid of 1 % steps (Baek et al. use 10 levels; order ranks were stable from 51 points)."""


def task_profile(model, payload_kg, distance_m, speed_m_s, altitude_m: float | None = None,
                 vertical_speed_m_s: float | None = None):
    """Six constant-power legs of one delivery task (Baek et al. 2018, eq. 8).

    Climb, cruise and descend with the payload, then climb, cruise back and
    descend empty; no hover or dwell at the customer.

    Parameters
    ----------
    model : EnergyModel
        Supplies ``power_w``; the drone supplies the defaults below.
    payload_kg, distance_m, speed_m_s : array_like
        Payload [kg], one-way distance [m] and cruise ground speed [m/s],
        broadcast together.
    altitude_m : float, optional
        Cruise altitude h [m] (default: the drone's; Baek et al.: 40 m).
    vertical_speed_m_s : float, optional
        Climb and descent speed v_v [m/s] (default: the drone's take-off
        speed; Baek et al.: 3 m/s).

    Returns
    -------
    powers_w, durations_s : ndarray, shape (..., 6)
    """
    drone = model.drone
    h = drone.cruise_altitude_m if altitude_m is None else altitude_m
    vv = drone.takeoff_speed_m_s if vertical_speed_m_s is None else vertical_speed_m_s
    w, d, v = np.broadcast_arrays(np.asarray(payload_kg, float), np.asarray(distance_m, float),
                                  np.asarray(speed_m_s, float))
    loaded, empty = model.total_mass_kg(w), model.total_mass_kg(np.zeros_like(w))
    airspeed = v + model.environment.headwind_m_s
    up = lambda m: model.power_w(m, 0.0, vv)          # noqa: E731  (eq. 5: same for ±v_v)
    down = lambda m: model.power_w(m, 0.0, -vv)       # noqa: E731
    powers = np.stack([up(loaded), model.power_w(loaded, airspeed, 0.0), down(loaded),
                       up(empty), model.power_w(empty, airspeed, 0.0), down(empty)], axis=-1)
    t_vert = np.full_like(d, h / vv)
    cruise = d / v
    durations = np.stack([t_vert, cruise, t_vert, t_vert, cruise, t_vert], axis=-1)
    return powers, durations


def _axis_weights(grid: np.ndarray, x: np.ndarray, name: str):
    """Lower node index and weight of the upper node for linear interpolation on ``grid``."""
    if grid.size == 1:
        if np.any(np.abs(x - grid[0]) > 1e-9 * max(1.0, abs(grid[0]))):
            raise SpecError(name, f"table holds only {grid[0]:g}")
        return np.zeros(x.shape, int), np.zeros(x.shape)
    lo, hi = grid[0], grid[-1]
    tol = 1e-9 * max(1.0, abs(hi))
    if np.any((x < lo - tol) | (x > hi + tol)):
        raise SpecError(name, f"outside the table's range [{lo:g}, {hi:g}]")
    i = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
    t = np.clip((x - grid[i]) / (grid[i + 1] - grid[i]), 0.0, 1.0)
    return i, t


@dataclass(frozen=True)
class SocTable:
    """ΔSoC of a delivery task on a (payload, distance, speed, SoC) grid.

    Build it with :meth:`build`.

    Attributes
    ----------
    payloads_kg, distances_m, speeds_m_s, soc_grid : ndarray
        The axes (increasing).
    delta_soc : ndarray, shape (W, D, V, S)
        SoC drop; ``inf`` where the battery reaches cut-off during the task.
    energy_wh : ndarray, shape (W, D, V)
        Drone-side energy of the task [Wh] (``inf`` beyond the speed limit).
    """

    payloads_kg: np.ndarray
    distances_m: np.ndarray
    speeds_m_s: np.ndarray
    soc_grid: np.ndarray
    delta_soc: np.ndarray
    energy_wh: np.ndarray

    @classmethod
    def build(cls, model, battery, payloads_kg, distances_m, speeds_m_s=PAPER_SPEEDS_M_S,
              soc_grid=DEFAULT_SOC_GRID, altitude_m: float | None = None,
              vertical_speed_m_s: float | None = None) -> "SocTable":
        """Run every (w, d, v, SoC) through ``battery`` in one vectorised call.

        Parameters
        ----------
        model : EnergyModel
        battery : LipoBattery or Battery
            A battery with a SoC (:func:`energy.soc.soc_battery`).
        payloads_kg, distances_m, speeds_m_s, soc_grid : array_like
            Grid axes; sorted and deduplicated here.
        altitude_m, vertical_speed_m_s : float, optional
            See :func:`task_profile`.
        """
        axes = [np.unique(np.asarray(a, dtype=float)) for a in (payloads_kg, distances_m, speeds_m_s, soc_grid)]
        for name, axis in zip(("payloads_kg", "distances_m", "speeds_m_s", "soc_grid"), axes):
            if axis.size == 0:
                raise SpecError(name, "needs at least one value")
        w, d, v, s = axes
        if np.any(d <= 0) or np.any(v <= 0) or np.any(w < 0):
            raise SpecError("grid", "payloads must be >= 0, distances and speeds > 0")
        if s[0] < 0 or s[-1] > 1:
            raise SpecError("soc_grid", "SoC values must lie in [0, 1]")
        powers, durations = task_profile(model, w[:, None, None], d[None, :, None], v[None, None, :],
                                         altitude_m, vertical_speed_m_s)
        energy_wh = np.sum(powers * durations, axis=-1) / 3600.0
        flyable = np.all(np.isfinite(powers), axis=-1)
        safe_p = np.where(flyable[..., None], powers, 0.0)
        run = soc_battery(battery).discharge(safe_p[..., None, :], durations[..., None, :], soc=s)
        delta = np.where(run.feasible & flyable[..., None], s - run.soc, np.inf)
        return cls(w, d, v, s, delta, np.where(flyable, energy_wh, np.inf))

    def lookup(self, payload_kg, distance_m, soc) -> np.ndarray:
        """ΔSoC for every table speed, shape ``(..., V)``; ``inf`` where infeasible.

        Multilinear in payload, distance and SoC; an infeasible neighbour with
        a non-zero weight makes the result infeasible (conservative).
        """
        w, d, s = np.broadcast_arrays(np.asarray(payload_kg, float), np.asarray(distance_m, float),
                                      np.asarray(soc, float))
        iw, tw = _axis_weights(self.payloads_kg, w, "payload_kg")
        idd, td = _axis_weights(self.distances_m, d, "distance_m")
        i_s, ts = _axis_weights(self.soc_grid, np.clip(s, self.soc_grid[0], self.soc_grid[-1]), "soc")
        out = np.zeros(w.shape + (self.speeds_m_s.size,))
        for cw in (0, 1):
            for cd in (0, 1):
                for cs in (0, 1):
                    weight = (tw if cw else 1 - tw) * (td if cd else 1 - td) * (ts if cs else 1 - ts)
                    wi = np.minimum(iw + cw, self.payloads_kg.size - 1)
                    di = np.minimum(idd + cd, self.distances_m.size - 1)
                    si = np.minimum(i_s + cs, self.soc_grid.size - 1)
                    corner = self.delta_soc[wi, di, :, si]
                    with np.errstate(invalid="ignore"):
                        out += np.where(weight[..., None] > 0, weight[..., None] * corner, 0.0)
        return out
