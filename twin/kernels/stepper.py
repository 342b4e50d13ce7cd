"""Many physics steps in one compiled call.

A control tick of the twin is several physics steps, each ``mj_step1`` -> fluid forces ->
momentum balance -> ``mj_step2`` -> energy books -> momentum correction. Called from Python
every piece pays interpreter and dispatch overhead several times a step; here numba calls
MuJoCo's own C functions (from the ``libmujoco`` shipped in the ``mujoco`` package, the very
library the Python bindings use) and the twin's compiled kernels in one loop, so a tick is
one call. The loop is the same sequence as :meth:`twin.plant.TwinHardware.step`, and a
test holds the two bit-identical.

If the library cannot be loaded (an unusual install), :data:`AVAILABLE` is false and the
twin steps from Python instead.

:func:`run_steps` compiles the fluid, momentum, energy and added-mass kernels into itself;
their cache is keyed by the source of every kernel module (see :mod:`twin.kernels`), so an
edit to any of them recompiles it. ``test_compiled_tick_equals_python_steps`` holds the
compiled tick equal to the Python steps that call the same kernels.
"""

from __future__ import annotations

import glob
import inspect
import os
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from controller.interfaces import F64
from twin.kernels import kernel
from twin.kernels.added_mass import add_to_step, reaction_of_step
from twin.kernels.energy import CORRECTION, book_added, book_step
from twin.kernels.fluid import fluid_forces_kernel
from twin.kernels.momentum import add_impulse, balance, correct, passive_on_root


def _load_libmujoco() -> bool:
    """Make MuJoCo's C symbols resolvable by numba; False if the library is not found."""
    import llvmlite.binding as llvm

    found = sorted(glob.glob(os.path.join(os.path.dirname(mujoco.__file__), "libmujoco.so*")))
    if not found:
        return False
    try:
        llvm.load_library_permanently(found[0])
    except RuntimeError:
        return False
    return llvm.address_of_symbol("mj_step1") is not None


AVAILABLE = _load_libmujoco()

_STEP_SIG = types.void(types.voidptr, types.voidptr)
_mj_step1 = types.ExternalFunction("mj_step1", _STEP_SIG)
_mj_step2 = types.ExternalFunction("mj_step2", _STEP_SIG)
_mj_factor_m = types.ExternalFunction("mj_factorM", _STEP_SIG)


@intrinsic
def _as_pointer(typingctx: Any, addr: Any) -> Any:  # pragma: no cover - compile time
    """int64 address -> void*."""
    if not isinstance(addr, types.Integer):
        return None

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return types.voidptr(addr), codegen


WARNED, NON_FINITE, FINITE = 1, 2, 3


@kernel()
def health(
    qpos: F64, qvel: F64, warnings: Any, dadr: int, target: F64, mass: float, out: F64
) -> int:  # pragma: no cover - compiled
    """What is wrong with the state, if anything: a MuJoCo warning (out[0] = its index), a
    non-finite value, or the fastest relative motion (out[0], m/s or rad/s) - joint rates,
    spin, the root's speed relative to the centre of mass; a body falling or drifting freely
    whole is physics, not a blow-up. Returns WARNED, NON_FINITE or FINITE (then the caller
    compares out[0] with its speed limit)."""
    for i in range(warnings.shape[0]):
        if warnings[i] > 0:
            out[0] = i
            return WARNED
    for x in qpos:
        if not np.isfinite(x):
            return NON_FINITE
    top = 0.0
    for i in range(qvel.shape[0]):
        x = qvel[i]
        if not np.isfinite(x):
            return NON_FINITE
        if dadr <= i < dadr + 3:
            x -= target[3 + i - dadr] / mass
        top = max(top, abs(x))
    out[0] = top
    return FINITE


