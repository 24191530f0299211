"""Energy models by name.

>>> from energy import get_model, preset
>>> model = get_model("r3", preset("zhang-small").drone)
"""

from __future__ import annotations

from dataclasses import dataclass

from truckdrone.energy.errors import UnknownNameError
from truckdrone.energy.models.base import EnergyModel

_MODELS: dict[str, type[EnergyModel]] = {}


def register(cls: type[EnergyModel]) -> type[EnergyModel]:
    """Add a model class to the registry under ``cls.name``."""
    if not cls.name:
        raise ValueError(f"{cls.__name__} has no name")
    _MODELS[cls.name] = cls
    return cls


def _load_builtin() -> None:
    from truckdrone.energy.models import builtin  # noqa: F401  (registers every built-in model)


@dataclass(frozen=True)
class ModelInfo:
    """Name, source and kind of a registered model."""

    name: str
    source: str
    kind: str


def model_names() -> list[str]:
    """Names of all registered models, sorted."""
    _load_builtin()
    return sorted(_MODELS)


def model_info() -> list[ModelInfo]:
    """Name, source and kind of every registered model."""
    _load_builtin()
    return [ModelInfo(n, _MODELS[n].source, _MODELS[n].kind) for n in sorted(_MODELS)]


def model_class(name: str) -> type[EnergyModel]:
    """The class registered as ``name``; :class:`UnknownNameError` if none."""
    _load_builtin()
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
