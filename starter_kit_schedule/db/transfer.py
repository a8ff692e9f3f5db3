"""Copying one campaign's rows between databases (archive and restore), as plain column values.

Campaign, stage, trial and checkpoint ids are kept: run folders are named after trial ids and the
held-out evaluation seeds derive from stage ids, so a restored campaign evaluates as it did.
Evaluations and events are referenced by nothing and get new ids in the database they land in.
"""

from __future__ import annotations

from sqlalchemy import func, select, text, update
from sqlalchemy.orm import Session

from starter_kit_schedule.db.models import Campaign, Checkpoint, Evaluation, Event, Stage, Trial

Rows = dict[str, list[dict]]
KEPT_IDS = (Stage, Trial, Checkpoint)  # the tables whose ids a copy keeps


def campaign_rows(s: Session, campaign_id: str) -> Rows:
    """Every row of one campaign, table by table (empty lists for an unknown campaign)."""
    def rows(model, where) -> list[dict]:
        return [dict(r) for r in s.execute(select(model.__table__).where(where).order_by(*model.__table__.primary_key)).mappings()]

    out: Rows = {"campaigns": rows(Campaign, Campaign.id == campaign_id)}
    out["stages"] = rows(Stage, Stage.campaign_id == campaign_id)
    out["trials"] = rows(Trial, Trial.stage_id.in_([r["id"] for r in out["stages"]]))
    out["checkpoints"] = rows(Checkpoint, Checkpoint.trial_id.in_([r["id"] for r in out["trials"]]))
    out["evaluations"] = rows(Evaluation, Evaluation.checkpoint_id.in_([r["id"] for r in out["checkpoints"]]))
    out["events"] = rows(Event, Event.campaign_id == campaign_id)
    return out


def outside_references(rows: Rows) -> list[str]:
    """Checkpoint ids the campaign's stages or trials point at that are not its own (a copy would break them)."""
    own = {r["id"] for r in rows["checkpoints"]}
    refs = [(f"stage {r['name']!r}'s champion", r["champion_checkpoint_id"]) for r in rows["stages"]]
    refs += [(f"trial {r['id']}'s warm start", r["warm_start_checkpoint_id"]) for r in rows["trials"]]
    return [f"{what} (checkpoint {ck})" for what, ck in refs if ck is not None and ck not in own]


def taken_ids(s: Session, rows: Rows) -> list[str]:
    """What of the rows' kept ids a database already holds, as 'table id' (empty: they can land there)."""
    taken = [f"campaign {r['id']!r}" for r in rows["campaigns"] if s.get(Campaign, r["id"]) is not None]
    for model in KEPT_IDS:
        ids = [r["id"] for r in rows[model.__tablename__]]
        if ids:
            hit = s.scalars(select(model.id).where(model.id.in_(ids)).order_by(model.id)).all()
            taken += [f"{model.__tablename__[:-1]} {i}" for i in hit]
    return taken


def insert_rows(s: Session, rows: Rows) -> None:
    """Write a campaign's rows (from campaign_rows) into this session's database. The two references
    between trials and checkpoints are set once both exist."""
    champions = {r["id"]: r["champion_checkpoint_id"] for r in rows["stages"]}
    warm = {r["id"]: r["warm_start_checkpoint_id"] for r in rows["trials"]}
    s.execute(Campaign.__table__.insert(), rows["campaigns"])
    for model, unset in ((Stage, "champion_checkpoint_id"), (Trial, "warm_start_checkpoint_id"), (Checkpoint, None)):
        batch = [{**r, unset: None} if unset else r for r in rows[model.__tablename__]]
        if batch:
            s.execute(model.__table__.insert(), batch)
    for model, refs, column in ((Stage, champions, "champion_checkpoint_id"), (Trial, warm, "warm_start_checkpoint_id")):
        for row_id, ck in refs.items():
            if ck is not None:
                s.execute(update(model).where(model.id == row_id).values({column: ck}))
    for model in (Evaluation, Event):
        batch = [{k: v for k, v in r.items() if k != "id"} for r in rows[model.__tablename__]]
        if batch:
            s.execute(model.__table__.insert(), batch)
    if s.get_bind().dialect.name == "postgresql":  # explicit ids leave a server's id sequences behind
        for model in KEPT_IDS:
            table = model.__tablename__
            top = s.scalar(select(func.max(model.id)))
            if top is not None:
                s.execute(text(f"SELECT setval(pg_get_serial_sequence('{table}', 'id'), {int(top)})"))
