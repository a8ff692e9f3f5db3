"""The trainer: run folders, checkpoints, determinism, warm start vs resume, deadline, NaN."""

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from starter_kit_schedule.trainer import metrics
from starter_kit import make_env
from starter_kit_schedule.trainer.checkpoint import CheckpointError, load_checkpoint, policy_overrides, save_checkpoint
from starter_kit_schedule.trainer.config import PPOConfig, TrainConfig, WarmStart
from starter_kit_schedule.trainer.trainer import Trainer, load_policy, rebuild, train
from tiny_runs import TINY_PPO, tiny


def test_run_folder_checkpoints_and_tags(tmp_path):
    cfg = tiny(tmp_path)
    result = train(cfg)
    assert result.stopped == "completed" and result.iterations == 2 and result.env_steps == 128
    resolved = json.loads((cfg.run_dir / "resolved_config.json").read_text())
    assert resolved["seed"] == 0 and resolved["reward_id"].startswith("flat_nav_v3@")
    assert resolved["env"]["env_id"] == "vbot_navigation_section001"
    names = sorted(p.name for p in (cfg.run_dir / "checkpoints").iterdir())
    assert names == ["latest.pt", "model_000001.pt", "model_000002.pt"]  # no temp files left behind
    meta, state = load_checkpoint(result.checkpoint)
    assert meta.iteration == 2 and meta.env_steps == 128 and meta.obs_dims == {"policy": 54, "critic": 58}
    assert meta.num_actions == 12 and meta.config_hash == cfg.config_hash() and meta.reward_id == resolved["reward_id"]
    assert {"actor_state_dict", "critic_state_dict", "optimizer_state_dict"} <= set(state)
    tags = metrics.read_scalars(cfg.run_dir)
    for tag in (metrics.LEARNING_RATE, metrics.FPS, metrics.ACTION_STD, metrics.ENV_STEPS, "Loss/value"):
        assert [step for step, _ in tags[tag]] == [1, 2]


def test_the_kl_that_moves_the_adaptive_lr_is_logged_with_its_share_past_the_bound(tmp_path):
    # desired_kl this small puts every mini-batch past its bound but each update's first (the policy has not
    # moved yet: KL 0): one cut of 1.5 per iteration of 2 mini-batches, and the log says so
    ppo = TINY_PPO.model_copy(update={"schedule": "adaptive", "desired_kl": 1e-12, "learning_rate": 1e-3})
    cfg = tiny(tmp_path, ppo=ppo)
    result = train(cfg)
    tags = metrics.read_scalars(cfg.run_dir)
    assert [step for step, _ in tags["Loss/kl_mean"]] == [1, 2] and all(v > 0 for _, v in tags["Loss/kl_mean"])
    assert [v for _, v in tags["Loss/kl_over_bound"]] == [0.5, 0.5]
    assert result.learning_rate == pytest.approx(1e-3 / 1.5 ** 2)
    fixed = tiny(tmp_path, "fixed", ppo=TINY_PPO.model_copy(update={"schedule": "fixed"}))
    train(fixed)
    assert "Loss/kl_mean" not in metrics.read_scalars(fixed.run_dir)  # a fixed schedule computes no KL


def test_episode_tags_reach_tensorboard(tmp_path):
    cfg = tiny(tmp_path, env_overrides={"termination": {"episode_seconds": 0.05}})
    train(cfg)
    tags = metrics.read_scalars(cfg.run_dir)
    assert metrics.SUCCESS_RATE in tags and metrics.FALL_RATE in tags and metrics.MEAN_REWARD in tags
    assert metrics.TERM_PREFIX + "progress" in tags and metrics.TERM_PREFIX + "termination" in tags


def test_same_seed_same_first_iterations(tmp_path):
    a = Trainer(tiny(tmp_path, "a", iterations=1))  # one trainer at a time, as in a process
    a.learn()
    b = Trainer(tiny(tmp_path, "b", iterations=1))
    b.learn()
    for pa, pb in zip(a.alg.actor.parameters(), b.alg.actor.parameters()):
        assert torch.equal(pa, pb)
    c = Trainer(tiny(tmp_path, "c", iterations=1, seed=1))
    c.learn()
    assert not all(torch.equal(pa, pc) for pa, pc in zip(a.alg.actor.parameters(), c.alg.actor.parameters()))


