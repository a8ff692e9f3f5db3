"""The campaign loop: stages in order, Optuna trials as worker processes, champions, promotion.

Everything it decides comes from `decisions` over rows it reads; everything it learns is written
to the database at once, so that a killed orchestrator resumes from the database alone.
"""

from __future__ import annotations

import signal
import threading
import time
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from starter_kit_schedule import history, search
from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import Stage, Trial, utcnow
from starter_kit_schedule.db.store import Session, Store
from starter_kit_schedule.executors import Launch, LocalExecutor
from starter_kit_schedule.warm_workers import kill_group
from starter_kit_schedule.decisions import (NETWORK_KEYS, Candidate, LostRun, average_members, champion_index,
                                            continuation, decide_promotion, distillation_copies_teacher,
                                            lost_twin, meets_threshold, metric_value, previous_leg_end,
                                            reeval_candidates, round_start, stage_budget,
                                            trained_steps, trial_deadline, unclocked_s)
from starter_kit_schedule.plan import LEG_KEY, ON_LEG_KEY, plan_from_json
from starter_kit_schedule.campaign_setup import CampaignError, record_external
from starter_kit_schedule.population import PopulationStage
from starter_kit_schedule.screens import PromotionScreens
from starter_kit_schedule.trials import lr_at
from starter_kit_schedule.trainer.config import PPOConfig
from starter_kit_schedule.plan import Stage as StagePlan  # a stage as planned; db.models.Stage: as run
from starter_kit_schedule.states import HANDS_ON, STAGE_ENDED, TERMINAL, CampaignStatus, StageStatus, TrialKind, TrialStatus

