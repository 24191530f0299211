"""Progress of a long solve on stderr: a line per new best plan and a heartbeat every few seconds.

:class:`Watch` is a stopping criterion that never stops: ORed into the
search's criterion it is called once per iteration and so counts the
iterations and sees the best objective.  :class:`Heartbeat` prints, from a
background thread, the elapsed time, the iterations and the best objective
every ``interval_s`` seconds, also while the best does not change and while
the first plan is still being built.
"""

from __future__ import annotations

import math
import sys
import threading
import time

from truckdrone.routing.stop import StoppingCriterion

HEARTBEAT_S = 5.0
"""Seconds between two heartbeat lines."""


class Watch(StoppingCriterion):
    """Counts its calls (the search's iterations) and keeps the least best objective seen [s]; never stops.

    The least, because a search run in phases from several starts reports
    each start's own best.
    """

    def __init__(self):
        self.calls = 0
        self.best_s = math.inf

    def __call__(self, best: float) -> bool:
        self.calls += 1
        self.best_s = min(self.best_s, best)
        return False


class Heartbeat:
    """Progress lines on stderr: :meth:`improved` for each new best, a heartbeat every ``interval_s``.

    Parameters
    ----------
    watch : Watch
        The criterion ORed into the search's stop.
    interval_s : float
        Seconds between heartbeat lines.
    waiting : str
        What the heartbeat says before the first counted iteration (the
        exact and multi-trip solvers count none).
    """

    def __init__(self, watch: Watch, interval_s: float = HEARTBEAT_S, waiting: str = "building the first plan"):
        self.watch = watch
        self.interval_s = float(interval_s)
        self.waiting = waiting
        self.started = time.perf_counter()
        self._live = sys.stderr.isatty()
        self._lock = threading.Lock()
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._beat, name="truckdrone-heartbeat", daemon=True)

    def _line(self, text: str) -> None:
        with self._lock:
            if self._live:
                sys.stderr.write("\r" + text.ljust(72))
            else:
                sys.stderr.write(text + "\n")
            sys.stderr.flush()

    def beat(self) -> None:
        """One heartbeat line: elapsed time, iterations and best so far (or what the solver is doing)."""
        elapsed = time.perf_counter() - self.started
        if self.watch.calls == 0:
            self._line(f"[{elapsed:7.1f} s] {self.waiting}")
        else:
            self._line(f"[{elapsed:7.1f} s] iteration {self.watch.calls:7d}  best {self.watch.best_s:12.3f} s")

    def _beat(self) -> None:
        while not self._done.wait(self.interval_s):
            self.beat()

    def improved(self, p) -> None:
        """Progress callback of :func:`truckdrone.routing.solve`: one line per new best plan."""
        self._line(f"[{p.elapsed_s:7.1f} s] iteration {self.watch.calls or p.iteration:7d}  "
                   f"best {p.best_s:12.3f} s")

    def __enter__(self) -> "Heartbeat":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._done.set()
        self._thread.join()
        if self._live:
            with self._lock:
                sys.stderr.write("\n")
