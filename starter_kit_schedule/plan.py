"""Campaign plans: ordered curriculum stages, as YAML → frozen pydantic (unknown keys rejected).

A stage is an env (with its difficulty and overrides), a reward variant, a trial budget and
search space, a warm-start rule and promotion criteria. The shipped plans live in
`starter_kit_schedule/plans/` (`default`, `smoke`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError, model_validator

from starter_kit.validation import FrozenFinite, first_error

PLANS_DIR = Path(__file__).parent / "plans"
Metric = Literal["official_mean", "official_worst", "reach_rate", "course_mean", "finish_rate"]


class PlanError(ValueError):
    """A plan that does not load; the message names the file, key and value."""


class Param(FrozenFinite):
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

    def inside(self, value: Any) -> Any:
        """value moved into this dimension's range (None: not a value it can take). Why: a stage
        seeds its search with the previous champion's parameters, which another range may not hold
        (a walker saved at its schedule's 1e-5 floor, a search from 5e-5), and Optuna would run it."""
        if self.kind == "categorical":
            return value if value in self.choices else None
        if self.kind in ("float", "int") and isinstance(value, (int, float)) and not isinstance(value, bool):
            inside = min(max(value, self.low), self.high)
            return int(round(inside)) if self.kind == "int" else float(inside)
        return None


# What a search parameter may set: PPO settings, and reward weights as "reward.<term>".
SEARCHABLE = {"learning_rate", "entropy_coef", "num_learning_epochs", "num_mini_batches", "gamma", "lam",
              "clip_param", "desired_kl", "init_noise_std", "min_noise_std", "num_envs", "value_loss_coef"}


class WarmStartRule(FrozenFinite):
    lr_multiplier: float = Field(0.5, gt=0, le=1, description="× the previous champion's learning rate")
    freeze_normalizer: bool = False
    schedule: Literal["fixed", "adaptive"] = "fixed"
    critic_warmup_iterations: int = Field(0, ge=0, description="first iterations train only the critic "
                                          "(a new stage's reward gives the old critic wrong values)")
    noise_std: float | None = Field(None, gt=0, description="reset the warm-started actor's action std: a "
                                    "champion whose std sits at its floor cannot explore a new reward")
    refit_normalizer_steps: int = Field(0, ge=0, description="control steps of the champion in the new stage's "
                                        "env whose observation statistics re-base its normalisers, its function "
                                        "kept (flat ground → terrain: the height scan's spread grows ~3×); 0: keep")


class Screen(FrozenFinite):
    """A targeted check a champion that meets the stage's bar must also pass before promotion.
    face_away (run in the stage's judged engine): stage-1 episodes that all start with the target
    behind the dog, each side apart (`automl probe`): where walkers' last failures come from, about
    four times as dense as official spawns. engine: the stage's held-out evaluation again in the other
    engine `sim` (at its default timing), which must meet the same threshold and fall rate: a
    champion judged in MotrixSim that must also hold in MuJoCo."""

    kind: Literal["face_away", "engine"] = "face_away"
    episodes: int = Field(50, ge=1, description="episodes (face_away: per side)")
    max_failure_rate: float = Field(0.0, ge=0, le=1, description="face_away: falls and lying-down time-outs over "
                                                                  "both sides")
    sim: Literal["mujoco", "motrixsim"] | None = Field(None, description="engine: the engine it runs in")

    @model_validator(mode="after")
    def _engine_names_its_sim(self):
        if (self.kind == "engine") != (self.sim is not None):
            raise ValueError("screen.sim: an engine screen names the engine it runs in (mujoco or motrixsim); "
                             "a face_away screen runs in the stage's judged engine and takes none")
        return self


class Promotion(FrozenFinite):
    """Held-out evaluation thresholds, with explicit units (see Metric)."""

    metric: Metric = "reach_rate"
    threshold: float = Field(0.9, description="promote when the champion's re-evaluated metric reaches this")
    min_steps: int = Field(0, ge=0, description="env steps the champion must have trained for")
    patience: int = Field(1, ge=0, description="retrain-the-best rounds before giving up")
    max_fall_rate: float = Field(1.0, ge=0, le=1)
    sim: Literal["mujoco", "motrixsim"] | None = Field(
        None, description="the engine every held-out evaluation of the stage runs in (motrixsim: the judges' engine "
                          "and timing); None: the stage's own env")
    screens: tuple[Screen, ...] = Field((), description="checks a champion that meets the threshold must also pass")
    on_miss: Literal["stop", "advance"] = Field(
        "stop", description="when patience or budget ends below the bar: stop the campaign at this stage, or hand its "
                            "best (the champion by its rule) to the next stage, the stage recorded as advanced")


LEG_KEY = "leg"  # in a retrain's recorded params: which of the stage's legs it runs (not a PPO setting)
ON_LEG_KEY = "on_leg"  # a plain retrain of a leg's champion: that leg's reward and overrides, nothing it did once
# in a population member's recorded params: which member, which generation, whose checkpoint it went on from
MEMBER_KEY, GENERATION_KEY, EXPLOITED_KEY = "member", "generation", "exploited_from"
BOOKKEEPING_KEYS = frozenset({LEG_KEY, ON_LEG_KEY, MEMBER_KEY, GENERATION_KEY, EXPLOITED_KEY})


class Population(FrozenFinite):
    """Population-based training (Jaderberg et al., 2017) instead of independent trials: `size`
    members, their parameters asked of the stage's search, train `steps_per_generation` each; then the
    members ranked by their held-out score, the bottom `exploit_fraction` go on from a random member of
    the top as many's checkpoint (exploit) with each searched number × one of `perturb` (explore,
    kept inside its range); the others go on from their own. Every member's every generation is a
    trial row (kind member) whose warm start is the checkpoint it continued: the lineage."""

    size: int = Field(4, ge=2, le=64)
    generations: int = Field(3, ge=2, le=100)
    steps_per_generation: int = Field(gt=0)
    exploit_fraction: float = Field(0.25, gt=0, le=0.5)
    perturb: tuple[float, float] = Field((0.8, 1.25), description="explore: factors, one drawn per number")

    @model_validator(mode="after")
    def _factors(self) -> "Population":
        if min(self.perturb) <= 0:
            raise ValueError(f"perturb factors must be > 0, got {list(self.perturb)}")
        return self


class Leg(FrozenFinite):
    """One retrain round that changes what the champion goes on training with — what a hand-run leg
    did: another reward variant, longer episodes, another spawn mix or terrain levels, a lower LR.
    The stage's evaluations (and so its promotion) are unchanged by it."""

    reward: str | None = Field(None, description="reward variant of this leg (None: the stage's, with its "
                               "searched weights)")
    train_overrides: dict[str, Any] = Field(default_factory=dict, description="merged over the stage's "
                                            "training overrides")
    lr_multiplier: float = Field(1.0, gt=0, le=1, description="× the LR the champion ran at")
    steps: int | None = Field(None, gt=0, description="env steps (None: twice the champion's trial)")
    distill: bool = Field(False, description="train a fresh actor and critic (the plan's network sizes) to copy "
                          "the champion (DAgger) instead of fine-tuning it; the LR is then ppo.learning_rate")
    symmetrize: bool = Field(False, description="fine-tune the champion's exact left-right symmetric copy "
                             "(`automl symmetrize`: networks twice as wide, which this leg and the retrains on from "
                             "it use unless its ppo says otherwise)")
    ppo: dict[str, Any] = Field(default_factory=dict, description="PPO settings of this leg and the retrains on "
                                "from it, over the plan's (e.g. symmetry_augmentation, or a distillation's LR)")
    learning_rate: float | None = Field(None, gt=0, description="the LR this leg's round starts at, instead of the "
                                        "champion's × lr_multiplier (its retrains on go on at the LR it ended at)")
    schedule: Literal["fixed", "adaptive"] | None = Field(None, description="LR schedule of this leg and the "
                                                          "retrains on from it (None: the stage's warm-start rule's)")
    noise_std: float | None = Field(None, gt=0, description="reset the champion's action std once, at this leg's "
                                    "start: a converged std explores little (course-6's leg 6: 0.12 -> 0.2)")
    stop_steps: int | None = Field(None, gt=0, description="end this leg's run once it has trained this many env "
                                   "steps, as if its steps were done: the one key of a leg that may be amended "
                                   "while the leg runs (its training is unchanged)")
    from_previous_leg: bool = Field(False, description="start from the checkpoint the previous leg's run ended on, "
                                    "not the stage's best: legs that go on one after another, as a curriculum does "
                                    "(course-10's leg 1 climbed the levels faster than any run before it while its "
                                    "held-out finishes had not yet passed the champion's)")
    keep_levels: bool = Field(False, description="start this leg's worlds on the terrain levels its champion's "
                              "run ended on, not on levels 0..start_max_level (course-9's legs each re-climbed "
                              "from their start levels)")

    @model_validator(mode="after")
    def _one_start(self) -> "Leg":
        if self.distill and self.symmetrize:
            raise ValueError("a leg distils the champion or symmetrises it, not both")
        if self.learning_rate is not None and (self.lr_multiplier != 1.0 or self.distill):
            raise ValueError("a leg's learning_rate is where its round starts: not with lr_multiplier, nor with "
                             "distill (a distillation's LR is its ppo.learning_rate)")
        return self


def no_search_problem(stage: "Stage", mode: str = "stage") -> str | None:
    """Why a stage of 0 trials (no search) cannot run, else None: it continues its initial_checkpoint
    through its legs, so it needs one, no population, and a mode that retrains (not hp-search)."""
    if stage.trials > 0:
        return None
    if stage.initial_checkpoint is None or stage.population is not None or mode == "hp-search":
        return (f"stage {stage.name!r}: 0 trials (no search, --hp-trials 0) continues its initial_checkpoint through "
                "its legs: it needs one, no population, and --mode stage or full")
    return None


class Stage(FrozenFinite):
    name: str = Field(pattern=r"^[a-z0-9_]+$")
    env_id: str
    difficulty: float | None = Field(None, ge=0, le=1, description="course difficulty (terrain.difficulty)")
    env_overrides: dict[str, Any] = Field(default_factory=dict, description="for training and evaluation")
    train_overrides: dict[str, Any] = Field(default_factory=dict, description="training only (e.g. a spawn curriculum)")
    reward: str
    steps_per_trial: int = Field(gt=0)
    trials: int = Field(2, ge=0, description="search trials (0: no search; the initial checkpoint is the "
                        "champion the stage evaluates and its legs continue)")
    num_envs: int = Field(256, ge=1)
    search: dict[str, Param] = Field(default_factory=dict)
    warm_start: WarmStartRule | None = WarmStartRule()
    initial_checkpoint: str | None = Field(None, description="warm-start source when there is no previous "
                                           "champion (e.g. the shipped walker); relative to the repository root")
    promotion: Promotion = Promotion()
    budget_share: float = Field(gt=0)
    eval_episodes: int = Field(50, ge=1, description="held-out episodes of a trial's final evaluation")
    eval_every: int = Field(0, ge=0, description="iterations between intermediate evaluations (0: 4 per trial)")
    prune: bool = Field(True, description="stop a trial whose intermediate evaluations fall below the median of "
                        "earlier trials' (patiently, never in its first third); false: every trial runs to its end")
    plateau_patience: int = Field(0, ge=0, description="end a trial early once its intermediate evaluations (a "
                                  "running mean of 2) have not beaten their best for this many; it then completes as "
                                  "usual (final evaluation, re-evaluation, legs). 0: every trial runs its steps")
    trial_stop_steps: int | None = Field(None, gt=0, description="end each search trial once it has trained this "
                                         "many env steps, short of steps_per_trial; it then completes as usual. "
                                         "steps_per_trial is part of a trial's training (reward phases read it), "
                                         "this is not: it may be amended into a running campaign")
    top_k: int = Field(2, ge=1, description="trials re-evaluated on fresh seeds before naming a champion")
    reeval_episodes: int = Field(100, ge=1)
    reeval_peak: bool = Field(False, description="also re-evaluate each top trial's checkpoint with the best "
                              "intermediate evaluation (its peak), not only its final one; the better one counts")
    reeval_average: int = Field(0, ge=0, description="also re-evaluate the weight average of each top trial's last "
                                "this many checkpoints (0: none; at least 2 to average)")
    seed_params: tuple[dict[str, Any], ...] = Field((), description="parameter sets tried first (seed configs)")
    legs: tuple[Leg, ...] = Field((), description="retrain round k continues the champion with legs[k] (rounds "
                                  "past the last leg: plain retrains); promotion.patience bounds the rounds")
    population: Population | None = Field(None, description="population-based training in place of "
                                          "`trials` independent trials of `steps_per_trial`")

    @model_validator(mode="after")
    def _searchable(self) -> "Stage":
        if (why := no_search_problem(self)) is not None:
            raise ValueError(why)
        if len(self.legs) > self.promotion.patience:
            raise ValueError(f"{len(self.legs)} legs but promotion.patience {self.promotion.patience}: "
                             f"a leg past the patience never runs")
        for key in self.search:
            if key not in SEARCHABLE and not key.startswith("reward."):
                raise ValueError(f"search parameter {key!r} is not searchable; known: {', '.join(sorted(SEARCHABLE))}"
                                 ", or reward.<term> (a weight)")
        return self


class Execution(FrozenFinite):
    """Where a stage's trials run and how many at once (`automl --executor/--parallel/--ray-address`)."""

    executor: Literal["local", "ray"] = "local"
    parallel: int = Field(1, ge=1, le=64, description="trials of a stage running at once")
    cpus_per_trial: int | None = Field(None, ge=1, description="cores a trial owns (torch and mujoco.batch "
                                       "threads); default: this box's cores / parallel (local), 1 (ray)")
    gpus_per_trial: float = Field(0.0, ge=0, description="ray: GPUs a trial asks for (where the cluster has them)")
    ray_address: str | None = Field(None, description="ray: the cluster to join (e.g. 10.0.0.1:6379); None: "
                                    "RAY_ADDRESS, else a local one")
    archive_to: str | None = Field(None, description="a folder the orchestrator keeps an `automl archive` of the "
                                   "campaign in (`--archive-to`): renewed as checkpoints come, when a trial ends "
                                   "and when the campaign stops")
    archive_every_s: float = Field(600.0, ge=0, description="while trials run, renew the archive at most this often")


class Plan(FrozenFinite):
    name: str
    execution: Execution = Field(default_factory=Execution)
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

    def eval_env_overrides(self, stage: Stage) -> dict[str, Any]:
        """The env of the stage's held-out evaluations (trial scores, re-evaluation, promotion): its env
        overrides, in the engine its promotion rule names."""
        out = self.stage_env_overrides(stage)
        if stage.promotion.sim is not None:
            out["sim"] = {**out.get("sim", {}), "backend": stage.promotion.sim}
        return out

    def engine_env_overrides(self, stage: Stage, sim: str) -> dict[str, Any]:
        """The env of an engine screen: the stage's env overrides in engine `sim` at that engine's own
        default timing (the stage's other sim settings are the judged engine's, not this one's)."""
        return {**self.stage_env_overrides(stage), "sim": {"backend": sim}}

    def stage(self, name: str) -> Stage:
        for s in self.stages:
            if s.name == name:
                return s
        raise PlanError(f"plan {self.name!r} has no stage {name!r}; stages: {', '.join(s.name for s in self.stages)}")


def _first_error(err: ValidationError, source: str, prefix: str = "", known: tuple[str, ...] = ()) -> PlanError:
    """One line naming the source, the key (under prefix) and the value; `known`: the keys allowed
    where an unknown one was written."""
    e = first_error(err)
    key = ".".join(p for p in (prefix, e.key) if p)
    # cut: a stage-wide check's value is the whole stage, which would bury the one line
    got = e.got(limit=120) if key and e.type != "extra_forbidden" else ""
    hint = f"; known: {', '.join(known)}" if e.type == "extra_forbidden" and known else ""
    return PlanError(f"{source}: key {key!r}: {e.msg}{got}{hint}")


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
    from reward_library.yaml_files import YamlFileError, read_yaml

    try:
        data = read_yaml(path)
    except YamlFileError as err:
        raise PlanError(str(err)) from None
    if not isinstance(data, dict):
        raise PlanError(f"{path}: expected a mapping with name, stages, ...")
    try:
        plan = Plan.model_validate(data)
    except ValidationError as err:
        raise _first_error(err, str(path)) from None
    check_plan(plan, str(path))
    return plan


def check_plan(plan: Plan, source: str) -> None:
    """Everything a trial would find wrong, found before a campaign is written: references, the PPO
    defaults, each stage's env settings, and the train config of every searched value's ends."""
    check_references(plan, source)
    check_train_configs(plan, source)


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
        for key, reward in ((f"stages.{i}.reward", s.reward),
                            *((f"stages.{i}.legs.{j}.reward", leg.reward) for j, leg in enumerate(s.legs) if leg.reward)):
            try:
                load_variant(reward)
            except ValueError as err:
                raise PlanError(f"{source}: key '{key}': {err}") from None


def _search_points(stage: Stage) -> list[dict[str, Any]]:
    """Parameter sets that take every searched value to its ends (a range's low and high, every
    choice): all at their first value, then each moved alone (a full grid would grow as a product)."""
    values: dict[str, list] = {}
    for key, p in stage.search.items():
        if p.kind in ("float", "int"):
            cast = float if p.kind == "float" else int
            values[key] = [cast(p.low), cast(p.high)]
        else:
            values[key] = list(p.choices) if p.kind == "categorical" else [p.value]
    base = {k: v[0] for k, v in values.items()}
    return [base, *({**base, k: v} for k, vs in values.items() for v in vs[1:])]


def check_train_configs(plan: Plan, source: str) -> None:
    """The PPO defaults, each stage's env overrides (training and evaluation), reward.<term> names,
    seed parameters, and the TrainConfig each corner of the search space resolves to must all hold."""
    from reward_library.library import load_variant
    from starter_kit.config import EnvConfigError
    from starter_kit.registry import env_config, merge_overrides
    from starter_kit_schedule.trainer.config import PPOConfig
    from starter_kit_schedule.trials import train_config

    try:
        PPOConfig.model_validate(plan.ppo)
    except ValidationError as err:
        raise _first_error(err, source, "ppo", tuple(PPOConfig.model_fields)) from None
    for i, s in enumerate(plan.stages):
        at = f"{source}: key 'stages.{i}"
        terms = load_variant(s.reward).terms
        for key in s.search:
            if key.startswith("reward.") and key.removeprefix("reward.") not in terms:
                raise PlanError(f"{at}.search.{key}': reward variant {s.reward!r} has no term "
                                f"{key.removeprefix('reward.')!r}; terms: {', '.join(terms)}")
        for j, params in enumerate(s.seed_params):
            if unknown := [k for k in params if k not in s.search]:
                raise PlanError(f"{at}.seed_params.{j}.{unknown[0]}': not a search parameter of the stage; "
                                f"searched: {', '.join(s.search) or '(none)'}")
            for k, v in params.items():
                dim = s.search[k]
                if dim.kind != "fixed" and dim.inside(v) != v:
                    allowed = f"one of {list(dim.choices)}" if dim.kind == "categorical" else f"{dim.low} … {dim.high}"
                    raise PlanError(f"{at}.seed_params.{j}.{k}': {v!r} is outside its search ({allowed})")
        env = plan.stage_env_overrides(s)
        for key, overrides in (("env_overrides", env), ("train_overrides", merge_overrides(env, s.train_overrides))):
            try:
                env_config(s.env_id, **overrides)
            except EnvConfigError as err:
                raise PlanError(f"{at}.{key}': {err}") from None
        points = _search_points(s)
        for j, leg in enumerate(s.legs):  # its env, its PPO keys, then its round: the champion continued
            try:
                leg_env = env_config(s.env_id, **merge_overrides(merge_overrides(env, s.train_overrides),
                                                                 leg.train_overrides))
            except EnvConfigError as err:
                raise PlanError(f"{at}.legs.{j}.train_overrides': {err}") from None
            if leg.from_previous_leg and j == 0:
                raise PlanError(f"{at}.legs.0.from_previous_leg': leg 0 has no leg before it (it continues the "
                                f"stage's best)")
            if leg.keep_levels and getattr(leg_env.terrain, "levels", None) is None:
                raise PlanError(f"{at}.legs.{j}.keep_levels': the leg trains without terrain levels "
                                f"(train_overrides.terrain.levels): there are none to keep")
            try:
                PPOConfig.model_validate({**plan.ppo, **leg.ppo})
            except ValidationError as err:
                raise _first_error(err, source, f"stages.{i}.legs.{j}.ppo", tuple(PPOConfig.model_fields)) from None
            try:  # a stand-in path and LR
                train_config(plan, s, {**points[0], LEG_KEY: j}, seed=0, steps=leg.steps or s.steps_per_trial,
                             run_dir=Path("."), deadline_s=None, warm_checkpoint=Path("warm_start.pt"),
                             warm_base_lr=1e-4, retrain=True)
            except (ValueError, TypeError) as err:
                why = first_error(err).line() if isinstance(err, ValidationError) else str(err)
                raise PlanError(f"{at}.legs.{j}' ({s.name}): its train config is invalid: {why}") from None
        for params in [*points, *({**points[0], **p} for p in s.seed_params)]:
            try:  # a stand-in warm-start path: only the warm start's LR is checked here
                train_config(plan, s, params, seed=0, steps=s.steps_per_trial, run_dir=Path("."),
                             deadline_s=None, warm_checkpoint=Path("warm_start.pt"), warm_base_lr=None)
            except (ValueError, TypeError) as err:  # pydantic's ValidationError, or a weight that is no number
                shown = ", ".join(f"{k}={v!r}" for k, v in params.items())
                why = first_error(err).line() if isinstance(err, ValidationError) else str(err)
                raise PlanError(f"{at}' ({s.name}): its train config is invalid"
                                + (f" at {shown}" if shown else "") + f": {why}") from None


REPO_ROOT = Path(__file__).resolve().parent.parent


def resolve_checkpoint(path: str) -> Path:
    p = Path(path)
    return p if p.is_absolute() else REPO_ROOT / p


def plan_from_json(data: dict, source: str = "the plan stored with the campaign") -> Plan:
    """The plan snapshot stored with a campaign (resume reads this, never the file again)."""
    try:
        return Plan.model_validate(data)
    except ValidationError as err:
        raise _first_error(err, source) from None
