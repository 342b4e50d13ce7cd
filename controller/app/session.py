"""The swim session: one :class:`SwimRequest` checked, run on its backend and recorded.

The session owns what a run needs around the control loop: the run directory (config,
poses, telemetry, log, summary), SIGINT/SIGTERM as an orderly stop (torque off, the record
written whole), the scheduling priority of a bus run, the frozen start-up garbage, the
summary and the views made afterwards. The CLI, sweeps, figures and ``controller.api`` all
run swims through it.
"""

from __future__ import annotations

import gc
import json
import logging
import math
import os
import sys
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from controller.app import signals
from controller.app.backends import BACKENDS, POSE_SOURCES, Rig, build_rig
from controller.app.health import LinkWatch, link_report, link_state, verdict
from controller.app.inputs import load_inputs
from controller.app.priority import raise_priority, restore_priority
from controller.app.request import REQUEST, SwimRequest
from controller.app.signals import interrupts_as_keyboard_interrupt, interrupts_held
from controller.app.steering import PilotFactory, steering_for
from controller.app.summary import (
    bus_health,
    course_summary,
    flood_named,
    held_ticks,
    make_summary,
    progress_line,
)
from controller.app.views import make_views, view_request
from controller.config.schema import Config, config_dict
from controller.config.yamlio import load_yaml
from controller.errors import HardwareFault, InputError
from controller.records import messages as talk
from controller.records.lock import RunDirLock, check_not_in_use, lock_run_dir, only_stale_lock
from controller.records.provenance import column_schema, provenance, uniform
from controller.records.writer import (
    RecordError,
    TelemetryWriter,
    cannot_write_in,
    disk_problem,
    new_run_dir,
    release,
    reserve,
    write_summary,
    write_yaml,
)
from controller.steering.pilot import Pilot
from controller.steering.rotation import RotationLayer
from controller.steering.teleop import TeleopPilot
from controller.steering.trajectory import WaypointPilot
from controller.stroke.loop import LoopResult, run_loop, telemetry_columns
from controller.stroke.pd import PDGains
from controller.stroke.pose_graph import PoseGraph, PoseGraphRunner, load_pose_graph

log = talk.log
MAX_RUN_S = 30 * 86400.0  # s: a longer run is a typo, not an experiment
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_INTERRUPTED = 130


class StartFailed(Exception):
    """Open, prepare or arm failed: the run never started (torque was not enabled)."""


def check_ticks(seconds: float, config: Config) -> None:
    """InputError (naming ``seconds``) unless the run lasts at least one control tick and
    at most :data:`MAX_RUN_S`."""
    if not (math.isfinite(seconds) and seconds > 0):
        raise InputError(REQUEST, "seconds", "must be a positive number")
    period = 1.0 / config.control.rate_hz
    if seconds < period * (1 - 1e-9):
        raise InputError(REQUEST, "seconds", f"{seconds:g} s is shorter than one control "
                         f"period ({period:g} s at control.rate_hz)")  # fmt: skip
    if seconds > MAX_RUN_S:
        raise InputError(REQUEST, "seconds", f"{seconds:g} s is more than {MAX_RUN_S:g} s")


def check_out_dir(path: Path, must_be_new: bool) -> None:
    """InputError unless ``path`` is (or can be made as) an empty directory we may write
    in: not a file, not under a file, not read-only. ``must_be_new=False`` lets ``path``
    hold entries (the ``runs`` base directory)."""
    source = str(path)
    if path.exists() or path.is_symlink():
        if not path.is_dir():
            raise InputError(source, "out", "is a file, not a directory")
        check_not_in_use(path)  # a live run's directory: say so, naming it
        why = cannot_write_in(path)
        if why is not None:
            raise InputError(source, "out", f"directory is not writable ({why})")
        entries = list(path.iterdir())
        if must_be_new and entries and not only_stale_lock(entries):
            raise InputError(source, "out", "directory exists and is not empty")
        return
    parent = path.absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(source, "out", f"{parent} is a file, not a directory")
    why = cannot_write_in(parent)
    if why is not None:
        raise InputError(source, "out", f"cannot create it: {parent} is not writable ({why})")


