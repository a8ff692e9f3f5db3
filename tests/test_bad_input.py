"""Bad input thrown at every command (issue 33): exit code 2, one line on stderr that names the
culprit, no traceback, and nothing written.

One table row per case. Every row runs in its own empty working folder, with the shared files it
reads (databases, checkpoints, plans, run folders, a reward library) in a module-wide folder that
must not change. The work each command would do (training, evaluating, rendering, a campaign's
trials) is replaced by a function that fails the row: bad input must be refused before it starts.
"""

from __future__ import annotations

import ast
import shutil
import sqlite3
from pathlib import Path

import pytest
import torch
from typer.main import get_command
from typer.testing import CliRunner

from reward_library.library import SHIPPED_DIR
from starter_kit_schedule.cli import app
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.plan import load_plan
from starter_kit_schedule.campaign_setup import create_campaign

ROOT = Path(__file__).resolve().parents[1]
WALKER = ROOT / "starter_kit_schedule" / "pretrained" / "flat_walker.pt"
SMOKE = (ROOT / "starter_kit_schedule" / "plans" / "smoke.yaml").read_text()


def _smoke(old: str, new: str) -> str:
    assert old in SMOKE, old
    return SMOKE.replace(old, new, 1)


PLANS = {  # file name → text (bytes where the case is the encoding)
    "plan_reward_term.yaml": _smoke("reward.progress:", "reward.nope:"),
    "plan_env_key.yaml": _smoke("termination: {episode_seconds: 1.0}", "terminaton: {episode_seconds: 1.0}"),
    "plan_train_key.yaml": _smoke("task: {spawn_radius:", "task: {spawn_radios:"),
    "plan_ppo_key.yaml": _smoke("num_mini_batches: 2", "num_mini_batchs: 2"),
    "plan_ppo_activation.yaml": _smoke("num_mini_batches: 2,", "num_mini_batches: 2, activation: wiggle,"),
    "plan_ppo_lr.yaml": _smoke("num_mini_batches: 2,", "num_mini_batches: 2, learning_rate: -0.1,"),
    "plan_dup.yaml": _smoke("seed: 7\n", "seed: 7\nseed: 8\n"),
    "plan_dup_nested.yaml": _smoke("trials: 2\n", "trials: 2\n    trials: 3\n"),
    "plan_non_utf8.yaml": _smoke("# A tiny", "# A t\udcffiny").encode("utf-8", "surrogateescape"),
    "plan_search_range.yaml": _smoke("low: 1.0e-4, high: 1.0e-3, log: true}", "low: -1.0, high: 1.0e-3}"),
    "plan_search_weight.yaml": _smoke("reward.progress: {kind: float, low: 1.0, high: 3.0}",
                                      "reward.progress: {kind: categorical, choices: [1.0, lots]}"),
    "plan_seed_params.yaml": _smoke("trials: 2\n", "trials: 2\n    seed_params: [{entropy_coef: 0.1}]\n"),
    "plan_seed_range.yaml": _smoke("trials: 2\n", "trials: 2\n    seed_params: [{learning_rate: 0.5}]\n"),
    "plan_nan.yaml": _smoke("budget_share: 0.5", "budget_share: .nan"),
    "plan_inf.yaml": _smoke("threshold: 0.0", "threshold: .inf"),
    "plan_env_id.yaml": _smoke("env_id: vbot_navigation_section01\n", "env_id: vbot_navigation_moon\n"),
    "plan_variant.yaml": _smoke("reward: course_s1_v1", "reward: nope_v9"),
    "plan_list.yaml": "- name: smoke\n",
    "plan_malformed.yaml": "name: [unclosed\n",
}
TRAIN_CONFIGS = {
    "train_dup.yaml": "num_envs: 8\nnum_envs: 16\n",
    "train_non_utf8.yaml": b"num_envs: 8  # \xff\n",
    "train_unknown.yaml": "num_envz: 8\n",
    "train_list.yaml": "- 1\n",
}
RUN_FOLDERS = {  # folder → resolved_config.json contents
    "run_corrupt": "{not json",
    "run_incomplete": '{"reward": {"name": "flat_nav_v3"}}',
    "run_train_list": '{"train": [1, 2]}',
    "run_bad_values": '{"train": {"num_envs": 0}}',
    "run_non_utf8": b'{"train": "\xff"}',
    "run_no_checkpoint": '{"train": {"num_envs": 8}}',
    "run_no_reward": '{"train": {}}',
    "run_array": "[1, 2]",
}
BAD_METAS = {  # checkpoint file → metadata changes
    "ck_bad_activation.pt": {"activation": "wiggle"},
    "ck_bad_size.pt": {"actor_hidden_dims": [-256, 128, 64]},
    "ck_bad_json.pt": {"train_config_json": "{not json"},
    "ck_bad_env.pt": {"env_id": "vbot_moon"},
    "ck_bad_reward.pt": {"reward_id": "nope_v9@0123456789abcdef"},
    "ck_other_layout.pt": {"obs_layout": "someone-elses-v1"},  # loads, but fits no env of ours
    # loads and evaluates, but no export can deploy an actor that reads the critic's true state
    "ck_privileged_actor.pt": {"obs_groups": {"actor": ["policy", "critic"], "critic": ["critic", "height_scan"]}},
    "ck_gelu.pt": {"activation": "gelu"},  # an activation the kit's skrl models do not build
}


def _write(path: Path, content: str | bytes) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return path


def _sql(path: Path, *statements: str) -> None:
    conn = sqlite3.connect(path)
    for statement in statements:
        conn.execute(statement)
    conn.commit()
    conn.close()


