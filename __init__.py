"""truckdrone: truck-and-drone parcel delivery planning under a drone energy model you choose.

The public API (``import truckdrone``): build a problem with :class:`Model` or read one with
:func:`read_problem`, plan it with :func:`solve`, check any plan with :func:`evaluate`.
The sub-packages hold the rest: :mod:`truckdrone.energy` (drones, batteries, energy models),
:mod:`truckdrone.routing` (problems, plans, evaluator, solvers), :mod:`truckdrone.instances`
(readers, writers, generators), :mod:`truckdrone.benchmarks` (studies) and
:mod:`truckdrone.cli` (the ``truckdrone`` command).
"""

from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("truckdrone")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = ["__version__"]
