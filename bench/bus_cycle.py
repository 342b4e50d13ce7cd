"""Bus cycle cost of the bridge against bare dynamixel-sdk calls, and against the wire.

The 12-servo tank robot's virtual servos are served by ``dynswim mockbus`` in a separate
process on a pty, so this process's CPU time is the controller's alone. Measured here, in
interleaved blocks (the machine is shared and noisy):

- bridge: one full control cycle: ``read()`` (sync read of present current/velocity/
  position), the PD law, ``write()`` (sync write of goal current);
- sdk: the same read and write done with bare ``GroupSyncRead``/``GroupSyncWrite`` calls on
  the SDK's own ``PortHandler``, decoding the same 36 values;
- sdk on the bridge's port: the same bare calls on :class:`BridgePort` (which waits in
  ``select`` instead of spinning), to show the bridge's own overhead apart from the port's.

Wire time: the bytes of those packets at the bus baud rate, 10 bits per byte (8N1), with
Return Delay Time 0 (the bridge sets it): the sync read instruction, the replies the virtual
servos give to it, and the sync write, each built and counted, not typed in.

Arguments go to ``dynswim mockbus`` as they are: ``python bench/bus_cycle.py --drop 0.02``
loses 2 % of the replies, to see the timeouts counted.

A cycle whose read gets no whole reply in time (the mockbus process was not scheduled soon
enough: the machine is loaded) is counted, never fatal: bare SDK reads that fail, bridge cycles
that kept the last good state, and bridge cycles that ran past its grace window.

Last line: ``{"bridge_vs_sdk": cpu_bridge / cpu_sdk, "cycle_cpu_vs_wire": cpu_bridge / wire,
"timeouts": {variant: failed reads}, "cycles": cycles per variant}``.
"""

from __future__ import annotations

import json
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from dynamixel_sdk import COMM_SUCCESS, GroupSyncRead, GroupSyncWrite, PacketHandler, PortHandler

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from controller.config.schema import Config, load_config  # noqa: E402
from controller.errors import HardwareFault  # noqa: E402
from controller.interfaces import JointCommand  # noqa: E402
from controller.stroke.pd import PDGains  # noqa: E402
from firmware_bridge.bridge import DynamixelHardware  # noqa: E402
from firmware_bridge.port import BridgePort  # noqa: E402
from firmware_bridge.sim.protocol import BROADCAST_ID, Inst, encode  # noqa: E402
from firmware_bridge.sim.virtual_robot import virtual_bus  # noqa: E402

ROBOT = REPO / "config" / "tankbot.yaml"
BLOCK = 200  # cycles per block
BLOCKS = 6  # per variant, interleaved


def wire_time_s(config: Config, ids: list[int], fast: bool) -> float:
    """Seconds on the wire for one cycle's packets: the sync read instruction, the replies
    the robot's (virtual) servos send to it, and the goal-current sync write, 10 bits a byte."""
    assert config.bus is not None
    baud = config.bus.baudrate
    block = struct.pack("<HH", 126, 10)
    read = encode(BROADCAST_ID, Inst.FAST_SYNC_READ if fast else Inst.SYNC_READ, block + bytes(ids))
    write = encode(BROADCAST_ID, Inst.SYNC_WRITE, struct.pack("<HH", 102, 2)
                   + b"".join(bytes((i, 0, 0)) for i in ids))  # fmt: skip
    bus = virtual_bus(config)
    for s in bus.servos.values():
        s.set("Return Delay Time", 0)  # as the bridge sets it
    replies = bus.handle(read, baud)
    return (len(read) + len(replies) + len(write)) * 10.0 / baud


def bridge_block(hw: DynamixelHardware, gains: PDGains, q_des: np.ndarray) -> tuple[float, int]:
    """CPU seconds per cycle over one block, and how many sync reads timed out (the bridge
    retried, kept the last good state, or stopped past its grace window: counted, and the
    next cycle goes on)."""
    failed = 0
    c0 = time.process_time()
    for _ in range(BLOCK):
        before = hw.counters.errors
        try:
            st = hw.read()
        except HardwareFault:
            failed += max(1, hw.counters.errors - before)
            continue
        failed += hw.counters.errors - before
        hw.write(JointCommand("torque", gains.torque(q_des, st.q, st.dq)))
    return (time.process_time() - c0) / BLOCK, failed


