"""The integrated lift-to-drag model ``ld`` (D'Andrea 2014; Figliozzi 2018).

R. D'Andrea, *Guest editorial: Can drones deliver?*, IEEE Transactions on
Automation Science and Engineering 11(3) (2014) 647–648, in the unified
notation of Zhang, Campbell, Sweeney & Hupman (2020), eqs. (1)–(4) and
Appendix A (eq. A7); with the recharging efficiency of M. A. Figliozzi,
*Modeling the sustainability of small unmanned aerial vehicles technologies*
(2018), as written by Zhang et al. (2020), eq. (5).

Conventions
-----------
* **Power.**  In steady level flight lift balances weight and thrust balances
  drag, so the propulsive power is T·v_a = m g v_a / r; the battery delivers it
  through the power-transfer efficiency η, and the avionics draw P_avio
  directly (Zhang eq. 2, Appendix A eq. A6)::

      P = m g v_a / (r η) + P_avio                                   [W]

  D'Andrea writes the first term as m v / (370 r η) kW with v in km/h, i.e.
  g = 3600/370 ≈ 9.73 m/s²; the ``dandrea-2014`` preset uses that g, which
  reproduces his published numbers to the last digit (docs/energy-fidelity.md).
* **Headwind.**  The power depends on the airspeed v_a only.  The base class
  divides it by the ground speed v_a − w (``Environment.headwind_m_s`` = w),
  which is Zhang eq. (4) with φ = w / v_a: E_pm = P / ((1 − φ) v_a).
* **Recharging.**  Figliozzi's eq. (5) is the mean of the loaded and empty
  E_pm divided by r η η_r: energy drawn from the charger, not from the
  battery.  ``recharging_efficiency`` = η_r divides the whole power, so
  :meth:`~energy.models.base.EnergyModel.epm_round_trip_j_per_m` is then
  Figliozzi's eq. (5).  Keep the default η_r = 1 when checking sorties
  against a battery: the battery delivers the power before recharging losses.
* **Vertical motion and hover.**  The model describes steady level flight
  only (Zhang Table 1): the vertical speed is ignored and a hovering drone
  (v_a = 0) draws only P_avio.
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel


class LiftToDrag(EnergyModel):
    """D'Andrea's lift-to-drag model, P = m g v_a / (r η) + P_avio, optionally / η_r.

    Reads ``Drone.lift_to_drag`` (r), ``Drone.efficiency`` (η),
    ``Drone.avionics_power_w`` (P_avio) and ``Environment.gravity_m_s2`` (g).

    Parameters
    ----------
    drone : Drone
    environment : Environment, optional
    recharging_efficiency : float
        Battery recharging efficiency η_r in (0, 1] of Figliozzi (2018); with
        η_r < 1 the power [W] and energies [J] are those drawn from the
        charger (Zhang et al. 2020, eq. 5).  Default 1: energy from the battery.

    References
    ----------
    D'Andrea (2014); Zhang et al. (2020), eqs. (1)–(5), Table 4 (LD), Appendix A;
    Figliozzi (2018), §6.1.
    """

    name = "ld"
    source = "D'Andrea (2014), Zhang et al. (2020) eqs. 2-4; Figliozzi (2018) eq. 5 (recharging)"

    def __init__(self, drone, environment=None, recharging_efficiency: float = 1.0):
        super().__init__(drone, environment)
        if not (isinstance(recharging_efficiency, (int, float)) and 0.0 < recharging_efficiency <= 1.0):
            raise SpecError("recharging_efficiency", f"must lie in (0, 1], got {recharging_efficiency!r}")
        self.recharging_efficiency = float(recharging_efficiency)
        d = self.drone
        self._newton_per_kg = self.environment.gravity_m_s2 / (d.lift_to_drag * d.efficiency)

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Power [W] for total mass [kg] and airspeed [m/s]; the vertical speed [m/s] is ignored."""
        mass = np.asarray(mass_kg, dtype=float)
        airspeed = np.asarray(airspeed_m_s, dtype=float)
        shape = np.broadcast_shapes(mass.shape, airspeed.shape, np.shape(vertical_speed_m_s))
        power = (self._newton_per_kg * mass * airspeed + self.drone.avionics_power_w) / self.recharging_efficiency
        return np.broadcast_to(power, shape).astype(float)
