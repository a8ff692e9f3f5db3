"""`automl train`, `automl eval`, `automl rank`, `automl play`: one training run, held-out evaluation,
ranking a run's checkpoints, a video."""

from __future__ import annotations

import contextlib
import json
import time
from pathlib import Path
from typing import Optional

import typer
from pydantic import ValidationError
from rich.table import Table

from starter_kit.validation import first_error
from starter_kit_schedule.cli.common import (UserError, app, console, progress_bar, read_json_object, stop_on_signals,
                                             user_errors)


def parse_sets(sets: list[str]) -> dict:
    """`KEY.SUB=VALUE` pairs (values read as YAML) → a nested dict to merge into a config."""
    from reward_library.yaml_files import YamlFileError, load_yaml

    out: dict = {}
    for item in sets:
        key, sep, raw = item.partition("=")
        if not sep or not key or any(not part for part in key.split(".")):
            raise UserError(f"--set {item!r}: expected KEY=VALUE, e.g. ppo.min_noise_std=0.2")
        try:
            value = load_yaml(raw, f"--set {item!r}")
        except YamlFileError as err:
            raise UserError(f"{err} (the value is read as YAML)") from None
        *parents, leaf = key.split(".")
        node = out
        for part in parents:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise UserError(f"--set {item!r}: {part!r} was already set to a value")
        node[leaf] = value
    return out


# The named flags are shorthands for TrainConfig keys: they and `--set` are one override, a key given
# twice is an error, and what may go with what is the config's rule (TrainConfig), not the command's.
FLAG_KEYS = {"--env": "env_id", "--steps": "total_steps", "--seed": "seed", "--num-envs": "num_envs",
             "--reward": "reward", "--run-dir": "run_dir", "--deadline-minutes": "deadline_s",
             "--warm-start": "warm_start.checkpoint", "--lr": "warm_start.learning_rate",
             "--freeze-normalizer": "warm_start.freeze_normalizer", "--schedule": "warm_start.schedule",
             "--distill-from": "distill.teacher"}


def with_flags(sets: dict, flags: dict[str, object]) -> dict:
    """`sets` with each given flag's key added; a key that `--set` gave too is an error."""
    out = json.loads(json.dumps(sets))  # a deep copy of plain data
    for flag, value in flags.items():
        if value is None:
            continue
        *parents, leaf = FLAG_KEYS[flag].split(".")
        node = out
        for part in parents:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise UserError(f"{flag} sets {FLAG_KEYS[flag]}, but --set gave {part} a value")
        if leaf in node:
            raise UserError(f"{flag} and --set {FLAG_KEYS[flag]}={node[leaf]} both set {FLAG_KEYS[flag]}: give it once")
        node[leaf] = str(value) if isinstance(value, Path) else value
    return out


def _load_train_config(path: Path | None, sets: dict | None = None):
    """TrainConfig from an optional YAML file with the overrides merged over it; errors name the file,
    the key, and the flag that sets it. Returns the config and whether a run folder was given."""
    from reward_library.yaml_files import read_yaml
    from starter_kit.registry import merge_overrides
    from starter_kit_schedule.trainer.config import TrainConfig

    data: dict = {}
    if path is not None:
        if not path.is_file():
            raise UserError(f"config file {path} does not exist")
        data = read_yaml(path) or {}
        if not isinstance(data, dict):
            raise UserError(f"{path}: expected a mapping of train config keys")
    data = merge_overrides(data, sets or {})
    try:
        return TrainConfig.model_validate(data), "run_dir" in data
    except ValidationError as err:
        fe = first_error(err)
        named = [f for f, key in FLAG_KEYS.items() if key == fe.key or (not fe.key and key in fe.msg)]
        hint = f" ({', '.join(named)} {'sets it' if len(named) == 1 else 'set them'})" if named else ""
        raise UserError(f"{path or 'train config'}: {fe.line()}{hint}") from None


