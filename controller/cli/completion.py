"""``dynswim completion bash|zsh``: print a shell completion script for every verb and option.

Made by ``shtab`` from the same parser that ``dynswim`` runs, so it never lags the options.
Enable it with ``eval "$(dynswim completion bash)"`` in ``~/.bashrc`` (zsh: write
``dynswim completion zsh`` to a file named ``_dynswim`` in a directory of ``$fpath``).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from controller.errors import InputError

SHELLS = ("bash", "zsh")


def add_parser(verbs: Any) -> None:
    """Register ``completion``."""
    p = verbs.add_parser("completion", help="print a shell completion script (bash, zsh)")
    p.add_argument("shell", choices=SHELLS, help="the shell to complete in")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Print the script on stdout."""
    try:
        import shtab
    except ImportError:  # a core dependency; an install without it is broken
        raise InputError("argument", "completion", "needs the shtab package: pip install "
                         "shtab") from None  # fmt: skip
    from controller.cli.main import build_parser

    sys.stdout.write(shtab.complete(build_parser(), shell=args.shell))
    return 0
