"""Checkpoints: atomic writes, metadata, safe loading, compatibility checks."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

import torch
from pydantic import BaseModel, NonNegativeInt, PositiveInt, ValidationError, field_validator

from starter_kit.atomic import atomic_open
from starter_kit.config import EnvConfigError
from starter_kit.registry import env_config
from starter_kit.validation import Frozen, first_error
from starter_kit_schedule.trainer.config import check_activation

OBS_LAYOUT = "motrix-s1-official-54"  # the first 54 numbers follow spec §3


class CheckpointError(Exception):
    """A checkpoint that is missing, unreadable, or made for another env."""


def _train_config_object(text: str) -> str:
    """train_config_json must hold a JSON object whose env_overrides (if any) is one: lineage, replay
    and the policy's env overrides read it."""
    try:
        data = json.loads(text)
    except ValueError as err:
        raise ValueError(f"not JSON ({err})") from None
    if not isinstance(data, dict) or not isinstance(data.get("env_overrides", {}), dict):
        raise ValueError("expected a JSON object of train config keys (env_overrides an object)")
    return text


class Leg(Frozen):
    """An earlier training run in a checkpoint's ancestry, by the checkpoint it handed on."""

    checkpoint: str  # the path the next leg warm-started from, as it was named then
    sha256: str  # of that file's bytes when the next leg read it: the path may hold another file since
    env_id: str
    reward_id: str
    seed: int
    iteration: NonNegativeInt
    env_steps: NonNegativeInt
    git_revision: str
    created: float
    run_started: float | None  # when the leg's run first started training (None: before this was kept)
    train_wall_s: float | None  # None: made before checkpoints counted their run's wall time
    train_config_json: str
    averaged_from: tuple[str, ...] = ()
    symmetrized_from: str | None = None

    _config = field_validator("train_config_json")(_train_config_object)


class CheckpointMeta(Frozen):
    env_id: str
    obs_layout: str
    obs_dims: dict[str, PositiveInt]
    num_actions: PositiveInt
    config_hash: str
    env_config_hash: str
    reward_id: str
    iteration: NonNegativeInt
    env_steps: NonNegativeInt
    seed: int
    git_revision: str
    created: float
    actor_hidden_dims: tuple[PositiveInt, ...]
    critic_hidden_dims: tuple[PositiveInt, ...]
    activation: str
    obs_normalization: bool
    obs_groups: dict[str, list[str]]
    learning_rate: float
    train_config_json: str
    averaged_from: tuple[str, ...] = ()  # average_weights(): the checkpoints whose weights were averaged
    symmetrized_from: str | None = None  # symmetrize_weights(): the checkpoint made left-right symmetric
    train_wall_s: float | None = None  # the run's training wall time to this checkpoint, over its resumes
    run_started: float | None = None  # when the run first started training (time.time(); kept over resumes)
    lineage: tuple[Leg, ...] = ()  # the legs this run was warm-started through, oldest first (see lineage.py)
    lineage_gap: str | None = None  # why the lineage stops short of a run from scratch, if it does
    terrain_levels: tuple[NonNegativeInt, ...] | None = None  # worlds on each terrain level when saved

    # checked here, not where the networks are rebuilt: eval, play and warm starts read these first
    _activation = field_validator("activation")(check_activation)
    _config = field_validator("train_config_json")(_train_config_object)

    def train_config(self) -> dict[str, Any]:
        """The resolved training config the checkpoint's run was made with, as plain data."""
        return json.loads(self.train_config_json)


def git_revision(cwd: Path | None = None) -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=cwd or Path(__file__).parent,
                             capture_output=True, text=True, timeout=5)
        rev = out.stdout.strip()
        if rev:
            dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                                   cwd=cwd or Path(__file__).parent, capture_output=True, text=True, timeout=5)
            return rev + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        pass
    return "unknown"


