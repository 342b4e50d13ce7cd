"""Sweep scaling: one sweep of default runs (200 frames at 30 fps, the paper's run) over
``fluid.viscosity`` on 1 worker against the same sweep on 2 workers, measured in this run.

- ``speedup_2_workers``: the sweep's wall time on 1 worker over its wall time on 2 (the
  best of three rounds each, interleaved 1, 2, 2, 1, 1, 2: on a shared machine the best
  round is the one least slowed by others).
- ``points_per_s``: default-run points per second on 2 workers.
- ``process_per_run_points_per_s``: the baseline, one ``dynswim swim`` process per point,
  two at a time (every run pays the imports, the model build and the kernel load).
- ``mean_point_wall_s``: a point's own run time inside a warm worker (its summary's
  ``wall_time_s``); 2 / this is what 2 workers could reach with no overhead at all.

Both timed sweeps include starting their workers (fork, import dynswim, a warm-up run); the
forkserver, which imports MuJoCo and numba once per process, is started before timing. The
last line is one JSON object.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from controller.app.request import SwimRequest
from controller.experiments.sweep import Axis, linear, run_sweep

ROOT = Path(__file__).resolve().parent.parent
BASE = ["--robot", str(ROOT / "config" / "humanoid.yaml"),
        "--poses", str(ROOT / "poses" / "breaststroke.yaml")]  # fmt: skip
REQUEST = SwimRequest(robot=BASE[1], poses=BASE[3])  # BASE as the sweep's swim request
POINTS = 10
GRID = [Axis("fluid.viscosity", linear(0.05, 0.2, POINTS), "lin")]
BASELINE_POINTS = 4
ORDER = (1, 2, 2, 1, 1, 2)  # interleaved rounds; the best of each is kept


def timed_sweep(workers: int, scratch: Path) -> tuple[float, list[float]]:
    """Wall time (s) of the sweep on ``workers`` processes, and each point's run time (s)."""
    out = Path(tempfile.mkdtemp(dir=scratch))
    t0 = time.perf_counter()
    results = run_sweep(REQUEST, GRID, out, workers=workers, progress=False)
    wall = time.perf_counter() - t0
    bad = [r for r in results if r.status != "ok"]
    assert not bad, bad[0].reason
    runs = [float(r.metric("wall_time_s")) for r in results]
    shutil.rmtree(out)
    return wall, runs


def process_per_run(scratch: Path) -> float:
    """Wall time (s) of BASELINE_POINTS default runs, one process each, two at a time."""
    cmds = [[sys.executable, "-m", "controller.cli.main", "swim", *BASE, "--json", "--out",
             str(scratch / f"proc-{i}"), "--set", f"fluid.viscosity={v}"]
            for i, v in enumerate(GRID[0].values[:BASELINE_POINTS])]  # fmt: skip
    t0 = time.perf_counter()
    for pair in (cmds[i : i + 2] for i in range(0, len(cmds), 2)):
        procs = [subprocess.Popen(c, cwd=ROOT, stdout=subprocess.DEVNULL) for c in pair]
        assert all(p.wait() == 0 for p in procs)
    return time.perf_counter() - t0


def main() -> None:
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="dynswim-bench-") as tmp:
        scratch = Path(tmp)
        run_sweep(REQUEST, [Axis("fluid.viscosity", (0.1, 0.2))], scratch / "start",
                  workers=2, progress=False)  # fmt: skip  # starts the forkserver
        walls: dict[int, list[float]] = {1: [], 2: []}
        runs: list[float] = []
        for workers in ORDER:
            wall, point_runs = timed_sweep(workers, scratch)
            walls[workers].append(wall)
            runs += point_runs
            print(f"{POINTS} default-run points on {workers} worker(s): {wall:.2f} s", flush=True)
        baseline = process_per_run(scratch)
    t1, t2 = min(walls[1]), min(walls[2])
    mean_run = statistics.mean(runs)
    result = {
        "speedup_2_workers": round(t1 / t2, 3),
        "points_per_s": round(POINTS / t2, 3),
        "process_per_run_points_per_s": round(BASELINE_POINTS / baseline, 3),
        "mean_point_wall_s": round(mean_run, 3),
        "points": POINTS,
        "load_average_1min": [round(load0, 2), round(os.getloadavg()[0], 2)],
    }
    print(f"one process per run, two at a time: {BASELINE_POINTS / baseline:.2f} points/s; "
          f"a point's run in a warm worker {mean_run:.3f} s; load average (1 min) "
          f"{load0:.2f} before, {os.getloadavg()[0]:.2f} after (2 cores)")  # fmt: skip
    print(json.dumps(result))


if __name__ == "__main__":
    main()
