"""When may trip enumeration prune? Monotonicity of trip energy under customer insertion.

Extending a trip 0 → c₁ … c_m → 0 by a customer c (0 → c₁ … c_m → c → 0)
replaces the leg c_m → 0 by c_m → c → 0 and adds c's parcel on every earlier
leg.  Its energy cannot fall if

1. every segment power (climb, cruise, descent, hover at each speed the
   class flies) is non-decreasing in the mass on board over
   [empty, empty + capacity], and non-negative; and
2. each leg-time matrix (climb, cruise, descent) obeys the triangle
   inequality X[a, c] + X[c, b] ≥ X[a, b].

Then an infeasible trip has only infeasible extensions and pruning is exact.
Not every model has property 1: Murray & Raj's nonlinear model at 31.3 m/s
draws *less* cruise power with a 1-lb parcel than empty (``docs/energy-models.md``
§"mfstsp-nonlinear").  For such a class the enumeration prunes on a lower bound instead:
every segment charged at the least power the segment kind draws over the
mass range, which is non-decreasing under insertion by property 2, while
each enumerated trip is still checked with its exact energy.

Limit models (fixed time, fixed range) have no power; their checks are
monotone in duration and distance, which property 2 covers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.energy.models.base import LimitModel
from truckdrone.energy.specs import Battery
from truckdrone.routing.multitrip.problem import DroneClass, MultiTripProblem

MASS_GRID_POINTS = 401
"""Points of the mass grid on which powers are compared."""

LOWER_BOUND_MARGIN = 0.995
"""The grid minimum of a power curve is scaled by this factor so that it stays
below the curve's minimum between grid points (the curves are smooth; 0.5 %
covers any dip between points 1/400 of the mass range apart)."""

NONIDEAL_BUDGET_FACTOR = 1.5
"""A battery that is not the ideal budget is asked about every enumerated trip,
but pruning needs a scalar: trips whose energy (or lower bound) exceeds this
multiple of its nominal ``usable_j`` are pruned."""


@dataclass(frozen=True)
class PruningRule:
    """How trips of one class are pruned.

    Attributes
    ----------
    monotone_power : bool
        Property 1 holds (exact energies are monotone under insertion).
    triangle : bool
        Property 2 holds.
    budget_j : float
        Energy above which a trip and its extensions are pruned [J] (``inf``: none).
    min_power_w : dict
        Least power of each segment kind over the mass range [W] (lower bound).
    exact : bool
        Pruning provably removes only infeasible trips.
    """

    monotone_power: bool
    triangle: bool
    budget_j: float
    min_power_w: dict
    exact: bool


def _triangle_ok(matrix: np.ndarray, tol: float = 1e-7) -> bool:
    x = np.asarray(matrix)
    n = x.shape[0]
    for a in range(n):          # X[a, c] + X[c, b] - X[a, b] over all (c, b) at once
        if np.min(x[a, :, None] + x - x[a, None, :]) < -tol * max(1.0, float(np.max(x))):
            return False
    return True


def _speeds(cls: DroneClass) -> np.ndarray:
    ft = cls.cruise_s
    moving = ft > 0
    if not moving.any():
        return np.array([cls.drone.cruise_speed_m_s])
    speeds = np.unique(np.round(cls.distance_m[moving] / ft[moving], 6))
    if speeds.size > 64:
        speeds = np.linspace(speeds.min(), speeds.max(), 64)
    return speeds


def pruning_rule(problem: MultiTripProblem, class_index: int) -> PruningRule:
    """Analyse class ``class_index`` and choose how its trips are pruned."""
    cls = problem.fleet[class_index]
    triangle = all(_triangle_ok(m) for m in (cls.takeoff_s, cls.cruise_s, cls.landing_s, cls.distance_m,
                                             cls.time_s + problem.service_s[None, :]))
    model = cls.model
    ideal = isinstance(cls.battery, Battery)
    if isinstance(model, LimitModel):
        return PruningRule(True, triangle, np.inf, {}, triangle)
    load_max = min(cls.capacity_kg, float(problem.parcel_kg.sum()))
    mass = model.total_mass_kg(np.linspace(0.0, load_max, MASS_GRID_POINTS))
    wind = model.environment.headwind_m_s
    drone = cls.drone
    curves = {
        "climb": [model.power_w(mass, 0.0, drone.takeoff_speed_m_s)],
        "cruise": [model.power_w(mass, v + wind, 0.0) for v in _speeds(cls)],
        "descent": [model.power_w(mass, 0.0, -drone.landing_speed_m_s)],
        "hover": [model.power_w(mass, 0.0, 0.0)],
    }
    monotone = True
    min_power = {}
    for kind, powers in curves.items():
        arr = np.asarray(powers, dtype=float)
        earlier, later = arr[..., :-1], arr[..., 1:]
        with np.errstate(invalid="ignore"):     # inf (a mass the model cannot fly) after inf is no decrease
            rising = (later >= earlier) | (earlier - later <= 1e-9 * np.abs(later))
        monotone &= bool(np.all(rising) and np.all(arr >= 0))
        min_power[kind] = float(max(arr.min(), 0.0) * LOWER_BOUND_MARGIN)
    budget = cls.battery.usable_j * (1.0 if ideal else NONIDEAL_BUDGET_FACTOR)
    return PruningRule(monotone, triangle, float(budget), min_power, triangle and ideal)


def energy_lower_bound_j(problem: MultiTripProblem, cls: DroneClass, rule: PruningRule, seqs: np.ndarray) -> np.ndarray:
    """Lower bound on the energy of trips ``seqs`` [J] that never falls under insertion."""
    seqs = np.atleast_2d(seqs)
    n = seqs.shape[0]
    depot = np.zeros((n, 1), dtype=np.intp)
    frm, to = np.concatenate([depot, seqs], axis=1), np.concatenate([seqs, depot], axis=1)
    p = rule.min_power_w
    legs = (p["climb"] * cls.takeoff_s[frm, to] + p["cruise"] * cls.cruise_s[frm, to]
            + p["descent"] * cls.landing_s[frm, to]).sum(axis=1)
    if cls.service_mode == "hover":
        legs = legs + p["hover"] * problem.service_s[seqs].sum(axis=1)
    return legs
