"""Small helpers the env tests share (conftest.py holds only fixtures: pytest imports it, tests do not)."""

import numpy as np

FLAT = "vbot_navigation_section001"


def zeros(env):
    return np.zeros((env.num_envs, 12))
