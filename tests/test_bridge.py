"""The bridge against virtual servos in process: start-up checks before any torque, unit
conversions and limits, every fault of the virtual bus, torque off on close."""

from __future__ import annotations

import logging
import math
import re
from pathlib import Path

import numpy as np
import pytest

from controller.errors import HardwareFault
from controller.interfaces import JointCommand
from controller.records import messages as talk
from firmware_bridge.sim.faults import Faults
from firmware_bridge.sim.virtual_servo import VirtualServo
from tests.bus_helpers import (
    Rig,
    VirtualClock,
    bus_of,
    inprocess,
    sv,
    tankbot,
    torque_states,
)
from tests.helpers import dynswim_log


def opened(rig: Rig) -> Rig:
    rig.bridge.open()
    return rig


def test_open_configures_every_servo_with_torque_off() -> None:
    rig = opened(inprocess())
    cfg, bus = rig.config, rig.bus
    for h in cfg.robot.hinges:
        s = bus.servo(sv(h).id)
        assert not s.torque_on and s.torque_enables == 0
        assert s.get("Return Delay Time") == 0
        assert s.get("Operating Mode") == 0  # host_pd: current control
        assert s.get("Bus Watchdog") == bus_of(cfg).watchdog_ms // 20
        lo, hi = s.get("Min Position Limit"), s.get("Max Position Limit")
        span = math.radians(h.range_deg[1] - h.range_deg[0])
        assert (hi - lo) * 2 * math.pi / 4096 == pytest.approx(span, abs=2e-3)
        kt = cfg.servo_models[sv(h).model].torque_constant
        assert s.get("Current Limit") == round(h.torque_limit / kt / 0.00269)
    rig.bridge.arm()
    assert all(torque_states(bus))
    rig.bridge.close()
    assert not any(torque_states(bus))
    rig.bridge.close()  # twice is fine


def test_close_before_open_is_safe(capsys: pytest.CaptureFixture[str]) -> None:
    """Closing a bridge that never opened (a start-up that failed early) sends nothing,
    warns of nothing, and leaves the bridge able to open and arm afterwards."""
    rig = inprocess()
    rig.bridge.close()
    rig.bridge.close()
    assert rig.bus.stats.packets == 0
    assert capsys.readouterr().err == ""
    assert "torque_off_unconfirmed" not in rig.bridge.info
    rig.bridge.open()
    rig.bridge.arm()
    assert all(torque_states(rig.bus))
    rig.bridge.close()
    assert not any(torque_states(rig.bus))


def test_torque_becomes_goal_current_clamped_to_the_limit() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    cfg = rig.config
    tau = np.array([100.0 if k % 2 else 0.5 for k in range(12)])
    rig.bridge.write(JointCommand("torque", tau))
    for k, h in enumerate(cfg.robot.hinges):
        kt = cfg.servo_models[sv(h).model].torque_constant
        want = min(tau[k], h.torque_limit) / kt / 0.00269 * sv(h).direction
        assert rig.bus.servo(sv(h).id).get("Goal Current") == round(want)
    rig.bridge.close()


def test_positions_in_servo_pd_are_clamped_to_the_joint_limits() -> None:
    rig = opened(inprocess(tankbot("bus.control_mode=servo_pd")))
    rig.bridge.arm()
    assert rig.bus.servo(1).get("Operating Mode") == 5  # current-based position control
    rig.bridge.write(JointCommand("position", np.full(12, 10.0)))  # far past every limit
    for h in rig.config.robot.hinges:
        s = rig.bus.servo(sv(h).id)
        assert s.get("Goal Position") in (s.get("Min Position Limit"), s.get("Max Position Limit"))
    with pytest.raises(HardwareFault, match="servo_pd"):
        rig.bridge.write(JointCommand("torque", np.zeros(12)))
    rig.bridge.close()


