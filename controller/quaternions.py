"""Unit quaternions, the one place dynswim computes with them (pure numpy).

Conventions, the same as MuJoCo's ``xquat`` and the telemetry's ``qw, qx, qy, qz``:

- component order **w, x, y, z** (scalar first);
- Hamilton product, so ``quat_mul(a, b)`` rotates by ``b`` first, then by ``a``;
- a pose's quaternion takes body axes to world axes: ``quat_rotate(q, v_body) = v_world``;
- angles in radians, right-handed about the world z axis (up).
"""

from __future__ import annotations

import math

import numpy as np

from controller.interfaces import F64

IDENTITY = (1.0, 0.0, 0.0, 0.0)  # w, x, y, z of no rotation


def quat_mul(a: F64, b: F64) -> F64:
    """Hamilton product a * b of quaternions (w, x, y, z) along the last axis (arrays of
    them broadcast): rotate by b, then by a."""
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    out: F64 = np.stack(
        (
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ),
        axis=-1,
    )
    return out


def conjugate(q: F64) -> F64:
    """The conjugate (w, -x, -y, -z) along the last axis: the inverse of a unit quaternion."""
    out: F64 = q * np.array([1.0, -1.0, -1.0, -1.0])
    return out


def normalised(q: F64) -> F64:
    """``q`` scaled to unit norm (ValueError for a zero or non-finite quaternion)."""
    norm = float(np.linalg.norm(q))
    if not (math.isfinite(norm) and norm > 0.0):
        raise ValueError(f"cannot normalise a quaternion of norm {norm:g}")
    out: F64 = np.asarray(q, dtype=np.float64) / norm
    return out


def quat_rotate(q: F64, v: F64) -> F64:
    """The vector ``v`` rotated by the unit quaternion ``q`` (w, x, y, z)."""
    w, u = q[0], q[1:]
    out: F64 = v + 2.0 * np.cross(u, np.cross(u, v) + w * v)
    return out


def quat_matrix(q: F64) -> F64:
    """Rotation matrix (body to world) of a unit quaternion (w, x, y, z)."""
    w, x, y, z = (float(v) for v in q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def yaw_quat(angle: float) -> F64:
    """The rotation by ``angle`` (rad) about world z."""
    return np.array([math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)])


def heading_of(q: F64) -> float:
    """Heading (rad about z) of the body's x axis in world xy, for body-to-world ``q``."""
    w, x, y, z = q
    return math.atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))
