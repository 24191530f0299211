"""The AR.Drone 2.0 power model of Baek et al. (2018).

D. Baek, Y. Chen, A. Bocca, A. Macii, E. Macii, M. Poncino, *Battery-aware
energy model of drone delivery tasks*, ISLPED 2018, doi 10.1145/3218603.3218614,
§3.1 and §4, eqs. (1)–(8).

Forces (eqs. 1–2): weight F_W = m g, vertical drag F_DV = ½ ρ A_t C_d v_v²,
horizontal drag F_DH = ½ ρ A_f C_d v_h²; thrust F_T = F_W + F_DV in vertical
flight and sqrt(F_W² + F_DH²) in level flight.  Thrust and rotor speed
(eq. 3): F_T = ½ ρ A_p C_t (ω r)², hence eqs. (4)–(5)::

    ω = sqrt(2 F_T / K),   K = r² ρ A_p C_t.

Motor power (eq. 6), a cubic fitted by Baek et al. to the AR.Drone 2.0 flight
logs of Jeurgens (TU/e 2016), ω ≤ 500 rad/s::

    g(ω) = 2.258e-7 ω³ + 3.866e-5 ω² + 5.137e-3 ω + 2.616  [W].

The paper leaves A_f, A_t, C_d, r, A_p and C_t open and does not say whether
g is per motor.  Following ``docs/battery.md`` §1, g is the power of
**one** motor (at 500 rad/s it gives 43 W, half the 87 W mean the 6.96-Wh trip of
Fig. 1 needs), so P = n · g(ω), and A_p is the disk area of **all** rotors.
The two lumped constants K and X = ρ A_f C_d were then calibrated so that the
trip of Fig. 1 (420 g drone + 100 g payload, 1 km out and back, 40 m altitude,
3 m/s vertical) has its minimum energy of 6.96 Wh at 8.5 m/s (see the
``ar-drone-2`` preset and ``docs/battery.md``).

Level and vertical flight are the paper's cases.  For a segment with both a
horizontal airspeed and a vertical speed the thrust generalises eq. (2) to
sqrt((F_W + F_DV)² + F_DH²), which reduces to it in either pure case.  As in
eq. (8), climb and descent at the same |v_v| cost the same.
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel

MOTOR_POWER_COEFFICIENTS = (2.258e-7, 3.866e-5, 5.137e-3, 2.616)
"""Eq. (6) of Baek et al. (2018): g(ω) = c₃ω³ + c₂ω² + c₁ω + c₀ [W], ω in rad/s."""

MAX_ROTOR_SPEED_RAD_S = 500.0
"""Maximum motor angular speed of the AR.Drone 2.0 (Baek et al. 2018, §4, Fig. 3)."""


def motor_power_w(omega_rad_s) -> np.ndarray:
    """Electric power of one AR.Drone 2.0 motor at rotor speed ω [W] (Baek et al. eq. 6).

    Parameters
    ----------
    omega_rad_s : array_like
        Rotor angular speed ω [rad/s].
    """
    c3, c2, c1, c0 = MOTOR_POWER_COEFFICIENTS
    w = np.asarray(omega_rad_s, dtype=float)
    return ((c3 * w + c2) * w + c1) * w + c0


class BaekArDrone(EnergyModel):
    """Baek et al. (2018) quadrotor power: rotor speed from thrust, then the motor polynomial.

    Reads from :class:`~energy.specs.Drone`: ``n_rotors`` (n), ``rotor_area_m2``
    (disk area of one rotor; A_p = n × it), ``body_drag_coef`` and
    ``body_area_m2`` (C_d and A_f of eq. 1).  The environment gives ρ and g.

    Parameters
    ----------
    drone : Drone
    environment : Environment, optional
    thrust_coef : float
        Thrust coefficient C_t of eq. (3) (the paper: "0.01 to 0.05", after
        Newman 1994; its eq. 3 carries a ½, so C_t is about twice the usual
        helicopter C_T).  Default 0.0557, calibrated with ``rotor_radius_m``
        to the 6.96-Wh optimum of Fig. 1 (``docs/battery.md`` §1).
    rotor_radius_m : float
        Propeller radius r [m]; default 0.10 m (a 20 cm propeller, which fits
        the AR.Drone 2.0 rotor spacing).
    vertical_drag_area_m2 : float
        A_t C_d of eq. (1) [m²]; default 0.05 m² (central body).  Its effect
        on the energy of a delivery is below 1 %.
    max_rotor_speed_rad_s : float
        Rotor speed limit [rad/s]; above it the power is ``inf`` (the drone
        cannot fly that fast with that mass).
    """

    name = "baek"
    source = "Baek et al. (2018), eqs. (1)-(8), AR.Drone 2.0 (Jeurgens 2016 data)"
    kind = "physical"

    def __init__(self, drone, environment=None, thrust_coef: float = 0.0557, rotor_radius_m: float = 0.10,
                 vertical_drag_area_m2: float = 0.05, max_rotor_speed_rad_s: float = MAX_ROTOR_SPEED_RAD_S):
        super().__init__(drone, environment)
        for field, value in (("thrust_coef", thrust_coef), ("rotor_radius_m", rotor_radius_m),
                             ("max_rotor_speed_rad_s", max_rotor_speed_rad_s)):
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise SpecError(field, f"must be a positive number, got {value!r}")
        if not (isinstance(vertical_drag_area_m2, (int, float)) and vertical_drag_area_m2 >= 0):
            raise SpecError("vertical_drag_area_m2", f"must be a non-negative number, got {vertical_drag_area_m2!r}")
        self.thrust_coef = float(thrust_coef)
        self.rotor_radius_m = float(rotor_radius_m)
        self.vertical_drag_area_m2 = float(vertical_drag_area_m2)
        self.max_rotor_speed_rad_s = float(max_rotor_speed_rad_s)

    @property
    def rotor_constant_kg_m(self) -> float:
        """K = r² ρ A_p C_t [kg·m], with A_p the disk area of all rotors (eqs. 4–5)."""
        rho = self.environment.air_density_kg_m3
        disk_area = self.drone.n_rotors * self.drone.rotor_area_m2
        return self.rotor_radius_m ** 2 * rho * disk_area * self.thrust_coef

    @property
    def horizontal_drag_kg_m(self) -> float:
        """X = ρ A_f C_d [kg/m]: F_DH = ½ X v_h² (eq. 1)."""
        return self.environment.air_density_kg_m3 * self.drone.body_drag_coef * self.drone.body_area_m2

    def thrust_n(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Thrust balancing weight and drag [N] (eqs. 1–2).

        Parameters
        ----------
        mass_kg : array_like
            Total mass w_d + w_p [kg].
        airspeed_m_s : array_like
            Horizontal airspeed v_h [m/s].
        vertical_speed_m_s : array_like
            Vertical speed v_v [m/s] (its sign does not matter).
        """
        env = self.environment
        rho = env.air_density_kg_m3
        weight = np.asarray(mass_kg, dtype=float) * env.gravity_m_s2
        vv = np.asarray(vertical_speed_m_s, dtype=float)
        vh = np.asarray(airspeed_m_s, dtype=float)
        drag_v = 0.5 * rho * self.vertical_drag_area_m2 * vv ** 2
        drag_h = 0.5 * self.horizontal_drag_kg_m * vh ** 2
        return np.hypot(weight + drag_v, drag_h)

    def rotor_speed_rad_s(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Rotor angular speed ω [rad/s] (eqs. 4–5): sqrt(2 F_T / K)."""
        thrust = self.thrust_n(mass_kg, airspeed_m_s, vertical_speed_m_s)
        return np.sqrt(2.0 * thrust / self.rotor_constant_kg_m)

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """n · g(ω) [W] (eqs. 6–7); ``inf`` where ω exceeds the rotor speed limit."""
        omega = self.rotor_speed_rad_s(mass_kg, airspeed_m_s, vertical_speed_m_s)
        power = self.drone.n_rotors * motor_power_w(omega)
        return np.where(omega <= self.max_rotor_speed_rad_s * (1 + 1e-12), power, np.inf)

    def max_airspeed_m_s(self, payload_kg=0.0) -> np.ndarray:
        """Fastest level airspeed the rotor speed limit allows [m/s] (Fig. 6: falls with payload).

        From eq. (4) with ω = ω_max: v_h⁴ = ((K ω_max²)² − 4 F_W²) / X²; 0 where
        the drone cannot even hover.
        """
        weight = self.total_mass_kg(payload_kg) * self.environment.gravity_m_s2
        thrust_max2 = (self.rotor_constant_kg_m * self.max_rotor_speed_rad_s ** 2) ** 2
        v4 = (thrust_max2 - 4.0 * weight ** 2) / self.horizontal_drag_kg_m ** 2
        return np.sqrt(np.sqrt(np.maximum(v4, 0.0)))
