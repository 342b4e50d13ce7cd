"""A stop request (SIGINT or SIGTERM) at every step of ``bus setup`` and ``bus calibrate``:
what they say afterwards is the servo's and the file's true state. Each run is in process
on the virtual servos, the signal sent to this process from inside the port as the N-th
packet goes out, for every N the verb sends (and one past the end)."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any

import pytest

from controller.cli.main import main
from controller.config.schema import load_config
from firmware_bridge import port as bridge_port
from firmware_bridge.sim.virtual_bus import VirtualBus
from firmware_bridge.sim.virtual_robot import virtual_servos
from tests.bus_helpers import TANKBOT, tankbot
from tests.test_lab_chores import FAST, QuickPort

# the bus tools open every port through firmware_bridge.port.open_port, patched here; each
# wiring wraps the real one, never the last wiring's
OPEN_PORT = bridge_port.open_port


class Stopper:
    """Counts the packets sent on every port a verb opens and sends this process ``signum``
    as packet ``at`` goes out (0: never)."""

    def __init__(self, at: int, signum: int) -> None:
        self.at, self.signum, self.sent = at, signum, 0

    def packet(self) -> None:
        """One more packet goes out."""
        self.sent += 1
        if self.sent == self.at:
            os.kill(os.getpid(), self.signum)


class StoppingPort(QuickPort):
    """The in-process port (virtual clock) that tells ``stopper`` of each packet."""

    def __init__(self, bus: VirtualBus, stopper: Stopper) -> None:
        super().__init__(bus)
        self.stopper = stopper

    def writePort(self, packet: Any) -> int:  # noqa: N802 - SDK name
        """Send a packet, the stop request with the ``at``-th."""
        self.stopper.packet()
        return super().writePort(packet)


def wire(monkeypatch: pytest.MonkeyPatch, bus: VirtualBus, at: int, signum: int) -> Stopper:
    """``--port inprocess`` on the bus verbs reaches ``bus`` through StoppingPorts that stop
    the verb as packet ``at`` goes out; the setup looks at two rates only."""
    from firmware_bridge import bus_setup

    stopper = Stopper(at, signum)
    real = OPEN_PORT

    def open_port(name: str, rate: int, port: Any = None) -> Any:
        return real(name, rate, StoppingPort(bus, stopper))

    monkeypatch.setattr(bridge_port, "open_port", open_port)
    real_setup = bus_setup.setup_servo
    monkeypatch.setattr(bus_setup, "setup_servo",
                        lambda *a, **k: real_setup(*a, **{**k, "rates": FAST}))  # fmt: skip
    return stopper


def packets(monkeypatch: pytest.MonkeyPatch, bus: VirtualBus, argv: list[str]) -> int:
    """How many packets ``argv`` sends when nothing stops it."""
    stopper = wire(monkeypatch, bus, 0, signal.SIGINT)
    assert main(argv) == 0
    return stopper.sent


SETUP = ["bus", "setup", "--port", "inprocess", "--id", "12", "--baud", "4000000"]


def new_servo() -> VirtualBus:
    return VirtualBus(virtual_servos(tankbot(), joints=["knee_r"], factory_new=True))


def where(bus: VirtualBus) -> tuple[int, int]:
    """The one servo's id and baud rate, as the virtual servo holds them."""
    (dxl_id,) = bus.servos
    return dxl_id, bus.servo(dxl_id).baudrate


