"""Lab chores on the bus: adapter discovery for ``bus scan``, ``bus check`` finding servos at
another baud rate, ``bus setup`` giving a new servo its id and rate, ``bus calibrate`` and the
zero-offset file it writes, and shell completion. In process where the firmware functions
take a port; one end-to-end CLI run per verb against ``dynswim mockbus`` on a pty."""

from __future__ import annotations

import io
import json
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from dynamixel_sdk import COMM_SUCCESS, PacketHandler

from controller.cli.main import main
from controller.config.schema import load_config
from controller.config.zero import user_dir, write_zero_file, zero_file_for
from controller.errors import InputError
from firmware_bridge import port as bridge_port
from firmware_bridge.bus_check import check
from firmware_bridge.bus_journal import SetupRefused
from firmware_bridge.bus_rates import rate_text
from firmware_bridge.bus_setup import setup_servo
from firmware_bridge.bus_zero import read_zero_pose
from firmware_bridge.sim.transports import InProcessPort
from firmware_bridge.sim.virtual_bus import FirstOrderPlant, VirtualBus
from firmware_bridge.sim.virtual_robot import ServoShafts, virtual_bus, virtual_servos
from tests.bus_helpers import REPO, TANKBOT, mockbus_process, tankbot, torque_states

FAST = (57_600, 4_000_000)  # rates the in-process setup tests look at
# the bus tools open every port through firmware_bridge.port.open_port, patched by the
# in-process tests; each patch wraps the real one
OPEN_PORT = bridge_port.open_port
TICK_DEG = 360 / 4096


class QuickPort(InProcessPort):
    """The in-process port on the SDK's own clock made virtual: replies are there at once,
    and each look at the clock moves it 1 ms, so a wait for a reply that never comes (a
    ping of an absent id, the broadcast ping's fixed ~1 s) ends after that many looks, in
    no real time."""

    def __init__(self, bus: VirtualBus) -> None:
        super().__init__(bus, FirstOrderPlant())
        self._ms = 0.0
        self.broadcast_rates: list[int] = []  # the line rate of each broadcast packet sent

    def writePort(self, packet: Any) -> int:  # noqa: N802 - SDK name
        """Send a packet, noting the rate of a broadcast one."""
        if bytes(packet)[4] == 0xFE:
            self.broadcast_rates.append(self.baudrate)
        return super().writePort(packet)

    def getCurrentTime(self) -> float:  # noqa: N802 - SDK name
        """Virtual ms."""
        self._ms += 1.0
        return self._ms


def port_to(bus: VirtualBus) -> QuickPort:
    """An SDK port wired straight to ``bus``, ideal shafts, on a virtual clock."""
    return QuickPort(bus)


def fake_port(device: str, vid: int | None, pid: int | None, text: str = "") -> Any:
    """What ``serial.tools.list_ports.comports`` lists for one device."""
    return SimpleNamespace(device=device, vid=vid, pid=pid, description=text, serial_number="")


# -- the virtual servos: an ID or Baud Rate write takes effect -------------------------------


def test_a_virtual_servo_answers_at_its_new_id_and_baud_rate_only() -> None:
    bus = VirtualBus(virtual_servos(tankbot(), joints=["knee_r"], factory_new=True))
    port = port_to(bus)
    ph = PacketHandler(2.0)
    assert port.openPort() and port.setBaudRate(57_600)
    assert ph.ping(port, 1)[1] == COMM_SUCCESS
    assert ph.write1ByteTxRx(port, 1, 7, 12)[0] == COMM_SUCCESS  # its reply: from the old id
    assert ph.ping(port, 1)[1] != COMM_SUCCESS
    assert ph.ping(port, 12)[1] == COMM_SUCCESS
    assert ph.write1ByteTxRx(port, 12, 8, 6)[0] == COMM_SUCCESS  # Baud Rate 6 = 4 Mbps
    assert ph.ping(port, 12)[1] != COMM_SUCCESS  # it no longer hears 57600
    port.setBaudRate(4_000_000)
    number, result, _ = ph.ping(port, 12)
    assert result == COMM_SUCCESS and number == 1280  # XW430-T200
    assert list(bus.servos) == [12]


def test_eeprom_id_write_is_refused_while_torque_is_on() -> None:
    bus = virtual_bus(tankbot())
    port = port_to(bus)
    ph = PacketHandler(2.0)
    assert port.openPort() and port.setBaudRate(4_000_000)
    assert ph.write1ByteTxRx(port, 3, 64, 1)[0] == COMM_SUCCESS  # torque on
    result, err = ph.write1ByteTxRx(port, 3, 7, 40)
    assert result == COMM_SUCCESS and err != 0  # Access Error: EEPROM locked
    assert bus.servo(3).dxl_id == 3


# -- bus scan: adapter discovery -------------------------------------------------------------


def test_find_adapters_keeps_u2d2_and_ftdi_chips_only() -> None:
    ports = [
        fake_port("/dev/ttyUSB1", 0x0403, 0x6014, "USB <-> Serial Converter"),  # U2D2
        fake_port("/dev/ttyACM0", 0x2341, 0x0043, "Arduino Uno"),
        fake_port("/dev/ttyUSB0", 0x0403, 0x6001, "FT232R USB UART"),
        fake_port("/dev/ttyS0", None, None, "n/a"),
        fake_port("/dev/ttyUSB2", 0x0403, 0x1234, "some other FTDI product"),
    ]
    found = bridge_port.find_adapters(lambda: ports)
    assert [a.device for a in found] == ["/dev/ttyUSB0", "/dev/ttyUSB1"]
    assert found[1].description == "USB <-> Serial Converter"


