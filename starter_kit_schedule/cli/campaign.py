"""Campaign commands: `automl --mode stage|full|hp-search|eval ...`, resume, status, promote, checkpoints."""

from __future__ import annotations

import importlib.util
import json
import time
from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from starter_kit_schedule.cli.common import (DB_HELP, UserError, app, console, fmt_levels, fmt_seconds, open_store,
                                             stop_on_signals, user_errors)


def _stored_plan(store, camp):
    """A campaign's plan snapshot, checked as a plan file would be (a corrupt one is bad input)."""
    from starter_kit_schedule.plan import check_plan, plan_from_json

    source = f"campaign {camp.id!r} (database {store.shown}): its stored plan"
    plan = plan_from_json(camp.plan, source)
    check_plan(plan, source)
    return plan


def _reporter():
    from starter_kit_schedule.scheduler import Reporter

    last = {"t": 0.0}

    def trial_line(info: dict) -> None:
        now = time.monotonic()
        if now - last["t"] < 15:  # a live line every 15 s is enough in a log
            return
        last["t"] = now
        pct = 100 * info["env_steps"] / max(info["steps"], 1)
        score = "" if info["last"] is None else f", last eval {info['last']:.3g}"
        console.print(f"  trial {info['trial']}: iteration {info['iteration']}, {info['env_steps']:,} steps "
                      f"({pct:.0f}%){score}")

    return Reporter(line=console.print, trial=trial_line)


def start_campaign(mode: str, plan: str, budget_hours: float, hp_trials: Optional[int], stage: Optional[str],
                   env: Optional[str], campaign: Optional[str], db: Optional[str], warm_from: Optional[Path],
                   checkpoint: Optional[Path], episodes: int, seed: Optional[int], executor: Optional[str] = None,
                   parallel: Optional[int] = None, ray_address: Optional[str] = None,
                   cpus_per_trial: Optional[int] = None, archive_to: Optional[Path] = None) -> None:
    """`automl --mode ...`: check the plan and every flag, then open the database, write, and run."""
    from starter_kit_schedule.plan import load_plan
    from starter_kit_schedule.campaign_setup import check_campaign_input, create_campaign

    if mode == "eval":
        if checkpoint is None:
            raise UserError("--mode eval needs --checkpoint PATH")
        from starter_kit_schedule.cli.training import run_eval

        return run_eval(checkpoint, env, episodes=episodes, seed=0 if seed is None else seed)
    p = load_plan(plan)
    updates = {}
    if hp_trials is not None:
        if hp_trials < 0:
            raise UserError(f"--hp-trials must be at least 0 (0: no search, the stage's initial checkpoint goes on "
                            f"through its legs), got {hp_trials}")
        updates["stages"] = tuple(s.model_copy(update={"trials": hp_trials}) for s in p.stages)
    if seed is not None:
        if seed < 0:
            raise UserError(f"--seed must be at least 0, got {seed}")
        updates["seed"] = seed
    execution = {k: v for k, v in (("executor", executor), ("parallel", parallel), ("ray_address", ray_address),
                                   ("cpus_per_trial", cpus_per_trial),
                                   ("archive_to", None if archive_to is None else str(archive_to))) if v is not None}
    if execution:
        from pydantic import ValidationError

        from starter_kit.validation import first_error
        from starter_kit_schedule.plan import Execution

        try:
            updates["execution"] = Execution.model_validate({**p.execution.model_dump(), **execution})
        except ValidationError as err:
            e = first_error(err)
            raise UserError(f"--{e.key.replace('_', '-')} {e.input!r}: {e.msg}") from None
    p = p.model_copy(update=updates)
    if p.execution.executor == "ray":
        _check_ray()
    else:  # the workers' forkserver imports torch & co. while the campaign is checked and created
        from starter_kit_schedule.warm_workers import warm_up

        warm_up()
    if env is not None and stage is None:
        matches = [s.name for s in p.stages if s.env_id == env]
        if not matches:
            raise UserError(f"--env {env!r}: no stage of plan {p.name!r} uses it; stages: "
                            + ", ".join(f"{s.name} ({s.env_id})" for s in p.stages))
        stage = matches[0]
    campaign = campaign or f"{p.name}-{time.strftime('%Y%m%d-%H%M%S')}"
    check_campaign_input(p, mode, budget_hours, campaign, stage, warm_from)
    if archive_to is not None:
        _check_archive_to(archive_to, campaign)
    store = open_store(db, create=True)
    create_campaign(store, p, mode, budget_hours, campaign, Path("runs/campaigns") / campaign, stage, warm_from)
    console.print(f"campaign {campaign} (database {store.shown}); `automl status {campaign}` to follow it")
    _run_campaign(store, campaign)


