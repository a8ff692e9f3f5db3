"""One trial, run as its own process: `python -m starter_kit_schedule.worker --db URL --trial ID`.

It trains with the trainer's deadline, beats its heartbeat into the database at every
iteration, evaluates on held-out seeds every few iterations (checkpoint + evaluation rows), stops
when the orchestrator asks (pruning), and always ends the trial in one terminal state.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
import traceback
from pathlib import Path

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import utcnow
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.decisions import NETWORK_KEYS, metric_value, plateaued, trial_score
from starter_kit_schedule.plan import GENERATION_KEY, LEG_KEY, plan_from_json
from starter_kit_schedule.states import TERMINAL, TrialKind, TrialStatus

INTERMEDIATE_EPISODE_SHARE = 0.5  # intermediate evaluations use half the final evaluation's episodes


def eval_seed(trial_seed: int) -> int:
    """Held-out evaluation seed of a trial (intermediate and final evaluations share it)."""
    return 10_000 + trial_seed


def continues_its_run(kind: TrialKind, params: dict) -> bool:
    """A retrain, or a population member past its first generation, goes on from a checkpoint of its
    own line at the LR recorded in its params, with no fresh-stage warm-up."""
    return kind == TrialKind.RETRAIN or (kind == TrialKind.MEMBER and params.get(GENERATION_KEY, 0) > 0)


def trial_train_config(s, t, plan=None):
    """The TrainConfig the trial row `t` runs (read in session `s`) under its campaign's plan (or
    `plan`): what its worker trains, and what a lost trial's successor must match to go on from its checkpoint."""
    from starter_kit_schedule.trials import lr_at, train_config

    plan = plan or plan_from_json(t.stage.campaign.plan)
    stage = plan.stage(t.stage.name)
    warm = repo.checkpoint(s, t.warm_start_checkpoint_id) if t.warm_start_checkpoint_id else None
    warm_path = Path(warm.path) if warm else None
    warm_base_lr = lr_at(warm) if warm else None  # where the warm start's run was when it saved it
    warm_dims = {k: list(warm.meta[k]) for k in NETWORK_KEYS} if warm else None
    return train_config(plan, stage, dict(t.params), t.seed, t.steps, Path(t.run_dir), t.deadline_s, warm_path,
                        warm_base_lr, retrain=continues_its_run(t.kind, t.params), warm_dims=warm_dims)


def trial_stop(stage, kind, params: dict) -> tuple[int | None, str]:
    """The env steps after which a trial's run ends early (completing), and the plan key that says so: a
    search trial's stage's trial_stop_steps, a leg's first round its stop_steps."""
    if kind == TrialKind.SEARCH:
        return stage.trial_stop_steps, "trial_stop_steps"
    if LEG_KEY in params and params[LEG_KEY] < len(stage.legs):
        return stage.legs[params[LEG_KEY]].stop_steps, f"legs.{params[LEG_KEY]}.stop_steps"
    return None, ""


def resumable(cfg) -> bool:
    """Whether cfg's run folder holds a checkpoint of this very config to go on from (a lost trial's)."""
    from starter_kit_schedule.trainer.checkpoint import load_checkpoint

    latest = Path(cfg.run_dir) / "checkpoints" / "latest.pt"
    return latest.is_file() and load_checkpoint(latest)[0].config_hash == cfg.config_hash()