def test_bus_scan_without_port_scans_every_adapter_found(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Discovery end to end: mockbus's pty listed as a U2D2 (a pty is not USB)."""
    with mockbus_process("--plant", "ideal") as (device, _):
        monkeypatch.setattr(bridge_port, "comports",
                            lambda: [fake_port(device, 0x0403, 0x6014, "U2D2")])  # fmt: skip
        code = main(["bus", "scan", "--baud", "4000000", "--json"])
    captured = capsys.readouterr()
    rows = json.loads(captured.out)
    assert code == 0
    assert f"found adapter {device} (U2D2)" in captured.err
    assert {r["port"] for r in rows} == {device}
    assert sorted(r["id"] for r in rows) == list(range(1, 13))


def test_bus_scan_without_port_or_adapter_says_how_to_give_one(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(bridge_port, "comports", lambda: [fake_port("/dev/ttyS0", None, None)])
    assert main(["bus", "scan"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "no U2D2/FTDI USB adapter found" in err and "--port /dev/ttyUSB0" in err


# -- bus check: the servos at another baud rate ----------------------------------------------


def test_check_finds_the_servos_at_another_baud_rate() -> None:
    port = port_to(virtual_bus(tankbot(), baudrate=1_000_000))
    report = check(tankbot(), "inprocess", port)
    assert port.broadcast_rates == [57_600, 1_000_000]  # the factory's first; then done
    assert not report.ok and not any(s.present for s in report.servos)
    assert report.hint == (
        "the servos answer at 1 Mbps, the config says 4 Mbps (set bus.baudrate: 1000000, or "
        "`dynswim bus setup` each servo)"
    )
    assert all(math.isnan(s.voltage_v) for s in report.servos)
    assert all([f.baudrate for f in s.elsewhere] == [1_000_000] for s in report.servos)


def test_check_says_when_no_servo_answers_at_any_rate() -> None:
    port = port_to(VirtualBus([]))
    report = check(tankbot(), "inprocess", port)
    assert report.hint.startswith("no servo answers at any baud rate an X-series servo takes")
    assert port.broadcast_rates == [57_600, 1_000_000, 2_000_000, 3_000_000, 115_200,
                                    4_500_000, 9_600]  # fmt: skip


@pytest.mark.parametrize("rate", [9_600, 4_500_000])
def test_check_finds_the_servos_at_the_rare_rates_too(rate: int) -> None:
    """Baud Rate 0 (9600 bps) and 7 (4.5 Mbps): looked at last, still looked at."""
    port = port_to(virtual_bus(tankbot(), baudrate=rate))
    report = check(tankbot(), "inprocess", port)
    assert port.broadcast_rates[-1] == rate
    assert report.hint.startswith(f"the servos answer at {rate_text(rate)}, the config says")


def test_check_lists_where_each_servo_is_when_they_are_spread() -> None:
    servos = virtual_servos(tankbot())
    for s in servos[6:]:
        s.set("Baud Rate", 3)  # the legs at 1 Mbps, the arms missing
    report = check(tankbot(), "inprocess", port_to(VirtualBus(servos[6:])))
    assert "the servos answer at" not in report.hint
    assert "id 7 at 1 Mbps" in report.hint and "id 12 at 1 Mbps" in report.hint
    assert [bool(s.elsewhere) for s in report.servos] == [False] * 6 + [True] * 6


def test_check_names_a_replaced_servo_that_has_factory_settings() -> None:
    servos = virtual_servos(tankbot())
    servos[0].factory_reset()  # shoulder_l_sweep (id 1) replaced: a new one is id 1, 57600
    report = check(tankbot(), "inprocess", port_to(VirtualBus(servos)))
    assert [s.joint for s in report.servos if not s.present] == ["shoulder_l_sweep"]
    assert "id 1 at 57600 bps (factory settings)" in report.hint
    assert "bus setup" in report.hint
    assert [s.present for s in report.servos].count(True) == 11


def test_bus_check_end_to_end_says_where_the_servos_are(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with mockbus_process("--plant", "ideal", "--baud", "1000000") as (device, _):
        code = main(["bus", "check", "--robot", "tankbot", "--port", device])
    out = capsys.readouterr().out
    assert code == 1
    assert "nan" not in out and out.count("\n") <= 5
    assert "the servos answer at 1 Mbps, the config says 4 Mbps (set bus.baudrate: 1000000" in out


# -- bus setup -------------------------------------------------------------------------------


def test_setup_gives_a_factory_new_servo_its_id_and_rate() -> None:
    bus = VirtualBus(virtual_servos(tankbot(), joints=["elbow_l"], factory_new=True))
    r = setup_servo("inprocess", 3, 4_000_000, "XW430-T200", port_to(bus), FAST)
    assert (r.old_id, r.old_baudrate, r.new_id, r.new_baudrate) == (1, 57_600, 3, 4_000_000)
    s = bus.servo(3)
    assert s.baudrate == 4_000_000 and not s.torque_on and list(bus.servos) == [3]


def test_setup_turns_torque_off_before_writing_eeprom() -> None:
    bus = VirtualBus(virtual_servos(tankbot(), joints=["elbow_l"]))
    bus.servo(3).set("Torque Enable", 1)
    setup_servo("inprocess", 30, None, None, port_to(bus), (4_000_000,))
    assert bus.servo(30).baudrate == 4_000_000 and not bus.servo(30).torque_on


@pytest.mark.parametrize(
    ("joints", "problem"),
    [
        ([], "no servo answers"),
        (
            ["elbow_l", "knee_r"],
            "2 servos answer (id 3 at 4 Mbps, id 12 at 4 Mbps): connect one servo at a time",
        ),
    ],
)
def test_setup_refuses_unless_exactly_one_servo_answers(joints: list[str], problem: str) -> None:
    bus = VirtualBus(virtual_servos(tankbot(), joints=joints))
    before = sorted(bus.servos)
    with pytest.raises(SetupRefused) as info:
        setup_servo("inprocess", 7, None, None, port_to(bus), (4_000_000,))
    assert problem in str(info.value)
    assert sorted(bus.servos) == before  # nothing changed


def test_setup_refuses_another_model_than_the_joints() -> None:
    bus = VirtualBus(virtual_servos(tankbot(), joints=["elbow_l"], factory_new=True))
    with pytest.raises(SetupRefused, match="the servo is XW430-T200, the config says XW540-T260"):
        setup_servo("inprocess", 1, None, "XW540-T260", port_to(bus), FAST)
    assert bus.servo(1).baudrate == 57_600


@pytest.mark.parametrize(
    ("argv", "key", "problem"),
    [
        (["--id", "300"], "--id", "300 is not a servo id"),
        (["--id", "3", "--baud", "1234"], "--baud", "1234 is not a rate an X-series servo takes"),
        (["--id", "3", "--set", "bus.baudrate=1000000"], "--set", "needs --robot"),
        (["--joint", "knee_r"], "--joint", "needs --robot"),
        (["--robot", "tankbot", "--joint", "knee"], "--joint", "no hinge 'knee'"),
        (
            ["--robot", "tankbot", "--joint", "knee_r", "--id", "3"],
            "--id",
            "id 3 is not knee_r's: the config gives it id 12 (id 3 is elbow_l's)",
        ),
        (["--robot", "tankbot", "--id", "40"], "--id", "has no servo with id 40"),
        ([], "--id", "give the id"),
    ],
)
def test_bus_setup_bad_arguments_are_one_line_exit_2(
    argv: list[str], key: str, problem: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["bus", "setup", "--port", "/dev/null", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"dynswim: argument: {key}: ") and problem in err
    assert err.count("\n") == 1


def test_bus_setup_end_to_end_on_mockbus(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import functools

    from firmware_bridge import bus_setup

    # a broadcast ping on a pty costs ~0.8 s a rate (~4.5 s at 9600 bps): two rates here
    monkeypatch.setattr(bus_setup, "setup_servo",
                        functools.partial(bus_setup.setup_servo, rates=FAST))  # fmt: skip
    with mockbus_process("--plant", "ideal", "--only", "knee_r", "--factory-new") as (dev, _):
        code = main(["bus", "setup", "--port", dev, "--robot", "tankbot", "--joint", "knee_r"])
        out = capsys.readouterr().out
        assert main(["bus", "scan", "--port", dev, "--baud", "4000000", "--json"]) == 0
        rows = json.loads(capsys.readouterr().out)
    assert code == 0
    assert "XW430-T200 on" in out and "id 1 -> 12, 57600 bps -> 4 Mbps" in out
    assert [(r["id"], r["baudrate"]) for r in rows] == [(12, 4_000_000)]


# -- bus calibrate and the zero-offset file --------------------------------------------------

MOUNT = {"shoulder_l_sweep": 3.5, "shoulder_r_roll": -12.25, "knee_r": 7.0}


def test_zero_pose_reads_the_mount_errors_and_the_calibration_cancels_them(
    tmp_path: Path,
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    config = load_config(robot)
    bus = virtual_bus(config, mount_deg=MOUNT)
    readings = read_zero_pose(config, "inprocess", port_to(bus))
    got = {r.joint: r.angle_deg for r in readings}
    for joint in config.robot.hinge_names:  # whole ticks: within half a tick
        assert got[joint] == pytest.approx(MOUNT.get(joint, 0.0), abs=TICK_DEG / 2)
    assert not any(s.torque_on for s in bus.servos.values())

    write_zero_file(zero_file_for(robot), "tankbot", {r.joint: (r.dxl_id, r.angle_deg)
                                                      for r in readings})  # fmt: skip
    assert zero_file_for(robot) == tmp_path / "tankbot.zero.yaml"
    calibrated = load_config(robot)
    after = read_zero_pose(calibrated, "inprocess", port_to(bus))
    assert max(abs(r.angle_deg) for r in after) <= 5e-4  # the file keeps 3 decimals
    h = {h.name: h for h in calibrated.robot.hinges}["shoulder_r_roll"]
    assert h.servo is not None and h.servo.zero_offset_deg == pytest.approx(-12.25, abs=0.05)


def test_bus_calibrate_end_to_end_writes_offsets_that_bring_the_zero_pose_to_0(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The shipped robot by name: its zero file goes to the user's config dir (the package
    may be read-only), and every load of the robot by name or by path applies it."""
    mounts = [f"--mount-error={j}={d}" for j, d in MOUNT.items()]
    target = user_dir() / "tankbot.zero.yaml"
    assert not target.exists()
    try:
        with mockbus_process("--plant", "ideal", *mounts) as (device, _):
            code = main(["bus", "calibrate", "--robot", "tankbot", "--port", device, "--yes",
                         "--json"])  # fmt: skip
            result = json.loads(capsys.readouterr().out)
            assert main(["bus", "check", "--robot", "tankbot", "--port", device, "--json"]) == 0
            report = json.loads(capsys.readouterr().out)
        assert code == 0 and result["applied_on_load"]
        assert result["file"] == str(target) and target.is_file()
        assert result["residual_deg"] <= 5e-4  # the file keeps 3 decimals
        for joint, deg in MOUNT.items():
            assert result["joints"][joint]["offset_deg"] == pytest.approx(deg, abs=TICK_DEG / 2)
        offsets = {s["joint"]: s["zero_offset_deg"] for s in report["servos"]}
        assert offsets["knee_r"] == pytest.approx(7.0, abs=TICK_DEG / 2)
        assert offsets["elbow_l"] == 0.0
        assert report["zero_file"] == str(target)
        by_path = load_config(REPO / "config" / "tankbot.yaml")
        assert {h.name: h.servo.zero_offset_deg for h in by_path.robot.hinges  # type: ignore[union-attr]
                }["knee_r"] == offsets["knee_r"]  # fmt: skip
    finally:
        target.unlink(missing_ok=True)


def test_bus_calibrate_writes_nothing_when_a_servo_does_not_answer(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    with mockbus_process("--plant", "ideal", "--only", "knee_r,knee_l") as (device, _):
        code = main(["bus", "calibrate", "--robot", str(robot), "--port", device, "--yes"])
    err = capsys.readouterr().err
    assert code == 1 and "does not answer" in err and "nothing written" in err
    assert not (tmp_path / "tankbot.zero.yaml").exists()


def inprocess_cli(monkeypatch: pytest.MonkeyPatch, bus: VirtualBus) -> None:
    """``--port inprocess`` on the bus verbs reaches ``bus`` in process, on the virtual
    clock (every port the bus tools open by name)."""
    real = OPEN_PORT

    def open_port(name: str, rate: int, port: Any = None) -> Any:
        return real(name, rate, port or port_to(bus))

    monkeypatch.setattr(bridge_port, "open_port", open_port)


class Stdin(io.StringIO):
    """A stdin whose ``readline`` first runs ``on_read`` (what is true when Enter comes)."""

    def __init__(self, text: str, on_read: Any) -> None:
        super().__init__(text)
        self.on_read = on_read

    def readline(self, size: int = -1) -> str:  # type: ignore[override]
        """Run ``on_read``, then read."""
        self.on_read()
        return super().readline(size)


def test_calibrate_turns_torque_off_on_every_servo_before_it_asks_to_hold_the_robot(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    bus = virtual_bus(tankbot())
    bus.servo(3).set("Torque Enable", 1)
    bus.servo(12).set("Torque Enable", 1)
    seen: dict[str, Any] = {}

    def at_the_prompt() -> None:
        seen["err"] = capsys.readouterr().err
        seen["torque"] = torque_states(bus)

    inprocess_cli(monkeypatch, bus)
    monkeypatch.setattr("sys.stdin", Stdin("\n", at_the_prompt))
    assert main(["bus", "calibrate", "--robot", str(robot), "--port", "inprocess"]) == 0
    assert seen["err"].startswith("Torque is off on every servo of tankbot. Hold the robot")
    assert seen["torque"] == [False] * 12
    assert (tmp_path / "tankbot.zero.yaml").is_file()


def _no_torque_off(monkeypatch: pytest.MonkeyPatch) -> None:
    """calibrate's torque-off before the prompt succeeds without a bus (nothing measured)."""
    from firmware_bridge import robot_bus

    monkeypatch.setattr(robot_bus, "torque_off_all", lambda config, port: None)


@pytest.mark.parametrize("stdin", ["closed", "at its end", "none"])
def test_calibrate_without_an_enter_says_so_on_its_own_line_and_writes_nothing(
    stdin: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Nothing written: not the file, not the user's config dir it would go in."""
    _no_torque_off(monkeypatch)
    xdg = tmp_path / "xdg"
    monkeypatch.setenv("XDG_CONFIG_HOME", str(xdg))
    fake = io.StringIO("")
    if stdin == "closed":
        fake.close()
    monkeypatch.setattr("sys.stdin", None if stdin == "none" else fake)
    assert main(["bus", "calibrate", "--robot", "tankbot", "--port", "/dev/null"]) == 2
    err = capsys.readouterr().err
    prompt, error = err.splitlines()
    assert "Torque is off on every servo" in prompt and "Hold the robot in its zero pose" in prompt
    assert error == "dynswim: argument: --yes: no Enter on stdin: give --yes to skip it"
    assert not xdg.exists()


def test_calibrate_interrupted_at_the_prompt_says_so_on_its_own_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def ctrl_c() -> None:
        raise KeyboardInterrupt

    _no_torque_off(monkeypatch)
    xdg = tmp_path / "xdg"
    monkeypatch.setenv("XDG_CONFIG_HOME", str(xdg))
    monkeypatch.setattr("sys.stdin", Stdin("\n", ctrl_c))
    assert main(["bus", "calibrate", "--robot", "tankbot", "--port", "/dev/null"]) == 130
    lines = capsys.readouterr().err.splitlines()
    assert "Hold the robot" in lines[0]
    assert lines[1:] == ["dynswim: bus calibrate: interrupted; nothing written"]
    assert not xdg.exists()


def test_calibrate_with_a_bad_port_leaves_no_config_dir(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    xdg = tmp_path / "xdg"
    monkeypatch.setenv("XDG_CONFIG_HOME", str(xdg))
    assert main(["bus", "calibrate", "--robot", "tankbot", "--port", "/dev/no-such"]) == 2
    assert capsys.readouterr().err.startswith("dynswim: /dev/no-such: --port: no such device")
    assert not xdg.exists()


def _fake_zero_pose(monkeypatch: pytest.MonkeyPatch, then: Any = None) -> None:
    """calibrate measures without a bus: every joint reads 1 deg (``then`` runs first)."""
    from firmware_bridge import bus_zero
    from firmware_bridge.bus_zero import ZeroReading

    def read(config: Any, port: str) -> list[ZeroReading]:
        if then is not None:
            then()
        return [ZeroReading(h.name, h.servo.id, 1.0) for h in config.robot.hinges]

    _no_torque_off(monkeypatch)
    monkeypatch.setattr(bus_zero, "read_zero_pose", read)


@pytest.mark.parametrize(
    ("out", "problem"),
    [
        ("robot", "is the robot config itself: give the zero file's own name, e.g. "),
        ("other.yaml", "exists and is not a zero-offset file of tankbot (robot: Field required"),
        ("humanoid.zero.yaml", "exists and is not a zero-offset file of tankbot (robot: is "),
    ],
)
def test_calibrate_out_never_replaces_a_file_that_is_not_this_robots_zero_file(
    out: str, problem: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    _fake_zero_pose(monkeypatch)
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    (tmp_path / "other.yaml").write_text("colour: red\n")
    (tmp_path / "humanoid.zero.yaml").write_text(GOOD.replace("tankbot", "humanoid"))
    target = robot if out == "robot" else tmp_path / out
    before = target.read_text()
    code = main(["bus", "calibrate", "--robot", str(robot), "--port", "/dev/null", "--yes",
                 "--out", str(target)])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert err.startswith(f"dynswim: {target}: --out: {problem}")
    assert target.read_text() == before


def test_calibrate_out_replaces_a_zero_file_of_the_same_robot(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    _fake_zero_pose(monkeypatch)
    target = tmp_path / "old.zero.yaml"
    target.write_text(GOOD)
    assert main(["bus", "calibrate", "--robot", "tankbot", "--port", "/dev/null", "--yes",
                 "--out", str(target)]) == 0  # fmt: skip
    assert "elbow_l: {id: 3, offset_deg: 1.000}" in target.read_text()
    assert list(tmp_path.iterdir()) == [target]  # no temporary file left


@pytest.mark.parametrize("where", ["/proc", "regular file", "dir made a file"])
def test_calibrate_out_that_cannot_be_written_is_one_line_before_measuring(
    where: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "regfile").write_text("x")
    out = {"/proc": Path("/proc/x.zero.yaml"), "regular file": tmp_path / "regfile" / "x.yaml",
           "dir made a file": tmp_path / "x.zero.yaml"}[where]  # fmt: skip
    measured: list[bool] = []

    def measure() -> None:
        measured.append(True)
        if where == "dir made a file":
            out.mkdir()  # in the way of the rename

    _fake_zero_pose(monkeypatch, measure)
    code = main(["bus", "calibrate", "--robot", "tankbot", "--port", "/dev/null", "--yes",
                 "--out", str(out)])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and err.startswith(f"dynswim: {out}: --out: ")
    if where == "/proc":  # os.access says yes; a file cannot be made there
        assert "cannot write in /proc" in err and not measured
    elif where == "regular file":
        assert f"{tmp_path / 'regfile'} is not a directory" in err and not measured
    if where == "dir made a file":  # writable when checked, not when written (the rename)
        assert "cannot write it" in err and "nothing written" in err
    assert {p.name for p in tmp_path.iterdir()} - {"x.zero.yaml"} == {"regfile"}


@pytest.mark.parametrize("xdg", ["regular file", "under /proc"])
def test_calibrate_with_an_unusable_xdg_config_home_is_one_line(
    xdg: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    _fake_zero_pose(monkeypatch)
    home = tmp_path / "xdg"
    if xdg == "regular file":
        home.write_text("x")
    else:
        home = Path("/proc/no/such/dir")
    monkeypatch.setenv("XDG_CONFIG_HOME", str(home))
    code = main(["bus", "calibrate", "--robot", "tankbot", "--port", "/dev/null", "--yes"])
    err = capsys.readouterr().err
    out = home / "dynswim" / "tankbot.zero.yaml"
    assert code == 2 and err.count("\n") == 1
    assert err.startswith(f"dynswim: {out}: XDG_CONFIG_HOME: ")
    said = f"{home} is not a directory" if xdg == "regular file" else "cannot write in /proc"
    assert said in err


def test_calibrate_says_a_bad_port_before_asking_for_the_zero_pose(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    monkeypatch.setattr("sys.stdin", io.StringIO("\n"))
    code = main(["bus", "calibrate", "--robot", str(robot), "--port", "/dev/no-such-port"])
    err = capsys.readouterr().err
    assert code == 2 and "Hold the robot" not in err
    assert err.startswith("dynswim: /dev/no-such-port: --port: no such device")


def test_calibrate_out_into_a_missing_directory_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "no" / "such" / "t.zero.yaml"
    code = main(["bus", "calibrate", "--robot", "tankbot", "--port", "/dev/null", "--yes",
                 "--out", str(out)])  # fmt: skip
    assert code == 2
    assert capsys.readouterr().err == f"dynswim: {out}: --out: its directory does not exist\n"


def test_zero_file_belongs_beside_a_config_or_in_the_user_dir_for_a_shipped_one(
    tmp_path: Path,
) -> None:
    assert zero_file_for(tmp_path / "mybot.yaml") == tmp_path / "mybot.zero.yaml"
    assert zero_file_for(REPO / "config" / "tankbot.yaml") == user_dir() / "tankbot.zero.yaml"
    assert ".calibration" not in zero_file_for(tmp_path / "mybot.yaml").name  # not steering's


GOOD = (
    "robot: tankbot\ndate: '2026-12-14T03:00:00Z'\njoints:\n  knee_r: {id: 12, offset_deg: 2.5}\n"
)


@pytest.mark.parametrize(
    ("text", "key", "problem"),
    [
        (GOOD.replace("knee_r", "knee_x"), "joints.knee_x", "tankbot has no hinge named 'knee_x'"),
        (GOOD.replace("2.5", ".nan"), "joints.knee_r.offset_deg", ""),
        (GOOD.replace("2.5", ".inf"), "joints.knee_r.offset_deg", ""),
        (GOOD.replace("2.5", "181"), "joints.knee_r.offset_deg", ""),
        (
            GOOD.replace("id: 12", "id: 11"),
            "joints.knee_r.id",
            "was measured on id 11, the config gives knee_r id 12",
        ),
        (GOOD.replace("robot: tankbot", "robot: humanoid"), "robot", "is 'humanoid'"),
        (GOOD + "colour: red\n", "colour", ""),
        (GOOD.replace("id: 12", "id: true"), "joints.knee_r.id", "not the boolean true"),
        (GOOD.replace("id: 12", "id: 12.0"), "joints.knee_r.id", "an integer (no decimal point)"),
        (GOOD.replace("2.5", "'2.5'"), "joints.knee_r.offset_deg", "not the string '2.5'"),
        (GOOD.replace("2.5", "true"), "joints.knee_r.offset_deg", "must be a number, not the"),
        (GOOD + "  knee_r: {id: 12, offset_deg: 1}\n", "joints.knee_r", "'knee_r' given twice"),
        ("[1, 2]\n", "-", "expected a mapping"),
    ],
)
def test_a_bad_zero_file_is_bad_input_naming_file_and_key(
    tmp_path: Path, text: str, key: str, problem: str
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    (tmp_path / "tankbot.zero.yaml").write_text(text)
    with pytest.raises(InputError) as info:
        load_config(robot)
    assert info.value.source == str(tmp_path / "tankbot.zero.yaml")
    assert info.value.key == key and problem in info.value.problem
    assert load_config(robot, zero=False).robot.name == "tankbot"  # calibrate's own load


def test_a_zero_file_that_is_a_symlink_to_nothing_is_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Not "no calibration": the file it pointed at has gone."""
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    zero = tmp_path / "tankbot.zero.yaml"
    zero.symlink_to(tmp_path / "gone.zero.yaml")
    assert main(["bus", "check", "--robot", str(robot), "--port", "/dev/null"]) == 2
    assert capsys.readouterr().err == (
        f"dynswim: {zero}: -: a symlink to {tmp_path / 'gone.zero.yaml'}, which does not exist "
        "(remove it, or run `dynswim bus calibrate`)\n"
    )


def test_a_zero_file_offset_in_whole_degrees_is_a_number() -> None:
    from controller.config.zero import ZeroJoint

    assert ZeroJoint.model_validate({"id": 3, "offset_deg": 2}).offset_deg == 2.0


def test_a_key_given_twice_is_named_by_its_whole_path(tmp_path: Path) -> None:
    from controller.config.yamlio import load_yaml

    path = tmp_path / "x.yaml"
    path.write_text("a: 1\nb:\n  - c: {d: 1, d: 2}\n")
    with pytest.raises(InputError) as info:
        load_yaml(path)
    assert (info.value.key, info.value.problem) == ("b.0.c.d", "key 'd' given twice (line 3)")


def test_mockbus_serves_at_4_5_mbps_only(capsys: pytest.CaptureFixture[str]) -> None:
    """4.5 Mbps end to end on a pty: the SDK's port lacks it, and on the terminal it is a
    custom line speed (termios2) the mock must read to hear only that rate."""
    with mockbus_process("--plant", "ideal", "--only", "knee_r", "--baud", "4500000") as (dev, _):
        code = main(["bus", "scan", "--port", dev, "--baud", "4000000", "--baud", "4500000",
                     "--json"])  # fmt: skip
    rows = json.loads(capsys.readouterr().out)
    assert code == 0 and [(r["baudrate"], r["id"]) for r in rows] == [(4_500_000, 12)]


@pytest.mark.parametrize("rate", [9_600, 4_000_000, 4_500_000])
def test_the_pty_mock_hears_the_line_speed_the_bridges_port_sets(rate: int) -> None:
    from firmware_bridge.sim.transports import PtyServer

    server = PtyServer(VirtualBus([]))
    port = bridge_port.BridgePort(server.device)
    try:
        assert port.openPort() and port.setBaudRate(rate)
        assert server.line_speed() == rate
    finally:
        port.closePort()
        server.stop()


def test_a_bad_zero_file_stops_a_swim_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    (tmp_path / "tankbot.zero.yaml").write_text(GOOD.replace("2.5", "999"))
    assert main(["swim", "--robot", str(robot), "--seconds", "0.1", "--out",
                 str(tmp_path / "run")]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert err.startswith(f"dynswim: {tmp_path / 'tankbot.zero.yaml'}: joints.knee_r.offset_deg:")
    assert not (tmp_path / "run").exists()


def test_the_zero_offset_moves_the_joints_zero_in_the_bridge_units(tmp_path: Path) -> None:
    from firmware_bridge.units import JointUnits

    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    plain = JointUnits.from_config(load_config(robot))
    (tmp_path / "tankbot.zero.yaml").write_text(GOOD.replace("knee_r", "knee_l").replace(
        "id: 12", "id: 9"))  # fmt: skip
    cal = JointUnits.from_config(load_config(robot))
    k = list(tankbot().robot.hinge_names).index("knee_l")
    ticks = plain.ticks(np.zeros(12))
    assert math.degrees(cal.angle(ticks)[k]) == pytest.approx(-2.5)
    assert np.delete(cal.angle(ticks), k) == pytest.approx(np.zeros(11))


def test_a_mounted_off_horn_reads_off_and_is_driven_off_in_the_twin_plant() -> None:
    config = tankbot()
    bus = virtual_bus(config, mount_deg={"elbow_l": 10.0})
    shafts = ServoShafts(config, bus)
    q = np.zeros(12)
    shafts.update(q, q, q)
    k = list(config.robot.hinge_names).index("elbow_l")
    s = bus.servo(3)
    assert s.get("Present Position") == 2048 + round(10 / TICK_DEG)
    s.set("Goal Position", s.get("Present Position"))
    assert shafts.command()[1][k] == pytest.approx(0.0)  # goal at the read zero = true zero


@pytest.mark.parametrize(
    ("argv", "key", "problem"),
    [
        (["--factory-new"], "--factory-new", "give --only JOINT"),
        (["--only", "knee_r"], "--only", "needs --plant ideal"),
        (["--plant", "ideal", "--only", "knee"], "--only", "no hinge named 'knee'"),
        (["--mount-error", "knee_r"], "--mount-error", "give JOINT=DEG"),
        (["--mount-error", "knee_r=nan"], "--mount-error", "within ±180"),
        (
            ["--mount-error", "knee_r=abc"],
            "--mount-error",
            "'knee_r=abc': DEG 'abc' is not a number",
        ),
        (
            ["--mount-error", "knee_r=5", "--mount-error", "knee_r=6"],
            "--mount-error",
            "'knee_r=6': knee_r given twice",
        ),
        (["--plant", "ideal", "--only", "knee_r,knee_r"], "--only", "knee_r given twice"),
        (
            ["--plant", "ideal", "--only", "knee_r", "--factory-new", "--baud", "1000000"],
            "--baud",
            "a factory-new servo is at 57600 bps: give --factory-new or --baud, not both",
        ),
        (["--baud", "1234"], "--baud", "1234 is not a Dynamixel baud rate"),
    ],
)
def test_mockbus_servo_options_bad_input(
    argv: list[str], key: str, problem: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["mockbus", "--robot", "tankbot", "--seconds", "0.01", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"dynswim: argument: {key}: ") and problem in err
    assert err.count("\n") == 1


# -- shell completion ------------------------------------------------------------------------


@pytest.mark.parametrize("shell", ["bash", "zsh"])
def test_completion_script_knows_the_verbs_and_options(
    shell: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["completion", shell]) == 0
    script = capsys.readouterr().out
    for word in ("swim", "mockbus", "calibrate", "setup", "scan", "--mount-error", "--robot"):
        assert word in script
    if shell == "bash":
        assert "-F _shtab_dynswim dynswim" in script


@pytest.mark.parametrize("verb", [["bus", "check"], ["bus", "calibrate"], ["mockbus"],
                                  ["poses", "record"]])  # fmt: skip
def test_verbs_that_need_servos_default_to_the_robot_with_a_bus(verb: list[str]) -> None:
    from controller.cli.main import build_parser

    extra = ["--out", "x.yaml"] if verb == ["poses", "record"] else []
    args = build_parser().parse_args([*verb, *extra])
    assert args.robot == "tankbot"
    assert build_parser().parse_args(["swim"]).robot == "humanoid"


# -- review fixes: ports, rates, setup, mockbus, zero files ----------------------------------


@pytest.mark.parametrize(
    "verb",
    [["bus", "scan"], ["bus", "check"], ["bus", "setup", "--id", "3"], ["bus", "calibrate"]],
)
def test_an_empty_port_is_refused_by_every_bus_verb(
    verb: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*verb, "--port", ""]) == 2
    assert capsys.readouterr().err == (
        "dynswim: argument: --port: empty: give a device, e.g. --port /dev/ttyUSB0\n"
    )


def test_bus_check_without_port_uses_the_one_adapter_when_the_configs_port_is_not_there(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    with mockbus_process("--plant", "ideal") as (device, _):
        monkeypatch.setattr(bridge_port, "comports",
                            lambda: [fake_port(device, 0x0403, 0x6014, "U2D2")])  # fmt: skip
        code = main(["bus", "check", "--set", "bus.port=/dev/no-such-adapter", "--json"])
    captured = capsys.readouterr()
    assert code == 0 and json.loads(captured.out)["port"] == device
    assert captured.err == (
        "bus check: the config's bus.port /dev/no-such-adapter does not exist: using the one "
        f"U2D2/FTDI adapter plugged in, {device}\n"
    )


@pytest.mark.parametrize("verb", ["check", "calibrate"])
def test_check_and_calibrate_without_port_ask_which_when_several_adapters_are_there(
    verb: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    two = [fake_port("/dev/ttyUSB7", 0x0403, 0x6014), fake_port("/dev/ttyUSB8", 0x0403, 0x6001)]
    monkeypatch.setattr(bridge_port, "comports", lambda: two)
    yes = ["--yes"] if verb == "calibrate" else []
    assert main(["bus", verb, "--set", "bus.port=/dev/no-such-adapter", *yes]) == 2
    err = capsys.readouterr().err
    assert err == (
        "dynswim: argument: --port: the config's bus.port /dev/no-such-adapter does not exist "
        "and 2 U2D2/FTDI adapters are plugged in (/dev/ttyUSB7, /dev/ttyUSB8): give --port "
        f"for bus {verb}\n"
    )


def test_setup_finds_a_servo_at_9600_and_can_give_it_4_5_mbps() -> None:
    servos = virtual_servos(tankbot(), joints=["elbow_l"], baudrate=9_600)
    port = port_to(VirtualBus(servos))
    r = setup_servo("inprocess", 3, 4_500_000, "XW430-T200", port)
    assert (r.old_baudrate, r.new_baudrate) == (9_600, 4_500_000)
    assert servos[0].baudrate == 4_500_000
    assert port.broadcast_rates == [57_600, 1_000_000, 4_000_000, 2_000_000, 3_000_000,
                                    115_200, 4_500_000, 9_600]  # fmt: skip


@pytest.mark.parametrize(
    ("argv", "warning"),
    [
        (["--robot", "tankbot", "--joint", "knee_r", "--baud", "1000000"],
         "warning: 1 Mbps is not tankbot's bus.baudrate (4 Mbps): its config will not find "
         "this servo until they match\n"),
        (["--robot", "tankbot", "--set", "bus.baudrate=1000000", "--joint", "knee_r"], ""),
        (["--id", "12", "--baud", "9600"],
         "warning: no robot config takes 9600 bps (bus.baudrate: 57600, 115200, 1000000, "
         "2000000, 3000000, 4000000)\n"),
    ],
)  # fmt: skip
def test_bus_setup_warns_of_a_rate_the_robots_config_will_not_find_it_at(
    argv: list[str], warning: str, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    bus = VirtualBus(virtual_servos(tankbot(), joints=["knee_r"], factory_new=True))
    inprocess_cli(monkeypatch, bus)
    assert main(["bus", "setup", "--port", "inprocess", *argv]) == 0
    captured = capsys.readouterr()
    assert captured.err == warning
    rate = 9_600 if "9600" in argv else 1_000_000
    assert bus.servo(12).baudrate == rate
    assert f"id 1 -> 12, 57600 bps -> {rate_text(rate)}" in captured.out


def test_bus_setup_loads_the_robot_without_its_zero_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """It uses ids, rate and models only: a bad zero-offset file does not stop it."""
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    (tmp_path / "tankbot.zero.yaml").write_text("robot: tankbot\njoints: {knee_r: oops}\n")
    bus = VirtualBus(virtual_servos(tankbot(), joints=["knee_r"], factory_new=True))
    inprocess_cli(monkeypatch, bus)
    code = main(["bus", "setup", "--port", "inprocess", "--robot", str(robot), "--joint", "knee_r"])
    assert code == 0, capsys.readouterr().err
    assert bus.servo(12).baudrate == 4_000_000


def _refusing(servo: Any, address: int) -> None:
    """``servo`` answers a write at ``address`` with an Access Error and keeps its value."""
    from firmware_bridge.sim.protocol import Err

    write = servo.write
    servo.write = lambda a, data: Err.ACCESS if a == address else write(a, data)


def test_setup_says_the_id_changed_when_the_servo_refuses_its_baud_rate(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    servos = virtual_servos(tankbot(), joints=["knee_r"], factory_new=True)
    _refusing(servos[0], 8)  # Baud Rate
    bus = VirtualBus(servos)
    with pytest.raises(SetupRefused) as info:
        setup_servo("inprocess", 12, 4_000_000, None, port_to(bus), FAST)
    assert info.value.changed == "id changed 1 -> 12, 57600 bps kept"
    inprocess_cli(monkeypatch, bus)
    assert main(["bus", "setup", "--port", "inprocess", "--id", "5", "--baud", "4000000"]) == 1
    err = capsys.readouterr().err
    assert err.endswith("; id changed 12 -> 5, 57600 bps kept; to undo: dynswim bus setup --port "
                        "inprocess --id 12 --baud 57600\n")  # fmt: skip
    assert "nothing changed" not in err
    assert list(bus.servos) == [5] and bus.servo(5).baudrate == 57_600


def test_setup_says_what_changed_when_the_confirming_ping_fails() -> None:
    """The Baud Rate write's reply lost, the servo at the old rate: the id did change."""
    servos = virtual_servos(tankbot(), joints=["knee_r"], factory_new=True)
    servos[0].write = (lambda w: lambda a, d: w(a, d) if a != 8 else 0)(servos[0].write)  # type: ignore[method-assign]
    with pytest.raises(SetupRefused) as info:
        setup_servo("inprocess", 12, 4_000_000, None, port_to(VirtualBus(servos)), FAST)
    assert "does not answer at id 12, 4 Mbps" in str(info.value)
    assert info.value.changed == "id changed 1 -> 12, 57600 bps kept"


def test_setup_that_changes_nothing_says_nothing_changed(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    servos = virtual_servos(tankbot(), joints=["knee_r"], factory_new=True)
    _refusing(servos[0], 7)  # ID
    bus = VirtualBus(servos)
    inprocess_cli(monkeypatch, bus)
    assert main(["bus", "setup", "--port", "inprocess", "--id", "5", "--baud", "4000000"]) == 1
    assert capsys.readouterr().err.endswith("; nothing changed\n")
    assert list(bus.servos) == [1]


def test_a_zero_file_with_an_unquoted_timestamp_names_the_real_problem(tmp_path: Path) -> None:
    """``date: 2026-12-14T03:20:11Z`` unquoted is a YAML timestamp: taken as the date, so a
    bad id is what the error names (it was ``date.str``, pydantic's union label)."""
    robot = tmp_path / "tankbot.yaml"
    robot.write_text(TANKBOT.read_text())
    zero = tmp_path / "tankbot.zero.yaml"
    zero.write_text("robot: tankbot\ndate: 2026-12-14T03:20:11Z\njoints:\n"
                    "  knee_r: {id: 12, offset_deg: 2.5}\n")  # fmt: skip
    assert load_config(robot).robot.name == "tankbot"
    zero.write_text(zero.read_text().replace("id: 12", "id: true"))
    with pytest.raises(InputError) as info:
        load_config(robot)
    assert info.value.key == "joints.knee_r.id" and "boolean" in info.value.problem
