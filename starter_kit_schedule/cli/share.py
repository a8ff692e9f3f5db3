"""`automl bench share` and `automl bench cluster`: each process its share of the cores; the orchestration's overhead."""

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


@bench_app.command("cluster")
@user_errors
def bench_cluster(
    ray_address: str = typer.Option(None, help="a Ray cluster of two nodes (one CPU each); without it only the "
                                               "serial local case runs"),
    db: str = typer.Option(None, help="campaign database URL for every case (default: a fresh SQLite file each; "
                                      "give PostgreSQL for a multi-machine cluster)"),
    steps: int = typer.Option(None, min=1024, help="env steps per trial (default: the plan's 40,960)"),
    case: list[str] = typer.Option(None, help="only these cases: serial, ray-one, ray-two (default: all)"),
    trials: int = typer.Option(4, min=2, help="whole trials per case (more: the last trials' uneven ends weigh less)"),
) -> None:
    """Orchestration overhead (campaign wall time against its trials' and re-evaluations' time, run K
    at a time) serially on one node and two at a time on two, the same hp-search in one run."""
    from starter_kit_schedule.cluster_bench import CASE_KEYS, cases, run_case

    only = tuple(case or CASE_KEYS)
    unknown = [c for c in only if c not in CASE_KEYS]
    if unknown:
        raise UserError(f"--case {unknown[0]!r}: known: {', '.join(CASE_KEYS)}")
    if not ray_address and set(only) - {"serial"}:
        raise UserError(f"--case {next(c for c in only if c != 'serial')!r} needs --ray-address (a two-node cluster)")
    rows = [run_case(c, db, steps, trials) for c in cases(ray_address, only)]
    serial = rows[0] if only[0] == "serial" else None  # the speed-up's reference, when it ran
    table = Table(title=f"orchestration overhead, plan bench_cluster ({trials} whole trials, 1 CPU each); unexplained = "
                        "start + between + finish + tail (a slot idle while the other ends its last trial)")
    for col in ("case", "K", "campaign wall s", "Σ trials s", "Σ re-evals s", "ideal s", "start s", "between s",
                "finish s", "tail s", "overhead", "less the tail", "speed-up"):
        table.add_column(col, justify="left" if col == "case" else "right")
    for r in rows:
        table.add_row(r.case, str(r.parallel), f"{r.wall_s:.0f}", f"{r.trial_s:.0f}", f"{r.reeval_s:.0f}",
                      f"{r.ideal_s:.0f}", f"{r.start_s:.1f}", f"{r.between_s:.1f}",
                      f"{r.wind_down_s:.1f}", f"{r.tail_s:.1f}", f"{r.overhead:.1%}",
                      f"{r.orchestration:.1%}",
                      f"{serial.wall_s / r.wall_s:.2f}×" if serial else "—")
    console.print(table)
