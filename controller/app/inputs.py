"""A run's input files resolved and loaded: the robot config (with overrides and zero
offsets) and the pose file, found by shipped name or path."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from controller.config.assets import find, is_name
from controller.config.schema import Config, load_config
from controller.errors import InputError
from controller.records.messages import log


@dataclass(frozen=True)
class Inputs:
    """The robot file and the pose file as paths, and the validated config."""

    robot: Path
    poses: Path | None
    config: Config


def load_inputs(
    robot: str | Path,
    poses: str | Path | None,
    overrides: tuple[str, ...],
    zero: bool = True,
    with_poses: bool = True,
    trusted: tuple[str, ...] = (),
) -> Inputs:
    """Load the config ``robot`` names with ``overrides`` (``zero``: and its zero-offset
    file); resolve ``poses`` (None: the config's own ``stroke``) unless not ``with_poses``.
    InputError names the field (``robot``, ``poses``) or the config key. ``trusted``: the
    installed modules a flow function may import (see SwimRequest.trusted_flow_modules)."""
    robot_path = find("config", str(robot), "robot")
    config = load_config(robot_path, tuple(overrides), zero=zero, trusted_flow_modules=trusted)
    poses_path: Path | None = None
    if with_poses:
        if poses is not None:
            poses_path = find("poses", str(poses), "poses")
        elif config.stroke is None:
            raise InputError(str(robot_path), "stroke", "names no default stroke: give `poses`")
        elif is_name(config.stroke):
            poses_path = find("poses", config.stroke, "stroke")
        else:
            poses_path = robot_path.parent / config.stroke
    log.debug("config %s%s; stroke %s", robot_path, "".join(f", --set {o}" for o in overrides),
              poses_path or "-")  # fmt: skip
    return Inputs(robot_path, poses_path, config)
