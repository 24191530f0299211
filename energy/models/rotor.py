"""Rotor aerodynamics shared by the component models ``r2``, ``r3`` and ``liu``.

Three pieces of helicopter theory (Leishman 2006, *Principles of Helicopter
Aerodynamics*, ch. 2–5) in the unified notation of Zhang, Campbell, Sweeney &
Hupman (2020), Table 2:

* :func:`drag_area_m2` — Σ C_Dk A_k of body, battery and (when on board) parcel.
* :func:`disc_flow` — the flight state seen by a rotor disc tilted along the
  thrust: the air speed through the disc (normal, "V sin α") and along it
  ("V cos α"), for horizontal *and* vertical motion.
* :func:`induced_velocity` — the momentum-theory induced velocity (Zhang
  eq. 14 / B2), solved vectorised and robustly by a bracketed Newton method.
* :func:`profile_factors` — the blade-element profile-power factors κ₂, κ₃ of
  Zhang eq. (21) / Table C.2 from blade count, chord and coefficients.

All speeds are in m/s, forces in N, masses in kg, areas in m², powers in W.
"""

from __future__ import annotations

import math

import numpy as np

from truckdrone.energy.errors import SpecError

_PAYLOAD_EPS_KG = 1e-9
"""A mass this far above body + battery counts as carrying a parcel [kg]."""


def drag_area_m2(drone, mass_kg) -> np.ndarray:
    """Σ C_Dk A_k [m²] for a drone of total mass ``mass_kg`` [kg].

    The parcel's drag area C_D3 A₃ counts only when the mass exceeds body plus
    battery, i.e. when a parcel is on board (Zhang Table C.2: κ₄ = 0.075 kg/m
    loaded, 0.057 kg/m empty for the small drone).
    """
    loaded = np.asarray(mass_kg, dtype=float) > drone.empty_mass_kg + _PAYLOAD_EPS_KG
    return drone.body_battery_drag_area_m2 + np.where(loaded, drone.payload_drag_area_m2, 0.0)


def disc_flow(airspeed_m_s, vertical_speed_m_s, force_x_n, force_z_n):
    """Air speed normal to and along a rotor disc whose thrust points along (F_x, F_z).

    The drone moves with horizontal airspeed V_h and vertical speed V_z; its
    rotors are tilted so that the thrust points along the force they balance,
    (F_x, F_z) [N] (forward, up).  With n̂ the unit thrust direction,

    * V_⊥ = V·n̂ [m/s] is the free stream through the disc (positive: from above);
      in level flight it is V sin α with tan α = D / W (Zhang eq. 15);
    * V_∥ = |V × n̂| [m/s] is the free stream along the disc; V cos α in level flight.

    Returns
    -------
    (v_normal, v_parallel) : tuple of ndarray
    """
    vh = np.asarray(airspeed_m_s, dtype=float)
    vz = np.asarray(vertical_speed_m_s, dtype=float)
    norm = np.hypot(force_x_n, force_z_n)
    norm = np.where(norm > 0.0, norm, 1.0)
    v_normal = (vh * force_x_n + vz * force_z_n) / norm
    v_parallel = np.abs(vh * force_z_n - vz * force_x_n) / norm
    return v_normal, v_parallel


def induced_velocity(k_m2_s2, v_parallel_m_s, v_normal_m_s, rtol: float = 1e-13, max_iter: int = 60) -> np.ndarray:
    """Induced velocity v_i [m/s] solving v_i = k / sqrt(V_∥² + (V_⊥ + v_i)²).

    This is Zhang eq. (14) (Stolaroff) and eq. (B2) (Kirschstein) with
    k = (lifted force) / (2 n ρ ς) [m²/s²]; in hover v_i = sqrt(k).  Squared, it
    is a quartic in v_i.  We solve for the total normal flow u = V_⊥ + v_i, the
    root of g(u) = (u − V_⊥) sqrt(V_∥² + u²) − k, by Newton's method kept inside
    a bracket (a step leaving the bracket is replaced by bisection), elementwise
    and vectorised; it converges in a handful of iterations for every state.

    * Normal working state (V_⊥ ≥ 0, or descent with |V_⊥| V_∥ < k): g rises on
      u ≥ max(V_⊥, 0) from g ≤ 0 and g(max(V_⊥, 0) + √k) ≥ 0, so the root there is
      unique — the branch continuous with hover, with air flowing down through
      the disc.  Vertical descent (V_∥ = 0) always stays on this branch.
    * Fast inclined descent (V_⊥ < 0 and |V_⊥| V_∥ ≥ k, vortex-ring/windmill
      territory where momentum theory is not valid): a root in [V_⊥, 0] is
      returned, with the flow up through the disc.

    Parameters
    ----------
    k_m2_s2 : array_like
        Disc loading term, lifted force / (2 n ρ ς) [m²/s²] (> 0).
    v_parallel_m_s, v_normal_m_s : array_like
        Free stream along and through the disc [m/s], see :func:`disc_flow`.
    rtol : float
        Relative tolerance on u (scaled by |u| + √k).
    max_iter : int
        Iteration cap (never reached in practice; bisection halves the bracket).

    Returns
    -------
    ndarray
        v_i [m/s], broadcast over the arguments.
    """
    k, a, b = np.broadcast_arrays(np.asarray(k_m2_s2, dtype=float), np.asarray(v_parallel_m_s, dtype=float),
                                  np.asarray(v_normal_m_s, dtype=float))
    out = np.empty(k.shape)
    flat_k, flat_a, flat_b, flat_out = k.ravel(), a.ravel(), b.ravel(), out.reshape(-1)
    for start in range(0, flat_k.size, _BLOCK):
        block = slice(start, start + _BLOCK)
        flat_out[block] = _solve_block(flat_k[block], flat_a[block], flat_b[block], rtol, max_iter)
    return out


