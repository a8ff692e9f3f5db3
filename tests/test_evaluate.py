"""Held-out evaluation and the train / eval / play commands."""

import dataclasses
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from starter_kit import make_env
from starter_kit_schedule.cli import app
from starter_kit_schedule.cli.training import _lying
from starter_kit.core import EpisodeRecords
from starter_kit_schedule.trainer.evaluate import (EVAL_SEED_BASE, collect_episodes, evaluate, failures, fall_causes,
                                                   fall_phases, fall_turn_sides, missed_centre, summarize)
from starter_kit_schedule.trainer.trainer import train

from tiny_runs import tiny

SHORT = {"termination": {"episode_seconds": 0.2}}


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    return train(tiny(tmp_path_factory.mktemp("ckpt"))).checkpoint


def test_every_world_contributes_its_first_episodes():
    env = make_env("vbot_navigation_section001", num_envs=4, seed=0, termination={"episode_seconds": 0.05})
    env.qpos[0, 2] = 0.05  # world 0 falls at once: it must not crowd out the others
    ep = collect_episodes(env, lambda obs: np.zeros((4, 12)), episodes=8)
    assert len(ep) == 8 and sorted(ep.env_ids.tolist()) == [0, 0, 1, 1, 2, 2, 3, 3]


def test_falls_are_told_apart_by_phase():
    """Start-up (first 2 s), en route, after reaching the centre; diverged episodes are not scored."""
    b = lambda *v: np.array(v, bool)  # noqa: E731
    n = 5
    ep = EpisodeRecords(
        env_ids=np.arange(n), length=np.array([150, 400, 700, 4000, 100]), returns=np.zeros(n), term_sums={},
        event_steps={"centre": np.array([-1, -1, 600, 500, -1])}, fell=b(1, 1, 1, 0, 1),
        out_of_bounds=b(0, 0, 0, 0, 0), timed_out=b(0, 0, 0, 1, 0), diverged=b(0, 0, 0, 0, 1),
        final_distance=np.zeros(n), min_distance=np.zeros(n), spawn=np.zeros((n, 3)),
        spawn_heading_error=np.array([2.9, -3.0, 3.1, 1.0, 2.0]), final_base_height=np.full(n, 0.27),
        arrival_speed=np.full(n, np.nan), final_pos=np.zeros((n, 3)), fall_cause=np.zeros(n, np.int8))
    assert fall_phases(ep, dt=0.01) == {"start_up": 1, "en_route": 1, "after_centre": 1}
    # the diverged world 4 is not scored; the timed-out world 3 did not fall
    assert fall_turn_sides(ep) == {"left": 2, "right": 1}


def test_a_fall_records_what_made_it_one():
    """A dog tipped over in the air falls by tilt alone; one set down with its base in the ground by the low
    base and its fall box's contact; the evaluation counts each cause and names it on the failure."""
    env = make_env("vbot_navigation_section001", num_envs=3, seed=0)
    env.reset()
    env.qpos[0, 2], env.qpos[0, 3:7] = 1.0, [np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0]  # rolled 90 deg, 1 m up
    env.qpos[1, 2] = 0.05  # upright, the base box in the ground
    env.physics.forward()
    r = env.step(np.zeros((3, 12)))
    assert r.terminated.tolist() == [True, True, False]
    got = {int(w): int(c) for w, c in zip(r.episodes.env_ids, r.episodes.fall_cause)}
    assert got == {0: 0b010, 1: 0b101}  # FALL_CAUSES: body_contact, tilt, low_base
    ep = r.episodes
    assert fall_causes(ep) == {"body_contact": 1, "tilt": 1, "low_base": 1}
    assert [f.cause for f in failures(ep, dt=env.dt)] == ["tilt", "body_contact+low_base"]


