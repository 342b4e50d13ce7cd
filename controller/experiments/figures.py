"""The paper's figures (section 6), reproduced and extended, each a set of sweeps of the
humanoid twin: what is swept, what is plotted, and the shape the physics should give.

- ``fig7``: displacement against Stokes viscosity, the paper's 0.029-0.2 and on to 100x
  (20), where the paper predicted, but could not simulate, the fall toward zero.
- ``fig8``: displacement against hand size, widening vs lengthening the hands by the same
  added area (the paper's unit deltas of hand width and length), Stokes at 0.2.
- ``rate``: speed in water (quadratic law) against stroke rate (the pose graph's time scale).
- ``gains``: speed in water against a common scale of every hinge's kp and kd.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from controller.app.request import SwimRequest
from controller.errors import InputError
from controller.experiments.sweep import Axis, PointResult, linear, logarithmic, run_sweep

WATER = ("fluid.model=quadratic",)  # config overrides: the quadratic (water) drag law
HAND_LENGTH_M, HAND_WIDTH_M = 0.2, 0.11  # the humanoid's hand box (config/humanoid.yaml)
BASE_PERIOD_S = 1.0  # the humanoid stroke's cycle (poses/breaststroke.yaml), s


@dataclass(frozen=True)
class Curve:
    """One line of a figure: a sweep of one key, and how to show its values on the x axis."""

    label: str
    axis: Axis
    x: tuple[float, ...]  # the x-axis value of each point (e.g. cm² of hand area added)


@dataclass(frozen=True)
class Figure:
    """A figure: its curves, the config overrides each run takes, what it plots."""

    name: str
    title: str
    overrides: tuple[str, ...]
    curves: tuple[Curve, ...]
    x_label: str
    metric: str  # the summary field on the y axis
    y_label: str
    log_x: bool = False


def build(name: str, points: int | None = None) -> Figure:
    """The figure called ``name`` with ``points`` per curve (its default if None)."""
    if name == "fig7":
        n = points or 14
        v = logarithmic(0.029, 20.0, n)
        return Figure(name, "Displacement against viscosity (Stokes law; the paper's range "
                      "0.029-0.2 shaded)", (), (Curve("humanoid", Axis("fluid.viscosity", v,
                      "log"), v),), "viscosity eta (kN·s/m³)", "displacement_m",
                      "displacement (m)", log_x=True)  # fmt: skip
    if name == "fig8":
        n = points or 6
        area = linear(0.0, 0.01, n)  # m² added to each hand, 0 .. 100 cm²
        wide = tuple(round(a / HAND_LENGTH_M, 6) for a in area)
        long = tuple(round(a / HAND_WIDTH_M, 6) for a in area)
        x = tuple(round(a * 1e4, 3) for a in area)
        return Figure(name, "Displacement against hand size (Stokes law, viscosity 0.2)", (),
                      (Curve("wider hands", Axis("variation.hand_width_delta_m", wide), x),
                       Curve("longer hands", Axis("variation.hand_length_delta_m", long), x)),
                      "hand area added (cm², each hand)", "displacement_m",
                      "displacement (m)")  # fmt: skip
    if name == "rate":
        n = points or 6
        scales = linear(0.7, 1.6, n)
        rates = tuple(round(1.0 / (BASE_PERIOD_S * s), 4) for s in scales)
        return Figure(name, "Speed in water against stroke rate", WATER,
                      (Curve("humanoid", Axis("variation.stroke_time_scale", scales), rates),),
                      "stroke rate (Hz)", "mean_speed_mps", "mean forward speed (m/s)")  # fmt: skip
    if name == "gains":
        n = points or 6
        g = logarithmic(0.25, 2.0, n)
        return Figure(name, "Speed in water against muscle strength (kp, kd scaled)", WATER,
                      (Curve("humanoid", Axis("variation.gain_scale", g, "log"), g),),
                      "kp and kd scale", "mean_speed_mps", "mean forward speed (m/s)",
                      log_x=True)  # fmt: skip
    raise KeyError(name)


NAMES = ("fig7", "fig8", "rate", "gains")


def make(
    fig: Figure,
    out: Path,
    workers: int | None = None,
    cluster: str | None = None,
    progress: bool = True,
    base: SwimRequest | None = None,
) -> dict[str, Any]:
    """Run the figure's sweeps into ``out/<curve>/`` on top of the swim request ``base``
    (default: the humanoid for 200 frames), write ``NAME.png``, ``NAME.csv`` and
    ``NAME.json`` into ``out`` and return the JSON object: per curve its points (x, the
    swept value, the metric, status, reason)."""
    base = base if base is not None else SwimRequest()
    base = base.replace(overrides=(*fig.overrides, *base.overrides))
    curves = []
    for i, c in enumerate(fig.curves):
        results = run_sweep(base, [c.axis], out / f"curve{i}", workers, cluster, progress)
        curves.append((c, results))
    obj: dict[str, Any] = {
        "figure": fig.name,
        "title": fig.title,
        "x_label": fig.x_label,
        "metric": fig.metric,
        "curves": [
            {"label": c.label, "key": c.axis.key,
             "points": [point(x, r, fig.metric) for x, r in zip(c.x, res, strict=True)]}
            for c, res in curves
        ],
    }  # fmt: skip
    (out / f"{fig.name}.json").write_text(json.dumps(obj, indent=2) + "\n", "utf-8")
    with open(out / f"{fig.name}.csv", "w", encoding="utf-8") as f:
        f.write(f"curve,x,{curves[0][0].axis.key if len(curves) == 1 else 'value'},"
                f"{fig.metric},status\n")  # fmt: skip
        for cv in obj["curves"]:
            for p in cv["points"]:
                y = "" if p["y"] is None else p["y"]
                f.write(f"{cv['label']},{p['x']},{p['value']},{y},{p['status']}\n")
    plot(fig, obj, out / f"{fig.name}.png")
    return obj


def point(x: float, r: PointResult, metric: str) -> dict[str, Any]:
    """One plotted point."""
    y = r.metric(metric) if r.status == "ok" else None
    return {"x": x, "value": r.values[0], "y": y, "status": r.status, "reason": r.reason}


def plot(fig: Figure, obj: dict[str, Any], path: Path) -> None:
    """The figure's PNG: one line per curve, failed points as red crosses on the axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    for cv in obj["curves"]:
        pts = [(p["x"], p["y"]) for p in cv["points"] if p["y"] is not None]
        if pts:
            xs, ys = zip(*pts, strict=True)
            ax.plot(xs, ys, "o-", label=cv["label"])
        bad = [p["x"] for p in cv["points"] if p["y"] is None]
        if bad:
            ax.plot(bad, [0.0] * len(bad), "rx", label=f"{cv['label']}: failed")
    if fig.name == "fig7":
        ax.axvspan(0.029, 0.2, color="0.9", label="the paper's range")
    if fig.log_x:
        ax.set_xscale("log")
    ax.set_xlabel(fig.x_label)
    ax.set_ylabel(fig.y_label)
    ax.set_title(fig.title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    f.savefig(path, dpi=100)
    plt.close(f)


def shape(obj: dict[str, Any], curve: int = 0) -> list[float]:
    """The metric of a curve's points in order (NaN where a point failed)."""
    return [math.nan if p["y"] is None else float(p["y"]) for p in obj["curves"][curve]["points"]]


def figure_dir(name: str, out: Path | None) -> Path:
    """Where figure ``name`` is written: ``out``, else ``runs/figure-NAME-<UTC time>``;
    InputError for one that holds files already."""
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    out = out if out is not None else Path("runs") / f"figure-{name}-{stamp}"
    if out.is_dir() and any(out.iterdir()):  # a file there: the caller's check_out_dir says so
        raise InputError(str(out), "out", "exists and is not an empty directory")
    return out


def figure_lines(fig: Figure, obj: dict[str, Any], out: Path) -> list[str]:
    """The figure's curves as text, point by point (failed points with their reason), then
    where its plot is."""
    lines = []
    for cv in obj["curves"]:
        lines.append(f"{cv['label']}  ({fig.x_label} -> {fig.y_label})")
        for p in cv["points"]:
            y = "failed: " + str(p["reason"]) if p["y"] is None else f"{p['y']:.4f}"
            lines.append(f"  {p['x']:>10.4g}  {y}")
    lines.append(f"plot        {out / (fig.name + '.png')}")
    return lines
