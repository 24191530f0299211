"""Energy and emission formulas of Figliozzi (2018), §6 and §7.1.

Figliozzi, M. (2018) *Modeling the Sustainability of Small Unmanned Aerial
Vehicles Technologies*, Final Report, FMRI.  Symbols follow the report:
``m`` gross UAV mass, ``c_m`` empty-weight fraction, ``ϑ`` lift-to-drag ratio,
``η_p`` power-transfer and ``η_r`` recharging efficiency, ``k_c`` depot-customer
circuity factor of the ground vehicle, ``k_l`` local circuity factor of the
continuous approximation, ``d̄`` average depot-customer distance [km], ``A``
service area [km²], ``n`` customers per route.

Every function is vectorised over numpy arrays.
"""

from __future__ import annotations

import numpy as np

from truckdrone.energy.errors import SpecError

J_PER_M_TO_WH_PER_KM = 1.0 / 3.6
"""1 J/m = 1000 J/km = 1/3.6 Wh/km."""


def _positive(name: str, value) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if np.any(~np.isfinite(arr)) or np.any(arr <= 0):
        raise SpecError(name, f"must be positive and finite, got {value!r}")
    return arr


# --- §6.1 one-to-one ---------------------------------------------------------------------

def uav_energy_j_per_m(gross_mass_kg, empty_weight_fraction, lift_to_drag, power_efficiency,
                       recharge_efficiency=1.0, gravity_m_s2=9.81) -> np.ndarray:
    """e₁ᵘ, UAV energy per metre of a one-to-one service (§6.1) [J/m].

    e₁ᵘ = g m / (ϑ η_p η_r) · (1 + c_m) / 2: out loaded, back empty, divided by
    the round-trip distance 2d.

    Parameters
    ----------
    gross_mass_kg : array_like
        m = m_t + m_b + m_l [kg].
    empty_weight_fraction : array_like
        c_m = (m_t + m_b) / m, in (0, 1].
    lift_to_drag : array_like
        ϑ(v) at the travel speed [-].
    power_efficiency, recharge_efficiency : array_like
        η_p and η_r in (0, 1].
    gravity_m_s2 : float
    """
    m = _positive("gross_mass_kg", gross_mass_kg)
    c_m = _positive("empty_weight_fraction", empty_weight_fraction)
    eta = _positive("power_efficiency", power_efficiency) * _positive("recharge_efficiency", recharge_efficiency)
    return gravity_m_s2 * m / (_positive("lift_to_drag", lift_to_drag) * eta) * (1.0 + c_m) / 2.0


def ground_energy_j_per_m(fuel_l_per_100km, fuel_energy_j_per_l, circuity=1.0) -> np.ndarray:
    """e₁ᶜ = k_c f_c c_f, ground-vehicle energy per metre of UAV distance (§6.1) [J/m].

    Parameters
    ----------
    fuel_l_per_100km : array_like
        f_c [l/100 km].
    fuel_energy_j_per_l : array_like
        c_f [J/l].
    circuity : array_like
        k_c, road distance over air distance depot-customer [-].
    """
    f_c = _positive("fuel_l_per_100km", fuel_l_per_100km)
    litres_per_m = f_c / 100.0 / 1000.0
    return _positive("circuity", circuity) * litres_per_m * _positive("fuel_energy_j_per_l", fuel_energy_j_per_l)


def rho_one(ground_wh_per_km, uav_wh_per_km, circuity=1.0) -> np.ndarray:
    """ρ₁ = e₁ᶜ / e₁ᵘ, relative energy efficiency of the UAV, one-to-one (eq. 6).

    Parameters
    ----------
    ground_wh_per_km : array_like
        Ground-vehicle energy per km of road [Wh/km] (``f_c c_f``).
    uav_wh_per_km : array_like
        e₁ᵘ [Wh/km].
    circuity : array_like
        k_c [-]; ρ₁ = 2 k_c c_f f_c ϑ η_p η_r / (g m (1 + c_m)).
    """
    return (_positive("circuity", circuity) * _positive("ground_wh_per_km", ground_wh_per_km)
            / _positive("uav_wh_per_km", uav_wh_per_km))


def rho_one_decomposition(ground_wh_per_km, uav_wh_per_km, empty_weight_fraction):
    """The two factors of ρ₁ with k_c = 1 (§6.2): ``(2 / (1 + c_m), c_f f_c ϑ η_p η_r / (g m))``.

    The first lies in (1, 2) and depends only on the payload share; the second
    compares the energy to move the van with the energy to move a mass equal to
    the loaded UAV, g m / (ϑ η_p η_r) = 2 e₁ᵘ / (1 + c_m).  Their product is ρ₁.
    """
    c_m = _positive("empty_weight_fraction", empty_weight_fraction)
    mass_term = 2.0 / (1.0 + c_m)
    loaded_wh_per_km = _positive("uav_wh_per_km", uav_wh_per_km) * mass_term
    return mass_term, _positive("ground_wh_per_km", ground_wh_per_km) / loaded_wh_per_km


def implied_lift_to_drag(uav_wh_per_km, gross_mass_kg, empty_weight_fraction, power_efficiency,
                         recharge_efficiency=1.0, gravity_m_s2=9.81) -> np.ndarray:
    """ϑ for which :func:`uav_energy_j_per_m` equals ``uav_wh_per_km`` [-]."""
    e = _positive("uav_wh_per_km", uav_wh_per_km) / J_PER_M_TO_WH_PER_KM
    unit = uav_energy_j_per_m(gross_mass_kg, empty_weight_fraction, 1.0, power_efficiency,
                              recharge_efficiency, gravity_m_s2)
    return unit / e


