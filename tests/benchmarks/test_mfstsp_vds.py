"""The mfstsp-vds benchmark and the speed-models study on the packaged sample (``--quick``)."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from truckdrone.benchmarks import mfstsp_vds, speed_models
from truckdrone.benchmarks.data import sample_root
from tests.conftest import shared_path


def test_archive_table_reads_every_row():
    archive = mfstsp_vds.read_archive(sample_root() / "mfstsp_vds" / "performance_summary_archive.csv")
    assert len(archive) == 4 * 4 * 3
    ofv, runtime = archive[("20191230T145624016194", 104, 2, "variable")]
    assert ofv == 4575.928263 and runtime > 0


def _runs(out):
    archive = mfstsp_vds.read_archive(sample_root() / "mfstsp_vds" / "performance_summary_archive.csv")
    table = pd.read_csv(out / mfstsp_vds.CSV_NAME, dtype={"case_id": str})
    return [mfstsp_vds.paired_run(row, archive) for row in table.to_dict("records")]


def test_quick_benchmark_pairs_every_run_with_its_archived_policy(tmp_path):
    summary = mfstsp_vds.run(tmp_path, quick=True)
    runs = _runs(tmp_path)
    assert summary["runs"] == summary["feasible"] == len(runs) == 2 * 3     # types 102 and 104, 2 UAVs, 3 policies
    assert all(r.feasible and r.archive_s is not None and math.isfinite(r.gap_pct) for r in runs)
    for r in runs:
        if r.policy == "maximum" and r.drone_customers:
            assert r.mean_speed_loaded_m_s == r.vehicle % 100 * 10      # every leg at the type's maximum
    cells = mfstsp_vds.cells(runs)
    assert {c["policy"] for c in cells} == set(mfstsp_vds.POLICIES)
    assert set(summary["targets"]) == set(mfstsp_vds.POLICIES)
    text = (tmp_path / "mfstsp_vds.md").read_text()
    assert "| 10 | 104 | 2 | 1 |" in text and "infeasible plans: 0" in text


def test_quick_study_judges_each_plan_under_each_model(tmp_path):
    models = ("mfstsp-nonlinear", "r3", "baek")
    tables = speed_models.run(models=models, quick=True, out=tmp_path)
    plans, legs, cross = tables["plans"], tables["legs"], tables["cross"]
    assert len(plans) == len(models) * 3 and plans.feasible.all()
    assert len(cross) == len(models) ** 2
    own = cross[cross.plan_model == cross.judge_model]
    assert own.feasible_at_its_speeds.all()
    assert set(legs.model) <= set(models) and (legs.speed_m_s > 0).all()
    for name in ("speed_models.md", "speed_vs_payload_and_length.png", "makespan_per_policy_and_model.png"):
        assert (tmp_path / name).stat().st_size > 0


@pytest.mark.slow
def test_archived_maximum_at_40_m_s_is_optimal_for_10_customers():
    """Type 104 (40 m/s), policy maximum, 10 customers: the archive is optimal on all six problems for
    1-4 UAVs, so no plan can have a mean below the archived one in these four cells."""
    from truckdrone.benchmarks.mfstsp_archive import problems_by_size
    from truckdrone.instances.mfstsp_vds import read_problem
    from truckdrone.routing.solve import solve
    from truckdrone.routing.stop import MaxRuntime

    root = shared_path("data", "mfstsp_vds")
    archive = mfstsp_vds.read_archive(root / "performance_summary_archive.csv")
    folders = problems_by_size(root / "Problems")[10]
    assert len(folders) == 6
    for folder in folders:
        for k in (1, 2, 3, 4):
            res = solve(read_problem(folder, 104, k, speeds="maximum"), MaxRuntime(120), method="exact")
            assert res.status == "optimal", (folder.name, k)
            assert res.objective_s == pytest.approx(archive[(folder.name, 104, k, "maximum")][0], abs=1e-3)


def test_a_second_run_keeps_finished_runs_and_runs_only_the_rest(tmp_path, monkeypatch):
    mfstsp_vds.run(tmp_path, quick=True, policies=("maximum",))
    first = _runs(tmp_path)
    solved = []
    real = mfstsp_vds.task
    monkeypatch.setattr(mfstsp_vds, "task", lambda params: solved.append(params["policy"]) or real(params))
    summary = mfstsp_vds.run(tmp_path, quick=True, policies=("maximum", "variable"))
    assert solved == ["variable"] * len(first)            # the maximum runs were read, not solved again
    assert summary["runs"] == 2 * len(first)
    assert [r for r in _runs(tmp_path) if r.policy == "maximum"] == first


def test_a_bad_row_names_its_case_and_column(tmp_path):
    mfstsp_vds.run(tmp_path, quick=True, policies=("maximum",), vehicles=(104,))
    path = tmp_path / mfstsp_vds.CSV_NAME
    table = pd.read_csv(path, dtype={"case_id": str})
    table["drone_customers"] = table["drone_customers"].astype(object)
    table.loc[0, "drone_customers"] = "many"
    table.to_csv(path, index=False)
    with pytest.raises(mfstsp_vds.InputError, match=r"mfstsp_vds.csv: case '.*/104/2/maximum/.*': column 'drone_customers'"):
        mfstsp_vds.run(tmp_path, quick=True, policies=("maximum",), vehicles=(104,))
