"""PPO training on the batched env — the one module that imports rsl-rl-lib.

`train(config)` runs the project's own iteration loop over rsl-rl's PPO (act, step, returns,
update), so that the iteration counter, the callbacks, the deadline and NaN handling are ours. A config with
`distill` runs the same loop with distill.py's DAgger rollout and regression in place of PPO's.
"""

from __future__ import annotations

import contextlib
import io
import json
import random
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Literal

import numpy as np
import torch
from rsl_rl.algorithms import PPO
from rsl_rl.extensions import Symmetry
from rsl_rl.models import MLPModel
from tensordict import TensorDict
from torch.utils.tensorboard import SummaryWriter

from reward_library.config import CompositeReward, RewardConfig, RewardConfigError
from reward_library.library import load_variant
from starter_kit import make_env
from starter_kit.threads import owned_cpus
from starter_kit.vecenv import RslVecEnv
from starter_kit_schedule.trainer import metrics
from starter_kit_schedule.trainer.checkpoint import (
    OBS_LAYOUT, CheckpointError, CheckpointMeta, Leg, check_compatible, control_law_changes, expand_inputs,
    git_revision, load_checkpoint, rebase_normalizer, save_checkpoint,
)
from starter_kit_schedule.trainer.lineage import file_sha256, lineage
from starter_kit_schedule.trainer.config import PPOConfig, TrainConfig
from starter_kit_schedule.trainer.distill import dagger_rollout, distill_update
from starter_kit_schedule.trainer.mirror import mirror_augmentation
from starter_kit_schedule.trainer.kl import KlRecorder

def obs_groups_for(dims: dict[str, int]) -> dict[str, list[str]]:
    """The actor sees the official 54 numbers plus any extra groups (height scan, balls); the
    critic sees its privileged group (or the policy group) plus the same extras."""
    extras = [g for g in dims if g not in ("policy", "critic")]
    return {"actor": ["policy", *extras], "critic": ["critic" if "critic" in dims else "policy", *extras]}

Stop = Literal["completed", "deadline", "diverged", "callback"]


def rsl_train_cfg(ppo: PPOConfig, obs_groups: dict[str, list[str]], augment: Callable | None = None) -> dict:
    """A fresh rsl-rl 5 train_cfg dict (the runner and algorithm pop keys from it); `augment`, when
    given, is rsl-rl's symmetry data-augmentation function."""
    symmetry_cfg = None if augment is None else {
        "use_data_augmentation": True, "use_mirror_loss": False, "data_augmentation_func": augment}
    return {
        "num_steps_per_env": ppo.num_steps_per_env,
        "obs_groups": {k: list(v) for k, v in obs_groups.items()},
        "multi_gpu": None,
        "algorithm": {
            "class_name": "PPO", "num_learning_epochs": ppo.num_learning_epochs,
            "num_mini_batches": ppo.num_mini_batches, "clip_param": ppo.clip_param, "gamma": ppo.gamma,
            "lam": ppo.lam, "value_loss_coef": ppo.value_loss_coef, "entropy_coef": ppo.entropy_coef,
            "learning_rate": ppo.learning_rate, "max_grad_norm": ppo.max_grad_norm, "schedule": ppo.schedule,
            "desired_kl": ppo.desired_kl, "use_clipped_value_loss": True, "symmetry_cfg": symmetry_cfg,
        },
        "actor": {
            "class_name": "MLPModel", "hidden_dims": list(ppo.actor_hidden_dims), "activation": ppo.activation,
            "obs_normalization": ppo.obs_normalization,
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": ppo.init_noise_std,
                                 "std_range": (ppo.min_noise_std, 1e6)},
        },
        "critic": {
            "class_name": "MLPModel", "hidden_dims": list(ppo.critic_hidden_dims), "activation": ppo.activation,
            "obs_normalization": ppo.obs_normalization,
        },
    }


