"""The regression model ``tseng`` (Tseng et al. 2017; model LR of Zhang et al. 2020).

C.-M. Tseng, C.-K. Chau, K. Elbassioni and M. Khonji, *Autonomous recharging
and flight mission planning for battery-operated autonomous drones* (2017,
arXiv:1703.10049), as reduced by Zhang, Campbell, Sweeney & Hupman (2020)
to steady flight without wind: P = β₁ v_a + β₇ m + β₉, i.e. E_pm = β₁ + (β₇ m + β₉)/v_a,
eq. (22) for the DJI Matrice 100 and eq. (23) for the 3DR Solo (Table 4, LR).

Payload unit
------------
Zhang et al. print the payload term as 0.220 m and 0.197 m without a unit.
We conclude that **m is the payload in grams** (β₇ = 0.197 W/g = 197 W/kg for
the Solo, 0.220 W/g for the M100):

1. Physics.  With grams, 0.5 kg on the 2-kg Solo raises the power from
   238.7 to 337.2 W at 5 m/s, a factor 1.41; momentum theory (P ∝ W^{3/2})
   predicts (2.5/2.0)^{3/2} = 1.40.  For the 2.8-kg M100 with 0.6 kg: 1.31 vs
   (3.4/2.8)^{3/2} = 1.34.  With kilograms the payload would change the
   power by 0.04 %, although it was the variable of the flight tests.
2. Zhang et al. §4.2.1 (small drone, 10 m/s): LR's E_pm "increases
   approximately linearly with payload", is "about 2.5 times" LD's and its
   range falls by 0.6–1.3 km from 0 to 0.5 kg.  Grams give 22.6 → 27.5 J/m,
   2.3–2.5 × LD, and a drop of 0.9 km; kilograms give a flat line, 2.1 × LD
   and a drop of 1 m.

``m`` is the payload on board (Zhang write m₂, the battery symbol of their
Table 2; the flights varied the payload: 0–0.5 kg, 0–0.6 kg).  The fits hold
for airspeeds up to 5 m/s and those payloads; the vertical-speed,
acceleration and wind terms of Tseng's nine-term model are not quoted by
Zhang et al. and are left out, so climbs cost what level flight at the same
airspeed costs.  The power is the measured electric power: no η.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from truckdrone.energy.errors import SpecError, UnknownNameError
from truckdrone.energy.models.base import EnergyModel

GRAMS_PER_KG = 1000.0


@dataclass(frozen=True)
class TsengFit:
    """Coefficients of P = β₁ v_a + β₇ m_payload + β₉ (SI).

    Attributes
    ----------
    beta_speed_w_s_per_m : float
        β₁ [W per m/s].
    beta_payload_w_per_kg : float
        β₇ [W/kg] (the published value per gram × 1000).
    beta_const_w : float
        β₉ [W].
    source : str
    """

    beta_speed_w_s_per_m: float
    beta_payload_w_per_kg: float
    beta_const_w: float
    source: str = ""


TSENG_FITS: dict[str, TsengFit] = {
    "3dr-solo": TsengFit(-2.595, 0.197 * GRAMS_PER_KG, 251.7,
                         "Tseng et al. (2017b), 3DR Solo (Zhang et al. 2020, eq. 23 and Table 4)"),
    "dji-m100": TsengFit(-1.526, 0.220 * GRAMS_PER_KG, 433.9,
                         "Tseng et al. (2017b), DJI Matrice 100 (Zhang et al. 2020, eq. 22)"),
}
"""Published fits by drone."""

PRESET_FITS: dict[str, str] = {"tseng-solo": "3dr-solo", "tseng-m100": "dji-m100"}
"""Drone name -> fit used by default; any other drone gets the Solo fit, as in Zhang's Table 4."""


class TsengRegression(EnergyModel):
    """Tseng et al.'s steady-flight regression P = β₁ v_a + β₇ m + β₉ [W], m the payload on board.

    Parameters
    ----------
    drone : Drone
        The payload is the total mass minus ``Drone.empty_mass_kg``.
    environment : Environment, optional
        Not used (the fit was made in the air of the flight tests).
    fit : str, optional
        A name of :data:`TSENG_FITS`; default from :data:`PRESET_FITS` by
        ``drone.name``, else ``"3dr-solo"``.
    beta_speed_w_s_per_m, beta_payload_w_per_kg, beta_const_w : float, optional
        Override single coefficients of the chosen fit (SI units).

    References
    ----------
    Tseng et al. (2017b); Zhang et al. (2020), eqs. (22)–(23), Table 4 (LR).
    """

    name = "tseng"
    source = "Tseng et al. (2017), Zhang et al. (2020) eqs. 22-23 (LR); payload in grams"
    kind = "regression"

    def __init__(self, drone, environment=None, fit: str | None = None,
                 beta_speed_w_s_per_m: float | None = None, beta_payload_w_per_kg: float | None = None,
                 beta_const_w: float | None = None):
        super().__init__(drone, environment)
        key = fit if fit is not None else PRESET_FITS.get(drone.name, "3dr-solo")
        try:
            base = TSENG_FITS[key]
        except KeyError:
            raise UnknownNameError("Tseng fit", key, TSENG_FITS) from None
        overrides = {"beta_speed_w_s_per_m": beta_speed_w_s_per_m,
                     "beta_payload_w_per_kg": beta_payload_w_per_kg, "beta_const_w": beta_const_w}
        values = {}
        for name, value in overrides.items():
            if value is None:
                values[name] = getattr(base, name)
            elif isinstance(value, (int, float)) and math.isfinite(value):
                values[name] = float(value)
            else:
                raise SpecError(name, f"must be a finite number, got {value!r}")
        changed = any(v is not None for v in overrides.values())
        self.fit = TsengFit(**values, source=base.source + (" (modified)" if changed else ""))

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Power [W] for total mass [kg] and airspeed [m/s]; the vertical speed [m/s] is ignored."""
        payload = np.asarray(mass_kg, dtype=float) - self.drone.empty_mass_kg
        airspeed = np.asarray(airspeed_m_s, dtype=float)
        f = self.fit
        power = f.beta_speed_w_s_per_m * airspeed + f.beta_payload_w_per_kg * payload + f.beta_const_w
        shape = np.broadcast_shapes(power.shape, np.shape(vertical_speed_m_s))
        return np.broadcast_to(power, shape).astype(float)
