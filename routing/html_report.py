"""Interactive reports of plans: map, timeline, energy by flight phase and summary, in one HTML file.

:func:`report` turns a problem and a plan (a :class:`~truckdrone.routing.result.Result`
or a bare :class:`~truckdrone.routing.solution.Solution`) into a :class:`Report`:
four plotly figures (``map``, ``timeline``, ``energy``, ``summary``) and the
tables they draw (``timeline``, ``flights``, ``phases``), for a notebook or for
:func:`write_html`.  :func:`compare` takes the plans of one problem made under
several energy models, re-evaluates each plan under every other model and gives
a :class:`Comparison` (feasibility matrix, makespans, energy per delivery, maps
side by side).  :func:`write_html` writes reports and comparisons to one
self-contained HTML file: plotly's JavaScript is inlined, so the file opens
without a network.

The map draws node coordinates as they are: (x, y) in m, or (longitude,
latitude) in degrees with the latitude axis stretched by 1 / cos(latitude) so
that distances look right.  With ``tiles`` a latitude/longitude map is drawn
over web-map tiles (OpenStreetMap's by default, :data:`OSM_TILES`): the tiles
are images under the same plotly traces, fetched when the page opens; where
they cannot be fetched (no network) they are left out and the map looks as it
does without them.  Problems in metres keep the plain view.  The figures are
plotly's, which inlines its JavaScript in the page, so a report opens offline.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence
from urllib.parse import urlsplit

import numpy as np
import pandas as pd

from truckdrone.energy.errors import InputError
from truckdrone.energy.profile import FlightProfile, SegmentKind as K
from truckdrone.energy.specs import segment_energy_j
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.multitrip.evaluate import trip_segments
from truckdrone.routing.problem import Problem
from truckdrone.routing.result import Result
from truckdrone.routing.solution import Evaluation, Solution, Trip
from truckdrone.routing.sorties import route_flight_profile
from truckdrone.routing.views import based_part, local_trips

PHASES = ("take-off", "cruise loaded", "cruise empty", "hover", "landing", "on the ground")
"""Flight phases of the energy chart, in flight order of one leg."""

PHASE_COLOURS = {"take-off": "#d62728", "cruise loaded": "#1f77b4", "cruise empty": "#9ecae1",
                 "hover": "#ff7f0e", "landing": "#2ca02c", "on the ground": "#c7c7c7"}

ACTIVITY_COLOURS = {"travel": "#555555", "serve": "#8c564b", "launch": "#2ca02c", "recover": "#d62728",
                    "round trip": "#bcbd22", "wait": "#c0c0c0", "fly": "#1f77b4", "service": "#9467bd",
                    "hover": "#ff7f0e"}
"""Colour of each timeline activity."""

DRONE_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                 "#bcbd22", "#7f7f7f")

TIMELINE_COLUMNS = ["vehicle", "activity", "from_node", "to_node", "start_s", "end_s", "detail"]
FLIGHT_COLUMNS = ["flight", "drone", "kind", "customers", "start_s", "end_s", "energy_j", "usable_j",
                  "flight_s", "endurance_s", "slack_s", "legs", "cruise_speeds_m_s", "payload_kg"]
PHASE_COLUMNS = ["flight", "phase", "duration_s", "energy_j"]

_EPS_S = 1e-9

OSM_TILES = "https://tile.openstreetmap.org/{z}/{x}/{y}.png"
"""The map tiles drawn with ``tiles=True``: OpenStreetMap's standard tile server (XYZ URL template)."""

OSM_ATTRIBUTION = "© OpenStreetMap contributors"

MAX_TILE_ZOOM = 18
"""Deepest zoom level of the tiles asked for (OpenStreetMap serves 0 to 19)."""

MAX_MERCATOR_LAT_DEG = 85.0511287798
"""Latitude where web-map tiles end [deg]."""


def _local_trip_reports(part, reports):
    """Each trip report with its trip in the based view's numbering and its drone class there."""
    classes = part.problem.drone_class_index
    for r, local in zip(reports, local_trips(part, [_as_trip(r) for r in reports])):
        yield r, local, int(classes[local.drone])


def _plotly():
    """plotly's figure modules, imported on first use (they take a while to load)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots
    return go, make_subplots


@dataclass(frozen=True)
class Report:
    """Figures and tables of one plan.

    Attributes
    ----------
    title : str
    figures : dict of str to plotly Figure
        ``"summary"`` (a table), ``"map"``, ``"timeline"`` (Gantt chart of the
        truck and every drone, with the makespan) and ``"energy"`` (every
        sortie and trip by flight phase against its battery, or against its
        endurance window [s] under a limit model).
    summary : dict
        The numbers of the summary table (energies in Wh, CO₂e in kg).
    timeline : pandas.DataFrame
        One row per drawn activity (:data:`TIMELINE_COLUMNS`), times [s].
    flights : pandas.DataFrame
        One row per sortie and trip (:data:`FLIGHT_COLUMNS`): energy [J],
        usable battery [J], flight time and endurance window [s], its legs
        (``"D→3"``, …) and the cruise ground speed flown on each [m/s] (a
        sortie's from its schedule, :attr:`SortieTiming.speeds_m_s`, so chosen
        speeds are shown as flown; 0 for a leg of no length), payload at
        take-off [kg].
    phases : pandas.DataFrame
        One row per flight and phase of :data:`PHASES` (:data:`PHASE_COLUMNS`):
        duration [s] and energy [J], waiting hover included.
    energy_axis : {"energy", "time"}
        What the energy chart draws: energy [Wh] against the usable battery,
        or, when some drone has a limit model (no power curve), time [s]
        against the endurance window.
    """

    title: str
    figures: dict
    summary: dict
    timeline: pd.DataFrame
    flights: pd.DataFrame
    phases: pd.DataFrame
    energy_axis: str

    def write_html(self, path) -> Path:
        """This report alone as a self-contained HTML file (see :func:`write_html`)."""
        return write_html(path, self, title=self.title)


@dataclass(frozen=True)
class Comparison:
    """Plans of one problem under several energy models, each re-evaluated under every model.

    Attributes
    ----------
    models : tuple of str
        The energy models, in the order given.
    frame : pandas.DataFrame
        One row per (plan model, evaluation model): ``makespan_s``, ``feasible``,
        ``violations`` (count), ``drone_energy_j``, ``drone_deliveries``,
        ``drone_wh_per_delivery``, ``co2e_kg_per_delivery`` (truck and drones,
        NaN without road distances or under a limit model).
    reports : tuple of Report
        Each plan under its own model.
    figures : dict of str to plotly Figure
        ``"feasibility"`` (plan × evaluation model, makespan as text),
        ``"makespan"``, ``"energy"`` (drone energy per drone delivery [Wh])
        and ``"maps"`` (the plans side by side).
    """

    models: tuple[str, ...]
    frame: pd.DataFrame
    reports: tuple[Report, ...]
    figures: dict

    def write_html(self, path, title: str | None = None) -> Path:
        """The comparison and every plan's report as one HTML file (see :func:`write_html`)."""
        return write_html(path, self, title=title)


