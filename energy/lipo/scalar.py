"""The ``fast`` scheme of :mod:`energy.lipo.integrate` for one profile, in plain floats.

A single profile through the vectorised loop spends its time in numpy call
overhead (about 1.7 ms for a six-leg task); the same arithmetic on Python
floats takes about a tenth of that.  :func:`energy.lipo.integrate.discharge`
uses this path when the batch holds one profile; ``tests/energy/test_battery_lipo.py``
checks that both paths agree to rounding.
"""

from __future__ import annotations

import math

from truckdrone.energy.lipo.cell import SOC_FIT_FLOOR, LipoPack


def circuit(pack: LipoPack, soc: float):
    """:meth:`LipoPack.circuit` for one SoC, as floats (ocv, r0, r_ts, tau_ts, r_tl, tau_tl)."""
    cell = pack.cell
    s = min(max(soc, SOC_FIT_FLOOR), 1.0)
    a, b, c0, c1, c2, c3 = cell.ocv
    ocv = pack.n_series * (a * math.exp(b * soc) + c0 + soc * (c1 + soc * (c2 + soc * c3)))
    factor = pack.n_series / pack.parallel_factor * pack.r_scale

    def fit(coef):
        return coef[0] * math.exp(coef[1] * s) + coef[2]

    r_ts, r_tl = fit(cell.r_ts), fit(cell.r_tl)
    return ocv, factor * fit(cell.r0), factor * r_ts, r_ts * fit(cell.c_ts), factor * r_tl, r_tl * fit(cell.c_tl)


def _instant(circ, v1, v2, pb):
    ve = circ[0] - v1 - v2
    disc = ve * ve - 4.0 * circ[1] * pb
    if disc < 0 or ve <= 0:
        return 0.5 * ve, False
    current = 2.0 * pb / (ve + math.sqrt(disc))
    return ve - current * circ[1], True


def step(pack: LipoPack, circ, s, v1, v2, pb, h):
    """One fast sub-leg; returns (ok, s, v_ts, v_tl, circuit at the new SoC, current, lowest V_t)."""
    vt0, ok0 = _instant(circ, v1, v2, pb)
    c, k, scale = circ, pack.peukert_exponent, 1.0 / (3600.0 * pack.capacity_ah)
    for rep in range(2):
        ocv, r0, r1, t1, r2, t2 = c
        e1, e2 = math.exp(-h / t1), math.exp(-h / t2)
        a1 = t1 / h * (1.0 - e1) if h > 0 else 1.0
        a2 = t2 / h * (1.0 - e2) if h > 0 else 1.0
        big_a = ocv - a1 * v1 - a2 * v2
        big_b = r0 + r1 * (1.0 - a1) + r2 * (1.0 - a2)
        disc = big_a * big_a - 4.0 * big_b * pb
        current = 2.0 * pb / (big_a + math.sqrt(max(disc, 0.0))) if big_a > 0 else 0.0
        rate = (max(current, 0.0) / pack.capacity_ah) ** (k - 1.0) if k != 1.0 else 1.0
        ds = current * rate * h * scale
        if rep == 0:
            c = circuit(pack, s - 0.5 * ds)
    s_new = s - ds
    n1 = current * r1 + (v1 - current * r1) * e1
    n2 = current * r2 + (v2 - current * r2) * e2
    circ_new = circuit(pack, s_new)
    vt1, ok1 = _instant(circ_new, n1, n2, pb)
    cut = pack.cutoff_v
    ok = ok0 and ok1 and disc >= 0 and big_a > 0 and vt0 >= cut and vt1 >= cut and s_new >= pack.reserve_soc
    return ok, s_new, n1, n2, circ_new, current, min(vt0, vt1)


def discharge_one(pack: LipoPack, powers, durations, soc: float, v_ts: float, v_tl: float,
                  max_step_s: float, bisections: int):
    """Discharge one profile (sequences of floats); returns the fields of a ``Discharge`` as floats."""
    s, v1, v2 = float(soc), float(v_ts), float(v_tl)
    if s < pack.reserve_soc:
        return s, v1, v2, False, math.inf, 0.0, 0.0, 0, 0.0
    circ = circuit(pack, s)
    vmin, charge, energy, t = math.inf, 0.0, 0.0, 0.0
    eta = pack.converter_efficiency
    for j, (power, duration) in enumerate(zip(powers, durations)):
        if duration <= 0:
            continue
        n_sub = max(1, math.ceil(duration / max_step_s - 1e-9))
        h, pb = duration / n_sub, power / eta
        for _ in range(n_sub):
            ok, s_new, n1, n2, circ_new, current, vt = step(pack, circ, s, v1, v2, pb, h)
            if not ok:
                lo, hi = 0.0, 1.0
                for _ in range(bisections):
                    mid = 0.5 * (lo + hi)
                    if step(pack, circ, s, v1, v2, pb, mid * h)[0]:
                        lo = mid
                    else:
                        hi = mid
                dt = lo * h
                _, s, v1, v2, _, current, _ = step(pack, circ, s, v1, v2, pb, dt)
                charge += current * dt / 3600.0 if dt > 0 else 0.0
                energy += pb * dt / 3600.0
                t += dt
                return s, v1, v2, False, pack.cutoff_v, charge, energy, j, t
            s, v1, v2, circ = s_new, n1, n2, circ_new
            vmin = min(vmin, vt)
            charge += current * h / 3600.0
            energy += pb * h / 3600.0
            t += h
    return s, v1, v2, True, vmin, charge, energy, -1, math.nan


def time_to_cutoff_one(pack: LipoPack, power: float, soc: float, v_ts: float, v_tl: float,
                       max_step_s: float, bisections: int, limit_s: float) -> float:
    """Seconds a constant drone-side ``power`` [W] lasts from one state (``inf`` beyond ``limit_s``)."""
    if power <= 0:
        return math.inf
    if soc < pack.reserve_soc:
        return 0.0
    s, v1, v2, pb = float(soc), float(v_ts), float(v_tl), power / pack.converter_efficiency
    circ, t = circuit(pack, s), 0.0
    while t <= limit_s:
        ok, s_new, n1, n2, circ_new, _, _ = step(pack, circ, s, v1, v2, pb, max_step_s)
        if not ok:
            lo, hi = 0.0, 1.0
            for _ in range(bisections):
                mid = 0.5 * (lo + hi)
                if step(pack, circ, s, v1, v2, pb, mid * max_step_s)[0]:
                    lo = mid
                else:
                    hi = mid
            return t + lo * max_step_s
        s, v1, v2, circ = s_new, n1, n2, circ_new
        t += max_step_s
    return math.inf
