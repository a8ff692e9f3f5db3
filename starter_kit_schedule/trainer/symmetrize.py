"""A checkpoint's policy made exactly left-right symmetric, as one plain MLP.

The symmetrised actor is a(o) = (π(o) + M_a π(M_o o)) / 2: the policy and its mirror image
(`symmetry.mirrored_policy`) acting together. A lopsided walker (good launches to one side, risky
ones to the other) then turns alike both ways. Both halves are the same network, so the pair is
written as one MLP twice as wide: the first layer reads o and M_o o side by side (M_o is a signed
permutation, so it folds into the weights), the hidden layers are block-diagonal, and the output
layer mixes the two halves. The critic gets the same treatment with V(o) = (V(o) + V(M_o o)) / 2.
The result evaluates, plays and warm-starts like any checkpoint (its metadata records the wider
networks and where it came from).
"""

from __future__ import annotations

from pathlib import Path

import torch

from starter_kit.symmetry import Map, action_map, observation_maps
from starter_kit_schedule.trainer.checkpoint import (
    CheckpointError, CheckpointMeta, fold_normalizer, load_checkpoint, save_checkpoint)
from starter_kit_schedule.trainer.evaluate import eval_env_config


def mirror_matrix(m: Map) -> torch.Tensor:
    """M with M @ x == symmetry.mirror(x, m) for a vector x."""
    perm, sign = m
    out = torch.zeros(len(perm), len(perm), dtype=torch.float64)
    out[torch.arange(len(perm)), torch.as_tensor(perm)] = torch.as_tensor(sign, dtype=torch.float64)
    return out


def _linear_keys(net: dict) -> list[str]:
    """The MLP's linear layers in order ("mlp.0", "mlp.2", …)."""
    return sorted({k.rsplit(".", 1)[0] for k in net if k.startswith("mlp.")}, key=lambda k: int(k.split(".")[1]))


def symmetrize_net(net: dict, obs_mirror: torch.Tensor, out_mirror: torch.Tensor | None) -> dict:
    """The state dict of x ↦ (f(x) + R f(M x)) / 2 for the MLP f in `net`, as one MLP of twice the
    width (R = out_mirror, or the identity for a value). The normaliser is folded in first."""
    net = fold_normalizer(net)
    layers = _linear_keys(net)
    if len(layers) < 2:
        raise CheckpointError("a network without hidden layers cannot be symmetrised this way")
    out = {k: v for k, v in net.items() if not k.startswith("mlp.")}
    for i, layer in enumerate(layers):
        w, b = net[layer + ".weight"].double(), net[layer + ".bias"].double()
        if i == 0:
            w2, b2 = torch.cat([w, w @ obs_mirror]), torch.cat([b, b])
        elif i < len(layers) - 1:
            w2, b2 = torch.block_diag(w, w), torch.cat([b, b])  # each half feeds only itself
        else:
            r = torch.eye(w.shape[0], dtype=w.dtype) if out_mirror is None else out_mirror
            w2, b2 = torch.cat([w, r @ w], dim=1) / 2, (b + r @ b) / 2
        dtype = net[layer + ".weight"].dtype
        out[layer + ".weight"], out[layer + ".bias"] = w2.to(dtype), b2.to(dtype)
    if "distribution.std_param" in net and out_mirror is not None:  # the noise of a joint and its mirror twin, pooled
        std = net["distribution.std_param"]
        out["distribution.std_param"] = ((std.double() + out_mirror.abs() @ std.double()) / 2).to(std.dtype)
    return out


def _group_matrix(groups: list[str], maps: dict[str, Map]) -> torch.Tensor:
    return torch.block_diag(*(mirror_matrix(maps[g]) for g in groups))


def symmetrized(meta: CheckpointMeta, state: dict, src: Path | str) -> tuple[CheckpointMeta, dict]:
    """A checkpoint's symmetrised actor and critic (no optimizer) and the metadata that describes them."""
    maps = observation_maps(meta.obs_dims, eval_env_config(meta).observation)
    act = mirror_matrix(action_map())
    nets = {"actor_state_dict": ("actor", act), "critic_state_dict": ("critic", None)}
    out = {net: symmetrize_net(state[net], _group_matrix(meta.obs_groups[group], maps), mirror)
           for net, (group, mirror) in nets.items()}
    sym = meta.model_copy(update={
        "actor_hidden_dims": tuple(2 * d for d in meta.actor_hidden_dims),
        "critic_hidden_dims": tuple(2 * d for d in meta.critic_hidden_dims),
        "symmetrized_from": str(src)})
    return sym, out


def symmetrize_weights(src: Path, dst: Path) -> Path:
    """Write the symmetrised copy of a checkpoint's actor and critic (no optimizer) to dst."""
    meta, state = load_checkpoint(Path(src))
    return save_checkpoint(Path(dst), *symmetrized(meta, state, src))
