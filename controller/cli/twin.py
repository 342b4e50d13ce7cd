"""``dynswim twin export``: write the twin's MJCF so MuJoCo's own viewer can open it
(:mod:`twin.export`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from controller.cli.common import add_config_options, config_from_args
from controller.cli.parsing import Parser
from controller.errors import InputError


def add_parser(verbs: Any) -> None:
    """Register ``twin export``."""
    p = verbs.add_parser("twin", help="the MuJoCo twin")
    sub = p.add_subparsers(dest="twin_verb", required=True, parser_class=Parser)
    ex = sub.add_parser("export", help="write the generated MJCF")
    add_config_options(ex)
    ex.add_argument("--out", type=Path, default=None, help="MJCF file to write (default stdout)")
    ex.add_argument("--scene", type=Path, default=None, metavar="DIR",
                    help="write DIR/<robot>.xml and DIR/scene.xml (light, water, a tracking "
                    "camera) for `python -m mujoco.viewer --mjcf=DIR/scene.xml`")  # fmt: skip
    ex.add_argument("--force", action="store_true", help="overwrite existing files")
    ex.set_defaults(run=run_export)


def run_export(args: argparse.Namespace) -> int:
    """Write the MJCF of ``--robot`` (with ``--set``) to ``--out`` or stdout, or a scene."""
    # lazy: the twin's deps stay off the bridge's path
    from twin.export import check_out, export_scene, model_xml, write_whole

    if args.scene is not None:
        if args.out is not None:
            raise InputError("argument", "--scene", "give --out or --scene, not both")
        model, scene = export_scene(config_from_args(args), args.scene, args.force)
        print(f"wrote {model} and {scene}")
        return 0
    out: Path | None = args.out
    if out is not None:
        check_out(out, args.force)
    xml = model_xml(config_from_args(args), str(args.robot))
    if out is None:
        sys.stdout.write(xml + "\n")
        return 0
    write_whole(xml + "\n", out)
    print(f"wrote {out}")
    return 0
