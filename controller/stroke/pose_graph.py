"""Pose control graph (PCG): a state machine of desired joint angles with timing.

A pose file names states; each holds desired angles for some joints (the rest keep the
file's ``neutral`` angle), a duration, the next state, and an optional ramp over which the
desired angles move linearly from the previous state's. Loaded into a matrix ``M``
(states x joints, rad), the form the paper's rotation layer perturbs.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import Field, StrictFloat, StrictInt

from controller.config.robot import Frozen, Name, Robot
from controller.config.yamlio import load_yaml, validate
from controller.errors import InputError
from controller.interfaces import F64
from controller.steering.primitives import PRIMITIVES

MIN_DURATION_S = 1e-3  # s: a shorter state is below any control period (and a 1e-12 s
# state would take 1e12 transitions per simulated second)
MAX_DURATION_S = 3600.0  # s


class StateSpec(Frozen):
    """One state of a pose file, as written."""

    duration: Annotated[StrictFloat, Field(ge=MIN_DURATION_S, le=MAX_DURATION_S)]  # s
    next: str
    ramp: Annotated[StrictFloat, Field(ge=0, le=MAX_DURATION_S)] = 0.0  # s
    angles: dict[str, StrictFloat] = {}  # deg


class PoseFile(Frozen):
    """A pose file, as written."""

    name: str = Field(min_length=1, max_length=200)
    robot: str | None = None  # the robot this stroke is for; checked against the config
    initial: Name
    cycle_start: Name | None = None
    neutral: dict[str, StrictFloat] = {}  # deg
    states: dict[Name, StateSpec] = Field(min_length=1)
    # The rotation primitives (paper, section 4.2): for each of roll+/-, pitch+/-, yaw+/-,
    # the angles (deg) that differ from the base stroke, per state; the rest are the base's.
    turns: dict[str, dict[str, dict[str, StrictFloat]]] = {}


@dataclass(frozen=True)
class PoseGraph:
    """A validated pose control graph for one robot.

    ``matrix[s, j]`` is the desired angle (rad) of joint ``j`` in state ``s``.
    """

    name: str
    joints: tuple[str, ...]
    states: tuple[str, ...]
    matrix: F64
    durations: F64  # s
    ramps: F64  # s
    next_state: tuple[StrictInt, ...]
    initial: StrictInt
    cycle_start: StrictInt
    turns: dict[str, F64] = field(default_factory=dict)  # primitive -> its full matrix M_j

    @property
    def cycle_period(self) -> float:
        """Duration (s) of one pass from ``cycle_start`` back to it."""
        s, total = self.cycle_start, 0.0
        while True:
            total += float(self.durations[s])
            s = self.next_state[s]
            if s == self.cycle_start:
                return total


def load_pose_graph(path: Path, robot: Robot, time_scale: float = 1.0) -> PoseGraph:
    """Load a pose file and check it against ``robot``; raise InputError naming the key.
    ``time_scale`` multiplies every duration and ramp (2 = the stroke at half the rate)."""
    spec = validate(PoseFile, load_yaml(path), str(path))
    graph = build_pose_graph(spec, robot, str(path))
    if time_scale == 1.0:
        return graph
    return dataclasses.replace(
        graph, durations=graph.durations * time_scale, ramps=graph.ramps * time_scale
    )


def build_pose_graph(spec: PoseFile, robot: Robot, source: str) -> PoseGraph:
    """Validate ``spec`` against ``robot`` (joints, limits, state links) and build the graph."""
    if spec.robot is not None and spec.robot != robot.name:
        raise InputError(source, "robot", f"pose file is for {spec.robot!r}, not {robot.name!r}")
    joints = robot.hinge_names
    index = {n: i for i, n in enumerate(joints)}
    limits = {h.name: h.range_deg for h in robot.hinges}
    names = tuple(spec.states)
    state_index = {n: i for i, n in enumerate(names)}

    def angle_row(angles: dict[str, float], key: str, base: F64) -> F64:
        row = base.copy()
        for joint, deg in angles.items():
            if joint not in index:
                raise InputError(source, f"{key}.{joint}", f"unknown joint for robot {robot.name}")
            lo, hi = limits[joint]
            if not lo <= deg <= hi:
                raise InputError(
                    source, f"{key}.{joint}", f"{deg:g} deg is outside the limits [{lo:g}, {hi:g}]"
                )
            row[index[joint]] = math.radians(deg)
        return row

    neutral = angle_row(spec.neutral, "neutral", np.zeros(len(joints)))
    rows, nexts = [], []
    for name, st in spec.states.items():
        rows.append(angle_row(st.angles, f"states.{name}.angles", neutral))
        if st.next not in state_index:
            raise InputError(source, f"states.{name}.next", f"no state named {st.next!r}")
        nexts.append(state_index[st.next])
    for key, value in (("initial", spec.initial), ("cycle_start", spec.cycle_start)):
        if value is not None and value not in state_index:
            raise InputError(source, key, f"no state named {value!r}")
    initial = state_index[spec.initial]
    reached, s = {initial}, nexts[initial]
    while s not in reached:
        reached.add(s)
        s = nexts[s]
    for name in names:
        if state_index[name] not in reached:
            raise InputError(
                source, f"states.{name}", f"unreachable from initial state {spec.initial!r}"
            )
    matrix = np.array(rows)
    turns: dict[str, F64] = {}
    for prim, per_state in spec.turns.items():
        if prim not in PRIMITIVES:
            raise InputError(
                source, f"turns.{prim}", f"unknown primitive (one of {', '.join(PRIMITIVES)})"
            )
        m = matrix.copy()
        for name, angles in per_state.items():
            if name not in state_index:
                raise InputError(source, f"turns.{prim}.{name}", "no state of that name")
            s_i = state_index[name]
            m[s_i] = angle_row(angles, f"turns.{prim}.{name}", matrix[s_i])
        turns[prim] = m
    cycle_start = state_index[spec.cycle_start] if spec.cycle_start else initial
    if cycle_start not in _loop(initial, nexts):
        raise InputError(source, "cycle_start", f"{spec.cycle_start!r} is not on the stroke's loop")
    return PoseGraph(
        name=spec.name,
        joints=joints,
        states=names,
        matrix=matrix,
        durations=np.array([st.duration for st in spec.states.values()]),
        ramps=np.array([st.ramp for st in spec.states.values()]),
        next_state=tuple(nexts),
        initial=initial,
        cycle_start=cycle_start,
        turns=turns,
    )


def _loop(start: int, nexts: list[int]) -> set[int]:
    """States on the cycle that the chain from ``start`` ends in."""
    seen: list[StrictInt] = []
    s = start
    while s not in seen:
        seen.append(s)
        s = nexts[s]
    return set(seen[seen.index(s) :])


@dataclass
class PoseGraphRunner:
    """Steps a :class:`PoseGraph` through time and gives the desired angles."""

    graph: PoseGraph
    state: StrictInt = -1
    previous: StrictInt = -1
    entered_at: StrictFloat = 0.0
    cycles: StrictInt = 0
    cycle_starts: list[StrictFloat] = field(default_factory=list)

    def start(self, t: float) -> None:
        """Enter the initial state at time ``t`` (s)."""
        self.state = self.previous = self.graph.initial
        self.entered_at = t
        self.cycles = 0
        self.cycle_starts = [t] if self.state == self.graph.cycle_start else []

    def advance(self, t: float) -> None:
        """Take every transition due by time ``t`` (s)."""
        g = self.graph
        while t >= self.entered_at + g.durations[self.state] - 1e-9:
            self.entered_at += float(g.durations[self.state])
            self.previous, self.state = self.state, g.next_state[self.state]
            if self.state == g.cycle_start:
                if self.cycle_starts:
                    self.cycles += 1
                self.cycle_starts.append(self.entered_at)

    def desired(self, t: float, matrix: F64 | None = None) -> F64:
        """Desired angles (rad) at time ``t``, ramped from the previous state's.

        ``matrix`` replaces the graph's own (e.g. a perturbed stroke) with the same shape.
        """
        m = self.graph.matrix if matrix is None else matrix
        ramp = float(self.graph.ramps[self.state])
        target: F64 = m[self.state]
        if ramp <= 0 or self.previous == self.state:
            return target.copy()
        frac = min(1.0, max(0.0, (t - self.entered_at) / ramp))
        out: F64 = m[self.previous] + frac * (target - m[self.previous])
        return out
