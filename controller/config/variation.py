"""The ``variation`` section of a config: experiment knobs applied to the raw robot on load."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field, StrictFloat, ValidationError

from controller.config.robot import Frozen
from controller.config.yamlio import KeyedError


class Variation(Frozen):
    """Experiment knobs (the paper's section 6 and beyond), applied to the robot when the
    config loads, so every backend and every consumer sees the varied robot. A run
    directory's config.yaml holds the varied robot, with the applied deltas and gain scale
    reset, so it reloads to the same robot.
    """

    hand_bodies: tuple[str, ...] = ()
    """Names of the bodies the hand deltas apply to."""
    hand_length_delta_m: Annotated[StrictFloat, Field(ge=-0.5, le=0.5)] = 0.0
    """Added to the box size along x of each hand body, m, its mass unchanged (so the
    experiment varies the area the fluid acts on)."""
    hand_width_delta_m: Annotated[StrictFloat, Field(ge=-0.5, le=0.5)] = 0.0
    """Added to the box size along y of each hand body, m, its mass unchanged."""
    gain_scale: Annotated[StrictFloat, Field(gt=0, le=100)] = 1.0
    """Multiplies every hinge's kp and kd (the host PD and the twin's; a servo's own
    position PID is not changed)."""
    stroke_time_scale: Annotated[StrictFloat, Field(gt=0, le=100)] = 1.0
    """Multiplies every pose-graph state's duration and ramp (2 = half the stroke rate)."""


def apply_variation(data: Any) -> Any:
    """Apply a raw config mapping's ``variation`` to its robot (before validation); raise
    KeyedError naming the key for an unknown hand body or a hand that would vanish."""
    if not isinstance(data, dict) or not isinstance(data.get("variation"), dict):
        return data
    try:
        var = Variation.model_validate(data["variation"])
    except ValidationError as exc:
        err = exc.errors()[0]
        where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in err["loc"])
        raise KeyedError(f"variation{where}", err["msg"]) from None
    robot = data.get("robot")
    if not isinstance(robot, dict) or not isinstance(robot.get("bodies"), list):
        return data
    bodies = [dict(b) if isinstance(b, dict) else b for b in robot["bodies"]]
    names = {b.get("name"): i for i, b in enumerate(bodies) if isinstance(b, dict)}
    for k, hand in enumerate(var.hand_bodies):
        if hand not in names:
            raise KeyedError(f"variation.hand_bodies[{k}]", f"no body named {hand!r}")
    changes = var.hand_length_delta_m or var.hand_width_delta_m or var.gain_scale != 1.0
    if not changes:
        return data
    for hand in var.hand_bodies:
        b = bodies[names[hand]]
        size = list(b.get("size", ()))
        if len(size) == 3:
            size[0] = float(size[0]) + var.hand_length_delta_m
            size[1] = float(size[1]) + var.hand_width_delta_m
            if min(size[0], size[1]) <= 0:
                raise KeyedError("variation", f"the deltas leave {hand} with no size: {size}")
            b["size"] = size
    if var.gain_scale != 1.0:
        for b in bodies:
            joint = b.get("joint") if isinstance(b, dict) else None
            if isinstance(joint, dict) and isinstance(joint.get("hinges"), list):
                hinges = [dict(h) if isinstance(h, dict) else h for h in joint["hinges"]]
                for h in hinges:
                    if isinstance(h, dict):
                        for gain in ("kp", "kd"):
                            if isinstance(h.get(gain), (int, float)):
                                h[gain] = float(h[gain]) * var.gain_scale
                b["joint"] = {**joint, "hinges": hinges}
    applied = var.model_dump(mode="json")
    applied.update(hand_length_delta_m=0.0, hand_width_delta_m=0.0, gain_scale=1.0)
    return {**data, "robot": {**robot, "bodies": bodies}, "variation": applied}
