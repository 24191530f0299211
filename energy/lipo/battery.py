"""The state-of-charge-aware battery: an equivalent-circuit LiPo pack behind the battery protocol."""

from __future__ import annotations

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.lipo.cell import LipoPack, PackState, baek2018_pack
from truckdrone.energy.lipo.integrate import Discharge, discharge, time_to_cutoff_s


class LipoBattery:
    """A LiPo pack that tracks SoC, RC transients and the cut-off voltage.

    Implements :class:`energy.battery.BatteryModel` for profiles of
    constant-power segments (drone-side powers; the pack supplies P/η), each
    profile starting from ``initial_soc`` with rested RC pairs, and adds the
    state methods :meth:`discharge`, :meth:`soc_after` and
    :meth:`time_to_cutoff_s`.

    Parameters
    ----------
    pack : LipoPack, optional
        Default :func:`energy.lipo.cell.baek2018_pack`.
    initial_soc : float
        SoC in (0, 1] at which the profiles of the protocol methods start.
    scheme : {"fast", "reference"}
        Integrator (:mod:`energy.lipo.integrate`).
    max_step_s : float, optional
        Longest integration step [s] (default: the scheme's).
    """

    def __init__(self, pack: LipoPack | None = None, initial_soc: float = 1.0, scheme: str = "fast",
                 max_step_s: float | None = None):
        if not (isinstance(initial_soc, (int, float)) and 0.0 < initial_soc <= 1.0):
            raise SpecError("initial_soc", f"must lie in (0, 1], got {initial_soc!r}")
        if scheme not in ("fast", "reference"):
            raise SpecError("scheme", f"must be 'fast' or 'reference', got {scheme!r}")
        if max_step_s is not None and not max_step_s > 0:
            raise SpecError("max_step_s", f"must be positive, got {max_step_s!r}")
        self.pack = pack if pack is not None else baek2018_pack()
        self.initial_soc = float(initial_soc)
        self.scheme = scheme
        self.max_step_s = max_step_s

    def __repr__(self) -> str:
        return f"LipoBattery(pack={self.pack.name!r}, initial_soc={self.initial_soc})"

    @property
    def floor_soc(self) -> float:
        """SoC below which the pack counts as exhausted (the pack's reserve)."""
        return self.pack.reserve_soc

    # --- state methods --------------------------------------------------------------------------
    def discharge(self, powers_w, durations_s, soc=None, state: PackState | None = None) -> Discharge:
        """Run a profile of constant-power segments.

        Parameters
        ----------
        powers_w, durations_s : array_like, shape (..., n_segments)
            Drone-side power [W] and duration [s] of each segment.
        soc : array_like, optional
            Starting SoC, broadcastable to ``(...)``, RC pairs at rest
            (default ``initial_soc``).  Ignored when ``state`` is given.
        state : PackState, optional
            Full starting state (SoC and RC voltages), e.g. the state a
            previous :class:`Discharge` ended in.
        """
        if state is None:
            state = PackState.rested(self.initial_soc if soc is None else soc)
        return discharge(self.pack, powers_w, durations_s, state, self.scheme, self.max_step_s)

    def soc_after(self, powers_w, durations_s, soc=None) -> np.ndarray:
        """SoC after the profile; NaN where the pack hits cut-off during it."""
        run = self.discharge(powers_w, durations_s, soc)
        return np.where(run.feasible, run.soc, np.nan)

    def time_to_cutoff_s(self, power_w, soc=None, state: PackState | None = None) -> np.ndarray:
        """Time [s] a constant drone-side power [W] can be supplied before cut-off."""
        if state is None:
            state = PackState.rested(self.initial_soc if soc is None else soc)
        return time_to_cutoff_s(self.pack, power_w, state, self.scheme, self.max_step_s)

    # --- the battery protocol -------------------------------------------------------------------
    @property
    def usable_j(self) -> float:
        """Nominal drone-side energy [J]: η × V_nom × C × (initial SoC − reserve).

        The energy an ideal pack of the same rating would deliver; the
        equivalent circuit delivers less at high current and low SoC.
        """
        pack = self.pack
        return pack.converter_efficiency * pack.nominal_energy_j * (self.initial_soc - pack.reserve_soc)

    def feasible(self, powers_w, durations_s) -> np.ndarray:
        """True where the pack delivers every segment without reaching cut-off."""
        return self.discharge(powers_w, durations_s).feasible

    def reserve_time_s(self, powers_w, durations_s, hover_power_w) -> np.ndarray:
        """Time [s] the pack can still supply ``hover_power_w`` [W] after the profile.

        The hover continues from the state the profile ends in (RC pairs not
        relaxed); ``-inf`` where the profile itself is infeasible.
        """
        run = self.discharge(powers_w, durations_s)
        hover = np.broadcast_to(np.asarray(hover_power_w, float), run.soc.shape)
        reserve = self.time_to_cutoff_s(hover, state=run.state)
        return np.where(run.feasible, reserve, -np.inf)
