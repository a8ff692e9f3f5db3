"""The official scoring rules, as pure functions over per-dog event logs."""

from starter_kit.scoring.stage1 import (
    DogRun, DogScore, Event, RoundScore, Stage1Rules, events_from_trajectory, runs_from_episodes, score_dog,
    score_round, score_rounds,
)

__all__ = [
    "DogRun", "DogScore", "Event", "RoundScore", "Stage1Rules", "events_from_trajectory", "runs_from_episodes",
    "score_dog", "score_round", "score_rounds",
]
