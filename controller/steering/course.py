"""Reading courses and calibrations: ``--target X,Y,Z``, waypoint files (YAML or CSV), and
the rate-vs-k table that ``dynswim steer calibrate --write`` saves beside a pose file."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Annotated

import numpy as np
from pydantic import Field, StrictFloat

from controller.config.robot import MAX_COORD_M, Frozen
from controller.config.schema import FluidModel
from controller.config.yamlio import load_yaml, read_text_file, validate
from controller.errors import InputError
from controller.steering.primitives import PRIMITIVES
from controller.steering.rotation import K_MAX
from controller.steering.trajectory import Calibration, Waypoint

MAX_WAYPOINTS = 10_000
MAX_RADIUS_M = 100.0
MAX_TARGET_M = MAX_COORD_M  # m from the origin along any axis: far past any tank


def _point(values: list[float], radius: float, source: str, key: str) -> Waypoint:
    if not all(math.isfinite(v) for v in values):
        raise InputError(source, key, "coordinates must be finite numbers (m)")
    if max(abs(v) for v in values) > MAX_TARGET_M:
        raise InputError(source, key, f"coordinates must be within {MAX_TARGET_M:g} m of the "
                         "origin along each axis")  # fmt: skip
    if not (math.isfinite(radius) and 0 < radius <= MAX_RADIUS_M):
        raise InputError(source, key, f"radius must be a number in (0, {MAX_RADIUS_M:g}] m")
    return Waypoint(np.array(values, dtype=float), float(radius))


def parse_target(text: str, radius: float) -> Waypoint:
    """``X,Y,Z`` (m, world frame) from ``--target``."""
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 3:
        raise InputError("argument", "--target", f"{text!r}: expected X,Y,Z in metres")
    return _point(values, radius, "argument", "--target")


class _WaypointSpec(Frozen):
    x: StrictFloat
    y: StrictFloat
    z: StrictFloat
    radius: Annotated[StrictFloat, Field(gt=0, le=MAX_RADIUS_M)] | None = None


class _CourseFile(Frozen):
    waypoints: list[_WaypointSpec] = Field(min_length=1, max_length=MAX_WAYPOINTS)


def load_waypoints(path: Path, default_radius: float) -> list[Waypoint]:
    """A course: YAML ``waypoints: [{x, y, z, radius}]`` or CSV ``x,y,z,radius`` (header
    optional, radius optional), metres, in order."""
    source = str(path)
    if path.suffix.lower() == ".csv":
        return _load_csv(path, default_radius)
    spec = validate(_CourseFile, load_yaml(path), source)
    return [
        _point([w.x, w.y, w.z], w.radius or default_radius, source, f"waypoints[{i}]")
        for i, w in enumerate(spec.waypoints)
    ]


def _load_csv(path: Path, default_radius: float) -> list[Waypoint]:
    source = str(path)
    text = read_text_file(path).removeprefix("\ufeff")  # a spreadsheet's byte-order mark
    rows = [r for r in csv.reader(text.splitlines()) if r and any(c.strip() for c in r)]
    if rows and rows[0][0].strip().lower() == "x":
        rows = rows[1:]
    if not rows:
        raise InputError(source, "-", "no waypoints")
    if len(rows) > MAX_WAYPOINTS:
        raise InputError(source, "-", f"more than {MAX_WAYPOINTS} waypoints")
    out = []
    for i, row in enumerate(rows):
        key = f"row {i + 1}"
        if len(row) not in (3, 4):
            raise InputError(source, key, "expected x,y,z or x,y,z,radius")
        try:
            values = [float(c) for c in row]
        except ValueError:
            raise InputError(source, key, "not a number") from None
        out.append(_point(values[:3], values[3] if len(row) == 4 else default_radius, source,
                          key))  # fmt: skip
    return out


class _CalibrationFile(Frozen):
    robot: str
    fluid_model: FluidModel
    measured_with: str = ""  # the --set overrides of the calibration run
    seconds_per_point: StrictFloat | None = None
    ks: list[StrictFloat] = Field(min_length=2)
    rates: dict[str, list[StrictFloat]]  # deg/s, own direction, one per k
    speeds: dict[str, list[StrictFloat]] = {}  # m/s of the centre of mass, one per k


def calibration_path(poses: Path) -> Path:
    """Where a pose file's calibration lives: beside it, ``NAME.calibration.yaml``."""
    return poses.with_name(poses.stem + ".calibration.yaml")


def load_calibration(path: Path, robot: str) -> tuple[Calibration, str]:
    """The rate-vs-k table and the fluid model it was measured in."""
    source = str(path)
    spec = validate(_CalibrationFile, load_yaml(path), source)
    if spec.robot != robot:
        raise InputError(source, "robot", f"measured on {spec.robot!r}, not {robot!r}")
    ks = np.array(spec.ks)
    if np.any(np.diff(ks) <= 0) or ks[0] != 0 or ks[-1] > K_MAX:
        raise InputError(source, "ks", f"must start at 0 and increase to at most {K_MAX:g}")
    rates = {}
    for prim, row in spec.rates.items():
        if prim not in PRIMITIVES:
            raise InputError(source, f"rates.{prim}", "unknown primitive")
        if len(row) != len(ks) or not all(math.isfinite(v) for v in row):
            raise InputError(source, f"rates.{prim}", "needs one finite rate per k")
        rates[prim] = np.array(row)
    speeds = {}
    for prim, row in spec.speeds.items():
        if prim not in rates:
            raise InputError(source, f"speeds.{prim}", "no rates for this primitive")
        if len(row) != len(ks) or not all(math.isfinite(v) and v >= 0 for v in row):
            raise InputError(source, f"speeds.{prim}", "needs one finite speed >= 0 per k")
        speeds[prim] = np.array(row)
    cal = Calibration(ks, rates, speeds)
    for prim in ("yaw+", "yaw-", "pitch+", "pitch-"):
        if cal.max_rate(prim) <= 0:
            raise InputError(source, f"rates.{prim}", "missing or never above its k = 0 rate: "
                             "the trajectory layer could not steer with it")  # fmt: skip
    return cal, spec.fluid_model
