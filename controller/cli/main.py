"""``dynswim`` entry point: parses the verb, turns bad input into one line and exit code 2."""

from __future__ import annotations

import argparse
import contextlib
import errno
import os
import sys
from collections.abc import Sequence

from controller.app import signals
from controller.app.signals import interrupts_as_keyboard_interrupt
from controller.cli.parsing import EPILOG, EXIT_BAD_INPUT, Parser, add_talk_options, as_flags
from controller.errors import InputError
from controller.records import messages as talk

EXIT_INTERRUPTED = 130


def build_parser() -> argparse.ArgumentParser:
    """The full ``dynswim`` parser with every verb."""
    # the verbs (and their numpy, MuJoCo, SDK...) are imported here, after main() has set the
    # signal handlers: a Ctrl-C or SIGTERM during the imports is an interrupt, not a traceback
    from controller.cli import (
        bus,
        compare,
        completion,
        figure,
        mockbus,
        plot,
        poses,
        render,
        steer,
        sweep,
        swim,
        teleop,
        tracker,
        twin,
        view,
    )

    parser = Parser(prog="dynswim", description="Make a robot swim the breaststroke: a pose "
                    "control graph, PD servos and steering, on a MuJoCo drag twin, a mock "
                    "servo bus or a Dynamixel tank robot.", epilog=EPILOG)  # fmt: skip
    parser.add_argument("--version", action="version", version=version_line())
    add_talk_options(parser, top=True)
    verbs = parser.add_subparsers(dest="verb", required=True, parser_class=Parser,
                                  metavar="COMMAND")  # fmt: skip
    swim.add_parser(verbs)
    twin.add_parser(verbs)
    mockbus.add_parser(verbs)
    bus.add_parser(verbs)
    poses.add_parser(verbs)
    steer.add_parser(verbs)
    teleop.add_parser(verbs)
    plot.add_parser(verbs)
    compare.add_parser(verbs)
    figure.add_parser(verbs)
    tracker.add_parser(verbs)
    render.add_parser(verbs)
    sweep.add_parser(verbs)
    view.add_parser(verbs)
    completion.add_parser(verbs)
    completion.set_parser_factory(verbs, build_parser)
    _name_sub_verbs(parser)
    return parser


def _name_sub_verbs(parser: argparse.ArgumentParser) -> None:
    """Give every nested sub-command group a metavar listing its verbs, so a missing one is
    reported as ``{export}`` rather than an internal name like ``twin_verb``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                for inner in sub._actions:
                    if isinstance(inner, argparse._SubParsersAction) and inner.metavar is None:
                        inner.metavar = "{" + ",".join(inner.choices) + "}"
                _name_sub_verbs(sub)


def _join_negative_values(argv: Sequence[str]) -> list[str]:
    """``--target -3,0,0`` as ``--target=-3,0,0``: argparse would take a value that starts
    with a minus sign and is not a plain number for an option."""
    out: list[str] = []
    items = list(argv)
    i = 0
    while i < len(items):
        a = items[i]
        nxt = items[i + 1] if i + 1 < len(items) else ""
        if (
            a in ("--target",)
            and len(nxt) > 1
            and nxt[0] == "-"
            and (nxt[1].isdigit() or nxt[1] == ".")
        ):
            out.append(f"{a}={nxt}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def version_line() -> str:
    """``dynswim X (mujoco Y, numpy Z, python W)``."""
    from importlib.metadata import PackageNotFoundError, version

    def v(name: str) -> str:
        try:
            return version(name)
        except PackageNotFoundError:
            return "not installed"

    py = ".".join(str(x) for x in sys.version_info[:3])
    return f"dynswim {v('dynswim')} (mujoco {v('mujoco')}, numpy {v('numpy')}, python {py})"


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``dynswim``; return the process exit code (2 bad input, 130 interrupted). Bare
    ``dynswim`` prints the help."""
    with interrupts_as_keyboard_interrupt():
        try:
            parser = build_parser()
            if not (sys.argv[1:] if argv is None else list(argv)):
                parser.print_help()
                return 0
            args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else argv))
            args.command_line = ["dynswim", *(sys.argv[1:] if argv is None else argv)]
            talk.setup(args.verbose, args.quiet or bool(getattr(args, "json", False)))
            if signals.pending:  # a signal whose exception an import swallowed
                raise KeyboardInterrupt
            code: int = args.run(args)
        except OSError as exc:
            if exc.errno not in OUTPUT_LOST:
                raise
            return _output_lost(exc)
        except InputError as exc:
            sys.stderr.write(f"dynswim: {as_flags(exc)}\n")  # request fields as flags
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            sys.stderr.write("dynswim: interrupted\n")
            return EXIT_INTERRUPTED
        except ImportError:
            if not signals.pending:  # an extension's init turns our interrupt into this
                raise
            sys.stderr.write("dynswim: interrupted\n")
            return EXIT_INTERRUPTED
    return _flushed(code)


# errors of a write that cannot go on (a full disk or quota, a closed pipe behind stdout)
OUTPUT_LOST = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EPIPE})


def _flushed(code: int) -> int:
    """``code``, or 1 if what was printed could not all be written (a full disk behind a
    redirection: the output was cut short and said nothing)."""
    try:
        sys.stdout.flush()
    except OSError as exc:
        return _output_lost(exc)
    return code


def _output_lost(exc: OSError) -> int:
    """Say on stderr that the output is incomplete; exit 1 (stdout is not written again)."""
    with contextlib.suppress(OSError):
        sys.stderr.write(f"dynswim: cannot write the output: {exc.strerror or exc}\n")
    with contextlib.suppress(OSError):  # nothing more to write there at exit
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - stays open until exit
    return 1


if __name__ == "__main__":
    sys.exit(main())
