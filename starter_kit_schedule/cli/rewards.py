"""`automl reward ...`: list, show, diff, new, archive, promote, reject and audit reward variants."""

from __future__ import annotations

import json
from pathlib import Path
from typing import List, Optional

import typer
from rich.table import Table

from starter_kit_schedule.cli.common import UserError, app, console, read_json_object, user_errors

reward_app = typer.Typer(help="The reward library: versioned variants, lineage, diff and audit.",
                         no_args_is_help=True)
app.add_typer(reward_app, name="reward")


@reward_app.command("list")
@user_errors
def reward_list(env: Optional[str] = typer.Option(None, help="only variants that apply to this env"),
                status: Optional[str] = typer.Option(None, help="candidate | champion | rejected")) -> None:
    """All variants, with status, parent and hash."""
    from reward_library.library import load_all

    if status not in (None, "candidate", "champion", "rejected"):
        raise UserError(f"--status {status!r}: known: candidate, champion, rejected")
    table = Table(title="reward variants")
    for col in ("name", "status", "based on", "hash", "envs", "terms"):
        table.add_column(col)
    for name, cfg in sorted(load_all().items()):
        if (env and env not in cfg.envs) or (status and cfg.status != status):
            continue
        table.add_row(name, cfg.status, cfg.based_on or "—", cfg.compute_hash(), ", ".join(cfg.envs),
                      str(len(cfg.terms)))
    console.print(table)


@reward_app.command("show")
@user_errors
def reward_show(name: str, db: Optional[str] = typer.Option(None, help="campaign database to look up results in")) -> None:
    """One variant: its terms and weights, and its lineage back to the first variant."""
    from reward_library.diff import CONTROL_DT
    from reward_library.library import lineage

    store = _results_store(db)  # a bad database is refused before anything is shown
    chain = lineage(name)
    cfg = chain[0]
    console.print(f"[bold]{cfg.name}[/bold] ({cfg.status}) id {cfg.reward_id}")
    console.print(f"lineage: {' ← '.join(c.name for c in chain)}")
    if cfg.hypothesis:
        console.print(f"hypothesis: {cfg.hypothesis.strip()}")
    if cfg.notes:
        console.print(f"notes: {cfg.notes.strip()}")
    table = Table()
    for col in ("term", "function", "weight", f"per step (dt {CONTROL_DT})", "params"):
        table.add_column(col)
    for key, tw in cfg.terms.items():
        table.add_row(key, tw.term_of(key), f"{tw.weight:g}", f"{cfg.effective_weight(key, CONTROL_DT):.4g}",
                      json.dumps(tw.params) if tw.params else "")
    console.print(table)
    if store is not None:
        _show_results(name, store)


def _results_store(db: Optional[str]):
    """The campaign database to link results from, read-only; None when no --db is given and the
    default database file does not exist (yet)."""
    from starter_kit_schedule.db.store import Store, default_sqlite_file

    if db is None:
        path = default_sqlite_file()  # None for a malformed MOTRIX_DB: Store says so below
        if path is not None and not path.exists():
            return None
    return Store(db, readonly=True)


def _show_results(name: str, store) -> None:
    """The trials that trained with this variant, linked from the campaign database (not copied)."""
    from starter_kit_schedule.db import repo

    with store.session() as s:
        trials = repo.results_for_reward(s, name)
        rows = [(t.stage.campaign_id, t.stage.name, t.id, str(t.status), t.score, t.reward_id) for t in trials]
    url = store.shown
    if not rows:
        console.print(f"no recorded trials used {name} (database {url})")
        return
    table = Table(title=f"trials that used {name} ({url})")
    for col in ("campaign", "stage", "trial", "status", "score", "reward id"):
        table.add_column(col)
    for camp, stage, tid, status, score, rid in rows:
        table.add_row(camp, stage, str(tid), status, "—" if score is None else f"{score:.3g}", rid or "")
    console.print(table)


@reward_app.command("diff")
@user_errors
def reward_diff(a: str, b: str, as_json: bool = typer.Option(False, "--json", help="print as one JSON object")) -> None:
    """Terms added, removed and changed between two variants: weights, effective weights, parameters, flags."""
    from reward_library.diff import CONTROL_DT, diff
    from reward_library.library import load_variant

    d = diff(load_variant(a), load_variant(b))
    if as_json:
        typer.echo(json.dumps(d.to_json()))
        return
    table = Table(title=f"{a} → {b} (effective = per control step, dt {CONTROL_DT})")
    for col in ("term", "change", "weight", "effective", "params"):
        table.add_column(col)
    fmt = lambda v: "—" if v is None else f"{v:g}"  # noqa: E731
    for r in d.changed:
        params = "" if r.a_params == r.b_params else f"{r.a_params or '—'} → {r.b_params or '—'}"
        table.add_row(r.key, r.change, f"{fmt(r.a_weight)} → {fmt(r.b_weight)}",
                      f"{fmt(r.a_effective)} → {fmt(r.b_effective)}", params)
    for f in d.flags:
        table.add_row(f.flag, "flag", f"{f.a} → {f.b}", "", "")
    console.print(table if d.changed or d.flags else f"{a} and {b} define the same reward")


