"""Training configuration: frozen pydantic models that forbid unknown keys.

PPO defaults are the competition kit's (actor/critic 256-128-64, 24 steps per env, 8 epochs,
4 mini-batches, γ 0.99, λ 0.95, LR 3e-4 with KL target 0.008, clip 0.2, value-loss coefficient 2.0,
grad-norm clip 1.0, no entropy bonus); change one only on a measured gain.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, PositiveInt, field_validator, model_validator

from starter_kit.validation import FrozenFinite

MAX_TRAIN_SEED = 2**31 - 1  # evaluation seeds live above this, so they are never trained on
# A resume refuses a checkpoint whose config hash is not its run's, so a config that did not change
# must keep its hash. CONFIG_SCHEMA numbers the keys the hash covers (tests/test_distill.py writes
# them out): a key added later stays out of the hash while unset (LATER_UNSET), or the version goes
# up, which changes every hash on purpose. Defaults may change: a stored config carries its values.
CONFIG_SCHEMA = 1
UNHASHED = frozenset({"run_dir", "deadline_s", "stop_at_steps"})  # where and how long, not what is trained
LATER_UNSET = {"distill": None}  # added after schema 1: hashed once set
WARM_START_LATER_UNSET = {"critic_warmup_iterations": 0, "noise_std": None,  # warm_start's, likewise
                          "symmetrize": False, "refit_normalizer_steps": 0, "keep_levels": False}
# rsl-rl's resolve_nn_activation names (checked against it in tests): a misspelt one used to pass
# validation and fail in the worker, or in eval, long after the config was accepted
ACTIVATIONS = ("elu", "selu", "relu", "crelu", "lrelu", "tanh", "sigmoid", "softplus", "gelu", "swish", "mish",
               "identity")


def check_activation(name: str) -> str:
    if name.lower() not in ACTIVATIONS:
        raise ValueError(f"unknown activation {name!r}; known: {', '.join(ACTIVATIONS)}")
    return name


class PPOConfig(FrozenFinite):
    num_steps_per_env: int = Field(24, ge=1)
    num_learning_epochs: int = Field(8, ge=1)
    num_mini_batches: int = Field(4, ge=1)
    gamma: float = Field(0.99, gt=0, le=1)
    lam: float = Field(0.95, gt=0, le=1)
    learning_rate: float = Field(3e-4, gt=0)
    schedule: Literal["adaptive", "fixed"] = "adaptive"
    desired_kl: float = Field(0.008, gt=0)
    clip_param: float = Field(0.2, gt=0)
    value_loss_coef: float = Field(2.0, ge=0)
    entropy_coef: float = Field(0.0, ge=0)
    max_grad_norm: float = Field(1.0, gt=0)
    actor_hidden_dims: tuple[PositiveInt, ...] = (256, 128, 64)
    critic_hidden_dims: tuple[PositiveInt, ...] = (256, 128, 64)
    activation: str = "elu"
    init_noise_std: float = Field(1.0, gt=0)
    min_noise_std: float = Field(1e-6, gt=0, description="floor of the action noise (rsl-rl's std_range); a few "
                                 "collapsed dimensions otherwise drive the adaptive LR to its minimum")
    obs_normalization: bool = True
    symmetry_augmentation: bool = Field(False, description="train on every mini-batch and its left-right mirror "
                                        "(rsl-rl's Symmetry extension; starter_kit.symmetry has the maps)")

    @field_validator("activation")
    @classmethod
    def _known_activation(cls, name: str) -> str:
        return check_activation(name)


class WarmStart(FrozenFinite):
    """Start a new stage or trial from a checkpoint: actor, critic and normaliser only.

    The optimizer is fresh and the learning rate is the one given. The schedule defaults to
    "fixed": under rsl-rl's adaptive schedule a lowered LR is undone within a few updates.
    """

    checkpoint: Path
    learning_rate: float = Field(gt=0)
    schedule: Literal["adaptive", "fixed"] = "fixed"
    freeze_normalizer: bool = False
    critic_warmup_iterations: int = Field(0, ge=0, description="iterations that train only the critic (actor "
                                          "frozen, LR fixed) so that a changed reward's value is learnt before "
                                          "the actor follows its advantages")
    noise_std: float | None = Field(None, gt=0, description="reset the actor's action std (exploration) to this; "
                                    "None: keep the checkpoint's")
    symmetrize: bool = Field(False, description="start from the checkpoint's exact left-right symmetric copy "
                             "(networks twice as wide: the run's hidden dims must be)")
    refit_normalizer_steps: int = Field(0, ge=0, description="re-base the observation normalisers on this run's "
                                        "env: the statistics of this many control steps of the warm-started "
                                        "policy here, folded into the first layers so the networks compute the "
                                        "same function (a flat-ground walker's height-scan spread, 0.03 m, made "
                                        "0.1-0.28 m bumps reach its network as 3-9 standard deviations); 0: keep")
    keep_levels: bool = Field(False, description="start each world on the terrain level the checkpoint's run had "
                              "it on (same level count; another world count draws from its distribution), "
                              "not on levels 0..start_max_level: a continuation goes on where the levels were")


class Distill(FrozenFinite):
    """Train a fresh actor and critic (the run's own network sizes) to copy a teacher checkpoint:
    behaviour cloning with DAgger. The teacher drives a share of the worlds that falls from 1 to 0
    over `teacher_iterations`, the student the rest; every visited state is labelled with the
    teacher's deterministic action and its value. No reward is optimised: PPO's update is not run,
    and the LR is ppo.learning_rate, fixed."""

    teacher: Path
    teacher_iterations: int = Field(30, ge=0, description="iterations over which the teacher's share of the "
                                    "worlds falls from 1 to 0")
    epochs: int = Field(4, ge=1, description="passes over each iteration's states (ppo.num_mini_batches each)")


class TrainConfig(FrozenFinite):
    env_id: str = "vbot_navigation_section001"
    env_overrides: dict[str, Any] = Field(default_factory=dict, description="nested EnvConfig overrides")
    reward: str = Field("flat_nav_v3", description="reward-library variant name")
    reward_weights: dict[str, float] = Field(default_factory=dict, description="term → weight, over the variant's")
    num_envs: int = Field(512, ge=1)
    total_steps: int = Field(10_000_000, ge=1, description="env steps (all worlds) to train for")
    seed: int = Field(0, ge=0, le=MAX_TRAIN_SEED)
    ppo: PPOConfig = PPOConfig()
    callback_every: int = Field(10, ge=1, description="iterations between callbacks")
    save_every: int = Field(50, ge=1, description="iterations between checkpoints")
    deadline_s: float | None = Field(None, gt=0, description="wall-clock budget; stops cleanly and saves")
    stop_at_steps: int | None = Field(None, ge=1, description="stop and save once this many env steps are done, "
                                      "leaving total_steps (which sets the training progress) as it is")
    run_dir: Path = Path("runs/train")
    warm_start: WarmStart | None = None
    distill: Distill | None = None
    torch_threads: int = Field(2, ge=1)

    @model_validator(mode="after")
    def _batch_divides(self) -> "TrainConfig":
        batch = self.num_envs * self.ppo.num_steps_per_env
        if batch < self.ppo.num_mini_batches:
            raise ValueError(f"num_envs × num_steps_per_env = {batch} is smaller than num_mini_batches")
        if self.warm_start is not None and self.distill is not None:
            raise ValueError("a distillation starts a fresh student: it cannot also warm-start "
                             f"(warm_start.checkpoint {self.warm_start.checkpoint}, distill.teacher {self.distill.teacher})")
        if self.warm_start is not None and self.warm_start.refit_normalizer_steps and not self.ppo.obs_normalization:
            raise ValueError("warm_start.refit_normalizer_steps re-bases the observation normalisers: "
                             "ppo.obs_normalization is off")
        if self.distill is not None and self.ppo.symmetry_augmentation:
            raise ValueError("ppo.symmetry_augmentation is a PPO extension: a distillation does not mirror its "
                             "batches (distil from a symmetric teacher instead)")
        return self

    @property
    def steps_per_iteration(self) -> int:
        return self.num_envs * self.ppo.num_steps_per_env

    @property
    def iterations(self) -> int:
        return max(1, -(-self.total_steps // self.steps_per_iteration))

    def hashed(self) -> dict[str, Any]:
        """What the config hash covers."""
        data = self.model_dump(mode="json", exclude=set(UNHASHED))
        for key, unset in LATER_UNSET.items():
            if data[key] == unset:
                del data[key]
        for key, unset in WARM_START_LATER_UNSET.items():
            if data["warm_start"] is not None and data["warm_start"].get(key) == unset:
                del data["warm_start"][key]
        if CONFIG_SCHEMA > 1:  # schema 1's hashes predate the version, so they do not carry it
            data["schema"] = CONFIG_SCHEMA
        return data

    def config_hash(self) -> str:
        return hashlib.sha256(json.dumps(self.hashed(), sort_keys=True).encode()).hexdigest()[:16]
