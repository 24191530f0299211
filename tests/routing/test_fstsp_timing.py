"""The search's fast least schedule equals the independent evaluator's, order for order.

Random plans (random routes, random candidate sorties, random or dispatched
operation orders) on small random problems under every rule variant:
:func:`routing.fstsp.timing.compute` and :func:`routing.evaluate.evaluate`
must agree on feasibility and on the makespan (to 1e-6 s: both compute the
least solution of the same difference constraints in floating point).
"""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings, strategies as st

from truckdrone.routing.evaluate import evaluate, required_operations
from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.timing import compute, parse_orders
from truckdrone.routing.problem import Rules
from tests.fstsp_instances import random_problem

RULES = [Rules(), Rules(require_driver=False), Rules(require_truck_at_depot=False),
         Rules(require_truck_at_depot=False, require_driver=False),
         Rules.murray_chu("mc"), Rules.murray_chu("fm"), Rules.murray_chu("po")]

_DATA: dict = {}


def data_for(rules_index: int, k: int, energy: str) -> Data:
    key = (rules_index, k, energy)
    if key not in _DATA:
        _DATA[key] = Data(random_problem(9, k, energy=energy, seed=rules_index * 7 + k, side_m=6000.0,
                                         rules=RULES[rules_index]))
    return _DATA[key]


def random_plan(data: Data, rng: random.Random) -> Plan:
    """A structurally valid plan with candidate sorties only."""
    customers = list(range(1, data.c1))
    rng.shuffle(customers)
    n_drone = rng.randint(0, len(customers) - 1)
    route = [0] + customers[n_drone:] + [data.c1]
    sorties = []
    busy = {d.id: [] for d in data.drones}
    for j in customers[:n_drone]:
        pos = {n: p for p, n in enumerate(route)}
        options = []
        for d in data.drones:
            for pi in range(len(route) - 1):
                for pk in range(pi + 1, min(pi + 5, len(route))):
                    if not d.candidate[route[pi], j, route[pk]]:
                        continue
                    if all(pk <= pos[a] or pi >= pos[b] for a, b in busy[d.id]):
                        options.append((d.id, route[pi], j, route[pk]))
        if options:
            s = rng.choice(options)
            sorties.append(s)
            busy[s[0]].append((s[1], s[3]))
        else:
            route.insert(rng.randint(1, len(route) - 1), j)
    return Plan(route, sorties)


def random_orders(data: Data, plan: Plan, rng: random.Random) -> dict:
    required = required_operations(data.problem, plan.to_solution())
    out = {}
    for node, ops in required.items():
        while True:
            order = list(ops)
            rng.shuffle(order)
            if all(not (o[0] == "L" and f"R{o[1:]}" in order and order.index(f"R{o[1:]}") > order.index(o))
                   for o in order):
                break
        out[node] = tuple(order)
    return out


def assert_same(data: Data, plan: Plan, orders: dict, timing) -> None:
    ev = evaluate(data.problem, plan.to_solution(orders))
    assert ev.feasible == timing.feasible, ev.violations
    if ev.feasible:
        assert timing.makespan == pytest.approx(ev.makespan_s, abs=1e-6)


@settings(max_examples=120, deadline=None)
@given(seed=st.integers(0, 10**6), rules_index=st.integers(0, len(RULES) - 1), k=st.integers(1, 3),
       energy=st.sampled_from(["mfstsp-nonlinear", "fixed-time", "unlimited"]))
def test_given_orders_match_evaluator(seed, rules_index, k, energy):
    data = data_for(rules_index, k, energy)
    rng = random.Random(seed)
    plan = random_plan(data, rng)
    orders = random_orders(data, plan, rng)
    timing = compute(data, plan.route, plan.sorties, parse_orders(orders, plan.route, plan.sorties))
    assert_same(data, plan, orders, timing)


@settings(max_examples=120, deadline=None)
@given(seed=st.integers(0, 10**6), rules_index=st.integers(0, len(RULES) - 1), k=st.integers(1, 3),
       energy=st.sampled_from(["mfstsp-nonlinear", "fixed-time"]))
def test_dispatched_orders_match_evaluator(seed, rules_index, k, energy):
    data = data_for(rules_index, k, energy)
    plan = random_plan(data, random.Random(seed))
    timing = compute(data, plan.route, plan.sorties)
    assert_same(data, plan, timing.order_strings(plan.route), timing)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), rules_index=st.integers(0, len(RULES) - 1), k=st.integers(1, 3))
def test_cached_prefix_equals_full_sweep(seed, rules_index, k):
    """Re-timing from a cached prefix gives the full sweep's result."""
    data = data_for(rules_index, k, "mfstsp-nonlinear")
    rng = random.Random(seed)
    plan = random_plan(data, rng)
    base = compute(data, plan.route, plan.sorties)
    trucks = [p for p in range(1, len(plan.route) - 1)
              if not any(plan.route[p] in (s[1], s[3]) for s in plan.sorties)]
    if not trucks:
        return
    p = rng.choice(trucks)
    route = plan.route[:p] + plan.route[p + 1:]
    route.insert(rng.randint(max(p, 1), len(route) - 1), plan.route[p])
    full = compute(data, route, plan.sorties)
    cached = compute(data, route, plan.sorties, base=base, start=p)
    assert cached.feasible == full.feasible
    if full.feasible:
        assert cached.makespan == pytest.approx(full.makespan, abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), rules_index=st.integers(0, len(RULES) - 1), k=st.integers(1, 3))
def test_shifted_suffix_equals_full_sweep(seed, rules_index, k):
    """Insertions timed from a cached prefix with the shifted-suffix shortcut equal a full sweep."""
    from truckdrone.routing.fstsp.insertion import Inserter

    data = data_for(rules_index, k, "mfstsp-nonlinear")
    rng = random.Random(seed)
    plan = random_plan(data, rng)
    base = compute(data, plan.route, plan.sorties)
    if not base.feasible:
        return
    pos = {n: p for p, n in enumerate(plan.route)}
    for j in [n for n in range(1, data.c1) if n not in pos]:
        for est, kind, payload in Inserter(data).options(plan, base, j)[:8]:
            if kind == "truck":
                route, sorties = plan.route[:payload] + [j] + plan.route[payload:], plan.sorties
                start, same = payload, (payload + 1, -1)
            else:
                route, sorties = plan.route, plan.sorties + [payload]
                start, same = pos[payload[1]], (pos[payload[3]] + 1, 0)
            full = compute(data, route, sorties)
            fast = compute(data, route, sorties, base=base, start=start, same_from=same)
            assert fast.feasible == full.feasible
            if full.feasible:
                assert fast.makespan == pytest.approx(full.makespan, abs=1e-6)
                assert fast.arrival == pytest.approx(full.arrival, abs=1e-6)
