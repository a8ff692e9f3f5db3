"""The two faces over the core: gymnasium (single world) and rsl-rl-lib 5 VecEnv (batched)."""

import gymnasium as gym
import numpy as np
import torch
from gymnasium.utils.env_checker import check_env

from starter_kit import make_env
from starter_kit.vecenv import RslVecEnv

from helpers import FLAT


def test_gymnasium_make_and_check_env():
    env = gym.make(FLAT)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=7)
    assert obs.shape == (54,) and obs.dtype == np.float32
    obs2, _ = env.reset(seed=7)
    np.testing.assert_array_equal(obs, obs2)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert isinstance(reward, float) and not terminated and not truncated
    assert "progress" in info["reward_terms"] and info["distance"] > 9


def test_gymnasium_time_limit_truncates():
    env = gym.make(FLAT, termination={"episode_seconds": 0.03})
    env.reset(seed=0)
    flags = [env.step(np.zeros(12, np.float32))[3] for _ in range(3)]
    assert flags == [False, False, True]


def test_rsl_vecenv_contract():
    venv = RslVecEnv(make_env(FLAT, num_envs=4, seed=0, termination={"episode_seconds": 0.02}))
    obs = venv.get_observations()
    assert set(obs.keys()) == {"policy", "critic"} and obs["policy"].shape == (4, 54)
    obs, rew, dones, extras = venv.step(torch.zeros(4, 12))
    assert rew.dtype == torch.float32 and rew.shape == (4,) and not dones.any()
    obs, rew, dones, extras = venv.step(torch.zeros(4, 12))
    assert dones.all() and extras["time_outs"].all()
    assert extras["log"]["Episode/timed_out"].tolist() == [1.0] * 4
    assert "Episode_Reward/progress" in extras["log"]
    venv.episode_length_buf = torch.tensor([3, 1, 4, 1])
    assert venv.env.episode_step.tolist() == [3, 1, 4, 1]


def test_rsl_rl_runner_trains_on_the_adapter(tmp_path):
    from rsl_rl.runners import OnPolicyRunner

    venv = RslVecEnv(make_env(FLAT, num_envs=8, seed=0))
    cfg = {
        "num_steps_per_env": 4, "save_interval": 100, "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 1, "num_mini_batches": 2, "learning_rate": 1e-3},
        "actor": {"class_name": "MLPModel", "hidden_dims": [32], "activation": "elu", "obs_normalization": True,
                  "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 1.0}},
        "critic": {"class_name": "MLPModel", "hidden_dims": [32], "activation": "elu", "obs_normalization": True},
    }
    runner = OnPolicyRunner(venv, cfg, log_dir=None, device="cpu")
    before = [p.detach().clone() for p in runner.alg.actor.parameters()]
    runner.learn(num_learning_iterations=2)
    after = list(runner.alg.actor.parameters())
    assert any(not torch.equal(a, b) for a, b in zip(after, before))
    assert runner.alg.actor.obs_dim == 54 and runner.alg.critic.obs_dim == 58
