"""Smoke tests of the benchmarks: the sweep runner (resume, validation, local pool = Dask) and tiny
model-routes, energy-atlas and sustainability runs."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from truckdrone.benchmarks import energy_atlas, model_routes, sustainability
from truckdrone.benchmarks.problems import LIU_DISC, physical_drone, vehicle_row
from truckdrone.benchmarks.route_report import edit_distance, route_difference
from truckdrone.benchmarks.sweep import SweepError, load_results, run_sweep
from truckdrone.energy import get_model
from truckdrone.energy.errors import InputError
from truckdrone.energy.specs import Environment
from truckdrone.cli.main import main as cli_main
from tests.conftest import shared_path

CALLS: list[str] = []


def square_task(params):
    CALLS.append(params["case_id"])
    if params["x"] < 0:
        raise ValueError("negative x")
    return [{"y": params["x"] ** 2}, {"y": params["x"] ** 2 + 1}]


def odd_rejected(params, rows):
    if params["x"] % 2:
        raise ValueError("odd x rejected")


def _cases(xs):
    return pd.DataFrame({"case_id": [f"c{x}" for x in xs], "x": list(xs)})


def test_sweep_writes_params_and_rows_and_resumes(tmp_path):
    out = tmp_path / "r.csv"
    CALLS.clear()
    frame = run_sweep(_cases([1, 2, 3]), square_task, out, progress=False)
    assert list(frame["case_id"]) == ["c1", "c1", "c2", "c2", "c3", "c3"]
    assert list(frame["y"]) == [1, 2, 4, 5, 9, 10]
    # drop case c2 from the file: a second run recomputes only c2 and the new case c4
    kept = pd.read_csv(out, dtype={"case_id": str})
    kept[kept["case_id"] != "c2"].to_csv(out, index=False)
    CALLS.clear()
    frame = run_sweep(_cases([1, 2, 3, 4]), square_task, out, progress=False)
    assert sorted(CALLS) == ["c2", "c4"]
    assert list(frame["case_id"]) == ["c1", "c1", "c2", "c2", "c3", "c3", "c4", "c4"]
    assert list(frame["y"]) == [1, 2, 4, 5, 9, 10, 16, 17]


def test_sweep_failed_cases_are_not_written_and_are_retried(tmp_path):
    out = tmp_path / "r.csv"
    with pytest.raises(SweepError) as info:
        run_sweep(_cases([-1, 2, 3]), square_task, out, validate=odd_rejected, progress=False)
    assert set(info.value.failures) == {"c-1", "c3"}
    assert "negative x" in info.value.failures["c-1"] and "odd x rejected" in info.value.failures["c3"]
    assert set(load_results(out)["case_id"]) == {"c2"}
    CALLS.clear()
    run_sweep(_cases([2, 3]), square_task, out, progress=False)
    assert CALLS == ["c3"]


def test_sweep_rejects_bad_tables(tmp_path):
    with pytest.raises(InputError, match="case_id"):
        run_sweep(pd.DataFrame({"x": [1]}), square_task, tmp_path / "r.csv", progress=False)
    with pytest.raises(InputError, match="more than once"):
        run_sweep(pd.DataFrame({"case_id": ["a", "a"], "x": [1, 2]}), square_task, tmp_path / "r.csv",
                  progress=False)
    with pytest.raises(InputError, match="executor"):
        run_sweep(_cases([1]), square_task, tmp_path / "r.csv", executor="spark", progress=False)


def _atlas_cases():
    table = energy_atlas.cases(quick=True)
    return table[table["model"].isin(["ld", "r3", "tseng"])].reset_index(drop=True)


def test_local_pool_and_dask_give_the_same_rows(tmp_path):
    pytest.importorskip("distributed")
    table = _atlas_cases()
    local = run_sweep(table, energy_atlas.task, tmp_path / "local.csv", validate=energy_atlas.validate, workers=2,
                      progress=False)
    dask = run_sweep(table, energy_atlas.task, tmp_path / "dask.csv", validate=energy_atlas.validate, workers=2,
                     executor="dask", progress=False)
    assert len(local) == len(dask) > 0
    pd.testing.assert_frame_equal(local, dask)


def test_energy_atlas_quick(tmp_path):
    summary = energy_atlas.run(tmp_path, quick=True, progress=False)
    assert len(summary["figures"]) == 16 and all((tmp_path / p).exists() for p in summary["figures"])
    text = (tmp_path / "atlas.md").read_text()
    # Zhang et al. (2020) Fig. 7: LD range 10.4 km at 0.5 kg; ours 10.384 km (tests/energy/test_energy_ld.py).
    assert "| 7 | zhang-small | ld | range at 0.5 kg [km] | 10.4 | 10.4 |" in text
    frame = pd.read_csv(tmp_path / "atlas.csv")
    assert set(frame["drone"]) == {"zhang-small", "zhang-large"}
    tseng = frame[(frame["model"] == "tseng") & (frame["curve"] == "airspeed")]
    assert tseng["airspeed_m_s"].max() == energy_atlas.TSENG_MAX_SPEED_M_S


def test_physical_drone_reproduces_liu_hover_and_disc():
    # The spec is written from Liu's constants, so r3's hover (induced kappa w T + profile kappa2 W^1.5, eta = 1)
    # must equal mfstsp-nonlinear's empty hover 175.922498 W (docs/energy-models.md §"mfstsp-nonlinear") to rounding, and rh's
    # hover is W^1.5 / sqrt(2 n rho s) = W^1.5 / 0.3051.
    drone = physical_drone(vehicle_row(101))
    env = Environment(gravity_m_s2=9.8)
    assert float(get_model("r3", drone, env).hover_power_w(0.0)) == pytest.approx(175.922498, rel=1e-6)
    weight = 1.5 * 9.8
    assert float(get_model("rh", drone, env).hover_power_w(0.0)) == pytest.approx(weight ** 1.5 / LIU_DISC, rel=1e-9)


def test_route_difference_by_hand():
    assert edit_distance([1, 2, 3], [1, 3]) == 1
    assert edit_distance([1, 2, 3], [3, 2, 1]) == 2
    assert edit_distance([], [4, 5]) == 2
    a = '{"route":[0,1,2,3,5],"sorties":[[2,1,[4],2]],"orders":{}}'
    b = '{"route":[0,2,1,4,5],"sorties":[[2,0,[3],2]],"orders":{}}'
    share, dist = route_difference(a, b)
    assert share == pytest.approx(2 / 4)          # customers 3 and 4 swapped truck and drone
    assert dist == 3                              # [1, 2, 3] -> [2, 1, 4]


def test_model_routes_on_archived_plans(tmp_path):
    data = shared_path("data")
    names = model_routes.mfstsp_problem_names((10,), data / "mfstsp", per_size=2)
    summary = model_routes.run(tmp_path, problems=[("mfstsp", n) for n in names], n_uavs=(1,), planner="archive",
                               eval_models=("mfstsp-nonlinear", "unlimited", "fixed-time"), data=data,
                               progress=False)
    assert summary["cases"] == 2
    frame = pd.read_csv(tmp_path / "model_routes.csv")
    ref = frame[frame["eval_model"] == "mfstsp-nonlinear"]
    # Murray & Raj's archived Etype-1 plans are feasible under their model, with their objective (0.02 s).
    assert ref["feasible"].all()
    assert np.allclose(ref["makespan_s"], ref["planner_objective_s"], atol=0.02)
    assert (frame[frame["eval_model"] == "unlimited"]["sorties_over_endurance"] == 0).all()
    assert "Feasibility matrix" in (tmp_path / "model_routes.md").read_text()


def test_model_routes_quick_with_the_solver(tmp_path):
    pytest.importorskip("truckdrone.routing.fstsp")
    problems = [("generated", "gen-7-0"), ("generated", "gen-7-1")]
    models = ("mfstsp-nonlinear", "unlimited")
    summary = model_routes.run(tmp_path, problems=problems, n_uavs=(1,), plan_models=models, eval_models=models,
                               iterations=40, time_limit_s=3.0, progress=False)
    assert summary["cases"] == 4
    frame = pd.read_csv(tmp_path / "model_routes.csv")
    own = frame[frame["eval_model"] == frame["plan_model"]]
    assert own["feasible"].all()
    # a plan made under the reference model is feasible under it; unlimited plans may not be
    assert summary["headline"]["mfstsp-nonlinear"]["sorties_infeasible_under_reference"] == 0.0
    for name in ("feasibility_matrix.png", "makespan_drone_share.png", "energy_per_delivery.png"):
        assert (tmp_path / name).exists()
    energy = own[own["plan_model"] == "mfstsp-nonlinear"]["energy_per_drone_delivery_j"]
    assert all(math.isnan(e) or e > 0 for e in energy)


def test_sustainability_reproduces_rho1(tmp_path):
    sustainability.run(tmp_path, progress=False)
    frame = pd.read_csv(tmp_path / "sustainability.csv")
    rho = frame[frame["quantity"] == "rho_1 van / UAV (§6.2)"].iloc[0]
    # Figliozzi (2018) §6.2: rho_1 "almost 47" (tests/energy/test_sustainability_paper.py: half a unit).
    assert rho["ours"] == pytest.approx(47, abs=0.5)


def test_cli_benchmark_errors(capsys, monkeypatch, tmp_path):
    from truckdrone.cli import benchmark_cmd

    assert cli_main(["benchmark", "no-such-benchmark"]) == 2
    assert "unknown benchmark" in capsys.readouterr().err
    monkeypatch.setitem(benchmark_cmd.BENCHMARKS, "ghost", "truckdrone.benchmarks.ghost_not_written")
    assert cli_main(["benchmark", "ghost"]) == 2
    assert "benchmark ghost is not available" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        cli_main(["benchmark", "energy-atlas", "--scheduler", "tcp://x:1", "--out", str(tmp_path)])
    assert info.value.code == 2
    assert "error: --scheduler needs --executor dask" in capsys.readouterr().err
