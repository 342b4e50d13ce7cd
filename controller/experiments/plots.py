"""Plots of one run directory as PNGs: joint tracking, centre-of-mass path, speed, fluid
force, bus timing (``dynswim plot``), and the figure helpers ``compare`` shares. matplotlib
is imported inside the functions: only these plots need it (the optional ``plots``
dependency group)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from controller import extras
from controller.errors import InputError
from controller.records.reader import Run, com_velocity, cycle_period_s, load_run, window_mean

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

PANEL_W, PANEL_H = 3.2, 2.0  # inches of one small panel
DPI = 110


def plot_run(run_dir: Path, out: Path | None) -> list[Path]:
    """Read the run in ``run_dir`` and write every plot its data allow into ``out`` (None:
    ``RUN_DIR/plots``); the files written. InputError (one line) without matplotlib."""
    require_matplotlib("plot")
    r = load_run(run_dir)
    return write_plots(r, out if out is not None else r.path / "plots")


def require_matplotlib(verb: str) -> None:
    """InputError (one line, exit 2) if the optional ``plots`` dependencies are missing."""
    extras.require("plots", verb)


def new_figure(width_in: float, height_in: float) -> Figure:
    """A matplotlib Figure with no GUI and no global state (renders with Agg)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")


def make_dir(out: Path) -> None:
    """Create ``out``; InputError if it cannot be."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise InputError(str(out), "out", "exists and is not a directory") from None
    except OSError as exc:
        raise InputError(str(out), "out", f"cannot create ({exc.strerror})") from None


def save(fig: Figure, path: Path) -> Path:
    """Write ``fig`` as PNG to ``path`` and return it; InputError if it cannot be written."""
    try:
        fig.savefig(path, format="png")
    except OSError as exc:
        raise InputError(str(path), "out", f"cannot write ({exc.strerror})") from None
    return path


def write_plots(r: Run, out: Path) -> list[Path]:
    """Write each plot of :data:`PLOTS` whose data ``r`` has into ``out``; the paths."""
    figures = [(name, build(r)) for name, build in PLOTS]
    make_dir(out)
    return [save(fig, out / name) for name, fig in figures if fig is not None]


def grid(n: int, ncols: int = 4) -> tuple[Figure, list[Axes]]:
    """A figure of ``n`` small panels sharing their time axis; the unused ones hidden."""
    ncols = max(1, min(ncols, n))
    nrows = math.ceil(n / ncols)
    fig = new_figure(PANEL_W * ncols, PANEL_H * nrows + 0.4)
    axes = fig.subplots(nrows, ncols, sharex=True, squeeze=False).ravel().tolist()
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax in axes[max(0, n - ncols) : n]:  # the lowest visible panel of each column
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel("t (s)")
    return fig, axes[:n]


def shade_lead_in(ax: Axes, r: Run) -> None:
    """Grey band over the bus backends' lead-in ramp (before the stroke)."""
    stroke = r.stroke
    if stroke.any() and not stroke.all():
        ax.axvspan(float(r.t[0]), float(r.t[stroke][0]), color="0.85", lw=0, label="lead-in")


def joints_figure(r: Run) -> Figure | None:
    """Desired and actual angle (deg) of every joint over time, one panel each."""
    if not r.joints:
        return None
    fig, axes = grid(len(r.joints))
    for ax, j in zip(axes, r.joints, strict=True):
        shade_lead_in(ax, r)
        ax.plot(r.t, np.degrees(r[f"qdes_{j}"]), color="C1", lw=1.0, label="desired")
        ax.plot(r.t, np.degrees(r[f"q_{j}"]), color="C0", lw=1.0, label="actual")
        ax.set_title(j, fontsize=9)
        ax.tick_params(labelsize=7)
    axes[0].set_ylabel("angle (deg)")
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(f"{r.label}: joint angles, desired vs actual")
    return fig


def path_figure(r: Run) -> Figure | None:
    """Centre-of-mass path, top view (x-y) and side view (x-z), equal aspect, start and
    end marked, targets where the run had any."""
    if not r.has("com_x", "com_y", "com_z"):
        return None
    fig = new_figure(7.0, 7.0)
    top, side = fig.subplots(2, 1)
    targets = None
    if r.has("target_x", "target_y", "target_z"):
        tgt = np.stack([r["target_x"], r["target_y"], r["target_z"]], axis=1)
        tgt = tgt[np.isfinite(tgt).all(axis=1)]
        targets = np.unique(tgt, axis=0)
    x = r["com_x"]
    for ax, (name, y) in zip((top, side), (("y", r["com_y"]), ("z", r["com_z"])), strict=True):
        ok = np.isfinite(x) & np.isfinite(y)
        ax.plot(x[ok], y[ok], color="C0", lw=1.2, label="centre of mass")
        ax.plot(x[ok][0], y[ok][0], "o", color="C2", label="start")
        ax.plot(x[ok][-1], y[ok][-1], "s", color="C3", label="end")
        if targets is not None and len(targets):
            col = 1 if name == "y" else 2
            ax.plot(targets[:, 0], targets[:, col], "x", color="k", ms=8, mew=2, label="target")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (m)")
        ax.set_ylabel(f"{name} (m)")
        ax.grid(alpha=0.3)
    top.set_title("top view")
    side.set_title("side view")
    top.legend(fontsize=8, loc="best")
    fig.suptitle(f"{r.label}: centre-of-mass path")
    return fig


