"""Energy of drone sorties: flight profiles from leg data, endurance windows, candidate tables.

A sortie ``(v, i, j, k)`` leaves the truck at ``i``, serves customer ``j``
and meets the truck at ``k``.  Its flight profile is take-off, cruise and
landing on leg i → j with the parcel on board, the ground service at ``j``,
then take-off, cruise and landing on leg j → k empty (``docs/formats.md``
§"Drone leg times", ``docs/energy-models.md``).  The *endurance window* ``End`` is the longest time from take-off to
touchdown the drone's energy model and battery allow, hovering (empty) at
``k`` while it waits for the truck (:meth:`EnergyModel.max_duration_s`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from truckdrone.energy.profile import FlightProfile, SegmentKind as K
from truckdrone.routing.problem import DroneType, Problem

_LEG_KINDS = np.array([K.CLIMB, K.CRUISE, K.DESCENT], dtype=np.int8)


def _leg_arrays(dtype: DroneType, frm: np.ndarray, to: np.ndarray, payload: np.ndarray):
    """Segment arrays (N, 3) of the legs frm → to."""
    drone = dtype.model.drone
    tt = dtype.takeoff_s[frm, to]
    ft = dtype.cruise_s[frm, to]
    lt = dtype.landing_s[frm, to]
    dist = dtype.distance_m[frm, to]
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.where(ft > 0, dist / np.where(ft > 0, ft, 1.0), 0.0)
    zeros = np.zeros_like(tt)
    duration = np.stack([tt, ft, lt], axis=-1)
    ground = np.stack([zeros, speed, zeros], axis=-1)
    vertical = np.stack([np.where(tt > 0, drone.takeoff_speed_m_s, 0.0), zeros,
                         np.where(lt > 0, -drone.landing_speed_m_s, 0.0)], axis=-1)
    load = np.repeat(np.asarray(payload, dtype=float)[..., None], 3, axis=-1)
    kind = np.broadcast_to(_LEG_KINDS, duration.shape)
    return kind, duration, ground, vertical, load


def route_flight_profile(problem: Problem, dtype: DroneType, stops: Sequence[np.ndarray]) -> FlightProfile:
    """Flight profiles of sorties visiting ``stops`` = (i, j₁, …, j_m, k), vectorised.

    Each element of ``stops`` is an integer array of length N (one entry per
    sortie).  The parcels of j₁ … j_m are all on board on the first leg and
    each is dropped at its customer, where the drone spends its service time.
    """
    stops = [np.atleast_1d(np.asarray(s, dtype=int)) for s in stops]
    customers = stops[1:-1]
    on_board = sum((problem.parcel_kg[c] for c in customers), np.zeros(stops[0].shape))
    parts = []
    for leg in range(len(stops) - 1):
        parts.append(_leg_arrays(dtype, stops[leg], stops[leg + 1], on_board))
        if leg < len(customers):
            n = stops[0].shape[0]
            parts.append((np.full((n, 1), K.SERVICE, np.int8), np.full((n, 1), float(dtype.service_time_s)),
                          np.zeros((n, 1)), np.zeros((n, 1)), np.zeros((n, 1))))
            on_board = np.maximum(on_board - problem.parcel_kg[customers[leg]], 0.0)
    kind, duration, ground, vertical, load = (np.concatenate([p[i] for p in parts], axis=-1) for i in range(5))
    return FlightProfile(kind=np.ascontiguousarray(kind), duration_s=duration, ground_speed_m_s=ground,
                         vertical_speed_m_s=vertical, payload_kg=load)


def endurance_s(problem: Problem, dtype: DroneType, stops: Sequence) -> np.ndarray:
    """Endurance window End [s] of each sortie through ``stops``; ``-inf`` where the energy is insufficient."""
    profile = route_flight_profile(problem, dtype, stops)
    return dtype.model.max_duration_s(profile, dtype.battery)


def flight_time_s(problem: Problem, dtype: DroneType, stops: Sequence) -> np.ndarray:
    """Take-off to touchdown without waiting: Σ τ' over the legs + σ' per customer [s]."""
    stops = [np.asarray(s, dtype=int) for s in stops]
    total = sum(dtype.time_s[stops[a], stops[a + 1]] for a in range(len(stops) - 1))
    return total + dtype.service_time_s * (len(stops) - 2)


def energy_j(problem: Problem, dtype: DroneType, stops: Sequence, hover_s=0.0) -> np.ndarray:
    """Energy of each sortie [J] with ``hover_s`` of hovering (empty) before the last landing.

    NaN for limit models, which have no power.
    """
    profile = route_flight_profile(problem, dtype, stops)
    model = dtype.model
    hover = model.hover_power_w(profile.final_payload_kg) * np.asarray(hover_s, dtype=float)
    return model.profile_energy_j(profile) + hover


class SortieTable:
    """Endurance windows and candidate masks of all single-customer sorties of one drone type.

    ``end[i, j, k]`` is End(i, j, k) [s] and ``flight[i, j, k]`` the flight time
    τ'(i, j) + σ' + τ'(j, k) [s]; computed once, vectorised over j and k for
    each launch node i.  ``candidate[i, j, k]`` applies the structural rules of
    ``docs/rules.md`` §"Sorties", capacity, eligibility and energy (End ≥ flight,
    or the rule's own endurance test).
    """

    def __init__(self, problem: Problem, dtype: DroneType):
        self.problem = problem
        self.dtype = dtype
        n = problem.parcel_kg.shape[0]
        c1 = problem.end_depot
        end = np.full((n, n, n), -np.inf)
        jj, kk = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        for i in range(n - 1):
            ii = np.full(jj.size, i)
            end[i] = endurance_s(problem, dtype, [ii, jj.ravel(), kk.ravel()]).reshape(n, n)
        self.end = end
        t = dtype.time_s
        self.flight = t[:, :, None] + dtype.service_time_s + t[None, :, :]
        idx = np.arange(n)
        structural = np.zeros((n, n, n), dtype=bool)
        structural[: n - 1, 1:c1, 1:] = True          # i in 0..c, j customer, k in 1..c+1
        structural[idx, idx, :] = False               # j != i
        structural[idx, :, idx] = False               # k != i
        structural[:, idx, idx] = False               # k != j
        if not problem.rules.allow_depot_round_trip:
            structural[0, :, c1] = False
        servable = problem.drone_eligible & (problem.parcel_kg <= dtype.capacity_kg + 1e-12)
        structural &= servable[None, :, None]
        structural[:, 0, :] = False
        structural[:, c1, :] = False
        self.candidate = structural & self.energy_ok(self.end, self.flight, problem.rules.endurance_window)

    def energy_ok(self, end, flight, window) -> np.ndarray:
        """Whether the endurance window admits the flight under the rules' endurance test."""
        if window == "flight_plus_recovery":
            return end >= flight + self.dtype.recovery_time_s - 1e-9
        if window == "launch_to_recovery_end":
            launch = np.full(end.shape[0], self.dtype.launch_time_s)
            return end >= flight + launch[:, None, None] + self.dtype.recovery_time_s - 1e-9
        return end >= flight - 1e-9


_TABLES: dict[tuple[int, int], SortieTable] = {}


def sortie_table(problem: Problem, dtype: DroneType) -> SortieTable:
    """The (cached) :class:`SortieTable` of ``dtype`` in ``problem``."""
    key = (id(problem), id(dtype))
    table = _TABLES.get(key)
    if table is None or table.problem is not problem or table.dtype is not dtype:
        if len(_TABLES) > 32:
            _TABLES.clear()
        table = _TABLES[key] = SortieTable(problem, dtype)
    return table
