"""The state machines of the campaign records: every move the code makes is allowed, others raise,
the rows check each assignment, and migration 0003 renames the trials' old "complete"."""

import sqlite3

import pytest
from alembic import command
from alembic.config import Config

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import Trial
from starter_kit_schedule.db.store import MIGRATIONS, Store
from starter_kit_schedule.plan import load_plan
from starter_kit_schedule.campaign_setup import create_campaign
from starter_kit_schedule.states import (MOVES, CampaignStatus, StageStatus, StateError, TrialKind, TrialStatus,
                                         move)

C, S, T, K = CampaignStatus, StageStatus, TrialStatus, TrialKind

# (machine, from, to, where the code makes the move)
MADE = [
    (C, C.RUNNING, C.RUNNING, "Scheduler.run: a new campaign starts"),
    (C, C.RUNNING, C.COMPLETED, "Scheduler.run: every stage promoted or advanced"),
    (C, C.RUNNING, C.STOPPED, "Scheduler.run: a stage ended otherwise"),
    (C, C.STOPPED, C.RUNNING, "Scheduler.run: `automl resume` of a stopped campaign"),
    (C, C.COMPLETED, C.RUNNING, "Scheduler.run: `automl resume` of a completed campaign"),
    (C, C.RUNNING, C.INTERRUPTED, "Scheduler.run: Ctrl-C / SIGTERM (CampaignInterrupted)"),
    (C, C.INTERRUPTED, C.RUNNING, "Scheduler.run: `automl resume` of an interrupted campaign"),
    (S, S.PENDING, S.RUNNING, "Scheduler.run_stage"),
    (S, S.RUNNING, S.RUNNING, "Scheduler.run_stage: a resumed stage"),
    (S, S.RUNNING, S.PROMOTED, "Scheduler._end_stage"),
    (S, S.RUNNING, S.STOPPED, "Scheduler._end_stage: failures, a decision to stop"),
    (S, S.RUNNING, S.ADVANCED, "Scheduler._end_stage: below the bar, promotion.on_miss advance"),
    *((S, s, S.PROMOTED, "manual.pin_champion") for s in StageStatus),
    (T, T.QUEUED, T.RUNNING, "Scheduler._run_trial, worker.run_trial"),
    (T, T.RUNNING, T.RUNNING, "worker.run_trial after Scheduler._run_trial (or the other way round)"),
    (T, T.RUNNING, T.COMPLETED, "worker._finish"),
    (T, T.RUNNING, T.PRUNED, "worker._finish: stop requested"),
    (T, T.RUNNING, T.FAILED, "worker (diverged, an error), Scheduler (hung, exited, killed: _requeue)"),
    (T, T.QUEUED, T.FAILED, "Scheduler.recover: re-queued before its worker started"),
    (K, K.SEARCH, K.LOST, "Scheduler._requeue"),
    (K, K.RETRAIN, K.LOST, "Scheduler._requeue"),
]


def test_the_values_are_what_the_database_stores():
    """Changing one needs a migration (0003 renamed 'complete'); a new one fits the VARCHAR(16) columns,
    which have no CHECK constraint, without one (`member`, population-based training)."""
    assert [s.value for s in C] == ["running", "completed", "stopped", "interrupted"]
    assert [s.value for s in S] == ["pending", "running", "promoted", "stopped", "advanced", "skipped"]
    assert [s.value for s in T] == ["queued", "running", "completed", "pruned", "failed"]
    assert [s.value for s in K] == ["search", "retrain", "external", "lost", "member"]
    assert max(len(s.value) for machine in (C, S, T, K) for s in machine) <= 16


def test_every_state_has_its_moves_listed():
    for machine, moves in MOVES.items():
        assert set(moves) == set(machine), machine
        assert all(to <= set(machine) for to in moves.values()), machine


@pytest.mark.parametrize("machine,old,new,where", MADE, ids=[f"{m.__name__}:{a}->{b}" for m, a, b, _ in MADE])
def test_every_move_the_code_makes_is_allowed(machine, old, new, where):
    assert move(machine, old, new) is new
    assert move(machine, str(old), str(new)) is new  # as read from and written to the database


