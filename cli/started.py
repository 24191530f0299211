"""When the command began: the process's start, so that a time limit covers loading the package too."""

from __future__ import annotations

import os
import time


def process_started() -> float:
    """``time.perf_counter()`` at the start of this process (Linux ``/proc``), else now.

    Importing the package takes about a second (numpy, pandas, OR-Tools);
    ``solve --time-limit`` counts it, so that the whole command ends within
    its limit.
    """
    try:
        with open("/proc/self/stat", "rb") as fh:
            fields = fh.read().rsplit(b")", 1)[1].split()
        ticks = int(fields[19])                      # starttime: clock ticks after boot (field 22 of stat)
        age = time.clock_gettime(time.CLOCK_BOOTTIME) - ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, AttributeError):
        return time.perf_counter()
    return time.perf_counter() - min(max(age, 0.0), 60.0)
