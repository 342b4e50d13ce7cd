"""Measuring how fast a stroke turns the swimmer: body-frame rotation rates from poses."""

from __future__ import annotations

import math

import numpy as np

from controller.interfaces import F64
from controller.quaternions import conjugate, quat_mul


def body_rotation(quats: F64) -> F64:
    """Rotation (rad) about the body's own x, y, z axes, summed tick by tick over a series
    of orientations (N x 4, w x y z): the integral of the body-frame angular velocity."""
    rel = quat_mul(conjugate(quats[:-1]), quats[1:])  # conj(q_i) q_i+1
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
