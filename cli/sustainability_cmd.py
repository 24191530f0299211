"""``truckdrone sustainability``: energy, CO₂e and cost of drones vs ground vehicles (Figliozzi 2018)."""

from __future__ import annotations

import dataclasses

from truckdrone.energy import preset
from truckdrone.energy.errors import InputError
from truckdrone.energy.sustainability import (DEFAULT_K_L, DIESEL_VAN_PHASE, FIGLIOZZI_FACTORS, FIGLIOZZI_FACTORS_AS_PRINTED,
                                   GROUND_VEHICLES, TABLE9_RANGE_KM, TRICYCLE_PHASE, UAVS, CPFHAssumptions,
                                   Utilization, breakeven_customers, cost_per_flying_hour, ground_vehicle,
                                   kg_co2e_per_km, one_to_one, per_delivery, rho_n, route_distance_km,
                                   table9_utilization, uav, uav_from_energy_preset, uav_vehicle_phase)
from truckdrone.cli.model_args import build_model, parse_params


def add_parser(sub) -> None:
    p = sub.add_parser("sustainability", help="energy, CO2e and cost per delivery (Figliozzi 2018)")
    ssub = p.add_subparsers(dest="sustainability_command", required=True)

    q = ssub.add_parser("one-to-one", help="rho_1 and Table 5 measures of a UAV against a ground vehicle")
    _add_uav_vehicle(q)
    q.add_argument("--k-c", type=float, default=1.0, help="depot-customer circuity factor k_c (default 1)")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_one_to_one)

    q = ssub.add_parser("one-to-many", help="rho_n for n customers on one ground route")
    _add_uav_vehicle(q)
    _add_area(q)
    q.add_argument("--customers", type=float, required=True, help="customers per route n")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_one_to_many)

    q = ssub.add_parser("breakeven", help="customers per route n* at which the ground vehicle matches the UAV")
    _add_uav_vehicle(q)
    _add_area(q)
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_breakeven)

    q = ssub.add_parser("per-delivery", help="vehicle-phase CO2e per delivery (Tables 8-9)")
    q.add_argument("--vehicle", default="all", help="md4-3000, e-tricycle, diesel-van or all (default)")
    q.add_argument("--deliveries-per-day", type=float, default=None,
                   help="deliveries per day (default: the vehicle's Table 9 value; needs one --vehicle)")
    q.add_argument("--days-per-year", type=float, default=None,
                   help="working days per year (default: the vehicle's Table 9 value; needs one --vehicle)")
    q.add_argument("--life-years", type=float, default=None,
                   help="vehicle life [years] (default: the vehicle's Table 9 value; needs one --vehicle)")
    q.add_argument("--batteries", type=int, default=4, help="UAV batteries over its life n_b (default 4)")
    q.add_argument("--battery-kg-co2e-per-kwh", type=float, default=140.0, help="e_b (default 140)")
    q.add_argument("--frame-kg-co2e-per-kg", type=float, default=9.3, help="e_t (default 9.3)")
    _add_factors(q)
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_per_delivery)

    q = ssub.add_parser("cpfh", help="UAV cost per flying hour (Tables 1-2)")
    for field in dataclasses.fields(CPFHAssumptions):
        q.add_argument("--" + field.name.replace("_", "-"), type=float, default=field.default,
                       help=f"default {field.default}")
    q.add_argument("--json", action="store_true")
    q.set_defaults(func=cmd_cpfh)


def _add_uav_vehicle(q) -> None:
    q.add_argument("--drone", default="md4-3000",
                   help=f"UAV preset ({', '.join(sorted(UAVS))}); with --model any drone preset")
    q.add_argument("--vehicle", default="diesel-van", help=f"ground vehicle ({', '.join(GROUND_VEHICLES)})")
    q.add_argument("--uav-wh-per-km", type=float, default=None, help="UAV energy per km e1u [Wh/km]")
    q.add_argument("--model", default=None, help="energy model giving e1u (truckdrone energy models)")
    q.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="model parameter, e.g. recharging_efficiency=0.73 for ld (repeatable)")
    q.add_argument("--payload", type=float, default=None, help="payload [kg] with --model")
    q.add_argument("--speed", type=float, default=None, help="airspeed [m/s] with --model")
    _add_factors(q)


