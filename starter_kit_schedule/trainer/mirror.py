"""Symmetry augmentation for rsl-rl's PPO: every mini-batch followed by its left-right mirror.

rsl-rl-lib's `Symmetry` extension calls `augment(env=, obs=, actions=)` and expects the batch
doubled along its first axis, originals first. The maps come from `starter_kit.symmetry`.
"""

from __future__ import annotations

from typing import Callable

import torch
from tensordict import TensorDict

from starter_kit import symmetry


def _signed_perm(m: symmetry.Map) -> Callable[[torch.Tensor], torch.Tensor]:
    perm, sign = torch.as_tensor(m[0]), torch.as_tensor(m[1])
    return lambda x: x[..., perm] * sign.to(x.dtype)


def mirror_augmentation(obs_maps: dict[str, symmetry.Map]) -> Callable:
    """rsl-rl's `data_augmentation_func` for an env with these observation maps."""
    obs_fns = {group: _signed_perm(m) for group, m in obs_maps.items()}
    act_fn = _signed_perm(symmetry.action_map())

    def augment(env=None, obs: TensorDict | None = None, actions: torch.Tensor | None = None):
        if obs is not None:
            mirrored = TensorDict({k: obs_fns[k](obs[k]) for k in obs.keys()}, batch_size=obs.batch_size,
                                  device=obs.device)
            obs = torch.cat([obs, mirrored], dim=0)
        if actions is not None:
            actions = torch.cat([actions, act_fn(actions)], dim=0)
        return obs, actions

    return augment
