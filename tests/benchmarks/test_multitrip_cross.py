"""Cross-evaluation of multi-trip plans under other energy models (benchmarks.multitrip_cross)."""

import json

import numpy as np
import pandas as pd
import pytest

from truckdrone.benchmarks.multitrip import load
from truckdrone.benchmarks.multitrip_cross import GENERATED_FAMILY, CHENG_FAMILY, cross_evaluate, cross_frame, matrix, report_lines
from truckdrone.routing.multitrip import solve


def _params(energy):
    return {"source": "generated", "n_customers": 6, "n_drones": 2, "seed": 3, "energy": energy, "path": "",
            "vehicles": 0}


@pytest.fixture(scope="module")
def results():
    rows = []
    for energy in ("rh", "fixed-range"):
        params = _params(energy)
        plan = solve(load(params), method="heuristic", time_limit_s=2.0, seed=0).solution
        rows.append({"source": "generated", "instance": "gen-6-2", "energy": energy,
                     "cross": json.dumps(cross_evaluate(params, plan, load))})
    return pd.DataFrame(rows)


def test_own_model_feasible_and_matrix_shape(results):
    cross = cross_frame(results)
    assert len(cross) == 2 * len(GENERATED_FAMILY)
    own = cross[cross["plan_energy"] == cross["eval_energy"]]
    assert len(own) == 2 and own["feasible"].all() and (own["trips_infeasible"] == 0).all()
    assert (own["n_trips"] > 0).all()
    share = matrix(cross)
    assert share.shape == (2, len(GENERATED_FAMILY))
    assert list(share.index) == ["rh", "fixed-range"] and list(share.columns) == list(GENERATED_FAMILY)
    assert share.loc["rh", "rh"] == 0.0 and share.loc["fixed-range", "fixed-range"] == 0.0
    assert ((share >= 0) & (share <= 1)).all().all()
    text = "\n".join(report_lines(cross))
    assert "| plan \\ eval |" in text and "Generated instances" in text


def test_unbuildable_model_is_skipped_with_reason(tmp_path):
    # mfstsp-linear is defined only at Murray & Raj's two cruise speeds; Cheng's drone flies at 10 m/s.
    lines = ["CustNum 2", "DroneNum 1",
             "0 0 0 0 0 1000", "1 1 0 0.5 0 1000", "2 0 1 0.5 0 1000", "3 0 0 0 0 1000"]
    path = tmp_path / "tiny.txt"
    path.write_text("\n".join(lines) + "\n")
    params = {"source": "cheng", "path": str(path), "energy": "rh", "vehicles": 0}
    plan = solve(load(params), method="exact", time_limit_s=2.0, seed=0).solution
    recs = {r["eval_energy"]: r for r in cross_evaluate(params, plan, load)}
    assert set(recs) == set(CHENG_FAMILY)
    assert recs["rh"]["feasible"] and recs["rh"]["skipped"] == ""
    assert "cruise" in recs["mfstsp-linear"]["skipped"] and recs["mfstsp-linear"]["feasible"] is None
    assert np.isfinite(recs["linear"]["energy_j"])
