"""The link's timing: control deadlines on the period's grid, the host's silences between
packets and the time without a good bus cycle, each against one budget in seconds of bus
time (the bridge's ``bus.max_tick_gap_ms``; default half the servos' Bus Watchdog)."""

from __future__ import annotations

from collections.abc import Callable

from controller.errors import HardwareFault
from firmware_bridge.bus_counters import BusCounters
from firmware_bridge.port import reply_wait_ms


class LinkClock:
    """Times one armed run of the bridge on ``clock`` (s) and ``sleep`` (s): the deadlines
    ``period`` (s) apart, the silences and the gaps without a good cycle, counted into
    ``counters`` (whose ``gap_budget_s`` is the budget); ``watchdog_ms`` for the messages."""

    def __init__(
        self,
        period: float,
        counters: BusCounters,
        watchdog_ms: int,
        clock: Callable[[], float],
        sleep: Callable[[float], None],
    ) -> None:
        self.period = period
        self.counters = counters
        self.watchdog_ms = watchdog_ms
        self.clock = clock
        self.sleep = sleep
        self.armed = False
        self.t0 = 0.0
        self.silence_s = 0.0  # the longest time between two packets since the last good read
        self._deadline = 0.0
        self._last_tx = 0.0  # clock time when the latest packet went out
        self.last_good = 0.0  # clock time of the latest good read's start
        self._last_read_start = 0.0

    def arm(self) -> None:
        """Start timing now: the arming read was good, the first deadline a period on."""
        self.armed = True
        self.t0 = self._last_tx = self.last_good = self.clock()
        self._deadline = self.t0 + self.period
        self.silence_s = 0.0
        self._last_read_start = 0.0

    def disarm(self) -> None:
        """Stop timing (torque goes off)."""
        self.armed = False

    def now(self) -> float:
        """Time since arming, s (0 before)."""
        return self.clock() - self.t0 if self.armed else 0.0

    def read_started(self) -> float:
        """A cycle's read starts (its request goes out): the gap since the last cycle's
        start is counted; returns the clock time."""
        t = self.clock()
        gap = t - self._last_read_start if self.armed and self._last_read_start else 0.0
        self.counters.max_gap_s = max(self.counters.max_gap_s, gap)
        self._last_read_start = t
        self.sent(t)
        return t

    def sent(self, t: float) -> None:
        """A packet goes out at ``t`` (clock s): the silence before it is measured (a host
        stalled anywhere, inside a transfer too, shows here)."""
        if self.armed:
            quiet = t - self._last_tx
            self.silence_s = max(self.silence_s, quiet)
            self.counters.max_silence_s = max(self.counters.max_silence_s, quiet)
        self._last_tx = t

    def check(self, t_start: float, failed: bool, fails: int, waiting: str | None,
              unheard_names: Callable[[], list[str]]) -> None:  # fmt: skip
        """The budget after a cycle whose read started at ``t_start`` and ``failed`` (the
        ``fails``-th in a row, waiting for servo ``waiting``): HardwareFault if the host sent
        nothing for longer (a stalled loop), or, armed, went longer without a good cycle
        (naming ``unheard_names()``). A good cycle then starts the next measure."""
        budget = self.counters.gap_budget_s
        where = f"budget {budget * 1000:g} ms, bus.max_tick_gap_ms; watchdog {self.watchdog_ms} ms"
        if self.silence_s > budget:
            raise HardwareFault(
                f"the control loop stalled: the bus was silent for {self.silence_s * 1000:.0f} "
                f"ms ({where})"
                + (f", in {fails} failed cycles waiting for servo {waiting}" if waiting else "")
                + "; stopping"
            )
        if self.armed:
            unheard = (self.clock() if failed else t_start) - self.last_good
            self.counters.max_unheard_s = max(self.counters.max_unheard_s, unheard)
            if unheard > budget:
                if not fails:  # this cycle was good, but it came too late after the last
                    raise HardwareFault(
                        f"bus: {unheard * 1000:.0f} ms between two good cycles ({where}); stopping"
                    )
                names = unheard_names()
                raise HardwareFault(
                    f"bus: no good cycle for {unheard * 1000:.0f} ms ({where}): {fails} "
                    f"failed cycle{'s' if fails != 1 else ''} in a row"
                    + (f", waiting for servo {waiting} (no answer)" if waiting else "")
                    + (f"; not heard from servo {', '.join(names)}" if names else "")
                    + "; stopping"
                )
        if not failed:
            self.silence_s = 0.0
            if self.armed:
                self.last_good = t_start

    def wait(self) -> float:
        """Sleep to the next control deadline; return the time (s) since arming. Deadlines
        stay on the grid of the control period: a tick that starts late counts as an
        overrun, and every deadline that passed with no tick at all as a missed period."""
        now = self.clock()
        if now < self._deadline:
            self.sleep(self._deadline - now)
            self._deadline += self.period
        else:
            passed = int((now - self._deadline) / self.period)  # deadlines behind this one
            self.counters.overruns += 1
            self.counters.missed_periods += passed
            self._deadline += (passed + 1) * self.period
        return self.now()


def retry_outlasts_budget(latency_ms: float | None, budget_s: float) -> str | None:
    """What to say when a read and its retry, both lost, outlast the link budget (``budget_s``)
    on a port whose reply timeout comes from ``latency_ms`` (twice it plus 2 ms a lost reply):
    one lost pair would stop the run. None when it fits (or the latency is not known)."""
    if latency_ms is None:
        return None
    lost_pair_ms = 2 * reply_wait_ms(latency_ms)
    budget_ms = budget_s * 1000
    if lost_pair_ms <= budget_ms:
        return None
    return (f"a lost reply costs about {lost_pair_ms / 2:.0f} ms (latency {latency_ms:g} ms), so "
            f"a read and its retry both lost ({lost_pair_ms:.0f} ms) pass the {budget_ms:g} ms "
            "link budget and stop the run; set the USB latency timer to 1 ms or raise "
            "bus.max_tick_gap_ms")  # fmt: skip