@pytest.fixture(scope="module")
def world(tmp_path_factory) -> Path:
    """The files the rows read, made once: databases good and bad, checkpoints, plans, run folders."""
    w = tmp_path_factory.mktemp("world")
    store = Store(f"sqlite:///{w / 'good.db'}")
    create_campaign(store, load_plan("smoke"), "full", 0.1, "c1", w / "runs" / "c1")
    store.dispose()
    Store(f"sqlite:///{w / 'empty_ours.db'}").dispose()
    good = (w / "good.db").read_bytes()
    _write(w / "not_sqlite.db", "name,score\nc1,19.5\n")
    _write(w / "truncated.db", good[:3 * 4096])
    _write(w / "overwritten.db", good[:4096] + bytes((i * 7 + 3) % 256 for i in range(len(good) - 4096)))
    for name, statement in (("unknown_revision.db", "UPDATE alembic_version SET version_num = 'ffff'"),
                            ("corrupt_plan.db", "UPDATE campaigns SET plan = '{\"name\": \"smoke\"}'"),
                            ("broken_json.db", "UPDATE campaigns SET plan = '{not json'")):
        shutil.copy(w / "good.db", w / name)
        _sql(w / name, statement)
    _sql(w / "foreign.db", "CREATE TABLE notes (x TEXT)")
    payload = torch.load(WALKER, map_location="cpu", weights_only=True)
    for name, changes in BAD_METAS.items():
        torch.save({**payload, "meta": {**payload["meta"], **changes}}, w / name)
    _write(w / "ck_garbage.pt", b"not a checkpoint at all")
    shutil.copy(w / "ck_bad_activation.pt", _write(w / "rank_bad" / "checkpoints" / "model_000001.pt", b""))
    (w / "rank_empty" / "checkpoints").mkdir(parents=True)
    (w / "replay_exists").mkdir()
    _write(w / "a_file.txt", "a file\n")
    _write(w / "zero.db", b"")
    for name, text in {**PLANS, **TRAIN_CONFIGS}.items():
        _write(w / name, text)
    for name, text in RUN_FOLDERS.items():
        _write(w / name / "resolved_config.json", text)
    for lib, extra in (("lib", {}), ("lib_non_utf8", {"bad_utf8_v1.yaml": b"name: bad_utf8_v1\n# \xff\n"}),
                       ("lib_dup", {"dup_v1.yaml": "name: dup_v1\nterms:\n  alive: {weight: 1.0}\n"
                                                   "  alive: {weight: 2.0}\n"})):
        shutil.copytree(SHIPPED_DIR, w / lib)
        for name, text in extra.items():
            _write(w / lib / "flat" / name, text)
    return w


def _snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """Every file's size and modification time (SQLite's transient -wal/-shm files aside)."""
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns) for p in sorted(folder.rglob("*"))
            if p.is_file() and not p.name.endswith(("-wal", "-shm"))}


@pytest.fixture(autouse=True)
def no_work(monkeypatch):
    """The work behind the checks fails the row: every refusal must come before it."""
    def work(*args, **kwargs):
        raise AssertionError("the command got past its checks and started its work")

    # modules that bind a patched function at import: imported first, or one first imported under the
    # patch keeps the stand-in after it (the probe's evaluate failed a later campaign test so)
    import starter_kit_schedule.submission.video  # noqa: F401
    import starter_kit_schedule.trainer.probe  # noqa: F401

    for module, name in (("starter_kit_schedule.scheduler.Scheduler", "run"),
                         ("starter_kit_schedule.trainer.trainer.Trainer", "__init__"),
                         ("starter_kit_schedule.trainer.evaluate", "evaluate"),
                         ("starter_kit_schedule.manual", "pin_champion"),
                         ("starter_kit_schedule.trainer.probe", "run_probe"),
                         ("starter_kit.render", "record_episode"), ("starter_kit.render", "top_down_png"),
                         ("starter_kit.render", "flythrough"), ("reward_library.audit", "audit"),
                         ("starter_kit.bench", "env_throughput"),
                         ("starter_kit_schedule.trainer.bench", "training_throughput"),
                         ("starter_kit_schedule.trainer.share", "sharing_study"),
                         ("starter_kit_schedule.export", "run_export"),
                         ("starter_kit_schedule.submission", "build_pack")):
        monkeypatch.setattr(f"{module}.{name}", work)


def db(name: str) -> str:
    return f"sqlite:///{{world}}/{name}"


# A database every DB-reading command must refuse, and the words its message must hold.
BAD_DBS = {
    "not-sqlite": (db("not_sqlite.db"), ["not_sqlite.db", "not an SQLite database"]),
    "truncated": (db("truncated.db"), ["truncated.db", "damaged"]),
    "overwritten": (db("overwritten.db"), ["overwritten.db", "damaged"]),
    "unknown-revision": (db("unknown_revision.db"), ["unknown_revision.db", "'ffff'"]),
    "not-ours": (db("foreign.db"), ["foreign.db", "not a campaign database"]),
    "empty-folder-path": ("sqlite:///{world}/rank_empty", ["rank_empty", "not a file"]),
    "malformed-url": ("not a url", ["'not a url'", "malformed"]),
    "unknown-dialect": ("foo://host/db", ["foo://host/db", "unknown database kind"]),
    "missing-driver": ("postgresql+pg8000://u@localhost/x", ["postgresql+pg8000://u@localhost/x", "driver"]),
}
DB_COMMANDS = {
    "status": ["status", "c1"],
    "resume": ["resume", "c1"],
    "promote": ["promote", "c1", "--stage", "flat", "--trial", "1"],
    "checkpoints": ["checkpoints", "c1"],
    "checkpoints-gc": ["checkpoints", "c1", "--gc"],
    "reward-show": ["reward", "show", "flat_nav_v3"],
    "start": ["--mode", "full", "--plan", "smoke", "--budget-hours", "0.1"],
    "db-upgrade": ["db", "upgrade"],
    "submit": ["submit", "c1", "--out", "{tmp}/pack"],
}


