"""One sweep from start to files: its directory (a new ``runs/sweep-<UTC time>`` unless
given), its points run, its files written with the sweep's facts (even when a stop request
ended it: the points not run marked failed), and its table."""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from controller.app.request import SwimRequest
from controller.errors import InputError
from controller.experiments.sweep.grid import Axis
from controller.experiments.sweep.outputs import write_outputs
from controller.experiments.sweep.runner import PointResult, SweepInterrupted, run_sweep


@dataclass(frozen=True)
class SweepDone:
    """A sweep's ``results`` (one per point, in grid order), its directory ``out``, and
    whether a stop request ended it (``interrupted``)."""

    results: list[PointResult]
    out: Path
    interrupted: bool = False

    @property
    def ok(self) -> bool:
        """Every point ran ok."""
        return all(r.status == "ok" for r in self.results)


def new_sweep_dir(runs: Path = Path("runs")) -> Path:
    """A sweep directory under ``runs`` that does not exist yet, named by the UTC time."""
    base = runs / f"sweep-{time.strftime('%Y%m%d-%H%M%S', time.gmtime())}"
    for i in range(1000):
        path = base.with_name(base.name + (f"-{i}" if i else ""))
        if not path.exists():
            return path
    raise InputError("runs", "out", "no free sweep directory name")


def sweep_to_files(
    base: SwimRequest,
    grid: list[Axis],
    out: Path | None,
    workers: int | None,
    cluster: str | None,
    progress: bool,
) -> SweepDone:
    """Run ``base`` over ``grid`` (see :func:`run_sweep`) into ``out`` (None: a new sweep
    directory) and write the sweep's files there, with the base request, the workers or
    cluster and the wall time (s)."""
    out = out if out is not None else new_sweep_dir()
    started = time.time()
    interrupted = False
    try:
        results = run_sweep(base, grid, out, workers, cluster, progress)
    except SweepInterrupted as stop:
        results, interrupted = stop.results, True
    meta = {
        "base_request": _plain(dataclasses.asdict(base)),
        "workers": workers,
        "cluster": cluster,
        "wall_time_s": round(time.time() - started, 3),
        "out": str(out),
    }
    write_outputs(out, grid, results, meta)
    return SweepDone(results, out, interrupted)


def _plain(fields: dict[str, Any]) -> dict[str, Any]:
    """A request's fields as JSON values (paths and tuples as text)."""
    return {k: v if isinstance(v, int | float | bool | None) else str(v) for k, v in fields.items()}


def table_lines(grid: list[Axis], results: list[PointResult], out: Path) -> list[str]:
    """One line per point (its values, status and figures), then where the files are."""

    def num(r: PointResult, key: str) -> str:
        v = r.metric(key)
        return "n/a" if v is None else f"{v:.4f}"

    keys = [a.key for a in grid]
    width = max(len(" ".join(keys)), 12)
    lines = [f"{' '.join(keys):<{width}}  status  forward_m  displacement_m  mean_speed_mps"]
    for r in results:
        values = " ".join(json.dumps(v, default=str) for v in r.values)
        line = (f"{values:<{width}}  {r.status:<6}  {num(r, 'forward_m'):>9}  "
                f"{num(r, 'displacement_m'):>14}  {num(r, 'mean_speed_mps'):>14}")  # fmt: skip
        lines.append(line + (f"  {r.reason}" if r.status != "ok" and r.reason else ""))
    lines.append(f"wrote {out}/sweep.csv, sweep.json, sweep.png; runs in {out}/points/")
    return lines
