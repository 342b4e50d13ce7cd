"""The fluid section of a config: the drag law acting on every box face and the background flow.

Units: SI unless a comment says otherwise. ``fluid.viscosity`` is the paper's eta in kN·s/m³:
the Stokes-law force on a face of area A (m²) moving at V (m/s) is 1000·eta·A·V newtons.
"""

from __future__ import annotations

import site
import sysconfig
from collections.abc import Collection
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, StrictFloat, StrictInt, model_validator

from controller.config.robot import MAX_COORD_M, Frozen, Vec3
from controller.errors import InputError

FluidModel = Literal["stokes", "quadratic", "mujoco", "none"]
FlowKind = Literal["still", "uniform", "shear", "vortex", "function"]


class Flow(Frozen):
    """Background flow u(x, t) of the fluid (m/s); it is not changed by the swimmer.

    - ``still``: u = 0.
    - ``uniform``: u = velocity.
    - ``shear``: u = velocity + shear_rate · (x · gradient_axis) · shear_direction.
    - ``vortex``: a Rankine line vortex of ``circulation`` (m²/s) about ``axis`` through ``center``
      with core radius ``core_radius``, plus ``velocity``.
    - ``function``: ``function`` = "path/to/flow.py:function" (a file, the path from the
      config file's directory) taking (positions (N, 3) m, t s) and returning velocities
      (N, 3) m/s. The function is code that runs with the controller's rights: a config may
      name only a file; an installed module ("package.module:function") loads only when the
      command line trusts it (``--trust-flow-module package.module``).
    """

    kind: FlowKind = "still"
    """Which flow (see above)."""
    velocity: Vec3 = (0.0, 0.0, 0.0)
    """Uniform part of the flow, m/s (world)."""
    shear_rate: Annotated[StrictFloat, Field(ge=-1e3, le=1e3)] = 0.0
    """``shear``: the flow's gradient, 1/s."""
    shear_direction: Vec3 = (1.0, 0.0, 0.0)
    """``shear``: the direction the sheared flow moves in."""
    gradient_axis: Vec3 = (0.0, 0.0, 1.0)
    """``shear``: the direction along which the flow changes."""
    center: Vec3 = (0.0, 0.0, 0.0)
    """``vortex``: a point on its axis, m (world)."""
    axis: Vec3 = (0.0, 0.0, 1.0)
    """``vortex``: its axis direction (right-handed with a positive circulation)."""
    circulation: Annotated[StrictFloat, Field(ge=-1e4, le=1e4)] = 0.0
    """``vortex``: its circulation, m²/s."""
    core_radius: Annotated[StrictFloat, Field(gt=0, le=MAX_COORD_M)] = 0.2
    """``vortex``: radius of the solid-body core, m."""
    function: str | None = None
    """``function``: "path/to/flow.py:function" (from the config's directory; or a module the
    command line trusts) of (positions (N, 3) m, t s) -> velocities (N, 3) m/s."""

    @model_validator(mode="after")
    def _function_named(self) -> Flow:
        if self.kind == "function" and not self.function:
            raise ValueError("kind 'function' needs function: 'path/to/flow.py:function'")
        if self.function is not None:
            where, _, name = self.function.rpartition(":")
            if not where or not name.isidentifier():
                raise ValueError(f"function {self.function!r} must look like "
                                 "'path/to/flow.py:function'")  # fmt: skip
        return self


def flow_file(spec: str) -> tuple[str, str, bool]:
    """``spec`` ("where:name") split: (where, name, whether ``where`` is a .py file)."""
    where, _, name = spec.rpartition(":")
    return where, name, where.endswith(".py")


