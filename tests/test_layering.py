"""The layering, the one installed name and the import structure, checked on the installed layout.

The four layer folders are installed as `labpanel.app`, `labpanel.widgets`, `labpanel.hardware`
and `labpanel.engines` (setup.py maps them). import-linter reads a package from one folder tree,
so these tests copy the sources into that layout in a temporary folder and check it there with
the contracts of pyproject.toml.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ("app", "widgets", "hardware", "engines")
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")

# Module cycles that the architecture step (issue 16) is removing; this list only shrinks.
KNOWN_CYCLES = {
    frozenset({"labpanel.app.launcher", "labpanel.app.vi_window"}),
}


def _lay_out_installed_package(where: Path) -> Path:
    package = where / "labpanel"
    shutil.copytree(ROOT / "labpanel", package, ignore=shutil.ignore_patterns("__pycache__"))
    for layer in LAYERS:
        shutil.copytree(ROOT / layer, package / layer, ignore=shutil.ignore_patterns("__pycache__", "*.lpvi", "*.fis", "*.png"))
    shutil.copy(ROOT / "pyproject.toml", where / "pyproject.toml")
    return package


def _lint(where: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(LINT_IMPORTS)], cwd=where, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def installed_layout(tmp_path_factory) -> Path:
    where = tmp_path_factory.mktemp("layout")
    _lay_out_installed_package(where)
    return where


def test_import_contracts_are_kept(installed_layout: Path) -> None:
    result = _lint(installed_layout)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "0 broken" in result.stdout


@pytest.mark.parametrize("module, line", [
    ("engines/sim/run.py", "import PySide6.QtCore"),
    ("widgets/style.py", "from engines.diagram import load"),
    ("engines/diagram/__init__.py", "from labpanel.app import cli"),
])
def test_a_broken_rule_is_caught(tmp_path: Path, module: str, line: str) -> None:
    package = _lay_out_installed_package(tmp_path)
    target = package / module
    target.write_text(line + "  # injected by the test\n" + target.read_text(encoding="utf-8"), encoding="utf-8")
    result = _lint(tmp_path)
    assert result.returncode != 0, f"{line!r} in {module} was not caught:\n{result.stdout}"
    assert "BROKEN" in result.stdout


# Run in a fresh interpreter inside the laid-out folder: the labpanel imported by this test
# process is the editable install, whose package folder holds none of the layers.
CYCLES_SCRIPT = """
import json, grimp, networkx
graph = grimp.build_graph("labpanel", cache_dir=None)
imports = networkx.DiGraph()
for module in graph.modules:
    for imported in graph.find_modules_directly_imported_by(module):
        if not imported.startswith(module + "."):  # a package re-exporting its own submodules
            imports.add_edge(module, imported)
print(json.dumps([sorted(c) for c in networkx.strongly_connected_components(imports) if len(c) > 1]))
"""


def _module_cycles(where: Path) -> set[frozenset[str]]:
    result = subprocess.run([sys.executable, "-c", CYCLES_SCRIPT], cwd=where, capture_output=True, text=True,
                            timeout=300, check=True)
    return {frozenset(c) for c in json.loads(result.stdout)}


def test_no_new_import_cycles(installed_layout: Path) -> None:
    cycles = _module_cycles(installed_layout)
    new = [sorted(c) for c in cycles - KNOWN_CYCLES]
    assert not new, "import cycles: " + "; ".join(" <-> ".join(c) for c in new)


def test_an_injected_cycle_is_found(tmp_path: Path) -> None:
    package = _lay_out_installed_package(tmp_path)
    target = package / "engines/analysis/__init__.py"
    target.write_text(target.read_text(encoding="utf-8") + "\nimport labpanel.engines.datafiles\n", encoding="utf-8")
    datafiles = package / "engines/datafiles.py"
    datafiles.write_text("import labpanel.engines.analysis\n" + datafiles.read_text(encoding="utf-8"), encoding="utf-8")
    assert frozenset({"labpanel.engines.analysis", "labpanel.engines.datafiles"}) in _module_cycles(tmp_path)
