"""Background flow fields u(x, t) in m/s, evaluated at many points at once."""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

from controller.config.fluid import flow_file
from controller.config.schema import Flow
from controller.errors import HardwareFault, InputError
from controller.interfaces import F64

FlowFunction = Callable[[F64, float], F64]


@dataclass(frozen=True)
class FlowField:
    """A flow field: ``velocity(points (N, 3) m, t s) -> (N, 3) m/s``.

    ``steady_uniform`` fields are the same everywhere and always, so the twin evaluates them
    once; ``still`` fields are zero and skipped entirely. ``acceleration(points, t)`` is the
    water's own acceleration Du/Dt = du/dt + (u·grad)u (m/s², the pressure gradient
    -grad p / rho of an inviscid flow); ``None`` where it is zero everywhere.
    """

    velocity: FlowFunction
    still: bool = False
    steady_uniform: bool = False
    acceleration: FlowFunction | None = None


def _unit(v: tuple[float, float, float], key: str, source: str = "config") -> F64:
    a: F64 = np.asarray(v, dtype=np.float64)
    norm = float(np.linalg.norm(a))
    if norm < 1e-12:
        raise InputError(source, f"fluid.flow.{key}", "must not be the zero vector")
    return a / norm


def make_flow(flow: Flow, source: str = "config") -> FlowField:
    """Build the flow field described by ``flow``; ``source`` names the config file in errors."""
    base: F64 = np.asarray(flow.velocity, dtype=np.float64)
    if flow.kind == "still":
        return FlowField(lambda x, t: np.zeros_like(x), still=True, steady_uniform=True)
    if flow.kind == "uniform":
        return FlowField(lambda x, t: np.broadcast_to(base, x.shape).copy(), steady_uniform=True)
    if flow.kind == "shear":
        direction = _unit(flow.shear_direction, "shear_direction", source)
        grad = _unit(flow.gradient_axis, "gradient_axis", source)
        rate = flow.shear_rate

        def shear(x: F64, t: float) -> F64:
            return base + rate * (x @ grad)[:, None] * direction

        def shear_acceleration(x: F64, t: float) -> F64:
            # steady; (u·grad)u = rate (u·g) d, u·g constant along d only if d ⟂ g
            out: F64 = rate * (shear(x, t) @ grad)[:, None] * direction
            return out

        return FlowField(shear, acceleration=shear_acceleration)
    if flow.kind == "vortex":
        args = (flow.center, _unit(flow.axis, "axis", source), flow.circulation,
                flow.core_radius, base)  # fmt: skip
        return FlowField(rankine_vortex(*args), acceleration=rankine_vortex_acceleration(*args))
    assert flow.function is not None
    velocity = _load_function(flow.function, source)
    field = FlowField(velocity, acceleration=material_derivative(velocity))
    check_flow(field, np.zeros((2, 3)), source)  # the twin checks again at its panels
    return field


def check_flow(field: FlowField, points: F64, source: str) -> None:
    """Evaluate ``field`` at ``points`` (N, 3) m at t = 0; InputError naming
    ``fluid.flow.function`` if it raises or returns anything but N finite velocities."""
    try:
        field.velocity(points, 0.0)
    except HardwareFault as exc:
        raise InputError(source, "fluid.flow.function", str(exc)) from None


def rankine_vortex(
    center: tuple[float, float, float],
    axis: F64,
    circulation: float,
    core_radius: float,
    base: F64,
) -> FlowFunction:
    """A Rankine line vortex: solid-body rotation inside ``core_radius``, Γ/(2πr) outside."""
    c = np.asarray(center, dtype=float)
    a = axis / np.linalg.norm(axis)

    def vortex(x: F64, t: float) -> F64:
        d = x - c
        radial = d - (d @ a)[:, None] * a
        r = np.linalg.norm(radial, axis=1)
        r_safe = np.maximum(r, 1e-12)
        speed = np.where(
            r < core_radius,
            circulation * r / (2 * np.pi * core_radius**2),
            circulation / (2 * np.pi * r_safe),
        )
        tangent = np.cross(a, radial) / r_safe[:, None]
        out: F64 = base + speed[:, None] * tangent
        return out

    return vortex