def test_warm_start_loads_weights_and_sets_the_asked_lr(tmp_path):
    source = train(tiny(tmp_path, "source"))
    cfg = tiny(tmp_path, "warm", warm_start=WarmStart(checkpoint=source.checkpoint, learning_rate=1.23e-4,
                                                      freeze_normalizer=True))
    trainer = Trainer(cfg)
    assert trainer.learning_rate == pytest.approx(1.23e-4)  # the optimizer's own LR, not the saved one
    assert trainer.alg.optimizer.state_dict()["state"] == {}  # a fresh optimizer
    _, state = load_checkpoint(source.checkpoint)
    for k, v in state["actor_state_dict"].items():
        assert torch.equal(trainer.alg.actor.state_dict()[k], v)
    norm_before = trainer.alg.actor.obs_normalizer._mean.clone()
    result = trainer.learn()
    assert result.learning_rate == pytest.approx(1.23e-4)  # "fixed": the adaptive schedule would undo it
    assert metrics.read_scalars(cfg.run_dir)[metrics.LEARNING_RATE][0][1] == pytest.approx(1.23e-4)
    assert torch.equal(trainer.alg.actor.obs_normalizer._mean, norm_before)  # frozen
    assert json.loads((cfg.run_dir / "resolved_config.json").read_text())["warm_start_effective_lr"] == \
        pytest.approx(1.23e-4)


def test_a_warm_start_can_rebase_its_normalisers_on_the_new_env_keeping_the_policy(tmp_path):
    """A flat-ground policy moved to section 1 with refit_normalizer_steps: its normalisers take the
    spread its inputs have there (the height scan's grows on the bumps), and actor and critic still
    compute what the checkpoint computes."""
    source = train(tiny(tmp_path, "flat", env_overrides={"observation": {"height_scan": True}}))
    steps = 30
    at_the_field = {"task": {"spawn": {"x": [-4.5, 4.5], "y": [-1.7, -1.55]}}}  # the scan reaches past its eased edge
    cfg = tiny(tmp_path, "bumps", env_id="vbot_navigation_section01", env_overrides=at_the_field,
               warm_start=WarmStart(checkpoint=source.checkpoint, learning_rate=1e-4, refit_normalizer_steps=steps))
    trainer = Trainer(cfg)
    meta, state = load_checkpoint(source.checkpoint)
    before = {name: rebuild(meta, state, name, source.checkpoint) for name in ("actor", "critic")}
    obs = trainer.venv.get_observations()
    for name, model in (("actor", trainer.alg.actor), ("critic", trainer.alg.critic)):
        norm = model.obs_normalizer
        assert int(norm.count) == steps * cfg.num_envs
        old_std = state[f"{name}_state_dict"]["obs_normalizer._std"]
        assert not torch.allclose(norm._std, old_std)
        with torch.inference_mode():
            torch.testing.assert_close(model(obs), before[name](obs), rtol=1e-4, atol=1e-4)
    scan = slice(meta.obs_dims["policy"], None)  # the actor reads policy, then height_scan
    old_scan = state["actor_state_dict"]["obs_normalizer._std"][0, scan]
    assert trainer.alg.actor.obs_normalizer._std[0, scan].max() > 2 * old_scan.max()  # rays over the bump field
    with pytest.raises(ValueError, match="ppo.obs_normalization is off"):
        tiny(tmp_path, "x", ppo=TINY_PPO.model_copy(update={"obs_normalization": False}),
             warm_start=WarmStart(checkpoint=source.checkpoint, learning_rate=1e-4, refit_normalizer_steps=2))


