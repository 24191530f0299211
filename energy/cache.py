"""Power evaluated once per distinct flight state.

A solver asks for the energy of millions of sorties, but the flight states in
them are few: the masses on board come from a catalogue of parcels and the
speeds are the drone's take-off, cruise and landing speeds.  For a model whose
power is expensive (the induced-velocity solve of ``r2`` and ``r3``)
:class:`CachedModel` evaluates :meth:`~energy.models.base.EnergyModel.power_w`
once per distinct (mass, airspeed, vertical speed) triple of a call, keeps the
results for later calls, and scatters them back.  Every derived quantity
(profile energy, feasibility, endurance, range …) goes through ``power_w``, so
all of them are cached.

>>> from energy import get_model, preset
>>> from energy.cache import CachedModel
>>> p = preset("zhang-small")
>>> fast = CachedModel(get_model("r3", p.drone, p.environment))
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from truckdrone.energy.models.base import EnergyModel


class CachedModel(EnergyModel):
    """A model whose power is computed once per distinct flight state.

    Parameters
    ----------
    model : EnergyModel
        The model to wrap (a physical or regression model; a limit model has
        no power to cache).
    max_entries : int
        Most flight states kept between calls; beyond it the memory is cleared.

    Notes
    -----
    The wrapped model's ``power_w`` must be elementwise (the power of one state
    does not depend on the other states of the call), which is true of every
    built-in model.  Results equal the direct evaluation up to the last bits of
    numpy's vectorised transcendental functions.
    """

    def __init__(self, model: EnergyModel, max_entries: int = 1 << 20):
        if model.kind == "limit":
            raise TypeError(f"{model.name} is a limit model; it has no power to cache")
        super().__init__(model.drone, model.environment)
        self.model = model
        self.name = model.name
        self.source = model.source
        self.kind = model.kind
        self.max_entries = int(max_entries)
        self._memo: dict[tuple[float, float, float], float] = {}

    def __repr__(self) -> str:
        return f"CachedModel({self.model!r})"

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Battery power [W] of the wrapped model, one evaluation per distinct state."""
        mass, vh, vz = np.broadcast_arrays(np.asarray(mass_kg, dtype=float), np.asarray(airspeed_m_s, dtype=float),
                                           np.asarray(vertical_speed_m_s, dtype=float))
        if mass.size == 0:
            return np.empty(mass.shape)
        codes, states = _distinct_states(mass.ravel(), vh.ravel(), vz.ravel())
        return self._powers(*states)[codes].reshape(mass.shape)

    def _powers(self, mass, vh, vz) -> np.ndarray:
        """Power of distinct states, from memory where known."""
        n = mass.size
        if n > self.max_entries:
            return np.asarray(self.model.power_w(mass, vh, vz), dtype=float)
        keys = list(zip(mass.tolist(), vh.tolist(), vz.tolist()))
        memo = self._memo
        out = np.fromiter((memo.get(key, np.nan) for key in keys), dtype=float, count=n)
        missing = np.flatnonzero(np.isnan(out))
        if missing.size:
            fresh = np.asarray(self.model.power_w(mass[missing], vh[missing], vz[missing]), dtype=float)
            out[missing] = fresh
            if len(memo) + missing.size > self.max_entries:
                memo.clear()
            memo.update(zip((keys[i] for i in missing.tolist()), fresh.tolist()))
        return out

    def clear(self) -> None:
        """Forget every stored power."""
        self._memo.clear()


def _distinct_states(mass: np.ndarray, vh: np.ndarray, vz: np.ndarray):
    """Codes into, and the arrays of, the distinct (mass, vh, vz) triples of flat arrays.

    Each variable is factorised (a hash pass), then the combined codes are.
    """
    parts = []
    for values in (mass, vh, vz):
        c, uniques = pd.factorize(values, use_na_sentinel=False)
        parts.append((c, np.asarray(uniques, dtype=float)))
    (cm, um), (ch, uh), (cz, uz) = parts
    combined = (cm * len(uh) + ch) * len(uz) + cz
    codes, first = pd.factorize(combined, use_na_sentinel=False)
    first = np.asarray(first)
    im, rest = np.divmod(first, len(uh) * len(uz))
    ih, iz = np.divmod(rest, len(uz))
    return codes, (um[im], uh[ih], uz[iz])
