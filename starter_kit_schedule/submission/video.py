"""The pack's video: one clip per champion, captioned with the section, the elapsed time and the
points as the official scorer counts them so far, in the engine the stage is judged in."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from starter_kit import make_env
from starter_kit.render import follow_world, video_file
from starter_kit.scoring import DogRun, score_course, score_round
from starter_kit.scoring.stage1 import SCORED as STAGE1_KINDS
from starter_kit.scoring.stage2 import SECTION_MAX
from starter_kit_schedule.trainer.checkpoint import check_compatible
from starter_kit_schedule.trainer.evaluate import eval_env_config, eval_env_seed
from starter_kit_schedule.trainer.trainer import load_policy

FPS = 25
MAX_SECONDS = 180.0  # the organisers' limit for the video
ROUND_DOGS = 10  # stage 1 is scored per round of ten dogs; the clip follows the first
ENGINES = {"motrixsim": "MotrixSim (the judges' engine)", "mujoco": "MuJoCo"}


@dataclass(frozen=True)
class Clip:
    """What to film: a champion in its stage's judged env."""

    stage: str
    env_id: str
    checkpoint: Path
    env_overrides: dict
    seconds: float


@dataclass(frozen=True)
class ClipRecord:
    stage: str
    env_id: str
    simulator: str
    seconds: float  # filmed: the asked length, or less where the followed dog's episode ended first
    frames: int
    ended: str  # "time" (the asked length) or "episode" (the followed dog's episode ended)
    points: int
    max_points: int
    scored_as: str  # "round of 10 dogs" or "course sections 1, 2"
    events: list


class RunningScore:
    """Every world's events since the clip began, scored by the official rules at any moment."""

    def __init__(self, env):
        self.route = env.cfg.task.kind == "route"
        self.sections = tuple(env.cfg.task.sections) if self.route else ()
        self.events: list[list[tuple[float, str]]] = [[] for _ in range(env.num_envs)]
        self.over = np.zeros(env.num_envs, bool)  # a reset world's next episode is not this clip's

    def add(self, t: float, result) -> None:
        st = result.state
        for w in np.flatnonzero(~self.over):
            self.events[w] += [(t, name) for name, hit in st.task_events.items() if hit[w]]
            if st.fell[w] or st.out_of_bounds[w]:
                self.events[w].append((t, "fell" if st.fell[w] else "out_of_bounds"))
        if result.episodes is not None:
            self.over[result.episodes.env_ids] = True

    @property
    def max_points(self) -> int:
        return sum(SECTION_MAX[s] for s in self.sections) if self.route else 2 * ROUND_DOGS

    def points(self) -> int:
        if self.route:
            return score_course(self.events[0], self.sections).total
        # the flat env may also log kinds the stage-1 scorer does not score
        return score_round([DogRun(e for e in events if e[1] in STAGE1_KINDS) for events in self.events]).total

    def scored_as(self) -> str:
        return (f"course section{'s' if len(self.sections) > 1 else ''} {', '.join(map(str, self.sections))}"
                if self.route else f"round of {ROUND_DOGS} dogs")


def film(clips: list[Clip], path: Path, seed: int = 0) -> list[ClipRecord]:
    """Write every clip, one after another, into one MP4 at `path` (renamed into place when done)."""
    if sum(c.seconds for c in clips) > MAX_SECONDS + 1e-9:
        raise ValueError(f"clips of {sum(c.seconds for c in clips):.0f} s exceed the {MAX_SECONDS:.0f} s limit")
    records = []
    with video_file(path, FPS) as writer:
        for clip in clips:
            meta, policy = load_policy(clip.checkpoint)
            cfg = eval_env_config(meta, clip.env_id, clip.env_overrides)
            worlds = 1 if cfg.task.kind == "route" else ROUND_DOGS
            env = make_env(cfg.env_id, num_envs=worlds, seed=eval_env_seed(seed), config=cfg)
            check_compatible(meta, env.observation_dims(), 12, env.cfg.env_id, clip.checkpoint)
            score = RunningScore(env)
            engine = ENGINES.get(cfg.sim.backend, cfg.sim.backend)

            def caption(t: float, clip=clip, score=score, engine=engine) -> str:
                return (f"{clip.stage} | {clip.env_id} | {engine}\n"
                        f"t {t:5.1f} s | points {score.points()} / {score.max_points} "
                        f"(official, {score.scored_as()})")

            summary = follow_world(env, policy, writer, clip.seconds, FPS, caption=caption, on_step=score.add,
                                  until_episode_end=True)
            records.append(ClipRecord(
                stage=clip.stage, env_id=clip.env_id, simulator=cfg.sim.describe(),
                seconds=summary["frames"] / FPS, frames=summary["frames"], ended=summary["ended"], points=score.points(),
                max_points=score.max_points, scored_as=score.scored_as(), events=summary["events"]))
    return records