@app.callback(invoke_without_command=True)
def root(
    ctx: typer.Context,
    mode: Optional[str] = typer.Option(None, help="stage | full | hp-search | eval: start a campaign"),
    budget_hours: float = typer.Option(1.0, help="wall-clock budget of the whole campaign"),
    hp_trials: Optional[int] = typer.Option(None, help="Optuna trials per stage (default: the plan's; 0: no "
                                            "search, the stage's initial checkpoint goes on through its legs)"),
    plan: str = typer.Option("default", help="shipped plan name or a plan YAML file"),
    stage: Optional[str] = typer.Option(None, help="--mode stage: the stage to run; --mode full: the stage to start the curriculum at (default: the first)"),
    env: Optional[str] = typer.Option(None, help="--mode stage: pick the stage by env id; --mode eval: the env"),
    campaign: Optional[str] = typer.Option(None, help="campaign name (default: <plan>-<time>)"),
    db: Optional[str] = typer.Option(None, help=DB_HELP),
    warm_from: Optional[Path] = typer.Option(None, help="checkpoint that plays the previous stage's champion"),
    checkpoint: Optional[Path] = typer.Option(None, help="--mode eval: the checkpoint"),
    episodes: int = typer.Option(1000, help="--mode eval: held-out episodes"),
    seed: Optional[int] = typer.Option(None, help="campaign seed (default: the plan's)"),
    executor: Optional[str] = typer.Option(None, help="local | ray: where trials run (default: the plan's, local)"),
    parallel: Optional[int] = typer.Option(None, help="trials of a stage running at once (default: the plan's, 1)"),
    ray_address: Optional[str] = typer.Option(None, help="--executor ray: the cluster (default: RAY_ADDRESS, "
                                                         "else a local one)"),
    cpus_per_trial: Optional[int] = typer.Option(None, help="cores each trial owns (default: local: this box's / "
                                                            "--parallel; ray: 1)"),
    archive_to: Optional[Path] = typer.Option(None, help="keep an `automl archive` of the campaign in this folder, "
                                                        "renewed as it runs (see `automl archive`)"),
) -> None:
    """MotrixArena S1: simulate, train, evaluate and run AutoML campaigns.

    `automl --mode stage --budget-hours 12 --hp-trials 8` runs a campaign; the rest are subcommands.
    """
    if ctx.invoked_subcommand is not None:
        return
    if mode is None:
        console.print(ctx.get_help())
        raise typer.Exit(0)
    user_errors(start_campaign)(mode=mode, plan=plan, budget_hours=budget_hours, hp_trials=hp_trials, stage=stage,
                                env=env, campaign=campaign, db=db, warm_from=warm_from, checkpoint=checkpoint,
                                episodes=episodes, seed=seed, executor=executor, parallel=parallel,
                                ray_address=ray_address, cpus_per_trial=cpus_per_trial, archive_to=archive_to)