def test_bus_setup_stopped_at_every_step_says_the_servos_true_state(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    total = packets(monkeypatch, new_servo(), SETUP)
    capsys.readouterr()
    assert total > 4
    seen = set()
    for at in range(1, total + 2):
        bus = new_servo()
        signum = signal.SIGINT if at % 2 else signal.SIGTERM
        wire(monkeypatch, bus, at, signum)
        code = main(SETUP)
        out, err = capsys.readouterr()
        state = where(bus)
        if code == 0:
            assert at > total and state == (12, 4_000_000)
            assert "id 1 -> 12, 57600 bps -> 4 Mbps" in out
            seen.add("done")
            continue
        assert code == 130, (at, err)
        assert "dynswim: interrupted\n" not in err  # never the bare line: it says what is true
        if "nothing changed" in err:
            assert state == (1, 57_600), (at, err)
            assert "before anything was written" in err
            seen.add("nothing")
        else:
            assert state == (12, 4_000_000), (at, err)
            assert "id 1 -> 12, 57600 bps -> 4 Mbps; it answers at id 12, 4 Mbps" in out
            assert "to undo: dynswim bus setup --port inprocess --id 1 --baud 57600" in err
            seen.add("changed")
    assert seen == {"nothing", "changed", "done"}


def test_the_undo_that_an_interrupted_bus_setup_prints_puts_the_servo_back(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    total = packets(monkeypatch, new_servo(), SETUP)
    bus = new_servo()
    wire(monkeypatch, bus, total - 1, signal.SIGINT)  # during the confirming ping
    capsys.readouterr()
    assert main(SETUP) == 130
    undo = capsys.readouterr().err.split("to undo: dynswim ")[1].split()
    wire(monkeypatch, bus, 0, signal.SIGINT)
    assert main(undo) == 0
    assert where(bus) == (1, 57_600)


def test_bus_calibrate_stopped_at_every_step_says_whether_the_file_is_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    zero = tmp_path / "tankbot.zero.yaml"
    argv = ["bus", "calibrate", "--robot", str(robot), "--port", "inprocess", "--yes"]

    def servos() -> VirtualBus:
        return VirtualBus(virtual_servos(tankbot()))

    total = packets(monkeypatch, servos(), argv)
    # the packets before the file is written: the same calibration with the file elsewhere
    # (not applied on load: no reading again after it)
    write_at = packets(monkeypatch, servos(), [*argv, "--out", str(tmp_path / "x.zero.yaml")])
    capsys.readouterr()
    assert 0 < write_at < total
    seen = set()
    # a sample of the packets before the write, every one around it, a sample after it
    after = max(1, (total - write_at) // 6)
    ats = sorted(set(range(1, write_at, max(1, write_at // 8)))
                 | set(range(write_at - 3, write_at + 6))
                 | set(range(write_at + 6, total + 1, after)) | {total, total + 1})  # fmt: skip
    for at in ats:
        zero.unlink(missing_ok=True)
        wire(monkeypatch, servos(), at, signal.SIGINT if at % 2 else signal.SIGTERM)
        code = main(argv)
        out, err = capsys.readouterr()
        if code == 0:
            assert at > total and zero.is_file()
            seen.add("done")
            continue
        assert code == 130, (at, err)
        assert "dynswim: interrupted\n" not in err
        if err.endswith("nothing written\n"):
            assert not zero.exists(), at
            seen.add("nothing")
        else:
            assert f"interrupted after {zero} was written whole" in err or (
                f"{zero} was written whole before" in err
            ), (at, err)
            assert f"wrote {zero}" in out
            config = load_config(robot)  # the file is whole: every load applies it
            assert all(h.servo is not None for h in config.robot.hinges)
            seen.add("written")
    assert seen == {"nothing", "written", "done"}


def test_a_stop_request_during_the_zero_files_write_leaves_it_whole_and_no_temporary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    real_replace = os.replace

    def replace(src: Any, dst: Any) -> None:  # the signal comes between the two halves
        os.kill(os.getpid(), signal.SIGTERM)
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    wire(monkeypatch, VirtualBus(virtual_servos(tankbot())), 0, signal.SIGINT)
    argv = ["bus", "calibrate", "--robot", str(robot), "--port", "inprocess", "--yes"]
    assert main(argv) == 130
    err = capsys.readouterr().err
    assert f"interrupted after {tmp_path / 'tankbot.zero.yaml'} was written whole" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tankbot.yaml", "tankbot.zero.yaml"]


def test_a_stop_request_during_calibrates_torque_off_lets_it_finish_on_every_servo(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Torque on everywhere, then Ctrl-C as calibrate's torque-off begins: every servo
    still gets its torque off confirmed before the run stops (nothing written)."""
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    bus = VirtualBus(virtual_servos(tankbot()))
    for dxl_id in bus.servos:
        bus.servo(dxl_id).set("Torque Enable", 1)
    wire(monkeypatch, bus, 3, signal.SIGINT)  # during the pings before the torque-off writes
    argv = ["bus", "calibrate", "--robot", str(robot), "--port", "inprocess", "--yes"]
    assert main(argv) == 130
    assert capsys.readouterr().err.endswith("interrupted; nothing written\n")
    assert not any(bus.servo(i).torque_on for i in bus.servos)
    assert not (tmp_path / "tankbot.zero.yaml").exists()


class LostReplyPort(QuickPort):
    """The in-process port on which the reply to every ID write (item 7) is lost: the
    servo takes the new id, the host never hears it did."""

    def writePort(self, packet: Any) -> int:  # noqa: N802 - SDK name
        """Send; drop the reply of a Write to address 7."""
        data = bytes(packet)
        sent = super().writePort(packet)
        if len(data) > 9 and data[7] == 0x03 and data[8] | data[9] << 8 == 7:
            self._pending.clear()
            self._rx.clear()
        return sent


def test_setup_whose_id_write_reply_is_lost_says_the_id_changed(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    bus = new_servo()
    real = OPEN_PORT

    def open_port(name: str, rate: int, port: Any = None) -> Any:
        return real(name, rate, LostReplyPort(bus))

    monkeypatch.setattr(bridge_port, "open_port", open_port)
    assert main(SETUP) == 1
    err = capsys.readouterr().err
    assert where(bus) == (12, 57_600)
    assert "; id changed 1 -> 12, 57600 bps kept; to undo: dynswim bus setup --port inprocess " \
           "--id 1 --baud 57600\n" in err and "nothing changed" not in err  # fmt: skip
