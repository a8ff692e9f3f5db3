"""The campaign database schema: SQLAlchemy 2.0 typed models (our own file; Optuna keeps its own).

campaigns 1—n stages 1—n trials 1—n checkpoints 1—n evaluations; events log what happened.
Statuses and trial kinds are the enums of `states`, and every assignment is a checked move.
"""

from __future__ import annotations

from datetime import datetime, timezone
from enum import StrEnum

from sqlalchemy import JSON, Boolean, DateTime, Enum, Float, ForeignKey, Integer, String, Text, UniqueConstraint
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column, relationship, validates

from starter_kit_schedule.states import CampaignStatus, StageStatus, TrialKind, TrialStatus, move


def utcnow() -> datetime:
    return datetime.now(timezone.utc)


def _states(machine: type[StrEnum]) -> Enum:
    """A state column: VARCHAR(16) as migration 0001 made it (no CHECK constraint), read back as the enum."""
    return Enum(machine, native_enum=False, create_constraint=False, length=16, validate_strings=True,
                values_callable=lambda states: [s.value for s in states])


def _checked(machine: type[StrEnum], row, key: str, value: str) -> StrEnum:
    # the state the row holds now (none yet for a new row, or an expired attribute: not checked)
    return move(machine, row.__dict__.get(key), value)


class Base(DeclarativeBase):
    pass


class Campaign(Base):
    __tablename__ = "campaigns"

    id: Mapped[str] = mapped_column(String(64), primary_key=True)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow, onupdate=utcnow)
    status: Mapped[CampaignStatus] = mapped_column(_states(CampaignStatus), default=CampaignStatus.RUNNING)
    mode: Mapped[str] = mapped_column(String(16))  # stage | full | hp-search
    target_stage: Mapped[str | None] = mapped_column(String(64))
    plan: Mapped[dict] = mapped_column(JSON)  # the resolved plan snapshot: resume reads this
    seed: Mapped[int] = mapped_column(Integer)
    budget_s: Mapped[float] = mapped_column(Float)
    spent_s: Mapped[float] = mapped_column(Float, default=0.0)  # the clock, survives resume
    # when the clock last ran up to (wall clock): recover() charges a killed trial's later heartbeats
    clock_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    run_root: Mapped[str] = mapped_column(Text)
    message: Mapped[str | None] = mapped_column(Text)

    stages: Mapped[list["Stage"]] = relationship(back_populates="campaign", order_by="Stage.index")

    @validates("status")
    def _move(self, key: str, value: str) -> CampaignStatus:
        return _checked(CampaignStatus, self, key, value)


class Stage(Base):
    __tablename__ = "stages"
    __table_args__ = (UniqueConstraint("campaign_id", "name"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    campaign_id: Mapped[str] = mapped_column(ForeignKey("campaigns.id"))
    index: Mapped[int] = mapped_column(Integer)
    name: Mapped[str] = mapped_column(String(64))
    env_id: Mapped[str] = mapped_column(String(64))
    status: Mapped[StageStatus] = mapped_column(_states(StageStatus), default=StageStatus.PENDING)
    budget_s: Mapped[float] = mapped_column(Float, default=0.0)
    spent_s: Mapped[float] = mapped_column(Float, default=0.0)
    rounds: Mapped[int] = mapped_column(Integer, default=0)  # retrain-the-best rounds used
    champion_checkpoint_id: Mapped[int | None] = mapped_column(ForeignKey("checkpoints.id", use_alter=True))
    decision: Mapped[str | None] = mapped_column(Text)
    started_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    finished_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))

    campaign: Mapped[Campaign] = relationship(back_populates="stages")
    trials: Mapped[list["Trial"]] = relationship(back_populates="stage", order_by="Trial.id")

    @validates("status")
    def _move(self, key: str, value: str) -> StageStatus:
        return _checked(StageStatus, self, key, value)


