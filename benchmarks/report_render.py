"""How long a plan's HTML report takes to open in a headless Chromium: a 100-customer, 4-drone mFSTSP plan.

The problem is generated (:func:`truckdrone.instances.generate.generate`, uniform
layout, central depot, seed ``--seed``), planned by the heuristic for
``--time-limit`` seconds, and its report (:mod:`truckdrone.routing.html_report`)
written to ``report_render.html``.  The file is then opened ``--repeats`` times,
each time in a newly started browser with a fresh profile (as a reader opening
the file would), and the time from the start of the navigation to the second
animation frame after the load event is taken (:mod:`truckdrone.benchmarks.browser`):
the inlined plotly script parsed and run, every figure drawn and painted.  The
browser's own start-up is not counted.  The CPU time of the page's renderer
process is reported beside it (``Performance.getMetrics``' ``ProcessTime``):
on a shared machine the wall time grows with the load, the CPU time much less.

Each opening of the report is paired with one of the same page without its
figures (``report_render_plotly_only.html``: the inlined plotly script alone), to
tell the library's own start-up from the drawing of the plan.  Writes
``report_render.html``, ``report_render.csv`` (one row per opening) and
``report_render.md``.  ``--quick``: 20 customers, a 2 s plan, 2 openings.  Where
no browser exists the report is still written and the run says so on stderr.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

import pandas as pd

from truckdrone.benchmarks.browser import Chromium, find_chromium
from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.energy.errors import InputError
from truckdrone.instances.atomic import open_output, write_text_atomic
from truckdrone.instances.generate import generate
from truckdrone.routing.html_report import report
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import MaxRuntime


def run(out_dir, quick: bool = False, workers: int = 1, executor: str = "local", scheduler: str | None = None,
        customers: int | None = None, drones: int = 4, time_limit_s: float | None = None, repeats: int | None = None,
        seed: int = 1) -> dict:
    """Plan, write the report, open it ``repeats`` times; return the render times [ms] and their median.

    ``workers``, ``executor`` and ``scheduler`` are accepted like every benchmark's and unused: the
    openings run one after another so that they do not compete for the processor.
    """
    customers = customers or (20 if quick else 100)
    time_limit_s = time_limit_s or (2.0 if quick else 30.0)
    repeats = repeats or (2 if quick else 5)
    if repeats < 1 or drones < 1 or customers < 1 or not time_limit_s > 0:
        raise InputError("report-render: --customers, --drones and --repeats must be positive, --time-limit > 0")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    problem = generate(customers, seed=seed, n_drones=drones)
    result = solve(problem, stop=MaxRuntime(time_limit_s), seed=seed)
    start = time.perf_counter()
    rep = report(problem, result)
    page = out / "report_render.html"
    with open_output(page) as fh:
        rep.write_html(fh)
    build_s = time.perf_counter() - start
    summary = {"html": str(page), "html_bytes": page.stat().st_size, "customers": customers, "drones": drones,
               "sorties": len(result.solution.sorties) if result.solution else 0, "build_s": round(build_s, 3)}
    browser = find_chromium()
    if browser is None:
        print("note: no Chromium found (install chromium or set TRUCKDRONE_CHROMIUM): the report is written, "
              "its render time is not measured", file=sys.stderr)
        return summary
    text = page.read_text(encoding="utf-8")
    baseline = out / "report_render_plotly_only.html"
    write_text_atomic(baseline, text[: text.index("</head>")] + "</head><body></body></html>\n")
    rows = []
    for k in range(repeats):
        for name, path in (("report", page), ("plotly only", baseline)):
            with Chromium(browser) as b:
                load = b.open(path)
                if load.errors:
                    raise InputError(f"report-render: {path} raised JavaScript errors: {load.errors[0]}")
                svg = b.evaluate("document.querySelectorAll('svg.main-svg path').length")
                cpu_s = b.metrics()["ProcessTime"]
            rows.append({"page": name, "opening": k + 1, "render_ms": round(load.render_ms, 1),
                         "renderer_cpu_ms": round(1000 * cpu_s, 1), "svg_paths": svg,
                         "load_average_1min": round(os.getloadavg()[0], 2)})
    both = pd.DataFrame(rows)
    with open_output(out / "report_render.csv", newline="") as fh:
        both.to_csv(fh, index=False)
    frame = both[both.page == "report"]
    alone = both[both.page == "plotly only"]
    median = float(statistics.median(frame.render_ms))
    cpu = float(statistics.median(frame.renderer_cpu_ms))
    base_ms = float(statistics.median(alone.render_ms))
    base_cpu = float(statistics.median(alone.renderer_cpu_ms))
    summary.update({"render_ms": list(frame.render_ms), "median_render_ms": median, "median_renderer_cpu_ms": cpu,
                    "plotly_only_median_render_ms": base_ms, "plotly_only_median_renderer_cpu_ms": base_cpu,
                    "csv": str(out / "report_render.csv")})
    md = out / "report_render.md"
    md_content = (f"# Report render time\n\n{customers} customers, {drones} drones, {summary['sorties']} sorties; "
                  f"report {summary['html_bytes'] / 1e6:.2f} MB, built in {build_s:.2f} s.\n\n"
                  f"Render time in headless Chromium (navigation start to the second frame after load), "
                  f"{repeats} openings, each in a new browser: median **{median:.0f} ms** "
                  f"(min {frame.render_ms.min():.0f} ms, max {frame.render_ms.max():.0f} ms; "
                  f"1-minute load average {frame.load_average_1min.iloc[-1]:.1f} on {os.cpu_count()} cores); "
                  f"CPU time of the page's renderer process: median {cpu:.0f} ms.  The same page without its "
                  f"figures (the inlined plotly script alone): median {base_ms:.0f} ms, CPU {base_cpu:.0f} ms.\n\n"
                  + "| page | opening | render [ms] | renderer CPU [ms] | SVG paths | load average |\n"
                  + "|---|---|---|---|---|---|\n"
                  + "".join(f"| {r.page} | {r.opening} | {r.render_ms:.0f} | {r.renderer_cpu_ms:.0f} | {r.svg_paths} | "
                            f"{r.load_average_1min:.1f} |\n"
                            for r in both.itertuples()))
    write_text_atomic(md, md_content)
    summary["report"] = str(md)
    return summary


def _extend(parser) -> None:
    parser.add_argument("--customers", type=int, default=None, help="customers (default 100; --quick 20)")
    parser.add_argument("--drones", type=int, default=4, help="carried drones (default 4)")
    parser.add_argument("--time-limit", type=float, default=None, help="planning time [s] (default 30; --quick 2)")
    parser.add_argument("--repeats", type=int, default=None, help="openings (default 5; --quick 2)")
    parser.add_argument("--seed", type=int, default=1)


def _extra(args) -> dict:
    return {"customers": args.customers, "drones": args.drones, "time_limit_s": args.time_limit,
            "repeats": args.repeats, "seed": args.seed}


def main(argv=None) -> int:
    return benchmark_main(run, __doc__.splitlines()[0], "benchmarks/out/report-render", argv, _extend, _extra)


if __name__ == "__main__":
    sys.exit(main())
