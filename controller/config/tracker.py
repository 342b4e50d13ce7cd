"""The ``tracker`` section of a config: a motion-capture pose source over UDP, its frames and
plausibility limits."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, StrictFloat, StrictInt, field_validator

from controller.config.robot import Frozen, Vec3
from controller.config.yamlio import KeyedError

Quat = tuple[StrictFloat, StrictFloat, StrictFloat, StrictFloat]  # unit quaternion (w, x, y, z)
QUAT_TOLERANCE = 1e-3  # a configured quaternion's norm must be this close to 1


class Tracker(Frozen):
    """An external motion-capture tracker sending the body pose as UDP datagrams (see
    :mod:`controller.tracker`).

    Frames: a tracked pose (p, q) in the tracker's frame maps to the world as
    p_w = R(offset_q) p + offset_p, q_w = offset_q * q * body_q. Plausibility: a refused
    packet (``ahead``, ``jumped``) is counted; a run of such packets consistent among
    themselves for ``resync_s`` is taken as the truth (a resync).
    """

    host: str = Field(default="127.0.0.1", min_length=1)
    """Where to listen (loopback unless set; 0.0.0.0 for a tracker on another machine)."""
    port: Annotated[StrictInt, Field(ge=1, le=65535)]
    """The UDP port to listen on."""
    max_age_s: Annotated[StrictFloat, Field(gt=0, le=10)] = 0.2
    """A pose older than this is stale (not steered on: k = 0), s."""
    offset_p: Vec3 = (0.0, 0.0, 0.0)
    """The tracker's origin in the world, m."""
    offset_q: Quat = (1.0, 0.0, 0.0, 0.0)
    """Unit quaternion [w, x, y, z] turning tracker axes into world axes (z up); for a y-up
    tracker [0.7071, 0.7071, 0, 0]."""
    body_q: Quat = (1.0, 0.0, 0.0, 0.0)
    """Unit quaternion [w, x, y, z]: the swimmer's body axes (x forward, y left, z up when
    prone) in the tracked rigid body's axes."""
    zero_at_start: Literal["none", "position", "heading"] = "none"
    """``position`` moves the first good pose to the origin; ``heading`` also turns the world
    about z so that the first pose faces +x; ``none`` keeps the offset frame."""
    quat_tolerance: Annotated[StrictFloat, Field(gt=0, le=0.5)] = 0.01
    """A packet's quaternion norm may differ from 1 by this much (q is normalised)."""
    resync_s: Annotated[StrictFloat, Field(gt=0, le=60)] = 1.0
    """After this long of only refused (out-of-order, ahead or jumped) packets, increasing and
    plausible among themselves, they are taken as the truth (a restarted clock), s."""
    max_packet_rate_hz: Annotated[StrictFloat, Field(gt=0, le=100_000)] = 1000.0
    """Packets a second read and parsed at most (Hz); more than that (a flood, or a tracker
    set to stream far faster than a swim needs) are received and dropped unread, counted
    as ``flood``, so that parsing them cannot starve the control loop."""
    max_ahead_s: Annotated[StrictFloat, Field(gt=0, le=3600)] = 1.0
    """A packet's t further ahead than this of where the tracker's clock should be is
    implausible, s."""
    max_speed_mps: Annotated[StrictFloat, Field(gt=0, le=1000)] = 3.0
    """A tracked point that moved faster than this from the last good one is implausible
    (jumped), m/s."""

    @field_validator("offset_p")
    @classmethod
    def _finite(cls, v: Vec3) -> Vec3:
        if not all(math.isfinite(x) for x in v):
            raise KeyedError("", "must be finite")
        return v

    @field_validator("offset_q", "body_q")
    @classmethod
    def _unit(cls, q: Quat) -> Quat:
        norm = math.sqrt(sum(x * x for x in q)) if all(math.isfinite(x) for x in q) else math.nan
        if not abs(norm - 1.0) <= QUAT_TOLERANCE:
            raise KeyedError("", f"must be a unit quaternion [w, x, y, z] (norm {norm:.6g})")
        w, x, y, z = (c / norm for c in q)
        return (w, x, y, z)
