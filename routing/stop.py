"""Stopping criteria of iterative solvers, as small combinable objects.

A criterion is called once per iteration with the best objective so far and
returns True when the search should stop::

    stop = MaxRuntime(10) | NoImprovement(500)
    while not stop(best):
        ...

Iteration-based criteria make a seeded search deterministic; time-based ones
do not (the number of iterations done in the time depends on the machine).
"""

from __future__ import annotations

import math
import signal
import threading
import time

from truckdrone.energy.errors import InputError


class StoppingCriterion:
    """Base class: ``criterion(best_objective) -> bool``; ``a | b`` stops when either does."""

    def __call__(self, best: float) -> bool:
        raise NotImplementedError

    def start(self) -> None:
        """Start the clock of time-based criteria (else it starts at the first call)."""

    def __or__(self, other: "StoppingCriterion") -> "MultipleCriteria":
        return MultipleCriteria([self, other])

    def fraction_done(self) -> float:
        """Estimated progress in [0, 1] (for temperature schedules); 0 when unknown."""
        return 0.0

    def remaining_s(self) -> float:
        """Wall time left [s]; ``inf`` for criteria without a clock."""
        return math.inf


def _positive(name: str, value, integer: bool) -> None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and value >= 0 and math.isfinite(value)
    if integer:
        ok = ok and float(value).is_integer()
    if not ok:
        raise InputError(f"{name}: must be a non-negative {'integer' if integer else 'number'}, got {value!r}")


class MaxRuntime(StoppingCriterion):
    """Stop once ``seconds`` of wall time have passed since the first call."""

    def __init__(self, seconds: float):
        _positive("MaxRuntime(seconds)", seconds, integer=False)
        self.seconds = float(seconds)
        self._start: float | None = None

    def start(self) -> None:
        self._start = time.perf_counter()

    def __call__(self, best: float) -> bool:
        now = time.perf_counter()
        if self._start is None:
            self._start = now
        return now - self._start >= self.seconds

    def fraction_done(self) -> float:
        if self._start is None or self.seconds == 0:
            return 0.0 if self.seconds else 1.0
        return min((time.perf_counter() - self._start) / self.seconds, 1.0)

    def remaining_s(self) -> float:
        if self._start is None:
            return self.seconds
        return max(self.seconds - (time.perf_counter() - self._start), 0.0)


class MaxIterations(StoppingCriterion):
    """Stop after ``n`` calls."""

    def __init__(self, n: int):
        _positive("MaxIterations(n)", n, integer=True)
        self.n = int(n)
        self._count = 0

    def __call__(self, best: float) -> bool:
        self._count += 1
        return self._count > self.n

    def fraction_done(self) -> float:
        return min(self._count / self.n, 1.0) if self.n else 1.0


class NoImprovement(StoppingCriterion):
    """Stop after ``n`` consecutive calls without a strict improvement of the best objective."""

    def __init__(self, n: int, tolerance: float = 1e-9):
        _positive("NoImprovement(n)", n, integer=True)
        self.n = int(n)
        self.tolerance = tolerance
        self._best = math.inf
        self._since = 0

    def __call__(self, best: float) -> bool:
        if best < self._best - self.tolerance:
            self._best = best
            self._since = 0
        else:
            self._since += 1
        return self._since > self.n


class MultipleCriteria(StoppingCriterion):
    """Stop as soon as any of ``criteria`` does (every criterion is called each time)."""

    def __init__(self, criteria):
        flat = []
        for c in criteria:
            if not isinstance(c, StoppingCriterion):
                raise InputError(f"stopping criterion: expected a StoppingCriterion, got {c!r}")
            flat.extend(c.criteria if isinstance(c, MultipleCriteria) else [c])
        if not flat:
            raise InputError("MultipleCriteria: give at least one criterion")
        self.criteria = flat

    def start(self) -> None:
        for c in self.criteria:
            c.start()

    def __call__(self, best: float) -> bool:
        results = [c(best) for c in self.criteria]
        return any(results)

    def fraction_done(self) -> float:
        return max(c.fraction_done() for c in self.criteria)

    def remaining_s(self) -> float:
        return min(c.remaining_s() for c in self.criteria)


