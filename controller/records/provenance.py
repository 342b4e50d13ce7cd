"""What makes a run record a lab can file: versions, time, command, config hash, commit, the
same summary keys on every backend, and a schema for the telemetry columns."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from collections.abc import Sequence
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

SCHEMA_VERSION = 2  # summary.json's layout; raised when a key changes meaning or goes away

# keys that only some backends fill: present on every summary, null where not applicable
BACKEND_KEYS = ("fluid_model", "physics_steps_per_tick", "timestep_s", "integrator",
                "energy_j", "port", "bus", "twin_dropped_s", "pose_source", "tracker")  # fmt: skip


def versions() -> dict[str, str | None]:
    """dynswim's and its key packages' versions (None if not installed)."""

    def v(name: str) -> str | None:
        try:
            return version(name)
        except PackageNotFoundError:
            return None

    out = {name: v(name) for name in ("dynswim", "mujoco", "numpy", "numba", "pydantic",
                                      "dynamixel-sdk", "pyserial")}  # fmt: skip
    out["python"] = ".".join(str(x) for x in sys.version_info[:3])
    return out


def git_commit(root: Path | None = None) -> dict[str, Any] | None:
    """The commit of the source tree (or of ``root``) and whether it has uncommitted changes,
    if it is a git clone; the checkout is only read, never written."""
    root = root if root is not None else Path(__file__).resolve().parents[2]
    if not (root / ".git").exists():
        return None
    try:
        # read-only: without optional locks, status does not refresh (rewrite) the index
        env = {**os.environ, "GIT_OPTIONAL_LOCKS": "0"}
        git = ["git", "--no-optional-locks", "-C", str(root)]
        head = subprocess.run([*git, "rev-parse", "HEAD"], capture_output=True, env=env,
                              text=True, timeout=5, check=True).stdout.strip()  # fmt: skip
        status = [*git, "status", "--porcelain", "-uno"]
        dirty = subprocess.run(status, capture_output=True, text=True, timeout=5,
                               env=env).stdout.strip()  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": head, "dirty": bool(dirty)}


def config_hash(config: dict[str, Any]) -> str:
    """sha256 of the resolved config (as written to config.yaml), keys sorted."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def provenance(
    command_line: Sequence[str], config: dict[str, Any], started: datetime
) -> dict[str, Any]:
    """The summary's record of what ran: schema, versions, start (UTC), command, config, git."""
    return {
        "schema_version": SCHEMA_VERSION,
        "dynswim_version": versions()["dynswim"],
        "versions": versions(),
        "started_utc": started.astimezone(UTC).isoformat(timespec="seconds"),
        "command_line": list(command_line),
        "config_sha256": config_hash(config),
        "git": git_commit(),
    }


def uniform(summary: dict[str, Any]) -> dict[str, Any]:
    """The summary with every backend-specific key present (null where not applicable)."""
    for key in BACKEND_KEYS:
        summary.setdefault(key, None)
    return summary


def column_schema(columns: Sequence[str]) -> list[dict[str, str]]:
    """telemetry.schema.json: each column's unit, dtype and meaning."""
    fixed = {
        "t": ("s", "time since the run began (the backend's clock)"),
        "state": ("1", "pose-graph state index (-1 during a lead-in)"),
        "com_x": ("m", "whole-body centre of mass, world x (forward)"),
        "com_y": ("m", "centre of mass, world y (left)"),
        "com_z": ("m", "centre of mass, world z (up)"),
        "heading": ("rad", "heading of the root body's forward axis about world z"),
        "qw": ("1", "root body orientation quaternion, w"),
        "qx": ("1", "root body orientation quaternion, x"),
        "qy": ("1", "root body orientation quaternion, y"),
        "qz": ("1", "root body orientation quaternion, z"),
        "power": ("W", "mechanical power of all joints"),
        "target_x": ("m", "steering target, world x (NaN: none)"),
        "target_y": ("m", "steering target, world y"),
        "target_z": ("m", "steering target, world z"),
        "bus_cycle_ms": ("ms", "the tick's bus read + write time"),
        "bus_failed": ("1", "1 when the tick's bus cycle failed and kept the last good state"),
    }
    prefixes = {
        "k_": ("1", "rotation primitive scale k in [0, 2]"),
        "q_": ("rad", "joint angle"),
        "dq_": ("rad/s", "joint rate"),
        "qdes_": ("rad", "desired joint angle"),
        "tau_": ("N·m", "commanded joint torque (NaN where the PD runs in physics or servos)"),
        "eff_": ("N·m", "measured joint torque"),
        "pow_": ("W", "joint mechanical power"),
        "drag_": ("N", "mean fluid force on the body over the tick, world frame"),
    }
    out = []
    for c in columns:
        unit, meaning = fixed.get(c, ("", ""))
        if not meaning:
            for prefix, (u, m) in prefixes.items():
                if c.startswith(prefix):
                    unit, meaning = u, f"{m}: {c[len(prefix) :]}"
                    break
        out.append({"column": c, "unit": unit, "dtype": "float64", "meaning": meaning})
    return out
