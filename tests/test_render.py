"""Headless rendering: an MP4 of an episode and a top-down PNG of the arena."""

import imageio.v2 as imageio
import numpy as np

from starter_kit import make_env
from starter_kit.render import record_episode, top_down_png

from helpers import FLAT


def test_video_and_top_down(tmp_path):
    env = make_env(FLAT, num_envs=1, seed=0)
    out = record_episode(env, lambda obs: np.zeros((1, 12)), tmp_path / "zero.mp4", seconds=0.5, fps=20)
    frames = list(imageio.get_reader(tmp_path / "zero.mp4").iter_data())
    assert out["frames"] == 10 and len(frames) == 10 and frames[0].shape == (360, 640, 3)
    assert frames[0].std() > 10  # a real picture, not a blank frame
    png = imageio.imread(top_down_png(env, tmp_path / "arena.png", width=300, height=300))
    assert png.shape == (300, 300, 3)
    centre = png[140:160, 140:160].astype(int)
    assert (centre[..., 0] - centre[..., 2]).max() > 80  # the red centre mark under the lantern
    assert not list(tmp_path.glob("*.partial*"))
