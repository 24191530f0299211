"""The table of every single-customer sortie of a drone type: endurance windows, flight times, candidates.

``SortieTable(problem, dtype)`` evaluates every (i, j, k) once, vectorised over
j and k for each launch node i, with the energy functions of
:mod:`routing.sorties` at the leg speeds of the type's speed policy
(:mod:`routing.speeds`).
"""

from __future__ import annotations

import os

import numpy as np

from truckdrone.energy.errors import InputError
from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.specs import Battery
from truckdrone.routing.problem import DroneType, Problem
from truckdrone.routing.sorties import endurance_s, flight_time_s, leg_flights
from truckdrone.routing.speeds import SortieSpeeds, leg_speeds, policy_speeds

_CHUNK = 200_000
"""Sorties per frontier computation (bounds its memory to some hundred MB)."""


DEFAULT_MEMORY_GIB = 8.0
"""Memory a sortie table may take unless ``TRUCKDRONE_MAX_MEMORY_GIB`` (``--max-memory``) says otherwise [GiB]."""

BYTES_PER_SORTIE = 18
"""Bytes per (i, j, k) while a table is built: ``end``, ``flight`` (8 each), masks (1 each)."""


def memory_budget_bytes() -> float:
    """The memory budget of one sortie table [bytes]: ``TRUCKDRONE_MAX_MEMORY_GIB`` or :data:`DEFAULT_MEMORY_GIB`."""
    raw = os.environ.get("TRUCKDRONE_MAX_MEMORY_GIB", "")
    try:
        gib = float(raw) if raw else DEFAULT_MEMORY_GIB
    except ValueError:
        raise InputError(f"TRUCKDRONE_MAX_MEMORY_GIB: expected a number of GiB, got {raw!r}") from None
    if not gib > 0:
        raise InputError(f"TRUCKDRONE_MAX_MEMORY_GIB: must be positive, got {raw!r}")
    return gib * 2 ** 30


