"""The trajectory layer (paper, section 4.3): steer the swimmer through target points.

Each tick the pilot compares where the swimmer is heading with where the target is, and
asks the rotation primitives for a turn rate of error / ``turn_time_s`` (a first-order
approach, so it does not overshoot), through the calibration's rate-vs-k table. The
heading is the direction the centre of mass travelled over the last stroke cycle (before
the swimmer has moved a cycle: its body's forward axis), and the body axes are averaged
over a cycle, so the stroke's own rocking is not steered against.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from controller.config.schema import Steering
from controller.interfaces import F64, BodyPose
from controller.quaternions import quat_matrix
from controller.steering.primitives import AXES, PRIMITIVES
from controller.steering.rotation import K_MAX


@dataclass(frozen=True)
class Waypoint:
    """A point to pass (m, world frame) and how near counts as passed (m)."""

    position: F64
    radius: float


@dataclass(frozen=True)
class Calibration:
    """Each primitive's turn rate (deg/s about its own axis, positive in its direction)
    against k, as measured by ``dynswim steer calibrate``."""

    ks: F64
    rates: dict[str, F64]
    # the centre of mass's speed (m/s) at each k, where the calibration measured it
    speeds: dict[str, F64] = field(default_factory=dict)

    def k_for(self, prim: str, rate: float) -> float:
        """The k in [0, 2] that turns at ``rate`` deg/s (its largest k if it cannot), from
        the measured rise over k = 0, kept monotone."""
        if prim not in self.rates or rate <= 0:
            return 0.0
        rise = np.maximum.accumulate(np.maximum(self.rates[prim] - self.rates[prim][0], 0.0))
        if rise[-1] <= 0:
            return 0.0
        if rate >= rise[-1]:
            return float(self.ks[-1])
        return float(np.interp(rate, rise, self.ks))

    def turn_speed(self, prim: str) -> float:
        """The speed (m/s) the swimmer keeps turning with ``prim`` at its largest k, NaN if
        the calibration did not record speeds."""
        row = self.speeds.get(prim)
        return float(row[-1]) if row is not None else math.nan

    def max_rate(self, prim: str) -> float:
        """The largest rise in rate the primitive gives (deg/s), 0 if it has none."""
        if prim not in self.rates:
            return 0.0
        return max(0.0, float(np.max(self.rates[prim] - self.rates[prim][0])))


def orthonormal(m: F64) -> F64:
    """The rotation nearest a mean of rotation matrices (Gram-Schmidt on x then z)."""
    x: F64 = m[:, 0] / max(float(np.linalg.norm(m[:, 0])), 1e-12)
    z: F64 = m[:, 2] - x * float(x @ m[:, 2])
    z = z / max(float(np.linalg.norm(z)), 1e-12)
    y: F64 = np.cross(z, x)
    out: F64 = np.stack((x, y, z), axis=1)
    return out


def _angle_deg(a: F64, b: F64) -> float:
    return math.degrees(math.acos(max(-1.0, min(1.0, float(a @ b)))))


def _elevation(v: F64) -> float:
    return math.atan2(float(v[2]), math.hypot(float(v[0]), float(v[1])))


def _prim(axis: str, rate: float) -> str:
    """The primitive that turns about ``axis`` at ``rate``'s sign."""
    return f"{axis}+" if rate >= 0 else f"{axis}-"


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


@dataclass
class CourseLog:
    """What a course did: when each waypoint was passed, the path, the heading turned."""

    reached_at: list[float] = field(default_factory=list)  # s since the stroke began
    path_length_m: float = 0.0
    turned_deg: float = 0.0  # total change of the travel direction (deg)
    held_ticks: int = 0  # ticks the pilot held its course for want of a fresh pose
    go_arounds: int = 0  # times it circled a waypoint a full turn and swam away to retry
    # (t, cycle-mean position, travel direction), sampled every tenth of a cycle
    samples: list[tuple[float, F64, F64]] = field(default_factory=list)

    def max_turn_rate(self, window_s: float) -> float:
        """The fastest the travel direction turned over any ``window_s`` (deg/s)."""
        best, j = 0.0, 0
        for t, _, d in self.samples:
            while j + 1 < len(self.samples) and self.samples[j + 1][0] <= t - window_s + 1e-9:
                j += 1
            t_j, _, d_j = self.samples[j]
            if t - t_j >= window_s - 1e-9:
                best = max(best, _angle_deg(d, d_j) / (t - t_j))
        return best

    def turn_radius_90(self) -> float:
        """The tightest quarter turn (m): over every stretch in which the travel direction
        turned through 90 deg, the chord between its ends over sqrt(2), the radius of a
        circular arc with that chord; NaN if it never turned 90 deg."""
        if len(self.samples) < 2:
            return math.nan
        p = np.array([s[1] for s in self.samples])
        d = np.array([s[2] for s in self.samples])
        best = math.inf
        for i in range(len(p) - 1):
            later = np.nonzero(d[i + 1 :] @ d[i] <= 1e-9)[0]
            if later.size:
                j = i + 1 + int(later[0])
                best = min(best, float(np.linalg.norm(p[j] - p[i])) / math.sqrt(2.0))
        return best if math.isfinite(best) else math.nan