@app.command()
@user_errors
def resume(campaign: Optional[str] = typer.Argument(None, help="default: the newest campaign"),
           db: Optional[str] = typer.Option(None, help=DB_HELP),
           ray_address: Optional[str] = typer.Option(None, help="a campaign run with --executor ray: the cluster "
                                                                "to use now (default: the one it started with)"),
           budget_hours: Optional[float] = typer.Option(None, help="a new whole budget (what it spent included; "
                                                        "default: the one it has)"),
           plan: Optional[str] = typer.Option(None, help="go on under this amended plan (name or YAML file; the same "
                                              "stages, and no change to the training a trial goes on with)"),
           archive_to: Optional[Path] = typer.Option(None, help="from now on keep the campaign's archive in this "
                                                                "folder (see `automl archive`)"),
           rejudge: Optional[list[str]] = typer.Option(None, help="a running stage whose candidates are judged again "
                                                       "(re-evaluations and screens re-run with today's evaluator, "
                                                       "after a fix to an env or a scorer; the old ones are kept as "
                                                       "old_reeval / old_screen)"),
           check: bool = typer.Option(False, help="with --plan: check the amendment against the campaign and print "
                                                  "what it changes; nothing is written and nothing runs (safe beside "
                                                  "the running campaign; exit 2 if it would be refused)")) -> None:
    """Continue a campaign from the database alone: its stored plan (or an amended one), budget clock and trials."""
    from starter_kit_schedule.db import repo
    from starter_kit_schedule.amend import amend_plan
    from starter_kit_schedule.plan import load_plan
    from starter_kit_schedule.campaign_setup import check_new_budget, set_archive, set_budget
    from starter_kit_schedule.scheduler import Scheduler

    store = open_store(db, campaign=campaign, none="no campaign to resume")
    with store.session() as s:
        camp = repo.campaign(s, campaign) if campaign else repo.latest_campaign(s)
        if camp is None:
            known = ", ".join(c.id for c in repo.campaigns(s)) or "(none)"
            raise UserError(f"unknown campaign {campaign!r}; known: {known}" if campaign else "no campaign to resume")
        campaign, spent_s = camp.id, camp.spent_s
        if _stored_plan(store, camp).execution.executor == "ray":
            _check_ray()
    if check and plan is None:
        raise UserError("--check checks an amended plan: give it with --plan")
    amended = load_plan(plan) if plan is not None else None  # every input checked before anything is written
    rejudged = _rejudged_stages(store, campaign, rejudge or [])
    if budget_hours is not None:
        check_new_budget(budget_hours, spent_s, campaign)
    if archive_to is not None:
        _check_archive_to(archive_to, campaign)
    if check:
        changes = amend_plan(store, campaign, amended, plan, write=False)
        console.print(f"--plan {plan} would amend campaign {campaign}: {', '.join(changes)}" if changes
                      else f"--plan {plan} changes nothing in campaign {campaign}")
        return
    if amended is not None and (changes := amend_plan(store, campaign, amended, plan)):
        console.print(f"plan amended from {plan}: {', '.join(changes)}")
    if budget_hours is not None:
        set_budget(store, campaign, budget_hours)
    if archive_to is not None:
        set_archive(store, campaign, archive_to)
    for stage_id, name in rejudged:
        with store.session() as s:
            console.print(f"stage {name}: {repo.supersede_judgements(s, stage_id)} judged evaluation(s) superseded; "
                          "its candidates are judged again")
    n = Scheduler(store, campaign, _reporter()).recover()
    console.print(f"resuming {campaign}" + (f"; {n} interrupted trial(s) re-queued" if n else ""))
    _run_campaign(store, campaign, ray_address)


