"""Campaign decisions as pure functions over recorded data: budget, trial scores, promotion.

No I/O here: the scheduler reads rows, calls these, and records what they return.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime
from typing import Literal, Sequence

from starter_kit_schedule.states import TrialStatus

EVAL_OVERHEAD = 0.15  # share of a trial's time kept for its evaluations *(ours)*


def metric_value(metrics: dict, metric: str) -> float:
    """The named metric of an evaluation (EvalResult as a dict), in the metric's own units:
    official_* points out of 20, course_mean points, rates in [0, 1]."""
    official, course = metrics.get("official"), metrics.get("course")
    if metric == "official_mean":
        return float(official["mean"]) if official else 0.0
    if metric == "official_worst":
        return float(official["worst"]) if official else 0.0
    if metric == "course_mean":
        return float(course["mean"]) if course else 0.0
    if metric == "finish_rate":
        return float(course["finish_rate"]) if course else 0.0
    if metric == "reach_rate":
        return float(course["finish_rate"]) if course else float(metrics["reach_centre_rate"])
    raise ValueError(f"unknown metric {metric!r}; known: official_mean, official_worst, course_mean, finish_rate, "
                     "reach_rate")


def stage_budget(total_s: float, spent_s: float, shares: Sequence[float], index: int) -> float:
    """Seconds for stage `index` now: what is left of the campaign, split over this and the later
    stages by their shares — so time an earlier stage did not use flows to the later ones."""
    left = max(total_s - spent_s, 0.0)
    rest = sum(shares[index:])
    return left * shares[index] / rest if rest > 0 else 0.0


def unclocked_s(clock_at: datetime | None, last_beat: datetime | None) -> float:
    """Seconds a killed orchestrator's trial ran that its clock never charged: from the moment the
    clock last ran to (clock_at) until the trial's last heartbeat; 0 when either is unknown or the
    beat is older. The clock then runs to that beat, so a second recovery adds nothing."""
    if clock_at is None or last_beat is None:
        return 0.0
    return max((last_beat - clock_at).total_seconds(), 0.0)


def trial_deadline(stage_left_s: float, trials_left: int) -> float:
    """Wall-clock for the next trial's training, leaving room for its evaluations."""
    return max(stage_left_s, 0.0) / max(trials_left, 1) * (1 - EVAL_OVERHEAD)


def steps_at_deadline(steps_now: int, steps_at_start: int, elapsed_s: float, deadline_s: float) -> int | None:
    """Where a running trial's steps will be when its deadline stops it, at its rate so far in this
    run (None: too early to tell). Why: a long trial whose stage budget ends before its planned steps
    stops there without a word (course-10's stairs: 150 M steps planned, ~6k steps/s, 4.2 h)."""
    done = steps_now - steps_at_start
    if elapsed_s < 60.0 or done <= 0:
        return None
    return int(steps_now + done / elapsed_s * max(deadline_s - elapsed_s, 0.0))


@dataclass(frozen=True)
class TrialScore:
    score: float  # final window: the mean of the last `window` evaluations
    peak: float
    peak_then_decline: bool


def trial_score(scores: Sequence[float], window: int = 2, decline: float = 0.15) -> TrialScore:
    """Score a trial on the final window of its held-out evaluations (in time order), never the peak.

    Peak-then-decline: the best evaluation came before the end and the final window is more than
    `decline` (relative to the peak's magnitude) below it.
    """
    if not scores:
        raise ValueError("a trial without evaluations has no score")
    final = sum(scores[-window:]) / len(scores[-window:])
    peak = max(scores)
    dropped = peak - final > decline * max(abs(peak), 1e-9)
    return TrialScore(final, peak, dropped and scores.index(peak) < len(scores) - 1)


def plateaued(scores: Sequence[float], patience: int, window: int = 2) -> bool:
    """Whether a trial's held-out evaluations (in time order) have stopped improving: the running
    mean of `window` (one evaluation is noisy) has not beaten its best for `patience` evaluations.
    patience 0: never — the trial runs its steps."""
    if patience <= 0 or len(scores) < window + patience:
        return False
    smooth = [sum(scores[i - window + 1:i + 1]) / window for i in range(window - 1, len(scores))]
    best = max(range(len(smooth)), key=lambda i: (smooth[i], -i))  # the first time the best was reached
    return len(smooth) - 1 - best >= patience


