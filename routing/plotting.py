"""Maps of truck-and-drone plans (matplotlib)."""

from __future__ import annotations

import os
from typing import IO
from pathlib import Path

import numpy as np

from truckdrone.routing.problem import Problem
from truckdrone.routing.solution import Solution


def plot_solution(problem: Problem, solution: Solution, out, title: str | None = None) -> Path | IO[bytes]:
    """Draw the truck route (solid) and the sorties (dashed, one colour per drone) to a PNG.

    Parameters
    ----------
    problem : Problem
        Must carry coordinates ((lat, lon) degrees or (x, y) metres).
    solution : Solution
    out : str, Path or binary file
        PNG file, or an open binary file to write the PNG to (the command
        line hands one from ``instances.atomic.open_output``).
    title : str, optional
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from truckdrone.energy.errors import InputError

    if problem.coordinates is None:
        raise InputError(f"problem {problem.name} has no coordinates to draw")
    xy = np.asarray(problem.coordinates, dtype=float)
    if problem.coordinate_system == "latlon":
        xy = xy[:, ::-1]  # x = longitude, y = latitude
    fig, ax = plt.subplots(figsize=(8, 7), constrained_layout=True)
    route = list(solution.truck_route)
    ax.plot(xy[route, 0], xy[route, 1], "-", color="0.25", lw=1.6, label="truck", zorder=2)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    drones = sorted({s.drone for s in solution.sorties})
    for s in solution.sorties:
        col = colours[drones.index(s.drone) % len(colours)]
        stops = list(s.stops)
        ax.plot(xy[stops, 0], xy[stops, 1], "--", color=col, lw=1.2, zorder=3,
                label=f"drone {s.drone}" if s is next(t for t in solution.sorties if t.drone == s.drone) else None)
    drone_customers = set(solution.drone_customers)
    customers = np.array(list(problem.customers))
    by_drone = np.array([c in drone_customers for c in customers], dtype=bool)
    ax.scatter(xy[customers[~by_drone], 0], xy[customers[~by_drone], 1], s=28, c="0.25", zorder=4,
               label="truck customer")
    ax.scatter(xy[customers[by_drone], 0], xy[customers[by_drone], 1], s=36, marker="^", c="tab:orange",
               zorder=4, label="drone customer")
    ax.scatter(xy[0, 0], xy[0, 1], s=90, marker="s", c="k", zorder=5, label="depot")
    for c in customers:
        ax.annotate(str(c), xy[c], textcoords="offset points", xytext=(3, 3), fontsize=7)
    ax.set_title(title or problem.name)
    if problem.coordinate_system == "latlon":
        ax.set(xlabel="longitude [deg]", ylabel="latitude [deg]")
    else:
        ax.set(xlabel="x [m]", ylabel="y [m]")
    ax.legend(fontsize=8, loc="best")
    ax.set_aspect("equal", adjustable="datalim")
    fig.savefig(out, dpi=110, format="png")
    plt.close(fig)
    return Path(out) if isinstance(out, (str, os.PathLike)) else out
