"""Test-session setup: MuJoCo's OpenGL backend must be chosen before ``mujoco`` is imported
(the video tests render in-process); EGL renders without a display."""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")


@pytest.fixture(autouse=True, scope="session")
def _own_config_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """A shipped robot's zero-offset file lives in the user's config dir: keep the
    developer's own (a calibrated lab robot) out of the tests, subprocesses included."""
    mp = pytest.MonkeyPatch()
    mp.setenv("XDG_CONFIG_HOME", str(tmp_path_factory.mktemp("xdg-config")))
    yield
    mp.undo()
