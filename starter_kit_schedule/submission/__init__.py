"""What a competitor hands in (issue 37): for a campaign's champions, the policy exports, a
captioned video of at most three minutes, and a technical-document draft (Markdown and PDF) built
from the record.

`check_submission` validates everything (the campaign, its champions, their files and exports, the
output folder, the video length) and writes nothing; `build_pack` writes the pack into a scratch
folder beside `--out` and renames it into place only when every file is written and verified.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

from starter_kit_schedule.export import ExportError, check_export, run_export
from starter_kit_schedule.status import report as status_report

PACK_FORMATS = {"onnx": "policy.onnx", "skrl": "best_agent.pt", "motrix-deploy": "motrix-deploy", "pt": "weights.pt"}


class SubmissionError(Exception):
    """A pack the campaign, its files or the output path do not allow (bad input); nothing written."""


@dataclass(frozen=True)
class Champion:
    stage: str
    env_id: str
    checkpoint: Path
    env_overrides: dict  # the stage's held-out evaluation env: the engine it is judged in


@dataclass(frozen=True)
class SubmissionPlan:
    campaign: str
    out: Path
    champions: tuple[Champion, ...]
    video_seconds: float


def check_submission(store, campaign: str, out: Path, video_seconds: float = 60.0) -> SubmissionPlan:
    from starter_kit_schedule.db import repo
    from starter_kit_schedule.plan import plan_from_json
    from starter_kit_schedule.submission.video import MAX_SECONDS

    out = Path(out)
    if out.exists() or out.is_symlink():
        raise SubmissionError(f"--out {out} exists; refusing to write into it (give a new folder)")
    if not 0 < video_seconds <= MAX_SECONDS:
        raise SubmissionError(f"--video-seconds {video_seconds:g}: expected more than 0 and at most {MAX_SECONDS:g} "
                              "(the organisers' limit)")
    try:
        r = status_report(store, campaign)
    except LookupError as err:
        raise SubmissionError(str(err)) from None
    with store.session() as s:
        plan = plan_from_json(repo.campaign(s, campaign).plan)
    champions = []
    for st in r["stages"]:
        if st["champion"] is None:
            continue
        path = Path(st["champion"]["checkpoint"])
        if not path.is_file():
            raise SubmissionError(f"stage {st['name']}'s champion {path} is missing (moved, or recorded on another "
                                  "machine): put it back at that path")
        for fmt, name in PACK_FORMATS.items():
            try:
                check_export(path, fmt, out / "policies" / st["name"] / name)
            except ExportError as err:
                raise SubmissionError(f"stage {st['name']}: {err}") from None
        champions.append(Champion(st["name"], st["env_id"], path, plan.eval_env_overrides(plan.stage(st["name"]))))
    try:
        from starter_kit_schedule.submission import pdf
        pdf.check_available()
    except ImportError as err:
        raise SubmissionError(f"the technical document's PDF needs {err.name}, which is not installed: "
                              "pip install -e '.[export]'") from None
    if not champions:
        states = ", ".join(f"{st['name']} ({st['status']})" for st in r["stages"])
        raise SubmissionError(f"campaign {campaign} has no champion yet (stages: {states}); a pack needs at least one")
    return SubmissionPlan(campaign, out, tuple(champions), video_seconds)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def build_pack(store, plan: SubmissionPlan, export_worlds: int = 4, export_steps: int = 250) -> dict:
    """Write the pack (see the module doc); return its manifest."""
    from starter_kit_schedule.submission.document import write_document
    from starter_kit_schedule.submission.video import Clip, film

    plan.out.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(dir=plan.out.parent, prefix=f".{plan.out.name}.", suffix=".tmp"))
    try:
        exports: dict[str, dict] = {}
        for champ in plan.champions:
            exports[champ.stage] = {}
            for fmt, name in PACK_FORMATS.items():
                target = scratch / "policies" / champ.stage / name
                rep = run_export(check_export(champ.checkpoint, fmt, target), worlds=export_worlds, steps=export_steps)
                exports[champ.stage][fmt] = {"file": str(target.relative_to(scratch)),
                                             "max_action_error": rep.max_action_error}
        per_clip = plan.video_seconds / len(plan.champions)
        clips = film([Clip(c.stage, c.env_id, c.checkpoint, c.env_overrides, per_clip) for c in plan.champions],
                     scratch / "video.mp4")
        doc = write_document(store, plan.campaign, scratch, exports, clips)
        from starter_kit_schedule.submission.pdf import markdown_to_pdf
        markdown_to_pdf(doc, doc.with_suffix(".pdf"))
        files = sorted(p for p in scratch.rglob("*") if p.is_file())
        manifest = {
            "campaign": plan.campaign,
            "champions": [{"stage": c.stage, "env_id": c.env_id, "checkpoint": str(c.checkpoint),
                           "checkpoint_sha256": _sha256(c.checkpoint)} for c in plan.champions],
            "exports": exports, "video": {"file": "video.mp4", "clips": [asdict(c) for c in clips]},
            "document": str(doc.relative_to(scratch)), "document_pdf": str(doc.with_suffix(".pdf").relative_to(scratch)),
            "files": {str(p.relative_to(scratch)): _sha256(p) for p in files},
        }
        (scratch / "manifest.json").write_text(json.dumps(manifest, indent=2))
        if plan.out.exists():
            raise SubmissionError(f"--out {plan.out} appeared while the pack was built; left it as it was")
        os.replace(scratch, plan.out)
        return manifest
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
