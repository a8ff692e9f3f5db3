"""Distillation (`automl train --distill-from`): a fresh student of other sizes copies a teacher (DAgger)."""

import json
from pathlib import Path

import pytest
import torch
from typer.testing import CliRunner

from starter_kit_schedule.cli import app
from starter_kit_schedule.trainer import metrics
from starter_kit_schedule.trainer.checkpoint import CheckpointError, load_checkpoint
from starter_kit_schedule.trainer.config import CONFIG_SCHEMA, Distill, TrainConfig
from starter_kit_schedule.trainer.lineage import lineage, replay_configs
from starter_kit_schedule.trainer.trainer import Trainer, train

from tiny_runs import TINY_PPO, tiny

STUDENT_PPO = TINY_PPO.model_copy(update={"actor_hidden_dims": (16,), "critic_hidden_dims": (24,),
                                          "learning_rate": 3e-3})


@pytest.fixture(scope="module")
def teacher(tmp_path_factory):
    return train(tiny(tmp_path_factory.mktemp("teacher"), iterations=3)).checkpoint


def _student(tmp_path, teacher, iterations=16):
    return tiny(tmp_path, "student", iterations=iterations, ppo=STUDENT_PPO,
                distill=Distill(teacher=teacher, teacher_iterations=4))


def test_the_student_copies_the_teacher_and_descends_from_it(teacher, tmp_path):
    trainer = Trainer(_student(tmp_path, teacher))
    shares = []
    result = trainer.learn(lambda p: shares.append(p.trainer.teacher_share()))
    assert result.stopped == "completed" and result.iterations == 16
    assert shares[:5] == [0.75, 0.5, 0.25, 0.0, 0.0]  # the teacher's share of the worlds falls to 0 over 4
    behavior = [v for _, v in metrics.read_scalars(result.run_dir)["Loss/behavior"]]
    assert behavior[-1] < 0.5 * behavior[0], behavior  # the student's actions close in on the teacher's

    meta, state = load_checkpoint(result.checkpoint)
    tmeta, tstate = load_checkpoint(teacher)
    assert meta.actor_hidden_dims == (16,) and meta.critic_hidden_dims == (24,)  # the run's own sizes
    assert torch.equal(state["actor_state_dict"]["distribution.std_param"],
                       tstate["actor_state_dict"]["distribution.std_param"])  # explores like the teacher
    assert meta.lineage[-1].checkpoint == str(teacher) and meta.lineage[-1].seed == tmeta.seed
    assert state["actor_state_dict"]["obs_normalizer.count"] > 0  # the student learnt its own normaliser
    assert json.loads((result.run_dir / "resolved_config.json").read_text())["train"]["distill"]["teacher"] == str(teacher)


def test_the_teacher_drives_its_share_of_the_worlds_and_labels_every_state():
    from tensordict import TensorDict

    from starter_kit_schedule.trainer.distill import dagger_rollout

    class Venv:  # records what each step was asked to do
        num_envs = 200

        def __init__(self):
            self.actions = []

        def step(self, actions):
            self.actions.append(actions.clone())
            return obs, torch.zeros(200), torch.zeros(200), {"log": {}}

    obs = TensorDict({"policy": torch.zeros(200, 3)}, batch_size=[200])
    teacher = {"actor": lambda o: torch.ones(200, 2), "critic": lambda o: torch.full((200, 1), 5.0)}
    student = lambda o: -torch.ones(200, 2)  # noqa: E731
    for share, low, high in ((1.0, 1.0, 1.0), (0.0, 0.0, 0.0), (0.5, 0.4, 0.6)):
        venv = Venv()
        _, (states, actions, values) = dagger_rollout(venv, teacher, student, obs, 4, share, lambda *a: None)
        driven = (torch.stack(venv.actions) > 0).float().mean()
        assert low <= driven <= high, (share, driven)
        assert len(states) == 800 and bool((actions == 1).all()) and bool((values == 5).all())  # the teacher's labels


def test_a_resumed_distillation_refuses_a_replaced_teacher(teacher, tmp_path):
    import shutil

    copy = tmp_path / "teacher.pt"
    shutil.copy(teacher, copy)
    cfg = _student(tmp_path, copy, iterations=2)
    student = train(cfg).checkpoint
    Trainer(cfg, resume=True)  # the same teacher: fine
    shutil.copy(student, copy)  # e.g. the student shipped over its teacher's path
    with pytest.raises(CheckpointError, match="not the file this run started from"):
        Trainer(cfg, resume=True)


