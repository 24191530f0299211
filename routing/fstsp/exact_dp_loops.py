"""The compiled loops of the exact dynamic programme (:mod:`routing.fstsp.exact_dp`): its tables and sweep."""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def tables(tau, sigma, c, var_start, var_end, holds, lag, rec, window, cand, flight, end):
    """Truck paths and the best operation of every (start, customer set, end), once per instance.

    An operation from i that serves S (the drone's customer j and the truck's
    path W = S − j) and ends at k takes the same time whenever it starts, so
    ``op[v, i, kb, S]`` is its least duration [s] over j (``inf`` if none is
    feasible) and ``opj[v, i, kb, S]`` that j, for the variants v: the phase at
    i, ``var_start[v]`` (0 = D, 1 = P: the delivery at i follows the launch),
    and the end at k, ``var_end[v]`` (0: delivery, then recovery, → D; 1:
    recovery first, → P; 2: recovery first with the relaunch overlapping the
    wait (``relaunch_overlaps_launch``), → Q, whose label is the earliest start
    of that relaunch: max(end of recovery − s_L, arrival + s_R)).
    kb = k − 1, kb = c for the end depot.
    ``last[i, W, kb]`` is the customer index of the last node of the best path
    i → W → k (-1 for W empty) and ``parent[i, W, l]`` the customer index
    before l + 1 on the best path from i through W ending at l + 1 (-1 after i).
    """
    full = 1 << c
    variants = len(var_start)
    op = np.full((variants, c + 1, c + 1, full), np.inf)
    opj = np.zeros((variants, c + 1, c + 1, full), dtype=np.int8)
    parent = np.full((c + 1, full, c), -1, dtype=np.int8)
    last = np.full((c + 1, full, c + 1), -1, dtype=np.int8)
    served_s = np.zeros(full)
    for mask in range(1, full):
        low = mask & -mask
        b = 0
        while (1 << b) != low:
            b += 1
        served_s[mask] = served_s[mask ^ low] + sigma[b + 1]
    cost = np.empty((full, c))
    hp = np.empty((c + 1, full))
    for i in range(c + 1):
        cost[:] = np.inf
        for b in range(c):
            if b != i - 1:
                cost[1 << b, b] = tau[i, b + 1]
        for mask in range(1, full):
            for l in range(c):
                v = cost[mask, l]
                if not (mask >> l) & 1 or v == np.inf:
                    continue
                for b in range(c):
                    if (mask >> b) & 1 or b == i - 1:
                        continue
                    w = v + tau[l + 1, b + 1]
                    nxt = mask | (1 << b)
                    if w < cost[nxt, b]:
                        cost[nxt, b] = w
                        parent[i, nxt, b] = l
        for kb in range(c + 1):                          # hp[kb, W]: i -> all of W -> k, services of W
            k = kb + 1
            hp[kb, 0] = tau[i, k]
            for mask in range(1, full):
                best, arg = np.inf, -1
                for l in range(c):
                    if (mask >> l) & 1:
                        w = cost[mask, l] + tau[l + 1, k]
                        if w < best:
                            best, arg = w, l
                hp[kb, mask] = best + served_s[mask]
                last[i, mask, kb] = arg
        for kb in range(c + 1):
            k = kb + 1
            for jb in range(c):
                j = jb + 1
                if jb == kb or jb == i - 1 or not cand[i, j, k]:
                    continue
                ready = lag[i] + flight[i, j, k]
                limit = end[i, j, k]
                for v in range(variants):
                    pending = var_start[v] == 1
                    serve_first = var_end[v] == 0
                    overlap = var_end[v] == 2
                    if kb == c and not serve_first:
                        continue
                    base = holds[i] + (sigma[i] if pending else 0.0)
                    add_k = sigma[k] if serve_first and kb < c else 0.0
                    for mask in range(full):
                        if (mask >> jb) & 1 or (kb < c and (mask >> kb) & 1) or (i > 0 and (mask >> (i - 1)) & 1):
                            continue
                        start = base + hp[kb, mask] + add_k
                        if ready > start:
                            start = ready
                        if window == 0 and start - lag[i] > limit + 1e-9:
                            continue
                        if window == 2 and i != 0 and start + rec > limit + 1e-9:
                            continue
                        s = mask | (1 << jb)
                        label = start + rec
                        if overlap:                          # holds[k] is s_L at a customer k
                            label = max(label - holds[k], base + hp[kb, mask] + rec)
                        if label < op[v, i, kb, s]:
                            op[v, i, kb, s] = label
                            opj[v, i, kb, s] = j
    return op, opj, last, parent


@numba.njit(cache=True)
def _improve(value, pred, ph, u, node, v, kind, src, j):
    if v < value[ph, node, u]:
        value[ph, node, u] = v
        pred[0][ph, node, u] = kind
        pred[1][ph, node, u] = src
        pred[2][ph, node, u] = j


