"""Population-based training as a way to run a stage (the plan's `population`), part of the Scheduler.

Every generation of every member is a trial row of kind `member` (params: member, generation,
exploited_from), created a generation at a time, so that a resumed campaign finds exactly what is
left: members still queued, members lost to a dead process (recreated from their lost row), or a
finished generation whose successor is decided (`decisions.population_next`, seeded by the plan,
the stage and the generation) and written before any of it runs.
"""

from __future__ import annotations

import signal

import numpy as np

from starter_kit_schedule.db import repo
from starter_kit_schedule.decisions import Member, population_next, trial_deadline
from starter_kit_schedule.plan import EXPLOITED_KEY, GENERATION_KEY, MEMBER_KEY
from starter_kit_schedule.states import TERMINAL, StageStatus, TrialKind, TrialStatus
from starter_kit_schedule.trials import lr_at


def _member(s, m: int, t) -> Member:
    """A member at its generation's end: its score, its parameters at the LR its final checkpoint
    was saved with (an adaptive schedule moves it), that checkpoint."""
    final = repo.final_checkpoint(s, t.id)
    lr = lr_at(final) if final is not None else t.effective_lr or t.params.get("learning_rate")
    return Member(m, t.score, {**t.params, "learning_rate": lr}, final.id if final is not None else None)


def _of(t, key: str) -> int:
    return int(t.params.get(key, -1))


class PopulationStage:
    """Mixed into the Scheduler: `_run_population` runs a stage whose plan has a population."""

    def _run_population(self, stage_id: int, cfg, prev: int | None) -> StageStatus | None:
        """Run the generations; None when they are done (the champion is then chosen as for any
        stage), else the status the stage ended in."""
        from starter_kit_schedule.scheduler import MIN_TRIAL_S, _nap

        pop, running, failures = cfg.population, {}, 0
        while True:
            with self.store.session() as s:
                rows = [t for t in repo.stage_trials(s, stage_id) if t.kind in (TrialKind.MEMBER, TrialKind.LOST)
                        and MEMBER_KEY in t.params]
                gen = max((_of(t, GENERATION_KEY) for t in rows), default=-1)
                current = {_of(t, MEMBER_KEY): t for t in rows if _of(t, GENERATION_KEY) == gen
                           and t.kind == TrialKind.MEMBER}
                lost = {_of(t, MEMBER_KEY): t for t in rows if _of(t, GENERATION_KEY) == gen and t.kind == TrialKind.LOST}
                left = self._stage_left(s, stage_id)
                queued = [t.id for t in current.values() if t.status == TrialStatus.QUEUED and t.id not in running]
                done = len(current) == pop.size and all(t.status in TERMINAL for t in current.values())
                ended = [_member(s, m, t) for m, t in current.items()] if done and not running else []
            if not running:  # a stop while members run is seen (and they are ended) by _poll_trial
                self._check_stop()
            # rounds of `parallel` members still to run: this generation's rest, then whole generations
            k = self.executor.parallel
            in_gen = pop.size - sum(t.status in TERMINAL for t in current.values()) if gen >= 0 else pop.size
            later = pop.generations - max(gen, 0) - 1
            deadline = trial_deadline(left, -(-in_gen // k) + later * -(-pop.size // k))
            if gen < 0:
                self._first_generation(stage_id, cfg, prev, deadline)
                continue
            if missing := [m for m in range(pop.size) if m not in current and m in lost]:
                self._recreate(stage_id, cfg, [lost[m] for m in missing], deadline)
                continue
            if not running and done:
                if gen + 1 >= pop.generations:
                    return None
                if left < MIN_TRIAL_S:
                    self._event("budget", f"stage {cfg.name}: budget used up after generation {gen}", level="warning")
                    return None
                rng = np.random.default_rng([self.plan.seed, stage_id, gen + 1])
                ranges = {k: (p.low, p.high, p.kind == "int") for k, p in cfg.search.items() if p.kind in ("float", "int")}
                nxt = population_next(ended, pop.exploit_fraction, pop.perturb, ranges, rng)
                if nxt is None:
                    msg = f"stage {cfg.name}: every member of generation {gen} failed; stopping it"
                    self._event("stage_failed", msg, level="error")
                    return self._end_stage(stage_id, StageStatus.STOPPED, msg)
                self._next_generation(stage_id, cfg, gen + 1, nxt, deadline)
                continue
            if not running and left < MIN_TRIAL_S:
                self._event("budget", f"stage {cfg.name}: budget used up in generation {gen}", level="warning")
                return None
            for trial_id in queued[:k - len(running)] if left >= MIN_TRIAL_S else []:
                with self.store.session() as s:  # no longer than what is left now allows
                    row = repo.trial(s, trial_id)
                    row.deadline_s = min(row.deadline_s or deadline, deadline)
                running[trial_id] = self._start_trial(trial_id, None, None)
            _nap(running.values())
            failures = self._reap(running, failures)
            if failures >= self.plan.max_consecutive_failures:
                for w in running.values():
                    w.proc.signal(signal.SIGTERM)
                    self._finish_trial(w)
                msg = f"stage {cfg.name}: {failures} members failed in a row; stopping it"
                self._event("stage_failed", msg, level="error")
                return self._end_stage(stage_id, StageStatus.STOPPED, msg)

    def _first_generation(self, stage_id: int, cfg, prev: int | None, deadline: float) -> None:
        """Generation 0, written in one transaction (a crash leaves all of it or none)."""
        study = self._search_for(stage_id)  # its seeds first (e.g. the previous stage's best), then its sampler
        asked = [study.ask()[1] for _ in range(cfg.population.size)]
        with self.store.session() as s:
            for m, params in enumerate(asked):
                self._new_trial(stage_id, cfg, {**params, MEMBER_KEY: m, GENERATION_KEY: 0}, None, TrialKind.MEMBER,
                                cfg.population.steps_per_generation, prev, deadline, session=s)
        self._event("population", f"stage {cfg.name}: generation 0 of {cfg.population.size} members")

    def _next_generation(self, stage_id: int, cfg, gen: int, nxt, deadline: float) -> None:
        with self.store.session() as s:  # all of it or none
            for n in nxt:
                params = {**n.params, MEMBER_KEY: n.member, GENERATION_KEY: gen, EXPLOITED_KEY: n.exploited_from}
                self._new_trial(stage_id, cfg, params, None, TrialKind.MEMBER, cfg.population.steps_per_generation,
                                n.checkpoint_id, deadline, session=s)
        moved = [f"{n.member} ← {n.exploited_from}" for n in nxt if n.exploited_from is not None]
        self._event("population", f"stage {cfg.name}: generation {gen}; exploited (member ← donor): "
                    + (", ".join(moved) or "none"))

    def _recreate(self, stage_id: int, cfg, lost_rows, deadline: float) -> None:
        """Members lost to a killed process run again: the same parameters from the same checkpoint."""
        with self.store.session() as s:
            again = [(dict(t.params), t.steps, t.warm_start_checkpoint_id) for t in lost_rows]
            for params, steps, warm in again:
                self._new_trial(stage_id, cfg, params, None, TrialKind.MEMBER, steps, warm, deadline, session=s)
