"""truckdrone: truck-and-drone parcel delivery planning under a drone energy model you choose.

Build a problem with :class:`Model` (or read one with :func:`read_problem`),
plan it with :func:`solve`, check any plan with :func:`evaluate`::

    import truckdrone as td

    m = td.Model()
    m.add_depot(0, 0)
    m.add_customer(900, 400, parcel_kg=0.8)
    m.add_truck(speed_m_s=10)
    m.add_drone_type("matternet-m2", energy="mfstsp-nonlinear", count=2)
    result = m.solve(stop=td.MaxRuntime(5), seed=1)
    print(result.summary())

The sub-packages hold the rest: :mod:`truckdrone.energy` (drones, batteries,
energy models), :mod:`truckdrone.routing` (problems, plans, evaluator,
solvers), :mod:`truckdrone.instances` (readers, writers, generators),
:mod:`truckdrone.benchmarks` (studies) and :mod:`truckdrone.cli` (the
``truckdrone`` command).
"""

from importlib.metadata import PackageNotFoundError, version as _version

from truckdrone.energy import get_model, model_names, preset, preset_names
from truckdrone.energy.errors import FormatError, InputError, SolutionError, SpecError, TruckdroneError
from truckdrone.instances import read_problem, read_solution, write_solution
from truckdrone.routing.evaluate import evaluate
from truckdrone.routing.html_report import report
from truckdrone.routing.model import Model
from truckdrone.routing.problem import DroneType, Problem, Rules, Speeds, Uav
from truckdrone.routing.result import Result
from truckdrone.routing.solution import Evaluation, Solution, Sortie, Trip
from truckdrone.routing.solve import solve
from truckdrone.routing.stop import MaxIterations, MaxRuntime, NoImprovement

try:
    __version__ = _version("truckdrone")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "DroneType", "Evaluation", "FormatError", "InputError", "MaxIterations", "MaxRuntime", "Model", "NoImprovement",
    "Problem", "Result", "Rules", "Solution", "SolutionError", "Sortie", "SpecError", "Speeds", "Trip", "TruckdroneError", "Uav",
    "__version__", "evaluate", "get_model", "model_names", "preset", "preset_names", "read_problem", "read_solution", "report", "solve", "write_solution",
]
