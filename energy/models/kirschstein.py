"""Kirschstein (2020), after Langelaan et al. (2017): the three-component model ``r3``.

T. Kirschstein, *Comparison of energy demands of drone-based and ground-based
parcel delivery services*, Transportation Research Part D 78 (2020) 102209,
with the power model of J. W. Langelaan, S. Schmitz, J. Palacios and
R. D. Lorenz, *Energetics of rotary-wing exploration of Titan*, IEEE Aerospace
Conference 2017; written in the notation of Zhang, Campbell, Sweeney & Hupman
(2020), eqs. (20)–(21) and Appendix B (B1)–(B4), Table 4 (R3)::

    P = κ w T + ½ ρ ΣC_DA V³ + (ρ R n N c c_d / 8) v_T³ (1 + 3 (V/v_T)²) + W V sin θ      (B1)
    w = T / (2 n ρ ς sqrt((V cos α)² + (V sin α + w)²))                                     (B2)
    T = sqrt(W² + D² + 2 W D sin θ),   D = ½ ρ ΣC_DA V²                                     (20)
    v_T = sqrt(6 / (n N c c_l ρ R)) sqrt(W),   R = sqrt(ς / π)

with W = g Σ m_k, α from eq. (15) and θ the flight-path angle.  Zhang prints
eq. (20) as sqrt(W² + D²) + ρ ΣC_DA V² m g sin θ, which is not dimensionally
consistent; the law of cosines above (|weight + drag| for a drag along the
path) is the reading that is, and it is what we use.

State of a segment
------------------
``power_w`` receives the horizontal airspeed V_h and the signed vertical speed
V_z; the path speed is |V| = sqrt(V_h² + V_z²) and sin θ = V_z / |V| (hover:
V = 0; vertical climb: θ = 90°; Kirschstein's 45° climb: V_z = V_h).  With
drag components D_h = ½ ρ ΣC_DA |V| V_h, D_v = ½ ρ ΣC_DA |V| V_z:

* T = |(D_h, W + D_v)| — eq. (20);
* the disc is tilted along the thrust, so "V sin α" and "V cos α" of (B2)
  are the free stream through and along it
  (:func:`energy.models.rotor.disc_flow`) — eq. (15) in level flight;
* T·V_⊥ = ½ ρ ΣC_DA |V|³ + W V_z — the parasite and climb terms of (B1);
* the profile term's advance ratio uses the edgewise (horizontal) airspeed
  V_h — B1's V in level flight, zero in a vertical climb.

Efficiency and avionics
-----------------------
Zhang (B3)–(B4) charge P/η + P_avio/η_c, where Kirschstein's η covers motor,
transmission *and* charging and η_c charging only: that is energy drawn from
the grid.  :meth:`Kirschstein.power_w` is the power drawn from the battery,
so it is ``P / Drone.efficiency + Drone.avionics_power_w`` with
``Drone.efficiency`` the battery-to-rotor efficiency; grid energy is battery
energy divided by ``Battery.charging_efficiency``.  With η_c = 1 the two
readings coincide, as in Zhang's common setting (P_avio = 0).  The rotor power
is floored at zero (a fast descent does not recharge the battery).
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.models.rotor import disc_flow, drag_area_m2, induced_velocity, profile_factors
from truckdrone.energy.profile import FlightProfile, Segment, SegmentKind


class Kirschstein(EnergyModel):
    """Induced + parasite + profile + climb power of a multirotor (model R3).

    Reads ``Drone.n_rotors`` (n), ``rotor_area_m2`` (ς), ``n_blades`` (N),
    ``blade_chord_m`` (c), ``blade_lift_coef`` (c_l), ``blade_drag_coef`` (c_d),
    ``induced_power_factor`` (κ), the drag coefficients and areas,
    ``efficiency`` (η) and ``avionics_power_w``; ``Environment`` ρ and g.

    Attributes
    ----------
    kappa2 : float
        Profile-power factor κ₂ [(m/kg)^{1/2}] of Zhang eq. (21).
    kappa3 : float
        Profile-power factor κ₃ [(m/kg)^{-1/2}] of Zhang eq. (21).

    References
    ----------
    Kirschstein (2020); Langelaan et al. (2017); Zhang et al. (2020), eqs. (20)–(21),
    (B1)–(B4), Table 4 (R3).
    """

    name = "r3"
    source = "Kirschstein (2020) after Langelaan et al. (2017), Zhang et al. (2020) eqs. 20-21, B1-B4 (R3)"

    def __init__(self, drone, environment=None):
        super().__init__(drone, environment)
        self.kappa2, self.kappa3 = profile_factors(self.drone, self.environment.air_density_kg_m3)

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Battery power [W] for total mass [kg], horizontal airspeed and vertical speed [m/s]."""
        d, env = self.drone, self.environment
        rho = env.air_density_kg_m3
        mass, vh, vz = np.broadcast_arrays(np.asarray(mass_kg, dtype=float), np.asarray(airspeed_m_s, dtype=float),
                                           np.asarray(vertical_speed_m_s, dtype=float))
        weight = env.gravity_m_s2 * mass
        q = 0.5 * rho * drag_area_m2(d, mass) * np.hypot(vh, vz)
        drag_h, lift_z = q * vh, weight + q * vz
        thrust = np.hypot(drag_h, lift_z)
        v_normal, v_parallel = disc_flow(vh, vz, drag_h, lift_z)
        w = induced_velocity(thrust / (2.0 * d.n_rotors * rho * d.rotor_area_m2), v_parallel, v_normal)
        root_w = np.sqrt(weight)
        profile = root_w * (self.kappa2 * weight + self.kappa3 * vh * vh)
        rotor = d.induced_power_factor * w * thrust + thrust * v_normal + profile
        return np.maximum(rotor, 0.0) / d.efficiency + d.avionics_power_w

    def delivery_profile(self, distance_m: float, payload_kg: float, airspeed_m_s: float | None = None,
                         altitude_m: float | None = None, hover_s: float = 0.0) -> FlightProfile:
        """One way of Kirschstein's idealised delivery (Zhang Appendix B, eq. B4).

        Ascent at 45° to ``altitude_m`` (horizontal and vertical speed both
        ``airspeed_m_s``), level flight, descent at 45°, and ``hover_s`` [s] of
        hovering; ``distance_m`` [m] is the horizontal length, at least
        2 × altitude.  Defaults: the drone's cruise speed and altitude.
        """
        v = self.drone.cruise_speed_m_s if airspeed_m_s is None else float(airspeed_m_s)
        alt = self.drone.cruise_altitude_m if altitude_m is None else float(altitude_m)
        if not v > 0:
            raise SpecError("airspeed_m_s", f"must be positive, got {v!r}")
        if not distance_m >= 2.0 * alt:
            raise SpecError("distance_m", f"a 45° ascent and descent to {alt} m need at least {2 * alt} m, "
                            f"got {distance_m!r}")
        return FlightProfile.from_segments([
            Segment(SegmentKind.CLIMB, alt / v, v, v, payload_kg),
            Segment(SegmentKind.CRUISE, (distance_m - 2.0 * alt) / v, v, 0.0, payload_kg),
            Segment(SegmentKind.DESCENT, alt / v, v, -v, payload_kg),
            Segment(SegmentKind.HOVER, hover_s, 0.0, 0.0, payload_kg),
        ])

    def delivery_epm_j_per_m(self, distance_m, payload_kg, airspeed_m_s=None, altitude_m=None,
                             hover_s=0.0) -> np.ndarray:
        """Energy per metre of one way of the idealised delivery [J/m], Zhang eq. (B4).

        E_pm = P(m, V, 0)/V + (alt/d)(1/V)[P(m, V, 45°) + P(m, V, −45°) − 2 P(m, V, 0)]
        + (t_hover/d) P(m, 0, 0), with P the battery power of :meth:`power_w`
        (η and avionics included).  Vectorised over distance and payload.
        """
        v = self.drone.cruise_speed_m_s if airspeed_m_s is None else np.asarray(airspeed_m_s, dtype=float)
        alt = self.drone.cruise_altitude_m if altitude_m is None else np.asarray(altitude_m, dtype=float)
        d = np.asarray(distance_m, dtype=float)
        m = self.total_mass_kg(payload_kg)
        level = self.power_w(m, v, 0.0)
        up, down = self.power_w(m, v, v), self.power_w(m, v, -v)
        return level / v + (alt / d) / v * (up + down - 2.0 * level) + (hover_s / d) * self.power_w(m, 0.0, 0.0)