class WaypointPilot:
    """Steers toward each waypoint in turn; done when the last one is passed. Circling one a
    full turn without passing it (it lies inside the turning circle) starts a go-around.

    ``window_s`` is the averaging window (s), normally one stroke cycle.
    """

    def __init__(
        self,
        waypoints: list[Waypoint],
        calibration: Calibration,
        steering: Steering,
        window_s: float,
        fresh: object = None,
    ) -> None:
        self.waypoints = waypoints
        self.calibration = calibration
        self.steering = steering
        self.window_s = steering.smoothing_s or window_s
        self.turn_time_s = steering.turn_time_s or 2.0 * window_s
        self.roll_time_s = steering.roll_time_s or self.turn_time_s
        self.fresh = fresh  # a callable () -> bool: the pose is current (trackers)
        self.index = 0
        self.done = not waypoints
        self.log = CourseLog()
        self._hist: deque[tuple[float, F64, F64]] = deque()  # (t, com, R) over the window
        self._sum_r = np.zeros((3, 3))
        self._sum_c = np.zeros(3)
        self._t0: float | None = None
        self._last_com: F64 | None = None
        self._last_dir: tuple[float, F64] | None = None
        self._k = np.zeros(len(PRIMITIVES))
        self._slew_t: float | None = None
        self.go_around = True
        self.calibration_fluid: str | None = None  # the fluid model the calibration was made in
        self._turned_here = 0.0  # deg the travel direction turned since this waypoint began
        self._straight_until = -math.inf  # a go-around: swim straight and level until then
        self.roll_offset = 0.0  # rad added to the roll goal (teleop's roll keys)
        bank = steering.mode == "bank" or (
            steering.mode == "auto"
            and calibration.max_rate("pitch+") + calibration.max_rate("pitch-")
            > steering.bank_ratio * (calibration.max_rate("yaw+") + calibration.max_rate("yaw-"))
        )
        self.bank = bank

    def target(self) -> F64:
        """The waypoint being steered to (m), NaN when the course is done."""
        if self.index >= len(self.waypoints):
            return np.full(3, math.nan)
        return self.waypoints[self.index].position

    def _hold(self, t: float) -> F64:
        self.log.held_ticks += 1
        return self._slew(np.zeros(len(PRIMITIVES)), t)

    def _slew(self, k: F64, t: float) -> F64:
        """Move k toward ``k`` at most K_MAX per half stroke cycle: a turning variant fades
        in and out over the cycle instead of stepping the joints by a whole variant."""
        dt = 0.0 if self._slew_t is None else max(0.0, t - self._slew_t)
        self._slew_t = t
        step = K_MAX * dt / (0.5 * self.window_s)
        self._k = self._k + np.clip(k - self._k, -step, step)
        return self._k

    def update(self, pose: BodyPose, t: float) -> F64:
        """k_j for the next tick (see the module docstring)."""
        if self.done:
            return np.zeros(len(PRIMITIVES))
        fresh = self.fresh() if callable(self.fresh) else True
        if not fresh or not (np.all(np.isfinite(pose.com)) and np.all(np.isfinite(pose.quat))):
            return self._hold(t)
        if self._t0 is None:
            self._t0 = t
        com, R = pose.com, quat_matrix(pose.quat)
        if self._last_com is not None:
            self.log.path_length_m += float(np.linalg.norm(com - self._last_com))
        self._last_com = com.copy()
        while self._reached(com, t):
            pass
        if self.done:
            return np.zeros(len(PRIMITIVES))
        self._hist.append((t, com.copy(), R))
        self._sum_r += R
        self._sum_c += com
        while self._hist and t - self._hist[0][0] > self.window_s:
            _, c_old, r_old = self._hist.popleft()
            self._sum_r -= r_old
            self._sum_c -= c_old
        Rf = orthonormal(self._sum_r / len(self._hist))
        t_old, com_old, _ = self._hist[0]
        travel = com - com_old
        have_travel = t - t_old >= 0.9 * self.window_s and np.linalg.norm(travel) > 1e-6
        if have_travel:
            self._track_turn(t, travel / np.linalg.norm(travel), self._sum_c / len(self._hist))
        forward = travel / np.linalg.norm(travel) if have_travel else Rf[:, 0]
        self._place_target(com, forward, t)
        if self.go_around and self._turned_here > 360.0:
            # circling a point inside its turning circle: swim away straight and level, far
            # enough to come back at it (a climb or dive no steeper than max_climb_deg)
            self.log.go_arounds += 1
            self._turned_here = 0.0
            dz = abs(float(self.target()[2] - com[2]))
            run = dz / math.tan(math.radians(self.steering.max_climb_deg))  # m, to reach its depth
            speed = float(np.linalg.norm(travel)) / max(t - t_old, 1e-9) if have_travel else 0.0
            away = 2.0 * self.window_s + (min(run / speed, 10.0 * self.window_s) if speed > 0.05
                                          else 0.0)  # fmt: skip
            self._straight_until = t + away
        aim = self._aim(com, forward, t)
        # The turn is asked in the world: about the vertical by the heading error, about the
        # horizontal (across the travel) by the climb error; then taken into the body's axes,
        # where the primitives turn. A rolled or pitched body so shares a level turn between
        # its yaw and pitch primitives instead of yawing out of the horizontal (and looping).
        heading_e = _wrap(math.atan2(aim[1], aim[0]) - math.atan2(forward[1], forward[0]))
        climb_e = _elevation(aim) - _elevation(forward)  # + : climb
        h = np.array([forward[0], forward[1], 0.0])
        h = h / max(float(np.linalg.norm(h)), 1e-9) if np.linalg.norm(h) > 1e-6 else Rf[:, 0]
        left = np.array([-h[1], h[0], 0.0])
        left = left / max(float(np.linalg.norm(left)), 1e-9)
        turn_b = Rf.T @ (np.array([0.0, 0.0, heading_e]) - climb_e * left)
        yaw_e, pitch_e = float(turn_b[2]), float(turn_b[1])  # pitch + : dip the nose
        up_b = Rf.T @ np.array([0.0, 0.0, 1.0])
        roll = math.atan2(up_b[1], up_b[2])  # + : left side up
        roll_goal = 0.0
        if self.bank:
            # Roll the back toward the side of the turn; the errors above are in body axes,
            # so once banked the turn shows as a pitch error and the pitch primitives make it.
            lim = math.radians(self.steering.max_bank_deg)
            d_w = self.target() - com
            yaw_world = _wrap(math.atan2(d_w[1], d_w[0]) - math.atan2(forward[1], forward[0]))
            roll_goal = -max(-lim, min(lim, 2.0 * yaw_world))
        roll_goal += self.roll_offset
        rates = {"roll": math.degrees(_wrap(roll_goal - roll)) / self.roll_time_s,
                 "pitch": math.degrees(pitch_e) / self.turn_time_s,
                 "yaw": math.degrees(yaw_e) / self.turn_time_s}  # fmt: skip
        # a turn beyond what pitch or yaw can give is slowed as a whole, so that the two keep
        # their ratio: a saturated yaw with its full pitch share would climb out of the turn
        over = max(abs(rates[a]) / max(self.calibration.max_rate(_prim(a, rates[a])), 1e-9)
                   for a in ("pitch", "yaw"))  # fmt: skip
        if over > 1.0:
            rates["pitch"] /= over
            rates["yaw"] /= over
        k = np.zeros(len(PRIMITIVES))
        for axis in AXES:
            prim = _prim(axis, rates[axis])
            k[PRIMITIVES.index(prim)] = min(K_MAX, self.calibration.k_for(prim, abs(rates[axis])))
        return self._slew(k, t)

    def _aim(self, com: F64, forward: F64, t: float) -> F64:
        """The direction to steer along (world): toward the target, its climb or dive held to
        ``max_climb_deg``; during a go-around, straight ahead and level."""
        h_fwd = np.array([forward[0], forward[1], 0.0])
        if float(np.linalg.norm(h_fwd)) < 1e-6:
            h_fwd = np.array([1.0, 0.0, 0.0])
        h_fwd /= np.linalg.norm(h_fwd)
        if t < self._straight_until:
            return h_fwd
        d = self.target() - com
        h = float(math.hypot(d[0], d[1]))
        h_dir = d[:2] / h if h > 1e-6 else h_fwd[:2]
        if self.go_around and self.steering.wide_turns and self._inside_turn(d, h_fwd):
            h_dir = h_fwd[:2]  # straight on until it can be turned onto
        lim = math.radians(self.steering.max_climb_deg)
        elev = max(-lim, min(lim, math.atan2(float(d[2]), h)))
        out: F64 = np.array([h_dir[0] * math.cos(elev), h_dir[1] * math.cos(elev), math.sin(elev)])
        return out

    def turn_rate_max(self) -> float:
        """The fastest level turn the calibration allows (deg/s): the yaw primitives', or
        banked at ``max_bank_deg``, yaw and pitch shared as the bank shares them."""
        cal = self.calibration
        yaw = min(cal.max_rate("yaw+"), cal.max_rate("yaw-"))
        if not self.bank:
            return yaw
        b = math.radians(self.steering.max_bank_deg)
        pitch = min(cal.max_rate("pitch+"), cal.max_rate("pitch-"))
        by_yaw = yaw / math.cos(b) if math.cos(b) > 1e-6 else math.inf
        by_pitch = pitch / math.sin(b) if math.sin(b) > 1e-6 else math.inf
        return min(by_yaw, by_pitch)

    def _inside_turn(self, d: F64, h_fwd: F64) -> bool:
        """Whether the target (``d`` from the centre of mass, m) lies so far inside the
        tightest level turn toward it (radius: speed over the fastest turn rate) that the
        circle misses it by more than half the waypoint's radius: then turning toward it
        only circles it, and swimming on first opens the distance to turn onto it."""
        rate = math.radians(self.turn_rate_max())
        speed = self.current_speed()
        cal = self.calibration
        slowed = min(cal.turn_speed(p) for p in ("yaw+", "yaw-", "pitch+", "pitch-")
                     if p in cal.rates) if self.bank else min(cal.turn_speed("yaw+"),
                                                              cal.turn_speed("yaw-"))  # fmt: skip
        if math.isfinite(slowed):
            speed = min(speed, slowed)  # turning hard slows it
        if rate <= 0 or speed < 0.02:
            return False
        radius = speed / rate  # m
        side = 1.0 if h_fwd[0] * d[1] - h_fwd[1] * d[0] >= 0 else -1.0  # + : on the left
        centre = radius * side * np.array([-h_fwd[1], h_fwd[0]])
        miss = radius - float(np.linalg.norm(d[:2] - centre))
        return miss > 0.5 * self.waypoints[self.index].radius

    def current_speed(self) -> float:
        """Speed of the centre of mass over the last stroke cycle (m/s), 0 before one."""
        if len(self._hist) < 2:
            return 0.0
        (t0, c0, _), (t1, c1, _) = self._hist[0], self._hist[-1]
        return float(np.linalg.norm(c1 - c0)) / (t1 - t0) if t1 > t0 else 0.0

    def _place_target(self, com: F64, forward: F64, t: float) -> None:
        """Move the target before it is steered to (a teleop target rides with the swimmer);
        ``forward`` is the unit travel direction (world). Waypoints stay put."""

    def _reached(self, com: F64, t: float) -> bool:
        wp = self.waypoints[self.index]
        if np.linalg.norm(com - wp.position) > wp.radius:
            return False
        self.log.reached_at.append(t - self._t0 if self._t0 is not None else 0.0)
        self._turned_here = 0.0
        self._straight_until = -math.inf
        self.index += 1
        if self.index >= len(self.waypoints):
            self.done = True
            return False
        return True

    def _track_turn(self, t: float, direction: F64, mean_com: F64) -> None:
        if self._last_dir is not None:
            t_last, d_last = self._last_dir
            if t - t_last < 0.1 * self.window_s:
                return
            turned = _angle_deg(direction, d_last)
            self.log.turned_deg += turned
            self._turned_here += turned
        self._last_dir = (t, direction)
        self.log.samples.append((t, mean_com.copy(), direction))
