"""State-of-charge-aware LiPo batteries: an equivalent circuit, its integrators and a SoC cache.

>>> from energy.lipo import LipoBattery, baek2018_pack
>>> battery = LipoBattery(baek2018_pack())
>>> battery.soc_after([80.0, 90.0], [60.0, 120.0])
"""

from truckdrone.energy.lipo.battery import LipoBattery
from truckdrone.energy.lipo.cell import CRM2006_PL383562, EcmCell, LipoPack, PackState, baek2018_pack
from truckdrone.energy.lipo.integrate import Discharge, discharge, time_to_cutoff_s

__all__ = ["CRM2006_PL383562", "Discharge", "EcmCell", "LipoBattery", "LipoPack", "PackState",
           "baek2018_pack", "discharge", "time_to_cutoff_s"]
