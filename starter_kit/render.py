"""Headless rendering: a robot-following camera to MP4 and top-down PNGs of an arena."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import imageio.v2 as imageio
import mujoco
import numpy as np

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


def record_episode(env: VBotEnv, policy: Policy, path: str | Path, seconds: float = 10.0,
                   fps: int = 50, world: int = 0) -> dict:
    """Step env with policy for `seconds`, write world `world` to an MP4; return a summary."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    every = max(1, round(1.0 / (fps * env.dt)))
    renderer = TrackingRenderer(env.model)
    obs = env.obs
    frames, events, distance = [], [], []
    tmp = path.with_name(path.stem + ".partial" + path.suffix)
    try:
        with imageio.get_writer(tmp, fps=fps, codec="libx264", quality=7, macro_block_size=8) as writer:
            for k in range(int(round(seconds / env.dt))):
                result = env.step(policy(obs))
                obs = result.obs
                distance.append(float(result.state.distance[world]))
                for name, hit in result.state.task_events.items():
                    if hit[world]:
                        events.append((round((k + 1) * env.dt, 2), name))
                if result.state.fell[world] or result.state.out_of_bounds[world]:
                    events.append((round((k + 1) * env.dt, 2), "fell" if result.state.fell[world] else "out_of_bounds"))
                if k % every == 0:
                    model, data = env.world(world)
                    writer.append_data(renderer.frame(model, data))
                    frames.append(k)
        tmp.replace(path)  # a half-written video never takes the final name
    finally:
        renderer.close()
        tmp.unlink(missing_ok=True)
    return {"path": str(path), "frames": len(frames), "events": events, "final_distance": distance[-1]}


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
