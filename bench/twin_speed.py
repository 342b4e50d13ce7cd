"""Twin speed: the default run's real-time factor against the physics alone, and the cost of a
physics step with the per-face drag against MuJoCo's built-in ellipsoid fluid model.

Everything is measured in this process, interleaved, so a busy machine slows all alike:

- ``realtime_factor``: the default run (pose graph, PD in the physics, telemetry to a file,
  as ``dynswim swim`` runs it) - simulated time over wall time.
- ``physics_floor_factor``: the same number of physics steps with no controller and no
  logging (one compiled call), simulated over wall time.
- ``loop_efficiency``: their ratio; what the controller and logging cost on top.
- ``step_ratio_vs_mujoco_fluid``: a physics step with our drag, buoyancy and momentum balance
  over a step of the same model under MuJoCo's ellipsoid model (plus the same buoyancy and
  balance), same integrator and step.

Arguments ``KEY=VALUE`` are config overrides for every run (``sim.timestep=0.0004
fluid.panels=3`` measures the earlier defaults). It also prints the real-time factor at
control (outer) rates of 50, 100 and 250 Hz, where a physics step's time goes (MuJoCo's
``mj_step1``/``mj_step2``, the drag kernel, the momentum balance; each in its own compiled
loop), and what a telemetry row costs in the tick (binary float64 row now, against
formatting it as CSV in the tick as before) and at the end (the CSV written from the binary
rows, counted in the run's wall time). The last line is one JSON
object with the four figures above.
"""

from __future__ import annotations

import copy
import json
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numba
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # this checkout's packages, not an installed copy

from controller.config.schema import Config, load_config  # noqa: E402
from controller.interfaces import JointCommand  # noqa: E402
from controller.records.writer import TelemetryWriter  # noqa: E402
from controller.stroke.loop import run_loop, telemetry_columns  # noqa: E402
from controller.stroke.pd import PDGains  # noqa: E402
from controller.stroke.pose_graph import PoseGraphRunner, load_pose_graph  # noqa: E402
from twin.kernels.fluid import fluid_forces_kernel  # noqa: E402
from twin.kernels.momentum import balance  # noqa: E402
from twin.kernels.stepper import _as_pointer, _mj_step1, _mj_step2, run_steps  # noqa: E402
from twin.plant import DragProbe, TwinHardware  # noqa: E402

ROBOT = ROOT / "config" / "humanoid.yaml"
POSES = ROOT / "poses" / "breaststroke.yaml"
DURATION_S = 200 / 30  # the default run: 200 frames at 30 fps
CSV_SECONDS: list[float] = []  # each default run's time writing telemetry.csv at the end
BLOCK = 4000  # physics steps per timed block
ROUNDS = 5


def posed_twin(config: Config) -> TwinHardware:
    """An opened, armed twin in the stroke's first pose."""
    graph = load_pose_graph(POSES, config.robot)
    tw = TwinHardware(config)
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    tw.arm()
    return tw


def default_run_seconds(config: Config, out: Path) -> tuple[float, float]:
    """Run the default swim as ``dynswim swim`` does; return (simulated s, wall s): the
    loop's wall time plus writing telemetry.csv at the end."""
    graph = load_pose_graph(POSES, config.robot)
    tw = posed_twin(config)
    probes = [DragProbe(tw)]
    telemetry = TelemetryWriter(out / "telemetry.csv", telemetry_columns(tw.joints, probes))
    result = run_loop(
        tw, PoseGraphRunner(graph), PDGains.from_robot(config.robot), DURATION_S, telemetry, tw,
        probes, mode="position",
    )  # fmt: skip
    t0 = time.perf_counter()
    telemetry.close()
    csv_s = time.perf_counter() - t0
    CSV_SECONDS.append(csv_s)
    tw.close()
    assert result.status == "ok", result.reason
    return result.sim_time_s, result.wall_time_s + csv_s


