"""``steer find`` as an experiment: CMA-ES in the twin over per-joint offsets and
stroke-amplitude changes, for a new turning variant or a trim of the base stroke."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from controller.app.inputs import load_inputs
from controller.app.request import REQUEST, SwimRequest
from controller.errors import InputError
from controller.experiments.calibrate import default_seconds
from controller.experiments.turns import TurnMeasure, TwinTurns, own_rate
from controller.interfaces import F64
from controller.steering.primitives import AXES, PRIMITIVES
from controller.stroke.pose_graph import PoseGraph, load_pose_graph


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


@dataclass(frozen=True)
class FoundVariant:
    """What ``find`` found: the base stroke (graph) and its measure, the best variant's matrix (rad,
    states x joints) and measure, the runs and their length (s)."""

    graph: PoseGraph
    base: TurnMeasure
    matrix: F64
    best: TurnMeasure
    evals: int
    seconds: float


def find_variant(
    request: SwimRequest,
    primitive: str,
    evals: int,
    seed: int,
    seconds_given: bool,
    report: Callable[[int, float, TurnMeasure], None] | None = None,
) -> FoundVariant:
    """CMA-ES over per-joint offsets and stroke-amplitude changes of the request's base
    stroke: the variant that best turns by ``primitive`` (or, for ``trim``, swims straight
    and level). ``report(evals, score, measure)`` after each generation."""
    import cma

    if primitive not in (*PRIMITIVES, "trim"):
        raise InputError(REQUEST, "primitive", f"{primitive!r}: one of "
                         + ", ".join((*PRIMITIVES, "trim")))  # fmt: skip
    inputs = load_inputs(request.robot, request.poses, request.overrides,
                         trusted=request.trusted_flow_modules)  # fmt: skip
    config, poses = inputs.config, inputs.poses
    assert poses is not None
    graph = load_pose_graph(poses, config.robot, config.variation.stroke_time_scale)
    if evals < 2:
        raise InputError(REQUEST, "evals", "must be at least 2")
    seconds = default_seconds(request if seconds_given else None, graph, 4.0) + 1e-6
    turns = TwinTurns(config, str(inputs.robot))
    zero = np.zeros(len(PRIMITIVES))
    base = turns.measure(graph, zero, seconds)
    prim = primitive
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
                                  {"seed": seed, "verbose": -9, "popsize": 10})  # fmt: skip
    best: tuple[float, F64, TurnMeasure] = (math.inf, np.zeros(2 * n), base)
    while es.countevals < evals:
        xs = es.ask()
        scores = []
        for x in xs:
            score, measured = evaluate(x)
            scores.append(score)
            if score < best[0]:
                best = (score, np.asarray(x), measured)
        es.tell(xs, scores)
        if report is not None:
            report(es.countevals, best[0], best[2])
    found = variant_matrix(graph, best[1], symmetric)
    found = np.clip(found, turns.gains.lower, turns.gains.upper)
    return FoundVariant(graph, base, found, best[2], evals, seconds)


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
