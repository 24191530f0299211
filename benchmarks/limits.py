"""Limits: every command ends within its time limit, and oversized requests are refused at once.

Each case runs one ``truckdrone`` command line in a fresh process and
measures its wall time from the process start and its peak memory.  Two
kinds of case:

``limit``
    A command with ``--time-limit S`` (generated 100-500-customer problems,
    the exact methods, Cheng et al.'s 45-customer multi-trip instance, a
    500-node TSP-D file, a 100-customer variable-speed problem): it must
    exit 0 and end within ``max(1.1 S, S + 1)`` seconds, loading the
    package, reading and writing included (``docs/cli.md``).
``prompt``
    A command without a time limit that must answer within 5 s (the best
    order of one 100-km task, which took 272 s).
``refused``
    A request beyond what can help or what memory holds (``--drones 1e9``,
    1 500 customers, a speed grid of 10¹⁰ speeds, 2 000 tasks to order, a
    Cheng file with 100 000 drones): exit status 2, one ``error:`` line, and
    within 5 s.

Columns of ``limits.csv``: the case parameters (``case_id``, ``kind``,
``argv``, ``limit_s``), ``exit``, ``wall_s``, ``bound_s`` (what ``wall_s``
must not exceed), ``ok``, ``peak_mib``, ``status`` (of a solve's JSON), and
``error`` (the ``error:`` line of a refusal).  ``limits.md`` is the table.
Runs one case at a time (``--workers`` is ignored): the timings are the
point.  ``--quick`` keeps the cases of at most 5 s.

Generated problems are written into ``--out``/``problems``; the peer-data
cases need ``cheng_drp_a/``, ``agatz_tspd/`` and ``mfstsp_vds/`` under
``--data`` and are left out with a note otherwise.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.data import locate, note
from truckdrone.benchmarks.sweep import run_sweep
from truckdrone.instances.atomic import write_text_atomic

REFUSAL_S = 5.0
"""Longest a refusal, or a command that must answer promptly, may take [s]."""

_RUN = ("import sys\n"
        "from truckdrone.cli.main import main\n"
        "try:\n"
        "    code = main()\n"
        "finally:\n"
        "    peak = [l.split()[1] for l in open('/proc/self/status') if l.startswith('VmHWM:')]\n"
        "    print(f'peak_kib {peak[0] if peak else 0}', file=sys.stderr)\n"
        "sys.exit(code)\n")
"""The command in a child process that reports its peak resident memory (``VmHWM``, which unlike
``ru_maxrss`` does not count the forking parent's) last on stderr."""


def _problems(folder: Path) -> dict[str, Path]:
    """Generated problems (mFSTSP, one or more carried drones) of 100, 300, 500 and 1 500 customers."""
    from truckdrone.instances.generate import generate
    from truckdrone.instances.json_write import write_problem

    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    for n in (100, 300, 500, 1500):
        path = folder / f"gen{n}.json"
        if not path.is_file():
            write_problem(path, generate(n, seed=1))
        out[f"gen{n}"] = path
    tasks = folder / "tasks2000.csv"
    if not tasks.is_file():
        write_text_atomic(tasks, "task,payload_g,distance_m\n" + "".join(f"T{i},50,{100 + i}\n" for i in range(2000)))
    out["tasks2000"] = tasks
    far = folder / "far.csv"
    if not far.is_file():
        write_text_atomic(far, "task,payload_g,distance_m\nfar,100,100000\n")
    out["far"] = far
    return out


def cases(out_dir: Path, quick: bool, data=None) -> pd.DataFrame:
    """The case table (``argv`` as JSON)."""
    p = _problems(Path(out_dir) / "problems")
    rows = [
        ("fstsp-100-4-drones", "limit", ["solve", p["gen100"], "--drones", "4"], 2.0),
        ("fstsp-300", "limit", ["solve", p["gen300"]], 5.0),
        ("fstsp-500", "limit", ["solve", p["gen500"]], 10.0),
        ("fstsp-500-2-drones", "limit", ["solve", p["gen500"], "--drones", "2"], 30.0),
        ("fstsp-100-exact", "limit", ["solve", p["gen100"], "--method", "exact"], 5.0),
        ("fstsp-100-bound", "limit", ["solve", p["gen100"], "--bound", "2"], 5.0),
        ("drones-100000", "refused", ["solve", p["gen100"], "--drones", "100000"], math.nan),
        ("drones-1e9", "refused", ["solve", p["gen100"], "--drones", "1000000000"], math.nan),
        ("memory-1500-customers", "refused", ["solve", p["gen1500"], "--max-memory", "8"], math.nan),
        ("tasks-2000-best-order", "refused", ["energy", "tasks", "--drone", "ar-drone-2", "--battery", "soc-aware",
                                              "--tasks", p["tasks2000"], "--order", "best"], math.nan),
        ("tasks-one-100-km-best-order", "prompt", ["energy", "tasks", "--drone", "ar-drone-2", "--battery",
                                                   "soc-aware", "--tasks", p["far"], "--order", "best"], math.nan),
        ("speed-grid-1e10", "refused", ["energy", "tasks", "--drone", "ar-drone-2", "--battery", "soc-aware",
                                        "--tasks", p["far"], "--speed-step", "1e-9"], math.nan),
    ]
    cheng = locate("cheng_drp_a", data)
    if cheng is not None and (cheng / "Set_A1_Cust_45_1.txt").is_file():
        big = cheng / "Set_A1_Cust_45_1.txt"
        rows += [("multitrip-45-exact-5s", "limit", ["solve", big, "--problem", "multitrip", "--method", "exact"], 5.0),
                 ("multitrip-45-exact-30s", "limit", ["solve", big, "--problem", "multitrip", "--method", "exact"], 30.0),
                 ("multitrip-45-heuristic", "limit", ["solve", big, "--problem", "multitrip"], 5.0)]
        crowded = Path(out_dir) / "problems" / "Set_A1_Cust_45_1-100000-drones.txt"
        text = big.read_text()
        write_text_atomic(crowded, "\n".join("DroneNum 100000" if line.startswith("DroneNum") else line
                                             for line in text.splitlines()) + "\n")
        rows.append(("cheng-100000-drones", "refused", ["solve", crowded, "--problem", "multitrip"], math.nan))
    else:
        note("no cheng_drp_a/Set_A1_Cust_45_1.txt: the multi-trip cases are left out")
    agatz = locate("agatz_tspd", data)
    files = sorted((agatz / "uniform").glob("uniform-*-n500.txt")) if agatz is not None else []
    if files:
        rows.append(("tspd-500", "limit", ["solve", files[0]], 20.0))
    else:
        note("no agatz_tspd/uniform/*-n500.txt: the 500-node TSP-D case is left out")
    vds = locate("mfstsp_vds", data)
    hundred = _vds_problem(vds, 100) if vds is not None else None
    if hundred is not None:
        rows.append(("vds-100-variable", "limit", ["solve", hundred, "--format", "mfstsp-vds", "--vehicles", "103",
                                                   "--drones", "4", "--speeds", "variable"], 20.0))
    else:
        note("no mfstsp_vds/ problem of 100 customers: the variable-speed case is left out")
    table = []
    for case_id, kind, argv, limit in rows:
        if quick and not (kind != "limit" or limit <= 5.0):
            continue
        argv = [str(a) for a in argv]
        if kind == "limit":
            argv += ["--time-limit", f"{limit:g}", "--json", "--quiet"]
        table.append({"case_id": case_id, "kind": kind, "argv": json.dumps(argv), "limit_s": limit})
    return pd.DataFrame(table)


def _vds_problem(root: Path, customers: int) -> Path | None:
    """A Raj & Murray problem folder of ``customers`` customers (from the archive's summary)."""
    summary = root / "performance_summary_archive.csv"
    if not summary.is_file():
        return None
    frame = pd.read_csv(summary)
    names = sorted(set(frame.loc[frame["numCustomers"] == customers, "problemName"].astype(str)))
    folders = [root / "Problems" / n for n in names if (root / "Problems" / n).is_dir()]
    return folders[0] if folders else None


def task(params: dict) -> list[dict]:
    """Run one case in a fresh process; one row."""
    argv = json.loads(params["argv"])
    started = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", _RUN, *argv], capture_output=True, text=True, timeout=600)
    wall = time.perf_counter() - started
    lines = proc.stderr.strip().splitlines()
    peak = next((int(x.split()[1]) for x in reversed(lines) if x.startswith("peak_kib ")), 0)
    errors = [x for x in lines if x.startswith("error:")]
    limit = float(params["limit_s"])
    status = ""
    if params["kind"] == "limit":
        bound = max(1.1 * limit, limit + 1.0)
        try:
            status = json.loads(proc.stdout).get("status", "")
        except (json.JSONDecodeError, AttributeError):
            status = "no JSON"
        ok = proc.returncode == 0 and wall <= bound
    elif params["kind"] == "prompt":
        bound = REFUSAL_S
        ok = proc.returncode == 0 and wall <= bound
    else:
        bound = REFUSAL_S
        ok = proc.returncode == 2 and len(errors) == 1 and wall <= bound and "Traceback" not in proc.stderr
    return [{"exit": proc.returncode, "wall_s": wall, "bound_s": bound, "ok": bool(ok), "peak_mib": peak / 1024.0,
             "status": status, "error": errors[0] if errors else ""}]


def _report(results: pd.DataFrame, path: Path) -> None:
    lines = ["# Limits", "",
             f"{int(results['ok'].sum())} of {len(results)} cases within their bound (a limit S: max(1.1 S, S + 1) s "
             f"from the process start; a prompt answer: exit 0 within {REFUSAL_S:g} s; a refusal: exit 2, one "
             f"error line, {REFUSAL_S:g} s).", "",
             "| case | kind | limit [s] | wall [s] | bound [s] | ok | peak [MiB] | status / error |",
             "|---|---|---|---|---|---|---|---|"]
    for r in results.to_dict("records"):
        limit = "" if pd.isna(r["limit_s"]) else f"{r['limit_s']:g}"
        said = r["status"] if r["kind"] == "limit" else ("" if pd.isna(r["error"]) else str(r["error"]).replace("|", "\\|"))
        lines.append(f"| {r['case_id']} | {r['kind']} | {limit} | {r['wall_s']:.2f} | {r['bound_s']:.1f} | "
                     f"{'yes' if r['ok'] else '**no**'} | {r['peak_mib']:.0f} | {said} |")
    write_text_atomic(path, "\n".join(lines) + "\n")


def run(out_dir="benchmarks/out/limits", quick: bool = False, workers: int = 1, executor: str = "local",
        scheduler: str | None = None, data=None) -> dict:
    """Run every case one at a time; returns the summary."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table = cases(out, quick, data)
    results = run_sweep(table, task, out / "limits.csv", workers=1, executor=executor, scheduler=scheduler,
                        desc="limits")
    _report(results, out / "limits.md")
    return {"csv": str(out / "limits.csv"), "report": str(out / "limits.md"), "cases": len(results),
            "ok": int(results["ok"].sum()), "worst_overrun_s": float((results["wall_s"] - results["bound_s"]).max())}


def main(argv=None) -> int:
    return benchmark_main(run, "Every command within its time limit; oversized requests refused at once",
                          "benchmarks/out/limits", argv, extra=lambda args: {"data": args.data})


if __name__ == "__main__":
    sys.exit(main())
