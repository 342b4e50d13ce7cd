"""``dynswim steer``: measure the rotation primitives in the twin (``calibrate``) and search
for new turning variants there (``find``)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, get_args

import numpy as np

from controller import extras
from controller.cli.common import add_config_options, add_poses_option, config_from_args
from controller.config.schema import Config, FluidModel, load_config
from controller.config.yamlio import load_yaml
from controller.errors import InputError
from controller.interfaces import F64, BodyPose
from controller.records.messages import log
from controller.records.writer import TelemetryWriter, write_yaml
from controller.steering.course import calibration_path
from controller.steering.pilot import FixedTurn
from controller.steering.primitives import AXES, PRIMITIVES
from controller.steering.rotation import RotationLayer
from controller.steering.turn_rates import mean_body_rates
from controller.stroke.loop import run_loop, telemetry_columns
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraph, PoseGraphRunner, load_pose_graph

if TYPE_CHECKING:
    from twin.plant import TwinHardware

CALIBRATION_KS = (0.0, 0.5, 1.0, 1.5, 2.0)


@dataclass(frozen=True)
class TurnMeasure:
    """What one fixed-k run did over its whole stroke cycles after the first: mean body
    rates (deg/s about body x, y, z: roll, pitch, yaw) and COM speed (m/s)."""

    status: str
    rates: F64
    speed: float
    velocity: F64 = field(default_factory=lambda: np.full(3, math.nan))  # mean COM velocity, m/s


class _Recorder(FixedTurn):
    """A fixed turn that keeps every pose it is shown."""

    def __init__(self, k: F64) -> None:
        super().__init__(k)
        self.t: list[float] = []
        self.quat: list[F64] = []
        self.com: list[F64] = []

    def update(self, pose: BodyPose, t: float) -> F64:
        self.t.append(t)
        self.quat.append(pose.quat.copy())
        self.com.append(pose.com.copy())
        return self.k


class TwinTurns:
    """Runs a pose graph with fixed k_j on one twin (built once) and measures the turn."""

    def __init__(self, config: Config, source: str) -> None:
        from controller.app.backends import command_mode
        from twin.plant import TwinHardware

        self.config = config
        self.twin: TwinHardware = TwinHardware(config, source)
        self.gains = PDGains.from_robot(config.robot)
        self.mode = command_mode(config)

    def measure(self, graph: PoseGraph, k: F64, seconds: float) -> TurnMeasure:
        """Swim ``seconds`` (s) from the stroke's first pose holding ``k``; the mean rates
        are taken over whole cycles from the second cycle start to the last one (NaN if the
        run failed)."""
        if seconds < 2.0 * graph.cycle_period:
            raise InputError("argument", "--seconds", "too short: needs two stroke cycles")
        hw = self.twin
        hw.open()
        try:
            hw.set_pose(graph.matrix[graph.initial])
            hw.arm()
            rotation = RotationLayer.from_graph(graph, self.gains.lower, self.gains.upper)
            rec = _Recorder(np.asarray(k, dtype=float))
            runner = PoseGraphRunner(graph)
            telemetry = TelemetryWriter(None, telemetry_columns(hw.joints, []))
            result = run_loop(hw, runner, self.gains, seconds, telemetry, hw, (), self.mode,
                              0.0, (rotation, rec))  # fmt: skip
            telemetry.close()
        finally:
            hw.close()
        t, quat, com = np.array(rec.t), np.array(rec.quat), np.array(rec.com)
        starts = runner.cycle_starts
        if result.status != "ok" or len(starts) < 3:
            return TurnMeasure(result.status, np.full(3, math.nan), math.nan)
        t0, t1 = starts[1], starts[-1]
        sel = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
        span = float(t[sel][-1] - t[sel][0])
        velocity = (com[sel][-1] - com[sel][0]) / span
        speed = float(np.linalg.norm(velocity))
        return TurnMeasure(result.status, mean_body_rates(t, quat, t0, t1), speed, velocity)


def own_rate(prim: str, rates: F64) -> float:
    """The rate (deg/s) about the primitive's own axis, positive in its own direction."""
    axis, sign = AXES.index(prim[:-1]), 1.0 if prim.endswith("+") else -1.0
    return sign * float(rates[axis])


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


