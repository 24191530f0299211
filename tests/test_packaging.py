"""One import name: the wheel installs truckdrone and its sub-packages only, and the front door works."""

from __future__ import annotations

import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

import truckdrone

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("energy", "routing", "instances", "benchmarks", "cli")


def test_every_package_folder_is_listed_in_pyproject():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {"truckdrone"} | {"truckdrone." + ".".join(p.parent.relative_to(ROOT).parts)
                              for top in FOLDERS for p in (ROOT / top).rglob("__init__.py")}
    assert listed == found


def test_the_front_door_exports_what_it_lists():
    for name in truckdrone.__all__:
        assert hasattr(truckdrone, name), name
    assert truckdrone.__version__ != "0+unknown"


def test_version_on_the_command_line():
    out = subprocess.run([sys.executable, "-m", "truckdrone", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"truckdrone {truckdrone.__version__}"


@pytest.mark.slow
def test_the_wheel_installs_no_generic_top_level_name(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)],
                   check=True, capture_output=True)
    wheel = next(tmp_path.glob("truckdrone-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    tops = {n.split("/")[0] for n in names}
    assert tops == {"truckdrone", f"{wheel.name.split('-')[0]}-{wheel.name.split('-')[1]}.dist-info"}
    for folder in FOLDERS:
        assert f"truckdrone/{folder}/__init__.py" in names
    assert "truckdrone/instances/examples/small-8.json" in names
    assert not any(n.startswith("truckdrone/tests/") for n in names)
    entry = next(n for n in names if n.endswith("entry_points.txt"))
    assert "truckdrone = truckdrone.cli.main:main" in zipfile.ZipFile(wheel).read(entry).decode()
