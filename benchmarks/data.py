"""Where the benchmarks find their peer data: ``--data DIR``, ``TRUCKDRONE_DATA``, or the packaged sample.

The *data folder* holds the published test sets, one sub-folder each:

============================  ==========================================================
``mfstsp/``                   Murray & Raj (2020): ``Problems/<name>/``, ``Problems/tbl_vehicles_10[1-4].csv``,
                              ``performance_summary_archive.csv``
``murray_chu_fstsp/``         Murray & Chu (2015): ``<instance>/`` folders and ``reference_optima.csv``
``cheng_drp_a/``              Cheng, Adulyasak & Rousseau (2020) Set A: ``Set_A*_Cust_<n>_<k>.txt``
``agatz_tspd/``               Agatz, Bouman & Schmidt (2018) TSP-D instances
``mfstsp_vds/``               Raj & Murray (2020) mFSTSP-VDS problems
============================  ==========================================================

A benchmark looks for the folder in this order: the ``data`` argument
(``--data DIR`` on the command line), the environment variable
``TRUCKDRONE_DATA``; there is no default folder.  A set missing from the
data folder (or every set, when no folder is given) is replaced, in a
``--quick`` run only, by the small sample that ships with the package
(``samples/``, same layout), and a note on stderr says so.  A full run
without its set is an :class:`InputError` naming the missing folder and
where to get it.  No benchmark looks anywhere else.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from truckdrone.energy.errors import InputError

ENV_VAR = "TRUCKDRONE_DATA"
"""Environment variable naming the data folder."""


@dataclass(frozen=True)
class DataSet:
    """One published test set: its sub-folder of the data folder, what it is, where to get it.

    Attributes
    ----------
    folder : str
        Sub-folder name in the data folder, e.g. ``"mfstsp"``.
    title : str
        Authors and contents, for messages.
    source : str
        Where to download it.
    marker : str
        A path relative to ``folder`` that must exist for the set to count as present.
    """

    folder: str
    title: str
    source: str
    marker: str


SETS = {s.folder: s for s in (
    DataSet("mfstsp", "Murray & Raj's (2020) mFSTSP problems",
            "https://github.com/optimatorlab/mFSTSP (folder Problems/ and performance_summary_archive.csv)",
            "Problems"),
    DataSet("murray_chu_fstsp", "Murray & Chu's (2015) FSTSP instances with reference_optima.csv",
            "https://github.com/tuliotoffolo/fstsp (the instance folders), with a reference_optima.csv beside them "
            "(columns instance, endurance_min, rules, objective_min)", "reference_optima.csv"),
    DataSet("cheng_drp_a", "Cheng, Adulyasak & Rousseau's (2020) Set A",
            "https://github.com/Yu1423/CMTVRPTW (folder Data/Drones_A)", "."),
    DataSet("agatz_tspd", "Agatz, Bouman & Schmidt's (2018) TSP-D instances",
            "https://github.com/pcbouman-eur/TSP-D-Instances", "."),
    DataSet("mfstsp_vds", "Raj & Murray's (2020) mFSTSP-VDS problems",
            "https://github.com/optimatorlab/mFSTSP-VDS", "Problems"),
)}
"""The sets of the data folder, by sub-folder name."""


def sample_root() -> Path:
    """The sample data folder shipped inside the package (same layout as a data folder)."""
    return Path(resources.files("truckdrone.benchmarks").joinpath("samples"))


def data_root(data=None) -> Path | None:
    """The data folder: ``data``, else ``$TRUCKDRONE_DATA``, else ``None``.

    Raises
    ------
    InputError
        When the folder given does not exist.
    """
    origin = "--data"
    if data is None or str(data) == "":
        data, origin = os.environ.get(ENV_VAR) or None, ENV_VAR
    if data is None:
        return None
    root = Path(data)
    if not root.is_dir():
        raise InputError(f"{origin} {root}: no such folder (the data folder holds {', '.join(f + '/' for f in SETS)})")
    return root


def missing(names, data=None) -> str:
    """What is missing and where to get it, for the sets ``names`` (one line)."""
    root = data_root(data)
    where = f"{root}: no" if root is not None else f"no data folder given (--data DIR or {ENV_VAR}), so no"
    parts = [f"{SETS[n].folder}/ ({SETS[n].title}; get it from {SETS[n].source})" for n in names]
    return (f"{where} {' and no '.join(parts)}; give --data DIR or set {ENV_VAR} to the folder holding "
            f"{' and '.join(SETS[n].folder + '/' for n in names)} (--quick runs on a sample that ships with truckdrone)")


def locate(name: str, data=None, quick: bool = False) -> Path | None:
    """The folder of set ``name``, or ``None`` when absent.

    Absent from the data folder (or no data folder) and ``quick``: the packaged
    sample of the set, with a note on stderr.
    """
    spec = SETS[name]
    root = data_root(data)
    if root is not None and (root / spec.folder / spec.marker).exists():
        return root / spec.folder
    if not quick:
        return None
    sample = sample_root() / spec.folder
    where = f"{root} has no {spec.folder}/" if root is not None else f"no data folder given (--data DIR or {ENV_VAR})"
    note(f"{where}: --quick runs on the sample of {spec.title} that ships with truckdrone ({sample})")
    return sample


def require(name: str, data=None, quick: bool = False) -> Path:
    """:func:`locate`, or an :class:`InputError` saying what is missing and where to get it."""
    folder = locate(name, data, quick)
    if folder is None:
        raise InputError(missing([name], data))
    return folder


def note(message: str) -> None:
    """One ``note:`` line on stderr (what a benchmark leaves out, or where its data came from)."""
    print(f"note: {message}", file=sys.stderr)


def add_data_argument(parser: argparse.ArgumentParser) -> None:
    """The ``--data DIR`` option every benchmark takes."""
    parser.add_argument("--data", default=None, metavar="DIR",
                        help=f"data folder holding {', '.join(f + '/' for f in SETS)} (default: ${ENV_VAR}; "
                             "none: --quick uses the sample that ships with truckdrone; "
                             "benchmarks that read no peer data ignore it)")
