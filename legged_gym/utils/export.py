"""Export a trained go2_sata policy for deployment: one graph plus everything a robot needs.

The deployable policy is the estimator and the actor as one graph:

    inputs   obs      (1, 57)   the policy observation without its first 3 values (v):
                                [w, g, q - q_default, qdot, cmd, tau, zeta], scaled
             history  (1, 363)  11 frames of [q - q_default, qdot, acc x 0.1, w, g], scaled, oldest first
    output   action   (1, 12)   the torque request a, BEFORE the biomechanical model

The biomechanical model (activation, smoothing, Hill, fatigue) stays outside
the graph because it runs at the physics rate with joint velocities the policy
does not see; `deploy.json` gives its equations' constants, with the joint
order, default pose, observation layout and scales, and the control rates.
`scene.xml` is the Go2 on flat ground with the task's joint limits.
"""

import copy
import json
from pathlib import Path

import torch
from torch import nn

from legged_gym.envs.go2.go2_robot import ACC_SCALE
from legged_gym.sim.batch_sim import build_spec, set_joint_ranges
from legged_gym.sim.terrain import Terrain, TerrainCfg
from legged_gym.utils.config import ConfigError

OBS_LAYOUT = ["w", "g", "q - q_default", "qdot", "cmd", "tau", "zeta"]
HISTORY_FRAME = ["q - q_default", "qdot", "acc", "w", "g"]


class DeployPolicy(nn.Module):
    """Estimator + actor: (obs without v, history) -> action mean."""

    def __init__(self, actor, velocity_scale: float):
        super().__init__()
        self.estimator = copy.deepcopy(actor.estimator)
        self.obs_normalizer = copy.deepcopy(actor.obs_normalizer)
        self.mlp = copy.deepcopy(actor.mlp)
        self.deterministic_output = actor.distribution.as_deterministic_output_module()
        self.velocity_scale = velocity_scale

    def forward(self, obs: torch.Tensor, history: torch.Tensor) -> torch.Tensor:
        v = self.estimator(history) * self.velocity_scale
        x = self.obs_normalizer(torch.cat([v, obs], dim=-1))
        return self.deterministic_output(self.mlp(x))

    @torch.jit.export
    def estimate_velocity(self, history: torch.Tensor) -> torch.Tensor:
        """The estimator's base velocity [m/s], for logging beside the simulator's."""
        return self.estimator(history)


class ExportedPolicy:
    """An export's TorchScript graph behind the actor's interface (observation TensorDict -> action)."""

    def __init__(self, export_dir: Path):
        export_dir = Path(export_dir)
        if not (export_dir / "deploy.json").is_file():
            raise ConfigError(f"{export_dir} has no deploy.json; export a policy with play.py first.")
        self.spec = json.loads((export_dir / "deploy.json").read_text())
        self.graph = torch.jit.load(str(export_dir / self.spec["policy"]["torchscript"]))

    def __call__(self, obs) -> torch.Tensor:
        return self.graph(obs["policy"][:, 3:], obs["estimator_history"])

    def estimate_velocity(self, history: torch.Tensor) -> torch.Tensor:
        return self.graph.estimate_velocity(history)


def deploy_spec(env) -> dict:
    cfg = env.cfg
    s, a = cfg.obs_scales, cfg.actuator
    j = env.num_actions
    return {
        "task": cfg.name,
        "policy": {"torchscript": "policy.pt", "onnx": "policy.onnx",
                   "inputs": {"obs": 57, "history": env.history.shape[1] * env.history.shape[2]},
                   "output": "action a: torque request before the biomechanical model"},
        "joint_names": env.joint_names,
        "default_joint_pos": env.default_dof_pos.tolist(),
        "observation": {
            "layout": OBS_LAYOUT,
            "scales": {"w": s.ang_vel, "g": 1.0, "q - q_default": s.dof_pos, "qdot": s.dof_vel,
                       "cmd": list(s.commands), "tau": 1.0, "zeta": 1.0, "acc": ACC_SCALE},
            "velocity_scale": s.lin_vel,
            "clip": s.clip_observations,
            "history_length": env.history.shape[1],
            "history_frame": HISTORY_FRAME,
        },
        "actuator": {
            "equations": ["alpha_cur = tanh(a * kappa / tau_limit)",
                          "alpha = gamma * alpha_cur + (1 - gamma) * alpha_prev",
                          "tau = clip(tau_limit * alpha * (1 - sign(alpha) * qdot / qdot_limit), -torque_bound, torque_bound)",
                          "zeta = (zeta_prev + |tau| * sim_dt) * beta"],
            "stages": {"activation": a.activation, "smoothing": a.smoothing, "hill": a.hill, "fatigue": a.fatigue},
            "kappa": a.kappa, "gamma": a.gamma, "beta": a.beta,
            "tau_limit": cfg.growth.tau_end,
            "qdot_limit": list(a.qdot_limit) * (j // 3),
            "torque_bound": env.sim.torque_bound.tolist(),
        },
        "control": {"sim_dt": cfg.sim.dt, "policy_frequency": cfg.growth.f_end},
        "scene": "scene.xml",
    }


def export_policy(actor, env, out_dir: Path) -> Path:
    """Write policy.pt (TorchScript), policy.onnx, deploy.json and scene.xml to out_dir."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    policy = DeployPolicy(actor, env.cfg.obs_scales.lin_vel).to("cpu").eval()
    spec = deploy_spec(env)
    obs = torch.zeros(1, spec["policy"]["inputs"]["obs"])
    history = torch.zeros(1, spec["policy"]["inputs"]["history"])
    torch.jit.script(policy).save(str(out_dir / "policy.pt"))
    torch.onnx.export(policy, (obs, history), str(out_dir / "policy.onnx"), input_names=["obs", "history"],
                      output_names=["action"], opset_version=18, dynamo=True, external_data=False, verbose=False)
    (out_dir / "deploy.json").write_text(json.dumps(spec, indent=2))
    scene = build_spec(env.cfg.asset.file, Terrain(TerrainCfg(mesh_type="plane"), None), env.cfg.sim.dt)
    set_joint_ranges(scene, env._joint_ranges(env.joint_names))
    (out_dir / "scene.xml").write_text(scene.to_xml())
    return out_dir
