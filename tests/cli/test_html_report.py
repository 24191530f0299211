"""The --html reports open in a real headless Chromium: no JavaScript error, no network request, every figure drawn.

The reports of an FSTSP plan, an mFSTSP plan with 4 drones, a multi-trip plan
and a ``compare`` of three energy models are made with the command line, opened
in Chromium (:mod:`truckdrone.benchmarks.browser`) and counted in the browser's
DOM: the map's polylines (the truck tour and one per sortie or trip) and markers
(every customer and the depot), the timeline's bars and vehicle rows, the energy
chart's bars (one per flight and phase) and battery marks (one per flight).  A
screenshot of every page is kept in ``$TRUCKDRONE_ARTIFACTS`` (default: the
pytest temporary folder) and its path printed.  Skipped where no browser exists.

A latitude/longitude plan drawn with ``--map-tiles`` is opened in a browser
with no network (the tiles fail to load; nothing else may) and, through the
library, over tiles from a small tile server on the loopback (every tile
loads); a problem in metres keeps the plain map and says so.
"""

from __future__ import annotations

import http.server
import json
import math
import os
import re
import struct
import threading
import zlib
from pathlib import Path
from urllib.parse import urlsplit

import pytest


from truckdrone.benchmarks.browser import Chromium, find_chromium
from truckdrone.cli.loading import load_problem
from truckdrone.cli.main import main
from truckdrone.instances import read_solution
from truckdrone.routing.html_report import report, write_html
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
      tiles: [...box.querySelectorAll('.imagelayer image')].map(i => i.getAttribute('href')),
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


def _open(browser, page: Path, artifacts: Path, name: str, tiles: tuple[str, ...] = (), offline: bool = False) -> dict:
    """Open ``page``; no error, nothing fetched but the map ``tiles``, nothing failed but the tiles ``offline``;
    every figure drawn; screenshot kept. Returns the counts."""
    load = browser.open(page)
    assert load.errors == ()
    fetched = [u for u in load.requests if not u.startswith(("file:", "data:", "blob:"))]
    assert sorted(fetched) == sorted(tiles)
    if offline:
        assert sorted(f.split(": ")[0] for f in load.failed) == sorted(tiles)
        assert all(f.endswith(": net::ERR_INTERNET_DISCONNECTED") for f in load.failed)
    else:
        assert load.failed == ()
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
    assert [f.split(": ")[0] for f in load.failed] == [(tmp_path / "missing.png").as_uri()]


# --- maps over tiles --------------------------------------------------------------------------------

def _latlon_problem(folder: Path) -> Path:
    """small-8 moved to Lisbon: the same plan area in latitude/longitude (great-circle truck legs)."""
    doc = json.loads(SMALL.read_text(encoding="utf-8"))
    lat0, lon0 = 38.72, -9.14
    for node in doc["nodes"]:
        x, y = node.pop("x"), node.pop("y")
        node["lat"] = lat0 + (y - 4000.0) / 111_320.0
        node["lon"] = lon0 + (x - 4000.0) / (111_320.0 * math.cos(math.radians(lat0)))
    doc.update(name="lisbon-8", coordinates="latlon")
    doc["truck"]["metric"] = "euclidean"
    path = folder / "lisbon-8.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def offline_browser():
    with Chromium(CHROMIUM, offline=True) as b:
        yield b


def _tile_urls(page: Path) -> list[str]:
    """The tile URLs in a page's figures (JSON strings in the page), in order."""
    text = page.read_text(encoding="utf-8")
    return [json.loads(m) for m in re.findall(r'"source":("(?:[^"\\]|\\.)*")', text)]


def test_latlon_plan_over_tiles_with_no_network(tmp_path, capsys, offline_browser, artifacts):
    path = _latlon_problem(tmp_path)
    sol, page = tmp_path / "plan.json", tmp_path / "tiles.html"
    _cli(capsys, "solve", path, "--drones", 2, "--time-limit", 0.5, "--quiet", "--out", sol,
         "--html", tmp_path / "solve.html", "--map-tiles")
    _cli(capsys, "show", path, "--drones", 2, "--solution", sol, "--html", page, "--map-tiles")
    assert capsys.readouterr().err == ""
    problem = load_problem(path, drones=2)
    solution = read_solution(sol, problem).solution
    assert solution.sorties and problem.coordinate_system == "latlon"
    tiles = _tile_urls(page)
    assert tiles and all(u.startswith("https://tile.openstreetmap.org/") for u in tiles)
    assert _tile_urls(tmp_path / "solve.html") == tiles
    expected = report(problem, solution, tiles=True).figures["map"].layout.images
    assert tiles == [im.source for im in expected]
    counts = _open(offline_browser, page, artifacts, "latlon-tiles-offline", tiles=tuple(tiles), offline=True)
    assert counts["r0-map"]["tiles"] == tiles
    _check_report(counts, "r0", problem, solution)