def test_failures_list_each_scored_fall_and_exit_with_its_spawn():
    b = lambda *v: np.array(v, bool)  # noqa: E731
    n = 4
    ep = EpisodeRecords(
        env_ids=np.array([3, 3, 7, 9]), length=np.array([150, 900, 2000, 80]), returns=np.zeros(n), term_sums={},
        event_steps={"centre": np.array([-1, -1, 600, -1])}, fell=b(1, 0, 0, 1),
        out_of_bounds=b(0, 1, 0, 0), timed_out=b(0, 0, 1, 0), diverged=b(0, 0, 0, 1),
        final_distance=np.array([9.0, 12.5, 0.1, 5.0]), min_distance=np.array([8.5, 4.0, 0.05, 5.0]),
        spawn=np.array([[10.0, 1.0, 3.0], [-2.0, 11.0, -1.5], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]),
        spawn_heading_error=np.array([-2.5, 0.5, 0.0, 1.0]), final_base_height=np.array([0.05, 0.27, 0.27, 0.1]),
        arrival_speed=np.full(n, np.nan), final_pos=np.zeros((n, 3)), fall_cause=np.zeros(n, np.int8))
    got = failures(ep, dt=0.01)
    assert [(f.episode, f.world, f.kind, f.phase) for f in got] == [(0, 3, "fell", "start_up"),
                                                                     (1, 3, "out_of_bounds", "en_route")]
    assert got[0].at_s == pytest.approx(1.5) and (got[0].spawn_x, got[0].spawn_y, got[0].spawn_yaw) == (10.0, 1.0, 3.0)
    assert got[1].min_distance == 4.0 and got[1].final_distance == 12.5
    assert (got[0].spawn_heading_error, got[1].spawn_heading_error) == (-2.5, 0.5)


def test_missed_centre_lists_the_dogs_that_timed_out_short_of_it():
    b = lambda *v: np.array(v, bool)  # noqa: E731
    n = 4
    ep = EpisodeRecords(
        env_ids=np.array([0, 1, 2, 3]), length=np.array([4000, 4000, 300, 4000]), returns=np.zeros(n), term_sums={},
        event_steps={"centre": np.array([650, -1, -1, -1])}, fell=b(0, 0, 1, 0),
        out_of_bounds=b(0, 0, 0, 0), timed_out=b(1, 1, 0, 1), diverged=b(0, 0, 0, 1),
        final_distance=np.array([0.1, 3.2, 9.0, 5.0]), min_distance=np.array([0.05, 3.0, 8.0, 5.0]),
        spawn=np.array([[10.0, 0.0, 0.0], [0.0, 10.5, 1.0], [-10.0, 0.0, 2.0], [1.0, 1.0, 1.0]]),
        spawn_heading_error=np.array([0.1, -2.9, 3.0, 1.0]), final_base_height=np.array([0.27, 0.15, 0.05, 0.27]),
        arrival_speed=np.array([1.2, np.nan, np.nan, np.nan]), final_pos=np.zeros((n, 3)),
        fall_cause=np.array([0, 0, 4, 0], np.int8))
    got = missed_centre(ep, dt=0.01)
    # world 0 arrived, world 2 fell (a failure, not a miss), world 3 diverged (not scored)
    assert [(f.episode, f.kind, f.phase, f.at_s, f.final_distance) for f in got] == [(1, "timed_out", "en_route", 40.0, 3.2)]
    assert got[0].final_base_height == 0.15  # lying on a thigh: down, but no body contact, so no fall
    assert summarize(ep, dt=0.01)["arrival_speed_p50"] == 1.2  # the one scored arrival
    # only world 0 arrived and stood to the time limit: its end distance, not the stalled or diverged ones'
    assert summarize(ep, dt=0.01)["stand_end_distance_max"] == 0.1
    assert failures(ep, dt=0.01)[0].arrival_speed is None  # world 2 fell before arriving
    assert [(f.episode, f.cause) for f in failures(ep, dt=0.01)] == [(2, "low_base")]
    assert [f.cause for f in missed_centre(ep, dt=0.01)] == [None]  # no fall, no cause
    assert missed_centre(dataclasses.replace(ep, event_steps={}), dt=0.01) == []  # a route task has no centre
    # the eval command says which stalled dogs are down; an older result without the height says nothing
    assert _lying(got[0]) == ", lying with its base 0.15 m up"
    assert _lying(got[0].model_copy(update={"final_base_height": 0.27})) == ""
    assert _lying(got[0].model_copy(update={"final_base_height": None})) == ""


