"""Parameter sweeps: many ``dynswim swim`` runs of the twin over config values, run in
parallel on local worker processes or on a Dask distributed cluster.

A sweep is a base ``swim`` argument list plus a grid of axes (a config key by dotted path and
its values); every point of the grid is one run, ``--set KEY=VALUE`` per axis, written to its
own run directory under the sweep directory. A worker process runs many points, so the
imports, the numba kernels and the first model build are paid once per worker.

Python callers (the figure commands, notebooks) use :func:`run_sweep`; the ``dynswim sweep``
verb (``controller/cli/sweep.py``) is a thin layer over it.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import itertools
import json
import math
import multiprocessing
import os
import re
import signal
import tempfile
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any, Literal

import yaml

from controller.errors import InputError

Scale = Literal["lin", "log", "values"]
METRICS = ("forward_m", "displacement_m", "mean_speed_mps")  # per point in the JSON object
CSV_METRICS = (
    "forward_m", "lateral_m", "vertical_m", "displacement_m", "mean_speed_mps",
    "heading_change_deg", "mean_power_w", "cost_of_transport", "stroke_cycles", "sim_time_s",
    "wall_time_s",
)  # fmt: skip
SIGNIFICANT_DIGITS = 12  # generated values are rounded to this (0.1 + 0.05 shows as 0.15)
# Workers are forked from a forkserver that has imported MuJoCo, numba and the other heavy
# libraries once (PRELOAD): about as quick to start as 'fork' (measured on the shared 2-core
# machine, a 2-worker sweep of two 1-frame points: forkserver 1.8-3.0 s, fork 1.6-3.2 s,
# spawn 3.0-4.6 s) without forking a caller that may hold threads (the progress bar's, a
# notebook's) or MuJoCo/numba state. dynswim's own modules are not preloaded: the server
# does not get the caller's sys.path (before Python 3.13), the workers do, so they import
# the same dynswim as the caller.
START_METHOD = "forkserver"
PRELOAD = ("numpy", "mujoco", "numba", "pydantic", "yaml")
# Options of ``swim`` that the sweep owns (each point's run directory, JSON output).
_OWN = frozenset({"out", "json", "run", "verb", "help", "quiet", "verbose", "command_line"})


@dataclass(frozen=True)
class Axis:
    """One swept config key (dotted path, as ``--set`` takes it) and its values in order.

    ``scale`` says how the values were made: ``lin`` / ``log`` spaced between two bounds, or
    ``values`` given one by one; the plot uses it for its x axis.
    """

    key: str
    values: tuple[Any, ...]
    scale: Scale = "values"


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


# -- the grid ---------------------------------------------------------------------------------


def linear(start: float, stop: float, n: int) -> tuple[float, ...]:
    """``n`` evenly spaced values from ``start`` to ``stop`` inclusive (``n == 1``: start)."""
    _check_bounds(start, stop, n)
    if n == 1:
        return (float(start),)
    step = (stop - start) / (n - 1)
    inner = (_round(start + i * step) for i in range(1, n - 1))
    return (float(start), *inner, float(stop))


def logarithmic(start: float, stop: float, n: int) -> tuple[float, ...]:
    """``n`` values from ``start`` to ``stop`` inclusive, evenly spaced in log; both > 0."""
    _check_bounds(start, stop, n)
    if start <= 0 or stop <= 0:
        raise InputError("argument", "--scale", "log needs START and STOP above 0")
    if n == 1:
        return (float(start),)
    a, b = math.log(start), math.log(stop)
    inner = (_round(math.exp(a + (b - a) * i / (n - 1))) for i in range(1, n - 1))
    return (float(start), *inner, float(stop))


def parse_values(text: str, key: str) -> tuple[Any, ...]:
    """A comma-separated list of values, each read as YAML like ``--set`` reads it
    (``0.1,0.2``, ``stokes,quadratic``, ``[0,0,0],[0.1,0,0]``: commas inside brackets,
    braces or quotes do not split)."""
    items = _split_top_level(text)
    if not items or any(not s.strip() for s in items):
        raise InputError("argument", key, f"values {text!r}: expected a,b,c with no empty item")
    out = []
    for s in items:
        try:
            out.append(yaml.safe_load(s))
        except yaml.YAMLError:
            raise InputError("argument", key, f"value {s!r} is not valid YAML") from None
    return tuple(out)


_RANGE = re.compile(r"^(?P<start>[^:]+):(?P<stop>[^:]+):(?P<n>[^:]+)(:(?P<scale>[a-z]+))?$")


def parse_axis(spec: str) -> Axis:
    """``KEY=START:STOP:N[:lin|:log]`` (N values between two bounds) or ``KEY=a,b,c``."""
    key, sep, rest = spec.partition("=")
    key = key.strip()
    if not sep or not key or not rest:
        raise InputError("--sweep", spec, "expected KEY=START:STOP:N[:log] or KEY=a,b,c")
    m = _RANGE.match(rest.strip())
    pair = rest.split(":")
    if m is None and len(pair) == 2 and all(_number(x) is not None for x in pair):
        raise InputError("--sweep", key, f"{rest!r}: expected START:STOP:N[:log]")
    if m is None or _number(m["start"]) is None or _number(m["stop"]) is None:
        return Axis(key, parse_values(rest, f"--sweep {key}"))
    start, stop = _number(m["start"]), _number(m["stop"])
    assert start is not None and stop is not None
    if not m["n"].strip().isdigit():
        raise InputError("--sweep", key, f"N {m['n']!r} must be a whole number >= 1")
    scale = m["scale"] or "lin"
    if scale not in ("lin", "log"):
        raise InputError("--sweep", key, f"scale {scale!r} must be lin or log")
    n = int(m["n"])
    values = linear(start, stop, n) if scale == "lin" else logarithmic(start, stop, n)
    return Axis(key, values, "lin" if scale == "lin" else "log")


def grid_points(grid: Sequence[Axis]) -> list[tuple[Any, ...]]:
    """Every combination of the axes' values, the first axis varying slowest."""
    return list(itertools.product(*(a.values for a in grid)))