@dataclass(frozen=True)
class Decision:
    action: Literal["promote", "continue", "stop", "advance"]
    reason: str


@dataclass(frozen=True)
class Candidate:
    """A re-evaluated checkpoint: its metric, its fall rate (None: unknown, counted as all fell) over
    `episodes` held-out episodes, and the env steps it trained."""
    score: float
    fall_rate: float | None
    episodes: int
    env_steps: int


def trained_steps(env_steps: int, meta: dict) -> int:
    """Env steps behind a checkpoint: its own run's and those of every leg its lineage records. Why: a
    run counts its steps from 0, so a 1 M-step leg that went on from a 20 M-step trial looked less trained
    than the trial, won no tie against it, and the next leg started from the trial again."""
    return env_steps + sum(int(leg.get("env_steps") or 0) for leg in meta.get("lineage") or ())


def champion_index(candidates: Sequence[Candidate], z: float = 2.0) -> int:
    """The champion among re-evaluated candidates: the best metric; on a tie, the fewest falls, where
    fall rates within `z` standard errors of the fewest count as the same; among those, the most trained.
    Why: course-9's stairs legs all finished 0 % at the official difficulty. The first candidate won
    every tie, so each leg went on from the trial; then a 1-point difference in falls over 200 episodes
    (84.5 against 85.5 %, noise) sent a leg back past 34 M steps of the one before it."""
    if not candidates:
        raise ValueError("no candidates to name a champion from")
    best = max(c.score for c in candidates)
    tied = [i for i, c in enumerate(candidates) if c.score == best]
    fall = [1.0 if candidates[i].fall_rate is None else candidates[i].fall_rate for i in range(len(candidates))]
    low = min(tied, key=lambda i: fall[i])

    def same_falls(i: int) -> bool:
        var = sum(f * (1 - f) / max(candidates[k].episodes, 1) for k, f in ((i, fall[i]), (low, fall[low])))
        return fall[i] - fall[low] <= z * math.sqrt(var)

    return max((i for i in tied if same_falls(i)), key=lambda i: (candidates[i].env_steps, -fall[i], -i))


def meets_threshold(champion_score: float | None, champion_fall_rate: float | None, threshold: float,
                    max_fall_rate: float) -> bool:
    return champion_score is not None and champion_score >= threshold and (champion_fall_rate or 0.0) <= max_fall_rate


def screen_failure(results: Sequence[tuple[str, int, int, float]]) -> str | None:
    """Why the champion fails its screens, from (name, failures, episodes, max failure rate) each; None: passed."""
    for name, failures, episodes, max_rate in results:
        if failures > max_rate * episodes:
            return f"screen {name}: {failures} of {episodes} failed > {max_rate:g}"
    return None


def engine_screen_failure(sim: str, metric: str, score: float, fall_rate: float, threshold: float,
                          max_fall_rate: float) -> str | None:
    """Why a champion fails the stage's bar when evaluated again in engine `sim`; None: it holds there."""
    if meets_threshold(score, fall_rate, threshold, max_fall_rate):
        return None
    return (f"screen engine {sim}: {metric} {score:.3g} < {threshold:g}" if score < threshold
            else f"screen engine {sim}: fall rate {fall_rate:.2f} > {max_fall_rate:g}")