@reward_app.command("new")
@user_errors
def reward_new(
    name: str,
    from_: str = typer.Option(..., "--from", help="parent variant"),
    set_: List[str] = typer.Option([], "--set", help="TERM.weight=X, TERM.params.NAME=X, TERM.term=FN, scale_by_dt=B"),
    remove: List[str] = typer.Option([], "--remove", help="term to drop"),
    note: str = typer.Option("", help="what changed and why"),
    hypothesis: Optional[str] = typer.Option(None, help="what this variant should do better"),
    env: List[str] = typer.Option([], "--env", help="env ids it applies to (default: the parent's)"),
    family: Optional[str] = typer.Option(None, help="folder under the library (default: the parent's)"),
) -> None:
    """Create a new candidate variant from a parent (the parent is never modified)."""
    from reward_library.editing import new_variant

    if env:
        import starter_kit

        unknown = [e for e in env if e not in starter_kit.known_env_ids()]
        if unknown:
            raise UserError(f"--env {unknown[0]!r}: unknown env id; known: {', '.join(starter_kit.known_env_ids())}")
    path = new_variant(name, from_, set_, remove, note=note, hypothesis=hypothesis, envs=env, family=family)
    console.print(f"wrote {path}")


@reward_app.command("archive")
@user_errors
def reward_archive(
    name: str,
    run: Path = typer.Option(..., help="a trial's run folder (its resolved_config.json)"),
    family: str = typer.Option("flat", help="folder under reward_library/variants"),
    note: str = typer.Option(""),
) -> None:
    """Archive the exact reward a trial ran with as a new variant."""
    from reward_library.editing import archive_variant

    resolved = run / "resolved_config.json"
    if not resolved.is_file():
        raise UserError(f"--run {run}: no resolved_config.json there (not a run folder)")
    reward = read_json_object(resolved, f"--run {run}").get("reward")
    if not isinstance(reward, dict):
        raise UserError(f"--run {run}: {resolved} has no 'reward' object (the reward the trial ran with)")
    path = archive_variant(name, reward, family, note=note)
    console.print(f"wrote {path}")


@reward_app.command("promote")
@user_errors
def reward_promote(name: str, why: str = typer.Option("", help="evidence, e.g. the winning trial")) -> None:
    """Mark a variant champion."""
    from reward_library.editing import set_status

    console.print(f"{set_status(name, 'champion', why or None)}: {name} is champion")


@reward_app.command("reject")
@user_errors
def reward_reject(name: str, why: str = typer.Option(..., help="why it was rejected")) -> None:
    """Mark a variant rejected, with the reason."""
    from reward_library.editing import set_status

    console.print(f"{set_status(name, 'rejected', why)}: {name} is rejected")


@reward_app.command("audit")
@user_errors
def reward_audit(
    name: str,
    env: str = typer.Option("vbot_navigation_section001", help="env id"),
    seconds: float = typer.Option(20.0, min=1.0, help="episode length of each behaviour"),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """Reward budget audit: the return of scripted behaviours per term; exit 1 if a degenerate one
    earns as much as walking to the target and stopping."""
    from reward_library.audit import audit
    from reward_library.library import load_variant
    from starter_kit.registry import env_config

    cfg = load_variant(name)
    env_config(env)  # an unknown env id is refused before any world is built
    report = audit(cfg, env, seconds=seconds)
    if as_json:
        typer.echo(json.dumps({"reward_id": report.reward_id, "env_id": env, "flagged": report.flagged,
                               "rows": [r.__dict__ for r in report.rows]}))
    else:
        terms = list(report.desired.terms)
        short = {"stand_still_at_spawn": "stand", "hover_just_outside_target": "hover", "walk_to_target_and_stop":
                 "walk+stop", "fall_immediately": "fall", "march_in_place": "march", "spin_in_place": "spin"}
        table = Table(title=f"reward audit of {report.reward_id} on {env}, {seconds:g} s episodes (return per term)")
        table.add_column("term")
        for r in report.rows:
            table.add_column(short.get(r.name, r.name) + (" ⚑" if r.name in report.flagged else ""), justify="right")
        table.add_row("[bold]total[/bold]", *(f"[bold]{r.total:.1f}[/bold]" for r in report.rows))
        table.add_row("ended by", *(r.ended_by for r in report.rows))
        for key in terms:
            table.add_row(key, *(f"{r.terms.get(key, 0):.1f}" for r in report.rows))
        console.print(table)
        console.print("[green]passed[/green]: nothing degenerate earns as much as the desired behaviour"
                      if report.passed else f"[red]flagged[/red]: {', '.join(report.flagged)}")
    if not report.passed:
        raise typer.Exit(1)
