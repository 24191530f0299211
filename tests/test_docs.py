"""The documentation stands alone: no reference leaves the project, and every page it names exists.

Every ``.py`` and ``.md`` file of the project is read (the test data in ``tests/data``, build
output, hidden folders and the tests that spell out these patterns excepted).  A file fails when it

* cites ``specs/`` (rule notes kept outside the project; what they say belongs in ``docs/``);
* names a path outside the project (``../shared``, ``shared/data``, ``shared/specs``, a
  ``"shared"`` path component, an absolute ``/work/`` or ``/home/`` path).  ``README.md``,
  ``benchmarks/README.md`` and ``docs/*.md`` may say where the peer data come from, and
  ``tests/conftest.py`` locates the peer data for the tests (``shared_path``);
* names a Markdown file that exists neither from the project root nor beside the naming file,
  unless it is a report the benchmarks write (a ``"NAME.md"`` string in the code);
* cites a section of a ``docs/`` page — ``docs/rules.md`` §"Operation order" or
  ``docs/battery.md`` §2 — that the page has no heading for (in a ``docs/`` page a quoted
  section without a page refers to the page itself);
* names a file under one of the project's folders (``energy/``, ``tests/``, …) that does not exist.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SKIP_DIRS = {"build", "dist", "out", "benchmark-results", "__pycache__"}
PEER_DATA_DOCS = {"README.md", "benchmarks/README.md"}
PEER_DATA_LOCATOR = {"tests/conftest.py"}
PATTERN_TESTS = {"tests/test_docs.py", "tests/benchmarks/test_benchmark_data.py"}
"""Tests that spell out the forbidden patterns in order to search for them."""
PROJECT_FOLDERS = ("energy", "routing", "instances", "benchmarks", "cli", "tests", "docs")

SPECS = re.compile(r"(?<![\w.-])specs/")
OUTSIDE_PEER = re.compile(r"\.\./shared\b|(?<![\w.-])shared/(?:data|specs|seeds|hooks)\b|[\"']shared[\"']")
OUTSIDE_ABSOLUTE = re.compile(r"(?<![\w.])/(?:work|home)/")
MARKDOWN = re.compile(r"(?<![\w/.-])((?:\.\./|[\w.-]+/)*[\w.-]+\.md)(?![\w])")
WRITTEN_REPORT = re.compile(r"[\"']([\w.-]+\.md)[\"']")
PAGE = re.compile(r"(?<![\w/.-])(docs/[\w.-]+\.md)")
GLUE = re.compile(r"(?:``|`)?[ \t]*\n?[ \t#]*(?:(?:,|and)[ \t]*\n?[ \t#]*)?")
SECTION = re.compile(r"§(?:\"([^\"\n]+)\"|(\d+)(?![\d.]))")
PROJECT_FILE = re.compile(r"(?<![\w/.-])((?:%s)/[\w./-]*[\w-]\.(?:py|md|csv|json|txt|toml))(?![\w])"
                          % "|".join(PROJECT_FOLDERS))


def project_files() -> list[Path]:
    """The ``.py`` and ``.md`` files of the project, without test data, build output and hidden folders."""
    files = []
    for path in ROOT.rglob("*"):
        rel = path.relative_to(ROOT)
        parts = rel.parts
        if path.suffix not in (".py", ".md") or not path.is_file():
            continue
        if any(p.startswith(".") or p in SKIP_DIRS or p.endswith(".egg-info") for p in parts[:-1]):
            continue
        if parts[:2] == ("tests", "data") or parts[:2] == ("benchmarks", "out") or rel.as_posix() in PATTERN_TESTS:
            continue
        files.append(path)
    return sorted(files)


FILES = project_files()


def rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def hits(pattern: re.Pattern, files) -> list[str]:
    """``file:line: text`` of every match of ``pattern`` in ``files``."""
    found = []
    for path in files:
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            if pattern.search(line):
                found.append(f"{rel(path)}:{number}: {line.strip()}")
    return found


def may_name_peer_data(path: Path) -> bool:
    name = rel(path)
    return name in PEER_DATA_DOCS or name in PEER_DATA_LOCATOR or (name.startswith("docs/") and name.endswith(".md"))


def headings(page: Path) -> list[str]:
    """The heading texts of a Markdown page, backticks removed."""
    return [line.lstrip("#").strip().replace("`", "")
            for line in page.read_text(encoding="utf-8").splitlines() if re.match(r"#{1,6} ", line)]


def has_section(page: Path, title: str | None, number: str | None) -> bool:
    titles = headings(page)
    if title is not None:
        return title.replace("`", "") in titles
    return any(re.match(rf"{number}[. ]", t) for t in titles)


def line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def test_the_scan_sees_the_project():
    names = {rel(p) for p in FILES}
    assert {"README.md", "docs/rules.md", "routing/evaluate.py", "tests/conftest.py"} <= names
    assert not any(n.startswith("tests/data/") for n in names)


def test_no_reference_to_specs():
    assert hits(SPECS, FILES) == []


def test_no_path_outside_the_project():
    assert hits(OUTSIDE_PEER, [p for p in FILES if not may_name_peer_data(p)]) == []
    assert hits(OUTSIDE_ABSOLUTE, FILES) == []


def test_every_markdown_file_named_exists():
    written = set()
    for path in FILES:
        if path.suffix == ".py":
            written |= set(WRITTEN_REPORT.findall(path.read_text(encoding="utf-8")))
    missing = []
    for path in FILES:
        text = path.read_text(encoding="utf-8")
        for m in MARKDOWN.finditer(text):
            name = m.group(1)
            if (ROOT / name).is_file() or (path.parent / name).is_file():
                continue
            if "/" not in name and name in written:
                continue
            missing.append(f"{rel(path)}:{line_of(text, m.start())}: {name}")
    assert missing == []


def test_every_section_cited_exists():
    missing = []
    for path in FILES:
        text = path.read_text(encoding="utf-8")
        cited = []
        for m in PAGE.finditer(text):
            pos = m.end()
            while True:
                sec = SECTION.match(text, GLUE.match(text, pos).end())
                if sec is None:
                    break
                cited.append((ROOT / m.group(1), sec))
                pos = sec.end()
        if rel(path).startswith("docs/") and path.suffix == ".md":
            taken = {sec.start() for _, sec in cited}
            cited += [(path, sec) for sec in SECTION.finditer(text) if sec.group(1) and sec.start() not in taken]
        for page, sec in cited:
            if not page.is_file() or not has_section(page, sec.group(1), sec.group(2)):
                missing.append(f"{rel(path)}:{line_of(text, sec.start())}: {rel(page)} {sec.group(0)}")
    assert missing == []


def test_every_project_file_named_exists():
    missing = []
    for path in FILES:
        text = path.read_text(encoding="utf-8")
        for m in PROJECT_FILE.finditer(text):
            name = m.group(1)
            if name.startswith("benchmarks/out/") or (ROOT / name).exists():
                continue
            missing.append(f"{rel(path)}:{line_of(text, m.start())}: {name}")
    assert missing == []


@pytest.mark.parametrize("text, pattern", [
    ("see ``specs/mfstsp.md`` §3.3", SPECS),
    ("folder ``../shared/data/mfstsp``", OUTSIDE_PEER),
    ("Path(__file__).parents[2] / \"shared\" / \"data\"", OUTSIDE_PEER),
    ("read /work/shared/x.csv", OUTSIDE_ABSOLUTE),
])
def test_the_patterns_catch_what_they_should(text, pattern):
    assert pattern.search(text)


def test_the_section_check_catches_a_missing_heading():
    page = ROOT / "docs" / "rules.md"
    assert has_section(page, "Murray & Chu's readings", None)
    assert not has_section(page, "No such section", None)
    assert has_section(ROOT / "docs" / "battery.md", None, "2")
    assert not has_section(ROOT / "docs" / "battery.md", None, "99")