def test_read_converts_ticks_to_radians_with_direction() -> None:
    rig = opened(inprocess())
    with rig.bus.lock:
        for h in rig.config.robot.hinges:
            rig.bus.servo(sv(h).id).set("Present Position", 2048 + 512)  # a quarter turn on
    st = rig.bridge.refresh()
    dirs = np.array([sv(h).direction for h in rig.config.robot.hinges])
    # torque is off: the plant leaves the shafts where they were put; 512 of 4096 ticks
    np.testing.assert_allclose(st.q, dirs * math.pi / 4, rtol=0, atol=1e-12)
    rig.bridge.close()


def test_goal_positions_are_radians_turned_into_ticks() -> None:
    rig = opened(inprocess(tankbot("bus.control_mode=servo_pd")))
    rig.bridge.arm()
    rig.bridge.write(JointCommand("position", np.full(12, math.pi / 4)))
    for h in rig.config.robot.hinges:
        assert rig.bus.servo(sv(h).id).get("Goal Position") == 2048 + 512 * sv(h).direction
    rig.bridge.close()


def test_zero_offset_ticks_moves_each_joints_zero() -> None:
    """angle = direction * (tick - 2048 - zero_offset_ticks) * 2 pi / 4096: a servo mounted
    100 ticks on reads 0 at tick 2148, one with direction -1 and offset -200 at 1848."""
    cfg = tankbot("bus.control_mode=servo_pd",
                  "robot.bodies.1.joint.hinges.0.servo.zero_offset_ticks=100",
                  "robot.bodies.3.joint.hinges.0.servo.zero_offset_ticks=-200")  # fmt: skip
    rig = opened(inprocess(cfg))
    with rig.bus.lock:
        rig.bus.servo(1).set("Present Position", 2148 + 512)
        rig.bus.servo(4).set("Present Position", 1848 + 512)
    q = rig.bridge.refresh().q
    assert q[0] == pytest.approx(math.pi / 4, abs=1e-12)  # shoulder_l_sweep, id 1
    assert q[3] == pytest.approx(-math.pi / 4, abs=1e-12)  # shoulder_r_sweep, id 4, direction -1
    with rig.bus.lock:
        rig.bus.servo(1).set("Present Position", 2148)
        rig.bus.servo(4).set("Present Position", 1848)
    rig.bridge.arm()
    rig.bridge.write(JointCommand("position", np.zeros(12)))
    assert rig.bus.servo(1).get("Goal Position") == 2148
    assert rig.bus.servo(4).get("Goal Position") == 1848
    assert rig.bus.servo(2).get("Goal Position") == 2048  # no offset
    rig.bridge.close()


def test_missing_servo_fails_before_any_torque() -> None:
    rig = inprocess()
    del rig.bus.servos[9]
    with pytest.raises(HardwareFault, match=r"id 9 \(knee_l\) does not answer"):
        rig.bridge.open()
    assert all(s.torque_enables == 0 for s in rig.bus.servos.values())


def test_wrong_model_fails_naming_both_models() -> None:
    rig = inprocess()
    rig.bus.servos[3] = VirtualServo(3, "XL430-W250")
    rig.bus.servos[3].set("Baud Rate", 6)
    with pytest.raises(HardwareFault, match=r"id 3 \(elbow_l\) is model number 1060.*XW430-T200"):
        rig.bridge.open()
    assert all(s.torque_enables == 0 for s in rig.bus.servos.values())


def test_hardware_error_before_start_refuses_to_arm() -> None:
    rig = inprocess()
    rig.bus.inject("overload", 7)
    with pytest.raises(HardwareFault, match=r"id 7 \(hip_l_sweep\): overload"):
        rig.bridge.open()
    assert all(s.torque_enables == 0 for s in rig.bus.servos.values())


def cycles(rig: Rig, n: int) -> None:
    for _ in range(n):
        rig.bridge.read()
        rig.bridge.write(JointCommand("torque", np.zeros(12)))


