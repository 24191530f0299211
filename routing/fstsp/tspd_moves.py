"""Compiled split labels and best giant-tour moves.

An arc of the split (:mod:`routing.fstsp.split`) depends on the tour's nodes
and a few arrays only when the drone's endurance is unlimited, a
flying-distance limit (:class:`energy.models.fixed.Unlimited`,
:class:`energy.models.fixed.FixedRange`, as in Agatz et al.'s TSP-D), or an
energy model whose windows End(i, j, k) the splitter holds as a table
(``Splitter.end_table``), so the labels of a tour and the best move of a node
are computed in compiled loops (numba) rather than batched numpy
(:meth:`routing.fstsp.split.Splitter.move_costs`).  The
moves and their order are those of :class:`routing.fstsp.tspd_search._Search`:
for each of the node's nearest neighbours within ``max_gap`` positions,
insertion just after it, just before it, a swap with it, and the 2-opt
reversal between them (arcs with a round trip included where the rules allow
them); each is priced exactly, by recomputing the split's
arcs near the change between the old forward and backward labels, and the
first of the cheapest is returned, which is what the batched pricing picks.
"""

from __future__ import annotations

import numba
import numpy as np

from truckdrone.energy.models.fixed import FixedRange, Unlimited

INSERT_AFTER, INSERT_BEFORE, SWAP, REVERSE = 0, 1, 2, 3
"""Kinds of move returned by :func:`best_move`."""


WINDOWS = {"takeoff_to_touchdown": 0, "flight_plus_recovery": 1, "launch_to_recovery_end": 2}


def arrays(splitter) -> tuple:
    """The arrays and constants the kernels read, from a :class:`routing.fstsp.split.Splitter`."""
    model = splitter.dtype.model
    assert isinstance(model, (Unlimited, FixedRange)) or splitter.end_table is not None
    range_m = np.inf if splitter.range_m is None else float(splitter.range_m)
    tabled = splitter.end_table is not None
    table = splitter.end_table if tabled else np.full((1, 1, 1), np.inf)
    loops = splitter.loop_end_table if tabled else np.full((1, 1), np.inf)
    return (np.ascontiguousarray(splitter.tau), np.ascontiguousarray(splitter.service),
            np.ascontiguousarray(splitter.fly), np.ascontiguousarray(splitter.dist),
            np.ascontiguousarray(splitter.s_l), np.ascontiguousarray(splitter.lag), splitter.s_r,
            splitter.sigma_drone, np.ascontiguousarray(splitter.servable), splitter.depot_round_trip,
            splitter.end_depot, range_m, np.ascontiguousarray(table), np.ascontiguousarray(loops), tabled,
            WINDOWS[splitter.window], splitter.round_trips, splitter.span)


@numba.njit(cache=True)
def _used(ti, flight, span_s, lag, s_l, s_r, window):
    """The time a sortie's endurance window counts [s] (``Splitter._used_s``)."""
    if window == 0:
        return span_s - lag[ti]
    if window == 1:
        return flight + s_r
    return (flight + s_l[0] if ti == 0 else span_s) + s_r


@numba.njit(cache=True)
def _row(w, length, out, scratch, rest, order, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1, range_m,
         table, loops, tabled, window, round_trips, span):
    """Arc costs ``out[d]`` (d = 1 … span) from the first of the nodes ``w`` (``length`` of them real),
    round trips included (``Splitter.band_windows``); ``scratch`` (4, span + 1), ``rest`` and ``order``
    (span + 1, integers) are scratch space."""
    _plain_row(w, length, out, scratch, order, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1,
               range_m, table, tabled, window, span)
    if not round_trips or length < 3 or span < 2:
        return
    ti, tj = w[0], w[1]
    if not servable[tj]:
        return
    if range_m < np.inf and 2.0 * dist[ti, tj] > range_m * (1 + 1e-12):
        return
    flight = fly[ti, tj] + fly[tj, ti] + sigma_d
    span_s = max(s_l[ti], lag[ti] + flight)
    if tabled and loops[ti, tj] < _used(ti, flight, span_s, lag, s_l, s_r, window) - 1e-9:
        return
    delay = max(span_s + s_r - service[ti], 0.0)
    rest_out = scratch[3]
    rest[0] = ti
    for x in range(2, length):
        rest[x - 1] = w[x]
    _plain_row(rest, length - 1, rest_out, scratch, order, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable,
               depot_rt, c1, range_m, table, tabled, window, span)
    for d in range(2, min(span, length - 1) + 1):
        v = delay + rest_out[d - 1]
        if v < out[d]:
            out[d] = v


