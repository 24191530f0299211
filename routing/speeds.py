"""Cruise speeds of sorties: the policy's fixed speeds, and the time-energy frontier of chosen ones.

For a drone type with :class:`routing.problem.Speeds`, each leg of a sortie
is flown at one cruise ground speed within the type's bounds.  Under the
policies ``maximum`` and ``maximum-range`` the speeds are fixed by the leg's
payload (:func:`policy_speeds`).  Under ``variable`` and ``endurance`` they are
decisions; :class:`SortieSpeeds` reduces them, for every sortie, to two
numbers the timing of the truck and drones needs (``docs/speeds.md``):

* ``flight_s`` – the shortest take-off-to-touchdown time the battery allows
  (the legs as fast as the energy budget lets them be), and
* ``window_s`` – the longest take-off-to-touchdown window the battery allows
  (the legs at the marginal power of hovering, the rest hovered).

A touchdown window W is feasible at some speeds exactly when
``flight_s <= W <= window_s``; :meth:`SortieSpeeds.choose` then picks the
speeds for W: least energy (``variable``) or slowest flight (``endurance``).
Both are exact on the convex hull of the speed grid of
:class:`truckdrone.energy.speeds.SpeedCurve`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Sequence

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.profile import SegmentKind as K
from truckdrone.energy.specs import segment_energy_j
from truckdrone.energy.speeds import SpeedCurve, max_range_speed_m_s
from truckdrone.routing.problem import DroneType, Problem
from truckdrone.routing.sorties import leg_payloads, route_flight_profile

@lru_cache(maxsize=4096)
def _curve(model: EnergyModel, payload_kg: float, low: float, high: float) -> SpeedCurve:
    return SpeedCurve.build(model, payload_kg, low, high)


@lru_cache(maxsize=4096)
def _max_range(model: EnergyModel, payload_kg: float, low: float, high: float) -> float:
    return float(max_range_speed_m_s(model, payload_kg, low, high))


def _payload_keys(payloads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distinct payloads (rounded to 1 µg) and each leg's index among them."""
    keys, inverse = np.unique(np.round(payloads, 9), return_inverse=True)
    return keys, inverse.reshape(payloads.shape)


def policy_speeds(problem: Problem, dtype: DroneType, stops: Sequence) -> np.ndarray | None:
    """Cruise speed of every leg [m/s], shape (N, legs), under a fixed policy; None under a chosen one.

    ``maximum``: the type's maximum speed; ``maximum-range``: the speed of least
    energy per metre for the leg's payload, within the bounds.
    """
    return leg_speeds(dtype, leg_payloads(problem, stops))


def leg_speeds(dtype: DroneType, payloads_kg: np.ndarray) -> np.ndarray | None:
    """Cruise speed [m/s] of legs carrying ``payloads_kg`` under the type's fixed policy; None under a
    chosen one (:func:`policy_speeds`)."""
    sp = dtype.speeds
    if sp is None or sp.policy in ("variable", "endurance"):
        return None
    payloads = np.asarray(payloads_kg, dtype=float)
    if sp.policy == "maximum":
        return np.full(payloads.shape, sp.max_m_s)
    keys, idx = _payload_keys(payloads)
    best = np.array([_max_range(dtype.model, float(m), sp.min_m_s, sp.max_m_s) for m in keys])
    return best[idx]


