"""The robots and strokes that ship with dynswim, found by name or by path.

``--robot tankbot`` means ``config/tankbot.yaml`` of the installed package; a path (anything
with a ``/`` or ending in ``.yaml``) is used as given. The shipped files live in the
repository's top-level ``config/`` and ``poses/``; a wheel (or ``pip install --target``) carries
them as the package data of :data:`PACKAGES`, found with :mod:`importlib.resources` wherever
the package is installed. A clone or an editable install reads the directories themselves.
This module is the one place that knows where they are."""

from __future__ import annotations

import importlib.resources
from pathlib import Path

from controller.errors import InputError

# each kind of shipped file and the package (pyproject.toml/setup.py: package data) it ships as
PACKAGES = {"config": "controller.config.robots", "poses": "controller.config.poses"}
SOURCE_TREE = Path(__file__).resolve().parents[2]  # holds controller/ (this: controller/config/)


def _installed(kind: str) -> list[Path]:
    """The ``kind`` files of an installed wheel's package data (none in a clone)."""
    try:
        root = importlib.resources.files(PACKAGES[kind])
    except ModuleNotFoundError:  # a clone or an editable install: no such package
        return []
    # a package on the file system (a zipped install has no paths to hand to the loaders)
    return [p for p in root.iterdir() if isinstance(p, Path) and p.suffix == ".yaml"]


def shipped_files(kind: str) -> dict[str, Path]:
    """The shipped files of ``kind`` (``config`` or ``poses``) by name (the file's stem),
    calibration tables included (``breaststroke.calibration``)."""
    files = _installed(kind)
    if not files and (SOURCE_TREE / "pyproject.toml").is_file():  # a clone, an editable install
        files = list((SOURCE_TREE / kind).glob("*.yaml"))
    return {p.stem: p for p in files}


def shipped_dir(kind: str) -> Path | None:
    """The directory the shipped ``kind`` files are in; None if none is found."""
    files = shipped_files(kind)
    return next(iter(files.values())).parent if files else None


def shipped(kind: str) -> list[str]:
    """Names of the shipped files of ``kind`` (``config`` or ``poses``)."""
    return sorted(name for name in shipped_files(kind) if ".calibration" not in name)


def is_name(text: str) -> bool:
    """A bare name (``tankbot``) rather than a path."""
    return "/" not in text and "\\" not in text and not text.endswith((".yaml", ".yml"))


def find(kind: str, text: str, key: str) -> Path:
    """The file that ``text`` names: a shipped ``kind/<text>.yaml`` for a bare name, else the
    path as given; InputError naming ``key`` for an unknown name."""
    if not is_name(text):
        return Path(text)
    path = shipped_files(kind).get(text)
    if path is not None and path.is_file():
        return path
    known = ", ".join(shipped(kind)) or "none found"
    raise InputError("argument", key, f"no shipped {kind} file named {text!r} (known: {known})")