@pytest.mark.parametrize(
    "faults", [Faults(drop=0.1, seed=3), Faults(corrupt=0.1, seed=4)], ids=["drop", "corrupt"]
)
def test_lost_and_damaged_replies_ride_the_link_budget(faults: Faults) -> None:
    """Lost and damaged replies are retried and ridden out within the default budgets (100
    ms watchdog, 50 ms of silence or without a good cycle): on a virtual clock, where a lost
    reply costs the reply timeout of an adapter with the 1 ms latency timer and nothing else
    moves time (in real time a loaded machine's scheduling gap stopped it: "silent for 55 ms
    (budget 50 ms)")."""
    rig = opened(inprocess())  # open first: start-up is strict
    rig.bus.faults = faults
    rig.bridge.arm()
    cycles(rig, 150)
    c = rig.bridge.counters
    assert c.errors > 0 and c.retries > 0 and c.cycles == 150
    assert rig.bus.stats.dropped + rig.bus.stats.corrupted > 0
    assert c.max_silence_s < c.gap_budget_s == 0.05 and c.max_unheard_s < 0.05
    if faults.drop:  # a lost reply costs the reply timeout (~4 ms), not nothing
        assert c.max_unheard_s > 0.004
    assert all(torque_states(rig.bus))  # the servos' watchdog never tripped
    rig.bridge.close()
    assert not any(torque_states(rig.bus))


def test_slow_replies_within_the_timeout_are_fine() -> None:
    rig = opened(inprocess())
    rig.bus.faults = Faults(delay_s=0.003)
    rig.bridge.arm()
    cycles(rig, 20)
    assert rig.bridge.counters.errors == 0
    assert rig.bridge.counters.cycle_time_s / 20 >= 0.003
    rig.bridge.close()


def test_replies_later_than_the_timeout_count_as_errors() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()  # before the delay: 12 torque-on writes 50 ms apart trip the watchdog
    rig.bus.faults = Faults(delay_s=0.01)  # the reply timeout here is ~4 ms
    cycles(rig, 3)
    assert rig.bridge.counters.errors >= 1
    rig.bus.faults = Faults()
    rig.bridge.close()
    assert not any(torque_states(rig.bus))


def test_a_bus_gone_quiet_stops_the_run_once_the_link_budget_has_passed() -> None:
    """The grace for failed cycles is time, not a count: with every reply lost, the reads
    keep the last good state until 50 ms of bus time (half the 100 ms watchdog) have passed
    since the last good cycle, then the run stops naming the servos not heard from; the
    servos are still driven (their watchdog has not tripped). A budget set by hand moves it."""
    for budget_ms in (50.0, 200.0):
        rig = opened(inprocess(tankbot(f"bus.max_tick_gap_ms={budget_ms}")))
        rig.bridge.arm()
        cycles(rig, 2)
        rig.bus.faults = Faults(drop=1.0)
        t_good = rig.bridge.link.last_good
        kept = 0
        with pytest.raises(HardwareFault) as err:
            for _ in range(1000):  # bounded: a budget never enforced fails here, not hangs
                rig.bridge.read()  # the last good state kept
                kept += 1
                rig.bridge.write(JointCommand("torque", np.zeros(12)))
        t_stop = rig.clock.now() - t_good
        c = rig.bridge.counters
        assert budget_ms / 1000 < t_stop < budget_ms / 1000 + 0.012  # one failed cycle past it
        assert kept >= 3 and c.failed_cycles == kept + 1
        assert re.search(rf"no good cycle for {t_stop * 1000:.0f} ms \(budget {budget_ms:g} ms"
                         r".*not heard from servo id 1 \(shoulder_l_sweep\), id 2 .*id 12 "
                         r"\(knee_r\); stopping", str(err.value))  # fmt: skip
        assert rig.bridge.bus_summary()["max_gap_ms"] == pytest.approx(t_stop * 1000, abs=1e-3)
        assert all(torque_states(rig.bus))  # still driven when it stopped
        rig.bus.faults = Faults()
        rig.bridge.close()
        assert not any(torque_states(rig.bus))


def test_a_vanished_servo_stops_the_run_and_the_rest_go_limp() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    cycles(rig, 3)
    rig.bus.inject("vanish", 5)
    with pytest.raises(HardwareFault, match=r"no good cycle for .* not heard from servo id 5"):
        cycles(rig, 50)
    rig.bridge.close()
    assert not any(torque_states(rig.bus))
    assert rig.bridge.info["torque_off_unconfirmed"] == [5]