class Phase(StoppingCriterion):
    """The stretch ``[begin, end)`` of another criterion's progress, for searches run in phases.

    Stops when ``stop`` does or when its :meth:`fraction_done` reaches
    ``end``; reports its own progress from 0 to 1 over the stretch.  A
    criterion that reports no progress (``NoImprovement`` alone) ends only
    the phase in which it stops, and every later phase at once.
    """

    def __init__(self, stop: StoppingCriterion, begin: float, end: float):
        if not 0.0 <= begin < end <= 1.0:
            raise InputError(f"Phase: need 0 <= begin < end <= 1, got {begin!r}, {end!r}")
        self.stop, self.begin, self.end = stop, float(begin), float(end)

    def __call__(self, best: float) -> bool:
        # the stretch is checked first, so that a phase's last check does not use up an iteration
        return self.stop.fraction_done() >= self.end or self.stop(best)

    def fraction_done(self) -> float:
        f = (self.stop.fraction_done() - self.begin) / (self.end - self.begin)
        return min(max(f, 0.0), 1.0)

    def remaining_s(self) -> float:
        whole = self.stop.remaining_s()
        left = 1.0 - self.stop.fraction_done()
        if not math.isfinite(whole) or left <= 0:
            return whole if left > 0 else 0.0
        return whole * (self.end - self.stop.fraction_done()) / left


class Interrupt(StoppingCriterion):
    """Stop once :meth:`set` was called: from a signal handler, another thread or a callback.

    An interrupted criterion reports its progress as complete and no time
    left, so that phased searches (:class:`Phase`) end every later phase at
    once too.  Combine it with the run's own limit::

        interrupt = Interrupt()
        stop = MaxRuntime(60) | interrupt
        # a SIGINT handler calls interrupt.set(signal.SIGINT)

    Attributes
    ----------
    signal : int or None
        The signal number given to :meth:`set` (None before, or when set without one).
    """

    def __init__(self):
        self._set = False
        self.signal: int | None = None

    def set(self, signal: int | None = None) -> None:
        """Ask the search to stop at its next check."""
        self.signal = signal
        self._set = True

    @property
    def is_set(self) -> bool:
        """Whether :meth:`set` was called."""
        return self._set

    def __call__(self, best: float) -> bool:
        return self._set

    def fraction_done(self) -> float:
        return 1.0 if self._set else 0.0

    def remaining_s(self) -> float:
        return 0.0 if self._set else math.inf


def stopped(stop: "StoppingCriterion | None") -> bool:
    """Whether ``stop`` (None: never) has no time left: its limit reached or an :class:`Interrupt` set."""
    return stop is not None and stop.remaining_s() <= 0


class StopSearchOn:
    """While active, a thread calls ``solver.StopSearch()`` (a CP-SAT solver) once ``stop`` has no time left.

    Checked ten times a second, so that a signal ends a long CP-SAT solve at once.  Every CP-SAT solve
    runs inside one (``stop`` may be None), because of how CP-SAT treats SIGINT: with its default
    ``catch_sigint_signal`` it installs its own handler and, when the solve ends, leaves SIGINT at the
    operating system's default, so that a later Ctrl-C kills the process instead of reaching Python.
    When Python has a handler of its own (the command line's, which sets an :class:`Interrupt` that
    ``stop`` holds), CP-SAT is told not to catch SIGINT; otherwise it catches it (Ctrl-C ends the solve)
    and Python's handler is put back afterwards.
    """

    def __init__(self, stop: "StoppingCriterion | None", solver):
        self._stop, self._solver, self._done = stop, solver, threading.Event()
        self._thread = threading.Thread(target=self._watch, daemon=True) if stop is not None else None
        self._sigint = signal.getsignal(signal.SIGINT)
        if self._sigint is not signal.default_int_handler:
            solver.parameters.catch_sigint_signal = False

    def _watch(self) -> None:
        while not self._done.wait(0.1):
            if self._stop.remaining_s() <= 0:
                self._solver.StopSearch()
                return

    def __enter__(self):
        if self._thread is not None:
            self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._done.set()
        if self._thread is not None:
            self._thread.join()
        if self._sigint is signal.default_int_handler and threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, self._sigint)

