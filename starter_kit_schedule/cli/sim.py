"""`automl env ...` and `automl bench ...`: inspect, render and benchmark the simulation."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

import starter_kit
from starter_kit_schedule.cli.common import UserError, app, console, user_errors

env_app = typer.Typer(help="Inspect and render the simulated competition.", no_args_is_help=True)
bench_app = typer.Typer(help="Benchmarks, measured side by side in one run.", no_args_is_help=True)
app.add_typer(env_app, name="env")
app.add_typer(bench_app, name="bench")


def _policy(name: str, num_envs: int, seed: int):
    import numpy as np

    if name == "zero":
        return lambda obs: np.zeros((num_envs, 12))
    if name == "random":
        rng = np.random.default_rng(seed)
        return lambda obs: rng.uniform(-1, 1, (num_envs, 12))
    raise UserError(f"unknown policy {name!r}; known: zero, random")


def _sizes(text: str) -> list[int]:
    try:
        ns = [int(s) for s in text.split(",")]
    except ValueError:
        raise UserError(f"--sizes must be comma-separated integers, got {text!r}") from None
    if min(ns) < 1:
        raise UserError(f"--sizes must be positive, got {text!r}")
    return ns


@env_app.command("list")
def env_list() -> None:
    """The registered env ids."""
    for env_id in starter_kit.known_env_ids():
        typer.echo(env_id)


@env_app.command("render")
@user_errors
def env_render(
    env: str = typer.Option("vbot_navigation_section001", help="env id"),
    policy: str = typer.Option("zero", help="zero | random"),
    seconds: float = typer.Option(10.0, min=0.1),
    seed: int = 0,
    out: Path = typer.Option(Path("runs/videos/episode.mp4"), help="MP4 to write"),
) -> None:
    """Render one episode to an MP4 with a camera following the robot."""
    from starter_kit.render import record_episode

    sim = starter_kit.make_env(env, num_envs=1, seed=seed)
    summary = record_episode(sim, _policy(policy, 1, seed), out, seconds=seconds)
    typer.echo(f"wrote {summary['path']} ({summary['frames']} frames); events: {summary['events']}")


@env_app.command("topdown")
@user_errors
def env_topdown(
    env: str = typer.Option("vbot_navigation_section001", help="env id"),
    out: Path = typer.Option(Path("runs/arena.png")),
    size: int = typer.Option(900, min=64, max=1080),
) -> None:
    """A top-down PNG of the arena with a robot at its spawn."""
    from starter_kit.render import top_down_png

    sim = starter_kit.make_env(env, num_envs=1, seed=0)
    typer.echo(f"wrote {top_down_png(sim, out, width=size, height=size)}")


@env_app.command("flythrough")
@user_errors
def env_flythrough(
    env: str = typer.Option("vbot_navigation_long_course", help="env id"),
    seconds: float = typer.Option(12.0, min=1.0),
    out: Path = typer.Option(Path("runs/videos/flythrough.mp4")),
) -> None:
    """An MP4 of a camera gliding along the course from start to finish."""
    from starter_kit.render import flythrough

    sim = starter_kit.make_env(env, num_envs=1, seed=0)
    typer.echo(f"wrote {flythrough(sim, out, seconds=seconds)}")


@bench_app.command("env")
@user_errors
def bench_env(
    env: str = typer.Option("vbot_navigation_section001", help="env id"),
    sizes: str = typer.Option("64,256,1024", help="comma-separated numbers of worlds"),
    steps: int = typer.Option(200, min=10),
) -> None:
    """Full env step vs raw Batch.step physics on the same states, per number of worlds."""
    from starter_kit.bench import env_throughput

    ns = _sizes(sizes)
    starter_kit.env_config(env)  # an unknown env id is refused before any world is built
    table = Table(title=f"{env}: control steps/s (random actions ±0.3), {steps} steps")
    for col in ("worlds", "full env step", "raw physics", "ratio"):
        table.add_column(col, justify="right")
    for n in ns:
        row = env_throughput(env, n, steps=steps)
        table.add_row(str(n), f"{row.env_steps_per_s:,.0f}", f"{row.physics_steps_per_s:,.0f}", f"{row.ratio:.0%}")
        console.print(f"N={n}: env {row.env_steps_per_s:,.0f}/s, physics {row.physics_steps_per_s:,.0f}/s")
    console.print(table)


@bench_app.command("course")
@user_errors
def bench_course(
    num_envs: int = typer.Option(256, min=1),
    steps: int = typer.Option(200, min=10),
) -> None:
    """Full env step vs raw physics for every course env at one batch size."""
    from starter_kit.bench import env_throughput

    table = Table(title=f"course envs at N={num_envs}: control steps/s (random actions ±0.3), {steps} steps")
    for col in ("env", "full env step", "raw physics", "ratio"):
        table.add_column(col, justify="right")
    for env_id in [e for e in starter_kit.known_env_ids() if e != "vbot_navigation_section001"]:
        row = env_throughput(env_id, num_envs, steps=steps)
        table.add_row(env_id, f"{row.env_steps_per_s:,.0f}", f"{row.physics_steps_per_s:,.0f}", f"{row.ratio:.0%}")
        console.print(f"{env_id}: env {row.env_steps_per_s:,.0f}/s, physics {row.physics_steps_per_s:,.0f}/s")
    console.print(table)


@bench_app.command("timestep")
def bench_timestep(steps: int = typer.Option(600, min=50)) -> None:
    """What each physics step size costs and buys (the SimConfig.substeps choice)."""
    from starter_kit.bench import timestep_study

    table = Table(title="physics step study (control at 100 Hz)")
    for col in ("substeps", "physics dt", "PD every substep", "stand height m", "foot pen. p99 mm",
                "foot pen. max mm", "max |q̇| rad/s", "control steps/s"):
        table.add_column(col, justify="right")
    for r in timestep_study(steps=steps):
        table.add_row(str(r.substeps), f"{r.physics_dt:.4f}", str(r.pd_every_substep), f"{r.stand_height:.4f}",
                      f"{r.penetration_p99_mm:.1f}", f"{r.penetration_max_mm:.1f}", f"{r.max_joint_speed:.1f}",
                      f"{r.steps_per_s:,.0f}")
    console.print(table)


@bench_app.command("train")
@user_errors
def bench_train(
    sizes: str = typer.Option("256,1024", help="comma-separated numbers of worlds"),
    iterations: int = typer.Option(5, min=1),
    sim: list[str] = typer.Option(["mujoco"], help="engines to train in, each at its default timing, side by "
                                  "side; ratios are to the first (--sim mujoco --sim motrixsim)"),
    env: list[str] = typer.Option(["vbot_navigation_section001"], help="env ids, each measured in turn"),
    levels: int = typer.Option(0, min=0, help="course envs in MuJoCo: train on this many terrain levels "
                               "(0: none), the worlds spread over all of them"),
    symmetry: bool = typer.Option(False, "--symmetry", help="train with the symmetry augmentation, its mirror loss "
                                  "logged by rsl-rl (a second actor forward) and from the update's means, side by side"),
) -> None:
    """End-to-end PPO training steps/s beside env-only and raw physics steps/s, same run."""
    import starter_kit
    from starter_kit.physics import BACKENDS
    from starter_kit_schedule.trainer.bench import training_throughput

    ns = _sizes(sizes)
    unknown = [s for s in sim if s not in BACKENDS]
    if unknown:
        raise UserError(f"--sim: unknown engine {unknown[0]!r}; known: {', '.join(BACKENDS)}")
    if bad := [e for e in env if e not in starter_kit.known_env_ids()]:
        raise UserError(f"--env: unknown env id {bad[0]!r}; known: {', '.join(starter_kit.known_env_ids())}")
    if levels and (flat := [e for e in env if starter_kit.env_config(e).terrain.kind != "course"]):
        raise UserError(f"--levels: {flat[0]} has no course terrain to level; pick course envs")
    table = Table(title=f"training throughput (default PPO, {iterations} iterations of 24 steps per env"
                        + (f", {levels} terrain levels in MuJoCo" if levels else "") + ")")
    variants = [("rsl-rl's", True), ("the update's", False)] if symmetry else [("", False)]
    first_col = f"× {sim[0]}" + (", rsl-rl's mirror log" if symmetry else "")
    for col in ("env", "engine", *(("mirror loss logged from",) if symmetry else ()), "worlds", "training steps/s",
                first_col, "env-only steps/s", "raw physics steps/s", "time in env", "time in update"):
        table.add_column(col, justify="right")
    figure = lambda v: "—" if v is None else f"{v:,.0f}"  # noqa: E731
    for env_id in env:
        first: dict[int, float] = {}
        for n in ns:
            for engine in sim:
                for k, (log, rsl) in enumerate(variants):
                    r = training_throughput(n, iterations, env_id=env_id, backend=engine,
                                            levels=levels if engine == "mujoco" else 0, symmetry=symmetry,
                                            rsl_mirror_log=rsl, env_only=k == 0)
                    first.setdefault(n, r.train_steps_per_s)
                    table.add_row(env_id.removeprefix("vbot_navigation_"), engine, *((log,) if symmetry else ()),
                                  str(n), f"{r.train_steps_per_s:,.0f}", f"{r.train_steps_per_s / first[n]:.2f}",
                                  figure(r.env_steps_per_s), figure(r.physics_steps_per_s), f"{r.env_share:.0%}",
                                  f"{r.update_share:.0%}")
    console.print(table)