def test_episodes_keep_the_heading_error_the_dog_spawned_with():
    """Recorded at reset (the observation's index 50 × π) and carried through collection unchanged."""
    env = make_env("vbot_navigation_section001", num_envs=3, seed=4, termination={"episode_seconds": 0.05})
    seen = []

    def policy(obs):
        seen.append(obs["policy"][:, 50] * np.pi)
        return np.zeros((3, 12))

    ep = collect_episodes(env, policy, episodes=3)
    at_spawn = seen[0]
    assert ep.spawn_heading_error[np.argsort(ep.env_ids)] == pytest.approx(at_spawn, abs=1e-5)
    assert np.abs(at_spawn).max() > 0.1  # random yaws, not a field left at zero
    assert ((ep.final_base_height > 0.2) & (ep.final_base_height < 0.31)).all()  # still dropping from 0.30 m


def test_episodes_keep_the_speed_of_the_first_arrival():
    """The horizontal speed on the step the dog first came within reach of the target; NaN if it never did."""
    env = make_env("vbot_navigation_section001", num_envs=2, seed=0, termination={"episode_seconds": 0.3})
    env.reset()
    env.qpos[0, :2] = (0.45, 0.0)  # world 0 slides into the 0.3 m circle; world 1 stays on the ring
    env.qvel[0, 0] = -1.5
    speeds, reached = [], []
    while True:
        r = env.step(np.zeros((2, 12)))
        speeds.append(np.hypot(*r.state.lin_vel_world[:, :2].T))
        reached.append(r.state.reached.copy())
        if r.episodes is not None:
            break
    first = int(np.argmax(np.array(reached)[:, 0]))
    assert np.array(reached)[first, 0] and first > 0  # arrived after some sliding, not at once
    got = r.episodes.arrival_speed[np.argsort(r.episodes.env_ids)]
    assert got[0] == pytest.approx(speeds[first][0]) and got[0] > 0.3
    assert np.isnan(got[1])


def test_evaluate_metrics_and_official_score(checkpoint):
    r = evaluate(checkpoint, episodes=20, num_envs=10, env_overrides=SHORT)
    assert r.episodes == 20 and r.diverged_episodes == 0
    assert r.time_out_rate + r.fall_rate + r.out_of_bounds_rate == pytest.approx(1.0)
    assert r.reach_centre_rate == 0.0 and r.time_to_centre_mean is None  # 0.2 s from 10 m: nobody arrives
    assert r.arrival_speed_p50 is None and r.arrival_speed_p90 is None
    assert r.official.rounds == 2 and r.official.max_points == 20 and r.official.worst == 0
    assert set(r.term_sums) >= {"progress", "termination"}
    assert sum(r.falls_by_phase.values()) == round(r.fall_rate * 20)
    assert len(r.failures) == round((r.fall_rate + r.out_of_bounds_rate) * 20)
    again = evaluate(checkpoint, episodes=20, num_envs=10, env_overrides=SHORT)
    assert again.mean_return == r.mean_return  # deterministic actions, same held-out seed
    other = evaluate(checkpoint, episodes=20, num_envs=10, seed=1, env_overrides=SHORT)
    assert other.mean_return != r.mean_return
    assert EVAL_SEED_BASE > 2**31 - 1


