"""Lineage: a checkpoint knows the warm-started legs that made it, and the chain replays exactly."""

import json
import shutil

import torch
from typer.testing import CliRunner

from starter_kit_schedule.cli import app
from starter_kit_schedule.trainer.checkpoint import load_checkpoint, save_checkpoint
from starter_kit_schedule.trainer.config import WarmStart
from starter_kit_schedule.trainer.lineage import file_sha256, lineage
from starter_kit_schedule.trainer.trainer import Trainer, train
from tests.test_trainer import tiny


def _chain(tmp_path):
    """Three legs: a from scratch, b from a, c from b (c on another reward, b with a frozen normaliser)."""
    a = train(tiny(tmp_path, "a", iterations=2, seed=1)).checkpoint
    b = train(tiny(tmp_path, "b", iterations=2, seed=2, warm_start=WarmStart(
        checkpoint=a, learning_rate=2e-4, freeze_normalizer=True))).checkpoint
    c = train(tiny(tmp_path, "c", iterations=3, seed=3, reward="flat_nav_v4", warm_start=WarmStart(
        checkpoint=b, learning_rate=1e-4, schedule="adaptive"))).checkpoint
    return a, b, c


def _strip(path, dst):
    """A copy of the checkpoint as it would have been written before lineages were recorded."""
    meta, state = load_checkpoint(path)
    return save_checkpoint(dst, meta.model_copy(update={"lineage": (), "train_wall_s": None}), state)


def test_a_warm_start_records_its_lineage_which_survives_a_replaced_file(tmp_path):
    a, b, c = _chain(tmp_path)
    sha_a = file_sha256(a)
    meta, _ = load_checkpoint(c)
    assert [leg.seed for leg in meta.lineage] == [1, 2] and meta.lineage_gap is None
    assert meta.lineage[0].sha256 == sha_a and meta.lineage[1].checkpoint == str(b)
    assert meta.train_wall_s > 0 and all(leg.train_wall_s > 0 for leg in meta.lineage)
    shutil.copy(c, a)  # the file a leg started from is replaced by its successor, as shipped files are
    chain = lineage(c)
    assert [leg.seed for leg in chain.legs] == [1, 2, 3] and [leg.iteration for leg in chain.legs] == [2, 2, 3]
    assert chain.legs[0].sha256 == sha_a and chain.found_on_disk == 0 and chain.gap is None


def test_older_checkpoints_are_walked_through_their_files_up_to_a_replaced_one(tmp_path):
    a, b, c = _chain(tmp_path)
    _strip(b, b)
    _strip(a, a)
    old_c = _strip(c, tmp_path / "old_c.pt")
    chain = lineage(old_c)
    assert [leg.seed for leg in chain.legs] == [1, 2, 3] and chain.found_on_disk == 2 and chain.gap is None
    shutil.copy(c, a)  # now the path holds a checkpoint made after the leg that read it
    chain = lineage(old_c)
    assert [leg.seed for leg in chain.legs] == [2, 3] and "newer checkpoint" in chain.gap and str(a) in chain.gap
    a.unlink()
    assert "is not here" in lineage(old_c).gap


def test_resume_keeps_the_lineage_the_wall_time_and_the_warm_start_record(tmp_path):
    a = train(tiny(tmp_path, "a", iterations=2, seed=1)).checkpoint
    cfg = tiny(tmp_path, "b", iterations=4, seed=2, warm_start=WarmStart(checkpoint=a, learning_rate=2e-4))
    Trainer(cfg).learn(callback=lambda p: p.iteration == 2)
    first, _ = load_checkpoint(cfg.run_dir / "checkpoints" / "latest.pt")
    a.unlink()  # a resume needs the run folder only
    Trainer(cfg, resume=True).learn()
    done, _ = load_checkpoint(cfg.run_dir / "checkpoints" / "latest.pt")
    assert done.iteration == 4 and done.lineage == first.lineage and len(done.lineage) == 1
    assert done.train_wall_s > first.train_wall_s
    assert json.loads((cfg.run_dir / "resolved_config.json").read_text())["warm_start_effective_lr"] == 2e-4


def test_the_replay_configs_re_make_the_same_weights(tmp_path):
    _, _, c = _chain(tmp_path)
    runner = CliRunner()
    out, runs = tmp_path / "replay", tmp_path / "replayed"
    res = runner.invoke(app, ["lineage", "--checkpoint", str(c), "--replay", str(out), "--replay-runs", str(runs)])
    assert res.exit_code == 0, res.output
    assert "3 legs" in res.output and "starts from scratch" in res.output
    commands = [line.split()[1:] for line in (out / "replay.sh").read_text().splitlines()[2:]]
    assert len(commands) == 3
    for command in commands:
        res = runner.invoke(app, command)
        assert res.exit_code == 0, res.output
    replayed = runs / "leg03_c" / "checkpoints" / "model_000003.pt"
    meta, state = load_checkpoint(replayed)
    assert [leg.seed for leg in meta.lineage] == [1, 2] and meta.reward_id.startswith("flat_nav_v4@")
    _, original = load_checkpoint(c)
    for key, value in original["actor_state_dict"].items():
        assert torch.equal(state["actor_state_dict"][key], value), key
    res = runner.invoke(app, ["lineage", "--checkpoint", str(c), "--replay", str(out)])
    assert res.exit_code == 2 and "exists" in res.stderr  # never writes into a folder the user has
    res = runner.invoke(app, ["lineage", "--checkpoint", str(tmp_path / "none.pt")])
    assert res.exit_code == 2 and "does not exist" in res.stderr and len(res.stderr.strip().splitlines()) == 1
