"""A body-pose source fed by an external motion-capture tracker over UDP.

The tracker sends one JSON datagram per measurement::

    {"t": 12.345, "p": [x, y, z], "q": [w, x, y, z]}

``t`` is the tracker's own clock (s, any origin, increasing), ``p`` the tracked point (m) and
``q`` the tracked rigid body's orientation (a unit quaternion taking its axes to the tracker's
world axes). Other keys are ignored. :class:`UdpTracker` receives them on a background thread
and maps each good one into the dynswim world frame (z up, the swimmer starting at the origin
facing +x) with the configured frame offset; :meth:`UdpTracker.pose` never blocks and returns
the last good pose, :meth:`UdpTracker.fresh` says whether it is recent enough to steer on.

Staleness is judged on the host's receive clock. The tracker's clock and the host's are not
synchronised, so the source estimates their offset as the smallest (receive time - t) seen,
allowed to creep up by :data:`DRIFT_ALLOWANCE` s per s so that a tracker clock running slow
is not taken for a growing delay. A packet's age on arrival is how much later than that it
arrived; a pose's age later is that plus the time since it arrived.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import TracebackType
from typing import Any

import numpy as np

from controller.config.schema import Tracker
from controller.errors import InputError
from controller.interfaces import F64, BodyPose
from controller.quaternions import heading_of, quat_mul, quat_rotate, yaw_quat

MAX_DATAGRAM = 2048  # bytes: a pose packet is ~150; anything longer is refused as malformed
DRIFT_ALLOWANCE = 1e-3  # s/s: how fast the clock-offset estimate may rise (1000 ppm of drift)
POLL_S = 0.05  # s: how often the receiving thread looks at its stop flag
RATE_WINDOW_S = 0.1  # s: how much of max_packet_rate_hz the packet budget holds at once
JUMP_SLACK_M = 0.005  # m: marker noise allowed on top of max_speed_mps x the time between


class PacketError(ValueError):
    """A datagram that is not a pose packet (the message says why)."""


@dataclass(frozen=True)
class Packet:
    """One parsed pose packet: tracker time (s), position (m), unit quaternion (w, x, y, z)."""

    t: float
    p: F64
    q: F64


def parse_packet(data: bytes, quat_tolerance: float = 0.01) -> Packet:
    """Parse one datagram; raise :class:`PacketError` if it is oversize, not JSON, not an
    object with a number ``t``, 3 numbers ``p`` and 4 numbers ``q``, not finite, or if |q|
    is off 1 by more than ``quat_tolerance``. The quaternion is returned normalised."""
    if len(data) > MAX_DATAGRAM:
        raise PacketError(f"oversize ({len(data)} bytes, at most {MAX_DATAGRAM})")
    try:
        obj = json.loads(data)
    except (ValueError, RecursionError):  # UnicodeDecodeError is a ValueError
        raise PacketError("not JSON") from None
    if not isinstance(obj, dict):
        raise PacketError("not a JSON object")
    t = _numbers(obj, "t", None)[0]
    p = _numbers(obj, "p", 3)
    q = _numbers(obj, "q", 4)
    norm = float(np.linalg.norm(q))
    if not abs(norm - 1.0) <= quat_tolerance:
        raise PacketError(f"q: norm {norm:.6g} is not within {quat_tolerance:g} of 1")
    return Packet(t=float(t), p=p, q=q / norm)


def _numbers(obj: dict[str, object], key: str, length: int | None) -> F64:
    """``obj[key]`` as finite floats: one number (``length`` None) or a list of ``length``."""
    value = obj.get(key)
    items = [value] if length is None else value
    if not isinstance(items, list) or (length is not None and len(items) != length):
        raise PacketError(f"{key}: expected a list of {length} numbers")
    out = np.empty(len(items))
    for i, x in enumerate(items):
        if not isinstance(x, (int, float)) or isinstance(x, bool):
            raise PacketError(f"{key}: expected {'a number' if length is None else 'numbers'}")
        try:
            out[i] = float(x)
        except OverflowError:
            out[i] = math.inf
    if not np.all(np.isfinite(out)):
        raise PacketError(f"{key}: not finite")
    return out


class FrameMap:
    """Tracker frame to dynswim world: p_w = R(offset_q) p + offset_p and
    q_w = offset_q * q * body_q (``body_q``: the swimmer's body axes in the tracked rigid
    body's axes). :meth:`zero` re-bases the world on a pose: that pose's point becomes the
    origin and, with ``heading``, the world turns about z so that it faces +x."""

    def __init__(self, offset_p: F64, offset_q: F64, body_q: F64) -> None:
        self.offset_p = np.asarray(offset_p, dtype=float)
        self.offset_q = np.asarray(offset_q, dtype=float)
        self.body_q = np.asarray(body_q, dtype=float)

    def apply(self, p: F64, q: F64) -> tuple[F64, F64]:
        """World position (m) and body-to-world quaternion of a tracked pose."""
        p_w = quat_rotate(self.offset_q, p) + self.offset_p
        q_w = quat_mul(quat_mul(self.offset_q, q), self.body_q)
        return p_w, q_w / float(np.linalg.norm(q_w))

    def zero(self, p: F64, q: F64, heading: bool) -> None:
        """Make the tracked pose (p, q) the origin (and, with ``heading``, face +x)."""
        p_w, q_w = self.apply(p, q)
        turn = yaw_quat(-heading_of(q_w)) if heading else np.array([1.0, 0.0, 0.0, 0.0])
        self.offset_q = quat_mul(turn, self.offset_q)
        self.offset_p = quat_rotate(turn, self.offset_p - p_w)


class UdpTracker:
    """A :class:`~controller.interfaces.PoseSource` listening for pose packets on UDP.

    ``BodyPose.com`` is the tracked point (mapped to the world), not the centre of mass:
    put the marker set's origin where the swimmer's centre should be, or accept the lever
    arm in the distances. Every datagram is counted as ``good``, ``stale`` (older than
    ``max_age_s`` on arrival), ``out_of_order`` (t not above the last in-order packet's),
    ``ahead`` (t more than ``max_ahead_s`` ahead of the host clock), ``jumped`` (its point
    moved from the last good one faster than ``max_speed_mps``) or ``malformed``; only good
    ones change the pose. Before the first good packet the pose is
    NaN. Open with :meth:`open` (binds; InputError if the address is in use) and always
    :meth:`close` (or use ``with``). ``clock`` is the host's receive clock (s).
    """

    def __init__(
        self,
        settings: Tracker,
        source: str = "config",
        clock: Callable[[], float] = time.monotonic,
        port: int | None = None,
    ) -> None:
        self.settings = settings
        self.source = source
        self.clock = clock
        self.port = settings.port if port is None else port  # 0: any free port (tests)
        self.frame = FrameMap(
            np.array(settings.offset_p), np.array(settings.offset_q), np.array(settings.body_q)
        )
        self._zero_pending = settings.zero_at_start != "none"
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._sock: socket.socket | None = None
        self._thread: threading.Thread | None = None
        self._pose = BodyPose(com=np.full(3, math.nan), heading=math.nan, quat=np.full(4, math.nan))
        self.counts = {"packets": 0, "good": 0, "stale": 0, "out_of_order": 0, "ahead": 0,
                       "jumped": 0, "malformed": 0, "flood": 0}  # fmt: skip
        self._bucket: tuple[float, float | None] = (0.0, None)  # (tokens, when last filled)
        self.resyncs = 0
        self.last_problem: str | None = None
        self._last_t: float | None = None  # tracker time of the last in-order packet
        self._offset: float | None = None  # estimate of host clock - tracker clock (s)
        self._offset_at: float = 0.0  # host time the estimate was last updated
        self._good_rx: float | None = None  # host time the last good pose arrived
        self._good_age = 0.0  # its age on arrival (s)
        self._max_gap = 0.0  # longest host time between two good poses (s)
        self._good: Packet | None = None  # the last good packet (tracker frame)
        # a run of refused packets consistent among themselves: (host start, its last packet)
        self._streak: tuple[float, Packet] | None = None

    # -- life cycle --------------------------------------------------------------------------

    def open(self) -> None:
        """Bind the socket and start receiving; InputError (naming ``tracker.host`` or
        ``tracker.port``) if the address cannot be bound. Safe to call once."""
        host = self.settings.host
        try:
            infos = socket.getaddrinfo(host, self.port, type=socket.SOCK_DGRAM)
        except socket.gaierror as exc:
            raise InputError(self.source, "tracker.host", f"{host!r}: {exc.strerror}") from None
        family, _, _, _, address = infos[0]
        sock = socket.socket(family, socket.SOCK_DGRAM)
        try:
            sock.bind(address)
        except OSError as exc:
            sock.close()
            if exc.errno == errno.EADDRNOTAVAIL:
                raise InputError(
                    self.source, "tracker.host", f"{host!r} is not an address of this machine"
                ) from None
            why = "in use" if exc.errno == errno.EADDRINUSE else (exc.strerror or str(exc))
            raise InputError(
                self.source, "tracker.port", f"cannot listen on {host}:{self.port}: {why}"
            ) from None
        sock.settimeout(POLL_S)
        self._sock = sock
        self.port = int(sock.getsockname()[1])
        self._thread = threading.Thread(target=self._serve, name="udp-tracker", daemon=True)
        self._thread.start()

    def close(self) -> None:
        """Stop receiving and close the socket; safe to call twice, or before :meth:`open`."""
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        if self._sock is not None:
            with contextlib.suppress(OSError):
                self._sock.close()

    def __enter__(self) -> UdpTracker:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    @property
    def address(self) -> str:
        """``host:port`` it listens on."""
        return f"{self.settings.host}:{self.port}"

    def _serve(self) -> None:
        sock = self._sock
        assert sock is not None
        while not self._stop.is_set():
            try:
                data = sock.recv(MAX_DATAGRAM + 1)  # one byte more: an oversize one shows
            except TimeoutError:
                continue
            except OSError:
                if self._stop.is_set():
                    break
                continue  # e.g. ICMP errors surfacing on the socket: keep listening
            now = self.clock()
            if self.admit(now):
                self.feed(data, now)

    def admit(self, now: float) -> bool:
        """Whether a datagram received at host time ``now`` (s) is within the packet budget:
        a token bucket filled at ``max_packet_rate_hz`` holding :data:`RATE_WINDOW_S` of
        it (at least one packet), so a stream at or below the rate loses nothing, jitter
        included. One past it is counted as ``flood`` and should be dropped unread: parsing
        costs ~20x the receive."""
        rate = self.settings.max_packet_rate_hz
        room = max(1.0, rate * RATE_WINDOW_S)
        tokens, last = self._bucket
        tokens = room if last is None else min(room, tokens + max(0.0, now - last) * rate)
        if tokens < 1.0:
            self._bucket = (tokens, now)
            with self._lock:
                self.counts["flood"] += 1
                self.last_problem = (f"flood: more than {rate:g} packets/s, the excess "
                                     "dropped unread")  # fmt: skip
            return False
        self._bucket = (tokens - 1.0, now)
        return True

    # -- packets -----------------------------------------------------------------------------

    def feed(self, data: bytes, now: float) -> None:
        """Take one datagram received at host time ``now`` (s): count it, and if it is good,
        make it the pose. The receiving thread calls this; tests may call it directly."""
        settings = self.settings
        try:
            packet = parse_packet(data, settings.quat_tolerance)
        except PacketError as exc:
            with self._lock:
                self.counts["packets"] += 1
                self.counts["malformed"] += 1
                self.last_problem = f"malformed: {exc}"
            return
        with self._lock:
            self.counts["packets"] += 1
            problem = self._implausible(packet, now)
            if problem is not None:
                if not self._resync(packet, now):
                    kind, self.last_problem = problem
                    self.counts[kind] += 1
                    return
            else:
                self._streak = None
            self._last_t = packet.t
            latency = now - packet.t
            if self._offset is None:
                self._offset = latency
            else:
                self._offset = min(self._relaxed_offset(now), latency)
            self._offset_at = now
            age = latency - self._offset
            if age > settings.max_age_s:
                self.counts["stale"] += 1
                self.last_problem = f"stale: {age:.3f} s old on arrival"
                return
            self._accept(packet, now, age)

    def _relaxed_offset(self, now: float) -> float:
        """The clock-offset estimate allowed to have crept up since it was last lowered."""
        assert self._offset is not None
        return self._offset + DRIFT_ALLOWANCE * max(0.0, now - self._offset_at)

    def _moved_too_fast(self, a: Packet, b: Packet) -> bool:
        """Whether the tracked point went from ``a`` to ``b`` (tracker time later) faster than
        ``max_speed_mps`` (plus marker noise)."""
        reach = self.settings.max_speed_mps * max(0.0, b.t - a.t) + JUMP_SLACK_M
        return float(np.linalg.norm(b.p - a.p)) > reach

    def _implausible(self, packet: Packet, now: float) -> tuple[str, str] | None:
        """Why the packet cannot be taken (its counter and the problem), or None: out of
        order, too far ahead of the host clock, or a jump from the last good pose."""
        if self._last_t is not None and packet.t <= self._last_t:
            return "out_of_order", f"out of order: t {packet.t:.6g} after {self._last_t:.6g}"
        if self._offset is not None:
            lead = packet.t - (now - self._relaxed_offset(now))
            if lead > self.settings.max_ahead_s:
                return "ahead", f"ahead: t {packet.t:.6g} is {lead:.3g} s ahead of the clock"
        good = self._good
        if good is not None and self._moved_too_fast(good, packet):
            dist = float(np.linalg.norm(packet.p - good.p))
            return "jumped", f"jumped: {dist:.3g} m in {packet.t - good.t:.3g} s"
        return None

    def _resync(self, packet: Packet, now: float) -> bool:
        """Track a run of refused packets; True (the tracker restarted its clock, or the
        body really is where it says: start afresh) once such packets, increasing in t and
        moving plausibly among themselves, have come for ``resync_s``."""
        start = now
        if self._streak is not None:
            began, last = self._streak
            if packet.t > last.t and not self._moved_too_fast(last, packet):
                start = began
        self._streak = (start, packet)
        if now - start < self.settings.resync_s:
            return False
        self.resyncs += 1
        self._offset = None
        self._streak = None
        return True

    def _accept(self, packet: Packet, now: float, age: float) -> None:
        if self._zero_pending:
            self.frame.zero(packet.p, packet.q, heading=self.settings.zero_at_start == "heading")
            self._zero_pending = False
        p_w, q_w = self.frame.apply(packet.p, packet.q)
        self._pose = BodyPose(com=p_w, heading=heading_of(q_w), quat=q_w)
        if self._good_rx is not None:
            self._max_gap = max(self._max_gap, now - self._good_rx)
        self._good_rx, self._good_age, self._good = now, age, packet
        self.counts["good"] += 1

    # -- what the controller reads -----------------------------------------------------------

    def pose(self) -> BodyPose:
        """The last good pose (world; NaN before the first); never blocks on the network."""
        with self._lock:
            p = self._pose
        return BodyPose(com=p.com.copy(), heading=p.heading, quat=p.quat.copy())

    def age(self) -> float:
        """Age (s) of the last good pose now, inf if there is none."""
        now = self.clock()
        with self._lock:
            if self._good_rx is None:
                return math.inf
            return self._good_age + (now - self._good_rx)

    def fresh(self) -> bool:
        """True while the last good pose is younger than ``max_age_s``: safe to steer on."""
        return self.age() < self.settings.max_age_s

    def stats(self) -> dict[str, Any]:
        """Counters for the run summary: ``packets`` (read and parsed), ``good``, ``stale``,
        ``out_of_order``, ``ahead``, ``jumped``, ``malformed``, ``flood`` (dropped unread, past
        the packet budget), ``resyncs``, ``max_gap_s`` (the longest time
        without a good pose since the first, up to now), ``last_age_s``, ``fresh_at_end``,
        ``last_problem``, ``address``."""
        now = self.clock()
        age = self.age()
        with self._lock:
            gap = None
            if self._good_rx is not None:
                gap = round(max(self._max_gap, now - self._good_rx), 6)
            return {
                **self.counts,
                "resyncs": self.resyncs,
                "max_gap_s": gap,
                "last_age_s": round(age, 6) if math.isfinite(age) else None,
                "fresh_at_end": age < self.settings.max_age_s,
                "last_problem": self.last_problem,
                "address": self.address,
            }
