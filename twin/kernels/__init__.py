"""The twin's numba-compiled kernels, and the one place their compiled code is cached.

Every kernel is declared with :func:`kernel` (never a bare ``numba.njit``), so all of them
share one on-disk cache: ``<root>/dynswim-kernels-<hash>``, where ``<root>`` is
``$NUMBA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/dynswim/numba`` (by default
``~/.cache/dynswim/numba``), and ``<hash>`` is a digest of the source of every module in this
package. Numba's own cache notices an edit only to the file that defines a function, not to
the jitted functions it calls in other files (``stepper.run_steps`` compiles the fluid,
momentum and energy kernels into itself), so after an edit to a callee it would keep running
the old code; a directory per source digest makes any edit here start from a fresh cache.
``make clean`` removes ``<root>/dynswim-kernels-*``. Nothing is written beside the sources
or in the working directory.

Keep every jitted function, and every constant a kernel reads (numba freezes module globals
into the compiled code), in this package: the digest covers only its files.
"""

from __future__ import annotations

import hashlib
import logging
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
from numba.core import config

from twin import user_cache_dir

CACHE_PREFIX = "dynswim-kernels-"
_SOURCES = Path(__file__).resolve().parent

numba_config: Any = config  # numba's settings module (untyped)


def cache_root() -> Path:
    """Where numba's caches go: ``$NUMBA_CACHE_DIR``, else dynswim's user cache ``numba/``."""
    given = os.environ.get("NUMBA_CACHE_DIR")
    return Path(given) if given else user_cache_dir() / "numba"


def source_digest(sources: Path = _SOURCES) -> str:
    """Hex digest (16 digits) of the name and bytes of every ``*.py`` file in ``sources``."""
    h = hashlib.sha256()
    for path in sorted(sources.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """The kernels' cache directory for the sources as they are now (see the module doc)."""
    return cache_root() / f"{CACHE_PREFIX}{source_digest()}"


_CACHE_DIR = str(cache_dir())  # once per process: the sources a process compiles are fixed


def _save_or_skip(dispatcher: Any) -> None:
    """A compiled kernel that cannot be saved to the cache (a full disk, a file-size limit,
    a read-only home) runs all the same, compiled again next time: numba would raise the
    OSError out of the first call, mid-run."""
    cache = getattr(dispatcher, "_cache", None)  # numba's Dispatcher keeps it here
    save = getattr(cache, "save_overload", None)
    if cache is None or save is None:
        return

    def save_overload(sig: Any, data: Any) -> None:
        try:
            save(sig, data)
        except OSError as exc:
            logging.getLogger("dynswim").debug("kernel cache not written (%s)", exc)

    cache.save_overload = save_overload


def kernel(*, fastmath: bool = False) -> Callable[[Callable[..., Any]], Any]:
    """``numba.njit(cache=True, nogil=True)``, cached in :func:`cache_dir`.

    Numba fixes a function's cache directory when it is decorated, from its config's
    ``CACHE_DIR``; that is set to ours for the decoration only, so other numba users in the
    process keep theirs."""

    def decorate(fn: Callable[..., Any]) -> Any:
        before = numba_config.CACHE_DIR
        numba_config.CACHE_DIR = _CACHE_DIR
        try:
            out = numba.njit(cache=True, nogil=True, fastmath=fastmath)(fn)
        finally:
            numba_config.CACHE_DIR = before
        _save_or_skip(out)
        return out

    return decorate
