"""The tspd-agatz benchmark: file names, cell selection, summary and one small run."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest

from tests.conftest import shared_path
from truckdrone.benchmarks import tspd_agatz as bench


def test_names_give_the_cell():
    c = bench.parse_name(Path("uniform-alpha_3-71-n50.txt"))
    assert (c.set, c.alpha, c.n, c.number, c.radius) == ("uniform", 3, 50, 71, None)
    c = bench.parse_name(Path("singlecenter-12-n75.txt"))
    assert (c.set, c.alpha, c.n) == ("singlecenter", 2, 75)
    c = bench.parse_name(Path("uniform-100-n100-maxradius-15.txt"))
    assert (c.n, c.radius) == (100, 15)
    assert bench.parse_name(Path("uniform-1-n11-DP.txt")) is None


def test_cells_and_summary_against_the_published_means():
    folder = shared_path("data", "agatz_tspd")
    todo = bench.cases(folder, ("uniform",), (1, 2), (50,), 2, (50,))
    plain = [c for c in todo if c.radius is None]
    assert len(plain) == 4 and {(c.alpha, c.n) for c in plain} == {(1, 50), (2, 50)}
    assert all(c.radius is not None and c.n == 50 for c in todo[4:]) and len(todo) > 4
    limited = bench.cases(folder, ("uniform",), (2,), (), None, (50,), (5, 15))
    assert len(limited) == 20 and {c.radius for c in limited} == {5, 15}
    later = bench.cases(folder, ("uniform",), (2,), (50,), 3, (), None, skip=2)
    assert [c.number for c in later] == [c.number for c in bench.cases(folder, ("uniform",), (2,), (50,), 5, ())][2:]
    published = bench.read_published(folder)
    runs = [bench.Run("a", "uniform", 2, 50, None, 0, 1.0, 400.0, True, 1.0, 100.0, 1, 1, 10),
            bench.Run("b", "uniform", 2, 50, None, 0, 1.0, 420.0, True, 2.0, 120.0, 1, 1, 10)]
    row, = bench.summary(runs, published)
    icp = published[("uniform", 2, 50)]["icp_obj"]
    assert row["ours"] == 410.0 and row["max_time_s"] == 2.0 and row["peak_mib"] == 120.0
    assert row["gap_icp_pct"] == pytest.approx(100 * (410.0 - icp) / icp)


def test_one_small_run_writes_csv_table_and_plot(tmp_path):
    source = shared_path("data", "agatz_tspd")
    data = tmp_path / "data" / "agatz_tspd"
    (data / "uniform").mkdir(parents=True)
    shutil.copy(source / "published_means.csv", data)
    shutil.copy(source / "uniform" / "uniform-11-n6.txt", data / "uniform")
    out = tmp_path / "out"
    argv = ["--data", str(tmp_path / "data"), "--sizes", "6", "--sets", "uniform", "--radius-sizes", "",
            "--out", str(out)]
    assert bench.main(argv + ["--time-limit", "0.5"]) == 0
    rows = list(csv.DictReader(open(out / "tspd_agatz.csv")))
    assert len(rows) == 1 and rows[0]["feasible"] == "True" and float(rows[0]["peak_rss_mib"]) > 0
    assert rows[0]["instance"] == "uniform-11-n6" and rows[0]["time_limit_s"] == "0.5"
    assert (out / "tspd_agatz_gap.png").stat().st_size > 0
    assert "| uniform | 2 | 6 | 1 | 1 |" in (out / "tspd_agatz.md").read_text()
    # resumable: the same run again is skipped, another time limit is a new case
    assert bench.main(argv + ["--time-limit", "0.5"]) == 0
    assert len(list(csv.DictReader(open(out / "tspd_agatz.csv")))) == 1
    assert bench.main(argv + ["--time-limit", "0.7"]) == 0
    rows = list(csv.DictReader(open(out / "tspd_agatz.csv")))
    assert [r["time_limit_s"] for r in rows] == ["0.5", "0.7"]
    assert bench.main(["--data", str(tmp_path / "data"), "--sets", "nowhere"]) == 2