def test_resume_continues_iteration_optimizer_and_rng(tmp_path):
    cfg = tiny(tmp_path, iterations=4)
    first = Trainer(cfg).learn(callback=lambda p: p.iteration == 2)  # "interrupted" after 2
    assert first.stopped == "callback" and first.iterations == 2
    saved_meta, saved = load_checkpoint(cfg.run_dir / "checkpoints" / "latest.pt")
    resumed = Trainer(cfg, resume=True)
    assert resumed.iteration == 2 and resumed.env_steps == 128
    assert resumed.learning_rate == pytest.approx(saved_meta.learning_rate)
    assert resumed.alg.optimizer.state_dict()["state"]  # Adam moments restored
    assert torch.equal(torch.get_rng_state(), saved["torch_rng"])
    done = resumed.learn()
    assert done.stopped == "completed" and done.iterations == 4
    assert [s for s, _ in metrics.read_scalars(cfg.run_dir)[metrics.ENV_STEPS]][-2:] == [3, 4]


def test_deadline_stops_cleanly_and_saves(tmp_path):
    cfg = tiny(tmp_path, iterations=1000, deadline_s=0.5, save_every=10_000)
    result = train(cfg)
    assert result.stopped == "deadline" and 0 < result.iterations < 1000
    assert load_checkpoint(result.checkpoint)[0].iteration == result.iterations


def test_nan_loss_stops_as_diverged_keeping_the_last_good_checkpoint(tmp_path):
    trainer = Trainer(tiny(tmp_path, iterations=5))
    real_update, calls = trainer.alg.update, []

    def update():
        calls.append(1)
        losses = real_update()
        return {k: (float("nan") if len(calls) == 3 else v) for k, v in losses.items()}

    trainer.alg.update = update
    result = trainer.learn()
    assert result.stopped == "diverged" and result.iterations == 3
    assert result.checkpoint.name == "model_000002.pt"
    assert not (tmp_path / "run" / "checkpoints" / "model_000003.pt").exists()


def test_checkpoint_errors_name_the_problem(tmp_path):
    result = train(tiny(tmp_path))
    with pytest.raises(CheckpointError, match="does not exist"):
        load_checkpoint(tmp_path / "nope.pt")
    bad = tmp_path / "corrupt.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="unreadable"):
        load_checkpoint(bad)
    meta, state = load_checkpoint(result.checkpoint)
    other = save_checkpoint(tmp_path / "other.pt", meta.model_copy(update={"obs_dims": {"policy": 60, "critic": 64}}),
                            state)
    with pytest.raises(CheckpointError, match="observation group 'policy' of size 60"):
        Trainer(tiny(tmp_path, "w", warm_start=WarmStart(checkpoint=other, learning_rate=1e-4)))
    with pytest.raises(Exception, match="Extra inputs"):
        TrainConfig(num_envz=4)


def test_load_policy_acts_deterministically(tmp_path):
    result = train(tiny(tmp_path))
    meta, policy = load_policy(result.checkpoint)
    obs = {"policy": np.random.default_rng(0).normal(size=(3, 54)), "critic": np.zeros((3, 58))}
    a1, a2 = policy(obs), policy(obs)
    assert a1.shape == (3, 12) and np.array_equal(a1, a2)


def test_warm_start_can_add_an_observation_group_without_changing_the_policy(tmp_path):
    source = train(tiny(tmp_path, "plain"))  # reads the 54 numbers only
    cfg = tiny(tmp_path, "scan", env_overrides={"observation": {"height_scan": True}},
               warm_start=WarmStart(checkpoint=source.checkpoint, learning_rate=1e-4))
    widened = Trainer(cfg)
    assert widened.obs_groups["actor"] == ["policy", "height_scan"]
    _, old_policy = load_policy(source.checkpoint)
    obs = {k: v.copy() for k, v in widened.env.obs.items()}
    np.testing.assert_allclose(widened.policy()(obs), old_policy(obs), atol=1e-5)  # same actions as before
    obs["height_scan"] += 0.3  # the new inputs start with zero weights
    np.testing.assert_allclose(widened.policy()(obs), old_policy(obs), atol=1e-5)


@pytest.fixture(scope="module")
def unclipped_checkpoint(tmp_path_factory):
    """A tiny run without the action clip (the organisers' kit) and with a training-only spawn ring."""
    return train(tiny(tmp_path_factory.mktemp("unclipped"), env_overrides={
        "control": {"action_clip": None}, "task": {"spawn_radius": [1.0, 2.0]}})).checkpoint


