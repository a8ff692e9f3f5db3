"""The orchestrator end to end on the tiny smoke plan: rows, files, warm-start LR, kill and resume."""

import json
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from starter_kit_schedule.cli import app
from starter_kit_schedule.db import repo
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.plan import Leg, Param, PlanError, Screen, check_plan, load_plan, plan_from_json
from starter_kit_schedule.campaign_setup import create_campaign
from starter_kit_schedule.scheduler import Scheduler
from starter_kit_schedule.states import TrialStatus
from starter_kit_schedule.status import report, shown_status
from starter_kit_schedule.trainer.config import PPOConfig
from starter_kit_schedule.trainer.lineage import lineage

from helpers import campaign_cmd, check_finished_campaign, long_smoke

ROOT = Path(__file__).resolve().parents[1]


def test_smoke_campaign_killed_and_resumed(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    db = f"sqlite:///{tmp_path / 'automl.db'}"
    store = Store(db)
    proc = subprocess.Popen(campaign_cmd(db, "c1"), start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline:  # kill the orchestrator while its second trial is running
        with store.session() as s:
            running = [t for t in repo.stage_trials(s, 1) if t.status == "running"] if repo.campaign(s, "c1") else []
            if running and running[0].id == 2:
                break
        time.sleep(0.2)
    else:
        proc.kill()
        pytest.fail("the campaign never started its second trial")
    os.killpg(proc.pid, signal.SIGKILL)  # the orchestrator dies; its worker is left orphaned
    proc.wait()
    with store.session() as s:
        assert repo.campaign(s, "c1").status == "running"
    res = CliRunner().invoke(app, ["resume", "c1", "--db", db])
    assert res.exit_code == 0, res.output
    assert "re-queued" in res.output
    camp = check_finished_campaign(store, "c1")
    with store.session() as s:
        lost = [t for t in repo.stage_trials(s, 1) if t.kind == "lost"]
        assert len(lost) == 1 and lost[0].status == "failed" and "re-queued" in lost[0].error
        requeued = [t for t in repo.stage_trials(s, 1) if t.kind == "search" and t.params == lost[0].params]
        assert requeued and requeued[0].status == TrialStatus.COMPLETED
    res = CliRunner().invoke(app, ["status", "c1", "--db", db, "--json"])
    data = json.loads(res.stdout)
    assert [st["status"] for st in data["stages"]] == ["promoted", "promoted"]
    assert data["left_s"] > 0 and data["spent_s"] == pytest.approx(camp.spent_s)


def _wait_for_trial(store, name: str, trial_id: int, proc) -> int:
    """The pid of trial trial_id's worker once it runs."""
    deadline = time.time() + 120
    while time.time() < deadline:
        with store.session() as s:
            t = repo.trial(s, trial_id) if repo.campaign(s, name) else None
            if t is not None and t.status == "running" and t.pid:
                return t.pid
        time.sleep(0.2)
    proc.kill()
    pytest.fail(f"the campaign never started trial {trial_id}")


def test_sigterm_ends_the_running_trial_marks_the_campaign_interrupted_and_resume_goes_on(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    db = f"sqlite:///{tmp_path / 'automl.db'}"
    store = Store(db)
    # 4× longer trials: a warm worker can finish a smoke trial before the stop reaches it
    proc = subprocess.Popen(campaign_cmd(db, "c1", plan=long_smoke(tmp_path)), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    worker = _wait_for_trial(store, "c1", 1, proc)
    proc.send_signal(signal.SIGTERM)  # what a scheduler's or a terminal's stop sends
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM, err
    with pytest.raises(ProcessLookupError):  # its worker went with it: nothing trains unrecorded
        os.kill(worker, 0)
    with store.session() as s:
        camp = repo.campaign(s, "c1")
        assert camp.status == "interrupted" and "automl resume c1" in camp.message
        lost = [t for t in repo.stage_trials(s, 1) if t.kind == "lost"]
        assert len(lost) == 1 and lost[0].id == 1 and "re-queued" in lost[0].error
        budget = camp.budget_s
    for bad, why in (("0", "has spent"), ("nan", "finite")):  # the whole budget: more than was spent
        res = CliRunner().invoke(app, ["resume", "c1", "--db", db, "--budget-hours", bad])
        assert res.exit_code == 2 and "--budget-hours" in res.stderr and why in res.stderr, res.output
    with store.session() as s:
        assert repo.campaign(s, "c1").budget_s == budget and repo.campaign(s, "c1").status == "interrupted"
    res = CliRunner().invoke(app, ["resume", "c1", "--db", db, "--budget-hours", "1.5"])
    assert res.exit_code == 0, res.output
    check_finished_campaign(store, "c1")
    with store.session() as s:
        assert repo.campaign(s, "c1").budget_s == 1.5 * 3600 != budget
        assert [e.kind for e in repo.events(s, "c1")].count("budget_changed") == 1


def test_bad_campaign_input_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    db = f"sqlite:///{tmp_path / 'automl.db'}"
    runner = CliRunner()
    for args, expect in ((["--mode", "full", "--plan", "smoke", "--budget-hours", "0"], "--budget-hours"),
                         (["--mode", "walk", "--plan", "smoke"], "unknown mode 'walk'"),
                         (["--mode", "stage", "--plan", "nope"], "unknown plan 'nope'"),
                         (["--mode", "stage", "--plan", "smoke", "--stage", "moon"], "no stage 'moon'"),
                         (["--mode", "stage", "--plan", "smoke", "--stage", "bumps"], "--warm-from"),
                         (["resume", "ghost"], "unknown campaign 'ghost'")):
        res = runner.invoke(app, [*args, "--db", db])
        assert res.exit_code == 2, (args, res.output)
        assert expect in res.stderr and len(res.stderr.strip().splitlines()) == 1
    with Store(db).session() as s:
        assert repo.campaigns(s) == []


def test_bad_plans_name_the_key(tmp_path):
    bad = tmp_path / "p.yaml"
    text = (ROOT / "starter_kit_schedule" / "plans" / "smoke.yaml").read_text()
    bad.write_text(text.replace("env_id: vbot_navigation_section01\n", "env_id: vbot_navigation_moon\n"))
    with pytest.raises(PlanError, match=r"stages.1.env_id.*unknown env id 'vbot_navigation_moon'"):
        load_plan(bad)
    bad.write_text(text.replace("reward: course_s1_v1", "reward: nope_v9"))
    with pytest.raises(PlanError, match=r"stages.1.reward.*unknown reward variant 'nope_v9'"):
        load_plan(bad)
    bad.write_text(text.replace("trials: 2", "trials: 2\n    triels: 3", 1))
    with pytest.raises(PlanError, match=r"stages.0.triels"):
        load_plan(bad)
    bad.write_text(text.replace("learning_rate: {kind: float", "gravity: {kind: float", 1))
    with pytest.raises(PlanError, match="'gravity' is not searchable"):
        load_plan(bad)
    bad.write_text(text.replace("threshold: 0.0, patience: 0}", "threshold: 0.0, patience: 0, screens: [{kind: engine}]}", 1))
    with pytest.raises(PlanError, match=r"stages.0.promotion.screens.0.*names the engine it runs in"):
        load_plan(bad)
    # a check over the whole stage names it without burying the line in the stage's every value
    course = (ROOT / "starter_kit_schedule" / "plans" / "course.yaml").read_text()
    stairs = r"(metric: finish_rate, threshold: 0.5, max_fall_rate: 0.1, patience: )\d+,"
    assert re.search(stairs, course)
    bad.write_text(re.sub(stairs, r"\g<1>1,", course, count=1))
    with pytest.raises(PlanError, match=r"stages.2.*promotion.patience 1: a leg past the patience never runs") as err:
        load_plan(bad)
    assert len(str(err.value)) < 400


def test_a_failing_stage_stops_with_a_clear_message(tmp_path):
    plan = load_plan("smoke")
    broken = plan.model_copy(update={"max_consecutive_failures": 2, "stages": (
        plan.stages[0].model_copy(update={"reward": "flat_nav_v3", "search": {}, "trials": 3,
                                          "env_overrides": {"observation": {"height_scan": True},
                                                            "termination": {"episode_seconds": 1.0}},
                                          "train_overrides": {"task": {"spawn_radius": [5.0, 1.0]}}}),)})
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, broken, "stage", 0.1, "broken", tmp_path / "runs")
    assert Scheduler(store, "broken").run() == "stopped"
    with store.session() as s:
        st = repo.campaign(s, "broken").stages[0]
        assert st.status == "stopped" and "2 trials failed in a row" in st.decision
        assert all(t.status == "failed" and "spawn_radius" in t.error for t in st.trials)
        assert [e.kind for e in repo.events(s, "broken", level="error")].count("trial_failed") == 2


def test_a_stage_below_its_bar_that_may_advance_hands_its_champion_to_the_next_which_judges_it_too(tmp_path):
    plan = load_plan("smoke")
    flat, bumps = plan.stages
    unreachable = flat.promotion.model_copy(update={"max_fall_rate": 0.0, "threshold": 1.0, "on_miss": "advance"})
    plan = plan.model_copy(update={"stages": (flat.model_copy(update={"trials": 1, "top_k": 1, "promotion": unreachable}),
                                              bumps.model_copy(update={"trials": 1}))})
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "full", 0.25, "adv", tmp_path / "runs")
    assert Scheduler(store, "adv").run() == "completed"
    with store.session() as s:
        camp = repo.campaign(s, "adv")
        first, second = camp.stages
        assert first.status == "advanced" and "next stage" in first.decision and first.champion_checkpoint_id
        assert camp.message == "advanced below their bars: flat"
        assert second.status == "promoted"
        assert [t.warm_start_checkpoint_id for t in second.trials if t.kind == "search"] == [first.champion_checkpoint_id]
        # what the second stage began from is one of its candidates, judged on its own env in a row of its own
        began = [t for t in second.trials if t.kind == "external"]
        assert len(began) == 1 and began[0].checkpoints[0].path == repo.checkpoint(s, first.champion_checkpoint_id).path
        assert [e.env_id for e in began[0].checkpoints[0].evaluations if e.kind == "reeval"] == [second.env_id]
        assert [e.env_id for e in repo.checkpoint(s, first.champion_checkpoint_id).evaluations if e.kind == "reeval"] \
            == [first.env_id]


WALKER = "starter_kit_schedule/pretrained/flat_walker.pt"


def walker_stage_plan(**stage_updates):
    """One flat stage that starts from the shipped walker, with trials wrecked by an absurd LR and an
    evaluation (a centre 2 m away, 6 s) that the walker passes and a wreck does not."""
    plan = load_plan("smoke")
    short = {"task": {"spawn_radius": [1.5, 2.5]}, "termination": {"episode_seconds": 6.0},
             "observation": {"height_scan": True}}
    stage = plan.stages[0].model_copy(update={
        "reward": "flat_nav_v4", "initial_checkpoint": WALKER, "warm_start": plan.stages[1].warm_start,
        "trials": 1, "top_k": 1, "env_overrides": short, "train_overrides": {},
        "search": {"learning_rate": Param(kind="fixed", value=2.0)}, **stage_updates})
    return plan.model_copy(update={"stages": (stage,), "ppo": {"num_steps_per_env": 8, "num_learning_epochs": 4}})


def test_the_initial_checkpoint_stays_champion_when_fine_tuning_ruins_it(tmp_path):
    """A stage that starts from the shipped walker re-evaluates it beside its trials: a trial wrecked
    by an absurd learning rate must not replace it."""
    ruin = walker_stage_plan()
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, ruin, "stage", 0.1, "ruin", tmp_path / "runs")
    assert Scheduler(store, "ruin").run() == "completed"
    with store.session() as s:
        st = repo.campaign(s, "ruin").stages[0]
        external = [t for t in st.trials if t.kind == "external"]
        search = [t for t in st.trials if t.kind == "search"]
        assert len(external) == 1 and len(search) == 1 and search[0].effective_lr == pytest.approx(1.0)
        reeval = {t.kind: [e.score for e in repo.final_checkpoint(s, t.id).evaluations if e.kind == "reeval"]
                  for t in (external[0], search[0])}
        assert reeval["external"][0] > reeval["search"][0]  # the walker reaches a centre 2 m away; the wreck not
        champion = repo.checkpoint(s, st.champion_checkpoint_id)
        assert champion.trial.kind == "external" and st.status == "promoted"


def test_a_stage_without_a_searched_lr_warm_starts_at_the_lr_its_champion_was_saved_at(tmp_path):
    """One rule for every warm start: the champion checkpoint's saved LR (where its run was, not what it
    was configured with) × the stage's multiplier."""
    plan = load_plan("smoke")
    flat, bumps = plan.stages
    search = {k: v for k, v in bumps.search.items() if k != "learning_rate"}
    plan = plan.model_copy(update={"stages": (flat.model_copy(update={"trials": 1, "top_k": 1}),
                                              bumps.model_copy(update={"trials": 1, "search": search}))})
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "full", 0.2, "saved", tmp_path / "runs")
    Scheduler(store, "saved").run()
    with store.session() as s:
        first, second = repo.campaign(s, "saved").stages
        (trial,) = [t for t in second.trials if t.kind == "search"]
        champion = repo.checkpoint(s, first.champion_checkpoint_id)
        assert trial.warm_start_checkpoint_id == champion.id and "learning_rate" not in trial.params
        assert trial.effective_lr == pytest.approx(champion.meta["learning_rate"] * bumps.warm_start.lr_multiplier)


