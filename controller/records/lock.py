"""The run directory's lock: one live run per directory.

A run takes an ``flock`` on ``RUN_DIR/.lock`` before it writes anything there and holds it
for its life, so a second run given the same ``--out`` is refused at once, naming the
holder's pid. The kernel drops an ``flock`` with its process, so a killed run's lock file
is stale, never binding: only a live holder refuses.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import time
from pathlib import Path

from controller.errors import InputError

LOCK_NAME = ".lock"  # inside the run directory; removed when the run ends
LOCK_TRIES = 20  # attempts to take the lock before a holder is taken to be a live run
LOCK_RETRY_S = 0.005  # s between them: longer than check_not_in_use's look at it


class RunDirLock:
    """A held lock on one run directory; :meth:`release` ends it (closing the file, which
    the process's end would do too)."""

    def __init__(self, run_dir: Path, fd: int) -> None:
        self.run_dir = run_dir
        self._fd: int | None = fd

    def release(self) -> None:
        """Remove the lock file and drop the lock (idempotent)."""
        if self._fd is None:
            return
        with contextlib.suppress(OSError):  # removed while held: no one else can own it
            (self.run_dir / LOCK_NAME).unlink(missing_ok=True)
        os.close(self._fd)
        self._fd = None


def _in_use(run_dir: Path, pid: str) -> InputError:
    who = f" (pid {pid})" if pid.isdigit() else ""
    return InputError(str(run_dir), "out", f"directory is in use by a live run{who}")


def lock_run_dir(run_dir: Path, must_be_empty: bool = True) -> RunDirLock:
    """Create ``run_dir`` (and its parents) if missing and lock it for this process; the
    lock file holds our pid. InputError (key ``out``) naming the holder's pid if a live run
    holds it, or (``must_be_empty``) if, once locked, it holds anything but the lock (a run
    that ended between the caller's check and now); OSError if the directory cannot be made
    or written."""
    run_dir.mkdir(parents=True, exist_ok=True)
    fd = os.open(run_dir / LOCK_NAME, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    try:
        for attempt in range(LOCK_TRIES):
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                # a checker's shared lock lasts microseconds, a run's lasts the run
                if attempt == LOCK_TRIES - 1:
                    pid = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
                    raise _in_use(run_dir, pid) from None
                time.sleep(LOCK_RETRY_S)
    except BaseException:
        os.close(fd)
        raise
    lock = RunDirLock(run_dir, fd)
    try:
        if must_be_empty and not only_stale_lock(list(run_dir.iterdir())):
            raise InputError(str(run_dir), "out", "directory exists and is not empty")
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
    except BaseException:
        lock.release()
        raise
    return lock


def check_not_in_use(run_dir: Path) -> None:
    """InputError naming the holder's pid if a live run holds ``run_dir``'s lock (a lock
    file that no live process holds is left alone). Nothing is created or changed."""
    path = run_dir / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDONLY | os.O_CLOEXEC)
    except OSError:  # no lock file (or not ours to read): no live run we can see
        return
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
            raise _in_use(run_dir, pid) from None
    finally:
        os.close(fd)  # a shared lock taken here ends with it


def only_stale_lock(entries: list[Path]) -> bool:
    """True if a directory's entries are nothing but a lock file (a run killed before it
    wrote anything left it; :func:`check_not_in_use` has found no live holder)."""
    return [p.name for p in entries] == [LOCK_NAME]