def test_a_replay_distils_from_the_replayed_teacher(teacher, tmp_path):
    student = train(_student(tmp_path, teacher, iterations=2)).checkpoint
    chain = lineage(student)
    assert [leg.checkpoint for leg in chain.legs] == [str(teacher), str(student)]
    (teacher_dir, _), (_, cfg) = replay_configs(chain, tmp_path / "replay")
    assert cfg["distill"]["teacher"] == str(Path(teacher_dir) / "checkpoints" / "model_000003.pt")
    assert cfg.get("warm_start") is None


def test_distilling_and_warm_starting_at_once_is_refused(teacher, tmp_path):
    with pytest.raises(ValueError, match="cannot also warm-start"):
        TrainConfig(distill=Distill(teacher=teacher),
                    warm_start={"checkpoint": teacher, "learning_rate": 1e-4})
    with pytest.raises(ValueError, match="symmetry_augmentation"):  # a PPO extension distillation does not apply
        TrainConfig(distill=Distill(teacher=teacher), ppo={"symmetry_augmentation": True})
    res = CliRunner().invoke(app, ["train", "--distill-from", str(teacher), "--warm-start", str(teacher),
                                   "--lr", "1e-4", "--run-dir", str(tmp_path / "run")])
    assert res.exit_code == 2 and "--distill-from" in res.output and "--warm-start" in res.output
    res = CliRunner().invoke(app, ["train", "--distill-from", str(tmp_path / "missing.pt"), "--steps", "64",
                                   "--num-envs", "8", "--run-dir", str(tmp_path / "run")])
    assert res.exit_code == 2 and "missing.pt" in res.output and len(res.output.strip().splitlines()) == 1
    assert not (tmp_path / "run").exists()  # nothing half-written
    clipped = _student(tmp_path, teacher).model_copy(update={"env_overrides": {"control": {"action_clip": 0.5}}})
    with pytest.raises(CheckpointError, match="action_clip"):  # the teacher's actions would mean other targets
        Trainer(clipped)


# A config of schema 1 written out in full, and its hash as computed at 8541bab (before distillation):
# the keys the hash covers, not today's defaults.
SCHEMA_1 = {"env_id": "vbot_navigation_section001", "env_overrides": {}, "reward": "flat_nav_v3", "reward_weights": {},
            "num_envs": 512, "total_steps": 10_000_000, "seed": 0, "callback_every": 10, "save_every": 50,
            "warm_start": None, "torch_threads": 2,
            "ppo": {"num_steps_per_env": 24, "num_learning_epochs": 8, "num_mini_batches": 4, "gamma": 0.99,
                    "lam": 0.95, "learning_rate": 3e-4, "schedule": "adaptive", "desired_kl": 0.008, "clip_param": 0.2,
                    "value_loss_coef": 2.0, "entropy_coef": 0.0, "max_grad_norm": 1.0,
                    "actor_hidden_dims": [256, 128, 64], "critic_hidden_dims": [256, 128, 64], "activation": "elu",
                    "init_noise_std": 1.0, "min_noise_std": 1e-6, "obs_normalization": True,
                    "symmetry_augmentation": False}}
SCHEMA_1_HASH = "1e048aab602809a4"


def test_the_config_hash_covers_the_keys_of_its_schema():
    """A resume checks the config hash: a key added to the train config must stay out of the hash while
    unset (LATER_UNSET: distill) or come with a new CONFIG_SCHEMA, or older runs no longer resume."""
    assert CONFIG_SCHEMA == 1, "a new schema: write out its keys and hash here"
    cfg = TrainConfig.model_validate(SCHEMA_1)
    assert cfg.config_hash() == SCHEMA_1_HASH
    assert set(TrainConfig().hashed()) == set(SCHEMA_1) and set(TrainConfig().hashed()["ppo"]) == set(SCHEMA_1["ppo"])
    warm = TrainConfig(warm_start={"checkpoint": "w.pt", "learning_rate": 1e-4}).hashed()["warm_start"]
    assert set(warm) == {"checkpoint", "learning_rate", "schedule", "freeze_normalizer"}
    warmed = TrainConfig(warm_start={"checkpoint": "w.pt", "learning_rate": 1e-4, "critic_warmup_iterations": 5,
                                     "noise_std": 0.2, "symmetrize": True, "refit_normalizer_steps": 3}).hashed()["warm_start"]
    assert {"critic_warmup_iterations", "noise_std", "symmetrize", "refit_normalizer_steps"} <= set(warmed)  # once set, they count
    distilled = TrainConfig(distill=Distill(teacher="t.pt"))
    assert set(distilled.hashed()["distill"]) == {"teacher", "teacher_iterations", "epochs"}
    assert distilled.config_hash() != SCHEMA_1_HASH  # once set, it counts
    assert cfg.model_copy(update={"run_dir": Path("elsewhere"), "deadline_s": 60.0}).config_hash() == SCHEMA_1_HASH
