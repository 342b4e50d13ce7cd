"""A run's video: MuJoCo's offscreen ``Renderer`` replays the run directory frame by frame,
with the mean fluid force on each body as a green arrow (the paper's Fig. 6), the flow field
as faint arrows where the fluid is not still, the centre-of-mass trail and any steering
target; encoded as H.264 (yuv420p, plays in a browser) with imageio-ffmpeg.

MuJoCo picks its OpenGL backend when ``mujoco`` is first imported, from ``MUJOCO_GL``:
headless machines need ``MUJOCO_GL=egl`` set before that (the ``render`` verb does so).
imageio-ffmpeg, Pillow and rich (the ``video`` extra) are imported only when a video is made.
"""

from __future__ import annotations

import itertools
import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import mujoco
import numpy as np
from numpy.typing import NDArray

from controller.interfaces import F64
from twin.builder import build_mjcf
from twin.flow import FlowField, make_flow
from twin.mjlog import keep_warnings_in_memory
from twin.replay import Poser, Replay

Camera = Literal["follow", "side", "top"]
CAMERAS: tuple[Camera, ...] = ("follow", "side", "top")
FORCE_RGBA = np.array([0.1, 0.95, 0.1, 1.0], dtype=np.float32)  # the paper's green vectors
FLOW_RGBA = np.array([0.55, 0.8, 1.0, 0.35], dtype=np.float32)
TRAIL_RGBA = np.array([1.0, 1.0, 1.0, 0.6], dtype=np.float32)
TARGET_RGBA = np.array([1.0, 0.2, 0.15, 0.9], dtype=np.float32)
WAYPOINT_RGBA = np.array([1.0, 0.85, 0.1, 0.6], dtype=np.float32)
FORCE_ARROW_M = 0.8  # m: at most this long for a typical frame's largest force
ARROW_WIDTH_M = 0.025  # m
MIN_ARROW_M = 0.005  # m: shorter arrows are not drawn
TRAIL_SEGMENTS = 300  # the centre-of-mass trail is drawn with at most this many pieces
TRAIL_RADIUS_M = 0.006  # m
FOLLOW_DISTANCE = 1.5  # the follow camera's distance, in model extents
FLOOR_BELOW_M = 1.5  # m below the lowest centre of mass: a reference plane, not physics


def nice_ceil(x: float) -> float:
    """The smallest of 1, 2, 5 x 10^k that is >= ``x`` (> 0): a round scale."""
    if not (math.isfinite(x) and x > 0):
        return 1.0
    base = 10.0 ** math.floor(math.log10(x))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * base >= x * (1 - 1e-12):
            return m * base
    return 10.0 * base


def render_model(replay: Replay, width: int, height: int) -> mujoco.MjModel:
    """The twin's model of the run's robot with a reference floor, a water-coloured sky and
    an offscreen buffer of the video's size. World geoms only: the bodies and joints are
    the twin's, so a logged pose means the same here."""
    root = ET.fromstring(build_mjcf(replay.config))
    glob = root.find("visual/global")
    assert glob is not None
    glob.set("offwidth", str(width))
    glob.set("offheight", str(height))
    visual = root.find("visual")
    assert visual is not None
    ET.SubElement(visual, "headlight", ambient=".35 .35 .35", diffuse=".5 .5 .5")
    ET.SubElement(visual, "rgba", haze=".05 .15 .25 1")  # the horizon: water, not white
    asset = ET.Element("asset")
    root.insert(list(root).index(root.find("worldbody")), asset)  # type: ignore[arg-type]
    ET.SubElement(asset, "texture", type="skybox", builtin="gradient", rgb1=".25 .5 .7",
                  rgb2=".02 .08 .18", width="256", height="256")  # fmt: skip
    ET.SubElement(asset, "texture", name="floor", type="2d", builtin="checker",
                  rgb1=".2 .35 .45", rgb2=".15 .28 .36", width="256", height="256")  # fmt: skip
    ET.SubElement(asset, "material", name="floor", texture="floor", texrepeat="1 1",
                  texuniform="true", reflectance="0")  # fmt: skip
    world = root.find("worldbody")
    assert world is not None
    z = float(np.min(replay.com_path[:, 2])) - FLOOR_BELOW_M
    ET.SubElement(world, "geom", name="floor", type="plane", size="0 0 1", pos=f"0 0 {z:.6g}",
                  material="floor", rgba="1 1 1 1")  # fmt: skip
    keep_warnings_in_memory()  # no MUJOCO_LOG.TXT in the working directory
    return mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))