def rankine_vortex_acceleration(
    center: tuple[float, float, float],
    axis: F64,
    circulation: float,
    core_radius: float,
    base: F64,
) -> FlowFunction:
    """Du/Dt (m/s²) of :func:`rankine_vortex`'s steady field, closed form: (u·grad)u with u
    the whole velocity (base flow included). Inside the core grad u is the rotation
    Omega a x (Omega = Γ/(2π R²)); outside, for the radial vector d (length r), the
    derivative along w is Γ/(2π) [a x w / r² - 2 (a x d)(d·w) / r⁴]. With no base flow both
    give the centripetal -u_θ²/r toward the axis."""
    c = np.asarray(center, dtype=float)
    a = axis / np.linalg.norm(axis)
    velocity = rankine_vortex(center, axis, circulation, core_radius, base)
    k = circulation / (2 * np.pi)

    def acceleration(x: F64, t: float) -> F64:
        u = velocity(x, t)
        d = x - c
        radial = d - (d @ a)[:, None] * a
        r2 = np.maximum(np.einsum("ij,ij->i", radial, radial), 1e-24)
        a_cross_u = np.cross(a, u)
        inside = (k / core_radius**2) * a_cross_u
        along = np.einsum("ij,ij->i", radial, u)
        outside = k * (a_cross_u / r2[:, None]
                       - 2 * np.cross(a, radial) * (along / r2**2)[:, None])  # fmt: skip
        out: F64 = np.where((r2 < core_radius**2)[:, None], inside, outside)
        return out

    return acceleration


MATERIAL_STEP_S = 1e-4  # s: the time step of the material derivative's central difference


def material_derivative(velocity: FlowFunction, step: float = MATERIAL_STEP_S) -> FlowFunction:
    """Du/Dt (m/s²) of any flow by one central difference along the water's own path in
    space and time: [u(x + e u, t + e) - u(x - e u, t - e)] / 2e, e = ``step`` (s), which is
    du/dt + (u·grad)u to O(e²). The error is (e/T)² relative, T the flow's time scale
    (its length scale over its speed, or its period): e = 0.1 ms is 1e-6 relative at
    T = 0.1 s (a 1 m/s flow varying over 10 cm), while rounding stays at eps/e ~ 1e-12;
    two evaluations of the field a call, where a difference in each axis takes seven."""

    def acceleration(x: F64, t: float) -> F64:
        u = velocity(x, t)
        ahead = velocity(x + step * u, t + step)
        behind = velocity(x - step * u, t - step)
        out: F64 = (ahead - behind) / (2 * step)
        return out

    return acceleration


def _import(where: str, is_file: bool) -> ModuleType:
    """The module of a flow function: a file run from its path (under a name of its own,
    so two flow files called flow.py do not collide), or an installed module by name. Either
    is trusted code (see :func:`controller.config.fluid.trusted_flow`, which a config has
    passed before it gets here)."""
    if not is_file:
        return importlib.import_module(where)
    path = Path(where)
    name = f"dynswim_flow_{hashlib.sha1(str(path).encode()).hexdigest()[:12]}_{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"{path} is not a Python file")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # what the module defines may look itself up there
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


def _load_function(spec: str, source: str) -> FlowFunction:
    """Load ``path/to/flow.py:function`` (or a trusted ``module:function``) and wrap it so
    that whatever it does at run time (raise, return strings, the wrong shape, NaN) ends the
    run as failed (HardwareFault), with the reason, instead of a traceback or a poisoned
    simulation."""
    module_name, attr, is_file = flow_file(spec)
    try:
        module = _import(module_name, is_file)
    except (Exception, SystemExit) as exc:  # the user's module may raise anything as it loads
        problem = " ".join(f"cannot import {module_name!r}: {type(exc).__name__}: {exc}".split())
        raise InputError(source, "fluid.flow.function", problem) from None
    fn = getattr(module, attr, None)
    if not callable(fn):
        raise InputError(source, "fluid.flow.function", f"{spec!r} is not a callable")

    def checked(x: F64, t: float) -> F64:
        try:
            u = np.asarray(fn(x, t), dtype=float)
        except Exception as exc:  # the user's function may raise anything
            why = " ".join(f"{type(exc).__name__}: {exc}".split())
            raise HardwareFault(f"flow function {spec} at t = {t:g} s: {why}") from None
        if u.shape != x.shape:
            raise HardwareFault(f"flow function {spec} at t = {t:g} s returned shape "
                                f"{u.shape}, expected {x.shape}")  # fmt: skip
        if not np.isfinite(u).all():
            raise HardwareFault(f"flow function {spec} at t = {t:g} s returned NaN or inf")
        return u

    return checked
