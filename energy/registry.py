"""Energy models by name.

>>> from truckdrone.energy import get_model, preset
>>> model = get_model("r3", preset("zhang-small").drone)

The built-in models (:data:`truckdrone.energy.models.builtin.BUILTIN_MODELS`) are registered
when this module is imported; :func:`register` adds further ones.
"""

from __future__ import annotations

from dataclasses import dataclass

from truckdrone.energy.errors import UnknownNameError
from truckdrone.energy.models.base import EnergyModel
from truckdrone.energy.models.builtin import BUILTIN_MODELS

_MODELS: dict[str, type[EnergyModel]] = {}


def register(cls: type[EnergyModel]) -> type[EnergyModel]:
    """Add a model class to the registry under ``cls.name``."""
    if not cls.name:
        raise ValueError(f"{cls.__name__} has no name")
    _MODELS[cls.name] = cls
    return cls


for _cls in BUILTIN_MODELS:
    register(_cls)


@dataclass(frozen=True)
class ModelInfo:
    """Name, source and kind of a registered model."""

    name: str
    source: str
    kind: str


def model_names() -> list[str]:
    """Names of all registered models, sorted."""
    return sorted(_MODELS)


def model_info() -> list[ModelInfo]:
    """Name, source and kind of every registered model."""
    return [ModelInfo(n, _MODELS[n].source, _MODELS[n].kind) for n in sorted(_MODELS)]


def model_class(name: str) -> type[EnergyModel]:
    """The class registered as ``name``; :class:`UnknownNameError` if none."""
    try:
        return _MODELS[name]
    except KeyError:
        raise UnknownNameError("energy model", name, _MODELS) from None


def get_model(name: str, drone, environment=None, **params) -> EnergyModel:
    """Instantiate the model ``name`` for ``drone``.

    Parameters
    ----------
    name : str
        Registry name, e.g. ``"mfstsp-nonlinear"``.
    drone : energy.specs.Drone
    environment : energy.specs.Environment, optional
    **params
        Model parameters (e.g. ``endurance_s`` for ``fixed-time``); kept as
        ``model.params`` so that a problem file can record them.
    """
    model = model_class(name)(drone, environment, **params)
    model.params = dict(params)
    return model
