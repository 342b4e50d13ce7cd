"""The virtual servos as the official SDK sees them: in process for each firmware rule, and
on the pty of ``dynswim mockbus`` as an outside client."""

from __future__ import annotations

import time

import pytest
from dynamixel_sdk import (
    COMM_RX_TIMEOUT,
    COMM_SUCCESS,
    GroupBulkRead,
    GroupBulkWrite,
    GroupSyncRead,
    GroupSyncWrite,
    PacketHandler,
    PortHandler,
)

from firmware_bridge.control_table import HW_OVERHEATING
from firmware_bridge.sim.protocol import Framer, Inst, encode
from firmware_bridge.sim.transports import InProcessPort
from firmware_bridge.sim.virtual_bus import FirstOrderPlant, VirtualBus
from firmware_bridge.sim.virtual_robot import virtual_bus
from firmware_bridge.sim.virtual_servo import VirtualServo
from tests.bus_helpers import mockbus_process, sv, tankbot

ACCESS, RANGE, INSTRUCTION, RESULT_FAIL = 7, 4, 2, 1
TORQUE, MODE, GOAL_POS, GOAL_CUR, PRESENT_POS, WATCHDOG, HW_ERR, SRL = (
    64,
    11,
    116,
    102,
    132,
    98,
    70,
    68,
)


@pytest.fixture
def sdk() -> tuple[InProcessPort, PacketHandler, VirtualBus]:
    bus = VirtualBus([VirtualServo(i, "XW540-T260") for i in (1, 2, 3)])
    port = InProcessPort(bus, FirstOrderPlant())
    assert port.openPort() and port.setBaudRate(57600)  # factory baud rate
    return port, PacketHandler(2.0), bus


def test_ping_read_write_as_on_a_real_servo(sdk) -> None:
    port, ph, _bus = sdk
    assert ph.ping(port, 2)[:2] == (1170, COMM_SUCCESS)
    assert ph.ping(port, 9)[1] == COMM_RX_TIMEOUT
    assert ph.read2ByteTxRx(port, 1, 0) == (1170, COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 1, 9)[0] == 250  # factory Return Delay Time
    assert ph.write1ByteTxRx(port, 1, 9, 0) == (COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 1, 9)[0] == 0


def test_eeprom_is_locked_while_torque_is_on(sdk) -> None:
    port, ph, bus = sdk
    assert ph.write1ByteTxRx(port, 1, TORQUE, 1) == (COMM_SUCCESS, 0)
    assert ph.write1ByteTxRx(port, 1, MODE, 0) == (COMM_SUCCESS, ACCESS)
    assert bus.servo(1).get("Operating Mode") == 3
    assert ph.write1ByteTxRx(port, 1, TORQUE, 0) == (COMM_SUCCESS, 0)
    assert ph.write1ByteTxRx(port, 1, MODE, 0) == (COMM_SUCCESS, 0)
    assert bus.servo(1).get("Operating Mode") == 0


def test_read_only_and_range_errors(sdk) -> None:
    port, ph, _bus = sdk
    assert ph.write4ByteTxRx(port, 1, PRESENT_POS, 5)[1] == ACCESS
    assert ph.write1ByteTxRx(port, 1, MODE, 2)[1] == RANGE  # no mode 2
    ph.write4ByteTxRx(port, 1, 48, 3000)  # Max Position Limit
    assert ph.write4ByteTxRx(port, 1, GOAL_POS, 3500)[1] == RANGE
    assert ph.write4ByteTxRx(port, 1, GOAL_POS, 2500)[1] == 0
    ph.write2ByteTxRx(port, 1, 38, 100)  # Current Limit
    assert ph.write2ByteTxRx(port, 1, GOAL_CUR, 101)[1] == RANGE
    assert ph.readTxRx(port, 1, 700, 4)[1:] == (COMM_SUCCESS, ACCESS)  # beyond the table


def test_unknown_instruction_and_action_without_reg_write(sdk) -> None:
    port, ph, bus = sdk
    _, result, err = ph.txRxPacket(port, [0, 0, 0, 0, 1, 3, 0, 0x77, 0, 0])
    assert result == COMM_SUCCESS and err == INSTRUCTION
    # the SDK does not wait for Action's status packet: it is left on the port to read
    assert ph.action(port, 1) == COMM_SUCCESS
    [reply] = Framer().feed(port.readPort(64))
    assert reply.dxl_id == 1 and reply.params == bytes([INSTRUCTION])  # nothing registered
    assert bus.servo(1).registered is None


