"""Adaptive large-neighbourhood search over FSTSP/mFSTSP plans.

Each iteration takes customers out of the current plan with one of the
destroy operators of :mod:`routing.fstsp.destroy` (chosen by adaptive
roulette weights), puts them back one by one at their best timed insertion
(:class:`routing.fstsp.insertion.Inserter`: as truck stops, or as sorties with
any drone, any launch stop and any later recovery stop), and accepts the new
plan by a simulated-annealing rule whose temperature falls with the stopping
criterion's progress.  Re-inserting covers the classic moves: truck ↔ drone
reassignment, relocating customers, changing launch and recovery stops
(recoveries several stops later), swapping drones; removing a stretch of the
route and re-inserting it re-orders the truck tour.
"""

from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass, field

from truckdrone.routing.fstsp import destroy
from truckdrone.routing.fstsp.construct import reroute
from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.insertion import Inserter
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.route_moves import improve_route, reshape_sorties, switch_and_retour
from truckdrone.routing.fstsp.timing import Timing
from truckdrone.routing.stop import StoppingCriterion


@dataclass(frozen=True)
class Progress:
    """What a progress callback receives each time the best plan improves."""

    iteration: int
    elapsed_s: float
    best_s: float
    current_s: float


@dataclass
class SearchParameters:
    """Knobs of the search.

    Attributes
    ----------
    max_removed_share : float
        At most this share of the customers is removed per iteration (bounded by
        ``min_removed`` and ``max_removed``).
    min_removed, max_removed : int
    start_temperature : float
        Initial temperature as a share of the initial makespan per customer.
    reaction : float
        Weight update rate of the adaptive roulette.
    noise : float
        Relative noise on the insertion estimates (diversifies which options are timed).
    restart_after : int
        After this many iterations without a new best, the search jumps
        (whatever the makespan) to the best plan with a new OR-Tools tour
        through its truck customers and its drone customers re-inserted
        (:func:`routing.fstsp.construct.reroute`); after as many more, to the
        best plan with its drones' meeting stops shifted and, if shorter,
        driven backwards (:func:`routing.fstsp.route_moves.reshape_sorties`),
        after ``switches`` random customers were each switched between
        truck and drone with a new tour
        (:func:`routing.fstsp.route_moves.switch_and_retour`); after as many
        more, to the best plan with half of its customers re-inserted; and so
        on, in turn.
    switches : int
        Customers tried per switching jump (one OR-Tools search each).
    n_exact, n_sure : int
        Options timed exactly per insertion: at most ``n_exact``, and beyond
        ``n_sure`` only while their estimate can still beat the best timed one
        (:class:`routing.fstsp.insertion.Inserter`).
    polish_best : bool
        Improve each new best plan's truck tour by 2-opt and or-opt moves that
        keep its sorties (:func:`routing.fstsp.route_moves.improve_route`).
    relaxation_time_s : float
        If positive, the second half of the run starts from the truck stops of
        the truck-work relaxation (:func:`routing.fstsp.construct.relaxed_plan`,
        CP-SAT limited to this many seconds and to half the phase's time left;
        deterministic time when the stopping criterion has no clock).  0: one
        search from the savings construction.
    """

    max_removed_share: float = 0.15
    min_removed: int = 4
    max_removed: int = 12
    start_temperature: float = 0.25
    reaction: float = 0.15
    noise: float = 0.1
    restart_after: int = 200
    switches: int = 8
    n_exact: int = 6
    n_sure: int = 2
    polish_best: bool = True
    relaxation_time_s: float = 10.0


@dataclass
class SearchState:
    """Best and current plans, statistics of a run."""

    best: Plan
    best_timing: Timing
    iterations: int = 0
    time_to_best_s: float = 0.0
    trace: list = field(default_factory=list)


def _new_best(state: SearchState, plan: Plan, timing: Timing, started: float, progress) -> None:
    state.best, state.best_timing = plan, timing
    now = time.perf_counter() - started
    state.time_to_best_s = now
    state.trace.append((now, timing.makespan))
    if progress is not None:
        progress(Progress(state.iterations, now, timing.makespan, timing.makespan))