def physics_seconds(config: Config, steps: int) -> float:
    """Wall time (s) of ``steps`` physics steps in one compiled call, from the first pose."""
    tw = posed_twin(config)
    assert tw._packed is not None
    t0 = time.perf_counter()
    run_steps(
        tw.model._address, tw.data._address, steps, tw._h, *tw._packed, tw._drag_sum,
        tw._warnings, tw._health,
    )  # fmt: skip
    return time.perf_counter() - t0


@numba.njit(nogil=True)
def _mj_only(model_addr: int, data_addr: int, n: int) -> None:  # pragma: no cover - compiled
    m, d = _as_pointer(model_addr), _as_pointer(data_addr)
    for _ in range(n):
        _mj_step1(m, d)
        _mj_step2(m, d)


@numba.njit(nogil=True)
def drag_only(n: int, f: Any, d: Any) -> None:  # pragma: no cover - compiled
    """``n`` calls of the drag kernel on the packed fluid ``f`` and mjData ``d`` arrays."""
    for _ in range(n):
        fluid_forces_kernel(f[0], f[1], f[2], d[9])  # arrays, kinematics, use_flow, xfrc


@numba.njit(nogil=True)
def _balance_only(n: int, h: float, m: Any, d: Any) -> None:  # pragma: no cover - compiled
    for _ in range(n):
        balance(
            m[0], m[1], m[2], m[5], h, d[7], d[5], d[6], d[8], d[2], d[3], d[4], d[9], m[6],
            m[11], m[7], m[8], m[9], m[12], m[13], m[14], m[15], m[10],
        )  # fmt: skip


def mid_stroke_twin(config: Config, seconds: float = 1.5) -> TwinHardware:
    """A twin driven through the first ``seconds`` of the stroke (joints moving, limits
    touched), its desired angles then held."""
    tw = posed_twin(config)
    runner = PoseGraphRunner(load_pose_graph(POSES, config.robot))
    runner.start(0.0)
    while tw.data.time < seconds:
        runner.advance(tw.data.time)
        tw.write(JointCommand("position", runner.desired(tw.data.time)))
        tw.wait()
    return tw


def step_breakdown(config: Config) -> dict[str, float]:
    """Seconds per physics step of each piece, each in its own compiled loop of BLOCK
    calls from a mid-stroke state: the whole step, MuJoCo alone (``mj_step1`` + ``mj_step2``,
    the PD actuators on, on a copy of the state), the drag kernel, the momentum balance."""
    tw = mid_stroke_twin(config)
    vac = copy.copy(tw.data)
    assert tw._packed is not None
    m, d, packed = tw.model._address, tw.data._address, tw._packed
    health = (tw._drag_sum, tw._warnings, tw._health)
    fluid, mom, _, data, _ = tw._packed

    def per_step(f: Any) -> float:
        t0 = time.perf_counter()
        f()
        return (time.perf_counter() - t0) / BLOCK

    return {
        "step": per_step(lambda: run_steps(m, d, BLOCK, tw._h, *packed, *health)),
        "mujoco": per_step(lambda: _mj_only(tw.model._address, vac._address, BLOCK)),
        "drag": per_step(lambda: drag_only(BLOCK, fluid, data)),
        "momentum": per_step(lambda: _balance_only(BLOCK, tw._h, mom, data)),
    }


def telemetry_row_costs(columns: list[str], out: Path) -> dict[str, float]:
    """Seconds per row: the tick's binary row, the same row formatted as CSV in the tick as
    the writer did before (``%.12g``), and the CSV written at the end from the binary rows."""
    rows = 2000
    values = (np.random.default_rng(0).standard_normal((rows, len(columns))) * 100).tolist()
    old_format = ",".join(["%.12g"] * len(columns)) + "\n"
    t0 = time.perf_counter()
    pending = [old_format % tuple(v) for v in values]
    csv_in_tick = (time.perf_counter() - t0) / rows
    assert len(pending) == rows
    w = TelemetryWriter(out / "bench.csv", columns)
    t0 = time.perf_counter()
    for v in values:
        w.row(v)
    binary = (time.perf_counter() - t0) / rows
    t0 = time.perf_counter()
    w.close()
    at_end = (time.perf_counter() - t0) / rows
    return {"binary": binary, "csv_in_tick": csv_in_tick, "csv_at_end": at_end}


