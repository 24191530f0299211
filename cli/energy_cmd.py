"""``truckdrone energy``: models, drone presets, energy per metre, plots."""

from __future__ import annotations

from truckdrone.cli.energy_tasks_cmd import add_tasks_parser
from truckdrone.cli.model_args import build_model, parse_params
from truckdrone.cli.output import add_no_clobber, check_outputs, check_png
from truckdrone.energy import model_info, preset, preset_names
from truckdrone.energy.errors import SpecError
from truckdrone.energy.presets import _PRESETS
from truckdrone.instances.atomic import open_output


def add_parser(sub) -> None:
    p = sub.add_parser("energy", help="drone energy models")
    esub = p.add_subparsers(dest="energy_command", required=True)

    q = esub.add_parser("models", help="list energy models")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_models)

    q = esub.add_parser("drones", help="list drone presets")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_drones)

    q = esub.add_parser("epm", help="power, energy per metre and range at one operating point")
    q.add_argument("--model", required=True, help="energy model name (truckdrone energy models)")
    q.add_argument("--drone", required=True, help="preset name (truckdrone energy drones)")
    q.add_argument("--payload", type=float, default=None, help="payload [kg] (default: the preset's)")
    q.add_argument("--speed", type=float, default=None, help="airspeed [m/s] (default: the preset's cruise speed)")
    q.add_argument("--headwind", type=float, default=None, help="headwind [m/s] (default: the preset's)")
    q.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="model parameter, e.g. endurance_s=1200 for fixed-time (repeatable)")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_epm)

    _add_plot(esub)
    add_tasks_parser(esub)


def cmd_models(args):
    rows = [{"name": i.name, "source": i.source, "kind": i.kind} for i in model_info()]
    if args.json:
        return rows
    return {"_text": "\n".join(f"{r['name']:<18} {r['kind']:<11} {r['source']}" for r in rows)}


def cmd_drones(args):
    rows = [{"name": n, "source": _PRESETS[n].source} for n in preset_names()]
    if args.json:
        return rows
    return {"_text": "\n".join(f"{r['name']:<24} {r['source']}" for r in rows)}


def epm_report(model, p, payload_kg=None, speed_m_s=None) -> dict:
    """The ``energy epm`` document for one operating point."""
    payload = p.drone.payload_kg if payload_kg is None else payload_kg
    speed = p.drone.cruise_speed_m_s if speed_m_s is None else speed_m_s
    if payload < 0:
        raise SpecError("payload", f"must be non-negative, got {payload} kg")
    if payload > p.drone.max_payload_kg:
        raise SpecError("payload", f"{payload} kg exceeds the preset's capacity {p.drone.max_payload_kg:.4g} kg")
    if not speed > 0:
        raise SpecError("speed", f"must be positive, got {speed} m/s")
    mass = model.total_mass_kg
    loaded = float(model.epm_j_per_m(payload, speed))
    empty = float(model.epm_j_per_m(0.0, speed))
    return {
        "model": model.name,
        "drone": p.name,
        "payload_kg": payload,
        "speed_m_s": speed,
        "headwind_m_s": model.environment.headwind_m_s,
        "power_loaded_w": float(model.power_w(mass(payload), speed, 0.0)),
        "power_empty_w": float(model.power_w(mass(0.0), speed, 0.0)),
        "epm_loaded_j_per_m": loaded,
        "epm_empty_j_per_m": empty,
        "epm_round_trip_j_per_m": 0.5 * (loaded + empty),
        "range_km": float(model.range_m(p.battery, payload, speed)) / 1000.0,
    }


def cmd_epm(args):
    model, p = build_model(args.model, args.drone, args.headwind, parse_params(args.param))
    return epm_report(model, p, args.payload, args.speed)


def _add_plot(esub) -> None:
    q = esub.add_parser("plot", help="E_pm and range against payload and airspeed (Zhang et al. Figs 4-7)")
    q.add_argument("--drone", required=True, help="preset name (truckdrone energy drones)")
    q.add_argument("--models", default="ld,rh,r2,r3,liu,tseng,linear", help="energy models, separated by commas")
    q.add_argument("--out", required=True, help="PNG file")
    add_no_clobber(q)
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_plot)


def cmd_plot(args):
    from truckdrone.energy.plotting import plot_epm_and_range

    check_outputs({"--out": args.out})
    check_png(args.out, "--out")
    names = [n.strip() for n in args.models.split(",") if n.strip()]
    p = preset(args.drone)
    models = [build_model(n, args.drone)[0] for n in names]
    with open_output(args.out, binary=True) as fh:
        plot_epm_and_range(models, p, fh)
    return {"plot": args.out, "models": names, "drone": p.name}
