"""Export a trained Go2 policy for deployment: one graph plus everything a robot needs.

The deployable policy is the estimator and the actor as one graph:

    inputs   obs      (1, n - 3) the policy observation without its first 3 values (v), scaled, in the
                                 task's layout (go2_sata: [w, g, q - q_default, qdot, cmd, tau, zeta], 57;
                                 go2_position: [w, g, cmd, q - q_default, qdot, last_action], 45)
             history  (1, 363)   11 frames of [q - q_default, qdot, acc x 0.1, w, g], scaled, oldest first
    output   action   (1, 12)    the action BEFORE the actuator (a torque request, or a position offset)

The actuator (the biomechanical model, or the PD law) stays outside the graph
because it runs at the physics rate on joint states the policy does not see;
`deploy.json` gives its equations and constants, with the joint order, default
pose, observation layout and scales, and the control rates. `scene.xml` is the
Go2 on flat ground with the task's joint limits.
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
    s = cfg.obs_scales
    layout = list(env.OBS_LAYOUT[1:])  # v comes from the estimator
    scales = env.observation_scales()
    return {
        "task": cfg.name,
        "policy": {"torchscript": "policy.pt", "onnx": "policy.onnx",
                   "inputs": {"obs": env.num_obs - 3, "history": env.history.shape[1] * env.history.shape[2]},
                   "output": f"action a, before the {env.actuator.deploy_spec(0.0)['type']} actuator"},
        "joint_names": env.joint_names,
        "default_joint_pos": env.default_dof_pos.tolist(),
        "observation": {
            "layout": layout,
            "scales": {name: scales[name] for name in layout} | {"acc": ACC_SCALE},
            "velocity_scale": s.lin_vel,
            "clip": s.clip_observations,
            "history_length": env.history.shape[1],
            "history_frame": HISTORY_FRAME,
        },
        "actuator": env.actuator.deploy_spec(cfg.growth.tau_end),
        "control": {"sim_dt": cfg.sim.dt, "policy_frequency": cfg.growth.f_end},
        "start": "standing" if cfg.init_state.standing_fraction >= 1.0 else "lying",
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
