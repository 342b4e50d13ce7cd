"""The robots and strokes that ship with dynswim, found by name or by path.

``--robot tankbot`` means ``config/tankbot.yaml`` of the installed package; a path (anything
with a ``/`` or ending in ``.yaml``) is used as given. The shipped files are looked for in the
source tree (a clone, an editable install) and in ``<prefix>/share/dynswim`` (a wheel)."""

from __future__ import annotations

import sys
from pathlib import Path

from controller.errors import InputError


def asset_dirs() -> list[Path]:
    """Where shipped ``config/`` and ``poses/`` live, first match wins."""
    here = (
        Path(__file__).resolve().parents[2]
    )  # the source tree holding controller/ (this file: controller/config/)
    return [d for d in (here, Path(sys.prefix) / "share" / "dynswim") if (d / "config").is_dir()]


def shipped(kind: str) -> list[str]:
    """Names of the shipped files of ``kind`` (``config`` or ``poses``)."""
    names: set[str] = set()
    for d in asset_dirs():
        names |= {p.stem for p in (d / kind).glob("*.yaml") if ".calibration" not in p.name}
    return sorted(names)


def is_name(text: str) -> bool:
    """A bare name (``tankbot``) rather than a path."""
    return "/" not in text and "\\" not in text and not text.endswith((".yaml", ".yml"))


def find(kind: str, text: str, key: str) -> Path:
    """The file that ``text`` names: a shipped ``kind/<text>.yaml`` for a bare name, else the
    path as given; InputError naming ``key`` for an unknown name."""
    if not is_name(text):
        return Path(text)
    for d in asset_dirs():
        path = d / kind / f"{text}.yaml"
        if path.is_file():
            return path
    known = ", ".join(shipped(kind)) or "none found"
    raise InputError("argument", key, f"no shipped {kind} file named {text!r} (known: {known})")
