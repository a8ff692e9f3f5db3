"""Policy exports that other people's tools load (issue 37): an ONNX actor, the organisers' kit's
skrl checkpoint, a motrix-deploy artifact, besides this project's own weights-only copy (`pt`).

`check_export` validates everything (format, checkpoint, the observation groups the format can
carry, the output path, the libraries the format needs) and writes nothing; `run_export` then
records observations with the policy in its env, builds the file beside `--out`, loads it back with
the other side's own library, compares its actions with the checkpoint's, and only then renames it
into place. Each third-party library has one owner module here: `onnx_export` (onnx, onnxruntime),
`skrl_export` (skrl), `deploy_export` (motrix_deploy); `policy` reads the checkpoint (through the
trainer, rsl-rl's owner) and the robot (through `starter_kit`).
"""

from __future__ import annotations

import contextlib
import importlib
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

FORMATS = ("pt", "onnx", "skrl", "motrix-deploy")
TOLERANCE = 1e-4  # the largest |action difference| an export may show against its checkpoint
OWNERS = {"onnx": ("onnx_export",), "skrl": ("skrl_export",), "motrix-deploy": ("onnx_export", "deploy_export")}
INSTALL_HINT = {
    "onnx_export": "pip install -e '.[export]'",
    "skrl_export": "pip install -e '.[export]'",
    # its pins (pydantic, onnxruntime, gymnasium) are older than this project's: see the Makefile
    "deploy_export": "make install (pip install --no-deps motrix-deploy==0.4.0 motrix-env-core==0.4.0)",
}


class ExportError(Exception):
    """An export the checkpoint, the output path or the installed libraries do not allow (bad input)."""


class VerificationError(RuntimeError):
    """The file, loaded back with the other side's library, acts unlike the checkpoint: a bug, not
    bad input. Nothing was written."""


@dataclass(frozen=True)
class ExportPlan:
    """A validated export: nothing has been read beyond the checkpoint, nothing written."""

    checkpoint: Path
    fmt: str
    out: Path
    force: bool
    meta: object  # CheckpointMeta


@dataclass
class ExportReport:
    path: Path
    fmt: str
    size_bytes: int
    inputs: list[tuple[str, int]]  # the actor's observation groups, in input order
    samples: int = 0  # recorded observations the export was compared on
    worlds: int = 0
    steps: int = 0
    max_action_error: float | None = None
    max_value_error: float | None = None  # skrl: the critic too
    notes: list[str] = field(default_factory=list)


def check_export(checkpoint: Path, fmt: str, out: Path, force: bool = False) -> ExportPlan:
    """Refuse a bad export before any work: unknown format, unreadable checkpoint, observation groups
    or networks the format cannot carry, an output path in the way, a missing library."""
    from starter_kit_schedule.trainer.checkpoint import check_references, load_checkpoint

    if fmt not in FORMATS:
        raise ExportError(f"--format {fmt!r}: expected one of {', '.join(FORMATS)}")
    checkpoint, out = Path(checkpoint), Path(out)
    meta, _ = load_checkpoint(checkpoint)
    if fmt != "pt":
        import starter_kit
        from starter_kit_schedule.export.policy import check_carried

        if meta.env_id not in starter_kit.known_env_ids():  # the export records observations in it
            raise ExportError(f"checkpoint {checkpoint}: its metadata names env id {meta.env_id!r}, unknown here "
                              f"(known: {', '.join(starter_kit.known_env_ids())}); a {fmt} export runs the policy "
                              "in the env it was trained on")
        check_references(meta, checkpoint, reward=False)  # and the settings its policy needs fit that env
        check_carried(meta, fmt, checkpoint)
    _check_out(out, fmt, force)
    for owner in OWNERS.get(fmt, ()):
        try:
            module = importlib.import_module(f"{__name__}.{owner}")
        except ImportError as err:
            raise ExportError(f"the {fmt} export needs {err.name}, which is not installed: "
                              f"{INSTALL_HINT[owner]}") from None
        module.check_available()
    return ExportPlan(checkpoint, fmt, out, force, meta)


