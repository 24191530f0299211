"""Truck-tour moves that keep sorties: move deltas against direct sums, remapped sorties, improvement."""

import random

import numpy as np
import pytest

from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.fstsp.construct import initial_plan
from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.insertion import Inserter
from truckdrone.routing.fstsp.route_moves import _moved, improve_route, or_opt_deltas, rebuild, remap, retour, two_opt_deltas
from tests.fstsp_instances import random_problem


def _travel(tau, route):
    return sum(tau[route[p], route[p + 1]] for p in range(len(route) - 1))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_two_opt_and_or_opt_deltas_equal_the_recomputed_tour_length(seed):
    rng = np.random.default_rng(seed)
    n = 9
    tau = rng.uniform(10.0, 100.0, size=(n + 2, n + 2))   # asymmetric on purpose
    route = [0, *rng.permutation(np.arange(1, n + 1)).tolist(), n + 1]
    base = _travel(tau, route)
    a, b, d = two_opt_deltas(tau, route)
    assert len(a) == n * (n - 1) // 2
    for x in range(len(a)):
        new = route[:a[x]] + route[a[x]:b[x] + 1][::-1] + route[b[x] + 1:]
        assert _travel(tau, new) - base == pytest.approx(d[x], abs=1e-9)
    oa, ol, oc, od = or_opt_deltas(tau, route)
    # every relocation of one stop to another place: n stops × (n − 1) other places
    assert int((ol == 1).sum()) == n * (n - 1)
    for x in range(len(oa)):
        new = _moved(route, int(oa[x]), int(ol[x]), int(oc[x]))
        assert sorted(new) == sorted(route) and new[0] == 0 and new[-1] == n + 1
        assert new != route
        assert _travel(tau, new) - base == pytest.approx(od[x], abs=1e-9)


def test_remap_keeps_turns_round_or_drops_sorties():
    problem = random_problem(8, 2, seed=3)
    data = Data(problem)
    cand = data.drones[0].candidate
    i, j, k = [int(x) for x in np.argwhere(cand[1:-1, :, 1:-1] & cand[1:-1, :, 1:-1].transpose(2, 1, 0))[0] + [1, 0, 1]]
    others = [n for n in range(1, data.c1) if n not in (i, j, k)]
    route = [0, i, *others[:2], k, *others[2:], data.c1]
    sortie = (data.drones[0].id, i, j, k)
    kept, dropped = remap(data, [sortie], route)
    assert kept == [sortie] and dropped == []
    reversed_route = [0, k, *others[:2], i, *others[2:], data.c1]
    kept, dropped = remap(data, [sortie], reversed_route)
    assert kept == [(sortie[0], k, j, i)] and dropped == []
    # two sorties of one drone over the same stretch: the later launch is dropped
    v = data.drones[0].id
    kept, dropped = remap(data, [(v, 0, i, k), (v, others[0], j, k)], [0, others[0], i, k, data.c1])
    assert len(kept) == 1 and len(dropped) == 1


@pytest.mark.parametrize("seed", range(4))
def test_route_moves_never_worsen_and_pass_the_evaluator(seed):
    problem = random_problem(14, 2, seed=seed)
    data = Data(problem)
    inserter = Inserter(data)
    plan, timing = initial_plan(data, inserter, random.Random(seed))
    # scramble the tour a little so that the moves have something to do
    inner = plan.route[1:-1]
    assert len(inner) >= 4
    route = [0, *inner[2:][::-1], *inner[:2], data.c1]
    scrambled, t0 = rebuild(data, inserter, plan, route)
    assert t0.feasible
    better, t1 = improve_route(data, inserter, scrambled, t0)
    assert t1.makespan < t0.makespan - 1.0   # the scrambled tour is always improved
    for p, t in ((better, t1), retour(data, inserter, better)):
        ev = evaluate(problem, p.to_solution(t.order_strings(p.route)))
        assert ev.feasible, ev.violations
        assert ev.makespan_s == pytest.approx(t.makespan, abs=1e-6)
        served = sorted([n for n in p.route[1:-1]] + [s[2] for s in p.sorties])
        assert served == list(range(1, data.c1))
