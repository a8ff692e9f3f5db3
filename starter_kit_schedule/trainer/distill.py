"""Distillation steps (DAgger): label the states a rollout visits with a teacher's actions and values,
then regress a student onto them. The trainer runs these in place of PPO's act and update when its
config has `distill`; the models are rsl-rl's, built there."""

from __future__ import annotations

from typing import Callable

import torch
from tensordict import TensorDict


def dagger_rollout(venv, teacher: dict[str, torch.nn.Module], student: torch.nn.Module, obs: TensorDict, steps: int,
                   teacher_share: float, record: Callable) -> tuple[TensorDict, tuple]:
    """`steps` env steps of every world; the teacher drives a random `teacher_share` of them, the
    student the rest, so that the student also learns to recover from its own mistakes. Returns the
    next observation and (states, teacher actions, teacher values); `record(rewards, dones, log)`
    sees each step's episode data."""
    seen, actions, values = [], [], []
    with torch.inference_mode():
        for _ in range(steps):
            target = teacher["actor"](obs)
            driven = torch.rand(venv.num_envs) < teacher_share
            seen.append(obs)  # the env hands out fresh tensors each step
            actions.append(target)
            values.append(teacher["critic"](obs))
            obs, rewards, dones, extras = venv.step(torch.where(driven[:, None], target, student(obs)))
            record(rewards, dones, extras["log"])
    # concatenated outside inference mode: ordinary tensors that autograd may read
    return obs, (torch.cat(seen), torch.cat(actions), torch.cat(values))


def distill_update(actor: torch.nn.Module, critic: torch.nn.Module, optimizer: torch.optim.Optimizer,
                   obs: TensorDict, actions: torch.Tensor, values: torch.Tensor, *, epochs: int, mini_batches: int,
                   max_grad_norm: float) -> dict[str, float]:
    """Regress the student's deterministic action and its value onto the teacher's (MSE), in
    `epochs` passes of `mini_batches` each, after updating the student's normalisers on the states."""
    actor.update_normalization(obs)
    critic.update_normalization(obs)
    sums, count = {"behavior": 0.0, "value": 0.0}, 0
    for _ in range(epochs):
        for idx in torch.randperm(len(actions)).chunk(mini_batches):
            behavior = torch.nn.functional.mse_loss(actor(obs[idx]), actions[idx])
            value = torch.nn.functional.mse_loss(critic(obs[idx]), values[idx])
            optimizer.zero_grad()
            (behavior + value).backward()
            torch.nn.utils.clip_grad_norm_(actor.parameters(), max_grad_norm)
            torch.nn.utils.clip_grad_norm_(critic.parameters(), max_grad_norm)
            optimizer.step()
            sums["behavior"] += behavior.item()
            sums["value"] += value.item()
            count += 1
    return {k: v / count for k, v in sums.items()}
