"""From a trial's recorded parameters to the TrainConfig it runs (pure)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from starter_kit_schedule.plan import BOOKKEEPING_KEYS, LEG_KEY, ON_LEG_KEY, Plan, Stage, WarmStartRule
from starter_kit_schedule.trainer.config import Distill, PPOConfig, TrainConfig, WarmStart
from starter_kit.registry import merge_overrides

TRAIN_KEYS = {"num_envs"}


def train_config(plan: Plan, stage: Stage, params: dict[str, Any], seed: int, steps: int, run_dir: Path,
                 deadline_s: float | None, warm_checkpoint: Path | None, warm_base_lr: float | None,
                 retrain: bool = False, warm_dims: dict[str, list[int]] | None = None) -> TrainConfig:
    """The trial's training: plan PPO defaults ← searched PPO params; reward.<term> → weights; warm
    start at (the trial's LR, else the champion's) × the stage's LR multiplier. A retrain continues
    its own champion at that champion's LR (multiplier 1), with neither critic warm-up nor a noise reset
    (a leg's own round may reset the std and restart the LR; its schedule holds for the retrains on),
    and with its networks' sizes (`warm_dims`: the checkpoint's hidden dims), as does a symmetrising
    leg (twice them) unless its ppo names sizes."""
    # a leg's own round applies all of it; a plain retrain on from its champion keeps its reward and
    # overrides only (its LR multiplier and distillation were applied once)
    first_round = LEG_KEY in params
    on = params.get(LEG_KEY, params.get(ON_LEG_KEY))
    leg = stage.legs[on] if on is not None else None
    ppo_params = {k: v for k, v in params.items() if not k.startswith("reward.") and k not in TRAIN_KEYS | BOOKKEEPING_KEYS}
    symmetrize = bool(leg and leg.symmetrize and first_round)
    distill_now = bool(leg and leg.distill and first_round)
    sizes = {}
    if warm_dims and warm_checkpoint is not None and (retrain or symmetrize) and not distill_now:
        sizes = {k: [(2 if symmetrize else 1) * d for d in v] for k, v in warm_dims.items()}
    ppo = PPOConfig.model_validate({**plan.ppo, **ppo_params, **sizes, **(leg.ppo if leg else {})})
    warm = None
    if warm_checkpoint is not None and (stage.warm_start is not None or retrain):
        base = params.get("learning_rate", warm_base_lr if warm_base_lr is not None else ppo.learning_rate)
        rule = stage.warm_start or WarmStartRule()
        own_round = retrain and leg is not None and first_round
        multiplier = (leg.lr_multiplier if own_round else 1.0) if retrain else rule.lr_multiplier
        if own_round and leg.learning_rate is not None:
            base, multiplier = leg.learning_rate, 1.0
        schedule = leg.schedule if retrain and leg and leg.schedule else rule.schedule
        leg_starts = {"noise_std": leg.noise_std} if own_round and leg.noise_std else {}
        if retrain and leg is not None and leg.keep_levels:  # its retrains on go on where the levels were too
            leg_starts["keep_levels"] = True
        fresh_reward = leg_starts if retrain else {"critic_warmup_iterations": rule.critic_warmup_iterations,
                                           "noise_std": rule.noise_std,  # a retrain continues its own run
                                           "refit_normalizer_steps": rule.refit_normalizer_steps}
        warm = WarmStart(checkpoint=warm_checkpoint, learning_rate=base * multiplier, schedule=schedule,
                         freeze_normalizer=rule.freeze_normalizer, symmetrize=symmetrize,
                         **fresh_reward)
    env = merge_overrides(plan.stage_env_overrides(stage), stage.train_overrides)
    if leg is not None:
        env = merge_overrides(env, leg.train_overrides)
    distill = None
    if leg is not None and leg.distill and first_round and warm is not None:  # a fresh student copies the champion
        distill, warm = Distill(teacher=warm.checkpoint), None
    weights = {k.removeprefix("reward."): float(v) for k, v in params.items() if k.startswith("reward.")}
    return TrainConfig(
        env_id=stage.env_id, env_overrides=env, reward=(leg and leg.reward) or stage.reward,
        reward_weights={} if leg and leg.reward else weights,  # another variant: its own weights
        num_envs=int(params.get("num_envs", stage.num_envs)), total_steps=steps, seed=seed, ppo=ppo,
        callback_every=1, save_every=10**9, deadline_s=deadline_s, run_dir=run_dir, warm_start=warm, distill=distill,
    )


def lr_at(checkpoint) -> float:
    """The LR a run warm-started or continued from a checkpoint row goes on at (before a stage's
    or leg's multiplier): its optimizer's when it was saved (an adaptive schedule moves it; an
    external file's too), else its trial's."""
    meta, trial = checkpoint.meta or {}, checkpoint.trial
    if _distilled(meta) and trial.warm_start_checkpoint is not None:
        return lr_at(trial.warm_start_checkpoint)  # a student's optimizer LR is its copying's: PPO goes on at its teacher's
    if meta.get("learning_rate"):
        return float(meta["learning_rate"])
    return trial.effective_lr or trial.params["learning_rate"]


def _distilled(meta: dict) -> bool:
    return bool(meta.get("train_config_json")) and json.loads(meta["train_config_json"]).get("distill") is not None


def eval_every(stage: Stage, cfg: TrainConfig) -> int:
    """Iterations between intermediate evaluations: the plan's, or four per trial."""
    return stage.eval_every or max(1, cfg.iterations // 4)
