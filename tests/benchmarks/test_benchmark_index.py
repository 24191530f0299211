"""Every benchmark run writes one HTML index of its summary and files, linked by relative paths."""

from __future__ import annotations

import re

from truckdrone.benchmarks.cli import benchmark_main
from truckdrone.benchmarks.index import write_index


def _fake_run(out_dir, quick=False, workers=1, executor="local", scheduler=None, **kw):
    from pathlib import Path

    out = Path(out_dir)
    (out / "figs").mkdir(parents=True)
    (out / "figs" / "makespan.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    (out / "plan report.html").write_text("<html></html>")
    (out / "study.md").write_text("# study\n")
    (out / "cases.csv").write_text("a,b\n1,2\n")
    return {"csv": str(out / "cases.csv"), "cases": 3, "figures": [str(out / "figs" / "makespan.png")]}


def test_benchmark_main_writes_the_index(tmp_path, capsys):
    out = tmp_path / "run"
    assert benchmark_main(_fake_run, "a study of <plans>", str(out), ["--out", str(out)]) == 0
    index = out / "index.html"
    assert f"index: {index}" in capsys.readouterr().out
    page = index.read_text(encoding="utf-8")
    assert "<title>a study of &lt;plans&gt;</title>" in page
    links = re.findall(r'href="([^"]+)"', page)
    assert sorted(set(links)) == ["cases.csv", "figs/makespan.png", "plan%20report.html", "study.md"]
    assert '<img src="figs/makespan.png"' in page
    assert "<td>cases</td><td>3</td>" in page
    assert "<script" not in page and str(tmp_path) not in page.split("<h2>figures</h2>")[1]


def test_no_index_without_an_output_folder(tmp_path):
    assert write_index(tmp_path / "missing", {"n": 1}, "nothing ran") is None
    assert not (tmp_path / "missing").exists()
