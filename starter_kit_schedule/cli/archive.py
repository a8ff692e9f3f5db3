"""`automl archive CAMPAIGN --to DIR` and `automl restore DIR`: a campaign carried to another machine."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from starter_kit_schedule.cli.common import DB_HELP, app, console, open_store, user_errors


@app.command()
@user_errors
def archive(campaign: str = typer.Argument(..., help="the campaign to pack"),
            to: Optional[Path] = typer.Option(None, help="the archive folder (default: archives/CAMPAIGN); an "
                                                         "earlier archive of the same campaign there is replaced"),
            db: Optional[str] = typer.Option(None, help=DB_HELP)) -> None:
    """Pack a campaign's rows and the checkpoints it needs into a folder that outlives runs/ (commit it, copy it)."""
    from starter_kit_schedule.archive import archive_campaign

    dest = to if to is not None else Path("archives") / campaign
    manifest = archive_campaign(open_store(db, readonly=True, campaign=campaign), campaign, dest)
    size = sum({f["archived"]: f["bytes"] for f in manifest["files"]}.values()) / 1e6
    console.print(f"archived {campaign} to {dest}: {len(manifest['files'])} files ({size:.1f} MB), "
                  f"{manifest['checkpoints']['carried']} of {manifest['checkpoints']['recorded']} checkpoints; "
                  f"`automl restore {dest}` brings it back")
    for path in manifest["missing"]:
        console.print(f"warning: checkpoint {path} is recorded and needed but its file is gone (not archived)")


@app.command()
@user_errors
def restore(src: Path = typer.Argument(..., help="an archive folder written by `automl archive`"),
            db: Optional[str] = typer.Option(None, help=DB_HELP)) -> None:
    """Put an archived campaign back (rows and files) so that `automl resume` and `automl status` see it."""
    from starter_kit_schedule.archive import read_manifest, restore_campaign

    read_manifest(src)  # a folder that is not an archive is refused before any database is opened
    done = restore_campaign(src, open_store(db, create=True))
    console.print(f"restored {done['campaign']}: {done['files']} files written ({done['already_there']} already there)"
                  f"; `automl resume {done['campaign']}` goes on")
    for path in done["missing"]:
        console.print(f"warning: checkpoint {path} is recorded but not on this machine (outside the archive)")
