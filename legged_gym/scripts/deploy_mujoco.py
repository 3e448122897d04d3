"""Standalone sim-to-sim check: run an exported policy in plain MuJoCo.

    python legged_gym/scripts/deploy_mujoco.py --policy logs/<experiment>/<run>/exported --command 1.0,0,0
    python legged_gym/scripts/deploy_mujoco.py --pretrained          # the shipped go2_sata policy

Uses only numpy, mujoco and the TorchScript file of the export; everything it
needs (observation layout and scales, the actuator's equations and constants,
joint order, default pose, rates, the scene) comes from the export's
deploy.json, so it doubles as a reference for a robot-side implementation.
The robot starts from the scene's `start` keyframe, as in training: lying flat
in the default pose (go2_sata), or standing in it (go2_position). The sensors
are the scene's IMU (orientation, gyroscope, accelerometer) and joint encoders.
Prints the same summary table as play.py.
"""

import argparse
import sys
from collections import deque
from pathlib import Path

import mujoco
import numpy as np

from legged_gym.deploy.controller import Controller
from legged_gym.deploy.observation import RobotState, body_frame, projected_gravity
from legged_gym.evaluation.falls import FallDetector
from legged_gym.evaluation.summary import Summary
from legged_gym.utils.cli import parse_command
from legged_gym.utils.config import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir

def read_sensors(model: mujoco.MjModel, data: mujoco.MjData, qadr, dadr) -> RobotState:
    """What the real robot's IMU and encoders report. Orientation and gyroscope are read off the free joint, as
    the training env reads them (the IMU site is aligned with the base); MuJoCo's sensors would lag one substep."""
    adr = model.sensor("imu_acc").adr[0]
    return RobotState(quat=data.qpos[3:7].copy(), gyro=data.qvel[3:6].copy(), acc=data.sensordata[adr:adr + 3].copy(),
                      q=data.qpos[qadr].copy(), qdot=data.qvel[dadr].copy())


def rollout(export_dir: Path, command, seconds: float, latency_substeps: int = 0) -> Summary:
    """`latency_substeps`: each torque reaches the motors this many physics substeps after the state it was
    computed from (0: at once, as in training)."""
    controller = Controller(export_dir)
    spec = controller.spec
    model = mujoco.MjModel.from_xml_path(str(export_dir / spec["scene"]))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(spec["start"]["keyframe"]).id)
    mujoco.mj_forward(model, data)
    qadr = [model.joint(n).qposadr[0] for n in spec["joint_names"]]
    dadr = [model.joint(n).dofadr[0] for n in spec["joint_names"]]
    cmd = np.asarray(command, dtype=np.float64)
    f = spec["control"]["policy_frequency"]
    summary = Summary(robots=1, seconds=seconds)
    falls = FallDetector(1, controller.sim_dt * controller.substeps)
    in_flight = deque([np.zeros(len(qadr))] * latency_substeps)
    for _ in range(int(round(seconds * f))):
        v = body_frame(data.qpos[3:7], data.qvel[0:3])
        controller.act(read_sensors(model, data, qadr, dadr), cmd)
        for _ in range(controller.substeps):
            in_flight.append(controller.torques(data.qpos[qadr], data.qvel[dadr]).copy())
            data.ctrl[:] = in_flight.popleft()
            mujoco.mj_step(model, data)
        falls.update(np.array([data.qpos[2]]), np.array([projected_gravity(data.qpos[3:7])[2] > 0]))
        summary.falls = falls.count
        vel = np.array([v[0], v[1], data.qvel[5]])
        tau, zeta = controller.actuator.tau, controller.actuator.zeta
        summary.add(cmd[None], vel[None], tau[None], zeta[None], [np.linalg.norm(controller.velocity_estimate - v)])
    return summary


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--policy", help="an exported policy folder (with deploy.json)")
    source.add_argument("--pretrained", metavar="TASK", nargs="?", const="go2_sata",
                        help="the policy shipped for TASK (default go2_sata) in resources/policies/")
    p.add_argument("--command", type=parse_command, default=[1.0, 0.0, 0.0], help="vx,vy,yaw (default 1,0,0)")
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--latency_substeps", type=int, default=0,
                   help="delay each torque by this many physics substeps (a robot's sensing-to-motor latency)")
    args = p.parse_args(argv)
    try:
        export_dir = pretrained_policy_dir(args.pretrained) if args.pretrained else Path(args.policy)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    try:
        summary = rollout(export_dir, args.command, args.seconds, args.latency_substeps)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(summary.table())
    return 0


if __name__ == "__main__":
    sys.exit(main())
