"""``bus check``: a robot's servos against its config (read only), and how the report is
said (lines or JSON)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from controller.app.backends import require_bus
from controller.app.chores.ports import robot_port
from controller.config.schema import Config
from controller.config.zero import zero_file_for
from firmware_bridge.bus_check import CheckReport, check
from firmware_bridge.bus_rates import rate_text


def check_robot(
    config: Config, robot_path: Path, port: str | None
) -> tuple[CheckReport, str | None]:
    """The report of every configured servo on the robot's port (``port``: ``--port``, see
    :func:`robot_port`), and the zero-offset file the config loaded (None: none);
    InputError for a robot without a bus, HardwareFault when the port fails."""
    bus = require_bus(config, str(robot_path))  # a robot without a bus has nothing to check
    chosen = robot_port(port, bus, "bus check")
    zero_file = zero_file_for(robot_path)
    zero = str(zero_file) if zero_file.exists() else None
    return check(config, chosen), zero


def check_lines(report: CheckReport, zero: str | None) -> list[str]:
    """The port line, the warnings, one line per configured servo, the hint and the verdict.
    Servos that do not answer say where they answer instead."""
    lat = report.latency_timer_ms
    lines = [
        f"port {report.port} at {report.baudrate} baud, USB latency timer "
        f"{'n/a' if lat is None else f'{lat:g} ms'}, zero offsets "
        f"{f'from {zero}' if zero else 'none (no zero-offset file; bus calibrate writes one)'}"
    ]
    lines += [f"warning: {w}" for w in report.warnings]
    if any(s.present for s in report.servos):
        for s in report.servos:
            head = f"id {s.dxl_id:>3} {s.joint:<18} {s.model:<11}"
            if not s.present:
                seen = "; ".join(f"answers at {rate_text(f.baudrate)}" for f in s.elsewhere)
                lines.append(f"{head}  {'; '.join(s.problems)}{f' ({seen})' if seen else ''}")
                continue
            lines.append(
                f"{head} {s.voltage_v:5.1f} V {s.temperature_c:4.0f} °C  zero "
                f"{round(s.zero_offset_deg, 2) + 0.0:+7.2f}°  "
                f"{'ok' if s.ok else '; '.join(s.problems)}"
            )
    else:
        lines.append(
            f"none of the {len(report.servos)} servos answers at {rate_text(report.baudrate)}"
        )
    if report.hint:
        lines.append(report.hint)
    lines.append("all servos ok" if report.ok else "PROBLEMS FOUND")
    return lines


def check_json(report: CheckReport, zero_file: str | None) -> dict[str, Any]:
    """The report as one JSON object (NaN readings as null)."""

    def num(x: float) -> float | None:
        return None if math.isnan(x) else x

    return {
        "ok": report.ok,
        "port": report.port,
        "baudrate": report.baudrate,
        "latency_timer_ms": report.latency_timer_ms,
        "warnings": report.warnings,
        "zero_file": zero_file,
        "hint": report.hint or None,
        "elsewhere": [
            {"baudrate": f.baudrate, "id": f.dxl_id, "model": f.model} for f in report.others
        ],
        "servos": [
            {
                "joint": s.joint,
                "id": s.dxl_id,
                "model": s.model,
                "present": s.present,
                "model_ok": s.model_ok,
                "voltage_v": num(s.voltage_v),
                "temperature_c": num(s.temperature_c),
                "hardware_error": s.hardware_error,
                "torque_on": s.torque_on,
                "zero_offset_deg": s.zero_offset_deg,
                "answers_at": [f.baudrate for f in s.elsewhere],
                "problems": s.problems,
            }
            for s in report.servos
        ],
    }
