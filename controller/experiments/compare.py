"""Two runs of one robot side by side (a mock-bus or tank run against its twin): the
figures (per-joint tracking error, speed, distance, how far apart their joint angles were),
a PNG of them and their table (``dynswim compare``)."""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from controller.experiments.plots import make_dir, new_figure, require_matplotlib, save
from controller.records.reader import Run, compare_runs, cycle_period_s, load_run, window_mean

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def compare(run_a: Path, run_b: Path, out: Path | None) -> dict[str, Any]:
    """Read both runs, compute the figures of :func:`compare_runs` and write the PNG into
    ``out`` (None: ``RUN_A/plots``); the figures, with the PNG's path as ``plot``."""
    require_matplotlib("compare")
    a, b = load_run(run_a), load_run(run_b)
    figures = compare_runs(a, b)
    out = out if out is not None else a.path / "plots"
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", b.path.resolve().name) or "b"
    fig = compare_figure(a, b, figures)
    make_dir(out)
    figures["plot"] = str(save(fig, out / f"compare-{name}.png"))
    return figures


def _f(x: float | None, digits: int = 3) -> str:
    return "n/a" if x is None else f"{x:.{digits}f}"


def compare_lines(fig: dict[str, Any]) -> list[str]:
    """The figures of :func:`compare` as the lines of a table."""
    a, b = fig["a"], fig["b"]
    rows = [
        ("run", Path(a["run_dir"]).name, Path(b["run_dir"]).name, ""),
        ("backend, status", f"{a['backend']}, {a['status']}", f"{b['backend']}, {b['status']}",
         ""),
        ("forward (m)", _f(a["forward_m"]), _f(b["forward_m"]), _f(fig["forward_m_b_minus_a"])),
        ("displacement (m)", _f(a["displacement_m"]), _f(b["displacement_m"]), ""),
        ("speed (m/s)", _f(a["mean_speed_mps"]), _f(b["mean_speed_mps"]),
         _f(fig["mean_speed_mps_b_minus_a"])),
    ]  # fmt: skip
    lines = [f"robot {fig['robot']}"]
    lines.append(f"{'':24} {'A':>20} {'B':>20} {'B - A':>12}")
    for label, x, y, d in rows:
        lines.append(f"{label:24} {x:>20} {y:>20} {d:>12}")
    lines.append(f"{'tracking RMS (deg)':24} {'A':>20} {'B':>20} {'A against B':>12}")
    ta, tb, diff = a["tracking_rms_deg"], b["tracking_rms_deg"], fig["joint_diff_rms_deg"]
    for j in ta:
        lines.append(f"{j:24} {_f(ta[j], 2):>20} {_f(tb.get(j), 2):>20} {_f(diff.get(j), 2):>12}")
    lines.append(
        f"{'mean':24} {_f(a['tracking_rms_deg_mean'], 2):>20} "
        f"{_f(b['tracking_rms_deg_mean'], 2):>20} {_f(fig['joint_diff_rms_deg_mean'], 2):>12}"
    )
    lines.append(
        f"(A against B: RMS of the angle difference over {fig['common_time_s']:.2f} s of "
        "stroke time)"
    )
    lines.append(f"wrote {fig['plot']}")
    return lines


def _bars(ax: Axes, labels: list[str], series: list[tuple[str, list[float | None], str]]) -> None:
    """Grouped horizontal bars, one group per label (None drawn as nothing)."""
    y = np.arange(len(labels), dtype=float)
    h = 0.8 / max(1, len(series))
    for i, (name, values, color) in enumerate(series):
        vals = [np.nan if v is None else v for v in values]
        ax.barh(y + (i - (len(series) - 1) / 2) * h, vals, height=h, color=color, label=name)
    ax.set_yticks(y, labels, fontsize=7)
    ax.invert_yaxis()
    ax.grid(axis="x", alpha=0.3)


def compare_figure(a: Run, b: Run, fig_data: dict[str, Any]) -> Figure:
    """Tracking RMS per joint of both runs, their angle difference per joint, forward
    position and cycle-mean forward speed against stroke time, and the angles of the joint
    where the runs differ most."""
    fig = new_figure(12.0, 11.0)
    gs = fig.add_gridspec(3, 2)
    track, diff = fig.add_subplot(gs[0:2, 0]), fig.add_subplot(gs[0:2, 1])
    dist, worst = fig.add_subplot(gs[2, 0]), fig.add_subplot(gs[2, 1])
    joints = list(a.joints)
    ta, tb = fig_data["a"]["tracking_rms_deg"], fig_data["b"]["tracking_rms_deg"]
    _bars(track, joints, [
        (f"A {a.label}", [ta[j] for j in joints], "C0"),
        (f"B {b.label}", [tb.get(j) for j in joints], "C1"),
    ])  # fmt: skip
    track.set_xlabel("tracking error RMS, q - q_des (deg)")
    track.legend(fontsize=8, loc="best")
    track.set_title("tracking error per joint")
    d = fig_data["joint_diff_rms_deg"]
    common = list(d)
    _bars(diff, common, [("A - B", [d[j] for j in common], "C4")])
    diff.set_xlabel("angle difference RMS, q_A - q_B (deg)")
    diff.set_title(f"A against B, over {fig_data['common_time_s']:.2f} s of stroke time")
    speed_ax = dist.twinx()
    speed_ax.set_ylabel("forward speed, cycle mean (m/s)", fontsize=8)
    for r, color, tag in ((a, "C0", "A"), (b, "C1", "B")):
        t = r.stroke_time()
        if r.has("com_x") and len(t) > 2:
            x = r["com_x"][r.stroke]
            dist.plot(t, x - x[0], color=color, lw=1.2, label=f"{tag} forward")
            period = cycle_period_s(r)
            if period is not None:
                v = window_mean(t, np.gradient(x, t), period)
                speed_ax.plot(t, v, color=color, lw=1.0, ls="--", label=f"{tag} speed")
    dist.set_xlabel("stroke time (s)")
    dist.set_ylabel("forward (m)")
    dist.grid(alpha=0.3)
    lines = dist.get_legend_handles_labels()
    speeds = speed_ax.get_legend_handles_labels()
    dist.legend(lines[0] + speeds[0], lines[1] + speeds[1], fontsize=8, loc="upper left")
    dist.set_title("forward distance (solid) and speed (dashed)")
    measured = {j: v for j, v in d.items() if v is not None}
    if measured:
        j = max(measured, key=lambda k: measured[k])
        for r, color, tag in ((a, "C0", "A"), (b, "C1", "B")):
            t = r.stroke_time()
            worst.plot(t, np.degrees(r[f"q_{j}"][r.stroke]), color=color, lw=1.0,
                       label=f"{tag} q")  # fmt: skip
            worst.plot(t, np.degrees(r[f"qdes_{j}"][r.stroke]), color=color, lw=0.8, ls=":",
                       label=f"{tag} q_des")  # fmt: skip
        worst.set_title(f"{j}: the joint where A and B differ most")
        worst.legend(fontsize=7, loc="best")
    worst.set_xlabel("stroke time (s)")
    worst.set_ylabel("angle (deg)")
    worst.grid(alpha=0.3)
    fig.suptitle(f"{fig_data['robot']}: A {a.label} against B {b.label}")
    return fig