@dataclass
class TrainProgress:
    """What a callback sees every `callback_every` iterations."""

    iteration: int
    total_iterations: int
    env_steps: int
    wall_s: float
    steps_per_s: float
    learning_rate: float
    mean_reward: float | None
    success_rate: float | None
    trainer: "Trainer"


@dataclass
class TrainResult:
    run_dir: Path
    checkpoint: Path | None  # the last good checkpoint
    iterations: int
    env_steps: int
    wall_s: float
    stopped: Stop
    learning_rate: float
    mean_reward: float | None
    success_rate: float | None
    checkpoints: list[Path] = field(default_factory=list)
    collect_s: float = 0.0  # wall time in rollouts (env steps + policy inference)
    update_s: float = 0.0  # wall time in PPO updates


Callback = Callable[[TrainProgress], "bool | None"]  # return True to stop training


def with_weights(reward: RewardConfig, weights: dict[str, float]) -> RewardConfig:
    """The variant with some term weights replaced (a search trial's reward); its id changes hash."""
    unknown = [k for k in weights if k not in reward.terms]
    if unknown:
        raise RewardConfigError(f"{reward.name}: reward weight for unknown term {unknown[0]!r}; "
                                f"terms: {', '.join(reward.terms)}")
    if not weights:
        return reward
    terms = {k: tw.model_copy(update={"weight": weights.get(k, tw.weight)}) for k, tw in reward.terms.items()}
    return reward.model_copy(update={"terms": terms, "content_hash": None})


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


class MirrorLossFromTheUpdate(Symmetry):
    """rsl-rl's symmetry extension whose logged mirror loss (detached: augmentation trains, the loss only
    reports) is read from the action means of the update's own forward pass over the augmented batch,
    not from a second forward of the actor over it: the same number for one forward less per mini-batch
    (12 % of judge-scratch-1's MotrixSim iterations, py-spy). With the mirror loss trained, rsl-rl's own."""

    @classmethod
    def replacing(cls, ext: Symmetry) -> "MirrorLossFromTheUpdate":
        new = cls.__new__(cls)
        new.__dict__.update(ext.__dict__)
        return new

    def compute_loss(self, actor: MLPModel, batch, original_batch_size: int) -> torch.Tensor:
        if self.use_mirror_loss or not self.use_data_augmentation:
            return super().compute_loss(actor, batch, original_batch_size)
        with torch.no_grad():
            means = actor.output_distribution_params[0]  # PPO.update's forward over this very batch
            _, mirrored = self.data_augmentation_func(env=self.env, obs=None, actions=means[:original_batch_size])
            return torch.nn.functional.mse_loss(means[original_batch_size:], mirrored[original_batch_size:])


