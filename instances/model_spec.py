"""Energy models together with the name and parameters they were built from.

A problem file must record how each energy model was built.  Models made by
:func:`energy.get_model` keep their parameters as ``model.params``;
:func:`model_spec` gives name and parameters back for writing.
"""

from __future__ import annotations

import inspect

from truckdrone.energy import Drone, Environment, get_model
from truckdrone.energy.errors import InputError
from truckdrone.energy.models.base import EnergyModel

def model_parameters(cls) -> list[str]:
    """Constructor parameters of a model class other than ``drone`` and ``environment``."""
    return [p for p in list(inspect.signature(cls.__init__).parameters)[1:] if p not in ("drone", "environment")]


def make_model(name: str, drone: Drone, environment: Environment | None = None, params: dict | None = None):
    """``get_model(name, drone, environment, **params)``."""
    return get_model(name, drone, environment, **dict(params or {}))


def model_spec(model: EnergyModel) -> tuple[str, dict]:
    """Name and constructor parameters of ``model``.

    Models built by :func:`energy.get_model` are known exactly (``model.params``);
    for others every constructor parameter must be readable as an attribute
    of the same name (or ``<name>_limit``) holding a plain number, string or boolean.
    """
    if hasattr(model, "params"):
        return model.name, dict(model.params)
    params = {}
    for p in model_parameters(type(model)):
        for attr in (p, f"{p}_limit"):
            value = getattr(model, attr, None)
            if isinstance(value, (bool, int, float, str)):
                params[p] = value
                break
        else:
            raise InputError(f"energy model {model.name!r}: parameter {p!r} cannot be recovered for writing; "
                             f"build the model with energy.get_model")
    return model.name, params
