"""Who holds a busy port: the kernel's lock table (``/proc/locks``) read from fabricated
texts, waiters (``->``) never named as holders."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from firmware_bridge import port
from firmware_bridge.port import lock_holders

KEY = "fe:00:9979793"
OTHER = "fe:00:1234"
HOLDER = f"33: FLOCK  ADVISORY  WRITE 7219 {KEY} 0 EOF"
WAITERS = {  # how kernels print a process blocked on that lock
    "spaced": f"33: -> FLOCK  ADVISORY  WRITE 7241 {KEY} 0 EOF",  # as 6.18 prints one
    "glued": f"33:  ->FLOCK  ADVISORY  WRITE 7242 {KEY} 0 EOF",
    "deeper": f"33:   -> POSIX  ADVISORY  WRITE 7243 {KEY} 0 EOF",
}


@pytest.mark.parametrize("style", sorted(WAITERS))
def test_a_process_waiting_for_the_lock_is_not_named_as_its_holder(style: str) -> None:
    locks = "\n".join([
        f"1: POSIX  ADVISORY  READ 6993 {OTHER} 128 128",
        HOLDER,
        WAITERS[style],
        f"34: FLOCK  ADVISORY  WRITE 8000 {OTHER} 0 EOF",
    ])  # fmt: skip
    assert lock_holders(locks, KEY) == [7219]


def test_only_the_locks_on_that_file_count_and_odd_lines_are_skipped() -> None:
    locks = "\n".join([
        "",
        "garbage",
        f"1: OFDLCK ADVISORY  WRITE -1 {KEY} 0 EOF",  # an open file description lock: no pid
        f"2: POSIX  ADVISORY  WRITE notapid {KEY} 0 EOF",
        f"3: LEASE  ACTIVE    READ 555 {OTHER} 0 EOF",
        f"4: POSIX  ADVISORY  WRITE 556 {KEY} 0 EOF",
    ])  # fmt: skip
    assert lock_holders(locks, KEY) == [-1, 556]


@pytest.mark.parametrize("style", sorted(WAITERS))
def test_port_holders_names_the_lock_holder_not_the_waiter(
    style: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Through the kernel's table in a fabricated /proc: the holder of the device's lock is
    named, the process blocked behind it is not (nor are the openers looked for)."""
    device = tmp_path / "ttyUSB9"
    device.write_bytes(b"")
    st = os.stat(device)
    key = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
    proc = tmp_path / "proc"
    proc.mkdir()
    waiter = WAITERS[style].replace(KEY, key)
    (proc / "locks").write_text(f"{HOLDER.replace(KEY, key)}\n{waiter}\n")
    monkeypatch.setattr(port, "PROC", proc)
    assert port.port_holders(str(device)) == [7219]
    # only a waiter left (its holder just closed): nobody holds a lock, nobody has it open
    (proc / "locks").write_text(waiter + "\n")
    assert port.port_holders(str(device)) == []
