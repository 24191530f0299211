"""A generated corpus of hostile inputs: each case breaks one rule of one valid file, or passes one bad option.

Every case is ``(name, files, argv)``: ``files`` maps a relative path to its bytes
(written into a fresh folder), ``argv`` is the command line with ``{dir}`` standing
for that folder.  The mutations are chosen so that each one is invalid whatever
reader takes it:

* a number (a token that parses as one) replaced by a word, ``nan``, ``inf`` or
  ``1e400``; in JSON also by ``NaN``/``-Infinity`` literals and a string;
* a JSON string replaced by a number, an object or array replaced by a number,
  an unknown key added to an object, the text cut short;
* a line of a line-based file removed (every line of those files is required);
* an option of the command line given a value it must refuse.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from tests.conftest import DATA

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "instances" / "examples"

_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
TEXT_NUMBERS = ("x1", "nan", "inf", "1e400")
"""What a numeric token of a text file becomes."""

JSON_NUMBERS = ('"x"', "NaN", "-Infinity", "1e400")
"""What a JSON number becomes (raw JSON text)."""


def _json_paths(doc, path=()):
    """Every (path, value) of a JSON document, containers included, depth first."""
    yield path, doc
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _json_paths(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _json_paths(v, path + (i,))


def _set(doc, path, value):
    out = json.loads(json.dumps(doc))
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


_MARK = "\u0000MUTANT\u0000"


def _with_raw(doc, path, raw: str) -> bytes:
    """``doc`` with the value at ``path`` replaced by the raw JSON text ``raw``."""
    text = json.dumps(_set(doc, path, _MARK), indent=1)
    return text.replace(json.dumps(_MARK), raw).encode()


def json_mutants(doc) -> list[tuple[str, bytes]]:
    """(what was done, bytes) for every mutation of a JSON document."""
    out = []
    for path, value in _json_paths(doc):
        where = "/".join(map(str, path)) or "top"
        if isinstance(value, bool) or value is None:
            continue
        if isinstance(value, (int, float)):
            out += [(f"{where}={raw}", _with_raw(doc, path, raw)) for raw in JSON_NUMBERS]
        elif isinstance(value, str) and path:
            out.append((f"{where}=number", _with_raw(doc, path, "12345")))
        elif isinstance(value, dict):
            if path:
                out.append((f"{where}=number", _with_raw(doc, path, "7")))
            bad = dict(value, bogus_key_zz=1)
            out.append((f"{where}+key", json.dumps(_set(doc, path, bad) if path else bad).encode()))
        elif isinstance(value, list) and path:
            out.append((f"{where}=number", _with_raw(doc, path, "7")))
    text = json.dumps(doc).encode()
    out += [(f"cut{k}", text[:len(text) * k // 10]) for k in range(1, 10)]
    return out


def text_mutants(text: str, skip_lines=()) -> list[tuple[str, bytes]]:
    """(what was done, bytes) for every numeric token of a whitespace- or comma-separated text file."""
    lines = text.splitlines()
    out = []
    for no, line in enumerate(lines):
        if no in skip_lines:
            continue
        parts = re.split(r"([,\s]+)", line)
        for t, token in enumerate(parts):
            if not _NUMBER.match(token):
                continue
            for bad in TEXT_NUMBERS:
                new = parts[:t] + [bad] + parts[t + 1:]
                out.append((f"line{no + 1}.{t // 2}={bad}", "\n".join(lines[:no] + ["".join(new)] + lines[no + 1:]).encode()
                            + b"\n"))
    return out


def line_deletions(text: str, lines_to_drop) -> list[tuple[str, bytes]]:
    """(what was done, bytes) with each of the given (required) lines removed."""
    lines = text.splitlines()
    return [(f"drop{no + 1}", ("\n".join(lines[:no] + lines[no + 1:]) + "\n").encode()) for no in lines_to_drop]


def _cases_of(prefix, mutants, filename, argv, extra=None):
    return [(f"{prefix}:{what}", {filename: data, **(extra or {})}, argv) for what, data in mutants]


def corpus() -> list[tuple[str, dict[str, bytes], list[str]]]:
    """Every case of the corpus."""
    cases = []
    out = ["--out", "{dir}/plan.json", "--time-limit", "1", "--quiet"]
    for name in ("small-8.json", "clustered-10.json"):
        doc = json.loads((EXAMPLES / name).read_text())
        cases += _cases_of(f"json-problem/{name}", json_mutants(doc), "p.json", ["solve", "{dir}/p.json", *out])
    problem = (DATA / "bad" / "json" / "problem_valid.json").read_bytes()
    sol = json.loads((DATA / "bad" / "json" / "solution_valid.json").read_text())
    cases += _cases_of("json-solution", json_mutants(sol), "s.json", ["evaluate", "{dir}/p.json", "{dir}/s.json"],
                       {"p.json": problem})
    mt = json.loads((DATA / "bad" / "multitrip_json" / "problem_valid.json").read_text())
    cases += _cases_of("multitrip-json", json_mutants(mt), "m.json", ["solve", "{dir}/m.json", *out])
    agatz = (DATA / "bad" / "agatz" / "instance_valid.txt").read_text()
    data_lines = [no for no, line in enumerate(agatz.splitlines()) if not line.startswith("/*")]
    agatz_cases = text_mutants(agatz) + line_deletions(agatz, data_lines)
    cases += _cases_of("agatz", agatz_cases, "a.txt", ["solve", "{dir}/a.txt", "--format", "agatz", *out])
    cheng = (DATA / "bad" / "cheng" / "instance_valid.txt").read_text()
    cases += _cases_of("cheng", text_mutants(cheng), "c.txt", ["solve", "{dir}/c.txt", "--format", "cheng", *out])
    tiny = {f.name: f.read_bytes() for f in (DATA / "mfstsp_tiny").iterdir() if f.is_file()}
    for target in ("tbl_locations.csv", "tbl_truck_travel_data_PG.csv", "tbl_vehicles_101.csv"):
        text = tiny[target].decode()
        mutants = text_mutants(text, skip_lines=(0,))
        cases += [(f"mfstsp/{target}:{what}", {**{f"f/{k}": v for k, v in tiny.items()}, f"f/{target}": data},
                   ["solve", "{dir}/f", "--format", "mfstsp", "--vehicles", "101", *out]) for what, data in mutants]
    small = (EXAMPLES / "small-8.json").read_bytes()
    for option, value in [("--time-limit", "0"), ("--time-limit", "-3"), ("--time-limit", "nan"), ("--time-limit", "inf"),
                          ("--time-limit", "abc"), ("--drones", "0"), ("--drones", "-1"), ("--drones", "two"),
                          ("--drones", "100000"), ("--drones", "1000000000"),
                          ("--iterations", "0"), ("--iterations", "1.5"), ("--seed", "x"), ("--energy", "warp-drive"),
                          ("--speeds", "ludicrous"), ("--format", "xml"), ("--method", "magic"),
                          ("--objective", "happiness"), ("--max-memory", "0"), ("--max-memory", "-1"),
                          ("--bound", "0"), ("--rules", "zz"), ("--vehicles", "999"), ("--problem", "vrp"),
                          ("--endurance-min", "x")]:
        cases.append((f"cli/solve {option} {value}", {"p.json": small}, ["solve", "{dir}/p.json", *out, option, value]))
    for argv in (["solve", "{dir}/missing.json", *out], ["solve", "{dir}", *out],
                 ["evaluate", "{dir}/p.json", "{dir}/missing.json"], ["show", "{dir}/missing.json"],
                 ["solve", "{dir}/p.json", "--out", "{dir}/p.json", "--time-limit", "1", "--quiet"],
                 ["solve", "{dir}/p.json", "--plot", "{dir}/map.txt", "--time-limit", "1", "--quiet"],
                 ["energy", "epm", "--model", "warp-drive"], ["energy", "range", "--payload", "-5"],
                 ["benchmark", "no-such-benchmark"], ["frobnicate"]):
        cases.append((f"cli/{' '.join(argv)}", {"p.json": small}, argv))
    return cases