# --- §6.3 one-to-many ----------------------------------------------------------------------

def route_distance_km(n_customers, avg_distance_km, area_km2, k_l, k_c=1.0, n_vehicles=None) -> np.ndarray:
    """Continuous-approximation length of a delivery route, Figliozzi (2008) (§6.3) [km].

    d_n = 2 k_c d̄ + k_l √(n A); with ``n_vehicles`` = m the small-n variant of
    §7.3, d_n = 2 k_c d̄ + k_l ((n − m) / n) √(n A).

    Parameters
    ----------
    n_customers : array_like
        n ≥ 1 (real values allowed, for breakeven points).
    avg_distance_km : array_like
        d̄, average depot-customer distance [km].
    area_km2 : array_like
        A, area of the service region [km²].
    k_l, k_c : array_like
        Local and depot-customer circuity factors [-].
    n_vehicles : array_like, optional
        m, number of routes; ``None`` for the large-n formula.
    """
    n = _positive("n_customers", n_customers)
    local = np.asarray(k_l, dtype=float) * np.sqrt(n * _positive("area_km2", area_km2))
    if n_vehicles is not None:
        local = local * (n - np.asarray(n_vehicles, dtype=float)) / n
    return 2.0 * _positive("k_c", k_c) * _positive("avg_distance_km", avg_distance_km) + local


def rho_n(n_customers, ground_wh_per_km, uav_wh_per_km, avg_distance_km, area_km2, k_l, k_c=1.0,
          n_vehicles=None) -> np.ndarray:
    """ρₙ = Eₙᶜ / Eₙᵘ, relative energy efficiency of the UAV, one-to-many (§6.3).

    The UAV flies n round trips of 2 d̄ at e₁ᵘ; one ground vehicle drives the
    route :func:`route_distance_km`:
    ρₙ = c_f f_c (2 k_c d̄ + k_l √(nA)) ϑ η_p η_r / (n d̄ g m (1 + c_m)).
    With energies replaced by emissions per km it is ρₙᵉᵐ.
    """
    d_n = route_distance_km(n_customers, avg_distance_km, area_km2, k_l, k_c, n_vehicles)
    uav = 2.0 * np.asarray(n_customers, dtype=float) * np.asarray(avg_distance_km, float) * uav_wh_per_km
    return _positive("ground_wh_per_km", ground_wh_per_km) * d_n / _positive("uav_wh_per_km", uav)


def breakeven_customers(rho1, avg_distance_km, area_km2, k_l, k_c=1.0, n_vehicles=None) -> np.ndarray:
    """n*, customers per route at which ρₙ = 1 (Tables 4, 6, 7).

    ``rho1`` is the ground/UAV ratio per km of road (Wh/km or kg CO₂e/km), the
    ρ₁ of the report with k_c = 1.  ρₙ = ρ₁ d_n / (2 n d̄) = 1 gives, for the
    large-n distance, 2 d̄ n − ρ₁ k_l √A √n − 2 ρ₁ k_c d̄ = 0, a quadratic in √n;
    the small-n variant (``n_vehicles`` = m) gives the cubic
    2 d̄ s³ − ρ₁ k_l √A s² − 2 ρ₁ k_c d̄ s + ρ₁ k_l m √A = 0 in s = √n, whose
    largest real root is taken.

    Returns
    -------
    ndarray
        n* (real).  Below n* the UAV uses less energy (emits less) than the
        ground vehicle; above it, more.  n* < 1 means the ground vehicle is
        already better with one customer.
    """
    rho = _positive("rho1", rho1)
    d = _positive("avg_distance_km", avg_distance_km)
    root_a = np.sqrt(_positive("area_km2", area_km2))
    k_l = np.asarray(k_l, dtype=float)
    k_c = _positive("k_c", k_c)
    if n_vehicles is None:
        b = rho * k_l * root_a
        s = (b + np.sqrt(b * b + 16.0 * d * d * rho * k_c)) / (4.0 * d)
        return s * s
    m = np.asarray(n_vehicles, dtype=float)
    rho, d, root_a, k_l, k_c, m = np.broadcast_arrays(rho, d, root_a, k_l, k_c, m)
    out = np.empty(rho.shape)
    for idx in np.ndindex(rho.shape):
        coeffs = [2.0 * d[idx], -rho[idx] * k_l[idx] * root_a[idx], -2.0 * rho[idx] * k_c[idx] * d[idx],
                  rho[idx] * k_l[idx] * m[idx] * root_a[idx]]
        roots = np.roots(coeffs)
        real = roots[np.abs(roots.imag) < 1e-9].real
        out[idx] = np.max(real) ** 2
    return out if out.shape else float(out)


# --- §7.1 emissions --------------------------------------------------------------------------

def kg_co2e_per_km(wh_per_km, kg_co2e_per_kwh) -> np.ndarray:
    """Operational CO₂e per km [kg CO₂e/km] (§7.1).

    For the UAV CO₂eᵘ = e₁ᵘ f_kwh e_gtb; for the van CO₂eᶜ = f_c (e_wtt + e_ttw),
    i.e. its energy per km times the fuel's emissions per kWh.
    """
    return _positive("wh_per_km", wh_per_km) / 1000.0 * np.asarray(kg_co2e_per_kwh, dtype=float)
