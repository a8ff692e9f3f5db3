"""The ONNX export: the one module that imports onnx and onnxruntime.

The actor is written as a plain graph (opset 17): the observation normaliser as rsl-rl computes it,
(obs - mean) / (std + eps) in float32, then Gemm and activation nodes. So the file takes raw
observations (folding the normaliser into the first layer instead costs float32 cancellation,
5e-6 in the actions, where a group's std is small beside its mean): one input `obs`
[batch, 54 + extras] (the official 54 numbers, then the extra groups the checkpoint reads, named
with their offsets in the metadata) and one output `actions` [batch, 12], the Gaussian's mean.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import torch

from starter_kit_schedule.export import ExportError

OPSET = 17  # Gelu and Mish are written out below: both came later as single operators
IR_VERSION = 8  # the IR of opset 17: loads in older runtimes too
INPUT, OUTPUT = "obs", "actions"


def check_available() -> None:
    try:
        import onnx  # noqa: F401
        import onnxruntime  # noqa: F401
    except ImportError as err:
        raise ExportError(f"the onnx export needs onnx and onnxruntime ({err.name} is not installed): "
                          "pip install -e '.[export]'") from None


def _activation(graph: list, x: str, module: torch.nn.Module, tag: str) -> str:
    """Nodes computing `module` (rsl-rl's activation) of tensor x; returns the output's name."""
    from onnx import helper

    y = f"{tag}_out"
    def node(op: str, ins: list[str], out: str, **attrs) -> None:
        graph.append(helper.make_node(op, ins, [out], name=f"{tag}_{op}_{out}", **attrs))

    nn = torch.nn
    if isinstance(module, nn.ELU):
        node("Elu", [x], y, alpha=float(module.alpha))
    elif isinstance(module, nn.SELU):
        node("Selu", [x], y)  # ONNX's default alpha and gamma are torch's constants
    elif isinstance(module, nn.ReLU):
        node("Relu", [x], y)
    elif isinstance(module, nn.CELU):
        node("Celu", [x], y, alpha=float(module.alpha))
    elif isinstance(module, nn.LeakyReLU):
        node("LeakyRelu", [x], y, alpha=float(module.negative_slope))
    elif isinstance(module, nn.Tanh):
        node("Tanh", [x], y)
    elif isinstance(module, nn.Sigmoid):
        node("Sigmoid", [x], y)
    elif isinstance(module, nn.Softplus) and module.beta == 1:
        node("Softplus", [x], y)
    elif isinstance(module, nn.SiLU):
        node("Sigmoid", [x], f"{tag}_sig")
        node("Mul", [x, f"{tag}_sig"], y)
    elif isinstance(module, nn.Mish):
        node("Softplus", [x], f"{tag}_sp")
        node("Tanh", [f"{tag}_sp"], f"{tag}_th")
        node("Mul", [x, f"{tag}_th"], y)
    elif isinstance(module, nn.GELU) and module.approximate == "none":  # x/2 (1 + erf(x / sqrt 2))
        node("Mul", [x, "inv_sqrt2"], f"{tag}_s")
        node("Erf", [f"{tag}_s"], f"{tag}_erf")
        node("Add", [f"{tag}_erf", "one"], f"{tag}_1p")
        node("Mul", [x, f"{tag}_1p"], f"{tag}_x1p")
        node("Mul", [f"{tag}_x1p", "half"], y)
    elif isinstance(module, nn.Identity):
        return x
    else:
        raise ExportError(f"the onnx export has no operator for activation {module!r}")
    return y


def onnx_bytes(policy, contract) -> bytes:
    """The serialised ONNX model of the checkpoint's actor (see the module doc)."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    from starter_kit_schedule.trainer.lineage import file_sha256

    actor, meta = policy.actor, policy.meta
    weights, biases = actor.weights, actor.biases
    inits, nodes = [], []
    x = INPUT
    if actor.norm_mean is not None:  # rsl-rl's EmpiricalNormalization, in its float32 arithmetic
        scale = (actor.norm_std.astype(np.float32) + np.float32(actor.norm_eps)).astype(np.float32)
        inits += [numpy_helper.from_array(actor.norm_mean.astype(np.float32), "obs_mean"),
                  numpy_helper.from_array(scale, "obs_scale")]
        nodes += [helper.make_node("Sub", [x, "obs_mean"], ["obs_centred"], name="normalise_sub"),
                  helper.make_node("Div", ["obs_centred", "obs_scale"], ["obs_normalised"], name="normalise_div")]
        x = "obs_normalised"
    if isinstance(actor.activation, torch.nn.GELU):  # constants of its erf form
        inits += [numpy_helper.from_array(np.asarray(v, dtype=np.float32), name) for name, v in
                  (("one", 1.0), ("half", 0.5), ("inv_sqrt2", 1.0 / math.sqrt(2.0)))]
    for i, (w, b) in enumerate(zip(weights, biases)):
        inits += [numpy_helper.from_array(w.astype(np.float32), f"W{i}"),
                  numpy_helper.from_array(b.astype(np.float32), f"b{i}")]
        last = i == len(weights) - 1
        out = OUTPUT if last else f"h{i}"
        nodes.append(helper.make_node("Gemm", [x, f"W{i}", f"b{i}"], [out], name=f"layer{i}", transB=1))
        x = out if last else _activation(nodes, out, actor.activation, f"act{i}")
    graph = helper.make_graph(
        nodes, "motrix_s1_actor",
        [helper.make_tensor_value_info(INPUT, TensorProto.FLOAT, ["batch", actor.in_dim])],
        [helper.make_tensor_value_info(OUTPUT, TensorProto.FLOAT, ["batch", actor.out_dim])],
        initializer=inits,
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", OPSET)], producer_name="motrix-automl",
                              doc_string="MotrixArena S1 policy: actions = the actor's Gaussian mean on raw "
                                         "observations (the observation normaliser is in the graph)")
    model.ir_version = IR_VERSION
    offset, groups = 0, []
    for name, size in actor.inputs:
        groups.append({"name": name, "start": offset, "size": size})
        offset += size
    props = {
        "motrix.obs_layout": meta.obs_layout,
        "motrix.input_groups": json.dumps(groups),
        "motrix.env_id": meta.env_id,
        "motrix.num_actions": str(meta.num_actions),
        "motrix.action_joints": json.dumps(list(contract.joint_names)),
        "motrix.default_joint_pose": json.dumps(contract.default_pose.tolist()),
        "motrix.checkpoint": str(policy.path),
        "motrix.checkpoint_sha256": file_sha256(policy.path),
        "motrix.reward_id": meta.reward_id,
        "motrix.iteration": str(meta.iteration),
        "motrix.control": json.dumps({**contract.control, "control_dt": contract.control_dt}),
        "motrix.normalizer": ("in the graph: (obs - mean) / (std + eps), rsl-rl's EmpiricalNormalization; "
                              "inputs are raw observations"),
    }
    onnx.helper.set_model_props(model, props)
    onnx.checker.check_model(model, full_check=True)
    return model.SerializeToString()


def run_onnx(path: Path, obs: np.ndarray) -> np.ndarray:
    """onnxruntime's actions for a batch of actor inputs."""
    import onnxruntime as ort

    options = ort.SessionOptions()
    options.intra_op_num_threads = 1
    session = ort.InferenceSession(str(path), sess_options=options, providers=["CPUExecutionProvider"])
    return session.run([OUTPUT], {INPUT: np.ascontiguousarray(obs, dtype=np.float32)})[0]


def metadata(path: Path) -> dict[str, str]:
    """The file's metadata properties, as onnx reads them."""
    import onnx

    return {p.key: p.value for p in onnx.load(str(path)).metadata_props}
