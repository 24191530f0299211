"""A state-of-charge view shared by the ideal and the equivalent-circuit battery.

Sequences of tasks or trips on one battery need "the SoC after this profile,
starting from that SoC".  :class:`energy.lipo.LipoBattery` answers it with its
circuit; :class:`EnergyCountingSoc` answers it for the ideal
:class:`energy.specs.Battery` by energy counting (the "traditional" model of
Baek et al. 2018, §5.2.2): SoC = 1 − E_used / capacity, exhausted once the used
energy exceeds capacity × depth of discharge / safety factor.
:func:`soc_battery` returns the right one for either.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from truckdrone.energy.specs import Battery


@dataclass(frozen=True)
class EnergyCount:
    """Outcome of a profile on the ideal battery (arrays of the batch shape).

    Attributes
    ----------
    soc : ndarray
        SoC after the profile, or the floor where it was exhausted.
    feasible : ndarray of bool
        True where the profile fits the usable energy.
    energy_wh : ndarray
        Energy drawn [Wh].
    cutoff_segment : ndarray of int
        Segment during which the budget ran out; −1 if none.
    """

    soc: np.ndarray
    feasible: np.ndarray
    energy_wh: np.ndarray
    cutoff_segment: np.ndarray


class EnergyCountingSoc:
    """SoC of an ideal battery by energy counting.

    Parameters
    ----------
    battery : Battery
        Capacity [J], depth of discharge and safety factor.
    """

    def __init__(self, battery: Battery):
        self.battery = battery

    def __repr__(self) -> str:
        return f"EnergyCountingSoc(capacity_j={self.battery.capacity_j:g})"

    @property
    def floor_soc(self) -> float:
        """SoC below which the battery counts as exhausted: 1 − γ / f."""
        return 1.0 - self.battery.usable_j / self.battery.capacity_j

    def discharge(self, powers_w, durations_s, soc=1.0) -> EnergyCount:
        """Energy-count a profile of constant-power segments from ``soc``.

        Parameters
        ----------
        powers_w, durations_s : array_like, shape (..., n_segments)
            Power [W] and duration [s] of each segment.
        soc : array_like
            Starting SoC, broadcastable to ``(...)``.
        """
        energy = np.asarray(powers_w, float) * np.asarray(durations_s, float)
        cumulative = np.cumsum(energy, axis=-1) / self.battery.capacity_j
        start = np.asarray(soc, dtype=float)[..., None]
        level = start - cumulative
        floor = self.floor_soc - 1e-12
        over = level < floor
        feasible = ~over.any(axis=-1)
        cutoff = np.where(feasible, -1, np.argmax(over, axis=-1))
        soc_end = np.where(feasible, level[..., -1], self.floor_soc)
        return EnergyCount(soc_end, feasible, energy.sum(axis=-1) / 3600.0, cutoff)


def soc_battery(battery):
    """A battery with ``discharge(powers_w, durations_s, soc)``: ``battery`` itself or its energy count."""
    if isinstance(battery, Battery):
        return EnergyCountingSoc(battery)
    if not hasattr(battery, "discharge"):
        raise TypeError(f"{type(battery).__name__} has no state of charge (needs a discharge method)")
    return battery