def _add_area(q) -> None:
    q.add_argument("--avg-distance-km", type=float, required=True, help="average depot-customer distance [km]")
    q.add_argument("--area-km2", type=float, required=True, help="service area [km2]")
    q.add_argument("--k-l", type=float, default=DEFAULT_K_L, help=f"local circuity factor (default {DEFAULT_K_L})")
    q.add_argument("--k-c", type=float, default=1.0, help="depot-customer circuity factor (default 1)")
    q.add_argument("--routes", type=int, default=None, metavar="M",
                   help="routes (vehicles) m: use the small-n distance 2 k_c d + k_l (n-m)/n sqrt(nA)")


def _add_factors(q) -> None:
    q.add_argument("--as-printed", action="store_true",
                   help="read the diesel WTT+TTW factor per gallon as per kWh, as Table 5 prints it")
    q.add_argument("--gtb-kg-per-kwh", type=float, default=None, help="grid GTB factor [kg CO2e/kWh]")
    q.add_argument("--wtt-kg-per-l", type=float, default=None, help="diesel WTT factor [kg CO2e/l]")
    q.add_argument("--ttw-kg-per-l", type=float, default=None, help="diesel TTW factor [kg CO2e/l]")


def _factors(args):
    base = FIGLIOZZI_FACTORS_AS_PRINTED if args.as_printed else FIGLIOZZI_FACTORS
    changes = {name: value for name, value in (("gtb_kg_co2e_per_kwh", args.gtb_kg_per_kwh),
                                               ("wtt_kg_co2e_per_l", args.wtt_kg_per_l),
                                               ("ttw_kg_co2e_per_l", args.ttw_kg_per_l)) if value is not None}
    return dataclasses.replace(base, **changes)


def _uav(args):
    if args.model is not None:
        if args.uav_wh_per_km is not None:
            raise InputError("--uav-wh-per-km and --model exclude each other")
        model, p = build_model(args.model, args.drone, params=parse_params(args.param))
        return uav_from_energy_preset(p, model, args.payload, args.speed)
    for option in ("payload", "speed"):
        if getattr(args, option) is not None:
            raise InputError(f"--{option} needs --model (the tabulated UAV has a fixed operating point)")
    if args.param:
        raise InputError("--param needs --model")
    if args.drone not in UAVS:
        preset(args.drone)  # an unknown name fails here, naming every drone preset
        raise InputError(f"--drone {args.drone!r} has no tabulated energy per km; add --model NAME "
                         f"(tabulated: {', '.join(sorted(UAVS))})")
    u = uav(args.drone)
    if args.uav_wh_per_km is not None:
        u = dataclasses.replace(u, energy_wh_per_km=args.uav_wh_per_km)
    return u


def _common(args):
    return _uav(args), ground_vehicle(args.vehicle), _factors(args)


def cmd_one_to_one(args):
    u, v, factors = _common(args)
    r = one_to_one(u, v, factors, circuity=args.k_c)
    doc = dataclasses.asdict(r)
    doc["ratios"] = r.ratios
    doc["emission_units"] = "as-printed" if factors.diesel_per_gallon_as_per_kwh else "consistent"
    return doc


def _route_inputs(args):
    u, v, factors = _common(args)
    co2_u = float(kg_co2e_per_km(u.wh_per_km, factors.kg_co2e_per_kwh(u.powertrain)))
    co2_v = float(kg_co2e_per_km(v.energy_wh_per_km, factors.kg_co2e_per_kwh(v.powertrain)))
    geometry = dict(avg_distance_km=args.avg_distance_km, area_km2=args.area_km2, k_l=args.k_l, k_c=args.k_c,
                    n_vehicles=args.routes)
    return u, v, co2_u, co2_v, geometry


