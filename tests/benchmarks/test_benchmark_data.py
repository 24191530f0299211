"""Where the benchmarks find their data (benchmarks.data): --data, TRUCKDRONE_DATA, the packaged sample.

The benchmarks never look at the source tree, so they run the same after a plain ``pip install``:
a grep of the package stands in for an install into a fresh environment, and every ``--quick`` run
here has ``TRUCKDRONE_DATA`` pointing to an empty folder.
"""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest

import truckdrone.benchmarks
from truckdrone.benchmarks import data, multitrip
from truckdrone.cli import benchmark_cmd
from truckdrone.cli.main import main as cli_main
from truckdrone.energy.errors import InputError

PACKAGE = Path(truckdrone.benchmarks.__path__[0])


def _benchmark(args: list[str]) -> int:
    """``truckdrone benchmark ARGS``; the exit status."""
    try:
        return cli_main(["benchmark", *args])
    except SystemExit as exc:
        return exc.code


@pytest.fixture
def empty_data(tmp_path, monkeypatch):
    folder = tmp_path / "data"
    folder.mkdir()
    monkeypatch.setenv(data.ENV_VAR, str(folder))
    return folder


def test_no_benchmark_looks_at_the_source_tree():
    sources = sorted(PACKAGE.glob("*.py")) + [Path(benchmark_cmd.__file__)]
    assert len(sources) > 10
    for path in sources:
        text = path.read_text(encoding="utf-8")
        assert "__file__" not in text, path
        assert not re.search(r"parents\[|\.\./shared|shared/data|\"shared\"", text), path
        # one way to find data: only benchmarks.data reads a data variable of the environment
        if path.name != "data.py":
            assert not re.search(r"(?:environ\.get\(|environ\[|getenv\()\s*[\"'][A-Z_]*DATA", text), path


def test_sample_is_inside_the_package_and_has_every_set_the_benchmarks_read():
    root = data.sample_root()
    assert root.parent == PACKAGE
    for name in ("mfstsp", "murray_chu_fstsp", "cheng_drp_a", "mfstsp_vds"):
        spec = data.SETS[name]
        assert (root / spec.folder / spec.marker).exists()
    archive = pd.read_csv(root / "mfstsp" / "performance_summary_archive.csv")
    problems = {p.name for p in (root / "mfstsp" / "Problems").iterdir() if p.is_dir()}
    assert set(archive["problemName"]) == problems
    optima = pd.read_csv(root / "murray_chu_fstsp" / "reference_optima.csv")
    assert set(optima["instance"]) == {p.name for p in (root / "murray_chu_fstsp").iterdir() if p.is_dir()}


def test_data_option_wins_over_the_environment(tmp_path, monkeypatch, capsys):
    given, env = tmp_path / "given", tmp_path / "env"
    (given / "mfstsp" / "Problems").mkdir(parents=True)
    (env / "mfstsp" / "Problems").mkdir(parents=True)
    monkeypatch.setenv(data.ENV_VAR, str(env))
    assert data.locate("mfstsp", given) == given / "mfstsp"
    assert data.locate("mfstsp") == env / "mfstsp"
    assert data.locate("cheng_drp_a", given) is None
    assert data.locate("cheng_drp_a", given, quick=True) == data.sample_root() / "cheng_drp_a"
    assert f"note: {given} has no cheng_drp_a/" in capsys.readouterr().err
    monkeypatch.delenv(data.ENV_VAR)
    assert data.data_root() is None


def test_missing_set_says_what_and_where(monkeypatch):
    monkeypatch.delenv(data.ENV_VAR, raising=False)
    with pytest.raises(InputError) as info:
        data.require("mfstsp")
    message = str(info.value)
    assert "no data folder given" in message and "mfstsp/" in message
    assert "https://github.com/optimatorlab/mFSTSP" in message and data.ENV_VAR in message


