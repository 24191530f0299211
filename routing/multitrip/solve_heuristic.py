"""Heuristic method: energy-relaxed OR-Tools routing start, trip-based local search with exact energy checks,
periodic recombination of the trips seen by CP-SAT set partitioning.

1. Start: :func:`routing.multitrip.relaxed.relaxed_routes`; every trip it
   returns is checked with the true energy model and cut where it fails (the
   customers cut off start trips of their own).
2. Local search (first improvement, customers in random order): move a
   customer to another trip (every position, batched exact checks) or to a
   new trip of any class; swap two customers of different trips.  The plan
   of every candidate is rebuilt by :func:`routing.multitrip.schedule.schedule`
   and compared on (lateness, lexicographic objective).  Accepted trips are
   re-ordered optimally (every order up to 6 customers).
3. When no move improves: every third time, CP-SAT chooses and schedules the
   best plan from all trips seen (:func:`routing.multitrip.setpartition.solve_pool`);
   the choices it found better but could not schedule are the next starts of
   the local search, which makes them schedulable (lateness comes first);
   otherwise a ruin-and-recreate perturbation (remove a few related
   customers, reinsert each where it costs least).

When the enumeration of the pool ends complete (every non-dominated trip, pruning exact),
choosing among its trips is the exact method: after one local search, whose plan is the
start, :func:`routing.multitrip.solve_exact.solve_exact` runs on that pool (decomposition,
then the joint model) in the time left; should it end early without a proof, the loop
above goes on from its plan.  (Giving the loop the last quarter instead did worse on
Table C6: Set_A1_Cust_35_1 R + E 12660.4 against 12603.1, 40_1 R 14546.7 against 14496.5.)
"""

from __future__ import annotations

import time

import numpy as np

from truckdrone.routing.multitrip.checker import TripChecker
from truckdrone.routing.multitrip.pool import TripPool, enumerate_trips
from truckdrone.routing.multitrip.problem import MultiTripProblem
from truckdrone.routing.multitrip.relaxed import relaxed_routes
from truckdrone.routing.multitrip.schedule import Plan, PlannedTrip, objective_key, schedule, travel_s
from truckdrone.routing.multitrip.setpartition import solve_pool
from truckdrone.routing.problem import J_PER_KWH
from truckdrone.routing.stop import StoppingCriterion, stopped

CANDIDATES_SCHEDULED = 6
"""Candidate moves per customer whose full plan is rebuilt."""

NEIGHBOURS = 12
"""Customers considered for swaps with a given customer."""

START_SHARE, START_MAX_S = 0.2, 20.0
"""Share of the search time (and most seconds) the energy-relaxed OR-Tools start may take."""

RECOMBINE_EVERY, RECOMBINE_SHARE = 3, 0.25
"""Recombination after every third local search, with this share of the time left."""


