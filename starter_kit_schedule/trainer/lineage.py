"""A checkpoint's ancestry: the chain of warm-started training legs that made it, oldest first.

A warm start records the whole chain in the new run's checkpoints (`CheckpointMeta.lineage`), with
each handed-on file's sha256, because the path alone is not an identity: a shipped file such as
`pretrained/flat_walker_kit_fast.pt` is replaced by its successor, and a later walk from the path
would find the wrong weights. Checkpoints made before lineages were recorded are walked through the
files their warm starts name, as far as those files are here and older than the leg that read them;
a replaced file that git tracks is read from the newest commit whose version predates that leg.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from starter_kit_schedule.trainer.checkpoint import CheckpointError, CheckpointMeta, Leg, load_checkpoint


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def leg_of(meta: CheckpointMeta, path: Path | str, sha256: str) -> Leg:
    """The leg that handed on the checkpoint `meta` (read from `path`, whose bytes hash to `sha256`)."""
    shared = set(Leg.model_fields) - {"checkpoint", "sha256"}  # the rest are the metadata's own fields
    return Leg(checkpoint=str(path), sha256=sha256, **{name: getattr(meta, name) for name in shared})


@dataclass(frozen=True)
class Lineage:
    legs: tuple[Leg, ...]  # oldest first; the last one is the checkpoint asked about
    sources: tuple[str, ...]  # per leg: "recorded" (in a checkpoint's lineage), "disk" or "git" (walked), "this file"
    gap: str | None  # why the chain stops before a run from scratch; None: it starts from scratch


def parent_checkpoint(leg: Leg) -> str | None:
    """The checkpoint the leg started from: its warm start, or a distillation's teacher; None: from scratch."""
    cfg = json.loads(leg.train_config_json)
    if cfg.get("distill"):
        return cfg["distill"]["teacher"]
    return (cfg.get("warm_start") or {}).get("checkpoint")


def lineage(path: Path | str, meta: CheckpointMeta | None = None) -> Lineage:
    """The legs that made the checkpoint at `path` (`meta`: its metadata, if the caller has loaded it
    already): the ones its metadata records, then older ones walked through warm-start paths (on
    disk, else in git). An ancestor that cannot be read or identified ends the chain with a gap,
    never with an error: only `path` itself must load."""
    path = Path(path)
    if meta is None:
        meta, _ = load_checkpoint(path)
    legs = [*meta.lineage, leg_of(meta, path, file_sha256(path))]
    sources = ["recorded"] * len(meta.lineage) + ["this file"]
    gap = meta.lineage_gap if meta.lineage else None
    seen = {leg.sha256 for leg in legs}
    history = _History()
    while gap is None and (start := parent_checkpoint(legs[0])) is not None:
        parent, child = Path(start), legs[0]
        which = f"{parent} (the warm start of the leg of seed {child.seed}, {child.reward_id})"
        started = run_started(child)  # what the child read must be older than the child's run
        fresh = lambda found: found is not None and found[1] not in seen and found[0].created < started  # noqa: E731
        found, source = None, "disk"
        if parent.is_file():
            try:
                pmeta, _ = load_checkpoint(parent)
            except CheckpointError as err:
                gap = f"{which}: {err}"
                break
            found = (pmeta, file_sha256(parent), str(parent))
        if not fresh(found):  # missing, or replaced since: look for what the child read in git
            why = "holds a newer checkpoint than the one that leg read" if found else "is not here"
            found = history.replaced(parent, started) if found else history.copy_of(parent, started)
            source = "git"
            if not fresh(found):
                gap = f"{which} {why}, and git has no version of it that fits"
                break
        pmeta, sha, where = found
        legs.insert(0, leg_of(pmeta, where, sha))
        sources.insert(0, source)
        seen.add(sha)
        if pmeta.lineage:  # a recorded chain further back: trust it and stop walking
            legs[:0] = pmeta.lineage
            sources[:0] = ["recorded"] * len(pmeta.lineage)
            gap = pmeta.lineage_gap
    return Lineage(legs=tuple(legs), sources=tuple(sources), gap=gap)


def run_started(leg: Leg) -> float:
    """When the leg's run began: recorded; else its run folder's first TensorBoard event file (named
    by the time it was opened); else the handed-on checkpoint's time less the run's wall time."""
    if leg.run_started is not None:
        return leg.run_started
    run_dir = Path(json.loads(leg.train_config_json).get("run_dir", ""))
    stamps = [int(m.group(1)) for p in run_dir.glob("events.out.tfevents.*")
              if (m := re.match(r"events\.out\.tfevents\.(\d+)\.", p.name))] if run_dir.is_dir() else []
    if stamps:  # whole seconds: the run began within the second after the first one
        return min(stamps) + 1.0
    return leg.created - (leg.train_wall_s or 0.0)


