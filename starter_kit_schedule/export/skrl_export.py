"""The skrl export: the one module that imports skrl.

The organisers' kit (MotrixLab) trains skrl 2.1 PPO with separate models: a Gaussian policy whose
`net` (Linear, activation per hidden layer) feeds `mean_layer`, with a state-independent
`log_std_parameter`, on the env's observations; a deterministic value model (`net`, `value_layer`)
on the env's states; and a RunningStandardScaler for observations, states and values. Its
checkpoints (`best_agent.pt`) are skrl's `Agent.save` dict: policy, value, optimizer,
observation_preprocessor, state_preprocessor, value_preprocessor. This module builds that agent
with skrl itself, puts the checkpoint's networks into it and saves it with skrl.

The normalisers differ: rsl-rl's EmpiricalNormalization gives (x - mean) / (std + 0.01) and never
clips; skrl's RunningStandardScaler gives clip((x - mean) / (sqrt(var) + 1e-8), -5, 5), and the
checkpoint's normalised inputs do pass ±5 (rarely-set flags, a narrow height scan). So the file
stores the mean as it is and var = (K (std + 0.01) - 1e-8)² with K = HEADROOM, and the policy's and
value's first layers are multiplied by K: the same function, and skrl's clip only acts where an
observation lies more than 5 K (std + 0.01) ≥ 51 from its mean, which none of ours reach. The
value scaler likewise holds var = S² (mean 0) with the value layer divided by S, so its inverse
(which also clips at ±5) returns the critic's own values up to ±5 S. K and S are powers of two,
which scale floats exactly. Training on in the kit re-estimates these statistics: this file is
for evaluation and hand-in; train on in this project.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import torch

from starter_kit_schedule.export import ExportError

HEADROOM = 2.0 ** 10  # K: the factor between skrl's stored std and ours (see the module doc)
VALUE_SCALE = 2.0 ** 10  # S: the value scaler's std
SKRL_EPS = 1e-8  # RunningStandardScaler's default epsilon, which the kit keeps
KIT_ACTIVATIONS = {"elu": torch.nn.ELU, "relu": torch.nn.ReLU, "tanh": torch.nn.Tanh, "sigmoid": torch.nn.Sigmoid,
                   "lrelu": torch.nn.LeakyReLU, "selu": torch.nn.SELU}  # ours → the kit's (it says leaky_relu)
LAYOUT_NOTE = ("the kit's separate skrl 2.1 models: policy net {obs}→{actor}→mean_layer, log_std_parameter, on "
               "observations ({obs}); value net {states}→{critic}→value_layer on states ({states}); "
               "RunningStandardScaler for observations, states and values; load with agent.load, act with "
               "outputs['mean_actions']")


def check_available() -> None:
    try:
        import skrl  # noqa: F401
    except ImportError:
        raise ExportError("the skrl export needs skrl 2.1 (not installed): pip install -e '.[export]'") from None


@functools.lru_cache(maxsize=1)
def _kit_models():
    """Model classes of the kit's layout (separate policy and value), written with skrl's mixins."""
    from skrl.models.torch import DeterministicMixin, GaussianMixin, Model

    def mlp(size: int, hidden: tuple[int, ...], activation: type) -> torch.nn.Sequential:
        layers, last = [], size
        for width in hidden:
            layers += [torch.nn.Linear(last, width), activation()]
            last = width
        return torch.nn.Sequential(*layers)

    class KitPolicy(GaussianMixin, Model):
        def __init__(self, observation_space, state_space, action_space, device, hidden, activation):
            Model.__init__(self, observation_space=observation_space, state_space=state_space,
                           action_space=action_space, device=device)
            GaussianMixin.__init__(self, clip_actions=False, clip_log_std=True, min_log_std=-20.0, max_log_std=2.0,
                                   reduction="sum")
            self.net = mlp(self.num_observations, hidden, activation)
            self.mean_layer = torch.nn.Linear(hidden[-1], self.num_actions)
            self.log_std_parameter = torch.nn.Parameter(torch.zeros(self.num_actions))

        def compute(self, inputs, role):
            return self.mean_layer(self.net(inputs["observations"])), {"log_std": self.log_std_parameter}

    class KitValue(DeterministicMixin, Model):
        def __init__(self, observation_space, state_space, action_space, device, hidden, activation):
            Model.__init__(self, observation_space=observation_space, state_space=state_space,
                           action_space=action_space, device=device)
            DeterministicMixin.__init__(self, clip_actions=False)
            self.net = mlp(self.num_states, hidden, activation)
            self.value_layer = torch.nn.Linear(hidden[-1], 1)

        def compute(self, inputs, role):
            return self.value_layer(self.net(inputs["states"])), {}

    return KitPolicy, KitValue


def kit_agent(policy):
    """A skrl PPO agent as the kit builds it, for the checkpoint's sizes (untrained weights)."""
    import gymnasium
    from skrl.agents.torch.ppo import PPO
    from skrl.resources.preprocessors.torch import RunningStandardScaler
    from skrl.resources.schedulers.torch import KLAdaptiveLR

    meta = policy.meta
    box = lambda n: gymnasium.spaces.Box(-np.inf, np.inf, (n,), np.float32)  # noqa: E731
    obs_space, state_space, action_space = box(policy.actor.in_dim), box(policy.critic.in_dim), box(meta.num_actions)
    activation = KIT_ACTIVATIONS[meta.activation.lower()]
    KitPolicy, KitValue = _kit_models()
    models = {"policy": KitPolicy(obs_space, state_space, action_space, "cpu", policy.actor.hidden, activation),
              "value": KitValue(obs_space, state_space, action_space, "cpu", policy.critic.hidden, activation)}
    ppo = meta.train_config().get("ppo", {})
    cfg = {
        "learning_rate": meta.learning_rate, "learning_rate_scheduler": KLAdaptiveLR,
        "learning_rate_scheduler_kwargs": {"kl_threshold": ppo.get("desired_kl") or 0.008},
        "observation_preprocessor": RunningStandardScaler,
        "observation_preprocessor_kwargs": {"size": obs_space, "device": "cpu"},
        "state_preprocessor": RunningStandardScaler,
        "state_preprocessor_kwargs": {"size": state_space, "device": "cpu"},
        "value_preprocessor": RunningStandardScaler, "value_preprocessor_kwargs": {"size": 1, "device": "cpu"},
        "experiment": {"write_interval": 0, "checkpoint_interval": 0},
    }
    return PPO(models=models, memory=None, observation_space=obs_space, state_space=state_space,
               action_space=action_space, device="cpu", cfg=cfg)


