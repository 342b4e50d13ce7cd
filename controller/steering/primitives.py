"""Names of the six rotation primitives: + and - about the body's x (roll), y (pitch) and
z (yaw) axes, right-handed, body axes x forward, y left, z up when prone. So ``roll+``
lifts the left side, ``pitch+`` dips the nose (a dive), ``yaw+`` turns left."""

from __future__ import annotations

PRIMITIVES: tuple[str, ...] = ("roll+", "roll-", "pitch+", "pitch-", "yaw+", "yaw-")
AXES: tuple[str, ...] = ("roll", "pitch", "yaw")