class SortieTable:
    """Endurance windows and candidate masks of all single-customer sorties of one drone type.

    ``end[i, j, k]`` is End(i, j, k) [s] and ``flight[i, j, k]`` the flight time
    τ'(i, j) + σ' + τ'(j, k) [s]; computed once, vectorised over j and k for
    each launch node i.  Under a speed policy (:class:`routing.problem.Speeds`)
    the legs fly at the policy's speeds; under a chosen one (``variable``,
    ``endurance``) ``flight`` is the shortest flight and ``end`` the longest
    window the battery allows at any speeds (:class:`routing.speeds.SortieSpeeds`; with ``relaxed``, its
    bounds over continuous speeds).  ``candidate[i, j, k]`` applies the structural rules of
    ``docs/rules.md`` §"Sorties", capacity, eligibility and energy (End ≥ flight,
    or the rule's own endurance test).  Under rules that allow round trips
    (:attr:`routing.problem.Rules.allow_return_to_launch`), ``loop_end[i, j]``,
    ``loop_flight[i, j]`` and ``loop_candidate[i, j]`` hold the same for the
    round trip i → j → i (launch node i = 0..c, the start depot included);
    otherwise ``loop_candidate`` is all False.
    """

    def __init__(self, problem: Problem, dtype: DroneType, relaxed: bool = False):
        self.problem = problem
        self.dtype = dtype
        self.relaxed = relaxed
        n = problem.parcel_kg.shape[0]
        need, budget = BYTES_PER_SORTIE * float(n) ** 3, memory_budget_bytes()
        if need > budget:
            raise InputError(f"sortie table: {n} nodes need {need / 2 ** 30:.3g} GiB ({n}³ single-customer "
                             f"sorties), over the memory budget of {budget / 2 ** 30:.3g} GiB (--max-memory GIB)")
        c1 = problem.end_depot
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
        jj, kk = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        if self._chosen:                              # only the structural sorties are priced
            end = np.full((n, n, n), -np.inf)
            flight = np.full((n, n, n), np.inf)
            i, j, k = np.nonzero(structural)
            for a in range(0, i.size, _CHUNK):
                part = slice(a, a + _CHUNK)
                end[i[part], j[part], k[part]], flight[i[part], j[part], k[part]] = self._windows(
                    [i[part], j[part], k[part]])
        else:                                         # every row is written (a full pass costs seconds at 500 nodes)
            end = np.empty((n, n, n))
            flight = np.empty((n, n, n))
            end[n - 1], flight[n - 1] = -np.inf, np.inf   # the end depot launches nothing
            if self._separable:
                self._leg_windows(end, flight)
            else:
                for i in range(n - 1):
                    end[i], flight[i] = (x.reshape(n, n) for x in self._windows(
                        [np.full(jj.size, i), jj.ravel(), kk.ravel()]))
        self.end = end
        self.flight = flight
        window = problem.rules.endurance_window
        for i in range(n):                            # row by row: no n³ temporaries
            structural[i] &= self.energy_ok(end[i:i + 1], flight[i:i + 1], window)[0]
        self.candidate = structural
        self.loop_end = np.full((n, n), -np.inf)
        self.loop_flight = np.full((n, n), np.inf)
        self.loop_candidate = np.zeros((n, n), dtype=bool)
        if problem.rules.allow_return_to_launch:
            loops = np.zeros((n, n), dtype=bool)
            loops[: n - 1, 1:c1] = servable[None, 1:c1]
            loops[idx, idx] = False
            i, j = np.nonzero(loops)
            if i.size:
                self.loop_end[i, j], self.loop_flight[i, j] = self._windows([i, j, i])
            self.loop_candidate = loops & self.energy_ok(self.loop_end[:, :, None], self.loop_flight[:, :, None],
                                                         problem.rules.endurance_window)[:, :, 0]

    @property
    def _chosen(self) -> bool:
        return self.dtype.speeds is not None and self.dtype.speeds.policy in ("variable", "endurance")

    @property
    def _separable(self) -> bool:
        """Whether End(i, j, k) follows from the energies of the two legs (:meth:`_leg_windows`).

        So it does for legs flown at tabulated times or at a fixed policy's speeds (which depend on the
        leg's payload only), a model whose power is a function
        of each segment's state (the base class's ``segment_power_w``,
        ``hover_power_w`` and ``max_duration_s``) and an energy-budget battery
        (:class:`energy.specs.Battery`); a SoC-aware battery depends on the
        order of the segments, a limit model has its own test.
        """
        base = EnergyModel
        model = type(self.dtype.model)
        return (not self._chosen and type(self.dtype.battery) is Battery
                and all(getattr(model, m) is getattr(base, m) for m in ("segment_power_w", "hover_power_w",
                                                                          "max_duration_s", "profile_energy_j")))

    def _leg_windows(self, end: np.ndarray, flight: np.ndarray) -> None:
        """Fill ``end`` and ``flight`` from per-leg energies: 2 n² leg evaluations instead of n³ sorties.

        A single-customer sortie i → j → k flies leg i → j with j's parcel and
        leg j → k empty, and the service at j draws no power, so its energy is
        E_out(i, j) + E_back(j, k); End is its flight time plus the time the
        battery's remaining energy lets it hover empty (as
        :meth:`energy.models.base.EnergyModel.max_duration_s` computes for the
        whole profile; a test checks the two agree).
        """
        problem, dtype = self.problem, self.dtype
        n = end.shape[0]
        frm, to = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
        loaded, empty = problem.parcel_kg[to], np.zeros(frm.size)
        e_out, t_out = (x.reshape(n, n) for x in leg_flights(dtype, frm, to, loaded, leg_speeds(dtype, loaded)))
        e_back, t_back = (x.reshape(n, n) for x in leg_flights(dtype, frm, to, empty, leg_speeds(dtype, empty)))
        hover = dtype.model.hover_power_w(0.0)
        ones = np.ones(1)
        for i in range(n - 1):
            flight[i] = t_out[i][:, None] + float(dtype.service_time_s) + t_back
            used = e_out[i][:, None] + e_back
            end[i] = flight[i] + dtype.battery.reserve_time_s(used[..., None], ones, hover)

    def _windows(self, stops) -> tuple[np.ndarray, np.ndarray]:
        """End [s] and flight time [s] of the sorties ``stops`` = (i, j, k) under the type's speed policy."""
        problem, dtype = self.problem, self.dtype
        if self._chosen:
            frontier = SortieSpeeds(problem, dtype, stops, self.relaxed)
            return frontier.window_s, frontier.flight_s
        if dtype.speeds is not None:
            speeds = policy_speeds(problem, dtype, stops)
            return (endurance_s(problem, dtype, stops, speeds), flight_time_s(problem, dtype, stops, speeds))
        return endurance_s(problem, dtype, stops), flight_time_s(problem, dtype, stops)

    def energy_ok(self, end, flight, window) -> np.ndarray:
        """Whether the endurance window admits the flight under the rules' endurance test."""
        if window == "flight_plus_recovery":
            return end >= flight + self.dtype.recovery_time_s - 1e-9
        if window == "launch_to_recovery_end":
            launch = np.full(end.shape[0], self.dtype.launch_time_s)
            return end >= flight + launch[:, None, None] + self.dtype.recovery_time_s - 1e-9
        return end >= flight - 1e-9


_TABLES: dict[tuple[int, int, bool], SortieTable] = {}


def sortie_table(problem: Problem, dtype: DroneType, relaxed: bool = False) -> SortieTable:
    """The (cached) :class:`SortieTable` of ``dtype`` in ``problem`` (``relaxed``: see :class:`SortieTable`)."""
    key = (id(problem), id(dtype), relaxed)
    table = _TABLES.get(key)
    if table is None or table.problem is not problem or table.dtype is not dtype:
        if len(_TABLES) > 32:
            _TABLES.clear()
        table = _TABLES[key] = SortieTable(problem, dtype, relaxed)
    return table
