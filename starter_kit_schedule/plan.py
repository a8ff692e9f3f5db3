"""Campaign plans: ordered curriculum stages, as YAML → frozen pydantic (unknown keys rejected).

A stage is an env (with its difficulty and overrides), a reward variant, a trial budget and
search space, a warm-start rule and promotion criteria. The shipped plans live in
`starter_kit_schedule/plans/` (`default`, `smoke`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

PLANS_DIR = Path(__file__).parent / "plans"
Metric = Literal["official_mean", "official_worst", "reach_rate", "course_mean", "finish_rate"]


class PlanError(ValueError):
    """A plan that does not load; the message names the file, key and value."""


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Param(_Frozen):
    """One search dimension: a float/int range (optionally log-scaled), a choice, or a fixed value."""

    kind: Literal["float", "int", "categorical", "fixed"]
    low: float | None = None
    high: float | None = None
    log: bool = False
    choices: tuple[Any, ...] | None = None
    value: Any = None

    @model_validator(mode="after")
    def _shape(self) -> "Param":
        if self.kind in ("float", "int"):
            if self.low is None or self.high is None or self.low >= self.high:
                raise ValueError(f"a {self.kind} range needs low < high, got low={self.low} high={self.high}")
            if self.log and self.low <= 0:
                raise ValueError(f"a log range needs low > 0, got {self.low}")
        if self.kind == "categorical" and not self.choices:
            raise ValueError("a categorical parameter needs choices")
        if self.kind == "fixed" and self.value is None:
            raise ValueError("a fixed parameter needs a value")
        return self


# What a search parameter may set: PPO settings, and reward weights as "reward.<term>".
SEARCHABLE = {"learning_rate", "entropy_coef", "num_learning_epochs", "num_mini_batches", "gamma", "lam",
              "clip_param", "desired_kl", "init_noise_std", "min_noise_std", "num_envs", "value_loss_coef"}


class WarmStartRule(_Frozen):
    lr_multiplier: float = Field(0.5, gt=0, le=1, description="× the previous champion's learning rate")
    freeze_normalizer: bool = False
    schedule: Literal["fixed", "adaptive"] = "fixed"


class Promotion(_Frozen):
    """Held-out evaluation thresholds, with explicit units (see Metric)."""

    metric: Metric = "reach_rate"
    threshold: float = Field(0.9, description="promote when the champion's re-evaluated metric reaches this")
    min_steps: int = Field(0, ge=0, description="env steps the champion must have trained for")
    patience: int = Field(1, ge=0, description="retrain-the-best rounds before giving up")
    max_fall_rate: float = Field(1.0, ge=0, le=1)


class Stage(_Frozen):
    name: str = Field(pattern=r"^[a-z0-9_]+$")
    env_id: str
    difficulty: float | None = Field(None, ge=0, le=1, description="course difficulty (terrain.difficulty)")
    env_overrides: dict[str, Any] = Field(default_factory=dict, description="for training and evaluation")
    train_overrides: dict[str, Any] = Field(default_factory=dict, description="training only (e.g. a spawn curriculum)")
    reward: str
    steps_per_trial: int = Field(gt=0)
    trials: int = Field(2, ge=1)
    num_envs: int = Field(256, ge=1)
    search: dict[str, Param] = Field(default_factory=dict)
    warm_start: WarmStartRule | None = WarmStartRule()
    initial_checkpoint: str | None = Field(None, description="warm-start source when there is no previous "
                                           "champion (e.g. the shipped walker); relative to the repository root")
    promotion: Promotion = Promotion()
    budget_share: float = Field(gt=0)
    eval_episodes: int = Field(50, ge=1, description="held-out episodes of a trial's final evaluation")
    eval_every: int = Field(0, ge=0, description="iterations between intermediate evaluations (0: 4 per trial)")
    top_k: int = Field(2, ge=1, description="trials re-evaluated on fresh seeds before naming a champion")
    reeval_episodes: int = Field(100, ge=1)
    seed_params: tuple[dict[str, Any], ...] = Field((), description="parameter sets tried first (seed configs)")

    @model_validator(mode="after")
    def _searchable(self) -> "Stage":
        for key in self.search:
            if key not in SEARCHABLE and not key.startswith("reward."):
                raise ValueError(f"search parameter {key!r} is not searchable; known: {', '.join(sorted(SEARCHABLE))}"
                                 ", or reward.<term> (a weight)")
        return self


class Plan(_Frozen):
    name: str
    seed: int = Field(0, ge=0)
    stages: tuple[Stage, ...] = Field(min_length=1)
    ppo: dict[str, Any] = Field(default_factory=dict, description="PPO defaults for every stage")
    trial_timeout_s: float = Field(600.0, gt=0, description="no heartbeat for this long: the trial is hung")
    max_consecutive_failures: int = Field(3, ge=1)

    @model_validator(mode="after")
    def _unique(self) -> "Plan":
        names = [s.name for s in self.stages]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(f"stage names must be unique, repeated: {dupes}")
        return self

    def stage_env_overrides(self, stage: Stage) -> dict[str, Any]:
        """The stage's env overrides with its difficulty folded in (terrain.difficulty)."""
        out = {k: dict(v) if isinstance(v, dict) else v for k, v in stage.env_overrides.items()}
        if stage.difficulty is not None:
            out.setdefault("terrain", {})["difficulty"] = stage.difficulty
        return out

    def stage(self, name: str) -> Stage:
        for s in self.stages:
            if s.name == name:
                return s
        raise PlanError(f"plan {self.name!r} has no stage {name!r}; stages: {', '.join(s.name for s in self.stages)}")