# --- tables -----------------------------------------------------------------------------------------

def _plan(problem: Problem, plan: Result | Solution) -> tuple[Solution | None, Evaluation | None, Result | None]:
    if isinstance(plan, Result):
        return plan.solution, plan.evaluation, plan
    if isinstance(plan, Solution):
        return plan, evaluate(problem, plan), None
    raise InputError(f"report: expected a Result or a Solution, got {type(plan).__name__}")


def _label(problem: Problem, node: int) -> str:
    return "depot" if node in (problem.depot, problem.end_depot) else str(problem.node_ids[node])


def _path_label(problem: Problem, stops: Sequence[int]) -> str:
    return "→".join("D" if n in (problem.depot, problem.end_depot) else str(problem.node_ids[n]) for n in stops)


def _phase(kind: int, payload_kg: float) -> str:
    if kind == K.CLIMB:
        return "take-off"
    if kind == K.DESCENT:
        return "landing"
    if kind == K.HOVER:
        return "hover"
    if kind == K.CRUISE:
        return "cruise loaded" if payload_kg > 1e-12 else "cruise empty"
    return "on the ground"


def _profile_phases(model, profile: FlightProfile, extra_hover_s: float = 0.0) -> dict[str, tuple[float, float]]:
    """(duration [s], energy [J]) of each phase of one profile, plus ``extra_hover_s`` of empty hovering."""
    kind = np.ravel(profile.kind)
    duration = np.ravel(profile.duration_s)
    payload = np.ravel(profile.payload_kg)
    energy = np.ravel(segment_energy_j(model.segment_power_w(profile), profile.duration_s))
    out = {p: [0.0, 0.0] for p in PHASES}
    for k, d, m, e in zip(kind, duration, payload, energy):
        cell = out[_phase(int(k), float(m))]
        cell[0] += float(d)
        cell[1] += float(e)
    if extra_hover_s > 0:
        final = float(np.ravel(profile.final_payload_kg)[0])
        out["hover"][0] += extra_hover_s
        out["hover"][1] += float(np.ravel(model.hover_power_w(final))[0]) * extra_hover_s
    return {p: (d, e) for p, (d, e) in out.items()}


def _legs(problem: Problem, stops: Sequence[int]) -> tuple[str, ...]:
    """Labels of the legs through ``stops``: ``("D→3", "3→5", "5→D")``."""
    return tuple(_path_label(problem, stops[k:k + 2]) for k in range(len(stops) - 1))


def _trip_speeds(cls, stops: Sequence[int]) -> tuple[float, ...]:
    """Cruise ground speed of each leg of a trip through ``stops`` (local numbering) [m/s], as its class's
    tables give it to the multi-trip evaluator (distance over cruise time; 0 for a leg with no cruise)."""
    out = []
    for a, b in zip(stops, stops[1:]):
        cruise = float(cls.cruise_s[a, b])
        out.append(float(cls.distance_m[a, b]) / cruise if cruise > 0 else 0.0)
    return tuple(out)


