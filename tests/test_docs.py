"""The documentation stays true to the code: the config reference is the schema's, every link
and named file exists, every name it imports resolves, and the front page's commands parse."""

from __future__ import annotations

import importlib
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from pydantic import Field, create_model

from controller.config import reference
from controller.config.schema import Config, Fluid

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
DOCS = ROOT / "docs"
PAGES = [README, *sorted(DOCS.glob("*.md"))]


def test_config_reference_is_the_schemas() -> None:
    """docs/config.md is what the generator writes from today's schema: a field added,
    renamed, re-bounded or re-described without `make docs` fails here."""
    committed = (DOCS / "config.md").read_text(encoding="utf-8")
    assert reference.render() == committed, "docs/config.md is stale: run `make docs`"


def test_the_module_writes_the_committed_file() -> None:
    """`python -m controller.config.reference` (what `make docs` runs) prints exactly the
    committed file as UTF-8, in any locale (here one whose stdout is ASCII)."""
    env = {**os.environ, "PYTHONIOENCODING": "ascii", "LC_ALL": "C"}
    out = subprocess.run(
        [sys.executable, "-m", "controller.config.reference"],
        cwd=ROOT, env=env, capture_output=True, check=False, timeout=120,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr.decode(errors="replace")
    assert out.stdout == (DOCS / "config.md").read_bytes()


def test_a_new_field_shows_in_the_reference() -> None:
    """The comparison above can fail: one more described field changes the reference."""
    Wider = create_model(
        "Fluid",
        __base__=Fluid,
        surface_z=(float, Field(default=0.0, ge=-10, description="Free surface height, m.")),
    )
    fluid = Field(default=Wider(), description=Config.model_fields["fluid"].description)
    Bigger = create_model("Config", __base__=Config, fluid=(Wider, fluid))
    text = reference.render(Bigger)
    assert text != reference.render()
    assert "| `surface_z` | float (≥ -10) | `0` | Free surface height, m. |" in text


def test_an_undescribed_field_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    """Every field must say what it is: one without a description stops the generator,
    naming the field, and `python -m controller.config.reference` exits 2 in one line."""
    Bare = create_model("Config", __base__=Config, knob=(float, 1.0))
    with pytest.raises(reference.UndescribedField, match=r"Config\.knob \(top level\)"):
        reference.render(Bare)
    mp = pytest.MonkeyPatch()
    mp.setattr(reference, "Config", Bare)
    try:
        assert reference.main() == 2
    finally:
        mp.undo()
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and "Config.knob" in err


def test_every_config_object_has_a_section() -> None:
    """Each nested object of the config is reached at its `--set` key, lists and maps too."""
    headings = re.findall(r"^## (.+)$", reference.render(), flags=re.MULTILINE)
    assert headings == [
        "top level", "robot", "robot.bodies[]", "robot.bodies[].joint",
        "robot.bodies[].joint.hinges[]", "robot.bodies[].joint.hinges[].servo", "fluid",
        "fluid.flow", "sim", "control", "servo_models.<name>", "bus", "steering",
        "variation", "tracker",
    ]  # fmt: skip


def test_the_front_page_is_short() -> None:
    """The README is a front page a newcomer reads in minutes; the reference lives in docs/."""
    assert len(README.read_text(encoding="utf-8").splitlines()) < 250


def _anchors(page: Path) -> set[str]:
    """GitHub's anchors of a page's headings."""
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.DOTALL)
    return {
        re.sub(r"[^a-z0-9_\- ]", "", h.strip().lower()).replace(" ", "-")
        for h in re.findall(r"^#+ (.+)$", text, flags=re.MULTILINE)
    }


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_links_lead_somewhere(page: Path) -> None:
    """Every relative link (and its #anchor) of the README and the docs pages exists."""
    text = page.read_text(encoding="utf-8")
    for link in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", link):
            continue
        path, _, anchor = link.partition("#")
        target = (page.parent / path).resolve() if path else page
        assert target.exists(), f"{page.name}: {link}: no such file"
        if anchor:
            assert anchor in _anchors(target), f"{page.name}: {link}: no such heading"


def test_every_page_is_linked_from_the_front_page() -> None:
    """No docs page is an orphan: the README's table of pages names each one."""
    linked = set(re.findall(r"\]\(docs/([\w-]+\.md)", README.read_text(encoding="utf-8")))
    assert linked == {p.name for p in DOCS.glob("*.md")}


# a file of the repository named in `backticks`: a top folder, then a path with an extension
NAMED_FILE = re.compile(
    r"`((?:controller|twin|firmware_bridge|tests|bench|config|poses|docs|\.ci)/[\w./-]+\.\w+)`"
)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_named_files_exist(page: Path) -> None:
    """A module or file the docs name by path exists there (a move must update the docs)."""
    for name in NAMED_FILE.findall(page.read_text(encoding="utf-8")):
        assert (ROOT / name).exists(), f"{page.name}: `{name}` does not exist"


def test_the_file_check_sees_a_moved_module(tmp_path: Path) -> None:
    """The check above matches the docs' way of naming a file."""
    assert NAMED_FILE.findall("the kernel (`twin/fluid.py`) and `config/*.yaml`") == [
        "twin/fluid.py"
    ]


# a dotted name under the project's packages, in backticks, possibly called: `a.b.c(...)`
DOTTED = re.compile(r"`((?:controller|twin|firmware_bridge)(?:\.\w+)+)")


def _resolve(dotted: str) -> object:
    """Import the longest module prefix of ``dotted`` and fetch the rest as attributes."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for attr in parts[cut:]:
            obj = getattr(obj, attr)
        return obj
    raise ModuleNotFoundError(dotted)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_named_python_objects_resolve(page: Path) -> None:
    """`controller.api.load_run`, `controller.errors.InputError`... still import."""
    for dotted in DOTTED.findall(page.read_text(encoding="utf-8")):
        try:
            _resolve(dotted)
        except (ImportError, AttributeError) as exc:
            pytest.fail(f"{page.name}: `{dotted}` does not resolve: {exc}")


def _front_page_commands() -> list[list[str]]:
    """The `dynswim` command lines of the README's shell blocks, as argv after `dynswim`."""
    text = README.read_text(encoding="utf-8")
    commands = []
    for block in re.findall(r"```sh\n(.*?)```", text, flags=re.DOTALL):
        for line in block.replace("\\\n", " ").splitlines():
            words = shlex.split(line, comments=True)
            if words and words[0] in ("dynswim", ".venv/bin/dynswim"):
                commands.append(words[1:])
    return commands


def test_the_front_page_commands_parse() -> None:
    """Every command the README quotes is one `dynswim` takes: verbs and options as written."""
    from controller.cli.main import build_parser

    commands = _front_page_commands()
    assert len(commands) >= 12
    parser = build_parser()
    for argv in commands:
        if not argv:
            continue  # bare `dynswim` prints the overview
        try:
            parser.parse_args(argv)
        except SystemExit as exc:
            assert exc.code == 0, f"`dynswim {shlex.join(argv)}` does not parse"


def test_the_command_check_catches_a_wrong_option() -> None:
    """The parse check above fails on an option that does not exist."""
    from controller.cli.main import build_parser

    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["swim", "--robots", "tankbot"])
    assert exc.value.code == 2