def _check_out(out: Path, fmt: str, force: bool) -> None:
    if out.is_symlink():
        raise ExportError(f"--out {out} is a symbolic link; give the real path")
    folder = fmt == "motrix-deploy"  # an artifact is a folder: manifest.json and the policy
    if out.exists():
        if not force:
            raise ExportError(f"--out {out} exists; refusing to overwrite it (--force replaces it)")
        if folder and not (out / "manifest.json").is_file():
            raise ExportError(f"--out {out} exists and is not a motrix-deploy artifact (no manifest.json): "
                              "--force replaces only an earlier artifact")
        if not folder and not out.is_file():
            raise ExportError(f"--out {out} is a folder; a {fmt} export is one file")
    parent = out.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ExportError(f"--out {out}: cannot write in {parent}")


@contextlib.contextmanager
def replacing(out: Path, force: bool) -> Iterator[Path]:
    """A temporary path beside `out` to write (a file or a folder) and check; when the block ends
    without an error it is renamed into place (replacing `out` only under --force), else removed."""
    out.parent.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.", suffix=".tmp"))
    try:
        tmp = scratch / out.name
        yield tmp
        if out.exists() or out.is_symlink():
            if not force:
                raise ExportError(f"--out {out} appeared while the export ran; left it as it was")
            os.replace(out, scratch / f"{out.name}.replaced")  # removed with the scratch folder
        os.replace(tmp, out)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def run_export(plan: ExportPlan, worlds: int = 4, steps: int = 250, seed: int = 0) -> ExportReport:
    """Record, build, verify with the other side's library, then rename into place (see module doc)."""
    if plan.fmt == "pt":
        from starter_kit_schedule.trainer.checkpoint import export_weights

        path = export_weights(plan.checkpoint, plan.out)
        inputs = [(g, plan.meta.obs_dims[g]) for g in plan.meta.obs_groups["actor"]]
        return ExportReport(path, plan.fmt, path.stat().st_size, inputs)

    from starter_kit_schedule.export.policy import read_policy, record

    policy = read_policy(plan.checkpoint)
    rec = record(policy, worlds=worlds, steps=steps, seed=seed)
    report = ExportReport(plan.out, plan.fmt, 0, policy.actor.inputs, samples=rec.samples, worlds=worlds,
                          steps=steps)
    with replacing(plan.out, plan.force) as tmp:
        if plan.fmt == "onnx":
            from starter_kit_schedule.export import onnx_export

            tmp.write_bytes(onnx_export.onnx_bytes(policy, rec.contract))
            actions = onnx_export.run_onnx(tmp, rec.actor_obs)
        elif plan.fmt == "skrl":
            from starter_kit_schedule.export import skrl_export

            skrl_export.write_skrl(tmp, policy)
            actions, values = skrl_export.skrl_outputs(tmp, policy, rec.actor_obs, rec.critic_obs)
            report.max_value_error = _max_error(values, rec.values, "values", plan.fmt, scale=max(
                1.0, float(abs(rec.values).max())))
            report.notes.append(skrl_export.LAYOUT_NOTE.format(
                obs=policy.actor.in_dim, states=policy.critic.in_dim,
                actor=list(policy.actor.hidden), critic=list(policy.critic.hidden)))
        else:
            from starter_kit_schedule.export import deploy_export, onnx_export

            deploy_export.write_deploy(tmp, onnx_export.onnx_bytes(policy, rec.contract), policy, rec.contract)
            actions, summary = deploy_export.deploy_outputs(tmp, rec.actor_obs)
            report.notes.append(f"motrix-deploy inspect: valid={summary['valid']}, task {summary['task']['name']}, "
                                f"observation {summary['observation_size']}, action {summary['action_size']}, "
                                f"control period {summary['control_period_s']} s")
        report.max_action_error = _max_error(actions, rec.actions, "actions", plan.fmt)
    report.size_bytes = sum(p.stat().st_size for p in ([plan.out] if plan.out.is_file() else plan.out.rglob("*"))
                            if p.is_file())
    return report


def _max_error(got, want, what: str, fmt: str, scale: float = 1.0) -> float:
    import numpy as np

    err = float(np.max(np.abs(np.asarray(got, dtype=np.float64) - np.asarray(want, dtype=np.float64))))
    if not np.isfinite(err) or err > TOLERANCE * scale:
        raise VerificationError(f"{fmt} export: its {what} differ from the checkpoint's by up to {err:.3g} "
                          f"(tolerance {TOLERANCE * scale:.3g}); nothing written")
    return err


__all__ = ["FORMATS", "ExportError", "VerificationError", "ExportPlan", "ExportReport", "check_export", "run_export"]
