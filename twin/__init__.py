"""MuJoCo drag twin: model builder, plant, per-face fluid drag, buoyancy, flow fields.

The compiled kernels (``twin.kernels``) cache their machine code in the user's cache
directory (see :mod:`twin.kernels`); dynswim writes nothing beside its sources or in the
working directory.
"""

import os
from pathlib import Path


def user_cache_dir() -> Path:
    """dynswim's cache directory: ``$XDG_CACHE_HOME/dynswim``, else ``~/.cache/dynswim``."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "dynswim"
