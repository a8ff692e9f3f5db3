"""The simulated MotrixArena S1 competition: the VBot, the arenas, the envs, the official scoring.

Importing this package registers every env id with gymnasium
(`gymnasium.make("vbot_navigation_section001")`). It knows nothing of training campaigns.
"""

from __future__ import annotations

import os

# Headless rendering unless the user chose a GL backend; must precede the first mujoco import.
os.environ.setdefault("MUJOCO_GL", "egl")

from starter_kit.threads import configure_process as _configure_process

_configure_process()  # thread pools sized to this process's cores, waiting passively: before torch loads

import gymnasium as _gym

from starter_kit import env_ids as _env_ids  # noqa: F401  (registers the env ids)
from starter_kit.config import EnvConfig
from starter_kit.registry import env_config, known_env_ids, make_env

for _env_id in known_env_ids():
    if _env_id not in _gym.registry:
        _gym.register(id=_env_id, entry_point="starter_kit.gym_env:VBotGymEnv", kwargs={"env_id": _env_id})

__all__ = ["EnvConfig", "env_config", "known_env_ids", "make_env"]
