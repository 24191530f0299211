"""The endurance models Murray & Raj (2020) use for their mFSTSP instances.

C. Murray and R. Raj, *The multiple flying sidekicks traveling salesman
problem: parcel delivery with multiple drones*, Transportation Research Part C
110 (2020) 368–398, §5 and the code of the public ``optimatorlab/mFSTSP``
repository that produced their archived results (``Etype`` 1 and 2).  The
formulas and constants are those of the code, written down in
``docs/energy-models.md`` §"mfstsp-nonlinear" and §"mfstsp-linear" (the code,
not the paper, fixed the archived
numbers; e.g. an airframe of 1.5 kg).
"""

from __future__ import annotations

import math

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel

_G = 9.8                       # gravity used by the code [m/s²]
_COS_ANGLE = math.cos(math.radians(10.0))  # angle of attack 10°


def liu_thrust_n(mass_kg, airspeed_m_s):
    """Thrust balancing weight and drag [N] (``docs/energy-models.md`` §"mfstsp-nonlinear").

    T(M, V) = sqrt((M g − 0.0279 (V cos 10°)²)² + (0.0296 V²)²), M the total mass [kg].
    """
    v = np.asarray(airspeed_m_s, dtype=float)
    lift_term = np.asarray(mass_kg, dtype=float) * _G - 0.0279 * (v * _COS_ANGLE) ** 2
    return np.sqrt(lift_term ** 2 + (0.0296 * v ** 2) ** 2)


def liu_power_w(mass_kg, airspeed_m_s, vertical_speed_m_s=0.0):
    """Induced + profile + parasite power of the nonlinear model [W].

    ``docs/energy-models.md`` §"mfstsp-nonlinear":

    P = 0.8554 T (|v_z|/2 + sqrt((v_z/2)² + T/0.3051²)) + 0.3177 T^1.5 + 0.0296 V³.
    Climb and descent both use the positive vertical speed, as the code does.
    """
    v = np.asarray(airspeed_m_s, dtype=float)
    vz = np.abs(np.asarray(vertical_speed_m_s, dtype=float))
    thrust = liu_thrust_n(mass_kg, v)
    induced = 0.8554 * thrust * (vz / 2.0 + np.sqrt((vz / 2.0) ** 2 + thrust / 0.3051 ** 2))
    profile = 0.3177 * thrust ** 1.5
    parasite = 0.0296 * v ** 3
    return induced + profile + parasite


class MurrayRajNonlinear(EnergyModel):
    """Murray & Raj's nonlinear multirotor power model (Etype 1), after Liu et al. (2017).

    Power for total mass M [kg] (airframe 1.5 kg + parcel), airspeed V [m/s]
    and vertical speed v_z [m/s]; see :func:`liu_power_w`.  Take-off, yaw,
    cruise and landing are charged at their segment powers, the 60-s service
    at a customer costs nothing, and a drone waiting for the truck hovers
    empty at P_hover = 175.922498 W.  The battery is the full
    ``batteryPower`` of the vehicle file (no reserve).

    References
    ----------
    Murray & Raj (2020), §5; ``docs/energy-models.md`` §"mfstsp-nonlinear".  Liu, Z., Sengupta, R.,
    Kurzhanskiy, A. (2017), *A power consumption model for multi-rotor small
    unmanned aircraft systems*, ICUAS, eqs. (4)–(9).
    """

    name = "mfstsp-nonlinear"
    source = "Murray & Raj (2020), Etype 1, after Liu et al. (2017)"

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        return liu_power_w(mass_kg, airspeed_m_s, vertical_speed_m_s)


LINEAR_COEFFICIENTS = {
    31.2928: (24.2368, 1391.9916),
    15.6464: (210.8011, 181.2141),
}
"""Cruise speed [m/s] -> (A [W/kg], B [W]) of Murray & Raj's linear model (``docs/energy-models.md`` §"mfstsp-linear")."""


class MurrayRajLinear(EnergyModel):
    """Murray & Raj's model linear in payload (Etype 2): P = A·m + B [W] in every phase.

    ``m`` is the payload on board [kg]; A and B were fitted by Murray & Raj for
    their two cruise speeds (31.2928 and 15.6464 m/s) and are defined for no
    other.  Hovering while waiting costs the empty power B.

    References
    ----------
    Murray & Raj (2020), §5; ``docs/energy-models.md`` §"mfstsp-linear".
    """

    name = "mfstsp-linear"
    source = "Murray & Raj (2020), Etype 2"
    kind = "regression"

    def __init__(self, drone, environment=None):
        super().__init__(drone, environment)
        for speed, coef in LINEAR_COEFFICIENTS.items():
            if abs(drone.cruise_speed_m_s - speed) < 1e-6:
                self.a_w_per_kg, self.b_w = coef
                break
        else:
            raise SpecError("cruise_speed_m_s", "mfstsp-linear is defined only for cruise speeds "
                            f"31.2928 and 15.6464 m/s, got {drone.cruise_speed_m_s}")

    def power_w(self, mass_kg, airspeed_m_s=0.0, vertical_speed_m_s=0.0) -> np.ndarray:
        payload = np.asarray(mass_kg, dtype=float) - self.drone.empty_mass_kg
        shape = np.broadcast(payload, np.asarray(airspeed_m_s), np.asarray(vertical_speed_m_s)).shape
        return np.broadcast_to(self.a_w_per_kg * payload + self.b_w, shape).astype(float)
