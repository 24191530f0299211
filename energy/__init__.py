"""Drone energy models behind one interface.

Specs (:class:`Drone`, :class:`Battery`, :class:`Environment`), flight
profiles, a registry of models by name (:func:`get_model`) and named drone
presets (:func:`preset`).  All quantities are SI: kg, m, s, J, W.
"""

from truckdrone.energy.errors import InputError, SpecError, UnknownNameError
from truckdrone.energy.models.base import EnergyModel, LimitModel
from truckdrone.energy.presets import Preset, matternet_m2, preset, preset_names
from truckdrone.energy.profile import FlightProfile, Segment, SegmentKind, climb, cruise, descent, hover, route_profile, service
from truckdrone.energy.registry import get_model, model_info, model_names
from truckdrone.energy.specs import LB_TO_KG, WH_TO_J, Battery, Drone, Environment

__all__ = [
    "Battery", "Drone", "EnergyModel", "Environment", "FlightProfile", "InputError", "LB_TO_KG",
    "LimitModel", "Preset", "Segment", "SegmentKind", "SpecError", "UnknownNameError", "WH_TO_J",
    "climb", "cruise", "descent", "get_model", "hover", "matternet_m2", "model_info", "model_names",
    "preset", "preset_names", "route_profile", "service",
]
