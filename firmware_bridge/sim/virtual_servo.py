"""A virtual Dynamixel X-series servo: its control table and the firmware rules around it.

Memory layout comes from the model's ``.model`` file (:mod:`firmware_bridge.control_table`).
Rules kept as the e-manual states them: EEPROM items (below Torque Enable) refuse writes
while torque is on (Access Error), read-only items refuse writes (Access Error), goal values
outside their limits give a Data Range Error, the Bus Watchdog stops the servo when the host
goes silent (value -1, goal writes then give Data Range Error until it is set to 0), and a
hardware error listed in Shutdown (63) turns torque off until a reboot. Indirect addressing:
Indirect Address n (from 168, and 578 for 21-28) holds the address whose byte Indirect Data n
(from 224, and 634) reads and writes, so one read of the Indirect Data returns items that lie
apart in the table.
"""

from __future__ import annotations

from dataclasses import dataclass

from firmware_bridge.control_table import (
    BAUD_RATES,
    CURRENT_MODE,
    INITIAL_VALUES,
    OPERATING_MODES,
    ControlTable,
    Item,
    load_table,
)
from firmware_bridge.sim.protocol import Err

WATCHDOG_UNIT_S = 0.020
WATCHDOG_ERROR = -1
GOALS = ("Goal PWM", "Goal Current", "Goal Velocity", "Goal Position")
FIRMWARE_VERSION = 52


INDIRECT_RANGE = (64, 661)  # what an Indirect Address may point at (e-manual, X series)


@dataclass(frozen=True)
class IndirectBlock:
    """``count`` Indirect Address entries (2 bytes each) from ``address``, their Indirect Data
    bytes from ``data``."""

    address: int
    data: int
    count: int


def indirect_blocks(table: ControlTable) -> list[IndirectBlock]:
    """The indirect address blocks of an X-series table: Indirect Address 1-20 (168) with
    Indirect Data 1-20 (224), and 21-28 (578) with their data (634); the .model files list
    only each block's first entry."""
    out = []
    for first, data, count in (("Indirect Address 1", "Indirect Data 1", 20),
                               ("Indirect Address Read", "Indirect Data Read", 8)):  # fmt: skip
        if first in table.items and data in table.items:
            out.append(IndirectBlock(table[first].address, table[data].address, count))
    return out


@dataclass
class Registered:
    """A Reg Write waiting for Action."""

    address: int
    data: bytes