def test_a_retrain_continues_at_the_learning_rate_its_champion_ran_at(tmp_path):
    """A warm-started stage's champion trained at (its LR × the stage's multiplier); retraining it
    with more steps must go on at that effective LR, not at the searched value before the multiplier."""
    plan = load_plan("smoke")
    flat, bumps = plan.stages
    never = bumps.promotion.model_copy(update={"threshold": 1e9, "patience": 1})
    plan = plan.model_copy(update={"stages": (flat.model_copy(update={"trials": 1, "top_k": 1}),
                                              bumps.model_copy(update={"trials": 1, "promotion": never}))})
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "full", 0.2, "again", tmp_path / "runs")
    assert Scheduler(store, "again").run() == "stopped"
    with store.session() as s:
        st = repo.campaign(s, "again").stages[1]
        (search,), (retrain,) = ([t for t in st.trials if t.kind == k] for k in ("search", "retrain"))
        assert search.effective_lr == pytest.approx(search.params["learning_rate"] * 0.5)
        assert retrain.status == TrialStatus.COMPLETED and retrain.steps == 2 * search.steps
        assert retrain.effective_lr == pytest.approx(search.effective_lr)
        assert repo.checkpoint(s, retrain.warm_start_checkpoint_id).trial_id == search.id
        assert "patience (1)" in st.decision