@pytest.mark.parametrize(("kind", "word"), [("overheat", "overheating"), ("overload", "overload")])
def test_hardware_errors_stop_the_run_naming_the_servo(kind: str, word: str) -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    cycles(rig, 3)
    rig.bus.inject(kind, 4)
    with pytest.raises(HardwareFault, match=rf"id 4 \(shoulder_r_sweep\): {word}"):
        cycles(rig, 2)
    rig.bridge.close()
    assert not any(torque_states(rig.bus))


def test_close_goes_on_past_a_dead_servo() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    rig.bus.inject("vanish", 1)
    rig.bridge.close()
    assert not any(s.torque_on for i, s in rig.bus.servos.items() if i != 1)
    assert rig.bridge.info["torque_off_unconfirmed"] == [1]


def test_arming_refuses_a_joint_standing_outside_its_range() -> None:
    rig = opened(inprocess())
    with rig.bus.lock:
        rig.bus.servo(3).set("Present Position", 2048 + 1400)  # elbow_l ~123 deg, range to 90
    with pytest.raises(HardwareFault, match=r"joint elbow_l \(id 3\) at 12\d\.\d deg, outside"):
        rig.bridge.arm()
    assert all(s.torque_enables == 0 for s in rig.bus.servos.values())


def test_a_joint_driven_past_its_range_stops_the_run() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    cycles(rig, 2)
    with rig.bus.lock:
        rig.bus.servo(7).set("Present Position", 2048 - 1200)  # hip_l_sweep -105 deg
    with pytest.raises(HardwareFault, match="hip_l_sweep"):
        cycles(rig, 1)
    rig.bridge.close()
    assert not any(torque_states(rig.bus))


def test_low_supply_voltage_refuses_to_start() -> None:
    rig = inprocess()
    rig.bus.servo(2).set("Present Input Voltage", 95)
    with pytest.raises(HardwareFault, match=r"id 2 \(shoulder_l_roll\): supply 9.5 V"):
        rig.bridge.open()


def test_a_lost_port_is_a_fault_and_close_still_tries_every_servo() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    calls: list[int] = []

    def unplugged(packet: object) -> int:
        calls.append(1)
        raise OSError(5, "Input/output error")

    rig.port.writePort = unplugged  # type: ignore[method-assign]
    with pytest.raises(HardwareFault, match="port inprocess failed"):
        cycles(rig, 1)
    rig.bridge.close()
    assert rig.bridge.info["torque_off_unconfirmed"] == list(range(1, 13))
    assert len(calls) >= 1 + 12  # the failed read, then every servo tried on close


def test_firmware_without_fast_sync_read_falls_back_to_sync_read() -> None:
    rig = inprocess()
    rig.bus.fast_reads = False
    rig.bridge.open()
    assert rig.bridge.info["fast_sync_read"] is False
    rig.bridge.arm()
    cycles(rig, 5)
    assert rig.bridge.counters.failed_cycles == 0
    rig.bridge.close()
    rig = opened(inprocess())
    assert rig.bridge.info["fast_sync_read"] is True


def test_close_broadcasts_torque_off_before_confirming_each_servo() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    seen: list[tuple[int, int]] = []
    handle = rig.bus.handle

    def spy(data: bytes, baudrate: int | None = None) -> bytes:
        seen.append((data[4], data[7]))  # (id, instruction)
        return handle(data, baudrate)

    rig.bus.handle = spy  # type: ignore[method-assign]
    rig.bridge.close()
    assert seen[0] == (0xFE, 0x03)  # one broadcast Write first
    assert [i for i, _ in seen[1:]] == list(range(1, 13))
    assert not any(torque_states(rig.bus))


def test_servo_pd_caps_the_current_with_goal_current() -> None:
    rig = opened(inprocess(tankbot("bus.control_mode=servo_pd")))
    for h in rig.config.robot.hinges:
        s = rig.bus.servo(sv(h).id)
        assert s.get("Goal Current") == s.get("Current Limit") > 0
        assert s.get("PWM Limit") == 885
    rig.bridge.close()