@pytest.mark.parametrize("machine,old,new", [
    (C, C.COMPLETED, C.STOPPED), (C, C.INTERRUPTED, C.COMPLETED), (S, S.PENDING, S.STOPPED), (S, S.PROMOTED, S.RUNNING), (S, S.SKIPPED, S.RUNNING),
    (S, S.ADVANCED, S.RUNNING), (S, S.PENDING, S.ADVANCED),
    (T, T.COMPLETED, T.RUNNING), (T, T.FAILED, T.QUEUED), (T, T.QUEUED, T.COMPLETED), (K, K.EXTERNAL, K.LOST),
    (K, K.LOST, K.SEARCH)])
def test_a_move_no_code_makes_raises(machine, old, new):
    with pytest.raises(StateError, match=f"cannot move from {old} to {new}"):
        move(machine, old, new)


def test_a_value_of_no_state_raises_naming_the_known_ones():
    with pytest.raises(StateError, match="'complete' is no TrialStatus; known: queued, running, completed"):
        move(T, None, "complete")
    assert move(T, None, "failed") is T.FAILED  # a new row may start in any state


def _campaign(tmp_path):
    url = f"sqlite:///{tmp_path / 'db.sqlite'}"
    store = Store(url)
    create_campaign(store, load_plan("smoke"), "stage", 0.1, "c", tmp_path / "runs")
    with store.session() as s:
        flat, bumps = repo.campaign(s, "c").stages
        assert (flat.status, bumps.status) == (S.PENDING, S.SKIPPED)
        s.add(Trial(stage_id=flat.id, kind="search", params={}, reward_variant="flat_nav_v3", seed=1, steps=1,
                    status=T.COMPLETED))
    return url, store


def test_rows_check_every_assignment_and_read_back_as_states(tmp_path):
    _, store = _campaign(tmp_path)
    with store.session() as s:
        (t,) = repo.campaign(s, "c").stages[0].trials
        assert t.status is T.COMPLETED and t.kind is K.SEARCH
        with pytest.raises(StateError, match="cannot move from completed to running"):
            t.status = "running"
        with pytest.raises(StateError, match="'lots' is no TrialKind"):
            t.kind = "lots"
        with pytest.raises(StateError, match="StageStatus cannot move from skipped to running"):
            repo.campaign(s, "c").stages[1].status = S.RUNNING


def _campaign_at(tmp_path, revision: str) -> str:
    """_campaign's database, downgraded to an older schema revision (as an older version wrote it)."""
    url, store = _campaign(tmp_path)
    store.dispose()
    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS))
    cfg.set_main_option("sqlalchemy.url", url)
    command.downgrade(cfg, revision)
    return url


def test_migration_0003_renames_complete_both_ways(tmp_path):
    url = _campaign_at(tmp_path, "0002")
    raw = lambda: sqlite3.connect(tmp_path / "db.sqlite").execute("SELECT status FROM trials").fetchall()  # noqa: E731
    assert raw() == [("complete",)]  # as a database written before 0003 holds it
    store = Store(url)  # a writing store upgrades it
    assert raw() == [("completed",)]
    with store.session() as s:
        assert repo.campaign(s, "c").stages[0].trials[0].status is T.COMPLETED
    store.dispose()


def test_db_upgrade_brings_an_older_database_to_this_code_and_status_reads_it(tmp_path):
    from typer.testing import CliRunner

    from starter_kit_schedule.cli import app

    url = _campaign_at(tmp_path, "0002")
    runner = CliRunner()
    res = runner.invoke(app, ["status", "c", "--db", url])
    assert res.exit_code == 2 and "automl db upgrade" in res.stderr  # a read-only command does not migrate
    res = runner.invoke(app, ["db", "upgrade", "--db", url])
    assert res.exit_code == 0 and "0002 → 0003" in res.output, res.output
    assert runner.invoke(app, ["status", "c", "--db", url]).exit_code == 0
    assert "already at schema revision 0003" in runner.invoke(app, ["db", "upgrade", "--db", url]).output
