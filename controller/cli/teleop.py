"""``dynswim teleop``: steer the swimmer by keys (the paper's hotkeys), on any backend."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from controller.cli import swim
from controller.cli.bounds import check_distance
from controller.config.schema import Steering
from controller.errors import InputError
from controller.steering.teleop import (
    KeySource,
    ScriptedKeys,
    TeleopPilot,
    TerminalKeys,
    ViewerKeys,
    parse_keys,
)
from controller.steering.trajectory import Calibration

HELP_KEYS = ("arrows or W/A/S/D move the target up/left/down/right, Q/E roll left/right, "
             "X quits (torque off; closing the viewer too); a nudge relaxes back over "
             "steering.relax_s")  # fmt: skip


def add_parser(verbs: Any) -> None:
    """Register ``teleop``."""
    p = verbs.add_parser("teleop", help="steer by keys: " + HELP_KEYS)
    swim.add_swim_options(p)
    p.add_argument("--keys", default=None, metavar="SCRIPT",
                   help="scripted presses instead of the terminal: 'T:KEY' taps and "
                   "'T1-T2:KEY' held keys (s of run time), KEY one of left, right, up, down, "
                   "roll-left, roll-right, quit")  # fmt: skip
    p.add_argument("--lead", type=float, default=3.0,
                   help="how far ahead the target rides (m, default 3)")  # fmt: skip
    p.add_argument("--step", type=float, default=1.0,
                   help="how far one press moves it (m, default 1)")  # fmt: skip
    p.add_argument("--no-status", action="store_true", help="no live status line")
    p.set_defaults(run=run, default_seconds=300.0)  # without --seconds or --frames


def run(args: argparse.Namespace) -> int:
    """Swim under key control until the time is up or the quit key; then torque off."""
    check_distance("--lead", args.lead)
    check_distance("--step", args.step)
    if args.viewer and args.keys is not None:
        raise InputError("argument", "--viewer", "takes its keys from the window: no --keys")
    keys: KeySource
    if args.viewer:
        keys = ViewerKeys()
    elif args.keys is not None:
        keys = ScriptedKeys(parse_keys(args.keys))
    else:
        keys = TerminalKeys()
    interactive = args.keys is None
    status = None
    shown = []
    if not args.no_status and not args.json:

        def status(line: str) -> None:
            sys.stderr.write("\r" + line[:260] + "\x1b[K")
            sys.stderr.flush()
            shown.append(True)

        if interactive:
            sys.stderr.write(f"dynswim teleop: {HELP_KEYS}\n")

    def make(calibration: Calibration, steering: Steering, window_s: float) -> TeleopPilot:
        return TeleopPilot(keys, calibration, steering, window_s, args.lead, args.step,
                           pace=interactive and args.backend == "twin", status=status)  # fmt: skip

    try:
        code, summary = swim.execute(args, make)
    finally:
        keys.close()
        if shown:
            sys.stderr.write("\n")  # end the status line
    if summary:  # else the record could not be written: said on stderr
        swim.report(args, summary)
    return code