class Trainer:
    """One training run in one run folder. Use `train()` unless you need the pieces."""

    def __init__(self, cfg: TrainConfig, resume: bool = False, *, rsl_mirror_log: bool = False):
        """rsl_mirror_log: keep rsl-rl's own mirror-loss log (a second actor forward; `automl bench train
        --symmetry` measures the difference)."""
        self.cfg = cfg
        self.run_dir = Path(cfg.run_dir)
        torch.set_num_threads(min(cfg.torch_threads, owned_cpus()))  # never more threads than cores owned
        seed_everything(cfg.seed)  # before anything random is built
        self.reward_cfg = with_weights(load_variant(cfg.reward), cfg.reward_weights)
        self.reward_fn = CompositeReward(self.reward_cfg)
        self.env = make_env(cfg.env_id, num_envs=cfg.num_envs, seed=cfg.seed, reward_fn=self.reward_fn,
                            **cfg.env_overrides)
        self.venv = RslVecEnv(self.env)
        self.obs_groups = obs_groups_for(self.env.observation_dims())
        augment = mirror_augmentation(self.env.mirror_maps()) if cfg.ppo.symmetry_augmentation else None
        with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints the models
            self.alg: PPO = PPO.construct_algorithm(self.venv.get_observations(), self.venv,
                                                   rsl_train_cfg(cfg.ppo, self.obs_groups, augment), "cpu")
        if self.alg.symmetry is not None and not rsl_mirror_log:
            self.alg.symmetry = MirrorLossFromTheUpdate.replacing(self.alg.symmetry)
        self.kl = KlRecorder(self.alg.actor, cfg.ppo.desired_kl)
        self.iteration = 0
        self.env_steps = 0
        self.checkpoints: list[Path] = []
        self.warm_start_lr: float | None = None
        self.warm_start_control_changes: list[str] = []
        self.lineage: tuple[Leg, ...] = ()
        self.lineage_gap: str | None = None
        self.teacher: dict[str, MLPModel] | None = None
        self._wall_before: float | None = 0.0  # training wall time of earlier sessions (None: not known)
        self._learn_started: float | None = None
        self._run_started: float | None = None if resume else time.time()  # a resume keeps its checkpoint's
        if cfg.distill is not None:
            self._load_teacher(fresh=not resume)
        if resume:
            self._resume()
            if cfg.distill is not None:
                self._check_teacher_unchanged()
        elif cfg.warm_start is not None:
            self._warm_start()
        self._write_resolved_config()

    # ------------------------------------------------------------ set-up

    @property
    def learning_rate(self) -> float:
        """The effective LR: what the optimizer will use, read from it."""
        return float(self.alg.optimizer.param_groups[0]["lr"])

    def _set_learning_rate(self, lr: float) -> None:
        self.alg.learning_rate = lr
        for group in self.alg.optimizer.param_groups:
            group["lr"] = lr
        if abs(self.learning_rate - lr) > 1e-15:
            raise RuntimeError(f"learning rate did not take effect: asked {lr}, optimizer has {self.learning_rate}")

    def _load_checked(self, path: Path) -> tuple[CheckpointMeta, dict]:
        meta, state = load_checkpoint(path)
        check_compatible(meta, self.env.observation_dims(), self.venv.num_actions, self.cfg.env_id, path)
        return meta, state

    def _warm_start(self) -> None:
        ws = self.cfg.warm_start
        meta, state = self._load_checked(ws.checkpoint)
        source = meta  # the lineage names the file as it is; this run's config records the symmetrising
        if ws.symmetrize:  # imported here: symmetrize reaches this module through the evaluation
            from starter_kit_schedule.trainer.symmetrize import symmetrized

            meta, state = symmetrized(meta, state, ws.checkpoint)
        dims = self.env.observation_dims()
        for name, model in (("actor", self.alg.actor), ("critic", self.alg.critic)):
            saved = state[f"{name}_state_dict"]
            if meta.obs_groups[name] != self.obs_groups[name]:  # e.g. this stage adds the height scan
                saved = expand_inputs(saved, model.state_dict(), meta.obs_groups[name], self.obs_groups[name], dims)
            try:
                model.load_state_dict(saved)
            except RuntimeError as err:
                raise CheckpointError(f"{ws.checkpoint}: network shapes differ from this run's "
                                      f"({str(err).splitlines()[0]})") from None
        # a fresh optimizer (construct_algorithm made one) at the asked LR and schedule
        self.alg.schedule = ws.schedule
        self._set_learning_rate(ws.learning_rate)
        if ws.refit_normalizer_steps:
            self._refit_normalizers(ws.refit_normalizer_steps)
        if ws.freeze_normalizer:
            self._freeze_normalizers()
        if ws.noise_std is not None:
            self._set_action_std(ws.noise_std)
        if ws.keep_levels:
            self._keep_levels(state, ws.checkpoint)
        self.warm_start_lr = self.learning_rate
        chain = lineage(ws.checkpoint, source)
        self.lineage, self.lineage_gap = chain.legs, chain.gap
        self.warm_start_control_changes = control_law_changes(meta, self.env.cfg.control)

    def _keep_levels(self, state: dict, path: Path) -> None:
        """Start the worlds on the levels the checkpoint's run had them on, then fresh episodes there."""
        saved = json.loads(state.get("rng_json", "{}")).get("terrain_levels")
        if self.env.levels is None:
            raise CheckpointError(f"warm_start.keep_levels: env {self.cfg.env_id} trains without terrain levels here")
        if saved is None:
            raise CheckpointError(f"warm_start.keep_levels: {path} was saved by a run without terrain levels")
        try:
            self.env.levels.start_on(saved["world_level"])
        except ValueError as err:
            raise CheckpointError(f"warm_start.keep_levels: {path}: {err}") from None
        self.env.reset()  # every world spawns on its kept level's course

    def _load_teacher(self, fresh: bool) -> None:
        path = self.cfg.distill.teacher
        meta, state = self._load_checked(path)
        if changes := control_law_changes(meta, self.env.cfg.control):  # its actions would mean other targets
            raise CheckpointError(f"distill.teacher {path} was trained under another control law than this run's "
                                  f"({'; '.join(changes)}): set env_overrides.control as the teacher's")
        self.teacher = {name: rebuild(meta, state, name, path) for name in ("actor", "critic")}
        if fresh:  # the student explores (in a later PPO leg) with the teacher's noise; it descends from it
            with torch.no_grad():
                self.alg.actor.distribution.std_param.copy_(self.teacher["actor"].distribution.std_param)
            chain = lineage(path, meta)
            self.lineage, self.lineage_gap = chain.legs, chain.gap

    def _check_teacher_unchanged(self) -> None:
        # a resume re-reads the teacher by path; a shipped file may have been replaced since (even by
        # this run's own student), and copying another policy would fail silently
        path, now = self.cfg.distill.teacher, file_sha256(self.cfg.distill.teacher)
        if self.lineage and now != self.lineage[-1].sha256:
            raise CheckpointError(f"distill.teacher {path} is not the file this run started from (sha256 "
                                  f"{self.lineage[-1].sha256[:12]} then, {now[:12]} now): put that "
                                  "checkpoint back at the path to resume")

    def _set_action_std(self, std: float) -> None:
        dist = self.alg.actor.distribution
        with torch.no_grad():
            if hasattr(dist, "std_param"):
                dist.std_param.fill_(std)
            else:
                dist.log_std_param.fill_(float(np.log(std)))

    def _critic_warmup(self) -> bool:
        """Whether this iteration trains only the critic (the warm start's first iterations)."""
        ws = self.cfg.warm_start
        return ws is not None and self.teacher is None and self.iteration < ws.critic_warmup_iterations

    def _freeze_actor(self, frozen: bool) -> None:
        # no gradient reaches the actor (Adam skips parameters without one); the adaptive schedule would
        # read the zero KL as room to raise the LR, so it is held fixed meanwhile
        params = list(self.alg.actor.parameters())
        if frozen:
            self._actor_learns = [p.requires_grad for p in params]
        for p, learns in zip(params, self._actor_learns):
            p.requires_grad_(learns and not frozen)
        self.alg.schedule = "fixed" if frozen else self.cfg.warm_start.schedule

    def _refit_normalizers(self, steps: int) -> None:
        """Both normalisers re-based on the statistics of `steps` control steps of the warm-started
        policy (its mean actions) in this run's env, the networks' function kept (rebase_normalizer)."""
        models = (self.alg.actor, self.alg.critic)
        sums = [None, None]
        obs = self.venv.get_observations()
        with torch.inference_mode():
            for _ in range(steps):
                for i, model in enumerate(models):
                    x = torch.cat([obs[g] for g in model.obs_groups], dim=-1).double()
                    part = torch.stack([x.sum(0), (x * x).sum(0)])
                    sums[i] = part if sums[i] is None else sums[i] + part
                obs, *_ = self.venv.step(self.alg.actor(obs))
        self.env.reset()  # training starts from fresh episodes (a full reset moves no terrain level)
        count = steps * self.cfg.num_envs
        for model, (total, squares) in zip(models, sums):
            mean = total / count
            std = (squares / count - mean**2).clamp(min=0).sqrt()
            state = model.state_dict()
            dtype = state["obs_normalizer._mean"].dtype
            model.load_state_dict(rebase_normalizer(state, mean.to(dtype), std.to(dtype), count))

    def _freeze_normalizers(self) -> None:
        # not part of the state dict: a resumed run must freeze again, or its normaliser drifts on
        for model in (self.alg.actor, self.alg.critic):
            if isinstance(model.obs_normalizer, torch.nn.Module) and hasattr(model.obs_normalizer, "until"):
                model.obs_normalizer.until = 0  # count ≥ 0: never updates again

    def _resume(self) -> None:
        latest = self.run_dir / "checkpoints" / "latest.pt"
        meta, state = self._load_checked(latest)
        if meta.config_hash != self.cfg.config_hash():
            raise CheckpointError(f"{latest} belongs to another config (hash {meta.config_hash}, "
                                  f"this run {self.cfg.config_hash()})")
        self.alg.actor.load_state_dict(state["actor_state_dict"])
        self.alg.critic.load_state_dict(state["critic_state_dict"])
        self.alg.optimizer.load_state_dict(state["optimizer_state_dict"])
        if self.cfg.warm_start is not None and self.cfg.warm_start.freeze_normalizer:
            self._freeze_normalizers()
        self.alg.learning_rate = self.learning_rate
        self.iteration, self.env_steps = meta.iteration, meta.env_steps
        self.lineage, self.lineage_gap, self._wall_before = meta.lineage, meta.lineage_gap, meta.train_wall_s
        self._run_started = meta.run_started
        earlier = self.run_dir / "resolved_config.json"  # what the first session resolved about its warm start
        if earlier.is_file():
            first = json.loads(earlier.read_text())
            self.warm_start_lr = first.get("warm_start_effective_lr")
            self.warm_start_control_changes = first.get("warm_start_control_changes", [])
        rng = json.loads(state["rng_json"])
        torch.set_rng_state(state["torch_rng"])
        np.random.set_state(tuple(rng["numpy_global"]))
        self.env.batch_rng.bit_generator.state = rng["env_batch"]
        for gen, st in zip(self.env.rngs, rng["env_worlds"]):
            gen.bit_generator.state = st
        if self.env.levels is not None and "terrain_levels" in rng:
            self.env.levels.restore(rng["terrain_levels"])
        self.env.reset()  # episodes restart; the generators continue where they were
        self.checkpoints = sorted((self.run_dir / "checkpoints").glob("model_*.pt"))

    def _write_resolved_config(self) -> None:
        self.run_dir.mkdir(parents=True, exist_ok=True)
        resolved = {
            "train": self.cfg.model_dump(mode="json"),
            "train_config_hash": self.cfg.config_hash(),
            "seed": self.cfg.seed,
            "env": self.env.cfg.model_dump(mode="json"),
            "env_config_hash": self.env.cfg.config_hash(),
            "reward": self.reward_cfg.model_dump(mode="json"),
            "reward_id": self.reward_fn.reward_id,
            "git_revision": git_revision(),
            "warm_start_effective_lr": self.warm_start_lr,
            "warm_start_control_changes": self.warm_start_control_changes,
        }
        (self.run_dir / "resolved_config.json").write_text(json.dumps(resolved, indent=2))

    # ------------------------------------------------------------ checkpoints

    def meta(self) -> CheckpointMeta:
        ppo = self.cfg.ppo
        return CheckpointMeta(
            env_id=self.cfg.env_id, obs_layout=OBS_LAYOUT, obs_dims=self.env.observation_dims(),
            num_actions=self.venv.num_actions, config_hash=self.cfg.config_hash(),
            env_config_hash=self.env.cfg.config_hash(), reward_id=self.reward_fn.reward_id,
            iteration=self.iteration, env_steps=self.env_steps, seed=self.cfg.seed, git_revision=git_revision(),
            created=time.time(), actor_hidden_dims=ppo.actor_hidden_dims, critic_hidden_dims=ppo.critic_hidden_dims,
            activation=ppo.activation, obs_normalization=ppo.obs_normalization, obs_groups=self.obs_groups,
            learning_rate=self.learning_rate, train_config_json=self.cfg.model_dump_json(),
            train_wall_s=self._train_wall_s(), run_started=self._run_started, lineage=self.lineage,
            lineage_gap=self.lineage_gap,
            terrain_levels=None if self.env.levels is None else tuple(int(c) for c in self.env.levels.distribution()),
        )

    def _train_wall_s(self) -> float | None:
        if self._wall_before is None:
            return None
        running = time.monotonic() - self._learn_started if self._learn_started is not None else 0.0
        return self._wall_before + running

    def save(self, name: str | None = None) -> Path:
        """Write model_<iteration>.pt (or name) and latest.pt, atomically."""
        folder = self.run_dir / "checkpoints"
        rng = {
            "numpy_global": list(np.random.get_state()),
            "env_batch": self.env.batch_rng.bit_generator.state,
            "env_worlds": [g.bit_generator.state for g in self.env.rngs],
        }
        if self.env.levels is not None:  # where each world stands on the terrain curriculum
            rng["terrain_levels"] = self.env.levels.state()
        rng["numpy_global"][1] = rng["numpy_global"][1].tolist()
        state = {**self.alg.save(), "torch_rng": torch.get_rng_state(), "rng_json": json.dumps(rng)}
        meta = self.meta()  # once: it asks git for the revision and carries the lineage
        path = save_checkpoint(folder / (name or f"model_{self.iteration:06d}.pt"), meta, state)
        save_checkpoint(folder / "latest.pt", meta, state)
        if path not in self.checkpoints:
            self.checkpoints.append(path)
        return path

    # ------------------------------------------------------------ inference

    def policy(self) -> Callable[[dict[str, np.ndarray]], np.ndarray]:
        """Deterministic actions of the current actor, for evaluation."""
        return _numpy_policy(self.alg.get_policy())

    # ------------------------------------------------------------ the loop

    def learn(self, callback: Callback | None = None) -> TrainResult:
        cfg, alg, venv = self.cfg, self.alg, self.venv
        total_iterations = cfg.iterations
        # a resumed run appends a new event file; the suffix keeps two sessions in one second apart
        writer = SummaryWriter(log_dir=str(self.run_dir), flush_secs=10, filename_suffix=f".from{self.iteration}")
        start = self._learn_started = time.monotonic()
        deadline = None if cfg.deadline_s is None else start + cfg.deadline_s
        stats = _EpisodeStats(cfg.num_envs)
        stopped: Stop = "completed"
        collect_s = update_s = 0.0
        last_good = self.checkpoints[-1] if self.checkpoints else None
        # every world starts an episode here (fresh, warm-started or resumed): spread their first
        # time-outs over an episode length, so that resets never synchronise
        gen = torch.Generator().manual_seed(cfg.seed * 1_000_003 + self.iteration)
        venv.episode_length_buf = torch.randint(0, int(venv.max_episode_length), (cfg.num_envs,), generator=gen)
        obs = venv.get_observations()
        alg.train_mode()
        try:
            while self.iteration < total_iterations:
                if deadline is not None and time.monotonic() >= deadline:
                    stopped = "deadline"
                    break
                if cfg.stop_at_steps is not None and self.env_steps >= cfg.stop_at_steps:
                    break  # "completed": all that was asked of this session
                self.env.set_progress(self.env_steps / cfg.total_steps)
                t0 = time.monotonic()
                if self.teacher is None:
                    with torch.inference_mode():
                        for _ in range(cfg.ppo.num_steps_per_env):
                            actions = alg.act(obs)
                            obs, rewards, dones, extras = venv.step(actions)
                            alg.process_env_step(obs, rewards, dones, extras)
                            stats.add(rewards, dones, extras["log"])
                        alg.compute_returns(obs)
                    t1 = time.monotonic()
                    warmup = self._critic_warmup()
                    if warmup:
                        self._freeze_actor(True)
                    losses = alg.update()
                    if warmup:
                        self._freeze_actor(False)
                else:
                    obs, labelled = dagger_rollout(self.venv, self.teacher, alg.actor, obs, cfg.ppo.num_steps_per_env,
                                                   self.teacher_share(), stats.add)
                    t1 = time.monotonic()
                    losses = distill_update(alg.actor, alg.critic, alg.optimizer, *labelled, epochs=cfg.distill.epochs,
                                            mini_batches=cfg.ppo.num_mini_batches, max_grad_norm=cfg.ppo.max_grad_norm)
                t2 = time.monotonic()
                collect_s, update_s = collect_s + (t1 - t0), update_s + (t2 - t1)
                self.iteration += 1
                self.env_steps += cfg.steps_per_iteration
                if not _finite(losses, alg):
                    stopped = "diverged"
                    break
                self._log(writer, stats, losses, t1 - t0, t2 - t1)
                if self.iteration % cfg.save_every == 0:
                    last_good = self.save()
                if callback is not None and (self.iteration % cfg.callback_every == 0
                                             or self.iteration == total_iterations):
                    elapsed = time.monotonic() - start
                    progress = TrainProgress(
                        self.iteration, total_iterations, self.env_steps, elapsed,
                        cfg.steps_per_iteration / max(t2 - t0, 1e-9), self.learning_rate, stats.mean_reward,
                        stats.last_success, self)
                    if callback(progress):
                        stopped = "callback"
                        break
            if stopped != "diverged":
                last_good = self.save()
        finally:
            writer.close()
            if self._wall_before is not None:
                self._wall_before += time.monotonic() - start
            self._learn_started = None
        return TrainResult(
            run_dir=self.run_dir, checkpoint=last_good, iterations=self.iteration, env_steps=self.env_steps,
            wall_s=time.monotonic() - start, stopped=stopped, learning_rate=self.learning_rate,
            mean_reward=stats.mean_reward, success_rate=stats.last_success, checkpoints=list(self.checkpoints),
            collect_s=collect_s, update_s=update_s,
        )

    def teacher_share(self) -> float:
        """The share of worlds the teacher drives in this iteration's rollout (DAgger's β)."""
        span = self.cfg.distill.teacher_iterations
        return 0.0 if span == 0 else max(0.0, 1.0 - self.iteration / span)

    def _log(self, writer: SummaryWriter, stats: "_EpisodeStats", losses: dict, collect: float, learn: float) -> None:
        it = self.iteration
        for key, value in {**losses, **self.kl.flush()}.items():
            writer.add_scalar(metrics.LOSS_PREFIX + key, value, it)
        writer.add_scalar(metrics.LEARNING_RATE, self.learning_rate, it)
        policy = self.alg.get_policy()  # a distillation never samples, so its noise is the parameter
        std = policy.distribution.std_param if self.teacher is not None else policy.output_std
        writer.add_scalar(metrics.ACTION_STD, float(std.detach().mean()), it)
        writer.add_scalar(metrics.FPS, self.cfg.steps_per_iteration / max(collect + learn, 1e-9), it)
        writer.add_scalar(metrics.COLLECTION_TIME, collect, it)
        writer.add_scalar(metrics.LEARNING_TIME, learn, it)
        writer.add_scalar(metrics.ENV_STEPS, self.env_steps, it)
        for tag, value in stats.flush().items():
            writer.add_scalar(tag, value, it)
        if self.env.levels is not None:  # where on the terrain curriculum the worlds are
            dist = self.env.levels.distribution()
            writer.add_scalar(metrics.MEAN_LEVEL, float(np.arange(len(dist)) @ dist / dist.sum()), it)
            writer.add_scalar(metrics.TOP_LEVEL_SHARE, float(dist[-1] / dist.sum()), it)


