"""Event logs, the scorers' input: what happened to a dog and when, checked before anything is scored.

An event is an `Event` or a plain `(t, kind)` pair; `t` is finite seconds since the dog's start.
Each scorer names the kinds it scores and the non-scoring kinds the envs also log (ignored); any
other kind is refused, so a typo ("Centre", "smily_1") is an error instead of 0 points.
"""

from __future__ import annotations

from typing import Iterable

from pydantic import Field, ValidationError

from starter_kit.validation import Frozen, first_error

VOIDING = ("fell", "out_of_bounds")  # a fall or going out of bounds voids points (spec §4, §5)


class Event(Frozen):
    """Something that happened to a dog: a zone entry (e.g. "centre", "smiley_2"), a celebration,
    a ball touch, "fell" or "out_of_bounds"."""

    t: float = Field(ge=0, allow_inf_nan=False, description="seconds since the dog's start")
    kind: str


class EventLogError(ValueError):
    """An event log a scorer cannot score: the message names the event and what was expected."""


def as_events(events: Iterable, scored: frozenset[str], logged: frozenset[str] = frozenset()) -> tuple[Event, ...]:
    """The log as Events sorted by time, without the non-scoring `logged` kinds.

    Takes any iterable once (a generator too), of Events or (t, kind) pairs; refuses anything else,
    a non-finite or negative time, and a kind that is neither scored nor logged."""
    if isinstance(events, (str, bytes, dict)) or not isinstance(events, Iterable):
        raise EventLogError(f"an event log is a sequence of Event or (t, kind) pairs, got {type(events).__name__}")
    out = []
    for i, e in enumerate(events):
        if not isinstance(e, Event):
            if not (isinstance(e, (tuple, list)) and len(e) == 2):
                raise EventLogError(f"event {i}: expected an Event or a (t, kind) pair, got {e!r}")
            try:
                e = Event(t=e[0], kind=e[1])
            except ValidationError as err:
                raise EventLogError(f"event {i} {tuple(e)!r}: {first_error(err).msg}") from None
        if e.kind not in scored and e.kind not in logged:
            raise EventLogError(f"event {i}: unknown kind {e.kind!r}; known: {', '.join(sorted(scored | logged))}")
        if e.kind in scored:
            out.append(e)
    return tuple(sorted(out, key=lambda e: e.t))


def first_times(events: Iterable[Event]) -> dict[str, float]:
    """Each kind's first time: entering twice scores once."""
    first: dict[str, float] = {}
    for e in sorted(events, key=lambda e: e.t):
        first.setdefault(e.kind, e.t)
    return first
