"""Headless rendering: a robot-following camera to MP4 and top-down PNGs of an arena."""

from __future__ import annotations

from pathlib import Path
import contextlib
from typing import Callable, Iterator

import imageio.v2 as imageio
import mujoco
import numpy as np
from PIL import Image, ImageDraw, ImageFont

from starter_kit.core import VBotEnv

Policy = Callable[[dict[str, np.ndarray]], np.ndarray]  # observation groups → (N, 12) actions


def scene_option() -> mujoco.MjvOption:
    """Show terrain (0), visuals (1), bridge (2), balls (4) and rails (5); hide the robot's
    collision boxes (3), which its visual geoms already draw."""
    opt = mujoco.MjvOption()
    opt.geomgroup[:] = [1, 1, 1, 0, 1, 1]
    return opt


class TrackingRenderer:
    """Renders one world with a camera that follows the robot's base."""

    def __init__(self, model: mujoco.MjModel, width: int = 640, height: int = 360,
                 distance: float = 2.2, elevation: float = -18.0, azimuth: float = 135.0):
        self.renderer = mujoco.Renderer(model, height, width)
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.camera.distance, self.camera.elevation, self.camera.azimuth = distance, elevation, azimuth

    def frame(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        self.camera.lookat[:] = data.qpos[:3]
        self.renderer.update_scene(data, self.camera, scene_option())
        return self.renderer.render()

    def close(self) -> None:
        self.renderer.close()


Caption = Callable[[float], str]  # seconds since the clip began → overlay text
OnStep = Callable[[float, object], None]  # (seconds since the clip began, the step's result)


@contextlib.contextmanager
def video_file(path: str | Path, fps: int) -> Iterator:
    """An MP4 writer whose file takes its final name only when the block completes: a half-written
    video never does."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".partial" + path.suffix)
    try:
        with imageio.get_writer(tmp, fps=fps, codec="libx264", quality=7, macro_block_size=8) as writer:
            yield writer
        tmp.replace(path)
    finally:
        tmp.unlink(missing_ok=True)


def with_caption(frame: np.ndarray, text: str) -> np.ndarray:
    """The frame with `text` on a dark band across its top (one line per text line)."""
    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    font = ImageFont.load_default(size=max(12, frame.shape[0] // 24))
    lines = text.splitlines() or [""]
    line_h = font.size + 4
    draw.rectangle([0, 0, frame.shape[1], 6 + line_h * len(lines)], fill=(20, 20, 20))
    for i, line in enumerate(lines):
        draw.text((8, 4 + i * line_h), line, fill=(255, 255, 255), font=font)
    return np.asarray(image)


def follow_world(env: VBotEnv, policy: Policy, writer, seconds: float, fps: int = 50, world: int = 0,
                 caption: Caption | None = None, on_step: OnStep | None = None,
                 until_episode_end: bool = False) -> dict:
    """Step env with policy for `seconds` (or until world `world`'s episode ends), appending its
    frames, captioned, to an open writer; `on_step` sees every step's result (a caption only the
    filmed ones). Return a summary of what world `world` did."""
    every = max(1, round(1.0 / (fps * env.dt)))
    renderer = TrackingRenderer(env.model)
    obs = env.obs
    frames, events, distance = 0, [], []
    try:
        for k in range(int(round(seconds / env.dt))):
            result = env.step(policy(obs))
            obs = result.obs
            t = round((k + 1) * env.dt, 2)
            if on_step is not None:
                on_step(t, result)
            distance.append(float(result.state.distance[world]))
            for name, hit in result.state.task_events.items():
                if hit[world]:
                    events.append((t, name))
            if result.state.fell[world] or result.state.out_of_bounds[world]:
                events.append((t, "fell" if result.state.fell[world] else "out_of_bounds"))
            ended = result.episodes is not None and world in result.episodes.env_ids
            if k % every == 0:
                model, data = env.world(world)
                frame = renderer.frame(model, data)
                writer.append_data(frame if caption is None else with_caption(frame, caption(t)))
                frames += 1
            if ended and until_episode_end:
                return {"frames": frames, "events": events, "final_distance": distance[-1], "ended": "episode"}
    finally:
        renderer.close()
    return {"frames": frames, "events": events, "final_distance": distance[-1] if distance else None, "ended": "time"}


def record_episode(env: VBotEnv, policy: Policy, path: str | Path, seconds: float = 10.0,
                   fps: int = 50, world: int = 0, caption: Caption | None = None) -> dict:
    """Step env with policy for `seconds`, write world `world` to an MP4; return a summary."""
    with video_file(path, fps) as writer:
        summary = follow_world(env, policy, writer, seconds, fps, world, caption)
    return {"path": str(path), **summary}


def top_down_png(env: VBotEnv, path: str | Path, width: int = 900, height: int = 900,
                 extent: tuple[float, float, float, float] | None = None) -> Path:
    """An orthographic top-down picture of the arena (default: its whole extent) with the robot.

    A long extent (the course) is laid out with y running left to right.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    xmin, xmax, ymin, ymax = extent or env.arena.extent()
    model, data = env.world(0)
    lengthwise = (ymax - ymin) > (xmax - xmin)
    across, along = (xmax - xmin), (ymax - ymin)
    horizontal, vertical = (along, across) if lengthwise else (across, along)
    model.vis.global_.fovy = 1.04 * max(vertical, horizontal * height / width)  # orthographic: metres
    renderer = mujoco.Renderer(model, height, width)
    try:
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.orthographic = 1
        cam.lookat[:] = [(xmin + xmax) / 2, (ymin + ymax) / 2, 0.0]
        cam.elevation, cam.azimuth = -90.0, (180.0 if lengthwise else 90.0)  # lengthwise: +y to the right
        cam.distance = 60.0
        renderer.update_scene(data, cam, scene_option())
        imageio.imwrite(path, renderer.render())
    finally:
        renderer.close()
    return path


def flythrough(env: VBotEnv, path: str | Path, seconds: float = 12.0, fps: int = 30, width: int = 960,
               height: int = 544) -> Path:
    """An MP4 of a camera gliding along the arena's length (the course: start to finish), with the
    physics running so balls roll."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    xmin, xmax, ymin, ymax = env.arena.extent()
    renderer = mujoco.Renderer(env.model, height, width)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.distance, cam.elevation, cam.azimuth = 9.0, -30.0, 45.0
    frames = int(seconds * fps)
    steps_per_frame = max(1, round(1.0 / (fps * env.dt)))
    tmp = path.with_name(path.stem + ".partial" + path.suffix)
    zero = np.zeros((env.num_envs, 12))
    try:
        with imageio.get_writer(tmp, fps=fps, codec="libx264", quality=7, macro_block_size=8) as writer:
            for f in range(frames):
                for _ in range(steps_per_frame):
                    env.step(zero)
                y = ymin + (ymax - ymin) * f / max(frames - 1, 1)
                model, data = env.world(0)
                ground = env.arena.surface_height(np.array([[0.0, y]]))[0]
                cam.lookat[:] = [(xmin + xmax) / 2, y, ground if np.isfinite(ground) else 0.0]
                renderer.update_scene(data, cam, scene_option())
                writer.append_data(renderer.render())
        tmp.replace(path)
    finally:
        renderer.close()
        tmp.unlink(missing_ok=True)
    return path