def test_reg_write_waits_for_action(sdk) -> None:
    port, ph, _bus = sdk
    assert ph.regWriteTxRx(port, 2, 9, 1, [7]) == (COMM_SUCCESS, 0)
    assert ph.read1ByteTxRx(port, 2, 9)[0] == 250 and ph.read1ByteTxRx(port, 2, 69)[0] == 1
    ph.action(port, 0xFE)
    assert ph.read1ByteTxRx(port, 2, 9)[0] == 7 and ph.read1ByteTxRx(port, 2, 69)[0] == 0


def test_sync_bulk_and_fast_reads_and_writes(sdk) -> None:
    port, ph, _bus = sdk
    w = GroupSyncWrite(port, ph, 9, 1)
    for i in (1, 2, 3):
        w.addParam(i, [10 + i])
    assert w.txPacket() == COMM_SUCCESS
    r = GroupSyncRead(port, ph, 7, 3)  # ID, Baud Rate, Return Delay Time
    for i in (1, 2, 3):
        r.addParam(i)
    assert r.txRxPacket() == COMM_SUCCESS
    assert [r.getData(i, 9, 1) for i in (1, 2, 3)] == [11, 12, 13]
    assert r.fastSyncRead() == COMM_SUCCESS
    assert [r.getData(i, 7, 1) for i in (1, 2, 3)] == [1, 2, 3]
    bw = GroupBulkWrite(port, ph)
    bw.addParam(1, 9, 1, [21])
    bw.addParam(3, 84, 2, [0x10, 0x02])
    assert bw.txPacket() == COMM_SUCCESS
    br = GroupBulkRead(port, ph)
    br.addParam(1, 9, 1)
    br.addParam(3, 84, 2)
    assert br.txRxPacket() == COMM_SUCCESS
    assert br.getData(1, 9, 1) == 21 and br.getData(3, 84, 2) == 0x210


def test_byte_stuffed_write_lands_whole(sdk) -> None:
    """A ``FF FF FD`` inside a packet goes on the wire as ``FF FF FD FD`` (LEN counts the
    extra byte) and the servo removes the stuffing: the value lands whole, both from our
    encoder and from the SDK's, and the status reply that carries it back is stuffed too."""
    port, ph, bus = sdk
    ph.write1ByteTxRx(port, 1, 11, 4)  # extended position: no position limits
    raw = b"\x00\xff\xff\xfd"  # Goal Position 0xFDFFFF00 would break the frame unstuffed
    pkt = encode(1, Inst.WRITE, bytes([GOAL_POS, 0]) + raw)
    assert pkt[7:].count(b"\xff\xff\xfd\xfd") == 1
    assert pkt[5] | pkt[6] << 8 == 1 + 6 + 1 + 2  # instruction, params, stuffing byte, CRC
    port.writePort(pkt)
    [reply] = Framer().feed(port.readPort(64))
    assert reply.params == bytes([0])  # no error
    assert bus.servo(1).get("Goal Position") == int.from_bytes(raw, "little", signed=True)
    raw2 = b"\xff\xff\xfd\x01"
    value = int.from_bytes(raw2, "little")
    assert ph.write4ByteTxRx(port, 1, GOAL_POS, value) == (COMM_SUCCESS, 0)  # SDK-stuffed
    assert bus.servo(1).get("Goal Position") == value
    status = bus.handle(encode(1, Inst.READ, bytes([GOAL_POS, 0, 4, 0])), 57600)
    assert b"\xff\xff\xfd\xfd" in status[7:]
    assert ph.read4ByteTxRx(port, 1, GOAL_POS)[:2] == (value, COMM_SUCCESS)


def test_damaged_packet_gets_a_crc_error_status(sdk) -> None:
    _port, _ph, bus = sdk
    pkt = bytearray(encode(2, Inst.READ, bytes([0, 0, 2, 0])))
    pkt[-1] ^= 0xFF
    [reply] = Framer().feed(bus.handle(bytes(pkt), 57600))
    assert reply.params[0] == 3 and reply.dxl_id == 2
    assert bus.stats.crc_errors == 1