def add_parser(verbs: Any) -> None:
    """Register ``steer calibrate`` and ``steer find``."""
    p = verbs.add_parser("steer", help="measure or find the turning variants in the twin")
    sub = p.add_subparsers(dest="steer_verb", required=True, metavar="{calibrate,find}")
    c = sub.add_parser("calibrate", help="steering table: each primitive's turn rate, k = 0..2")
    add_config_options(c)
    add_poses_option(c, "pose file with turns")
    c.add_argument("--seconds", type=float, default=None,
                   help="run time per point (s; default 5 stroke cycles)")  # fmt: skip
    c.add_argument("--out", type=Path, default=Path("."), help="where calibration.png goes")
    c.add_argument("--write", action="store_true",
                   help="save the table beside the pose file (POSES.calibration.yaml)")  # fmt: skip
    c.add_argument("--json", action="store_true", help="print only the JSON rates")
    c.set_defaults(run=run_calibrate)
    f = sub.add_parser("find", help="search the twin for a turning variant (CMA-ES)")
    add_config_options(f)
    f.add_argument("primitive", choices=[*PRIMITIVES, "trim"],
                   help="the primitive to find, or trim: a symmetric change of the base "
                   "stroke that makes it swim straight and level")  # fmt: skip
    add_poses_option(f, "the base stroke")
    f.add_argument("--evals", type=int, default=200, help="runs to spend (default 200)")
    f.add_argument("--seed", type=int, default=1)
    f.add_argument("--seconds", type=float, default=None,
                   help="run time per evaluation (s; default 4 stroke cycles)")  # fmt: skip
    f.set_defaults(run=run_find)


def _seconds(args: argparse.Namespace, graph: PoseGraph) -> float:
    if args.seconds is None:
        return 5.0 * graph.cycle_period + 1e-6
    if not (math.isfinite(args.seconds) and args.seconds > 0):
        raise InputError("argument", "--seconds", "must be a positive number")
    return float(args.seconds)


def _calibration_fluid(args: argparse.Namespace, config: Config) -> tuple[Config, str]:
    """The config to measure in, and a note saying why when it is not the robot file's:
    without ``--set fluid.model=...``, the fluid the pose file's saved calibration was made
    in (the table the trajectory layer steers by, re-measured in its own fluid). The
    humanoid's turns were found in water; under its file's Stokes law (the paper's) it swims
    at 0.08 m/s, the base stroke pitches nose-down at 5 deg/s and the faster roll variants
    spin a shoulder past sim.max_speed, so a Stokes table cannot meet the rate rule."""
    if any(o.split("=", 1)[0].strip() == "fluid.model" for o in args.overrides):
        return config, ""
    path = calibration_path(args.poses)
    if not path.is_file():
        return config, ""
    try:
        fluid = load_yaml(path).get("fluid_model")
    except InputError:
        return config, ""  # a broken table: measure in the robot file's fluid (--write mends it)
    if fluid not in get_args(FluidModel) or fluid == config.fluid.model:
        return config, ""
    args.overrides = [*args.overrides, f"fluid.model={fluid}"]
    note = (f"{fluid}, as {path} records (the robot file says {config.fluid.model}; "
            f"--set fluid.model={config.fluid.model} measures in that)")  # fmt: skip
    log.info("measuring in fluid %s", note)
    return load_config(args.robot, tuple(args.overrides)), note


