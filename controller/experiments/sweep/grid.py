"""A sweep's grid: axes (a config key by dotted path and its values), the values made
between two bounds or read from a list, every combination of them, and each value as the
YAML text a config override reads back.

Errors name the sweep's own fields (``points``, ``scale``, ``axes``) with :data:`SWEEP`
as the source; the CLI spells them as its flags."""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import yaml

from controller.config.yamlio import parse_yaml
from controller.errors import InputError

SWEEP = "sweep"  # the source named by an InputError about a sweep's own fields
Scale = Literal["lin", "log", "values"]
MAX_POINTS = 10_000  # runs in one sweep: days of twin time, more than a lab would ever need
SIGNIFICANT_DIGITS = 12  # generated values are rounded to this (0.1 + 0.05 shows as 0.15)


@dataclass(frozen=True)
class Axis:
    """One swept config key (dotted path, as a config override names it) and its values in order.

    ``scale`` says how the values were made: ``lin`` / ``log`` spaced between two bounds, or
    ``values`` given one by one; the plot uses it for its x axis.
    """

    key: str
    values: tuple[Any, ...]
    scale: Scale = "values"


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
        raise InputError(SWEEP, "scale", "log needs START and STOP above 0")
    if n == 1:
        return (float(start),)
    a, b = math.log(start), math.log(stop)
    inner = (_round(math.exp(a + (b - a) * i / (n - 1))) for i in range(1, n - 1))
    return (float(start), *inner, float(stop))


def parse_values(text: str, key: str) -> tuple[Any, ...]:
    """A comma-separated list of values, each read as YAML like a config override
    (``0.1,0.2``, ``stokes,quadratic``, ``[0,0,0],[0.1,0,0]``: commas inside brackets,
    braces or quotes do not split)."""
    items = _split_top_level(text)
    if not items or any(not s.strip() for s in items):
        raise InputError(SWEEP, key, f"values {text!r}: expected a,b,c with no empty item")
    out = []
    for s in items:
        try:
            out.append(parse_yaml(s))
        except (yaml.YAMLError, ValueError):
            raise InputError(SWEEP, key, f"value {s!r} is not valid YAML") from None
    return tuple(out)


_RANGE = re.compile(r"^(?P<start>[^:]+):(?P<stop>[^:]+):(?P<n>[^:]+)(:(?P<scale>[a-z]+))?$")


def parse_axis(spec: str) -> Axis:
    """``KEY=START:STOP:N[:lin|:log]`` (N values between two bounds) or ``KEY=a,b,c``."""
    key, sep, rest = spec.partition("=")
    key = key.strip()
    if not sep or not key or not rest:
        raise InputError(SWEEP, "axes", f"{spec!r}: expected KEY=START:STOP:N[:log] or KEY=a,b,c")
    m = _RANGE.match(rest.strip())
    pair = rest.split(":")
    if m is None and len(pair) == 2 and all(_number(x) is not None for x in pair):
        raise InputError(SWEEP, key, f"{rest!r}: expected START:STOP:N[:log]")
    if m is None or _number(m["start"]) is None or _number(m["stop"]) is None:
        return Axis(key, parse_values(rest, key))
    start, stop = _number(m["start"]), _number(m["stop"])
    assert start is not None and stop is not None
    if not m["n"].strip().isdigit():
        raise InputError(SWEEP, key, f"N {m['n']!r} must be a whole number >= 1")
    scale = m["scale"] or "lin"
    if scale not in ("lin", "log"):
        raise InputError(SWEEP, key, f"scale {scale!r} must be lin or log")
    n = int(m["n"])
    if not 1 <= n <= MAX_POINTS:  # named by its axis, not by --points
        raise InputError(SWEEP, key, f"N {n} must be between 1 and {MAX_POINTS}")
    values = linear(start, stop, n) if scale == "lin" else logarithmic(start, stop, n)
    return Axis(key, values, "lin" if scale == "lin" else "log")


def check_size(grid: Sequence[Axis]) -> None:
    """InputError (``points``) if the grid holds more than :data:`MAX_POINTS` runs."""
    total = math.prod(len(a.values) for a in grid)
    if total > MAX_POINTS:
        sizes = " x ".join(str(len(a.values)) for a in grid)
        raise InputError(SWEEP, "points", f"{sizes} = {total} runs: at most {MAX_POINTS}")


def grid_points(grid: Sequence[Axis]) -> list[tuple[Any, ...]]:
    """Every combination of the axes' values, the first axis varying slowest (at most
    :data:`MAX_POINTS`: InputError past it)."""
    check_size(grid)
    return list(itertools.product(*(a.values for a in grid)))


def format_value(value: Any) -> str:
    """``value`` as YAML text that a config override reads back to the same value (``1e-05`` would
    read as a string; this gives ``1.0e-05``)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=math.inf)
    return text.removesuffix("\n").removesuffix("\n...").strip()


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
        raise InputError(SWEEP, "start", "START and STOP must be finite numbers")
    if not 1 <= n <= MAX_POINTS:
        raise InputError(SWEEP, "points", f"{n} must be between 1 and {MAX_POINTS}")


def _round(x: float) -> float:
    return float(f"{x:.{SIGNIFICANT_DIGITS}g}")


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def has_path(data: Any, key: str) -> bool:
    """True if ``key`` (dotted path) names an entry of ``data`` (dicts and lists)."""
    node = data
    for part in key.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return False
    return True