class _EpisodeStats:
    """Episode metrics of one iteration (extras["log"]) and rsl-rl-style reward/length buffers."""

    def __init__(self, num_envs: int):
        self.logs: dict[str, list[torch.Tensor]] = {}
        self.returns = deque(maxlen=100)
        self.lengths = deque(maxlen=100)
        self.cur_return = torch.zeros(num_envs)
        self.cur_length = torch.zeros(num_envs)
        self.last_success: float | None = None

    def add(self, rewards: torch.Tensor, dones: torch.Tensor, log: dict[str, torch.Tensor]) -> None:
        for key, value in log.items():
            self.logs.setdefault(key, []).append(value)
        self.cur_return += rewards
        self.cur_length += 1
        done = dones.nonzero().flatten()
        if len(done):
            self.returns.extend(self.cur_return[done].tolist())
            self.lengths.extend(self.cur_length[done].tolist())
            self.cur_return[done] = 0
            self.cur_length[done] = 0

    @property
    def mean_reward(self) -> float | None:
        return float(np.mean(self.returns)) if self.returns else None

    def flush(self) -> dict[str, float]:
        out = {tag: float(torch.cat(values).mean()) for tag, values in self.logs.items()}
        if metrics.SUCCESS_RATE in out:
            self.last_success = out[metrics.SUCCESS_RATE]
        if self.returns:
            out[metrics.MEAN_REWARD] = float(np.mean(self.returns))
            out[metrics.MEAN_EPISODE_LENGTH] = float(np.mean(self.lengths))
        self.logs = {}
        return out