def test_the_read_block_comes_from_the_control_tables() -> None:
    """Each cycle reads Indirect Data 1-13 (224), mapped at Indirect Address 1 (168) onto
    Hardware Error Status (70), Torque Enable (64), Bus Watchdog (98) and the present
    current/velocity/position block (126-135), byte by byte."""
    from controller.errors import InputError
    from firmware_bridge.control_table import load_table
    from firmware_bridge.status import status_block

    indirect, data, mapping = status_block(
        (load_table("XW540-T260"), load_table("XW430-T200")), "x"
    )
    assert (indirect, data) == (168, 224)
    targets = [int.from_bytes(mapping[j : j + 2], "little") for j in range(0, len(mapping), 2)]
    assert targets == [70, 64, 98, *range(126, 136)]
    with pytest.raises(InputError, match="xl320"):
        status_block((load_table("XL320"),), "robot.yaml")


def test_a_servo_gone_mid_read_is_a_bus_error_naming_it() -> None:
    """The bus tools read through ServoBus: a servo that stops answering is a BusError (a
    HardwareFault) naming it and the item, after its retries; not a bare OSError."""
    from firmware_bridge.port import open_port
    from firmware_bridge.robot_bus import read_angles, servo_bus
    from firmware_bridge.servo_bus import STARTUP_TRIES, BusError
    from firmware_bridge.units import JointUnits

    rig = inprocess()
    port = open_port("inprocess", bus_of(rig.config).baudrate, rig.port)
    servos = servo_bus(rig.config, port, "inprocess")
    units = JointUnits.from_config(rig.config)
    assert read_angles(servos, units).shape == (12,)
    rig.bus.inject("vanish", 5)
    before = servos.retries
    with pytest.raises(BusError, match=r"servo id 5 \(shoulder_r_roll\): reading Present Position"):
        read_angles(servos, units)
    assert servos.retries == before + STARTUP_TRIES - 1  # tried as often as start-up tries
    assert servos.torque_off() == [5]


@pytest.fixture
def clock() -> VirtualClock:
    """The bridge's clock, moved by hand: its sleeps advance it (no real waiting)."""
    return VirtualClock()


def test_each_cycle_is_one_read_and_one_write() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    before = rig.bus.stats.packets
    cycles(rig, 5)
    assert rig.bus.stats.packets - before == 10  # the status comes with the present values
    rig.bridge.close()


@pytest.mark.parametrize("ids", [[3], [3, 8]])
def test_a_tripped_watchdog_stops_the_run_at_the_next_read_naming_the_servos(
    ids: list[int],
) -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    cycles(rig, 3)
    with rig.bus.lock:
        for i in ids:
            rig.bus.servo(i).set("Bus Watchdog", -1)  # what the firmware does when it trips
    before = rig.bus.stats.packets
    names = {3: "id 3 (elbow_l)", 8: "id 8 (hip_l_roll)"}
    want = ", ".join(names[i] for i in ids)
    with pytest.raises(HardwareFault, match=rf"Bus Watchdog stopped servo {re.escape(want)}:"):
        rig.bridge.read()
    assert rig.bus.stats.packets - before == 1  # found in the cycle's own read
    rig.bridge.close()
    assert not any(torque_states(rig.bus))


def test_torque_gone_off_on_a_servo_stops_the_run_naming_it() -> None:
    rig = opened(inprocess())
    rig.bridge.arm()
    cycles(rig, 2)
    with rig.bus.lock:
        rig.bus.servo(6).set("Torque Enable", 0)  # e.g. rebooted by a brown-out
    with pytest.raises(HardwareFault, match=r"torque went off on servo id 6 \(elbow_r\)"):
        rig.bridge.read()
    rig.bridge.close()


def test_a_hardware_error_is_read_from_the_status_block() -> None:
    """The error bits come with the cycle's read: no Hardware Error Status read after it."""
    rig = opened(inprocess())
    rig.bridge.arm()
    cycles(rig, 2)
    rig.bus.inject("overload", 10)
    before = rig.bus.stats.packets
    with pytest.raises(HardwareFault, match=r"id 10 \(hip_r_sweep\): overload"):
        rig.bridge.read()
    assert rig.bus.stats.packets - before == 1
    rig.bridge.close()