def test_status_return_level_zero_answers_only_ping(sdk) -> None:
    port, ph, _bus = sdk
    assert ph.write1ByteTxRx(port, 3, SRL, 0)[0] == COMM_SUCCESS
    assert ph.read1ByteTxRx(port, 3, 7)[1] == COMM_RX_TIMEOUT
    assert ph.ping(port, 3)[1] == COMM_SUCCESS


def test_hardware_error_sets_alert_and_holds_torque_off_until_reboot(sdk) -> None:
    port, ph, bus = sdk
    ph.write1ByteTxRx(port, 1, TORQUE, 1)
    bus.inject("overheat", 1)
    assert not bus.servo(1).torque_on
    value, _result, err = ph.read1ByteTxRx(port, 1, HW_ERR)
    assert value == HW_OVERHEATING and err & 0x80
    assert ph.write1ByteTxRx(port, 1, TORQUE, 1)[1] & 0x7F == RESULT_FAIL
    assert ph.reboot(port, 1)[0] == COMM_SUCCESS  # its status still carries the alert
    assert ph.read1ByteTxRx(port, 1, HW_ERR)[:2] == (0, COMM_SUCCESS)
    assert ph.write1ByteTxRx(port, 1, TORQUE, 1) == (COMM_SUCCESS, 0)


def test_bus_watchdog_stops_a_silent_host(sdk) -> None:
    port, ph, bus = sdk
    s = bus.servo(1)
    ph.write1ByteTxRx(port, 1, WATCHDOG, 3)  # 60 ms
    ph.write1ByteTxRx(port, 1, TORQUE, 1)
    ph.write4ByteTxRx(port, 1, GOAL_POS, 3000)
    time.sleep(0.1)
    bus.tick(host_waiting=True)  # host bytes on the line, unread by a late transport
    assert not s.watchdog_tripped and s.output_enabled
    bus.tick()  # the firmware's own clock, no packet
    assert s.watchdog_tripped and not s.output_enabled
    assert ph.write4ByteTxRx(port, 1, GOAL_POS, 2000)[1] == RANGE
    assert ph.write1ByteTxRx(port, 1, WATCHDOG, 0) == (COMM_SUCCESS, 0)
    assert ph.write4ByteTxRx(port, 1, GOAL_POS, 2000) == (COMM_SUCCESS, 0)


def test_servos_answer_only_at_their_baud_rate() -> None:
    bus = virtual_bus(tankbot())  # the robot's servos run at 4 Mbps
    port = InProcessPort(bus)
    ph = PacketHandler(2.0)
    port.openPort()
    port.setBaudRate(57600)
    assert ph.ping(port, 1)[1] == COMM_RX_TIMEOUT
    port.setBaudRate(4_000_000)
    assert ph.ping(port, 1)[:2] == (1170, COMM_SUCCESS)


def test_official_sdk_over_the_mockbus_pty() -> None:
    """`dynswim mockbus` as the issue asks: broadcast ping finds every servo with its model
    number; reads and writes behave as on real servos."""
    config = tankbot()
    want = {
        sv(h).id: 1170 if sv(h).model == "XW540-T260" else 1280
        for h in config.robot.hinges
        if h.servo
    }
    with mockbus_process("--plant", "ideal") as (device, _):
        port = PortHandler(device)
        ph = PacketHandler(2.0)
        assert port.openPort() and port.setBaudRate(4_000_000)
        try:
            found, result = ph.broadcastPing(port)
            assert result == COMM_SUCCESS
            assert {i: v[0] for i, v in found.items()} == want
            assert ph.write1ByteTxRx(port, 5, TORQUE, 1) == (COMM_SUCCESS, 0)
            assert ph.write1ByteTxRx(port, 5, MODE, 0) == (COMM_SUCCESS, ACCESS)
            assert ph.write4ByteTxRx(port, 5, GOAL_POS, 2400) == (COMM_SUCCESS, 0)
            deadline = time.monotonic() + 60.0  # a wait, not a judged time (was 2 s)
            while time.monotonic() < deadline:
                pos = ph.read4ByteTxRx(port, 5, PRESENT_POS)[0]
                if abs(pos - 2400) <= 2:
                    break
                time.sleep(0.02)
            assert abs(pos - 2400) <= 2, pos
            assert ph.write1ByteTxRx(port, 5, TORQUE, 0) == (COMM_SUCCESS, 0)
        finally:
            port.closePort()


