"""SIGINT and SIGTERM during a long command: stop the search, keep the best plan; a second signal aborts.

:func:`catch_stop_signals` installs handlers for the duration of a block.  The
first signal sets a :class:`truckdrone.routing.stop.Interrupt` (the search
stops at its next check and the command still prints and writes its best
plan); a second one ends the process at once with status 128 + signal
number: a file being written keeps its old content and its temporary file
is removed.

The signal is noticed by a watcher thread that reads the interpreter's
wake-up descriptor (:func:`signal.set_wakeup_fd`), so the interrupt is set
even while the main thread is inside a long call into a compiled solver,
which runs no Python signal handler until it returns.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import sys
import threading
from typing import Iterator

from truckdrone.instances.atomic import remove_pending
from truckdrone.routing.stop import Interrupt

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""Signals that stop a search."""


def exit_status(signum: int) -> int:
    """The shell's status for a process ended by signal ``signum``: 128 + its number (130, 143)."""
    return 128 + int(signum)


@contextlib.contextmanager
def catch_stop_signals(interrupt: Interrupt, notice: bool = True) -> Iterator[Interrupt]:
    """Within the block, SIGINT / SIGTERM set ``interrupt``; a second signal aborts the process.

    Parameters
    ----------
    interrupt : Interrupt
        Set by the first signal, with its number.
    notice : bool
        Print one line on stderr when the first signal arrives.

    Outside the main thread (where handlers cannot be installed) the block
    runs without them.
    """
    if threading.current_thread() is not threading.main_thread():
        yield interrupt
        return
    reader, writer = socket.socketpair()
    writer.setblocking(False)
    previous = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    old_fd = signal.set_wakeup_fd(writer.fileno(), warn_on_full_buffer=False)

    def watch() -> None:
        while True:
            try:
                data = reader.recv(1)
            except OSError:
                return
            if not data:
                return
            signum = data[0]
            if signum not in STOP_SIGNALS:
                continue
            if interrupt.is_set:
                remove_pending()
                sys.stderr.write(f"\nerror: aborted ({signal.Signals(signum).name})\n")
                sys.stderr.flush()
                os._exit(exit_status(signum))
            interrupt.set(signum)
            if notice:
                sys.stderr.write(f"\n{signal.Signals(signum).name}: stopping; the best plan so far follows "
                                 "(send it again to abort)\n")
                sys.stderr.flush()

    def noted(signum, frame) -> None:  # the watcher acts on it; a handler must exist for the wake-up byte
        return None

    watcher = threading.Thread(target=watch, name="truckdrone-signals", daemon=True)
    watcher.start()
    for s in STOP_SIGNALS:
        signal.signal(s, noted)
    try:
        yield interrupt
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        signal.set_wakeup_fd(old_fd)
        writer.close()  # the watcher reads the end of the stream and returns
        watcher.join(timeout=1.0)
        reader.close()
