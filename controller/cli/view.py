"""``dynswim view``: watch the twin swim live in MuJoCo's viewer (``swim --viewer``)."""

from __future__ import annotations

from typing import Any

from controller.cli import swim


def add_parser(verbs: Any) -> None:
    """Register ``view``: every ``swim`` option, the viewer on, ten minutes by default."""
    p = verbs.add_parser("view", help="watch the twin swim live in MuJoCo's viewer (drag, "
                         "control applied; needs a display); closing it ends the run")  # fmt: skip
    swim.add_swim_options(p)
    p.set_defaults(run=swim.run, viewer=True, default_seconds=600.0)
