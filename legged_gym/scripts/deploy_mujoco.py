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
Prints the same summary table as play.py. `--viewer` shows it in MuJoCo's viewer
in real time and takes the command from the keyboard, the keys of the DDS
stand-in's remote (w/s a/d q/e sticks, space released, x ends). `--world robot`
runs it on the Go2 as built (mechanical stops, Unitree's joints and feet).
"""

import argparse
import os
import sys

from legged_gym.deploy.remote import KEYBOARD_HELP
from legged_gym.deploy.sim2sim import WORLDS, rollout
from legged_gym.utils import cli
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    cli.add_export_source(p, "an exported policy folder (with deploy.json)",
                          default="go2_sata",
                          default_help=", the paper's, as in play.py and evaluate.py; deploy_go2.py's default is go2_sata_robot")
    p.add_argument("--command", type=parse_command, default=[1.0, 0.0, 0.0], help="vx,vy,yaw (default 1,0,0)")
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--latency_substeps", type=int, default=0,
                   help="delay each torque by this many physics substeps (a robot's sensing-to-motor latency)")
    p.add_argument("--world", choices=WORLDS, default="training",
                   help="the export's scene (default), or the Go2 as built (the DDS stand-in's)")
    p.add_argument("--viewer", action="store_true",
                   help=f"MuJoCo's viewer in real time, steered from the keyboard as by the remote ({KEYBOARD_HELP})")
    args = p.parse_args(argv)
    try:
        if args.viewer and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise ConfigError("--viewer needs a display (DISPLAY is not set); run without it for the table.")
        export_dir = cli.export_dir(args)
        summary = rollout(export_dir, args.command, args.seconds, args.latency_substeps, args.world, args.viewer)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(summary.table())
    return 0


if __name__ == "__main__":
    sys.exit(main())
