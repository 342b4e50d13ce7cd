"""``swim --video`` and ``render RUN_DIR``: the video decodes with one frame per frame of the
run, shows the green force arrows, leaves the physics alone, and the logged pose it replays
is the twin's; bad input is one line, exit 2."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import imageio_ffmpeg
import numpy as np
import pytest

from controller.cli.main import main
from controller.config.schema import load_config
from controller.interfaces import JointCommand
from twin.plant import TwinHardware
from twin.replay import Poser, frame_rows, held_pose_rows, load_replay
from twin.video import FORCE_RGBA, VideoRenderer, render_model

REPO = Path(__file__).resolve().parent.parent
ROBOT = REPO / "config" / "humanoid.yaml"
POSES = REPO / "poses" / "breaststroke.yaml"
FRAMES = 6
SIZE = (160, 120)
SWIM = ["swim", "--robot", str(ROBOT), "--poses", str(POSES), "--json",
        "--set", "fluid.model=quadratic", "--frames", str(FRAMES)]  # fmt: skip
VOLATILE = {"wall_time_s", "realtime_factor", "run_dir", "started_utc", "command_line"}


def decode(path: Path) -> list[np.ndarray]:
    """Every frame of a video file (RGB, height x width x 3)."""
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
    w, h = meta["size"]
    return [np.frombuffer(f, dtype=np.uint8).reshape(h, w, 3) for f in reader]


def green_pixels(image: np.ndarray) -> int:
    """Pixels of the arrows' green (a strong green channel over weak red and blue) above the
    legend, whose scale line is written in the same green at the bottom."""
    scene = image[: int(0.7 * image.shape[0])]
    r, g, b = (scene[..., i].astype(int) for i in range(3))
    return int(((g > 150) & (r < 0.6 * g) & (b < 0.6 * g)).sum())


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The same short water run with and without ``--video``."""
    base = tmp_path_factory.mktemp("video")
    video = base / "swim.mp4"
    size = f"{SIZE[0]}x{SIZE[1]}"
    rrd = base / "swim.rrd"
    code_v = main([*SWIM, "--out", str(base / "with"), "--video", str(video), "--video-size", size,
                   "--rerun", str(rrd)])  # fmt: skip
    code_p = main([*SWIM, "--out", str(base / "plain")])
    return {
        "codes": (code_v, code_p),
        "with": base / "with",
        "plain": base / "plain",
        "video": video,
        "rrd": rrd,
        "base": base,
    }


def summary(run_dir: Path) -> dict[str, Any]:
    out: dict[str, Any] = json.loads((run_dir / "summary.json").read_text())
    return out


def test_video_has_one_frame_per_run_frame(runs: dict[str, Any]) -> None:
    assert runs["codes"] == (0, 0)
    frames = decode(runs["video"])
    assert len(frames) == FRAMES
    assert frames[0].shape == (SIZE[1], SIZE[0], 3)
    assert all(float(f.std()) > 5.0 for f in frames)  # a picture, not one colour
    assert max(green_pixels(f) for f in frames) > 20  # the force arrows survive the encoding


def test_video_leaves_the_physics_alone(runs: dict[str, Any]) -> None:
    """Same summary (but wall time) and byte-identical telemetry with and without --video
    and --rerun."""
    with_video, plain = summary(runs["with"]), summary(runs["plain"])
    assert with_video["status"] == "ok" and with_video["ticks"] > 0
    assert {k: v for k, v in with_video.items() if k not in VOLATILE} == {
        k: v for k, v in plain.items() if k not in VOLATILE
    }
    tel = "telemetry.csv"
    assert (runs["with"] / tel).read_bytes() == (runs["plain"] / tel).read_bytes()
    assert not (runs["plain"] / "video.mp4").exists()


def test_force_arrows_are_drawn_green(runs: dict[str, Any]) -> None:
    """The green comes from the force arrows: none without them, plenty with them."""
    replay = load_replay(runs["with"], 30.0)
    assert replay.forces is not None and np.abs(replay.forces).max() > 1.0
    with_arrows = VideoRenderer(replay, *SIZE, camera="follow", forces=True)
    without = VideoRenderer(replay, *SIZE, camera="follow", forces=False)
    try:
        k = int(np.argmax(np.linalg.norm(replay.forces, axis=2).max(axis=1)))
        on, off = green_pixels(with_arrows.frame(k)), green_pixels(without.frame(k))
    finally:
        with_arrows.close()
        without.close()
    assert off == 0
    assert on > 30
    assert FORCE_RGBA[1] > 0.9 and FORCE_RGBA[0] < 0.2  # the colour the counter looks for