def _check_train_inputs(cfg, fresh: bool) -> None:
    """What the trainer would refuse after it has built its worlds (or, for a warm start with a bad
    checkpoint, trained with): reward variant and weights, env id and overrides, the checkpoints the
    run reads, and a run folder that is a folder. Checked before anything is built or written."""
    from reward_library.library import load_variant
    from starter_kit.registry import env_config
    from starter_kit_schedule.trainer.checkpoint import check_references, load_checkpoint
    from starter_kit_schedule.trainer.trainer import with_weights

    with_weights(load_variant(cfg.reward), cfg.reward_weights)
    env_config(cfg.env_id, **cfg.env_overrides)
    reads = [cfg.distill.teacher] if cfg.distill is not None else []
    if fresh and cfg.warm_start is not None:  # a resume goes on from its own checkpoint, not the warm start
        reads.append(cfg.warm_start.checkpoint)
    for path in reads:
        check_references(load_checkpoint(path)[0], path, cfg.env_id, reward=False)
    run_dir = Path(cfg.run_dir)
    if run_dir.exists() and not run_dir.is_dir():
        raise UserError(f"--run-dir {run_dir} is a file, not a folder")


@app.command()
@user_errors
def train(
    env: Optional[str] = typer.Option(None, help="env id (default: the config's, else stage 1)"),
    steps: Optional[int] = typer.Option(None, help="env steps to train for, all worlds together"),
    seed: Optional[int] = typer.Option(None, help="training seed (evaluation seeds never overlap it)"),
    num_envs: Optional[int] = typer.Option(None, help="parallel worlds"),
    reward: Optional[str] = typer.Option(None, help="reward-library variant"),
    config: Optional[Path] = typer.Option(None, help="YAML TrainConfig; flags override its keys"),
    run_dir: Optional[Path] = typer.Option(None, help="default: runs/train/<env>-<reward>-s<seed>-<time>"),
    deadline_minutes: Optional[float] = typer.Option(None, help="wall-clock budget; stops cleanly and saves"),
    warm_start: Optional[Path] = typer.Option(None, help="checkpoint to warm-start from (actor, critic, normaliser)"),
    lr: Optional[float] = typer.Option(None, help="learning rate of the warm start (a warm start needs one)"),
    freeze_normalizer: Optional[bool] = typer.Option(None, "--freeze-normalizer/--no-freeze-normalizer",
                                                     help="warm start: keep the observation normaliser fixed "
                                                          "[default: no]"),
    schedule: Optional[str] = typer.Option(None, help="warm start LR schedule: fixed (keeps --lr) or adaptive (KL "
                                                      "target) [default: fixed]"),
    distill_from: Optional[Path] = typer.Option(None, help="teacher checkpoint: train a fresh actor and critic of "
                                                "this config's sizes to copy it (DAgger) instead of running PPO"),
    resume: Optional[Path] = typer.Option(None, help="resume an interrupted run folder (only --deadline-minutes "
                                          "may go with it: a new wall-clock budget from now)"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help="KEY=VALUE config override, dotted for nested keys "
                                             "(ppo.min_noise_std=0.2, env_overrides.termination.episode_seconds=10)"),
) -> None:
    """Train a PPO policy; writes checkpoints, TensorBoard logs and the resolved config to a run folder.

    Settings come from --config, then --set KEY=VALUE and the named flags (each a shorthand for one
    config key: --lr is warm_start.learning_rate); a key given twice is an error."""
    from starter_kit_schedule.trainer.trainer import Trainer

    flags = {"--env": env, "--steps": steps, "--seed": seed, "--num-envs": num_envs, "--reward": reward,
             "--run-dir": run_dir, "--warm-start": warm_start, "--lr": lr, "--freeze-normalizer": freeze_normalizer,
             "--schedule": schedule, "--distill-from": distill_from,
             "--deadline-minutes": None if deadline_minutes is None else deadline_minutes * 60}
    if resume is not None:
        resolved = resume / "resolved_config.json"
        if not resolved.is_file():
            raise UserError(f"--resume {resume}: no resolved_config.json there (not a run folder)")
        from starter_kit_schedule.trainer.checkpoint import load_checkpoint
        from starter_kit_schedule.trainer.config import TrainConfig

        changing = [flag for flag, value in (*flags.items(), ("--config", config), ("--set", set_))
                    if value is not None and flag != "--deadline-minutes"]
        if changing:
            raise UserError(f"--resume {resume} continues the run as it was configured; {', '.join(changing)} "
                            "would change it (only --deadline-minutes may go with --resume)")
        stored = read_json_object(resolved, f"--resume {resume}").get("train")
        if not isinstance(stored, dict):
            raise UserError(f"--resume {resume}: {resolved} has no 'train' object (the run's config); "
                            "it is incomplete or not written by `automl train`")
        if deadline_minutes is not None:  # not part of the config hash: a new budget, the same run
            stored["deadline_s"] = deadline_minutes * 60
        try:
            cfg = TrainConfig.model_validate(stored)
        except ValidationError as err:
            raise UserError(f"--resume {resume}: {resolved} {first_error(err).line('train')}") from None
        load_checkpoint(resume / "checkpoints" / "latest.pt")  # there, and its metadata sound
        _check_train_inputs(cfg, fresh=False)
        trainer = Trainer(cfg, resume=True)
    else:
        cfg, named_run_dir = _load_train_config(config, with_flags(parse_sets(set_ or []), flags))
        if not named_run_dir:
            cfg = cfg.model_copy(update={"run_dir": Path("runs/train") / f"{cfg.env_id}-{cfg.reward}-s{cfg.seed}-"
                                                                          f"{time.strftime('%Y%m%d-%H%M%S')}"})
        if (Path(cfg.run_dir) / "checkpoints" / "latest.pt").exists():
            raise UserError(f"run folder {cfg.run_dir} already holds a run; use --resume {cfg.run_dir} or another "
                            "--run-dir")
        _check_train_inputs(cfg, fresh=True)
        trainer = Trainer(cfg)
    console.print(f"run folder: {cfg.run_dir}  (tensorboard --logdir {cfg.run_dir})")
    for change in trainer.warm_start_control_changes:
        console.print(f"warning: the warm start changes the control law ({change}): the checkpoint's outputs "
                      "now mean other joint targets")
    with progress_bar() as bar:
        task = bar.add_task("train", total=cfg.iterations, completed=trainer.iteration, rate="", extra="")

        def on_progress(p):
            extra = f"R {p.mean_reward:.1f}" if p.mean_reward is not None else ""
            if p.success_rate is not None:
                extra += f"  centre {p.success_rate:.0%}"
            bar.update(task, completed=p.iteration, rate=f"{p.steps_per_s:,.0f} steps/s", extra=extra)
            if not console.is_terminal:  # a log file gets a plain line per callback instead of a live bar
                print(f"it {p.iteration}/{p.total_iterations} steps {p.env_steps:,} {p.steps_per_s:,.0f}/s "
                      f"lr {p.learning_rate:.2e} {extra} wall {p.wall_s:.0f}s", flush=True)
            return stop.requested

        with stop_on_signals() as stop:
            result = trainer.learn(on_progress)
    ended = "interrupted" if stop.requested else result.stopped
    console.print(f"{ended}: {result.iterations} iterations, {result.env_steps:,} env steps in "
                  f"{result.wall_s / 60:.1f} min; checkpoint {result.checkpoint}")
    if stop.requested:
        console.print(f"continue with: automl train --resume {cfg.run_dir}")
        raise typer.Exit(128 + stop.signum)
    if result.stopped == "diverged":
        console.print("[red]training diverged (NaN loss or weights); the last good checkpoint is kept[/red]")
        raise typer.Exit(1)


