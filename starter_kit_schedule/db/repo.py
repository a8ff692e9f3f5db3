"""Reading and writing campaign records. Everything that builds an SQL query lives here."""

from __future__ import annotations

from datetime import datetime, timezone

from sqlalchemy import select, update
from sqlalchemy.orm import Session

from starter_kit_schedule.db.models import Campaign, Checkpoint, Evaluation, Event, Stage, Trial, utcnow
from starter_kit_schedule.states import TrialStatus


def campaign(s: Session, campaign_id: str) -> Campaign | None:
    return s.get(Campaign, campaign_id)


def campaigns(s: Session) -> list[Campaign]:
    return list(s.scalars(select(Campaign).order_by(Campaign.created_at)))


def latest_campaign(s: Session) -> Campaign | None:
    return s.scalars(select(Campaign).order_by(Campaign.created_at.desc())).first()


def stage(s: Session, campaign_id: str, name: str) -> Stage | None:
    return s.scalars(select(Stage).where(Stage.campaign_id == campaign_id, Stage.name == name)).first()


def trial(s: Session, trial_id: int) -> Trial | None:
    return s.get(Trial, trial_id)


def stage_trials(s: Session, stage_id: int) -> list[Trial]:
    return list(s.scalars(select(Trial).where(Trial.stage_id == stage_id).order_by(Trial.id)))


def running_trials(s: Session, campaign_id: str) -> list[Trial]:
    q = (select(Trial).join(Stage, Trial.stage_id == Stage.id)
         .where(Stage.campaign_id == campaign_id, Trial.status.in_((TrialStatus.RUNNING, TrialStatus.QUEUED))))
    return list(s.scalars(q))


def trial_evaluations(s: Session, trial_id: int, kinds: tuple[str, ...] = ("intermediate", "final")) -> list[Evaluation]:
    q = (select(Evaluation).join(Checkpoint, Evaluation.checkpoint_id == Checkpoint.id).where(Checkpoint.trial_id == trial_id, Evaluation.kind.in_(kinds))
         .order_by(Evaluation.id))
    return list(s.scalars(q))


def checkpoint(s: Session, checkpoint_id: int) -> Checkpoint | None:
    return s.get(Checkpoint, checkpoint_id)


def campaign_checkpoints(s: Session, campaign_id: str) -> list[Checkpoint]:
    # explicit join conditions: trials and checkpoints reference each other both ways (a trial's
    # warm-start checkpoint), so an implied join is ambiguous
    q = (select(Checkpoint).join(Trial, Checkpoint.trial_id == Trial.id).join(Stage, Trial.stage_id == Stage.id)
         .where(Stage.campaign_id == campaign_id).order_by(Checkpoint.id))
    return list(s.scalars(q))


def last_checkpoint_id(s: Session, campaign_id: str) -> int | None:
    q = (select(Checkpoint.id).join(Trial, Checkpoint.trial_id == Trial.id).join(Stage, Trial.stage_id == Stage.id)
         .where(Stage.campaign_id == campaign_id).order_by(Checkpoint.id.desc()).limit(1))
    return s.scalars(q).first()


def final_checkpoint(s: Session, trial_id: int) -> Checkpoint | None:
    q = select(Checkpoint).where(Checkpoint.trial_id == trial_id, Checkpoint.kind == "final").order_by(Checkpoint.id.desc())
    return s.scalars(q).first()


def add_event(s: Session, campaign_id: str, kind: str, message: str, level: str = "info", **data) -> Event:
    ev = Event(campaign_id=campaign_id, kind=kind, message=message, level=level, data=data)
    s.add(ev)
    return ev


def events(s: Session, campaign_id: str, level: str | None = None) -> list[Event]:
    q = select(Event).where(Event.campaign_id == campaign_id)
    if level:
        q = q.where(Event.level == level)
    return list(s.scalars(q.order_by(Event.id)))


def add_checkpoint(s: Session, trial_id: int, path: str, iteration: int, env_steps: int, kind: str,
                   meta: dict) -> Checkpoint:
    ck = Checkpoint(trial_id=trial_id, path=path, iteration=iteration, env_steps=env_steps, kind=kind, meta=meta)
    s.add(ck)
    s.flush()
    return ck


def add_evaluation(s: Session, checkpoint_id: int, kind: str, env_id: str, seed: int, episodes: int, metric: str,
                   score: float, metrics: dict) -> Evaluation:
    ev = Evaluation(checkpoint_id=checkpoint_id, kind=kind, env_id=env_id, seed=seed, episodes=episodes, metric=metric,
                    score=score, metrics=metrics)
    s.add(ev)
    s.flush()
    return ev


def heartbeat(s: Session, trial_id: int, iteration: int | None = None, env_steps: int | None = None) -> bool:
    """Record that the trial is alive (and how far it got); returns whether it was asked to stop."""
    t = s.get(Trial, trial_id)
    t.heartbeat_at = utcnow()
    if iteration is not None:
        t.iteration, t.env_steps = iteration, env_steps
    return bool(t.stop_requested)


def as_utc(at: datetime | None) -> datetime | None:
    """A stored moment as an aware UTC datetime (SQLite hands back naive ones)."""
    return at.replace(tzinfo=timezone.utc) if at is not None and at.tzinfo is None else at


def seconds_since(at: datetime | None) -> float:
    if at is None:
        return float("inf")
    return (utcnow() - as_utc(at)).total_seconds()


def charge(s: Session, campaign_id: str, stage_id: int, seconds: float, until: datetime) -> None:
    """Add `seconds` to the stage's and the campaign's clock, which now runs up to `until`. The adds
    are done in SQL, so they hold whatever the session loaded before."""
    s.execute(update(Stage).where(Stage.id == stage_id).values(spent_s=Stage.spent_s + seconds),
              execution_options={"synchronize_session": "fetch"})
    s.execute(update(Campaign).where(Campaign.id == campaign_id)
              .values(spent_s=Campaign.spent_s + seconds, clock_at=until),
              execution_options={"synchronize_session": "fetch"})


def results_for_reward(s: Session, reward_name: str) -> list[Trial]:
    """Trials that trained with a reward variant (the library links to results, never copies them)."""
    return list(s.scalars(select(Trial).where(Trial.reward_variant == reward_name).order_by(Trial.id)))


SUPERSEDED = {"reeval": "old_reeval", "screen": "old_screen"}  # a judged evaluation's kind once superseded


def judgement(evaluations: list[Evaluation]) -> Evaluation | None:
    """What a checkpoint is judged by: its latest re-evaluation, else its latest evaluation that is neither a
    screen nor superseded."""
    judged = ([e for e in evaluations if e.kind == "reeval"]
              or [e for e in evaluations if e.kind not in ("screen", *SUPERSEDED.values())])
    return judged[-1] if judged else None


def supersede_judgements(s: Session, stage_id: int) -> int:
    """Mark the stage's re-evaluations and screens superseded (kept, no longer read), so that its next
    champion choice judges every candidate again with today's evaluator (after a fix to an env or a
    scorer); returns how many were marked."""
    ids = select(Checkpoint.id).join(Trial, Checkpoint.trial_id == Trial.id).where(Trial.stage_id == stage_id)
    marked = 0
    for kind, old in SUPERSEDED.items():
        marked += s.execute(update(Evaluation).where(Evaluation.kind == kind, Evaluation.checkpoint_id.in_(ids))
                            .values(kind=old)).rowcount
    return marked
