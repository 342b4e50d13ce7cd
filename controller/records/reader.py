"""Reading a run directory back (summary.json, config.yaml, telemetry.csv) and the figures
that ``dynswim plot`` and ``dynswim compare`` draw from it. numpy only: no plotting here."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from controller import extras
from controller.config.yamlio import load_yaml
from controller.errors import InputError
from controller.interfaces import F64
from controller.records.writer import recover_csv

TELEMETRY = "telemetry.csv"
SUMMARY = "summary.json"
CONFIG = "config.yaml"
DRAG_PREFIX = "drag_"


@dataclass(frozen=True)
class Run:
    """One run directory, read back.

    ``columns`` maps every telemetry column name to its values (float64, one per control
    tick, in the units of the telemetry: s, m, rad, rad/s, N·m, W, N, ms). ``joints`` are
    the hinges with both ``q_`` and ``qdes_`` columns, in file order. ``summary`` is
    summary.json (empty if the run was killed before writing one); ``config`` the resolved
    config as written (validate it with ``controller.config.schema.load_config``).
    """

    path: Path
    robot: str
    joints: tuple[str, ...]
    columns: Mapping[str, F64]
    summary: Mapping[str, Any]
    config: Mapping[str, Any]

    def __getitem__(self, name: str) -> F64:
        """The column ``name``; KeyError if the run has none."""
        return self.columns[name]

    @property
    def telemetry(self) -> Any:
        """Every telemetry column as a pandas DataFrame (one row per tick; needs pandas, the
        ``notebook`` extra)."""
        if extras.missing(["pandas"]):
            raise ImportError(
                f"Run.telemetry needs pandas: {extras.install_hint('notebook')} (in a clone: "
                "pip install -e '.[notebook]'); the columns are also in run.columns as numpy "
                "arrays"
            )
        import pandas as pd

        return pd.DataFrame(dict(self.columns))

    def has(self, *names: str) -> bool:
        """True if every column in ``names`` exists and has at least one finite value."""
        return all(n in self.columns and bool(np.isfinite(self.columns[n]).any()) for n in names)

    @property
    def t(self) -> F64:
        """Time of each tick (s, the backend's clock)."""
        return self.columns["t"]

    @property
    def stroke(self) -> NDArray[np.bool_]:
        """Mask of the stroke's ticks (bool): the bus backends' lead-in ramp (state -1) is not."""
        if "state" not in self.columns:
            return np.ones(len(self.t), dtype=bool)
        return np.asarray(self.columns["state"] >= 0)

    def stroke_time(self) -> F64:
        """Time since the stroke began (s) of each stroke tick (see :attr:`stroke`)."""
        t = self.t[self.stroke]
        return np.asarray(t - t[0], dtype=np.float64) if len(t) else t

    @property
    def bodies(self) -> tuple[str, ...]:
        """Bodies with fluid-force columns ``drag_<body>_x/y/z`` (twin runs)."""
        out = []
        for name in self.columns:
            if name.startswith(DRAG_PREFIX) and name.endswith("_x"):
                body = name[len(DRAG_PREFIX) : -2]
                if f"{DRAG_PREFIX}{body}_y" in self.columns and (
                    f"{DRAG_PREFIX}{body}_z" in self.columns
                ):
                    out.append(body)
        return tuple(out)

    @property
    def label(self) -> str:
        """Short name for legends: the directory name and the backend."""
        backend = self.summary.get("backend")
        return f"{self.path.name} ({backend})" if backend else self.path.name


def load_run(path: Path | str) -> Run:
    """Read the run directory ``path``. A missing directory, config.yaml or telemetry.csv,
    or a malformed file, raises InputError naming the file; summary.json may be absent."""
    path = Path(path)
    if not path.exists():
        raise InputError(str(path), "RUN_DIR", "no such run directory")
    if not path.is_dir():
        raise InputError(str(path), "RUN_DIR", "not a directory (expected a run directory)")
    config = load_yaml(path / CONFIG)
    robot = config.get("robot")
    name = robot.get("name") if isinstance(robot, dict) else None
    if not isinstance(name, str) or not name:
        raise InputError(str(path / CONFIG), "robot.name", "missing (not a run's config)")
    recover_csv(path / TELEMETRY)  # a killed run left only its binary rows
    columns = _read_telemetry(path / TELEMETRY)
    joints = tuple(
        c[2:] for c in columns if c.startswith("q_") and f"qdes_{c[2:]}" in columns
    )  # fmt: skip
    return Run(path, name, joints, columns, _read_summary(path / SUMMARY), config)


def _read_summary(path: Path) -> dict[str, Any]:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return {}
    except OSError as exc:
        raise InputError(str(path), "-", f"cannot read file ({exc.strerror})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(str(path), "-", f"not valid JSON at line {exc.lineno}") from None
    if not isinstance(data, dict):
        raise InputError(str(path), "-", "expected a JSON object")
    return data


def _read_telemetry(path: Path) -> dict[str, F64]:
    """The columns of telemetry.csv; InputError for a missing, empty or damaged file."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(str(path), "-", "file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) else "not text"
        raise InputError(str(path), "-", f"cannot read file ({why})") from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise InputError(str(path), "-", "empty file (no header)")
    header = [c.strip() for c in lines[0].split(",")]
    if len(set(header)) != len(header):
        dup = next(c for c in header if header.count(c) > 1)
        raise InputError(str(path), dup, "column appears twice in the header")
    if "t" not in header:
        raise InputError(str(path), "t", "no time column (not a dynswim telemetry file)")
    if len(lines) < 2:
        raise InputError(str(path), "-", "no rows (the run ended before its first tick)")
    if not text.endswith("\n"):
        raise InputError(str(path), f"line {len(lines)}", "incomplete last row (file truncated)")
    try:
        data = np.loadtxt(lines[1:], delimiter=",", dtype=np.float64, ndmin=2)
    except ValueError:
        raise InputError(str(path), *_bad_line(lines, len(header))) from None
    if data.shape[1] != len(header):
        raise InputError(str(path), "line 2", f"{data.shape[1]} fields, header has {len(header)}")
    t = data[:, header.index("t")]
    bad = np.flatnonzero(~np.isfinite(t))
    if len(bad):
        raise InputError(str(path), f"line {bad[0] + 2}", "t is not a number")
    back = np.flatnonzero(np.diff(t) < 0)
    if len(back):
        raise InputError(str(path), f"line {back[0] + 3}", "t goes backwards")
    return {name: np.ascontiguousarray(data[:, i]) for i, name in enumerate(header)}


def _bad_line(lines: list[str], width: int) -> tuple[str, str]:
    """(key, problem) for the first row that is not ``width`` numbers."""
    for n, line in enumerate(lines[1:], start=2):
        fields = line.split(",")
        if len(fields) != width:
            return f"line {n}", f"{len(fields)} fields, header has {width}"
        for f in fields:
            try:
                float(f)
            except ValueError:
                return f"line {n}", f"{f.strip()!r} is not a number"
    return "-", "not a table of numbers"


# --- figures -----------------------------------------------------------------------------


def cycle_period_s(run: Run) -> float | None:
    """The stroke cycle's period (s): from the summary's ``stroke_rate_hz``, else the mean
    time between entries into the stroke's first state (its start included); None if
    neither is known."""
    rate = run.summary.get("stroke_rate_hz")
    if isinstance(rate, (int, float)) and math.isfinite(rate) and rate > 0:
        return 1.0 / float(rate)
    if "state" not in run.columns:
        return None
    state, t = run["state"][run.stroke], run.t[run.stroke]
    if len(state) < 2:
        return None
    entries = np.concatenate((t[:1], t[1:][(state[1:] == state[0]) & (state[:-1] != state[0])]))
    if len(entries) < 2:
        return None
    return float(np.mean(np.diff(entries)))


def window_mean(t: F64, y: F64, width_s: float) -> F64:
    """Mean of ``y(t)`` over the centred window [t - w/2, t + w/2] (trapezoid rule), NaN
    where the window reaches past the data. ``t`` non-decreasing, same units as ``width_s``."""
    out = np.full(len(t), math.nan)
    if len(t) < 2 or not width_s > 0:
        return out
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))))
    half = 0.5 * width_s
    inside = (t - half >= t[0]) & (t + half <= t[-1])
    hi = np.interp(t[inside] + half, t, integral)
    lo = np.interp(t[inside] - half, t, integral)
    out[inside] = (hi - lo) / width_s
    return out


def com_velocity(run: Run) -> F64:
    """Centre-of-mass velocity (m/s, world, shape (N, 3)) by finite differences in time."""
    t = run.t
    com = np.stack([run["com_x"], run["com_y"], run["com_z"]], axis=1)
    if len(t) < 2:
        return np.full_like(com, math.nan)
    keep = np.concatenate(([True], np.diff(t) > 0))  # a repeated time would divide by zero
    v = np.full_like(com, math.nan)
    if keep.sum() >= 2:
        v[keep] = np.gradient(com[keep], t[keep], axis=0)
    return v


def _rms(x: F64) -> float | None:
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x * x))) if len(x) else None


def tracking_rms_deg(run: Run) -> dict[str, float | None]:
    """Per joint, the RMS of q - q_des (deg) over the stroke's ticks (lead-in left out);
    None where no tick has both."""
    mask = run.stroke
    return {j: _rms(np.degrees(run[f"q_{j}"][mask] - run[f"qdes_{j}"][mask])) for j in run.joints}


def joint_difference_rms_deg(a: Run, b: Run) -> tuple[dict[str, float | None], float]:
    """Per joint both runs have, the RMS of q_a - q_b (deg) on a common time base: each
    run's time since its stroke began, over the time both cover, sampled at the finer of
    their tick periods (linear interpolation). Returns the RMS per joint and the common
    time (s)."""
    ta, tb = a.stroke_time(), b.stroke_time()
    common = [j for j in a.joints if j in b.joints]
    if len(ta) < 2 or len(tb) < 2:
        return {j: None for j in common}, 0.0
    end = min(float(ta[-1]), float(tb[-1]))
    step = min(float(np.median(np.diff(ta))), float(np.median(np.diff(tb))))
    if not (end > 0 and step > 0):
        return {j: None for j in common}, 0.0
    grid = np.linspace(0.0, end, max(2, round(end / step) + 1))
    out: dict[str, float | None] = {}
    for j in common:
        qa = np.interp(grid, ta, a[f"q_{j}"][a.stroke])
        qb = np.interp(grid, tb, b[f"q_{j}"][b.stroke])
        out[j] = _rms(np.degrees(qa - qb))
    return out, end


def _mean(values: Mapping[str, float | None]) -> float | None:
    vals = [v for v in values.values() if v is not None]
    return float(np.mean(vals)) if vals else None


def _summary_number(run: Run, key: str) -> float | None:
    v = run.summary.get(key)
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def run_figures(run: Run) -> dict[str, Any]:
    """One run's side of a comparison: identity, distances and speed from its summary
    (m, m/s; None if it has none), tracking RMS per joint and their mean (deg)."""
    tracking = tracking_rms_deg(run)
    return {
        "run_dir": str(run.path),
        "backend": run.summary.get("backend"),
        "status": run.summary.get("status"),
        **{
            k: _summary_number(run, k)
            for k in ("forward_m", "displacement_m", "mean_speed_mps", "sim_time_s")
        },
        "tracking_rms_deg": tracking,
        "tracking_rms_deg_mean": _mean(tracking),
    }


def compare_runs(a: Run, b: Run) -> dict[str, Any]:
    """The figures of ``dynswim compare`` (JSON-ready: None for what cannot be measured).
    Runs of different robots raise InputError naming B's config."""
    if a.robot != b.robot:
        raise InputError(
            str(b.path / CONFIG),
            "robot.name",
            f"{b.robot!r}, but {a.path} is a run of {a.robot!r}: compare runs of one robot",
        )
    diff, common_s = joint_difference_rms_deg(a, b)
    fa, fb = run_figures(a), run_figures(b)

    def delta(key: str) -> float | None:
        x, y = fa[key], fb[key]
        return y - x if x is not None and y is not None else None

    return {
        "robot": a.robot,
        "a": fa,
        "b": fb,
        "forward_m_b_minus_a": delta("forward_m"),
        "mean_speed_mps_b_minus_a": delta("mean_speed_mps"),
        "common_time_s": common_s,
        "joint_diff_rms_deg": diff,
        "joint_diff_rms_deg_mean": _mean(diff),
    }
