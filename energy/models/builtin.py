"""The built-in energy models, in the order :mod:`truckdrone.energy.registry` registers them."""

from truckdrone.energy.models.baek import BaekArDrone
from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.models.dandrea import LiftToDrag
from truckdrone.energy.models.dorling import DorlingLinear, RotorcraftHover
from truckdrone.energy.models.fixed import FixedRange, FixedTime, Unlimited
from truckdrone.energy.models.kirschstein import Kirschstein
from truckdrone.energy.models.liu import Liu
from truckdrone.energy.models.murray_raj import MurrayRajLinear, MurrayRajNonlinear
from truckdrone.energy.models.stolaroff import Stolaroff
from truckdrone.energy.models.tseng import TsengRegression

BUILTIN_MODELS: tuple[type[EnergyModel], ...] = (
    FixedRange,
    FixedTime,
    Unlimited,
    MurrayRajNonlinear,
    MurrayRajLinear,
    LiftToDrag,
    RotorcraftHover,
    DorlingLinear,
    TsengRegression,
    BaekArDrone,
    Stolaroff,
    Kirschstein,
    Liu,
)
