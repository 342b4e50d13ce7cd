"""Fault-injection options for the virtual servo bus (``mockbus`` and ``swim --backend mock``),
parsed into :class:`controller.app.request.FaultOptions`."""

from __future__ import annotations

import argparse

from controller.app.faults import FAULT_KINDS, FAULTS_FROM
from controller.app.request import FaultOptions
from controller.errors import InputError


def add_fault_options(p: argparse.ArgumentParser) -> None:
    """``--drop``, ``--corrupt``, ``--delay-ms``, repeatable ``--fault KIND:ID[@SECONDS]``."""
    g = p.add_argument_group("fault injection (virtual bus)")
    g.add_argument("--drop", type=float, default=0.0, help="probability a reply is lost")
    g.add_argument("--corrupt", type=float, default=0.0, help="probability a reply is damaged")
    g.add_argument("--delay-ms", type=float, default=0.0, help="extra delay before each reply")
    g.add_argument(
        "--fault",
        action="append",
        default=[],
        metavar="KIND:ID[@S]",
        help=f"{'|'.join(FAULT_KINDS)} of servo ID, at S seconds of bus time (repeatable)",
    )
    g.add_argument(
        "--seed", type=int, default=None, help="random seed of drop/corrupt (default: 0)"
    )


def add_faults_from_option(p: argparse.ArgumentParser) -> None:
    """``--faults-from``: when a swim's injected faults begin (the mock backend)."""
    p.add_argument(
        "--faults-from",
        choices=FAULTS_FROM,
        default=None,
        help="arm (default): faults begin once torque is on, @S counted from the stroke's "
        "start (after the lead-in); start: from the first byte of start-up, @S from then",
    )


def fault_options(args: argparse.Namespace) -> FaultOptions:
    """The fault options as plain data (checked where they are used); ``--seed`` and
    ``--faults-from`` given to a backend without a virtual bus are InputError, even at
    their default values (the core sees only values, not whether they were given)."""
    backend = getattr(args, "backend", "mock")  # mockbus: the virtual bus itself
    faults_from = getattr(args, "faults_from", None)
    if backend != "mock":
        for flag, value in (("--seed", args.seed), ("--faults-from", faults_from)):
            if value is not None:
                raise InputError("argument", flag, f"applies to --backend mock only (the "
                                 f"virtual bus's faults), not {backend}")  # fmt: skip
    return FaultOptions(args.drop, args.corrupt, args.delay_ms, tuple(args.fault),
                        0 if args.seed is None else args.seed, faults_from or "arm")  # fmt: skip