def speed_figure(r: Run) -> Figure | None:
    """Centre-of-mass speed and forward speed (m/s): from finite differences, and averaged
    over one stroke cycle (centred window)."""
    if not r.has("com_x", "com_y", "com_z") or len(r.t) < 3:
        return None
    v = com_velocity(r)
    t = r.t
    speed = np.linalg.norm(v, axis=1)
    forward = v[:, 0]
    fig = new_figure(8.0, 4.0)
    ax = fig.subplots()
    shade_lead_in(ax, r)
    ax.plot(t, speed, color="C0", lw=0.6, alpha=0.45, label="COM speed")
    ax.plot(t, forward, color="C1", lw=0.6, alpha=0.45, label="forward speed")
    period = cycle_period_s(r)
    if period is not None:
        ok = np.isfinite(speed)
        ax.plot(t[ok], window_mean(t[ok], speed[ok], period), color="C0", lw=2.0,
                label=f"COM speed, mean over a cycle ({period:.2f} s)")  # fmt: skip
        ax.plot(t[ok], window_mean(t[ok], forward[ok], period), color="C1", lw=2.0,
                label="forward speed, mean over a cycle")  # fmt: skip
    mean = r.summary.get("mean_speed_mps")
    if isinstance(mean, (int, float)):
        ax.axhline(mean, color="C1", ls="--", lw=1.0, label=f"run mean forward {mean:.3f} m/s")
    ax.axhline(0.0, color="0.5", lw=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("speed (m/s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"{r.label}: speed")
    return fig


def force_figure(r: Run) -> Figure | None:
    """Magnitude of the mean fluid force on each body per tick (N), one panel each."""
    bodies = [b for b in r.bodies if r.has(*(f"drag_{b}_{a}" for a in "xyz"))]
    if not bodies:
        return None
    fig, axes = grid(len(bodies))
    for ax, b in zip(axes, bodies, strict=True):
        f = np.stack([r[f"drag_{b}_{a}"] for a in "xyz"], axis=1)
        ax.plot(r.t, np.linalg.norm(f, axis=1), color="C2", lw=0.9)
        ax.set_title(b, fontsize=9)
        ax.tick_params(labelsize=7)
    axes[0].set_ylabel("|F| (N)")
    fig.suptitle(f"{r.label}: fluid force magnitude per body")
    return fig


def bus_figure(r: Run) -> Figure | None:
    """Bus backends: each cycle's bus time (ms, failed cycles marked) and the running count
    of failed cycles."""
    if not r.has("bus_cycle_ms"):
        return None
    t, ms = r.t, r["bus_cycle_ms"]
    failed = r["bus_failed"] > 0.5 if "bus_failed" in r.columns else np.zeros(len(t), dtype=bool)
    fig = new_figure(8.0, 5.0)
    top, bottom = fig.subplots(2, 1, sharex=True)
    shade_lead_in(top, r)
    top.plot(t, ms, color="C0", lw=0.8, label="read + write")
    top.axhline(float(np.nanmean(ms)), color="C0", ls="--", lw=1.0,
                label=f"mean {np.nanmean(ms):.2f} ms")  # fmt: skip
    if failed.any():
        top.plot(t[failed], ms[failed], "x", color="C3", label="failed cycle")
    top.set_ylabel("bus cycle (ms)")
    top.grid(alpha=0.3)
    top.legend(fontsize=8, loc="best")
    bottom.step(t, np.cumsum(failed), where="post", color="C3")
    bottom.set_ylabel("failed cycles")
    bottom.set_xlabel("t (s)")
    bottom.grid(alpha=0.3)
    bus = r.summary.get("bus")
    detail = ""
    if isinstance(bus, dict):
        detail = ", ".join(
            f"{k} {bus[k]}" for k in ("cycles", "errors", "retries", "overruns") if k in bus
        )
    fig.suptitle(f"{r.label}: bus" + (f" ({detail})" if detail else ""))
    return fig


PLOTS: Sequence[tuple[str, Callable[[Run], Figure | None]]] = (
    ("joints.png", joints_figure),
    ("path.png", path_figure),
    ("speed.png", speed_figure),
    ("fluid_force.png", force_figure),
    ("bus.png", bus_figure),
)