@numba.njit(cache=True)
def _plain_row(w, length, out, scratch, order, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1,
               range_m, table, tabled, window, span):
    """Arc costs ``out[d]`` without round trips; rows 0-2 of ``scratch`` (4, span + 1) and ``order`` (span + 1,
    integers) are scratch space (leg times, detour changes, first flight legs).

    The drone node of an operation (i, k) is the best of the nodes between them.  A candidate's
    operation lasts at least the truck's path without it, that is the whole path plus the candidate's
    (non-positive) detour change, so the candidates are tried by that change, largest saving first, and
    the scan of one k stops once the bound reaches the best operation found: the least is exact.
    """
    out[:] = np.inf
    if length < 2:
        return
    ti = w[0]
    top = min(span, length - 1)
    prefix = 0.0
    scratch[0, 0] = 0.0
    for x in range(top):
        prefix += tau[w[x], w[x + 1]] + service[w[x + 1]]
        scratch[0, x + 1] = prefix
    out[1] = scratch[0, 1]
    candidates = 0
    for d in range(2, top + 1):
        e = d - 1                                    # t_{d-1} may be the drone node from now on
        tj = w[e]
        if servable[tj]:
            change = tau[w[e - 1], w[e + 1]] - tau[w[e - 1], tj] - tau[tj, w[e + 1]] - service[tj]
            scratch[1, e] = change
            scratch[2, e] = fly[ti, tj]
            at = candidates
            while at > 0 and scratch[1, order[at - 1]] > change:
                order[at] = order[at - 1]
                at -= 1
            order[at] = e
            candidates += 1
        tk = w[d]
        if not depot_rt and ti == 0 and tk == c1:
            continue
        base = scratch[0, d] - service[tk]
        best = np.inf
        for q in range(candidates):
            e = order[q]
            truck = base + scratch[1, e]
            if s_l[ti] + truck + s_r + service[tk] >= best:
                break                                # the rest save less: none is shorter
            tj = w[e]
            if range_m < np.inf and dist[ti, tj] + dist[tj, tk] > range_m * (1 + 1e-12):
                continue
            flight = scratch[2, e] + fly[tj, tk] + sigma_d
            span_s = max(s_l[ti] + truck, lag[ti] + flight)
            if tabled and table[ti, tj, tk] < _used(ti, flight, span_s, lag, s_l, s_r, window) - 1e-9:
                continue                             # the energy model's window End(i, j, k)
            op = span_s + s_r + service[tk]
            if op < best:
                best = op
        out[d] = best


@numba.njit(cache=True)
def labels(tour, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1, range_m, table, loops,
           tabled, window, round_trips, span):
    """Forward and backward labels of ``tour`` [s] (:meth:`routing.fstsp.split.Splitter.labels`) and its
    arc costs ``rows[r, d]`` (position r to r + d)."""
    last = len(tour) - 1
    rows = np.empty((last, span + 1))
    _fill_rows(tour, rows, 0, last - 1, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1,
               range_m, table, loops, tabled, window, round_trips, span)
    return _sweep(rows, last, span)


@numba.njit(cache=True)
def relabel(tour, rows, a, b, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1, range_m, table,
            loops, tabled, window, round_trips, span):
    """:func:`labels` of ``tour`` from ``rows``, the arcs of a tour that differs from it only on positions
    ``a`` … ``b``: only the arcs that start within ``span`` positions before ``a`` up to ``b`` are recomputed
    (in ``rows``, which is returned)."""
    last = len(tour) - 1
    _fill_rows(tour, rows, max(a - span, 0), min(b, last - 1), tau, service, fly, dist, s_l, lag, s_r, sigma_d,
               servable, depot_rt, c1, range_m, table, loops, tabled, window, round_trips, span)
    return _sweep(rows, last, span)


