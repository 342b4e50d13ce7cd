"""``dynswim twin export``: write the twin's MJCF so MuJoCo's own viewer can open it."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from controller.cli.common import add_config_options, config_from_args
from controller.cli.parsing import Parser
from controller.errors import InputError


def add_parser(verbs: Any) -> None:
    """Register ``twin export``."""
    p = verbs.add_parser("twin", help="the MuJoCo twin")
    sub = p.add_subparsers(dest="twin_verb", required=True, parser_class=Parser)
    ex = sub.add_parser("export", help="write the generated MJCF")
    add_config_options(ex)
    ex.add_argument("--out", type=Path, default=None, help="MJCF file to write (default stdout)")
    ex.add_argument("--scene", type=Path, default=None, metavar="DIR",
                    help="write DIR/<robot>.xml and DIR/scene.xml (light, water, a tracking "
                    "camera) for `python -m mujoco.viewer --mjcf=DIR/scene.xml`")  # fmt: skip
    ex.add_argument("--force", action="store_true", help="overwrite existing files")
    ex.set_defaults(run=run_export)


def run_export(args: argparse.Namespace) -> int:
    """Write the MJCF of ``--robot`` (with ``--set``) to ``--out`` or stdout, or a scene."""
    from twin.builder import build_mjcf  # lazy: the twin's deps stay off the bridge's path

    if args.scene is not None:
        if args.out is not None:
            raise InputError("argument", "--scene", "give --out or --scene, not both")
        return export_scene(args)
    out: Path | None = args.out
    if out is not None:
        if out.is_dir():
            raise InputError(str(out), "--out", "is a directory")
        if (out.exists() or out.is_symlink()) and not args.force:
            raise InputError(str(out), "--out", "exists (--force overwrites it)")
        if not out.absolute().parent.is_dir():
            raise InputError(str(out), "--out", "its directory does not exist")
        if not os.access(out.absolute().parent, os.W_OK | os.X_OK):  # before the build
            raise InputError(str(out), "--out", "its directory is not writable")
    xml = build_mjcf(config_from_args(args))
    try:
        import mujoco

        mujoco.MjModel.from_xml_string(xml)  # what MuJoCo refuses is not written
    except ValueError as exc:
        problem = " ".join(str(exc).split())
        raise InputError(str(args.robot), "robot", f"MuJoCo refuses the model: {problem}") from None
    if out is None:
        sys.stdout.write(xml + "\n")
        return 0
    tmp = out.with_name(f".{out.name}.tmp")
    try:
        tmp.write_text(xml + "\n", encoding="utf-8")
        os.replace(tmp, out)  # whole or not at all
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise InputError(str(out), "--out", f"cannot write ({exc.strerror})") from None
    print(f"wrote {out}")
    return 0


SCENE = """<mujoco model="{name} scene">
  <!-- MuJoCo's own view of the {name} twin: its fluid model and no gravity (the swimmer is
       trimmed neutrally buoyant); dynswim's per-face drag and the stroke run in `dynswim
       view`. Open with: python -m mujoco.viewer --mjcf=scene.xml -->
  <include file="{name}.xml"/>
  <statistic center="0 0 0" extent="2.5"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.3 0.45 1"/>
  </visual>
  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.25 0.5 0.7" rgb2="0.02 0.08 0.15"
             width="512" height="3072"/>
    <texture type="2d" name="floor" builtin="checker" mark="edge" rgb1="0.2 0.35 0.45"
             rgb2="0.15 0.25 0.35" markrgb="0.6 0.7 0.8" width="300" height="300"/>
    <material name="floor" texture="floor" texuniform="true" texrepeat="5 5"/>
  </asset>
  <worldbody>
    <light pos="0 0 6" dir="0 0 -1" directional="true" diffuse="0.5 0.5 0.5"/>
    <geom name="tank_floor" type="plane" size="0 0 0.05" pos="0 0 -3" material="floor"
          contype="0" conaffinity="0"/>
    <geom name="water" type="box" size="30 30 3" pos="0 0 0" rgba="0.2 0.45 0.75 0.12"
          contype="0" conaffinity="0" group="1"/>
  </worldbody>
</mujoco>
"""


def export_scene(args: argparse.Namespace) -> int:
    """``--scene DIR``: the robot (MuJoCo's fluid, no gravity, a camera tracking its centre of
    mass) and a scene that includes it."""
    import mujoco

    from twin.builder import build_mjcf

    config = config_from_args(args)
    name = config.robot.name
    out: Path = args.scene
    files = (out / f"{name}.xml", out / "scene.xml")
    if not args.force and any(f.exists() for f in files):
        raise InputError(str(out), "--scene", "holds an export already (--force overwrites)")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(str(out), "--scene", f"cannot create ({exc.strerror})") from None
    viewable = config.model_copy(
        update={"fluid": config.fluid.model_copy(update={"model": "mujoco"})}
    )
    spec = mujoco.MjSpec.from_string(build_mjcf(viewable))
    spec.option.gravity = [0.0, 0.0, 0.0]
    root = spec.body(config.robot.root.name)
    root.add_camera(name="track", mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM,
                    pos=[-0.5, -3.5, 1.5], xyaxes=[1, 0, 0, 0, 0.4, 1])  # fmt: skip
    spec.compile()  # it must load
    files[0].write_text(spec.to_xml(), encoding="utf-8")
    files[1].write_text(SCENE.format(name=name), encoding="utf-8")
    mujoco.MjModel.from_xml_path(str(files[1]))  # and the scene with it
    print(f"wrote {files[0]} and {files[1]}")
    return 0
