"""One kernel cache, never stale: an edit to a kernel, or to a kernel it calls in another
file (numba's own cache misses that one), recompiles it in the next process.

A copy of ``twin/__init__.py`` and ``twin/kernels/__init__.py`` with two small kernels
(``caller`` calls ``callee``) runs in fresh interpreters with the copy first on the path.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

CALLEE = """from twin.kernels import kernel


@kernel()
def scale(x):
    return {factor} * x
"""

CALLER = """from twin.kernels import kernel
from twin.kernels.callee import scale


@kernel()
def run(x):
    return scale(x) + {offset}
"""

PROBE = """
import json
from twin import kernels
from twin.kernels.caller import run
value = run(1.0)
print(json.dumps({"value": value, "hits": sum(run.stats.cache_hits.values()),
                  "cache": str(kernels.cache_dir())}))
"""


def _copy(tmp: Path, factor: float, offset: float) -> None:
    pkg = tmp / "twin" / "kernels"
    pkg.mkdir(parents=True, exist_ok=True)
    shutil.copy(ROOT / "twin" / "__init__.py", tmp / "twin" / "__init__.py")
    shutil.copy(ROOT / "twin" / "kernels" / "__init__.py", pkg / "__init__.py")
    (pkg / "callee.py").write_text(CALLEE.format(factor=factor))
    (pkg / "caller.py").write_text(CALLER.format(offset=offset))


def _run(tmp: Path, cache: Path) -> dict[str, object]:
    # no bytecode: the test's edits keep the file's size and can land within the second
    # that Python's bytecode check resolves, so a kept .pyc would run the old source
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "PYTHONPATH": str(tmp),
           "PYTHONDONTWRITEBYTECODE": "1"}  # fmt: skip
    env.pop("PYTHONPYCACHEPREFIX", None)
    out = subprocess.run(
        [sys.executable, "-c", PROBE], cwd=tmp, env=env, capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    result: dict[str, object] = json.loads(out.stdout)
    return result


def test_an_edit_to_a_kernel_or_to_its_callee_in_another_file_recompiles(
    tmp_path: Path,
) -> None:
    src, cache = tmp_path / "src", tmp_path / "cache"
    _copy(src, factor=2.0, offset=0.5)
    first = _run(src, cache)
    assert first["value"] == 2.5 and first["hits"] == 0
    again = _run(src, cache)
    assert again["value"] == 2.5 and again["hits"] == 1  # the cache is really used
    _copy(src, factor=3.0, offset=0.5)  # only the callee's file changes
    edited = _run(src, cache)
    assert edited["value"] == 3.5
    _copy(src, factor=3.0, offset=1.5)  # the kernel's own file
    assert _run(src, cache)["value"] == 4.5
    where = Path(str(edited["cache"]))
    assert where.parent == cache and where.name.startswith("dynswim-kernels-")  # one location


def test_make_clean_clears_the_kernel_cache(tmp_path: Path) -> None:
    """``make clean`` removes the directories :func:`twin.kernels.cache_dir` makes (dry run:
    the real one would remove the test's own environment)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    dry = subprocess.run(["make", "-n", "clean"], cwd=ROOT, env=env, capture_output=True,
                         text=True, check=True).stdout  # fmt: skip
    assert f'rm -rf "{tmp_path}"/dynswim-kernels-*' in dry
    env.pop("NUMBA_CACHE_DIR")
    env["XDG_CACHE_HOME"] = str(tmp_path)
    dry = subprocess.run(["make", "-n", "clean"], cwd=ROOT, env=env, capture_output=True,
                         text=True, check=True).stdout  # fmt: skip
    assert f'"{tmp_path}/dynswim/numba"' in dry


def test_the_cache_root_respects_numba_cache_dir_then_xdg(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from twin import kernels

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    assert kernels.cache_root() == tmp_path / "numba"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert kernels.cache_root() == tmp_path / "xdg" / "dynswim" / "numba"
    assert kernels.cache_dir().parent == kernels.cache_root()
