"""`automl symmetrize`: the policy and its mirror image as one exactly symmetric MLP."""

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from starter_kit.symmetry import action_map, mirror, observation_maps
from starter_kit_schedule.cli import app
from starter_kit_schedule.trainer.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from starter_kit_schedule.trainer.evaluate import eval_env_config, evaluate
from starter_kit_schedule.trainer.trainer import load_policy, train

from tiny_runs import tiny


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    """A tiny walker made lopsided on purpose, so that its mirror image differs from it."""
    path = train(tiny(tmp_path_factory.mktemp("ckpt"))).checkpoint
    meta, state = load_checkpoint(path)
    actor = dict(state["actor_state_dict"])
    actor["mlp.0.bias"] = actor["mlp.0.bias"] + torch.linspace(-1.0, 1.0, actor["mlp.0.bias"].numel())
    actor["obs_normalizer._mean"] = actor["obs_normalizer._mean"] + 0.3  # a normaliser that is not the identity
    lopsided = path.with_name("lopsided.pt")
    save_checkpoint(lopsided, meta, {"actor_state_dict": actor, "critic_state_dict": state["critic_state_dict"]})
    return lopsided


def _observations(meta, n=32):
    rng = np.random.default_rng(0)
    return {g: rng.normal(scale=2.0, size=(n, d)).astype(np.float32) for g, d in meta.obs_dims.items()}


def test_the_symmetric_policy_is_the_mean_of_the_policy_and_its_mirror_and_equivariant(checkpoint, tmp_path):
    res = CliRunner().invoke(app, ["symmetrize", "--checkpoint", str(checkpoint), "--out", str(tmp_path / "sym.pt")])
    assert res.exit_code == 0, res.output
    meta, policy = load_policy(checkpoint)
    sym_meta, sym = load_policy(tmp_path / "sym.pt")
    maps = observation_maps(meta.obs_dims, eval_env_config(meta).observation)
    obs = _observations(meta)
    mirrored = {g: mirror(v, maps[g]) for g, v in obs.items()}
    original, in_mirror = policy(obs), mirror(policy(mirrored), action_map())
    assert np.abs(original - in_mirror).max() > 0.05  # the test walker really is lopsided
    assert np.allclose(sym(obs), (original + in_mirror) / 2, atol=1e-4)
    assert np.allclose(sym(mirrored), mirror(sym(obs), action_map()), atol=1e-4)  # symmetric, exactly
    assert sym_meta.actor_hidden_dims == tuple(2 * d for d in meta.actor_hidden_dims)
    assert sym_meta.critic_hidden_dims == tuple(2 * d for d in meta.critic_hidden_dims)
    assert sym_meta.symmetrized_from == str(checkpoint) and sym_meta.iteration == meta.iteration
    assert "optimizer_state_dict" not in load_checkpoint(tmp_path / "sym.pt")[1]
    assert evaluate(tmp_path / "sym.pt", episodes=2, num_envs=2,
                    env_overrides={"termination": {"episode_seconds": 0.2}}).episodes == 2  # it runs


def test_the_symmetric_value_reads_a_state_and_its_mirror_alike(checkpoint, tmp_path):
    from starter_kit_schedule.trainer.symmetrize import mirror_matrix, symmetrize_net

    meta, state = load_checkpoint(checkpoint)
    maps = observation_maps(meta.obs_dims, eval_env_config(meta).observation)
    groups = meta.obs_groups["critic"]
    obs_mirror = torch.block_diag(*(mirror_matrix(maps[g]) for g in groups)).float()
    net = symmetrize_net(state["critic_state_dict"], obs_mirror.double(), None)
    x = torch.randn(8, obs_mirror.shape[0])

    def value(weights, inputs):
        layers = sorted({k.rsplit(".", 1)[0] for k in weights if k.startswith("mlp.")}, key=lambda k: int(k.split(".")[1]))
        mean, std = weights["obs_normalizer._mean"], weights["obs_normalizer._std"]
        h = (inputs - mean) / (std + 1e-2)
        for i, layer in enumerate(layers):
            h = h @ weights[layer + ".weight"].T + weights[layer + ".bias"]
            h = torch.nn.functional.elu(h) if i < len(layers) - 1 else h
        return h

    original = value(state["critic_state_dict"], x)
    mirrored = value(state["critic_state_dict"], x @ obs_mirror.T)
    assert torch.allclose(value(net, x), (original + mirrored) / 2, atol=1e-4)
    assert torch.allclose(value(net, x @ obs_mirror.T), value(net, x), atol=1e-4)


def test_symmetrize_refuses_a_missing_checkpoint_and_never_overwrites(checkpoint, tmp_path):
    runner = CliRunner()
    res = runner.invoke(app, ["symmetrize", "--checkpoint", str(tmp_path / "nope.pt"), "--out", str(tmp_path / "s.pt")])
    assert res.exit_code == 2 and "nope.pt" in res.stderr and not (tmp_path / "s.pt").exists()
    (tmp_path / "mine.pt").write_bytes(b"the user's file")
    res = runner.invoke(app, ["symmetrize", "--checkpoint", str(checkpoint), "--out", str(tmp_path / "mine.pt")])
    assert res.exit_code == 2 and "exists" in res.stderr
    assert (tmp_path / "mine.pt").read_bytes() == b"the user's file"


def test_a_leg_warm_started_from_a_symmetric_walker_keeps_its_function_and_records_it(checkpoint, tmp_path):
    from starter_kit_schedule.trainer.config import WarmStart
    from starter_kit_schedule.trainer.lineage import lineage, replay_configs
    from starter_kit_schedule.trainer.symmetrize import symmetrize_weights
    from tiny_runs import TINY_PPO

    sym = symmetrize_weights(checkpoint, tmp_path / "sym.pt")
    wide = TINY_PPO.model_copy(update={"actor_hidden_dims": (64, 64), "critic_hidden_dims": (64, 64)})
    cfg = tiny(tmp_path, "leg", iterations=1, seed=4, ppo=wide,
               warm_start=WarmStart(checkpoint=sym, learning_rate=1e-12, freeze_normalizer=True))
    leg = train(cfg).checkpoint
    meta, policy = load_policy(sym)
    obs = _observations(meta)
    assert np.allclose(load_policy(leg)[1](obs), policy(obs), atol=1e-3)  # a near-zero step: the same policy
    chain = lineage(leg)
    assert chain.legs[-2].symmetrized_from == str(checkpoint) and chain.legs[-1].symmetrized_from is None
    assert chain.gap is None  # the tiny walker was trained from scratch: a replay would start there
    with pytest.raises(CheckpointError, match="symmetrised after training"):
        replay_configs(chain, tmp_path / "replay")