@kernel()
def run_steps(  # pragma: no cover - compiled
    model_addr: int,
    data_addr: int,
    steps: int,
    h: float,
    fluid: Any,
    mom: Any,
    books: Any,
    d: Any,
    am: Any,
    drag_sum: F64,
    warnings: Any,
    health_out: F64,
) -> int:
    """``steps`` physics steps of a twin whose PD runs as MuJoCo actuators (no servo model,
    no flow to re-evaluate). The tuples hold the arrays of the fluid kernel, the momentum
    keeper, the energy books and the mjData, in the order :func:`twin.tick.pack_tick` packs them.
    Returns :func:`health` of the end state."""
    m_ptr: Any = _as_pointer(model_addr)  # type: ignore[call-arg]
    d_ptr: Any = _as_pointer(data_addr)
    fluid_arrays, kinematics, use_flow, has_fluid = fluid
    drag = fluid_arrays.drag
    (first, last, root, qadr, dadr, mass, weight, target, measured, error, wrench, root_force,
     com, xpos_root, xmat_root, crb_root, mujoco_fluid) = mom  # fmt: skip
    (act_dof, kv, limit, damping, passive_is_fluid, v0, work, effort_sum, power_sum,
     booked) = books  # fmt: skip
    (qpos, qvel, xpos, xmat, xipos, cvel, subtree_com, cinert, crb, xfrc, actuator_force,
     qfrc_actuator, qfrc_passive, qfrc_smooth, qfrc_bias, qfrc_applied,
     qfrc_constraint, cdof, cdof_dot, M) = d  # fmt: skip
    (has_am, am_bodies, A_body, chain, length, index, A_com, accel, reaction,
     impulse) = am  # fmt: skip
    for _ in range(steps):
        _mj_step1(m_ptr, d_ptr)
        if has_fluid:
            fluid_forces_kernel(fluid_arrays, kinematics, use_flow, xfrc)
            for b in range(drag.shape[0]):
                for k in range(3):
                    drag_sum[b, k] += drag[b, k]
        if has_am:
            add_to_step(
                am_bodies, A_body, chain, length, index, subtree_com[root], xpos, xmat, cdof,
                cdof_dot, qvel, M, qfrc_applied, A_com,
            )  # fmt: skip
            _mj_factor_m(m_ptr, d_ptr)
            passive_on_root(qfrc_applied, dadr, xpos[root], xmat[root], root_force)
        elif mujoco_fluid:
            passive_on_root(qfrc_passive, dadr, xpos[root], xmat[root], root_force)
        balance(
            first, last, root, mass, h, cinert, cvel, subtree_com, crb, xpos, xmat, xipos, xfrc,
            weight, root_force, target, measured, error, com, xpos_root, xmat_root, crb_root,
            wrench,
        )  # fmt: skip
        v0[:] = qvel
        _mj_step2(m_ptr, d_ptr)
        book_step(
            h, v0, qvel, act_dof, kv, limit, actuator_force, qfrc_actuator, damping,
            qfrc_passive, qfrc_smooth, qfrc_bias, qfrc_applied, qfrc_constraint,
            passive_is_fluid, work, effort_sum, power_sum,
        )  # fmt: skip
        booked[0] += 1
        if has_am:
            reaction_of_step(am_bodies, chain, length, cdof, A_com, v0, qvel, h, accel, reaction,
                             impulse)  # fmt: skip
            book_added(h, v0, qvel, qfrc_applied, reaction, work)
            add_impulse(impulse, dadr, h, mass, com, xpos_root, xmat_root, target)
        work[CORRECTION] += correct(
            qpos, qvel, qadr, dadr, mass, h, error, target, crb_root, com, xpos_root, xmat_root
        )
    return health(qpos, qvel, warnings, dadr, target, mass, health_out)


def kernels_cached() -> bool:
    """False when numba has no up-to-date cache of the compiled tick (the first run after an
    install or an update compiles it: tens of seconds). Looks at numba's cache index; when
    that cannot be read, says True (nothing to warn about)."""
    try:
        index = Path(run_steps._cache._cache_file._index_path)
        source = Path(inspect.getfile(run_steps.py_func))
        return index.stat().st_mtime >= source.stat().st_mtime
    except FileNotFoundError:
        return False
    except Exception:  # numba's internals moved: nothing to say
        return True
