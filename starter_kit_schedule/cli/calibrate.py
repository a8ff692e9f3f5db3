"""`automl bench sim`: candidate MuJoCo settings against MotrixSim, the judges' engine, in one run."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from starter_kit_schedule.cli.common import UserError, console, user_errors
from starter_kit_schedule.cli.sim import bench_app

PRETRAINED = Path(__file__).resolve().parent.parent / "pretrained" / "flat_walker_kit_fast.pt"


@bench_app.command("sim")
@user_errors
def bench_sim(
    checkpoint: Path = typer.Option(PRETRAINED, help="the walking policy of the divergence and fall columns"),
    worlds: int = typer.Option(32, min=1, help="walking worlds per setting"),
    seed: int = typer.Option(11, min=0),
    only: list[str] = typer.Option(None, help="only these candidates (names as listed; default: all)"),
) -> None:
    """Standing height, step response, walking divergence, falls and steps/s per MuJoCo setting,
    beside MotrixSim on the same states and actions."""
    from starter_kit_schedule.trainer.calibrate import CANDIDATES, calibration_study

    if not checkpoint.is_file():
        raise UserError(f"--checkpoint {checkpoint}: no such file")
    unknown = [c for c in only or () if c not in CANDIDATES]
    if unknown:
        raise UserError(f"--only {unknown[0]!r}: known: {'; '.join(CANDIDATES)}")
    rows = calibration_study(checkpoint, worlds, seed, {k: CANDIDATES[k] for k in only} if only else None)
    ref = rows[0]
    table = Table(title=f"MuJoCo settings against MotrixSim ({checkpoint.name}, {worlds} walking worlds, seed {seed})")
    for col in ("setting", "stand height m", "step response RMSE rad", "walk gap m (10 s)", "falls in 20 s",
                "steps/s (256 worlds)", "× MotrixSim speed"):
        table.add_column(col, justify="left" if col == "setting" else "right")
    for r in rows:
        table.add_row(r.name, f"{r.stand_height:.4f}", "—" if r.step_response_rmse is None else f"{r.step_response_rmse:.4f}",
                      "—" if r.walk_divergence_m is None else f"{r.walk_divergence_m:.3f}", f"{r.falls} / {r.walkers}",
                      f"{r.steps_per_s:,.0f}", f"{r.steps_per_s / ref.steps_per_s:.2f}")
    console.print(table)
