"""The rsl-rl-lib 5 face of the batched env: TensorDict observations, torch rewards and dones.

It implements rsl-rl's `VecEnv` interface by duck typing, so that rsl-rl stays imported by the
trainer only; `tests/test_vecenv.py` runs rsl-rl's own OnPolicyRunner on it.
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict

from starter_kit.core import EpisodeRecords, StepResult, VBotEnv

# TensorBoard tags of the episode metrics, defined here where they are written (the trainer's
# metrics module re-exports them beside its own)
TERM_PREFIX = "Episode_Reward/"  # + reward term: mean episode sum
EPISODE_PREFIX = "Episode/"  # + reached_<event>, fell, out_of_bounds, timed_out, diverged, final_distance
SUCCESS_RATE = EPISODE_PREFIX + "reached_centre"
FALL_RATE = EPISODE_PREFIX + "fell"
EPISODE_OUTCOMES = ("fell", "out_of_bounds", "timed_out", "diverged", "final_distance")  # EpisodeRecords fields


class RslVecEnv:
    """num_envs worlds of a VBotEnv seen as an rsl-rl VecEnv (device: cpu)."""

    def __init__(self, env: VBotEnv, device: str = "cpu"):
        self.env = env
        self.num_envs = env.num_envs
        self.num_actions = 12
        self.max_episode_length = env.max_episode_steps
        self.device = device
        self.cfg = env.cfg.model_dump(mode="json")
        self.last_result: StepResult | None = None

    @property
    def episode_length_buf(self) -> torch.Tensor:
        return torch.from_numpy(self.env.episode_step)

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:
        # rsl-rl's init_at_random_ep_len spreads the first time-outs over an episode length
        self.env.stagger(value.detach().cpu().numpy().astype(np.int64))

    def _obs(self) -> TensorDict:
        groups = {k: torch.from_numpy(v.copy()) for k, v in self.env.obs.items()}
        return TensorDict(groups, batch_size=[self.num_envs], device=self.device)

    def get_observations(self) -> TensorDict:
        return self._obs()

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        result = self.env.step(actions.detach().cpu().numpy().astype(np.float64))
        self.last_result = result
        dones = result.terminated | result.truncated
        extras = {
            "time_outs": torch.from_numpy(result.truncated.astype(np.float32)),
            "log": episode_log(result.episodes) if result.episodes is not None else {},
        }
        reward = torch.from_numpy(result.reward.astype(np.float32))
        return self._obs(), reward, torch.from_numpy(dones.astype(np.int64)), extras


def episode_log(ep: EpisodeRecords) -> dict[str, torch.Tensor]:
    """Per-episode metrics of the episodes that just ended, namespaced for TensorBoard."""
    t = lambda a: torch.as_tensor(np.asarray(a, dtype=np.float32))  # noqa: E731
    log = {TERM_PREFIX + k: t(v) for k, v in ep.term_sums.items()}
    for name, steps in ep.event_steps.items():
        log[f"{EPISODE_PREFIX}reached_{name}"] = t(steps >= 0)
    for name in EPISODE_OUTCOMES:
        log[EPISODE_PREFIX + name] = t(getattr(ep, name))
    return log
