"""The optional extras a command needs, checked before it runs.

A plain install (``pip install dynswim``) has the core only. A command that needs an extra
(``swim --video``, ``plot``, ``sweep``, ...) checks for it first, with
:func:`importlib.util.find_spec` (nothing is imported), and refuses with one line naming what
to install, exit 2, before any run directory or telemetry exists: not at the end of a run.
"""

from __future__ import annotations

from collections.abc import Sequence
from importlib.util import find_spec

from controller.errors import InputError

# what each extra of pyproject.toml brings, as the modules the code imports
EXTRAS: dict[str, tuple[str, ...]] = {
    "plots": ("matplotlib",),
    "video": ("imageio_ffmpeg", "PIL", "rich"),
    "rerun": ("rerun",),
    "sweep": ("rich", "matplotlib", "dask", "distributed"),
    "steer": ("cma", "matplotlib"),
    "notebook": ("pandas",),
}
# a module's distribution where the names differ (what pip would install on its own)
DISTRIBUTION = {"imageio_ffmpeg": "imageio-ffmpeg", "PIL": "pillow", "rerun": "rerun-sdk"}


def missing(modules: Sequence[str]) -> list[str]:
    """The top-level ``modules`` that cannot be imported here (none is imported)."""
    out = []
    for name in modules:
        try:
            found = find_spec(name) is not None
        except (ImportError, ValueError):  # a broken install, or a module without a spec
            found = False
        if not found:
            out.append(name)
    return out


def install_hint(extra: str) -> str:
    """The command that installs ``extra``."""
    return f"pip install 'dynswim[{extra}]'"


def require(extra: str, asked_by: str, modules: Sequence[str] | None = None) -> None:
    """InputError (one line, exit 2) if a module of ``extra`` (or just ``modules`` of it) is
    missing, naming the distributions and the install command; ``asked_by`` is the option
    or verb that needs them (``--video``, ``plot``)."""
    gone = missing(EXTRAS[extra] if modules is None else modules)
    if gone:
        names = ", ".join(DISTRIBUTION.get(m, m) for m in gone)
        raise InputError("argument", asked_by, f"needs {names}: {install_hint(extra)}")