def _rejudged_stages(store, campaign: str, names: list[str]) -> list[tuple[int, str]]:
    """--rejudge: each name a stage of the campaign that has not ended (an ended stage's champion is never
    chosen again), as (stage id, name)."""
    from starter_kit_schedule.db import repo
    from starter_kit_schedule.states import StageStatus

    with store.session() as s:
        stages = {st.name: st for st in repo.campaign(s, campaign).stages}
        out = []
        for name in names:
            st = stages.get(name)
            if st is None:
                raise UserError(f"--rejudge {name!r}: not a stage of campaign {campaign}; its stages: "
                                f"{', '.join(stages) or '(none)'}")
            if st.status not in (StageStatus.PENDING, StageStatus.RUNNING):
                raise UserError(f"--rejudge {name!r}: the stage has ended ({st.status.value}); its champion is not "
                                "chosen again")
            out.append((st.id, name))
        return out


def _check_archive_to(dest: Path, campaign: str) -> None:
    """--archive-to is refused before anything is written where an archive could not go (a file, another
    campaign's archive, a folder of other things)."""
    from starter_kit_schedule.archive import check_replaceable

    check_replaceable(dest, campaign)


def _check_ray() -> None:
    if importlib.util.find_spec("ray") is None:
        raise UserError("--executor ray needs Ray, which is not installed: pip install -e '.[cluster]'")


def _run_campaign(store, campaign: str, ray_address: Optional[str] = None) -> None:
    """Run it; the first Ctrl-C or SIGTERM ends the running trial (re-queued), marks the campaign
    interrupted and exits 128 + signal, so that `automl resume` goes on where it stopped."""
    from starter_kit_schedule.executors import ClusterError
    from starter_kit_schedule.scheduler import CampaignInterrupted, Scheduler

    with stop_on_signals("ending the running trial (re-queued) and stopping the campaign") as stop:
        try:
            Scheduler(store, campaign, _reporter(), stop=lambda: stop.signum, ray_address=ray_address).run()
        except ClusterError as err:
            raise UserError(str(err)) from None
        except CampaignInterrupted as err:
            console.print(f"campaign {campaign} {err}; `automl resume {campaign}` goes on from here")
            raise typer.Exit(128 + err.signum) from None


def _write_report(store, r: dict, html_out: Optional[Path], png: Optional[Path], videos: bool) -> None:
    from starter_kit_schedule.report import build

    clips = {}
    if videos:
        from starter_kit import make_env
        from starter_kit.render import record_episode
        from starter_kit_schedule.trainer.evaluate import eval_env_config, eval_env_seed
        from starter_kit_schedule.trainer.trainer import load_policy

        for st in r["stages"]:
            if st["champion"]:
                path = Path(st["champion"]["checkpoint"])
                meta, policy = load_policy(path)
                cfg = eval_env_config(meta, st["env_id"])
                sim = make_env(cfg.env_id, num_envs=1, seed=eval_env_seed(0), config=cfg)
                out = (png or Path("runs/videos")) / f"{r['campaign']}_{st['name']}.mp4"
                clips[st["name"]] = Path(record_episode(sim, policy, out, seconds=8.0, fps=25)["path"])
    page = build(store, r["campaign"], png, clips)
    if html_out is not None:
        from starter_kit.atomic import atomic_open

        with atomic_open(html_out, "w") as f:
            f.write(page)
        console.print(f"wrote {html_out}")


