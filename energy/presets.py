"""Named drones with their batteries, environments and sources.

>>> from energy import preset
>>> p = preset("zhang-small")
>>> p.drone.body_mass_kg, p.battery.usable_j
"""

from __future__ import annotations

from dataclasses import dataclass

from truckdrone.energy.errors import UnknownNameError
from truckdrone.energy.specs import LB_TO_KG, Battery, Drone, Environment


@dataclass(frozen=True)
class Preset:
    """A drone with its battery and environment, and where the numbers come from."""

    name: str
    drone: Drone
    battery: Battery
    environment: Environment
    source: str


_PRESETS: dict[str, Preset] = {}


def register_preset(p: Preset) -> Preset:
    """Add ``p`` to the preset table."""
    _PRESETS[p.name] = p
    return p


def preset(name: str) -> Preset:
    """The preset called ``name``; :class:`UnknownNameError` if none."""
    try:
        return _PRESETS[name]
    except KeyError:
        raise UnknownNameError("drone preset", name, _PRESETS) from None


def preset_names() -> list[str]:
    """All preset names, sorted."""
    return sorted(_PRESETS)


# --- Zhang, Campbell, Sweeney & Hupman (2020), Appendix C ------------------------------------

ZHANG_ENVIRONMENT = Environment(air_density_kg_m3=1.225, gravity_m_s2=9.807, headwind_m_s=0.0)
"""Table C.1: ρ = 1.225 kg/m³, g = 9.807 m/s², no wind."""


def _zhang_battery(mass_kg: float) -> Battery:
    # Table C.1: s_batt = 540 000 J/kg, γ = 0.5, f = 1.2.
    return Battery(specific_energy_j_per_kg=540_000.0, mass_kg=mass_kg,
                   depth_of_discharge=0.5, safety_factor=1.2)


register_preset(Preset(
    "zhang-small",
    Drone(name="zhang-small", body_mass_kg=1.07, battery_mass_kg=1.0, payload_kg=0.5,
          n_rotors=4, rotor_area_m2=0.05067, n_blades=4, blade_chord_m=0.0157,
          blade_lift_coef=0.271, blade_drag_coef=0.012,
          body_drag_coef=1.49, body_area_m2=0.0599, battery_drag_coef=1.0, battery_area_m2=0.0037,
          payload_drag_coef=2.2, payload_area_m2=0.0135, lift_to_drag=3.0, efficiency=0.7,
          avionics_power_w=0.0, induced_power_factor=1.0, cruise_speed_m_s=10.0),
    _zhang_battery(1.0), ZHANG_ENVIRONMENT,
    "Zhang et al. (2020), Tables C.1-C.2, small drone (after Stolaroff et al. 2018)"))

register_preset(Preset(
    "zhang-large",
    Drone(name="zhang-large", body_mass_kg=7.0, battery_mass_kg=10.0, payload_kg=7.0,
          n_rotors=8, rotor_area_m2=0.027, n_blades=3, blade_chord_m=0.1,
          blade_lift_coef=0.4, blade_drag_coef=0.075,
          body_drag_coef=1.49, body_area_m2=0.224, battery_drag_coef=1.0, battery_area_m2=0.015,
          payload_drag_coef=2.2, payload_area_m2=0.0929, lift_to_drag=3.0, efficiency=0.7,
          avionics_power_w=0.0, induced_power_factor=1.0, cruise_speed_m_s=10.0),
    _zhang_battery(10.0), ZHANG_ENVIRONMENT,
    "Zhang et al. (2020), Tables C.1-C.2, large drone (after Stolaroff et al. 2018)"))


# --- Murray & Raj (2020): the UAV of the mFSTSP vehicle files -------------------------------

MFSTSP_VEHICLES = {
    # file: (takeoff, cruise, landing [m/s], batteryPower [J], range class)
    101: (15.6464, 31.2928, 7.8232, 457_503.0, "low"),
    102: (15.6464, 31.2928, 7.8232, 904_033.0, "high"),
    103: (7.8232, 15.6464, 3.9116, 291_094.0, "low"),
    104: (7.8232, 15.6464, 3.9116, 562_990.0, "high"),
}
"""The four UAV types of Murray & Raj (2020) (``tbl_vehicles_10x.csv``; ``docs/formats.md`` §"Vehicle files")."""