@numba.njit(cache=True)
def _fill_rows(tour, rows, lo, hi, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1, range_m,
               table, loops, tabled, window, round_trips, span):
    """``rows[r]`` for r = lo … hi: the arcs of ``tour`` from position r."""
    last = len(tour) - 1
    w = np.zeros(span + 1, dtype=np.int64)
    scratch = np.empty((4, span + 1))
    rest = np.zeros(span + 1, dtype=np.int64)
    order = np.zeros(span + 1, dtype=np.int64)
    for r in range(lo, hi + 1):
        length = min(last - r, span) + 1
        for x in range(length):
            w[x] = tour[r + x]
        _row(w, length, rows[r], scratch, rest, order, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt,
             c1, range_m, table, loops, tabled, window, round_trips, span)


@numba.njit(cache=True)
def _sweep(rows, last, span):
    """The forward and backward labels of a tour from its arcs; and the arcs."""
    forward = np.full(last + 1, np.inf)
    forward[0] = 0.0
    for k in range(1, last + 1):
        best = np.inf
        for i in range(max(k - span, 0), k):
            v = forward[i] + rows[i, k - i]
            if v < best:
                best = v
        forward[k] = best
    backward = np.full(last + 1, np.inf)
    backward[last] = 0.0
    for p in range(last - 1, -1, -1):
        best = np.inf
        for d in range(1, min(span, last - p) + 1):
            v = rows[p, d] + backward[p + d]
            if v < best:
                best = v
        backward[p] = best
    return forward, backward, rows


@numba.njit(cache=True)
def _price(tour, kind, p, x, a, b, forward, backward, old, buf, rows, src, f, w, scratch, rest, order, tau, service, fly,
           dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1, range_m, table, loops, tabled, window, round_trips,
           span):
    """Split cost of ``tour`` changed by one move on positions a … b (see :func:`best_move`).

    An arc whose nodes all keep their order, shifted by s positions, costs what the arc s
    positions away cost before (``old``, the current tour's arcs): it is read, not recomputed.
    """
    last = len(tour) - 1
    r0 = max(a - span, 0)
    k1 = min(b + span, last)
    top = min(k1 + span, last)
    for q in range(r0, top + 1):                     # the changed tour on r0 … top
        at = q
        if a <= q <= b:
            if kind == INSERT_AFTER or kind == INSERT_BEFORE:
                if p < x:                            # u moves right, to x: a = p, b = x
                    at = q + 1 if q < b else p
                else:                                # u moves left, to x: a = x, b = p
                    at = p if q == a else q - 1
            elif kind == SWAP:
                at = b if q == a else (a if q == b else q)
            else:
                at = a + b - q
        buf[q - r0] = tour[at]
    for r in range(r0, k1):
        shift = -9
        if r > b:
            shift = 0
        elif kind == INSERT_AFTER or kind == INSERT_BEFORE:
            if p < x and r >= p and r + span <= x - 1:
                shift = 1
            elif x < p and r >= x + 1 and r + span <= p:
                shift = -1
        elif kind == SWAP and r > a and r + span < b:
            shift = 0
        if shift != -9 and r + shift + span <= last and r + span <= last:
            src[r - r0] = r + shift
            continue
        src[r - r0] = -1
        length = min(last - r, span) + 1
        for y in range(length):
            w[y] = buf[r + y - r0]
        _row(w, length, rows[r - r0], scratch, rest, order, tau, service, fly, dist, s_l, lag, s_r, sigma_d, servable,
             depot_rt, c1, range_m, table, loops, tabled, window, round_trips, span)
    for k in range(r0, a):
        f[k - r0] = forward[k]
    if a == 0:
        f[0] = 0.0
    for k in range(max(a, 1), k1 + 1):
        best = np.inf
        for i in range(max(k - span, r0), k):
            s = src[i - r0]
            v = f[i - r0] + (rows[i - r0, k - i] if s < 0 else old[s, k - i])
            if v < best:
                best = v
        f[k - r0] = best
    best = np.inf
    for q in range(b + 1, k1 + 1):
        v = f[q - r0] + backward[q]
        if v < best:
            best = v
    return best