class _History:
    """The checkpoint versions git holds (every committed *.pt, newest commit first) in the repository
    around a path, read once per repository per walk."""

    def __init__(self):
        self._versions: dict[Path, list[tuple[str, str, CheckpointMeta, str]]] = {}  # commit, path, meta, sha256

    def versions(self, top: Path) -> list[tuple[str, str, CheckpointMeta, str]]:
        if top not in self._versions:
            self._versions[top] = _read_history(top)
        return self._versions[top]

    def replaced(self, path: Path, before: float) -> tuple[CheckpointMeta, str, str] | None:
        """The newest committed version of `path` made before `before`: what a leg read before the file
        at the path was replaced."""
        if (top := _repo_of(path, or_cwd=False)) is None:
            return None
        rel = path.resolve().relative_to(top).as_posix()
        for commit, where, meta, sha in self.versions(top):
            if where == rel and meta.created < before:
                return meta, sha, f"git:{commit[:12]}:{where}"
        return None

    def copy_of(self, path: Path, before: float) -> tuple[CheckpointMeta, str, str] | None:
        """A committed export of the missing run checkpoint `path` (<run>/checkpoints/model_<it>.pt) in
        the repository around it (or around the working directory): the same run folder and
        iteration in its metadata, made before `before` (a reused folder name made later is another run)."""
        if not path.stem.startswith("model_") or not path.stem[6:].isdigit():
            return None
        if (top := _repo_of(path, or_cwd=True)) is None:
            return None
        run_dir, iteration = os.path.normpath(path.parent.parent), int(path.stem[6:])
        for commit, where, meta, sha in self.versions(top):
            recorded = json.loads(meta.train_config_json).get("run_dir", "")
            if meta.iteration == iteration and meta.created < before and os.path.normpath(recorded) == run_dir:
                return meta, sha, f"git:{commit[:12]}:{where}"
        return None


def _git(args: list[str], cwd: Path, text: bool = True):
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=text, timeout=60, check=True).stdout


def _repo_of(path: Path, or_cwd: bool) -> Path | None:
    """The top of the git work tree holding `path` (its nearest existing folder), else (`or_cwd`) the
    working directory's; None outside git."""
    folder = path.resolve().parent
    while not folder.is_dir():
        folder = folder.parent
    for where in (folder, Path.cwd()) if or_cwd else (folder,):
        try:
            return Path(_git(["rev-parse", "--show-toplevel"], where).strip())
        except (OSError, subprocess.SubprocessError):
            continue
    return None


def _read_history(top: Path) -> list[tuple[str, str, CheckpointMeta, str]]:
    out = []
    try:
        log = _git(["log", "--format=@%H", "--name-only", "--diff-filter=AM", "--", "*.pt"], top)
    except (OSError, subprocess.SubprocessError):
        return out
    commit = ""
    with tempfile.TemporaryDirectory() as tmp:
        for line in log.splitlines():
            if line.startswith("@"):
                commit = line[1:]
            elif line.strip():
                try:
                    blob = _git(["show", f"{commit}:{line}"], top, text=False)
                    copy = Path(tmp) / "version.pt"
                    copy.write_bytes(blob)
                    meta, _ = load_checkpoint(copy)
                except (subprocess.SubprocessError, CheckpointError):
                    continue
                out.append((commit, line, meta, hashlib.sha256(blob).hexdigest()))
    return out


def replay_configs(chain: Lineage, out_root: Path) -> list[tuple[str, dict]]:
    """(run folder, train config) per leg that re-runs the chain from scratch into fresh folders
    under `out_root`: each leg warm-starts from the previous replayed leg's checkpoint at the same
    iteration, keeps the original total_steps (the training progress that schedules depend on) and
    stops where the original handed on (stop_at_steps)."""
    if chain.gap is not None:
        raise CheckpointError(f"the chain does not reach a run from scratch ({chain.gap}): a replay cannot start it")
    out = []
    previous: Path | None = None
    for number, leg in enumerate(chain.legs, start=1):
        if leg.averaged_from:
            raise CheckpointError(f"leg {number} ({leg.checkpoint}) is an average of {len(leg.averaged_from)} "
                                  "checkpoints: a replay cannot re-make it")
        if leg.symmetrized_from:
            raise CheckpointError(f"leg {number} ({leg.checkpoint}) was symmetrised after training "
                                  f"(`automl symmetrize` of {leg.symmetrized_from}): a replay cannot re-make it")
        cfg = json.loads(leg.train_config_json)
        name = f"leg{number:02d}_{Path(cfg.pop('run_dir', 'run')).name}"
        cfg.pop("deadline_s", None)
        cfg["stop_at_steps"] = leg.env_steps  # a warm-started run counts its steps from 0
        if previous is not None:
            if cfg.get("distill"):  # a distilled leg copies the previous one instead of starting from it
                cfg["distill"]["teacher"] = str(previous)
            else:
                cfg["warm_start"]["checkpoint"] = str(previous)
        run_dir = out_root / name
        previous = run_dir / "checkpoints" / f"model_{leg.iteration:06d}.pt"
        out.append((str(run_dir), cfg))
    return out
