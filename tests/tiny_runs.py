"""A tiny training config shared by the trainer, evaluation and lineage tests (seconds, not minutes)."""

from starter_kit_schedule.trainer.config import PPOConfig, TrainConfig

TINY_PPO = PPOConfig(num_steps_per_env=8, num_learning_epochs=1, num_mini_batches=2,
                     actor_hidden_dims=(32, 32), critic_hidden_dims=(32, 32))
TINY_ENVS = 8


def tiny(tmp_path, name="run", iterations=2, **kw):
    """`iterations` PPO iterations of TINY_ENVS worlds, saving every iteration, in run folder tmp_path/name."""
    ppo, envs = kw.pop("ppo", TINY_PPO), kw.pop("num_envs", TINY_ENVS)
    return TrainConfig(num_envs=envs, total_steps=envs * ppo.num_steps_per_env * iterations, ppo=ppo,
                       run_dir=tmp_path / name, save_every=kw.pop("save_every", 1), callback_every=1,
                       torch_threads=1, **kw)