def test_a_checkpoint_carries_its_control_law_to_evaluation(unclipped_checkpoint, tmp_path):
    """A policy trained without the action clip must be evaluated and played without it too; the
    training-only overrides (here the spawn ring) must not follow it."""
    meta, _ = load_checkpoint(unclipped_checkpoint)
    overrides = policy_overrides(meta)
    assert overrides == {"control": {"action_clip": None}}
    env = make_env(meta.env_id, num_envs=1, seed=0, **overrides)
    assert env.cfg.control.action_clip is None and env.cfg.task.spawn_radius != (1.0, 2.0)
    plain = meta.model_copy(update={"train_config_json": tiny(tmp_path, "plain").model_dump_json()})
    assert policy_overrides(plain) == {}


def test_a_checkpoint_is_evaluated_on_the_route_it_was_trained_to_follow(unclipped_checkpoint, tmp_path):
    """A stage's route (the stairs' right-hand flights) is the competitor's steering, not a training
    aid: evaluation on the checkpoint's own env follows it (the default route's left flights are
    another task), on another env it does not, and an evaluation's own route wins."""
    from starter_kit_schedule.trainer.evaluate import eval_env_config

    meta, _ = load_checkpoint(unclipped_checkpoint)
    right = [{"name": "right_stairs", "x": 2.0, "y": 12.2}, {"name": "finish_bingwu", "x": 0.0, "y": 24.33}]
    run = tiny(tmp_path, "route", env_id="vbot_navigation_stairs", env_overrides={"task": {"waypoints": right}})
    stairs = meta.model_copy(update={"env_id": "vbot_navigation_stairs", "train_config_json": run.model_dump_json()})
    assert [w.name for w in eval_env_config(stairs).task.waypoints] == ["right_stairs", "finish_bingwu"]
    assert eval_env_config(stairs, "vbot_navigation_section02").task.waypoints[0].name == "waves"
    own = [{"name": "deck", "x": -3.0, "y": 18.0}]
    assert [w.name for w in eval_env_config(stairs, None, {"task": {"waypoints": own}}).task.waypoints] == ["deck"]
    assert eval_env_config(meta).env_id == meta.env_id  # a run without a route: the env's own


def test_a_warm_start_that_changes_the_control_law_says_so(unclipped_checkpoint, tmp_path):
    ws = WarmStart(checkpoint=unclipped_checkpoint, learning_rate=1e-4)
    clipped = Trainer(tiny(tmp_path, "clipped", warm_start=ws))
    assert clipped.warm_start_control_changes == ["action_clip: None → 1.0"]
    resolved = json.loads((tmp_path / "clipped" / "resolved_config.json").read_text())
    assert resolved["warm_start_control_changes"] == ["action_clip: None → 1.0"]
    same = Trainer(tiny(tmp_path, "same", warm_start=ws, env_overrides={"control": {"action_clip": None}}))
    assert same.warm_start_control_changes == []


def test_noise_floor_lifts_collapsed_dimensions_of_a_warm_start(tmp_path):
    source = train(tiny(tmp_path, "source"))
    meta, state = load_checkpoint(source.checkpoint)
    std = state["actor_state_dict"]["distribution.std_param"]
    std[:3] = 1e-3  # as the shipped walker's collapsed joints
    save_checkpoint(tmp_path / "collapsed.pt", meta, state)
    floor = TINY_PPO.model_copy(update={"min_noise_std": 0.05})
    trainer = Trainer(tiny(tmp_path, "warm", ppo=floor,
                           warm_start=WarmStart(checkpoint=tmp_path / "collapsed.pt", learning_rate=1e-4)))
    dist = trainer.alg.get_policy().distribution
    dist.update(torch.zeros(1, 12))  # what rsl-rl samples actions with
    out = dist.std.detach()[0]
    assert out[:3].tolist() == pytest.approx([0.05] * 3) and torch.all(out[3:] == std[3:].clamp(min=0.05))


