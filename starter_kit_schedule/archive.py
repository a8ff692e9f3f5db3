"""A campaign packed to outlive its machine: `automl archive CAMPAIGN --to DIR`, `automl restore DIR`.

Why: runs/ holds a campaign's database and checkpoints, and a machine that is replaced takes them
with it (course-9 lost its stairs legs, 3.5 CPU-hours, that way). An archive is a folder:
campaign.db (a new SQLite database holding that campaign's rows alone), files/ (what resuming and
promoting need: champions, each trial's final, best-evaluated and latest checkpoint, the checkpoints
trials start from, each run's resolved config, and the resume point of every trial that may go on)
and manifest.json (each file's recorded path and SHA-256). Checkpoints left out are marked deleted
in the archive, as `automl checkpoints --gc` marks those it frees. Restoring checks everything, then
copies the files and writes the rows in one transaction; `automl resume` goes on from there.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from datetime import datetime, timezone
from pathlib import Path

from starter_kit_schedule.db import transfer
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.states import TrialKind, TrialStatus

MANIFEST, DATABASE, FILES = "manifest.json", "campaign.db", "files"
RESUMABLE = (TrialStatus.QUEUED, TrialStatus.RUNNING)


class ArchiveError(Exception):
    """An archive that cannot be written or restored as asked; the message names the culprit."""


def carried_checkpoints(rows: transfer.Rows) -> set[int]:
    """The checkpoints an archive carries: stage champions, the checkpoints trials start from, and per
    trial its finals, its best-evaluated and its latest — what promotion, retrains and the report read."""
    keep = {r["champion_checkpoint_id"] for r in rows["stages"]} | {r["warm_start_checkpoint_id"] for r in rows["trials"]}
    best: dict[int, float] = {}
    for e in rows["evaluations"]:
        best[e["checkpoint_id"]] = max(best.get(e["checkpoint_id"], float("-inf")), e["score"])
    by_trial: dict[int, list[dict]] = {}
    for ck in rows["checkpoints"]:
        if not ck["deleted"]:
            by_trial.setdefault(ck["trial_id"], []).append(ck)
    for cks in by_trial.values():
        keep |= {ck["id"] for ck in cks if ck["kind"] == "final"}
        keep.add(max(cks, key=lambda ck: (ck["iteration"], ck["id"]))["id"])
        scored = [(best[ck["id"]], ck["id"]) for ck in cks if ck["id"] in best]
        if scored:
            keep.add(max(scored)[1])
    return {ck["id"] for ck in rows["checkpoints"] if ck["id"] in keep and not ck["deleted"]}


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _inside(path: Path, root: Path) -> bool:
    return path.resolve().is_relative_to(root.resolve())


def _archive_files(rows: transfer.Rows, carried: set[int]) -> list[Path]:
    """The files under the campaign's run folder to carry (missing ones are not carried)."""
    root = Path(rows["campaigns"][0]["run_root"])
    wanted = [Path(ck["path"]) for ck in rows["checkpoints"] if ck["id"] in carried]
    for t in rows["trials"]:
        if t["run_dir"]:
            wanted.append(Path(t["run_dir"]) / "resolved_config.json")
            if t["kind"] == TrialKind.LOST or t["status"] in RESUMABLE:  # where `automl resume` goes on from
                wanted.append(Path(t["run_dir"]) / "checkpoints" / "latest.pt")
    seen, out = set(), []
    for p in wanted:
        if p not in seen and _inside(p, root) and p.is_file():
            seen.add(p)
            out.append(p)
    return out


def archive_campaign(store: Store, campaign_id: str, dest: Path) -> dict:
    """Write (or replace) dest as an archive of the campaign; returns its manifest. A dest that holds
    anything but an archive of this campaign is refused."""
    with store.session() as s:
        rows = transfer.campaign_rows(s, campaign_id)
    if not rows["campaigns"]:
        raise ArchiveError(f"unknown campaign {campaign_id!r} (database {store.shown})")
    if broken := transfer.outside_references(rows):
        raise ArchiveError(f"campaign {campaign_id!r} points at checkpoints of other campaigns: {', '.join(broken)}")
    check_replaceable(dest, campaign_id)
    root = Path(rows["campaigns"][0]["run_root"])
    if not root.is_dir():  # its paths are recorded relative to where it ran: elsewhere every file looks gone
        raise ArchiveError(f"campaign {campaign_id!r}: its run folder {root} is not here ({Path.cwd()}); "
                           "run `automl archive` from the folder the campaign ran in")
    carried = carried_checkpoints(rows)
    files = _archive_files(rows, carried)
    missing = sorted(ck["path"] for ck in rows["checkpoints"] if ck["id"] in carried and not Path(ck["path"]).is_file())
    present = set(files)
    for ck in rows["checkpoints"]:  # not carried: gone for whoever restores it, as a gc'd file is
        if _inside(Path(ck["path"]), root) and Path(ck["path"]) not in present:
            ck["deleted"] = True
    for t in rows["trials"]:
        t["pid"] = None  # a process id means nothing on another machine (resume would signal it)
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", dir=dest.parent))
    try:
        entries = _pack(files, root, tmp)
        out = Store(f"sqlite:///{(tmp / DATABASE).resolve()}")
        try:
            with out.session() as s:
                transfer.insert_rows(s, rows)
        finally:
            out.dispose()
        manifest = {"campaign": campaign_id, "archived_at": datetime.now(timezone.utc).isoformat(),
                    "source": store.shown, "run_root": str(root), "files": entries,
                    "checkpoints": {"carried": len([c for c in rows["checkpoints"] if not c["deleted"]]),
                                    "recorded": len(rows["checkpoints"])},
                    "missing": missing}
        (tmp / MANIFEST).write_text(json.dumps(manifest, indent=2))
        _swap_in(tmp, dest)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return manifest