def decide_promotion(champion_score: float | None, champion_fall_rate: float | None, champion_steps: int,
                     threshold: float, max_fall_rate: float, min_steps: int, rounds_used: int, patience: int,
                     budget_left_s: float, retrain_allowed: bool, screened: str | None = None,
                     on_miss: Literal["stop", "advance"] = "stop") -> Decision:
    """Promote when the re-evaluated champion meets the stage's thresholds and passed its screens
    (`screened`: why it failed one, else None); otherwise retrain the best with more steps while
    patience and budget last; otherwise stop, or (`on_miss` "advance") hand the best on below the bar."""
    if champion_score is None:
        return Decision("stop", "no complete trial to name champion")
    meets = meets_threshold(champion_score, champion_fall_rate, threshold, max_fall_rate)
    if meets and champion_steps >= min_steps and screened is None:
        return Decision("promote", f"score {champion_score:.3g} ≥ {threshold:g}, {champion_steps:,} steps")
    why = (f"score {champion_score:.3g} < {threshold:g}" if champion_score < threshold else
           f"fall rate {champion_fall_rate:.2f} > {max_fall_rate:g}" if not meets else
           f"{champion_steps:,} steps < {min_steps:,}" if champion_steps < min_steps else screened)
    if retrain_allowed and rounds_used < patience and budget_left_s > 0:
        return Decision("continue", f"{why}: retrain the best with more steps (round {rounds_used + 1}/{patience})")
    ended = f"{why}; " + ("hp-search mode does not retrain" if not retrain_allowed else f"patience ({patience}) or budget used up")
    if on_miss == "advance":
        return Decision("advance", f"{ended}: below its bar, its best goes on to the next stage")
    return Decision("stop", ended)


def checkpoint_rank_key(fall_rate: float, reach_rate: float, time_to_target: float | None) -> tuple:
    """Sort key for checkpoints of one run on the same held-out episodes (smaller is better):
    fewer falls first (a fall voids a dog's points), then more dogs at the target, then faster."""
    return fall_rate, -reach_rate, float("inf") if time_to_target is None else time_to_target


def pick_checkpoints(iterations: Sequence[int], last: int, every: int) -> list[int]:
    """Which of a run's saved iterations to evaluate: every `every`-th counted back from the newest,
    at most `last` of them, oldest first."""
    if last < 1 or every < 1:
        raise ValueError(f"last ({last}) and every ({every}) must be ≥ 1")
    newest_first = sorted(set(iterations), reverse=True)[::every][:last]
    return sorted(newest_first)


def reeval_candidates(final_id: int | None, intermediate: Sequence[tuple[int, float]], peak: bool) -> list[int]:
    """The checkpoints of one trial to re-evaluate: its final, and with `peak` the one whose
    intermediate evaluation scored highest (the latest of ties) when that is another. Why: a trial's
    curve can peak and decline (judge-flat-3: 20 / 20 with no falls at iteration 700, 13 at its end)."""
    out = [] if final_id is None else [final_id]
    if peak and intermediate:
        best = max(intermediate, key=lambda pair: (pair[1], pair[0]))[0]
        if best not in out:
            out.append(best)
    return out


def average_members(checkpoints: Sequence[tuple[int, int, bool]], n: int) -> list[int]:
    """The checkpoints whose weights are averaged into a trial's average candidate: its last `n`
    (by iteration) still on disk, of (id, iteration, deleted); none when fewer than two are left."""
    kept = sorted((it, ck) for ck, it, deleted in checkpoints if not deleted)[-n:] if n >= 2 else []
    return [ck for _, ck in kept] if len(kept) >= 2 else []


def continuation(stage, round_index: int):
    """The leg retrain round `round_index` (0-based) runs: the stage's legs in order, then None
    (a plain retrain, on as the champion trained)."""
    return stage.legs[round_index] if round_index < len(stage.legs) else None


NETWORK_KEYS = ("actor_hidden_dims", "critic_hidden_dims")


@dataclass(frozen=True)
class LostRun:
    """A trial whose process was killed (kind lost), as recorded."""

    trial_id: int
    params: dict
    steps: int
    warm_checkpoint_id: int | None
    seed: int
    run_dir: str


def round_start(champion: int | None, lost: Sequence[tuple[int, int | None, int]]) -> int | None:
    """The checkpoint a continuation round starts from: the champion, unless the round already ran and
    was lost (a stop, a crash) — then the start of its lost trial that trained most (`lost`: trial id,
    its warm-start checkpoint, env steps run), so that it goes on from that trial's checkpoint. Why: a
    changed champion rule between sessions re-decided course-9's stairs champion, and the leg it had
    been running for 36 min started over from the new one."""
    ran = [r for r in lost if r[2] > 0 and r[1] is not None]
    return max(ran, key=lambda r: (r[2], r[0]))[1] if ran else champion


