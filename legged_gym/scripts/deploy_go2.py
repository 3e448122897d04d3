"""Run an exported policy on a Unitree Go2 over unitree_sdk2 (low-level torque mode), behind a safety layer,
steered by the Go2's remote.

    python legged_gym/scripts/deploy_go2.py --pretrained --net eth0 --release_sport_mode     # go2_sata_robot
    python legged_gym/scripts/deploy_go2.py --pretrained --net lo                # against go2_dds_sim.py
    python legged_gym/scripts/deploy_go2.py --pretrained go2_sata --net lo --command 1,0,0 --seconds 10

Reads `rt/lowstate`, builds the observation deploy.json describes, runs the
policy and its actuator once per physics substep (200 Hz) and publishes
`rt/lowcmd` (kp = 0, the torque, kd = 0 or the Hill stage's damping gain, the
SDK's CRC). Start with the robot lying on the ground.

By default the remote steers (legged_gym/deploy/remote.py): the motors stay in
damping mode until L2 + A starts the policy (from lying, it stands up), the sticks
give the command within the ranges it was trained for, released sticks stand,
L2 + B latches damping mode, L2 + select ends the run. A person holds the remote,
so nothing moves until they mean it to: the safe default for a real robot.
`--command vx,vy,yaw` is a scripted run instead: the policy starts at once and
follows that command for `--seconds` (the remote's damping and end combinations
still work).

The safety layer ramps the torque cap over the policy's first second and
switches to damping mode on a stale lowstate, a joint reading past its
mechanical range, a base tilt over 60 degrees, the remote's damping combination
or Ctrl-C; a joint past the range the policy was trained to keep is a warning
(legged_gym/deploy/safety.py). Every tick goes to a run log (`--log`, MCAP:
legged_gym/deploy/run_log.py; `plot_run.py` and `replay_run.py` read it).
`--dry_run` reads the robot and runs the policy but sends nothing. On exit it
prints loop-timing statistics, what tripped the safety layer, the warnings and
the log's path. Exit status: 0, or 3 when a trigger other than Ctrl-C, the
remote's damping or its end engaged damping mode.

`--lockstep`, against `go2_dds_sim.py --lockstep` or `unitree_mujoco_sim.py --lockstep` only: each tick answers
the stand-in's next lowstate instead of the wall clock's 5 ms, and the stand-in steps its physics once per lowcmd;
the same messages, safety layer and controller, but deterministic, where a loaded CPU cannot keep 200 Hz
(legged_gym/deploy/robot_loop.py). `--end_on_trip` ends the run when a check trips (the readiness matrix's cells).
"""

import argparse
import signal
import sys
import threading
from pathlib import Path

import torch

from legged_gym.deploy.controller import Controller
from legged_gym.deploy.robot_loop import (REALTIME_SWITCH_S, RUN_LOG_DIR, SCRIPTED_SECONDS, CommandSource,
                                          closing_report, default_log_path, describe, exit_status, run)
from legged_gym.deploy.run_log import RunLogWriter, run_metadata
from legged_gym.deploy.safety import SafetyCfg, SafetyLayer
from legged_gym.deploy.unitree import Go2Link, import_sdk, release_sport_mode
from legged_gym.utils import cli
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    cli.add_export_source(p, "an exported policy folder (with deploy.json)",
                          default_help=", trained for a real Go2's actuation latency")
    p.add_argument("--net", required=True, help="network interface to the robot (lo: go2_dds_sim.py)")
    p.add_argument("--domain", type=int, default=0, help="DDS domain id (default 0, the robot's)")
    p.add_argument("--command", type=parse_command, default=None,
                   help="vx,vy,yaw: a scripted run at this command (default: the remote steers)")
    p.add_argument("--seconds", type=float, default=None,
                   help="end the run after this long, then damping (default: 60 with --command; with the remote, "
                        "when its end combination or Ctrl-C comes)")
    p.add_argument("--log", type=Path, default=None,
                   help=f"the run log (MCAP; default {RUN_LOG_DIR}/<time>_<task>.mcap)")
    p.add_argument("--dry_run", action="store_true", help="read the robot and run the policy; send no lowcmd")
    p.add_argument("--lockstep", action="store_true",
                   help="pace by a stand-in's lockstep lowstate instead of the wall clock (needs --net lo)")
    p.add_argument("--end_on_trip", action="store_true", help="end the run (after its damping) when a check trips")
    p.add_argument("--release_sport_mode", action="store_true",
                   help="switch off Unitree's sport-mode service first (it sends lowcmd of its own)")
    d = SafetyCfg()
    p.add_argument("--stale_ms", type=float, default=d.stale_s * 1e3, help="damping when lowstate is older")
    p.add_argument("--mechanical_margin", type=float, default=d.mechanical_margin,
                   help="[rad] damping mode when a joint reads this far past its mechanical range")
    p.add_argument("--joint_margin", type=float, default=d.joint_margin,
                   help="[rad] a warning when a joint is this far past the range the policy was trained to keep")
    p.add_argument("--max_tilt_deg", type=float, default=d.max_tilt_deg)
    p.add_argument("--damping", type=float, default=d.damping, help="kd [N m s/rad] in damping mode")
    args = p.parse_args(argv)
    if args.lockstep and (args.net != "lo" or args.dry_run):
        p.error("--lockstep paces the run by a stand-in's lockstep lowstate: use it with --net lo, without --dry_run")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    torch.set_num_threads(1)
    sys.setswitchinterval(REALTIME_SWITCH_S)
    log = None
    try:
        export_dir = cli.export_dir(args)
        controller = Controller(export_dir)
        safety = SafetyLayer(SafetyCfg(stale_s=args.stale_ms / 1e3, mechanical_margin=args.mechanical_margin,
                                       joint_margin=args.joint_margin, max_tilt_deg=args.max_tilt_deg,
                                       damping=args.damping), controller.spec)
        source = CommandSource(controller.spec, controller.sim_dt, args.command)
        seconds = args.seconds or (SCRIPTED_SECONDS if args.command is not None else float("inf"))
        sdk = import_sdk()
        link = Go2Link(sdk, controller.spec["joint_names"], args.net, args.domain, publish=not args.dry_run)
        if args.release_sport_mode:
            release_sport_mode(sdk)
        log_path = args.log or default_log_path(controller.spec["task"])
        log = RunLogWriter(log_path, run_metadata(export_dir, controller.spec, sys.argv))
        print(f"{export_dir}: {controller.spec['task']} at {1 / controller.sim_dt:.0f} Hz on {args.net}, "
              f"{describe(controller, args.command, args.dry_run)}", flush=True)
        result = run(controller, link, safety, source, seconds, stop, args.lockstep, log, args.end_on_trip)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    finally:
        if log is not None:
            log.close()
    print(closing_report(result, link, log), flush=True)
    return exit_status(result)


if __name__ == "__main__":
    sys.exit(main())