def test_cli_eval_json_and_bad_checkpoint(checkpoint, tmp_path):
    runner = CliRunner()
    res = runner.invoke(app, ["eval", "--checkpoint", str(checkpoint), "--episodes", "1", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["episodes"] == 1 and data["env_id"] == "vbot_navigation_section001"
    bad = tmp_path / "bad.pt"
    bad.write_text("garbage")
    res = runner.invoke(app, ["eval", "--checkpoint", str(bad), "--episodes", "1"])
    assert res.exit_code == 2 and "unreadable" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_cli_eval_set_shortens_the_episodes_and_records_it(checkpoint):
    runner = CliRunner()
    res = runner.invoke(app, ["eval", "--checkpoint", str(checkpoint), "--episodes", "2", "--json",
                              "--set", "termination.episode_seconds=0.1"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["env_overrides"] == {"termination": {"episode_seconds": 0.1}}
    assert data["env_steps"] <= 2 * 10  # 0.1 s at 100 Hz: at most 10 steps per episode
    assert data["mirrored"] is False
    res = runner.invoke(app, ["eval", "--checkpoint", str(checkpoint), "--episodes", "2", "--json", "--mirror",
                              "--set", "termination.episode_seconds=0.1"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["mirrored"] is True
    res = runner.invoke(app, ["eval", "--checkpoint", str(checkpoint), "--episodes", "2",
                              "--set", "termination.episode_secs=0.1"])
    assert res.exit_code == 2 and "termination.episode_secs" in res.stderr
    assert res.stdout == ""  # refused before any episode ran


def test_cli_train_then_play(tmp_path):
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text("num_envs: 8\nppo: {num_steps_per_env: 8, num_learning_epochs: 1, num_mini_batches: 2, "
                   "actor_hidden_dims: [16], critic_hidden_dims: [16]}\ntorch_threads: 1\n")
    runner = CliRunner()
    run = tmp_path / "run"
    res = runner.invoke(app, ["train", "--config", str(cfg), "--steps", "128", "--seed", "3", "--run-dir", str(run),
                              "--set", "ppo.num_learning_epochs=2", "--set", "env_overrides.termination.episode_seconds=5"])
    assert res.exit_code == 0, res.output
    assert (run / "checkpoints" / "latest.pt").exists()
    resolved = json.loads((run / "resolved_config.json").read_text())["train"]
    assert resolved["ppo"]["num_learning_epochs"] == 2 and resolved["ppo"]["num_mini_batches"] == 2  # merged, not replaced
    assert resolved["env_overrides"]["termination"] == {"episode_seconds": 5}
    res = runner.invoke(app, ["train", "--config", str(cfg), "--steps", "128", "--run-dir", str(run)])
    assert res.exit_code == 2 and "--resume" in res.stderr  # never overwrite a run
    before = (run / "resolved_config.json").read_text()
    for flags, culprit in ((["--seed", "4"], "--seed"), (["--schedule", "adaptive"], "--schedule"),
                           (["--deadline-minutes", "-5"], "deadline_s")):
        res = runner.invoke(app, ["train", "--resume", str(run), *flags])
        assert res.exit_code == 2 and culprit in res.stderr and len(res.stderr.strip().splitlines()) == 1
        assert (run / "resolved_config.json").read_text() == before  # refused before anything was touched
    res = runner.invoke(app, ["train", "--config", str(cfg), "--lr", "1e-4", "--run-dir", str(tmp_path / "x")])
    assert res.exit_code == 2 and "--warm-start" in res.stderr and not (tmp_path / "x").exists()
    res = runner.invoke(app, ["train", "--resume", str(run), "--deadline-minutes", "0.5"])
    assert res.exit_code == 0, res.output  # a new wall-clock budget for the same run
    assert json.loads((run / "resolved_config.json").read_text())["train"]["deadline_s"] == 30
    res = runner.invoke(app, ["play", "--checkpoint", str(run / "checkpoints" / "latest.pt"),
                              "--video", str(tmp_path / "p.mp4"), "--seconds", "0.2"])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "p.mp4").stat().st_size > 1000


def test_cli_train_bad_input(tmp_path):
    runner = CliRunner()
    bad = tmp_path / "bad.yaml"
    bad.write_text("num_envz: 8\n")
    res = runner.invoke(app, ["train", "--config", str(bad)])
    assert res.exit_code == 2 and "num_envz" in res.stderr and str(bad) in res.stderr
    res = runner.invoke(app, ["train", "--reward", "nope", "--run-dir", str(tmp_path / "r")])
    assert res.exit_code == 2 and "unknown reward variant 'nope'" in res.stderr
    res = runner.invoke(app, ["train", "--warm-start", str(tmp_path / "x.pt")])
    assert res.exit_code == 2 and "--lr" in res.stderr
    res = runner.invoke(app, ["train", "--set", "ppo.min_noise_stdd=0.2", "--run-dir", str(tmp_path / "r")])
    assert res.exit_code == 2 and "ppo.min_noise_stdd" in res.stderr
    res = runner.invoke(app, ["train", "--set", "ppo", "--run-dir", str(tmp_path / "r")])
    assert res.exit_code == 2 and "KEY=VALUE" in res.stderr
    assert not (tmp_path / "r").exists()  # nothing half-written


def test_cli_rank_evaluates_a_runs_checkpoints_on_the_same_episodes(checkpoint, tmp_path):
    import shutil

    folder = tmp_path / "run" / "checkpoints"
    folder.mkdir(parents=True)
    for it in (50, 100, 150):
        shutil.copy(checkpoint, folder / f"model_{it:06d}.pt")
    shutil.copy(checkpoint, folder / "latest.pt")  # not one of the numbered checkpoints: ignored
    runner = CliRunner()
    res = runner.invoke(app, ["rank", "--run-dir", str(tmp_path / "run"), "--last", "2", "--episodes", "1", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    names = sorted(r["checkpoint"].rsplit("/", 1)[1] for r in data["ranked"])
    assert names == ["model_000100.pt", "model_000150.pt"]  # the newest two
    assert data["ranked"][0]["fall_rate"] == data["ranked"][1]["fall_rate"]  # same weights, same episodes
    assert data["best"] == data["ranked"][0]["checkpoint"]
    assert all(r["trained_env_steps"] > 0 for r in data["ranked"])
    res = runner.invoke(app, ["rank", "--run-dir", str(tmp_path / "run"), "--last", "1", "--episodes", "1", "--json",
                              "--set", "termination.episode_seconds=0.1"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["ranked"][0]["env_overrides"] == {"termination": {"episode_seconds": 0.1}}
    res = runner.invoke(app, ["rank", "--run-dir", str(tmp_path)])
    assert res.exit_code == 2 and "no model_<iteration>.pt" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_cli_train_saves_and_exits_on_sigterm(tmp_path):
    # A kill between checkpoints used to lose up to save_every iterations: now the run stops at its
    # next callback, saves the iteration it reached and says how to resume.
    import os
    import signal
    import subprocess
    import sys

    cfg = tmp_path / "tiny.yaml"
    cfg.write_text("num_envs: 8\nppo: {num_steps_per_env: 8, num_learning_epochs: 1, num_mini_batches: 2, "
                   "actor_hidden_dims: [16], critic_hidden_dims: [16]}\ntorch_threads: 1\ncallback_every: 1\n"
                   "save_every: 1000\n")
    run = tmp_path / "run"
    cmd = [sys.executable, "-c", "from starter_kit_schedule.cli import app; app()", "train", "--config", str(cfg),
           "--steps", "100000000", "--seed", "3", "--run-dir", str(run),
           "--deadline-minutes", "3"]  # ends on its own (rc 0, failing below) if the signal is never sent
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env={**os.environ, "COLUMNS": "200"})
    lines = []
    for line in proc.stdout:  # the plain per-callback lines of a non-terminal stdout
        lines.append(line)
        if line.startswith("it 3/"):
            proc.send_signal(signal.SIGTERM)
            break
    out = "".join(lines) + proc.stdout.read()
    assert proc.wait(timeout=120) == 128 + signal.SIGTERM, out
    assert "interrupted" in out and f"--resume {run}" in out
    from starter_kit_schedule.trainer.checkpoint import load_checkpoint

    meta, _ = load_checkpoint(run / "checkpoints" / "latest.pt")
    assert 3 <= meta.iteration < 1000  # saved where it stopped, not at a periodic checkpoint


def test_the_kit_action_walker_is_evaluated_under_its_own_control_law():
    """The shipped fast walker was trained without the action clip (the organisers' kit): evaluated
    as trained it reaches the centre within the 8 s target; forced back under the ±1 clip it falls."""
    from pathlib import Path

    walker = Path(__file__).resolve().parents[1] / "starter_kit_schedule" / "pretrained" / "flat_walker_kit_fast.pt"
    short = {"termination": {"episode_seconds": 20.0}}  # every dog arrives by 14 s: the rest is standing
    kit = evaluate(walker, episodes=8, seed=5, env_overrides=short)
    clipped = evaluate(walker, episodes=8, seed=5, env_overrides={**short, "control": {"action_clip": 1.0}})
    assert kit.reach_centre_rate >= 0.75 and kit.fall_rate == 0.0 and kit.time_to_centre_mean < 8.0
    # measured: as trained 8 of 8 at the centre in 7.1 s; clipped 1 of 8 (in 19 s) and 6 fell
    assert clipped.reach_centre_rate <= 0.25 and clipped.fall_rate >= 0.5


def test_eval_prints_the_first_failures_and_points_to_json_for_the_rest():
    from types import SimpleNamespace

    from rich.console import Console

    from starter_kit_schedule.cli.training import SHOWN_FAILURES, _failure_table
    from starter_kit_schedule.trainer.evaluate import Failure

    fail = lambda k: Failure(episode=k, world=k, kind="fell", phase="start_up", at_s=1.5, spawn_x=10.0,  # noqa: E731
                             spawn_y=1.0, spawn_yaw=3.0, min_distance=8.5, final_distance=9.0)
    assert _failure_table(SimpleNamespace(failures=[])) is None
    console = Console(width=150, record=True)
    console.print(_failure_table(SimpleNamespace(failures=[fail(k) for k in range(SHOWN_FAILURES + 2)])))
    text = console.export_text()
    assert "2 more in --json" in text and "10.00, 1.00, 3.00" in text and "start up" in text
    assert f" {SHOWN_FAILURES - 1} " in text and f" {SHOWN_FAILURES} " not in text


def test_average_weights_is_the_mean_folds_differing_normalisers_and_refuses_mixed_runs(checkpoint, tmp_path):
    import torch

    from starter_kit_schedule.trainer.checkpoint import fold_normalizer, load_checkpoint, save_checkpoint
    from starter_kit_schedule.trainer.trainer import load_policy

    meta, state = load_checkpoint(checkpoint)
    folder = tmp_path / "run" / "checkpoints"
    folder.mkdir(parents=True)
    for k, shift in ((1, 0.0), (2, 1.0), (3, 2.0)):  # three checkpoints 0, +1, +2 apart in one weight
        s = {net: dict(state[net]) for net in ("actor_state_dict", "critic_state_dict")}
        s["actor_state_dict"]["mlp.0.bias"] = state["actor_state_dict"]["mlp.0.bias"] + shift
        save_checkpoint(folder / f"model_{k:06d}.pt", meta.model_copy(update={"iteration": k}), s)
    runner = CliRunner()
    res = runner.invoke(app, ["average", "--run-dir", str(tmp_path / "run"), "--out", str(tmp_path / "avg.pt"),
                              "--last", "3"])
    assert res.exit_code == 0, res.output
    avg_meta, avg = load_checkpoint(tmp_path / "avg.pt")
    assert torch.allclose(avg["actor_state_dict"]["mlp.0.bias"], state["actor_state_dict"]["mlp.0.bias"] + 1.0)
    assert torch.allclose(avg["critic_state_dict"]["mlp.0.weight"], state["critic_state_dict"]["mlp.0.weight"])
    assert avg_meta.iteration == 3 and len(avg_meta.averaged_from) == 3 and "optimizer_state_dict" not in avg
    assert evaluate(tmp_path / "avg.pt", episodes=2, num_envs=2, env_overrides=SHORT).episodes == 2  # it runs
    res = runner.invoke(app, ["average", "--run-dir", str(tmp_path / "run"), "--out", str(tmp_path / "avg.pt")])
    assert res.exit_code == 2 and "exists" in res.stderr  # never overwrites
    # normalisers that differ are folded into the first layers: the same function, another normaliser,
    # averaged with the original, gives the original's actions back
    folded = {net: fold_normalizer(state[net]) for net in ("actor_state_dict", "critic_state_dict")}
    assert not torch.equal(folded["actor_state_dict"]["obs_normalizer._mean"], state["actor_state_dict"]["obs_normalizer._mean"])
    save_checkpoint(tmp_path / "folded.pt", meta, folded)
    res = runner.invoke(app, ["average", "--checkpoint", str(folder / "model_000001.pt"), "--checkpoint",
                              str(tmp_path / "folded.pt"), "--out", str(tmp_path / "unfolded.pt")])
    assert res.exit_code == 0, res.output
    rng = np.random.default_rng(0)
    obs = {g: rng.normal(scale=3.0, size=(16, d)).astype(np.float32) for g, d in meta.obs_dims.items()}
    expected = load_policy(folder / "model_000001.pt")[1](obs)
    for path in (tmp_path / "folded.pt", tmp_path / "unfolded.pt"):
        assert np.allclose(load_policy(path)[1](obs), expected, atol=1e-4), path
    # another leg from the same start: training-only settings differ, the policy runs alike -> a soup
    cfg = meta.train_config()
    leg = dict(cfg, env_overrides={**cfg.get("env_overrides", {}), "randomization": {"push_interval_s": 4.0}})
    other_leg = meta.model_copy(update={"iteration": 7, "config_hash": "other", "train_config_json": json.dumps(leg)})
    s_leg = {net: dict(state[net]) for net in ("actor_state_dict", "critic_state_dict")}
    s_leg["actor_state_dict"]["mlp.0.bias"] = state["actor_state_dict"]["mlp.0.bias"] + 4.0
    save_checkpoint(tmp_path / "leg.pt", other_leg, s_leg)
    res = runner.invoke(app, ["average", "--checkpoint", str(folder / "model_000001.pt"), "--checkpoint",
                              str(tmp_path / "leg.pt"), "--out", str(tmp_path / "soup.pt")])
    assert res.exit_code == 0, res.output
    soup_meta, soup = load_checkpoint(tmp_path / "soup.pt")
    assert torch.allclose(soup["actor_state_dict"]["mlp.0.bias"], state["actor_state_dict"]["mlp.0.bias"] + 2.0)
    assert soup_meta.iteration == 7  # the last one given
    # a different control law means other joint targets for the same outputs: refused
    clipped = dict(cfg, env_overrides={**cfg.get("env_overrides", {}), "control": {"action_clip": 3.0}})
    save_checkpoint(folder / "model_000004.pt", meta.model_copy(update={"iteration": 4, "train_config_json": json.dumps(clipped)}), state)
    res = runner.invoke(app, ["average", "--run-dir", str(tmp_path / "run"), "--out", str(tmp_path / "b.pt")])
    assert res.exit_code == 2 and "model_000004.pt" in res.stderr and "one run" in res.stderr
    assert "control law" in res.stderr
    res = runner.invoke(app, ["average", "--run-dir", str(tmp_path / "run"), "--checkpoint", str(tmp_path / "leg.pt"),
                              "--out", str(tmp_path / "b.pt")])
    assert res.exit_code == 2 and "not both" in res.stderr and not (tmp_path / "b.pt").exists()


def test_a_course_evaluation_shows_the_course_score_not_the_centre():
    from helpers import ROOT

    ck = ROOT / "starter_kit_schedule" / "pretrained" / "candidates" / "course_section1_wip1.pt"
    res = CliRunner().invoke(app, ["eval", "--checkpoint", str(ck), "--env", "vbot_navigation_section01",
                                   "--episodes", "2", "--set", "termination.episode_seconds=2"])
    assert res.exit_code == 0, res.output
    assert "points: mean / worst / best" in res.output and "earned smiley 1" in res.output
    assert "reached centre" not in res.output and "time to centre" not in res.output


def test_cli_eval_stage_judges_a_checkpoint_as_the_stage_does_on_its_own_episodes(tmp_path):
    """`automl eval --stage CAMPAIGN/STAGE`: the stage's env, overrides, judged engine and re-evaluation
    episodes, the very call its re-evaluation makes; another engine as its engine screen sets it."""
    from starter_kit_schedule.campaign_setup import create_campaign
    from starter_kit_schedule.db import repo
    from starter_kit_schedule.db.store import Store
    from starter_kit_schedule.plan import load_plan
    from starter_kit_schedule.scheduler import reeval_seed

    plan, db = load_plan("smoke"), f"sqlite:///{tmp_path / 'automl.db'}"
    store = Store(db)
    create_campaign(store, plan, "full", 0.2, "judge", tmp_path / "runs")
    with store.session() as s:
        stage_id = repo.stage(s, "judge", "flat").id
    ck = train(tiny(tmp_path, "scan", env_overrides={"observation": {"height_scan": True}})).checkpoint  # the stage's obs
    stage = plan.stage("flat")
    expected = evaluate(ck, stage.env_id, episodes=stage.reeval_episodes, seed=reeval_seed(stage_id),
                        env_overrides=plan.eval_env_overrides(stage))
    runner = CliRunner()
    res = runner.invoke(app, ["eval", "--checkpoint", str(ck), "--stage", "judge/flat", "--db", db, "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["episodes"] == stage.reeval_episodes == 8 and data["seed"] == expected.seed
    assert data["env_overrides"] == expected.env_overrides and data["mean_return"] == expected.mean_return
    res = runner.invoke(app, ["eval", "--checkpoint", str(ck), "--stage", "judge/flat", "--db", db, "--json",
                              "--sim", "motrixsim", "--episodes", "2"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["env_overrides"]["sim"] == {"backend": "motrixsim"} and data["episodes"] == 2
    assert data["env_overrides"]["termination"] == {"episode_seconds": 1.0}  # still the stage's env
    video = tmp_path / "stage.mp4"
    res = runner.invoke(app, ["play", "--checkpoint", str(ck), "--stage", "judge/flat", "--db", db, "--seconds", "0.2",
                              "--video", str(video)])
    assert res.exit_code == 0, res.output
    assert video.stat().st_size > 0 and "wrote" in res.stdout
    res = runner.invoke(app, ["play", "--checkpoint", str(ck), "--stage", "judge/nope", "--db", db,
                              "--video", str(tmp_path / "no.mp4")])
    assert res.exit_code == 2 and "its stages: flat, bumps" in res.stderr and not (tmp_path / "no.mp4").exists()
    for argv, culprit in ((["--stage", "judge"], "CAMPAIGN/STAGE"), (["--stage", "nope/flat"], "known: judge"),
                          (["--stage", "judge/stairs"], "its stages: flat, bumps"),
                          (["--stage", "judge/flat", "--env", "vbot_navigation_section01"], "--env"),
                          (["--stage", "judge/flat", "--sim", "bullet"], "bullet"), (["--db", db], "--db")):
        res = runner.invoke(app, ["eval", "--checkpoint", str(ck), "--db", db, *argv])
        assert res.exit_code == 2 and culprit in res.stderr and len(res.stderr.strip().splitlines()) == 1, argv