@numba.njit(cache=True)
def best_move(tour, pos, u, near, max_gap, forward, backward, old, tau, service, fly, dist, s_l, lag, s_r, sigma_d,
              servable, depot_rt, c1, range_m, table, loops, tabled, window, round_trips, span):
    """The cheapest move of node ``u``: (split cost [s], kind, position p of u, target, moves priced).

    ``forward``, ``backward`` and ``old`` are the labels and arcs of ``tour`` (:func:`labels`).

    Kinds: :data:`INSERT_AFTER` / :data:`INSERT_BEFORE` (u ends at position ``target``),
    :data:`SWAP` (with the node at ``target``), :data:`REVERSE` (the positions p + 1 … target,
    or target + 1 … p); :func:`apply_move` makes the tour.  Cost ``inf`` when no move applies.
    """
    last = len(tour) - 1
    size = 2 * max_gap + 4 * span + 4
    buf = np.zeros(size, dtype=np.int64)
    rows = np.empty((size, span + 1))
    f = np.empty(size)
    src = np.empty(size, dtype=np.int64)
    w = np.zeros(span + 1, dtype=np.int64)
    scratch = np.empty((4, span + 1))
    rest = np.zeros(span + 1, dtype=np.int64)
    order = np.zeros(span + 1, dtype=np.int64)
    p = pos[u]
    best, best_kind, best_x = np.inf, -1, -1
    priced = 0
    inserted = np.full(2 * len(near[u]), -1, dtype=np.int64)   # positions u was already priced at
    n_inserted = 0
    for v in near[u]:
        q = pos[v]
        if abs(p - q) > max_gap:
            continue
        qq = q if q < p else q - 1                   # v's position once u is out
        for kind in (INSERT_AFTER, INSERT_BEFORE, SWAP, REVERSE):
            if kind == INSERT_AFTER or kind == INSERT_BEFORE:
                x = qq + 1 if kind == INSERT_AFTER else qq
                if x == p:
                    continue
                seen = False                         # after v = before v's successor: the same tour
                for y in range(n_inserted):
                    if inserted[y] == x:
                        seen = True
                if seen:
                    continue
                inserted[n_inserted] = x
                n_inserted += 1
                lo, hi = min(p, x), max(p, x)
            elif kind == SWAP:
                x, lo, hi = q, min(p, q), max(p, q)
            else:
                x = q
                lo, hi = (p + 1, q) if p < q else (q + 1, p)
                if hi - lo < 1 or hi >= last:
                    continue
            cost = _price(tour, kind, p, x, lo, hi, forward, backward, old, buf, rows, src, f, w, scratch, rest, order, tau,
                          service, fly, dist, s_l, lag, s_r, sigma_d, servable, depot_rt, c1, range_m, table, loops,
                          tabled, window, round_trips, span)
            priced += 1
            if cost < best:
                best, best_kind, best_x = cost, kind, x
    return best, best_kind, p, best_x, priced


def apply_move(tour: np.ndarray, kind: int, p: int, x: int) -> tuple[np.ndarray, int, int]:
    """The tour after a move of :func:`best_move`, and the first and last positions it changed."""
    if kind in (INSERT_AFTER, INSERT_BEFORE):
        u = tour[p]
        new = np.insert(np.delete(tour, p), x, u)
        return new, min(p, x), max(p, x)
    new = tour.copy()
    if kind == SWAP:
        new[p], new[x] = new[x], new[p]
        return new, min(p, x), max(p, x)
    lo, hi = (p + 1, x) if p < x else (x + 1, p)
    new[lo:hi + 1] = new[lo:hi + 1][::-1]
    return new, lo, hi
