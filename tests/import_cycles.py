"""Fail on any import cycle among the project's own modules, deferred (function-level) and
``TYPE_CHECKING`` imports included: ``python tests/import_cycles.py [ROOT]``.

import-linter's contracts see only the layers; a cycle inside one layer (two modules of one
package, or siblings that may import each other) passes them and works at run time only as
long as one side's import stays deferred. This reads every ``.py`` file of the root packages
with :mod:`ast` (nothing is imported), draws an edge for each ``import``/``from ... import``
of a project module wherever it stands, and reports every strongly connected component.

An edge goes to the module named (``from a.b import c``: to ``a.b.c`` if that is a module,
else to the package ``a.b``); importing a submodule is not counted as importing its parent
packages' ``__init__``. Edges listed under ``[tool.dynswim.import-cycles] ignored_edges`` in
``pyproject.toml`` (exact ``importer -> imported`` names, no wildcards) are left out.
Exit status 0: no cycle; 1: cycles (one line each on stderr); 2: bad configuration.
"""

from __future__ import annotations

import ast
import itertools
import sys
import tomllib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

DEFAULT_PACKAGES = ("controller", "twin", "firmware_bridge")


@dataclass(frozen=True)
class Edge:
    """``importer`` imports ``imported`` at ``path:line``."""

    importer: str
    imported: str
    path: Path
    line: int


def modules(root: Path, packages: Iterable[str]) -> dict[str, Path]:
    """Every module of ``packages`` under ``root`` by dotted name (``a.b`` for
    ``a/b/__init__.py`` and ``a/b.py``)."""
    out: dict[str, Path] = {}
    for package in packages:
        for path in sorted((root / package).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            out[".".join(parts)] = path
    return out


def _named(node: ast.Import | ast.ImportFrom, module: str, is_package: bool) -> Iterator[str]:
    """The modules an import statement names (absolute; relative ones resolved): for
    ``from a import b`` the module ``a.b`` if there is one, else ``a``."""
    if isinstance(node, ast.Import):
        for alias in node.names:
            yield alias.name
        return
    base = node.module or ""
    if node.level:
        package = module.split(".") if is_package else module.split(".")[:-1]
        up = package[: len(package) - (node.level - 1)]
        base = ".".join([*up, base] if base else up)
    for alias in node.names:
        yield f"{base}.{alias.name}"


def edges(root: Path, packages: Iterable[str] = DEFAULT_PACKAGES) -> list[Edge]:
    """Every import of one project module by another, with where it stands."""
    found = modules(root, packages)
    out: list[Edge] = []
    for name, path in found.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        is_package = path.name == "__init__.py"
        for node in ast.walk(tree):
            if not isinstance(node, ast.Import | ast.ImportFrom):
                continue
            hits = {_project_module(target, found) for target in _named(node, name, is_package)}
            for hit in sorted(h for h in hits if h is not None and h != name):
                out.append(Edge(name, hit, path, node.lineno))
    return out


def _project_module(name: str, found: dict[str, Path]) -> str | None:
    """The project module ``name`` is, or the nearest project package above it."""
    parts = name.split(".")
    while parts:
        candidate = ".".join(parts)
        if candidate in found:
            return candidate
        parts.pop()
    return None


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []
    counter = 0

    def visit(v: str) -> None:
        nonlocal counter
        index[v] = low[v] = counter
        counter += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def cycle_path(graph: dict[str, set[str]], component: list[str]) -> list[str]:
    """One cycle through the component's first module: ``[a, b, ..., a]``."""
    members = set(component)
    start = component[0]
    paths = {start: [start]}
    queue = [start]
    while queue:
        v = queue.pop(0)
        for w in sorted(graph.get(v, ())):
            if w == start:
                return [*paths[v], start]
            if w in members and w not in paths:
                paths[w] = [*paths[v], w]
                queue.append(w)
    return [start, start]  # unreachable for a true component


def ignored_edges(root: Path) -> set[tuple[str, str]]:
    """The ``importer -> imported`` pairs ``pyproject.toml`` tells the check to leave out."""
    pyproject = root / "pyproject.toml"
    if not pyproject.is_file():
        return set()
    table = tomllib.loads(pyproject.read_text(encoding="utf-8"))
    listed = table.get("tool", {}).get("dynswim", {}).get("import-cycles", {})
    out = set()
    for text in listed.get("ignored_edges", []):
        importer, sep, imported = (s.strip() for s in text.partition("->"))
        if not sep or not importer or not imported or "*" in text:
            raise ValueError(f"pyproject.toml: ignored_edges: {text!r} is not 'a.b -> c.d'")
        out.add((importer, imported))
    return out


def check(root: Path, packages: Iterable[str] = DEFAULT_PACKAGES) -> list[str]:
    """One line per import cycle under ``root`` (empty: none). An ignored edge that matches
    no import is said on stderr (it is stale: remove it), without failing."""
    skip = ignored_edges(root)
    graph: dict[str, set[str]] = {}
    where: dict[tuple[str, str], Edge] = {}
    found = edges(root, packages)
    for importer, imported in sorted(skip - {(e.importer, e.imported) for e in found}):
        sys.stderr.write(f"import_cycles: ignored edge {importer} -> {imported} matches no "
                         "import: remove it from pyproject.toml\n")  # fmt: skip
    for e in found:
        if (e.importer, e.imported) in skip:
            continue
        graph.setdefault(e.importer, set()).add(e.imported)
        where.setdefault((e.importer, e.imported), e)
    lines = []
    for component in cycles(graph):
        path = cycle_path(graph, component)
        hops = [where[(a, b)] for a, b in itertools.pairwise(path)]
        at = ", ".join(f"{h.path.relative_to(root)}:{h.line}" for h in hops)
        lines.append(f"import cycle: {' -> '.join(path)} ({at})")
    return lines


def main(argv: list[str]) -> int:
    """Check the tree at ``argv[0]`` (default: this file's repository)."""
    root = Path(argv[0]) if argv else Path(__file__).resolve().parents[1]
    try:
        lines = check(root)
    except (ValueError, SyntaxError, tomllib.TOMLDecodeError) as exc:
        sys.stderr.write(f"import_cycles: {exc}\n")
        return 2
    for line in lines:
        sys.stderr.write(line + "\n")
    if not lines:
        print(f"import cycles: none among {len(modules(root, DEFAULT_PACKAGES))} modules")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
