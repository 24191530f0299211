"""Giant-tour search for the TSP-D: local search and perturbation judged by the exact split.

The search keeps one giant tour (every customer once, depot to depot) and
judges it by its best split into truck and drone operations
(:mod:`routing.fstsp.split`), as the genetic search of Mahmoudinazlou & Kwon
(HGA-TAC, 2023) and the chainlet partitioning of Lee, Kim, Park & Kwon (ICP,
2025) do (``docs/heuristic.md`` §"Giant-tour search"):

1. start from the truck's TSP tour (OR-Tools guided local search for a tenth
   of the time, at most 20 s; nearest neighbour when the time is short; its
   first :data:`TOUR_SOLUTIONS` solutions under a criterion without a clock,
   so that the run depends on the seed only), or from the giant tour of a
   given plan;
2. improve it by a descent on neighbour lists, taking for each customer in
   turn its best improving move: move a
   node just before or after one of its nearest neighbours, swap it with one,
   or reverse the tour between them (2-opt); each candidate is priced by the
   split incrementally, in batches (:meth:`Splitter.move_costs`: only the arcs near the
   change are recomputed);
3. perturb (swap two short consecutive segments near a random position, or
   move a few random nodes next to random neighbours), re-optimise around the
   change and accept the tour when it is no worse than the current one by a
   threshold that shrinks to 0 over the run (keeping the best).

The stopping criterion bounds everything, construction included.
"""

from __future__ import annotations

import math
import time

import numpy as np

from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.search import Progress
from truckdrone.routing.fstsp.split import Splitter, giant_tour
from truckdrone.routing.fstsp.tsp import truck_tour
from truckdrone.routing.problem import Problem
from truckdrone.routing.result import Result, Statistics
from truckdrone.routing.solution import Solution
from truckdrone.routing.stop import MaxRuntime, StoppingCriterion

NEIGHBOURS = 8
"""Nearest neighbours per node tried by the local search."""

EXACT_BELOW = 20
"""Up to this many customers the split has no limit on truck nodes per operation."""

TRUCK_NODES = 6
"""Above :data:`EXACT_BELOW` customers, the most truck nodes inside one operation at the start."""

WIDEN_BY, MOST_TRUCK_NODES = 4, 18
"""The limit grows by this much, up to that, while :data:`WIDEN_SHARE` of the operations reach it."""

WIDEN_SHARE = 0.05
"""Share of the current split's operations (and at least two) at the limit that widens it."""

WIDEN_CHECK = 100
"""Iterations between two looks at the operations of the current split."""

MAX_GAP = 25
"""Moves between nodes further apart than this along the tour are skipped (cost of pricing)."""


TOUR_SOLUTIONS = 100
"""OR-Tools solutions of the first tour when the stopping criterion has no clock (iterations only)."""


class _Clock:
    """Wall time left under a criterion, read cheaply inside the local search."""

    def __init__(self, stop: StoppingCriterion):
        self.stop = stop

    def out(self) -> bool:
        return self.stop.remaining_s() <= 0.0


def solve_tspd(problem: Problem, stop: StoppingCriterion | None = None, seed: int = 0,
               initial: Solution | None = None, max_truck_nodes: int | None = -1, progress=None) -> Result:
    """Best TSP-D plan found by the giant-tour search within ``stop``.

    Parameters
    ----------
    problem : Problem
        One carried drone type (:func:`routing.fstsp.split.split_applies`).
    stop : StoppingCriterion, optional
        Default ``MaxRuntime(10)``; its clock starts now and bounds the
        construction too.
    seed : int
        Seed of the perturbations.
    initial : Solution, optional
        A plan whose giant tour starts the search instead of the TSP tour.
    max_truck_nodes : int or None
        Most truck nodes inside one operation; None no limit; the default -1
        means none up to :data:`EXACT_BELOW` customers, else :data:`TRUCK_NODES`
        at first, widened while the search's operations use them all
        (:meth:`_Search.widen`).
    progress : callable, optional
        Called with a :class:`routing.fstsp.search.Progress` on each new best.

    Returns
    -------
    Result
        The best plan, evaluated by :func:`routing.evaluate.evaluate`.
    """
    t0 = time.perf_counter()
    stop = MaxRuntime(10) if stop is None else stop
    stop.start()
    clock = _Clock(stop)
    m = problem.n_customers
    adaptive = max_truck_nodes == -1 and m > EXACT_BELOW
    if max_truck_nodes == -1:
        max_truck_nodes = None if m <= EXACT_BELOW else TRUCK_NODES
    splitter = Splitter(problem, max_truck_nodes)
    rng = np.random.default_rng(seed)
    tour = _start_tour(problem, stop, initial)
    search = _Search(splitter, tour, rng, clock)
    trace = [(time.perf_counter() - t0, search.cost)]
    best_tour, best = search.tour.copy(), search.cost
    search.local_search(range(1, m + 1))
    while adaptive and search.widen():
        search.local_search(range(1, m + 1))
    iterations = 0
    current = search.cost
    while True:
        if search.cost < best - 1e-9:
            best_tour, best = search.tour.copy(), search.cost
            trace.append((time.perf_counter() - t0, best))
            if progress is not None:
                progress(Progress(iterations, trace[-1][0], best, current))
        if stop(best) or m < 3:
            break
        iterations += 1
        if adaptive and iterations % WIDEN_CHECK == 0 and search.widen():
            search.local_search(range(1, m + 1))
        saved, saved_cost = search.tour.copy(), search.cost
        touched = search.perturb()
        search.local_search(touched)
        threshold = 0.004 * (1.0 - stop.fraction_done())
        if search.cost <= current * (1.0 + threshold):
            current = search.cost
        else:
            search.reset(saved, saved_cost)
    result = search.sp.split(best_tour)
    solution = search.sp.solution(result)
    ev = evaluate(problem, solution)
    status = "feasible" if ev.feasible else "infeasible"
    runtime = time.perf_counter() - t0
    stats = Statistics(iterations=iterations, time_to_best_s=trace[-1][0], objective_trace=tuple(trace),
                       evaluations=search.priced)
    return Result(solution, ev, status, ev.makespan_s if ev.feasible else math.inf, None, runtime, stats)


