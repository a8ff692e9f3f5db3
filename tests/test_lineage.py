"""Lineage: a checkpoint knows the warm-started legs that made it, and the chain replays exactly."""

import json
import shutil
import subprocess

import torch
from typer.testing import CliRunner

from starter_kit_schedule.cli import app
from starter_kit_schedule.trainer.checkpoint import export_weights, load_checkpoint
from starter_kit_schedule.trainer.config import WarmStart
from starter_kit_schedule.trainer.lineage import file_sha256, lineage
from starter_kit_schedule.trainer.trainer import Trainer, train
from tiny_runs import tiny

NEW_FIELDS = ("lineage", "lineage_gap", "train_wall_s", "run_started")


def _chain(tmp_path, a_from=None):
    """Three legs: a from scratch, b from a (stopped at iteration 2 of 4, as a deadline would stop it),
    c from b (another reward)."""
    a = train(tiny(tmp_path, "a", iterations=2, seed=1)).checkpoint
    b = train(tiny(tmp_path, "b", iterations=4, seed=2, warm_start=WarmStart(
        checkpoint=a_from(a) if a_from else a, learning_rate=2e-4, freeze_normalizer=True)),
        callback=lambda p: p.iteration == 2).checkpoint
    c = train(tiny(tmp_path, "c", iterations=3, seed=3, reward="flat_nav_v4", warm_start=WarmStart(
        checkpoint=b, learning_rate=1e-4, schedule="adaptive"))).checkpoint
    return a, b, c


def _as_old(path, dst, later=0.0):
    """The checkpoint as written before lineages were kept: its metadata lacks the new fields
    (`later`: and it was made that many seconds later)."""
    payload = torch.load(path, weights_only=True)
    for key in NEW_FIELDS:
        del payload["meta"][key]
    payload["meta"]["created"] += later
    torch.save(payload, dst)
    return dst


def test_a_warm_start_records_its_lineage_which_survives_a_replaced_file(tmp_path):
    a, b, c = _chain(tmp_path)
    sha_a = file_sha256(a)
    meta, _ = load_checkpoint(c)
    assert [leg.seed for leg in meta.lineage] == [1, 2] and meta.lineage_gap is None
    assert meta.lineage[0].sha256 == sha_a and meta.lineage[1].checkpoint == str(b)
    assert meta.train_wall_s > 0 and all(leg.train_wall_s > 0 for leg in meta.lineage)
    assert all(leg.run_started < leg.created for leg in meta.lineage)
    shutil.copy(c, a)  # the file a leg started from is replaced by its successor, as shipped files are
    chain = lineage(c)
    assert [leg.seed for leg in chain.legs] == [1, 2, 3] and [leg.iteration for leg in chain.legs] == [2, 2, 3]
    assert chain.legs[0].sha256 == sha_a and chain.sources == ("recorded", "recorded", "this file")
    assert chain.gap is None


def test_older_checkpoints_are_walked_through_their_files_up_to_a_replaced_one(tmp_path):
    a, b, c = _chain(tmp_path)
    _as_old(b, b)
    _as_old(a, a)
    old_c = _as_old(c, tmp_path / "old_c.pt")
    assert load_checkpoint(old_c)[0].lineage == ()  # older metadata still loads
    chain = lineage(old_c)
    assert [leg.seed for leg in chain.legs] == [1, 2, 3] and chain.sources == ("disk", "disk", "this file")
    assert chain.gap is None
    _as_old(c, a, later=60.0)  # now the path holds a checkpoint made after the leg that read it
    chain = lineage(old_c)
    assert [leg.seed for leg in chain.legs] == [2, 3] and "newer checkpoint" in chain.gap and str(a) in chain.gap
    a.write_bytes(b"not a checkpoint")  # an unreadable ancestor ends the chain, it does not raise
    assert "unreadable" in lineage(old_c).gap
    a.unlink()
    assert "is not here" in lineage(old_c).gap