def _rows():
    rows = []

    def row(id_, argv, *culprit, env=None):
        rows.append(pytest.param(argv, list(culprit), env or {}, id=id_))

    for cmd, argv in DB_COMMANDS.items():
        for kind, (url, culprit) in BAD_DBS.items():
            row(f"{cmd}-db-{kind}", [*argv, "--db", url], *culprit)
    for cmd in ("status", "resume", "promote", "checkpoints", "checkpoints-gc", "db-upgrade", "submit"):  # a missing file is not created
        row(f"{cmd}-db-missing", [*DB_COMMANDS[cmd], "--db", "sqlite:///{tmp}/missing.db"], "missing.db")
    row("reward-show-db-missing", ["reward", "show", "flat_nav_v3", "--db", "sqlite:///{tmp}/missing.db"],
        "missing.db")
    row("status-default-db-missing", ["status"], "runs/automl.db")
    row("status-db-text-file", ["status", "--db", "sqlite:///{world}/a_file.txt"], "a_file.txt")
    row("status-db-empty-file", ["status", "--db", db("zero.db")], "zero.db", "no tables")
    row("resume-db-empty-file", ["resume", "--db", db("zero.db")], "zero.db", "no tables")

    # campaigns in a good database, and the plans stored with them
    good = db("good.db")
    row("status-unknown-campaign", ["status", "ghost", "--db", good], "ghost", "c1")
    row("status-no-campaigns", ["status", "--db", db("empty_ours.db")], "no campaigns")
    row("resume-unknown-campaign", ["resume", "ghost", "--db", good], "ghost", "c1")
    row("resume-no-campaigns", ["resume", "--db", db("empty_ours.db")], "no campaign to resume")
    row("resume-corrupt-plan", ["resume", "c1", "--db", db("corrupt_plan.db")], "c1", "stored plan", "stages")
    row("resume-plan-not-json", ["resume", "c1", "--db", db("broken_json.db")], "broken_json.db", "JSON")
    row("status-plan-not-json", ["status", "c1", "--db", db("broken_json.db")], "broken_json.db", "JSON")
    row("promote-corrupt-plan", ["promote", "c1", "--stage", "flat", "--trial", "1", "--db", db("corrupt_plan.db")],
        "stored plan", "stages")
    row("promote-unknown-campaign", ["promote", "ghost", "--stage", "flat", "--trial", "1", "--db", good], "ghost")
    row("promote-unknown-stage", ["promote", "c1", "--stage", "moon", "--trial", "1", "--db", good], "moon", "flat")
    row("promote-unknown-trial", ["promote", "c1", "--stage", "flat", "--trial", "99", "--db", good], "trial 99")
    row("promote-neither", ["promote", "c1", "--stage", "flat", "--db", good], "--trial", "--checkpoint")
    row("promote-both", ["promote", "c1", "--stage", "flat", "--trial", "1", "--checkpoint", str(WALKER), "--db", good],
        "--trial", "--checkpoint")
    row("promote-garbage-checkpoint", ["promote", "c1", "--stage", "flat", "--checkpoint", "{world}/ck_garbage.pt",
                                       "--db", good], "ck_garbage.pt")
    row("promote-checkpoint-bad-size", ["promote", "c1", "--stage", "flat", "--checkpoint", "{world}/ck_bad_size.pt",
                                       "--db", good], "ck_bad_size.pt", "actor_hidden_dims")
    # found out only by the evaluation: the campaign is left as it was (no external trial)
    row("promote-checkpoint-other-layout", ["promote", "c1", "--stage", "flat", "--checkpoint",
                                            "{world}/ck_other_layout.pt", "--db", good], "ck_other_layout.pt",
        "someone-elses-v1")
    row("promote-missing-checkpoint", ["promote", "c1", "--stage", "flat", "--checkpoint", "{tmp}/nope.pt",
                                       "--db", good], "nope.pt")
    row("checkpoints-unknown-campaign", ["checkpoints", "ghost", "--db", good], "ghost")
    row("checkpoints-gc-unknown-campaign", ["checkpoints", "ghost", "--gc", "--db", good], "ghost")
    row("archive-unknown-campaign", ["archive", "ghost", "--to", "{tmp}/arch", "--db", good], "ghost")
    row("archive-to-a-file", ["archive", "c1", "--to", "{world}/a_file.txt", "--db", good], "a_file.txt")
    row("archive-to-a-foreign-folder", ["archive", "c1", "--to", "{world}/rank_empty", "--db", good], "rank_empty",
        "something other than a campaign archive")
    row("archive-run-folder-not-here", ["archive", "c1", "--to", "{tmp}/arch", "--db", good], "c1", "is not here")
    row("restore-not-an-archive", ["restore", "{world}/rank_empty", "--db", "sqlite:///{tmp}/new.db"], "rank_empty",
        "not a campaign archive")
    row("restore-missing-folder", ["restore", "{tmp}/gone", "--db", "sqlite:///{tmp}/new.db"], "gone")
    row("resume-archive-to-a-file", ["resume", "c1", "--db", good, "--archive-to", "{world}/a_file.txt"], "a_file.txt")

    # starting a campaign: nothing is opened or written until plan and flags are checked
    new = "sqlite:///{tmp}/new.db"
    start = ["--mode", "full", "--db", new]
    for name in PLANS:
        culprit = {"plan_reward_term.yaml": ["reward.nope", "progress"], "plan_env_key.yaml": ["terminaton"],
                   "plan_train_key.yaml": ["spawn_radios"], "plan_ppo_key.yaml": ["ppo.num_mini_batchs"],
                   "plan_ppo_activation.yaml": ["ppo.activation", "wiggle"],
                   "plan_ppo_lr.yaml": ["ppo.learning_rate", "-0.1"], "plan_dup.yaml": ["duplicate key 'seed'"],
                   "plan_dup_nested.yaml": ["duplicate key 'trials'"], "plan_non_utf8.yaml": ["UTF-8"],
                   "plan_search_range.yaml": ["learning_rate", "-1.0"],
                   "plan_search_weight.yaml": ["reward.progress", "lots"], "plan_seed_params.yaml": ["entropy_coef"],
                   "plan_seed_range.yaml": ["seed_params.0.learning_rate", "0.5", "0.0001 … 0.001"],
                   "plan_nan.yaml": ["budget_share"], "plan_inf.yaml": ["threshold"],
                   "plan_env_id.yaml": ["vbot_navigation_moon"], "plan_variant.yaml": ["nope_v9"],
                   "plan_list.yaml": ["expected a mapping"], "plan_malformed.yaml": ["malformed YAML"]}[name]
        row(f"start-{name.removesuffix('.yaml').replace('_', '-')}", [*start, "--plan", f"{{world}}/{name}"],
            name, *culprit)
    row("start-unknown-plan", [*start, "--plan", "nope"], "nope", "smoke")
    row("start-missing-plan-file", [*start, "--plan", "{tmp}/gone.yaml"], "gone.yaml")
    for value in ("nan", "inf", "-inf", "0", "-1"):
        row(f"start-budget-{value}", [*start, "--plan", "smoke", "--budget-hours", value], "--budget-hours", value)
    row("start-hp-trials-negative", [*start, "--plan", "smoke", "--hp-trials", "-1"], "--hp-trials", "-1")
    row("start-hp-trials-0-no-initial-checkpoint", [*start, "--plan", "smoke", "--hp-trials", "0"], "--hp-trials 0",
        "'flat'", "initial_checkpoint")
    row("start-seed-negative", [*start, "--plan", "smoke", "--seed", "-1"], "--seed", "-1")
    row("start-campaign-escapes", [*start, "--plan", "smoke", "--campaign", "../escape"], "'../escape'")
    row("start-campaign-too-long", [*start, "--plan", "smoke", "--campaign", "c" * 65], "c" * 65)
    row("start-unknown-mode", ["--mode", "walk", "--plan", "smoke", "--db", new], "walk", "stage")
    row("start-unknown-stage", ["--mode", "stage", "--plan", "smoke", "--stage", "moon", "--db", new], "moon", "flat")
    row("start-no-stage-for-env", ["--mode", "stage", "--plan", "smoke", "--env", "vbot_moon", "--db", new],
        "vbot_moon", "flat")
    row("start-stage-needs-warm-from", ["--mode", "stage", "--plan", "smoke", "--stage", "bumps", "--db", new],
        "bumps", "--warm-from")
    bumps = ["--mode", "stage", "--plan", "smoke", "--stage", "bumps", "--db", new, "--warm-from"]
    row("start-warm-from-garbage", [*bumps, "{world}/ck_garbage.pt"], "--warm-from", "ck_garbage.pt")
    row("start-warm-from-bad-activation", [*bumps, "{world}/ck_bad_activation.pt"], "ck_bad_activation.pt", "wiggle")
    row("start-warm-from-bad-json", [*bumps, "{world}/ck_bad_json.pt"], "ck_bad_json.pt", "train_config_json")
    row("start-warm-from-missing", [*bumps, "{tmp}/gone.pt"], "gone.pt")
    row("start-warm-from-into-good-db", ["--mode", "stage", "--plan", "smoke", "--stage", "bumps", "--db", good,
                                         "--warm-from", "{world}/ck_garbage.pt"], "ck_garbage.pt")
    row("start-warm-from-first-stage", [*start, "--plan", "smoke", "--warm-from", str(WALKER)], "--warm-from", "flat")
    row("start-campaign-exists", ["--mode", "full", "--plan", "smoke", "--campaign", "c1", "--db", good], "c1",
        "resume")
    row("mode-eval-no-checkpoint", ["--mode", "eval"], "--checkpoint")
    row("mode-eval-missing-checkpoint", ["--mode", "eval", "--checkpoint", "{tmp}/gone.pt"], "gone.pt")
    row("mode-eval-bad-activation", ["--mode", "eval", "--checkpoint", "{world}/ck_bad_activation.pt"],
        "ck_bad_activation.pt", "wiggle")
    row("mode-eval-unknown-env", ["--mode", "eval", "--checkpoint", str(WALKER), "--env", "vbot_moon"], "vbot_moon")
    row("mode-eval-episodes-0", ["--mode", "eval", "--checkpoint", str(WALKER), "--episodes", "0"], "--episodes")

    # checkpoints whose metadata is used by eval, play, rank, probe and the rest
    checks = {"ck_garbage.pt": ["unreadable"], "ck_bad_activation.pt": ["activation", "wiggle"],
              "ck_bad_size.pt": ["actor_hidden_dims", "-256"], "ck_bad_json.pt": ["train_config_json", "not JSON"],
              "ck_bad_env.pt": ["vbot_moon", "--env"], "ck_bad_reward.pt": ["nope_v9"]}
    for ck, culprit in checks.items():
        tag = ck.removesuffix(".pt").removeprefix("ck_").replace("_", "-")
        row(f"eval-{tag}", ["eval", "--checkpoint", f"{{world}}/{ck}"], ck, *culprit)
        if ck != "ck_bad_reward.pt":  # a video needs no reward
            row(f"play-{tag}", ["play", "--checkpoint", f"{{world}}/{ck}", "--video", "{tmp}/v.mp4"], ck, *culprit)
    for ck in ("ck_garbage.pt", "ck_bad_activation.pt", "ck_bad_env.pt", "ck_bad_reward.pt"):
        row(f"probe-{ck.removesuffix('.pt')}", ["probe", "--checkpoint", f"{{world}}/{ck}"], ck, *checks[ck])
    for ck in ("ck_garbage.pt", "ck_bad_json.pt", "ck_bad_size.pt"):
        row(f"lineage-{ck.removesuffix('.pt')}", ["lineage", "--checkpoint", f"{{world}}/{ck}"], ck, *checks[ck])
        row(f"export-{ck.removesuffix('.pt')}", ["export", "--checkpoint", f"{{world}}/{ck}", "--out", "{tmp}/o.pt"],
            ck, *checks[ck])
        row(f"symmetrize-{ck.removesuffix('.pt')}", ["symmetrize", "--checkpoint", f"{{world}}/{ck}",
                                                     "--out", "{tmp}/o.pt"], ck, *checks[ck])
    row("eval-missing", ["eval", "--checkpoint", "{tmp}/gone.pt"], "gone.pt")
    row("eval-unknown-env", ["eval", "--checkpoint", str(WALKER), "--env", "vbot_moon"], "vbot_moon")
    row("eval-bad-set-key", ["eval", "--checkpoint", str(WALKER), "--set", "termination.nope=1"], "termination.nope")
    row("eval-set-without-value", ["eval", "--checkpoint", str(WALKER), "--set", "termination"], "termination")
    row("eval-set-duplicate-key", ["eval", "--checkpoint", str(WALKER), "--set", "task={a: 1, a: 2}"],
        "duplicate key 'a'")
    row("play-unknown-env", ["play", "--checkpoint", str(WALKER), "--env", "vbot_moon"], "vbot_moon")
    row("eval-unknown-sim", ["eval", "--checkpoint", str(WALKER), "--sim", "bullet"], "--sim", "bullet", "motrixsim")
    row("play-unknown-sim", ["play", "--checkpoint", str(WALKER), "--sim", "bullet"], "--sim", "bullet")
    row("eval-unknown-backend-set", ["eval", "--checkpoint", str(WALKER), "--set", "sim.backend=bullet"], "bullet")
    row("eval-motrix-cpus", ["eval", "--checkpoint", str(WALKER)], "MOTRIX_CPUS", env={"MOTRIX_CPUS": "none"})
    row("probe-course-env", ["probe", "--checkpoint", str(WALKER), "--env", "vbot_navigation_section01"],
        "vbot_navigation_section01", "stage-1")
    row("probe-seconds-inf", ["probe", "--checkpoint", str(WALKER), "--seconds", "inf"], "--seconds", "inf")
    row("rank-bad-checkpoint", ["rank", "--run-dir", "{world}/rank_bad"], "model_000001.pt", "wiggle")
    row("rank-empty-run", ["rank", "--run-dir", "{world}/rank_empty"], "rank_empty", "model_")
    row("rank-missing-run", ["rank", "--run-dir", "{tmp}/gone"], "gone")
    row("lineage-replay-exists", ["lineage", "--checkpoint", str(WALKER), "--replay", "{world}/replay_exists"],
        "replay_exists")
    good = db("good.db")
    row("submit-no-champion", ["submit", "c1", "--out", "{tmp}/p", "--db", good], "c1", "no champion", "flat (pending)")
    row("submit-unknown-campaign", ["submit", "c9", "--out", "{tmp}/p", "--db", good], "'c9'", "known: c1")
    row("submit-out-exists", ["submit", "c1", "--out", "{world}/replay_exists", "--db", good], "replay_exists", "exists")
    row("submit-video-too-long", ["submit", "c1", "--out", "{tmp}/p", "--db", good, "--video-seconds", "400"],
        "--video-seconds 400", "180")
    row("export-out-exists", ["export", "--checkpoint", str(WALKER), "--out", "{world}/a_file.txt"], "a_file.txt")
    # the other formats: everything is checked before the policy runs to record observations
    export = ["export", "--checkpoint", str(WALKER), "--out"]
    row("export-unknown-format", [*export, "{tmp}/o.onnx", "--format", "tflite"], "--format", "'tflite'",
        "motrix-deploy")
    for fmt in ("onnx", "skrl", "motrix-deploy"):
        row(f"export-{fmt}-privileged-actor", ["export", "--checkpoint", "{world}/ck_privileged_actor.pt", "--format",
                                               fmt, "--out", "{tmp}/o"], "ck_privileged_actor.pt", "'critic'", fmt)
    row("export-skrl-activation", ["export", "--checkpoint", "{world}/ck_gelu.pt", "--format", "skrl", "--out",
                                   "{tmp}/o.pt"], "ck_gelu.pt", "'gelu'", "skrl")
    row("export-onnx-out-exists", [*export, "{world}/a_file.txt", "--format", "onnx"], "a_file.txt", "--force")
    row("export-skrl-out-is-folder", [*export, "{world}/replay_exists", "--format", "skrl", "--force"],
        "replay_exists", "folder")
    row("export-deploy-force-not-artifact", [*export, "{world}/replay_exists", "--format", "motrix-deploy", "--force"],
        "replay_exists", "manifest.json")
    row("export-onnx-missing-checkpoint", ["export", "--checkpoint", "{tmp}/gone.pt", "--format", "onnx", "--out",
                                           "{tmp}/o.onnx"], "gone.pt")
    row("export-deploy-garbage", ["export", "--checkpoint", "{world}/ck_garbage.pt", "--format", "motrix-deploy",
                                  "--out", "{tmp}/o"], "ck_garbage.pt", "unreadable")
    row("export-onnx-unknown-env", ["export", "--checkpoint", "{world}/ck_bad_env.pt", "--format", "onnx", "--out",
                                    "{tmp}/o.onnx"], "ck_bad_env.pt", "vbot_moon")
    row("average-neither", ["average", "--out", "{tmp}/o.pt"], "--run-dir", "--checkpoint")
    row("average-garbage", ["average", "--out", "{tmp}/o.pt", "--checkpoint", str(WALKER), "--checkpoint",
                            "{world}/ck_garbage.pt"], "ck_garbage.pt")
    row("average-bad-size", ["average", "--out", "{tmp}/o.pt", "--checkpoint", str(WALKER), "--checkpoint",
                             "{world}/ck_bad_size.pt"], "ck_bad_size.pt")
    row("symmetrize-out-exists", ["symmetrize", "--checkpoint", str(WALKER), "--out", "{world}/a_file.txt"],
        "a_file.txt")

    # train: every flag, file and checkpoint checked before a run folder exists
    run = ["--run-dir", "{tmp}/run", "--num-envs", "8", "--steps", "64"]
    row("train-set-activation", ["train", *run, "--set", "ppo.activation=wiggle"], "ppo.activation", "wiggle")
    row("train-set-hidden-size", ["train", *run, "--set", "ppo.actor_hidden_dims=[-1]"], "actor_hidden_dims")
    row("train-set-unknown-key", ["train", *run, "--set", "ppo.lr=1"], "ppo.lr")
    row("train-set-no-equals", ["train", *run, "--set", "ppo.lr"], "ppo.lr", "KEY=VALUE")
    row("train-set-env-key", ["train", *run, "--set", "env_overrides.terminaton.episode_seconds=1"], "terminaton")
    row("train-set-reward-weight", ["train", *run, "--set", "reward_weights.nope=1"], "nope")
    row("train-set-nan", ["train", *run, "--set", "ppo.gamma=.nan"], "ppo.gamma")
    for value in ("inf", "nan"):
        row(f"train-lr-{value}", ["train", *run, "--warm-start", str(WALKER), "--lr", value], "--lr", value)
    row("train-lr-negative", ["train", *run, "--warm-start", str(WALKER), "--lr", "-1"], "learning_rate", "-1")
    row("train-lr-without-warm-start", ["train", *run, "--lr", "1e-4"], "warm_start.checkpoint", "--warm-start")
    row("train-warm-start-without-lr", ["train", *run, "--warm-start", str(WALKER)], "warm_start.learning_rate", "--lr")
    row("train-flag-and-set", ["train", *run, "--set", "total_steps=5"], "total_steps", "--steps")
    row("train-deadline-nan", ["train", *run, "--deadline-minutes", "nan"], "--deadline-minutes", "nan")
    row("train-deadline-negative", ["train", *run, "--deadline-minutes", "-5"], "deadline_s", "-300")
    row("train-unknown-reward", ["train", *run, "--reward", "nope_v9"], "nope_v9")
    row("train-unknown-env", ["train", *run, "--env", "vbot_moon"], "vbot_moon")
    row("train-num-envs-0", ["train", "--run-dir", "{tmp}/run", "--num-envs", "0"], "num_envs", "0")
    row("train-schedule", ["train", *run, "--warm-start", str(WALKER), "--lr", "1e-4", "--schedule", "wavy"], "wavy")
    row("train-warm-start-garbage", ["train", *run, "--warm-start", "{world}/ck_garbage.pt", "--lr", "1e-4"],
        "ck_garbage.pt")
    row("train-warm-start-bad-activation", ["train", *run, "--warm-start", "{world}/ck_bad_activation.pt", "--lr",
                                            "1e-4"], "ck_bad_activation.pt", "wiggle")
    row("train-warm-start-bad-json", ["train", *run, "--warm-start", "{world}/ck_bad_json.pt", "--lr", "1e-4"],
        "ck_bad_json.pt")
    row("train-warm-start-missing", ["train", *run, "--warm-start", "{tmp}/gone.pt", "--lr", "1e-4"], "gone.pt")
    row("train-distill-bad-activation", ["train", *run, "--distill-from", "{world}/ck_bad_activation.pt"],
        "ck_bad_activation.pt", "wiggle")
    row("train-distill-and-warm-start", ["train", *run, "--distill-from", str(WALKER), "--warm-start", str(WALKER),
                                         "--lr", "1e-4"], "--distill-from", "--warm-start")
    row("train-run-dir-is-file", ["train", "--run-dir", "{world}/a_file.txt", "--num-envs", "8"], "a_file.txt")
    for name, culprit in (("train_dup.yaml", "duplicate key 'num_envs'"), ("train_non_utf8.yaml", "UTF-8"),
                          ("train_unknown.yaml", "num_envz"), ("train_list.yaml", "mapping")):
        row(f"train-config-{name.removesuffix('.yaml').removeprefix('train_').replace('_', '-')}",
            ["train", *run, "--config", f"{{world}}/{name}"], name, culprit)
    row("train-config-missing", ["train", *run, "--config", "{tmp}/gone.yaml"], "gone.yaml")
    for folder, culprit in (("run_corrupt", "not valid JSON"), ("run_incomplete", "'train'"),
                            ("run_train_list", "'train'"), ("run_bad_values", "num_envs"),
                            ("run_non_utf8", "UTF-8"), ("run_no_checkpoint", "latest.pt"),
                            ("run_array", "object")):
        row(f"train-resume-{folder.removeprefix('run_').replace('_', '-')}", ["train", "--resume", f"{{world}}/{folder}"],
            folder, culprit)
    row("train-resume-not-a-run", ["train", "--resume", "{world}/rank_empty"], "rank_empty", "resolved_config.json")
    row("train-resume-with-flags", ["train", "--resume", "{world}/run_incomplete", "--steps", "5"], "--steps")

    # the reward library
    row("reward-library-missing", ["reward", "list"], "MOTRIX_REWARD_LIBRARY", "gone",
        env={"MOTRIX_REWARD_LIBRARY": "{tmp}/gone"})
    row("reward-library-is-file", ["reward", "list"], "MOTRIX_REWARD_LIBRARY", "a_file.txt",
        env={"MOTRIX_REWARD_LIBRARY": "{world}/a_file.txt"})
    row("reward-list-non-utf8", ["reward", "list"], "bad_utf8_v1.yaml", "UTF-8",
        env={"MOTRIX_REWARD_LIBRARY": "{world}/lib_non_utf8"})
    row("reward-show-non-utf8", ["reward", "show", "bad_utf8_v1"], "bad_utf8_v1.yaml", "UTF-8",
        env={"MOTRIX_REWARD_LIBRARY": "{world}/lib_non_utf8"})
    row("reward-list-duplicate-key", ["reward", "list"], "dup_v1.yaml", "duplicate key 'alive'",
        env={"MOTRIX_REWARD_LIBRARY": "{world}/lib_dup"})
    row("reward-list-bad-status", ["reward", "list", "--status", "great"], "great", "champion")
    row("reward-show-unknown", ["reward", "show", "nope_v9"], "nope_v9")
    row("reward-diff-unknown", ["reward", "diff", "flat_nav_v3", "nope_v9"], "nope_v9")
    new = ["reward", "new", "flat_nav_x1", "--from", "flat_nav_v3"]
    row("reward-new-family-escapes", [*new, "--family", "../../escape"], "../../escape")
    row("reward-new-family-absolute", [*new, "--family", "{tmp}/abs"], "abs", "family")
    for value in ("nan", ".nan", "inf", "-.inf"):
        row(f"reward-new-weight-{value.strip('.-')}{'-yaml' if '.' in value else ''}",
            [*new, "--set", f"progress.weight={value}"], "progress", "finite")
    row("reward-new-param-nan", [*new, "--set", "heading.params.sigma=nan"], "heading", "sigma")
    row("reward-new-unknown-term", [*new, "--set", "feet_stomp.weight=1"], "feet_stomp")
    row("reward-new-unknown-parent", ["reward", "new", "flat_nav_x1", "--from", "nope_v9"], "nope_v9")
    row("reward-new-exists", ["reward", "new", "flat_nav_v3", "--from", "flat_nav_v3"], "flat_nav_v3", "exists")
    row("reward-new-unknown-env", [*new, "--env", "vbot_moon"], "vbot_moon")
    row("reward-new-bad-name", ["reward", "new", "a/b", "--from", "flat_nav_v3"], "name")
    row("reward-archive-corrupt-run", ["reward", "archive", "x1", "--run", "{world}/run_corrupt"], "run_corrupt",
        "JSON")
    row("reward-archive-no-reward", ["reward", "archive", "x1", "--run", "{world}/run_no_reward"], "run_no_reward",
        "'reward'")
    row("reward-archive-not-a-run", ["reward", "archive", "x1", "--run", "{tmp}"], "resolved_config.json")
    row("reward-archive-family-escapes", ["reward", "archive", "x1", "--run", "{world}/run_incomplete",
                                          "--family", "../escape"], "../escape")
    row("reward-promote-unknown", ["reward", "promote", "nope_v9"], "nope_v9")
    row("reward-reject-unknown", ["reward", "reject", "nope_v9", "--why", "no"], "nope_v9")
    row("reward-audit-unknown", ["reward", "audit", "nope_v9"], "nope_v9")
    row("reward-audit-unknown-env", ["reward", "audit", "flat_nav_v3", "--env", "vbot_moon"], "vbot_moon")

    # the simulation and benchmarks
    for cmd in ("render", "topdown", "flythrough"):
        row(f"env-{cmd}-unknown-env", ["env", cmd, "--env", "vbot_moon", "--out", "{tmp}/o"], "vbot_moon")
    row("env-render-unknown-policy", ["env", "render", "--policy", "dance", "--out", "{tmp}/o.mp4"], "dance")
    row("env-flythrough-seconds-inf", ["env", "flythrough", "--seconds", "inf", "--out", "{tmp}/o.mp4"], "--seconds")
    row("bench-env-sizes", ["bench", "env", "--sizes", "8,lots"], "--sizes", "lots")
    row("bench-env-sizes-zero", ["bench", "env", "--sizes", "0"], "--sizes")
    row("bench-env-unknown-env", ["bench", "env", "--env", "vbot_moon", "--sizes", "8"], "vbot_moon")
    row("bench-train-sizes", ["bench", "train", "--sizes", "x"], "--sizes")
    row("bench-train-unknown-engine", ["bench", "train", "--sizes", "8", "--sim", "bullet"], "--sim", "bullet",
        "motrixsim")
    row("bench-train-unknown-env", ["bench", "train", "--sizes", "8", "--env", "vbot_moon"], "--env", "vbot_moon",
        "vbot_navigation_section01")
    row("bench-train-levels-on-flat", ["bench", "train", "--sizes", "8", "--levels", "3"], "--levels",
        "vbot_navigation_section001")
    start = ["--mode", "full", "--plan", "smoke", "--budget-hours", "0.1", "--db", "sqlite:///{tmp}/new.db"]
    row("start-parallel-0", [*start, "--parallel", "0"], "--parallel 0", "greater than or equal to 1")
    row("start-unknown-executor", [*start, "--executor", "slurm"], "--executor 'slurm'", "'local' or 'ray'")
    row("start-cpus-per-trial-0", [*start, "--cpus-per-trial", "0"], "--cpus-per-trial 0")
    row("start-archive-to-a-file", [*start, "--archive-to", "{world}/a_file.txt"], "a_file.txt")
    row("bench-share-unknown-case", ["bench", "share", "--case", "crowded"], "--case", "crowded")
    row("bench-cluster-unknown-case", ["bench", "cluster", "--case", "three"], "--case", "three", "ray-two")
    row("bench-cluster-case-needs-ray", ["bench", "cluster", "--case", "ray-two"], "ray-two", "--ray-address")
    row("bench-sim-missing-checkpoint", ["bench", "sim", "--checkpoint", "{tmp}/gone.pt"], "gone.pt")
    row("bench-sim-unknown-candidate", ["bench", "sim", "--only", "ode"], "--only", "ode")
    return rows