def test_targets_are_drawn_where_the_telemetry_has_them(runs: dict[str, Any]) -> None:
    """Every target of the run as a small sphere, the current one as a larger red one; a
    run without a target draws none."""
    import dataclasses

    import mujoco

    replay = load_replay(runs["plain"], 30.0)
    assert not np.isfinite(replay.target).any()  # a straight run has no target
    target = np.full_like(replay.target, math.nan)
    target[2:4], target[4:] = (2.0, 0.5, 0.0), (4.0, -0.5, 0.0)
    steered = dataclasses.replace(replay, target=target)

    def spheres(r: Any, k: int) -> list[float]:
        video = VideoRenderer(r, *SIZE, camera="top")
        try:
            video.frame(k)
            scene = video.renderer.scene
            geoms = [scene.geoms[i] for i in range(scene.ngeom)]
            return sorted(float(g.size[0]) for g in geoms
                          if g.type == mujoco.mjtGeom.mjGEOM_SPHERE)  # fmt: skip
        finally:
            video.close()

    assert spheres(replay, 3) == []
    assert len(spheres(steered, 0)) == 2  # the two waypoints, no current target yet
    small, _, large = spheres(steered, 3)
    assert large > small


def test_render_verb_makes_the_video_from_a_run_dir(
    runs: dict[str, Any], capsys: pytest.CaptureFixture[str]
) -> None:
    out = runs["base"] / "top.mp4"
    code = main(["render", str(runs["plain"]), "--out", str(out), "--camera", "top",
                 "--video-size", "96x64"])  # fmt: skip
    assert code == 0
    assert f"wrote {out}: {FRAMES} frames" in capsys.readouterr().out
    frames = decode(out)
    assert len(frames) == FRAMES and frames[0].shape == (64, 96, 3)
    still = runs["base"] / "still.png"
    assert main(["render", str(runs["plain"]), "--still", "0.1", "--out", str(still)]) == 0
    assert "the frame at 0.100 s" in capsys.readouterr().out
    assert still.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_frames_follow_the_run_time() -> None:
    """200 frames at 30 fps of 250 Hz ticks (t = 0 .. 6.664 s) give 200 frames, each on the
    tick nearest k/30 s."""
    ticks = 1667
    t = np.arange(ticks, dtype=np.float64) * 0.004
    rows = frame_rows(t, 30.0)
    assert len(rows) == 200
    assert np.abs(t[rows] - np.arange(200) / 30.0).max() <= 0.002 + 1e-12
    assert len(frame_rows(t[:50], 30.0)) == FRAMES  # 0.2 s run: 6 frames


def test_pose_gaps_hold_the_last_pose() -> None:
    """A tracker that loses the body: frames in the gap show it where it was last seen."""
    posed = np.array([False, True, True, False, False, True, False])
    assert held_pose_rows(posed).tolist() == [1, 1, 2, 2, 2, 5, 5]


def test_replay_puts_every_body_where_the_twin_had_it() -> None:
    """From what the telemetry logs (COM, root quaternion, hinge angles) the replay rebuilds
    the twin's body positions mid-stroke, to within one physics step of motion."""
    config = load_config(ROBOT, ("fluid.model=quadratic",))
    tw = TwinHardware(config)
    tw.open()
    q0 = np.radians([5.0 * math.sin(i) for i in range(len(tw.joints))])
    tw.set_pose(np.zeros(len(tw.joints)))
    tw.arm()
    for _ in range(40):
        tw.write(JointCommand("position", q0))
        tw.wait()
        state = tw.read()
    pose = tw.pose()
    model = render_model_for(config)
    poser = Poser(model, config)
    poser.set(pose.com, pose.quat, state.q)
    np.testing.assert_allclose(poser.com(), pose.com, atol=1e-9)
    ids = [tw.model.body(b.name).id for b in config.robot.bodies]
    err = np.abs(poser.data.xpos[ids] - tw.data.xpos[ids]).max()
    assert err < 2e-3, err
    tw.close()


def render_model_for(config: Any) -> Any:
    import mujoco

    from twin.builder import build_mjcf

    return mujoco.MjModel.from_xml_string(build_mjcf(config))


def test_render_model_keeps_the_twins_bodies(runs: dict[str, Any]) -> None:
    """The floor and sky are world decorations: joints and bodies match the twin's."""
    replay = load_replay(runs["plain"], 30.0)
    model = render_model(replay, *SIZE)
    twin = render_model_for(replay.config)
    assert model.nq == twin.nq and model.nbody == twin.nbody
    assert [model.joint(i).name for i in range(model.njnt)] == [
        twin.joint(i).name for i in range(twin.njnt)
    ]


def one_line_exit_2(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    with pytest.raises(SystemExit) as exc:
        raise SystemExit(main(argv))
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--video-size", "640"], "--video-size"),
        (["--video-size", "161x120"], "even"),
        (["--video-size", "0x0"], "--video-size"),
        (["--camera", "drone"], "--camera"),
        (["--video", "NAME.avi"], ".mp4"),
        (["--video", "no/such/dir/x.mp4"], "no such directory"),
        (["--rerun", "NAME.txt"], ".rrd"),
        (["--pose-source", "none"], "no body pose to draw"),
    ],
)
def test_swim_video_bad_input_runs_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    out = tmp_path / "run"
    video = ["--video", str(tmp_path / "v.mp4")] if "--video" not in args else []
    args = [a.replace("NAME", str(tmp_path / "v")) for a in args]
    line = one_line_exit_2(capsys, [*SWIM, "--out", str(out), *video, *args])
    assert needle in line
    assert not out.exists() and not (tmp_path / "v.mp4").exists()