def _load_net(net: torch.nn.Sequential, head: torch.nn.Linear, weights, biases, first_scale: float,
              head_scale: float = 1.0) -> None:
    """Copy the layers in: the first one's weights times first_scale, the head's times head_scale."""
    layers = [m for m in net if isinstance(m, torch.nn.Linear)] + [head]
    if len(layers) != len(weights):
        raise ExportError(f"the kit's model has {len(layers)} linear layers, the checkpoint's {len(weights)}")
    for i, (layer, w, b) in enumerate(zip(layers, weights, biases)):
        w = w * first_scale if i == 0 else w
        if layer is head:
            w, b = w * head_scale, b * head_scale
        layer.weight.copy_(torch.as_tensor(w, dtype=torch.float32))
        layer.bias.copy_(torch.as_tensor(b, dtype=torch.float32))


def _scaler(scaler, mean: np.ndarray, std: np.ndarray, count: float) -> None:
    """Store statistics whose skrl standardisation (x - mean) / (sqrt(var) + eps) divides by `std`."""
    scaler.running_mean.copy_(torch.as_tensor(mean, dtype=torch.float64))
    scaler.running_variance.copy_(torch.as_tensor((std - SKRL_EPS) ** 2, dtype=torch.float64))
    scaler.current_count.fill_(max(count, 1.0))


def write_skrl(path: Path, policy) -> None:
    """The checkpoint as the kit's best_agent.pt (see the module doc), saved by skrl's Agent.save."""
    agent = kit_agent(policy)
    modules = agent.checkpoint_modules
    with torch.no_grad():
        for mlp, model, head, head_scale, scaler in (
                (policy.actor, agent.policy, agent.policy.mean_layer, 1.0, modules["observation_preprocessor"]),
                (policy.critic, agent.value, agent.value.value_layer, 1.0 / VALUE_SCALE,
                 modules["state_preprocessor"])):
            if mlp.norm_mean is None:  # no normaliser: the identity, (x - 0) / 1
                mean, std = np.zeros(mlp.in_dim), np.ones(mlp.in_dim)
            else:
                mean, std = mlp.norm_mean, mlp.norm_std + mlp.norm_eps
            _load_net(model.net, head, mlp.weights, mlp.biases, HEADROOM, head_scale)
            _scaler(scaler, mean, HEADROOM * std, mlp.norm_count)
        agent.policy.log_std_parameter.copy_(torch.as_tensor(np.log(np.maximum(policy.action_std, 1e-6))))
        _scaler(modules["value_preprocessor"], np.zeros(1), np.full(1, VALUE_SCALE), 1.0)
    agent.save(str(path))


def skrl_outputs(path: Path, policy, obs: np.ndarray, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A fresh kit agent loads the file with skrl's Agent.load; its mean actions (as the kit's play
    takes them) and its values (value model, then the value scaler's inverse) on the given inputs."""
    agent = kit_agent(policy)
    agent.load(str(path))
    with torch.no_grad():
        o, s = torch.as_tensor(obs, dtype=torch.float32), torch.as_tensor(states, dtype=torch.float32)
        _, outputs = agent.act(o, s, timestep=0, timesteps=0)
        pre = agent.checkpoint_modules
        values, _ = agent.value.act({"states": pre["state_preprocessor"](s)}, role="value")
        values = pre["value_preprocessor"](values, inverse=True)
    return outputs["mean_actions"].numpy(), values.numpy()


def describe(path: Path) -> dict[str, list[str]]:
    """The saved dict's modules and their keys, as torch reads the file (for tests and notes)."""
    data = torch.load(path, map_location="cpu", weights_only=False)
    return {name: sorted(value.keys()) if isinstance(value, dict) else [type(value).__name__]
            for name, value in data.items()}