@dataclass(frozen=True)
class Scales:
    """How long the arrows are: ``newton_per_m`` of fluid force, ``mps_per_m`` of flow."""

    newton_per_m: float
    mps_per_m: float


@dataclass(frozen=True)
class FlowGrid:
    """Where the faint flow arrows stand: a world grid of ``spacing`` (m)."""

    spacing: float
    half_extent: F64  # m, around the view's centre (x, y, z)


class Overlay:
    """Geoms added to the scene after ``update_scene``: arrows, trail, targets."""

    def __init__(self, scene: mujoco.MjvScene) -> None:
        self.scene = scene

    def _geom(self, kind: int, rgba: NDArray[np.float32]) -> Any:
        s = self.scene
        if s.ngeom >= s.maxgeom:
            return None
        g = s.geoms[s.ngeom]
        mujoco.mjv_initGeom(g, kind, np.zeros(3), np.zeros(3), np.eye(3).ravel(), rgba)
        s.ngeom += 1
        return g

    def arrow(self, start: F64, vec: F64, rgba: NDArray[np.float32], width: float) -> None:
        """An arrow from ``start`` along ``vec`` (m), at most ``width`` thick (short arrows are
        thinner, so their heads do not hide their length); too short ones are skipped."""
        length = float(np.linalg.norm(vec))
        if length < MIN_ARROW_M:
            return
        g = self._geom(mujoco.mjtGeom.mjGEOM_ARROW, rgba)
        if g is not None:
            thick = min(width, 0.12 * length)
            mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_ARROW, thick, start, start + vec)
            g.emission = 0.6 if rgba[3] >= 1 else 0.2

    def tube(self, a: F64, b: F64, rgba: NDArray[np.float32], radius: float) -> None:
        """A thin capsule from ``a`` to ``b`` (m); GL lines drop pixels in software GL."""
        g = self._geom(mujoco.mjtGeom.mjGEOM_CAPSULE, rgba)
        if g is not None:
            mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_CAPSULE, radius, a, b)

    def sphere(self, center: F64, radius: float, rgba: NDArray[np.float32]) -> None:
        """A sphere at ``center`` (m)."""
        g = self._geom(mujoco.mjtGeom.mjGEOM_SPHERE, rgba)
        if g is not None:
            g.size[:] = radius
            g.pos[:] = center