class Trial(Base):
    __tablename__ = "trials"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    stage_id: Mapped[int] = mapped_column(ForeignKey("stages.id"))
    optuna_number: Mapped[int | None] = mapped_column(Integer)
    kind: Mapped[TrialKind] = mapped_column(_states(TrialKind), default=TrialKind.SEARCH)
    params: Mapped[dict] = mapped_column(JSON, default=dict)
    reward_variant: Mapped[str] = mapped_column(String(128))
    reward_id: Mapped[str | None] = mapped_column(String(160))
    seed: Mapped[int] = mapped_column(Integer)
    steps: Mapped[int] = mapped_column(Integer)  # env steps asked for
    status: Mapped[TrialStatus] = mapped_column(_states(TrialStatus), default=TrialStatus.QUEUED)
    pid: Mapped[int | None] = mapped_column(Integer)
    heartbeat_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    iteration: Mapped[int] = mapped_column(Integer, default=0)  # progress, with each heartbeat
    stop_requested: Mapped[bool] = mapped_column(Boolean, default=False)
    run_dir: Mapped[str | None] = mapped_column(Text)
    warm_start_checkpoint_id: Mapped[int | None] = mapped_column(ForeignKey("checkpoints.id", use_alter=True))
    effective_lr: Mapped[float | None] = mapped_column(Float)  # read back from the optimizer
    deadline_s: Mapped[float | None] = mapped_column(Float)
    started_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    finished_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    wall_s: Mapped[float | None] = mapped_column(Float)
    env_steps: Mapped[int | None] = mapped_column(Integer)
    score: Mapped[float | None] = mapped_column(Float)  # final-window held-out score; None unless completed
    peak_score: Mapped[float | None] = mapped_column(Float)  # diagnostic only
    peak_then_decline: Mapped[bool] = mapped_column(Boolean, default=False)
    error: Mapped[str | None] = mapped_column(Text)

    stage: Mapped[Stage] = relationship(back_populates="trials")
    checkpoints: Mapped[list["Checkpoint"]] = relationship(back_populates="trial", foreign_keys="Checkpoint.trial_id",
                                                            order_by="Checkpoint.id")
    warm_start_checkpoint: Mapped["Checkpoint | None"] = relationship(foreign_keys=[warm_start_checkpoint_id],
                                                                      viewonly=True)

    @validates("status", "kind")
    def _move(self, key: str, value: str) -> TrialStatus | TrialKind:
        return _checked(TrialStatus if key == "status" else TrialKind, self, key, value)


class Checkpoint(Base):
    __tablename__ = "checkpoints"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    trial_id: Mapped[int] = mapped_column(ForeignKey("trials.id"))
    path: Mapped[str] = mapped_column(Text)
    iteration: Mapped[int] = mapped_column(Integer)
    env_steps: Mapped[int] = mapped_column(Integer)
    kind: Mapped[str] = mapped_column(String(16), default="periodic")  # periodic | final
    meta: Mapped[dict] = mapped_column(JSON, default=dict)
    deleted: Mapped[bool] = mapped_column(Boolean, default=False)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)

    trial: Mapped[Trial] = relationship(back_populates="checkpoints", foreign_keys=[trial_id])
    evaluations: Mapped[list["Evaluation"]] = relationship(back_populates="checkpoint", order_by="Evaluation.id")


class Evaluation(Base):
    __tablename__ = "evaluations"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    checkpoint_id: Mapped[int] = mapped_column(ForeignKey("checkpoints.id"))
    kind: Mapped[str] = mapped_column(String(16))  # intermediate | final | reeval | manual | screen
    env_id: Mapped[str] = mapped_column(String(64))
    seed: Mapped[int] = mapped_column(Integer)
    episodes: Mapped[int] = mapped_column(Integer)
    metric: Mapped[str] = mapped_column(String(32))
    score: Mapped[float] = mapped_column(Float)  # the stage's metric, in its own units
    metrics: Mapped[dict] = mapped_column(JSON)  # the whole EvalResult
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)

    checkpoint: Mapped[Checkpoint] = relationship(back_populates="evaluations")


class Event(Base):
    __tablename__ = "events"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    campaign_id: Mapped[str] = mapped_column(ForeignKey("campaigns.id"))
    at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    level: Mapped[str] = mapped_column(String(8), default="info")  # info | warning | error
    kind: Mapped[str] = mapped_column(String(32))
    message: Mapped[str] = mapped_column(Text)
    data: Mapped[dict] = mapped_column(JSON, default=dict)