def test_a_champion_that_meets_the_bar_is_screened_before_promotion(tmp_path):
    """A stage's screens run on a champion that meets its threshold, once: face-away launches in the
    stage's engine, and the stage's evaluation again in the other engine (MotrixSim here), which must
    meet the same bar; the decision follows the recorded results."""
    promotion = load_plan("smoke").stages[0].promotion.model_copy(update={
        "screens": (Screen(kind="face_away", episodes=2, max_failure_rate=0.0),
                    Screen(kind="engine", sim="motrixsim", episodes=3))})
    plan = walker_stage_plan(promotion=promotion)
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "stage", 0.1, "screened", tmp_path / "runs")
    Scheduler(store, "screened").run()
    with store.session() as s:
        st = repo.campaign(s, "screened").stages[0]
        screens = {e.metric: e for e in repo.checkpoint(s, st.champion_checkpoint_id).evaluations if e.kind == "screen"}
        face, engine = screens["face_away:2"], screens["engine:motrixsim:3"]
        cells = face.metrics["cells"]
        assert [c["side"] for c in cells] == ["left", "right"] and face.episodes == 4
        assert engine.episodes == 3 and engine.metrics["simulator"].startswith("motrixsim")
        failed = face.metrics["failures"]
        holds = engine.score >= promotion.threshold and engine.metrics["fall_rate"] <= promotion.max_fall_rate
        assert (st.status == "promoted") == (failed == 0 and holds)
        assert failed == 0 or "screen face_away" in st.decision
        assert not failed == 0 or holds or "screen engine motrixsim" in st.decision


def _walker_stage_that_never_promotes(tmp_path, name, **stage_updates):
    """walker_stage_plan whose bar (reach rate 2.0) is never met, run to its stop after one round."""
    never = load_plan("smoke").stages[0].promotion.model_copy(update={"threshold": 2.0, "patience": 1})
    plan = walker_stage_plan(promotion=never, **stage_updates)
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "stage", 0.1, name, tmp_path / "runs")
    assert Scheduler(store, name).run() == "stopped"
    return store, plan


def test_retraining_an_external_champion_uses_its_saved_lr_and_a_trials_steps(tmp_path):
    """When the walker itself is the best and misses the bar, the retrain goes on from it at the LR
    its optimizer was at when saved (1e-5, not the 3e-4 its run was configured with), for twice a
    trial's steps (not twice the walker's whole history)."""
    store, plan = _walker_stage_that_never_promotes(tmp_path, "again")
    with store.session() as s:
        st = repo.campaign(s, "again").stages[0]
        (external,), (retrain,) = ([t for t in st.trials if t.kind == k] for k in ("external", "retrain"))
        assert repo.checkpoint(s, retrain.warm_start_checkpoint_id).trial_id == external.id
        assert retrain.effective_lr == pytest.approx(1e-5) == external.params["learning_rate"]
        assert retrain.steps == 2 * plan.stages[0].steps_per_trial


def test_a_stage_of_no_trials_continues_its_initial_checkpoint_through_its_legs(tmp_path):
    """trials 0: no search; the initial checkpoint is evaluated as the champion and its legs go on from it."""
    store, plan = _walker_stage_that_never_promotes(tmp_path, "legs-only", trials=0, legs=(Leg(steps=1024),))
    with store.session() as s:
        st = repo.campaign(s, "legs-only").stages[0]
        assert sorted(t.kind for t in st.trials) == ["external", "retrain"]
        external, retrain = (next(t for t in st.trials if t.kind == k) for k in ("external", "retrain"))
        assert repo.checkpoint(s, retrain.warm_start_checkpoint_id).trial_id == external.id
        assert retrain.params["leg"] == 0 and retrain.steps == 1024 and retrain.status == TrialStatus.COMPLETED
    with pytest.raises(PlanError, match="initial_checkpoint"):  # nothing to go on from
        plan_from_json(plan.model_dump(mode="json") | {"stages": [
            plan.stages[0].model_dump(mode="json") | {"initial_checkpoint": None}]})


def test_a_distillation_leg_that_would_copy_the_champion_into_its_own_network_is_skipped(tmp_path):
    """A leg distilling the champion into the sizes it already has is recorded as skipped (no worker,
    no patience spent) and the next round goes on from the champion."""
    from starter_kit_schedule.trainer.checkpoint import load_checkpoint

    meta, _ = load_checkpoint(ROOT / WALKER)
    own = {"actor_hidden_dims": list(meta.actor_hidden_dims), "critic_hidden_dims": list(meta.critic_hidden_dims)}
    store, plan = _walker_stage_that_never_promotes(tmp_path, "copy", trials=0, legs=(Leg(distill=True, steps=1024, ppo=own),))
    with store.session() as s:
        st = repo.campaign(s, "copy").stages[0]
        retrains = sorted((t for t in st.trials if t.kind == "retrain"), key=lambda t: t.id)
        assert [(t.status, t.steps) for t in retrains] == [(TrialStatus.PRUNED, 0), (TrialStatus.COMPLETED, 2 * plan.stages[0].steps_per_trial)]
        assert "leg 0 skipped: the champion already has the student's network" in retrains[0].error
        assert not Path(retrains[0].run_dir).exists()  # nothing launched
        assert "leg" not in retrains[1].params  # a plain retrain of the walker, not the distillation again
        assert any("leg 0 skipped" in e.message for e in repo.events(s, "copy") if e.kind == "continuation")


def test_promote_pins_a_checkpoint_file_after_evaluating_it(tmp_path):
    db = f"sqlite:///{tmp_path / 'db.sqlite'}"
    store = Store(db)
    create_campaign(store, walker_stage_plan(), "stage", 0.1, "pin", tmp_path / "runs")
    res = CliRunner().invoke(app, ["promote", "pin", "--stage", "flat", "--checkpoint", str(ROOT / WALKER),
                                   "--db", db])
    assert res.exit_code == 0, res.output
    with store.session() as s:
        st = repo.campaign(s, "pin").stages[0]
        champion = repo.checkpoint(s, st.champion_checkpoint_id)
        assert st.status == "promoted" and champion.trial.kind == "external"
        assert champion.trial.params == {"learning_rate": pytest.approx(1e-5)}  # what a warm start goes on from
        manual = [e for e in champion.evaluations if e.kind == "manual"]
        assert len(manual) == 1 and manual[0].score > 0.5  # the walker reaches a centre 2 m away


