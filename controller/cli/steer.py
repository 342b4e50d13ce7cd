"""``dynswim steer``: measure the rotation primitives in the twin (``calibrate``) and search
for new turning variants there (``find``); the experiments are in
:mod:`controller.experiments.calibrate` and :mod:`controller.experiments.find_variant`."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from controller import extras
from controller.app.request import SwimRequest
from controller.cli.common import add_config_options, add_poses_option
from controller.experiments.calibrate import calibration_lines, run_calibration
from controller.experiments.find_variant import find_variant, yaml_block
from controller.experiments.turns import TurnMeasure
from controller.steering.primitives import PRIMITIVES


def add_parser(verbs: Any) -> None:
    """Register ``steer calibrate`` and ``steer find``."""
    p = verbs.add_parser("steer", help="measure or find the turning variants in the twin")
    sub = p.add_subparsers(dest="steer_verb", required=True, metavar="{calibrate,find}")
    c = sub.add_parser("calibrate", help="steering table: each primitive's turn rate, k = 0..2")
    add_config_options(c)
    add_poses_option(c, "pose file with turns")
    c.add_argument("--seconds", type=float, default=None,
                   help="run time per point (s; default 5 stroke cycles)")  # fmt: skip
    c.add_argument("--out", type=Path, default=None,
                   help="where calibration.png goes (default: a new run directory under "
                   "runs/)")  # fmt: skip
    c.add_argument("--write", action="store_true",
                   help="save the table beside the pose file (POSES.calibration.yaml)")  # fmt: skip
    c.add_argument("--json", action="store_true", help="print only the JSON rates")
    c.set_defaults(run=run_calibrate)
    f = sub.add_parser("find", help="search the twin for a turning variant (CMA-ES)")
    add_config_options(f)
    f.add_argument("primitive", choices=[*PRIMITIVES, "trim"],
                   help="the primitive to find, or trim: a symmetric change of the base "
                   "stroke that makes it swim straight and level")  # fmt: skip
    add_poses_option(f, "the base stroke")
    f.add_argument("--evals", type=int, default=200, help="runs to spend (default 200)")
    f.add_argument("--seed", type=int, default=1)
    f.add_argument("--seconds", type=float, default=None,
                   help="run time per evaluation (s; default 4 stroke cycles)")  # fmt: skip
    f.set_defaults(run=run_find)


def _request(args: argparse.Namespace, out: Path | None = None) -> SwimRequest:
    request = SwimRequest(robot=str(args.robot), poses=args.poses,
                          overrides=tuple(args.overrides), out=out,
                          trusted_flow_modules=tuple(args.trust_flow_module))  # fmt: skip
    return request if args.seconds is None else request.replace(seconds=args.seconds)


def run_calibrate(args: argparse.Namespace) -> int:
    """Measure, print the table (or JSON), save calibration.png (and the table)."""
    extras.require("steer", "steer calibrate", ("matplotlib",))  # calibration.png
    done = run_calibration(_request(args, args.out), args.seconds is not None, args.write)
    if args.json:
        sys.stdout.write(json.dumps(done.rates) + "\n")
    else:
        for line in calibration_lines(done):
            print(line)
    if done.failed:
        sys.stderr.write(f"dynswim: steer calibrate: runs failed at {', '.join(done.failed)}\n")
        return 1
    return 0


def run_find(args: argparse.Namespace) -> int:
    """CMA-ES over per-joint offsets and stroke-amplitude changes; prints the best variant
    as a pose-file ``turns:`` entry (or, for trim, the trimmed states)."""
    extras.require("steer", "steer find", ("cma",))

    def report(evals: int, score: float, r: TurnMeasure) -> None:
        sys.stderr.write(f"{evals} evals: best {score:.2f}, rates (roll, pitch, yaw) "
                         f"{np.round(r.rates, 2)} deg/s, {r.speed:.3f} m/s\n")  # fmt: skip

    prim = args.primitive
    found = find_variant(_request(args), prim, args.evals, args.seed, args.seconds is not None,
                         report)  # fmt: skip
    base, best = found.base, found.best
    print(f"# steer find {prim}: {args.evals} runs of {found.seconds:.2f} s; base stroke "
          f"{np.round(base.rates, 2)} deg/s at {base.speed:.3f} m/s, this one "
          f"{np.round(best.rates, 2)} deg/s at {best.speed:.3f} m/s")  # fmt: skip
    print(yaml_block(found.graph, found.matrix, prim if prim != "trim" else None))
    return 0
