"""`automl export` (issue 37): each format is loaded with the other side's own library (onnxruntime,
skrl, motrix-deploy) and its actions are compared with the checkpoint's (rsl-rl) on observations
recorded by running the shipped fast walker in its env."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from starter_kit_schedule.cli import app
from starter_kit_schedule.export import ExportError, check_export
from starter_kit_schedule.export.policy import read_policy, record

ROOT = Path(__file__).resolve().parents[1]
FAST = ROOT / "starter_kit_schedule" / "pretrained" / "flat_walker_kit_fast.pt"
TASK = "motrix_s1_navigation/v1"
TOL = 1e-5  # float32 arithmetic in another order: the exports measure about 1e-6


@pytest.fixture(scope="module", autouse=True)
def _plugin(task_plugin):
    yield


@pytest.fixture(scope="module")
def policy():
    return read_policy(FAST)


@pytest.fixture(scope="module")
def recorded(policy):
    """3 worlds × 150 control steps of the walker, every observation group it was given."""
    return record(policy, worlds=3, steps=150, seed=5)


def _export(fmt: str, out: Path, *extra: str) -> str:
    res = CliRunner().invoke(app, ["export", "--checkpoint", str(FAST), "--format", fmt, "--out", str(out),
                                   "--worlds", "2", "--steps", "60", *extra])
    assert res.exit_code == 0, (res.output, res.exception)
    assert "max |Δ| actions" in res.output, res.output
    return res.output


def test_the_recording_needs_the_unclipped_normaliser(policy, recorded):
    """The walker's normalised inputs pass ±5 (skrl's scaler clip) on these very observations: the
    skrl export must carry that, not clip it."""
    a = policy.actor
    normalised = (recorded.actor_obs - a.norm_mean) / (a.norm_std + a.norm_eps)
    assert np.abs(normalised).max() > 5.0
    assert recorded.actor_obs.shape == (450, 104) and recorded.critic_obs.shape == (450, 108)


def test_onnx_under_onnxruntime_acts_as_the_checkpoint(policy, recorded, tmp_path):
    import onnx
    import onnxruntime as ort

    out = tmp_path / "walker.onnx"
    out.write_bytes(b"an older export")
    _export("onnx", out, "--force")  # --force replaces the file
    model = onnx.load(str(out))
    onnx.checker.check_model(model, full_check=True)
    props = {p.key: p.value for p in model.metadata_props}
    assert json.loads(props["motrix.input_groups"]) == [{"name": "policy", "start": 0, "size": 54},
                                                        {"name": "height_scan", "start": 54, "size": 50}]
    assert props["motrix.obs_layout"] == "motrix-s1-official-54"
    session = ort.InferenceSession(str(out), providers=["CPUExecutionProvider"])
    (inp,), (outp,) = session.get_inputs(), session.get_outputs()
    assert (inp.name, inp.shape[1], inp.type) == ("obs", 104, "tensor(float)") and not isinstance(inp.shape[0], int)
    assert (outp.name, outp.shape[1]) == ("actions", 12)
    actions = session.run(["actions"], {"obs": recorded.actor_obs})[0]
    assert np.abs(actions - recorded.actions).max() < TOL


def test_every_activation_has_its_onnx_form(policy, recorded, tmp_path):
    """Each activation a config accepts, written as ONNX operators, computes what rsl-rl's module does."""
    from starter_kit_schedule.export import onnx_export
    from starter_kit_schedule.trainer.config import ACTIVATIONS

    payload = torch.load(FAST, map_location="cpu", weights_only=True)
    obs = recorded.actor_obs[::10]
    for name in ACTIVATIONS:
        path = tmp_path / f"{name}.pt"
        torch.save({**payload, "meta": {**payload["meta"], "activation": name}}, path)
        other = read_policy(path)  # the same weights behind another activation
        model = tmp_path / f"{name}.onnx"
        model.write_bytes(onnx_export.onnx_bytes(other, recorded.contract))
        want = other.act({g: recorded.obs[g][::10] for g in recorded.obs})
        assert np.abs(onnx_export.run_onnx(model, obs) - want).max() < 1e-4 * max(1.0, np.abs(want).max()), name


