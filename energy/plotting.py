"""Plots of energy per metre and range (after Zhang et al. 2020, Figs 4–7)."""

from __future__ import annotations

import os
from typing import IO
from pathlib import Path

import numpy as np


def plot_epm_and_range(models, preset, out, payloads_kg=None, speeds_m_s=None) -> Path | IO[bytes]:
    """Draw E_pm (round trip, loaded out / empty back) and range against payload and airspeed.

    Parameters
    ----------
    models : list of EnergyModel
        Models of one drone.
    preset : energy.presets.Preset
        Supplies the battery for the range and the nominal operating point.
    out : str, Path or binary file
        PNG file to write, or an open binary file to write the PNG to
        (the command line hands one from ``instances.atomic.open_output``).
    payloads_kg, speeds_m_s : array_like, optional
        Grids [kg], [m/s]; default 0–1.5 × the max-payload-or-nominal and 1–30 m/s.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    drone = preset.drone
    top = drone.max_payload_kg if np.isfinite(drone.max_payload_kg) else 2 * max(drone.payload_kg, 0.5)
    payloads = np.linspace(0, top, 60) if payloads_kg is None else np.asarray(payloads_kg)
    speeds = np.linspace(1, 30, 117) if speeds_m_s is None else np.asarray(speeds_m_s)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), constrained_layout=True)
    for model in models:
        epm_p = model.epm_round_trip_j_per_m(payloads, drone.cruise_speed_m_s)
        rng_p = model.range_m(preset.battery, payloads, drone.cruise_speed_m_s) / 1000
        epm_v = model.epm_round_trip_j_per_m(drone.payload_kg, speeds)
        rng_v = model.range_m(preset.battery, drone.payload_kg, speeds) / 1000
        axes[0, 0].plot(payloads, np.broadcast_to(epm_p, payloads.shape), label=model.name)
        axes[1, 0].plot(payloads, np.broadcast_to(rng_p, payloads.shape), label=model.name)
        axes[0, 1].plot(speeds, np.broadcast_to(epm_v, speeds.shape), label=model.name)
        axes[1, 1].plot(speeds, np.broadcast_to(rng_v, speeds.shape), label=model.name)
    axes[0, 0].set(xlabel="payload [kg]", ylabel="E_pm round trip [J/m]",
                   title=f"{preset.name}: E_pm vs payload at {drone.cruise_speed_m_s:g} m/s")
    axes[1, 0].set(xlabel="payload [kg]", ylabel="range [km]", title="range (eq. 17) vs payload")
    axes[0, 1].set(xlabel="airspeed [m/s]", ylabel="E_pm round trip [J/m]",
                   title=f"E_pm vs airspeed, payload {drone.payload_kg:g} kg")
    axes[1, 1].set(xlabel="airspeed [m/s]", ylabel="range [km]", title="range (eq. 17) vs airspeed")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.savefig(out, dpi=110, format="png")
    plt.close(fig)
    return Path(out) if isinstance(out, (str, os.PathLike)) else out