def test_mirror_augmentation_appends_the_mirrored_batch():
    from tensordict import TensorDict

    from starter_kit import symmetry
    from starter_kit_schedule.trainer.mirror import mirror_augmentation
    maps = {"policy": symmetry.policy_map(), "critic": symmetry.critic_map()}
    obs = TensorDict({"policy": torch.randn(5, 54), "critic": torch.randn(5, 58)}, batch_size=[5])
    actions = torch.randn(5, 12)
    aug_obs, aug_actions = mirror_augmentation(maps)(env=None, obs=obs, actions=actions)
    assert aug_obs.batch_size[0] == 10 and aug_actions.shape == (10, 12)
    assert torch.equal(aug_obs["policy"][:5], obs["policy"])
    np.testing.assert_allclose(aug_obs["critic"][5:].numpy(), symmetry.mirror(obs["critic"].numpy(), maps["critic"]))
    np.testing.assert_allclose(aug_actions[5:].numpy(), symmetry.mirror(actions.numpy(), symmetry.action_map()))


def test_symmetry_augmentation_trains_on_every_batch_and_its_mirror(tmp_path):
    ppo = PPOConfig(**{**TINY_PPO.model_dump(), "symmetry_augmentation": True})
    cfg = tiny(tmp_path, ppo=ppo, env_overrides={"observation": {"height_scan": True}})
    trainer = Trainer(cfg)
    augment, sizes = trainer.alg.symmetry.data_augmentation_func, []

    def spy(**kw):
        out = augment(**kw)
        if kw["obs"] is not None:  # (the mirror-loss logging call mirrors action means only)
            sizes.append((kw["obs"].batch_size[0], out[0].batch_size[0], out[1].shape[0]))
        return out

    trainer.alg.symmetry.data_augmentation_func = spy
    trainer.learn()
    assert len(sizes) == 2 * 2 and all(after == 2 * before == acts for before, after, acts in sizes)
    assert [step for step, _ in metrics.read_scalars(cfg.run_dir)["Loss/symmetry"]] == [1, 2]
    plain = Trainer(tiny(tmp_path, "plain"))
    assert plain.alg.symmetry is None


def test_the_logged_mirror_loss_is_rsl_rls_without_a_second_actor_forward(tmp_path):
    from rsl_rl.extensions import Symmetry

    from starter_kit_schedule.trainer.trainer import MirrorLossFromTheUpdate

    ppo = PPOConfig(**{**TINY_PPO.model_dump(), "symmetry_augmentation": True})
    cfg = tiny(tmp_path, ppo=ppo, env_overrides={"observation": {"height_scan": True}})
    trainer = Trainer(cfg)
    ext, pairs, forwards = trainer.alg.symmetry, [], []
    assert isinstance(ext, MirrorLossFromTheUpdate)
    actor_forward = trainer.alg.actor.forward

    def counted(*a, **k):
        forwards.append(1)
        return actor_forward(*a, **k)

    def both(actor, batch, n):
        forwards.clear()
        ours = MirrorLossFromTheUpdate.compute_loss(ext, actor, batch, n)
        ran = len(forwards)
        theirs = Symmetry.compute_loss(ext, actor, batch, n)  # rsl-rl's: the actor once more over the batch
        pairs.append((ours.item(), theirs.item(), ran, len(forwards) - ran))
        return ours

    trainer.alg.actor.forward = counted
    ext.compute_loss = both
    trainer.learn()
    assert len(pairs) == 2 * 2  # iterations × mini-batches
    for ours, theirs, ours_ran, theirs_ran in pairs:
        assert ours == pytest.approx(theirs, rel=1e-5, abs=1e-9) and ours_ran == 0 and theirs_ran == 1
    assert Trainer(tiny(tmp_path, "rsl"), rsl_mirror_log=True).alg.symmetry is None  # no augmentation, no extension
    assert type(Trainer(tiny(tmp_path, "rsl2", ppo=ppo), rsl_mirror_log=True).alg.symmetry) is Symmetry


@pytest.mark.parametrize("path", sorted((Path(__file__).parents[1] / "starter_kit_schedule" / "configs").glob("*.yaml")),
                         ids=lambda p: p.stem)