def test_pin_champion_writes_nothing_when_the_evaluation_refuses_the_file(tmp_path, monkeypatch):
    """The external trial goes in with its evaluation, not before it."""
    from starter_kit_schedule.manual import pin_champion
    from starter_kit_schedule.trainer import evaluate as evaluate_mod

    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, walker_stage_plan(), "stage", 0.1, "pin", tmp_path / "runs")

    def refuse(*args, **kwargs):
        raise RuntimeError("does not fit the stage's env")

    monkeypatch.setattr(evaluate_mod, "evaluate", refuse)
    with pytest.raises(RuntimeError, match="does not fit"):
        pin_champion(store, "pin", "flat", None, ROOT / WALKER)
    with store.session() as s:
        st = repo.campaign(s, "pin").stages[0]
        assert st.trials == [] and st.champion_checkpoint_id is None
        assert repo.campaign_checkpoints(s, "pin") == []


def test_reeval_peak_lets_a_trials_best_intermediate_checkpoint_be_champion(tmp_path, monkeypatch):
    """A trial that peaked and declined: with reeval_peak its peak checkpoint is re-evaluated beside
    its final one, and the better re-evaluation is the champion."""
    from starter_kit_schedule.db.models import Trial
    from starter_kit_schedule.trainer import evaluate as evaluate_mod

    plan = walker_stage_plan(reeval_peak=True, initial_checkpoint=None, warm_start=None)
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "stage", 0.1, "peak", tmp_path / "runs")
    with store.session() as s:
        st = repo.campaign(s, "peak").stages[0]
        t = Trial(stage_id=st.id, kind="search", params={}, reward_variant="flat_nav_v4", seed=1, steps=10,
                  status="completed", score=13.0)
        s.add(t)
        s.flush()
        cks = {}
        for it, kind, score in ((100, "periodic", 12.0), (200, "periodic", 20.0), (300, "final", 13.0)):
            cks[it] = repo.add_checkpoint(s, t.id, f"ck_{it}.pt", it, it * 10, kind, {}).id
            repo.add_evaluation(s, cks[it], "intermediate", plan.stages[0].env_id, 0, 25, "official_mean", score, {})
        stage_id = st.id
    held_out = {"ck_200.pt": 0.95, "ck_300.pt": 0.7}  # what the fresh seeds say of each (the stage's reach_rate)

    class Result:
        def __init__(self, path):
            self.seed, self.episodes, self.path = 0, 200, Path(path).name

        def model_dump(self, mode):
            return {"reach_centre_rate": held_out[self.path], "official": None, "course": None, "fall_rate": 0.0}

    monkeypatch.setattr(evaluate_mod, "evaluate", lambda path, *a, **k: Result(path))
    champion = Scheduler(store, "peak")._name_champion(stage_id, plan.stages[0])
    assert champion == cks[200]
    with store.session() as s:
        reevals = {ck: [e.score for e in repo.checkpoint(s, ck).evaluations if e.kind == "reeval"] for ck in cks.values()}
    assert reevals == {cks[100]: [], cks[200]: [0.95], cks[300]: [0.7]}


def test_a_tie_goes_to_the_leg_that_went_on_from_the_trial_its_lineage_counted(tmp_path, monkeypatch):
    """Every candidate finishes 0 % (the stairs at difficulty 1.0): the leg whose 1,024 steps went on from the
    trial's 2,048 is the more trained, though its own run counted fewer."""
    from starter_kit_schedule.db.models import Trial
    from starter_kit_schedule.trainer import evaluate as evaluate_mod

    plan = walker_stage_plan(initial_checkpoint=None, warm_start=None)
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "stage", 0.1, "tie", tmp_path / "runs")
    with store.session() as s:
        st = repo.campaign(s, "tie").stages[0]
        cks = []
        for kind, steps, lineage in (("search", 2048, []), ("retrain", 1024, [{"env_steps": 2048}])):
            t = Trial(stage_id=st.id, kind=kind, params={}, reward_variant="flat_nav_v4", seed=1, steps=steps,
                      status="completed", score=0.0)
            s.add(t)
            s.flush()
            cks.append(repo.add_checkpoint(s, t.id, f"ck_{kind}.pt", 8, steps, "final", {"lineage": lineage}).id)
        stage_id = st.id

    class Result:
        seed, episodes = 0, 200

        def __init__(self, path):
            pass

        def model_dump(self, mode):
            return {"reach_centre_rate": 0.0, "official": None, "course": None, "fall_rate": 0.5}

    monkeypatch.setattr(evaluate_mod, "evaluate", lambda path, *a, **k: Result(path))
    assert Scheduler(store, "tie")._name_champion(stage_id, plan.stages[0]) == cks[1]


def _retraining_plan(patience: int, legs=(), **bumps_updates):
    """The smoke plan, one trial a stage, whose second stage never promotes: it retrains `patience` times."""
    plan = load_plan("smoke")
    flat, bumps = plan.stages
    never = bumps.promotion.model_copy(update={"threshold": 1e9, "patience": patience})
    return plan.model_copy(update={"stages": (flat.model_copy(update={"trials": 1, "top_k": 1}), bumps.model_copy(
        update={"trials": 1, "promotion": never, "legs": legs, **bumps_updates}))})


def _run_to_a_stop(tmp_path, plan, name):
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "full", 0.2, name, tmp_path / "runs")
    assert Scheduler(store, name).run() == "stopped"
    return store


def test_legs_continue_the_champion_with_their_own_reward_episodes_and_lr(tmp_path):
    """Retrain rounds run the stage's legs in order (what hand-run legs did), then plain retrains on
    as the champion trained; each leg's settings are in its trial's row and resolved config."""
    plan = _retraining_plan(2, (Leg(reward="course_nav_v1", train_overrides={"termination": {"episode_seconds": 2.0}},
                                    lr_multiplier=0.5, steps=512),))
    store = _run_to_a_stop(tmp_path, plan, "legs")
    with store.session() as s:
        st = repo.campaign(s, "legs").stages[1]
        (search,) = [t for t in st.trials if t.kind == "search"]
        first, second = [t for t in st.trials if t.kind == "retrain"]
        assert first.params["leg"] == 0 and first.reward_variant == "course_nav_v1" and first.steps == 512
        assert first.effective_lr == pytest.approx(0.5 * search.effective_lr)
        resolved = json.loads((Path(first.run_dir) / "resolved_config.json").read_text())
        assert resolved["env"]["termination"]["episode_seconds"] == 2.0 and resolved["reward"]["name"] == "course_nav_v1"
        assert resolved["env"]["terrain"]["levels"]["count"] == 3  # the stage's own training overrides stay
        # past the last leg: on as its champion trained (the leg's reward and overrides, if the leg's trial
        # is the champion), at the LR the champion ran at: the leg's multiplier is not applied again
        champ = repo.checkpoint(s, second.warm_start_checkpoint_id).trial
        assert "leg" not in second.params and second.params.get("on_leg") == champ.params.get("leg")
        assert second.reward_variant == champ.reward_variant
        assert second.effective_lr == pytest.approx(champ.effective_lr)
        evals = {e.env_id for t in st.trials for c in t.checkpoints for e in c.evaluations}
        assert evals == {"vbot_navigation_section01"}
        assert any("with leg 0" in e.message for e in repo.events(s, "legs") if e.kind == "continuation")
        # every round challenged the champion on the held-out episodes, whatever its training score (top_k 1)
        assert plan.stages[1].top_k == 1
        for t in (first, second):
            assert [e.kind for e in repo.final_checkpoint(s, t.id).evaluations].count("reeval") == 1


