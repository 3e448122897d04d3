"""Run an exported policy on a Unitree Go2 over unitree_sdk2 (low-level torque mode), behind a safety layer.

    python legged_gym/scripts/deploy_go2.py --policy resources/policies/go2_sata --net eth0 --release_sport_mode
    python legged_gym/scripts/deploy_go2.py --pretrained --net lo                # against go2_dds_sim.py
    python legged_gym/scripts/deploy_go2.py --pretrained go2_sata --net eth0 --dry_run

Reads `rt/lowstate`, builds the observation deploy.json describes, runs the
policy and its actuator once per physics substep (200 Hz) and publishes
`rt/lowcmd` (kp = kd = 0, the torque, the SDK's CRC). Start with the robot
lying on the ground. The safety layer ramps the torque cap over the first
second and switches to damping mode on a stale lowstate, a joint past its
limits, a base tilt over 60 degrees, or Ctrl-C (see legged_gym/deploy/safety.py).
`--dry_run` reads the robot and runs the policy but sends nothing. On exit it
prints loop-timing statistics and what, if anything, tripped the safety layer.
Exit status: 0, or 3 when a trigger other than Ctrl-C engaged damping mode.

`--lockstep`, against `go2_dds_sim.py --lockstep` only: each tick answers the
stand-in's next lowstate instead of the wall clock's 5 ms, and the stand-in steps
its physics once per lowcmd; the same messages, safety layer and controller, but
deterministic, where a loaded CPU cannot keep 200 Hz (legged_gym/deploy/robot_loop.py).
"""

import argparse
import signal
import sys
import threading
from pathlib import Path

import torch

from legged_gym.deploy.controller import Controller
from legged_gym.deploy.robot_loop import REALTIME_SWITCH_S, run
from legged_gym.deploy.safety import SafetyCfg, SafetyLayer
from legged_gym.deploy.unitree import Go2Link, import_sdk, release_sport_mode
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError
from legged_gym.utils.runs import pretrained_policy_dir

ROBOT_READY = "go2_sata_robot"


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--policy", help="an exported policy folder (with deploy.json)")
    source.add_argument("--pretrained", metavar="TASK", nargs="?", const=ROBOT_READY,
                        help=f"the policy shipped for TASK in resources/policies/ (default {ROBOT_READY}, trained "
                             "for a real Go2's actuation latency)")
    p.add_argument("--net", required=True, help="network interface to the robot (lo: go2_dds_sim.py)")
    p.add_argument("--domain", type=int, default=0, help="DDS domain id (default 0, the robot's)")
    p.add_argument("--command", type=parse_command, default=[0.0, 0.0, 0.0], help="vx,vy,yaw (default 0,0,0)")
    p.add_argument("--seconds", type=float, default=60.0, help="torque mode for this long, then damping")
    p.add_argument("--dry_run", action="store_true", help="read the robot and run the policy; send no lowcmd")
    p.add_argument("--lockstep", action="store_true",
                   help="pace by go2_dds_sim.py --lockstep's lowstate instead of the wall clock (needs --net lo)")
    p.add_argument("--release_sport_mode", action="store_true",
                   help="switch off Unitree's sport-mode service first (it sends lowcmd of its own)")
    d = SafetyCfg()
    p.add_argument("--stale_ms", type=float, default=d.stale_s * 1e3, help="damping when lowstate is older")
    p.add_argument("--joint_margin", type=float, default=d.joint_margin, help="[rad] beyond the joint limits")
    p.add_argument("--max_tilt_deg", type=float, default=d.max_tilt_deg)
    p.add_argument("--damping", type=float, default=d.damping, help="kd [N m s/rad] in damping mode")
    args = p.parse_args(argv)
    if args.lockstep and (args.net != "lo" or args.dry_run):
        p.error("--lockstep paces the run by go2_dds_sim.py --lockstep's lowstate: use it with --net lo, "
                "without --dry_run")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    torch.set_num_threads(1)
    sys.setswitchinterval(REALTIME_SWITCH_S)
    try:
        export_dir = pretrained_policy_dir(args.pretrained) if args.pretrained else Path(args.policy)
        controller = Controller(export_dir)
        sdk = import_sdk()
        link = Go2Link(sdk, controller.spec["joint_names"], args.net, args.domain, publish=not args.dry_run)
        if args.release_sport_mode:
            release_sport_mode(sdk)
        safety = SafetyLayer(SafetyCfg(stale_s=args.stale_ms / 1e3, joint_margin=args.joint_margin,
                                       max_tilt_deg=args.max_tilt_deg, damping=args.damping), controller.spec)
        lo, hi = controller.trained_latency_ms
        hill = "; Hill stage on the motors (kd)" if controller.spec["actuator"].get("hill_on_motor") else ""
        print(f"{export_dir}: {controller.spec['task']} at {1 / controller.sim_dt:.0f} Hz on {args.net}, "
              f"command {args.command}{', dry run' if args.dry_run else ''}; trained for {lo:g}-{hi:g} ms of "
              f"actuation latency{hill}", flush=True)
        result = run(controller, link, safety, args.command, args.seconds, stop, args.lockstep)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(result.report(), flush=True)
    print(f"lowstate: {link.received} received, longest gap {link.max_gap_s * 1e3:.1f} ms", flush=True)
    return 3 if result.reason not in (None, "Ctrl-C") else 0


if __name__ == "__main__":
    sys.exit(main())
