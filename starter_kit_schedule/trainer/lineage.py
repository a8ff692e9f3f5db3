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
    return Leg(checkpoint=str(path), sha256=sha256, env_id=meta.env_id, reward_id=meta.reward_id, seed=meta.seed,
               iteration=meta.iteration, env_steps=meta.env_steps, git_revision=meta.git_revision,
               created=meta.created, train_wall_s=meta.train_wall_s, train_config_json=meta.train_config_json,
               averaged_from=meta.averaged_from)


@dataclass(frozen=True)
class Lineage:
    legs: tuple[Leg, ...]  # oldest first; the last one is the checkpoint asked about
    found_on_disk: int  # how many of the oldest legs were not recorded but found (on disk or in git) by their paths
    gap: str | None  # why the chain stops before a run from scratch; None: it starts from scratch


def warm_start_of(leg: Leg) -> dict | None:
    return json.loads(leg.train_config_json).get("warm_start")


def lineage(path: Path | str) -> Lineage:
    """The legs that made the checkpoint at `path`: recorded ones, then older ones found on disk."""
    path = Path(path)
    meta, _ = load_checkpoint(path)
    legs = [*meta.lineage, leg_of(meta, path, file_sha256(path))]
    gap = meta.lineage_gap if meta.lineage else None
    on_disk = 0
    seen = {leg.sha256 for leg in legs}
    history = _History(path)
    while gap is None and (ws := warm_start_of(legs[0])) is not None:
        parent = Path(ws["checkpoint"])
        child = legs[0]
        which = f"{parent} (the warm start of the leg of seed {child.seed}, {child.reward_id})"
        # the file at the path must predate the run that read it; a newer one replaced what it read
        started = child.created - (child.train_wall_s or 0.0)
        if not parent.is_file():
            found = history.copy_of(parent)
            if found is None:
                gap = f"{which} is not here, nor a committed copy of it"
                break
        else:
            pmeta, _ = load_checkpoint(parent)
            found = (pmeta, file_sha256(parent), str(parent))
            if found[1] in seen or pmeta.created >= started:
                found = history.replaced(parent, started)
                if found is None:
                    gap = f"{which} holds a newer checkpoint than the one that leg read, and git has no older version"
                    break
        pmeta, sha, source = found
        legs.insert(0, leg_of(pmeta, source, sha))
        seen.add(sha)
        on_disk += 1
        if pmeta.lineage:  # a recorded chain further back: trust it and stop walking
            legs[:0] = pmeta.lineage
            gap = pmeta.lineage_gap
            break
    return Lineage(legs=tuple(legs), found_on_disk=on_disk, gap=gap)


class _History:
    """The checkpoint versions git holds (every committed *.pt, newest commit first), read once per walk."""

    def __init__(self, near: Path):
        self._versions: list[tuple[str, str, CheckpointMeta, str]] | None = None  # commit, path, meta, sha256
        self._near = near

    def versions(self) -> list[tuple[str, str, CheckpointMeta, str]]:
        if self._versions is None:
            self._versions = _read_history(self._near)
        return self._versions

    def replaced(self, path: Path, before: float) -> tuple[CheckpointMeta, str, str] | None:
        """The newest committed version of `path` made before `before`: what a leg read before the file
        at the path was replaced."""
        rel = _repo_relative(path)
        for commit, where, meta, sha in self.versions():
            if where == rel and meta.created < before:
                return meta, sha, f"git:{commit[:12]}:{where}"
        return None

    def copy_of(self, path: Path) -> tuple[CheckpointMeta, str, str] | None:
        """A committed export of the missing run checkpoint `path` (<run>/checkpoints/model_<it>.pt): the
        same run folder and iteration in its metadata."""
        if not path.stem.startswith("model_") or not path.stem[6:].isdigit():
            return None
        run_dir, iteration = str(path.parent.parent), int(path.stem[6:])
        for commit, where, meta, sha in self.versions():
            if meta.iteration == iteration and json.loads(meta.train_config_json).get("run_dir") == run_dir:
                return meta, sha, f"git:{commit[:12]}:{where}"
        return None


def _git(args: list[str], cwd: Path, text: bool = True):
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=text, timeout=60, check=True).stdout


def _repo_relative(path: Path) -> str | None:
    try:
        top = Path(_git(["rev-parse", "--show-toplevel"], path.resolve().parent).strip())
        return path.resolve().relative_to(top).as_posix()
    except (OSError, subprocess.SubprocessError, ValueError):
        return None


def _read_history(near: Path) -> list[tuple[str, str, CheckpointMeta, str]]:
    out = []
    try:
        top = Path(_git(["rev-parse", "--show-toplevel"], near.resolve().parent).strip())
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
    """(run folder, train config) per leg that re-runs the chain from its first leg into fresh folders
    under `out_root`: each leg warm-starts from the previous replayed leg's checkpoint at the same
    iteration and trains for exactly the env steps the original handed on. The first leg keeps its
    own warm start (if the chain has a gap, the file it names)."""
    out = []
    previous: Path | None = None
    for number, leg in enumerate(chain.legs, start=1):
        if leg.averaged_from:
            raise CheckpointError(f"leg {number} ({leg.checkpoint}) is an average of {len(leg.averaged_from)} "
                                  "checkpoints: a replay cannot re-make it")
        cfg = json.loads(leg.train_config_json)
        name = f"leg{number:02d}_{Path(cfg.pop('run_dir', 'run')).name}"
        cfg.pop("deadline_s", None)
        cfg["total_steps"] = leg.env_steps  # a warm-started run counts its steps from 0
        if cfg.get("warm_start") is not None and previous is not None:
            cfg["warm_start"]["checkpoint"] = str(previous)
        run_dir = out_root / name
        previous = run_dir / "checkpoints" / f"model_{leg.iteration:06d}.pt"
        out.append((str(run_dir), cfg))
    return out