def test_legs_past_the_patience_and_bad_leg_overrides_are_refused(tmp_path):
    import yaml

    bad = tmp_path / "p.yaml"
    data = yaml.safe_load((ROOT / "starter_kit_schedule" / "plans" / "smoke.yaml").read_text())
    bumps = data["stages"][1]

    def refused(legs, patience, match):
        bumps["legs"], bumps["promotion"]["patience"] = legs, patience
        bad.write_text(yaml.safe_dump(data))
        with pytest.raises(PlanError, match=match):
            load_plan(bad)

    refused([{"reward": "course_nav_v1"}, {"lr_multiplier": 0.5}], 0, r"stages.1.*2 legs but promotion.patience 0")
    refused([{"reward": "nope_v2"}], 1, r"stages.1.legs.0.reward.*unknown reward variant 'nope_v2'")
    refused([{"train_overrides": {"termination": {"episode_secs": 3}}}], 1, r"stages.1.legs.0.train_overrides.*episode_secs")
    refused([{"ppo": {"symmetry": True}}], 1, r"key 'stages.1.legs.0.ppo.symmetry'.*known: .*symmetry_augmentation")
    refused([{"distill": True, "symmetrize": True}], 1, r"distils the champion or symmetrises it, not both")
    refused([{"distill": True, "ppo": {"symmetry_augmentation": True}}], 1,
            r"stages.1.legs.0' \(bumps\): its train config is invalid: .*distillation does not mirror")


def test_average_and_distill_are_stage_features_a_campaign_runs(tmp_path):
    """reeval_average adds each top trial's weight average of its last checkpoints to the candidates;
    a distill leg trains a fresh student to copy the champion instead of fine-tuning it."""
    from starter_kit_schedule.decisions import average_members

    assert average_members([(1, 10, False), (2, 20, False), (3, 30, True), (4, 40, False)], 2) == [2, 4]
    assert average_members([(1, 10, False), (2, 20, True)], 3) == [] and average_members([(1, 1, False)] * 3, 0) == []
    student_net = {"actor_hidden_dims": [16], "critic_hidden_dims": [16]}  # another network: not a copy, not skipped
    plan = _retraining_plan(1, (Leg(distill=True, steps=512, ppo=student_net),), reeval_average=2)
    store = _run_to_a_stop(tmp_path, plan, "avg")
    with store.session() as s:
        st = repo.campaign(s, "avg").stages[1]
        (search,) = [t for t in st.trials if t.kind == "search"]
        (average,) = [c for c in search.checkpoints if c.kind == "average"]
        assert Path(average.path).is_file() and len(average.meta["averaged_from"]) == 2
        assert any(e.kind == "reeval" for e in average.evaluations)
        (student,) = [t for t in st.trials if t.kind == "retrain"]
        resolved = json.loads((Path(student.run_dir) / "resolved_config.json").read_text())
        teacher = repo.checkpoint(s, student.warm_start_checkpoint_id).path
        assert resolved["train"]["distill"]["teacher"] == teacher and resolved["train"]["warm_start"] is None
        assert student.status == TrialStatus.COMPLETED


def test_a_symmetrize_leg_fine_tunes_the_champions_symmetric_copy_and_its_line_stays_wide(tmp_path):
    """A leg with symmetrize starts from the champion's exact left-right symmetric copy (twice as wide)
    with its own PPO settings; the retrain on from it keeps the wide networks and those settings."""
    plan = _retraining_plan(2, (Leg(symmetrize=True, ppo={"symmetry_augmentation": True}, steps=512),))
    store = _run_to_a_stop(tmp_path, plan, "sym")
    narrow = PPOConfig.model_validate(plan.ppo).actor_hidden_dims
    with store.session() as s:
        st = repo.campaign(s, "sym").stages[1]
        first, second = [t for t in st.trials if t.kind == "retrain"]
        assert first.status == second.status == TrialStatus.COMPLETED
        # the retrain after the leg goes on from the better of the two lines: the leg's stays wide
        on_leg = repo.checkpoint(s, second.warm_start_checkpoint_id).trial_id == first.id
        assert second.params.get("on_leg") == (0 if on_leg else None)
        for t, symmetrized, wide in ((first, True, True), (second, False, on_leg)):
            train = json.loads((Path(t.run_dir) / "resolved_config.json").read_text())["train"]
            assert train["warm_start"]["symmetrize"] is symmetrized and train["ppo"]["symmetry_augmentation"] is wide
            assert train["ppo"]["actor_hidden_dims"] == [(2 if wide else 1) * d for d in narrow]
        final = [c for c in first.checkpoints if c.kind == "final"][0]
        assert list(final.meta["actor_hidden_dims"]) == [2 * d for d in narrow]
        warm = repo.checkpoint(s, first.warm_start_checkpoint_id).path
        chain = lineage(Path(final.path))  # the champion's file as it is, then this leg (which symmetrised it)
        assert chain.legs[-2].checkpoint == warm and chain.legs[-2].symmetrized_from is None
        assert json.loads(chain.legs[-1].train_config_json)["warm_start"]["symmetrize"] is True


def _stop_in_the_leg_then_resume(tmp_path, monkeypatch, name, leg_steps, ready, between=lambda store: None):
    """The retraining plan's leg stopped by SIGTERM once its running trial is `ready`, then (after
    `between`) resumed to its end."""
    import signal as sig

    from starter_kit_schedule import scheduler
    from starter_kit_schedule.scheduler import CampaignInterrupted

    monkeypatch.setattr(scheduler, "POLL_S", 0.05)  # a short leg can end within one 1 s look on a quick machine
    plan = _retraining_plan(1, (Leg(lr_multiplier=0.5, steps=leg_steps),))
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "full", 0.2, name, tmp_path / "runs")

    def stop_in_the_leg():
        with store.session() as s:
            busy = [t for st in repo.campaign(s, name).stages for t in st.trials
                    if t.kind == "retrain" and t.status == TrialStatus.RUNNING and ready(t)]
            return sig.SIGTERM if busy else None

    with pytest.raises(CampaignInterrupted):
        Scheduler(store, name, stop=stop_in_the_leg).run()
    between(store)
    assert Scheduler(store, name).run() == "stopped"
    return store


def test_a_leg_stopped_midway_runs_again_on_resume(tmp_path, monkeypatch):
    store = _stop_in_the_leg_then_resume(tmp_path, monkeypatch, "legstop", 2048, lambda t: (t.iteration or 0) > 0)
    with store.session() as s:
        st = repo.campaign(s, "legstop").stages[1]
        lost = [t for t in st.trials if t.kind == "lost"]
        retrains = [t for t in st.trials if t.kind == "retrain"]
        assert [t.params.get("leg") for t in lost] == [0]
        assert [t.params.get("leg") for t in retrains] == [0] and retrains[0].status == TrialStatus.COMPLETED
        assert st.rounds == 1 and "patience (1)" in st.decision