ROWS = _rows()


def _fill(text: str, world: Path, tmp: Path) -> str:
    return text.replace("{world}", str(world)).replace("{tmp}", str(tmp))


@pytest.mark.parametrize("argv, culprit, env", ROWS)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(argv, culprit, env, world, tmp_path, monkeypatch):
    work = tmp_path / "work"  # the working folder: default runs/ and databases land here
    work.mkdir()
    monkeypatch.chdir(work)
    monkeypatch.delenv("MOTRIX_DB", raising=False)
    monkeypatch.setenv("MOTRIX_REWARD_LIBRARY", str(world / "lib"))
    for key, value in env.items():
        monkeypatch.setenv(key, _fill(value, world, work))
    before, around = _snapshot(world), sorted(p.name for p in world.parent.iterdir())
    res = CliRunner().invoke(app, [_fill(a, world, work) for a in argv])
    assert "Traceback" not in res.output, res.output
    assert res.exit_code == 2, (res.exit_code, res.output, res.exception)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    for word in culprit:
        assert _fill(word, world, work) in lines[0], (word, lines[0])
    assert _snapshot(world) == before, "a refused command changed the files it read"
    assert not any(work.iterdir()), f"a refused command wrote {sorted(p.name for p in work.rglob('*'))}"
    assert sorted(p.name for p in world.parent.iterdir()) == around, "a refused command wrote outside its folders"


