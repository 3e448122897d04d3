"""The loopback rehearsal of a real-robot deployment, as a tracking table for the README.

    python legged_gym/scripts/rehearse_go2.py --pretrained go2_sata_robot go2_sata [--seconds 10]

For each policy and each command (vx 0.5, vx 1.0, yaw 1.0) it starts
go2_dds_sim.py (the Go2 as it is built, `--world robot`, or the export's own
scene, `--world training`; Unitree's masses, no randomization) and
deploy_go2.py on the loopback interface, and prints the achieved velocity of
the commanded component (after the first 2 s) and the mean |tau| the robot
received, beside deploy_mujoco.py's figures in the same world, in lockstep and
with one physics substep of latency. In real time by default, as on the robot: it needs both
cores, run nothing else meanwhile (a late tick is latency, and trips the policy
on a loaded CPU). `--lockstep` runs both processes in lockstep instead (one
physics step per lowcmd, deterministic on any CPU, as the tests do): its
figures should equal deploy_mujoco's lockstep ones but for float32 rounding.
"""

import argparse
import sys
from pathlib import Path

from legged_gym.deploy.rehearsal import TABLE_HEADER, tracking_rows
from legged_gym.deploy.sim2sim import WORLDS
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--policy", nargs="+", help="exported policy folders")
    source.add_argument("--pretrained", metavar="TASK", nargs="+", help="policies shipped in resources/policies/")
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--lockstep", action="store_true", help="both processes in lockstep instead of real time")
    p.add_argument("--world", choices=WORLDS, default="robot", help="the stand-in's world (go2_dds_sim.py --world)")
    args = p.parse_args(argv)
    try:
        dirs = [pretrained_policy_dir(t) for t in args.pretrained] if args.pretrained else map(Path, args.policy)
        print(TABLE_HEADER, flush=True)
        for export_dir in dirs:
            for row in tracking_rows(export_dir, args.seconds, lockstep=args.lockstep, world=args.world):
                print(row, flush=True)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