SIM_HELP = "physics engine: mujoco, or motrixsim (the judges' engine, stepped with their timing)"
ENV_SET_HELP = ("KEY=VALUE env override for these episodes, dotted (termination.episode_seconds=3 with "
                "curriculum.facing_away_share=1.0 probes the launch that fails)")


def checked_checkpoint(path: Path, env: str | None, overrides: dict | None = None, reward: bool = True):
    """A checkpoint's metadata and the env it will run in, checked before any work starts: the env id
    and reward variant it names (errors say they came from it), the settings its policy needs, and
    the caller's env overrides. Returns (meta, env config)."""
    from starter_kit_schedule.trainer.checkpoint import check_references, load_checkpoint
    from starter_kit_schedule.trainer.evaluate import eval_env_config

    meta = load_checkpoint(path)[0]
    check_references(meta, path, env, reward)
    return meta, eval_env_config(meta, env, overrides or {})


def _overrides_note(overrides: dict) -> str:
    """Title suffix for an evaluation run under --set: its numbers are not the official env's."""
    if not overrides:
        return ""
    return " with " + json.dumps(overrides, separators=(",", ":"))


def _or_dash(value: float | None, template: str) -> str:
    """template.format(value), or "—" for a value that was not measured (None)."""
    return "—" if value is None else template.format(value)


