"""What a sweep writes: the JSON object of its points, ``sweep.csv``, ``sweep.json`` and
``sweep.png``."""

from __future__ import annotations

import csv
import itertools
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from controller.experiments.sweep.grid import Axis
from controller.experiments.sweep.runner import PointResult

METRICS = ("forward_m", "displacement_m", "mean_speed_mps")  # per point in the JSON object
CSV_METRICS = (
    "forward_m", "lateral_m", "vertical_m", "displacement_m", "mean_speed_mps",
    "heading_change_deg", "mean_power_w", "cost_of_transport", "stroke_cycles", "sim_time_s",
    "wall_time_s",
)  # fmt: skip


def sweep_object(
    grid: Sequence[Axis], results: Sequence[PointResult], full: bool = False
) -> dict[str, Any]:
    """The sweep as one JSON-ready object: ``keys`` (and ``key`` for a one-key sweep), and
    per point, in grid order, ``values`` (and ``value``), ``forward_m``, ``displacement_m``,
    ``mean_speed_mps`` (m, m, m/s; null when the run gave none), ``status``, ``reason`` and
    ``run_dir``; with ``full`` also the run's whole ``summary``."""
    keys = [a.key for a in grid]
    one = len(keys) == 1
    points = []
    for r in results:
        p: dict[str, Any] = {"value": r.values[0]} if one else {}
        p["values"] = list(r.values)
        p.update({m: r.metric(m) for m in METRICS})
        p.update(status=r.status, reason=r.reason, run_dir=r.run_dir)
        if full:
            p["summary"] = r.summary
        points.append(p)
    head: dict[str, Any] = {"key": keys[0]} if one else {}
    head["keys"] = keys
    head["scales"] = [a.scale for a in grid]
    failed = sum(r.status != "ok" for r in results)
    return {**head, "ok": len(results) - failed, "failed": failed, "points": points}


def write_outputs(
    out: Path, grid: Sequence[Axis], results: Sequence[PointResult], meta: dict[str, Any]
) -> None:
    """Write ``sweep.csv``, ``sweep.json`` (the sweep object with full summaries plus
    ``meta``) and ``sweep.png`` into ``out``."""
    keys = [a.key for a in grid]
    with open(out / "sweep.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["index", *keys, "status", "reason", *CSV_METRICS, "run_dir"])
        for r in results:
            cells = [_cell(v) for v in r.values]
            metrics = [_cell(r.metric(m)) for m in CSV_METRICS]
            w.writerow([r.index, *cells, r.status, r.reason or "", *metrics, r.run_dir or ""])
    obj = {**sweep_object(grid, results, full=True), **meta}
    (out / "sweep.json").write_text(json.dumps(obj, indent=2, default=str) + "\n", "utf-8")
    plot_sweep(out / "sweep.png", grid, results)


def plot_sweep(path: Path, grid: Sequence[Axis], results: Sequence[PointResult]) -> None:
    """Forward distance, displacement and mean speed against the first key, one line per
    combination of the other keys; failed points as red crosses on the lower edge."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first = grid[0]
    numeric = all(_is_number(v) for v in first.values)
    order = _unique(first.values)
    xs = {_hkey(v): (float(v) if numeric else i) for i, v in enumerate(order)}
    rest = grid[1:]
    groups = list(itertools.product(*(a.values for a in rest))) or [()]
    fig, axes = plt.subplots(len(METRICS), 1, figsize=(7, 8), sharex=True)
    labels = {"forward_m": "forward (m)", "displacement_m": "displacement (m)",
              "mean_speed_mps": "mean speed (m/s)"}  # fmt: skip
    for ax, metric in zip(axes, METRICS, strict=True):
        for g in groups:
            mine = [r for r in results if tuple(r.values[1:]) == g]
            good = [(xs[_hkey(r.values[0])], r.metric(metric)) for r in mine
                    if r.status == "ok" and r.metric(metric) is not None]  # fmt: skip
            name = ", ".join(f"{a.key}={_cell(v)}" for a, v in zip(rest, g, strict=True))
            if good:
                ax.plot(*zip(*good, strict=True), marker="o", label=name or None)
            bad = [xs[_hkey(r.values[0])] for r in mine if r.status != "ok"]
            if bad:
                ax.plot(bad, [0.0] * len(bad), "x", color="red", transform=ax.get_xaxis_transform(),
                        clip_on=False, label="failed" if g == groups[0] else None)  # fmt: skip
        ax.set_ylabel(labels[metric])
        ax.grid(True, alpha=0.3)
        if rest or any(r.status != "ok" for r in results):
            ax.legend(fontsize="small")
    if first.scale == "log":
        axes[-1].set_xscale("log")
    if not numeric:
        axes[-1].set_xticks(list(xs.values()), [str(_cell(v)) for v in order])
    axes[-1].set_xlabel(first.key)
    fig.suptitle(f"dynswim sweep: {', '.join(a.key for a in grid)}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _unique(values: Sequence[Any]) -> list[Any]:
    out: list[Any] = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def _hkey(v: Any) -> str:
    return json.dumps(v, sort_keys=True, default=str)


def _cell(v: Any) -> Any:
    if v is None or isinstance(v, str | int | float):
        return "" if v is None else v
    return json.dumps(v, default=str)