def test_the_bus_left_silent_past_the_budget_stops_the_run(clock: VirtualClock) -> None:
    rig = opened(inprocess(clock=clock, wire=False))
    rig.bridge.arm()
    cycles(rig, 2)
    clock.t += 0.045  # within half the 100 ms watchdog
    cycles(rig, 1)
    clock.t += 0.06
    with pytest.raises(HardwareFault, match=r"stalled: the bus was silent for 60 ms .*budget 50"):
        rig.bridge.read()
    s = rig.bridge.bus_summary()
    assert s["max_silence_ms"] == pytest.approx(60.0) and s["tick_gap_budget_ms"] == 50.0
    rig.bridge.close()
    rig = opened(inprocess(tankbot("bus.max_tick_gap_ms=80"), clock=clock, wire=False))
    rig.bridge.arm()
    cycles(rig, 1)
    clock.t += 0.06
    cycles(rig, 1)  # within a budget set by hand
    rig.bridge.close()


def test_late_ticks_count_the_periods_they_missed(clock: VirtualClock) -> None:
    rig = opened(inprocess(clock=clock, wire=False))  # 100 Hz
    rig.bridge.arm()
    t0 = clock.t
    rig.bridge.wait()
    assert clock.t == pytest.approx(t0 + 0.01)  # slept to the first deadline
    clock.t += 0.035  # away 3.5 periods: deadlines t0 + 0.02, 0.03, 0.04 passed
    rig.bridge.wait()
    c = rig.bridge.counters  # this late tick serves the last; the two before had none
    assert (c.overruns, c.missed_periods) == (1, 2)
    assert clock.t == pytest.approx(t0 + 0.045)  # no sleep: it is late
    rig.bridge.wait()  # deadlines stay on the grid: the next one is t0 + 0.05
    assert clock.t == pytest.approx(t0 + 0.05)
    assert rig.bridge.bus_summary()["missed_periods"] == 2
    rig.bridge.close()


def test_a_failed_streak_names_the_servo_it_waited_for() -> None:
    """Servo 5 gone: the streak's reads hear ids 1-4 (they answer before it), so only id 5
    and those after it on the bus are named as not heard from."""
    rig = opened(inprocess())
    rig.bridge.arm()
    cycles(rig, 2)
    rig.bus.inject("vanish", 5)
    with pytest.raises(
        HardwareFault,
        match=r"failed cycles in a row, waiting for servo id 5 \(shoulder_r_roll\) \(no "
        r"answer\); not heard from servo id 5 \(shoulder_r_roll\), id 6 \(elbow_r\), .*id 12 "
        r"\(knee_r\); stopping",
    ):
        cycles(rig, 50)
    s = rig.bridge.bus_summary()
    assert s["failed_streak_waiting_for"] == "id 5 (shoulder_r_roll)"
    assert s["not_heard_from"][0] == "id 5 (shoulder_r_roll)" and len(s["not_heard_from"]) == 8
    rig.bridge.close()


def test_torque_off_unconfirmed_only_once_torque_was_asked_for(
    caplog: pytest.LogCaptureFixture, capsys: pytest.CaptureFixture[str]
) -> None:
    """A start-up that fails before arming never enabled torque: close still sends torque
    off, but warns of nothing and reports nothing unconfirmed. The warning is a ``dynswim``
    log record (so -q, -v and run.log apply), not a write to stderr."""
    with dynswim_log(caplog) as records:
        rig = inprocess()
        del rig.bus.servos[9]
        with pytest.raises(HardwareFault, match="does not answer"):
            rig.bridge.open()
        rig.bridge.close()
        assert "torque_off_unconfirmed" not in rig.bridge.bus_summary()
        assert not records
        rig = opened(inprocess())
        rig.bridge.arm()
        rig.bus.inject("vanish", 2)
        rig.bridge.close()
    assert rig.bridge.bus_summary()["torque_off_unconfirmed"] == [2]
    assert [(r.name, r.levelno) for r in records] == [("dynswim.bridge", logging.WARNING)]
    assert "could not confirm torque off on servo id 2" in records[0].getMessage()
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("seed", range(1, 9))
def test_start_up_rides_out_the_loss_the_loop_rides_out(seed: int) -> None:
    """5 % of replies lost from the first byte: start-up (about 300 transfers) retries as
    the loop does and arms every servo (it failed on 5 of 7 seeds). On a virtual clock: each
    lost reply costs the SDK's timeout in virtual time, not 34 ms of a busy wait."""
    rig = inprocess(faults=Faults(drop=0.05, seed=seed))
    rig.bridge.open()
    rig.bridge.arm()
    assert all(torque_states(rig.bus))
    assert rig.bus.stats.dropped > 0 and rig.bridge.counters.retries > 0
    rig.bridge.close()