def previous_leg_end(leg: int, ran: Sequence[tuple[int, int | None, TrialStatus, int | None]]) -> int | None:
    """The checkpoint a from_previous_leg leg starts from: the final checkpoint of the latest completed
    trial of leg − 1 (`ran`: trial id, its leg, its status, its final checkpoint); None when that leg
    left none (skipped, failed), and the leg then continues the champion."""
    ends = [r for r in ran if r[1] == leg - 1 and r[2] == TrialStatus.COMPLETED and r[3] is not None]
    return max(ends)[3] if ends else None


def lost_twin(params: dict, steps: int, warm_checkpoint_id: int | None, lost: Sequence[LostRun],
              taken: set[str]) -> LostRun | None:
    """The lost trial whose work a new trial redoes — the same parameters, steps and starting
    checkpoint — and whose run folder no live trial has taken over; the latest such. Its folder's
    checkpoint is where the new one goes on from (a long trial spans sessions instead of starting over)."""
    same = [r for r in lost if r.params == params and r.steps == steps and r.warm_checkpoint_id == warm_checkpoint_id
            and r.run_dir not in taken]
    return max(same, key=lambda r: r.trial_id) if same else None


def distillation_copies_teacher(student_dims: dict, teacher_dims: dict) -> str | None:
    """Why a distillation leg would only copy the champion into the network it already has, else None.
    A DAgger student approaches its teacher and cannot pass it: with the same sizes that is the
    teacher again at best (judge-flat-11's distillation leg, after a losing symmetric leg, took the
    stage's own walker as its teacher and spent 20 min copying it)."""
    if all(list(student_dims.get(k) or ()) == list(teacher_dims.get(k) or ()) for k in NETWORK_KEYS):
        return f"the champion already has the student's network ({', '.join(f'{k} {student_dims[k]}' for k in NETWORK_KEYS)})"
    return None



@dataclass(frozen=True)
class Member:
    """One population member at the end of a generation, as recorded."""

    member: int
    score: float | None  # its held-out score; None if it failed
    params: dict  # its parameters, the learning rate being the one it ended at
    checkpoint_id: int | None  # its final checkpoint; None if it has none


@dataclass(frozen=True)
class NextMember:
    member: int
    checkpoint_id: int  # what it goes on from
    params: dict
    exploited_from: int | None  # the member whose checkpoint that is, when not its own


def population_next(members: Sequence[Member], exploit_fraction: float, perturb: Sequence[float],
                    ranges: dict[str, tuple[float, float, bool]], rng) -> list[NextMember] | None:
    """The next generation (population-based training's exploit and explore): ranked by score, the
    bottom `exploit_fraction` (at least one; members without a checkpoint count as the lowest, and
    all of them go) go on from a random member of the top as many with its parameters, each searched one in `ranges` (key → low,
    high, integer) × a factor drawn from `perturb`, kept in its range; the rest go on from their own.
    None when no member has a checkpoint to go on from."""
    usable = [m for m in members if m.checkpoint_id is not None and m.score is not None]
    if not usable:
        return None
    ranked = sorted(usable, key=lambda m: m.score, reverse=True)
    n = max(1, int(len(members) * exploit_fraction))
    fill = max(n - (len(members) - len(usable)), 0)  # the failed are the bottom first
    top = ranked[:n]
    bottom = {m.member for m in ranked[len(ranked) - fill:]} - {m.member for m in top} if fill else set()
    out = []
    for m in sorted(members, key=lambda m: m.member):
        if m in usable and m.member not in bottom:
            out.append(NextMember(m.member, m.checkpoint_id, dict(m.params), None))
            continue
        donor = top[int(rng.integers(len(top)))]
        params = dict(donor.params)
        for key, (low, high, integer) in ranges.items():
            if key in params:
                value = min(max(params[key] * float(rng.choice(perturb)), low), high)
                params[key] = int(round(value)) if integer else value
        out.append(NextMember(m.member, donor.checkpoint_id, params, donor.member))
    return out
