"""The sortie table: End(i, j, k) from the two legs' energies equals End of each sortie's whole profile."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from truckdrone.energy import get_model
from truckdrone.energy.lipo import LipoBattery
from truckdrone.instances.generate import generate
from truckdrone.routing.problem import Rules
from truckdrone.routing.sortie_table import SortieTable

POWER_MODELS = ["mfstsp-nonlinear", "mfstsp-linear", "r2", "r3", "rh", "ld", "liu", "linear", "tseng", "baek"]
WINDOWS = ["takeoff_to_touchdown", "flight_plus_recovery", "launch_to_recovery_end"]


class WholeProfiles(SortieTable):
    """The table computed sortie by sortie from whole flight profiles (the general path)."""

    @property
    def _separable(self) -> bool:
        return False


def _same(fast: SortieTable, slow: SortieTable) -> None:
    assert fast._separable and not slow._separable
    assert np.array_equal(fast.candidate, slow.candidate)
    assert np.array_equal(np.isfinite(fast.end), np.isfinite(slow.end))
    finite = np.isfinite(slow.end)
    np.testing.assert_allclose(fast.end[finite], slow.end[finite], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(fast.flight[finite], slow.flight[finite], rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("energy", POWER_MODELS)
@pytest.mark.parametrize("window", WINDOWS)
def test_leg_energies_give_the_endurance_of_every_sortie(energy, window):
    problem = generate(14, seed=3, energy=energy, area_m=12_000.0)
    problem = problem.with_rules(dataclasses.replace(problem.rules, endurance_window=window))
    dtype = problem.carried[0].type
    _same(SortieTable(problem, dtype), WholeProfiles(problem, dtype))


def test_headwind_and_heavy_parcels():
    problem = generate(12, seed=5, energy="mfstsp-nonlinear", heavy_share=0.4, area_m=9000.0)
    dtype = problem.carried[0].type
    wind = dataclasses.replace(dtype.model.environment, headwind_m_s=4.0)
    windy = dataclasses.replace(dtype, model=get_model("mfstsp-nonlinear", dtype.model.drone, wind))
    problem = problem.with_uavs([dataclasses.replace(u, type=windy) for u in problem.uavs])
    _same(SortieTable(problem, windy), WholeProfiles(problem, windy))


def test_a_soc_aware_battery_takes_the_general_path():
    problem = generate(6, seed=1, energy="baek", drone="ar-drone-2", area_m=600.0)
    dtype = problem.carried[0].type
    lipo = dataclasses.replace(dtype, battery=LipoBattery())
    assert not SortieTable(problem, lipo)._separable
    limit = generate(6, seed=1, energy="fixed-range", energy_params={"range_m": 5000.0}).carried[0].type
    assert not SortieTable(generate(6, seed=1), limit)._separable


@pytest.mark.parametrize("policy", ["maximum", "maximum-range"])
@pytest.mark.parametrize("energy", ["mfstsp-nonlinear", "r3", "ld"])
def test_fixed_speed_policies_price_legs_too(policy, energy):
    """Raj & Murray's drones at their maximum or maximum-range speeds: a leg's speed depends on its payload only."""
    from truckdrone.benchmarks.data import sample_root
    from truckdrone.instances.mfstsp_vds import read_problem

    folder = next(p for p in (sample_root() / "mfstsp_vds" / "Problems").iterdir() if p.is_dir())
    problem = read_problem(folder, 103, 1, speeds=policy, energy=energy)
    dtype = problem.carried[0].type
    _same(SortieTable(problem, dtype), WholeProfiles(problem, dtype))