class SortieSpeeds:
    """Time-energy frontier of a batch of sorties whose leg speeds are decisions.

    Parameters
    ----------
    problem : Problem
    dtype : DroneType
        A type with :attr:`DroneType.speeds`, a model with a power curve and a battery.
    stops : sequence of int arrays, each of shape (N,)
        (launch, customers…, recovery) of N sorties.

    Attributes
    ----------
    flight_s : ndarray (N,)
        Shortest take-off-to-touchdown time the battery allows [s]; ``inf`` if none.
    window_s : ndarray (N,)
        Longest take-off-to-touchdown window the battery allows [s]; ``-inf`` if none.
    relaxed : bool
        Instead, bounds over all continuous speeds: the battery grows by the
        most continuous speeds can save over the grid (:meth:`grid_loss_j`)
        and each leg may mix the two hull vertices around its marginal power,
        so that ``flight_s`` is at most and ``window_s`` at least what any
        speeds achieve (used for the proof of :func:`routing.fstsp.exact.solve_exact`).
    """

    def __init__(self, problem: Problem, dtype: DroneType, stops: Sequence, relaxed: bool = False):
        sp = dtype.speeds
        if sp is None:
            raise SpecError("speeds", f"drone type {dtype.name!r} has no speed bounds")
        if problem.rules.endurance_window != "takeoff_to_touchdown":
            raise SpecError("speeds", "chosen speeds need the endurance rule takeoff_to_touchdown "
                                      f"(rules {problem.rules.name!r} use {problem.rules.endurance_window})")
        self.dtype = dtype
        self.stops = [np.atleast_1d(np.asarray(s, dtype=int)) for s in stops]
        model = dtype.model
        payloads = leg_payloads(problem, self.stops)
        n, legs = payloads.shape
        self.distance_m = np.stack([dtype.distance_m[self.stops[a], self.stops[a + 1]] for a in range(legs)], axis=-1)
        profile = route_flight_profile(problem, dtype, self.stops, np.full(payloads.shape, sp.max_m_s))
        fixed = profile.kind != K.CRUISE
        self.fixed_s = np.where(fixed, profile.duration_s, 0.0).sum(axis=-1)
        power = model.segment_power_w(profile)
        self.fixed_j = np.where(fixed, segment_energy_j(power, profile.duration_s), 0.0).sum(axis=-1)
        self.hover_w = np.broadcast_to(model.hover_power_w(profile.final_payload_kg), (n,)).astype(float)
        keys, idx = _payload_keys(payloads)
        curves = [_curve(model, float(m), sp.min_m_s, sp.max_m_s) for m in keys]
        self.curves = curves
        self.curve_index = idx
        # one sorted array of every curve's slopes, curve c shifted by c * span
        slopes = [c.slopes_w for c in curves]
        top = max([float(np.max(np.abs(s))) for s in slopes if s.size] + [float(np.max(np.abs(self.hover_w), initial=0.0)), 1.0])
        self._span = 8.0 * top
        self._clip = 2.0 * top
        self._shifted = np.concatenate([s + k * self._span for k, s in enumerate(slopes)])
        self._slope_start = np.cumsum([0] + [s.size for s in slopes])[:-1]
        self._vertex_start = np.cumsum([0] + [c.speeds_m_s.size for c in curves])[:-1]
        self._speeds = np.concatenate([c.speeds_m_s for c in curves])
        self._epm = np.concatenate([c.epm_j_per_m for c in curves])
        # every marginal power at which some leg changes its vertex, bracketed by all-fastest and all-slowest
        self._marginals = np.unique(np.concatenate(slopes + [np.array([-self._clip, self._clip])]))
        self.relaxed = relaxed
        self.budget_j = np.full(n, float(dtype.battery.usable_j)) + (self.grid_loss_j() if relaxed else 0.0)
        self.flight_s, self.window_s, self._fast, self._slow = self._frontier()

    def grid_loss_j(self) -> np.ndarray:
        """Energy continuous speeds could save over the grid on each sortie, at most [J]."""
        loss = np.array([c.grid_loss_j_per_m for c in self.curves])[self.curve_index]
        return (loss * self.distance_m).sum(axis=-1)

    # --- the frontier -------------------------------------------------------------------------------
    def _vertices(self, marginal_w: np.ndarray, rows=slice(None)) -> np.ndarray:
        """Global vertex index of every leg at each sortie's marginal power (N,) -> (N, legs)."""
        cidx = self.curve_index[rows]
        lam = np.clip(np.asarray(marginal_w, dtype=float), -self._clip, self._clip)
        lam = np.broadcast_to(lam[..., None], cidx.shape)
        local = np.searchsorted(self._shifted, lam + cidx * self._span, side="left") - self._slope_start[cidx]
        return self._vertex_start[cidx] + local

    def _at(self, marginal_w: np.ndarray, rows=slice(None)) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cruise time [s], flight energy [J] and speeds [m/s] of the sorties ``rows`` at marginal powers."""
        g = self._vertices(marginal_w, rows)
        v = self._speeds[g]
        d = self.distance_m[rows]
        cruise = np.where(d > 0, d / v, 0.0).sum(axis=-1)
        energy = self.fixed_j[rows] + np.where(d > 0, d * self._epm[g], 0.0).sum(axis=-1)
        return cruise, energy, v

    def _first_inside(self, rows: np.ndarray, lo: np.ndarray, hi: np.ndarray, rising: bool) -> np.ndarray:
        """Binary search over the breakpoints ``self._marginals``: the index where the energy crosses the budget.

        ``rising``: the energy rises from ``lo`` (within the budget) to ``hi``
        (not): the last index within it.  Else it falls from ``lo`` (not) to
        ``hi`` (within): the first index within it.  Between two breakpoints
        every leg keeps its hull vertex, so the search is exact.
        """
        budget = self.budget_j[rows]
        lo, hi = lo.copy(), hi.copy()
        for _ in range(int(np.ceil(np.log2(max(self._marginals.size, 2)))) + 1):
            open_ = hi - lo > 1
            if not open_.any():
                break
            mid = (lo + hi) // 2
            inside = self._at(self._marginals[mid], rows)[1] <= budget
            move_lo = open_ & (inside if rising else ~inside)
            lo = np.where(move_lo, mid, lo)
            hi = np.where(open_ & ~move_lo, mid, hi)
        return lo if rising else hi

    def _frontier(self):
        """Shortest flight, longest window and the marginal powers of both, for every sortie."""
        marg = self._marginals
        n = self.fixed_s.shape[0]
        t_best = np.full(n, min(int(np.searchsorted(marg, 0.0, side="left")), marg.size - 1))
        t_slow = np.minimum(np.searchsorted(marg, self.hover_w, side="left"), marg.size - 1)
        _, e_fast, _ = self._at(np.full(n, marg[0]))
        _, e_best, _ = self._at(marg[t_best])
        _, e_slow, _ = self._at(marg[t_slow])
        budget = self.budget_j
        ok = e_best <= budget
        fast = np.zeros(n, dtype=int)
        need = ok & (e_fast > budget)
        if need.any():
            rows = np.flatnonzero(need)
            fast[rows] = self._first_inside(rows, fast[rows], t_best[rows], rising=False)
        slow = t_slow.copy()
        need = ok & (e_slow > budget)
        if need.any():
            rows = np.flatnonzero(need)
            slow[rows] = self._first_inside(rows, t_best[rows], t_slow[rows], rising=True)
        lam_fast, lam_slow = marg[fast], marg[slow]
        cruise_fast, e_f, _ = self._at(lam_fast)
        cruise_slow, e_s, _ = self._at(lam_slow)
        with np.errstate(divide="ignore", invalid="ignore"):
            reserve = np.where(self.hover_w > 0, (budget - e_s) / self.hover_w, np.inf)
        window_slow = cruise_slow + np.maximum(reserve, 0.0)
        if self.relaxed:
            cruise_fast, window_slow = self._mixed(fast, slow, t_slow, cruise_fast, e_f, cruise_slow, e_s,
                                                   window_slow)
        flight = np.where(ok, self.fixed_s + cruise_fast, np.inf)
        window = np.where(ok, self.fixed_s + window_slow, -np.inf)
        return flight, window, lam_fast, lam_slow

    def _mixed(self, fast, slow, t_slow, cruise_fast, e_fast, cruise_slow, e_slow, window_slow):
        """Shortest cruise and longest window when a leg may mix its two hull vertices (``relaxed``)."""
        marg, budget = self._marginals, self.budget_j
        before = np.maximum(fast - 1, 0)                      # one step faster: over the budget
        c_b, e_b, _ = self._at(marg[before])
        with np.errstate(divide="ignore", invalid="ignore"):
            share = np.clip((budget - e_fast) / (e_b - e_fast), 0.0, 1.0)
        cruise_fast = np.where((fast > 0) & (e_b > e_fast), cruise_fast + share * (c_b - cruise_fast), cruise_fast)
        after = np.minimum(slow + 1, marg.size - 1)           # one step slower: over the budget or past hovering
        c_a, e_a, _ = self._at(marg[after])
        with np.errstate(divide="ignore", invalid="ignore"):
            share = np.clip((budget - e_slow) / (e_a - e_slow), 0.0, 1.0)
        mixed = cruise_slow + share * (c_a - cruise_slow)
        usable = (after <= t_slow) & (e_a > budget) & (c_a > cruise_slow)
        return cruise_fast, np.where(usable, np.maximum(window_slow, mixed), window_slow)

    # --- speeds for a window ------------------------------------------------------------------------
    def choose(self, k: int, window_s: float, policy: str = "variable") -> tuple[float, ...]:
        """Leg speeds [m/s] of sortie ``k`` for a take-off-to-touchdown window of ``window_s`` [s].

        ``variable``: the least energy, hover included; ``endurance``: the
        slowest flight (least hover), then the least energy.  Either within the
        battery; a window outside [``flight_s``, ``window_s``] gets the fastest
        speeds the battery allows.
        """
        row = np.array([k])
        marg = np.unique(np.concatenate([self.curves[c].slopes_w for c in np.unique(self.curve_index[k])]
                                        + [[-self._clip, self._clip, self._fast[k], self._slow[k]]]))
        cruise, energy, speeds = self._at(marg, np.repeat(row, marg.size))
        spare = window_s - self.fixed_s[k] - cruise
        total = energy + self.hover_w[k] * np.maximum(spare, 0.0)
        ok = (spare >= -1e-9) & (total <= self.budget_j[k] * (1 + 1e-12))
        if not ok.any():
            return tuple(float(v) for v in self._at(self._fast[row], row)[2][0])
        cand = np.flatnonzero(ok)
        if policy == "endurance":
            pick = cand[np.lexsort((total[cand], -cruise[cand]))[0]]
        else:
            pick = cand[np.lexsort((-cruise[cand], total[cand]))[0]]
        return tuple(float(v) for v in speeds[pick])