class VirtualServo:
    """One servo's memory and firmware behaviour; not thread safe (the bus holds a lock)."""

    def __init__(self, dxl_id: int, model: str, firmware: int = FIRMWARE_VERSION) -> None:
        self.table: ControlTable = load_table(model)
        self.firmware = firmware
        self.blocks = indirect_blocks(self.table)
        end = max([self.table.size] + [b.data + b.count for b in self.blocks])
        self.mem = bytearray(end)
        self.registered: Registered | None = None
        self.last_instruction = 0.0  # s, bus clock
        self.torque_enables = 0  # times torque went on (tests: "never before the checks")
        self.mount_ticks = 0  # how far its horn sits off the robot's zero (a plant's business)
        self._indirect_start = min((b.address for b in self.blocks), default=len(self.mem))
        self.factory_reset()
        self.set("ID", dxl_id)

    # -- raw access --------------------------------------------------------------------------

    def get(self, name: str) -> int:
        """Value of item ``name`` (signed items sign-extended)."""
        it = self.table[name]
        return int.from_bytes(
            self.mem[it.address : it.address + it.size], "little", signed=it.signed
        )

    def set(self, name: str, value: int) -> None:
        """Store ``value`` in item ``name``, bypassing the access rules (the firmware itself)."""
        it = self.table[name]
        self.mem[it.address : it.address + it.size] = int(value).to_bytes(
            it.size, "little", signed=it.signed and value < 0
        )

    @property
    def dxl_id(self) -> int:
        """The servo's ID (7)."""
        return self.get("ID")

    @property
    def torque_on(self) -> bool:
        """Torque Enable (64) is 1."""
        return self.get("Torque Enable") == 1

    @property
    def baudrate(self) -> int:
        """The bit rate its Baud Rate (8) selects."""
        return BAUD_RATES.get(self.get("Baud Rate"), 0)

    @property
    def hardware_error(self) -> int:
        """Hardware Error Status (70) bits."""
        return self.get("Hardware Error Status")

    @property
    def watchdog_tripped(self) -> bool:
        """Bus Watchdog (98) is in its error state (-1)."""
        return self.get("Bus Watchdog") == WATCHDOG_ERROR

    # -- instructions -----------------------------------------------------------------------

    def read(self, address: int, length: int) -> tuple[int, bytes]:
        """Read ``length`` bytes from ``address``: (error, data). A byte of Indirect Data n
        reads the byte at the address Indirect Address n holds (e-manual: indirect address)."""
        if length < 1 or address < 0 or address + length > len(self.mem):
            return Err.ACCESS, b""
        if not self._touches_indirect_data(address, address + length):
            return Err.NONE, bytes(self.mem[address : address + length])
        out = bytearray(length)
        for j in range(length):
            target = self._target(address + j)
            out[j] = self.mem[target] if 0 <= target < len(self.mem) else 0
        return Err.NONE, bytes(out)

    def check_write(self, address: int, data: bytes) -> int:
        """The error a write would give (0 if it is allowed), without writing."""
        end = address + len(data)
        if not data or address < 0 or end > len(self.mem):
            return Err.ACCESS
        if self._touches_indirect_data(address, end):
            for start, run in self._indirect_runs(address, data):
                err = self.check_write(start, run)
                if err:
                    return err
            return Err.NONE
        for b in self.blocks:  # whole Indirect Address entries: a RAM address (64 ~ 661)
            for n in range(b.count):
                a = b.address + 2 * n
                if address <= a and a + 2 <= end:
                    value = data[a - address] | (data[a - address + 1] << 8)
                    if not INDIRECT_RANGE[0] <= value <= INDIRECT_RANGE[1]:
                        return Err.DATA_RANGE
        items = self._items_in(address, end)
        covered = sum(min(end, it.address + it.size) - max(address, it.address) for it in items)
        if address < self._indirect_start and covered < len(data):
            return Err.ACCESS  # part of the write lands on no item
        for it in items:
            if not it.writable:
                return Err.ACCESS
            if it.eeprom and self.torque_on:
                return Err.ACCESS
            if not (address <= it.address and it.address + it.size <= end):
                return Err.DATA_LENGTH  # only part of an item (e-manual: Data Length Error)
            start = it.address - address
            value = int.from_bytes(data[start : start + it.size], "little", signed=it.signed)
            err = self._check_value(it.name, value)
            if err:
                return err
        return Err.NONE

    def write(self, address: int, data: bytes) -> int:
        """Write ``data`` at ``address`` if the rules allow; return the error (0 = done)."""
        err = self.check_write(address, data)
        if err:
            return err
        if self._touches_indirect_data(address, address + len(data)):
            for start, run in self._indirect_runs(address, data):
                self.write(start, run)
            return Err.NONE
        was_on = self.torque_on
        self.mem[address : address + len(data)] = data
        if self.torque_on and not was_on:
            self.torque_enables += 1
            self.set("Goal Position", self.get("Present Position"))  # hold where it stands
        return Err.NONE

    def reg_write(self, address: int, data: bytes) -> int:
        """Reg Write: check now, apply on Action."""
        err = self.check_write(address, data)
        if err:
            return err
        self.registered = Registered(address, bytes(data))
        self.set("Registered Instruction", 1)
        return Err.NONE

    def action(self) -> int:
        """Apply the registered write; Instruction Error when there is none."""
        if self.registered is None:
            return Err.INSTRUCTION
        reg, self.registered = self.registered, None
        self.set("Registered Instruction", 0)
        return self.write(reg.address, reg.data)

    def reboot(self) -> None:
        """Restart: RAM back to its initial values (torque off, errors cleared), EEPROM kept."""
        ram_start = self.table["Torque Enable"].address
        eeprom = bytes(self.mem[:ram_start])
        present = {n: self.get(n) for n in ("Present Position", "Present Temperature")}
        self.factory_reset()
        self.mem[:ram_start] = eeprom
        for name, value in present.items():
            self.set(name, value)
        self.set("Goal Position", present["Present Position"])
        self.registered = None

    def factory_reset(self, keep_id: bool = False, keep_baud: bool = False) -> None:
        """Every item back to its factory value (the e-manual's initial values)."""
        old_id = self.get("ID") if keep_id else 1
        old_baud = self.get("Baud Rate") if keep_baud else 1
        self.mem[:] = bytes(len(self.mem))
        self.set("Model Number", self.table.model_number)
        self.set("Firmware Version", self.firmware)
        for name, value in INITIAL_VALUES.items():
            if name in self.table.items:
                self.set(name, value)
        for b in self.blocks:  # Indirect Address n points at its own Indirect Data n
            for n in range(b.count):
                a = b.address + 2 * n
                self.mem[a : a + 2] = (b.data + n).to_bytes(2, "little")
        self.set("ID", old_id)
        self.set("Baud Rate", old_baud)

    # -- firmware housekeeping --------------------------------------------------------------

    def heard(self, now: float) -> None:
        """An instruction packet reached this servo at ``now`` (s): feeds the watchdog."""
        self.last_instruction = now

    def tick(self, now: float, host_waiting: bool = False) -> None:
        """Run the firmware's periodic checks at ``now`` (s): the Bus Watchdog, the tick.

        ``host_waiting``: bytes from the host are on the line, not yet read (a transport
        thread running late): the host is not silent, so the watchdog does not trip."""
        self.set("Realtime Tick", int(now * 1000) % 32768)
        wd = self.get("Bus Watchdog")
        late = now - self.last_instruction > wd * WATCHDOG_UNIT_S
        if wd > 0 and self.torque_on and late and not host_waiting:
            self.set("Bus Watchdog", WATCHDOG_ERROR)
            self.set("Goal Current", 0)
            self.set("Goal Position", self.get("Present Position"))

    def raise_hardware_error(self, bits: int) -> None:
        """Set Hardware Error Status bits; a bit listed in Shutdown turns torque off."""
        self.set("Hardware Error Status", self.hardware_error | bits)
        if bits & self.get("Shutdown"):
            self.set("Torque Enable", 0)

    @property
    def output_enabled(self) -> bool:
        """The motor is driven: torque on and no watchdog stop."""
        return self.torque_on and not self.watchdog_tripped

    @property
    def current_mode(self) -> bool:
        """Operating Mode is current control."""
        return self.get("Operating Mode") == CURRENT_MODE

    # -- internals --------------------------------------------------------------------------

    def _touches_indirect_data(self, start: int, end: int) -> bool:
        return any(b.data < end and start < b.data + b.count for b in self.blocks)

    def _target(self, address: int) -> int:
        """The address a byte of Indirect Data stands for (itself if it is not one)."""
        for b in self.blocks:
            if b.data <= address < b.data + b.count:
                a = b.address + 2 * (address - b.data)
                return self.mem[a] | (self.mem[a + 1] << 8)
        return address

    def _indirect_runs(self, address: int, data: bytes) -> list[tuple[int, bytes]]:
        """A write through Indirect Data as writes to the addresses behind it, contiguous
        target bytes joined (so a 4-byte item mapped to four entries is written whole)."""
        runs: list[tuple[int, bytearray]] = []
        for j, byte in enumerate(data):
            target = self._target(address + j)
            if runs and runs[-1][0] + len(runs[-1][1]) == target:
                runs[-1][1].append(byte)
            else:
                runs.append((target, bytearray([byte])))
        return [(a, bytes(b)) for a, b in runs]

    def _items_in(self, start: int, end: int) -> list[Item]:
        return [
            it
            for it in self.table.items.values()
            if it.address < end and start < it.address + it.size
        ]

    def _check_value(self, name: str, value: int) -> int:
        """Range rules of the e-manual for the items whose range matters here."""
        if name in GOALS and self.watchdog_tripped:
            return Err.DATA_RANGE
        if name == "Torque Enable" and value == 1 and self.hardware_error & self.get("Shutdown"):
            return Err.RESULT_FAIL  # a shutdown error holds torque off until a reboot
        ranges = {
            "ID": (0, 252),
            "Return Delay Time": (0, 254),
            "Torque Enable": (0, 1),
            "Status Return Level": (0, 2),
            "Bus Watchdog": (0, 127),
            "Temperature Limit": (0, 100),
            "Current Limit": (0, 2047),
            "PWM Limit": (0, 885),
            "Velocity Limit": (0, 1023),
            "Max Position Limit": (0, 4095),
            "Min Position Limit": (0, 4095),
        }
        if name in ranges:
            lo, hi = ranges[name]
            return Err.NONE if lo <= value <= hi else Err.DATA_RANGE
        if name == "Baud Rate":
            return Err.NONE if value in BAUD_RATES else Err.DATA_RANGE
        if name == "Operating Mode":
            return Err.NONE if value in OPERATING_MODES else Err.DATA_RANGE
        if name == "Goal Current":
            lim = self.get("Current Limit")
            return Err.NONE if -lim <= value <= lim else Err.DATA_RANGE
        if name == "Goal Position" and self.get("Operating Mode") == 3:
            lo, hi = self.get("Min Position Limit"), self.get("Max Position Limit")
            return Err.NONE if lo <= value <= hi else Err.DATA_RANGE
        return Err.NONE
