"""The campaign records' state machines: each one's states and the moves it makes, in one place.

The values are what the database stores (migration 0003 renamed the trials' old "complete"). The
models check every assignment against MOVES (`db/models.py`), so a move no code path should make
fails where it is written instead of surfacing later as a stage that never ends.
"""

from __future__ import annotations

from enum import StrEnum


class StateError(ValueError):
    """A state a machine does not have, or a move it does not make."""


class CampaignStatus(StrEnum):
    RUNNING = "running"
    COMPLETED = "completed"  # every stage it ran handed on a champion (promoted, or advanced below its bar)
    STOPPED = "stopped"  # a stage ended without a champion (the stages after it need one)
    INTERRUPTED = "interrupted"  # Ctrl-C / SIGTERM: its running trial was ended and re-queued; resume goes on


class StageStatus(StrEnum):
    PENDING = "pending"
    RUNNING = "running"
    PROMOTED = "promoted"
    STOPPED = "stopped"
    # ended below its bar with patience or budget used up, its best handed to the next stage
    # (promotion.on_miss: advance): the curriculum goes on, the miss stays on the record
    ADVANCED = "advanced"
    SKIPPED = "skipped"  # not one of the campaign's stages (--mode stage runs one)


class TrialStatus(StrEnum):
    QUEUED = "queued"
    RUNNING = "running"
    COMPLETED = "completed"
    PRUNED = "pruned"
    FAILED = "failed"


class TrialKind(StrEnum):
    SEARCH = "search"  # parameters asked of Optuna
    RETRAIN = "retrain"  # the champion trained on with more steps
    EXTERNAL = "external"  # a checkpoint from outside the campaign (--warm-from, a plan's or a pinned file)
    LOST = "lost"  # its process was killed: it says nothing about its parameters and is not counted
    MEMBER = "member"  # one generation of one member of a population (population-based training)


TERMINAL = frozenset({TrialStatus.COMPLETED, TrialStatus.PRUNED, TrialStatus.FAILED})
STAGE_ENDED = frozenset({StageStatus.PROMOTED, StageStatus.STOPPED, StageStatus.ADVANCED})
HANDS_ON = frozenset({StageStatus.PROMOTED, StageStatus.ADVANCED})  # the next stage goes on from its champion

_C, _S, _T, _K = CampaignStatus, StageStatus, TrialStatus, TrialKind
# state → the states it may move to; a new row may start in any state
MOVES: dict[type[StrEnum], dict[StrEnum, frozenset[StrEnum]]] = {
    CampaignStatus: {
        _C.RUNNING: frozenset({_C.RUNNING, _C.COMPLETED, _C.STOPPED, _C.INTERRUPTED}),  # each run() marks it running again
        _C.COMPLETED: frozenset({_C.RUNNING}),  # resumed
        _C.STOPPED: frozenset({_C.RUNNING}),
        _C.INTERRUPTED: frozenset({_C.RUNNING}),
    },
    StageStatus: {
        # `automl promote` pins a champion in any state
        _S.PENDING: frozenset({_S.RUNNING, _S.PROMOTED}),
        _S.RUNNING: frozenset({_S.RUNNING, _S.PROMOTED, _S.STOPPED, _S.ADVANCED}),  # a resumed stage starts again
        _S.PROMOTED: frozenset({_S.PROMOTED}),
        _S.STOPPED: frozenset({_S.PROMOTED}),
        _S.ADVANCED: frozenset({_S.PROMOTED}),
        _S.SKIPPED: frozenset({_S.PROMOTED}),
    },
    TrialStatus: {
        _T.QUEUED: frozenset({_T.RUNNING, _T.FAILED}),  # failed: re-queued by a resume before it started
        _T.RUNNING: frozenset({_T.RUNNING, *TERMINAL}),  # the scheduler and the worker both mark it running
        # terminal: parameters run again are a new row; failed: its files never reached the orchestrator
        # (its node was lost after its worker ended), so nothing of it can be used
        _T.COMPLETED: frozenset({_T.FAILED}), _T.PRUNED: frozenset({_T.FAILED}), _T.FAILED: frozenset(),
    },
    TrialKind: {
        _K.SEARCH: frozenset({_K.LOST}),
        _K.RETRAIN: frozenset({_K.LOST}),
        _K.MEMBER: frozenset({_K.LOST}),
        _K.EXTERNAL: frozenset(),
        _K.LOST: frozenset(),
    },
}


def state(machine: type[StrEnum], value: str) -> StrEnum:
    """`value` as a state of `machine`; StateError names the known ones."""
    try:
        return machine(value)
    except ValueError:
        raise StateError(f"{value!r} is no {machine.__name__}; known: {', '.join(machine)}") from None


def move(machine: type[StrEnum], old: str | None, new: str) -> StrEnum:
    """The new state, checked: StateError unless `machine` moves from `old` to `new` (old None: a new row)."""
    new = state(machine, new)
    if old is not None and new not in MOVES[machine][state(machine, old)]:
        raise StateError(f"{machine.__name__} cannot move from {old!s} to {new!s}")
    return new
