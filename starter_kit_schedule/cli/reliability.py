"""`automl bench reliability`: crash recovery and concurrent writers, measured in one run."""

from __future__ import annotations

import json
import math
import random
import tempfile
import time
from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from starter_kit_schedule.cli.common import UserError, console, user_errors
from starter_kit_schedule.cli.sim import bench_app


@bench_app.command("reliability")
@user_errors
def bench_reliability(
    kills: int = typer.Option(20, min=1, help="SIGKILLs of the orchestrator, and as many of a worker"),
    per_campaign: int = typer.Option(4, min=1, help="kills in one campaign before it may complete"),
    campaigns: int = typer.Option(3, min=2, max=4, help="campaigns run at once without kills (the control)"),
    writers: int = typer.Option(4, min=2, max=8, help="processes writing one database at once"),
    seconds: float = typer.Option(20.0, min=1.0, help="how long each writer writes"),
    seed: int = typer.Option(0, help="seed of the kill moments"),
    workdir: Optional[Path] = typer.Option(None, help="where the runs go (default: a new temporary folder)"),
) -> None:
    """Kill the orchestrator (then resume) and, separately, a worker at random moments of the smoke
    plan; run campaigns and writers on one SQLite file at once. Every campaign must complete with no
    trial lost or counted twice; prints the campaign clock beside the wall time spent."""
    from starter_kit_schedule import reliability as rel
    from starter_kit_schedule.states import CampaignStatus

    work = Path(workdir or tempfile.mkdtemp(prefix="bench_reliability_")).resolve()
    work.mkdir(parents=True, exist_ok=True)
    db_file = work / "automl.db"
    db = f"sqlite:///{db_file}"
    rng = random.Random(seed)
    console.print(f"runs and database under {work}")

    began = time.monotonic()

    def record(**more) -> None:  # every campaign's figures as they come, for an audit (or a run cut short)
        runs = [{**vars(r), "wall_s": r.wall_s, "running_s": r.running_s, "clock_error_s": r.clock_error_s}
                for r in control + killed["orchestrator"] + killed["worker"]]
        (work / "runs.json").write_text(json.dumps({"seed": seed, "campaigns": runs, **more}, indent=1))

    killed: dict[str, list] = {"orchestrator": [], "worker": []}
    control = rel.run_pair(db, work, [{"name": f"control-{i}"} for i in range(campaigns)])
    span = min(r.wall_s for r in control)  # kill moments fall within the shortest run seen so far
    worker_plan = rel.smoke_plan(work / "smoke_killed_workers.yaml", max_consecutive_failures=per_campaign + 1)
    # moments after a campaign has completed kill nothing: campaigns run (two at once, on one
    # database) until each target has had its kills
    for i in range(5 * math.ceil(kills / per_campaign)):
        jobs = []
        for target in killed:
            n = min(per_campaign, kills - sum(r.kills for r in killed[target]))
            if n > 0:
                jobs.append({"name": f"kill-{target}-{i}", "target": target, "moments": rel.kill_moments(rng, n, span),
                             **({"plan": worker_plan} if target == "worker" else {})})
        if not jobs:
            break
        for r in rel.run_pair(db, work, jobs):
            killed[r.target].append(r)
            span = min(span, r.wall_s)
            console.print(f"  {r.name}: {r.kills} kills, {r.status}" + "".join(f"; {p}" for p in r.problems))
        record()
    writes = rel.concurrent_writers(db, work, writers, seconds)
    checks = {"campaigns": rel.integrity(db_file)}  # the one record: the search is rebuilt from it
    elapsed = time.monotonic() - began
    record(writers=vars(writes), integrity=checks)

    table = Table(title=f"reliability, smoke plan (seed {seed}; {elapsed / 60:.1f} min in all)")
    table.add_column("scenario")
    for col in ("campaigns", "kills", "completed", "trials", "lost", "twice", "wall s", "clock s", "clock − run s",
                "per kill s", "locks"):
        table.add_column(col, justify="right")
    rows = [(f"no kills, {campaigns} at once", control), ("kill orchestrator", killed["orchestrator"]),
            ("kill worker", killed["worker"])]
    for label, runs in rows:
        n_kills = sum(r.kills for r in runs)
        err = sum(r.clock_error_s for r in runs)
        completed = sum(r.status == CampaignStatus.COMPLETED for r in runs)
        table.add_row(label, str(len(runs)), str(n_kills), f"{completed}/{len(runs)}",
                      str(sum(r.completed_trials for r in runs)), str(sum(r.lost_trials for r in runs)),
                      str(sum(r.double_trials for r in runs)), f"{sum(r.wall_s for r in runs):.0f}",
                      f"{sum(r.clock_s for r in runs):.0f}", f"{err:+.1f}",
                      f"{err / n_kills:+.1f}" if n_kills else "—", str(sum(r.lock_errors for r in runs)))
    table.add_row(f"{writers} writers × {seconds:g} s", "—", "—", "—", f"{writes.commits:,} tx",
                  str(writes.lost_rows), "—", "—", "—", "—", "—", str(writes.lock_errors))
    console.print(table)
    bad = {k: v for k, v in checks.items() if v != "ok"}
    console.print(f"PRAGMA integrity_check: {'ok' if not bad else bad} ({len(checks)} database files)")
    console.print("trials: search trials complete at the end; lost: seen complete, then not; twice: one trial's "
                  "work counted twice (or Optuna's count differs); wall: the orchestrators' lifetimes summed, "
                  "start-ups included; clock − run: the campaign clock minus the wall time while a stage ran "
                  "(a resume charges the orphaned worker's beats after the kill, so it may be above); tx: "
                  "transactions committed; locks: 'database is locked' met")
    problems = [f"{r.name}: {p}" for _, runs in rows for r in runs for p in r.problems] + writes.problems
    for p in problems:
        console.print(f"[red]problem[/red]: {p}")
    if problems or bad:
        raise UserError(f"{len(problems) + len(bad)} problem(s); the runs are under {work}")
