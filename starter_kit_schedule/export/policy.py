"""The checkpoint's side of an export, in plain arrays: the actor and critic networks (rebuilt by the
trainer, rsl-rl's owner), the observations they read, recorded by running the policy in its env,
and the robot contract (joints, default pose, limits, control law and timing) from `starter_kit`."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from starter_kit.observation import POLICY_DIM
from starter_kit_schedule.trainer.checkpoint import (GROUP_SWITCHES, OBS_LAYOUT, CheckpointError, CheckpointMeta,
                                                     check_compatible, load_checkpoint)

# Observation groups a deployed policy can be given beside the official 54 (spec §3): the env's
# declared extras. The critic's privileged group ("critic": true base height, world velocity) is not
# observable on a robot, so an actor that reads it cannot be exported for deployment.
DEPLOYABLE_EXTRAS = tuple(GROUP_SWITCHES)
KIT_ACTIVATIONS = ("elu", "relu", "tanh", "sigmoid", "lrelu", "selu")  # those the kit's skrl models build


def check_carried(meta: CheckpointMeta, fmt: str, path: Path | str) -> None:
    """Refuse a checkpoint whose observation groups or networks the format cannot carry."""
    actor = list(meta.obs_groups.get("actor", []))
    where = f"checkpoint {path}: the {fmt} export"
    if meta.obs_layout != OBS_LAYOUT or meta.obs_dims.get("policy") != POLICY_DIM:
        raise CheckpointError(f"{where} takes the official {POLICY_DIM} numbers ({OBS_LAYOUT}); this one reads "
                              f"layout {meta.obs_layout!r} with a policy group of {meta.obs_dims.get('policy')}")
    if not actor or actor[0] != "policy":
        raise CheckpointError(f"{where} takes the official {POLICY_DIM} numbers first; its actor reads {actor}")
    unknown = [g for g in actor[1:] if g not in DEPLOYABLE_EXTRAS]
    if unknown:
        raise CheckpointError(f"{where} cannot carry observation group(s) {', '.join(map(repr, unknown))} that its "
                              f"actor reads (a deployed policy gets 'policy' plus {', '.join(DEPLOYABLE_EXTRAS)})")
    if len(set(actor)) != len(actor):
        raise CheckpointError(f"{where}: its actor reads a group twice ({actor})")
    if fmt == "skrl" and meta.activation.lower() not in KIT_ACTIVATIONS:
        raise CheckpointError(f"{where} cannot carry activation {meta.activation!r}: the kit's skrl models build "
                              f"{', '.join(KIT_ACTIVATIONS)}")


@dataclass(frozen=True)
class Mlp:
    """One network as plain float64 arrays: y = act(...act(W0 n(x) + b0)...) Wn + bn, where
    n(x) = (x - mean) / (std + eps) is the observation normaliser (None: the identity)."""

    inputs: list[tuple[str, int]]  # observation groups, concatenated in this order
    weights: list[np.ndarray]  # (out, in) per linear layer
    biases: list[np.ndarray]
    activation: torch.nn.Module  # rsl-rl's module between the linear layers (its parameters: alpha, slope)
    activation_name: str
    norm_mean: np.ndarray | None
    norm_std: np.ndarray | None
    norm_eps: float
    norm_count: float

    @property
    def in_dim(self) -> int:
        return sum(size for _, size in self.inputs)

    @property
    def hidden(self) -> tuple[int, ...]:
        return tuple(w.shape[0] for w in self.weights[:-1])

    @property
    def out_dim(self) -> int:
        return self.weights[-1].shape[0]


@dataclass(frozen=True)
class Policy:
    path: Path
    meta: CheckpointMeta
    actor: Mlp
    critic: Mlp
    action_std: np.ndarray  # the Gaussian's state-independent standard deviation (12)
    act: object  # the rsl-rl actor: dict of observation groups → actions (numpy)
    value: object  # the rsl-rl critic: dict of observation groups → values (numpy)


def _mlp(meta: CheckpointMeta, model, name: str) -> Mlp:
    layers = list(model.mlp)
    linear = [m for m in layers if isinstance(m, torch.nn.Linear)]
    acts = [m for m in layers if not isinstance(m, torch.nn.Linear)]
    if len(acts) != len(linear) - 1 or any(type(a) is not type(acts[0]) for a in acts):
        raise CheckpointError(f"{name}: expected linear layers with one activation between them, got {layers}")
    norm = model.obs_normalizer if meta.obs_normalization else None
    as_np = lambda t: t.detach().to(torch.float64).numpy()  # noqa: E731
    vec = lambda t: as_np(t).reshape(-1)  # noqa: E731  (the normaliser keeps (1, D) buffers)
    return Mlp(
        inputs=[(g, meta.obs_dims[g]) for g in meta.obs_groups[name]],
        weights=[as_np(m.weight) for m in linear], biases=[vec(m.bias) for m in linear],
        activation=acts[0] if acts else torch.nn.Identity(), activation_name=meta.activation.lower(),
        norm_mean=None if norm is None else vec(norm._mean),
        norm_std=None if norm is None else vec(norm._std),
        norm_eps=0.0 if norm is None else float(norm.eps),
        norm_count=0.0 if norm is None else float(norm.count),
    )


def read_policy(path: Path) -> Policy:
    """The checkpoint's actor and critic, rebuilt by the trainer, as arrays and as callables."""
    from starter_kit_schedule.trainer.trainer import _numpy_policy, rebuild

    meta, state = load_checkpoint(path)
    actor, critic = rebuild(meta, state, "actor", path), rebuild(meta, state, "critic", path)
    dist = actor.distribution
    if dist is None or dist.input_dim != meta.num_actions or getattr(dist, "std_type", "scalar") != "scalar":
        raise CheckpointError(f"checkpoint {path}: its actor's output is not a Gaussian mean of {meta.num_actions} "
                              "actions with a learned std")
    return Policy(path=Path(path), meta=meta, actor=_mlp(meta, actor, "actor"), critic=_mlp(meta, critic, "critic"),
                  action_std=dist.std_param.detach().to(torch.float64).numpy(),
                  act=_numpy_policy(actor), value=_numpy_policy(critic))


