"""What a swim is asked to do, as plain data: :class:`SwimRequest` (and its fault options).

The CLI parses argv into one, sweeps and figures derive one per point, ``controller.api``
builds one from keywords; :class:`controller.app.session.SwimSession` runs it. Errors about
a request name its fields (``seconds``, ``faults.drop``) with :data:`REQUEST` as the source;
a problem text marks field names in backticks, which the CLI turns into its flags.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from controller.errors import InputError

REQUEST = "swim request"  # the source named by an InputError about a request's field
DEFAULT_SECONDS = 200 / 30.0  # s: 200 frames at 30 fps, the CLI's default run


@dataclass(frozen=True)
class FaultOptions:
    """Faults to inject on the mock backend's virtual bus: reply ``drop`` and ``corrupt``
    probabilities (0..1), an extra reply delay (ms), scheduled faults ``KIND:ID[@S]``, the
    random ``seed``, and when they begin (``faults_from``: ``arm`` or ``start``)."""

    drop: float = 0.0
    corrupt: float = 0.0
    delay_ms: float = 0.0
    fault: tuple[str, ...] = ()
    seed: int = 0
    faults_from: str = "arm"

    def any(self) -> bool:
        """True if these options inject anything (the seed and start alone do not)."""
        return bool(self.drop or self.corrupt or self.delay_ms or self.fault)

    def first_given(self) -> str:
        """The field name (``faults.drop`` ...) of the first option that injects a fault."""
        for name in ("drop", "corrupt", "delay_ms", "fault"):
            if getattr(self, name):
                return f"faults.{name}"
        return "faults"


@dataclass(frozen=True)
class SwimRequest:
    """One swim: what robot and stroke, on which backend, for how long, steered how, and
    where its run directory goes.

    ``robot``/``poses``: a shipped name or a YAML file (``poses`` None: the robot's own
    stroke). ``seconds``: run time (s). ``overrides``: ``KEY=VALUE`` config overrides by
    dotted path. ``trusted_flow_modules``: installed modules a ``fluid.flow.function`` may
    import (a config alone may name only a file: the function runs with our rights).
    Steering: at most one of ``turn`` (``PRIM=K`` items, open loop),
    ``target`` (``"X,Y,Z"`` m) and ``waypoints`` (a course file); ``calibration`` the
    rate-vs-k table. ``out``: the run directory (None: a new one under ``runs_dir``).
    ``video``/``rerun``: files made from the run directory afterwards, at ``fps`` frames
    per second of run time. ``command_line``: what the summary records as the command.
    """

    robot: str | Path = "humanoid"
    poses: str | Path | None = None
    backend: str = "twin"
    seconds: float = DEFAULT_SECONDS
    overrides: tuple[str, ...] = ()
    trusted_flow_modules: tuple[str, ...] = ()
    port: str | None = None
    turn: tuple[str, ...] = ()
    target: str | None = None
    waypoints: Path | None = None
    calibration: Path | None = None
    pose_source: str | None = None
    viewer: bool = False
    faults: FaultOptions = field(default_factory=FaultOptions)
    video: Path | None = None
    video_size: str = "640x480"
    camera: str = "follow"
    rerun: Path | None = None
    fps: float = 30.0
    out: Path | None = None
    runs_dir: Path = Path("runs")
    command_line: tuple[str, ...] = ()

    def replace(self, **changes: Any) -> SwimRequest:
        """A copy with ``changes`` (field names; an unknown one is an InputError)."""
        known = {f.name for f in dataclasses.fields(self)}
        for name in changes:
            if name not in known:
                known_text = ", ".join(sorted(known))
                raise InputError(REQUEST, name, f"unknown field (known: {known_text})")
        return dataclasses.replace(self, **changes)

    def absolute(self) -> SwimRequest:
        """A copy whose file paths are absolute (a sweep's worker may run elsewhere);
        shipped names stay names."""
        changes: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, Path):
                changes[f.name] = value.resolve()
        return dataclasses.replace(self, **changes)


def request_fields() -> tuple[str, ...]:
    """The field names of :class:`SwimRequest`, in order."""
    return tuple(f.name for f in dataclasses.fields(SwimRequest))
