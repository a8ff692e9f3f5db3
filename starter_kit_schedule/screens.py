"""Promotion screens: checks a champion that meets its stage's threshold must also pass (the
face-away launch probe, the held-out evaluation in another engine). Each runs once per checkpoint;
a resumed campaign reads the recorded result."""

from __future__ import annotations

from pathlib import Path

from starter_kit_schedule.db import repo
from starter_kit_schedule.decisions import engine_screen_failure, metric_value, screen_failure
from starter_kit_schedule.plan import Screen
from starter_kit_schedule.plan import Stage as StagePlan

SCREEN_SEED_OFFSET = 30_000  # fresh seeds for screening a champion


class PromotionScreens:
    """Mixed into the scheduler: uses its store, plan, report and clock."""

    def _screen(self, checkpoint_id: int, cfg: StagePlan) -> str | None:
        """Run the stage's screens on the champion (once: a resumed campaign reads the recorded
        result); why it failed the first it fails, else None."""
        reasons = [self._engine_screen(checkpoint_id, cfg, screen) if screen.kind == "engine"
                   else self._face_away_screen(checkpoint_id, cfg, screen) for screen in cfg.promotion.screens]
        self._charge(self._stage_id)
        return next((why for why in reasons if why is not None), None)

    def _recorded_screen(self, checkpoint_id: int, name: str) -> tuple[dict | None, Path]:
        with self.store.session() as s:
            ck = repo.checkpoint(s, checkpoint_id)
            done = [e for e in ck.evaluations if e.kind == "screen" and e.metric == name]
            return (done[-1].metrics if done else None), Path(ck.path)

    def _face_away_screen(self, checkpoint_id: int, cfg: StagePlan, screen: Screen) -> str | None:
        """Face-away launches in the stage's judged engine."""
        from starter_kit_schedule.trainer.probe import run_probe

        name = f"{screen.kind}:{screen.episodes}"
        recorded, path = self._recorded_screen(checkpoint_id, name)
        if recorded is None:
            base = self.plan.eval_env_overrides(cfg)
            cells = run_probe(path, cfg.env_id, [SCREEN_SEED_OFFSET + checkpoint_id], screen.episodes, base_overrides=base)
            recorded = {"cells": [c.model_dump(mode="json") for c in cells],
                        "failures": sum(c.failures for c in cells), "episodes": sum(c.episodes for c in cells)}
            with self.store.session() as s:
                repo.add_evaluation(s, checkpoint_id, "screen", cfg.env_id, SCREEN_SEED_OFFSET + checkpoint_id,
                                    recorded["episodes"], name, recorded["failures"] / recorded["episodes"], recorded)
            self.report.line(f"  screened checkpoint {checkpoint_id} ({screen.kind}): {recorded['failures']} of "
                             f"{recorded['episodes']} failed")
        return screen_failure([(screen.kind, recorded["failures"], recorded["episodes"], screen.max_failure_rate)])

    def _engine_screen(self, checkpoint_id: int, cfg: StagePlan, screen: Screen) -> str | None:
        """The stage's held-out evaluation in another engine, at that engine's default timing."""
        from starter_kit_schedule.trainer.evaluate import evaluate

        name = f"engine:{screen.sim}:{screen.episodes}"
        recorded, path = self._recorded_screen(checkpoint_id, name)
        p = cfg.promotion
        if recorded is None:
            result = evaluate(path, cfg.env_id, episodes=screen.episodes, seed=SCREEN_SEED_OFFSET + checkpoint_id,
                              env_overrides=self.plan.engine_env_overrides(cfg, screen.sim))
            recorded = result.model_dump(mode="json")
            with self.store.session() as s:
                repo.add_evaluation(s, checkpoint_id, "screen", cfg.env_id, result.seed, result.episodes, name,
                                    metric_value(recorded, p.metric), recorded)
        value, fall_rate = metric_value(recorded, p.metric), recorded["fall_rate"]
        self.report.line(f"  screened checkpoint {checkpoint_id} in {screen.sim}: {p.metric} {value:.3g}, "
                         f"fall rate {fall_rate:.2f}")
        return engine_screen_failure(screen.sim, p.metric, value, fall_rate, p.threshold, p.max_fall_rate)
