"""The --html reports open in a real headless Chromium: no JavaScript error, no network request, every figure drawn.

The reports of an FSTSP plan, an mFSTSP plan with 4 drones, a multi-trip plan
and a ``compare`` of three energy models are made with the command line, opened
in Chromium (:mod:`truckdrone.benchmarks.browser`) and counted in the browser's
DOM: the map's polylines (the truck tour and one per sortie or trip) and markers
(every customer and the depot), the timeline's bars and vehicle rows, the energy
chart's bars (one per flight and phase) and battery marks (one per flight).  A
screenshot of every page is kept in ``$TRUCKDRONE_ARTIFACTS`` (default: the
pytest temporary folder) and its path printed.  Skipped where no browser exists.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest


from truckdrone.benchmarks.browser import Chromium, find_chromium
from truckdrone.cli.loading import load_problem
from truckdrone.cli.main import main
from truckdrone.instances import read_solution
from truckdrone.routing.html_report import report
from truckdrone.routing.solution import Solution, Sortie, Trip

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "instances" / "examples" / "small-8.json"
UNIFORM = ROOT / "instances" / "examples" / "uniform-20.json"
CHROMIUM = find_chromium()
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="no Chromium to open the HTML reports in (apt-get install "
                                                          "chromium, or set TRUCKDRONE_CHROMIUM to a browser)")

COUNT = """(() => {
  const out = {};
  document.querySelectorAll('[data-figure]').forEach(box => {
    const plot = box.querySelector('.js-plotly-plot');
    out[plot.id] = {
      figure: box.dataset.figure,
      drawn: !!(plot._fullLayout && box.querySelector('svg.main-svg')),
      lines: box.querySelectorAll('.scatterlayer path.js-line').length,
      points: box.querySelectorAll('.scatterlayer path.point').length,
      bars: box.querySelectorAll('.barlayer path').length,
      labels: box.querySelectorAll('.heatmaplayer .heatmap-label').length,
      rows: box.querySelectorAll('.yaxislayer-above .ytick').length,
      cells: box.querySelectorAll('.table .cell-text').length,
    };
  });
  return out;
})()"""


@pytest.fixture(scope="module")
def browser():
    with Chromium(CHROMIUM) as b:
        yield b


@pytest.fixture(scope="module")
def artifacts(tmp_path_factory) -> Path:
    folder = os.environ.get("TRUCKDRONE_ARTIFACTS")
    path = Path(folder) if folder else tmp_path_factory.mktemp("report-screenshots")
    path.mkdir(parents=True, exist_ok=True)
    return path


def _cli(capsys, *args) -> dict:
    capsys.readouterr()
    assert main([*map(str, args), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _open(browser, page: Path, artifacts: Path, name: str) -> dict:
    """Open ``page``; no error, nothing fetched; every figure drawn; screenshot kept. Returns the counts."""
    load = browser.open(page)
    assert load.errors == ()
    fetched = [u for u in load.requests if not u.startswith(("file:", "data:", "blob:"))]
    assert fetched == []
    counts = browser.evaluate(COUNT)
    assert counts and all(c["drawn"] for c in counts.values())
    shot = browser.screenshot(artifacts / f"{name}.png")
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    print(f"screenshot: {shot} (rendered in {load.render_ms:.0f} ms)")
    return counts


def _check_report(counts: dict, prefix: str, problem, solution) -> None:
    """The figures of one plan's section against the plan and the report's own tables."""
    rep = report(problem, solution)
    flights = len(solution.sorties) + len(solution.trips)
    assert counts[f"{prefix}-map"]["lines"] == int(problem.has_truck) + flights
    assert counts[f"{prefix}-map"]["points"] == problem.n_customers + 1
    assert counts[f"{prefix}-timeline"]["bars"] == len(rep.timeline)
    assert counts[f"{prefix}-timeline"]["rows"] == int(problem.has_truck) + len(problem.uavs)
    value = "duration_s" if rep.energy_axis == "time" else "energy_j"
    assert counts[f"{prefix}-energy"]["bars"] == int((rep.phases[value] > 0).sum())
    assert counts[f"{prefix}-energy"]["points"] == flights
    assert counts[f"{prefix}-summary"]["cells"] >= 2 * len(rep.summary)


def test_fstsp_plan_report(tmp_path, capsys, browser, artifacts):
    sol = tmp_path / "fstsp.json"
    _cli(capsys, "solve", SMALL, "--time-limit", 0.5, "--quiet", "--out", sol, "--html", tmp_path / "solve.html")
    _cli(capsys, "show", SMALL, "--solution", sol, "--html", tmp_path / "show.html")
    problem = load_problem(SMALL)
    solution = read_solution(sol, problem).solution
    assert solution.sorties
    assert (tmp_path / "solve.html").read_text(encoding="utf-8").count('data-figure="energy"') == 1
    counts = _open(browser, tmp_path / "show.html", artifacts, "fstsp")
    assert sorted(c["figure"] for c in counts.values()) == ["energy", "map", "summary", "timeline"]
    _check_report(counts, "r0", problem, solution)


def test_mfstsp_plan_with_four_drones(tmp_path, capsys, browser, artifacts):
    sol = tmp_path / "mfstsp.json"
    doc = _cli(capsys, "solve", UNIFORM, "--drones", 4, "--time-limit", 0.5, "--quiet", "--out", sol,
               "--html", tmp_path / "mfstsp.html")
    problem = load_problem(UNIFORM, drones=4)
    solution = read_solution(sol, problem).solution
    assert len({s["drone"] for s in doc["sorties"]}) >= 2 and len(problem.uavs) == 4
    counts = _open(browser, tmp_path / "mfstsp.html", artifacts, "mfstsp-4-drones")
    _check_report(counts, "r0", problem, solution)


def test_multitrip_plan_report(tmp_path, capsys, browser, artifacts):
    customers = [{"id": k + 1, "point": [x, y], "parcel_kg": kg, "service_s": 30}
                 for k, (x, y, kg) in enumerate([(900, 300, 0.4), (-600, 800, 0.3), (-800, -500, 0.6), (400, -900, 0.2),
                                                 (1500, 1200, 0.5), (-1400, 200, 0.3), (200, 1600, 0.4)])]
    doc = {"format": "truckdrone-multitrip", "version": 1, "name": "trips", "depot": [0, 0], "customers": customers,
           "fleet": [{"name": "small", "count": 2, "preset": "zhang-small", "energy": "rh", "capacity_kg": 1.2,
                      "max_parcels": 3, "turnaround_s": 90}]}
    path = tmp_path / "trips.json"
    path.write_text(json.dumps(doc))
    sol = tmp_path / "trips-plan.json"
    _cli(capsys, "solve", path, "--time-limit", 0.5, "--quiet", "--out", sol)
    _cli(capsys, "show", path, "--solution", sol, "--html", tmp_path / "trips.html")
    problem = load_problem(path)
    solution = read_solution(sol, problem).solution
    assert solution.trips and not solution.truck_route
    counts = _open(browser, tmp_path / "trips.html", artifacts, "multitrip")
    _check_report(counts, "r0", problem, solution)


def test_compare_of_three_models(tmp_path, capsys, browser, artifacts):
    models = ["mfstsp-nonlinear", "linear", "fixed-time"]
    page = tmp_path / "compare.html"
    doc = _cli(capsys, "compare", SMALL, "--energy", ",".join(models), "--time-limit", 0.5, "--html", page)
    assert len(doc["evaluations"]) == 9
    counts = _open(browser, page, artifacts, "compare-3-models")
    assert counts["c0-feasibility"]["labels"] == 9
    assert counts["c0-energy"]["labels"] == 9
    assert counts["c0-makespan"]["bars"] == 3
    plans = doc["plans"]
    flights = sum(len(plans[m]["sorties"]) + len(plans[m]["trips"]) for m in models)
    assert counts["c0-maps"]["lines"] == 3 + flights
    assert counts["c0-maps"]["points"] == 3 * (8 + 1)
    for k, m in enumerate(models):
        problem = load_problem(SMALL, energy=m)
        solution = read_solution_from(plans[m])
        _check_report(counts, f"c0r{k}", problem, solution)


def read_solution_from(plan: dict):
    """The plan of ``compare --json`` as a Solution."""
    return Solution(tuple(plan["truck_route"]),
                    tuple(Sortie(s["drone"], s["launch"], tuple(s["customers"]), s["recovery"]) for s in plan["sorties"]),
                    trips=tuple(Trip(t["drone"], tuple(t["customers"]), t["start_s"]) for t in plan["trips"]))


def test_a_page_with_a_script_error_is_caught(tmp_path, browser):
    """The check itself: an uncaught exception and every request the page makes are reported."""
    page = tmp_path / "broken.html"
    page.write_text("<html><body><script>undefinedFunction();</script><img src='missing.png'></body></html>")
    load = browser.open(page)
    assert any("undefinedFunction" in e for e in load.errors)
    assert (tmp_path / "missing.png").as_uri() in load.requests
