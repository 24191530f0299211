"""Every case of the hostile corpus (tests/hostile_corpus.py) through the CLI: exit 2, one error line, nothing written."""

from __future__ import annotations

import pytest

from tests.hostile_corpus import corpus
from truckdrone.cli.main import main

CASES = corpus()


def test_the_corpus_is_large_enough():
    assert len(CASES) >= 300


@pytest.mark.parametrize("name, files, argv", CASES, ids=[c[0] for c in CASES])
def test_hostile_input_gets_one_error_line(name, files, argv, tmp_path, capsys):
    for rel, data in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_bytes(data)
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    status = main([a.replace("{dir}", str(tmp_path)) for a in argv])   # an exception escaping fails the test
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if "error:" in line]
    assert status == 2, err
    assert len(errors) == 1, err
    assert "Traceback" not in err
    after = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert after == before, "a file was written or changed"
