"""The official scoring rules, as pure functions over per-dog event logs.

Spec notes that hold for every scorer here:
- Inside a zone, a circle or the disc means strictly inside (distance < radius; a point on the line
  is out), as the observation's reached flag ("distance < 0.3 m") reads it. So leaving the 12.5 m
  disc is distance >= 12.5.
- A fall or out-of-bounds at any moment of the episode voids: the dog (stage 1), or the section the
  dog is in (stage 2).
- Event logs are checked before scoring (`events.as_events`): finite times, known kinds only.
"""

from starter_kit.scoring.events import Event, EventLogError
from starter_kit.scoring.stage1 import (
    DogRun, DogScore, RoundScore, Stage1Rules, episode_events, events_from_trajectory, runs_from_episodes,
    score_dog, score_round, score_rounds,
)
from starter_kit.scoring.stage2 import CourseScore, SectionScore, score_course

__all__ = [
    "CourseScore", "DogRun", "DogScore", "Event", "EventLogError", "RoundScore", "SectionScore", "Stage1Rules",
    "episode_events", "events_from_trajectory", "runs_from_episodes", "score_course", "score_dog", "score_round",
    "score_rounds",
]