def cmd_one_to_many(args):
    u, v, co2_u, co2_v, g = _route_inputs(args)
    n = args.customers
    d_n = float(route_distance_km(n, **g))
    return {
        "uav": u.name, "vehicle": v.name, "customers": n, **g,
        "uav_wh_per_km": u.wh_per_km, "vehicle_wh_per_km": v.energy_wh_per_km,
        "route_km": d_n, "uav_km": 2.0 * n * args.avg_distance_km,
        "uav_energy_wh": 2.0 * n * args.avg_distance_km * u.wh_per_km,
        "vehicle_energy_wh": d_n * v.energy_wh_per_km,
        "uav_co2e_kg": 2.0 * n * args.avg_distance_km * co2_u, "vehicle_co2e_kg": d_n * co2_v,
        "rho_energy": float(rho_n(n, v.energy_wh_per_km, u.wh_per_km, **g)),
        "rho_emissions": float(rho_n(n, co2_v, co2_u, **g)),
    }


def cmd_breakeven(args):
    u, v, co2_u, co2_v, g = _route_inputs(args)
    rho_energy = v.energy_wh_per_km / u.wh_per_km
    rho_emissions = co2_v / co2_u
    return {
        "uav": u.name, "vehicle": v.name, **g,
        "uav_wh_per_km": u.wh_per_km, "vehicle_wh_per_km": v.energy_wh_per_km,
        "rho_energy": rho_energy, "rho_emissions": rho_emissions,
        "n_star": float(breakeven_customers(rho_energy, **g)),
        "n_star_emissions": float(breakeven_customers(rho_emissions, **g)),
    }


def cmd_per_delivery(args):
    factors = _factors(args)
    names = ["md4-3000", "e-tricycle", "diesel-van"] if args.vehicle == "all" else [args.vehicle]
    overrides = {"deliveries_per_day": args.deliveries_per_day, "days_per_year": args.days_per_year,
                 "life_years": args.life_years}
    if args.vehicle == "all" and any(v is not None for v in overrides.values()):
        raise InputError("--deliveries-per-day, --days-per-year and --life-years need one --vehicle")
    rows = []
    for name in names:
        utilization = table9_utilization(name)
        utilization = Utilization(**{k: (getattr(utilization, k) if v is None else v) for k, v in overrides.items()})
        if name == "md4-3000":
            phase = uav_vehicle_phase(uav(name), args.batteries, args.battery_kg_co2e_per_kwh,
                                      args.frame_kg_co2e_per_kg)
            vehicle_wh, powertrain = uav(name).wh_per_km, "electric"
        else:
            phase = TRICYCLE_PHASE if name == "e-tricycle" else DIESEL_VAN_PHASE
            gv = ground_vehicle(name)
            vehicle_wh, powertrain = gv.energy_wh_per_km, gv.powertrain
        operational = float(kg_co2e_per_km(vehicle_wh, factors.kg_co2e_per_kwh(powertrain)))
        pd_ = per_delivery(phase, utilization, operational, TABLE9_RANGE_KM[name])
        rows.append({
            "vehicle": name, "battery_kg_co2e": phase.battery_kg_co2e, "vehicle_kg_co2e": phase.vehicle_kg_co2e,
            "kg_co2e_per_kg_tare": phase.kg_co2e_per_kg_tare, "kg_co2e_per_kg_payload": phase.kg_co2e_per_kg_payload,
            "deliveries_per_day": utilization.deliveries_per_day, "days_per_year": utilization.days_per_year,
            "life_years": utilization.life_years, "kg_co2e_per_delivery": pd_.kg_co2e_per_delivery,
            "operational_kg_co2e_per_km": operational, "equivalent_km": pd_.equivalent_km,
            "range_km": pd_.range_km, "equivalent_percent_of_range": pd_.equivalent_percent_of_range,
        })
    return rows


def cmd_cpfh(args):
    a = CPFHAssumptions(**{f.name: getattr(args, f.name) for f in dataclasses.fields(CPFHAssumptions)})
    c = cost_per_flying_hour(a)
    return {"assumptions": dataclasses.asdict(a), "usd_per_hour": c.items, "percent": c.percentages,
            "total_usd_per_hour": c.total_usd_per_hour, "usd_per_delivery": c.usd_per_delivery}
