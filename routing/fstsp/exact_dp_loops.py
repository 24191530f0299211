"""The compiled loops of the exact dynamic programme (:mod:`routing.fstsp.exact_dp`): its tables and sweep."""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def tables(tau, sigma, c, served, holds, lag, rec, window, cand, flight, end):
    """Truck paths and the best operation of every (start, customer set, end), once per instance.

    An operation from i that serves S (the drone's customer j and the truck's
    path W = S − j) and ends at k takes the same time whenever it starts, so
    ``op[v, i, kb, S]`` is its least duration [s] over j (``inf`` if none is
    feasible) and ``opj[v, i, kb, S]`` that j, for the variants v = (phase at i,
    order at k): 0 = (D, delivery first), 1 = (D, recovery first), 2 = (P,
    delivery first), 3 = (P, recovery first); only v = 0 without truck service
    times (``served`` False).  kb = k − 1, kb = c for the end depot.
    ``last[i, W, kb]`` is the customer index of the last node of the best path
    i → W → k (-1 for W empty) and ``parent[i, W, l]`` the customer index
    before l + 1 on the best path from i through W ending at l + 1 (-1 after i).
    """
    full = 1 << c
    variants = 4 if served else 1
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
                    pending = v >= 2
                    serve_first = v % 2 == 0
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
                        if start + rec < op[v, i, kb, s]:
                            op[v, i, kb, s] = start + rec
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
def sweep(u0, u1, c, value, pred, final, tau, sigma, op, opj, block, has_block, served):
    """The transitions out of every state with U in u0 … u1 − 1 (see the module's description).

    ``final`` = [makespan, kind, source, j] of the best complete plan so far.  Without truck
    service times (``served`` False) a state P equals its state D, so only D states launch
    and an operation ends in D.
    """
    c1 = c + 1
    n = c + 2
    full = 1 << c
    for u in range(u0, u1):
        for node in range(1, c + 1):                                    # the delivery: P -> D
            _improve(value, pred, 1, u, node, value[0, node, u] + sigma[node], 0, u * n + node, -1)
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
        for ph in range(0 if served else 1, 2):
            for i in range(c + 1):
                t = value[ph, i, u]
                if t == np.inf:
                    continue
                src = (ph * full + u) * n + i
                if has_block:                                           # a block of round trips J at i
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
                first = 0 if ph == 1 else 2                             # variants of op at this phase
                done = t + op[first, i, c, rem]                         # ending at the depot: S is all the rest
                if done < final[0]:
                    final[0], final[1], final[2], final[3] = done, 2, src, opj[first, i, c, rem]
                for kb in range(c):
                    if not (rem >> kb) & 1:
                        continue
                    free = rem & ~(1 << kb)
                    sub = free
                    while sub:
                        for order in range(2 if served else 1):        # 0: delivery first (-> D), 1: recovery first (-> P)
                            v = t + op[first + order, i, kb, sub]
                            if v < value[1 - order, kb + 1, u | sub | (1 << kb)]:
                                _improve(value, pred, 1 - order, u | sub | (1 << kb), kb + 1, v, 3 - order, src,
                                         opj[first + order, i, kb, sub])
                        sub = (sub - 1) & free
