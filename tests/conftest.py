import pytest

import starter_kit  # noqa: F401  (registers gym ids, sets MUJOCO_GL)
from starter_kit import make_env

from helpers import FLAT


@pytest.fixture
def flat_env():
    return make_env(FLAT, num_envs=8, seed=0)
