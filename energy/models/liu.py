"""Liu, Sengupta & Kurzhanskiy (2017): the multirotor power model ``liu``, general form.

Z. Liu, R. Sengupta and A. Kurzhanskiy, *A power consumption model for
multi-rotor small unmanned aircraft systems*, ICUAS 2017, 310–315, as written
in the unified notation of Zhang, Campbell, Sweeney & Hupman (2020),
eqs. (18)–(19), with the drone's own parameters::

    T = sqrt((W − c₅ (V cos α)²)² + (½ ρ ΣC_DA V²)²)                          (18)
    P = κ₁ T (V_z/2 + sqrt((V_z/2)² + T/(2 n ρ ς))) + c₂ T^{3/2} + ½ ρ ΣC_DA V³

with W = g Σ m_k, V the horizontal airspeed and V_z the vertical speed
(positive up).  In level flight (V_z = 0) P / V is Zhang's eq. (19).  The
induced term with V_z is Liu's own (momentum theory in axial flight); V_z is
signed, so a descent costs less than hovering, as Liu's field tests found.

Parameters and defaults
-----------------------
κ₁ (``k1``)   induced-power factor; default ``Drone.induced_power_factor``.
c₂ (``c2``)   profile factor [(m/kg)^{1/2}]; default the blade-element value
              κ₂ of the drone's rotors (:func:`energy.models.rotor.profile_factors`,
              Zhang Table C.2).
c₅ (``c5``)   lift from horizontal motion [kg/m]; default 0 (no lifting surface).
α (``angle_of_attack_deg``)  default from Zhang eq. (15), tan α = D / W.

Liu's fit for the 3DR IRIS+ (κ₁ = 0.8554, c₂ = 0.3177, c₅ = 0.0279,
α = 10°, ½ ρ ΣC_DA = 0.0296 kg/m, sqrt(2 n ρ ς) = 0.3051) is the model of
``mfstsp-nonlinear`` (:mod:`energy.models.murray_raj`), which hard-codes those
constants as Murray & Raj's code does; this module takes them from the drone.
Liu's coefficients were fitted to battery power, so with them η = 1.  In
general the aerodynamic power is divided by ``Drone.efficiency`` and
``Drone.avionics_power_w`` is added.
"""

from __future__ import annotations

import math

import numpy as np

from truckdrone.energy.errors import SpecError
from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.models.rotor import drag_area_m2, profile_factors


class Liu(EnergyModel):
    """Induced + profile + parasite power after Liu et al. (2017), general form.

    Parameters
    ----------
    drone, environment
        As for every model.
    k1 : float, optional
        Induced-power factor κ₁ (default ``drone.induced_power_factor``).
    c2 : float, optional
        Profile-power factor c₂ [(m/kg)^{1/2}] (default: from the blades).
    c5 : float
        Lift coefficient of horizontal motion c₅ [kg/m] (default 0).
    angle_of_attack_deg : float, optional
        Fixed angle of attack α [deg]; default from eq. (15) at each state.

    References
    ----------
    Liu et al. (2017), eqs. (4)–(9); Zhang et al. (2020), eqs. (18)–(19).
    """

    name = "liu"
    source = "Liu et al. (2017), Zhang et al. (2020) eqs. 18-19"

    def __init__(self, drone, environment=None, k1: float | None = None, c2: float | None = None,
                 c5: float = 0.0, angle_of_attack_deg: float | None = None):
        super().__init__(drone, environment)
        self.k1 = float(drone.induced_power_factor if k1 is None else k1)
        self.c2 = float(profile_factors(drone, self.environment.air_density_kg_m3)[0] if c2 is None else c2)
        self.c5 = float(c5)
        for field, value in (("k1", self.k1), ("c2", self.c2), ("c5", self.c5)):
            if not (math.isfinite(value) and value >= 0):
                raise SpecError(field, f"must be a finite non-negative number, got {value!r}")
        self.cos_alpha = None
        if angle_of_attack_deg is not None:
            if not -90.0 < angle_of_attack_deg < 90.0:
                raise SpecError("angle_of_attack_deg", f"must lie in (-90, 90), got {angle_of_attack_deg!r}")
            self.cos_alpha = math.cos(math.radians(angle_of_attack_deg))

    def power_w(self, mass_kg, airspeed_m_s, vertical_speed_m_s=0.0) -> np.ndarray:
        """Battery power [W] for total mass [kg], horizontal airspeed and vertical speed [m/s]."""
        d, env = self.drone, self.environment
        rho = env.air_density_kg_m3
        mass, v, vz = np.broadcast_arrays(np.asarray(mass_kg, dtype=float), np.asarray(airspeed_m_s, dtype=float),
                                          np.asarray(vertical_speed_m_s, dtype=float))
        weight = env.gravity_m_s2 * mass
        half_rho_cda = 0.5 * rho * drag_area_m2(d, mass)
        drag = half_rho_cda * v * v
        cos_alpha = weight / np.hypot(weight, drag) if self.cos_alpha is None else self.cos_alpha
        thrust = np.hypot(weight - self.c5 * (v * cos_alpha) ** 2, drag)
        half_vz = 0.5 * vz
        induced = self.k1 * thrust * (half_vz + np.sqrt(half_vz * half_vz
                                                        + thrust / (2.0 * d.n_rotors * rho * d.rotor_area_m2)))
        aero = induced + self.c2 * thrust ** 1.5 + drag * v
        return aero / d.efficiency + d.avionics_power_w