_BLOCK = 1 << 15
"""Elements solved together: small enough for the CPU cache, large enough to amortise numpy calls."""


def _solve_block(k, a, b, rtol, max_iter):
    """Bracketed Newton iteration of :func:`induced_velocity` on 1-d arrays."""
    a2 = a * a
    root_k = np.sqrt(k)
    windmill = (b < 0.0) & (-b * a >= k)
    lo = np.where(windmill, b, np.maximum(b, 0.0))
    hi = np.where(windmill, 0.0, lo + root_k)
    # Start from v_i ~ k / sqrt(a^2 + (max(b, 0) + sqrt(k))^2), which blends the hover value sqrt(k) and
    # the fast-flight value k / V; it lies within the bracket, and the windmill branch starts mid-bracket.
    u = np.clip(b + k / np.sqrt(a2 + (np.maximum(b, 0.0) + root_k) ** 2), lo, hi)
    u = np.where(windmill, 0.5 * (lo + hi), u)
    for _ in range(max_iter):
        s = np.sqrt(a2 + u * u)
        g = (u - b) * s - k
        lo = np.where(g < 0.0, u, lo)
        hi = np.where(g > 0.0, u, hi)
        slope = s + (u - b) * u / np.where(s > 0.0, s, 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = g / slope
        nxt = u - step
        bad = ~((nxt >= lo) & (nxt <= hi))  # also catches NaN from a zero slope
        nxt = np.where(bad, 0.5 * (lo + hi), nxt)
        done = (np.abs(nxt - u) <= rtol * (np.abs(u) + root_k)) | np.isnan(k + a + b)
        u = nxt
        if done.all():
            break
    return u - b


def profile_factors(drone, air_density_kg_m3: float) -> tuple[float, float]:
    """Blade-element profile-power factors (κ₂, κ₃) of Zhang eq. (21).

    From Zhang eq. (B1), profile power is (ρ R n N c c_d / 8) v_T³ (1 + 3 (V/v_T)²)
    with rotor radius R = sqrt(ς/π) and tip speed v_T = K sqrt(W),
    K = sqrt(6 / (n N c c_l ρ R)); it equals κ₂ W^{3/2} + κ₃ W^{1/2} V² with

        κ₂ = C K³  [(m/kg)^{1/2}],   κ₃ = 3 C K  [(m/kg)^{-1/2}],   C = ρ R n N c c_d / 8.

    The small drone of Zhang Table C.2 gives κ₂ = 0.790, κ₃ = 0.0042.
    """
    d = drone
    radius = math.sqrt(d.rotor_area_m2 / math.pi)
    solidity = d.n_rotors * d.n_blades * d.blade_chord_m * radius * air_density_kg_m3
    c = solidity * d.blade_drag_coef / 8.0
    if c == 0.0:
        return 0.0, 0.0
    if d.blade_lift_coef <= 0.0:
        raise SpecError("blade_lift_coef", "must be positive when blade_drag_coef is (profile power needs "
                        f"the tip speed), got {d.blade_lift_coef!r}")
    k = math.sqrt(6.0 / (solidity * d.blade_lift_coef))
    return c * k ** 3, 3.0 * c * k


def blade_coefficients(kappa2: float, kappa3: float, n_rotors: int, n_blades: int, chord_m: float,
                       rotor_area_m2: float, air_density_kg_m3: float) -> tuple[float, float]:
    """Blade lift and drag coefficients (c_l, c_d) that give profile factors κ₂, κ₃.

    Inverts :func:`profile_factors` for a chosen rotor geometry: K² = 3 κ₂ / κ₃,
    c_l = 6 / (n N c ρ R K²), c_d = 8 κ₃ / (3 K n N c ρ R).
    """
    radius = math.sqrt(rotor_area_m2 / math.pi)
    solidity = n_rotors * n_blades * chord_m * radius * air_density_kg_m3
    k2 = 3.0 * kappa2 / kappa3
    return 6.0 / (solidity * k2), 8.0 * kappa3 / (3.0 * math.sqrt(k2) * solidity)
