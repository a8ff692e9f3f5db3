"""Population-based training: the exploit/explore rule, and a population stage run, stopped and resumed."""

import signal

import numpy as np
import pytest

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.decisions import Member, population_next
from starter_kit_schedule.plan import Population, load_plan
from starter_kit_schedule.campaign_setup import create_campaign
from starter_kit_schedule.scheduler import CampaignInterrupted, Scheduler
from starter_kit_schedule.states import TrialStatus

LR = {"learning_rate": (1e-4, 1e-3, False)}


def test_the_bottom_goes_on_from_the_top_with_perturbed_parameters_and_the_rest_from_their_own():
    members = [Member(0, 5.0, {"learning_rate": 5e-4, "x": 1}, 10), Member(1, 1.0, {"learning_rate": 2e-4}, 11),
               Member(2, 3.0, {"learning_rate": 8e-4}, 12), Member(3, 4.0, {"learning_rate": 9e-4}, 13)]
    nxt = population_next(members, 0.25, (0.5, 2.0), LR, np.random.default_rng(1))
    assert [(n.member, n.checkpoint_id, n.exploited_from) for n in nxt] == [(0, 10, None), (1, 10, 0), (2, 12, None),
                                                                            (3, 13, None)]
    assert nxt[1].params["learning_rate"] in (2.5e-4, 1e-3) and nxt[1].params["x"] == 1  # 5e-4 × 0.5 or × 2
    assert nxt[2].params == {"learning_rate": 8e-4}
    high = population_next([Member(0, 2.0, {"learning_rate": 9e-4}, 1), Member(1, 0.0, {}, 2)], 0.5, (2.0,), LR,
                           np.random.default_rng(0))
    assert high[1].params["learning_rate"] == 1e-3  # kept inside the searched range


def test_members_without_a_checkpoint_are_exploited_and_an_all_failed_generation_has_no_successor():
    members = [Member(0, None, {}, None), Member(1, 2.0, {}, 5), Member(2, None, {}, None), Member(3, 1.0, {}, 7)]
    nxt = population_next(members, 0.25, (1.0,), {}, np.random.default_rng(0))
    assert [(n.member, n.checkpoint_id, n.exploited_from) for n in nxt] == [(0, 5, 1), (1, 5, None), (2, 5, 1),
                                                                            (3, 7, None)]
    assert population_next([Member(0, None, {}, None), Member(1, 3.0, {}, None)], 0.5, (1.0,), {},
                           np.random.default_rng(0)) is None


def _population_plan(**pop):
    plan = load_plan("smoke")
    flat = plan.stages[0].model_copy(update={"population": Population(size=3, generations=2, steps_per_generation=512,
                                                                      exploit_fraction=0.34, **pop), "top_k": 2})
    return plan.model_copy(update={"stages": (flat,)})


def _members(s, name):
    st = repo.campaign(s, name).stages[0]
    return st, sorted((t for t in st.trials if t.kind == "member"), key=lambda t: (t.params["generation"],
                                                                                   t.params["member"]))


def test_a_population_stage_records_every_members_lineage_and_promotes_from_it(tmp_path):
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, _population_plan(), "stage", 0.2, "pbt", tmp_path / "runs")
    assert Scheduler(store, "pbt").run() == "completed"
    with store.session() as s:
        st, members = _members(s, "pbt")
        assert [(t.params["generation"], t.params["member"]) for t in members] == [(g, m) for g in (0, 1) for m in range(3)]
        assert all(t.status == TrialStatus.COMPLETED and t.score is not None for t in members)
        first, second = members[:3], members[3:]
        worst = min(first, key=lambda t: t.score)
        for t in second:  # each goes on from a generation-0 checkpoint: its own, or the donor's
            parent = repo.checkpoint(s, t.warm_start_checkpoint_id).trial
            donor = t.params["exploited_from"]
            assert parent.params["member"] == (t.params["member"] if donor is None else donor)
            assert parent.params["generation"] == 0 and parent.kind == "member"
            if donor is None:  # at the LR its own last checkpoint was saved with (the schedule moves it)
                saved = repo.checkpoint(s, t.warm_start_checkpoint_id).meta["learning_rate"]
                assert t.params["learning_rate"] == pytest.approx(saved) == pytest.approx(t.effective_lr)
        (exploited,) = [t for t in second if t.params["exploited_from"] is not None]  # 0.34 of 3: one
        score = {t.params["member"]: t.score for t in first}
        assert score[exploited.params["member"]] == worst.score  # the worst (ties: one of them)
        assert score[exploited.params["exploited_from"]] == max(score.values())  # from the best
        assert st.status == "promoted" and repo.checkpoint(s, st.champion_checkpoint_id).trial.kind == "member"
        assert any("generation 1; exploited" in e.message for e in repo.events(s, "pbt") if e.kind == "population")


def test_a_population_stopped_mid_generation_resumes_where_it_was(tmp_path, monkeypatch):
    from starter_kit_schedule import scheduler

    # a member of 512 steps can end within one of the scheduler's 1 s looks at it on a quick machine:
    # look often, so that the stop is seen while one runs
    monkeypatch.setattr(scheduler, "POLL_S", 0.05)
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, _population_plan(), "stage", 0.2, "pbt2", tmp_path / "runs")

    def stop_in_generation_1():
        with store.session() as s:
            _, members = _members(s, "pbt2")
            # launched: its worker is starting or training
            busy = [t for t in members if t.params["generation"] == 1 and t.status == TrialStatus.RUNNING]
            return signal.SIGTERM if busy else None

    with pytest.raises(CampaignInterrupted):
        Scheduler(store, "pbt2", stop=stop_in_generation_1).run()
    with store.session() as s:
        st = repo.campaign(s, "pbt2").stages[0]
        lost = [t for t in st.trials if t.kind == "lost"]
        assert len(lost) == 1 and lost[0].params["generation"] == 1
        lost_member, lost_from = lost[0].params["member"], lost[0].warm_start_checkpoint_id
    assert Scheduler(store, "pbt2").run() == "completed"
    with store.session() as s:
        st, members = _members(s, "pbt2")
        assert [(t.params["generation"], t.params["member"]) for t in members] == [(g, m) for g in (0, 1) for m in range(3)]
        again = next(t for t in members if t.params["generation"] == 1 and t.params["member"] == lost_member)
        assert again.warm_start_checkpoint_id == lost_from and again.status == TrialStatus.COMPLETED