@app.command()
@user_errors
def status(campaign: Optional[str] = typer.Argument(None, help="default: the newest campaign"),
           db: Optional[str] = typer.Option(None, help=DB_HELP),
           as_json: bool = typer.Option(False, "--json", help="print the report as one JSON object"),
           html_out: Optional[Path] = typer.Option(None, "--html", help="also write a self-contained HTML page"),
           png: Optional[Path] = typer.Option(None, help="also write the report's PNGs to this folder"),
           videos: bool = typer.Option(False, "--videos", help="render and embed a clip of each stage champion")) -> None:
    """The campaign report: stages and champions, trials, budget spent/left, warnings."""
    from starter_kit_schedule.status import report, shown_status

    store = open_store(db, readonly=True, campaign=campaign, none="no campaigns")
    try:
        r = report(store, campaign)
    except LookupError as err:
        raise UserError(str(err)) from None
    if html_out is not None or png is not None:
        _write_report(store, r, html_out, png, videos)
    if as_json:
        typer.echo(json.dumps(r, default=str))
        return
    console.print(f"[bold]{r['campaign']}[/bold] — {r['status']} ({r['mode']}); budget {fmt_seconds(r['budget_s'])}, "
                  f"spent {fmt_seconds(r['spent_s'])}, left {fmt_seconds(r['left_s'])}")
    st = Table(title="stages")
    for col in ("stage", "env", "status", "budget", "spent", "champion", "evaluation", "decision"):
        st.add_column(col)
    for s in r["stages"]:
        ch = s["champion"]
        ev = ch and ch["evaluation"]
        st.add_row(s["name"], s["env_id"], s["status"], fmt_seconds(s["budget_s"]), fmt_seconds(s["spent_s"]),
                   f"trial {ch['trial']}" if ch else "—",
                   f"{ev['metric']} {ev['score']:.3g} ({ev['kind']}, {ev['episodes']} ep.)" if ev else "—",
                   s["decision"] or "")
    console.print(st)
    tt = Table(title="trials")
    for col in ("id", "stage", "kind", "status", "score", "peak", "steps", "time", "lr", "levels", "params"):
        tt.add_column(col)
    for t in r["trials"]:
        tt.add_row(str(t["id"]), t["stage"], t["kind"], shown_status(t), "—" if t["score"] is None else f"{t['score']:.3g}",
                   "—" if t["peak"] is None else f"{t['peak']:.3g}" + (" ↘" if t["peak_then_decline"] else ""),
                   f"{(t['env_steps'] or 0):,}", fmt_seconds(t["wall_s"]),
                   "—" if t["effective_lr"] is None else f"{t['effective_lr']:.2e}", fmt_levels(t["levels"]),
                   ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in t["params"].items()))
    console.print(tt)
    for w in r["warnings"]:
        console.print(f"[yellow]warning[/yellow]: {w}")


@app.command()
@user_errors
def promote(campaign: str, stage: str = typer.Option(..., help="stage name"),
            trial: Optional[int] = typer.Option(None, help="use this trial's final checkpoint"),
            checkpoint: Optional[Path] = typer.Option(None, help="or this checkpoint file"),
            db: Optional[str] = typer.Option(None, help=DB_HELP)) -> None:
    """Pin a stage's champion by hand (evaluated first, on the stage's env and fresh seeds)."""
    from starter_kit_schedule.manual import pin_champion

    if (trial is None) == (checkpoint is None):
        raise UserError("give exactly one of --trial N or --checkpoint PATH")
    store = open_store(db, campaign=campaign)
    _check_pin(store, campaign, stage, trial, checkpoint)
    result = pin_champion(store, campaign, stage, trial, checkpoint)
    console.print(result)


def _check_pin(store, campaign: str, stage: str, trial: Optional[int], checkpoint: Optional[Path]) -> None:
    """Everything promote would stop at, checked before the evaluation runs (minutes): campaign,
    stored plan, stage, trial, checkpoint and its fit. pin_champion writes only after it."""
    from starter_kit_schedule.db import repo
    from starter_kit_schedule.campaign_setup import CampaignError

    with store.session() as s:
        camp = repo.campaign(s, campaign)
        if camp is None:
            known = ", ".join(c.id for c in repo.campaigns(s)) or "(none)"
            raise CampaignError(f"unknown campaign {campaign!r}; known: {known}")
        plan = _stored_plan(store, camp)
        cfg = plan.stage(stage)
        st = repo.stage(s, campaign, stage)
        if trial is not None:
            t = repo.trial(s, trial)
            if t is None or st is None or t.stage_id != st.id:
                raise CampaignError(f"trial {trial} is not a trial of stage {stage!r} of campaign {campaign!r}")
            ck = repo.final_checkpoint(s, trial)
            checkpoint = None if ck is None else Path(ck.path)
    if checkpoint is not None:
        from starter_kit import make_env
        from starter_kit_schedule.cli.training import checked_checkpoint
        from starter_kit_schedule.trainer.checkpoint import check_compatible

        meta, env_cfg = checked_checkpoint(checkpoint, cfg.env_id, plan.eval_env_overrides(cfg))
        sim = make_env(env_cfg.env_id, num_envs=1, seed=0, config=env_cfg)
        check_compatible(meta, sim.observation_dims(), 12, env_cfg.env_id, checkpoint)


