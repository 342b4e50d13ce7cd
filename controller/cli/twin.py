"""``dynswim twin export``: write the twin's MJCF so MuJoCo's own viewer can open it."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from controller.cli.common import add_config_options, config_from_args
from controller.errors import InputError


def add_parser(verbs: Any) -> None:
    """Register ``twin export``."""
    p = verbs.add_parser("twin", help="the MuJoCo twin")
    sub = p.add_subparsers(dest="twin_verb", required=True, parser_class=type(p))
    ex = sub.add_parser("export", help="write the generated MJCF")
    add_config_options(ex)
    ex.add_argument("--out", type=Path, default=None, help="MJCF file to write (default stdout)")
    ex.set_defaults(run=run_export)


def run_export(args: argparse.Namespace) -> int:
    """Write the MJCF of ``--robot`` (with ``--set``) to ``--out`` or stdout."""
    from twin.mjcf import build_mjcf  # lazy: the twin's deps stay off the bridge's path

    xml = build_mjcf(config_from_args(args))
    if args.out is None:
        sys.stdout.write(xml + "\n")
        return 0
    try:
        args.out.write_text(xml + "\n", encoding="utf-8")
    except OSError as exc:
        raise InputError(str(args.out), "--out", f"cannot write ({exc.strerror})") from None
    print(f"wrote {args.out}")
    return 0