class _KitModels:
    """The organisers' kit's separate skrl models (MotrixLab's skrl PPO trainer), written here from
    its layout: the test builds them with skrl itself, independently of the exporter's code."""

    def __init__(self):
        from skrl.models.torch import DeterministicMixin, GaussianMixin, Model

        def mlp(n, hidden):
            layers = []
            for width in hidden:
                layers += [torch.nn.Linear(n, width), torch.nn.ELU()]
                n = width
            return torch.nn.Sequential(*layers)

        class Policy(GaussianMixin, Model):
            def __init__(self, observation_space, state_space, action_space, device):
                Model.__init__(self, observation_space=observation_space, state_space=state_space,
                               action_space=action_space, device=device)
                GaussianMixin.__init__(self, clip_actions=False, clip_log_std=True, min_log_std=-20.0,
                                       max_log_std=2.0, reduction="sum")
                self.net = mlp(self.num_observations, (256, 128, 64))
                self.mean_layer = torch.nn.Linear(64, self.num_actions)
                self.log_std_parameter = torch.nn.Parameter(torch.full((self.num_actions,), 1.0))

            def compute(self, inputs, role):
                return self.mean_layer(self.net(inputs["observations"])), {"log_std": self.log_std_parameter}

        class Value(DeterministicMixin, Model):
            def __init__(self, observation_space, state_space, action_space, device):
                Model.__init__(self, observation_space=observation_space, state_space=state_space,
                               action_space=action_space, device=device)
                DeterministicMixin.__init__(self, clip_actions=False)
                self.net = mlp(self.num_states, (256, 128, 64))
                self.value_layer = torch.nn.Linear(64, 1)

            def compute(self, inputs, role):
                return self.value_layer(self.net(inputs["states"])), {}

        self.Policy, self.Value = Policy, Value


def test_skrl_best_agent_loads_into_the_kits_agent(policy, recorded, tmp_path):
    import gymnasium
    from skrl.agents.torch.ppo import PPO
    from skrl.resources.preprocessors.torch import RunningStandardScaler

    out = tmp_path / "best_agent.pt"
    _export("skrl", out)
    saved = torch.load(out, map_location="cpu", weights_only=False)
    assert set(saved) == {"policy", "value", "optimizer", "observation_preprocessor", "state_preprocessor",
                          "value_preprocessor"}
    assert set(saved["observation_preprocessor"]) == {"running_mean", "running_variance", "current_count"}

    kit = _KitModels()
    obs_space = gymnasium.spaces.Box(-np.inf, np.inf, (104,), np.float32)
    state_space = gymnasium.spaces.Box(-np.inf, np.inf, (108,), np.float32)
    action_space = gymnasium.spaces.Box(-1.0, 1.0, (12,), np.float32)  # clip_actions=False: bounds unused
    models = {"policy": kit.Policy(obs_space, state_space, action_space, "cpu"),
              "value": kit.Value(obs_space, state_space, action_space, "cpu")}
    cfg = {"observation_preprocessor": RunningStandardScaler,
           "observation_preprocessor_kwargs": {"size": obs_space, "device": "cpu"},
           "state_preprocessor": RunningStandardScaler,
           "state_preprocessor_kwargs": {"size": state_space, "device": "cpu"},
           "value_preprocessor": RunningStandardScaler, "value_preprocessor_kwargs": {"size": 1, "device": "cpu"},
           "experiment": {"write_interval": 0, "checkpoint_interval": 0}}
    agent = PPO(models=models, memory=None, observation_space=obs_space, state_space=state_space,
                action_space=action_space, device="cpu", cfg=cfg)
    agent.load(str(out))
    with torch.no_grad():
        obs, states = torch.from_numpy(recorded.actor_obs), torch.from_numpy(recorded.critic_obs)
        _, outputs = agent.act(obs, states, timestep=0, timesteps=0)  # as the kit's play: outputs["mean_actions"]
        pre = agent.checkpoint_modules
        values = pre["value_preprocessor"](agent.value.act({"states": pre["state_preprocessor"](states)},
                                                           role="value")[0], inverse=True)
    assert np.abs(outputs["mean_actions"].numpy() - recorded.actions).max() < TOL
    assert np.abs(values.numpy() - recorded.values).max() < TOL * max(1.0, np.abs(recorded.values).max())
    std = torch.exp(agent.policy.log_std_parameter).detach().numpy()
    assert np.allclose(std, policy.action_std, rtol=1e-6)


