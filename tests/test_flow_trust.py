"""Flow functions are trusted code (issue 17 item 8): a config may name only a file
(``path/to/flow.py:function``, from the config's directory); an installed module loads only
when the command line names it with ``--trust-flow-module``. A config naming a module is
refused before anything is imported."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from controller.cli.main import main
from controller.config.schema import load_config

ROOT = Path(__file__).resolve().parents[1]
HUMANOID = ROOT / "config" / "humanoid.yaml"
MARKED = "tests.flows_marker"


def flow(function: str) -> str:
    return f"fluid.flow={{kind: function, function: '{function}'}}"


def swim(tmp_path: Path, *extra: str) -> list[str]:
    return ["swim", "--robot", str(HUMANOID), "--frames", "3", "--out", str(tmp_path / "run"),
            "--json", *extra]  # fmt: skip


@pytest.fixture
def marker(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The file tests/flows_marker.py writes when it is imported (not imported yet)."""
    path = tmp_path / "imported"
    monkeypatch.setenv("DYNSWIM_TEST_FLOW_MARKER", str(path))
    monkeypatch.delitem(sys.modules, MARKED, raising=False)
    return path


def test_a_config_naming_a_module_is_refused_and_imports_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], marker: Path
) -> None:
    assert main(swim(tmp_path, "--set", flow(f"{MARKED}:still"))) == 2
    out, err = capsys.readouterr()
    assert err.splitlines() == [
        f"dynswim: {HUMANOID}: fluid.flow.function: '{MARKED}' is a module, and a config may "
        "name only a file (path/to/flow.py:function, from the config's directory): a flow "
        "function is code that runs with the controller's rights; to run an installed module "
        f"give --trust-flow-module {MARKED}"
    ]
    assert out == ""
    assert not marker.exists() and MARKED not in sys.modules
    assert not (tmp_path / "run").exists()


def test_this_s_is_refused_unimported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delitem(sys.modules, "this", raising=False)
    assert main(swim(tmp_path, "--set", 'fluid.flow={kind: function, function: "this:s"}')) == 2
    out, err = capsys.readouterr()
    assert out == ""  # importing `this` prints the Zen of Python
    assert len(err.splitlines()) == 1 and "'this' is a module" in err, err
    assert "this" not in sys.modules


def test_the_trusted_module_is_imported_and_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], marker: Path
) -> None:
    argv = swim(tmp_path, "--set", flow(f"{MARKED}:still"), "--trust-flow-module", MARKED)
    assert main(argv) == 0, capsys.readouterr().err
    assert json.loads(capsys.readouterr().out)["status"] == "ok"
    assert marker.read_text() == "imported\n"


def test_trusting_another_module_does_not_trust_this_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], marker: Path
) -> None:
    argv = swim(tmp_path, "--set", flow(f"{MARKED}:still"), "--trust-flow-module", "tests")
    assert main(argv) == 2
    assert "is a module" in capsys.readouterr().err
    assert not marker.exists()


def test_a_flow_file_is_found_from_the_configs_directory(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``../tests/flows.py:swirl`` from config/humanoid.yaml; the run directory's config
    holds its absolute path (so it reloads from there), and reloads to the same flow."""
    assert main(swim(tmp_path, "--set", flow("../tests/flows.py:swirl"))) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "ok"
    saved = load_config(tmp_path / "run" / "config.yaml")
    assert saved.fluid.flow.function == f"{ROOT / 'tests' / 'flows.py'}:swirl"


def test_a_flow_file_that_is_missing_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(swim(tmp_path, "--set", flow("flows.py:swirl"))) == 2  # config/flows.py: none
    err = capsys.readouterr().err
    assert err.splitlines() == [
        f"dynswim: {HUMANOID}: fluid.flow.function: {ROOT / 'config' / 'flows.py'}: no such file"
    ]


def test_a_run_of_a_trusted_module_renders_only_when_trusted_again(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], marker: Path
) -> None:
    """The run directory's config names the module too: ``render`` refuses it (before
    importing it) unless its command line trusts the module as the swim's did."""
    trust = ("--trust-flow-module", MARKED)
    assert main(swim(tmp_path, "--set", flow(f"{MARKED}:still"), *trust)) == 0
    capsys.readouterr()
    marker.unlink()
    sys.modules.pop(MARKED, None)
    run, still = tmp_path / "run", tmp_path / "s.png"
    assert main(["render", str(run), "--still", "0", "--out", str(still)]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and f"'{MARKED}' is a module" in err, err
    assert not marker.exists() and not still.exists()
    assert main(["render", str(run), "--still", "0", "--out", str(still), *trust]) == 0
    assert still.exists() and marker.exists()


def test_mockbus_takes_the_trust_too(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], marker: Path
) -> None:
    """The mock bus's twin plant runs the flow: refused without the flag, served with it."""
    argv = ["mockbus", "--robot", "tankbot", "--seconds", "0.05", "--set", flow(f"{MARKED}:still")]
    assert main(argv) == 2
    assert "is a module" in capsys.readouterr().err
    assert not marker.exists()
    assert main([*argv, "--trust-flow-module", MARKED]) == 0, capsys.readouterr().err
    assert marker.exists()


def test_an_installed_modules_file_is_refused_unimported_unless_trusted(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A module's file named by path (``.../lib/python3.X/this.py:s``, or ``../`` up to it)
    ran it: an installed module loaded from a config after all. Refused, nothing imported
    (``this`` prints on import); ``--trust-flow-module PATH`` lets it load."""
    import this as stdlib_this  # noqa: F401 - its file, found without running it again

    this_py = Path(sys.modules["this"].__file__ or "").resolve()
    capsys.readouterr()
    assert main(swim(tmp_path, "--set", flow(f"{this_py}:s"))) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.splitlines()) == 1, err
    assert f"{this_py} is installed code" in err and "--trust-flow-module" in err
    assert not (tmp_path / "run").exists()
    code = main(swim(tmp_path, "--set", flow(f"{this_py}:s"), "--trust-flow-module", str(this_py)))
    assert code == 2  # trusted, loaded (it prints), and 's' is a string, not a flow function
    assert "is not a callable" in capsys.readouterr().err


def test_a_flow_file_that_exits_on_import_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``raise SystemExit(0)`` in a flow file ended dynswim silently with exit 0."""
    exits = tmp_path / "exits.py"
    exits.write_text("raise SystemExit(0)\n")
    assert main(swim(tmp_path, "--set", flow(f"{exits}:f"))) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [f"dynswim: {HUMANOID}: fluid.flow.function: cannot import "
                                f"'{exits}': SystemExit: 0"]  # fmt: skip