def test_git_history_supplies_replaced_and_deleted_checkpoints(tmp_path, monkeypatch):
    repo = tmp_path / "repo"
    shipped = repo / "pretrained" / "walker.pt"
    shipped.parent.mkdir(parents=True)
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(["git", "init", "-q", str(repo)], check=True)

    def ship(checkpoint):  # export to the shipped path and commit it, as the project ships a walker
        export_weights(_as_old(checkpoint, tmp_path / "old.pt"), shipped)
        subprocess.run([*git, "add", "-A"], check=True)
        subprocess.run([*git, "commit", "-qm", "ship"], check=True)
        return shipped

    _, b, c = _chain(tmp_path, a_from=ship)  # b warm-starts from the shipped export of a
    old_c = _as_old(c, tmp_path / "old_c.pt")
    ship(b)  # b's export replaces a's at the shipped path ...
    shutil.rmtree(tmp_path / "b")  # ... and b's run folder, which c warm-started from, is deleted
    monkeypatch.chdir(repo)  # a deleted run's export is looked for in the repository one works in
    chain = lineage(old_c)
    assert [leg.seed for leg in chain.legs] == [1, 2, 3] and chain.gap is None
    assert chain.sources == ("git", "git", "this file")
    assert all(leg.checkpoint.startswith("git:") and leg.checkpoint.endswith("pretrained/walker.pt")
               for leg in chain.legs[:2])


def test_resume_keeps_the_lineage_the_wall_time_and_the_warm_start_record(tmp_path):
    a = train(tiny(tmp_path, "a", iterations=2, seed=1)).checkpoint
    cfg = tiny(tmp_path, "b", iterations=4, seed=2, warm_start=WarmStart(checkpoint=a, learning_rate=2e-4,
                                                                        freeze_normalizer=True))
    _, source = load_checkpoint(a)
    Trainer(cfg).learn(callback=lambda p: p.iteration == 2)
    first, _ = load_checkpoint(cfg.run_dir / "checkpoints" / "latest.pt")
    a.unlink()  # a resume needs the run folder only
    Trainer(cfg, resume=True).learn()
    done, state = load_checkpoint(cfg.run_dir / "checkpoints" / "latest.pt")
    assert done.iteration == 4 and done.lineage == first.lineage and len(done.lineage) == 1
    assert done.train_wall_s > first.train_wall_s and done.run_started == first.run_started
    for net in ("actor_state_dict", "critic_state_dict"):  # the frozen normaliser stays frozen after a resume
        for key in ("obs_normalizer._mean", "obs_normalizer._std"):
            assert torch.equal(state[net][key], source[net][key]), (net, key)
    assert json.loads((cfg.run_dir / "resolved_config.json").read_text())["warm_start_effective_lr"] == 2e-4


def test_the_replay_configs_re_make_the_same_weights(tmp_path):
    _, _, c = _chain(tmp_path)
    runner = CliRunner()
    out, runs = tmp_path / "replay", tmp_path / "replayed"
    res = runner.invoke(app, ["lineage", "--checkpoint", str(c), "--replay", str(out), "--replay-runs", str(runs)])
    assert res.exit_code == 0, res.output
    assert "3 legs" in res.output and "starts from scratch" in res.output
    commands = [line.split()[1:] for line in (out / "replay.sh").read_text().splitlines()
                if line.startswith(".venv/bin/automl")]
    assert len(commands) == 3
    for command in commands:
        res = runner.invoke(app, command)
        assert res.exit_code == 0, res.output
    leg2 = json.loads((runs / "leg02_b" / "resolved_config.json").read_text())["train"]
    assert leg2["total_steps"] == 4 * 64 and leg2["stop_at_steps"] == 2 * 64  # the original's progress, its stop
    meta, state = load_checkpoint(runs / "leg03_c" / "checkpoints" / "model_000003.pt")
    assert [leg.seed for leg in meta.lineage] == [1, 2] and meta.reward_id.startswith("flat_nav_v4@")
    _, original = load_checkpoint(c)
    for key, value in original["actor_state_dict"].items():
        assert torch.equal(state["actor_state_dict"][key], value), key
    res = runner.invoke(app, ["lineage", "--checkpoint", str(c), "--replay", str(out)])
    assert res.exit_code == 2 and "exists" in res.stderr  # never writes into a folder the user has
    res = runner.invoke(app, ["lineage", "--checkpoint", str(tmp_path / "none.pt")])
    assert res.exit_code == 2 and "does not exist" in res.stderr and len(res.stderr.strip().splitlines()) == 1
    _, b, c2 = _chain(tmp_path / "again")
    b.unlink()
    res = runner.invoke(app, ["lineage", "--checkpoint", str(c2), "--replay", str(tmp_path / "r2")])
    assert res.exit_code == 0 and "recorded" not in res.stderr  # recorded: the deleted file does not matter
    _as_old(c2, c2)
    res = runner.invoke(app, ["lineage", "--checkpoint", str(c2), "--replay", str(tmp_path / "r3")])
    assert res.exit_code == 2 and "cannot start it" in res.stderr and not (tmp_path / "r3").exists()