def matternet_m2(vehicle_file: int = 101) -> Preset:
    """The Matternet M2-like UAV of Murray & Raj's vehicle file 101–104.

    Airframe 1.5 kg (the mass their code uses), capacity 5 lb, cruise altitude
    50 m, yaw rate 360 °/s; speeds and battery energy from the file.
    """
    try:
        takeoff, cruise_speed, landing, energy_j, _ = MFSTSP_VEHICLES[vehicle_file]
    except KeyError:
        raise UnknownNameError("mFSTSP vehicle file", str(vehicle_file), map(str, MFSTSP_VEHICLES)) from None
    drone = Drone(name=f"matternet-m2-{vehicle_file}", body_mass_kg=1.5, battery_mass_kg=0.0,
                  payload_kg=LB_TO_KG, max_payload_kg=5 * LB_TO_KG, n_rotors=4,
                  takeoff_speed_m_s=takeoff, cruise_speed_m_s=cruise_speed, landing_speed_m_s=landing,
                  cruise_altitude_m=50.0, yaw_rate_deg_s=360.0)
    return Preset("matternet-m2" if vehicle_file == 101 else f"matternet-m2-{vehicle_file}", drone,
                  Battery(capacity_j=energy_j), Environment(gravity_m_s2=9.8),
                  f"Murray & Raj (2020), tbl_vehicles_{vehicle_file}.csv (Matternet M2)")


register_preset(matternet_m2(101))


# --- D'Andrea (2014), Figliozzi (2018), Dorling et al. (2017), Tseng et al. (2017) -----------

register_preset(Preset(
    "dandrea-2014",
    Drone(name="dandrea-2014", body_mass_kg=2.0, battery_mass_kg=2.0, payload_kg=2.0,
          lift_to_drag=3.0, efficiency=0.5, avionics_power_w=100.0, cruise_speed_m_s=12.5),
    _zhang_battery(2.0),
    Environment(gravity_m_s2=3600.0 / 370.0),
    "D'Andrea (2014) example as quoted by Zhang et al. (2020) Sec. 3.2: m1 = m2 = m3 = 2 kg, 12.5 m/s, "
    "r = 3, eta = 0.5, 100 W avionics; g = 3600/370 m/s2 (D'Andrea's constant 370); "
    "battery not published: Zhang Table C.1 (540 kJ/kg, DoD 0.5, f 1.2)"))

register_preset(Preset(
    "md4-3000",
    Drone(name="md4-3000", body_mass_kg=10.1, battery_mass_kg=0.0, payload_kg=5.0, max_payload_kg=5.0,
          n_rotors=4, lift_to_drag=2.4, efficiency=0.90, cruise_speed_m_s=15.0),
    Battery(capacity_j=777.0 * 3600.0, charging_efficiency=0.73),  # 777 Wh
    Environment(gravity_m_s2=9.81),
    "Figliozzi (2018) Table 3, MicroDrones MD4-3000: tare with battery 10.1 kg, payload 5 kg, 777 Wh, "
    "eta_p = 0.90, eta_r = 0.73; r = 2.4 back-computed by Zhang et al. (2020) Sec. 3.2; "
    "cruise speed not published (15 m/s assumed)"))

register_preset(Preset(
    "dorling-hexa",
    Drone(name="dorling-hexa", body_mass_kg=1.5, battery_mass_kg=0.5, payload_kg=1.0, max_payload_kg=1.5,
          n_rotors=6, rotor_area_m2=0.2, efficiency=1.0, cruise_speed_m_s=6.0),
    _zhang_battery(0.5),
    Environment(air_density_kg_m3=1.204, gravity_m_s2=9.81),
    "Dorling et al. (2017) ArduCopter Hexa-B as quoted by Zhang et al. (2020) Sec. 3.3 and Table 3: n = 6, "
    "rotor disc 0.2 m2, frame 1.5 kg, battery 0.5 kg, payload 1 kg (tests 0.5-1.5 kg), 6 m/s, no efficiency; "
    "rho = 1.204 kg/m3 (20 C), g = 9.81 reproduce beta1 = 46.7 W/kg, beta0 = 26.9 W; "
    "battery not published: Zhang Table C.1"))

register_preset(Preset(
    "cheng-2020",
    Drone(name="cheng-2020", body_mass_kg=1.5, battery_mass_kg=1.5, payload_kg=0.0, max_payload_kg=1.5,
          n_rotors=6, rotor_area_m2=0.0064, efficiency=1.0, cruise_speed_m_s=10.0, cruise_altitude_m=0.0),
    Battery(capacity_j=0.27 * 3.6e6),
    Environment(air_density_kg_m3=1.204, gravity_m_s2=9.81),
    "Cheng, Adulyasak & Rousseau (2020) Sec. 5.1 and Appendix B, Set A: frame W = 1.5 kg, battery m = 1.5 kg, "
    "largest payload per trip Q = 1.5 kg, h = 6 rotors of disc 0.0064 m2, rho = 1.204 kg/m3, g = 9.81, "
    "battery 0.27 kWh; level flight only (cruise altitude 0: no climb or descent), 10 m/s on coordinates in "
    "units of 10 m, so an arc's time in s equals its length in coordinate units"))