class VideoRenderer:
    """Renders the frames of a :class:`Replay` (RGB uint8, height x width x 3).

    ``forces``/``flow`` switch the fluid force arrows and the flow arrows; both are on in a
    video.
    """

    def __init__(
        self,
        replay: Replay,
        width: int,
        height: int,
        camera: Camera = "follow",
        forces: bool = True,
        flow: bool = True,
    ) -> None:
        self.replay = replay
        self.width, self.height = width, height
        self.camera_kind = camera
        self.model = render_model(replay, width, height)
        self.poser = Poser(self.model, replay.config)
        self.renderer = mujoco.Renderer(self.model, height, width)
        # shadows take half of a software-rendered frame's time and show little here
        self.renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        self.option = mujoco.MjvOption()
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.show_forces = forces and replay.forces is not None
        field = make_flow(replay.config.fluid.flow, str(replay.run_dir / "config.yaml"))
        self.flow: FlowField | None = None if (field.still or not flow) else field
        self._body_geoms = np.array(
            [self.model.geom(b.name).id for b in replay.config.robot.bodies], dtype=np.int64
        )
        self.extent = float(self.model.stat.extent)
        self.grid = self._flow_grid()
        self.scales = self._scales()
        self._fixed_view = self._fit_path() if camera != "follow" else None
        # markers (arrow widths, trail, targets) grow with a fixed camera's distance, so they
        # stay as many pixels wide as under the follow camera
        follow_distance = FOLLOW_DISTANCE * self.extent
        self.marker = 1.0 if self._fixed_view is None else self._fixed_view[1] / follow_distance

    def close(self) -> None:
        """Free the GL context."""
        self.renderer.close()

    def _flow_grid(self) -> FlowGrid:
        if self.camera_kind == "follow":
            return FlowGrid(0.5, np.array([2.0, 1.5, 0.5]))
        lo, hi = self._extent()
        half = (hi - lo) / 2 + 0.75 * self.extent
        spacing = float(max(0.5, round(2 * float(np.max(half[:2])) / 12, 1)))
        return FlowGrid(spacing, np.array([half[0], half[1], min(half[2], spacing)]))

    def _grid_points(self, center: F64) -> F64:
        s, h = self.grid.spacing, self.grid.half_extent
        axes = [np.arange(math.ceil((c - e) / s), math.floor((c + e) / s) + 1) * s
                for c, e in zip(center, h, strict=True)]  # fmt: skip
        mesh = np.meshgrid(*axes, indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=1)

    def _scales(self) -> Scales:
        newton = 1.0
        forces = self.replay.forces
        if forces is not None:
            typical = float(np.median(np.linalg.norm(forces, axis=2).max(axis=1)))
            newton = nice_ceil(typical / FORCE_ARROW_M)
        mps = 1.0
        if self.flow is not None:
            pts = self._grid_points(self.replay.com[0])
            speeds = np.concatenate([np.linalg.norm(self.flow.velocity(pts, float(t)), axis=1)
                for t in self.replay.t[:: max(1, self.replay.frames // 10)]])  # fmt: skip
            mps = nice_ceil(float(np.percentile(speeds, 90)) / (0.8 * self.grid.spacing))
        return Scales(newton, mps)

    def _extent(self) -> tuple[F64, F64]:
        """Corners (m) of the box holding the centre-of-mass path and every target."""
        target = self.replay.target
        pts = np.concatenate([self.replay.com_path, target[np.isfinite(target).all(axis=1)]])
        return pts.min(axis=0), pts.max(axis=0)

    def _fit_path(self) -> tuple[F64, float]:
        """Look-at point and distance (m) that frame the whole run for a fixed camera."""
        lo, hi = self._extent()
        center = (lo + hi) / 2
        size = hi - lo + self.extent
        half_v = math.radians(self.model.vis.global_.fovy) / 2
        half_h = math.atan(math.tan(half_v) * self.width / self.height)
        if self.camera_kind == "side":  # looking along +y: x across, z up
            across, up = size[0], size[2]
        else:  # top: x across, y up
            across, up = size[0], size[1]
        dist = max(across / 2 / math.tan(half_h), up / 2 / math.tan(half_v)) * 1.1
        return center, dist

    def _place_camera(self, com: F64) -> F64:
        """Set the camera for a frame; returns the centre of the view (m)."""
        cam = self.camera
        if self._fixed_view is None:  # follow: behind and beside, a little above
            cam.lookat[:] = com
            cam.distance = FOLLOW_DISTANCE * self.extent
            cam.azimuth, cam.elevation = 65.0, -20.0
            return com
        center, dist = self._fixed_view
        cam.lookat[:] = center
        cam.distance = dist
        cam.azimuth, cam.elevation = (90.0, -8.0) if self.camera_kind == "side" else (90.0, -89.9)
        return center

    def frame(self, k: int) -> NDArray[np.uint8]:
        """Render frame ``k`` as an RGB image with the legend drawn on."""
        r = self.replay
        self.poser.set(r.com[k], r.quat[k], r.q[k])
        center = self._place_camera(r.com[k])
        self.renderer.update_scene(self.poser.data, camera=self.camera, scene_option=self.option)
        overlay = Overlay(self.renderer.scene)
        self._draw_trail(overlay, k)
        self._draw_targets(overlay, k)
        if self.flow is not None:
            pts = self._grid_points(center)
            u = self.flow.velocity(pts, float(r.t[k]))
            for p, v in zip(pts, u, strict=True):
                overlay.arrow(
                    p, v / self.scales.mps_per_m, FLOW_RGBA, 0.5 * ARROW_WIDTH_M * self.marker
                )
        if self.show_forces and r.forces is not None:
            starts = self.poser.data.geom_xpos[self._body_geoms]
            for p, f in zip(starts, r.forces[k], strict=True):
                overlay.arrow(
                    p, f / self.scales.newton_per_m, FORCE_RGBA, ARROW_WIDTH_M * self.marker
                )
        image = self.renderer.render()
        return self._legend(image, k)

    def _draw_trail(self, overlay: Overlay, k: int) -> None:
        path = self.replay.com_path
        upto = min(len(path), round(self.replay.t[k] / self._tick()) + 1)
        if upto < 2:
            return
        idx = np.unique(np.linspace(0, upto - 1, min(upto, TRAIL_SEGMENTS + 1)).astype(int))
        for a, b in itertools.pairwise(idx):
            overlay.tube(path[a], path[b], TRAIL_RGBA, TRAIL_RADIUS_M * self.marker)

    def _tick(self) -> float:
        r = self.replay
        ticks = len(r.com_path)
        return float(r.t[-1] / max(1, ticks - 1)) if r.frames > 1 and ticks > 1 else 1.0

    def _draw_targets(self, overlay: Overlay, k: int) -> None:
        targets = self.replay.target
        seen = targets[np.isfinite(targets).all(axis=1)]
        if len(seen) == 0:
            return
        for p in np.unique(np.round(seen, 3), axis=0):
            overlay.sphere(p, 0.06 * self.marker, WAYPOINT_RGBA)
        if np.isfinite(targets[k]).all():
            overlay.sphere(targets[k], 0.1 * self.marker, TARGET_RGBA)

    def _legend(self, image: NDArray[np.uint8], k: int) -> NDArray[np.uint8]:
        from PIL import Image, ImageDraw, ImageFont

        r = self.replay
        pil = Image.fromarray(image)
        draw = ImageDraw.Draw(pil, "RGBA")
        size = max(9, self.height // 28)
        font = ImageFont.load_default(size)
        top = f"t {r.t[k]:6.2f} s  {r.state_name(k)}"
        lines = []
        if self.show_forces:
            lines.append((f"fluid force: 1 m = {self.scales.newton_per_m:g} N", FORCE_RGBA))
        if self.flow is not None:
            lines.append((f"flow: 1 m = {self.scales.mps_per_m:g} m/s", FLOW_RGBA))
        pad = max(2, size // 3)
        draw.text((pad, pad), top, font=font, fill=(255, 255, 255, 255))
        y = self.height - pad - len(lines) * (size + pad)
        for text, rgba in lines:
            box = draw.textbbox((pad, y), text, font=font)
            draw.rectangle((box[0] - 2, box[1] - 2, box[2] + 2, box[3] + 2), fill=(0, 0, 0, 140))
            colour = (*(int(255 * c) for c in rgba[:3]), 255)
            draw.text((pad, y), text, font=font, fill=colour)
            y += size + pad
        return np.asarray(pil, dtype=np.uint8)

    def frames(self) -> Iterator[NDArray[np.uint8]]:
        """Every frame of the run in order."""
        for k in range(self.replay.frames):
            yield self.frame(k)


def write_video(
    replay: Replay, out: Path, width: int, height: int, camera: Camera, progress: bool = True
) -> int:
    """Render every frame of ``replay`` and encode ``out`` (H.264, yuv420p, the run's fps);
    the file appears only when complete. Returns the number of frames."""
    import imageio_ffmpeg
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    tmp = out.with_name(f".{out.name}.part")
    video = VideoRenderer(replay, width, height, camera)
    writer = imageio_ffmpeg.write_frames(
        str(tmp), (width, height), fps=replay.fps, codec="libx264", pix_fmt_out="yuv420p",
        quality=6, macro_block_size=2, output_params=["-f", "mp4", "-movflags", "+faststart"],
    )  # fmt: skip
    columns = ("[progress.description]{task.description}", BarColumn(), MofNCompleteColumn(),
               TimeRemainingColumn())  # fmt: skip
    try:
        writer.send(None)
        with Progress(*columns, console=Console(stderr=True), disable=not progress) as bar:
            task = bar.add_task(f"rendering {out.name}", total=replay.frames)
            for image in video.frames():
                writer.send(np.ascontiguousarray(image))
                bar.advance(task)
        writer.close()
        os.replace(tmp, out)
    finally:
        video.close()
        writer.close()
        tmp.unlink(missing_ok=True)
    return replay.frames


def write_still(
    replay: Replay, out: Path, width: int, height: int, camera: Camera, t: float
) -> float:
    """Write the frame nearest run time ``t`` (s) as a PNG; returns that frame's time (s)."""
    from PIL import Image

    k = int(np.argmin(np.abs(replay.t - t)))
    video = VideoRenderer(replay, width, height, camera)
    try:
        Image.fromarray(video.frame(k)).save(out, optimize=True)
    finally:
        video.close()
    return float(replay.t[k])