def _pack(files: list[Path], root: Path, tmp: Path) -> list[dict]:
    """Copy files into tmp/files/ (paths relative to the run folder), each content once: latest.pt is often
    a checkpoint's twin. Returns the manifest's entries."""
    entries, stored = [], {}  # sha256 → where it is archived
    for p in files:
        rel = Path(FILES) / os.path.relpath(p.resolve(), root.resolve())
        digest = _sha256(p)
        if digest not in stored:
            (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(p, tmp / rel)
            if _sha256(tmp / rel) != digest:  # replaced while it was copied: not one consistent file
                raise ArchiveError(f"{p} changed while it was archived; run `automl archive` again")
            stored[digest] = rel
        entries.append({"path": str(p), "archived": str(stored[digest]), "sha256": digest,
                        "bytes": (tmp / stored[digest]).stat().st_size})
    return entries


def check_replaceable(dest: Path, campaign_id: str) -> None:
    if not dest.exists():
        return
    if not dest.is_dir():
        raise ArchiveError(f"archive folder {dest}: a file is there, not a folder")
    try:
        held = json.loads((dest / MANIFEST).read_text())["campaign"]
    except (OSError, ValueError, KeyError, TypeError):
        if any(dest.iterdir()):
            raise ArchiveError(f"archive folder {dest}: holds something other than a campaign archive "
                               f"(no readable {MANIFEST}); choose another") from None
        return
    if held != campaign_id:
        raise ArchiveError(f"archive folder {dest}: holds the archive of campaign {held!r}, not {campaign_id!r}")


def _swap_in(tmp: Path, dest: Path) -> None:
    """Replace dest by tmp with no moment at which neither exists."""
    if dest.exists():
        old = dest.with_name(f".{dest.name}.old")
        shutil.rmtree(old, ignore_errors=True)
        dest.rename(old)
        tmp.rename(dest)
        shutil.rmtree(old)
    else:
        tmp.rename(dest)


def read_manifest(src: Path) -> dict:
    if not (src / MANIFEST).is_file() or not (src / DATABASE).is_file():
        raise ArchiveError(f"{src}: not a campaign archive (expected {MANIFEST} and {DATABASE}; "
                           f"`automl archive CAMPAIGN --to DIR` writes one)")
    try:
        manifest = json.loads((src / MANIFEST).read_text())
    except ValueError as err:
        raise ArchiveError(f"{src / MANIFEST}: unreadable manifest ({err})") from None
    if not isinstance(manifest, dict) or not {"campaign", "files"} <= manifest.keys():
        raise ArchiveError(f"{src / MANIFEST}: not an archive manifest (expected the keys campaign and files)")
    return manifest


def restore_campaign(src: Path, store: Store) -> dict:
    """Put an archive's campaign into store and its files back at their recorded paths. Everything
    is checked first; a database that already uses one of its ids, or a different file at one of its
    paths, is refused."""
    manifest = read_manifest(src)
    campaign_id = manifest["campaign"]
    archived = Store(f"sqlite:///{(src / DATABASE).resolve()}", readonly=True)
    try:
        with archived.session() as s:
            rows = transfer.campaign_rows(s, campaign_id)
    finally:
        archived.dispose()
    if not rows["campaigns"]:
        raise ArchiveError(f"{src / DATABASE}: holds no campaign {campaign_id!r} (its manifest's)")
    copies = []
    for entry in manifest["files"]:
        packed, target = src / entry["archived"], Path(entry["path"])
        if not packed.is_file() or _sha256(packed) != entry["sha256"]:
            raise ArchiveError(f"{packed}: missing or changed since it was archived (manifest sha256 {entry['sha256'][:12]}…)")
        if target.exists():
            if not target.is_file() or _sha256(target) != entry["sha256"]:
                raise ArchiveError(f"{target}: a different file is already there; move it away to restore {campaign_id!r}")
            continue
        copies.append((packed, target))
    with store.session() as s:
        if taken := transfer.taken_ids(s, rows):
            shown = ", ".join(taken[:4]) + (f" and {len(taken) - 4} more" if len(taken) > 4 else "")
            raise ArchiveError(f"database {store.shown} already holds {shown}; restore {campaign_id!r} into "
                               f"another: --db sqlite:///runs/{campaign_id}.db")
    written: list[Path] = []
    try:
        for packed, target in copies:
            target.parent.mkdir(parents=True, exist_ok=True)
            part = target.with_name(target.name + ".restoring")
            shutil.copy2(packed, part)
            part.rename(target)
            written.append(target)
        with store.session() as s:
            transfer.insert_rows(s, rows)
    except BaseException:
        for target in written:  # the rows did not land: the files they would have named go too
            target.unlink(missing_ok=True)
        raise
    outside = [ck["path"] for ck in rows["checkpoints"]
               if not ck["deleted"] and not Path(ck["path"]).is_file()]
    return {"campaign": campaign_id, "files": len(copies), "already_there": len(manifest["files"]) - len(copies),
            "missing": outside}