def _eval_table(r) -> Table:
    from starter_kit_schedule.trainer.evaluate import FALL_PHASES

    t = Table(title=f"{r.env_id}: {r.episodes} held-out episodes (seed {r.seed}) of {r.checkpoint}"
              + _overrides_note(r.env_overrides) + (", played in the mirror" if r.mirrored else "")
              + f"\nsimulator {r.simulator}")
    t.add_column("metric")
    t.add_column("value", justify="right")
    pct = lambda v: f"{v:.1%}"  # noqa: E731
    sec = lambda v: _or_dash(v, "{:.2f} s")  # noqa: E731
    centre = r.course is None  # stage 1's centre: a course env's route is the course table's
    phases = FALL_PHASES if centre else FALL_PHASES[:2]  # a route has no "after the centre"
    rows = []
    if centre:
        rows += [("reached inner fence", pct(r.reach_inner_fence_rate)), ("reached centre", pct(r.reach_centre_rate))]
    rows += [("fell", pct(r.fall_rate)),
             ("  dogs: " + " / ".join(p.replace("_", " ").replace("start up", "start-up") for p in phases),
              " / ".join(str(r.falls_by_phase.get(k, 0)) for k in phases)),
             ("  dogs: target to their left / right at spawn",
              " / ".join(str(r.falls_by_turn_side.get(k, 0)) for k in ("left", "right"))),
             ("out of bounds", pct(r.out_of_bounds_rate))]
    if r.falls_by_cause:  # empty in evaluations stored before it
        rows.insert(-1, ("  falls by cause: " + " / ".join(k.replace("_", " ") for k in r.falls_by_cause),
                         " / ".join(str(n) for n in r.falls_by_cause.values())))
    if centre:
        rows += [("time to centre: mean", sec(r.time_to_centre_mean)), ("  median", sec(r.time_to_centre_p50)),
                 ("  90th percentile", sec(r.time_to_centre_p90)), ("  max", sec(r.time_to_centre_max)),
                 ("speed on arriving: median / 90th percentile",
                  " / ".join(_or_dash(v, "{:.2f} m/s") for v in (r.arrival_speed_p50, r.arrival_speed_p90))),
                 ("off the spot at the time limit (arrived and stood): median / 90th pct / max",
                  " / ".join(_or_dash(v, "{:.2f} m") for v in (r.stand_end_distance_p50, r.stand_end_distance_p90,
                                                              r.stand_end_distance_max)))]
    rows += [("diverged (not scored)", str(r.diverged_episodes)), ("mean return", f"{r.mean_return:.1f}")]
    if r.official is not None:
        o = r.official
        rows += [(f"official score ({o.rounds} rounds of {o.dogs_per_round} dogs)", f"mean {o.mean:.2f} / {o.max_points}"),
                 ("  worst round", f"{o.worst} / {o.max_points}")]
    for k, v in rows:
        t.add_row(k, v)
    return t