def run_trial(store: Store, trial_id: int) -> TrialStatus:
    """Run the trial to a terminal state (going on from a lost predecessor's checkpoint where its
    folder holds one of the same config); returns it."""
    from starter_kit_schedule.trainer.checkpoint import load_checkpoint
    from starter_kit_schedule.trainer.evaluate import evaluate
    from starter_kit_schedule.trainer.trainer import Trainer
    from starter_kit_schedule.trials import eval_every

    with store.session() as s:
        t = repo.trial(s, trial_id)
        if t.status in TERMINAL:  # given up (re-queued by a resume) before this process got going
            return t.status
        plan = plan_from_json(t.stage.campaign.plan)
        stage = plan.stage(t.stage.name)
        cfg = trial_train_config(s, t)
        # a worker on another node has a pid that means nothing where the orchestrator runs
        pid = None if os.environ.get("MOTRIX_REMOTE_WORKER") else os.getpid()
        t.status, t.pid, t.started_at, t.heartbeat_at = TrialStatus.RUNNING, pid, utcnow(), utcnow()
        env_overrides = plan.eval_env_overrides(stage)  # held-out evaluations: in the promotion rule's engine
        t_params = dict(t.params)
        stop_steps, stop_key = trial_stop(stage, t.kind, t_params)
    metric = stage.promotion.metric
    with store.session() as s:  # a run gone on from a lost trial's checkpoint keeps its earlier evaluations
        scores: list[float] = [e.score for e in repo.trial_evaluations(s, trial_id, ("intermediate",))]

    def record(trainer, kind: str) -> float:
        path = trainer.save()
        episodes = stage.eval_episodes if kind == "final" else max(1, int(stage.eval_episodes * INTERMEDIATE_EPISODE_SHARE))
        result = evaluate(path, stage.env_id, episodes=episodes, seed=eval_seed(cfg.seed), env_overrides=env_overrides)
        data = result.model_dump(mode="json")
        value = metric_value(data, metric)
        meta, _ = load_checkpoint(path)
        def write(s) -> None:
            ck = repo.add_checkpoint(s, trial_id, str(path), trainer.iteration, trainer.env_steps,
                                     "final" if kind == "final" else "periodic", meta.model_dump(mode="json"))
            repo.add_evaluation(s, ck.id, kind, stage.env_id, result.seed, result.episodes, metric, value, data)
            repo.heartbeat(s, trial_id)  # an evaluation is work too: a resume charges up to the last beat

        store.transact(write)
        scores.append(value)
        return value

    try:
        trainer = Trainer(cfg, resume=resumable(cfg))
        with store.session() as s:
            t = repo.trial(s, trial_id)
            t.effective_lr = trainer.learning_rate  # read back from the optimizer
            t.reward_id = trainer.reward_fn.reward_id
        every = eval_every(stage, cfg)
        terminated = _save_on_sigterm()

        def callback(progress) -> bool:
            stop = store.transact(lambda s: repo.heartbeat(s, trial_id, progress.iteration, progress.env_steps))
            if progress.iteration % every == 0 and progress.iteration < progress.total_iterations:
                record(trainer, "intermediate")
            if not stop and plateaued(scores, stage.plateau_patience):  # ends as a completed trial, not a pruned one
                store.transact(lambda s: repo.add_event(
                    s, repo.trial(s, trial_id).stage.campaign_id, "plateaued",
                    f"trial {trial_id} ended at iteration {progress.iteration}: its evaluations have not improved "
                    f"for {stage.plateau_patience}"))
                return True
            if not stop and stop_steps is not None and progress.env_steps >= stop_steps:  # completes, as above
                store.transact(lambda s: repo.add_event(
                    s, repo.trial(s, trial_id).stage.campaign_id, "trial_stop_steps",
                    f"trial {trial_id} ended at iteration {progress.iteration} ({progress.env_steps:,} env steps): "
                    f"the stage's {stop_key} is {stop_steps:,}"))
                return True
            return stop or (terminated is not None and terminated.is_set())

        result = trainer.learn(callback)
        if terminated is not None:  # from here on a stop is at once: the final evaluation is not waited for
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            if terminated.is_set():  # the orchestrator stops: keep this iteration for `automl resume`, die of it
                trainer.save()
                os.kill(os.getpid(), signal.SIGTERM)
        if result.stopped == "diverged":
            return _finish(store, trial_id, TrialStatus.FAILED, result, error="training diverged (NaN loss or weights)")
        with store.session() as s:
            pruned = repo.trial(s, trial_id).stop_requested
        if pruned:
            return _finish(store, trial_id, TrialStatus.PRUNED, result)
        record(trainer, "final")
        ts = trial_score(scores)
        from starter_kit_schedule.trainer.metrics import write_hparams

        write_hparams(Path(cfg.run_dir), {**t_params, "reward": cfg.reward, "seed": cfg.seed},
                      {"score": ts.score, "peak": ts.peak, "env_steps": result.env_steps})
        return _finish(store, trial_id, TrialStatus.COMPLETED, result, score=ts.score, peak=ts.peak,
                       decline=ts.peak_then_decline)
    except Exception as err:  # anything: the trial fails, with the reason recorded
        with store.session() as s:
            t = repo.trial(s, trial_id)
            t.status, t.finished_at = TrialStatus.FAILED, utcnow()
            t.error = f"{type(err).__name__}: {err}"[:2000]
            repo.add_event(s, t.stage.campaign_id, "trial_failed", f"trial {trial_id} failed: {t.error}",
                           level="error", traceback=traceback.format_exc()[-4000:])
        return TrialStatus.FAILED


def _save_on_sigterm() -> threading.Event | None:
    """An event set by SIGTERM: the trial ends at its next iteration and saves, instead of dying
    mid-iteration and losing the work since its last checkpoint. None where this thread may not
    install handlers (some executors): there SIGTERM kills at once, as by default."""
    terminated = threading.Event()
    try:
        signal.signal(signal.SIGTERM, lambda *_: terminated.set())
    except ValueError:
        return None
    return terminated


def _finish(store: Store, trial_id: int, status: TrialStatus, result, score=None, peak=None, decline=False,
            error=None) -> TrialStatus:
    with store.session() as s:
        t = repo.trial(s, trial_id)
        t.status, t.finished_at, t.wall_s, t.env_steps = status, utcnow(), result.wall_s, result.env_steps
        t.score, t.peak_score, t.peak_then_decline, t.error = score, peak, decline, error
        if decline:
            repo.add_event(s, t.stage.campaign_id, "peak_then_decline",
                           f"trial {trial_id}: peak {peak:.3g} then final window {score:.3g}", level="warning")
    return status


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--db", required=True)
    ap.add_argument("--trial", type=int, required=True)
    args = ap.parse_args(argv)
    status = run_trial(Store(args.db, migrate=False), args.trial)
    return 0 if status in (TrialStatus.COMPLETED, TrialStatus.PRUNED) else 1


if __name__ == "__main__":
    sys.exit(main())
