"""`automl lineage`: the training legs that made a checkpoint, and configs that replay them."""

from __future__ import annotations

import json
import shlex
import time
from pathlib import Path
from typing import Optional

import typer
import yaml
from rich.table import Table

from starter_kit_schedule.cli.common import UserError, app, console, fmt_seconds, user_errors


def _warm(cfg: dict) -> str:
    if cfg.get("distill"):
        return f"distilled, lr {cfg['ppo']['learning_rate']:g}"
    ws = cfg.get("warm_start")
    if ws is None:
        return "from scratch"
    frozen = ", normaliser frozen" if ws.get("freeze_normalizer") else ""
    return f"lr {ws['learning_rate']:g} {ws['schedule']}{frozen}"


def _table(chain) -> Table:
    table = Table(title="lineage, oldest first")
    for col in ("leg", "run folder", "reward", "seed", "warm start", "handed on", "env steps", "wall", "git"):
        table.add_column(col, justify="right" if col in ("leg", "seed", "env steps", "wall") else "left")
    for number, leg in enumerate(chain.legs, start=1):
        cfg = json.loads(leg.train_config_json)
        source = chain.sources[number - 1]
        if source == "git":  # a replaced or deleted file, read from the commit that kept it
            note = f" (from git {leg.checkpoint.split(':')[1][:8]})"
        else:
            note = " (found on disk)" if source == "disk" else ""
        made = f", mean of {len(leg.averaged_from)}" if leg.averaged_from else ""
        made += ", symmetrised" if leg.symmetrized_from else ""
        table.add_row(str(number), str(cfg.get("run_dir", "?")) + note, leg.reward_id.split("@")[0], str(leg.seed),
                      _warm(cfg), f"model_{leg.iteration:06d}{made}", f"{leg.env_steps / 1e6:.1f} M",
                      fmt_seconds(leg.train_wall_s), leg.git_revision)
    return table


@app.command("lineage")
@user_errors
def lineage_cmd(
    checkpoint: Path = typer.Option(..., help="checkpoint file (.pt)"),
    as_json: bool = typer.Option(False, "--json", help="print the legs as one JSON object"),
    replay: Optional[Path] = typer.Option(None, help="write one train config per leg into this new folder, "
                                                     "and the commands that re-run the chain"),
    replay_runs: Optional[Path] = typer.Option(None, help="run folders of the replay (default: runs/replay/<time>)"),
) -> None:
    """The chain of warm-started training legs that made a checkpoint: per leg its run, reward, seed,
    warm start, the checkpoint it handed on, steps and wall time; --replay writes configs to re-run it."""
    from starter_kit_schedule.trainer.lineage import lineage, replay_configs

    if replay is not None and replay.exists():
        raise UserError(f"--replay {replay} exists; refusing to write into it")
    chain = lineage(checkpoint)
    runs = None if replay is None else replay_configs(chain, replay_runs or Path("runs/replay") /
                                                       time.strftime("%Y%m%d-%H%M%S"))  # refuses before printing
    if as_json:
        typer.echo(json.dumps({"legs": [leg.model_dump(mode="json") for leg in chain.legs],
                               "sources": chain.sources, "gap": chain.gap}))
    else:
        console.print(_table(chain))
        known = [leg.train_wall_s for leg in chain.legs if leg.train_wall_s is not None]
        wall = ("training wall time not recorded" if not known else f"{sum(known) / 60:.0f} min of training wall time"
                + (f" in the {len(known)} legs that record it" if len(known) < len(chain.legs) else ""))
        console.print(f"{len(chain.legs)} legs, {sum(leg.env_steps for leg in chain.legs) / 1e6:.1f} M env steps, {wall}")
        console.print(f"starts from: {chain.gap}" if chain.gap else "starts from scratch")
    if replay is not None:
        replay.mkdir(parents=True)
        lines = ["#!/bin/sh", "# re-makes the chain leg by leg; bit for bit only at each leg's git revision and reward",
                 "# version, and only for legs that ran without a resume (a resume restarts the episodes)", "set -e"]
        for number, ((run_dir, cfg), leg) in enumerate(zip(runs, chain.legs), start=1):
            path = replay / f"leg{number:02d}.yaml"
            path.write_text(yaml.safe_dump(cfg, sort_keys=False))
            lines.append(f"# leg {number}: originally git {leg.git_revision}, reward {leg.reward_id}")
            lines.append(f".venv/bin/automl train --config {shlex.quote(str(path))} --run-dir {shlex.quote(run_dir)}")
        (replay / "replay.sh").write_text("\n".join(lines) + "\n")
        console.print(f"wrote {len(runs)} configs and {replay / 'replay.sh'}")