def _course_table(r) -> Table | None:
    """Stage-2 points: the official score, each item's earn rate (before voiding) and where dogs fell."""
    c = r.course
    if c is None:
        return None
    t = Table(title=f"course sections {', '.join(map(str, c.sections))}: official score ({r.simulator})")
    t.add_column("metric")
    t.add_column("value", justify="right")
    t.add_row("points: mean / worst / best", f"{c.mean:.2f} / {c.worst} / {c.best} of {c.max_points}")
    for section, mean in c.section_means.items():
        t.add_row(f"  section {section}", f"{mean:.2f}")
    t.add_row("finished the route", f"{c.finish_rate:.1%}")
    t.add_row("voided (a fall or out of bounds)", f"{c.voided_rate:.1%}")
    for item, rate in c.item_rates.items():
        t.add_row(f"  earned {item.replace('_', ' ')}", f"{rate:.1%}")
    if c.falls_by_element:
        t.add_row("falls and exits by where the dog was",
                  ", ".join(f"{name.replace('_', ' ')} {n}" for name, n in c.falls_by_element.items()))
    return t


SHOWN_FAILURES = 10


def _failure_table(r) -> Table | None:
    """The first failed episodes, so a fall can be placed without a rerun (--json lists them all)."""
    if not r.failures:
        return None
    more = len(r.failures) - SHOWN_FAILURES
    t = Table(title="falls and out-of-bounds episodes" + (f" (first {SHOWN_FAILURES}; {more} more in --json)"
                                                         if more > 0 else ""))
    for col in ("episode", "world", "ended", "cause", "phase", "at", "spawn x, y, yaw", "target at", "closest", "final",
                "arrived at"):
        t.add_column(col, justify="right")
    for f in r.failures[:SHOWN_FAILURES]:
        t.add_row(str(f.episode), str(f.world), f.kind, (f.cause or "").replace("_", " "), f.phase.replace("_", " "),
                  f"{f.at_s:.2f} s",
                  f"{f.spawn_x:.2f}, {f.spawn_y:.2f}, {f.spawn_yaw:.2f}",
                  _or_dash(f.spawn_heading_error, "{:+.2f} rad"),
                  f"{f.min_distance:.2f} m",
                  f"{f.final_distance:.2f} m", _or_dash(f.arrival_speed, "{:.2f} m/s"))
    return t


STAGE_HELP = ("CAMPAIGN/STAGE: as that stage judges its candidates (its env and overrides, its judged engine, its "
              "re-evaluation episodes)")
STAGE_DB_HELP = "with --stage: the campaign database (default: sqlite:///runs/automl.db, or $MOTRIX_DB)"


@app.command("eval")
@user_errors
def eval_cmd(
    checkpoint: Path = typer.Option(..., help="checkpoint file (.pt)"),
    env: Optional[str] = typer.Option(None, help="env id (default: the one it was trained on)"),
    episodes: Optional[int] = typer.Option(None, min=1, help="default: 1000, or the --stage's re-evaluation "
                                           "episodes"),
    seed: Optional[int] = typer.Option(None, min=0, help="held-out evaluation seed (default: 0, or the --stage's "
                                       "re-evaluation seed)"),
    as_json: bool = typer.Option(False, "--json", help="print the evaluation as one JSON object"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help=ENV_SET_HELP),
    mirror: bool = typer.Option(False, "--mirror", help="play the policy in the left-right mirror: a lopsided "
                                "policy's falls change side with it, an asymmetry of the physics' do not"),
    sim: Optional[str] = typer.Option(None, help=SIM_HELP + " (default: mujoco, or the --stage's judged engine; "
                                      "another engine with --stage: as its engine screen runs it)"),
    stage: Optional[str] = typer.Option(None, help=STAGE_HELP + ": a paired comparison with its candidates"),
    db: Optional[str] = typer.Option(None, help=STAGE_DB_HELP),
) -> None:
    """Evaluate a checkpoint on held-out seeds with deterministic actions."""
    if stage is None:
        _no_db_without_stage(db)
        run_eval(checkpoint, env, 1000 if episodes is None else episodes, 0 if seed is None else seed, as_json,
                 set_ or [], mirror, sim or "mujoco")
        return
    judging, overrides = _judged_as_stage(stage, db, env, sim, set_ or [])
    run_eval(checkpoint, judging.env_id, judging.episodes if episodes is None else episodes,
             judging.seed if seed is None else seed, as_json, [], mirror, judging.sim, base_overrides=overrides)