def format_value(value: Any) -> str:
    """``value`` as YAML text that ``--set`` reads back to the same value (``1e-05`` would
    read as a string; this gives ``1.0e-05``)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=math.inf)
    return text.removesuffix("\n").removesuffix("\n...").strip()


# -- checking a sweep before anything runs -----------------------------------------------------


def normalize_argv(base_argv: Sequence[str]) -> list[str]:
    """The base ``swim`` arguments checked and rewritten for workers: every file path made
    absolute (a worker may run elsewhere). InputError for what a sweep cannot take: a backend
    other than the twin, ``--out`` or ``--json`` (the sweep sets them per point)."""
    ns = parse_swim(base_argv)
    if ns.out is not None:
        raise InputError("argument", "--out", "the sweep sets each point's run directory")
    if ns.json:
        raise InputError("argument", "--json", "the sweep reads each point's summary itself")
    if ns.backend != "twin":
        raise InputError("argument", "--backend", f"sweeps run on the twin only, not {ns.backend}")
    for dest, value in vars(ns).items():  # --robot, --poses, --waypoints, ...
        if isinstance(value, Path):
            setattr(ns, dest, value.resolve())
    return swim_argv(ns)


def check_sweep(base_argv: Sequence[str], grid: Sequence[Axis]) -> None:
    """Raise InputError (one line, exit 2) for a sweep that cannot run: bad base options
    (robot, poses, ``--set``, duration, steering, fault options), no axis, a key named
    twice, an axis without values, or a key the config does not have (checked by loading
    the config with the key at its first value). A value the schema rejects is not an error
    of the sweep: that point fails with the reason."""
    from controller.cli.common import config_from_args
    from controller.cli.faults import any_faults, faults_from_args
    from controller.cli.swim import duration_from_args, steering_from_args
    from controller.config.schema import config_dict, load_config
    from controller.stroke.pose_graph import load_pose_graph

    if not grid:
        raise InputError("argument", "KEY", "nothing to sweep: give KEY and values or --sweep")
    keys = [a.key for a in grid]
    for key in keys:
        if keys.count(key) > 1:
            raise InputError("argument", key, "swept twice (one axis per key)")
    for axis in grid:
        if not axis.values:
            raise InputError("argument", axis.key, "has no values")
    ns = parse_swim(normalize_argv(base_argv))
    if ns.port is not None:
        raise InputError("argument", "--port", "the twin backend has no port")
    if any_faults(faults_from_args(ns)):
        raise InputError("argument", "--fault", "fault injection needs --backend mock")
    config = config_from_args(ns)
    graph = load_pose_graph(ns.poses, config.robot, config.variation.stroke_time_scale)
    duration_from_args(ns)
    steering_from_args(ns, config, graph)  # --turn, --target, --waypoints, --calibration
    resolved = config_dict(config)
    for axis in grid:
        if not _has_path(resolved, axis.key):
            first = f"{axis.key}={format_value(axis.values[0])}"
            load_config(ns.robot, (*ns.overrides, first))  # unknown key: InputError names it


# -- running -------------------------------------------------------------------------------


def run_sweep(
    base_argv: Sequence[str],
    grid: Sequence[Axis],
    out: Path,
    workers: int | None = None,
    cluster: str | None = None,
    progress: bool = True,
    on_point: Callable[[PointResult], None] | None = None,
) -> list[PointResult]:
    """Run every point of ``grid`` on top of the ``swim`` arguments ``base_argv`` (twin only;
    no ``--out``/``--json``) and return the results in grid order, failed points included.

    Each point's run directory is ``out/points/NNN``. ``workers``: local worker processes
    (default: every core, at most one per point). ``cluster``: a Dask scheduler address
    (``tcp://host:8786``); the workers must see ``out`` and the config files at the same
    paths (a shared filesystem) and have dynswim installed. ``progress``: a progress bar on
    stderr. ``on_point`` is called in the caller's process as each point finishes.
    Bad input raises InputError before anything is written; a point that fails, raises or
    is given a value the schema rejects is returned failed with its reason.
    """
    argv = normalize_argv(base_argv)
    check_sweep(argv, grid)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise InputError(str(out), "--out", "exists and is not an empty directory")
    points = grid_points(grid)
    keys = [a.key for a in grid]
    out = out.resolve()
    tasks = [
        (argv, [f"{k}={format_value(v)}" for k, v in zip(keys, vals, strict=True)],
         str(out / "points" / f"{i:03d}"))
        for i, vals in enumerate(points)
    ]  # fmt: skip
    client = _connect(cluster) if cluster is not None else None
    (out / "points").mkdir(parents=True, exist_ok=True)
    results: list[PointResult | None] = [None] * len(points)

    def done(i: int, outcome: dict[str, Any]) -> None:
        summary = outcome["summary"]
        run_dir = tasks[i][2] if summary is not None else None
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


def run_point(base_argv: Sequence[str], overrides: Sequence[str], out_dir: str) -> dict[str, Any]:
    """Run one point in this process: ``swim BASE --set OVERRIDE... --out OUT_DIR``. Returns
    ``{"status", "reason", "summary"}``; never raises (bad input at this value, a failed
    start-up or an exception is a failed point with its reason). Once a run here was
    interrupted (the sweep's Ctrl-C), later points are not run."""
    global _stopping
    if _stopping:
        return _failed(NOT_RUN)
    warm_up(base_argv)
    from controller.cli.swim import EXIT_INTERRUPTED, execute

    argv = [*base_argv, *(a for o in overrides for a in ("--set", o)), "--out", out_dir, "--json"]
    try:
        args = parse_swim(argv)
        args.command_line = ["dynswim", "swim", *argv]
        code, summary = execute(args)
        _stopping = code == EXIT_INTERRUPTED
    except InputError as exc:
        return _failed(f"bad input: {exc}")
    except Exception as exc:  # a point's crash must not stop the sweep: report it
        return _failed(f"{type(exc).__name__}: {exc}")
    return {"status": summary["status"], "reason": summary["reason"], "summary": summary}


_warm = False
_stopping = False  # a worker stops taking points once the sweep is interrupted
NOT_RUN = "not run: the sweep was interrupted"


def warm_up(base_argv: Sequence[str]) -> None:
    """Pay this process's start-up once: imports, the model build and the numba kernels
    (loaded from their cache or compiled), by a run of a few ticks of the base arguments in a
    scratch directory. Later calls return at once. Never raises."""
    global _warm
    if _warm:
        return
    _warm = True
    from controller.cli.swim import execute

    # a bad base config shows in the points themselves
    with tempfile.TemporaryDirectory(prefix="dynswim-warm-") as tmp, contextlib.suppress(Exception):
        execute(parse_swim([*base_argv, "--seconds", "0.02", "--out", tmp, "--json"]))


def _worker_init(base_argv: Sequence[str]) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    signal.signal(signal.SIGTERM, _stop)  # between points; a run handles it itself
    warm_up(base_argv)


def _stop(signum: int, frame: FrameType | None) -> None:
    global _stopping
    _stopping = True


def _on_local(
    tasks: list[tuple[list[str], list[str], str]],
    workers: int,
    finished: Callable[[int, dict[str, Any]], None],
) -> None:
    ctx = multiprocessing.get_context(START_METHOD)
    if START_METHOD == "forkserver":
        ctx.set_forkserver_preload(list(PRELOAD))
    pool = ProcessPoolExecutor(workers, mp_context=ctx, initializer=_worker_init,
                               initargs=(tasks[0][0],))  # fmt: skip
    futures: dict[Future[dict[str, Any]], int] = {}
    others = set(multiprocessing.active_children())
    reported: set[int] = set()
    try:
        futures = {pool.submit(run_point, *t): i for i, t in enumerate(tasks)}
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
    tasks: list[tuple[list[str], list[str], str]],
    finished: Callable[[int, dict[str, Any]], None],
) -> None:
    from distributed import as_completed as dask_completed

    futures = [client.submit(run_point, *t, pure=False) for t in tasks]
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
            "argument", "--cluster", "needs dask distributed: pip install 'dynswim[sweep]'"
        ) from None
    try:
        return Client(address, timeout="10s")  # type: ignore[no-untyped-call]
    except (OSError, TimeoutError, ValueError) as exc:  # unreachable, or not an address
        raise InputError("argument", "--cluster", f"cannot reach {address}: {exc}") from None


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


