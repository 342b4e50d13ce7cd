"""The twin's MJCF written out so MuJoCo's own viewer can open it (``dynswim twin export``):
the model alone, checked by MuJoCo before it is written, or a scene that includes it."""

from __future__ import annotations

import os
from pathlib import Path

from controller.config.schema import Config
from controller.errors import InputError
from controller.records.writer import cannot_write_in
from twin.builder import build_mjcf


def check_out(out: Path, force: bool) -> None:
    """InputError (key ``out``) unless the MJCF can be written at ``out``: not a
    directory, not an existing file (``force``: overwritten), its directory there."""
    if out.is_dir():
        raise InputError(str(out), "out", "is a directory")
    if (out.exists() or out.is_symlink()) and not force:
        raise InputError(str(out), "out", "exists (`force` overwrites it)")
    if not out.absolute().parent.is_dir():
        raise InputError(str(out), "out", "its directory does not exist")
    why = cannot_write_in(out.absolute().parent)  # before the build
    if why is not None:
        raise InputError(str(out), "out", f"its directory is not writable ({why})")


def model_xml(config: Config, robot: str) -> str:
    """The MJCF of ``config``, loaded by MuJoCo first: what it refuses is InputError naming
    ``robot`` (the config file), never written."""
    import mujoco

    xml = build_mjcf(config)
    try:
        mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:
        problem = " ".join(str(exc).split())
        raise InputError(robot, "robot", f"MuJoCo refuses the model: {problem}") from None
    return xml


def write_whole(text: str, out: Path, key: str = "out") -> None:
    """Write ``text`` to ``out`` whole or not at all (a temporary file renamed over it);
    InputError (named ``key``) when it cannot be written."""
    tmp = out.with_name(f".{out.name}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, out)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise InputError(str(out), key, f"cannot write ({exc.strerror})") from None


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


def export_scene(config: Config, out: Path, force: bool) -> tuple[Path, Path]:
    """Write ``out/<robot>.xml`` (MuJoCo's fluid, no gravity, a camera tracking the centre of
    mass) and ``out/scene.xml`` that includes it (``force``: over an earlier export); both
    loaded by MuJoCo. The two files."""
    import mujoco

    name = config.robot.name
    files = (out / f"{name}.xml", out / "scene.xml")
    if not force and any(f.exists() for f in files):
        raise InputError(str(out), "scene", "holds an export already (`force` overwrites)")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(str(out), "scene", f"cannot create ({exc.strerror})") from None
    why = cannot_write_in(out)
    if why is not None:
        raise InputError(str(out), "scene", f"not writable ({why})")
    viewable = config.model_copy(
        update={"fluid": config.fluid.model_copy(update={"model": "mujoco"})}
    )
    spec = mujoco.MjSpec.from_string(build_mjcf(viewable))
    spec.option.gravity = [0.0, 0.0, 0.0]
    root = spec.body(config.robot.root.name)
    root.add_camera(name="track", mode=mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM,
                    pos=[-0.5, -3.5, 1.5], xyaxes=[1, 0, 0, 0, 0.4, 1])  # fmt: skip
    spec.compile()  # it must load
    try:  # both whole, or neither
        write_whole(spec.to_xml(), files[0], "scene")
        write_whole(SCENE.format(name=name), files[1], "scene")
    except InputError:
        files[0].unlink(missing_ok=True)
        raise
    mujoco.MjModel.from_xml_path(str(files[1]))  # and the scene with it
    return files
