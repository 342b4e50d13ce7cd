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

It also prints the real-time factor at control (outer) rates of 50, 100 and 250 Hz. The last
line is one JSON object with the four figures above.
"""

from __future__ import annotations

import json
import statistics
import tempfile
import time
from pathlib import Path

from controller.loop import run_loop, telemetry_columns
from controller.pd import PDGains
from controller.pose_graph import PoseGraphRunner, load_pose_graph
from controller.runlog import TelemetryWriter
from controller.settings import Config, load_config
from twin.hardware import DragProbe, TwinHardware
from twin.stepper import run_steps

ROOT = Path(__file__).resolve().parent.parent
ROBOT = ROOT / "config" / "humanoid.yaml"
POSES = ROOT / "poses" / "breaststroke.yaml"
DURATION_S = 200 / 30  # the default run: 200 frames at 30 fps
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
    """Run the default swim as ``dynswim swim`` does; return (simulated s, wall s)."""
    graph = load_pose_graph(POSES, config.robot)
    tw = posed_twin(config)
    probes = [DragProbe(tw)]
    telemetry = TelemetryWriter(out / "telemetry.csv", telemetry_columns(tw.joints, probes))
    result = run_loop(
        tw, PoseGraphRunner(graph), PDGains.from_robot(config.robot), DURATION_S, telemetry, tw,
        probes, mode="position",
    )  # fmt: skip
    telemetry.close()
    tw.close()
    assert result.status == "ok", result.reason
    return result.sim_time_s, result.wall_time_s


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


def main() -> None:
    """Measure and print the figures."""
    config = load_config(ROBOT)
    builtin = load_config(ROBOT, ("fluid.model=mujoco",))
    h = config.sim.timestep
    steps = round(DURATION_S / h)
    with tempfile.TemporaryDirectory() as tmp:
        default_run_seconds(config, Path(tmp))  # warm-up: numba cache, imports
        physics_seconds(config, 10)
        physics_seconds(builtin, 10)
        runs, floors, ours, theirs = [], [], [], []
        for _ in range(ROUNDS):
            runs.append(default_run_seconds(config, Path(tmp)))
            floors.append(physics_seconds(config, steps))
            ours.append(physics_seconds(config, BLOCK) / BLOCK)
            theirs.append(physics_seconds(builtin, BLOCK) / BLOCK)
        rates = {}
        for hz in (50, 100, 250):
            at = load_config(ROBOT, (f"control.rate_hz={hz}",))
            sim, wall = zip(*(default_run_seconds(at, Path(tmp)) for _ in range(3)), strict=True)
            rates[hz] = statistics.median(s / w for s, w in zip(sim, wall, strict=True))
    realtime = statistics.median(sim / wall for sim, wall in runs)
    floor = DURATION_S / statistics.median(floors)
    step_ours, step_builtin = statistics.median(ours), statistics.median(theirs)
    print(f"default run: {DURATION_S:.3f} s simulated, {steps} steps of {h * 1e3:g} ms, "
          f"wall {[round(w, 3) for _, w in runs]} s")  # fmt: skip
    print(f"physics alone: {statistics.median(floors):.3f} s wall")
    print("real-time factor by control rate: "
          + ", ".join(f"{hz} Hz {f:.1f}x" for hz, f in rates.items()))  # fmt: skip
    print(f"physics step: panel drag {step_ours * 1e6:.1f} us, "
          f"mujoco ellipsoid {step_builtin * 1e6:.1f} us ({config.sim.integrator})")  # fmt: skip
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
