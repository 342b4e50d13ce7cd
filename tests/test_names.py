"""One name per concept: the shared array types are defined once, in the bottom layer."""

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