@dataclass(frozen=True)
class RobotContract:
    """What a deployment runtime needs to know of the robot and its control law, from `starter_kit`."""

    env_id: str
    base_link: str
    joint_names: tuple[str, ...]
    default_pose: np.ndarray
    position_lower: np.ndarray
    position_upper: np.ndarray
    torque_limit: np.ndarray
    control_dt: float  # s between actions
    control: dict  # the env's ControlConfig: filter, scale, clip, kp, kv, ...
    observation: dict  # the env's ObservationConfig: scales of the 54 numbers, height-scan grid, ...


@dataclass(frozen=True)
class Recording:
    obs: dict[str, np.ndarray]  # observation group → (samples, size), float32
    actions: np.ndarray  # the checkpoint's deterministic actions on them (samples, 12)
    values: np.ndarray  # its critic's values (samples, 1)
    actor_obs: np.ndarray  # the actor's input groups concatenated (samples, actor in_dim)
    critic_obs: np.ndarray
    contract: RobotContract

    @property
    def samples(self) -> int:
        return len(self.actions)


def record(policy: Policy, worlds: int = 4, steps: int = 250, seed: int = 0) -> Recording:
    """Run the policy (deterministic actions) in the env it is evaluated in, `worlds` worlds for
    `steps` control steps, and keep every observation it was given."""
    from starter_kit import make_env
    from starter_kit.scene import JOINT_NAMES
    from starter_kit_schedule.trainer.evaluate import eval_env_config

    meta = policy.meta
    cfg = eval_env_config(meta)
    env = make_env(cfg.env_id, num_envs=worlds, seed=seed, config=cfg)
    check_compatible(meta, env.observation_dims(), meta.num_actions, cfg.env_id, policy.path)
    groups = sorted({g for name in ("actor", "critic") for g in meta.obs_groups[name]})
    kept: dict[str, list[np.ndarray]] = {g: [] for g in groups}
    obs = env.obs
    for _ in range(steps):
        for g in groups:
            kept[g].append(np.array(obs[g], dtype=np.float32))
        obs = env.step(policy.act(obs)).obs
    rec = {g: np.concatenate(v) for g, v in kept.items()}
    joints = [env.model.joint(j) for j in JOINT_NAMES]
    root = env.model.body(int(env.model.body_rootid[joints[0].bodyid[0]]))
    contract = RobotContract(
        env_id=cfg.env_id, base_link=root.name, joint_names=tuple(JOINT_NAMES),
        default_pose=np.asarray(env.default_q, dtype=np.float64),
        position_lower=np.array([j.range[0] for j in joints], dtype=np.float64),
        position_upper=np.array([j.range[1] for j in joints], dtype=np.float64),
        torque_limit=np.asarray(env.torque_limit, dtype=np.float64), control_dt=float(env.dt),
        control=cfg.control.model_dump(mode="json"), observation=cfg.observation.model_dump(mode="json"),
    )
    cat = lambda mlp: np.concatenate([rec[g] for g, _ in mlp.inputs], axis=1)  # noqa: E731
    return Recording(obs=rec, actions=policy.act(rec), values=policy.value(rec), actor_obs=cat(policy.actor),
                     critic_obs=cat(policy.critic), contract=contract)