def run_calibrate(args: argparse.Namespace) -> int:
    """Measure, print the table (or JSON), save calibration.png (and the table)."""
    extras.require("steer", "steer calibrate", ("matplotlib",))  # calibration.png
    config = config_from_args(args)
    graph = load_pose_graph(args.poses, config.robot, config.variation.stroke_time_scale)
    if not graph.turns:
        raise InputError(str(args.poses), "turns", "the pose file has no turning variants")
    config, fluid_note = _calibration_fluid(args, config)
    seconds = _seconds(args, graph)
    if args.out.exists() and not args.out.is_dir():
        raise InputError(str(args.out), "--out", "is a file, not a directory")
    table = calibrate(TwinTurns(config, str(args.robot)), graph, seconds)
    rates = {p: [[k, round(own_rate(p, m.rates), 4)] for k, m in zip(CALIBRATION_KS, row,
             strict=True)] for p, row in table.items()}  # fmt: skip
    failed = [f"{p} k={k:g}" for p, row in table.items()
              for k, m in zip(CALIBRATION_KS, row, strict=True) if m.status != "ok"]  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    plot_calibration(table, args.out / "calibration.png", f"{config.robot.name}, "
                     f"fluid {config.fluid.model}")  # fmt: skip
    if args.write and not failed:
        path = calibration_path(args.poses)
        write_yaml(path, {
            "robot": config.robot.name,
            "fluid_model": config.fluid.model,
            "measured_with": " ".join(f"--set {o}" for o in args.overrides) or "the config",
            "seconds_per_point": round(seconds, 4),
            "ks": list(CALIBRATION_KS),
            "rates": {p: [r for _, r in row] for p, row in rates.items()},
            "speeds": {p: [round(m.speed, 4) for m in row] for p, row in table.items()},
        })  # fmt: skip
    if args.json:
        sys.stdout.write(json.dumps(rates) + "\n")
    else:
        print(f"{'primitive':10} {'k':>4} {'own deg/s':>10} {'roll':>8} {'pitch':>8} "
              f"{'yaw':>8} {'speed m/s':>10}")  # fmt: skip
        for p, row in table.items():
            for k, m in zip(CALIBRATION_KS, row, strict=True):
                r = m.rates
                flag = "" if m.status == "ok" else " FAILED"
                print(f"{p:10} {k:4.1f} {own_rate(p, r):10.2f} {r[0]:8.2f} {r[1]:8.2f} "
                      f"{r[2]:8.2f} {m.speed:10.3f}{flag}")  # fmt: skip
        if fluid_note:
            print(f"fluid       {fluid_note}")
        print(f"plot        {args.out / 'calibration.png'}")
        if args.write and not failed:
            print(f"saved       {calibration_path(args.poses)}")
    if failed:
        sys.stderr.write(f"dynswim: steer calibrate: runs failed at {', '.join(failed)}\n")
        return 1
    return 0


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


def mirror_index(joints: tuple[str, ...]) -> list[int]:
    """For each joint, the index of its mirror (``_l`` <-> ``_r``), itself if unpaired."""
    index = {n: i for i, n in enumerate(joints)}
    swap = {"l": "r", "r": "l"}
    out = []
    for n in joints:
        m = "_".join(swap.get(part, part) for part in n.split("_"))
        out.append(index.get(m, index[n]))
    return out


def variant_matrix(graph: PoseGraph, x: F64, symmetric: bool) -> F64:
    """A turning variant from search parameters: per joint an offset (x[:n], units of
    10 deg) held in every state and a change of the stroke's amplitude about the joint's
    mean (x[n:], units of 0.3); ``symmetric`` gives mirrored joints the same values."""
    n = len(graph.joints)
    off, amp = np.radians(10.0) * x[:n], 0.3 * x[n:]
    if symmetric:
        mi = mirror_index(graph.joints)
        off, amp = 0.5 * (off + off[mi]), 0.5 * (amp + amp[mi])
    m = graph.matrix
    out: F64 = m + off + amp * (m - m.mean(axis=0))
    return out


def find_score(prim: str, base: TurnMeasure, m: TurnMeasure) -> float:
    """What the search minimises: minus the primitive's own rate (deg/s, relative to the
    base stroke) plus half its cross-coupling into the other axes, plus a steep penalty
    for losing more than 30% of the base speed; for ``trim`` the size of all three rates
    plus 30 (deg/s per m/s) times the vertical speed and 20 times any speed lost."""
    if m.status != "ok" or not np.all(np.isfinite(m.rates)):
        return 1e3
    slow = 40.0 * max(0.0, 0.7 * base.speed - m.speed)
    if prim == "trim":  # straight and level, as fast: no rotation, climb, dive or slowing
        lost = 20.0 * max(0.0, base.speed - m.speed)
        return float(np.abs(m.rates).sum()) + 30.0 * abs(float(m.velocity[2])) + lost + slow
    d = m.rates - base.rates
    axis = AXES.index(prim[:-1])
    cross = sum(abs(float(d[i])) for i in range(3) if i != axis)
    return -(own_rate(prim, d) - 0.5 * cross) + slow