@pytest.mark.parametrize("name", ["mfstsp-archive", "exact", "model-routes", "multitrip"])
def test_missing_data_folder_is_one_error_line(name, tmp_path, capsys):
    missing = tmp_path / "no-such-folder"
    assert _benchmark([name, "--quick", "--data", str(missing), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"error: --data {missing}: no such folder (the data folder holds mfstsp/, murray_chu_fstsp/, "
                   "cheng_drp_a/, agatz_tspd/, mfstsp_vds/)"]


@pytest.mark.parametrize("name, sets", [("mfstsp-archive", ["mfstsp"]), ("model-routes", ["mfstsp"]),
                                        ("exact", ["mfstsp", "murray_chu_fstsp"])])
def test_full_run_without_its_data_is_an_error(name, sets, empty_data, tmp_path, capsys):
    assert _benchmark([name, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {empty_data}: no ")
    for s in sets:
        assert f"{s}/" in err[0] and data.SETS[s].source in err[0]


def test_multitrip_says_which_cases_it_leaves_out(tmp_path, capsys):
    (tmp_path / "cheng_drp_a").mkdir()
    (tmp_path / "cheng_drp_a" / "Set_A1_Cust_10_1.txt").write_text(
        (data.sample_root() / "cheng_drp_a" / "Set_A1_Cust_10_1.txt").read_text())
    table = multitrip.cases(False, tmp_path)
    err = capsys.readouterr().err
    assert set(table["source"]) == {"generated", "cheng"}
    assert list(table[table["source"] == "cheng"]["instance"].unique()) == ["Set_A1_Cust_10_1"]
    assert f"note: {tmp_path}: no mfstsp/" in err and "the cases of mfstsp/ are left out" in err
    assert "Set_A2_Cust_50_1.txt" in err and "left out" in err


QUICK = {
    "energy-atlas": [],
    "sustainability": [],
    "energy-checks": [],
    "model-routes": ["--iterations", "10", "--time-limit", "1", "--models", "mfstsp-nonlinear,unlimited",
                     "--uavs", "1"],
    "mfstsp-archive": ["--time-limit", "0.1", "--uavs", "1", "--workers", "1"],
    "exact": ["--time-limit", "1"],
    "multitrip": ["--time-limit", "2"],
    "multitrip-cheng": ["--exact-limit", "20", "--heuristic-limit", "2"],
    "report-render": ["--customers", "8", "--time-limit", "1", "--repeats", "1"],
    "tspd-agatz": ["--time-limit", "0.5"],
    "mfstsp-vds": ["--time-limit", "0.2", "--workers", "1", "--policies", "variable"],
    "speed-models": ["--models", "mfstsp-nonlinear,rh"],
    "random-plans": ["--workers", "1"],
    "tspd-exact": ["--time-limit", "10"],
    "battery-speed": [],
    "limits": [],
}
"""Options of the --quick runs below: short searches (the sample, not the limits, is under test)."""
SLOW = ("exact", "multitrip")
NO_PEER_DATA = ("energy-atlas", "sustainability", "energy-checks", "report-render", "random-plans", "battery-speed")
"""Benchmarks that read no peer data: they take --data like the others and ignore it."""


def test_every_benchmark_has_a_quick_case():
    assert set(QUICK) == set(benchmark_cmd.BENCHMARKS)


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW else n for n in QUICK])
def test_quick_runs_with_an_empty_data_folder(name, empty_data, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    if name == "multitrip":
        # The exact solver takes about 3 s to find any plan of Set_A1_Cust_20_1, more than the short limit
        # here, and a case without a plan fails the benchmark's validation: keep the 10-customer file only.
        monkeypatch.setattr(multitrip, "CHENG", multitrip.CHENG[:1])
    args = [name, "--quick", *QUICK[name], "--out", str(out)]
    if name in NO_PEER_DATA:
        args += ["--data", str(empty_data)]
    assert _benchmark(args) == 0
    err = capsys.readouterr().err
    if name == "mfstsp-archive":
        runs = pd.read_csv(out / "mfstsp_archive.csv")
        assert sorted(set(runs["customers"])) == [8, 10, 25]
        assert "no problem with 50 or 100 customers; those sizes are left out" in err
    if name == "model-routes":
        assert set(pd.read_csv(out / "model_routes.csv")["problem"]) == {"20170608T121632668184",
                                                                         "20170606T123216270309"}
    if name == "exact":
        assert set(pd.read_csv(out / "exact.csv")["family"]) == {"mfstsp", "murray-chu"}
    if name == "tspd-exact":
        runs = pd.read_csv(out / "tspd_exact.csv")
        assert sorted(runs["case_id"]) == ["uniform-1-n5", "uniform-2-n5", "uniform-22-n7"]
        assert (runs["status"] == "optimal").all()
        # the published optimum of uniform-22-n7 revisits node 6: so does ours
        assert (runs["rel_diff"].abs() <= 1e-6).all()
        assert list(runs.sort_values("case_id")["revisits"]) == [False, False, True]
    if name == "multitrip":
        assert {"cheng", "mfstsp"} <= set(pd.read_csv(out / "multitrip.csv")["source"])
    if name in ("mfstsp-archive", "model-routes", "exact", "multitrip"):
        assert f"note: {empty_data} has no mfstsp/: --quick runs on the sample" in err
