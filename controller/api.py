"""dynswim from Python (notebooks, scripts): the same swim session the CLI runs.

    from controller.api import Swim, swim
    s = Swim(robot="humanoid", seconds=2, overrides={"fluid.model": "quadratic"}).run()
    s.summary["forward_m"], s.telemetry["com_x"]   # a dict and a pandas DataFrame
    r = swim(robot="tankbot", target=(2, 0.5, 0), seconds=20, out="runs/t1")  # the same, a Run

Keywords are the fields of :class:`controller.app.request.SwimRequest` (``target`` may also
be three numbers, ``overrides`` a mapping, ``faults`` a mapping, ``frames`` counts 30 fps
frames); bad input raises :class:`controller.errors.InputError`. ``load_run(path)`` reads
a run directory back in the same shape.
"""

from __future__ import annotations

import dataclasses
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from controller.app.request import FaultOptions, SwimRequest, request_fields
from controller.app.session import SwimSession
from controller.errors import InputError
from controller.records.reader import Run, load_run

__all__ = ["Run", "Swim", "SwimRequest", "load_run", "request", "swim"]

SOURCE = "controller.api"  # what InputErrors about keywords name, and the command line's head
FPS = 30.0  # frames per second of ``frames``
_PATHS = frozenset({"waypoints", "calibration", "video", "rerun", "out", "runs_dir"})
_TUPLES = frozenset({"turn", "overrides", "command_line"})


def request(**fields: Any) -> SwimRequest:
    """A :class:`SwimRequest` from keywords (see the module's docstring); InputError for an
    unknown keyword or a value of the wrong shape."""
    known = set(request_fields())
    values: dict[str, Any] = {}
    frames = fields.pop("frames", None)
    if frames is not None:
        if "seconds" in fields and fields["seconds"] is not None:
            raise InputError(SOURCE, "frames", "give seconds or frames, not both")
        if not isinstance(frames, int) or isinstance(frames, bool) or frames <= 0:
            raise InputError(SOURCE, "frames", f"{frames!r}: must be a positive whole number")
        values["seconds"] = frames / FPS
    for name, value in fields.items():
        if name not in known:
            raise InputError(SOURCE, name, "unknown keyword (known: frames, "
                             + ", ".join(sorted(known)) + ")")  # fmt: skip
        if value is None and name in ("seconds",):
            continue
        values[name] = _field(name, value)
    values.setdefault("command_line", (f"{SOURCE}.swim", *(f"{k}={v!r}" for k, v in
                                       fields.items())))  # fmt: skip
    return SwimRequest(**values)


def _field(name: str, value: Any) -> Any:
    """One keyword as the request field's type."""
    if name == "overrides":
        if isinstance(value, Mapping):
            return tuple(f"{k}={_yaml(v)}" for k, v in value.items())
        return _strings(name, value)
    if name == "target" and value is not None and not isinstance(value, str):
        try:
            x, y, z = (float(v) for v in value)
        except (TypeError, ValueError):
            raise InputError(SOURCE, name, f"{value!r}: expected X,Y,Z (m)") from None
        return f"{x!r},{y!r},{z!r}"
    if name == "faults" and isinstance(value, Mapping):
        try:
            given: dict[str, Any] = {k: tuple(v) if k == "fault" else v for k, v in value.items()}
            return FaultOptions(**given)
        except TypeError as exc:
            raise InputError(SOURCE, name, str(exc)) from None
    if name in _PATHS and value is not None:
        if not isinstance(value, str | Path):
            raise InputError(SOURCE, name, f"{value!r}: expected a path")
        return Path(value)
    if name in _TUPLES:
        return _strings(name, value)
    if name == "seconds":
        try:
            return float(value)
        except (TypeError, ValueError):
            raise InputError(SOURCE, name, f"{value!r}: expected a number of s") from None
    return value


def _strings(name: str, value: Any) -> tuple[str, ...]:
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise InputError(SOURCE, name, f"{value!r}: expected a list of strings")
    return tuple(str(v) for v in value)


def _yaml(value: Any) -> str:
    import yaml

    text = yaml.safe_dump(value, default_flow_style=True).strip()
    return text.removesuffix("\n...").removesuffix("...").strip()


class Swim:
    """One swim as a Python object: built from a :class:`SwimRequest` or keywords, run by
    :meth:`run` in the CLI's session. Afterwards :attr:`code` (0 ok, 1 failed or degraded:
    ``summary["status"]`` says which, 130 interrupted), :attr:`summary` (the summary.json
    object) and :attr:`telemetry` (a pandas DataFrame, needs ``dynswim[notebook]``). Without
    ``out`` the run directory is temporary: it is read into memory and removed
    (``summary["run_dir"]`` is then None), so nothing is written beside the caller."""

    def __init__(self, req: SwimRequest | None = None, **fields: Any) -> None:
        if req is not None and fields:
            raise InputError(SOURCE, "Swim", "give a SwimRequest or keywords, not both")
        self.request = req if req is not None else request(**fields)
        self.code: int | None = None
        self.result: Run | None = None

    def run(self) -> Swim:
        """Swim once (bad input raises InputError before anything runs); returns self."""
        req = self.request
        tmp = None if req.out is not None else Path(tempfile.mkdtemp(prefix="dynswim-"))
        if tmp is not None:  # a run without out writes nothing where the caller stands
            req = req.replace(out=tmp / "run", runs_dir=tmp)
        try:
            self.code = SwimSession(req).run()
            assert req.out is not None
            run = load_run(req.out)  # everything is read into memory here
        finally:
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)
        if tmp is not None:  # the temporary directory is gone: there is no run directory
            run = dataclasses.replace(run, summary={**run.summary, "run_dir": None})
        self.result = run
        return self

    def _run(self) -> Run:
        if self.result is None:
            raise RuntimeError("Swim.run() has not been called")
        return self.result

    @property
    def summary(self) -> dict[str, Any]:
        """The summary.json object of the run."""
        return dict(self._run().summary)

    @property
    def telemetry(self) -> Any:
        """The telemetry as a pandas DataFrame (one row per control tick)."""
        return self._run().telemetry

    @property
    def path(self) -> Path:
        """The run directory (removed after the run if no ``out`` was given)."""
        return self._run().path


def swim(**fields: Any) -> Run:
    """Swim once and return the run (``.summary`` dict, ``.telemetry`` DataFrame, ``.path``):
    ``Swim(**fields).run()``'s record. A failed run returns with ``summary["status"]``
    ``failed`` and its ``reason``."""
    return Swim(**fields).run()._run()