USAGE_ROWS = [  # typer's own refusals: one line naming the command and the option, exit 2
    pytest.param(["env", "list", "extra"], "extra", id="env-list-extra-argument"),
    pytest.param(["bench", "timestep", "--steps", "10"], "--steps", id="bench-timestep-steps"),
    pytest.param(["bench", "course", "--num-envs", "0"], "--num-envs", id="bench-course-num-envs"),
    pytest.param(["bench", "reliability", "--campaigns", "1"], "--campaigns", id="bench-reliability-campaigns"),
    pytest.param(["bench", "sim", "--worlds", "0"], "--worlds", id="bench-sim-worlds"),
    pytest.param(["bench", "cluster", "--steps", "10"], "--steps", id="bench-cluster-steps"),
    pytest.param(["bench", "cluster", "--trials", "1"], "--trials", id="bench-cluster-trials"),
    pytest.param(["eval", "--checkpoint", str(WALKER), "--episodes", "0"], "--episodes", id="eval-episodes-0"),
    pytest.param(["play", "--checkpoint", str(WALKER), "--seconds", "nan"], "--seconds", id="play-seconds-nan"),
    pytest.param(["probe", "--checkpoint", str(WALKER), "--min-error", "nan"], "--min-error", id="probe-min-error-nan"),
    pytest.param(["reward", "audit", "flat_nav_v3", "--seconds", "nan"], "--seconds", id="reward-audit-seconds-nan"),
    pytest.param(["env", "render", "--seconds", "nan"], "--seconds", id="env-render-seconds-nan"),
    pytest.param(["eval"], "--checkpoint", id="eval-missing-checkpoint"),
    pytest.param(["export", "--checkpoint", str(WALKER), "--out", "o.onnx", "--format", "onnx", "--steps", "0"],
                 "--steps", id="export-steps-0"),
    pytest.param(["evl"], "evl", id="unknown-command"),
    pytest.param(["reward", "shwo", "x"], "shwo", id="unknown-subcommand"),
]


