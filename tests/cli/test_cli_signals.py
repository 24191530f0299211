"""SIGINT / SIGTERM during ``truckdrone solve``: the best plan so far is printed and written."""

import json
import os
import signal
import subprocess
import sys
import threading

import pytest

from tests.conftest import shared_path
from truckdrone.instances.generate import generate
from truckdrone.instances.json_format import write_problem

TIMEOUT_S = 120


def solve_and_signal(tmp_path, n_customers: int, signum: int, problem=None, options=(), trigger: str = "best",
                     lines: int = 1):
    """Start ``truckdrone solve`` (on a generated problem by default), send ``signum`` after the
    ``lines``-th progress line that holds ``trigger``."""
    if problem is None:
        problem = write_problem(tmp_path / f"gen-{n_customers}.json", generate(n_customers, seed=1))
    out = tmp_path / "plan.json"
    argv = [sys.executable, "-m", "truckdrone", "solve", str(problem), *options, "--time-limit", "600",
            "--out", str(out), "--json"]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    timer = threading.Timer(TIMEOUT_S, proc.kill)
    timer.start()
    try:
        err = []
        for line in proc.stderr:  # a progress line: "[ 1.0 s] iteration 12  best 1234.5 s"
            err.append(line)
            if trigger in line:
                lines -= 1
                if not lines:
                    proc.send_signal(signum)
                    break
        stdout, rest = proc.communicate()
    finally:
        timer.cancel()
    return proc.returncode, stdout, "".join(err) + rest, out


@pytest.mark.parametrize("n_customers, signum, status", [(100, signal.SIGINT, 130), (12, signal.SIGTERM, 143)])
def test_signal_writes_the_best_plan_so_far(tmp_path, n_customers, signum, status):
    code, stdout, stderr, out = solve_and_signal(tmp_path, n_customers, signum)
    assert code == status, stderr
    assert "Traceback" not in stderr
    doc = json.loads(stdout)
    assert doc["status"] == "interrupted" and doc["feasible"] is True
    assert doc["runtime_s"] < 600
    written = json.loads(out.read_text())
    assert written["format"] == "truckdrone-solution"
    served = set(written["truck_route"]) | {c for s in written["sorties"] for c in s["customers"]}
    assert set(range(1, n_customers + 1)) <= served
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".")]


@pytest.mark.parametrize("method, n", [("heuristic", 35), ("exact", 45)])
def test_a_signal_stops_the_multi_trip_solvers_at_once(tmp_path, method, n):
    """Based drones only (Cheng et al.'s files that neither method proves within minutes; the packaged
    20-customer file the heuristic proves in a second): the search stops at the signal, not at the
    600-s limit, and the plan so far is printed and written (the exact method's: its warm start's;
    the heuristic's, signalled at the second heartbeat (10 s): its first local optimum, or the exact
    method's plan on its complete pool)."""
    path = shared_path("data", "cheng_drp_a", f"Set_A1_Cust_{n}_1.txt")
    code, stdout, stderr, out = solve_and_signal(tmp_path, n, signal.SIGINT, problem=path,
                                                 options=("--problem", "multitrip", "--method", method,
                                                          "--objective", "travel"),
                                                 trigger="searching", lines=2 if method == "heuristic" else 1)
    assert code == 130, stderr
    doc = json.loads(stdout)
    assert doc["status"] == "interrupted" and doc["feasible"] is True
    assert doc["runtime_s"] < 30
    written = json.loads(out.read_text())
    assert sorted(c for t in written["trips"] for c in t["customers"]) == list(range(1, n + 1))



def test_a_second_signal_aborts_at_once(monkeypatch, capsys):
    """The first signal sets the interrupt; a second, once the first was seen, ends the process with 130."""
    import time

    from truckdrone.cli import signals
    from truckdrone.routing.stop import Interrupt

    exits = []
    monkeypatch.setattr(signals.os, "_exit", exits.append)
    interrupt = Interrupt()
    with signals.catch_stop_signals(interrupt, notice=False):
        os.kill(os.getpid(), signal.SIGINT)
        deadline = time.monotonic() + 10
        while not interrupt.is_set and time.monotonic() < deadline:
            time.sleep(0.01)
        assert interrupt.is_set and interrupt.signal == signal.SIGINT and not exits
        os.kill(os.getpid(), signal.SIGINT)
        while not exits and time.monotonic() < deadline:
            time.sleep(0.01)
    assert exits == [130]
    assert "error: aborted (SIGINT)" in capsys.readouterr().err
