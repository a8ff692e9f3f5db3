"""The single-world gymnasium face of the env, registered under each env id."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from starter_kit.core import VBotEnv
from starter_kit.observation import POLICY_DIM
from starter_kit.registry import make_env


class VBotGymEnv(gym.Env):
    """One VBot world. Observation: the official 54 numbers; action: 12 numbers in [-1, 1]."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, env_id: str, render_mode: str | None = None, reward_fn=None, **overrides: Any):
        self.core: VBotEnv = make_env(env_id, num_envs=1, seed=0, reward_fn=reward_fn, auto_reset=False, **overrides)
        self.env_id = env_id
        self.render_mode = render_mode
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (POLICY_DIM,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (12,), np.float32)
        self._renderer = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.core.seed(seed)
        self.core.reset_worlds(np.array([0]))
        return self.core.obs["policy"][0].copy(), {}

    def step(self, action):
        result = self.core.step(np.asarray(action, dtype=np.float64).reshape(1, 12))
        info = {"reward_terms": {k: float(v[0]) for k, v in result.reward_terms.items()},
                "events": {k: bool(v[0]) for k, v in result.state.task_events.items()},
                "fell": bool(result.state.fell[0]), "out_of_bounds": bool(result.state.out_of_bounds[0]),
                "distance": float(result.state.distance[0])}
        obs = np.nan_to_num(result.obs["policy"][0]).copy()
        return obs, float(result.reward[0]), bool(result.terminated[0]), bool(result.truncated[0]), info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        from starter_kit.render import TrackingRenderer

        if self._renderer is None:
            self._renderer = TrackingRenderer(self.core.model)
        model, data = self.core.world(0)
        return self._renderer.frame(model, data)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