def test_render_bad_input(
    runs: dict[str, Any], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = one_line_exit_2(capsys, ["render", str(tmp_path / "nope")])
    assert "no such run directory" in missing
    plain = str(runs["plain"])
    assert "--video-size" in one_line_exit_2(capsys, ["render", plain, "--video-size", "big"])
    assert "--camera" in one_line_exit_2(capsys, ["render", plain, "--camera", "drone"])
    png = str(tmp_path / "x.mp4")
    assert ".png" in one_line_exit_2(capsys, ["render", plain, "--still", "1", "--out", png])
    assert "--still" in one_line_exit_2(capsys, ["render", plain, "--still", "-1"])
    not_a_run = tmp_path / "empty"
    not_a_run.mkdir()
    assert "config.yaml" in one_line_exit_2(capsys, ["render", str(not_a_run)])
    assert not (not_a_run / "video.mp4").exists()


def test_render_refuses_telemetry_without_a_body_pose(
    runs: dict[str, Any], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A backend without a body tracker logs the COM as NaN: nothing to place the body by."""
    run = tmp_path / "blind"
    run.mkdir()
    for name in ("config.yaml", "poses.yaml"):
        (run / name).write_bytes((runs["plain"] / name).read_bytes())
    lines = (runs["plain"] / "telemetry.csv").read_text().splitlines()
    header = lines[0].split(",")
    col = header.index("com_x")
    rows = [",".join("nan" if i == col else v for i, v in enumerate(r.split(",")))
            for r in lines[1:]]  # fmt: skip
    (run / "telemetry.csv").write_text("\n".join([lines[0], *rows]) + "\n")
    line = one_line_exit_2(capsys, ["render", str(run)])
    assert "com_x" in line and "no body pose" in line


def recording_rows(path: Path) -> dict[str, int]:
    """Rows logged per entity path of a rerun recording."""
    from rerun.chunk import RrdReader

    rows: dict[str, int] = {}
    for chunk in RrdReader(path).stream():
        rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    return rows


def test_rerun_recording_of_the_run(runs: dict[str, Any]) -> None:
    """Boxes, force arrows and the COM once per frame, the COM path, and every telemetry
    column with a value as a series of one sample per tick; render --rerun writes the same."""
    rows = recording_rows(runs["rrd"])
    for entity in ("/world/bodies", "/world/fluid_force", "/world/com"):
        assert rows.get(entity) == FRAMES, (entity, rows.get(entity))
    assert "/world/com_path" in rows
    ticks = summary(runs["with"])["ticks"]
    assert rows["/telemetry/com_x"] == ticks and rows["/telemetry/q_knee_l"] == ticks
    assert rows["/telemetry/drag_hand_r_x"] == ticks
    assert "/telemetry/tau_knee_l" not in rows  # all NaN on the twin: the PD runs in the physics
    again = runs["base"] / "again.rrd"
    assert main(["render", str(runs["plain"]), "--rerun", str(again)]) == 0
    assert recording_rows(again).keys() == rows.keys()


@pytest.mark.parametrize(
    ("request_", "key", "problem"),
    [
        ({"fps": 0.0}, "fps", "must be a positive number"),
        ({"fps": math.inf}, "fps", "must be a positive number"),
        ({"still": math.nan}, "still", "must be a run time >= 0 (s)"),
        ({"rerun": Path("r.rrd"), "still": 1.0}, "rerun", "writes the recording alone"),
        ({"rerun": Path("r.rrd"), "out": Path("v.mp4")}, "rerun", "writes the recording alone"),
    ],
)
def test_render_refuses_what_it_cannot_make_before_reading_the_run(
    tmp_path: Path, request_: dict[str, Any], key: str, problem: str
) -> None:
    from controller.app.render import RenderRequest, render
    from controller.errors import InputError

    with pytest.raises(InputError) as caught:
        render(RenderRequest(tmp_path / "no-run", **request_))
    assert caught.value.key == key and caught.value.problem.startswith(problem)
    assert list(tmp_path.iterdir()) == []


def test_the_video_child_says_bad_input_in_one_line_and_a_stop_as_interrupted(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """``swim --video``'s child process (controller.app.render): exit 2 with one line for
    bad input, 130 for a stop request, never a traceback."""
    from controller.app import render

    argv = [str(tmp_path / "nope"), str(tmp_path / "v.mp4"), "30.0", "64x48", "follow"]
    assert render.child_main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("dynswim: ") and "no such run directory" in err
    assert len(err.splitlines()) == 1

    def stopped(request: Any) -> str:
        raise KeyboardInterrupt

    monkeypatch.setattr(render, "render", stopped)
    assert render.child_main(argv) == 130
    assert capsys.readouterr().err == "dynswim: interrupted\n"