@numba.njit(cache=True)
def sweep(u0, u1, c, value, pred, final, tau, sigma, op, opj, vidx, block, has_block, served, walks):
    """The transitions out of every state with U in u0 … u1 − 1 (see the module's description).

    ``final`` = [makespan, kind, source, j] of the best complete plan so far.  Phases: 0 = P,
    1 = D, 2 = Q (present with ``relaunch_overlaps_launch``: only a relaunch may follow).
    ``vidx[start, end]`` is the variant of ``op`` (see :func:`tables`), -1 if absent.  Without
    truck service times (``served`` False) a state P equals its state D, so only D and Q
    states launch and an operation ends in D or Q.  ``walks`` (0, 1 or 2) lets the truck reach
    again a customer it has visited (1) and the depot, as node 0 (2): truck arcs between visited
    nodes (a shortest-path closure over the D states of U) and operations that end at one.
    """
    c1 = c + 1
    n = c + 2
    full = 1 << c
    for u in range(u0, u1):
        for node in range(1, c + 1):                                    # the delivery: P -> D
            _improve(value, pred, 1, u, node, value[0, node, u] + sigma[node], 0, u * n + node, -1)
        if walks and u != full - 1:                                     # back to visited nodes
            changed = True
            while changed:
                changed = False
                for i in range(c + 1):
                    t = value[1, i, u]
                    if t == np.inf or (i > 0 and not (u >> (i - 1)) & 1):
                        continue
                    for m in range(0 if walks == 2 else 1, c + 1):
                        if m == i or (m > 0 and not (u >> (m - 1)) & 1):
                            continue
                        if t + tau[i, m] < value[1, m, u]:
                            _improve(value, pred, 1, u, m, t + tau[i, m], 1, (full + u) * n + i, -1)
                            changed = True
        rem = (full - 1) & ~u
        for i in range(n):                                              # truck arcs from D
            t = value[1, i, u]
            if t == np.inf:
                continue
            src = (full + u) * n + i
            if rem == 0:
                arr = t + tau[i, c1]
                if arr < final[0]:
                    final[0], final[1], final[2], final[3] = arr, 1, src, -1
            for mb in range(c):
                if (rem >> mb) & 1:
                    _improve(value, pred, 0, u | (1 << mb), mb + 1, t + tau[i, mb + 1], 1, src, -1)
        if rem == 0:
            continue
        for ph in range(0 if served else 1, value.shape[0]):
            for i in range(c + 1):
                t = value[ph, i, u]
                if t == np.inf:
                    continue
                src = (ph * full + u) * n + i
                if has_block and ph < 2:                                # a block of round trips J at i
                    sub = rem
                    while sub:
                        dur = block[sub, i]
                        if dur < np.inf:
                            if ph == 1:
                                _improve(value, pred, 1, u | sub, i, t + dur, 4, src, sub)
                            else:
                                _improve(value, pred, 0, u | sub, i, t + dur, 4, src, sub)
                                _improve(value, pred, 1, u | sub, i, t + max(dur, sigma[i]), 4, src, sub)
                        sub = (sub - 1) & rem
                start = 0 if ph == 1 or (ph == 2 and not served) else 1   # the launch's phase: D, or P (delivery next)
                v0 = vidx[start, 0]
                done = t + op[v0, i, c, rem]                            # ending at the depot: S is all the rest
                if done < final[0]:
                    final[0], final[1], final[2], final[3] = done, 2, src, opj[v0, i, c, rem]
                for kb in range(c):
                    if not (rem >> kb) & 1:
                        continue
                    free = rem & ~(1 << kb)
                    sub = free
                    while sub:
                        for ending in range(3):                          # -> D, -> P, -> Q
                            var = vidx[start, ending]
                            if var < 0:
                                continue
                            target = 1 if ending == 0 else (0 if ending == 1 else 2)
                            v = t + op[var, i, kb, sub]
                            if v < value[target, kb + 1, u | sub | (1 << kb)]:
                                _improve(value, pred, target, u | sub | (1 << kb), kb + 1, v, (3, 2, 5)[ending], src,
                                         opj[var, i, kb, sub])
                        sub = (sub - 1) & free
                if walks:                           # ending where the truck has been: recovery only, -> D
                    for kb in range(c + 1):
                        if kb < c and not (u >> kb) & 1 or kb == c and walks < 2:
                            continue
                        var = vidx[start, 1 if served and kb < c else 0]     # no delivery where it has been
                        sub = rem if kb < c else (rem - 1) & rem       # at the depot: not the last operation
                        k = kb + 1 if kb < c else 0
                        while sub:
                            if k != i or sub & (sub - 1):              # a loop at i needs a truck node
                                v = t + op[var, i, kb, sub]
                                if v < value[1, k, u | sub]:
                                    _improve(value, pred, 1, u | sub, k, v, 3, src, opj[var, i, kb, sub])
                            sub = (sub - 1) & rem