def test_a_trial_stopped_midway_goes_on_from_its_last_checkpoint_on_resume(tmp_path, monkeypatch):
    """A long trial spans sessions: after a stop, `automl resume` redoes the lost trial's work in its
    run folder from its last saved checkpoint (same seed, same config), not from iteration 0."""
    from starter_kit_schedule.trainer.checkpoint import load_checkpoint

    def saved_where_it_stopped(store):  # the worker saves at SIGTERM: no iteration since its last evaluation is lost
        with store.session() as s:
            (lost,) = [t for t in repo.campaign(s, "goon").stages[1].trials if t.kind == "lost"]
            meta, _ = load_checkpoint(Path(lost.run_dir) / "checkpoints" / "latest.pt")
            assert meta.iteration == lost.iteration

    store = _stop_in_the_leg_then_resume(tmp_path, monkeypatch, "goon", 4096,
                                         lambda t: bool(t.checkpoints) and (t.iteration or 0)  # past a checkpoint
                                         > max(c.iteration for c in t.checkpoints) >= 4, saved_where_it_stopped)
    with store.session() as s:
        st = repo.campaign(s, "goon").stages[1]
        (lost,) = [t for t in st.trials if t.kind == "lost"]
        (again,) = [t for t in st.trials if t.kind == "retrain"]
        assert again.status == TrialStatus.COMPLETED and again.run_dir == lost.run_dir and again.seed == lost.seed
        iterations = sorted(c.iteration for c in again.checkpoints)  # the lost run's checkpoints are its own now
        assert not lost.checkpoints and iterations[0] <= 4 and len(iterations) == len(set(iterations))  # no restart
        assert iterations[-1] == again.iteration and again.env_steps >= 4096
        assert len(repo.trial_evaluations(s, again.id, ("intermediate",))) == len(iterations) - 1
        assert any(f"goes on from lost trial {lost.id}" in e.message for e in repo.events(s, "goon")
                   if e.kind == "trial_resumed")
        lost_id, again_id = lost.id, again.id
    rows = {t["id"]: t for t in report(store, "goon")["trials"]}  # the status report names the continuation
    assert rows[lost_id]["went_on_as"] == again_id and shown_status(rows[lost_id]) == f"went on as {again_id}"
    assert rows[again_id]["went_on_as"] is None and shown_status(rows[again_id]) == "completed"


def test_a_trial_whose_evaluations_plateau_ends_early_and_completes(tmp_path):
    """plateau_patience ends a trial (and a leg) once its running-mean evaluation has not beaten its
    best for that many evaluations: 1 s episodes of section 1 score 0 every time, so the flat line
    ends each of bumps' trials after its third intermediate evaluation, long before its steps."""
    store = _run_to_a_stop(tmp_path, _retraining_plan(1, (Leg(steps=4096),), plateau_patience=1), "flatline")
    with store.session() as s:
        st = repo.campaign(s, "flatline").stages[1]
        ended = [e.message for e in repo.events(s, "flatline") if e.kind == "plateaued"]
        for t in (t for t in st.trials if t.kind != "external"):  # the external: the flat champion bumps began from
            intermediate = repo.trial_evaluations(s, t.id, ("intermediate",))
            assert t.status == TrialStatus.COMPLETED and [e.score for e in intermediate] == [0.0, 0.0, 0.0]
            assert t.iteration < t.steps // (16 * 8)  # fewer iterations than its steps would take
            assert [e.kind for e in repo.trial_evaluations(s, t.id, ("final",))] == ["final"]
            assert any(m.startswith(f"trial {t.id} ended at iteration {t.iteration}") for m in ended)
        assert [t.kind for t in st.trials] == ["search", "external", "retrain"]


def test_trial_stop_steps_ends_a_search_trial_early_and_its_legs_run_their_own_steps(tmp_path):
    """trial_stop_steps ends each search trial (completed: final evaluation, then the legs) once it has
    trained that many env steps, short of steps_per_trial; a leg is a retrain and runs its own steps."""
    store = _run_to_a_stop(tmp_path, _retraining_plan(1, (Leg(steps=512),), trial_stop_steps=256), "capped")
    with store.session() as s:
        st = repo.campaign(s, "capped").stages[1]
        (search,) = [t for t in st.trials if t.kind == "search"]
        (leg,) = [t for t in st.trials if t.kind == "retrain"]
        assert search.status == TrialStatus.COMPLETED and 256 <= search.env_steps < search.steps == 1024
        assert [e.kind for e in repo.trial_evaluations(s, search.id, ("final",))] == ["final"]
        assert leg.status == TrialStatus.COMPLETED and leg.env_steps >= 512
        assert any(e.message.startswith(f"trial {search.id} ended at iteration") for e in repo.events(s, "capped")
                   if e.kind == "trial_stop_steps")


def test_a_legs_stop_steps_ends_its_run_early_and_it_completes(tmp_path):
    """Leg.stop_steps ends the leg's run (completed: final evaluation) once it has trained that many env
    steps, short of its steps (course-10's leg 0, whose 40 s episodes made it worse)."""
    store = _run_to_a_stop(tmp_path, _retraining_plan(1, (Leg(steps=4096, stop_steps=512),)), "legcap")
    with store.session() as s:
        (leg,) = [t for t in repo.campaign(s, "legcap").stages[1].trials if t.kind == "retrain"]
        assert leg.status == TrialStatus.COMPLETED and 512 <= leg.env_steps < leg.steps == 4096
        assert [e.kind for e in repo.trial_evaluations(s, leg.id, ("final",))] == ["final"]
        assert any(e.message.startswith(f"trial {leg.id} ended at iteration") and "legs.0.stop_steps is 512" in e.message
                   for e in repo.events(s, "legcap") if e.kind == "trial_stop_steps")


def test_a_from_previous_leg_leg_goes_on_from_where_the_leg_before_it_ended(tmp_path, monkeypatch):
    """Leg.from_previous_leg: leg 1 warm-starts from leg 0's final checkpoint even while the stage's best
    is another (here held at the search trial's), as a curriculum goes on; leg 2, without it, the best."""
    held, name_champion = {}, Scheduler._name_champion

    def search_trials_best(self, stage_id, cfg):  # the retraining stage's best stays its search trial's checkpoint
        champion = name_champion(self, stage_id, cfg)  # (and is recorded as such)
        if cfg.name != "bumps":
            return champion
        with self.store.session() as s:
            first = min(t.id for t in repo.stage_trials(s, stage_id) if t.kind == "search")
            return held.setdefault(stage_id, repo.final_checkpoint(s, first).id)

    monkeypatch.setattr(Scheduler, "_name_champion", search_trials_best)
    legs = (Leg(steps=512), Leg(steps=512, from_previous_leg=True), Leg(steps=512))
    store = _run_to_a_stop(tmp_path, _retraining_plan(3, legs), "chain")
    with store.session() as s:
        st = repo.campaign(s, "chain").stages[1]
        leg0, leg1, leg2 = sorted((t for t in st.trials if t.kind == "retrain"), key=lambda t: t.id)
        best = held[st.id]
        assert leg0.warm_start_checkpoint_id == best and leg2.warm_start_checkpoint_id == best
        assert leg1.warm_start_checkpoint_id == repo.final_checkpoint(s, leg0.id).id != best
    with pytest.raises(PlanError, match="legs.0.from_previous_leg"):
        check_plan(_retraining_plan(1, (Leg(from_previous_leg=True),)), "chain.yaml")


