"""Options shared by several verbs: the robot file and ``--set`` overrides."""

from __future__ import annotations

import argparse

from controller.config.assets import find, is_name
from controller.config.schema import Config, load_config
from controller.errors import InputError
from controller.records.messages import log

__all__ = [
    "BUS_ROBOT", "DEFAULT_ROBOT", "add_config_options", "add_poses_option", "config_from_args",
]  # fmt: skip

DEFAULT_ROBOT = "humanoid"
BUS_ROBOT = "tankbot"  # the default of verbs that need servos: the shipped robot with a bus


def add_config_options(p: argparse.ArgumentParser, robot: str = DEFAULT_ROBOT) -> None:
    """``--robot NAME|FILE`` (default ``robot``) and repeatable ``--set KEY=VALUE``."""
    p.add_argument("--robot", default=robot, metavar="NAME|FILE",
                   help="a shipped robot (humanoid, tankbot) or a config YAML file "
                   "(default: %(default)s)")  # fmt: skip
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config key by dotted path, e.g. fluid.viscosity=0.1 (repeatable)",
    )
    p.add_argument("--trust-flow-module", action="append", default=[], metavar="MODULE",
                   help="let fluid.flow.function import this installed module: its code runs "
                   "with dynswim's rights (a config alone may name only a .py file; "
                   "repeatable)")  # fmt: skip


def add_poses_option(p: argparse.ArgumentParser, what: str = "pose control graph") -> None:
    """``--poses NAME|FILE``, by default the robot config's own ``stroke``."""
    p.add_argument("--poses", default=None, metavar="NAME|FILE",
                   help=f"{what}: a shipped stroke (breaststroke, tankbot_breaststroke) or a "
                   "YAML file (default: the robot's own stroke)")  # fmt: skip


def config_from_args(args: argparse.Namespace, zero: bool = True) -> Config:
    """Load the config that ``--robot`` and ``--set`` describe (``zero``: with the robot's
    zero-offset file); resolve ``--robot`` (and ``--poses``, when the verb has it: by
    default the config's ``stroke``) to paths."""
    args.robot = find("config", str(args.robot), "--robot")
    trusted = tuple(getattr(args, "trust_flow_module", ()))
    config = load_config(args.robot, tuple(args.overrides), zero=zero, trusted_flow_modules=trusted)
    if hasattr(args, "poses"):
        if args.poses is not None:
            args.poses = find("poses", str(args.poses), "--poses")
        elif config.stroke is None:
            raise InputError(str(args.robot), "stroke", "names no default stroke: give --poses")
        elif is_name(config.stroke):
            args.poses = find("poses", config.stroke, "stroke")
        else:
            args.poses = args.robot.parent / config.stroke
    log.debug("config %s%s; stroke %s", args.robot,
              "".join(f", --set {o}" for o in args.overrides),
              getattr(args, "poses", None) or "-")  # fmt: skip
    return config
