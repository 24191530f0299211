"""Energy models from command-line arguments: ``--param KEY=VALUE`` items and a drone preset name.

Shared by the ``energy``, ``energy tasks`` and ``sustainability`` commands.
"""

from __future__ import annotations

import dataclasses

from truckdrone.energy import get_model, preset
from truckdrone.energy.errors import InputError


def parse_params(items: list[str]) -> dict:
    """``["k=v", …]`` → ``{k: v}`` (numbers as float, other values as strings, e.g. ``fit=dji-m100``).

    A malformed item is an :class:`InputError`.
    """
    params = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key or not value:
            raise InputError(f"--param {item!r}: expected KEY=VALUE")
        try:
            params[key] = float(value)
        except ValueError:
            params[key] = value
    return params


def build_model(model_name: str, preset_name: str, headwind=None, params=None):
    """Model ``model_name`` for preset ``preset_name`` → (model, preset)."""
    p = preset(preset_name)
    env = p.environment
    if headwind is not None:
        env = dataclasses.replace(env, headwind_m_s=headwind)
    try:
        model = get_model(model_name, p.drone, env, **(params or {}))
    except TypeError as exc:
        raise InputError(f"model {model_name!r}: {exc}") from None
    return model, p
