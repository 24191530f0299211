"""Stolaroff et al. (2018): the two-component rotorcraft model ``r2``.

J. K. Stolaroff, C. Samaras, E. R. O'Neill, A. Lubers, A. S. Mitchell and
D. Ceperley, *Energy use and life cycle greenhouse gas emissions of drones for
commercial package delivery*, Nature Communications 9 (2018) 409, as written in
the unified notation of Zhang, Campbell, Sweeney & Hupman (2020), eqs. (12)–(16)
and Table 4 (R2).  Induced power plus parasite power, in level flight::

    T   = W + D,   W = g Σ m_k,   D = ½ ρ (Σ C_Dk A_k) V²                 (12)
    P   = T (V sin α + v_i) / η                                          (13)
    v_i = W / (2 n ρ ς sqrt((V cos α)² + (V sin α + v_i)²))              (14)
    α   = atan(D / W)                                                    (15)
    E_pm = P / V                                                          (16)

Vertical and inclined flight
----------------------------
Zhang states the model for level flight (and hover, V = 0, where it reduces
to the hover power of Dorling's eq. 7 divided by η).  We extend it with the
same physics to a drone moving with horizontal airspeed V_h and vertical
speed V_z (an inclined climb has both):

* drag D = ½ ρ ΣC_DA |V|² opposes the velocity, with components
  D_h = ½ ρ ΣC_DA |V| V_h and D_v = ½ ρ ΣC_DA |V| V_z;
* the thrust points along the force it balances, (D_h, W + D_v), so the
  disc angle is tan α = D_h / (W + D_v) — eq. (15) in level flight;
* Stolaroff's eq. (12) adds the magnitudes of the forces the thrust balances
  (an upper bound of the vector sum); we keep that rule per component:
  T = D_h + |W + D_v|, which is W + D in level flight and in a vertical climb
  and W − D in a vertical descent;
* V sin α and V cos α become the free stream through and along the tilted
  disc (:func:`energy.models.rotor.disc_flow`), and eq. (14) keeps W in its
  numerator, as Zhang writes it.

The rotor power T (V_⊥ + v_i) is floored at zero (a rotor in a fast descent
does not charge the battery), divided by η, and the avionics power
``Drone.avionics_power_w`` is added (zero in Zhang's common setting).
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.models.rotor import disc_flow, drag_area_m2, induced_velocity


class Stolaroff(EnergyModel):
    """Induced + parasite power of a multirotor (model R2; Stolaroff et al. 2018).

    Reads ``Drone.n_rotors`` (n), ``rotor_area_m2`` (ς), the drag coefficients
    and areas of body, battery and parcel, ``efficiency`` (η) and
    ``avionics_power_w``; ``Environment.air_density_kg_m3`` (ρ) and
    ``gravity_m_s2`` (g).

    References
    ----------
    Stolaroff et al. (2018); Zhang et al. (2020), eqs. (12)–(16), Table 4 (R2).
    """

    name = "r2"
    source = "Stolaroff et al. (2018), Zhang et al. (2020) eqs. 12-16 (R2)"

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Battery power [W] for total mass [kg], horizontal airspeed and vertical speed [m/s]."""
        d, env = self.drone, self.environment
        mass, vh, vz = np.broadcast_arrays(np.asarray(mass_kg, dtype=float), np.asarray(airspeed_m_s, dtype=float),
                                           np.asarray(vertical_speed_m_s, dtype=float))
        weight = env.gravity_m_s2 * mass
        q = 0.5 * env.air_density_kg_m3 * drag_area_m2(d, mass) * np.hypot(vh, vz)
        drag_h, lift_z = q * vh, weight + q * vz
        thrust = drag_h + np.abs(lift_z)
        v_normal, v_parallel = disc_flow(vh, vz, drag_h, lift_z)
        k = weight / (2.0 * d.n_rotors * env.air_density_kg_m3 * d.rotor_area_m2)
        v_i = induced_velocity(k, v_parallel, v_normal)
        rotor = np.maximum(thrust * (v_normal + v_i), 0.0)
        return rotor / d.efficiency + d.avionics_power_w