# -- what a sweep writes ---------------------------------------------------------------------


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


# -- argv helpers ---------------------------------------------------------------------------


def swim_parser() -> argparse.ArgumentParser:
    """A fresh ``swim`` parser (the same options as ``dynswim swim``)."""
    from controller.cli import swim
    from controller.cli.parsing import Parser

    root = Parser(prog="dynswim", add_help=False)
    verbs = root.add_subparsers(parser_class=Parser)
    swim.add_parser(verbs)
    parser: argparse.ArgumentParser = verbs.choices["swim"]
    return parser


def parse_swim(argv: Sequence[str]) -> argparse.Namespace:
    """Parse ``swim`` arguments (without the verb) as ``dynswim swim`` does."""
    from controller.cli.main import build_parser

    return build_parser().parse_args(["swim", *argv])


def swim_argv(ns: argparse.Namespace) -> list[str]:
    """The ``swim`` arguments that give back the swim options of ``ns`` (a namespace from
    ``swim`` or from ``sweep``, which takes every swim option); the sweep's own (``--out``,
    ``--json``) are left out. Only options that differ from their defaults are written."""
    argv: list[str] = []
    parser = swim_parser()
    for action in parser._actions:
        if not action.option_strings or action.dest in _OWN or not hasattr(ns, action.dest):
            continue
        value, opt = getattr(ns, action.dest), action.option_strings[-1]
        if value == action.default:
            continue
        if isinstance(action, argparse._StoreTrueAction):
            argv.append(opt)
        elif isinstance(action, argparse._AppendAction):
            for item in value:
                argv += [opt, str(item)]
        else:
            argv += [opt, repr(value) if isinstance(value, float) else str(value)]
    back = parser.parse_args(argv)
    for action in parser._actions:
        d = action.dest
        if action.option_strings and d not in _OWN and hasattr(ns, d):
            assert getattr(back, d) == getattr(ns, d), f"swim option {d} did not round-trip"
    return argv


def _has_path(data: Any, key: str) -> bool:
    node = data
    for part in key.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return False
    return True


def _split_top_level(text: str) -> list[str]:
    items, depth, quote, cur = [], 0, "", ""
    for ch in text:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            items.append(cur)
            cur = ""
            continue
        cur += ch
    items.append(cur)
    return items


def _check_bounds(start: float, stop: float, n: int) -> None:
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise InputError("argument", "START STOP", "must be finite numbers")
    if n < 1:
        raise InputError("argument", "--points", f"{n} must be at least 1")


def _round(x: float) -> float:
    return float(f"{x:.{SIGNIFICANT_DIGITS}g}")


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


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


def now_stamp() -> str:
    """UTC time as ``YYYYmmdd-HHMMSS`` (the default sweep directory's name)."""
    return time.strftime("%Y%m%d-%H%M%S", time.gmtime())
