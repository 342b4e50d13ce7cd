"""Running a sweep: every grid point one swim session of the twin, on local worker
processes or on a Dask distributed cluster, with a progress bar.

A worker process runs many points, so the imports, the numba kernels and the first model
build are paid once per worker.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import tempfile
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any

from controller.app.inputs import load_inputs
from controller.app.request import REQUEST, SwimRequest
from controller.app.session import EXIT_INTERRUPTED, SwimSession, check_ticks
from controller.app.steering import steering_for
from controller.config.schema import config_dict, load_config
from controller.errors import InputError
from controller.experiments.sweep.grid import SWEEP, Axis, format_value, grid_points, has_path
from controller.stroke.pose_graph import load_pose_graph

# Workers are forked from a forkserver that has imported MuJoCo, numba and the other heavy
# libraries once (PRELOAD): about as quick to start as 'fork' (measured on the shared 2-core
# machine, a 2-worker sweep of two 1-frame points: forkserver 1.8-3.0 s, fork 1.6-3.2 s,
# spawn 3.0-4.6 s) without forking a caller that may hold threads (the progress bar's, a
# notebook's) or MuJoCo/numba state. dynswim's own modules are not preloaded: the server
# does not get the caller's sys.path (before Python 3.13), the workers do, so they import
# the same dynswim as the caller.
START_METHOD = "forkserver"
PRELOAD = ("numpy", "mujoco", "numba", "pydantic", "yaml")


@dataclass(frozen=True)
class PointResult:
    """The outcome of one grid point: its values (one per axis, in axis order), ``status``
    ok | failed, the ``reason`` of a failure, the run's summary.json object and its run
    directory (both ``None`` when no run started: a value the config schema rejects)."""

    index: int
    values: tuple[Any, ...]
    status: str
    reason: str | None
    summary: dict[str, Any] | None
    run_dir: str | None

    def metric(self, name: str) -> Any:
        """A summary field of the run (e.g. ``forward_m``, m), ``None`` if it has none."""
        return None if self.summary is None else self.summary.get(name)


def check_sweep(base: SwimRequest, grid: Sequence[Axis]) -> SwimRequest:
    """Raise InputError (one line, exit 2) for a sweep that cannot run: a request a sweep
    cannot take (a backend other than the twin, ``out``, a port, faults, views), bad base
    inputs (robot, poses, overrides, duration, steering), no axis, a key named twice, an
    axis without values, or a key the config does not have (checked by loading the config
    with the key at its first value). A value the schema rejects is not an error of the
    sweep: that point fails with the reason. Returns ``base`` with its files resolved to
    absolute paths (a worker may run elsewhere)."""
    if not grid:
        raise InputError(SWEEP, "axes", "nothing to sweep: give KEY and values or `axes`")
    keys = [a.key for a in grid]
    for key in keys:
        if keys.count(key) > 1:
            raise InputError(SWEEP, key, "swept twice (one axis per key)")
    for axis in grid:
        if not axis.values:
            raise InputError(SWEEP, axis.key, "has no values")
    if base.out is not None:
        raise InputError(REQUEST, "out", "the sweep sets each point's run directory")
    if base.backend != "twin":
        raise InputError(REQUEST, "backend", f"sweeps run on the twin only, not {base.backend}")
    if base.port is not None:
        raise InputError(REQUEST, "port", "the twin backend has no port")
    if base.faults.any():
        raise InputError(REQUEST, base.faults.first_given(), "fault injection needs `backend` mock")
    for name in ("video", "rerun", "viewer"):
        if getattr(base, name):
            raise InputError(REQUEST, name, "a sweep's points make no views")
    inputs = load_inputs(base.robot, base.poses, base.overrides, trusted=base.trusted_flow_modules)
    assert inputs.poses is not None
    config = inputs.config
    graph = load_pose_graph(inputs.poses, config.robot, config.variation.stroke_time_scale)
    check_ticks(base.seconds, config)
    steering_for(base, config, graph, inputs.poses, inputs.robot)  # turn, target, calibration
    resolved = config_dict(config)
    for axis in grid:
        if not has_path(resolved, axis.key):
            first = f"{axis.key}={format_value(axis.values[0])}"
            # an unknown key: InputError names it
            load_config(inputs.robot, (*base.overrides, first), True, base.trusted_flow_modules)
    return base.replace(robot=inputs.robot, poses=inputs.poses).absolute()


def point_request(
    base: SwimRequest, keys: Sequence[str], values: Sequence[Any], out: Path
) -> SwimRequest:
    """The swim of one grid point: ``base`` with ``KEY=VALUE`` overrides added (the
    command line records them as ``--set``) and its run directory ``out``."""
    sets = [f"{k}={format_value(v)}" for k, v in zip(keys, values, strict=True)]
    command = (*base.command_line, *(a for s in sets for a in ("--set", s)))
    return base.replace(overrides=(*base.overrides, *sets), out=out, command_line=command)


def run_sweep(
    base: SwimRequest,
    grid: Sequence[Axis],
    out: Path,
    workers: int | None = None,
    cluster: str | None = None,
    progress: bool = True,
    on_point: Callable[[PointResult], None] | None = None,
) -> list[PointResult]:
    """Run every point of ``grid`` on top of the swim request ``base`` (twin only, no
    ``out``) and return the results in grid order, failed points included.

    Each point's run directory is ``out/points/NNN``. ``workers``: local worker processes
    (default: every core, at most one per point). ``cluster``: a Dask scheduler address
    (``tcp://host:8786``); the workers must see ``out`` and the config files at the same
    paths (a shared filesystem) and have dynswim installed. ``progress``: a progress bar on
    stderr. ``on_point`` is called in the caller's process as each point finishes.
    Bad input raises InputError before anything is written; a point that fails, raises or
    is given a value the schema rejects is returned failed with its reason.
    """
    base = check_sweep(base, grid)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise InputError(str(out), "out", "exists and is not an empty directory")
    points = grid_points(grid)
    keys = [a.key for a in grid]
    out = out.resolve()
    tasks = [point_request(base, keys, vals, out / "points" / f"{i:03d}")
             for i, vals in enumerate(points)]  # fmt: skip
    client = _connect(cluster) if cluster is not None else None
    (out / "points").mkdir(parents=True, exist_ok=True)
    results: list[PointResult | None] = [None] * len(points)

    def done(i: int, outcome: dict[str, Any]) -> None:
        summary = outcome["summary"]
        run_dir = str(tasks[i].out) if summary is not None else None
        r = PointResult(i, points[i], outcome["status"], outcome["reason"], summary, run_dir)
        results[i] = r
        if on_point is not None:
            on_point(r)

    with _Progress(len(points), ", ".join(keys), progress) as bar:

        def finished(i: int, outcome: dict[str, Any]) -> None:
            done(i, outcome)
            bar.advance(outcome["status"] == "ok")

        try:
            if client is not None:
                with client:
                    _on_cluster(client, tasks, finished)
            else:
                n = max(1, min(workers or _cores(), len(tasks)))
                _on_local(tasks, n, finished)
        except KeyboardInterrupt:
            for i, r in enumerate(results):
                if r is None:
                    done(i, _failed(NOT_RUN))
            raise SweepInterrupted([r for r in results if r is not None]) from None
    return [r for r in results if r is not None]


class SweepInterrupted(Exception):
    """Ctrl-C during a sweep; ``results`` has every point, those not run marked failed."""

    def __init__(self, results: list[PointResult]) -> None:
        super().__init__("sweep interrupted")
        self.results = results


def run_point(request: SwimRequest) -> dict[str, Any]:
    """Run one point (a whole swim request, its run directory set) in this process.
    Returns ``{"status", "reason", "summary"}``; never raises (bad input at this value, a
    failed start-up or an exception is a failed point with its reason). Once a run here was
    interrupted (the sweep's Ctrl-C), later points are not run."""
    global _stopping
    if _stopping:
        return _failed(NOT_RUN)
    warm_up(request)
    try:
        session = SwimSession(request)
        code = session.run()
        _stopping = code == EXIT_INTERRUPTED
    except InputError as exc:
        return _failed(f"bad input: {exc}")
    except Exception as exc:  # a point's crash must not stop the sweep: report it
        return _failed(f"{type(exc).__name__}: {exc}")
    summary = session.summary
    return {"status": summary["status"], "reason": summary["reason"], "summary": summary}


_warm = False
_stopping = False  # a worker stops taking points once the sweep is interrupted
NOT_RUN = "not run: the sweep was interrupted"
WARM_UP_S = 0.02  # s of a throwaway run that loads the imports, the model and the kernels


def warm_up(request: SwimRequest) -> None:
    """Pay this process's start-up once: imports, the model build and the numba kernels
    (loaded from their cache or compiled), by a run of a few ticks of ``request`` in a
    scratch directory. Later calls return at once. Never raises."""
    global _warm
    if _warm:
        return
    _warm = True
    # a bad base config shows in the points themselves
    with tempfile.TemporaryDirectory(prefix="dynswim-warm-") as tmp, contextlib.suppress(Exception):
        SwimSession(request.replace(seconds=WARM_UP_S, out=Path(tmp))).run()


def _worker_init(request: SwimRequest) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    signal.signal(signal.SIGTERM, _stop)  # between points; a run handles it itself
    warm_up(request)


def _stop(signum: int, frame: FrameType | None) -> None:
    global _stopping
    _stopping = True


def _on_local(
    tasks: list[SwimRequest],
    workers: int,
    finished: Callable[[int, dict[str, Any]], None],
) -> None:
    ctx = multiprocessing.get_context(START_METHOD)
    if START_METHOD == "forkserver":
        ctx.set_forkserver_preload(list(PRELOAD))
    pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=_worker_init,
                               initargs=(tasks[0],))  # fmt: skip
    futures: dict[Future[dict[str, Any]], int] = {}
    others = set(multiprocessing.active_children())
    reported: set[int] = set()
    try:
        futures = {pool.submit(run_point, t): i for i, t in enumerate(tasks)}
        for fut in as_completed(futures):
            finished(futures[fut], _outcome(fut))
            reported.add(futures[fut])
    except KeyboardInterrupt:
        pool.shutdown(wait=False, cancel_futures=True)
        for child in set(multiprocessing.active_children()) - others:
            child.terminate()  # SIGTERM: a running point ends as interrupted, keeping its data
        for fut, i in futures.items():
            if i not in reported and not fut.cancelled():
                finished(i, _outcome(fut))
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _on_cluster(
    client: Any,
    tasks: list[SwimRequest],
    finished: Callable[[int, dict[str, Any]], None],
) -> None:
    from distributed import as_completed as dask_completed

    futures = [client.submit(run_point, t, pure=False) for t in tasks]
    index = {f.key: i for i, f in enumerate(futures)}
    try:
        for fut in dask_completed(futures):  # type: ignore[no-untyped-call]
            try:
                outcome = fut.result()
            except Exception as exc:  # a worker died under the point
                outcome = _failed(f"{type(exc).__name__}: {exc}")
            finished(index[fut.key], outcome)
    except KeyboardInterrupt:
        client.cancel(futures)
        raise


def _connect(address: str) -> Any:
    try:
        from distributed import Client
    except ImportError:
        raise InputError(
            SWEEP, "cluster", "needs dask distributed: pip install 'dynswim[sweep]'"
        ) from None
    try:
        return Client(address, timeout="10s")  # type: ignore[no-untyped-call]
    except (OSError, TimeoutError, ValueError) as exc:  # unreachable, or not an address
        raise InputError(SWEEP, "cluster", f"cannot reach {address}: {exc}") from None


def _outcome(fut: Future[dict[str, Any]]) -> dict[str, Any]:
    try:
        return fut.result()
    except Exception as exc:  # the worker process died (BrokenProcessPool) or the like
        return _failed(f"{type(exc).__name__}: {exc}")


def _failed(reason: str) -> dict[str, Any]:
    return {"status": "failed", "reason": reason, "summary": None}


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@dataclass
class _Progress:
    """A rich progress bar on stderr (or nothing)."""

    total: int
    label: str
    enabled: bool
    _bar: Any = None
    _task: Any = None
    _failed: int = field(default=0)

    def __enter__(self) -> _Progress:
        if self.enabled:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self._bar = Progress(
                TextColumn("[bold]sweep[/] {task.description}"), BarColumn(),
                MofNCompleteColumn(), TextColumn("{task.fields[failed]} failed"),
                TimeElapsedColumn(), TimeRemainingColumn(), console=Console(stderr=True),
            )  # fmt: skip
            self._bar.start()
            self._task = self._bar.add_task(self.label, total=self.total, failed=0)
        return self

    def advance(self, ok: bool) -> None:
        self._failed += 0 if ok else 1
        if self._bar is not None:
            self._bar.update(self._task, advance=1, failed=self._failed)

    def __exit__(self, *exc: object) -> None:
        if self._bar is not None:
            self._bar.stop()
