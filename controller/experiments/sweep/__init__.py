"""Parameter sweeps: many swims of the twin over config values, run in parallel on local
worker processes or on a Dask distributed cluster.

A sweep is a base :class:`~controller.app.request.SwimRequest` plus a grid of axes (a config
key by dotted path and its values); every point of the grid is one run, one override per
axis, written to its own run directory under the sweep directory. :mod:`.grid` makes the
axes, :mod:`.runner` runs the points, :mod:`.outputs` writes the files. Python callers (the
figure commands, notebooks) use :func:`run_sweep`; the ``dynswim sweep`` verb is a thin
layer over it.
"""

from controller.experiments.sweep.grid import (
    SWEEP,
    Axis,
    Scale,
    format_value,
    grid_points,
    linear,
    logarithmic,
    parse_axis,
    parse_values,
)
from controller.experiments.sweep.outputs import CSV_METRICS, METRICS, sweep_object, write_outputs
from controller.experiments.sweep.runner import (
    NOT_RUN,
    PointResult,
    SweepInterrupted,
    check_sweep,
    run_point,
    run_sweep,
)

__all__ = [
    "CSV_METRICS", "METRICS", "NOT_RUN", "SWEEP", "Axis", "PointResult", "Scale",
    "SweepInterrupted", "check_sweep", "format_value", "grid_points", "linear", "logarithmic",
    "parse_axis", "parse_values", "run_point", "run_sweep", "sweep_object", "write_outputs",
]  # fmt: skip
