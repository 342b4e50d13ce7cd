"""The CLI's parser class, help format and shared flags: a leaf module every verb may import
(``main`` imports the verbs, so they must not import ``main``)."""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Mapping
from typing import Any, NoReturn

from controller.app.request import REQUEST
from controller.errors import InputError

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130  # Ctrl-C or SIGTERM (128 + SIGINT)


EPILOG = """\
exit codes: 0 ok, 1 the run failed or was degraded (summary.json says why), 2 bad input (one
line naming the file or argument and the key; nothing run or written), 130 interrupted
(Ctrl-C, SIGTERM).
A swim writes a run directory (runs/<UTC time>-<backend>/ or --out): config.yaml, poses.yaml,
telemetry.csv and summary.json; --json prints the summary alone on stdout.
"""


class Formatter(argparse.RawDescriptionHelpFormatter):
    """Help that shows each option's default (unless its text already says it, or there is
    none to show) and keeps the epilog's lines."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        # by identity: 0 and 0.0 == False, yet a default of 0 is worth showing
        unset = default is None or default is False or default is argparse.SUPPRESS
        quiet = unset or default == [] or "default" in text
        if quiet or not action.option_strings:
            return text
        return text + " (default: %(default)s)"


class Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line naming the argument, exit code 2."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", Formatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        """Print ``dynswim: argument: <problem>`` and exit 2."""
        message = message.removeprefix("argument ")  # argparse's own "argument --x: ..."
        sys.stderr.write(f"dynswim: argument: {message}\n")
        raise SystemExit(EXIT_BAD_INPUT)


def add_talk_options(p: argparse.ArgumentParser, top: bool = False) -> None:
    """``-q`` (warnings only) and ``-v`` (debug too), before or after the verb."""
    quiet_default: Any = False if top else argparse.SUPPRESS
    verbose_default: Any = 0 if top else argparse.SUPPRESS
    p.add_argument("-q", "--quiet", action="store_true", default=quiet_default,
                   help="say nothing but warnings and errors on stderr")  # fmt: skip
    p.add_argument("-v", "--verbose", action="count", default=verbose_default,
                   help="say more (debug messages)")  # fmt: skip


# the CLI's flag for each request field and option name the core's errors use
FIELD_FLAGS = {
    "robot": "--robot", "poses": "--poses", "backend": "--backend", "seconds": "--seconds",
    "overrides": "--set", "port": "--port", "turn": "--turn", "target": "--target",
    "waypoints": "--waypoints", "calibration": "--calibration", "pose_source": "--pose-source",
    "viewer": "--viewer", "video": "--video", "video_size": "--video-size",
    "camera": "--camera", "rerun": "--rerun", "fps": "--fps", "out": "--out",
    "faults.drop": "--drop", "faults.corrupt": "--corrupt", "faults.delay_ms": "--delay-ms",
    "faults.fault": "--fault", "faults.seed": "--seed", "faults.faults_from": "--faults-from",
    "points": "--points", "scale": "--scale", "workers": "--workers", "cluster": "--cluster",
    "axes": "--sweep", "start": "START", "stop": "STOP", "baud": "--baud",
    "mount_error": "--mount-error", "only": "--only", "factory_new": "--factory-new",
    "plant": "--plant", "id": "--id", "joint": "--joint", "yes": "--yes",
    "duration": "--duration", "still": "--still", "scene": "--scene", "force": "--force",
    "speed": "--speed", "host": "--host", "trusted_flow_modules": "--trust-flow-module",
}  # fmt: skip
# the sources of errors about fields: a swim request, a sweep's grid (experiments.sweep.grid
# SWEEP; not imported: this leaf module stays light), the CLI's own arguments
FIELD_SOURCES = (REQUEST, "sweep", "argument")
# the file-valued fields, whose errors name the file as the source (no config file has a
# top-level key of these names, so the key is always the field)
FILE_FIELDS = frozenset({"out", "video", "rerun", "calibration", "waypoints", "scene", "port"})
_MARKED = re.compile(r"`([a-z_.]+)`")


def as_flags(exc: InputError, extra: Mapping[str, str] | None = None) -> InputError:
    """``exc`` with the request fields it names (its key, and the backticked names in its
    problem) spelled as the CLI's flags; ``extra`` overrides :data:`FIELD_FLAGS`."""
    flags = {**FIELD_FLAGS, **(extra or {})}
    source, key = exc.source, exc.key
    if source in FIELD_SOURCES and key in flags:
        source, key = "argument", flags[key]
    elif key in FILE_FIELDS and key in flags:
        key = flags[key]
    problem = _MARKED.sub(lambda m: flags.get(m[1], m[1]), exc.problem)
    return InputError(source, key, problem)
