"""Delivery tasks on one battery: SoC sequences, battery-aware speeds and task order.

Baek et al. (2018), §4.2.4 and §5.2: a drone flies tasks τ = (w, d) one after
another from a depot on one battery (each task is eq. 8: out with the
payload, back empty).  For each task, in order, the speed is chosen greedily
— the one with the smallest SoC drop at the current SoC (battery-aware) or
the smallest energy (battery-agnostic, "traditional") — and the SoC carries
over to the next task.  The order matters for a non-ideal battery; the paper
finds heaviest-longest-first best.

:class:`TaskPlanner` does this for any energy model and any battery with a
SoC (:func:`energy.soc.soc_battery`).  :meth:`TaskPlanner.fly` simulates one
order with the battery itself; order searches score many orders at once
through the table of :mod:`energy.task_table` (exhaustive up to
:data:`EXHAUSTIVE_MAX_TASKS` tasks, local search beyond).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.soc import soc_battery
from truckdrone.energy.task_table import DEFAULT_SOC_GRID, PAPER_SPEEDS_M_S, SocTable, task_profile

EXHAUSTIVE_MAX_TASKS = 8
"""Largest task set whose orders are all enumerated (8! = 40 320)."""

SEARCH_MAX_TASKS = 200
"""Most tasks whose best or worst order is searched for (``best_order``: memory and time grow as n³)."""

SPEED_RULES = ("battery", "energy")


@dataclass(frozen=True)
class DeliveryTask:
    """One delivery from the depot: a payload [kg] flown out ``distance_m`` [m], then back empty."""

    name: str
    payload_kg: float
    distance_m: float

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise SpecError("task", "needs a non-empty name")
        if not (isinstance(self.payload_kg, (int, float)) and math.isfinite(self.payload_kg) and self.payload_kg >= 0):
            raise SpecError("payload_kg", f"task {self.name}: must be a non-negative number, got {self.payload_kg!r}")
        if not (isinstance(self.distance_m, (int, float)) and math.isfinite(self.distance_m) and self.distance_m > 0):
            raise SpecError("distance_m", f"task {self.name}: must be a positive number, got {self.distance_m!r}")


def heaviest_longest_first(tasks) -> list[int]:
    """Indices of ``tasks`` by decreasing payload, then decreasing distance (Baek et al. §5.2.1)."""
    return sorted(range(len(tasks)), key=lambda i: (-tasks[i].payload_kg, -tasks[i].distance_m, i))


@dataclass(frozen=True)
class TaskRun:
    """One task as flown: speed [m/s], drone-side energy [Wh], SoC before and after (fractions)."""

    task: str
    speed_m_s: float
    energy_wh: float
    soc_before: float
    soc_after: float
    completed: bool


@dataclass(frozen=True)
class SequenceResult:
    """An order of tasks flown on one battery.

    ``runs`` stops at the task during which the battery is exhausted (its
    ``soc_after`` is the SoC at cut-off); ``exhausted_during`` names it.
    """

    order: list[str]
    runs: list[TaskRun]
    final_soc: float
    exhausted: bool
    exhausted_during: str | None

    def to_dict(self) -> dict:
        """The JSON document of ``truckdrone energy tasks`` (``docs/cli.md`` §"energy")."""
        return {"order": list(self.order),
                "tasks": [{k: v for k, v in asdict(r).items() if k != "completed"} for r in self.runs],
                "final_soc": self.final_soc, "exhausted": self.exhausted,
                "exhausted_during": self.exhausted_during}


class TaskPlanner:
    """Speeds, SoC sequences and orders of a task set for one drone model and battery.

    Parameters
    ----------
    model : EnergyModel
        The drone's energy model (e.g. ``baek`` on the ``ar-drone-2`` preset).
    battery : LipoBattery or Battery
        A SoC-aware battery, or the ideal :class:`~energy.specs.Battery`
        (energy counting).
    tasks : sequence of DeliveryTask
    speeds_m_s : array_like
        Candidate cruise speeds [m/s] (default the paper's 1–11 m/s grid);
        speeds the drone cannot fly with a payload are skipped.
    soc_grid : array_like
        Starting-SoC grid of the order-search table.
    speed_rule : {"battery", "energy"}
        Smallest SoC drop at the current SoC (battery-aware), or smallest
        drone-side energy (battery-agnostic).
    initial_soc : float
        SoC when the first task starts.
    carry_rc : bool
        In :meth:`fly`, start each task from the RC state the previous one
        left (default False: the pack rests between tasks, as in the paper's
        per-task table).
    """

    def __init__(self, model, battery, tasks, speeds_m_s=PAPER_SPEEDS_M_S, soc_grid=DEFAULT_SOC_GRID,
                 speed_rule: str = "battery", initial_soc: float = 1.0, carry_rc: bool = False):
        if speed_rule not in SPEED_RULES:
            raise SpecError("speed_rule", f"must be one of {', '.join(SPEED_RULES)}, got {speed_rule!r}")
        if not (0.0 < initial_soc <= 1.0):
            raise SpecError("initial_soc", f"must lie in (0, 1], got {initial_soc!r}")
        self.tasks = list(tasks)
        if not self.tasks:
            raise SpecError("tasks", "needs at least one task")
        names = [t.name for t in self.tasks]
        if len(set(names)) != len(names):
            raise SpecError("tasks", "task names must be unique")
        self.model = model
        self.battery = soc_battery(battery)
        self.speeds_m_s = np.unique(np.asarray(speeds_m_s, dtype=float))
        self.speed_rule = speed_rule
        self.initial_soc = float(initial_soc)
        self.carry_rc = carry_rc
        payload = np.array([t.payload_kg for t in self.tasks])
        distance = np.array([t.distance_m for t in self.tasks])
        self._powers, self._durations = task_profile(model, payload[:, None], distance[:, None],
                                                     self.speeds_m_s[None, :])
        self.energy_wh = np.sum(self._powers * self._durations, axis=-1) / 3600.0   # (n, V), inf: too fast
        if not np.isfinite(self.energy_wh).any(axis=1).all():
            bad = names[int(np.argmin(np.isfinite(self.energy_wh).any(axis=1)))]
            raise SpecError("payload_kg", f"task {bad}: the drone cannot fly at any candidate speed")
        self._table: SocTable | None = None
        self._soc_grid = soc_grid
        self._payload, self._distance = payload, distance

    # --- speeds ------------------------------------------------------------------------------------
    def energy_optimal_speed(self, task: int) -> float:
        """Battery-agnostic speed of task index ``task``: least drone-side energy [m/s]."""
        return float(self.speeds_m_s[np.argmin(self.energy_wh[task])])

    def _delta_direct(self, task: int, soc: float, state=None):
        """SoC drop at every speed from ``soc`` (inf: infeasible), and the discharge results."""
        flyable = np.isfinite(self.energy_wh[task])
        powers = np.where(flyable[:, None], self._powers[task], 0.0)
        if state is not None:
            run = self.battery.discharge(powers, self._durations[task], state=state)
        else:
            run = self.battery.discharge(powers, self._durations[task], soc=soc)
        delta = np.where(run.feasible & flyable, soc - run.soc, np.inf)
        return delta, run

    def battery_optimal_speed(self, task: int, soc: float = 1.0) -> float:
        """Battery-aware speed of task index ``task`` at starting SoC ``soc``: least SoC drop [m/s].

        NaN when the task cannot be completed from ``soc`` at any speed.
        """
        delta, _ = self._delta_direct(task, soc)
        return float(self.speeds_m_s[np.argmin(delta)]) if np.isfinite(delta).any() else math.nan

    def _choose(self, task: int, delta: np.ndarray) -> int:
        if self.speed_rule == "energy" or not np.isfinite(delta).any():
            return int(np.argmin(self.energy_wh[task]))
        return int(np.argmin(delta))

    # --- one order ----------------------------------------------------------------------------------
    def order_indices(self, order) -> list[int]:
        """Task indices of ``order`` (task names or indices); it must name every task once."""
        by_name = {t.name: i for i, t in enumerate(self.tasks)}
        out = []
        for item in order:
            if isinstance(item, str):
                if item not in by_name:
                    raise SpecError("order", f"unknown task {item!r}")
                out.append(by_name[item])
            else:
                out.append(int(item))
        if sorted(out) != list(range(len(self.tasks))):
            raise SpecError("order", "must name every task exactly once")
        return out

    def fly(self, order=None) -> SequenceResult:
        """Fly the tasks in ``order`` (indices or names; default as given), simulating the battery."""
        idx = self.order_indices(range(len(self.tasks)) if order is None else order)
        soc, state, runs = self.initial_soc, None, []
        for k in idx:
            delta, run = self._delta_direct(k, soc, state if self.carry_rc else None)
            j = self._choose(k, delta)
            completed = bool(np.isfinite(delta[j]))
            after = float(soc - delta[j]) if completed else float(np.asarray(run.soc)[j])
            runs.append(TaskRun(self.tasks[k].name, float(self.speeds_m_s[j]), float(self.energy_wh[k, j]),
                                float(soc), after, completed))
            if not completed:
                return SequenceResult([self.tasks[i].name for i in idx], runs, after, True, self.tasks[k].name)
            soc = after
            if self.carry_rc and hasattr(run, "state"):
                state = type(run.state)(*(np.asarray(a)[j] for a in (run.state.soc, run.state.v_ts, run.state.v_tl)))
        return SequenceResult([self.tasks[i].name for i in idx], runs, soc, False, None)

    # --- many orders through the table ---------------------------------------------------------------
    @property
    def table(self) -> SocTable:
        """The ΔSoC table over the tasks' payloads and distances (built on first use)."""
        if self._table is None:
            self._table = SocTable.build(self.model, self.battery, self._payload,
                                         self._distance, self.speeds_m_s, self._soc_grid)
            iw = np.searchsorted(self._table.payloads_kg, self._payload)
            idd = np.searchsorted(self._table.distances_m, self._distance)
            self._task_delta = self._table.delta_soc[iw, idd]                      # (n, V, S)
        return self._table

    def score_orders(self, orders) -> tuple[np.ndarray, np.ndarray]:
        """Greedy sequence of many orders at once via the table.

        Parameters
        ----------
        orders : array_like of int, shape (P, n)

        Returns
        -------
        completed : ndarray of int, shape (P,)
            Tasks completed before the battery is exhausted.
        final_soc : ndarray, shape (P,)
            SoC after the last completed task.
        """
        grid = self.table.soc_grid
        orders = np.asarray(orders, dtype=int)
        soc = np.full(orders.shape[0], self.initial_soc)
        alive = np.ones(orders.shape[0], bool)
        completed = np.zeros(orders.shape[0], int)
        energy_choice = np.argmin(self.energy_wh, axis=1)
        for step in range(orders.shape[1]):
            k = orders[:, step]
            i = np.clip(np.searchsorted(grid, soc, side="right") - 1, 0, grid.size - 2)
            t = np.clip((soc - grid[i]) / (grid[i + 1] - grid[i]), 0.0, 1.0)[:, None]
            lo, hi = self._task_delta[k, :, i], self._task_delta[k, :, i + 1]
            with np.errstate(invalid="ignore"):
                delta = np.where(t <= 0, lo, np.where(t >= 1, hi, (1 - t) * lo + t * hi))
            if self.speed_rule == "energy":
                d = delta[np.arange(k.size), energy_choice[k]]
            else:
                d = delta.min(axis=1)
            ok = alive & np.isfinite(d)
            soc = np.where(ok, soc - np.where(ok, d, 0.0), soc)
            completed += ok
            alive = ok
        return completed, soc

    def rank_orders(self, orders=None):
        """Orders sorted best first (most tasks completed, then highest final SoC).

        Returns ``(orders (P, n), completed (P,), final_soc (P,))``; all
        permutations when ``orders`` is None (only up to
        :data:`EXHAUSTIVE_MAX_TASKS` tasks).
        """
        if orders is None:
            if len(self.tasks) > EXHAUSTIVE_MAX_TASKS:
                raise SpecError("tasks", f"{len(self.tasks)} tasks: enumerate at most {EXHAUSTIVE_MAX_TASKS}")
            orders = np.array(list(itertools.permutations(range(len(self.tasks)))), dtype=int)
        orders = np.asarray(orders, dtype=int)
        completed, soc = self.score_orders(orders)
        rank = np.lexsort((-soc, -completed))
        return orders[rank], completed[rank], soc[rank]

    def rank_of(self, order, ranked_orders) -> int:
        """1-based rank of ``order`` (indices or names) in the output of :meth:`rank_orders`."""
        target = np.array(self.order_indices(order))
        hit = np.flatnonzero((ranked_orders == target).all(axis=1))
        if hit.size == 0:
            raise SpecError("order", "not among the ranked orders")
        return int(hit[0]) + 1

    def best_order(self, worst: bool = False) -> list[int]:
        """Order with the most tasks completed and the highest final SoC (``worst``: the opposite).

        Exhaustive up to :data:`EXHAUSTIVE_MAX_TASKS` tasks; beyond, a
        best-improvement local search (swap and insertion moves) from
        heaviest-longest-first (or its reverse for ``worst``), up to
        :data:`SEARCH_MAX_TASKS` tasks (each round scores about 1.5 n² orders).
        """
        if len(self.tasks) > SEARCH_MAX_TASKS:
            raise SpecError("tasks", f"{len(self.tasks)} tasks: the best and worst orders are searched for at most "
                            f"{SEARCH_MAX_TASKS} (a round of the search scores about 1.5 n² orders of n tasks)")
        if len(self.tasks) <= EXHAUSTIVE_MAX_TASKS:
            ranked, _, _ = self.rank_orders()
            return [int(i) for i in ranked[-1 if worst else 0]]
        start = heaviest_longest_first(self.tasks)
        return self._local_search(start[::-1] if worst else start, -1.0 if worst else 1.0)

    def _local_search(self, order: list[int], sign: float, max_rounds: int = 200) -> list[int]:
        n = len(order)
        moves = [("swap", i, j) for i in range(n) for j in range(i + 1, n)] + \
                [("move", i, j) for i in range(n) for j in range(n) if i != j and j != i + 1]

        def apply(base, move):
            kind, i, j = move
            new = list(base)
            if kind == "swap":
                new[i], new[j] = new[j], new[i]
            else:
                item = new.pop(i)
                new.insert(j if j < i else j - 1, item)
            return new

        current = list(order)
        completed, soc = self.score_orders([current])
        best = sign * (completed[0] * 10.0 + soc[0])
        for _ in range(max_rounds):
            candidates = [apply(current, m) for m in moves]
            completed, soc = self.score_orders(candidates)
            values = sign * (completed * 10.0 + soc)
            k = int(np.argmax(values))
            if values[k] <= best + 1e-12:
                break
            current, best = candidates[k], float(values[k])
        return current


def fly_profiles(battery, profiles, initial_soc: float = 1.0, carry_rc: bool = False) -> list[float]:
    """SoC after each of several flights (trips, sorties) on one battery, in order.

    Parameters
    ----------
    battery : LipoBattery or Battery
    profiles : sequence of (powers_w, durations_s)
        Drone-side power [W] and duration [s] of each flight's segments.
    initial_soc : float
        SoC before the first flight.
    carry_rc : bool
        Start each flight from the RC state the previous one left (LiPo only).

    Returns
    -------
    list of float
        SoC after each flight; the list stops with NaN at the flight during
        which the battery is exhausted.
    """
    soc_model = soc_battery(battery)
    soc, state, out = float(initial_soc), None, []
    for powers, durations in profiles:
        if carry_rc and state is not None:
            run = soc_model.discharge(powers, durations, state=state)
        else:
            run = soc_model.discharge(powers, durations, soc=soc)
        if not bool(run.feasible):
            out.append(math.nan)
            return out
        soc = float(run.soc)
        state = getattr(run, "state", None)
        out.append(soc)
    return out
