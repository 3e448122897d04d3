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
pose, the trained and the mechanical joint ranges, the joint model, observation
layout and scales, and the control rates. `scene.xml` is the Go2 on flat ground
with the joint stops it was trained with, its collision primitives drawn in place of the visual meshes
(an export is one folder that loads anywhere, and ten shipped exports stay small).
"""

import copy
import json
from pathlib import Path

import mujoco
import numpy as np
import torch
from torch import nn

from legged_gym.deploy.spec import FORMAT_VERSION, latency_entry, load_spec
from legged_gym.envs.go2.observations import HISTORY_FRAME
from legged_gym.sim.batch_sim import build_spec, drop_visual_meshes, set_joint_ranges
from legged_gym.sim.terrain import Terrain, TerrainCfg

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
        self.spec = load_spec(export_dir)
        self.graph = torch.jit.load(str(export_dir / self.spec["policy"]["torchscript"]))

    def __call__(self, obs) -> torch.Tensor:
        return self.graph(obs["policy"][:, 3:], obs["estimator_history"])

    def estimate_velocity(self, history: torch.Tensor) -> torch.Tensor:
        return self.graph.estimate_velocity(history)


def deploy_spec(env, start_qpos: list[float]) -> dict:
    """deploy.json: everything a robot-side implementation needs, with no guessing (format 3)."""
    cfg = env.cfg
    s = cfg.obs_scales
    return {
        "format_version": FORMAT_VERSION,
        "task": cfg.name,
        "policy": {"torchscript": "policy.pt", "onnx": "policy.onnx",
                   "inputs": {"obs": env.num_obs - 3, "history": env.history.shape[1] * env.history.shape[2]},
                   "output": f"action a, before the {env.actuator.deploy_spec(0.0)['type']} actuator; "
                             "clip it to +-control.action_clip"},
        "joint_names": env.joint_names,
        "joint_limits": env.dof_limits.tolist(),
        "mechanical_joint_limits": env.mechanical_limits.tolist(),
        "joint_stops": "mechanical" if cfg.asset.mechanical_stops else "trained",
        "joint_stops_meaning": "where the joints stopped in training: 'trained', at joint_limits (SATA's ranges as "
                               "hard stops); 'mechanical', at mechanical_joint_limits (the robot's), joint_limits "
                               "being the range the policy was taught to keep (soft-limit penalty, termination)",
        "joint_dynamics": joint_dynamics_entry(env),
        "default_joint_pos": env.default_dof_pos.tolist(),
        "observation": {
            "order": "the entries' scaled values concatenated in this order, then clipped to +-clip",
            "entries": env.observation_entries(env.OBS_LAYOUT[1:]),  # v comes from the estimator
            "clip": s.clip_observations,
        },
        "history": {
            "length": env.history.shape[1],
            "order": "oldest frame first, the current frame last; flattened frame by frame",
            "initial_fill": "at the first policy step, every frame is a copy of that step's frame",
            "timing": "each policy step, the current frame is appended (the oldest dropped) before the policy "
                      "is called",
            "clip": "none: the observation's clip does not apply to history frames",
            "frame": env.observation_entries(HISTORY_FRAME),
        },
        "commands": commands_entry(cfg.commands),
        "actuator": env.actuator.deploy_spec(cfg.growth.tau_end),
        "control": {
            "sim_dt": cfg.sim.dt,
            "policy_frequency": cfg.growth.f_end,
            "action_clip": cfg.env.clip_actions,
            "timing": "each policy step: read the sensors, build observation and history, call the policy; then "
                      "every sim_dt, run the actuator on that instant's joint state with the action held",
            "latency": latency_entry(cfg.latency.trained or env.latency_range, cfg.sim.dt),
        },
        "start": {"pose": "standing" if cfg.init_state.standing_fraction >= 1.0 else "lying",
                  "keyframe": "start", "qpos": start_qpos},
        "scene": "scene.xml",
    }


def commands_entry(commands) -> dict:
    """deploy.json's `commands`: the ranges of the command the policy was trained to follow (at full capacity)."""
    return {"lin_vel_x": list(commands.lin_vel_x), "lin_vel_y": list(commands.lin_vel_y),
            "ang_vel_yaw": list(commands.ang_vel_yaw), "max_turn_accel": commands.max_turn_accel,
            "meaning": "[m/s] forward and left, [rad/s] counter-clockwise, in the base frame: the ranges training "
                       "sampled from; a remote's full stick deflection maps to their ends. [m/s^2] max_turn_accel: "
                       "training's yaw rate stayed under max_turn_accel / |(vx, vy)| (0: no such cap)"}


