"""Inserting a customer into a plan: as a truck stop or as a sortie, best of a few timed options.

Every option is first scored by a vectorised estimate of the makespan it adds
from the current timing (truck: detour + service; sortie (v, i, k): launch
and recovery handling plus the truck's wait for the drone at k, options whose
waiting would obviously break the endurance rule dropped: hovering where the
rules charge it, nothing where they charge only the flight); the best few
are then timed exactly (:func:`routing.fstsp.timing.compute`, re-timed from
the first changed stop) and the best exact one is taken.
"""

from __future__ import annotations

import numpy as np

from truckdrone.routing.fstsp.data import Data
from truckdrone.routing.fstsp.plan import Plan
from truckdrone.routing.fstsp.timing import Timing, compute

MAX_ROUNDS = 3
"""Endurance rounds allowed when timing an option (see :func:`routing.fstsp.timing.compute`)."""


class Inserter:
    """Best insertion of customers into plans of one problem.

    Parameters
    ----------
    data : Data
    n_exact : int
        At most this many options are timed exactly per insertion.
    n_sure : int
        After this many timed options, the next ones are timed only while
        their estimate is below the best exact increase found: the estimate
        is the increase when no wait changes, and the best option is the
        first by estimate in most insertions (84 % on a 100-customer problem
        with 3 drones, ``benchmarks/README.md``).
    """

    def __init__(self, data: Data, n_exact: int = 6, n_sure: int = 2):
        self.data = data
        self.n_exact = n_exact
        self.n_sure = n_sure
        self.evaluations = 0

    def options(self, plan: Plan, timing: Timing, j: int, rng=None, noise: float = 0.0,
                limit: int | None = None) -> list:
        """Estimated options for customer ``j``, best first: (estimate, kind, payload).

        ``kind`` is ``"truck"`` (payload: the route position to insert at) or
        ``"drone"`` (payload: the sortie).  ``noise`` multiplies each estimate
        by a random factor in [1 − noise/2, 1 + noise/2]; ``limit`` keeps the best few.
        """
        d = self.data
        route = np.asarray(plan.route)
        n_r = len(route)
        tau = d.tau
        u, w = route[:-1], route[1:]
        ests = [tau[u, j] + d.service[j] + tau[j, w] - tau[u, w]]
        who = [np.full(n_r - 1, -1)]
        frm = [np.arange(1, n_r)]
        to = [np.zeros(n_r - 1, dtype=int)]
        if d.drone_ok[j]:
            pos = {n: p for p, n in enumerate(plan.route)}
            arr = np.asarray(timing.arrival)
            dep = np.asarray(timing.departure)
            upper = np.triu(np.ones((n_r, n_r), dtype=bool), 1)
            for x, dd in enumerate(d.drones):
                cand = dd.candidate[route[:, None], j, route[None, :]] & upper
                if not cand.any():
                    continue
                busy = np.zeros(n_r, dtype=int)
                for s in plan.sorties:
                    if s[0] == dd.id:
                        busy[pos[s[1]]:pos[s[3]]] += 1
                cs = np.concatenate([[0], np.cumsum(busy)])
                # the drone must be on the truck over legs pi … pk-1: cs[pk] == cs[pi]
                ok = cand & ((cs[None, :n_r] - cs[:n_r, None]) == 0)
                pi, pk = np.nonzero(ok)
                if not len(pi):
                    continue
                i, k = route[pi], route[pk]
                sl = dd.launch_s[i]
                lag = sl if d.lag_at_end else 0.0
                takeoff = dep[pi] + lag
                # the truck's delay at i: the launch, unless a depot launch does not hold it (Ponza)
                held = sl if d.rules.depot_launch_holds_truck else np.where(i == 0, 0.0, sl)
                est = held + dd.recovery_s + np.maximum(takeoff + dd.flight[i, j, k] - dep[pk] - held, 0.0)
                reach = self._may_last(i, j, k, dd, arr[pk] + held, takeoff, lag)
                ests.append(est[reach])
                who.append(np.full(int(reach.sum()), x))
                frm.append(i[reach])
                to.append(k[reach])
        est = np.concatenate(ests)
        if noise and rng is not None:
            gen = np.random.default_rng(rng.getrandbits(32))
            est = est * (1.0 + noise * (gen.random(est.shape) - 0.5))
        if limit is not None and limit < len(est):
            top = np.argpartition(est, limit)[:limit]
            top = top[np.argsort(est[top], kind="stable")]
        else:
            top = np.argsort(est, kind="stable")
        who, frm, to = np.concatenate(who), np.concatenate(frm), np.concatenate(to)
        out = []
        for t in top.tolist():
            if who[t] < 0:
                out.append((float(est[t]), "truck", int(frm[t])))
            else:
                out.append((float(est[t]), "drone", (d.drones[who[t]].id, int(frm[t]), j, int(to[t]))))
        return out

    def _may_last(self, i, j: int, k, dd, truck_at_k, takeoff, lag) -> np.ndarray:
        """Which sorties (i, j, k) may still meet their endurance when the truck reaches k at ``truck_at_k``.

        Only what the rules' endurance window charges for waiting is checked
        (the candidate mask has already checked the flight): hovering from
        take-off to touchdown (Murray & Raj), nothing (Murray & Chu's flight
        plus recovery), or, for launches at customers, the time from the
        launch's start to the recovery's end (Ponza).  The touchdown is taken
        no earlier than ``truck_at_k``, a launch that starts ``lag`` before the
        take-off.  Arrays over the options [s].
        """
        window = self.data.window
        if window == "takeoff_to_touchdown":
            return truck_at_k - takeoff <= dd.end[i, j, k]
        if window == "launch_to_recovery_end":
            return (i == 0) | (truck_at_k + dd.recovery_s - (takeoff - lag) <= dd.end[i, j, k])
        return np.ones(len(i), dtype=bool)

    def insert(self, plan: Plan, timing: Timing, j: int, rng=None, noise: float = 0.0):
        """Insert ``j`` at its best timed option; returns (plan, timing) (new objects)."""
        best = None
        tried = 0
        pos = {n: p for p, n in enumerate(plan.route)}
        for est, kind, payload in self.options(plan, timing, j, rng, noise, limit=3 * self.n_exact):
            if best is not None and (tried >= self.n_exact
                                     or (tried >= self.n_sure and est >= best[1].makespan - timing.makespan)):
                break
            if kind == "truck":
                route = plan.route[:payload] + [j] + plan.route[payload:]
                new = Plan(route, plan.sorties)
                start = payload
                same = (payload + 1, -1)
            else:
                new = Plan(plan.route, plan.sorties + [payload])
                start = pos[payload[1]]
                same = (pos[payload[3]] + 1, 0)
            t = compute(self.data, new.route, new.sorties, base=timing, start=start, max_rounds=MAX_ROUNDS,
                        same_from=same)
            self.evaluations += 1
            tried += 1
            if t.feasible and (best is None or t.makespan < best[1].makespan - 1e-9):
                best = (new, t)
        if best is None:
            return self._force_truck(plan, timing, j)
        return best

    def _force_truck(self, plan: Plan, timing: Timing, j: int):
        """Insert ``j`` on the truck where its detour is least, re-planning the sorties flying over that leg.

        Used when every timed option breaks some sortie's endurance; the sorties
        over the new leg are removed and their customers inserted again (each
        such round moves a customer to the truck, so it ends).
        """
        tau = self.data.tau
        r = plan.route
        p = min(range(1, len(r)), key=lambda q: tau[r[q - 1], j] + tau[j, r[q]] - tau[r[q - 1], r[q]])
        pos = {n: x for x, n in enumerate(r)}
        over = [s for s in plan.sorties if pos[s[1]] < p <= pos[s[3]]]
        keep = [s for s in plan.sorties if s not in over]
        new = Plan(r[:p] + [j] + r[p:], keep)
        t = compute(self.data, new.route, new.sorties)
        self.evaluations += 1
        for s in over:
            new, t = self.insert(new, t, s[2])
        return new, t