@app.command()
@user_errors
def checkpoints(campaign: str, db: Optional[str] = typer.Option(None, help=DB_HELP),
                gc: bool = typer.Option(False, "--gc", help="delete all but champions and each trial's peak/final")) -> None:
    """List a campaign's checkpoints with their evaluations; --gc frees disk."""
    from starter_kit_schedule.manual import collect_garbage, list_checkpoints

    store = open_store(db, readonly=not gc, campaign=campaign)
    rows = list_checkpoints(store, campaign)
    if gc:
        freed, kept = collect_garbage(store, campaign)
        console.print(f"deleted {freed} checkpoint file(s); kept {kept}")
        rows = list_checkpoints(store, campaign)
    t = Table(title=f"checkpoints of {campaign}")
    for col in ("id", "stage", "trial", "kind", "iteration", "env steps", "best eval", "role", "path"):
        t.add_column(col)
    for r in rows:
        t.add_row(str(r["id"]), r["stage"], str(r["trial"]), r["kind"], str(r["iteration"]), f"{r['env_steps']:,}",
                  "—" if r["score"] is None else f"{r['score']:.3g}", r["role"], r["path"] if not r["deleted"] else "(deleted)")
    console.print(t)


db_app = typer.Typer(help="The campaign database itself.", no_args_is_help=True)
app.add_typer(db_app, name="db")


@db_app.command("upgrade")
@user_errors
def db_upgrade(db: Optional[str] = typer.Option(None, help=DB_HELP)) -> None:
    """Bring an existing campaign database to this code's schema (read-only commands never do)."""
    store = open_store(db, none="no database to upgrade")  # checked as every command checks it, then upgraded
    was, now = store.opened_at, store.revision()
    console.print(f"{store.shown}: schema revision {was} → {now}" if was != now
                  else f"{store.shown}: already at schema revision {now}")


@app.command()
@user_errors
def submit(campaign: str = typer.Argument(..., help="the campaign whose champions to pack"),
           out: Path = typer.Option(..., help="the pack's folder (must not exist)"),
           db: Optional[str] = typer.Option(None, help=DB_HELP),
           video_seconds: float = typer.Option(60.0, help="the video's length, shared among the champions "
                                                          "(at most 180: the organisers' limit)")) -> None:
    """The submission pack of a campaign's champions: per stage the ONNX, skrl and motrix-deploy
    exports (each verified by loading it back) and the weights; one video with the section, the time
    and the official points on screen, in the engine each stage is judged in; a technical-document
    draft (Markdown + figures) from the campaign record; manifest.json with every file's sha256.
    Everything is checked first; the folder appears only when all of it is written."""
    from starter_kit_schedule.submission import SubmissionError, build_pack, check_submission

    store = open_store(db, readonly=True, campaign=campaign)
    try:
        plan = check_submission(store, campaign, out, video_seconds)
    except SubmissionError as err:
        raise UserError(str(err)) from None
    manifest = build_pack(store, plan)
    clips = "; ".join(f"{c['stage']} {c['seconds']:.0f} s, {c['points']} / {c['max_points']} points"
                      for c in manifest["video"]["clips"])
    console.print(f"wrote {out}: {len(manifest['files'])} files for {len(plan.champions)} champion(s) "
                  f"({', '.join(c.stage for c in plan.champions)}); video: {clips}; document {manifest['document']}")
