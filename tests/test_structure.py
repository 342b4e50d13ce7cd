"""The layout's rules that a reader relies on: one name per concept (the shared array types
defined once, in the bottom layer), and no import cycle inside ``controller.config`` or
``twin`` (every import counts: deferred, under ``TYPE_CHECKING``, anywhere in a module)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("controller", "twin", "firmware_bridge")


def _modules() -> list[Path]:
    return sorted(p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py"))


def _assigned_names(path: Path) -> set[str]:
    """Names bound at module level by an assignment (``X = ...`` or ``X: T = ...``)."""
    out: set[str] = set()
    for node in ast.parse(path.read_text()).body:
        targets = node.targets if isinstance(node, ast.Assign) else []
        if isinstance(node, ast.AnnAssign):
            targets = [node.target]
        out |= {t.id for t in targets if isinstance(t, ast.Name)}
    return out


def test_array_types_are_defined_once_in_the_interfaces() -> None:
    """``F64`` and ``I64`` are bound only in ``controller/interfaces.py``; every other module
    imports them from there."""
    for name in ("F64", "I64"):
        where = [p.relative_to(ROOT).as_posix() for p in _modules() if name in _assigned_names(p)]
        assert where == ["controller/interfaces.py"], (name, where)


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, known: set[str]) -> set[str]:
    """The project modules that ``path`` imports anywhere in it (``from a import b`` counts
    as importing ``a.b`` when that is a module, else ``a``)."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name in known}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            for a in node.names:
                full = f"{node.module}.{a.name}"
                if full in known:
                    out.add(full)
                elif node.module in known:
                    out.add(node.module)
    return out


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every strongly connected set of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_import_cycle_in_config_or_twin() -> None:
    """The zero offsets sit below the schema that applies them (they take the robot, not the
    run config) and the energy books below the plant (they take the joints' arrays, not the
    plant): no module of ``controller.config`` or ``twin`` reaches itself through imports."""
    paths = {_module_name(p): p for p in _modules()}
    known = set(paths)
    graph = {m: _imports(p, known) - {m} for m, p in paths.items()}
    mine = [
        c for c in _cycles(graph) if any(m.startswith(("controller.config", "twin")) for m in c)
    ]
    assert mine == []


def test_every_compiled_kernel_lives_in_twin_kernels() -> None:
    """The kernels' cache is keyed by the source of ``twin/kernels/`` (a kernel compiled
    elsewhere would not be covered); each is declared with ``twin.kernels.kernel``."""
    outside, bare = [], []
    for path in _modules():
        text = path.read_text()
        rel = path.relative_to(ROOT).as_posix()
        if "njit" in text and rel != "twin/kernels/__init__.py":
            bare.append(rel)
        if "@kernel(" in text and not rel.startswith("twin/kernels/"):
            outside.append(rel)
    assert bare == [] and outside == []


def test_quaternion_helpers_live_in_one_module() -> None:
    """Functions on quaternions are defined only in ``controller/quaternions.py``."""
    where = []
    for path in _modules():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and node.name.startswith(
                ("quat_", "yaw_quat", "heading_of", "conjugate", "normalised")
            ):
                where.append((path.relative_to(ROOT).as_posix(), node.name))
    assert {p for p, _ in where} == {"controller/quaternions.py"}, where


def test_calibration_names_only_the_steering_table() -> None:
    """Zero offsets are "zero", never "calibration", in the code that holds them: no name in
    ``controller/config`` or ``firmware_bridge`` says calibration (``bus calibrate`` stays
    the verb's name, in its text)."""
    names = []
    for path in _modules():
        rel = path.relative_to(ROOT).as_posix()
        if not rel.startswith(("controller/config/", "firmware_bridge/")):
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            for name in (
                getattr(node, "id", None), getattr(node, "attr", None),
                getattr(node, "arg", None),
                node.name if isinstance(node, ast.FunctionDef | ast.ClassDef) else None,
            ):  # fmt: skip
                if isinstance(name, str) and "calibrat" in name.lower():
                    names.append((rel, name))
    assert names == []
