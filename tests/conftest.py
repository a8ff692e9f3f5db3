import numpy as np
import pytest

import starter_kit  # noqa: F401  (registers gym ids, sets MUJOCO_GL)
from starter_kit import make_env

FLAT = "vbot_navigation_section001"


@pytest.fixture
def flat_env():
    return make_env(FLAT, num_envs=8, seed=0)


def zeros(env):
    return np.zeros((env.num_envs, 12))