def _no_db_without_stage(db: str | None) -> None:
    if db is not None:
        raise UserError("--db names the database of a --stage: give --stage CAMPAIGN/STAGE too")


def _judged_as_stage(stage: str, db: str | None, env: str | None, sim: str | None, sets: list[str]):
    """--stage: how the campaign's stage judges (stage_judging), and its env overrides with --set on top."""
    from starter_kit.registry import merge_overrides
    from starter_kit_schedule.cli.common import open_store
    from starter_kit_schedule.stage_judging import stage_judging

    if env is not None:
        raise UserError(f"--env {env}: a --stage names its own env; leave --env out")
    if sim is not None:
        sim_overrides(sim, {})  # an unknown engine is refused before the database is opened
    extra = parse_sets(list(sets))
    judging = stage_judging(open_store(db, readonly=True), stage, sim)
    return judging, merge_overrides(judging.env_overrides, extra)



def sim_overrides(sim: str, overrides: dict) -> dict:
    """--sim NAME as the env override sim.backend (under any --set sim.* keys)."""
    from starter_kit.physics import BACKENDS
    from starter_kit.registry import merge_overrides

    if sim not in BACKENDS:
        raise UserError(f"--sim {sim!r}: known: {', '.join(BACKENDS)}")
    return merge_overrides(overrides, {"sim": {"backend": sim}}) if sim != "mujoco" else overrides


def run_eval(checkpoint: Path, env: str | None, episodes: int = 1000, seed: int = 0, as_json: bool = False,
             sets: list[str] = (), mirror: bool = False, sim: str = "mujoco", base_overrides: dict | None = None) -> None:
    """The body of `automl eval`, shared with `automl --mode eval` (a command is never called as a function:
    typer's option defaults are not values). base_overrides: env overrides under --set (a --stage's)."""
    from starter_kit_schedule.trainer.evaluate import evaluate

    if episodes < 1:
        raise UserError(f"--episodes must be at least 1, got {episodes}")
    if seed < 0:
        raise UserError(f"--seed must be at least 0, got {seed}")
    overrides = sim_overrides(sim, base_overrides if base_overrides is not None else parse_sets(list(sets)))
    checked_checkpoint(checkpoint, env, overrides)
    if as_json:
        result = evaluate(checkpoint, env, episodes=episodes, seed=seed, env_overrides=overrides, mirror=mirror)
        typer.echo(result.model_dump_json())
        return
    with progress_bar() as bar:
        task = bar.add_task("eval", total=episodes, rate="episodes", extra="")
        result = evaluate(checkpoint, env, episodes=episodes, seed=seed, env_overrides=overrides, mirror=mirror,
                          progress=lambda n: bar.update(task, completed=n))
    console.print(_eval_table(result))
    if (course := _course_table(result)) is not None:
        console.print(course)
    if (failed := _failure_table(result)) is not None:
        console.print(failed)
    if result.missed_centre:
        shown = ", ".join(f"{f.episode} ({f.final_distance:.2f} m off{_lying(f)})" for f in result.missed_centre[:SHOWN_FAILURES])
        console.print(f"timed out short of the centre: episode {shown}" + (" …" if len(result.missed_centre) > SHOWN_FAILURES else "")
                      + " (--json lists them with their spawns)")


def _lying(miss) -> str:
    """A stalled dog's base height, said only when it is down (the walkers stand at ~0.27 m)."""
    from starter_kit_schedule.trainer.evaluate import lying_down

    return f", lying with its base {miss.final_base_height:.2f} m up" if lying_down(miss) else ""


