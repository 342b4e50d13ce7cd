"""A servo robot's zero-offset file: what ``bus calibrate`` measured, applied on load.

``config/tankbot.yaml`` gets ``tankbot.zero.yaml`` beside it (a robot config elsewhere, given
by path, likewise). A shipped robot's config lives in the package (maybe read-only, shared by
every user of the install), so its file is the user's own:
``$XDG_CONFIG_HOME/dynswim/<stem>.zero.yaml`` (by default ``~/.config/dynswim``).

```yaml
robot: tankbot
date: '2026-12-14T03:20:11Z'          # UTC, when it was measured
joints:                              # hinge name: its servo id, the angle read in the zero pose
  shoulder_l_sweep: {id: 1, offset_deg: 2.373}
```

``offset_deg`` is the joint angle (deg) the servo read with the robot held in its zero pose,
before this file: loading the config sets each hinge's ``servo.zero_offset_deg`` to it (on top
of any ``zero_offset_ticks``), so that pose reads 0. Not the steering calibration
(``poses/<stroke>.calibration.yaml``), which is about turning rates.
"""

from __future__ import annotations

import datetime
import functools
import os
from pathlib import Path
from typing import Annotated

from pydantic import Field, StrictFloat, StrictInt

from controller.config.assets import shipped_dir
from controller.config.robot import MAX_ZERO_OFFSET_DEG, Frozen, Robot
from controller.config.yamlio import load_yaml, validate
from controller.errors import InputError

SUFFIX = ".zero.yaml"


class ZeroJoint(Frozen):
    """One hinge's servo and the angle it read in the zero pose."""

    # strict: `id: true`, `id: 12.0` or `offset_deg: '2.5'` is a mistake, not a number
    id: Annotated[StrictInt, Field(ge=0, le=252)]
    offset_deg: Annotated[StrictFloat, Field(ge=-MAX_ZERO_OFFSET_DEG, le=MAX_ZERO_OFFSET_DEG)]


class ZeroFile(Frozen):
    """The whole file."""

    robot: str
    date: str | datetime.datetime | datetime.date = ""  # unquoted, YAML reads a date or time
    joints: dict[str, ZeroJoint]


def user_dir() -> Path:
    """Where the zero files of shipped robots go: ``$XDG_CONFIG_HOME/dynswim``."""
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "dynswim"


def is_shipped(config_path: Path) -> bool:
    """``config_path`` is one of the robot configs that ship with dynswim."""
    try:
        here = config_path.resolve().parent
    except OSError:
        return False
    shipped = shipped_dir("config")
    return shipped is not None and here == shipped.resolve()


def zero_file_for(config_path: Path) -> Path:
    """The zero-offset file that belongs to the robot config at ``config_path``."""
    stem = config_path.name.removesuffix(".yaml").removesuffix(".yml")
    if is_shipped(config_path):
        return user_dir() / f"{stem}{SUFFIX}"
    return config_path.with_name(f"{stem}{SUFFIX}")


def zero_file_exists(path: Path) -> bool:
    """``path`` is there (False: no zero offsets measured); InputError for a symlink to
    nothing, which is a zero-offset file gone missing, not none."""
    if path.is_symlink() and not path.exists():
        raise InputError(str(path), "-", f"a symlink to {os.readlink(path)}, which does "
                         "not exist (remove it, or run `dynswim bus calibrate`)")  # fmt: skip
    return path.exists()


def load_zero_file(path: Path, robot: Robot) -> ZeroFile:
    """Read and check ``path`` against ``robot``: InputError naming the file and key for a
    bad file, another robot's, a joint the robot does not have or a servo id it does not
    give that joint."""
    zero = validate(ZeroFile, load_yaml(path), str(path))
    if zero.robot != robot.name:
        raise InputError(str(path), "robot", f"is {zero.robot!r}, the config's robot is "
                         f"{robot.name!r}")  # fmt: skip
    servos = {h.name: h.servo for h in robot.hinges}
    for name, j in zero.joints.items():
        if name not in servos:
            raise InputError(str(path), f"joints.{name}", f"{robot.name} has no hinge "
                             f"named {name!r}")  # fmt: skip
        servo = servos[name]
        if servo is None:
            raise InputError(str(path), f"joints.{name}", "that hinge has no servo")
        if servo.id != j.id:
            raise InputError(
                str(path),
                f"joints.{name}.id",
                f"was measured on id {j.id}, the config gives {name} id {servo.id} "
                "(run `dynswim bus calibrate` again)",
            )
    return zero


def apply_zero(robot: Robot, zero: ZeroFile, source: str = "zero file") -> Robot:
    """``robot`` with each listed hinge's ``servo.zero_offset_deg`` moved by its offset."""
    bodies = []
    for body in robot.bodies:
        joint = body.joint
        if joint is not None and any(h.name in zero.joints for h in joint.hinges):
            hinges = tuple(
                h.model_copy(update={"servo": h.servo.model_copy(update={
                    "zero_offset_deg": h.servo.zero_offset_deg + zero.joints[h.name].offset_deg
                })}) if h.servo is not None and h.name in zero.joints else h
                for h in joint.hinges
            )  # fmt: skip
            for h in hinges:
                if h.servo is not None and abs(h.servo.zero_offset_deg) > MAX_ZERO_OFFSET_DEG:
                    raise InputError(source, f"joints.{h.name}.offset_deg", "with the config's "
                                     f"zero_offset_deg it is {h.servo.zero_offset_deg:g} deg, "
                                     f"past ±{MAX_ZERO_OFFSET_DEG:g}")  # fmt: skip
            body = body.model_copy(update={"joint": joint.model_copy(update={"hinges": hinges})})
        bodies.append(body)
    out = robot.model_copy(update={"bodies": tuple(bodies)})
    for name, attr in vars(type(out)).items():  # cached properties copied from the old one
        if isinstance(attr, functools.cached_property):
            out.__dict__.pop(name, None)
    return out


def with_zero_file(robot: Robot, config_path: Path) -> tuple[Robot, Path | None]:
    """``robot`` (of the config at ``config_path``) with its zero-offset file applied, and
    that file (None: there is none). Takes the robot, not the run config, so that this module
    sits below the schema that loads it."""
    path = zero_file_for(config_path)
    if not zero_file_exists(path):
        return robot, None
    return apply_zero(robot, load_zero_file(path, robot), str(path)), path


def write_zero_file(path: Path, robot: str, offsets: dict[str, tuple[int, float]]) -> None:
    """Write ``offsets`` (hinge name: (servo id, angle read in the zero pose, deg)) for
    ``robot`` to ``path`` (its directory made if need be), dated now (UTC); atomically (a
    reader never sees half a file). OSError when it cannot be written."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    lines = [
        f"# dynswim bus calibrate: the angle each joint of {robot} read in its zero pose (deg);",
        "# applied whenever the robot config is loaded. Measure again after remounting a servo.",
        f"robot: {robot}",
        f"date: '{now}'",
        "joints:",
        *(
            f"  {name}: {{id: {i}, offset_deg: {round(deg, 3) + 0.0:.3f}}}"
            for name, (i, deg) in offsets.items()
        ),
    ]
    path.parent.mkdir(parents=True, exist_ok=True)  # the user's config dir: made only now
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
        os.replace(tmp, path)
    except OSError:
        tmp.unlink(missing_ok=True)
        raise