def main() -> None:
    """Measure and print the figures."""
    sets = tuple(sys.argv[1:])
    config = load_config(ROBOT, sets)
    builtin = load_config(ROBOT, (*sets, "fluid.model=mujoco"))
    h = config.sim.timestep
    steps = round(DURATION_S / h)
    with tempfile.TemporaryDirectory() as tmp:
        default_run_seconds(config, Path(tmp))  # warm-up: numba cache, imports
        physics_seconds(config, 10)
        physics_seconds(builtin, 10)
        step_breakdown(config)  # warm-up: compile the timing loops
        runs, floors, ours, theirs, parts, rows = [], [], [], [], [], []
        columns = telemetry_columns(posed_twin(config).joints, [DragProbe(posed_twin(config))])
        for _ in range(ROUNDS):
            runs.append(default_run_seconds(config, Path(tmp)))
            floors.append(physics_seconds(config, steps))
            ours.append(physics_seconds(config, BLOCK) / BLOCK)
            theirs.append(physics_seconds(builtin, BLOCK) / BLOCK)
            parts.append(step_breakdown(config))
            rows.append(telemetry_row_costs(columns, Path(tmp)))
        rates = {}
        for hz in (50, 100, 250):
            at = load_config(ROBOT, (*sets, f"control.rate_hz={hz}"))
            sim, wall = zip(*(default_run_seconds(at, Path(tmp)) for _ in range(3)), strict=True)
            rates[hz] = statistics.median(s / w for s, w in zip(sim, wall, strict=True))
    realtime = statistics.median(sim / wall for sim, wall in runs)
    floor = DURATION_S / statistics.median(floors)
    step_ours, step_builtin = statistics.median(ours), statistics.median(theirs)
    print(f"default run: {DURATION_S:.3f} s simulated, {steps} steps of {h * 1e3:g} ms, "
          f"wall {[round(w, 3) for _, w in runs]} s, of which writing telemetry.csv at the "
          f"end {statistics.median(CSV_SECONDS[1 : 1 + ROUNDS]):.3f} s")  # fmt: skip
    print(f"physics alone: {statistics.median(floors):.3f} s wall")
    print("real-time factor by control rate: "
          + ", ".join(f"{hz} Hz {f:.1f}x" for hz, f in rates.items()))  # fmt: skip
    print(f"physics step: panel drag {step_ours * 1e6:.1f} us, "
          f"mujoco ellipsoid {step_builtin * 1e6:.1f} us ({config.sim.integrator})")  # fmt: skip
    part = {k: statistics.median(p[k] for p in parts) for k in parts[0]}
    rest = part["step"] - part["mujoco"] - part["drag"] - part["momentum"]
    print("where a step goes (mid-stroke): "
          + ", ".join(f"{k} {v * 1e6:.1f} us" for k, v in part.items())
          + f", the rest (books, correction, copies) {rest * 1e6:.1f} us; "
          f"spread of the whole step {min(p['step'] for p in parts) * 1e6:.1f}-"
          f"{max(p['step'] for p in parts) * 1e6:.1f} us")  # fmt: skip
    row = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
    print(f"telemetry row ({len(columns)} columns): binary {row['binary'] * 1e6:.2f} us in the "
          f"tick (CSV in the tick, as before: {row['csv_in_tick'] * 1e6:.1f} us, "
          f"{row['csv_in_tick'] / row['binary']:.0f}x), CSV at the end "
          f"{row['csv_at_end'] * 1e6:.1f} us")  # fmt: skip
    if not math.isfinite(realtime):
        raise SystemExit("no run measured")
    print(
        json.dumps(
            {
                "realtime_factor": round(realtime, 2),
                "physics_floor_factor": round(floor, 2),
                "loop_efficiency": round(realtime / floor, 3),
                "step_ratio_vs_mujoco_fluid": round(step_ours / step_builtin, 3),
            }
        )
    )


if __name__ == "__main__":
    main()
