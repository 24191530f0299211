"""Equivalent-circuit LiPo cells and packs (Chen & Rincón-Mora 2006 form).

A cell is an open-circuit voltage source OCV(s) in series with a resistance
R0(s) and two RC pairs (short and long transients), all functions of the
state of charge s ∈ [0, 1]:

* OCV(s) = a e^{b s} + c₀ + c₁ s + c₂ s² + c₃ s³  [V]
* R0(s), R_ts(s), R_tl(s) = a e^{b s} + c  [Ω]
* C_ts(s), C_tl(s) = a e^{b s} + c  [F]

M. Chen and G. A. Rincón-Mora, *Accurate electrical battery model capable of
predicting runtime and I–V performance*, IEEE Trans. Energy Conversion 21(2)
(2006) 504–511, Fig. 5 and the fitted equations of §III for a TCL PL-383562
Li-polymer cell (850 mAh).

A :class:`LipoPack` scales the cell to n_s cells in series and a capacity
C_pack: voltages × n_s, resistances × n_s / (C_pack / C_cell) × ``r_scale``;
the RC time constants R·C are kept.  It also carries what the discharge needs
besides the circuit: the cut-off voltage, the DC/DC converter efficiency
between the pack and the drone, an optional Peukert rate-capacity exponent and
a SoC reserve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from truckdrone.energy.errors import SpecError

SOC_FIT_FLOOR = 0.02
"""Lowest SoC at which the RC fits are evaluated: below ~1.1 % the published
C_ts and C_tl fits turn negative.  The OCV fit itself reaches 3.0 V/cell at 1.2 %,
so a 3.0-V/cell cut-off stops the discharge before the clamp matters."""


@dataclass(frozen=True)
class EcmCell:
    """Fitted two-RC equivalent circuit of one cell.

    Parameters
    ----------
    name : str
        Identifier.
    capacity_ah : float
        Capacity the fit refers to [Ah].
    nominal_v : float
        Nominal cell voltage [V].
    ocv : tuple of 6 floats
        (a, b, c₀, c₁, c₂, c₃) of OCV(s) [V].
    r0, r_ts, c_ts, r_tl, c_tl : tuple of 3 floats
        (a, b, c) of a e^{b s} + c for the series resistance [Ω], the short
        transient RC pair [Ω, F] and the long transient RC pair [Ω, F].
    source : str
        Where the numbers come from.
    """

    name: str
    capacity_ah: float
    nominal_v: float
    ocv: tuple[float, float, float, float, float, float]
    r0: tuple[float, float, float]
    r_ts: tuple[float, float, float]
    c_ts: tuple[float, float, float]
    r_tl: tuple[float, float, float]
    c_tl: tuple[float, float, float]
    source: str = ""


CRM2006_PL383562 = EcmCell(
    name="crm2006-pl383562",
    capacity_ah=0.85,
    nominal_v=3.7,
    ocv=(-1.031, -35.0, 3.685, 0.2156, -0.1178, 0.3201),
    r0=(0.1562, -24.37, 0.07446),
    r_ts=(0.3208, -29.14, 0.04669),
    c_ts=(-752.9, -13.51, 703.6),
    r_tl=(6.603, -155.2, 0.04984),
    c_tl=(-6056.0, -27.12, 4475.0),
    source="Chen & Rincon-Mora (2006), TCL PL-383562 850 mAh Li-polymer cell, fitted equations",
)
"""The published fit of Chen & Rincón-Mora (2006); time constants ≈ 33 s and ≈ 220 s."""


def _exp_fit(coef, s):
    a, b, c = coef
    return a * np.exp(b * s) + c


@dataclass(frozen=True)
class PackState:
    """Electrical state of a pack: SoC and the two RC voltages [V], arrays of one shape."""

    soc: np.ndarray
    v_ts: np.ndarray
    v_tl: np.ndarray

    @classmethod
    def rested(cls, soc) -> "PackState":
        """A pack at rest (RC pairs discharged) at ``soc``."""
        soc = np.asarray(soc, dtype=float)
        return cls(soc, np.zeros_like(soc), np.zeros_like(soc))


@dataclass(frozen=True)
class LipoPack:
    """A LiPo pack built from an :class:`EcmCell`.

    Parameters
    ----------
    name : str
        Identifier.
    cell : EcmCell
        The fitted cell.
    n_series : int
        Cells in series n_s.
    capacity_ah : float
        Pack capacity C_pack [Ah]; the parallel count is C_pack / C_cell
        (need not be an integer: cells of another size are scaled).
    cutoff_v : float
        Pack terminal voltage at which discharge stops [V].
    converter_efficiency : float
        Efficiency η of the converter between pack and drone: the pack supplies
        P_drone / η (Baek et al. 2018, §4.2.2 and §5.1: 0.9).
    peukert_exponent : float
        Rate-capacity exponent k ≥ 1: charge is counted as I·(I/I_1C)^(k−1)
        (k = 1: plain Coulomb counting).
    r_scale : float
        Multiplies every resistance (cells of a lower or higher internal
        resistance than the fitted one); time constants are kept.
    reserve_soc : float
        SoC in [0, 1) below which the pack counts as exhausted.
    source : str
        Where the numbers come from.
    """

    name: str
    cell: EcmCell
    n_series: int
    capacity_ah: float
    cutoff_v: float
    converter_efficiency: float = 1.0
    peukert_exponent: float = 1.0
    r_scale: float = 1.0
    reserve_soc: float = 0.0
    source: str = ""

    def __post_init__(self):
        if not isinstance(self.n_series, int) or isinstance(self.n_series, bool) or self.n_series < 1:
            raise SpecError("n_series", f"must be a positive integer, got {self.n_series!r}")
        for field in ("capacity_ah", "cutoff_v", "r_scale"):
            value = getattr(self, field)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise SpecError(field, f"must be a positive number, got {value!r}")
        if not (isinstance(self.converter_efficiency, (int, float)) and 0 < self.converter_efficiency <= 1):
            raise SpecError("converter_efficiency", f"must lie in (0, 1], got {self.converter_efficiency!r}")
        if not (isinstance(self.peukert_exponent, (int, float)) and 1.0 <= self.peukert_exponent < 2.0):
            raise SpecError("peukert_exponent", f"must lie in [1, 2), got {self.peukert_exponent!r}")
        if not (isinstance(self.reserve_soc, (int, float)) and 0.0 <= self.reserve_soc < 1.0):
            raise SpecError("reserve_soc", f"must lie in [0, 1), got {self.reserve_soc!r}")
        if self.cutoff_v >= self.n_series * self.ocv_cell_v(1.0):
            raise SpecError("cutoff_v", f"{self.cutoff_v} V is not below the full-pack OCV")

    def with_(self, **changes) -> "LipoPack":
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    @property
    def parallel_factor(self) -> float:
        """C_pack / C_cell: the equivalent number of cells in parallel."""
        return self.capacity_ah / self.cell.capacity_ah

    @property
    def nominal_v(self) -> float:
        """Nominal pack voltage n_s × V_nom,cell [V]."""
        return self.n_series * self.cell.nominal_v

    @property
    def nominal_energy_j(self) -> float:
        """Nominal stored energy V_nom × C_pack [J]."""
        return self.nominal_v * self.capacity_ah * 3600.0

    def ocv_cell_v(self, soc) -> np.ndarray:
        """Open-circuit voltage of one cell [V] at SoC ``soc``."""
        a, b, c0, c1, c2, c3 = self.cell.ocv
        s = np.asarray(soc, dtype=float)
        return a * np.exp(b * s) + c0 + s * (c1 + s * (c2 + s * c3))

    def circuit(self, soc):
        """Pack-level circuit at SoC ``soc``.

        Returns
        -------
        ocv_v, r0_ohm, r_ts_ohm, tau_ts_s, r_tl_ohm, tau_tl_s : ndarray
            Open-circuit voltage [V], series resistance [Ω], and resistance [Ω]
            and time constant [s] of the short and long RC pairs.
        """
        s = np.clip(np.asarray(soc, dtype=float), SOC_FIT_FLOOR, 1.0)
        cell = self.cell
        r_factor = self.n_series / self.parallel_factor * self.r_scale
        r_ts = _exp_fit(cell.r_ts, s)
        r_tl = _exp_fit(cell.r_tl, s)
        return (self.n_series * self.ocv_cell_v(np.asarray(soc, dtype=float)),
                r_factor * _exp_fit(cell.r0, s),
                r_factor * r_ts, r_ts * _exp_fit(cell.c_ts, s),
                r_factor * r_tl, r_tl * _exp_fit(cell.c_tl, s))

    def rate_factor(self, current_a) -> np.ndarray:
        """Peukert factor (I / I_1C)^(k−1) multiplying the counted charge (1 when k = 1)."""
        i = np.maximum(np.asarray(current_a, dtype=float), 0.0)
        if self.peukert_exponent == 1.0:
            return np.ones_like(i)
        return (i / self.capacity_ah) ** (self.peukert_exponent - 1.0)


BAEK2018_CAPACITY_AH = 2.583
"""Pack capacity that makes energy summing leave 15 % after Baek et al.'s Table 3 (see docs/battery.md)."""


def baek2018_pack(capacity_ah: float = BAEK2018_CAPACITY_AH, peukert_exponent: float = 1.05,
                  r_scale: float = 0.3) -> LipoPack:
    """The 3S pack of Baek et al. (2018, §5.1) on the Chen & Rincón-Mora cell.

    Stated by the paper: 11.1 V nominal (3S), 9.0 V cut-off, converter
    efficiency 0.9.  Chosen here (``docs/battery.md`` §2 and §4): capacity
    2.583 Ah instead of the stated 5 Ah (which the paper's tasks use only ~40 %
    of), resistance 0.3 × the CRM fit (a drone-grade pack; about 50 mΩ total),
    Peukert exponent 1.05 (an assumption; no published PX-04 value).
    """
    return LipoPack(name="baek-2018-3s", cell=CRM2006_PL383562, n_series=3, capacity_ah=capacity_ah,
                    cutoff_v=9.0, converter_efficiency=0.9, peukert_exponent=peukert_exponent,
                    r_scale=r_scale, source="Baek et al. (2018) §5.1 pack on the Chen & Rincon-Mora (2006) "
                    "cell; capacity, r_scale and Peukert exponent calibrated/assumed (docs/battery.md)")
