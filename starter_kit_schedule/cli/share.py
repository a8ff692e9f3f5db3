"""`automl bench share`: does each process on one box get its share of the cores?"""

from __future__ import annotations

import typer
from rich.table import Table

from starter_kit_schedule.cli.common import UserError, console, user_errors
from starter_kit_schedule.cli.sim import bench_app


@bench_app.command("share")
@user_errors
def bench_share(
    num_envs: int = typer.Option(256, min=1, help="worlds of each training"),
    iterations: int = typer.Option(12, min=1, help="PPO iterations (24 steps per env) each training measures"),
    case: list[str] = typer.Option(None, help="only these cases (default: all)"),
) -> None:
    """Training steps/s alone and beside other processes, each case started together, in one run."""
    from starter_kit_schedule.trainer.share import CASES, sharing_study

    cases = tuple(case or CASES)
    unknown = [c for c in cases if c not in CASES]
    if unknown:
        raise UserError(f"--case {unknown[0]!r}: known: {', '.join(map(repr, CASES))}")
    table = Table(title=f"sharing the machine ({num_envs} worlds, {iterations} iterations each; "
                        "ratio = steps/s ÷ the same training alone, this run)")
    for col in ("case", "training steps/s", "ratio to alone"):
        table.add_column(col, justify="right" if col != "case" else "left")
    for row in sharing_study(num_envs, iterations, cases):
        table.add_row(row.case, " + ".join(f"{s:,.0f}" for s in row.steps_per_s),
                      " + ".join(f"{r:.2f}" for r in row.ratios))
    console.print(table)
