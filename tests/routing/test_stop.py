"""Stopping criteria (routing.stop)."""

import pytest

from truckdrone.energy.errors import InputError
from truckdrone.routing.stop import MaxIterations, MaxRuntime, MultipleCriteria, NoImprovement, Phase


def test_max_iterations_counts_calls():
    stop = MaxIterations(3)
    assert [stop(0.0) for _ in range(5)] == [False, False, False, True, True]
    assert stop.fraction_done() == 1.0


def test_no_improvement_resets_on_improvement():
    stop = NoImprovement(2)
    assert [stop(x) for x in (10, 10, 10, 9, 9, 9, 9)] == [False, False, False, False, False, False, True]


def test_max_runtime():
    stop = MaxRuntime(0.0)
    assert stop(1.0)
    long = MaxRuntime(3600)
    assert not long(1.0) and 0.0 <= long.fraction_done() < 0.01


def test_or_combines_and_flattens():
    stop = MaxIterations(100) | NoImprovement(1) | MaxRuntime(3600)
    assert isinstance(stop, MultipleCriteria) and len(stop.criteria) == 3
    assert [stop(5.0) for _ in range(3)] == [False, False, True]


@pytest.mark.parametrize("make", [lambda: MaxIterations(-1), lambda: MaxIterations(2.5), lambda: MaxRuntime(-1),
                                  lambda: NoImprovement("x"), lambda: MultipleCriteria([]),
                                  lambda: MultipleCriteria([3])])
def test_bad_values_are_input_errors(make):
    with pytest.raises(InputError):
        make()


def test_phases_split_an_iteration_budget_without_losing_iterations():
    stop = MaxIterations(10)
    counts = []
    for x in range(2):
        phase = Phase(stop, x / 2, (x + 1) / 2)
        n = 0
        while not phase(0.0):
            n += 1
            assert 0.0 <= phase.fraction_done() <= 1.0
        counts.append(n)
    assert counts == [5, 5]


def test_phase_of_a_runtime_reports_its_own_time_left():
    stop = MaxRuntime(100)
    stop.start()
    first = Phase(stop, 0.0, 0.5)
    assert 49.0 < first.remaining_s() <= 50.0
    assert Phase(MaxIterations(5), 0.0, 0.5).remaining_s() == float("inf")


@pytest.mark.parametrize("begin, end", [(0.5, 0.5), (-0.1, 0.5), (0.2, 1.5)])
def test_phase_bounds_are_checked(begin, end):
    with pytest.raises(InputError, match="Phase: need 0 <= begin < end <= 1"):
        Phase(MaxIterations(5), begin, end)


SIGINT_AFTER_A_SOLVE = """
import os, signal, sys, time
from ortools.sat.python import cp_model
from truckdrone.routing.stop import StopSearchOn
seen = []
if sys.argv[1] == "own":
    signal.signal(signal.SIGINT, lambda signum, frame: seen.append(signum))
m = cp_model.CpModel()
x = m.new_int_var(0, 10, "x")
m.maximize(x)
solver = cp_model.CpSolver()
with StopSearchOn(None, solver):
    solver.solve(m)
try:
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(0.5)
except KeyboardInterrupt:
    print("KeyboardInterrupt")
else:
    print("handled", seen)
"""


@pytest.mark.parametrize("handler, printed", [("own", "handled [2]"), ("default", "KeyboardInterrupt")])
def test_sigint_reaches_python_after_a_cp_sat_solve(handler, printed):
    """CP-SAT leaves SIGINT at the system default after a solve unless told otherwise: a later Ctrl-C
    must still reach Python's handler (the command line's, or the default KeyboardInterrupt)."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", SIGINT_AFTER_A_SOLVE, handler], capture_output=True, text=True,
                          timeout=60)
    assert (done.returncode, done.stdout.strip()) == (0, printed), done.stderr
