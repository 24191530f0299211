"""Dorling et al. (2017): the hover-power model ``rh`` and the linear model ``linear``.

K. Dorling, J. Heinrichs, G. G. Messier and S. Magierowski, *Vehicle routing
problems for drone delivery*, IEEE Transactions on Systems, Man, and
Cybernetics: Systems 47(1) (2017) 70–85, in the unified notation of Zhang,
Campbell, Sweeney & Hupman (2020), eqs. (6)–(11) and Table 4 (RH).

* ``rh`` — the power to hover, from momentum theory (Zhang eqs. 6–8),
  charged for every flight state (Dorling assume level flight, take-off and
  landing cost about what hovering costs)::

      P = (m g)^{3/2} / (η sqrt(2 n ρ ς))                           [W]

  Dorling's eq. (7) has no efficiency; Zhang's Table 4 divides by η.  The
  model reads ``Drone.efficiency``: η = 1 is Dorling's form (preset
  ``dorling-hexa``).
* ``linear`` — power linear in the mass carried above the frame (Zhang eq. 9)::

      P = β₁ (m₂ + m₃) + β₀                                          [W]

  with Dorling's fits (eq. 9 from eq. 7; eqs. 10–11 from field tests) in
  :data:`LINEAR_FITS`, or β fitted to any model with :func:`fit_linear`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from truckdrone.energy.errors import SpecError, UnknownNameError
from truckdrone.energy.models.base import EnergyModel


def _broadcast(power, *args) -> np.ndarray:
    """``power`` as a float array of the broadcast shape of ``power`` and ``args``."""
    shape = np.broadcast_shapes(np.shape(power), *(np.shape(a) for a in args))
    return np.broadcast_to(np.asarray(power, dtype=float), shape).astype(float)


class RotorcraftHover(EnergyModel):
    """Hover power of a multirotor charged in every flight state (model RH).

    P = (m g)^{3/2} / (η sqrt(2 n ρ ς)) [W] for total mass m [kg]; airspeed and
    vertical speed do not change it.  Reads ``Drone.n_rotors`` (n),
    ``Drone.rotor_area_m2`` (ς, one rotor's disc), ``Drone.efficiency`` (η),
    ``Environment.air_density_kg_m3`` (ρ) and ``Environment.gravity_m_s2`` (g).

    References
    ----------
    Dorling et al. (2017); Zhang et al. (2020), eqs. (6)–(8), Table 4 (RH).
    """

    name = "rh"
    source = "Dorling et al. (2017), Zhang et al. (2020) eqs. 7-8 and Table 4 (RH)"

    def __init__(self, drone, environment=None):
        super().__init__(drone, environment)
        env, d = self.environment, self.drone
        self._g = env.gravity_m_s2
        self._scale = 1.0 / (d.efficiency * math.sqrt(2.0 * d.n_rotors * env.air_density_kg_m3 * d.rotor_area_m2))

    def power_w(self, mass_kg, airspeed_m_s=0.0, vertical_speed_m_s=0.0) -> np.ndarray:
        """Hover power [W] for total mass [kg]; speeds [m/s] only set the output shape."""
        thrust = self._g * np.asarray(mass_kg, dtype=float)
        return _broadcast(self._scale * thrust ** 1.5, airspeed_m_s, vertical_speed_m_s)


@dataclass(frozen=True)
class LinearFit:
    """Coefficients of P = β₁ (m₂ + m₃) + β₀.

    Attributes
    ----------
    beta1_w_per_kg : float
        β₁, power per kg of battery and payload [W/kg].
    beta0_w : float
        β₀, power to keep the frame m₁ aloft [W].
    source : str
        Where the numbers come from.
    mass_range_kg : tuple of float, optional
        Span of m₂ + m₃ [kg] of the fit (fits made by :func:`fit_linear`).
    r_squared : float, optional
        Coefficient of determination of the fit (fits made by :func:`fit_linear`).
    """

    beta1_w_per_kg: float
    beta0_w: float
    source: str = ""
    mass_range_kg: tuple[float, float] | None = None
    r_squared: float | None = None


LINEAR_FITS: dict[str, LinearFit] = {
    "dorling-eq9": LinearFit(46.7, 26.9, "Dorling et al. (2017) eq. 7 regressed for the Hexa-B "
                             "(Zhang et al. 2020, eq. 9)", (0.0, 3.0)),
    "dorling-eq10": LinearFit(217.0, 185.0, "Dorling et al. (2017) field tests, 14.8 V battery "
                              "(Zhang et al. 2020, eq. 10)"),
    "dorling-eq11": LinearFit(171.0, 187.0, "Dorling et al. (2017) field tests, 11.1 V battery "
                              "(Zhang et al. 2020, eq. 11)"),
}
"""Dorling's published β₁ [W/kg], β₀ [W] by name."""


def fit_linear(model: EnergyModel, mass_range_kg: tuple[float, float] = (0.0, 3.0), step_kg: float = 0.001,
               airspeed_m_s: float = 0.0) -> LinearFit:
    """Least-squares β₁, β₀ of P ≈ β₁ (m₂ + m₃) + β₀ for any model, as Dorling did.

    The mass above the frame x = m₂ + m₃ runs over ``mass_range_kg`` in steps
    of ``step_kg`` (Dorling: 0 to 3 kg by 0.001 kg); the model's power is
    taken at total mass m₁ + x (``model.drone.body_mass_kg`` = m₁), at
    ``airspeed_m_s`` and no vertical speed (default: hover, as eq. 7).

    Parameters
    ----------
    model : EnergyModel
        Any model with a power curve.
    mass_range_kg : (float, float)
        Smallest and largest m₂ + m₃ [kg].
    step_kg : float
        Spacing of the mass grid [kg].
    airspeed_m_s : float
        Airspeed of the fit [m/s].

    Returns
    -------
    LinearFit
    """
    low, high = (float(v) for v in mass_range_kg)
    if not (0.0 <= low < high and math.isfinite(high)):
        raise SpecError("mass_range_kg", f"must be (low, high) with 0 <= low < high, got {mass_range_kg!r}")
    if not (step_kg > 0 and step_kg <= high - low):
        raise SpecError("step_kg", f"must be positive and at most the range width, got {step_kg!r}")
    x = np.linspace(low, high, int(round((high - low) / step_kg)) + 1)
    power = np.asarray(model.power_w(model.drone.body_mass_kg + x, airspeed_m_s, 0.0), dtype=float)
    if not np.all(np.isfinite(power)):
        raise SpecError("model", f"{model.name!r} has no finite power curve to fit")
    beta1, beta0 = np.polyfit(x, power, 1)
    residual = power - (beta1 * x + beta0)
    spread = np.sum((power - power.mean()) ** 2)
    r_squared = 1.0 - np.sum(residual ** 2) / spread if spread > 0 else 1.0
    return LinearFit(float(beta1), float(beta0), f"least squares on {model.name!r} at {airspeed_m_s:g} m/s",
                     (low, high), float(r_squared))


def default_fit_range_kg(drone) -> tuple[float, float]:
    """Span of m₂ + m₃ [kg] the ``linear`` model fits by default.

    From 0 to the larger of Dorling's 3 kg and the heaviest battery-plus-payload
    the drone carries (battery + ``max_payload_kg``, or + ``payload_kg`` when
    the capacity is unlimited).
    """
    payload = drone.max_payload_kg if math.isfinite(drone.max_payload_kg) else drone.payload_kg
    return 0.0, max(3.0, drone.battery_mass_kg + payload)


class DorlingLinear(EnergyModel):
    """Power linear in battery + payload mass, P = β₁ (m₂ + m₃) + β₀ [W], in every flight state.

    Parameters
    ----------
    drone : Drone
        ``body_mass_kg`` is the frame mass m₁; m₂ + m₃ is the total mass minus m₁.
    environment : Environment, optional
    beta1_w_per_kg, beta0_w : float, optional
        β₁ [W/kg] and β₀ [W], given together.
    fit : str, optional
        A name of :data:`LINEAR_FITS` (``"dorling-eq9"``, ``"dorling-eq10"``,
        ``"dorling-eq11"``).

    With neither, β₁ and β₀ are fitted by :func:`fit_linear` to the ``rh``
    model of the same drone over :func:`default_fit_range_kg` — Dorling's
    procedure for eq. (9).

    References
    ----------
    Dorling et al. (2017); Zhang et al. (2020), eqs. (9)–(11).
    """

    name = "linear"
    source = "Dorling et al. (2017), Zhang et al. (2020) eqs. 9-11"
    kind = "regression"

    def __init__(self, drone, environment=None, beta1_w_per_kg: float | None = None,
                 beta0_w: float | None = None, fit: str | None = None):
        super().__init__(drone, environment)
        given = (beta1_w_per_kg is not None, beta0_w is not None)
        if fit is not None and any(given):
            raise SpecError("fit", "give either a named fit or beta1_w_per_kg and beta0_w, not both")
        if given[0] != given[1]:
            raise SpecError("beta0_w" if given[0] else "beta1_w_per_kg", "give beta1_w_per_kg and beta0_w together")
        if fit is not None:
            try:
                self.fit = LINEAR_FITS[fit]
            except KeyError:
                raise UnknownNameError("linear fit", fit, LINEAR_FITS) from None
        elif all(given):
            for name, value in (("beta1_w_per_kg", beta1_w_per_kg), ("beta0_w", beta0_w)):
                if not (isinstance(value, (int, float)) and math.isfinite(value)):
                    raise SpecError(name, f"must be a finite number, got {value!r}")
            self.fit = LinearFit(float(beta1_w_per_kg), float(beta0_w), "given")
        else:
            self.fit = fit_linear(RotorcraftHover(drone, self.environment), default_fit_range_kg(drone))

    def power_w(self, mass_kg, airspeed_m_s=0.0, vertical_speed_m_s=0.0) -> np.ndarray:
        """β₁ (m − m₁) + β₀ [W] for total mass m [kg]; speeds [m/s] only set the output shape."""
        carried = np.asarray(mass_kg, dtype=float) - self.drone.body_mass_kg
        return _broadcast(self.fit.beta1_w_per_kg * carried + self.fit.beta0_w, airspeed_m_s, vertical_speed_m_s)