def _start_tour(problem: Problem, stop: StoppingCriterion, initial: Solution | None) -> np.ndarray:
    """The first giant tour: of ``initial``, else a TSP tour within a tenth of the time left."""
    c1 = problem.end_depot
    if initial is not None:
        tour = giant_tour(initial, c1)
        if sorted(tour[1:-1]) == list(range(1, c1)) and tour[0] == 0:
            return np.asarray(tour, dtype=np.int64)
    left = stop.remaining_s()
    if not math.isfinite(left):   # no clock: as many OR-Tools solutions on any machine (a safety limit of 5 s)
        return np.asarray(truck_tour(problem.truck_time_s, list(problem.customers), 0, c1, 5.0, TOUR_SOLUTIONS),
                          dtype=np.int64)
    budget = min(0.1 * left, 20.0)
    if budget >= 0.3 and problem.n_customers >= 2:
        return np.asarray(truck_tour(problem.truck_time_s, list(problem.customers), 0, c1, budget), dtype=np.int64)
    return _nearest_neighbour(problem.truck_time_s, c1)


def _nearest_neighbour(tau: np.ndarray, c1: int) -> np.ndarray:
    """Nearest-neighbour tour 0 → customers → c1."""
    left = np.ones(c1 + 1, dtype=bool)
    left[[0, c1]] = False
    out, at = [0], 0
    for _ in range(c1 - 1):
        row = np.where(left, tau[at], np.inf)
        at = int(np.argmin(row))
        left[at] = False
        out.append(at)
    return np.asarray(out + [c1], dtype=np.int64)


