"""``steer calibrate`` as an experiment: each rotation primitive's turn rate against its
scale k in the twin, the table the trajectory layer steers by, and its plot."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import get_args

import numpy as np

from controller.app.inputs import Inputs, load_inputs
from controller.app.request import REQUEST, SwimRequest
from controller.config.schema import FluidModel
from controller.config.yamlio import load_yaml
from controller.errors import InputError
from controller.experiments.turns import TurnMeasure, TwinTurns, own_rate
from controller.records.messages import log
from controller.records.writer import new_run_dir, write_yaml
from controller.steering.course import calibration_path
from controller.steering.primitives import AXES, PRIMITIVES
from controller.stroke.pose_graph import PoseGraph, load_pose_graph

CALIBRATION_KS = (0.0, 0.5, 1.0, 1.5, 2.0)


def calibrate(
    turns: TwinTurns, graph: PoseGraph, seconds: float, ks: tuple[float, ...] = CALIBRATION_KS
) -> dict[str, list[TurnMeasure]]:
    """Measure every primitive the graph has at each k (k = 0 is run once and shared)."""
    base = turns.measure(graph, np.zeros(len(PRIMITIVES)), seconds)
    out: dict[str, list[TurnMeasure]] = {}
    for j, prim in enumerate(PRIMITIVES):
        if prim not in graph.turns:
            continue
        row = []
        for k in ks:
            if k == 0:
                row.append(base)
                continue
            kv = np.zeros(len(PRIMITIVES))
            kv[j] = k
            row.append(turns.measure(graph, kv, seconds))
        out[prim] = row
    return out


def calibration_fluid(request: SwimRequest) -> tuple[SwimRequest, Inputs, str]:
    """The request and inputs to measure in, and a note saying why when the fluid is not
    the robot file's: without a ``fluid.model`` override, the fluid the pose file's saved
    calibration was made in (the table the trajectory layer steers by, re-measured in its
    own fluid). The humanoid's turns were found in water; under its file's Stokes law (the
    paper's) it swims at 0.08 m/s, the base stroke pitches nose-down at 5 deg/s and the
    faster roll variants spin a shoulder past sim.max_speed, so a Stokes table cannot meet
    the rate rule."""
    inputs = load_inputs(request.robot, request.poses, request.overrides,
                         trusted=request.trusted_flow_modules)  # fmt: skip
    if any(o.split("=", 1)[0].strip() == "fluid.model" for o in request.overrides):
        return request, inputs, ""
    assert inputs.poses is not None
    path = calibration_path(inputs.poses)
    if not path.is_file():
        return request, inputs, ""
    try:
        fluid = load_yaml(path).get("fluid_model")
    except InputError:
        return request, inputs, ""  # a broken table: measure in the file's fluid (write mends it)
    config = inputs.config
    if fluid not in get_args(FluidModel) or fluid == config.fluid.model:
        return request, inputs, ""
    request = request.replace(overrides=(*request.overrides, f"fluid.model={fluid}"))
    note = (f"{fluid}, as {path} records (the robot file says {config.fluid.model}; "
            f"--set fluid.model={config.fluid.model} measures in that)")  # fmt: skip
    log.info("measuring in fluid %s", note)
    inputs = load_inputs(request.robot, request.poses, request.overrides,
                         trusted=request.trusted_flow_modules)  # fmt: skip
    return request, inputs, note


def default_seconds(request: SwimRequest | None, graph: PoseGraph, cycles: float) -> float:
    """The run time per point (s): the request's, else ``cycles`` stroke cycles."""
    if request is None:
        return cycles * graph.cycle_period + 1e-6
    if not (math.isfinite(request.seconds) and request.seconds > 0):
        raise InputError(REQUEST, "seconds", "must be a positive number")
    return float(request.seconds)


@dataclass(frozen=True)
class CalibrationRun:
    """What ``calibrate`` measured: per primitive its measures at each k, the own-axis rate
    table (``[[k, deg/s], ...]``), the points that failed, the config's robot and fluid,
    why the fluid differs from the robot file's (or ''), where the plot went and where the
    table was saved (None: not saved)."""

    table: dict[str, list[TurnMeasure]]
    rates: dict[str, list[list[float]]]
    failed: list[str]
    fluid_note: str
    plot: Path
    saved: Path | None


def run_calibration(request: SwimRequest, seconds_given: bool, write: bool) -> CalibrationRun:
    """Measure every primitive of the request's pose file at each k in the twin, plot the
    rates into ``calibration.png`` in the request's ``out`` directory (default: a new run
    directory under ``runs_dir``) and, with ``write`` and no failed point, save the table
    beside the pose file. ``seconds_given``: the request's ``seconds`` is the run time per
    point (else 5 stroke cycles)."""
    request, inputs, fluid_note = calibration_fluid(request)
    config, poses = inputs.config, inputs.poses
    assert poses is not None
    graph = load_pose_graph(poses, config.robot, config.variation.stroke_time_scale)
    if not graph.turns:
        raise InputError(str(poses), "turns", "the pose file has no turning variants")
    seconds = default_seconds(request if seconds_given else None, graph, 5.0)
    out = request.out
    if out is not None and out.exists() and not out.is_dir():
        raise InputError(str(out), "out", "is a file, not a directory")
    table = calibrate(TwinTurns(config, str(inputs.robot)), graph, seconds)
    rates = {p: [[k, round(own_rate(p, m.rates), 4)] for k, m in zip(CALIBRATION_KS, row,
             strict=True)] for p, row in table.items()}  # fmt: skip
    failed = [f"{p} k={k:g}" for p, row in table.items()
              for k, m in zip(CALIBRATION_KS, row, strict=True) if m.status != "ok"]  # fmt: skip
    if out is None:
        out = new_run_dir(request.runs_dir, "steer-calibrate")
    out.mkdir(parents=True, exist_ok=True)
    plot = out / "calibration.png"
    plot_calibration(table, plot, f"{config.robot.name}, fluid {config.fluid.model}")
    saved = None
    if write and not failed:
        saved = calibration_path(poses)
        write_yaml(saved, {
            "robot": config.robot.name,
            "fluid_model": config.fluid.model,
            "measured_with": " ".join(f"--set {o}" for o in request.overrides) or "the config",
            "seconds_per_point": round(seconds, 4),
            "ks": list(CALIBRATION_KS),
            "rates": {p: [r for _, r in row] for p, row in rates.items()},
            "speeds": {p: [round(m.speed, 4) for m in row] for p, row in table.items()},
        })  # fmt: skip
    return CalibrationRun(table, rates, failed, fluid_note, plot, saved)


def calibration_lines(done: CalibrationRun) -> list[str]:
    """The steering table as text: each primitive at each k, its own turn rate and the
    three body rates (deg/s) and the speed (m/s), failed runs flagged; then the fluid note,
    the plot and the saved table."""
    lines = [f"{'primitive':10} {'k':>4} {'own deg/s':>10} {'roll':>8} {'pitch':>8} "
             f"{'yaw':>8} {'speed m/s':>10}"]  # fmt: skip
    for p, row in done.table.items():
        for k, m in zip(CALIBRATION_KS, row, strict=True):
            r = m.rates
            flag = "" if m.status == "ok" else " FAILED"
            lines.append(f"{p:10} {k:4.1f} {own_rate(p, r):10.2f} {r[0]:8.2f} {r[1]:8.2f} "
                         f"{r[2]:8.2f} {m.speed:10.3f}{flag}")  # fmt: skip
    if done.fluid_note:
        lines.append(f"fluid       {done.fluid_note}")
    lines.append(f"plot        {done.plot}")
    if done.saved is not None:
        lines.append(f"saved       {done.saved}")
    return lines


def plot_calibration(table: dict[str, list[TurnMeasure]], path: Path, title: str) -> None:
    """calibration.png: for each primitive, its own rate and the cross-coupling into the
    other two axes against k."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, layout="constrained")
    for ax, prim in zip(axes.T.ravel(), PRIMITIVES, strict=True):
        row = table.get(prim)
        ax.set_title(prim)
        ax.axhline(0.0, color="0.8", lw=0.8)
        if row is None:
            ax.text(0.5, 0.5, "not in the pose file", ha="center", transform=ax.transAxes)
            continue
        rates = np.array([m.rates for m in row])
        sign = 1.0 if prim.endswith("+") else -1.0
        for i, axis in enumerate(AXES):
            own = axis == prim[:-1]
            ax.plot(CALIBRATION_KS, sign * rates[:, i] if own else rates[:, i],
                    "o-" if own else ".--", lw=2 if own else 1,
                    label=f"{axis} (own, signed)" if own else axis)  # fmt: skip
        ax.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("k")
    for ax in axes[:, 0]:
        ax.set_ylabel("deg/s")
    fig.suptitle(f"Rotation primitives: mean body rates, {title}")
    fig.savefig(path, dpi=90)
    plt.close(fig)
