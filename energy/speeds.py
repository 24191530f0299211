"""Cruise speed as a decision: energy against time of one leg, for any model with a power curve.

A leg of horizontal length d flown at ground speed v takes t = d / v and
draws d · ε(s) of cruise energy, where s = 1 / v is the *pace* [s/m] and
ε(s) = P(m, v + headwind) · s the energy per metre [J/m] of the model's
power curve P for total mass m.  Spending one more second on the leg changes
its energy by dε/ds (the leg's *marginal power* [W]): negative above the
maximum-range speed, zero at it, positive below.

:class:`SpeedCurve` samples ε on a grid of ground speeds (``step_m_s``,
default 0.01 m/s) between a minimum and a maximum and keeps its lower convex
hull in pace.  Choosing the speeds of several legs to minimise their energy
for a given total time is then exact on that hull: every leg flies at the
hull vertex whose neighbouring slopes bracket one common marginal power λ
(``docs/speeds.md``).  The grid loses at most :meth:`SpeedCurve.grid_loss_j_per_m`
of energy per metre against continuous speeds.

References
----------
Raj, R. and Murray, C. (2020), *The multiple flying sidekicks traveling
salesman problem with variable drone speeds*, Transportation Research Part C
120, 102813 (speeds per leg; maximum-range speed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel

SPEED_STEP_M_S = 0.01
"""Default spacing of the speed grid [m/s]."""


def cruise_power_w(model: EnergyModel, payload_kg, ground_speed_m_s) -> np.ndarray:
    """Power of level flight at ``ground_speed_m_s`` with ``payload_kg`` on board [W] (headwind added)."""
    v = np.asarray(ground_speed_m_s, dtype=float)
    airspeed = v + model.environment.headwind_m_s
    return np.asarray(model.power_w(model.total_mass_kg(payload_kg), airspeed, 0.0), dtype=float)


def _lower_hull(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Indices of the lower convex hull of points sorted by increasing ``x`` (monotone chain)."""
    keep: list[int] = []
    for k in range(len(x)):
        while len(keep) >= 2:
            a, b = keep[-2], keep[-1]
            # drop b if it lies on or above the chord a -> k
            if (y[b] - y[a]) * (x[k] - x[a]) >= (y[k] - y[a]) * (x[b] - x[a]):
                keep.pop()
            else:
                break
        keep.append(k)
    return np.asarray(keep, dtype=int)


