"""Every command line the documentation shows is accepted by the command, and the runnable ones run.

The invocations are read from the README, ``docs/*.md`` and
``benchmarks/README.md``: lines of code blocks and inline code that start with
``truckdrone`` (or ``python -m truckdrone…``).  Each is checked in two ways:

* **Options.**  Every option it names (``--drones``) is listed by the
  command's ``--help``, and where the command restricts an option to choices
  (``{heuristic,exact}`` in the help), every alternative the documentation
  gives (``--method heuristic|exact``) is one of them.  Templates over
  ``NAME`` are checked for every benchmark, ``<module>`` for every module.
* **Runs.**  A line of a code block is run through the CLI in a scratch
  folder: as written when it names no placeholder, otherwise its required
  part with each placeholder (``PROBLEM``, ``FILE``, ``K`` …) replaced by a
  bundled example, once per alternative of a top-level ``a | b``, with a
  1-s time limit where the command takes one.  It must exit with status 0
  and print no ``error:`` line and no traceback.  Benchmarks are long
  studies: their lines are checked for options only (their own tests run
  them on reduced cases).  A path outside the project names the peer data
  beside it; without that data those runs are skipped.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

import pytest

from truckdrone.cli.benchmark_cmd import BENCHMARKS
from truckdrone.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), ROOT / "benchmarks" / "README.md"]
EXAMPLE = ROOT / "instances" / "examples" / "small-8.json"

PLACEHOLDER = re.compile(r"^(?:[A-Z][A-Z0-9_]*(?:\.[a-z]+)?|[A-Z](?:,[A-Z])+|A,B\[,C…\]|[A-Z]+=[A-Z]+|NAME\[,NAME\]|"
                         r"<module>|\.\.\.|…)$")
"""A token that stands for a value: ``PROBLEM``, ``FILE.json``, ``A,B,C``, ``A,B[,C…]``, ``K=V``, ``…``."""

VALUES = {
    "PROBLEM": str(EXAMPLE), "K": "2", "S": "1", "N": "1", "E": "20", "GIB": "1", "M": "ld", "P": "zhang-small",
    "KG": "0.5", "M_S": "10", "K=V": "endurance_s=1200", "NAME": "mfstsp-nonlinear", "A,B,C": "ld,rh",
    "A,B[,C…]": "ld,rh", "FILE.json": "plan.json", "FILE.png": "map.png", "FILE.html": "report.html",
    "FILE.csv": str(ROOT / "instances" / "examples" / "baek_set_a.csv"), "DIR": "out", "D": "3", "A": "100",
}
"""What a placeholder is replaced by in a run (``FILE`` after ``--solution``: a plan of the example)."""


@dataclass(frozen=True)
class Invocation:
    """One documented command line."""

    where: str          # "docs/cli.md:112"
    text: str           # as documented, continuation lines joined
    block: bool         # from a code block (runnable) rather than inline code

    def __str__(self) -> str:
        return f"{self.where}: {self.text}"


def _command(line: str) -> str | None:
    """The truckdrone command of a documented line (after an install's ``&&``, without a ``#`` comment)."""
    line = re.sub(r"\s{2,}#.*$", "", line.strip())
    line = line.split("&& ")[-1].strip()
    line = re.sub(r"^(?:\S*/)?truckdrone\b", "truckdrone", line)
    line = re.sub(r"^(?:\S*/)?python3? -m truckdrone\.benchmarks\.", "python -m truckdrone.benchmarks.", line)
    return line if re.match(r"^(truckdrone( |$)|python -m truckdrone\.benchmarks\.)", line) else None


def invocations() -> list[Invocation]:
    """Every documented command line, in document order."""
    found = []
    for doc in DOCUMENTS:
        rel = doc.relative_to(ROOT).as_posix()
        lines = doc.read_text().splitlines()
        fenced, k, last = False, 0, -2
        while k < len(lines):
            line, start = lines[k], k
            if line.startswith("```"):
                fenced = not fenced and line.strip() in ("```", "```sh", "```bash", "```console")
                k += 1
                continue
            if fenced:
                while line.rstrip().endswith("\\") and k + 1 < len(lines):
                    k += 1
                    line = line.rstrip()[:-1] + " " + lines[k].strip()
                command = _command(line)
                if command is not None:
                    found.append(Invocation(f"{rel}:{start + 1}", command, True))
                    last = k
                elif line.startswith(" ") and last == k - 1:       # a wrapped template goes on
                    prev = found.pop()
                    found.append(Invocation(prev.where, prev.text + " " + line.strip(), True))
                    last = k
            else:
                for span in re.findall(r"`([^`]+)`", line):
                    command = _command(span.replace("\\|", "|"))
                    if command is not None:
                        found.append(Invocation(f"{rel}:{start + 1}", command, False))
            k += 1
    return found


def _tokens(text: str) -> list[str]:
    """Tokens of a template, brackets and bars separated: ``[--drones K]`` → ``[``, ``--drones``, ``K``, ``]``."""
    out = []
    for word in shlex.split(text.replace(" | ", " |BAR| ").replace("'", "\\'")):
        while word.startswith("["):
            out.append("[")
            word = word[1:]
        closing = 0
        while word.endswith("]") and word.count("]") > word.count("["):
            closing += 1
            word = word[:-1]
        out += ([word] if word else []) + ["]"] * closing
    return out


def _paths(text: str) -> tuple[list[str], list[str]]:
    """(command path, the rest): ``truckdrone energy epm --model M`` → (["energy", "epm"], ["--model", "M"])."""
    toks = _tokens(text)
    if toks[0] == "python":
        module = toks[2].rsplit(".", 1)[1]
        return ["python-module", module], toks[3:]
    toks = toks[1:]
    path = []
    while toks and not toks[0].startswith("-") and toks[0] not in ("[", "|BAR|") and not PLACEHOLDER.match(toks[0]) \
            and "/" not in toks[0] and "." not in toks[0] and len(path) < 2:
        path.append(toks.pop(0))
    return path, toks


def _targets(path: list[str]) -> list[list[str]]:
    """The CLI argument prefixes whose ``--help`` judges the invocation's options."""
    if path[:1] == ["python-module"]:
        modules = {m.rsplit(".", 1)[1]: name for name, m in BENCHMARKS.items()}
        names = list(BENCHMARKS) if path[1] == "<module>" else [modules.get(path[1], path[1])]
        return [["benchmark", n] for n in names]
    if path[:1] == ["benchmark"] and len(path) == 1:
        return [["benchmark", n] for n in BENCHMARKS]
    if path[:1] == ["benchmark"] and "|" in path[1]:          # `benchmark a|b|c [options they share]`
        return [["benchmark", n] for n in path[1].split("|")]
    return [path]


_HELP: dict[tuple[str, ...], str] = {}


def _help(prefix: list[str], capsys) -> str:
    key = tuple(prefix)
    if key not in _HELP:
        capsys.readouterr()
        try:
            status = main([*prefix, "--help"])
        except SystemExit as exc:
            status = exc.code
        out = capsys.readouterr().out
        assert status in (0, None), f"{' '.join(prefix)} --help failed"
        _HELP[key] = out
    return _HELP[key]


def _choices(help_text: str, option: str) -> set[str] | None:
    """The choices ``{a,b}`` the help gives for ``option``, or None when it takes any value."""
    m = re.search(rf"(?:^|[ ,]){re.escape(option)}(?: \{{([^}}]*)\}})?", help_text, flags=re.M)
    return set(m.group(1).split(",")) if m and m.group(1) else None


def _documented_options(rest: list[str]) -> list[tuple[str, list[str]]]:
    """(option, alternatives of its value) for each ``--option`` of a template."""
    out = []
    for k, tok in enumerate(rest):
        if re.match(r"^--[a-z][a-z0-9-]*$", tok):
            value = rest[k + 1] if k + 1 < len(rest) else ""
            alts = value.split("|") if value and not value.startswith(("-", "[", "]")) and "|" in value else []
            out.append((tok, [a for a in alts if not PLACEHOLDER.match(a) and ".." not in a]))
    return out


ALL = invocations()


def test_the_documentation_shows_invocations():
    assert len(ALL) >= 40
    assert any(inv.text.startswith("truckdrone solve") and inv.block for inv in ALL)
    assert any("benchmark" in inv.text and "tspd-exact" in inv.text for inv in ALL)


@pytest.mark.parametrize("inv", ALL, ids=[inv.where for inv in ALL])
def test_every_documented_option_exists(inv, capsys):
    path, rest = _paths(inv.text)
    if not path:            # `truckdrone`, `truckdrone --version`, `truckdrone COMMAND --help`
        assert not rest or rest[0] in ("--version", "COMMAND"), f"{inv}: no command named"
        return
    options = _documented_options(rest)
    for target in _targets(path):
        help_text = _help(target, capsys)
        for option, alternatives in options:
            if option == "--help":
                continue
            assert re.search(rf"(?:^|[ ,]){re.escape(option)}\b", help_text, flags=re.M), \
                f"{inv}: `{' '.join(target)}` has no option {option}"
            allowed = _choices(help_text, option)
            if allowed is not None:
                unknown = [a for a in alternatives if a not in allowed]
                assert not unknown, f"{inv}: {option} of `{' '.join(target)}` takes {sorted(allowed)}, not {unknown}"


def _required(rest: list[str]) -> list[str]:
    """The template without its optional ``[…]`` groups (nested ones too)."""
    out, depth = [], 0
    for tok in rest:
        if tok == "[":
            depth += 1
        elif tok == "]":
            depth -= 1
        elif depth == 0:
            out.append(tok)
    return out


def _concrete(tokens: list[str], plan: Path) -> list[str]:
    """Placeholders replaced, the first of ``a|b`` kept, paths into the project or its peer data made absolute."""
    out = []
    for k, tok in enumerate(tokens):
        if tok in ("…", "..."):
            continue
        if tok == "FILE" and k and tokens[k - 1] == "--solution":
            out.append(str(plan))
            continue
        if PLACEHOLDER.match(tok):
            assert tok in VALUES, f"placeholder {tok} has no value in VALUES"
            tok = VALUES[tok]
        elif "|" in tok:
            tok = tok.split("|")[0]
        if "/" in tok and not tok.startswith(("-", "/")):      # a path of the documentation, from the project root
            tok = str((ROOT / tok).resolve())
        out.append(tok)
    return out


def _runs(inv: Invocation) -> list[list[str]]:
    """The argument lists a documented code-block line is run as (one per top-level alternative)."""
    path, rest = _paths(inv.text)
    if not path or path[0] in ("benchmark", "python-module"):
        return []
    required = _required(rest)
    if "|BAR|" in required:                    # `sustainability one-to-one | one-to-many | …`: one run each
        words = [path[-1], *required]
        stem, alternatives = path[:-1], " ".join(words).split(" |BAR| ")
        return [[*stem, *alt.split()] for alt in alternatives]
    return [[*path, *required]]


RUNNABLE = [(inv, argv) for inv in ALL if inv.block for argv in _runs(inv)]


@pytest.fixture(scope="module")
def example_plan(tmp_path_factory) -> Path:
    plan = tmp_path_factory.mktemp("plan") / "plan.json"
    assert main(["solve", str(EXAMPLE), "--time-limit", "1", "--out", str(plan), "--quiet"]) == 0
    return plan


@pytest.mark.parametrize("inv,argv", RUNNABLE, ids=[f"{inv.where}:{' '.join(argv[:2])}" for inv, argv in RUNNABLE])
def test_every_documented_command_line_runs(inv, argv, tmp_path, monkeypatch, capsys, example_plan):
    args = _concrete(argv, example_plan)
    missing = [a for a in args if a.startswith("/") and not a.startswith(str(ROOT)) and not Path(a).exists()]
    if missing:
        pytest.skip(f"peer data not beside the project: {missing[0]}")
    if "--time-limit" not in args and re.search(r"--time-limit\b", _help(argv[:1], capsys)):
        args += ["--time-limit", "1"]
    monkeypatch.chdir(tmp_path)
    capsys.readouterr()
    try:
        status = main(args)
    except SystemExit as exc:
        status = exc.code
    out, err = capsys.readouterr()
    assert status in (0, None), f"{inv}\nran: {' '.join(args)}\nexit {status}\n{err[-2000:]}"
    assert "Traceback" not in err and not re.search(r"^error:", err, flags=re.M), f"{inv}\n{err[-2000:]}"
    if "--json" in args:
        import json
        json.loads(out)


def test_placeholders_are_recognised():
    for tok in ("PROBLEM", "FILE.json", "A,B,C", "A,B[,C…]", "K=V", "NAME[,NAME]", "M_S", "…"):
        assert PLACEHOLDER.match(tok), tok
    for tok in ("small-8.json", "Set_A1_Cust_10_1.txt", "--drones", "ld,rh", "101..104|PATH"):
        assert not PLACEHOLDER.match(tok), tok