MIN_TRIAL_S = 20.0  # do not start a trial with less budget than this
POLL_S = 1.0  # between looks at a running trial's heartbeat and evaluations
EXIT_POLL_S = 0.1  # between checks that a worker has ended
CHARGE_S = 5.0  # while a stage runs, its clock is persisted this often: the most a SIGKILL can lose
# a worker that dies of these was killed from outside (OOM killer, an operator): its trial is re-run
KILL_SIGNALS = (signal.SIGKILL, signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
REEVAL_SEED_OFFSET = 20_000  # fresh seeds for re-evaluating the top trials


def reeval_seed(stage_id: int) -> int:
    """The episodes every candidate of a stage is re-evaluated on: the same ones, so that the champion
    is chosen by a paired comparison (on a set of its own each, 200 MotrixSim episodes put the same
    checkpoint 0.6 points apart: 18.8 and 18.2 / 20 for judge_flat_wip3 in judge-flat-5 and -6)."""
    return REEVAL_SEED_OFFSET + stage_id


class CampaignInterrupted(Exception):
    """A stop was asked for (Ctrl-C, SIGTERM): the running trial was ended and re-queued, the campaign
    marked interrupted; `automl resume` goes on from there."""

    def __init__(self, signum: int):
        super().__init__(f"interrupted by {signal.Signals(signum).name}")
        self.signum = signum


@dataclass
class Reporter:
    """Where the loop says what it does (the CLI passes a rich console line printer)."""

    line: Callable[[str], None] = print
    trial: Callable[[dict], None] = lambda info: None


def _import_evaluation() -> None:
    import starter_kit_schedule.trainer.evaluate  # noqa: F401


def make_executor(execution, ray_address: str | None = None):
    """The plan's executor: local subprocesses, or tasks on a Ray cluster."""
    if execution.executor == "ray":
        from starter_kit_schedule.cluster import RayExecutor

        return RayExecutor(execution.parallel, execution.cpus_per_trial or 1, execution.gpus_per_trial,
                           ray_address or execution.ray_address)
    return LocalExecutor(execution.parallel, execution.cpus_per_trial)


def _nap(watches) -> None:
    """Wait up to POLL_S between looks at the running trials, waking as soon as one's worker ends
    (its successor starts then, not up to a poll later)."""
    end = time.monotonic() + POLL_S
    while time.monotonic() < end and all(w.proc.poll() is None for w in watches):
        time.sleep(EXIT_POLL_S)


@dataclass
class _Watch:
    """A running trial as the scheduler follows it."""

    trial_id: int
    stage_id: int
    study: object  # search.StageSearch, None for a retrain
    number: int | None
    proc: object  # executors.TrialProcess
    started: float
    reported: int = 0  # intermediate evaluations already given to the pruner
    stopped_by: int | None = None


class Scheduler(PopulationStage, PromotionScreens):
    def __init__(self, store: Store, campaign_id: str, reporter: Reporter | None = None,
                 stop: Callable[[], int | None] | None = None, ray_address: str | None = None):
        """stop: the signal number once a stop has been asked for (checked while trials run and
        between them), else None. ray_address: the cluster to join now, over the plan's (a resumed
        campaign's cluster may have moved)."""
        self.store = store
        self._stop = stop or (lambda: None)
        self.campaign_id = campaign_id
        self.report = reporter or Reporter()
        self._tick = time.monotonic()
        self._stage_id: int | None = None  # the stage whose clock runs
        self._clock_lock = threading.RLock()
        with store.session() as s:
            camp = repo.campaign(s, campaign_id)
            if camp is None:
                known = ", ".join(c.id for c in repo.campaigns(s)) or "(none)"
                raise CampaignError(f"unknown campaign {campaign_id!r}; known: {known}")
            self.plan = plan_from_json(camp.plan)
            self.run_root = Path(camp.run_root)
        self._ray_address, self._executor = ray_address, None
        self._archived: tuple[float, int | None] = (float("-inf"), None)  # when, and the newest checkpoint then

    @property
    def executor(self):
        """Made on first use: a recover() needs none (and must not wait for a cluster)."""
        if self._executor is None:
            self._executor = make_executor(self.plan.execution, self._ray_address)
        return self._executor

    def _archive(self, force: bool = False) -> None:
        """Renew the campaign's archive (the plan's execution.archive_to, if any): while trials run at
        most every archive_every_s and only once a checkpoint has come; always when forced (a trial
        ended, the campaign stops). A failed archive is an event, never the campaign's end."""
        from starter_kit_schedule.archive import ArchiveError, archive_campaign

        dest = self.plan.execution.archive_to
        if dest is None:
            return
        now, (then, newest) = time.monotonic(), self._archived
        if not force and now - then < self.plan.execution.archive_every_s:
            return
        with self.store.session() as s:
            latest = repo.last_checkpoint_id(s, self.campaign_id)
        if not force and latest == newest:
            return
        try:
            archive_campaign(self.store, self.campaign_id, Path(dest))
        except (ArchiveError, OSError) as err:
            self._event("archive_failed", f"the archive in {dest} was not renewed: {err}", level="warning")
        self._archived = (now, latest)

    # ------------------------------------------------------------ the campaign

    def run(self) -> CampaignStatus:
        if self.plan.execution.executor == "local":
            self.executor  # noqa: B018 (made now: its warm workers' imports overlap the stage's start)
        # re-evaluations run here and need torch: imported while the first trials train, not after
        threading.Thread(target=_import_evaluation, name="import-evaluation", daemon=True).start()
        with self.store.session() as s:
            camp = repo.campaign(s, self.campaign_id)
            names = [st.name for st in camp.stages if st.status != StageStatus.SKIPPED]
            camp.status = CampaignStatus.RUNNING
        status = CampaignStatus.COMPLETED
        try:
            with self._clock():
                for name in names:
                    self._check_stop()
                    with self.store.session() as s:
                        st = repo.stage(s, self.campaign_id, name)
                        done = st.status in STAGE_ENDED
                        outcome = st.status
                    if not done:
                        outcome = self.run_stage(name)
                    if outcome not in HANDS_ON:
                        status = CampaignStatus.STOPPED
                        self._event("campaign_stopped", f"stage {name} ended {outcome}; later stages need its champion")
                        break
        except CampaignInterrupted as stop:
            with self.store.session() as s:
                camp = repo.campaign(s, self.campaign_id)
                camp.status = CampaignStatus.INTERRUPTED
                camp.message = f"{stop}; `automl resume {self.campaign_id}` goes on"
            self._event("campaign_interrupted", f"{stop}: the running trial was ended and re-queued", level="warning")
            self._archive(force=True)
            raise
        with self.store.session() as s:
            camp = repo.campaign(s, self.campaign_id)
            camp.status = status
            if self._budget_left(s) <= 0 and status == CampaignStatus.STOPPED:
                camp.message = "budget used up"
            below = [st.name for st in camp.stages if st.status == StageStatus.ADVANCED]
            if below and status == CampaignStatus.COMPLETED:
                camp.message = f"advanced below their bars: {', '.join(below)}"
        self._archive(force=True)
        self.report.line(f"campaign {self.campaign_id}: {status}")
        return status

    def recover(self) -> int:
        """After a crash: trials left running by a dead process are killed if alive, marked failed
        and their parameters re-queued. The clock is charged up to their last heartbeat, what the
        dead orchestrator had not charged yet; the time from there to now ran nothing. (The search is
        rebuilt from the database when the stage runs again: nothing to tell it here.) Returns how
        many were re-queued."""
        with self.store.session() as s:
            camp = repo.campaign(s, self.campaign_id)
            lost = repo.running_trials(s, self.campaign_id)
            for t in lost:
                kill_group(t.pid)  # a local worker left orphaned (a Ray task dies with its driver)
            clock, tails = repo.as_utc(camp.clock_at), []
            for t in lost:
                s.refresh(t)  # its last heartbeat, now that it beats no more
                beat = repo.as_utc(t.heartbeat_at)
                if (tail := unclocked_s(clock, beat)) > 0:
                    tails.append((t.stage_id, tail, beat))
                    clock = beat
            for t in lost:
                self._requeue(s, t, "orchestrator died while the trial ran; re-queued")
            for stage_id, tail, beat in tails:
                repo.charge(s, self.campaign_id, stage_id, tail, beat)
        return len(lost)

    def _requeue(self, s, t: Trial, why: str, study=None) -> None:
        """A trial whose process was killed says nothing about its parameters: it is failed and not
        counted ("lost"), and a search trial's parameters are queued again."""
        t.status, t.finished_at, t.error = TrialStatus.FAILED, utcnow(), why
        was_search, t.kind = t.kind == TrialKind.SEARCH, TrialKind.LOST
        if study is not None and t.optuna_number is not None and was_search:  # else: rebuilt with it queued
            study.tell(t.optuna_number, TrialStatus.FAILED)
            study.requeue(dict(t.params))
        again = "; its parameters are queued again" if was_search else ""
        repo.add_event(s, self.campaign_id, "trial_requeued", f"trial {t.id}: {why}{again}", level="warning")

    # ------------------------------------------------------------ a stage

    def run_stage(self, name: str) -> StageStatus:
        cfg = self.plan.stage(name)
        with self.store.session() as s:
            st = repo.stage(s, self.campaign_id, name)
            st.status = StageStatus.RUNNING
            st.started_at = st.started_at or utcnow()
            st.budget_s = self._stage_budget(s, st)
            prev = self._previous_champion(s, st)
            stage_id = st.id
            st.campaign.clock_at = utcnow()  # the clock starts (again) here: time before it is not its
            repo.add_event(s, self.campaign_id, "stage_started", f"stage {name}: clock started at "
                           f"{st.spent_s:.0f} s of {st.budget_s:.0f} s")
        with self._clock_lock:
            self._tick, self._stage_id = time.monotonic(), stage_id
        if cfg.population is not None:
            self.report.line(f"stage {name}: {cfg.env_id}, a population of {cfg.population.size} over "
                             f"{cfg.population.generations} generations, budget {st.budget_s / 60:.1f} min")
            ended = self._run_population(stage_id, cfg, prev)
            return ended if ended is not None else self._choose_and_decide(stage_id, cfg, prev)
        self.report.line(f"stage {name}: {cfg.env_id}, {cfg.trials} trials, budget {st.budget_s / 60:.1f} min")
        study = self._search_for(stage_id)
        failures, running = 0, {}
        parallel = self.executor.parallel
        while True:
            with self.store.session() as s:
                trials = [t for t in repo.stage_trials(s, stage_id) if t.kind == TrialKind.SEARCH]  # not lost ones
                finished = sum(t.status in TERMINAL for t in trials)
                left = self._stage_left(s, stage_id)
            if not running and finished >= cfg.trials:
                break
            if not running and left < MIN_TRIAL_S:
                self._event("budget", f"stage {name}: budget used up after {finished} trials", level="warning")
                break
            while (len(running) < parallel and finished + len(running) < cfg.trials and left >= MIN_TRIAL_S):
                number, params = study.ask()
                rounds_left = -(-(cfg.trials - finished) // parallel)  # the trials still to run, K at a time
                trial_id = self._new_trial(stage_id, cfg, params, number, TrialKind.SEARCH, cfg.steps_per_trial, prev,
                                           trial_deadline(left, rounds_left))
                running[trial_id] = self._start_trial(trial_id, study, number)
            _nap(running.values())
            failures = self._reap(running, failures)
            if failures >= self.plan.max_consecutive_failures:
                for w in running.values():  # the stage stops: what still runs is ended and recorded
                    w.proc.signal(signal.SIGTERM)
                    self._finish_trial(w)
                msg = (f"stage {name}: {failures} trials failed in a row; stopping it (see `automl status "
                       f"{self.campaign_id}` and the trials' worker.log)")
                self._event("stage_failed", msg, level="error")
                return self._end_stage(stage_id, StageStatus.STOPPED, msg)
        return self._choose_and_decide(stage_id, cfg, prev)

    def _reap(self, running: dict[int, _Watch], failures: int) -> int:
        """Record the trials of `running` that ended (and drop them); returns the count of failures
        in a row. A stop asked for while they ran ends them all."""
        for trial_id, w in list(running.items()):
            if not self._poll_trial(w):
                continue
            if w.stopped_by is not None:
                del running[trial_id]
                self._stop_all([w, *running.values()], w.stopped_by)
            del running[trial_id]
            failures = failures + 1 if self._finish_trial(w) == TrialStatus.FAILED else 0
        return failures

    def _choose_and_decide(self, stage_id: int, cfg: StagePlan, prev: int | None) -> StageStatus:
        rounds = 0
        while True:
            champion = self._name_champion(stage_id, cfg)
            with self.store.session() as s:
                st = s.get(Stage, stage_id)
                # rounds that ran: a retrain lost to a stop or a crash is run again, its leg not skipped
                retrains = [t for t in repo.stage_trials(s, stage_id) if t.kind == TrialKind.RETRAIN]
                rounds = st.rounds = len(retrains)  # the leg index; a skipped leg (PRUNED) spends no patience
                rounds_run = sum(t.status != TrialStatus.PRUNED for t in retrains)
                score = fall = steps = None
                if champion is not None:
                    ck = repo.checkpoint(s, champion)
                    judged = repo.judgement(ck.evaluations)
                    score, fall, steps = judged.score, judged.metrics["fall_rate"], ck.env_steps
                left = self._stage_left(s, stage_id)
            p = cfg.promotion
            screened = None
            if p.screens and meets_threshold(score, fall, p.threshold, p.max_fall_rate):
                screened = self._screen(champion, cfg)
            decision = decide_promotion(score, fall, steps or 0, p.threshold, p.max_fall_rate, p.min_steps,
                                        rounds_run, p.patience, left - MIN_TRIAL_S, self._mode() != "hp-search", screened,
                                        p.on_miss)
            self._event("decision", f"stage {cfg.name}: {decision.action} ({decision.reason})")
            if decision.action == "promote":
                return self._end_stage(stage_id, StageStatus.PROMOTED, decision.reason)
            if decision.action in ("stop", "advance"):
                ended = StageStatus.ADVANCED if decision.action == "advance" else StageStatus.STOPPED
                return self._end_stage(stage_id, ended, decision.reason)
            with self.store.session() as s:
                st = s.get(Stage, stage_id)
                leg = continuation(cfg, rounds)
                st.rounds = rounds + 1
                if leg is not None and leg.from_previous_leg:
                    ended = previous_leg_end(rounds, [
                        (t.id, t.params.get(LEG_KEY), t.status, getattr(repo.final_checkpoint(s, t.id), "id", None))
                        for t in repo.stage_trials(s, stage_id) if t.kind == TrialKind.RETRAIN])
                    champion = champion if ended is None else ended
                if leg is not None:  # a leg lost while it ran goes on from where it started, whatever the champion now
                    champion = round_start(champion, [
                        (t.id, t.warm_start_checkpoint_id, t.env_steps or 0) for t in repo.stage_trials(s, stage_id)
                        if t.kind == TrialKind.LOST and t.params.get(LEG_KEY) == rounds])
                best = repo.checkpoint(s, champion).trial
                # twice the best's steps; an external champion's steps are its whole history, not a trial's
                steps_more = 2 * (cfg.steps_per_trial if best.kind == TrialKind.EXTERNAL else best.steps)
                params = {k: v for k, v in best.params.items() if k not in (LEG_KEY, ON_LEG_KEY)}
                if leg is not None:
                    params[LEG_KEY] = rounds
                    steps_more = leg.steps or steps_more
                elif (on := best.params.get(LEG_KEY, best.params.get(ON_LEG_KEY))) is not None:
                    params[ON_LEG_KEY] = on  # past the last leg: on as the champion trained, its leg's setting kept
                on_leg = params.get(LEG_KEY, params.get(ON_LEG_KEY))
                reward = cfg.legs[on_leg].reward if on_leg is not None else None
                skip = self._leg_copies_champion(s, cfg, leg, champion)
                if skip is not None:  # recorded as a round that ran nothing, so a resume skips it too
                    t = s.get(Trial, self._new_trial(stage_id, cfg, params, None, TrialKind.RETRAIN,
                                                     0, champion, 0.0, reward=reward, session=s,
                                                     status=TrialStatus.PRUNED))
                    t.finished_at, t.error = utcnow(), f"leg {rounds} skipped: {skip}"
                    repo.add_event(s, self.campaign_id, "continuation", f"stage {cfg.name}: {t.error}")
                    self.report.line(f"  {t.error}")
                    continue
            if leg is not None:
                self._event("continuation", f"stage {cfg.name}: round {params[LEG_KEY] + 1} continues checkpoint "
                            f"{champion} with leg {params[LEG_KEY]} ({leg.model_dump(exclude_defaults=True)})")
            trial_id = self._new_trial(stage_id, cfg, params, None, TrialKind.RETRAIN, steps_more, champion,
                                       trial_deadline(left, 1), same_lr=True, reward=reward)
            self._run_trial(trial_id, None, None)

    def _leg_copies_champion(self, s: Session, cfg: StagePlan, leg, champion: int) -> str | None:
        """Why this leg would only copy the champion (a distillation into the sizes it has), else None."""
        if leg is None or not leg.distill:
            return None
        student = PPOConfig.model_validate({**self.plan.ppo, **leg.ppo})
        teacher = repo.checkpoint(s, champion).meta or {}
        return distillation_copies_teacher({k: getattr(student, k) for k in NETWORK_KEYS}, teacher)

    def _name_champion(self, stage_id: int, cfg: StagePlan) -> int | None:
        """Re-evaluate the top-k completed trials' final checkpoints on fresh seeds; the best wins.

        The checkpoint the stage began from (its initial checkpoint, or the previous stage's champion,
        each an external trial of this stage) is a candidate too, so a fine-tune that made it worse
        never replaces it; so is every retrain round, which exists to
        challenge the champion: its training score (a 100-episode window that saturates at the top,
        20 / 20 for both) never keeps it out of the re-evaluation (walker-1's leg 0 was left out by a
        tie with the champion at top_k 1, and its next leg distilled the wrong teacher)."""
        from starter_kit_schedule.trainer.evaluate import evaluate

        with self.store.session() as s:
            self._record_warm_source(s, stage_id, cfg)
            trials = repo.stage_trials(s, stage_id)
            done = [t for t in trials if t.status == TrialStatus.COMPLETED and t.score is not None]  # externals: none
            ranked = [t for t in done if t.kind != TrialKind.RETRAIN]
            top = sorted(ranked, key=lambda t: t.score, reverse=True)[:cfg.top_k]
            top += [t for t in trials if t.kind == TrialKind.EXTERNAL]
            top += [t for t in done if t.kind == TrialKind.RETRAIN]
            candidates = []
            for t in top:
                final = repo.final_checkpoint(s, t.id)
                seen = [(e.checkpoint_id, e.score) for e in repo.trial_evaluations(s, t.id, ("intermediate",))
                        if not e.checkpoint.deleted]
                ids = reeval_candidates(final and final.id, seen, cfg.reeval_peak)
                if cfg.reeval_average and t.kind != TrialKind.EXTERNAL:
                    ids += [a] if (a := self._average_of(s, t, cfg.reeval_average)) is not None else []
                for ck_id in ids:
                    ck = repo.checkpoint(s, ck_id)
                    reeval = [(e.score, e.metrics.get("fall_rate"), e.episodes) for e in ck.evaluations
                              if e.kind == "reeval"]
                    candidates.append((t.id, ck.id, ck.path, trained_steps(ck.env_steps or 0, ck.meta or {}),
                                       *(reeval[-1] if reeval else (None, None, 0))))
        judged: list[tuple[int, Candidate]] = []
        overrides = self.plan.eval_env_overrides(cfg)  # in the engine the promotion rule names
        for trial_id, ck_id, path, steps, value, fall, episodes in candidates:
            if value is None:  # not re-evaluated yet (a resumed campaign keeps the earlier result)
                result = evaluate(Path(path), cfg.env_id, episodes=cfg.reeval_episodes,
                                  seed=reeval_seed(stage_id), env_overrides=overrides)
                data = result.model_dump(mode="json")
                value, fall, episodes = metric_value(data, cfg.promotion.metric), data["fall_rate"], result.episodes
                with self.store.session() as s:
                    repo.add_evaluation(s, ck_id, "reeval", cfg.env_id, result.seed, result.episodes,
                                        cfg.promotion.metric, value, data)
                self.report.line(f"  re-evaluated trial {trial_id} (checkpoint {ck_id}): {cfg.promotion.metric} "
                                 f"{value:.3g}")
            judged.append((ck_id, Candidate(value, fall, episodes, steps)))
        best = judged[champion_index([c for _, c in judged])][0] if judged else None
        if best is not None:
            with self.store.session() as s:
                s.get(Stage, stage_id).champion_checkpoint_id = best
        self._charge(stage_id)
        return best

    def _average_of(self, s, trial: Trial, n: int) -> int | None:
        """The checkpoint row of the weight average of the trial's last n checkpoints (written once;
        a resumed campaign finds it), or None with fewer than two on disk."""
        from starter_kit_schedule.trainer.checkpoint import average_weights

        by_path = {c.path: c for c in trial.checkpoints if c.kind != "average"}  # a final saved at a periodic's
        members = average_members([(c.id, c.iteration, c.deleted) for c in by_path.values()], n)  # iteration: once
        if not members:
            return None
        paths = [repo.checkpoint(s, ck).path for ck in members]
        for c in trial.checkpoints:
            if c.kind == "average" and list((c.meta or {}).get("averaged_from", ())) == paths:
                return c.id
        last = repo.checkpoint(s, members[-1])
        dst = Path(last.path).parent / f"average_{len(paths)}_to_{last.iteration:06d}.pt"
        average_weights([Path(p) for p in paths], dst)
        meta = {**(last.meta or {}), "averaged_from": paths}
        return repo.add_checkpoint(s, trial.id, str(dst), last.iteration, last.env_steps, "average", meta).id

    def _end_stage(self, stage_id: int, status: StageStatus, reason: str) -> StageStatus:
        with self._clock_lock:
            self._charge(stage_id)
            self._stage_id = None
        with self.store.session() as s:
            st = s.get(Stage, stage_id)
            st.status, st.decision, st.finished_at = status, reason, utcnow()
        self.report.line(f"stage {status}: {reason}")
        return status

    # ------------------------------------------------------------ trials

    def _new_trial(self, stage_id: int, cfg: StagePlan, params: dict, number: int | None, kind: TrialKind, steps: int,
                   warm_checkpoint_id: int | None, deadline: float, same_lr: bool = False,
                   reward: str | None = None, session: Session | None = None,
                   status: TrialStatus = TrialStatus.QUEUED) -> int:
        """A queued trial row (in `session`, so several are written together, else in its own); a
        skipped round's is born PRUNED."""
        with nullcontext(session) if session is not None else self.store.session() as s:
            st = s.get(Stage, stage_id)
            n = len(repo.stage_trials(s, stage_id))
            seed = (self.plan.seed * 1_000 + st.index * 100 + n) % (2**31 - 1)
            if same_lr and warm_checkpoint_id is not None:  # a retrain continues at the LR its champion ran at
                params = {**params, "learning_rate": lr_at(repo.checkpoint(s, warm_checkpoint_id))}
            t = Trial(stage_id=stage_id, optuna_number=number, kind=kind, params=params, reward_variant=reward or cfg.reward,
                      seed=seed, steps=steps, status=status, deadline_s=deadline,
                      warm_start_checkpoint_id=warm_checkpoint_id)
            s.add(t)
            s.flush()
            t.run_dir = str(self.run_root / cfg.name / f"trial_{t.id:04d}")
            if status == TrialStatus.QUEUED and kind in (TrialKind.SEARCH, TrialKind.RETRAIN):
                self._go_on_from_lost(s, t)
            return t.id

    def _go_on_from_lost(self, s: Session, t: Trial) -> None:
        """A trial that redoes a lost one's work takes over its run folder and seed when the folder
        holds a checkpoint of the very same config: the worker goes on from there."""
        from starter_kit_schedule.worker import resumable, trial_train_config

        trials = repo.stage_trials(s, t.stage_id)
        lost = [LostRun(x.id, dict(x.params), x.steps, x.warm_start_checkpoint_id, x.seed, x.run_dir)
                for x in trials if x.kind == TrialKind.LOST and x.run_dir]
        taken = {x.run_dir for x in trials if x.kind != TrialKind.LOST and x.id != t.id}
        twin = lost_twin(dict(t.params), t.steps, t.warm_start_checkpoint_id, lost, taken)
        if twin is None:
            return
        fresh = t.seed, t.run_dir
        t.seed, t.run_dir = twin.seed, twin.run_dir
        if not resumable(trial_train_config(s, t)):
            t.seed, t.run_dir = fresh
            return
        for ck in s.get(Trial, twin.trial_id).checkpoints:  # one run, one trial: its evaluations count for it
            ck.trial_id = t.id
        repo.add_event(s, self.campaign_id, "trial_resumed", f"trial {t.id} goes on from lost trial "
                       f"{twin.trial_id}'s last checkpoint ({twin.run_dir})")

    def _run_trial(self, trial_id: int, study, number: int | None) -> TrialStatus:
        """Run one trial to its end (retrains; a stage's search keeps several going in run_stage)."""
        watch = self._start_trial(trial_id, study, number)
        while not self._poll_trial(watch):
            _nap([watch])
        return self._finish_trial(watch)

    def _start_trial(self, trial_id: int, study, number: int | None) -> _Watch:
        """Launch the trial's worker through the executor."""
        with self.store.session() as s:
            t = repo.trial(s, trial_id)
            run_dir, stage_id = Path(t.run_dir), t.stage_id
            warm = repo.checkpoint(s, t.warm_start_checkpoint_id) if t.warm_start_checkpoint_id else None
            inputs = (Path(warm.path),) if warm is not None else ()
        self._check_stop()
        proc = self.executor.launch(Launch(trial_id, self.store.url, run_dir, self.executor.cpus_per_trial, inputs))
        with self.store.session() as s:
            t = repo.trial(s, trial_id)
            t.pid, t.status, t.heartbeat_at = proc.pid, TrialStatus.RUNNING, utcnow()
        return _Watch(trial_id, stage_id, study, number, proc, time.monotonic())

    def _poll_trial(self, w: _Watch) -> bool:
        """One look at a running trial: heartbeat, intermediate evaluations → pruner. True once it ended."""
        if w.proc.poll() is not None:
            return True
        w.stopped_by = self._stop()
        if w.stopped_by is not None:  # the worker dies by SIGTERM: re-queued in _finish_trial, as a killed one is
            w.proc.signal(signal.SIGTERM)
            w.proc.wait()
            return True
        info = self.store.transact(lambda s: self._look_at(s, w))
        if info is None:
            return True
        w.reported = info.pop("reported")  # only once the transaction that told the pruner is committed
        self.report.trial(info)
        self._archive()
        return False

    def _look_at(self, s: Session, w: _Watch) -> dict | None:
        """One transaction over a running trial: a hung one is killed (None); new intermediate
        evaluations go to the pruner; returns its progress for the reporter."""
        timeout = self.plan.trial_timeout_s
        t = repo.trial(s, w.trial_id)
        evals = repo.trial_evaluations(s, w.trial_id, ("intermediate",))
        if repo.seconds_since(t.heartbeat_at) > timeout:
            w.proc.signal(signal.SIGKILL)
            w.proc.wait()
            t.status, t.finished_at = TrialStatus.FAILED, utcnow()
            t.error = f"hung: no heartbeat for {timeout:.0f} s; killed (pid {w.proc.pid})"
            repo.add_event(s, self.campaign_id, "trial_hung", f"trial {w.trial_id}: {t.error}", level="error")
            return None
        for ev in evals[w.reported:]:
            if w.study is not None and w.study.report(w.number, ev.checkpoint.iteration, ev.score):
                t.stop_requested = True
                repo.add_event(s, self.campaign_id, "pruned",
                               f"trial {w.trial_id} pruned at iteration {ev.checkpoint.iteration}")
        return {"trial": w.trial_id, "iteration": t.iteration, "env_steps": t.env_steps or 0,
                "steps": t.steps, "last": evals[-1].score if evals else None, "reported": len(evals)}

    def _finish_trial(self, w: _Watch, raise_stop: bool = True) -> TrialStatus:
        """Record how an ended trial ended, tell the search, charge the clock."""
        code = w.proc.wait()
        elapsed = time.monotonic() - w.started
        with self.store.session() as s:
            t = repo.trial(s, w.trial_id)
            killed = -code in KILL_SIGNALS
            # a finished trial's files are looked for only when its process was killed: its node may have died first
            lost_files = [c.path for c in t.checkpoints if not c.deleted and not Path(c.path).is_file()] if killed else []
            if t.status not in TERMINAL and killed:
                self._requeue(s, t, f"worker killed by signal {-code}; re-queued", w.study)
            elif lost_files:  # it finished, then its node died before its files came back
                self._requeue(s, t, f"finished, but its process was killed (signal {-code}) before its files reached "
                              f"this machine ({lost_files[-1]} missing); re-queued", w.study)
            elif t.status not in TERMINAL:
                t.status, t.finished_at = TrialStatus.FAILED, utcnow()
                t.error = t.error or f"worker exited with code {code} without finishing the trial"
            status, score = t.status, t.score
        self._charge(w.stage_id)
        self._archive(force=True)
        if w.study is not None and w.number is not None:
            w.study.tell(w.number, status, score)
        self.report.line(f"  trial {w.trial_id}: {status}" + (f", score {score:.3g}" if score is not None else "")
                         + f" ({elapsed / 60:.1f} min)")
        if w.stopped_by is not None and raise_stop:
            raise CampaignInterrupted(w.stopped_by)
        return status

    def _stop_all(self, watches: list[_Watch], signum: int) -> None:
        """A stop was asked for while several trials ran: end every one (each re-queued), then stop."""
        for w in watches:
            if w.proc.poll() is None:
                w.proc.signal(signal.SIGTERM)
        for w in watches:
            w.stopped_by = w.stopped_by or signum
            self._finish_trial(w, raise_stop=False)
        raise CampaignInterrupted(signum)

    def _check_stop(self) -> None:
        signum = self._stop()
        if signum is not None:
            raise CampaignInterrupted(signum)

    def _charge(self, stage_id: int | None = None) -> None:
        """Add the wall time since the last charge to the stage (default: the one whose clock runs)
        and the campaign clock (persisted, so the clock survives a resume; trials, evaluations and
        overheads all count). The tick moves only once the charge is committed: no second is
        charged twice or dropped."""
        with self._clock_lock:
            stage_id = stage_id or self._stage_id
            if stage_id is None:
                return
            now, at = time.monotonic(), utcnow()
            with self.store.session() as s:
                repo.charge(s, self.campaign_id, stage_id, now - self._tick, at)
            self._tick = now

    @contextmanager
    def _clock(self):
        """While the campaign runs, a thread charges the running stage every CHARGE_S whatever the
        loop is doing (a worker starting, a re-evaluation), so a SIGKILL loses at most that much."""
        stop = threading.Event()

        def tick() -> None:
            while not stop.wait(CHARGE_S):
                try:
                    self._charge()
                except Exception as err:  # the next charge includes this time: keep ticking
                    self.report.line(f"clock: could not charge ({err})")

        thread = threading.Thread(target=tick, name="campaign-clock", daemon=True)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()

    def _mode(self) -> str:
        with self.store.session() as s:
            return repo.campaign(s, self.campaign_id).mode

    def _event(self, kind: str, message: str, level: str = "info") -> None:
        with self.store.session() as s:
            repo.add_event(s, self.campaign_id, kind, message, level=level)

    def _budget_left(self, s) -> float:
        camp = repo.campaign(s, self.campaign_id)
        return camp.budget_s - camp.spent_s

    def _stage_budget(self, s: Session, st: Stage) -> float:
        """What this stage may use: what it spent already (a resumed stage) plus its share of what
        is left of the campaign, shared with the stages after it."""
        camp = repo.campaign(s, self.campaign_id)
        active = [x for x in camp.stages if x.status != StageStatus.SKIPPED]
        shares = [self.plan.stage(x.name).budget_share for x in active]
        pos = [x.id for x in active].index(st.id)
        return stage_budget(camp.budget_s, camp.spent_s, shares, pos) + st.spent_s

    def _stage_left(self, s, stage_id: int) -> float:
        st = s.get(Stage, stage_id)
        return min(st.budget_s - st.spent_s, self._budget_left(s))

    def _previous_champion(self, s: Session, st: Stage) -> int | None:
        cfg = self.plan.stage(st.name)
        if cfg.warm_start is None:
            return None
        if st.index == 0 or cfg.initial_checkpoint is not None and not self._has_previous_champion(s, st):
            return self._initial_checkpoint(s, st, cfg) if cfg.initial_checkpoint else None
        prev = next(x for x in repo.campaign(s, self.campaign_id).stages if x.index == st.index - 1)
        if prev.champion_checkpoint_id is None:
            raise CampaignError(f"stage {st.name!r} warm-starts from stage {prev.name!r}, which has no champion")
        return prev.champion_checkpoint_id

    def _record_warm_source(self, s: Session, stage_id: int, cfg: StagePlan) -> None:
        """The previous stage's champion, which a warm-started stage's trials began from, recorded once as
        an external trial of this stage (its own checkpoint row, so that its evaluations on this stage's env
        never mix with those it was judged by in its own stage). course-10's section 2 trial scored 1.99 / 60
        after 5 M steps; the stairs champion it began from, 2.13 on the same 200 episodes."""
        st = s.get(Stage, stage_id)
        if cfg.warm_start is None or any(t.kind == TrialKind.EXTERNAL for t in st.trials):
            return
        prev = self._previous_champion(s, st)
        if prev is not None:
            record_external(s, stage_id, Path(repo.checkpoint(s, prev).path))

    def _has_previous_champion(self, s: Session, st: Stage) -> bool:
        prev = [x for x in repo.campaign(s, self.campaign_id).stages if x.index == st.index - 1]
        return bool(prev and prev[0].champion_checkpoint_id)

    def _initial_checkpoint(self, s: Session, st: Stage, cfg: StagePlan) -> int:
        """The plan's initial checkpoint, recorded once as an external trial of this stage."""
        from starter_kit_schedule.plan import resolve_checkpoint

        for t in st.trials:
            if t.kind == TrialKind.EXTERNAL and t.checkpoints:
                return t.checkpoints[0].id
        return record_external(s, st.id, resolve_checkpoint(cfg.initial_checkpoint)).id

    def _search_for(self, stage_id: int) -> search.StageSearch:
        """The stage's search, rebuilt from the database: its finished trials and what is still queued."""
        with self.store.session() as s:
            st = s.get(Stage, stage_id)
            cfg = self.plan.stage(st.name)
            iterations = cfg.steps_per_trial / (cfg.num_envs * self.plan.ppo.get("num_steps_per_env", 24))
            return search.StageSearch(cfg.search, self.plan.seed * 100 + st.index, cfg.trials,
                                      max(1, int(iterations / 3)), history.finished_trials(s, st),
                                      history.queued_params(s, st, cfg), prune=cfg.prune)
