"""Twin speed: the default run's real-time factor, and the cost of one physics step with the
per-face drag against the same model stepped with MuJoCo's built-in ellipsoid fluid model.

Both are measured in this process, interleaved, so a busy machine slows both alike. The last
line of output is one JSON object: {"realtime_factor": ..., "step_ratio_vs_mujoco_fluid": ...}.
Targets (issue 2): realtime_factor >= 20, step_ratio_vs_mujoco_fluid <= 1.0.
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

ROOT = Path(__file__).resolve().parent.parent
ROBOT = ROOT / "config" / "humanoid.yaml"
POSES = ROOT / "poses" / "breaststroke.yaml"
DURATION_S = 200 / 30  # the default run: 200 frames at 30 fps
BLOCK = 2000  # physics steps per timed block
ROUNDS = 7


def default_run_seconds(config: Config, out: Path) -> tuple[float, float]:
    """Run the default swim as ``dynswim swim`` does; return (simulated s, wall s)."""
    graph = load_pose_graph(POSES, config.robot)
    tw = TwinHardware(config)
    probes = [DragProbe(tw)]
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    tw.arm()
    telemetry = TelemetryWriter(out / "telemetry.csv", telemetry_columns(tw.joints, probes))
    result = run_loop(
        tw, PoseGraphRunner(graph), PDGains.from_robot(config.robot), DURATION_S, telemetry, tw,
        probes,
    )  # fmt: skip
    telemetry.close()
    tw.close()
    assert result.status == "ok", result.reason
    return result.sim_time_s, result.wall_time_s


def opened_twin(config: Config) -> TwinHardware:
    """A twin ready to step; the caller sets its state."""
    tw = TwinHardware(config)
    tw.open()
    return tw


def time_block(tw: TwinHardware, qpos: object, qvel: object) -> float:
    """Mean seconds per physics step over one block, from the same start state."""
    tw.data.qpos[:] = qpos
    tw.data.qvel[:] = qvel
    tw.data.time = 0.0
    t0 = time.perf_counter()
    for _ in range(BLOCK):
        tw.step()
    return (time.perf_counter() - t0) / BLOCK


def main() -> None:
    """Measure and print the ratios."""
    config = load_config(ROBOT)
    baseline_config = load_config(ROBOT, ("fluid.model=mujoco",))
    with tempfile.TemporaryDirectory() as tmp:
        default_run_seconds(config, Path(tmp))  # warm-up: numba cache, imports
        runs = [default_run_seconds(config, Path(tmp)) for _ in range(3)]
    factors = [sim / wall for sim, wall in runs]

    # a representative state: the default swimmer one second into its stroke
    state = TwinHardware(config)
    graph = load_pose_graph(POSES, config.robot)
    state.open()
    state.set_pose(graph.matrix[graph.initial])
    for _ in range(500):
        state.step()
    qpos, qvel = state.data.qpos.copy(), state.data.qvel.copy()

    ours, builtin = opened_twin(config), opened_twin(baseline_config)
    a, b = [], []
    for _ in range(ROUNDS):
        a.append(time_block(ours, qpos, qvel))
        b.append(time_block(builtin, qpos, qvel))
    step_ours, step_builtin = statistics.median(a), statistics.median(b)
    print(f"default run: {DURATION_S:.3f} s simulated, wall {[round(w, 3) for _, w in runs]} s")
    print(f"physics step: panel drag {step_ours * 1e6:.1f} us, "
          f"mujoco ellipsoid {step_builtin * 1e6:.1f} us ({config.sim.integrator})")  # fmt: skip
    print(
        json.dumps(
            {
                "realtime_factor": round(statistics.median(factors), 2),
                "step_ratio_vs_mujoco_fluid": round(step_ours / step_builtin, 3),
            }
        )
    )


if __name__ == "__main__":
    main()
