"""Test-session setup: MuJoCo's OpenGL backend must be chosen before ``mujoco`` is imported
(the video tests render in-process); EGL renders without a display.

Under pytest-xdist (``make pytest`` runs ``-n``) each worker compiles into a numba cache of
its own, a copy of the shared one: numba writes a kernel's index and data as two files, and
two workers (or their subprocesses) saving different signatures of one kernel at once can
leave an index naming the other's data. The controller process first brings the shared
cache up to date (one short swim), so the copies start warm. Tests that share expensive
runs stay on one worker (:data:`SHARED_RUNS`)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

REPO = Path(__file__).resolve().parent.parent


def _shared_numba_cache() -> Path:
    """Where the project's numba cache is (``twin.user_cache_dir``'s, or NUMBA_CACHE_DIR),
    found without importing ``twin`` (which would fix numba's cache dir in this process)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "dynswim" / "numba"


_WORKER = os.environ.get("PYTEST_XDIST_WORKER")
_WORKER_CACHE: Path | None = None
if _WORKER is not None:  # before anything imports numba: its cache dir is read at import
    _WORKER_CACHE = Path(tempfile.mkdtemp(prefix=f"dynswim-numba-{_WORKER}-"))
    shared = _shared_numba_cache()
    if shared.is_dir():
        shutil.copytree(shared, _WORKER_CACHE, dirs_exist_ok=True)
    os.environ["NUMBA_CACHE_DIR"] = str(_WORKER_CACHE)  # subprocesses of its tests too


def pytest_configure(config: pytest.Config) -> None:
    """In the xdist controller, before the workers start: compile (or check) the kernels
    into the shared cache once, with a short swim of each backend-free robot."""
    if hasattr(config, "workerinput") or not config.getoption("numprocesses", None):
        return
    strokes = {"humanoid": "breaststroke", "tankbot": "tankbot_breaststroke"}
    with tempfile.TemporaryDirectory(prefix="dynswim-warm-") as out:
        for robot, stroke in strokes.items():
            argv = ["swim", "--robot", str(REPO / "config" / f"{robot}.yaml"), "--poses",
                    str(REPO / "poses" / f"{stroke}.yaml"), "--seconds", "0.05", "--out",
                    str(Path(out) / robot), "--json"]  # fmt: skip
            subprocess.run([sys.executable, "-m", "controller.cli.main", *argv], cwd=REPO,
                           capture_output=True, check=False, timeout=600)  # fmt: skip


# modules whose tests share module-scoped runs or cached results (the plots' and videos' runs,
# the sweep's serial grid, the twin's converged references and default runs): each runs on
# one xdist worker (``--dist loadgroup``), so they are computed once, not once a worker
SHARED_RUNS = ("test_plots.py", "test_video.py", "test_sweep.py", "test_twin_accuracy.py")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Put the tests of each :data:`SHARED_RUNS` module in one xdist group."""
    for item in items:
        name = item.path.name
        if name in SHARED_RUNS:
            item.add_marker(pytest.mark.xdist_group(name.removesuffix(".py")))


def pytest_unconfigure(config: pytest.Config) -> None:
    """A worker's own cache goes with it."""
    if _WORKER_CACHE is not None:
        shutil.rmtree(_WORKER_CACHE, ignore_errors=True)


@pytest.fixture(autouse=True, scope="session")
def _own_config_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """A shipped robot's zero-offset file lives in the user's config dir: keep the
    developer's own (a calibrated lab robot) out of the tests, subprocesses included."""
    mp = pytest.MonkeyPatch()
    mp.setenv("XDG_CONFIG_HOME", str(tmp_path_factory.mktemp("xdg-config")))
    yield
    mp.undo()


@pytest.fixture(autouse=True)
def _dynswim_logging_as_it_was() -> Iterator[None]:
    """Each test starts with the ``dynswim`` logger as the test session found it: a test
    that ran ``main`` leaves its console handler behind (the CLI's logging set-up), and the
    next test's warnings would reach its stderr through it (or a closed one)."""
    import logging

    log = logging.getLogger("dynswim")
    handlers, level, propagate = list(log.handlers), log.level, log.propagate
    yield
    for handler in [h for h in log.handlers if h not in handlers]:
        log.removeHandler(handler)
    log.setLevel(level)
    log.propagate = propagate
