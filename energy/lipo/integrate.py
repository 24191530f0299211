"""Discharging an equivalent-circuit pack with constant-power legs.

The load is a constant power per leg (the drone asks for P, the pack supplies
P_b = P / η), so the current solves P_b = I · V_t with the terminal voltage

    V_t = OCV(s) − v_ts − v_tl − I R0(s),
    I = (V_e − sqrt(V_e² − 4 R0 P_b)) / (2 R0),   V_e = OCV − v_ts − v_tl;

a negative discriminant means the pack cannot deliver the power.  The RC
voltages obey dv/dt = I/C − v/(R C) (exact exponentials for a constant current)
and the SoC ds/dt = −I f(I) / (3600 C_pack), f the Peukert factor.  The
discharge stops (infeasible) when V_t < V_cut, the SoC falls below the reserve,
or the power cannot be delivered; the cut-off point inside the failing step is
found by bisection on the step length.

Two schemes share one vectorised loop over arrays of profiles (a batch of one
profile takes the same ``fast`` arithmetic in plain floats, :mod:`energy.lipo.scalar`):

``fast`` (default)
    Each leg is cut into sub-legs of at most ``max_step_s`` (30 s).  On each,
    the current is constant and solves the power balance against the
    sub-leg *average* RC voltages (closed form: v̄ = I R + (v₀ − I R) a with
    a = τ/h (1 − e^{−h/τ}), which makes the balance a quadratic in I), with a
    midpoint-SoC predictor–corrector.
``reference``
    Fixed steps of at most ``max_step_s`` (1 s) at the instantaneous current of
    the step start.  Slow; it validates the fast scheme.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from truckdrone.energy.lipo import scalar
from truckdrone.energy.lipo.cell import LipoPack, PackState


@dataclass(frozen=True)
class Discharge:
    """Outcome of discharging a pack with a batch of profiles (arrays of the batch shape).

    Attributes
    ----------
    state : PackState
        SoC and RC voltages at the end of the profile, or at cut-off where the
        profile is infeasible.
    feasible : ndarray of bool
        True where every leg was delivered.
    min_voltage_v : ndarray
        Lowest terminal voltage seen [V].
    charge_ah : ndarray
        Charge drawn, ∫ I dt [Ah].
    energy_wh : ndarray
        Energy drawn from the pack, ∫ P/η dt [Wh].
    cutoff_segment : ndarray of int
        Index of the segment during which the pack hit cut-off; −1 if none.
    cutoff_time_s : ndarray
        Time from the profile start to cut-off [s]; NaN if none.
    """

    state: PackState
    feasible: np.ndarray
    min_voltage_v: np.ndarray
    charge_ah: np.ndarray
    energy_wh: np.ndarray
    cutoff_segment: np.ndarray
    cutoff_time_s: np.ndarray

    @property
    def soc(self) -> np.ndarray:
        """SoC at the end (or at cut-off)."""
        return self.state.soc


def _instant(pack, circ, v_ts, v_tl, pb):
    """Instantaneous current [A], terminal voltage [V] and deliverability for power ``pb``."""
    ocv, r0 = circ[0], circ[1]
    ve = ocv - v_ts - v_tl
    disc = ve * ve - 4.0 * r0 * pb
    root = np.sqrt(np.maximum(disc, 0.0))
    current = 2.0 * pb / (ve + root)            # = (ve − root)/(2 r0), without cancellation
    ok = (disc >= 0) & (ve > 0)
    vt = np.where(ok, ve - current * r0, 0.5 * ve)
    return current, vt, ok


def _step_fast(pack: LipoPack, circ, s, v_ts, v_tl, pb, h):
    """One sub-leg of constant current against averaged RC voltages (see module doc)."""
    scale = 1.0 / (3600.0 * pack.capacity_ah)
    _, vt0, ok0 = _instant(pack, circ, v_ts, v_tl, pb)
    c = circ
    for k in range(2):                           # predictor at s, corrector at the mid-step SoC
        ocv, r0, r1, t1, r2, t2 = c
        e1, e2 = np.exp(-h / t1), np.exp(-h / t2)
        with np.errstate(divide="ignore", invalid="ignore"):
            a1 = np.where(h > 0, t1 / h * (1.0 - e1), 1.0)
            a2 = np.where(h > 0, t2 / h * (1.0 - e2), 1.0)
        big_a = ocv - a1 * v_ts - a2 * v_tl
        big_b = r0 + r1 * (1.0 - a1) + r2 * (1.0 - a2)
        disc = big_a * big_a - 4.0 * big_b * pb
        current = 2.0 * pb / (big_a + np.sqrt(np.maximum(disc, 0.0)))
        ds = current * pack.rate_factor(current) * h * scale
        if k == 0:
            c = pack.circuit(s - 0.5 * ds)
    s_new = s - ds
    v1 = current * r1 + (v_ts - current * r1) * e1
    v2 = current * r2 + (v_tl - current * r2) * e2
    circ_new = pack.circuit(s_new)
    _, vt1, ok1 = _instant(pack, circ_new, v1, v2, pb)
    ok = ok0 & ok1 & (disc >= 0) & (big_a > 0) & (vt0 >= pack.cutoff_v) & (vt1 >= pack.cutoff_v) \
        & (s_new >= pack.reserve_soc)
    return ok, s_new, v1, v2, circ_new, current, np.minimum(vt0, vt1)


def _step_reference(pack: LipoPack, circ, s, v_ts, v_tl, pb, h):
    """One explicit step at the instantaneous current of its start."""
    current, vt0, ok0 = _instant(pack, circ, v_ts, v_tl, pb)
    _, _, r1, t1, r2, t2 = circ
    s_new = s - current * pack.rate_factor(current) * h / (3600.0 * pack.capacity_ah)
    v1 = current * r1 + (v_ts - current * r1) * np.exp(-h / t1)
    v2 = current * r2 + (v_tl - current * r2) * np.exp(-h / t2)
    ok = ok0 & (vt0 >= pack.cutoff_v) & (s_new >= pack.reserve_soc)
    return ok, s_new, v1, v2, pack.circuit(s_new), current, vt0


_SCHEMES = {"fast": (_step_fast, 30.0), "reference": (_step_reference, 1.0)}

CUTOFF_BISECTIONS = 12
"""Bisections locating the cut-off inside a failing step (to 1/4096 of the step)."""


class _Run:
    """Mutable loop state over a flat batch of B profiles."""

    def __init__(self, pack: LipoPack, state: PackState, shape: tuple):
        self.pack = pack
        self.s, self.v1, self.v2 = (np.broadcast_to(np.asarray(a, float), shape).reshape(-1).copy()
                                    for a in (state.soc, state.v_ts, state.v_tl))
        size = self.s.size
        self.circ = pack.circuit(self.s)
        self.alive = self.s >= pack.reserve_soc
        self.vmin = np.full(size, np.inf)
        self.charge = np.zeros(size)
        self.energy = np.zeros(size)
        self.t = np.zeros(size)
        self.seg = np.where(self.alive, -1, 0)
        self.tcut = np.where(self.alive, np.nan, 0.0)

    def _step(self, step, pb, h, idx=None):
        """``step`` on every profile, or on the profiles ``idx`` (``pb`` full, ``h`` of ``idx``'s size)."""
        s, v1, v2, circ = self.s, self.v1, self.v2, self.circ
        if idx is not None:
            s, v1, v2, pb = s[idx], v1[idx], v2[idx], pb[idx]
            circ = tuple(c[idx] for c in circ)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            return step(self.pack, circ, s, v1, v2, pb, h)

    def advance(self, step, pb, h, segment: int) -> None:
        ok, s_new, v1, v2, circ_new, current, vt = self._step(step, pb, h)
        ok = ok | (h <= 0)                      # a segment of zero duration asks nothing
        vt = np.where(h > 0, vt, np.inf)
        go = self.alive & ok
        stop = self.alive & ~ok
        dt = np.where(go, h, 0.0)
        if stop.any():
            # bisect the longest deliverable part of the failing steps
            idx = np.flatnonzero(stop)
            lo, hi, h_stop = np.zeros(idx.size), np.ones(idx.size), h[idx]
            for _ in range(CUTOFF_BISECTIONS):
                mid = 0.5 * (lo + hi)
                ok_mid = self._step(step, pb, mid * h_stop, idx)[0]
                lo, hi = np.where(ok_mid, mid, lo), np.where(ok_mid, hi, mid)
            h_cut = lo * h_stop
            _, s_c, v1_c, v2_c, _, i_c, _ = self._step(step, pb, h_cut, idx)
            s_new, v1, v2, current = s_new.copy(), v1.copy(), v2.copy(), current.copy()
            s_new[idx], v1[idx], v2[idx], current[idx] = s_c, v1_c, v2_c, i_c
            dt[idx] = h_cut
        moved = go | stop
        self.s = np.where(moved, s_new, self.s)
        self.v1 = np.where(moved, v1, self.v1)
        self.v2 = np.where(moved, v2, self.v2)
        self.circ = circ_new                     # used only where still alive
        self.vmin = np.where(go, np.minimum(self.vmin, vt), np.where(stop, self.pack.cutoff_v, self.vmin))
        with np.errstate(invalid="ignore"):      # a step of no time draws nothing, even at infinite power
            self.charge += np.where(dt > 0, current * dt, 0.0) / 3600.0
            self.energy += np.where(dt > 0, pb * dt, 0.0) / 3600.0
        self.t += dt
        self.seg = np.where(stop, segment, self.seg)
        self.tcut = np.where(stop, self.t, self.tcut)
        self.alive = go

    def result(self, shape) -> Discharge:
        state = PackState(self.s.reshape(shape), self.v1.reshape(shape), self.v2.reshape(shape))
        return Discharge(state, self.alive.reshape(shape), self.vmin.reshape(shape),
                         self.charge.reshape(shape), self.energy.reshape(shape),
                         self.seg.reshape(shape), self.tcut.reshape(shape))


def _scheme(scheme: str, max_step_s: float | None):
    try:
        step, default = _SCHEMES[scheme]
    except KeyError:
        raise ValueError(f"unknown scheme {scheme!r}; known: {', '.join(_SCHEMES)}") from None
    return step, float(default if max_step_s is None else max_step_s)


def discharge(pack: LipoPack, powers_w, durations_s, state: PackState, scheme: str = "fast",
              max_step_s: float | None = None) -> Discharge:
    """Discharge ``pack`` from ``state`` with constant-power segments.

    Parameters
    ----------
    pack : LipoPack
    powers_w, durations_s : array_like, shape (..., n_segments)
        Drone-side power [W] (≥ 0; the pack supplies P/η) and duration [s] of
        each segment.
    state : PackState
        Initial state, broadcastable to the batch shape ``(...)``.
    scheme : {"fast", "reference"}
    max_step_s : float, optional
        Longest sub-leg [s] (default 30 s for ``fast``, 1 s for ``reference``).
    """
    step, h_max = _scheme(scheme, max_step_s)
    powers, durations = np.broadcast_arrays(np.asarray(powers_w, float), np.asarray(durations_s, float))
    shape = np.broadcast_shapes(powers.shape[:-1], np.shape(state.soc))
    powers = np.broadcast_to(powers, shape + powers.shape[-1:]).reshape(-1, powers.shape[-1])
    durations = np.broadcast_to(durations, shape + durations.shape[-1:]).reshape(-1, durations.shape[-1])
    if scheme == "fast" and powers.shape[0] == 1:
        return _discharge_one(pack, powers[0], durations[0], state, shape, h_max)
    run = _Run(pack, state, shape)
    pb_all = powers / pack.converter_efficiency
    for j in range(powers.shape[1]):
        longest = float(durations[:, j].max(initial=0.0))
        if longest <= 0.0:
            continue
        n_sub = max(1, math.ceil(longest / h_max - 1e-9))
        h = durations[:, j] / n_sub
        for _ in range(n_sub):
            if not run.alive.any():
                return run.result(shape)
            run.advance(step, pb_all[:, j], h, j)
    return run.result(shape)


def _discharge_one(pack, powers, durations, state, shape, h_max) -> Discharge:
    soc, v_ts, v_tl = (float(np.asarray(a, float).reshape(-1)[0]) for a in (state.soc, state.v_ts, state.v_tl))
    s, v1, v2, ok, vmin, charge, energy, seg, tcut = scalar.discharge_one(
        pack, powers.tolist(), durations.tolist(), soc, v_ts, v_tl, h_max, CUTOFF_BISECTIONS)
    full = lambda x, dtype=float: np.full(shape, x, dtype=dtype)   # noqa: E731
    return Discharge(PackState(full(s), full(v1), full(v2)), full(ok, bool), full(vmin), full(charge),
                     full(energy), full(seg, int), full(tcut))


def time_to_cutoff_s(pack: LipoPack, power_w, state: PackState, scheme: str = "fast",
                     max_step_s: float | None = None, limit_s: float | None = None) -> np.ndarray:
    """Time [s] a constant drone-side power ``power_w`` [W] can be drawn from ``state``.

    ``inf`` where the power is zero; 0 where it cannot be delivered at all.
    ``limit_s`` bounds the search (default: twice the time the remaining
    charge would last at the nominal voltage).
    """
    step, h_max = _scheme(scheme, max_step_s)
    power = np.asarray(power_w, dtype=float)
    shape = np.broadcast_shapes(power.shape, np.shape(state.soc))
    pb = np.broadcast_to(power / pack.converter_efficiency, shape).reshape(-1)
    run = _Run(pack, state, shape)
    positive = pb > 0
    run.alive &= positive
    if limit_s is None:
        left_j = np.maximum(run.s - pack.reserve_soc, 0.0) * pack.nominal_energy_j
        limit_s = float(np.max(np.where(positive, 2.0 * left_j / np.where(positive, pb, 1.0), 0.0), initial=0.0))
    if scheme == "fast" and pb.size == 1:
        return np.full(shape, scalar.time_to_cutoff_one(pack, float(power.reshape(-1)[0]), float(run.s[0]),
                                                        float(run.v1[0]), float(run.v2[0]), h_max,
                                                        CUTOFF_BISECTIONS, limit_s))
    h = np.full(pb.size, h_max)
    while run.alive.any() and run.t.max() <= limit_s:
        run.advance(step, pb, h, 0)
    out = np.where(positive, np.where(np.isnan(run.tcut), np.inf, run.tcut), np.inf)
    return out.reshape(shape)