def test_resume_with_an_amended_plan_goes_on_under_it_and_refuses_to_restart_a_trial(tmp_path, monkeypatch):
    """`automl resume --plan`: a campaign stopped in its leg goes on under the amended plan (here: the
    plateau rule, which ends the resumed leg), recorded as an event; an amendment that would change
    the stopped trial's training, or the stages, is refused and writes nothing."""
    from starter_kit_schedule.amend import amend_plan
    from starter_kit_schedule.campaign_setup import CampaignError

    leg = Leg(lr_multiplier=0.5, steps=8192)

    def amend(store):
        for bad, expect in ((_retraining_plan(1, (leg.model_copy(update={"lr_multiplier": 0.25}),)), "has run that leg"),
                            (_retraining_plan(1, (leg,), num_envs=8), "stages.1.num_envs changes how stage 'bumps'"),
                            (load_plan("quick"), "its stages are"),
                            (_retraining_plan(1, (leg,)).model_copy(update={"ppo": {**load_plan("smoke").ppo,
                                                                                    "num_learning_epochs": 2}}),
                             r"changes the training of trial \d+ \(stage bumps")):
            with pytest.raises(CampaignError, match=expect):
                amend_plan(store, "amend", bad, "bad.yaml")
        with store.session() as s:
            assert plan_from_json(repo.campaign(s, "amend").plan).stages[1].plateau_patience == 0
        assert amend_plan(store, "amend", _retraining_plan(1, (leg,), plateau_patience=1), "new.yaml") == [
            "stages.1.plateau_patience"]
        assert amend_plan(store, "amend", _retraining_plan(1, (leg,), plateau_patience=1, trial_stop_steps=10**6),
                          "newer.yaml") == ["stages.1.trial_stop_steps"]  # how long a trial runs, not how it trains
        ends_later = leg.model_copy(update={"stop_steps": 10**6})  # when the leg that ran ends, not how it trains
        assert amend_plan(store, "amend", _retraining_plan(1, (ends_later,), plateau_patience=1, trial_stop_steps=10**6),
                          "newest.yaml") == ["stages.1.legs.0.stop_steps"]

    store = _stop_in_the_leg_then_resume(tmp_path, monkeypatch, "amend", 8192, lambda t: (t.iteration or 0) > 4, amend)
    with store.session() as s:
        st = repo.campaign(s, "amend").stages[1]
        (lost,) = [t for t in st.trials if t.kind == "lost"]
        (again,) = [t for t in st.trials if t.kind == "retrain"]
        assert again.run_dir == lost.run_dir and again.status == TrialStatus.COMPLETED  # went on, then plateaued
        assert again.iteration < 8192 // (16 * 8)
        kinds = [e.kind for e in repo.events(s, "amend")]
        assert kinds.count("plan_amended") == 3 and "plateaued" in kinds[kinds.index("plan_amended"):]


def test_a_leg_queued_but_never_started_when_the_stop_came_may_still_be_amended(tmp_path):
    """A stop between queuing a leg's trial and starting its worker (course-9's leg 1): that leg has not
    run, so an amendment may change it, and the resume runs it under the amended plan; a leg that has
    run stays as it was."""
    import signal as sig

    from starter_kit_schedule.amend import amend_plan
    from starter_kit_schedule.campaign_setup import CampaignError
    from starter_kit_schedule.scheduler import CampaignInterrupted

    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, _retraining_plan(2, (Leg(steps=512), Leg(steps=512))), "full", 0.2, "queued",
                    tmp_path / "runs")

    def leg_1_queued():
        with store.session() as s:
            return sig.SIGTERM if any(t.params.get("leg") == 1 for st in repo.campaign(s, "queued").stages
                                      for t in st.trials) else None

    with pytest.raises(CampaignInterrupted):
        Scheduler(store, "queued", stop=leg_1_queued).run()
    with store.session() as s:
        (queued,) = [t for t in repo.campaign(s, "queued").stages[1].trials if t.params.get("leg") == 1]
        assert queued.status == TrialStatus.QUEUED and queued.started_at is None
    changed = _retraining_plan(2, (Leg(steps=512), Leg(steps=512, reward="course_nav_v1")))
    with pytest.raises(CampaignError, match="has run that leg"):
        amend_plan(store, "queued", _retraining_plan(2, (Leg(steps=256), Leg(steps=512))), "bad.yaml")
    assert amend_plan(store, "queued", changed, "new.yaml") == ["stages.1.legs.1.reward"]
    Scheduler(store, "queued").recover()
    assert Scheduler(store, "queued").run() == "stopped"
    with store.session() as s:
        legs = [(t.params["leg"], t.kind, t.reward_variant) for t in repo.campaign(s, "queued").stages[1].trials
                if "leg" in t.params]
    stage_reward = _retraining_plan(2).stages[1].reward
    assert legs == [(0, "retrain", stage_reward), (1, "lost", stage_reward), (1, "retrain", "course_nav_v1")]


def _smoke_campaign_in(tmp_path, monkeypatch, name: str) -> tuple[str, Store]:
    """A smoke-plan campaign created (not run) in tmp_path: its database URL and store."""
    monkeypatch.chdir(tmp_path)
    db = f"sqlite:///{tmp_path / 'automl.db'}"
    store = Store(db)
    create_campaign(store, load_plan("smoke"), "full", 0.2, name, tmp_path / "runs")
    return db, store


def test_resume_with_a_plan_of_other_stages_exits_2_and_keeps_the_stored_plan(tmp_path, monkeypatch):
    db, store = _smoke_campaign_in(tmp_path, monkeypatch, "keep")
    with store.session() as s:
        before = repo.campaign(s, "keep").plan
    res = CliRunner().invoke(app, ["resume", "keep", "--db", db, "--plan", "quick"])
    assert res.exit_code == 2 and "--plan quick: its stages are" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    with store.session() as s:
        assert repo.campaign(s, "keep").plan == before and "plan_amended" not in [e.kind for e in repo.events(s, "keep")]