@dataclass(frozen=True)
class SpeedCurve:
    """Energy per metre against pace for one payload, on the lower convex hull of a speed grid.

    The grid holds the bounds and the maximum-range speed, so that the speeds
    of the fixed policies are among its points.

    Speeds at which the model draws no finite power (a rotor speed limit)
    are left out; a payload the drone cannot fly at any speed gets one vertex
    of infinite energy per metre.

    Attributes
    ----------
    payload_kg : float
        Payload on board [kg].
    speeds_m_s : ndarray
        Ground speeds of the hull vertices [m/s], from the fastest to the slowest.
    epm_j_per_m : ndarray
        Cruise energy per metre at those speeds [J/m].
    slopes_w : ndarray
        Marginal power between consecutive vertices, dε/ds [W], increasing.
    grid_loss_j_per_m : float
        Largest amount by which energy per metre between two grid speeds lies
        below the chord of the hull [J/m]: what any continuous speed can save
        over the grid.
    """

    payload_kg: float
    speeds_m_s: np.ndarray
    epm_j_per_m: np.ndarray
    slopes_w: np.ndarray
    grid_loss_j_per_m: float

    @classmethod
    def build(cls, model: EnergyModel, payload_kg: float, min_speed_m_s: float, max_speed_m_s: float,
              step_m_s: float = SPEED_STEP_M_S) -> "SpeedCurve":
        """Sample ``model`` at ground speeds ``min_speed_m_s`` … ``max_speed_m_s`` [m/s], every ``step_m_s``."""
        if model.kind == "limit":
            raise SpecError("speed", f"model {model.name!r} has no power curve: speeds cannot be chosen under it")
        if not 0 < min_speed_m_s <= max_speed_m_s < np.inf:
            raise SpecError("speed_range_m_s", f"need 0 < minimum <= maximum < inf, got "
                                               f"({min_speed_m_s!r}, {max_speed_m_s!r})")
        n = max(int(np.ceil((max_speed_m_s - min_speed_m_s) / step_m_s)), 1) + 1
        v = np.linspace(max_speed_m_s, min_speed_m_s, n)
        best = float(max_range_speed_m_s(model, payload_kg, min_speed_m_s, max_speed_m_s))
        if np.isfinite(best):   # the least energy per metre is a vertex: no fixed speed beats the curve
            v = np.unique(np.append(v, best))[::-1]
        epm = cruise_power_w(model, payload_kg, v) / v
        flyable = np.isfinite(epm)
        if not flyable.any():   # e.g. a rotor speed limit below what this payload needs
            return cls(float(payload_kg), np.array([max_speed_m_s]), np.array([np.inf]), np.zeros(0), 0.0)
        v, epm = v[flyable], epm[flyable]
        n = v.size
        pace = 1.0 / v
        hull = _lower_hull(pace, epm)
        mid_v = 2.0 / (pace[:-1] + pace[1:])
        mid_epm = cruise_power_w(model, payload_kg, mid_v) / mid_v
        chord = np.interp(0.5 * (pace[:-1] + pace[1:]), pace[hull], epm[hull])
        gap = chord - mid_epm
        loss = float(max(np.max(gap[np.isfinite(gap)], initial=0.0), 0.0))
        hv, he = v[hull], epm[hull]
        slopes = np.diff(he) / np.diff(1.0 / hv) if len(hull) > 1 else np.zeros(0)
        return cls(float(payload_kg), hv, he, slopes, loss)

    def vertex(self, marginal_w) -> np.ndarray:
        """Index of the hull vertex flown at marginal power ``marginal_w`` [W] (vectorised)."""
        return np.searchsorted(self.slopes_w, np.asarray(marginal_w, dtype=float), side="left")

    def speed_m_s(self, marginal_w) -> np.ndarray:
        """Ground speed that minimises energy at marginal power ``marginal_w`` [W]."""
        return self.speeds_m_s[self.vertex(marginal_w)]

    @property
    def max_range_speed_m_s(self) -> float:
        """The speed of least energy per metre in the curve's range [m/s]."""
        return float(self.speeds_m_s[int(np.argmin(self.epm_j_per_m))])


def max_range_speed_m_s(model: EnergyModel, payload_kg, min_speed_m_s: float, max_speed_m_s: float,
                        tol_m_s: float = 1e-6) -> np.ndarray:
    """Ground speed minimising cruise energy per metre, within [min, max] [m/s].

    A 0.05 m/s scan, then golden-section search around the best grid point to
    ``tol_m_s``; vectorised over ``payload_kg``.  For Murray & Raj's nonlinear
    model this gives the maximum-range speeds of Raj & Murray (2020) before
    their rounding to 0.01 m/s (``docs/speeds.md``).
    """
    payload = np.atleast_1d(np.asarray(payload_kg, dtype=float))
    grid = np.linspace(min_speed_m_s, max_speed_m_s, max(int((max_speed_m_s - min_speed_m_s) / 0.05), 1) + 1)
    epm = cruise_power_w(model, payload[:, None], grid[None, :]) / grid[None, :]
    best = np.argmin(epm, axis=1)
    lo = grid[np.maximum(best - 1, 0)]
    hi = grid[np.minimum(best + 1, len(grid) - 1)]
    ratio = (np.sqrt(5.0) - 1.0) / 2.0

    def f(v):
        return cruise_power_w(model, payload, v) / v

    while np.max(hi - lo) > tol_m_s:
        a = hi - ratio * (hi - lo)
        b = lo + ratio * (hi - lo)
        left = f(a) <= f(b)
        hi = np.where(left, b, hi)
        lo = np.where(left, lo, a)
    out = 0.5 * (lo + hi)
    return out if np.ndim(payload_kg) else out[0]