def save_checkpoint(path: Path, meta: CheckpointMeta, state: dict[str, Any]) -> Path:
    """Write state + meta to path atomically (temp file in the same folder, fsync, rename)."""
    path = Path(path)
    payload = {"meta": meta.model_dump(mode="json"), **state}
    with atomic_open(path) as f:
        torch.save(payload, f)
    return path


def load_checkpoint(path: Path) -> tuple[CheckpointMeta, dict[str, Any]]:
    """Read a checkpoint with torch's weights-only loader; errors name the file."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # corrupt, truncated, or not a torch file
        raise CheckpointError(f"checkpoint {path} is unreadable ({type(err).__name__}: {str(err)[:120]})") from None
    if not isinstance(payload, dict) or "meta" not in payload:
        raise CheckpointError(f"checkpoint {path} has no metadata: not written by this project")
    try:
        meta = CheckpointMeta.model_validate(payload.pop("meta"))
    except ValidationError as err:
        raise CheckpointError(f"checkpoint {path} has invalid metadata: {first_error(err).line(limit=80)}") from None
    return meta, payload


def check_references(meta: CheckpointMeta, path: Path | str, env_id: str | None = None, reward: bool = True) -> None:
    """Refuse a checkpoint whose metadata names an env id, env settings or reward variant this project
    lacks, saying that the name came from the checkpoint (env_id: the env the user picked instead)."""
    import starter_kit

    if env_id is None and meta.env_id not in starter_kit.known_env_ids():
        raise CheckpointError(f"checkpoint {path}: its metadata names env id {meta.env_id!r}, unknown here "
                              f"(known: {', '.join(starter_kit.known_env_ids())}); pick one with --env")
    target = env_id or meta.env_id
    if target in starter_kit.known_env_ids():  # an unknown --env is the caller's to report
        try:
            env_config(target, **policy_overrides(meta))
        except EnvConfigError as err:
            raise CheckpointError(f"checkpoint {path}: the env settings its policy needs do not fit {target} "
                                  f"({err})") from None
    if reward:
        from reward_library.library import VariantNotFound, load_variant, variants_dir

        name = meta.reward_id.split("@")[0]
        try:
            load_variant(name)
        except VariantNotFound:
            raise CheckpointError(f"checkpoint {path}: its metadata names reward variant {name!r}, which the "
                                  f"reward library {variants_dir()} does not have") from None


def check_compatible(meta: CheckpointMeta, obs_dims: dict[str, int], num_actions: int, env_id: str,
                     source: Path | str = "checkpoint") -> None:
    """Refuse a checkpoint whose observation layout or sizes differ from the env's (the env may
    offer more groups than the checkpoint reads)."""
    needed = {g: obs_dims.get(g) for g in {g for groups in meta.obs_groups.values() for g in groups}}
    problems = []
    if meta.obs_layout != OBS_LAYOUT:
        problems.append(f"observation layout {meta.obs_layout!r} (this project uses {OBS_LAYOUT!r})")
    for group, dim in needed.items():
        if dim != meta.obs_dims.get(group):
            problems.append(f"observation group {group!r} of size {meta.obs_dims.get(group)} (env {env_id} gives {dim})")
    if meta.num_actions != num_actions:
        problems.append(f"{meta.num_actions} actions (env {env_id} takes {num_actions})")
    if problems:
        raise CheckpointError(f"{source} (trained on {meta.env_id}) does not fit env {env_id}: " + "; ".join(problems))


GROUP_SWITCHES = {"height_scan": "height_scan", "balls": "ball_obs"}  # obs group → ObservationConfig flag


def policy_overrides(meta: CheckpointMeta) -> dict:
    """Env overrides a checkpoint's policy needs wherever it runs: the extra observation groups its
    networks read (an env id may leave them off) and the control law it was trained under (an
    action clip other than the spec's changes what its outputs mean). Training-only overrides such
    as spawn rings or pushes are not carried: evaluation runs the official env."""
    needed = {g for groups in meta.obs_groups.values() for g in groups}
    flags = {flag: True for group, flag in GROUP_SWITCHES.items() if group in needed}
    out: dict[str, Any] = {"observation": flags} if flags else {}
    control = meta.train_config().get("env_overrides", {}).get("control")
    if control:
        out["control"] = control
    return out


def control_law_changes(meta: CheckpointMeta, control: BaseModel) -> list[str]:
    """'field: old → new' for each control-law setting (action clip, scales, gains) that differs
    between the checkpoint's run and `control`, the one a warm start will train under. Why: the same
    outputs then mean other joint targets, so the warm start begins from a different policy."""
    source = env_config(meta.env_id, control=policy_overrides(meta).get("control", {})).control
    old, new = source.model_dump(), control.model_dump()
    return [f"{key}: {old[key]} → {new[key]}" for key in new if old[key] != new[key]]


def expand_inputs(old: dict, new: dict, old_groups: list[str], new_groups: list[str],
                  dims: dict[str, int]) -> dict:
    """A model state dict for `new` (a state dict of the target network) that computes exactly what
    `old` computed: the columns of observation groups the old network did not read get zero weights,
    and their normaliser entries mean 0, std 1. Lets a warm start add e.g. the height scan."""
    missing = [g for g in old_groups if g not in new_groups]
    if missing or new_groups[:len(old_groups)] != old_groups:
        raise CheckpointError(f"cannot widen inputs {old_groups} to {new_groups}: the old groups must come first")
    n_old = sum(dims[g] for g in old_groups)
    out = {}
    for key, target in new.items():
        value = old[key]
        if value.shape == target.shape:
            out[key] = value
            continue
        grown = target.clone()
        if key.startswith("obs_normalizer."):  # (1, D) buffers
            grown[..., :n_old] = value
            grown[..., n_old:] = 0.0 if key.endswith("_mean") else 1.0
        elif key == "mlp.0.weight":  # (hidden, D): the first layer reads the inputs
            grown.zero_()
            grown[:, :n_old] = value
        else:
            raise CheckpointError(f"cannot widen {key} from {tuple(value.shape)} to {tuple(target.shape)}")
        out[key] = grown
    return out


def export_weights(src: Path, dst: Path) -> Path:
    """A shippable copy of a checkpoint: metadata, actor and critic only (no optimizer, no RNG).

    Enough to evaluate, play and warm-start from; resuming needs the run folder's own checkpoint.
    """
    meta, state = load_checkpoint(src)
    keep = {k: state[k] for k in ("actor_state_dict", "critic_state_dict")}
    return save_checkpoint(Path(dst), meta, keep)


NORMALIZER_PREFIX = "obs_normalizer."
NORMALIZER_EPS = 1e-2  # rsl-rl's EmpiricalNormalization default, which this project's networks use: (x - mean) / (std + eps)


def fold_normalizer(net: dict) -> dict:
    """The same function with the observation normaliser y = (x - mean) / (std + eps) folded into the
    first layer (W' = W / (std + eps), b' = b - W' mean) and the normaliser made the identity."""
    mean, std = net[NORMALIZER_PREFIX + "_mean"], net[NORMALIZER_PREFIX + "_std"]
    eps = NORMALIZER_EPS
    scale = (std + eps).reshape(-1)
    out = dict(net)
    out["mlp.0.weight"] = net["mlp.0.weight"] / scale
    out["mlp.0.bias"] = net["mlp.0.bias"] - out["mlp.0.weight"] @ mean.reshape(-1)
    out[NORMALIZER_PREFIX + "_mean"] = torch.zeros_like(mean)
    out[NORMALIZER_PREFIX + "_std"] = torch.full_like(std, 1.0 - eps)
    if NORMALIZER_PREFIX + "_var" in net:
        out[NORMALIZER_PREFIX + "_var"] = torch.full_like(std, (1.0 - eps) ** 2)
    return out


def rebase_normalizer(net: dict, mean: torch.Tensor, std: torch.Tensor, count: int) -> dict:
    """The same function with the normaliser set to (mean, std, count): the old one is folded into the
    first layer, then the new one unfolded from it (W' = W_raw (std' + eps), b' = b_raw + W_raw mean')."""
    raw = fold_normalizer(net)
    out = dict(net)
    out["mlp.0.weight"] = raw["mlp.0.weight"] * (std.reshape(-1) + NORMALIZER_EPS)
    out["mlp.0.bias"] = raw["mlp.0.bias"] + raw["mlp.0.weight"] @ mean.reshape(-1)
    out[NORMALIZER_PREFIX + "_mean"] = mean.reshape(net[NORMALIZER_PREFIX + "_mean"].shape).clone()
    out[NORMALIZER_PREFIX + "_std"] = std.reshape(net[NORMALIZER_PREFIX + "_std"].shape).clone()
    if NORMALIZER_PREFIX + "_var" in net:
        out[NORMALIZER_PREFIX + "_var"] = out[NORMALIZER_PREFIX + "_std"] ** 2
    if NORMALIZER_PREFIX + "count" in net:
        out[NORMALIZER_PREFIX + "count"] = torch.tensor(count, dtype=net[NORMALIZER_PREFIX + "count"].dtype)
    return out


def _deployment_difference(a: CheckpointMeta, b: CheckpointMeta) -> str | None:
    """The first setting that makes b's policy run differently from a's, or None."""
    for field in ("env_id", "obs_layout", "obs_dims", "num_actions", "obs_groups", "actor_hidden_dims",
                  "critic_hidden_dims", "activation", "obs_normalization"):
        if getattr(a, field) != getattr(b, field):
            return field
    if policy_overrides(a) != policy_overrides(b):
        return "the control law"
    return None


def average_weights(srcs: list[Path], dst: Path) -> Path:
    """Uniform average of the actor and critic weights of checkpoints (weight averaging, as in SWA):
    a low-LR fine-tuning run wanders around one optimum and its average can sit nearer the middle
    than any single checkpoint; legs fine-tuned from one checkpoint (a "model soup") can pool what
    each learned. Written like export_weights (no optimizer state).

    The checkpoints must run alike wherever they run (env, observation layout, networks, control law;
    training-only settings such as spawns or randomisation may differ). Averaging networks that read
    differently normalised inputs means nothing, so where the normalisers differ (a leg trained
    without --freeze-normalizer) each one is first folded into its network's first layer, exactly,
    and the mean reads raw observations behind an identity normaliser.
    """
    if len(srcs) < 2:
        raise CheckpointError(f"averaging needs at least 2 checkpoints, got {len(srcs)}")
    loaded = [load_checkpoint(Path(p)) for p in srcs]
    meta0, state0 = loaded[0]
    for path, (meta, state) in zip(srcs[1:], loaded[1:]):
        if (diff := _deployment_difference(meta0, meta)) is not None:
            raise CheckpointError(f"{path}: {diff} differs from {srcs[0]}'s (its policy runs differently; "
                                  "average checkpoints of one run, or legs from one start)")
    nets = ("actor_state_dict", "critic_state_dict")
    if any(not torch.equal(value, state0[net][key]) for _, state in loaded[1:] for net in nets
           for key, value in state[net].items() if key.startswith(NORMALIZER_PREFIX)):
        loaded = [(meta, {net: fold_normalizer(state[net]) for net in nets}) for meta, state in loaded]
        state0 = loaded[0][1]
    out = {}
    for net in ("actor_state_dict", "critic_state_dict"):
        out[net] = {key: value if key.startswith(NORMALIZER_PREFIX)
                    else torch.stack([s[net][key] for _, s in loaded]).mean(dim=0)
                    for key, value in state0[net].items()}
    newest = loaded[-1][0]  # the last one given (a run's newest): its env and training config go with the mean
    meta = newest.model_copy(update={"averaged_from": tuple(str(p) for p in srcs)})
    return save_checkpoint(Path(dst), meta, out)
