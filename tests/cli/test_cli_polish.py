"""CLI polish: --iterations, --help of every sub-command, the heartbeat, and error lines instead of tracebacks."""

import argparse
import io
import json

import pytest

from truckdrone.cli.main import _parsers, build_parser, main
from truckdrone.cli.progress import Heartbeat, Watch
from truckdrone.instances.generate import generate
from truckdrone.instances.json_format import write_problem


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def test_iterations_with_a_seed_repeat_the_plan(capsys, tmp_path):
    problem = write_problem(tmp_path / "gen-12.json", generate(12, seed=4))
    docs = []
    for _ in range(2):
        status, out, _ = run(capsys, "solve", problem, "--iterations", 25, "--seed", 7, "--quiet", "--json")
        assert status == 0
        docs.append(json.loads(out))
    assert docs[0]["iterations"] == docs[1]["iterations"] == 25
    for key in ("objective_s", "truck_route", "sorties", "operation_order"):
        assert docs[0][key] == docs[1][key]


def test_iterations_is_refused_where_it_does_not_apply(capsys, tmp_path):
    problem = write_problem(tmp_path / "gen-6.json", generate(6, seed=4))
    status, _, err = run(capsys, "solve", problem, "--iterations", 5, "--method", "exact", "--quiet")
    assert status == 2 and err.startswith("error: --iterations applies to the heuristic")
    status, _, err = run(capsys, "solve", problem, "--iterations", 0, "--quiet")
    assert status == 2 and "--iterations must be at least 1" in err


def options(parser: argparse.ArgumentParser):
    return [a for a in parser._actions if a.option_strings and not isinstance(a, argparse._HelpAction)]


def test_help_of_every_sub_command_lists_every_option_with_help_and_default():
    parsers = list(_parsers(build_parser()))
    assert len(parsers) > 10
    for parser in parsers:
        text = " ".join(parser.format_help().split())
        for action in options(parser):
            assert action.help, f"{parser.prog} {action.option_strings[0]}: no help"
            assert action.option_strings[-1] in text
            if action.default is not None and action.default is not False and action.default != argparse.SUPPRESS:
                assert "default" in parser.formatter_class(parser.prog)._get_help_string(action), \
                    f"{parser.prog} {action.option_strings[0]}: the help does not show the default"


@pytest.mark.parametrize("exc, expected", [
    (PermissionError(13, "Permission denied", "in.json"), "error: in.json: permission denied"),
    (IsADirectoryError(21, "Is a directory", "in.json"), "error: in.json: is a folder, not a file"),
    (UnicodeDecodeError("utf-8", b"\xff", 0, 1, "invalid start byte"), "error: {p}: not UTF-8 text"),
    (RecursionError("maximum recursion depth exceeded"), "error: {p}: nested too deeply to read"),
    (OverflowError("int too large to convert"), "error: {p}: a number is out of range"),
])
def test_errors_become_one_error_line(capsys, monkeypatch, tmp_path, exc, expected):
    problem = write_problem(tmp_path / "gen-3.json", generate(3, seed=1))

    def fail(*args, **kwargs):
        raise exc

    monkeypatch.setattr("truckdrone.cli.solve_cmd.load_problem", fail)
    status, out, err = run(capsys, "solve", problem, "--quiet")
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1
    assert err.startswith(expected.format(p=problem))


def test_benchmark_out_naming_an_existing_file_is_an_error_line(capsys, tmp_path):
    existing = tmp_path / "results.txt"
    existing.write_text("keep")
    status, _, err = run(capsys, "benchmark", "sustainability", "--quick", "--out", existing)
    assert status == 2
    assert err.strip() == f"error: {existing}: exists and is not a folder"
    assert existing.read_text() == "keep"


def test_heartbeat_reports_while_the_best_does_not_improve(monkeypatch):
    stream = io.StringIO()
    monkeypatch.setattr("sys.stderr", stream)
    watch = Watch()
    heartbeat = Heartbeat(watch)
    heartbeat.beat()
    for best in (1300.0, 1234.5, 1234.5, 1250.0):  # a later start's own best does not hide the best so far
        assert watch(best) is False
    heartbeat.beat()
    heartbeat.beat()
    lines = stream.getvalue().splitlines()
    assert lines[0].endswith("building the first plan")
    assert lines[1].endswith("iteration       4  best     1234.500 s")
    assert lines[2].endswith("iteration       4  best     1234.500 s")


def test_solve_prints_a_heartbeat_line(capsys, monkeypatch, tmp_path):
    problem = write_problem(tmp_path / "gen-8.json", generate(8, seed=2))
    start = Heartbeat.__enter__

    def beat_first(self):  # the first beat at once instead of after HEARTBEAT_S
        self.beat()
        return start(self)

    monkeypatch.setattr(Heartbeat, "__enter__", beat_first)
    status, _, err = run(capsys, "solve", problem, "--iterations", 3, "--json")
    assert status == 0
    assert "building the first plan" in err.splitlines()[0]
