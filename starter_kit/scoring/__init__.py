"""The official scoring rules, as pure functions over per-dog event logs."""

from starter_kit.scoring.stage1 import (
    DogRun, DogScore, Event, RoundScore, Stage1Rules, episode_events, events_from_trajectory, runs_from_episodes,
    score_dog, score_round, score_rounds,
)
from starter_kit.scoring.stage2 import CourseScore, SectionScore, score_course

__all__ = [
    "CourseScore", "DogRun", "DogScore", "Event", "RoundScore", "SectionScore", "Stage1Rules", "episode_events",
    "events_from_trajectory", "runs_from_episodes", "score_course", "score_dog", "score_round", "score_rounds",
]