def test_resume_check_prints_what_an_amendment_changes_and_writes_and_runs_nothing(tmp_path, monkeypatch):
    from starter_kit_schedule.plan import PLANS_DIR

    db, store = _smoke_campaign_in(tmp_path, monkeypatch, "check")
    amended = tmp_path / "smoke_amended.yaml"
    amended.write_text((PLANS_DIR / "smoke.yaml").read_text().replace("eval_episodes: 8", "eval_episodes: 9", 1))
    with store.session() as s:
        before, events = repo.campaign(s, "check").plan, len(repo.events(s, "check"))
    res = CliRunner().invoke(app, ["resume", "check", "--db", db, "--plan", str(amended), "--check"])
    assert res.exit_code == 0, res.output
    assert f"--plan {amended} would amend campaign check: stages.0.eval_episodes" in " ".join(res.stdout.split())
    with store.session() as s:
        camp = repo.campaign(s, "check")
        assert camp.plan == before and len(repo.events(s, "check")) == events and all(not st.trials for st in camp.stages)
    res = CliRunner().invoke(app, ["resume", "check", "--db", db, "--plan", "quick", "--check"])  # refused
    assert res.exit_code == 2 and "--plan quick: its stages are" in res.stderr
    res = CliRunner().invoke(app, ["resume", "check", "--db", db, "--check"])
    assert res.exit_code == 2 and res.stderr.strip() == "error: --check checks an amended plan: give it with --plan"


def test_an_amendment_names_only_what_it_changes_in_a_plan_stored_before_a_key_existed(tmp_path):
    """A plan stored by an older version lacks keys added since (their defaults): amending it with
    the same plan plus one change names that change alone."""
    from starter_kit_schedule.amend import amend_plan

    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    plan = load_plan("smoke")
    create_campaign(store, plan, "full", 0.2, "old", tmp_path / "runs")
    with store.session() as s:
        camp = repo.campaign(s, "old")
        camp.plan = {**camp.plan, "stages": [{k: v for k, v in st.items() if k != "plateau_patience"}
                                             for st in camp.plan["stages"]]}
    assert amend_plan(store, "old", plan, "same.yaml") == []
    new = plan.model_copy(update={"stages": (plan.stages[0], plan.stages[1].model_copy(update={"plateau_patience": 3}))})
    assert amend_plan(store, "old", new, "new.yaml") == ["stages.1.plateau_patience"]
    with store.session() as s:
        assert plan_from_json(repo.campaign(s, "old").plan).stages[1].plateau_patience == 3


def test_a_started_stage_without_legs_may_be_given_its_first_leg(tmp_path):
    """judge-scratch-1's trial had run when its misses showed what a leg should train on: the stage had no
    legs, and adding one was refused as a leg it had run ("leg ?")."""
    from datetime import datetime, timezone

    from starter_kit_schedule.amend import amend_plan
    from starter_kit_schedule.db.models import Trial

    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    plan = _retraining_plan(1)
    create_campaign(store, plan, "full", 0.2, "first", tmp_path / "runs")
    with store.session() as s:
        bumps = repo.campaign(s, "first").stages[1]
        bumps.status = "running"
        s.add(Trial(stage_id=bumps.id, kind="search", params={}, reward_variant="course_s1_v1", seed=1, steps=1024,
                    status="completed", started_at=datetime.now(timezone.utc), iteration=8, score=0.0))
        camp = repo.campaign(s, "first")
        camp.plan = {**camp.plan, "execution": {**camp.plan["execution"], "archive_to": "archives/first"}}
    leg = Leg(steps=512, train_overrides={"termination": {"episode_seconds": 2.0}})
    changes = amend_plan(store, "first", _retraining_plan(1, (leg,)), "new.yaml")
    assert changes == ["stages.1.legs.0"]  # the archive kept by `--archive-to` stays: a plan file does not name one
    with store.session() as s:
        stored = plan_from_json(repo.campaign(s, "first").plan)
        assert stored.stages[1].legs == (leg,) and stored.execution.archive_to == "archives/first"


def test_a_full_campaign_can_start_the_curriculum_at_a_later_stage(tmp_path):
    """`--mode full --stage X` runs X and every stage after it (the earlier ones are skipped), and a
    stage that warm-starts needs a champion to stand in for the skipped one's."""
    from starter_kit_schedule.campaign_setup import CampaignError, stages_to_run

    plan = load_plan("default")
    names = [s.name for s in plan.stages]
    assert stages_to_run(plan, "full", names[2]) == names[2:]
    assert stages_to_run(plan, "full", None) == names
    assert stages_to_run(plan, "stage", names[2]) == [names[2]]
    smoke = load_plan("smoke")
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    with pytest.raises(CampaignError, match="has none: give --warm-from"):
        create_campaign(store, smoke, "full", 0.1, "later", tmp_path / "runs", "bumps")
    first = smoke.stages[0].model_copy(update={"warm_start": None})
    second = smoke.stages[1].model_copy(update={"warm_start": None})
    create_campaign(store, smoke.model_copy(update={"stages": (first, second)}), "full", 0.1, "later", tmp_path / "runs",
                    "bumps")
    with store.session() as s:
        assert [(st.name, st.status) for st in repo.campaign(s, "later").stages] == [("flat", "skipped"),
                                                                                      ("bumps", "pending")]


def test_resume_rejudge_reevaluates_a_running_stages_candidates_and_keeps_the_old_results(tmp_path, monkeypatch):
    """`automl resume --rejudge STAGE` (after a fix to an env or a scorer): the stage's re-evaluations
    are kept as old_reeval, and its next champion choice re-evaluates every candidate again."""
    from starter_kit_schedule.cli.campaign import _rejudged_stages

    def rejudge(store):
        with store.session() as s:
            before = {e.id: (e.checkpoint_id, e.score) for t in repo.campaign(s, "rejudge").stages[1].trials
                      for c in t.checkpoints for e in c.evaluations if e.kind == "reeval"}
        assert before  # the stage chose its champion once before the leg began
        ((stage_id, name),) = _rejudged_stages(store, "rejudge", ["bumps"])
        with store.session() as s:
            assert repo.supersede_judgements(s, stage_id) == len(before)
        rejudge.before = before

    store = _stop_in_the_leg_then_resume(tmp_path, monkeypatch, "rejudge", 2048, lambda t: (t.iteration or 0) > 0,
                                         rejudge)
    with store.session() as s:
        evals = [e for t in repo.campaign(s, "rejudge").stages[1].trials for c in t.checkpoints for e in c.evaluations]
        old = {e.id: (e.checkpoint_id, e.score) for e in evals if e.kind == "old_reeval"}
        assert old == rejudge.before  # kept as they were
        again = {e.checkpoint_id for e in evals if e.kind == "reeval" and e.id > max(old)}
        assert {ck for ck, _ in old.values()} <= again  # every candidate judged once more


def test_resume_rejudge_of_an_unknown_or_ended_stage_exits_2_and_writes_nothing(tmp_path, monkeypatch):
    db, store = _smoke_campaign_in(tmp_path, monkeypatch, "judged")
    with store.session() as s:
        repo.campaign(s, "judged").stages[0].status = "promoted"
        events = len(repo.events(s, "judged"))
    for name, expect in (("stairs", "not a stage of campaign judged; its stages: flat, bumps"),
                         ("flat", "the stage has ended (promoted)")):
        res = CliRunner().invoke(app, ["resume", "judged", "--db", db, "--rejudge", name])
        assert res.exit_code == 2 and expect in res.stderr, res.output
        assert len(res.stderr.strip().splitlines()) == 1
    with store.session() as s:
        assert repo.campaign(s, "judged").status == "running" and len(repo.events(s, "judged")) == events