def test_open_warns_of_a_slow_usb_latency_timer_with_the_fix(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    """An FTDI adapter left at its 16 ms latency timer: open() says so and how to fix it
    (and is quiet at 1 ms), as a ``dynswim`` warning record."""
    from firmware_bridge import port

    timer = tmp_path / "inprocess" / "latency_timer"  # the rig's port is named "inprocess"
    timer.parent.mkdir()
    timer.write_text("16\n")
    monkeypatch.setattr(port, "USB_SERIAL_SYSFS", tmp_path)
    with dynswim_log(caplog) as records:
        rig = opened(inprocess())
        rig.bridge.close()
        assert [(r.name, r.levelno) for r in records] == [("dynswim.bridge", logging.WARNING)]
        text = records[0].getMessage()
        assert text.startswith("warning: inprocess: USB latency timer is 16 ms, not 1 ms")
        assert f"echo 1 | sudo tee {timer}" in text
        assert rig.bridge.info["latency_timer_ms"] == 16.0
        timer.write_text("1\n")
        records.clear()
        opened(inprocess()).bridge.close()
        assert not records


def test_bridge_warnings_follow_quiet_and_reach_the_console_as_one_line(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Through the CLI's logging set-up: ``dynswim: warning: ...`` on stderr, also under -q
    (warnings are what -q keeps)."""
    talk.setup(quiet=True)  # its console handler writes to this test's captured stderr
    try:
        rig = opened(inprocess())
        rig.bridge.arm()
        rig.bus.inject("vanish", 3)
        rig.bridge.close()
    finally:
        for h in [h for h in talk.log.handlers if getattr(h, "_dynswim_console", False)]:
            talk.log.removeHandler(h)
    err = capsys.readouterr().err
    assert err.startswith("dynswim: warning: could not confirm torque off on servo id 3;")
    assert len(err.splitlines()) == 1


def test_a_fast_sync_read_reply_from_the_wrong_servos_is_refused() -> None:
    """A Fast Sync Read reply of the right length whose entries come from other servos (here
    ids 1 and 2 swapped) is a failed read, never decoded into the wrong joints."""
    from firmware_bridge.sim.protocol import BROADCAST_ID, Framer, Inst, encode

    rig = opened(inprocess())
    assert rig.bridge.info["fast_sync_read"] is True
    with rig.bus.lock:
        for i in range(1, 13):
            rig.bus.servo(i).set("Present Position", 2048 + 10 * i)
    handle = rig.bus.handle

    def swapped(data: bytes, baudrate: int | None = None) -> bytes:
        [p] = Framer().feed(data)
        if p.instruction == Inst.FAST_SYNC_READ:
            ids = bytearray(p.params[4:])
            ids[0], ids[1] = ids[1], ids[0]
            data = encode(BROADCAST_ID, p.instruction, p.params[:4] + bytes(ids))
        return handle(data, baudrate)

    rig.bus.handle = swapped  # type: ignore[method-assign]
    errors = rig.bridge.counters.errors
    with pytest.raises(HardwareFault, match="sync read of the present state failed"):
        rig.bridge.refresh()
    assert rig.bridge.counters.errors > errors  # each try counted as a failed read
    rig.bus.handle = handle  # type: ignore[method-assign]
    q = rig.bridge.refresh().q
    assert q[0] < q[1]  # id 1 at 2058 ticks, id 2 at 2068
    rig.bridge.close()


def test_arm_turns_every_torque_off_again_when_one_does_not_confirm() -> None:
    """Servo 12 answers its Torque Enable writes but stays off (say a brown-out reboots
    it): arm() fails naming it and turns torque off on the eleven it did enable: all or
    none."""
    rig = opened(inprocess())
    s12 = rig.bus.servo(12)
    write = s12.write

    def stays_off(address: int, data: bytes) -> int:
        torque = s12.table["Torque Enable"].address
        if address <= torque < address + len(data):
            data = bytes(data[: torque - address]) + b"\x00" + bytes(data[torque - address + 1 :])
        return write(address, data)

    s12.write = stays_off  # type: ignore[method-assign]
    with pytest.raises(HardwareFault, match=r"torque did not go on on servo id 12 \(knee_r\)"):
        rig.bridge.arm()
    assert sum(s.torque_enables for s in rig.bus.servos.values()) == 11  # the others went on
    assert not any(torque_states(rig.bus))


@pytest.mark.parametrize(("fails", "armed"), [(8, True), (10_000, False)])
def test_torque_on_is_retried_for_its_window_before_it_fails(fails: int, armed: bool) -> None:
    """Torque-on's read-back failing 8 times (past the 5 start-up tries, within the 0.2 s
    window: a loaded host) still arms every servo; failing for the whole window, arm fails
    saying the read-back failed (not that torque stayed off), and torque is off again."""
    rig = opened(inprocess())
    read_once = rig.bridge._read_once
    left = [fails]

    def flaky(strict: bool, fast: bool | None = None) -> object:
        if left[0] > 0 and rig.bridge._torque_asked:  # torque-on's read-backs
            left[0] -= 1
            rig.clock.sleep(0.004)  # a reply timeout
            return None
        return read_once(strict, fast)

    rig.bridge._read_once = flaky  # type: ignore[assignment,method-assign]
    if armed:
        rig.bridge.arm()
        assert all(torque_states(rig.bus)) and rig.bridge.counters.retries >= 8
        rig.bridge._read_once = read_once  # type: ignore[method-assign]
    else:
        with pytest.raises(HardwareFault, match=r"could not confirm torque on: \d+ status "
                           r"reads in 2\d\d ms failed \(all turned off again\)"):  # fmt: skip
            rig.bridge.arm()
        assert not any(torque_states(rig.bus))
    rig.bridge.close()


def test_a_good_cycle_too_long_after_the_last_is_named_so(clock: VirtualClock) -> None:
    """No failed cycle, but the next good one came 60 ms after the last (the host sent its
    write in between, so it was not silent): the reason says so, not "0 failed cycles"."""
    rig = opened(inprocess(clock=clock, wire=False))
    rig.bridge.arm()
    cycles(rig, 2)
    rig.bridge.read()
    clock.t += 0.03
    rig.bridge.write(JointCommand("torque", np.zeros(12)))
    clock.t += 0.03
    with pytest.raises(HardwareFault, match=r"^bus: 60 ms between two good cycles \(budget 50"):
        rig.bridge.read()
    rig.bridge.close()


def test_open_warns_when_a_lost_read_and_its_retry_outlast_the_link_budget(
    caplog: pytest.LogCaptureFixture,
) -> None:
    """A port whose reply timeout is the SDK's 16 ms latency (a pty, an adapter not yet set
    to 1 ms): a read and its retry both lost take ~68 ms, past the 50 ms budget; open()
    says so with what to change. At 1 ms (8 ms), or with a roomier budget, it is quiet."""
    for latency, budget, warned in ((16.0, None, True), (1.0, None, False), (16.0, 100, False)):
        config = tankbot() if budget is None else tankbot(f"bus.max_tick_gap_ms={budget}")
        caplog.clear()
        with dynswim_log(caplog) as records:
            rig = inprocess(config)
            rig.port.latency_ms = latency
            opened(rig).bridge.close()
        texts = [r.getMessage() for r in records if "link budget" in r.getMessage()]
        assert bool(texts) == warned, texts
        if warned:
            assert "a lost reply costs about 34 ms" in texts[0] and "(68 ms)" in texts[0]
            assert "set the USB latency timer to 1 ms or raise bus.max_tick_gap_ms" in texts[0]