def test_motrix_deploy_reads_inspects_and_runs_the_artifact(policy, recorded, tmp_path, capsys):
    from motrix_deploy import cli as deploy_cli
    from motrix_deploy.artifact import inspect_artifact, read_artifact
    from motrix_deploy.policy import OnnxPolicy
    from motrix_deploy.task import create_task
    from omegaconf import OmegaConf

    from starter_kit import make_env
    from starter_kit.scene import JOINT_NAMES, default_joint_pose, torque_limits
    from starter_kit_schedule.trainer.evaluate import eval_env_config

    out = tmp_path / "walker.deploy"
    _export("motrix-deploy", out)
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "policy.onnx"]
    artifact = read_artifact(out)  # motrix-deploy's reader: schema, checksums, the task through its plugin
    summary = inspect_artifact(out)  # and its inspector
    deploy_cli.inspect(OmegaConf.create({"artifact": str(out)}))  # `motrix-deploy inspect artifact=...`
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads(json.dumps(summary))
    assert summary["valid"] and summary["schema_version"] == "motrix-deploy/v1"
    assert (summary["observation_size"], summary["action_size"]) == (104, 12)
    assert summary["task"]["name"] == TASK
    cfg = eval_env_config(policy.meta)
    m = artifact.manifest
    assert m.robot.joint_names == JOINT_NAMES and m.robot.base_link_name == "base"
    assert np.allclose(m.robot.default_joint_position, default_joint_pose(cfg))
    assert np.allclose(m.robot.torque_limit, torque_limits(cfg))
    assert np.all(m.robot.position_lower < m.robot.default_joint_position)
    assert m.control.period_s == cfg.sim.control_dt and m.control.mode.value == "joint_servo"
    assert m.task.input_groups == ["policy", "height_scan"] and m.task.action_clip is None

    runtime_policy = OnnxPolicy(artifact.policy_path, m.policy.input, m.policy.output)
    actions = np.stack([runtime_policy.infer(o) for o in recorded.actor_obs[::5]])
    assert np.abs(actions - recorded.actions[::5]).max() < TOL

    # the task plugin, built by motrix-deploy's factory: the env's control law, and no silent running
    task = create_task(m.task, m.robot, runtime_policy, artifact=artifact)
    env = make_env(cfg.env_id, num_envs=1, seed=3, config=cfg)
    for a in recorded.actions[:20]:
        env.step(a[None].astype(np.float64))
        command = task.process_action(a)
        want = env.default_q + cfg.control.action_scale * env.filtered[0]
        assert np.abs(command.joint_position - want).max() < 1e-5
    assert np.all(command.kp == cfg.control.kp) and np.all(command.kd == cfg.control.kv)
    assert "base position" in task.step(None, None).error
    task.validate_command(None)
    with pytest.raises(ValueError):
        task.validate_command(object())


def test_force_replaces_only_what_an_export_wrote(tmp_path):
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "keep.txt").write_text("mine")
    with pytest.raises(ExportError, match="manifest.json"):
        check_export(FAST, "motrix-deploy", folder, force=True)
    with pytest.raises(ExportError, match="folder"):
        check_export(FAST, "onnx", folder, force=True)
    with pytest.raises(ExportError, match="--force"):
        check_export(FAST, "skrl", folder / "keep.txt")
    assert (folder / "keep.txt").read_text() == "mine"
    plan = check_export(FAST, "onnx", tmp_path / "new" / "walker.onnx")
    assert plan.fmt == "onnx" and not (tmp_path / "new").exists()


def test_pt_is_still_the_default(tmp_path):
    out = tmp_path / "copy.pt"
    res = CliRunner().invoke(app, ["export", "--checkpoint", str(FAST), "--out", str(out)])
    assert res.exit_code == 0, res.output
    payload = torch.load(out, map_location="cpu", weights_only=True)
    assert set(payload) == {"meta", "actor_state_dict", "critic_state_dict"}