def trusted_flow(flow: Flow, config_path: Path, trusted_modules: Collection[str] = ()) -> Flow:
    """``flow`` with a function file made absolute (from ``config_path``'s directory, so a
    run directory's copy of the config still finds it); InputError (naming
    ``fluid.flow.function``) for a missing file or for a module that ``trusted_modules``
    (the command line's ``--trust-flow-module``) does not name. Nothing is imported here."""
    if flow.function is None:
        return flow
    source, key = str(config_path), "fluid.flow.function"
    where, name, is_file = flow_file(flow.function)
    if not is_file:
        if where in trusted_modules:
            return flow
        raise InputError(source, key, f"{where!r} is a module, and a config may name only a "
                         "file (path/to/flow.py:function, from the config's directory): a flow "
                         "function is code that runs with the controller's rights; to run an "
                         f"installed module give --trust-flow-module {where}")  # fmt: skip
    path = Path(where)
    path = (path if path.is_absolute() else config_path.absolute().parent / path).resolve()
    if not path.is_file():
        raise InputError(source, key, f"{path}: no such file")
    home = _installed_code(path)
    if home is not None and str(path) not in trusted_modules:
        raise InputError(source, key, f"{path} is installed code (under {home}), and a config "
                         "may name only a flow file of its own: a flow function is code that "
                         "runs with the controller's rights; to run it give "
                         f"--trust-flow-module {path}")  # fmt: skip
    return flow.model_copy(update={"function": f"{path}:{name}"})


def _installed_code(path: Path) -> Path | None:
    """The installed-code directory ``path`` (resolved) lies under: Python's standard library
    or a site-packages of this interpreter; None for a file of the user's own."""
    homes = {sysconfig.get_paths()[k] for k in ("stdlib", "platstdlib", "purelib", "platlib")}
    homes |= set(site.getsitepackages()) | {site.getusersitepackages()}
    for home in sorted(homes):
        root = Path(home).resolve()
        if path.is_relative_to(root):
            return root
    return None


class Fluid(Frozen):
    """The fluid around the swimmer and the drag law that acts on every box face."""

    model: FluidModel = "stokes"
    """``stokes`` (the paper, F = -eta A V), ``quadratic`` (water: cross-flow pressure and skin
    friction), ``mujoco`` (MuJoCo's ellipsoid model, a baseline) or ``none``."""
    viscosity: Annotated[StrictFloat, Field(ge=0, le=1e4)] = 0.2
    """``stokes``: the paper's eta, kN·s/m³ (a face of area A at V feels 1000·eta·A·V N)."""
    density: Annotated[StrictFloat, Field(ge=0, le=25_000)] = 1000.0
    """Fluid density, kg/m³ (mercury is 13,500): buoyancy, ``quadratic`` and ``mujoco``."""
    drag_coefficient: Annotated[StrictFloat, Field(ge=0, le=100)] = 1.1
    """``quadratic``: pressure drag coefficient Cd of a flat face."""
    body_drag_coefficients: dict[str, Annotated[StrictFloat, Field(ge=0, le=100)]] = {}
    """``quadratic``: Cd per body name, over ``drag_coefficient``."""
    skin_friction: Annotated[StrictFloat, Field(ge=0, le=10)] = 0.004
    """``quadratic``: skin friction coefficient Cf of every wetted face."""
    added_mass: bool = True
    """``quadratic``: the water a face accelerates moves with it (added mass)."""
    dynamic_viscosity: Annotated[StrictFloat, Field(ge=0, le=1e4)] = 0.0009
    """``mujoco``: the fluid's dynamic viscosity, Pa·s."""
    panels: Annotated[StrictInt, Field(ge=1, le=8)] = 2
    """Panels per face edge; each panel has 2 x 2 Gauss points (2: the humanoid's stroke
    within 1% of a converged reference)."""
    buoyancy: bool = True
    """Archimedes force at each box's centre of volume."""
    shield_joined_faces: bool = True
    """Faces glued together at a joint feel no fluid."""
    flow: Flow = Flow()
    """The background flow u(x, t)."""

    @model_validator(mode="after")
    def _mujoco_flow(self) -> Fluid:
        if self.model == "mujoco" and self.flow.kind not in ("still", "uniform"):
            raise ValueError("the mujoco model takes only a still or uniform flow (its wind)")
        return self
