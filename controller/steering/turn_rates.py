"""Measuring how fast a stroke turns the swimmer: body-frame rotation rates from poses."""

from __future__ import annotations

import math

import numpy as np

from controller.interfaces import F64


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


def body_rotation(quats: F64) -> F64:
    """Rotation (rad) about the body's own x, y, z axes, summed tick by tick over a series
    of orientations (N x 4, w x y z): the integral of the body-frame angular velocity."""
    rel = quat_mul(quats[:-1] * [1.0, -1.0, -1.0, -1.0], quats[1:])  # conj(q_i) q_i+1
    rel *= np.where(rel[:, :1] < 0, -1.0, 1.0)  # the short way round
    v = rel[:, 1:]
    s = np.linalg.norm(v, axis=1)
    angle = 2.0 * np.arctan2(s, rel[:, 0])
    scale = np.where(s > 1e-12, angle / np.maximum(s, 1e-12), 2.0)
    out: F64 = (v * scale[:, None]).sum(axis=0)
    return out


def mean_body_rates(t: F64, quats: F64, t_from: float, t_to: float) -> F64:
    """Mean roll, pitch and yaw rates (deg/s, body axes) between ``t_from`` and ``t_to`` (s)."""
    sel = (t >= t_from - 1e-9) & (t <= t_to + 1e-9)
    if sel.sum() < 2 or t_to <= t_from:
        return np.full(3, math.nan)
    tt = t[sel]
    out: F64 = np.degrees(body_rotation(quats[sel])) / float(tt[-1] - tt[0])
    return out
