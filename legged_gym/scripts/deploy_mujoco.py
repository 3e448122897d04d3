"""Standalone sim-to-sim check: run an exported policy in plain MuJoCo.

    python legged_gym/scripts/deploy_mujoco.py --policy logs/<experiment>/<run>/exported --command 1.0,0,0
    python legged_gym/scripts/deploy_mujoco.py --pretrained          # the shipped go2_sata policy

Uses only numpy, mujoco and the TorchScript file of the export; everything it
needs (observation layout and scales, the actuator's equations and constants,
joint order, default pose, rates, the scene) comes from the export's
deploy.json, so it doubles as a reference for a robot-side implementation.
The robot starts as in training: lying flat in the default pose (go2_sata), or
standing in it (go2_position). Prints the same summary table as play.py.
"""

import argparse
import json
import sys
from pathlib import Path

import mujoco
import numpy as np
import torch

from legged_gym.evaluation.falls import FallDetector
from legged_gym.evaluation.summary import Summary
from legged_gym.utils.cli import parse_command
from legged_gym.utils.config import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir

class BiomechanicalActuator:
    """The biomechanical model as deploy.json describes it (one robot)."""

    def __init__(self, spec: dict):
        a = spec["actuator"]
        self.kappa, self.gamma, self.beta, self.tau_limit = a["kappa"], a["gamma"], a["beta"], a["tau_limit"]
        self.stages = a["stages"]
        self.qdot_limit, self.bound = np.array(a["qdot_limit"]), np.array(a["torque_bound"])
        self.dt = spec["control"]["sim_dt"]
        self.alpha = self.tau = self.zeta = np.zeros(len(self.bound))

    def step(self, action: np.ndarray, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        drive = action * self.kappa / self.tau_limit
        alpha = np.tanh(drive) if self.stages["activation"] else drive
        if self.stages["smoothing"]:
            alpha = self.gamma * alpha + (1 - self.gamma) * self.alpha
        self.alpha = alpha
        tau = self.tau_limit * alpha
        if self.stages["hill"]:
            tau = tau * (1 - np.sign(alpha) * qdot / self.qdot_limit)
        self.tau = np.clip(tau, -self.bound, self.bound)
        if self.stages["fatigue"]:
            self.zeta = (self.zeta + np.abs(self.tau) * self.dt) * self.beta
        return self.tau


class PDActuator:
    """The PD law as deploy.json describes it (one robot); no fatigue."""

    def __init__(self, spec: dict):
        a = spec["actuator"]
        self.kp, self.kd, self.scale = a["stiffness"], a["damping"], a["action_scale"]
        self.q0, self.bound = np.array(spec["default_joint_pos"]), np.array(a["torque_bound"])
        self.tau = self.zeta = np.zeros(len(self.bound))

    def step(self, action: np.ndarray, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        target = self.q0 + self.scale * action
        self.tau = np.clip(self.kp * (target - q) - self.kd * qdot, -self.bound, self.bound)
        return self.tau


ACTUATORS = {"biomechanical": BiomechanicalActuator, "pd": PDActuator}


def body_frame(quat: np.ndarray, v: np.ndarray) -> np.ndarray:
    out = np.zeros(3)
    inv = np.zeros(4)
    mujoco.mju_negQuat(inv, quat)
    mujoco.mju_rotVecQuat(out, v, inv)
    return out


def rollout(export_dir: Path, command, seconds: float) -> Summary:
    spec = json.loads((export_dir / "deploy.json").read_text())
    model = mujoco.MjModel.from_xml_path(str(export_dir / spec["scene"]))
    data = mujoco.MjData(model)
    policy = torch.jit.load(str(export_dir / spec["policy"]["torchscript"]))
    o = spec["observation"]
    sc = o["scales"]
    q0 = np.array(spec["default_joint_pos"])
    qadr = [model.joint(n).qposadr[0] for n in spec["joint_names"]]
    dadr = [model.joint(n).dofadr[0] for n in spec["joint_names"]]
    acc_adr = model.sensor("imu_acc").adr[0]
    lowest = _lowest_height(model, data, qadr, q0)
    data.qpos[2], data.qpos[qadr] = lowest, q0
    mujoco.mj_forward(model, data)
    actuator = ACTUATORS[spec["actuator"].get("type", "biomechanical")](spec)  # exports before PD: no type
    sim_dt, f = spec["control"]["sim_dt"], spec["control"]["policy_frequency"]
    substeps = max(int(round(1.0 / (f * sim_dt))), 1)
    cmd = np.asarray(command, dtype=np.float64)
    history, action = None, np.zeros(len(q0))
    summary = Summary(robots=1, seconds=seconds)
    falls = FallDetector(1, sim_dt * substeps)
    for _ in range(int(round(seconds * f))):
        quat = data.qpos[3:7]
        v, w = body_frame(quat, data.qvel[0:3]), data.qvel[3:6].copy()
        g = body_frame(quat, np.array([0.0, 0.0, -1.0]))
        q, qdot = data.qpos[qadr] - q0, data.qvel[dadr]
        frame = np.concatenate([q * sc["q - q_default"], qdot * sc["qdot"], data.sensordata[acc_adr:acc_adr + 3] * sc["acc"],
                                w * sc["w"], g])
        history = np.tile(frame, (o["history_length"], 1)) if history is None else np.vstack([history[1:], frame])
        sources = {"w": w, "g": g, "q - q_default": q, "qdot": qdot, "cmd": cmd, "tau": actuator.tau,
                   "zeta": actuator.zeta, "last_action": action}
        obs = np.concatenate([sources[n] * np.asarray(sc[n]) for n in o["layout"]]).clip(-o["clip"], o["clip"])
        with torch.no_grad():
            hist_t = torch.tensor(history.reshape(1, -1), dtype=torch.float32)
            action = policy(torch.tensor(obs[None], dtype=torch.float32), hist_t)[0].numpy()
            v_est = policy.estimator(hist_t)[0].numpy()
        for _ in range(substeps):
            data.ctrl[:] = actuator.step(action, data.qpos[qadr], data.qvel[dadr])
            mujoco.mj_step(model, data)
        flipped = body_frame(data.qpos[3:7], np.array([0.0, 0.0, -1.0]))[2] > 0
        falls.update(np.array([data.qpos[2]]), np.array([flipped]))
        summary.falls = falls.count
        vel = np.array([v[0], v[1], w[2]])
        summary.add(cmd[None], vel[None], actuator.tau[None], actuator.zeta[None], [np.linalg.norm(v_est - v)])
    return summary


def _lowest_height(model, data, qadr, q0) -> float:
    """Lowest base height at which no geom touches the floor in the default pose: lying flat in go2_sata's,
    standing on its feet in go2_position's."""
    for z in np.arange(0.08, 0.4, 0.002):
        data.qpos[:] = model.qpos0
        data.qpos[2], data.qpos[qadr] = z, q0
        mujoco.mj_forward(model, data)
        if all(data.contact[i].dist >= 0 for i in range(data.ncon)):
            return float(z)
    return 0.4


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--policy", help="an exported policy folder (with deploy.json)")
    source.add_argument("--pretrained", metavar="TASK", nargs="?", const="go2_sata",
                        help="the policy shipped for TASK (default go2_sata) in resources/policies/")
    p.add_argument("--command", type=parse_command, default=[1.0, 0.0, 0.0], help="vx,vy,yaw (default 1,0,0)")
    p.add_argument("--seconds", type=float, default=10.0)
    args = p.parse_args(argv)
    try:
        export_dir = pretrained_policy_dir(args.pretrained) if args.pretrained else Path(args.policy)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if not (export_dir / "deploy.json").is_file():
        print(f"error: {export_dir} has no deploy.json; export one with play.py first.", file=sys.stderr)
        return 2
    print(rollout(export_dir, args.command, args.seconds).table())
    return 0


if __name__ == "__main__":
    sys.exit(main())