register_preset(Preset(
    "tseng-solo",
    Drone(name="tseng-solo", body_mass_kg=1.5, battery_mass_kg=0.5, payload_kg=0.5, max_payload_kg=0.5,
          n_rotors=4, cruise_speed_m_s=5.0),
    Battery(capacity_j=14.8 * 5.2 * 3600.0),  # 14.8 V x 5.2 Ah
    Environment(),
    "Tseng et al. (2017b) 3DR Solo as quoted by Zhang et al. (2020) eq. 23 and Table 3: 2 kg, payloads "
    "0-0.5 kg, up to 5 m/s; battery 14.8 V 5.2 Ah, 0.5 kg (manufacturer specification)"))

register_preset(Preset(
    "tseng-m100",
    Drone(name="tseng-m100", body_mass_kg=2.2, battery_mass_kg=0.6, payload_kg=0.6, max_payload_kg=0.6,
          n_rotors=4, cruise_speed_m_s=5.0),
    Battery(capacity_j=22.2 * 4.5 * 3600.0),  # 22.2 V x 4.5 Ah (TB47D)
    Environment(),
    "Tseng et al. (2017b) DJI Matrice 100 as quoted by Zhang et al. (2020) eq. 22 and Table 3: 2.8 kg, "
    "payloads 0-0.6 kg, up to 5 m/s; battery TB47D 22.2 V 4.5 Ah, 0.6 kg (manufacturer specification)"))


# --- Baek et al. (2018): Parrot AR.Drone 2.0 --------------------------------------------------

register_preset(Preset(
    "ar-drone-2",
    # 420 g with its battery, payloads 100-400 g (Table 2), 40 m altitude, 3 m/s vertical (§4.1).
    # Rotor disk (r = 0.10 m) and A_f C_d = 0.094 m^2 are calibrated with the baek model's C_t to the
    # 6.96-Wh optimum at 8.5 m/s of Fig. 1 (docs/battery.md); the cruise speed is that optimum.
    Drone(name="ar-drone-2", body_mass_kg=0.42, battery_mass_kg=0.0, payload_kg=0.1, max_payload_kg=0.4,
          n_rotors=4, rotor_area_m2=0.031416, body_drag_coef=1.0, body_area_m2=0.094,
          takeoff_speed_m_s=3.0, cruise_speed_m_s=8.5, landing_speed_m_s=3.0, cruise_altitude_m=40.0),
    # 3S LiPo, 11.1 V; 2.583 Ah makes energy summing leave 15 % after Table 3 (the paper states 5 Ah).
    Battery(capacity_j=11.1 * 2.583 * 3600.0),
    Environment(air_density_kg_m3=1.225, gravity_m_s2=9.81),
    "Baek et al. (2018), Parrot AR.Drone 2.0 (Jeurgens 2016 data); drag, rotor and battery capacity "
    "calibrated to the paper's Fig. 1 and Table 3 (docs/battery.md)"))


# --- Kirschstein (2020): the octocopter as quoted by Zhang et al. (2020) -----------------------

register_preset(Preset(
    "kirschstein-octocopter",
    # Zhang et al. (2020) §3.3 and Table 3 quote m1 + m2 = 12 kg (one figure: no split is given, so the
    # battery's mass is left inside the body's), m3 = 2.5 kg, 22.2 m/s, P_avio = 100 W, kappa = 1.15,
    # kappa2 = 0.502, kappa3 = 0.118, a loaded E_pm of 131.5 J/m, a 9-km flight radius with 5 min of
    # hovering and 150-m cruise altitude.  Not quoted, and assumed here: eight 20-inch rotors
    # (r = 0.254 m) of three 8-cm blades whose c_l, c_d give kappa2 and kappa3
    # (energy.models.rotor.blade_coefficients), eta = 0.8, and a drag area calibrated so that the
    # r3 model gives the loaded 131.5 J/m at 22.2 m/s without avionics.  The battery is sized so
    # that the 9-km radius is the limit: out loaded with 5 min hover, back empty (eq. B4 profiles).
    Drone(name="kirschstein-octocopter", body_mass_kg=12.0, battery_mass_kg=0.0, payload_kg=2.5,
          max_payload_kg=2.5, n_rotors=8, rotor_area_m2=0.202683, n_blades=3, blade_chord_m=0.08,
          blade_lift_coef=0.7869, blade_drag_coef=0.1474, body_drag_coef=1.0, body_area_m2=0.0781,
          battery_area_m2=0.0, payload_area_m2=0.0, efficiency=0.8, avionics_power_w=100.0,
          induced_power_factor=1.15, cruise_speed_m_s=22.2, cruise_altitude_m=150.0),
    Battery(capacity_j=3.02e6),
    Environment(air_density_kg_m3=1.225, gravity_m_s2=9.81),
    "Kirschstein (2020) as quoted by Zhang et al. (2020) §3.3 and Table 3 (K-8-M); rotor geometry, "
    "efficiency, drag area and battery assumed or calibrated (see energy/presets.py and "
    "docs/energy-fidelity.md)"))