class Search:
    """State and moves of the trip-based local search."""

    def __init__(self, problem: MultiTripProblem, servable: list[int], seed: int):
        self.p = problem
        self.rng = np.random.default_rng(seed)
        self.checker = TripChecker(problem)
        self.servable = servable
        self.servable_set = set(servable)
        self.energy_first = problem.objective[0] in ("energy", "energy-cost")
        # the combined objective R + E in seconds per joule of energy (0 for the others)
        self.price_s_per_j = problem.energy_cost_per_kwh / J_PER_KWH if problem.objective[0] == "travel+energy-cost" else 0.0
        self.pool = TripPool()
        t = problem.fleet[0].time_s
        self.near = {c: [int(o) for o in np.argsort(t[c] + t[:, c]) if o != c and o in self.servable_set][:NEIGHBOURS]
                     for c in servable}
        self.trips: list[PlannedTrip] = []
        self.plan: Plan | None = None
        self.proven = False          # the best plan is optimal over every non-dominated trip

    # --- helpers ----------------------------------------------------------------------------------
    def remember(self, trips):
        for t in trips:
            self.pool.add_values(t.class_index, t.customers, t.energy_j, t.duration_s, t.release_end_s, t.latest_start_s)

    def singleton(self, c: int) -> PlannedTrip | None:
        res = [r for r in self.checker.check([(k, (c,)) for k in range(len(self.p.fleet))]) if r.feasible]
        return min(res, key=lambda r: r.trip.duration_s).trip if res else None

    def evaluate(self, trips) -> Plan:
        return schedule(self.p, list(trips))

    def set_state(self, trips):
        self.trips = list(trips)
        self.plan = self.evaluate(self.trips)
        self.remember(self.trips)

    def polish(self, trip: PlannedTrip) -> PlannedTrip:
        best = self.checker.best_order(trip.class_index, trip.customers, self.energy_first, self.price_s_per_j)
        return best.trip if best is not None else trip

    # --- construction -----------------------------------------------------------------------------
    def repair(self, routes) -> list[PlannedTrip]:
        """Exact check of relaxed routes; cut each where it fails; the rest as single trips."""
        classes = self.p.drone_class_index
        trips, seen = [], set()
        for drone, _, seq in routes:
            k = int(classes[drone])
            seq = tuple(c for c in seq if c in self.servable_set)
            while seq:
                r = self.checker.check([(k, seq)])[0]
                if r.feasible:
                    trips.append(r.trip)
                    seen.update(seq)
                    break
                seq = seq[:-1]
        for c in self.servable:
            if c not in seen:
                self.insert(trips, c)
        return trips

    def insert(self, trips: list[PlannedTrip], c: int) -> None:
        """Cheapest feasible insertion of ``c`` (added duration), else a new trip."""
        items, where = [], []
        for i, t in enumerate(trips):
            for pos in range(len(t.customers) + 1):
                items.append((t.class_index, t.customers[:pos] + (c,) + t.customers[pos:]))
                where.append(i)
        res = self.checker.check(items)
        best, best_cost = None, None
        for (k, seq), r, i in zip(items, res, where):
            if r.feasible:
                cost = self._delta([trips[i]], [r.trip])
                if best_cost is None or cost < best_cost:
                    best, best_cost = (i, r.trip), cost
        single = self.singleton(c)
        if single is not None and (best is None or self._delta([], [single]) < best_cost):
            trips.append(single)
        elif best is not None:
            trips[best[0]] = best[1]
        else:
            raise RuntimeError(f"customer {c} was found servable alone but no trip serves it")

    def _delta(self, old, new) -> float:
        if self.energy_first:
            return sum(np.nan_to_num(t.energy_j) for t in new) - sum(np.nan_to_num(t.energy_j) for t in old)
        return sum(self._cost(t) for t in new) - sum(self._cost(t) for t in old)

    def _cost(self, trip: PlannedTrip) -> float:
        """Duration of a trip, plus its priced energy for the objective R + E [s]."""
        return trip.duration_s + self.price_s_per_j * float(np.nan_to_num(trip.energy_j))

    # --- moves ------------------------------------------------------------------------------------
    def _try(self, candidates) -> bool:
        """Rebuild the plans of the best candidates (by delta); adopt the first that improves."""
        candidates.sort(key=lambda c: c[0])
        for _, trips in candidates[:CANDIDATES_SCHEDULED]:
            plan = self.evaluate(trips)
            if plan.key < self.plan.key:
                trips = [self.polish(t) for t in trips]
                self.set_state(trips)
                return True
        return False

    def relocate(self, c: int) -> bool:
        a = next(i for i, t in enumerate(self.trips) if c in t.customers)
        src = self.trips[a]
        rest = tuple(x for x in src.customers if x != c)
        base = [t for i, t in enumerate(self.trips) if i != a]
        if rest:
            r = self.checker.check([(src.class_index, rest)])[0]
            if not r.feasible:
                return False
            base.append(r.trip)
        old_src = [src]
        items, where = [], []
        for i, t in enumerate(base[:-1] if rest else base):
            for pos in range(len(t.customers) + 1):
                items.append((t.class_index, t.customers[:pos] + (c,) + t.customers[pos:]))
                where.append(i)
        res = self.checker.check(items)
        candidates = []
        new_src = [base[-1]] if rest else []
        for r, i in zip(res, where):
            if r.feasible:
                trips = base.copy()
                trips[i] = r.trip
                candidates.append((self._delta(old_src + [base[i]], new_src + [r.trip]), trips))
        for k in range(len(self.p.fleet)):
            r = self.checker.check([(k, (c,))])[0]
            if r.feasible and len(src.customers) > 1:
                candidates.append((self._delta(old_src, new_src + [r.trip]), base + [r.trip]))
        return self._try(candidates)

    def swap(self, c: int) -> bool:
        index = {x: i for i, t in enumerate(self.trips) for x in t.customers}
        a = index[c]
        items, pairs = [], []
        for o in self.near[c]:
            b = index.get(o)
            if b is None or b == a:
                continue
            ta, tb = self.trips[a], self.trips[b]
            items.append((ta.class_index, tuple(o if x == c else x for x in ta.customers)))
            items.append((tb.class_index, tuple(c if x == o else x for x in tb.customers)))
            pairs.append((a, b))
        res = self.checker.check(items)
        candidates = []
        for j, (a, b) in enumerate(pairs):
            ra, rb = res[2 * j], res[2 * j + 1]
            if ra.feasible and rb.feasible:
                trips = self.trips.copy()
                trips[a], trips[b] = ra.trip, rb.trip
                candidates.append((self._delta([self.trips[a], self.trips[b]], [ra.trip, rb.trip]), trips))
        return self._try(candidates)

    def local_search(self, deadline: float, stop: StoppingCriterion | None = None) -> None:
        improved = True
        while improved and time.perf_counter() < deadline:
            improved = False
            for c in self.rng.permutation(self.servable):
                if time.perf_counter() >= deadline or stopped(stop):
                    return
                c = int(c)
                if self.relocate(c) or self.swap(c):
                    improved = True

    def perturb(self) -> None:
        """Remove a customer and its nearest neighbours, reinsert them in random order."""
        q = max(2, min(len(self.servable) // 8, 10))
        seed = int(self.rng.choice(self.servable))
        removed = {seed, *self.near[seed][: q - 1]}
        trips = []
        for t in self.trips:
            rest = tuple(x for x in t.customers if x not in removed)
            if rest:
                r = self.checker.check([(t.class_index, rest)])[0]
                if r.feasible:
                    trips.append(r.trip)
                else:
                    removed.update(rest)
        for c in self.rng.permutation(sorted(removed)):
            self.insert(trips, int(c))
        self.set_state(trips)


def solve_heuristic(problem: MultiTripProblem, servable: list[int], time_limit_s: float = 30.0, seed: int = 0,
                    pool_time_s: float = 0.0, stop: StoppingCriterion | None = None, descents: int | None = None):
    """Best plan found within ``time_limit_s`` (+ ``pool_time_s``); returns (plan, search, trace).

    ``search.proven``: the plan is optimal over every non-dominated trip (the pool was complete, its
    pruning exact, and the exact method proved its choice optimal).

    ``pool_time_s`` [s] is spent enumerating trips, shortest first (:func:`enumerate_trips`), into
    the pool that recombination chooses from.  ``descents``: stop after this many local searches once
    the best plan is schedulable, and start from the relaxed model's first local optimum (the exact
    method's start needs a feasible plan soon, not the best one).  ``stop``: see
    :func:`routing.multitrip.solve`.
    """
    t0 = time.perf_counter()
    search = Search(problem, servable, seed)
    if pool_time_s > 0:
        enumerate_trips(problem, time_limit_s=pool_time_s, pool=search.pool, stop=stop)
    # with every non-dominated trip in the pool, choosing among them is the exact method
    every_trip = pool_time_s > 0 and search.pool.complete and search.pool.exact_pruning
    deadline = t0 + pool_time_s + time_limit_s       # an enumeration that overran its share takes it from the search
    trace = []
    if not servable:
        search.set_state([])
        return search.plan, search, trace
    routes = relaxed_routes(problem, servable, time_limit_s=min(START_SHARE * time_limit_s, START_MAX_S),
                            guided=descents is None and not every_trip and not stopped(stop), stop=stop)
    search.set_state(search.repair(routes))
    best = search.plan
    best_trips = list(search.trips)
    trace.append((time.perf_counter() - t0, best.key))
    if every_trip:
        best = _exact_on_pool(search, deadline, seed, stop, trace, t0)
        if search.proven or time.perf_counter() >= deadline:
            return best, search, trace
        best_trips = _planned(search, best.trips)
        search.set_state(best_trips)
    stall = 0
    repairs: list[list[PlannedTrip]] = []      # starts the local search makes schedulable
    while time.perf_counter() < deadline and not stopped(stop):
        search.local_search(deadline, stop)
        if search.plan.key < best.key:
            best, best_trips = search.plan, list(search.trips)
            trace.append((time.perf_counter() - t0, best.key))
        stall += 1
        left = deadline - time.perf_counter()
        if left <= 0.05 or stopped(stop) or (descents is not None and stall >= descents and best.penalty_s == 0):
            break
        if repairs:                           # an unschedulable choice of the last recombination
            search.set_state(repairs.pop(0))
        elif stall % RECOMBINE_EVERY == 0 and len(search.pool) > len(best_trips):
            result = solve_pool(problem, search.pool, min(max(1.0, RECOMBINE_SHARE * left), left), seed=seed,
                                hint=best.trips, stop=stop)
            if result.trips is not None:
                chosen = _planned(search, result.trips)
                plan = _plan_of(problem, result.trips, chosen)
                if plan.key < best.key:
                    best, best_trips = plan, chosen
                    trace.append((time.perf_counter() - t0, best.key))
            checked = [search.checker.check(list(miss)) for miss in result.near_misses]
            repairs = [[r.trip for r in rs] for rs in checked if all(r.feasible for r in rs)]
            search.set_state(repairs.pop(0) if repairs else best_trips)
        else:
            search.perturb()
    return best, search, trace


def _exact_on_pool(search: Search, deadline: float, seed: int, stop: StoppingCriterion | None, trace: list,
                   t0: float):
    """Best plan of one local search from the start, then of the exact method on the complete pool
    from it, in the time left."""
    from truckdrone.routing.multitrip.solve_exact import solve_exact
    search.local_search(deadline, stop)
    best = search.plan
    if best.key < trace[-1][1]:
        trace.append((time.perf_counter() - t0, best.key))
    left = deadline - time.perf_counter()
    if left > 0.05 and not stopped(stop):
        hint = best.trips if best.penalty_s == 0 else None
        result, _, status = solve_exact(search.p, time_limit_s=left, seed=seed, hint=hint, stop=stop, pool=search.pool)
        if result.trips is not None:
            plan = _plan_of(search.p, result.trips, _planned(search, result.trips))
            if plan.key < best.key:
                best = plan
                trace.append((time.perf_counter() - t0, best.key))
            search.proven = status == "optimal" and best.key <= plan.key
    return best


def _planned(search: Search, trips) -> list[PlannedTrip]:
    classes = search.p.drone_class_index
    return [search.checker.check([(int(classes[t.drone]), t.customers)])[0].trip for t in trips]


def _plan_of(problem: MultiTripProblem, trips, planned: list[PlannedTrip]) -> Plan:
    """The plan of trips already placed on drones (e.g. by CP-SAT)."""
    ends = [max(t.start_s + p.duration_s, p.release_end_s) for t, p in zip(trips, planned)]
    penalty = sum(max(0.0, t.start_s - p.latest_start_s) for t, p in zip(trips, planned))
    makespan = max(ends, default=0.0)
    key = objective_key(problem, penalty, makespan, float(np.nansum([p.energy_j for p in planned])),
                        float(sum(p.duration_s for p in planned)), len({t.drone for t in trips}), travel_s(problem, planned))
    return Plan(tuple(trips), key, penalty, makespan)