def run_find(args: argparse.Namespace) -> int:
    """CMA-ES over per-joint offsets and stroke-amplitude changes; prints the best variant
    as a pose-file ``turns:`` entry (or, for trim, the trimmed states)."""
    import dataclasses

    extras.require("steer", "steer find", ("cma",))
    import cma

    config = config_from_args(args)
    graph = load_pose_graph(args.poses, config.robot, config.variation.stroke_time_scale)
    if args.evals < 2:
        raise InputError("argument", "--evals", "must be at least 2")
    seconds = _seconds(args, graph) if args.seconds is not None else 4 * graph.cycle_period
    seconds += 1e-6
    turns = TwinTurns(config, str(args.robot))
    zero = np.zeros(len(PRIMITIVES))
    base = turns.measure(graph, zero, seconds)
    prim = args.primitive
    symmetric = prim in ("trim", "pitch+", "pitch-")
    n = len(graph.joints)

    def evaluate(x: F64) -> tuple[float, TurnMeasure]:
        m = variant_matrix(graph, np.asarray(x), symmetric)
        if prim == "trim":
            g, k = dataclasses.replace(graph, matrix=np.clip(m, turns.gains.lower,
                                       turns.gains.upper)), zero  # fmt: skip
        else:
            g, k = dataclasses.replace(graph, turns={prim: m}), zero.copy()
            k[PRIMITIVES.index(prim)] = 1.0
        r = turns.measure(g, k, seconds)
        return find_score(prim, base, r), r

    es = cma.CMAEvolutionStrategy(np.zeros(2 * n), 0.5,
                                  {"seed": args.seed, "verbose": -9, "popsize": 10})  # fmt: skip
    best: tuple[float, F64, TurnMeasure] = (math.inf, np.zeros(2 * n), base)
    while es.countevals < args.evals:
        xs = es.ask()
        scores = []
        for x in xs:
            score, measured = evaluate(x)
            scores.append(score)
            if score < best[0]:
                best = (score, np.asarray(x), measured)
        es.tell(xs, scores)
        r = best[2]
        sys.stderr.write(f"{es.countevals} evals: best {best[0]:.2f}, rates (roll, pitch, "
                         f"yaw) {np.round(r.rates, 2)} deg/s, {r.speed:.3f} m/s\n")  # fmt: skip
    found = variant_matrix(graph, best[1], symmetric)
    found = np.clip(found, turns.gains.lower, turns.gains.upper)
    print(f"# steer find {prim}: {args.evals} runs of {seconds:.2f} s; base stroke "
          f"{np.round(base.rates, 2)} deg/s at {base.speed:.3f} m/s, this one "
          f"{np.round(best[2].rates, 2)} deg/s at {best[2].speed:.3f} m/s")  # fmt: skip
    print(yaml_block(graph, found, prim if prim != "trim" else None))
    return 0


def yaml_block(graph: PoseGraph, m: F64, prim: str | None) -> str:
    """A variant as pose-file YAML: under ``turns: PRIM:`` the angles (deg) that differ from
    the base stroke; for ``prim`` None every state's angles."""
    lines = [f"  {prim}:"] if prim else ["states:"]
    for s_i, state in enumerate(graph.states):
        changed = {
            j: round(float(np.degrees(m[s_i, j_i])), 1)
            for j_i, j in enumerate(graph.joints)
            if prim is None or abs(m[s_i, j_i] - graph.matrix[s_i, j_i]) > math.radians(0.05)
        }
        if changed:
            body = ", ".join(f"{j}: {v:g}" for j, v in changed.items())
            lines.append(f"    {state}: {{{body}}}")
    return "\n".join(lines)
