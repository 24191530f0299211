"""The truck-only tour: the exact solver's first incumbent (every customer served by the truck).

Held–Karp dynamic programme over (visited set, last customer) on the directed
truck times, vectorised over the last customer, for up to
:data:`HELD_KARP_MAX` customers; nearest neighbour beyond (the exact solver
only needs *a* feasible plan to start from).
"""

from __future__ import annotations

import numpy as np

from truckdrone.routing.problem import Problem

HELD_KARP_MAX = 14
"""Largest number of customers solved by Held–Karp (2^14 × 14 × 14 steps)."""


def held_karp(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shortest paths from node 0 through every subset of customers.

    Parameters
    ----------
    tau : ndarray (c + 2, c + 2)
        Directed travel times; customers are 1..c.

    Returns
    -------
    cost, parent : ndarray (2^c, c)
        ``cost[mask, j]``: shortest path 0 → (every customer of ``mask``) ending
        at customer j + 1 (bit j of ``mask``); ``parent`` the customer before it
        (-1 after the depot).
    """
    c = tau.shape[0] - 2
    c1 = c + 1
    inner = tau[1:c1, 1:c1]                      # customer -> customer, index 0..c-1
    full = 1 << c
    cost = np.full((full, c), np.inf)
    parent = np.full((full, c), -1, dtype=np.int64)
    for j in range(c):
        cost[1 << j, j] = tau[0, j + 1]
    for mask in range(1, full):
        row = cost[mask]
        if not np.isfinite(row).any():
            continue
        # extend every last customer j of `mask` by every customer not in it
        cand = row[:, None] + inner                  # (last j, next b)
        best_last = np.argmin(cand, axis=0)
        best = cand[best_last, np.arange(c)]
        for b in range(c):
            if mask >> b & 1:
                continue
            nxt = mask | (1 << b)
            if best[b] < cost[nxt, b]:
                cost[nxt, b] = best[b]
                parent[nxt, b] = best_last[b]
    return cost, parent


def truck_only_tour(problem: Problem) -> tuple[int, ...]:
    """A shortest truck route 0 → all customers → c + 1 (optimal up to :data:`HELD_KARP_MAX` customers)."""
    c = problem.n_customers
    c1 = problem.end_depot
    tau = np.asarray(problem.truck_time_s, dtype=float)
    if c == 0:
        return (0, c1)
    if c > HELD_KARP_MAX:
        return _nearest_neighbour(tau, c)
    cost, parent = held_karp(tau)
    full = 1 << c
    total = cost[full - 1] + tau[1:c1, c1]
    last = int(np.argmin(total))
    route, mask = [], full - 1
    while last >= 0:
        route.append(last + 1)
        prev = int(parent[mask, last])
        mask ^= 1 << last
        last = prev
    return (0, *reversed(route), c1)


def _nearest_neighbour(tau: np.ndarray, c: int) -> tuple[int, ...]:
    route, left = [0], set(range(1, c + 1))
    while left:
        nxt = min(left, key=lambda b: tau[route[-1], b])
        route.append(nxt)
        left.remove(nxt)
    return (*route, c + 1)


def chain_lower_bound(problem: Problem, drone_cost_s: dict[int, float]) -> float:
    """A lower bound of the makespan from the truck's chain alone [s].

    The truck drives a route through some set T of customers, spends its
    service time at each, and the driver spends at least ``drone_cost_s[j]``
    (the cheapest launch plus recovery he must do for a sortie serving j) on
    every other customer.  Minimised over T by Held–Karp; ``0`` beyond
    :data:`HELD_KARP_MAX` customers.

    Parameters
    ----------
    drone_cost_s : dict
        Customer -> least time the truck's chain spends on a sortie serving it;
        customers no drone can serve are absent.
    """
    c = problem.n_customers
    c1 = problem.end_depot
    if c > HELD_KARP_MAX:
        return 0.0
    tau = np.asarray(problem.truck_time_s, dtype=float)
    service = np.asarray(problem.truck_service_s, dtype=float)[1:c1]
    if c == 0:
        return float(tau[0, c1])
    cost, _ = held_karp(tau)
    masks = np.arange(1 << c)
    bits = (masks[:, None] >> np.arange(c)[None, :]) & 1
    drone = np.array([drone_cost_s.get(j + 1, np.inf) for j in range(c)])
    off_truck = np.where(bits == 0, drone[None, :], 0.0).sum(axis=1)
    on_truck = (bits * service[None, :]).sum(axis=1)
    closed = np.min(cost + tau[1:c1, c1][None, :], axis=1)
    total = closed + on_truck + off_truck
    total[0] = tau[0, c1] + drone.sum()
    return float(np.min(total))
