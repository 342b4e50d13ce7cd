"""dynswim from Python (notebooks, scripts): ``swim(...)`` runs the breaststroke and returns
its summary and telemetry; ``load_run(path)`` reads a run directory back in the same shape.

    from controller.api import swim
    r = swim(robot="humanoid", seconds=2, overrides={"fluid.model": "quadratic"})
    r.summary["forward_m"], r.telemetry["com_x"]   # a dict and a pandas DataFrame

Both the CLI and this module run :func:`controller.cli.swim.execute`.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import io
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from controller.errors import InputError
from controller.records.reader import Run, load_run

__all__ = ["Run", "load_run", "swim"]


def swim(
    robot: str = "humanoid",
    poses: str | None = None,
    backend: str = "twin",
    seconds: float | None = None,
    frames: int | None = None,
    overrides: Mapping[str, Any] | None = None,
    out: str | Path | None = None,
    options: Sequence[str] = (),
) -> Run:
    """Swim once and return the run (``.summary`` dict, ``.telemetry`` DataFrame, ``.path``).

    ``robot``/``poses``: a shipped name or a file; ``seconds`` (s) or ``frames`` (at 30 fps;
    default 200); ``overrides``: config keys by dotted path (``{"fluid.viscosity": 0.1}``);
    ``options``: any other ``dynswim swim`` arguments (``["--target", "4,2,0"]``). A run
    directory is written only when ``out`` is given (else the run is read back from a
    temporary one, which is then removed: ``.path`` no longer exists and the summary's
    ``run_dir`` is None). Bad input raises
    :class:`controller.errors.InputError`; a failed run returns with ``summary["status"]``
    ``failed`` and its ``reason``.
    """
    import yaml

    from controller.cli.main import build_parser
    from controller.cli.swim import execute

    argv = ["swim", "--robot", robot, "--backend", backend, "--json"]
    if poses is not None:
        argv += ["--poses", poses]
    if seconds is not None:
        argv += ["--seconds", repr(float(seconds))]
    if frames is not None:
        argv += ["--frames", str(int(frames))]
    for key, value in (overrides or {}).items():
        text = yaml.safe_dump(value, default_flow_style=True).strip()
        text = text.removesuffix("\n...").removesuffix("...").strip()
        argv += ["--set", f"{key}={text}"]
    argv += list(options)
    tmp = None if out is not None else Path(tempfile.mkdtemp(prefix="dynswim-"))
    run_dir = Path(out) if out is not None else tmp / "run"  # type: ignore[operator]
    argv += ["--out", str(run_dir)]
    try:
        args = _parse(build_parser(), argv)
        args.command_line = ["controller.api.swim", *argv]
        execute(args)
        run = load_run(run_dir)  # everything is read into memory here
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    if tmp is not None:  # the temporary directory is gone: there is no run directory
        run = dataclasses.replace(run, summary={**run.summary, "run_dir": None})
    return run


def _parse(parser: argparse.ArgumentParser, argv: list[str]) -> argparse.Namespace:
    """``parser.parse_args(argv)``, its one-line complaint raised as InputError (the CLI
    prints it and exits 2; a notebook gets an exception, not SystemExit)."""
    said = io.StringIO()
    try:
        with contextlib.redirect_stderr(said):
            return parser.parse_args(argv)
    except SystemExit:
        problem = said.getvalue().strip().removeprefix("dynswim: argument: ")
        raise InputError("swim()", "options", problem or "bad arguments") from None
