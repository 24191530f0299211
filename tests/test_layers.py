"""The package layering and the absence of import cycles.

The contracts are in ``[tool.importlinter]`` of pyproject.toml: the layers
cli > benchmarks > instances > routing > energy, only the cli importing the root
module ``truckdrone``, and no cycle between the modules (or sub-packages) of any
package.  A second check builds the import graph with grimp (import-linter's
graph library) and fails on any cycle of modules in the whole package, package
``__init__`` modules included.  Both see imports inside functions as well as at
module level.
"""

from __future__ import annotations

from pathlib import Path

import grimp
import networkx as nx
from click.testing import CliRunner
from importlinter.cli import lint_imports_command

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def test_import_contracts_are_kept():
    result = CliRunner().invoke(lint_imports_command, ["--no-cache", "--no-logo", str(PYPROJECT)])
    assert result.exit_code == 0, f"lint-imports {PYPROJECT}:\n{result.output}"


def _cycle_report(graph: grimp.ImportGraph, modules: set[str]) -> str:
    """Every import between the modules of one cycle, as ``importer:line -> imported``."""
    lines = []
    for importer in sorted(modules):
        for imported in sorted(graph.find_modules_directly_imported_by(importer) & modules):
            for detail in graph.get_import_details(importer=importer, imported=imported):
                lines.append(f"  {importer}:{detail['line_number']} -> {imported}")
    return "\n".join(lines)


def test_no_module_import_cycle():
    graph = grimp.build_graph("truckdrone", cache_dir=None)
    edges = nx.DiGraph()
    for module in graph.modules:
        for imported in graph.find_modules_directly_imported_by(module):
            edges.add_edge(module, imported)
    cycles = [c for c in nx.strongly_connected_components(edges) if len(c) > 1]
    report = "\n\n".join(_cycle_report(graph, c) for c in sorted(cycles, key=sorted))
    assert not cycles, f"import cycles between modules of truckdrone:\n{report}"