def _finite(losses: dict, alg: PPO) -> bool:
    if not all(np.isfinite(v) for v in losses.values() if v is not None):
        return False
    return all(torch.isfinite(p).all() for p in alg.actor.parameters())


def _numpy_policy(actor: torch.nn.Module) -> Callable[[dict[str, np.ndarray]], np.ndarray]:
    actor.eval()

    def act(obs: dict[str, np.ndarray]) -> np.ndarray:
        with torch.inference_mode():
            td = TensorDict({k: torch.from_numpy(np.asarray(v, dtype=np.float32)) for k, v in obs.items()},
                            batch_size=[len(next(iter(obs.values())))])
            return actor(td).numpy().astype(np.float64)

    return act


def rebuild(meta: CheckpointMeta, state: dict, name: Literal["actor", "critic"], path: Path) -> MLPModel:
    """A checkpoint's actor or critic, rebuilt from its metadata alone, in eval mode."""
    dummy = TensorDict({g: torch.zeros(1, d) for g, d in meta.obs_dims.items()}, batch_size=[1])
    if name == "actor":
        model = MLPModel(dummy, meta.obs_groups, "actor", meta.num_actions, hidden_dims=list(meta.actor_hidden_dims),
                         activation=meta.activation, obs_normalization=meta.obs_normalization,
                         distribution_cfg={"class_name": "GaussianDistribution", "init_std": 1.0})
    else:
        model = MLPModel(dummy, meta.obs_groups, "critic", 1, hidden_dims=list(meta.critic_hidden_dims),
                         activation=meta.activation, obs_normalization=meta.obs_normalization)
    try:
        model.load_state_dict(state[f"{name}_state_dict"])
    except (KeyError, RuntimeError) as err:
        raise CheckpointError(f"checkpoint {path}: {name} weights do not match its metadata ({err})") from None
    return model.eval()


def load_policy(path: Path) -> tuple[CheckpointMeta, Callable[[dict[str, np.ndarray]], np.ndarray]]:
    """The deterministic actor of a checkpoint, rebuilt from its metadata alone."""
    meta, state = load_checkpoint(path)
    return meta, _numpy_policy(rebuild(meta, state, "actor", path))


def train(cfg: TrainConfig, callback: Callback | None = None, resume: bool = False, *,
          rsl_mirror_log: bool = False) -> TrainResult:
    """Train from scratch, warm-started (cfg.warm_start) or resumed (resume=True, same run_dir)."""
    return Trainer(cfg, resume=resume, rsl_mirror_log=rsl_mirror_log).learn(callback)
