"""The archive of reward variants: YAML files under reward_library/variants/<family>/<name>.yaml.

A released variant is write-once: its file records the hash of its reward-defining content,
and loading refuses a file whose content no longer matches (make a new variant instead).
Status (candidate / champion / rejected) and notes may change; they are outside the hash.
"""

from __future__ import annotations

import os
from pathlib import Path

from reward_library.config import RewardConfig, RewardConfigError, parse_reward_config
from reward_library.yaml_files import YamlFileError, read_yaml

SHIPPED_DIR = Path(__file__).parent / "variants"


def variants_dir() -> Path:
    """The archive in use: the shipped one, or the folder MOTRIX_REWARD_LIBRARY names (a team's own)."""
    named = os.environ.get("MOTRIX_REWARD_LIBRARY")
    if not named:
        return SHIPPED_DIR
    if not Path(named).is_dir():  # a missing folder would list no variants and look like an empty library
        what = "a file, not a folder" if Path(named).exists() else "no such folder"
        raise RewardConfigError(f"MOTRIX_REWARD_LIBRARY={named}: {what}")
    return Path(named)


class VariantNotFound(RewardConfigError):
    pass


def variant_files(root: Path | None = None) -> dict[str, Path]:
    root = root or variants_dir()
    files: dict[str, Path] = {}
    for path in sorted(root.rglob("*.yaml")):
        if path.stem in files:
            raise RewardConfigError(f"{path}: duplicate variant name {path.stem!r} (also {files[path.stem]})")
        files[path.stem] = path
    return files


def read_variant_file(path: Path) -> RewardConfig:
    """Parse and check one variant file: YAML, schema, name = file stem, recorded hash."""
    try:
        data = read_yaml(path)
    except YamlFileError as err:
        raise RewardConfigError(str(err)) from None
    if not isinstance(data, dict):
        raise RewardConfigError(f"{path}: expected a mapping of reward config keys, got {type(data).__name__}")
    cfg = parse_reward_config(data, source=str(path))
    if cfg.name != path.stem:
        raise RewardConfigError(f"{path}: key 'name' is {cfg.name!r} but the file is named {path.stem!r}")
    if cfg.content_hash is not None and cfg.content_hash != cfg.compute_hash():
        raise RewardConfigError(
            f"{path}: content changed since release (recorded hash {cfg.content_hash}, now {cfg.compute_hash()}); "
            "released variants are write-once: make a new variant with `automl reward new`")
    return cfg


def load_variant(name: str, root: Path | None = None) -> RewardConfig:
    files = variant_files(root)
    if name not in files:
        raise VariantNotFound(f"unknown reward variant {name!r}; known: {', '.join(sorted(files)) or '(none)'}")
    return read_variant_file(files[name])


def load_all(root: Path | None = None) -> dict[str, RewardConfig]:
    return {name: read_variant_file(path) for name, path in variant_files(root).items()}


def lineage(name: str, root: Path | None = None) -> list[RewardConfig]:
    """The variant and its ancestors, newest first."""
    chain, seen = [], set()
    current: str | None = name
    while current is not None:
        if current in seen:
            raise RewardConfigError(f"reward variant {name!r}: lineage loops at {current!r}")
        seen.add(current)
        cfg = load_variant(current, root)
        chain.append(cfg)
        current = cfg.based_on
    return chain