class _Search:
    """A giant tour, its split labels and the moves that improve it."""

    def __init__(self, splitter: Splitter, tour: np.ndarray, rng: np.random.Generator, clock: _Clock):
        self.sp = splitter
        self.rng = rng
        self.clock = clock
        self.priced = 0
        p = splitter.problem
        c1 = p.end_depot
        metric = np.asarray(p.truck_time_s, dtype=float)[1:c1, 1:c1]
        k = min(NEIGHBOURS, max(c1 - 2, 1))
        if c1 > 2:
            near = np.argpartition(metric + np.diag(np.full(c1 - 1, np.inf)), k - 1, axis=1)[:, :k] + 1
        else:
            near = np.zeros((1, 0), dtype=np.int64)
        self.near = np.ascontiguousarray(np.vstack([np.zeros((1, near.shape[1]), dtype=np.int64), near]))
        self.moves = None
        self.compiled = None
        self.tour, self.rows = None, None
        if splitter.compiled:
            from truckdrone.routing.fstsp import tspd_moves   # compiled pricing (numba loads on first use)
            self.moves = tspd_moves
            self.compiled = tspd_moves.arrays(splitter)
        self.reset(tour, None)

    def reset(self, tour: np.ndarray, cost: float | None) -> None:
        """Take ``tour`` (and recompute its labels: compiled, only the arcs near the positions that changed)."""
        old, self.tour = self.tour, np.asarray(tour, dtype=np.int64).copy()
        self.pos = np.empty(len(self.tour), dtype=np.int64)
        self.pos[self.tour] = np.arange(len(self.tour))
        if self.compiled is not None:
            if self.rows is None:
                self.forward, self.backward, self.rows = self.moves.labels(self.tour, *self.compiled)
            else:
                changed = np.flatnonzero(old != self.tour)
                if len(changed):
                    self.forward, self.backward, self.rows = self.moves.relabel(
                        self.tour, self.rows, int(changed[0]), int(changed[-1]), *self.compiled)
        else:
            self.forward, self.backward = self.sp.labels(self.tour)
        self.cost = float(self.forward[-1])

    def widen(self) -> bool:
        """Allow :data:`WIDEN_BY` more truck nodes per operation if enough operations of the current split use
        all that are allowed (:data:`WIDEN_SHARE`); whether it did.  The tour's cost can only fall."""
        sp = self.sp
        limit = sp.span - 2
        if limit >= MOST_TRUCK_NODES or sp.span >= sp.m + 1:
            return False
        result = sp.split(self.tour)
        operations = sum(1 for i, _, k in result.operations if k != i)
        if sp.operations_at_limit(result) < max(2.0, WIDEN_SHARE * operations):
            return False
        self.sp = sp.widened(min(limit + WIDEN_BY, MOST_TRUCK_NODES))
        if self.compiled is not None:
            self.compiled = self.moves.arrays(self.sp)
        self.rows = None                        # arcs of the narrower band: all recomputed
        self.reset(self.tour, None)
        return True

    def best_move(self, u: int) -> tuple[float, np.ndarray, int, int] | None:
        """The cheapest move of ``u`` if it improves the tour: (split cost [s], new tour, first and last
        changed position); else None."""
        if self.compiled is not None:
            cost, kind, p, x, priced = self.moves.best_move(self.tour, self.pos, u, self.near, MAX_GAP, self.forward,
                                                            self.backward, self.rows, *self.compiled)
            self.priced += priced
            if kind < 0 or not cost < self.cost - 1e-9:
                return None
            return (cost, *self.moves.apply_move(self.tour, kind, p, x))
        moves = list(self._candidates(u))
        self.priced += len(moves)
        costs = self.sp.move_costs(moves, self.forward, self.backward)
        if not costs:
            return None
        i = int(np.argmin(costs))
        return (costs[i], *moves[i]) if costs[i] < self.cost - 1e-9 else None

    def _candidates(self, u: int):
        """(new tour, first changed position, last changed position) for the moves of node ``u``."""
        t = self.tour
        last = len(t) - 1
        p = int(self.pos[u])
        for v in self.near[u]:
            q = int(self.pos[v])
            if abs(p - q) > MAX_GAP:
                continue
            rest = np.delete(t, p)
            qq = q if q < p else q - 1           # v's position once u is out
            for at in (qq + 1, qq):              # just after v, just before v
                cand = np.insert(rest, at, u)
                a, b = min(p, at), max(p, at)
                if a != b:
                    yield cand, a, b
            swap = t.copy()
            swap[p], swap[q] = swap[q], swap[p]
            yield swap, min(p, q), max(p, q)
            lo, hi = (p + 1, q) if p < q else (q + 1, p)   # 2-opt: (u, u+) (v, v+) -> (u, v) (u+, v+)
            if hi - lo >= 1 and hi < last:
                rev = t.copy()
                rev[lo:hi + 1] = rev[lo:hi + 1][::-1]
                yield rev, lo, hi

    def local_search(self, nodes) -> None:
        """Descent from ``nodes``, the best improving move of each customer in turn (don't-look bits on the rest)."""
        queue = list(dict.fromkeys(int(u) for u in nodes))
        queued = set(queue)
        while queue:
            if self.clock.out():
                return
            u = queue.pop()
            queued.discard(u)
            move = self.best_move(u)
            if move is None:
                continue
            cost, cand, a, b = move
            changed = {int(x) for x in self.tour[max(a - 1, 1):min(b + 2, len(self.tour) - 1)]}
            changed.add(u)
            self.reset(cand, cost)
            for x in changed:
                if x not in queued:
                    queue.append(x)
                    queued.add(x)

    def perturb(self) -> list[int]:
        """Change the tour near a random position; the customers to re-optimise around."""
        t = self.tour
        m = len(t) - 2
        if self.rng.random() < 0.5 and m >= 6:
            width = int(min(m, self.rng.integers(4, 13)))
            a = int(self.rng.integers(1, m - width + 2))
            c1, c2 = sorted(self.rng.choice(np.arange(1, width), size=2, replace=False))
            seg = t[a:a + width]
            new = np.concatenate([seg[:c1], seg[c2:], seg[c1:c2]]) if self.rng.random() < 0.5 else \
                np.concatenate([seg[c1:c2], seg[:c1], seg[c2:]])
            cand = t.copy()
            cand[a:a + width] = new
            touched = [int(x) for x in seg]
        else:
            cand = t.copy()
            touched = []
            for _ in range(int(self.rng.integers(2, 5))):
                u = int(self.rng.integers(1, m + 1))
                v = int(self.rng.choice(self.near[u])) if self.near.shape[1] else u
                if u == v:
                    continue
                cand = np.delete(cand, int(np.flatnonzero(cand == u)[0]))
                q = int(np.flatnonzero(cand == v)[0])
                cand = np.insert(cand, q + int(self.rng.integers(0, 2)), u)
                touched += [u, v]
        self.reset(cand, None)
        return touched