def test_shipped_train_configs_load_with_their_env_and_reward(path):
    from reward_library.library import load_variant
    from starter_kit import env_config
    from starter_kit_schedule.cli.training import _load_train_config

    cfg, _ = _load_train_config(path)
    env_config(cfg.env_id, **cfg.env_overrides)
    assert load_variant(cfg.reward).name == cfg.reward


def test_critic_warmup_trains_only_the_critic_then_the_actor_and_noise_is_reset(tmp_path):
    source = train(tiny(tmp_path, "source"))
    cfg = tiny(tmp_path, "warm", iterations=3, warm_start=WarmStart(
        checkpoint=source.checkpoint, learning_rate=1e-3, schedule="adaptive", critic_warmup_iterations=2,
        noise_std=0.3))
    trainer = Trainer(cfg)
    assert torch.allclose(trainer.alg.actor.distribution.std_param, torch.full((12,), 0.3))
    actor0 = {k: v.clone() for k, v in trainer.alg.actor.state_dict().items() if "normalizer" not in k}
    critic0 = {k: v.clone() for k, v in trainer.alg.critic.state_dict().items() if "normalizer" not in k}
    trainer.learn(callback=lambda p: p.iteration == 2)
    assert all(torch.equal(trainer.alg.actor.state_dict()[k], v) for k, v in actor0.items())
    assert not all(torch.equal(trainer.alg.critic.state_dict()[k], v) for k, v in critic0.items())
    assert trainer.learning_rate == pytest.approx(1e-3)  # held fixed while the KL is zero
    assert all(p.requires_grad for p in trainer.alg.actor.parameters())
    trainer.learn()  # iteration 3: the actor follows
    assert not all(torch.equal(trainer.alg.actor.state_dict()[k], v) for k, v in actor0.items())


def test_a_warm_start_can_keep_the_terrain_levels_its_checkpoint_ended_on(tmp_path):
    """A continuation leg goes on where its champion's worlds were on the levels (course-9's legs each
    re-climbed from levels 0-6); without keep_levels the worlds start on the env's start levels."""
    levels = {"count": 3, "min_difficulty": 0.0, "start_max_level": 2}
    stairs = dict(env_id="vbot_navigation_stairs", env_overrides={"terrain": {"levels": levels}})
    source = train(tiny(tmp_path, "source", iterations=1, **stairs))
    _, state = load_checkpoint(source.checkpoint)
    saved = json.loads(state["rng_json"])["terrain_levels"]["world_level"]
    assert len(set(saved)) > 1  # spread over the levels: a copy is told from a fresh start
    low = dict(env_id="vbot_navigation_stairs",
               env_overrides={"terrain": {"levels": {**levels, "start_max_level": 0}}})

    def warm(name, keep, **kw):
        ws = WarmStart(checkpoint=source.checkpoint, learning_rate=1e-4, keep_levels=keep)
        return Trainer(tiny(tmp_path, name, iterations=1, warm_start=ws, **{**low, **kw}))

    assert warm("fresh", False).env.arena.world_level.tolist() == [0] * len(saved)
    kept = warm("kept", True).env
    assert kept.arena.world_level.tolist() == saved
    landing = np.tile((2.0, 14.9), (len(saved), 1))  # and each world stands on its own level's course
    heights = kept.arena.surface_height(landing, worlds=np.arange(len(saved)))
    assert np.argsort(heights, kind="stable").tolist() == np.argsort(saved, kind="stable").tolist()
    fewer = warm("fewer", True, num_envs=4).env.arena.world_level.tolist()
    assert len(fewer) == 4 and set(fewer) <= set(saved)
    plain = train(tiny(tmp_path, "plain", iterations=1, env_id="vbot_navigation_stairs"))
    with pytest.raises(CheckpointError, match="saved by a run without terrain levels"):
        Trainer(tiny(tmp_path, "none", iterations=1, **low,
                     warm_start=WarmStart(checkpoint=plain.checkpoint, learning_rate=1e-4, keep_levels=True)))
