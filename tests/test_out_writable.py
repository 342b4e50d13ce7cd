"""Output locations are checked writable before anything runs (issue 17 item 7): a swim's
``--video`` and ``--rerun``, ``twin export --out``, ``figure``/``sweep``/``swim --out``.
The tests run as any user (root writes anywhere), so a directory is made read-only by
answering ``os.access`` for it as a read-only mount would; nothing may be run or written."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.test_fuzz import HUMANOID, Case, Maker, run_case, swim, text

READ_ONLY = "ro"  # the directory under the case's inputs that refuses writes


def read_only(path: Path) -> None:
    """The read-only directory (made, then refused by the patched ``os.access``)."""
    path.mkdir()


CASES = [
    Case("video", swim("--video", "{in}/ro/v.mp4"), "v.mp4", "--video"),
    Case("video-exists", swim("--video", "{in}/ro/v.mp4"), "v.mp4", "--video"),
    Case("rerun", swim("--rerun", "{in}/ro/r.rrd"), "r.rrd", "--rerun"),
    Case("swim-out", swim("--out", "{in}/ro/run"), "run", "--out"),
    Case(
        "export",
        ("twin", "export", "--robot", str(HUMANOID), "--out", "{in}/ro/m.xml"),
        "m.xml",
        "--out",
    ),
    Case("figure-out", ("figure", "fig7", "--out", "{in}/ro/fig"), "fig", "--out"),
    Case(
        "sweep-out",
        ("sweep", "fluid.viscosity", "--values", "0.1", "--frames", "3", "--out", "{in}/ro/sw"),
        "sw",
        "--out",
    ),
]


def refused_in_one_line(
    case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> list[str]:
    """Run ``case`` with its read-only directory made (and its existing video, if any):
    exit 2 and one line, which is returned."""
    files: dict[str, Maker] = {READ_ONLY: read_only}
    if case.id == "video-exists":
        files[f"{READ_ONLY}/v.mp4"] = text(b"")
    code, err = run_case(Case(case.id, case.argv, case.source, case.key, files), tmp_path, capsys)
    lines = err.splitlines()
    assert code == 2 and len(lines) == 1, err
    return lines


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_an_output_in_a_read_only_directory_is_refused_first(
    case: Case,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    ro = tmp_path / "in" / READ_ONLY
    access = os.access

    def as_read_only(path: object, mode: int, *args: object, **kw: object) -> bool:
        inside = Path(str(path)).absolute().is_relative_to(ro)
        if inside and mode & os.W_OK:
            return False
        return access(path, mode, *args, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(os, "access", as_read_only)
    lines = refused_in_one_line(case, tmp_path, capsys)
    source, key, problem = lines[0].removeprefix("dynswim: ").split(": ", 2)
    assert Path(source).name == case.source and key == case.key, lines[0]
    assert "not writable" in problem, lines[0]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_an_output_where_access_says_yes_but_no_file_can_be_made_is_refused_first(
    case: Case,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """/proc, /sys and the like: ``os.access`` says yes to root, the file cannot be made (it
    failed after the run: 'run ok', then a traceback). A probe file finds it first."""
    import tempfile

    ro = tmp_path / "in" / READ_ONLY
    mkstemp = tempfile.mkstemp

    def like_proc(*args: object, **kw: object) -> tuple[int, str]:
        if Path(str(kw.get("dir"))).absolute().is_relative_to(ro):
            raise FileNotFoundError(2, "No such file or directory")
        return mkstemp(*args, **kw)  # type: ignore[call-overload,no-any-return]

    monkeypatch.setattr(tempfile, "mkstemp", like_proc)
    lines = refused_in_one_line(case, tmp_path, capsys)
    assert "not writable (No such file or directory)" in lines[0], lines[0]
