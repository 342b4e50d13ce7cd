"""A command that needs an optional extra says so before anything runs: one line naming what
to install, exit 2, no run directory, telemetry or output file. A module of a plain install's
missing extra is hidden here as Python itself would report it (``sys.modules[name] = None``:
``find_spec`` returns None and ``import`` fails)."""

from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from controller import extras
from controller.cli.main import main
from controller.records.reader import Run
from tests.helpers import ROOT

TANKBOT = ["--robot", str(ROOT / "config" / "tankbot.yaml"),
           "--poses", str(ROOT / "poses" / "tankbot_breaststroke.yaml")]  # fmt: skip


def hide(monkeypatch: pytest.MonkeyPatch, *modules: str) -> None:
    """Make ``modules`` look uninstalled for the rest of the test."""
    for name in modules:
        monkeypatch.setitem(sys.modules, name, None)


def refused(capsys: pytest.CaptureFixture[str], code: int, option: str, extra: str) -> str:
    """Assert the one-line refusal (exit 2) that names ``option`` and ``extra``'s install."""
    out = capsys.readouterr()
    lines = out.err.splitlines()
    assert code == 2, out.err
    assert len(lines) == 1, out.err
    assert lines[0].startswith(f"dynswim: argument: {option}: needs "), lines[0]
    assert lines[0].endswith(f"pip install 'dynswim[{extra}]'"), lines[0]
    return lines[0]


def nothing_written(where: Path) -> None:
    assert sorted(p.name for p in where.iterdir()) == ["in"], list(where.iterdir())


@pytest.fixture
def cwd(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty working directory (so a default ``runs/`` would show), with ``in/`` for
    inputs that already exist."""
    (tmp_path / "in").mkdir()
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize(
    ("option", "extra", "module", "file"),
    [
        ("--video", "video", "imageio_ffmpeg", "v.mp4"),
        ("--video", "video", "PIL", "v.mp4"),
        ("--rerun", "rerun", "rerun", "r.rrd"),
    ],
)
def test_swim_with_a_view_whose_extra_is_missing_runs_nothing(
    option: str, extra: str, module: str, file: str, cwd: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    """It ran the whole swim and then died (rc 1, status ok) on the render."""
    hide(monkeypatch, module)
    argv = ["swim", *TANKBOT, "--seconds", "0.2", option, str(cwd / file), "--out", "run"]
    line = refused(capsys, main(argv), option, extra)
    assert extras.DISTRIBUTION.get(module, module) in line
    nothing_written(cwd)


@pytest.mark.parametrize(
    ("argv", "option", "extra", "module"),
    [
        (["render", "in"], "render", "video", "imageio_ffmpeg"),
        (["render", "in", "--still", "0"], "--still", "video", "PIL"),
        (["render", "in", "--rerun", "in/r.rrd"], "--rerun", "rerun", "rerun"),
        (["plot", "in"], "plot", "plots", "matplotlib"),
        (["compare", "in", "in"], "compare", "plots", "matplotlib"),
        (["sweep", "fluid.viscosity", "--values", "0.1,0.2", *TANKBOT, "--no-progress"],
         "sweep", "sweep", "matplotlib"),
        (["sweep", "fluid.viscosity", "--values", "0.1,0.2", *TANKBOT], "sweep", "sweep", "rich"),
        (["sweep", "fluid.viscosity", "--values", "0.1", *TANKBOT, "--cluster", "tcp://x:1"],
         "--cluster", "sweep", "distributed"),
        (["figure", "fig7", "--points", "2"], "figure", "sweep", "matplotlib"),
        (["steer", "find", "yaw+", *TANKBOT], "steer find", "steer", "cma"),
        (["steer", "calibrate", *TANKBOT, "--out", "cal"], "steer calibrate", "steer",
         "matplotlib"),
    ],
)  # fmt: skip
def test_a_verb_whose_extra_is_missing_says_what_to_install_and_writes_nothing(
    argv: list[str], option: str, extra: str, module: str, cwd: Path,
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    hide(monkeypatch, module)
    refused(capsys, main(argv), option, extra)
    nothing_written(cwd)
    assert list((cwd / "in").iterdir()) == []


def test_run_telemetry_without_pandas_names_the_notebook_extra(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    hide(monkeypatch, "pandas")
    run = Run(Path("r"), "box", (), {"t": np.zeros(2)}, {}, {})
    with pytest.raises(ImportError, match=re.escape("pip install 'dynswim[notebook]'")):
        _ = run.telemetry


def test_missing_reports_what_cannot_be_imported() -> None:
    assert extras.missing(["json", "dynswim_no_such_module", "os"]) == ["dynswim_no_such_module"]


def test_every_extras_module_comes_with_that_extra_in_pyproject() -> None:
    """The table the checks use matches pyproject.toml's optional dependencies."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    declared = project["optional-dependencies"]
    for extra, modules in extras.EXTRAS.items():
        names = {re.split(r"[<>=!~\[; ]", r, maxsplit=1)[0].lower() for r in declared[extra]}
        for module in modules:
            assert extras.DISTRIBUTION.get(module, module).lower() in names, (extra, module)
