"""Output files of the CLI: devices, FIFOs, inputs, symbolic links, modes and --no-clobber."""

import json
import os
import shutil
import stat
import threading

import pytest

from truckdrone.cli.main import main
from truckdrone.instances import examples_path
from tests.conftest import DATA

SOLVE = ["solve", "--time-limit", "0.5", "--quiet", "--json"]


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture
def problem(tmp_path):
    path = tmp_path / "small-8.json"
    shutil.copy(examples_path("small-8"), path)
    return path


def one_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "Traceback" not in err
    return lines[0]


def test_out_to_a_character_device_writes_through_it(capsys, tmp_path, problem):
    null = tmp_path / "null"
    try:
        os.mknod(null, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # the device /dev/null is
    except (PermissionError, OSError):
        pytest.skip("creating a device node needs root")
    status, out, _ = run(capsys, *SOLVE, problem, "--out", null)
    assert status == 0 and json.loads(out)["out"] == str(null)
    assert stat.S_ISCHR(os.stat(null).st_mode)
    assert os.stat(null).st_rdev == os.makedev(1, 3)


def test_out_to_a_fifo_writes_through_it(capsys, tmp_path, problem):
    fifo = tmp_path / "plan.fifo"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(open(fifo, "rb").read()), daemon=True)
    reader.start()
    status, _, _ = run(capsys, *SOLVE, problem, "--out", fifo)
    reader.join(timeout=30)
    assert status == 0
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert json.loads(received[0])["format"] == "truckdrone-solution"


def test_out_never_replaces_the_input(capsys, tmp_path, problem):
    before = problem.read_bytes()
    link = tmp_path / "link.json"
    link.symlink_to(problem.name)
    for source, out in ((problem, problem), (link, problem), (problem, link)):
        status, _, err = run(capsys, *SOLVE, source, "--out", out)
        assert status == 2
        assert "is an input of this run" in one_error(err)
        assert problem.read_bytes() == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary file left


def test_mfstsp_solution_never_replaces_a_file_of_the_input_folder(capsys, tmp_path):
    folder = tmp_path / "mfstsp_tiny"
    shutil.copytree(DATA / "mfstsp_tiny", folder)
    locations = folder / "tbl_locations.csv"
    before = locations.read_bytes()
    status, _, err = run(capsys, *SOLVE, folder, "--write-mfstsp-solution", locations)
    assert status == 2
    assert "tbl_locations.csv: is an input of this run" in one_error(err)
    assert locations.read_bytes() == before
    status, _, _ = run(capsys, *SOLVE, folder, "--write-mfstsp-solution", folder / "tbl_solutions_new.csv")
    assert status == 0 and (folder / "tbl_solutions_new.csv").is_file()


def test_out_through_a_symlink_keeps_the_link_and_writes_its_target(capsys, tmp_path, problem):
    target = tmp_path / "plans" / "plan.json"
    target.parent.mkdir()
    target.write_text("old")
    link = tmp_path / "latest.json"
    link.symlink_to(target)
    status, _, _ = run(capsys, *SOLVE, problem, "--out", link)
    assert status == 0
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert json.loads(target.read_text())["format"] == "truckdrone-solution"


def test_out_keeps_the_mode_of_the_file_it_replaces(capsys, tmp_path, problem):
    out = tmp_path / "plan.json"
    out.write_text("old")
    out.chmod(0o600)
    status, _, _ = run(capsys, *SOLVE, problem, "--out", out)
    assert status == 0 and out.read_text() != "old"
    assert stat.S_IMODE(out.stat().st_mode) == 0o600


def test_no_clobber_refuses_an_existing_file_before_solving(capsys, tmp_path, problem):
    out = tmp_path / "plan.json"
    out.write_text("old")
    status, stdout, err = run(capsys, *SOLVE, problem, "--out", out, "--no-clobber")
    assert status == 2 and stdout == ""
    assert "exists; not replaced" in one_error(err)
    assert out.read_text() == "old"
    fresh = tmp_path / "new.json"
    status, _, _ = run(capsys, *SOLVE, problem, "--out", fresh, "--no-clobber")
    assert status == 0 and json.loads(fresh.read_text())["format"] == "truckdrone-solution"


@pytest.mark.parametrize("extra", [["--out", "{d}/a.json", "--plot", "{d}/a.json"], ["--plot", "{d}/map.txt"],
                                   ["--out", "{d}"]])
def test_bad_outputs_are_refused_before_solving(capsys, tmp_path, problem, extra):
    argv = [a.format(d=tmp_path) for a in extra]
    status, stdout, err = run(capsys, *SOLVE, problem, *argv)
    assert status == 2 and stdout == ""
    one_error(err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["small-8.json"]