def flight_tables(problem: Problem, solution: Solution, evaluation: Evaluation) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The ``flights`` and ``phases`` tables of :class:`Report` for an evaluated plan.

    A sortie's phases are those of its flight profile at the leg speeds its
    schedule flies (:attr:`SortieTiming.speeds_m_s`), as the evaluator prices it.
    """
    flights, phases = [], []
    if evaluation.schedule is not None:
        for t in evaluation.schedule.sorties:
            s = t.sortie
            dtype = problem.uav(s.drone).type
            profile = route_flight_profile(problem, dtype, [np.array([n]) for n in s.stops],
                                           np.array([t.speeds_m_s]) if t.speeds_m_s else None)
            name = f"drone {s.drone}: {_path_label(problem, s.stops)}"
            battery = dtype.battery
            flights.append((name, s.drone, "sortie", s.customers, t.takeoff_s, t.touchdown_s, t.energy_j,
                            math.nan if battery is None else float(battery.usable_j), t.touchdown_s - t.takeoff_s,
                            t.endurance_s, t.slack_s, _legs(problem, s.stops), t.speeds_m_s,
                            float(sum(problem.parcel_kg[c] for c in s.customers))))
            for p, (d, e) in _profile_phases(dtype.model, profile, t.hover_s).items():
                phases.append((name, p, d, e))
    if evaluation.trips and problem.based:
        part = based_part(problem)
        mt = part.problem
        for r, local, k in _local_trip_reports(part, evaluation.trips):
            cls = mt.fleet[k]
            profile = FlightProfile.from_segments(trip_segments(mt, k, local.customers))
            name = f"drone {r.drone}: {_path_label(problem, (0, *r.customers, 0))}"
            endurance = float(np.ravel(cls.model.max_duration_s(profile, cls.battery))[0])
            flights.append((name, r.drone, "trip", r.customers, r.start_s, r.end_s, r.energy_j,
                            math.nan if cls.battery is None else float(cls.battery.usable_j), r.flight_s,
                            endurance, endurance - r.flight_s, _legs(problem, (0, *r.customers, 0)),
                            _trip_speeds(cls, (0, *local.customers, 0)), r.payload_kg))
            for p, (d, e) in _profile_phases(cls.model, profile).items():
                phases.append((name, p, d, e))
    return pd.DataFrame(flights, columns=FLIGHT_COLUMNS), pd.DataFrame(phases, columns=PHASE_COLUMNS)


def _as_trip(report) -> Trip:
    """The trip a :class:`~truckdrone.routing.solution.TripReport` describes."""
    return Trip(report.drone, report.customers, report.start_s)


def timeline_table(problem: Problem, solution: Solution, evaluation: Evaluation) -> pd.DataFrame:
    """The ``timeline`` table of :class:`Report`: every activity of positive duration.

    The truck: travel, serve, launch, recover, round trip and wait (at a stop,
    the time no operation covers between arrival and departure).  A carried
    drone: fly, service and hover.  A based drone: fly, wait (on the ground
    before a customer's ready time) and service, leg by leg.
    """
    rows = []
    sch = evaluation.schedule
    if sch is not None:
        for r in sch.to_dataframe().itertuples():
            if r.activity.startswith(("launch", "recover", "round trip")):
                activity = r.activity.rsplit(" drone", 1)[0].replace(" of", "")
                detail = r.activity
            else:
                activity, detail = r.activity, ""
            rows.append((r.vehicle, activity, int(r.from_node), int(r.to_node), r.start_s, r.end_s, detail))
        busy: dict[int, list[tuple[float, float]]] = {}
        for o in sch.operations:
            busy.setdefault(o.node, []).append((o.start_s, o.end_s))
        for node in sch.arrival_s:
            t, leave = sch.arrival_s[node], sch.departure_s[node]
            for a, b in sorted(busy.get(node, [])) + [(leave, leave)]:
                if a > t + _EPS_S:
                    rows.append(("truck", "wait", node, node, t, min(a, leave), "truck waits"))
                t = max(t, b)
    if evaluation.trips and problem.based:
        part = based_part(problem)
        mt = part.problem
        for r, local, k in _local_trip_reports(part, evaluation.trips):
            cls = mt.fleet[k]
            vehicle = f"drone {r.drone}"
            t, here = r.start_s, 0
            for c_local, c in zip(local.customers, r.customers):
                arrive = t + float(cls.time_s[here, c_local])
                rows.append((vehicle, "fly", part.node(here), c, t, arrive, ""))
                start = max(arrive, float(mt.ready_s[c_local]))
                if start > arrive + _EPS_S:
                    rows.append((vehicle, "wait", c, c, arrive, start, "early: waits for the ready time"))
                t = start + float(mt.service_s[c_local])
                rows.append((vehicle, "service", c, c, start, t, ""))
                here = c_local
            rows.append((vehicle, "fly", part.node(here), 0, t, t + float(cls.time_s[here, 0]), ""))
    frame = pd.DataFrame(rows, columns=TIMELINE_COLUMNS)
    frame = frame[frame.end_s - frame.start_s > _EPS_S]
    return frame.sort_values(["start_s", "vehicle"], kind="stable").reset_index(drop=True)


def summary_numbers(problem: Problem, solution: Solution | None, evaluation: Evaluation | None,
                    result: Result | None = None) -> dict:
    """The summary of a plan: status, objective, bound and gap, served customers, energy and CO₂e per delivery."""
    from truckdrone.energy.sustainability.plan import plan_report

    models = sorted({u.type.model.name for u in problem.uavs})
    out = {"problem": problem.name, "problem class": problem.kind, "customers": problem.n_customers,
           "drones": f"{len(problem.carried)} carried, {len(problem.based)} based",
           "energy model": ", ".join(models) or "none", "rules": problem.rules.name,
           "objective": ", ".join(problem.objective)}
    if result is not None:
        out.update({"status": result.status, "runtime [s]": result.runtime_s,
                    "iterations": result.statistics.iterations,
                    "bound [s]": result.bound_s, "gap [%]": None if result.gap is None else 100.0 * result.gap})
    else:
        out["status"] = "evaluated"
    if solution is None or evaluation is None:
        out["feasible"] = False
        return out
    drone_customers = len(solution.drone_customers) + len(solution.trip_customers)
    truck_customers = len(solution.truck_customers(problem.end_depot))
    energies = evaluation.sortie_energy_j + [t.energy_j for t in evaluation.trips]
    out.update({"makespan [s]": evaluation.makespan_s, "feasible": bool(evaluation.feasible),
                "violations": len(evaluation.violations), "truck customers": truck_customers,
                "drone customers": drone_customers, "sorties": len(solution.sorties), "trips": len(solution.trips)})
    if energies and all(math.isfinite(e) for e in energies):
        route = solution.truck_route
        distance = None
        if problem.truck_distance_m is not None and route:
            distance = float(sum(problem.truck_distance_m[a, b] for a, b in zip(route, route[1:])))
        table = plan_report(n_truck_deliveries=truck_customers, n_drone_deliveries=drone_customers,
                            drone_energies_j=energies, truck_distance_m=distance if distance is not None else 0.0)
        out["drone energy [Wh]"] = float(table.loc["drones", "energy_wh"])
        out["drone energy per drone delivery [Wh]"] = _finite(table.loc["drones", "energy_wh_per_delivery"])
        out["drone CO₂e per drone delivery [kg]"] = _finite(table.loc["drones", "co2e_kg_per_delivery"])
        if distance is not None or not problem.has_truck:
            out["CO₂e per delivery, all vehicles [kg]"] = _finite(table.loc["total", "co2e_kg_per_delivery"])
    return out


def _finite(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


# --- figures ----------------------------------------------------------------------------------------

def _xy(problem: Problem) -> np.ndarray | None:
    if problem.coordinates is None:
        return None
    xy = np.asarray(problem.coordinates, dtype=float)
    return xy[:, ::-1] if problem.coordinate_system == "latlon" else xy


def _drone_colour(problem: Problem, drone: int) -> str:
    return DRONE_COLOURS[problem.drone_ids.index(drone) % len(DRONE_COLOURS)]


def _map_traces(go, problem: Problem, solution: Solution, evaluation: Evaluation | None, flights: pd.DataFrame,
                legend: bool = True) -> list:
    """Traces of the map: truck tour, each drone's flights (one line per flight), customers by server, depot."""
    xy = _xy(problem)
    traces = []
    route = list(solution.truck_route)
    arrival = evaluation.schedule.arrival_s if evaluation is not None and evaluation.schedule else {}
    if route:
        traces.append(go.Scatter(x=xy[route, 0], y=xy[route, 1], mode="lines", name="truck", legendgroup="truck",
                                 line=dict(color="#333333", width=2.5), hoverinfo="skip", showlegend=legend))
    flight_rows = {(r.drone, tuple(r.customers)): r for r in flights.itertuples()}
    paths: dict[int, list] = {}
    for s in solution.sorties:
        paths.setdefault(s.drone, []).append(s.stops)
    for t in solution.trips:
        paths.setdefault(t.drone, []).append((0, *t.customers, 0))
    for drone in sorted(paths):
        xs, ys = [], []
        for stops in paths[drone]:
            xs.extend([*xy[list(stops), 0], None])
            ys.extend([*xy[list(stops), 1], None])
        colour = _drone_colour(problem, drone)
        traces.append(go.Scatter(x=xs, y=ys, mode="lines", name=f"drone {drone}", legendgroup=f"drone {drone}",
                                 line=dict(color=colour, width=1.5, dash="dash"), hoverinfo="skip",
                                 showlegend=legend))
    labels = problem.n_customers <= 30
    truck_customers = solution.truck_customers(problem.end_depot)
    if truck_customers:
        text = [f"customer {_label(problem, c)}<br>parcel {problem.parcel_kg[c]:.3f} kg<br>truck"
                + (f", arrives {arrival[c]:.1f} s" if c in arrival else "") for c in truck_customers]
        traces.append(go.Scatter(x=xy[truck_customers, 0], y=xy[truck_customers, 1],
                                 mode="markers+text" if labels else "markers", name="truck customer",
                                 legendgroup="truck", marker=dict(color="#333333", size=9, symbol="circle"),
                                 text=[_label(problem, c) for c in truck_customers] if labels else None,
                                 textposition="top right", hovertext=text, hoverinfo="text", showlegend=legend))
    times = {}
    if evaluation is not None and evaluation.schedule is not None:
        for t in evaluation.schedule.sorties:
            for c, a in zip(t.sortie.customers, t.arrivals_s):
                times[c] = a
    served_by: dict[int, list[int]] = {}
    for s in solution.sorties:
        served_by.setdefault(s.drone, []).extend(s.customers)
    for t in solution.trips:
        served_by.setdefault(t.drone, []).extend(t.customers)
    for drone in sorted(served_by):
        customers = served_by[drone]
        text = []
        for c in customers:
            row = next((r for key, r in flight_rows.items() if key[0] == drone and c in key[1]), None)
            line = f"customer {_label(problem, c)}<br>parcel {problem.parcel_kg[c]:.3f} kg<br>drone {drone}"
            if c in times:
                line += f", arrives {times[c]:.1f} s"
            if row is not None:
                line += f"<br>flight {row.flight.split(': ', 1)[1]}<br>{row.start_s:.1f}–{row.end_s:.1f} s"
                if math.isfinite(row.energy_j):
                    line += f"<br>energy {row.energy_j / 3600:.2f} Wh"
                    if math.isfinite(row.usable_j):
                        line += f" of {row.usable_j / 3600:.2f} Wh"
                if math.isfinite(row.slack_s):
                    line += f"<br>slack {row.slack_s:.1f} s"
                line += f"<br>{_speeds_text(row)}"
            text.append(line)
        traces.append(go.Scatter(x=xy[customers, 0], y=xy[customers, 1], mode="markers+text" if labels else "markers",
                                 name=f"drone {drone} customer", legendgroup=f"drone {drone}",
                                 marker=dict(color=_drone_colour(problem, drone), size=10, symbol="triangle-up"),
                                 text=[_label(problem, c) for c in customers] if labels else None,
                                 textposition="top right", hovertext=text, hoverinfo="text", showlegend=legend))
    served = set(truck_customers) | set(solution.drone_customers) | set(solution.trip_customers)
    unserved = [c for c in problem.customers if c not in served]
    if unserved:
        traces.append(go.Scatter(x=xy[unserved, 0], y=xy[unserved, 1], mode="markers", name="not served",
                                 marker=dict(color="#ffffff", size=9, symbol="x", line=dict(color="#d62728", width=2)),
                                 hovertext=[f"customer {_label(problem, c)}: not served" for c in unserved],
                                 hoverinfo="text", showlegend=legend))
    traces.append(go.Scatter(x=xy[:1, 0], y=xy[:1, 1], mode="markers", name="depot", legendgroup="depot",
                             marker=dict(color="#000000", size=14, symbol="square"),
                             hovertext=["depot"], hoverinfo="text", showlegend=legend))
    return traces


def _axes_units(problem: Problem) -> tuple[str, str, float]:
    """Axis titles and the y:x scale ratio that keeps distances true."""
    if problem.coordinate_system == "latlon":
        lat = float(np.mean(np.asarray(problem.coordinates, dtype=float)[:, 0]))
        return "longitude [deg]", "latitude [deg]", 1.0 / max(math.cos(math.radians(lat)), 1e-6)
    return "x [m]", "y [m]", 1.0


def draws_tiles(problem: Problem) -> bool:
    """Whether a map of ``problem`` can lie on web-map tiles: its coordinates are latitude/longitude."""
    return problem.coordinates is not None and problem.coordinate_system == "latlon"


def _tile_template(tiles: bool | str) -> str | None:
    """The XYZ URL template ``tiles`` asks for (True: :data:`OSM_TILES`), or None for no tiles."""
    if tiles is False:
        return None
    if tiles is True:
        return OSM_TILES
    if not isinstance(tiles, str) or not all(f"{{{k}}}" in tiles for k in "zxy"):
        raise InputError(f"tiles: give True, False or a tile URL template with {{z}}, {{x}} and {{y}}, got {tiles!r}")
    return tiles


def _attribution(template: str) -> str:
    return OSM_ATTRIBUTION if template == OSM_TILES else f"map tiles: {urlsplit(template).netloc or template}"


def _tile_lat_deg(y: float, n: int) -> float:
    """Latitude of the northern edge of tile row ``y`` of ``n`` [deg] (web Mercator)."""
    return math.degrees(math.atan(math.sinh(math.pi * (1 - 2 * y / n))))


def tile_box(coordinates_deg, aspect: float = 1.0) -> tuple[float, float, float, float]:
    """The area a tiled map shows: the points with a margin of a tenth of their extent (at least 0.002°),
    widened or heightened to ``aspect``.

    Parameters
    ----------
    coordinates_deg : array of shape (n, 2)
        (latitude, longitude) of the points [deg].
    aspect : float
        Width over height of the area in true length (east–west over
        north–south), e.g. that of the plot it fills.

    Returns
    -------
    south, north, west, east : float
        Edges [deg], within the web-map's latitudes ±85.05° and longitudes ±180°.
    """
    lat_lon = np.asarray(coordinates_deg, dtype=float).reshape(-1, 2)
    lat, lon = lat_lon[:, 0], lat_lon[:, 1]
    half_lat = 0.6 * float(np.ptp(lat)) + 0.002
    half_lon = 0.6 * float(np.ptp(lon)) + 0.002
    mid_lat, mid_lon = (float(lat.min()) + float(lat.max())) / 2, (float(lon.min()) + float(lon.max())) / 2
    cos_lat = max(math.cos(math.radians(mid_lat)), 1e-6)
    half_lat = max(half_lat, half_lon * cos_lat / aspect)
    half_lon = max(half_lon, aspect * half_lat / cos_lat)
    return (max(mid_lat - half_lat, -MAX_MERCATOR_LAT_DEG), min(mid_lat + half_lat, MAX_MERCATOR_LAT_DEG),
            max(mid_lon - half_lon, -180.0), min(mid_lon + half_lon, 180.0))


def tile_images(box: tuple[float, float, float, float], template: str = OSM_TILES, max_tiles: int = 30,
                xref: str = "x", yref: str = "y") -> list[dict]:
    """plotly layout images of the web-map tiles over an area, at the deepest zoom that needs few tiles.

    Parameters
    ----------
    box : (south, north, west, east)
        The area [deg] (:func:`tile_box`).
    template : str
        XYZ tile URL with ``{z}``, ``{x}`` and ``{y}``.
    max_tiles : int
        Most tiles to cover ``box`` with.
    xref, yref : str
        The plotly axes (longitude, latitude) the images lie on.

    Returns
    -------
    list of dict
        One image per tile, stretched between its edges in degrees and drawn
        below the traces.  On axes linear in degrees a tile's rows keep their
        Mercator spacing, which over one tile differs from a linear one by
        less than a pixel at the zoom levels of a delivery area.
    """
    south, north, west, east = box

    def column(lon_deg: float, n: int) -> int:
        return min(max(int((lon_deg + 180.0) / 360.0 * n), 0), n - 1)

    def row(lat_deg: float, n: int) -> int:
        phi = math.radians(lat_deg)
        return min(max(int((1 - math.asinh(math.tan(phi)) / math.pi) / 2 * n), 0), n - 1)

    for zoom in range(MAX_TILE_ZOOM, -1, -1):
        n = 2 ** zoom
        x0, x1, y0, y1 = column(west, n), column(east, n), row(north, n), row(south, n)
        if (x1 - x0 + 1) * (y1 - y0 + 1) <= max_tiles:
            break
    images = []
    for x in range(x0, x1 + 1):
        for y in range(y0, y1 + 1):
            top, bottom = _tile_lat_deg(y, n), _tile_lat_deg(y + 1, n)
            images.append(dict(source=template.format(z=zoom, x=x, y=y), xref=xref, yref=yref,
                               x=x / n * 360.0 - 180.0, y=top, sizex=360.0 / n, sizey=top - bottom,
                               sizing="stretch", xanchor="left", yanchor="top", layer="below"))
    return images


def _add_tiles(fig, problem: Problem, template: str, max_tiles: int, aspect: float,
               axes: Sequence[tuple[str, str]]) -> None:
    """Tiles under each (x axis, y axis) pair of ``fig``, the axes fixed to the tiled area (the plot shrinks to
    keep distances true rather than show ground without tiles), the attribution in the last one's corner;
    the grid of degrees stays over them.  ``aspect``: width over height of one plot (see :func:`tile_box`)."""
    south, north, west, east = box = tile_box(problem.coordinates, aspect)
    for xref, yref in axes:
        for image in tile_images(box, template, max_tiles, xref, yref):
            fig.add_layout_image(image)
    xref, yref = axes[-1]
    fig.add_annotation(text=_attribution(template), xref=f"{xref} domain", yref=f"{yref} domain", x=1, y=0,
                       xanchor="right", yanchor="bottom", showarrow=False, font=dict(size=10, color="#333333"),
                       bgcolor="rgba(255,255,255,0.75)")
    fig.update_xaxes(range=[west, east], constrain="domain")
    fig.update_yaxes(range=[south, north], constrain="domain")


def map_figure(problem: Problem, solution: Solution, evaluation: Evaluation | None, flights: pd.DataFrame,
               title: str | None = None, tiles: bool | str = False):
    """The plan on a coordinate map, over web-map tiles with ``tiles`` (see the module's notes on lat/lon).

    ``tiles`` is True (:data:`OSM_TILES`), an XYZ tile URL template, or False;
    it is ignored for a problem whose coordinates are not latitude/longitude.
    """
    go, _ = _plotly()
    template = _tile_template(tiles)
    fig = go.Figure()
    if problem.coordinates is None:
        fig.add_annotation(text=f"problem {problem.name} has no coordinates to draw", showarrow=False)
        return fig
    for trace in _map_traces(go, problem, solution, evaluation, flights):
        fig.add_trace(trace)
    xlab, ylab, ratio = _axes_units(problem)
    fig.update_layout(title=title or "map", height=620, hovermode="closest", plot_bgcolor="#fafafa",
                      margin=dict(l=60, r=20, t=50, b=50))
    fig.update_xaxes(title=xlab, showgrid=True, gridcolor="#e5e5e5", zeroline=False)
    fig.update_yaxes(title=ylab, showgrid=True, gridcolor="#e5e5e5", zeroline=False, scaleanchor="x",
                     scaleratio=ratio)
    if template is not None and draws_tiles(problem):
        _add_tiles(fig, problem, template, 30, 1.8, [("x", "y")])
    return fig


def timeline_figure(problem: Problem, timeline: pd.DataFrame, makespan_s: float, title: str | None = None):
    """Gantt chart: one row per vehicle, one bar per activity, the makespan as a vertical line."""
    go, _ = _plotly()
    fig = go.Figure()
    vehicles = (["truck"] if problem.has_truck else []) + [f"drone {d}" for d in problem.drone_ids]
    for activity, colour in ACTIVITY_COLOURS.items():
        part = timeline[timeline.activity == activity]
        if part.empty:
            continue
        hover = [f"{r.vehicle}: {r.detail or r.activity} "
                 + (f"{_label(problem, r.from_node)}" if r.from_node == r.to_node else
                    f"{_label(problem, r.from_node)} → {_label(problem, r.to_node)}")
                 + f"<br>{r.start_s:.1f} – {r.end_s:.1f} s ({r.end_s - r.start_s:.1f} s)" for r in part.itertuples()]
        fig.add_trace(go.Bar(y=part.vehicle, x=part.end_s - part.start_s, base=part.start_s, orientation="h",
                             name=activity, marker=dict(color=colour, line=dict(color="#ffffff", width=0.5)),
                             hovertext=hover, hoverinfo="text"))
    if math.isfinite(makespan_s):
        fig.add_vline(x=makespan_s, line=dict(color="#d62728", width=2, dash="dot"),
                      annotation_text=f"makespan {makespan_s:.1f} s", annotation_position="top left",
                      annotation_yanchor="bottom")
    fig.update_layout(title=title or "timeline", barmode="overlay", bargap=0.35, height=190 + 38 * len(vehicles),
                      margin=dict(l=80, r=20, t=60, b=100),
                      legend=dict(orientation="h", yref="container", y=0.01, yanchor="bottom", x=0))
    fig.update_xaxes(title="time [s]", rangemode="tozero")
    fig.update_yaxes(categoryorder="array", categoryarray=vehicles[::-1], type="category")
    return fig


def _speeds_text(row) -> str:
    """The cruise speed of each leg of a ``flights`` row, for a hover text."""
    return "cruise speed per leg: " + ", ".join(f"{leg} {v:.2f} m/s"
                                                 for leg, v in zip(row.legs, row.cruise_speeds_m_s))


def energy_figure(flights: pd.DataFrame, phases: pd.DataFrame, axis: str, title: str | None = None):
    """Every sortie and trip as a stacked bar by flight phase, its battery (or endurance window) as a mark."""
    go, _ = _plotly()
    fig = go.Figure()
    names = list(flights.flight)
    time_axis = axis == "time"
    value = "duration_s" if time_axis else "energy_j"
    scale = 1.0 if time_axis else 1 / 3600
    unit = "s" if time_axis else "Wh"
    for phase in PHASES:
        part = phases[(phases.phase == phase) & (phases[value] > 0)]
        if part.empty:
            continue
        hover = [f"{r.flight}<br>{phase}: {r.energy_j / 3600:.3f} Wh over {r.duration_s:.1f} s"
                 if not time_axis else f"{r.flight}<br>{phase}: {r.duration_s:.1f} s" for r in part.itertuples()]
        fig.add_trace(go.Bar(y=part.flight, x=part[value] * scale, orientation="h", name=phase,
                             marker=dict(color=PHASE_COLOURS[phase]), hovertext=hover, hoverinfo="text"))
    limit = flights.endurance_s if time_axis else flights.usable_j * scale
    ok = np.isfinite(limit.to_numpy(dtype=float))
    if ok.any():
        rows = flights[ok]
        hover = []
        for r in rows.itertuples():
            used = f"{r.flight_s:.1f} s of {r.endurance_s:.1f} s" if time_axis else \
                f"{r.energy_j / 3600:.2f} Wh of {r.usable_j / 3600:.2f} Wh usable"
            hover.append(f"{r.flight}<br>{used}<br>payload {r.payload_kg:.3f} kg<br>{_speeds_text(r)}")
        fig.add_trace(go.Scatter(y=rows.flight, x=limit[ok], mode="markers",
                                 name="endurance window" if time_axis else "usable battery",
                                 marker=dict(symbol="line-ns-open", size=22, color="#000000", line=dict(width=3)),
                                 hovertext=hover, hoverinfo="text"))
    fig.update_layout(title=title or ("flight time by phase against the endurance window" if time_axis else
                                      "energy by flight phase against the usable battery"),
                      barmode="stack", height=200 + 24 * max(len(names), 1), margin=dict(l=220, r=20, t=60, b=100),
                      legend=dict(orientation="h", yref="container", y=0.01, yanchor="bottom", x=0,
                                  traceorder="normal"))
    fig.update_xaxes(title=f"{'time' if time_axis else 'energy'} [{unit}]", rangemode="tozero")
    fig.update_yaxes(categoryorder="array", categoryarray=names[::-1], type="category", automargin=True)
    return fig


def _fmt(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "∞" if math.isinf(v) else f"{v:,.3f}".rstrip("0").rstrip(".") if abs(v) < 1e6 else f"{v:.4g}"
    return str(v)


def summary_figure(summary: dict, violations: Sequence[str] = (), title: str | None = None):
    """The summary as a two-column table, then the first violations."""
    go, _ = _plotly()
    keys = list(summary) + [f"violation {k + 1}" for k in range(min(len(violations), 10))]
    values = [_fmt(v) for v in summary.values()] + list(violations[:10])
    fig = go.Figure(go.Table(header=dict(values=["", "value"], fill_color="#e5e5e5", align="left"),
                             cells=dict(values=[keys, values], align="left", height=24),
                             columnwidth=[1, 2]))
    fig.update_layout(title=title or "summary", height=80 + 25 * (len(keys) + 1), margin=dict(l=10, r=10, t=50, b=10))
    return fig


# --- the API ----------------------------------------------------------------------------------------

def report(problem: Problem, result: Result | Solution, title: str | None = None, tiles: bool | str = False) -> Report:
    """Figures and tables of one plan.

    Parameters
    ----------
    problem : Problem
    result : Result or Solution
        A solver's result (its evaluation is used as it is), or a plan, which
        is evaluated here.
    title : str, optional
        Default: the problem's name and the energy model.
    tiles : bool or str
        Draw a latitude/longitude map over web-map tiles: True for
        OpenStreetMap's (:data:`OSM_TILES`), or an XYZ tile URL template with
        ``{z}``, ``{x}`` and ``{y}``.  The tiles are fetched when the page
        opens and left out where they cannot be.  Ignored for problems in
        metres (:func:`draws_tiles`), whose map stays the plain view.

    Returns
    -------
    Report
    """
    solution, evaluation, res = _plan(problem, result)
    models = ", ".join(sorted({u.type.model.name for u in problem.uavs}))
    title = title or f"{problem.name}" + (f" ({models})" if models else "")
    summary = summary_numbers(problem, solution, evaluation, res)
    violations = list(evaluation.violations) if evaluation is not None else ["no plan"]
    figures = {"summary": summary_figure(summary, violations, "summary")}
    if solution is None or evaluation is None:
        empty_f, empty_p = pd.DataFrame(columns=FLIGHT_COLUMNS), pd.DataFrame(columns=PHASE_COLUMNS)
        return Report(title, figures, summary, pd.DataFrame(columns=TIMELINE_COLUMNS), empty_f, empty_p, "energy")
    flights, phases = flight_tables(problem, solution, evaluation)
    timeline = timeline_table(problem, solution, evaluation)
    axis = "time" if any(u.type.model.kind == "limit" for u in problem.uavs) else "energy"
    figures["map"] = map_figure(problem, solution, evaluation, flights, tiles=tiles)
    figures["timeline"] = timeline_figure(problem, timeline, evaluation.makespan_s)
    figures["energy"] = energy_figure(flights, phases, axis)
    return Report(title, figures, summary, timeline, flights, phases, axis)


def compare(problems: Mapping[str, Problem], results: Mapping[str, Result], tiles: bool | str = False) -> Comparison:
    """Each model's plan re-evaluated under every model.

    Parameters
    ----------
    problems : mapping of str to Problem
        One problem read under each energy model (same nodes, vehicles and
        rules; only the drones' energy model differs), keyed by model name.
    results : mapping of str to Result
        The plan made under each model, same keys.
    tiles : bool or str
        Web-map tiles under the maps of a latitude/longitude problem, as in
        :func:`report`.

    Returns
    -------
    Comparison
    """
    go, make_subplots = _plotly()
    template = _tile_template(tiles)
    models = tuple(problems)
    if set(results) != set(models):
        raise InputError(f"compare: plans for {sorted(results)} but problems for {sorted(models)}")
    rows = []
    for plan_model in models:
        solution = results[plan_model].solution
        for eval_model in models:
            problem = problems[eval_model]
            if solution is None:
                rows.append((plan_model, eval_model, math.inf, False, 0, math.nan, 0, math.nan, math.nan))
                continue
            ev = results[plan_model].evaluation if eval_model == plan_model else evaluate(problem, solution)
            s = summary_numbers(problem, solution, ev)
            rows.append((plan_model, eval_model, ev.makespan_s, bool(ev.feasible), len(ev.violations),
                         ev.energy_j, s["drone customers"], s.get("drone energy per drone delivery [Wh]") or math.nan,
                         s.get("CO₂e per delivery, all vehicles [kg]") or math.nan))
    frame = pd.DataFrame(rows, columns=["plan_model", "eval_model", "makespan_s", "feasible", "violations",
                                        "drone_energy_j", "drone_deliveries", "drone_wh_per_delivery",
                                        "co2e_kg_per_delivery"])
    reports = tuple(report(problems[m], results[m], title=f"plan under {m}", tiles=tiles) for m in models)
    figures = {}
    feas = frame.pivot(index="plan_model", columns="eval_model", values="feasible").loc[list(models), list(models)]
    span = frame.pivot(index="plan_model", columns="eval_model", values="makespan_s").loc[list(models), list(models)]
    text = [[f"{span.iloc[i, j]:.1f} s<br>{'feasible' if feas.iloc[i, j] else 'INFEASIBLE'}"
             for j in range(len(models))] for i in range(len(models))]
    fig = go.Figure(go.Heatmap(z=feas.to_numpy(dtype=float), x=list(models), y=list(models), text=text,
                               texttemplate="%{text}", zmin=0, zmax=1, showscale=False, xgap=2, ygap=2,
                               colorscale=[[0, "#f4a6a6"], [1, "#a6dba0"]], hoverinfo="text"))
    fig.update_layout(title="feasibility and makespan of each plan (rows) under each model (columns)",
                      height=160 + 70 * len(models), margin=dict(l=140, r=20, t=60, b=80))
    fig.update_xaxes(title="evaluated under", side="bottom", type="category")
    fig.update_yaxes(title="planned under", autorange="reversed", type="category")
    figures["feasibility"] = fig
    own = frame[frame.plan_model == frame.eval_model]
    fig = go.Figure(go.Bar(x=list(own.plan_model), y=[v if math.isfinite(v) else None for v in own.makespan_s],
                           marker=dict(color=[DRONE_COLOURS[k % len(DRONE_COLOURS)] for k in range(len(own))]),
                           text=[f"{v:.1f} s" for v in own.makespan_s], textposition="outside"))
    fig.update_layout(title="makespan of each plan under its own model", height=380, yaxis_title="makespan [s]",
                      margin=dict(l=60, r=20, t=60, b=60))
    fig.update_xaxes(type="category")
    figures["makespan"] = fig
    epd = frame.pivot(index="plan_model", columns="eval_model", values="drone_wh_per_delivery").loc[
        list(models), list(models)]
    z = epd.to_numpy(dtype=float)
    fig = go.Figure(go.Heatmap(z=np.where(np.isfinite(z), z, np.nan), x=list(models), y=list(models),
                               text=[[("—" if not math.isfinite(v) else f"{v:.2f} Wh") for v in row] for row in z],
                               texttemplate="%{text}", colorscale="Blues", xgap=2, ygap=2, hoverinfo="text",
                               colorbar=dict(title="Wh")))
    fig.update_layout(title="drone energy per drone delivery [Wh]: plan (rows) under each model (columns)",
                      height=160 + 70 * len(models), margin=dict(l=140, r=20, t=60, b=80))
    fig.update_xaxes(title="evaluated under", type="category")
    fig.update_yaxes(title="planned under", autorange="reversed", type="category")
    figures["energy"] = fig
    base = problems[models[0]]
    if base.coordinates is not None:
        fig = make_subplots(rows=1, cols=len(models), subplot_titles=[
            f"{m}: {results[m].objective_s:.1f} s" for m in models], horizontal_spacing=0.03)
        xlab, ylab, ratio = _axes_units(base)
        for k, (m, rep) in enumerate(zip(models, reports)):
            res = results[m]
            if res.solution is None:
                continue
            for trace in _map_traces(go, problems[m], res.solution, res.evaluation, rep.flights, legend=k == 0):
                fig.add_trace(trace, row=1, col=k + 1)
            suffix = "" if k == 0 else str(k + 1)
            fig.update_yaxes(scaleanchor=f"x{suffix}", scaleratio=ratio, row=1, col=k + 1,
                             title=ylab if k == 0 else None, showgrid=True, gridcolor="#e5e5e5", zeroline=False)
            fig.update_xaxes(title=xlab, row=1, col=k + 1, showgrid=True, gridcolor="#e5e5e5", zeroline=False)
        fig.update_layout(title="the plans side by side", height=520, plot_bgcolor="#fafafa",
                          margin=dict(l=60, r=20, t=80, b=50))
        if template is not None and draws_tiles(base):
            axes = [(f"x{'' if k == 0 else k + 1}", f"y{'' if k == 0 else k + 1}") for k in range(len(models))]
            _add_tiles(fig, base, template, 12, 2.4 / len(models), axes)
        figures["maps"] = fig
    return Comparison(models, frame, reports, figures)


# --- HTML -------------------------------------------------------------------------------------------

_STYLE = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 1.5em auto; max-width: 1250px;
       color: #222; padding: 0 1em; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ddd; }
nav a { margin-right: 1em; } .figure { margin: 0.5em 0 1.5em; }
"""


def _figure_html(fig, div_id: str, name: str) -> str:
    body = fig.to_html(full_html=False, include_plotlyjs=False, div_id=div_id,
                       config={"displaylogo": False, "responsive": True})
    return f'<div class="figure" data-figure="{name}">{body}</div>'


def _report_html(rep: Report, prefix: str) -> list[str]:
    parts = [f'<h2 id="{prefix}">{html.escape(rep.title)}</h2>']
    for name in ("summary", "map", "timeline", "energy"):
        if name in rep.figures:
            parts.append(_figure_html(rep.figures[name], f"{prefix}-{name}", name))
    return parts


def write_html(path, *parts: Report | Comparison, title: str | None = None) -> Path:
    """Reports and comparisons as one self-contained HTML file.

    Parameters
    ----------
    path : str, Path or text file
        The file to write (UTF-8), or an open text file to write the page to.
    *parts : Report or Comparison
        In page order; a comparison is followed by the report of each of its plans.
    title : str, optional
        Page title (default: the first part's title).

    Returns
    -------
    Path
        ``path``.
    """
    if not parts:
        raise InputError("write_html: nothing to write (give at least one report)")
    _plotly()
    from plotly.offline import get_plotlyjs

    title = title or (parts[0].title if isinstance(parts[0], Report) else "comparison of energy models")
    body, nav = [], []
    for k, part in enumerate(parts):
        if isinstance(part, Report):
            nav.append((f"r{k}", part.title))
            body.extend(_report_html(part, f"r{k}"))
        elif isinstance(part, Comparison):
            nav.append((f"c{k}", "comparison"))
            body.append(f'<h2 id="c{k}">comparison: {html.escape(", ".join(part.models))}</h2>')
            for name in ("feasibility", "makespan", "energy", "maps"):
                if name in part.figures:
                    body.append(_figure_html(part.figures[name], f"c{k}-{name}", f"compare-{name}"))
            for j, rep in enumerate(part.reports):
                nav.append((f"c{k}r{j}", rep.title))
                body.extend(_report_html(rep, f"c{k}r{j}"))
        else:
            raise InputError(f"write_html: expected a Report or a Comparison, got {type(part).__name__}")
    links = " ".join(f'<a href="#{a}">{html.escape(t)}</a>' for a, t in nav)
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{_STYLE}</style>"
            f"<script type=\"text/javascript\">{get_plotlyjs()}</script></head>\n<body>"
            f"<h1>{html.escape(title)}</h1><nav>{links}</nav>\n" + "\n".join(body) + "\n</body></html>\n")
    if hasattr(path, "write"):  # an open text file (the command line hands one from instances.atomic)
        path.write(page)
        return path
    path = Path(path)
    path.write_text(page, encoding="utf-8")
    return path