def _saved_iterations(run_dir: Path) -> dict[int, Path]:
    folder = run_dir / "checkpoints"
    found = {}
    for path in folder.glob("model_*.pt"):
        try:
            found[int(path.stem.split("_", 1)[1])] = path
        except ValueError:
            continue  # a hand-named copy, not one of the trainer's
    if not found:
        raise UserError(f"--run-dir {run_dir}: no model_<iteration>.pt in {folder} (not a training run folder?)")
    return found


@app.command()
@user_errors
def rank(
    run_dir: Path = typer.Option(..., help="training run folder (holds checkpoints/model_*.pt)"),
    last: int = typer.Option(6, min=1, help="how many checkpoints to evaluate, counted back from the newest"),
    every: int = typer.Option(1, min=1, help="take every n-th saved checkpoint"),
    env: Optional[str] = typer.Option(None, help="env id (default: the one each was trained on)"),
    episodes: int = typer.Option(200, min=1),
    seed: int = typer.Option(0, min=0, help="held-out evaluation seed, the same for every checkpoint"),
    as_json: bool = typer.Option(False, "--json", help="print the ranking as one JSON object"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help=ENV_SET_HELP),
) -> None:
    """Evaluate a run's checkpoints on the same held-out episodes and rank them (fewest falls, then
    most dogs at the target, then fastest): the training curve is no guide to the best one."""
    from starter_kit_schedule.decisions import checkpoint_rank_key, pick_checkpoints
    from starter_kit_schedule.trainer.evaluate import evaluate

    saved = _saved_iterations(run_dir)
    chosen = pick_checkpoints(list(saved), last, every)
    overrides = parse_sets(set_ or [])
    for it in chosen:
        checked_checkpoint(saved[it], env, overrides)
    results = []
    with contextlib.nullcontext() if as_json else progress_bar() as bar:  # --json keeps stdout to the JSON
        task = None if bar is None else bar.add_task("rank", total=len(chosen) * episodes, rate="episodes", extra="")
        for k, it in enumerate(chosen):
            show = None if bar is None else (lambda n, d=k * episodes: bar.update(task, completed=d + n))
            results.append(evaluate(saved[it], env, episodes=episodes, seed=seed, env_overrides=overrides,
                                    progress=show))
    reach = lambda r: r.course.finish_rate if r.course else r.reach_centre_rate  # noqa: E731  (course: finished)
    ranked = sorted(results, key=lambda r: checkpoint_rank_key(r.fall_rate, reach(r), r.time_to_centre_mean))
    if as_json:
        typer.echo(json.dumps({"best": ranked[0].checkpoint, "ranked": [r.model_dump(mode="json") for r in ranked]}))
        return
    t = Table(title=f"{run_dir}: {len(results)} checkpoints × {episodes} held-out episodes (seed {seed}), best first"
              + _overrides_note(overrides))
    for col in ("checkpoint", "trained env steps", "reached", "fell", "time to centre", "official mean / worst"):
        t.add_column(col, justify="left" if col == "checkpoint" else "right")
    for r in ranked:
        t.add_row(Path(r.checkpoint).name, f"{r.trained_env_steps:,}", f"{reach(r):.1%}", f"{r.fall_rate:.1%}",
                  _or_dash(r.time_to_centre_mean, "{:.2f} s"),
                  "—" if r.official is None else f"{r.official.mean:.2f} / {r.official.worst}")
    console.print(t)
    console.print(f"best: {ranked[0].checkpoint}")