def sdk_block(
    reader: GroupSyncRead, writer: GroupSyncWrite, ids: list[int], fast: bool
) -> tuple[float, int]:
    """CPU seconds per cycle over one block of bare SDK calls, and how many reads failed
    (no whole reply in time: counted and skipped, as a control loop would)."""
    failed = 0
    c0 = time.process_time()
    for _ in range(BLOCK):
        result = reader.fastSyncRead() if fast else reader.txRxPacket()
        if result != COMM_SUCCESS:
            failed += 1
            continue
        values = [
            (reader.getData(i, 126, 2), reader.getData(i, 128, 4), reader.getData(i, 132, 4))
            for i in ids
        ]
        for i, _ in zip(ids, values, strict=True):
            writer.changeParam(i, [0, 0])
        writer.txPacket()
    return (time.process_time() - c0) / BLOCK, failed


def open_bridge(config: Config, device: str, tries: int = 3) -> DynamixelHardware:
    """The bridge opened on ``device``; a start-up that times out is tried again."""
    for attempt in range(tries):
        hw = DynamixelHardware(config, str(ROBOT), port_name=device)
        try:
            hw.open()  # configures the servos (return delay 0, current mode); torque stays off
            return hw
        except HardwareFault as exc:
            hw.close()
            if attempt == tries - 1:
                raise
            print(f"start-up failed ({exc}); trying again", file=sys.stderr)
    raise AssertionError("unreachable")


def main(mockbus_args: list[str]) -> None:
    """Run both variants against one mockbus process (given ``mockbus_args``) and print the
    ratios and the timed-out reads."""
    config = load_config(ROBOT)
    assert config.bus is not None
    mock = subprocess.Popen(
        [sys.executable, "-m", "controller.cli.main", "mockbus", "--robot", str(ROBOT),
         "--plant", "ideal", *mockbus_args],
        cwd=REPO, stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert mock.stdout is not None
        device = mock.stdout.readline().strip()
        hw = open_bridge(config, device)
        fast = bool(hw.info["fast_sync_read"])
        ids = list(hw.ids)
        gains = PDGains.from_robot(config.robot)
        q_des = np.zeros(len(ids))

        ph = PacketHandler(2.0)
        clients = {}
        for name, port in (("sdk", PortHandler(device)), ("sdk_bridge_port", BridgePort(device))):
            reader = GroupSyncRead(port, ph, 126, 10)
            writer = GroupSyncWrite(port, ph, 102, 2)
            for i in ids:
                reader.addParam(i)
                writer.addParam(i, [0, 0])
            clients[name] = (port, reader, writer)

        cpu: dict[str, list[float]] = {"bridge": [], "sdk": [], "sdk_bridge_port": []}
        wall: dict[str, list[float]] = {k: [] for k in cpu}
        timeouts = dict.fromkeys(cpu, 0)
        bridge_port = hw.servos.port if hw.servos is not None else None
        assert bridge_port is not None
        for _ in range(BLOCKS):
            w0 = time.perf_counter()
            c, failed = bridge_block(hw, gains, q_des)
            cpu["bridge"].append(c)
            timeouts["bridge"] += failed
            wall["bridge"].append((time.perf_counter() - w0) / BLOCK)
            bridge_port.closePort()
            for name, (port, reader, writer) in clients.items():
                port.openPort()
                port.setBaudRate(config.bus.baudrate)
                w0 = time.perf_counter()
                c, failed = sdk_block(reader, writer, ids, fast)
                cpu[name].append(c)
                timeouts[name] += failed
                wall[name].append((time.perf_counter() - w0) / BLOCK)
                port.closePort()
            bridge_port.openPort()
            bridge_port.setBaudRate(config.bus.baudrate)
        hw.close()
    finally:
        mock.terminate()
        mock.wait(timeout=10)

    wire = wire_time_s(config, ids, fast)
    med = {k: float(np.median(v)) for k, v in cpu.items()}
    cb, cs = med["bridge"], med["sdk"]
    print(f"servos {len(ids)}, {config.bus.baudrate} baud, fast sync read {fast}, "
          f"{BLOCKS} x {BLOCK} cycles per variant, medians of blocks")  # fmt: skip
    for k in cpu:
        print(f"{k:<16} CPU {med[k] * 1e6:6.0f} us/cycle, wall "
              f"{np.median(wall[k]) * 1e6:6.0f} us/cycle")  # fmt: skip
    print(f"bridge vs sdk on the same port: {cb / med['sdk_bridge_port']:.3f}")
    print(
        f"wire             {wire * 1e6:6.0f} us/cycle (packet bytes at {config.bus.baudrate} baud)"
    )
    cycles = BLOCKS * BLOCK
    print(f"timed-out reads: {', '.join(f'{k} {v} of {cycles}' for k, v in timeouts.items())}")
    print(
        json.dumps(
            {
                "bridge_vs_sdk": round(cb / cs, 3),
                "cycle_cpu_vs_wire": round(cb / wire, 3),
                "timeouts": timeouts,
                "cycles": cycles,
            }
        )
    )


if __name__ == "__main__":
    main(sys.argv[1:])
