"""`automl probe`: screen stage-1 walkers on launches toward a target behind them, side by side."""

from __future__ import annotations

import contextlib
import json
from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from starter_kit_schedule.cli.common import UserError, app, console, progress_bar, user_errors


def _check_stage1(checkpoint: Path, env: str | None) -> None:
    """Refuse a checkpoint the probe cannot play before any episode of any checkpoint runs."""
    from starter_kit_schedule.cli.training import checked_checkpoint

    cfg = checked_checkpoint(checkpoint, env)[1]
    if cfg.task.kind != "centre":
        raise UserError(f"--checkpoint {checkpoint}: runs in {cfg.env_id}, a {cfg.task.kind} task; the probe needs "
                        "a stage-1 env (walk to the centre), e.g. --env vbot_navigation_section001")


def _probe_table(columns: list[list], checkpoints: list[Path]) -> Table:
    """One column per checkpoint, one row per (seed, side) cell: every column holds the same cells in order."""
    t = Table(title=f"face-away probe: {columns[0][0].episodes} episodes per side and seed, every spawn with the "
                    "target behind; failures = falls + dogs lying down")
    t.add_column("seed / target at spawn")
    for c in checkpoints:
        t.add_column(str(c), justify="right")
    for row in zip(*columns):
        t.add_row(f"{row[0].seed} / {row[0].side}", *(f"{c.falls} + {c.lying}" for c in row))
    t.add_row("failures in all", *(f"{sum(c.failures for c in col)} of {sum(c.episodes for c in col)}" for col in columns))
    t.add_row("time to centre, mean of cells", *(_mean_time(col) for col in columns))
    return t


def _mean_time(cells: list) -> str:
    """The cells' mean times to the centre, over cells where some dog arrived."""
    times = [c.time_to_centre_mean for c in cells if c.time_to_centre_mean is not None]
    return f"{sum(times) / len(times):.2f} s" if times else "—"


@app.command()
@user_errors
def probe(
    checkpoint: list[Path] = typer.Option(..., help="checkpoint file (.pt); repeat it to compare walkers on the same episodes"),
    env: Optional[str] = typer.Option(None, help="stage-1 env id (default: the one each was trained on)"),
    seed: Optional[list[int]] = typer.Option(None, min=0, help="held-out evaluation seed; repeat it (default: 7 and 8)"),
    episodes: int = typer.Option(1000, min=1, help="per side and seed"),
    min_error: Optional[float] = typer.Option(None, min=0.0, max=3.1, help="rad: every spawn's |heading error| "
                                              "lies between this and π (default 2.5)"),
    seconds: Optional[float] = typer.Option(None, min=1.0, help="episode length (default 12 s: long enough to "
                                            "arrive from behind and stand a while)"),
    sim: str = typer.Option("mujoco", help="engine the launches run in (motrixsim: the judges', at their timing)"),
    as_json: bool = typer.Option(False, "--json", help="print the cells as one JSON object"),
) -> None:
    """Screen walkers on the launch their failures come from: every spawn facing away from the target,
    left and right apart. About four times as dense in failures as an official seed, and quicker."""
    from starter_kit_schedule.cli.training import sim_overrides
    from starter_kit_schedule.trainer.probe import PROBE_EPISODE_SECONDS, PROBE_MIN_ERROR, run_probe

    engine = sim_overrides(sim, {})  # an unknown engine: one line, before any episode
    seeds = seed or [7, 8]
    min_error = PROBE_MIN_ERROR if min_error is None else min_error
    seconds = PROBE_EPISODE_SECONDS if seconds is None else seconds
    for c in checkpoint:
        _check_stage1(c, env)
    columns = []
    per_checkpoint = len(seeds) * 2 * episodes
    with contextlib.nullcontext() if as_json else progress_bar() as bar:  # --json keeps stdout to the JSON
        task = None if bar is None else bar.add_task("probe", total=len(checkpoint) * per_checkpoint,
                                                     rate="episodes", extra="")
        for k, c in enumerate(checkpoint):
            show = None if bar is None else (lambda n, b=k * per_checkpoint: bar.update(task, completed=b + n))
            columns.append(run_probe(c, env, seeds, episodes, min_error=min_error, episode_seconds=seconds,
                                     progress=show, base_overrides=engine))
    if as_json:
        typer.echo(json.dumps({"cells": [c.model_dump(mode="json") for col in columns for c in col]}))
    else:
        console.print(_probe_table(columns, checkpoint))