def _png(size_px: int, rgb: tuple[int, int, int]) -> bytes:
    """A square PNG of one colour."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    rows = b"".join(b"\x00" + bytes(rgb) * size_px for _ in range(size_px))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", size_px, size_px, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


class _Tiles(http.server.BaseHTTPRequestHandler):
    """A tile server on the loopback: every /z/x/y.png is one pale green 256 px tile; the paths asked for are kept."""

    png = _png(256, (200, 225, 200))
    asked: list[str] = []

    def do_GET(self):
        type(self).asked.append(self.path)
        self.send_response(200)
        self.send_header("Content-Type", "image/png")
        self.send_header("Content-Length", str(len(self.png)))
        self.end_headers()
        self.wfile.write(self.png)

    def log_message(self, *args):
        pass


def test_tiles_load_where_they_can_be_fetched(tmp_path, browser, artifacts):
    problem = load_problem(_latlon_problem(tmp_path), drones=2)
    solution = Solution((0, 3, 8, 6, 9), (Sortie(1, 0, (2,), 3), Sortie(2, 3, (5,), 6)))
    _Tiles.asked.clear()
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Tiles)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        template = f"http://127.0.0.1:{server.server_address[1]}/{{z}}/{{x}}/{{y}}.png"
        rep = report(problem, solution, tiles=template)
        page = write_html(tmp_path / "served.html", rep)
        tiles = tuple(im.source for im in rep.figures["map"].layout.images)
        counts = _open(browser, page, artifacts, "latlon-tiles-served", tiles=tiles)
    finally:
        server.shutdown()
        server.server_close()
    assert len(tiles) > 1 and sorted(_Tiles.asked) == sorted(urlsplit(u).path for u in tiles)
    assert counts["r0-map"]["tiles"] == list(tiles)
    _check_report(counts, "r0", problem, solution)
    assert rep.figures["map"].layout.annotations[-1].text == f"map tiles: 127.0.0.1:{server.server_address[1]}"


def test_map_tiles_on_a_problem_in_metres_keeps_the_plain_map(tmp_path, capsys):
    sol, page = tmp_path / "plan.json", tmp_path / "xy.html"
    _cli(capsys, "solve", SMALL, "--iterations", 5, "--quiet", "--out", sol)
    capsys.readouterr()
    assert main(["show", str(SMALL), "--solution", str(sol), "--html", str(page), "--map-tiles"]) == 0
    err = capsys.readouterr().err
    assert "note: --map-tiles: problem small-8 has no latitude/longitude coordinates" in err
    assert _tile_urls(page) == []
    assert main(["show", str(SMALL), "--solution", str(sol), "--map-tiles"]) == 0
    assert "note: --map-tiles has no effect without --html" in capsys.readouterr().err


def test_compare_with_map_tiles(tmp_path, capsys):
    path = _latlon_problem(tmp_path)
    page = tmp_path / "compare.html"
    doc = _cli(capsys, "compare", path, "--energy", "linear,fixed-time", "--time-limit", 0.3, "--html", page,
               "--map-tiles")
    assert len(doc["evaluations"]) == 4
    tiles = _tile_urls(page)
    # the side-by-side maps (the same tiles under each of the two plans), then each plan's own map
    problem = load_problem(path, energy="linear")
    single = [im.source for im in report(problem, read_solution_from(doc["plans"]["linear"]), tiles=True)
              .figures["map"].layout.images]
    assert single and tiles[-2 * len(single):] == single * 2
    pair = tiles[:-2 * len(single)]
    assert pair and len(pair) % 2 == 0 and pair[:len(pair) // 2] == pair[len(pair) // 2:]
