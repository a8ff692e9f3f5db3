"""Env ids → configs. An env id names an `EnvConfig`; `make_env` builds the batched env.

Course sections (a later issue) register here as new configs and terrains over the same
`VBotEnv` core; nothing is copied per env.
"""

from __future__ import annotations

from typing import Any, Callable

from pydantic import ValidationError

from starter_kit.config import EnvConfig, EnvConfigError
from starter_kit.core import VBotEnv
from starter_kit.state import RewardFn
from starter_kit.validation import first_error

_REGISTRY: dict[str, Callable[[], EnvConfig]] = {}


def register(env_id: str, factory: Callable[[], EnvConfig]) -> None:
    if env_id in _REGISTRY:
        raise ValueError(f"env id {env_id!r} is already registered")
    _REGISTRY[env_id] = factory


def known_env_ids() -> list[str]:
    return sorted(_REGISTRY)


class UnknownEnvError(KeyError):
    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0])


def merge_overrides(base: dict, overrides: dict) -> dict:
    """Nested dict update: overrides win key by key, sub-dicts merge."""
    out = dict(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            out[key] = merge_overrides(base[key], value)
        else:
            out[key] = value
    return out


def _key_path(data: dict, loc: tuple) -> list[str]:
    """The user's key path of a pydantic error location, without union-tag steps."""
    path, node = [], data
    for step in loc:
        if isinstance(node, dict) and step not in node and isinstance(step, str) and step != loc[-1]:
            continue  # a discriminated-union tag (e.g. 'centre'), not a key the user wrote
        path.append(str(step))
        node = node.get(step) if isinstance(node, dict) else None
    return path


# Keys that moved: (section, key) as older checkpoints, runs and plans wrote them → where they live now.
MOVED_KEYS = {("task", k): ("curriculum", k) for k in
              ("facing_away_share", "facing_away_min_error", "facing_away_side", "target_moves")}


def _moved(overrides: dict) -> dict:
    """Overrides with keys written where they used to live moved to where they are now."""
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in overrides.items()}
    for (old, key), (new, new_key) in MOVED_KEYS.items():
        if isinstance(out.get(old), dict) and key in out[old]:
            value = out[old].pop(key)
            out.setdefault(new, {}).setdefault(new_key, value)  # written in both places: the new one wins
    return out


def env_config(env_id: str, **overrides: Any) -> EnvConfig:
    """The registered config of env_id with nested overrides applied (e.g. task={"spawn_radius": ...})."""
    if env_id not in _REGISTRY:
        raise UnknownEnvError(f"unknown env id {env_id!r}; known: {', '.join(known_env_ids())}")
    base = _REGISTRY[env_id]().model_dump()
    merged = merge_overrides(base, _moved(overrides))
    try:
        return EnvConfig.model_validate(merged)
    except ValidationError as err:
        first = first_error(err)
        path = _key_path(merged, first.loc)
        known = _known_keys(base, path[:-1]) if first.type == "extra_forbidden" else ""
        raise EnvConfigError(f"{env_id}: bad config key {'.'.join(path)!r}: {first.msg}{first.got()}{known}") from None


def _known_keys(base: dict, section: list[str]) -> str:
    """'; known: …' for the section of the registered config an unknown key was written in."""
    node = base
    for step in section:
        node = node.get(step) if isinstance(node, dict) else None
    return f"; known: {', '.join(sorted(node))}" if isinstance(node, dict) else ""


def make_env(
    env_id: str, num_envs: int = 1, seed: int = 0, reward_fn: RewardFn | None = None,
    auto_reset: bool = True, config: EnvConfig | None = None, **overrides: Any,
) -> VBotEnv:
    """Build the batched env for env_id (or for an explicit, already resolved config)."""
    cfg = config if config is not None else env_config(env_id, **overrides)
    return VBotEnv(cfg, num_envs=num_envs, seed=seed, reward_fn=reward_fn, auto_reset=auto_reset)