def joint_dynamics_entry(env) -> dict:
    """deploy.json's `joint_dynamics`: the joint model the policy was trained with, nominal and randomized."""
    jd = env.cfg.domain_rand.joint_dynamics
    damping, friction, armature, strength = env.sim.nominal_joint_dynamics().tolist()
    entry = {"nominal": {"damping": damping, "friction_loss": friction, "armature": armature,
                         "motor_strength": strength}, "randomized": jd.randomize}
    if jd.randomize:
        entry["ranges"] = {"damping": list(jd.damping_range), "friction_loss": list(jd.friction_range),
                           "armature": list(jd.armature_range), "motor_strength": list(jd.motor_strength_range)}
        entry["damping_draw"] = "log-uniform" if jd.log_damping else "uniform"
        entry["nominal_share"] = jd.nominal_share
    return entry


def start_qpos(model: mujoco.MjModel, joint_names, q_default, quat=(1.0, 0.0, 0.0, 0.0)) -> list[float]:
    """The task's start: the default pose at the lowest base height where no geom touches the floor (lying flat
    in go2_sata's pose, standing on the feet in go2_position's); `quat`, the base's orientation."""
    data = mujoco.MjData(model)
    qadr = [model.joint(n).qposadr[0] for n in joint_names]
    for z in np.arange(0.08, 0.4, 0.002):
        data.qpos[:] = model.qpos0
        data.qpos[2], data.qpos[3:7], data.qpos[qadr] = z, quat, q_default
        mujoco.mj_forward(model, data)
        if all(data.contact[i].dist >= 0 for i in range(data.ncon)):
            break
    return data.qpos.tolist()


def export_policy(actor, env, out_dir: Path) -> Path:
    """Write policy.pt (TorchScript), policy.onnx, deploy.json and scene.xml to out_dir."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    policy = DeployPolicy(actor, env.cfg.obs_scales.lin_vel).to("cpu").eval()
    obs = torch.zeros(1, env.num_obs - 3)
    history = torch.zeros(1, env.history.shape[1] * env.history.shape[2])
    torch.jit.script(policy).save(str(out_dir / "policy.pt"))
    torch.onnx.export(policy, (obs, history), str(out_dir / "policy.onnx"), input_names=["obs", "history"],
                      output_names=["action"], opset_version=18, dynamo=True, external_data=False, verbose=False)
    write_deployment(env, out_dir)
    return out_dir


def write_deployment(env, out_dir: Path) -> None:
    """scene.xml (the Go2 on flat ground, the joint stops it was trained with, a `start` keyframe) and deploy.json."""
    scene = build_spec(env.cfg.asset.file, Terrain(TerrainCfg(mesh_type="plane"), None), env.cfg.sim.dt)
    drop_visual_meshes(scene)  # the export's folder stays self-contained and small
    if not env.cfg.asset.mechanical_stops:
        set_joint_ranges(scene, env._joint_ranges(env.joint_names))
    qpos = start_qpos(scene.compile(), env.joint_names, env.default_dof_pos.numpy())
    scene.add_key(name="start", qpos=qpos)
    (out_dir / "scene.xml").write_text(scene.to_xml())
    (out_dir / "deploy.json").write_text(json.dumps(_tidy(deploy_spec(env, qpos)), indent=2))


def _tidy(value):
    """Floats at float32's shortest decimal (the env computes in float32): 30.1, not 30.100000381469727."""
    if isinstance(value, float):
        return float(str(np.float32(value)))
    if isinstance(value, dict):
        return {k: _tidy(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_tidy(v) for v in value]
    return value