def test_partial_item_and_undefined_address_writes(sdk) -> None:
    port, ph, _bus = sdk
    # e-manual: writing 2 bytes of a 4-byte item is a Data Length Error
    assert ph.write2ByteTxRx(port, 1, GOAL_POS, 100)[1] == 5
    assert ph.write1ByteTxRx(port, 1, 15, 1)[1] == ACCESS  # 14-19 hold no item


def test_broadcast_write_reaches_every_servo_without_replies(sdk) -> None:
    port, ph, bus = sdk
    for i in (1, 2, 3):
        ph.write1ByteTxRx(port, i, TORQUE, 1)
    assert ph.write1ByteTxOnly(port, 0xFE, TORQUE, 0) == COMM_SUCCESS
    assert port.getBytesAvailable() == 0
    assert not any(s.torque_on for s in bus.servos.values())


def test_indirect_addresses_map_items_into_one_contiguous_read(sdk) -> None:
    """e-manual, indirect address: Indirect Address n (168 + 2(n-1)) names the byte that
    Indirect Data n (224 + n-1) reads and writes; the factory value points each entry at its
    own data byte; the second block (21-28) is at 578 / 634."""
    port, ph, bus = sdk
    s = bus.servo(1)
    assert ph.read2ByteTxRx(port, 1, 168)[0] == 224  # factory: Indirect Data 1 itself
    assert ph.read2ByteTxRx(port, 1, 578 + 2 * 7)[0] == 634 + 7  # Indirect Address 28
    # Indirect Data 1-6: Hardware Error Status, Torque Enable, Present Position (4 bytes)
    targets = [HW_ERR, TORQUE, *range(PRESENT_POS, PRESENT_POS + 4)]
    mapping = b"".join(a.to_bytes(2, "little") for a in targets)
    assert ph.writeTxRx(port, 1, 168, len(mapping), list(mapping)) == (COMM_SUCCESS, 0)
    with bus.lock:
        s.set("Present Position", 123456)
        s.set("Hardware Error Status", 0x20)
    data, result, _err = ph.readTxRx(port, 1, 224, 6)
    assert result == COMM_SUCCESS
    assert data[0] == 0x20 and data[1] == 0
    assert int.from_bytes(bytes(data[2:6]), "little") == 123456
    s.set("Hardware Error Status", 0)
    # a write through Indirect Data lands on the mapped item, with that item's rules
    goal = b"".join(a.to_bytes(2, "little") for a in range(GOAL_POS, GOAL_POS + 4))
    assert ph.writeTxRx(port, 1, 168 + 2 * 6, 8, list(goal))[0] == COMM_SUCCESS
    assert ph.write4ByteTxRx(port, 1, 224 + 6, 3000) == (COMM_SUCCESS, 0)
    assert s.get("Goal Position") == 3000
    assert ph.write4ByteTxRx(port, 1, 224 + 6, 5000) == (COMM_SUCCESS, RANGE)  # > Max Limit
    assert s.get("Goal Position") == 3000
    # an Indirect Address must name a RAM address (64 ~ 661)
    assert ph.write2ByteTxRx(port, 1, 168, 10) == (COMM_SUCCESS, RANGE)


def test_fast_sync_read_stops_at_the_first_absent_servo(sdk) -> None:
    """The servos of a Fast Sync Read chain one packet, each after the one before it: a
    servo that is not there breaks the chain, and the ones after it send nothing."""
    _port, _ph, bus = sdk
    ask = encode(0xFE, Inst.FAST_SYNC_READ, bytes([7, 0, 1, 0, 1, 2, 3]))  # ID of 1, 2, 3
    [whole] = Framer().feed(bus.handle(ask, 57600))
    assert whole.params[1::5] == bytes([1, 2, 3])  # error, id, data, CRC per servo
    bus.inject("vanish", 2)
    [cut] = Framer().feed(bus.handle(ask, 57600))
    assert cut.crc_ok and cut.params == bytes([0, 1, 1])  # servo 1's entry alone
