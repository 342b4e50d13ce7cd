"""Twin accuracy against speed: for each physics step, integrator and drag quadrature, the
forward-distance error of the default run against the converged reference (MuJoCo's RK4 with
the drag at every stage, finer quadrature; ``tests/reference.py``) over the cases the
accuracy tests hold to 1% (eta 0.029, 0.2, 20 and water), and the physics floor's real-time
factor (physics steps in one compiled call, no controller or logging; the fastest of 7
interleaved rounds).

Run from the repository root: ``python bench/twin_tradeoff.py [--quick]``. It prints a table
and, last, one JSON line: a list of rows ``{"step_ms", "integrator", "panels",
"error_pct": {case: %}, "max_error_pct", "floor_factor", "passes_1pct"}``. The Stokes
stiffness rule (``twin.fluid.MAX_DRAG_STIFFNESS``) refuses eta 20 above 0.4 ms; here it is
lifted so the table shows what the refused steps would give.

Not measured through the production tick: RK4 with the drag in the passive callback. Its
accuracy is measured with the reference's own loop, and its cost estimated as a compiled
``mj_step`` under RK4 plus four drag evaluations (what a compiled passive callback would
add), both measured here.
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import mujoco
import numba

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # this checkout's packages (and tests/reference.py)

from twin_speed import drag_only  # noqa: E402 - beside this file

import twin.fluid as twin_fluid  # noqa: E402
from controller.config.schema import load_config  # noqa: E402
from controller.interfaces import JointCommand  # noqa: E402
from controller.stroke.pose_graph import PoseGraphRunner, load_pose_graph  # noqa: E402
from tests.helpers import stroke  # noqa: E402
from tests.reference import reference_com  # noqa: E402
from twin.kernels.stepper import _as_pointer, run_steps  # noqa: E402
from twin.plant import SimulationDiverged, TwinHardware  # noqa: E402

ROBOT = ROOT / "config" / "humanoid.yaml"
POSES = ROOT / "poses" / "breaststroke.yaml"
RUN_S = 200 / 30
CASES = {
    "eta0.029": ("fluid.viscosity=0.029",),
    "eta0.2": (),
    "eta20": ("fluid.viscosity=20",),
    "water": ("fluid.model=quadratic", "fluid.added_mass=false"),
}
GRID = [  # (step ms, integrator, panels)
    (0.4, "Euler", 3), (0.4, "Euler", 2), (0.4, "Euler", 1),
    (0.5, "Euler", 3), (0.5, "Euler", 2),
    (4 / 7, "Euler", 3), (4 / 7, "Euler", 2), (2 / 3, "Euler", 3), (2 / 3, "Euler", 2),
    (0.8, "Euler", 3), (0.8, "Euler", 2),
    (1.0, "Euler", 3), (1.0, "Euler", 2),
    (2.0, "Euler", 3),
    (0.4, "implicitfast", 3), (2 / 3, "implicitfast", 3), (2 / 3, "implicitfast", 2),
    (0.8, "implicitfast", 3), (0.8, "implicitfast", 2), (1.0, "implicitfast", 3),
    (1.0, "implicitfast", 2),
]  # fmt: skip
RK4_GRID = [(1.0, 3), (2.0, 3), (2.0, 2)]
QUICK_GRID = [(0.4, "Euler", 3), (0.8, "Euler", 2)]
TIMED_STEPS = 4000


def _overrides(step_ms: float, integrator: str, panels: int) -> tuple[str, ...]:
    return (f"sim.timestep={step_ms / 1e3!r}", f"sim.integrator={integrator}",
            f"fluid.panels={panels}")  # fmt: skip


def _posed(overrides: tuple[str, ...]) -> TwinHardware:
    config = load_config(ROBOT, overrides)
    graph = load_pose_graph(POSES, config.robot)
    tw = TwinHardware(config)
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    tw.arm()
    return tw


def convergence(step_ms: float, integrator: str, panels: int) -> dict[str, float]:
    """How far (%) halving the step and going to 8 panels move the forward distance, in
    Stokes (eta 0.2) and in water, as the convergence tests measure it (2% allowed)."""
    out = {}
    for name, case in (("stokes", ()), ("water", ("fluid.model=quadratic",))):
        x = float(stroke((*case, *_overrides(step_ms, integrator, panels)), RUN_S, ROBOT,
                         POSES).pose().com[0])  # fmt: skip
        half = float(stroke((*case, *_overrides(step_ms / 2, integrator, panels)), RUN_S, ROBOT,
                            POSES).pose().com[0])  # fmt: skip
        fine = float(stroke((*case, *_overrides(step_ms, integrator, 8)), RUN_S, ROBOT,
                            POSES).pose().com[0])  # fmt: skip
        out[f"{name}_half_step"] = round(100 * abs(x - half) / abs(half), 3)
        out[f"{name}_8_panels"] = round(100 * abs(x - fine) / abs(fine), 3)
    return out


def floor_factors(configs: list[tuple[str, ...]], rounds: int = 7) -> list[float]:
    """Simulated over wall time of the compiled physics steps of each config, from the
    stroke's first pose; the rounds interleave the configs and the fastest round counts
    (on a shared machine the slower ones measure the neighbours)."""
    twins = [_posed(ov) for ov in configs]
    best = [math.inf] * len(configs)
    for _ in range(rounds):
        for i, tw in enumerate(twins):
            assert tw._packed is not None
            t0 = time.perf_counter()
            run_steps(
                tw.model._address, tw.data._address, TIMED_STEPS, tw._h, *tw._packed,
                tw._drag_sum, tw._warnings, tw._health,
            )  # fmt: skip
            best[i] = min(best[i], (time.perf_counter() - t0) / (TIMED_STEPS * tw._h))
    return [1.0 / b for b in best]


def rk4_com_x(overrides: tuple[str, ...], step_ms: float, panels: int) -> float:
    """Forward COM after the run with RK4 and the drag at every stage (the reference's
    method) at this step and quadrature."""
    config = load_config(ROBOT, (*overrides, f"sim.timestep={step_ms / 1e3!r}",
                                 f"fluid.panels={panels}"))  # fmt: skip
    graph = load_pose_graph(POSES, config.robot)
    tw = TwinHardware(config)
    tw.model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    tw.open()
    tw.set_pose(graph.matrix[graph.initial])
    tw.arm()
    runner = PoseGraphRunner(graph)
    runner.start(0.0)
    mujoco.set_mjcb_passive(lambda m, d: tw.apply_fluid(refresh_flow=False))
    try:
        while tw.data.time < RUN_S - 1e-9:
            st = tw.read()
            runner.advance(st.t)
            tw.write(JointCommand("position", runner.desired(st.t)))
            for _ in range(tw.substeps):
                mujoco.mj_step(tw.model, tw.data)
    finally:
        mujoco.set_mjcb_passive(None)
    mujoco.mj_forward(tw.model, tw.data)
    return float(tw.data.subtree_com[tw._root_body][0])


@numba.njit(nogil=True)
def _mj_steps(model_addr: int, data_addr: int, n: int) -> None:  # pragma: no cover
    m = _as_pointer(model_addr)
    d = _as_pointer(data_addr)
    for _ in range(n):
        _mj_step(m, d)


_mj_step = numba.types.ExternalFunction(
    "mj_step", numba.types.void(numba.types.voidptr, numba.types.voidptr)
)


def rk4_floor_estimate(step_ms: float, panels: int) -> float:
    """Real-time factor of RK4 with a compiled drag callback, estimated: ``mj_step`` under
    RK4 without drag, plus four evaluations of the drag kernel per step (fastest of 7)."""
    tw = _posed((f"sim.timestep={step_ms / 1e3:g}", f"fluid.panels={panels}"))
    vac = _posed((f"sim.timestep={step_ms / 1e3:g}", "fluid.model=none", "fluid.buoyancy=false"))
    vac.model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    assert tw._packed is not None
    fluid, data = tw._packed[0], tw._packed[3]
    _mj_steps(vac.model._address, vac.data._address, 10)
    drag_only(10, fluid, data)
    mj, drag = [], []
    for _ in range(7):
        t0 = time.perf_counter()
        _mj_steps(vac.model._address, vac.data._address, TIMED_STEPS)
        mj.append((time.perf_counter() - t0) / TIMED_STEPS)
        t0 = time.perf_counter()
        drag_only(4 * TIMED_STEPS, fluid, data)
        drag.append((time.perf_counter() - t0) / TIMED_STEPS)
    return step_ms / 1e3 / (min(mj) + min(drag))


def main() -> None:
    """Measure and print the table."""
    quick = "--quick" in sys.argv
    twin_fluid.MAX_DRAG_STIFFNESS = math.inf  # show what the refused steps would give
    t_start = time.perf_counter()
    refs = {name: reference_com(ov, RUN_S, ROBOT, POSES)[0] for name, ov in CASES.items()}
    scale = abs(refs["eta0.2"])  # the bound's scale where thrust and drag nearly cancel
    print("reference forward distance (m): "
          + ", ".join(f"{k} {v:.4f}" for k, v in refs.items()))  # fmt: skip
    rows = []
    grid = QUICK_GRID if quick else GRID
    for step_ms, integrator, panels in grid:
        ov = _overrides(step_ms, integrator, panels)
        errors = {}
        for name, case in CASES.items():
            try:
                x = float(stroke((*case, *ov), RUN_S, ROBOT, POSES).pose().com[0])
            except SimulationDiverged as exc:  # a step too large for the stiff PD
                print(f"{step_ms} ms {integrator} {panels} panels {name}: {exc}")
                x = math.nan
            errors[name] = 100 * (x - refs[name]) / max(abs(refs[name]), scale)
        row = {"step_ms": round(step_ms, 4), "integrator": integrator, "panels": panels,
               "error_pct": errors}  # fmt: skip
        if max(abs(e) for e in errors.values()) <= 1.0:  # and the convergence rules (2%)
            row["convergence_pct"] = convergence(step_ms, integrator, panels)
        rows.append(row)
    factors = floor_factors([_overrides(*g) for g in grid])
    for row, factor in zip(rows, factors, strict=True):
        row["floor_factor"] = factor
    for step_ms, panels in [] if quick else RK4_GRID:
        errors = {}
        for name, case in CASES.items():
            x = rk4_com_x(case, step_ms, panels)
            errors[name] = 100 * (x - refs[name]) / max(abs(refs[name]), scale)
        rows.append({"step_ms": step_ms, "integrator": "RK4 (drag per stage, estimated cost)",
                     "panels": panels, "error_pct": errors,
                     "floor_factor": rk4_floor_estimate(step_ms, panels)})  # fmt: skip
    print(f"{'step ms':>7} {'integrator':>14} {'panels':>6} "
          + " ".join(f"{k:>9}" for k in CASES) + f" {'max %':>6} {'floor x':>7}")  # fmt: skip
    for r in rows:
        err = r["error_pct"]
        r["max_error_pct"] = max(abs(e) if math.isfinite(e) else math.inf for e in err.values())
        r["passes_1pct"] = r["max_error_pct"] <= 1.0
        r["floor_factor"] = round(r["floor_factor"], 1)
        r["error_pct"] = {k: round(v, 3) if math.isfinite(v) else None for k, v in err.items()}
        conv = r.get("convergence_pct")
        print(f"{r['step_ms']:>7.4g} {str(r['integrator'])[:14]:>14} {r['panels']:>6} "
              + " ".join(f"{err[k]:>+9.2f}" for k in CASES)
              + f" {r['max_error_pct']:>6.2f} {r['floor_factor']:>7.1f}"
              + (f"  convergence {conv}" if conv else ""))  # fmt: skip
    print(f"({time.perf_counter() - t_start:.0f} s)")
    for r in rows:
        r["max_error_pct"] = r["max_error_pct"] if math.isfinite(r["max_error_pct"]) else None
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
