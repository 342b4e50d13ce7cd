"""``dynswim completion bash|zsh``: print a shell completion script for every verb and option.

Made by ``shtab`` from the same parser that ``dynswim`` runs, so it never lags the options.
Enable it with ``eval "$(dynswim completion bash)"`` in ``~/.bashrc`` (zsh: write
``dynswim completion zsh`` to a file named ``_dynswim`` in a directory of ``$fpath``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import Any

from controller.errors import InputError

SHELLS = ("bash", "zsh")


def add_parser(verbs: Any) -> None:
    """Register ``completion``."""
    p = verbs.add_parser("completion", help="print a shell completion script (bash, zsh)")
    p.add_argument("shell", choices=SHELLS, help="the shell to complete in")
    p.set_defaults(run=run)


def set_parser_factory(verbs: Any, build_parser: Callable[[], argparse.ArgumentParser]) -> None:
    """Tell ``completion`` how to build the whole parser (``main`` passes its own
    ``build_parser``: this module does not import ``main``, which imports it)."""
    verbs.choices["completion"].set_defaults(build_parser=build_parser)


def run(args: argparse.Namespace) -> int:
    """Print the script on stdout."""
    try:
        import shtab
    except ImportError:  # a core dependency; an install without it is broken
        raise InputError("argument", "completion", "needs the shtab package: pip install "
                         "shtab") from None  # fmt: skip
    sys.stdout.write(shtab.complete(args.build_parser(), shell=args.shell))
    return 0