class SwimSession:
    """One swim: :meth:`run` checks every input (bad input raises InputError before any
    run directory exists), swims, writes the run directory and returns the exit code;
    then :attr:`summary` holds the summary.json object and :attr:`run_dir` the directory.

    ``teleop`` makes the key-steered pilot of a teleop run (its key source is live
    state, not request data)."""

    def __init__(self, request: SwimRequest, teleop: PilotFactory | None = None) -> None:
        self.request = request
        self.teleop = teleop
        self.summary: dict[str, Any] = {}
        self.run_dir: Path | None = None
        self.code: int | None = None
        self.lock: RunDirLock | None = None  # the run directory's, held while it runs

    def run(self) -> int:
        """Swim once; 0 ok, 1 the run failed (the summary says why), 130 interrupted."""
        req = self.request
        if req.backend not in BACKENDS:
            raise InputError(REQUEST, "backend", f"{req.backend!r}: one of "
                             + ", ".join(sorted(BACKENDS)))  # fmt: skip
        if req.pose_source is not None and req.pose_source not in POSE_SOURCES:
            raise InputError(REQUEST, "pose_source", f"{req.pose_source!r}: one of "
                             + ", ".join(POSE_SOURCES))  # fmt: skip
        overrides = req.overrides
        if req.port is not None:
            if not req.port.strip():
                raise InputError(REQUEST, "port", "must name a serial device")
            if req.backend != "dynamixel":
                raise InputError(REQUEST, "port", f"the {req.backend} backend has no port "
                                 "(use `backend` dynamixel)")  # fmt: skip
            overrides = (*overrides, f"bus.port={req.port}")
        if not (math.isfinite(req.fps) and req.fps > 0):
            raise InputError(REQUEST, "fps", "must be a positive number")
        inputs = load_inputs(req.robot, req.poses, overrides, trusted=req.trusted_flow_modules)
        config, poses = inputs.config, inputs.poses
        assert poses is not None
        graph = load_pose_graph(poses, config.robot, config.variation.stroke_time_scale)
        check_ticks(req.seconds, config)
        steering = steering_for(req, config, graph, poses, inputs.robot, self.teleop)
        check_out_dir(req.out or req.runs_dir, must_be_new=req.out is not None)
        views = view_request(req)
        rig = build_rig(req.backend, config, str(inputs.robot), req.pose_source, req.faults)
        try:
            pilot = steering[1] if steering is not None else None
            if isinstance(pilot, WaypointPilot):
                if rig.pose_source is None:
                    raise InputError(REQUEST, "target", f"the {req.backend} backend has no "
                                     "pose source to steer by (configure a tracker)")  # fmt: skip
                pilot.fresh = getattr(rig.pose_source, "fresh", None)
            if views.wanted and rig.pose_source is None:
                raise InputError(REQUEST, views.wanted, f"the {req.backend} backend has no "
                                 "body pose to draw (configure a tracker)")  # fmt: skip
            if isinstance(pilot, TeleopPilot):
                pilot.bus = bus_health(rig.hardware)  # its status line shows the bus's health
            attach = getattr(getattr(pilot, "keys", None), "attach", None)
            viewer = None
            if attach is not None:
                attach(rig.view)  # a key source that shows the twin (teleop with the viewer)
            elif req.viewer:
                from controller.steering.teleop import LiveViewer

                viewer = LiveViewer(rig.view, pace=req.backend == "twin")
                rig.probes.append(viewer)
            try:
                code = self._swim(config, poses, graph, rig, steering)
            finally:
                if viewer is not None:
                    viewer.close()
        finally:
            with interrupts_held() as held:  # what the rig holds is released whole
                rig.close()
                if self.lock is not None:
                    self.lock.release()
        if held:
            code = EXIT_INTERRUPTED
        made = (
            code == EXIT_INTERRUPTED
            or self.summary["ticks"] == 0
            or make_views(Path(self.summary["run_dir"]), views, req.fps)
        )  # after the run and its rig are closed: the views are made from the run directory
        self.code = code if made else EXIT_FAILED  # the video or recording said why on stderr
        return self.code

    def _swim(
        self,
        config: Config,
        poses: Path,
        graph: PoseGraph,
        rig: Rig,
        steering: tuple[RotationLayer, Pilot] | None,
    ) -> int:
        """Write the run directory, run the rig, write the summary (see :meth:`run`)."""
        req = self.request
        duration = req.seconds
        pilot = steering[1] if steering is not None else None
        started = datetime.now(UTC)
        resolved = config_dict(config)
        hw = rig.hardware
        columns = telemetry_columns(hw.joints, rig.probes)
        run_dir = req.out if req.out is not None else req.runs_dir
        try:  # nothing has moved yet: a disk that cannot take the record stops it here
            if req.out is None:
                run_dir = new_run_dir(req.runs_dir, req.backend)
            self.lock = lock_run_dir(run_dir)  # a live run's: InputError, nothing written
            run_dir = self.run_dir = run_dir.resolve()
            reserve(run_dir)  # room for the summary if the disk fills during the run
            write_yaml(run_dir / "config.yaml", resolved)
            write_yaml(run_dir / "poses.yaml", load_yaml(poses))
            (run_dir / "telemetry.schema.json").write_text(
                json.dumps(column_schema(columns), indent=1) + "\n", encoding="utf-8"
            )
            telemetry = TelemetryWriter(run_dir / "telemetry.csv", columns)
        except OSError as exc:
            release(run_dir)
            raise RecordError(f"{disk_problem(Path(exc.filename or run_dir), exc)}; the run "
                              "did not start") from None  # fmt: skip
        run_log = talk.attach_run_log(run_dir)
        bus_backend = req.backend != "twin"
        log.info("%s on %s: %s, stroke %s, %.1f s; run dir %s", config.robot.name, req.backend,
                 req.robot, graph.name, duration, run_dir)  # fmt: skip
        cal_fluid = getattr(pilot, "calibration_fluid", None)
        if cal_fluid is not None and cal_fluid != config.fluid.model:
            log.warning("the steering calibration was measured with fluid %s, this run is %s: "
                        "its turn rates will differ and a course may not converge", cal_fluid,
                        config.fluid.model)  # fmt: skip
        result = LoopResult()
        budget = config.control.degraded_budget

        def link_so_far() -> tuple[dict[str, Any], list[str]]:
            report: dict[str, Any] = rig.report()
            return link_state(report.get("bus"), report.get("tracker"), steered(),
                               held_ticks(pilot), budget)  # fmt: skip

        def steered() -> int:  # a waypoint pilot's decisions: before the first tick, each tick
            return result.ticks + 1 if isinstance(pilot, WaypointPilot) else 0

        watch = LinkWatch(link_so_far, round(config.control.rate_hz))
        interrupted = False
        lifted = None  # the nice value to put back after a bus run
        with interrupts_as_keyboard_interrupt():  # SIGTERM as Ctrl-C, in-process callers too
            try:
                try:
                    log.info("checking the servos" if bus_backend else "building the twin")
                    if signals.pending:  # a signal that an import swallowed: stop first
                        raise KeyboardInterrupt
                    if bus_backend:  # before open: the mock's bus threads inherit it
                        lifted = raise_priority()
                        log.info("scheduling priority: nice %d",
                                 os.getpriority(os.PRIO_PROCESS, 0))  # fmt: skip
                    hw.open()
                    if bus_backend:
                        bridge = getattr(hw, "bridge", hw)  # the mock wraps the real bridge
                        log.debug("servos ok: %s", getattr(bridge, "info", {}))
                    rig.prepare(graph.matrix[graph.initial])
                    gc.collect()  # start-up's garbage now, then none of it scanned in the loop
                    gc.freeze()
                    hw.arm()
                    if bus_backend:
                        log.info("torque ON (Ctrl-C turns it off)")
                    if rig.lead_in_s > 0:
                        log.info("lead-in %.1f s to the first pose", rig.lead_in_s)
                except HardwareFault as exc:
                    raise StartFailed(str(exc)) from exc
                result = run_loop(
                    hw,
                    PoseGraphRunner(graph),
                    PDGains.from_robot(config.robot),
                    duration,
                    telemetry,
                    rig.pose_source,
                    [*rig.probes, watch],
                    rig.mode,
                    rig.lead_in_s,
                    steering,
                    progress=lambda r, t, pose: log.info(progress_line(r, t, duration, pose, rig)),
                    result=result,  # filled as it runs: kept if a second signal cuts it short
                )
                interrupted = result.interrupted
            except StartFailed as exc:
                result.status, result.reason = "failed", f"start-up: {exc}"
            except KeyboardInterrupt:
                interrupted = True
                result.status, result.reason = "failed", "interrupted (Ctrl-C or SIGTERM)"
            finally:
                with interrupts_held() as held:  # a further signal waits for torque off
                    hw.close()
                    if bus_backend:
                        log.info("torque off")
                    telemetry.close()
                    if telemetry.error is not None and result.status == "ok":
                        result.status, result.reason = "failed", f"telemetry: {telemetry.error}"
                    gc.unfreeze()
                    restore_priority(lifted)
                    log.debug("telemetry: %d ticks in %s", result.ticks, run_dir / "telemetry.csv")
            if held and not interrupted:
                interrupted = True
                if result.status == "ok":
                    result.status, result.reason = "failed", "interrupted (Ctrl-C or SIGTERM)"
            with interrupts_held() as held:  # and for the run record
                summary = make_summary(
                    result, req.backend, run_dir, graph.cycle_period, config.robot.total_mass_kg
                )
                summary.update(rig.info)
                summary.update(course_summary(pilot, result.sim_time_s))
                summary.update(rig.report())
                link = link_report(summary.get("bus"), summary.get("tracker"), steered(),
                                   held_ticks(pilot), budget)  # fmt: skip
                summary["link"] = link
                result.status, result.reason = verdict(result.status, result.reason, link)
                summary["status"], summary["reason"] = result.status, result.reason
                summary["reason"] = result.reason = flood_named(summary)
                command = list(req.command_line) or sys.argv[1:]
                summary.update(provenance(command, resolved, started))
                self.summary = summary
                try:
                    log.log(logging.INFO if result.status == "ok" else logging.WARNING,
                            "run %s%s", result.status,
                            f": {result.reason}" if result.reason else "")  # fmt: skip
                    talk.detach(run_log)  # the log's last lines, before the ballast goes
                    write_summary(run_dir / "summary.json", uniform(summary))
                except RecordError as exc:
                    raise RecordError(
                        f"{exc}; the run {result.status}"
                        + (f" ({result.reason})" if result.reason else "")
                    ) from None
        if interrupted or held:
            return EXIT_INTERRUPTED
        return EXIT_OK if result.status == "ok" else EXIT_FAILED


def swim(request: SwimRequest, teleop: PilotFactory | None = None) -> tuple[int, dict[str, Any]]:
    """Run ``request`` in a session; the exit code and the summary."""
    session = SwimSession(request, teleop)
    code = session.run()
    return code, session.summary
