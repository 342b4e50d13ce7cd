"""tests/import_cycles.py, the cycle check of ``make lint``: it finds a cycle made by a
deferred (function-level), a relative or a TYPE_CHECKING import in a tiny package, names
the files and lines, honours exact ignored edges only, and finds none in the project."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import textwrap
from pathlib import Path
from types import ModuleType

import pytest

REPO = Path(__file__).resolve().parent.parent
TOOL = REPO / "tests" / "import_cycles.py"


def _tool() -> ModuleType:
    if "import_cycles" in sys.modules:
        return sys.modules["import_cycles"]
    spec = importlib.util.spec_from_file_location("import_cycles", TOOL)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["import_cycles"] = module  # its dataclass looks itself up there
    spec.loader.exec_module(module)
    return module


def _package(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text), encoding="utf-8")


TINY = {
    "pkg/__init__.py": "",
    "pkg/a.py": "from pkg.c import C\n\ndef f():\n    return C\n",
    "pkg/b.py": "import pkg.c\n",
    "pkg/c.py": "C = 1\n",
    "pkg/sub/__init__.py": "",
    "pkg/sub/d.py": "from .. import a\n",
}


def test_no_cycle_in_an_acyclic_package(tmp_path: Path) -> None:
    _package(tmp_path, TINY)
    tool = _tool()
    assert tool.check(tmp_path, ["pkg"]) == []
    found = {(e.importer, e.imported) for e in tool.edges(tmp_path, ["pkg"])}
    assert found == {("pkg.a", "pkg.c"), ("pkg.b", "pkg.c"), ("pkg.sub.d", "pkg.a")}


@pytest.mark.parametrize(
    "added",
    [
        "def later():\n    import pkg.a\n",  # deferred, inside a function
        "from . import a\n",  # relative
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from pkg.sub.d import x\n",
    ],
)
def test_an_added_cycle_fails(tmp_path: Path, added: str) -> None:
    files = dict(TINY)
    files["pkg/c.py"] = "C = 1\n" + added
    _package(tmp_path, files)
    lines = _tool().check(tmp_path, ["pkg"])
    assert len(lines) == 1, lines
    assert lines[0].startswith("import cycle: pkg.a -> pkg.c -> ")
    assert "pkg/a.py:1" in lines[0] and "pkg/c.py:" in lines[0]
    run = subprocess.run([sys.executable, str(TOOL), str(tmp_path)], capture_output=True,
                         text=True, cwd=tmp_path, check=False)  # fmt: skip
    assert run.returncode == 0  # the command line checks the project's packages, not pkg
    files["controller/__init__.py"] = ""
    files["controller/x.py"] = "from controller import y\n"
    files["controller/y.py"] = "def f():\n    from controller.x import f\n"
    _package(tmp_path, files)
    run = subprocess.run([sys.executable, str(TOOL), str(tmp_path)], capture_output=True,
                         text=True, check=False)  # fmt: skip
    assert run.returncode == 1
    assert run.stderr == ("import cycle: controller.x -> controller.y -> controller.x "
                          "(controller/x.py:1, controller/y.py:2)\n")  # fmt: skip


def test_only_exact_ignored_edges_are_left_out(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    files = dict(TINY)
    files["pkg/c.py"] = "def later():\n    import pkg.a\n"
    _package(tmp_path, files)
    tool = _tool()
    (tmp_path / "pyproject.toml").write_text(
        '[tool.dynswim.import-cycles]\nignored_edges = ["pkg.c -> pkg.a"]\n'
    )
    assert tool.check(tmp_path, ["pkg"]) == []
    assert capsys.readouterr().err == ""
    (tmp_path / "pyproject.toml").write_text(
        '[tool.dynswim.import-cycles]\nignored_edges = ["pkg.c -> pkg.a", "pkg.a -> pkg.b"]\n'
    )
    assert tool.check(tmp_path, ["pkg"]) == []  # a stale edge is said, not a failure
    assert capsys.readouterr().err == ("import_cycles: ignored edge pkg.a -> pkg.b matches no "
                                       "import: remove it from pyproject.toml\n")  # fmt: skip
    (tmp_path / "pyproject.toml").write_text(
        '[tool.dynswim.import-cycles]\nignored_edges = ["pkg.c -> pkg.*"]\n'
    )
    with pytest.raises(ValueError, match=r"is not 'a\.b -> c\.d'"):
        tool.check(tmp_path, ["pkg"])


def test_the_project_has_no_import_cycle() -> None:
    run = subprocess.run([sys.executable, str(TOOL)], capture_output=True, text=True,
                         check=False)  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("import cycles: none among ")
