"""Writing to the archive: new variants from a parent, archived trial rewards, status changes.

Every write validates first and writes atomically (temp file + rename): a failed command leaves
nothing behind, and an existing variant is never overwritten.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from reward_library.config import RewardConfig, RewardConfigError, Status, parse_reward_config
from reward_library.library import load_variant, read_variant_file, variant_files, variants_dir
from starter_kit.atomic import atomic_open


_FAMILY_PART = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9_.-]*")


def _family_folder(root: Path, family: str) -> Path:
    """A family is a folder inside the library: `../x` or an absolute path would write outside it."""
    parts = Path(family).parts
    if not parts or Path(family).is_absolute() or any(not _FAMILY_PART.fullmatch(p) for p in parts):
        raise RewardConfigError(f"family {family!r}: expected a folder name inside the reward library {root} "
                                "(letters, digits, _ . -; no '..', no absolute path)")
    return root / family


def _atomic_write(path: Path, text: str) -> None:
    with atomic_open(path, "w") as f:
        f.write(text)


def to_yaml(cfg: RewardConfig) -> str:
    data = cfg.model_dump(mode="json")
    order = ["name", "based_on", "content_hash", "status", "hypothesis", "notes", "tags", "envs", "scale_by_dt",
             "clip_negative", "terms", "phases"]
    data = {k: data[k] for k in order}
    data["terms"] = {k: {kk: vv for kk, vv in v.items() if vv not in (None, {})} for k, v in data["terms"].items()}
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)


def _parse_value(text: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def apply_sets(data: dict, sets: list[str], removes: list[str]) -> dict:
    """Apply `term.weight=1.5`, `term.params.sigma=0.3`, `term.term=task_event`, `scale_by_dt=false`."""
    terms = data["terms"]
    for key in removes:
        if key not in terms:
            raise RewardConfigError(f"--remove {key!r}: no such term in the parent; configured: {', '.join(terms)}")
        del terms[key]
    for item in sets:
        if "=" not in item:
            raise RewardConfigError(f"--set {item!r}: expected KEY=VALUE, e.g. progress.weight=2.0")
        path, value = item.split("=", 1)
        parts, value = path.split("."), _parse_value(value)
        if len(parts) == 1:
            if parts[0] not in ("scale_by_dt", "clip_negative", "hypothesis", "notes"):
                raise RewardConfigError(f"--set {item!r}: top-level key must be one of scale_by_dt, clip_negative, "
                                        "hypothesis, notes (terms are TERM.weight / TERM.params.NAME)")
            data[parts[0]] = value
            continue
        entry = terms.setdefault(parts[0], {"weight": 0.0})
        if parts[1] in ("weight", "term") and len(parts) == 2:
            entry[parts[1]] = value
        elif parts[1] == "params" and len(parts) == 3:
            entry.setdefault("params", {})[parts[2]] = value
        else:
            raise RewardConfigError(f"--set {item!r}: expected TERM.weight, TERM.term or TERM.params.NAME")
    return data


def new_variant(name: str, parent: str, sets: list[str] = (), removes: list[str] = (), note: str = "",
                hypothesis: str | None = None, envs: list[str] = (), family: str | None = None,
                root: Path | None = None) -> Path:
    """A new candidate variant based on parent, with changes; written next to the parent (or into
    the family folder given)."""
    root = root or variants_dir()
    files = variant_files(root)
    if name in files:
        raise RewardConfigError(f"reward variant {name!r} already exists ({files[name]}); variants are write-once")
    base = load_variant(parent, root)
    folder = _family_folder(root, family) if family is not None else files[parent].parent
    data = base.model_dump(mode="json")
    data = apply_sets(data, list(sets), list(removes))
    data.update(name=name, based_on=parent, status="candidate", notes=note, content_hash=None)
    if hypothesis is not None:
        data["hypothesis"] = hypothesis
    if envs:
        data["envs"] = list(envs)
    return _release(parse_reward_config(data, source=f"new variant {name}"), folder, root)


def archive_variant(name: str, reward_data: dict, family: str, note: str = "", root: Path | None = None) -> Path:
    """Archive the exact reward a trial ran with (from its resolved config) as a new variant."""
    root = root or variants_dir()
    folder = _family_folder(root, family)
    files = variant_files(root)
    if name in files:
        raise RewardConfigError(f"reward variant {name!r} already exists ({files[name]}); variants are write-once")
    data = dict(reward_data)
    parent = data.get("name")
    data.update(name=name, based_on=parent if parent in files else data.get("based_on"), status="candidate",
                content_hash=None, notes=note or f"archived from a trial that ran {parent}")
    return _release(parse_reward_config(data, source=f"archived variant {name}"), folder, root)


def _release(cfg: RewardConfig, folder: Path, root: Path) -> Path:
    if cfg.based_on is not None and cfg.based_on not in variant_files(root):
        raise RewardConfigError(f"{cfg.name}: parent {cfg.based_on!r} does not exist")
    released = cfg.model_copy(update={"content_hash": cfg.compute_hash()})
    path = folder / f"{cfg.name}.yaml"
    _atomic_write(path, to_yaml(released))
    return path


def set_status(name: str, status: Status, why: str | None = None, root: Path | None = None) -> Path:
    """Change a variant's status (outside its content hash); rejecting needs a reason."""
    root = root or variants_dir()
    files = variant_files(root)
    if name not in files:
        raise RewardConfigError(f"unknown reward variant {name!r}; known: {', '.join(sorted(files))}")
    cfg = read_variant_file(files[name])
    notes = cfg.notes
    if why:
        notes = (notes + "\n" if notes else "") + f"{status}: {why}"
    updated = cfg.model_copy(update={"status": status, "notes": notes,
                                     "content_hash": cfg.content_hash or cfg.compute_hash()})
    _atomic_write(files[name], to_yaml(updated))
    return files[name]