@pytest.mark.parametrize("argv, culprit", USAGE_ROWS)
def test_usage_errors_exit_2_without_traceback(argv, culprit, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(app, argv)
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and culprit in lines[0], res.stderr
    assert not any(tmp_path.iterdir())


def test_help_is_still_help():
    for argv in ([], ["bench"], ["eval", "--help"]):
        res = CliRunner().invoke(app, argv)
        assert "Usage: " in res.output and "error:" not in res.output, (argv, res.output)


def _command_paths(group, prefix=()) -> set[tuple[str, ...]]:
    out = set()
    for name, cmd in group.commands.items():
        sub = getattr(cmd, "commands", None)
        out |= _command_paths(cmd, (*prefix, name)) if sub is not None else {(*prefix, name)}
    return out


def test_every_command_has_help_in_its_panel():
    paths = _command_paths(get_command(app))
    assert len(paths) > 30
    for path in sorted(paths):
        res = CliRunner().invoke(app, [*path, "--help"])
        assert res.exit_code == 0 and "Usage: " in res.output and "error:" not in res.output, (path, res.output)
    top = CliRunner().invoke(app, ["--help"]).output
    from starter_kit_schedule.cli import PANELS
    for panel in PANELS:
        assert panel.split(" (")[0] in top


def test_the_table_walks_every_command():
    """A new command must bring its bad-input rows (the root's --mode counts as one command)."""
    covered = set()
    for p in [*ROWS, *USAGE_ROWS]:
        argv = p.values[0]
        covered.add(("--mode",) if argv[0] == "--mode" else tuple(argv[:2]) if argv[0] in ("reward", "env", "bench", "db")
                    else (argv[0],))
    assert _command_paths(get_command(app)) | {("--mode",)} <= covered


def _command_functions() -> dict[str, set[str]]:
    """Per CLI module, the names of its functions registered as commands."""
    cli = ROOT / "starter_kit_schedule" / "cli"
    out = {}
    for path in sorted(cli.glob("*.py")):
        names = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and any(
                    isinstance(d, ast.Call) and isinstance(d.func, ast.Attribute)
                    and d.func.attr in ("command", "callback") for d in node.decorator_list):
                names.add(node.name)
        out[path.name] = names
    return out


def test_no_command_calls_another_commands_function():
    """A typer command called as a function gets OptionInfo objects for the options it is not given
    (`--mode eval` crashed so); shared bodies are plain functions."""
    own = _command_functions()
    commands = set().union(*own.values())
    assert {"eval_cmd", "train", "status", "reward_show"} <= commands
    for path in sorted((ROOT / "starter_kit_schedule" / "cli").glob("*.py")):
        tree = ast.parse(path.read_text())
        imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
                    and (n.module or "").startswith("starter_kit_schedule.cli.") for a in n.names}
        called = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
        via_module = {n.func.attr for n in ast.walk(tree) if isinstance(n, ast.Call)
                      and isinstance(n.func, ast.Attribute) and isinstance(n.func.value, ast.Name)
                      and n.func.value.id in {p.stem for p in path.parent.glob("*.py")}}
        found = imported & commands | called & own[path.name] | via_module & commands
        assert not found, (path.name, found)


