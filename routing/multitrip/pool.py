"""Pools of feasible trips: exhaustive enumeration with exact pruning, and collections built by a search.

Enumeration grows trips one customer at a time, appending to the end of
every surviving trip (every trip is reached that way from its own prefix).
A trip survives when its payload fits, its time windows hold and its energy
(or the monotone lower bound of :mod:`routing.multitrip.monotone`) fits the
battery; every survivor is checked exactly.  Among the orders of one set of
customers only those not dominated in (energy, duration, release end,
−latest start) are kept: any solution using a dominated order is matched
by one using the dominating order.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from truckdrone.routing.multitrip.monotone import energy_lower_bound_j, pruning_rule
from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.trips import TripData, evaluate_trips
from truckdrone.routing.stop import StoppingCriterion, stopped

CHUNK_ROWS = 50_000
"""Trips evaluated per vectorised call."""


@dataclass
class TripPool:
    """Feasible trips of every class, as parallel lists.

    Attributes
    ----------
    class_index : list of int
    customers : list of tuple of int
        Visiting order.
    energy_j, duration_s, release_end_s, latest_start_s : list of float
    complete : bool
        Every non-dominated feasible trip is in the pool.
    exact_pruning : bool
        The pruning of the enumeration was proven exact.
    checks : int
        Trips whose energy was evaluated.
    check_time_s : float
        Time spent evaluating them [s].
    """

    class_index: list = field(default_factory=list)
    customers: list = field(default_factory=list)
    energy_j: list = field(default_factory=list)
    duration_s: list = field(default_factory=list)
    release_end_s: list = field(default_factory=list)
    latest_start_s: list = field(default_factory=list)
    complete: bool = True
    exact_pruning: bool = True
    checks: int = 0
    check_time_s: float = 0.0
    _seen: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.customers)

    def add(self, class_index: int, customers, data: TripData, row: int) -> int:
        """Add one feasible trip (row ``row`` of ``data``); returns its index (existing if already there)."""
        return self.add_values(class_index, customers, data.energy_j[row], data.duration_s[row],
                               data.release_end_s[row], data.latest_start_s[row])

    def add_values(self, class_index: int, customers, energy_j: float, duration_s: float, release_end_s: float,
                   latest_start_s: float) -> int:
        """Add one feasible trip from its numbers; returns its index (existing if already there)."""
        key = (int(class_index), tuple(int(c) for c in customers))
        found = self._seen.get(key)
        if found is not None:
            return found
        self._seen[key] = len(self.customers)
        self.class_index.append(key[0])
        self.customers.append(key[1])
        self.energy_j.append(float(energy_j))
        self.duration_s.append(float(duration_s))
        self.release_end_s.append(float(release_end_s))
        self.latest_start_s.append(float(latest_start_s))
        return self._seen[key]

    def index_of(self, class_index: int, customers) -> int | None:
        """Index of a trip, or None."""
        return self._seen.get((int(class_index), tuple(int(c) for c in customers)))

    def covered(self) -> set[int]:
        """Customers served by at least one trip."""
        return {c for trip in self.customers for c in trip}

    def subset(self, indices) -> "TripPool":
        """The trips ``indices`` (in that order) as a pool of their own, not complete."""
        out = TripPool(complete=False, exact_pruning=self.exact_pruning)
        for t in indices:
            t = int(t)
            out.add_values(self.class_index[t], self.customers[t], self.energy_j[t], self.duration_s[t],
                           self.release_end_s[t], self.latest_start_s[t])
        return out


def _non_dominated(keys: np.ndarray, crit: np.ndarray) -> np.ndarray:
    """Mask of rows not dominated (all criteria ≤, minimised) by another row with the same key."""
    order = np.lexsort(tuple(crit.T[::-1]) + (keys,))
    keys, crit = keys[order], crit[order]
    keep = np.ones(len(keys), dtype=bool)
    starts = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])
    ends = np.r_[starts[1:], len(keys)]
    for s, e in zip(starts[ends - starts > 1], ends[ends - starts > 1]):
        block = crit[s:e]
        # row j is dominated by an earlier row i (lexicographically ≤) when block[i] <= block[j] everywhere
        dom = np.all(block[:, None, :] <= block[None, :, :] + 1e-9, axis=-1)
        np.fill_diagonal(dom, False)
        dom = np.triu(dom)              # only earlier rows dominate later ones (ties keep the first)
        keep[s:e] = ~dom.any(axis=0)
    out = np.empty_like(keep)
    out[order] = keep
    return out


def _set_keys(seqs: np.ndarray, n_nodes: int) -> np.ndarray:
    """One integer per set of customers (the order ignored)."""
    srt = np.sort(seqs, axis=1).astype(np.int64)
    if srt.shape[1] * np.log2(n_nodes) > 62:
        return np.unique(srt, axis=0, return_inverse=True)[1].ravel()
    key = np.zeros(srt.shape[0], dtype=np.int64)
    for col in range(srt.shape[1]):
        key = key * n_nodes + srt[:, col]
    return key


def enumerate_trips(problem: MultiTripProblem, max_trips: int = 2_000_000, max_size: int | None = None,
                    time_limit_s: float = float("inf"), pool: TripPool | None = None,
                    stop: StoppingCriterion | None = None) -> TripPool:
    """All non-dominated feasible trips of every class.

    Parameters
    ----------
    problem : MultiTripProblem
    max_trips : int
        Stop (``complete = False``) when a level would evaluate more trips than this.
    max_size : int, optional
        Longest trip enumerated (``complete = False`` if longer ones could exist).
    time_limit_s : float
        Stop (``complete = False``) after this time [s].
    pool : TripPool, optional
        Add to this pool.
    stop : StoppingCriterion, optional
        Also stop (``complete = False``) once it has no time left.
    """
    pool = pool if pool is not None else TripPool()
    t0 = time.perf_counter()

    def out() -> bool:
        return time.perf_counter() - t0 > time_limit_s or stopped(stop)

    n_nodes = problem.parcel_kg.size
    timed = problem.has_time_windows or np.isfinite(problem.horizon_s)
    for k, cls in enumerate(problem.fleet):
        rule = pruning_rule(problem, k)
        pool.exact_pruning &= rule.exact
        servable = problem.customers[problem.parcel_kg[1:] <= cls.capacity_kg + 1e-12]
        level = servable[:, None]
        size = 1
        while level.shape[0]:
            if out():
                pool.complete = False
                break
            survivors = []
            for lo in range(0, level.shape[0], CHUNK_ROWS):
                if out():     # within a level too: a level may be long
                    pool.complete = False
                    break
                seqs = level[lo:lo + CHUNK_ROWS]
                c0 = time.perf_counter()
                data = evaluate_trips(problem, k, seqs)
                pool.checks += seqs.shape[0]
                pool.check_time_s += time.perf_counter() - c0
                if rule.monotone_power and cls.model.kind != "limit":
                    grow = data.time_ok & (data.energy_j <= rule.budget_j * (1 + 1e-12))
                elif cls.model.kind == "limit":
                    grow = data.time_ok & data.energy_ok
                else:
                    grow = data.time_ok & (energy_lower_bound_j(problem, cls, rule, seqs) <= rule.budget_j * (1 + 1e-12))
                if not rule.triangle:
                    grow = np.ones_like(grow)
                feasible = np.flatnonzero(data.feasible)
                if feasible.size:
                    crit = [data.duration_s[feasible]]
                    if cls.model.kind != "limit":
                        crit.append(data.energy_j[feasible])
                    if timed:
                        crit += [data.release_end_s[feasible], -data.latest_start_s[feasible]]
                    keep = _non_dominated(_set_keys(seqs[feasible], n_nodes), np.column_stack(crit))
                    for row in feasible[keep]:
                        pool.add(k, seqs[row], data, row)
                survivors.append(seqs[grow])
            frontier = np.concatenate(survivors) if survivors else np.empty((0, size), dtype=np.intp)
            if not pool.complete and out():
                break
            if size >= cls.max_parcels or frontier.shape[0] == 0:
                break
            if max_size is not None and size >= max_size:
                pool.complete = False
                break
            level = _extend(problem, frontier, servable, cls.capacity_kg)
            if level.shape[0] > max_trips:
                pool.complete = False
                break
            size += 1
    return pool


def _extend(problem: MultiTripProblem, frontier: np.ndarray, servable: np.ndarray, capacity: float) -> np.ndarray:
    """Every frontier trip with one servable customer appended (not yet on it, within capacity)."""
    load = problem.parcel_kg[frontier].sum(axis=1)
    out = []
    for c in servable:
        ok = (~np.any(frontier == c, axis=1)) & (load + problem.parcel_kg[c] <= capacity + 1e-12)
        if ok.any():
            rows = frontier[ok]
            out.append(np.concatenate([rows, np.full((rows.shape[0], 1), c, dtype=rows.dtype)], axis=1))
    return np.concatenate(out) if out else np.empty((0, frontier.shape[1] + 1), dtype=np.intp)