def _first_error(err: ValidationError, source: str) -> PlanError:
    e = err.errors()[0]
    key = ".".join(str(p) for p in e["loc"])
    msg = e["msg"].removeprefix("Value error, ")
    return PlanError(f"{source}: key {key!r}: {msg}" + (f" (got {e['input']!r})" if "input" in e and key else ""))


def load_plan(name_or_path: str | Path) -> Plan:
    """A shipped plan by name (`default`, `smoke`) or a YAML file; checks env ids and reward variants."""
    path = Path(name_or_path)
    if not path.suffix:
        path = PLANS_DIR / f"{name_or_path}.yaml"
        if not path.is_file():
            known = ", ".join(sorted(p.stem for p in PLANS_DIR.glob("*.yaml")))
            raise PlanError(f"unknown plan {str(name_or_path)!r}; shipped: {known} (or give a YAML file)")
    if not path.is_file():
        raise PlanError(f"plan file {path} does not exist")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise PlanError(f"{path}: malformed YAML ({getattr(err, 'problem', err)})") from None
    if not isinstance(data, dict):
        raise PlanError(f"{path}: expected a mapping with name, stages, ...")
    try:
        plan = Plan.model_validate(data)
    except ValidationError as err:
        raise _first_error(err, str(path)) from None
    check_references(plan, str(path))
    return plan


def check_references(plan: Plan, source: str) -> None:
    """Every stage's env id and reward variant must exist."""
    import starter_kit
    from reward_library.library import load_variant

    for i, s in enumerate(plan.stages):
        if s.initial_checkpoint is not None and not resolve_checkpoint(s.initial_checkpoint).is_file():
            raise PlanError(f"{source}: key 'stages.{i}.initial_checkpoint': no such file {s.initial_checkpoint!r}")
        if s.env_id not in starter_kit.known_env_ids():
            raise PlanError(f"{source}: key 'stages.{i}.env_id': unknown env id {s.env_id!r}; known: "
                            f"{', '.join(starter_kit.known_env_ids())}")
        try:
            load_variant(s.reward)
        except ValueError as err:
            raise PlanError(f"{source}: key 'stages.{i}.reward': {err}") from None


REPO_ROOT = Path(__file__).resolve().parent.parent


def resolve_checkpoint(path: str) -> Path:
    p = Path(path)
    return p if p.is_absolute() else REPO_ROOT / p


def plan_from_json(data: dict) -> Plan:
    """The plan snapshot stored with a campaign (resume reads this, never the file again)."""
    return Plan.model_validate(data)
