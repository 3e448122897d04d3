"""Unitree's own MuJoCo simulator and DDS bridge, headless, as the robot for deploy_go2.py (legged_gym/deploy/
unitree_sim.py): the rehearsal against a world that is not this project's.

    git clone https://github.com/unitreerobotics/unitree_mujoco ~/unitree_mujoco; pip install pygame
    python legged_gym/scripts/unitree_mujoco_sim.py --unitree_mujoco ~/unitree_mujoco --pretrained --seconds 14 &
    python legged_gym/scripts/deploy_go2.py --pretrained --net lo --domain 1 --command 1,0,0 --seconds 10

    python legged_gym/scripts/unitree_mujoco_sim.py --unitree_mujoco ~/unitree_mujoco --pretrained --seconds 14 \
        --lockstep --latency_ms 20 &
    python legged_gym/scripts/deploy_go2.py --pretrained --net lo --domain 1 --command 1,0,0 --seconds 10 --lockstep

Loads the checkout's Go2 scene (flat: its obstacle course removed) and its
bridge, lays the robot in the export's default pose, steps the physics in real
time at 5 ms until --seconds pass or Ctrl-C, and prints what the robot did in
play.py's table (`--command` is only the reference for its tracking rows). The
bridge has no remote without a gamepad: drive deploy_go2 with --command, or plug
a gamepad in and set unitree_mujoco's config.USE_JOYSTICK.

`--lockstep` (with deploy_go2.py --lockstep, as go2_dds_sim.py's) publishes each
step's lowstate once, waits for the lowcmd that answers it, then steps: the same
run, twice alike, however busy the CPU. `--latency_ms` applies each lowcmd that
long after it arrived (lockstep: whole physics steps, rounded up), its kp and kd
terms on the sensors of that moment, as a motor driver does. `--profile <file>`
simulates the Go2 a robot profile describes (identify_go2.py): its joints and
motor strength in Unitree's model, and its latency unless --latency_ms is given.
`--hung` welds the base in the air, the legs in the standing pose: Unitree's Go2
on a stand, for excite_go2.py. `--encoder_noise` (with --lockstep) publishes q
and dq as a Go2's encoders are assumed to read them (legged_gym/deploy/encoders.py).
"""

import argparse
import signal
import sys
from pathlib import Path

from legged_gym.deploy.encoders import EncoderNoise
from legged_gym.deploy.profile import latency_ms, load_profile
from legged_gym.deploy.robot_loop import REALTIME_SWITCH_S
from legged_gym.deploy.unitree import import_sdk
from legged_gym.deploy.unitree_sim import UnitreeStandIn
from legged_gym.utils import cli
from legged_gym.utils.cli import parse_command
from legged_gym.utils.errors import ConfigError


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--unitree_mujoco", type=Path, required=True, help="your unitree_mujoco checkout")
    cli.add_export_source(p, "an exported policy folder: its default (lying) pose")
    p.add_argument("--domain", type=int, default=1, help="DDS domain id (default 1, unitree_mujoco's)")
    p.add_argument("--seconds", type=float, default=60.0, help="how long to run (simulated seconds in lockstep)")
    p.add_argument("--lockstep", action="store_true",
                   help="one physics step per lowcmd, on simulated time (with deploy_go2.py --lockstep)")
    p.add_argument("--latency_ms", type=float, default=None,
                   help="apply each lowcmd this long after it arrives (lockstep: whole physics steps, rounded up); "
                        "default 0, or the profile's")
    p.add_argument("--profile", type=Path, help="a robot profile (identify_go2.py): simulate that Go2")
    p.add_argument("--hung", action="store_true", help="the Go2 on a stand, its feet free (for excite_go2.py)")
    p.add_argument("--encoder_noise", action="store_true", help="q and dq with a Go2's encoder noise (--lockstep)")
    p.add_argument("--command", type=parse_command, default=[0.0, 0.0, 0.0],
                   help="the command deploy_go2 was given, for the tracking rows of the summary")
    args = p.parse_args(argv)
    if args.latency_ms is not None and args.latency_ms < 0:
        p.error("--latency_ms is a delay: give 0 or more")
    sys.setswitchinterval(REALTIME_SWITCH_S)
    try:
        export_dir = cli.export_dir(args)
        profile = load_profile(args.profile) if args.profile else None
        if args.latency_ms is None:
            args.latency_ms = latency_ms(profile) if profile else 0.0
        sim = UnitreeStandIn(import_sdk(), args.unitree_mujoco, export_dir, args.domain, args.lockstep,
                             args.latency_ms, profile, args.hung, EncoderNoise() if args.encoder_noise else None)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: sim.stop.set())
    print(f"unitree_mujoco: {args.unitree_mujoco} on lo, domain {args.domain}"
          f"{', lockstep' if args.lockstep else ''}{', encoder noise' if args.encoder_noise else ''}, "
          f"lowcmd applied {args.latency_ms:g} ms late; {'; '.join(sim.changes)}", flush=True)
    summary = sim.run(args.seconds, args.command)
    print(summary.table(internals=False) if summary.cmd else "no lowcmd: nothing to summarize", flush=True)
    print(f"base height, highest: {sim.highest:.3f} m", flush=True)
    print(sim.track.lines(), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
