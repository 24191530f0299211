"""A memo of SoC drops for arbitrary flights, for local searches that revisit the same sorties.

The table of :mod:`energy.task_table` covers depot round trips.  For general
sorties and trips (several stops, waits, any legs) :class:`SocCache` keys a
flight by its segment powers and durations, simulates it once from every
starting SoC of a grid (one vectorised battery call), and answers later
queries by linear interpolation in SoC (``docs/battery.md`` §"Speed": order
ranks are stable from a 2 % grid).
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.soc import soc_battery

DEFAULT_SOC_GRID = np.linspace(0.0, 1.0, 51)
"""Starting SoC grid of 2 % steps."""


class SocCache:
    """SoC drop of flights from any starting SoC, memoised per flight.

    Parameters
    ----------
    battery : LipoBattery or Battery
        Any battery with a SoC (:func:`energy.soc.soc_battery`); each flight
        starts from a rested pack.
    soc_grid : array_like
        Increasing starting SoCs in [0, 1].
    decimals : int
        Powers [W] and durations [s] are rounded to this many decimals to
        form the key.

    Attributes
    ----------
    hits, misses : int
        Look-ups answered from the memo, and flights simulated.
    """

    def __init__(self, battery, soc_grid=DEFAULT_SOC_GRID, decimals: int = 6):
        grid = np.unique(np.asarray(soc_grid, dtype=float))
        if grid.size < 2 or grid[0] < 0 or grid[-1] > 1:
            raise SpecError("soc_grid", "needs at least two SoC values in [0, 1]")
        self.battery = soc_battery(battery)
        self.soc_grid = grid
        self.decimals = decimals
        self._memo: dict[bytes, np.ndarray] = {}
        self.hits = 0
        self.misses = 0

    def __len__(self) -> int:
        return len(self._memo)

    def curve(self, powers_w, durations_s) -> np.ndarray:
        """ΔSoC of one flight from every grid SoC (``inf`` where it reaches cut-off).

        Parameters
        ----------
        powers_w, durations_s : array_like, shape (n_segments,)
            Drone-side power [W] and duration [s] of each segment.
        """
        powers = np.round(np.asarray(powers_w, dtype=float), self.decimals)
        durations = np.round(np.asarray(durations_s, dtype=float), self.decimals)
        if powers.ndim != 1 or powers.shape != durations.shape:
            raise SpecError("powers_w", "give one flight: two 1-D arrays of the same length")
        key = powers.tobytes() + b"|" + durations.tobytes()
        curve = self._memo.get(key)
        if curve is None:
            self.misses += 1
            run = self.battery.discharge(powers[None, :], durations[None, :], soc=self.soc_grid)
            curve = np.where(run.feasible, self.soc_grid - run.soc, np.inf)
            self._memo[key] = curve
        else:
            self.hits += 1
        return curve

    def delta_soc(self, powers_w, durations_s, soc) -> np.ndarray:
        """ΔSoC of the flight from ``soc`` (array_like), interpolated; ``inf`` where infeasible.

        An infeasible grid neighbour with a non-zero weight makes the answer
        infeasible (conservative).
        """
        curve = self.curve(powers_w, durations_s)
        grid = self.soc_grid
        s = np.clip(np.asarray(soc, dtype=float), grid[0], grid[-1])
        i = np.clip(np.searchsorted(grid, s, side="right") - 1, 0, grid.size - 2)
        t = (s - grid[i]) / (grid[i + 1] - grid[i])
        lo, hi = curve[i], curve[i + 1]
        with np.errstate(invalid="ignore"):
            return np.where(t <= 0, lo, np.where(t >= 1, hi, (1 - t) * lo + t * hi))

    def soc_after(self, powers_w, durations_s, soc) -> np.ndarray:
        """SoC after the flight from ``soc``; NaN where the battery reaches cut-off."""
        delta = self.delta_soc(powers_w, durations_s, soc)
        return np.where(np.isfinite(delta), np.asarray(soc, dtype=float) - delta, np.nan)
