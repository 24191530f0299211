"""Cached, batched exact trip checks for the search."""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass

import numpy as np

from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.schedule import PlannedTrip
from truckdrone.routing.multitrip.trips import evaluate_trips

MAX_PERMUTED = 6
"""Trips up to this length are re-ordered by trying every order."""


@dataclass(frozen=True)
class Checked:
    """Exact result of one trip."""

    feasible: bool
    trip: PlannedTrip


class TripChecker:
    """Exact energy and time checks of trips, batched by length and cached by (class, order)."""

    def __init__(self, problem: MultiTripProblem):
        self.problem = problem
        self.cache: dict[tuple[int, tuple[int, ...]], Checked] = {}
        self.checks = 0
        self.check_time_s = 0.0

    def check(self, items: list[tuple[int, tuple[int, ...]]]) -> list[Checked]:
        """Results for (class, customers) items, in order."""
        todo: dict[tuple[int, int], list[tuple[int, ...]]] = {}
        for k, seq in items:
            if (k, seq) not in self.cache:
                todo.setdefault((k, len(seq)), []).append(seq)
        for (k, _), seqs in todo.items():
            seqs = list(dict.fromkeys(seqs))
            t0 = time.perf_counter()
            arr = np.asarray(seqs, dtype=np.intp)
            data = evaluate_trips(self.problem, k, arr)
            self.checks += len(seqs)
            self.check_time_s += time.perf_counter() - t0
            cap = self.problem.fleet[k].capacity_kg
            mp = self.problem.fleet[k].max_parcels
            for row, seq in enumerate(seqs):
                ok = bool(data.feasible[row]) and data.payload_kg[row] <= cap + 1e-12 and len(seq) <= mp
                self.cache[(k, seq)] = Checked(ok, PlannedTrip(k, seq, float(data.energy_j[row]), float(data.duration_s[row]),
                                                               float(data.release_end_s[row]), float(data.latest_start_s[row])))
        return [self.cache[(k, seq)] for k, seq in items]

    def best_order(self, k: int, customers: tuple[int, ...], energy_first: bool, price_s_per_j: float = 0.0) -> Checked | None:
        """Best feasible order of ``customers`` for class ``k`` (all orders up to :data:`MAX_PERMUTED`).

        By energy when ``energy_first``, else by duration plus ``price_s_per_j`` × energy
        (the objective ``travel+energy-cost`` in seconds per joule).
        """
        if len(customers) <= MAX_PERMUTED and len(customers) > 1:
            orders = [tuple(p) for p in itertools.permutations(customers)]
        else:
            orders = [tuple(customers)]
        results = [r for r in self.check([(k, o) for o in orders]) if r.feasible]
        if not results:
            return None

        def rank(r):
            e = 0.0 if np.isnan(r.trip.energy_j) else r.trip.energy_j
            return (e, r.trip.duration_s, -r.trip.latest_start_s) if energy_first else \
                (r.trip.duration_s + price_s_per_j * e, max(r.trip.release_end_s - r.trip.duration_s, 0),
                 -r.trip.latest_start_s, e)
        return min(results, key=rank)
