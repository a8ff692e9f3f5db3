"""`automl submit` (issue 37): a pack built from a recorded small campaign whose champion is the
shipped fast walker — every file checked: the exports load, the video's length and frames, the
document's sections and images, the manifest's hashes; bad input writes nothing."""

from __future__ import annotations

import hashlib
import json
import re
import shutil
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from typer.testing import CliRunner

from helpers import recorded_campaign
from starter_kit_schedule.cli import app
from starter_kit_schedule.db import repo
from starter_kit_schedule.export import deploy_export, onnx_export, skrl_export
from starter_kit_schedule.export.policy import read_policy, record
from starter_kit_schedule.submission import SubmissionError, build_pack, check_submission
from starter_kit_schedule.submission.document import SECTIONS
from starter_kit_schedule.submission.pdf import pdf_summary
from starter_kit_schedule.submission.video import FPS

FAST = Path(__file__).resolve().parents[1] / "starter_kit_schedule" / "pretrained" / "flat_walker_kit_fast.pt"


@pytest.fixture
def campaign(tmp_path, task_plugin):
    """The recorded campaign with the walker as its flat champion's checkpoint file."""
    store = recorded_campaign(tmp_path)
    with store.session() as s:
        champ = repo.checkpoint(s, repo.campaign(s, "rec").stages[0].champion_checkpoint_id)
        shutil.copy(FAST, champ.path)
    return store


def test_a_pack_holds_verified_exports_a_captioned_video_and_the_document(campaign, tmp_path):
    out = tmp_path / "pack"
    manifest = build_pack(campaign, check_submission(campaign, "rec", out, video_seconds=3.0),
                          export_worlds=1, export_steps=40)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".pack")]  # no scratch left
    files = {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()}
    assert files == set(manifest["files"]) | {"manifest.json"}
    for name, digest in manifest["files"].items():
        assert hashlib.sha256((out / name).read_bytes()).hexdigest() == digest
    assert [c["stage"] for c in manifest["champions"]] == ["flat"]  # 'bumps' has no champion

    # the exports load with the other side's libraries and act as the walker does
    policy = read_policy(FAST)
    rec = record(policy, worlds=1, steps=30, seed=3)
    onnx = onnx_export.run_onnx(out / "policies/flat/policy.onnx", rec.actor_obs)
    skrl, _ = skrl_export.skrl_outputs(out / "policies/flat/best_agent.pt", policy, rec.actor_obs, rec.critic_obs)
    deploy, summary = deploy_export.deploy_outputs(out / "policies/flat/motrix-deploy", rec.actor_obs)
    for actions in (onnx, skrl, deploy):
        assert np.abs(actions - rec.actions).max() < 1e-5
    assert summary["valid"] and (out / "policies/flat/weights.pt").stat().st_size > 10_000

    # one clip (the one champion) of at most the asked seconds, captioned with official points
    frames = iio.imread(out / "video.mp4", index=None)
    (clip,) = manifest["video"]["clips"]
    assert len(frames) == clip["frames"] and clip["seconds"] == pytest.approx(len(frames) / FPS)
    assert clip["ended"] == "episode" and clip["seconds"] == pytest.approx(1.0)  # the smoke plan's 1 s episodes
    assert frames.shape[1:] == (360, 640, 3) and clip["max_points"] == 20 and clip["scored_as"] == "round of 10 dogs"
    band, scene = frames[-1][:20].mean(), frames[-1][200:].mean()
    assert band < 60 < scene  # the caption's dark band across the top

    doc = (out / "technical_document.md").read_text()
    headings = re.findall(r"^## (.+)$", doc, flags=re.M)
    assert headings == list(SECTIONS)
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", doc)
    assert "figures/timeline.png" in images and "figures/curves_flat.png" in images
    for image in images:
        assert (out / image).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "learning_rate" in doc and "flat_nav_v3" in doc and "9.00 / 20" in doc  # params, reward, re-evaluation
    assert json.loads((out / "manifest.json").read_text())["campaign"] == "rec"
    pdf = pdf_summary(out / "technical_document.pdf")
    assert pdf["pages"] >= 2 and pdf["images"] == len(images) and all(h in pdf["text"] for h in SECTIONS)


def test_bad_input_is_refused_before_anything_is_written(campaign, tmp_path):
    taken = tmp_path / "taken"
    taken.mkdir()
    for out, seconds, culprit in ((taken, 60.0, "exists"), (tmp_path / "a", 181.0, "--video-seconds 181"),
                                  (tmp_path / "b", 0.0, "--video-seconds 0")):
        with pytest.raises(SubmissionError, match=culprit):
            check_submission(campaign, "rec", out, seconds)
    with pytest.raises(SubmissionError, match="unknown campaign 'nope'; known: rec"):
        check_submission(campaign, "nope", tmp_path / "c")
    with campaign.session() as s:
        missing = Path(repo.checkpoint(s, repo.campaign(s, "rec").stages[0].champion_checkpoint_id).path)
    missing.unlink()
    with pytest.raises(SubmissionError, match=f"stage flat's champion {missing} is missing"):
        check_submission(campaign, "rec", tmp_path / "d")
    assert not any((tmp_path / name).exists() for name in "abcd") and not any(taken.iterdir())
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no scratch folder either


def test_the_cli_says_what_is_wrong_in_one_line_and_exits_2(campaign, tmp_path):
    result = CliRunner().invoke(app, ["submit", "rec", "--out", str(tmp_path / "p"), "--db",
                                      f"sqlite:///{tmp_path / 'db.sqlite'}", "--video-seconds", "200"])
    assert result.exit_code == 2 and not (tmp_path / "p").exists()
    assert result.output.strip().count("\n") == 0 and "--video-seconds 200" in result.output