def test_mode_eval_runs_the_eval_command_body(monkeypatch):
    """`automl --mode eval` (the README's spelling) evaluates with the values it was given."""
    seen = {}

    def evaluate(checkpoint, env_id=None, episodes=1000, seed=0, **kw):
        seen.update(checkpoint=checkpoint, env=env_id, episodes=episodes, seed=seed, overrides=kw["env_overrides"])
        raise SystemExit(0)  # the table after it needs a real result; the wiring is what is checked

    monkeypatch.setattr("starter_kit_schedule.trainer.evaluate.evaluate", evaluate)
    res = CliRunner().invoke(app, ["--mode", "eval", "--checkpoint", str(WALKER), "--env",
                                   "vbot_navigation_section001", "--episodes", "3", "--seed", "4"])
    assert res.exit_code == 0, res.output
    assert seen == {"checkpoint": WALKER, "env": "vbot_navigation_section001", "episodes": 3, "seed": 4,
                    "overrides": {}}


def test_read_only_commands_leave_the_database_file_as_it_was(world, tmp_path, monkeypatch):
    """status, checkpoints and reward show neither migrate nor switch a database's journal mode."""
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "rollback.db"
    shutil.copy(world / "good.db", path)
    _sql(path, "PRAGMA journal_mode=DELETE")
    before = path.read_bytes()
    url = f"sqlite:///{path}"
    for argv, code in ((["status", "c1", "--db", url], 0), (["status", "c1", "--db", url, "--json"], 0),
                       (["checkpoints", "c1", "--db", url], 0),
                       (["reward", "show", "flat_nav_v3", "--db", url], 0), (["checkpoints", "ghost", "--db", url], 2)):
        res = CliRunner().invoke(app, argv)
        assert res.exit_code == code, (argv, res.output)
        assert path.read_bytes() == before, argv
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rollback.db"]


def test_shipped_plans_pass_the_whole_plan_check():
    for name in ("default", "quick", "smoke"):
        assert load_plan(name).name == name


def test_every_activation_the_configs_accept_is_one_rsl_rl_builds():
    from rsl_rl.utils import resolve_nn_activation

    from starter_kit_schedule.trainer.config import ACTIVATIONS

    for name in ACTIVATIONS:
        resolve_nn_activation(name)
    with pytest.raises(ValueError):
        resolve_nn_activation("wiggle")


def test_the_console_script_says_one_line_too(world, tmp_path):
    """The real entry point, in its own process: an unknown campaign to promote (a traceback before)."""
    import subprocess
    import sys

    db_file = tmp_path / "copy.db"
    shutil.copy(world / "good.db", db_file)
    proc = subprocess.run([sys.executable, str(ROOT / "starter_kit_schedule" / "automl.py"), "promote", "ghost",
                           "--stage", "flat", "--trial", "1", "--db", f"sqlite:///{db_file}"],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.strip().splitlines() == [proc.stderr.strip()] and "'ghost'" in proc.stderr
