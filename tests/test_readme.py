"""The README's library examples run as written, one after another as a reader would."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_the_builder_example_stays_within_ten_lines():
    first = [line for line in python_blocks()[0].splitlines() if line.strip()]
    assert "td.Model()" in python_blocks()[0] and len(first) <= 10


def test_readme_examples_run(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    blocks = python_blocks()
    assert len(blocks) >= 3
    for k, block in enumerate(blocks):
        exec(compile(block, f"README.md python block {k + 1}", "exec"), namespace)
    assert "'feasible': True" in capsys.readouterr().out
    assert (tmp_path / "plan.json").is_file()