def alns(data: Data, plan: Plan, timing: Timing, stop: StoppingCriterion, rng: random.Random,
         inserter: Inserter, params: SearchParameters, started: float, progress=None) -> SearchState:
    """Run the search from ``plan`` until ``stop`` says so."""
    names = sorted(destroy.OPERATORS)
    weights = {n: 1.0 for n in names}
    state = SearchState(plan, timing, 0, time.perf_counter() - started,
                        [(time.perf_counter() - started, timing.makespan)])
    current, cur_t = plan, timing
    n_cust = data.c1 - 1
    q_max = min(n_cust, max(params.min_removed, min(params.max_removed, int(round(params.max_removed_share * n_cust)))))
    t0 = params.start_temperature * timing.makespan / max(n_cust, 1)
    seen = set()
    since_best = 0

    while not stop(state.best_timing.makespan):
        state.iterations += 1
        since_best += 1
        kick = since_best % params.restart_after == 0
        total = sum(weights.values())
        pick, acc = rng.random() * total, 0.0
        name = names[-1]
        for n in names:
            acc += weights[n]
            if pick <= acc:
                name = n
                break
        q = rng.randint(1, q_max)
        stage = (since_best // params.restart_after) % 3
        if kick and stage == 1:
            # a new OR-Tools tour through the best plan's truck customers, its drone customers re-inserted
            partial, t = reroute(data, inserter, state.best, _budget_s(stop, 5.0), 100, rng)
        elif kick and stage == 2:
            # the best plan's sorties reshaped, then customers switched between truck and drone with new tours
            partial, t = reshape_sorties(data, inserter, state.best, state.best_timing)
            chosen = rng.sample(range(1, data.c1), min(params.switches, n_cust))
            partial, t = switch_and_retour(data, inserter, partial, t, chosen,
                                           time_limit_s=_budget_s(stop, 1.0, len(chosen)),
                                           out=lambda: stop.remaining_s() <= 0.0)
        else:
            if kick:
                current, cur_t, q = state.best, state.best_timing, max(q_max, n_cust // 2)
            moved, targets = destroy.OPERATORS[name](data, current, q, rng)
            partial, removed, t = destroy.remove_feasible(data, moved, targets)
            rng.shuffle(removed)
            out_of_time = False
            for j in removed:
                if stop.remaining_s() <= 0.0:     # mid-repair (a kick reinserts half the customers):
                    out_of_time = True            # the partial plan is dropped, the best plan stands
                    break
                partial, t = inserter.insert(partial, t, j, rng, params.noise)
            if out_of_time:
                break
        temperature = t0 * (1.0 - stop.fraction_done())
        delta = t.makespan - cur_t.makespan
        score = 0.0
        key = hash(partial.key())
        if t.makespan < state.best_timing.makespan - 1e-6:
            if params.polish_best:
                partial, t = improve_route(data, inserter, partial, t, out=lambda: stop.remaining_s() <= 0.0)
            _new_best(state, partial, t, started, progress)
            current, cur_t = partial, t
            score = 3.0
            since_best = 0
        elif kick:
            current, cur_t = partial, t
        elif delta < -1e-6:
            current, cur_t = partial, t
            score = 1.5
        elif temperature > 0 and rng.random() < math.exp(-max(delta, 0.0) / temperature):
            current, cur_t = partial, t
            score = 0.5 if key not in seen else 0.1
        seen.add(key)
        if not kick:
            weights[name] = (1 - params.reaction) * weights[name] + params.reaction * max(score, 0.05)
    return state


def _budget_s(stop, most_s: float, parts: int = 1) -> float:
    """OR-Tools time of each of ``parts`` calls: ``most_s``, within what the run has left (at least 0.05 s)."""
    left = stop.remaining_s()
    return most_s if not math.isfinite(left) else max(min(most_s, left / max(parts, 1)), 0.05)