@app.command()
@user_errors
def play(
    checkpoint: Path = typer.Option(..., help="checkpoint file (.pt)"),
    video: Path = typer.Option(Path("runs/videos/play.mp4"), help="MP4 to write"),
    env: Optional[str] = typer.Option(None, help="env id (default: the one it was trained on)"),
    seconds: float = typer.Option(10.0, min=0.1),
    seed: Optional[int] = typer.Option(None, min=0, help="held-out evaluation seed of the episode (default: 0, or "
                                       "the --stage's re-evaluation seed: its first episode)"),
    sim: Optional[str] = typer.Option(None, help=SIM_HELP + " (default: mujoco, or the --stage's judged engine)"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help=ENV_SET_HELP),
    stage: Optional[str] = typer.Option(None, help=STAGE_HELP),
    db: Optional[str] = typer.Option(None, help=STAGE_DB_HELP),
) -> None:
    """Render a checkpoint's policy to an MP4 (deterministic actions, robot-following camera)."""
    from starter_kit import make_env
    from starter_kit.render import record_episode
    from starter_kit_schedule.trainer.checkpoint import check_compatible
    from starter_kit_schedule.trainer.evaluate import eval_env_config, eval_env_seed
    from starter_kit_schedule.trainer.trainer import load_policy

    if stage is None:
        _no_db_without_stage(db)
        overrides, seed = sim_overrides(sim or "mujoco", parse_sets(list(set_ or []))), seed or 0
    else:
        judging, overrides = _judged_as_stage(stage, db, env, sim, set_ or [])
        env, overrides, seed = judging.env_id, sim_overrides(judging.sim, overrides), judging.seed if seed is None else seed
    checked_checkpoint(checkpoint, env, overrides, reward=False)  # a video needs no reward
    meta, policy = load_policy(checkpoint)
    cfg = eval_env_config(meta, env, overrides)
    sim = make_env(cfg.env_id, num_envs=1, seed=eval_env_seed(seed), config=cfg)
    check_compatible(meta, sim.observation_dims(), 12, sim.cfg.env_id, checkpoint)
    summary = record_episode(sim, policy, video, seconds=seconds)
    console.print(f"wrote {summary['path']} ({summary['frames']} frames); events: {summary['events']}; "
                  f"final distance {summary['final_distance']:.2f} m")


def _refuse_existing(out: Path) -> None:
    """Commands that write a checkpoint never replace a file the user has."""
    if out.exists():
        raise UserError(f"{out} exists; refusing to overwrite it")


@app.command()
@user_errors
def average(
    out: Path = typer.Option(..., help="where to write the averaged weights"),
    run_dir: Optional[Path] = typer.Option(None, help="training run folder (holds checkpoints/model_*.pt)"),
    last: int = typer.Option(8, min=2, help="how many checkpoints to average, counted back from the newest"),
    every: int = typer.Option(1, min=1, help="take every n-th saved checkpoint"),
    checkpoint: list[Path] = typer.Option([], help="instead of --run-dir: checkpoints to average (repeat; e.g. legs "
                                                  "warm-started from one checkpoint); the last one's config goes with the mean"),
) -> None:
    """Average the weights of a run's last checkpoints, or of the given ones, into one (SWA-style, or a
    soup of legs; differing observation normalisers are folded into the first layers, exactly). Evaluate the
    result like any checkpoint."""
    from starter_kit_schedule.decisions import pick_checkpoints
    from starter_kit_schedule.trainer.checkpoint import average_weights

    _refuse_existing(out)
    if (run_dir is None) == (not checkpoint):
        raise UserError("give --run-dir or --checkpoint (repeated), not both")
    if checkpoint:
        paths = checkpoint
    else:
        saved = _saved_iterations(run_dir)
        paths = [saved[it] for it in pick_checkpoints(list(saved), last, every)]
    path = average_weights(paths, out)
    console.print(f"wrote {path}: the mean of {', '.join(str(p) if checkpoint else p.name for p in paths)}")


@app.command()
@user_errors
def symmetrize(
    checkpoint: Path = typer.Option(..., help="the checkpoint whose policy to make left-right symmetric"),
    out: Path = typer.Option(..., help="where to write the symmetric copy"),
) -> None:
    """Make a policy exactly left-right symmetric: it acts as the mean of itself and its mirror image
    (`eval --mirror`), written as one MLP twice as wide (the critic likewise). A walker that launches
    better to one side than to the other then turns alike both ways. Evaluate, play or warm-start it
    like any checkpoint."""
    from starter_kit_schedule.trainer.symmetrize import symmetrize_weights

    _refuse_existing(out)
    path = symmetrize_weights(checkpoint, out)
    console.print(f"wrote {path} ({path.stat().st_size / 1024:.0f} KB): {checkpoint}, symmetrised")
